//! `summary.parquet` as a polars frame and back, built from the column tables of
//! [`crate::summary`]: the runner writes with [`summary_frame`], the report reads with
//! [`summary_rows`], so the two cannot disagree on a name, a type or a null.

use crate::summary::{
    self as col, Balance, ColumnType, Continuity, Layout, MuStatistics, SummaryRow, WarmTimes,
};
use crate::ParamRecord;
use polars::prelude::*;
use std::collections::BTreeMap;

/// A file that does not hold the contract's columns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContractError {
    /// A column the contract requires is missing.
    #[error("column `{0}` is missing")]
    Missing(String),
    /// A column has another type than the contract's.
    #[error("column `{name}` is {found}, the contract says {expected}")]
    Type {
        /// Column name.
        name: String,
        /// The contract's type.
        expected: &'static str,
        /// The file's type.
        found: String,
    },
    /// A column that is never null holds a null.
    #[error("column `{name}` is null at row {row}")]
    Null {
        /// Column name.
        name: String,
        /// 0-based row.
        row: usize,
    },
    /// polars failed building the frame.
    #[error("{0}")]
    Polars(String),
}

/// The polars type of a contract column type.
pub fn polars_type(kind: ColumnType) -> DataType {
    match kind {
        ColumnType::Text => DataType::String,
        ColumnType::Float64 => DataType::Float64,
        ColumnType::UInt64 => DataType::UInt64,
        ColumnType::UInt32 => DataType::UInt32,
        ColumnType::Boolean => DataType::Boolean,
    }
}

/// The summary frame of `rows`, its columns in the order and with the types of
/// [`Layout::columns`].
pub fn summary_frame(layout: &Layout, rows: &[SummaryRow]) -> Result<DataFrame, ContractError> {
    let mut columns: Vec<Column> = Vec::new();
    let text =
        |f: fn(&SummaryRow) -> &str| rows.iter().map(|r| f(r).to_string()).collect::<Vec<_>>();
    for (spec, values) in col::IDENTITY_COLUMNS.iter().zip([
        text(|r| &r.robot),
        text(|r| &r.pose_set),
        text(|r| &r.method),
        text(|r| &r.family),
        text(|r| &r.label),
    ]) {
        columns.push(Column::new(spec.name.into(), values));
    }
    columns.extend(param_columns_of(layout, rows));
    let floats = |f: &dyn Fn(&SummaryRow) -> f64| rows.iter().map(f).collect::<Vec<_>>();
    let nullable = |f: &dyn Fn(&SummaryRow) -> Option<f64>| rows.iter().map(f).collect::<Vec<_>>();
    let counts = |f: &dyn Fn(&SummaryRow) -> u64| rows.iter().map(f).collect::<Vec<_>>();
    columns.extend([
        Column::new(col::POSES.into(), counts(&|r| r.poses)),
        Column::new(
            col::ADMISSIBLE_POSES.into(),
            counts(&|r| r.admissible_poses),
        ),
        Column::new(
            col::ADMISSIBLE_PERCENT.into(),
            floats(&|r| r.admissible_percent),
        ),
        Column::new(col::MEAN_MU.into(), nullable(&|r| r.mean_mu)),
        Column::new(col::MEDIAN_NS.into(), floats(&|r| r.median_ns)),
        Column::new(col::P95_NS.into(), floats(&|r| r.p95_ns)),
        Column::new(col::P99_NS.into(), floats(&|r| r.p99_ns)),
        Column::new(col::MAX_NS.into(), counts(&|r| r.max_ns)),
        Column::new(
            col::MEDIAN_ITERATIONS.into(),
            floats(&|r| r.median_iterations),
        ),
        Column::new(
            col::MAX_ITERATIONS.into(),
            rows.iter().map(|r| r.max_iterations).collect::<Vec<_>>(),
        ),
    ]);
    for s in &layout.statuses {
        columns.push(Column::new(
            col::status_count(s).into(),
            counts(&|r| r.status(s)),
        ));
    }
    columns.extend(tail_columns(layout, rows));
    let frame =
        DataFrame::new_infer_height(columns).map_err(|e| ContractError::Polars(e.to_string()))?;
    debug_assert!(frame
        .get_column_names()
        .iter()
        .map(|n| n.as_str())
        .eq(layout.columns().iter().map(|c| c.0.as_str())));
    Ok(frame)
}

