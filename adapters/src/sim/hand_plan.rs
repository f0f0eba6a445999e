//! A constant-speed plan from given slots and turning radii, without optimisation: the
//! paper's reduced model, docs/model.md (13), evaluated at one point (and, by [`best_on_grid`], by
//! brute force over a grid of one placement variable). It lets tests, benches and the CLI fly
//! hand-made cases independently of the planner.

use crate::error::AdapterError;
use reform_core::dubins;
use reform_core::optimizer::Fitness;
use reform_core::plan::{
    DecisionVariable, OptimizerReport, Plan, PlanParts, ProblemEcho, VehiclePlan, Violation,
};
use reform_core::separation::{min_separation, PreparedTrack};
use reform_core::vehicle::Vehicle;
use reform_core::{CoreError, Pose};

/// The constant-speed plan that sends vehicle `i` to `slots[i]` on the shortest Dubins path of
/// radius `radii_m[i]`, all arriving at `T = max_i l_i / v_max_i` at speeds `l_i / T`
/// (docs/model.md (4), (13)). `success` is false (with the reason) when the arrival windows do not
/// meet (a [`Violation::ArrivalWindow`] per vehicle that cannot arrive that late) or the certified
/// separation ([`reform_core::separation`]) falls below `d_min_m` (docs/model.md (5)).
///
/// # Errors
/// [`AdapterError`] when the lists differ in length, a vehicle is invalid, or a radius is
/// below the vehicle's `r_min_m` or not a positive number.
pub fn constant_speed_plan(
    vehicles: &[Vehicle],
    slots: &[Pose],
    radii_m: &[f64],
    d_min_m: f64,
    seed: u64,
) -> Result<Plan, AdapterError> {
    for (field, got) in [("slots", slots.len()), ("radii_m", radii_m.len())] {
        if got != vehicles.len() {
            return Err(CoreError::Dimension {
                field: field.into(),
                expected: vehicles.len(),
                got,
            }
            .into());
        }
    }
    if vehicles.is_empty() {
        return Err(AdapterError::invalid(
            "vehicles",
            "[]",
            "needs at least one vehicle",
        ));
    }
    let mut paths = Vec::with_capacity(vehicles.len());
    for (k, (v, (&slot, &rho))) in vehicles.iter().zip(slots.iter().zip(radii_m)).enumerate() {
        v.validate(&format!("vehicles[{k}]"))?;
        AdapterError::check_positive(format!("radii_m[{k}]"), rho)?;
        if rho < v.r_min_m {
            return Err(AdapterError::invalid(
                format!("radii_m[{k}]"),
                rho,
                format!("is below r_min {}", v.r_min_m),
            ));
        }
        paths.push(dubins::shortest(v.start, slot, rho)?);
    }
    let t = vehicles
        .iter()
        .zip(&paths)
        .map(|(v, p)| p.length() / v.v_max_mps)
        .fold(0.0_f64, f64::max);
    let latest = vehicles
        .iter()
        .zip(&paths)
        .map(|(v, p)| p.length() / v.v_min_mps)
        .fold(f64::INFINITY, f64::min);
    let vehicle_plans: Vec<VehiclePlan> = vehicles
        .iter()
        .zip(&paths)
        .enumerate()
        .map(|(k, (v, p))| VehiclePlan {
            id: v.id.clone(),
            slot: k,
            slot_pose: slots[k],
            speed_mps: if t > 0.0 { p.length() / t } else { v.v_max_mps },
            arrival_window_s: [p.length() / v.v_max_mps, p.length() / v.v_min_mps],
            path: (*p).into(),
            profile: None,
        })
        .collect();
    let tracks: Vec<PreparedTrack> = paths
        .iter()
        .zip(&vehicle_plans)
        .map(|(p, vp)| PreparedTrack::new(p, vp.speed_mps))
        .collect();
    let min_separation = min_separation(&tracks, t);
    let violations: Vec<Violation> = vehicles
        .iter()
        .zip(&vehicle_plans)
        .filter(|(_, vp)| vp.arrival_window_s[1] < t)
        .map(|(v, vp)| Violation::ArrivalWindow {
            vehicle: v.id.clone(),
            earliest_s: vp.arrival_window_s[0],
            latest_s: vp.arrival_window_s[1],
            formation_time_s: t,
        })
        .collect();
    let separation_shortfall_m = min_separation.map_or(0.0, |s| (d_min_m - s.lower_bound_m).max(0.0));
    let violation = (t - latest).max(0.0) + separation_shortfall_m;
    let radii: Vec<(String, f64)> = vehicles
        .iter()
        .zip(radii_m)
        .map(|(v, &r)| (v.id.clone(), r))
        .collect();
    let radius_bounds_m = vehicles
        .iter()
        .zip(radii_m)
        .map(|(v, &r)| [v.r_min_m, r.max(v.r_min_m)])
        .collect();
    Ok(Plan::new(PlanParts {
        formation_time_s: t,
        min_separation,
        problem: ProblemEcho::given_slots(vehicles, d_min_m, radius_bounds_m),
        decision_variables: DecisionVariable::of(&[], &[], &radii),
        vehicles: vehicle_plans,
        violations,
        separation_margin_m: 0.0,
        lower_bound: None,
        optimizer: OptimizerReport::none(
            "none",
            Fitness {
                value: t,
                violation,
                tie_break: 0.0,
            },
        ),
        seed,
    }))
}

