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
//! The file reads as the plain schema of [`poses_schema`]: strings are strings, not
//! categoricals.

use crate::execute::{Batch, RowStatus};
use polars::prelude::{CompatLevel, DataType, Field, Schema, SchemaExt};
use polars_arrow::array::{Array, BooleanArray, DictionaryArray, PrimitiveArray, Utf8ViewArray};
use polars_arrow::datatypes::{ArrowDataType, IntegerType};
use polars_parquet::write::{
    array_to_columns, compress, fallible_streaming_iterator, to_parquet_type, CompressedPage,
    CompressionOptions, DynIter, DynStreamingIterator, Encoding, FileWriter, ParquetType,
    StatisticsOptions, Version, WriteOptions,
};
use rayon::prelude::*;
use std::io::Write;

/// The schema of `poses.parquet` for a plan whose widest robot has `width` cables. Method
/// parameters are not repeated per row: they are one join (on `method`) away in
/// `summary.parquet`.
pub fn poses_schema(width: usize) -> Schema {
    let mut fields = vec![
        Field::new("pose_id".into(), DataType::UInt32),
        Field::new("robot".into(), DataType::String),
        Field::new("pose_set".into(), DataType::String),
    ];
    for name in ["x", "y", "z", "roll", "pitch", "yaw"] {
        fields.push(Field::new(name.into(), DataType::Float64));
    }
    fields.extend([
        Field::new("method".into(), DataType::String),
        Field::new("status".into(), DataType::String),
        Field::new("admissible".into(), DataType::Boolean),
        Field::new("mu".into(), DataType::Float64),
        Field::new("residual".into(), DataType::Float64),
        Field::new("iterations".into(), DataType::UInt32),
        Field::new("time_ns".into(), DataType::UInt64),
    ]);
    fields
        .extend((1..=width).map(|c| Field::new(format!("tension_{c}").into(), DataType::Float64)));
    Schema::from_iter(fields)
}

/// A column's values and the Parquet encoding to write them with.
type ColumnValues = (Box<dyn Array>, Encoding);

/// One batch, encoded and compressed: the pages of every column, in schema order.
pub struct EncodedGroup {
    rows: u64,
    columns: Vec<Vec<CompressedPage>>,
}

/// Streams row groups into a `poses.parquet` file.
pub struct PosesWriter<W: Write> {
    file: FileWriter<W>,
    fields: Vec<ParquetType>,
    options: WriteOptions,
    width: usize,
    methods: Utf8ViewArray,
    statuses: Utf8ViewArray,
}

impl<W: Write> PosesWriter<W> {
    /// A writer for robots of up to `width` cables and the result-file method ids `ids` (row
    /// `r` of a batch holds method `ids[r % ids.len()]`).
    pub fn new(sink: W, width: usize, ids: &[String]) -> Result<Self, String> {
        let text = |e: polars::prelude::PolarsError| e.to_string();
        // The Arrow form polars itself reads back: strings are Utf8View.
        let schema = poses_schema(width).to_arrow(CompatLevel::newest());
        let fields = schema
            .iter_values()
            .map(to_parquet_type)
            .collect::<Result<Vec<_>, _>>()
            .map_err(text)?;
        let options = WriteOptions {
            // Null counts only: min/max statistics cost about a quarter of the encoding time
            // and would only let readers skip row groups by pose set.
            statistics: StatisticsOptions {
                min_value: false,
                max_value: false,
                distinct_count: false,
                null_count: true,
                binary_statistics_truncate_length: None,
            },
            version: Version::V1,
            // LZ4: a fraction of zstd's time, about 3x smaller than uncompressed here.
            compression: CompressionOptions::Lz4Raw,
            data_page_size: None,
        };
        let file = FileWriter::try_new(sink, schema, options).map_err(text)?;
        let statuses: Vec<&str> = (0..RowStatus::COUNT)
            .map(|i| RowStatus::from_index(i).expect("dense index").as_str())
            .collect();
        Ok(PosesWriter {
            file,
            fields,
            options,
            width,
            methods: Utf8ViewArray::from_slice_values(ids),
            statuses: Utf8ViewArray::from_slice_values(statuses),
        })
    }

