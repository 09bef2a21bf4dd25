//! The one definition, on the Rust side, of every struct the shaders share with the CPU;
//! `tests/shaders.rs` checks sizes and offsets against naga's reflection of the WGSL.

use crate::joint::{Classification, Joint};
use crate::limits::{SwingLimit, TwistLimit};
use bytemuck::{Pod, Zeroable};

/// `JointLimits` (uniform): what kind of limits, and the constant ones.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct JointLimits {
    /// Parametrization (0 axis-angle, 1 euler-xy), swing shape (0 unlimited, 1 ellipse,
    /// 2 polygon, 3 spherical polygon), twist kind (0 unlimited, 1 constant, 2 varying),
    /// swing vertex count.
    pub kind: [u32; 4],
    /// Twist sample count, unused ×3.
    pub counts: [u32; 4],
    /// Ellipse radii (rad), unused ×2.
    pub swing: [f32; 4],
    /// Constant twist min, max (rad), unused ×2.
    pub twist: [f32; 4],
}

/// `SwingVertex` (storage): a polygon vertex; see shaders/shared/joint.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SwingVertex {
    /// Parameter-plane polygon: swing parameters in x, y. Spherical polygon: unit vertex.
    pub point: [f32; 4],
    /// Spherical polygon: unit normal of the next edge in x, y, z; turning angle in w.
    pub normal: [f32; 4],
}

/// `TwistSample` (storage): one sample of a varying twist limit.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct TwistSample {
    /// Unit limb direction in x, y, z.
    pub direction: [f32; 4],
    /// Twist min, max (rad) in x, y.
    pub range: [f32; 4],
}

/// `ClassifyRow` (storage, output of the classify stage).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ClassifyRow {
    /// Status code, as [`crate::Status`].
    pub status: u32,
    /// 1 when singular.
    pub singular: u32,
    /// Swing margin, radians.
    pub swing_margin: f32,
    /// Twist margin, radians.
    pub twist_margin: f32,
}

impl ClassifyRow {
    /// The row as a [`Classification`]; an error for a status code no stage writes (a row
    /// the GPU left unwritten).
    pub fn to_classification(&self) -> crate::Result<Classification> {
        let status = *crate::Status::ALL.get(self.status as usize).ok_or_else(|| {
            crate::Error::Gpu(format!("the GPU returned status code {:#x}, which no stage writes", self.status))
        })?;
        Ok(Classification {
            status,
            singular: self.singular != 0,
            swing_margin: self.swing_margin as f64,
            twist_margin: self.twist_margin as f64,
        })
    }
}

/// `StreamParams` (uniform): which part of which sample stream a dispatch draws.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct StreamParams {
    /// First sample index (low, high word), seed (low, high word).
    pub first: [u32; 4],
    /// Samples in this dispatch, sampler code, grid twists per direction, grid directions.
    pub counts: [u32; 4],
}

/// A joint's limits as the shaders read them. Storage arrays hold at least one element, as
/// bindings must not be empty.
#[derive(Clone, Debug, PartialEq)]
pub struct JointData {
    /// The uniform.
    pub limits: JointLimits,
    /// Polygon vertices.
    pub vertices: Vec<SwingVertex>,
    /// Twist samples.
    pub samples: Vec<TwistSample>,
}

fn vec4(v: [f64; 3], w: f64) -> [f32; 4] {
    [v[0] as f32, v[1] as f32, v[2] as f32, w as f32]
}

impl JointData {
    /// Lays out a joint's limits.
    pub fn new(joint: &Joint) -> Self {
        let mut limits = JointLimits::zeroed();
        limits.kind[0] = match joint.parametrization {
            crate::Parametrization::AxisAngle => 0,
            crate::Parametrization::EulerXy => 1,
        };
        let mut vertices = Vec::new();
        match &joint.swing {
            SwingLimit::Unlimited => {}
            SwingLimit::Ellipse(e) => {
                limits.kind[1] = 1;
                let [r1, r2] = e.radii();
                limits.swing = [r1 as f32, r2 as f32, 0.0, 0.0];
            }
            SwingLimit::Polygon(p) => {
                limits.kind[1] = 2;
                vertices = p
                    .vertices()
                    .map(|v| SwingVertex { point: vec4([v[0], v[1], 0.0], 0.0), normal: [0.0; 4] })
                    .collect();
            }
            SwingLimit::SphericalPolygon(p) => {
                limits.kind[1] = 3;
                vertices = (0..p.vertices().len())
                    .map(|i| SwingVertex {
                        point: vec4(p.vertices()[i].to_array(), 0.0),
                        normal: vec4(p.edge_normals()[i].to_array(), p.turning_angles()[i]),
                    })
                    .collect();
            }
        }
        limits.kind[3] = vertices.len() as u32;
        let mut samples = Vec::new();
        match &joint.twist {
            TwistLimit::Unlimited => {}
            TwistLimit::Constant(r) => {
                limits.kind[2] = 1;
                limits.twist = [r.min as f32, r.max as f32, 0.0, 0.0];
            }
            TwistLimit::Varying(v) => {
                limits.kind[2] = 2;
                samples = v
                    .samples()
                    .iter()
                    .map(|s| TwistSample {
                        direction: vec4(s.direction.to_array(), 0.0),
                        range: [s.range.min as f32, s.range.max as f32, 0.0, 0.0],
                    })
                    .collect();
            }
        }
        limits.counts[0] = samples.len() as u32;
        if vertices.is_empty() {
            vertices.push(SwingVertex::zeroed());
        }
        if samples.is_empty() {
            samples.push(TwistSample::zeroed());
        }
        JointData { limits, vertices, samples }
    }
}
