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

/// SplitMix64: small, seeded, good enough for test inputs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Haar-uniform unit quaternion (Shoemake).
    pub fn quat(&mut self) -> DQuat {
        let (u1, u2, u3) = (self.uniform(), self.uniform(), self.uniform());
        let tau = std::f64::consts::TAU;
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        DQuat::from_xyzw(a * (tau * u2).sin(), a * (tau * u2).cos(), b * (tau * u3).sin(), b * (tau * u3).cos())
    }

    /// Uniform unit vector.
    pub fn direction(&mut self) -> DVec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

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
