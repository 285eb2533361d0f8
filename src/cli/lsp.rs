//! `rhino lsp`: the language server on standard input and output.

use std::process::ExitCode;

use lsp_server::Connection;

pub fn run() -> Result<ExitCode, ExitCode> {
    let (connection, io) = Connection::stdio();
    let served = rhino::lsp::serve(&connection);
    // The writer thread ends once the connection's sender is gone.
    drop(connection);
    let joined = io.join();
    match served.map_err(|e| e.to_string()).and_then(|()| joined.map_err(|e| e.to_string())) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) => {
            eprintln!("error: the language server stopped: {e}");
            Err(ExitCode::from(1))
        }
    }
}
