//! The settling's playback on `results.html`: frames taken from the
//! ParaView snapshots the run keeps (`particles.pvd`, `vtk/`), capped and
//! rounded into a compact JSON block in the page, drawn by a small script
//! (`SCRIPT`, plain JavaScript) on a canvas with play/pause and a time
//! slider; without scripts the page shows the final state, drawn here as
//! an inline SVG.
//!
//! A frame holds each particle's centre to 0.1 mm and its angle to 1 mrad
//! (modulo pi: an ellipse is symmetric), the semi-axes once for all
//! frames, and the particle-particle contacts carrying at least
//! `CHAIN_FRACTION` of the frame's largest force as `i, j` and the force
//! in percent of that largest one (the force chains). The number of frames
//! is capped so that the frames take about `BUDGET_BYTES` at most
//! (`frame_cap`): every snapshot of a small run, fewer, evenly spaced,
//! of a large one; the first and the last always. The final state of the
//! run (its record) closes the playback when no snapshot was taken at its
//! time. Everything is read from the folder's files, so `sabo report DIR`
//! writes the same page as the run.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::record::{RunState, WallGeometry};
use crate::results_dir::PARTICLES_PVD;

/// Lengths in the page are integers of this unit (m): 0.1 mm.
pub(crate) const LENGTH_UNIT_M: f64 = 1e-4;
/// Angles in the page are integers of this unit (rad): 1 mrad.
pub(crate) const ANGLE_UNIT_RAD: f64 = 1e-3;
/// About how many bytes the frames may take in the page.
pub(crate) const BUDGET_BYTES: usize = 1_500_000;
/// The most frames, however small the run.
pub(crate) const MAX_FRAMES: usize = 120;
/// A contact is drawn in the chains when its force is at least this part
/// of the frame's largest.
pub(crate) const CHAIN_FRACTION: f64 = 0.03;

/// The playback's script, inline in the page (plain JavaScript, no
/// library): reads the frames, draws one on the canvas, plays them.
pub(crate) const SCRIPT: &str = include_str!("playback.js");

/// One frame: its time and, in the page's integer units, each particle's
/// `x, y, angle` and the chains `i, j, percent`.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Simulated time (s).
    pub time_s: f64,
    /// `[x, y, angle]` per particle, in index order.
    pub poses: Vec<[i64; 3]>,
    /// The largest particle-particle contact force (N).
    pub max_force_n: f64,
    /// `(i, j, percent of the largest force)` of the chains' contacts.
    pub chains: Vec<(u32, u32, u8)>,
}

/// The playback of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Playback {
    /// Semi-axes `[a, b]` per particle (page units).
    pub axes: Vec<[i64; 2]>,
    /// The walls `[x1, y1, x2, y2]` (page units) and whether removed.
    pub walls: Vec<([i64; 4], bool)>,
    /// The frames, in time order; the last is the final state.
    pub frames: Vec<Frame>,
    /// Snapshots the folder held (the frames are chosen among them).
    pub snapshots: usize,
    /// Frames read from snapshots (the others: the final state, when no
    /// snapshot was taken at its time).
    pub from_snapshots: usize,
}

fn q(v: f64, unit: f64) -> i64 {
    if v.is_finite() { (v / unit).round() as i64 } else { 0 }
}

fn angle(a: f64) -> i64 {
    if !a.is_finite() {
        return 0;
    }
    q(a.rem_euclid(std::f64::consts::PI), ANGLE_UNIT_RAD)
}

/// How many frames a run of `particles` particles gets at most.
pub(crate) fn frame_cap(particles: usize) -> usize {
    // About 16 bytes per particle and as many for its chain contacts.
    (BUDGET_BYTES / (32 * particles.max(1))).clamp(2, MAX_FRAMES)
}

