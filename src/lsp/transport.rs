//! The wire: messages framed by a `Content-Length` header, read from a
//! byte stream by a bounded reader and handed to the server as an
//! `lsp_server::Connection`; the server's messages written back.
//!
//! What the reader promises, whatever the client sends:
//!
//! - nothing is allocated on a header's word: a body's buffer grows with
//!   the bytes that come, up to [`MAX_MESSAGE_BYTES`];
//! - a message over the bound is read and dropped, exactly its bytes, and
//!   the client is told (`window/showMessage`), so the next one is read;
//! - a body that is not JSON is answered with ParseError (-32700, id
//!   null); JSON that is not a message with InvalidRequest (-32600, with
//!   its id when it has a usable one, else null); header lines that frame
//!   no message with ParseError, and the reader looks for the next
//!   `Content-Length` header;
//! - the end of the input (the client's pipe closed) ends the connection,
//!   as does `exit`.
//!
//! These answers are written by the reader's thread itself (a Response of
//! `lsp_server` cannot carry the id null); a lock on the output keeps each
//! message whole.

use std::io::{self, BufRead, Read, Write};
use std::sync::{Arc, Mutex};
use std::thread;

use lsp_server::{Connection, ErrorCode, Message};
use serde_json::{Value, json};

/// The largest message read (64 MiB): a document of that size is far past
/// what is checked as it is edited (`server::MAX_CHECKED_BYTES`).
pub const MAX_MESSAGE_BYTES: u64 = 64 << 20;

/// The most of a header line kept: a longer one is no header (its tail
/// is kept, to find a `Content-Length` header after junk).
const MAX_HEADER_LINE: usize = 1024;

/// What one read of the input gives.
#[derive(Debug, PartialEq)]
pub(crate) enum Frame {
    /// A message's body (at most the bound).
    Body(Vec<u8>),
    /// A message over the bound: its bytes, read and dropped.
    Skipped(u64),
    /// Bytes that frame no message: why.
    Unframed(String),
}

/// The end of the input: between messages (`Ok(None)` from `read`), or
/// inside one.
#[derive(Debug)]
pub(crate) struct Truncated(pub String);

/// A bounded, resynchronizing reader of framed messages.
pub(crate) struct Reader<R> {
    input: R,
    /// After bytes that framed nothing: lines are skipped until one holds
    /// a `Content-Length` header.
    lost: bool,
    /// A header found at the end of a line of junk, read next.
    pending: Option<Vec<u8>>,
}

/// One line, without its `\n` (and `\r`): at most `MAX_HEADER_LINE`
/// bytes, the last ones of a longer line; `None` at the end of the input.
fn line(input: &mut impl BufRead) -> io::Result<Option<(Vec<u8>, bool)>> {
    let mut out = Vec::new();
    let mut long = false;
    let mut any = false;
    loop {
        let buf = match input.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if buf.is_empty() {
            return Ok(any.then_some((out, long)));
        }
        any = true;
        let (chunk, done) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (&buf[..i], Some(i + 1)),
            None => (buf, None),
        };
        out.extend_from_slice(chunk);
        if out.len() > 2 * MAX_HEADER_LINE {
            out.drain(..out.len() - MAX_HEADER_LINE);
            long = true;
        }
        let used = done.unwrap_or(buf.len());
        input.consume(used);
        if done.is_some() {
            if out.last() == Some(&b'\r') {
                out.pop();
            }
            if out.len() > MAX_HEADER_LINE {
                out.drain(..out.len() - MAX_HEADER_LINE);
                long = true;
            }
            return Ok(Some((out, long)));
        }
    }
}

/// A header line's name and value: a name of letters, digits and `-`.
fn header(line: &[u8]) -> Option<(&str, &str)> {
    let text = std::str::from_utf8(line).ok()?;
    let (name, value) = text.split_once(':')?;
    let named = !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-');
    named.then(|| (name, value.trim()))
}

