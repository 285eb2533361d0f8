//! `rhino lsp` driven over its standard input and output by a scripted
//! client, as an editor drives it: initialize, open a program with an
//! error, read the diagnostics, fix it, read none, hover, go to a frame's
//! definition, complete, open a broken world file, shut down. And raw
//! bytes, as no editor would send them: lengths past any buffer, messages
//! over the bound, bodies that are not messages, a pipe that closes.

use std::process::{Command, Stdio};
use std::time::Duration;

use serde_json::{Value, json};

mod common;

mod lsp_client;

use lsp_client::{Client, uri};

#[test]
fn a_scripted_editor_session() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path().canonicalize().unwrap();
    let world = dir.join("cell.world.toml");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/pins.world.toml"), &world).unwrap();
    let program = dir.join("cell.rpl");
    let (program_uri, world_uri) = (uri(&program), uri(&world));

    let mut c = Client::start(&dir);
    let init = c.request("initialize", json!({"processId": null, "rootUri": null, "capabilities": {}}));
    let caps = &init["capabilities"];
    assert_eq!(caps["textDocumentSync"], 1, "{init}");
    assert_eq!(caps["hoverProvider"], true);
    assert_eq!(caps["definitionProvider"], true);
    c.notify("initialized", json!({}));

    // An unknown frame: E0401 at `PIN9`, with the frame it may have meant
    // in the world file as related information.
    let text = "1 MOVE PIN9 APPROACH\n2 END\n";
    let doc = json!({"uri": program_uri, "languageId": "rpl", "version": 1, "text": text});
    c.notify("textDocument/didOpen", json!({"textDocument": doc}));
    let diags = c.diagnostics(&program_uri);
    assert_eq!(diags.len(), 1, "{diags:?}");
    let d = &diags[0];
    assert_eq!(d["code"], "E0401", "{d}");
    assert_eq!(d["severity"], 1);
    assert_eq!(d["range"], json!({"start": {"line": 0, "character": 7}, "end": {"line": 0, "character": 11}}));
    let related = &d["relatedInformation"][0]["location"];
    assert_eq!(related["uri"], world_uri, "{d}");
    assert_eq!(related["range"]["start"], json!({"line": 14, "character": 8}));

    // Hover on it: the code's documentation, as `rhino explain E0401` prints it.
    let on = json!({"textDocument": {"uri": program_uri}, "position": {"line": 0, "character": 9}});
    let hover = c.request("textDocument/hover", on);
    let explain = String::from_utf8(common::rhino(&["explain", "E0401"]).stdout).unwrap();
    assert_eq!(hover["contents"]["value"].as_str().unwrap(), explain.trim_end(), "{hover}");
    assert_eq!(hover["range"], d["range"]);

    // Fixed: the diagnostics are cleared.
    let text = "1 MOVE PIN1 APPROACH\n2 END\n";
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": program_uri, "version": 2}, "contentChanges": [{"text": text}]}),
    );
    assert_eq!(c.diagnostics(&program_uri), Vec::<Value>::new());

    // Hover on PIN1 (line 0, within the name): its transform and position.
    let at = json!({"textDocument": {"uri": program_uri}, "position": {"line": 0, "character": 9}});
    let hover = c.request("textDocument/hover", at.clone());
    let value = hover["contents"]["value"].as_str().unwrap();
    assert!(value.contains("**pin1**"), "{value}");
    assert!(value.contains("position = [300, -80, 40] mm"), "{value}");
    assert!(value.contains("rpy = [180, 0, 0]"), "{value}");
    assert!(!value.contains("E0401"), "fixed, its code is no longer explained: {value}");
    assert_eq!(hover["range"]["start"], json!({"line": 0, "character": 7}));

    // Definition: `[frames.pin1]` in the world file.
    let def = c.request("textDocument/definition", at);
    assert_eq!(def["uri"], world_uri, "{def}");
    assert_eq!(def["range"], json!({"start": {"line": 14, "character": 8}, "end": {"line": 14, "character": 12}}));

    // Nothing under the cursor: null, not an error.
    let blank = json!({"textDocument": {"uri": program_uri}, "position": {"line": 5, "character": 0}});
    assert_eq!(c.request("textDocument/hover", blank), Value::Null);

    let items = c.request(
        "textDocument/completion",
        json!({"textDocument": {"uri": program_uri}, "position": {"line": 1, "character": 2}}),
    );
    let labels: Vec<&str> = items.as_array().unwrap().iter().map(|i| i["label"].as_str().unwrap()).collect();
    for want in ["MOVE", "CLOSE", "END", "pin1", "hole2"] {
        assert!(labels.contains(&want), "{want} in {labels:?}");
    }

    // The world file opened with an error: its own diagnostics; the
    // program, which reads the open copy, is told again.
    let broken =
        std::fs::read_to_string(&world).unwrap().replacen("position = [300, -80, 40]", "position = [300, -80]", 1);
    let wdoc = json!({"uri": world_uri, "languageId": "toml", "version": 1, "text": broken});
    c.notify("textDocument/didOpen", json!({"textDocument": wdoc}));
    let wdiags = c.diagnostics(&world_uri);
    assert!(!wdiags.is_empty(), "{wdiags:?}");
    assert_eq!(wdiags[0]["range"]["start"]["line"], 16, "{wdiags:?}");
    // Its errors are shown there, not repeated in the program.
    assert_eq!(c.diagnostics(&program_uri), Vec::<Value>::new());

    // A request it does not know, and one with bad parameters: errors.
    c.send(json!({"jsonrpc": "2.0", "id": 90, "method": "rhino/bogus", "params": {}}));
    c.send(json!({"jsonrpc": "2.0", "id": 91, "method": "textDocument/hover", "params": {"nonsense": 1}}));
    for id in [90, 91] {
        let m = loop {
            let m = c.next();
            if m["id"] == id {
                break m;
            }
        };
        assert!(m["error"]["code"].is_i64(), "{m}");
    }

    assert_eq!(c.request("shutdown", Value::Null), Value::Null);
    c.notify("exit", Value::Null);
    let status = c.child.wait().unwrap();
    assert!(status.success(), "{status}");
}

