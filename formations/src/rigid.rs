//! The slot machinery shared by every rigid formation: a shape gives its slot offsets in the
//! formation frame, a [`Placement`] puts them in the world by `(x, y, heading)`. Each built-in
//! rigid formation (triangle, line, column, echelon, chevron, diamond, grid, arbitrary) is a
//! thin [`RigidShape`] whose `Formation` impl delegates to [`validate`], [`variables`] and
//! [`slots`] here.

use crate::placement::Placement;
use crate::slot_offset::SlotOffset;
use reform_core::formation::PlacementVariable;
use reform_core::{CoreError, Pose};

/// Two slots closer than this, metres, are the same point: a degenerate formation. No real
/// spacing is below a centimetre, while offsets computed with sines and cosines of metre-scale
/// spacings differ from their exact values by about 1e-13 m, so the threshold separates the two
/// cases by many orders of magnitude.
pub const COINCIDENT_SLOTS_M: f64 = 1e-6;

/// Field path prefix of a formation's placement table in a scenario file.
pub const PLACEMENT_FIELD: &str = "formation.placement";

/// A rigid set of slots in the formation frame.
pub trait RigidShape {
    /// Checks the shape's own parameters (spacings, angles, counts).
    ///
    /// # Errors
    /// [`CoreError`] naming the field (`formation.spacing_m`, ...) and its value.
    fn validate_shape(&self) -> Result<(), CoreError>;

    /// The most vehicles the shape holds; `None` when it grows with `n`.
    fn capacity(&self) -> Option<usize> {
        None
    }

    /// The offsets of the first `n` slots (`n` within [`RigidShape::capacity`]).
    fn offsets(&self, n: usize) -> Vec<SlotOffset>;

    /// Where the shape may be put.
    fn placement(&self) -> &Placement;
}

/// Returns `Err` unless `value` is finite, strictly positive and at most
/// [`reform_core::limits::MAX_LENGTH_M`]: a spacing or a length.
///
/// # Errors
/// As [`reform_core::limits::check_length`], with the field under `formation.`.
pub fn check_spacing(name: &str, value: f64) -> Result<(), CoreError> {
    reform_core::limits::check_length(format!("formation.{name}"), value).map(|_| ())
}

fn check_count<S: RigidShape + ?Sized>(shape: &S, n: usize) -> Result<(), CoreError> {
    if n == 0 {
        return Err(CoreError::invalid(
            "vehicles",
            0,
            "a formation needs at least one vehicle",
        ));
    }
    match shape.capacity() {
        Some(c) if n > c => Err(CoreError::invalid(
            "vehicles",
            n,
            format!("are more than the {c} slots of the formation"),
        )),
        _ => Ok(()),
    }
}

/// `Formation::validate` of a rigid shape: its parameters, its placement, that it holds `n`
/// vehicles and that no two of its `n` slots coincide.
///
/// # Errors
/// [`CoreError`] naming the first bad field and its value.
pub fn validate<S: RigidShape + ?Sized>(shape: &S, n: usize) -> Result<(), CoreError> {
    shape.validate_shape()?;
    shape.placement().validate(PLACEMENT_FIELD)?;
    check_count(shape, n)?;
    let offsets = shape.offsets(n);
    for (i, a) in offsets.iter().enumerate() {
        for (j, b) in offsets.iter().enumerate().skip(i + 1) {
            if (a.dx_m - b.dx_m).hypot(a.dy_m - b.dy_m) < COINCIDENT_SLOTS_M {
                return Err(CoreError::invalid(
                    format!("formation.slots[{j}]"),
                    format!("({}, {})", b.dx_m, b.dy_m),
                    format!("coincides with slot {i}"),
                ));
            }
        }
    }
    Ok(())
}

/// `Formation::variables` of a rigid shape: `x`, `y`, `heading` of its placement.
pub fn variables<S: RigidShape + ?Sized>(shape: &S) -> Vec<PlacementVariable> {
    shape.placement().variables()
}

/// `Formation::slots` of a rigid shape: its first `n` offsets placed at `[x_m, y_m,
/// heading_rad]`.
///
/// # Errors
/// [`CoreError`] when `placement` does not have three entries or the shape cannot hold `n`.
pub fn slots<S: RigidShape + ?Sized>(shape: &S, placement: &[f64], n: usize) -> Result<Vec<Pose>, CoreError> {
    check_count(shape, n)?;
    Placement::place(&shape.offsets(n), placement)
}

/// Implements `Formation` for a [`RigidShape`] by delegating to this module, registered with
/// typetag under `$name`. For shapes outside this crate, write the three delegating lines by
/// hand (typetag needs the attribute in the crate that registers the type).
macro_rules! rigid_formation {
    ($ty:ty, $name:literal) => {
        #[typetag::serde(name = $name)]
        impl reform_core::formation::Formation for $ty {
            fn validate(&self, n: usize) -> Result<(), reform_core::CoreError> {
                $crate::rigid::validate(self, n)
            }
            fn variables(&self) -> Vec<reform_core::formation::PlacementVariable> {
                $crate::rigid::variables(self)
            }
            fn slots(
                &self,
                placement: &[f64],
                n: usize,
            ) -> Result<Vec<reform_core::Pose>, reform_core::CoreError> {
                $crate::rigid::slots(self, placement, n)
            }
        }
    };
}
pub(crate) use rigid_formation;
