//! Writing results as they come: classification archives (.npz), quaternions (.npy, CSV,
//! standard output) and text, each renamed into place when complete ([`super::atomic`]).

use super::atomic::AtomicOutput;
use super::csv;
use super::npy::{self, Dtype};
use super::npz;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use swingtwist_core::joint::{Classification, SINGULAR_BIT};
use swingtwist_core::{Error, Result};

/// What a classification archive holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArchiveContents {
    /// `status` and `singular`.
    StatusOnly,
    /// Those and `swing_margin`, `twist_margin`.
    Margins,
    /// Those and `swing_gradient`, `twist_gradient` (N, 3).
    Gradients,
}

impl ArchiveContents {
    fn arrays(self) -> &'static [(&'static str, Dtype, usize)] {
        match self {
            ArchiveContents::StatusOnly => &[("status", Dtype::U8, 1), ("singular", Dtype::Bool, 1)],
            ArchiveContents::Margins => &[
                ("status", Dtype::U8, 1),
                ("swing_margin", Dtype::F64, 1),
                ("twist_margin", Dtype::F64, 1),
                ("singular", Dtype::Bool, 1),
            ],
            ArchiveContents::Gradients => &[
                ("status", Dtype::U8, 1),
                ("swing_margin", Dtype::F64, 1),
                ("twist_margin", Dtype::F64, 1),
                ("singular", Dtype::Bool, 1),
                ("swing_gradient", Dtype::F64, 3),
                ("twist_gradient", Dtype::F64, 3),
            ],
        }
    }
}

/// Writes classifications, chunk by chunk, as an .npz with `status` (uint8), `swing_margin`
/// and `twist_margin` (float64, radians) and `singular` (bool), each of shape (N,), and the
/// gradients (float64, (N, 3)) when asked for; without margins, only `status` and `singular`.
pub struct ClassificationWriter {
    out: AtomicOutput,
    npz: npz::NpzWriter,
    contents: ArchiveContents,
}

impl ClassificationWriter {
    /// Starts an archive of `rows` rows at `dest`.
    pub fn create(dest: &Path, rows: usize, contents: ArchiveContents) -> Result<Self> {
        let out = AtomicOutput::create(dest)?;
        let npz = npz::NpzWriter::new(out.file()?, contents.arrays(), rows).map_err(|e| out.error(e))?;
        Ok(ClassificationWriter { out, npz, contents })
    }

    /// Appends the next rows (gradients: one per row when the archive holds them).
    pub fn write(&mut self, rows: &[Classification], gradients: Option<&[swingtwist_core::Gradients]>) -> Result<()> {
        let status: Vec<u8> = rows.iter().map(|c| c.status as u8).collect();
        let singular: Vec<u8> = rows.iter().map(|c| c.singular as u8).collect();
        let floats = |values: &mut dyn Iterator<Item = f64>| -> Vec<u8> { values.flat_map(f64::to_le_bytes).collect() };
        let arrays = match self.contents {
            ArchiveContents::StatusOnly => vec![status, singular],
            ArchiveContents::Margins | ArchiveContents::Gradients => {
                let swing = floats(&mut rows.iter().map(|c| c.swing_margin));
                let twist = floats(&mut rows.iter().map(|c| c.twist_margin));
                let mut arrays = vec![status, swing, twist, singular];
                if self.contents == ArchiveContents::Gradients {
                    let g = gradients.expect("gradients for an archive that holds them");
                    arrays.push(floats(&mut g.iter().flat_map(|g| g.swing)));
                    arrays.push(floats(&mut g.iter().flat_map(|g| g.twist)));
                }
                arrays
            }
        };
        for (index, bytes) in arrays.iter().enumerate() {
            self.npz.append(index, bytes).map_err(|e| self.out.error(e))?;
        }
        Ok(())
    }

    /// Appends the next rows' status codes ([`Classification::code`]) to a status-only archive.
    pub fn write_codes(&mut self, codes: &[u8]) -> Result<()> {
        if self.contents != ArchiveContents::StatusOnly {
            let message = "status codes fill only a status-only archive (it has margins)";
            return Err(self.out.error(std::io::Error::other(message)));
        }
        let status: Vec<u8> = codes.iter().map(|c| c & !SINGULAR_BIT).collect();
        self.npz.append(0, &status).map_err(|e| self.out.error(e))?;
        let singular: Vec<u8> = codes.iter().map(|c| c >> SINGULAR_BIT.trailing_zeros() & 1).collect();
        self.npz.append(1, &singular).map_err(|e| self.out.error(e))
    }

