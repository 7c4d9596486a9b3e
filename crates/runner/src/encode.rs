//! Encoding solved batches into `poses.parquet` row groups, one column per parallel task.
//!
//! The generic polars writer picks an encoding per column by trying a dictionary on every
//! numeric column (a cardinality estimate over all values), and compresses pages lazily on the
//! thread that writes the file. Here every column's encoding is known in advance:
//! - per-pose columns (`pose_id`, coordinates) are dictionaries of the batch's poses, and the
//!   string columns (`robot`, `pose_set`, `method`, `status`) dictionaries of their few values,
//!   all keyed by indices the runner already has (pose, method, status), so nothing is hashed;
//! - per-row numbers (tensions, μ, residual, iterations, time) are plain: they have no repeats
//!   a dictionary could use;
//! - each column is encoded and LZ4-compressed as one task on the rayon pool that runs the
//!   solves, and only the finished bytes are written in order.
//!
//! `poses.parquet`'s pages are written by [`crate::pages`] straight from the batch's arrays;
//! `admissibility.parquet` (one row per pose, far smaller) goes through polars' Arrow arrays.
//!
//! The file reads as the plain schema of [`poses_schema`]: strings are strings, not
//! categoricals. [`write_frame`] writes `summary.parquet` the same way (oldest Arrow types,
//! full statistics).

use crate::execute::{Batch, RowStatus};
use crate::pages::{pages, Column, Dictionary, Keys};
use cablebench_model::Motion;
use cablebench_results::frame::polars_type;
use cablebench_results::{poses as col, Outputs, PerPose, Timing};
use polars::prelude::{CompatLevel, DataFrame, DataType, Field, Schema, SchemaExt};
use polars_arrow::array::{Array, BooleanArray, DictionaryArray, PrimitiveArray, Utf8Array};
use polars_arrow::datatypes::{ArrowDataType, ArrowSchema, IntegerType};
use polars_parquet::write::{
    array_to_columns, compress, fallible_streaming_iterator, row_group_iter, to_parquet_type,
    CompressedPage, CompressionOptions, DynIter, DynStreamingIterator, Encoding, FileWriter,
    ParquetType, StatisticsOptions, Version, WriteOptions,
};
use rayon::prelude::*;
use std::borrow::Cow;
use std::io::Write;
use std::time::{Duration, Instant};

/// The schema of `poses.parquet` (documented in `cablebench_results`) for a plan whose widest
/// robot has `width` cables, whose families declare the extra outputs `outputs`, and which has
/// a trajectory pose set when `motion` (then the time and motion columns follow the
/// coordinates), keeping the columns `keep` chooses (no `time_ns` with `timing: summary-only`,
/// no tensions with `tensions: false`). Method parameters are not repeated per row: they are in
/// the manifest and in `summary.parquet`.
pub fn poses_schema(width: usize, outputs: &[&str], motion: bool, keep: &Outputs) -> Schema {
    let layout = cablebench_results::poses::Layout {
        width,
        motion,
        tensions: keep.tensions,
        timing: keep.timing == Timing::PerSolve,
        outputs: outputs.iter().map(|o| o.to_string()).collect(),
    };
    Schema::from_iter(
        layout
            .columns()
            .into_iter()
            .map(|(name, kind, _)| Field::new(name.into(), polars_type(kind))),
    )
}

/// A column's values, the Parquet encoding to write them with, and the statistics its pages
/// carry.
type ColumnValues = (Box<dyn Array>, Encoding, Bounds);

/// The statistics a column's pages carry. Identifying columns (pose id, coordinates, robot,
/// pose set, method, status, admissible) keep min/max, so readers skip row groups on filters by
/// them; measured values (tensions, μ, residual, iterations, time, outputs) keep only null
/// counts: their min/max were the largest part of encoding (a scalar pass over every value)
/// and no reader selects row groups by a tension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Bounds {
    /// Min, max and null count.
    MinMax,
    /// The null count only.
    NullCount,
}

/// One batch, encoded and compressed: the pages of every column, in schema order.
pub struct EncodedGroup {
    rows: u64,
    columns: Vec<Vec<CompressedPage>>,
    /// The time its encoding took, summed over the tasks that did it (each column's task on
    /// its worker, and building the arrays).
    pub(crate) busy: Duration,
}

