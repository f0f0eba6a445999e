//! Flying an uploaded mission: the state source a served vehicle switches to when a ground
//! station uploads a mission to it, so the ground station sees the vehicle fly what it sent.
//!
//! The model is kinematic, like [`super::state_source::PlannedTrajectory`]: constant speed
//! on each leg, coordinated turns at the vehicle's turning radius, no wind. From its state at
//! the moment the upload is accepted, the vehicle flies through the mission's items in order:
//!
//! - `MAV_CMD_NAV_WAYPOINT` (16): a leg to the point. Each leg is the shortest Dubins path
//!   ([`reform_core::dubins::shortest`], all six words) at the turning radius, arriving on the
//!   bearing of the next leg (the bearing of its own leg when it is the last), so the vehicle
//!   flies through each waypoint without stopping to turn. The altitude changes linearly along
//!   the leg.
//! - `MAV_CMD_DO_CHANGE_SPEED` (178): param2 > 0 is the speed of the legs that follow.
//! - `MAV_CMD_NAV_LOITER_UNLIM` (17): the end of the mission: a Dubins path onto the circle
//!   around (lat, lon), radius |param3| (at least the turning radius), clockwise when
//!   param3 > 0, then circling for ever. Items after it are never reached, as on an autopilot.
//!
//! Without a loiter item the vehicle circles anticlockwise at its turning radius around its
//! last waypoint (or where it was, when the mission has no waypoint), as autopilots loiter
//! at the end of a mission. Positions are in `MAV_FRAME_GLOBAL(_INT)` (altitude above sea
//! level) or `MAV_FRAME_GLOBAL_RELATIVE_ALT(_INT)` (above home); items in other frames, off
//! the globe or at a non-finite altitude, and other commands, are skipped. The progress (the item being flown, the last one reached) is
//! reported for MISSION_CURRENT and MISSION_ITEM_REACHED.

use super::state_source::{bank_of, MissionProgress, StateSource, VehicleState};
use crate::error::AdapterError;
use crate::geodesy::LocalFrame;
use crate::mission::MissionItem;
use ::mavlink::dialects::common::{MavCmd, MavFrame};
use reform_core::angle::normalize;
use reform_core::dubins::{self, DubinsPath};
use reform_core::path::Path;
use reform_core::Pose;
use std::f64::consts::FRAC_PI_2;

/// Two waypoints closer than this, metres, have no bearing between them: the vehicle keeps
/// its heading. A millimetre is far below any acceptance radius and far above rounding.
pub const SAME_POINT_M: f64 = 1e-3;

/// One leg: a Dubins path flown at constant speed, ending at mission item `seq` (`None` for
/// the entry onto the default loiter, which belongs to no item).
#[derive(Debug, Clone)]
struct Leg {
    path: DubinsPath,
    speed_mps: f64,
    start_s: f64,
    duration_s: f64,
    alt_m: [f64; 2],
    seq: Option<u16>,
}

impl Leg {
    /// The leg flying `path` at `speed_mps` from `start_s`, from altitude `alt_m[0]` to
    /// `alt_m[1]`.
    fn flown(path: DubinsPath, speed_mps: f64, start_s: f64, alt_m: [f64; 2], seq: Option<u16>) -> Leg {
        Leg {
            duration_s: path.length() / speed_mps,
            path,
            speed_mps,
            start_s,
            alt_m,
            seq,
        }
    }
}

/// The circle at the end of the mission.
#[derive(Debug, Clone, Copy)]
struct Loiter {
    centre: [f64; 2],
    radius_m: f64,
    /// +1 anticlockwise, -1 clockwise.
    dir: f64,
    /// Angle of the entry point seen from the centre, radians.
    entry_angle_rad: f64,
    speed_mps: f64,
    start_s: f64,
    alt_m: f64,
    /// The loiter item, or the last waypoint when the mission ends without one.
    seq: Option<u16>,
}

