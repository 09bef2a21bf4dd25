//! NumPy .npy arrays: a strict reader for (N, 4) float orientations and a writer for the
//! arrays swingtwist produces.

use std::io::{Read, Write};

/// The element types swingtwist reads and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dtype {
    /// IEEE float32.
    F32,
    /// IEEE float64.
    F64,
    /// uint8.
    U8,
    /// NumPy bool (one byte, 0 or 1).
    Bool,
}

impl Dtype {
    /// Bytes per element.
    pub fn size(self) -> usize {
        match self {
            Dtype::F32 => 4,
            Dtype::F64 => 8,
            Dtype::U8 | Dtype::Bool => 1,
        }
    }

    fn descr(self) -> &'static str {
        match self {
            Dtype::F32 => "<f4",
            Dtype::F64 => "<f8",
            Dtype::U8 => "|u1",
            Dtype::Bool => "|b1",
        }
    }
}

/// A parsed .npy header of a float (N, 4) array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OrientationHeader {
    /// float32 or float64.
    pub dtype: Dtype,
    /// True for big-endian data.
    pub big_endian: bool,
    /// N, the number of rows.
    pub rows: usize,
    /// Byte offset of the data.
    pub data_offset: usize,
}

const MAGIC: &[u8] = b"\x93NUMPY";

/// Whether bytes start like an .npy file.
pub fn has_magic(prefix: &[u8]) -> bool {
    prefix.starts_with(MAGIC)
}

/// Parses the header of an (N, 4) float32/float64 C-order array. `bytes` must hold at least
/// the header; errors are `(location, message)`.
pub fn parse_orientation_header(bytes: &[u8]) -> Result<OrientationHeader, (String, String)> {
    let err = |loc: &str, msg: String| Err((loc.to_string(), msg));
    if !has_magic(bytes) {
        return err("header", "not an .npy file: it does not start with \\x93NUMPY".into());
    }
    if bytes.len() < 10 {
        return err("header", format!("truncated: {} bytes, too short for an .npy header", bytes.len()));
    }
    let (major, minor) = (bytes[6], bytes[7]);
    let (len_size, utf8) = match major {
        1 => (2, false),
        2 => (4, false),
        3 => (4, true),
        _ => return err("header", format!("unsupported .npy format version {major}.{minor} (1.0 to 3.0 are)")),
    };
    let header_len = if len_size == 2 {
        u16::from_le_bytes([bytes[8], bytes[9]]) as usize
    } else {
        if bytes.len() < 12 {
            return err("header", "truncated inside the header length".into());
        }
        u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize
    };
    let start = 8 + len_size;
    let Some(raw) = bytes.get(start..start + header_len) else {
        return err(
            "header",
            format!("truncated: the header claims {header_len} bytes but the file has {}", bytes.len() - start),
        );
    };
    let text = if utf8 {
        std::str::from_utf8(raw).ok()
    } else {
        raw.is_ascii().then(|| std::str::from_utf8(raw).ok()).flatten()
    };
    let Some(text) = text else { return err("header", "the header is not valid text".into()) };
    let dict = parse_dict(text).map_err(|m| ("header".to_string(), format!("{m} in {:?}", text.trim_end())))?;
    let get = |key: &str| dict.iter().find(|(k, _)| k == key).map(|(_, v)| v);
    let (Some(descr), Some(fortran), Some(shape)) = (get("descr"), get("fortran_order"), get("shape")) else {
        return err("header", "the header lacks one of 'descr', 'fortran_order', 'shape'".into());
    };
    let PyValue::Str(descr) = descr else { return err("header", "'descr' is not a string".into()) };
    let (dtype, big_endian) = match descr.as_str() {
        "<f4" | "=f4" => (Dtype::F32, false),
        "<f8" | "=f8" => (Dtype::F64, false),
        ">f4" => (Dtype::F32, true),
        ">f8" => (Dtype::F64, true),
        other => {
            return err("header", format!("dtype '{other}' is not supported: orientations must be float32 or float64"));
        }
    };
    let PyValue::Tuple(shape) = shape else { return err("header", "'shape' is not a tuple".into()) };
    // Quaternions in columns (often `q.T`, which NumPy saves in Fortran order): the shape,
    // not the order, is what to change.
    if let [4, n] = shape.as_slice()
        && *n != 4
    {
        return err(
            "header",
            format!(
                "shape (4, {n}) holds the quaternions in columns; orientations are rows (N, 4): save the transpose (q.T)"
            ),
        );
    }
    match fortran {
        PyValue::Bool(false) => {}
        PyValue::Bool(true) => {
            return err("header", "the array is in Fortran order; save it in C order (np.ascontiguousarray)".into());
        }
        _ => return err("header", "'fortran_order' is not True or False".into()),
    }
    let rows = match shape.as_slice() {
        [n, 4] => *n,
        other => return err("header", format!("shape {other:?} must be (N, 4): one [x, y, z, w] quaternion a row")),
    };
    Ok(OrientationHeader { dtype, big_endian, rows, data_offset: start + header_len })
}

#[derive(Debug, PartialEq)]
enum PyValue {
    Str(String),
    Bool(bool),
    Tuple(Vec<usize>),
}

