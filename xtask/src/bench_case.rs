//! One benchmark measurement, run in its own release-built process so its
//! peak memory is its own: `xtask bench-case ...` (spawned by
//! [`crate::bench`], not meant to be typed).
//!
//! It loads a scene of `scenarios/bench/`, optionally replaces its
//! particles by a settled bed tiled side by side in a box as many times
//! wider (the resting case), steps it, and prints one JSON object
//! ([`CaseResult`]) on stdout. With `--settle FILE` it instead steps the
//! scene and writes the final particles as a bed file.
//!
//! `--shuffle SEED` spawns the particles in a random order (their
//! indices then have no relation to their positions, the worst case for
//! memory locality); `--no-reorder` turns the core's reordering of the
//! particles off ([`sabo_core::Reordering::OFF`]): together they measure
//! what the reordering is worth.
//!
//! The environment variable `SABO_EXECUTOR` picks the step schedule's
//! executor: `single` (the default, the core's own) or `multi` (bevy's
//! multi-threaded executor on a task pool of `--threads` threads; needs the
//! worker built with `--features multi-executor`, as `cargo xtask bench
//! --executor` builds it).

use std::path::{Path, PathBuf};
use std::time::Instant;

use sabo_core::timing::{SetTiming, TIMED_SETS};
use sabo_core::{DVec2, ParticleSpec, Shape, Simulation, Velocity};
use sabo_scenario::packing::PARTICLE_MATERIAL;
use sabo_scenario::units::Length;
use serde::{Deserialize, Serialize};

/// What one measurement gives.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseResult {
    /// Particles.
    pub particles: usize,
    /// Worker threads.
    pub threads: usize,
    /// The step schedule's executor: `single` or `multi` (`SABO_EXECUTOR`).
    #[serde(default)]
    pub executor: String,
    /// Steps timed.
    pub steps: u64,
    /// Wall-clock time of the timed steps (s).
    pub wall_s: f64,
    /// Particle-particle contacts per particle-step, counted once per pair.
    pub pair_contacts_per_particle: f64,
    /// Particle-wall contacts per particle-step.
    pub wall_contacts_per_particle: f64,
    /// Time per system set (s), in the order of [`TIMED_SETS`].
    pub set_s: Vec<f64>,
    /// Peak resident memory of the process (bytes, `VmHWM`).
    pub peak_rss_bytes: u64,
    /// The particle order's disorder ([`Simulation::particle_disorder`])
    /// before the timed steps and after them (the core reorders a world
    /// above its threshold in between).
    #[serde(default)]
    pub disorder: (f64, f64),
    /// Peak resident memory before the scene was loaded (bytes): the
    /// process's own baseline.
    pub base_rss_bytes: u64,
}

/// The names of [`TIMED_SETS`] as the report prints them.
pub fn set_names() -> Vec<String> {
    TIMED_SETS.iter().map(|s| format!("{s:?}")).collect()
}

/// Arguments of one measurement.
struct Args {
    scenario: PathBuf,
    threads: usize,
    steps: u64,
    warm: u64,
    bed: Option<PathBuf>,
    tile: usize,
    settle: Option<PathBuf>,
    lammps_data: Option<PathBuf>,
    shuffle: Option<u64>,
    no_reorder: bool,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut a = Args {
        scenario: PathBuf::new(),
        threads: 1,
        steps: 100,
        warm: 0,
        bed: None,
        tile: 1,
        settle: None,
        lammps_data: None,
        shuffle: None,
        no_reorder: false,
    };
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("bench-case: {flag} needs a value"));
        let num = |v: &String| v.parse::<u64>().map_err(|e| format!("bench-case: {flag} {v}: {e}"));
        match flag.as_str() {
            "--scenario" => a.scenario = value()?.into(),
            "--threads" => a.threads = num(value()?)? as usize,
            "--steps" => a.steps = num(value()?)?,
            "--warm" => a.warm = num(value()?)?,
            "--bed" => a.bed = Some(value()?.into()),
            "--tile" => a.tile = num(value()?)? as usize,
            "--settle" => a.settle = Some(value()?.into()),
            "--lammps-data" => a.lammps_data = Some(value()?.into()),
            "--shuffle" => a.shuffle = Some(num(value()?)?),
            "--no-reorder" => a.no_reorder = true,
            other => return Err(format!("bench-case: unknown argument `{other}`")),
        }
    }
    if a.scenario.as_os_str().is_empty() {
        return Err("bench-case: --scenario FILE is required".into());
    }
    Ok(a)
}

