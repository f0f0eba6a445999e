//! The reconfiguration objective, docs/model.md (13): a decision vector (the formation's free
//! placement variables, then one turning radius per vehicle) mapped to the forming time T and
//! the constraint violation, for any [`crate::optimizer::Optimizer`].
//!
//! For a candidate `x`: the placement gives the slot poses (formation), the slot assignment
//! gives each vehicle its slot ([`crate::assignment`]), each vehicle flies the shortest Dubins
//! path to its slot with its radius `rho_i`; its arrival window is `[l_i / v_max, l_i / v_min]`
//! (docs/model.md (4), [`crate::arrival`]; under `SpeedModel::Profile` the exact window of its speed
//! envelope, [`crate::profile_plan`], and the separation below stays the constant-speed one
//! during the search, replaced in the final plan by that of the profiles); the forming time is `T = max_i l_i / v_max` (docs/model.md
//! (6), (13)); each vehicle then flies at `v_i = l_i / T`, and the separation (5) is checked on
//! those constant-speed tracks ([`crate::separation`]).
//!
//! Radius repair: a vehicle whose path is too short to arrive as late as T (its window ends
//! before T) gets a larger radius whose window contains T, by bisection on `[rho_i, rho_max]`
//! ([`STRETCH_BISECTIONS`]). The repair is Baldwinian: the optimiser's
//! point is not changed, its fitness is that of the repaired candidate, and the plan reports
//! the repaired radius. Without it, a placement is feasible only where random radii happen to
//! stretch every short path into its narrow band at once, and the swarm settles on a worse
//! basin (in the paper's case 66.0 s instead of 59.4 s, whatever the swarm size).
//!
//! Constraints follow Deb's feasibility rules through [`Fitness`] (a feasible candidate always
//! beats an infeasible one, no penalty weight). The violation is measurable: the sum over
//! vehicles of how late T is for the vehicle's window (`max(0, T - l_i / v_min)`, seconds),
//! plus the separation shortfall `max(0, d_min - min d_ij)` in metres, where `min d_ij` is the
//! certified lower bound of the minimum separation ([`crate::separation`]): a feasible
//! candidate provably keeps `d_min`.
//!
//! Ties, on purpose: T is set by the slowest vehicle, and the radii of the others are free
//! within their windows, so many candidates share the same T (in the paper's case the minimum
//! separation ranges from about 40 m to 111 m among them). The value is T rounded to
//! [`T_TIE_RESOLUTION_S`], and among equal values the candidate with the larger minimum
//! separation (in steps of [`SEPARATION_TIE_RESOLUTION_M`]) wins, then the one with the shorter
//! total path. Both keys are packed into [`Fitness::tie_break`] (lower is better): the integer
//! part is minus the separation in resolution steps, the fractional part grows with the total
//! length.

use crate::arrival::{arrival_window_s, constant_speed_window_with_reserve_s};
use crate::assignment::{capt_assignment, refine_bottleneck};
use crate::dubins::{self, DubinsPath, WordSet};
use crate::dubins_existence::existence_radii_m;
use crate::elongation::{elongate, ElongatedPath, Extension};
use crate::error::CoreError;
use crate::optimizer::{Fitness, Objective, SearchSpace};
use crate::path_family::PathFamily;
use crate::placement_fit::{
    EarliestArrivals, EarliestDrift, FitAim, FittedPlacement, PlacementFit, VertexFits, WindowFractions,
    MAX_VERTEX_VEHICLES,
};
use crate::plan::{MinSeparation, PlannedPath};
use crate::pose::Pose;
use crate::problem::{Elongation, Problem, SlotAssignment, SpeedModel};
use crate::separation::{min_separation_certified_until, PreparedTrack, SegmentTrack};
use crate::wind::{forming_time_search, Wind};
use std::cell::OnceCell;
use std::sync::Mutex;

/// Forming times closer than this are ties, seconds. A millisecond is 2 cm of flight at
/// 20 m/s: two orders of magnitude below the path-following error of the paper's flight test
/// (cross-track error below 2 m), so no vehicle can tell such plans apart by their timing,
/// while their separation can differ by tens of metres.
pub const T_TIE_RESOLUTION_S: f64 = 1e-3;

/// Separations closer than this are ties in the tie-break, metres (a centimetre: below any
/// positioning accuracy of the vehicles).
pub const SEPARATION_TIE_RESOLUTION_M: f64 = 0.01;

/// How far below the bound's separation steps (in metres) the scan of a candidate as late as
/// the bound may stop, metres: a separation that far below `k` steps of
/// [`SEPARATION_TIE_RESOLUTION_M`] has fewer than `k` steps even after rounding (the rounding of
/// distances of a few kilometres is below 1e-12 m), and a micrometre is far below one step.
pub const TIE_STOP_MARGIN_M: f64 = 1e-6;

/// Scale of the total-length term of the tie-break, metres: the fraction
/// `L / (L + TIE_LENGTH_SCALE_M)` increases with the total length `L` and stays below 1, so it
/// never outweighs one step of separation. 1 km keeps the fraction well resolved (far from 0
/// and 1) for the few-kilometre paths of a reconfiguration.
pub const TIE_LENGTH_SCALE_M: f64 = 1000.0;

/// Default upper bound of each turning radius, as a multiple of the vehicle's `R_min`. The
/// radius stretches a short path so that it arrives with the others; a path around a circle
/// of radius `rho` grows by about `2 pi (rho - R_min)` per loop, and four times `R_min`
/// (600 m for the paper's 150 m) lets a path grow by several kilometres, more than the spread
/// of arrival times of any reconfiguration within a few kilometres, while keeping the search
/// box small.
pub const DEFAULT_RHO_MAX_FACTOR: f64 = 4.0;

/// Violation charged for a vehicle that no word of the chosen word set can take to its slot
/// (possible only for word sets without all four CSC words). Larger than any timing violation
/// (seconds) or separation shortfall (metres) of a real case, so such candidates rank last
/// among the infeasible ones.
pub const NO_PATH_VIOLATION: f64 = 1e6;

/// Most halvings of the radius repair's bisection. The repair must hit the radii whose path
/// length lies in `[T v_min, T v_max]`, a band `T (v_max - v_min)` wide (about 300 m in the
/// paper's case); a path grows by at most about `2 pi` metres per metre of radius, so that
/// set is some 50 m of radius wide, and 12 halvings of a 450 m range reach 0.1 m, far below it.
pub const STRETCH_BISECTIONS: usize = 12;

/// Assumed bound of the growth of a Dubins path's length with its turning radius where the
/// length is continuous, metres per metre: the radius repair's early stop. A path of total
/// turn `theta` and straight `d` has length `rho theta + d`; on most of the parameter space
/// `|dl / d rho|` stays below about 15 (in 200,000 random queries, 99.6 % of the continuous
/// slopes were below 15 and the largest 88, next to a tangency). Once a bracket `[lo, hi]` is
/// so narrow that neither end's length can reach the band of lengths that arrive at T moving
/// at this slope, the bracket holds the jump where the shortest path gains a loop (`2 pi rho`
/// longer) and the bisection would converge on it without a hit; the repair stops there. Not
/// a proof (a steeper piece could still reach the band): the repair is a heuristic either way
/// (module docs), and on the paper's two cases no early stop changes a repair's outcome
/// (checked by running the remaining bisection after each of the early stops of a whole plan:
/// none found a radius). It saves six of the thirteen queries of a failing repair.
pub const STRETCH_SLOPE_BOUND: f64 = 25.0;

/// Most steps of one radius fit of [`PlacementFit::fit`]: every step shrinks the bracket by at
/// least a tenth and every third one halves it, so 72 steps shrink a few hundred metres of
/// radius by more than 2^24 * 0.9^48 (below a micrometre), where a bracket that still
/// straddles the window holds a jump of the length (a loop gained), not a steep piece. The fit
/// stops before, at a bracket of [`JUMP_BRACKET_M`].
pub const FIT_BISECTIONS: usize = 72;

/// How close to its aim a stretched vehicle's latest arrival must come under the common aims
/// ([`FitAim::common`]), as a fraction of its window's width at T, `T (v_max / v_min - 1)`: a
/// twentieth keeps the fit's aims (the least stretch, the middle, near full speed) distinct
/// while stopping the bisection after a few halvings.
pub const FIT_AIM_TOLERANCE: f64 = 0.05;

/// How far past one loiter of `R_min` the fit aims a vehicle's elongated length
/// ([`PlacementFit::fit`]), metres: a micrometre, so that the rounding of `T v` stays on the
/// loiter's side of its least extra length.
const LOITER_MARGIN_M: f64 = 1e-6;

/// Most rounds of the fit's search of T: each round either fits every vehicle or raises T past
/// a jump of some vehicle's length; a jump moves T by a loop (seconds), and more than a few
/// rounds mean lengths that jump again and again, where the placement is given up.
pub const FIT_ROUNDS: usize = 16;

