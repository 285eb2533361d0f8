//! The host's side of the serial line, as playback needs it.

use std::io::{self, Read, Write};
use std::time::{Duration, Instant};

/// A write that failed, and how many of its bytes the port took before it
/// did: none taken means none can reach the controller.
#[derive(Debug)]
pub struct SendError {
    pub accepted: usize,
    pub error: io::Error,
}

pub trait Link {
    fn send(&mut self, bytes: &[u8]) -> Result<(), SendError>;
    /// One byte within `timeout`: `None` if none came. A hang-up is an error.
    fn recv(&mut self, timeout: Duration) -> io::Result<Option<u8>>;
    /// Drops whatever has arrived unread.
    fn discard_input(&mut self);
}

impl Link for Box<dyn serialport::SerialPort> {
    fn send(&mut self, bytes: &[u8]) -> Result<(), SendError> {
        let mut accepted = 0;
        while accepted < bytes.len() {
            match self.write(&bytes[accepted..]) {
                Ok(0) => {
                    let error = io::Error::new(io::ErrorKind::WriteZero, "the port took no bytes");
                    return Err(SendError { accepted, error });
                }
                Ok(n) => accepted += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(error) => return Err(SendError { accepted, error }),
            }
        }
        loop {
            match self.flush() {
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(error) => return Err(SendError { accepted, error }),
                Ok(()) => return Ok(()),
            }
        }
    }

    fn recv(&mut self, timeout: Duration) -> io::Result<Option<u8>> {
        let deadline = Instant::now() + timeout;
        let mut b = [0u8; 1];
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            self.set_timeout(left.max(Duration::from_micros(100))).map_err(io::Error::other)?;
            match self.read(&mut b) {
                Ok(1) => return Ok(Some(b[0])),
                Ok(_) => return Err(io::Error::new(io::ErrorKind::BrokenPipe, "the line was hung up")),
                Err(e) if e.kind() == io::ErrorKind::TimedOut => {
                    if Instant::now() >= deadline {
                        return Ok(None);
                    }
                }
                // Ctrl-C interrupts the wait; the wait goes on to its end.
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {
                    if Instant::now() >= deadline {
                        return Ok(None);
                    }
                }
                Err(e) => return Err(e),
            }
        }
    }

    fn discard_input(&mut self) {
        let _ = self.clear(serialport::ClearBuffer::Input);
    }
}
