//! Branch-free trigonometric kernels of the Dubins hot path ([`crate::dubins`]), two lanes at
//! a time ([`wide::f64x2`]: one SSE2 register on x86-64, NEON on aarch64, plain arrays
//! elsewhere): the sines and cosines of two angles ([`sin_cos_pair`]), two arctangents
//! ([`atan2_x2`]) and two arcsines on `[0, 1/2]` ([`asin_small_x2`]).
//!
//! A Dubins query needs the sine and cosine of two headings, the arctangents of four tangent
//! directions and the middle arcs of two three-arc words. The platform's functions (and the
//! `libm` crate's) branch on the quadrant of a heading, the octant of a direction or the range
//! of an argument, which random queries pick at random, so those branches are mispredicted
//! about half of the time, and each misprediction costs as much as a whole kernel computed
//! alongside another. These kernels are fdlibm's polynomials (Sun Microsystems 1993: k_sin.c,
//! k_cos.c, s_atan.c, e_asin.c, as in musl and the `libm` crate) with the branches replaced by
//! lane masks:
//!
//! - [`sin_cos_pair`]: argument reduction by `pi / 2` in two parts (Cody and Waite), exact for
//!   `|x| <= 64` (the product of the quadrant and the 33-bit first part is exact, the
//!   subtraction exact by Sterbenz's lemma, the tail carries the rounding of the second
//!   part), then `__kernel_sin` and `__kernel_cos` on `[-pi/4, pi/4]`, and the quadrant's swap
//!   and signs from the low bits of the rounded quadrant; larger arguments go to
//!   `libm::sincos`. Within 2^-52 absolute of the platform's values ([`tests`]).
//! - [`atan2_x2`]: the ratio of the smaller to the larger coordinate, reduced once more around
//!   `tan(pi/8)` by `(a - b) / (a + b)` (one division in all, landing inside the polynomial's
//!   `|x| < 7/16`), then `pi/2 - a`, `pi - a` (each constant with its low part) and the sign
//!   of `y`. Within 1.5 ulp of the platform's (measured 1.0).
//! - [`asin_small_x2`]: fdlibm's rational approximation `x + x R(x^2)` of its range
//!   `|x| <= 1/2`, within an ulp; [`crate::dubins`] reaches the rest of `[0, 1]` by
//!   `asin(s) = pi/2 - 2 asin(sqrt((1 - s) / 2))`.
//!
//! No fused multiply-add and no libm call in the range the queries use, so the bits are the
//! same on every platform. `docs/dubins.md` has the measured steps.

use std::f64::consts::{FRAC_PI_2, PI};
use wide::{f64x2, u64x2, CmpEq, CmpGt};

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

