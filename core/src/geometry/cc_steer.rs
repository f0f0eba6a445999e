//! Continuous-curvature paths: CC-Steer (Fraichard and Scheuer, "From Reeds and Shepp's to
//! continuous-curvature paths", IEEE Transactions on Robotics 20(6), 2004), forward only, with
//! the six Dubins words. docs/model.md (19)-(22), `docs/paths.md`.
//!
//! A Dubins path switches curvature instantly between `0` and `+-1/rho`; an aircraft cannot, its
//! bank angle changes at a bounded roll rate. A CC path replaces every arc by a **CC turn**: a
//! clothoid whose curvature rises linearly from 0 to `kappa = 1/rho` at the largest sharpness
//! `sigma` ([`sharpness_from_roll_rate`], docs/model.md (20)), the arc at `kappa`, and a
//! clothoid back to 0. Every CC turn of given `kappa` and `sigma` starts and ends on the **CC
//! circle** of centre `Omega` and radius `R_Omega`, crossing it at the angle `mu` to its
//! tangent (docs/model.md (21)); so CC paths are Dubins-like paths on CC circles: a straight
//! leaves a circle at the angle `mu`, which puts it on a tangent of the circle of radius
//! `R_Omega cos mu` about the same centre, and two opposite turns meet where their circles
//! touch (centres `2 R_Omega` apart).
//!
//! A turn of deflection `delta` at least `delta_min = kappa^2 / sigma` is clothoid, arc,
//! clothoid; a smaller one (Fraichard and Scheuer's case of "small deflections") is two
//! clothoids of a smaller sharpness `sigma'` and peak curvature `kappa' <= kappa`, chosen so
//! that the turn still joins two points of the CC circle (docs/model.md (22)); at `delta = 0` it
//! is a straight chord of length `2 R_Omega sin mu`.
//!
//! A query computes every word that exists (LSL, RSR, LSR, RSL, and LRL, RLR with both choices of
//! the middle circle), plus two degenerate ones that the words miss: the goal straight ahead
//! (one straight) and the goal on the start's CC circle (one CC turn), and keeps the shortest.
//! Like Fraichard and Scheuer's paths, these are not always the shortest curvature- and
//! sharpness-bounded paths, but they exist for every pair of poses and converge to the Dubins
//! paths as `sigma` grows.

use crate::angle::normalize;
use crate::dubins::{DubinsWord, WordSet, ANGLE_SNAP_RAD};
use crate::error::CoreError;
use crate::fresnel::{clothoid_integral, segment_pose_at};
use crate::math::GRAVITY_MPS2;
use crate::path::{Path, Segment};
use crate::pose::Pose;
use crate::steering::Steering;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A straight shorter than `-STRAIGHT_SNAP * R_Omega` does not exist; one between that and 0 is
/// a zero straight (touching circles, goal exactly where a word ends). Rounding of the centre
/// distances is a few ulps of the distance in radii (below 1e-12 for distances below 1e3
/// radii); a true shortfall of 1e-10 radii moves the end by that much, far inside the 1e-9
/// accuracy the tests demand.
pub const STRAIGHT_SNAP: f64 = 1e-10;

/// CC circles whose centres are closer than this (in units of `R_Omega`) coincide: the goal lies
/// on the start's CC circle and one CC turn joins the poses. The same reasoning as
/// [`crate::dubins::COINCIDENT_CIRCLES`]: taking the single turn moves the end by at most this.
pub const COINCIDENT_CC_CIRCLES: f64 = 1e-10;

/// Largest heading change of the transitions of one turn, `delta_min = kappa^2 / sigma`,
/// radians. Beyond half a turn the two clothoids of a CC turn would spiral past each other, and
/// the CC circle (centre of curvature at the end of the first clothoid) would no longer describe
/// the turn; a roll rate that slow for the radius is refused. The paper's case (150 m at 20 m/s,
/// 10 deg/s roll rate) has `delta_min = 0.21 rad`.
pub const MAX_TRANSITION_DEFLECTION_RAD: f64 = PI;

