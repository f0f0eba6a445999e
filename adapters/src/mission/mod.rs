//! Missions an autopilot can fly: a vehicle's planned Dubins path (Chen et al. 2018, docs/model.md
//! (10)-(12)) as MAVLink mission items in WGS84, and the file formats ground stations read.
//!
//! What each item does on an autopilot (PX4, ArduPilot):
//! - `MAV_CMD_DO_CHANGE_SPEED` (178): sets the airspeed target (param1 = 0 airspeed, param2 =
//!   m/s, param3 = -1 throttle unchanged). A DO item runs as soon as the NAV item before it is
//!   reached, so the speed placed before waypoint `k` holds on the leg that ends at `k`. The
//!   speed of each leg is its length over its planned duration, so the vehicle reaches every
//!   waypoint at the planned time (constant speed: one item at the start).
//! - `MAV_CMD_NAV_WAYPOINT` (16): fly to the point; param2 is the acceptance radius. Waypoints
//!   are placed at the ends of every segment (arc ends and tangent points) and, on arcs, at
//!   most `arc_spacing_m` apart, so the autopilot's line following stays near the arc.
//! - `MAV_CMD_NAV_LOITER_UNLIM` (17): circle for ever around (lat, lon) with radius |param3|,
//!   clockwise when param3 > 0, anticlockwise when < 0. Placed last, on the target circle when
//!   the target is a circle: the vehicles keep the formation's circle after the forming time.
//!
//! A plan made for a steady wind (`Plan::wind`, docs/model.md (23)) has its paths in the air
//! frame; its missions are ground-referenced: each waypoint is the vehicle's planned ground
//! position at its planned time (air-frame pose plus the wind's drift), and each
//! `DO_CHANGE_SPEED` sets the leg's ground speed (param1 = 1), its ground length over its planned
//! duration, so that the vehicle still reaches every waypoint at the planned time.
//!
//! Items use `MAV_FRAME_GLOBAL_RELATIVE_ALT` (3): altitude above home; DO items use
//! `MAV_FRAME_MISSION` (2). The home point is not an item: formats that carry it (WPL line 0,
//! `.plan` `plannedHomePosition`) write it separately.

pub mod csv_table;
pub mod geojson;
pub mod loiter;
pub mod qgc_plan;
pub mod wpl;

pub use loiter::LoiterCircle;

use crate::error::AdapterError;
use crate::geodesy::{GeoPoint, LocalFrame};
use ::mavlink::dialects::common::{MavCmd, MavFrame};
use reform_core::limits::{self, MAX_LENGTH_M};
use reform_core::path::{Path as _, SegmentKind};
use reform_core::plan::{Plan, VehiclePlan};
use reform_core::wind::Wind;

/// Segments shorter than this are skipped when placing waypoints, metres: a Dubins word whose
/// middle or end segment is zero (e.g. a pure turn) would otherwise give two waypoints at the
/// same spot, which autopilots reach at once. 1 mm is far below any acceptance radius.
pub const MIN_SEGMENT_M: f64 = 1e-3;

/// A speed change below this is not commanded, m/s: autopilots' airspeed loops hold the target
/// to about 0.5 m/s, and the legs' planned speeds differ only by rounding when constant.
pub const SPEED_CHANGE_TOL_MPS: f64 = 0.05;

/// One mission item, as MAVLink's MISSION_ITEM_INT carries it (with latitude and longitude in
/// degrees here; the wire scales them by 1e7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissionItem {
    /// The command.
    pub command: MavCmd,
    /// The coordinate frame.
    pub frame: MavFrame,
    /// Whether this is the current item (the first NAV item of a fresh mission).
    pub current: bool,
    /// Whether the autopilot continues to the next item when this one completes.
    pub autocontinue: bool,
    /// param1 .. param4, as the command defines them.
    pub params: [f32; 4],
    /// Latitude, degrees (param5); 0 for DO items.
    pub lat_deg: f64,
    /// Longitude, degrees (param6); 0 for DO items.
    pub lon_deg: f64,
    /// Altitude, metres in `frame` (param7).
    pub alt_m: f32,
}

impl MissionItem {
    /// The command number (MAV_CMD).
    pub fn command_id(&self) -> u16 {
        self.command as u32 as u16
    }

    /// The frame number (MAV_FRAME).
    pub fn frame_id(&self) -> u8 {
        self.frame as u32 as u8
    }