/// The parameter columns of `rows`: numbers, or text for parameters that are not all numbers.
fn param_columns_of(layout: &Layout, rows: &[SummaryRow]) -> Vec<Column> {
    let mut columns = Vec::new();
    for (name, numeric) in &layout.params {
        let values = rows.iter().map(|r| r.params.get(name));
        columns.push(if *numeric {
            let v: Vec<Option<f64>> = values.map(|v| v.and_then(ParamRecord::as_number)).collect();
            Column::new(name.into(), v)
        } else {
            let v: Vec<Option<String>> = values
                .map(|v| {
                    v.map(|v| match v {
                        ParamRecord::Text(t) => t.clone(),
                        ParamRecord::Number(x) => crate::format_number(*x),
                    })
                })
                .collect();
            Column::new(name.into(), v)
        });
    }
    columns
}

/// The columns after the status counts: continuity, warm times, μ statistics, exactness and
/// the outputs' statistics.
fn tail_columns(layout: &Layout, rows: &[SummaryRow]) -> Vec<Column> {
    let nullable = |f: &dyn Fn(&SummaryRow) -> Option<f64>| rows.iter().map(f).collect::<Vec<_>>();
    let mut columns = Vec::new();
    let continuity = |f: fn(&Continuity) -> f64| nullable(&|r| r.continuity.as_ref().map(f));
    let warm = |f: fn(&WarmTimes) -> f64| nullable(&|r| r.warm.as_ref().map(f));
    let mu = |f: fn(&MuStatistics) -> f64| nullable(&|r| r.mu.as_ref().map(f));
    columns.extend([
        Column::new(col::STEP_MAX.into(), continuity(|c| c.step_max)),
        Column::new(col::STEP_MEDIAN.into(), continuity(|c| c.step_median)),
        Column::new(col::RATE_MAX.into(), continuity(|c| c.rate_max)),
        Column::new(
            col::TOTAL_VARIATION.into(),
            continuity(|c| c.total_variation),
        ),
        Column::new(
            col::JUMPS.into(),
            rows.iter()
                .map(|r| r.continuity.map(|c| c.jumps))
                .collect::<Vec<_>>(),
        ),
        Column::new(
            col::INADMISSIBLE_LONGEST.into(),
            rows.iter()
                .map(|r| r.inadmissible_longest)
                .collect::<Vec<_>>(),
        ),
        Column::new(col::WARM_MEDIAN_NS.into(), warm(|w| w.median_ns)),
        Column::new(col::WARM_P99_NS.into(), warm(|w| w.p99_ns)),
        Column::new(col::WARM_MAX_NS.into(), warm(|w| w.max_ns)),
        Column::new(col::WARM_GAP_MAX.into(), warm(|w| w.gap_max)),
        Column::new(col::MU_MIN.into(), mu(|m| m.min)),
        Column::new(col::MU_MEDIAN.into(), mu(|m| m.median)),
        Column::new(col::MU_P95.into(), mu(|m| m.p95)),
        Column::new(col::MU_MAX.into(), mu(|m| m.max)),
        Column::new(
            col::EXACT_QUANTILES.into(),
            rows.iter().map(|r| r.exact_quantiles).collect::<Vec<_>>(),
        ),
        Column::new(
            col::ADMISSIBLE_IN_REFERENCE.into(),
            rows.iter()
                .map(|r| r.admissible_in_reference)
                .collect::<Vec<_>>(),
        ),
    ]);
    let balance = |f: fn(&Balance) -> f64| nullable(&|r| r.balance.as_ref().map(f));
    let balance_values: [fn(&Balance) -> f64; 5] = [
        |b| b.margin_min,
        |b| b.margin_p5,
        |b| b.margin_median,
        |b| b.spread_median,
        |b| b.spread_max,
    ];
    for (name, value) in col::BALANCE.into_iter().zip(balance_values) {
        columns.push(Column::new(name.into(), balance(value)));
    }
    for o in &layout.outputs {
        for (k, statistic) in col::OUTPUT_STATISTICS.iter().enumerate() {
            columns.push(Column::new(
                col::output_statistic(o, statistic).into(),
                nullable(&|r| r.outputs.get(o).map(|v| v[k])),
            ));
        }
        columns.push(Column::new(
            col::output_statistic(o, col::OUTPUT_MEAN).into(),
            nullable(&|r| r.output_means.get(o).copied()),
        ));
    }
    columns
}