/// The largest sharpness `sigma = d kappa / ds` (1/m^2) that a coordinated turn at airspeed
/// `speed_mps` reaches with roll rate `roll_rate_rad_s`, at every bank angle: docs/model.md
/// (20), `sigma_max = g phi_dot_max / v^3`. The curvature of a coordinated turn is
/// `kappa = g tan(phi) / v^2`, so `d kappa / ds = g (1 + tan^2 phi) phi_dot / v^3`: the same roll
/// rate changes the curvature slowest at zero bank, and a clothoid of this sharpness needs at
/// most `phi_dot_max` at every bank.
///
/// # Errors
/// [`CoreError::NotFinite`] or [`CoreError::InvalidParameter`] naming `roll_rate` or `speed`
/// when one is not finite and positive.
pub fn sharpness_from_roll_rate(roll_rate_rad_s: f64, speed_mps: f64) -> Result<f64, CoreError> {
    let phi_dot = CoreError::check_positive("roll_rate", roll_rate_rad_s)?;
    let v = CoreError::check_positive("speed", speed_mps)?;
    Ok(GRAVITY_MPS2 * phi_dot / (v * v * v))
}

/// The CC circle of a turning radius and a sharpness, in the frame of a pose at the origin
/// heading along +x turning left (docs/model.md (21)).
#[derive(Debug, Clone, Copy, PartialEq)]
struct CcCircle {
    /// Largest curvature `1/rho`, 1/m.
    kappa: f64,
    /// Largest sharpness, 1/m^2.
    sigma: f64,
    /// Length of one full transition `kappa / sigma`, metres.
    transition_m: f64,
    /// Heading change of both transitions of a turn, `kappa^2 / sigma`, radians.
    deflection_min: f64,
    /// Centre `(x, y)` of the CC circle.
    centre: (f64, f64),
    /// Radius of the CC circle, metres.
    radius_m: f64,
    /// Angle between a turn's start heading and the circle's tangent there, radians.
    mu: f64,
    /// `R_Omega sin mu`: half the chord of a turn of zero deflection, metres.
    half_chord_m: f64,
    /// `R_Omega cos mu`: distance from the centre to a straight that leaves the circle, metres.
    inner_radius_m: f64,
}

impl CcCircle {
    fn new(radius_m: f64, sigma: f64) -> Self {
        let kappa = 1.0 / radius_m;
        let transition_m = kappa / sigma;
        let (xi, yi) = clothoid_integral(0.0, sigma, transition_m);
        let theta_i = 0.5 * kappa * transition_m;
        let centre = (xi - theta_i.sin() / kappa, yi + theta_i.cos() / kappa);
        let r = centre.0.hypot(centre.1);
        let mu = centre.0.atan2(centre.1);
        CcCircle {
            kappa,
            sigma,
            transition_m,
            deflection_min: kappa * transition_m,
            centre,
            radius_m: r,
            mu,
            half_chord_m: r * mu.sin(),
            inner_radius_m: r * mu.cos(),
        }
    }

    /// Half the length of a turn of deflection `delta < deflection_min`: each of its two
    /// clothoids, docs/model.md (22).
    fn small_half_length(&self, delta: f64) -> f64 {
        if delta == 0.0 {
            return self.half_chord_m;
        }
        // g(delta) = \int_0^1 cos(delta (1 - u^2) / 2) du: the chord of two clothoids of unit
        // half length turning by delta, projected on the chord.
        let (a, b) = clothoid_integral(0.0, delta, 1.0);
        let (s, c) = (0.5 * delta).sin_cos();
        let g = c * a + s * b;
        self.radius_m * (0.5 * delta + self.mu).sin() / g
    }

    /// Length of a CC turn of deflection `delta` in `[0, 2 pi)`, metres.
    fn turn_length(&self, delta: f64) -> f64 {
        if delta >= self.deflection_min {
            2.0 * self.transition_m + (delta - self.deflection_min) / self.kappa
        } else {
            2.0 * self.small_half_length(delta)
        }
    }

    /// Appends the segments of a CC turn of direction `dir` (+1 left, -1 right) and deflection
    /// `delta` from `start`; returns the end pose.
    fn push_turn(&self, start: Pose, dir: f64, delta: f64, out: &mut Vec<Segment>) -> Pose {
        if delta >= self.deflection_min {
            let k = dir * self.kappa;
            let arc = (delta - self.deflection_min) / self.kappa;
            let mut pose = push(out, start, self.transition_m, 0.0, k);
            if arc > 0.0 {
                pose = push(out, pose, arc, k, k);
            }
            push(out, pose, self.transition_m, k, 0.0)
        } else if delta == 0.0 {
            push(out, start, 2.0 * self.half_chord_m, 0.0, 0.0)
        } else {
            let half = self.small_half_length(delta);
            let k = dir * delta / half;
            let pose = push(out, start, half, 0.0, k);
            push(out, pose, half, k, 0.0)
        }
    }
}

