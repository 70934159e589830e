//! The checkpoint files of a results folder: `checkpoints/step-N.sabockpt`
//! (N the step, zero-padded so names sort by step), written atomically,
//! the newest [`CheckpointSettings::keep`] kept; finding the newest valid
//! one for `sabo resume`, skipping (and naming) truncated or corrupt ones;
//! and when one is due during a run.
//!
//! [`CheckpointSettings::keep`]: sabo_scenario::schema::CheckpointSettings::keep

use std::io;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use sabo_core::Checkpoint;
use sabo_report::ResultsDir;
use sabo_scenario::schema::CheckpointSettings;

/// The folder of the checkpoints inside a results folder.
pub(crate) const CHECKPOINT_DIR: &str = "checkpoints";
/// The extension of a checkpoint file.
pub(crate) const EXTENSION: &str = "sabockpt";
/// Steps between looks at the clock for the wall-time interval (a look
/// costs about as much as a step of a tiny world).
const CLOCK_EVERY: u64 = 32;

/// The file name of the checkpoint at `step`, relative to the results
/// folder.
pub fn name(step: u64) -> String {
    format!("{CHECKPOINT_DIR}/step-{step:012}.{EXTENSION}")
}

/// The step of a checkpoint file name, if it is one.
fn step_of(file: &str) -> Option<u64> {
    file.strip_prefix("step-")?
        .strip_suffix(&format!(".{EXTENSION}"))?
        .parse()
        .ok()
}

/// The checkpoints in the results folder `path`, newest first.
pub fn list(path: &Path) -> io::Result<Vec<(u64, PathBuf)>> {
    let dir = path.join(CHECKPOINT_DIR);
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for e in std::fs::read_dir(&dir)? {
        let e = e?;
        if let Some(step) = step_of(&e.file_name().to_string_lossy()) {
            out.push((step, e.path()));
        }
    }
    out.sort_by_key(|(step, _)| std::cmp::Reverse(*step));
    Ok(out)
}

/// Removes every checkpoint (and stray temporary file) of an earlier run
/// in the results folder `path`.
pub fn clear(path: &Path) -> io::Result<()> {
    for (_, p) in list(path)? {
        std::fs::remove_file(p)?;
    }
    sabo_report::results_dir::remove_temporaries(&path.join(CHECKPOINT_DIR))
}

/// Writes `checkpoint` as the one at `step` (atomically), then removes
/// all but the newest `keep`; returns its name relative to the folder.
pub fn write(dir: &ResultsDir, step: u64, checkpoint: &Checkpoint, keep: usize) -> io::Result<String> {
    std::fs::create_dir_all(dir.path().join(CHECKPOINT_DIR))?;
    let name = name(step);
    dir.write_atomic(&name, &checkpoint.to_bytes())?;
    for (_, old) in list(dir.path())?.into_iter().skip(keep.max(1)) {
        std::fs::remove_file(old)?;
    }
    Ok(name)
}

/// The newest checkpoint of the results folder `path` that reads back
/// whole (length and checksum), with its file; each one skipped on the
/// way is reported to `skipped` with the reason.
pub(crate) fn newest_valid(
    path: &Path,
    mut skipped: impl FnMut(&Path, String),
) -> io::Result<Option<(PathBuf, Checkpoint)>> {
    for (_, file) in list(path)? {
        let bytes = match std::fs::read(&file) {
            Ok(b) => b,
            Err(e) => {
                skipped(&file, format!("cannot read it: {e}"));
                continue;
            }
        };
        match Checkpoint::from_bytes(&bytes) {
            Ok(c) => return Ok(Some((file, c))),
            Err(e) => skipped(&file, e.to_string()),
        }
    }
    Ok(None)
}

/// When the next checkpoint is due: every `interval` of simulated time
/// and every `wall_interval` of wall-clock time, whichever comes first.
#[derive(Clone, Debug)]
pub(crate) struct CheckpointClock {
    interval: Option<f64>,
    wall_interval: Option<Duration>,
    /// The next simulated-time checkpoint is due at `next * interval`.
    pub next: u64,
    last_wall: Instant,
}

impl CheckpointClock {
    /// The clock of `settings`, the next simulated-time checkpoint the
    /// `next`-th.
    pub fn new(settings: &CheckpointSettings, next: u64) -> Self {
        Self {
            interval: settings.interval.map(|t| t.si()),
            wall_interval: settings.wall_interval.map(|t| Duration::from_secs_f64(t.si())),
            next,
            last_wall: Instant::now(),
        }
    }

    /// True when a checkpoint is due after step `step` at simulated time
    /// `t` (s); marks it taken.
    pub fn due(&mut self, step: u64, t: f64) -> bool {
        let mut due = false;
        if let Some(i) = self.interval
            && t >= (self.next as f64 - 1e-9) * i
        {
            self.next = (t / i + 1e-9).floor() as u64 + 1;
            due = true;
        }
        if let Some(w) = self.wall_interval
            && step.is_multiple_of(CLOCK_EVERY)
            && self.last_wall.elapsed() >= w
        {
            due = true;
        }
        if due {
            self.last_wall = Instant::now();
        }
        due
    }
}