/// An uploaded mission as a state source.
#[derive(Debug, Clone)]
pub struct MissionTrajectory {
    start_s: f64,
    legs: Vec<Leg>,
    loiter: Loiter,
}

/// The local position and the altitude above home of a positioned item, or `None` for a
/// frame that is not global, coordinates off the globe or a non-finite altitude.
fn position_of(item: &MissionItem, frame: &LocalFrame) -> Option<([f64; 2], f64)> {
    let alt = f64::from(item.alt_m);
    // Off the globe or at a non-finite altitude: no position to fly to.
    let on_globe = (-90.0..=90.0).contains(&item.lat_deg) && (-180.0..=180.0).contains(&item.lon_deg);
    if !(on_globe && alt.is_finite()) {
        return None;
    }
    let alt_m = match item.frame {
        MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT | MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT => alt,
        MavFrame::MAV_FRAME_GLOBAL | MavFrame::MAV_FRAME_GLOBAL_INT => alt - frame.home().alt_m,
        _ => return None,
    };
    let (east, north) = frame.to_local(item.lat_deg, item.lon_deg);
    Some(([east, north], alt_m))
}

impl MissionTrajectory {
    /// The vehicle in state `start` at time `start_s` flying `items` (seq = index) with
    /// turning radius `turn_radius_m`.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] when `turn_radius_m` or the start speed is not a
    /// positive finite number, or the start state is not finite.
    pub fn new(
        start: VehicleState,
        start_s: f64,
        items: &[MissionItem],
        frame: &LocalFrame,
        turn_radius_m: f64,
    ) -> Result<Self, AdapterError> {
        Self::from_item(start, start_s, items, 0, frame, turn_radius_m)
    }