/// Appends a segment and returns its end pose.
fn push(
    out: &mut Vec<Segment>,
    start: Pose,
    length_m: f64,
    curvature_start: f64,
    curvature_end: f64,
) -> Pose {
    let seg = Segment {
        start,
        length_m,
        curvature_start,
        curvature_end,
    };
    out.push(seg);
    segment_pose_at(&seg, length_m)
}

/// One piece of a word: a CC turn (direction, deflection) or a straight (length).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    /// A CC turn: +1 left or -1 right, and the deflection in `[0, 2 pi)`.
    Turn(f64, f64),
    /// A straight of this length, metres.
    Straight(f64),
}

/// A word's pieces (at most three) and its total length.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Candidate {
    word: DubinsWord,
    pieces: [Option<Piece>; 3],
    length_m: f64,
}

/// `normalize` with angles within [`ANGLE_SNAP_RAD`] of `2 pi` taken as 0 (as in Dubins: such
/// deflections are rounding of zero, and a full turn would be a needless loop).
fn mod2pi_snap(a: f64) -> f64 {
    let r = normalize(a);
    if TAU - r < ANGLE_SNAP_RAD || r < ANGLE_SNAP_RAD {
        0.0
    } else {
        r
    }
}

/// Every word of `words` that joins `from` to `to` on CC circles `c`, with the degenerate
/// single-straight and single-turn paths.
fn candidates(from: &Pose, to: &Pose, c: &CcCircle, words: WordSet) -> Vec<Candidate> {
    let mut out = Vec::with_capacity(10);
    let (sf, cf) = from.heading.sin_cos();
    let (st, ct) = to.heading.sin_cos();
    let (xo, yo) = c.centre;
    let r = c.radius_m;
    // Start circles at `from + Rot(psi_s) (xo, dir yo)`; goal circles, by reversal, at
    // `to + Rot(psi_g) (-xo, dir yo)`.
    let start_centre = |d: f64| (from.x + cf * xo - sf * d * yo, from.y + sf * xo + cf * d * yo);
    let goal_centre = |d: f64| (to.x - ct * xo - st * d * yo, to.y - st * xo + ct * d * yo);
    let (hs, hg) = (from.heading, to.heading);
    let turn = |d: f64, before: f64, after: f64| mod2pi_snap(d * (after - before));
    let turn_length = |p: &Piece| match *p {
        Piece::Turn(_, delta) => c.turn_length(delta),
        Piece::Straight(l) => l,
    };
    let mut add = |word: DubinsWord, pieces: [Option<Piece>; 3]| {
        let length_m = pieces.iter().flatten().map(turn_length).sum();
        out.push(Candidate {
            word,
            pieces,
            length_m,
        });
    };
    // The goal straight ahead on the same heading: one straight.
    if words.contains(DubinsWord::Lsl) || words.contains(DubinsWord::Rsr) {
        let (dx, dy) = (to.x - from.x, to.y - from.y);
        let ahead = cf * dx + sf * dy;
        let lateral = -sf * dx + cf * dy;
        if mod2pi_snap(hg - hs) == 0.0 && lateral.abs() <= STRAIGHT_SNAP * r && ahead >= -STRAIGHT_SNAP * r {
            add(
                DubinsWord::Lsl,
                [Some(Piece::Straight(ahead.max(0.0))), None, None],
            );
        }
    }
    for (word, d) in [(DubinsWord::Lsl, 1.0), (DubinsWord::Rsr, -1.0)] {
        if !words.contains(word) {
            continue;
        }
        let (a, b) = (start_centre(d), goal_centre(d));
        let (vx, vy) = (b.0 - a.0, b.1 - a.1);
        let dist = vx.hypot(vy);
        if dist < COINCIDENT_CC_CIRCLES * r {
            add(word, [Some(Piece::Turn(d, turn(d, hs, hg))), None, None]);
            continue;
        }
        let h = vy.atan2(vx);
        add_csc(
            &mut add,
            word,
            c,
            d,
            d,
            turn(d, hs, h),
            dist - 2.0 * c.half_chord_m,
            turn(d, h, hg),
        );
    }
    for (word, d) in [(DubinsWord::Lsr, 1.0), (DubinsWord::Rsl, -1.0)] {
        if !words.contains(word) {
            continue;
        }
        let (a, b) = (start_centre(d), goal_centre(-d));
        let (vx, vy) = (b.0 - a.0, b.1 - a.1);
        let p2 = vx * vx + vy * vy - 4.0 * c.inner_radius_m * c.inner_radius_m;
        if p2 < -STRAIGHT_SNAP * r * r {
            continue;
        }
        let p = p2.max(0.0).sqrt();
        let h = vy.atan2(vx) + d * (2.0 * c.inner_radius_m).atan2(p);
        add_csc(
            &mut add,
            word,
            c,
            d,
            -d,
            turn(d, hs, h),
            p - 2.0 * c.half_chord_m,
            turn(-d, h, hg),
        );
    }
    for (word, d) in [(DubinsWord::Lrl, 1.0), (DubinsWord::Rlr, -1.0)] {
        if !words.contains(word) {
            continue;
        }
        let (a, b) = (start_centre(d), goal_centre(d));
        let (vx, vy) = (b.0 - a.0, b.1 - a.1);
        let dist = vx.hypot(vy);
        let slack = 16.0 * r * r - dist * dist;
        if slack < -STRAIGHT_SNAP * r * r {
            continue;
        }
        let height = (0.5 * slack.max(0.0).sqrt()).min(2.0 * r);
        let (ux, uy) = if dist > 0.0 {
            (vx / dist, vy / dist)
        } else {
            (1.0, 0.0)
        };
        // Where the turns meet: on the line of the centres, leaving the first circle at `mu`
        // (an opposite-turn straight of length 0).
        let meet = FRAC_PI_2 - c.mu;
        for side in [1.0, -1.0] {
            let m = (
                a.0 + 0.5 * vx - side * height * uy,
                a.1 + 0.5 * vy + side * height * ux,
            );
            let h1 = (m.1 - a.1).atan2(m.0 - a.0) + d * meet;
            let h2 = (b.1 - m.1).atan2(b.0 - m.0) - d * meet;
            add(
                word,
                [
                    Some(Piece::Turn(d, turn(d, hs, h1))),
                    Some(Piece::Turn(-d, turn(-d, h1, h2))),
                    Some(Piece::Turn(d, turn(d, h2, hg))),
                ],
            );
        }
    }
    out
}

