//! Re-checking a plan read from a file, before anyone simulates, exports or uploads it: a plan
//! file travels, and a plan edited by hand (or by a bug) must be refused, not flown.
//!
//! [`check_plan`] runs on every plan read from a file (`reform_scenario::input_file` parses
//! the file, schema version [`crate::plan::PLAN_SCHEMA_VERSION`], and calls it). It checks:
//!
//! - the problem echo: at least one vehicle, one plan per echoed vehicle with the same id, valid
//!   vehicle limits, a valid `d_min`, one radius bound per vehicle, distinct slots;
//! - the wind (when the plan is made for one): finite, no faster than
//!   [`crate::limits::MAX_SPEED_MPS`];
//! - each path: of the plan's family (`problem.path_family`), finite, starting at its vehicle's start pose ([`START_POSITION_TOL_M`]) and
//!   ending on its slot pose ([`END_POSITION_TOL_M`]; in a wind-aware plan, on the slot's
//!   air-frame target `G - W T`, docs/model.md (23): the ground track ends on the slot at T), with a turning radius of at least `r_min`
//!   and at most the radius bound, equal to its named decision variable when the plan has one; a
//!   clothoid path also continuous in pose and curvature from segment to segment (each segment
//!   integrated exactly, [`crate::fresnel`]), level at both ends, with curvature at most
//!   `1 / radius` and sharpness at most the roll-rate limit's `sigma_max` at the vehicle's
//!   `v_max` (`check_clothoid`);
//! - each speed: finite and positive; with a profile, the profile is consistent (arrays of equal
//!   length, finite, arc lengths from 0 to the path length, times from 0 increasing, arc length
//!   gained equal to the speed integrated, [`PROFILE_CONSISTENCY_TOL_M`]);
//! - arrival: every vehicle reaches its slot at the forming time T ([`ARRIVAL_CHECK_TOL_S`]);
//! - the lower bound of T, when the plan has one: finite and `>= 0`, not above the T of a
//!   successful plan, its gap `(T - bound) / T` as stated ([`LOWER_BOUND_GAP_TOL`]) and absent
//!   from a failed plan (whether a bound marked proven is one cannot be recomputed from the
//!   plan: that is the optimiser's claim);
//! - the verdict: `success` equals "no violations"; each vehicle without a declared violation
//!   flies within its speed limits ([`SPEED_CHECK_TOL_MPS`]) and, under profiles, its
//!   acceleration limit ([`ACCEL_CHECK_TOL_MPS2`]); the separation, recomputed from the paths
//!   ([`crate::separation`], certified), is at least `d_min` unless the plan declares the
//!   separation violation, and the plan's own certified bound is not above a distance the
//!   vehicles actually reach.
//!
//! The first failed check is the error ([`CoreError::PlanCheck`]), naming the check, the
//! vehicle and the field.

use crate::cc_steer::CcPath;
use crate::elongation::{ElongatedPath, Extension};
use crate::error::CoreError;
use crate::plan::{MinSeparation, Plan, PlannedPath, Violation, PLAN_SCHEMA_VERSION};
use crate::pose::Pose;
use crate::problem::SpeedModel;
use crate::profile_plan::{profile_tracks_separation, ProfileTrack};
use crate::separation::{min_separation, PreparedTrack, SegmentTrack};
use crate::speed_profile::SpeedProfile;
use crate::speed_qp::ARRIVAL_TOLERANCE_S;

/// How far a path may start from its vehicle's start position, metres. The planner copies the
/// start pose into the path and JSON keeps every `f64` exactly, so any difference is an edit; a
/// micrometre is far above no rounding at all and far below anything that can be flown.
pub const START_POSITION_TOL_M: f64 = 1e-6;

/// How far a path's start heading may differ from its vehicle's, radians (as
/// [`START_POSITION_TOL_M`]: the heading is copied).
pub const START_HEADING_TOL_RAD: f64 = 1e-9;

/// How far a path may end from its slot position, metres. The end of a Dubins path is the
/// closed-form solution advanced along three segments, exact to the rounding of a few
/// operations on kilometre-scale numbers (below a nanometre); a millimetre leaves room for
/// long paths and for other path families solved numerically, and is three orders below the
/// path-following accuracy of the aircraft (metres).
pub const END_POSITION_TOL_M: f64 = 1e-3;

/// How far a path's end heading may differ from its slot's, radians: a millimetre over the
/// shortest turn radius of interest (tens of metres) is below 1e-4 rad; 1e-6 rad is the
/// rounding of the heading accumulated over three segments with ample room.
pub const END_HEADING_TOL_RAD: f64 = 1e-6;

