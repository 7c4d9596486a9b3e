//! `summary.parquet`: per robot × pose set × method, accumulated batch by batch in bounded
//! memory (timings and iterations in log-bucket histograms, exact below 64), with one typed,
//! nullable column per parameter name of the plan's families. Column names come from
//! `cablebench_results::summary`.

use crate::execute::{Batch, RowStatus};
use cablebench_experiment::Plan;
use cablebench_results::summary as col;
use cablebench_tda::{ParamKind, ParamValue};
use polars::prelude::*;

/// Family name of the static-workspace rows.
pub const WORKSPACE_FAMILY: &str = "static-workspace";

/// Sub-buckets per power of two of [`LogHistogram`]: the midpoint of a bucket is within
/// `0.5 / 64` of any value in it (`cablebench_results::TIME_QUANTILE_RELATIVE_ERROR`).
const SUB_BUCKETS: u64 = 64;

/// A histogram of non-negative integers with exact buckets below 64 and 64 buckets per power
/// of two above: quantiles within 0.79 % relative error in at most 3,776 counters.
#[derive(Debug, Clone, Default)]
pub struct LogHistogram {
    counts: Vec<u64>,
    total: u64,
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

/// Per robot × pose set × method.
#[derive(Debug, Clone, Default)]
struct Tally {
    poses: u64,
    admissible: u64,
    mu_sum: f64,
    times: LogHistogram,
    max_ns: u64,
    /// Iterations: exact below 64, within the histogram's precision above.
    iterations: LogHistogram,
    max_iterations: u32,
    statuses: [u64; RowStatus::COUNT],
    /// Per output column of the layout: its non-null values (for exact statistics).
    outputs: Vec<Vec<f64>>,
    /// Along a trajectory: the steps between samples.
    continuity: Option<Continuity>,
    /// Warm solves: their times, the longest, and the largest gap to the cold answer.
    warm_times: LogHistogram,
    warm_max_ns: u64,
    warm_gap_max: f64,
}

/// Steps between consecutive samples of a trajectory, accumulated in sample order.
#[derive(Debug, Clone, Default)]
struct Continuity {
    /// The previous sample's tensions, if it had them.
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

    /// `[max, median, rate max, total variation, jumps]`, `None` without a measured step.
    fn statistics(&self) -> Option<[f64; 5]> {
        let mut steps = self.steps.clone();
        if steps.is_empty() {
            return None;
        }
        steps.sort_by(f64::total_cmp);
        let median = cablebench_results::median(&steps);
        let max = steps[steps.len() - 1];
        let threshold = (col::JUMP_FACTOR * median).max(1e-9);
        let jumps = steps.iter().filter(|&&s| s > threshold).count();
        Some([
            max,
            median,
            max * self.rate,
            self.total_variation,
            jumps as f64,
        ])
    }
}

/// A summary column holding one parameter of the plan's families.
#[derive(Debug, Clone)]
struct ParamColumn {
    name: &'static str,
    numeric: bool,
    /// Per result method (workspace first): the value, if its family has the parameter.
    values: Vec<Option<ParamValue>>,
}

/// One summary row being written: method index, robot, pose set, its tally.
type RowRef<'a> = (usize, &'a str, &'a str, &'a Tally);

/// Accumulates `summary.parquet` in pose order.
pub struct SummaryBuilder {
    ids: Vec<String>,
    families: Vec<String>,
    labels: Vec<String>,
    params: Vec<ParamColumn>,
    /// The per-pose output columns, in the layout's order.
    outputs: Vec<String>,
    /// (robot, pose set, per method tallies).
    blocks: Vec<(String, String, Vec<Tally>)>,
    /// The trajectory pose sets and their rates.
    trajectories: Vec<(String, f64)>,
}