/// Runs `xtask bench-case ARGS`; errors are messages for stderr.
pub fn main(args: &[String]) -> Result<(), String> {
    let args = parse(args)?;
    let base_rss_bytes = peak_rss_bytes();
    let (mut sim, width) = build(&args)?;
    let n = sim.particle_count();
    if let Some(out) = &args.lammps_data {
        write_lammps_data(out, &mut sim, width)?;
        println!("{width}");
        return Ok(());
    }
    let executor = set_executor(&mut sim, args.threads)?;
    for _ in 0..args.warm {
        sim.step();
    }
    if let Some(out) = &args.settle {
        for _ in 0..args.steps {
            sim.step();
        }
        return write_bed(out, &mut sim);
    }
    sim.enable_set_timing();
    let disorder_before = sim.particle_disorder();
    let (mut pairs, mut walls) = (0u64, 0u64);
    let start = Instant::now();
    for _ in 0..args.steps {
        sim.step();
        let d = sim.diagnostics();
        pairs += d.particle_contacts as u64;
        walls += d.wall_contacts as u64;
    }
    let wall_s = start.elapsed().as_secs_f64();
    // The peak is read before the second disorder figure: in a world the
    // reordering never checked (below its size), the figure allocates the
    // reordering's scratch (16 B per particle) on top of a full contact
    // store, which is the bench's, not the run's.
    let peak_rss_bytes = peak_rss_bytes();
    let disorder = (disorder_before, sim.particle_disorder());
    let timing = sim.set_timing().cloned().unwrap_or_else(SetTiming::default);
    let per = (n as f64 * args.steps as f64).max(1.0);
    let result = CaseResult {
        particles: n,
        threads: args.threads,
        executor: executor.into(),
        steps: args.steps,
        wall_s,
        pair_contacts_per_particle: pairs as f64 / per,
        wall_contacts_per_particle: walls as f64 / per,
        set_s: timing.totals.iter().map(|d| d.as_secs_f64()).collect(),
        peak_rss_bytes,
        base_rss_bytes,
        disorder,
    };
    let json = serde_json::to_string(&result).map_err(|e| format!("bench-case: {e}"))?;
    println!("{json}");
    Ok(())
}

/// Sets the step schedule's executor from `SABO_EXECUTOR` (`single`, the
/// default, or `multi`); its name.
fn set_executor(sim: &mut Simulation, threads: usize) -> Result<&'static str, String> {
    match std::env::var("SABO_EXECUTOR").as_deref() {
        Err(_) | Ok("" | "single") => Ok("single"),
        Ok("multi") => multi_executor(sim, threads).map(|()| "multi"),
        Ok(other) => Err(format!("bench-case: SABO_EXECUTOR={other}; allowed: single, multi")),
    }
}

/// Bevy's multi-threaded executor on a compute task pool of `threads`
/// threads. A rayon loop inside a system that runs on one of the pool's
/// threads goes to rayon's global pool (`RAYON_NUM_THREADS`, which the
/// harness sets to `threads`), not to the world's own.
#[cfg(feature = "multi-executor")]
fn multi_executor(sim: &mut Simulation, threads: usize) -> Result<(), String> {
    use bevy_tasks::{ComputeTaskPool, TaskPoolBuilder};
    let pool = ComputeTaskPool::get_or_init(|| TaskPoolBuilder::new().num_threads(threads.max(1)).build());
    if pool.thread_num() != threads.max(1) {
        return Err(format!(
            "bench-case: bevy's task pool has {} threads, not {threads}",
            pool.thread_num()
        ));
    }
    sim.set_executor(sabo_core::bevy_ecs::schedule::MultiThreadedExecutor::new());
    Ok(())
}

/// Without the `multi-executor` feature bevy's task pool has no threads
/// (the multi-threaded executor would run every system on the calling
/// thread), so `multi` is refused.
#[cfg(not(feature = "multi-executor"))]
fn multi_executor(_: &mut Simulation, _: usize) -> Result<(), String> {
    Err(
        "bench-case: SABO_EXECUTOR=multi needs the worker built with `--features multi-executor` \
         (`cargo xtask bench --executor` builds it so)"
            .into(),
    )
}

