//! Slot assignment: which vehicle takes which slot.
//!
//! Two problems are solved here, both exactly:
//! - the bottleneck assignment: minimise the largest cost of an assigned (vehicle, slot) pair
//!   (the forming time is a maximum over vehicles, docs/model.md (13)), by a threshold search
//!   over the sorted costs with a bipartite perfect matching (augmenting paths, Kuhn 1955) as
//!   the feasibility test;
//! - the CAPT assignment (Turpin, Michael and Kumar 2014): minimise the sum of squared
//!   start-to-slot distances, a linear assignment solved by Kuhn-Munkres (the `pathfinding`
//!   crate) on integer costs ([`CAPT_COST_UNIT_M2`]). For holonomic robots moving on straight
//!   lines at a common time scaling this assignment has no two paths crossing, which is why the
//!   planner starts from it; [`refine_bottleneck`] then lowers the latest arrival by swaps.

use pathfinding::kuhn_munkres::kuhn_munkres_min;
use pathfinding::matrix::Matrix;

/// Unit of the integer costs given to Kuhn-Munkres, square metres: squared distances are
/// rounded to a hundredth of a square metre. Two assignments whose sums of squared distances
/// differ by less than that (a few millimetres of displacement over kilometres) are the same
/// motion for any vehicle, and integers make the solver exact (no floating tolerance).
pub const CAPT_COST_UNIT_M2: f64 = 0.01;

/// Largest total cost handed to Kuhn-Munkres, in cost units: far below `i64::MAX` (9.2e18),
/// so that the solver's sums and differences of potentials cannot overflow. Larger problems
/// get a coarser unit (a 1,000-vehicle swarm spread over 100 km stays below it at the
/// default unit).
const CAPT_MAX_TOTAL_UNITS: f64 = 1e17;

/// Most vehicles whose CAPT assignment is solved by `pathfinding`'s Kuhn-Munkres on a cost
/// matrix; larger problems use [`min_cost_assignment`] with costs computed on the fly (no
/// `n^2` matrix: at 1,000 vehicles the Hungarian method took seconds per placement, and its
/// matrix 8 MB). Both are exact; on ties they may pick different optimal permutations, so the
/// small problems keep the solver they were tuned with.
pub const CAPT_MATRIX_MAX_VEHICLES: usize = 64;

/// The CAPT assignment: the slot of each vehicle minimising the sum over vehicles of the
/// squared distance from its start position to its slot position (Turpin, Michael and Kumar
/// 2014): by Kuhn-Munkres up to [`CAPT_MATRIX_MAX_VEHICLES`] vehicles, by the shortest
/// augmenting paths of [`min_cost_assignment`] above, both exact on the same integer costs.
/// `starts` and `slots` are `(x, y)` in metres, one per vehicle and one per slot. Returns
/// `None` when the counts differ or a coordinate is not finite. Deterministic.
pub fn capt_assignment(starts: &[[f64; 2]], slots: &[[f64; 2]]) -> Option<Vec<usize>> {
    let n = starts.len();
    if slots.len() != n || starts.iter().chain(slots).flatten().any(|c| !c.is_finite()) {
        return None;
    }
    if n == 0 {
        return Some(Vec::new());
    }
    // The optimum does not change when the slots are translated (the cross term of the
    // translation sums to the same value for every permutation): the large problems take the
    // slots with their centroid moved onto the starts', which keeps the costs small and makes
    // each slot's nearest start a good first guess of the solver.
    let centroid = |set: &[[f64; 2]]| {
        let (sx, sy) = set.iter().fold((0.0, 0.0), |(x, y), p| (x + p[0], y + p[1]));
        [sx / n as f64, sy / n as f64]
    };
    let shift = if n > CAPT_MATRIX_MAX_VEHICLES {
        let (a, b) = (centroid(starts), centroid(slots));
        [a[0] - b[0], a[1] - b[1]]
    } else {
        [0.0, 0.0]
    };
    let squared = |a: &[f64; 2], b: &[f64; 2]| {
        let (dx, dy) = (b[0] + shift[0] - a[0], b[1] + shift[1] - a[1]);
        dx * dx + dy * dy
    };
    // The largest squared distance is at most the squared sum of the two sets' extents.
    let extent = |set: &[[f64; 2]], offset: [f64; 2]| {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in set {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d] + offset[d]);
                hi[d] = hi[d].max(p[d] + offset[d]);
            }
        }
        (lo, hi)
    };
    let ((lo_a, hi_a), (lo_b, hi_b)) = (extent(starts, [0.0; 2]), extent(slots, shift));
    let span = |d: usize| hi_a[d].max(hi_b[d]) - lo_a[d].min(lo_b[d]);
    let largest = span(0) * span(0) + span(1) * span(1);
    let unit = CAPT_COST_UNIT_M2.max(largest * n as f64 / CAPT_MAX_TOTAL_UNITS);
    let per_unit = 1.0 / unit;
    // Rounded half up to whole units (non-negative, below 2^53: the cast is exact).
    let cost = |i: usize, j: usize| (squared(&starts[i], &slots[j]) * per_unit + 0.5) as i64;
    if n > CAPT_MATRIX_MAX_VEHICLES {
        return min_cost_assignment(n, cost);
    }
    let costs: Vec<i64> = (0..n).flat_map(|i| (0..n).map(move |j| cost(i, j))).collect();
    let matrix = Matrix::from_vec(n, n, costs).ok()?;
    let (_, assignment) = kuhn_munkres_min(&matrix);
    Some(assignment)
}