/// How far a vehicle's arrival may be from the forming time T, seconds: twice the arrival
/// tolerance of the speed-profile solver ([`ARRIVAL_TOLERANCE_S`], 0.1 ms; a profile arrives
/// within it of T, not exactly at T), the factor two for the rounding of the profile's time
/// sum; constant-speed plans arrive at T to rounding.
pub const ARRIVAL_CHECK_TOL_S: f64 = 2.0 * ARRIVAL_TOLERANCE_S;

/// How far a speed may lie outside the vehicle's `[v_min, v_max]`, m/s: the constant speeds
/// `l / T` hit `v_max` to rounding, and retiming a profile to arrive at exactly T changes its
/// speeds by parts per million (3e-5 m/s at 20 m/s); a millimetre per second is far below any
/// airspeed control.
pub const SPEED_CHECK_TOL_MPS: f64 = 1e-3;

/// How far a profile's acceleration may exceed the vehicle's `accel_max`, m/s^2 (retiming, as
/// for [`SPEED_CHECK_TOL_MPS`], changes it by parts per million).
pub const ACCEL_CHECK_TOL_MPS2: f64 = 1e-3;

/// How far the arc length a profile gains between two nodes may differ from its speeds
/// integrated over the time between them, metres (plus [`PROFILE_CONSISTENCY_REL_TOL`] of the
/// interval's length): the profile's times are computed from its speeds and arc lengths, so the
/// two agree to rounding; a micrometre per interval keeps a 200-node profile within 0.2 mm.
pub const PROFILE_CONSISTENCY_TOL_M: f64 = 1e-6;

/// Relative part of [`PROFILE_CONSISTENCY_TOL_M`]: rounding of the time sum grows with the
/// numbers involved.
pub const PROFILE_CONSISTENCY_REL_TOL: f64 = 1e-9;

/// A claimed certified separation bound may exceed the recomputed attained distance by at most
/// this, metres: both scans evaluate the same closed-form positions, so beyond rounding a bound
/// above an attained distance is false.
pub const SEPARATION_CLAIM_TOL_M: f64 = 1e-6;

/// How far a plan's stated gap to its lower bound may differ from `(T - bound) / T`
/// recomputed: the planner computes it from the same two numbers, which JSON keeps exactly, so
/// only the rounding of one subtraction and one division remains.
pub const LOWER_BOUND_GAP_TOL: f64 = 1e-12;

/// Most segments of a continuous-curvature path: three turns of three pieces each (clothoid,
/// arc, clothoid) for the CCC words; a CSC word has at most seven.
pub const MAX_CLOTHOID_SEGMENTS: usize = 9;

/// How far a clothoid path's segment may start from where the segment before it ends,
/// metres: the planner starts each segment at the exact integral of the one before
/// ([`crate::fresnel::segment_pose_at`], the function this check calls), so any difference is an
/// edit; a micrometre, as [`START_POSITION_TOL_M`].
pub const SEGMENT_JOIN_TOL_M: f64 = 1e-6;

/// How far a segment's start curvature may differ from the end curvature of the segment before
/// it, 1/m: the planner gives both the same number; 1e-12 1/m is a bank-angle jump far below a
/// nanoradian on the turns of interest.
pub const CURVATURE_JOIN_TOL_PER_M: f64 = 1e-12;

/// Relative tolerance of the curvature and sharpness limits of a clothoid path: the planner's
/// transitions are `kappa / sigma` long, and dividing back rounds by a few ulps.
pub const SHARPNESS_CHECK_REL_TOL: f64 = 1e-9;

/// What [`check_plan`] recomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanCheckReport {
    /// The separation recomputed from the paths and speeds (`None` for a single vehicle).
    pub min_separation: Option<MinSeparation>,
}

/// A failed check.
fn refuse(check: &'static str, vehicle: Option<&str>, field: String, message: String) -> CoreError {
    CoreError::PlanCheck {
        check,
        vehicle: vehicle.map(String::from),
        field,
        message,
    }
}

