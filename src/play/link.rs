//! The host's side of the serial line, as playback needs it.

use std::io::{self, Read, Write};
use std::time::Duration;

pub trait Link {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()>;
    /// One byte within `timeout`: `None` if none came. A hang-up is an error.
    fn recv(&mut self, timeout: Duration) -> io::Result<Option<u8>>;
    /// Drops whatever has arrived unread (a late reply must not be taken
    /// for the answer to the next query).
    fn discard_input(&mut self);
}

impl Link for Box<dyn serialport::SerialPort> {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        // `write_all` already retries a write interrupted by a signal.
        self.write_all(bytes)?;
        loop {
            match self.flush() {
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                other => return other,
            }
        }
    }

    fn recv(&mut self, timeout: Duration) -> io::Result<Option<u8>> {
        let deadline = std::time::Instant::now() + timeout;
        let mut b = [0u8; 1];
        loop {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            self.set_timeout(left.max(Duration::from_millis(1))).map_err(io::Error::other)?;
            match self.read(&mut b) {
                Ok(1) => return Ok(Some(b[0])),
                Ok(_) => return Err(io::Error::new(io::ErrorKind::BrokenPipe, "the line was hung up")),
                Err(e) if e.kind() == io::ErrorKind::TimedOut => return Ok(None),
                // Ctrl-C interrupts the wait; the sample in flight goes on.
                Err(e) if e.kind() == io::ErrorKind::Interrupted && !left.is_zero() => continue,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => return Ok(None),
                Err(e) => return Err(e),
            }
        }
    }

    fn discard_input(&mut self) {
        let _ = self.clear(serialport::ClearBuffer::Input);
    }
}
