//! The path families the planner plans with (scenario key `[planner] path`), the one seam
//! between the objective, separation, arrival windows, speed profiles, the plan and its check
//! on one side and the steering families on the other (docs/paths.md).
//!
//! - [`PathFamily::Dubins`] (the default): the paper's paths, arcs of radius `rho` and
//!   straights, [`crate::dubins`].
//! - [`PathFamily::Clothoid`]: continuous-curvature paths (CC-Steer, [`crate::cc_steer`]):
//!   every arc starts and ends with a clothoid whose sharpness is at most
//!   `sigma_max = g phi_dot_max / v_max^3` (docs/model.md (20)) for the family's roll-rate limit
//!   at the vehicle's `v_max`. The sharpness of a coordinated turn at a slower speed needs a
//!   smaller roll rate (`phi_dot = sigma v^3 / (g (1 + tan^2 phi))`), so a path planned at
//!   `v_max` stays within the limit at every planned speed.
//!
//! Both families take the same decision variables (one turning radius per vehicle) and the same
//! word set; a planned path is a [`PlannedPath`] of the family's variant.

use crate::cc_steer::{sharpness_from_roll_rate, CcSteer, MAX_TRANSITION_DEFLECTION_RAD};
use crate::dubins::{self, WordSet};
use crate::error::{compact_number, CoreError};
use crate::plan::PlannedPath;
use crate::pose::Pose;
use crate::steering::Steering;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

/// Default roll-rate limit of the clothoid family, degrees per second: a deliberately slow
/// figure for a small fixed-wing UAV (which rolls at tens of degrees per second), so that the
/// plans stay flyable with margin. At 10 deg/s the 15.3 deg bank of a 150 m turn at 20 m/s is
/// reached in 1.5 s, along a clothoid of about 31 m.
pub const DEFAULT_ROLL_RATE_DEG_S: f64 = 10.0;

/// Largest roll-rate limit accepted, degrees per second: aerobatic aircraft roll at a few
/// hundred degrees per second; beyond 1000 deg/s the clothoids are shorter than a millimetre
/// and the family is Dubins to rounding.
pub const MAX_ROLL_RATE_DEG_S: f64 = 1000.0;

/// The path family of a plan. Serialised as `{"family": "dubins"}` or
/// `{"family": "clothoid", "roll_rate_deg_s": 10.0}`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "family", rename_all = "snake_case", deny_unknown_fields)]
pub enum PathFamily {
    /// Dubins paths (arcs and straights): the paper's model.
    #[default]
    Dubins,
    /// Continuous-curvature paths whose transitions keep within a roll-rate limit.
    Clothoid {
        /// The roll-rate limit, degrees per second.
        roll_rate_deg_s: f64,
    },
}

impl PathFamily {
    /// The clothoid family with the default roll-rate limit [`DEFAULT_ROLL_RATE_DEG_S`].
    pub const CLOTHOID: PathFamily = PathFamily::Clothoid {
        roll_rate_deg_s: DEFAULT_ROLL_RATE_DEG_S,
    };

    /// Whether this is the Dubins family (the default, left out of files).
    pub fn is_dubins(&self) -> bool {
        matches!(self, PathFamily::Dubins)
    }

