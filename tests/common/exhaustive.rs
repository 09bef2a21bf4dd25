//! The test oracle for nearest points on parameter-plane boundaries: the exhaustive search
//! the library used before its certified one. Both swing maps are 1-Lipschitz from the
//! parameter plane to the sphere, so over a sample interval the chord |d − b(t)| is at least
//! (c_a + c_b − speed·h)/2; the curve is sampled every 6° of parameter length, every interval
//! that bound cannot rule out is halved, and every half it still cannot rule out is refined by
//! golden-section search (so golden section only ever runs on 3° of the curve, as when the
//! oracle sampled every 3°, from half the samples). Slow (a hundred or more map evaluations a
//! query) and independent of the library's search.

use glam::{DVec2, DVec3};
use swingtwist::Joint;
use swingtwist::limits::SwingLimit;
use swingtwist::swing_twist::{Parametrization, great_circle_angle};

const SAMPLE_SPACING: f64 = 6.0 * std::f64::consts::PI / 180.0;
/// Golden-section steps per kept interval: 0.618^40 ≈ 4e-9 of it, where the chord, second order
/// in the parameter at its minimum, is within 1e-18 of its least value.
const GOLDEN_STEPS: usize = 40;

struct Curve<F: Fn(f64) -> DVec2> {
    at: F,
    speed: f64,
}

#[derive(Clone, Copy)]
struct Best {
    chord: f64,
    point: DVec3,
}

impl<F: Fn(f64) -> DVec2> Curve<F> {
    fn eval(&self, j: &Joint, d: DVec3, t: f64) -> Best {
        let point = j.parametrization.swing_direction((self.at)(t).to_array());
        Best { chord: (d - point).length(), point }
    }

    fn search(&self, j: &Joint, d: DVec3, mut best: Best) -> Best {
        let n = ((self.speed / SAMPLE_SPACING).ceil() as usize).max(2);
        let step = 1.0 / n as f64;
        let reach = self.speed * step;
        let samples: Vec<(f64, Best)> = (0..=n).map(|i| (i as f64 * step, self.eval(j, d, i as f64 * step))).collect();
        for s in &samples {
            if s.1.chord < best.chord {
                best = s.1;
            }
        }
        // The intervals the bound keeps, halved, and the halves it still keeps.
        let mut kept: Vec<(f64, f64, f64)> = Vec::new();
        for w in samples.windows(2) {
            if 0.5 * (w[0].1.chord + w[1].1.chord - reach) > best.chord {
                continue;
            }
            let t = 0.5 * (w[0].0 + w[1].0);
            let middle = self.eval(j, d, t);
            if middle.chord < best.chord {
                best = middle;
            }
            for (a, b) in [(w[0], (t, middle)), ((t, middle), w[1])] {
                kept.push((0.5 * (a.1.chord + b.1.chord - 0.5 * reach), a.0, b.0));
            }
        }
        kept.retain(|k| k.0 <= best.chord);
        kept.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (bound, lo, hi) in kept {
            if bound <= best.chord {
                best = self.golden(j, d, lo, hi, best);
            }
        }
        best
    }

    fn golden(&self, j: &Joint, d: DVec3, mut lo: f64, mut hi: f64, best: Best) -> Best {
        const INV_PHI: f64 = 0.618_033_988_749_894_9;
        let mut x1 = hi - INV_PHI * (hi - lo);
        let mut x2 = lo + INV_PHI * (hi - lo);
        let (mut f1, mut f2) = (self.eval(j, d, x1), self.eval(j, d, x2));
        for _ in 0..GOLDEN_STEPS {
            if f1.chord.min(f2.chord) - self.speed * (hi - lo) > best.chord {
                return best;
            }
            if f1.chord <= f2.chord {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - INV_PHI * (hi - lo);
                f1 = self.eval(j, d, x1);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + INV_PHI * (hi - lo);
                f2 = self.eval(j, d, x2);
            }
        }
        [f1, f2].into_iter().fold(best, |b, f| if f.chord < b.chord { f } else { b })
    }
}

