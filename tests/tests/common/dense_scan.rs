//! The independent separation check of the end-to-end tests: the plan's poses sampled densely
//! over `[0, T]`, every pair compared, with nothing of the planner's own scan.

use reform_core::plan::Plan;
use reform_core::Pose;

/// Sampling step of the independent separation check, seconds: at most 40 m/s of closing
/// speed, so the sampled minimum is within 0.2 m of the true one.
pub const DENSE_DT_S: f64 = 0.01;

/// Minimum pairwise distance by sampling every [`DENSE_DT_S`] over `[0, T]`, all pairs.
pub fn dense_min_separation(plan: &Plan) -> f64 {
    let t_end = plan.formation_time_s;
    let steps = (t_end / DENSE_DT_S).ceil() as usize;
    let mut best = f64::INFINITY;
    for k in 0..=steps {
        let t = (k as f64 * DENSE_DT_S).min(t_end);
        let poses: Vec<Pose> = plan.vehicles.iter().map(|v| v.pose_at_time(t)).collect();
        for i in 0..poses.len() {
            for j in i + 1..poses.len() {
                best = best.min(poses[i].distance_to(&poses[j]));
            }
        }
    }
    best
}