/// Everything the objective computes for one candidate: what a [`crate::plan::Plan`] reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The full placement vector (pinned values included).
    pub placement: Vec<f64>,
    /// The slot poses, indexed by slot.
    pub slots: Vec<Pose>,
    /// The slot of each vehicle.
    pub assignment: Vec<usize>,
    /// The path of each vehicle (with the chosen word set; when no word of the set joins the
    /// poses, the shortest path of the full set, and the candidate is infeasible).
    pub paths: Vec<PlannedPath>,
    /// Whether each vehicle has a path of the chosen word set.
    pub has_path: Vec<bool>,
    /// The elongation of each vehicle's path, when it flies one ([`crate::elongation`]).
    pub extensions: Vec<Option<Extension>>,
    /// Arrival window of each vehicle, seconds.
    pub windows_s: Vec<[f64; 2]>,
    /// Forming time T, seconds (exact, not rounded).
    pub formation_time_s: f64,
    /// Constant speed of each vehicle, `l_i / T`, m/s.
    pub speeds_mps: Vec<f64>,
    /// Sum of the window violations, seconds.
    pub speed_violation_s: f64,
    /// Closest approach (`None` for a single vehicle, or when not computed).
    pub separation: Option<MinSeparation>,
    /// The fitness.
    pub fitness: Fitness,
}

/// The placement of a decision vector and the slot poses it gives.
struct Candidate {
    /// The full placement vector (pinned values included).
    placement: Vec<f64>,
    /// The slot poses, indexed by slot.
    slots: Vec<Pose>,
}

/// Most slot swaps of the bottleneck refinement of the CAPT assignment. Each swap lowers the
/// earliest arrival of the latest vehicle; on the circle-to-circle swarms of 10 to 200
/// vehicles a handful suffice, and each costs up to `2 (n - 1)` path queries (fewer after
/// the straight-line pruning), so 16 bounds the work at a few thousand queries per candidate.
pub const BOTTLENECK_SWAPS: usize = 16;

/// Most slot swaps of the conflict repair. Each is a full evaluation of the candidate
/// (timing and an exact separation scan); the repair stops at the first swap that does not
/// lower the violation, so the bound only matters for long runs of improving swaps, and 8
/// keeps a repaired candidate within ten evaluations.
pub const CONFLICT_REPAIR_SWAPS: usize = 8;

/// A forming time this far past the end of a vehicle's window is not a violation, seconds: an
/// elongated path has the length `T v_min` exactly, and its window `[l / v_max, l / v_min]`
/// then ends at T up to the rounding of the division (about 1e-14 s). A nanosecond is 20 nm
/// of flight at 20 m/s.
pub const WINDOW_TOLERANCE_S: f64 = 1e-9;

impl Evaluation {
    /// Length of vehicle `i`'s path, its elongation included, metres.
    pub fn length_m(&self, i: usize) -> f64 {
        self.paths[i].length() + self.extensions[i].map_or(0.0, |e| e.added_length_m())
    }
}

/// What [`ReconfigurationObjective::arrivals`] gives: per vehicle its path, whether the word
/// set has it and its window, and the latest earliest arrival `T`.
struct Arrivals {
    paths: Vec<PlannedPath>,
    has_path: Vec<bool>,
    windows_s: Vec<[f64; 2]>,
    t: f64,
}

/// The objective of the reconfiguration problem, docs/model.md (13).
#[derive(Debug)]
pub struct ReconfigurationObjective<'a> {
    problem: &'a Problem,
    template: Vec<f64>,
    free: Vec<usize>,
    space: SearchSpace,
    /// The separation the candidates must keep: `d_min` plus the margin of
    /// [`ReconfigurationObjective::with_separation_margin_m`].
    d_min_m: f64,
    /// The slot assignment rule: the problem's, or that of
    /// [`ReconfigurationObjective::with_assignment`].
    assignment: SlotAssignment,
    /// The optimal assignments of the last placements seen ([`ASSIGNMENT_CACHE_ENTRIES`]):
    /// a pure function of the placement, so the cache changes no result.
    assignment_cache: Mutex<AssignmentCache>,
}

/// Placements whose optimal assignment the objective keeps: a placement search fits and then
/// evaluates each placement, a few times over, after screening a few dozen others; 64 keeps
/// them all between the two (at 1,000 vehicles 64 x 8 kB, half a megabyte).
pub const ASSIGNMENT_CACHE_ENTRIES: usize = 64;

/// The optimal assignments of recent placements, first in first out.
#[derive(Debug, Default)]
struct AssignmentCache {
    /// (placement bits, assignment, Dubins queries its computation took).
    entries: Vec<(Vec<u64>, Vec<usize>, usize)>,
    /// The entry replaced next once the cache is full.
    next: usize,
}

impl<'a> ReconfigurationObjective<'a> {
    /// The objective of a validated problem.
    ///
    /// # Errors
    /// [`CoreError`] when the problem does not validate ([`Problem::validate`], which also
    /// refuses a `rho_max_m` below a vehicle's `R_min`).
    pub fn new(problem: &'a Problem) -> Result<Self, CoreError> {
        problem.validate()?;
        let vars = problem.target.variables();
        let mut template = Vec::with_capacity(vars.len());
        let mut free = Vec::new();
        let (mut lower, mut upper, mut periodic) = (Vec::new(), Vec::new(), Vec::new());
        for (k, v) in vars.iter().enumerate() {
            match v.pinned {
                Some(p) => template.push(p),
                None => {
                    template.push(v.lower);
                    free.push(k);
                    lower.push(v.lower);
                    upper.push(v.upper);
                    periodic.push(v.periodic);
                }
            }
        }
        // Problem::validate has checked that every rho_max is at least its R_min.
        for (i, veh) in problem.vehicles.iter().enumerate() {
            lower.push(veh.r_min_m);
            upper.push(rho_max_m(problem, i));
            periodic.push(false);
        }
        // The radii start at R_min (the shortest paths) for optimisers that start at a point.
        let radii_start_low = (0..lower.len()).map(|d| d >= free.len()).collect();
        let space = SearchSpace::new(lower, upper, periodic)?.with_start_at_lower(radii_start_low)?;
        Ok(ReconfigurationObjective {
            problem,
            template,
            free,
            space,
            d_min_m: problem.options.d_min_m,
            assignment: problem.options.assignment,
            assignment_cache: Mutex::new(AssignmentCache::default()),
        })
    }

