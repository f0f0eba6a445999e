//! The broad phase of the separation scan ([`crate::separation`]): which pairs of vehicles
//! can come close at all, without looking at every one of the `n (n - 1) / 2` pairs.
//!
//! Both steps work on the positions of the coarse pass (every vehicle at `intervals + 1`
//! equally spaced times) and, for more than [`ALL_PAIRS_MAX_VEHICLES`] vehicles, sort instead
//! of comparing all pairs, so a spread-out swarm costs about `n log n` per coarse time:
//! - [`closest_pair`]: the closest two positions at one time, by a sweep along x (points
//!   sorted by x; each point is compared only with the earlier points whose x lies within the
//!   best distance so far). It returns exactly what the scan of all pairs in index order
//!   returns: the least squared distance, the first pair in index order on a tie.
//! - [`candidate_pairs`]: per coarse window `[t_k, t_k+1]` (length `dt`), vehicle `i` stays
//!   inside the disk of radius `v_i dt / 2` about the midpoint `m_i` of its two coarse
//!   positions (any point `q` it reaches has `|q - p_k| + |q - p_k+1| <= v_i dt`, so
//!   `|q - m_i| <= v_i dt / 2`). Two vehicles can come closer than a threshold `d` in that
//!   window only if `|m_i - m_j| < r_i + r_j + d`: sweep-and-prune over the disks' bounding
//!   boxes (grown by `d / 2`) finds the pairs whose boxes overlap, and the disk test keeps
//!   them. The union over the windows, in index order, is a superset of every pair whose
//!   coarse lower bound ([`crate::separation`]: `min_k (d_k + d_k+1 - v_sum dt) / 2`) is below
//!   `d`, because `|m_i - m_j| <= (d_k + d_k+1) / 2` by the triangle inequality. The exact
//!   narrow phase then runs on those pairs, in the same order and with the same test as the
//!   scan of all pairs, so the result is the same.
//!
//! The sorts pay off for swarms (hundreds of vehicles); for a few vehicles (the bench's three
//! to five: three to ten pairs) the sorting and the scratch vectors cost more than comparing
//! every pair. Up to [`ALL_PAIRS_MAX_VEHICLES`] vehicles both steps therefore compare every
//! pair in index order, with the same arithmetic and the same tests, and return exactly what
//! the sweeps return (bit for bit, the same pairs in the same order).

/// Up to this many vehicles, [`closest_pair`] and [`candidate_pairs`] compare every pair
/// instead of sweeping (module docs); both ways give the same result, bit for bit, so this
/// sets only the cost. Measured on the coarse positions of seeded random Dubins tracks (starts
/// in a square of `400 sqrt(n / 4)` m, goals on a line; release build): per coarse pass of four
/// vehicles, [`candidate_pairs`] takes about 0.23 us comparing every pair against 0.8 us
/// sweeping, and the 17 [`closest_pair`] calls about 0.15 us against 0.6 us; at eight
/// vehicles comparing every pair is still 2.5 times cheaper (0.9 us against 2.4 us), at ten
/// the sweep is cheaper (the pairs grow as `n^2`, the sweeps' work as `n log n` plus their
/// scratch vectors). Eight keeps the bench's population (three to five vehicles) and small
/// groups on the cheaper path and every swarm (tens to thousands of vehicles) on the sweeps.
/// The candidate flags of the all-pairs path are one `u64`, which holds up to eleven
/// vehicles' 55 pairs.
pub const ALL_PAIRS_MAX_VEHICLES: usize = 8;

// The candidate flags of the all-pairs path, one per pair, are the bits of one `u64`.
const _: () = assert!(ALL_PAIRS_MAX_VEHICLES * (ALL_PAIRS_MAX_VEHICLES - 1) / 2 <= u64::BITS as usize);

