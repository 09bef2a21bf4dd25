//! Adversarial orientation families, and how a device's results agree with the f64 reference
//! on them: where a joint model or an implementation breaks.
//!
//! Bands: statuses must agree wherever the reference's margins are farther than [`BAND`] from
//! zero; inside the band disagreements are counted, not failed. Margins must agree within
//! [`BAND`]. A clamped output must lie within [`BAND`] of the reference's, or else be valid
//! and as near to the input (a second nearest valid orientation at f32 resolution: another
//! boundary point as near, or the other twist bound when the twist lies halfway between them),
//! which is counted.

use crate::limits::SwingLimit;
use crate::limits::outline::boundary_loop;
use crate::sampling::Sampler;
use crate::swing_twist::{great_circle_angle, limb_direction, normalize_quat, orientation_angle, wrap_angle};
use crate::{Classification, Joint, Status, SwingTwist};
use glam::{DQuat, DVec3};
use rayon::prelude::*;
use std::f64::consts::PI;

/// The agreement band, radians.
pub const BAND: f64 = 1e-5;

/// How many failing rows a report keeps as examples.
const EXAMPLES: usize = 8;

/// One adversarial family: a name and its orientations `[x, y, z, w]` (any scale).
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// What the family probes.
    pub name: String,
    /// Its orientations.
    pub quats: Vec<[f64; 4]>,
}

