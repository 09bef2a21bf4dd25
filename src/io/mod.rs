//! Reading orientation files (.npy, CSV) and writing results (.npz, .npy, CSV) atomically:
//! an output appears whole at its path or not at all.

pub mod csv;
pub mod npy;

use crate::joint::Classification;
use crate::{Error, Result};
use npy::Dtype;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The format an orientation file came in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceFormat {
    /// An .npy (N, 4) array of this float type.
    Npy(Dtype),
    /// CSV text.
    Csv,
}

/// Orientations read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Orientations {
    /// `[x, y, z, w]` rows as given (not normalized).
    pub quats: Vec<[f64; 4]>,
    /// What the file was.
    pub format: SourceFormat,
}

fn input_error(path: &Path, (location, message): (String, String)) -> Error {
    Error::InputFile { path: path.to_path_buf(), location, message }
}

/// Reads an .npy (float32 or float64, shape (N, 4), C order) or CSV file of quaternions; the
/// format is told by the file's first bytes.
pub fn read_orientations(path: &Path) -> Result<Orientations> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if npy::has_magic(&bytes) {
        let header = npy::parse_orientation_header(&bytes).map_err(|e| input_error(path, e))?;
        let data = bytes.len() - header.data_offset;
        let expected = header.rows.checked_mul(4 * header.dtype.size());
        if expected != Some(data) {
            let claimed = expected.map_or("more than can be addressed".to_string(), |b| format!("{b} bytes"));
            return Err(input_error(
                path,
                (
                    "data".into(),
                    format!("the header claims {} rows ({claimed}) but the file holds {data} bytes of data", header.rows),
                ),
            ));
        }
        let quats = npy::read_rows(&mut &bytes[header.data_offset..], &header, header.rows)
            .map_err(|e| Error::io(path, e))?;
        return Ok(Orientations { quats, format: SourceFormat::Npy(header.dtype) });
    }
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        input_error(path, (format!("byte {}", e.valid_up_to()), "neither an .npy file nor UTF-8 CSV text".into()))
    })?;
    let quats = csv::parse(text).map_err(|e| input_error(path, e))?;
    Ok(Orientations { quats, format: SourceFormat::Csv })
}

/// An output file written to a temporary file beside its destination and renamed into place
/// by [`AtomicOutput::commit`]; dropped uncommitted, it leaves nothing behind.
pub struct AtomicOutput {
    file: BufWriter<tempfile::NamedTempFile>,
    dest: PathBuf,
}

impl AtomicOutput {
    /// Starts writing an output for `dest`.
    pub fn create(dest: &Path) -> Result<Self> {
        let dir = match dest.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let tmp = tempfile::Builder::new()
            .prefix(".swingtwist-")
            .suffix(".partial")
            .tempfile_in(dir)
            .map_err(|e| Error::io(dest, e))?;
        Ok(AtomicOutput { file: BufWriter::new(tmp), dest: dest.to_path_buf() })
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<tempfile::NamedTempFile> {
        &mut self.file
    }

    /// Flushes and renames the file into place.
    pub fn commit(self) -> Result<()> {
        let dest = self.dest;
        let tmp = self.file.into_inner().map_err(|e| Error::io(&dest, e.into_error()))?;
        tmp.as_file().sync_all().map_err(|e| Error::io(&dest, e))?;
        tmp.persist(&dest).map_err(|e| Error::io(&dest, e.error))?;
        Ok(())
    }

    fn io(&self, e: std::io::Error) -> Error {
        Error::io(&self.dest, e)
    }
}

fn write_array<W: Write, T>(
    w: &mut W,
    dtype: Dtype,
    shape: &[usize],
    items: &[T],
    write_item: impl Fn(&mut W, &T) -> std::io::Result<()>,
) -> std::io::Result<()> {
    npy::write_header(w, dtype, shape)?;
    items.iter().try_for_each(|item| write_item(w, item))
}

/// Writes classifications as an .npz with `status` (uint8), `swing_margin` and
/// `twist_margin` (float64, radians) and `singular` (bool), each of shape (N,).
pub fn write_classification_npz(dest: &Path, results: &[Classification]) -> Result<()> {
    let mut out = AtomicOutput::create(dest)?;
    let mut zip = zip::ZipWriter::new(out.writer());
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .large_file(results.len() as u64 * 8 > u32::MAX as u64 / 2);
    let n = [results.len()];
    let zip_err = |e: zip::result::ZipError| std::io::Error::other(e);
    let result: std::io::Result<()> = (|| {
        zip.start_file("status.npy", options).map_err(zip_err)?;
        write_array(&mut zip, Dtype::U8, &n, results, |w, c| w.write_all(&[c.status as u8]))?;
        zip.start_file("swing_margin.npy", options).map_err(zip_err)?;
        write_array(&mut zip, Dtype::F64, &n, results, |w, c| w.write_all(&c.swing_margin.to_le_bytes()))?;
        zip.start_file("twist_margin.npy", options).map_err(zip_err)?;
        write_array(&mut zip, Dtype::F64, &n, results, |w, c| w.write_all(&c.twist_margin.to_le_bytes()))?;
        zip.start_file("singular.npy", options).map_err(zip_err)?;
        write_array(&mut zip, Dtype::Bool, &n, results, |w, c| w.write_all(&[c.singular as u8]))?;
        zip.finish().map_err(zip_err)?;
        Ok(())
    })();
    result.map_err(|e| out.io(e))?;
    out.commit()
}

/// Writes quaternions as an (N, 4) .npy of float32 or float64.
pub fn write_quats_npy(dest: &Path, quats: &[[f64; 4]], dtype: Dtype) -> Result<()> {
    let mut out = AtomicOutput::create(dest)?;
    let shape = [quats.len(), 4];
    let written = match dtype {
        Dtype::F32 => write_array(out.writer(), dtype, &shape, quats, |w, q| {
            q.iter().try_for_each(|c| w.write_all(&(*c as f32).to_le_bytes()))
        }),
        _ => write_array(out.writer(), Dtype::F64, &shape, quats, |w, q| {
            q.iter().try_for_each(|c| w.write_all(&c.to_le_bytes()))
        }),
    };
    written.map_err(|e| out.io(e))?;
    out.commit()
}

/// Writes quaternions as CSV (see [`csv::format`]).
pub fn write_quats_csv(dest: &Path, quats: &[[f64; 4]]) -> Result<()> {
    let mut out = AtomicOutput::create(dest)?;
    out.writer().write_all(csv::format(quats).as_bytes()).map_err(|e| out.io(e))?;
    out.commit()
}
