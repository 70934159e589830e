//! Errors a user can act on: each names the file, the line and column where
//! known, the field, what is wrong and what is allowed, printed as
//!
//! ```text
//! FILE:LINE:COL: field `x.y`: problem; allowed: ...
//! ```

use std::fmt;

use crate::spans::Position;

/// One problem in a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// The field path (`fill[0].grain.radius`); empty for the file as a
    /// whole (e.g. a syntax error outside any field).
    pub path: String,
    /// Line and column in the file, where known.
    pub position: Option<Position>,
    /// What is wrong, with what is allowed (`...; allowed: ...`).
    pub message: String,
}

impl Diagnostic {
    /// A diagnostic at `path`, without a position yet.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            position: None,
            message: message.into(),
        }
    }

    /// Formats the diagnostic for the file named `file`.
    pub fn render(&self, file: &str) -> String {
        let mut s = String::from(file);
        if let Some(p) = self.position {
            s.push_str(&format!(":{}:{}", p.line, p.col));
        }
        s.push_str(": ");
        if !self.path.is_empty() {
            s.push_str(&format!("field `{}`: ", self.path));
        }
        s.push_str(&self.message);
        s
    }
}

/// What kind of failure loading a scenario was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file could not be read (missing, unreadable): not the file's
    /// fault; the runner exits with code 1.
    Io,
    /// The scenario is malformed or invalid: the runner exits with code 2.
    Invalid,
}

/// Why a scenario could not be loaded: the file and every problem found.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// The file's name as given (or `<embedded ...>`).
    pub file: String,
    /// I/O or invalid input.
    pub kind: ErrorKind,
    /// The problems, in the order found (at least one).
    pub diagnostics: Vec<Diagnostic>,
}

impl ScenarioError {
    /// An invalid scenario with these problems.
    pub fn invalid(file: impl Into<String>, diagnostics: Vec<Diagnostic>) -> Self {
        Self {
            file: file.into(),
            kind: ErrorKind::Invalid,
            diagnostics,
        }
    }

    /// A file that could not be read.
    pub fn io(file: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            kind: ErrorKind::Io,
            diagnostics: vec![Diagnostic::new("", message)],
        }
    }

    /// The exit code the runner uses for this error: 1 for I/O, 2 for bad
    /// input.
    pub fn exit_code(&self) -> u8 {
        match self.kind {
            ErrorKind::Io => 1,
            ErrorKind::Invalid => 2,
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, d) in self.diagnostics.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            write!(f, "{}", d.render(&self.file))?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}

/// Levenshtein distance, for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != *cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The closest of `candidates` to `found`, if close enough to be a typo.
pub(crate) fn did_you_mean<'a>(found: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (edit_distance(found, c), *c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn list(items: &[&str]) -> String {
    if items.is_empty() {
        "none".into()
    } else {
        items.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
    }
}

/// A message for a RON error, and the field name it concerns when the
/// error is about one field inside the failing struct (a missing or unknown
/// field, which serde reports at the struct).
pub(crate) fn describe_ron_error(e: &ron::Error) -> (String, Option<String>) {
    use ron::Error as E;
    match e {
        E::NoSuchStructField { expected, found, outer } => {
            let mut m = match outer {
                Some(o) => format!("unknown field `{found}` in `{o}`"),
                None => format!("unknown field `{found}`"),
            };
            if let Some(s) = did_you_mean(found, expected) {
                m.push_str(&format!(" (did you mean `{s}`?)"));
            }
            m.push_str(&format!("; allowed: {}", list(expected)));
            (m, Some(found.clone()))
        }
        E::MissingStructField { field, outer } => {
            let what = crate::help::field_help(field).unwrap_or("see docs/scenario.md");
            let m = match outer {
                Some(o) => format!("missing (required in `{o}`); allowed: {what}"),
                None => format!("missing (required); allowed: {what}"),
            };
            (m, Some((*field).to_string()))
        }
        E::DuplicateStructField { field, .. } => (
            "given twice; allowed: each field at most once".to_string(),
            Some((*field).to_string()),
        ),
        E::NoSuchEnumVariant { expected, found, outer } => {
            let mut m = match outer {
                Some(o) => format!("unknown variant `{found}` of `{o}`"),
                None => format!("unknown variant `{found}`"),
            };
            if let Some(s) = did_you_mean(found, expected) {
                m.push_str(&format!(" (did you mean `{s}`?)"));
            }
            m.push_str(&format!("; allowed: {}", list(expected)));
            (m, None)
        }
        E::InvalidValueForType { expected, found } => (format!("found {found}; allowed: {expected}"), None),
        E::ExpectedDifferentLength { expected, found } => {
            (format!("found {found} elements; allowed: {expected}"), None)
        }
        E::Message(m) => (m.clone(), None),
        E::ExpectedInteger => ("expected a whole number".into(), None),
        E::ExpectedFloat => ("expected a number".into(), None),
        E::ExpectedBoolean => ("expected `true` or `false`".into(), None),
        E::ExpectedString | E::ExpectedStringEnd => ("expected a string in double quotes".into(), None),
        E::IntegerOutOfBounds => ("the whole number is out of range".into(), None),
        other => (format!("syntax: {other}"), None),
    }
}