    /// The objective demanding `margin_m` more separation than the problem's `d_min`: the
    /// planner's way to keep `d_min` when the vehicles fly speed profiles instead of the
    /// constant speeds the search assumes ([`crate::planner::Planner::plan`]).
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] when `margin_m` is negative or not finite.
    pub fn with_separation_margin_m(mut self, margin_m: f64) -> Result<Self, CoreError> {
        if !(margin_m.is_finite() && margin_m >= 0.0) {
            return Err(CoreError::invalid(
                "separation_margin_m",
                margin_m,
                "must be finite and >= 0",
            ));
        }
        self.d_min_m = self.problem.options.d_min_m + margin_m;
        Ok(self)
    }

    /// The same objective under the slot assignment rule `assignment` instead of the
    /// problem's (the planner's floor of `optimal` is the search under `fixed`).
    pub fn with_assignment(mut self, assignment: SlotAssignment) -> Self {
        self.assignment = assignment;
        self
    }

    /// The search box: free placement variables, then `rho_i` in `[R_min_i, rho_max]`.
    pub fn search_space(&self) -> &SearchSpace {
        &self.space
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        self.problem
    }

    /// Number of free placement variables (the first entries of a decision vector).
    pub fn placement_dimension(&self) -> usize {
        self.free.len()
    }

    fn placement_of(&self, x: &[f64]) -> Vec<f64> {
        let mut p = self.template.clone();
        for (k, &idx) in self.free.iter().enumerate() {
            p[idx] = x[k];
        }
        p
    }

    /// Shortest path of vehicle `i` to `slot` with radius `rho`, and whether the word set has
    /// one.
    fn path_to(&self, i: usize, slot: Pose, rho: f64) -> (PlannedPath, bool) {
        let vehicle = &self.problem.vehicles[i];
        let start = vehicle.start;
        let family = &self.problem.options.path_family;
        match family.shortest_in(vehicle, start, slot, rho, self.problem.options.words) {
            Ok(p) => (p, true),
            Err(_) => match family.shortest_in(vehicle, start, slot, rho, WordSet::ALL) {
                Ok(p) => (p, false),
                // Unreachable for validated, finite inputs; a degenerate stand-in keeps the
                // evaluation total (and the candidate infeasible).
                Err(_) => (unreachable_path(start, rho), false),
            },
        }
    }

    /// The optimal assignment for these slots and radii (module docs of
    /// [`crate::assignment`]): the CAPT assignment (least sum of squared start-to-slot
    /// distances), then at most [`BOTTLENECK_SWAPS`] pairwise swaps that lower the latest
    /// earliest arrival ([`refine_bottleneck`]; a pair whose straight-line distance at `v_max`
    /// already arrives after the latest vehicle gets no path computed).
    /// Also returns the number of Dubins queries it made.
    fn optimal_assignment(&self, slots: &[Pose], radii: &[f64]) -> (Vec<usize>, usize) {
        let vehicles = &self.problem.vehicles;
        let n = vehicles.len();
        let starts: Vec<[f64; 2]> = vehicles.iter().map(|v| [v.start.x, v.start.y]).collect();
        let slot_xy: Vec<[f64; 2]> = slots.iter().map(|p| [p.x, p.y]).collect();
        let Some(mut assignment) = capt_assignment(&starts, &slot_xy) else {
            return ((0..n).collect(), 0);
        };
        let queries = std::cell::Cell::new(0usize);
        let earliest_s = |i: usize, j: usize| {
            queries.set(queries.get() + 1);
            let (p, ok) = self.path_to(i, slots[j], radii[i]);
            if ok {
                arrival_window_s(self.problem, i, &p)[0]
            } else {
                f64::NAN
            }
        };
        // No path is shorter than the distance and no speed above v_max.
        let straight_s = |i: usize, j: usize| {
            let (dx, dy) = (slot_xy[j][0] - starts[i][0], slot_xy[j][1] - starts[i][1]);
            dx.hypot(dy) / vehicles[i].v_max_mps
        };
        refine_bottleneck(&mut assignment, earliest_s, straight_s, BOTTLENECK_SWAPS);
        (assignment, queries.get())
    }

    /// The optimal assignment of the placement `placement` (the full vector) whose slots are
    /// `slots`: [`Self::optimal_assignment`] with every vehicle at its `R_min`, so that the
    /// bottleneck refinement works on the earliest arrivals. It depends on the placement
    /// alone, not on the candidate's radii: the placement-level reduction
    /// ([`crate::placement_fit`]) fits the radii to this assignment, and the evaluation of the
    /// fitted candidate uses the same one. Kept for the last [`ASSIGNMENT_CACHE_ENTRIES`]
    /// placements; the Dubins queries returned are those of its computation, hit or miss, so
    /// that the evaluation counts do not depend on which thread computed it first.
    fn placement_assignment(&self, placement: &[f64], slots: &[Pose]) -> (Vec<usize>, usize) {
        let key: Vec<u64> = placement.iter().map(|v| v.to_bits()).collect();
        {
            let cache = self.assignment_cache.lock().unwrap_or_else(|e| e.into_inner());
            if let Some((_, a, q)) = cache.entries.iter().find(|(k, _, _)| *k == key) {
                return (a.clone(), *q);
            }
        }
        let radii: Vec<f64> = self.problem.vehicles.iter().map(|v| v.r_min_m).collect();
        let (assignment, queries) = self.optimal_assignment(slots, &radii);
        let mut cache = self.assignment_cache.lock().unwrap_or_else(|e| e.into_inner());
        if !cache.entries.iter().any(|(k, _, _)| *k == key) {
            let entry = (key, assignment.clone(), queries);
            if cache.entries.len() < ASSIGNMENT_CACHE_ENTRIES {
                cache.entries.push(entry);
            } else {
                let next = cache.next;
                cache.entries[next] = entry;
                cache.next = (next + 1) % ASSIGNMENT_CACHE_ENTRIES;
            }
        }
        (assignment, queries)
    }

    /// Radius repair of a vehicle whose path is too short to arrive as late as `t` (its window
    /// ends before `t`): a radius in `(rho, rho_max]` whose window contains `t`, with its path
    /// and window, found by bisection between the too-short `rho` (path length `length_m`)
    /// and `rho_max` (when the path at `rho_max` is too long; at most [`STRETCH_BISECTIONS`]
    /// halvings, fewer when [`STRETCH_SLOPE_BOUND`] says that the bracket holds only a jump). `None` when the
    /// path at `rho_max` is still too short or the bisection finds no such radius: the
    /// candidate then stays infeasible. Bisection assumes the length grows with the radius
    /// between the two ends, as it does for the stretched paths of a reconfiguration (loops of
    /// radius `rho`); where it does not, the repair may miss and the optimiser's own radii
    /// still cover the box.
    fn stretch(
        &self,
        i: usize,
        slot: Pose,
        rho: f64,
        length_m: f64,
        t: f64,
    ) -> Option<(PlannedPath, [f64; 2])> {
        let k = self.free.len();
        let try_radius = |r: f64| {
            let (p, ok) = self.path_to(i, slot, r);
            let w = arrival_window_s(self.problem, i, &p);
            (ok, p, w)
        };
        let (mut lo, mut hi) = (rho, self.space.upper[k + i]);
        if hi <= lo {
            return None;
        }
        let (ok, p, w) = try_radius(hi);
        if !ok || w[1] < t {
            return None;
        }
        if w[0] <= t {
            return Some((p, w));
        }
        // The lengths that arrive at t at a constant speed (docs/model.md (4)); under the profile
        // model the window is not a length band and the bisection runs in full.
        let vehicle = &self.problem.vehicles[i];
        let band_m = (self.problem.options.speed_model == SpeedModel::Constant).then_some({
            let r = self.problem.options.speed_reserve_mps;
            [t * (vehicle.v_min_mps + r), t * (vehicle.v_max_mps - r)]
        });
        let (mut length_lo, mut length_hi) = (length_m, p.length());
        for _ in 0..STRETCH_BISECTIONS {
            if let Some([band_lo, band_hi]) = band_m {
                let reach = STRETCH_SLOPE_BOUND * (hi - lo);
                if length_lo + reach < band_lo && length_hi - reach > band_hi {
                    return None;
                }
            }
            let mid = 0.5 * (lo + hi);
            let (ok, p, w) = try_radius(mid);
            if !ok {
                return None;
            }
            if w[1] < t {
                lo = mid;
                length_lo = p.length();
            } else if w[0] > t {
                hi = mid;
                length_hi = p.length();
            } else {
                return Some((p, w));
            }
        }
        None
    }

    /// The placement and slot poses of a decision vector (NaN poses when the formation
    /// rejects the placement: such a candidate is never feasible).
    fn candidate_of(&self, x: &[f64]) -> Candidate {
        let n = self.problem.vehicles.len();
        let placement = self.placement_of(x);
        let slots = match self.problem.target.slots(&placement, n) {
            Ok(s) => s,
            Err(_) => vec![Pose::new(f64::NAN, f64::NAN, 0.0); n],
        };
        Candidate { placement, slots }
    }

    /// The timing part of a candidate under `assignment` (no separation yet); the radius
    /// repair is skipped when the forming time alone loses to a feasible `bound`.
    fn timing(
        &self,
        c: &Candidate,
        radii: &[f64],
        assignment: Vec<usize>,
        bound: Option<&Fitness>,
    ) -> Evaluation {
        let n = self.problem.vehicles.len();
        let slots = &c.slots;
        // In wind the paths are planned in the air frame to the slots' air-frame targets at T,
        // and T is found with them (docs/model.md (23)-(24)); in calm air the targets are the slots.
        let wind = self.problem.options.wind;
        let (air_targets, arrivals, wind_failed) = if wind.is_calm() {
            (None, self.arrivals(slots, radii, &assignment), false)
        } else {
            self.arrivals_in_wind(slots, radii, &assignment, wind)
        };
        let targets = air_targets.as_deref().unwrap_or(slots);
        let Arrivals {
            mut paths,
            has_path,
            mut windows_s,
            t,
        } = arrivals;
        let value = (t / T_TIE_RESOLUTION_S).round() * T_TIE_RESOLUTION_S;
        // Against a feasible bound only a feasible candidate no later than the bound can win:
        // the repair cannot change T or give a path to a vehicle without one, so it is
        // skipped when either already loses, and it stops at the first vehicle it cannot
        // repair (the candidate then stays infeasible whatever the others get).
        let needs_feasible = bound.is_some_and(Fitness::is_feasible);
        let hopeless =
            needs_feasible && (bound.is_some_and(|b| value > b.value) || has_path.contains(&false));
        // A fixed-speed vehicle (v_min = v_max: its window is a single time, which the radius
        // repair cannot hit) flies its path elongated to exactly T v under the constant speed
        // model (crate::elongation).
        let constant = self.problem.options.speed_model == SpeedModel::Constant;
        let mut extensions: Vec<Option<Extension>> = vec![None; n];
        for i in 0..n {
            if hopeless {
                break;
            }
            if has_path[i] && windows_s[i][1] < t {
                let vehicle = &self.problem.vehicles[i];
                let fixed_speed = constant && vehicle.v_min_mps == vehicle.v_max_mps;
                let stretchable = !fixed_speed;
                let stretched = if stretchable {
                    self.stretch(i, targets[assignment[i]], radii[i], paths[i].length(), t)
                } else {
                    None
                };
                if let Some((p, w)) = stretched {
                    paths[i] = p;
                    windows_s[i] = w;
                    continue;
                }
                // Only Dubins paths are elongated (the clothoid family refuses fixed-speed
                // vehicles, crate::path_family).
                // A vehicle whose radius cannot reach T is elongated too under the fallback
                // rule, to the least length that arrives at T.
                let elongates = fixed_speed || self.elongation_fallback();
                let elongated = (elongates && t.is_finite())
                    .then(|| paths[i].as_dubins())
                    .flatten()
                    .and_then(|base| self.elongated_to(i, base, t));
                match elongated {
                    Some(e) => {
                        let length_m = paths[i].length() + e.extension.map_or(0.0, |x| x.added_length_m());
                        extensions[i] = e.extension;
                        windows_s[i] = constant_speed_window_with_reserve_s(
                            vehicle,
                            length_m,
                            self.problem.options.speed_reserve_mps,
                        );
                    }
                    None if needs_feasible => break,
                    None => {}
                }
            }
        }
        let mut violation = if wind_failed { NO_PATH_VIOLATION } else { 0.0 };
        for (w, ok) in windows_s.iter().zip(&has_path) {
            violation += (t - w[1] - WINDOW_TOLERANCE_S).max(0.0);
            if !ok {
                violation += NO_PATH_VIOLATION;
            }
        }
        let speeds_mps = (0..n)
            .map(|i| {
                let length_m = paths[i].length() + extensions[i].map_or(0.0, |x| x.added_length_m());
                if t > 0.0 {
                    length_m / t
                } else {
                    0.0
                }
            })
            .collect();
        Evaluation {
            placement: c.placement.clone(),
            slots: c.slots.clone(),
            assignment,
            paths,
            has_path,
            extensions,
            windows_s,
            formation_time_s: t,
            speeds_mps,
            speed_violation_s: violation,
            separation: None,
            fitness: Fitness {
                value,
                violation,
                tie_break: 0.0,
            },
        }
    }

    /// The paths, windows and latest earliest arrival under `assignment` for the targets
    /// `targets` (the slots in calm air, their air-frame targets in wind).
    fn arrivals(&self, targets: &[Pose], radii: &[f64], assignment: &[usize]) -> Arrivals {
        let n = self.problem.vehicles.len();
        let mut paths = Vec::with_capacity(n);
        let mut has_path = Vec::with_capacity(n);
        let mut windows_s = Vec::with_capacity(n);
        for i in 0..n {
            let (p, ok) = self.path_to(i, targets[assignment[i]], radii[i]);
            // A stand-in path (no usable path) arrives never: an infinite window makes T
            // infinite, where its NaN window would be skipped by the maximum below.
            windows_s.push(if p.length().is_finite() {
                arrival_window_s(self.problem, i, &p)
            } else {
                [f64::INFINITY, f64::INFINITY]
            });
            paths.push(p);
            has_path.push(ok);
        }
        let t = windows_s.iter().map(|w| w[0]).fold(0.0, f64::max);
        Arrivals {
            paths,
            has_path,
            windows_s,
            t,
        }
    }

    /// [`Self::arrivals`] in `wind`: the forming time `T` and the air-frame targets `G - W T`
    /// found together ([`forming_time_search`], docs/model.md (24)) under the given
    /// assignment, with `T` the search's answer (every vehicle can arrive by it). When the
    /// search fails, the calm-air arrivals and a flag that makes the candidate infeasible.
    fn arrivals_in_wind(
        &self,
        slots: &[Pose],
        radii: &[f64],
        assignment: &[usize],
        wind: Wind,
    ) -> (Option<Vec<Pose>>, Arrivals, bool) {
        let air = |t: f64| -> Vec<Pose> { slots.iter().map(|g| wind.air_target(*g, t)).collect() };
        let latest = |t: f64| self.arrivals(&air(t), radii, assignment).t;
        match forming_time_search(latest, latest(0.0)) {
            Ok((t, _)) => {
                let targets = air(t);
                let mut a = self.arrivals(&targets, radii, assignment);
                a.t = t;
                (Some(targets), a, false)
            }
            Err(_) => (None, self.arrivals(slots, radii, assignment), true),
        }
    }

    /// Adds the separation to a timed candidate, the scan stopping early below `stop_below_m`
    /// and its certificate refined where it is below `need_m` (`0.0` and infinity: the exact
    /// minimum, certified to [`crate::separation::SEPARATION_CERTIFICATE_TOL_M`]).
    fn add_separation(&self, e: &mut Evaluation, stop_below_m: f64, need_m: f64) {
        if e.paths.iter().any(|p| !p.length().is_finite()) {
            // A stand-in path (no usable path for a vehicle): no separation to scan, and the
            // candidate cannot be a plan.
            e.separation = None;
            e.fitness.violation = f64::INFINITY;
            return;
        }
        let dubins: Option<Vec<&DubinsPath>> = if e.extensions.iter().all(Option::is_none) {
            e.paths.iter().map(PlannedPath::as_dubins).collect()
        } else {
            None
        };
        e.separation = if let Some(dubins) = dubins {
            let tracks: Vec<PreparedTrack> = dubins
                .into_iter()
                .zip(&e.speeds_mps)
                .map(|(path, &speed_mps)| PreparedTrack::new(path, speed_mps))
                .collect();
            min_separation_certified_until(&tracks, e.formation_time_s, stop_below_m, need_m)
        } else {
            // Elongated or clothoid paths: their segments.
            let tracks: Vec<SegmentTrack> = (0..e.paths.len())
                .map(|i| {
                    let path = e.paths[i].clone().with_extension(e.extensions[i]);
                    SegmentTrack::new(&path, e.speeds_mps[i])
                })
                .collect();
            min_separation_certified_until(&tracks, e.formation_time_s, stop_below_m, need_m)
        };
        let d_min = self.d_min_m;
        let total_length: f64 = (0..e.paths.len()).map(|i| e.length_m(i)).sum();
        let (shortfall, steps) = match e.separation {
            // Feasible only when the separation is proven: the certified lower bound.
            Some(s) => (
                (d_min - s.lower_bound_m).max(0.0),
                (s.distance_m / SEPARATION_TIE_RESOLUTION_M).floor(),
            ),
            None => (0.0, 0.0),
        };
        e.fitness.violation = e.speed_violation_s + shortfall;
        e.fitness.tie_break = -steps + total_length / (total_length + TIE_LENGTH_SCALE_M);
        if !e.fitness.violation.is_finite() || !e.fitness.tie_break.is_finite() {
            e.fitness.value = f64::NAN;
        }
    }

    /// Times `assignment` and, unless the timing alone shows that it cannot beat `bound`
    /// (`None` then), scans its separation; the scan stops early once `bound` is out of reach,
    /// so the separation of the evaluation is exact only against no bound, and its fitness
    /// exact whenever it beats `bound`. The evaluation is returned whether or not it beats
    /// `bound`.
    fn assess(
        &self,
        c: &Candidate,
        radii: &[f64],
        assignment: Vec<usize>,
        bound: Option<&Fitness>,
    ) -> Option<Evaluation> {
        let mut e = self.timing(c, radii, assignment, bound);
        // The level below which the scan may stop, and the one below which its certificate
        // is refined.
        let (stop_below_m, need_m) = match bound {
            None => (0.0, f64::INFINITY),
            Some(b) if b.is_feasible() => {
                // Must be feasible and no later than the bound.
                if e.speed_violation_s > 0.0 || e.fitness.value > b.value {
                    return None;
                }
                let level = if e.fitness.value == b.value {
                    // As late as the bound: only as many separation steps as the bound's can
                    // win the tie-break (module docs), so the scan may stop below them.
                    let bound_steps = -b.tie_break.floor();
                    self.d_min_m
                        .max(bound_steps * SEPARATION_TIE_RESOLUTION_M - TIE_STOP_MARGIN_M)
                } else {
                    self.d_min_m
                };
                (level, level)
            }
            Some(b) => {
                // The separation shortfall only adds to the violation.
                if e.speed_violation_s > b.violation {
                    return None;
                }
                // A separation below `d_min - (b.violation - speed violation)` leaves a
                // violation above the bound's, so the scan may stop there (the candidate then
                // has the whole `d_min` as shortfall and loses); the certificate stays tight
                // above it, so that the violation of a candidate that is not stopped is exact.
                let level = (self.d_min_m - (b.violation - e.speed_violation_s)).max(0.0);
                (level, f64::INFINITY)
            }
        };
        self.add_separation(&mut e, stop_below_m, need_m);
        Some(e)
    }

    /// Whether the only violation of `e` is a separation shortfall (what the conflict repair
    /// can mend).
    fn separation_conflict(&self, e: &Evaluation) -> bool {
        e.speed_violation_s == 0.0
            && e.fitness.violation > 0.0
            && e.separation.is_some_and(|s| s.distance_m < self.d_min_m)
    }

    /// The conflict repair: while the only violation is a separation shortfall, swaps the
    /// slots of the pair at the closest approach and keeps the swap when it lowers the
    /// violation; at most [`CONFLICT_REPAIR_SWAPS`] swaps, and it stops at the first swap
    /// that does not lower the violation. Each swap is a full evaluation (exact separation).
    fn repair_conflicts(&self, c: &Candidate, radii: &[f64], mut e: Evaluation) -> Evaluation {
        if !self.separation_conflict(&e) {
            return e;
        }
        // The scan may have stopped at the first pair below d_min: the exact minimum and pair.
        self.add_separation(&mut e, 0.0, f64::INFINITY);
        for _ in 0..CONFLICT_REPAIR_SWAPS {
            let Some(s) = e.separation.filter(|_| self.separation_conflict(&e)) else {
                break;
            };
            let mut swapped = e.assignment.clone();
            swapped.swap(s.pair[0], s.pair[1]);
            let mut t = self.timing(c, radii, swapped, None);
            if t.speed_violation_s >= e.fitness.violation {
                break;
            }
            self.add_separation(&mut t, 0.0, f64::INFINITY);
            if t.fitness.violation < e.fitness.violation {
                e = t;
            } else {
                break;
            }
        }
        e
    }

    /// The evaluation of decision vector `x` (of the right dimension) under the problem's
    /// assignment rule, or `None` when it provably does not beat `bound`.
    ///
    /// `fixed`: vehicle i takes slot i. `optimal`: the CAPT assignment refined by bottleneck
    /// swaps at `R_min`, a function of the placement alone
    /// ([`ReconfigurationObjective::placement_assignment`]), then the conflict repair
    /// ([`ReconfigurationObjective::repair_conflicts`]); the fixed assignment is evaluated
    /// too, and the better of the two by the feasibility rules is the candidate's (the fixed
    /// one on a tie only if it is strictly better). So at every point the `optimal`
    /// candidate is at least as good as the `fixed` one.
    fn evaluate_with(&self, x: &[f64], bound: Option<&Fitness>) -> Option<Evaluation> {
        let n = self.problem.vehicles.len();
        let k = self.free.len();
        let radii = &x[k..k + n];
        let c = self.candidate_of(x);
        let identity: Vec<usize> = (0..n).collect();
        let beats = |e: &Evaluation, b: Option<&Fitness>| b.is_none_or(|b| e.fitness.better_than(b));
        match self.assignment {
            SlotAssignment::Fixed => self
                .assess(&c, radii, identity, bound)
                .filter(|e| beats(e, bound)),
            SlotAssignment::Optimal => {
                let (optimal, _) = self.placement_assignment(&c.placement, &c.slots);
                // Starting from the identity, the repair only keeps improvements over it.
                let same = optimal == identity;
                // The conflict repair can move T either way (a swap changes two paths), so the
                // candidate it starts from is not pruned by a feasible bound's T: against such a
                // bound it is assessed as against one as late as can be, which still stops the
                // scan below `d_min` (a conflict, which the repair rescans exactly).
                let repair_bound = bound.map(|b| {
                    if b.is_feasible() {
                        Fitness {
                            value: f64::INFINITY,
                            ..*b
                        }
                    } else {
                        *b
                    }
                });
                let mut best = self
                    .assess(&c, radii, optimal, repair_bound.as_ref())
                    .map(|e| self.repair_conflicts(&c, radii, e))
                    .filter(|e| beats(e, bound));
                if !same {
                    let against = best.as_ref().map(|e| &e.fitness).or(bound);
                    if let Some(e) = self
                        .assess(&c, radii, identity, against)
                        .filter(|e| beats(e, against))
                    {
                        best = Some(e);
                    }
                }
                best
            }
        }
    }

    /// The full evaluation of a candidate: timing, paths and the true minimum separation.
    ///
    /// # Errors
    /// [`CoreError::Dimension`] when `x` does not match [`Objective::dimension`].
    pub fn evaluation(&self, x: &[f64]) -> Result<Evaluation, CoreError> {
        self.check_dimension(x)?;
        Ok(self
            .evaluate_with(x, None)
            .expect("without a bound every candidate is evaluated"))
    }

    fn check_dimension(&self, x: &[f64]) -> Result<(), CoreError> {
        if x.len() != self.dimension() {
            return Err(CoreError::Dimension {
                field: "x".into(),
                expected: self.dimension(),
                got: x.len(),
            });
        }
        Ok(())
    }
}

