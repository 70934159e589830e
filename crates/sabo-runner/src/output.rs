//! The results folder: what a run writes and how.
//!
//! Files (all written atomically: to a temporary name in the same folder,
//! then renamed):
//!
//! - `scenario.resolved.ron`: the resolved scenario (every default filled
//!   in, SI units), written before the run so a crashed run can be redone;
//! - `particles.csv`: every particle's final state;
//! - `wall_contacts.csv`: every particle-wall contact (the earth pressure);
//! - `contacts.csv`: every particle-particle contact (force chains);
//! - `summary.json`: the run in numbers, written last, so a folder with a
//!   `summary.json` is a complete run. A diverged run writes
//!   `failure.json` instead and no result files.
//!
//! When a run starts, the files of an earlier run in the same folder
//! (these names only) are removed first, so old and new never mix. This
//! module depends on the core and the scenario only, so that the report
//! crate can take it over.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use sabo_core::{ParticleContacts, ParticleIndex, RunEnd, Simulation, WallContacts};
use sabo_scenario::LoadedScenario;
use serde::Serialize;

/// The resolved scenario's file name.
pub const RESOLVED: &str = "scenario.resolved.ron";
/// The summary's file name (written last).
pub const SUMMARY: &str = "summary.json";
/// The failure report's file name (a diverged run).
pub const FAILURE: &str = "failure.json";
/// The particle table's file name.
pub const PARTICLES: &str = "particles.csv";
/// The wall-contact table's file name.
pub const WALL_CONTACTS: &str = "wall_contacts.csv";
/// The particle-contact table's file name.
pub const CONTACTS: &str = "contacts.csv";

/// Every file name this module writes, for clearing a folder.
pub const ALL_FILES: [&str; 6] = [SUMMARY, FAILURE, PARTICLES, WALL_CONTACTS, CONTACTS, RESOLVED];

/// A results folder.
#[derive(Clone, Debug)]
pub struct ResultsDir {
    path: PathBuf,
}

impl ResultsDir {
    /// Creates the folder (and its parents) and removes the files of an
    /// earlier run from it (summary first).
    pub fn prepare(path: &Path) -> io::Result<Self> {
        fs::create_dir_all(path)?;
        for name in ALL_FILES {
            match fs::remove_file(path.join(name)) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(e) => return Err(e),
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `name` atomically: to a temporary file in the folder, synced,
    /// then renamed over `name`.
    pub fn write_atomic(&self, name: &str, bytes: &[u8]) -> io::Result<()> {
        let tmp = self.path.join(format!(".{name}.tmp-{}", std::process::id()));
        let result = (|| {
            let mut f = fs::File::create(&tmp)?;
            f.write_all(bytes)?;
            f.sync_all()?;
            drop(f);
            fs::rename(&tmp, self.path.join(name))
        })();
        if result.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        result
    }
}

/// Why a run ended, for the summary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The rest criterion held.
    Rest,
    /// The time limit came first.
    TimeLimit,
    /// The state stopped being finite.
    Diverged,
}

impl EndReason {
    /// The reason and time of a core [`RunEnd`].
    pub fn of(end: RunEnd) -> (Self, f64) {
        match end {
            RunEnd::Rest { time } => (Self::Rest, time),
            RunEnd::TimeLimit { time } => (Self::TimeLimit, time),
            RunEnd::Diverged { time } => (Self::Diverged, time),
        }
    }
}

/// One wall's load at the end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WallSummary {
    /// The wall's name.
    pub name: String,
    /// Sum of the contact forces the particles apply to it, x (N).
    pub force_x_n: f64,
    /// The same, y (N); negative pushes the wall down.
    pub force_y_n: f64,
    /// Particles touching it.
    pub contacts: u32,
}

/// The conservation checks of PHYSICS.md section 6, reported, never forced.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Conservation {
    /// `sum F_x / W` over all walls: zero at rest (left against right).
    pub horizontal_wall_force_sum_over_weight: f64,
    /// `(-sum F_y - W) / W`: the downward wall load against the weight,
    /// zero at rest.
    pub vertical_wall_load_minus_weight_over_weight: f64,
}

/// Run diagnostics at the end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiagnosticsSummary {
    /// Kinetic energy (J).
    pub kinetic_energy_j: f64,
    /// The rest criterion's reference energy `sum m |g| d` (J).
    pub rest_reference_energy_j: f64,
    /// Unbalanced force `sum |F_i|` over the weight (the rest criterion's
    /// mechanical ratio).
    pub unbalanced_force_over_weight: f64,
    /// Particle-particle contacts at the end.
    pub particle_contacts: usize,
    /// Particle-wall contacts at the end.
    pub wall_contacts: usize,
    /// Contacts slipping at the end.
    pub slipping_contacts: usize,
    /// Largest overlap at the end (m).
    pub max_overlap_final_m: f64,
    /// Largest overlap at any step (m).
    pub max_overlap_run_m: f64,
    /// Largest overlap at any step over the smallest semi-minor axis.
    pub max_overlap_run_over_min_b: f64,
    /// Eq. 19 clamps for chords too long (deep overlap), whole run.
    pub clamps_long_chord: u64,
    /// Eq. 19 clamps for chords too short (first touch), whole run.
    pub clamps_short_chord: u64,
    /// Contacts other than a lens (containment, crossing), whole run.
    pub abnormal_contacts: u64,
    /// Warnings of the load and the run.
    pub warnings: Vec<String>,
}