impl SummaryBuilder {
    /// A builder for the methods of `plan`, the static-workspace test first.
    pub fn new(plan: &Plan) -> Self {
        let mut ids = vec![crate::STATIC_WORKSPACE.to_string()];
        let mut families = vec![WORKSPACE_FAMILY.to_string()];
        let mut labels = vec!["static workspace".to_string()];
        let mut params: Vec<ParamColumn> = Vec::new();
        for m in &plan.methods {
            let meta = m.meta();
            ids.push(meta.id().to_string());
            families.push(meta.family.name.to_string());
            labels.push(meta.label().to_string());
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
            c.values = std::iter::once(None)
                .chain(plan.methods.iter().map(|m| m.meta().value(c.name).cloned()))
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
        SummaryBuilder {
            ids,
            families,
            labels,
            params,
            outputs,
            blocks: Vec::new(),
            trajectories,
        }
    }

    /// Folds one solved batch in.
    pub fn add(&mut self, batch: &Batch<'_>) {
        let count = self.ids.len();
        // Batches of a robot × pose set arrive in order; the first starts at pose 0.
        if batch.first_pose == 0 || self.blocks.is_empty() {
            let rate = self
                .trajectories
                .iter()
                .find(|(name, _)| name == batch.pose_set)
                .map(|t| t.1);
            self.blocks.push((
                batch.robot.to_string(),
                batch.pose_set.to_string(),
                vec![
                    Tally {
                        outputs: vec![Vec::new(); self.outputs.len()],
                        continuity: rate.map(|rate| Continuity {
                            rate,
                            ..Continuity::default()
                        }),
                        ..Tally::default()
                    };
                    count
                ],
            ));
        }
        let n = batch.cables;
        let width = self.outputs.len();
        let tallies = &mut self.blocks.last_mut().expect("pushed above").2;
        let rows = &batch.rows;
        for (r, &admissible) in rows.admissible.iter().enumerate() {
            let t = &mut tallies[r % count];
            t.poses += 1;
            if admissible {
                t.admissible += 1;
                t.mu_sum += rows.mu[r];
            }
            let time = rows.time_ns[r];
            t.times.add(time);
            t.max_ns = t.max_ns.max(time);
            let iterations = rows.iterations[r];
            t.iterations.add(u64::from(iterations));
            t.max_iterations = t.max_iterations.max(iterations);
            t.statuses[rows.status[r].index()] += 1;
            for (o, &v) in rows.outputs[r * width..(r + 1) * width].iter().enumerate() {
                if v.is_finite() {
                    t.outputs[o].push(v);
                }
            }
            if let Some(c) = &mut t.continuity {
                c.add(&rows.tensions[r * n..(r + 1) * n], admissible);
            }
            let warm = rows.warm_ns[r];
            if warm > 0 {
                t.warm_times.add(warm);
                t.warm_max_ns = t.warm_max_ns.max(warm);
                let gap = rows.warm_gap[r];
                if !gap.is_nan() {
                    t.warm_gap_max = t.warm_gap_max.max(gap);
                }
            }
        }
    }

    /// The summary table.
    pub fn finish(self) -> PolarsResult<DataFrame> {
        let count = self.ids.len();
        let rows: Vec<RowRef<'_>> = self
            .blocks
            .iter()
            .flat_map(|(robot, set, tallies)| {
                tallies
                    .iter()
                    .enumerate()
                    .map(move |(k, t)| (k, robot.as_str(), set.as_str(), t))
            })
            .collect();
        debug_assert!(rows.iter().all(|r| r.0 < count));
        let text = |name: &str, f: &dyn Fn(&RowRef<'_>) -> String| {
            Column::new(name.into(), rows.iter().map(f).collect::<Vec<_>>())
        };
        let mut columns = vec![
            text(col::ROBOT, &|r| r.1.to_string()),
            text(col::POSE_SET, &|r| r.2.to_string()),
            text(col::METHOD, &|r| self.ids[r.0].clone()),
            text(col::FAMILY, &|r| self.families[r.0].clone()),
            text(col::LABEL, &|r| self.labels[r.0].clone()),
        ];
        for c in &self.params {
            let values = rows.iter().map(|r| c.values[r.0].as_ref());
            columns.push(if c.numeric {
                let v: Vec<Option<f64>> =
                    values.map(|v| v.and_then(ParamValue::as_number)).collect();
                Column::new(c.name.into(), v)
            } else {
                let v: Vec<Option<String>> = values.map(|v| v.map(|v| v.to_string())).collect();
                Column::new(c.name.into(), v)
            });
        }
        let is_workspace = |k: usize| k == 0;
        columns.extend([
            Column::new(
                col::POSES.into(),
                rows.iter().map(|r| r.3.poses).collect::<Vec<_>>(),
            ),
            Column::new(
                col::ADMISSIBLE_POSES.into(),
                rows.iter().map(|r| r.3.admissible).collect::<Vec<_>>(),
            ),
            Column::new(
                col::ADMISSIBLE_PERCENT.into(),
                rows.iter()
                    .map(|r| 100.0 * r.3.admissible as f64 / r.3.poses.max(1) as f64)
                    .collect::<Vec<_>>(),
            ),
            Column::new(
                col::MEAN_MU.into(),
                rows.iter()
                    .map(|r| {
                        // Null, never NaN, where there is no μ: the workspace test, no
                        // admissible pose, or a workspace analysis (rows without tensions).
                        (!is_workspace(r.0) && r.3.admissible > 0)
                            .then(|| r.3.mu_sum / r.3.admissible as f64)
                            .filter(|mu| mu.is_finite())
                    })
                    .collect::<Vec<_>>(),
            ),
            Column::new(
                col::MEDIAN_NS.into(),
                rows.iter()
                    .map(|r| r.3.times.quantile(0.5))
                    .collect::<Vec<_>>(),
            ),
            Column::new(
                col::P95_NS.into(),
                rows.iter()
                    .map(|r| r.3.times.quantile(0.95))
                    .collect::<Vec<_>>(),
            ),
            Column::new(
                col::P99_NS.into(),
                rows.iter()
                    .map(|r| r.3.times.quantile(0.99))
                    .collect::<Vec<_>>(),
            ),
            Column::new(
                col::MAX_NS.into(),
                rows.iter().map(|r| r.3.max_ns).collect::<Vec<_>>(),
            ),
            Column::new(
                col::MEDIAN_ITERATIONS.into(),
                rows.iter()
                    .map(|r| r.3.iterations.quantile(0.5))
                    .collect::<Vec<_>>(),
            ),
            Column::new(
                col::MAX_ITERATIONS.into(),
                rows.iter().map(|r| r.3.max_iterations).collect::<Vec<_>>(),
            ),
        ]);
        for s in 0..RowStatus::COUNT {
            let name = RowStatus::from_index(s).expect("dense index").as_str();
            columns.push(Column::new(
                col::status_count(name).into(),
                rows.iter().map(|r| r.3.statuses[s]).collect::<Vec<_>>(),
            ));
        }
        // Continuity along trajectories: null elsewhere and where no step was measured.
        let continuity: Vec<Option<[f64; 5]>> = rows
            .iter()
            .map(|r| r.3.continuity.as_ref().and_then(Continuity::statistics))
            .collect();
        for (k, name) in col::CONTINUITY[..4].iter().enumerate() {
            columns.push(Column::new(
                (*name).into(),
                continuity
                    .iter()
                    .map(|c| c.map(|c| c[k]))
                    .collect::<Vec<_>>(),
            ));
        }
        columns.push(Column::new(
            col::JUMPS.into(),
            continuity
                .iter()
                .map(|c| c.map(|c| c[4] as u64))
                .collect::<Vec<_>>(),
        ));
        columns.push(Column::new(
            col::INADMISSIBLE_LONGEST.into(),
            rows.iter()
                .map(|r| r.3.continuity.as_ref().map(|c| c.longest))
                .collect::<Vec<_>>(),
        ));
        // Warm solves, where any were made.
        let warm = |f: &dyn Fn(&Tally) -> f64| {
            rows.iter()
                .map(|r| (r.3.warm_max_ns > 0).then(|| f(r.3)))
                .collect::<Vec<_>>()
        };
        columns.extend([
            Column::new(
                col::WARM_MEDIAN_NS.into(),
                warm(&|t| t.warm_times.quantile(0.5)),
            ),
            Column::new(
                col::WARM_P99_NS.into(),
                warm(&|t| t.warm_times.quantile(0.99)),
            ),
            Column::new(col::WARM_MAX_NS.into(), warm(&|t| t.warm_max_ns as f64)),
            Column::new(col::WARM_GAP_MAX.into(), warm(&|t| t.warm_gap_max)),
        ]);
        // Exact statistics of each output over the poses where it is defined.
        let statistics: Vec<Vec<Option<[f64; 3]>>> = (0..self.outputs.len())
            .map(|o| {
                rows.iter()
                    .map(|r| {
                        let mut v = r.3.outputs[o].clone();
                        if v.is_empty() {
                            return None;
                        }
                        v.sort_by(f64::total_cmp);
                        let n = v.len();
                        let median = if n % 2 == 1 {
                            v[n / 2]
                        } else {
                            0.5 * (v[n / 2 - 1] + v[n / 2])
                        };
                        Some([v[0], median, v[n - 1]])
                    })
                    .collect()
            })
            .collect();
        for (o, name) in self.outputs.iter().enumerate() {
            for (k, statistic) in col::OUTPUT_STATISTICS.iter().enumerate() {
                columns.push(Column::new(
                    col::output_statistic(name, statistic).into(),
                    statistics[o]
                        .iter()
                        .map(|s| s.map(|s| s[k]))
                        .collect::<Vec<_>>(),
                ));
            }
        }
        DataFrame::new_infer_height(columns)
    }
}

#[cfg(test)]
mod tests {
    use super::LogHistogram;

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
