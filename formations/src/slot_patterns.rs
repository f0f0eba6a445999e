//! The few slot patterns from which the rigid formations are built, as offsets in the
//! formation frame (x forward, y left; see [`crate::slot_offset`]). Slot 0 is the reference
//! point `(0, 0)` in every pattern.

use crate::slot_offset::SlotOffset;

/// A wedge: slot 0 leads; slot `k >= 1` is in rank `r = (k + 1) / 2` behind it, on the left
/// for odd `k` and on the right for even `k`, at `(-r along_m, +-r lateral_m)`.
pub fn wedge(n: usize, along_m: f64, lateral_m: f64) -> Vec<SlotOffset> {
    (0..n)
        .map(|k| {
            let rank = k.div_ceil(2) as f64;
            let side = if k % 2 == 1 { 1.0 } else { -1.0 };
            SlotOffset::new(-rank * along_m, side * rank * lateral_m)
        })
        .collect()
}

/// A diagonal: slot `k` at `(-k along_m, k lateral_m)` (lateral_m > 0 steps to the left).
pub fn diagonal(n: usize, along_m: f64, lateral_m: f64) -> Vec<SlotOffset> {
    (0..n)
        .map(|k| SlotOffset::new(-(k as f64) * along_m, k as f64 * lateral_m))
        .collect()
}

/// A grid of `columns` slots per rank: slot `k` in rank `k / columns` and column
/// `k % columns`, at `(-rank along_m, -column lateral_m)` (ranks go back, columns go right).
/// One column is a file in trail; one rank is a line abreast.
pub fn grid(n: usize, columns: usize, along_m: f64, lateral_m: f64) -> Vec<SlotOffset> {
    let columns = columns.max(1);
    (0..n)
        .map(|k| {
            let (rank, column) = ((k / columns) as f64, (k % columns) as f64);
            SlotOffset::new(-rank * along_m, -column * lateral_m)
        })
        .collect()
}