/// The columns of a frame read against the contract.
struct Reader<'a> {
    df: &'a DataFrame,
}

impl Reader<'_> {
    /// The column `name`, checked to have type `kind`; `None` when it is absent and was added
    /// later.
    fn checked(
        &self,
        name: &str,
        kind: ColumnType,
        added_later: bool,
    ) -> Result<Option<&Column>, ContractError> {
        let Ok(column) = self.df.column(name) else {
            return if added_later {
                Ok(None)
            } else {
                Err(ContractError::Missing(name.to_string()))
            };
        };
        // A column of nulls only may come back typed Null: it holds no value of another type.
        if column.dtype() != &polars_type(kind) && column.dtype() != &DataType::Null {
            return Err(ContractError::Type {
                name: name.to_string(),
                expected: kind.name(),
                found: column.dtype().to_string(),
            });
        }
        Ok(Some(column))
    }

    /// A numeric column cast to `target`, `None` where null (everywhere, when absent).
    fn cast(
        &self,
        name: &str,
        kind: ColumnType,
        added_later: bool,
        target: DataType,
    ) -> Result<Option<Column>, ContractError> {
        self.checked(name, kind, added_later)?
            .map(|c| c.cast(&target))
            .transpose()
            .map_err(|e| ContractError::Polars(e.to_string()))
    }

    fn floats(
        &self,
        name: &str,
        kind: ColumnType,
        later: bool,
    ) -> Result<Vec<Option<f64>>, ContractError> {
        Ok(match self.cast(name, kind, later, DataType::Float64)? {
            Some(c) => c
                .f64()
                .map_err(|e| ContractError::Polars(e.to_string()))?
                .iter()
                .collect(),
            None => vec![None; self.df.height()],
        })
    }

    fn unsigned(
        &self,
        name: &str,
        kind: ColumnType,
        later: bool,
    ) -> Result<Vec<Option<u64>>, ContractError> {
        Ok(match self.cast(name, kind, later, DataType::UInt64)? {
            Some(c) => c
                .u64()
                .map_err(|e| ContractError::Polars(e.to_string()))?
                .iter()
                .collect(),
            None => vec![None; self.df.height()],
        })
    }

    fn texts(&self, name: &str) -> Result<Vec<Option<String>>, ContractError> {
        Ok(
            match self.cast(name, ColumnType::Text, false, DataType::String)? {
                Some(c) => c
                    .str()
                    .map_err(|e| ContractError::Polars(e.to_string()))?
                    .iter()
                    .map(|v| v.map(str::to_string))
                    .collect(),
                None => vec![None; self.df.height()],
            },
        )
    }

    fn booleans(
        &self,
        name: &str,
        later: bool,
    ) -> Result<Option<Vec<Option<bool>>>, ContractError> {
        self.cast(name, ColumnType::Boolean, later, DataType::Boolean)?
            .map(|c| {
                c.bool()
                    .map(|v| v.iter().collect())
                    .map_err(|e| ContractError::Polars(e.to_string()))
            })
            .transpose()
    }

    /// A fixed nullable float column.
    fn float(&self, name: &str) -> Result<Vec<Option<f64>>, ContractError> {
        let spec = col::fixed(name);
        self.floats(spec.name, spec.kind, spec.added_later)
    }

    /// A fixed never-null float column: NaN throughout when absent and added later.
    fn float_required(&self, name: &str) -> Result<Vec<f64>, ContractError> {
        let spec = col::fixed(name);
        if spec.added_later && self.df.column(name).is_err() {
            return Ok(vec![f64::NAN; self.df.height()]);
        }
        required(name, self.floats(spec.name, spec.kind, false)?)
    }

    /// A fixed never-null count column.
    fn count_required(&self, name: &str) -> Result<Vec<u64>, ContractError> {
        let spec = col::fixed(name);
        required(name, self.unsigned(spec.name, spec.kind, false)?)
    }
}