/// SplitMix64: a small seeded generator for the families.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn twist(&mut self) -> f64 {
        (2.0 * self.uniform() - 1.0) * PI
    }

    fn direction(&mut self) -> DVec3 {
        let z = 2.0 * self.uniform() - 1.0;
        let phi = 2.0 * PI * self.uniform();
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

/// Distances from a boundary (radians) that the boundary families sit at, each on both sides.
pub const BOUNDARY_OFFSETS: [f64; 3] = [1e-7, 1e-5, 1e-3];

/// The orientation whose limb points along `d` by the direct swing from +z, twisted by `tau`
/// about the limb.
fn pointing(d: DVec3, tau: f64) -> DQuat {
    DQuat::from_rotation_arc(DVec3::Z, d) * DQuat::from_rotation_z(tau)
}

/// `d` turned by `angle` towards the unit tangent `t` (perpendicular to `d`).
fn towards(d: DVec3, t: DVec3, angle: f64) -> DVec3 {
    (d * angle.cos() + t * angle.sin()).normalize()
}

/// The adversarial families for a joint, each of about `count` orientations (`seed` fixes them).
///
/// Every orientation is exactly representable in f32 (up to its scale), so that the reference
/// and an f32 device read the same orientation: the families probe the arithmetic, not the
/// rounding of inputs. That rounding alone moves an orientation by up to about 6e-8 rad, and
/// near an euler-xy singularity at distance δ it moves the twist by about 6e-8/δ.
pub fn families(joint: &Joint, count: usize, seed: u64) -> Vec<Family> {
    let mut out = raw_families(joint, count, seed);
    for family in &mut out {
        for q in &mut family.quats {
            *q = f32_exact(*q);
        }
    }
    out
}

/// `q` with 24-bit mantissas, as f32 holds them, at any scale: an f32 quaternion times a power
/// of two.
fn f32_exact(q: [f64; 4]) -> [f64; 4] {
    let largest = q.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if !largest.is_finite() || largest == 0.0 {
        return q;
    }
    let scale = largest.log2().floor().exp2();
    q.map(|c| (c / scale) as f32 as f64 * scale)
}

fn raw_families(joint: &Joint, count: usize, seed: u64) -> Vec<Family> {
    let mut rng = Rng(seed ^ 0x5157_2e55);
    let mut out = Vec::new();
    if let Some(line) = boundary_loop(&joint.swing, joint.parametrization) {
        for offset in BOUNDARY_OFFSETS {
            out.push(Family {
                name: format!("swing boundary ±{offset:.0e}"),
                quats: boundary_hugging(&line, offset, count, &mut rng),
            });
        }
        if let Some(corners) = corners(&joint.swing, joint.parametrization) {
            out.push(Family { name: "polygon vertices".into(), quats: around_corners(&corners, count, &mut rng) });
        }
    }
    if !matches!(joint.twist, crate::limits::TwistLimit::Unlimited) {
        for offset in BOUNDARY_OFFSETS {
            out.push(Family {
                name: format!("twist bounds ±{offset:.0e}"),
                quats: twist_hugging(joint, offset, count, &mut rng),
            });
        }
    }
    out.push(Family {
        name: "twist near ±180°, halfway between bounds".into(),
        quats: twist_extremes(joint, count, &mut rng),
    });
    out.push(Family { name: "near singularities".into(), quats: near_singularities(joint, count, &mut rng) });
    out.push(Family {
        name: "scales, denormals, ±q, NaN, ∞, 0".into(), quats: scales_and_bad_values(count, &mut rng)
    });
    let control = (0..count as u64).map(|i| Sampler::Random.sample(seed, i).to_array()).collect();
    out.push(Family { name: "Haar random (control)".into(), quats: control });
    out
}

/// Orientations `offset` rad either side of the swing boundary, all along it, with random
/// twists: at each point of the drawn boundary loop, along the boundary's normal there.
fn boundary_hugging(line: &[DVec3], offset: f64, count: usize, rng: &mut Rng) -> Vec<[f64; 4]> {
    let ring = &line[..line.len() - 1];
    let n = ring.len();
    (0..count)
        .filter_map(|k| {
            let i = k * n / count.max(1) % n;
            let (prev, b, next) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let normal = b.cross(next - prev);
            if normal.length() < 1e-12 {
                return None;
            }
            let side = if k % 2 == 0 { 1.0 } else { -1.0 };
            let d = towards(b, normal.normalize(), side * offset);
            Some(pointing(d, rng.twist()).to_array())
        })
        .collect()
}

/// The polygon's vertices as limb directions, for polygon swing limits.
fn corners(swing: &SwingLimit, param: crate::Parametrization) -> Option<Vec<DVec3>> {
    match swing {
        SwingLimit::Polygon(p) => Some(p.vertices().map(|v| param.swing_direction(v)).collect()),
        SwingLimit::SphericalPolygon(p) => Some(p.vertices().to_vec()),
        _ => None,
    }
}

/// Orientations on small circles (the three offsets) around every vertex, concave ones
/// included, in 16 directions each, with random twists.
fn around_corners(corners: &[DVec3], count: usize, rng: &mut Rng) -> Vec<[f64; 4]> {
    (0..count)
        .map(|k| {
            let c = corners[k % corners.len()];
            let offset = BOUNDARY_OFFSETS[(k / corners.len()) % 3];
            let angle = 2.0 * PI * ((k / (3 * corners.len())) % 16) as f64 / 16.0;
            let e1 = c.any_orthonormal_vector();
            let t = e1 * angle.cos() + c.cross(e1) * angle.sin();
            pointing(towards(c, t, offset), rng.twist()).to_array()
        })
        .collect()
}

/// Orientations at random swings whose twist lies `offset` rad either side of a twist bound.
fn twist_hugging(joint: &Joint, offset: f64, count: usize, rng: &mut Rng) -> Vec<[f64; 4]> {
    let param = joint.parametrization;
    (0..count)
        .filter_map(|k| {
            let d = rng.direction();
            let range = joint.twist.range_at(d)?;
            let bound = if k % 4 < 2 { range.min } else { range.max };
            let side = if k % 2 == 0 { 1.0 } else { -1.0 };
            let swing = param.swing_from_direction(d);
            Some(param.compose(SwingTwist { swing, twist: wrap_angle(bound + side * offset) }).to_array())
        })
        .collect()
}

/// Twists at and next to ±180° and, where the twist is limited, halfway round from the range
/// (equally near both bounds).
fn twist_extremes(joint: &Joint, count: usize, rng: &mut Rng) -> Vec<[f64; 4]> {
    let param = joint.parametrization;
    (0..count)
        .map(|k| {
            let d = rng.direction();
            let swing = param.swing_from_direction(d);
            let twist = match (k % 4, joint.twist.range_at(d)) {
                (0, Some(r)) => wrap_angle(0.5 * (r.min + r.max) + PI),
                (1, _) => PI - 1e-7,
                (2, _) => -PI + 1e-7,
                _ => PI,
            };
            param.compose(SwingTwist { swing, twist }).to_array()
        })
        .collect()
}

/// Limb directions 1e-1 to 1e-9 rad from each singular direction, approached along many
/// directions, with random twists.
fn near_singularities(joint: &Joint, count: usize, rng: &mut Rng) -> Vec<[f64; 4]> {
    let singular = joint.parametrization.singular_directions();
    (0..count)
        .map(|k| {
            let s = singular[k % singular.len()];
            let distance = 10f64.powi(-(1 + (k / singular.len() % 9) as i32));
            let t = s.cross(rng.direction()).normalize();
            pointing(towards(s, t, distance), rng.twist()).to_array()
        })
        .collect()
}

/// Random orientations scaled from 1e-310 (float64 denormals) and 1e-45 (float32 denormals) to
/// 1e300, with both signs, and the invalid quaternions: zero, NaN, infinities.
fn scales_and_bad_values(count: usize, rng: &mut Rng) -> Vec<[f64; 4]> {
    const SCALES: [f64; 10] = [1e-310, 1e-45, 1e-40, 1e-30, 1e-5, 1.0, 3.0, 1e10, 1e30, 1e300];
    let mut out: Vec<[f64; 4]> = (0..count.saturating_sub(5))
        .map(|k| {
            let q = pointing(rng.direction(), rng.twist()).to_array();
            let sign = if (k / SCALES.len()).is_multiple_of(2) { 1.0 } else { -1.0 };
            q.map(|c| c * sign * SCALES[k % SCALES.len()])
        })
        .collect();
    out.extend([
        [0.0; 4],
        [f64::NAN, 0.0, 0.0, 1.0],
        [0.0, f64::INFINITY, 0.0, 1.0],
        [0.0, 0.0, f64::NEG_INFINITY, 0.0],
        [f64::NAN; 4],
    ]);
    out
}

/// How a device's results agree with the reference's over some orientations.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Agreement {
    /// Orientations compared.
    pub samples: usize,
    /// Of them, those with both margins farther than [`BAND`] from zero (or invalid input).
    pub outside_band: usize,
    /// Of those, how many got the reference's status.
    pub outside_band_agree: usize,
    /// Orientations with a margin within [`BAND`] of zero.
    pub in_band: usize,
    /// Of those, how many got another status than the reference's.
    pub in_band_disagreements: usize,
    /// Orientations the reference flags singular (their twist margins are not compared).
    pub singular: usize,
    /// Largest swing-margin difference, radians.
    pub worst_swing_margin: f64,
    /// Largest twist-margin difference, radians.
    pub worst_twist_margin: f64,
    /// Largest angle between the clamped orientations where the nearest one is unique, radians.
    pub worst_clamp: f64,
    /// Clamps that found a second nearest valid orientation, checked valid and as near.
    pub non_unique_clamps: usize,
    /// Rows outside the bands.
    pub failures: usize,
    /// The first few of them, described.
    pub examples: Vec<String>,
}

