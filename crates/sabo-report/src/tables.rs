//! The CSV tables of a results folder, written from a record and its
//! analysis, and the three state tables read back into a record.
//!
//! Columns (units in the names; docs/outputs.md describes each):
//!
//! - `particles.csv`: the final state of every particle, and its mass.
//! - `contacts.csv`: every particle-particle contact.
//! - `wall_contacts.csv`: every particle-wall contact, with its height,
//!   depth and the particle's omega.
//! - `wall_pressure.csv`: every wall's pressure profile in bins.
//! - `earth_pressure_coefficient.csv`: K per side-wall particle, eq. 23 in
//!   its height and depth readings, and against the measured vertical
//!   stress.
//! - `stress_profile.csv`: the Love-Weber stress of each slice.

use glam::DVec2;

use crate::ReportError;
use crate::analysis::{Analysis, Axis, WallRole};
use crate::csv::{Table, Writer, num, text};
use crate::record::{ContactRow, ParticleRow, RunState, WallContactRow, WallGeometry};

/// The header of `particles.csv`.
pub(crate) const PARTICLES_HEADER: [&str; 13] = [
    "index",
    "x_m",
    "y_m",
    "angle_rad",
    "a_m",
    "b_m",
    "vx_m_per_s",
    "vy_m_per_s",
    "omega_rad_per_s",
    "fx_n",
    "fy_n",
    "moment_n_m",
    "mass_kg",
];

/// `particles.csv`: one row per particle, by index.
pub fn particles_csv(state: &RunState) -> String {
    let mut w = Writer::new(&PARTICLES_HEADER);
    for p in &state.particles {
        w.row(&[
            p.index.to_string(),
            num(p.position.x),
            num(p.position.y),
            num(p.angle_rad),
            num(p.a_m),
            num(p.b_m),
            num(p.velocity.x),
            num(p.velocity.y),
            num(p.angular_velocity),
            num(p.force.x),
            num(p.force.y),
            num(p.moment),
            num(p.mass_kg),
        ]);
    }
    w.finish()
}

/// The header of `contacts.csv`.
pub(crate) const CONTACTS_HEADER: [&str; 13] = [
    "i",
    "j",
    "x_m",
    "y_m",
    "width_m",
    "omega_rad",
    "normal_x",
    "normal_y",
    "normal_force_n",
    "shear_force_n",
    "fx_on_i_n",
    "fy_on_i_n",
    "overlap_m",
];

/// `contacts.csv`: one row per particle-particle contact (i < j): point,
/// width, the chord's angle omega, normal (i to j), forces, force on i.
pub fn contacts_csv(state: &RunState) -> String {
    let mut w = Writer::new(&CONTACTS_HEADER);
    for c in &state.contacts {
        w.row(&[
            c.i.to_string(),
            c.j.to_string(),
            num(c.point.x),
            num(c.point.y),
            num(c.width_m),
            num(c.omega_rad),
            num(c.normal.x),
            num(c.normal.y),
            num(c.normal_force_n),
            num(c.shear_force_n),
            num(c.force_on_i.x),
            num(c.force_on_i.y),
            num(c.overlap_m),
        ]);
    }
    w.finish()
}

/// The header of `wall_contacts.csv`.
pub(crate) const WALL_CONTACTS_HEADER: [&str; 15] = [
    "wall",
    "particle",
    "x_m",
    "y_m",
    "width_m",
    "normal_x",
    "normal_y",
    "normal_force_n",
    "shear_force_n",
    "wall_fx_n",
    "wall_fy_n",
    "overlap_m",
    "height_m",
    "depth_m",
    "particle_omega_deg",
];