/// The closest two of `points` (one position per vehicle, `(x, y)` in metres): the squared
/// distance and the pair `[i, j]` with `i < j`, the first such pair in index order on a tie
/// (as the scan `for i { for j > i }` with a strict `<` finds it). `None` for fewer than two
/// points. Squared distances are computed as `(p_i - p_j)^2` in the scan's order of
/// operations, so the value is bit for bit the scan's. Up to [`ALL_PAIRS_MAX_VEHICLES`] points
/// that scan is what runs; above, a sweep along x (module docs) that returns the same.
pub fn closest_pair(points: &[[f64; 2]]) -> Option<(f64, [usize; 2])> {
    if points.len() < 2 {
        return None;
    }
    if points.len() <= ALL_PAIRS_MAX_VEHICLES {
        Some(closest_pair_all_pairs(points))
    } else {
        Some(closest_pair_sweep(points))
    }
}

/// The closest pair by the sweep along x, for at least two points ([`closest_pair`]).
fn closest_pair_sweep(points: &[[f64; 2]]) -> (f64, [usize; 2]) {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_unstable_by(|&a, &b| points[a][0].total_cmp(&points[b][0]).then(a.cmp(&b)));
    let mut best = CLOSEST_NONE;
    for (k, &p) in order.iter().enumerate() {
        for &q in order[..k].iter().rev() {
            let dx = points[p][0] - points[q][0];
            // Sorted by x: every earlier point is at least this far in x. Equality is kept,
            // so that a tie with the best is still seen (and ordered by index below).
            if dx * dx > best.0 {
                break;
            }
            let (i, j) = if q < p { (q, p) } else { (p, q) };
            closest_update(&mut best, squared_distance(points[i], points[j]), [i, j]);
        }
    }
    best
}

/// The closest pair by the scan of every pair in index order, for at least two points
/// ([`closest_pair`]). The update is the sweep's ([`closest_update`]): it keeps the least
/// `(d2, [i, j])` in lexicographic order of the pairs seen (a NaN distance never), whatever
/// the order they come in; the pairs the sweep leaves out are farther in x alone than its best
/// so far (`d2 >= dx^2`, with the same rounding), so both keep the same one, bit for bit, even
/// for infinite or NaN coordinates. In index order with finite distances this is the strict
/// `<` scan.
fn closest_pair_all_pairs(points: &[[f64; 2]]) -> (f64, [usize; 2]) {
    let mut best = CLOSEST_NONE;
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            closest_update(&mut best, squared_distance(points[i], points[j]), [i, j]);
        }
    }
    best
}

/// The start of both closest-pair scans: no pair yet.
const CLOSEST_NONE: (f64, [usize; 2]) = (f64::INFINITY, [usize::MAX, usize::MAX]);

/// Keeps `(d2, pair)` in `best` when it is less, distance first and then pair in index order.
#[inline(always)]
fn closest_update(best: &mut (f64, [usize; 2]), d2: f64, pair: [usize; 2]) {
    if d2 < best.0 || (d2 == best.0 && pair < best.1) {
        *best = (d2, pair);
    }
}

/// Squared distance as the separation scan computes it: `r = a - b`, `r_x^2 + r_y^2`.
fn squared_distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    let r = [a[0] - b[0], a[1] - b[1]];
    r[0] * r[0] + r[1] * r[1]
}

