//! The speed envelope of one vehicle on a fixed path and its exact arrival window.
//!
//! Implements the fixed-path speed model of Lipp and Boyd ("Minimum-time speed optimisation
//! over a fixed path", Int. J. Control 87(6), 2014; docs/model.md (16)), with the
//! squared speed `b(s) = v(s)^2` as the unknown function of arc length `s`:
//!
//! - (E1) speed limits: `v_min^2 <= b(s) <= v_max^2`;
//! - (E2) bank limit on arcs, docs/model.md (2) solved for the speed: `b(s) <= rho g tan(phi_max)`,
//!   i.e. `b(s) <= g tan(phi_max) / |kappa(s)|` with `kappa` the curvature;
//! - (E3) longitudinal acceleration: `dv/dt = v dv/ds = b'(s) / 2`, so `|a| <= a_max` is the
//!   linear constraint `|b'(s)| <= 2 a_max`;
//! - (E4) end conditions: `b(0) = v_start^2`, `b(l) = v_end^2`;
//! - (E5) travel time `T(b) = integral_0^l ds / sqrt(b(s))`, convex and decreasing in `b`.
//!
//! The constraints (E1)-(E4) are a box plus a Lipschitz bound, so the set of feasible `b` is a
//! lattice: the pointwise maximum (minimum) of two feasible profiles is feasible. Hence there is
//! one largest feasible profile `U(s)` and one smallest `L(s)`, and because (E5) decreases in
//! `b` pointwise, the earliest arrival is `T(U)` and the latest `T(L)`, exactly. Every time in
//! between is reached by a feasible profile (the feasible set is convex and `T` continuous).
//!
//! `U` and `L` are piecewise linear in `s`. They are computed by a forward and a backward pass
//! over the segment boundaries (where the bounds change), and then the kinks inside segments
//! (where a ramp of slope `±2 a_max` meets a bound or another ramp) are inserted as nodes, so
//! that between consecutive nodes `b` is linear and the time of each interval is exact:
//!
//! - (E6) `t_{k+1} - t_k = 2 (s_{k+1} - s_k) / (sqrt(b_k) + sqrt(b_{k+1}))` (constant
//!   acceleration between the nodes).

use crate::error::CoreError;
use crate::math::GRAVITY_MPS2;
use crate::path::Path;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};

/// Slack allowed when comparing squared speeds of the envelope, m^2/s^2. Squared speeds are of
/// order 10^2..10^3 and the passes add and take minima of at most a few thousand terms, so the
/// rounding error is below 1e-11; 1e-9 absorbs it without accepting any real violation (a speed
/// error of 1e-9 / (2 * 15) m/s, far below anything an autopilot resolves).
pub const ENVELOPE_TOLERANCE_B: f64 = 1e-9;

/// Nodes closer than this, metres, are merged when a grid is refined. A sub-micrometre interval
/// adds no resolution and would make the acceleration rows of the QP (divided by the interval
/// length) badly conditioned; moving a kink by a micrometre changes a travel time by less than
/// 1e-7 s.
pub const GRID_MERGE_TOLERANCE_M: f64 = 1e-6;

/// The speed limits of one vehicle that a speed profile must respect.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpeedLimits {
    /// Minimum airspeed, m/s.
    pub v_min_mps: f64,
    /// Maximum airspeed, m/s.
    pub v_max_mps: f64,
    /// Longitudinal acceleration limit (both signs), m/s^2.
    pub accel_max_mps2: f64,
    /// Bank-angle limit, radians (docs/model.md (2)); `None`: no bank limit beyond the path's own
    /// radius.
    pub bank_max_rad: Option<f64>,
}

impl SpeedLimits {
    /// The limits of `vehicle`. Without an explicit bank limit, the bank limit is the one that
    /// makes `r_min` the turning radius at `v_max` (docs/model.md (2) solved for `tan(phi_max)`),
    /// which is never binding on a path whose radius is at least `r_min`.
    pub fn of_vehicle(vehicle: &Vehicle) -> Self {
        let bank = vehicle.bank_max_rad.unwrap_or_else(|| {
            (vehicle.v_max_mps * vehicle.v_max_mps / (GRAVITY_MPS2 * vehicle.r_min_m)).atan()
        });
        SpeedLimits {
            v_min_mps: vehicle.v_min_mps,
            v_max_mps: vehicle.v_max_mps,
            accel_max_mps2: vehicle.accel_max_mps2,
            bank_max_rad: Some(bank),
        }
    }

