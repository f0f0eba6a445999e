//! `--shard K/N`: the share of a sweep's problems that one machine runs. Problem `i` (0-based,
//! in the sweep's fixed order) belongs to shard `i mod N + 1`, so the N shards partition the
//! problems whatever N is.

use crate::error::BenchError;
use std::str::FromStr;

/// Shard `index` of `count` (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which share, `1..=count`.
    pub index: usize,
    /// How many shares.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether problem `i` belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count + 1 == self.index
    }
}

impl FromStr for Shard {
    type Err = BenchError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || BenchError::invalid("shard", s, "must be K/N with 1 <= K <= N, e.g. 2/4");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_problems() {
        for n in 1..6 {
            for i in 0..50 {
                let owners = (1..=n)
                    .filter(|&k| Shard { index: k, count: n }.contains(i))
                    .count();
                assert_eq!(owners, 1, "problem {i} with {n} shards");
            }
        }
    }

    #[test]
    fn parses_k_over_n_and_rejects_the_rest() {
        assert_eq!("2/4".parse::<Shard>().unwrap(), Shard { index: 2, count: 4 });
        for bad in ["0/4", "5/4", "2", "a/b", "1/0", ""] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.to_string().contains("shard"), "{bad}: {e}");
        }
    }
}
