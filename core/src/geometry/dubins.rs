//! Dubins shortest paths: curves of bounded curvature between two poses (Dubins 1957), with
//! all six words (LSL, RSR, LSR, RSL, RLR, LRL) or a restricted set such as the paper's four
//! CSC words (Chen et al. 2018). docs/model.md (10)-(12).
//!
//! The closed forms are those of Shkel and Lumelsky (2001), rewritten on the vectors that join
//! the turning-circle centres (docs/model.md (10)) in the start's body frame and in units of the
//! radius: no bearing to the goal is needed, and the words that start with a right turn are
//! the mirror images of LSL, LSR and LRL, so three closed forms serve the six words.
//!
//! Instead of Shkel and Lumelsky's case table (with the corrections OMPL adopted), or lower
//! bounds that skip words, a query computes all six words, side by side and without a branch,
//! in three pairs of lanes ([`wide::f64x2`]): the outer pair LSL, RSR, the inner pair LSR,
//! RSL and the three-arc pair LRL, RLR (which share the outer pair's centre vectors and
//! directions). That is one sine-cosine pair, two pairs of arctangents, one pair of arcsines
//! (`trig.rs`: branch-free fdlibm kernels) and three pairs of square roots; words that
//! do not exist cost `+inf`, and the least cost is taken with conditional moves (a word set
//! without RLR and LRL skips the three-arc pair). On random
//! queries the word that wins is random, so the branches of a case table, of bounds or of
//! evaluating words one by one are mispredicted often, and each costs more than a kernel
//! computed alongside another: the bounds version (four two-arc words side by side, three-arc
//! words behind two bounds) took 113 ns per query here, this one 85 ns (`docs/dubins.md`).
//!
//! Robustness (where Dubins code usually breaks: a needless full loop of `2 pi rho`): segment
//! angles within [`ANGLE_SNAP_RAD`] of `2 pi` are taken as 0; a squared tangent a rounding
//! below zero is a zero tangent ([`P2_SNAP`]); CCC `acos` arguments a rounding beyond -1 are
//! clamped ([`ACOS_SNAP`]); and when the start and goal circles of LSL or RSR coincide
//! ([`COINCIDENT_CIRCLES`]) the path is the single arc of the heading change, whatever
//! direction rounding gives the (vanishing) tangent.

use crate::angle::normalize;
use crate::error::CoreError;
use crate::path::{Path, Segment};
use crate::pose::Pose;
use crate::steering::Steering;
use crate::trig::{self, select};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use std::fmt;
use wide::{f64x2, CmpGe, CmpLt};

/// A normalised segment angle within this of `2 pi` is taken as `0`: such values arise from
/// rounding of angles that are mathematically zero (goal straight ahead, goal on the start
/// circle), and taking them as `2 pi` would add a needless full loop. 1e-9 rad is far above the
/// rounding of `atan2`/`rem_euclid` (about 1e-15) and far below any angle a real turn needs.
pub const ANGLE_SNAP_RAD: f64 = 1e-9;

/// A squared LSR/RSL tangent length `p^2 = |v|^2 - 4` in `[-P2_SNAP, 0)` (normalised units) is
/// taken as `0`: the circles touch, the tangent exists with zero length, and a strict
/// `p^2 >= 0` test would reject it because of rounding. The rounding of `|v|^2 - 4` near
/// touching is a few ulps of 4 (about 1e-15); a true `p^2` of `-1e-10` means the circles
/// overlap by 2.5e-11 radii, so accepting it moves the end by that much, far inside the 1e-9
/// accuracy the tests demand.
pub const P2_SNAP: f64 = 1e-10;

/// The CCC `acos` argument `c = 1 - |v|^2 / 8` falls below -1 by rounding when the circle
/// centres are 4 radii apart (`|v|^2 = 16`, rounding a few ulps of 16, about 1e-14); within
/// this margin it is clamped to -1 instead of rejecting the word. A true `c = -1 - 1e-10` means
/// centres `4 + 1e-10` radii apart, so clamping moves the end by about 1e-10 radii.
pub const ACOS_SNAP: f64 = 1e-10;

/// LSL (RSR) tangents shorter than this (normalised units, i.e. `1e-10 rho`) mean that the start
/// and goal circles coincide: the path is the single arc of the heading change. Without this,
/// the direction of the vanishing tangent is rounding noise and adds a full loop about half of
/// the time (goal on the start's turning circle with the tangent heading, goal equal to the
/// start). The rounding of the centre vector is a few ulps of the normalised distance, below
/// 1e-10 for distances up to about 1e5 radii (coordinates of 1e6 m with radii of 10 m); taking
/// the arc instead moves the end by at most twice the tangent, 2e-10 rho, inside the 1e-9
/// accuracy the tests demand.
pub const COINCIDENT_CIRCLES: f64 = 1e-10;