    /// Checks every number.
    ///
    /// # Errors
    /// [`CoreError`] naming the field, e.g. `limits.v_min_mps: 25 is above v_max 20`.
    pub fn validate(&self) -> Result<(), CoreError> {
        CoreError::check_positive("limits.v_min_mps", self.v_min_mps)?;
        CoreError::check_positive("limits.v_max_mps", self.v_max_mps)?;
        if self.v_min_mps > self.v_max_mps {
            return Err(CoreError::invalid(
                "limits.v_min_mps",
                self.v_min_mps,
                format!("is above v_max {}", self.v_max_mps),
            ));
        }
        CoreError::check_positive("limits.accel_max_mps2", self.accel_max_mps2)?;
        if let Some(b) = self.bank_max_rad {
            CoreError::check_positive("limits.bank_max_rad", b)?;
            if b >= std::f64::consts::FRAC_PI_2 {
                return Err(CoreError::invalid(
                    "limits.bank_max_rad",
                    b,
                    "must be below 90 degrees",
                ));
            }
        }
        Ok(())
    }

    /// Largest squared speed allowed where the path has curvature `kappa` (1/m): `v_max^2`,
    /// lowered on arcs by the bank limit (E2), docs/model.md (2).
    pub fn squared_speed_cap(&self, curvature_abs: f64) -> f64 {
        let vmax2 = self.v_max_mps * self.v_max_mps;
        match self.bank_max_rad {
            Some(phi) if curvature_abs > 0.0 => vmax2.min(GRAVITY_MPS2 * phi.tan() / curvature_abs),
            _ => vmax2,
        }
    }
}

/// Earliest and latest arrival at the end of a path, seconds from the start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArrivalWindow {
    /// Earliest arrival (flying the largest feasible speed profile), s.
    pub earliest_s: f64,
    /// Latest arrival (flying the smallest feasible speed profile), s.
    pub latest_s: f64,
}

impl ArrivalWindow {
    /// Whether `arrival_s` lies in the window, with `tolerance_s` of slack on either side.
    pub fn contains(&self, arrival_s: f64, tolerance_s: f64) -> bool {
        arrival_s >= self.earliest_s - tolerance_s && arrival_s <= self.latest_s + tolerance_s
    }
}

/// A grid of arc-length nodes with the squared-speed cap of each interval between them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SpeedGrid {
    /// Node arc lengths, m, strictly increasing from 0 to the path length.
    pub s_m: Vec<f64>,
    /// Cap on `b` over each interval `[s_k, s_{k+1}]` (E1, E2), m^2/s^2.
    pub cap_b: Vec<f64>,
    /// Floor on `b` everywhere, `v_min^2` (E1), m^2/s^2.
    pub floor_b: f64,
    /// Slope limit of `b` per metre, `2 a_max` (E3), m/s^2.
    pub slope_b: f64,
}

impl SpeedGrid {
    /// The grid of the segment boundaries of `path`: one interval per non-empty segment, capped
    /// by (E1)-(E2) with the segment's largest curvature.
    ///
    /// # Errors
    /// [`CoreError`] when the limits are invalid or the path is empty.
    pub fn of_path<P: Path + ?Sized>(path: &P, limits: &SpeedLimits) -> Result<Self, CoreError> {
        limits.validate()?;
        let length = CoreError::check_positive("path.length", path.length())?;
        let mut s_m = vec![0.0];
        let mut cap_b = Vec::new();
        let mut s = 0.0;
        for seg in path.segments() {
            if seg.length_m <= GRID_MERGE_TOLERANCE_M {
                continue;
            }
            let kappa = seg.curvature_start.abs().max(seg.curvature_end.abs());
            s += seg.length_m;
            s_m.push(s);
            cap_b.push(limits.squared_speed_cap(kappa));
        }
        if cap_b.is_empty() {
            return Err(CoreError::invalid("path.length", length, "has no segment"));
        }
        // The last boundary is the path length itself (sums of segment lengths may round).
        *s_m.last_mut().expect("non-empty") = length;
        Ok(SpeedGrid {
            s_m,
            cap_b,
            floor_b: limits.v_min_mps * limits.v_min_mps,
            slope_b: 2.0 * limits.accel_max_mps2,
        })
    }

    /// Cap on `b` at node `k`: the smaller cap of the intervals around it.
    pub fn node_cap(&self, k: usize) -> f64 {
        let left = if k > 0 { self.cap_b[k - 1] } else { f64::INFINITY };
        let right = self.cap_b.get(k).copied().unwrap_or(f64::INFINITY);
        left.min(right)
    }

