//! The default optimiser (`optimizers/src/hybrid.rs`: the placement search, then the PSO seeded
//! with its best placements) and the placement search (`optimizers/src/placement_search.rs`)
//! against a brute force written here, on circle targets:
//! - on random problems, the default succeeds wherever the brute force does and, for every seed
//!   tried, is within [`GOAL`] of the brute force's feasible T (the optimum is no later), which
//!   pins the optimum on the problems where it is within [`CONCLUSIVE`] of its proven bound;
//! - on hard problems of the kind that traps the paper's PSO (selected here from seeded random
//!   problems: the placements within 1 % of the best forming time span a narrow band of the slot
//!   angle), the same;
//! - the placement search's reported bound is proven, below the brute force's relaxation and
//!   below its own T, and its T is never below the brute force's proven bound.
//!
//! The brute force: the slot angle on a grid of [`BRUTE_ANGLES`]; at each angle the earliest
//! forming time `T = max_i l_i(R_min) / v_max` (the relaxation, a lower bound of every plan
//! with that angle); angles in increasing `T`, and for each one every vehicle's radius from a
//! 1 m grid over `[R_min, 4 R_min]` whose path arrives at `T` within its speed range: the least
//! and the most stretched and the middle one, every combination checked for separation with the
//! certified scan of `reform_core::separation`. The first angle with a separated combination
//! gives a feasible T, an upper bound of the optimum. The relaxation's minimum, less the slide of
//! the slots between grid angles (`R_o` times the angle step over `v_max`: a slot moving forward
//! along the circle stays reachable by that much more path), bounds every plan from below. Where
//! the two are within [`CONCLUSIVE`] of each other, the brute force pins the optimum.

use reform_bench::generator::{random_problem, ProblemSpec, TargetKind};
use reform_core::dubins;
use reform_core::optimizer::{BoundKind, Minimizer};
use reform_core::plan::Plan;
use reform_core::planner::{Planner, DEFAULT_BUDGET};
use reform_core::problem::Problem;
use reform_core::separation::{min_separation_until, PreparedTrack};
use reform_core::Pose;
use reform_optimizers::{Hybrid, PlacementSearch, Pso};
use std::f64::consts::TAU;

/// Slot angles of the brute force: a tenth of a degree.
const BRUTE_ANGLES: usize = 3600;

/// Radius grid step of the brute force, metres.
const RADIUS_STEP_M: f64 = 1.0;

/// Most angles the brute force tries radii for (in increasing relaxed T) before it gives up.
const BRUTE_CANDIDATES: usize = 400;

/// The brute force pins the optimum when its feasible T is within this of its proven lower
/// bound (0.1 %: a fifth of the goal, so that a default within the goal of the feasible T is
/// within 0.6 % of the optimum at worst).
const CONCLUSIVE: f64 = 1e-3;

/// The goal: within 0.5 % of the optimum.
const GOAL: f64 = 5e-3;

/// The seeds every check is run with.
const SEEDS: [u64; 3] = [1, 2, 3];

/// What the brute force finds.
#[derive(Debug, Clone, Copy)]
struct Brute {
    /// The least forming time with a separated plan, seconds (infinite: none found).
    t_s: f64,
    /// A proven lower bound of every plan's forming time, seconds.
    bound_s: f64,
    /// The relaxation's minimum on the grid, seconds.
    relaxed_min_s: f64,
    /// Share of the slot angles whose relaxed T is within 1 % of the relaxation's minimum.
    near_best_share: f64,
}

