//! # reform-formations
//!
//! The built-in target formations of reform behind [`reform_core::formation::Formation`]
//! (Chen et al. 2018 use the circle of docs/model.md (8), (9) and a triangle): the [`Circle`], and
//! the rigid formations built on one slot machinery ([`rigid`]: slot offsets in the formation
//! frame placed by `(x, y, heading)`): [`Triangle`], [`Line`], [`Column`], [`Echelon`],
//! [`Chevron`] (V), [`Diamond`], [`Grid`] and [`Arbitrary`]. Each is registered with typetag,
//! so scenario files name them by `type`.
#![warn(missing_docs)]

pub mod arbitrary;
pub mod chevron;
pub mod circle;
pub mod column;
pub mod diamond;
pub mod echelon;
pub mod grid;
pub mod line;
pub mod placement;
pub mod rigid;
pub mod slot_offset;
pub mod slot_patterns;
pub mod triangle;

pub use arbitrary::Arbitrary;
pub use chevron::Chevron;
pub use circle::{Circle, CircleDirection};
pub use column::Column;
pub use diamond::Diamond;
pub use echelon::{Echelon, EchelonSide};
pub use grid::Grid;
pub use line::{Line, LineArrangement};
pub use placement::Placement;
pub use rigid::RigidShape;
pub use slot_offset::SlotOffset;
pub use triangle::Triangle;

/// Forces the linker to keep this crate's typetag registrations: call it (it does nothing)
/// from a binary that otherwise names no item of the crate, so that `type = "triangle"` and
/// the rest are known when a scenario is read.
pub fn link() {}