/// Checks every claim of `plan` that can be recomputed (module docs).
///
/// # Errors
/// [`CoreError::PlanCheck`] naming the first check that fails, the vehicle and the field.
pub fn check_plan(plan: &Plan) -> Result<PlanCheckReport, CoreError> {
    check_problem(plan)?;
    let declared = |vehicle: &str| {
        plan.violations().iter().any(|v| match v {
            Violation::ArrivalWindow { vehicle: id, .. }
            | Violation::NoPath { vehicle: id, .. }
            | Violation::SpeedProfile { vehicle: id, .. } => id == vehicle,
            Violation::NoFormationTime | Violation::NoFormationSpeed { .. } => true,
            _ => false,
        })
    };
    let t = plan.formation_time_s;
    if !(t.is_finite() && t >= 0.0) {
        return Err(refuse(
            "forming time",
            None,
            "formation_time_s".into(),
            format!("{t} is not a finite time >= 0 s"),
        ));
    }
    let profiled = plan.problem.speed_model == SpeedModel::Profile;
    for (k, vp) in plan.vehicles.iter().enumerate() {
        let veh = &plan.problem.vehicles[k];
        let id = Some(vp.id.as_str());
        let field = |f: &str| format!("vehicles[{k}].{f}");
        check_path(plan, k)?;
        let s = vp.speed_mps;
        if !(s.is_finite() && s > 0.0) {
            return Err(refuse(
                "speed",
                id,
                field("speed_mps"),
                format!("{s} m/s is not a speed > 0"),
            ));
        }
        let arrival_s = match (&vp.profile, profiled) {
            (Some(p), true) => {
                check_profile(p, vp.length_m(), &field("profile"), id)?;
                p.arrival_time_s()
            }
            (None, false) => vp.length_m() / s,
            (Some(_), false) => {
                return Err(refuse(
                    "speed model",
                    id,
                    field("profile"),
                    "a profile in a plan of the constant speed model".into(),
                ))
            }
            (None, true) => {
                if declared(&vp.id) {
                    // No profile, as the plan declares: nothing flies this vehicle on time.
                    continue;
                }
                return Err(refuse(
                    "speed model",
                    id,
                    field("profile"),
                    "missing in a plan of the profile speed model".into(),
                ));
            }
        };
        if (arrival_s - t).abs() > ARRIVAL_CHECK_TOL_S {
            return Err(refuse(
                "arrival at T",
                id,
                field(if vp.profile.is_some() {
                    "profile.time_s"
                } else {
                    "speed_mps"
                }),
                format!("the vehicle reaches its slot at {arrival_s} s, not at the forming time formation_time_s = {t} s"),
            ));
        }
        if declared(&vp.id) {
            continue;
        }
        // Limits: only a declared violation may break them.
        let speeds: Vec<f64> = match &vp.profile {
            Some(p) => p.speed_mps.clone(),
            None => vec![s],
        };
        for (j, &v) in speeds.iter().enumerate() {
            if v < veh.v_min_mps - SPEED_CHECK_TOL_MPS || v > veh.v_max_mps + SPEED_CHECK_TOL_MPS {
                let f = if vp.profile.is_some() {
                    field(&format!("profile.speed_mps[{j}]"))
                } else {
                    field("speed_mps")
                };
                return Err(refuse(
                    "speed limits",
                    id,
                    f,
                    format!(
                        "{v} m/s is outside the vehicle's [{}, {}] m/s and the plan declares no \
                         violation for it",
                        veh.v_min_mps, veh.v_max_mps
                    ),
                ));
            }
        }
        if let Some(p) = &vp.profile {
            for j in 1..p.time_s.len() {
                let dt = p.time_s[j] - p.time_s[j - 1];
                let a = (p.speed_mps[j] - p.speed_mps[j - 1]).abs() / dt;
                if a > veh.accel_max_mps2 + ACCEL_CHECK_TOL_MPS2 {
                    return Err(refuse(
                        "acceleration limit",
                        id,
                        field(&format!("profile.speed_mps[{j}]")),
                        format!(
                            "accelerates at {a} m/s^2 between nodes {} and {j}, above accel_max {} m/s^2",
                            j - 1,
                            veh.accel_max_mps2
                        ),
                    ));
                }
            }
        }
    }
    let min_separation = check_separation(plan)?;
    // Last: a bound is checked against a forming time that the paths confirmed.
    check_lower_bound(plan)?;
    Ok(PlanCheckReport { min_separation })
}

/// The lower bound of T and its gap (module docs).
fn check_lower_bound(plan: &Plan) -> Result<(), CoreError> {
    let Some(b) = plan.lower_bound else {
        return Ok(());
    };
    let t = plan.formation_time_s;
    let bad = |field: &str, message: String| {
        Err(refuse(
            "lower bound",
            None,
            format!("lower_bound.{field}"),
            message,
        ))
    };
    if !(b.lower_bound_s.is_finite() && b.lower_bound_s >= 0.0) {
        return bad(
            "lower_bound_s",
            format!("{} s is not a finite time >= 0 s", b.lower_bound_s),
        );
    }
    if plan.success() && b.lower_bound_s > t {
        return bad(
            "lower_bound_s",
            format!(
                "{} s is above the forming time formation_time_s = {t} s of a successful plan",
                b.lower_bound_s
            ),
        );
    }
    // The gap is to a feasible forming time: none in a failed plan.
    let expected = (plan.success() && t > 0.0).then(|| (t - b.lower_bound_s) / t);
    match (b.gap, expected) {
        (None, None) => Ok(()),
        (Some(g), Some(e)) if (g - e).abs() <= LOWER_BOUND_GAP_TOL => Ok(()),
        (g, e) => bad(
            "gap",
            format!(
                "{} where formation_time_s = {t} s (success: {}) gives {}",
                g.map_or("none".into(), |g| g.to_string()),
                plan.success(),
                e.map_or("none".into(), |e| e.to_string())
            ),
        ),
    }
}

