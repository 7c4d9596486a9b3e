//! `summary.parquet`: one row per robot × pose set × method.

/// Robot id.
pub const ROBOT: &str = "robot";
/// Pose set name.
pub const POSE_SET: &str = "pose_set";
/// Method id.
pub const METHOD: &str = "method";
/// Family name.
pub const FAMILY: &str = "family";
/// Human label of the method.
pub const LABEL: &str = "label";
/// Poses (UInt64).
pub const POSES: &str = "poses";
/// Admissible poses (UInt64).
pub const ADMISSIBLE_POSES: &str = "admissible_poses";
/// 100 · admissible / poses (Float64).
pub const ADMISSIBLE_PERCENT: &str = "admissible_percent";
/// Mean μ over admissible poses (Eq. 14 on a uniform grid), null when none or for
/// workspace rows (Float64).
pub const MEAN_MU: &str = "mean_mu";
/// Median time per solve, ns (Float64; from a log-bucket histogram, see
/// [`super::TIME_QUANTILE_RELATIVE_ERROR`]).
pub const MEDIAN_NS: &str = "median_ns";
/// 95th percentile time per solve, ns (Float64, same histogram).
pub const P95_NS: &str = "p95_ns";
/// Longest solve, ns (UInt64, exact).
pub const MAX_NS: &str = "max_ns";
/// Median iterations (Float64; exact below 64, within [`super::TIME_QUANTILE_RELATIVE_ERROR`] above).
pub const MEDIAN_ITERATIONS: &str = "median_iterations";
/// Most iterations (UInt32, exact).
pub const MAX_ITERATIONS: &str = "max_iterations";
/// 99th percentile time per solve, ns (Float64, same histogram as [`MEDIAN_NS`]).
pub const P99_NS: &str = "p99_ns";

/// Continuity along a trajectory (Float64 or UInt64, null for other pose sets and for rows
/// without tensions): a *step* is `‖f_k − f_{k−1}‖_∞` between consecutive samples that both
/// have tensions (steps are not measured across a sample without). The largest step.
pub const STEP_MAX: &str = "step_max";
/// The median step.
pub const STEP_MEDIAN: &str = "step_median";
/// The largest tension rate, `max ‖f_k − f_{k−1}‖_∞ / Δt` (tension units per second).
pub const RATE_MAX: &str = "rate_max";
/// The total variation `Σ_k ‖f_k − f_{k−1}‖_1` over the measured steps.
pub const TOTAL_VARIATION: &str = "total_variation";
/// Steps larger than [`JUMP_FACTOR`] times the median step (UInt64).
pub const JUMPS: &str = "jumps";
/// The longest run of consecutive samples that are not admissible (UInt64).
pub const INADMISSIBLE_LONGEST: &str = "inadmissible_longest";
/// Poses where the method is admissible and the run's reference workspace holds too (UInt64;
/// null in files written before the column): for a workspace that is not a subset of the
/// reference (the interference-free workspace), the share of the reference it keeps.
pub const ADMISSIBLE_IN_REFERENCE: &str = "admissible_in_reference";
/// Along a trajectory with warm starts, for the methods that warm-start: median, p99 and
/// largest time of the warm solves, ns (Float64; null elsewhere), beside the cold ones.
pub const WARM_MEDIAN_NS: &str = "warm_median_ns";
/// p99 of the warm solves, ns.
pub const WARM_P99_NS: &str = "warm_p99_ns";
/// Longest warm solve, ns.
pub const WARM_MAX_NS: &str = "warm_max_ns";
/// The largest `|f_warm − f_cold|` over the samples (infinite where one had tensions and
/// the other not).
pub const WARM_GAP_MAX: &str = "warm_gap_max";
/// A step is a jump when it exceeds this multiple of the method's median step on the
/// trajectory (and 1e-9 tension units).
pub const JUMP_FACTOR: f64 = 10.0;
/// The continuity columns, in file order.
pub const CONTINUITY: [&str; 6] = [
    STEP_MAX,
    STEP_MEDIAN,
    RATE_MAX,
    TOTAL_VARIATION,
    JUMPS,
    INADMISSIBLE_LONGEST,
];