/// One of the six Dubins words; L = left (counter-clockwise), R = right, S = straight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum DubinsWord {
    /// Left, straight, left.
    Lsl,
    /// Right, straight, right.
    Rsr,
    /// Left, straight, right.
    Lsr,
    /// Right, straight, left.
    Rsl,
    /// Right, left, right.
    Rlr,
    /// Left, right, left.
    Lrl,
}

/// Direction of each of the three segments of a word: +1 left, -1 right, 0 straight.
impl DubinsWord {
    /// All six words.
    pub const ALL: [DubinsWord; 6] = [
        DubinsWord::Lsl,
        DubinsWord::Rsr,
        DubinsWord::Lsr,
        DubinsWord::Rsl,
        DubinsWord::Rlr,
        DubinsWord::Lrl,
    ];

    /// Signed turn direction of each segment: +1 left, -1 right, 0 straight.
    pub fn directions(self) -> [f64; 3] {
        match self {
            DubinsWord::Lsl => [1.0, 0.0, 1.0],
            DubinsWord::Rsr => [-1.0, 0.0, -1.0],
            DubinsWord::Lsr => [1.0, 0.0, -1.0],
            DubinsWord::Rsl => [-1.0, 0.0, 1.0],
            DubinsWord::Rlr => [-1.0, 1.0, -1.0],
            DubinsWord::Lrl => [1.0, -1.0, 1.0],
        }
    }

    /// The word as text, e.g. `"LSL"`.
    pub fn as_str(self) -> &'static str {
        match self {
            DubinsWord::Lsl => "LSL",
            DubinsWord::Rsr => "RSR",
            DubinsWord::Lsr => "LSR",
            DubinsWord::Rsl => "RSL",
            DubinsWord::Rlr => "RLR",
            DubinsWord::Lrl => "LRL",
        }
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

impl fmt::Display for DubinsWord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for DubinsWord {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        DubinsWord::ALL
            .into_iter()
            .find(|w| w.as_str().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                CoreError::invalid("word", s, "is not a Dubins word (LSL, RSR, LSR, RSL, RLR, LRL)")
            })
    }
}

/// A set of Dubins words to choose from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct WordSet(u8);

impl WordSet {
    /// All six words (the complete Dubins set).
    pub const ALL: WordSet = WordSet(0b11_1111);
    /// The four CSC words that the paper compares (LSL, RSR, LSR, RSL).
    pub const CSC: WordSet = WordSet(0b00_1111);

    /// A set from a list of words.
    pub fn from_words(words: &[DubinsWord]) -> Self {
        WordSet(words.iter().fold(0, |acc, w| acc | w.bit()))
    }

    /// Whether `word` is in the set.
    pub fn contains(self, word: DubinsWord) -> bool {
        self.0 & word.bit() != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The words of the set, in the order of [`DubinsWord::ALL`].
    pub fn words(self) -> impl Iterator<Item = DubinsWord> {
        DubinsWord::ALL.into_iter().filter(move |w| self.contains(*w))
    }
}

impl Default for WordSet {
    fn default() -> Self {
        WordSet::ALL
    }
}

impl Serialize for WordSet {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if *self == WordSet::ALL {
            s.serialize_str("all")
        } else if *self == WordSet::CSC {
            s.serialize_str("csc")
        } else {
            let v: Vec<&str> = self.words().map(DubinsWord::as_str).collect();
            v.serialize(s)
        }
    }
}

/// What a word set may be written as, for error messages.
const WORD_SET_FORMS: &str = "\"all\", \"csc\" or a list of the Dubins words LSL, RSR, LSR, RSL, RLR, LRL";

impl<'de> Deserialize<'de> for WordSet {
    /// `"all"`, `"csc"` (any case) or a non-empty list of words; an unknown name or word is
    /// refused with the allowed values.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct WordSetVisitor;
        impl<'de> serde::de::Visitor<'de> for WordSetVisitor {
            type Value = WordSet;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(WORD_SET_FORMS)
            }
            fn visit_str<E: serde::de::Error>(self, n: &str) -> Result<WordSet, E> {
                match n.to_ascii_lowercase().as_str() {
                    "all" => Ok(WordSet::ALL),
                    "csc" => Ok(WordSet::CSC),
                    _ => Err(E::custom(format!(
                        "unknown word set {n:?}: expected {WORD_SET_FORMS}"
                    ))),
                }
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<WordSet, A::Error> {
                let mut set = WordSet(0);
                while let Some(name) = seq.next_element::<String>()? {
                    let word: DubinsWord = name.parse().map_err(|_| {
                        serde::de::Error::custom(format!(
                            "unknown Dubins word {name:?}: expected one of LSL, RSR, LSR, RSL, RLR, LRL"
                        ))
                    })?;
                    set.0 |= word.bit();
                }
                if set.is_empty() {
                    return Err(serde::de::Error::custom(format!(
                        "the word set is empty: expected {WORD_SET_FORMS}"
                    )));
                }
                Ok(set)
            }
        }
        d.deserialize_any(WordSetVisitor)
    }
}

