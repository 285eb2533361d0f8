//! The language server on a long program in a work cell, as an editor
//! drives it: a 10,006-line program that carries a pin into its hole and
//! back 667 times, in `examples/pins_straight.world.toml` with its
//! objects. Opened, it is clean; an edited line gets its diagnostic at
//! that line, and the edit undone clears it. Each edit's round trip, from
//! the change sent to its diagnostics read, is printed: the README's
//! figure is `cargo test --release --test lsp_timing -- --nocapture`
//! (no time is asserted).

mod lsp_client;

use std::time::Instant;

use lsp_client::{Client, uri};
use serde_json::json;

const PASS: &str = "MOVE PIN1 APPROACH\nMOVES PIN1 GRASP\nCLOSE 30\nMOVES PIN1 DEPART\nMOVE HOLE1 APPROACH\n\
    MOVES HOLE1 INSERT\nOPEN\nMOVES HOLE1 DEPART\nMOVES HOLE1 INSERT\nCLOSE 30\nMOVES HOLE1 DEPART\n\
    MOVE PIN1 APPROACH\nMOVES PIN1 GRASP\nOPEN\nMOVES PIN1 DEPART\n";

#[test]
fn a_ten_thousand_line_program_in_a_cell_is_checked_at_each_edit() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path().canonicalize().unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    std::fs::copy(format!("{root}/examples/pins_straight.world.toml"), dir.join("long.world.toml")).unwrap();
    let program = dir.join("long.rpl");
    let program_uri = uri(&program);
    let text = format!("{}END\n", PASS.repeat(667));
    assert_eq!(text.lines().count(), 10_006);
    let mut c = Client::start(&dir);
    c.initialize();
    let opened = Instant::now();
    let doc = json!({"uri": program_uri, "languageId": "rpl", "version": 1, "text": text});
    c.notify("textDocument/didOpen", json!({"textDocument": doc}));
    let diags = c.diagnostics(&program_uri);
    assert!(diags.is_empty(), "{diags:?}");
    eprintln!("opened: diagnostics in {:.1} ms", opened.elapsed().as_secs_f64() * 1e3);
    // The second line of the 334th pass (line 4,997; 4,996 from 0): `MOVES
    // PIN1 GRASP`, made a frame nobody defined, then put back.
    let line = 15 * 333 + 1;
    assert_eq!(text.lines().nth(line), Some("MOVES PIN1 GRASP"));
    let mut times = Vec::new();
    for (version, (to, errors)) in
        [("MOVES PIN9 GRASP", 1), ("MOVES PIN1 GRASP", 0)].iter().cycle().take(10).enumerate()
    {
        // The server takes each change whole (full sync), as editors send it.
        let mut lines: Vec<&str> = text.lines().collect();
        lines[line] = to;
        let edit = json!({"text": lines.join("\n") + "\n"});
        let params = json!({"textDocument": {"uri": program_uri, "version": version + 2}, "contentChanges": [edit]});
        let sent = Instant::now();
        c.notify("textDocument/didChange", params);
        let diags = c.diagnostics(&program_uri);
        times.push(sent.elapsed().as_secs_f64() * 1e3);
        let errors_at: Vec<u64> = diags
            .iter()
            .filter(|d| d["severity"] == 1)
            .map(|d| d["range"]["start"]["line"].as_u64().unwrap())
            .collect();
        assert_eq!(errors_at.len(), *errors, "{to}: {diags:?}");
        assert!(errors_at.iter().all(|&l| l == line as u64), "{to}: {diags:?}");
    }
    times.sort_by(f64::total_cmp);
    eprintln!(
        "an edit of line {}: diagnostics in {:.1} ms (median of {}; {:.1} to {:.1})",
        line + 1,
        times[times.len() / 2],
        times.len(),
        times[0],
        times[times.len() - 1]
    );
    assert_eq!(c.request("shutdown", serde_json::Value::Null), serde_json::Value::Null);
    c.notify("exit", serde_json::Value::Null);
    let (status, err) = c.exited();
    assert!(status.success(), "{err}");
}
