//! A results folder: its file names, clearing an earlier run's files, and
//! atomic writes (a temporary name in the same folder, synced, renamed).

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The resolved scenario (written by the runner before the run).
pub const RESOLVED: &str = "scenario.resolved.ron";
/// The summary, written last: a folder with it is a complete run.
pub const SUMMARY: &str = "summary.json";
/// The run's page ([`crate::html`]).
pub const RESULTS_HTML: &str = "results.html";
/// The failure report of a diverged run.
pub const FAILURE: &str = "failure.json";
/// Every particle's final state.
pub const PARTICLES: &str = "particles.csv";
/// Every particle-wall contact.
pub const WALL_CONTACTS: &str = "wall_contacts.csv";
/// Every particle-particle contact.
pub const CONTACTS: &str = "contacts.csv";
/// Every wall's pressure profile.
pub const WALL_PRESSURE: &str = "wall_pressure.csv";
/// K per side-wall particle.
pub const EARTH_PRESSURE_COEFFICIENT: &str = "earth_pressure_coefficient.csv";
/// The measured stress profile.
pub const STRESS_PROFILE: &str = "stress_profile.csv";
/// The force-chain figure (`.svg`, `.png`).
pub const FORCE_CHAINS: &str = "force_chains";
/// Pressure against wall height (`.svg`, `.png`).
pub const WALL_PRESSURE_FIGURE: &str = "wall_pressure";
/// K against omega (`.svg`, `.png`).
pub const K_VS_OMEGA: &str = "k_vs_omega";
/// The front wall's pressure per back pressure (Fig. 8 (c)), with loads.
pub const FRONT_PRESSURE_TABLE: &str = "front_pressure.csv";
/// Its figure (`.svg`, `.png`).
pub const FRONT_PRESSURE_FIGURE: &str = "front_pressure";
/// The time history of the walls' loads and the rest measures
/// ([`crate::history`]).
pub const WALL_HISTORY: &str = "wall_history.csv";
/// The per-wall design table ([`crate::design`]).
pub const WALL_DESIGN: &str = "wall_design.csv";
/// The convergence figure (stem).
pub const CONVERGENCE_FIGURE: &str = "convergence";
/// The ParaView folder.
pub const VTK_DIR: &str = "vtk";
/// The ParaView time index of the particle snapshots.
pub const PARTICLES_PVD: &str = "particles.pvd";
/// The ParaView time index of the contact snapshots.
pub const CONTACTS_PVD: &str = "contacts.pvd";

