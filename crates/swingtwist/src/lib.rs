//! Swing-and-twist range-of-motion limits for ball-and-socket joints (Baerlocher & Boulic).
//!
//! The crate users take. Its map (ARCHITECTURE.md has the whole workspace):
//! - the joint and its mathematics, from `swingtwist-core`, re-exported: [`joint`] (a [`Joint`],
//!   classify, [`joint::clamp`], [`joint::gradient`], the TOML format, the summary), [`limits`],
//!   [`swing_twist`], [`anatomy`], [`presets`], [`sampling`], [`error`];
//! - [`evaluator`]: batches on every device (`auto`, `gpu`, `cpu`, `reference`) through one
//!   backend interface (`backend/`, private), each keeping the contract the README states
//!   once (["The contract on every device"](#the-contract-on-every-device), below); the
//!   devices themselves are [`devices`]
//!   (`swingtwist-devices`: the shader ABI, the WGSL stages, the f32 twin, the f64 SIMD kernels);
//! - [`io`] (.npy, .npz, CSV, outputs written whole or not at all), [`summary`] (the counts
//!   commands report, one definition for the CLI and Python), [`volume`] (volumes and
//!   comparisons on the reference), [`twist_map`], [`stress`] (the stress families and their
//!   agreement checks), [`motion`] (BVH clips and rigs), [`fit`] (limits from recorded
//!   orientations), [`plot`] (pictures), [`fuzzing`] (the fuzz targets' entry points).
//!
//! An orientation q (a unit quaternion `[x, y, z, w]` mapping the joint's local frame into its
//! parent's) splits as q = q_swing ⊗ q_twist: the swing points the limb, which lies along local
//! +z, in the direction d = q·z; the twist turns it about itself. A [`Joint`] limits each part:
//! the swing by an ellipse or a polygon in the swing-parameter plane or by a spherical polygon,
//! the twist by a constant range or one that varies with the swing. The library API uses
//! radians; joint files and the command line use degrees.
//!
//! ```
//! use swingtwist::{Joint, Status};
//!
//! let joint = Joint::load("paper-shoulder")?; // ellipse radii 80° × 50°, twist −50°..55°
//! // 60° about local x: inside the 80° radius, zero twist.
//! let half = 30f64.to_radians();
//! let c = joint.classify([half.sin(), 0.0, 0.0, half.cos()]);
//! assert_eq!(c.status, Status::Valid);
//! assert!((c.swing_margin - 20f64.to_radians()).abs() < 1e-9);
//!
//! // 100° about local x is outside; clamp brings the limb back to the 80° boundary.
//! let half = 50f64.to_radians();
//! let q = [half.sin(), 0.0, 0.0, half.cos()];
//! assert_eq!(joint.classify(q).status, Status::SwingOut);
//! let clamped = joint.clamp(q);
//! assert_eq!(joint.classify(clamped).status, Status::Valid);
//! assert!((clamped[0] - 40f64.to_radians().sin()).abs() < 1e-9);
//! # Ok::<(), swingtwist::Error>(())
//! ```
//!
//! Building a joint in code and decomposing an orientation:
//!
//! ```
//! use swingtwist::limits::{Ellipse, SwingLimit, TwistLimit, TwistRange};
//! use swingtwist::{Joint, Parametrization};
//! use glam::DQuat;
//!
//! let joint = Joint::new(
//!     "cone",
//!     Parametrization::AxisAngle,
//!     SwingLimit::Ellipse(Ellipse::new([0.5, 0.5])?),
//!     TwistLimit::Constant(TwistRange::new(-0.3, 0.3)?),
//! );
//! let q = DQuat::from_rotation_y(0.2) * DQuat::from_rotation_z(0.4);
//! let parts = joint.parametrization.decompose(q);
//! assert!((parts.swing[1] - 0.2).abs() < 1e-12 && (parts.twist - 0.4).abs() < 1e-12);
//! let c = joint.classify(q.to_array());
//! assert_eq!(c.status, swingtwist::Status::TwistOut);
//! assert!((c.twist_margin + 0.1).abs() < 1e-12);
//! # Ok::<(), swingtwist::Error>(())
//! ```

#![warn(missing_docs)]

mod backend;
pub mod evaluator;
pub mod fit;
pub mod fuzzing;
pub mod io;
pub mod motion;
pub mod plot;
pub mod stress;
pub mod summary;
pub mod twist_map;
pub mod volume;

pub use swingtwist_core::{
    BOUNDARY_TOLERANCE, Clamped, Classification, Error, Gradients, Joint, JointSummary, Parametrization, Result,
    SINGULAR_BAND, SINGULAR_BIT, Status, SwingTwist,
};
pub use swingtwist_core::{anatomy, error, joint, limits, math, numbers, presets, rng, sampling, simd, swing_twist};
/// The devices' crate (`swingtwist-devices`): the shader ABI, the GPU, the f32 twin, the f64
/// SIMD kernels, the host's finishing of f32 rows and the tallies; [`evaluator`] chooses among them.
pub use swingtwist_devices as devices;

/// The README's code examples, run as doctests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeDoctests;