/// The problem echo and the verdict's own consistency.
fn check_problem(plan: &Plan) -> Result<(), CoreError> {
    let p = &plan.problem;
    let n = p.vehicles.len();
    if plan.schema_version != PLAN_SCHEMA_VERSION {
        return Err(refuse(
            "schema version",
            None,
            "schema_version".into(),
            format!("{}, expected {PLAN_SCHEMA_VERSION}", plan.schema_version),
        ));
    }
    if n == 0 {
        return Err(refuse(
            "vehicles",
            None,
            "problem.vehicles".into(),
            "[]: a plan needs at least one vehicle".into(),
        ));
    }
    if plan.vehicles.len() != n {
        return Err(refuse(
            "vehicles",
            None,
            "vehicles".into(),
            format!(
                "{} vehicle plans for {n} vehicles in the problem",
                plan.vehicles.len()
            ),
        ));
    }
    if p.radius_bounds_m.len() != n {
        return Err(refuse(
            "radius bounds",
            None,
            "problem.radius_bounds_m".into(),
            format!("{} entries for {n} vehicles", p.radius_bounds_m.len()),
        ));
    }
    let wrap =
        |e: CoreError, vehicle: Option<&str>| refuse("problem", vehicle, "problem".into(), e.to_string());
    CoreError::check_positive("problem.d_min_m", p.d_min_m).map_err(|e| wrap(e, None))?;
    p.wind
        .validated("problem.wind")
        .and_then(|w| {
            crate::limits::check_magnitude("problem.wind", w.speed_mps(), crate::limits::MAX_SPEED_MPS, "m/s")
        })
        .map_err(|e| refuse("wind", None, "problem.wind".into(), e.to_string()))?;
    let reserve = p.speed_reserve_mps;
    if !(reserve.is_finite() && reserve >= 0.0) {
        return Err(refuse(
            "speed reserve",
            None,
            "problem.speed_reserve_mps".into(),
            format!("{reserve} is not a speed >= 0 m/s"),
        ));
    }
    let mut slots = std::collections::HashSet::new();
    for (k, (veh, vp)) in p.vehicles.iter().zip(&plan.vehicles).enumerate() {
        veh.validate(&format!("problem.vehicles[{k}]"))
            .map_err(|e| wrap(e, Some(&veh.id)))?;
        // The echoed radius bounds: a turning radius of the limits, the lower one at least the
        // vehicle's r_min, the upper one at least the lower one.
        let [lower_m, upper_m] = p.radius_bounds_m[k];
        let bounds_field = |j: usize| format!("problem.radius_bounds_m[{k}][{j}]");
        let radius_range = |j: usize, value: f64, low: f64| {
            crate::limits::check_range(bounds_field(j), value, low, crate::limits::MAX_LENGTH_M, "m")
                .map_err(|e| refuse("radius bounds", Some(&veh.id), bounds_field(j), e.to_string()))
        };
        radius_range(0, lower_m, veh.r_min_m.max(crate::limits::MIN_TURN_RADIUS_M))?;
        radius_range(1, upper_m, lower_m)?;
        if vp.id != veh.id {
            return Err(refuse(
                "vehicle ids",
                Some(&vp.id),
                format!("vehicles[{k}].id"),
                format!("{:?} where the problem has {:?}", vp.id, veh.id),
            ));
        }
        if vp.slot >= n || !slots.insert(vp.slot) {
            return Err(refuse(
                "slots",
                Some(&vp.id),
                format!("vehicles[{k}].slot"),
                format!("{} is out of range or taken by another vehicle", vp.slot),
            ));
        }
    }
    if plan.stored_success() != plan.success() {
        return Err(refuse(
            "verdict",
            None,
            "success".into(),
            format!(
                "{} with {} violations listed",
                plan.stored_success(),
                plan.violations().len()
            ),
        ));
    }
    Ok(())
}

/// A pose's numbers, checked finite.
fn finite_pose(pose: Pose, field: &str, vehicle: &str) -> Result<(), CoreError> {
    pose.validated(field)
        .map(|_| ())
        .map_err(|e| refuse("finite numbers", Some(vehicle), field.into(), e.to_string()))
}