/// The run in numbers: `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The sabo version that ran it.
    pub sabo_version: String,
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file as given.
    pub scenario_file: String,
    /// Number of particles.
    pub particles: usize,
    /// Why the run ended.
    pub end_reason: EndReason,
    /// Simulated time at the end (s).
    pub simulated_time_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time of the stepping (s).
    pub wall_time_s: f64,
    /// Steps per wall-clock second.
    pub steps_per_second: f64,
    /// The time step (s).
    pub dt_s: f64,
    /// The critical step `2 sqrt(m_min / k_max)` (s).
    pub critical_time_step_s: f64,
    /// Total weight `sum m |g|` (N, per thickness).
    pub weight_n: f64,
    /// Each wall's load.
    pub walls: Vec<WallSummary>,
    /// The conservation checks.
    pub conservation: Conservation,
    /// Diagnostics.
    pub diagnostics: DiagnosticsSummary,
    /// The files of this run in the folder.
    pub files: Vec<String>,
}

/// Timing of a run, measured by the runner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Wall-clock seconds of stepping.
    pub wall_time_s: f64,
    /// Largest overlap at any step (m).
    pub max_overlap_run_m: f64,
}

/// Builds the summary of a finished run.
pub fn summary(
    loaded: &LoadedScenario,
    sim: &mut Simulation,
    end: RunEnd,
    timing: Timing,
    files: Vec<String>,
) -> Summary {
    let (end_reason, _) = EndReason::of(end);
    let t = sim.time();
    let weight = sim.total_weight();
    let loads = sim.wall_loads();
    let walls: Vec<WallSummary> = loaded
        .walls
        .iter()
        .zip(&loads)
        .map(|(w, l)| WallSummary {
            name: w.name.clone(),
            force_x_n: l.force.x,
            force_y_n: l.force.y,
            contacts: l.contacts,
        })
        .collect();
    let fx: f64 = loads.iter().map(|l| l.force.x).sum();
    let fy: f64 = loads.iter().map(|l| l.force.y).sum();
    let d = sim.diagnostics().clone();
    let min_b = loaded.particles.iter().map(|p| p.shape.b).fold(f64::INFINITY, f64::min);
    let mut warnings = loaded.warnings.clone();
    warnings.extend(d.warnings.iter().cloned());
    if end_reason == EndReason::TimeLimit {
        warnings.push(format!(
            "the time limit {} s was reached before the rest criterion held: the fill may still be moving",
            t.time
        ));
    }
    Summary {
        sabo_version: env!("CARGO_PKG_VERSION").to_string(),
        scenario: loaded.scenario.name.clone(),
        scenario_file: loaded.file.clone(),
        particles: loaded.particles.len(),
        end_reason,
        simulated_time_s: t.time,
        steps: t.step,
        wall_time_s: timing.wall_time_s,
        steps_per_second: t.step as f64 / timing.wall_time_s.max(1e-9),
        dt_s: loaded.scenario.time.dt.si(),
        critical_time_step_s: loaded.critical_time_step,
        weight_n: weight,
        walls,
        conservation: Conservation {
            horizontal_wall_force_sum_over_weight: fx / weight,
            vertical_wall_load_minus_weight_over_weight: (-fy - weight) / weight,
        },
        diagnostics: DiagnosticsSummary {
            kinetic_energy_j: d.kinetic_energy,
            rest_reference_energy_j: d.rest_reference_energy,
            unbalanced_force_over_weight: d.unbalanced_force / d.weight,
            particle_contacts: d.particle_contacts,
            wall_contacts: d.wall_contacts,
            slipping_contacts: d.slipping_contacts,
            max_overlap_final_m: d.max_overlap,
            max_overlap_run_m: timing.max_overlap_run_m,
            max_overlap_run_over_min_b: timing.max_overlap_run_m / min_b,
            clamps_long_chord: d.clamps.long_chord,
            clamps_short_chord: d.clamps.short_chord,
            abnormal_contacts: d.abnormal_contacts,
            warnings,
        },
        files,
    }
}

/// `particles.csv`: one row per particle, by index, with units in the
/// header.
pub fn particles_csv(sim: &mut Simulation) -> String {
    let mut s =
        String::from("index,x_m,y_m,angle_rad,a_m,b_m,vx_m_per_s,vy_m_per_s,omega_rad_per_s,fx_n,fy_n,moment_n_m\n");
    for p in sim.particle_states() {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{}\n",
            p.index,
            p.pose.position.x,
            p.pose.position.y,
            p.pose.angle,
            p.shape.a,
            p.shape.b,
            p.velocity.linear.x,
            p.velocity.linear.y,
            p.velocity.angular,
            p.force.force.x,
            p.force.force.y,
            p.force.moment
        ));
    }
    s
}