/// What one vehicle's radius fit aims at ([`FitAim`] seen by one vehicle).
#[derive(Debug, Clone, Copy)]
struct VehicleAim {
    /// Its window fraction ([`FitAim::fraction_of`]).
    fraction: f64,
    /// [`FitAim::tolerance`].
    tolerance: f64,
    /// [`FitAim::elongate`].
    elongate: bool,
    /// It sets the forming time: its earliest arrival aimed at T itself.
    critical: bool,
    /// The radius to stay near ([`FitAim::near_radii_m`]).
    near_m: Option<f64>,
    /// [`FitAim::loiter`].
    loiter: bool,
}

/// The outcome of fitting one vehicle's radius to a forming time.
#[derive(Debug, Clone, Copy)]
enum VehicleFit {
    /// A radius whose window holds the time.
    Radius(f64),
    /// The length jumps over the window: the earliest time this vehicle can arrive past the
    /// jump, seconds.
    LaterThan(f64),
    /// Even the largest radius arrives too early.
    TooShort,
    /// A radius whose path is short of the time, elongated by the evaluation
    /// ([`FitAim::elongate`]).
    Elongated(f64),
}

impl ReconfigurationObjective<'_> {
    /// The rounds of [`PlacementFit::fit`] at `placement`: every vehicle's radius fitted at a
    /// forming time by `vehicle_fit(i, t, fraction, sets_t)`, T raised past a jump of some
    /// vehicle's length until every vehicle fits, one is too short, or [`FIT_ROUNDS`] pass
    /// (its `dubins_queries` left at 0, for the caller to count).
    fn fit_rounds(
        &self,
        placement: &[f64],
        earliest: &EarliestArrivals,
        aim: &FitAim<'_>,
        mut vehicle_fit: impl FnMut(usize, f64, f64, bool) -> VehicleFit,
    ) -> FittedPlacement {
        let n = self.problem.vehicles.len();
        let mut t = earliest.latest_s.max(aim.not_before_s);
        let none = |t: f64| FittedPlacement {
            x: None,
            formation_time_s: t,
            dubins_queries: 0,
            elongated: false,
        };
        if !t.is_finite() || earliest.slots.len() != n {
            return none(f64::INFINITY);
        }
        // The vehicle that sets the earliest T: stretched to a later aim at full speed.
        let critical = (0..n)
            .max_by(|&a, &b| earliest.windows_s[a][0].total_cmp(&earliest.windows_s[b][0]))
            .unwrap_or(0);
        for _ in 0..FIT_ROUNDS {
            let mut radii = Vec::with_capacity(n);
            let mut elongated = false;
            let mut later = t;
            for i in 0..n {
                // The latest vehicle sets T when T is later than every earliest arrival.
                // With one fraction per vehicle none is singled out (FitAim::vehicle_fractions).
                let sets_t = i == critical
                    && aim.vehicle_fractions.is_none()
                    && t > earliest.latest_s + 0.5 * T_TIE_RESOLUTION_S;
                match vehicle_fit(i, t, aim.fraction_of(i), sets_t) {
                    VehicleFit::Radius(r) => radii.push(r),
                    VehicleFit::Elongated(r) => {
                        elongated = true;
                        radii.push(r);
                    }
                    VehicleFit::LaterThan(t_i) => later = later.max(t_i),
                    VehicleFit::TooShort => return none(t),
                }
            }
            if radii.len() == n {
                let mut x = placement.to_vec();
                x.extend(radii);
                return FittedPlacement {
                    x: Some(x),
                    formation_time_s: t,
                    dubins_queries: 0,
                    elongated,
                };
            }
            if later <= t {
                // A jump that does not move T: give up rather than loop.
                break;
            }
            t = later;
        }
        none(t)
    }

    /// One round of [`PlacementFit::fit`] for vehicle `i` at the forming time `t`: its radius
    /// for the window fraction `fraction` of `aim` (`sets_t`: the vehicle stretched to arrive
    /// at `t` at full speed, the critical one of a common aim), from `earliest`'s slot and
    /// window at `R_min`.
    #[allow(
        clippy::too_many_arguments,
        reason = "one round of the fit's state, passed as is"
    )]
    fn fit_vehicle_at(
        &self,
        i: usize,
        earliest: &EarliestArrivals,
        t: f64,
        fraction: f64,
        sets_t: bool,
        aim: &FitAim<'_>,
        queries: &mut usize,
    ) -> VehicleFit {
        let slot = earliest.slots[earliest.assignment[i]];
        let w = earliest.windows_s[i];
        let vehicle = &self.problem.vehicles[i];
        // A fixed-speed vehicle keeps R_min: its window is the single time l / v, which no
        // radius hits exactly, and the evaluation elongates its path to exactly T v
        // (crate::elongation) whenever it can arrive by T.
        let fixed_speed = self.problem.options.speed_model == SpeedModel::Constant
            && vehicle.v_min_mps == vehicle.v_max_mps;
        let near_m = aim.near_radius_of(i);
        let keeps_r_min = (fixed_speed && w[0] <= t + 0.5 * T_TIE_RESOLUTION_S)
            || (!sets_t && w[0] <= t && w[1] >= t && fraction <= 0.0 && near_m.is_none());
        if keeps_r_min {
            return VehicleFit::Radius(vehicle.r_min_m);
        }
        let vehicle_aim = VehicleAim {
            fraction,
            tolerance: aim.tolerance,
            elongate: aim.elongate,
            critical: sets_t,
            near_m,
            loiter: aim.loiter,
        };
        self.fit_vehicle(i, slot, t, vehicle_aim, queries)
    }

    /// The window of vehicle `i` to `slot` with radius `rho`, `None` when the word set has no
    /// path.
    fn window_at(&self, i: usize, slot: Pose, rho: f64, queries: &mut usize) -> Option<[f64; 2]> {
        *queries += 1;
        let (p, ok) = self.path_to(i, slot, rho);
        ok.then(|| arrival_window_s(self.problem, i, &p))
    }

    /// The radii within `bounds` where a word of vehicle `i`'s set starts or stops joining its
    /// start to `slot` ([`crate::dubins_existence::existence_radii_m`]): where its shortest length can
    /// jump. Empty for other path families (their lengths have jumps of their own).
    fn word_changes_m(&self, i: usize, slot: Pose, bounds: [f64; 2]) -> Vec<f64> {
        match self.problem.options.path_family {
            PathFamily::Dubins => existence_radii_m(
                self.problem.vehicles[i].start,
                slot,
                self.problem.options.words,
                bounds[0],
                bounds[1],
            ),
            _ => vec![],
        }
    }

    /// Whether a vehicle with a speed range that no radius brings to T is elongated
    /// ([`Elongation::Fallback`], docs/model.md (13b)): under the constant speed model in calm
    /// air (in wind the paths are planned in the air frame, and a trombone flown in gusts
    /// spreads the arrivals beyond the time keeping's reach: radii only there).
    fn elongation_fallback(&self) -> bool {
        let o = &self.problem.options;
        o.elongation == Elongation::Fallback && o.speed_model == SpeedModel::Constant && o.wind.is_calm()
    }

    /// Whether vehicle `i`'s path to `slot` at radius `rho`, too short for `t`, is elongated
    /// to arrive at `t` by the evaluation ([`crate::problem::Elongation::Fallback`]).
    fn elongates_to(&self, i: usize, slot: Pose, rho: f64, t: f64, queries: &mut usize) -> bool {
        if !self.elongation_fallback() {
            return false;
        }
        *queries += 1;
        let (p, ok) = self.path_to(i, slot, rho);
        ok && p
            .as_dubins()
            .and_then(|base| self.elongated_to(i, base, t))
            .is_some()
    }

    /// The earliest time at which vehicle `i`'s path to `slot` at radius `rho`, with a loiter of
    /// `R_min` added (`2 pi R_min` more, [`crate::elongation`], which reaches every extra
    /// length from there up), arrives at its least speed; `None` without a path.
    fn loiter_time_s(&self, i: usize, slot: Pose, rho: f64, queries: &mut usize) -> Option<f64> {
        *queries += 1;
        let (p, ok) = self.path_to(i, slot, rho);
        let vehicle = &self.problem.vehicles[i];
        let length_m = p.length() + std::f64::consts::TAU * vehicle.r_min_m + LOITER_MARGIN_M;
        (ok && length_m.is_finite())
            .then(|| length_m / (vehicle.v_min_mps + self.problem.options.speed_reserve_mps))
    }

    /// Vehicle `i`'s path `base` elongated to the least length that arrives at `t` under the
    /// constant speed model, `t (v_min + r)` (docs/model.md (13b); `r` the speed reserve, 0 for
    /// a fixed-speed vehicle), with arcs of its `R_min`; `None` where no figure reaches it.
    fn elongated_to(&self, i: usize, base: &DubinsPath, t: f64) -> Option<ElongatedPath> {
        let vehicle = &self.problem.vehicles[i];
        let length_m = t * (vehicle.v_min_mps + self.problem.options.speed_reserve_mps);
        elongate(base, vehicle.r_min_m, length_m)
    }

    /// Fits vehicle `i`'s radius so that its window holds `t` (module docs of
    /// [`crate::placement_fit`]): with `critical`, its earliest arrival is aimed at `t` itself
    /// (it sets the forming time, flying at full speed); otherwise its latest arrival at
    /// `t (1 + fraction (v_max / v_min - 1))`, keeping `R_min` when it is long enough already.
    fn fit_vehicle(&self, i: usize, slot: Pose, t: f64, aim: VehicleAim, queries: &mut usize) -> VehicleFit {
        let VehicleAim {
            fraction,
            tolerance,
            elongate,
            critical,
            near_m,
            loiter,
        } = aim;
        let k = self.free.len();
        let (mut lo, mut hi) = (self.space.lower[k + i], self.space.upper[k + i]);
        let (r_lo, r_hi) = (lo, hi);
        // The radii of word changes in the interval, computed once for both searches below.
        let word_changes = OnceCell::new();
        let vehicle = &self.problem.vehicles[i];
        let width_s = t * (vehicle.v_max_mps / vehicle.v_min_mps - 1.0);
        let aim_s = t + fraction.clamp(0.0, 1.0) * width_s;
        let tolerance_s = tolerance * width_s;
        // `long(w)`: the radius is at least as long as aimed; `accept(w)`: its window holds t
        // close enough to the aim.
        let long = |w: [f64; 2]| if critical { w[0] >= t } else { w[1] >= aim_s };
        let accept = |w: [f64; 2]| {
            if critical {
                w[0] >= t && w[0] <= t + 0.5 * T_TIE_RESOLUTION_S
            } else {
                w[0] <= t && w[1] >= t && (w[1] - aim_s).abs() <= tolerance_s
            }
        };
        let holds = |w: [f64; 2]| w[0] <= t + 0.5 * T_TIE_RESOLUTION_S && w[1] >= t;
        if let Some(near) = near_m.filter(|r| *r >= lo && *r <= hi) {
            let aimed = |w: [f64; 2]| holds(w) && (w[1] - aim_s).abs() <= tolerance_s;
            if let Some(fit) = self.fit_vehicle_near(
                i,
                slot,
                t,
                near,
                [lo, hi],
                (&long, &aimed),
                elongate,
                &word_changes,
                queries,
            ) {
                return fit;
            }
        }
        let Some(w_lo) = self.window_at(i, slot, lo, queries) else {
            return VehicleFit::TooShort;
        };
        // The least radius within the tolerance of its aim: a vehicle at R_min that arrives
        // at t at full speed meets the aim of fraction 1 only up to the rounding of `l / v_min`
        // against `t v_max / v_min`, and keeps R_min.
        if accept(w_lo) {
            return VehicleFit::Radius(lo);
        }
        if long(w_lo) {
            return if holds(w_lo) {
                VehicleFit::Radius(lo)
            } else {
                VehicleFit::LaterThan(w_lo[0])
            };
        }
        let Some(w_hi) = self.window_at(i, slot, hi, queries) else {
            return VehicleFit::TooShort;
        };
        if w_hi[1] < t {
            // Too short on every radius: elongated from the longest, where it can be.
            return if elongate && self.elongates_to(i, slot, hi, t, queries) {
                VehicleFit::Elongated(hi)
            } else if elongate && self.elongates_to(i, slot, r_lo, t, queries) {
                // R_min's path needs the most extra length, which a loiter may reach where the
                // longest path's does not.
                VehicleFit::Elongated(r_lo)
            } else {
                VehicleFit::TooShort
            };
        }
        if !long(w_hi) {
            // Not as long as aimed even at the largest radius, but it holds t.
            return if holds(w_hi) {
                VehicleFit::Radius(hi)
            } else {
                VehicleFit::LaterThan(w_hi[0])
            };
        }
        let (mut w_low, mut w_high) = (w_lo, w_hi);
        // What the fit drives to zero: the aimed end of the window less its aim.
        let miss = |w: [f64; 2]| if critical { w[0] - t } else { w[1] - aim_s };
        let word_changes = word_changes.get_or_init(|| self.word_changes_m(i, slot, [r_lo, r_hi]));
        for step in 0..FIT_BISECTIONS {
            if hi - lo <= JUMP_BRACKET_M {
                break;
            }
            // A radius where a word appears or disappears inside the bracket: both its sides,
            // so that a jump of the length there is bracketed at once.
            if let Some(b) = inside_bracket(word_changes, lo, hi) {
                let below = b - JUMP_SIDE_M;
                let Some(w) = self.window_at(i, slot, below, queries) else {
                    return VehicleFit::TooShort;
                };
                if accept(w) {
                    return VehicleFit::Radius(below);
                }
                if long(w) {
                    (hi, w_high) = (below, w);
                    continue;
                }
                (lo, w_low) = (below, w);
                let above = b + JUMP_SIDE_M;
                let Some(w) = self.window_at(i, slot, above, queries) else {
                    return VehicleFit::TooShort;
                };
                if accept(w) {
                    return VehicleFit::Radius(above);
                }
                if long(w) {
                    (hi, w_high) = (above, w);
                } else {
                    (lo, w_low) = (above, w);
                }
                continue;
            }
            // Safeguarded false position: the length is nearly linear in the radius on one
            // word, so interpolating the miss converges in a few queries; the point stays in
            // the middle 80 % of the bracket, and every third step halves it, so a jump (where
            // interpolation is useless) is still bracketed as fast as by bisection.
            let (m_lo, m_hi) = (miss(w_low), miss(w_high));
            let width = hi - lo;
            // A bracket no wider than a word change's two sides: halved (it holds the jump
            // there, where interpolating is useless).
            let at_change = width <= 2.0 * JUMP_SIDE_M;
            let mid = if at_change || step % 3 == 2 || !(m_hi - m_lo).is_finite() || m_hi <= m_lo {
                0.5 * (lo + hi)
            } else {
                (lo - m_lo * width / (m_hi - m_lo)).clamp(lo + 0.1 * width, hi - 0.1 * width)
            };
            let Some(w) = self.window_at(i, slot, mid, queries) else {
                return VehicleFit::TooShort;
            };
            if accept(w) {
                return VehicleFit::Radius(mid);
            }
            if long(w) {
                (hi, w_high) = (mid, w);
            } else {
                (lo, w_low) = (mid, w);
            }
        }
        // The bracket is below a nanometre: take whichever end holds t, else the length
        // jumps over the window here.
        if holds(w_high) {
            VehicleFit::Radius(hi)
        } else if holds(w_low) {
            VehicleFit::Radius(lo)
        } else if elongate && w_low[1] < t && self.elongates_to(i, slot, lo, t, queries) {
            // The length jumps over the window: the path just short of it, elongated.
            VehicleFit::Elongated(lo)
        } else if elongate && lo > r_lo && self.elongates_to(i, slot, r_lo, t, queries) {
            // Or at R_min, whose path needs the most extra length: a loiter of R_min adds
            // 2 pi R_min at least, which the path just short of the jump may not need.
            VehicleFit::Elongated(r_lo)
        } else {
            let past_jump_s = w_high[0];
            let loiter_s = if loiter && elongate && self.elongation_fallback() {
                // Past the loiter's least time by what the other vehicles' fits may leave T
                // early: each comes within `tolerance` of its window's width of its aim.
                let widest = self
                    .problem
                    .vehicles
                    .iter()
                    .map(|v| v.v_max_mps / v.v_min_mps - 1.0)
                    .fold(0.0, f64::max);
                self.loiter_time_s(i, slot, r_lo, queries)
                    .map(|l| l * (1.0 + tolerance * widest) + T_TIE_RESOLUTION_S)
            } else {
                None
            };
            match loiter_s {
                Some(l) if l > t && l < past_jump_s => VehicleFit::LaterThan(l),
                _ => VehicleFit::LaterThan(past_jump_s),
            }
        }
    }
}

