//! The minimum pairwise separation of vehicles flying known tracks, docs/model.md (5): the value, the
//! pair and the time of the closest approach over `[0, T]`.
//!
//! Exact stepping (after the conflict-free intervals of Chen et al.
//! 2018's separation test): two vehicles close in on each other at most at `v_i + v_j`, so from
//! a distance `d` their distance cannot fall below a target `d*` for `(d - d*) / (v_i + v_j)`
//! seconds. A second bound uses the accelerations: the distance `r(t) = |p_i - p_j|` satisfies
//! `r'' = r_hat . a_rel + (|v_rel|^2 - r'^2) / r >= -|a_rel| >= -(a_i + a_j)`, so
//! `r(t + h) >= r + r' h - (a_i + a_j) h^2 / 2`; the step is the larger of the two safe steps.
//! The target is the running minimum minus [`SEPARATION_GUARD_M`], so no sample skips a dip
//! deeper than that guard; every sampled local minimum is then refined on its bracket, which
//! gives the true minimum (to [`GOLDEN_TOL_S`]) on the smooth local piece: the zero of the
//! distance rate by the Illinois method where the rates at the samples bracket one (a few
//! evaluations), golden-section search otherwise.
//!
//! Before any pair is scanned, a coarse pass ([`COARSE_INTERVALS`] equally spaced times, one
//! state per vehicle per time) gives an attained distance as the starting running minimum:
//! the steps of every scan grow with the distance above the running minimum, so a low start
//! keeps the scans of far-apart pairs short.
//!
//! # Certificate
//!
//! The reported minimum ([`MinSeparation::distance_m`]) is a distance actually attained, so it
//! is never below the true minimum; [`MinSeparation::lower_bound_m`] is a proven lower bound of
//! it. Between two consecutive samples `(t0, d0, r0)` and `(t1, d1, r1)` (`h = t1 - t0`) the
//! distance stays above
//!
//! - `(d0 + d1 - v_sum h) / 2`: it changes at most at the closing speed bound `v_sum`;
//! - the lower of `d0`, `d1` and the meeting point of the tangent parabolas
//!   `d0 + r0 tau - a_sum tau^2 / 2` and `d1 - r1 (h - tau) - a_sum (h - tau)^2 / 2`: with
//!   `r'' >= -a_sum` (above), the distance lies above both parabolas, whose difference is
//!   linear in `tau`, so the least of their upper envelope is at an end or at that point
//!   (`interval_lower_bound`).
//!
//! Where an interval's bound falls more than [`SEPARATION_CERTIFICATE_TOL_M`] below the running
//! minimum (and below the level the caller needs, `stop_below_m` when positive), the interval
//! is halved (`certify_interval`); each halving divides the parabolas' slack, about
//! `a_sum h^2 / 8`, by four. The bound of a pair is the least over its intervals; pairs that
//! the coarse pass keeps above the running minimum are above the reported minimum anyway. So
//! `distance_m - lower_bound_m` is the scan's error bound: at most
//! [`SEPARATION_CERTIFICATE_TOL_M`] (a millimetre) for a full scan, unless the interval cap
//! [`CERTIFY_MAX_DEPTH`] stopped the halving (a kink of the distance at a collision). The
//! bounds hold for any tracks whose [`Track::speed_bound_mps`] and [`Track::accel_bound_mps2`]
//! are true bounds and whose velocity is the derivative of their position; the arithmetic is
//! ordinary floating point, whose rounding (below a nanometre at kilometre distances) is far
//! below the tolerance. A scan that stops early (below `stop_below_m`) proves only that the
//! minimum is below that level, and reports a lower bound of 0.

use crate::dubins::DubinsPath;
use crate::fresnel::{advance as advance_segment, segment_sharpness};
use crate::path::{Path, Segment};
use crate::plan::MinSeparation;
use crate::pose::Pose;
use crate::separation_broad_phase::{candidate_pairs, closest_pair};

/// No step of the scan skips an approach more than this below the running minimum, metres.
/// Half a metre is far below any safety distance in use (tens of metres) and far above the
/// rounding of positions; each sampled local minimum is refined further, and the certificate
/// (module docs) halves the steps near the minimum until the proven bound is within
/// [`SEPARATION_CERTIFICATE_TOL_M`] of the reported minimum.
pub const SEPARATION_GUARD_M: f64 = 0.5;

/// Refinement of a local minimum (rate zero or golden section) stops when the bracket is
/// shorter than this, seconds. At the
/// closing speeds of small fixed-wing aircraft (below 100 m/s) the distance changes by less
/// than a millimetre over such a bracket near its minimum (the change is second order there).
pub const GOLDEN_TOL_S: f64 = 1e-5;

/// A sampled local minimum is refined when it lies within this of the running minimum, metres:
/// any local minimum higher than that cannot become the overall minimum after refinement,
/// because the scan bounds every dip between samples by the guard (and the certificate proves
/// the bound it reports either way).
const REFINE_BAND_M: f64 = SEPARATION_GUARD_M;

/// A vehicle's motion over time, as the separation scan needs it.
pub trait Track: Sync {
    /// Position `(x, y)` in metres and velocity `(vx, vy)` in m/s at time `t` seconds.
    fn state_at(&self, t: f64) -> ([f64; 2], [f64; 2]);
    /// An upper bound of the speed over the horizon, m/s.
    fn speed_bound_mps(&self) -> f64;
    /// An upper bound of the norm of the acceleration over the horizon, m/s^2.
    fn accel_bound_mps2(&self) -> f64;
}