/// Adds a CSC word: turn `d1` of deflection `delta1`, a straight of `straight` metres between
/// the circles, turn `d2` of `delta2`. A turn of zero deflection is a chord along the straight's
/// own line, so it joins the straight (which may then start or end closer than the chord).
#[allow(clippy::too_many_arguments)]
fn add_csc(
    add: &mut impl FnMut(DubinsWord, [Option<Piece>; 3]),
    word: DubinsWord,
    c: &CcCircle,
    d1: f64,
    d2: f64,
    delta1: f64,
    straight: f64,
    delta2: f64,
) {
    let lead = if delta1 == 0.0 { 2.0 * c.half_chord_m } else { 0.0 };
    let trail = if delta2 == 0.0 { 2.0 * c.half_chord_m } else { 0.0 };
    let total = straight + lead + trail;
    if total < -STRAIGHT_SNAP * c.radius_m {
        return;
    }
    let first = (delta1 != 0.0).then_some(Piece::Turn(d1, delta1));
    let last = (delta2 != 0.0).then_some(Piece::Turn(d2, delta2));
    add(word, [first, Some(Piece::Straight(total.max(0.0))), last]);
}

/// The shortest candidate: the first least length in the order the candidates were made.
fn shortest_candidate(cands: &[Candidate]) -> Option<&Candidate> {
    cands.iter().fold(None, |best: Option<&Candidate>, c| match best {
        Some(b) if b.length_m <= c.length_m => Some(b),
        _ => Some(c),
    })
}

/// A continuous-curvature path: straights, arcs of radius `radius_m` and the clothoid
/// transitions between them, as a list of [`Segment`]s (transitions have
/// `curvature_start != curvature_end`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CcPath {
    /// Start pose.
    pub start: Pose,
    /// Turning radius of the arcs (the largest curvature is `1 / radius_m`), metres.
    pub radius_m: f64,
    /// Largest sharpness of the transitions, 1/m^2.
    pub sharpness_max_per_m2: f64,
    /// The Dubins word whose turns and straight the path follows.
    pub word: DubinsWord,
    /// The segments in order, each starting where the previous one ends.
    pub segments: Vec<Segment>,
}

