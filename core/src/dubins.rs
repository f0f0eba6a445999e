//! Dubins shortest paths: curves of bounded curvature between two poses (Dubins 1957), with
//! all six words (LSL, RSR, LSR, RSL, RLR, LRL) or a restricted set such as the paper's four
//! CSC words (Chen et al. 2018). MODEL.md (10)-(12).
//!
//! The closed forms are those of Shkel and Lumelsky (2001), rewritten on the vectors that join
//! the turning-circle centres (MODEL.md (10)) in units of the radius: no bearing to the goal is
//! needed, so a query costs two `sin_cos`, four square roots and one `atan2` (plus one `acos`
//! for a CCC word) per word evaluated. Instead of Shkel and Lumelsky's case table (with the
//! corrections OMPL adopted), the words are pruned with cheap lower bounds that need no
//! `atan2`: LSL turns by exactly the heading change `delta`, or `delta + 2 pi` when two cross
//! products show its first arc exceeds `delta`; RSR the same mirrored; LSR and RSL by at least
//! the least turn over the octant of their tangent direction; a CCC word by its middle arc
//! plus the least outer arcs. Words are evaluated in increasing order of bound and evaluation
//! stops when the next bound exceeds the best length found, so the result is identical, bit
//! for bit, to evaluating every word ([`shortest_in_exhaustive`]); on random queries about 1.2
//! words are evaluated per query instead of 6.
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

/// Relative slack of the lower bounds used for pruning. A bound and the length it bounds are
/// computed along different rounding paths, and snapping ([`ANGLE_SNAP_RAD`], twice per word)
/// can make a length fall below its bound by up to 2e-9; a word is skipped only when its bound
/// exceeds the best length by more than `1e-8 (1 + bound)`, so no word that could win (or tie)
/// is ever skipped, while words longer by more than that are never computed.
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

/// Normalises an angle to `[0, 2 pi)` and snaps values within [`ANGLE_SNAP_RAD`] of `2 pi` to 0.
#[inline]
fn mod2pi_snap(a: f64) -> f64 {
    let r = normalize(a);
    if TAU - r < ANGLE_SNAP_RAD {
        0.0
    } else {
        r
    }
}

/// `sqrt(p2)`, with `p2` in `[-P2_SNAP, 0)` taken as `0` and `None` below that.
#[inline]
fn snap_sqrt(p2: f64) -> Option<f64> {
    if p2 >= 0.0 {
        Some(p2.sqrt())
    } else if p2 >= -P2_SNAP {
        Some(0.0)
    } else {
        None
    }
}

/// `acos(c)`, with `c` within [`ACOS_SNAP`] outside `[-1, 1]` clamped and `None` beyond.
#[inline]
fn snap_acos(c: f64) -> Option<f64> {
    if c.abs() <= 1.0 {
        Some(c.acos())
    } else if c.abs() <= 1.0 + ACOS_SNAP {
        Some(c.clamp(-1.0, 1.0).acos())
    } else {
        None
    }
}

/// Index of a word in [`DubinsWord::ALL`] (the tie-break order: among equally long words the
/// first in that order wins, in the pruned and in the exhaustive evaluation alike).
#[inline]
fn index_of(word: DubinsWord) -> usize {
    word as usize
}

/// One query in units of the radius, with everything the six words share computed once.
///
/// Works in the world frame translated to the start and scaled by `1 / rho`, so it needs no
/// bearing to the goal (no `atan2` for it) and stays exact when the goal equals the start.
/// The four vectors join turning-circle centres, MODEL.md (10): from the start's left (right)
/// circle to the goal's left (right) circle. A word's first angle is the heading of its
/// tangent (or of its centre line) relative to the start heading, read off by rotating the
/// vector by `-psi_start` instead of subtracting angles.
#[derive(Debug, Clone, Copy)]
struct Query {
    /// `cos` and `sin` of the start heading.
    cos0: f64,
    sin0: f64,
    /// Heading change `psi_goal - psi_start` in `[0, 2 pi)`, snapped as [`mod2pi_snap`].
    delta: f64,
    /// `cos` and `sin` of the heading change.
    cos_delta: f64,
    sin_delta: f64,
    /// Start-left to goal-left centre (LSL, LRL).
    v_ll: [f64; 2],
    /// Start-right to goal-right centre (RSR, RLR).
    v_rr: [f64; 2],
    /// Start-left to goal-right centre (LSR).
    v_lr: [f64; 2],
    /// Start-right to goal-left centre (RSL).
    v_rl: [f64; 2],
    /// Tangent lengths of LSL, RSR, LSR, RSL (`None`: the word does not exist).
    p_csc: [Option<f64>; 4],
    /// `cos` of the middle arc's supplement for RLR and LRL (`1 - |v|^2 / 8`).
    c_ccc: [f64; 2],
}

