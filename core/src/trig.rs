//! Branch-free trigonometric kernels for the Dubins hot path ([`crate::dubins`]): the sines
//! and cosines of two angles at once ([`sin_cos_pair`]) and `atan2`.
//!
//! A Dubins query needs the sine and cosine of two headings and the arctangents of four
//! tangent directions. The platform's functions (and the `libm` crate's) branch on the
//! quadrant of a heading and the octant of a direction, which random queries pick at random,
//! so those branches are mispredicted about half of the time; in a query of about 100 ns
//! each misprediction costs several percent. These kernels are fdlibm's polynomials (Sun
//! Microsystems 1993: k_sin.c, k_cos.c, s_atan.c, as in musl and the `libm` crate) with the
//! branches replaced by arithmetic and table lookups:
//!
//! - [`sin_cos_pair`]: argument reduction by `pi / 2` in two parts (Cody and Waite), exact for
//!   `|x| <= 64` (the product of the quadrant and the 33-bit first part is exact, the
//!   subtraction exact by Sterbenz's lemma, the tail carries the rounding of the second
//!   part), then `__kernel_sin` and `__kernel_cos` on `[-pi/4, pi/4]`; larger arguments go to
//!   `libm::sincos`. Within 2^-52 absolute of the platform's values ([`tests`]).
//! - [`atan2`]: the ratio of the smaller to the larger coordinate, reduced once more around
//!   `tan(pi/8)` by `(a - b) / (a + b)` (one division in all, landing inside the polynomial's
//!   `|x| < 7/16`), then `pi/2 - a`, `pi - a` (each constant with its low part) and the sign
//!   of `y`. Within 1.5 ulp of the platform's (measured 1.0). [`atan2_x4`] runs four of them
//!   lane by lane, so that the compiler puts two lanes in each vector register.
//!
//! With them, and with the four two-arc words computed side by side, a query came down from
//! 148 ns (glibc's `atan2`, `libm::sincos`, words evaluated one by one behind bounds) to
//! 114 ns on the development machine (`docs/dubins.md` has the steps).
//!
//! No fused multiply-add and no libm call in the range the queries use, so the bits are the
//! same on every platform.

use std::f64::consts::{FRAC_PI_2, PI};

/// `if condition { a } else { b }` for conditions that the data decide at random (the sign of
/// an angle, the side of a tangent), written for the compiler to make a blend, not a branch: a
/// mispredicted branch costs more than computing both sides. Shared with [`crate::dubins`].
#[inline(always)]
pub(crate) fn select(condition: bool, a: f64, b: f64) -> f64 {
    if condition {
        a
    } else {
        b
    }
}

/// fdlibm's `atan` coefficients `aT[0..=10]` (s_atan.c): `atan(x) = x - x (s1 + s2)` for
/// `|x| < 7/16`, `s1` and `s2` the even and odd parts of the polynomial in `x^4`.
const ATAN_COEFFS: [f64; 11] = [
    0.3333333333333293,
    -0.19999999999876483,
    0.14285714272503466,
    -0.11111110405462356,
    0.09090887133436507,
    -0.0769187620504483,
    0.06661073137387531,
    -0.058335701337905735,
    0.049768779946159324,
    -0.036531572744216916,
    0.016285820115365782,
];
/// `atan(1) = pi/4`, high and low parts (fdlibm's `atanhi[1]`, `atanlo[1]`).
const ATAN_ONE_HI: f64 = std::f64::consts::FRAC_PI_4;
const ATAN_ONE_LO: f64 = 3.061616997868383e-17;
/// Above this ratio the argument is reduced by `(a - b) / (a + b)`, which maps
/// `[tan(pi/8), 1]` onto `[-tan(pi/8), 0]`, inside the polynomial's `|x| < 7/16`.
const TAN_PI_8: f64 = 0.41421356237309503;
/// Low parts of `pi/2` and `pi` (the rounding of the `f64` constants).
const FRAC_PI_2_LO: f64 = 6.123233995736766e-17;
const PI_LO: f64 = 1.2246467991473532e-16;

