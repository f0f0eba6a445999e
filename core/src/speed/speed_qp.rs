//! The smoothest on-time speed profile on a fixed path, as a sequence of Clarabel QPs.
//!
//! Fixed-path speed planning in the squared speed `b = v^2` (Lipp and Boyd, "Minimum-time
//! speed optimisation over a fixed path", Int. J. Control 87(6), 2014; docs/model.md "Beyond the
//! paper"). The limits (E1)-(E4) and the travel time (E5)-(E6) are stated in
//! [`crate::speed_envelope`]. On nodes `s_0 = 0 < s_1 < ... < s_N = l` (all segment
//! boundaries and all kinks of the envelope among them) with `b_k = v(s_k)^2`, linear in `s`
//! between nodes, the profile solves
//!
//! - (Q1) minimise `J(b) = sum_{k=0}^{N-2} (a_{k+1} - a_k)^2 / h_k`, where
//!   `a_k = (b_{k+1} - b_k) / (2 ds_k)` is the (constant) acceleration on interval `k`,
//!   `ds_k = s_{k+1} - s_k` and `h_k = (ds_k + ds_{k+1}) / 2`: the discrete integral of
//!   `(da/ds)^2`, the change of acceleration along the path;
//! - (Q2) `b_0 = v_start^2`, `b_N = v_end^2`                                      (E4);
//! - (Q3) `L_k <= b_k <= U_k`, the envelope of [`crate::speed_envelope`]          (E1, E2);
//! - (Q4) `|b_{k+1} - b_k| <= 2 a_max ds_k`                                       (E3);
//! - (Q5) `T(b) = sum_k 2 ds_k / (sqrt(b_k) + sqrt(b_{k+1})) = T_req`             (E6).
//!
//! (Q1)-(Q4) are a convex QP. (Q5) is an equality on a convex function, which is not a convex
//! set, so it is handled by a short sequence of convex solves: starting from a feasible profile
//! on time (the blend `L + lambda (U - L)` with `lambda` found by bisection, feasible because
//! the feasible set is convex), each solve replaces (Q5) by its linearisation at the current
//! profile `b^j`,
//!
//! - (Q5') `grad T(b^j) . b = T_req - T(b^j) + grad T(b^j) . b^j`, with
//!   `dT/db_k = -(1 / sqrt(b_k)) sum_{i in {k-1, k}} ds_i / (sqrt(b_i) + sqrt(b_{i+1}))^2`.
//!
//! Since `T` is convex the linearisation under-estimates it, and the error is second order in
//! the step, so a few solves bring `T(b)` to `T_req` within [`ARRIVAL_TOLERANCE_S`]. Only the
//! row (Q5') and the right-hand side change between solves: the sparse matrices are built once
//! per vehicle and path ([`SpeedQp::new`]) and Clarabel's `update_A` / `update_b` re-solve them
//! (presolve is off so that the updates are allowed). Each solution is clipped into the
//! envelope (a lattice operation that keeps (Q2)-(Q4) exact) and, should the iteration stop
//! short of the tolerance, blended with `U` or `L` to arrive on time; so the profile returned
//! always meets every limit and the arrival time.

use crate::error::CoreError;
use crate::path::Path;
use crate::speed_envelope::{
    exact_envelope, node_times_s, travel_time_s, ArrivalWindow, Envelope, SpeedGrid, SpeedLimits,
    ENVELOPE_TOLERANCE_B,
};
use crate::speed_profile::SpeedProfile;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Arrival-time tolerance, seconds. The issue asks for arrival within 1 ms; 0.1 ms leaves a
/// factor 10 for the rounding of the time sum and of the clipping into the envelope.
pub const ARRIVAL_TOLERANCE_S: f64 = 1e-4;

/// Bisection stops once the time of a blend is this close to the target, seconds: far below
/// [`ARRIVAL_TOLERANCE_S`] so that the starting point and the last-resort correction never use
/// up the tolerance.
const BISECTION_TOLERANCE_S: f64 = 1e-9;