/// Vehicle `k`'s path: finite, from its start to its slot, radius within its bounds.
fn check_path(plan: &Plan, k: usize) -> Result<(), CoreError> {
    let vp = &plan.vehicles[k];
    let veh = &plan.problem.vehicles[k];
    let id = vp.id.as_str();
    // The Dubins path itself, the base of an elongated one (whose extension is checked
    // below; its fields are under `path.base`), or a clothoid path.
    let prefix = match &vp.path {
        PlannedPath::ElongatedDubins(e) => {
            check_extension(e, veh.r_min_m, k, id, plan.problem.speed_model)?;
            "path.base"
        }
        _ => "path",
    };
    let field = |f: &str| format!("vehicles[{k}].{}", f.replacen("path", prefix, 1));
    // The end is the path flown's, extension included.
    let flown_field = format!("vehicles[{k}].path");
    let family = plan.problem.path_family;
    let clothoid = matches!(vp.path, PlannedPath::Clothoid(_));
    if clothoid == family.is_dubins() {
        return Err(refuse(
            "path family",
            Some(id),
            format!("vehicles[{k}].path.family"),
            format!(
                "{}: the plan is made with the {} family (problem.path_family)",
                vp.path.family_name(),
                family.name()
            ),
        ));
    }
    let path_start = vp.path.start();
    finite_pose(path_start, &field("path.start"), id)?;
    finite_pose(vp.slot_pose, &field("slot_pose"), id)?;
    match &vp.path {
        PlannedPath::Clothoid(c) => {
            let sigma_max = family.sharpness_per_m2(veh).unwrap_or(f64::NAN);
            check_clothoid(c, sigma_max, k, id)?;
        }
        PlannedPath::Dubins(d) | PlannedPath::ElongatedDubins(ElongatedPath { base: d, .. }) => {
            for (j, &l) in d.segment_lengths_m.iter().enumerate() {
                if !(l.is_finite() && (0.0..=crate::limits::MAX_LENGTH_M).contains(&l)) {
                    return Err(refuse(
                        "path segments",
                        Some(id),
                        field(&format!("path.segment_lengths_m[{j}]")),
                        format!("{l} is not a length in [0, {}] m", crate::limits::MAX_LENGTH_M),
                    ));
                }
            }
        }
    }
    let [r_min, rho_max] = plan.problem.radius_bounds_m[k];
    let r = vp.path.radius_m();
    if !(r.is_finite() && r >= veh.r_min_m && r >= r_min) {
        return Err(refuse(
            "turning radius",
            Some(id),
            field("path.radius_m"),
            format!("{r} m is below the vehicle's r_min {} m", veh.r_min_m.max(r_min)),
        ));
    }
    if r > rho_max * (1.0 + 1e-12) {
        return Err(refuse(
            "turning radius",
            Some(id),
            field("path.radius_m"),
            format!("{r} m is above the radius bound {rho_max} m"),
        ));
    }
    let name = crate::plan::DecisionVariable::radius_name(id);
    if let Some(x) = plan.decision_variable(&name) {
        if x != r {
            return Err(refuse(
                "decision variables",
                Some(id),
                format!("decision_variables[{name}]"),
                format!("{x} m, but the path's radius is {r} m"),
            ));
        }
    }
    let start = veh.start;
    let off_m = path_start.distance_to(&start);
    if off_m > START_POSITION_TOL_M {
        let (fx, value) = if (path_start.x - start.x).abs() >= (path_start.y - start.y).abs() {
            ("path.start.x", path_start.x)
        } else {
            ("path.start.y", path_start.y)
        };
        return Err(refuse(
            "path start",
            Some(id),
            field(fx),
            format!(
                "{value}: the path starts {off_m:.3} m from the vehicle's start ({}, {})",
                start.x, start.y
            ),
        ));
    }
    let dh = crate::angle::signed_difference(path_start.heading, start.heading).abs();
    if dh > START_HEADING_TOL_RAD {
        return Err(refuse(
            "path start",
            Some(id),
            field("path.start.heading"),
            format!(
                "{} rad differs from the vehicle's start heading {} rad",
                path_start.heading, start.heading
            ),
        ));
    }
    let end = vp.path.end();
    // In a wind-aware plan the path is in the air frame: it ends on the slot's air-frame
    // target G - W T, and the ground track on the slot at T (docs/model.md (23)).
    let wind = plan.wind();
    let slot = wind.air_target(vp.slot_pose, plan.formation_time_s);
    let miss_m = end.distance_to(&slot);
    if miss_m.is_nan() || miss_m > END_POSITION_TOL_M {
        let target = if wind.is_calm() {
            String::new()
        } else {
            format!(
                " (the air-frame target ({:.3}, {:.3}) of the slot in the plan's wind at T)",
                slot.x, slot.y
            )
        };
        return Err(refuse(
            "path end",
            Some(id),
            flown_field.clone(),
            format!(
                "ends at ({:.3}, {:.3}), {miss_m:.3} m from its slot pose ({}, {}){target}",
                end.x, end.y, vp.slot_pose.x, vp.slot_pose.y
            ),
        ));
    }
    let dh = crate::angle::signed_difference(end.heading, slot.heading).abs();
    if dh.is_nan() || dh > END_HEADING_TOL_RAD {
        return Err(refuse(
            "path end",
            Some(id),
            flown_field,
            format!(
                "ends with heading {} rad, the slot's is {} rad",
                end.heading, slot.heading
            ),
        ));
    }
    Ok(())
}