/// `k` indices evenly spaced over `0..n`, the first and the last included.
fn spread(n: usize, k: usize) -> Vec<usize> {
    if n <= k {
        return (0..n).collect();
    }
    let mut v: Vec<usize> = (0..k).map(|i| (i * (n - 1) + (k - 1) / 2) / (k - 1)).collect();
    v.dedup();
    v
}

/// Chains of `(i, j, force)` contacts: those of at least
/// [`CHAIN_FRACTION`] of the largest force, in percent of it.
fn chains(contacts: impl Iterator<Item = (u32, u32, f64)>) -> (f64, Vec<(u32, u32, u8)>) {
    let all: Vec<(u32, u32, f64)> = contacts.filter(|c| c.2.is_finite()).collect();
    let max = all.iter().map(|c| c.2).fold(0.0, f64::max);
    if max <= 0.0 {
        return (0.0, Vec::new());
    }
    let kept = all
        .into_iter()
        .filter(|c| c.2 >= CHAIN_FRACTION * max)
        .map(|(i, j, f)| (i, j, (100.0 * f / max).round().clamp(1.0, 100.0) as u8))
        .collect();
    (max, kept)
}

/// The frame of a state (the run's final one).
fn frame_of_state(state: &RunState) -> Frame {
    let poses = state
        .particles
        .iter()
        .map(|p| {
            [
                q(p.position.x, LENGTH_UNIT_M),
                q(p.position.y, LENGTH_UNIT_M),
                angle(p.angle_rad),
            ]
        })
        .collect();
    let (max_force_n, chains) = chains(state.contacts.iter().map(|c| (c.i, c.j, c.force_on_i.length())));
    Frame {
        time_s: state.time_s,
        poses,
        max_force_n,
        chains,
    }
}

/// The `(time, file)` entries of a `.pvd` index.
fn pvd_entries(text: &str) -> Vec<(f64, String)> {
    let attr = |line: &str, name: &str| -> Option<String> {
        let start = line.find(&format!("{name}=\""))? + name.len() + 2;
        let len = line[start..].find('"')?;
        Some(line[start..start + len].to_string())
    };
    text.lines()
        .filter(|l| l.contains("<DataSet"))
        .filter_map(|l| {
            let t = attr(l, "timestep")?.parse().ok()?;
            let file = attr(l, "file")?.replace("&amp;", "&");
            Some((t, file))
        })
        .collect()
}

/// The numbers of the `DataArray` named `name` in a `.vtp` document.
fn data_array(text: &str, name: &str) -> Option<Vec<f64>> {
    let at = text.find(&format!("Name=\"{name}\""))?;
    let start = at + text[at..].find('>')? + 1;
    let end = start + text[start..].find("</DataArray>")?;
    text[start..end].split_whitespace().map(|s| s.parse().ok()).collect()
}

/// A frame read from a particle snapshot and its contact snapshot; `None`
/// when either is missing or not what the run writes.
fn frame_of_files(dir: &Path, time_s: f64, particles_file: &str, particles: usize) -> Option<Frame> {
    let text = std::fs::read_to_string(dir.join(particles_file)).ok()?;
    let index = data_array(&text, "index")?;
    let angles = data_array(&text, "angle")?;
    let points = data_array(&text, "Points")?;
    if index.len() != particles || angles.len() != particles || points.len() != 3 * particles {
        return None;
    }
    let mut poses = vec![[0i64; 3]; particles];
    let mut by_centre = HashMap::with_capacity(particles);
    for k in 0..particles {
        let i = index[k] as usize;
        let (x, y) = (points[3 * k], points[3 * k + 1]);
        *poses.get_mut(i)? = [q(x, LENGTH_UNIT_M), q(y, LENGTH_UNIT_M), angle(angles[k])];
        by_centre.insert((x.to_bits(), y.to_bits()), i as u32);
    }
    // The contacts of the same snapshot: particle-particle lines join the
    // two centres exactly (the same numbers as the particles').
    let contacts_file = particles_file.replacen("particles_", "contacts_", 1);
    let (max_force_n, chains) = match std::fs::read_to_string(dir.join(contacts_file)) {
        Ok(text) => {
            let kind = data_array(&text, "kind").unwrap_or_default();
            let force = data_array(&text, "force_magnitude").unwrap_or_default();
            let points = data_array(&text, "Points").unwrap_or_default();
            let lines = kind.len().min(force.len()).min(points.len() / 6);
            let centre = |k: usize| by_centre.get(&(points[k].to_bits(), points[k + 1].to_bits())).copied();
            chains((0..lines).filter(|&l| kind[l] == 0.0).filter_map(|l| {
                let (i, j) = (centre(6 * l)?, centre(6 * l + 3)?);
                Some((i.min(j), i.max(j), force[l]))
            }))
        }
        Err(_) => (0.0, Vec::new()),
    };
    Some(Frame {
        time_s,
        poses,
        max_force_n,
        chains,
    })
}

