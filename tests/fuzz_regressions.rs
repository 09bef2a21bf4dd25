//! Replays the inputs that fuzzing found (tests/data/fuzz/TARGET/, kept by scripts/fuzz.sh)
//! through the fuzz targets' own code, so that what once broke stays fixed.

use std::path::Path;

fn replay(target: &str, body: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz").join(target);
    let mut inputs: Vec<_> = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())).collect();
    inputs.sort_by_key(|e| e.as_ref().map(|e| e.path()).ok());
    for entry in inputs {
        let path = entry.unwrap().path();
        let data = std::fs::read(&path).unwrap();
        if std::panic::catch_unwind(|| body(&data)).is_err() {
            panic!("{target}: {} breaks again", path.display());
        }
    }
}

#[test]
fn joint_file_inputs() {
    replay("joint_file", swingtwist::fuzzing::joint_file);
}

#[test]
fn npy_inputs() {
    replay("npy", swingtwist::fuzzing::npy_file);
}

#[test]
fn csv_inputs() {
    replay("csv", swingtwist::fuzzing::orientation_file);
}

#[test]
fn evaluate_inputs() {
    replay("evaluate", swingtwist::fuzzing::evaluate);
}
