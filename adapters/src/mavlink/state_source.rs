//! Where a simulated vehicle's state comes from: the narrow interface the endpoints stream
//! (position, heading, speed, bank over time), and its first source, the planned trajectory
//! itself (`VehiclePlan::pose_at_time`), continued on the loiter circle after arrival.

use crate::mission::LoiterCircle;
use reform_core::math::GRAVITY_MPS2;
use reform_core::path::Path;
use reform_core::plan::VehiclePlan;

/// One vehicle's state in the local frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// East, metres.
    pub east_m: f64,
    /// North, metres.
    pub north_m: f64,
    /// Altitude above home, metres.
    pub alt_m: f64,
    /// Heading, radians counter-clockwise from east (docs/model.md convention).
    pub heading_rad: f64,
    /// Speed over ground (still air), m/s.
    pub speed_mps: f64,
    /// Bank angle, radians, positive right wing down (a right turn).
    pub bank_rad: f64,
    /// Turn rate, rad/s, positive counter-clockwise.
    pub turn_rate_rps: f64,
}

/// Where a vehicle is in the mission it flies item by item.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MissionProgress {
    /// The item being flown to (or the loiter being flown).
    pub current_seq: u16,
    /// The last item reached, if any.
    pub reached_seq: Option<u16>,
}

/// A vehicle whose state can be asked for at any time since the start of the simulation.
pub trait StateSource: Send {
    /// The state at `t_s` seconds.
    fn state_at(&self, t_s: f64) -> VehicleState;

    /// Where the vehicle is in its mission at `t_s`, for sources that fly a mission item by
    /// item (an uploaded mission); `None` for those that fly a plan's path.
    fn mission_progress(&self, _t_s: f64) -> Option<MissionProgress> {
        None
    }
}

impl<T: StateSource + ?Sized> StateSource for Box<T> {
    fn state_at(&self, t_s: f64) -> VehicleState {
        (**self).state_at(t_s)
    }

    fn mission_progress(&self, t_s: f64) -> Option<MissionProgress> {
        (**self).mission_progress(t_s)
    }
}

/// The planned trajectory as the state source: the Dubins path at the planned speed, then the
/// loiter circle (when given) at the arrival speed.
#[derive(Debug, Clone)]
pub struct PlannedTrajectory {
    vehicle: VehiclePlan,
    loiter: Option<LoiterCircle>,
    altitude_m: f64,
    arrival_s: f64,
}

impl PlannedTrajectory {
    /// The source flying `vehicle` at `altitude_m` above home, then `loiter`.
    pub fn new(vehicle: VehiclePlan, loiter: Option<LoiterCircle>, altitude_m: f64) -> Self {
        let arrival_s = match &vehicle.profile {
            Some(p) => p.arrival_time_s(),
            None if vehicle.speed_mps > 0.0 => vehicle.length_m() / vehicle.speed_mps,
            None => 0.0,
        };
        PlannedTrajectory {
            vehicle,
            loiter,
            altitude_m,
            arrival_s,
        }
    }
}

/// Bank of a coordinated turn: `tan(phi) = v^2 kappa / g` (docs/model.md (2) solved for phi); a
/// left turn (kappa > 0) banks left, which is negative roll.
pub(crate) fn bank_of(speed_mps: f64, curvature: f64) -> f64 {
    -(speed_mps * speed_mps * curvature / GRAVITY_MPS2).atan()
}

impl StateSource for PlannedTrajectory {
    fn state_at(&self, t_s: f64) -> VehicleState {
        let v = &self.vehicle;
        let loiter = self.loiter.filter(|_| t_s > self.arrival_s);
        let Some(c) = loiter else {
            let s = v.arc_length_at_time(t_s);
            let p = v.path.pose_at(s);
            let speed = v.speed_at_time(t_s);
            let k = v.path.curvature_at(s);
            return VehicleState {
                east_m: p.x,
                north_m: p.y,
                alt_m: self.altitude_m,
                heading_rad: p.heading,
                speed_mps: speed,
                bank_rad: bank_of(speed, k),
                turn_rate_rps: speed * k,
            };
        };
        let speed = v.speed_at_time(self.arrival_s);
        let end = v.path.end();
        let dir = if c.clockwise { -1.0 } else { 1.0 };
        let theta0 = (end.y - c.centre_north_m).atan2(end.x - c.centre_east_m);
        let theta = theta0 + dir * speed * (t_s - self.arrival_s) / c.radius_m;
        let k = dir / c.radius_m;
        VehicleState {
            east_m: c.centre_east_m + c.radius_m * theta.cos(),
            north_m: c.centre_north_m + c.radius_m * theta.sin(),
            alt_m: self.altitude_m,
            heading_rad: reform_core::angle::normalize(theta + dir * std::f64::consts::FRAC_PI_2),
            speed_mps: speed,
            bank_rad: bank_of(speed, k),
            turn_rate_rps: speed * k,
        }
    }
}