/// How far on either side of a radius where a word appears or disappears
/// ([`crate::dubins_existence::existence_radii_m`]) the fits query the length first, metres: a
/// micrometre. The length's jump can lie a few nanometres off the closed form's radius (on the
/// wide bench population, a loop gained 4e-9 m from where a word stops existing: the path
/// queries snap angles within [`dubins::ANGLE_SNAP_RAD`] of a full turn), so the two sides
/// bracket it, and the bisection goes on within them.
pub const JUMP_SIDE_M: f64 = 1e-6;

/// The bracket at which a radius fit stops bisecting, metres: a nanometre. Narrower, the two
/// ends straddle a jump of the length (a loop gained, or a word that stops existing), not a
/// steep piece, and the fit takes an end ([`FIT_BISECTIONS`]).
pub const JUMP_BRACKET_M: f64 = 1e-9;

/// The first of the sorted `radii` strictly inside `(lo, hi)` by more than [`JUMP_SIDE_M`].
fn inside_bracket(radii: &[f64], lo: f64, hi: f64) -> Option<f64> {
    radii
        .iter()
        .copied()
        .find(|b| *b - JUMP_SIDE_M > lo && *b + JUMP_SIDE_M < hi)
}

/// A test of a vehicle's arrival window `[earliest, latest]`, seconds.
type WindowTest<'a> = dyn Fn([f64; 2]) -> bool + 'a;

