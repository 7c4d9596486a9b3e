//! An exact floating-point sum whose value does not depend on the order of the terms, so that
//! the mean μ of a run split into shards equals the one-machine value to the bit.
//!
//! Shewchuk's algorithm (J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast
//! robust geometric predicates", Discrete Comput. Geom. 18, 1997; the method of Python's
//! `math.fsum`): the running sum is kept exactly as a list of non-overlapping partials of
//! increasing magnitude, each addition being error-free (two-sum). The value is the exact sum
//! correctly rounded to the nearest double (ties to even), hence identical for any order and
//! any grouping of the same terms, and two sums merge exactly by adding one's partials into the
//! other. Valid while no partial overflows (terms and sums far below 1e308; the experiment
//! refuses physical values beyond 1e9).

use serde::{Deserialize, Serialize};

/// The exact sum of the finite values added.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub(crate) struct ExactSum {
    /// Non-overlapping, increasing in magnitude, none zero.
    partials: Vec<f64>,
}

impl ExactSum {
    /// Adds `x` exactly.
    pub(crate) fn add(&mut self, mut x: f64) {
        let mut kept = 0;
        for k in 0..self.partials.len() {
            let mut y = self.partials[k];
            if x.abs() < y.abs() {
                std::mem::swap(&mut x, &mut y);
            }
            let hi = x + y;
            let lo = y - (hi - x);
            if lo != 0.0 {
                self.partials[kept] = lo;
                kept += 1;
            }
            x = hi;
        }
        self.partials.truncate(kept);
        if x != 0.0 {
            self.partials.push(x);
        }
    }

    /// Adds every term of `other` (exactly: its partials represent its sum exactly).
    pub(crate) fn merge(&mut self, other: &ExactSum) {
        for &p in &other.partials {
            self.add(p);
        }
    }

    /// The exact sum rounded to the nearest double, ties to even.
    pub(crate) fn value(&self) -> f64 {
        let p = &self.partials;
        let Some(mut n) = p.len().checked_sub(1) else {
            return 0.0;
        };
        let mut hi = p[n];
        let mut lo = 0.0;
        // From the largest partial down, until the sum stops being exact.
        while n > 0 {
            let x = hi;
            n -= 1;
            let y = p[n];
            hi = x + y;
            let rounded = hi - x;
            lo = y - rounded;
            if lo != 0.0 {
                break;
            }
        }
        // A half-way case: the rest of the partials decide the rounding direction.
        if n > 0 && ((lo < 0.0 && p[n - 1] < 0.0) || (lo > 0.0 && p[n - 1] > 0.0)) {
            let y = lo * 2.0;
            let x = hi + y;
            if y == x - hi {
                hi = x;
            }
        }
        hi
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::ExactSum;

    /// A deterministic generator (splitmix64), for the crate's tests.
    pub(crate) fn next(state: &mut u64) -> u64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    #[test]
    fn the_sum_is_exact_against_integer_arithmetic() {
        // Multiples of 2^-40 below 2^20 in magnitude: their exact sum is an i128 count of
        // 2^-40 units, computed independently of any floating-point addition.
        let mut state = 7u64;
        for trial in 0..200 {
            let mut sum = ExactSum::default();
            let mut exact: i128 = 0;
            for _ in 0..(1 + trial * 5) {
                // At most 53 significant bits: each term is exactly a double.
                let magnitude = (next(&mut state) >> 11) as i64 >> (next(&mut state) % 40);
                let units = if next(&mut state).is_multiple_of(3) {
                    -magnitude
                } else {
                    magnitude
                };
                exact += units as i128;
                sum.add(units as f64 * (-40f64).exp2());
            }
            // The exact sum, correctly rounded: i128 → f64 rounds to nearest, ties to even,
            // and the scaling by 2^-40 is exact.
            let expected = exact as f64 * (-40f64).exp2();
            assert_eq!(sum.value().to_bits(), expected.to_bits(), "trial {trial}");
        }
    }

    #[test]
    fn order_and_grouping_do_not_change_the_value() {
        let mut state = 11u64;
        let values: Vec<f64> = (0..5000)
            .map(|_| {
                let u = next(&mut state) as f64 / u64::MAX as f64;
                // μ-like magnitudes with a few tiny and negative terms.
                match next(&mut state) % 10 {
                    0 => -u * 1e-12,
                    1 => u * 1e6,
                    _ => 50.0 + 100.0 * u,
                }
            })
            .collect();
        let mut forward = ExactSum::default();
        values.iter().for_each(|&v| forward.add(v));
        let mut backward = ExactSum::default();
        values.iter().rev().for_each(|&v| backward.add(v));
        // Three unequal groups merged, as shards are.
        let mut merged = ExactSum::default();
        for part in [&values[..1234], &values[1234..1235], &values[1235..]] {
            let mut s = ExactSum::default();
            part.iter().for_each(|&v| s.add(v));
            merged.merge(&s);
        }
        assert_eq!(forward.value().to_bits(), backward.value().to_bits());
        assert_eq!(forward.value().to_bits(), merged.value().to_bits());
        // A naive sum of the same terms in another order differs in general: the property is
        // not vacuous for these data.
        let naive_forward: f64 = values.iter().sum();
        let naive_backward: f64 = values.iter().rev().sum();
        assert_ne!(naive_forward.to_bits(), naive_backward.to_bits());
        assert_eq!(ExactSum::default().value(), 0.0);
    }

    #[test]
    fn half_way_cases_round_to_even() {
        // 1 + 2^-53 is half-way between 1 and its successor: ties to even gives 1; one more
        // tiny term tips it up.
        let mut s = ExactSum::default();
        s.add(1.0);
        s.add(2f64.powi(-53));
        assert_eq!(s.value(), 1.0);
        s.add(2f64.powi(-80));
        assert_eq!(s.value(), 1.0 + f64::EPSILON);
    }
}
