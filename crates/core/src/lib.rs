//! swingtwist's core: the mathematics of a ball-and-socket joint, with no device and no file
//! format beyond the joint's own.
//!
//! - [`swing_twist`]: the decomposition q = q_swing ⊗ q_twist under the two swing
//!   parametrizations (axis-angle, XY Euler), over [`simd`] numbers ([`math`]: atan2 and sin/cos
//!   written once for one f64 and for SIMD registers).
//! - [`limits`]: one file per limit model (ellipse, parameter-plane polygon, spherical polygon,
//!   twist ranges), each swing shape answering [`limits::SwingShape`] (contains, nearest,
//!   tangent, area, one signature each), and [`limits::curve`], the certified nearest point on
//!   a mapped boundary.
//! - [`joint`]: a [`Joint`] and its f64 reference operations, one file each: classify
//!   (`joint/mod.rs`), [`joint::clamp`], [`joint::gradient`], the TOML format
//!   ([`joint::file`]) and the summary `check` prints ([`joint::summary`]).
//! - [`anatomy`] (where limits sit on a body), [`presets`] (the built-in joints, and
//!   [`Joint::load`] by name), [`sampling`] (the SO(3) sample streams every device draws),
//!   [`numbers`] (numbers printed to read back), [`rng`] (the tests' and stress families' seeded
//!   generator), [`error`] (the one error type of every swingtwist crate).
//!
//! Users take the `swingtwist` crate, which re-exports this one; the device kernels
//! (`swingtwist-devices`) build on it.

#![warn(missing_docs)]

pub mod anatomy;
pub mod error;
pub mod joint;
pub mod limits;
pub mod math;
pub mod numbers;
pub mod presets;
pub mod rng;
pub mod sampling;
pub mod simd;
pub mod swing_twist;

pub use error::{Error, Result};
pub use joint::clamp::Clamped;
pub use joint::gradient::Gradients;
pub use joint::summary::JointSummary;
pub use joint::{BOUNDARY_TOLERANCE, Classification, Joint, SINGULAR_BAND, SINGULAR_BIT, Status};
pub use swing_twist::{Parametrization, SwingTwist};