impl Agreement {
    /// Both reports together.
    pub fn merge(mut self, other: Agreement) -> Agreement {
        self.samples += other.samples;
        self.outside_band += other.outside_band;
        self.outside_band_agree += other.outside_band_agree;
        self.in_band += other.in_band;
        self.in_band_disagreements += other.in_band_disagreements;
        self.singular += other.singular;
        self.worst_swing_margin = self.worst_swing_margin.max(other.worst_swing_margin);
        self.worst_twist_margin = self.worst_twist_margin.max(other.worst_twist_margin);
        self.worst_clamp = self.worst_clamp.max(other.worst_clamp);
        self.non_unique_clamps += other.non_unique_clamps;
        self.failures += other.failures;
        self.examples.extend(other.examples);
        self.examples.truncate(EXAMPLES);
        self
    }

    /// Counts one status against the reference's: inside the band (a margin within [`BAND`]
    /// of zero) a disagreement is counted; outside it (invalid input included, whose margins
    /// are NaN) it fails.
    fn check_status(&mut self, q: [f64; 4], c: &Classification, g: &Classification) {
        if c.swing_margin.abs() <= BAND || c.twist_margin.abs() <= BAND {
            self.in_band = 1;
            self.in_band_disagreements = (c.status != g.status) as usize;
        } else {
            self.outside_band = 1;
            if c.status == g.status {
                self.outside_band_agree = 1;
            } else {
                self.fail(format!(
                    "{q:?}: status {:?} on the device, {:?} in the reference ({c:?} vs {g:?})",
                    g.status, c.status
                ));
            }
        }
    }