/// Bisection steps: 100 halvings of `[0, 1]` reach the resolution of `f64`.
const BISECTION_STEPS: usize = 100;

/// At most this many QP solves per profile. The linearisation error of (Q5) falls
/// quadratically, so two or three solves are usual; six bounds the time of a hard case.
pub const MAX_QP_SOLVES: usize = 6;

/// Fewest intervals of a profile grid: the smoothness (Q1) needs two intervals.
pub const MIN_INTERVALS: usize = 2;

/// Default number of intervals of a profile grid (199 intervals: 200 nodes plus the envelope
/// kinks).
pub const DEFAULT_INTERVALS: usize = 199;

/// The coarse problem of a [`SpeedQp`] has this many times fewer intervals.
pub const COARSE_FACTOR: usize = 8;

/// No coarse problem below this many coarse intervals: on such small grids the fine solve is
/// cheap already and a coarse one would not resolve the profile.
const MIN_COARSE_INTERVALS: usize = 12;

/// Rows of the QP before the inequalities: `b_0`, `b_N`, time row (Q5').
const ZERO_ROWS: usize = 3;
/// Row index of (Q5') in `A`.
const TIME_ROW: usize = 2;

/// The speed-profile problem of one vehicle on one path between a start and an end speed,
/// built once and solved for any arrival time in its window.
pub struct SpeedQp {
    grid: SpeedGrid,
    envelope: Envelope,
    window: ArrivalWindow,
    b_start: f64,
    b_end: f64,
    solver: DefaultSolver<f64>,
    /// Values of `A` (CSC order) as built; the time row is overwritten before each solve.
    a_values: Vec<f64>,
    /// Position in `a_values` of the time-row entry of each column.
    time_row_index: Vec<usize>,
    /// Right-hand side `b` of `A x + s = b`.
    rhs: Vec<f64>,
    /// QP solves spent by the last call of [`SpeedQp::solve`].
    last_solves: usize,
    /// Whether the last call needed the blend correction after the QP solves.
    last_corrected: bool,
    /// The same problem on a grid [`COARSE_FACTOR`] times coarser, whose solution is the first
    /// linearisation point (so that one fine solve is usually enough).
    coarse: Option<Box<SpeedQp>>,
}

impl std::fmt::Debug for SpeedQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpeedQp")
            .field("nodes", &self.grid.s_m.len())
            .field("window", &self.window)
            .finish_non_exhaustive()
    }
}

impl SpeedQp {
    /// Builds the problem of a vehicle with `limits` on `path` from `v_start_mps` to
    /// `v_end_mps`, on a grid of about `intervals` intervals (plus segment boundaries and
    /// envelope kinks), and sets up the Clarabel solver.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] for bad limits, speeds outside `[v_min, v_max]` or fewer
    /// than [`MIN_INTERVALS`] intervals; [`CoreError::Infeasible`] when no profile meets the
    /// limits; [`CoreError::Solver`] when Clarabel rejects the setup.
    pub fn new<P: Path + ?Sized>(
        path: &P,
        limits: &SpeedLimits,
        v_start_mps: f64,
        v_end_mps: f64,
        intervals: usize,
    ) -> Result<Self, CoreError> {
        if intervals < MIN_INTERVALS {
            return Err(CoreError::invalid(
                "intervals",
                intervals,
                format!("must be at least {MIN_INTERVALS}"),
            ));
        }
        // The kink grid (segment boundaries and envelope kinks), each interval then split.
        let (kink_grid, _) = exact_envelope(path, limits, v_start_mps, v_end_mps)?;
        let (b_start, b_end) = (v_start_mps * v_start_mps, v_end_mps * v_end_mps);
        let coarse_intervals = intervals / COARSE_FACTOR;
        let coarse = if coarse_intervals >= MIN_COARSE_INTERVALS {
            let grid = kink_grid.refined(coarse_intervals, &[]);
            Some(Box::new(Self::on_grid(grid, b_start, b_end, None)?))
        } else {
            None
        };
        Self::on_grid(kink_grid.refined(intervals, &[]), b_start, b_end, coarse)
    }