    /// As [`MissionTrajectory::new`], but flying the mission from item `first` on (a ground
    /// station's MISSION_SET_CURRENT); the items before it are skipped, speed changes among
    /// them too, and the items keep their sequence numbers.
    ///
    /// # Errors
    /// As [`MissionTrajectory::new`], and [`AdapterError::InvalidParameter`] when `first` is
    /// not an item of the mission.
    pub fn from_item(
        start: VehicleState,
        start_s: f64,
        items: &[MissionItem],
        first: usize,
        frame: &LocalFrame,
        turn_radius_m: f64,
    ) -> Result<Self, AdapterError> {
        if first > 0 && first >= items.len() {
            return Err(AdapterError::invalid(
                "first",
                first,
                format!("the mission has {} items", items.len()),
            ));
        }
        if !(turn_radius_m.is_finite() && turn_radius_m > 0.0) {
            return Err(AdapterError::invalid(
                "turn_radius_m",
                turn_radius_m,
                "must be a positive finite number",
            ));
        }
        if !(start.speed_mps.is_finite() && start.speed_mps > 0.0) {
            return Err(AdapterError::invalid(
                "start.speed_mps",
                start.speed_mps,
                "the vehicle must be flying to fly a mission",
            ));
        }
        let finite = [
            start.east_m,
            start.north_m,
            start.alt_m,
            start.heading_rad,
            start_s,
        ];
        if let Some(bad) = finite.iter().find(|v| !v.is_finite()) {
            return Err(AdapterError::invalid(
                "start",
                bad,
                "the start state must be finite",
            ));
        }
        // The route: waypoints (position, altitude, seq) up to the loiter item, and the speed of
        // the leg to each.
        let mut speed = start.speed_mps;
        let mut route: Vec<([f64; 2], f64, u16, f64)> = Vec::new();
        let mut loiter_item = None;
        for (k, item) in items.iter().enumerate().skip(first) {
            let seq = u16::try_from(k).unwrap_or(u16::MAX);
            match item.command {
                MavCmd::MAV_CMD_DO_CHANGE_SPEED if item.params[1] > 0.0 && item.params[1].is_finite() => {
                    speed = f64::from(item.params[1]);
                }
                MavCmd::MAV_CMD_NAV_WAYPOINT => {
                    if let Some((p, alt)) = position_of(item, frame) {
                        route.push((p, alt, seq, speed));
                    }
                }
                MavCmd::MAV_CMD_NAV_LOITER_UNLIM => {
                    if let Some((p, alt)) = position_of(item, frame) {
                        loiter_item = Some((p, alt, seq, item.params[2], speed));
                        break;
                    }
                }
                _ => {}
            }
        }
        let mut pose = Pose::new(start.east_m, start.north_m, start.heading_rad);
        let mut alt = start.alt_m;
        let mut t = start_s;
        let mut legs = Vec::with_capacity(route.len());
        let loiter_centre = loiter_item.map(|(p, ..)| p);
        for (k, &(p, wp_alt, seq, leg_speed)) in route.iter().enumerate() {
            let own = bearing([pose.x, pose.y], p);
            // Arrive on the bearing of the next leg (to the next waypoint, or towards the
            // loiter centre), else on the leg's own bearing.
            let next = route.get(k + 1).map(|n| n.0).or(loiter_centre);
            let heading = next.and_then(|n| bearing(p, n)).or(own).unwrap_or(pose.heading);
            let goal = Pose::new(p[0], p[1], heading);
            let leg = Leg::flown(
                dubins::shortest(pose, goal, turn_radius_m)?,
                leg_speed,
                t,
                [alt, wp_alt],
                Some(seq),
            );
            t += leg.duration_s;
            legs.push(leg);
            pose = goal;
            alt = wp_alt;
        }
        let (centre, radius_m, dir, seq, loiter_speed, loiter_alt) = match loiter_item {
            Some((c, a, seq, signed_radius, s)) => {
                let r = f64::from(signed_radius.abs()).max(turn_radius_m);
                let dir = if signed_radius > 0.0 { -1.0 } else { 1.0 };
                (c, r, dir, Some(seq), s, a)
            }
            None => {
                let last_seq = legs.last().and_then(|l| l.seq);
                ([pose.x, pose.y], turn_radius_m, 1.0, last_seq, speed, alt)
            }
        };
        // Onto the circle at its point nearest the vehicle, on the circle's tangent; when the
        // vehicle stands at the centre (loitering where it is), the circle starts beside it.
        let (dx, dy) = (pose.x - centre[0], pose.y - centre[1]);
        let entry_angle_rad = if dx.hypot(dy) < SAME_POINT_M {
            pose.heading - dir * FRAC_PI_2
        } else {
            dy.atan2(dx)
        };
        let entry = Pose::new(
            centre[0] + radius_m * entry_angle_rad.cos(),
            centre[1] + radius_m * entry_angle_rad.sin(),
            normalize(entry_angle_rad + dir * FRAC_PI_2),
        );
        // The entry onto a loiter item ends at that item; onto the default loiter, at none.
        let entry_seq = loiter_item.map(|(_, _, seq, ..)| seq);
        let path = dubins::shortest(pose, entry, turn_radius_m)?;
        let leg = Leg::flown(path, loiter_speed, t, [alt, loiter_alt], entry_seq);
        t += leg.duration_s;
        legs.push(leg);
        Ok(MissionTrajectory {
            start_s,
            legs,
            loiter: Loiter {
                centre,
                radius_m,
                dir,
                entry_angle_rad,
                speed_mps: loiter_speed,
                start_s: t,
                alt_m: loiter_alt,
                seq,
            },
        })
    }

    /// The time the vehicle reaches the loiter circle, seconds.
    pub fn loiter_start_s(&self) -> f64 {
        self.loiter.start_s
    }

