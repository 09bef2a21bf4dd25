//! CSV orientations: one `x,y,z,w` quaternion a row, with an optional `x,y,z,w` header line;
//! blank lines are skipped, and so is a UTF-8 byte-order mark at the start.

use super::npy::Dtype;
use std::path::Path;

/// Parses lines one at a time, remembering whether the first non-blank line has been seen.
#[derive(Clone, Debug, Default)]
pub struct LineParser {
    seen_first: bool,
}

impl LineParser {
    /// Parses line `index` (0-based): a quaternion, `None` for a blank or header line, or
    /// `(location, message)`.
    pub fn line(&mut self, index: usize, line: &str) -> Result<Option<[f64; 4]>, (String, String)> {
        // A byte-order mark, as spreadsheet programs write before the first line.
        let line = if index == 0 { line.trim_start_matches('\u{feff}') } else { line };
        let line = line.trim();
        if line.is_empty() {
            return Ok(None);
        }
        let location = format!("line {}", index + 1);
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let first = !self.seen_first;
        self.seen_first = true;
        if first && fields.iter().map(|f| f.to_ascii_lowercase()).eq(["x", "y", "z", "w"]) {
            return Ok(None);
        }
        if fields.len() != 4 {
            return Err((location, format!("expected 4 fields x,y,z,w, found {}", fields.len())));
        }
        let mut q = [0.0; 4];
        for (k, (value, field)) in q.iter_mut().zip(&fields).enumerate() {
            *value = field.parse().map_err(|_| {
                let hint = if first { " (a header line must read x,y,z,w)" } else { "" };
                (location.clone(), format!("field {} `{field}` is not a number{hint}", k + 1))
            })?;
        }
        Ok(Some(q))
    }
}

/// Formats one quaternion as a CSV row, each number in the shortest form that reads back to
/// the same value of `dtype` ([`swingtwist_core::numbers::shortest`], `shortest_f32` for
/// float32 rows, which hold float32 values).
pub fn format_row(q: &[f64; 4], dtype: Dtype) -> String {
    use swingtwist_core::numbers::{shortest, shortest_f32};
    let [x, y, z, w] = match dtype {
        Dtype::F32 => q.map(|c| shortest_f32(c as f32)),
        _ => q.map(shortest),
    };
    format!("{x},{y},{z},{w}\n")
}

/// The header line written before the rows.
pub const HEADER: &str = "x,y,z,w\n";

/// Where row `row` (from 0) of an orientations file is, in words: its line in a CSV file (the
/// header and blank lines counted), or "row N (rows count from 0)" in an .npy.
pub fn row_place(path: &Path, format: super::SourceFormat, row: usize) -> String {
    let npy = format!("row {row} (rows count from 0)");
    if !matches!(format, super::SourceFormat::Csv) || path == Path::new("-") {
        return npy;
    }
    let Ok(text) = std::fs::read_to_string(path) else { return npy };
    let mut parser = LineParser::default();
    let mut seen = 0;
    for (index, line) in text.split('\n').enumerate() {
        if let Ok(Some(_)) = parser.line(index, line) {
            if seen == row {
                return format!("line {}", index + 1);
            }
            seen += 1;
        }
    }
    npy
}
