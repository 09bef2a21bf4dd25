//! Shader checks that need no GPU: every stage assembles and validates with naga, and the Rust
//! layouts of the shared structs match naga's reflection of the WGSL.

use std::mem::{offset_of, size_of};
use swingtwist::gpu::layout::{ClampRow, ClassifyRow, JointLimits, StreamParams, TwistSample, Variant};
use swingtwist::gpu::shaders::{STAGES, assemble};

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