    /// Builds an item from the numbers a file or the wire carries.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] when the command or frame number is not one the
    /// common dialect defines.
    pub fn from_ids(
        command_id: u32,
        frame_id: u32,
        params: [f32; 4],
        position: (f64, f64, f32),
    ) -> Result<Self, AdapterError> {
        use num_traits::FromPrimitive;
        let command = MavCmd::from_u32(command_id)
            .ok_or_else(|| AdapterError::invalid("command", command_id, "not a MAV_CMD"))?;
        let frame = MavFrame::from_u32(frame_id)
            .ok_or_else(|| AdapterError::invalid("frame", frame_id, "not a MAV_FRAME"))?;
        Ok(MissionItem {
            command,
            frame,
            current: false,
            autocontinue: true,
            params,
            lat_deg: position.0,
            lon_deg: position.1,
            alt_m: position.2,
        })
    }

    /// Whether the item has a position (a NAV item in a global frame).
    pub fn has_position(&self) -> bool {
        self.frame != MavFrame::MAV_FRAME_MISSION
    }
}

/// The mission of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    /// Vehicle id.
    pub vehicle_id: String,
    /// Home point (the local frame's origin), altitude above mean sea level.
    pub home: GeoPoint,
    /// Items, in order (home excluded).
    pub items: Vec<MissionItem>,
    /// Per item, when the planned flight reaches it, seconds: a waypoint at its planned time,
    /// the loiter at the arrival (T); `None` for DO items.
    pub planned_times_s: Vec<Option<f64>>,
}

/// How plans become missions.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionOptions {
    /// Home point: origin of the local frame.
    pub home: GeoPoint,
    /// Flight altitude above home, metres.
    pub altitude_m: f64,
    /// Largest spacing of waypoints along an arc, metres.
    pub arc_spacing_m: f64,
    /// Waypoint acceptance radius (param2 of NAV_WAYPOINT), metres.
    pub acceptance_radius_m: f64,
    /// Loiter circle to end on; `None` ends with a waypoint at the slot.
    pub loiter: Option<LoiterCircle>,
}

impl MissionOptions {
    /// Options with the defaults: 100 m above home, 50 m arc spacing, 10 m acceptance radius,
    /// no loiter circle.
    pub fn new(home: GeoPoint) -> Self {
        MissionOptions {
            home,
            altitude_m: 100.0,
            arc_spacing_m: 50.0,
            acceptance_radius_m: 10.0,
            loiter: None,
        }
    }

    /// Checks every number against what an autopilot can use: the home point, an altitude
    /// above home in `(0, MAX_ALTITUDE_M]`, an arc spacing in `[MIN_ARC_SPACING_M,
    /// MAX_LENGTH_M]`, an acceptance radius in `(0, MAX_LENGTH_M]`, and the loiter circle.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), AdapterError> {
        GeoPoint::new(self.home.lat_deg, self.home.lon_deg, self.home.alt_m, "home")?;
        limits::check_magnitude("home.alt_m", self.home.alt_m, MAX_ALTITUDE_M, "m")?;
        limits::check_range("altitude_m", self.altitude_m, 0.0, MAX_ALTITUDE_M, "m")?;
        limits::check_range(
            "arc_spacing_m",
            self.arc_spacing_m,
            MIN_ARC_SPACING_M,
            MAX_LENGTH_M,
            "m",
        )?;
        limits::check_length("acceptance_radius_m", self.acceptance_radius_m)?;
        if let Some(l) = &self.loiter {
            l.validate()?;
        }
        Ok(())
    }
}

/// Most items of one mission: MISSION_COUNT carries the count as a `u16`, so no MAVLink
/// autopilot takes more than 65,535 (`mavlink upload` sends the items as they are).
pub const MAX_MISSION_ITEMS: usize = u16::MAX as usize;

/// Highest flight altitude above home, and largest magnitude of the home altitude above mean
/// sea level, metres: 20 km, above the ceiling of the highest-flying fixed-wing UAVs, and
/// far inside the `f32` of a mission item (`1e39` would be written as `inf`).
pub const MAX_ALTITUDE_M: f64 = 20_000.0;

/// Smallest spacing of waypoints along an arc, metres: 1 m, below the position accuracy of
/// the autopilots' GNSS and far below any acceptance radius; `1e-6` would ask for a billion
/// waypoints per kilometre of arc.
pub const MIN_ARC_SPACING_M: f64 = 1.0;

/// Longest segment of a path in the frame, metres: a straight line across the frame
/// ([`limits::MAX_POSITION_M`] each way, diagonally) or a full turn of the largest radius
/// ([`MAX_LENGTH_M`]) stays below 1e6 m; an arc segment of 1e12 m is refused, not sampled.
pub const MAX_SEGMENT_M: f64 = 1e6;

/// Number of waypoints [`waypoint_arc_lengths`] gives, counted without allocating them.
fn waypoint_count(vehicle: &VehiclePlan, arc_spacing_m: f64) -> usize {
    let mut n = 0usize;
    for segment in vehicle.path.segments() {
        let len = segment.length_m;
        if len < MIN_SEGMENT_M {
            continue;
        }
        let pieces = if segment.kind() == SegmentKind::Straight {
            1.0
        } else {
            (len / arc_spacing_m).ceil().max(1.0)
        };
        // Saturating: a segment of 1e300 m counts as more than any mission holds.
        n = n.saturating_add(if pieces < MAX_MISSION_ITEMS as f64 {
            pieces as usize
        } else {
            MAX_MISSION_ITEMS
        });
    }
    n.max(1)
}

