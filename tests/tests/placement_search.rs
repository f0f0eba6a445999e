//! The placement search (`optimizers/src/placement_search.rs`) against a brute force written
//! here: on random circle targets it succeeds wherever the brute force does, its forming time
//! is never below the proven lower bound of a dense scan of the slot angle, and its own
//! reported bound is proven and below the scan's minimum and its own T. (Its gap to the
//! brute force is printed, not asserted: on some problems it is still several per cent.)
//!
//! The brute force: the slot angle on a grid of [`BRUTE_ANGLES`]; at each angle the earliest
//! forming time `T = max_i l_i(R_min) / v_max` (the relaxation); angles in increasing `T`,
//! and for each one every vehicle's radius from a 1 m grid over `[R_min, 4 R_min]` whose path
//! arrives at `T` within its speed range: the least and the most stretched and the middle one,
//! every combination checked for separation with the exact scan of `reform_core::separation`.
//! The first angle with a separated combination gives the brute-force T. Its relaxation
//! minimum, less the slide of the slots between grid angles (`R_o` times the angle step over
//! `v_max`: a slot moving forward along the circle stays reachable by that much more path),
//! bounds every plan from below.

use reform_bench::generator::{random_problem, ProblemSpec, TargetKind};
use reform_core::dubins;
use reform_core::optimizer::{BoundKind, Budget};
use reform_core::plan::Plan;
use reform_core::planner::{Planner, DEFAULT_BUDGET};
use reform_core::problem::Problem;
use reform_core::separation::{min_separation_until, PreparedTrack};
use reform_core::Pose;
use reform_optimizers::PlacementSearch;
use std::f64::consts::TAU;

/// Slot angles of the brute force: a tenth of a degree.
const BRUTE_ANGLES: usize = 3600;

/// Radius grid step of the brute force, metres.
const RADIUS_STEP_M: f64 = 1.0;

/// Most angles the brute force tries radii for (in increasing relaxed T) before it gives up.
const BRUTE_CANDIDATES: usize = 400;

/// What the brute force finds.
#[derive(Debug)]
struct Brute {
    /// The least forming time with a separated plan, seconds (infinite: none found).
    t_s: f64,
    /// A proven lower bound of every plan's forming time, seconds.
    bound_s: f64,
}

fn lengths_on_grid(start: Pose, slot: Pose, r_min: f64) -> Vec<(f64, f64)> {
    let steps = (3.0 * r_min / RADIUS_STEP_M).round() as usize;
    (0..=steps)
        .map(|k| {
            let rho = r_min + k as f64 * RADIUS_STEP_M;
            (rho, dubins::shortest(start, slot, rho).unwrap().length())
        })
        .collect()
}

/// The brute force of the module docs, for a problem whose target is a circle of radius
/// `circle_radius_m` with the fixed assignment.
fn brute_force_circle(problem: &Problem, circle_radius_m: f64) -> Brute {
    let n = problem.vehicles.len();
    let vehicles = &problem.vehicles;
    let relaxed: Vec<(f64, f64)> = (0..BRUTE_ANGLES)
        .map(|k| {
            let theta = TAU * k as f64 / BRUTE_ANGLES as f64;
            let slots = problem.target.slots(&[theta], n).unwrap();
            let t = (0..n)
                .map(|i| {
                    let l = dubins::shortest(vehicles[i].start, slots[i], vehicles[i].r_min_m)
                        .unwrap()
                        .length();
                    l / vehicles[i].v_max_mps
                })
                .fold(0.0, f64::max);
            (t, theta)
        })
        .collect();
    let v_max = vehicles.iter().map(|v| v.v_max_mps).fold(f64::INFINITY, f64::min);
    let relaxed_min = relaxed.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let bound_s = relaxed_min - circle_radius_m * TAU / BRUTE_ANGLES as f64 / v_max;
    let mut order = relaxed.clone();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    for &(t, theta) in order.iter().take(BRUTE_CANDIDATES) {
        let slots = problem.target.slots(&[theta], n).unwrap();
        // Per vehicle: the radii whose path arrives at t within its speed range.
        let options: Vec<Vec<(f64, f64)>> = (0..n)
            .map(|i| {
                let v = &vehicles[i];
                let fits: Vec<(f64, f64)> = lengths_on_grid(v.start, slots[i], v.r_min_m)
                    .into_iter()
                    .filter(|&(_, l)| l >= t * v.v_min_mps - 1e-9 && l <= t * v.v_max_mps + 1e-9)
                    .collect();
                match fits.len() {
                    0 => vec![],
                    1 | 2 => fits,
                    m => vec![fits[0], fits[m / 2], fits[m - 1]],
                }
            })
            .collect();
        if options.iter().any(Vec::is_empty) {
            continue;
        }
        let combos: usize = options.iter().map(Vec::len).product();
        for c in 0..combos {
            let mut rest = c;
            let tracks: Vec<PreparedTrack> = (0..n)
                .map(|i| {
                    let (rho, l) = options[i][rest % options[i].len()];
                    rest /= options[i].len();
                    let path = dubins::shortest(vehicles[i].start, slots[i], rho).unwrap();
                    PreparedTrack::new(&path, l / t)
                })
                .collect();
            let d_min = problem.options.d_min_m;
            let sep = min_separation_until(&tracks, t, d_min).map_or(f64::INFINITY, |s| s.distance_m);
            if sep >= d_min {
                return Brute { t_s: t, bound_s };
            }
        }
    }
    Brute {
        t_s: f64::INFINITY,
        bound_s,
    }
}