impl CcPath {
    /// Total length, metres.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length_m).sum()
    }

    /// The word.
    pub fn word(&self) -> DubinsWord {
        self.word
    }

    /// The end pose (the goal, up to rounding).
    pub fn end(&self) -> Pose {
        self.pose_at(self.length())
    }

    /// The segment that holds arc length `s` and the arc length from its start.
    fn locate(&self, s: f64) -> Option<(&Segment, f64)> {
        let mut remaining = s.max(0.0);
        let last = self.segments.len().checked_sub(1)?;
        for (k, seg) in self.segments.iter().enumerate() {
            if remaining <= seg.length_m || k == last {
                return Some((seg, remaining.min(seg.length_m)));
            }
            remaining -= seg.length_m;
        }
        None
    }
}

impl Path for CcPath {
    fn length(&self) -> f64 {
        CcPath::length(self)
    }

    fn pose_at(&self, s: f64) -> Pose {
        match self.locate(s) {
            Some((seg, local)) => segment_pose_at(seg, local),
            None => self.start,
        }
    }

    fn curvature_at(&self, s: f64) -> f64 {
        match self.locate(s) {
            Some((seg, local)) if seg.length_m > 0.0 => {
                seg.curvature_start + (seg.curvature_end - seg.curvature_start) * (local / seg.length_m)
            }
            Some((seg, _)) => seg.curvature_start,
            None => 0.0,
        }
    }

    fn segments(&self) -> Vec<Segment> {
        self.segments.clone()
    }
}

/// The CC-Steer family (forward only): CC paths with largest curvature `1/rho` (the radius given
/// to each query) and largest sharpness `sharpness_max_per_m2`, over a set of Dubins words.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CcSteer {
    /// Largest sharpness `d kappa / ds`, 1/m^2 ([`sharpness_from_roll_rate`]).
    pub sharpness_max_per_m2: f64,
    /// The words to choose from.
    #[serde(default)]
    pub words: WordSet,
}

impl CcSteer {
    /// The family with a given largest sharpness, over all six words.
    ///
    /// # Errors
    /// [`CoreError::NotFinite`] or [`CoreError::InvalidParameter`] naming `sharpness` unless it
    /// is finite and positive.
    pub fn new(sharpness_max_per_m2: f64) -> Result<Self, CoreError> {
        Ok(CcSteer {
            sharpness_max_per_m2: CoreError::check_positive("sharpness", sharpness_max_per_m2)?,
            words: WordSet::ALL,
        })
    }

    /// The family of an aircraft with roll-rate limit `roll_rate_rad_s` flying at up to
    /// `speed_mps` ([`sharpness_from_roll_rate`]).
    ///
    /// # Errors
    /// As [`sharpness_from_roll_rate`].
    pub fn from_roll_rate(roll_rate_rad_s: f64, speed_mps: f64) -> Result<Self, CoreError> {
        Self::new(sharpness_from_roll_rate(roll_rate_rad_s, speed_mps)?)
    }

    /// Checks a query's inputs and builds its CC circle.
    fn circle(&self, from: &Pose, to: &Pose, radius_m: f64) -> Result<CcCircle, CoreError> {
        from.validated("from")?;
        to.validated("to")?;
        let rho = CoreError::check_positive("radius", radius_m)?;
        let sigma = CoreError::check_positive("sharpness", self.sharpness_max_per_m2)?;
        if self.words.is_empty() {
            return Err(CoreError::invalid("words", "[]", "the word set is empty"));
        }
        let deflection = 1.0 / (rho * rho * sigma);
        if deflection.is_nan() || deflection > MAX_TRANSITION_DEFLECTION_RAD {
            return Err(CoreError::invalid(
                "sharpness",
                crate::error::compact_number(sigma),
                format!(
                    "is too small for the radius {} m: the transitions of one turn would turn {} rad, more than pi",
                    crate::error::compact_number(rho),
                    crate::error::compact_number(deflection)
                ),
            ));
        }
        Ok(CcCircle::new(rho, sigma))
    }

    /// The best candidate of a query, or the error of its inputs.
    fn best(&self, from: Pose, to: Pose, radius_m: f64) -> Result<(CcCircle, Candidate), CoreError> {
        let c = self.circle(&from, &to, radius_m)?;
        let cands = candidates(&from, &to, &c, self.words);
        match shortest_candidate(&cands) {
            Some(best) => Ok((c, *best)),
            None => Err(CoreError::Infeasible(format!(
                "no CC path of the words {:?} joins {from:?} to {to:?}",
                self.words.words().collect::<Vec<_>>()
            ))),
        }
    }

