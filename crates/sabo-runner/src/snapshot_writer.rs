//! ParaView snapshots written beside the stepping: the stepping thread
//! takes the snapshot's data between steps ([`sabo_report::vtk::VtkSeries::snapshot`])
//! and hands it to a writer thread, which formats the `.vtp` documents and
//! writes them (each file synced) while the run steps on. Snapshots are
//! written one after another in the order they were taken, so the files
//! are the same as when written in place.
//!
//! The runner waits for the writer (`SnapshotWriter::flush`) before it
//! saves a checkpoint, whose series counts every snapshot taken so far as
//! written, and before the results. A write that fails is reported by the
//! next `SnapshotWriter::submit` or `SnapshotWriter::flush`.

use std::io;
use std::sync::mpsc::{self, SyncSender};
use std::thread::JoinHandle;

use sabo_report::ResultsDir;
use sabo_report::vtk::Snapshot;

/// Snapshots waiting for the writer at most; taking another one waits
/// for it (their data is held in memory until written).
const QUEUE: usize = 4;

/// The writer thread and the channel to it, while one runs.
struct Worker {
    queue: SyncSender<Snapshot>,
    thread: JoinHandle<io::Result<()>>,
}

/// Writes snapshots into a results folder, on a thread of its own or, when
/// not `background`, at once on the calling thread.
pub(crate) struct SnapshotWriter {
    dir: ResultsDir,
    background: bool,
    worker: Option<Worker>,
}

impl SnapshotWriter {
    /// A writer into `dir`; `background` false writes each snapshot when
    /// it is submitted (a run told to use one thread).
    pub fn new(dir: ResultsDir, background: bool) -> Self {
        Self {
            dir,
            background,
            worker: None,
        }
    }

    /// Writes `snapshot`, or queues it for the writer thread (started on
    /// the first). Fails with the error of an earlier snapshot that could
    /// not be written.
    pub(crate) fn submit(&mut self, snapshot: Snapshot) -> io::Result<()> {
        if !self.background {
            return snapshot.write(&self.dir);
        }
        let worker = match self.worker.take() {
            Some(w) => w,
            None => self.start()?,
        };
        match worker.queue.send(snapshot) {
            Ok(()) => {
                self.worker = Some(worker);
                Ok(())
            }
            // The thread stopped at a failed write: its error.
            Err(_) => finish(worker),
        }
    }

    /// Waits until every snapshot submitted is written; the first error.
    pub(crate) fn flush(&mut self) -> io::Result<()> {
        match self.worker.take() {
            Some(w) => finish(w),
            None => Ok(()),
        }
    }

    fn start(&self) -> io::Result<Worker> {
        let (queue, pending) = mpsc::sync_channel::<Snapshot>(QUEUE);
        let dir = self.dir.clone();
        let thread = std::thread::Builder::new()
            .name("sabo-snapshots".into())
            .spawn(move || {
                for snapshot in pending {
                    snapshot.write(&dir)?;
                }
                Ok(())
            })?;
        Ok(Worker { queue, thread })
    }
}

impl Drop for SnapshotWriter {
    /// Snapshots queued when a run stops early are still written.
    fn drop(&mut self) {
        let _ = self.flush();
    }
}

/// Closes the queue and waits for the thread: its result.
fn finish(worker: Worker) -> io::Result<()> {
    let Worker { queue, thread } = worker;
    drop(queue);
    thread.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sabo_report::RunState;
    use sabo_report::vtk::VtkSeries;

    fn folder(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("sabo-snapshot-writer-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Three snapshots of an empty world at t = 0, 0.1, 0.2 s.
    fn snapshots() -> Vec<Snapshot> {
        let mut series = VtkSeries::new(0.1);
        (0..3)
            .filter_map(|k| {
                let state = RunState {
                    time_s: 0.1 * k as f64,
                    ..RunState::default()
                };
                series.snapshot(state, &[])
            })
            .collect()
    }

    /// Every file of `dir` and `dir/vtk`, name and bytes.
    fn contents(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
        let mut out = Vec::new();
        for d in [dir.to_path_buf(), dir.join("vtk")] {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_file() {
                    out.push((
                        p.display().to_string().replace(&dir.display().to_string(), ""),
                        std::fs::read(&p).unwrap(),
                    ));
                }
            }
        }
        out.sort();
        out
    }

    #[test]
    fn background_and_in_place_writes_leave_the_same_files() {
        let (a, b) = (folder("background"), folder("in-place"));
        for (path, background) in [(&a, true), (&b, false)] {
            let mut w = SnapshotWriter::new(ResultsDir::open(path), background);
            for s in snapshots() {
                w.submit(s).unwrap();
            }
            w.flush().unwrap();
        }
        let (ca, cb) = (contents(&a), contents(&b));
        // frame, three particle and three contact snapshots, two indexes.
        assert_eq!(ca.len(), 9, "{:?}", ca.iter().map(|(n, _)| n).collect::<Vec<_>>());
        assert_eq!(ca, cb);
        for d in [a, b] {
            let _ = std::fs::remove_dir_all(d);
        }
    }

    #[test]
    fn a_failed_background_write_is_reported_by_the_next_call() {
        let dir = folder("failing");
        // A file where the vtk folder should be: no snapshot can be written.
        std::fs::write(dir.join("vtk"), b"in the way").unwrap();
        let mut w = SnapshotWriter::new(ResultsDir::open(&dir), true);
        let mut results: Vec<io::Result<()>> = snapshots().into_iter().map(|s| w.submit(s)).collect();
        results.push(w.flush());
        assert!(results.iter().any(|r| r.is_err()), "no error reported");
        // After the error was reported, a flush has nothing left to say.
        assert!(w.flush().is_ok());
        let _ = std::fs::remove_dir_all(dir);
    }
}
