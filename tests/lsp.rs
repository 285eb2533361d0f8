//! `rhino lsp` driven over its standard input and output by a scripted
//! client, as an editor drives it: initialize, open a program with an
//! error, read the diagnostics, fix it, read none, hover, go to a frame's
//! definition, complete, open a broken world file, shut down.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use serde_json::{Value, json};

struct Client {
    child: Child,
    stdin: ChildStdin,
    messages: mpsc::Receiver<Value>,
    next_id: i64,
}

/// Reads framed messages off the server's output on a thread, so a
/// server that says nothing fails the test by a timeout, not a hang.
fn reader(stdout: ChildStdout) -> mpsc::Receiver<Value> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut r = BufReader::new(stdout);
        loop {
            let mut length = None;
            loop {
                let mut line = String::new();
                if r.read_line(&mut line).unwrap_or(0) == 0 {
                    return;
                }
                let line = line.trim_end();
                if line.is_empty() {
                    break;
                }
                if let Some(n) = line.strip_prefix("Content-Length: ") {
                    length = n.parse::<usize>().ok();
                }
            }
            let mut body = vec![0; length.expect("a Content-Length header")];
            r.read_exact(&mut body).unwrap();
            if tx.send(serde_json::from_slice(&body).unwrap()).is_err() {
                return;
            }
        }
    });
    rx
}

impl Client {
    fn start(dir: &std::path::Path) -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_rhino"))
            .arg("lsp")
            .current_dir(dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let (stdin, stdout) = (child.stdin.take().unwrap(), child.stdout.take().unwrap());
        Client { child, stdin, messages: reader(stdout), next_id: 1 }
    }

    fn send(&mut self, message: Value) {
        let body = message.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.stdin.flush().unwrap();
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request and waits for its response (skipping what comes first).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let m = self.next();
            if m["id"] == id && m.get("method").is_none() {
                assert!(m.get("error").is_none(), "{m}");
                return m["result"].clone();
            }
        }
    }

    fn next(&self) -> Value {
        self.messages.recv_timeout(Duration::from_secs(20)).expect("the server answers within 20 s")
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics(&self, uri: &str) -> Vec<Value> {
        loop {
            let m = self.next();
            if m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri {
                return m["params"]["diagnostics"].as_array().unwrap().clone();
            }
        }
    }
}

fn uri(path: &std::path::Path) -> String {
    format!("file://{}", path.display())
}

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