/// The scene's world and its box width; with a bed, the bed tiled `tile`
/// times in a box `tile` times the scene's width.
fn build(args: &Args) -> Result<(Simulation, f64), String> {
    let mut loaded = sabo_scenario::load_file(&args.scenario).map_err(|e| e.to_string())?;
    let rect = loaded
        .scenario
        .frame
        .rectangle
        .as_mut()
        .ok_or_else(|| format!("{}: a bench scene needs a frame rectangle", args.scenario.display()))?;
    let width = rect.width.si();
    if let Some(bed) = &args.bed {
        rect.width = Length::from_si(width * args.tile as f64);
        loaded.walls = sabo_scenario::build::walls(&loaded.scenario);
        let one = read_bed(bed)?;
        loaded.particles = (0..args.tile)
            .flat_map(|k| {
                one.iter().map(move |p| ParticleSpec {
                    position: p.position + DVec2::new(k as f64 * width, 0.0),
                    ..*p
                })
            })
            .collect();
    }
    if let Some(seed) = args.shuffle {
        shuffle(&mut loaded.particles, seed);
    }
    let mut sim = loaded.simulation(Some(args.threads)).map_err(|e| e.to_string())?;
    if args.no_reorder {
        sim.world_mut().insert_resource(sabo_core::Reordering::OFF);
    }
    let tiled = if args.bed.is_some() { args.tile as f64 } else { 1.0 };
    Ok((sim, width * tiled))
}

/// Puts `particles` in a random order (Fisher-Yates on the packings'
/// seeded generator): the spawn order, and so the particle index, then
/// has no relation to position, the worst case for memory locality.
fn shuffle(particles: &mut [ParticleSpec], seed: u64) {
    let mut rng = sabo_scenario::rng::Rng::new(seed);
    for i in (1..particles.len()).rev() {
        let j = (rng.range(0.0, (i + 1) as f64) as usize).min(i);
        particles.swap(i, j);
    }
}

/// The header of a bed file.
const BED_HEADER: &str = "a_m,b_m,x_m,y_m,angle_rad";

/// Writes the particles of `sim` as a bed file: one line `a,b,x,y,angle`
/// per particle, by index, at rest (velocities are not kept). Numbers are
/// written in Rust's shortest round-trip form, so reading gives the same
/// bits.
fn write_bed(out: &Path, sim: &mut Simulation) -> Result<(), String> {
    let mut text = format!("{BED_HEADER}\n");
    for p in sim.particle_states() {
        let (x, y) = (p.pose.position.x, p.pose.position.y);
        text.push_str(&format!("{},{},{x},{y},{}\n", p.shape.a, p.shape.b, p.pose.angle));
    }
    std::fs::write(out, text).map_err(|e| format!("{}: cannot write: {e}", out.display()))
}

/// Writes the particles of `sim` as a LAMMPS data file (`atom_style
/// sphere`, 2D, as `xtask/lammps/gen_data.py` writes them:
/// diameter, a placeholder density the input resets, position, velocity);
/// the box is `width` wide. Circles only.
fn write_lammps_data(out: &Path, sim: &mut Simulation, width: f64) -> Result<(), String> {
    let states = sim.particle_states();
    let top = states.iter().map(|p| p.pose.position.y).fold(0.0, f64::max) + 1.0;
    let mut text = format!(
        "sabo bench: {} discs\n\n{} atoms\n1 atom types\n\n0.0 {width} xlo xhi\n0.0 {top} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n",
        states.len(),
        states.len()
    );
    for (k, p) in states.iter().enumerate() {
        if !p.shape.is_circle() {
            return Err("bench-case: LAMMPS data is for discs only".into());
        }
        let (x, y) = (p.pose.position.x, p.pose.position.y);
        text.push_str(&format!("{} 1 {} 1.0 {x} {y} 0.0\n", k + 1, 2.0 * p.shape.a));
    }
    text.push_str("\nVelocities\n\n");
    for (k, p) in states.iter().enumerate() {
        let v = p.velocity;
        text.push_str(&format!(
            "{} {} {} 0.0 0.0 0.0 {}\n",
            k + 1,
            v.linear.x,
            v.linear.y,
            v.angular
        ));
    }
    std::fs::write(out, text).map_err(|e| format!("{}: cannot write: {e}", out.display()))
}

