//! The collector of a scenario's problems ([`Checks`]): each at its field
//! path, with the common range checks (positive, non-negative, ratios).
//! The validation ([`crate::validate`]) and every load's own check
//! ([`crate::loads::LoadPlugin::check`]) fill one.

#![expect(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > 0.0)` is meant: it refuses NaN too, which `x <= 0.0` would let through"
)]

use crate::error::Diagnostic;
use crate::units::{Dim, Quantity};

/// An interval of allowed values, each end open or closed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Whether the lower end is left out.
    pub lo_open: bool,
    /// Whether the upper end is left out.
    pub hi_open: bool,
}

/// The problems found in a scenario, each at its field path, with what is
/// allowed. A load's own check ([`crate::loads::LoadPlugin::check`])
/// gets one whose paths start at the load (`loads[0]`): it names fields
/// of its parameters (`pressure`, `ramp.time`).
#[derive(Debug, Default)]
pub struct Checks {
    prefix: String,
    out: Vec<Diagnostic>,
}

impl Checks {
    /// Checks whose field paths start at `prefix` (empty: the file).
    pub fn at(prefix: impl Into<String>) -> Self {
        Self {
            prefix: prefix.into(),
            out: Vec::new(),
        }
    }

    /// The full path of `field`: the prefix, then the field.
    pub fn path(&self, field: &str) -> String {
        match (self.prefix.is_empty(), field.is_empty()) {
            (true, _) => field.to_string(),
            (false, true) => self.prefix.clone(),
            (false, false) if field.starts_with('[') => format!("{}{field}", self.prefix),
            (false, false) => format!("{}.{field}", self.prefix),
        }
    }

    /// A problem at `field`: what is wrong, then `; allowed: ...`.
    pub fn push(&mut self, field: impl AsRef<str>, msg: impl Into<String>) {
        let path = self.path(field.as_ref());
        self.out.push(Diagnostic::new(path, msg));
    }

    /// Adds problems found elsewhere (their paths kept as they are).
    pub fn extend(&mut self, ds: impl IntoIterator<Item = Diagnostic>) {
        self.out.extend(ds);
    }

    /// Whether no problem was found.
    pub fn is_empty(&self) -> bool {
        self.out.is_empty()
    }

    /// The problems found.
    pub(crate) fn into_diagnostics(self) -> Vec<Diagnostic> {
        self.out
    }

    /// `q > 0`.
    pub fn positive<D: Dim>(&mut self, field: &str, q: Quantity<D>) {
        if !(q.si() > 0.0) {
            self.push(field, format!("{q} is not positive; allowed: a value > 0"));
        }
    }

    /// `q >= 0`.
    pub fn non_negative<D: Dim>(&mut self, field: &str, q: Quantity<D>) {
        if !(q.si() >= 0.0) {
            self.push(field, format!("{q} is negative; allowed: a value >= 0"));
        }
    }

    /// `v` finite in `range`; `what` names it in the message.
    pub fn ratio(&mut self, field: &str, v: f64, range: Interval, what: &str) {
        let ok_lo = if range.lo_open { v > range.lo } else { v >= range.lo };
        let ok_hi = if range.hi_open { v < range.hi } else { v <= range.hi };
        if !(v.is_finite() && ok_lo && ok_hi) {
            let l = if range.lo_open { '(' } else { '[' };
            let h = if range.hi_open { ')' } else { ']' };
            self.push(
                field,
                format!(
                    "{v} is out of range; allowed: {what} in {l}{}, {}{h}",
                    range.lo, range.hi
                ),
            );
        }
    }

    /// `v > 0`, finite.
    pub(crate) fn positive_ratio(&mut self, field: &str, v: f64) {
        if !(v > 0.0 && v.is_finite()) {
            self.push(field, format!("{v} is out of range; allowed: a ratio > 0"));
        }
    }

    /// A Poisson's ratio in `[0, 0.5)`.
    pub fn poisson(&mut self, field: &str, v: f64) {
        self.ratio(
            field,
            v,
            Interval {
                lo: 0.0,
                hi: 0.5,
                lo_open: false,
                hi_open: true,
            },
            "Poisson's ratio",
        );
    }

    /// A coefficient of friction `>= 0`, finite.
    pub fn friction(&mut self, field: &str, v: f64) {
        if !(v.is_finite() && v >= 0.0) {
            self.push(
                field,
                format!("{v} is out of range; allowed: a coefficient of friction >= 0 (finite)"),
            );
        }
    }
}