/// A Dubins path flown at one constant speed from time 0 (the paper's model).
#[derive(Debug, Clone, Copy)]
pub struct ConstantSpeedTrack<'a> {
    /// The path.
    pub path: &'a DubinsPath,
    /// The speed, m/s.
    pub speed_mps: f64,
}

impl Track for ConstantSpeedTrack<'_> {
    fn state_at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let p = self.path.pose_at(self.speed_mps * t.max(0.0));
        let (s, c) = p.heading.sin_cos();
        ([p.x, p.y], [self.speed_mps * c, self.speed_mps * s])
    }

    fn speed_bound_mps(&self) -> f64 {
        self.speed_mps
    }

    /// Centripetal acceleration on the arcs, `v^2 / rho`; zero on the straight.
    fn accel_bound_mps2(&self) -> f64 {
        self.speed_mps * self.speed_mps / self.path.radius_m
    }
}

/// A Dubins path flown at one constant speed from time 0, like [`ConstantSpeedTrack`], with the
/// start pose of each segment (and the sine and cosine of its heading) computed once: a state
/// costs one segment advance instead of up to three. The states are bit-for-bit those of
/// [`ConstantSpeedTrack`] in position (the same operations in the same order on the same
/// numbers) and in velocity up to rounding (the heading is not renormalised to `[0, 2 pi)`
/// before its sine and cosine, which saves one of them per state).
#[derive(Debug, Clone, Copy)]
pub struct PreparedTrack {
    /// Start pose of each segment.
    starts: [Pose; 3],
    /// `(sin, cos)` of each segment's start heading.
    start_sin_cos: [(f64, f64); 3],
    /// Turn direction of each segment (+1 left, -1 right, 0 straight).
    dirs: [f64; 3],
    /// Segment lengths, metres.
    lengths_m: [f64; 3],
    /// Total length, metres.
    length_m: f64,
    /// Turning radius, metres.
    radius_m: f64,
    /// Speed, m/s.
    speed_mps: f64,
}

impl PreparedTrack {
    /// The track of `path` flown at `speed_mps`.
    pub fn new(path: &DubinsPath, speed_mps: f64) -> Self {
        let dirs = path.word.directions();
        let radius_m = path.radius_m;
        let lengths_m = path.segment_lengths_m;
        let mut starts = [path.start; 3];
        for k in 1..3 {
            starts[k] = advance(starts[k - 1], dirs[k - 1], radius_m, lengths_m[k - 1]);
        }
        let start_sin_cos = starts.map(|p| (p.heading.sin(), p.heading.cos()));
        PreparedTrack {
            starts,
            start_sin_cos,
            dirs,
            lengths_m,
            length_m: path.length(),
            radius_m,
            speed_mps,
        }
    }

    /// Position and unit heading vector `(cos, sin)` at arc length `s` (the position as
    /// [`DubinsPath::pose_at`]; the heading vector of the unnormalised heading, which differs
    /// from that of the normalised one only in rounding).
    fn position_and_direction(&self, s: f64) -> ([f64; 2], [f64; 2]) {
        // `max`/`min`, not `clamp`: no panic for a track of a NaN length.
        let mut remaining = s.max(0.0).min(self.length_m);
        let mut k = 0;
        while k < 2 && remaining > self.lengths_m[k] {
            remaining -= self.lengths_m[k];
            k += 1;
        }
        let step = remaining.min(self.lengths_m[k]);
        let pose = self.starts[k];
        let (sin_h, cos_h) = self.start_sin_cos[k];
        let dir = self.dirs[k];
        if dir == 0.0 {
            ([pose.x + step * cos_h, pose.y + step * sin_h], [cos_h, sin_h])
        } else {
            let h1 = pose.heading + dir * (step / self.radius_m);
            let (sin_h1, cos_h1) = h1.sin_cos();
            (
                [
                    pose.x + dir * self.radius_m * (sin_h1 - sin_h),
                    pose.y - dir * self.radius_m * (cos_h1 - cos_h),
                ],
                [cos_h1, sin_h1],
            )
        }
    }
}

/// Moves `pose` by arc length `s` along a segment of direction `dir` and radius `radius` (the
/// same operations as the Dubins module's own advance, docs/model.md (10)).
fn advance(pose: Pose, dir: f64, radius: f64, s: f64) -> Pose {
    let h = pose.heading;
    if dir == 0.0 {
        Pose::new(pose.x + s * h.cos(), pose.y + s * h.sin(), h)
    } else {
        let h1 = h + dir * (s / radius);
        Pose::new(
            pose.x + dir * radius * (h1.sin() - h.sin()),
            pose.y - dir * radius * (h1.cos() - h.cos()),
            h1,
        )
    }
}

impl Track for PreparedTrack {
    fn state_at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let (p, [c, s]) = self.position_and_direction(self.speed_mps * t.max(0.0));
        (p, [self.speed_mps * c, self.speed_mps * s])
    }

    fn speed_bound_mps(&self) -> f64 {
        self.speed_mps
    }

    /// Centripetal acceleration on the arcs, `v^2 / rho`; zero on the straight.
    fn accel_bound_mps2(&self) -> f64 {
        self.speed_mps * self.speed_mps / self.radius_m
    }
}

