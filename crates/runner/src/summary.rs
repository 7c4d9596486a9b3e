//! `summary.parquet`: per robot × pose set × method, accumulated batch by batch in bounded
//! memory (timings and iterations in log-bucket histograms, exact below 64), with one typed,
//! nullable column per parameter name of the plan's families. Column names come from
//! `cablebench_results::summary`.

use crate::exact_sum::ExactSum;
use crate::execute::{Batch, RowStatus};
use crate::quantiles::Quantiles;
use cablebench_experiment::Plan;
use cablebench_results::frame::{summary_frame, ContractError};
use cablebench_results::summary::{
    self as col, Balance, Continuity as SummaryContinuity, Layout, MuStatistics, SummaryRow,
    WarmTimes,
};
use cablebench_results::{ParamRecord, Role};
use cablebench_tda::{ParamKind, ParamValue};
use polars::prelude::*;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Sub-buckets per power of two of [`LogHistogram`]: the midpoint of a bucket is within
/// `0.5 / 64` of any value in it (`cablebench_results::TIME_QUANTILE_RELATIVE_ERROR`).
const SUB_BUCKETS: u64 = 64;

/// A histogram of non-negative integers with exact buckets below 64 and 64 buckets per power
/// of two above: quantiles within 0.79 % relative error in at most 3,776 counters.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SparseCounts", into = "SparseCounts")]
pub struct LogHistogram {
    counts: Vec<u64>,
    total: u64,
}

/// A [`LogHistogram`] as stored in a shard's tallies: `(bucket, count)` of its non-empty
/// buckets.
#[derive(Serialize, Deserialize)]
struct SparseCounts(Vec<(usize, u64)>);

impl From<LogHistogram> for SparseCounts {
    fn from(h: LogHistogram) -> Self {
        SparseCounts(
            h.counts
                .iter()
                .enumerate()
                .filter(|(_, &c)| c > 0)
                .map(|(b, &c)| (b, c))
                .collect(),
        )
    }
}

impl TryFrom<SparseCounts> for LogHistogram {
    type Error = String;

    fn try_from(sparse: SparseCounts) -> Result<Self, String> {
        let mut h = LogHistogram::default();
        for (b, c) in sparse.0 {
            // Bucket indices come from a file: bounded by the largest bucket of a u64.
            let b = b.min(LogHistogram::bucket(u64::MAX));
            if b >= h.counts.len() {
                h.counts.resize(b + 1, 0);
            }
            // Counts come from a file too: a sum past u64 is corrupt, never wrapped.
            let overflow = || "a histogram's counts overflow".to_string();
            h.counts[b] = h.counts[b].checked_add(c).ok_or_else(overflow)?;
            h.total = h.total.checked_add(c).ok_or_else(overflow)?;
        }
        Ok(h)
    }
}

impl LogHistogram {
    fn bucket(v: u64) -> usize {
        if v < SUB_BUCKETS {
            return v as usize;
        }
        let e = 63 - v.leading_zeros() as u64; // ≥ 6
        let sub = (v >> (e - 6)) & (SUB_BUCKETS - 1);
        (SUB_BUCKETS + (e - 6) * SUB_BUCKETS + sub) as usize
    }

    /// The midpoint of bucket `b`.
    fn representative(b: usize) -> f64 {
        let b = b as u64;
        if b < SUB_BUCKETS {
            return b as f64;
        }
        let (e, sub) = ((b - SUB_BUCKETS) / SUB_BUCKETS + 6, b % SUB_BUCKETS);
        ((SUB_BUCKETS + sub) as f64 + 0.5) * (1u64 << (e - 6)) as f64
    }

    /// Counts one value.
    pub fn add(&mut self, v: u64) {
        let b = Self::bucket(v);
        if b >= self.counts.len() {
            self.counts.resize(b + 1, 0);
        }
        self.counts[b] += 1;
        self.total += 1;
    }

    /// Adds every count of `other`: the histogram of the union of both value sets.
    pub fn merge(&mut self, other: &LogHistogram) {
        if other.counts.len() > self.counts.len() {
            self.counts.resize(other.counts.len(), 0);
        }
        for (mine, theirs) in self.counts.iter_mut().zip(&other.counts) {
            *mine += theirs;
        }
        self.total += other.total;
    }

    /// The value of rank `⌊q · (count − 1)⌋` (0-based, ascending), to within the bucket
    /// precision; NaN when empty.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.total == 0 {
            return f64::NAN;
        }
        let rank = (q.clamp(0.0, 1.0) * (self.total - 1) as f64).floor() as u64;
        let mut seen = 0;
        for (b, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen > rank {
                return Self::representative(b);
            }
        }
        f64::NAN
    }
}

/// Per robot × pose set × method. Every field merges exactly (counts add, histograms add,
/// the μ sum is exact, output values concatenate), so the tallies of shards give the summary
/// of the whole run to the bit.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct Tally {
    poses: u64,
    admissible: u64,
    /// Admissible poses where the reference workspace holds too (`None` in state written
    /// before it: the column is then null).
    #[serde(default)]
    in_reference: Option<u64>,
    /// The exact sum of μ over the admissible rows where it is finite.
    mu_sum: ExactSum,
    /// Admissible rows without a finite μ (rows without tensions): the mean μ is then
    /// undefined.
    mu_undefined: u64,
    /// μ over the admissible rows where it is finite.
    mu: Quantiles,
    /// The limit margin and the tension spread over the admissible rows with tensions (empty
    /// in state written before them: the columns are then null).
    #[serde(default)]
    limit_margin: Quantiles,
    #[serde(default)]
    tension_spread: Quantiles,
    times: LogHistogram,
    max_ns: u64,
    /// Iterations: exact below 64, within the histogram's precision above.
    iterations: LogHistogram,
    max_iterations: u32,
    statuses: [u64; RowStatus::COUNT],
    /// Per output column of the layout: its non-null values.
    outputs: Vec<Quantiles>,
    /// Per output column: the exact sum of those values, for their mean (empty in state
    /// written before it: no mean).
    #[serde(default)]
    output_sums: Vec<ExactSum>,
    /// On a grid pose set, per z level of its axis (ascending): poses and admissible poses.
    levels: Vec<[u64; 2]>,
    /// Along a trajectory: the steps between samples.
    continuity: Option<Continuity>,
    /// Warm solves: their times, the longest, and the largest gap to the cold answer.
    warm_times: LogHistogram,
    warm_max_ns: u64,
    #[serde(with = "any_float")]
    warm_gap_max: f64,
}

