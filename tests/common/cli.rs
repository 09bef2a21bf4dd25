//! The command-line tests' helpers: running the binary, writing inputs and reading the
//! .npy and .npz files it writes.

use serde_json::Value;
use std::io::{Read, Write};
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

pub fn read_npz(path: &Path) -> Vec<(String, Array)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut f = zip.by_index(i).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().unwrap().to_string(), parse_npy(&bytes))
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