/// Any path given by its [`Segment`]s (straights, arcs, clothoid transitions: an elongated
/// Dubins path, a continuous-curvature path) flown at one constant speed from time 0. The
/// position of a transition is its exact Fresnel integral ([`crate::fresnel`]) and the velocity
/// the speed along the exact heading `psi0 + kappa0 s + sigma s^2 / 2`, the derivative of that
/// position; the curvature of a segment is linear in arc length, so its magnitude is largest at
/// an end and `v^2 max |kappa|` over the segment ends bounds the acceleration. These are the
/// conditions of the certificate (module docs): the separation of such tracks is certified as
/// that of Dubins tracks is.
#[derive(Debug, Clone)]
pub struct SegmentTrack {
    /// The segments of the path.
    pieces: Vec<Segment>,
    /// Sharpness of each segment, 1/m^2 (0 for straights and arcs).
    sharpness: Vec<f64>,
    /// Arc length at the end of each segment, metres.
    ends_m: Vec<f64>,
    /// Speed, m/s.
    speed_mps: f64,
    /// Largest curvature magnitude at the segment ends, 1/m.
    max_curvature: f64,
}

impl SegmentTrack {
    /// The track of `path` flown at `speed_mps`.
    pub fn new<P: Path + ?Sized>(path: &P, speed_mps: f64) -> Self {
        let pieces = path.segments();
        let mut ends_m = Vec::with_capacity(pieces.len());
        let mut total = 0.0;
        for p in &pieces {
            total += p.length_m;
            ends_m.push(total);
        }
        let sharpness = pieces.iter().map(segment_sharpness).collect();
        let max_curvature = pieces
            .iter()
            .map(|p| p.curvature_start.abs().max(p.curvature_end.abs()))
            .fold(0.0, f64::max);
        SegmentTrack {
            pieces,
            sharpness,
            ends_m,
            speed_mps,
            max_curvature,
        }
    }
}

impl Track for SegmentTrack {
    fn state_at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let s = self.speed_mps * t.max(0.0);
        let k = self
            .ends_m
            .partition_point(|&end| end < s)
            .min(self.pieces.len().saturating_sub(1));
        let Some(piece) = self.pieces.get(k) else {
            return ([f64::NAN; 2], [0.0; 2]);
        };
        let begin = if k == 0 { 0.0 } else { self.ends_m[k - 1] };
        let local = (s - begin).max(0.0).min(piece.length_m);
        let p = advance_segment(piece.start, piece.curvature_start, self.sharpness[k], local);
        let (sin_h, cos_h) = p.heading.sin_cos();
        ([p.x, p.y], [self.speed_mps * cos_h, self.speed_mps * sin_h])
    }

    fn speed_bound_mps(&self) -> f64 {
        self.speed_mps
    }

    /// Centripetal acceleration at the largest curvature, `v^2 kappa_max`.
    fn accel_bound_mps2(&self) -> f64 {
        self.speed_mps * self.speed_mps * self.max_curvature
    }
}

/// Distance and its rate of change between two tracks at time `t`.
fn distance_and_rate<A: Track, B: Track>(a: &A, b: &B, t: f64) -> (f64, f64) {
    let (pa, va) = a.state_at(t);
    let (pb, vb) = b.state_at(t);
    let r = [pa[0] - pb[0], pa[1] - pb[1]];
    let v = [va[0] - vb[0], va[1] - vb[1]];
    // No overflow or underflow at the distances of vehicles, so the plain root (cheaper than
    // `hypot`) is exact to rounding.
    let d = (r[0] * r[0] + r[1] * r[1]).sqrt();
    let rate = if d > 0.0 {
        (r[0] * v[0] + r[1] * v[1]) / d
    } else {
        0.0
    };
    (d, rate)
}

/// The longest step from a state at distance `d` with rate `rate` over which the distance
/// provably stays at or above `d - gap`, for closing speed bound `v_sum` and acceleration bound
/// `a_sum` (module docs).
fn safe_step_s(gap: f64, rate: f64, v_sum: f64, a_sum: f64) -> f64 {
    let first = if v_sum > 0.0 { gap / v_sum } else { f64::INFINITY };
    let second = if a_sum > 0.0 {
        (rate + (rate * rate + 2.0 * a_sum * gap).sqrt()) / a_sum
    } else if rate < 0.0 {
        gap / -rate
    } else {
        f64::INFINITY
    };
    first.max(second)
}

/// Golden-section search of the minimum distance on `[lo, hi]`; returns `(distance, time)`.
/// The fallback of [`refine_minimum`] when the rates at the samples do not bracket a zero.
fn golden_minimum<A: Track, B: Track>(a: &A, b: &B, mut lo: f64, mut hi: f64) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let dist = |t: f64| distance_and_rate(a, b, t).0;
    let mut x1 = hi - INV_PHI * (hi - lo);
    let mut x2 = lo + INV_PHI * (hi - lo);
    let (mut f1, mut f2) = (dist(x1), dist(x2));
    while hi - lo > GOLDEN_TOL_S {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - INV_PHI * (hi - lo);
            f1 = dist(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + INV_PHI * (hi - lo);
            f2 = dist(x2);
        }
    }
    if f1 <= f2 {
        (f1, x1)
    } else {
        (f2, x2)
    }
}

/// One sample of a pair's distance: time (s), distance (m) and its rate of change (m/s). A
/// virtual sample before the start or after the horizon has an infinite distance.
#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    d: f64,
    rate: f64,
}

