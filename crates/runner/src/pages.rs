//! The pages of `poses.parquet`, encoded straight from the runner's arrays.
//!
//! The generic Arrow-to-Parquet path builds an Arrow array per column (a validity bitmap from
//! the NaNs, dictionary arrays), then encodes definition levels and dictionary keys through an
//! iterator-generic RLE encoder, and encodes the same pose keys once per coordinate column.
//! That was most of the encoding time outside LZ4. Here each column's pages are written
//! directly, in the encodings of the Parquet format specification (`Encodings.md`,
//! apache/parquet-format), data pages V1:
//! - definition levels (every column is OPTIONAL, maximum level 1): the RLE/bit-packing hybrid
//!   with a 4-byte length prefix. All defined (or all null) is one RLE run; otherwise one
//!   bit-packed run, whose bytes are exactly the validity bitmap (LSB first, 1 = defined);
//! - PLAIN values: the defined values little-endian, booleans bit-packed LSB first, byte arrays
//!   as a 4-byte length and the bytes;
//! - RLE_DICTIONARY keys: one byte of bit width, then the hybrid (runs of 8 or more equal keys
//!   as RLE runs, the rest bit-packed in groups of 8), encoded once per key set ([`Keys`]) and
//!   shared by every column those keys index (a pose's id and its six coordinates);
//! - a data page holds at most [`PAGE_BYTES`] of values, as the generic writer's pages did;
//! - each page is compressed here as LZ4_RAW, with an acceleration chosen by measurement
//!   ([`LZ4_ACCELERATION`]).
//!
//! Statistics are exact per page: the null count always, min/max (of the values the page's
//! rows refer to, for a dictionary) when asked. The file's metadata (column chunks, footer) is
//! still written by the polars Parquet writer from these pages.

use polars_parquet::parquet::compression::Compression;
use polars_parquet::parquet::metadata::Descriptor;
use polars_parquet::parquet::page::{
    CompressedDataPage, CompressedDictPage, CompressedPage, DataPageHeader, DataPageHeaderV1,
};
use polars_parquet::parquet::schema::types::{PhysicalType, PrimitiveType};
use polars_parquet::parquet::schema::Repetition;
use polars_parquet::parquet::statistics::{
    BinaryStatistics, BooleanStatistics, ParquetStatistics, PrimitiveStatistics,
};
use polars_parquet::parquet::CowBuffer;
use polars_parquet::write::Encoding;
use std::borrow::Cow;

/// The most bytes of values a data page holds (the generic writer's default page size).
pub(crate) const PAGE_BYTES: usize = 1 << 20;

/// Runs of at least this many equal keys are RLE runs; shorter ones stay bit-packed (a run
/// costs a header and a value, eight bit-packed keys cost `width` bytes).
const MIN_RUN: usize = 8;

/// The values a dictionary column's keys index.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Dictionary {
    /// Unsigned 32-bit integers (Parquet INT32, logical UINT32).
    UInt32(Vec<u32>),
    /// Doubles (DOUBLE).
    Float64(Vec<f64>),
    /// Strings (BYTE_ARRAY, logical STRING).
    Text(Vec<String>),
}

impl Dictionary {
    fn len(&self) -> usize {
        match self {
            Dictionary::UInt32(v) => v.len(),
            Dictionary::Float64(v) => v.len(),
            Dictionary::Text(v) => v.len(),
        }
    }

    /// The dictionary page: every value, PLAIN, compressed.
    fn page(&self) -> Result<CompressedPage, String> {
        let mut body = Vec::new();
        match self {
            Dictionary::UInt32(v) => body.extend_from_slice(bytemuck::cast_slice(v)),
            Dictionary::Float64(v) => body.extend_from_slice(bytemuck::cast_slice(v)),
            Dictionary::Text(v) => v.iter().for_each(|s| plain_text(&mut body, s)),
        }
        Ok(CompressedPage::Dict(CompressedDictPage::new(
            CowBuffer::Owned(lz4_raw(&body)?),
            Compression::Lz4Raw,
            body.len(),
            self.len(),
            false,
        )))
    }

