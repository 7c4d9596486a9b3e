//! A run's cost, estimated before it starts from a short timed sample of its own poses: every
//! method solves up to [`SAMPLE_POSES`] evenly spaced poses of each robot × pose set, exactly as
//! the run will (same problem, same clock), and its mean time is scaled to the set's size. The
//! CLI uses it to say, before a long run, which methods will take the time, and `estimate`
//! prints it with the size of `poses.parquet`: the sampled rows are encoded by the run's own
//! writer ([`PosesWriter`]), and their bytes per row (beyond an empty file's) scaled to the run's
//! rows, once per `outputs:` choice ([`OutputSize`]), and the compact file's size from a batch
//! of each pose set's poses through [`AdmissibilityWriter`].

use crate::encode::{AdmissibilityWriter, PosesWriter};
use crate::execute::{method_ids, set_motions, Batch, OutputLayout, PoseSolver, Rows};
use cablebench_experiment::Plan;
use cablebench_model::{Motion, Pose};
use cablebench_results::{Outputs, PerPose, Timing, POSES_FILE};
use std::time::{Duration, Instant};

/// Poses timed per robot × pose set: enough for a mean within tens of percent on these
/// workloads, few enough that even milliseconds-per-solve methods sample in well under a second.
pub const SAMPLE_POSES: usize = 24;

/// Times the sample is solved: each row's time is its fastest of these, after one untimed
/// warm-up solve (see [`sample`]). Four estimates of `experiments/methods.yaml` in a row on
/// a shared 2-core machine gave 168 to 174 s of CPU (within 4 %), where one untimed pass
/// had varied 7-fold on another file.
pub const TIMED_PASSES: usize = 3;

/// The estimated single-thread cost of one method over the whole run.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodCost {
    /// Method id (the static-workspace test is `static-workspace`).
    pub method: String,
    /// Poses it will solve (over every robot and pose set).
    pub poses: usize,
    /// Estimated CPU time of those solves.
    pub time: Duration,
    /// Iterations over the sampled rows: median and largest.
    pub iterations: (u32, u32),
    /// Sampled rows that stopped at the iteration limit (status `max-iterations`).
    pub at_limit: usize,
    /// Median time per iteration over the sampled rows that iterated (`None` for methods
    /// that never iterate in the sample).
    pub per_iteration: Option<Duration>,
}

impl MethodCost {
    /// Whether the sample shows a heavy tail of iterations: a row at the iteration limit, or
    /// a largest count at least 10 times the median and 100 or more. Its mean time then rests
    /// on how many poses of the run iterate long, which a sample of a few tens of poses per
    /// pose set can miss (14 poses of 200,000 at a limit of 100,000 iterations were most of a
    /// run): the estimate says so rather than trust the mean.
    pub fn heavy_tailed(&self) -> bool {
        let (median, max) = self.iterations;
        self.at_limit > 0 || (max >= 100 && u64::from(max) >= 10 * u64::from(median.max(1)))
    }
}

/// The estimated cost of a run, per method.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Poses timed in all.
    pub sampled_poses: usize,
    /// One entry per result column of the run, in plan order (static-workspace first).
    pub methods: Vec<MethodCost>,
    /// Estimated CPU time of the whole per-pose work (W and its factorization, every method,
    /// the admissibility of every row), scaled from the sample's wall time: what a run's
    /// solving stage costs, beyond the methods' own clocks in [`MethodCost::time`].
    pub per_pose_work: Duration,
    /// Rows of the run's `poses.parquet` (poses × methods, every robot and pose set).
    pub rows: u64,
    /// Bytes per row of the sampled rows as the run's writer encodes them (the file's fixed
    /// part, footer and schema, taken out); `None` unless the size was asked for.
    pub bytes_per_row: Option<f64>,
    /// Bytes of an empty `poses.parquet` of this run (schema and footer); `None` likewise.
    pub fixed_bytes: Option<u64>,
    /// The size of each `outputs:` choice (empty unless the size was asked for).
    pub output_sizes: Vec<OutputSize>,
    /// The per-pose files of the experiment's own `outputs:` choice, bytes (`None` unless the
    /// size was asked for).
    pub experiment_bytes: Option<f64>,
}

/// The estimated size of the files of one `outputs:` choice.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSize {
    /// The choice, as written in an experiment's `outputs:` block.
    pub choice: &'static str,
    /// The files it writes besides the summary: `poses.parquet` or `admissibility.parquet`.
    pub file: &'static str,
    /// Estimated bytes.
    pub bytes: f64,
}