/// A Dubins path: start pose, turning radius, word and the three segment lengths in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DubinsPath {
    /// Start pose.
    pub start: Pose,
    /// Turning radius of both arcs (all three for CCC words), metres.
    pub radius_m: f64,
    /// The word.
    pub word: DubinsWord,
    /// Lengths of the three segments, metres.
    pub segment_lengths_m: [f64; 3],
}

impl DubinsPath {
    /// Total length, metres.
    #[inline]
    pub fn length(&self) -> f64 {
        self.segment_lengths_m.iter().sum()
    }

    /// The word.
    pub fn word(&self) -> DubinsWord {
        self.word
    }

    /// Pose at arc length `s`, clamped to `[0, length]`.
    pub fn pose_at(&self, s: f64) -> Pose {
        // `max`/`min`, not `clamp`: no panic for a hand-built path with a NaN length.
        let mut remaining = s.max(0.0).min(self.length());
        let mut pose = self.start;
        let dirs = self.word.directions();
        for (k, &len) in self.segment_lengths_m.iter().enumerate() {
            let step = remaining.min(len);
            pose = advance(pose, dirs[k], self.radius_m, step);
            remaining -= step;
            if remaining <= 0.0 {
                break;
            }
        }
        pose
    }

    /// The end pose (the goal, up to rounding).
    pub fn end(&self) -> Pose {
        self.pose_at(self.length())
    }
}

/// Moves `pose` by arc length `s` along a segment of direction `dir` (+1 left, -1 right,
/// 0 straight) and radius `radius`.
fn advance(pose: Pose, dir: f64, radius: f64, s: f64) -> Pose {
    let h = pose.heading;
    if dir == 0.0 {
        Pose::new(pose.x + s * h.cos(), pose.y + s * h.sin(), h)
    } else {
        let phi = s / radius;
        let h1 = h + dir * phi;
        // Centre at pose + dir * radius * (-sin h, cos h), docs/model.md (10).
        Pose::new(
            pose.x + dir * radius * (h1.sin() - h.sin()),
            pose.y - dir * radius * (h1.cos() - h.cos()),
            h1,
        )
    }
}

impl Path for DubinsPath {
    fn length(&self) -> f64 {
        DubinsPath::length(self)
    }

    fn pose_at(&self, s: f64) -> Pose {
        DubinsPath::pose_at(self, s)
    }

    fn curvature_at(&self, s: f64) -> f64 {
        let dirs = self.word.directions();
        let mut acc = 0.0;
        for (k, &len) in self.segment_lengths_m.iter().enumerate() {
            acc += len;
            if s < acc || k == 2 {
                return dirs[k] / self.radius_m;
            }
        }
        dirs[2] / self.radius_m
    }

    fn segments(&self) -> Vec<Segment> {
        let dirs = self.word.directions();
        let mut pose = self.start;
        let mut out = Vec::with_capacity(3);
        for (k, &len) in self.segment_lengths_m.iter().enumerate() {
            let kappa = dirs[k] / self.radius_m;
            out.push(Segment {
                start: pose,
                length_m: len,
                curvature_start: kappa,
                curvature_end: kappa,
            });
            pose = advance(pose, dirs[k], self.radius_m, len);
        }
        out
    }
}

/// [`wrap_snap`] of two angles, lane by lane.
#[inline(always)]
fn wrap_snap_x2(a: f64x2) -> f64x2 {
    let tau = f64x2::splat(TAU);
    let r = a + (a.cmp_lt(f64x2::ZERO) & tau) - (a.cmp_ge(tau) & tau);
    r & !(tau - r).cmp_lt(f64x2::splat(ANGLE_SNAP_RAD))
}

/// [`wrap_snap_x2`] of two angles in `[-2 pi, 2 pi)`, which need no subtraction.
#[inline(always)]
fn wrap_snap_below_tau_x2(a: f64x2) -> f64x2 {
    let tau = f64x2::splat(TAU);
    let r = a + (a.cmp_lt(f64x2::ZERO) & tau);
    r & !(tau - r).cmp_lt(f64x2::splat(ANGLE_SNAP_RAD))
}

/// Wraps an angle in `[-2 pi, 4 pi)` into `[0, 2 pi)` by one exact addition or subtraction,
/// without a branch, and snaps values within [`ANGLE_SNAP_RAD`] of `2 pi` to 0. On that range
/// the result is, bit for bit, [`normalize`] followed by the snap (see its note on exactness).
#[inline]
fn wrap_snap(a: f64) -> f64 {
    wrap_snap_x2(f64x2::splat(a)).to_array()[0]
}