impl Query {
    /// Prepares a query; `None` when the distance in radii overflows.
    #[inline]
    fn new(from: &Pose, to: &Pose, radius_m: f64) -> Option<Query> {
        let gx = (to.x - from.x) / radius_m;
        let gy = (to.y - from.y) / radius_m;
        if !(gx.is_finite() && gy.is_finite()) {
            return None;
        }
        let (s0, c0) = from.heading.sin_cos();
        let (s1, c1) = to.heading.sin_cos();
        let v_ll = [gx - s1 + s0, gy + c1 - c0];
        let v_rr = [gx + s1 - s0, gy - c1 + c0];
        let v_lr = [gx + s1 + s0, gy - c1 - c0];
        let v_rl = [gx - s1 - s0, gy + c1 + c0];
        let n2 = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
        let (n_ll, n_rr) = (n2(v_ll), n2(v_rr));
        Some(Query {
            cos0: c0,
            sin0: s0,
            delta: mod2pi_snap(to.heading - from.heading),
            cos_delta: c1 * c0 + s1 * s0,
            sin_delta: s1 * c0 - c1 * s0,
            v_ll,
            v_rr,
            v_lr,
            v_rl,
            p_csc: [
                Some(n_ll.sqrt()),
                Some(n_rr.sqrt()),
                snap_sqrt(n2(v_lr) - 4.0),
                snap_sqrt(n2(v_rl) - 4.0),
            ],
            c_ccc: [1.0 - n_rr / 8.0, 1.0 - n_ll / 8.0],
        })
    }

    /// `v` rotated by `-psi_start`: the vector in the start's body frame.
    #[inline]
    fn body(&self, v: [f64; 2]) -> [f64; 2] {
        [
            v[0] * self.cos0 + v[1] * self.sin0,
            v[1] * self.cos0 - v[0] * self.sin0,
        ]
    }

    /// Lower bound of a CCC word with `acos` argument `c`: its middle arc `m = 2 pi - acos(c)`
    /// plus the least outer arcs, which add up to `m - turn` modulo `2 pi` (`turn` is `delta`
    /// for RLR, `-delta` for LRL); `None` when the word does not exist.
    #[inline]
    fn ccc_bound(&self, c: f64, turn: f64) -> Option<f64> {
        let m = TAU - snap_acos(c)?;
        let outer = normalize(m - turn);
        Some(
            m + if outer < TAU - SECTOR_MARGIN {
                (outer - SECTOR_MARGIN).max(0.0)
            } else {
                0.0
            },
        )
    }

