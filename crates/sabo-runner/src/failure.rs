//! Why a command failed ([`Failure`]), each variant saying what failed,
//! and the exit code of each ([`Failure::code`], the codes of
//! [`crate::exit`]).

use std::path::{Path, PathBuf};

use sabo_core::{BuildError, CheckpointError};
use sabo_scenario::ScenarioError;

use crate::exit;
use crate::lock::LockError;

/// Why a command (a run, a resume, a heap of `sabo repose`) failed, with
/// its exit code ([`Failure::code`]); its `Display` is the message the
/// user reads.
#[derive(Debug)]
pub enum Failure {
    /// The scenario is bad (exit code 2) or unreadable (1).
    Scenario(ScenarioError),
    /// The results folder is in use by another run (2), or its lock could
    /// not be taken (1).
    Locked(LockError),
    /// The folder `sabo resume` was given is not a results folder: it has
    /// no `scenario.resolved.ron` (1).
    NotAResultsFolder(PathBuf),
    /// The run in the folder `sabo resume` was given finished already (1).
    AlreadyFinished(PathBuf),
    /// A file or folder could not be created, written, read or listed (1).
    Io {
        /// What could not be done, in words, up to the path: `cannot write
        /// the results in`.
        action: String,
        /// The file or folder.
        path: PathBuf,
        /// The error.
        error: std::io::Error,
        /// Whether the message adds what to do about the error's kind
        /// (`io_hint`): for the files a run writes in its results folder.
        advise: bool,
    },
    /// A checkpoint could not be written into the results folder (1).
    CheckpointNotWritten {
        /// The checkpoint's file name.
        name: String,
        /// The results folder.
        dir: PathBuf,
        /// The error.
        error: std::io::Error,
        /// The newest checkpoint already there, intact.
        last_good: Option<PathBuf>,
    },
    /// The world could not take a checkpoint of its state (1).
    CheckpointNotTaken {
        /// The step it was taken at.
        step: u64,
        /// Why.
        error: CheckpointError,
    },
    /// A checkpoint that `sabo resume` read (valid as a file) does not
    /// restore: its runner or history section is missing or malformed, or
    /// it is another world's (1).
    BadCheckpoint {
        /// The checkpoint file.
        file: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// The world of the scenario could not be built (1).
    Build(BuildError),
    /// The systems of the program's own loads are not ordered against
    /// each other (`Simulation::check_system_order`): a program error,
    /// refused before the first step (1).
    SystemOrder(String),
    /// A stage could not begin: a wall to add is not clear of the fill, a
    /// load cannot be switched on (1).
    Stage {
        /// The scenario's name.
        scenario: String,
        /// The stage, from 1.
        stage: usize,
        /// What went wrong.
        why: String,
    },
    /// A numerical guard stopped the run (1): the message says where its
    /// `failure.json` and checkpoint are.
    Diverged(String),
    /// Ctrl-C or SIGTERM stopped the run (130): a checkpoint was written,
    /// the message says how to continue.
    Interrupted(String),
    /// A finished run's results could not be read back from its folder
    /// (`output::read_run`) (1).
    ReadBack(String),
    /// A figure could not be rendered (1).
    Figure(String),
    /// What cannot happen did: a bug (1).
    Internal(String),
}

impl From<LockError> for Failure {
    fn from(e: LockError) -> Self {
        Failure::Locked(e)
    }
}

impl From<ScenarioError> for Failure {
    fn from(e: ScenarioError) -> Self {
        Failure::Scenario(e)
    }
}

impl Failure {
    /// An I/O failure: `ACTION PATH: ERROR`, without advice.
    pub fn io(action: impl Into<String>, path: impl AsRef<Path>, error: std::io::Error) -> Self {
        Failure::Io {
            action: action.into(),
            path: path.as_ref().to_path_buf(),
            error,
            advise: false,
        }
    }

    /// A failure to write `what` in the results folder `dir`: `cannot
    /// write WHAT in DIR: ERROR`, with what to do about the error's kind
    /// (`io_hint`).
    pub fn write(dir: &Path, what: &str, error: std::io::Error) -> Self {
        Failure::Io {
            action: format!("cannot write {what} in"),
            path: dir.to_path_buf(),
            error,
            advise: true,
        }
    }

