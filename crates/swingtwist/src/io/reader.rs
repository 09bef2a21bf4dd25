//! Reading orientation files (.npy, CSV) in chunks, each checked whole when opened.

use super::csv;
use super::npy::{self, Dtype, NativeRows, OrientationHeader};
use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use swingtwist_core::{Error, Result};

/// The format an orientation file came in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceFormat {
    /// An .npy (N, 4) array of this float type.
    Npy(Dtype),
    /// CSV text.
    Csv,
}

fn input_error(path: &Path, (location, message): (String, String)) -> Error {
    Error::InputFile { path: path.to_path_buf(), location, message }
}

/// What a file that starts with `prefix` is when it is a format people mistake for
/// orientations, and where to get the orientations instead.
fn not_orientations(prefix: &[u8]) -> Option<&'static str> {
    if prefix.starts_with(b"PK\x03\x04") {
        Some(
            "a zip archive (an .npz, such as classify writes), not orientations: give the quaternions as an .npy \
             (np.save(\"q.npy\", q)) or CSV",
        )
    } else if prefix.starts_with(b"HIERARCHY") {
        Some(
            "a BVH motion clip, not orientations: `swingtwist motion export CLIP --rig RIG --joint NAME -o q.npy` \
             writes one joint's orientations, frame by frame",
        )
    } else {
        None
    }
}

enum Source {
    Npy { file: BufReader<File>, header: OrientationHeader },
    Csv { lines: std::io::Lines<BufReader<File>>, index: usize, parser: csv::LineParser },
}

/// Reads the quaternions of an .npy (float32 or float64, shape (N, 4), C order) or CSV file in
/// chunks. The format is told by the file's first bytes. The whole file is checked when it is
/// opened (an .npy's size against its header; every CSV line), so that a bad input fails
/// before any output is written.
pub struct OrientationReader {
    path: PathBuf,
    source: Source,
    rows: usize,
    format: SourceFormat,
}

impl OrientationReader {
    /// Opens and checks an orientation file; `-` is standard input. An input that cannot be
    /// read twice (standard input, a pipe) is read once, into an unnamed temporary file, so
    /// that it is checked whole before any output is written, as a file is.
    pub fn open(path: &Path) -> Result<Self> {
        let (path, mut file) = Self::seekable(path)?;
        let path = path.as_path();
        let io_error = |e| Error::io(path, e);
        let length = file.metadata().map_err(io_error)?.len();
        let mut prefix = Vec::new();
        (&mut file).take(12).read_to_end(&mut prefix).map_err(io_error)?;
        if npy::has_magic(&prefix) {
            let header = Self::npy_header(path, &mut file, prefix)?;
            let data = length.saturating_sub(header.data_offset as u64);
            let expected = header.rows.checked_mul(4 * header.dtype.size()).map(|b| b as u64);
            if expected != Some(data) {
                let claimed = expected.map_or("more than can be addressed".to_string(), |b| format!("{b} bytes"));
                let message = format!(
                    "the header claims {} rows ({claimed}) but the file holds {data} bytes of data",
                    header.rows
                );
                return Err(input_error(path, ("data".into(), message)));
            }
            file.seek(SeekFrom::Start(header.data_offset as u64)).map_err(io_error)?;
            return Ok(OrientationReader {
                path: path.to_path_buf(),
                rows: header.rows,
                format: SourceFormat::Npy(header.dtype),
                source: Source::Npy { file: BufReader::with_capacity(1 << 20, file), header },
            });
        }
        if let Some(message) = not_orientations(&prefix) {
            return Err(input_error(path, ("byte 0".into(), message.into())));
        }
        file.rewind().map_err(io_error)?;
        let rows = Self::check_csv(path, file.try_clone().map_err(io_error)?)?;
        file.rewind().map_err(io_error)?;
        let lines = BufReader::new(file).lines();
        Ok(OrientationReader {
            path: path.to_path_buf(),
            rows,
            format: SourceFormat::Csv,
            source: Source::Csv { lines, index: 0, parser: csv::LineParser::default() },
        })
    }