    /// The shortest CC path of one word (both middle circles tried for LRL, RLR), or `None` when
    /// the word does not join the poses.
    ///
    /// # Errors
    /// As [`Steering::steer`].
    pub fn path_of_word(
        &self,
        from: Pose,
        to: Pose,
        radius_m: f64,
        word: DubinsWord,
    ) -> Result<Option<CcPath>, CoreError> {
        let one = CcSteer {
            words: WordSet::from_words(&[word]),
            ..*self
        };
        let c = one.circle(&from, &to, radius_m)?;
        let cands = candidates(&from, &to, &c, one.words);
        Ok(shortest_candidate(&cands).map(|best| build(from, radius_m, &c, best)))
    }
}

/// The segments of a candidate.
fn build(from: Pose, radius_m: f64, c: &CcCircle, cand: &Candidate) -> CcPath {
    let mut segments = Vec::with_capacity(9);
    let mut pose = from;
    for piece in cand.pieces.iter().flatten() {
        pose = match *piece {
            Piece::Turn(dir, delta) => c.push_turn(pose, dir, delta, &mut segments),
            Piece::Straight(l) => {
                if l > 0.0 {
                    push(&mut segments, pose, l, 0.0, 0.0)
                } else {
                    pose
                }
            }
        };
    }
    CcPath {
        start: from,
        radius_m,
        sharpness_max_per_m2: c.sigma,
        word: cand.word,
        segments,
    }
}

impl Steering for CcSteer {
    type Path = CcPath;

    fn steer(&self, from: Pose, to: Pose, radius_m: f64) -> Result<CcPath, CoreError> {
        let (c, best) = self.best(from, to, radius_m)?;
        Ok(build(from, radius_m, &c, &best))
    }

    fn shortest_length(&self, from: Pose, to: Pose, radius_m: f64) -> Result<f64, CoreError> {
        self.best(from, to, radius_m).map(|(_, b)| b.length_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sharpness_of_the_papers_aircraft() {
        // 10 deg/s at 20 m/s: g * 0.1745 / 8000.
        let s = sharpness_from_roll_rate(10f64.to_radians(), 20.0).unwrap();
        assert!((s - 9.80665 * 10f64.to_radians() / 8000.0).abs() < 1e-18);
        assert!(sharpness_from_roll_rate(0.0, 20.0).is_err());
        assert!(sharpness_from_roll_rate(0.1, f64::NAN).is_err());
    }

    #[test]
    fn the_cc_circle_of_a_sharp_turn_is_the_turning_circle() {
        // As sigma grows the transitions vanish: Omega -> (0, rho), mu -> 0.
        let c = CcCircle::new(150.0, 1e6);
        assert!((c.radius_m - 150.0).abs() < 1e-6 && c.mu.abs() < 1e-7, "{c:?}");
        // A finite sharpness moves the circle forward and makes it larger than rho.
        let c = CcCircle::new(150.0, 2e-4);
        assert!(c.radius_m > 150.0 && c.mu > 0.0 && c.centre.0 > 0.0, "{c:?}");
        // The small-deflection turn meets the full one at delta_min (continuous length).
        let below = c.turn_length(c.deflection_min * (1.0 - 1e-12));
        let at = c.turn_length(c.deflection_min);
        assert!((below - at).abs() < 1e-6, "{below} vs {at}");
        assert!((c.turn_length(0.0) - 2.0 * c.half_chord_m).abs() < 1e-12);
    }

    #[test]
    fn goal_equal_to_start_is_zero() {
        let f = CcSteer::new(2e-4).unwrap();
        let p = Pose::new(5.0, -3.0, 1.0);
        assert_eq!(f.shortest_length(p, p, 150.0).unwrap(), 0.0);
        let path = f.steer(p, p, 150.0).unwrap();
        assert_eq!(path.pose_at(3.0), p);
    }

    #[test]
    fn bad_inputs_name_the_field() {
        let f = CcSteer::new(2e-4).unwrap();
        let a = Pose::new(0.0, 0.0, 0.0);
        let e = f.steer(a, a, 0.0).unwrap_err().to_string();
        assert!(e.contains("radius"), "{e}");
        let e = f
            .steer(Pose::new(f64::NAN, 0.0, 0.0), a, 10.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("from.x"), "{e}");
        let e = CcSteer::new(-1.0).unwrap_err().to_string();
        assert!(e.contains("sharpness"), "{e}");
        // A roll rate too slow for the radius: the transitions would turn more than pi.
        let slow = CcSteer::new(1e-9).unwrap();
        let e = slow
            .steer(a, Pose::new(500.0, 0.0, 1.0), 150.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("sharpness") && e.contains("more than pi"), "{e}");
    }
}