    /// The process exit code ([`crate::exit`]): 2 for bad input (an
    /// invalid scenario, a results folder in use), 130 for an interrupted
    /// run, 1 for every other failure at run time.
    pub fn code(&self) -> u8 {
        match self {
            // Invalid: 2; unreadable: 1 (`ScenarioError::exit_code`).
            Failure::Scenario(e) => e.exit_code(),
            // In use: 2; the lock file's I/O: 1 (`LockError::code`).
            Failure::Locked(e) => e.code(),
            Failure::Interrupted(_) => exit::INTERRUPTED,
            Failure::NotAResultsFolder(_)
            | Failure::AlreadyFinished(_)
            | Failure::Io { .. }
            | Failure::CheckpointNotWritten { .. }
            | Failure::CheckpointNotTaken { .. }
            | Failure::BadCheckpoint { .. }
            | Failure::Build(_)
            | Failure::SystemOrder(_)
            | Failure::Stage { .. }
            | Failure::Diverged(_)
            | Failure::ReadBack(_)
            | Failure::Figure(_)
            | Failure::Internal(_) => exit::RUNTIME,
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Scenario(e) => write!(f, "{e}"),
            Failure::Locked(e) => write!(f, "{e}"),
            Failure::NotAResultsFolder(dir) => write!(
                f,
                "{}: not a sabo results folder (no {}); allowed: the folder a `sabo run` wrote",
                dir.display(),
                crate::output::RESOLVED
            ),
            Failure::AlreadyFinished(dir) => write!(
                f,
                "{}: the run finished already ({} says so); nothing to resume",
                dir.display(),
                crate::output::SUMMARY
            ),
            Failure::Io {
                action,
                path,
                error,
                advise,
            } => {
                let hint = if *advise { io_hint(error) } else { "" };
                write!(f, "{action} {}: {error}{hint}", path.display())
            }
            Failure::CheckpointNotWritten {
                name,
                dir,
                error,
                last_good,
            } => {
                write!(
                    f,
                    "cannot write the checkpoint {name} in {}: {error}{}",
                    dir.display(),
                    io_hint(error)
                )?;
                if let Some(last) = last_good {
                    write!(f, "; the last good checkpoint, {}, is intact", last.display())?;
                }
                Ok(())
            }
            Failure::CheckpointNotTaken { step, error } => {
                write!(f, "cannot take a checkpoint at step {step}: {error}")
            }
            Failure::BadCheckpoint { file, why } => write!(f, "{}: {why}", file.display()),
            Failure::Build(e) => write!(f, "cannot build the world: {e}"),
            Failure::SystemOrder(e) => write!(
                f,
                "cannot build the world: systems of this program's loads are not ordered (sabo_core::BoundaryLoads \
                 says how): {e}"
            ),
            Failure::Stage { scenario, stage, why } => write!(f, "{scenario}: stage {stage}: {why}"),
            Failure::Diverged(s)
            | Failure::Interrupted(s)
            | Failure::ReadBack(s)
            | Failure::Figure(s)
            | Failure::Internal(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for Failure {}

/// What to do about an I/O error, where there is something to say.
pub(crate) fn io_hint(e: &std::io::Error) -> &'static str {
    use std::io::ErrorKind as K;
    match e.kind() {
        K::StorageFull | K::FileTooLarge | K::QuotaExceeded => {
            " (the disk or a file-size limit is full: free space, then `sabo resume` the folder to continue from \
             its last checkpoint)"
        }
        K::PermissionDenied | K::ReadOnlyFilesystem => " (the folder is not writable: choose another with --out)",
        _ => "",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_failure_has_its_exit_code() {
        let io = || std::io::Error::from(std::io::ErrorKind::StorageFull);
        assert_eq!(Failure::Interrupted("stopped".into()).code(), exit::INTERRUPTED);
        assert_eq!(Failure::Diverged("diverged".into()).code(), exit::RUNTIME);
        assert_eq!(
            Failure::write(Path::new("out"), "the results", io()).code(),
            exit::RUNTIME
        );
        assert_eq!(Failure::AlreadyFinished("out".into()).code(), exit::RUNTIME);
        assert_eq!(Failure::Build(BuildError::ZeroLengthWall).code(), exit::RUNTIME);
        let in_use = LockError::InUse(
            "out".into(),
            crate::lock::Holder {
                pid: Some(1),
                host: None,
                started: None,
            },
        );
        assert_eq!(Failure::from(in_use).code(), exit::BAD_INPUT);
        let bad = ScenarioError::invalid("a.ron", vec![sabo_scenario::Diagnostic::new("seed", "bad")]);
        assert_eq!(Failure::from(bad).code(), exit::BAD_INPUT);
    }

    #[test]
    fn io_messages_name_the_path_and_advise_where_asked() {
        let full = || std::io::Error::from(std::io::ErrorKind::StorageFull);
        let written = Failure::write(Path::new("out"), "the results", full()).to_string();
        assert!(written.starts_with("cannot write the results in out: "), "{written}");
        assert!(written.ends_with("to continue from its last checkpoint)"), "{written}");
        let plain = Failure::io("cannot create", "out", full()).to_string();
        assert!(
            plain.starts_with("cannot create out: ") && !plain.contains("sabo resume"),
            "{plain}"
        );
        let checkpoint = Failure::CheckpointNotWritten {
            name: "checkpoint-1.bin".into(),
            dir: "out".into(),
            error: std::io::Error::from(std::io::ErrorKind::Other),
            last_good: Some("out/checkpoints/checkpoint-0.bin".into()),
        }
        .to_string();
        assert!(
            checkpoint.starts_with("cannot write the checkpoint checkpoint-1.bin in out: ")
                && checkpoint.ends_with("; the last good checkpoint, out/checkpoints/checkpoint-0.bin, is intact"),
            "{checkpoint}"
        );
    }
}
