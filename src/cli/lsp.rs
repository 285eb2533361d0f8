//! `rhino lsp`: the language server on standard input and output.

use std::io;
use std::process::ExitCode;

use rhino::lsp::{self, Stop};

pub fn run() -> Result<ExitCode, ExitCode> {
    let (connection, io) =
        lsp::transport::connect(io::BufReader::with_capacity(64 << 10, io::stdin()), io::stdout(), io::stderr());
    let stop = lsp::serve(&connection);
    // The writer ends once the connection's sender is gone, every reply
    // written; the reader is left to end with the process.
    drop(connection);
    let written = io.finish();
    if let Stop::Closed { shut_down: false } = stop {
        eprintln!("rhino lsp: the client closed the connection without `shutdown` and `exit`");
    }
    match written {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
            eprintln!("error: the language server could not write its replies: {e}");
            Err(ExitCode::from(1))
        }
        _ if stop.success() => Ok(ExitCode::SUCCESS),
        // The protocol's status for an `exit` without `shutdown` first.
        _ => Err(ExitCode::from(1)),
    }
}