/// The file side of a streamed Parquet file: encoded row groups appended in order, then the
/// footer. Separate from the encoders ([`PosesEncoder`], [`AdmissibilityEncoder`]) so that a
/// run writes (and hashes) on a thread of its own while the next batch is encoded.
pub struct GroupFile<W: Write> {
    file: FileWriter<W>,
}

impl<W: Write> GroupFile<W> {
    /// Appends an encoded group to the file as one row group (none for a group without rows:
    /// a batch without an admissible row under `per_pose: admissible-only`).
    pub fn write(&mut self, group: EncodedGroup) -> Result<(), String> {
        write_group(&mut self.file, group)
    }

    /// Writes the footer (with the Arrow schema) and returns the sink.
    pub fn finish(mut self) -> Result<W, String> {
        self.file.end(None).map_err(|e| e.to_string())?;
        Ok(self.file.into_inner())
    }
}

/// Encodes solved batches into the row groups of one kind of per-pose file.
pub trait BatchEncoder {
    /// Builds and encodes the columns of `batch`, in parallel on the current rayon pool. Needs
    /// only `&self` and `&batch`, so it can run while the previous group is being written and
    /// while the summary folds the same batch.
    fn encode(&self, batch: &Batch<'_>) -> Result<EncodedGroup, String>;
}

/// Streams row groups into a per-pose file: an encoder `E` and the [`GroupFile`] it appends
/// to.
pub struct StreamWriter<E, W: Write> {
    encoder: E,
    file: GroupFile<W>,
}

/// Streams row groups into a `poses.parquet` file.
pub type PosesWriter<W> = StreamWriter<PosesEncoder, W>;

/// Streams row groups into an `admissibility.parquet` file: one row per pose, one Boolean
/// column per method (Parquet bit-packs them: one bit per pose × method).
pub type AdmissibilityWriter<W> = StreamWriter<AdmissibilityEncoder, W>;

impl<E: BatchEncoder, W: Write> StreamWriter<E, W> {
    /// Builds and encodes the columns of `batch`, in parallel on the current rayon pool.
    pub(crate) fn encode(&self, batch: &Batch<'_>) -> Result<EncodedGroup, String> {
        self.encoder.encode(batch)
    }

    /// Appends an encoded group to the file as one row group (none for a group without rows:
    /// a batch without an admissible row under `per_pose: admissible-only`).
    pub fn write(&mut self, group: EncodedGroup) -> Result<(), String> {
        self.file.write(group)
    }

    /// Writes the footer (with the Arrow schema) and returns the sink.
    pub fn finish(self) -> Result<W, String> {
        self.file.finish()
    }

    /// The encoder and the file, to be used on different threads.
    pub(crate) fn into_parts(self) -> (E, GroupFile<W>) {
        (self.encoder, self.file)
    }
}

/// Encodes batches into the row groups of a `poses.parquet` file.
pub struct PosesEncoder {
    fields: Vec<ParquetType>,
    width: usize,
    outputs: usize,
    motion: bool,
    keep: Outputs,
    methods: Vec<String>,
    statuses: Vec<String>,
}

impl<W: Write> StreamWriter<PosesEncoder, W> {
    /// [`PosesWriter::new`] for a run of `plan`: as wide as its widest robot, with the motion
    /// columns when it has a trajectory, and the output columns of `layout`.
    pub(crate) fn for_plan(
        sink: W,
        plan: &cablebench_experiment::Plan,
        ids: &[String],
        layout: &crate::execute::OutputLayout,
        keep: Outputs,
    ) -> Result<Self, String> {
        let outputs: Vec<&str> = layout.names.iter().map(|o| o.name).collect();
        let width = plan
            .robots
            .iter()
            .map(|r| r.robot.cable_count())
            .max()
            .unwrap_or(0);
        let motion = plan.pose_sets.iter().any(|s| s.trajectory.is_some());
        PosesWriter::new(sink, width, ids, &outputs, motion, keep)
    }