    /// The same grid with each interval split into pieces so that there are about
    /// `intervals` in all (each segment gets at least one, in proportion to its length), and
    /// with the `extra` arc lengths inserted as nodes.
    pub fn refined(&self, intervals: usize, extra: &[f64]) -> Self {
        let length = *self.s_m.last().expect("grid has nodes");
        let mut points: Vec<(f64, f64)> = Vec::new(); // (node, cap of the interval after it)
        for k in 0..self.cap_b.len() {
            let (a, b) = (self.s_m[k], self.s_m[k + 1]);
            let pieces = ((intervals as f64) * (b - a) / length).round().max(1.0) as usize;
            for j in 0..pieces {
                points.push((a + (b - a) * j as f64 / pieces as f64, self.cap_b[k]));
            }
        }
        for &x in extra {
            if x > 0.0 && x < length {
                let k = self.s_m.partition_point(|&v| v <= x).saturating_sub(1);
                points.push((x, self.cap_b[k.min(self.cap_b.len() - 1)]));
            }
        }
        points.sort_by(|p, q| p.0.total_cmp(&q.0));
        let mut s_m: Vec<f64> = Vec::with_capacity(points.len() + 1);
        let mut cap_b = Vec::with_capacity(points.len());
        for (x, cap) in points {
            match s_m.last() {
                Some(&last) if x - last <= GRID_MERGE_TOLERANCE_M => {}
                _ => {
                    s_m.push(x);
                    cap_b.push(cap);
                }
            }
        }
        if length - s_m.last().copied().unwrap_or(0.0) <= GRID_MERGE_TOLERANCE_M && s_m.len() > 1 {
            s_m.pop();
            cap_b.pop();
        }
        s_m.push(length);
        SpeedGrid {
            s_m,
            cap_b,
            floor_b: self.floor_b,
            slope_b: self.slope_b,
        }
    }
}

/// The largest and smallest feasible squared-speed profiles at the nodes of a grid.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Envelope {
    /// `U` at each node, m^2/s^2.
    pub upper_b: Vec<f64>,
    /// `L` at each node, m^2/s^2.
    pub lower_b: Vec<f64>,
}

impl Envelope {
    /// Forward and backward passes of (E1)-(E4) over `grid` with end values `b_start`, `b_end`.
    ///
    /// # Errors
    /// [`CoreError::Infeasible`] when no profile meets the limits (an end speed that cannot be
    /// reached or left within the acceleration limit, or an arc too tight for `v_min`).
    pub fn of_grid(grid: &SpeedGrid, b_start: f64, b_end: f64) -> Result<Self, CoreError> {
        let n = grid.s_m.len();
        let ds = |k: usize| grid.s_m[k + 1] - grid.s_m[k];
        let m = grid.slope_b;
        let mut up = vec![0.0; n];
        let mut lo = vec![0.0; n];
        up[0] = grid.node_cap(0).min(b_start);
        lo[0] = grid.floor_b.max(b_start);
        for k in 1..n {
            up[k] = grid.node_cap(k).min(up[k - 1] + m * ds(k - 1));
            lo[k] = grid.floor_b.max(lo[k - 1] - m * ds(k - 1));
        }
        up[n - 1] = up[n - 1].min(b_end);
        lo[n - 1] = lo[n - 1].max(b_end);
        for k in (0..n - 1).rev() {
            up[k] = up[k].min(up[k + 1] + m * ds(k));
            lo[k] = lo[k].max(lo[k + 1] - m * ds(k));
        }
        let tol = ENVELOPE_TOLERANCE_B;
        let bad_end = |what: &str, v: f64| {
            CoreError::Infeasible(format!(
                "{what} speed {:.3} m/s cannot be flown on this path within the limits \
                 (acceleration, bank or speed range)",
                v.sqrt()
            ))
        };
        if up[0] < b_start - tol || lo[0] > b_start + tol {
            return Err(bad_end("start", b_start));
        }
        if up[n - 1] < b_end - tol || lo[n - 1] > b_end + tol {
            return Err(bad_end("end", b_end));
        }
        if let Some(k) = (0..n).find(|&k| lo[k] > up[k] + tol) {
            return Err(CoreError::Infeasible(format!(
                "no speed profile fits at arc length {:.3} m: the limits allow at most {:.3} m/s \
                 but at least {:.3} m/s is needed",
                grid.s_m[k],
                up[k].max(0.0).sqrt(),
                lo[k].sqrt()
            )));
        }
        // Where the bounds cross by less than the tolerance (rounding where the envelope
        // pinches, e.g. a start at v_max), the only feasible value is between them: both
        // become their midpoint, so that `lo <= up` holds exactly at every node and clamping
        // into the envelope is always defined.
        for k in 0..n {
            if lo[k] > up[k] {
                let mid = 0.5 * (lo[k] + up[k]);
                (lo[k], up[k]) = (mid, mid);
            }
        }
        Ok(Envelope {
            upper_b: up,
            lower_b: lo,
        })
    }