/// Normalises any finite angle to `[0, 2 pi)` and snaps values within [`ANGLE_SNAP_RAD`] of
/// `2 pi` to 0.
#[inline]
fn mod2pi_snap(a: f64) -> f64 {
    if (-TAU..2.0 * TAU).contains(&a) {
        wrap_snap(a)
    } else {
        let r = normalize(a);
        select(TAU - r < ANGLE_SNAP_RAD, 0.0, r)
    }
}

/// Where each word of [`DubinsWord::ALL`] sits in the lanes of [`Query`]: LSL, RSR in the
/// outer pair, LSR, RSL in the inner pair, and in the three-arc pair LRL (left side, lane 0)
/// before RLR (right side, lane 1).
const LANE_OF_WORD: [usize; 6] = [0, 1, 2, 3, 5, 4];

/// One query in units of the radius, in the start's body frame (origin at the start, x along
/// the start heading): the normalised segment angles of all six words and which of them
/// exist, computed side by side in three pairs of lanes (outer, inner, three-arc; left side
/// in lane 0, right side in lane 1) without a branch.
///
/// The frame needs no bearing to the goal (no `atan2` for it) and is exact when the goal
/// equals the start. The vectors join turning-circle centres, docs/model.md (10): the start's
/// left (right) centre is `(0, 1)` (`(0, -1)`), the goal's `g + (-sin delta, cos delta)`
/// (`g + (sin delta, -cos delta)`). The vectors of words that start with a right turn are
/// stored mirrored (`y -> -y`), so that their closed forms are those of the left-handed twin:
/// RSR is a mirrored LSL, RSL a mirrored LSR, RLR a mirrored LRL.
#[derive(Debug, Clone, Copy)]
struct Query {
    /// First arcs, per lane ([`LANE_OF_WORD`]).
    t: [f64; 6],
    /// Middle segments: the tangent of a two-arc word, the middle arc of a three-arc word.
    p: [f64; 6],
    /// Last arcs.
    q: [f64; 6],
    /// Total normalised lengths, `+inf` for words that do not join the poses.
    cost: [f64; 6],
}