    /// A writer for robots of up to `width` cables, the result-file method ids `ids` (row
    /// `r` of a batch holds method `ids[r % ids.len()]`), the extra output columns `outputs`
    /// and, when `motion`, the time and motion columns; `keep` chooses the rows and columns.
    pub fn new(
        sink: W,
        width: usize,
        ids: &[String],
        outputs: &[&str],
        motion: bool,
        keep: Outputs,
    ) -> Result<Self, String> {
        let text = |e: polars::prelude::PolarsError| e.to_string();
        // The oldest Arrow form: strings are (large) UTF-8, which every reader's compute kernels
        // take. Utf8View (polars' newest form) reads back in pyarrow as `string_view`, which its
        // comparison kernels and dataset filters reject.
        let schema = poses_schema(width, outputs, motion, &keep).to_arrow(CompatLevel::oldest());
        let fields = parquet_fields(&schema)?;
        // Min/max statistics on the identifying columns ([`Bounds`]), so readers skip row
        // groups by pose set, pose id or coordinates; no page index (see
        // [`streamed_file_options`]). The pages themselves, LZ4 included, are [`pages`]'.
        let file = FileWriter::try_new(sink, schema, streamed_file_options()).map_err(text)?;
        let statuses: Vec<&str> = (0..RowStatus::COUNT)
            .map(|i| RowStatus::from_index(i).expect("dense index").as_str())
            .collect();
        let encoder = PosesEncoder {
            fields,
            width,
            outputs: outputs.len(),
            motion,
            keep,
            methods: ids.to_vec(),
            statuses: statuses.iter().map(|s| s.to_string()).collect(),
        };
        Ok(StreamWriter {
            encoder,
            file: GroupFile { file },
        })
    }
}

impl BatchEncoder for PosesEncoder {
    fn encode(&self, batch: &Batch<'_>) -> Result<EncodedGroup, String> {
        let started = Instant::now();
        let count = self.methods.len();
        // `per_pose: admissible-only` keeps the admissible rows; every other column is gathered
        // from the same rows. Keeping every row moves the columns as they are.
        let kept: Option<Vec<usize>> = (self.keep.per_pose == PerPose::AdmissibleOnly).then(|| {
            (0..batch.rows.len())
                .filter(|&r| batch.rows.admissible[r])
                .collect()
        });
        let kept = kept.as_deref();
        let n_rows = kept.map_or(batch.rows.len(), <[usize]>::len);
        let pose_keys = keys_of(kept, n_rows, |r| (r / count) as u32);
        let keys = RowKeys {
            pose: Keys::new(&pose_keys, true),
            // The motion columns of a pose set without motions are null on every row.
            motion: (self.motion && batch.motions.is_none()).then(|| Keys::new(&pose_keys, false)),
            method: Keys::new(&keys_of(kept, n_rows, |r| (r % count) as u32), true),
            status: Keys::new(
                &keys_of(kept, n_rows, |r| batch.rows.status[r].index() as u32),
                true,
            ),
            constant: Keys::new(&vec![0; n_rows], true),
        };
        let columns = self.columns(batch, &keys, (kept, n_rows));
        encode_pages(columns, &self.fields, started.elapsed())
    }
}

/// The dictionary keys of a batch's kept rows, each set encoded once.
struct RowKeys {
    /// The row's pose (runs of one pose's methods).
    pose: Keys,
    /// All null, for the motion columns of a batch without motions.
    motion: Option<Keys>,
    /// The row's method.
    method: Keys,
    /// The row's status.
    status: Keys,
    /// 0 on every row: a one-value dictionary (robot, pose set).
    constant: Keys,
}

impl PosesEncoder {
    /// The columns of `batch` in schema order, at the `n_rows` rows `kept` (every row for
    /// `None`), each with whether its pages carry min/max ([`Bounds`]).
    fn columns<'k>(
        &self,
        batch: &'k Batch<'_>,
        keys: &'k RowKeys,
        (kept, n_rows): (Option<&[usize]>, usize),
    ) -> Vec<(Column<'k>, Bounds)> {
        // Per-pose columns: a dictionary of the batch's poses, keyed by pose.
        let per_pose = |values: Vec<f64>| {
            (
                Column::Dictionary(Dictionary::Float64(values), &keys.pose),
                Bounds::MinMax,
            )
        };
        let single = |value: &str| {
            (
                Column::Dictionary(Dictionary::Text(vec![value.to_string()]), &keys.constant),
                Bounds::MinMax,
            )
        };
        let ids: Vec<u32> = (0..batch.poses.len())
            .map(|i| (batch.first_pose + i) as u32)
            .collect();
        let rpy: Vec<(f64, f64, f64)> = batch.poses.iter().map(|p| p.rpy()).collect();
        let coordinate =
            |f: &dyn Fn(usize) -> f64| per_pose((0..batch.poses.len()).map(f).collect());
        let mut out = vec![
            (
                Column::Dictionary(Dictionary::UInt32(ids), &keys.pose),
                Bounds::MinMax,
            ),
            single(batch.robot),
            single(batch.pose_set),
            coordinate(&|i| batch.poses[i].position.x),
            coordinate(&|i| batch.poses[i].position.y),
            coordinate(&|i| batch.poses[i].position.z),
            coordinate(&|i| rpy[i].0),
            coordinate(&|i| rpy[i].1),
            coordinate(&|i| rpy[i].2),
        ];
        if self.motion {
            out.extend(motion_columns(
                batch,
                keys.motion.as_ref().unwrap_or(&keys.pose),
            ));
        }
        out.extend(self.row_columns(batch, keys, (kept, n_rows)));
        out
    }