/// The column of each row minimising the total of the integer costs `cost(row, col)` of an
/// `n x n` linear assignment problem, exactly: successive shortest augmenting paths with dual
/// potentials (the Jonker-Volgenant scheme as Crouse 2016 states it, "On implementing 2D
/// rectangular assignment algorithms", IEEE Trans. Aerosp. Electron. Syst. 52(4)), O(n^3) in
/// the worst case and O(n) memory: `cost` is called as needed, no matrix is stored. `None`
/// when a sum of costs and potentials would overflow (costs must stay below about
/// `i64::MAX / (4 n)`). Deterministic: ties go to the lower column index in the scan order.
pub fn min_cost_assignment(n: usize, cost: impl Fn(usize, usize) -> i64) -> Option<Vec<usize>> {
    const NONE: usize = usize::MAX;
    let mut u = vec![0i64; n];
    let mut v = vec![0i64; n];
    let mut col_of_row = vec![NONE; n];
    let mut row_of_col = vec![NONE; n];
    let mut shortest = vec![i64::MAX; n];
    let mut path = vec![NONE; n];
    let mut row_seen = vec![false; n];
    let mut col_seen = vec![false; n];
    let mut remaining: Vec<usize> = Vec::with_capacity(n);
    // Column reduction (Jonker and Volgenant 1987): each column's potential is its least cost,
    // and a column goes to its cheapest row when that row is still free. The potentials are
    // feasible (no reduced cost below zero) and the matched pairs tight, which is all the
    // augmentation below needs; on a translated formation most rows are matched here.
    for j in 0..n {
        let (mut best, mut row) = (i64::MAX, 0);
        for i in 0..n {
            let c = cost(i, j);
            if c < best {
                (best, row) = (c, i);
            }
        }
        v[j] = best;
        if col_of_row[row] == NONE {
            col_of_row[row] = j;
            row_of_col[j] = row;
        }
    }
    for current in 0..n {
        if col_of_row[current] != NONE {
            continue;
        }
        shortest.fill(i64::MAX);
        path.fill(NONE);
        row_seen.fill(false);
        col_seen.fill(false);
        remaining.clear();
        remaining.extend((0..n).rev());
        let mut min_val: i64 = 0;
        let mut i = current;
        let sink = loop {
            row_seen[i] = true;
            let mut lowest = i64::MAX;
            let mut index = NONE;
            for (it, &j) in remaining.iter().enumerate() {
                let r = min_val
                    .checked_add(cost(i, j))?
                    .checked_sub(u[i])?
                    .checked_sub(v[j])?;
                if r < shortest[j] {
                    path[j] = i;
                    shortest[j] = r;
                }
                if shortest[j] < lowest || (shortest[j] == lowest && row_of_col[j] == NONE) {
                    lowest = shortest[j];
                    index = it;
                }
            }
            if index == NONE {
                return None;
            }
            min_val = lowest;
            let j = remaining.swap_remove(index);
            col_seen[j] = true;
            if row_of_col[j] == NONE {
                break j;
            }
            i = row_of_col[j];
        };
        // Dual update, then augment along the path.
        u[current] = u[current].checked_add(min_val)?;
        for r in 0..n {
            if row_seen[r] && r != current {
                u[r] = u[r].checked_add(min_val - shortest[col_of_row[r]])?;
            }
        }
        for c in 0..n {
            if col_seen[c] {
                v[c] = v[c].checked_sub(min_val - shortest[c])?;
            }
        }
        let mut j = sink;
        loop {
            let r = path[j];
            row_of_col[j] = r;
            std::mem::swap(&mut col_of_row[r], &mut j);
            if r == current {
                break;
            }
        }
    }
    Some(col_of_row)
}