impl Query {
    /// Prepares a query; `None` when the distance in radii overflows. Without `three_arc`
    /// the three-arc pair is not computed (its words cost `+inf`): for word sets without RLR
    /// and LRL, such as the paper's four CSC words.
    #[inline(always)]
    fn new(from: &Pose, to: &Pose, radius_m: f64, three_arc: bool) -> Option<Query> {
        let sp = f64x2::splat;
        let g = (f64x2::new([to.x, to.y]) - f64x2::new([from.x, from.y])) / sp(radius_m);
        if !g.is_finite().all() {
            return None;
        }
        let delta = mod2pi_snap(to.heading - from.heading);
        let (sin, cos) = trig::sin_cos_pair([from.heading, delta]);
        let ([s0, sd], [c0, cd]) = (sin.to_array(), cos.to_array());
        // The goal in the start's body frame.
        let [gx, gy] = g.to_array();
        let [x, y] = (g * sp(c0) + f64x2::new([gy, -gx]) * sp(s0)).to_array();
        let xx = sp(x);
        let yy = f64x2::new([y, -y]);
        // Outer words: start-left to goal-left, start-right to goal-right (mirrored); inner
        // words: start-left to goal-right, start-right to goal-left (mirrored).
        let (outer_x, outer_y) = (xx + f64x2::new([-sd, sd]), (yy + sp(cd)) - sp(1.0));
        let (inner_x, inner_y) = (xx + f64x2::new([sd, -sd]), (yy - sp(cd)) - sp(1.0));
        let outer_n2 = outer_x * outer_x + outer_y * outer_y;
        let inner_p2 = (inner_x * inner_x + inner_y * inner_y) - sp(4.0);
        // Tangent lengths: the centre distance (outer), `sqrt(|v|^2 - 4)` (inner, a squared
        // length in `[-P2_SNAP, 0)` taken as 0).
        let outer_p = outer_n2.sqrt();
        let inner_p = inner_p2.fast_max(f64x2::ZERO).sqrt();
        // Directions of the first arcs: the centre vector (outer, and three-arc before its
        // half middle arc), the centre vector turned left by `atan2(2, p)` (inner): the vector
        // times `(p + 2i)`.
        let outer_dir = trig::atan2_x2(outer_y, outer_x);
        let inner_dir = trig::atan2_x2(
            inner_y * inner_p + sp(2.0) * inner_x,
            inner_x * inner_p - sp(2.0) * inner_y,
        );
        // `delta` is in `[0, 2 pi)`, so both lanes are in `(-2 pi, 2 pi)`.
        let turn = wrap_snap_below_tau_x2(f64x2::new([delta, -delta]));
        // Two-arc words, docs/model.md (11): outer words end with `q = wrap(turn - t)`, inner ones
        // with `q = wrap(t - turn)`; when the circles of an outer word coincide
        // ([`COINCIDENT_CIRCLES`]) the path is the single arc of the turn, whatever direction
        // rounding gives the vanishing tangent.
        // Directions are in `[-pi, pi]`, and differences of two angles in `[0, 2 pi)` in
        // `(-2 pi, 2 pi)`: each a single wrap below `2 pi`.
        let coincident = outer_p.cmp_lt(sp(COINCIDENT_CIRCLES));
        let outer_t = wrap_snap_below_tau_x2(outer_dir);
        let outer_q = wrap_snap_below_tau_x2(turn - outer_t);
        let outer_t = coincident.blend(turn, outer_t);
        let outer_q = outer_q & !coincident;
        let inner_t = wrap_snap_below_tau_x2(inner_dir);
        let inner_q = wrap_snap_below_tau_x2(inner_t - turn);
        // Three-arc words, docs/model.md (12), on the outer centre vectors `|v| = 4 s` radii apart:
        // middle arc `m = 2 pi - acos(1 - |v|^2 / 8) = 2 pi - 2 asin(s)`, for `s >= 1/2` as
        // `pi + 4 asin(sqrt((1 - s) / 2))` (`1 - s` exact), so that one `asin` kernel on
        // `[0, 1/2]` serves both; `s` up to [`ACOS_SNAP`] beyond 1 is taken as 1 (`m = pi`).
        // Then `t = wrap(dir(v) + m / 2)`, `q = wrap(turn - t + m)`.
        let inf = sp(f64::INFINITY);
        let (triple_t, m, triple_q, triple_cost) = if three_arc {
            let s = (outer_p * sp(0.25)).fast_min(sp(1.0));
            let near = s.cmp_lt(sp(0.5));
            let half_chord = ((sp(1.0) - s) * sp(0.5)).sqrt();
            let asin = trig::asin_small_x2(near.blend(s, half_chord));
            let m = near.blend(sp(TAU) - sp(2.0) * asin, sp(PI) + sp(4.0) * asin);
            let triple_t = wrap_snap_x2(outer_dir + m * sp(0.5));
            let triple_q = wrap_snap_x2((turn - triple_t) + m);
            // The word exists when the centres are at most 4 radii apart (within the snap).
            let triple_exist = (sp(1.0) - outer_n2 / sp(8.0)).cmp_ge(sp(-1.0 - ACOS_SNAP));
            let triple_cost = triple_exist.blend((triple_t + m) + triple_q, inf);
            (triple_t, m, triple_q, triple_cost)
        } else {
            (f64x2::ZERO, f64x2::ZERO, f64x2::ZERO, inf)
        };
        // The outer words always exist, the inner ones when the circles do not overlap
        // (within the snap).
        let inner_exist = inner_p2.cmp_ge(sp(-P2_SNAP));
        let outer_cost = (outer_t + outer_p) + outer_q;
        let inner_cost = inner_exist.blend((inner_t + inner_p) + inner_q, inf);
        let cat = |a: f64x2, b: f64x2, c: f64x2| {
            let ([a0, a1], [b0, b1], [c0, c1]) = (a.to_array(), b.to_array(), c.to_array());
            [a0, a1, b0, b1, c0, c1]
        };
        Some(Query {
            t: cat(outer_t, inner_t, triple_t),
            p: cat(outer_p, inner_p, m),
            q: cat(outer_q, inner_q, triple_q),
            cost: cat(outer_cost, inner_cost, triple_cost),
        })
    }

    /// Normalised segment angles of `word`, or `None` when it does not exist.
    #[inline]
    fn angles(&self, word: DubinsWord) -> Option<[f64; 3]> {
        let j = LANE_OF_WORD[word as usize];
        (self.cost[j] != f64::INFINITY).then(|| [self.t[j], self.p[j], self.q[j]])
    }
}

/// The best word: word, normalised angles, normalised cost.
type Best = Option<(DubinsWord, [f64; 3], f64)>;

/// Chooses the shortest word of `words`: the first least cost in the order of
/// [`DubinsWord::ALL`] (the tie-break), without branches.
#[inline(always)]
fn select_shortest(q: &Query, words: WordSet) -> Best {
    let cost = |k: usize| select(words.0 & (1 << k) != 0, q.cost[LANE_OF_WORD[k]], f64::INFINITY);
    let costs = [cost(0), cost(1), cost(2), cost(3), cost(4), cost(5)];
    let mut k0 = 0;
    for k in 1..6 {
        k0 = if costs[k] < costs[k0] { k } else { k0 };
    }
    let j = LANE_OF_WORD[k0];
    (costs[k0] != f64::INFINITY).then(|| (DubinsWord::ALL[k0], [q.t[j], q.p[j], q.q[j]], costs[k0]))
}

