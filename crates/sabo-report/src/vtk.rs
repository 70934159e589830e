//! ParaView output: VTK XML PolyData (`.vtp`, ASCII) snapshots and `.pvd`
//! time indexes, written by hand (a few elements; vtkio is stale).
//!
//! - `vtk/particles_NNNNNN.vtp`: one point (vertex) per particle centre
//!   (z = 0), with point data `index`, `a`, `b` (semi-axes, m), `angle`
//!   (rad), `major_axis` and `minor_axis` (vectors `a (cos phi, sin phi)`
//!   and `b (-sin phi, cos phi)`, for ParaView's glyphs), `velocity` (m/s),
//!   `angular_velocity` (rad/s), `force` (N), `moment` (N m), `mass` (kg).
//! - `vtk/contacts_NNNNNN.vtp`: one line per contact, with its own two
//!   points: centre to centre for particle-particle contacts, centre to
//!   the contact point for wall contacts; cell data `kind` (0 particle, 1
//!   wall), `normal_force`, `shear_force` (N), `force` (the vector the
//!   first body applies to the second, N), `force_magnitude` (N).
//! - `vtk/frame.vtp`: the walls as lines, cell data `wall` (index).
//! - `particles.pvd`, `contacts.pvd` in the results folder: the time index
//!   (`timestep` = simulated time, s) of the snapshots.
//!
//! Open a `.pvd` in ParaView and press play; for ellipses, apply a Glyph
//! filter (2D glyph, oriented by `major_axis`) or a Tensor Glyph.

use std::fmt::Write;

use crate::record::{RunState, WallGeometry};

fn array3(out: &mut String, name: &str, values: impl Iterator<Item = [f64; 3]>) {
    let _ = writeln!(
        out,
        r#"<DataArray type="Float64" Name="{name}" NumberOfComponents="3" format="ascii">"#
    );
    for v in values {
        let _ = writeln!(out, "{} {} {}", v[0], v[1], v[2]);
    }
    out.push_str("</DataArray>\n");
}

fn array1(out: &mut String, ty: &str, name: &str, values: impl Iterator<Item = String>) {
    let _ = writeln!(out, r#"<DataArray type="{ty}" Name="{name}" format="ascii">"#);
    for v in values {
        out.push_str(&v);
        out.push('\n');
    }
    out.push_str("</DataArray>\n");
}

fn f(v: f64) -> String {
    // ParaView reads `nan`, not Rust's `NaN`.
    if v.is_finite() { format!("{v}") } else { "nan".into() }
}

fn header(points: usize, verts: usize, lines: usize) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n<Piece NumberOfPoints=\"{points}\" NumberOfVerts=\"{verts}\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    )
}

const FOOTER: &str = "</Piece>\n</PolyData>\n</VTKFile>\n";

/// The connectivity and offsets of cells of `size` consecutive points each.
fn cells(out: &mut String, tag: &str, count: usize, size: usize) {
    let _ = writeln!(out, "<{tag}>");
    array1(out, "Int64", "connectivity", (0..count * size).map(|k| k.to_string()));
    array1(out, "Int64", "offsets", (1..=count).map(|k| (k * size).to_string()));
    let _ = writeln!(out, "</{tag}>");
}

/// The particle snapshot of `state` as a `.vtp` document.
pub(crate) fn particles_vtp(state: &RunState) -> String {
    let ps = &state.particles;
    let mut out = header(ps.len(), ps.len(), 0);
    out.push_str("<PointData Scalars=\"a\" Vectors=\"velocity\">\n");
    array1(&mut out, "Int32", "index", ps.iter().map(|p| p.index.to_string()));
    array1(&mut out, "Float64", "a", ps.iter().map(|p| f(p.a_m)));
    array1(&mut out, "Float64", "b", ps.iter().map(|p| f(p.b_m)));
    array1(&mut out, "Float64", "angle", ps.iter().map(|p| f(p.angle_rad)));
    array3(
        &mut out,
        "major_axis",
        ps.iter()
            .map(|p| [p.a_m * p.angle_rad.cos(), p.a_m * p.angle_rad.sin(), 0.0]),
    );
    array3(
        &mut out,
        "minor_axis",
        ps.iter()
            .map(|p| [-p.b_m * p.angle_rad.sin(), p.b_m * p.angle_rad.cos(), 0.0]),
    );
    array3(
        &mut out,
        "velocity",
        ps.iter().map(|p| [p.velocity.x, p.velocity.y, 0.0]),
    );
    array1(
        &mut out,
        "Float64",
        "angular_velocity",
        ps.iter().map(|p| f(p.angular_velocity)),
    );
    array3(&mut out, "force", ps.iter().map(|p| [p.force.x, p.force.y, 0.0]));
    array1(&mut out, "Float64", "moment", ps.iter().map(|p| f(p.moment)));
    array1(&mut out, "Float64", "mass", ps.iter().map(|p| f(p.mass_kg)));
    out.push_str("</PointData>\n<Points>\n");
    array3(&mut out, "Points", ps.iter().map(|p| [p.position.x, p.position.y, 0.0]));
    out.push_str("</Points>\n");
    cells(&mut out, "Verts", ps.len(), 1);
    out.push_str(FOOTER);
    out
}

