//! Type aliases for the linear algebra used across reform, in one place (after parry's `math`).

/// Scalar type of every length, angle, time and speed.
pub type Real = f64;
/// A point in the local planar frame (x east, y north), metres.
pub type Point2 = nalgebra::Point2<Real>;
/// A vector in the local planar frame, metres (or m/s for velocities).
pub type Vector2 = nalgebra::Vector2<Real>;

/// Standard gravity, m/s^2, used by docs/model.md (2) `R_min = v^2 / (g tan phi_max)`.
pub const GRAVITY_MPS2: Real = 9.806_65;
