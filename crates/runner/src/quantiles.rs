//! The distribution of one quantity of a summary row (μ, a per-pose output such as a margin)
//! in bounded memory, mergeable exactly across shards.
//!
//! Up to [`EXACT_QUANTILE_LIMIT`] values are kept one by one, so small runs get exact
//! medians. Beyond, the values are counted in logarithmic buckets (a DDSketch-style sketch):
//! with γ = (1 + α)/(1 − α) and α = [`SKETCH_RELATIVE_ERROR`], a value x ≠ 0 falls in bucket
//! i = ⌈log_γ |x|⌉ of its sign, whose representative 2γⁱ/(γ + 1) is within α|x| of every value
//! of the bucket; so the sketch's value of any rank is within α (relative) of the exact one.
//! Magnitudes below the smallest normal f64 (2.2e-308) count as zero. Minimum and maximum are
//! exact in both forms, and quantiles are clamped to them.
//!
//! Which form a row ends in depends only on how many values it has, and a sketch's counts only
//! on the multiset of values, so shards merged in any grouping give the one-machine state.

use cablebench_results::{EXACT_QUANTILE_LIMIT, SKETCH_RELATIVE_ERROR};
use serde::{Deserialize, Serialize};

/// The values of one quantity: exact while few, a sketch beyond.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quantiles {
    /// Values counted.
    count: u64,
    /// Smallest and largest value (meaningless while `count` is 0).
    min: f64,
    max: f64,
    /// The values, while `count ≤ EXACT_QUANTILE_LIMIT` (empty once sketched).
    values: Vec<f64>,
    /// The sketch, once `count > EXACT_QUANTILE_LIMIT`.
    sketch: Option<Sketch>,
}

/// Bucket counts of positive and negative values (dense from an offset) and the zeros.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Sketch {
    positive: Buckets,
    negative: Buckets,
    zeros: u64,
}

/// Counts of buckets `offset ..` of one sign: dense in memory, `(bucket, count)` of the
/// non-empty ones when stored.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(from = "SparseBuckets", into = "SparseBuckets")]
struct Buckets {
    offset: i32,
    counts: Vec<u64>,
}

#[derive(Serialize, Deserialize)]
struct SparseBuckets(Vec<(i32, u64)>);

impl From<Buckets> for SparseBuckets {
    fn from(b: Buckets) -> Self {
        SparseBuckets(
            b.counts
                .iter()
                .enumerate()
                .filter(|(_, &c)| c > 0)
                .map(|(k, &c)| (b.offset + k as i32, c))
                .collect(),
        )
    }
}

impl From<SparseBuckets> for Buckets {
    fn from(sparse: SparseBuckets) -> Self {
        let mut b = Buckets::default();
        for (index, count) in sparse.0 {
            // Indices come from a file: bounded by those of finite f64 magnitudes.
            b.add(index.clamp(-MAX_INDEX, MAX_INDEX), count);
        }
        b
    }
}

/// ln γ for the sketch's α.
fn ln_gamma() -> f64 {
    let a = SKETCH_RELATIVE_ERROR;
    ((1.0 + a) / (1.0 - a)).ln()
}

/// `⌈q⌉` for `|q|` below 2³¹, without a call to libm's `ceil` (the portable x86-64 target has
/// no rounding instruction, and this runs once per sketched value).
fn ceil_to_i32(q: f64) -> i32 {
    let t = q as i32; // toward zero
    if f64::from(t) < q {
        t + 1
    } else {
        t
    }
}

/// The largest bucket index of a finite magnitude (1.8e308 and 2.2e-308 give |i| ≈ 355,000).
const MAX_INDEX: i32 = 400_000;

/// Equal when the non-empty buckets are (the dense range may start elsewhere).
impl PartialEq for Buckets {
    fn eq(&self, other: &Buckets) -> bool {
        self.iter().eq(other.iter())
    }
}

impl Buckets {
    fn add(&mut self, index: i32, count: u64) {
        if self.counts.is_empty() {
            self.offset = index;
        }
        if index < self.offset {
            let grow = (self.offset - index) as usize;
            self.counts.splice(0..0, std::iter::repeat_n(0, grow));
            self.offset = index;
        }
        let k = (index - self.offset) as usize;
        if k >= self.counts.len() {
            self.counts.resize(k + 1, 0);
        }
        self.counts[k] = self.counts[k].saturating_add(count);
    }

    fn merge(&mut self, other: &Buckets) {
        for (k, &c) in other.counts.iter().enumerate() {
            if c > 0 {
                self.add(other.offset + k as i32, c);
            }
        }
    }