/// The first step of the search for a bracket around a radius to stay near
/// ([`FitAim::near_radii_m`]), as a fraction of the radius interval: a sixty-fourth, doubled
/// each step, so that 8 step sizes at most reach both ends of the interval.
const NEAR_FIRST_STEP: f64 = 1.0 / 64.0;

impl ReconfigurationObjective<'_> {
    /// Vehicle `i`'s fit near the radius `near` (within `bounds`, its radius interval):
    /// `near` itself when its window meets the aim (`aimed`), or, its path too short there,
    /// when the evaluation elongates it to `t`, whatever the fraction (a vehicle that the plan
    /// elongates stays elongated while it can: keeping it elongated only at a fraction of 0
    /// raised the wide bench population's p95 from 0.40 % to 0.49 % over eight seed draws);
    /// else the aim met between `near` and the nearest radius on the other side of it
    /// (`long` changes), found by steps doubling away from `near` in both directions and then
    /// bisection. `None`: no such bracket within the interval (the caller searches all of it).
    /// `word_changes` holds the radii of word changes within `bounds` once computed.
    #[allow(clippy::too_many_arguments, reason = "the fit's own state, passed through")]
    fn fit_vehicle_near(
        &self,
        i: usize,
        slot: Pose,
        t: f64,
        near: f64,
        bounds: [f64; 2],
        (long, aimed): (&WindowTest<'_>, &WindowTest<'_>),
        elongate: bool,
        word_changes: &OnceCell<Vec<f64>>,
        queries: &mut usize,
    ) -> Option<VehicleFit> {
        let w_near = self.window_at(i, slot, near, queries)?;
        if aimed(w_near) {
            return Some(VehicleFit::Radius(near));
        }
        if elongate && w_near[1] < t && self.elongates_to(i, slot, near, t, queries) {
            return Some(VehicleFit::Elongated(near));
        }
        let side = long(w_near);
        let width = bounds[1] - bounds[0];
        let mut step = NEAR_FIRST_STEP * width;
        let mut inside = near;
        let mut outside = None;
        while outside.is_none() && step <= 2.0 * width {
            for r in [near - step, near + step] {
                if r < bounds[0] - 0.5 * step || r > bounds[1] + 0.5 * step {
                    continue;
                }
                let r = r.clamp(bounds[0], bounds[1]);
                let w = self.window_at(i, slot, r, queries)?;
                if aimed(w) {
                    return Some(VehicleFit::Radius(r));
                }
                if long(w) != side {
                    outside = Some(r);
                    break;
                }
            }
            step *= 2.0;
        }
        let mut across = outside?;
        let word_changes = word_changes.get_or_init(|| self.word_changes_m(i, slot, bounds));
        for _ in 0..FIT_BISECTIONS {
            if (across - inside).abs() <= JUMP_BRACKET_M {
                break;
            }
            // A radius where a word appears or disappears between the two: its side towards
            // `inside` first; a change of `long` only across it is a jump (the caller decides).
            if let Some(b) = inside_bracket(word_changes, inside.min(across), inside.max(across)) {
                let toward = if across > inside { -1.0 } else { 1.0 };
                let near_side = b + toward * JUMP_SIDE_M;
                let w = self.window_at(i, slot, near_side, queries)?;
                if aimed(w) {
                    return Some(VehicleFit::Radius(near_side));
                }
                if long(w) != side {
                    across = near_side;
                    continue;
                }
                let far_side = b - toward * JUMP_SIDE_M;
                let w = self.window_at(i, slot, far_side, queries)?;
                if aimed(w) {
                    return Some(VehicleFit::Radius(far_side));
                }
                if long(w) != side {
                    return None;
                }
                inside = far_side;
                continue;
            }
            let mid = 0.5 * (inside + across);
            let w = self.window_at(i, slot, mid, queries)?;
            if aimed(w) {
                return Some(VehicleFit::Radius(mid));
            }
            if long(w) == side {
                inside = mid;
            } else {
                across = mid;
            }
        }
        // A jump between the two: the caller's search of the whole interval decides.
        None
    }
}