    /// Arc lengths strictly inside intervals where `U` or `L` has a kink: where a ramp of
    /// slope `±2 a_max` meets the cap (or floor) or the opposite ramp.
    pub fn kinks(&self, grid: &SpeedGrid) -> Vec<f64> {
        let m = grid.slope_b;
        let mut out = Vec::new();
        let mut push_inside = |x: f64, a: f64, b: f64| {
            if x > a + GRID_MERGE_TOLERANCE_M && x < b - GRID_MERGE_TOLERANCE_M {
                out.push(x);
            }
        };
        for k in 0..grid.cap_b.len() {
            let (a, b) = (grid.s_m[k], grid.s_m[k + 1]);
            // U(s) = min(cap, U_k + m (s - a), U_{k+1} + m (b - s)).
            let (u0, u1, cap) = (self.upper_b[k], self.upper_b[k + 1], grid.cap_b[k]);
            let rise = a + (cap - u0) / m;
            let fall = b - (cap - u1) / m;
            if rise < fall {
                push_inside(rise, a, b);
                push_inside(fall, a, b);
            } else {
                push_inside((u1 - u0 + m * (a + b)) / (2.0 * m), a, b);
            }
            // L(s) = max(floor, L_k - m (s - a), L_{k+1} - m (b - s)).
            let (l0, l1, floor) = (self.lower_b[k], self.lower_b[k + 1], grid.floor_b);
            let drop = a + (l0 - floor) / m;
            let climb = b - (l1 - floor) / m;
            if drop < climb {
                push_inside(drop, a, b);
                push_inside(climb, a, b);
            } else {
                push_inside((l0 - l1 + m * (a + b)) / (2.0 * m), a, b);
            }
        }
        out
    }
}

/// Travel time of the squared-speed profile `b_mps2` at nodes `s_m`, linear in `s` between
/// nodes (constant acceleration), by (E6), seconds.
pub fn travel_time_s(s_m: &[f64], b_mps2: &[f64]) -> f64 {
    node_times_s(s_m, b_mps2).last().copied().unwrap_or(0.0)
}

/// Time at each node of the squared-speed profile `b_mps2` at nodes `s_m`, by (E6), seconds.
pub fn node_times_s(s_m: &[f64], b_mps2: &[f64]) -> Vec<f64> {
    let mut t = Vec::with_capacity(s_m.len());
    let mut acc = 0.0;
    t.push(0.0);
    for k in 0..s_m.len().saturating_sub(1) {
        let ds = s_m[k + 1] - s_m[k];
        acc += 2.0 * ds / (b_mps2[k].max(0.0).sqrt() + b_mps2[k + 1].max(0.0).sqrt());
        t.push(acc);
    }
    t
}

/// Checks that a requested end speed lies in the speed range.
fn check_speed(field: &str, v: f64, limits: &SpeedLimits) -> Result<f64, CoreError> {
    CoreError::check_positive(field, v)?;
    if v < limits.v_min_mps || v > limits.v_max_mps {
        return Err(CoreError::invalid(
            field,
            v,
            format!(
                "is outside the speed range [{}, {}] m/s",
                limits.v_min_mps, limits.v_max_mps
            ),
        ));
    }
    Ok(v)
}

/// The envelope of a path on the grid of its segment boundaries refined by the envelope's
/// kinks, so that `U` and `L` are linear between the nodes.
pub(crate) fn exact_envelope<P: Path + ?Sized>(
    path: &P,
    limits: &SpeedLimits,
    v_start_mps: f64,
    v_end_mps: f64,
) -> Result<(SpeedGrid, Envelope), CoreError> {
    check_speed("v_start_mps", v_start_mps, limits)?;
    check_speed("v_end_mps", v_end_mps, limits)?;
    let coarse = SpeedGrid::of_path(path, limits)?;
    let (b0, b1) = (v_start_mps * v_start_mps, v_end_mps * v_end_mps);
    let env = Envelope::of_grid(&coarse, b0, b1)?;
    let kinks = env.kinks(&coarse);
    let fine = coarse.refined(0, &kinks);
    let env = Envelope::of_grid(&fine, b0, b1)?;
    Ok((fine, env))
}

/// The exact earliest and latest arrival at the end of `path` for a vehicle that starts at
/// `v_start_mps`, must end at `v_end_mps` and respects `limits` ((E1)-(E6) above). Costs a few
/// passes over the segments: cheap enough for every fitness evaluation of the planner.
///
/// # Errors
/// [`CoreError::InvalidParameter`] for bad limits or an end speed outside the speed range;
/// [`CoreError::Infeasible`] when no speed profile satisfies the limits on this path.
pub fn arrival_window<P: Path + ?Sized>(
    path: &P,
    limits: &SpeedLimits,
    v_start_mps: f64,
    v_end_mps: f64,
) -> Result<ArrivalWindow, CoreError> {
    let (grid, env) = exact_envelope(path, limits, v_start_mps, v_end_mps)?;
    Ok(ArrivalWindow {
        earliest_s: travel_time_s(&grid.s_m, &env.upper_b),
        latest_s: travel_time_s(&grid.s_m, &env.lower_b),
    })
}