impl Brute {
    fn conclusive(&self) -> bool {
        self.t_s.is_finite() && (self.t_s - self.bound_s) <= CONCLUSIVE * self.t_s
    }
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

/// The relaxed T at every grid angle, `(T, theta)`.
fn relaxation(problem: &Problem) -> Vec<(f64, f64)> {
    let n = problem.vehicles.len();
    let vehicles = &problem.vehicles;
    (0..BRUTE_ANGLES)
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
        .collect()
}

/// The brute force of the module docs, for a problem whose target is a circle of radius
/// `circle_radius_m` with the fixed assignment.
fn brute_force_circle(problem: &Problem, circle_radius_m: f64) -> Brute {
    let n = problem.vehicles.len();
    let vehicles = &problem.vehicles;
    let relaxed = relaxation(problem);
    let v_max = vehicles.iter().map(|v| v.v_max_mps).fold(f64::INFINITY, f64::min);
    let relaxed_min_s = relaxed.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let bound_s = relaxed_min_s - circle_radius_m * TAU / BRUTE_ANGLES as f64 / v_max;
    let near_best_share =
        relaxed.iter().filter(|r| r.0 <= 1.01 * relaxed_min_s).count() as f64 / BRUTE_ANGLES as f64;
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
            let sep = min_separation_until(&tracks, t, d_min).map_or(f64::INFINITY, |s| s.lower_bound_m);
            if sep >= d_min {
                return Brute {
                    t_s: t,
                    bound_s,
                    relaxed_min_s,
                    near_best_share,
                };
            }
        }
    }
    Brute {
        t_s: f64::INFINITY,
        bound_s,
        relaxed_min_s,
        near_best_share,
    }
}

fn plan_with(problem: &Problem, optimizer: &dyn Minimizer, seed: u64) -> Plan {
    let planner = Planner::new(clone_problem(problem)).unwrap();
    planner.plan(optimizer, DEFAULT_BUDGET, seed).unwrap()
}

/// A copy of a problem through its serialised form (the formation is a trait object).
fn clone_problem(problem: &Problem) -> Problem {
    serde_json::from_value(serde_json::to_value(problem).unwrap()).unwrap()
}

/// The default against the brute force on one problem, for every seed of [`SEEDS`]: success
/// wherever the brute force succeeds, never below its proven bound, and within [`GOAL`] of its
/// T where it is conclusive. Returns whether the brute force was conclusive.
fn check_default(label: &str, problem: &Problem, brute: &Brute) -> bool {
    for seed in SEEDS {
        let plan = plan_with(problem, &Hybrid::default(), seed);
        let t = plan.formation_time_s;
        if brute.t_s.is_finite() {
            assert!(
                plan.success(),
                "{label} seed {seed}: brute force {:.3} s, the default failed: {:?}",
                brute.t_s,
                plan.violations()
            );
        }
        if !plan.success() {
            continue;
        }
        assert!(
            t >= brute.bound_s - 1e-9,
            "{label} seed {seed}: T {t} below the proven bound {}",
            brute.bound_s
        );
        let gap = (t - brute.t_s) / brute.t_s;
        println!(
            "{label} seed {seed}: default {t:.3} s, brute force {:.3} s (bound {:.3} s), gap {:.3} %",
            brute.t_s,
            brute.bound_s,
            100.0 * gap
        );
        // The brute force's T is feasible, so the optimum is no later: within the goal of it
        // is necessary, and where the brute force pins the optimum, also enough.
        if brute.t_s.is_finite() {
            assert!(
                gap <= GOAL,
                "{label} seed {seed}: the default's {t:.3} s is {:.2} % above the brute force's {:.3} s",
                100.0 * gap,
                brute.t_s
            );
        }
    }
    brute.conclusive()
}