/// Where a `Content-Length` header starts in `line`, in any case.
fn content_length_at(line: &[u8]) -> Option<usize> {
    const NAME: &[u8] = b"content-length:";
    line.windows(NAME.len()).position(|w| w.eq_ignore_ascii_case(NAME))
}

impl<R: BufRead> Reader<R> {
    pub(crate) fn new(input: R) -> Reader<R> {
        Reader { input, lost: false, pending: None }
    }

    /// The next frame; `Ok(None)` at the end of the input between
    /// messages; `Err` at its end inside one, or when it cannot be read.
    pub(crate) fn read(&mut self) -> Result<Option<Frame>, Truncated> {
        let io_err = |e: io::Error| Truncated(format!("the input cannot be read: {e}"));
        let mut length: Option<Result<u64, String>> = None;
        let mut bad: Option<String> = None;
        let mut headers = 0usize;
        loop {
            let next = match self.pending.take() {
                Some(text) => Some((text, false)),
                None => line(&mut self.input).map_err(io_err)?,
            };
            let Some((mut text, long)) = next else {
                if headers == 0 && bad.is_none() {
                    return Ok(None);
                }
                return Err(Truncated("the input ended inside a message's header".into()));
            };
            if self.lost {
                // The rest of a message that framed nothing: on to the next header.
                match content_length_at(&text) {
                    Some(at) => {
                        text.drain(..at);
                        self.lost = false;
                    }
                    None => continue,
                }
            }
            if text.is_empty() {
                if headers == 0 && bad.is_none() {
                    // A blank line between messages: nothing.
                    continue;
                }
                break;
            }
            let header = if long { None } else { header(&text) };
            let Some((name, value)) = header else {
                // Junk, then a header on the same line: the junk is a
                // message of its own that frames nothing.
                if let Some(at) = content_length_at(&text).filter(|&at| at > 0) {
                    self.pending = Some(text.split_off(at));
                    let why = bad.unwrap_or_else(|| "bytes with no header before a Content-Length header".into());
                    return Ok(Some(Frame::Unframed(why)));
                }
                headers += 1;
                bad.get_or_insert_with(|| {
                    let shown: String = String::from_utf8_lossy(&text).chars().take(60).collect();
                    format!("`{}` is not a header line (`Name: value`)", shown.escape_debug())
                });
                continue;
            };
            headers += 1;
            if name.eq_ignore_ascii_case("content-length") {
                let parsed = if !value.is_empty() && value.bytes().all(|b| b.is_ascii_digit()) {
                    value.parse::<u64>().map_err(|_| format!("Content-Length {value} is beyond any length"))
                } else {
                    let shown: String = value.chars().take(40).collect();
                    Err(format!("Content-Length `{}` is not a number of bytes", shown.escape_debug()))
                };
                length = Some(parsed);
            }
        }
        let length = match (bad, length) {
            (Some(why), _) | (None, Some(Err(why))) => {
                self.lost = true;
                return Ok(Some(Frame::Unframed(why)));
            }
            (None, None) => {
                self.lost = true;
                return Ok(Some(Frame::Unframed("a header without Content-Length".into())));
            }
            (None, Some(Ok(n))) => n,
        };
        let ended = |got: u64| Truncated(format!("the input ended inside a message: {got} of its {length} bytes"));
        if length > MAX_MESSAGE_BYTES {
            let got = io::copy(&mut (&mut self.input).take(length), &mut io::sink()).map_err(io_err)?;
            return if got == length { Ok(Some(Frame::Skipped(length))) } else { Err(ended(got)) };
        }
        // Grown as the bytes come, never sized by the header alone.
        let mut body = Vec::with_capacity(length.min(64 << 10) as usize);
        (&mut self.input).take(length).read_to_end(&mut body).map_err(io_err)?;
        if (body.len() as u64) < length {
            return Err(ended(body.len() as u64));
        }
        Ok(Some(Frame::Body(body)))
    }
}

