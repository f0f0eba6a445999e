//! Planar geometry and path families: poses and angles, the path and steering seam, the Dubins family, continuous-curvature paths and their Fresnel integrals, Dubins paths elongated to an exact length, and the air-relative frame of a steady wind.

pub mod angle;
pub mod cc_steer;
pub mod dubins;
pub mod dubins_existence;
pub mod elongation;
pub mod fresnel;
pub mod math;
pub mod path;
pub mod pose;
pub mod steering;
pub(crate) mod trig;
pub mod wind;