impl Tally {
    /// Checks a tally read from a file against the counts a run can produce: every count
    /// bounded by the poses and the histograms' totals equal to them (a row is timed and
    /// counted once, with one status), the levels adding up to the poses. A tally that fails
    /// is corrupt or edited, and is refused rather than merged into a percentage above 100.
    fn check(&self) -> Result<(), String> {
        let poses = self.poses;
        let bad = |what: String| Err(format!("{what} (the tallies are corrupt or edited)"));
        if self.admissible > poses {
            return bad(format!("{} admissible of {poses} poses", self.admissible));
        }
        if self.in_reference.is_some_and(|c| c > self.admissible) {
            return bad(format!(
                "{:?} admissible in the reference of {} admissible",
                self.in_reference, self.admissible
            ));
        }
        let statuses = self
            .statuses
            .iter()
            .try_fold(0u64, |a, &c| a.checked_add(c));
        if statuses != Some(poses) {
            return bad(format!(
                "statuses count {statuses:?} rows for {poses} poses"
            ));
        }
        if self.times.total != poses || self.iterations.total != poses {
            return bad(format!(
                "{} timed and {} iteration counts for {poses} poses",
                self.times.total, self.iterations.total
            ));
        }
        if self.mu.count().checked_add(self.mu_undefined) != Some(self.admissible) {
            return bad(format!(
                "{} μ values and {} undefined for {} admissible poses",
                self.mu.count(),
                self.mu_undefined,
                self.admissible
            ));
        }
        if self.limit_margin.count() != self.tension_spread.count()
            || self.limit_margin.count() > self.admissible
        {
            return bad(format!(
                "{} limit margins and {} tension spreads for {} admissible poses",
                self.limit_margin.count(),
                self.tension_spread.count(),
                self.admissible
            ));
        }
        if self.warm_times.total > poses || self.outputs.iter().any(|o| o.count() > poses) {
            return bad(format!(
                "more warm solves or output values than {poses} poses"
            ));
        }
        if !self.levels.is_empty() {
            let (mut all, mut admissible) = (0u64, 0u64);
            for [level_poses, level_admissible] in &self.levels {
                if level_admissible > level_poses {
                    return bad("a z level with more admissible poses than poses".into());
                }
                all = all.saturating_add(*level_poses);
                admissible = admissible.saturating_add(*level_admissible);
            }
            if (all, admissible) != (poses, self.admissible) {
                return bad(format!(
                    "z levels with {all} poses and {admissible} admissible for {poses} and {}",
                    self.admissible
                ));
            }
        }
        let balance = [&self.limit_margin, &self.tension_spread];
        for q in std::iter::once(&self.mu)
            .chain(balance)
            .chain(&self.outputs)
        {
            q.check().or_else(&bad)?;
        }
        Ok(())
    }

    /// Folds in the row of method `k` at the batch's pose `pose` (`distribution`: the method
    /// distributes tensions, so its balance is measured). The row's index is computed from
    /// both, never divided back into them: two integer divisions a row were a tenth of the fold.
    fn add_row(&mut self, context: &RowContext<'_>, (pose, k): (usize, usize), distribution: bool) {
        let rows = context.rows;
        let (count, n, width) = (context.count, context.cables, context.width);
        let first = pose * count;
        let r = first + k;
        let admissible = rows.admissible[r];
        self.poses += 1;
        let in_reference = context
            .reference
            .is_some_and(|reference| rows.admissible[first + reference]);
        if let Some(c) = &mut self.in_reference {
            *c += u64::from(admissible && in_reference);
        }
        if let Some(&level) = context.level_of_pose.get(pose) {
            self.levels[level][0] += 1;
            self.levels[level][1] += u64::from(admissible);
        }
        if admissible {
            let limits = context.limits.filter(|_| distribution);
            self.add_admissible(rows.mu[r], &rows.tensions[r * n..(r + 1) * n], limits);
        }
        let time = rows.time_ns[r];
        self.times.add(time);
        self.max_ns = self.max_ns.max(time);
        let iterations = rows.iterations[r];
        self.iterations.add(u64::from(iterations));
        self.max_iterations = self.max_iterations.max(iterations);
        self.statuses[rows.status[r].index()] += 1;
        for (o, &v) in rows.outputs[r * width..(r + 1) * width].iter().enumerate() {
            if v.is_finite() {
                self.outputs[o].add(v);
                self.output_sums[o].add(v);
            }
        }
        if let Some(c) = &mut self.continuity {
            c.add(&rows.tensions[r * n..(r + 1) * n], admissible);
        }
        if context.warm {
            self.add_warm(rows.warm_ns[r], rows.warm_gap[r]);
        }
    }

    /// Folds in an admissible row: its μ, and, for a distribution method (`limits` given), its
    /// limit margin and tension spread.
    fn add_admissible(&mut self, mu: f64, tensions: &[f64], limits: Option<CableLimits<'_>>) {
        self.admissible += 1;
        if mu.is_finite() {
            self.mu_sum.add(mu);
            self.mu.add(mu);
        } else {
            self.mu_undefined += 1;
        }
        if let Some((margin, spread)) = limits.and_then(|l| balance_of(tensions, l)) {
            self.limit_margin.add(margin);
            self.tension_spread.add(spread);
        }
    }

    /// Folds in a row's warm solve, if it had one (`ns > 0`).
    fn add_warm(&mut self, ns: u64, gap: f64) {
        if ns > 0 {
            self.warm_times.add(ns);
            self.warm_max_ns = self.warm_max_ns.max(ns);
            if !gap.is_nan() {
                self.warm_gap_max = self.warm_gap_max.max(gap);
            }
        }
    }

    /// The warm solves' statistics, where any was made.
    fn warm(&self) -> Option<WarmTimes> {
        (self.warm_max_ns > 0).then(|| WarmTimes {
            median_ns: self.warm_times.quantile(0.5),
            p99_ns: self.warm_times.quantile(0.99),
            max_ns: self.warm_max_ns as f64,
            gap_max: self.warm_gap_max,
        })
    }

    /// The balance statistics, where any row had tensions.
    fn balance(&self) -> Option<Balance> {
        (self.limit_margin.count() > 0).then(|| Balance {
            margin_min: self.limit_margin.min(),
            margin_p5: self.limit_margin.quantile(0.05),
            margin_median: self.limit_margin.median(),
            spread_median: self.tension_spread.median(),
            spread_max: self.tension_spread.max(),
        })
    }

