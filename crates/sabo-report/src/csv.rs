//! The few CSV rules the tables follow, and a reader for them.
//!
//! Writing: a header row naming each column with its unit, comma
//! separated, numbers in Rust's shortest round-trip form (`{}` of `f64`),
//! an empty cell for an undefined (non-finite) value, text quoted only when
//! it holds a comma, quote or line break. Reading: the same, by column
//! name, so columns may be added without breaking readers.

use std::collections::HashMap;
use std::fmt::Write;

use crate::ReportError;

/// A number for a cell: its shortest round-trip form, empty if not finite,
/// `0` for both zeros.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// A text cell, quoted if it must be.
pub fn text(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A table being written: the header, then rows of cells.
#[derive(Debug)]
pub struct Writer {
    out: String,
    columns: usize,
}

impl Writer {
    /// A table with these column names.
    pub fn new(header: &[&str]) -> Self {
        Self {
            out: format!("{}\n", header.join(",")),
            columns: header.len(),
        }
    }

    /// Appends a row; it must have one cell per column.
    pub fn row(&mut self, cells: &[String]) {
        debug_assert_eq!(cells.len(), self.columns, "{cells:?}");
        for (k, c) in cells.iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            let _ = write!(self.out, "{c}");
        }
        self.out.push('\n');
    }

    /// The table's text.
    pub fn finish(self) -> String {
        self.out
    }
}

/// A table read back: its columns by name and its rows of cells.
#[derive(Debug)]
pub struct Table {
    file: String,
    columns: HashMap<String, usize>,
    rows: Vec<Vec<String>>,
}

fn split(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(ch) = chars.next() {
        match (ch, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(std::mem::take(&mut cell)),
            _ => cell.push(ch),
        }
    }
    cells.push(cell);
    cells
}

impl Table {
    /// Parses `src` (the text of `file`, named in errors).
    pub fn parse(src: &str, file: &str) -> Result<Self, ReportError> {
        let mut lines = src.lines().filter(|l| !l.is_empty());
        let header = lines
            .next()
            .ok_or_else(|| ReportError::Format(format!("{file}: empty, expected a header row")))?;
        let columns: HashMap<String, usize> = split(header).into_iter().enumerate().map(|(k, n)| (n, k)).collect();
        let width = columns.len();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let cells = split(line);
            if cells.len() != width {
                return Err(ReportError::Format(format!(
                    "{file}:{}: {} cells, the header has {width}",
                    k + 2,
                    cells.len()
                )));
            }
            rows.push(cells);
        }
        Ok(Self {
            file: file.to_string(),
            columns,
            rows,
        })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True without rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    fn column(&self, name: &str) -> Result<usize, ReportError> {
        self.columns
            .get(name)
            .copied()
            .ok_or_else(|| ReportError::Format(format!("{}: no column `{name}`", self.file)))
    }

    /// The text of column `name` in row `row`.
    pub fn str(&self, row: usize, name: &str) -> Result<&str, ReportError> {
        let k = self.column(name)?;
        Ok(&self.rows[row][k])
    }

    /// The number in column `name` of row `row` (an empty cell is NaN).
    pub fn f64(&self, row: usize, name: &str) -> Result<f64, ReportError> {
        let s = self.str(row, name)?;
        if s.is_empty() {
            return Ok(f64::NAN);
        }
        s.parse()
            .map_err(|_| ReportError::Format(format!("{}:{}: `{name}` = `{s}` is not a number", self.file, row + 2)))
    }

    /// The whole number in column `name` of row `row`.
    pub fn u32(&self, row: usize, name: &str) -> Result<u32, ReportError> {
        let s = self.str(row, name)?;
        s.parse().map_err(|_| {
            ReportError::Format(format!(
                "{}:{}: `{name}` = `{s}` is not a whole number",
                self.file,
                row + 2
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_round_trip_numbers_text_and_gaps() {
        let mut w = Writer::new(&["name", "x_m"]);
        w.row(&[text("a,\"b\""), num(0.1 + 0.2)]);
        w.row(&[text("plain"), num(f64::NAN)]);
        let t = Table::parse(&w.finish(), "t.csv").unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.str(0, "name").unwrap(), "a,\"b\"");
        assert_eq!(t.f64(0, "x_m").unwrap(), 0.1 + 0.2);
        assert!(t.f64(1, "x_m").unwrap().is_nan());
        assert_eq!(num(-0.0), "0");
        assert!(t.f64(0, "y_m").is_err());
    }
}