/// `wall_contacts.csv`: one row per particle-wall contact, by particle
/// then wall: the contact point, the contact width, the normal (from the
/// particle into the wall), the normal and shear forces, and the force on
/// the wall.
pub fn wall_contacts_csv(sim: &mut Simulation, loaded: &LoadedScenario) -> String {
    let mut rows: Vec<(u32, String)> = Vec::new();
    let world = sim.world_mut();
    let mut q = world.query::<(&ParticleIndex, &WallContacts)>();
    for (i, wc) in q.iter(world) {
        for c in &wc.0 {
            let name = loaded.walls.get(c.partner as usize).map_or("?", |w| w.name.as_str());
            let g = &c.geometry;
            let on_wall = -c.force_on_owner;
            rows.push((
                i.0,
                format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    name,
                    i.0,
                    g.point.x,
                    g.point.y,
                    g.width,
                    g.normal.x,
                    g.normal.y,
                    c.force.normal,
                    c.force.shear,
                    on_wall.x,
                    on_wall.y,
                    g.overlap
                ),
            ));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    let mut s = String::from(
        "wall,particle,x_m,y_m,width_m,normal_x,normal_y,normal_force_n,shear_force_n,wall_fx_n,wall_fy_n,overlap_m\n",
    );
    for (_, r) in rows {
        s.push_str(&r);
    }
    s
}

/// `contacts.csv`: one row per particle-particle contact (i < j): the
/// contact point, width, contact angle omega of the chord, normal (from i
/// to j), normal and shear forces and the force on i.
pub fn contacts_csv(sim: &mut Simulation) -> String {
    let mut rows: Vec<(u32, u32, String)> = Vec::new();
    let world = sim.world_mut();
    let mut q = world.query::<(&ParticleIndex, &ParticleContacts)>();
    for (i, pc) in q.iter(world) {
        for c in &pc.0 {
            let g = &c.geometry;
            rows.push((
                i.0,
                c.partner,
                format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    i.0,
                    c.partner,
                    g.point.x,
                    g.point.y,
                    g.width,
                    g.omega(),
                    g.normal.x,
                    g.normal.y,
                    c.force.normal,
                    c.force.shear,
                    c.force_on_owner.x,
                    c.force_on_owner.y,
                    g.overlap
                ),
            ));
        }
    }
    rows.sort_by_key(|(i, j, _)| (*i, *j));
    let mut s = String::from(
        "i,j,x_m,y_m,width_m,omega_rad,normal_x,normal_y,normal_force_n,shear_force_n,fx_on_i_n,fy_on_i_n,overlap_m\n",
    );
    for (_, _, r) in rows {
        s.push_str(&r);
    }
    s
}

/// Writes the result files of a finished (not diverged) run, then the
/// summary last; returns the summary.
pub fn write_results(
    dir: &ResultsDir,
    loaded: &LoadedScenario,
    sim: &mut Simulation,
    end: RunEnd,
    timing: Timing,
) -> io::Result<Summary> {
    let out = &loaded.scenario.output;
    let mut files = vec![RESOLVED.to_string()];
    if out.particles {
        dir.write_atomic(PARTICLES, particles_csv(sim).as_bytes())?;
        files.push(PARTICLES.to_string());
    }
    if out.wall_contacts {
        dir.write_atomic(WALL_CONTACTS, wall_contacts_csv(sim, loaded).as_bytes())?;
        files.push(WALL_CONTACTS.to_string());
    }
    if out.contacts {
        dir.write_atomic(CONTACTS, contacts_csv(sim).as_bytes())?;
        files.push(CONTACTS.to_string());
    }
    files.push(SUMMARY.to_string());
    let s = summary(loaded, sim, end, timing, files);
    let json = serde_json::to_string_pretty(&s).map_err(io::Error::other)?;
    dir.write_atomic(SUMMARY, format!("{json}\n").as_bytes())?;
    Ok(s)
}

/// What `failure.json` says about a diverged run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    /// The scenario's name.
    pub scenario: String,
    /// Always `diverged`.
    pub reason: EndReason,
    /// Simulated time of detection (s).
    pub simulated_time_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// The time step (s).
    pub dt_s: f64,
    /// The critical step (s).
    pub critical_time_step_s: f64,
    /// Largest overlap seen (m).
    pub max_overlap_run_m: f64,
    /// Clamps and warnings so far.
    pub warnings: Vec<String>,
    /// What to try.
    pub advice: String,
}

/// Writes `failure.json` for a diverged run.
pub fn write_failure(dir: &ResultsDir, f: &Failure) -> io::Result<()> {
    let json = serde_json::to_string_pretty(f).map_err(io::Error::other)?;
    dir.write_atomic(FAILURE, format!("{json}\n").as_bytes())
}
