//! Reading RON into the schema's types with errors that point into the
//! file ([`deserialize_at`]): the whole scenario ([`crate::parse_str`]),
//! and a load's parameters, a part of it, into the load's own type
//! ([`crate::loads`]).

use serde::de::DeserializeOwned;

use crate::error::{self, Diagnostic};
use crate::spans::{Position, SpanIndex};
use crate::{help, ron_extensions};

/// Formats a serde path in the schema's convention: fields `.name`,
/// elements `[i]`, variant names skipped.
fn format_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut s = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => s.push_str(&format!("[{index}]")),
            Segment::Map { key } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    s
}

/// `path.field`, or `path[i]` for an element.
fn join(path: &str, field: &str) -> String {
    if path.is_empty() || field.is_empty() || field.starts_with('[') {
        format!("{path}{field}")
    } else {
        format!("{path}.{field}")
    }
}

/// A RON position as a file position (none for RON's "no position").
pub fn position(p: ron::error::Position) -> Option<Position> {
    (p.line > 0).then_some(Position {
        line: p.line,
        col: p.col,
    })
}

/// Deserializes a `T` from `src`, a part of a scenario file that starts
/// at `origin` in it (none: positions unknown), with the scenario's RON extensions; `prefix` is the
/// field path of that part (empty for the whole file, `loads[0].params`
/// for a load's parameters) and `spans` the whole file's index. An error
/// names the field path and the file's line and column.
pub fn deserialize_at<T: DeserializeOwned>(
    src: &str,
    prefix: &str,
    origin: Option<Position>,
    spans: &SpanIndex,
) -> Result<T, Diagnostic> {
    let options = ron::Options::default().with_default_extension(ron_extensions());
    let at = |p: ron::error::Position| Some(shift(origin?, position(p)?));
    let syntax = |e: ron::error::SpannedError| {
        let (message, _) = error::describe_ron_error(&e.code);
        Diagnostic {
            path: prefix.to_string(),
            position: at(e.span.start),
            message,
        }
    };
    let mut de = ron::Deserializer::from_str_with_options(src, &options).map_err(syntax)?;
    match serde_path_to_error::deserialize::<_, T>(&mut de) {
        Ok(s) => {
            de.end().map_err(|e| syntax(de.span_error(e)))?;
            Ok(s)
        }
        Err(e) => {
            let mut path = join(prefix, &format_path(e.path()));
            let inner = e.into_inner();
            let spanned = de.span_error(inner.clone());
            let (message, field) = error::describe_ron_error(&inner);
            // serde_path_to_error ends the path at the unknown field but at
            // the struct for a missing one.
            let already = path.rsplit(['.', ']']).next() == field.as_deref();
            let parent = if already {
                path.rsplit_once('.').map_or(String::new(), |(p, _)| p.to_string())
            } else {
                path.clone()
            };
            if let Some(f) = field.as_deref().filter(|_| !already) {
                path = join(&path, f);
            }
            // Point at the key of the failing field (the parser stands past
            // its value); a duplicate at the parser, which is at the second.
            use ron::Error as E;
            let at_key = match inner {
                E::MissingStructField { .. } => spans.exact(&parent),
                E::Message(_)
                | E::InvalidValueForType { .. }
                | E::NoSuchEnumVariant { .. }
                | E::NoSuchStructField { .. }
                | E::ExpectedDifferentLength { .. } => spans.exact(&path),
                _ => None,
            };
            // A value of the wrong kind: say what the field takes.
            let mut message = message;
            if matches!(
                inner,
                E::ExpectedInteger
                    | E::ExpectedFloat
                    | E::ExpectedBoolean
                    | E::ExpectedString
                    | E::ExpectedStringEnd
                    | E::IntegerOutOfBounds
                    | E::InvalidValueForType { .. }
            ) && !message.contains("allowed")
            {
                let last = path.rsplit(['.', ']']).next().unwrap_or("");
                let help = help::field_help(last).unwrap_or("see docs/scenario.md for the field's type");
                message = format!("{message}; allowed: {help}");
            }
            let diagnostic = Diagnostic {
                path,
                position: at_key.or_else(|| at(spanned.span.start)),
                message,
            };
            Err(diagnostic)
        }
    }
}

/// The position in the file of `p`, a position in a part that starts at
/// `origin`.
fn shift(origin: Position, p: Position) -> Position {
    if p.line == 1 {
        Position {
            line: origin.line,
            col: origin.col + p.col - 1,
        }
    } else {
        Position {
            line: origin.line + p.line - 1,
            col: p.col,
        }
    }
}
