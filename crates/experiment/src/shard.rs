//! Shards: the K-th of N deterministic, balanced slices of a plan's poses, so that one
//! experiment can run as N independent tasks (a Slurm job array) and be merged afterwards.
//!
//! The plan's poses are numbered in plan order (robots, then pose sets, then poses) from 0 to
//! `T − 1`; shard `K` of `N` (1-based) takes the global indices `⌊(K−1)·T/N⌋ ..
//! ⌊K·T/N⌋`. A trajectory pose set is never split (its continuity statistics and warm starts
//! follow the samples in order): the shard whose range holds its first sample takes all of it,
//! and the others skip it. Every pose therefore belongs to exactly one shard, and the shards in
//! order visit the poses in plan order.

use crate::Plan;
use std::ops::Range;

/// The `index`-th (1-based) of `count` shards of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based position, `1 ..= count`.
    pub index: usize,
    /// Number of shards, at least 1.
    pub count: usize,
}

/// Why a shard specification was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not `K/N` with integers.
    #[error("`{0}` is not a shard: expected K/N with 1 <= K <= N, for example 3/16")]
    Syntax(String),
    /// K outside `1..=N`, or N zero.
    #[error("shard {index}/{count}: K must be between 1 and N (shards are numbered from 1)")]
    OutOfRange {
        /// K.
        index: usize,
        /// N.
        count: usize,
    },
}

impl Shard {
    /// The shard `index` of `count`, checked.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 || index == 0 || index > count {
            return Err(ShardError::OutOfRange { index, count });
        }
        Ok(Shard { index, count })
    }

    /// Parses `K/N`.
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let syntax = || ShardError::Syntax(text.chars().take(100).collect());
        let (k, n) = text.split_once('/').ok_or_else(syntax)?;
        let k: usize = k.trim().parse().map_err(|_| syntax())?;
        let n: usize = n.trim().parse().map_err(|_| syntax())?;
        Shard::new(k, n)
    }

    /// The shard's folder name, `K-of-N`.
    pub fn folder_name(&self) -> String {
        cablebench_results::shard_folder_name(self.index, self.count)
    }

    /// The global pose indices `[start, end)` of this shard among `total` poses.
    fn global_range(&self, total: usize) -> Range<usize> {
        let at = |k: usize| ((k as u128 * total as u128) / self.count as u128) as usize;
        at(self.index - 1)..at(self.index)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Plan {
    /// Per block ([`Plan::blocks`]: robot × pose set, in plan order), the poses of the set
    /// that `shard` runs (an empty range for none); `None` runs every pose.
    pub fn shard_ranges(&self, shard: Option<Shard>) -> Vec<Range<usize>> {
        let total = self.pose_count();
        let mine = shard.map_or(0..total, |s| s.global_range(total));
        let mut ranges = Vec::with_capacity(self.robots.len() * self.pose_sets.len());
        let mut offset = 0usize;
        for (_, set) in self.blocks() {
            let len = set.poses.len();
            let block = offset..offset + len;
            let range = if set.trajectory.is_some() {
                // Whole, in the shard that holds its first sample.
                if len > 0 && mine.contains(&block.start) {
                    0..len
                } else {
                    0..0
                }
            } else {
                let start = mine.start.clamp(block.start, block.end);
                let end = mine.end.clamp(block.start, block.end);
                start - offset..end - offset
            };
            ranges.push(range);
            offset += len;
        }
        ranges
    }

    /// Poses `shard` runs (all of them for `None`).
    pub fn shard_pose_count(&self, shard: Option<Shard>) -> usize {
        self.shard_ranges(shard).iter().map(|r| r.len()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsing_accepts_k_of_n_and_refuses_the_rest() {
        assert_eq!(
            Shard::parse("3/16"),
            Ok(Shard {
                index: 3,
                count: 16
            })
        );
        assert_eq!(Shard::parse(" 1 / 1 "), Ok(Shard { index: 1, count: 1 }));
        for bad in ["", "3", "a/b", "3/", "/4", "-1/4", "1/2/3"] {
            assert!(
                matches!(Shard::parse(bad), Err(ShardError::Syntax(_))),
                "{bad}"
            );
        }
        for bad in ["0/4", "5/4", "0/0", "1/0"] {
            assert!(
                matches!(Shard::parse(bad), Err(ShardError::OutOfRange { .. })),
                "{bad}"
            );
        }
        assert_eq!(Shard::new(2, 5).unwrap().folder_name(), "2-of-5");
    }

    #[test]
    fn global_ranges_tile_the_poses_and_differ_by_at_most_one() {
        for total in [0usize, 1, 7, 100, 101, 4096 * 3 + 5] {
            for count in [1usize, 2, 3, 4, 7, 16, 200] {
                let ranges: Vec<_> = (1..=count)
                    .map(|k| Shard::new(k, count).unwrap().global_range(total))
                    .collect();
                assert_eq!(ranges[0].start, 0);
                assert_eq!(ranges[count - 1].end, total);
                for w in ranges.windows(2) {
                    assert_eq!(w[0].end, w[1].start);
                }
                let sizes: Vec<usize> = ranges.iter().map(|r| r.len()).collect();
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1, "{total} in {count}: {sizes:?}");
            }
        }
    }
}