/// A clothoid path's own claims, recomputed without its planner (module docs): at most
/// [`MAX_CLOTHOID_SEGMENTS`] segments of finite lengths; the first starting at the path's start
/// with zero curvature, each next one where the previous one ends by its exact integral
/// ([`crate::fresnel`], [`SEGMENT_JOIN_TOL_M`], [`START_HEADING_TOL_RAD`]) with the curvature
/// it ends with ([`CURVATURE_JOIN_TOL_PER_M`]), the last ending with zero curvature; every
/// curvature at most `1 / radius_m` and every sharpness at most the path's
/// `sharpness_max_per_m2`, itself at most the family's `sigma_max` for the vehicle
/// (`sigma_max_per_m2`, [`SHARPNESS_CHECK_REL_TOL`]).
fn check_clothoid(c: &CcPath, sigma_max_per_m2: f64, k: usize, id: &str) -> Result<(), CoreError> {
    let field = |f: &str| format!("vehicles[{k}].path.{f}");
    let bad =
        |check: &'static str, f: String, message: String| Err(refuse(check, Some(id), field(&f), message));
    let sigma = c.sharpness_max_per_m2;
    if !(sigma.is_finite() && sigma > 0.0 && sigma <= sigma_max_per_m2 * (1.0 + SHARPNESS_CHECK_REL_TOL)) {
        return bad(
            "path sharpness",
            "sharpness_max_per_m2".into(),
            format!(
                "{sigma} 1/m^2 is not a sharpness in (0, {sigma_max_per_m2}] 1/m^2, the roll-rate \
                 limit of the plan's family at the vehicle's v_max"
            ),
        );
    }
    if c.segments.len() > MAX_CLOTHOID_SEGMENTS {
        return bad(
            "path segments",
            "segments".into(),
            format!(
                "{} segments, a continuous-curvature path has at most {MAX_CLOTHOID_SEGMENTS}",
                c.segments.len()
            ),
        );
    }
    let kappa_max = 1.0 / c.radius_m;
    let mut expected = c.start;
    let mut curvature = 0.0;
    for (j, seg) in c.segments.iter().enumerate() {
        let sf = |f: &str| format!("segments[{j}].{f}");
        finite_pose(seg.start, &field(&sf("start")), id)?;
        let l = seg.length_m;
        if !(l.is_finite() && (0.0..=crate::limits::MAX_LENGTH_M).contains(&l)) {
            return bad(
                "path segments",
                sf("length_m"),
                format!("{l} is not a length in [0, {}] m", crate::limits::MAX_LENGTH_M),
            );
        }
        for (name, kappa) in [
            ("curvature_start", seg.curvature_start),
            ("curvature_end", seg.curvature_end),
        ] {
            if !(kappa.is_finite() && kappa.abs() <= kappa_max * (1.0 + SHARPNESS_CHECK_REL_TOL)) {
                return bad(
                    "path curvature",
                    sf(name),
                    format!("{kappa} 1/m is beyond the largest curvature 1 / radius_m = {kappa_max} 1/m"),
                );
            }
        }
        let off_m = seg.start.distance_to(&expected);
        let dh = crate::angle::signed_difference(seg.start.heading, expected.heading).abs();
        if !(off_m <= SEGMENT_JOIN_TOL_M && dh <= START_HEADING_TOL_RAD) {
            return bad(
                "path continuity",
                sf("start"),
                format!(
                    "({}, {}, {} rad) is {off_m:.3e} m and {dh:.3e} rad from where the path \
                     before it ends ({}, {}, {} rad)",
                    seg.start.x, seg.start.y, seg.start.heading, expected.x, expected.y, expected.heading
                ),
            );
        }
        if (seg.curvature_start - curvature).abs() > CURVATURE_JOIN_TOL_PER_M {
            return bad(
                "continuous curvature",
                sf("curvature_start"),
                format!(
                    "{} 1/m, but the curvature before it is {curvature} 1/m: the bank angle would jump",
                    seg.curvature_start
                ),
            );
        }
        let dk = (seg.curvature_end - seg.curvature_start).abs();
        if dk > sigma * l * (1.0 + SHARPNESS_CHECK_REL_TOL) {
            return bad(
                "path sharpness",
                sf("curvature_end"),
                format!(
                    "changes the curvature by {dk} 1/m over {l} m, faster than the path's \
                     sharpness_max_per_m2 {sigma} 1/m^2"
                ),
            );
        }
        expected = crate::fresnel::segment_pose_at(seg, l);
        curvature = seg.curvature_end;
    }
    if curvature.abs() > CURVATURE_JOIN_TOL_PER_M {
        let j = c.segments.len().saturating_sub(1);
        return bad(
            "continuous curvature",
            format!("segments[{j}].curvature_end"),
            format!("{curvature} 1/m: a path ends on its slot with zero curvature (wings level)"),
        );
    }
    Ok(())
}