/// Most iterations of [`rate_zero`]: the Illinois method converges superlinearly and takes
/// well under ten steps to [`GOLDEN_TOL_S`] on the brackets of the scan; the cap only bounds
/// a pathological bracket (the bracket still shrinks every step, so the result stays a
/// distance actually attained inside it).
const RATE_ZERO_MAX_ITERATIONS: usize = 64;

/// The minimum distance in a bracket `[lo, hi]` whose rate goes from negative to positive:
/// the zero of the rate by the Illinois (modified regula falsi) method, to [`GOLDEN_TOL_S`].
/// Returns the least `(distance, time)` evaluated (the end samples included).
fn rate_zero<A: Track, B: Track>(a: &A, b: &B, mut lo: Sample, mut hi: Sample) -> (f64, f64) {
    let mut best = if lo.d <= hi.d { (lo.d, lo.t) } else { (hi.d, hi.t) };
    // Which end moved last: the other end's rate is halved when the same end moves twice
    // (the Illinois modification, which keeps the convergence superlinear).
    let mut last_moved = 0i8;
    let (mut r_lo, mut r_hi) = (lo.rate, hi.rate);
    for _ in 0..RATE_ZERO_MAX_ITERATIONS {
        if hi.t - lo.t <= GOLDEN_TOL_S {
            break;
        }
        // Secant point, kept half a tolerance inside the bracket so that every step shrinks
        // it and a step just past the zero closes it.
        let margin = 0.5 * GOLDEN_TOL_S;
        // `max`/`min`, not `clamp`: a NaN secant (equal rates) falls back to the bracket's low end.
        let t = ((lo.t * r_hi - hi.t * r_lo) / (r_hi - r_lo))
            .max(lo.t + margin)
            .min(hi.t - margin);
        let (d, rate) = distance_and_rate(a, b, t);
        if d < best.0 {
            best = (d, t);
        }
        if rate < 0.0 {
            lo = Sample { t, d, rate };
            r_lo = rate;
            if last_moved < 0 {
                r_hi *= 0.5;
            }
            last_moved = -1;
        } else if rate > 0.0 {
            hi = Sample { t, d, rate };
            r_hi = rate;
            if last_moved > 0 {
                r_lo *= 0.5;
            }
            last_moved = 1;
        } else {
            break;
        }
    }
    best
}

/// Refines a sampled local minimum `mid` (`mid.d <= lo.d`, `mid.d <= hi.d`) to the minimum
/// distance on its bracket `[lo.t, hi.t]`; returns `(distance, time)`. The rates at the
/// samples say on which side of `mid` the minimum lies: where the rate changes sign from
/// negative to positive the zero of the rate is found by [`rate_zero`]; a minimum at the start
/// or at the horizon (virtual neighbour) is `mid` itself when the rate points outwards. Other
/// sign patterns (a wiggle between samples) fall back to golden-section search on the whole
/// bracket.
fn refine_minimum<A: Track, B: Track>(a: &A, b: &B, lo: Sample, mid: Sample, hi: Sample) -> (f64, f64) {
    if mid.rate == 0.0 {
        return (mid.d, mid.t);
    }
    if mid.rate < 0.0 {
        if !hi.d.is_finite() {
            // Still closing at the horizon: the minimum is at the end.
            return (mid.d, mid.t);
        }
        if hi.rate > 0.0 {
            return rate_zero(a, b, mid, hi);
        }
    } else {
        if !lo.d.is_finite() {
            // Already opening at the start: the minimum is at the start.
            return (mid.d, mid.t);
        }
        if lo.rate < 0.0 {
            return rate_zero(a, b, lo, mid);
        }
    }
    let lo_t = if lo.d.is_finite() { lo.t } else { mid.t };
    let hi_t = if hi.d.is_finite() { hi.t } else { mid.t };
    let (d, t) = golden_minimum(a, b, lo_t, hi_t);
    if d < mid.d {
        (d, t)
    } else {
        (mid.d, mid.t)
    }
}

/// A proven lower bound of a pair's distance over the interval between samples `s0` and `s1`
/// (module docs, "Certificate"): the larger of the closing-speed bound
/// `(d0 + d1 - v_sum h) / 2` and the least of `d0`, `d1` and the meeting point of the two
/// tangent parabolas `d0 + r0 tau - a_sum tau^2 / 2` (from the left end) and
/// `d1 - r1 (h - tau) - a_sum (h - tau)^2 / 2` (from the right end), between which the
/// distance stays.
fn interval_lower_bound(s0: Sample, s1: Sample, v_sum: f64, a_sum: f64) -> f64 {
    let h = s1.t - s0.t;
    let speed_bound = 0.5 * (s0.d + s1.d - v_sum * h);
    let mut accel_bound = s0.d.min(s1.d);
    // The difference of the two parabolas is linear in tau (the tau^2 terms cancel).
    let slope = s0.rate - s1.rate - a_sum * h;
    if slope != 0.0 {
        let tc = -(s0.d - s1.d + s1.rate * h + 0.5 * a_sum * h * h) / slope;
        if tc > 0.0 && tc < h {
            accel_bound = accel_bound.min(s0.d + s0.rate * tc - 0.5 * a_sum * tc * tc);
        }
    }
    speed_bound.max(accel_bound)
}

/// Most halvings of one interval of the scan by `certify_interval`: each halving divides
/// the slack of the tangent-parabola bound (about `a_sum h^2 / 8`) by four, so twenty take an
/// interval of a second to a microsecond, far below what [`SEPARATION_CERTIFICATE_TOL_M`]
/// needs; the cap only bounds the work where the distance has a kink (a collision).
pub const CERTIFY_MAX_DEPTH: u32 = 20;