impl PlacementFit for ReconfigurationObjective<'_> {
    fn placement_dimension(&self) -> usize {
        self.free.len()
    }

    fn vehicle_count(&self) -> usize {
        self.problem.vehicles.len()
    }

    fn earliest(&self, placement: &[f64]) -> Option<EarliestArrivals> {
        let n = self.problem.vehicles.len();
        let full = self.placement_of(placement);
        let Ok(slots) = self.problem.target.slots(&full, n) else {
            return Some(EarliestArrivals {
                slots: vec![],
                assignment: (0..n).collect(),
                windows_s: vec![[f64::INFINITY; 2]; n],
                latest_s: f64::INFINITY,
                dubins_queries: 0,
            });
        };
        let radii: Vec<f64> = self.problem.vehicles.iter().map(|v| v.r_min_m).collect();
        let (assignment, mut queries) = match self.assignment {
            SlotAssignment::Fixed => ((0..n).collect::<Vec<usize>>(), 0),
            SlotAssignment::Optimal => self.placement_assignment(&full, &slots),
        };
        let windows_s: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                queries += 1;
                let (p, ok) = self.path_to(i, slots[assignment[i]], radii[i]);
                if ok && p.length().is_finite() {
                    arrival_window_s(self.problem, i, &p)
                } else {
                    [f64::INFINITY; 2]
                }
            })
            .collect();
        let latest_s = windows_s
            .iter()
            .map(|w| if w[0].is_nan() { f64::INFINITY } else { w[0] })
            .fold(0.0, f64::max);
        Some(EarliestArrivals {
            slots,
            assignment,
            windows_s,
            latest_s,
            dubins_queries: queries,
        })
    }

    fn fit(
        &self,
        placement: &[f64],
        earliest: &EarliestArrivals,
        aim: FitAim<'_>,
    ) -> Option<FittedPlacement> {
        let mut queries = 0;
        let mut fit = self.fit_rounds(placement, earliest, &aim, |i, t, fraction, sets_t| {
            self.fit_vehicle_at(i, earliest, t, fraction, sets_t, &aim, &mut queries)
        });
        fit.dubins_queries = queries;
        Some(fit)
    }

    /// Each vehicle's fit at a forming time and an end of its window does not depend on the
    /// other vehicles' fractions, so the vertices share them: each is fitted once (on most
    /// placements `2 n` vehicle fits for all `2^n` vertices, more where a length jumps and T
    /// moves later). The fits are those of [`PlacementFit::fit`], vertex by vertex.
    fn fit_vertices(
        &self,
        placement: &[f64],
        earliest: &EarliestArrivals,
        aim: FitAim<'_>,
    ) -> Option<VertexFits> {
        let n = self.problem.vehicles.len();
        if n > MAX_VERTEX_VEHICLES {
            return None;
        }
        let mut queries = 0;
        // One fraction per vehicle (each vertex's own, below), so that none sets T.
        let ends = vec![0.0; n];
        let aim = FitAim {
            vehicle_fractions: Some(&ends),
            ..aim
        };
        // The vehicle fits so far: vehicle, end of its window, forming time (its bits).
        let mut known: Vec<((usize, bool, u64), VehicleFit)> = vec![];
        let mut fits = Vec::with_capacity(1 << n);
        for v in 0..(1usize << n) {
            let mut fit = self.fit_rounds(placement, earliest, &aim, |i, t, _, sets_t| {
                let end = (v >> i) & 1 == 1;
                let key = (i, end, t.to_bits());
                if let Some((_, f)) = known.iter().find(|(k, _)| *k == key) {
                    return *f;
                }
                let fraction = f64::from(u8::from(end));
                let f = self.fit_vehicle_at(i, earliest, t, fraction, sets_t, &aim, &mut queries);
                known.push((key, f));
                f
            });
            fit.dubins_queries = 0;
            fits.push(fit);
        }
        Some(VertexFits {
            fits,
            dubins_queries: queries,
        })
    }

    /// From the full evaluation of `x`: its forming time, and each vehicle's latest arrival
    /// as a fraction of the span `T (v_max / v_min - 1)` past T ([`FitAim::window_fraction`]).
    fn window_fractions(&self, x: &[f64]) -> Option<WindowFractions> {
        if x.len() != Objective::dimension(self) {
            return None;
        }
        let e = self.evaluate_with(x, None)?;
        let t = e.formation_time_s;
        if !(t.is_finite() && t > 0.0) {
            return None;
        }
        let fractions = e
            .windows_s
            .iter()
            .zip(&self.problem.vehicles)
            .map(|(w, v)| {
                let span = v.v_max_mps / v.v_min_mps - 1.0;
                let f = (w[1] / t - 1.0) / span;
                if span > 0.0 && f.is_finite() {
                    f.clamp(0.0, 1.0)
                } else {
                    0.0
                }
            })
            .collect();
        Some(WindowFractions {
            formation_time_s: t,
            fractions,
        })
    }

    fn earliest_is_bound(&self) -> bool {
        let o = &self.problem.options;
        o.speed_model == SpeedModel::Constant
            && o.words == WordSet::ALL
            && o.assignment == SlotAssignment::Fixed
    }

    fn drift(&self) -> Option<EarliestDrift> {
        if !self.earliest_is_bound() {
            return None;
        }
        let d = self.problem.target.slot_drift()?;
        let variable = self.free.iter().position(|&j| j == d.variable)?;
        let vehicles = &self.problem.vehicles;
        let r_min = vehicles.iter().map(|v| v.r_min_m).fold(0.0, f64::max);
        let v_max = vehicles.iter().map(|v| v.v_max_mps).fold(f64::INFINITY, f64::min);
        let seconds_per_unit = d.metres_per_unit / v_max;
        (d.turn_radius_m >= r_min && seconds_per_unit.is_finite() && seconds_per_unit >= 0.0).then_some(
            EarliestDrift {
                variable,
                forward_sign: d.forward_sign,
                seconds_per_unit,
            },
        )
    }
}