    /// Where the vehicle is in its mission at `t_s`.
    pub fn progress_at(&self, t_s: f64) -> MissionProgress {
        let reached = |upto: usize| self.legs[..upto].iter().rev().find_map(|l| l.seq);
        match self.legs.iter().position(|l| t_s < l.start_s + l.duration_s) {
            Some(k) => MissionProgress {
                current_seq: self.legs[k].seq.or(self.loiter.seq).unwrap_or(0),
                reached_seq: reached(k),
            },
            None => MissionProgress {
                current_seq: self.loiter.seq.unwrap_or(0),
                reached_seq: reached(self.legs.len()),
            },
        }
    }
}

/// Bearing from `a` to `b`, radians counter-clockwise from east, or `None` when they coincide.
fn bearing(a: [f64; 2], b: [f64; 2]) -> Option<f64> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    (dx.hypot(dy) >= SAME_POINT_M).then(|| normalize(dy.atan2(dx)))
}

impl StateSource for MissionTrajectory {
    fn state_at(&self, t_s: f64) -> VehicleState {
        let t_s = t_s.max(self.start_s);
        if let Some(leg) = self.legs.iter().find(|l| t_s < l.start_s + l.duration_s) {
            let s = (t_s - leg.start_s) * leg.speed_mps;
            let p = leg.path.pose_at(s);
            let k = leg.path.curvature_at(s);
            let f = if leg.duration_s > 0.0 {
                (t_s - leg.start_s) / leg.duration_s
            } else {
                1.0
            };
            return VehicleState {
                east_m: p.x,
                north_m: p.y,
                alt_m: leg.alt_m[0] + (leg.alt_m[1] - leg.alt_m[0]) * f,
                heading_rad: p.heading,
                speed_mps: leg.speed_mps,
                bank_rad: bank_of(leg.speed_mps, k),
                turn_rate_rps: leg.speed_mps * k,
            };
        }
        let l = &self.loiter;
        let theta = l.entry_angle_rad + l.dir * l.speed_mps * (t_s - l.start_s) / l.radius_m;
        let k = l.dir / l.radius_m;
        VehicleState {
            east_m: l.centre[0] + l.radius_m * theta.cos(),
            north_m: l.centre[1] + l.radius_m * theta.sin(),
            alt_m: l.alt_m,
            heading_rad: normalize(theta + l.dir * FRAC_PI_2),
            speed_mps: l.speed_mps,
            bank_rad: bank_of(l.speed_mps, k),
            turn_rate_rps: l.speed_mps * k,
        }
    }