    /// The statistics of the values at `used` (dictionary indices) over a page with `nulls`
    /// null rows, min/max only when `min_max`.
    fn statistics(
        &self,
        used: &[u32],
        nulls: usize,
        min_max: bool,
        field: &PrimitiveType,
    ) -> ParquetStatistics {
        let used: &[u32] = if min_max { used } else { &[] };
        let nulls = Some(nulls as i64);
        match self {
            Dictionary::UInt32(v) => {
                let (lo, hi) = bounds(used.iter().map(|&k| v[k as usize]));
                // UINT32 is stored in INT32 with the same bits and compared unsigned.
                int32_statistics(field, nulls, lo, hi)
            }
            Dictionary::Float64(v) => {
                let (lo, hi) = float_bounds(used.iter().map(|&k| v[k as usize]));
                double_statistics(field, nulls, lo, hi)
            }
            Dictionary::Text(v) => {
                let (lo, hi) = bounds(used.iter().map(|&k| v[k as usize].as_bytes()));
                BinaryStatistics {
                    primitive_type: field.clone(),
                    null_count: nulls,
                    distinct_count: None,
                    min_value: lo.map(<[u8]>::to_vec),
                    max_value: hi.map(<[u8]>::to_vec),
                }
                .serialize()
            }
        }
    }
}

/// The dictionary keys of a row group's rows, split into pages and encoded once: every column
/// they key shares the encoded bodies.
#[derive(Debug, Clone)]
pub(crate) struct Keys {
    pages: Vec<KeyPage>,
    /// One more than the largest key (0 without keys).
    bound: usize,
}

/// One data page of keys.
#[derive(Debug, Clone)]
struct KeyPage {
    rows: usize,
    nulls: usize,
    /// Definition levels, bit width and keys: the whole page body.
    body: Vec<u8>,
    /// The distinct keys the page's defined rows hold, ascending.
    used: Vec<u32>,
}

impl Keys {
    /// Keys of rows that are all defined (`defined`) or all null.
    pub(crate) fn new(keys: &[u32], defined: bool) -> Keys {
        let bound = keys.iter().max().map_or(0, |&k| k as usize + 1);
        // Keys cost at most 4 bytes a row.
        let per_page = (PAGE_BYTES / 5).max(1);
        let width = bit_width(bound.saturating_sub(1) as u32);
        let pages = keys
            .chunks(per_page)
            .map(|keys| {
                let mut body = Vec::new();
                def_levels_uniform(&mut body, keys.len(), defined);
                let mut used = Vec::new();
                if defined {
                    body.push(width as u8);
                    hybrid(&mut body, keys, width);
                    used = distinct(keys, bound);
                } else {
                    // No key is stored, but readers (polars) still read the bit width.
                    body.push(0);
                }
                KeyPage {
                    rows: keys.len(),
                    nulls: if defined { 0 } else { keys.len() },
                    body,
                    used,
                }
            })
            .collect();
        Keys { pages, bound }
    }
}