/// Every value of a never-null column.
fn required<T>(name: &str, values: Vec<Option<T>>) -> Result<Vec<T>, ContractError> {
    values
        .into_iter()
        .enumerate()
        .map(|(row, v)| {
            v.ok_or_else(|| ContractError::Null {
                name: name.to_string(),
                row,
            })
        })
        .collect()
}

/// A column's name and its values.
type NamedColumn<T> = (String, Vec<T>);

/// An output's name and its minimum, median and maximum columns.
/// An output's name, its three statistics and its mean (all null in files before the mean).
type OutputColumns = (String, [Vec<Option<f64>>; 3], Vec<Option<f64>>);

/// The parameter columns of `layout` present in `df` (a column is absent when no method of
/// the file has the parameter).
fn param_columns(
    read: &Reader<'_>,
    layout: &Layout,
) -> Result<Vec<NamedColumn<Option<ParamRecord>>>, ContractError> {
    let mut params = Vec::new();
    for (name, numeric) in &layout.params {
        if read.df.column(name).is_err() {
            continue;
        }
        let values: Vec<Option<ParamRecord>> = if *numeric {
            let values = read.floats(name, ColumnType::Float64, false)?;
            values
                .into_iter()
                .map(|v| v.map(ParamRecord::Number))
                .collect()
        } else {
            let values = read.texts(name)?;
            values
                .into_iter()
                .map(|v| v.map(ParamRecord::Text))
                .collect()
        };
        params.push((name.clone(), values));
    }
    Ok(params)
}

/// The output statistics of `layout` present in `df` (files written before output statistics
/// existed have none of an output's three columns).
fn output_columns(read: &Reader<'_>, layout: &Layout) -> Result<Vec<OutputColumns>, ContractError> {
    let mut outputs = Vec::new();
    for o in &layout.outputs {
        let names = col::OUTPUT_STATISTICS.map(|st| col::output_statistic(o, st));
        if names.iter().all(|c| read.df.column(c).is_err()) {
            continue;
        }
        let [a, b, c] = names;
        let one = |name: &str| read.floats(name, ColumnType::Float64, false);
        let mean = read.floats(
            &col::output_statistic(o, col::OUTPUT_MEAN),
            ColumnType::Float64,
            true,
        )?;
        outputs.push((o.clone(), [one(&a)?, one(&b)?, one(&c)?], mean));
    }
    Ok(outputs)
}

/// All of `columns` at row `i`, or `None` when any is null.
fn all_at<const N: usize>(columns: [&[Option<f64>]; N], i: usize) -> Option<[f64; N]> {
    let mut out = [0.0; N];
    for (o, c) in out.iter_mut().zip(columns) {
        *o = c[i]?;
    }
    Some(out)
}

/// The rows of a summary frame, checked against the contract for `layout`: every required
/// column present with its type, no null where the contract has none.
pub fn summary_rows(layout: &Layout, df: &DataFrame) -> Result<Vec<SummaryRow>, ContractError> {
    let columns = SummaryColumns::read(layout, &Reader { df })?;
    Ok((0..df.height()).map(|i| columns.row(i)).collect())
}

/// Every column of a summary frame, read and checked.
struct SummaryColumns {
    /// Robot, pose set, method, family and label.
    identity: [Vec<String>; 5],
    params: Vec<NamedColumn<Option<ParamRecord>>>,
    /// Poses, admissible poses, largest time and largest iteration count.
    counts: [Vec<u64>; 4],
    /// Admissible percentage, median, p95 and p99 times, median iterations.
    floats: [Vec<f64>; 5],
    mean_mu: Vec<Option<f64>>,
    statuses: Vec<NamedColumn<u64>>,
    continuity: Vec<Vec<Option<f64>>>,
    jumps: Vec<Option<u64>>,
    longest: Vec<Option<u64>>,
    in_reference: Vec<Option<u64>>,
    warm: Vec<Vec<Option<f64>>>,
    mu: Vec<Vec<Option<f64>>>,
    balance: Vec<Vec<Option<f64>>>,
    exact: Vec<bool>,
    outputs: Vec<OutputColumns>,
}

