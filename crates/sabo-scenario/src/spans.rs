//! Where each field of a RON source is: a map from field paths
//! (`fill[0].grain.radius`) to line and column, so that errors found after
//! parsing (a value out of range, overlapping particles) can point into the
//! file like the parser's own errors do.
//!
//! The index is built by a small scanner of RON's syntax (comments, strings,
//! raw strings, numbers, identifiers, `()`, `[]`, `{}`), separate from the
//! deserializer. Paths follow the schema's field names: struct fields are
//! `.name`, list and tuple elements `[i]`, map entries `.key`; struct and
//! variant names are skipped, and a parenthesised single value (`Some(x)`,
//! `Fixed(x)`) is transparent. The scanner never fails: on input it does not
//! understand it stops and keeps what it has.

use std::collections::HashMap;

/// A 1-based line and column (columns count characters), as RON reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub col: usize,
}

impl std::fmt::Display for Position {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.col)
    }
}

/// The positions of the fields of one source.
#[derive(Clone, Debug, Default)]
pub struct SpanIndex {
    positions: HashMap<String, Position>,
}

/// Deepest nesting the scanner follows (RON's own default limit is 128).
const MAX_DEPTH: usize = 256;

impl SpanIndex {
    /// Scans `src`.
    pub fn new(src: &str) -> Self {
        let mut s = Scanner {
            chars: src.chars().collect(),
            i: 0,
            line: 1,
            col: 1,
            log: Vec::new(),
        };
        s.skip_ws();
        while s.peek() == Some('#') {
            s.skip_attribute();
            s.skip_ws();
        }
        let _ = s.value("", 0);
        let mut positions = HashMap::with_capacity(s.log.len());
        for (p, pos) in s.log {
            positions.entry(p).or_insert(pos);
        }
        SpanIndex { positions }
    }

    /// The position of `path` itself, if the source names it.
    pub fn exact(&self, path: &str) -> Option<Position> {
        self.positions.get(path).copied()
    }