/// The fixed columns: no family parameter may take one of these names (nor start with
/// `status_`), since parameters are summary columns too.
pub const RESERVED: [&str; 36] = [
    LIMIT_MARGIN_MIN,
    LIMIT_MARGIN_P5,
    LIMIT_MARGIN_MEDIAN,
    TENSION_SPREAD_MEDIAN,
    TENSION_SPREAD_MAX,
    MU_MIN,
    MU_MEDIAN,
    MU_P95,
    MU_MAX,
    EXACT_QUANTILES,
    ROBOT,
    POSE_SET,
    METHOD,
    FAMILY,
    LABEL,
    POSES,
    ADMISSIBLE_POSES,
    ADMISSIBLE_PERCENT,
    MEAN_MU,
    MEDIAN_NS,
    P95_NS,
    MAX_NS,
    MEDIAN_ITERATIONS,
    MAX_ITERATIONS,
    P99_NS,
    STEP_MAX,
    STEP_MEDIAN,
    RATE_MAX,
    TOTAL_VARIATION,
    JUMPS,
    INADMISSIBLE_LONGEST,
    WARM_MEDIAN_NS,
    WARM_P99_NS,
    WARM_MAX_NS,
    WARM_GAP_MAX,
    ADMISSIBLE_IN_REFERENCE,
];

/// Whether `name` is a fixed column or a status count.
pub fn is_reserved(name: &str) -> bool {
    RESERVED.contains(&name) || name.starts_with("status_")
}

/// μ over the admissible rows where it is defined (Float64, nullable): the smallest.
pub const MU_MIN: &str = "mu_min";
/// The median μ ([`EXACT_QUANTILES`] says whether exact).
pub const MU_MEDIAN: &str = "mu_median";
/// The 95th percentile of μ (rank `⌊0.95 (k − 1)⌋`, 0-based, of the k values).
pub const MU_P95: &str = "mu_p95";
/// The largest μ.
pub const MU_MAX: &str = "mu_max";
/// Whether the row's medians and percentiles (μ and the per-pose outputs) are exact
/// (Boolean): they are while a row has at most [`super::EXACT_QUANTILE_LIMIT`] values of a
/// quantity, and within [`super::SKETCH_RELATIVE_ERROR`] (relative) beyond. Minima,
/// maxima and the mean are always exact.
pub const EXACT_QUANTILES: &str = "exact_quantiles";
/// The μ columns, in file order (after the timing columns).
pub const MU_STATISTICS: [&str; 4] = [MU_MIN, MU_MEDIAN, MU_P95, MU_MAX];

/// The limit margin of a pose's tensions, `min_i min(f_i − f_min,i, f_max,i − f_i)`: how far
/// the cable nearest a limit is from it (force unit). Over the admissible rows with tensions
/// (Float64, nullable): the smallest.
pub const LIMIT_MARGIN_MIN: &str = "limit_margin_min";
/// The 5th percentile of the limit margin (rank `⌊0.05 (k − 1)⌋`, 0-based, of the k values):
/// the margin all but the worst 5 % of the admissible poses keep.
pub const LIMIT_MARGIN_P5: &str = "limit_margin_p5";
/// The median limit margin.
pub const LIMIT_MARGIN_MEDIAN: &str = "limit_margin_median";
/// The tension spread of a pose, `max_i f_i − min_i f_i` (force unit): its median over the
/// admissible rows with tensions.
pub const TENSION_SPREAD_MEDIAN: &str = "tension_spread_median";
/// The largest tension spread.
pub const TENSION_SPREAD_MAX: &str = "tension_spread_max";
/// The balance columns, in file order (after [`ADMISSIBLE_IN_REFERENCE`]).
pub const BALANCE: [&str; 5] = [
    LIMIT_MARGIN_MIN,
    LIMIT_MARGIN_P5,
    LIMIT_MARGIN_MEDIAN,
    TENSION_SPREAD_MEDIAN,
    TENSION_SPREAD_MAX,
];