/// The contact snapshot of `state` as a `.vtp` document.
pub(crate) fn contacts_vtp(state: &RunState) -> String {
    struct Line {
        a: glam::DVec2,
        b: glam::DVec2,
        kind: u8,
        normal: f64,
        shear: f64,
        force: glam::DVec2,
    }
    let centre = |i: u32| state.particles.get(i as usize).map(|p| p.position);
    let mut lines = Vec::new();
    for c in &state.contacts {
        if let (Some(a), Some(b)) = (centre(c.i), centre(c.j)) {
            lines.push(Line {
                a,
                b,
                kind: 0,
                normal: c.normal_force_n,
                shear: c.shear_force_n,
                force: -c.force_on_i,
            });
        }
    }
    for c in &state.wall_contacts {
        if let Some(a) = centre(c.particle) {
            lines.push(Line {
                a,
                b: c.point,
                kind: 1,
                normal: c.normal_force_n,
                shear: c.shear_force_n,
                force: c.force_on_wall,
            });
        }
    }
    let mut out = header(2 * lines.len(), 0, lines.len());
    out.push_str("<CellData Scalars=\"force_magnitude\" Vectors=\"force\">\n");
    array1(&mut out, "UInt8", "kind", lines.iter().map(|l| l.kind.to_string()));
    array1(&mut out, "Float64", "normal_force", lines.iter().map(|l| f(l.normal)));
    array1(&mut out, "Float64", "shear_force", lines.iter().map(|l| f(l.shear)));
    array3(&mut out, "force", lines.iter().map(|l| [l.force.x, l.force.y, 0.0]));
    array1(
        &mut out,
        "Float64",
        "force_magnitude",
        lines.iter().map(|l| f(l.force.length())),
    );
    out.push_str("</CellData>\n<Points>\n");
    array3(
        &mut out,
        "Points",
        lines.iter().flat_map(|l| [[l.a.x, l.a.y, 0.0], [l.b.x, l.b.y, 0.0]]),
    );
    out.push_str("</Points>\n");
    cells(&mut out, "Lines", lines.len(), 2);
    out.push_str(FOOTER);
    out
}

/// The walls as a `.vtp` document of lines.
pub(crate) fn frame_vtp(walls: &[WallGeometry]) -> String {
    let mut out = header(2 * walls.len(), 0, walls.len());
    out.push_str("<CellData Scalars=\"wall\">\n");
    array1(&mut out, "Int32", "wall", (0..walls.len()).map(|k| k.to_string()));
    out.push_str("</CellData>\n<Points>\n");
    array3(
        &mut out,
        "Points",
        walls.iter().flat_map(|w| {
            let (a, b) = (w.segment.start, w.segment.end);
            [[a.x, a.y, 0.0], [b.x, b.y, 0.0]]
        }),
    );
    out.push_str("</Points>\n");
    cells(&mut out, "Lines", walls.len(), 2);
    out.push_str(FOOTER);
    out
}

/// A `.pvd` time index: `(time in s, file relative to the .pvd)` pairs.
pub fn pvd(entries: &[(f64, String)]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, file) in entries {
        let _ = writeln!(
            out,
            r#"<DataSet timestep="{t}" group="" part="0" file="{}"/>"#,
            crate::figures::svg::escape(file)
        );
    }
    out.push_str("</Collection>\n</VTKFile>\n");
    out
}