/// The playback of the run in `dir` whose final state is `state`: frames
/// from its snapshots (none: the final state alone).
pub fn playback(dir: &Path, state: &RunState, walls: &[WallGeometry]) -> Playback {
    let n = state.particles.len();
    let entries = std::fs::read_to_string(dir.join(PARTICLES_PVD))
        .map(|t| pvd_entries(&t))
        .unwrap_or_default();
    // Snapshots after the final state (an earlier run's) are not this run's.
    let entries: Vec<_> = entries.into_iter().filter(|(t, _)| *t <= state.time_s).collect();
    let cap = frame_cap(n);
    let mut frames: Vec<Frame> = spread(entries.len(), cap)
        .into_iter()
        .filter_map(|k| frame_of_files(dir, entries[k].0, &entries[k].1, n))
        .collect();
    let mut from_snapshots = frames.len();
    if frames.last().is_none_or(|f| f.time_s < state.time_s) {
        if frames.len() >= cap {
            frames.pop();
            from_snapshots -= 1;
        }
        frames.push(frame_of_state(state));
    }
    Playback {
        axes: state
            .particles
            .iter()
            .map(|p| [q(p.a_m, LENGTH_UNIT_M).max(1), q(p.b_m, LENGTH_UNIT_M).max(1)])
            .collect(),
        walls: walls
            .iter()
            .map(|w| {
                let (a, b) = (w.segment.start, w.segment.end);
                (
                    [
                        q(a.x, LENGTH_UNIT_M),
                        q(a.y, LENGTH_UNIT_M),
                        q(b.x, LENGTH_UNIT_M),
                        q(b.y, LENGTH_UNIT_M),
                    ],
                    w.removed,
                )
            })
            .collect(),
        frames,
        snapshots: entries.len(),
        from_snapshots,
    }
}

impl Playback {
    /// The drawing's bounds `[x_min, y_min, x_max, y_max]` (page units):
    /// every particle of every frame, the floors and roofs (walls more
    /// horizontal than vertical) whole, the other walls across but only as
    /// high as the particles reach (a frame's tall side walls above the
    /// fill would only shrink the drawing), with a margin.
    pub fn bounds(&self) -> [i64; 4] {
        let mut b = [i64::MAX, i64::MAX, i64::MIN, i64::MIN];
        let add = |b: &mut [i64; 4], x: i64, y: i64, r: i64| {
            b[0] = b[0].min(x - r);
            b[1] = b[1].min(y - r);
            b[2] = b[2].max(x + r);
            b[3] = b[3].max(y + r);
        };
        for f in &self.frames {
            for (p, a) in f.poses.iter().zip(&self.axes) {
                add(&mut b, p[0], p[1], a[0]);
            }
        }
        let particles = b;
        for (w, _) in &self.walls {
            let flat = (w[3] - w[1]).abs() <= (w[2] - w[0]).abs();
            for (x, y) in [(w[0], w[1]), (w[2], w[3])] {
                let y = if flat || particles[1] > particles[3] {
                    y
                } else {
                    y.clamp(particles[1], particles[3])
                };
                add(&mut b, x, y, 0);
            }
        }
        if b[0] > b[2] {
            return [0, 0, 1, 1];
        }
        let m = ((b[2] - b[0]).max(b[3] - b[1]) / 40).max(1);
        [b[0] - m, b[1] - m, b[2] + m, b[3] + m]
    }