/// An elongated path's extension (crate::elongation): finite, arcs of at least the vehicle's
/// `r_min`, a turn in `[0, pi / 2]`, legs of at least 0, a side of +1 or -1, a trombone that
/// fits on its base's straight, and under the constant speed model only (the speed profiles
/// are made for Dubins paths).
fn check_extension(
    e: &ElongatedPath,
    r_min_m: f64,
    k: usize,
    id: &str,
    speed_model: SpeedModel,
) -> Result<(), CoreError> {
    let field = |f: &str| format!("vehicles[{k}].path.extension.{f}");
    let bad = |f: &str, message: String| Err(refuse("path extension", Some(id), field(f), message));
    let Some(x) = e.extension else {
        return bad("kind", "missing: an elongated path has an extension".into());
    };
    if speed_model != SpeedModel::Constant {
        return bad(
            "kind",
            "elongated paths are flown under the constant speed model only".into(),
        );
    }
    let (radius_m, side) = match x {
        Extension::Trombone { radius_m, side, .. } | Extension::Loiter { radius_m, side } => (radius_m, side),
    };
    if !(radius_m.is_finite() && radius_m >= r_min_m && radius_m <= crate::limits::MAX_LENGTH_M) {
        return bad(
            "radius_m",
            format!(
                "{radius_m} m is not a radius in [r_min {r_min_m}, {}] m",
                crate::limits::MAX_LENGTH_M
            ),
        );
    }
    if side != 1.0 && side != -1.0 {
        return bad("side", format!("{side} is neither 1 (left) nor -1 (right)"));
    }
    if let Extension::Trombone { turn_rad, leg_m, .. } = x {
        if !(turn_rad.is_finite() && (0.0..=std::f64::consts::FRAC_PI_2).contains(&turn_rad)) {
            return bad("turn_rad", format!("{turn_rad} rad is not in [0, pi / 2]"));
        }
        if !(leg_m.is_finite() && (0.0..=crate::limits::MAX_LENGTH_M).contains(&leg_m)) {
            return bad(
                "leg_m",
                format!(
                    "{leg_m} m is not a length in [0, {}] m",
                    crate::limits::MAX_LENGTH_M
                ),
            );
        }
        if !x.fits_on(&e.base) {
            return bad(
                "turn_rad",
                "the trombone spans more than its base path's straight (or the base has none)".into(),
            );
        }
    }
    Ok(())
}