/// Every file name of a run in the folder itself (figures with both
/// extensions), for clearing it.
pub(crate) fn all_files() -> Vec<String> {
    let mut v: Vec<String> = [
        SUMMARY,
        FAILURE,
        PARTICLES,
        WALL_CONTACTS,
        CONTACTS,
        WALL_PRESSURE,
        EARTH_PRESSURE_COEFFICIENT,
        STRESS_PROFILE,
        PARTICLES_PVD,
        CONTACTS_PVD,
        RESOLVED,
        FRONT_PRESSURE_TABLE,
        WALL_HISTORY,
        WALL_DESIGN,
        RESULTS_HTML,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for f in [
        FORCE_CHAINS,
        WALL_PRESSURE_FIGURE,
        K_VS_OMEGA,
        FRONT_PRESSURE_FIGURE,
        CONVERGENCE_FIGURE,
    ] {
        v.push(format!("{f}.svg"));
        v.push(format!("{f}.png"));
    }
    v
}

/// True for the name of a temporary file of [`ResultsDir::write_atomic`].
pub fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

/// Removes the temporary files an interrupted [`ResultsDir::write_atomic`]
/// may have left in `path` (not in subfolders).
pub fn remove_temporaries(path: &Path) -> io::Result<()> {
    if !path.is_dir() {
        return Ok(());
    }
    for e in fs::read_dir(path)? {
        let e = e?;
        if is_temporary(&e.file_name().to_string_lossy()) {
            remove(&e.path())?;
        }
    }
    Ok(())
}

/// Writes `bytes` to a new file `path` and syncs it to the disk.
fn write_synced(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut f = fs::File::create(path)?;
    f.write_all(bytes)?;
    f.sync_all()
}

/// A results folder.
#[derive(Clone, Debug)]
pub struct ResultsDir {
    path: PathBuf,
}

fn remove(path: &Path) -> io::Result<()> {
    match fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

impl ResultsDir {
    /// Creates the folder (and its parents) and removes the files of an
    /// earlier run from it, summary first, the temporary files of an
    /// atomic write that a kill interrupted, and the snapshots in `vtk/`
    /// (only the names a run writes; other files stay).
    pub fn prepare(path: &Path) -> io::Result<Self> {
        fs::create_dir_all(path)?;
        for name in all_files() {
            remove(&path.join(name))?;
        }
        remove_temporaries(path)?;
        let vtk = path.join(VTK_DIR);
        if vtk.is_dir() {
            for e in fs::read_dir(&vtk)? {
                let e = e?;
                let name = e.file_name().to_string_lossy().into_owned();
                let ours = (name.starts_with("particles_") || name.starts_with("contacts_") || name == "frame.vtp")
                    && name.ends_with(".vtp");
                if ours {
                    remove(&e.path())?;
                }
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
        })
    }

    /// An existing folder, as it is (for `sabo report DIR`).
    pub fn open(path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
        }
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `name` (a path relative to the folder, whose parent exists)
    /// atomically: to a temporary file beside it (`.NAME.tmp-PID`), synced,
    /// then renamed over `name`, and the folder synced so the rename
    /// survives a power cut. A crash at any moment leaves the old file or
    /// the new one, never part of one (a stray temporary file at worst,
    /// which [`remove_temporaries`] clears).
    pub fn write_atomic(&self, name: &str, bytes: &[u8]) -> io::Result<()> {
        self.write_all_atomic(&[(name, bytes)])
    }

    /// Writes several files, each as [`ResultsDir::write_atomic`] does
    /// (temporary file, synced, renamed), then syncs each folder they went
    /// into once rather than once per file. The temporary files are written
    /// and synced side by side, one thread each (the disk commits their
    /// syncs together: 12 files of 60 KB took 12-28 ms instead of 52-64 ms
    /// here), then renamed in order. When it returns, every file is in
    /// place as a whole and durable; a crash before that leaves each file
    /// old or new, never part of one. The names must differ. An error
    /// names the file.
    pub fn write_all_atomic<N: AsRef<str> + Sync, B: AsRef<[u8]> + Sync>(&self, files: &[(N, B)]) -> io::Result<()> {
        let named = |e: io::Error, name: &N| io::Error::new(e.kind(), format!("{}: {e}", name.as_ref()));
        let paths: Vec<(PathBuf, PathBuf)> = files.iter().map(|(name, _)| self.temporary(name.as_ref())).collect();
        let synced: Vec<io::Result<()>> = if files.len() == 1 {
            vec![write_synced(&paths[0].1, files[0].1.as_ref())]
        } else {
            std::thread::scope(|s| {
                let threads: Vec<_> = files
                    .iter()
                    .zip(&paths)
                    .map(|((_, bytes), (_, tmp))| s.spawn(move || write_synced(tmp, bytes.as_ref())))
                    .collect();
                threads
                    .into_iter()
                    .map(|t| t.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
                    .collect()
            })
        };
        let mut result = Ok(());
        for (r, (name, _)) in synced.into_iter().zip(files) {
            if let Err(e) = r {
                result = Err(named(e, name));
                break;
            }
        }
        if result.is_ok() {
            for ((target, tmp), (name, _)) in paths.iter().zip(files) {
                if let Err(e) = fs::rename(tmp, target) {
                    result = Err(named(e, name));
                    break;
                }
            }
        }
        if result.is_err() {
            for (_, tmp) in &paths {
                let _ = fs::remove_file(tmp);
            }
            return result;
        }
        let mut folders: Vec<&Path> = Vec::new();
        for (target, _) in &paths {
            let dir = target.parent().unwrap_or(&self.path);
            if !folders.contains(&dir) {
                folders.push(dir);
            }
        }
        // Not every file system can sync a folder; the renames are done.
        for dir in folders {
            if let Ok(d) = fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }

    /// The target of `name` and its temporary file beside it.
    fn temporary(&self, name: &str) -> (PathBuf, PathBuf) {
        let target = self.path.join(name);
        let dir = target.parent().unwrap_or(&self.path).to_path_buf();
        let file = target
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(".{file}.tmp-{}", std::process::id()));
        (target, tmp)
    }

    /// Reads `name` from the folder as text.
    pub fn read(&self, name: &str) -> io::Result<String> {
        fs::read_to_string(self.path.join(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prepare_removes_an_earlier_runs_files_and_killed_writes_but_nothing_else() {
        let dir = std::env::temp_dir().join(format!("sabo-results-dir-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        for name in [SUMMARY, PARTICLES, ".scenario.resolved.ron.tmp-11549", "notes.txt"] {
            fs::write(dir.join(name), "x").unwrap();
        }
        ResultsDir::prepare(&dir).unwrap();
        let mut left: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, ["notes.txt"]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