/// Checks that the path starts, and each segment stays, within [`limits::MAX_POSITION_M`] of
/// home: beyond, the flat frame of the plan means nothing and the geodesic of a waypoint may
/// wrap around the Earth (a loiter at 1e308 m lands at lat -44, lon -119).
fn check_path_in_frame(vehicle: &VehiclePlan) -> Result<(), AdapterError> {
    let p = &vehicle.path;
    let field = |key: &str| format!("plan.vehicles[{}].path.{key}", vehicle.id);
    limits::check_position(field("start.x"), p.start().x)?;
    limits::check_position(field("start.y"), p.start().y)?;
    for (k, len) in p.segments().iter().map(|s| s.length_m).enumerate() {
        if !(len.is_finite() && (0.0..=MAX_SEGMENT_M).contains(&len)) {
            return Err(AdapterError::invalid(
                field(&format!("segment_lengths_m[{k}]")),
                len,
                format!("must be a length in [0, {MAX_SEGMENT_M:e}] m"),
            ));
        }
    }
    let end = p.end();
    limits::check_position(field("end.x"), end.x)?;
    limits::check_position(field("end.y"), end.y)?;
    Ok(())
}

/// Arc lengths of the waypoints along a vehicle's path, metres: every segment end (skipping
/// segments shorter than [`MIN_SEGMENT_M`]) and, on arcs, evenly spaced points at most
/// `arc_spacing_m` apart. The last is the path's end (the slot).
pub fn waypoint_arc_lengths(vehicle: &VehiclePlan, arc_spacing_m: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut s0 = 0.0;
    for segment in vehicle.path.segments() {
        let len = segment.length_m;
        if len < MIN_SEGMENT_M {
            s0 += len;
            continue;
        }
        let pieces = if segment.kind() == SegmentKind::Straight {
            1
        } else {
            ((len / arc_spacing_m).ceil() as usize).max(1)
        };
        for j in 1..=pieces {
            out.push(s0 + len * j as f64 / pieces as f64);
        }
        s0 += len;
    }
    if out.is_empty() {
        out.push(vehicle.path.length());
    }
    out
}

/// Planned time at arc length `s_m`, seconds: `s / v` at constant speed; with a profile, exact
/// for constant acceleration between its nodes (distance = mean speed x time).
pub fn time_at_arc_length(vehicle: &VehiclePlan, s_m: f64) -> f64 {
    match &vehicle.profile {
        None => {
            if vehicle.speed_mps > 0.0 {
                s_m.max(0.0) / vehicle.speed_mps
            } else {
                0.0
            }
        }
        Some(p) => {
            let n = p.s_m.len();
            if n == 0 {
                return 0.0;
            }
            if s_m <= p.s_m[0] {
                return p.time_s[0];
            }
            if s_m >= p.s_m[n - 1] {
                return p.time_s[n - 1];
            }
            let k = p.s_m.partition_point(|&v| v <= s_m).clamp(1, n - 1) - 1;
            let v0 = p.speed_mps[k];
            let v = p.speed_at_arc_length(s_m);
            let ds = s_m - p.s_m[k];
            if v0 + v > 0.0 {
                p.time_s[k] + 2.0 * ds / (v0 + v)
            } else {
                p.time_s[k]
            }
        }
    }
}

/// `DO_CHANGE_SPEED` param1 of an airspeed target.
const SPEED_TYPE_AIRSPEED: f32 = 0.0;

/// `DO_CHANGE_SPEED` param1 of a ground-speed target.
const SPEED_TYPE_GROUND_SPEED: f32 = 1.0;

fn change_speed(speed_type: f32, speed_mps: f64) -> MissionItem {
    MissionItem {
        command: MavCmd::MAV_CMD_DO_CHANGE_SPEED,
        frame: MavFrame::MAV_FRAME_MISSION,
        current: false,
        autocontinue: true,
        params: [speed_type, speed_mps as f32, -1.0, 0.0],
        lat_deg: 0.0,
        lon_deg: 0.0,
        alt_m: 0.0,
    }
}

/// The mission of one vehicle of a calm-air plan: airspeed changes, waypoints along its Dubins
/// path, and the loiter on the target circle when one is given.
///
/// # Errors
/// [`AdapterError::InvalidParameter`] when the options are invalid.
pub fn vehicle_mission(vehicle: &VehiclePlan, options: &MissionOptions) -> Result<Mission, AdapterError> {
    vehicle_mission_in_wind(vehicle, Wind::CALM, options)
}