    fn fail(&mut self, message: String) {
        self.failures += 1;
        if self.examples.len() < EXAMPLES {
            self.examples.push(message);
        }
    }
}

/// The margin difference, or `None` when it is outside the band (NaN and infinities must
/// match exactly).
fn margin_difference(reference: f64, device: f64) -> Option<f64> {
    if reference.is_nan() || device.is_nan() {
        return (reference.is_nan() && device.is_nan()).then_some(0.0);
    }
    if reference.is_infinite() || device.is_infinite() {
        return (reference == device).then_some(0.0);
    }
    let diff = (reference - device).abs();
    (diff <= BAND).then_some(diff)
}

/// The reference's classification and clamp of each orientation, in parallel.
pub fn reference(joint: &Joint, qs: &[[f64; 4]]) -> Vec<(Classification, [f64; 4])> {
    qs.par_iter().with_min_len(64).map(|&q| joint.classify_and_clamp(q)).collect()
}

/// Compares a device's classifications and (when given) clamps of `qs` with the reference's.
pub fn compare(
    joint: &Joint,
    qs: &[[f64; 4]],
    classified: &[Classification],
    clamped: Option<&[[f64; 4]]>,
) -> Agreement {
    compare_with_reference(joint, qs, &reference(joint, qs), classified, clamped)
}

/// [`compare`] against reference results computed once (see [`reference`]), so that several
/// devices can be checked against one reference run.
pub fn compare_with_reference(
    joint: &Joint,
    qs: &[[f64; 4]],
    reference: &[(Classification, [f64; 4])],
    classified: &[Classification],
    clamped: Option<&[[f64; 4]]>,
) -> Agreement {
    let n = qs.len();
    assert!(
        reference.len() == n && classified.len() == n && clamped.is_none_or(|c| c.len() == n),
        "one result per orientation"
    );
    (0..n)
        .into_par_iter()
        .with_min_len(64)
        .map(|i| compare_row(joint, qs[i], reference[i], &classified[i], clamped.map(|c| c[i])))
        .reduce(Agreement::default, Agreement::merge)
}

