//! Writing a clip back: the header as it was read, each unchanged frame line as it was
//! written, and in a changed line only the values that changed, each exactly as checked: with
//! the decimals of the value it replaces where those hold it exactly (the clamp rounds to
//! them where it can), else in Rust's shortest form that reads back to the same f64.

use super::bvh::{Frames, Hierarchy};
use crate::io::TextWriter;
use std::fmt::Write as _;
use std::path::Path;
use swingtwist_core::Result;

/// A BVH file being written, renamed into place by [`BvhWriter::commit`].
pub struct BvhWriter {
    out: TextWriter,
    newline: &'static str,
    line: String,
}

impl BvhWriter {
    /// Starts `dest` with `hierarchy`'s header, byte for byte.
    pub fn create(dest: &Path, hierarchy: &Hierarchy) -> Result<BvhWriter> {
        let mut out = TextWriter::create(dest)?;
        out.write_str(&hierarchy.text)?;
        let newline = if hierarchy.text.ends_with("\r\n") { "\r\n" } else { "\n" };
        Ok(BvhWriter { out, newline, line: String::new() })
    }

    /// Appends a chunk's frames (read with their lines kept): a frame not `changed` as read,
    /// a changed one with its changed values rewritten.
    pub fn write(&mut self, frames: &Frames, changed: &[bool], values_per_frame: usize) -> Result<()> {
        for (f, line) in frames.lines.iter().enumerate() {
            if !changed[f] {
                self.out.write_str(line)?;
            } else {
                let values = &frames.values[f * values_per_frame..(f + 1) * values_per_frame];
                self.line.clear();
                for (k, (token, value)) in line.split_ascii_whitespace().zip(values).enumerate() {
                    if k > 0 {
                        self.line.push(' ');
                    }
                    if token.parse::<f64>().is_ok_and(|v| v == *value) {
                        self.line.push_str(token);
                    } else {
                        // As many decimals as the value it replaces where that is exact (the
                        // clamp rounds to them when it can), else the shortest exact form.
                        let decimals = token.split_once('.').map_or(0, |(_, f)| f.len());
                        let same_width = format!("{value:.decimals$}");
                        if same_width.parse::<f64>().is_ok_and(|v| v == *value) {
                            self.line.push_str(&same_width);
                        } else {
                            write!(self.line, "{value}").expect("writing to a String");
                        }
                    }
                }
                self.out.write_str(&self.line)?;
            }
            self.out.write_str(self.newline)?;
        }
        Ok(())
    }

    /// Flushes and puts the file in place.
    pub fn commit(self) -> Result<()> {
        self.out.commit()
    }
}
