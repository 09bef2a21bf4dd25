//! Shader checks that need no GPU: every stage assembles and validates with naga, the Rust
//! layouts of the shared structs match naga's reflection of the WGSL, and the f32 twin reads
//! the swing curve's records as the layout wrote them from the reference.

mod common;

use common::hard_cases::hard_joints;
use glam::{DVec3, Vec3};
use std::mem::{offset_of, size_of};
use swingtwist::cpu::CpuTwin;
use swingtwist::gpu::layout::{ClampRow, ClassifyRow, JointLimits, StreamParams, TwistSample, Variant};
use swingtwist::gpu::shaders::{STAGES, assemble};
use swingtwist::limits::SwingLimit;
use swingtwist::limits::curve::piece::PieceCurve;
use swingtwist::limits::curve::sampled::Box3;

fn module(stage: &str) -> naga::Module {
    module_for(stage, &Variant { shape: 1, twist: 1, ..Variant::default() })
}

fn module_for(stage: &str, variant: &Variant) -> naga::Module {
    let source = assemble(stage, variant).unwrap();
    naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{stage}: {}", e.emit_to_string(&source)))
}

#[test]
fn every_stage_assembles_and_validates_for_every_variant() {
    for (stage, _) in STAGES {
        for variant in Variant::all() {
            let module = module_for(stage, &variant);
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
                .validate(&module)
                .unwrap_or_else(|e| panic!("{stage} {variant:?}: {e:?}"));
            assert!(module.entry_points.iter().any(|e| e.name == "main" && e.stage == naga::ShaderStage::Compute));
        }
    }
}

#[test]
fn shared_code_is_included_once_per_stage() {
    for (stage, _) in STAGES {
        let source = assemble(stage, &Variant::default()).unwrap();
        for shared in
            ["math", "quat", "swing_twist", "joint", "curve", "spherical_polygon", "twist", "evaluate", "sampling"]
        {
            let times = source.matches(&format!("// ---- {shared}.wgsl\n")).count();
            assert!(times <= 1, "{stage} includes {shared} {times} times");
        }
        assert_eq!(source.matches("// ---- swing_twist.wgsl\n").count(), 1, "{stage}");
        assert!(!source.contains("#import"));
    }
}

/// (name, offset) of each member and the struct's size, as naga lays the WGSL struct out.
fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let (handle, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name}"));
    let naga::TypeInner::Struct { members, .. } = &ty.inner else { panic!("{name} is not a struct") };
    let members = members.iter().map(|m| (m.name.clone().unwrap(), m.offset)).collect();
    (members, layouter[handle].size)
}

macro_rules! rust_layout {
    ($t:ty, $($field:ident),+) => {
        (vec![$((stringify!($field).to_string(), offset_of!($t, $field) as u32)),+], size_of::<$t>() as u32)
    };
}

#[test]
fn rust_and_wgsl_layouts_agree() {
    let classify = module("classify");
    let clamp = module("clamp");
    for m in [&classify, &clamp] {
        assert_eq!(wgsl_layout(m, "JointLimits"), rust_layout!(JointLimits, kind, counts, offsets, swing, twist));
        assert_eq!(wgsl_layout(m, "TwistSample"), rust_layout!(TwistSample, direction, range));
    }
    assert_eq!(
        wgsl_layout(&classify, "ClassifyRow"),
        rust_layout!(ClassifyRow, status, singular, swing_margin, twist_margin)
    );
    assert_eq!(wgsl_layout(&clamp, "ClampRow"), rust_layout!(ClampRow, q, t, piece, word, unused));
    for stage in ["volume", "sample", "mask"] {
        assert_eq!(wgsl_layout(&module(stage), "StreamParams"), rust_layout!(StreamParams, first, counts));
    }
}

#[test]
fn an_unknown_stage_is_an_error() {
    assert!(assemble("no-such-stage", &Variant::default()).is_err());
}

/// A vector rounded to f32 as the layout writes it.
fn f32s(v: DVec3) -> Vec3 {
    v.as_vec3()
}

/// Whether the f32 box [lo, hi] holds `b` and is no wider than its rounding outward.
fn encloses(lo: Vec3, hi: Vec3, b: &Box3) -> bool {
    let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
    let ulp = |x: f64| (x.abs() as f32).max(f32::MIN_POSITIVE) as f64 * f32::EPSILON as f64;
    (0..3).all(|k| {
        lo[k] <= b.lo[k] && hi[k] >= b.hi[k] && b.lo[k] - lo[k] <= ulp(b.lo[k]) && hi[k] - b.hi[k] <= ulp(b.hi[k])
    })
}

#[test]
fn the_twin_reads_the_curve_records_the_layout_wrote() {
    let mut joints = hard_joints();
    joints.extend(["shoulder", "hip"].map(common::preset));
    for joint in &joints {
        let (curve, arc) = match &joint.swing {
            SwingLimit::Ellipse(e) => (e.arc(joint.parametrization).sampled(), Some(e.arc(joint.parametrization))),
            SwingLimit::Polygon(p) => (p.sampled(joint.parametrization), None),
            _ => continue,
        };
        let read = CpuTwin::new(joint).curve_records();
        let name = &joint.name;
        assert_eq!(read.pieces.len(), curve.pieces().len(), "{name}: pieces");
        for (i, (got, p)) in read.pieces.iter().zip(curve.pieces()).enumerate() {
            let (kind, shape) = match p.piece.curve {
                PieceCurve::Segment { a, b } => (0, [a.x, a.y, b.x, b.y]),
                PieceCurve::Ellipse { radii } => (1, [radii[0], radii[1], p.piece.span[0], p.piece.span[1]]),
            };
            let want = (
                f32s(p.centre),
                p.radius.map(|r| r as f32),
                p.first as u32,
                p.count as u32,
                kind,
                shape.map(|x| x as f32),
            );
            let have =
                (got.centre, [got.cos_radius, got.sin_radius], got.first, got.count, got.kind, got.shape.to_array());
            assert_eq!(have, want, "{name}: piece {i}");
        }
        assert_eq!(read.samples.len(), curve.samples().len(), "{name}: samples");
        for (i, ((got, [lo2, hi2, lo3, hi3]), s)) in read.samples.iter().zip(curve.samples()).enumerate() {
            let f = &s.frame;
            let want = (s.t as f32, f32s(f.b), f32s(f.b1), f32s(f.b2), s.slack as f32);
            assert_eq!((got.t, got.b, got.b1, got.b2, got.slack), want, "{name}: sample {i}");
            assert!(encloses(*lo2, *hi2, &s.b2), "{name}: sample {i}'s B₂ [{lo2}, {hi2}] against {:?}", s.b2);
            assert!(encloses(*lo3, *hi3, &s.b3), "{name}: sample {i}'s B₃ [{lo3}, {hi3}] against {:?}", s.b3);
        }
        let (ends, table) = match arc {
            Some(arc) => (
                arc.end_frames().iter().flat_map(|f| [f.b, f.b1, f.b2].map(f32s)).collect(),
                arc.table().iter().map(|&t| t as f32).collect(),
            ),
            None => (Vec::new(), Vec::new()),
        };
        assert_eq!(read.ends, ends, "{name}: the ellipse's end records");
        assert_eq!(read.start_table, table, "{name}: the ellipse's start table");
    }
}