/// The mission of one vehicle of a plan made for `wind` (module docs): in calm air as
/// [`vehicle_mission`]; in wind the waypoints are ground positions at the planned times and the
/// speed changes are ground speeds.
///
/// # Errors
/// [`AdapterError::InvalidParameter`] when the options are invalid, or the wind is not finite.
pub fn vehicle_mission_in_wind(
    vehicle: &VehiclePlan,
    wind: Wind,
    options: &MissionOptions,
) -> Result<Mission, AdapterError> {
    options.validate()?;
    let wind = wind.validated("plan.problem.wind")?;
    let speed_type = if wind.is_calm() {
        SPEED_TYPE_AIRSPEED
    } else {
        SPEED_TYPE_GROUND_SPEED
    };
    check_path_in_frame(vehicle)?;
    let waypoints = waypoint_count(vehicle, options.arc_spacing_m);
    // Each waypoint may bring a speed change; the loiter is one more item.
    if waypoints.saturating_mul(2).saturating_add(1) > MAX_MISSION_ITEMS {
        return Err(AdapterError::invalid(
            "arc_spacing_m",
            options.arc_spacing_m,
            format!(
                "gives {} with {waypoints} waypoints along its {:.0} m path, more than a \
                 MAVLink mission holds ({MAX_MISSION_ITEMS} items with the speed changes): \
                 use a larger spacing",
                vehicle.id,
                vehicle.length_m()
            ),
        ));
    }
    let frame = LocalFrame::new(options.home);
    let alt_m = options.altitude_m as f32;
    let mut items = Vec::new();
    let mut times = Vec::new();
    let mut commanded: Option<f64> = None;
    let (mut s_prev, mut t_prev) = (0.0, 0.0);
    let mut ground_prev = wind.ground_pose(vehicle.path.start(), 0.0);
    for s in waypoint_arc_lengths(vehicle, options.arc_spacing_m) {
        let t = time_at_arc_length(vehicle, s);
        // Over the ground: the air-frame pose plus the drift (the pose itself in calm air).
        let p = wind.ground_pose(vehicle.path.pose_at(s), t);
        let leg_m = if wind.is_calm() {
            s - s_prev
        } else {
            p.distance_to(&ground_prev)
        };
        let leg_speed = if t > t_prev {
            leg_m / (t - t_prev)
        } else {
            vehicle.speed_mps
        };
        if commanded.is_none_or(|c| (c - leg_speed).abs() > SPEED_CHANGE_TOL_MPS) {
            items.push(change_speed(speed_type, leg_speed));
            times.push(None);
            commanded = Some(leg_speed);
        }
        ground_prev = p;
        let (lat_deg, lon_deg) = frame.to_geodetic(p.x, p.y);
        items.push(MissionItem {
            command: MavCmd::MAV_CMD_NAV_WAYPOINT,
            frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
            current: false,
            autocontinue: true,
            params: [0.0, options.acceptance_radius_m as f32, 0.0, 0.0],
            lat_deg,
            lon_deg,
            alt_m,
        });
        times.push(Some(t));
        (s_prev, t_prev) = (s, t);
    }
    if let Some(l) = &options.loiter {
        let (lat_deg, lon_deg) = frame.to_geodetic(l.centre_east_m, l.centre_north_m);
        let signed_radius = if l.clockwise { l.radius_m } else { -l.radius_m };
        items.push(MissionItem {
            command: MavCmd::MAV_CMD_NAV_LOITER_UNLIM,
            frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
            current: false,
            autocontinue: true,
            params: [0.0, 0.0, signed_radius as f32, 0.0],
            lat_deg,
            lon_deg,
            alt_m,
        });
        times.push(Some(time_at_arc_length(vehicle, vehicle.length_m())));
    }
    if let Some(first) = items.first_mut() {
        first.current = true;
    }
    Ok(Mission {
        vehicle_id: vehicle.id.clone(),
        home: options.home,
        items,
        planned_times_s: times,
    })
}

/// The missions of every vehicle of a plan, in the plan's order (ground-referenced for a plan
/// made for a wind, [`vehicle_mission_in_wind`]).
///
/// # Errors
/// [`AdapterError::InvalidParameter`] when the options are invalid.
pub fn plan_missions(plan: &Plan, options: &MissionOptions) -> Result<Vec<Mission>, AdapterError> {
    plan.vehicles
        .iter()
        .map(|v| vehicle_mission_in_wind(v, plan.wind(), options))
        .collect()
}

/// A file-system-safe file stem for a vehicle id: letters, digits, `-` and `_` kept, the rest
/// replaced by `_`.
pub fn file_stem(vehicle_id: &str) -> String {
    let s: String = vehicle_id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "vehicle".to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests;
