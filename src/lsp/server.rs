//! The server's state: the open documents, and what each message does to
//! them. Programs (`.rpl`) are checked by `pipeline::run` exactly as `rhino
//! check` checks them, with the world file found the same way (beside the
//! program); its `Files` serves open documents from memory and the rest
//! from the disk, so an unsaved world file counts. A world file
//! (`*.world.toml`) that is open gets its own diagnostics, from a run of
//! an empty program against it (the world's and its robot profile's).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lsp_server::{Notification, Request, RequestId, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, Notification as _, PublishDiagnostics,
};
use lsp_types::request::{Completion, GotoDefinition, HoverRequest, Request as _};
use lsp_types::{
    CompletionParams, CompletionResponse, Diagnostic, DidChangeTextDocumentParams, DidCloseTextDocumentParams,
    DidOpenTextDocumentParams, GotoDefinitionParams, GotoDefinitionResponse, HoverParams, PublishDiagnosticsParams,
    Uri,
};

use super::features::{self, WorldText};
use super::text::{path_of, uri_of};
use crate::pipeline::{self, Options, Source};

/// The largest document checked (open, or read from the disk for a
/// run): a check runs on every change, and its time and memory grow with
/// the text. A larger document is kept (hover and definition work on it)
/// and gets one warning instead; `rhino check` checks files up to 64 MiB.
pub(crate) const MAX_CHECKED_BYTES: usize = 1 << 20;

/// Why a file is not checked: its size.
fn too_large(bytes: usize) -> String {
    format!(
        "{bytes} bytes are more than the language server checks as a file is edited ({} MiB): `rhino check` checks it",
        MAX_CHECKED_BYTES >> 20
    )
}

struct Doc {
    uri: Uri,
    text: String,
    version: i32,
    /// The diagnostics last published for it: hover explains their codes.
    diagnostics: Vec<Diagnostic>,
}

#[derive(Default)]
pub(crate) struct Server {
    /// By path (see `text::path_of`), as the pipeline asks for files.
    docs: BTreeMap<PathBuf, Doc>,
}

fn is_world(path: &Path) -> bool {
    path.to_string_lossy().ends_with(".world.toml")
}

fn is_program(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("rpl"))
}