/// The statistics of each per-pose output, in column order.
pub const OUTPUT_STATISTICS: [&str; 3] = ["min", "median", "max"];

/// The exact mean of each per-pose output over its values (`{output}_mean`, after the three
/// [`OUTPUT_STATISTICS`]; absent in files written before it, read as no mean): for a 0/1
/// output, the share of its rows that are 1.
pub const OUTPUT_MEAN: &str = "mean";

/// The summary column of statistic `statistic` (one of [`OUTPUT_STATISTICS`]) of the
/// per-pose output `output`, e.g. `capacity_margin_median`.
pub(crate) fn output_statistic(output: &str, statistic: &str) -> String {
    format!("{output}_{statistic}")
}

/// The column counting rows with status `status` (UInt64): `status_` and the status name
/// with `-` as `_`, e.g. `status_numerical_error`.
pub(crate) fn status_count(status: &str) -> String {
    format!("status_{}", status.replace('-', "_"))
}

/// Bound on the relative error of the timing quantiles of `summary.parquet`: times are kept in
/// a log-bucket histogram (64 buckets per power of two), not one by one, so memory stays
/// bounded whatever the number of poses.
pub const TIME_QUANTILE_RELATIVE_ERROR: f64 = 0.0079;

/// A summary row keeps the values of a quantity (μ, a per-pose output) one by one, for exact
/// medians, up to this many; beyond, it keeps a log-bucket sketch (counts per bucket), whose
/// quantiles are within [`SKETCH_RELATIVE_ERROR`]. Which one a row has depends only on how
/// many values it has, so shards merge to the one-machine answer either way.
pub const EXACT_QUANTILE_LIMIT: usize = 65_536;

/// Bound on the relative error of a sketched quantile: `|q̂ − q| ≤ 0.001 |q|`.
pub const SKETCH_RELATIVE_ERROR: f64 = 0.001;

use crate::columns::{column, later};
pub use crate::columns::{ColumnSpec, ColumnType};
use ColumnType::{Boolean, Float64, Text, UInt32, UInt64};

/// The identity columns, first in the file; the parameter columns follow them.
pub const IDENTITY_COLUMNS: [ColumnSpec; 5] = [
    column(ROBOT, Text, false, ""),
    column(POSE_SET, Text, false, ""),
    column(METHOD, Text, false, ""),
    column(FAMILY, Text, false, ""),
    column(LABEL, Text, false, ""),
];

/// The counts and times after the parameter columns; one [`status_count`] column per status
/// follows them.
pub const COUNT_COLUMNS: [ColumnSpec; 10] = [
    column(POSES, UInt64, false, ""),
    column(ADMISSIBLE_POSES, UInt64, false, ""),
    column(ADMISSIBLE_PERCENT, Float64, false, "%"),
    column(MEAN_MU, Float64, true, "force"),
    column(MEDIAN_NS, Float64, false, "ns"),
    column(P95_NS, Float64, false, "ns"),
    later(column(P99_NS, Float64, false, "ns")),
    column(MAX_NS, UInt64, false, "ns"),
    column(MEDIAN_ITERATIONS, Float64, false, ""),
    column(MAX_ITERATIONS, UInt32, false, ""),
];