    /// `(bucket, count)` of the non-empty buckets, ascending.
    fn iter(&self) -> impl DoubleEndedIterator<Item = (i32, u64)> + '_ {
        self.counts
            .iter()
            .enumerate()
            .filter(|(_, &c)| c > 0)
            .map(|(k, &c)| (self.offset + k as i32, c))
    }
}

impl Sketch {
    fn add(&mut self, v: f64) {
        let magnitude = v.abs();
        if magnitude < f64::MIN_POSITIVE {
            self.zeros += 1;
            return;
        }
        let index = ceil_to_i32(magnitude.ln() / ln_gamma());
        if v > 0.0 {
            self.positive.add(index, 1);
        } else {
            self.negative.add(index, 1);
        }
    }

    fn merge(&mut self, other: &Sketch) {
        self.positive.merge(&other.positive);
        self.negative.merge(&other.negative);
        self.zeros += other.zeros;
    }

    /// `(lower, upper, count)` of the non-empty buckets, ascending: negative values in
    /// `[−γⁱ, −γⁱ⁻¹)`, zeros in `[0, 0]`, positive values in `(γⁱ⁻¹, γⁱ]`.
    fn buckets(&self) -> Vec<(f64, f64, u64)> {
        let gamma = ln_gamma().exp();
        let mut out: Vec<(f64, f64, u64)> = self
            .negative
            .iter()
            .rev()
            .map(|(i, c)| (-gamma.powi(i), -gamma.powi(i - 1), c))
            .collect();
        if self.zeros > 0 {
            out.push((0.0, 0.0, self.zeros));
        }
        out.extend(
            self.positive
                .iter()
                .map(|(i, c)| (gamma.powi(i - 1), gamma.powi(i), c)),
        );
        out
    }

    /// The representative of the value of 0-based ascending rank `rank`.
    fn value_of_rank(&self, rank: u64) -> f64 {
        let gamma = ln_gamma().exp();
        let representative = |i: i32| 2.0 * gamma.powi(i) / (gamma + 1.0);
        let mut seen = 0;
        // Ascending: negative values from the largest magnitude, zeros, positive values.
        for (i, c) in self.negative.iter().rev() {
            seen += c;
            if seen > rank {
                return -representative(i);
            }
        }
        seen += self.zeros;
        if seen > rank {
            return 0.0;
        }
        for (i, c) in self.positive.iter() {
            seen += c;
            if seen > rank {
                return representative(i);
            }
        }
        f64::NAN
    }
}

impl Quantiles {
    /// Counts one finite value.
    pub fn add(&mut self, v: f64) {
        debug_assert!(v.is_finite());
        if self.count == 0 {
            (self.min, self.max) = (v, v);
        } else {
            self.min = self.min.min(v);
            self.max = self.max.max(v);
        }
        self.count += 1;
        match &mut self.sketch {
            Some(s) => s.add(v),
            None => {
                self.values.push(v);
                self.sketch_if_full();
            }
        }
    }