/// Reads a bed file written by [`write_bed`].
pub fn read_bed(path: &Path) -> Result<Vec<ParticleSpec>, String> {
    let name = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: cannot read: {e}"))?;
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == BED_HEADER => {}
        _ => return Err(format!("{name}:1: expected the header `{BED_HEADER}`")),
    }
    let mut out = Vec::new();
    for (k, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|f| f.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{name}:{}: {e}; allowed: five numbers {BED_HEADER}", k + 1))?;
        let [a, b, x, y, angle] = v[..] else {
            return Err(format!("{name}:{}: expected five numbers {BED_HEADER}", k + 1));
        };
        out.push(ParticleSpec {
            velocity: Velocity::default(),
            ..ParticleSpec::new(Shape { a, b }, DVec2::new(x, y), angle, PARTICLE_MATERIAL)
        });
    }
    Ok(out)
}

/// The process's peak resident set size (`VmHWM` of `/proc/self/status`),
/// 0 where that file does not exist.
fn peak_rss_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed beds read back: as many particles as their names say,
    /// all inside their box (x in (0, W), y > 0), radius 0.07 m for discs.
    #[test]
    fn committed_beds_read() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/bench");
        for (shape, n, width) in [("discs", 179, 2.0), ("discs", 2000, 22.4), ("ellipses", 2000, 22.4)] {
            let bed = read_bed(&dir.join(format!("bed-{shape}-{n}.csv"))).unwrap();
            assert_eq!(bed.len(), n);
            for p in &bed {
                assert!(
                    p.position.x > 0.0 && p.position.x < width && p.position.y > 0.0,
                    "{p:?}"
                );
                assert_eq!(p.shape.is_circle(), shape == "discs");
            }
        }
    }

    /// A warm step of the resting bench cases on the serial path allocates
    /// nothing (ARCHITECTURE.md, "No allocation per step on the serial
    /// path"): discs under the linear law and under the paper's, and 2:1
    /// ellipses. The count comes from `allocation-counter`, which gives
    /// this test binary the system allocator plus a counter per thread:
    /// the other tests, on their own threads, are not counted.
    #[test]
    fn a_warm_resting_step_on_the_serial_path_allocates_nothing() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/bench");
        for (scene, bed) in [
            ("discs-2000.ron", "bed-discs-2000.csv"),
            ("discs-paper-2000.ron", "bed-discs-2000.csv"),
            ("ellipses-2000.ron", "bed-ellipses-2000.csv"),
        ] {
            let args: Vec<String> = [
                "--scenario",
                &dir.join(scene).display().to_string(),
                "--bed",
                &dir.join(bed).display().to_string(),
                "--threads",
                "1",
            ]
            .map(String::from)
            .into();
            let (mut sim, _) = build(&parse(&args).unwrap()).unwrap();
            // 2,000 particles, below the parallel threshold, and bevy's
            // single-threaded executor: every allocation of a step is made
            // on this thread. The bed was settled in this box; its first
            // steps form the contacts and size the buffers.
            for _ in 0..30 {
                sim.step();
            }
            let contacts = sim.world().resource::<sabo_core::Diagnostics>().particle_contacts;
            assert!(contacts > 2000, "{scene}: a resting bed, {contacts} particle contacts");
            let info = allocation_counter::measure(|| {
                for _ in 0..60 {
                    sim.step();
                }
            });
            // One allocation in any of the 60 steps fails this. Until
            // 2026-12-25 a segment of the contact store whose contacts grew
            // by one reallocated both of its lists.
            assert_eq!(
                info.count_total, 0,
                "{scene}: 60 warm steps allocated {} times ({} bytes)",
                info.count_total, info.bytes_total
            );
        }
    }

    #[test]
    fn bad_bed_lines_name_file_and_line() {
        let dir = std::env::temp_dir().join(format!("sabo-bed-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("bed.csv");
        std::fs::write(&f, format!("{BED_HEADER}\n0.07,0.07,1,1,0\n0.07,0.07,1\n")).unwrap();
        let e = read_bed(&f).unwrap_err();
        assert!(e.contains("bed.csv:3") && e.contains("five numbers"), "{e}");
        std::fs::write(&f, "x,y\n").unwrap();
        assert!(read_bed(&f).unwrap_err().contains("header"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
