//! The turning radii at which a Dubins word starts or stops joining two poses: where the
//! shortest path's length can jump as the radius grows (docs/model.md (10)-(12a)).
//!
//! LSL and RSR join any two poses. The inner words LSR and RSL need the start's and the goal's
//! turning circles not to overlap, their centres at least `2 rho` apart; the three-arc words
//! LRL and RLR need them at most `4 rho` apart. Each centre is the pose's position plus `rho`
//! times a unit normal, so the centre vector of a word is `P + rho N` with `P` the goal's
//! offset and `N` a difference of two unit normals, and `|P + rho N| = k rho` (`k = 2` or `4`)
//! is the quadratic `(|N|^2 - k^2) rho^2 + 2 (P . N) rho + |P|^2 = 0` in the radius: at most
//! two radii per word, eight in all. Every word's length is continuous in the radius where the
//! word exists, so the shortest length over a set of words can jump only where the shortest
//! word stops existing, at one of these radii, or where an arc of the shortest word wraps
//! through a full turn (a loop gained), which the closed form does not give.
//!
//! Used by the radius fits ([`crate::objective`]): a bisection whose bracket holds such a
//! radius queries the length a micrometre on either side of it, so that a jump there is
//! bracketed at once and only the two micrometres between are bisected, where the whole
//! bracket took some seventy steps to a nanometre.

use crate::angle::normalize;
use crate::dubins::{DubinsWord, WordSet};
use crate::pose::Pose;