    fn npy_header(path: &Path, file: &mut File, mut bytes: Vec<u8>) -> Result<OrientationHeader> {
        // The header's length sits in bytes 8..10 (format 1) or 8..12 (formats 2, 3).
        let header_len = match bytes.get(6) {
            Some(1) if bytes.len() >= 10 => u16::from_le_bytes([bytes[8], bytes[9]]) as u64 + 10,
            Some(2 | 3) if bytes.len() >= 12 => {
                u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as u64 + 12
            }
            _ => 0,
        };
        let missing = header_len.saturating_sub(bytes.len() as u64);
        file.take(missing).read_to_end(&mut bytes).map_err(|e| Error::io(path, e))?;
        npy::parse_orientation_header(&bytes).map_err(|e| input_error(path, e))
    }

    /// The input as a file that can be read again from its start, and the name errors give it.
    fn seekable(path: &Path) -> Result<(PathBuf, File)> {
        let stdin = path == Path::new("-");
        let name = if stdin { PathBuf::from("standard input") } else { path.to_path_buf() };
        let error = |e| Error::io(&name, e);
        let mut spool = if stdin {
            let mut spool = tempfile::tempfile().map_err(error)?;
            std::io::copy(&mut std::io::stdin().lock(), &mut spool).map_err(error)?;
            spool
        } else {
            let mut file = File::open(path).map_err(error)?;
            if file.metadata().map_err(error)?.is_file() {
                return Ok((name, file));
            }
            let mut spool = tempfile::tempfile().map_err(error)?;
            std::io::copy(&mut file, &mut spool).map_err(error)?;
            spool
        };
        spool.rewind().map_err(error)?;
        Ok((name, spool))
    }

    fn check_csv(path: &Path, file: File) -> Result<usize> {
        let reader = BufReader::new(file);
        let mut parser = csv::LineParser::default();
        let mut rows = 0;
        for (index, line) in reader.split(b'\n').enumerate() {
            let line = line.map_err(|e| Error::io(path, e))?;
            let text = std::str::from_utf8(&line).map_err(|e| {
                let message = "neither an .npy file nor UTF-8 CSV text".to_string();
                input_error(path, (format!("line {}, byte {}", index + 1, e.valid_up_to()), message))
            })?;
            if parser.line(index, text).map_err(|e| input_error(path, e))?.is_some() {
                rows += 1;
            }
        }
        Ok(rows)
    }

    /// The number of quaternions in the file.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// What the file is.
    pub fn format(&self) -> SourceFormat {
        self.format
    }

    /// The next at most `max_rows` quaternions (`[x, y, z, w]`, as given), or `None` at the end.
    pub fn next_chunk(&mut self, max_rows: usize) -> Result<Option<Vec<[f64; 4]>>> {
        let mut rows = NativeRows::default();
        Ok(self.next_native(max_rows, &mut rows)?.then(|| rows.into_f64()))
    }

    /// The next at most `max_rows` quaternions into `into`, in the file's own float type where
    /// it is an .npy (float32 rows not widened; `into`'s buffer reused), else as float64;
    /// false at the end.
    pub fn next_native(&mut self, max_rows: usize, into: &mut NativeRows) -> Result<bool> {
        let path = &self.path;
        match &mut self.source {
            Source::Npy { file, header } => {
                let rows = header.rows.min(max_rows);
                if rows == 0 {
                    return Ok(false);
                }
                npy::read_native(file, header, rows, into).map_err(|e| Error::io(path, e))?;
                header.rows -= rows;
            }
            Source::Csv { lines, index, parser } => {
                let mut chunk = Vec::new();
                while chunk.len() < max_rows {
                    let Some(line) = lines.next() else { break };
                    let line = line.map_err(|e| Error::io(path, e))?;
                    if let Some(q) = parser.line(*index, &line).map_err(|e| input_error(path, e))? {
                        chunk.push(q);
                    }
                    *index += 1;
                }
                if chunk.is_empty() {
                    return Ok(false);
                }
                *into = NativeRows::F64(chunk);
            }
        }
        Ok(true)
    }

    /// Every remaining quaternion.
    pub fn read_all(mut self) -> Result<Vec<[f64; 4]>> {
        let mut all = Vec::with_capacity(self.rows);
        while let Some(chunk) = self.next_chunk(1 << 20)? {
            all.extend(chunk);
        }
        Ok(all)
    }
}

/// Reads a whole orientation file (see [`OrientationReader`]).
pub fn read_orientations(path: &Path) -> Result<(Vec<[f64; 4]>, SourceFormat)> {
    let reader = OrientationReader::open(path)?;
    let format = reader.format();
    Ok((reader.read_all()?, format))
}