impl SummaryColumns {
    fn read(layout: &Layout, read: &Reader<'_>) -> Result<Self, ContractError> {
        let text = |name: &str| required(name, read.texts(name)?);
        let identity = [
            text(col::ROBOT)?,
            text(col::POSE_SET)?,
            text(col::METHOD)?,
            text(col::FAMILY)?,
            text(col::LABEL)?,
        ];
        let counts = [
            read.count_required(col::POSES)?,
            read.count_required(col::ADMISSIBLE_POSES)?,
            read.count_required(col::MAX_NS)?,
            read.count_required(col::MAX_ITERATIONS)?,
        ];
        let floats = [
            read.float_required(col::ADMISSIBLE_PERCENT)?,
            read.float_required(col::MEDIAN_NS)?,
            read.float_required(col::P95_NS)?,
            read.float_required(col::P99_NS)?,
            read.float_required(col::MEDIAN_ITERATIONS)?,
        ];
        let statuses = layout
            .statuses
            .iter()
            .map(|s| {
                let name = col::status_count(s);
                let values = read.unsigned(&name, ColumnType::UInt64, false)?;
                Ok((s.clone(), required(&name, values)?))
            })
            .collect::<Result<_, ContractError>>()?;
        let many = |names: &[&str]| -> Result<Vec<Vec<Option<f64>>>, ContractError> {
            names.iter().map(|n| read.float(n)).collect()
        };
        let warm_names = [
            col::WARM_MEDIAN_NS,
            col::WARM_P99_NS,
            col::WARM_MAX_NS,
            col::WARM_GAP_MAX,
        ];
        let exact = match read.booleans(col::EXACT_QUANTILES, true)? {
            Some(values) => required(col::EXACT_QUANTILES, values)?,
            None => vec![true; read.df.height()],
        };
        Ok(SummaryColumns {
            identity,
            params: param_columns(read, layout)?,
            counts,
            floats,
            mean_mu: read.float(col::MEAN_MU)?,
            statuses,
            continuity: many(&col::CONTINUITY[..4])?,
            jumps: read.unsigned(col::JUMPS, ColumnType::UInt64, true)?,
            longest: read.unsigned(col::INADMISSIBLE_LONGEST, ColumnType::UInt64, true)?,
            in_reference: read.unsigned(col::ADMISSIBLE_IN_REFERENCE, ColumnType::UInt64, true)?,
            warm: many(&warm_names)?,
            mu: many(&col::MU_STATISTICS)?,
            balance: many(&col::BALANCE)?,
            exact,
            outputs: output_columns(read, layout)?,
        })
    }

    /// Row `i`'s balance columns, where none is null.
    fn balance_at(&self, i: usize) -> Option<Balance> {
        let b = &self.balance;
        all_at([&b[0][..], &b[1], &b[2], &b[3], &b[4]], i).map(|b| Balance {
            margin_min: b[0],
            margin_p5: b[1],
            margin_median: b[2],
            spread_median: b[3],
            spread_max: b[4],
        })
    }

