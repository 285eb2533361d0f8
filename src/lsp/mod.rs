//! `rhino lsp`: a language server for task programs and world files, on
//! any `lsp_server::Connection` (standard input and output for an editor).
//! Entry: [`serve`].
//!
//! - `server`: the open documents and what each message does to them;
//!   diagnostics are `pipeline::run`'s, as `rhino check` gives them.
//! - `features`: diagnostics in the protocol's form; hover, definition
//!   and completion of frame names.
//! - `text`: UTF-16 positions and `file:` URIs.
//!
//! Documents are synchronized whole (a change sends the full text): the
//! files are small, and the pipeline reads a program whole anyway.

mod features;
mod server;
mod text;

use lsp_server::{Connection, Message, ProtocolError};
use lsp_types::{OneOf, ServerCapabilities, TextDocumentSyncCapability, TextDocumentSyncKind};

fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
        hover_provider: Some(lsp_types::HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        completion_provider: Some(lsp_types::CompletionOptions::default()),
        ..ServerCapabilities::default()
    }
}

/// Answers the client on `connection` until it shuts the server down (or
/// goes away). A message the server cannot read is answered with an error
/// or ignored, never a reason to stop.
pub fn serve(connection: &Connection) -> Result<(), ProtocolError> {
    let caps = serde_json::to_value(capabilities()).expect("capabilities serialize");
    connection.initialize(caps)?;
    let mut server = server::Server::default();
    for message in &connection.receiver {
        let replies: Vec<Message> = match message {
            Message::Request(r) => {
                if connection.handle_shutdown(&r)? {
                    return Ok(());
                }
                vec![server.request(r).into()]
            }
            Message::Notification(n) if n.method == "exit" => return Ok(()),
            Message::Notification(n) => server.notification(n).into_iter().map(Message::from).collect(),
            Message::Response(_) => vec![],
        };
        for reply in replies {
            // The client gone: nothing is left to answer.
            if connection.sender.send(reply).is_err() {
                return Ok(());
            }
        }
    }
    Ok(())
}