/// Chooses the shortest word of `words` by taking each word's path in turn, in the order of
/// [`DubinsWord::ALL`], keeping the first of equally long ones.
fn select_exhaustive(q: &Query, words: WordSet) -> Best {
    let mut best: Best = None;
    for w in words.words() {
        if let Some(seg) = q.angles(w) {
            let cost = seg[0] + seg[1] + seg[2];
            if best.is_none_or(|(_, _, c)| cost < c) {
                best = Some((w, seg, cost));
            }
        }
    }
    best
}

/// Checks the inputs of a query and prepares it; `None` for the inputs that
/// [`query_error`] explains. The common case (all finite, radius > 0, a word set) is decided
/// by one test, without building any error text.
#[inline(always)]
fn prepare(from: &Pose, to: &Pose, radius_m: f64, words: WordSet) -> Option<Query> {
    let finite = f64x2::new([from.x, from.y]).is_finite()
        & f64x2::new([from.heading, to.x]).is_finite()
        & f64x2::new([to.y, to.heading]).is_finite()
        & f64x2::new([radius_m, radius_m]).is_finite();
    if finite.all() && radius_m > 0.0 && !words.is_empty() {
        let three_arc = words.contains(DubinsWord::Rlr) || words.contains(DubinsWord::Lrl);
        Query::new(from, to, radius_m, three_arc)
    } else {
        None
    }
}

/// The shortest word of `words` for a query, or the error of its inputs.
#[inline(always)]
fn choose(from: &Pose, to: &Pose, radius_m: f64, words: WordSet) -> Result<Best, CoreError> {
    match prepare(from, to, radius_m, words) {
        Some(q) => Ok(select_shortest(&q, words)),
        None => Err(query_error(from, to, radius_m, words)),
    }
}

/// The error of a query that [`prepare`] rejects: the first bad value, by name.
#[cold]
#[inline(never)]
fn query_error(from: &Pose, to: &Pose, radius_m: f64, words: WordSet) -> CoreError {
    let checked = from
        .validated("from")
        .and_then(|_| to.validated("to"))
        .and_then(|_| CoreError::check_positive("radius", radius_m));
    if let Err(e) = checked {
        return e;
    }
    if words.is_empty() {
        return CoreError::invalid("words", "[]", "the word set is empty");
    }
    CoreError::invalid(
        "radius",
        crate::error::compact_number(radius_m),
        format!(
            "is too small for the distance {} m: the distance in radii overflows",
            crate::error::compact_number(from.distance_to(to))
        ),
    )
}

/// Turns a selection into a path, or the error of an empty choice.
#[inline(always)]
fn build(from: Pose, to: Pose, radius_m: f64, words: WordSet, best: Best) -> Result<DubinsPath, CoreError> {
    let Some((word, seg, _)) = best else {
        return Err(no_word_error(from, to, words));
    };
    Ok(DubinsPath {
        start: from,
        radius_m,
        word,
        segment_lengths_m: [seg[0] * radius_m, seg[1] * radius_m, seg[2] * radius_m],
    })
}

/// The error of a word set none of whose words joins the poses.
#[cold]
#[inline(never)]
fn no_word_error(from: Pose, to: Pose, words: WordSet) -> CoreError {
    CoreError::Infeasible(format!(
        "no word of the set {:?} joins {from:?} to {to:?}",
        words.words().collect::<Vec<_>>()
    ))
}

/// The shortest Dubins path from `from` to `to` with turning radius `radius_m`, over all six
/// words.
///
/// # Errors
/// [`CoreError::NotFinite`] for a non-finite pose or radius, [`CoreError::InvalidParameter`]
/// for a radius `<= 0` or so small that the distance in radii overflows.
pub fn shortest(from: Pose, to: Pose, radius_m: f64) -> Result<DubinsPath, CoreError> {
    shortest_in(from, to, radius_m, WordSet::ALL)
}

/// The shortest Dubins path among the words of `words`. All six words are computed side by
/// side (see the module notes); the least cost among those of the set wins, ties going to the
/// word first in [`DubinsWord::ALL`]. The result is identical to
/// [`shortest_in_exhaustive`].
///
/// # Errors
/// As [`shortest`], plus [`CoreError::InvalidParameter`] for an empty word set and
/// [`CoreError::Infeasible`] when no word of the set joins the poses (possible only for sets
/// without all four CSC words).
pub fn shortest_in(from: Pose, to: Pose, radius_m: f64, words: WordSet) -> Result<DubinsPath, CoreError> {
    let best = choose(&from, &to, radius_m, words)?;
    build(from, to, radius_m, words, best)
}

