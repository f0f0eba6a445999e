//! Angle helpers: normalisation to `[0, 2 pi)` and signed differences in `(-pi, pi]`.

use std::f64::consts::{PI, TAU};

/// Normalises an angle in radians to `[0, 2 pi)`.
///
/// A value that would round to `2 pi` (a tiny negative input) is returned as `0`, so the
/// result is always strictly below `2 pi`.
///
/// Angles within one turn of the range (the common case: differences of normalised angles) are
/// wrapped by one exact addition or subtraction instead of a (slow) `fmod`; the result is the
/// same, bit for bit, as `rem_euclid` (for `a` in `[2 pi, 4 pi)`, `a - 2 pi` is exact by
/// Sterbenz's lemma, and `fmod` is exact for `a` in `[-2 pi, 0)`).
#[inline]
pub fn normalize(angle_rad: f64) -> f64 {
    let r = if (0.0..TAU).contains(&angle_rad) {
        return angle_rad;
    } else if (-TAU..0.0).contains(&angle_rad) {
        angle_rad + TAU
    } else if (TAU..2.0 * TAU).contains(&angle_rad) {
        angle_rad - TAU
    } else {
        angle_rad.rem_euclid(TAU)
    };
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
    fn normalize_fast_path_matches_rem_euclid() {
        let mut a = -3.0 * TAU;
        while a < 3.0 * TAU {
            let slow = {
                let r = a.rem_euclid(TAU);
                if r >= TAU {
                    0.0
                } else {
                    r
                }
            };
            assert_eq!(normalize(a).to_bits(), slow.to_bits(), "{a}");
            a += 0.0123456789;
        }
        for a in [-TAU, -1e-300, -0.0, TAU, 2.0 * TAU, f64::MIN_POSITIVE] {
            assert!((0.0..TAU).contains(&normalize(a)), "{a}");
        }
    }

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