/// `wall_contacts.csv`: one row per particle-wall contact, by particle
/// then wall: point, width, normal (particle into wall), normal and shear
/// (tangential) force, force on the wall, overlap, height above the base,
/// depth below the fill surface, and the particle's omega.
pub fn wall_contacts_csv(state: &RunState, walls: &[WallGeometry], analysis: &Analysis) -> String {
    let mut w = Writer::new(&WALL_CONTACTS_HEADER);
    let base = analysis.fill.base_elevation_m;
    let height = analysis.fill.height_m;
    for c in &state.wall_contacts {
        let name = walls.get(c.wall).map_or("?", |w| w.name.as_str());
        let h = c.point.y - base;
        w.row(&[
            text(name),
            c.particle.to_string(),
            num(c.point.x),
            num(c.point.y),
            num(c.width_m),
            num(c.normal.x),
            num(c.normal.y),
            num(c.normal_force_n),
            num(c.shear_force_n),
            num(c.force_on_wall.x),
            num(c.force_on_wall.y),
            num(c.overlap_m),
            num(h),
            num(height - h),
            num(analysis
                .particle_omega_deg
                .get(c.particle as usize)
                .copied()
                .unwrap_or(f64::NAN)),
        ]);
    }
    w.finish()
}

/// `wall_pressure.csv`: every wall's profile, bin by bin.
pub fn wall_pressure_csv(analysis: &Analysis) -> String {
    let mut w = Writer::new(&[
        "wall",
        "role",
        "axis",
        "from_m",
        "to_m",
        "centre_m",
        "depth_at_centre_m",
        "contacts",
        "normal_force_n",
        "tangential_force_n",
        "pressure_pa",
        "geostatic_pa",
    ]);
    let h = analysis.fill.height_m;
    for wall in &analysis.walls {
        let axis = wall.role.axis();
        for b in &wall.profile {
            w.row(&[
                text(&wall.name),
                role_name(wall.role).into(),
                axis.name().into(),
                num(b.from_m),
                num(b.to_m),
                num(b.centre_m()),
                num(if axis == Axis::Height {
                    h - b.centre_m()
                } else {
                    f64::NAN
                }),
                b.contacts.to_string(),
                num(b.normal_force_n),
                num(b.tangential_force_n),
                num(b.pressure_pa),
                num(b.geostatic_pa),
            ]);
        }
    }
    w.finish()
}

/// The name of a role in tables.
pub(crate) fn role_name(r: WallRole) -> &'static str {
    match r {
        WallRole::Floor => "floor",
        WallRole::Side => "side",
        WallRole::Roof => "roof",
    }
}

/// `earth_pressure_coefficient.csv`: one row per side-wall contact.
pub fn earth_pressure_coefficient_csv(analysis: &Analysis) -> String {
    let mut w = Writer::new(&[
        "wall",
        "particle",
        "height_m",
        "depth_m",
        "p_h_n",
        "contact_spacing_m",
        "sigma_h_pa",
        "sigma_vmax_pa",
        "fill_height_m",
        "sigma_v_height_pa",
        "k_height",
        "sigma_v_depth_pa",
        "k_depth",
        "sigma_v_measured_pa",
        "k_measured",
        "omega_deg",
    ]);
    for c in &analysis.wall_contacts {
        let wall = &analysis.walls[c.wall];
        if wall.role != WallRole::Side {
            continue;
        }
        w.row(&[
            text(&wall.name),
            c.particle.to_string(),
            num(c.height_m),
            num(c.depth_m),
            num(c.normal_force_n),
            num(wall.contact_spacing_m),
            num(c.sigma_h_pa),
            num(analysis.fill.sigma_vmax_pa),
            num(analysis.fill.height_m),
            num(c.sigma_v_height_pa),
            num(c.k_height),
            num(c.sigma_v_depth_pa),
            num(c.k_depth),
            num(c.sigma_v_measured_pa),
            num(c.k_measured),
            num(c.omega_deg),
        ]);
    }
    w.finish()
}