    /// The problem on `grid`, with an optional coarser problem for the first linearisation.
    fn on_grid(
        grid: SpeedGrid,
        b_start: f64,
        b_end: f64,
        coarse: Option<Box<SpeedQp>>,
    ) -> Result<Self, CoreError> {
        let envelope = Envelope::of_grid(&grid, b_start, b_end)?;
        let window = ArrivalWindow {
            earliest_s: travel_time_s(&grid.s_m, &envelope.upper_b),
            latest_s: travel_time_s(&grid.s_m, &envelope.lower_b),
        };

        let n = grid.s_m.len();
        let p = smoothness_matrix(&grid.s_m);
        let q = vec![0.0; n];
        let (a, rhs) = constraint_matrix(&grid, &envelope, b_start, b_end);
        let time_row_index = (0..n)
            .map(|j| {
                (a.colptr[j]..a.colptr[j + 1])
                    .find(|&idx| a.rowval[idx] == TIME_ROW)
                    .expect("every column has a time-row entry")
            })
            .collect();
        let inequalities = rhs.len() - ZERO_ROWS;
        let cones = [
            SupportedConeT::ZeroConeT(ZERO_ROWS),
            SupportedConeT::NonnegativeConeT(inequalities),
        ];
        let settings = DefaultSettings {
            verbose: false,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            // Refinement of each KKT solve halves the speed and buys accuracy that is not
            // needed: every solution is clipped into the envelope and its time measured with
            // (E6), and the loop re-solves until the time is within tolerance.
            iterative_refinement_enable: false,
            ..DefaultSettings::default()
        };
        let solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings)
            .map_err(|e| CoreError::Solver(format!("setup failed: {e}")))?;
        Ok(SpeedQp {
            grid,
            envelope,
            window,
            b_start,
            b_end,
            solver,
            a_values: a.nzval,
            time_row_index,
            rhs,
            last_solves: 0,
            last_corrected: false,
            coarse,
        })
    }

    /// The exact earliest and latest arrival of this problem (see
    /// [`crate::speed_envelope::arrival_window`]).
    pub fn window(&self) -> ArrivalWindow {
        self.window
    }

    /// Arc length of each node of the grid, metres.
    pub fn nodes_m(&self) -> &[f64] {
        &self.grid.s_m
    }

    /// QP solves spent by the last [`SpeedQp::solve`], those of the coarse problem included
    /// (0 at a window end, where the profile is the envelope itself).
    pub fn last_solves(&self) -> usize {
        self.last_solves
    }

    /// Whether the last [`SpeedQp::solve`] stopped short of [`ARRIVAL_TOLERANCE_S`] after
    /// [`MAX_QP_SOLVES`] solves (or a solver failure after the first) and was put on time by
    /// blending with the fastest or slowest profile.
    pub fn last_corrected(&self) -> bool {
        self.last_corrected
    }

    /// The fastest feasible profile (arrives at [`ArrivalWindow::earliest_s`]).
    pub fn fastest(&self) -> SpeedProfile {
        self.profile_of(&self.envelope.upper_b)
    }

    /// The slowest feasible profile (arrives at [`ArrivalWindow::latest_s`]).
    pub fn slowest(&self) -> SpeedProfile {
        self.profile_of(&self.envelope.lower_b)
    }

    /// The smoothest profile (Q1)-(Q5) that arrives at `arrival_s`, within
    /// [`ARRIVAL_TOLERANCE_S`].
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] for a NaN time; [`CoreError::ArrivalOutsideWindow`] with the
    /// window when `arrival_s` is outside it. A Clarabel failure is not an error: the feasible
    /// on-time profile of the last step is returned ([`SpeedQp::last_corrected`] tells).
    pub fn solve(&mut self, arrival_s: f64) -> Result<SpeedProfile, CoreError> {
        CoreError::check_finite("arrival_s", arrival_s)?;
        let w = self.window;
        self.last_solves = 0;
        self.last_corrected = false;
        if !w.contains(arrival_s, ARRIVAL_TOLERANCE_S) {
            return Err(CoreError::ArrivalOutsideWindow {
                requested_s: arrival_s,
                earliest_s: w.earliest_s,
                latest_s: w.latest_s,
            });
        }
        if arrival_s <= w.earliest_s + ARRIVAL_TOLERANCE_S {
            return Ok(self.fastest());
        }
        if arrival_s >= w.latest_s - ARRIVAL_TOLERANCE_S {
            return Ok(self.slowest());
        }
        let mut b = self.start_point(arrival_s);
        let coarse_solves = self.coarse.as_ref().map_or(0, |c| c.last_solves);
        for solve in 0..MAX_QP_SOLVES {
            self.last_solves = coarse_solves + solve + 1;
            match self.solve_linearised(&b, arrival_s) {
                Ok(next) => {
                    b = next;
                    let t = travel_time_s(&self.grid.s_m, &b);
                    if (t - arrival_s).abs() <= ARRIVAL_TOLERANCE_S {
                        return Ok(self.profile_of(&b));
                    }
                }
                // The current profile is feasible and (after the blend below) on time: a
                // solver failure costs smoothness, never a wrong profile.
                Err(_) => break,
            }
        }
        // Not converged: arrive on time by blending with the fastest or slowest profile.
        self.last_corrected = true;
        let t = travel_time_s(&self.grid.s_m, &b);
        let env = &self.envelope;
        let other = if t > arrival_s { &env.upper_b } else { &env.lower_b };
        let b = blend_on_time(&self.grid.s_m, &b, other, arrival_s);
        Ok(self.profile_of(&b))
    }

    /// A feasible profile on time to linearise (Q5) at first: the solution of the coarse
    /// problem interpolated onto this grid (linear interpolation keeps (Q2) and (Q4)), or
    /// without one the constant-acceleration profile (`b` linear from `b_start` to `b_end`, the
    /// minimiser of (Q1) under (Q2)); clipped into the envelope (a lattice operation, so
    /// (Q2)-(Q4) hold), then blended with `U` or `L` until it arrives at `arrival_s`.
    fn start_point(&mut self, arrival_s: f64) -> Vec<f64> {
        let coarse_b = self.coarse.as_mut().and_then(|c| {
            let p = c.solve(arrival_s).ok()?;
            let b: Vec<f64> = p.speed_mps.iter().map(|v| v * v).collect();
            Some((p.s_m, b))
        });
        let s = &self.grid.s_m;
        let length = s[s.len() - 1];
        let env = &self.envelope;
        let guess: Vec<f64> = s
            .iter()
            .enumerate()
            .map(|(k, &x)| {
                let b = match &coarse_b {
                    Some((sc, bc)) => interpolate(sc, bc, x),
                    None => self.b_start + (self.b_end - self.b_start) * x / length,
                };
                b.clamp(env.lower_b[k], env.upper_b[k])
            })
            .collect();
        let other = if travel_time_s(s, &guess) > arrival_s {
            &env.upper_b
        } else {
            &env.lower_b
        };
        blend_on_time(s, &guess, other, arrival_s)
    }

    /// One QP solve with (Q5) linearised at `b_lin`; the solution clipped into the envelope.
    fn solve_linearised(&mut self, b_lin: &[f64], arrival_s: f64) -> Result<Vec<f64>, CoreError> {
        let s = &self.grid.s_m;
        let grad = time_gradient(s, b_lin);
        let norm: f64 = grad.iter().map(|g| g.abs()).sum();
        let t_lin = travel_time_s(s, b_lin);
        let dot: f64 = grad.iter().zip(b_lin).map(|(g, b)| g * b).sum();
        for (j, g) in grad.iter().enumerate() {
            self.a_values[self.time_row_index[j]] = g / norm;
        }
        self.rhs[TIME_ROW] = (arrival_s - t_lin + dot) / norm;
        self.solver
            .update_A(&self.a_values)
            .and_then(|()| self.solver.update_b(&self.rhs))
            .map_err(|e| CoreError::Solver(format!("data update rejected: {e}")))?;
        self.solver.solve();
        let status = self.solver.solution.status;
        if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            return Err(CoreError::Solver(format!("Clarabel status {status:?}")));
        }
        let (up, lo) = (&self.envelope.upper_b, &self.envelope.lower_b);
        let n = s.len();
        let mut b: Vec<f64> = (0..n)
            .map(|k| self.solver.solution.x[k].clamp(lo[k], up[k]))
            .collect();
        b[0] = self.b_start;
        b[n - 1] = self.b_end;
        Ok(b)
    }

    fn profile_of(&self, b: &[f64]) -> SpeedProfile {
        SpeedProfile {
            s_m: self.grid.s_m.clone(),
            speed_mps: b.iter().map(|x| x.max(0.0).sqrt()).collect(),
            time_s: node_times_s(&self.grid.s_m, b),
        }
    }
}