    /// Folds `other` in: the state of the union of both value sets.
    pub fn merge(&mut self, other: &Quantiles) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            (self.min, self.max) = (other.min, other.max);
        } else {
            self.min = self.min.min(other.min);
            self.max = self.max.max(other.max);
        }
        self.count += other.count;
        match (&mut self.sketch, &other.sketch) {
            (None, None) => {
                self.values.extend_from_slice(&other.values);
                self.sketch_if_full();
            }
            (mine, theirs) => {
                let mine = mine.get_or_insert_with(|| sketch_of(&self.values));
                self.values = Vec::new();
                match theirs {
                    Some(t) => mine.merge(t),
                    None => other.values.iter().for_each(|&v| mine.add(v)),
                }
            }
        }
    }

    /// Sketches the values once they are more than the exact form keeps. The test is inlined
    /// into every exact `add` (a call per value was ~1 % of a paper run); the sketching, once
    /// per quantity, is not.
    #[inline(always)]
    fn sketch_if_full(&mut self) {
        if self.values.len() > EXACT_QUANTILE_LIMIT {
            self.sketch_values();
        }
    }

    #[cold]
    #[inline(never)]
    fn sketch_values(&mut self) {
        self.sketch = Some(sketch_of(&self.values));
        self.values = Vec::new();
    }

    /// Checks a state read from a file: the count equal to the values kept or to the sketch's
    /// counts, and the form the one a run gives for that count.
    pub(crate) fn check(&self) -> Result<(), String> {
        let count = self.count;
        match &self.sketch {
            None => {
                if self.values.len() as u64 != count || self.values.len() > EXACT_QUANTILE_LIMIT {
                    return Err(format!(
                        "{} values kept for a count of {count}",
                        self.values.len()
                    ));
                }
                if !self.values.iter().all(|v| v.is_finite()) {
                    return Err("a kept value is not finite".into());
                }
            }
            Some(sketch) => {
                let counted = sketch
                    .positive
                    .iter()
                    .chain(sketch.negative.iter())
                    .try_fold(sketch.zeros, |a, (_, c)| a.checked_add(c));
                if counted != Some(count) || !self.values.is_empty() {
                    return Err(format!(
                        "a sketch counting {counted:?} for a count of {count}"
                    ));
                }
                if count as usize <= EXACT_QUANTILE_LIMIT {
                    return Err(format!(
                        "a sketch for {count} values, which a run keeps one by one"
                    ));
                }
            }
        }
        if count > 0 && !(self.min.is_finite() && self.max.is_finite() && self.min <= self.max) {
            return Err(format!("minimum {} and maximum {}", self.min, self.max));
        }
        Ok(())
    }

    /// Values counted.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Whether the values are kept one by one (quantiles exact).
    pub(crate) fn is_exact(&self) -> bool {
        self.sketch.is_none()
    }

    /// The smallest value, NaN when empty.
    pub fn min(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.min
        }
    }

    /// The largest value, NaN when empty.
    pub fn max(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.max
        }
    }

    /// The median: the middle value, or the mean of the two middle ones for an even count;
    /// NaN when empty.
    pub fn median(&self) -> f64 {
        if self.count == 0 {
            return f64::NAN;
        }
        match &self.sketch {
            None => cablebench_results::median(&self.values),
            Some(s) => {
                let (low, high) = ((self.count - 1) / 2, self.count / 2);
                let m = 0.5 * (s.value_of_rank(low) + s.value_of_rank(high));
                m.clamp(self.min, self.max)
            }
        }
    }

    /// The histogram of the values on the sketch's logarithmic buckets (relative width
    /// about 2 [`SKETCH_RELATIVE_ERROR`]), `(lower, upper, count)` ascending, the same whether
    /// the values are kept exactly or sketched (the buckets depend on the values alone).
    pub fn histogram(&self) -> Vec<(f64, f64, u64)> {
        match &self.sketch {
            Some(s) => s.buckets(),
            None => sketch_of(&self.values).buckets(),
        }
    }

    /// The value of 0-based ascending rank `⌊q (count − 1)⌋`, NaN when empty.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.count == 0 {
            return f64::NAN;
        }
        let rank = (q.clamp(0.0, 1.0) * (self.count - 1) as f64).floor() as u64;
        match &self.sketch {
            None => {
                let mut values = self.values.clone();
                *values
                    .select_nth_unstable_by(rank as usize, f64::total_cmp)
                    .1
            }
            Some(s) => s.value_of_rank(rank).clamp(self.min, self.max),
        }
    }
}

fn sketch_of(values: &[f64]) -> Sketch {
    let mut s = Sketch::default();
    for &v in values {
        s.add(v);
    }
    s
}

#[cfg(test)]
mod tests {
    /// `ceil_to_i32` is `ceil` on the bucket indices' range: integers, halves, values next to
    /// integers, both signs.
    #[test]
    fn ceil_to_i32_is_ceil() {
        for k in -400_001..400_001 {
            let k = f64::from(k);
            for q in [k, k + 0.5, k - 1e-9, k + 1e-9, k.next_up(), k.next_down()] {
                assert_eq!(super::ceil_to_i32(q), q.ceil() as i32, "{q}");
            }
        }
    }

    use super::*;