/// An error response, as JSON-RPC has it (`id` null when none is known).
fn error_response(id: Value, code: ErrorCode, message: &str) -> Value {
    json!({"jsonrpc": "2.0", "id": id, "error": {"code": code as i32, "message": message}})
}

/// A body as a message, or the error response it gets (`None` for a
/// body that gets none: a response of the client's the server cannot read).
pub(crate) fn decode(body: &[u8]) -> Result<Message, Option<Value>> {
    let value: Value = serde_json::from_slice(body).map_err(|e| {
        Some(error_response(Value::Null, ErrorCode::ParseError, &format!("the message is not JSON: {e}")))
    })?;
    let invalid = |id: Value, why: &str| Some(error_response(id, ErrorCode::InvalidRequest, why));
    let Value::Object(object) = value else {
        return Err(invalid(Value::Null, "a message is a JSON object (the protocol has no batches)"));
    };
    let id = object.get("id");
    // The ids `lsp_server` can answer: a 32-bit integer or a string.
    let usable = |id: &Value| id.is_string() || id.as_i64().is_some_and(|n| i32::try_from(n).is_ok());
    // An id to echo in an error: any number or string, as it came.
    let echo = id.filter(|i| i.is_string() || i.is_number()).cloned().unwrap_or(Value::Null);
    let params_ok = object.get("params").is_none_or(|p| p.is_object() || p.is_array() || p.is_null());
    match (object.get("method"), id) {
        (Some(Value::String(_)), Some(id)) if !usable(id) => {
            return Err(invalid(echo, "a request's id is an integer (32 bits) or a string"));
        }
        (Some(Value::String(_)), _) if !params_ok => {
            // A notification's error has no one to go to: the server logs it.
            return Err(invalid(echo, "a message's params are an object or an array"));
        }
        (Some(Value::String(_)), _) => {}
        (Some(_), _) => return Err(invalid(echo, "a message's method is a string")),
        // A response of the client's: kept only if the server could read it.
        (None, Some(id)) if usable(id) && (object.contains_key("result") || object.contains_key("error")) => {}
        (None, Some(_)) if object.contains_key("result") || object.contains_key("error") => return Err(None),
        (None, _) => return Err(invalid(echo, "a message has a method (or, as a response, a result or an error)")),
    }
    let shape = serde_json::from_value::<Message>(Value::Object(object));
    shape.map_err(|e| invalid(echo, &format!("the message is not a request, a response or a notification: {e}")))
}

/// Writes one message, whole, under the output's lock.
fn write_body(out: &Mutex<Box<dyn Write + Send>>, body: &[u8]) -> io::Result<()> {
    let mut w = out.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    write!(w, "Content-Length: {}\r\n\r\n", body.len())?;
    w.write_all(body)?;
    w.flush()
}

/// The writer's end of a connection made by [`connect`].
pub struct Io {
    writer: thread::JoinHandle<io::Result<()>>,
}

impl Io {
    /// Waits until every message the server sent is written (once the
    /// connection is dropped). The reader is not waited for: it may be
    /// blocked on an input that stays open, and ends with the process.
    pub fn finish(self) -> io::Result<()> {
        self.writer.join().unwrap_or_else(|_| Err(io::Error::other("the writer panicked")))
    }
}

