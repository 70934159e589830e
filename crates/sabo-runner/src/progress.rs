//! The progress display of a run: a bar on stderr (when it is a terminal)
//! with simulated time, steps per second, kinetic energy and unbalanced
//! force against the rest thresholds, contacts and the time left to the time limit; where stderr is
//! not a terminal, a log line every [`LOG_INTERVAL`] instead.

use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sabo_core::Simulation;

/// How often the bar is redrawn.
pub const DRAW_INTERVAL: Duration = Duration::from_millis(100);
/// How often progress is logged when no bar is shown.
pub const LOG_INTERVAL: Duration = Duration::from_secs(10);
/// Steps between looks at the clock (a look costs about as much as a step
/// of a tiny world).
pub const CHECK_EVERY: u64 = 32;

/// The progress of one run.
pub struct Progress {
    bar: Option<ProgressBar>,
    dt: f64,
    time_limit: f64,
    rest_ratio: Option<(f64, f64)>,
    started: Instant,
    last_draw: Instant,
    last_steps: u64,
    interval: Duration,
}

impl Progress {
    /// Progress of a run to `time_limit` (s) with step `dt`; `rest_ratio` is
    /// the rest criterion's energy and force thresholds. `show` false hides
    /// the bar (the log lines remain).
    pub fn new(dt: f64, time_limit: f64, rest_ratio: Option<(f64, f64)>, show: bool) -> Self {
        let steps = (time_limit / dt).ceil().max(1.0) as u64;
        let target = if show {
            ProgressDrawTarget::stderr_with_hz(10)
        } else {
            ProgressDrawTarget::hidden()
        };
        let bar = if target.is_hidden() {
            None
        } else {
            let b = ProgressBar::with_draw_target(Some(steps), target);
            let style = ProgressStyle::with_template("{spinner} [{elapsed_precise}] [{bar:24}] {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            b.set_style(style);
            crate::logging::set_active_bar(Some(b.clone()));
            Some(b)
        };
        let now = Instant::now();
        let interval = if bar.is_some() { DRAW_INTERVAL } else { LOG_INTERVAL };
        Self {
            bar,
            dt,
            time_limit,
            rest_ratio,
            started: now,
            last_draw: now,
            last_steps: 0,
            interval,
        }
    }

    /// Called after every step; redraws now and then.
    pub fn tick(&mut self, sim: &Simulation) {
        let step = sim.time().step;
        if !step.is_multiple_of(CHECK_EVERY) {
            return;
        }
        let now = Instant::now();
        let since = now.duration_since(self.last_draw);
        if since < self.interval {
            return;
        }
        let rate = (step - self.last_steps) as f64 / since.as_secs_f64();
        self.last_draw = now;
        self.last_steps = step;
        let message = self.message(sim, rate);
        match &self.bar {
            Some(b) => {
                b.set_position(step);
                b.set_message(message);
            }
            None => tracing::info!("{message}"),
        }
    }

    fn message(&self, sim: &Simulation, rate: f64) -> String {
        let t = sim.time().time;
        let d = sim.diagnostics();
        let energy = d.kinetic_energy / d.rest_reference_energy;
        let force = d.unbalanced_force / d.weight;
        let rest = match self.rest_ratio {
            Some((e, f)) => format!("KE/ref {energy:.1e} (rest < {e:.0e}), F/W {force:.1e} (< {f:.0e})"),
            None => format!("KE/ref {energy:.1e}, F/W {force:.1e}"),
        };
        let left = (self.time_limit - t) / self.dt / rate.max(1e-9);
        format!(
            "t = {t:.3}/{} s | {:.0} steps/s | KE {:.3e} J, {rest} | contacts {} + {} wall | ETA to limit {}",
            self.time_limit,
            rate,
            d.kinetic_energy,
            d.particle_contacts,
            d.wall_contacts,
            human(left)
        )
    }

    /// Seconds since the progress began.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
            crate::logging::set_active_bar(None);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}

/// `s` seconds as `1h 02m`, `3m 04s` or `5.0s`.
pub fn human(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        return "?".into();
    }
    let whole = s as u64;
    if whole >= 3600 {
        format!("{}h {:02}m", whole / 3600, (whole % 3600) / 60)
    } else if whole >= 60 {
        format!("{}m {:02}s", whole / 60, whole % 60)
    } else {
        format!("{s:.1}s")
    }
}