/// The certified lower bound of the minimum is refined until it is within this of the reported
/// minimum, metres (unless it already clears the level the caller needs): a millimetre, far
/// below any safety distance (tens of metres) and any positioning accuracy, and reached within
/// a few halvings of the scan's steps.
pub const SEPARATION_CERTIFICATE_TOL_M: f64 = 1e-3;

/// The certified lower bound of a pair's distance between samples `s0` and `s1`: the
/// [`interval_lower_bound`], the interval halved (new samples, which may lower `best`) while
/// the bound is below both `best - SEPARATION_CERTIFICATE_TOL_M` and `need_m`, down to
/// [`CERTIFY_MAX_DEPTH`] halvings.
#[allow(clippy::too_many_arguments)]
fn certify_interval<A: Track, B: Track>(
    a: &A,
    b: &B,
    s0: Sample,
    s1: Sample,
    v_sum: f64,
    a_sum: f64,
    need_m: f64,
    best: &mut (f64, f64),
) -> (f64, bool) {
    let mut improved = false;
    let mut lower = f64::INFINITY;
    let mut stack = [(s0, s1, 0u32); CERTIFY_MAX_DEPTH as usize + 2];
    let mut top = 1;
    while top > 0 {
        top -= 1;
        let (l, r, depth) = stack[top];
        let bound = interval_lower_bound(l, r, v_sum, a_sum);
        let target = (best.0 - SEPARATION_CERTIFICATE_TOL_M).min(need_m);
        if bound >= target || depth >= CERTIFY_MAX_DEPTH || top + 2 > stack.len() {
            lower = lower.min(bound);
            continue;
        }
        let t = 0.5 * (l.t + r.t);
        let (d, rate) = distance_and_rate(a, b, t);
        if d < best.0 {
            *best = (d, t);
            improved = true;
        }
        let mid = Sample { t, d, rate };
        stack[top] = (l, mid, depth + 1);
        stack[top + 1] = (mid, r, depth + 1);
        top += 2;
    }
    (lower, improved)
}

/// What the scan of one pair found.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairScan {
    /// Whether the pair lowered the running minimum.
    improved: bool,
    /// A proven lower bound of the pair's distance over the horizon (0 when the scan stopped
    /// early).
    lower_m: f64,
}

/// Scans one pair over `[0, horizon_s]`, lowering `best` (value and time) when the pair comes
/// closer, and certifies a lower bound of the pair's distance (module docs). Stops early once
/// `best` falls below `stop_below_m`. The certificate is refined where it is below
/// `need_m` (pass infinity for the tightest bound).
pub(crate) fn scan_pair<A: Track, B: Track>(
    a: &A,
    b: &B,
    horizon_s: f64,
    best: &mut (f64, f64),
    stop_below_m: f64,
    need_m: f64,
) -> PairScan {
    let v_sum = a.speed_bound_mps() + b.speed_bound_mps();
    let a_sum = a.accel_bound_mps2() + b.accel_bound_mps2();
    let mut improved = false;
    let mut lower_m = f64::INFINITY;
    // The last two samples; before t = 0 a virtual sample at +inf, so a minimum at the start
    // is bracketed too.
    let virtual_start = Sample {
        t: 0.0,
        d: f64::INFINITY,
        rate: 0.0,
    };
    let mut prev2 = virtual_start;
    let mut prev1 = virtual_start;
    let mut t = 0.0;
    loop {
        let (d, rate) = distance_and_rate(a, b, t);
        let here = Sample { t, d, rate };
        if d < best.0 {
            *best = (d, t);
            improved = true;
        }
        // prev1 is a sampled local minimum: refine it on its bracket.
        if prev1.d <= prev2.d && prev1.d <= d && prev1.d <= best.0 + REFINE_BAND_M {
            let (dm, tm) = refine_minimum(a, b, prev2, prev1, here);
            if dm < best.0 {
                *best = (dm, tm);
                improved = true;
            }
        }
        if best.0 < stop_below_m {
            return PairScan {
                improved,
                lower_m: 0.0,
            };
        }
        // Certify the interval since the last sample.
        if prev1.d.is_finite() {
            let (bound, lowered) = certify_interval(a, b, prev1, here, v_sum, a_sum, need_m, best);
            lower_m = lower_m.min(bound);
            improved |= lowered;
            if best.0 < stop_below_m {
                return PairScan {
                    improved,
                    lower_m: 0.0,
                };
            }
        } else {
            lower_m = lower_m.min(d);
        }
        if t >= horizon_s {
            // A minimum at the end: bracket with a virtual sample at +inf after it.
            if d <= prev1.d && d <= best.0 + REFINE_BAND_M && prev1.t < t {
                let virtual_end = Sample {
                    t,
                    d: f64::INFINITY,
                    rate: 0.0,
                };
                let (dm, tm) = refine_minimum(a, b, prev1, here, virtual_end);
                if dm < best.0 {
                    *best = (dm, tm);
                    improved = true;
                }
            }
            return PairScan { improved, lower_m };
        }
        let gap = d - best.0 + SEPARATION_GUARD_M;
        let h = safe_step_s(gap, rate, v_sum, a_sum);
        prev2 = prev1;
        prev1 = here;
        t = (t + h).min(horizon_s);
    }
}