/// The smoothest on-time profile of a vehicle with `limits` on `path` from `v_start_mps` to
/// `v_end_mps`, arriving at `arrival_s`, on a grid of about `intervals` intervals: builds a
/// [`SpeedQp`] and solves it once.
///
/// # Errors
/// As [`SpeedQp::new`] and [`SpeedQp::solve`].
pub fn smooth_profile<P: Path + ?Sized>(
    path: &P,
    limits: &SpeedLimits,
    v_start_mps: f64,
    v_end_mps: f64,
    arrival_s: f64,
    intervals: usize,
) -> Result<SpeedProfile, CoreError> {
    SpeedQp::new(path, limits, v_start_mps, v_end_mps, intervals)?.solve(arrival_s)
}

/// `x + lambda (y - x)` with `lambda` in `[0, 1]` chosen by bisection so that the travel time is
/// `arrival_s` (the time is monotone in `lambda` when `y >= x` or `y <= x` pointwise, and the
/// caller passes such pairs; it clamps to an end otherwise).
fn blend_on_time(s: &[f64], x: &[f64], y: &[f64], arrival_s: f64) -> Vec<f64> {
    let mix = |lambda: f64| -> Vec<f64> { x.iter().zip(y).map(|(a, b)| a + lambda * (b - a)).collect() };
    let (tx, ty) = (travel_time_s(s, x), travel_time_s(s, y));
    // Time decreases from tx to ty (or increases); find the lambda where it crosses arrival_s.
    let decreasing = ty < tx;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        let t = travel_time_s(s, &mix(mid));
        if (t - arrival_s).abs() <= BISECTION_TOLERANCE_S {
            return mix(mid);
        }
        if (t > arrival_s) == decreasing {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    mix(0.5 * (lo + hi))
}

/// The piecewise-linear function through `(xs, ys)` at `x` (clamped to the ends).
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let k = xs.partition_point(|&v| v <= x);
    if k == 0 {
        return ys[0];
    }
    if k >= xs.len() {
        return ys[ys.len() - 1];
    }
    let w = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
    ys[k - 1] + w * (ys[k] - ys[k - 1])
}