    /// Folds `other`, the same robot × pose set × method over later poses, in.
    fn merge(&mut self, other: &Tally) -> Result<(), String> {
        if self.outputs.len() != other.outputs.len() || self.levels.len() != other.levels.len() {
            return Err("tallies with different output columns or z levels".into());
        }
        // Steps between samples follow the samples in order: a trajectory is never split.
        if self.continuity.is_some() || other.continuity.is_some() {
            return Err("a trajectory's samples in two shards".into());
        }
        self.absorb(other);
        Ok(())
    }

    /// [`Tally::merge`] of a tally known to fit: the same output columns and z levels, no
    /// trajectory on either side.
    fn absorb(&mut self, other: &Tally) {
        self.poses += other.poses;
        self.admissible += other.admissible;
        self.in_reference = self
            .in_reference
            .zip(other.in_reference)
            .map(|(a, b)| a + b);
        self.mu_sum.merge(&other.mu_sum);
        self.mu_undefined += other.mu_undefined;
        self.mu.merge(&other.mu);
        self.limit_margin.merge(&other.limit_margin);
        self.tension_spread.merge(&other.tension_spread);
        self.times.merge(&other.times);
        self.max_ns = self.max_ns.max(other.max_ns);
        self.iterations.merge(&other.iterations);
        self.max_iterations = self.max_iterations.max(other.max_iterations);
        for (mine, theirs) in self.statuses.iter_mut().zip(&other.statuses) {
            *mine += theirs;
        }
        for (mine, theirs) in self.outputs.iter_mut().zip(&other.outputs) {
            mine.merge(theirs);
        }
        if self.output_sums.len() == other.output_sums.len() {
            for (mine, theirs) in self.output_sums.iter_mut().zip(&other.output_sums) {
                mine.merge(theirs);
            }
        } else {
            // A shard without sums (older state): the merged tally has no mean.
            self.output_sums.clear();
        }
        for (mine, theirs) in self.levels.iter_mut().zip(&other.levels) {
            mine[0] += theirs[0];
            mine[1] += theirs[1];
        }
        self.warm_times.merge(&other.warm_times);
        self.warm_max_ns = self.warm_max_ns.max(other.warm_max_ns);
        self.warm_gap_max = self.warm_gap_max.max(other.warm_gap_max);
    }

    /// The tally of no row yet, for `outputs` output columns, `levels` z levels and, along a
    /// trajectory, its sample `rate`.
    fn empty(outputs: usize, levels: usize, rate: Option<f64>) -> Tally {
        Tally {
            outputs: vec![Quantiles::default(); outputs],
            output_sums: vec![ExactSum::default(); outputs],
            levels: vec![[0, 0]; levels],
            continuity: rate.map(|rate| Continuity {
                rate,
                ..Continuity::default()
            }),
            in_reference: Some(0),
            ..Tally::default()
        }
    }
}

/// Below this many rows a batch folds on the calling thread: tasks would cost more than they
/// save.
const PARALLEL_FOLD_ROWS: usize = 4096;

/// Methods per fold task: a pose's rows of one task share cache lines, and 45 methods make
/// twelve tasks, so that the workers finish a batch's fold together (with four tasks of twelve
/// methods, the last one often ran alone while the other core had nothing to do).
const FOLD_GROUP: usize = 4;

/// Folds a batch's rows into `tallies` method by method, each tally through every pose in
/// order (a trajectory's steps follow its samples); `parallel`: as a few tasks of
/// [`FOLD_GROUP`] methods on the current pool. Returns the time taken, summed over the tasks.
fn fold_methods(
    context: &RowContext<'_>,
    roles: &[Role],
    tallies: &mut [Tally],
    parallel: bool,
) -> Duration {
    let fold = |(chunk, group): (usize, &mut [Tally])| {
        let started = Instant::now();
        let first = chunk * FOLD_GROUP;
        for pose in 0..context.rows.len() / context.count {
            for (j, t) in group.iter_mut().enumerate() {
                let k = first + j;
                t.add_row(context, (pose, k), roles[k] == Role::Distribution);
            }
        }
        started.elapsed()
    };
    if parallel {
        tallies
            .par_chunks_mut(FOLD_GROUP)
            .enumerate()
            .map(fold)
            .sum()
    } else {
        tallies.chunks_mut(FOLD_GROUP).enumerate().map(fold).sum()
    }
}

/// How a batch's rows are folded.
#[derive(Debug, Clone, Copy)]
enum Fold {
    /// Method by method ([`fold_methods`]), as parallel tasks or not.
    Methods { parallel: bool },
    /// In parallel runs of this many poses ([`fold_poses`]).
    Poses(usize),
}

/// Folds a batch's rows into `tallies` (none along a trajectory) as parallel tasks of `span`
/// consecutive poses, each reading its rows in memory order into tallies of its own, absorbed
/// into `tallies` in pose order: every field merges exactly, and the kept values of a quantity
/// concatenate in pose order, so the result is the one loop's. Returns the time taken, summed
/// over the tasks.
fn fold_poses(
    context: &RowContext<'_>,
    roles: &[Role],
    tallies: &mut [Tally],
    span: usize,
) -> Duration {
    let span = span.max(1);
    let poses = context.rows.len() / context.count;
    let fresh: Vec<Tally> = tallies
        .iter()
        .map(|t| Tally::empty(t.outputs.len(), t.levels.len(), None))
        .collect();
    let distribution: Vec<bool> = roles.iter().map(|&r| r == Role::Distribution).collect();
    let parts: Vec<(Vec<Tally>, Duration)> = (0..poses.div_ceil(span))
        .into_par_iter()
        .map(|part| {
            let started = Instant::now();
            let mut own = fresh.clone();
            for pose in part * span..((part + 1) * span).min(poses) {
                for (k, t) in own.iter_mut().enumerate() {
                    t.add_row(context, (pose, k), distribution[k]);
                }
            }
            (own, started.elapsed())
        })
        .collect();
    let started = Instant::now();
    let mut busy = Duration::ZERO;
    for (own, took) in parts {
        for (t, part) in tallies.iter_mut().zip(&own) {
            t.absorb(part);
        }
        busy += took;
    }
    busy + started.elapsed()
}