    fn mission_progress(&self, t_s: f64) -> Option<MissionProgress> {
        Some(self.progress_at(t_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geodesy::GeoPoint;

    fn frame() -> LocalFrame {
        LocalFrame::new(GeoPoint::new(47.397742, 8.545594, 488.0, "home").unwrap())
    }

    fn item(command: MavCmd, params: [f32; 4], at: [f64; 2], alt_m: f32) -> MissionItem {
        let (lat_deg, lon_deg) = frame().to_geodetic(at[0], at[1]);
        MissionItem {
            command,
            frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
            current: false,
            autocontinue: true,
            params,
            lat_deg,
            lon_deg,
            alt_m,
        }
    }

    fn start() -> VehicleState {
        VehicleState {
            east_m: 0.0,
            north_m: 0.0,
            alt_m: 100.0,
            heading_rad: 0.0,
            speed_mps: 16.0,
            bank_rad: 0.0,
            turn_rate_rps: 0.0,
        }
    }

    /// The closest approach to `p` over `[t0, t1]`, sampled every `dt` (`dt * speed` metres).
    fn closest(m: &MissionTrajectory, p: [f64; 2], t0: f64, t1: f64, dt: f64) -> (f64, f64) {
        let mut best = (f64::INFINITY, t0);
        let mut t = t0;
        while t <= t1 {
            let s = m.state_at(t);
            let d = (s.east_m - p[0]).hypot(s.north_m - p[1]);
            if d < best.0 {
                best = (d, t);
            }
            t += dt;
        }
        best
    }

    #[test]
    fn flies_through_each_waypoint_at_its_speed_then_circles_the_loiter() {
        let wp = [[800.0, 0.0], [800.0, 700.0]];
        let items = vec![
            item(MavCmd::MAV_CMD_NAV_WAYPOINT, [0.0; 4], wp[0], 120.0),
            item(
                MavCmd::MAV_CMD_DO_CHANGE_SPEED,
                [0.0, 20.0, -1.0, 0.0],
                [0.0, 0.0],
                0.0,
            ),
            item(MavCmd::MAV_CMD_NAV_WAYPOINT, [0.0; 4], wp[1], 120.0),
            // Anticlockwise (negative radius), 250 m.
            item(
                MavCmd::MAV_CMD_NAV_LOITER_UNLIM,
                [0.0, 0.0, -250.0, 0.0],
                [300.0, 700.0],
                120.0,
            ),
        ];
        let t0 = 10.0;
        let m = MissionTrajectory::new(start(), t0, &items, &frame(), 100.0).unwrap();
        // Continuous with the start state.
        let s0 = m.state_at(t0);
        assert!(s0.east_m.hypot(s0.north_m) < 1e-9 && (s0.alt_m - 100.0).abs() < 1e-9);
        // Each leg ends exactly on its waypoint (a Dubins path ends on its goal); sampled every
        // 1 ms the closest approach is within the sampling step.
        let (d0, t_wp0) = closest(&m, wp[0], t0, t0 + 200.0, 1e-3);
        assert!(d0 < 0.02, "waypoint 0 missed by {d0} m");
        let (d1, t_wp1) = closest(&m, wp[1], t_wp0, t_wp0 + 200.0, 1e-3);
        assert!(d1 < 0.02, "waypoint 1 missed by {d1} m");
        // Speeds: 16 m/s on the first leg, 20 m/s after the speed change.
        assert_eq!(m.state_at(t0 + 1.0).speed_mps, 16.0);
        assert_eq!(m.state_at(t_wp0 + 1.0).speed_mps, 20.0);
        // Moving at that speed: the distance of 10 ms apart is speed * 10 ms (less on arcs by
        // the chord, at most (v dt)^3 / (24 r^2), nothing at this scale).
        let (a, b) = (m.state_at(t0 + 2.0), m.state_at(t0 + 2.01));
        assert!(((b.east_m - a.east_m).hypot(b.north_m - a.north_m) - 0.16).abs() < 1e-6);
        // The altitude reaches the waypoint's.
        assert!((m.state_at(t_wp0).alt_m - 120.0).abs() < 0.1);
        // Progress: flying to 0, then 2 with 0 reached, then the loiter with 2 reached.
        assert_eq!(
            m.progress_at(t0 + 1.0),
            MissionProgress {
                current_seq: 0,
                reached_seq: None
            }
        );
        assert_eq!(
            m.progress_at(t_wp0 + 1.0),
            MissionProgress {
                current_seq: 2,
                reached_seq: Some(0)
            }
        );
        let after = m.loiter_start_s() + 1.0;
        assert_eq!(m.progress_at(after).current_seq, 3);
        assert_eq!(m.progress_at(t_wp1 + 1.0).reached_seq, Some(2));
        // On the circle for ever, anticlockwise and tangent.
        for dt in [0.0, 1.0, 60.0, 1000.0] {
            let s = m.state_at(m.loiter_start_s() + dt);
            let (rx, ry) = (s.east_m - 300.0, s.north_m - 700.0);
            assert!(
                (rx.hypot(ry) - 250.0).abs() < 1e-6,
                "{dt}: radius {}",
                rx.hypot(ry)
            );
            let tangent = normalize(ry.atan2(rx) + FRAC_PI_2);
            assert!(reform_core::angle::signed_difference(s.heading_rad, tangent).abs() < 1e-9);
            assert!(s.turn_rate_rps > 0.0);
        }
        // Continuous where the entry path meets the circle.
        let (x, y) = (
            m.state_at(m.loiter_start_s() - 1e-6),
            m.state_at(m.loiter_start_s() + 1e-6),
        );
        assert!((x.east_m - y.east_m).hypot(x.north_m - y.north_m) < 1e-3);
    }

    #[test]
    fn without_a_loiter_item_it_circles_its_last_waypoint_at_its_radius() {
        let items = vec![item(MavCmd::MAV_CMD_NAV_WAYPOINT, [0.0; 4], [0.0, 900.0], 100.0)];
        let m = MissionTrajectory::new(start(), 0.0, &items, &frame(), 120.0).unwrap();
        assert_eq!(m.progress_at(m.loiter_start_s() + 5.0).current_seq, 0);
        for dt in [0.0, 100.0] {
            let s = m.state_at(m.loiter_start_s() + dt);
            assert!((s.east_m.hypot(s.north_m - 900.0) - 120.0).abs() < 1e-6);
        }
    }

    #[test]
    fn an_empty_route_loiters_where_it_is_and_bad_input_is_named() {
        let m = MissionTrajectory::new(start(), 0.0, &[], &frame(), 80.0).unwrap();
        let s = m.state_at(500.0);
        assert!((s.east_m.hypot(s.north_m) - 80.0).abs() < 1e-6);
        let e = MissionTrajectory::new(start(), 0.0, &[], &frame(), 0.0).unwrap_err();
        assert!(e.to_string().contains("turn_radius_m"), "{e}");
        let still = VehicleState {
            speed_mps: 0.0,
            ..start()
        };
        let e = MissionTrajectory::new(still, 0.0, &[], &frame(), 80.0).unwrap_err();
        assert!(e.to_string().contains("start.speed_mps"), "{e}");
    }

    #[test]
    fn from_an_item_on_the_earlier_ones_are_skipped_and_seqs_kept() {
        let items = vec![
            item(MavCmd::MAV_CMD_NAV_WAYPOINT, [0.0; 4], [0.0, 600.0], 100.0),
            item(MavCmd::MAV_CMD_NAV_WAYPOINT, [0.0; 4], [700.0, 0.0], 100.0),
        ];
        let m = MissionTrajectory::from_item(start(), 0.0, &items, 1, &frame(), 100.0).unwrap();
        assert_eq!(m.progress_at(1.0).current_seq, 1);
        let (d, _) = closest(&m, [700.0, 0.0], 0.0, 200.0, 1e-3);
        assert!(d < 0.02);
        let (never, _) = closest(&m, [0.0, 600.0], 0.0, 200.0, 1e-2);
        assert!(never > 100.0, "the skipped waypoint is not flown to");
        let e = MissionTrajectory::from_item(start(), 0.0, &items, 2, &frame(), 100.0).unwrap_err();
        assert!(e.to_string().contains("first"), "{e}");
    }

    #[test]
    fn items_in_local_frames_and_other_commands_are_skipped() {
        let mut local = item(MavCmd::MAV_CMD_NAV_WAYPOINT, [0.0; 4], [5000.0, 0.0], 100.0);
        local.frame = MavFrame::MAV_FRAME_LOCAL_NED;
        let items = vec![
            local,
            item(MavCmd::MAV_CMD_NAV_RETURN_TO_LAUNCH, [0.0; 4], [0.0, 0.0], 0.0),
            item(MavCmd::MAV_CMD_NAV_WAYPOINT, [0.0; 4], [0.0, 600.0], 100.0),
        ];
        let m = MissionTrajectory::new(start(), 0.0, &items, &frame(), 100.0).unwrap();
        assert_eq!(m.progress_at(1.0).current_seq, 2);
        let (d, _) = closest(&m, [0.0, 600.0], 0.0, 200.0, 1e-3);
        assert!(d < 0.02);
    }
}