    /// The frames as the page's JSON block: `unit` (m), `bounds`, `walls`
    /// (`[x1, y1, x2, y2, removed]`), `axes` (flat `a, b`), `frames[]`
    /// (`t` in s, `fmax` in N, `p` flat `x, y, angle`, `c` flat `i, j,
    /// percent`).
    pub fn json(&self) -> String {
        let mut s = String::with_capacity(64 * 1024);
        let b = self.bounds();
        let _ = write!(
            s,
            "{{\"unit\":{LENGTH_UNIT_M:?},\"angle_unit\":{ANGLE_UNIT_RAD:?},\"snapshots\":{},\"bounds\":[{},{},{},{}],\"walls\":[",
            self.snapshots, b[0], b[1], b[2], b[3]
        );
        for (k, (w, removed)) in self.walls.iter().enumerate() {
            let sep = if k > 0 { "," } else { "" };
            let _ = write!(s, "{sep}[{},{},{},{},{}]", w[0], w[1], w[2], w[3], u8::from(*removed));
        }
        s.push_str("],\n\"axes\":[");
        join(&mut s, self.axes.iter().flatten());
        s.push_str("],\n\"frames\":[");
        for (k, f) in self.frames.iter().enumerate() {
            if k > 0 {
                s.push_str(",\n");
            }
            let fmax = if f.max_force_n.is_finite() { f.max_force_n } else { 0.0 };
            let _ = write!(s, "{{\"t\":{},\"fmax\":{},\"p\":[", round6(f.time_s), round6(fmax));
            join(&mut s, f.poses.iter().flatten());
            s.push_str("],\"c\":[");
            let mut first = true;
            for (i, j, p) in &f.chains {
                let sep = if first { "" } else { "," };
                first = false;
                let _ = write!(s, "{sep}{i},{j},{p}");
            }
            s.push_str("]}");
        }
        s.push_str("]}");
        s
    }