/// Poses per task of [`fold_poses`]: a 4,096-pose batch makes eight tasks, few enough that
/// absorbing their tallies costs little beside folding them.
const FOLD_POSES: usize = 512;

/// What every row of one batch is folded with.
struct RowContext<'a> {
    rows: &'a crate::execute::Rows,
    /// Methods (rows per pose).
    count: usize,
    /// Tensions per row.
    cables: usize,
    /// Outputs per row.
    width: usize,
    /// The reference workspace's method index, if it runs.
    reference: Option<usize>,
    /// Each pose's z level on a grid (empty otherwise).
    level_of_pose: &'a [usize],
    /// The robot's tension limits, when they fit the batch.
    limits: Option<CableLimits<'a>>,
    /// Some row of the batch has a warm solve (a trajectory's): otherwise no row's warm
    /// columns are read, one sequential scan instead of a strided load per row.
    warm: bool,
}

/// A robot's tension limits as the balance fold reads them.
#[derive(Debug, Clone, Copy)]
enum CableLimits<'a> {
    /// Every cable has the same limits (lower, upper).
    Uniform(f64, f64),
    /// Per cable (lower, upper).
    PerCable(&'a [f64], &'a [f64]),
}

impl<'a> CableLimits<'a> {
    fn of(lo: &'a [f64], hi: &'a [f64]) -> Self {
        match (lo.first(), hi.first()) {
            (Some(&l), Some(&h)) if lo.iter().all(|&v| v == l) && hi.iter().all(|&v| v == h) => {
                CableLimits::Uniform(l, h)
            }
            _ => CableLimits::PerCable(lo, hi),
        }
    }
}

/// The limit margin `min_i min(f_i − lo_i, hi_i − f_i)` and the spread `max_i f_i − min_i f_i`
/// of one row's tensions; `None` when a tension is not finite (a row without tensions).
///
/// With uniform limits the margin is `min(min_i f_i − lo, hi − max_i f_i)`: the same number to
/// the bit (a difference with a constant rounds monotonically), from one pass of comparisons.
fn balance_of(f: &[f64], limits: CableLimits<'_>) -> Option<(f64, f64)> {
    let (mut least, mut most, mut finite) = (f64::INFINITY, f64::NEG_INFINITY, true);
    for &v in f {
        finite &= v.is_finite();
        least = if v < least { v } else { least };
        most = if v > most { v } else { most };
    }
    if !finite || f.is_empty() {
        return None;
    }
    let margin = match limits {
        CableLimits::Uniform(lo, hi) => (least - lo).min(hi - most),
        CableLimits::PerCable(lo, hi) => f
            .iter()
            .zip(lo)
            .zip(hi)
            .fold(f64::INFINITY, |m, ((&f, &lo), &hi)| {
                m.min(f - lo).min(hi - f)
            }),
    };
    Some((margin, most - least))
}

/// Serde for a float that may be infinite or NaN (JSON has no such numbers): finite values as
/// numbers, the others as the strings `inf`, `-inf`, `nan`.
mod any_float {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    #[serde(untagged)]
    enum Stored {
        Number(f64),
        Text(String),
    }

    pub(crate) fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        match cablebench_results::numbers::non_finite_text(*v) {
            None => Stored::Number(*v),
            Some(text) => Stored::Text(text.into()),
        }
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match Stored::deserialize(d)? {
            Stored::Number(v) => Ok(v),
            Stored::Text(t) => cablebench_results::numbers::parse_non_finite(&t)
                .ok_or_else(|| serde::de::Error::custom(format!("`{t}` is not a number"))),
        }
    }
}

/// Steps between consecutive samples of a trajectory, accumulated in sample order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct Continuity {
    /// The previous sample's tensions, if it had them (not stored: a trajectory is never split
    /// between shards, so a stored tally never continues).
    #[serde(skip)]
    last: Option<Vec<f64>>,
    /// Every step `‖f_k − f_{k−1}‖_∞` (a trajectory's samples are few: kept for the median).
    steps: Vec<f64>,
    total_variation: f64,
    /// The current and the longest run of samples that are not admissible.
    run: u64,
    longest: u64,
    /// Samples per second.
    rate: f64,
}

impl Continuity {
    fn add(&mut self, tensions: &[f64], admissible: bool) {
        let has = !tensions.is_empty() && tensions.iter().all(|v| v.is_finite());
        if let (true, Some(last)) = (has, &self.last) {
            let (mut inf, mut one) = (0.0f64, 0.0);
            for (a, b) in tensions.iter().zip(last) {
                let d = (a - b).abs();
                inf = inf.max(d);
                one += d;
            }
            self.steps.push(inf);
            self.total_variation += one;
        }
        self.last = has.then(|| tensions.to_vec());
        if admissible {
            self.run = 0;
        } else {
            self.run += 1;
            self.longest = self.longest.max(self.run);
        }
    }

    /// The step statistics, `None` without a measured step.
    fn statistics(&self) -> Option<SummaryContinuity> {
        let mut steps = self.steps.clone();
        if steps.is_empty() {
            return None;
        }
        steps.sort_by(f64::total_cmp);
        let median = cablebench_results::median(&steps);
        let max = steps[steps.len() - 1];
        let threshold = (col::JUMP_FACTOR * median).max(1e-9);
        let jumps = steps.iter().filter(|&&s| s > threshold).count();
        Some(SummaryContinuity {
            step_max: max,
            step_median: median,
            rate_max: max * self.rate,
            total_variation: self.total_variation,
            jumps: jumps as u64,
        })
    }
}

/// What a shard stores of its summary so that shards merge exactly: per robot × pose set (in
/// plan order) the tally of every method (static-workspace first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SummaryState {
    /// Method ids, static-workspace first.
    methods: Vec<String>,
    /// The per-pose output columns.
    outputs: Vec<String>,
    /// The blocks.
    blocks: Vec<BlockState>,
}

impl SummaryState {
    /// Every tally consistent ([`Tally::check`]), and every method of a block counting the
    /// same poses.
    fn check(&self) -> Result<(), String> {
        for block in &self.blocks {
            let poses = block.tallies.first().map_or(0, |t| t.poses);
            for (t, method) in block.tallies.iter().zip(&self.methods) {
                if t.poses != poses {
                    return Err(format!(
                        "{} × {}: `{method}` counts {} poses where the block has {poses} (the tallies are corrupt or edited)",
                        block.robot, block.pose_set, t.poses
                    ));
                }
                t.check()
                    .map_err(|e| format!("{} × {} × {method}: {e}", block.robot, block.pose_set))?;
            }
        }
        Ok(())
    }