impl Server {
    /// A document's text: the open one, else the file's.
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        match self.docs.get(path) {
            Some(doc) if doc.text.len() > MAX_CHECKED_BYTES => {
                Err(std::io::Error::new(std::io::ErrorKind::InvalidData, too_large(doc.text.len())))
            }
            Some(doc) => Ok(doc.text.clone().into_bytes()),
            None => rhino_drive::read_regular(path, MAX_CHECKED_BYTES as u64),
        }
    }

    /// The world file of a program, open or on the disk.
    fn world_of(&self, program: &Path) -> Option<WorldText> {
        let path = pipeline::beside(program, "world.toml");
        let text = String::from_utf8(self.read(&path).ok()?).ok()?;
        Some(WorldText { uri: uri_of(&path)?, text })
    }

    /// Runs the pipeline on `program`; the diagnostics for the document
    /// `own`. Those of other open files are theirs to show (world files
    /// are checked on their own); those of a file not open go at the top
    /// of `own`.
    fn check(&self, program: Source, opts: &Options, own: &Path) -> Vec<Diagnostic> {
        let mut files = |p: &Path| self.read(p);
        let checked = program.path.display().to_string();
        let source = program;
        let outcome = match pipeline::run(source, &mut files, opts) {
            Ok(o) => o,
            // A named file that cannot be read: said where the run starts.
            Err(e) => {
                return vec![Diagnostic {
                    message: e.to_string(),
                    severity: Some(lsp_types::DiagnosticSeverity::ERROR),
                    source: Some("rhino".into()),
                    ..Diagnostic::default()
                }];
            }
        };
        let own = own.display().to_string();
        let mut out = Vec::new();
        for d in &outcome.diags {
            let placed = features::diagnostic(&outcome.map, d);
            match placed.file {
                Some(f) if f == own => out.push(placed.diagnostic),
                Some(f) if f == checked || self.docs.contains_key(Path::new(&f)) => {}
                Some(f) => out.push(features::elsewhere(&f, placed.diagnostic)),
                // Of the program as a whole: shown only if it is the document.
                None if checked == own => out.push(placed.diagnostic),
                None => {}
            }
        }
        out
    }

    /// Publishes `path`'s diagnostics, and keeps them for hover.
    fn publish(&mut self, path: &Path) -> Option<Notification> {
        let diagnostics = self.diagnostics_of(path)?;
        let doc = self.docs.get_mut(path)?;
        doc.diagnostics = diagnostics.clone();
        let params = PublishDiagnosticsParams { uri: doc.uri.clone(), diagnostics, version: Some(doc.version) };
        Some(Notification::new(PublishDiagnostics::METHOD.into(), params))
    }

    /// An open document's diagnostics; `None` for a file neither a program nor a world.
    fn diagnostics_of(&self, path: &Path) -> Option<Vec<Diagnostic>> {
        let doc = self.docs.get(path)?;
        let diagnostics = if (is_program(path) || is_world(path)) && doc.text.len() > MAX_CHECKED_BYTES {
            vec![Diagnostic {
                message: format!("not checked: {}", too_large(doc.text.len())),
                severity: Some(lsp_types::DiagnosticSeverity::WARNING),
                source: Some("rhino".into()),
                ..Diagnostic::default()
            }]
        } else if is_program(path) {
            let program = Source { path: path.to_path_buf(), bytes: doc.text.clone().into_bytes() };
            self.check(program, &Options::default(), path)
        } else if is_world(path) {
            // An empty program (of no folder) against this world: its
            // errors, and those of the robot profile it names.
            let program = Source { path: "<world check>".into(), bytes: Vec::new() };
            self.check(program, &Options { world: Some(path.to_path_buf()), ..Options::default() }, path)
        } else {
            return None;
        };
        Some(diagnostics)
    }

    /// The diagnostics to publish after `path` changed: its own, and for a
    /// world file, those of every open program (which may read it).
    fn republish(&mut self, path: &Path) -> Vec<Notification> {
        let mut out: Vec<Notification> = self.publish(path).into_iter().collect();
        if is_world(path) {
            let programs: Vec<PathBuf> = self.docs.keys().filter(|p| is_program(p)).cloned().collect();
            out.extend(programs.iter().filter_map(|p| self.publish(p)));
        }
        out
    }

    pub(crate) fn notification(&mut self, n: Notification) -> Vec<Notification> {
        match n.method.as_str() {
            DidOpenTextDocument::METHOD => {
                let Ok(p) = serde_json::from_value::<DidOpenTextDocumentParams>(n.params) else { return vec![] };
                let path = path_of(&p.text_document.uri);
                let doc = Doc {
                    uri: p.text_document.uri,
                    text: p.text_document.text,
                    version: p.text_document.version,
                    diagnostics: Vec::new(),
                };
                self.docs.insert(path.clone(), doc);
                self.republish(&path)
            }
            DidChangeTextDocument::METHOD => {
                let Ok(p) = serde_json::from_value::<DidChangeTextDocumentParams>(n.params) else { return vec![] };
                let path = path_of(&p.text_document.uri);
                let Some(doc) = self.docs.get_mut(&path) else { return vec![] };
                // Full synchronization: the last change is the whole text.
                if let Some(change) = p.content_changes.into_iter().next_back() {
                    doc.text = change.text;
                }
                doc.version = p.text_document.version;
                self.republish(&path)
            }
            DidCloseTextDocument::METHOD => {
                let Ok(p) = serde_json::from_value::<DidCloseTextDocumentParams>(n.params) else { return vec![] };
                let path = path_of(&p.text_document.uri);
                let Some(doc) = self.docs.remove(&path) else { return vec![] };
                // Its diagnostics go with it; programs read the disk's copy now.
                let clear = PublishDiagnosticsParams { uri: doc.uri, diagnostics: vec![], version: None };
                let mut out = vec![Notification::new(PublishDiagnostics::METHOD.into(), clear)];
                if is_world(&path) {
                    out.extend(self.republish(&path));
                }
                out
            }
            _ => vec![],
        }
    }

    pub(crate) fn request(&self, r: Request) -> Response {
        let invalid = |id: RequestId, e: serde_json::Error| {
            Response::new_err(id, lsp_server::ErrorCode::InvalidParams as i32, e.to_string())
        };
        let id = r.id.clone();
        match r.method.as_str() {
            HoverRequest::METHOD => match serde_json::from_value::<HoverParams>(r.params) {
                Ok(p) => {
                    let at = p.text_document_position_params;
                    let shown = self.docs.get(&path_of(&at.text_document.uri)).map_or(&[][..], |d| &d.diagnostics);
                    let explained = features::explain(shown, at.position);
                    let frame = self.at(&at.text_document.uri, |text, w| features::hover(text, at.position, w));
                    Response::new_ok(id, features::joined(explained, frame))
                }
                Err(e) => invalid(id, e),
            },
            GotoDefinition::METHOD => match serde_json::from_value::<GotoDefinitionParams>(r.params) {
                Ok(p) => {
                    let at = p.text_document_position_params;
                    let found = self.at(&at.text_document.uri, |text, w| features::definition(text, at.position, w));
                    Response::new_ok(id, found.map(GotoDefinitionResponse::Scalar))
                }
                Err(e) => invalid(id, e),
            },
            Completion::METHOD => match serde_json::from_value::<CompletionParams>(r.params) {
                Ok(p) => {
                    let path = path_of(&p.text_document_position.text_document.uri);
                    let world = self.world_of(&path);
                    Response::new_ok(id, CompletionResponse::Array(features::completion(world.as_ref())))
                }
                Err(e) => invalid(id, e),
            },
            _ => {
                Response::new_err(id, lsp_server::ErrorCode::MethodNotFound as i32, format!("no method `{}`", r.method))
            }
        }
    }

    /// `f` of an open program's text and its world file; `None` (the
    /// protocol's null) when either is missing.
    fn at<T>(&self, uri: &Uri, f: impl FnOnce(&str, &WorldText) -> Option<T>) -> Option<T> {
        let path = path_of(uri);
        let doc = self.docs.get(&path).filter(|_| is_program(&path))?;
        f(&doc.text, &self.world_of(&path)?)
    }
}