/// How statuses alone (a status-only path) agree with the reference's classifications: the
/// same outside the band, disagreements inside it counted; the singular flags the same except
/// within a factor of two of the singular band.
pub fn compare_statuses(
    joint: &Joint,
    qs: &[[f64; 4]],
    reference: &[(Classification, [f64; 4])],
    statuses: &[Classification],
) -> Agreement {
    assert!(reference.len() == qs.len() && statuses.len() == qs.len(), "one result per orientation");
    (0..qs.len())
        .into_par_iter()
        .with_min_len(64)
        .map(|i| {
            let (c, g) = (reference[i].0, statuses[i]);
            let mut r = Agreement { samples: 1, ..Agreement::default() };
            let q = qs[i];
            r.check_status(q, &c, &g);
            if c.singular != g.singular && c.status != Status::InvalidInput {
                let d = limb_direction(normalize_quat(q).expect("valid input normalizes"));
                let distance = joint.parametrization.singularity_distance(d);
                if (distance - crate::SINGULAR_BAND).abs() > 0.5 * crate::SINGULAR_BAND {
                    r.fail(format!(
                        "{q:?}: singular {}, reference {c:?} ({distance:e} from a singularity)",
                        g.singular
                    ));
                }
            }
            r
        })
        .reduce(Agreement::default, Agreement::merge)
}

fn compare_row(
    joint: &Joint,
    q: [f64; 4],
    (c, reference): (Classification, [f64; 4]),
    g: &Classification,
    out: Option<[f64; 4]>,
) -> Agreement {
    let mut r = Agreement { samples: 1, ..Agreement::default() };
    if (c.status == Status::InvalidInput) != (g.status == Status::InvalidInput) {
        r.outside_band = 1;
        r.fail(format!("{q:?}: reference {c:?}, device {g:?}"));
        return r;
    }
    r.check_status(q, &c, g);
    match margin_difference(c.swing_margin, g.swing_margin) {
        Some(d) => r.worst_swing_margin = d,
        None => {
            r.fail(format!("{q:?}: swing margin {} on the device, {} in the reference", g.swing_margin, c.swing_margin))
        }
    }
    r.singular = c.singular as usize;
    if !c.singular {
        match margin_difference(c.twist_margin, g.twist_margin) {
            Some(d) => r.worst_twist_margin = d,
            None => r.fail(format!(
                "{q:?}: twist margin {} on the device, {} in the reference",
                g.twist_margin, c.twist_margin
            )),
        }
    }
    if let Some(out) = out {
        compare_clamp(joint, q, &c, reference, out, &mut r);
    }
    r
}

fn compare_clamp(
    joint: &Joint,
    q: [f64; 4],
    c: &Classification,
    reference: [f64; 4],
    out: [f64; 4],
    r: &mut Agreement,
) {
    if c.status == Status::InvalidInput {
        if !out.iter().all(|v| v.is_nan()) {
            r.fail(format!("{q:?}: invalid input clamped to {out:?}"));
        }
        return;
    }
    let (Some(a), Some(b)) = (normalize_quat(reference), normalize_quat(out)) else {
        r.fail(format!("{q:?}: clamp gave {out:?}"));
        return;
    };
    let angle = orientation_angle(a, b);
    if angle <= BAND {
        r.worst_clamp = angle;
        return;
    }
    // Not within the band: the device must have found a second nearest valid orientation, at
    // a second nearest boundary point or, with the swing inside, at the other twist bound when
    // the twist lies halfway between them.
    let input = normalize_quat(q).expect("valid input normalizes");
    let d = limb_direction(input);
    let optimum = (-c.swing_margin).max(0.0);
    let reached = great_circle_angle(d, limb_direction(b));
    let after = joint.classify(out);
    let valid = after.swing_margin >= -BAND && (after.singular || after.twist_margin >= -BAND);
    let second_boundary_point = c.swing_margin < 0.0 && reached <= optimum + BAND;
    let twist_tie = c.swing_margin >= 0.0
        && reached <= BAND
        && (orientation_angle(input, a) - orientation_angle(input, b)).abs() <= BAND;
    if valid && (second_boundary_point || twist_tie) {
        r.non_unique_clamps = 1;
    } else {
        r.fail(format!(
            "{q:?}: clamp {out:?} is {angle:e} from the reference {reference:?}; limb moved {reached:e} \
             (optimum {optimum:e}), result {after:?}"
        ));
    }
}