    /// A cheap lower bound on the normalised length of `word` (no `atan2`), or `None` when the
    /// word does not exist. LSL turns by `delta` in total, or by `delta + 2 pi` when its first
    /// arc surely exceeds `delta` ([`surely_beyond`]); RSR the same mirrored; LSR and RSL by
    /// at least [`mixed_turn_bound`] of the octant of their tangent direction; a CCC word as
    /// [`Query::ccc_bound`].
    #[inline]
    fn lower_bound(&self, word: DubinsWord) -> Option<f64> {
        match word {
            DubinsWord::Lsl => self.p_csc[0].map(|p| {
                // Coincident circles: the exact evaluation takes the single arc.
                let loops = p >= COINCIDENT_CIRCLES
                    && surely_beyond(self.body(self.v_ll), self.cos_delta, self.sin_delta, self.delta);
                p + self.delta + if loops { TAU } else { 0.0 }
            }),
            DubinsWord::Rsr => self.p_csc[1].map(|p| {
                let [x, y] = self.body(self.v_rr);
                let turn = mod2pi_snap(-self.delta);
                let loops =
                    p >= COINCIDENT_CIRCLES && surely_beyond([x, -y], self.cos_delta, -self.sin_delta, turn);
                p + turn + if loops { TAU } else { 0.0 }
            }),
            DubinsWord::Lsr => self.p_csc[2].map(|p| {
                let [x, y] = self.body(self.v_lr);
                p + mixed_turn_bound([x * p - 2.0 * y, y * p + 2.0 * x], self.delta)
            }),
            DubinsWord::Rsl => self.p_csc[3].map(|p| {
                let [x, y] = self.body(self.v_rl);
                let z = [x * p + 2.0 * y, -(y * p - 2.0 * x)];
                p + mixed_turn_bound(z, mod2pi_snap(-self.delta))
            }),
            DubinsWord::Rlr => self.ccc_bound(self.c_ccc[0], self.delta),
            DubinsWord::Lrl => self.ccc_bound(self.c_ccc[1], mod2pi_snap(-self.delta)),
        }
    }

    /// Normalised segment angles `(t, p, q)` of `word`, or `None` when it does not exist.
    /// These are the closed forms of Shkel and Lumelsky (2001), rewritten on the centre
    /// vectors (MODEL.md (11)-(12)).
    #[inline]
    fn angles(&self, word: DubinsWord) -> Option<[f64; 3]> {
        let delta = self.delta;
        match word {
            DubinsWord::Lsl => {
                let p = self.p_csc[0]?;
                if p < COINCIDENT_CIRCLES {
                    return Some([delta, p, 0.0]);
                }
                let [x, y] = self.body(self.v_ll);
                let t = mod2pi_snap(y.atan2(x));
                Some([t, p, mod2pi_snap(delta - t)])
            }
            DubinsWord::Rsr => {
                let p = self.p_csc[1]?;
                if p < COINCIDENT_CIRCLES {
                    return Some([mod2pi_snap(-delta), p, 0.0]);
                }
                let [x, y] = self.body(self.v_rr);
                let t = mod2pi_snap(-y.atan2(x));
                Some([t, p, mod2pi_snap(-delta - t)])
            }
            DubinsWord::Lsr => {
                let p = self.p_csc[2]?;
                // The tangent leaves the centre line turned left by atan2(2, p): multiply by
                // (p + 2i).
                let [x, y] = self.body(self.v_lr);
                let t = mod2pi_snap((y * p + 2.0 * x).atan2(x * p - 2.0 * y));
                Some([t, p, mod2pi_snap(t - delta)])
            }
            DubinsWord::Rsl => {
                let p = self.p_csc[3]?;
                // Mirror of LSR: multiply by (p - 2i).
                let [x, y] = self.body(self.v_rl);
                let t = mod2pi_snap(-(y * p - 2.0 * x).atan2(x * p + 2.0 * y));
                Some([t, p, mod2pi_snap(delta + t)])
            }
            DubinsWord::Rlr => {
                let m = TAU - snap_acos(self.c_ccc[0])?;
                let [x, y] = self.body(self.v_rr);
                let t = mod2pi_snap(-y.atan2(x) + m / 2.0);
                Some([t, m, mod2pi_snap(m - delta - t)])
            }
            DubinsWord::Lrl => {
                let m = TAU - snap_acos(self.c_ccc[1])?;
                let [x, y] = self.body(self.v_ll);
                let t = mod2pi_snap(y.atan2(x) + m / 2.0);
                Some([t, m, mod2pi_snap(delta - t + m)])
            }
        }
    }
}

/// Margin of [`surely_beyond`], as a sine (radians): larger than [`ANGLE_SNAP_RAD`] and than
/// the rounding of the products (a few ulps), so that a direction it calls beyond really is,
/// even after the exact computation snaps its angles.
const SECTOR_MARGIN: f64 = 1e-8;

