//! The command line end to end: file formats in and out, summaries, and bad input.

mod common;

use common::cli::*;
use serde_json::{Value, json};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use swingtwist::io::npy::Dtype;
use swingtwist::{Joint, Status};

#[test]
fn classify_npy_writes_the_four_arrays_and_a_summary() {
    let dir = tmp();
    let qs = quats(400, 31);
    let joint = Joint::load("paper-shoulder").unwrap();
    let expected: Vec<_> = qs.iter().map(|&q| joint.classify(q)).collect();
    for dtype in [Dtype::F64, Dtype::F32] {
        let (input, output) = (p(&dir, "in.npy"), p(&dir, "out.npz"));
        write_npy(&input, &qs, dtype);
        let summary = run_ok(&["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&output)]);
        let arrays = read_npz(&output);
        let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).collect();
        assert_eq!(names, ["status.npy", "swing_margin.npy", "twist_margin.npy", "singular.npy"]);
        let n = qs.len();
        let (status, swing, twist, singular) = (&arrays[0].1, &arrays[1].1, &arrays[2].1, &arrays[3].1);
        assert_eq!((status.0.as_str(), status.1.as_slice()), ("|u1", &[n][..]));
        assert_eq!((swing.0.as_str(), twist.0.as_str(), singular.0.as_str()), ("<f8", "<f8", "|b1"));
        assert_eq!(swing.1, [n]);
        let counts = |code: u8| status.2.iter().filter(|&&s| s == code).count() as u64;
        assert_eq!(summary["rows"], n as u64);
        for (key, st) in [
            ("valid", Status::Valid),
            ("swing_out", Status::SwingOut),
            ("twist_out", Status::TwistOut),
            ("both_out", Status::BothOut),
            ("invalid", Status::InvalidInput),
        ] {
            assert_eq!(summary["counts"][key].as_u64(), Some(counts(st as u8)), "{key}");
        }
        assert_eq!(summary["counts"]["invalid"], 2);
        assert!(summary["elapsed_s"].as_f64().unwrap() >= 0.0);
        if dtype == Dtype::F64 {
            for (i, e) in expected.iter().enumerate() {
                assert_eq!(status.2[i], e.status as u8, "row {i}");
                assert!(same(f64s(&swing.2)[i], e.swing_margin) && same(f64s(&twist.2)[i], e.twist_margin), "row {i}");
                assert_eq!(singular.2[i], e.singular as u8);
            }
        }
    }
}

#[test]
fn classify_csv_with_and_without_header() {
    let dir = tmp();
    let (input, output) = (p(&dir, "in.csv"), p(&dir, "out.npz"));
    let half = 30f64.to_radians();
    for text in [
        format!("x,y,z,w\n{},0,0,{}\n0,0,0,1\n\n", half.sin(), half.cos()),
        format!(" {} , 0 , 0 , {} \n0,0,0,1\n", half.sin(), half.cos()),
    ] {
        std::fs::write(&input, text).unwrap();
        let summary = run_ok(&["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&output)]);
        assert_eq!((summary["rows"].as_u64(), summary["counts"]["valid"].as_u64()), (Some(2), Some(2)));
        let arrays = read_npz(&output);
        assert_eq!(arrays[1].1.1, [2]);
        assert!((f64s(&arrays[1].1.2)[0] - 20f64.to_radians()).abs() < 1e-9);
    }
}

#[test]
fn clamp_keeps_the_input_dtype_and_shape() {
    let dir = tmp();
    let qs = quats(300, 32);
    let joint = Joint::load("paper-hip").unwrap();
    for dtype in [Dtype::F32, Dtype::F64] {
        let (input, output) = (p(&dir, "in.npy"), p(&dir, "out.npy"));
        write_npy(&input, &qs, dtype);
        let summary = run_ok(&["clamp", "--joint", "paper-hip", "--input", s(&input), "--output", s(&output)]);
        assert_eq!(summary["rows"], qs.len() as u64);
        let (descr, shape, data) = parse_npy(&std::fs::read(&output).unwrap());
        assert_eq!(shape, [qs.len(), 4]);
        let values: Vec<f64> = match dtype {
            Dtype::F32 => {
                assert_eq!(descr, "<f4");
                data.chunks_exact(4).map(|b| f32::from_le_bytes(b.try_into().unwrap()) as f64).collect()
            }
            _ => {
                assert_eq!(descr, "<f8");
                f64s(&data)
            }
        };
        for (i, q) in qs.iter().enumerate() {
            let input = if dtype == Dtype::F32 { q.map(|c| c as f32 as f64) } else { *q };
            let expected = joint.clamp(input);
            let got: [f64; 4] = std::array::from_fn(|k| values[4 * i + k]);
            if expected[0].is_nan() {
                assert!(got.iter().all(|v| v.is_nan()), "row {i}: {got:?}");
                continue;
            }
            // What was written, read back as written, is valid.
            assert_eq!(joint.classify(got).status, Status::Valid, "row {i}: {got:?}");
            if dtype == Dtype::F64 {
                assert_eq!(got.map(f64::to_bits), expected.map(f64::to_bits), "row {i}");
                continue;
            }
            // float32: the f64 clamp rounded, or, where that lands outside, moved inward by
            // the least step that makes it valid (a few f32 ulps).
            let rounded = expected.map(|c| c as f32 as f64);
            if joint.classify(rounded).status == Status::Valid {
                assert_eq!(got.map(f64::to_bits), rounded.map(f64::to_bits), "row {i}");
            } else {
                let moved = swingtwist::swing_twist::orientation_angle(
                    glam::DQuat::from_array(expected),
                    glam::DQuat::from_array(got).normalize(),
                );
                assert!(moved < 1e-6, "row {i}: moved {moved:e} to become valid");
            }
        }
    }
}

#[test]
fn clamp_csv_in_csv_out_round_trips_exactly() {
    let dir = tmp();
    let qs = quats(50, 33);
    let (input, output) = (p(&dir, "in.csv"), p(&dir, "out.csv"));
    let text: String = std::iter::once(swingtwist::io::csv::HEADER.to_string())
        .chain(qs.iter().map(|q| swingtwist::io::csv::format_row(q, swingtwist::io::npy::Dtype::F64)))
        .collect();
    std::fs::write(&input, text).unwrap();
    run_ok(&["clamp", "--joint", "paper-shoulder-polygon", "--input", s(&input), "--output", s(&output)]);
    let (back, format) = swingtwist::io::read_orientations(&output).unwrap();
    assert_eq!(format, swingtwist::io::SourceFormat::Csv);
    let joint = Joint::load("paper-shoulder-polygon").unwrap();
    for (q, got) in qs.iter().zip(&back) {
        let want = joint.clamp(*q);
        assert!((0..4).all(|k| same(got[k], want[k])), "{got:?} vs {want:?}");
    }
    // CSV in, .npy out: float64.
    let npy = p(&dir, "out.npy");
    run_ok(&["clamp", "--joint", "paper-shoulder-polygon", "--input", s(&input), "--output", s(&npy)]);
    assert_eq!(parse_npy(&std::fs::read(&npy).unwrap()).0, "<f8");
}

/// Writes `bytes` as the input, runs classify, and checks the error and that no output (or
/// temporary file) is left.
fn expect_input_error(name: &str, bytes: &[u8], fragments: &[&str]) {
    let dir = tmp();
    let (input, output) = (p(&dir, name), p(&dir, "out.npz"));
    std::fs::write(&input, bytes).unwrap();
    let err = run_err(&["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&output)]);
    assert!(err.contains(s(&input)), "the error does not name the file: {err}");
    for f in fragments {
        assert!(err.contains(f), "error {err:?} lacks {f:?}");
    }
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, [std::ffi::OsString::from(name)], "files left behind");
}

fn npy_bytes(descr: &str, fortran: &str, shape: &str, data_len: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '{descr}', 'fortran_order': {fortran}, 'shape': {shape}, }}");
    let mut header = dict.into_bytes();
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(b' ');
    }
    header.push(b'\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend((header.len() as u16).to_le_bytes());
    out.extend(header);
    out.extend(vec![0u8; data_len]);
    out
}

#[test]
fn malformed_npy_files_are_named_and_leave_nothing() {
    expect_input_error("a.npy", b"\x93NUMPY\x01", &["header", "truncated"]);
    expect_input_error("b.npy", &npy_bytes("<f8", "False", "(3, 4)", 64), &["claims 3 rows", "holds 64 bytes"]);
    expect_input_error("c.npy", &npy_bytes("<f8", "False", "(3, 4)", 200), &["claims 3 rows"]);
    expect_input_error("d.npy", &npy_bytes("<i4", "False", "(3, 4)", 48), &["dtype '<i4'", "float32 or float64"]);
    expect_input_error("e.npy", &npy_bytes("<f4", "True", "(3, 4)", 48), &["Fortran order"]);
    expect_input_error("f.npy", &npy_bytes("<f4", "False", "(3, 3)", 36), &["shape [3, 3]", "(N, 4)"]);
    expect_input_error("g.npy", &npy_bytes("<f4", "False", "(12,)", 48), &["(N, 4)"]);
    expect_input_error(
        "h.npy",
        &npy_bytes("<f4", "False", "(18446744073709551615, 4)", 0),
        &["more than can be addressed"],
    );
    expect_input_error("i.npy", &npy_bytes("<f4", "Maybe", "(1, 4)", 16), &["header"]);
    let mut v9 = npy_bytes("<f4", "False", "(1, 4)", 16);
    v9[6] = 9;
    expect_input_error("j.npy", &v9, &["version 9.0"]);
}

#[test]
fn malformed_csv_files_are_named_with_their_line() {
    expect_input_error("a.csv", b"x,y,z,w\n0,0,0,1\n0,0,1\n", &["line 3", "expected 4 fields", "found 3"]);
    expect_input_error("b.csv", b"0,0,0,1,5\n", &["line 1", "found 5"]);
    expect_input_error("c.csv", b"0,0,0,1\n0,abc,0,1\n", &["line 2", "field 2 `abc` is not a number"]);
    expect_input_error("d.csv", b"qx,qy,qz,qw\n0,0,0,1\n", &["line 1", "header line must read x,y,z,w"]);
    expect_input_error("e.csv", b"0,0,,1\n", &["line 1", "field 3 `` is not a number"]);
    expect_input_error("f.csv", b"\xff\xfe0,0,0,1\n", &["byte 0", "neither an .npy file nor UTF-8"]);
}

#[test]
fn bad_requests_give_clear_errors() {
    let dir = tmp();
    let input = p(&dir, "in.csv");
    std::fs::write(&input, "0,0,0,1\n").unwrap();
    let err =
        run_err(&["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&p(&dir, "out.npy"))]);
    assert!(err.contains("ending in .npz"), "{err}");
    let err =
        run_err(&["clamp", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&p(&dir, "out.txt"))]);
    assert!(err.contains(".npy or .csv"), "{err}");
    let err = run_err(&["classify", "--joint", "elbow", "--input", s(&input), "--output", s(&p(&dir, "o.npz"))]);
    assert!(err.contains("no joint file or preset named `elbow`") && err.contains("paper-shoulder"), "{err}");
    let err = run_err(&[
        "classify",
        "--joint",
        "paper-shoulder",
        "--input",
        s(&p(&dir, "missing.csv")),
        "--output",
        s(&p(&dir, "o.npz")),
    ]);
    assert!(err.contains("missing.csv") && err.contains("No such file"), "{err}");
    let nowhere = p(&dir, "no/such/dir/out.npz");
    let err = run_err(&["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&nowhere)]);
    assert!(err.contains("no/such/dir/out.npz"), "{err}");
    let bad_joint = p(&dir, "bad.toml");
    std::fs::write(
        &bad_joint,
        "name = \"x\"\nparametrization = \"axis-angle\"\n[swing]\nshape = \"ellipse\"\nradii_deg = [200, 10]\n",
    )
    .unwrap();
    let err = run_err(&["check", s(&bad_joint)]);
    assert!(err.contains("line 5") && err.contains("swing.radii_deg") && err.contains("outside (0°, 180°)"), "{err}");
}

#[test]
fn an_existing_output_survives_a_failed_run() {
    let dir = tmp();
    let (input, output) = (p(&dir, "in.csv"), p(&dir, "out.npz"));
    std::fs::write(&output, b"previous result").unwrap();
    std::fs::write(&input, "0,0,0,1\n0,0,x,1\n").unwrap();
    run_err(&["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&output)]);
    assert_eq!(std::fs::read(&output).unwrap(), b"previous result");
}

/// SIGINT or SIGTERM while an output is being written: exit status 130, a message that names
/// the output, no partial file left beside it, and the file already at the output path intact.
#[test]
fn an_interrupted_run_removes_its_partial_output() {
    let dir = tmp();
    let input = p(&dir, "in.npy");
    // Seconds of work on the reference, so that the signal lands mid-run.
    write_npy(&input, &quats(1 << 22, 8), Dtype::F32);
    let partial = || {
        std::fs::read_dir(dir.path()).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".partial"))
    };
    for signal in ["INT", "TERM"] {
        let output = p(&dir, "out.npz");
        std::fs::write(&output, b"previous result").unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_swingtwist"))
            .args([
                "classify",
                "--joint",
                "paper-hip",
                "--device",
                "reference",
                "--input",
                s(&input),
                "--output",
                s(&output),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary runs");
        let start = Instant::now();
        while !partial() {
            assert!(child.try_wait().unwrap().is_none(), "SIG{signal}: the run ended before its output was begun");
            assert!(start.elapsed() < Duration::from_secs(60), "SIG{signal}: no partial output appeared");
            std::thread::sleep(Duration::from_millis(5));
        }
        let kill = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap();
        assert!(kill.success());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "SIG{signal}: {stderr}");
        assert!(stderr.contains("interrupted by a signal") && stderr.contains(s(&output)), "SIG{signal}: {stderr}");
        assert!(!partial(), "SIG{signal}: a partial file was left behind");
        assert_eq!(std::fs::read(&output).unwrap(), b"previous result", "SIG{signal}");
    }
}

/// A failure after writing has begun (the file-size limit reached mid-output, with SIGXFSZ
/// ignored so that the write fails with EFBIG): exit status 1, an error naming the output, the
/// file already there intact and no partial file left; for classify, clamp and plot.
#[test]
fn a_failure_while_writing_leaves_the_existing_output_and_nothing_else() {
    let dir = tmp();
    let input = p(&dir, "in.npy");
    write_npy(&input, &quats(600_000, 12), Dtype::F32);
    let batch = |command: &'static str| vec![command, "--joint", "paper-hip", "--device", "cpu", "--input", s(&input)];
    // Limits in KiB, below each output's size (an .npz of 11 MB, an .npy of 10 MB, a PNG of
    // about 100 KB) and above nothing the command reads.
    let cases = [("out.npz", batch("classify"), 1024), ("out.npy", batch("clamp"), 1024), ("out.png", vec!["plot"], 8)];
    for (name, args, limit_kib) in cases {
        let output = p(&dir, name);
        std::fs::write(&output, b"previous result").unwrap();
        let out = Command::new("bash")
            .arg("-c")
            .arg(format!("trap '' XFSZ; ulimit -f {limit_kib}; exec \"$0\" \"$@\""))
            .arg(env!("CARGO_BIN_EXE_swingtwist"))
            .args(&args)
            .args(["--output", s(&output)])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains(s(&output)) && stderr.contains("File too large"), "{args:?}: {stderr}");
        assert_eq!(stderr.matches("File too large").count(), 1, "{args:?}: the cause printed twice: {stderr}");
        assert_eq!(std::fs::read(&output).unwrap(), b"previous result", "{args:?}");
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".partial"))
            .collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
}

#[test]
fn check_summarizes_every_preset() {
    for name in swingtwist::presets::names() {
        let summary = run_ok(&["check", name, "--json"]);
        let joint = Joint::load(name).unwrap();
        assert_eq!(summary["name"], joint.name.as_str());
        assert!((summary["swing_area_sr"].as_f64().unwrap() - joint.swing_area()).abs() < 1e-12);
        assert!(summary["twist"]["kind"].is_string());
    }
    let summary = run_ok(&["check", "paper-shoulder", "--json"]);
    assert_eq!(summary["twist"]["range_deg"].as_f64().map(f64::round), Some(105.0));
    assert_eq!(summary["swing"]["radii_deg"][0], 80.0);
    let out = run(&["check", "paper-shoulder"]);
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("swing region area"));
}

#[test]
fn empty_input_gives_empty_outputs() {
    let dir = tmp();
    let (input, output) = (p(&dir, "in.npy"), p(&dir, "out.npz"));
    write_npy(&input, &[], Dtype::F32);
    let summary = run_ok(&["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", s(&output)]);
    assert_eq!(summary["rows"], 0);
    assert!(read_npz(&output).iter().all(|(_, a)| a.1 == [0] && a.2.is_empty()));
}

#[test]
fn device_choice_is_reported_and_a_missing_gpu_is_an_error() {
    let dir = tmp();
    let input = p(&dir, "in.csv");
    std::fs::write(&input, "0,0,0,1\n0.5,0.5,0.5,0.5\n").unwrap();
    let out = s(&p(&dir, "o.npz")).to_string();
    let args = |extra: &[&'static str]| {
        let mut a = vec!["classify", "--joint", "paper-shoulder", "--input", s(&input), "--output", out.as_str()];
        a.extend_from_slice(extra);
        a
    };
    let cpu = run_ok(&args(&["--device", "cpu"]));
    assert_eq!((cpu["device"].as_str(), cpu["adapter"].is_null()), (Some("cpu"), true));
    let reference = run_ok(&args(&["--device", "reference"]));
    assert_eq!(
        (reference["device"].as_str(), reference["counts"]["valid"].clone()),
        (Some("reference"), cpu["counts"]["valid"].clone())
    );
    let err = run_err(&args(&["--device", "gpu", "--adapter", "no-such-adapter"]));
    assert!(err.contains("no-such-adapter") && err.contains("adapters are"), "{err}");
    // auto falls back to the CPU, saying so in one line.
    let fallback = run(&args(&["--device", "auto", "--adapter", "no-such-adapter"]));
    assert!(fallback.status.success());
    let stderr = String::from_utf8_lossy(&fallback.stderr);
    let notes: Vec<&str> = stderr.lines().filter(|l| l.starts_with("swingtwist:")).collect();
    assert_eq!(notes.len(), 1, "{stderr}");
    assert!(notes[0].contains("running on the CPU"));
    let summary: Value = serde_json::from_slice(&fallback.stdout).unwrap();
    assert_eq!(summary["device"], "cpu");
    assert_eq!(summary["counts"], cpu["counts"]);
}

#[test]
fn gpu_cli_results_agree_with_the_cpu() {
    let dir = tmp();
    let qs = quats(3000, 34);
    let input = p(&dir, "in.npy");
    write_npy(&input, &qs, Dtype::F32);
    let (gpu_out, cpu_out) = (p(&dir, "gpu.npz"), p(&dir, "cpu.npz"));
    let gpu =
        run_ok(&["classify", "--joint", "paper-hip", "--input", s(&input), "--output", s(&gpu_out), "--device", "gpu"]);
    assert_eq!(gpu["device"], "gpu");
    assert!(gpu["adapter"].is_string());
    run_ok(&["classify", "--joint", "paper-hip", "--input", s(&input), "--output", s(&cpu_out)]);
    let (g, c) = (read_npz(&gpu_out), read_npz(&cpu_out));
    let (gm, cm) = (f64s(&g[1].1.2), f64s(&c[1].1.2));
    for i in 0..qs.len() {
        if cm[i].abs() > 1e-5 {
            assert_eq!(g[0].1.2[i], c[0].1.2[i], "row {i}");
        }
        assert!(same(gm[i], cm[i]) || (gm[i] - cm[i]).abs() < 1e-5, "row {i}: {} vs {}", gm[i], cm[i]);
    }
    let clamped = p(&dir, "clamped.npy");
    run_ok(&["clamp", "--joint", "paper-hip", "--input", s(&input), "--output", s(&clamped), "--device", "gpu"]);
    let (descr, shape, _) = parse_npy(&std::fs::read(&clamped).unwrap());
    assert_eq!((descr.as_str(), shape), ("<f4", vec![qs.len(), 4]));
}

#[test]
fn volume_reports_its_keys_and_shards_merge_to_the_whole() {
    let dir = tmp();
    let base = ["volume", "--joint", "paper-shoulder-polygon", "--samples", "300001", "--seed", "9", "--device", "cpu"];
    let whole = run_ok(&base);
    for key in [
        "samples",
        "fraction",
        "ci95",
        "volume",
        "swing_area_fraction",
        "counts",
        "elapsed_s",
        "samples_per_s",
        "device",
        "adapter",
    ] {
        assert!(!whole[key].is_null() || key == "adapter", "volume lacks {key}: {whole}");
    }
    assert_eq!(whole["samples"], 300_001);
    let fraction = whole["fraction"].as_f64().unwrap();
    let ci = whole["ci95"].as_array().unwrap();
    assert!(ci[0].as_f64().unwrap() < fraction && fraction < ci[1].as_f64().unwrap());
    let mut files = Vec::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let mut args = base.to_vec();
        args.extend(["--shard", shard.as_str()]);
        let part = run_ok(&args);
        let file = p(&dir, &format!("part{k}.json"));
        std::fs::write(&file, part.to_string()).unwrap();
        files.push(file);
    }
    let mut args = vec!["merge"];
    args.extend(files.iter().map(|f| s(f)));
    let merged = run_ok(&args);
    assert_eq!(merged["counts"], whole["counts"]);
    assert_eq!(merged["complete"], true);
    // A shard of another seed does not merge.
    let other = run_ok(&[
        "volume",
        "--joint",
        "paper-shoulder-polygon",
        "--samples",
        "300001",
        "--seed",
        "8",
        "--shard",
        "1/3",
        "--device",
        "cpu",
    ]);
    let other_file = p(&dir, "other.json");
    std::fs::write(&other_file, other.to_string()).unwrap();
    let err = run_err(&["merge", s(&files[1]), s(&other_file)]);
    assert!(err.contains("cannot merge"), "{err}");
    let err = run_err(&["volume", "--shard", "4/3", "--device", "cpu"]);
    assert!(err.contains("1 <= K <= N"), "{err}");
}

/// `presets` lists every preset by its name and joint name.
#[test]
fn presets_lists_every_preset() {
    let out = run(&["presets"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let names = swingtwist::presets::names();
    assert_eq!(text.lines().count(), names.len(), "{text}");
    for (line, name) in text.lines().zip(&names) {
        let joint = Joint::load(name).unwrap();
        assert!(line.starts_with(name) && line.ends_with(joint.name.as_str()), "{line}");
    }
}

/// The volume JSON's keys that the README lists beyond the basic ones, a grid run through the
/// command line, and merge's refusals of another sampler, another stream length and overlap.
#[test]
fn volume_keys_grid_sampler_and_merge_refusals() {
    let dir = tmp();
    let volume = |extra: &[&str]| {
        let mut args =
            vec!["volume", "--joint", "paper-shoulder", "--samples", "200000", "--seed", "3", "--device", "cpu"];
        args.extend(extra);
        run_ok(&args)
    };
    let qmc = volume(&["--sampler", "qmc", "--shard", "1/2"]);
    assert_eq!(qmc["sampler"], "qmc");
    assert_eq!(qmc["fingerprint"], swingtwist::summary::fingerprint(&Joint::load("paper-shoulder").unwrap()));
    assert_eq!(qmc["ranges"], serde_json::json!([[0, 100000]]));
    let tallies = qmc["tallies"].as_array().unwrap();
    assert_eq!(tallies.len(), 8, "one tally per randomization");
    let counted: u64 = tallies.iter().flat_map(|t| t.as_array().unwrap()).map(|c| c.as_u64().unwrap()).sum();
    assert_eq!(counted, 100_000);
    let (volume_ci, ci) = (qmc["volume_ci95"].as_array().unwrap(), qmc["ci95"].as_array().unwrap());
    for k in 0..2 {
        let scaled = ci[k].as_f64().unwrap() * swingtwist::sampling::SO3_VOLUME;
        assert!((volume_ci[k].as_f64().unwrap() - scaled).abs() < 1e-9, "{volume_ci:?} vs {ci:?}");
    }

    let grid = volume(&["--sampler", "grid"]);
    assert_eq!(grid["sampler"], "grid");
    assert_eq!(grid["tallies"].as_array().unwrap().len(), 1, "one tally without randomizations: {grid}");
    assert!(grid["ci95"].is_null() && grid["volume_ci95"].is_null(), "{grid}");
    assert!(grid["accuracy"].as_str().is_some_and(|a| a.contains("without an error bound")), "{grid}");
    assert!(qmc["accuracy"].is_null(), "{qmc}");
    let (samples, fraction) = (grid["samples"].as_u64().unwrap(), grid["fraction"].as_f64().unwrap());
    assert!((150_000..=250_000).contains(&samples), "the nearest grid to 200000: {samples}");
    assert!((fraction - qmc["fraction"].as_f64().unwrap()).abs() < 0.01, "{fraction}");

    let write = |name: &str, value: &Value| {
        let file = p(&dir, name);
        std::fs::write(&file, value.to_string()).unwrap();
        file
    };
    let first = write("qmc1.json", &qmc);
    let random = write("random2.json", &volume(&["--shard", "2/2"]));
    let longer = write("long2.json", &{
        let mut args = vec!["volume", "--joint", "paper-shoulder", "--samples", "200002", "--seed", "3"];
        args.extend(["--device", "cpu", "--sampler", "qmc", "--shard", "2/2"]);
        run_ok(&args)
    });
    for other in [&random, &longer] {
        let err = run_err(&["merge", s(&first), s(other)]);
        assert!(err.contains("cannot merge runs of different streams"), "{err}");
    }
    // A random run's single tally row; the eight rows older versions wrote still merge.
    let random_half = volume(&["--shard", "1/2"]);
    assert_eq!(random_half["tallies"].as_array().unwrap().len(), 1, "{random_half}");
    let mut old_form = random_half.clone();
    old_form["tallies"].as_array_mut().unwrap().resize(8, serde_json::json!([0, 0, 0, 0, 0]));
    let merged = run_ok(&["merge", s(&write("random1.json", &old_form)), s(&random)]);
    assert_eq!(merged["complete"], true);
    assert_eq!(merged["tallies"].as_array().unwrap().len(), 1, "{merged}");
    let err = run_err(&["merge", s(&first), s(&first)]);
    assert!(err.contains("cannot merge runs that overlap"), "{err}");
}

/// `WGPU_ADAPTER_NAME` picks the adapter as `--adapter` does (a case-insensitive part of its
/// name): a match runs there, no match is an error that lists the adapters.
#[test]
fn wgpu_adapter_name_picks_the_adapter() {
    let args = ["volume", "--samples", "1000", "--device", "gpu"];
    let with = |name: &str| {
        Command::new(env!("CARGO_BIN_EXE_swingtwist")).args(args).env("WGPU_ADAPTER_NAME", name).output().unwrap()
    };
    let adapter = run_ok(&args)["adapter"].as_str().expect("an adapter's name").to_string();
    let part = adapter.split_whitespace().next().unwrap().to_uppercase();
    let found = with(&part);
    assert!(found.status.success(), "{}", String::from_utf8_lossy(&found.stderr));
    let summary: Value = serde_json::from_slice(&found.stdout).unwrap();
    assert_eq!(summary["adapter"], adapter.as_str(), "WGPU_ADAPTER_NAME={part}");
    let missing = with("nonesuch");
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert_eq!(missing.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no adapter's name contains `nonesuch`") && stderr.contains(&adapter), "{stderr}");
}

#[test]
fn twist_map_and_compare_write_what_they_say() {
    let dir = tmp();
    let out = p(&dir, "map.csv");
    let status = run(&["twist-map", "--joint", "paper-shoulder-varying-twist", "--directions", "500", "-o", s(&out)]);
    assert!(status.status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,z,swing_inside,twist_min_deg,twist_max_deg,allowed_twist_deg"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 500);
    for r in &rows {
        let width = r[5] - r[4];
        assert!((104.0 - 1e-9..=160.0 + 1e-9).contains(&width), "{r:?}");
        assert!((r[6] - if r[3] == 1.0 { width } else { 0.0 }).abs() < 1e-9, "{r:?}");
    }
    let json_out = run(&["twist-map", "--joint", "paper-shoulder", "--directions", "1000", "--format", "json"]);
    let map: Value = serde_json::from_slice(&json_out.stdout).unwrap();
    assert_eq!(map["map"].as_array().unwrap().len(), 1000);
    // Degrees as the joint file writes them: the shoulder's −50°..55° allows 105°, not 105.00000000000001.
    let inside = map["map"].as_array().unwrap().iter().find(|r| r["swing_inside"] == true).unwrap();
    assert_eq!((&inside["twist_min_deg"], &inside["twist_max_deg"]), (&json!(-50.0), &json!(55.0)), "{inside}");
    assert_eq!(inside["allowed_twist_deg"], json!(105.0), "{inside}");
    let csv = String::from_utf8(run(&["twist-map", "--joint", "paper-shoulder", "--directions", "10"]).stdout).unwrap();
    assert!(csv.lines().any(|l| l.ends_with(",1,-50,55,105")), "{csv}");
    // The format follows the output's extension unless --format says otherwise.
    let json_file = p(&dir, "map.json");
    assert!(run(&["twist-map", "--directions", "100", "-o", s(&json_file)]).status.success());
    let map: Value = serde_json::from_str(&std::fs::read_to_string(&json_file).unwrap()).unwrap();
    assert_eq!(map["map"].as_array().unwrap().len(), 100);
    assert!(run(&["twist-map", "--directions", "100", "--format", "csv", "-o", s(&json_file)]).status.success());
    assert!(std::fs::read_to_string(&json_file).unwrap().starts_with("x,y,z,"));
    let err = run_err(&["twist-map", "-o", s(&p(&dir, "map.txt"))]);
    assert!(err.contains("map.txt: give an output ending in .csv or .json, or --format"), "{err}");
    let compared = run_ok(&[
        "compare",
        "paper-shoulder-polygon",
        "paper-shoulder-polygon",
        "--samples",
        "50000",
        "--device",
        "cpu",
    ]);
    assert_eq!(compared["jaccard"], 1.0);
    assert_eq!(compared["overlap"]["first_only"], 0);
    for key in ["volume_both", "volume_first_only", "volume_second_only"] {
        assert!(compared[key].is_f64(), "{key}");
    }
}

#[test]
fn status_only_classify_writes_statuses_and_singular_flags() {
    let dir = tmp();
    let input = p(&dir, "in.npy");
    let qs = quats(3000, 21);
    write_npy(&input, &qs, Dtype::F64);
    for device in ["reference", "cpu"] {
        let (full, fast) = (p(&dir, "full.npz"), p(&dir, "fast.npz"));
        let classify = |output: &std::path::Path, more: &[&str]| {
            let mut args = vec!["classify", "--joint", "paper-hip", "--input", s(&input), "--output", s(output)];
            args.extend(["--device", device]);
            args.extend(more);
            run_ok(&args)
        };
        let (a, b) = (classify(&full, &[]), classify(&fast, &["--status-only"]));
        for key in ["valid", "swing_out", "twist_out", "both_out", "invalid", "singular"] {
            assert_eq!(a[key], b[key], "{device}: {key}");
        }
        let (full, fast) = (read_npz(&full), read_npz(&fast));
        let names: Vec<&str> = fast.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["status.npy", "singular.npy"], "{device}");
        let array = |arrays: &[(String, Array)], name: &str| arrays.iter().find(|(n, _)| n == name).unwrap().1.clone();
        assert_eq!(array(&full, "status.npy"), array(&fast, "status.npy"), "{device}");
        assert_eq!(array(&full, "singular.npy"), array(&fast, "singular.npy"), "{device}");
    }
}

/// Runs the binary with `stdin` as its standard input.
fn run_with_input(args: &[&str], stdin: &[u8]) -> std::process::Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(stdin).unwrap();
    child.wait_with_output().unwrap()
}

/// What a new user tried: standard input (read once, CSV and .npy), a spreadsheet's byte-order
/// mark, counts written as 1e6, a bad argument's exit status, a missing output directory, the
/// shortest numbers, a closed pipe.
#[test]
fn inputs_and_messages_a_new_user_meets() {
    let dir = tmp();
    // Standard input, CSV with a byte-order mark: the same statuses as the file itself.
    let qs = quats(2000, 5);
    let csv: String = std::iter::once("x,y,z,w\n".to_string())
        .chain(qs.iter().map(|q| format!("{},{},{},{}\n", q[0], q[1], q[2], q[3])))
        .collect();
    let file = p(&dir, "q.csv");
    std::fs::write(&file, &csv).unwrap();
    let from_file =
        run_ok(&["classify", "--joint", "paper-shoulder", "--input", s(&file), "--output", s(&p(&dir, "a.npz"))]);
    let piped = p(&dir, "b.npz");
    let bom = [b"\xef\xbb\xbf".as_slice(), csv.as_bytes()].concat();
    let args =
        ["classify", "--joint", "paper-shoulder", "--input", "-", "--output", s(&piped), "--device", "reference"];
    let out = run_with_input(&args, &bom);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["rows", "counts", "singular"] {
        assert_eq!(summary[key], from_file[key], "{key}");
    }
    assert_eq!(read_npz(&piped), read_npz(&p(&dir, "a.npz")));
    // .npy on standard input too.
    let npy = p(&dir, "q.npy");
    write_npy(&npy, &qs, Dtype::F32);
    let clamped = p(&dir, "c.npy");
    let args = ["clamp", "--joint", "paper-hip", "--input", "-", "--output", s(&clamped), "--device", "reference"];
    let out = run_with_input(&args, &std::fs::read(&npy).unwrap());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(parse_npy(&std::fs::read(&clamped).unwrap()).1, vec![qs.len(), 4]);
    // Counts as people write them; a bad one is a user error, status 1.
    let volume = run_ok(&["volume", "--samples", "1e5", "--device", "cpu"]);
    assert_eq!(volume["samples"], 100_000);
    let err = run_err(&["volume", "--samples", "1.5"]);
    assert!(err.contains("`1.5` is not a count"), "{err}");
    let err = run_err(&["volume", "--no-such-flag"]);
    assert!(err.contains("--no-such-flag"), "{err}");
    // A missing output directory is named, once, without the temporary file.
    let err = run_err(&["classify", "--joint", "paper-shoulder", "--input", s(&file), "--output", "nodir/x.npz"]);
    assert!(err.contains("nodir/x.npz: the directory nodir does not exist"), "{err}");
    assert!(!err.contains(".partial") && err.lines().count() == 1, "{err}");
    let err = run_err(&["classify", "--joint", "paper-shoulder", "--input", "missing.csv", "--output", "x.npz"]);
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    // The shortest numbers that read back: CSV with exponents where shorter, degrees as written.
    let tiny = p(&dir, "tiny.csv");
    std::fs::write(&tiny, "1e-320,0,0,1\n").unwrap();
    let out_csv = p(&dir, "tiny_out.csv");
    run_ok(&["clamp", "--joint", "paper-shoulder", "--input", s(&tiny), "--output", s(&out_csv)]);
    let text = std::fs::read_to_string(&out_csv).unwrap();
    assert!(text.lines().all(|l| l.len() < 80), "{text}");
    let check = run(&["check", "paper-shoulder"]);
    let check = String::from_utf8_lossy(&check.stdout);
    assert!(check.contains("radii 80° (sx) × 50° (sy)") && check.contains("-50° to 55°"), "{check}");
    // A closed pipe ends the run quietly.
    let mut child = Command::new(env!("CARGO_BIN_EXE_swingtwist"))
        .args(["twist-map", "--directions", "300000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// `--device auto` takes a hardware GPU, and otherwise the fast CPU path over a software
/// adapter, which runs only when named; no run prints driver noise on stderr (without
/// XDG_RUNTIME_DIR Mesa's Wayland support would), and every run reports its CPU path.
#[test]
fn auto_prefers_hardware_then_the_cpu_and_runs_quietly() {
    let volume = |extra: &[&str], env: &[(&str, &str)]| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_swingtwist"));
        command.args(["volume", "--joint", "paper-shoulder", "--samples", "20000"]).args(extra);
        command.env_remove("XDG_RUNTIME_DIR").env_remove("WGPU_ADAPTER_NAME").env_remove("SWINGTWIST_CPU_PATH");
        command.envs(env.iter().copied()).output().unwrap()
    };
    let quiet = |out: &std::process::Output| -> Value {
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success() && stderr.is_empty(), "stderr: {stderr}");
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let hardware = swingtwist::devices::gpu::Gpu::hardware().expect("a hardware adapter that gives no device");
    let auto = quiet(&volume(&[], &[]));
    match &hardware {
        Some(gpu) => assert_eq!((&auto["device"], &auto["adapter"]), (&json!("gpu"), &json!(gpu.adapter_name()))),
        None => assert_eq!((&auto["device"], &auto["adapter"]), (&json!("cpu"), &Value::Null), "{auto}"),
    }
    // Any adapter when asked for: by --device gpu, by --adapter, by WGPU_ADAPTER_NAME.
    let software = quiet(&volume(&["--device", "gpu"], &[]));
    assert_eq!(software["device"], "gpu", "{software}");
    let name = software["adapter"].as_str().unwrap().to_string();
    let part = name.split_whitespace().next().unwrap();
    for named in [volume(&["--adapter", part], &[]), volume(&[], &[("WGPU_ADAPTER_NAME", part)])] {
        assert_eq!(quiet(&named)["adapter"], name.as_str());
    }
    // The CPU path: the widest this CPU runs unless SWINGTWIST_CPU_PATH forces one; the same counts.
    let widest = swingtwist::simd::CpuPath::detect().name();
    let cpu = quiet(&volume(&["--device", "cpu"], &[]));
    assert_eq!(cpu["cpu_path"], widest, "{cpu}");
    for level in swingtwist::simd::CpuPath::supported() {
        let forced = quiet(&volume(&["--device", "cpu"], &[("SWINGTWIST_CPU_PATH", level.name())]));
        assert_eq!((&forced["cpu_path"], &forced["tallies"]), (&json!(level.name()), &cpu["tallies"]));
    }
    let bogus = volume(&["--device", "cpu"], &[("SWINGTWIST_CPU_PATH", "sse9")]);
    let stderr = String::from_utf8_lossy(&bogus.stderr);
    assert_eq!(bogus.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("SWINGTWIST_CPU_PATH=sse9: not a CPU path (choose avx512, avx2, neon, baseline)"),
        "{stderr}"
    );
    // A path of another architecture, or wider than this CPU, is refused by name.
    let absent = ["avx512", "avx2", "neon"].into_iter().find(|n| !supported_names().contains(n));
    if let Some(name) = absent {
        let refused = volume(&["--device", "cpu"], &[("SWINGTWIST_CPU_PATH", name)]);
        let stderr = String::from_utf8_lossy(&refused.stderr);
        assert_eq!(refused.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains(&format!("SWINGTWIST_CPU_PATH={name}: this CPU does not run it")), "{stderr}");
    }
}

fn supported_names() -> Vec<&'static str> {
    swingtwist::simd::CpuPath::supported().into_iter().map(|l| l.name()).collect()
}