/// Gradient of the travel time (E6) with respect to the squared speeds, (Q5').
fn time_gradient(s: &[f64], b: &[f64]) -> Vec<f64> {
    let n = s.len();
    let mut g = vec![0.0; n];
    for i in 0..n - 1 {
        let ds = s[i + 1] - s[i];
        let (r0, r1) = (b[i].sqrt(), b[i + 1].sqrt());
        let w = ds / ((r0 + r1) * (r0 + r1));
        g[i] -= w / r0;
        g[i + 1] -= w / r1;
    }
    g
}

/// Upper triangle of `P` with `J(b) = b^T P b / 2` the smoothness (Q1), times `h^3` with
/// `h = l / N` the mean interval. A positive factor does not move the minimiser; this one makes
/// the entries of `P` (of order `1 / (2 ds^3)`) of order one like those of `A`, which takes the
/// interior-point method from 14 to 11 iterations on the benchmark problem.
fn smoothness_matrix(s: &[f64]) -> CscMatrix<f64> {
    let n = s.len();
    let h = s[n - 1] / (n - 1) as f64;
    let h3 = h * h * h;
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..n.saturating_sub(2) {
        let (ds0, ds1) = (s[k + 1] - s[k], s[k + 2] - s[k + 1]);
        // Factor 2: J = b^T P b / 2; factor h^3: see the doc comment.
        let weight = h3 * 2.0 / (0.5 * (ds0 + ds1));
        // a_{k+1} - a_k = d . (b_k, b_{k+1}, b_{k+2})
        let d = [
            1.0 / (2.0 * ds0),
            -1.0 / (2.0 * ds1) - 1.0 / (2.0 * ds0),
            1.0 / (2.0 * ds1),
        ];
        for (i, di) in d.iter().enumerate() {
            for (j, dj) in d.iter().enumerate().skip(i) {
                rows.push(k + i);
                cols.push(k + j);
                vals.push(weight * di * dj);
            }
        }
    }
    CscMatrix::new_from_triplets(n, n, rows, cols, vals)
}

