//! Grid conventions along one axis.
//!
//! A colon, centered or open axis's values are computed in decimal: `min + i·step` with `min`
//! and `step` as the decimals the user wrote (the shortest decimals that read back as the
//! doubles given), then rounded once to the nearest double. So a coordinate is the double
//! nearest `0.075` or `-0.375`, never `0.07500000000000001` (the float sum's rounding), and
//! equality filters on result files work in every reader. (Counts are unchanged: only values.)

use serde::{Deserialize, Serialize};

/// How a `[min, max]` range with a step becomes sample points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// MATLAB's `min:step:max`: min, min + step, … up to max (inclusive when it lands on it).
    Colon,
    /// As many points as `colon`, shifted so the grid sits symmetrically inside [min, max].
    Centered,
    /// Strictly inside the open box (min, max): min + step, … < max.
    Open,
    /// `count` points from min to max inclusive (uses `count`, not `step`).
    Linspace,
}

impl Convention {
    /// YAML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Convention::Colon => "colon",
            Convention::Centered => "centered",
            Convention::Open => "open",
            Convention::Linspace => "linspace",
        }
    }
}

/// Relative slack so that min + k·step lands on max despite rounding.
const SLACK: f64 = 1e-9;

/// The number of points [`axis_values`] gives (for `open`, an upper bound by at most one),
/// computed without building them; `None` when it does not fit in a `u64` (a step tiny against
/// the range, or an infinite range).
pub(crate) fn axis_count(
    min: f64,
    max: f64,
    step: f64,
    count: usize,
    convention: Convention,
) -> Option<u64> {
    // Below 2^63 a float converts to u64 exactly enough; above it the count is unusable anyway.
    let whole = |q: f64| (q.is_finite() && q < 9.2e18).then(|| q.max(0.0) as u64);
    match convention {
        Convention::Linspace => Some(count as u64),
        Convention::Colon | Convention::Centered => {
            if max < min {
                return Some(0);
            }
            whole(((max - min) / step + SLACK).floor())?.checked_add(1)
        }
        Convention::Open => whole(((max - min) / step - SLACK).ceil()),
    }
}

/// Sample points of one axis. `step` must be > 0 except for `linspace`, which uses `count`.
pub fn axis_values(
    min: f64,
    max: f64,
    step: f64,
    count: usize,
    convention: Convention,
) -> Vec<f64> {
    match convention {
        Convention::Linspace => match count {
            0 => vec![],
            1 => vec![min],
            _ => (0..count)
                .map(|i| min + (max - min) * i as f64 / (count - 1) as f64)
                .collect(),
        },
        Convention::Colon | Convention::Centered => {
            if max < min {
                return vec![];
            }
            let k = ((max - min) / step + SLACK).floor() as usize + 1;
            let centered = convention == Convention::Centered;
            let offset = if centered {
                0.5 * (max - min - (k - 1) as f64 * step)
            } else {
                0.0
            };
            // The decimal first value (the offset is half a decimal: one more digit) and step.
            let exact = (|| {
                let (lo, st) = (Decimal::of(min)?, Decimal::of(step)?);
                if !centered {
                    return Some((lo, st));
                }
                let span = Decimal::of(max)?.sub(lo)?.sub(st.times((k - 1) as i128)?)?;
                let half = Decimal {
                    mantissa: span.mantissa.checked_mul(5)?,
                    exponent: span.exponent - 1,
                };
                Some((lo.add(half)?, st))
            })();
            (0..k)
                .map(|i| {
                    exact
                        .and_then(|(first, st)| first.add(st.times(i as i128)?))
                        .map_or(min + offset + i as f64 * step, Decimal::nearest)
                })
                .collect()
        }
        Convention::Open => {
            let exact = Decimal::of(min).zip(Decimal::of(step));
            let mut out = Vec::new();
            let mut i = 1usize;
            loop {
                let v = min + i as f64 * step;
                if v >= max - SLACK * step {
                    break;
                }
                let decimal = exact.and_then(|(lo, st)| lo.add(st.times(i as i128)?));
                out.push(decimal.map_or(v, Decimal::nearest));
                i += 1;
            }
            out
        }
    }
}

/// A decimal `mantissa × 10^exponent`, exact (checked: `None` on overflow, where an axis falls
/// back to floating-point sums).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Decimal {
    mantissa: i128,
    exponent: i32,
}

impl Decimal {
    /// The shortest decimal that reads back as `v` (what `{v:e}` prints); `None` if not finite.
    fn of(v: f64) -> Option<Decimal> {
        if !v.is_finite() {
            return None;
        }
        let text = format!("{v:e}");
        let (digits, exponent) = text.split_once('e')?;
        let exponent: i32 = exponent.parse().ok()?;
        let (whole, fraction) = digits.split_once('.').unwrap_or((digits, ""));
        let mantissa: i128 = format!("{whole}{fraction}").parse().ok()?;
        Some(Decimal {
            mantissa,
            exponent: exponent - fraction.len() as i32,
        })
    }

    /// `self` with the mantissa scaled to `exponent` (≤ its own).
    fn at(self, exponent: i32) -> Option<i128> {
        let shift = u32::try_from(self.exponent - exponent).ok()?;
        self.mantissa.checked_mul(10i128.checked_pow(shift)?)
    }