/// `atan2(y, x)` in `[-pi, pi]` for finite `y` and `x`, without branches, within about one
/// ulp of the correctly rounded value; signed zeros as IEEE 754 (`atan2(0, 0) = 0`,
/// `atan2(0, -0) = pi`).
#[inline(always)]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let small = select(steep, ax, ay);
    let large = select(steep, ay, ax);
    let reduce = small > TAN_PI_8 * large;
    let ratio = select(reduce, small - large, small) / select(reduce, small + large, large);
    let ratio = select(large == 0.0, 0.0, ratio);
    let z = ratio * ratio;
    let w = z * z;
    let c = &ATAN_COEFFS;
    let s1 = z * (c[0] + w * (c[2] + w * (c[4] + w * (c[6] + w * (c[8] + w * c[10])))));
    let s2 = w * (c[1] + w * (c[3] + w * (c[5] + w * (c[7] + w * c[9]))));
    // atan(small / large), in [0, pi/4].
    let a =
        select(reduce, ATAN_ONE_HI, 0.0) - ((ratio * (s1 + s2) - select(reduce, ATAN_ONE_LO, 0.0)) - ratio);
    let a = select(steep, FRAC_PI_2 - (a - FRAC_PI_2_LO), a);
    let a = select(x.is_sign_negative(), PI - (a - PI_LO), a);
    a.copysign(y)
}

/// [`atan2`] of four directions at once, lane by lane (the same operations, so the same
/// bits), written so that the compiler can put two lanes in each vector register.
#[inline(always)]
pub(crate) fn atan2_x4(y: [f64; 4], x: [f64; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for lane in 0..4 {
        out[lane] = atan2(y[lane], x[lane]);
    }
    out
}

/// fdlibm's `__kernel_sin` coefficients (k_sin.c).
const SIN_COEFFS: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];
/// fdlibm's `__kernel_cos` coefficients (k_cos.c).
const COS_COEFFS: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];
/// `2 / pi`.
const INV_FRAC_PI_2: f64 = std::f64::consts::FRAC_2_PI;
/// The first 33 bits of `pi/2` (so that its product with a quadrant below 2^20 is exact)
/// and the next 53 bits (fdlibm's `pio2_1`, `pio2_1t`).
const FRAC_PI_2_HI33: f64 = 1.5707963267341256;
const FRAC_PI_2_TAIL: f64 = 6.077100506506192e-11;
/// Largest argument of the fast path: the reduction is exact up to here with room to spare,
/// and headings (normalised to `[0, 2 pi)`) and their differences are far below.
const FAST_RANGE: f64 = 64.0;
/// `1.5 * 2^52`: adding it to a number of magnitude below 2^51 rounds it to an integer (ties
/// to even, as `round_ties_even`, which is a libm call on baseline x86-64), held in the low
/// bits of the sum.
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;
/// Signs of `(sin, cos)` per quadrant, applied after swapping sine and cosine in odd ones.
const QUADRANT_SIGNS: [[f64; 2]; 4] = [[1.0, 1.0], [1.0, -1.0], [-1.0, -1.0], [-1.0, 1.0]];