/// A connection on `input` and `output`: the server's messages are read
/// from `input` by a [`Reader`] on one thread, its replies written to
/// `output` by another. `log` (standard error for `rhino lsp`) hears what
/// was refused or skipped.
pub fn connect<R, W>(input: R, output: W, log: impl Write + Send + 'static) -> (Connection, Io)
where
    R: BufRead + Send + 'static,
    W: Write + Send + 'static,
{
    let out: Arc<Mutex<Box<dyn Write + Send>>> = Arc::new(Mutex::new(Box::new(output)));
    let (to_server, from_client) = crossbeam_channel::bounded::<Message>(0);
    let (to_client, from_server) = crossbeam_channel::bounded::<Message>(0);
    let reader_out = Arc::clone(&out);
    thread::Builder::new()
        .name("lsp-reader".into())
        .spawn(move || read_loop(Reader::new(input), &reader_out, &to_server, log))
        .expect("a thread for the reader");
    let writer = thread::Builder::new()
        .name("lsp-writer".into())
        .spawn(move || {
            for message in from_server {
                let mut w = out.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                message.write(&mut *w)?;
            }
            Ok(())
        })
        .expect("a thread for the writer");
    (Connection { sender: to_client, receiver: from_client }, Io { writer })
}

fn read_loop<R: BufRead>(
    mut reader: Reader<R>,
    out: &Mutex<Box<dyn Write + Send>>,
    to_server: &crossbeam_channel::Sender<Message>,
    mut log: impl Write,
) {
    loop {
        let frame = match reader.read() {
            Ok(Some(f)) => f,
            Ok(None) => return,
            Err(Truncated(why)) => {
                let _ = writeln!(log, "rhino lsp: {why}");
                return;
            }
        };
        let reply = match frame {
            Frame::Body(body) => match decode(&body) {
                Ok(message) => {
                    drop(body);
                    let exit = matches!(&message, Message::Notification(n) if n.method == "exit");
                    // The server gone: nothing is left to read for.
                    if to_server.send(message).is_err() || exit {
                        return;
                    }
                    continue;
                }
                Err(None) => continue,
                Err(Some(error)) => {
                    let _ = writeln!(log, "rhino lsp: refused a message: {}", error["error"]["message"]);
                    error
                }
            },
            Frame::Skipped(n) => {
                let why = format!(
                    "a message of {n} bytes was skipped: the language server reads messages up to {} MiB",
                    MAX_MESSAGE_BYTES >> 20
                );
                let _ = writeln!(log, "rhino lsp: {why}");
                json!({"jsonrpc": "2.0", "method": "window/showMessage", "params": {"type": 1, "message": why}})
            }
            Frame::Unframed(why) => {
                let _ = writeln!(log, "rhino lsp: bytes that frame no message: {why}");
                let message = format!("bytes that frame no message: {why}");
                error_response(Value::Null, ErrorCode::ParseError, &message)
            }
        };
        if write_body(out, reply.to_string().as_bytes()).is_err() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn framed(body: &str) -> String {
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    fn frames(input: impl BufRead) -> (Vec<Frame>, Option<String>) {
        let mut r = Reader::new(input);
        let mut out = Vec::new();
        loop {
            match r.read() {
                Ok(Some(f)) => out.push(f),
                Ok(None) => return (out, None),
                Err(Truncated(why)) => return (out, Some(why)),
            }
        }
    }

    #[test]
    fn a_length_past_any_buffer_is_read_as_far_as_the_input_goes_and_allocates_nothing() {
        for n in [u64::MAX, 1_000_000_000_000, MAX_MESSAGE_BYTES + 1] {
            let input = format!("Content-Length: {n}\r\n\r\n{{\"a\": 1}}");
            let (got, end) = frames(input.as_bytes());
            assert_eq!(got, vec![], "{n}");
            assert!(end.unwrap().contains("of its"), "{n}");
        }
        let (got, _) = frames("Content-Length: 18446744073709551616\r\n\r\n{}".as_bytes());
        assert!(matches!(&got[0], Frame::Unframed(w) if w.contains("beyond")), "{got:?}");
    }

    #[test]
    fn a_message_over_the_bound_is_skipped_by_exactly_its_bytes() {
        let n = MAX_MESSAGE_BYTES + 1;
        let head = format!("Content-Length: {n}\r\n\r\n");
        let next = framed(r#"{"jsonrpc":"2.0","id":1,"method":"shutdown"}"#);
        let input = head.as_bytes().chain(io::repeat(b'x').take(n)).chain(next.as_bytes());
        let (got, end) = frames(io::BufReader::new(input));
        assert_eq!(end, None);
        assert_eq!(got.len(), 2, "{got:?}");
        assert_eq!(got[0], Frame::Skipped(n));
        assert_eq!(got[1], Frame::Body(br#"{"jsonrpc":"2.0","id":1,"method":"shutdown"}"#.to_vec()));
        // At the bound: read.
        let at = format!("Content-Length: {MAX_MESSAGE_BYTES}\r\n\r\n");
        let input = at.as_bytes().chain(io::repeat(b' ').take(MAX_MESSAGE_BYTES));
        let (got, _) = frames(io::BufReader::new(input));
        assert!(matches!(&got[..], [Frame::Body(b)] if b.len() as u64 == MAX_MESSAGE_BYTES));
    }

    #[test]
    fn after_bytes_that_frame_nothing_the_next_content_length_is_found() {
        let good = r#"{"jsonrpc":"2.0","method":"initialized"}"#;
        let cases = [
            format!("Content-Length: abc\r\n\r\n{{\"junk\": 1}}{}", framed(good)),
            format!("{{\"no header\": true}}\r\n\r\n{}", framed(good)),
            format!("Content-Type: x\r\n\r\n{{}}\n{}", framed(good)),
            format!("{}{}", "y".repeat(100_000), framed(good)),
            format!("X-Other: 1\ncontent-length: {}\n\n{good}", good.len()),
        ];
        for (i, input) in cases.iter().enumerate() {
            let (got, end) = frames(input.as_bytes());
            assert_eq!(end, None, "case {i}");
            let bodies: Vec<&Frame> = got.iter().filter(|f| matches!(f, Frame::Body(_))).collect();
            assert_eq!(bodies.last(), Some(&&Frame::Body(good.as_bytes().to_vec())), "case {i}: {got:?}");
            let unframed = got.iter().filter(|f| matches!(f, Frame::Unframed(_))).count();
            assert!(unframed <= 1, "case {i}: one error for one bad message: {got:?}");
        }
    }

    #[test]
    fn bodies_that_are_not_messages_get_the_json_rpc_errors() {
        let code =
            |body: &str| decode(body.as_bytes()).err().flatten().map(|e| (e["error"]["code"].clone(), e["id"].clone()));
        assert_eq!(code("{bad"), Some((json!(-32700), Value::Null)));
        assert_eq!(code("\u{ff}"), Some((json!(-32700), Value::Null)));
        assert_eq!(code("[1, 2]"), Some((json!(-32600), Value::Null)));
        assert_eq!(code(r#"{"id": 7, "method": 3}"#), Some((json!(-32600), json!(7))));
        assert_eq!(code(r#"{"id": "x", "params": {}}"#), Some((json!(-32600), json!("x"))));
        assert_eq!(code(r#"{"id": 8, "method": "m", "params": 5}"#), Some((json!(-32600), json!(8))));
        assert_eq!(code(r#"{"id": 4294967296, "method": "m"}"#), Some((json!(-32600), json!(4294967296u64))));
        assert_eq!(code(r#"{"id": {}, "method": "m"}"#), Some((json!(-32600), Value::Null)));
        assert_eq!(code(r#"{"id": 1.5, "method": "m"}"#), Some((json!(-32600), json!(1.5))));
        assert!(matches!(decode(br#"{"id": 1, "method": "m"}"#), Ok(Message::Request(_))));
        assert!(matches!(decode(br#"{"method": "m", "params": null}"#), Ok(Message::Notification(_))));
        assert!(matches!(decode(br#"{"id": 1, "result": null}"#), Ok(Message::Response(_))));
        assert!(matches!(decode(br#"{"id": 1.5, "result": null}"#), Err(None)));
    }
}
