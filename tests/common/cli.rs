//! The command-line tests' helpers: running the binary, writing inputs and reading the
//! .npy and .npz files it writes.

use serde_json::Value;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use swingtwist::io::npy::{Dtype, write_header};

/// Runs the binary; batch commands get `--device reference`, as these tests compare with the
/// f64 reference bit for bit (tests/gpu.rs covers the GPU and the fast CPU path).
pub fn run(args: &[&str]) -> Output {
    let mut args: Vec<&str> = args.to_vec();
    if matches!(args.first(), Some(&"classify" | &"clamp")) && !args.contains(&"--device") {
        args.extend(["--device", "reference"]);
    }
    Command::new(env!("CARGO_BIN_EXE_swingtwist")).args(&args).output().expect("the binary runs")
}

pub fn run_ok(args: &[&str]) -> Value {
    let out = run(args);
    assert!(out.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

/// Runs a command expected to fail as a user error (exit status 1); returns its stderr.
pub fn run_err(args: &[&str]) -> String {
    let out = run(args);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{args:?} should fail with status 1: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty(), "a failing command printed a summary");
    String::from_utf8(out.stderr).unwrap()
}

pub fn quats(n: usize, seed: u64) -> Vec<[f64; 4]> {
    let mut rng = super::Rng::new(seed);
    let mut qs: Vec<[f64; 4]> = (0..n).map(|_| rng.quat().to_array()).collect();
    qs.push([0.0; 4]);
    qs.push([f64::NAN, 0.0, 0.0, 1.0]);
    qs.push([1e-30, 2e-30, 0.0, 3e-30]);
    qs
}

pub fn write_npy(path: &Path, qs: &[[f64; 4]], dtype: Dtype) {
    write_npy_in(path, qs, dtype, Endian::Little);
}

/// A byte order of .npy data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Endian {
    Little,
    Big,
}

/// An .npy of `qs` as `dtype` (F32 or F64) in the byte order `endian`.
pub fn write_npy_in(path: &Path, qs: &[[f64; 4]], dtype: Dtype, endian: Endian) {
    let mut header = Vec::new();
    write_header(&mut header, dtype, &[qs.len(), 4]).unwrap();
    if endian == Endian::Big {
        let at = header.windows(2).position(|w| w == b"'<").expect("a little-endian descr") + 1;
        header[at] = b'>';
    }
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    f.write_all(&header).unwrap();
    for c in qs.as_flattened() {
        let bytes = match (dtype, endian) {
            (Dtype::F32, Endian::Little) => (*c as f32).to_le_bytes().to_vec(),
            (Dtype::F32, Endian::Big) => (*c as f32).to_be_bytes().to_vec(),
            (_, Endian::Little) => c.to_le_bytes().to_vec(),
            (_, Endian::Big) => c.to_be_bytes().to_vec(),
        };
        f.write_all(&bytes).unwrap();
    }
}

/// An .npy array as the tests see it: (descr, shape, data bytes).
pub type Array = (String, Vec<usize>, Vec<u8>);

/// A minimal .npy reader for the tests.
pub fn parse_npy(bytes: &[u8]) -> Array {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + len) % 64, 0, "data not 64-byte aligned");
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    let descr = header.split("'descr': '").nth(1).unwrap().split('\'').next().unwrap().to_string();
    assert!(header.contains("'fortran_order': False"));
    let shape = header.split("'shape': (").nth(1).unwrap().split(')').next().unwrap();
    let shape = shape.split(',').map(str::trim).filter(|s| !s.is_empty()).map(|s| s.parse().unwrap()).collect();
    (descr, shape, bytes[10 + len..].to_vec())
}

/// The arrays of an .npz: a ZIP archive of stored entries (ZIP64 included), read through its
/// central directory as a ZIP reader reads it, each entry's CRC-32 checked. Independent of
/// the library's writer; numpy's reader reads the same archives in python/tests.
pub fn read_npz(path: &Path) -> Vec<(String, Array)> {
    let bytes = std::fs::read(path).unwrap();
    let u16_at = |i: usize| u16::from_le_bytes(bytes[i..i + 2].try_into().unwrap()) as usize;
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let u64_at = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().unwrap()) as usize;
    const FULL: u32 = u32::MAX; // a 32-bit field whose value is in the ZIP64 extra field
    let end = bytes.len() - 22; // the end record, without an archive comment
    assert_eq!(u32_at(end), 0x0605_4b50, "{}: no end of central directory", path.display());
    let (mut entries, mut at) = (u16_at(end + 10), u32_at(end + 16) as usize);
    if entries == 0xFFFF || at == FULL as usize {
        let locator = end - 20;
        assert_eq!(u32_at(locator), 0x0706_4b50, "ZIP64 locator");
        let end64 = u64_at(locator + 8);
        assert_eq!(u32_at(end64), 0x0606_4b50, "ZIP64 end of central directory");
        (entries, at) = (u64_at(end64 + 32), u64_at(end64 + 48));
    }
    (0..entries)
        .map(|_| {
            assert_eq!(u32_at(at), 0x0201_4b50, "central directory entry");
            assert_eq!(u16_at(at + 10), 0, "a stored entry");
            let (name_len, extra_len, comment_len) = (u16_at(at + 28), u16_at(at + 30), u16_at(at + 32));
            let name = std::str::from_utf8(&bytes[at + 46..at + 46 + name_len]).unwrap().to_string();
            let (mut size, mut offset) = (u32_at(at + 24) as usize, u32_at(at + 42) as usize);
            let mut extra = at + 46 + name_len;
            while extra < at + 46 + name_len + extra_len {
                if u16_at(extra) == 1 {
                    // ZIP64: the full fields in order (uncompressed, compressed, offset).
                    let mut field = extra + 4;
                    for (value, full) in [
                        (&mut size, u32_at(at + 24) == FULL),
                        (&mut 0, u32_at(at + 20) == FULL),
                        (&mut offset, u32_at(at + 42) == FULL),
                    ] {
                        if full {
                            *value = u64_at(field);
                            field += 8;
                        }
                    }
                }
                extra += 4 + u16_at(extra + 2);
            }
            assert_eq!(u32_at(offset), 0x0403_4b50, "{name}: local header");
            let data = offset + 30 + u16_at(offset + 26) + u16_at(offset + 28);
            let content = &bytes[data..data + size];
            assert_eq!(crc32fast::hash(content), u32_at(at + 16), "{name}: CRC-32");
            at += 46 + name_len + extra_len + comment_len;
            (name, parse_npy(content))
        })
        .collect()
}

pub fn f64s(bytes: &[u8]) -> Vec<f64> {
    bytes.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect()
}

pub fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

pub fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

pub fn p(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

pub fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}
