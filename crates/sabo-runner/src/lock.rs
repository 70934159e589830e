//! One run at a time in a results folder: a run, a resume, a sweep or an
//! ensemble holds the lock file [`LOCK_FILE`] in its folder while it works
//! ([`FolderLock`]), and a second one started into the same folder is
//! refused (exit code 2, [`crate::exit::BAD_INPUT`]) instead of writing
//! into the first one's files.
//!
//! The file is created with `create_new` (atomic: of two starts, one
//! wins) and holds the owner's process id, host and start time. It is
//! removed when the guard drops: at the end of the command, on an error,
//! on Ctrl-C (the run stops cleanly and returns) and when a panic unwinds
//! through the run. A lock left behind by a process that was killed is
//! stale: where the lock names this host and the process no longer exists
//! (Linux: no `/proc/<pid>`), it is taken over with a warning. A lock of
//! another host, or on a system without `/proc`, cannot be checked: the
//! refusal says which process holds it and to delete the file if no run is
//! going on.

use std::collections::HashSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The lock file's name in a results folder.
pub const LOCK_FILE: &str = ".sabo.lock";

/// The folders this process holds locks on (so that a lock naming this
/// process's id is known to be live, not a dead process's whose id came
/// back).
static HELD: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

/// The lock of a results folder, released when dropped.
#[derive(Debug)]
pub struct FolderLock {
    path: PathBuf,
}

/// Who holds a lock, as its file says.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Holder {
    /// The process id.
    pub pid: Option<u32>,
    /// The host name.
    pub host: Option<String>,
    /// When it started (seconds since 1970), as written.
    pub started: Option<String>,
}

impl Holder {
    /// Reads the lock file's text.
    pub fn parse(text: &str) -> Self {
        let field = |key: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(key).map(|v| v.trim().to_string()))
                .filter(|v| !v.is_empty())
        };
        Self {
            pid: field("pid ").and_then(|p| p.parse().ok()),
            host: field("host "),
            started: field("started "),
        }
    }
}

/// Why a folder could not be locked.
#[derive(Debug)]
pub enum LockError {
    /// Another run holds it: the folder and the holder.
    InUse(PathBuf, Holder),
    /// The lock file could not be created or read.
    Io(PathBuf, std::io::Error),
}

impl LockError {
    /// The process exit code: 2 for a folder in use (the command line
    /// names a folder that is busy), 1 for an I/O error.
    pub fn code(&self) -> u8 {
        match self {
            LockError::InUse(..) => crate::exit::BAD_INPUT,
            LockError::Io(..) => crate::exit::RUNTIME,
        }
    }
}

impl std::fmt::Display for LockError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LockError::InUse(dir, h) => {
                let pid = h
                    .pid
                    .map_or_else(|| "an unknown process".to_string(), |p| format!("process {p}"));
                let host = h.host.as_deref().map_or_else(String::new, |h| format!(" on {h}"));
                let since = h
                    .started
                    .as_deref()
                    .map_or_else(String::new, |s| format!(", started at {s} s since 1970"));
                write!(
                    f,
                    "{}: the results folder is in use by another sabo run ({pid}{host}{since}); allowed: a folder no \
                     other run works in: wait for that run, or choose another with --out (if no such run is going on, \
                     delete {})",
                    dir.display(),
                    dir.join(LOCK_FILE).display()
                )
            }
            LockError::Io(dir, e) => write!(
                f,
                "cannot prepare the results folder {}: {e} (taking its lock)",
                dir.display()
            ),
        }
    }
}

/// This machine's host name, where it can be read.
fn host_name() -> Option<String> {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
}