/// The radii in the open interval `(lo_m, hi_m)` at which a word of `words` other than LSL
/// and RSR starts or stops joining `from` to `to` (module docs), ascending. Empty for poses or
/// bounds that are not finite.
pub fn existence_radii_m(from: Pose, to: Pose, words: WordSet, lo_m: f64, hi_m: f64) -> Vec<f64> {
    let (dx, dy) = (to.x - from.x, to.y - from.y);
    if !(dx.is_finite() && dy.is_finite() && lo_m.is_finite() && hi_m.is_finite()) || lo_m >= hi_m {
        return vec![];
    }
    let (s0, c0) = from.heading.sin_cos();
    // The goal in the start's body frame, metres, and the heading change.
    let (x, y) = (dx * c0 + dy * s0, dy * c0 - dx * s0);
    let (sd, cd) = normalize(to.heading - from.heading).sin_cos();
    // Per word, in the start's frame (the right-turning words mirrored, y -> -y): the centre
    // vector is `(x + a rho, y' + b rho)`, and the word exists on one side of `k rho`.
    let cases = [
        (DubinsWord::Lsr, sd, y, -cd - 1.0, 2.0),
        (DubinsWord::Rsl, -sd, -y, -cd - 1.0, 2.0),
        (DubinsWord::Lrl, -sd, y, cd - 1.0, 4.0),
        (DubinsWord::Rlr, sd, -y, cd - 1.0, 4.0),
    ];
    let mut radii = vec![];
    for (word, a, y_word, b, k) in cases {
        if !words.contains(word) {
            continue;
        }
        let qa = a * a + b * b - k * k;
        let qb = 2.0 * (x * a + y_word * b);
        let qc = x * x + y_word * y_word;
        // `|N| = k` up to the rounding of `|N|^2` (a few ulps of `k^2`, which it can only equal
        // for LSR and RSL with no heading change): the condition is linear in the radius.
        let roots: Vec<f64> = if qa.abs() <= f64::EPSILON * k * k {
            if qb == 0.0 {
                vec![]
            } else {
                vec![-qc / qb]
            }
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                vec![]
            } else {
                // The root of the larger magnitude without cancellation, the other from the
                // product of the roots.
                let big = -0.5 * (qb + qb.signum() * disc.sqrt());
                if big == 0.0 {
                    vec![]
                } else {
                    vec![big / qa, qc / big]
                }
            }
        };
        radii.extend(roots.into_iter().filter(|r| *r > lo_m && *r < hi_m));
    }
    radii.sort_by(f64::total_cmp);
    radii.dedup();
    radii
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dubins::path_of_word;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Whether `word` joins the poses at radius `rho`.
    fn exists(from: Pose, to: Pose, rho: f64, word: DubinsWord) -> bool {
        path_of_word(from, to, rho, word).unwrap().is_some()
    }

    /// Relative distance from a boundary at which the word's existence is tested on either
    /// side: far above the rounding of the closed forms near the boundary (their snaps,
    /// `P2_SNAP` and `ACOS_SNAP` of 1e-10 in squared normalised units), far below the spacing
    /// of two boundaries of random poses.
    const SIDE: f64 = 1e-6;

    #[test]
    fn each_radius_is_where_a_word_appears_or_disappears() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut found = 0;
        for _ in 0..2_000 {
            let from = Pose::new(
                rng.random_range(-500.0..500.0),
                rng.random_range(-500.0..500.0),
                rng.random_range(-4.0..4.0),
            );
            let to = Pose::new(
                rng.random_range(-500.0..500.0),
                rng.random_range(-500.0..500.0),
                rng.random_range(-4.0..4.0),
            );
            let radii = existence_radii_m(from, to, WordSet::ALL, 10.0, 2_000.0);
            for r in &radii {
                let changes = [DubinsWord::Lsr, DubinsWord::Rsl, DubinsWord::Lrl, DubinsWord::Rlr]
                    .into_iter()
                    .any(|w| exists(from, to, r * (1.0 - SIDE), w) != exists(from, to, r * (1.0 + SIDE), w));
                assert!(changes, "no word changes at {r} between {from:?} and {to:?}");
                found += 1;
            }
        }
        assert!(found > 1_000, "only {found} boundaries in 2,000 random pairs");
    }

    #[test]
    fn no_word_changes_between_two_radii_of_the_list() {
        // Brute force: on a fine grid of radii, every change of a word's existence lies within
        // one grid step of a listed radius.
        let mut rng = ChaCha8Rng::seed_from_u64(29);
        for _ in 0..200 {
            let from = Pose::new(0.0, 0.0, rng.random_range(-4.0..4.0));
            let to = Pose::new(
                rng.random_range(-800.0..800.0),
                rng.random_range(-800.0..800.0),
                rng.random_range(-4.0..4.0),
            );
            let (lo, hi) = (20.0, 600.0);
            let radii = existence_radii_m(from, to, WordSet::ALL, lo, hi);
            let steps = 4_000;
            let h = (hi - lo) / steps as f64;
            for w in [DubinsWord::Lsr, DubinsWord::Rsl, DubinsWord::Lrl, DubinsWord::Rlr] {
                let mut before = exists(from, to, lo, w);
                for j in 1..=steps {
                    let r = lo + h * j as f64;
                    let now = exists(from, to, r, w);
                    if now != before {
                        // A nanometre of slack for the rounding of the grid's radii.
                        assert!(
                            radii.iter().any(|b| *b > r - h - 1e-9 && *b < r + 1e-9),
                            "{w:?} changes in ({}, {r}) with no listed radius: {radii:?}",
                            r - h
                        );
                    }
                    before = now;
                }
            }
        }
    }

    #[test]
    fn only_the_set_s_words_and_the_open_interval() {
        let from = Pose::new(0.0, 0.0, 0.0);
        let to = Pose::new(300.0, 40.0, 3.0);
        let all = existence_radii_m(from, to, WordSet::ALL, 1.0, 1e4);
        assert!(!all.is_empty());
        assert!(existence_radii_m(
            from,
            to,
            WordSet::from_words(&[DubinsWord::Lsl, DubinsWord::Rsr]),
            1.0,
            1e4
        )
        .is_empty());
        let r = all[0];
        assert!(existence_radii_m(from, to, WordSet::ALL, r, 1e4)
            .iter()
            .all(|b| *b > r));
        assert!(existence_radii_m(from, to, WordSet::ALL, 1.0, f64::NAN).is_empty());
    }
}