    fn add(self, other: Decimal) -> Option<Decimal> {
        let exponent = self.exponent.min(other.exponent);
        Some(Decimal {
            mantissa: self.at(exponent)?.checked_add(other.at(exponent)?)?,
            exponent,
        })
    }

    fn sub(self, other: Decimal) -> Option<Decimal> {
        self.add(Decimal {
            mantissa: other.mantissa.checked_neg()?,
            exponent: other.exponent,
        })
    }

    fn times(self, k: i128) -> Option<Decimal> {
        Some(Decimal {
            mantissa: self.mantissa.checked_mul(k)?,
            exponent: self.exponent,
        })
    }

    /// The double nearest this decimal (Rust's parser rounds correctly).
    fn nearest(self) -> f64 {
        format!("{}e{}", self.mantissa, self.exponent)
            .parse()
            .unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_grid_has_123_by_49_by_34_points() {
        let x = axis_values(-4.6, 4.6, 0.075, 0, Convention::Colon);
        let y = axis_values(-1.8, 1.8, 0.075, 0, Convention::Colon);
        let z = axis_values(0.0, 2.5, 0.075, 0, Convention::Colon);
        assert_eq!((x.len(), y.len(), z.len()), (123, 49, 34));
        assert_eq!(x.len() * y.len() * z.len(), 204_918);
        assert!((x[122] - 4.55).abs() < 1e-12 && (y[48] - 1.8).abs() < 1e-12);
    }

    #[test]
    fn counts_match_the_values_and_never_overflow() {
        for (lo, hi, step, conv) in [
            (-4.6, 4.6, 0.075, Convention::Colon),
            (0.0, 1.0, 0.3, Convention::Centered),
            (0.0, 1.0, 0.25, Convention::Open),
            (1.0, 0.0, 0.1, Convention::Colon),
        ] {
            let n = axis_values(lo, hi, step, 0, conv).len() as u64;
            let c = axis_count(lo, hi, step, 0, conv).unwrap();
            assert!(
                c == n || (conv == Convention::Open && c == n + 1),
                "{c} vs {n}"
            );
        }
        assert_eq!(axis_count(0.0, 1.0, 0.0, 7, Convention::Linspace), Some(7));
        // Steps too small for the range, and infinite ranges, have no representable count.
        assert_eq!(axis_count(-4.6, 4.6, 1e-300, 0, Convention::Colon), None);
        assert_eq!(axis_count(-1e308, 1e308, 1.0, 0, Convention::Colon), None);
        assert_eq!(axis_count(-1e308, 1e308, 1.0, 0, Convention::Open), None);
        // A billion points are counted without being built.
        assert!(axis_count(0.0, 1.0, 1e-9, 0, Convention::Colon).is_some_and(|n| n >= 999_999_999));
    }

    /// Each value is the double nearest the decimal `min + i·step`, checked against the
    /// decimal computed independently in integer units of the step's last digit and printed.
    #[test]
    fn values_are_the_doubles_nearest_the_decimals_written() {
        let z = axis_values(0.0, 2.5, 0.075, 0, Convention::Colon);
        assert_eq!(z[1], 0.075);
        assert_eq!(z[5], 0.375);
        let y = axis_values(-1.8, 1.8, 0.075, 0, Convention::Colon);
        assert_eq!(y[19], -0.375);
        // In thousandths: min = -1800, step = 75, so y_i = (-1800 + 75 i) / 1000 exactly.
        for (i, v) in y.iter().enumerate() {
            let thousandths = -1800 + 75 * i as i64;
            let text = format!("{}.{:03}", thousandths / 1000, (thousandths % 1000).abs());
            let text = if thousandths < 0 && thousandths > -1000 {
                format!("-{text}")
            } else {
                text
            };
            assert_eq!(*v, text.parse::<f64>().unwrap(), "y[{i}] vs {text}");
        }
        // The float sums this replaces did carry noise on these axes.
        assert!((0..49).any(|i| -1.8 + i as f64 * 0.075 != y[i]));
        // Centered: the half offset in decimal (0.05 exactly here), and open.
        let c = axis_values(0.0, 1.0, 0.3, 0, Convention::Centered);
        assert_eq!(c, vec![0.05, 0.35, 0.65, 0.95]);
        let o = axis_values(-0.3, 0.3, 0.1, 0, Convention::Open);
        assert_eq!(o, vec![-0.2, -0.1, 0.0, 0.1, 0.2]);
        // Decimals too wide for the mantissa (1e-300 and 0.25 in one unit) fall back to the
        // float sums.
        let wide = axis_values(1e-300, 1.0, 0.25, 0, Convention::Colon);
        assert_eq!(wide, vec![1e-300, 0.25, 0.5, 0.75, 1.0]);
    }

    #[test]
    fn conventions() {
        assert_eq!(
            axis_values(0.0, 1.0, 0.25, 0, Convention::Open),
            vec![0.25, 0.5, 0.75]
        );
        let c = axis_values(0.0, 1.0, 0.3, 0, Convention::Centered);
        assert_eq!(c.len(), 4);
        assert!((c[0] - 0.05).abs() < 1e-12 && (c[3] - 0.95).abs() < 1e-12);
        assert_eq!(
            axis_values(0.0, 1.0, 0.0, 3, Convention::Linspace),
            vec![0.0, 0.5, 1.0]
        );
        assert!(axis_values(1.0, 0.0, 0.1, 0, Convention::Colon).is_empty());
    }
}