/// `atan2(y, x)` in `[-pi, pi]` of two directions, one per lane, for finite `y` and `x`,
/// without branches, within about one ulp of the correctly rounded value; signed zeros as
/// IEEE 754 (`atan2(0, 0) = 0`, `atan2(0, -0) = pi`).
#[inline(always)]
pub(crate) fn atan2_x2(y: f64x2, x: f64x2) -> f64x2 {
    let sp = f64x2::splat;
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay.cmp_gt(ax);
    let small = ax.fast_min(ay);
    let large = ay.fast_max(ax);
    let reduce = small.cmp_gt(sp(TAN_PI_8) * large);
    let ratio = reduce.blend(small - large, small) / reduce.blend(small + large, large);
    let ratio = ratio & !large.cmp_eq(f64x2::ZERO);
    let z = ratio * ratio;
    let w = z * z;
    let c = &ATAN_COEFFS;
    let s1 =
        z * (sp(c[0]) + w * (sp(c[2]) + w * (sp(c[4]) + w * (sp(c[6]) + w * (sp(c[8]) + w * sp(c[10]))))));
    let s2 = w * (sp(c[1]) + w * (sp(c[3]) + w * (sp(c[5]) + w * (sp(c[7]) + w * sp(c[9])))));
    // atan(small / large), in [0, pi/4].
    let a = (reduce & sp(ATAN_ONE_HI)) - ((ratio * (s1 + s2) - (reduce & sp(ATAN_ONE_LO))) - ratio);
    let a = steep.blend(sp(FRAC_PI_2) - (a - sp(FRAC_PI_2_LO)), a);
    let bits: u64x2 = bytemuck::cast(x);
    let x_negative: f64x2 = bytemuck::cast(u64x2::ZERO - (bits >> 63u32));
    let a = x_negative.blend(sp(PI) - (a - sp(PI_LO)), a);
    a.copysign(y)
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
/// `(sin x, cos x)` of two angles at once (the start heading and the heading change of a
/// query), as two vectors whose lane `k` belongs to `x[k]`, each within 2^-52 absolute of the
/// true value; arguments beyond 64 rad in absolute value (or non-finite) go to
/// `libm::sincos`.
#[inline(always)]
pub(crate) fn sin_cos_pair(x: [f64; 2]) -> (f64x2, f64x2) {
    if !(x[0].abs() <= FAST_RANGE && x[1].abs() <= FAST_RANGE) {
        let [(s0, c0), (s1, c1)] = [libm::sincos(x[0]), libm::sincos(x[1])];
        return (f64x2::new([s0, s1]), f64x2::new([c0, c1]));
    }
    let xv = f64x2::new(x);
    let shift = f64x2::splat(ROUNDING_SHIFT);
    let shifted = xv * f64x2::splat(INV_FRAC_PI_2) + shift;
    let quadrant = shifted - shift;
    let r = xv - quadrant * f64x2::splat(FRAC_PI_2_HI33);
    let w = quadrant * f64x2::splat(FRAC_PI_2_TAIL);
    let h = r - w;
    let t = (r - h) - w;
    let z = h * h;
    let v = z * h;
    let sp = |c: f64| f64x2::splat(c);
    let s = &SIN_COEFFS;
    let rs = sp(s[1]) + z * (sp(s[2]) + z * (sp(s[3]) + z * (sp(s[4]) + z * sp(s[5]))));
    let sin = h - ((z * (sp(0.5) * t - v * rs) - t) - v * sp(s[0]));
    let c = &COS_COEFFS;
    let z2 = z * z;
    let rc =
        z * (sp(c[0]) + z * (sp(c[1]) + z * sp(c[2]))) + z2 * z2 * (sp(c[3]) + z * (sp(c[4]) + z * sp(c[5])));
    let half_z = sp(0.5) * z;
    let one_minus = sp(1.0) - half_z;
    let cos = one_minus + (((sp(1.0) - one_minus) - half_z) + (z * rc - h * t));
    let bits: u64x2 = bytemuck::cast(shifted);
    let swap: f64x2 = bytemuck::cast((bits & u64x2::splat(1)).cmp_eq(u64x2::splat(1)));
    let sin_sign: f64x2 = bytemuck::cast((bits & u64x2::splat(2)) << 62u32);
    let cos_sign: f64x2 = bytemuck::cast(((bits + u64x2::splat(1)) & u64x2::splat(2)) << 62u32);
    (swap.blend(cos, sin) ^ sin_sign, swap.blend(sin, cos) ^ cos_sign)
}

/// fdlibm's `asin` coefficients (e_asin.c): `asin(x) = x + x R(x^2)` for `|x| <= 0.5`, with
/// `R(t) = t (pS0 + ... + pS5 t^5) / (1 + qS1 t + ... + qS4 t^4)`.
const ASIN_P: [f64; 6] = [
    0.16666666666666666,
    -0.3255658186224009,
    0.20121253213486293,
    -0.04005553450067941,
    0.0007915349942898145,
    3.479331075960212e-05,
];
const ASIN_Q: [f64; 4] = [
    -2.403394911734414,
    2.0209457602335057,
    -0.6882839716054533,
    0.07703815055590194,
];

/// `asin(x)` of two arguments in `[0, 0.5]` (fdlibm's rational approximation, within an ulp).
#[inline(always)]
pub(crate) fn asin_small_x2(x: f64x2) -> f64x2 {
    let sp = f64x2::splat;
    let t = x * x;
    let (p, q) = (&ASIN_P, &ASIN_Q);
    let num =
        t * (sp(p[0]) + t * (sp(p[1]) + t * (sp(p[2]) + t * (sp(p[3]) + t * (sp(p[4]) + t * sp(p[5]))))));
    let den = sp(1.0) + t * (sp(q[0]) + t * (sp(q[1]) + t * (sp(q[2]) + t * sp(q[3]))));
    x + x * (num / den)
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
            let (sin, cos) = sin_cos_pair([pair[0], pair[1]]);
            let got = [sin.to_array(), cos.to_array()];
            let got = [(got[0][0], got[1][0]), (got[0][1], got[1][1])];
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

    /// One lane of [`atan2_x2`].
    fn atan2(y: f64, x: f64) -> f64 {
        atan2_x2(f64x2::splat(y), f64x2::splat(x)).to_array()[0]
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

    #[test]
    fn the_lanes_are_independent() {
        // Each lane of a two-lane call equals the same argument alone (splat) in lane 0.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut r = || rng.random::<f64>() - 0.5;
        for _ in 0..50_000 {
            let (y, x) = (f64x2::new([r(), r()]), f64x2::new([r(), r()]));
            let (ys, xs) = (y.to_array(), x.to_array());
            for (lane, got) in atan2_x2(y, x).to_array().into_iter().enumerate() {
                assert_eq!(got.to_bits(), atan2(ys[lane], xs[lane]).to_bits());
            }
            // |y| is in [0, 1/2], the range of the arcsine kernel.
            let s = y.abs();
            let ss = s.to_array();
            for (lane, got) in asin_small_x2(s).to_array().into_iter().enumerate() {
                let alone = asin_small_x2(f64x2::splat(ss[lane])).to_array()[0];
                assert_eq!(got.to_bits(), alone.to_bits());
            }
        }
    }

    #[test]
    fn asin_is_within_an_ulp_on_its_range() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let mut args: Vec<f64> = (0..400_000)
            .map(|k| {
                let u = rng.random::<f64>();
                // Half of them near 0 over many binades, where the ratio carries the result.
                if k % 2 == 0 {
                    0.5 * u
                } else {
                    0.5 * u.powi(40)
                }
            })
            .collect();
        args.extend([0.0, 1e-300, f64::MIN_POSITIVE, 1e-8, 0.25, 0.5]);
        let mut worst: f64 = 0.0;
        for &a in &args {
            let got = asin_small_x2(f64x2::splat(a)).to_array()[0];
            worst = worst.max(ulps(got, libm::asin(a)));
        }
        // fdlibm documents its asin within an ulp; ours is the same expression.
        assert!(worst <= 1.0, "worst error {worst} ulps");
    }
}
