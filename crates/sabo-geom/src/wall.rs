//! A straight wall segment (docs/physics.md section 2, last paragraphs);
//! its contact with an ellipse is [`crate::contact::ellipse_wall()`].

use crate::{DVec2, perp};

/// A straight wall segment from `start` to `end` with the unit normal
/// `normal` pointing into the fill (the side where particles are).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// One end of the segment (m); the wall's lever arms are measured from it.
    pub start: DVec2,
    /// The other end (m).
    pub end: DVec2,
    /// Unit normal pointing into the fill.
    pub normal: DVec2,
}

impl Wall {
    /// The segment from `start` to `end`; the normal is the segment
    /// direction turned by +90 degrees (the fill is on the left going from
    /// `start` to `end`). `None` for a zero-length segment.
    pub fn new(start: DVec2, end: DVec2) -> Option<Self> {
        let dir = (end - start).try_normalize()?;
        Some(Self {
            start,
            end,
            normal: perp(dir),
        })
    }

    /// Signed distance of `p` from the wall's line, positive on the fill side.
    #[inline]
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        (p - self.start).dot(self.normal)
    }

    /// Length of the segment (m).
    pub fn length(&self) -> f64 {
        (self.end - self.start).length()
    }
}