/// Whether the holder is known to be gone: on this host, and no process of
/// its id runs (Linux's `/proc`); or this process's own id on a lock this
/// process does not hold. `false` where it cannot be told.
fn is_stale(h: &Holder, dir: &Path) -> bool {
    let Some(pid) = h.pid else {
        return false;
    };
    if h.host.is_some() && h.host != host_name() {
        return false;
    }
    if pid == std::process::id() {
        let held = HELD.lock().map(|g| g.as_ref().is_some_and(|s| s.contains(dir)));
        return held.is_ok_and(|held| !held);
    }
    Path::new("/proc/self").exists() && !Path::new(&format!("/proc/{pid}")).exists()
}

/// Removes the lock of the folder `dir` if a process that is gone left it
/// (a run killed between its last file and its exit); a live one stays.
/// For folders no run will take over: a sweep's finished variant, which it
/// skips.
pub(crate) fn clear_stale(dir: &Path) {
    let path = dir.join(LOCK_FILE);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return;
    };
    let key = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    if is_stale(&Holder::parse(&text), &key) {
        let _ = std::fs::remove_file(&path);
    }
}

impl FolderLock {
    /// Locks the folder `dir` (created if missing), taking over a stale
    /// lock; refuses when another live run holds it.
    pub fn acquire(dir: &Path) -> Result<Self, LockError> {
        std::fs::create_dir_all(dir).map_err(|e| LockError::Io(dir.to_path_buf(), e))?;
        let key = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        let path = dir.join(LOCK_FILE);
        // Two tries: the second after a stale lock is removed.
        for _ in 0..2 {
            match std::fs::OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut f) => {
                    let started = std::time::SystemTime::now()
                        .duration_since(std::time::UNIX_EPOCH)
                        .map_or(0, |d| d.as_secs());
                    let text = format!(
                        "pid {}\nhost {}\nstarted {started}\n",
                        std::process::id(),
                        host_name().unwrap_or_default()
                    );
                    f.write_all(text.as_bytes())
                        .and_then(|()| f.sync_all())
                        .map_err(|e| LockError::Io(dir.to_path_buf(), e))?;
                    if let Ok(mut g) = HELD.lock() {
                        g.get_or_insert_with(HashSet::new).insert(key.clone());
                    }
                    return Ok(Self { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = Holder::parse(&std::fs::read_to_string(&path).unwrap_or_default());
                    if !is_stale(&holder, &key) {
                        return Err(LockError::InUse(dir.to_path_buf(), holder));
                    }
                    tracing::warn!(
                        "{}: a stale lock of process {} (no longer running) is taken over",
                        dir.display(),
                        holder.pid.unwrap_or(0)
                    );
                    std::fs::remove_file(&path).map_err(|e| LockError::Io(dir.to_path_buf(), e))?;
                }
                Err(e) => return Err(LockError::Io(dir.to_path_buf(), e)),
            }
        }
        Err(LockError::InUse(dir.to_path_buf(), Holder::parse("")))
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
        if let Some(dir) = self.path.parent() {
            let key = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
            if let Ok(mut g) = HELD.lock()
                && let Some(s) = g.as_mut()
            {
                s.remove(&key);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_folder_is_refused_and_a_dead_holder_is_stale() {
        let dir = std::env::temp_dir().join(format!("sabo-lock-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let lock = FolderLock::acquire(&dir).unwrap();
        let again = FolderLock::acquire(&dir).unwrap_err();
        assert_eq!(again.code(), crate::exit::BAD_INPUT);
        assert!(again.to_string().contains("in use by another sabo run"), "{again}");
        drop(lock);
        assert!(!dir.join(LOCK_FILE).exists(), "released on drop");
        // A lock of this process that it does not hold (its id reused) is stale.
        std::fs::write(dir.join(LOCK_FILE), format!("pid {}\n", std::process::id())).unwrap();
        let taken = FolderLock::acquire(&dir).unwrap();
        drop(taken);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(
            Holder::parse("pid 12\nhost h\nstarted 5\n"),
            Holder {
                pid: Some(12),
                host: Some("h".into()),
                started: Some("5".into())
            }
        );
    }
}
