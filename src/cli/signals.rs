//! Signals of the `validate` process (called from `main` only).
//!
//! * **SIGPIPE**: Rust ignores it, so a write to a closed pipe
//!   (`validate scenes | head -1`) becomes an error and `println!`
//!   panics (exit 101). [`default_sigpipe`] restores the default action:
//!   the process ends quietly with the conventional status (killed by
//!   SIGPIPE, 141 in a shell), like every other Unix filter. Files are
//!   written before standard output wherever a command writes both, so a
//!   closed pipe does not cost them.

/// Restore the default action of SIGPIPE (see the module doc).
pub fn default_sigpipe() {
    // SAFETY: `signal` with SIG_DFL installs no handler; it is called once
    // at the start of `main`, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