    /// Completes the archive and puts it in place; fails if fewer rows were written than
    /// announced.
    pub fn commit(self) -> Result<()> {
        self.npz.finish().map_err(|e| self.out.error(e))?;
        self.out.commit()
    }
}

/// Writes quaternions, chunk by chunk, as an (N, 4) .npy of float32 or float64, or as CSV
/// (to a file, or to standard output).
pub struct QuatWriter {
    /// `None` on standard output, which is written as it comes.
    out: Option<AtomicOutput>,
    writer: BufWriter<Box<dyn Write>>,
    encoding: QuatEncoding,
}

#[derive(Clone, Copy)]
enum QuatEncoding {
    Npy(Dtype),
    Csv(Dtype),
}

impl QuatWriter {
    /// An .npy of `rows` rows of `dtype` (float32 or float64).
    pub fn npy(dest: &Path, dtype: Dtype, rows: usize) -> Result<Self> {
        let out = AtomicOutput::create(dest)?;
        let mut writer = BufWriter::with_capacity(1 << 20, Box::new(out.file()?) as Box<dyn Write>);
        npy::write_header(&mut writer, dtype, &[rows, 4]).map_err(|e| out.error(e))?;
        Ok(QuatWriter { out: Some(out), writer, encoding: QuatEncoding::Npy(dtype) })
    }

    /// A CSV file with an `x,y,z,w` header, each number as short as reads back to the same
    /// value of `dtype`; `-` is standard output.
    pub fn csv(dest: &Path, dtype: Dtype) -> Result<Self> {
        let (out, sink): (_, Box<dyn Write>) = if dest == Path::new("-") {
            (None, Box::new(std::io::stdout()))
        } else {
            let out = AtomicOutput::create(dest)?;
            let file = out.file()?;
            (Some(out), Box::new(file))
        };
        let mut writer =
            QuatWriter { out, writer: BufWriter::with_capacity(1 << 20, sink), encoding: QuatEncoding::Csv(dtype) };
        writer.writer.write_all(csv::HEADER.as_bytes()).map_err(|e| writer.error(e))?;
        Ok(writer)
    }

    fn error(&self, e: std::io::Error) -> Error {
        match &self.out {
            Some(out) => out.error(e),
            None => Error::io(Path::new("standard output"), e),
        }
    }

    /// Appends the next quaternions.
    pub fn write(&mut self, quats: &[[f64; 4]]) -> Result<()> {
        let w = &mut self.writer;
        let result = quats.iter().try_for_each(|q| match self.encoding {
            QuatEncoding::Npy(Dtype::F32) => q.iter().try_for_each(|c| w.write_all(&(*c as f32).to_le_bytes())),
            QuatEncoding::Npy(_) => q.iter().try_for_each(|c| w.write_all(&c.to_le_bytes())),
            QuatEncoding::Csv(dtype) => w.write_all(csv::format_row(q, dtype).as_bytes()),
        });
        result.map_err(|e| self.error(e))
    }

    /// Flushes and puts the file in place.
    pub fn commit(mut self) -> Result<()> {
        self.writer.flush().map_err(|e| self.error(e))?;
        drop(self.writer);
        match self.out {
            Some(out) => out.commit(),
            None => Ok(()),
        }
    }
}

/// A text file written in pieces, renamed into place by `commit` (nothing left behind
/// otherwise).
pub struct TextWriter {
    out: AtomicOutput,
    writer: BufWriter<File>,
}

impl TextWriter {
    /// Starts `dest`.
    pub fn create(dest: &Path) -> Result<Self> {
        let out = AtomicOutput::create(dest)?;
        let writer = BufWriter::with_capacity(1 << 20, out.file()?);
        Ok(TextWriter { out, writer })
    }

    /// Appends `text`.
    pub fn write_str(&mut self, text: &str) -> Result<()> {
        self.writer.write_all(text.as_bytes()).map_err(|e| self.out.error(e))
    }

    /// Flushes and puts the file in place.
    pub fn commit(mut self) -> Result<()> {
        self.writer.flush().map_err(|e| self.out.error(e))?;
        drop(self.writer);
        self.out.commit()
    }
}

/// Writes a text file atomically.
pub fn write_text(dest: &Path, text: &str) -> Result<()> {
    write_bytes(dest, text.as_bytes())
}

/// Writes a file atomically: whole or not at all.
pub fn write_bytes(dest: &Path, bytes: &[u8]) -> Result<()> {
    let out = AtomicOutput::create(dest)?;
    out.file()?.write_all(bytes).map_err(|e| out.error(e))?;
    out.commit()
}
