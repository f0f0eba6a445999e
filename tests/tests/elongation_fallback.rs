//! The elongation fallback (docs/model.md (13b)) and the fits with one window fraction per
//! vehicle (`FitAim::vehicle_fractions`, the placement search's repair).
//!
//! The fallback is checked on a problem of the wide bench population (three vehicles, a
//! triangle target; `reform bench --wide --target all`, seed 8069) where a vehicle's length
//! jumps over its window at the placement of the best plan: under the radii alone the default
//! plan forms at about 82 s, with the fallback much earlier. The plan's elongated paths are
//! checked against independent truths: the plan check of a plan file (exact end poses, radii
//! and extension figures), each elongated length `T (v_min + r)` exactly, and a separation
//! recomputed from the file. The repair of the placement search is checked on a five-vehicle
//! circle problem of the bench (seed 5033) where no common aim reaches the plan it finds.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reform_bench::generator::{random_problem, ProblemSpec, Spread, TargetKind};
use reform_core::dubins;
use reform_core::objective::ReconfigurationObjective;
use reform_core::optimizer::{Budget, Minimizer, Objective};
use reform_core::placement_fit::{FitAim, PlacementFit};
use reform_core::plan::PlannedPath;
use reform_core::plan_check::check_plan;
use reform_core::planner::{Planner, DEFAULT_BUDGET};
use reform_core::problem::{Elongation, Problem};
use reform_optimizers::placement_search::PlacementSearch;
use reform_optimizers::Hybrid;

/// Relative tolerance of an elongated length against `T (v_min + r)`: the forming time is
/// rounded to the objective's 1 ms, and the elongation is exact to a micrometre.
const LENGTH_TOLERANCE: f64 = 1e-4;

fn wide_problem(index: u64) -> Problem {
    let spec = ProblemSpec {
        vehicles: 3,
        target: TargetKind::All,
        spread: Some(Spread::wide()),
        ..ProblemSpec::default()
    };
    random_problem(&spec, 8000, index).unwrap()
}

#[test]
fn a_vehicle_whose_radius_cannot_reach_t_is_elongated_and_the_plan_holds() {
    let fallback = wide_problem(69);
    let mut radii_only = wide_problem(69);
    radii_only.options.elongation = Elongation::FixedSpeed;
    let plan_of = |p: Problem| {
        Planner::new(p)
            .unwrap()
            .plan(&Hybrid::default(), DEFAULT_BUDGET, 8069)
            .unwrap()
    };
    let with = plan_of(fallback);
    let without = plan_of(radii_only);
    assert!(with.success() && without.success());
    // The radii-only plan has no elongated path (no vehicle has a fixed speed).
    assert!(without
        .vehicles
        .iter()
        .all(|v| !matches!(v.path, PlannedPath::ElongatedDubins(_))));
    let elongated: Vec<_> = with
        .vehicles
        .iter()
        .filter(|v| matches!(v.path, PlannedPath::ElongatedDubins(_)))
        .collect();
    assert!(!elongated.is_empty(), "no vehicle elongated");
    assert!(
        with.formation_time_s < 0.9 * without.formation_time_s,
        "T {} s with the fallback, {} s radii only",
        with.formation_time_s,
        without.formation_time_s
    );
    for v in elongated {
        let vehicle = with.problem.vehicles.iter().find(|p| p.id == v.id).unwrap();
        let aimed = with.formation_time_s * vehicle.v_min_mps;
        let l = v.path.length();
        assert!(
            (l - aimed).abs() <= LENGTH_TOLERANCE * aimed,
            "{}: {l} m, T v_min = {aimed} m",
            v.id
        );
    }
    // The plan file's own check: exact end poses, extension figures, the separation.
    let text = serde_json::to_string(&with).unwrap();
    let back = reform_scenario::input_file::plan_from_json_str(&text).unwrap();
    let report = check_plan(&back).unwrap();
    let separation = report.min_separation.unwrap();
    assert!(
        separation.lower_bound_m >= back.problem.d_min_m,
        "{separation:?}, d_min {} m",
        back.problem.d_min_m
    );
}