    /// Poses per robot × pose set block, in order: what the state says it counted.
    pub(crate) fn block_poses(&self) -> Vec<(String, String, u64)> {
        self.blocks
            .iter()
            .map(|b| {
                (
                    b.robot.clone(),
                    b.pose_set.clone(),
                    b.tallies.first().map_or(0, |t| t.poses),
                )
            })
            .collect()
    }
}

/// One robot × pose set of a [`SummaryState`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct BlockState {
    robot: String,
    pose_set: String,
    tallies: Vec<Tally>,
}

/// A summary column holding one parameter of the plan's families.
#[derive(Debug, Clone)]
struct ParamColumn {
    name: &'static str,
    numeric: bool,
    /// Per plan method: the value, if its family has the parameter.
    values: Vec<Option<ParamValue>>,
}

/// Accumulates `summary.parquet` in pose order.
pub struct SummaryBuilder {
    ids: Vec<String>,
    families: Vec<String>,
    labels: Vec<String>,
    /// Per result method: whether its rows carry tensions.
    roles: Vec<Role>,
    params: Vec<ParamColumn>,
    /// The per-pose output columns, in the layout's order.
    outputs: Vec<String>,
    /// (robot, pose set, per method tallies).
    blocks: Vec<(String, String, Vec<Tally>)>,
    /// The trajectory pose sets and their rates.
    trajectories: Vec<(String, f64)>,
    /// The z axis (ascending) of every grid pose set, by name: its workspace profile's levels.
    z_levels: Vec<(String, Vec<f64>)>,
    /// Every robot's tension limits, by id: (lower, upper) per cable.
    limits: Vec<(String, Vec<f64>, Vec<f64>)>,
}

impl SummaryBuilder {
    /// A builder for the methods of `plan`.
    pub fn new(plan: &Plan) -> Self {
        let (mut ids, mut families, mut labels, mut roles) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut params: Vec<ParamColumn> = Vec::new();
        for m in &plan.methods {
            let meta = m.meta();
            ids.push(meta.id().to_string());
            families.push(meta.family.name.to_string());
            labels.push(meta.label().to_string());
            roles.push(crate::manifest::role_of(meta.family.role));
            for info in meta.family.params {
                let numeric = matches!(info.kind, ParamKind::Number);
                match params.iter_mut().find(|c| c.name == info.name) {
                    // A name two families type differently is stored as text.
                    Some(c) => c.numeric &= numeric,
                    None => params.push(ParamColumn {
                        name: info.name,
                        numeric,
                        values: Vec::new(),
                    }),
                }
            }
        }
        for c in &mut params {
            c.values = plan
                .methods
                .iter()
                .map(|m| m.meta().value(c.name).cloned())
                .collect();
        }
        let outputs = crate::execute::OutputLayout::of(plan)
            .names
            .iter()
            .map(|o| o.name.to_string())
            .collect();
        let trajectories = plan
            .pose_sets
            .iter()
            .filter_map(|s| Some((s.name.clone(), s.trajectory.as_ref()?.rate)))
            .collect();
        let z_levels = plan
            .pose_sets
            .iter()
            .filter_map(|s| Some((s.name.clone(), s.poses.z_levels()?)))
            .collect();
        let limits = plan
            .robots
            .iter()
            .map(|r| {
                let robot = &r.robot;
                let (lo, hi) = (robot.tension_min(), robot.tension_max());
                (r.id.clone(), lo.to_vec(), hi.to_vec())
            })
            .collect();
        SummaryBuilder {
            ids,
            families,
            labels,
            roles,
            params,
            outputs,
            blocks: Vec::new(),
            trajectories,
            z_levels,
            limits,
        }
    }

    /// Folds one solved batch in; returns the time it took, summed over the tasks that did it
    /// (the fold runs as tasks of the current rayon pool).
    pub fn add(&mut self, batch: &Batch<'_>) -> Duration {
        let fold = if batch.rows.len() < PARALLEL_FOLD_ROWS {
            Fold::Methods { parallel: false }
        } else {
            Fold::Poses(FOLD_POSES)
        };
        self.add_with(batch, fold)
    }

    /// [`SummaryBuilder::add`], folding the rows as `fold` says (along a trajectory always
    /// method by method).
    fn add_with(&mut self, batch: &Batch<'_>, fold: Fold) -> Duration {
        let started = Instant::now();
        let count = self.ids.len();
        // The z axis of a grid pose set: each pose's level is a binary search of it.
        let axis = self
            .z_levels
            .iter()
            .find(|(name, _)| name == batch.pose_set)
            .map(|z| z.1.clone());
        let axis = axis.as_deref();
        // Batches of a robot × pose set arrive in order, one block after another (a shard's
        // first batch of a block need not start at pose 0).
        self.start_block(batch, axis.map_or(0, <[f64]>::len));
        let n = batch.cables;
        let width = self.outputs.len();
        let level_of_pose: Vec<usize> = match axis {
            Some(axis) => batch
                .poses
                .iter()
                .map(|p| {
                    let z = p.position.z;
                    axis.partition_point(|&level| level < z).min(axis.len() - 1)
                })
                .collect(),
            None => Vec::new(),
        };
        // The reference workspace, by its id (never by position).
        let reference = self
            .ids
            .iter()
            .position(|id| id == cablebench_results::STATIC_WORKSPACE_ID);
        let limits = self
            .limits
            .iter()
            .find(|(id, _, _)| id == batch.robot)
            .filter(|(_, lo, _)| lo.len() == n)
            .map(|(_, lo, hi)| CableLimits::of(lo, hi));
        let prepared = started.elapsed();
        let context = RowContext {
            rows: &batch.rows,
            count,
            cables: n,
            width,
            reference,
            level_of_pose: &level_of_pose,
            limits,
            warm: batch.rows.warm_ns.iter().any(|&ns| ns > 0),
        };
        let tallies = &mut self.blocks.last_mut().expect("pushed above").2;
        let trajectory = tallies.iter().any(|t| t.continuity.is_some());
        let busy = match fold {
            Fold::Poses(_) if trajectory => fold_methods(&context, &self.roles, tallies, true),
            Fold::Poses(poses) => fold_poses(&context, &self.roles, tallies, poses),
            Fold::Methods { parallel } => fold_methods(&context, &self.roles, tallies, parallel),
        };
        busy + prepared
    }

