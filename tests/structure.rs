//! The house's structure: no module of a crate imports, through others,
//! one that imports it (no circle), so each can be read and changed
//! knowing only what it uses. A module's path is its file's; a reference
//! is every `crate::…` and `super::…` path in its code (comments and the
//! `#[cfg(test)]` module at its end left out), to the deepest module the
//! path names. A module's own ancestors and descendants are not edges:
//! a child uses what its parent holds, and a parent declares its children.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Every module of the crate whose root folder is `root`, by path
/// (`tui/state`; the root is ``), with its code.
fn modules(root: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(root).unwrap().with_extension("");
            let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
            if matches!(parts.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                parts.pop();
            }
            out.insert(parts.join("/"), code(&std::fs::read_to_string(&path).unwrap()));
        }
    }
    out
}

/// The text less its comments and its test module.
fn code(text: &str) -> String {
    let body = match text.find("#[cfg(test)]\nmod tests") {
        Some(at) => &text[..at],
        None => text,
    };
    body.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n")
}

/// The modules `code` of module `at` refers to.
fn references(modules: &BTreeMap<String, String>, at: &str, code: &str) -> BTreeSet<String> {
    let here: Vec<&str> = if at.is_empty() { Vec::new() } else { at.split('/').collect() };
    let mut out = BTreeSet::new();
    let words: Vec<&str> = code.split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).collect();
    for word in words {
        let segs: Vec<&str> = word.split("::").collect();
        let (mut base, rest) = match segs.first() {
            Some(&"crate") => (Vec::new(), &segs[1..]),
            Some(&"super") => {
                let ups = segs.iter().take_while(|s| **s == "super").count();
                (here[..here.len().saturating_sub(ups)].to_vec(), &segs[ups..])
            }
            _ => continue,
        };
        base.extend(rest.iter().copied().filter(|s| !s.is_empty()));
        let target = (1..=base.len()).rev().map(|k| base[..k].join("/")).find(|m| modules.contains_key(m));
        if let Some(t) = target {
            let related = t == at || at.starts_with(&format!("{t}/")) || t.starts_with(&format!("{at}/"));
            if !related {
                out.insert(t);
            }
        }
    }
    out
}

/// Each circle (a strongly connected set of two or more modules), as one
/// of its cycles written out.
fn circles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<String> {
    // Two modules are in one circle when each reaches the other.
    let reach = |from: &str| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.to_string()];
        while let Some(m) = stack.pop() {
            for n in edges.get(&m).into_iter().flatten() {
                if seen.insert(n.clone()) {
                    stack.push(n.clone());
                }
            }
        }
        seen
    };
    let mut out = Vec::new();
    let mut placed = BTreeSet::new();
    for m in edges.keys() {
        if placed.contains(m) || !reach(m).contains(m) {
            continue;
        }
        let members: Vec<&String> = edges.keys().filter(|n| reach(m).contains(*n) && reach(n).contains(m)).collect();
        placed.extend(members.iter().map(|s| (*s).clone()));
        out.push(members.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(" ⇄ "));
    }
    out
}

#[test]
fn no_crate_has_a_circle_of_imports() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut found = Vec::new();
    for krate in ["src", "crates/rhino-drive/src", "crates/rhino-play/src"] {
        let modules = modules(&root.join(krate));
        assert!(modules.len() > 5, "{krate}: {} modules", modules.len());
        let edges: BTreeMap<String, BTreeSet<String>> =
            modules.iter().map(|(m, code)| (m.clone(), references(&modules, m, code))).collect();
        found.extend(circles(&edges).into_iter().map(|c| format!("{krate}: {c}")));
    }
    assert!(found.is_empty(), "modules that import each other, through others or not:\n{}", found.join("\n"));
}

/// The reader of references itself: a circle put in is found.
#[test]
fn a_circle_is_found() {
    let modules: BTreeMap<String, String> = [
        ("a".to_string(), "use crate::b::Thing;".to_string()),
        ("b".to_string(), "fn f() { crate::c::g() }".to_string()),
        ("c".to_string(), "fn h() {} // crate::a in a comment".to_string()),
        ("c/d".to_string(), "use super::super::a::X;".to_string()),
        ("d".to_string(), String::new()),
    ]
    .into_iter()
    .map(|(m, text)| (m, code(&text)))
    .collect();
    let edges: BTreeMap<String, BTreeSet<String>> =
        modules.iter().map(|(m, code)| (m.clone(), references(&modules, m, code))).collect();
    assert_eq!(edges["a"], ["b".to_string()].into());
    assert_eq!(edges["c"], BTreeSet::new(), "a comment is no reference");
    assert_eq!(edges["c/d"], ["a".to_string()].into(), "`super::super` of `c/d` is the root");
    let mut with_circle = edges.clone();
    with_circle.get_mut("c").unwrap().insert("a".to_string());
    assert_eq!(circles(&edges), Vec::<String>::new());
    assert_eq!(circles(&with_circle), vec!["a ⇄ b ⇄ c".to_string()]);
}

/// The files outside a controller's own that name one (`Mark3`, `Mark4`:
/// a match on the kind, a choice of its module), as ARCHITECTURE.md's
/// "A new controller backend" lists them. A new controller adds an arm at
/// each; a file that starts to name a controller must be added there, so
/// that the recipe stays true.
const NAMING_A_CONTROLLER: &[&str] = &[
    "crates/rhino-drive/src/builtin.rs",
    "crates/rhino-drive/src/controller/mod.rs",
    "crates/rhino-drive/src/profile.rs",
    "crates/rhino-play/src/lib.rs",
    "crates/rhino-play/src/pendant.rs",
    "crates/rhino-play/src/session/mod.rs",
    "crates/rhino-play/src/session/probe.rs",
    "crates/rhino-play/src/session/ready.rs",
    "src/cli/virtual_mark3.rs",
    "src/main.rs",
    "src/robot/check.rs",
];

/// A controller's own files: its protocol and execution in rhino-drive,
/// its ways in the player, its virtual controller.
fn own(path: &str) -> bool {
    let name = path.rsplit('/').next().unwrap_or("");
    name.starts_with("mark3") || name.starts_with("mark4") || path.contains("/mark3/") || path.contains("/mark4/")
}

/// Every `.rs` file under `dir`, by its path from `root`.
fn files(root: &Path, dir: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![root.join(dir)];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path.strip_prefix(root).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    out
}

#[test]
fn the_files_that_name_a_controller_are_those_the_recipe_lists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut naming = BTreeSet::new();
    for dir in ["src", "crates/rhino-drive/src", "crates/rhino-play/src"] {
        for file in files(root, dir) {
            let text = code(&std::fs::read_to_string(root.join(&file)).unwrap());
            let mut words = text.split(|c: char| !c.is_alphanumeric() && c != '_');
            if words.any(|w| w == "Mark3" || w == "Mark4") && !own(&file) {
                naming.insert(file);
            }
        }
    }
    let listed: BTreeSet<String> = NAMING_A_CONTROLLER.iter().map(|s| s.to_string()).collect();
    assert_eq!(naming, listed, "the files outside a controller's own that name one");
    let recipe = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let recipe = &recipe[recipe.find("### A new controller backend").expect("the recipe")..];
    for f in NAMING_A_CONTROLLER {
        let short = f.trim_start_matches("crates/rhino-drive/").trim_start_matches("crates/rhino-play/");
        assert!(recipe.contains(f) || recipe.contains(short), "ARCHITECTURE.md's recipe does not name {f}");
    }
}