/// As [`shortest_in`], but choosing word by word: each word's path in turn (as
/// [`path_of_word`] gives it), kept when strictly shorter than the best so far. The reference
/// that the tests compare the branch-free selection with.
///
/// # Errors
/// As [`shortest_in`].
pub fn shortest_in_exhaustive(
    from: Pose,
    to: Pose,
    radius_m: f64,
    words: WordSet,
) -> Result<DubinsPath, CoreError> {
    let q = prepare(&from, &to, radius_m, words).ok_or_else(|| query_error(&from, &to, radius_m, words))?;
    build(from, to, radius_m, words, select_exhaustive(&q, words))
}

/// Length in metres of [`shortest_in`]'s path, without building the path (the planner's fast
/// path). Equal, bit for bit, to `shortest_in(..)?.length()`.
///
/// # Errors
/// As [`shortest_in`].
pub fn shortest_length_in(from: Pose, to: Pose, radius_m: f64, words: WordSet) -> Result<f64, CoreError> {
    match choose(&from, &to, radius_m, words)? {
        Some((_, seg, _)) => Ok(seg[0] * radius_m + seg[1] * radius_m + seg[2] * radius_m),
        None => build(from, to, radius_m, words, None).map(|p| p.length()),
    }
}

/// Length in metres of [`shortest`]'s path, without building the path.
///
/// # Errors
/// As [`shortest`].
pub fn shortest_length(from: Pose, to: Pose, radius_m: f64) -> Result<f64, CoreError> {
    shortest_length_in(from, to, radius_m, WordSet::ALL)
}

/// The path of one given word, or `None` when that word does not join the poses.
///
/// # Errors
/// As [`shortest`].
pub fn path_of_word(
    from: Pose,
    to: Pose,
    radius_m: f64,
    word: DubinsWord,
) -> Result<Option<DubinsPath>, CoreError> {
    let words = WordSet::from_words(&[word]);
    let q = prepare(&from, &to, radius_m, words).ok_or_else(|| query_error(&from, &to, radius_m, words))?;
    Ok(q.angles(word).map(|seg| DubinsPath {
        start: from,
        radius_m,
        word,
        segment_lengths_m: [seg[0] * radius_m, seg[1] * radius_m, seg[2] * radius_m],
    }))
}

/// The Dubins steering family with a chosen word set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Dubins {
    /// The words to choose from.
    pub words: WordSet,
}

impl Steering for Dubins {
    type Path = DubinsPath;

    fn steer(&self, from: Pose, to: Pose, radius_m: f64) -> Result<DubinsPath, CoreError> {
        shortest_in(from, to, radius_m, self.words)
    }