    /// The position of `path`, or of its nearest enclosing field that the
    /// source names (a defaulted field points at its section).
    pub fn locate(&self, path: &str) -> Option<Position> {
        let mut p = path;
        loop {
            if let Some(pos) = self.positions.get(p) {
                return Some(*pos);
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }

    /// Number of recorded paths.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
}

struct Scanner {
    chars: Vec<char>,
    i: usize,
    line: usize,
    col: usize,
    log: Vec<(String, Position)>,
}

/// Joins a path and a field name.
fn field(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.to_string()
    } else {
        format!("{path}.{name}")
    }
}

impl Scanner {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.i).copied()
    }

    fn peek_at(&self, k: usize) -> Option<char> {
        self.chars.get(self.i + k).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.i += 1;
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    fn pos(&self) -> Position {
        Position {
            line: self.line,
            col: self.col,
        }
    }

    fn record(&mut self, path: String, pos: Position) {
        self.log.push((path, pos));
    }

    fn skip_ws(&mut self) {
        loop {
            match (self.peek(), self.peek_at(1)) {
                (Some(c), _) if c.is_whitespace() => {
                    self.bump();
                }
                (Some('/'), Some('/')) => {
                    while let Some(c) = self.peek() {
                        if c == '\n' {
                            break;
                        }
                        self.bump();
                    }
                }
                (Some('/'), Some('*')) => {
                    // RON block comments nest.
                    self.bump();
                    self.bump();
                    let mut depth = 1usize;
                    while depth > 0 {
                        match (self.peek(), self.peek_at(1)) {
                            (None, _) => return,
                            (Some('/'), Some('*')) => {
                                self.bump();
                                self.bump();
                                depth += 1;
                            }
                            (Some('*'), Some('/')) => {
                                self.bump();
                                self.bump();
                                depth -= 1;
                            }
                            _ => {
                                self.bump();
                            }
                        }
                    }
                }
                _ => return,
            }
        }
    }

    /// `#![enable(...)]`: skipped to its closing `]`.
    fn skip_attribute(&mut self) {
        while let Some(c) = self.bump() {
            if c == ']' {
                return;
            }
        }
    }

    fn is_ident_start(c: char) -> bool {
        c.is_alphabetic() || c == '_'
    }

    fn is_ident_char(c: char) -> bool {
        c.is_alphanumeric() || c == '_'
    }

    fn ident(&mut self) -> String {
        let mut s = String::new();
        // Raw identifiers `r#name`.
        if self.peek() == Some('r') && self.peek_at(1) == Some('#') && self.peek_at(2).is_some_and(Self::is_ident_start)
        {
            self.bump();
            self.bump();
        }
        while let Some(c) = self.peek() {
            if Self::is_ident_char(c) {
                s.push(c);
                self.bump();
            } else {
                break;
            }
        }
        s
    }

    /// A string literal; returns its content (escapes kept as written).
    fn string(&mut self) -> Option<String> {
        let mut s = String::new();
        if self.peek() == Some('r') || (self.peek() == Some('b') && self.peek_at(1) == Some('r')) {
            if self.peek() == Some('b') {
                self.bump();
            }
            self.bump();
            let mut hashes = 0;
            while self.peek() == Some('#') {
                self.bump();
                hashes += 1;
            }
            if self.bump()? != '"' {
                return None;
            }
            loop {
                let c = self.bump()?;
                if c == '"' {
                    let mut k = 0;
                    while k < hashes && self.peek() == Some('#') {
                        self.bump();
                        k += 1;
                    }
                    if k == hashes {
                        return Some(s);
                    }
                    s.push('"');
                    s.extend(std::iter::repeat_n('#', k));
                } else {
                    s.push(c);
                }
            }
        }
        if self.peek() == Some('b') {
            self.bump();
        }
        let quote = self.bump()?;
        loop {
            let c = self.bump()?;
            if c == '\\' {
                s.push(c);
                s.push(self.bump()?);
            } else if c == quote {
                return Some(s);
            } else {
                s.push(c);
            }
        }
    }

    fn is_string_start(&self) -> bool {
        matches!(
            (self.peek(), self.peek_at(1), self.peek_at(2)),
            (Some('"' | '\''), _, _)
                | (Some('r'), Some('"'), _)
                | (Some('r'), Some('#'), Some('"' | '#'))
                | (Some('b'), Some('"' | '\''), _)
                | (Some('b'), Some('r'), Some('"' | '#'))
        )
    }

    /// One value at `path`. Returns `None` where the scan cannot go on.
    fn value(&mut self, path: &str, depth: usize) -> Option<()> {
        if depth > MAX_DEPTH {
            return None;
        }
        self.skip_ws();
        let c = self.peek()?;
        if self.is_string_start() {
            self.string()?;
            return Some(());
        }
        match c {
            '(' => self.group(path, depth),
            '[' => self.list(path, depth),
            '{' => self.map(path, depth),
            c if Self::is_ident_start(c) => {
                self.ident();
                self.skip_ws();
                if self.peek() == Some('(') {
                    self.group(path, depth)
                } else {
                    Some(())
                }
            }
            _ => {
                // A number or another scalar: up to the next delimiter.
                let start = self.i;
                while let Some(c) = self.peek() {
                    if c == ',' || c == ')' || c == ']' || c == '}' || c == ':' || c.is_whitespace() {
                        break;
                    }
                    if c == '/' && matches!(self.peek_at(1), Some('/' | '*')) {
                        break;
                    }
                    self.bump();
                }
                (self.i > start).then_some(())
            }
        }
    }

    /// Looks past whitespace and comments for `ident :` (a struct field)
    /// without consuming anything.
    fn at_named_field(&mut self) -> bool {
        let (i, line, col) = (self.i, self.line, self.col);
        self.skip_ws();
        let named = if self.peek().is_some_and(Self::is_ident_start) && !self.is_string_start() {
            self.ident();
            self.skip_ws();
            self.peek() == Some(':')
        } else {
            false
        };
        (self.i, self.line, self.col) = (i, line, col);
        named
    }

    /// `( ... )`: named fields, or unnamed elements.
    fn group(&mut self, path: &str, depth: usize) -> Option<()> {
        self.bump(); // (
        if self.at_named_field() {
            loop {
                self.skip_ws();
                if self.peek() == Some(')') {
                    self.bump();
                    return Some(());
                }
                let pos = self.pos();
                let name = self.ident();
                if name.is_empty() {
                    return None;
                }
                let p = field(path, &name);
                self.record(p.clone(), pos);
                self.skip_ws();
                if self.bump()? != ':' {
                    return None;
                }
                self.value(&p, depth + 1)?;
                self.skip_ws();
                match self.bump()? {
                    ',' => continue,
                    ')' => return Some(()),
                    _ => return None,
                }
            }
        }
        // Unnamed elements, recorded as `[k]`; a single element is
        // transparent, so its entries are re-keyed without the `[0]`.
        let first = self.log.len();
        let mut k = 0;
        loop {
            self.skip_ws();
            if self.peek() == Some(')') {
                self.bump();
                break;
            }
            let p = format!("{path}[{k}]");
            self.record(p.clone(), self.pos());
            self.value(&p, depth + 1)?;
            k += 1;
            self.skip_ws();
            match self.bump()? {
                ',' => continue,
                ')' => break,
                _ => return None,
            }
        }
        if k == 1 {
            let prefix = format!("{path}[0]");
            let mut kept = Vec::with_capacity(self.log.len() - first);
            for (p, pos) in self.log.drain(first..) {
                if p == prefix {
                    continue;
                }
                let rest = p.strip_prefix(&prefix).unwrap_or(&p);
                kept.push((format!("{path}{rest}"), pos));
            }
            self.log.extend(kept);
        }
        Some(())
    }

    fn list(&mut self, path: &str, depth: usize) -> Option<()> {
        self.bump(); // [
        let mut k = 0;
        loop {
            self.skip_ws();
            if self.peek() == Some(']') {
                self.bump();
                return Some(());
            }
            let p = format!("{path}[{k}]");
            self.record(p.clone(), self.pos());
            self.value(&p, depth + 1)?;
            k += 1;
            self.skip_ws();
            match self.bump()? {
                ',' => continue,
                ']' => return Some(()),
                _ => return None,
            }
        }
    }

    fn map(&mut self, path: &str, depth: usize) -> Option<()> {
        self.bump(); // {
        loop {
            self.skip_ws();
            if self.peek() == Some('}') {
                self.bump();
                return Some(());
            }
            let pos = self.pos();
            let key = if self.is_string_start() {
                self.string()?
            } else {
                let start = self.i;
                self.value("\u{0}key", depth + 1)?;
                self.chars[start..self.i].iter().collect()
            };
            let p = field(path, &key);
            self.record(p.clone(), pos);
            self.skip_ws();
            if self.bump()? != ':' {
                return None;
            }
            self.value(&p, depth + 1)?;
            self.skip_ws();
            match self.bump()? {
                ',' => continue,
                '}' => return Some(()),
                _ => return None,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = r#"#![enable(implicit_some)]
// a comment with ( and "
Scenario(
    name: "x",
    material: Material(density: "2.69 gf/cm^3", /* c ) */ friction: 0.5),
    wall_materials: { "steel": (youngs_modulus: "1 GPa") },
    fill: [
        Lattice(grain: Circle(radius: "7 cm"), angle: Fixed("0 deg")),
        Explicit(particles: [(position: ("1 m", "2 m"), a: "1 cm")]),
    ],
    loads: [],
)"#;

    #[test]
    fn paths_point_at_their_keys() {
        let s = SpanIndex::new(SRC);
        assert_eq!(s.exact("name"), Some(Position { line: 4, col: 5 }));
        assert_eq!(s.exact("material.friction"), Some(Position { line: 5, col: 59 }));
        assert_eq!(s.exact("wall_materials.steel.youngs_modulus").unwrap().line, 6);
        assert_eq!(s.exact("fill[0].grain.radius").unwrap().line, 8);
        assert_eq!(s.exact("fill[0].angle").unwrap().line, 8);
        assert_eq!(s.exact("fill[1].particles[0].position[1]").unwrap().line, 9);
        assert_eq!(s.exact("fill[1].particles[0].a").unwrap().line, 9);
        assert_eq!(s.locate("time.dt"), None);
        assert_eq!(s.locate("fill[0].grain.radius.nothing").unwrap().line, 8);
    }

    #[test]
    fn garbage_never_panics() {
        for src in [
            "",
            "(",
            "((((",
            "\"",
            "r#\"",
            "/*",
            "[1,",
            "{\"a\":",
            "x(a:(b:[c(",
            "#![",
            "'",
        ] {
            let _ = SpanIndex::new(src);
        }
    }
}
