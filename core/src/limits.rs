//! Physical and size limits of the inputs: every number the planner takes is refused beyond
//! these, with an error naming the field, the value and the limit, before anything is planned
//! or allocated. Each limit says why it has its value; docs/formations.md lists them all.
//!
//! The planner works in a flat local frame (x east, y north, metres; docs/model.md,
//! conventions) and on fixed-wing aircraft of a known envelope; the limits are the edges of
//! that model, not tuning knobs. They are far from any real case (the paper's cases fly within
//! 2 km, at 15-20 m/s, with 150 m radii), and close enough that the largest accepted problem
//! plans in bounded time and memory.

use crate::error::{compact_number, CoreError};

/// Largest distance of any position from the frame's origin, metres (start poses, formation
/// centres and reference points, placement boxes, loiter centres): 100 km. The planner's frame
/// is flat; 100 km from its origin the Earth's surface lies 785 m below the tangent plane
/// (`d^2 / 2R`), more than the flight altitudes of the vehicles it plans for, so beyond that
/// the planar model means nothing. It also bounds every path length, hence the forming time.
pub const MAX_POSITION_M: f64 = 1e5;

/// Largest length, metres (turning radii, `rho_max_m`, `d_min_m`, formation radii and
/// spacings, tolerances): 100 km, for the reason of [`MAX_POSITION_M`]: a length cannot exceed
/// the flat frame it lives in.
pub const MAX_LENGTH_M: f64 = 1e5;

/// Smallest turning radius, metres: 1 m. No fixed-wing aircraft turns tighter (a bank limit
/// near 90 degrees gives radii of micrometres, `docs/model.md (2)`), and below it the Dubins
/// arcs of a 100 km frame are shorter than the rounding of their end points warrants.
pub const MIN_TURN_RADIUS_M: f64 = 1.0;

/// Lowest speed limit, m/s: 1 m/s. A fixed-wing aircraft stalls long before (the paper's fly
/// 15 m/s at the least); the bound keeps the forming time `l / v` of the longest path in
/// [`MAX_POSITION_M`] below [`MAX_TIME_S`].
pub const MIN_SPEED_MPS: f64 = 1.0;

/// Highest speed limit, m/s: 340 m/s, the speed of sound at sea level. The model's aircraft
/// are subsonic fixed-wing UAVs (the paper's fly at 20 m/s); numbers above this are typing
/// errors, and `v_max_mps = 1e308` would make every turning radius of `docs/model.md (2)`
/// infinite.
pub const MAX_SPEED_MPS: f64 = 340.0;

/// Largest longitudinal acceleration limit, m/s^2: 100 m/s^2 (about 10 g), above what any
/// fixed-wing airframe sustains along its path.
pub const MAX_ACCEL_MPS2: f64 = 100.0;

/// Smallest longitudinal acceleration limit, m/s^2: 0.001 m/s^2. Below it a speed change of
/// the speed range takes days, which the speed-profile model of `docs/model.md` cannot
/// resolve in a forming time of at most [`MAX_TIME_S`].
pub const MIN_ACCEL_MPS2: f64 = 1e-3;

/// Largest magnitude of a heading or angle as written, degrees: 3600 (ten turns either way).
/// Every heading is meant within one turn; far beyond, the number is a typing error, and from
/// about 1e17 degrees an `f64` cannot even hold the fraction of a turn.
pub const MAX_ANGLE_DEG: f64 = 3600.0;

/// Longest time, seconds (forming times, thresholds, hold times): 1e6 s, about 11.6 days.
/// The longest path of the frame (a few times [`MAX_POSITION_M`] plus its turns) flown at
/// [`MIN_SPEED_MPS`] stays below it; anything longer is not a re-forming manoeuvre.
pub const MAX_TIME_S: f64 = 1e6;

/// Most vehicles in one problem: 10,000. The planner is built for swarms of up to 1,000
/// vehicles; ten times that leaves room while bounding what is allocated per vehicle and per
/// pair (an optimal slot assignment holds an `n x n` cost matrix: 800 MB at 10,000).
pub const MAX_VEHICLES: usize = 10_000;

/// Largest number of objective evaluations of a budget: 10 million, 3,300 times the
/// planner's default (`planner::DEFAULT_BUDGET`, 3,030 evaluations of a 30-particle swarm):
/// hours of planning for ten vehicles, a bound on a run rather than a target.
pub const MAX_EVALUATIONS: usize = 10_000_000;

/// Largest number of iterations of a budget: 100,000, a thousand times the default 100.
pub const MAX_ITERATIONS: usize = 100_000;

/// Largest swarm or population of an optimiser: 10,000 particles. Each holds a few vectors of
/// one value per decision variable (about a thousand for a 1,000-vehicle swarm), so 10,000
/// particles are a few hundred megabytes; `particles = 100000000` would be terabytes.
pub const MAX_PARTICLES: usize = 10_000;

/// Largest length of an identifier (vehicle ids), bytes: 256. Ids name files and appear in
/// every table; longer ones are not names.
pub const MAX_ID_LEN: usize = 256;