/// `stress_profile.csv`: the measured stress of each slice.
pub fn stress_profile_csv(analysis: &Analysis) -> String {
    let mut w = Writer::new(&[
        "from_m",
        "to_m",
        "centre_m",
        "depth_at_centre_m",
        "particles",
        "solid_fraction",
        "sigma_v_pa",
        "sigma_h_pa",
        "sigma_xy_pa",
        "k_bulk",
    ]);
    for s in &analysis.stress {
        w.row(&[
            num(s.from_m),
            num(s.to_m),
            num(s.centre_m()),
            num(analysis.fill.height_m - s.centre_m()),
            s.particles.to_string(),
            num(s.solid_fraction),
            num(s.sigma_v_pa),
            num(s.sigma_h_pa),
            num(s.sigma_xy_pa),
            num(s.k_bulk()),
        ]);
    }
    w.finish()
}

fn vec2(t: &Table, row: usize, x: &str, y: &str) -> Result<DVec2, ReportError> {
    Ok(DVec2::new(t.f64(row, x)?, t.f64(row, y)?))
}

/// Reads `particles.csv`, `contacts.csv` and `wall_contacts.csv` (their
/// texts, named for errors) back into a state at time `time_s`; wall names
/// are looked up in `walls`.
pub fn read_state(
    particles: (&str, &str),
    contacts: (&str, &str),
    wall_contacts: (&str, &str),
    walls: &[WallGeometry],
    time_s: f64,
) -> Result<RunState, ReportError> {
    let t = Table::parse(particles.0, particles.1)?;
    let mut ps = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        ps.push(ParticleRow {
            index: t.u32(r, "index")?,
            position: vec2(&t, r, "x_m", "y_m")?,
            angle_rad: t.f64(r, "angle_rad")?,
            a_m: t.f64(r, "a_m")?,
            b_m: t.f64(r, "b_m")?,
            velocity: vec2(&t, r, "vx_m_per_s", "vy_m_per_s")?,
            angular_velocity: t.f64(r, "omega_rad_per_s")?,
            force: vec2(&t, r, "fx_n", "fy_n")?,
            moment: t.f64(r, "moment_n_m")?,
            mass_kg: t.f64(r, "mass_kg")?,
        });
    }
    if ps.iter().enumerate().any(|(k, p)| p.index as usize != k) {
        return Err(ReportError::Format(format!(
            "{}: particles must be listed by index 0, 1, 2, ...",
            particles.1
        )));
    }
    let t = Table::parse(contacts.0, contacts.1)?;
    let mut cs = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        cs.push(ContactRow {
            i: t.u32(r, "i")?,
            j: t.u32(r, "j")?,
            point: vec2(&t, r, "x_m", "y_m")?,
            width_m: t.f64(r, "width_m")?,
            omega_rad: t.f64(r, "omega_rad")?,
            normal: vec2(&t, r, "normal_x", "normal_y")?,
            normal_force_n: t.f64(r, "normal_force_n")?,
            shear_force_n: t.f64(r, "shear_force_n")?,
            force_on_i: vec2(&t, r, "fx_on_i_n", "fy_on_i_n")?,
            overlap_m: t.f64(r, "overlap_m")?,
        });
    }
    let t = Table::parse(wall_contacts.0, wall_contacts.1)?;
    let mut ws = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        let name = t.str(r, "wall")?;
        let wall = walls.iter().position(|w| w.name == name).ok_or_else(|| {
            ReportError::Format(format!(
                "{}:{}: wall `{name}` is not a wall of the scenario",
                wall_contacts.1,
                r + 2
            ))
        })?;
        ws.push(WallContactRow {
            wall,
            particle: t.u32(r, "particle")?,
            point: vec2(&t, r, "x_m", "y_m")?,
            width_m: t.f64(r, "width_m")?,
            normal: vec2(&t, r, "normal_x", "normal_y")?,
            normal_force_n: t.f64(r, "normal_force_n")?,
            shear_force_n: t.f64(r, "shear_force_n")?,
            force_on_wall: vec2(&t, r, "wall_fx_n", "wall_fy_n")?,
            overlap_m: t.f64(r, "overlap_m")?,
        });
    }
    Ok(RunState {
        time_s,
        particles: ps,
        contacts: cs,
        wall_contacts: ws,
    })
}