/// A profile's arrays: equal lengths, finite, from the start to the end of the path, times
/// increasing, arc length gained equal to the speed integrated.
fn check_profile(p: &SpeedProfile, length_m: f64, field: &str, id: Option<&str>) -> Result<(), CoreError> {
    let n = p.s_m.len();
    for (name, len) in [("speed_mps", p.speed_mps.len()), ("time_s", p.time_s.len())] {
        if len != n {
            return Err(refuse(
                "profile arrays",
                id,
                format!("{field}.{name}"),
                format!("{len} entries where s_m has {n}"),
            ));
        }
    }
    if n < 2 {
        return Err(refuse(
            "profile arrays",
            id,
            format!("{field}.s_m"),
            format!("{n} nodes, a profile needs at least 2"),
        ));
    }
    for (name, values) in [
        ("s_m", &p.s_m),
        ("speed_mps", &p.speed_mps),
        ("time_s", &p.time_s),
    ] {
        if let Some(j) = values.iter().position(|v| !v.is_finite()) {
            return Err(refuse(
                "finite numbers",
                id,
                format!("{field}.{name}[{j}]"),
                format!("{} is not a finite number", values[j]),
            ));
        }
    }
    if let Some(j) = p.speed_mps.iter().position(|&v| v <= 0.0) {
        return Err(refuse(
            "profile speeds",
            id,
            format!("{field}.speed_mps[{j}]"),
            format!("{} m/s is not a speed > 0", p.speed_mps[j]),
        ));
    }
    if p.s_m[0] != 0.0 || p.time_s[0] != 0.0 {
        return Err(refuse(
            "profile ends",
            id,
            format!("{field}.{}", if p.s_m[0] != 0.0 { "s_m[0]" } else { "time_s[0]" }),
            "a profile starts at arc length 0 at time 0".into(),
        ));
    }
    if (p.s_m[n - 1] - length_m).abs() > END_POSITION_TOL_M {
        return Err(refuse(
            "profile ends",
            id,
            format!("{field}.s_m[{}]", n - 1),
            format!("{} m, but the path is {length_m} m long", p.s_m[n - 1]),
        ));
    }
    for j in 1..n {
        if p.time_s[j] <= p.time_s[j - 1] {
            return Err(refuse(
                "profile times",
                id,
                format!("{field}.time_s[{j}]"),
                format!("{} s does not follow {} s", p.time_s[j], p.time_s[j - 1]),
            ));
        }
        let ds = p.s_m[j] - p.s_m[j - 1];
        if ds < 0.0 {
            return Err(refuse(
                "profile arc lengths",
                id,
                format!("{field}.s_m[{j}]"),
                format!("{} m is behind {} m", p.s_m[j], p.s_m[j - 1]),
            ));
        }
        let flown = 0.5 * (p.speed_mps[j] + p.speed_mps[j - 1]) * (p.time_s[j] - p.time_s[j - 1]);
        let tol = PROFILE_CONSISTENCY_TOL_M + PROFILE_CONSISTENCY_REL_TOL * p.s_m[j].abs();
        if (flown - ds).abs() > tol {
            return Err(refuse(
                "profile consistency",
                id,
                format!("{field}.time_s[{j}]"),
                format!(
                    "between nodes {} and {j} the speeds cover {flown} m in {} s, the arc \
                     lengths say {ds} m",
                    j - 1,
                    p.time_s[j] - p.time_s[j - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// The separation recomputed from the paths and speeds, against the plan's claims.
fn check_separation(plan: &Plan) -> Result<Option<MinSeparation>, CoreError> {
    let n = plan.vehicles.len();
    let t = plan.formation_time_s;
    let recomputed = if plan.vehicles.iter().all(|v| v.profile.is_some()) {
        let tracks: Vec<ProfileTrack<'_>> = plan
            .vehicles
            .iter()
            .zip(&plan.problem.vehicles)
            .filter_map(|(vp, veh)| {
                vp.profile.as_ref().map(|profile| ProfileTrack {
                    path: &vp.path,
                    profile,
                    accel_max_mps2: veh.accel_max_mps2,
                })
            })
            .collect();
        profile_tracks_separation(&tracks, t)
    } else if plan.vehicles.iter().all(|v| v.profile.is_none()) {
        let dubins: Option<Vec<_>> = plan.vehicles.iter().map(|v| v.path.as_dubins()).collect();
        match dubins {
            Some(paths) => {
                let tracks: Vec<PreparedTrack> = plan
                    .vehicles
                    .iter()
                    .zip(paths)
                    .map(|(vp, path)| PreparedTrack::new(path, vp.speed_mps))
                    .collect();
                min_separation(&tracks, t)
            }
            None => {
                // Elongated (constant speed only, checked above) or clothoid paths: the tracks
                // the planner scans for them, so that the recomputed separation is the
                // planner's.
                let tracks: Vec<SegmentTrack> = plan
                    .vehicles
                    .iter()
                    .map(|vp| SegmentTrack::new(&vp.path, vp.speed_mps))
                    .collect();
                min_separation(&tracks, t)
            }
        }
    } else {
        // Some vehicles without a profile (declared violations): no flyable separation.
        return Ok(None);
    };
    match (plan.min_separation, recomputed) {
        (None, Some(_)) => {
            return Err(refuse(
                "separation",
                None,
                "min_separation".into(),
                format!("missing for {n} vehicles"),
            ))
        }
        (Some(claim), Some(truth)) => {
            if claim.pair.iter().any(|&k| k >= n) || claim.pair[0] == claim.pair[1] {
                return Err(refuse(
                    "separation",
                    None,
                    "min_separation.pair".into(),
                    format!("{:?} is not a pair of the plan's {n} vehicles", claim.pair),
                ));
            }
            if claim.lower_bound_m.is_nan() || claim.lower_bound_m > truth.distance_m + SEPARATION_CLAIM_TOL_M
            {
                return Err(refuse(
                    "separation",
                    None,
                    "min_separation.lower_bound_m".into(),
                    format!(
                        "claims at least {} m, but {} and {} come within {} m at t = {:.3} s",
                        claim.lower_bound_m,
                        plan.vehicles[truth.pair[0]].id,
                        plan.vehicles[truth.pair[1]].id,
                        truth.distance_m,
                        truth.time_s
                    ),
                ));
            }
            let declared = plan
                .violations()
                .iter()
                .any(|v| matches!(v, Violation::Separation { .. }));
            if !declared && (truth.lower_bound_m.is_nan() || truth.lower_bound_m < plan.problem.d_min_m) {
                return Err(refuse(
                    "separation",
                    None,
                    "min_separation".into(),
                    format!(
                        "{} and {} come within {:.3} m (proven at least {:.3} m) at t = {:.3} s, \
                         below d_min {} m, and the plan declares no separation violation",
                        plan.vehicles[truth.pair[0]].id,
                        plan.vehicles[truth.pair[1]].id,
                        truth.distance_m,
                        truth.lower_bound_m,
                        truth.time_s,
                        plan.problem.d_min_m
                    ),
                ));
            }
        }
        _ => {}
    }
    Ok(recomputed)
}
