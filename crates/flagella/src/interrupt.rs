//! Cooperative interruption of long computations (Ctrl-C in a front end).
//!
//! A front end creates an [`Interrupt`] token, runs the computation [`within`] it and calls
//! [`Interrupt::request`] from elsewhere (another thread, a signal watcher). The long loops of
//! the library (the time steps of every set-up and controller, the locomotion modes, the
//! points of a sweep) call [`check`] at each step boundary and stop with
//! [`FlagellaError::Interrupted`]; a sweep keeps every point it finished on disk.
//!
//! The token is per computation, not process-wide: it is the calling thread's current token
//! (the sweep driver hands it to its workers), so two computations in one process are
//! interrupted independently and code that runs outside [`within`] is never interrupted.

use crate::{FlagellaError, Result};
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A shared interruption flag: clones refer to the same flag.
#[derive(Debug, Clone, Default)]
pub struct Interrupt(Arc<AtomicBool>);

impl Interrupt {
    /// A token that has not been requested.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the computations running within this token to stop at their next check.
    pub fn request(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Whether [`request`](Self::request) was called.
    pub fn is_requested(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Interrupt>> = const { RefCell::new(None) };
}

/// Restores the previous token of the thread when dropped (also on unwinding).
struct Restore(Option<Interrupt>);

impl Drop for Restore {
    fn drop(&mut self) {
        let previous = self.0.take();
        CURRENT.with(|c| *c.borrow_mut() = previous);
    }
}

/// Runs `work` on this thread with `token` as the current token.
pub fn within<T>(token: &Interrupt, work: impl FnOnce() -> T) -> T {
    let previous = CURRENT.with(|c| c.borrow_mut().replace(token.clone()));
    let _restore = Restore(previous);
    work()
}

/// The current token of this thread, if any (to hand to worker threads).
pub fn current() -> Option<Interrupt> {
    CURRENT.with(|c| c.borrow().clone())
}

/// Runs `work` within `token` if there is one, else plainly (for worker threads).
pub fn within_option<T>(token: Option<&Interrupt>, work: impl FnOnce() -> T) -> T {
    match token {
        Some(t) => within(t, work),
        None => work(),
    }
}

/// Whether the current token of this thread was requested.
pub fn is_requested() -> bool {
    CURRENT.with(|c| c.borrow().as_ref().is_some_and(Interrupt::is_requested))
}

/// [`FlagellaError::Interrupted`] if the current token of this thread was requested.
pub fn check() -> Result<()> {
    if is_requested() {
        Err(FlagellaError::Interrupted)
    } else {
        Ok(())
    }
}
