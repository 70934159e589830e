//! One verification case: what is checked, the expected value and its
//! source, the measured value, the tolerance and why, pass or fail; and a
//! section, a group of cases with its figures and findings.

/// One checked claim.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Short name, unique in its section.
    pub name: String,
    /// What is checked, in words.
    pub checked: String,
    /// The expected value (or range), as shown.
    pub expected: String,
    /// Where the expected value comes from: an equation, a paper section, a
    /// benchmark.
    pub source: String,
    /// The measured value, as shown.
    pub measured: String,
    /// The tolerance, as shown.
    pub tolerance: String,
    /// Why the tolerance is what it is.
    pub why: String,
    /// Whether the measured value meets the expectation.
    pub pass: bool,
    /// For a failing claim of the paper that our model does not reproduce
    /// and that is listed in [`crate::disagreements`]: what we found and
    /// why we think it differs. The case still fails.
    pub known: Option<String>,
}

/// Significant digits of the numbers a case shows.
pub(crate) const DIGITS: usize = 4;

/// `v` with `DIGITS` significant digits (plain for ordinary magnitudes,
/// exponent form otherwise).
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.prec$e}", prec = DIGITS - 1)
    } else {
        let decimals = if a == 0.0 {
            DIGITS - 1
        } else {
            (DIGITS as i32 - 1 - a.log10().floor() as i32).max(0) as usize
        };
        format!("{v:.decimals$}")
    }
}

/// Text of a case: what is checked and where the expectation comes from.
#[derive(Clone, Copy, Debug)]
pub struct Claim<'a> {
    /// The case's name.
    pub name: &'a str,
    /// What is checked.
    pub checked: &'a str,
    /// Source of the expected value.
    pub source: &'a str,
    /// Why the tolerance.
    pub why: &'a str,
}

impl Case {
    /// `measured` within the relative tolerance `rel` of `expected`.
    pub fn relative(claim: Claim<'_>, expected: f64, measured: f64, rel: f64) -> Self {
        let err = (measured - expected) / expected;
        Self::from_claim(
            claim,
            num(expected),
            format!("{} (rel. error {:+.2e})", num(measured), err),
            format!("{:.2}% relative", rel * 100.0),
            err.abs() <= rel,
        )
    }

    /// `measured` within the absolute tolerance `tol` of `expected`.
    pub fn absolute(claim: Claim<'_>, expected: f64, measured: f64, tol: f64) -> Self {
        let err = measured - expected;
        Self::from_claim(
            claim,
            num(expected),
            format!("{} (error {:+.2e})", num(measured), err),
            format!("+-{}", num(tol)),
            err.abs() <= tol,
        )
    }

    /// `measured` in `[lo, hi]` (either bound may be infinite).
    pub fn within(claim: Claim<'_>, lo: f64, hi: f64, measured: f64) -> Self {
        let expected = match (lo.is_finite(), hi.is_finite()) {
            (true, true) => format!("in [{}, {}]", num(lo), num(hi)),
            (true, false) => format!(">= {}", num(lo)),
            (false, true) => format!("<= {}", num(hi)),
            (false, false) => "any".to_string(),
        };
        Self::from_claim(
            claim,
            expected,
            num(measured),
            "the bounds".to_string(),
            measured >= lo && measured <= hi,
        )
    }

    /// A claim that is not a single number: `expected` and `measured` as
    /// text, `pass` decided by the caller.
    pub fn holds(claim: Claim<'_>, expected: String, measured: String, pass: bool) -> Self {
        Self::from_claim(claim, expected, measured, "exact".to_string(), pass)
    }

    /// A case from its parts.
    pub(crate) fn from_claim(
        claim: Claim<'_>,
        expected: String,
        measured: String,
        tolerance: String,
        pass: bool,
    ) -> Self {
        Self {
            name: claim.name.to_string(),
            checked: claim.checked.to_string(),
            expected,
            source: claim.source.to_string(),
            measured,
            tolerance,
            why: claim.why.to_string(),
            pass,
            known: None,
        }
    }

    /// A case that could not be measured (the run failed): a failure with
    /// the reason as its measured value.
    pub fn error(claim: Claim<'_>, reason: &str) -> Self {
        Self::from_claim(
            claim,
            "a measurement".to_string(),
            format!("none: {reason}"),
            "-".to_string(),
            false,
        )
    }
}

/// A figure of a section: an SVG document and its caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File stem under `figures/` (unique in the report).
    pub file: String,
    /// Caption.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// A group of cases: one benchmark or one of the paper's examples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Section {
    /// Title.
    pub title: String,
    /// What the section runs, its setup and references (plain text,
    /// paragraphs separated by blank lines).
    pub setup: String,
    /// The cases.
    pub cases: Vec<Case>,
    /// Tables of numbers beside the cases: a header and rows.
    pub tables: Vec<Table>,
    /// Figures.
    pub figures: Vec<Figure>,
    /// Findings: what the numbers say, disagreements explained.
    pub findings: Vec<String>,
    /// Wall time the section took (s).
    pub wall_time_s: f64,
}

/// A table of numbers shown beside the cases.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Caption.
    pub caption: String,
    /// Column headers.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Section {
    /// A section with a title and its setup text.
    pub fn new(title: &str, setup: &str) -> Self {
        Self {
            title: title.to_string(),
            setup: setup.to_string(),
            ..Self::default()
        }
    }

    /// Cases that passed and the number of cases.
    pub fn passed(&self) -> (usize, usize) {
        (self.cases.iter().filter(|c| c.pass).count(), self.cases.len())
    }

    /// Failing cases that are listed disagreements with the paper.
    pub(crate) fn known_failures(&self) -> usize {
        self.cases.iter().filter(|c| !c.pass && c.known.is_some()).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CLAIM: Claim<'static> = Claim {
        name: "n",
        checked: "c",
        source: "s",
        why: "w",
    };

    #[test]
    fn relative_fails_outside_its_tolerance() {
        assert!(Case::relative(CLAIM, 1.0, 1.009, 0.01).pass);
        assert!(!Case::relative(CLAIM, 1.0, 1.011, 0.01).pass);
        assert!(!Case::relative(CLAIM, 1.0, f64::NAN, 0.01).pass);
    }

    #[test]
    fn absolute_and_within_fail_outside() {
        assert!(Case::absolute(CLAIM, 0.0, -0.004, 0.005).pass);
        assert!(!Case::absolute(CLAIM, 0.0, 0.006, 0.005).pass);
        assert!(Case::within(CLAIM, 0.2, 0.3, 0.25).pass);
        assert!(!Case::within(CLAIM, 0.2, 0.3, 0.31).pass);
        assert!(!Case::within(CLAIM, 0.2, f64::INFINITY, f64::NAN).pass);
    }

    #[test]
    fn numbers_show_four_significant_digits() {
        assert_eq!(num(0.854_62), "0.8546");
        assert_eq!(num(123.456), "123.5");
        assert_eq!(num(2.0e-6), "2.000e-6");
        assert_eq!(num(0.0), "0.000");
    }
}
