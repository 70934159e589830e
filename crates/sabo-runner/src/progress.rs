//! The progress display of a run: one line on stderr, at most
//! [`WIDTH`] (80) columns, redrawn in place when stderr is a terminal and
//! logged every `LOG_INTERVAL` otherwise ([`render`] makes it).
//!
//! The bar shows the **approach to rest**, not the clock, when the run has
//! a rest criterion. Each criterion `i` (the kinetic energy against
//! `energy_ratio` times the reference energy, the unbalanced force against
//! `force_ratio` times the weight) is `c_i / θ_i` times its threshold; the
//! distance from rest is
//!
//! ```text
//! r = max_i ln(c_i / θ_i)          (r <= 0: every criterion holds)
//! progress = 1 - r / r_peak        (clamped to [0, 1])
//! ```
//!
//! with `r_peak` the largest `r` seen so far in the stage: a fill released
//! from rest first speeds up (progress 0 up to the peak), then settles, and
//! the bar fills as the worse of the two measures falls, on a log scale,
//! towards its threshold; 100 % once both hold (then the `hold_time` runs,
//! shown as `holding`). The ETA is that of rest, from the mean rate at which
//! `r` has fallen since its peak, and never beyond the time limit; before
//! the peak, or when the limit comes first, it is the time limit's, marked
//! `<` (an upper bound: the run ends there at the latest). A run without a
//! rest criterion (`rest: None`) ends at its time limit, and its bar is the
//! simulated time against the limit.

use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sabo_core::Simulation;

/// How often the bar is redrawn.
pub(crate) const DRAW_INTERVAL: Duration = Duration::from_millis(100);
/// How often progress is logged when no bar is shown.
pub(crate) const LOG_INTERVAL: Duration = Duration::from_secs(10);
/// Steps between looks at the clock (a look costs about as much as a step
/// of a tiny world).
pub(crate) const CHECK_EVERY: u64 = 32;
/// The widest line drawn (columns), the ETA included: a terminal of 80
/// columns shows it without wrapping.
pub const WIDTH: usize = 80;
/// Cells of the bar itself.
const BAR_CELLS: usize = 20;

/// What the bar measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measure {
    /// The approach to rest, `progress` of the module's formula; `holding`:
    /// both thresholds hold, the hold time runs.
    Rest {
        /// `KE / threshold` (the energy criterion's `c / θ`).
        energy: f64,
        /// `sum |F| / threshold` (the force criterion's `c / θ`).
        force: f64,
        /// Both hold now.
        holding: bool,
    },
    /// Simulated time against the time limit (`rest: None`).
    Time,
}

/// When the run is expected to end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eta {
    /// At rest, in about this many seconds.
    Rest(f64),
    /// At the time limit, at the latest in this many seconds.
    Limit(f64),
}

/// Everything one progress line shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The bar's fill, 0 to 1.
    pub fraction: f64,
    /// What the bar measures.
    pub measure: Measure,
    /// Simulated time (s).
    pub time_s: f64,
    /// The stage's time limit (s).
    pub time_limit_s: f64,
    /// Steps per wall-clock second lately.
    pub steps_per_s: f64,
    /// The expected end.
    pub eta: Eta,
}