/// Intervals of the coarse pass of [`min_separation_until`]: every pair's distance at
/// `COARSE_INTERVALS + 1` equally spaced times gives an attained distance, an upper bound of
/// the minimum, before any pair is scanned. The scan's step grows with the distance above
/// the running minimum, so a low bound from the start keeps every scan coarse where vehicles
/// are far apart; 16 intervals (a few seconds each on a one-minute manoeuvre) cost one state
/// per vehicle per time and find the closest pair's neighbourhood in practice.
pub const COARSE_INTERVALS: usize = 16;

/// The positions of every track at `COARSE_INTERVALS + 1` equally spaced times over
/// `[0, horizon_s]` (time `k` at `k * n .. (k + 1) * n`), and the least distance among them:
/// `(distance, time, pair)`, an attained distance.
fn coarse_pass<T: Track>(tracks: &[T], horizon_s: f64) -> (Vec<[f64; 2]>, (f64, f64, [usize; 2])) {
    let n = tracks.len();
    let mut positions = Vec::with_capacity(n * (COARSE_INTERVALS + 1));
    let mut best = (f64::INFINITY, 0.0, [0, 1]);
    for k in 0..=COARSE_INTERVALS {
        let t = coarse_time(horizon_s, k);
        positions.extend(tracks.iter().map(|track| track.state_at(t).0));
        // Squared distances, one root at the end; the closest pair by a sweep, the same as
        // the scan of all pairs in index order (crate::separation_broad_phase).
        if let Some((d2, pair)) = closest_pair(&positions[k * n..]) {
            if d2 < best.0 {
                best = (d2, t, pair);
            }
        }
    }
    let (d2, t, pair) = best;
    (positions, (d2.sqrt(), t, pair))
}

/// Time `k` of the coarse pass, seconds.
fn coarse_time(horizon_s: f64, k: usize) -> f64 {
    horizon_s * (k as f64 / COARSE_INTERVALS as f64)
}

fn squared_distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    let r = [a[0] - b[0], a[1] - b[1]];
    r[0] * r[0] + r[1] * r[1]
}

/// A lower bound of the distance of tracks `i` and `j` over `[0, horizon_s]` from the coarse
/// positions: between two coarse times `dt` apart, at distances `d0` and `d1`, the pair
/// closes in at most at `v_sum`, so its distance stays above `(d0 + d1 - v_sum dt) / 2`.
fn coarse_lower_bound(
    positions: &[[f64; 2]],
    n: usize,
    i: usize,
    j: usize,
    v_sum: f64,
    horizon_s: f64,
) -> f64 {
    let dt = horizon_s / COARSE_INTERVALS as f64;
    let distance = |k: usize| squared_distance(positions[k * n + i], positions[k * n + j]).sqrt();
    let mut bound = f64::INFINITY;
    let mut d0 = distance(0);
    for k in 1..=COARSE_INTERVALS {
        let d1 = distance(k);
        bound = bound.min(0.5 * (d0 + d1 - v_sum * dt));
        d0 = d1;
    }
    bound
}

/// The closest approach of any two of `tracks` over `[0, horizon_s]`, or `None` for fewer than
/// two tracks. The scan of a pair stops as soon as the minimum falls below `stop_below_m`
/// (pass `0.0` for the full minimum; a positive value answers "is the separation at least
/// this?" faster, and the returned distance is then below it but not necessarily the minimum).
///
/// A coarse pass ([`COARSE_INTERVALS`]) first gives an attained distance; then each pair is
/// scanned by exact stepping against the running minimum (module docs), except the pairs
/// that the coarse positions and the closing speed bound keep at or above it all the time.
///
/// The certified lower bound ([`MinSeparation::lower_bound_m`], module docs "Certificate") is
/// within [`SEPARATION_CERTIFICATE_TOL_M`] of the reported distance for a full scan; with a
/// positive `stop_below_m` it is refined only until it clears `stop_below_m`, and it is 0 when
/// the scan stopped early.
pub fn min_separation_until<T: Track>(
    tracks: &[T],
    horizon_s: f64,
    stop_below_m: f64,
) -> Option<MinSeparation> {
    // Where a bound clears the level asked for, no finer certificate is needed.
    let need_m = if stop_below_m > 0.0 {
        stop_below_m
    } else {
        f64::INFINITY
    };
    min_separation_certified_until(tracks, horizon_s, stop_below_m, need_m)
}

