//! Twin of shaders/shared/joint.wgsl: the joint's limits as the shaders read them, from the
//! same layout (src/gpu/layout.rs).

use crate::gpu::layout::{JointData, JointLimits, SwingVertex, TwistSample};

pub const SWING_ELLIPSE: u32 = 1;
pub const SWING_POLYGON: u32 = 2;
pub const SWING_SPHERICAL_POLYGON: u32 = 3;
pub const TWIST_UNLIMITED: u32 = 0;
pub const TWIST_CONSTANT: u32 = 1;

/// The shaders' bindings 0 to 2: what every function of the twin reads the limits from.
pub struct Kernel<'a> {
    pub limits: &'a JointLimits,
    pub swing_vertices: &'a [SwingVertex],
    pub twist_samples: &'a [TwistSample],
}

impl<'a> Kernel<'a> {
    pub fn new(data: &'a JointData) -> Self {
        Kernel { limits: &data.limits, swing_vertices: &data.vertices, twist_samples: &data.samples }
    }

    #[inline]
    pub fn parametrization(&self) -> u32 {
        self.limits.kind[0]
    }
}
