//! Dubins shortest paths: curves of bounded curvature between two poses (Dubins 1957), with
//! all six words (LSL, RSR, LSR, RSL, RLR, LRL) or a restricted set such as the paper's four
//! CSC words (Chen et al. 2018). MODEL.md (10)-(12).
//!
//! The closed forms are those of Shkel and Lumelsky (2001), rewritten on the vectors that join
//! the turning-circle centres (MODEL.md (10)) in the start's body frame and in units of the
//! radius: no bearing to the goal is needed, and the words that start with a right turn are
//! the mirror images of LSL, LSR and LRL, so three closed forms serve the six words.
//!
//! Instead of Shkel and Lumelsky's case table (with the corrections OMPL adopted), a query
//! computes the four two-arc words exactly, side by side and without a branch: two
//! sine-cosine pairs and four arctangents ([`crate::trig`], branch-free fdlibm kernels), four
//! square roots. On random queries the word that wins is random, so the branches of any case
//! table or of evaluating words one by one are mispredicted often, and each costs more than
//! an arctangent computed alongside the others. The three-arc words, which exist only when
//! the centres are at most 4 radii apart, are computed only when an `acos`-free bound of
//! their middle arc (from bounds of `asin`) and then the bound with the middle arc do not
//! exceed the best length: on random queries 0.25 `acos` per query. The result is identical,
//! bit for bit, to evaluating every word ([`shortest_in_exhaustive`]).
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

/// Relative slack of the lower bounds of the three-arc words. A bound and the length it bounds
/// are computed along different rounding paths, and snapping ([`ANGLE_SNAP_RAD`], twice per
/// word) can make a length fall below its bound by up to 2e-9; a word is skipped only when its
/// bound exceeds the best length by more than `1e-8 (1 + bound)`, so no word that could win
/// (or tie) is ever skipped, while words longer by more than that are never computed.
pub const LOWER_BOUND_SLACK: f64 = 1e-8;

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