    /// Starts the block of `batch`'s robot × pose set unless the batch continues the last
    /// block (`levels`: z levels of its grid, 0 for none).
    fn start_block(&mut self, batch: &Batch<'_>, levels: usize) {
        let count = self.ids.len();
        let new_block = self
            .blocks
            .last()
            .is_none_or(|(robot, set, _)| robot != batch.robot || set != batch.pose_set);
        if new_block {
            let rate = self
                .trajectories
                .iter()
                .find(|(name, _)| name == batch.pose_set)
                .map(|t| t.1);
            self.blocks.push((
                batch.robot.to_string(),
                batch.pose_set.to_string(),
                vec![Tally::empty(self.outputs.len(), levels, rate); count],
            ));
        }
    }

    /// The mergeable state of what was folded in: a shard's `tallies.json`.
    pub fn state(&self) -> SummaryState {
        SummaryState {
            methods: self.ids.clone(),
            outputs: self.outputs.clone(),
            blocks: self
                .blocks
                .iter()
                .map(|(robot, pose_set, tallies)| BlockState {
                    robot: robot.clone(),
                    pose_set: pose_set.clone(),
                    tallies: tallies.clone(),
                })
                .collect(),
        }
    }

    /// Folds the state of a later shard in: a block continuing the last one merges with it,
    /// others follow. The state must come from the same plan (methods and outputs).
    pub fn merge(&mut self, state: SummaryState) -> Result<(), String> {
        if state.methods != self.ids || state.outputs != self.outputs {
            return Err("its methods or outputs are not this experiment's".into());
        }
        state.check()?;
        for block in state.blocks {
            if block.tallies.len() != self.ids.len() {
                return Err(format!(
                    "{} × {}: {} tallies for {} methods",
                    block.robot,
                    block.pose_set,
                    block.tallies.len(),
                    self.ids.len()
                ));
            }
            match self.blocks.last_mut() {
                Some((robot, set, tallies)) if *robot == block.robot && *set == block.pose_set => {
                    for (mine, theirs) in tallies.iter_mut().zip(&block.tallies) {
                        mine.merge(theirs)
                            .map_err(|e| format!("{} × {}: {e}", block.robot, block.pose_set))?;
                    }
                }
                _ => self
                    .blocks
                    .push((block.robot, block.pose_set, block.tallies)),
            }
        }
        Ok(())
    }

    /// Poses folded in per robot × pose set, in order.
    pub(crate) fn block_poses(&self) -> Vec<(String, String, u64)> {
        self.blocks
            .iter()
            .map(|(r, s, t)| (r.clone(), s.clone(), t.first().map_or(0, |t| t.poses)))
            .collect()
    }

    /// The workspace profile by height ([`cablebench_results::PROFILE_FILE`]): per robot ×
    /// grid pose set × method × z level, poses and admissible poses; `None` without a grid.
    pub fn profile(&self) -> PolarsResult<Option<DataFrame>> {
        let mut robot = Vec::new();
        let mut pose_set = Vec::new();
        let mut method = Vec::new();
        let mut z = Vec::new();
        let mut poses = Vec::new();
        let mut admissible = Vec::new();
        for (r, set, tallies) in &self.blocks {
            let Some((_, axis)) = self.z_levels.iter().find(|(name, _)| name == set) else {
                continue;
            };
            for (k, t) in tallies.iter().enumerate() {
                for (level, counts) in axis.iter().zip(&t.levels) {
                    robot.push(r.clone());
                    pose_set.push(set.clone());
                    method.push(self.ids[k].clone());
                    z.push(*level);
                    poses.push(counts[0]);
                    admissible.push(counts[1]);
                }
            }
        }
        if robot.is_empty() {
            return Ok(None);
        }
        use cablebench_results::profile as p;
        DataFrame::new_infer_height(vec![
            Column::new(p::ROBOT.into(), robot),
            Column::new(p::POSE_SET.into(), pose_set),
            Column::new(p::METHOD.into(), method),
            Column::new(p::Z.into(), z),
            Column::new(p::POSES.into(), poses),
            Column::new(p::ADMISSIBLE_POSES.into(), admissible),
        ])
        .map(Some)
    }

    /// The histograms ([`cablebench_results::HISTOGRAM_FILE`]): per robot × pose set × method
    /// × quantity (`mu`, then each declared output), the non-empty logarithmic buckets of its
    /// values; `None` when no quantity has a value.
    pub fn histograms(&self) -> PolarsResult<Option<DataFrame>> {
        let (mut robot, mut pose_set, mut method, mut quantity) = (vec![], vec![], vec![], vec![]);
        let (mut lower, mut upper, mut count) = (vec![], vec![], vec![]);
        for (r, set, tallies) in &self.blocks {
            for (k, t) in tallies.iter().enumerate() {
                let quantities = std::iter::once((cablebench_results::histogram::MU, &t.mu))
                    .chain(self.outputs.iter().map(String::as_str).zip(&t.outputs));
                for (name, values) in quantities {
                    for (lo, hi, n) in values.histogram() {
                        robot.push(r.clone());
                        pose_set.push(set.clone());
                        method.push(self.ids[k].clone());
                        quantity.push(name.to_string());
                        lower.push(lo);
                        upper.push(hi);
                        count.push(n);
                    }
                }
            }
        }
        if robot.is_empty() {
            return Ok(None);
        }
        use cablebench_results::histogram as h;
        DataFrame::new_infer_height(vec![
            Column::new(h::ROBOT.into(), robot),
            Column::new(h::POSE_SET.into(), pose_set),
            Column::new(h::METHOD.into(), method),
            Column::new(h::QUANTITY.into(), quantity),
            Column::new(h::LOWER.into(), lower),
            Column::new(h::UPPER.into(), upper),
            Column::new(h::COUNT.into(), count),
        ])
        .map(Some)
    }

    /// The summary's layout: its parameter, status and output columns.
    fn layout(&self) -> Layout {
        Layout {
            params: self
                .params
                .iter()
                .map(|c| (c.name.to_string(), c.numeric))
                .collect(),
            statuses: (0..RowStatus::COUNT)
                .map(|s| {
                    let status = RowStatus::from_index(s).expect("dense index");
                    status.as_str().to_string()
                })
                .collect(),
            outputs: self.outputs.clone(),
        }
    }