/// Lowers the bottleneck of `assignment` (slot of each vehicle) by pairwise swaps: the vehicle
/// with the largest cost exchanges its slot with the vehicle for which the larger of the two
/// new costs is least, when that is below its current cost; repeated at most `max_swaps`
/// times, and stopped when no swap lowers it. `cost(vehicle, slot)` is the cost of a pair
/// (NaN for a pair that cannot be used); `lower_bound(vehicle, slot)` a cheap bound below it
/// that lets pairs be skipped without computing their cost. Returns the number of swaps made.
///
/// A local search: it does not reach the bottleneck optimum in general (the exact one is
/// [`bottleneck_assignment`]), but it starts from a conflict-avoiding assignment (CAPT) and
/// moves away from it only where the latest vehicle gains.
pub fn refine_bottleneck(
    assignment: &mut [usize],
    mut cost: impl FnMut(usize, usize) -> f64,
    lower_bound: impl Fn(usize, usize) -> f64,
    max_swaps: usize,
) -> usize {
    let n = assignment.len();
    let mut current: Vec<f64> = (0..n).map(|i| cost(i, assignment[i])).collect();
    let mut swaps = 0;
    while swaps < max_swaps {
        // The latest vehicle (NaN costs first: any usable swap is an improvement).
        let Some(b) = (0..n).max_by(|&a, &c| {
            let key = |i: usize| {
                if current[i].is_nan() {
                    f64::INFINITY
                } else {
                    current[i]
                }
            };
            key(a).total_cmp(&key(c)).then(c.cmp(&a))
        }) else {
            break;
        };
        let worst = if current[b].is_nan() {
            f64::INFINITY
        } else {
            current[b]
        };
        let mut best: Option<(usize, f64, f64, f64)> = None;
        for j in (0..n).filter(|&j| j != b) {
            let (slot_b, slot_j) = (assignment[b], assignment[j]);
            let limit = best.map_or(worst, |s| s.1);
            if lower_bound(b, slot_j) >= limit || lower_bound(j, slot_b) >= limit {
                continue;
            }
            let cb = cost(b, slot_j);
            if cb.is_nan() || cb >= limit {
                continue;
            }
            let cj = cost(j, slot_b);
            if cj.is_nan() || cj >= limit {
                continue;
            }
            best = Some((j, cb.max(cj), cb, cj));
        }
        let Some((j, _, cb, cj)) = best else {
            break;
        };
        assignment.swap(b, j);
        current[b] = cb;
        current[j] = cj;
        swaps += 1;
    }
    swaps
}

/// Sentinel of [`Matching::col_owner`]: the column is not matched yet.
const UNMATCHED: usize = usize::MAX;

/// Bits per word of the adjacency and visited sets.
const WORD_BITS: usize = u64::BITS as usize;

/// Kuhn's augmenting-path matching on a bit-set adjacency, with its buffers reused over the
/// threshold tests of [`bottleneck_assignment_row_major`] (no allocation per test).
struct Matching {
    /// Number of rows (and columns).
    n: usize,
    /// Words per row of `adjacency`.
    words: usize,
    /// Row `r`'s columns as bits: column `c` is bit `c % 64` of word `r * words + c / 64`.
    adjacency: Vec<u64>,
    /// Columns visited by the current augmenting-path search, as bits.
    seen: Vec<u64>,
    /// Row matched to each column, or [`UNMATCHED`].
    col_owner: Vec<usize>,
    /// Whether each row is matched (scratch of [`Matching::extend`]).
    matched: Vec<bool>,
}

