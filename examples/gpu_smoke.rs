use swingtwist::gpu::{Gpu, RunOptions};
use swingtwist::Joint;
fn main() {
    let gpu = Gpu::new(None).unwrap();
    println!("adapter {} max rows {}", gpu.adapter_name(), gpu.max_chunk_rows());
    let mut s = 12345u64;
    let mut next = || { s ^= s << 13; s ^= s >> 7; s ^= s << 17; (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0 };
    let qs: Vec<[f32; 4]> = (0..200_000).map(|_| [next() as f32, next() as f32, next() as f32, next() as f32]).collect();
    for name in swingtwist::presets::names() {
        let joint = Joint::load(name).unwrap();
        let mut rows = Vec::new();
        let t = std::time::Instant::now();
        let timings = gpu.classify(&joint, [Ok(qs.clone())], |r| { rows.extend_from_slice(r); Ok(()) }, RunOptions::default()).unwrap();
        let el = t.elapsed().as_secs_f64();
        let mut worst_s = 0f64; let mut worst_t = 0f64; let mut status_diff = 0;
        for (q, r) in qs.iter().zip(&rows) {
            let c = joint.classify(q.map(|v| v as f64));
            if c.status as u32 != r.status { if c.swing_margin.abs() > 1e-5 && c.twist_margin.abs() > 1e-5 { status_diff += 1; } }
            if c.swing_margin.is_finite() { worst_s = worst_s.max((c.swing_margin - r.swing_margin as f64).abs()); }
            if c.twist_margin.is_finite() { worst_t = worst_t.max((c.twist_margin - r.twist_margin as f64).abs()); }
        }
        let mut cl = Vec::new();
        gpu.clamp(&joint, [Ok(qs.clone())], |r| { cl.extend_from_slice(r); Ok(()) }, RunOptions::default()).unwrap();
        let mut worst_c = 0f64;
        for (q, c) in qs.iter().zip(&cl) {
            let r = joint.clamp(q.map(|v| v as f64));
            let a = glam::DQuat::from_array(r).normalize(); let b = glam::DQuat::from_array(c.map(|v| v as f64)).normalize();
            let ang = swingtwist::swing_twist::orientation_angle(a, b);
            if ang > 1e-4 { let cq = joint.classify(q.map(|v| v as f64)); let d = swingtwist::swing_twist::limb_direction(glam::DQuat::from_array(q.map(|v| v as f64)).normalize());
              let dg = swingtwist::swing_twist::great_circle_angle(d, swingtwist::swing_twist::limb_direction(b)); let dr = swingtwist::swing_twist::great_circle_angle(d, swingtwist::swing_twist::limb_direction(a));
              let sep = swingtwist::swing_twist::great_circle_angle(swingtwist::swing_twist::limb_direction(a), swingtwist::swing_twist::limb_direction(b));
              println!("  ang {ang:e} margin {:e} ref dist {dr:e} gpu dist {dg:e} diff {:e} point sep {sep:e} gpu class {:?}", cq.swing_margin, dg-dr, joint.classify(c.map(|v| v as f64)).status); }
            worst_c = worst_c.max(ang);
        }
        println!("{name}: {el:.2}s {timings:?} status diffs outside band {status_diff}, worst swing {worst_s:e} twist {worst_t:e} clamp {worst_c:e}");
    }
}