/// [`min_separation_until`] with the certificate refined where it is below `need_m` (instead
/// of `stop_below_m`): pass infinity for the tightest certificate
/// ([`SEPARATION_CERTIFICATE_TOL_M`]) of a scan that still stops early below `stop_below_m`.
pub fn min_separation_certified_until<T: Track>(
    tracks: &[T],
    horizon_s: f64,
    stop_below_m: f64,
    need_m: f64,
) -> Option<MinSeparation> {
    if tracks.len() < 2 {
        return None;
    }
    // `max`: a NaN horizon scans nothing beyond t = 0.
    let horizon_s = horizon_s.max(0.0);
    let (positions, (d0, t0, mut pair)) = coarse_pass(tracks, horizon_s);
    let mut best = (d0, t0);
    let result = |best: (f64, f64), lower: f64, pair: [usize; 2]| MinSeparation {
        distance_m: best.0,
        lower_bound_m: lower.min(best.0),
        pair,
        time_s: best.1,
    };
    if best.0 < stop_below_m {
        return Some(result(best, 0.0, pair));
    }
    let mut lower = f64::INFINITY;
    let n = tracks.len();
    // Only the pairs that the broad phase cannot keep above the coarse minimum, in index
    // order (crate::separation_broad_phase); the others stay above the final minimum.
    let speeds_mps: Vec<f64> = tracks.iter().map(Track::speed_bound_mps).collect();
    for [i, j] in candidate_pairs(&positions, n, &speeds_mps, horizon_s, COARSE_INTERVALS, best.0) {
        // A pair that never comes below the running minimum cannot lower it: no scan
        // (and its distance stays above the final minimum, so the certificate holds).
        let v_sum = speeds_mps[i] + speeds_mps[j];
        if coarse_lower_bound(&positions, n, i, j, v_sum, horizon_s) >= best.0 {
            continue;
        }
        let scan = scan_pair(&tracks[i], &tracks[j], horizon_s, &mut best, stop_below_m, need_m);
        if scan.improved {
            pair = [i, j];
        }
        lower = lower.min(scan.lower_m);
        if best.0 < stop_below_m {
            return Some(result(best, 0.0, pair));
        }
    }
    Some(result(best, lower, pair))
}