/// A degenerate stand-in path (NaN segment lengths) for a vehicle that has no usable path:
/// keeps the evaluation total, and any candidate that uses it infeasible or infinitely late.
fn unreachable_path(start: Pose, radius_m: f64) -> PlannedPath {
    PlannedPath::Dubins(DubinsPath {
        start,
        radius_m,
        word: dubins::DubinsWord::Lsl,
        segment_lengths_m: [f64::NAN; 3],
    })
}

/// The radius bound of vehicle `i`: the problem's `rho_max_m`, or [`DEFAULT_RHO_MAX_FACTOR`]
/// times its `R_min`.
pub fn rho_max_m(problem: &Problem, i: usize) -> f64 {
    problem
        .options
        .rho_max_m
        .unwrap_or(DEFAULT_RHO_MAX_FACTOR * problem.vehicles[i].r_min_m)
}

impl Objective for ReconfigurationObjective<'_> {
    fn dimension(&self) -> usize {
        self.free.len() + self.problem.vehicles.len()
    }

    fn evaluate(&self, x: &[f64]) -> Fitness {
        match self.evaluation(x) {
            Ok(e) => e.fitness,
            Err(_) => Fitness {
                value: f64::NAN,
                violation: f64::NAN,
                tie_break: 0.0,
            },
        }
    }

    /// Skips the separation scan when the timing alone shows the candidate cannot beat
    /// `bound`, and stops the scan as soon as a feasible bound is out of reach.
    fn evaluate_against(&self, x: &[f64], bound: Option<&Fitness>) -> Option<Fitness> {
        if self.check_dimension(x).is_err() {
            return bound.is_none().then_some(Fitness {
                value: f64::NAN,
                violation: f64::NAN,
                tie_break: 0.0,
            });
        }
        self.evaluate_with(x, bound).map(|e| e.fitness)
    }

    /// The largest forming time a feasible candidate can have: every vehicle's longest path
    /// is below the distance to the farthest slot plus a few loops of the largest radius, far
    /// below this bound for any real problem.
    fn infeasible_offset(&self) -> f64 {
        1e9
    }

    fn placement_fit(&self) -> Option<&dyn PlacementFit> {
        Some(self)
    }
}