/// The nearest boundary point to the unit direction `d` and its distance (great-circle angle),
/// for ellipse and parameter-polygon limits.
pub fn nearest(j: &Joint, d: DVec3) -> (f64, DVec3) {
    let start = Best { chord: f64::INFINITY, point: DVec3::ZERO };
    let best = match &j.swing {
        SwingLimit::Ellipse(e) => {
            let [r1, r2] = e.radii();
            let tau = std::f64::consts::TAU;
            let curve =
                Curve { at: |t: f64| DVec2::new(r1 * (tau * t).cos(), r2 * (tau * t).sin()), speed: tau * r1.max(r2) };
            curve.search(j, d, start)
        }
        SwingLimit::Polygon(p) => {
            let v: Vec<DVec2> = p.vertices().map(DVec2::from_array).collect();
            (0..v.len()).fold(start, |best, i| {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                Curve { at: |t: f64| a.lerp(b, t), speed: a.distance(b) }.search(j, d, best)
            })
        }
        _ => panic!("the oracle covers parameter-plane boundaries only"),
    };
    (great_circle_angle(d, best.point), best.point)
}

/// The distance from `d` to the boundary by dense sampling (`per_curve` points on an ellipse,
/// or on each polygon edge), each sampled local minimum refined by golden section over its
/// two neighbouring intervals: an independent check where the oracle and the search differ.
pub fn dense_distance(j: &Joint, d: DVec3, per_curve: usize) -> f64 {
    let param = j.parametrization;
    let curves: Vec<Box<dyn Fn(f64) -> DVec2>> = match &j.swing {
        SwingLimit::Ellipse(e) => {
            let [r1, r2] = e.radii();
            vec![Box::new(move |t: f64| {
                let a = std::f64::consts::TAU * t;
                DVec2::new(r1 * a.cos(), r2 * a.sin())
            })]
        }
        SwingLimit::Polygon(p) => {
            let v: Vec<DVec2> = p.vertices().map(DVec2::from_array).collect();
            (0..v.len())
                .map(|i| {
                    let (a, b) = (v[i], v[(i + 1) % v.len()]);
                    Box::new(move |t: f64| a.lerp(b, t)) as Box<dyn Fn(f64) -> DVec2>
                })
                .collect()
        }
        _ => panic!("parameter-plane boundaries only"),
    };
    let mut best = f64::INFINITY;
    let h = 1.0 / per_curve as f64;
    for curve in &curves {
        let g = |t: f64| great_circle_angle(d, param.swing_direction(curve(t.clamp(0.0, 1.0)).to_array()));
        let ternary = |mut lo: f64, mut hi: f64| {
            for _ in 0..100 {
                let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                if g(m1) <= g(m2) { hi = m2 } else { lo = m1 }
            }
            g(0.5 * (lo + hi))
        };
        let values: Vec<f64> = (0..=per_curve).map(|i| g(i as f64 * h)).collect();
        for i in 0..=per_curve {
            let left = if i > 0 { values[i - 1] } else { f64::INFINITY };
            let right = if i < per_curve { values[i + 1] } else { f64::INFINITY };
            best = best.min(values[i]);
            if values[i] <= left && values[i] <= right {
                best = best.min(ternary((i as f64 - 1.0) * h, (i as f64 + 1.0) * h));
            }
        }
        // Where an euler-xy curve crosses β = ±π/2 it reaches the singular point and its image
        // has a corner: the nearest point may sit within a sample spacing of it, on the smooth
        // side, where the sampled minima miss it.
        if param == Parametrization::EulerXy {
            let past = |t: f64| curve(t).y.abs() > std::f64::consts::FRAC_PI_2;
            for i in 0..per_curve {
                let (mut lo, mut hi) = (i as f64 * h, (i + 1) as f64 * h);
                if past(lo) == past(hi) {
                    continue;
                }
                let lo_past = past(lo);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if past(mid) == lo_past { lo = mid } else { hi = mid }
                }
                let crossing = if lo_past { hi } else { lo };
                best = best
                    .min(ternary((crossing - 2.0 * h).max(0.0), crossing))
                    .min(ternary(crossing, (crossing + 2.0 * h).min(1.0)));
            }
        }
    }
    best
}