/// A Content-Length past any buffer (18446744073709551615, 10^12) is not
/// allocated: the server reads as far as the input goes, and when the
/// pipe closes it exits (status 1: no shutdown), no panic, no abort.
#[test]
fn a_length_past_any_buffer_ends_with_the_input_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    for n in ["18446744073709551615", "1000000000000"] {
        let mut c = Client::start(dir.path());
        c.raw(format!("Content-Length: {n}\r\n\r\n{{\"jsonrpc\": \"2.0\"}}").as_bytes());
        c.stdin = None;
        let (status, err) = c.exited();
        assert_eq!(status.code(), Some(1), "{n}: {err}");
        assert!(err.contains("the input ended inside a message"), "{n}: {err}");
        assert!(!err.contains("panicked"), "{n}: {err}");
    }
}

/// Malformed messages are answered as JSON-RPC says (ParseError with id
/// null, InvalidRequest with the id when there is one) and the server goes
/// on; a message over 64 MiB is skipped by exactly its bytes, and said; an
/// `exit` ends it while the pipe stays open.
#[test]
fn malformed_messages_are_answered_and_the_server_serves_on() {
    let dir = tempfile::tempdir().unwrap();
    let mut c = Client::start(dir.path());
    c.initialize();
    let hover = json!({"textDocument": {"uri": "file:///nowhere.rpl"}, "position": {"line": 0, "character": 0}});

    let frame = |body: &str| format!("Content-Length: {}\r\n\r\n{body}", body.len());
    let cases: [(String, i64, Value); 5] = [
        (frame("{bad"), -32700, Value::Null),
        (frame("\"just a string\""), -32600, Value::Null),
        (frame(r#"{"jsonrpc": "2.0", "id": 7, "method": 5}"#), -32600, json!(7)),
        (frame(r#"{"jsonrpc": "2.0", "id": "x", "params": {}}"#), -32600, json!("x")),
        ("Content-Length: twelve\r\n\r\n{}".to_string(), -32700, Value::Null),
    ];
    for (bytes, code, id) in cases {
        c.raw(bytes.as_bytes());
        let m = c.next_other();
        assert_eq!(m["error"]["code"], code, "{bytes:?}: {m}");
        assert_eq!(m["id"], id, "{bytes:?}: {m}");
        // Still serving.
        assert_eq!(c.request("textDocument/hover", hover.clone()), Value::Null, "after {bytes:?}");
    }

    let over = (64 << 20) + 1;
    c.raw(format!("Content-Length: {over}\r\n\r\n").as_bytes());
    let chunk = vec![b' '; 1 << 20];
    for _ in 0..64 {
        c.raw(&chunk);
    }
    c.raw(b" ");
    let m = c.next_other();
    assert_eq!(m["method"], "window/showMessage", "{m}");
    assert!(m["params"]["message"].as_str().unwrap().contains(&over.to_string()), "{m}");
    assert_eq!(c.request("textDocument/hover", hover), Value::Null);

    // `exit` without `shutdown`: status 1, and it does not wait for the pipe.
    c.notify("exit", Value::Null);
    let (status, err) = c.exited();
    assert_eq!(status.code(), Some(1), "{err}");
}

/// The client's pipe closing ends the server, initialized or not.
#[test]
fn a_closed_pipe_ends_the_server() {
    let dir = tempfile::tempdir().unwrap();
    for initialized in [false, true] {
        let mut c = Client::start(dir.path());
        if initialized {
            c.initialize();
        }
        c.stdin = None;
        let (status, err) = c.exited();
        assert_eq!(status.code(), Some(1), "{err}");
        assert!(err.contains("without `shutdown`"), "{err}");
    }
}

/// A 50 MB document is taken quickly and in bounded memory: kept, and
/// not checked (one warning says so); the server answers on.
#[test]
fn a_huge_document_is_not_checked_as_it_is_edited() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path().canonicalize().unwrap();
    let program = dir.join("huge.rpl");
    let program_uri = uri(&program);
    let mut c = Client::start(&dir);
    c.initialize();
    let text = "MOVE pin1\n".repeat(5_000_000);
    let start = std::time::Instant::now();
    let doc = json!({"uri": program_uri, "languageId": "rpl", "version": 1, "text": text});
    c.notify("textDocument/didOpen", json!({"textDocument": doc}));
    let diags = c.diagnostics(&program_uri);
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["severity"], 2, "{diags:?}");
    assert!(diags[0]["message"].as_str().unwrap().contains("not checked"), "{diags:?}");
    assert!(start.elapsed() < Duration::from_secs(10), "{:?}", start.elapsed());
    let status = std::fs::read_to_string(format!("/proc/{}/status", c.child.id())).unwrap();
    let peak_kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .map(|v| v.trim().trim_end_matches("kB").trim().parse().unwrap())
        .unwrap();
    assert!(peak_kb < 400 << 10, "peak {peak_kb} kB");
    assert_eq!(c.request("shutdown", Value::Null), Value::Null);
    c.notify("exit", Value::Null);
    let (status, err) = c.exited();
    assert!(status.success(), "{err}");
}

/// A real client, where one is installed: Neovim (0.7 or later, headless)
/// starts `rhino lsp`, shows its diagnostic, and stops it with `shutdown`
/// and `exit` (status 0).
#[test]
fn neovim_shows_the_diagnostics_and_stops_the_server() {
    if Command::new("nvim").arg("--version").output().is_err() {
        eprintln!("nvim is not installed: skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path().canonicalize().unwrap();
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/pins.world.toml"), dir.join("cell.world.toml"))
        .unwrap();
    std::fs::write(dir.join("cell.rpl"), "1 MOVE PIN9 APPROACH\n2 END\n").unwrap();
    let script = r#"
local out = assert(io.open('out.txt', 'w'))
vim.cmd('edit cell.rpl')
local exited = nil
local id = vim.lsp.start_client({
  name = 'rhino', cmd = { vim.env.RHINO, 'lsp' }, root_dir = vim.fn.getcwd(),
  on_exit = function(code, signal) exited = code end,
})
vim.lsp.buf_attach_client(0, id)
vim.wait(20000, function() return #vim.diagnostic.get(0) > 0 end, 50)
for _, d in ipairs(vim.diagnostic.get(0)) do
  out:write(string.format('diagnostic %d:%d %s\n', d.lnum, d.col, tostring(d.code)))
end
vim.lsp.stop_client(id)
vim.wait(20000, function() return exited ~= nil end, 50)
out:write('exit ' .. tostring(exited) .. '\n')
out:close()
vim.cmd('qa!')
"#;
    std::fs::write(dir.join("t.lua"), script).unwrap();
    let status = Command::new("nvim")
        .args(["--headless", "--clean", "-u", "NONE", "-c", "luafile t.lua"])
        .current_dir(&dir)
        .env("RHINO", env!("CARGO_BIN_EXE_rhino"))
        .env("XDG_CACHE_HOME", &dir)
        .env("XDG_STATE_HOME", &dir)
        .stdin(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "{status}");
    let out = std::fs::read_to_string(dir.join("out.txt")).unwrap();
    assert_eq!(out, "diagnostic 0:7 E0401\nexit 0\n");
}