/// The `poses.parquet` choices `estimate` sizes, as `outputs:` text and the writer's options.
fn poses_choices() -> [(&'static str, Outputs); 4] {
    let all = Outputs::default();
    [
        ("(default: every row, tensions, per-solve times)", all),
        (
            "tensions: false",
            Outputs {
                tensions: false,
                ..all
            },
        ),
        (
            "tensions: false, timing: summary-only",
            Outputs {
                tensions: false,
                timing: Timing::SummaryOnly,
                ..all
            },
        ),
        (
            "per_pose: admissible-only",
            Outputs {
                per_pose: PerPose::AdmissibleOnly,
                ..all
            },
        ),
    ]
}

/// The compact file's choice.
const COMPACT_CHOICE: &str = "per_pose: none, admissibility: true";

impl Estimate {
    /// Total estimated CPU time of the solves.
    pub fn total(&self) -> Duration {
        self.methods.iter().map(|m| m.time).sum()
    }

    /// The estimated size of `poses.parquet`, bytes, when the size was measured. The sample's
    /// row groups are small, which compresses less well than the run's, so this errs high.
    pub fn poses_parquet_bytes(&self) -> Option<f64> {
        Some(self.fixed_bytes? as f64 + self.bytes_per_row? * self.rows as f64)
    }

    /// Methods sorted by decreasing estimated time.
    pub fn slowest(&self) -> Vec<&MethodCost> {
        let mut v: Vec<&MethodCost> = self.methods.iter().collect();
        v.sort_by_key(|m| std::cmp::Reverse(m.time));
        v
    }
}

/// Times up to `per_set` evenly spaced poses of every robot × pose set with every method, on
/// the calling thread, and scales each method's mean to the run's pose counts.
pub fn estimate(plan: &Plan, per_set: usize) -> Estimate {
    sample(plan, per_set, false).expect("no encoding, no error")
}

/// [`estimate`], and the size of `poses.parquet` from the sampled rows encoded by the run's
/// writer; an error only when encoding fails.
pub fn estimate_with_size(plan: &Plan, per_set: usize) -> Result<Estimate, String> {
    sample(plan, per_set, true)
}

fn sample(plan: &Plan, per_set: usize, size: bool) -> Result<Estimate, String> {
    let ids = method_ids(plan);
    let layout = OutputLayout::of(plan);
    let mut sizes = if size {
        Some(SizeSample::new(plan, &ids, &layout)?)
    } else {
        None
    };
    let mut tally = CostTally::new(&ids);
    let mut per_pose_work = Duration::ZERO;
    let mut sampled = 0;
    for r in &plan.robots {
        for set in plan.pose_sets.iter().filter(|set| r.runs(set)) {
            let n = set.poses.len();
            let take = per_set.min(n);
            if take == 0 {
                continue;
            }
            // Evenly spaced, so a grid's sample spans its whole box.
            let picked: Vec<usize> = (0..take).map(|i| i * n / take).collect();
            let (rows, fastest) = timed_sample(plan, &layout, r, set, &picked);
            per_pose_work += fastest.mul_f64(n as f64 / take as f64);
            sampled += take;
            tally.add(&rows, take, n);
            if let Some(sizes) = &mut sizes {
                sizes.add(&r.id, r.robot.cable_count(), set, &picked, rows)?;
            }
        }
    }
    let rows = plan.pose_count() as u64 * ids.len() as u64;
    let mut estimate = Estimate {
        sampled_poses: sampled,
        methods: tally.finish(),
        per_pose_work,
        rows,
        bytes_per_row: None,
        fixed_bytes: None,
        output_sizes: Vec::new(),
        experiment_bytes: None,
    };
    if let Some(sizes) = sizes {
        sizes.finish(plan, &mut estimate)?;
    }
    Ok(estimate)
}

/// Solves the sampled poses `picked` of `set` on robot `r` with every method: a warm-up solve
/// first (first calls fault in code and data, and were timed as most of a run), then the
/// sample [`TIMED_PASSES`] times. Each row keeps its fastest time, so a pass slowed by another
/// process does not scale into the estimate, while a pose that is slow every time
/// (iterations) does. Returns the rows and the fastest pass's wall time.
fn timed_sample(
    plan: &Plan,
    layout: &OutputLayout,
    r: &cablebench_experiment::PlannedRobot,
    set: &cablebench_experiment::PoseSet,
    picked: &[usize],
) -> (Rows, Duration) {
    let solver = PoseSolver::new(plan, layout, r);
    let cables = r.robot.cable_count();
    let count = plan.methods.len();
    let mut solved = Vec::new();
    let mut slot = None;
    let mut pass = |rows: &mut Rows, poses: &[usize]| {
        let started = Instant::now();
        for &k in poses {
            let motion = set_motions(set).map(|m| &m[k]);
            solver.solve(
                &set.poses.get(k),
                motion,
                None,
                rows,
                &mut solved,
                &mut slot,
            );
        }
        started.elapsed()
    };
    let mut scratch = Rows::with_capacity(count, cables, layout.len());
    pass(&mut scratch, &picked[..1]);
    let take = picked.len();
    let mut rows = Rows::with_capacity(take * count, cables, layout.len());
    let mut fastest = pass(&mut rows, picked);
    for _ in 1..TIMED_PASSES {
        let mut again = Rows::with_capacity(take * count, cables, layout.len());
        fastest = fastest.min(pass(&mut again, picked));
        for (mine, theirs) in rows.time_ns.iter_mut().zip(&again.time_ns) {
            *mine = (*mine).min(*theirs);
        }
    }
    (rows, fastest)
}

/// Per method, the sampled rows' times, iterations and iteration limits, scaled to the run.
struct CostTally {
    costs: Vec<MethodCost>,
    /// Per method: the sampled rows' iterations.
    iterations: Vec<Vec<u32>>,
    /// Per method: the sampled rows' times per iteration, ns.
    per_iteration: Vec<Vec<f64>>,
}

impl CostTally {
    fn new(ids: &[String]) -> Self {
        CostTally {
            costs: ids
                .iter()
                .map(|id| MethodCost {
                    method: id.clone(),
                    poses: 0,
                    time: Duration::ZERO,
                    iterations: (0, 0),
                    at_limit: 0,
                    per_iteration: None,
                })
                .collect(),
            iterations: vec![Vec::new(); ids.len()],
            per_iteration: vec![Vec::new(); ids.len()],
        }
    }

    /// Adds the rows of `take` sampled poses (pose-major, one row per method) of a set of `n`.
    fn add(&mut self, rows: &Rows, take: usize, n: usize) {
        let count = self.costs.len();
        for (k, cost) in self.costs.iter_mut().enumerate() {
            for i in 0..take {
                let row = i * count + k;
                let n_iter = rows.iterations[row];
                self.iterations[k].push(n_iter);
                if n_iter > 0 {
                    self.per_iteration[k].push(rows.time_ns[row] as f64 / f64::from(n_iter));
                }
                if rows.status[row]
                    == crate::execute::RowStatus::Solver(cablebench_tda::Status::MaxIterations)
                {
                    cost.at_limit += 1;
                }
            }
            let ns: u64 = (0..take).map(|i| rows.time_ns[i * count + k]).sum();
            let mean = ns as f64 / take as f64;
            cost.poses += n;
            cost.time += Duration::from_secs_f64(mean * n as f64 * 1e-9);
        }
    }

    /// The costs, with their iteration medians and maxima and median time per iteration.
    fn finish(mut self) -> Vec<MethodCost> {
        let per_method = self.iterations.into_iter().zip(self.per_iteration);
        for (cost, (mut counts, mut times)) in self.costs.iter_mut().zip(per_method) {
            counts.sort_unstable();
            if let Some(&max) = counts.last() {
                cost.iterations = (counts[(counts.len() - 1) / 2], max);
            }
            if !times.is_empty() {
                times.sort_by(f64::total_cmp);
                let median = cablebench_results::median(&times);
                cost.per_iteration = Some(Duration::from_secs_f64(median * 1e-9));
            }
        }
        self.costs
    }
}

/// The sampled rows encoded by the run's writers, one encoder per `poses.parquet` choice (the
/// last the experiment's own), and the compact file's estimated bytes.
struct SizeSample {
    /// Per choice: its `outputs:` text, its encoder, and the bytes of its empty file.
    encoders: Vec<(&'static str, PosesWriter<Vec<u8>>, u64)>,
    compact_bytes: f64,
    sampled_rows: u64,
}

impl SizeSample {
    fn new(plan: &Plan, ids: &[String], layout: &OutputLayout) -> Result<Self, String> {
        let writer = |keep: Outputs| PosesWriter::for_plan(Vec::new(), plan, ids, layout, keep);
        let mut encoders = Vec::new();
        let mine = ("the experiment's outputs", plan.outputs);
        for (choice, keep) in poses_choices().into_iter().chain([mine]) {
            let fixed = writer(keep)?.finish()?.len() as u64;
            encoders.push((choice, writer(keep)?, fixed));
        }
        Ok(SizeSample {
            encoders,
            compact_bytes: AdmissibilityWriter::new(Vec::new(), ids)?.finish()?.len() as f64,
            sampled_rows: 0,
        })
    }

    /// Encodes the rows of the sampled poses `picked` of `set` on robot `robot`.
    fn add(
        &mut self,
        robot: &str,
        cables: usize,
        set: &cablebench_experiment::PoseSet,
        picked: &[usize],
        rows: Rows,
    ) -> Result<(), String> {
        let count = rows.admissible.len() / picked.len().max(1);
        self.compact_bytes += compact_size(robot, set, &rows.admissible, count)?;
        let poses: Vec<Pose> = picked.iter().map(|&k| set.poses.get(k)).collect();
        let motions: Option<Vec<Motion>> = (set.motions.len() == set.poses.len()
            && !set.motions.is_empty())
        .then(|| picked.iter().map(|&k| set.motions[k]).collect());
        self.sampled_rows += rows.admissible.len() as u64;
        for (_, encoder, _) in &mut self.encoders {
            let group = encoder.encode(&Batch {
                robot,
                pose_set: &set.name,
                cables,
                first_pose: 0,
                poses: std::borrow::Cow::Borrowed(&poses),
                motions: motions.as_deref(),
                rows: rows.clone(),
            })?;
            encoder.write(group)?;
        }
        Ok(())
    }

    /// Scales each encoder's file to the run's rows and fills the estimate's sizes.
    fn finish(self, plan: &Plan, estimate: &mut Estimate) -> Result<(), String> {
        let mut sizes = Vec::with_capacity(self.encoders.len());
        for (choice, encoder, fixed) in self.encoders {
            let total = encoder.finish()?.len() as u64;
            let per_row = total.saturating_sub(fixed) as f64 / self.sampled_rows.max(1) as f64;
            sizes.push((
                choice,
                per_row,
                fixed,
                fixed as f64 + per_row * estimate.rows as f64,
            ));
        }
        estimate.fixed_bytes = sizes.first().map(|s| s.2);
        estimate.bytes_per_row = sizes.first().map(|s| s.1).filter(|_| self.sampled_rows > 0);
        let mine = sizes.pop();
        estimate.output_sizes = sizes
            .into_iter()
            .map(|(choice, _, _, bytes)| OutputSize {
                choice,
                file: POSES_FILE,
                bytes,
            })
            .collect();
        let compact_bytes = self.compact_bytes;
        estimate.experiment_bytes = mine.map(|(_, _, _, poses)| {
            let keep = plan.outputs;
            estimate.output_sizes.push(OutputSize {
                choice: COMPACT_CHOICE,
                file: cablebench_results::ADMISSIBILITY_FILE,
                bytes: compact_bytes,
            });
            let poses = if keep.writes_poses() { poses } else { 0.0 };
            poses
                + if keep.admissibility {
                    compact_bytes
                } else {
                    0.0
                }
        });
        Ok(())
    }
}

/// Poses per batch of the compact file's size estimate: the run's batch size, so that its
/// row groups (and the coordinates' dictionaries) are the run's.
const COMPACT_SAMPLE_POSES: usize = crate::DEFAULT_BATCH_POSES;

/// The estimated bytes of `set`'s rows in `admissibility.parquet` for robot `robot`: the
/// set's first poses (up to a batch) encoded with admissibility bits drawn at random with each
/// method's admissible share in the timed sample `admissible` (`count` methods per pose), and
/// scaled to the set. Random bits do not compress, real workspaces (regions) do: an upper bound.
fn compact_size(
    robot: &str,
    set: &cablebench_experiment::PoseSet,
    admissible: &[bool],
    count: usize,
) -> Result<f64, String> {
    let n = set.poses.len();
    let m = n.min(COMPACT_SAMPLE_POSES);
    let sampled = admissible.len() / count.max(1);
    let share: Vec<f64> = (0..count)
        .map(|k| {
            let yes = (0..sampled).filter(|&i| admissible[i * count + k]).count();
            yes as f64 / sampled.max(1) as f64
        })
        .collect();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let bits: Vec<bool> = (0..m * count)
        .map(|r| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) < share[r % count]
        })
        .collect();
    let ids: Vec<String> = (0..count).map(|k| format!("m{k}")).collect();
    let empty = AdmissibilityWriter::new(Vec::new(), &ids)?.finish()?.len();
    let mut writer = AdmissibilityWriter::new(Vec::new(), &ids)?;
    let group = writer.encode(&Batch {
        robot,
        pose_set: &set.name,
        cables: 0,
        first_pose: 0,
        poses: set.poses.slice(0..m),
        motions: None,
        rows: Rows {
            admissible: bits,
            ..Rows::default()
        },
    })?;
    writer.write(group)?;
    let bytes = writer.finish()?.len().saturating_sub(empty);
    Ok(bytes as f64 * n as f64 / m.max(1) as f64)
}
