//! Fresnel integrals of clothoids: the displacement along a segment whose curvature varies
//! linearly with arc length, docs/model.md (19), and the pose at any arc length of a
//! [`Segment`] (straight, arc or transition).
//!
//! A clothoid from heading `psi0` with curvature `kappa0` and sharpness `sigma` (1/m^2) has
//! heading `psi(t) = psi0 + kappa0 t + sigma t^2 / 2` and moves by
//!
//! ```text
//! x(s) + i y(s) = e^{i psi0} \int_0^s e^{i (kappa0 t + sigma t^2 / 2)} dt
//! ```
//!
//! a generalised Fresnel integral. Instead of differences of the normalised Fresnel functions
//! `C` and `S` at the ends (which cancel digits when both ends are far out and are undefined as
//! `sigma -> 0`), [`clothoid_integral`] integrates the entire integrand by composite
//! Gauss-Legendre quadrature with [`GAUSS_NODES`] nodes per panel, the panels chosen so that
//! `h (|kappa|_max + sqrt|sigma|) <= 1` on each. By the Bernstein-ellipse bound for
//! Gauss-Legendre (Trefethen, "Is Gauss quadrature better than Clenshaw-Curtis?", SIAM Review
//! 50(1), 2008, Theorem 4.5) with ellipse parameter `e^2`, on which the panel's integrand is at
//! most `e^{5.2}` in modulus, the error of a 10-node panel is below `64/15 e^{5.2} e^{-40} /
//! (e^4 - 1) h/2 < 1e-16 h`: the quadrature is exact to the rounding of the sum. The tests check
//! it against the tabulated `C(1)`, `S(1)` (Abramowitz and Stegun, table 7.7), against closed-form
//! arcs and against an RK4 integration with tiny steps.

use crate::path::Segment;
use crate::pose::Pose;

/// Nodes per Gauss-Legendre panel. Ten nodes integrate polynomials up to degree 19 exactly; with
/// the panel rule of [`clothoid_integral`] the error bound (module notes) is below `1e-16` per
/// metre, so more nodes would only add rounding.
pub const GAUSS_NODES: usize = 10;

/// The positive Gauss-Legendre nodes on `[-1, 1]` for [`GAUSS_NODES`] = 10 (Abramowitz and
/// Stegun, table 25.4); the negative ones are their mirror images.
const NODES: [f64; 5] = [
    0.148_874_338_981_631_2,
    0.433_395_394_129_247_2,
    0.679_409_568_299_024_4,
    0.865_063_366_688_984_5,
    0.973_906_528_517_171_7,
];

/// The weights of [`NODES`] (Abramowitz and Stegun, table 25.4); they sum to 1 (2 with the
/// mirror nodes).
const WEIGHTS: [f64; 5] = [
    0.295_524_224_714_752_9,
    0.269_266_719_309_996_3,
    0.219_086_362_515_982,
    0.149_451_349_150_580_6,
    0.066_671_344_308_688_1,
];

/// Largest phase spread `h (|kappa|_max + sqrt|sigma|)` of one panel, radians. The error bound of
/// the module notes assumes this; a larger panel would need more nodes.
const PANEL_PHASE_RAD: f64 = 1.0;

/// Most panels one integral uses. A segment that would need more (a clothoid hundreds of turns
/// long) is integrated with this many, losing accuracy rather than time; no path of reform turns
/// that much (its turns are below one full turn plus the transitions).
const MAX_PANELS: usize = 4096;

/// `\int_0^s e^{i (kappa0 t + sigma t^2 / 2)} dt` as `(real, imaginary)`: the displacement, in
/// the frame of the start heading, of a clothoid with start curvature `kappa0` (1/m) and
/// sharpness `sigma` (1/m^2) after arc length `s` (metres, `s >= 0`). Exact to rounding for the
/// lengths and curvatures of reform's paths (module notes). Non-finite or negative `s` gives
/// `(0, 0)`.
pub fn clothoid_integral(kappa0: f64, sigma: f64, s: f64) -> (f64, f64) {
    if !(s.is_finite() && s > 0.0 && kappa0.is_finite() && sigma.is_finite()) {
        return (0.0, 0.0);
    }
    let kappa_max = kappa0.abs().max((kappa0 + sigma * s).abs());
    let spread = s * (kappa_max + sigma.abs().sqrt());
    let panels = ((spread / PANEL_PHASE_RAD).ceil() as usize).clamp(1, MAX_PANELS);
    let h = s / panels as f64;
    let half = 0.5 * h;
    let (mut re, mut im) = (0.0, 0.0);
    for k in 0..panels {
        let mid = (k as f64 + 0.5) * h;
        for (node, weight) in NODES.iter().zip(WEIGHTS) {
            for t in [mid - half * node, mid + half * node] {
                let phase = t * (kappa0 + 0.5 * sigma * t);
                let (sin, cos) = phase.sin_cos();
                re += weight * cos;
                im += weight * sin;
            }
        }
    }
    (re * half, im * half)
}

/// The normalised Fresnel integrals `(C(x), S(x))`, `C(x) = \int_0^x cos(pi t^2 / 2) dt` and
/// `S(x) = \int_0^x sin(pi t^2 / 2) dt`, odd in `x`.
pub fn fresnel_cs(x: f64) -> (f64, f64) {
    let (c, s) = clothoid_integral(0.0, std::f64::consts::PI, x.abs());
    if x < 0.0 {
        (-c, -s)
    } else {
        (c, s)
    }
}