impl Matching {
    fn new(n: usize) -> Self {
        let words = n.div_ceil(WORD_BITS);
        Matching {
            n,
            words,
            adjacency: vec![0; n * words],
            seen: vec![0; words],
            col_owner: vec![UNMATCHED; n],
            matched: vec![false; n],
        }
    }

    /// Whether a perfect matching exists on the edges `edge(row, col)`; on success
    /// `col_owner` holds it. Rows are matched in index order, each trying its free columns in
    /// increasing order.
    fn run(&mut self, edge: impl Fn(usize, usize) -> bool) -> bool {
        self.set_edges(edge);
        self.col_owner.fill(UNMATCHED);
        self.extend()
    }

    /// Replaces the edges by those for which `edge(row, col)` holds.
    fn set_edges(&mut self, edge: impl Fn(usize, usize) -> bool) {
        for r in 0..self.n {
            for w in 0..self.words {
                let first = w * WORD_BITS;
                let mut mask = 0u64;
                for bit in 0..(self.n - first).min(WORD_BITS) {
                    mask |= u64::from(edge(r, first + bit)) << bit;
                }
                self.adjacency[r * self.words + w] = mask;
            }
        }
    }

    /// Extends the matching in `col_owner` (which must use edges of the current set only) by
    /// augmenting paths from each unmatched row in index order; whether it became perfect.
    /// Stops at the first row that cannot be matched: by Berge's theorem no perfect matching
    /// exists then (a perfect matching would leave an augmenting path from that row).
    fn extend(&mut self) -> bool {
        self.matched.fill(false);
        for &owner in &self.col_owner {
            if owner != UNMATCHED {
                self.matched[owner] = true;
            }
        }
        for r in 0..self.n {
            if self.matched[r] {
                continue;
            }
            self.seen.fill(0);
            if !self.augment(r) {
                return false;
            }
        }
        true
    }

    /// Looks for an augmenting path from row `r` through unvisited columns, in increasing
    /// column order (the columns a recursive call visits are skipped afterwards, as in a scan
    /// of an adjacency list that checks the visited flag of each column it reaches).
    fn augment(&mut self, r: usize) -> bool {
        for w in 0..self.words {
            loop {
                let free = self.adjacency[r * self.words + w] & !self.seen[w];
                if free == 0 {
                    break;
                }
                let bit = free.trailing_zeros() as usize;
                self.seen[w] |= 1 << bit;
                let c = w * WORD_BITS + bit;
                let owner = self.col_owner[c];
                if owner == UNMATCHED || self.augment(owner) {
                    self.col_owner[c] = r;
                    return true;
                }
            }
        }
        false
    }

    /// The column of each row of the last successful [`Matching::run`].
    fn row_cols(&self) -> Vec<usize> {
        let mut row_col = vec![0; self.n];
        for (c, &owner) in self.col_owner.iter().enumerate() {
            row_col[owner] = c;
        }
        row_col
    }
}

/// The largest cost of the assignment that completes the partial matching `col_owner` (row
/// of each column, or [`UNMATCHED`]) by giving each unmatched row, in order, its cheapest
/// free column; `None` when a row finds only NaN costs among the free columns.
fn greedy_completion_cost(n: usize, cost: &[f64], col_owner: &[usize]) -> Option<f64> {
    let mut taken: Vec<bool> = col_owner.iter().map(|&o| o != UNMATCHED).collect();
    let mut matched = vec![false; n];
    let mut largest = f64::NEG_INFINITY;
    for (c, &owner) in col_owner.iter().enumerate() {
        if owner != UNMATCHED {
            matched[owner] = true;
            largest = largest.max(cost[owner * n + c]);
        }
    }
    for r in (0..n).filter(|&r| !matched[r]) {
        let (c, value) = (0..n)
            .filter(|&c| !taken[c] && !cost[r * n + c].is_nan())
            .map(|c| (c, cost[r * n + c]))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        taken[c] = true;
        largest = largest.max(value);
    }
    Some(largest)
}