    fn shortest_length(&self, from: Pose, to: Pose, radius_m: f64) -> Result<f64, CoreError> {
        shortest_length_in(from, to, radius_m, self.words)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    fn assert_ends_at(p: &DubinsPath, goal: Pose) {
        let e = p.end();
        let scale = 1.0 + p.length();
        assert!((e.x - goal.x).abs() < 1e-9 * scale, "{e:?} vs {goal:?}");
        assert!((e.y - goal.y).abs() < 1e-9 * scale, "{e:?} vs {goal:?}");
        assert!(crate::angle::signed_difference(e.heading, goal.heading).abs() < 1e-9);
    }

    #[test]
    fn straight_ahead_is_the_distance() {
        let from = Pose::new(0.0, 0.0, 0.0);
        let to = Pose::new(1000.0, 0.0, 0.0);
        let p = shortest(from, to, 150.0).unwrap();
        assert!((p.length() - 1000.0).abs() < 1e-9);
        assert_ends_at(&p, to);
    }

    #[test]
    fn half_turn_is_pi_rho() {
        let from = Pose::new(0.0, 0.0, 0.0);
        let to = Pose::new(0.0, 300.0, PI);
        let p = shortest(from, to, 150.0).unwrap();
        assert!((p.length() - PI * 150.0).abs() < 1e-9, "{p:?}");
        assert_ends_at(&p, to);
    }

    #[test]
    fn goal_equals_start_is_zero() {
        let from = Pose::new(12.0, -7.0, 1.3);
        let p = shortest(from, from, 50.0).unwrap();
        assert!(p.length() < 1e-9, "{p:?}");
    }

    #[test]
    fn three_arc_middle_arcs_obey_the_law_of_cosines() {
        // The middle arc of RLR (LRL) joins two circles of radius rho whose centres are d apart
        // through a third circle tangent to both: by the law of cosines in the triangle of the
        // centres (sides 2 rho, 2 rho, d), cos(m) = 1 - d^2 / (8 rho^2), independent of the
        // asin route the query takes. cos is well conditioned at m = pi, where acos is not.
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut r = || rng.random::<f64>();
        let mut checked = 0;
        for k in 0..200_000 {
            let rho = 10.0 + 200.0 * r();
            let from = Pose::new(0.0, 0.0, r() * TAU);
            // Goals within about 5 radii; every tenth one a multiple of pi/2 away in heading.
            let h = if k % 10 == 0 {
                (k % 4) as f64 * PI / 2.0
            } else {
                r() * TAU
            };
            let to = Pose::new(
                (r() - 0.5) * 10.0 * rho,
                (r() - 0.5) * 10.0 * rho,
                from.heading + h,
            );
            for (word, dir) in [(DubinsWord::Rlr, -1.0), (DubinsWord::Lrl, 1.0)] {
                // World-frame centres: pose + dir * rho * (-sin, cos), docs/model.md (10).
                let centre = |p: &Pose| {
                    (
                        p.x - dir * rho * p.heading.sin(),
                        p.y + dir * rho * p.heading.cos(),
                    )
                };
                let (c0, c1) = (centre(&from), centre(&to));
                let d = (c1.0 - c0.0).hypot(c1.1 - c0.1) / rho;
                let path = path_of_word(from, to, rho, word).unwrap();
                // Exists up to 4 radii (within the snap), not beyond.
                if (d - 4.0).abs() > 1e-9 {
                    assert_eq!(path.is_some(), d < 4.0, "{word} at {d} radii");
                }
                let Some(path) = path else { continue };
                let m = path.segment_lengths_m[1] / rho;
                assert!((PI - 1e-12..=TAU + 1e-12).contains(&m), "{word}: middle arc {m}");
                // The rounding of d (a few ulps of 4) moves cos(m) by about 1e-15.
                let want = (1.0 - d * d / 8.0).max(-1.0);
                assert!(
                    (m.cos() - want).abs() < 1e-13,
                    "{word} at {d} radii: cos {} vs {want}",
                    m.cos()
                );
                checked += 1;
            }
        }
        assert!(
            checked > 50_000,
            "{checked}: the test would not see a wrong middle arc"
        );
    }

    #[test]
    fn headings_many_turns_away_give_the_same_path() {
        // Pose fields are public, so headings need not be normalised: beyond the fast range of
        // the sine-cosine kernel (64 rad) the query falls back to libm, with the same result.
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for _ in 0..2_000 {
            let mut pose = || {
                Pose::new(
                    rng.random_range(-500.0..500.0),
                    rng.random_range(-500.0..500.0),
                    rng.random_range(0.0..TAU),
                )
            };
            let (a, b) = (pose(), pose());
            let rho = 120.0;
            let want = shortest(a, b, rho).unwrap();
            for turns in [11.0, -3.0, 1e4, -1e6] {
                let far = |p: Pose| Pose {
                    heading: p.heading + turns * TAU,
                    ..p
                };
                let got = shortest(far(a), far(b), rho).unwrap();
                assert_eq!(got.word, want.word, "{a:?} -> {b:?} at {turns} turns");
                // The heading of 1e6 turns carries its own rounding (1e-9 rad at 6e6 rad).
                assert!(
                    (got.length() - want.length()).abs() < 1e-5 * rho,
                    "{got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn a_hand_built_path_of_nan_length_is_sampled_without_a_panic() {
        // The fields are public, so a caller can build any path; sampling it must not panic.
        let p = DubinsPath {
            start: Pose::new(1.0, 2.0, 0.5),
            radius_m: 100.0,
            word: DubinsWord::Lsl,
            segment_lengths_m: [f64::NAN; 3],
        };
        for s in [0.0, 10.0, f64::NAN, -1.0] {
            let _ = p.pose_at(s);
            let _ = p.curvature_at(s);
        }
        assert_eq!(p.pose_at(-1.0), p.start);
    }

    #[test]
    fn an_overflowing_distance_names_both_numbers_compactly() {
        let e = shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(1e308, 0.0, 0.0), 1e-300)
            .unwrap_err()
            .to_string();
        assert!(e.contains("radius: 1e-300") && e.contains("1e308 m"), "{e}");
        assert!(e.len() < 200, "{e}");
    }

    #[test]
    fn bad_inputs_are_errors() {
        let a = Pose::new(0.0, 0.0, 0.0);
        assert!(shortest(a, a, 0.0).is_err());
        assert!(shortest(a, a, -1.0).is_err());
        assert!(shortest(a, a, f64::NAN).is_err());
        assert!(shortest(Pose::new(f64::NAN, 0.0, 0.0), a, 1.0).is_err());
    }
}
