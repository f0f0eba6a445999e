//! Angle helpers: normalisation to `[0, 2 pi)` and signed differences in `(-pi, pi]`.

use std::f64::consts::{PI, TAU};

/// Normalises an angle in radians to `[0, 2 pi)`.
///
/// A value that would round to `2 pi` (a tiny negative input) is returned as `0`, so the
/// result is always strictly below `2 pi`.
pub fn normalize(angle_rad: f64) -> f64 {
    let r = angle_rad.rem_euclid(TAU);
    if r >= TAU {
        0.0
    } else {
        r
    }
}

/// Signed difference `to - from` wrapped to `(-pi, pi]`, in radians.
pub fn signed_difference(from_rad: f64, to_rad: f64) -> f64 {
    let d = normalize(to_rad - from_rad);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

/// Converts degrees to radians.
pub fn deg_to_rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// Converts radians to degrees.
pub fn rad_to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_stays_in_range() {
        assert_eq!(normalize(0.0), 0.0);
        assert_eq!(normalize(TAU), 0.0);
        assert!((normalize(-PI / 2.0) - 1.5 * PI).abs() < 1e-15);
        // -1e-18 rem_euclid TAU rounds to TAU in floating point.
        let r = normalize(-1e-18);
        assert!((0.0..TAU).contains(&r));
    }

    #[test]
    fn signed_difference_wraps() {
        assert!((signed_difference(0.1, TAU - 0.1) + 0.2).abs() < 1e-12);
        assert!((signed_difference(TAU - 0.1, 0.1) - 0.2).abs() < 1e-12);
        assert!((signed_difference(0.0, PI) - PI).abs() < 1e-15);
    }
}
