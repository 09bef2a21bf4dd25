//! What the command line says to a user who gives it the wrong thing, and how it writes
//! numbers: each message names the problem as it is and the fix (an .npz or a BVH clip given
//! as orientations, quaternions in columns, a count too large, a negative seed, a view twice,
//! an output that cannot be created), and CSVs carry no float64 digits of float32 values and
//! no `-0`.

mod common;

use common::cli::*;
use serde_json::Value;
use std::io::Write;
use swingtwist::io::npy::{Dtype, write_header};

const CLIP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/test_mocapbank.bvh");

fn classify_err(input: &str) -> String {
    run_err(&["classify", "--joint", "left-shoulder", "--input", input, "-o", "never.npz"])
}

#[test]
fn files_that_are_not_orientations_are_named_for_what_they_are() {
    let dir = tmp();
    // classify's own output, given back as input.
    let qs = quats(50, 3);
    let (input, archive) = (p(&dir, "q.npy"), p(&dir, "c.npz"));
    write_npy(&input, &qs, Dtype::F64);
    run_ok(&["classify", "--joint", "left-shoulder", "--input", s(&input), "-o", s(&archive)]);
    let err = classify_err(s(&archive));
    assert!(err.contains("a zip archive (an .npz") && err.contains(".npy"), "{err}");
    // A BVH clip: the command that exports orientations from it.
    let err = classify_err(CLIP);
    assert!(err.contains("a BVH motion clip") && err.contains("swingtwist motion export"), "{err}");
    let err = run_err(&["fit", "--input", CLIP, "--shape", "ellipse", "-o", s(&p(&dir, "f.toml"))]);
    assert!(err.contains("swingtwist motion export"), "{err}");
    // Quaternions in columns, as `np.save(path, q.T)` writes them (Fortran order, shape (4, N)):
    // the shape is what is wrong, not the order.
    let columns = p(&dir, "columns.npy");
    let mut header = Vec::new();
    write_header(&mut header, Dtype::F64, &[4, qs.len()]).unwrap();
    let at = header.windows(5).position(|w| w == b"False").expect("fortran_order False");
    header.splice(at..at + 5, *b"True ");
    let mut f = std::fs::File::create(&columns).unwrap();
    f.write_all(&header).unwrap();
    for c in qs.as_flattened() {
        f.write_all(&c.to_le_bytes()).unwrap();
    }
    drop(f);
    let err = classify_err(s(&columns));
    let shape = format!("shape (4, {})", qs.len());
    assert!(err.contains(&shape) && err.contains("transpose") && !err.contains("Fortran"), "{err}");
}

#[test]
fn arguments_out_of_range_say_so() {
    let err = run_err(&["volume", "--samples", "1e20"]);
    assert!(err.contains("`1e20` is too large") && err.contains("18446744073709551615"), "{err}");
    let err = run_err(&["twist-map", "--directions", "5e9"]);
    assert!(err.contains("`5e9` is too large") && err.contains("4294967295"), "{err}");
    let err = run_err(&["volume", "--seed", "-1"]);
    assert!(err.contains("`-1` is not a seed") && !err.contains("unexpected argument"), "{err}");
    let dir = tmp();
    let err = run_err(&["plot", "--views", "front,side,front", "-o", s(&p(&dir, "x.svg"))]);
    assert!(err.contains("view `front` is listed twice"), "{err}");
}

#[cfg(target_os = "linux")]
#[test]
fn an_output_that_cannot_be_created_is_named_without_our_temporary_file() {
    let err = classify_err_to("/proc/swingtwist-test.npz");
    assert!(err.contains("/proc/swingtwist-test.npz:") && !err.contains(".partial"), "{err}");
}

#[cfg(target_os = "linux")]
fn classify_err_to(output: &str) -> String {
    let dir = tmp();
    let input = p(&dir, "q.npy");
    write_npy(&input, &quats(10, 1), Dtype::F64);
    run_err(&["classify", "--joint", "left-shoulder", "--input", s(&input), "-o", output])
}

#[test]
fn clamp_writes_csv_to_standard_output_in_the_inputs_precision() {
    let dir = tmp();
    let input = p(&dir, "q32.npy");
    // Rows with zero components (which a clamp may turn negative) among Haar-random ones.
    let mut qs = quats(300, 9);
    qs.extend([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, -1.0], [-0.0, 0.7, 0.0, 0.7]]);
    write_npy(&input, &qs, Dtype::F32);
    let out = run(&["clamp", "--joint", "left-shoulder", "--input", s(&input), "-o", "-", "--device", "cpu"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let summary: Value = serde_json::from_slice(&out.stderr).expect("the summary on standard error");
    assert_eq!((summary["rows"].as_u64(), summary["output"].as_str()), (Some(qs.len() as u64), Some("-")));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,z,w"));
    let mut rows = 0;
    for line in lines {
        for field in line.split(',') {
            let value: f32 = field.parse().unwrap();
            // The shortest text of the float32 value, never its float64 widening's digits.
            assert!(field == value.to_string() || field == format!("{value:e}"), "`{field}` in `{line}`");
            assert_ne!(field, "-0", "{line}");
        }
        rows += 1;
    }
    assert_eq!(rows, qs.len());
    // Standard output, the same rows as the file.
    let file = p(&dir, "c.csv");
    let summary =
        run_ok(&["clamp", "--joint", "left-shoulder", "--input", s(&input), "-o", s(&file), "--device", "cpu"]);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), text);
    assert!(summary["changed"].as_u64().unwrap() > 0 && summary["largest_correction"].as_f64().unwrap() > 0.0);
}

#[test]
fn the_stress_table_names_the_cpu_path_and_writes_zero_as_zero() {
    let out = run(&["stress", "--joint", "left-shoulder", "--samples", "2000", "--device", "cpu"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.contains("device: cpu (the fast CPU path, ") && !table.contains("f64 reference"), "{table}");
    assert!(!table.contains("0.00e0"), "{table}");
    let out = run(&["stress", "--joint", "left-shoulder", "--samples", "2000", "--device", "reference"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("device: reference (the f64 reference)"));
}