    /// The summary row of method `k` on one robot × pose set.
    fn row(&self, k: usize, robot: &str, pose_set: &str, t: &Tally) -> SummaryRow {
        // μ is defined where every admissible row has tensions: never for workspace analyses
        // (their rows have none), nor where no pose is admissible.
        let has_mu = self.roles[k] == Role::Distribution && t.mu.count() > 0 && t.mu_undefined == 0;
        let params = self
            .params
            .iter()
            .filter_map(|c| {
                let v = c.values[k].as_ref()?;
                let record = match c.numeric {
                    true => ParamRecord::Number(v.as_number()?),
                    false => ParamRecord::Text(v.to_string()),
                };
                Some((c.name.to_string(), record))
            })
            .collect();
        let outputs = self
            .outputs
            .iter()
            .zip(&t.outputs)
            .filter(|(_, q)| q.count() > 0)
            .map(|(name, q)| (name.clone(), [q.min(), q.median(), q.max()]))
            .collect();
        let output_means = self
            .outputs
            .iter()
            .zip(&t.outputs)
            .zip(&t.output_sums)
            .filter(|((_, q), _)| q.count() > 0)
            .map(|((name, q), sum)| (name.clone(), sum.value() / q.count() as f64))
            .collect();
        let warm = t.warm();
        SummaryRow {
            robot: robot.to_string(),
            pose_set: pose_set.to_string(),
            method: self.ids[k].clone(),
            family: self.families[k].clone(),
            label: self.labels[k].clone(),
            params,
            poses: t.poses,
            admissible_poses: t.admissible,
            admissible_in_reference: t.in_reference,
            admissible_percent: 100.0 * t.admissible as f64 / t.poses.max(1) as f64,
            // Null, never NaN, where there is no μ.
            mean_mu: has_mu
                .then(|| t.mu_sum.value() / t.admissible as f64)
                .filter(|mu| mu.is_finite()),
            median_ns: t.times.quantile(0.5),
            p95_ns: t.times.quantile(0.95),
            p99_ns: t.times.quantile(0.99),
            max_ns: t.max_ns,
            median_iterations: t.iterations.quantile(0.5),
            max_iterations: t.max_iterations,
            statuses: (0..RowStatus::COUNT)
                .map(|s| {
                    let status = RowStatus::from_index(s).expect("dense index");
                    (status.as_str().to_string(), t.statuses[s])
                })
                .collect(),
            continuity: t.continuity.as_ref().and_then(Continuity::statistics),
            inadmissible_longest: t.continuity.as_ref().map(|c| c.longest),
            warm,
            mu: has_mu.then(|| MuStatistics {
                min: t.mu.min(),
                median: t.mu.median(),
                p95: t.mu.quantile(0.95),
                max: t.mu.max(),
            }),
            balance: t.balance(),
            exact_quantiles: t.mu.is_exact()
                && t.limit_margin.is_exact()
                && t.tension_spread.is_exact()
                && t.outputs.iter().all(Quantiles::is_exact),
            outputs,
            output_means,
        }
    }

    /// The summary table, built from the contract's column tables
    /// ([`cablebench_results::frame::summary_frame`]).
    pub fn finish(self) -> Result<DataFrame, ContractError> {
        let rows: Vec<SummaryRow> = self
            .blocks
            .iter()
            .flat_map(|(robot, set, tallies)| {
                tallies
                    .iter()
                    .enumerate()
                    .map(|(k, t)| self.row(k, robot, set, t))
            })
            .collect();
        summary_frame(&self.layout(), &rows)
    }
}

#[cfg(test)]
mod tests {
    use super::{
        balance_of, CableLimits, ExactSum, Fold, LogHistogram, SummaryBuilder, SummaryState,
    };

    /// The one-pass balance against its definition, cable by cable, on tensions at, inside and
    /// beyond their limits: the uniform path (min and max only) and the per-cable path give
    /// the definition's numbers to the bit, and a non-finite tension gives none.
    #[test]
    fn balance_matches_its_definition_to_the_bit() {
        let mut state = 7u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..2000 {
            let n = 1 + trial % 9;
            let f: Vec<f64> = (0..n).map(|_| 260.0 * next() - 30.0).collect();
            let (lo, hi) = (vec![next() * 10.0; n], vec![150.0 + next() * 60.0; n]);
            let margin = (0..n)
                .map(|i| (f[i] - lo[i]).min(hi[i] - f[i]))
                .fold(f64::INFINITY, f64::min);
            let spread = f.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - f.iter().copied().fold(f64::INFINITY, f64::min);
            let uniform = CableLimits::of(&lo, &hi);
            assert!(matches!(uniform, CableLimits::Uniform(..)));
            for limits in [uniform, CableLimits::PerCable(&lo, &hi)] {
                let (m, s) = balance_of(&f, limits).expect("finite tensions");
                assert_eq!(
                    (m.to_bits(), s.to_bits()),
                    (margin.to_bits(), spread.to_bits())
                );
            }
            if n == 1 {
                continue; // one cable's limits are always uniform
            }
            let mut varied = hi.clone();
            varied[n - 1] += 1.0;
            let per_cable = CableLimits::of(&lo, &varied);
            assert!(matches!(per_cable, CableLimits::PerCable(..)));
            let want = (0..n)
                .map(|i| (f[i] - lo[i]).min(varied[i] - f[i]))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(
                balance_of(&f, per_cable).expect("finite").0.to_bits(),
                want.to_bits()
            );
        }
        let lo = [0.0; 3];
        let hi = [1.0; 3];
        for bad in [f64::NAN, f64::INFINITY] {
            assert!(balance_of(&[0.5, bad, 0.5], CableLimits::of(&lo, &hi)).is_none());
        }
        assert!(balance_of(&[], CableLimits::of(&[], &[])).is_none());
    }

