//! Ctrl-C and SIGTERM: the first asks the run to stop cleanly (the run
//! loop sees it between steps, writes a checkpoint and a summary marked
//! interrupted, and exits with [`crate::exit::INTERRUPTED`]); a second one
//! exits at once with the same code.
//!
//! The handlers only set a flag (signal-hook's `flag` module, safe in a
//! signal handler); the run loop reads it with one relaxed atomic load a
//! step.

use std::sync::Arc;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

use signal_hook::consts::{SIGINT, SIGTERM};

/// The flag the handlers set, installed once a process.
static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// Whether a stop has been asked for.
#[derive(Clone, Debug)]
pub(crate) struct StopRequest {
    flag: Arc<AtomicBool>,
}

impl StopRequest {
    /// Installs the SIGINT and SIGTERM handlers (once a process). A
    /// request stays set for the rest of the process: a run started after
    /// it stops at its first step boundary, so every worker of a sweep
    /// stops, whichever run starts last (clearing the flag here let a run
    /// starting just after Ctrl-C undo it for the others). Without
    /// handlers (their installation failed) a run cannot be stopped
    /// cleanly, which is said once.
    pub fn install() -> Self {
        let flag = FLAG
            .get_or_init(|| {
                let flag = Arc::new(AtomicBool::new(false));
                for sig in [SIGINT, SIGTERM] {
                    // The conditional shutdown first: it exits when the
                    // flag is already set, i.e. on the second signal.
                    let code = i32::from(crate::exit::INTERRUPTED);
                    let installed = signal_hook::flag::register_conditional_shutdown(sig, code, Arc::clone(&flag))
                        .and_then(|_| signal_hook::flag::register(sig, Arc::clone(&flag)));
                    if let Err(e) = installed {
                        tracing::warn!(
                            "cannot handle signal {sig} ({e}): Ctrl-C will stop the run without a checkpoint"
                        );
                    }
                }
                flag
            })
            .clone();
        Self { flag }
    }

    /// A request that is never set.
    #[cfg(test)]
    pub fn never() -> Self {
        Self {
            flag: Arc::new(AtomicBool::new(false)),
        }
    }

    /// True once a stop has been asked for.
    #[inline]
    pub(crate) fn requested(&self) -> bool {
        self.flag.load(Ordering::Relaxed)
    }

    /// Asks for a stop, as a signal does.
    #[cfg(test)]
    pub fn request(&self) {
        self.flag.store(true, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::StopRequest;

    #[test]
    fn a_request_outlives_the_next_install() {
        let first = StopRequest::install();
        assert!(!first.requested());
        first.request();
        // A run (a sweep's next variant) installing after the request
        // must still see it, as must the run that was going on.
        let later = StopRequest::install();
        assert!(later.requested() && first.requested());
        assert!(!StopRequest::never().requested());
    }
}