/// A perfect matching of `n` rows to `n` columns using only the edges for which
/// `edge(row, col)` holds, or `None` when none exists. Returns the column of each row.
/// Deterministic: rows and columns are tried in index order.
pub fn perfect_matching(n: usize, edge: impl Fn(usize, usize) -> bool) -> Option<Vec<usize>> {
    let mut m = Matching::new(n);
    m.run(edge).then(|| m.row_cols())
}

/// The bottleneck assignment of a square cost matrix (`cost[row][col]`, rows vehicles, columns
/// slots): the assignment minimising the largest assigned cost, with that cost. Exact: the
/// smallest threshold among the sorted distinct costs that admits a perfect matching. NaN
/// costs are never used. Returns `None` for a non-square matrix or when no assignment avoids
/// NaN costs.
pub fn bottleneck_assignment(cost: &[Vec<f64>]) -> Option<(Vec<usize>, f64)> {
    let n = cost.len();
    if cost.iter().any(|row| row.len() != n) {
        return None;
    }
    let flat: Vec<f64> = cost.iter().flatten().copied().collect();
    bottleneck_assignment_row_major(n, &flat)
}

/// [`bottleneck_assignment`] of the `n x n` matrix stored row after row in `cost`
/// (`cost[row * n + col]`), the form the planner fills without a vector per row. Returns
/// `None` when `cost` does not hold `n * n` entries or when no assignment avoids NaN costs.
pub fn bottleneck_assignment_row_major(n: usize, cost: &[f64]) -> Option<(Vec<usize>, f64)> {
    let threshold = bottleneck_threshold_row_major(n, cost)?;
    perfect_matching(n, |r, c| cost[r * n + c] <= threshold).map(|m| (m, threshold))
}