/// The pairs `[i, j]` (`i < j`, sorted, no repeats) of the `n` tracks that may come closer
/// than `threshold_m` during some coarse window: `positions[k * n + i]` is track `i` at the
/// coarse time `k` of `intervals + 1` equally spaced times over `[0, horizon_s]`, and
/// `speed_bounds_mps[i]` bounds its speed (module docs). Every pair whose coarse lower bound
/// is below `threshold_m` is among them. An infinite or NaN threshold, or a NaN position or
/// speed, makes every pair a candidate (nothing can be ruled out). Up to
/// [`ALL_PAIRS_MAX_VEHICLES`] tracks every pair is tested in every window (no sort); the
/// result is the sweep's, bit for bit (module docs).
pub fn candidate_pairs(
    positions: &[[f64; 2]],
    n: usize,
    speed_bounds_mps: &[f64],
    horizon_s: f64,
    intervals: usize,
    threshold_m: f64,
) -> Vec<[usize; 2]> {
    let all_pairs = || (0..n).flat_map(|i| (i + 1..n).map(move |j| [i, j])).collect();
    let finite = threshold_m.is_finite()
        && horizon_s.is_finite()
        && speed_bounds_mps.iter().all(|v| v.is_finite())
        && positions.iter().flatten().all(|c| c.is_finite());
    if !finite || intervals == 0 || positions.len() < (intervals + 1) * n || speed_bounds_mps.len() < n {
        return all_pairs();
    }
    let dt = horizon_s / intervals as f64;
    let half = 0.5 * threshold_m.max(0.0);
    if n <= ALL_PAIRS_MAX_VEHICLES {
        if let Some(pairs) =
            candidate_pairs_all_pairs(positions, n, speed_bounds_mps, dt, intervals, threshold_m, half)
        {
            return pairs;
        }
    }
    candidate_pairs_sweep(positions, n, speed_bounds_mps, dt, intervals, threshold_m, half)
}