/// One snapshot's files, made by [`VtkSeries::snapshot`] with the series'
/// index already advanced to it: the particle and contact documents, the
/// frame with the first snapshot, and the two `.pvd` indexes. It owns its
/// data, so [`Snapshot::write`] may run on another thread while the run
/// steps on.
#[derive(Clone, Debug)]
pub struct Snapshot {
    state: RunState,
    /// `vtk/frame.vtp`, with the first snapshot only.
    frame: Option<String>,
    particles_file: String,
    contacts_file: String,
    particles_pvd: String,
    contacts_pvd: String,
}

impl Snapshot {
    /// Writes the snapshot into `dir`/vtk/ and then the two `.pvd` indexes
    /// into `dir`, each file atomically, the snapshot's files durable
    /// before an index names them.
    pub fn write(&self, dir: &crate::ResultsDir) -> std::io::Result<()> {
        use crate::results_dir::{CONTACTS_PVD, PARTICLES_PVD, VTK_DIR};
        // Every time: a resumed series may find the folder gone.
        std::fs::create_dir_all(dir.path().join(VTK_DIR))?;
        let mut files = Vec::with_capacity(3);
        if let Some(frame) = &self.frame {
            files.push((format!("{VTK_DIR}/frame.vtp"), frame.clone()));
        }
        files.push((self.particles_file.clone(), particles_vtp(&self.state)));
        files.push((self.contacts_file.clone(), contacts_vtp(&self.state)));
        dir.write_all_atomic(&files)?;
        dir.write_all_atomic(&[(PARTICLES_PVD, &self.particles_pvd), (CONTACTS_PVD, &self.contacts_pvd)])
    }
}

/// The snapshot series of a run: when the next one is due, and the index
/// so far. The runner calls [`VtkSeries::due`] between steps and
/// [`VtkSeries::write`] (or [`VtkSeries::snapshot`], to write it elsewhere)
/// when it says so, and once more at the end. It is serializable, so a
/// checkpoint can carry it and a resumed run continues the same series.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VtkSeries {
    interval: f64,
    /// The next snapshot is due at `next * interval`.
    next: u64,
    particles: Vec<(f64, String)>,
    contacts: Vec<(f64, String)>,
    /// Time of the last snapshot (none yet: `None`).
    last_time: Option<f64>,
}

impl VtkSeries {
    /// A series with a snapshot every `interval` s of simulated time, the
    /// first at t = 0.
    pub fn new(interval: f64) -> Self {
        Self {
            interval,
            next: 0,
            particles: Vec::new(),
            contacts: Vec::new(),
            last_time: None,
        }
    }

    /// True when a snapshot is due at simulated time `t` (s).
    pub fn due(&self, t: f64) -> bool {
        t >= (self.next as f64 - 1e-9) * self.interval
    }

    /// Number of snapshots taken.
    pub fn len(&self) -> usize {
        self.particles.len()
    }

    /// True before the first snapshot.
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// The snapshot of `state`, entered in the index (the walls go into
    /// `vtk/frame.vtp` with the first one), or `None` when one at this
    /// time exists already. The series counts it as written: write it
    /// ([`Snapshot::write`]) before the series is saved in a checkpoint.
    pub fn snapshot(&mut self, state: RunState, walls: &[WallGeometry]) -> Option<Snapshot> {
        use crate::results_dir::VTK_DIR;
        if self.last_time.is_some_and(|t| state.time_s <= t) {
            return None;
        }
        let frame = self.is_empty().then(|| frame_vtp(walls));
        let k = self.len();
        let particles_file = format!("{VTK_DIR}/particles_{k:06}.vtp");
        let contacts_file = format!("{VTK_DIR}/contacts_{k:06}.vtp");
        self.particles.push((state.time_s, particles_file.clone()));
        self.contacts.push((state.time_s, contacts_file.clone()));
        self.last_time = Some(state.time_s);
        self.next = (state.time_s / self.interval + 1e-9).floor() as u64 + 1;
        Some(Snapshot {
            state,
            frame,
            particles_file,
            contacts_file,
            particles_pvd: pvd(&self.particles),
            contacts_pvd: pvd(&self.contacts),
        })
    }

    /// Writes the snapshot of `state` into `dir`/vtk/ and rewrites the
    /// two `.pvd` indexes (atomically), unless one at this time exists
    /// already ([`VtkSeries::snapshot`], then [`Snapshot::write`]).
    pub fn write(&mut self, dir: &crate::ResultsDir, state: &RunState, walls: &[WallGeometry]) -> std::io::Result<()> {
        match self.snapshot(state.clone(), walls) {
            Some(snapshot) => snapshot.write(dir),
            None => Ok(()),
        }
    }
}