#[test]
fn each_vehicle_is_fitted_to_its_own_window_fraction() {
    let problem = wide_problem(6);
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let k = objective.placement_dimension();
    let n = problem.vehicles.len();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut checked, mut on_their_aims) = (0, 0);
    for _ in 0..20 {
        let space = objective.search_space();
        let p: Vec<f64> = (0..k)
            .map(|j| rng.random_range(space.lower[j]..=space.upper[j]))
            .collect();
        let e = objective.earliest(&p).unwrap();
        let fractions: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..=1.0)).collect();
        let tolerance = 0.003;
        let aim = FitAim {
            not_before_s: e.latest_s,
            window_fraction: 0.5,
            vehicle_fractions: Some(&fractions),
            tolerance,
            elongate: false,
            near_radii_m: None,
            loiter: false,
        };
        let fitted = objective.fit(&p, &e, aim).unwrap();
        let Some(x) = fitted.x else { continue };
        let t = fitted.formation_time_s;
        let slots = &e.slots;
        for (i, v) in problem.vehicles.iter().enumerate() {
            let rho = x[k + i];
            // A fresh Dubins query, independent of the fit.
            let l = dubins::shortest(v.start, slots[e.assignment[i]], rho)
                .unwrap()
                .length();
            let width_m = t * (v.v_max_mps - v.v_min_mps);
            let aimed = t * v.v_min_mps + fractions[i] * width_m;
            // On its aim, or at R_min already longer than aimed, or at the largest radius
            // still shorter (the window holds T either way). The fit stops when the latest
            // arrival `l / v_min` is within `tolerance` of the window's width in seconds,
            // `T (v_max / v_min - 1)`: in length, `tolerance` of `T (v_max - v_min)`.
            let on_aim = (l - aimed).abs() <= tolerance * width_m + 1e-6;
            let kept = rho == v.r_min_m && l >= aimed - 1e-6;
            let longest = rho >= space.upper[k + i] - 1e-9 && l <= aimed + 1e-6;
            on_their_aims += usize::from(on_aim && !kept && !longest);
            assert!(
                on_aim || kept || longest,
                "vehicle {i}: {l} m at rho {rho}, aimed {aimed} m (fraction {})",
                fractions[i]
            );
            assert!(l >= t * v.v_min_mps - 1e-6 && l <= (t + 5e-4) * v.v_max_mps);
        }
        let ev = objective.evaluation(&x).unwrap();
        assert_eq!(ev.speed_violation_s, 0.0, "{:?}", ev.windows_s);
        assert_eq!(objective.dimension(), x.len());
        checked += 1;
    }
    assert!(checked >= 8, "only {checked} of 20 placements fitted");
    // The aims themselves are checked, not only the ends of the radius range.
    assert!(on_their_aims >= checked, "{on_their_aims} vehicles on their aims");
}

/// The placement search's evaluations: half its share of the hybrid's default run on a circle
/// target (a fifth of 9,090 evaluations, its bound being proven there). Without the repair the
/// search stays at 97.1 s up to 900 evaluations and at 85.7 s at 1,200, and from 1,500 on it
/// reaches the 48 s basin too (its fits near a jump of a length cheap since they query the
/// radii where a word appears or disappears, `reform_core::dubins_existence`), where the
/// repair's evaluations leave it at 53.6 s up to 2,400.
const PLACEMENT_EVALUATIONS: usize = 900;

#[test]
fn the_placement_search_repair_reaches_plans_that_no_common_aim_reaches() {
    let spec = ProblemSpec {
        vehicles: 5,
        ..ProblemSpec::default()
    };
    let problem = random_problem(&spec, 5000, 33).unwrap();
    let objective = ReconfigurationObjective::new(&problem).unwrap();
    let space = objective.search_space().clone();
    let search = |repair_evaluations: usize| {
        let r = PlacementSearch {
            repair_evaluations,
            ..PlacementSearch::default()
        }
        .minimize(&objective, &space, Budget::Evaluations(PLACEMENT_EVALUATIONS), 1)
        .unwrap();
        assert!(r.best.is_feasible(), "repair {repair_evaluations}");
        // The objective's own evaluation of the reported point, independent of the search.
        let e = objective.evaluation(&r.best_x).unwrap();
        assert_eq!(e.fitness.violation, 0.0, "repair {repair_evaluations}");
        e.formation_time_s
    };
    let (without, with) = (search(0), search(6));
    // Measured: 97.1 s without the repair, 54.5 s with it (with 3,600 evaluations the search
    // finds the 47.6-47.9 s basin either way, its best-first pass entering every basin).
    assert!(
        with < 0.8 * without,
        "{with} s with the repair, {without} s without"
    );
}
