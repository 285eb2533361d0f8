//! `rhino lsp`: a language server for task programs and world files, on
//! any `lsp_server::Connection` (standard input and output for an editor).
//! Entry: [`serve`].
//!
//! - `server`: the open documents and what each message does to them;
//!   diagnostics are `pipeline::run`'s, as `rhino check` gives them.
//! - `features`: diagnostics in the protocol's form; hover on a diagnostic
//!   (its code's documentation, as `rhino explain` prints it); hover,
//!   definition and completion of frame names.
//! - `text`: UTF-16 positions and `file:` URIs.
//! - `transport`: the wire (`rhino lsp` on standard input and output): a
//!   bounded reader of framed messages that answers what it cannot read
//!   and goes on, and a writer; [`transport::connect`].
//!
//! Documents are synchronized whole (a change sends the full text): the
//! files are small, and the pipeline reads a program whole anyway. One
//! over `server::MAX_CHECKED_BYTES` is kept but not checked.

mod features;
mod server;
mod text;
pub mod transport;

use lsp_server::{Connection, ErrorCode, Message, Response};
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

/// How the server came to stop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The client sent `exit`.
    Exit { shut_down: bool },
    /// The connection ended (the client's pipe closed) without `exit`.
    Closed { shut_down: bool },
}

impl Stop {
    /// The protocol's exit status: 0 if `shutdown` came first, else 1.
    pub fn success(self) -> bool {
        matches!(self, Stop::Exit { shut_down: true } | Stop::Closed { shut_down: true })
    }
}

/// Where the conversation is: before `initialize`, serving, or shut down
/// (every request an error until `exit`).
#[derive(PartialEq)]
enum Phase {
    Waiting,
    Serving,
    ShutDown,
}

/// Answers the client on `connection` until it sends `exit` or the
/// connection ends. A message the server cannot read is answered with an
/// error or ignored, never a reason to stop; the phases are the
/// protocol's: before `initialize` a request is answered
/// ServerNotInitialized and a notification dropped; after `shutdown`
/// a request is answered InvalidRequest.
pub fn serve(connection: &Connection) -> Stop {
    let mut server = server::Server::default();
    let mut phase = Phase::Waiting;
    let shut = |phase: &Phase| *phase == Phase::ShutDown;
    for message in &connection.receiver {
        let replies: Vec<Message> = match message {
            Message::Notification(n) if n.method == "exit" => return Stop::Exit { shut_down: shut(&phase) },
            Message::Request(r) => {
                let id = r.id.clone();
                let refuse = |code: ErrorCode, why: &str| vec![Response::new_err(id.clone(), code as i32, why.into())];
                let reply = match (&phase, r.method.as_str()) {
                    (Phase::Waiting, "initialize") => {
                        phase = Phase::Serving;
                        let caps = serde_json::to_value(capabilities()).expect("capabilities serialize");
                        vec![Response::new_ok(r.id, serde_json::json!({ "capabilities": caps }))]
                    }
                    (Phase::Waiting, _) => refuse(ErrorCode::ServerNotInitialized, "the server waits for `initialize`"),
                    (Phase::Serving, "initialize") => refuse(ErrorCode::InvalidRequest, "the server is initialized"),
                    (Phase::Serving, "shutdown") => {
                        phase = Phase::ShutDown;
                        vec![Response::new_ok(r.id, ())]
                    }
                    (Phase::Serving, _) => vec![server.request(r)],
                    (Phase::ShutDown, _) => {
                        refuse(ErrorCode::InvalidRequest, "the server is shut down: `exit` is next")
                    }
                };
                reply.into_iter().map(Message::from).collect()
            }
            Message::Notification(n) if phase == Phase::Serving => {
                server.notification(n).into_iter().map(Message::from).collect()
            }
            Message::Notification(_) | Message::Response(_) => vec![],
        };
        for reply in replies {
            // The client gone: nothing is left to answer.
            if connection.sender.send(reply).is_err() {
                return Stop::Closed { shut_down: shut(&phase) };
            }
        }
    }
    Stop::Closed { shut_down: shut(&phase) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lsp_server::{Notification, Request, RequestId};

    fn request(id: i32, method: &str) -> Message {
        Request::new(RequestId::from(id), method.into(), serde_json::Value::Null).into()
    }

    fn error_code(m: Message) -> Option<i32> {
        match m {
            Message::Response(r) => r.response_result.err().map(|e| e.code),
            _ => None,
        }
    }

    /// Before `initialize`, a request is ServerNotInitialized; a second
    /// `initialize`, and any request after `shutdown`, InvalidRequest;
    /// `exit` after `shutdown` is a success, the connection's end without
    /// one is not.
    #[test]
    fn the_phases_are_the_protocols() {
        let (server, client) = Connection::memory();
        let serving = std::thread::spawn(move || serve(&server));
        client.sender.send(request(1, "textDocument/hover")).unwrap();
        assert_eq!(error_code(client.receiver.recv().unwrap()), Some(ErrorCode::ServerNotInitialized as i32));
        client.sender.send(request(2, "initialize")).unwrap();
        assert_eq!(error_code(client.receiver.recv().unwrap()), None);
        client.sender.send(request(3, "initialize")).unwrap();
        assert_eq!(error_code(client.receiver.recv().unwrap()), Some(ErrorCode::InvalidRequest as i32));
        client.sender.send(request(4, "shutdown")).unwrap();
        assert_eq!(error_code(client.receiver.recv().unwrap()), None);
        client.sender.send(request(5, "textDocument/hover")).unwrap();
        assert_eq!(error_code(client.receiver.recv().unwrap()), Some(ErrorCode::InvalidRequest as i32));
        client.sender.send(Notification::new("exit".into(), ()).into()).unwrap();
        assert_eq!(serving.join().unwrap(), Stop::Exit { shut_down: true });

        let (server, client) = Connection::memory();
        let serving = std::thread::spawn(move || serve(&server));
        client.sender.send(request(1, "initialize")).unwrap();
        drop(client);
        let stop = serving.join().unwrap();
        assert_eq!(stop, Stop::Closed { shut_down: false });
        assert!(!stop.success());
    }
}
