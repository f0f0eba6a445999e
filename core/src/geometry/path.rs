//! The path-primitive trait that every planar path family implements (Dubins, elongated Dubins,
//! continuous-curvature), and the curvature-parameterised segment they are made of.

use crate::pose::Pose;
use serde::{Deserialize, Serialize};

/// One piece of a planar path whose curvature varies linearly with arc length from
/// `curvature_start` to `curvature_end` (1/m, positive = left turn). A straight has both zero,
/// a circular arc has both `±1/radius`, a clothoid has them different.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Pose at the start of the segment.
    pub start: Pose,
    /// Arc length of the segment, metres.
    pub length_m: f64,
    /// Signed curvature at the start, 1/m (positive counter-clockwise).
    pub curvature_start: f64,
    /// Signed curvature at the end, 1/m.
    pub curvature_end: f64,
}

/// What a segment is, read off its curvature.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SegmentKind {
    /// Counter-clockwise arc of constant radius.
    Left,
    /// Clockwise arc of constant radius.
    Right,
    /// Straight line.
    Straight,
    /// Curvature that changes along the segment (clothoid).
    Transition,
}

impl Segment {
    /// The kind of the segment.
    pub fn kind(&self) -> SegmentKind {
        if self.curvature_start != self.curvature_end {
            SegmentKind::Transition
        } else if self.curvature_start > 0.0 {
            SegmentKind::Left
        } else if self.curvature_start < 0.0 {
            SegmentKind::Right
        } else {
            SegmentKind::Straight
        }
    }

    /// Turning radius of a constant-curvature arc, metres; `None` for straights and transitions.
    pub fn radius_m(&self) -> Option<f64> {
        match self.kind() {
            SegmentKind::Left | SegmentKind::Right => Some(1.0 / self.curvature_start.abs()),
            _ => None,
        }
    }
}

/// A planar path parameterised by arc length `s` in `[0, length]`.
pub trait Path {
    /// Total arc length, metres.
    fn length(&self) -> f64;

    /// Pose at arc length `s` (clamped to `[0, length]`).
    fn pose_at(&self, s: f64) -> Pose;

    /// Signed curvature at arc length `s`, 1/m (positive = left).
    fn curvature_at(&self, s: f64) -> f64;

    /// The segments, in order.
    fn segments(&self) -> Vec<Segment>;

    /// Poses every `step` metres from the start, always including the end pose. A step that is
    /// not finite and positive yields just the start and end poses.
    fn sample(&self, step: f64) -> Vec<Pose> {
        let len = self.length();
        let mut out = Vec::new();
        if step.is_finite() && step > 0.0 && len > 0.0 {
            let n = (len / step).ceil() as usize;
            for k in 0..n {
                out.push(self.pose_at(k as f64 * step));
            }
        } else {
            out.push(self.pose_at(0.0));
        }
        out.push(self.pose_at(len));
        out
    }
}