/// `A` and `b` of `A x + s = b`, `s` in (zero cone of [`ZERO_ROWS`]) x (nonnegative cone):
/// rows (Q2), (Q5') (placeholder values, set before each solve), then (Q3) and (Q4).
///
/// (Q3) is written only at the inner nodes where the envelope touches the raw cap
/// (`U_k = cap_k`) or floor (`L_k = v_min^2`). Elsewhere it is implied: `U_k` is a min-plus
/// convolution `min_j (cap_j + 2 a_max |s_k - s_j|)` (and the end cones), whose minimiser `j`
/// has `U_j = cap_j`, so `b_k <= U_k` follows from the row at `j` and the rows (Q4) between;
/// likewise for `L`. The end nodes are fixed by (Q2); bounding them too would leave the
/// inequalities without a strict interior. Fewer rows make the KKT system smaller.
fn constraint_matrix(
    grid: &SpeedGrid,
    env: &Envelope,
    b_start: f64,
    b_end: f64,
) -> (CscMatrix<f64>, Vec<f64>) {
    let s = &grid.s_m;
    let n = s.len();
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut rhs = vec![0.0; ZERO_ROWS];
    let mut put = |r: usize, c: usize, v: f64| {
        rows.push(r);
        cols.push(c);
        vals.push(v);
    };
    put(0, 0, 1.0);
    rhs[0] = b_start;
    put(1, n - 1, 1.0);
    rhs[1] = b_end;
    for j in 0..n {
        put(TIME_ROW, j, -1.0 / n as f64);
    }
    for j in 1..n - 1 {
        if env.upper_b[j] >= grid.node_cap(j) - ENVELOPE_TOLERANCE_B {
            put(rhs.len(), j, 1.0);
            rhs.push(env.upper_b[j]);
        }
        if env.lower_b[j] <= grid.floor_b + ENVELOPE_TOLERANCE_B {
            put(rhs.len(), j, -1.0);
            rhs.push(-env.lower_b[j]);
        }
    }
    for k in 0..n - 1 {
        let step = grid.slope_b * (s[k + 1] - s[k]);
        put(rhs.len(), k + 1, 1.0);
        put(rhs.len(), k, -1.0);
        rhs.push(step);
        put(rhs.len(), k, 1.0);
        put(rhs.len(), k + 1, -1.0);
        rhs.push(step);
    }
    let m = rhs.len();
    (CscMatrix::new_from_triplets(m, n, rows, cols, vals), rhs)
}
