//! Slot assignment: which vehicle takes which slot.
//!
//! The forming time is a maximum over vehicles (MODEL.md (13)), so the assignment that
//! minimises it is a bottleneck assignment: minimise the largest cost of an assigned
//! (vehicle, slot) pair. Solved exactly by a threshold search over the sorted costs with a
//! bipartite perfect matching (augmenting paths, Kuhn 1955) as the feasibility test.

/// A perfect matching of `n` rows to `n` columns using only the edges for which
/// `edge(row, col)` holds, or `None` when none exists. Returns the column of each row.
/// Deterministic: rows and columns are tried in index order.
pub fn perfect_matching(n: usize, edge: impl Fn(usize, usize) -> bool) -> Option<Vec<usize>> {
    // col_owner[c] = row matched to column c.
    let mut col_owner: Vec<Option<usize>> = vec![None; n];
    let adjacency: Vec<Vec<usize>> = (0..n).map(|r| (0..n).filter(|&c| edge(r, c)).collect()).collect();
    fn augment(
        r: usize,
        adjacency: &[Vec<usize>],
        seen: &mut [bool],
        col_owner: &mut [Option<usize>],
    ) -> bool {
        for &c in &adjacency[r] {
            if seen[c] {
                continue;
            }
            seen[c] = true;
            let free = match col_owner[c] {
                None => true,
                Some(other) => augment(other, adjacency, seen, col_owner),
            };
            if free {
                col_owner[c] = Some(r);
                return true;
            }
        }
        false
    }
    for r in 0..n {
        let mut seen = vec![false; n];
        if !augment(r, &adjacency, &mut seen, &mut col_owner) {
            return None;
        }
    }
    let mut row_col = vec![0; n];
    for (c, owner) in col_owner.iter().enumerate() {
        row_col[owner.expect("a perfect matching covers every column")] = c;
    }
    Some(row_col)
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
    if n == 0 {
        return Some((Vec::new(), f64::NEG_INFINITY));
    }
    let mut values: Vec<f64> = cost.iter().flatten().copied().filter(|c| !c.is_nan()).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    let admits = |threshold: f64| perfect_matching(n, |r, c| cost[r][c] <= threshold);
    if values.is_empty() {
        return None;
    }
    // Smallest index whose threshold admits a matching (admission is monotone in the
    // threshold); the largest value admits unless NaN costs block every assignment.
    let (mut lo, mut hi) = (0usize, values.len() - 1);
    admits(values[hi])?;
    while lo < hi {
        let mid = (lo + hi) / 2;
        if admits(values[mid]).is_some() {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    let threshold = values[lo];
    admits(threshold).map(|m| (m, threshold))
}

#[cfg(test)]
mod tests {
    use super::*;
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
