//! The loiter circle a mission ends on: the target circle of a circle formation (docs/model.md
//! (8), (9)), given or recovered from the slot poses of a plan.

use crate::error::AdapterError;
use reform_core::limits;
use reform_core::plan::Plan;
use reform_core::pose::Pose;

/// Slots farther than this from the recovered circle mean the target was not a circle,
/// metres. Slot poses come from the closed form (8), (9) in double precision (rounding near
/// 1e-9 m at kilometre scale) and survive JSON exactly, so a centimetre only rejects genuine
/// non-circles.
pub const CIRCLE_FIT_TOL_M: f64 = 1e-2;

/// Normals whose cross product is below this are parallel and give no centre (sine of the
/// angle between two slots' normals). 1e-6 rad leaves the intersection well conditioned at
/// circle radii up to kilometres.
const PARALLEL_TOL: f64 = 1e-6;

/// A circle in the local frame that the vehicles loiter on after the forming time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoiterCircle {
    /// Centre, east, metres.
    pub centre_east_m: f64,
    /// Centre, north, metres.
    pub centre_north_m: f64,
    /// Radius, metres.
    pub radius_m: f64,
    /// Direction of flight seen from above.
    pub clockwise: bool,
}

impl LoiterCircle {
    /// Checks the numbers.
    ///
    /// # Errors
    /// [`AdapterError::Core`] naming the field when the centre is not finite or beyond
    /// [`reform_core::limits::MAX_POSITION_M`] from home, or the radius is not a length of
    /// `(0, MAX_LENGTH_M]`.
    pub fn validate(&self) -> Result<(), AdapterError> {
        limits::check_position("loiter.centre_east_m", self.centre_east_m)?;
        limits::check_position("loiter.centre_north_m", self.centre_north_m)?;
        limits::check_length("loiter.radius_m", self.radius_m)?;
        Ok(())
    }

    /// Recovers the target circle from the slot poses of a plan: every slot lies on it with
    /// its heading tangent (docs/model.md (9)), so the centre is where the slots' normals meet.
    /// `None` when fewer than two slots have non-parallel normals or any slot misses the
    /// circle by more than [`CIRCLE_FIT_TOL_M`] (the target was not a circle).
    pub fn from_plan(plan: &Plan) -> Option<LoiterCircle> {
        let slots: Vec<Pose> = plan.vehicles.iter().map(|v| v.slot_pose).collect();
        let first = slots.first()?;
        let n0 = (-first.heading.sin(), first.heading.cos());
        // Centre = p0 + t0 n0 = pj + tj nj; solve for t0 with the first non-parallel pair.
        let t0 = slots.iter().skip(1).find_map(|p| {
            let nj = (-p.heading.sin(), p.heading.cos());
            let det = -n0.0 * nj.1 + n0.1 * nj.0;
            if det.abs() < PARALLEL_TOL {
                return None;
            }
            let (dx, dy) = (p.x - first.x, p.y - first.y);
            Some((-dx * nj.1 + dy * nj.0) / det)
        })?;
        let centre = (first.x + t0 * n0.0, first.y + t0 * n0.1);
        let radius_m = t0.abs();
        let clockwise = t0 < 0.0;
        let fits = slots.iter().all(|p| {
            let side = if clockwise { -1.0 } else { 1.0 };
            let expect = (
                p.x + side * radius_m * -p.heading.sin(),
                p.y + side * radius_m * p.heading.cos(),
            );
            (expect.0 - centre.0).hypot(expect.1 - centre.1) < CIRCLE_FIT_TOL_M
        });
        (fits && radius_m > CIRCLE_FIT_TOL_M).then_some(LoiterCircle {
            centre_east_m: centre.0,
            centre_north_m: centre.1,
            radius_m,
            clockwise,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};

    #[test]
    fn recovers_the_target_circle_of_the_sample_plan() {
        for clockwise in [false, true] {
            let truth = LoiterCircle {
                clockwise,
                ..SAMPLE_CIRCLE
            };
            let plan = triangle_to_circle_plan(truth, 0.3);
            let got = LoiterCircle::from_plan(&plan).expect("a circle");
            assert_eq!(got.clockwise, clockwise);
            assert!((got.centre_east_m - truth.centre_east_m).abs() < 1e-6);
            assert!((got.centre_north_m - truth.centre_north_m).abs() < 1e-6);
            assert!((got.radius_m - truth.radius_m).abs() < 1e-6);
        }
    }

    #[test]
    fn a_non_circle_gives_none() {
        let mut plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
        plan.vehicles[2].slot_pose.x += 5.0;
        assert!(LoiterCircle::from_plan(&plan).is_none());
        plan.vehicles.truncate(1);
        assert!(LoiterCircle::from_plan(&plan).is_none());
    }
}