/// `(sin x, cos x)` of two angles at once (the start heading and the heading change of a
/// query), each within 2^-52 absolute of the true value; arguments beyond 64 rad in absolute
/// value (or non-finite) go to `libm::sincos`.
#[inline(always)]
pub(crate) fn sin_cos_pair(x: [f64; 2]) -> [(f64, f64); 2] {
    if !(x[0].abs() <= FAST_RANGE && x[1].abs() <= FAST_RANGE) {
        return [libm::sincos(x[0]), libm::sincos(x[1])];
    }
    let shifted = [
        x[0] * INV_FRAC_PI_2 + ROUNDING_SHIFT,
        x[1] * INV_FRAC_PI_2 + ROUNDING_SHIFT,
    ];
    let quadrant = [shifted[0] - ROUNDING_SHIFT, shifted[1] - ROUNDING_SHIFT];
    let r = [
        x[0] - quadrant[0] * FRAC_PI_2_HI33,
        x[1] - quadrant[1] * FRAC_PI_2_HI33,
    ];
    let w = [quadrant[0] * FRAC_PI_2_TAIL, quadrant[1] * FRAC_PI_2_TAIL];
    // The reduced argument as head + tail.
    let head = [r[0] - w[0], r[1] - w[1]];
    let tail = [(r[0] - head[0]) - w[0], (r[1] - head[1]) - w[1]];
    let mut out = [(0.0, 0.0); 2];
    for lane in 0..2 {
        let (h, t) = (head[lane], tail[lane]);
        let z = h * h;
        let v = z * h;
        let s = &SIN_COEFFS;
        let rs = s[1] + z * (s[2] + z * (s[3] + z * (s[4] + z * s[5])));
        let sin = h - ((z * (0.5 * t - v * rs) - t) - v * s[0]);
        let c = &COS_COEFFS;
        let z2 = z * z;
        let rc = z * (c[0] + z * (c[1] + z * c[2])) + z2 * z2 * (c[3] + z * (c[4] + z * c[5]));
        let half_z = 0.5 * z;
        let one_minus = 1.0 - half_z;
        let cos = one_minus + (((1.0 - one_minus) - half_z) + (z * rc - h * t));
        // The quadrant modulo 4, from the low bits of the shifted sum.
        let n = (shifted[lane].to_bits() & 3) as usize;
        let sin_cos = [sin, cos];
        let signs = QUADRANT_SIGNS[n];
        out[lane] = (signs[0] * sin_cos[n & 1], signs[1] * sin_cos[(n & 1) ^ 1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn sin_cos_pair_is_within_two_ulps_of_one_absolute() {
        use std::f64::consts::{FRAC_PI_4, TAU};
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut r = || rng.random::<f64>();
        let mut angles: Vec<f64> = (0..400_000)
            .map(|k| match k % 4 {
                0 => r() * TAU,
                1 => (r() - 0.5) * 2.0 * FAST_RANGE,
                // Near multiples of pi/4, where the quadrant and the reduction change.
                2 => (r() * 80.0).round() * FRAC_PI_4 + (r() - 0.5) * 1e-9,
                _ => (r() - 0.5) * 1e6,
            })
            .collect();
        angles.extend([
            0.0, -0.0, 1e-300, PI, -PI, FRAC_PI_2, TAU, 64.0, -64.0, 64.000001, 1e300,
        ]);
        for pair in angles.chunks_exact(2) {
            let got = sin_cos_pair([pair[0], pair[1]]);
            for lane in 0..2 {
                let (s, c) = pair[lane].sin_cos();
                // Each side within an ulp of the true value (absolute, at magnitude 1).
                let tol = 2.0 * f64::EPSILON;
                assert!(
                    (got[lane].0 - s).abs() <= tol,
                    "sin {}: {} vs {s}",
                    pair[lane],
                    got[lane].0
                );
                assert!(
                    (got[lane].1 - c).abs() <= tol,
                    "cos {}: {} vs {c}",
                    pair[lane],
                    got[lane].1
                );
            }
        }
    }

    /// Error of `got` against the platform's `want`, in ulps of `want`.
    fn ulps(got: f64, want: f64) -> f64 {
        (got - want).abs() / (want.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)
    }

    /// The bound the tests allow: fdlibm's polynomial is within one ulp, the reduction and the
    /// octant constants add at most half an ulp each.
    const ULPS: f64 = 1.5;

    #[test]
    fn within_about_an_ulp_of_the_platform() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut r = || rng.random::<f64>();
        let mut worst: f64 = 0.0;
        for k in 0..400_000 {
            let scale = [1.0, 1e-200, 1e200, 3.7][k % 4];
            let (y, x) = ((r() - 0.5) * scale, (r() - 0.5) * scale);
            worst = worst.max(ulps(atan2(y, x), y.atan2(x)));
        }
        assert!(worst <= ULPS, "worst error {worst} ulps");
    }

    #[test]
    fn axes_diagonals_signed_zeros_and_the_reduction_boundary() {
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1.0, -1.0),
            (TAN_PI_8, 1.0),
            (1.0, TAN_PI_8),
            (-TAN_PI_8, -1.0),
            (1e-300, 1.0),
            (1.0, 1e-300),
        ] {
            let (got, want) = (atan2(y, x), y.atan2(x));
            assert!(ulps(got, want) <= ULPS, "atan2({y}, {x}) = {got}, want {want}");
            assert_eq!(got.is_sign_negative(), want.is_sign_negative(), "atan2({y}, {x})");
        }
    }
}