/// [`candidate_pairs`] by sweep-and-prune, per window `dt` long, with the boxes grown by `half`
/// (half the threshold, at least 0), on checked inputs.
fn candidate_pairs_sweep(
    positions: &[[f64; 2]],
    n: usize,
    speed_bounds_mps: &[f64],
    dt: f64,
    intervals: usize,
    threshold_m: f64,
    half: f64,
) -> Vec<[usize; 2]> {
    let mut pairs: Vec<[usize; 2]> = Vec::new();
    // Disks of the window: centre and radius, and the sweep order by the boxes' low x.
    let mut centres = vec![[0.0; 2]; n];
    let mut radii = vec![0.0; n];
    let mut order: Vec<usize> = (0..n).collect();
    let mut active: Vec<usize> = Vec::new();
    for k in 0..intervals {
        let (a, b) = (
            &positions[k * n..(k + 1) * n],
            &positions[(k + 1) * n..(k + 2) * n],
        );
        for i in 0..n {
            centres[i] = [0.5 * (a[i][0] + b[i][0]), 0.5 * (a[i][1] + b[i][1])];
            radii[i] = 0.5 * speed_bounds_mps[i] * dt;
        }
        // Box of disk i grown by half the threshold: [c - r - half, c + r + half].
        let low_x = |i: usize| centres[i][0] - radii[i] - half;
        let high_x = |i: usize| centres[i][0] + radii[i] + half;
        order.sort_unstable_by(|&p, &q| low_x(p).total_cmp(&low_x(q)).then(p.cmp(&q)));
        active.clear();
        for &p in &order {
            let lx = low_x(p);
            active.retain(|&q| high_x(q) >= lx);
            for &q in &active {
                let reach = radii[p] + radii[q] + threshold_m;
                let (dx, dy) = (centres[p][0] - centres[q][0], centres[p][1] - centres[q][1]);
                if dy.abs() <= reach && dx * dx + dy * dy < reach * reach {
                    pairs.push(if p < q { [p, q] } else { [q, p] });
                }
            }
            active.push(p);
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

/// [`candidate_pairs`] for at most [`ALL_PAIRS_MAX_VEHICLES`] tracks, on the same inputs as
/// [`candidate_pairs_sweep`]: every pair `i < j` in every window, with the sweep's numbers
/// (the same centres, radii and box ends, computed by the same operations) and its tests.
///
/// The sweep tests a pair `(q, p)` (`q` before `p` in the order of the boxes' low x) exactly
/// when `high_x(q) >= low_x(p)`: the active list at `p` holds the earlier boxes that reach
/// `low_x(p)` (a box dropped at an earlier `p'` ends below `low_x(p') <= low_x(p)`). Since
/// `low_x(q) <= low_x(p) <= high_x(p)`, that is the symmetric overlap
/// `high_x(i) >= low_x(j) && high_x(j) >= low_x(i)`, which needs no order; the disk test is
/// symmetric too (`a + b = b + a` and `(-x)^2 = x^2` in floating point). So the flagged pairs,
/// listed in index order, are the sweep's sorted and deduplicated ones. That argument needs
/// `low_x <= high_x` for every box, with no NaN (so that the order by `total_cmp` is the
/// numeric one); `None`, and the caller sweeps, where a box breaks it (a negative speed bound,
/// or positions and reaches that overflow).
fn candidate_pairs_all_pairs(
    positions: &[[f64; 2]],
    n: usize,
    speed_bounds_mps: &[f64],
    dt: f64,
    intervals: usize,
    threshold_m: f64,
    half: f64,
) -> Option<Vec<[usize; 2]>> {
    debug_assert!(n <= ALL_PAIRS_MAX_VEHICLES);
    // The sweep's radius of a window's disk, the same in every window.
    let mut radii = [0.0; ALL_PAIRS_MAX_VEHICLES];
    for i in 0..n {
        radii[i] = 0.5 * speed_bounds_mps[i] * dt;
    }
    let mut centres = [[0.0; 2]; ALL_PAIRS_MAX_VEHICLES];
    let mut low_x = [0.0; ALL_PAIRS_MAX_VEHICLES];
    let mut high_x = [0.0; ALL_PAIRS_MAX_VEHICLES];
    // Bit `k` for the `k`-th pair in index order.
    let mut flagged = 0u64;
    for k in 0..intervals {
        let (a, b) = (
            &positions[k * n..(k + 1) * n],
            &positions[(k + 1) * n..(k + 2) * n],
        );
        for i in 0..n {
            centres[i] = [0.5 * (a[i][0] + b[i][0]), 0.5 * (a[i][1] + b[i][1])];
            low_x[i] = centres[i][0] - radii[i] - half;
            high_x[i] = centres[i][0] + radii[i] + half;
            // False for a NaN end too.
            let ordered = low_x[i] <= high_x[i];
            if !ordered {
                return None;
            }
        }
        let mut bit = 0;
        for i in 0..n {
            for j in i + 1..n {
                if flagged & (1 << bit) == 0 && high_x[i] >= low_x[j] && high_x[j] >= low_x[i] {
                    let reach = radii[i] + radii[j] + threshold_m;
                    let (dx, dy) = (centres[i][0] - centres[j][0], centres[i][1] - centres[j][1]);
                    if dy.abs() <= reach && dx * dx + dy * dy < reach * reach {
                        flagged |= 1 << bit;
                    }
                }
                bit += 1;
            }
        }
    }
    let mut pairs = Vec::with_capacity(flagged.count_ones() as usize);
    let mut bit = 0;
    for i in 0..n {
        for j in i + 1..n {
            if flagged & (1 << bit) != 0 {
                pairs.push([i, j]);
            }
            bit += 1;
        }
    }
    Some(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dubins;
    use crate::pose::Pose;
    use crate::separation::{
        min_separation, scan_pair, PreparedTrack, Track, COARSE_INTERVALS, SEPARATION_CERTIFICATE_TOL_M,
    };
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The closest pair by comparing all pairs in index order (the reference).
    fn closest_pair_all(points: &[[f64; 2]]) -> (f64, [usize; 2]) {
        let mut best = (f64::INFINITY, [0, 1]);
        for i in 0..points.len() {
            for j in i + 1..points.len() {
                let d2 = squared_distance(points[i], points[j]);
                if d2 < best.0 {
                    best = (d2, [i, j]);
                }
            }
        }
        best
    }

    #[test]
    fn closest_pair_matches_all_pairs_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        for n in 2..60 {
            let points: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    [
                        rng.random_range(-5000.0..5000.0),
                        rng.random_range(-5000.0..5000.0),
                    ]
                })
                .collect();
            assert_eq!(closest_pair(&points), Some(closest_pair_all(&points)), "n = {n}");
        }
        // Ties (a lattice: many equal distances): the first pair in index order.
        let lattice: Vec<[f64; 2]> = (0..25)
            .rev()
            .map(|k| [f64::from(k % 5) * 100.0, f64::from(k / 5) * 100.0])
            .collect();
        assert_eq!(closest_pair(&lattice), Some(closest_pair_all(&lattice)));
        assert_eq!(closest_pair(&[[0.0, 0.0]]), None);
    }

    /// Seeded random point sets of at most [`ALL_PAIRS_MAX_VEHICLES`] points: spread out, on a
    /// coarse lattice (many equal x, equal distances and repeated points), and with infinite
    /// or NaN coordinates.
    fn small_point_sets(rng: &mut ChaCha8Rng) -> Vec<Vec<[f64; 2]>> {
        let mut sets = Vec::new();
        for _ in 0..400 {
            let n = rng.random_range(2..=ALL_PAIRS_MAX_VEHICLES);
            let spread = (0..n)
                .map(|_| [rng.random_range(-500.0..500.0), rng.random_range(-500.0..500.0)])
                .collect();
            let lattice = (0..n)
                .map(|_| {
                    [
                        f64::from(rng.random_range(-2..=2)) * 10.0,
                        f64::from(rng.random_range(-2..=2)) * 10.0,
                    ]
                })
                .collect();
            let specials = [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 0.0, -0.0, 10.0];
            let special = (0..n)
                .map(|_| {
                    let mut c = || {
                        if rng.random_bool(0.3) {
                            specials[rng.random_range(0..specials.len())]
                        } else {
                            f64::from(rng.random_range(-2..=2)) * 10.0
                        }
                    };
                    [c(), c()]
                })
                .collect();
            sets.extend([spread, lattice, special]);
        }
        sets
    }

    #[test]
    fn small_closest_pair_is_the_sweep_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(47);
        let bits = |(d2, pair): (f64, [usize; 2])| (d2.to_bits(), pair);
        let mut finite = 0;
        for points in small_point_sets(&mut rng) {
            let all = closest_pair_all_pairs(&points);
            assert_eq!(bits(all), bits(closest_pair_sweep(&points)), "{points:?}");
            assert_eq!(closest_pair(&points).map(bits), Some(bits(all)));
            if points.iter().flatten().all(|c| c.is_finite()) {
                // With finite distances: the strict `<` scan in index order.
                assert_eq!(bits(all), bits(closest_pair_all(&points)), "{points:?}");
                finite += 1;
            }
        }
        assert!(finite > 800, "{finite} finite sets");
    }

    /// The inputs of [`candidate_pairs`] for `n` tracks over `intervals` windows with coarse
    /// positions on a lattice of `step_m` (`step_m = 0`: uniform in a 1 km square), speeds
    /// of 0 to 4 m/s in steps of 1 (ties: touching boxes, repeated centres, disks that just
    /// meet) or uniform in 15 to 25 m/s.
    fn small_broad_phase_case(
        rng: &mut ChaCha8Rng,
        n: usize,
        intervals: usize,
        step_m: f64,
    ) -> (Vec<[f64; 2]>, Vec<f64>) {
        let mut coordinate = || {
            if step_m > 0.0 {
                f64::from(rng.random_range(-5..=5)) * step_m
            } else {
                rng.random_range(-500.0..500.0)
            }
        };
        let positions = (0..(intervals + 1) * n)
            .map(|_| [coordinate(), coordinate()])
            .collect();
        let speeds = (0..n)
            .map(|_| {
                if step_m > 0.0 {
                    f64::from(rng.random_range(0..=4))
                } else {
                    rng.random_range(15.0..25.0)
                }
            })
            .collect();
        (positions, speeds)
    }

    #[test]
    fn small_candidate_pairs_are_the_sweep_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(53);
        let mut some = 0;
        let mut pruned = 0;
        let mut ties = [0; 3];
        for case in 0..3000 {
            let n = rng.random_range(2..=ALL_PAIRS_MAX_VEHICLES);
            let intervals = rng.random_range(1..=COARSE_INTERVALS);
            let step_m = [0.0, 1.0, 5.0, 10.0][case % 4];
            let (positions, speeds) = small_broad_phase_case(&mut rng, n, intervals, step_m);
            let horizon = if step_m > 0.0 {
                // Windows of 2 s: radii of whole metres.
                2.0 * intervals as f64
            } else {
                rng.random_range(10.0..120.0)
            };
            let threshold = if step_m > 0.0 {
                f64::from(rng.random_range(0..=6)) * step_m
            } else {
                rng.random_range(0.0..300.0)
            };
            let dt = horizon / intervals as f64;
            let half = 0.5 * threshold;
            let sweep = candidate_pairs_sweep(&positions, n, &speeds, dt, intervals, threshold, half);
            let all = candidate_pairs_all_pairs(&positions, n, &speeds, dt, intervals, threshold, half)
                .expect("finite boxes");
            assert_eq!(
                all, sweep,
                "case {case}: n = {n}, {positions:?}, {speeds:?}, {threshold}"
            );
            assert_eq!(
                candidate_pairs(&positions, n, &speeds, horizon, intervals, threshold),
                sweep
            );
            some += usize::from(!sweep.is_empty());
            pruned += usize::from(sweep.len() < n * (n - 1) / 2);
            // The ties met: boxes with the same low x (the sweep's order by index), boxes
            // that just touch, disks that just meet.
            for k in 0..intervals {
                let centre = |i: usize| {
                    let (a, b) = (positions[k * n + i], positions[(k + 1) * n + i]);
                    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
                };
                let radius = |i: usize| 0.5 * speeds[i] * dt;
                let low = |i: usize| centre(i)[0] - radius(i) - half;
                let high = |i: usize| centre(i)[0] + radius(i) + half;
                for i in 0..n {
                    for j in i + 1..n {
                        let reach = radius(i) + radius(j) + threshold;
                        let d2 = squared_distance(centre(i), centre(j));
                        ties[0] += usize::from(low(i) == low(j));
                        ties[1] += usize::from(high(i) == low(j) || high(j) == low(i));
                        ties[2] += usize::from(d2 == reach * reach);
                    }
                }
            }
        }
        assert!(
            some > 1000 && pruned > 500,
            "{some} with candidates, {pruned} pruned"
        );
        assert!(ties.iter().all(|&t| t > 100), "ties {ties:?}");
        // A negative speed bound can cross a box's ends: the sweep answers.
        let positions = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [1.0, 0.0]];
        assert!(candidate_pairs_all_pairs(&positions, 2, &[-10.0, 1.0], 1.0, 1, 0.0, 0.0).is_none());
        assert_eq!(
            candidate_pairs(&positions, 2, &[-10.0, 1.0], 1.0, 1, 0.0),
            candidate_pairs_sweep(&positions, 2, &[-10.0, 1.0], 1.0, 1, 0.0, 0.0)
        );
    }

    /// `n` random Dubins tracks of a swarm spread over a `side_m` square, all arriving
    /// together; their coarse positions.
    fn swarm(rng: &mut ChaCha8Rng, n: usize, side_m: f64) -> (Vec<PreparedTrack>, f64) {
        let mut pose = || {
            Pose::new(
                rng.random_range(0.0..side_m),
                rng.random_range(0.0..side_m),
                rng.random_range(0.0..std::f64::consts::TAU),
            )
        };
        let paths: Vec<_> = (0..n)
            .map(|_| {
                let (from, to) = (pose(), pose());
                dubins::shortest(from, to, 150.0).unwrap()
            })
            .collect();
        let horizon = paths.iter().map(|p| p.length()).fold(0.0, f64::max) / 20.0;
        let tracks = paths
            .iter()
            .map(|p| PreparedTrack::new(p, p.length() / horizon))
            .collect();
        (tracks, horizon)
    }

    fn coarse_positions(tracks: &[PreparedTrack], horizon: f64) -> Vec<[f64; 2]> {
        (0..=COARSE_INTERVALS)
            .flat_map(|k| {
                let t = horizon * (k as f64 / COARSE_INTERVALS as f64);
                tracks.iter().map(move |tr| tr.state_at(t).0)
            })
            .collect()
    }

    #[test]
    fn candidates_hold_every_pair_the_coarse_bound_cannot_rule_out() {
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        for case in 0..12 {
            let n = 10 + 5 * case;
            let (tracks, horizon) = swarm(&mut rng, n, 400.0 * (n as f64).sqrt());
            let positions = coarse_positions(&tracks, horizon);
            let speeds: Vec<f64> = tracks.iter().map(Track::speed_bound_mps).collect();
            let threshold = rng.random_range(20.0..400.0);
            let pairs = candidate_pairs(&positions, n, &speeds, horizon, COARSE_INTERVALS, threshold);
            let dt = horizon / COARSE_INTERVALS as f64;
            let mut needed = 0;
            for i in 0..n {
                for j in i + 1..n {
                    let d = |k: usize| squared_distance(positions[k * n + i], positions[k * n + j]).sqrt();
                    let bound = (0..COARSE_INTERVALS)
                        .map(|k| 0.5 * (d(k) + d(k + 1) - (speeds[i] + speeds[j]) * dt))
                        .fold(f64::INFINITY, f64::min);
                    if bound < threshold {
                        needed += 1;
                        assert!(pairs.binary_search(&[i, j]).is_ok(), "pair {i}, {j} missing");
                    }
                }
            }
            assert!(pairs.windows(2).all(|w| w[0] < w[1]), "sorted, no repeats");
            assert!(pairs.len() < n * (n - 1) / 2, "a spread-out swarm prunes pairs");
            assert!(needed <= pairs.len());
        }
    }

    #[test]
    fn pruned_scan_gives_the_minimum_of_the_all_pairs_scan() {
        // Seeded random swarms, sparse and dense: the scan (coarse pass, broad phase, narrow
        // phase) against the narrow phase run on every pair from an infinite start.
        let mut rng = ChaCha8Rng::seed_from_u64(43);
        for case in 0..16 {
            let n = 4 + 4 * case;
            let side = (if case % 2 == 0 { 300.0 } else { 250.0 }) * (n as f64).sqrt();
            let (tracks, horizon) = swarm(&mut rng, n, side);
            let pruned = min_separation(&tracks, horizon).unwrap();
            let mut best = (f64::INFINITY, 0.0);
            for i in 0..n {
                for j in i + 1..n {
                    scan_pair(&tracks[i], &tracks[j], horizon, &mut best, 0.0, f64::INFINITY);
                }
            }
            assert!(
                (pruned.distance_m - best.0).abs() < 1e-6,
                "n = {n}: pruned {} vs all pairs {}",
                pruned.distance_m,
                best.0
            );
            // The certificate of the pruned scan holds for all pairs.
            assert!(pruned.lower_bound_m <= best.0 + 1e-9, "n = {n}");
            assert!(
                pruned.lower_bound_m >= best.0 - SEPARATION_CERTIFICATE_TOL_M - 1e-9,
                "n = {n}"
            );
            let [i, j] = pruned.pair;
            let at = tracks[i].state_at(pruned.time_s).0;
            let bt = tracks[j].state_at(pruned.time_s).0;
            assert!((squared_distance(at, bt).sqrt() - pruned.distance_m).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_numbers_make_every_pair_a_candidate() {
        let positions = vec![[0.0, 0.0]; 3 * 2];
        let all = vec![[0, 1], [0, 2], [1, 2]];
        assert_eq!(
            candidate_pairs(&positions, 3, &[1.0; 3], 10.0, 1, f64::INFINITY),
            all
        );
        assert_eq!(candidate_pairs(&positions, 3, &[f64::NAN; 3], 10.0, 1, 5.0), all);
        assert_eq!(candidate_pairs(&positions, 3, &[1.0; 3], 10.0, 0, 5.0), all);
        // Far apart: none.
        let far = vec![
            [0.0, 0.0],
            [1e4, 0.0],
            [0.0, 1e4],
            [0.0, 0.0],
            [1e4, 0.0],
            [0.0, 1e4],
        ];
        assert!(candidate_pairs(&far, 3, &[1.0; 3], 10.0, 1, 5.0).is_empty());
    }
}