    /// The final state as an inline SVG: the walls, the particles as
    /// ellipses (circles where `a = b`) to scale and the force chains (the contacts of at least a
    /// tenth of the largest force), y up; what the page shows without
    /// scripts.
    pub(crate) fn final_svg(&self) -> String {
        let b = self.bounds();
        let (w, h) = (b[2] - b[0], b[3] - b[1]);
        let px = 900.0_f64.min(900.0 * w as f64 / h.max(1) as f64);
        let mut s = String::new();
        let _ = write!(
            s,
            "<svg width=\"{:.0}\" height=\"{:.0}\" viewBox=\"{} {} {w} {h}\" role=\"img\" aria-label=\"final state\">\
             <rect x=\"{}\" y=\"{}\" width=\"{w}\" height=\"{h}\" fill=\"#fff\"/><g transform=\"scale(1,-1)\">",
            px,
            px * h as f64 / w.max(1) as f64,
            b[0],
            -b[3],
            b[0],
            -b[3]
        );
        // One screen pixel of the drawing 900 px tall, in page units.
        let unit = (w.max(h) as f64 / 900.0).max(1.0);
        let _ = write!(
            s,
            "<g fill=\"#d9cdb0\" stroke=\"#6b5a3a\" stroke-width=\"{:.0}\">",
            unit.max(1.0)
        );
        if let Some(f) = self.frames.last() {
            for (p, a) in f.poses.iter().zip(&self.axes) {
                if a[0] == a[1] {
                    let _ = write!(s, "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"/>", p[0], p[1], a[0]);
                    continue;
                }
                let deg = p[2] as f64 * ANGLE_UNIT_RAD.to_degrees();
                let _ = write!(
                    s,
                    "<ellipse cx=\"{}\" cy=\"{}\" rx=\"{}\" ry=\"{}\" transform=\"rotate({deg:.1} {} {})\"/>",
                    p[0], p[1], a[0], a[1], p[0], p[1]
                );
            }
            s.push_str("</g><g stroke=\"#c0392b\" stroke-linecap=\"round\">");
            for (i, j, pct) in f.chains.iter().filter(|c| c.2 >= 10) {
                if let (Some(a), Some(c)) = (f.poses.get(*i as usize), f.poses.get(*j as usize)) {
                    let _ = write!(
                        s,
                        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke-width=\"{:.0}\"/>",
                        a[0],
                        a[1],
                        c[0],
                        c[1],
                        (unit * 6.0 * f64::from(*pct) / 100.0).max(unit * 0.5)
                    );
                }
            }
        }
        let _ = write!(
            s,
            "</g><g stroke=\"#222\" stroke-width=\"{:.0}\" stroke-linecap=\"round\">",
            3.0 * unit
        );
        for (wall, removed) in &self.walls {
            let dash = if *removed {
                format!(" stroke-dasharray=\"{0:.0} {0:.0}\" opacity=\"0.5\"", 6.0 * unit)
            } else {
                String::new()
            };
            let _ = write!(
                s,
                "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"{dash}/>",
                wall[0], wall[1], wall[2], wall[3]
            );
        }
        s.push_str("</g></g></svg>");
        s
    }
}

fn round6(v: f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 { "0".to_string() } else { format!("{r}") }
}

fn join<'a>(s: &mut String, values: impl Iterator<Item = &'a i64>) {
    for (k, v) in values.enumerate() {
        if k > 0 {
            s.push(',');
        }
        let _ = write!(s, "{v}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_spread_over_the_snapshots_with_the_first_and_the_last() {
        assert_eq!(spread(3, 5), [0, 1, 2]);
        assert_eq!(spread(11, 3), [0, 5, 10]);
        let v = spread(1000, 7);
        assert_eq!((v.len(), v[0], v[6]), (7, 0, 999));
        assert!(frame_cap(179) == MAX_FRAMES && frame_cap(2000) < frame_cap(500) && frame_cap(1_000_000) == 2);
    }

    #[test]
    fn a_pvd_index_and_a_vtp_array_read_back() {
        let pvd = crate::vtk::pvd(&[
            (0.0, "vtk/particles_000000.vtp".into()),
            (0.25, "vtk/particles_000001.vtp".into()),
        ]);
        assert_eq!(
            pvd_entries(&pvd),
            [
                (0.0, "vtk/particles_000000.vtp".to_string()),
                (0.25, "vtk/particles_000001.vtp".to_string())
            ]
        );
        let doc = "<DataArray type=\"Float64\" Name=\"angle\" format=\"ascii\">\n0.5\n-1e-3\nnan\n</DataArray>";
        let v = data_array(doc, "angle").unwrap();
        assert_eq!((v[0], v[1], v[2].is_nan()), (0.5, -1e-3, true));
        assert_eq!(data_array(doc, "a"), None);
    }

    #[test]
    fn chains_keep_the_strong_contacts_in_percent_of_the_largest() {
        let (max, c) = chains([(0, 1, 10.0), (1, 2, 0.1), (2, 3, 5.0), (3, 4, f64::NAN)].into_iter());
        assert_eq!(max, 10.0);
        assert_eq!(c, [(0, 1, 100), (2, 3, 50)]);
        // Angles modulo pi: the ellipse is the same turned half a turn.
        assert_eq!(angle(std::f64::consts::PI + 0.5), 500);
        assert_eq!(angle(-0.5), angle(std::f64::consts::PI - 0.5));
    }
}