    /// A deterministic spread of signed values over many magnitudes, zeros included.
    fn values(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..n)
            .map(|i| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                match i % 11 {
                    0 => 0.0,
                    1..=3 => -(10f64).powf(6.0 * u - 3.0),
                    _ => (10f64).powf(8.0 * u - 4.0),
                }
            })
            .collect()
    }

    fn sorted(v: &[f64]) -> Vec<f64> {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        s
    }

    #[test]
    fn few_values_give_exact_quantiles() {
        let v = values(1001, 1);
        let mut q = Quantiles::default();
        v.iter().for_each(|&x| q.add(x));
        let s = sorted(&v);
        assert!(q.is_exact());
        assert_eq!(q.median(), s[500]);
        assert_eq!(q.quantile(0.95), s[950]);
        assert_eq!((q.min(), q.max()), (s[0], s[1000]));
    }

    /// Against the sorted values (an independent computation): every quantile of the sketch is
    /// within the stated relative error of the exact value of the same rank; min and max exact.
    #[test]
    fn sketched_quantiles_are_within_the_relative_error_of_the_exact_ones() {
        let n = EXACT_QUANTILE_LIMIT * 2 + 17;
        let v = values(n, 2);
        let mut q = Quantiles::default();
        v.iter().for_each(|&x| q.add(x));
        assert!(!q.is_exact());
        let s = sorted(&v);
        // The stated bound, plus rounding of the logarithm and the power.
        let bound = SKETCH_RELATIVE_ERROR * (1.0 + 1e-9);
        for p in [0.0, 0.01, 0.05, 0.3, 0.5, 0.77, 0.95, 0.99, 1.0] {
            let rank = (p * (n - 1) as f64).floor() as usize;
            let (got, want) = (q.quantile(p), s[rank]);
            assert!(
                (got - want).abs() <= bound * want.abs(),
                "q{p}: {got} against {want}"
            );
        }
        let want = 0.5 * (s[(n - 1) / 2] + s[n / 2]);
        assert!((q.median() - want).abs() <= bound * want.abs());
        assert_eq!((q.min(), q.max()), (s[0], s[n - 1]));
    }

    /// Shards fold to the state of one machine, whatever the grouping, across the switch from
    /// exact values to a sketch (and through JSON, as a shard's tallies are stored).
    #[test]
    fn merged_parts_equal_the_whole_in_every_form() {
        for n in [10, EXACT_QUANTILE_LIMIT, EXACT_QUANTILE_LIMIT + 1, 200_000] {
            let v = values(n, 3);
            let mut whole = Quantiles::default();
            v.iter().for_each(|&x| whole.add(x));
            for cuts in [vec![n / 2], vec![1, n / 3, n - 1]] {
                let mut merged = Quantiles::default();
                let mut start = 0;
                for end in cuts.into_iter().chain([n]) {
                    let mut part = Quantiles::default();
                    v[start..end].iter().for_each(|&x| part.add(x));
                    let json = serde_json::to_string(&part).unwrap();
                    merged.merge(&serde_json::from_str(&json).unwrap());
                    start = end;
                }
                assert_eq!(merged.count(), whole.count());
                assert_eq!(merged.is_exact(), whole.is_exact(), "{n}");
                if whole.is_exact() {
                    assert_eq!(sorted(&merged.values), sorted(&whole.values));
                } else {
                    assert_eq!(merged.sketch, whole.sketch, "{n}");
                }
                assert_eq!(merged.median().to_bits(), whole.median().to_bits());
                assert_eq!((merged.min(), merged.max()), (whole.min(), whole.max()));
            }
        }
    }

    /// Every value lies in its bucket (counted independently from the bucket edges), the
    /// counts add to the values, and the histogram is the same exact or sketched.
    #[test]
    fn every_value_lies_in_its_histogram_bucket() {
        let v = values(5000, 4);
        let mut q = Quantiles::default();
        v.iter().for_each(|&x| q.add(x));
        let h = q.histogram();
        assert_eq!(h.iter().map(|b| b.2).sum::<u64>(), v.len() as u64);
        for &(lower, upper, count) in &h {
            let inside = |x: f64| {
                if lower == 0.0 && upper == 0.0 {
                    x == 0.0
                } else if upper <= 0.0 {
                    // Negative buckets are closed at the bottom.
                    lower * (1.0 + 1e-12) <= x && x < upper * (1.0 - 1e-12)
                } else {
                    lower * (1.0 + 1e-12) < x && x <= upper * (1.0 + 1e-12)
                }
            };
            let n = v.iter().filter(|&&x| inside(x)).count() as u64;
            assert_eq!(n, count, "[{lower}, {upper}]");
            assert!(
                lower <= upper
                    && (upper - lower)
                        <= 2.1 * SKETCH_RELATIVE_ERROR * upper.abs().max(lower.abs())
            );
        }
        let mut sketched = Quantiles::default();
        values(EXACT_QUANTILE_LIMIT + 10, 5)
            .iter()
            .for_each(|&x| sketched.add(x));
        let mut exact = Quantiles::default();
        values(EXACT_QUANTILE_LIMIT + 10, 5)[..EXACT_QUANTILE_LIMIT]
            .iter()
            .for_each(|&x| exact.add(x));
        assert!(!sketched.is_exact() && exact.is_exact());
        let total = |h: &[(f64, f64, u64)]| h.iter().map(|b| b.2).sum::<u64>();
        assert_eq!(
            total(&sketched.histogram()),
            (EXACT_QUANTILE_LIMIT + 10) as u64
        );
        assert_eq!(total(&exact.histogram()), EXACT_QUANTILE_LIMIT as u64);
    }

    #[test]
    fn an_empty_quantity_has_no_statistics() {
        let q = Quantiles::default();
        assert!(q.median().is_nan() && q.quantile(0.95).is_nan() && q.min().is_nan());
        let mut merged = Quantiles::default();
        merged.merge(&q);
        assert_eq!(merged, q);
    }
}