/// One column of a row group, as [`pages`] encodes it.
#[derive(Debug)]
pub(crate) enum Column<'a> {
    /// RLE_DICTIONARY: row `r` holds the dictionary's value at its key.
    Dictionary(Dictionary, &'a Keys),
    /// PLAIN doubles; NaN is null.
    Float64(Cow<'a, [f64]>),
    /// PLAIN unsigned 32-bit integers, none null.
    UInt32(Cow<'a, [u32]>),
    /// PLAIN unsigned 64-bit integers, none null.
    UInt64(Cow<'a, [u64]>),
    /// PLAIN booleans, none null.
    Boolean(Cow<'a, [bool]>),
}

impl Column<'_> {
    /// Its rows.
    pub(crate) fn rows(&self) -> usize {
        match self {
            Column::Dictionary(_, keys) => keys.pages.iter().map(|p| p.rows).sum(),
            Column::Float64(v) => v.len(),
            Column::UInt32(v) => v.len(),
            Column::UInt64(v) => v.len(),
            Column::Boolean(v) => v.len(),
        }
    }

    /// The physical type its values are written as.
    fn physical_type(&self) -> PhysicalType {
        match self {
            Column::Dictionary(Dictionary::UInt32(_), _) | Column::UInt32(_) => PhysicalType::Int32,
            Column::Dictionary(Dictionary::Float64(_), _) | Column::Float64(_) => {
                PhysicalType::Double
            }
            Column::Dictionary(Dictionary::Text(_), _) => PhysicalType::ByteArray,
            Column::UInt64(_) => PhysicalType::Int64,
            Column::Boolean(_) => PhysicalType::Boolean,
        }
    }
}

/// The pages of `column` for the Parquet field `field` (a dictionary page first for a
/// dictionary), with min/max statistics when `min_max`.
pub(crate) fn pages(
    column: Column<'_>,
    field: &PrimitiveType,
    min_max: bool,
) -> Result<Vec<CompressedPage>, String> {
    if field.field_info.repetition != Repetition::Optional {
        return Err(format!(
            "column `{}` is not OPTIONAL: its pages would need no definition levels",
            field.field_info.name
        ));
    }
    if field.physical_type != column.physical_type() {
        return Err(format!(
            "column `{}` is {:?} in the schema but its values are {:?}",
            field.field_info.name,
            field.physical_type,
            column.physical_type()
        ));
    }
    match column {
        Column::Dictionary(values, keys) => dictionary_pages(&values, keys, field, min_max),
        Column::Float64(values) => values
            .chunks((PAGE_BYTES / 9).max(1))
            .map(|values| {
                let (body, nulls) = float_body(values);
                let (lo, hi) = match min_max {
                    true => float_bounds(values.iter().copied().filter(|v| !v.is_nan())),
                    false => (None, None),
                };
                let statistics = double_statistics(field, Some(nulls as i64), lo, hi);
                data_page(field, values.len(), body, Encoding::Plain, statistics)
            })
            .collect::<Result<_, _>>(),
        Column::UInt32(values) => defined_pages(
            &values,
            (field, min_max),
            (PAGE_BYTES / 5, 4),
            |b, v| b.extend_from_slice(bytemuck::cast_slice(v)),
            |lo, hi| int32_statistics(field, Some(0), lo, hi),
        ),
        Column::UInt64(values) => defined_pages(
            &values,
            (field, min_max),
            (PAGE_BYTES / 9, 8),
            |b, v| b.extend_from_slice(bytemuck::cast_slice(v)),
            // UINT64 is stored in INT64 with the same bits.
            |lo, hi| {
                PrimitiveStatistics::<i64> {
                    primitive_type: field.clone(),
                    null_count: Some(0),
                    distinct_count: None,
                    min_value: lo.map(|v| v as i64),
                    max_value: hi.map(|v| v as i64),
                }
                .serialize()
            },
        ),
        Column::Boolean(values) => defined_pages(
            &values,
            (field, min_max),
            (PAGE_BYTES * 4, 1),
            |b, v| bit_pack_bools(b, v.iter().copied()),
            |lo, hi| {
                BooleanStatistics {
                    null_count: Some(0),
                    distinct_count: None,
                    min_value: lo,
                    max_value: hi,
                }
                .serialize()
            },
        ),
    }
}

/// The PLAIN pages of `values`, none null, `per_page` to a page: `put` appends a page's
/// values, `statistics` makes its statistics from its bounds (when `min_max`).
fn defined_pages<T: PartialOrd + Copy>(
    values: &[T],
    (field, min_max): (&PrimitiveType, bool),
    (per_page, size): (usize, usize),
    put: impl Fn(&mut Vec<u8>, &[T]),
    statistics: impl Fn(Option<T>, Option<T>) -> ParquetStatistics,
) -> Result<Vec<CompressedPage>, String> {
    values
        .chunks(per_page.max(1))
        .map(|values| {
            let mut body = Vec::with_capacity(values.len() * size + 16);
            def_levels_uniform(&mut body, values.len(), true);
            put(&mut body, values);
            let (lo, hi) = match min_max {
                true => bounds(values.iter().copied()),
                false => (None, None),
            };
            data_page(
                field,
                values.len(),
                body,
                Encoding::Plain,
                statistics(lo, hi),
            )
        })
        .collect()
}

/// The pages of a dictionary column: the dictionary, then a data page per page of `keys`.
fn dictionary_pages(
    values: &Dictionary,
    keys: &Keys,
    field: &PrimitiveType,
    min_max: bool,
) -> Result<Vec<CompressedPage>, String> {
    if keys.bound > values.len() {
        return Err(format!(
            "column `{}`: a key past its {} dictionary values",
            field.field_info.name,
            values.len()
        ));
    }
    let mut out = vec![values.page()?];
    for p in &keys.pages {
        let statistics = values.statistics(&p.used, p.nulls, min_max, field);
        out.push(data_page(
            field,
            p.rows,
            p.body.clone(),
            Encoding::RleDictionary,
            statistics,
        )?);
    }
    Ok(out)
}

/// A V1 data page of `rows` rows of the OPTIONAL field `field`, its body compressed.
fn data_page(
    field: &PrimitiveType,
    rows: usize,
    body: Vec<u8>,
    encoding: Encoding,
    statistics: ParquetStatistics,
) -> Result<CompressedPage, String> {
    let header = DataPageHeaderV1 {
        num_values: rows as i32,
        encoding: encoding.into(),
        definition_level_encoding: Encoding::Rle.into(),
        repetition_level_encoding: Encoding::Rle.into(),
        statistics: Some(statistics),
    };
    let descriptor = Descriptor {
        primitive_type: field.clone(),
        max_def_level: 1,
        max_rep_level: 0,
    };
    Ok(CompressedPage::Data(CompressedDataPage::new(
        DataPageHeader::V1(header),
        CowBuffer::Owned(lz4_raw(&body)?),
        Compression::Lz4Raw,
        body.len(),
        descriptor,
        rows,
    )))
}

/// LZ4's acceleration for every page (1 is LZ4's default, polars' choice). Measured on the
/// gate's `run-paper-pnorm` workload (callgrind, LZ4's own instructions, and its poses.parquet):
/// 1: 139.4 M, 8,770,876 bytes; 2: 111.2 M (−20 %), 8,818,244 bytes (+0.5 %); 3: 95.4 M, but
/// 9,144,628 bytes (+4.3 %). On the paper run, 2 makes the file 531.7 → 537.4 MB.
const LZ4_ACCELERATION: i32 = 2;

/// `body` compressed as Parquet's LZ4_RAW (an LZ4 block, no frame, no size prefix).
fn lz4_raw(body: &[u8]) -> Result<Vec<u8>, String> {
    let lz4_error = |e: std::io::Error| format!("LZ4 compression failed: {e}");
    let bound = lz4::block::compress_bound(body.len()).map_err(lz4_error)?;
    let mut out = vec![0u8; bound];
    let mode = lz4::block::CompressionMode::FAST(LZ4_ACCELERATION);
    let written =
        lz4::block::compress_to_buffer(body, Some(mode), false, &mut out).map_err(lz4_error)?;
    out.truncate(written);
    Ok(out)
}

// PLAIN values are little-endian: the in-memory bytes of these targets' numbers.
const _: () = assert!(
    cfg!(target_endian = "little"),
    "PLAIN pages are written as memory"
);

/// A page body of doubles: definition levels from the NaNs, then the other values; and the
/// number of nulls.
fn float_body(values: &[f64]) -> (Vec<u8>, usize) {
    // The validity bitmap, a byte per 8 values (fixed-length groups unroll).
    let mut bitmap = vec![0u8; values.len().div_ceil(8)];
    let groups = values.chunks_exact(8);
    let rest = groups.remainder();
    let defined_bits = |group: &[f64]| {
        group
            .iter()
            .enumerate()
            .fold(0u8, |byte, (i, v)| byte | (u8::from(!v.is_nan()) << i))
    };
    for (byte, group) in bitmap.iter_mut().zip(groups) {
        let bit = |k: usize| u8::from(!group[k].is_nan()) << k;
        *byte = bit(0) | bit(1) | bit(2) | bit(3) | bit(4) | bit(5) | bit(6) | bit(7);
    }
    if !rest.is_empty() {
        bitmap[values.len() / 8] = defined_bits(rest);
    }
    let defined: usize = bitmap.iter().map(|b| b.count_ones() as usize).sum();
    let nulls = values.len() - defined;
    let mut body = Vec::with_capacity(bitmap.len() + 32 + (defined + 1) * 8);
    if nulls == 0 || defined == 0 {
        def_levels_uniform(&mut body, values.len(), nulls == 0);
    } else {
        def_levels_bits(&mut body, &bitmap);
    }
    if nulls == 0 {
        body.extend_from_slice(bytemuck::cast_slice(values));
    } else {
        // Each value stored unconditionally, kept by advancing past it only when defined (no
        // branch on a null pattern that is as random as the poses' admissibility); one spare
        // slot takes the last store.
        let start = body.len();
        body.resize(start + (defined + 1) * 8, 0);
        let out = &mut body[start..];
        let mut end = 0;
        for &v in values {
            out[end..end + 8].copy_from_slice(&v.to_le_bytes());
            end += usize::from(!v.is_nan()) * 8;
        }
        body.truncate(start + defined * 8);
    }
    (body, nulls)
}

/// Definition levels (V1: the byte length, then the hybrid) of `rows` rows all defined or all
/// null: one RLE run.
fn def_levels_uniform(out: &mut Vec<u8>, rows: usize, defined: bool) {
    let mut run = Vec::with_capacity(8);
    if rows > 0 {
        uleb128(&mut run, (rows as u64) << 1);
        run.push(u8::from(defined));
    }
    out.extend((run.len() as u32).to_le_bytes());
    out.extend(run);
}

/// Definition levels of rows whose validity bitmap (LSB first, 1 = defined) is `bitmap`:
/// one bit-packed run of its bytes (the reader stops at the page's value count).
fn def_levels_bits(out: &mut Vec<u8>, bitmap: &[u8]) {
    let mut header = Vec::with_capacity(10);
    uleb128(&mut header, ((bitmap.len() as u64) << 1) | 1);
    out.extend(((header.len() + bitmap.len()) as u32).to_le_bytes());
    out.extend(header);
    out.extend_from_slice(bitmap);
}

/// `bits` packed LSB first into whole bytes (the last one padded with zeros).
fn bit_pack_bools(out: &mut Vec<u8>, bits: impl Iterator<Item = bool>) {
    let (mut byte, mut n) = (0u8, 0);
    for b in bits {
        byte |= u8::from(b) << n;
        n += 1;
        if n == 8 {
            out.push(byte);
            (byte, n) = (0, 0);
        }
    }
    if n > 0 {
        out.push(byte);
    }
}

/// Appends `keys` in the RLE/bit-packing hybrid with `width` bits a key (no length prefix).
fn hybrid(out: &mut Vec<u8>, keys: &[u32], width: u32) {
    // Keys from `literal` up to `i` wait to be bit-packed; a bit-packed run holds a multiple
    // of 8 keys unless it is the last, so a run ends one only after filling its last group.
    let (mut literal, mut i) = (0, 0);
    while i < keys.len() {
        let run = keys[i..].iter().take_while(|&&k| k == keys[i]).count();
        let fill = (8 - (i - literal) % 8) % 8;
        if run >= fill + MIN_RUN {
            bit_packed(out, &keys[literal..i + fill], width);
            rle_run(out, run - fill, keys[i], width);
            i += run;
            literal = i;
        } else {
            i += run;
        }
    }
    bit_packed(out, &keys[literal..], width);
}

/// One RLE run: `count` times `value`, in `⌈width / 8⌉` little-endian bytes.
fn rle_run(out: &mut Vec<u8>, count: usize, value: u32, width: u32) {
    uleb128(out, (count as u64) << 1);
    out.extend(&value.to_le_bytes()[..width.div_ceil(8) as usize]);
}

/// One bit-packed run of `keys` (none: nothing), padded with zeros to a multiple of 8 keys.
fn bit_packed(out: &mut Vec<u8>, keys: &[u32], width: u32) {
    if keys.is_empty() {
        return;
    }
    let groups = keys.len().div_ceil(8);
    uleb128(out, ((groups as u64) << 1) | 1);
    let (mut acc, mut bits) = (0u64, 0u32);
    for &k in keys {
        acc |= u64::from(k) << bits;
        bits += width;
        while bits >= 8 {
            out.push(acc as u8);
            acc >>= 8;
            bits -= 8;
        }
    }
    if bits > 0 {
        out.push(acc as u8);
    }
    // The padding keys (zeros) of the last group.
    let padded_bytes = groups * width as usize;
    let written = (keys.len() * width as usize).div_ceil(8);
    out.resize(out.len() + (padded_bytes - written), 0);
}

/// Unsigned LEB128, the hybrid's run headers.
fn uleb128(out: &mut Vec<u8>, mut v: u64) {
    loop {
        let byte = (v & 0x7f) as u8;
        v >>= 7;
        if v == 0 {
            out.push(byte);
            return;
        }
        out.push(byte | 0x80);
    }
}

/// Bits needed for `max` (0 for 0).
fn bit_width(max: u32) -> u32 {
    32 - max.leading_zeros()
}

/// The distinct values of `keys` (each below `bound`), ascending.
fn distinct(keys: &[u32], bound: usize) -> Vec<u32> {
    let mut seen = vec![false; bound];
    let mut last = None;
    for &k in keys {
        // Keys come in runs (a pose's rows): skip the repeats without touching `seen`.
        if last != Some(k) {
            seen[k as usize] = true;
            last = Some(k);
        }
    }
    (0..bound as u32).filter(|&k| seen[k as usize]).collect()
}

/// A PLAIN byte array: its length, then its bytes.
fn plain_text(out: &mut Vec<u8>, s: &str) {
    out.extend((s.len() as u32).to_le_bytes());
    out.extend(s.as_bytes());
}

/// The least and the greatest of `values` (`None` for none).
fn bounds<T: PartialOrd + Copy>(values: impl Iterator<Item = T>) -> (Option<T>, Option<T>) {
    values.fold((None, None), |(lo, hi), v| {
        (
            Some(lo.map_or(v, |l| if v < l { v } else { l })),
            Some(hi.map_or(v, |h| if v > h { v } else { h })),
        )
    })
}

/// [`bounds`] of doubles (none NaN), with zero's sign as Parquet asks: a minimum of zero is
/// written −0 and a maximum +0, so that readers filtering on either zero keep the page.
fn float_bounds(values: impl Iterator<Item = f64>) -> (Option<f64>, Option<f64>) {
    let (lo, hi) = bounds(values);
    (
        lo.map(|v| if v == 0.0 { -0.0 } else { v }),
        hi.map(|v| if v == 0.0 { 0.0 } else { v }),
    )
}

fn double_statistics(
    field: &PrimitiveType,
    nulls: Option<i64>,
    lo: Option<f64>,
    hi: Option<f64>,
) -> ParquetStatistics {
    PrimitiveStatistics::<f64> {
        primitive_type: field.clone(),
        null_count: nulls,
        distinct_count: None,
        min_value: lo,
        max_value: hi,
    }
    .serialize()
}

fn int32_statistics(
    field: &PrimitiveType,
    nulls: Option<i64>,
    lo: Option<u32>,
    hi: Option<u32>,
) -> ParquetStatistics {
    PrimitiveStatistics::<i32> {
        primitive_type: field.clone(),
        null_count: nulls,
        distinct_count: None,
        min_value: lo.map(|v| v as i32),
        max_value: hi.map(|v| v as i32),
    }
    .serialize()
}

#[cfg(test)]
mod tests {
    //! Pages checked against independent readers: polars' Parquet reader decodes a file made of
    //! them (definition levels, PLAIN and dictionary values, the hybrid's runs and groups), and
    //! each page's statistics are compared with a brute-force pass over its values.
    use super::*;
    use crate::encode::{encode_pages, parquet_fields, streamed_file_options, write_group, Bounds};
    use crate::exact_sum::tests::next;
    use polars::prelude::{CompatLevel, DataFrame, DataType, Field, Schema, SchemaExt};
    use polars_io::prelude::{ParquetReader, SerReader};
    use polars_parquet::parquet::statistics::Statistics;
    use polars_parquet::write::FileWriter;
    use std::time::Duration;

    /// Keys below `bound` in runs of random lengths (1 to `longest`), so that RLE runs, short
    /// runs inside bit-packed groups, and runs that complete a group all occur.
    fn keys(state: &mut u64, rows: usize, bound: u32, longest: u64) -> Vec<u32> {
        let mut out = Vec::with_capacity(rows);
        while out.len() < rows {
            let key = (next(state) % u64::from(bound)) as u32;
            let run = 1 + (next(state) % longest) as usize;
            out.extend(std::iter::repeat_n(key, run.min(rows - out.len())));
        }
        out
    }

    /// A file of one row group made of `columns` (named `c0`, `c1`, … with `types`), read
    /// back by polars.
    fn round_trip(types: &[DataType], columns: Vec<(Column<'_>, Bounds)>) -> DataFrame {
        let schema = Schema::from_iter(
            types
                .iter()
                .enumerate()
                .map(|(i, t)| Field::new(format!("c{i}").into(), t.clone())),
        )
        .to_arrow(CompatLevel::oldest());
        let fields = parquet_fields(&schema).unwrap();
        let group = encode_pages(columns, &fields, Duration::ZERO).expect("encodes");
        let mut file = FileWriter::try_new(Vec::new(), schema, streamed_file_options()).unwrap();
        write_group(&mut file, group).unwrap();
        file.end(None).unwrap();
        ParquetReader::new(std::io::Cursor::new(file.into_inner()))
            .finish()
            .expect("polars reads the file")
    }

    #[test]
    fn dictionary_keys_read_back_for_every_width_and_run_pattern() {
        let mut state = 5u64;
        // Bounds from one key (width 0) to 2^17 keys, runs from all singletons to long runs,
        // and row counts past one page of keys.
        for (bound, longest, rows) in [
            (1u32, 1u64, 1000usize),
            (2, 1, 1001),
            (3, 9, 777),
            (45, 1, 5000),
            (45, 60, 5003),
            (255, 20, 4096),
            (256, 3, 3000),
            (1 << 17, 30, 10_000),
            (7, 400, (PAGE_BYTES / 5) * 2 + 13),
        ] {
            let keys_of_rows = keys(&mut state, rows, bound, longest);
            let values: Vec<u32> = (0..bound)
                .map(|k| k.wrapping_mul(2_654_435_761) >> 1)
                .collect();
            let text: Vec<String> = (0..bound.min(300)).map(|k| format!("m{k:03}")).collect();
            let keys = Keys::new(&keys_of_rows, true);
            let mut columns = vec![(
                Column::Dictionary(Dictionary::UInt32(values.clone()), &keys),
                Bounds::MinMax,
            )];
            let mut types = vec![DataType::UInt32];
            let text_keys;
            if bound <= 300 {
                text_keys = Keys::new(&keys_of_rows, true);
                columns.push((
                    Column::Dictionary(Dictionary::Text(text.clone()), &text_keys),
                    Bounds::MinMax,
                ));
                types.push(DataType::String);
            }
            // The same keys all null (the motion columns off a trajectory).
            let null_keys = Keys::new(&keys_of_rows, false);
            columns.push((
                Column::Dictionary(Dictionary::Float64(vec![0.0; bound as usize]), &null_keys),
                Bounds::MinMax,
            ));
            types.push(DataType::Float64);
            let df = round_trip(&types, columns);
            let nulls = df.column(&format!("c{}", types.len() - 1)).unwrap();
            assert_eq!(nulls.null_count(), rows, "bound {bound}");
            let read = df.column("c0").unwrap().u32().unwrap();
            assert_eq!(read.len(), rows, "bound {bound}");
            assert_eq!(read.null_count(), 0);
            for (r, &k) in keys_of_rows.iter().enumerate() {
                assert_eq!(
                    read.get(r),
                    Some(values[k as usize]),
                    "bound {bound}, row {r}"
                );
            }
            if bound <= 300 {
                let read = df.column("c1").unwrap().str().unwrap();
                for (r, &k) in keys_of_rows.iter().enumerate() {
                    assert_eq!(read.get(r), Some(text[k as usize].as_str()), "row {r}");
                }
            }
        }
    }

    #[test]
    fn plain_values_and_nulls_read_back_across_pages() {
        let mut state = 9u64;
        let rows = (PAGE_BYTES / 9) * 2 + 77; // three pages of doubles
        let uniform = |s: &mut u64| (next(s) >> 11) as f64 / (1u64 << 53) as f64;
        // No NaN, all NaN, NaN every 45th row, NaN at random (a third), signed zeros and
        // infinities among the values.
        let patterns: Vec<Vec<f64>> = vec![
            (0..rows).map(|_| uniform(&mut state) * 200.0).collect(),
            vec![f64::NAN; rows],
            (0..rows)
                .map(|r| {
                    if r % 45 == 0 {
                        f64::NAN
                    } else {
                        r as f64 - 1e5
                    }
                })
                .collect(),
            (0..rows)
                .map(|r| match next(&mut state) % 6 {
                    0 | 1 => f64::NAN,
                    2 => [-0.0, 0.0, f64::INFINITY, f64::NEG_INFINITY][r % 4],
                    _ => uniform(&mut state) - 0.5,
                })
                .collect(),
        ];
        let integers: Vec<u32> = (0..rows).map(|_| next(&mut state) as u32).collect();
        let wide: Vec<u64> = (0..rows).map(|_| next(&mut state)).collect();
        let flags: Vec<bool> = (0..rows)
            .map(|_| next(&mut state).is_multiple_of(3))
            .collect();
        let mut columns: Vec<(Column<'_>, Bounds)> = patterns
            .iter()
            .map(|p| (Column::Float64(Cow::Borrowed(p)), Bounds::NullCount))
            .collect();
        columns.push((Column::UInt32(Cow::Borrowed(&integers)), Bounds::NullCount));
        columns.push((Column::UInt64(Cow::Borrowed(&wide)), Bounds::NullCount));
        columns.push((Column::Boolean(Cow::Borrowed(&flags)), Bounds::MinMax));
        let mut types = vec![DataType::Float64; patterns.len()];
        types.extend([DataType::UInt32, DataType::UInt64, DataType::Boolean]);
        let df = round_trip(&types, columns);
        for (i, p) in patterns.iter().enumerate() {
            let read = df.column(&format!("c{i}")).unwrap().f64().unwrap();
            assert_eq!(read.len(), rows);
            for (r, v) in p.iter().enumerate() {
                match read.get(r) {
                    None => assert!(v.is_nan(), "pattern {i}, row {r}: null for {v}"),
                    Some(x) => assert_eq!(x.to_bits(), v.to_bits(), "pattern {i}, row {r}"),
                }
            }
        }
        let read = df.column(&format!("c{}", patterns.len())).unwrap();
        assert!(read
            .u32()
            .unwrap()
            .into_no_null_iter()
            .eq(integers.iter().copied()));
        let read = df.column(&format!("c{}", patterns.len() + 1)).unwrap();
        assert!(read
            .u64()
            .unwrap()
            .into_no_null_iter()
            .eq(wide.iter().copied()));
        let read = df.column(&format!("c{}", patterns.len() + 2)).unwrap();
        assert!(read
            .bool()
            .unwrap()
            .iter()
            .eq(flags.iter().map(|&f| Some(f))));
    }

    /// The statistics in a data page's header.
    fn statistics_of(page: &CompressedPage) -> Option<Statistics> {
        match page {
            CompressedPage::Data(p) => {
                Some(p.statistics().expect("has statistics").expect("decodes"))
            }
            CompressedPage::Dict(_) => None,
        }
    }

    #[test]
    fn page_statistics_are_those_of_the_page_rows() {
        let field = |t: DataType| {
            let schema =
                Schema::from_iter([Field::new("c".into(), t)]).to_arrow(CompatLevel::oldest());
            match parquet_fields(&schema).unwrap().remove(0) {
                polars_parquet::write::ParquetType::PrimitiveType(p) => p,
                _ => unreachable!(),
            }
        };
        let mut state = 3u64;
        // Keys that use only some dictionary entries, over two pages.
        let rows = PAGE_BYTES / 5 + 1000;
        let keys_of_rows: Vec<u32> = (0..rows)
            .map(|_| 10 + (next(&mut state) % 20) as u32)
            .collect();
        let values: Vec<f64> = (0..40).map(|k| (k as f64 - 20.0) * 0.5).collect();
        let keys = Keys::new(&keys_of_rows, true);
        let written = pages(
            Column::Dictionary(Dictionary::Float64(values.clone()), &keys),
            &field(DataType::Float64),
            true,
        )
        .unwrap();
        assert_eq!(written.len(), 3, "a dictionary page and two data pages");
        for (page, rows) in written[1..].iter().zip(keys_of_rows.chunks(PAGE_BYTES / 5)) {
            let Some(Statistics::Double(s)) = statistics_of(page) else {
                panic!("double statistics")
            };
            let used = rows.iter().map(|&k| values[k as usize]);
            let lo = used.clone().fold(f64::INFINITY, f64::min);
            let hi = used.fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(
                (s.min_value, s.max_value, s.null_count),
                (Some(lo), Some(hi), Some(0))
            );
        }
        // All-null keys: a null count, no bounds.
        let null_keys = Keys::new(&keys_of_rows[..100], false);
        let written = pages(
            Column::Dictionary(Dictionary::Float64(values.clone()), &null_keys),
            &field(DataType::Float64),
            true,
        )
        .unwrap();
        let Some(Statistics::Double(s)) = statistics_of(&written[1]) else {
            panic!()
        };
        assert_eq!(
            (s.min_value, s.max_value, s.null_count),
            (None, None, Some(100))
        );
        // Strings compare as bytes; a zero minimum is −0 and a zero maximum +0.
        let text = vec!["solved".to_string(), "infeasible".into(), "Z".into()];
        let text_keys = Keys::new(&[0, 1, 1, 0], true);
        let written = pages(
            Column::Dictionary(Dictionary::Text(text), &text_keys),
            &field(DataType::String),
            true,
        )
        .unwrap();
        let Some(Statistics::Binary(s)) = statistics_of(&written[1]) else {
            panic!()
        };
        assert_eq!(s.min_value.as_deref(), Some(&b"infeasible"[..]));
        assert_eq!(s.max_value.as_deref(), Some(&b"solved"[..]));
        let zeros = [0.0, f64::NAN, -0.0, 0.0];
        let written = pages(
            Column::Float64(Cow::Borrowed(&zeros)),
            &field(DataType::Float64),
            true,
        )
        .unwrap();
        let Some(Statistics::Double(s)) = statistics_of(&written[0]) else {
            panic!()
        };
        assert_eq!(s.min_value.map(f64::to_bits), Some((-0.0f64).to_bits()));
        assert_eq!(s.max_value.map(f64::to_bits), Some(0.0f64.to_bits()));
        assert_eq!(s.null_count, Some(1));
        // Measured columns: the null count only.
        let written = pages(
            Column::Float64(Cow::Borrowed(&zeros)),
            &field(DataType::Float64),
            false,
        )
        .unwrap();
        let Some(Statistics::Double(s)) = statistics_of(&written[0]) else {
            panic!()
        };
        assert_eq!(
            (s.min_value, s.max_value, s.null_count),
            (None, None, Some(1))
        );
    }

    #[test]
    fn a_column_that_does_not_fit_its_field_is_refused() {
        let schema = Schema::from_iter([Field::new("c".into(), DataType::Float64)])
            .to_arrow(CompatLevel::oldest());
        let polars_parquet::write::ParquetType::PrimitiveType(field) =
            parquet_fields(&schema).unwrap().remove(0)
        else {
            unreachable!()
        };
        let integers = [1u32, 2];
        let error = pages(Column::UInt32(Cow::Borrowed(&integers)), &field, false).unwrap_err();
        assert!(
            error.contains("Double") && error.contains("Int32"),
            "{error}"
        );
        let keys = Keys::new(&[0, 3], true);
        let error = pages(
            Column::Dictionary(Dictionary::Float64(vec![1.0, 2.0]), &keys),
            &field,
            true,
        )
        .unwrap_err();
        assert!(error.contains("past its 2 dictionary values"), "{error}");
    }
}