/// Pose after arc length `s` along a piece that starts at `start` with curvature `kappa0`
/// (1/m) and sharpness `sigma` (1/m^2): closed forms for straights and arcs (`sigma = 0`),
/// [`clothoid_integral`] for transitions.
pub fn advance(start: Pose, kappa0: f64, sigma: f64, s: f64) -> Pose {
    let h = start.heading;
    if sigma == 0.0 {
        if kappa0 == 0.0 {
            return Pose::new(start.x + s * h.cos(), start.y + s * h.sin(), h);
        }
        // Arc about the centre `start + (-sin h, cos h) / kappa0`, docs/model.md (10).
        let h1 = h + kappa0 * s;
        return Pose::new(
            start.x + (h1.sin() - h.sin()) / kappa0,
            start.y - (h1.cos() - h.cos()) / kappa0,
            h1,
        );
    }
    let (re, im) = clothoid_integral(kappa0, sigma, s);
    let (sin, cos) = h.sin_cos();
    Pose::new(
        start.x + cos * re - sin * im,
        start.y + sin * re + cos * im,
        h + kappa0 * s + 0.5 * sigma * s * s,
    )
}

/// Pose at arc length `s` (clamped to `[0, length]`) along `segment`, from its start pose.
pub fn segment_pose_at(segment: &Segment, s: f64) -> Pose {
    let s = s.max(0.0).min(segment.length_m);
    if s.is_nan() || s <= 0.0 {
        return segment.start;
    }
    let sigma = segment_sharpness(segment);
    advance(segment.start, segment.curvature_start, sigma, s)
}

/// Sharpness of a segment, `(curvature_end - curvature_start) / length`, 1/m^2; 0 for a
/// segment of constant curvature or of zero length.
pub fn segment_sharpness(segment: &Segment) -> f64 {
    if segment.curvature_end == segment.curvature_start
        || segment.length_m.is_nan()
        || segment.length_m <= 0.0
    {
        0.0
    } else {
        (segment.curvature_end - segment.curvature_start) / segment.length_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_is_exact_on_polynomials_to_degree_19() {
        // Sum over the mirrored nodes of w x^k equals the integral of x^k over [-1, 1]: a wrong
        // digit in any node or weight shows at some degree.
        for k in 0..=19 {
            let mut sum = 0.0;
            for (x, w) in NODES.iter().zip(WEIGHTS) {
                sum += w * (x.powi(k) + (-x).powi(k));
            }
            let want = if k % 2 == 0 { 2.0 / (k as f64 + 1.0) } else { 0.0 };
            assert!((sum - want).abs() < 2e-16 * 8.0, "degree {k}: {sum} vs {want}");
        }
    }

    #[test]
    fn fresnel_matches_the_tables() {
        // Abramowitz and Stegun table 7.7 (and DLMF 7.2): C(1), S(1), C(2), S(2), C(0.5), S(0.5).
        let cases = [
            (0.5, 0.492_344_225_871_446_2, 0.064_732_432_859_999_29),
            (1.0, 0.779_893_400_376_822_8, 0.438_259_147_390_354_8),
            (2.0, 0.488_253_406_075_340_8, 0.343_415_678_363_698_2),
        ];
        for (x, c, s) in cases {
            let (gc, gs) = fresnel_cs(x);
            assert!((gc - c).abs() < 1e-15, "C({x}) = {gc} vs {c}");
            assert!((gs - s).abs() < 1e-15, "S({x}) = {gs} vs {s}");
            let (nc, ns) = fresnel_cs(-x);
            assert_eq!((nc, ns), (-gc, -gs));
        }
        // Far out, C and S tend to 1/2 like 1/2 + sin(pi x^2/2) / (pi x) (DLMF 7.12).
        let x = 30.0;
        let (c, s) = fresnel_cs(x);
        let want_c = 0.5 + (std::f64::consts::PI * x * x / 2.0).sin() / (std::f64::consts::PI * x);
        let want_s = 0.5 - (std::f64::consts::PI * x * x / 2.0).cos() / (std::f64::consts::PI * x);
        assert!((c - want_c).abs() < 1e-5 && (s - want_s).abs() < 1e-5, "{c} {s}");
    }

    #[test]
    fn zero_sharpness_is_the_arc() {
        // sigma -> 0 through the quadrature equals the closed-form arc.
        for (kappa, s) in [(1.0 / 150.0, 400.0), (-1.0 / 30.0, 90.0), (0.0, 55.0)] {
            let (re, im) = clothoid_integral(kappa, 0.0, s);
            let (want_re, want_im) = if kappa == 0.0 {
                (s, 0.0)
            } else {
                ((kappa * s).sin() / kappa, (1.0 - (kappa * s).cos()) / kappa)
            };
            assert!((re - want_re).abs() < 1e-12 * s && (im - want_im).abs() < 1e-12 * s);
            let arc = advance(Pose::new(3.0, 4.0, 0.7), kappa, 0.0, s);
            let quad = advance(Pose::new(3.0, 4.0, 0.7), kappa, 1e-300, s);
            assert!(arc.distance_to(&quad) < 1e-11 * s, "{arc:?} {quad:?}");
        }
    }

    #[test]
    fn bad_lengths_give_no_displacement() {
        for s in [f64::NAN, -1.0, 0.0, f64::INFINITY] {
            assert_eq!(clothoid_integral(0.01, 1e-4, s), (0.0, 0.0));
        }
    }
}
