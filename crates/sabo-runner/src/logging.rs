//! Logging: `tracing` events to stderr through `tracing-subscriber`, with
//! the level from `-v`/`-q` or `RUST_LOG`. While a progress bar is drawn,
//! log lines are written with the bar suspended, so neither garbles the
//! other.

use std::io::{self, IsTerminal, Write};
use std::sync::Mutex;

use indicatif::ProgressBar;
use tracing_subscriber::EnvFilter;
use tracing_subscriber::fmt::MakeWriter;

/// The progress bar on screen, if any.
static ACTIVE_BAR: Mutex<Option<ProgressBar>> = Mutex::new(None);

/// Makes `bar` the one log lines step around (`None` when it is gone).
pub(crate) fn set_active_bar(bar: Option<ProgressBar>) {
    if let Ok(mut b) = ACTIVE_BAR.lock() {
        *b = bar;
    }
}

/// Runs `f` with the progress bar (if any) cleared from the screen.
pub fn suspended<R>(f: impl FnOnce() -> R) -> R {
    let bar = ACTIVE_BAR.lock().ok().and_then(|b| b.clone());
    match bar {
        Some(bar) => bar.suspend(f),
        None => f(),
    }
}

/// A writer of one log event to stderr, around the progress bar.
pub(crate) struct BarAwareStderr;

impl Write for BarAwareStderr {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        suspended(|| io::stderr().write_all(buf))?;
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        io::stderr().flush()
    }
}

/// The [`MakeWriter`] of [`BarAwareStderr`].
pub(crate) struct BarAwareMakeWriter;

impl<'a> MakeWriter<'a> for BarAwareMakeWriter {
    type Writer = BarAwareStderr;

    fn make_writer(&'a self) -> Self::Writer {
        BarAwareStderr
    }
}

/// The filter for a verbosity: `quiet` errors only; 0 info from sabo's
/// crates and warnings from others; 1 debug; 2 and more trace.
pub(crate) fn default_filter(verbose: u8, quiet: bool) -> String {
    let level = match (quiet, verbose) {
        (true, _) => return "error".to_string(),
        (false, 0) => "info",
        (false, 1) => "debug",
        (false, _) => "trace",
    };
    format!("warn,sabo_runner={level},sabo_scenario={level},sabo_core={level},sabo_geom={level}")
}

/// Installs the subscriber: `RUST_LOG` if set, else `default_filter`.
/// A second call (tests) leaves the first in place.
pub fn init(verbose: u8, quiet: bool) {
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(default_filter(verbose, quiet)));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(BarAwareMakeWriter)
        .with_target(verbose > 0)
        .with_ansi(io::stderr().is_terminal())
        .try_init();
}