/// A source that flies its plan and reports its progress through the mission generated from
/// that plan, by the planned time of each item (`Mission::planned_times_s`): the vehicle keeps
/// the plan's schedule (the simulator's time keeping holds it to about a second), so the
/// item it flies to is the first one whose planned time is still ahead.
pub struct MissionSchedule<S> {
    source: S,
    item_times_s: Vec<Option<f64>>,
}

impl<S: StateSource> MissionSchedule<S> {
    /// `source`, reaching mission item `k` at `item_times_s[k]` (`None` for DO items).
    pub fn new(source: S, item_times_s: Vec<Option<f64>>) -> Self {
        MissionSchedule { source, item_times_s }
    }
}

impl<S: StateSource> StateSource for MissionSchedule<S> {
    fn state_at(&self, t_s: f64) -> VehicleState {
        self.source.state_at(t_s)
    }

    /// The current item is the first timed one not yet reached (the last, the loiter, once it
    /// is reached); the reached one the last whose time has passed. `None` without timed items.
    fn mission_progress(&self, t_s: f64) -> Option<MissionProgress> {
        let timed = || {
            self.item_times_s
                .iter()
                .enumerate()
                .filter_map(|(k, t)| t.map(|t| (u16::try_from(k).unwrap_or(u16::MAX), t)))
        };
        let last = timed().next_back()?;
        let reached_seq = timed().filter(|&(_, t)| t <= t_s).map(|(k, _)| k).next_back();
        let current_seq = timed().find(|&(_, t)| t > t_s).map_or(last.0, |(k, _)| k);
        Some(MissionProgress {
            current_seq,
            reached_seq,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample_plan::{triangle_to_circle_plan, SAMPLE_CIRCLE};

    #[test]
    fn follows_the_plan_then_the_circle() {
        let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
        let v = plan.vehicles[0].clone();
        let src = PlannedTrajectory::new(v.clone(), Some(SAMPLE_CIRCLE), 100.0);
        let t = plan.formation_time_s;
        let a = src.state_at(0.5 * t);
        let p = v.pose_at_time(0.5 * t);
        assert!((a.east_m - p.x).abs() < 1e-9 && (a.north_m - p.y).abs() < 1e-9);
        // After arrival: on the circle, tangent, anticlockwise.
        for dt in [1.0, 30.0, 100.0] {
            let s = src.state_at(t + dt);
            let r = (s.east_m - 300.0).hypot(s.north_m - 300.0);
            assert!((r - 200.0).abs() < 1e-6);
            let radial = (s.north_m - 300.0).atan2(s.east_m - 300.0);
            let d =
                reform_core::angle::signed_difference(s.heading_rad, radial + std::f64::consts::FRAC_PI_2);
            assert!(d.abs() < 1e-9);
            // Left turn: negative roll, tan(phi) = v^2 / (g R).
            let expect = -(s.speed_mps.powi(2) / (GRAVITY_MPS2 * 200.0)).atan();
            assert!((s.bank_rad - expect).abs() < 1e-12);
        }
        // Continuous at arrival.
        let before = src.state_at(t - 1e-6);
        let after = src.state_at(t + 1e-6);
        assert!((before.east_m - after.east_m).hypot(before.north_m - after.north_m) < 1e-3);
    }

    #[test]
    fn the_schedule_gives_the_item_ahead_and_the_last_one_passed() {
        let plan = triangle_to_circle_plan(SAMPLE_CIRCLE, 0.3);
        let src = PlannedTrajectory::new(plan.vehicles[0].clone(), Some(SAMPLE_CIRCLE), 100.0);
        // A speed item, two waypoints at 10 s and 20 s, the loiter at 30 s.
        let s = MissionSchedule::new(src, vec![None, Some(10.0), Some(20.0), Some(30.0)]);
        let at = |t: f64| s.mission_progress(t).unwrap();
        assert_eq!(
            at(0.0),
            MissionProgress {
                current_seq: 1,
                reached_seq: None
            }
        );
        assert_eq!(
            at(10.0),
            MissionProgress {
                current_seq: 2,
                reached_seq: Some(1)
            }
        );
        assert_eq!(
            at(25.0),
            MissionProgress {
                current_seq: 3,
                reached_seq: Some(2)
            }
        );
        assert_eq!(
            at(100.0),
            MissionProgress {
                current_seq: 3,
                reached_seq: Some(3)
            }
        );
        assert!(MissionSchedule::new(s.source.clone(), vec![None])
            .mission_progress(1.0)
            .is_none());
        // The state is the source's.
        assert_eq!(s.state_at(12.0), s.source.state_at(12.0));
    }
}