/// The closest approach of any two of `tracks` over `[0, horizon_s]` (value, pair, time) with
/// its certified lower bound (module docs), docs/model.md (5); `None` for fewer than two
/// tracks.
pub fn min_separation<T: Track>(tracks: &[T], horizon_s: f64) -> Option<MinSeparation> {
    min_separation_until(tracks, horizon_s, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dubins;
    use crate::pose::Pose;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Straight-line track, for closed forms.
    struct Line {
        p0: [f64; 2],
        v: [f64; 2],
    }
    impl Track for Line {
        fn state_at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
            ([self.p0[0] + self.v[0] * t, self.p0[1] + self.v[1] * t], self.v)
        }
        fn speed_bound_mps(&self) -> f64 {
            self.v[0].hypot(self.v[1])
        }
        fn accel_bound_mps2(&self) -> f64 {
            0.0
        }
    }

    #[test]
    fn crossing_lines_match_closed_form() {
        // A along +x from (-1000, 0) at 20 m/s, B along +y from (0, -900) at 15 m/s.
        let a = Line {
            p0: [-1000.0, 0.0],
            v: [20.0, 0.0],
        };
        let b = Line {
            p0: [0.0, -900.0],
            v: [0.0, 15.0],
        };
        // Relative r(t) = r0 + w t with r0 = (-1000, 900), w = (20, -15).
        let (r0, w) = ([-1000.0f64, 900.0f64], [20.0f64, -15.0f64]);
        let t_star = -(r0[0] * w[0] + r0[1] * w[1]) / (w[0] * w[0] + w[1] * w[1]);
        let d_star = (r0[0] + w[0] * t_star).hypot(r0[1] + w[1] * t_star);
        let m = min_separation(&[a, b], 200.0).unwrap();
        assert!((m.distance_m - d_star).abs() < 1e-6, "{m:?} vs {d_star}");
        assert!((m.time_s - t_star).abs() < 1e-3, "{m:?} vs {t_star}");
        assert_eq!(m.pair, [0, 1]);
    }

    #[test]
    fn minimum_at_the_ends_is_found() {
        // Diverging: minimum at t = 0; converging: at the horizon.
        let a = Line {
            p0: [0.0, 0.0],
            v: [10.0, 0.0],
        };
        let b = Line {
            p0: [0.0, 100.0],
            v: [-10.0, 0.0],
        };
        let m = min_separation(&[a, b], 30.0).unwrap();
        assert!((m.distance_m - 100.0).abs() < 1e-9 && m.time_s < 1e-3, "{m:?}");
        let a = Line {
            p0: [0.0, 0.0],
            v: [10.0, 0.0],
        };
        let b = Line {
            p0: [1000.0, 0.0],
            v: [-10.0, 0.0],
        };
        let m = min_separation(&[a, b], 30.0).unwrap();
        assert!(
            (m.distance_m - 400.0).abs() < 1e-6 && (m.time_s - 30.0).abs() < 1e-3,
            "{m:?}"
        );
    }

    /// Dense sampling every `dt` seconds; the truth the scan must match.
    fn dense_min(tracks: &[ConstantSpeedTrack<'_>], horizon: f64, dt: f64) -> (f64, [usize; 2]) {
        let mut best = (f64::INFINITY, [0, 0]);
        let n = (horizon / dt).ceil() as usize;
        for k in 0..=n {
            let t = (k as f64 * dt).min(horizon);
            for i in 0..tracks.len() {
                for j in i + 1..tracks.len() {
                    let d = distance_and_rate(&tracks[i], &tracks[j], t).0;
                    if d < best.0 {
                        best = (d, [i, j]);
                    }
                }
            }
        }
        best
    }

    /// The scan of `paths` flown at constant speeds ending together at `horizon`, against dense
    /// sampling: never above the dense minimum (up to its refinement tolerance) and, being a
    /// value actually attained, never below the true minimum, which the 1 ms grid overestimates
    /// by at most v_rel * dt / 2 (a few centimetres); the reported pair and time reproduce it.
    fn assert_matches_dense_sampling(paths: &[dubins::DubinsPath], horizon: f64) {
        let tracks: Vec<_> = paths
            .iter()
            .map(|p| ConstantSpeedTrack {
                path: p,
                speed_mps: p.length() / horizon,
            })
            .collect();
        let m = min_separation(&tracks, horizon).unwrap();
        let (dense, _) = dense_min(&tracks, horizon, 1e-3);
        assert!(m.distance_m <= dense + 1e-6, "{} vs dense {dense}", m.distance_m);
        assert!(m.distance_m >= dense - 0.05, "{} vs dense {dense}", m.distance_m);
        let at = distance_and_rate(&tracks[m.pair[0]], &tracks[m.pair[1]], m.time_s).0;
        assert!(
            (at - m.distance_m).abs() < 1e-9,
            "reported time and pair reproduce it"
        );
    }

    /// A pose uniform in the 600 m square about the origin, heading uniform.
    fn random_pose(rng: &mut ChaCha8Rng) -> Pose {
        Pose::new(
            rng.random_range(-300.0..300.0),
            rng.random_range(-300.0..300.0),
            rng.random_range(0.0..std::f64::consts::TAU),
        )
    }

    /// `n` random Dubins paths in a 600 m square, flown so that all end together.
    fn random_paths(rng: &mut ChaCha8Rng, n: usize) -> (Vec<dubins::DubinsPath>, f64) {
        let mut paths = Vec::new();
        for _ in 0..n {
            let (from, to) = (random_pose(rng), random_pose(rng));
            paths.push(dubins::shortest(from, to, 120.0).unwrap());
        }
        let horizon = paths.iter().map(|p| p.length()).fold(0.0, f64::max) / 20.0;
        (paths, horizon)
    }

    #[test]
    fn rate_refinement_matches_golden_section() {
        // Every sampled local minimum of a 0.5 s grid, refined both ways: the same minimum
        // (the rate method to within the distance change over the tolerance).
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut compared = 0;
        for _case in 0..30 {
            let (paths, horizon) = random_paths(&mut rng, 2);
            let tracks: Vec<_> = paths
                .iter()
                .map(|p| PreparedTrack::new(p, p.length() / horizon))
                .collect();
            let sample = |t: f64| {
                let (d, rate) = distance_and_rate(&tracks[0], &tracks[1], t);
                Sample { t, d, rate }
            };
            let steps = (horizon / 0.5).ceil() as usize;
            let grid: Vec<Sample> = (0..=steps)
                .map(|k| sample((k as f64 * 0.5).min(horizon)))
                .collect();
            for w in grid.windows(3) {
                if w[1].d <= w[0].d && w[1].d <= w[2].d {
                    let (d_rate, t_rate) = refine_minimum(&tracks[0], &tracks[1], w[0], w[1], w[2]);
                    let (d_golden, _) = golden_minimum(&tracks[0], &tracks[1], w[0].t, w[2].t);
                    assert!((d_rate - d_golden).abs() < 1e-6, "{d_rate} vs golden {d_golden}");
                    let at = distance_and_rate(&tracks[0], &tracks[1], t_rate).0;
                    assert_eq!(at, d_rate, "an attained distance");
                    compared += 1;
                }
            }
        }
        assert!(compared > 20, "{compared} minima compared");
    }

    #[test]
    fn many_tracks_match_dense_sampling() {
        // Six vehicles (fifteen pairs): the coarse pass and the scans against its bound find
        // the dense minimum and report a pair and time that reproduce it.
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        for _case in 0..8 {
            let (paths, horizon) = random_paths(&mut rng, 6);
            assert_matches_dense_sampling(&paths, horizon);
        }
    }

    #[test]
    fn dubins_tracks_match_dense_sampling() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _case in 0..40 {
            let n = 3;
            let mut paths = Vec::new();
            for _ in 0..n {
                let from = random_pose(&mut rng);
                let to = random_pose(&mut rng);
                let rho = rng.random_range(50.0..200.0);
                paths.push(dubins::shortest(from, to, rho).unwrap());
            }
            let horizon = paths.iter().map(|p| p.length()).fold(0.0, f64::max) / 20.0;
            assert_matches_dense_sampling(&paths, horizon);
        }
    }

    #[test]
    fn prepared_tracks_match_constant_speed_tracks() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _case in 0..50 {
            let from = random_pose(&mut rng);
            let to = random_pose(&mut rng);
            let path = dubins::shortest(from, to, rng.random_range(50.0..200.0)).unwrap();
            let speed_mps = rng.random_range(15.0..20.0);
            let plain = ConstantSpeedTrack {
                path: &path,
                speed_mps,
            };
            let prepared = PreparedTrack::new(&path, speed_mps);
            let horizon = path.length() / speed_mps;
            for k in 0..=200 {
                let t = horizon * (k as f64 / 190.0) - 1.0;
                let (p0, v0) = plain.state_at(t);
                let (p1, v1) = prepared.state_at(t);
                assert_eq!(p0, p1, "position at t = {t}");
                for d in 0..2 {
                    assert!((v0[d] - v1[d]).abs() <= 1e-12 * speed_mps, "velocity at t = {t}");
                }
            }
            assert_eq!(plain.accel_bound_mps2(), prepared.accel_bound_mps2());
        }
    }

    #[test]
    fn early_stop_reports_a_value_below_the_threshold() {
        let a = Line {
            p0: [-1000.0, 0.0],
            v: [20.0, 0.0],
        };
        let b = Line {
            p0: [0.0, -1000.0],
            v: [0.0, 20.0],
        };
        let m = min_separation_until(&[a, b], 100.0, 40.0).unwrap();
        assert!(m.distance_m < 40.0);
    }
}
