//! Reliability of the `sabo` binary (issue 9): a run killed at any moment
//! leaves no half-written file and resumes to the results of a run never
//! stopped, bit for bit; Ctrl-C stops cleanly; a truncated or corrupt
//! checkpoint is skipped with a message; a time step far too large stops
//! the run with the guard's diagnostic; a full disk gives a clear error;
//! the thread count does not change a byte.

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use common::{os, sabo};
use sabo_core::Checkpoint;

/// Paper Example 1 (179 discs), cut to `limit` of simulated time without
/// a rest criterion, with checkpoints every `interval` of simulated time
/// and ParaView snapshots every 0.25 s: a few seconds in the test profile.
fn scenario(limit: &str, interval: &str) -> String {
    let src = include_str!("../../../../scenarios/example1-179-circles.ron");
    let src = src.replace(
        r#"time_limit: "60 s","#,
        &format!(r#"time_limit: "{limit}", rest: None,"#),
    );
    let src = src.replace(r#"vtk_interval: "0.1 s","#, r#"vtk_interval: "0.25 s","#);
    assert!(
        src.contains("rest: None") && src.contains("0.25 s"),
        "the example changed"
    );
    let end = src.rfind(')').unwrap();
    format!(
        "{}    checkpoint: (interval: \"{interval}\", wall_interval: None, keep: 3),\n)\n",
        &src[..end]
    )
}

/// The kill test's scenario: 1.2 s, a checkpoint every 0.2 s.
fn long() -> String {
    scenario("1.2 s", "0.2 s")
}

fn workdir(name: &str) -> PathBuf {
    common::workdir("reliability", name)
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file under `dir` (relative path -> bytes), the checkpoints left
/// out.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                if rel != "checkpoints" {
                    walk(root, &p, out);
                }
            } else {
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// `summary.json` without the wall-clock numbers, which no two runs share.
fn summary_without_timing(bytes: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    let o = v.as_object_mut().unwrap();
    o.remove("wall_time_s");
    o.remove("steps_per_second");
    v
}

/// `results.html` without its playback section (the frames drawn from
/// the folder's snapshots).
fn page_without_playback(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let (a, b) = (
        text.find("<h2 id=\"playback\"").expect("a playback section"),
        text.find("<h2 id=\"balance\"").expect("a balance section"),
    );
    format!("{}{}", &text[..a], &text[b..])
}

/// Asserts that every file of `b` is the same as in `a` (the summary but
/// for its timing), and, with `all`, that they have the same files.
fn assert_same_results(a: &BTreeMap<String, Vec<u8>>, b: &BTreeMap<String, Vec<u8>>, all: bool) {
    if all {
        assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    }
    assert!(b.contains_key("summary.json") && b.contains_key("particles.csv"));
    for (name, bytes) in b {
        let reference = a.get(name).unwrap_or_else(|| panic!("{name} is not in the reference"));
        if name.ends_with("summary.json") {
            assert_eq!(
                summary_without_timing(bytes),
                summary_without_timing(reference),
                "{name}"
            );
        } else if name.ends_with("results.html") && !all {
            // A folder without some of the run's snapshots (not all its
            // files) plays only those it holds: the rest of the page is
            // the uninterrupted run's.
            assert_eq!(page_without_playback(bytes), page_without_playback(reference), "{name}");
        } else {
            assert!(bytes == reference, "{name} differs from the uninterrupted run's");
        }
    }
}

/// The uninterrupted run of [`long`], once for the whole test binary.
fn reference() -> &'static BTreeMap<String, Vec<u8>> {
    static REFERENCE: OnceLock<BTreeMap<String, Vec<u8>>> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let dir = workdir("reference");
        std::fs::write(dir.join("long.ron"), long()).unwrap();
        let out = sabo(
            &[os("run"), os("long.ron"), os("--out"), os("out"), os("--no-progress")],
            &dir,
        );
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        files(&dir.join("out"))
    })
}

/// True for a temporary file of an atomic write.
fn is_temporary(name: &str) -> bool {
    name.rsplit('/')
        .next()
        .is_some_and(|f| f.starts_with('.') && f.contains(".tmp-"))
}