    /// The plan of the sharded fixture (`tests/fixtures/good/sharded.yaml`).
    fn sharded_plan() -> cablebench_experiment::Plan {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/fixtures/good/sharded.yaml"
        );
        cablebench_experiment::load(std::path::Path::new(path)).unwrap()
    }

    /// Every batch of `plan` solved on two threads, `batch_poses` poses a batch, in plan order.
    fn solved_batches(
        plan: &cablebench_experiment::Plan,
        batch_poses: usize,
    ) -> Vec<crate::Batch<'_>> {
        let pool = crate::thread_pool(2).unwrap();
        let mut batches = Vec::new();
        let done: Result<(), ()> = crate::execute_batches(plan, &pool, false, batch_poses, |b| {
            batches.push(b);
            Ok(())
        });
        done.unwrap();
        batches
    }

    /// One run's batches folded by one builder, and the same batches folded by three builders
    /// (split inside pose sets, never inside a trajectory) whose states go through JSON and are
    /// merged: the same summary table, timing quantiles, maxima and output medians included,
    /// to the bit.
    #[test]
    fn merged_states_give_the_summary_of_one_builder_exactly() {
        let plan = sharded_plan();
        let batches = solved_batches(&plan, 9);
        let mut one = SummaryBuilder::new(&plan);
        batches.iter().for_each(|b| {
            one.add(b);
        });
        let trajectory = |b: &crate::Batch<'_>| {
            plan.pose_sets
                .iter()
                .any(|s| s.name == b.pose_set && s.trajectory.is_some())
        };
        // Cut points inside non-trajectory pose sets (a batch continuing its block).
        let cuts: Vec<usize> = (1..batches.len())
            .filter(|&i| {
                let (a, b) = (&batches[i - 1], &batches[i]);
                a.pose_set == b.pose_set && a.robot == b.robot && !trajectory(b)
            })
            .collect();
        assert!(cuts.len() >= 4, "the fixture has too few batches to cut");
        let (c1, c2) = (cuts[1], cuts[cuts.len() - 2]);
        let mut merged = SummaryBuilder::new(&plan);
        for part in [&batches[..c1], &batches[c1..c2], &batches[c2..]] {
            let mut shard = SummaryBuilder::new(&plan);
            part.iter().for_each(|b| {
                shard.add(b);
            });
            let json = serde_json::to_string(&shard.state()).unwrap();
            let state: SummaryState = serde_json::from_str(&json).unwrap();
            // What is stored reads back to the bit (the last sample's tensions of a
            // trajectory are not stored: a stored tally never continues).
            assert_eq!(
                serde_json::to_string(&state).unwrap(),
                json,
                "JSON round trip"
            );
            merged.merge(state).unwrap();
        }
        let (one, merged) = (one.finish().unwrap(), merged.finish().unwrap());
        assert_eq!(one.shape(), merged.shape());
        assert!(one.equals_missing(&merged), "{one}\n{merged}");
        // Merging a trajectory's tallies from two parts is refused, not silently wrong.
        let first_trajectory = batches.iter().position(trajectory).unwrap();
        let mut a = SummaryBuilder::new(&plan);
        a.add(&batches[first_trajectory]);
        let mut b = SummaryBuilder::new(&plan);
        b.add(&batches[first_trajectory]);
        assert!(a.merge(b.state()).unwrap_err().contains("trajectory"));
    }

    /// The tallies with each exact sum replaced by its value: two exact sums of the same terms
    /// have the same value, not always the same partials.
    fn comparable(state: &SummaryState) -> SummaryState {
        let mut state = state.clone();
        let exact = |s: &ExactSum| {
            let mut one = ExactSum::default();
            one.add(s.value());
            one
        };
        for t in state.blocks.iter_mut().flat_map(|b| &mut b.tallies) {
            t.mu_sum = exact(&t.mu_sum);
            t.output_sums = t.output_sums.iter().map(exact).collect();
        }
        state
    }

    /// Folding runs of poses into tallies of their own and absorbing them in order gives the
    /// state of one loop over the rows, method by method (runs of 1, 5 and 16 poses, the last
    /// run short; the kept values in the same order), on every pose set but the trajectory,
    /// which folds method by method whatever is asked.
    #[test]
    fn folding_runs_of_poses_gives_the_state_of_one_loop() {
        let plan = sharded_plan();
        let batches = solved_batches(&plan, 100);
        let pool = crate::thread_pool(2).unwrap();
        assert!(
            batches.iter().any(|b| b.poses.len() > 48),
            "a batch of several runs"
        );
        let mut one = SummaryBuilder::new(&plan);
        batches.iter().for_each(|b| {
            one.add_with(b, Fold::Methods { parallel: false });
        });
        let one_state = one.state();
        assert!(one_state
            .blocks
            .iter()
            .flat_map(|b| &b.tallies)
            .any(|t| t.admissible > 16));
        for span in [1, 5, 16] {
            let mut runs = SummaryBuilder::new(&plan);
            pool.install(|| {
                batches.iter().for_each(|b| {
                    runs.add_with(b, Fold::Poses(span));
                })
            });
            assert_eq!(
                comparable(&runs.state()),
                comparable(&one_state),
                "runs of {span}"
            );
            let (a, b) = (one.histograms().unwrap(), runs.histograms().unwrap());
            assert_eq!(a.is_some(), b.is_some());
            if let (Some(a), Some(b)) = (a, b) {
                assert!(a.equals_missing(&b), "histograms, runs of {span}");
            }
        }
    }

    #[test]
    fn no_registered_parameter_takes_a_fixed_summary_column_name() {
        for family in cablebench_tda::REGISTRY {
            for p in family.params() {
                assert!(
                    !cablebench_results::summary::is_reserved(p.name),
                    "{}: parameter `{}` would collide with a summary column",
                    family.name(),
                    p.name
                );
            }
        }
    }

    #[test]
    fn histogram_quantiles_are_within_the_stated_error_of_exact_ranks() {
        // A deterministic spread over seven decades, against sorting.
        let mut values: Vec<u64> = (0..20_000u64)
            .map(|i| (i.wrapping_mul(2_654_435_761) % 10_000_000) + i % 7)
            .collect();
        let mut h = LogHistogram::default();
        for &v in &values {
            h.add(v);
        }
        values.sort_unstable();
        for q in [0.0, 0.01, 0.25, 0.5, 0.9, 0.95, 0.99, 1.0] {
            let exact = values[(q * (values.len() - 1) as f64).floor() as usize] as f64;
            let estimate = h.quantile(q);
            let bound = cablebench_results::TIME_QUANTILE_RELATIVE_ERROR * exact.max(1.0);
            assert!(
                (estimate - exact).abs() <= bound,
                "q = {q}: {estimate} vs {exact}"
            );
        }
        // Small values are exact.
        let mut small = LogHistogram::default();
        for v in [3, 1, 2, 60, 5] {
            small.add(v);
        }
        assert_eq!(small.quantile(0.5), 3.0);
        assert_eq!(small.quantile(1.0), 60.0);
        assert!(LogHistogram::default().quantile(0.5).is_nan());
    }
}