/// The line of `v`, at most `width` columns (characters; the line is
/// ASCII): the bar, its percentage and what it measures, each rest
/// measure against its threshold, the ETA, and as far as they fit the
/// simulated time against the limit and the step rate.
pub fn render(v: &View, width: usize) -> String {
    let f = if v.fraction.is_finite() {
        v.fraction.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let cells = ((f * BAR_CELLS as f64).floor() as usize).min(BAR_CELLS);
    let mut bar = String::with_capacity(BAR_CELLS + 2);
    bar.push('[');
    bar.push_str(&"=".repeat(cells));
    if cells < BAR_CELLS {
        bar.push('>');
        bar.push_str(&" ".repeat(BAR_CELLS - cells - 1));
    }
    bar.push(']');
    let pct = (f * 100.0).floor() as u32;
    let what = match v.measure {
        Measure::Rest { holding: true, .. } => "holding",
        Measure::Rest { .. } => "to rest",
        Measure::Time => "of time",
    };
    let mut parts = vec![format!("{bar} {pct:>3}% {what}")];
    if let Measure::Rest { energy, force, .. } = v.measure {
        parts.push(format!("KE {}x F {}x", ratio(energy), ratio(force)));
    }
    let eta = match v.eta {
        Eta::Rest(s) => format!("ETA {}", human(s)),
        Eta::Limit(s) => format!("ETA <{}", human(s)),
    };
    parts.push(eta);
    // The optional fields, most useful first, where they fit.
    let optional = [
        format!("t {}/{} s", number(v.time_s), number(v.time_limit_s)),
        format!("{} st/s", number(v.steps_per_s.round())),
    ];
    let mut line = parts.join(" | ");
    for o in optional {
        if line.chars().count() + 3 + o.chars().count() <= width {
            line.push_str(" | ");
            line.push_str(&o);
        }
    }
    if line.chars().count() > width {
        line = line.chars().take(width).collect();
    }
    line
}

/// A measure against its threshold, in three significant digits at most
/// five characters wide: `0.05`, `3.2`, `41`, `4e+03`.
fn ratio(x: f64) -> String {
    if !x.is_finite() || x < 0.0 {
        return "?".into();
    }
    if x < 0.01 {
        "<0.01".into()
    } else if x < 10.0 {
        format!("{x:.2}")
    } else if x < 1000.0 {
        format!("{x:.0}")
    } else {
        let e = x.log10().floor() as i32;
        format!("{:.0}e{e}", x / 10f64.powi(e))
    }
}

/// A number in at most about seven characters.
fn number(x: f64) -> String {
    if !x.is_finite() {
        "?".into()
    } else if x.abs() >= 1e5 || (x != 0.0 && x.abs() < 1e-3) {
        format!("{x:.1e}")
    } else if x.abs() >= 100.0 || x == x.trunc() {
        format!("{x:.0}")
    } else {
        format!("{x:.3}")
    }
}

/// The approach to rest of one stage: the module's `r` and its peak, with
/// the wall-clock second and `r` at the latest peak.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct RestMeter {
    peak: Option<(f64, f64)>,
}

impl RestMeter {
    /// A meter with nothing seen yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes `energy` and `force` (each `c / θ`) at wall-clock second
    /// `wall_s`; returns the bar's fill (the module's `progress`) and the
    /// seconds to rest at the rate `r` has fallen since its peak (`None`
    /// before it falls).
    pub fn update(&mut self, energy: f64, force: f64, wall_s: f64) -> (f64, Option<f64>) {
        let r = energy.ln().max(force.ln());
        if !r.is_finite() && r != f64::NEG_INFINITY {
            return (0.0, None);
        }
        if r <= 0.0 {
            return (1.0, Some(0.0));
        }
        match self.peak {
            Some((p, _)) if p >= r => {}
            _ => {
                self.peak = Some((r, wall_s));
                return (0.0, None);
            }
        }
        let Some((peak, at)) = self.peak else {
            return (0.0, None);
        };
        let fraction = (1.0 - r / peak).clamp(0.0, 1.0);
        let elapsed = wall_s - at;
        let rate = (peak - r) / elapsed;
        let eta = (elapsed > 0.0 && rate > 0.0).then(|| r / rate);
        (fraction, eta)
    }
}

/// The progress of one run (one stage of it).
pub(crate) struct Progress {
    bar: Option<ProgressBar>,
    dt: f64,
    time_limit: f64,
    rest_ratio: Option<(f64, f64)>,
    meter: RestMeter,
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
        let target = if show {
            ProgressDrawTarget::stderr_with_hz(10)
        } else {
            ProgressDrawTarget::hidden()
        };
        let bar = if target.is_hidden() {
            None
        } else {
            let b = ProgressBar::with_draw_target(None, target);
            let style = ProgressStyle::with_template("{msg}").unwrap_or_else(|_| ProgressStyle::default_bar());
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
            meter: RestMeter::new(),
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
        let rate = step.saturating_sub(self.last_steps) as f64 / since.as_secs_f64();
        self.last_draw = now;
        self.last_steps = step;
        let view = self.view(sim, rate);
        let line = render(&view, WIDTH);
        match &self.bar {
            Some(b) => b.set_message(line),
            None => tracing::info!("{line}"),
        }
    }

