//! Resolving a scenario: filling in the defaults that depend on other
//! fields, so that the resolved scenario says everything explicitly and a
//! run can be reproduced from it alone.
//!
//! - A packing's `region` defaults to the inside of the frame's rectangle.
//! - A lattice's `first_row` defaults to half its cell height plus its
//!   vertical gap (the first row a gap above the region's bottom).
//! - A packing's `seed` defaults to the scenario's `seed` plus the packing's
//!   index in `fill` (wrapping), so packings differ but stay reproducible.
//!
//! - A stage's `end` defaults to the scenario's `end`.
//! - A back pressure's `bottom` defaults to the frame rectangle's bottom.
//!
//! The context-free defaults (thickness, time step, ...) come from serde
//! when the file is read ([`crate::schema::defaults`]).

use crate::packing::{lattice_cell, lattice_pitch};
use crate::schema::*;

/// The inside of the frame's rectangle, if there is one.
pub(crate) fn frame_region(s: &Scenario) -> Option<Region> {
    let r = s.frame.rectangle.as_ref()?;
    let (x0, y0) = (r.origin.0.si(), r.origin.1.si());
    use crate::units::Length as L;
    Some(Region {
        x_min: L::from_si(x0),
        x_max: L::from_si(x0 + r.width.si()),
        y_min: L::from_si(y0),
        y_max: L::from_si(y0 + r.height.si()),
    })
}

/// Returns `s` with every context-dependent default filled in. Packings
/// without a region keep `None` where the frame has no rectangle (the
/// packing step reports it).
pub fn resolve(s: &Scenario) -> Scenario {
    let mut out = s.clone();
    let region = frame_region(s);
    for (k, p) in out.fill.iter_mut().enumerate() {
        let seed = s.seed.wrapping_add(k as u64);
        match p {
            Packing::Lattice(l) => {
                l.region = l.region.or(region);
                l.seed = l.seed.or(Some(seed));
                if l.first_row.is_none() {
                    let (hx, hy) = lattice_cell(l);
                    let (_, _, gap_y) = lattice_pitch(&l.spacing, hx, hy);
                    l.first_row = Some(crate::units::Length::from_si(hy + gap_y));
                }
            }
            Packing::Random(r) => {
                r.region = r.region.or(region);
                r.seed = r.seed.or(Some(seed));
            }
            Packing::NaturalPile(n) => {
                n.region = n.region.or(region);
                n.seed = n.seed.or(Some(seed));
            }
            Packing::Explicit(_) => {}
        }
    }
    let bottom = s.frame.rectangle.as_ref().map(|r| r.origin.1);
    let left = s.frame.rectangle.as_ref().map(|r| r.origin.0);
    let width = s.frame.rectangle.as_ref().map(|r| r.width);
    let resolve_load = |l: &mut Load| match l {
        Load::BackPressure(b) => b.bottom = b.bottom.or(bottom),
        Load::Surcharge(q) => {
            q.left = q.left.or(left);
            q.width = q.width.or(width);
        }
        Load::ServoWall(_) | Load::Custom(_) => {}
    };
    out.loads.iter_mut().for_each(resolve_load);
    for st in &mut out.stages {
        st.end = st.end.or(Some(s.end));
        st.loads.iter_mut().for_each(resolve_load);
    }
    out
}
