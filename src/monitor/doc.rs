//! The world in memory: the world file's TOML text as a `toml_edit`
//! document, so `STORE` writes back a file it read with its comments and
//! layout, and the pipeline reads it through its `Files` like any file.
//! What the frames mean is the world parser's business (`crate::world`),
//! never this module's: here frames are only tables of keys.

use std::path::PathBuf;

use toml_edit::{DocumentMut, InlineTable, Item, Table, TableLike, Value};

use crate::name::key;
use crate::source::SourceMap;
use crate::world::{self, World};

#[derive(Clone, Debug)]
pub struct WorldDoc {
    /// Where it came from or goes: names it in diagnostics, and a robot
    /// profile it names is found relative to it.
    pub path: PathBuf,
    doc: DocumentMut,
}

/// The inside of an inline table, `position = [1, 2, 3], rpy = [0, 0, 0]`,
/// as its keys and values.
pub(crate) fn parse_form(form: &str) -> Result<InlineTable, String> {
    let example = "e.g. `position = [300, -80, 40], rpy = [180, 0, 0]` or `translate = [0, 0, -60]`";
    let doc: DocumentMut = format!("f = {{ {form} }}\n").parse().map_err(|e: toml_edit::TomlError| {
        format!("the form is not TOML key = value pairs: {}; {example}", e.message().trim())
    })?;
    match doc.get("f").and_then(Item::as_inline_table) {
        Some(t) if !t.is_empty() => Ok(t.clone()),
        _ => Err(format!("the form gives no keys; {example}")),
    }
}

impl WorldDoc {
    pub fn empty(path: PathBuf) -> WorldDoc {
        WorldDoc { path, doc: DocumentMut::new() }
    }

    /// The file's text as a document; `Err` with the TOML parser's message.
    pub fn parse(path: PathBuf, text: &str) -> Result<WorldDoc, String> {
        let doc = text.parse::<DocumentMut>().map_err(|e| {
            let at = e.span().map(|s| text[..s.start.min(text.len())].lines().count().max(1));
            format!(
                "{} is not valid TOML{}: {}",
                path.display(),
                at.map_or(String::new(), |l| format!(" (line {l})")),
                e.message().trim()
            )
        })?;
        Ok(WorldDoc { path, doc })
    }

    pub fn text(&self) -> String {
        self.doc.to_string()
    }

    /// The world parser's reading of the text, and its diagnostics.
    pub fn load(&self) -> (SourceMap, Option<World>, Vec<crate::diag::Diagnostic>) {
        let mut map = SourceMap::new();
        let (file, bad) = map.add(self.path.display().to_string(), self.text().into_bytes());
        if let Some(d) = bad {
            return (map, None, vec![d]);
        }
        let (w, diags) = world::load(&map, file);
        (map, w, diags.0)
    }

    fn frames(&self) -> Option<&dyn TableLike> {
        self.doc.get("frames").and_then(Item::as_table_like)
    }

    /// The frames' names as written, in file order.
    pub fn names(&self) -> Vec<String> {
        self.frames().map(|t| t.iter().map(|(k, _)| k.to_string()).collect()).unwrap_or_default()
    }

    /// The frame's name as written, names ignoring case.
    pub fn find(&self, name: &str) -> Option<String> {
        self.names().into_iter().find(|n| key(n) == key(name))
    }

    fn frame(&self, name: &str) -> Option<&dyn TableLike> {
        self.frames()?.get(&self.find(name)?)?.as_table_like()
    }

    /// `position = [300, -80, 40], rpy = [180, 0, 0]`: a frame's keys as
    /// NEW and ADJUST take them.
    pub fn form_text(&self, name: &str) -> Option<String> {
        let t = self.frame(name)?;
        Some(t.iter().map(|(k, v)| format!("{k} = {}", v.to_string().trim())).collect::<Vec<_>>().join(", "))
    }

    /// The names in a frame's `define`, if it has one (`mid` left out).
    pub fn define_of(&self, name: &str) -> Vec<String> {
        let text = self.frame(name).and_then(|t| t.get("define")).and_then(Item::as_str).unwrap_or("");
        text.split_whitespace().filter(|w| !w.eq_ignore_ascii_case("mid")).map(str::to_string).collect()
    }

    fn frames_mut(&mut self) -> &mut dyn TableLike {
        if self.doc.get("frames").and_then(Item::as_table_like).is_none() {
            let mut t = Table::new();
            // `[frames.x]` headers only, no empty `[frames]`.
            t.set_implicit(true);
            self.doc.insert("frames", Item::Table(t));
        }
        self.doc["frames"].as_table_like_mut().expect("made a table above")
    }

    /// A new frame `[frames.NAME]` with these keys, after the others.
    pub fn insert(&mut self, name: &str, form: &InlineTable) {
        let mut t = Table::new();
        for (k, v) in form.iter() {
            t.insert(k, Item::Value(plain(v)));
        }
        self.frames_mut().insert(name, Item::Table(t));
    }

    /// Sets the keys of `form` in frame `name`, first removing the keys of
    /// any other form it had: `translate` replaces `position` + `rpy`,
    /// `position` alone keeps `rpy`.
    pub fn adjust(&mut self, name: &str, form: &InlineTable) {
        let keep: Vec<&str> =
            form.iter().flat_map(|(k, _)| world::form_keys(k).unwrap_or(&[]).iter().copied()).collect();
        let Some(written) = self.find(name) else { return };
        let Some(t) = self.frames_mut().get_mut(&written).and_then(Item::as_table_like_mut) else { return };
        let old: Vec<String> = t.iter().map(|(k, _)| k.to_string()).collect();
        let doomed: Vec<&String> =
            old.iter().filter(|k| !keep.contains(&k.as_str()) && form.get(k).is_none()).collect();
        // A comment above the form replaced stays above the form that replaces it.
        let comment = doomed.first().and_then(|k| t.key(k)).map(|k| k.leaf_decor().clone());
        for k in &doomed {
            t.remove(k);
        }
        for (k, v) in form.iter() {
            match t.get_mut(k) {
                // In place, so a comment after the value stays.
                Some(Item::Value(old)) => {
                    let decor = old.decor().clone();
                    *old = plain(v);
                    *old.decor_mut() = decor;
                }
                _ => {
                    t.insert(k, Item::Value(plain(v)));
                }
            }
        }
        if let (Some(decor), Some((first, _))) = (comment, form.iter().next())
            && let Some(mut key) = t.key_mut(first)
        {
            *key.leaf_decor_mut() = decor;
        }
    }

    pub fn remove(&mut self, name: &str) -> bool {
        match self.find(name) {
            Some(written) => self.frames_mut().remove(&written).is_some(),
            None => false,
        }
    }
}

/// A value without the spaces it had inside the inline table.
fn plain(v: &Value) -> Value {
    let mut v = v.clone();
    v.decor_mut().clear();
    v
}