    /// Builds and encodes the columns of `batch`, in parallel on the current rayon pool. Needs
    /// only `&self`, so it can run while the previous group is being written.
    pub fn encode(&self, batch: Batch<'_>) -> Result<EncodedGroup, String> {
        let arrays = self.arrays(batch)?;
        let rows = arrays.first().map_or(0, |a| a.0.len()) as u64;
        let options = self.options;
        let columns = arrays
            .into_par_iter()
            .zip(self.fields.par_iter())
            .map(|((array, encoding), field)| {
                let mut pages = Vec::new();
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
                Ok(pages)
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(EncodedGroup { rows, columns })
    }

    /// Appends an encoded group to the file as one row group.
    pub fn write(&mut self, group: EncodedGroup) -> Result<(), String> {
        let columns = DynIter::new(group.columns.iter().map(|pages| {
            Ok(DynStreamingIterator::new(
                fallible_streaming_iterator::convert(pages.iter().map(Ok)),
            ))
        }));
        self.file
            .write(group.rows, columns)
            .map_err(|e| e.to_string())
    }

    /// Writes the footer (with the Arrow schema) and returns the sink.
    pub fn finish(mut self) -> Result<W, String> {
        self.file.end(None).map_err(|e| e.to_string())?;
        Ok(self.file.into_inner())
    }

    /// The arrays of `batch` in schema order, each with its encoding.
    fn arrays(&self, batch: Batch<'_>) -> Result<Vec<ColumnValues>, String> {
        let count = self.methods.len();
        let n_rows = batch.rows.len();
        let n = batch.cables;
        // Keys are shared buffers: cloning an array does not copy its values.
        let dictionary =
            |keys: &PrimitiveArray<u32>, values: Box<dyn Array>| -> Result<_, String> {
                let dtype = ArrowDataType::Dictionary(
                    IntegerType::UInt32,
                    Box::new(values.dtype().clone()),
                    false,
                );
                let array = DictionaryArray::try_new(dtype, keys.clone(), values)
                    .map_err(|e| e.to_string())?;
                Ok((array.boxed(), Encoding::RleDictionary))
            };
        // Per-pose columns: a dictionary of the batch's poses, keyed by pose (runs of `count`).
        let keys =
            |key: &dyn Fn(usize) -> u32| PrimitiveArray::from_vec((0..n_rows).map(key).collect());
        let pose_keys = keys(&|r| (r / count) as u32);
        let per_pose =
            |values: Vec<f64>| dictionary(&pose_keys, PrimitiveArray::from_vec(values).boxed());
        let text = |keys: &PrimitiveArray<u32>, values: &Utf8ViewArray| {
            dictionary(keys, values.clone().boxed())
        };
        let zeros = keys(&|_| 0);
        let single = |value: &str| text(&zeros, &Utf8ViewArray::from_slice_values([value]));
        let plain = |array: Box<dyn Array>| (array, Encoding::Plain);
        let ids: Vec<u32> = (0..batch.poses.len())
            .map(|i| (batch.first_pose + i) as u32)
            .collect();
        let rpy: Vec<(f64, f64, f64)> = batch.poses.iter().map(|p| p.rpy()).collect();
        let coordinate =
            |f: &dyn Fn(usize) -> f64| per_pose((0..batch.poses.len()).map(f).collect());
        let method_keys = keys(&|r| (r % count) as u32);
        let status_keys = keys(&|r| batch.rows.status[r].index() as u32);
        let mut out = vec![
            dictionary(&pose_keys, PrimitiveArray::from_vec(ids).boxed())?,
            single(batch.robot)?,
            single(batch.pose_set)?,
            coordinate(&|i| batch.poses[i].position.x)?,
            coordinate(&|i| batch.poses[i].position.y)?,
            coordinate(&|i| batch.poses[i].position.z)?,
            coordinate(&|i| rpy[i].0)?,
            coordinate(&|i| rpy[i].1)?,
            coordinate(&|i| rpy[i].2)?,
            text(&method_keys, &self.methods)?,
            text(&status_keys, &self.statuses)?,
            plain(BooleanArray::from_slice(&batch.rows.admissible).boxed()),
        ];
        let tensions = batch.rows.tensions;
        out.extend([
            plain(PrimitiveArray::from_vec(batch.rows.mu).boxed()),
            plain(PrimitiveArray::from_vec(batch.rows.residual).boxed()),
            plain(PrimitiveArray::from_vec(batch.rows.iterations).boxed()),
            plain(PrimitiveArray::from_vec(batch.rows.time_ns).boxed()),
        ]);
        for c in 0..self.width {
            let values: Vec<f64> = if c < n {
                tensions.chunks_exact(n).map(|row| row[c]).collect()
            } else {
                vec![f64::NAN; n_rows]
            };
            out.push(plain(PrimitiveArray::from_vec(values).boxed()));
        }
        Ok(out)
    }
}