    /// The view of `sim` now, at `rate` steps per second.
    fn view(&mut self, sim: &Simulation, rate: f64) -> View {
        let t = sim.time().time;
        let d = sim.diagnostics();
        let to_limit = (self.time_limit - t).max(0.0) / self.dt / rate.max(1e-9);
        let (fraction, measure, eta) = match self.rest_ratio {
            Some((e, f)) => {
                let energy = d.kinetic_energy / (e * d.rest_reference_energy);
                let force = d.unbalanced_force / (f * d.weight);
                let (fraction, rest_eta) = self.meter.update(energy, force, self.elapsed());
                let holding = energy <= 1.0 && force <= 1.0;
                let eta = match rest_eta {
                    Some(s) if s < to_limit => Eta::Rest(s),
                    _ => Eta::Limit(to_limit),
                };
                (fraction, Measure::Rest { energy, force, holding }, eta)
            }
            None => (t / self.time_limit, Measure::Time, Eta::Limit(to_limit)),
        };
        View {
            fraction,
            measure,
            time_s: t,
            time_limit_s: self.time_limit,
            steps_per_s: rate,
            eta,
        }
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
pub(crate) fn human(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        return "?".into();
    }
    if s >= 360_000.0 {
        return format!("{}h", (s / 3600.0) as u64);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn view(measure: Measure, time_s: f64, limit: f64, rate: f64, eta: Eta) -> View {
        View {
            fraction: 0.37,
            measure,
            time_s,
            time_limit_s: limit,
            steps_per_s: rate,
            eta,
        }
    }

    #[test]
    fn the_line_fits_80_columns_whatever_the_numbers() {
        let extremes = [
            0.0,
            1e-300,
            0.5,
            3.25,
            41.0,
            999.9,
            4321.0,
            1e300,
            f64::NAN,
            f64::INFINITY,
            -1.0,
        ];
        for &x in &extremes {
            for measure in [
                Measure::Rest {
                    energy: x,
                    force: x,
                    holding: false,
                },
                Measure::Rest {
                    energy: 0.5,
                    force: 0.2,
                    holding: true,
                },
                Measure::Time,
            ] {
                for eta in [Eta::Rest(x), Eta::Limit(x), Eta::Limit(1e12)] {
                    let v = view(measure, x, x, x, eta);
                    let line = render(&v, WIDTH);
                    assert!(
                        line.chars().count() <= WIDTH,
                        "{} columns: {line}",
                        line.chars().count()
                    );
                    assert!(line.is_ascii(), "{line}");
                }
            }
        }
        // The paper's Example 1, as it looks: everything fits.
        let v = view(
            Measure::Rest {
                energy: 312.0,
                force: 12.7,
                holding: false,
            },
            1.234,
            30.0,
            5321.0,
            Eta::Rest(83.0),
        );
        let line = render(&v, WIDTH);
        assert_eq!(
            line,
            "[=======>            ]  37% to rest | KE 312x F 13x | ETA 1m 23s | t 1.234/30 s"
        );
        // A narrower line drops the optional fields, never the ETA.
        let narrow = render(&v, 70);
        assert!(narrow.ends_with("ETA 1m 23s"), "{narrow}");
    }

    #[test]
    fn the_bar_follows_the_approach_to_rest_not_the_time_limit() {
        let mut m = RestMeter::new();
        // Released from rest: the energy rises to its peak, 1e4 times its
        // threshold; no progress yet.
        assert_eq!(m.update(1e2, 1e3, 0.0).0, 0.0);
        assert_eq!(m.update(1e4, 1e3, 1.0).0, 0.0);
        // Settling: halfway on the log scale from the peak (1e2 of 1e4).
        let (f, eta) = m.update(1e2, 10.0, 2.0);
        assert!((f - 0.5).abs() < 1e-12, "{f}");
        // ln(1e4) -> ln(1e2) in 1 s: another second to go.
        assert!((eta.unwrap() - 1.0).abs() < 1e-9, "{eta:?}");
        // The worse measure counts: the force is now the far one.
        let (f, _) = m.update(1.0, 1e3, 3.0);
        assert!((f - 0.25).abs() < 1e-12, "{f}");
        // Both below their thresholds: done.
        assert_eq!(m.update(0.5, 0.9, 4.0), (1.0, Some(0.0)));
        // Example 1 ended at rest while its time-limit bar stood at 4 %:
        // the rest bar is full however early in the time limit rest comes.
        let mut p = view(
            Measure::Rest {
                energy: 0.5,
                force: 0.9,
                holding: true,
            },
            1.2,
            30.0,
            5000.0,
            Eta::Rest(0.0),
        );
        p.fraction = m.update(0.5, 0.9, 5.0).0;
        let line = render(&p, WIDTH);
        assert!(line.starts_with("[====================] 100% holding"), "{line}");
        // Without a rest criterion the bar is the time against the limit.
        let mut t = view(Measure::Time, 15.0, 30.0, 5000.0, Eta::Limit(3.0));
        t.fraction = 0.5;
        let line = render(&t, WIDTH);
        assert!(
            line.starts_with("[==========>         ]  50% of time | ETA <3.0s"),
            "{line}"
        );
    }
}