impl<'de> Deserialize<'de> for WordSet {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Repr {
            Name(String),
            List(Vec<DubinsWord>),
        }
        match Repr::deserialize(d)? {
            Repr::Name(n) => match n.to_ascii_lowercase().as_str() {
                "all" => Ok(WordSet::ALL),
                "csc" => Ok(WordSet::CSC),
                other => Err(serde::de::Error::custom(format!(
                    "unknown word set {other:?}: expected \"all\", \"csc\" or a list of words"
                ))),
            },
            Repr::List(l) if l.is_empty() => Err(serde::de::Error::custom("the word set is empty")),
            Repr::List(l) => Ok(WordSet::from_words(&l)),
        }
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
        let mut remaining = s.clamp(0.0, self.length());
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
        // Centre at pose + dir * radius * (-sin h, cos h), MODEL.md (10).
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

/// Wraps an angle in `[-2 pi, 4 pi)` into `[0, 2 pi)` by one exact addition or subtraction,
/// without a branch, and snaps values within [`ANGLE_SNAP_RAD`] of `2 pi` to 0. On that range
/// the result is, bit for bit, [`normalize`] followed by the snap (see its note on exactness).
#[inline]
fn wrap_snap(a: f64) -> f64 {
    let r = a + select(a < 0.0, TAU, 0.0) - select(a >= TAU, TAU, 0.0);
    select(TAU - r < ANGLE_SNAP_RAD, 0.0, r)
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

/// `acos(c)` with `c` clamped to `[-1, 1]`: a three-arc word exists up to [`ACOS_SNAP`]
/// beyond -1 ([`triple_exists`]). `libm`'s acos: within an ulp like the platform's, faster
/// than glibc's (10 ns against 18 ns here) and the same on every platform (see
/// [`Query::new`]).
#[inline]
fn clamped_acos(c: f64) -> f64 {
    libm::acos(c.clamp(-1.0, 1.0))
}

/// Index of a word in [`DubinsWord::ALL`] (the tie-break order: among equally long words the
/// first in that order wins, in the pruned and in the exhaustive evaluation alike).
#[inline]
fn index_of(word: DubinsWord) -> usize {
    word as usize
}

/// One query in units of the radius, in the start's body frame (origin at the start, x along
/// the start heading), with everything the six words share computed once.
///
/// The frame needs no bearing to the goal (no `atan2` for it) and is exact when the goal
/// equals the start. The four vectors join turning-circle centres, MODEL.md (10): the start's
/// left (right) centre is `(0, 1)` (`(0, -1)`), the goal's `g + (-sin delta, cos delta)`
/// (`g + (sin delta, -cos delta)`). The vectors of words that start with a right turn are
/// stored mirrored (`y -> -y`), so that their closed forms are those of the left-handed twin:
/// RSR is a mirrored LSL, RSL a mirrored LSR, RLR a mirrored LRL.
#[derive(Debug, Clone, Copy)]
struct Query {
    /// Total turn of each side: `[delta, wrap(-delta)]`, with `delta = psi_goal - psi_start`
    /// in `[0, 2 pi)`, both snapped as [`mod2pi_snap`].
    turn: [f64; 2],
    /// Centre vectors: start-left to goal-left, start-right to goal-right (mirrored),
    /// start-left to goal-right, start-right to goal-left (mirrored).
    v: [[f64; 2]; 4],
    /// Squared norms of [`Query::v`].
    n2: [f64; 4],
    /// Tangent lengths of LSL, RSR (the norms of their vectors), LSR, RSL (`sqrt(|v|^2 - 4)`,
    /// a squared length in `[-P2_SNAP, 0)` taken as 0; 0 when the word does not exist).
    p: [f64; 4],
    /// The words that join the poses.
    exist: WordSet,
}

impl Query {
    /// Prepares a query; `None` when the distance in radii overflows.
    #[inline(always)]
    fn new(from: &Pose, to: &Pose, radius_m: f64) -> Option<Query> {
        let gx = (to.x - from.x) / radius_m;
        let gy = (to.y - from.y) / radius_m;
        if !(gx.is_finite() && gy.is_finite()) {
            return None;
        }
        let delta = mod2pi_snap(to.heading - from.heading);
        let [(s0, c0), (sd, cd)] = trig::sin_cos_pair([from.heading, delta]);
        // The goal in the start's body frame.
        let x = gx * c0 + gy * s0;
        let y = gy * c0 - gx * s0;
        let v = [
            [x - sd, y + cd - 1.0],
            [x + sd, -(y - cd + 1.0)],
            [x + sd, y - cd - 1.0],
            [x - sd, -(y + cd + 1.0)],
        ];
        let norm2 = |[a, b]: [f64; 2]| a * a + b * b;
        let n2 = [norm2(v[0]), norm2(v[1]), norm2(v[2]), norm2(v[3])];
        let inner = [n2[2] - 4.0, n2[3] - 4.0];
        // Bits of the words in the order of `DubinsWord::ALL`: the outer words always exist.
        let exist = 0b11
            | u8::from(inner[0] >= -P2_SNAP) << 2
            | u8::from(inner[1] >= -P2_SNAP) << 3
            | u8::from(triple_exists(n2[1])) << 4
            | u8::from(triple_exists(n2[0])) << 5;
        Some(Query {
            turn: [delta, wrap_snap(-delta)],
            v,
            n2,
            p: [
                n2[0].sqrt(),
                n2[1].sqrt(),
                inner[0].max(0.0).sqrt(),
                inner[1].max(0.0).sqrt(),
            ],
            exist: WordSet(exist),
        })
    }

    /// Per word, in the order of [`DubinsWord::ALL`]: the direction whose angle is its first
    /// arc (as `atan2` arguments), its side's turn and its tangent length (0 for the
    /// three-arc words).
    ///
    /// - Outer (LSL, RSR): the direction of the centre vector.
    /// - Inner (LSR, RSL): the tangent leaves the centre line turned left by `atan2(2, p)`:
    ///   the centre vector times `(p + 2i)`.
    /// - Triple (RLR, LRL): the direction of the centre vector (the first arc adds `m / 2`).
    #[inline(always)]
    fn words(&self) -> Words {
        let [d, dr] = self.turn;
        let [[x0, y0], [x1, y1], [x2, y2], [x3, y3]] = self.v;
        let [p0, p1, p2, p3] = self.p;
        Words {
            dir_y: [y0, y1, y2 * p2 + 2.0 * x2, y3 * p3 + 2.0 * x3, y1, y0],
            dir_x: [x0, x1, x2 * p2 - 2.0 * y2, x3 * p3 - 2.0 * y3, x1, x0],
            turn: [d, dr, d, dr, dr, d],
            tangent: [p0, p1, p2, p3, 0.0, 0.0],
        }
    }

    /// Normalised segment angles of `word`, or `None` when it does not exist.
    fn angles(&self, word: DubinsWord) -> Option<[f64; 3]> {
        let k = index_of(word);
        let w = self.words();
        self.exist.contains(word).then(|| {
            if k < 4 {
                w.two_arc(k, w.first_arc(k))
            } else {
                w.three_arc(k, self.middle_arc(5 - k))
            }
        })
    }

    /// The middle arc `m = 2 pi - acos(1 - |v|^2 / 8)` of a three-arc word on centre vector
    /// `i`, MODEL.md (12) (the word must exist).
    #[inline]
    fn middle_arc(&self, i: usize) -> f64 {
        TAU - clamped_acos(1.0 - self.n2[i] / 8.0)
    }

    /// A lower bound of the three-arc word on side `side` (RLR: 1, LRL: 0; centre vector the
    /// same index) without `acos`. Its middle arc is
    /// `m = 2 pi - acos(1 - 2 s^2) = 2 pi - 2 asin(s)` with `s = |v| / 4`, and the series of
    /// `asin` has positive coefficients summing to `pi / 2` at `s = 1`, so for `s` in `[0, 1]`
    /// `s + s^3 / 6 <= asin(s) <= s + (pi / 2 - 1) s^3`: `m` lies in `[m_lo, m_hi]`, an
    /// interval of width at most `0.81 s^3`. The outer arcs add up to `wrap(m + turn)`, which
    /// over that interval is at least `wrap(m_lo + turn)` unless the interval reaches a full
    /// turn. (Beyond `s = 1`, where the word exists only by [`ACOS_SNAP`], `m_lo` is below the
    /// clamped `m = pi`, so the bound stays below the length.)
    #[inline(always)]
    fn triple_cheap_bound(&self, side: usize) -> f64 {
        const ASIN_CUBIC_HI: f64 = PI / 2.0 - 1.0;
        let s = self.p[side] / 4.0;
        let s3 = s * s * s;
        let m_lo = TAU - 2.0 * (s + ASIN_CUBIC_HI * s3);
        let m_hi = TAU - 2.0 * (s + s3 / 6.0);
        let outer = wrap_snap(m_lo + self.turn[side]);
        m_lo + select(
            outer + (m_hi - m_lo) < TAU - ARC_MARGIN,
            (outer - ARC_MARGIN).max(0.0),
            0.0,
        )
    }

    /// The lower bound of the three-arc word on side `side` once its middle arc `m` is known:
    /// `m` plus the least outer arcs, which add up to `m + turn` modulo `2 pi`.
    #[inline]
    fn triple_bound(&self, m: f64, side: usize) -> f64 {
        let outer = wrap_snap(m + self.turn[side]);
        m + if outer < TAU - ARC_MARGIN {
            (outer - ARC_MARGIN).max(0.0)
        } else {
            0.0
        }
    }
}

/// Margin of the three-arc bounds, radians: larger than [`ANGLE_SNAP_RAD`] (the exact
/// evaluation may snap an outer arc of nearly `2 pi` to 0, so the outer arcs may add up to
/// up to that much less than `wrap(m + turn)`) and than the rounding of the sums (a few
/// ulps of `4 pi`).
const ARC_MARGIN: f64 = 1e-8;

/// Whether a three-arc word exists for centres `sqrt(n2)` radii apart: the `acos` argument
/// `1 - n2 / 8` is at least -1, within [`ACOS_SNAP`].
#[inline]
fn triple_exists(n2: f64) -> bool {
    1.0 - n2 / 8.0 >= -1.0 - ACOS_SNAP
}

/// What the closed forms need of each word, in the order of [`DubinsWord::ALL`]
/// ([`Query::words`]).
#[derive(Debug, Clone, Copy)]
struct Words {
    dir_y: [f64; 6],
    dir_x: [f64; 6],
    turn: [f64; 6],
    tangent: [f64; 6],
}

impl Words {
    /// The first arc of a two-arc word `k` (LSL, RSR, LSR, RSL): the angle of its direction,
    /// MODEL.md (11).
    #[inline(always)]
    fn first_arc(&self, k: usize) -> f64 {
        wrap_snap(trig::atan2(self.dir_y[k], self.dir_x[k]))
    }

    /// Normalised segment angles `(t, p, q)` of the two-arc word `k` with first arc `t`:
    /// outer words end with `q = wrap(turn - t)`, inner ones with `q = wrap(t - turn)`; when
    /// the circles of an outer word coincide ([`COINCIDENT_CIRCLES`]) the path is the single
    /// arc of the turn, whatever direction rounding gives the vanishing tangent.
    #[inline(always)]
    fn two_arc(&self, k: usize, t: f64) -> [f64; 3] {
        let (turn, p) = (self.turn[k], self.tangent[k]);
        let outer = k < 2;
        let q = wrap_snap(select(outer, turn - t, t - turn));
        let coincident = (p < COINCIDENT_CIRCLES) & outer;
        [select(coincident, turn, t), p, select(coincident, 0.0, q)]
    }

    /// Normalised segment angles `(t, m, q)` of the three-arc word `k` (RLR, LRL) with middle
    /// arc `m`: `t = wrap(dir(v) + m / 2)`, `q = wrap(turn - t + m)`, MODEL.md (12).
    #[inline]
    fn three_arc(&self, k: usize, m: f64) -> [f64; 3] {
        let t = wrap_snap(trig::atan2(self.dir_y[k], self.dir_x[k]) + m / 2.0);
        [t, m, wrap_snap(self.turn[k] - t + m)]
    }
}

/// The best word so far: word, normalised angles, normalised cost.
type Best = Option<(DubinsWord, [f64; 3], f64)>;

/// Whether `(cost, word)` beats `best`: shorter, or as long and earlier in
/// [`DubinsWord::ALL`]. A total order, so the result does not depend on evaluation order.
#[inline]
fn beats(cost: f64, word: DubinsWord, best: &Best) -> bool {
    match best {
        None => true,
        Some((w, _, c)) => cost < *c || (cost == *c && index_of(word) < index_of(*w)),
    }
}

/// Offers the word `k` with angles `seg` to `best`.
#[inline]
fn offer(k: usize, seg: [f64; 3], best: &mut Best) {
    let w = DubinsWord::ALL[k];
    let cost = seg[0] + seg[1] + seg[2];
    if beats(cost, w, best) {
        *best = Some((w, seg, cost));
    }
}

/// Whether a word of lower bound `lb` could still win (or tie) against the best cost.
#[inline]
fn may_win(lb: f64, best_cost: f64) -> bool {
    lb - LOWER_BOUND_SLACK * (1.0 + lb) <= best_cost
}

/// Chooses the shortest word of `words`; returns exactly what [`select_exhaustive`]
/// returns.
///
/// The four two-arc words are computed exactly, side by side and without branches (four
/// independent arctangents cost less than the mispredicted branches of choosing among
/// them). A three-arc word is computed only when its cheap bound
/// ([`Query::triple_cheap_bound`]) and then its bound with the middle arc
/// ([`Query::triple_bound`]) do not exceed the best length found; when its centres are more
/// than 4 radii apart it does not exist and costs nothing.
#[inline(always)]
fn select_pruned(q: &Query, words: WordSet) -> Best {
    let w = q.words();
    let present = q.exist.0 & words.0;
    // Written out so that every index is a constant after inlining.
    let dir = trig::atan2_x4(
        [w.dir_y[0], w.dir_y[1], w.dir_y[2], w.dir_y[3]],
        [w.dir_x[0], w.dir_x[1], w.dir_x[2], w.dir_x[3]],
    );
    let seg = |k: usize| w.two_arc(k, wrap_snap(dir[k]));
    let segs = [seg(0), seg(1), seg(2), seg(3)];
    let cost = |k: usize| {
        let [t, p, q] = segs[k];
        select(present & (1 << k) != 0, t + p + q, f64::INFINITY)
    };
    let costs = [cost(0), cost(1), cost(2), cost(3)];
    // The first least cost (the order of `beats`), without branches.
    let mut k0 = 0;
    for k in 1..4 {
        k0 = if costs[k] < costs[k0] { k } else { k0 };
    }
    let mut best: Best = (costs[k0] != f64::INFINITY).then(|| (DubinsWord::ALL[k0], segs[k0], costs[k0]));
    // The three-arc words only when their bounds do not rule them out (rarely).
    for k in 4..6 {
        let best_cost = best.map_or(f64::INFINITY, |(_, _, c)| c);
        if present & (1 << k) != 0 && may_win(q.triple_cheap_bound(5 - k), best_cost) {
            let side = 5 - k;
            let m = q.middle_arc(side);
            if may_win(q.triple_bound(m, side), best_cost) {
                offer(k, w.three_arc(k, m), &mut best);
            }
        }
    }
    best
}

/// Chooses the shortest word of `words` by computing every one of them.
fn select_exhaustive(q: &Query, words: WordSet) -> Best {
    let mut best: Best = None;
    for w in words.words() {
        if let Some(seg) = q.angles(w) {
            offer(index_of(w), seg, &mut best);
        }
    }
    best
}

/// Checks the inputs of a query and prepares it. The common case (all finite, radius > 0, a
/// word set) is decided inline without building any error text; [`query_error`] explains
/// the others.
#[inline(always)]
fn prepare(from: &Pose, to: &Pose, radius_m: f64, words: WordSet) -> Result<Query, CoreError> {
    let all_finite = from.x.is_finite()
        && from.y.is_finite()
        && from.heading.is_finite()
        && to.x.is_finite()
        && to.y.is_finite()
        && to.heading.is_finite();
    let query = if all_finite && radius_m.is_finite() && radius_m > 0.0 && !words.is_empty() {
        Query::new(from, to, radius_m)
    } else {
        None
    };
    match query {
        Some(q) => Ok(q),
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
        radius_m,
        format!(
            "is too small for the distance {} m: the distance in radii overflows",
            from.distance_to(to)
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

/// The shortest Dubins path among the words of `words`. Words that cannot win (their cheap
/// lower bound exceeds a length already found) are not computed; the result is identical to
/// [`shortest_in_exhaustive`].
///
/// # Errors
/// As [`shortest`], plus [`CoreError::InvalidParameter`] for an empty word set and
/// [`CoreError::Infeasible`] when no word of the set joins the poses (possible only for sets
/// without all four CSC words).
pub fn shortest_in(from: Pose, to: Pose, radius_m: f64, words: WordSet) -> Result<DubinsPath, CoreError> {
    let q = prepare(&from, &to, radius_m, words)?;
    build(from, to, radius_m, words, select_pruned(&q, words))
}

/// As [`shortest_in`], but computing every word of the set (no pruning): the reference that
/// the tests compare the pruned evaluation with.
///
/// # Errors
/// As [`shortest_in`].
pub fn shortest_in_exhaustive(
    from: Pose,
    to: Pose,
    radius_m: f64,
    words: WordSet,
) -> Result<DubinsPath, CoreError> {
    let q = prepare(&from, &to, radius_m, words)?;
    build(from, to, radius_m, words, select_exhaustive(&q, words))
}

/// Length in metres of [`shortest_in`]'s path, without building the path (the planner's fast
/// path). Equal, bit for bit, to `shortest_in(..)?.length()`.
///
/// # Errors
/// As [`shortest_in`].
pub fn shortest_length_in(from: Pose, to: Pose, radius_m: f64, words: WordSet) -> Result<f64, CoreError> {
    let q = prepare(&from, &to, radius_m, words)?;
    match select_pruned(&q, words) {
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
    let q = prepare(&from, &to, radius_m, words)?;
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
    fn three_arc_bounds_never_exceed_the_length() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut r = || rng.random::<f64>();
        let mut checked = 0;
        for k in 0..200_000 {
            // Goals within about 5 radii, where three-arc words exist; every tenth goal on a
            // heading a multiple of pi/2 away, where arcs of 0 and 2 pi meet.
            let from = Pose::new(0.0, 0.0, r() * TAU);
            let h = if k % 10 == 0 {
                (k % 4) as f64 * PI / 2.0
            } else {
                r() * TAU
            };
            let to = Pose::new((r() - 0.5) * 10.0, (r() - 0.5) * 10.0, from.heading + h);
            let q = Query::new(&from, &to, 1.0).unwrap();
            for word in [DubinsWord::Rlr, DubinsWord::Lrl] {
                let Some(seg) = q.angles(word) else { continue };
                let length = seg[0] + seg[1] + seg[2];
                let side = 5 - index_of(word);
                let cheap = q.triple_cheap_bound(side);
                let sharp = q.triple_bound(q.middle_arc(side), side);
                assert!(cheap <= sharp + 1e-12, "{word}: cheap {cheap} > sharp {sharp}");
                assert!(sharp <= length + 1e-12, "{word}: bound {sharp} > length {length}");
                // Never below the least middle arc, pi (less a rounding at 4 radii).
                assert!(cheap >= PI - 1e-9, "{word}: cheap bound {cheap}");
                checked += 1;
            }
        }
        assert!(
            checked > 100_000,
            "{checked}: the test would not see a wrong bound"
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
    fn bad_inputs_are_errors() {
        let a = Pose::new(0.0, 0.0, 0.0);
        assert!(shortest(a, a, 0.0).is_err());
        assert!(shortest(a, a, -1.0).is_err());
        assert!(shortest(a, a, f64::NAN).is_err());
        assert!(shortest(Pose::new(f64::NAN, 0.0, 0.0), a, 1.0).is_err());
    }
}