fn plan_default(problem: Problem, budget: Budget) -> (Plan, Problem) {
    let planner = Planner::new(problem).unwrap();
    let plan = planner.plan(&PlacementSearch::default(), budget, 1).unwrap();
    // The planner owns the problem; rebuild the caller's copy from its serialised form.
    let json = serde_json::to_value(planner.problem()).unwrap();
    (plan, serde_json::from_value(json).unwrap())
}

/// The checks of the module docs for one problem; returns the search's relative gap to the
/// brute force.
fn check_against_brute_force(label: &str, problem: Problem, circle_radius_m: f64) -> f64 {
    let (plan, problem) = plan_default(problem, DEFAULT_BUDGET);
    let brute = brute_force_circle(&problem, circle_radius_m);
    let t = plan.formation_time_s;
    if brute.t_s.is_finite() {
        assert!(
            plan.success(),
            "{label}: brute force {:.3} s, search failed: {:?}",
            brute.t_s,
            plan.violations()
        );
    }
    let bound = plan.lower_bound.expect("the placement search reports a bound");
    assert_eq!(bound.kind, BoundKind::Proven, "{label}");
    // The reported bound is below the relaxation's minimum on the brute-force grid (which is
    // attained there, so no bound may exceed it) and below the default's T.
    let grid_min =
        brute.bound_s + circle_radius_m * TAU / BRUTE_ANGLES as f64 / problem.vehicles[0].v_max_mps;
    assert!(
        bound.lower_bound_s <= grid_min + 1e-9,
        "{label}: bound {bound:?} vs {grid_min}"
    );
    if !plan.success() {
        return 0.0;
    }
    assert!(
        bound.lower_bound_s <= t + 1e-9,
        "{label}: bound {bound:?} vs T {t}"
    );
    assert!(
        t >= brute.bound_s - 1e-9,
        "{label}: T {t} below the proven bound {}",
        brute.bound_s
    );
    let gap = (t - brute.t_s) / brute.t_s;
    println!(
        "{label}: placement search {t:.3} s, brute force {:.3} s, gap {:.3} %",
        brute.t_s,
        100.0 * gap
    );
    gap
}

fn circle_spec(vehicles: usize) -> ProblemSpec {
    ProblemSpec {
        vehicles,
        target: TargetKind::Circle,
        ..ProblemSpec::default()
    }
}

#[test]
fn the_placement_search_and_its_bound_check_out_against_brute_force_on_random_circles() {
    let mut checked = 0;
    for i in 0..12_u64 {
        let spec = circle_spec(3 + (i % 2) as usize);
        let problem = random_problem(&spec, 101, i).unwrap();
        let r = circle_radius(&problem);
        check_against_brute_force(&format!("random {i}"), problem, r);
        checked += 1;
    }
    assert_eq!(checked, 12);
}

/// The circle's radius, read back from the slots (distance from the centroid, the circle's
/// centre for equally spaced slots).
fn circle_radius(problem: &Problem) -> f64 {
    let n = problem.vehicles.len().max(3);
    let slots = problem.target.slots(&[0.0], n).unwrap();
    let (cx, cy) = (
        slots.iter().map(|s| s.x).sum::<f64>() / n as f64,
        slots.iter().map(|s| s.y).sum::<f64>() / n as f64,
    );
    ((slots[0].x - cx).powi(2) + (slots[0].y - cy).powi(2)).sqrt()
}