/// Brute force over one placement variable, with the paper's stretching of short paths by a
/// larger radius (docs/model.md (13)): for each value in `grid`, the slots `slots_of(value)`; over
/// the candidate `radii_m`, the earliest time `T` at which every vehicle has a path it can fly
/// at `l_i / T` within its envelope; for each vehicle the radius whose path is flown nearest
/// the middle of its envelope (each vehicle's shortest path when no such `T` exists). The
/// formation time of the plan is then `max_i l_i / v_max_i <= T`. Returns the
/// successful plan with the smallest formation time (ties: the larger separation), or, when
/// none succeeds, the plan of least violation.
///
/// # Errors
/// [`AdapterError`] as [`constant_speed_plan`], or for an empty grid or radius list.
pub fn best_on_grid(
    vehicles: &[Vehicle],
    slots_of: impl Fn(f64) -> Vec<Pose>,
    grid: &[f64],
    radii_m: &[f64],
    d_min_m: f64,
    seed: u64,
) -> Result<Plan, AdapterError> {
    if radii_m.is_empty() {
        return Err(AdapterError::invalid("radii_m", "[]", "is empty"));
    }
    let mut best: Option<Plan> = None;
    for &x in grid {
        let slots = slots_of(x);
        if slots.len() != vehicles.len() {
            return Err(CoreError::Dimension {
                field: "slots".into(),
                expected: vehicles.len(),
                got: slots.len(),
            }
            .into());
        }
        // Lengths per vehicle and candidate radius (infinite where a radius is not allowed).
        let lengths: Vec<Vec<f64>> = vehicles
            .iter()
            .zip(&slots)
            .map(|(v, &g)| {
                radii_m
                    .iter()
                    .map(|&rho| {
                        if rho >= v.r_min_m {
                            dubins::shortest(v.start, g, rho).map_or(f64::INFINITY, |p| p.length())
                        } else {
                            f64::INFINITY
                        }
                    })
                    .collect()
            })
            .collect();
        // The earliest common time: the smallest candidate `l / v_max_i` at which every
        // vehicle has a candidate path flown inside its envelope (docs/model.md (4)).
        let mut candidates: Vec<f64> = vehicles
            .iter()
            .zip(&lengths)
            .flat_map(|(v, ls)| ls.iter().map(move |l| l / v.v_max_mps))
            .filter(|t| t.is_finite())
            .collect();
        candidates.sort_by(f64::total_cmp);
        let fits = |v: &Vehicle, l: f64, t: f64| l >= v.v_min_mps * t && l <= v.v_max_mps * t;
        let common = candidates.iter().copied().find(|&t| {
            vehicles
                .iter()
                .zip(&lengths)
                .all(|(v, ls)| ls.iter().any(|&l| fits(v, l, t)))
        });
        let radii: Vec<f64> = match common {
            // Within the window, the path flown nearest the middle of the envelope.
            Some(t) => vehicles
                .iter()
                .zip(&lengths)
                .map(|(v, ls)| {
                    let mid = 0.5 * (v.v_min_mps + v.v_max_mps);
                    let k = (0..ls.len())
                        .filter(|&k| fits(v, ls[k], t))
                        .min_by(|&a, &b| (ls[a] / t - mid).abs().total_cmp(&(ls[b] / t - mid).abs()))
                        .unwrap_or(0);
                    radii_m[k]
                })
                .collect(),
            // No common time: each vehicle's shortest path (the plan reports the failure).
            None => lengths
                .iter()
                .map(|ls| {
                    let k = (0..ls.len())
                        .min_by(|&a, &b| ls[a].total_cmp(&ls[b]))
                        .unwrap_or(0);
                    radii_m[k]
                })
                .collect(),
        };
        let plan = constant_speed_plan(vehicles, &slots, &radii, d_min_m, seed)?;
        let key = |p: &Plan| {
            (
                p.optimizer.best.violation,
                p.formation_time_s,
                -p.min_separation_m(),
            )
        };
        if best.as_ref().is_none_or(|b| key(&plan) < key(b)) {
            best = Some(plan);
        }
    }
    best.ok_or_else(|| AdapterError::invalid("grid", format!("{grid:?}"), "gives no plan"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_meet_at_one_time_within_the_envelope() {
        let vehicles = vec![
            Vehicle::new("a", Pose::new(0.0, 0.0, 0.0), 15.0, 20.0, 150.0),
            Vehicle::new("b", Pose::new(0.0, 100.0, 0.0), 15.0, 20.0, 150.0),
        ];
        let slots = [Pose::new(600.0, 0.0, 0.0), Pose::new(500.0, 100.0, 0.0)];
        let plan = constant_speed_plan(&vehicles, &slots, &[150.0, 150.0], 40.0, 1).unwrap();
        // Straight lines: T = 600 / 20 = 30 s, speeds 20 and 500 / 30.
        assert!(plan.success(), "{:?}", plan.violations());
        assert!((plan.formation_time_s - 30.0).abs() < 1e-9);
        assert!((plan.vehicles[1].speed_mps - 500.0 / 30.0).abs() < 1e-9);
        // Both fly +x, 100 m apart laterally, b starting level with a and slower: the gap
        // grows from 100 m, so the minimum is at t = 0.
        assert!((plan.min_separation_m() - 100.0).abs() < 1e-9);
    }

    #[test]
    fn windows_that_do_not_meet_fail_with_the_reason() {
        let vehicles = vec![
            Vehicle::new("a", Pose::new(0.0, 0.0, 0.0), 15.0, 20.0, 150.0),
            Vehicle::new("b", Pose::new(0.0, 100.0, 0.0), 15.0, 20.0, 150.0),
        ];
        let slots = [Pose::new(900.0, 0.0, 0.0), Pose::new(300.0, 100.0, 0.0)];
        let plan = constant_speed_plan(&vehicles, &slots, &[150.0, 150.0], 40.0, 1).unwrap();
        assert!(!plan.success());
        // a: 900 m, T = 45 s; b: 300 m, latest 20 s: b cannot arrive that late.
        assert!(
            matches!(plan.violations(), [Violation::ArrivalWindow { vehicle, latest_s, .. }]
                if vehicle == "b" && (latest_s - 20.0).abs() < 1e-9),
            "{:?}",
            plan.violations()
        );
    }

    #[test]
    fn a_radius_below_r_min_is_an_error_naming_it() {
        let vehicles = vec![Vehicle::new("a", Pose::new(0.0, 0.0, 0.0), 15.0, 20.0, 150.0)];
        let e = constant_speed_plan(&vehicles, &[Pose::new(500.0, 0.0, 0.0)], &[100.0], 40.0, 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("radii_m[0]") && e.contains("100"), "{e}");
    }
}