/// The columns after the status counts; the per-pose outputs' statistics follow them.
pub const TAIL_COLUMNS: [ColumnSpec; 21] = [
    later(column(STEP_MAX, Float64, true, "force")),
    later(column(STEP_MEDIAN, Float64, true, "force")),
    later(column(RATE_MAX, Float64, true, "force/s")),
    later(column(TOTAL_VARIATION, Float64, true, "force")),
    later(column(JUMPS, UInt64, true, "")),
    later(column(INADMISSIBLE_LONGEST, UInt64, true, "")),
    later(column(WARM_MEDIAN_NS, Float64, true, "ns")),
    later(column(WARM_P99_NS, Float64, true, "ns")),
    later(column(WARM_MAX_NS, Float64, true, "ns")),
    later(column(WARM_GAP_MAX, Float64, true, "force")),
    later(column(MU_MIN, Float64, true, "force")),
    later(column(MU_MEDIAN, Float64, true, "force")),
    later(column(MU_P95, Float64, true, "force")),
    later(column(MU_MAX, Float64, true, "force")),
    later(column(EXACT_QUANTILES, Boolean, false, "")),
    later(column(ADMISSIBLE_IN_REFERENCE, UInt64, true, "")),
    later(column(LIMIT_MARGIN_MIN, Float64, true, "force")),
    later(column(LIMIT_MARGIN_P5, Float64, true, "force")),
    later(column(LIMIT_MARGIN_MEDIAN, Float64, true, "force")),
    later(column(TENSION_SPREAD_MEDIAN, Float64, true, "force")),
    later(column(TENSION_SPREAD_MAX, Float64, true, "force")),
];

/// The columns a run's families add, in file order: one per parameter name (numbers Float64,
/// words and lists String), one count per status, three statistics per per-pose output.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Layout {
    /// Parameter columns: name and whether it holds numbers (Float64) or text (String).
    pub params: Vec<(String, bool)>,
    /// Every status name a row can have ([`status_count`] columns).
    pub statuses: Vec<String>,
    /// The per-pose outputs ([`output_statistic`] columns).
    pub outputs: Vec<String>,
}

impl Layout {
    /// Every column of a file with this layout, in file order: name, type, nullable.
    pub fn columns(&self) -> Vec<(String, ColumnType, bool)> {
        let fixed = |specs: &[ColumnSpec]| {
            specs
                .iter()
                .map(|c| (c.name.to_string(), c.kind, c.nullable))
                .collect::<Vec<_>>()
        };
        let mut columns = fixed(&IDENTITY_COLUMNS);
        columns.extend(
            self.params
                .iter()
                .map(|(name, numeric)| (name.clone(), if *numeric { Float64 } else { Text }, true)),
        );
        columns.extend(fixed(&COUNT_COLUMNS));
        columns.extend(
            self.statuses
                .iter()
                .map(|s| (status_count(s), UInt64, false)),
        );
        columns.extend(fixed(&TAIL_COLUMNS));
        for o in &self.outputs {
            for statistic in OUTPUT_STATISTICS {
                columns.push((output_statistic(o, statistic), Float64, true));
            }
            columns.push((output_statistic(o, OUTPUT_MEAN), Float64, true));
        }
        columns
    }
}

/// The fixed column `name` of the contract's tables.
///
/// # Panics
/// When `name` is not one of [`IDENTITY_COLUMNS`], [`COUNT_COLUMNS`], [`TAIL_COLUMNS`]: the
/// callers pass this module's constants (held by a unit test).
pub fn fixed(name: &str) -> &'static ColumnSpec {
    IDENTITY_COLUMNS
        .iter()
        .chain(&COUNT_COLUMNS)
        .chain(&TAIL_COLUMNS)
        .find(|c| c.name == name)
        .expect("a column of the contract's tables")
}

/// Continuity of a method's tensions along a trajectory ([`CONTINUITY`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continuity {
    /// [`STEP_MAX`].
    pub step_max: f64,
    /// [`STEP_MEDIAN`].
    pub step_median: f64,
    /// [`RATE_MAX`].
    pub rate_max: f64,
    /// [`TOTAL_VARIATION`].
    pub total_variation: f64,
    /// [`JUMPS`].
    pub jumps: u64,
}

/// The warm solves along a trajectory ([`WARM_MEDIAN_NS`] …).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WarmTimes {
    /// [`WARM_MEDIAN_NS`].
    pub median_ns: f64,
    /// [`WARM_P99_NS`].
    pub p99_ns: f64,
    /// [`WARM_MAX_NS`].
    pub max_ns: f64,
    /// [`WARM_GAP_MAX`].
    pub gap_max: f64,
}

