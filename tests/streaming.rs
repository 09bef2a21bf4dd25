//! The command line at real sizes: inputs of several chunks and a ragged tail on every device,
//! each row's result in its row's place, checked against the f64 reference by the stress
//! command's own checker (statuses and singular flags exactly, margins within the f32 paths'
//! band, clamps valid and the reference's within their precision's band).

mod common;

use common::cli::*;
use swingtwist::devices::finish::Precision;
use swingtwist::io::npy::Dtype;
use swingtwist::stress::{Agreement, compare_clamps, compare_statuses, compare_with_reference, reference};
use swingtwist::{Classification, Status};

/// Three GPU chunks (2^20 rows) and twelve CPU chunks (2^18), then a ragged tail of 17 rows.
const ROWS: usize = (3 << 20) + 17;

/// Every device a batch command takes.
const DEVICES: [&str; 4] = ["reference", "cpu", "gpu", "auto"];

const JOINT: &str = "paper-shoulder";

/// Haar-random rows, with invalid and unnormalized ones on each side of the chunks' seams (a
/// row put in another's place there would not match), as their f32 values.
fn inputs() -> Vec<[f64; 4]> {
    let mut qs = quats(ROWS - 3, 41);
    for (k, seam) in [1 << 18, 1 << 20, 2 << 20, 3 << 20].into_iter().enumerate() {
        qs[seam - 1] = [0.0; 4];
        qs[seam] = qs[seam].map(|c| c * (k as f64 + 2.5));
    }
    assert_eq!(qs.len(), ROWS);
    qs.into_iter().map(|q| q.map(|c| c as f32 as f64)).collect()
}

/// The classifications of an .npz that `classify` wrote (margins NaN where it has none).
fn classifications(path: &std::path::Path) -> Vec<Classification> {
    let arrays = read_npz(path);
    let array = |name: &str| arrays.iter().find(|(n, _)| n.trim_end_matches(".npy") == name).map(|(_, a)| a);
    let (status, singular) = (array("status").expect("status"), array("singular").expect("singular"));
    let margins = |name: &str| array(name).map_or(vec![f64::NAN; status.2.len()], |a| f64s(&a.2));
    let (swing, twist) = (margins("swing_margin"), margins("twist_margin"));
    (0..status.2.len())
        .map(|i| Classification {
            status: Status::ALL[status.2[i] as usize],
            singular: singular.2[i] != 0,
            swing_margin: swing[i],
            twist_margin: twist[i],
        })
        .collect()
}

/// The rows of an .npy that `clamp` wrote, with its descr.
fn clamped(path: &std::path::Path) -> (String, Vec<[f64; 4]>) {
    let (descr, shape, bytes) = parse_npy(&std::fs::read(path).unwrap());
    assert_eq!(shape, [ROWS, 4], "{descr}");
    let values: Vec<f64> = match descr.as_str() {
        "<f4" => bytes.chunks_exact(4).map(|b| f32::from_le_bytes(b.try_into().unwrap()) as f64).collect(),
        "<f8" => f64s(&bytes),
        other => panic!("clamp wrote {other}"),
    };
    (descr, values.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect())
}

/// No failure on any row; and no clamp taken as a second nearest valid orientation (ties that
/// Haar-random rows do not hit), so that a clamp is never excused as one.
fn assert_agrees(what: &str, report: &Agreement) {
    assert_eq!((report.samples, report.failures), (ROWS, 0), "{what}: {:?}", report.examples);
    assert_eq!(report.non_unique_clamps, 0, "{what}");
}

#[test]
fn every_device_keeps_every_row_of_a_several_chunk_input() {
    let dir = tmp();
    let qs = inputs();
    let joint = common::preset(JOINT);
    let expected = reference(&joint, &qs);
    let little = p(&dir, "in.npy");
    write_npy(&little, &qs, Dtype::F32);
    for device in DEVICES {
        let (full, status, clamp) = (p(&dir, "full.npz"), p(&dir, "status.npz"), p(&dir, "clamp.npy"));
        let run_on = |command: &str, output: &std::path::Path, extra: &[&str]| {
            let mut args =
                vec![command, "--joint", JOINT, "--device", device, "--input", s(&little), "--output", s(output)];
            args.extend(extra);
            run_ok(&args)
        };
        let summary = run_on("classify", &full, &[]);
        assert_eq!(summary["rows"], ROWS, "{device}");
        let report = compare_with_reference(&joint, &qs, &expected, &classifications(&full), None);
        assert_agrees(&format!("classify on {device}"), &report);

        run_on("classify", &status, &["--status-only"]);
        let report = compare_statuses(&joint, &qs, &expected, &classifications(&status));
        assert_agrees(&format!("status-only classify on {device}"), &report);

        run_on("clamp", &clamp, &[]);
        let (descr, out) = clamped(&clamp);
        assert_eq!(descr, "<f4", "{device}: a float32 input's clamp");
        let report = compare_clamps(&joint, &qs, &expected, &out, Precision::F32);
        assert_agrees(&format!("clamp on {device}"), &report);
    }
}

/// Big-endian float64 .npy and CSV inputs of the same size: the rows read in order, whatever
/// the format, on the f64 reference, the fast CPU path and the GPU; status-only also from a
/// big-endian float32 .npy of the same (f32) values: the fast CPU path reads rows in the
/// file's own type.
#[test]
fn big_endian_and_csv_inputs_of_several_chunks_read_in_order() {
    let dir = tmp();
    let qs = inputs();
    let joint = common::preset(JOINT);
    let expected = reference(&joint, &qs);
    let big = p(&dir, "in-big.npy");
    write_npy_in(&big, &qs, Dtype::F64, Endian::Big);
    let csv = p(&dir, "in.csv");
    let text: String = qs.iter().map(|q| format!("{},{},{},{}\n", q[0], q[1], q[2], q[3])).collect();
    std::fs::write(&csv, text).unwrap();
    let status_only = |input: &std::path::Path, device: &str| {
        let status = p(&dir, "status.npz");
        let args = ["classify", "--status-only", "--joint", JOINT, "--device", device, "--input", s(input)];
        run_ok(&[&args[..], &["--output", s(&status)]].concat());
        let report = compare_statuses(&joint, &qs, &expected, &classifications(&status));
        assert_agrees(&format!("status-only classify of {} on {device}", input.display()), &report);
    };
    for (input, devices) in [(&big, ["reference", "gpu"]), (&csv, ["cpu", "gpu"])] {
        for device in devices {
            let what = format!("{} on {device}", input.display());
            let full = p(&dir, "full.npz");
            run_ok(&["classify", "--joint", JOINT, "--device", device, "--input", s(input), "--output", s(&full)]);
            let report = compare_with_reference(&joint, &qs, &expected, &classifications(&full), None);
            assert_agrees(&format!("classify of {what}"), &report);
            let clamp = p(&dir, "clamp.npy");
            run_ok(&["clamp", "--joint", JOINT, "--device", device, "--input", s(input), "--output", s(&clamp)]);
            let (descr, out) = clamped(&clamp);
            assert_eq!(descr, "<f8", "{what}: a float64 or CSV input's clamp");
            let report = compare_clamps(&joint, &qs, &expected, &out, Precision::F64);
            assert_agrees(&format!("clamp of {what}"), &report);
        }
        status_only(input, "cpu");
    }
    let big32 = p(&dir, "in-big32.npy");
    write_npy_in(&big32, &qs, Dtype::F32, Endian::Big);
    status_only(&big32, "cpu");
}