/// Whether the direction of `w`, as an angle in `[0, 2 pi)`, is surely greater than the angle
/// `turn` in `[0, 2 pi)` whose cosine and sine are `cos_turn`, `sin_turn` (by more than
/// [`SECTOR_MARGIN`]), decided with two cross products instead of an `atan2`. Then the first
/// arc of LSL (of RSR, mirrored) exceeds the total turn, and the word makes a full loop more.
#[inline]
fn surely_beyond(w: [f64; 2], cos_turn: f64, sin_turn: f64, turn: f64) -> bool {
    let m = SECTOR_MARGIN * (w[0].abs() + w[1].abs());
    // sin of (turn - angle of w), times |w|: negative when w lies beyond `turn` (within pi).
    let cross = w[0] * sin_turn - w[1] * cos_turn;
    let below_axis = w[1] < -m;
    let past_turn = cross < -m;
    if turn <= PI {
        below_axis || past_turn
    } else {
        below_axis && past_turn
    }
}

/// Least total turn `t + q` of an LSR word with `q = wrap(t - turn)`, `t` the direction of
/// `z` in `[0, 2 pi)` (RSL: the same with `z` mirrored and `turn = wrap(-delta)`), knowing only
/// the octant of `z` (sign and magnitude comparisons, no `atan2`). On `t >= turn` the total is
/// `2 t - turn`, below it `2 t - turn + 2 pi`; the bound is the least of these over the octant.
/// Directions within [`SECTOR_MARGIN`] below `2 pi`, which the exact evaluation may snap to 0,
/// and turns within it above the octant, whose `q` may snap to 0, are bounded as if anywhere.
#[inline]
fn mixed_turn_bound(z: [f64; 2], turn: f64) -> f64 {
    use std::f64::consts::FRAC_PI_4;
    // Octant of z from its signs and which component is larger, without branches (the data
    // pick the octant at random, so branches would be mispredicted half of the time).
    let [x, y] = z;
    let (ax, ay) = (x.abs(), y.abs());
    let below = usize::from(y < 0.0);
    let left = usize::from(x < 0.0);
    let steep = usize::from(ay > ax);
    // Quadrant 0..4 counter-clockwise, then the half within it.
    let quadrant = (below << 1) | (below ^ left);
    let second_half = steep ^ (quadrant & 1);
    let octant = 2 * quadrant + second_half;
    let lo = octant as f64 * FRAC_PI_4;
    // Directions just below 2 pi may be snapped to 0 by the exact evaluation.
    let near_full_turn = y < 0.0 && x >= 0.0 && -y < SECTOR_MARGIN * (ax + ay);
    let hi = lo + FRAC_PI_4;
    let below_turn = 2.0 * lo - turn + TAU;
    let bound = if turn <= lo {
        2.0 * lo - turn
    } else if turn > hi + SECTOR_MARGIN {
        below_turn
    } else {
        turn.min(below_turn)
    };
    if near_full_turn {
        turn.min(TAU - turn)
    } else {
        bound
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

/// Chooses the shortest word of `words`, evaluating words in increasing order of their cheap
/// lower bound and stopping as soon as the next bound exceeds the best length found: words
/// that cannot win are never computed. Returns exactly what [`select_exhaustive`] returns.
#[inline]
fn select_pruned(q: &Query, words: WordSet) -> Best {
    let mut bounds = [f64::INFINITY; 6];
    for w in DubinsWord::ALL {
        if words.contains(w) {
            if let Some(lb) = q.lower_bound(w) {
                bounds[index_of(w)] = lb;
            }
        }
    }
    let mut k0 = 0;
    for k in 1..6 {
        if bounds[k] < bounds[k0] {
            k0 = k;
        }
    }
    if bounds[k0] == f64::INFINITY {
        return None;
    }
    // The word of least bound first (usually the winner), then only the words whose bound
    // does not exceed the best length found.
    let mut best: Best = None;
    let consider = |k: usize, best: &mut Best| {
        let w = DubinsWord::ALL[k];
        if let Some(seg) = q.angles(w) {
            let cost = seg[0] + seg[1] + seg[2];
            if beats(cost, w, best) {
                *best = Some((w, seg, cost));
            }
        }
    };
    consider(k0, &mut best);
    for (k, &lb) in bounds.iter().enumerate() {
        if k == k0 || lb == f64::INFINITY {
            continue;
        }
        let cutoff = best.map_or(f64::INFINITY, |(_, _, c)| c);
        if lb - LOWER_BOUND_SLACK * (1.0 + lb) <= cutoff {
            consider(k, &mut best);
        }
    }
    best
}

/// Chooses the shortest word of `words` by computing every one of them.
fn select_exhaustive(q: &Query, words: WordSet) -> Best {
    let mut best: Best = None;
    for w in words.words() {
        if let Some(seg) = q.angles(w) {
            let cost = seg[0] + seg[1] + seg[2];
            if beats(cost, w, &best) {
                best = Some((w, seg, cost));
            }
        }
    }
    best
}

/// Checks the inputs of a query and prepares it. The common case (all finite, radius > 0) is
/// decided without building any error text.
fn prepare(from: &Pose, to: &Pose, radius_m: f64, words: WordSet) -> Result<Query, CoreError> {
    let all_finite = from.x.is_finite()
        && from.y.is_finite()
        && from.heading.is_finite()
        && to.x.is_finite()
        && to.y.is_finite()
        && to.heading.is_finite();
    if !(all_finite && radius_m.is_finite() && radius_m > 0.0) {
        from.validated("from")?;
        to.validated("to")?;
        CoreError::check_positive("radius", radius_m)?;
    }
    if words.is_empty() {
        return Err(CoreError::invalid("words", "[]", "the word set is empty"));
    }
    Query::new(from, to, radius_m).ok_or_else(|| {
        CoreError::invalid(
            "radius",
            radius_m,
            format!(
                "is too small for the distance {} m: the distance in radii overflows",
                from.distance_to(to)
            ),
        )
    })
}

/// Turns a selection into a path, or the error of an empty choice.
fn build(from: Pose, to: Pose, radius_m: f64, words: WordSet, best: Best) -> Result<DubinsPath, CoreError> {
    let (word, seg, _) = best.ok_or_else(|| {
        CoreError::Infeasible(format!(
            "no word of the set {:?} joins {from:?} to {to:?}",
            words.words().collect::<Vec<_>>()
        ))
    })?;
    Ok(DubinsPath {
        start: from,
        radius_m,
        word,
        segment_lengths_m: [seg[0] * radius_m, seg[1] * radius_m, seg[2] * radius_m],
    })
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

    /// A small seeded generator for the bound tests (core has no rand dependency).
    fn unit_stream(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn mixed_turn_bound_never_exceeds_the_exact_turn() {
        let mut r = unit_stream(11);
        for k in 0..200_000 {
            // Include directions exactly on octant boundaries and turns equal to them.
            let dir = if k % 4 == 0 {
                (k % 32) as f64 * PI / 4.0
            } else {
                r() * TAU
            };
            let turn = if k % 3 == 0 { normalize(dir) } else { r() * TAU };
            let z = [dir.cos() * (1.0 + 10.0 * r()), dir.sin()];
            let t = mod2pi_snap(z[1].atan2(z[0]));
            let exact = t + mod2pi_snap(t - turn);
            let bound = mixed_turn_bound(z, turn);
            assert!(bound <= exact + 1e-12, "z {z:?} turn {turn}: {bound} > {exact}");
        }
    }

    #[test]
    fn surely_beyond_only_when_the_angle_is_beyond() {
        let mut r = unit_stream(12);
        let mut claimed = 0;
        for _ in 0..200_000 {
            let angle = r() * TAU;
            let turn = if r() < 0.2 { angle } else { r() * TAU };
            let w = [angle.cos() * 3.0, angle.sin() * 3.0];
            if surely_beyond(w, turn.cos(), turn.sin(), turn) {
                claimed += 1;
                let t = mod2pi_snap(w[1].atan2(w[0]));
                assert!(t > turn, "angle {t} claimed beyond {turn}");
            }
        }
        assert!(
            claimed > 50_000,
            "{claimed}: the test would not see a wrong claim"
        );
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
