//! The steering trait: a family of paths that joins two poses under a turning-radius limit.
//!
//! Dubins ([`crate::dubins::Dubins`]) and CC-Steer ([`crate::cc_steer::CcSteer`]) implement it.
//! The planner reaches them through [`crate::path_family::PathFamily`], whose paths are
//! [`crate::plan::PlannedPath`]s: the one path type of the objective, the separation, the
//! arrival windows, the speed profiles, the plan and its check.

use crate::error::CoreError;
use crate::path::Path;
use crate::pose::Pose;

/// A path family that joins two poses with a given turning radius.
pub trait Steering: Send + Sync {
    /// The path type this family produces.
    type Path: Path + Clone + Send + Sync + std::fmt::Debug;

    /// The shortest path of this family from `from` to `to` with turning radius `radius_m`.
    ///
    /// # Errors
    /// [`CoreError`] when a pose is not finite or the radius is not finite and positive.
    fn steer(&self, from: Pose, to: Pose, radius_m: f64) -> Result<Self::Path, CoreError>;

    /// Length of [`Steering::steer`]'s path, metres. Implementations may compute it without
    /// building the path.
    ///
    /// # Errors
    /// As [`Steering::steer`].
    fn shortest_length(&self, from: Pose, to: Pose, radius_m: f64) -> Result<f64, CoreError> {
        self.steer(from, to, radius_m).map(|p| p.length())
    }
}
