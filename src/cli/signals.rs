//! Signals of the `validate` process ([`install`], called first in `main`).
//!
//! * **SIGPIPE**: Rust ignores it, so a write to a closed pipe
//!   (`validate scenes | head -1`) would be an error and `println!` would
//!   panic (exit 101). Its default action is restored: the process ends
//!   quietly with the conventional status (killed by SIGPIPE, 141 in a
//!   shell), like every other Unix filter. Files are written before
//!   standard output wherever a command writes both, so a closed pipe does
//!   not cost them.
//! * **SIGTERM, SIGINT**: blocked in every thread (the mask is set before
//!   any thread exists, and threads inherit it) and received by one signal
//!   thread, which waits for the write in progress, if any
//!   ([`crate::io::hold_writes`]), and then ends the process by the same
//!   signal (status 143 or 130 in a shell). So the outputs written so far
//!   stay valid: a snapshot file holds whole frames, a checkpoint is the
//!   last complete one, and no temporary file is left behind.

/// The signals the signal thread receives.
fn termination_set() -> libc::sigset_t {
    // SAFETY: sigset_t is plain data; sigemptyset/sigaddset fill it in.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        libc::sigaddset(&mut set, libc::SIGTERM);
        libc::sigaddset(&mut set, libc::SIGINT);
        set
    }
}

/// Restore SIGPIPE's default action and start the signal thread (see the
/// module doc). Call once, first in `main`, before any other thread.
pub fn install() {
    // SAFETY: `signal` with SIG_DFL installs no handler; pthread_sigmask
    // changes the calling thread's mask (inherited by later threads).
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        let set = termination_set();
        libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut());
    }
    let spawned = std::thread::Builder::new()
        .name("signals".into())
        .spawn(|| {
            let set = termination_set();
            let mut sig: libc::c_int = 0;
            // SAFETY: sigwait on a valid set, into a valid int.
            while unsafe { libc::sigwait(&set, &mut sig) } != 0 {}
            // No write is cut in half: wait for the one in progress.
            let _gate = crate::io::hold_writes();
            // SAFETY: the default action for `sig`, unblocked in this
            // thread only, then raised at this thread: the process ends
            // by that signal.
            unsafe {
                libc::signal(sig, libc::SIG_DFL);
                let mut one: libc::sigset_t = std::mem::zeroed();
                libc::sigemptyset(&mut one);
                libc::sigaddset(&mut one, sig);
                libc::pthread_sigmask(libc::SIG_UNBLOCK, &one, std::ptr::null_mut());
                libc::raise(sig);
                libc::_exit(128 + sig);
            }
        });
    if spawned.is_err() {
        // No signal thread: fall back to the default actions.
        // SAFETY: unblocks what was blocked above.
        unsafe {
            let set = termination_set();
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        }
    }
}