/// Checks that `value` is finite and within `[-limit, limit]`.
///
/// # Errors
/// [`CoreError::NotFinite`], or [`CoreError::InvalidParameter`] naming `field`, the value and
/// the limit.
pub fn check_magnitude(
    field: impl Into<String>,
    value: f64,
    limit: f64,
    unit: &str,
) -> Result<f64, CoreError> {
    let field = field.into();
    CoreError::check_finite(field.clone(), value)?;
    if value.abs() > limit {
        return Err(CoreError::invalid(
            field,
            compact_number(value),
            format!("is beyond the limit of +-{} {unit}", compact_number(limit)),
        ));
    }
    Ok(value)
}

/// Checks that `value` is finite and within `[lower, upper]` (a bound of `0` excludes zero:
/// the value must then be `> 0`).
///
/// # Errors
/// [`CoreError::NotFinite`], or [`CoreError::InvalidParameter`] naming `field`, the value and
/// the allowed range.
pub fn check_range(
    field: impl Into<String>,
    value: f64,
    lower: f64,
    upper: f64,
    unit: &str,
) -> Result<f64, CoreError> {
    let field = field.into();
    CoreError::check_finite(field.clone(), value)?;
    let above_lower = if lower == 0.0 { value > 0.0 } else { value >= lower };
    if !above_lower || value > upper {
        let low = if lower == 0.0 {
            "(0".to_string()
        } else {
            format!("[{}", compact_number(lower))
        };
        return Err(CoreError::invalid(
            field,
            compact_number(value),
            format!(
                "is outside the allowed range {low}, {}] {unit}",
                compact_number(upper)
            ),
        ));
    }
    Ok(value)
}

/// Checks a position: finite and within [`MAX_POSITION_M`] of the origin.
///
/// # Errors
/// As [`check_magnitude`].
pub fn check_position(field: impl Into<String>, value: f64) -> Result<f64, CoreError> {
    check_magnitude(field, value, MAX_POSITION_M, "m")
}

/// Checks a length: finite, `> 0` and at most [`MAX_LENGTH_M`].
///
/// # Errors
/// As [`check_range`].
pub fn check_length(field: impl Into<String>, value: f64) -> Result<f64, CoreError> {
    check_range(field, value, 0.0, MAX_LENGTH_M, "m")
}

/// Checks a length that may be zero: finite, `>= 0` and at most [`MAX_LENGTH_M`].
///
/// # Errors
/// As [`check_range`].
pub fn check_length_or_zero(field: impl Into<String>, value: f64) -> Result<f64, CoreError> {
    let field = field.into();
    if value == 0.0 {
        return Ok(0.0);
    }
    check_range(field, value, 0.0, MAX_LENGTH_M, "m")
}

/// Checks a time: finite, `> 0` and at most [`MAX_TIME_S`].
///
/// # Errors
/// As [`check_range`].
pub fn check_time(field: impl Into<String>, value: f64) -> Result<f64, CoreError> {
    check_range(field, value, 0.0, MAX_TIME_S, "s")
}

/// Checks a count: within `[lower, upper]`.
///
/// # Errors
/// [`CoreError::InvalidParameter`] naming `field`, the value and the allowed range.
pub fn check_count(
    field: impl Into<String>,
    value: usize,
    lower: usize,
    upper: usize,
) -> Result<usize, CoreError> {
    if value < lower || value > upper {
        return Err(CoreError::invalid(
            field,
            value,
            format!("is outside the allowed range [{lower}, {upper}]"),
        ));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_value_and_the_limit() {
        let e = check_position("vehicles[0].x", -1e9).unwrap_err().to_string();
        assert_eq!(e, "vehicles[0].x: -1e9 is beyond the limit of +-100000 m");
        let e = check_length("r_min", 1e300).unwrap_err().to_string();
        assert_eq!(e, "r_min: 1e300 is outside the allowed range (0, 100000] m");
        let e = check_length("r_min", 0.0).unwrap_err().to_string();
        assert_eq!(e, "r_min: 0 is outside the allowed range (0, 100000] m");
        let e = check_range("v", 0.5, MIN_SPEED_MPS, MAX_SPEED_MPS, "m/s").unwrap_err();
        assert_eq!(e.to_string(), "v: 0.5 is outside the allowed range [1, 340] m/s");
        let e = check_count("particles", 0, 1, MAX_PARTICLES).unwrap_err();
        assert_eq!(
            e.to_string(),
            "particles: 0 is outside the allowed range [1, 10000]"
        );
        assert!(matches!(
            check_time("t", f64::NAN),
            Err(CoreError::NotFinite { .. })
        ));
    }

    #[test]
    fn values_on_the_limits_pass() {
        assert_eq!(check_position("x", MAX_POSITION_M).unwrap(), MAX_POSITION_M);
        assert_eq!(check_position("x", -MAX_POSITION_M).unwrap(), -MAX_POSITION_M);
        assert_eq!(check_length("l", MAX_LENGTH_M).unwrap(), MAX_LENGTH_M);
        assert_eq!(check_length_or_zero("l", 0.0).unwrap(), 0.0);
        assert!(check_length_or_zero("l", -1.0).is_err());
        assert_eq!(
            check_count("n", MAX_VEHICLES, 1, MAX_VEHICLES).unwrap(),
            MAX_VEHICLES
        );
        assert!(check_count("n", MAX_VEHICLES + 1, 1, MAX_VEHICLES).is_err());
    }
}