/// Parses the Python dict literal of an .npy header: string keys; string, bool or
/// integer-tuple values.
fn parse_dict(text: &str) -> Result<Vec<(String, PyValue)>, String> {
    let mut rest = text.trim();
    let expect = |rest: &mut &str, c: char| -> Result<(), String> {
        *rest = rest.trim_start();
        rest.strip_prefix(c).map(|r| *rest = r).ok_or_else(|| format!("expected '{c}'"))
    };
    let string = |rest: &mut &str| -> Result<String, String> {
        *rest = rest.trim_start();
        let quote = rest.chars().next().filter(|c| *c == '\'' || *c == '"').ok_or("expected a string")?;
        let end = rest[1..].find(quote).ok_or("unterminated string")?;
        let s = rest[1..1 + end].to_string();
        *rest = &rest[end + 2..];
        Ok(s)
    };
    expect(&mut rest, '{')?;
    let mut out = Vec::new();
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix('}') {
            return if r.trim().is_empty() { Ok(out) } else { Err("text after the dict".into()) };
        }
        let key = string(&mut rest)?;
        expect(&mut rest, ':')?;
        rest = rest.trim_start();
        let value = if rest.starts_with(['\'', '"']) {
            PyValue::Str(string(&mut rest)?)
        } else if let Some(r) = rest.strip_prefix("True") {
            rest = r;
            PyValue::Bool(true)
        } else if let Some(r) = rest.strip_prefix("False") {
            rest = r;
            PyValue::Bool(false)
        } else if let Some(r) = rest.strip_prefix('(') {
            let end = r.find(')').ok_or("unterminated tuple")?;
            let dims = r[..end]
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(|s| s.parse::<usize>().map_err(|_| format!("shape entry '{s}' is not a size")))
                .collect::<Result<Vec<_>, _>>()?;
            rest = &r[end + 1..];
            PyValue::Tuple(dims)
        } else {
            return Err(format!("unexpected value for '{key}'"));
        };
        out.push((key, value));
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix(',') {
            rest = r;
        } else if !rest.starts_with('}') {
            return Err("expected ',' or '}'".into());
        }
    }
}

/// Writes an .npy format 1.0 header for a C-order array.
pub fn write_header(w: &mut impl Write, dtype: Dtype, shape: &[usize]) -> std::io::Result<()> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape = if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
    let dict = format!("{{'descr': '{}', 'fortran_order': False, 'shape': {shape}, }}", dtype.descr());
    // The data starts on a 64-byte boundary; the header ends with a newline.
    let unpadded = MAGIC.len() + 4 + dict.len() + 1;
    let total = unpadded.div_ceil(64) * 64;
    w.write_all(MAGIC)?;
    w.write_all(&[1, 0])?;
    w.write_all(&((total - MAGIC.len() - 4) as u16).to_le_bytes())?;
    w.write_all(dict.as_bytes())?;
    w.write_all(&vec![b' '; total - unpadded])?;
    w.write_all(b"\n")
}

/// Rows of orientations in the file's own float type: float32 rows are not widened, so that
/// status-only work reads them at memory speed.
#[derive(Debug)]
pub enum NativeRows {
    /// float32 rows.
    F32(Vec<[f32; 4]>),
    /// float64 rows.
    F64(Vec<[f64; 4]>),
}

impl Default for NativeRows {
    fn default() -> Self {
        NativeRows::F64(Vec::new())
    }
}

impl NativeRows {
    /// The number of rows.
    pub fn len(&self) -> usize {
        match self {
            NativeRows::F32(rows) => rows.len(),
            NativeRows::F64(rows) => rows.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The rows as float64 (float32 widened exactly).
    pub fn into_f64(self) -> Vec<[f64; 4]> {
        match self {
            NativeRows::F32(rows) => rows.iter().map(|q| q.map(f64::from)).collect(),
            NativeRows::F64(rows) => rows,
        }
    }
}

/// Reads exactly `rows` rows of 4 floats following a parsed header into `into`, reusing its
/// buffer when it holds the file's type.
pub fn read_native(
    r: &mut impl Read,
    header: &OrientationHeader,
    rows: usize,
    into: &mut NativeRows,
) -> std::io::Result<()> {
    // The bytes land in the rows' own memory; only a file of the other byte order is swapped.
    let swap = header.big_endian != cfg!(target_endian = "big");
    if header.dtype == Dtype::F32 {
        if !matches!(into, NativeRows::F32(_)) {
            *into = NativeRows::F32(Vec::new());
        }
        let NativeRows::F32(out) = into else { unreachable!("made float32 above") };
        fill(r, out, rows, swap.then_some((|c: f32| f32::from_bits(c.to_bits().swap_bytes())) as fn(f32) -> f32))
    } else {
        if !matches!(into, NativeRows::F64(_)) {
            *into = NativeRows::F64(Vec::new());
        }
        let NativeRows::F64(out) = into else { unreachable!("made float64 above") };
        fill(r, out, rows, swap.then_some((|c: f64| f64::from_bits(c.to_bits().swap_bytes())) as fn(f64) -> f64))
    }
}

/// `out` resized to `rows` rows and filled from `r`, each value through `swap` if given.
fn fill<T: bytemuck::Pod + Default>(
    r: &mut impl Read,
    out: &mut Vec<[T; 4]>,
    rows: usize,
    swap: Option<fn(T) -> T>,
) -> std::io::Result<()> {
    out.resize(rows, [T::default(); 4]);
    r.read_exact(bytemuck::cast_slice_mut(out))?;
    if let Some(swap) = swap {
        out.as_flattened_mut().iter_mut().for_each(|c| *c = swap(*c));
    }
    Ok(())
}
