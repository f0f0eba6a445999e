//! Dubins shortest paths: curves of bounded curvature between two poses (Dubins 1957), with
//! all six words (LSL, RSR, LSR, RSL, RLR, LRL) or a restricted set such as the paper's four
//! CSC words. MODEL.md (10)-(12).
//!
//! The computation works in coordinates normalised by the radius, with the start at the origin
//! and the goal on the +x axis (Shkel and Lumelsky 2001): `d = D / rho`,
//! `alpha = psi_start - theta`, `beta = psi_goal - theta`, `theta` the bearing to the goal.

use crate::angle::normalize;
use crate::error::CoreError;
use crate::path::{Path, Segment};
use crate::pose::Pose;
use crate::steering::Steering;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::fmt;

/// A normalised segment angle within this of `2 pi` is taken as `0`: such values arise from
/// rounding of angles that are mathematically zero (goal straight ahead, goal on the start
/// circle), and taking them as `2 pi` would add a needless full loop. 1e-9 rad is far above the
/// rounding of `atan2`/`rem_euclid` (about 1e-15) and far below any angle a real turn needs.
pub const ANGLE_SNAP_RAD: f64 = 1e-9;

/// A squared tangent length `p^2` in `[-P2_SNAP, 0)` (normalised units) is taken as `0`: the
/// tangent exists and has zero length (the two circles touch), and a strict `p^2 >= 0` test would
/// reject it because of rounding. 1e-10 is well above the rounding of the terms (each O(d^2))
/// for normalised distances up to about 1e3.
pub const P2_SNAP: f64 = 1e-10;

/// The argument of `acos` for CCC words may exceed 1 by rounding when the circles touch; within
/// this margin it is clamped to 1 instead of rejecting the word.
pub const ACOS_SNAP: f64 = 1e-10;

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
fn mod2pi_snap(a: f64) -> f64 {
    let r = normalize(a);
    if TAU - r < ANGLE_SNAP_RAD {
        0.0
    } else {
        r
    }
}

/// Normalised segment angles `(t, p, q)` of `word` in the canonical frame, or `None` when the
/// word does not exist for this geometry.
fn word_angles(word: DubinsWord, d: f64, a: f64, b: f64) -> Option<[f64; 3]> {
    let (sa, ca, sb, cb) = (a.sin(), a.cos(), b.sin(), b.cos());
    let cab = (a - b).cos();
    match word {
        DubinsWord::Lsl => {
            let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
            let p = snap_sqrt(p2)?;
            let tmp = (cb - ca).atan2(d + sa - sb);
            Some([mod2pi_snap(tmp - a), p, mod2pi_snap(b - tmp)])
        }
        DubinsWord::Rsr => {
            let p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
            let p = snap_sqrt(p2)?;
            let tmp = (ca - cb).atan2(d - sa + sb);
            Some([mod2pi_snap(a - tmp), p, mod2pi_snap(tmp - b)])
        }
        DubinsWord::Lsr => {
            let p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
            let p = snap_sqrt(p2)?;
            let tmp = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
            Some([mod2pi_snap(tmp - a), p, mod2pi_snap(tmp - b)])
        }
        DubinsWord::Rsl => {
            let p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
            let p = snap_sqrt(p2)?;
            let tmp = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
            Some([mod2pi_snap(a - tmp), p, mod2pi_snap(b - tmp)])
        }
        DubinsWord::Rlr => {
            let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
            let p = mod2pi_snap(TAU - snap_acos(c)?);
            let t = mod2pi_snap(a - (ca - cb).atan2(d - sa + sb) + p / 2.0);
            Some([t, p, mod2pi_snap(a - b - t + p)])
        }
        DubinsWord::Lrl => {
            let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
            let p = mod2pi_snap(TAU - snap_acos(c)?);
            let t = mod2pi_snap(-a - (ca - cb).atan2(d + sa - sb) + p / 2.0);
            Some([t, p, mod2pi_snap(b - a - t + p)])
        }
    }
}

fn snap_sqrt(p2: f64) -> Option<f64> {
    if p2 >= 0.0 {
        Some(p2.sqrt())
    } else if p2 >= -P2_SNAP {
        Some(0.0)
    } else {
        None
    }
}

fn snap_acos(c: f64) -> Option<f64> {
    if c.abs() <= 1.0 {
        Some(c.acos())
    } else if c.abs() <= 1.0 + ACOS_SNAP {
        Some(c.clamp(-1.0, 1.0).acos())
    } else {
        None
    }
}

/// Checks the inputs of a query.
fn check_query(from: &Pose, to: &Pose, radius_m: f64) -> Result<(), CoreError> {
    from.validated("from")?;
    to.validated("to")?;
    CoreError::check_positive("radius", radius_m)?;
    Ok(())
}

/// The shortest Dubins path from `from` to `to` with turning radius `radius_m`, over all six
/// words.
///
/// # Errors
/// [`CoreError::NotFinite`] for a non-finite pose or radius, [`CoreError::InvalidParameter`]
/// for a radius `<= 0`.
pub fn shortest(from: Pose, to: Pose, radius_m: f64) -> Result<DubinsPath, CoreError> {
    shortest_in(from, to, radius_m, WordSet::ALL)
}

/// The shortest Dubins path among the words of `words`.
///
/// # Errors
/// As [`shortest`], plus [`CoreError::InvalidParameter`] for an empty word set and
/// [`CoreError::Infeasible`] when no word of the set joins the poses (possible only for sets
/// without all four CSC words).
pub fn shortest_in(from: Pose, to: Pose, radius_m: f64, words: WordSet) -> Result<DubinsPath, CoreError> {
    check_query(&from, &to, radius_m)?;
    if words.is_empty() {
        return Err(CoreError::invalid("words", "[]", "the word set is empty"));
    }
    let dx = to.x - from.x;
    let dy = to.y - from.y;
    let d = dx.hypot(dy) / radius_m;
    let theta = if d > 0.0 { dy.atan2(dx) } else { 0.0 };
    let a = normalize(from.heading - theta);
    let b = normalize(to.heading - theta);
    let mut best: Option<(DubinsWord, [f64; 3], f64)> = None;
    for w in words.words() {
        if let Some(seg) = word_angles(w, d, a, b) {
            let cost = seg[0] + seg[1] + seg[2];
            if best.is_none_or(|(_, _, c)| cost < c) {
                best = Some((w, seg, cost));
            }
        }
    }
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
    match shortest_in(from, to, radius_m, WordSet::from_words(&[word])) {
        Ok(p) => Ok(Some(p)),
        Err(CoreError::Infeasible(_)) => Ok(None),
        Err(e) => Err(e),
    }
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

    #[test]
    fn bad_inputs_are_errors() {
        let a = Pose::new(0.0, 0.0, 0.0);
        assert!(shortest(a, a, 0.0).is_err());
        assert!(shortest(a, a, -1.0).is_err());
        assert!(shortest(a, a, f64::NAN).is_err());
        assert!(shortest(Pose::new(f64::NAN, 0.0, 0.0), a, 1.0).is_err());
    }
}
