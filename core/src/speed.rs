//! Speed along a path: the speed envelope, the speed profiles and the Clarabel QP that keeps each vehicle smooth and on time.

pub mod profile_plan;
pub mod speed_envelope;
pub mod speed_profile;
pub mod speed_qp;