/// The bottleneck value of the `n x n` matrix stored row after row in `cost`: the smallest
/// cost `t` such that the entries `<= t` admit a perfect matching (the value of
/// [`bottleneck_assignment_row_major`], without building its matching). `None` as there.
///
/// Every assignment takes one entry of each row and of each column, so no threshold below
/// the largest row minimum or column minimum admits a matching: that bound is tried first,
/// then a binary search over the sorted larger costs. Each test starts from the matching left
/// by the last failed test (it uses only entries at or below every threshold still to test)
/// and only augments it, so a test costs a few augmenting paths instead of a whole matching.
pub fn bottleneck_threshold_row_major(n: usize, cost: &[f64]) -> Option<f64> {
    if cost.len() != n * n {
        return None;
    }
    if n == 0 {
        return Some(f64::NEG_INFINITY);
    }
    // The lower bound; a row or a column of NaN costs only leaves no assignment.
    let mut lower = f64::NEG_INFINITY;
    for r in 0..n {
        for line_min in [
            (0..n)
                .map(|c| cost[r * n + c])
                .filter(|c| !c.is_nan())
                .reduce(f64::min),
            (0..n)
                .map(|c| cost[c * n + r])
                .filter(|c| !c.is_nan())
                .reduce(f64::min),
        ] {
            lower = lower.max(line_min?);
        }
    }
    let mut m = Matching::new(n);
    if m.run(|r, c| cost[r * n + c] <= lower) {
        return Some(lower);
    }
    // The matching of the last failed test: valid for every larger threshold.
    let mut base = m.col_owner.clone();
    // An upper bound: the failed matching completed greedily (each unmatched row, in order,
    // takes its cheapest free column) is an assignment, whose largest cost admits.
    let upper = greedy_completion_cost(n, cost, &base);
    let mut admits = |threshold: f64| {
        m.set_edges(|r, c| cost[r * n + c] <= threshold);
        m.col_owner.clone_from(&base);
        let ok = m.extend();
        if !ok {
            base.clone_from(&m.col_owner);
        }
        ok
    };
    let mut values: Vec<f64> = cost
        .iter()
        .copied()
        .filter(|&c| c > lower && upper.is_none_or(|u| c <= u))
        .collect();
    values.sort_unstable_by(f64::total_cmp);
    values.dedup();
    if values.is_empty() {
        return None;
    }
    // Smallest index whose threshold admits a matching (admission is monotone in the
    // threshold); the largest value admits (it is the greedy assignment's cost, or without
    // one the largest cost, which admits unless NaN costs block every assignment). Every test
    // after a failure is at a larger threshold than the failure's, so `base` stays valid.
    let (mut lo, mut hi) = (0usize, values.len() - 1);
    if upper.is_none() && !admits(values[hi]) {
        return None;
    }
    while lo < hi {
        let mid = (lo + hi) / 2;
        if admits(values[mid]) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    Some(values[lo])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capt_of_large_swarms_reaches_the_kuhn_munkres_optimum() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for case in 0..6 {
            let n = CAPT_MATRIX_MAX_VEHICLES + 1 + 20 * case;
            let mut pt =
                |span: f64, off: f64| [rng.random_range(0.0..span) + off, rng.random_range(0.0..span)];
            let starts: Vec<[f64; 2]> = (0..n).map(|_| pt(3000.0, 0.0)).collect();
            let slots: Vec<[f64; 2]> = (0..n).map(|_| pt(2000.0, 5000.0)).collect();
            let total = |a: &[usize]| -> f64 {
                (0..n)
                    .map(|i| {
                        let (dx, dy) = (slots[a[i]][0] - starts[i][0], slots[a[i]][1] - starts[i][1]);
                        dx * dx + dy * dy
                    })
                    .sum()
            };
            let a = capt_assignment(&starts, &slots).unwrap();
            // The reference: Kuhn-Munkres on the matrix of the untranslated costs.
            let costs: Vec<i64> = (0..n)
                .flat_map(|i| {
                    let (starts, slots) = (&starts, &slots);
                    (0..n).map(move |j| {
                        let (dx, dy) = (slots[j][0] - starts[i][0], slots[j][1] - starts[i][1]);
                        ((dx * dx + dy * dy) / CAPT_COST_UNIT_M2).round() as i64
                    })
                })
                .collect();
            let (_, reference) = kuhn_munkres_min(&Matrix::from_vec(n, n, costs).unwrap());
            // Equal up to the rounding of each cost to the unit.
            let tolerance = n as f64 * CAPT_COST_UNIT_M2;
            assert!(
                (total(&a) - total(&reference)).abs() <= tolerance,
                "n = {n}: {} vs {}",
                total(&a),
                total(&reference)
            );
        }
    }

    #[test]
    fn shortest_augmenting_paths_reach_the_kuhn_munkres_optimum() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for case in 0..60 {
            let n = 1 + case % 40;
            // Small integer costs (many ties) on even cases, squared distances on odd ones.
            let costs: Vec<i64> = if case % 2 == 0 {
                (0..n * n).map(|_| rng.random_range(0..6)).collect()
            } else {
                let pts: Vec<[f64; 4]> = (0..n)
                    .map(|_| std::array::from_fn(|_| rng.random_range(-1000.0..1000.0)))
                    .collect();
                (0..n)
                    .flat_map(|i| {
                        let pts = &pts;
                        (0..n).map(move |j| {
                            let (dx, dy) = (pts[i][0] - pts[j][2], pts[i][1] - pts[j][3]);
                            (dx * dx + dy * dy).round() as i64
                        })
                    })
                    .collect()
            };
            let a = min_cost_assignment(n, |i, j| costs[i * n + j]).unwrap();
            let mut seen = vec![false; n];
            for &c in &a {
                assert!(!seen[c], "case {case}: a permutation");
                seen[c] = true;
            }
            let total: i64 = (0..n).map(|i| costs[i * n + a[i]]).sum();
            let matrix = Matrix::from_vec(n, n, costs.clone()).unwrap();
            let (reference, _) = kuhn_munkres_min(&matrix);
            assert_eq!(total, reference, "case {case}, n = {n}");
        }
    }
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn permutations(n: usize) -> Vec<Vec<usize>> {
        if n == 0 {
            return vec![Vec::new()];
        }
        let mut out = Vec::new();
        for p in permutations(n - 1) {
            for pos in 0..=p.len() {
                let mut q = p.clone();
                q.insert(pos, n - 1);
                out.push(q);
            }
        }
        out
    }

    #[test]
    fn bottleneck_matches_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for n in 1..=6 {
            for _ in 0..30 {
                // Integer costs create many ties, the hard case for a threshold search.
                let cost: Vec<Vec<f64>> = (0..n)
                    .map(|_| (0..n).map(|_| f64::from(rng.random_range(0..20))).collect())
                    .collect();
                let brute = permutations(n)
                    .iter()
                    .map(|p| (0..n).map(|r| cost[r][p[r]]).fold(f64::NEG_INFINITY, f64::max))
                    .fold(f64::INFINITY, f64::min);
                let (assign, value) = bottleneck_assignment(&cost).unwrap();
                assert_eq!(value, brute, "n = {n}, cost = {cost:?}");
                let mut cols = assign.clone();
                cols.sort_unstable();
                assert_eq!(cols, (0..n).collect::<Vec<_>>(), "a permutation");
                let achieved = (0..n)
                    .map(|r| cost[r][assign[r]])
                    .fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(achieved, value);
            }
        }
    }

    #[test]
    fn row_major_with_nan_costs_matches_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut none_seen = 0;
        for n in 1..=6 {
            for _ in 0..60 {
                // Tied integer costs, a quarter of them NaN (pairs without a path).
                let cost: Vec<f64> = (0..n * n)
                    .map(|_| {
                        if rng.random_range(0..4) == 0 {
                            f64::NAN
                        } else {
                            f64::from(rng.random_range(0..20))
                        }
                    })
                    .collect();
                let brute = permutations(n)
                    .iter()
                    .filter(|p| (0..n).all(|r| !cost[r * n + p[r]].is_nan()))
                    .map(|p| {
                        (0..n)
                            .map(|r| cost[r * n + p[r]])
                            .fold(f64::NEG_INFINITY, f64::max)
                    })
                    .reduce(f64::min);
                let threshold = bottleneck_threshold_row_major(n, &cost);
                assert_eq!(threshold, brute, "n = {n}, cost = {cost:?}");
                match bottleneck_assignment_row_major(n, &cost) {
                    None => {
                        assert!(brute.is_none());
                        none_seen += 1;
                    }
                    Some((assign, value)) => {
                        assert_eq!(Some(value), brute);
                        let achieved = (0..n)
                            .map(|r| cost[r * n + assign[r]])
                            .fold(f64::NEG_INFINITY, f64::max);
                        assert_eq!(achieved, value, "the matching reaches the bottleneck");
                    }
                }
            }
        }
        assert!(none_seen > 0, "the NaN-blocked case must be exercised");
    }

    /// Sum of squared distances of an assignment.
    fn squared_sum(starts: &[[f64; 2]], slots: &[[f64; 2]], assign: &[usize]) -> f64 {
        starts
            .iter()
            .zip(assign)
            .map(|(a, &j)| {
                let (dx, dy) = (slots[j][0] - a[0], slots[j][1] - a[1]);
                dx * dx + dy * dy
            })
            .sum()
    }

    #[test]
    fn capt_matches_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for n in 1..=7 {
            for _ in 0..20 {
                let mut point = || {
                    [
                        rng.random_range(-2000.0..2000.0),
                        rng.random_range(-2000.0..2000.0),
                    ]
                };
                let starts: Vec<[f64; 2]> = (0..n).map(|_| point()).collect();
                let slots: Vec<[f64; 2]> = (0..n).map(|_| point()).collect();
                let assign = capt_assignment(&starts, &slots).unwrap();
                let mut cols = assign.clone();
                cols.sort_unstable();
                assert_eq!(cols, (0..n).collect::<Vec<_>>(), "a permutation");
                let brute = permutations(n)
                    .iter()
                    .map(|p| squared_sum(&starts, &slots, p))
                    .fold(f64::INFINITY, f64::min);
                // Optimal up to the rounding of each cost to CAPT_COST_UNIT_M2.
                let got = squared_sum(&starts, &slots, &assign);
                assert!(
                    got <= brute + n as f64 * CAPT_COST_UNIT_M2,
                    "{got} vs brute {brute}"
                );
            }
        }
    }

    #[test]
    fn capt_of_a_translated_line_is_the_translation() {
        // Straight-line motions of a translated formation: the translation itself, no crossing.
        let starts: Vec<[f64; 2]> = (0..30).map(|k| [k as f64 * 190.0, 0.0]).collect();
        let slots: Vec<[f64; 2]> = starts.iter().rev().map(|p| [p[0] + 500.0, 3000.0]).collect();
        let assign = capt_assignment(&starts, &slots).unwrap();
        for (i, &j) in assign.iter().enumerate() {
            assert_eq!(j, 29 - i);
        }
    }

    #[test]
    fn capt_rejects_bad_input() {
        assert!(capt_assignment(&[[0.0, 0.0]], &[]).is_none());
        assert!(capt_assignment(&[[f64::NAN, 0.0]], &[[0.0, 0.0]]).is_none());
        assert_eq!(capt_assignment(&[], &[]), Some(vec![]));
    }

    #[test]
    fn bottleneck_refinement_never_raises_the_bottleneck_and_stops_at_a_local_optimum() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for n in 2..=8 {
            for _ in 0..30 {
                let cost: Vec<f64> = (0..n * n).map(|_| rng.random_range(0.0..100.0)).collect();
                let c = |i: usize, j: usize| cost[i * n + j];
                let bottleneck = |a: &[usize]| (0..n).map(|i| c(i, a[i])).fold(0.0, f64::max);
                let mut assign: Vec<usize> = (0..n).collect();
                let before = bottleneck(&assign);
                let swaps = refine_bottleneck(&mut assign, c, |_, _| 0.0, 100);
                let after = bottleneck(&assign);
                assert!(after <= before);
                if after < before {
                    assert!(swaps > 0);
                }
                let mut cols = assign.clone();
                cols.sort_unstable();
                assert_eq!(cols, (0..n).collect::<Vec<_>>(), "a permutation");
                // Local optimum: no swap of the latest vehicle lowers its cost below `after`
                // with both new costs.
                let b = (0..n)
                    .max_by(|&x, &y| c(x, assign[x]).total_cmp(&c(y, assign[y])))
                    .unwrap();
                for j in (0..n).filter(|&j| j != b) {
                    let worst = c(b, assign[j]).max(c(j, assign[b]));
                    assert!(worst >= after, "swap {b}<->{j} would lower {after} to {worst}");
                }
                // Never below the exact bottleneck.
                let exact = bottleneck_assignment(
                    &(0..n)
                        .map(|i| (0..n).map(|j| c(i, j)).collect())
                        .collect::<Vec<_>>(),
                )
                .unwrap()
                .1;
                assert!(after >= exact);
            }
        }
    }

    #[test]
    fn bottleneck_refinement_respects_its_bound_and_skips_nan_pairs() {
        // Vehicle 0 is late at slot 0 (cost 10); the pair (1, 0) is unusable, so it swaps with
        // vehicle 2 (costs 2 and 3); vehicle 1 (cost 5) is then the latest and swaps with
        // vehicle 0 (costs 1 and 1); vehicle 2 (cost 3) has no better swap.
        let cost = [
            10.0,
            1.0,
            2.0, //
            f64::NAN,
            5.0,
            1.0, //
            3.0,
            9.0,
            4.0,
        ];
        let c = |i: usize, j: usize| cost[i * 3 + j];
        let mut assign = vec![0, 1, 2];
        assert_eq!(refine_bottleneck(&mut assign, c, |_, _| 0.0, 0), 0, "max_swaps 0");
        assert_eq!(assign, vec![0, 1, 2]);
        assert_eq!(refine_bottleneck(&mut assign, c, |_, _| 0.0, 1), 1);
        assert_eq!(assign, vec![2, 1, 0]);
        let mut assign = vec![0, 1, 2];
        assert_eq!(refine_bottleneck(&mut assign, c, |_, _| 0.0, 10), 2);
        assert_eq!(assign, vec![1, 2, 0]);
        // A lower bound at or above the current bottleneck prunes every pair.
        let mut assign = vec![0, 1, 2];
        assert_eq!(refine_bottleneck(&mut assign, c, |_, _| 100.0, 10), 0);
    }

    #[test]
    fn matching_fails_without_enough_edges() {
        // Rows 0 and 1 both only reach column 0.
        assert!(perfect_matching(2, |_, c| c == 0).is_none());
        assert_eq!(perfect_matching(2, |r, c| r != c), Some(vec![1, 0]));
    }

    #[test]
    fn non_square_is_rejected() {
        assert!(bottleneck_assignment(&[vec![1.0, 2.0]]).is_none());
    }
}
