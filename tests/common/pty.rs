//! A pseudo-terminal for tests that drive a binary on its controlling
//! terminal (the simulator's screen, the monitor's line editor).

use std::io;
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd};

/// `rc`, or a failure naming the call and the OS's reason.
pub fn check(rc: libc::c_int, what: &str) -> libc::c_int {
    assert!(rc >= 0, "{what}: {}", io::Error::last_os_error());
    rc
}

/// A new pseudo-terminal of `cols` × `rows`: its master and its slave,
/// neither inherited by any other child the tests start meanwhile.
pub fn open_pty(cols: u16, rows: u16) -> (OwnedFd, OwnedFd) {
    let flags = libc::O_RDWR | libc::O_NOCTTY | libc::O_CLOEXEC;
    // SAFETY: plain calls on descriptors owned here; the name buffer is
    // NUL-terminated by ptsname_r, which is checked.
    unsafe {
        let master = OwnedFd::from_raw_fd(check(libc::posix_openpt(flags), "posix_openpt"));
        check(libc::grantpt(master.as_raw_fd()), "grantpt");
        check(libc::unlockpt(master.as_raw_fd()), "unlockpt");
        let mut name = [0 as libc::c_char; 256];
        assert_eq!(libc::ptsname_r(master.as_raw_fd(), name.as_mut_ptr(), name.len()), 0, "ptsname_r");
        let slave = OwnedFd::from_raw_fd(check(libc::open(name.as_ptr(), flags), "open the slave"));
        let size = libc::winsize { ws_row: rows, ws_col: cols, ws_xpixel: 0, ws_ypixel: 0 };
        check(libc::ioctl(master.as_raw_fd(), libc::TIOCSWINSZ, &size), "TIOCSWINSZ");
        (master, slave)
    }
}