    /// The per-row columns of `batch` (method, status, admissible, then the measured values)
    /// at the `n_rows` rows `kept`.
    fn row_columns<'k>(
        &self,
        batch: &'k Batch<'_>,
        keys: &'k RowKeys,
        (kept, n_rows): (Option<&[usize]>, usize),
    ) -> Vec<(Column<'k>, Bounds)> {
        let rows = &batch.rows;
        // Missing values (no tensions, no μ) are Parquet NULLs, not NaN: SQL aggregates skip
        // NULLs, while one NaN turns an `avg` into NaN.
        let measured = |column: Column<'k>| (column, Bounds::NullCount);
        let mut out = vec![
            (
                Column::Dictionary(Dictionary::Text(self.methods.clone()), &keys.method),
                Bounds::MinMax,
            ),
            (
                Column::Dictionary(Dictionary::Text(self.statuses.clone()), &keys.status),
                Bounds::MinMax,
            ),
            (
                Column::Boolean(gather(&rows.admissible, kept)),
                Bounds::MinMax,
            ),
            measured(Column::Float64(gather(&rows.mu, kept))),
            measured(Column::Float64(gather(&rows.residual, kept))),
            measured(Column::UInt32(gather(&rows.iterations, kept))),
        ];
        if self.keep.timing == Timing::PerSolve {
            out.push(measured(Column::UInt64(gather(&rows.time_ns, kept))));
        }
        let n = batch.cables;
        if self.keep.tensions {
            let mut columns = split_columns(&rows.tensions, n, kept, n_rows).into_iter();
            for c in 0..self.width {
                let values = match c < n {
                    true => columns.next().unwrap_or_default(),
                    false => vec![f64::NAN; n_rows],
                };
                out.push(measured(Column::Float64(Cow::Owned(values))));
            }
        }
        for values in split_columns(&rows.outputs, self.outputs, kept, n_rows) {
            out.push(measured(Column::Float64(Cow::Owned(values))));
        }
        out
    }
}

/// The `width` columns of a row-major table at the `n_rows` rows `kept` (every row for
/// `None`), in one pass over the table: a pass per column would read the whole table (megabytes
/// for a batch) once per column.
fn split_columns(
    table: &[f64],
    width: usize,
    kept: Option<&[usize]>,
    n_rows: usize,
) -> Vec<Vec<f64>> {
    let mut columns = vec![vec![0.0; n_rows]; width];
    if width == 0 {
        return columns;
    }
    let mut put = |i: usize, row: &[f64]| {
        for (column, value) in columns.iter_mut().zip(row) {
            column[i] = *value;
        }
    };
    match kept {
        None => table
            .chunks_exact(width)
            .take(n_rows)
            .enumerate()
            .for_each(|(i, row)| put(i, row)),
        Some(rows) => rows
            .iter()
            .enumerate()
            .for_each(|(i, &r)| put(i, &table[r * width..(r + 1) * width])),
    }
    columns
}

