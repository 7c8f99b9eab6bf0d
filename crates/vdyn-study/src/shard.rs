//! A shard of a study: the `K`-th of `N` deterministic parts of its scenarios, computed by
//! one machine (a Slurm array task) into the shared study directory with a journal of its
//! own.
//!
//! Scenario `i` of the canonical order (0-based) belongs to shard `i mod N + 1`: round robin,
//! so that every shard gets a like share of the speeds (whose record lengths differ
//! fivefold) and of the models. The assignment depends on nothing but the configuration and
//! `N`, so every machine agrees on it without talking to the others.

use std::fmt;
use std::str::FromStr;

use vdyn_sim::ConfigError;

/// The `index`-th of `count` parts of a study (`1 ≤ index ≤ count`), written `K/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Shard `index` of `count`; refused unless `1 ≤ index ≤ count`.
    pub fn new(index: usize, count: usize) -> Result<Self, ConfigError> {
        if count == 0 || index == 0 || index > count {
            return Err(ConfigError::BadShard(format!(
                "{index}/{count}: the shard K/N needs 1 ≤ K ≤ N"
            )));
        }
        Ok(Shard { index, count })
    }

    /// Its number `K`, from 1.
    pub fn index(self) -> usize {
        self.index
    }

    /// The number of shards `N`.
    pub fn count(self) -> usize {
        self.count
    }

    /// True when scenario `position` (0-based, canonical order) is this shard's.
    pub fn owns(self, position: usize) -> bool {
        position % self.count + 1 == self.index
    }

    /// The file stem of its journal and lock in the study directory's `shards/` folder:
    /// `K-of-N`.
    pub fn stem(self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ConfigError;

    /// Parses `K/N`, e.g. `3/8`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            ConfigError::BadShard(format!(
                "`{s}` is not a shard: write K/N with whole numbers 1 ≤ K ≤ N, e.g. 3/8"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_split_the_scenarios_round_robin() {
        let s: Shard = "2/3".parse().unwrap();
        assert_eq!((s.index(), s.count(), s.to_string()), (2, 3, "2/3".into()));
        assert_eq!(s.stem(), "2-of-3");
        let owned: Vec<usize> = (0..8).filter(|&i| s.owns(i)).collect();
        assert_eq!(owned, [1, 4, 7]);
        // Every scenario has exactly one shard.
        for i in 0..50 {
            let owners = (1..=4)
                .filter(|&k| Shard::new(k, 4).unwrap().owns(i))
                .count();
            assert_eq!(owners, 1);
        }
        for bad in ["0/3", "4/3", "1/0", "3", "a/b", "-1/2", "1/2/3", ""] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains("K/N") || e.contains("K ≤ N"), "{bad}: {e}");
        }
    }
}