/// Asserts that no file in `dir` is half-written: each (temporaries
/// aside) is complete by its own format, and each checkpoint reads back.
fn assert_no_half_written_file(dir: &Path) {
    let all = files(dir);
    assert!(all.contains_key("scenario.resolved.ron"));
    for (name, bytes) in &all {
        if is_temporary(name) {
            continue;
        }
        let text = || String::from_utf8(bytes.clone()).unwrap_or_else(|_| panic!("{name}: not text"));
        let ext = name.rsplit('.').next().unwrap();
        match ext {
            "ron" => {
                sabo_scenario::load_str(&text(), name).unwrap_or_else(|e| panic!("{name}: {e}"));
            }
            "json" => {
                serde_json::from_slice::<serde_json::Value>(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
            }
            "vtp" | "pvd" => assert!(text().ends_with("</VTKFile>\n"), "{name} is cut short"),
            "csv" => assert!(text().ends_with('\n'), "{name} is cut short"),
            "svg" => assert!(text().trim_end().ends_with("</svg>"), "{name} is cut short"),
            "png" => assert!(bytes.ends_with(&[0xae, 0x42, 0x60, 0x82]), "{name} has no IEND"),
            // The folder lock a killed run could not release (the next
            // run finds it stale and takes it over).
            "lock" if name == sabo_runner::lock::LOCK_FILE => {}
            "html" => assert!(text().ends_with("</html>\n"), "{name} is cut short"),
            _ => panic!("unexpected file {name}"),
        }
    }
    for (step, file) in sabo_runner::checkpoint_files::list(dir).unwrap() {
        let c = Checkpoint::from_bytes(&std::fs::read(&file).unwrap())
            .unwrap_or_else(|e| panic!("checkpoint at step {step}: {e}"));
        assert!(c.get("core").is_some() && c.get("runner").is_some());
    }
}

fn spawn(args: &[&str], cwd: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_sabo"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_LOG")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// The newest checkpoint's step in `dir`, if any.
fn newest_step(dir: &Path) -> Option<u64> {
    sabo_runner::checkpoint_files::list(dir)
        .ok()
        .and_then(|l| l.first().map(|(s, _)| *s))
}

/// Waits (up to a minute) until a checkpoint newer than step `after`
/// exists in `dir`.
fn wait_for_checkpoint_after(child: &mut Child, dir: &Path, after: u64) {
    let t0 = Instant::now();
    while newest_step(dir).is_none_or(|s| s <= after) {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before a checkpoint");
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no checkpoint after step {after}"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// SIGKILL, after checking the run is still running (so the kill means
/// something).
fn kill(mut child: Child) {
    assert!(child.try_wait().unwrap().is_none(), "the run ended before the kill");
    child.kill().unwrap();
    child.wait().unwrap();
}

#[test]
fn a_run_killed_at_several_points_resumes_to_the_uninterrupted_results() {
    let dir = workdir("kill");
    std::fs::write(dir.join("long.ron"), long()).unwrap();
    let out = dir.join("out");
    let run = ["run", "long.ron", "--out", "out", "--no-progress"];
    let resume = ["resume", "out", "--no-progress"];
    // 1: right after the first checkpoint past the start (0.2 s).
    let mut child = spawn(&run, &dir);
    wait_for_checkpoint_after(&mut child, &out, 0);
    kill(child);
    assert_no_half_written_file(&out);
    let first = newest_step(&out).unwrap();
    // 2: resumed, killed between two checkpoints (150 ms after one).
    let mut child = spawn(&resume, &dir);
    wait_for_checkpoint_after(&mut child, &out, first);
    std::thread::sleep(Duration::from_millis(150));
    kill(child);
    assert_no_half_written_file(&out);
    // 3: resumed, killed while it loads and restores.
    let child = spawn(&resume, &dir);
    std::thread::sleep(Duration::from_millis(30));
    kill(child);
    assert_no_half_written_file(&out);
    // To the end.
    let done = sabo(&[os("resume"), os("out"), os("--no-progress")], &dir);
    assert_eq!(done.status.code(), Some(0), "{}", stderr(&done));
    assert_no_half_written_file(&out);
    let resumed = files(&out);
    assert!(!resumed.keys().any(|n| is_temporary(n)), "temporary files left");
    // wall_history.csv among them: the rows before each kill come back
    // from the checkpoints, neither lost nor doubled.
    assert!(resumed.contains_key("wall_history.csv") && reference().contains_key("wall_history.csv"));
    assert_same_results(reference(), &resumed, true);
    // A finished run is not resumed again.
    let again = sabo(&[os("resume"), os("out")], &dir);
    assert_eq!(again.status.code(), Some(1));
    assert!(stderr(&again).contains("finished already"), "{}", stderr(&again));
}

#[test]
fn ctrl_c_writes_a_checkpoint_and_an_interrupted_summary_and_resumes() {
    let dir = workdir("sigint");
    std::fs::write(dir.join("long.ron"), long()).unwrap();
    let out = dir.join("out");
    let mut child = spawn(&["run", "long.ron", "--out", "out", "--no-progress"], &dir);
    wait_for_checkpoint_after(&mut child, &out, 0);
    let before = newest_step(&out).unwrap();
    let signal = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(signal.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_no_half_written_file(&out);
    // The stop wrote a checkpoint of the step it stopped at (the signal
    // may come in the very step of the last interval checkpoint) and said
    // so in the summary.
    let stopped = newest_step(&out).unwrap();
    assert!(stopped >= before, "no checkpoint at the stop");
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "interrupted");
    assert_eq!(s["end_reason"], "interrupted");
    assert_eq!(s["steps"], stopped);
    assert_eq!(s["checkpoint"], sabo_runner::checkpoint_files::name(stopped));
    assert!(s["message"].as_str().unwrap().contains("sabo resume"), "{s}");
    assert!(!out.join("particles.csv").exists());
    // `sabo report` refuses a run that did not finish.
    let report = sabo(&[os("report"), os("out")], &dir);
    assert_eq!(report.status.code(), Some(1));
    assert!(stderr(&report).contains("did not finish"), "{}", stderr(&report));
    let done = sabo(&[os("resume"), os("out"), os("--no-progress")], &dir);
    assert_eq!(done.status.code(), Some(0), "{}", stderr(&done));
    assert_same_results(reference(), &files(&out), true);
}

#[test]
fn a_truncated_or_corrupt_newest_checkpoint_is_skipped_with_a_message() {
    let dir = workdir("corrupt");
    // 0.4 s with a checkpoint every 0.1 s: those at 0.1, 0.2 and 0.3 s
    // are kept.
    std::fs::write(dir.join("short.ron"), scenario("0.4 s", "0.1 s")).unwrap();
    let run = sabo(
        &[os("run"), os("short.ron"), os("--out"), os("ref"), os("--no-progress")],
        &dir,
    );
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    let reference = files(&dir.join("ref"));
    let kept = sabo_runner::checkpoint_files::list(&dir.join("ref")).unwrap();
    assert_eq!(kept.iter().map(|(s, _)| *s).collect::<Vec<_>>(), [3000, 2000, 1000]);
    for (case, damage) in [("truncated", 0usize), ("corrupt", 1)] {
        // A folder holding only what a killed run would have: the
        // resolved scenario and the checkpoints.
        let out = dir.join(case);
        std::fs::create_dir_all(out.join("checkpoints")).unwrap();
        std::fs::copy(dir.join("ref/scenario.resolved.ron"), out.join("scenario.resolved.ron")).unwrap();
        for (_, file) in &kept {
            std::fs::copy(file, out.join("checkpoints").join(file.file_name().unwrap())).unwrap();
        }
        let newest = out.join("checkpoints").join(kept[0].1.file_name().unwrap());
        let mut bytes = std::fs::read(&newest).unwrap();
        if damage == 0 {
            bytes.truncate(bytes.len() / 2);
        } else {
            let k = bytes.len() / 2;
            bytes[k] ^= 0x10;
        }
        std::fs::write(&newest, bytes).unwrap();
        let done = sabo(&[os("resume"), os(case), os("--no-progress")], &dir);
        let err = stderr(&done);
        assert_eq!(done.status.code(), Some(0), "{err}");
        let expect = if damage == 0 { "truncated" } else { "checksum" };
        assert!(
            err.contains("skipping checkpoint") && err.contains("step-000000003000") && err.contains(expect),
            "{case}: {err}"
        );
        assert!(
            err.contains("step-000000002000"),
            "{case}: not resumed from the previous one: {err}"
        );
        // Every file the resumed run wrote is the uninterrupted run's
        // (the snapshots before 0.2 s it did not rewrite).
        assert_same_results(&reference, &files(&out), false);
    }
}

#[test]
fn a_time_step_far_too_large_stops_with_the_guard_diagnostic() {
    let dir = workdir("guard");
    // The critical step of Example 1 is 1.64 ms; 3 ms is far past it.
    let src = scenario("1.2 s", "0.2 s").replace(r#"dt: "1e-4 s","#, r#"dt: "3e-3 s", force_time_step: true,"#);
    std::fs::write(dir.join("big-dt.ron"), src).unwrap();
    let out = sabo(&[os("run"), os("big-dt.ron"), os("--out"), os("out")], &dir);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("numerical guard") && err.contains("too large for the stiffness") && err.contains("step "),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let res = dir.join("out");
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(res.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "failed");
    let guard = &s["guard"];
    assert!(guard["step"].as_u64().unwrap() > 0, "{s}");
    assert!(!guard["particles"].as_array().unwrap().is_empty(), "{s}");
    // The state at the stop is kept for inspection, and nothing else
    // looks like a result.
    let checkpoint = s["checkpoint"].as_str().unwrap();
    Checkpoint::from_bytes(&std::fs::read(res.join(checkpoint)).unwrap()).unwrap();
    assert!(res.join("failure.json").is_file());
    assert!(!res.join("particles.csv").exists());
    eprintln!("guard on dt = 3 ms: {}", guard["message"]);
}

/// `sabo run long.ron --out out` in `dir` under a file-size limit of 32
/// blocks of 512 bytes (16 KiB), set in a child shell, SIGXFSZ ignored so
/// that a write past it fails with EFBIG instead of killing the process.
fn run_with_a_file_size_limit(dir: &Path) -> std::process::Output {
    Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 32; exec \"$0\" run long.ron --out out --no-progress")
        .arg(env!("CARGO_BIN_EXE_sabo"))
        .current_dir(dir)
        .env_remove("RUST_LOG")
        .output()
        .unwrap()
}

#[test]
fn a_full_disk_stops_with_a_clear_error_and_no_half_written_file() {
    let dir = workdir("full");
    std::fs::write(dir.join("long.ron"), long()).unwrap();
    // Under 16 KiB a file: the resolved scenario (3 KB) fits, the first
    // particle snapshot (about 26 KB for 179 particles) does not.
    let out = run_with_a_file_size_limit(&dir);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    // The first file over the limit is the first ParaView snapshot.
    assert!(
        err.contains("cannot write a ParaView snapshot in out")
            && err.contains("File too large")
            && err.contains("sabo resume"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let res = dir.join("out");
    assert_no_half_written_file(&res);
    assert!(
        !files(&res).keys().any(|n| is_temporary(n)),
        "a temporary file was left"
    );
    // Without snapshots the first file over the limit is the checkpoint
    // before the first step (about 30 KB).
    std::fs::write(dir.join("long.ron"), long().replace(r#"vtk_interval: "0.25 s","#, "")).unwrap();
    let out = run_with_a_file_size_limit(&dir);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write the checkpoint checkpoints/step-000000000000.sabockpt in out")
            && err.contains("File too large"),
        "{err}"
    );
    assert_no_half_written_file(&res);
    assert!(
        !files(&res).keys().any(|n| is_temporary(n)),
        "a temporary file was left"
    );
}

#[test]
fn one_and_three_threads_write_the_same_bytes() {
    let dir = workdir("threads");
    std::fs::write(dir.join("short.ron"), scenario("0.4 s", "0.1 s")).unwrap();
    let mut results = Vec::new();
    for threads in ["1", "3"] {
        let o = format!("t{threads}");
        let out = sabo(
            &[
                os("run"),
                os("short.ron"),
                os("--out"),
                os(&o),
                os("--threads"),
                os(threads),
                os("--no-progress"),
            ],
            &dir,
        );
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        results.push(files(&dir.join(&o)));
    }
    assert_same_results(&results[0], &results[1], true);
}

/// The stages test's scene: twenty discs settle, then the left wall goes
/// and a back pressure ramps up in its place; a checkpoint every 0.25 s,
/// all kept.
/// The stages scene with `stage2`, checkpointed every 0.25 s and keeping
/// every checkpoint.
fn staged(stage2: &str) -> String {
    let src = include_str!("data/staged-box.ron").replace("STAGE2", stage2).replace(
        "output: (figures: false),",
        r#"output: (figures: false), checkpoint: (interval: "0.25 s", wall_interval: None, keep: 1000),"#,
    );
    assert!(src.contains("keep: 1000"), "the stages scene changed");
    src
}

/// Runs the stages scene with `stage2` to the end, then resumes a copy
/// from the checkpoint that `pick(step, stage 2's first step)` chooses (the
/// newest such), alone with the resolved scenario as a run killed then
/// would leave it; the resumed run's folders and results must be the
/// uninterrupted run's.
fn resumes_identically(name: &str, stage2: &str, pick: impl Fn(u64, u64) -> bool) {
    let dir = workdir(name);
    std::fs::write(dir.join("staged.ron"), staged(stage2)).unwrap();
    let run = sabo(
        &[os("run"), os("staged.ron"), os("--out"), os("ref"), os("--no-progress")],
        &dir,
    );
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    let reference = files(&dir.join("ref"));
    let s: serde_json::Value = serde_json::from_slice(&reference["summary.json"]).unwrap();
    let stage2_step = (s["stages"][1]["start_time_s"].as_f64().unwrap() / 1e-4).round() as u64;
    let (step, file) = sabo_runner::checkpoint_files::list(&dir.join("ref"))
        .unwrap()
        .into_iter()
        .find(|(s, _)| pick(*s, stage2_step))
        .expect("a checkpoint where asked");
    assert!(step > 0);
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("checkpoints")).unwrap();
    std::fs::copy(dir.join("ref/scenario.resolved.ron"), out.join("scenario.resolved.ron")).unwrap();
    std::fs::copy(&file, out.join("checkpoints").join(file.file_name().unwrap())).unwrap();
    // Killed in the second stage, the run had written the first stage's
    // folder already.
    if step >= stage2_step {
        let stage1 = s["stages"][0]["folder"].as_str().unwrap();
        std::fs::create_dir_all(out.join(stage1)).unwrap();
        for e in std::fs::read_dir(dir.join("ref").join(stage1)).unwrap() {
            let e = e.unwrap().path();
            std::fs::copy(&e, out.join(stage1).join(e.file_name().unwrap())).unwrap();
        }
    }
    let done = sabo(&[os("resume"), os("out"), os("--no-progress")], &dir);
    assert_eq!(done.status.code(), Some(0), "{}", stderr(&done));
    // Both stages' folders and the run's results, as the run never stopped.
    assert_same_results(&reference, &files(&out), true);
}

#[test]
fn a_staged_run_resumed_in_its_first_stage_crosses_into_the_second_identically() {
    let stage2 = r#"(name: "back-pressure", remove_walls: ["left"], loads: [
            BackPressure(side: Left, pressure: "5 kPa", band_height: "2 cm", ramp: (time: "0.5 s", from: WallAtRest("left"))),
        ])"#;
    // The last checkpoint of the first stage.
    resumes_identically("staged", stage2, |step, stage2| step < stage2);
}

/// A surcharge switched on by the second stage lives in the checkpoint's
/// `surcharge` section: resumed during its ramp, the run goes on as if it
/// never stopped (without the section the resumed world has no surcharge
/// and the fill rebounds).
#[test]
fn a_run_resumed_under_a_stage_surcharge_continues_identically() {
    let stage2 = r#"(name: "surcharge", loads: [
            Surcharge(pressure: "5 kPa", band_width: "2 cm", ramp: (time: "0.6 s")),
        ])"#;
    // A checkpoint inside the ramp (0.25 s interval, 0.6 s ramp).
    resumes_identically("staged-surcharge", stage2, |step, stage2| {
        step > stage2 && step < stage2 + 6000
    });
}