/// The dictionary keys `key(r)` of the rows `r` kept (every row, `0..n_rows`, for `None`):
/// generic over `key` so that the per-row loop is inlined.
fn keys_of(kept: Option<&[usize]>, n_rows: usize, key: impl Fn(usize) -> u32) -> Vec<u32> {
    match kept {
        None => (0..n_rows).map(key).collect(),
        Some(rows) => rows.iter().map(|&r| key(r)).collect(),
    }
}

/// The motion columns of a batch (time, velocities, accelerations): per-pose dictionaries
/// keyed by `keys` (the pose keys, or all-null keys for a batch without motions, whose
/// dictionaries then hold zeros no row refers to).
fn motion_columns<'k>(batch: &Batch<'_>, keys: &'k Keys) -> Vec<(Column<'k>, Bounds)> {
    let motion_column = |f: &dyn Fn(&Motion) -> f64| {
        let values: Vec<f64> = (0..batch.poses.len())
            .map(|i| batch.motions.map_or(0.0, |m| f(&m[i])))
            .collect();
        (
            Column::Dictionary(Dictionary::Float64(values), keys),
            Bounds::MinMax,
        )
    };
    let vectors = [
        |m: &Motion| m.velocity,
        |m: &Motion| m.angular_velocity,
        |m: &Motion| m.acceleration,
        |m: &Motion| m.angular_acceleration,
    ];
    let mut out = vec![motion_column(&|m| m.t)];
    for vector in vectors {
        for k in 0..3 {
            out.push(motion_column(&|m| vector(m)[k]));
        }
    }
    out
}

/// A string column holding `value` on all `rows`: a one-entry dictionary.
fn constant_text(value: &str, rows: usize) -> Result<ColumnValues, String> {
    let dtype = ArrowDataType::Dictionary(
        IntegerType::UInt32,
        Box::new(ArrowDataType::LargeUtf8),
        false,
    );
    let keys = PrimitiveArray::from_vec(vec![0u32; rows]);
    let array =
        DictionaryArray::try_new(dtype, keys, Utf8Array::<i64>::from_slice([value]).boxed())
            .map_err(|e| e.to_string())?;
    Ok((array.boxed(), Encoding::RleDictionary, Bounds::MinMax))
}

/// `values` at the rows `kept`, or all of them when `kept` is `None` (borrowed: the summary's
/// fold only reads the batch too).
fn gather<'a, T: Copy>(values: &'a [T], kept: Option<&[usize]>) -> Cow<'a, [T]> {
    match kept {
        None => Cow::Borrowed(values),
        Some(rows) => Cow::Owned(rows.iter().map(|&r| values[r]).collect()),
    }
}