/// μ over the admissible rows where it is defined ([`MU_STATISTICS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuStatistics {
    /// [`MU_MIN`].
    pub min: f64,
    /// [`MU_MEDIAN`].
    pub median: f64,
    /// [`MU_P95`].
    pub p95: f64,
    /// [`MU_MAX`].
    pub max: f64,
}

/// How far a method's tensions keep from the limits and how evenly they share the load, over
/// its admissible rows with tensions ([`BALANCE`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Balance {
    /// [`LIMIT_MARGIN_MIN`].
    pub margin_min: f64,
    /// [`LIMIT_MARGIN_P5`].
    pub margin_p5: f64,
    /// [`LIMIT_MARGIN_MEDIAN`].
    pub margin_median: f64,
    /// [`TENSION_SPREAD_MEDIAN`].
    pub spread_median: f64,
    /// [`TENSION_SPREAD_MAX`].
    pub spread_max: f64,
}

/// One row of `summary.parquet`, typed: what the runner writes and the report reads. A null
/// column is `None` (or a missing map entry), never NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// [`ROBOT`].
    pub robot: String,
    /// [`POSE_SET`].
    pub pose_set: String,
    /// [`METHOD`].
    pub method: String,
    /// [`FAMILY`].
    pub family: String,
    /// [`LABEL`].
    pub label: String,
    /// The parameter columns this row's method has a value in: a number column's value is
    /// [`ParamRecord::Number`] (infinity included), a text column's [`ParamRecord::Text`].
    pub params: std::collections::BTreeMap<String, crate::ParamRecord>,
    /// [`POSES`].
    pub poses: u64,
    /// [`ADMISSIBLE_POSES`].
    pub admissible_poses: u64,
    /// [`ADMISSIBLE_PERCENT`].
    pub admissible_percent: f64,
    /// [`MEAN_MU`].
    pub mean_mu: Option<f64>,
    /// [`MEDIAN_NS`].
    pub median_ns: f64,
    /// [`P95_NS`].
    pub p95_ns: f64,
    /// [`P99_NS`] (NaN in files written before the column).
    pub p99_ns: f64,
    /// [`MAX_NS`].
    pub max_ns: u64,
    /// [`MEDIAN_ITERATIONS`].
    pub median_iterations: f64,
    /// [`MAX_ITERATIONS`].
    pub max_iterations: u32,
    /// Rows per status, every status of the layout (zeros included).
    pub statuses: std::collections::BTreeMap<String, u64>,
    /// Continuity along a trajectory; `None` elsewhere and where no step was measured.
    pub continuity: Option<Continuity>,
    /// [`INADMISSIBLE_LONGEST`]; `None` off trajectories.
    pub inadmissible_longest: Option<u64>,
    /// [`ADMISSIBLE_IN_REFERENCE`]; `None` in files written before it.
    pub admissible_in_reference: Option<u64>,
    /// Warm solves, where any were made.
    pub warm: Option<WarmTimes>,
    /// μ statistics, where defined.
    pub mu: Option<MuStatistics>,
    /// Limit margin and tension spread, where the method has tensions on admissible rows;
    /// `None` in files written before the columns.
    pub balance: Option<Balance>,
    /// [`EXACT_QUANTILES`] (true in files written before the column).
    pub exact_quantiles: bool,
    /// Per declared output with values on this row: its minimum, median and maximum
    /// ([`OUTPUT_STATISTICS`]); outputs null on this row are absent.
    pub outputs: std::collections::BTreeMap<String, [f64; 3]>,
    /// Per declared output with values on this row: its exact mean ([`OUTPUT_MEAN`]); absent
    /// where it has none or the file predates the column.
    pub output_means: std::collections::BTreeMap<String, f64>,
}

impl SummaryRow {
    /// Rows with status `status` (0 when the layout has no such status).
    pub fn status(&self, status: &str) -> u64 {
        self.statuses.get(status).copied().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn status_columns_are_identifiers() {
        assert_eq!(
            super::status_count("numerical-error"),
            "status_numerical_error"
        );
        assert_eq!(super::status_count("solved"), "status_solved");
    }
}
