//! Shared test helpers: a seeded generator, Haar-random orientations, approximate equality.
#![allow(dead_code)]

pub mod cli;
pub mod device_rows;
pub mod exhaustive;
pub mod hard_cases;

use glam::{DQuat, DVec3};
use swingtwist::Joint;

/// Asserts |a − b| ≤ tol and prints the difference when not.
#[macro_export]
macro_rules! assert_close {
    ($a:expr, $b:expr, $tol:expr) => {{
        let (a, b, tol): (f64, f64, f64) = ($a, $b, $tol);
        assert!((a - b).abs() <= tol, "{} = {a:e} and {} = {b:e} differ by {:e} > {tol:e}", stringify!($a), stringify!($b), (a - b).abs());
    }};
    ($a:expr, $b:expr, $tol:expr, $($ctx:tt)+) => {{
        let (a, b, tol): (f64, f64, f64) = ($a, $b, $tol);
        assert!((a - b).abs() <= tol, "{} = {a:e} and {} = {b:e} differ by {:e} > {tol:e}: {}", stringify!($a), stringify!($b), (a - b).abs(), format!($($ctx)+));
    }};
}

/// The crate's SplitMix64, which the stress families draw from too.
pub use swingtwist::rng::Rng;

/// A quaternion from an axis and an angle in degrees, as an `[x, y, z, w]` array.
pub fn rot(axis: DVec3, deg: f64) -> [f64; 4] {
    DQuat::from_axis_angle(axis.normalize(), deg.to_radians()).to_array()
}

pub fn preset(name: &str) -> Joint {
    Joint::load(name).unwrap_or_else(|e| panic!("preset {name}: {e}"))
}

/// A joint from TOML text, panicking with the error when it does not parse.
pub fn joint(toml: &str) -> Joint {
    Joint::from_toml(toml, "test").unwrap_or_else(|e| panic!("{e}"))
}

/// Haar-random unit quaternion number `i` of stream `seed`: a pure function of (seed, i), so
/// that large sets can be made in parallel and in chunks.
pub fn haar(seed: u64, i: u64) -> DQuat {
    let mut rng = Rng::new(seed ^ i.wrapping_mul(0xd1b5_4a32_d192_ed03));
    rng.next_u64();
    rng.quat()
}