/// Encodes and compresses `arrays` (one per field of `fields`), one parallel task per column
/// on the current rayon pool.
fn encode_columns(
    arrays: Vec<ColumnValues>,
    fields: &[ParquetType],
    options: WriteOptions,
    built: Duration,
) -> Result<EncodedGroup, String> {
    let rows = arrays.first().map_or(0, |a| a.0.len()) as u64;
    let encoded = arrays
        .into_par_iter()
        .zip(fields.par_iter())
        .map(|((array, encoding, bounds), field)| {
            let started = Instant::now();
            let mut pages = Vec::new();
            let options = WriteOptions {
                statistics: page_statistics(bounds),
                ..options
            };
            let encoded = array_to_columns(array, field.clone(), options, &[encoding])
                .map_err(|e| e.to_string())?;
            for column in encoded {
                for page in column {
                    let page = page.map_err(|e| e.to_string())?;
                    pages.push(
                        compress(page, Vec::new(), options.compression)
                            .map_err(|e| e.to_string())?,
                    );
                }
            }
            Ok((pages, started.elapsed()))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(EncodedGroup::of(rows, built, encoded))
}

/// Encodes and compresses `columns` (one per field of `fields`) with [`pages`], one parallel
/// task per column on the current rayon pool.
pub(crate) fn encode_pages(
    columns: Vec<(Column<'_>, Bounds)>,
    fields: &[ParquetType],
    built: Duration,
) -> Result<EncodedGroup, String> {
    if columns.len() != fields.len() {
        return Err(format!(
            "{} columns for a schema of {} fields",
            columns.len(),
            fields.len()
        ));
    }
    let rows = columns.first().map_or(0, |c| c.0.rows()) as u64;
    let encoded = columns
        .into_par_iter()
        .zip(fields.par_iter())
        .map(|((column, bounds), field)| {
            let started = Instant::now();
            let ParquetType::PrimitiveType(field) = field else {
                return Err(format!(
                    "field `{}` is not a primitive column",
                    field.name()
                ));
            };
            let compressed = pages(column, field, bounds == Bounds::MinMax)?;
            Ok((compressed, started.elapsed()))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(EncodedGroup::of(rows, built, encoded))
}

impl EncodedGroup {
    /// The group of `rows` rows whose columns' pages and encoding times are `encoded`, its
    /// arrays having taken `built` to build.
    fn of(rows: u64, built: Duration, encoded: Vec<(Vec<CompressedPage>, Duration)>) -> Self {
        let busy = built + encoded.iter().map(|(_, t)| *t).sum::<Duration>();
        let columns = encoded.into_iter().map(|(pages, _)| pages).collect();
        EncodedGroup {
            rows,
            columns,
            busy,
        }
    }
}

/// Appends `group` to `file` as one row group, none when it has no rows.
pub(crate) fn write_group<W: Write>(
    file: &mut FileWriter<W>,
    group: EncodedGroup,
) -> Result<(), String> {
    if group.rows == 0 {
        return Ok(());
    }
    let columns = DynIter::new(group.columns.iter().map(|pages| {
        Ok(DynStreamingIterator::new(
            fallible_streaming_iterator::convert(pages.iter().map(Ok)),
        ))
    }));
    file.write(group.rows, columns).map_err(|e| e.to_string())
}

/// The schema of [`ADMISSIBILITY_FILE`](cablebench_results::ADMISSIBILITY_FILE): pose id,
/// robot, pose set, the six coordinates, then one Boolean column per method id of `ids`.
pub(crate) fn admissibility_schema(ids: &[String]) -> Schema {
    let mut fields = vec![
        Field::new(col::POSE_ID.into(), DataType::UInt32),
        Field::new(col::ROBOT.into(), DataType::String),
        Field::new(col::POSE_SET.into(), DataType::String),
    ];
    for name in col::COORDINATES {
        fields.push(Field::new(name.into(), DataType::Float64));
    }
    fields.extend(
        ids.iter()
            .map(|id| Field::new(id.as_str().into(), DataType::Boolean)),
    );
    Schema::from_iter(fields)
}

/// Encodes batches into the row groups of an `admissibility.parquet` file.
pub struct AdmissibilityEncoder {
    fields: Vec<ParquetType>,
    options: WriteOptions,
    methods: usize,
}

impl<W: Write> StreamWriter<AdmissibilityEncoder, W> {
    /// A writer for the result-file method ids `ids` (row `r` of a batch holds method
    /// `ids[r % ids.len()]`). A method id equal to a fixed column's name is refused.
    pub fn new(sink: W, ids: &[String]) -> Result<Self, String> {
        let fixed = [col::POSE_ID, col::ROBOT, col::POSE_SET];
        if let Some(id) = ids
            .iter()
            .find(|id| fixed.contains(&id.as_str()) || col::COORDINATES.contains(&id.as_str()))
        {
            return Err(format!(
                "method id `{id}` is also a fixed column of the admissibility file"
            ));
        }
        let schema = admissibility_schema(ids).to_arrow(CompatLevel::oldest());
        let fields = parquet_fields(&schema)?;
        let options = write_options();
        let file = FileWriter::try_new(sink, schema, streamed_file_options())
            .map_err(|e| e.to_string())?;
        let encoder = AdmissibilityEncoder {
            fields,
            options,
            methods: ids.len(),
        };
        Ok(StreamWriter {
            encoder,
            file: GroupFile { file },
        })
    }
}

impl BatchEncoder for AdmissibilityEncoder {
    /// The rows of `batch`'s poses.
    fn encode(&self, batch: &Batch<'_>) -> Result<EncodedGroup, String> {
        let started = Instant::now();
        let poses = batch.poses.len();
        let count = self.methods;
        let single = |value: &str| constant_text(value, poses);
        let ids: Vec<u32> = (0..poses).map(|i| (batch.first_pose + i) as u32).collect();
        let rpy: Vec<(f64, f64, f64)> = batch.poses.iter().map(|p| p.rpy()).collect();
        // Grid coordinates repeat within a batch: the writer's dictionary (tried per column,
        // plain when it does not pay) stores each once.
        let coordinate = |f: &dyn Fn(usize) -> f64| -> ColumnValues {
            (
                PrimitiveArray::from_vec((0..poses).map(f).collect::<Vec<f64>>()).boxed(),
                Encoding::RleDictionary,
                Bounds::MinMax,
            )
        };
        let mut out = vec![
            (
                PrimitiveArray::from_vec(ids).boxed(),
                Encoding::Plain,
                Bounds::MinMax,
            ),
            single(batch.robot)?,
            single(batch.pose_set)?,
            coordinate(&|i| batch.poses[i].position.x),
            coordinate(&|i| batch.poses[i].position.y),
            coordinate(&|i| batch.poses[i].position.z),
            coordinate(&|i| rpy[i].0),
            coordinate(&|i| rpy[i].1),
            coordinate(&|i| rpy[i].2),
        ];
        let admissible = &batch.rows.admissible;
        for k in 0..count {
            let column: Vec<bool> = (0..poses).map(|i| admissible[i * count + k]).collect();
            out.push((
                BooleanArray::from_slice(column).boxed(),
                Encoding::Plain,
                Bounds::MinMax,
            ));
        }
        encode_columns(out, &self.fields, self.options, started.elapsed())
    }
}

/// The write options of every result file: full min/max statistics (see [`PosesWriter::new`]),
/// Parquet format 1, LZ4.
pub(crate) fn write_options() -> WriteOptions {
    WriteOptions {
        statistics: page_statistics(Bounds::MinMax),
        version: Version::V1,
        compression: CompressionOptions::Lz4Raw,
        data_page_size: None,
    }
}

/// The options of a file whose columns choose their own statistics ([`Bounds`]): as
/// [`write_options`], but the file has no page index. This writer's page index would mark a
/// page without min/max as all-null, and readers that trust it (DuckDB) would then skip every
/// page of a measured column under any filter; row-group statistics (in the column chunks'
/// metadata) are written either way.
pub(crate) fn streamed_file_options() -> WriteOptions {
    WriteOptions {
        statistics: StatisticsOptions::empty(),
        ..write_options()
    }
}

/// The page statistics of a column with `bounds`.
fn page_statistics(bounds: Bounds) -> StatisticsOptions {
    StatisticsOptions {
        min_value: bounds == Bounds::MinMax,
        max_value: bounds == Bounds::MinMax,
        distinct_count: false,
        null_count: true,
        binary_statistics_truncate_length: None,
    }
}

/// Writes a small table (the summary) with the oldest Arrow types and full statistics, one row
/// group per chunk.
pub(crate) fn write_frame<W: Write>(df: &DataFrame, sink: W) -> Result<W, String> {
    let text = |e: polars::prelude::PolarsError| e.to_string();
    let schema = df.schema().to_arrow(CompatLevel::oldest());
    let fields = parquet_fields(&schema)?;
    let options = write_options();
    let encodings: Vec<Vec<Encoding>> = fields.iter().map(|_| vec![Encoding::Plain]).collect();
    let mut file = FileWriter::try_new(sink, schema, options).map_err(text)?;
    for chunk in df.iter_chunks(CompatLevel::oldest(), false) {
        let rows = chunk.len() as u64;
        let columns = row_group_iter(chunk, encodings.clone().into(), fields.clone(), options);
        file.write(rows, columns).map_err(text)?;
    }
    file.end(None).map_err(text)?;
    Ok(file.into_inner())
}

/// The Parquet types of an Arrow schema's fields.
pub(crate) fn parquet_fields(schema: &ArrowSchema) -> Result<Vec<ParquetType>, String> {
    schema
        .iter_values()
        .map(to_parquet_type)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())
}