    /// Row `i`.
    fn row(&self, i: usize) -> SummaryRow {
        fn four(c: &[Vec<Option<f64>>]) -> [&[Option<f64>]; 4] {
            [&c[0], &c[1], &c[2], &c[3]]
        }
        let [robot, pose_set, method, family, label] = &self.identity;
        let [poses, admissible, max_ns, max_iterations] = &self.counts;
        let [percent, median, p95, p99, median_iterations] = &self.floats;
        SummaryRow {
            robot: robot[i].clone(),
            pose_set: pose_set[i].clone(),
            method: method[i].clone(),
            family: family[i].clone(),
            label: label[i].clone(),
            params: self
                .params
                .iter()
                .filter_map(|(name, v)| Some((name.clone(), v[i].clone()?)))
                .collect(),
            poses: poses[i],
            admissible_poses: admissible[i],
            admissible_percent: percent[i],
            mean_mu: self.mean_mu[i],
            median_ns: median[i],
            p95_ns: p95[i],
            p99_ns: p99[i],
            max_ns: max_ns[i],
            median_iterations: median_iterations[i],
            // The type check held the column to UInt32.
            max_iterations: u32::try_from(max_iterations[i]).unwrap_or(u32::MAX),
            statuses: self
                .statuses
                .iter()
                .map(|(s, v)| (s.clone(), v[i]))
                .collect(),
            continuity: all_at(four(&self.continuity), i).and_then(|c| {
                Some(Continuity {
                    step_max: c[0],
                    step_median: c[1],
                    rate_max: c[2],
                    total_variation: c[3],
                    jumps: self.jumps[i]?,
                })
            }),
            inadmissible_longest: self.longest[i],
            admissible_in_reference: self.in_reference[i],
            warm: all_at(four(&self.warm), i).map(|w| WarmTimes {
                median_ns: w[0],
                p99_ns: w[1],
                max_ns: w[2],
                gap_max: w[3],
            }),
            mu: all_at(four(&self.mu), i).map(|m| MuStatistics {
                min: m[0],
                median: m[1],
                p95: m[2],
                max: m[3],
            }),
            balance: self.balance_at(i),
            exact_quantiles: self.exact[i],
            outputs: self
                .outputs
                .iter()
                .filter_map(|(o, [lo, mid, hi], _)| {
                    Some((o.clone(), all_at([&lo[..], &mid[..], &hi[..]], i)?))
                })
                .collect::<BTreeMap<_, _>>(),
            output_means: self
                .outputs
                .iter()
                .filter_map(|(o, _, mean)| Some((o.clone(), mean[i]?)))
                .collect::<BTreeMap<_, _>>(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout() -> Layout {
        Layout {
            params: vec![("p".into(), true), ("constraint".into(), false)],
            statuses: vec!["solved".into(), "infeasible".into()],
            outputs: vec!["margin".into()],
        }
    }

    /// Rows covering every kind of value: nulls, infinite and NaN numbers, absent parameters
    /// and outputs, trajectories with and without warm solves.
    fn rows() -> Vec<SummaryRow> {
        let base = SummaryRow {
            robot: "r".into(),
            pose_set: "grid".into(),
            method: "static-workspace".into(),
            family: "static-workspace".into(),
            label: "static workspace".into(),
            params: BTreeMap::new(),
            poses: 10,
            admissible_poses: 7,
            admissible_percent: 70.0,
            mean_mu: None,
            median_ns: 12.5,
            p95_ns: 20.0,
            p99_ns: f64::NAN,
            max_ns: u64::MAX / 3,
            median_iterations: 0.0,
            max_iterations: u32::MAX,
            statuses: [("solved".to_string(), 7), ("infeasible".to_string(), 3)].into(),
            continuity: None,
            inadmissible_longest: None,
            admissible_in_reference: None,
            warm: None,
            mu: None,
            balance: None,
            exact_quantiles: true,
            outputs: BTreeMap::new(),
            output_means: BTreeMap::new(),
        };
        let method = SummaryRow {
            method: "pnorm-pinf".into(),
            family: "pnorm".into(),
            label: "p = ∞".into(),
            params: [
                ("p".to_string(), ParamRecord::Number(f64::INFINITY)),
                ("constraint".to_string(), ParamRecord::Text("none".into())),
            ]
            .into(),
            mean_mu: Some(42.0),
            continuity: Some(Continuity {
                step_max: 1.0,
                step_median: 0.25,
                rate_max: f64::INFINITY,
                total_variation: 3.0,
                jumps: 2,
            }),
            inadmissible_longest: Some(0),
            admissible_in_reference: Some(3),
            warm: Some(WarmTimes {
                median_ns: 1.0,
                p99_ns: 2.0,
                max_ns: 3.0,
                gap_max: f64::INFINITY,
            }),
            mu: Some(MuStatistics {
                min: 0.0,
                median: 40.0,
                p95: 60.0,
                max: 99.0,
            }),
            balance: Some(Balance {
                margin_min: 0.0,
                margin_p5: 1.5,
                margin_median: 30.0,
                spread_median: 80.0,
                spread_max: f64::INFINITY,
            }),
            exact_quantiles: false,
            outputs: [("margin".to_string(), [-1.0, 0.5, 2.0])].into(),
            output_means: [("margin".to_string(), 0.75)].into(),
            ..base.clone()
        };
        let no_steps = SummaryRow {
            method: "b".into(),
            params: [("p".to_string(), ParamRecord::Number(2.0))].into(),
            inadmissible_longest: Some(4),
            admissible_in_reference: None,
            ..base.clone()
        };
        vec![base, method, no_steps]
    }

    /// NaN ≠ NaN: rows compared through their debug text, which prints NaN as `NaN`.
    fn same(a: &[SummaryRow], b: &[SummaryRow]) -> bool {
        format!("{a:?}") == format!("{b:?}")
    }

    #[test]
    fn rows_written_read_back_equal() {
        let frame = summary_frame(&layout(), &rows()).unwrap();
        let names: Vec<String> = frame
            .get_column_names()
            .iter()
            .map(|n| n.to_string())
            .collect();
        let expected: Vec<String> = layout().columns().into_iter().map(|c| c.0).collect();
        assert_eq!(names, expected);
        for (name, kind, _) in layout().columns() {
            assert_eq!(
                frame.column(&name).unwrap().dtype(),
                &polars_type(kind),
                "{name}"
            );
        }
        let back = summary_rows(&layout(), &frame).unwrap();
        assert!(same(&back, &rows()), "{back:#?}");
    }

    #[test]
    fn a_file_off_the_contract_is_refused_by_name() {
        let frame = summary_frame(&layout(), &rows()).unwrap();
        let missing = frame.drop(col::MAX_NS).unwrap();
        assert_eq!(
            summary_rows(&layout(), &missing).unwrap_err(),
            ContractError::Missing(col::MAX_NS.into())
        );
        let mut retyped = frame.clone();
        let as_float = retyped
            .column(col::POSES)
            .unwrap()
            .cast(&DataType::Float64)
            .unwrap();
        retyped.with_column(as_float).unwrap();
        assert!(matches!(
            summary_rows(&layout(), &retyped).unwrap_err(),
            ContractError::Type { name, .. } if name == col::POSES
        ));
        let mut nulled = frame.clone();
        let nulls = Column::new(col::ADMISSIBLE_POSES.into(), [Some(1u64), None, Some(2)]);
        nulled.with_column(nulls).unwrap();
        assert_eq!(
            summary_rows(&layout(), &nulled).unwrap_err(),
            ContractError::Null {
                name: col::ADMISSIBLE_POSES.into(),
                row: 1
            }
        );
        let status = col::status_count("infeasible");
        let no_status = frame.drop(&status).unwrap();
        assert_eq!(
            summary_rows(&layout(), &no_status).unwrap_err(),
            ContractError::Missing(status)
        );
    }

    /// A file written before the later columns existed reads with them null (or NaN, or
    /// `exact_quantiles` true), never refused.
    #[test]
    fn files_older_than_a_column_read_it_as_absent() {
        let frame = summary_frame(&layout(), &rows()).unwrap();
        let later: Vec<&str> = col::COUNT_COLUMNS
            .iter()
            .chain(&col::TAIL_COLUMNS)
            .filter(|c| c.added_later)
            .map(|c| c.name)
            .collect();
        let old = frame.drop_many(later.iter().copied());
        let back = summary_rows(&layout(), &old).unwrap();
        for row in &back {
            assert!(row.p99_ns.is_nan() && row.continuity.is_none() && row.warm.is_none());
            assert!(row.mu.is_none() && row.inadmissible_longest.is_none() && row.exact_quantiles);
        }
        assert_eq!(back[1].mean_mu, Some(42.0));
    }

    #[test]
    fn every_fixed_name_has_one_spec() {
        let all: Vec<&str> = col::IDENTITY_COLUMNS
            .iter()
            .chain(&col::COUNT_COLUMNS)
            .chain(&col::TAIL_COLUMNS)
            .map(|c| c.name)
            .collect();
        for name in &all {
            assert_eq!(col::fixed(name).name, *name);
            assert!(col::is_reserved(name), "{name} is not reserved");
        }
        let unique: std::collections::BTreeSet<_> = all.iter().collect();
        assert_eq!(unique.len(), all.len());
        assert_eq!(all.len(), col::RESERVED.len());
    }
}