fn circle_spec(vehicles: usize) -> ProblemSpec {
    ProblemSpec {
        vehicles,
        target: TargetKind::Circle,
        ..ProblemSpec::default()
    }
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

#[test]
fn the_default_is_within_half_a_percent_of_the_brute_force_for_every_seed() {
    let mut conclusive = 0;
    for i in 0..10_u64 {
        let problem = random_problem(&circle_spec(3), 101, i).unwrap();
        let brute = brute_force_circle(&problem, circle_radius(&problem));
        if check_default(&format!("random {i}"), &problem, &brute) {
            conclusive += 1;
        }
    }
    // The check above must have bitten: these problems are pinned by the brute force (4 of the
    // 10; the others' bound is looser than the goal, or no plan exists).
    assert!(
        conclusive >= 4,
        "only {conclusive} of 10 problems pinned by the brute force"
    );
}

/// Hard problems of the kind that traps the paper's PSO: among seeded random three-vehicle
/// circle problems, those whose placements within 1 % of the best relaxed T cover less than
/// [`NARROW_SHARE`] of the slot angle (a narrow best band; the swarm's particles, spread over
/// the angle, mostly start in wider and worse basins), the brute force pinning the optimum.
const NARROW_SHARE: f64 = 0.03;

/// How many narrow-band problems the test checks.
const NARROW_PROBLEMS: usize = 4;

#[test]
fn the_default_finds_the_narrow_best_band_for_every_seed() {
    let mut found = 0;
    let mut pso_gaps = vec![];
    for i in 0..400_u64 {
        if found >= NARROW_PROBLEMS {
            break;
        }
        let problem = random_problem(&circle_spec(3), 7000, i).unwrap();
        // The relaxation alone selects (cheap); the brute force then pins the optimum.
        let relaxed = relaxation(&problem);
        let min = relaxed.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
        let share = relaxed.iter().filter(|r| r.0 <= 1.01 * min).count() as f64 / BRUTE_ANGLES as f64;
        if share >= NARROW_SHARE {
            continue;
        }
        let brute = brute_force_circle(&problem, circle_radius(&problem));
        if !brute.conclusive() {
            continue;
        }
        assert!(brute.near_best_share < NARROW_SHARE);
        found += 1;
        check_default(
            &format!("narrow {i} (band {:.1} deg)", 360.0 * share),
            &problem,
            &brute,
        );
        // The paper's PSO on the same problem, for the record (not asserted).
        for seed in SEEDS {
            let plan = plan_with(&problem, &Pso::default(), seed);
            let gap = if plan.success() {
                (plan.formation_time_s - brute.t_s) / brute.t_s
            } else {
                f64::INFINITY
            };
            pso_gaps.push(gap);
        }
    }
    assert_eq!(found, NARROW_PROBLEMS, "narrow-band problems among the first 400");
    println!("pso gaps on the narrow-band problems: {pso_gaps:.4?}");
}

#[test]
fn the_placement_search_bound_checks_out_against_brute_force_on_random_circles() {
    for i in 0..8_u64 {
        let problem = random_problem(&circle_spec(3 + (i % 2) as usize), 101, i).unwrap();
        let r = circle_radius(&problem);
        let label = format!("random {i}");
        let plan = plan_with(&problem, &PlacementSearch::default(), 1);
        let brute = brute_force_circle(&problem, r);
        let bound = plan.lower_bound.expect("the placement search reports a bound");
        assert_eq!(bound.kind, BoundKind::Proven, "{label}");
        // The reported bound is below the relaxation's minimum on the brute-force grid (which
        // is attained there, so no bound may exceed it).
        assert!(
            bound.lower_bound_s <= brute.relaxed_min_s + 1e-9,
            "{label}: bound {bound:?} vs {}",
            brute.relaxed_min_s
        );
        if plan.success() {
            let t = plan.formation_time_s;
            assert!(
                bound.lower_bound_s <= t + 1e-9,
                "{label}: bound {bound:?} vs T {t}"
            );
            assert!(
                t >= brute.bound_s - 1e-9,
                "{label}: T {t} below the proven bound {}",
                brute.bound_s
            );
        }
    }
}

#[test]
fn the_default_reports_the_placement_bound() {
    let problem = random_problem(&circle_spec(3), 101, 0).unwrap();
    let plan = plan_with(&problem, &Hybrid::default(), 1);
    let bound = plan.lower_bound.expect("the default reports a bound");
    assert_eq!(bound.kind, BoundKind::Proven);
    assert!(bound.lower_bound_s <= plan.formation_time_s);
    // The planner's default budget of 100 iterations is 90 (q + 1) evaluations for the hybrid
    // (optimizers/src/hybrid.rs), counted by the executor.
    assert_eq!(DEFAULT_BUDGET, reform_core::optimizer::Budget::Iterations(100));
    assert!(
        plan.optimizer.evaluations <= 90 * 101,
        "{}",
        plan.optimizer.evaluations
    );
    // At least the final swarm's tenth of it: a plan proven within `PROVEN_ENOUGH` of its
    // bound skips the free and fitted swarms, whose budget is not spent.
    assert!(
        plan.optimizer.evaluations >= 90 * 101 / 10,
        "{}",
        plan.optimizer.evaluations
    );
}