    /// The family's name as the scenario key `path` spells it.
    pub fn name(&self) -> &'static str {
        match self {
            PathFamily::Dubins => "dubins",
            PathFamily::Clothoid { .. } => "clothoid",
        }
    }

    /// The roll-rate limit of the clothoid family, degrees per second (`None` for Dubins).
    pub fn roll_rate_deg_s(&self) -> Option<f64> {
        match *self {
            PathFamily::Dubins => None,
            PathFamily::Clothoid { roll_rate_deg_s } => Some(roll_rate_deg_s),
        }
    }

    /// The largest sharpness of `vehicle`'s transitions, 1/m^2: the roll-rate limit at its
    /// `v_max` (module docs). `None` for Dubins and for a vehicle or roll rate that does not
    /// validate.
    pub fn sharpness_per_m2(&self, vehicle: &Vehicle) -> Option<f64> {
        let rate = self.roll_rate_deg_s()?;
        sharpness_from_roll_rate(rate.to_radians(), vehicle.v_max_mps).ok()
    }

    /// Checks the family against the vehicles: a roll rate in `(0, MAX_ROLL_RATE_DEG_S]`, and
    /// for each vehicle transitions that turn by at most pi at its `r_min` (at larger radii they
    /// turn less), and no fixed speed (`v_min = v_max`) under the constant speed model: such
    /// vehicles fly Dubins paths elongated to an exact length ([`crate::elongation`]), which
    /// have no clothoid variant.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] naming `roll_rate_deg_s` or `path` and the value.
    pub fn validate(&self, vehicles: &[Vehicle], constant_speed: bool) -> Result<(), CoreError> {
        let Some(rate) = self.roll_rate_deg_s() else {
            return Ok(());
        };
        crate::limits::check_range("roll_rate_deg_s", rate, 0.0, MAX_ROLL_RATE_DEG_S, "deg/s")?;
        for (i, v) in vehicles.iter().enumerate() {
            let sigma = sharpness_from_roll_rate(rate.to_radians(), v.v_max_mps)?;
            let deflection = 1.0 / (v.r_min_m * v.r_min_m * sigma);
            if deflection.is_nan() || deflection > MAX_TRANSITION_DEFLECTION_RAD {
                return Err(CoreError::invalid(
                    "roll_rate_deg_s",
                    rate,
                    format!(
                        "is too slow for vehicles[{i}] (r_min {} m at v_max {} m/s): the \
                         transitions of one turn would turn {} rad, more than pi",
                        compact_number(v.r_min_m),
                        compact_number(v.v_max_mps),
                        compact_number(deflection)
                    ),
                ));
            }
            if constant_speed && v.v_min_mps == v.v_max_mps {
                return Err(CoreError::invalid(
                    "path",
                    "clothoid",
                    format!(
                        "has no elongated paths, and vehicles[{i}] flies at a fixed speed \
                         (v_min = v_max = {} m/s) under the constant speed model: plan it with \
                         path = \"dubins\", or give it a speed range",
                        compact_number(v.v_max_mps)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The shortest path of the family from `from` to `to` with turning radius `radius_m` over
    /// `words`, for `vehicle` (whose `v_max` sets the clothoids' sharpness).
    ///
    /// # Errors
    /// [`CoreError`] when a pose or the radius is not finite, or no word of `words` joins the
    /// poses ([`dubins::shortest_in`], [`CcSteer`]).
    #[inline]
    pub fn shortest_in(
        &self,
        vehicle: &Vehicle,
        from: Pose,
        to: Pose,
        radius_m: f64,
        words: WordSet,
    ) -> Result<PlannedPath, CoreError> {
        match *self {
            PathFamily::Dubins => dubins::shortest_in(from, to, radius_m, words).map(PlannedPath::Dubins),
            PathFamily::Clothoid { roll_rate_deg_s } => {
                let sigma = sharpness_from_roll_rate(roll_rate_deg_s.to_radians(), vehicle.v_max_mps)?;
                let family = CcSteer {
                    sharpness_max_per_m2: sigma,
                    words,
                };
                family.steer(from, to, radius_m).map(PlannedPath::Clothoid)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vehicle() -> Vehicle {
        Vehicle::new("a", Pose::new(0.0, 0.0, 0.0), 15.0, 20.0, 150.0)
    }

    #[test]
    fn sharpness_is_the_roll_rate_at_v_max() {
        let s = PathFamily::CLOTHOID.sharpness_per_m2(&vehicle()).unwrap();
        assert_eq!(s, sharpness_from_roll_rate(10f64.to_radians(), 20.0).unwrap());
        assert_eq!(PathFamily::Dubins.sharpness_per_m2(&vehicle()), None);
    }

    #[test]
    fn bad_families_name_the_field() {
        for rate in [0.0, -1.0, f64::NAN, 2000.0] {
            let e = PathFamily::Clothoid {
                roll_rate_deg_s: rate,
            }
            .validate(&[vehicle()], true)
            .unwrap_err()
            .to_string();
            assert!(e.contains("roll_rate_deg_s"), "{e}");
        }
        // So slow that the transitions of a turn at r_min would turn more than pi.
        let e = PathFamily::Clothoid { roll_rate_deg_s: 0.1 }
            .validate(&[vehicle()], true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("more than pi") && e.contains("vehicles[0]"), "{e}");
        let fixed = Vehicle::new("a", Pose::new(0.0, 0.0, 0.0), 18.0, 18.0, 150.0);
        let e = PathFamily::CLOTHOID
            .validate(std::slice::from_ref(&fixed), true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("path") && e.contains("fixed speed"), "{e}");
        assert!(PathFamily::CLOTHOID.validate(&[fixed], false).is_ok());
        assert!(PathFamily::Dubins.validate(&[], true).is_ok());
    }

    #[test]
    fn the_families_give_their_variants() {
        let v = vehicle();
        let (a, b) = (Pose::new(0.0, 0.0, 0.0), Pose::new(800.0, 300.0, 2.0));
        let d = PathFamily::Dubins
            .shortest_in(&v, a, b, 150.0, WordSet::ALL)
            .unwrap();
        let c = PathFamily::CLOTHOID
            .shortest_in(&v, a, b, 150.0, WordSet::ALL)
            .unwrap();
        assert!(matches!(d, PlannedPath::Dubins(_)) && matches!(c, PlannedPath::Clothoid(_)));
        // A clothoid path is never shorter than the Dubins path of the same radius.
        assert!(
            c.length() >= d.length() - 1e-9,
            "{} vs {}",
            c.length(),
            d.length()
        );
        assert!(c.end().distance_to(&b) < 1e-6);
    }
}
