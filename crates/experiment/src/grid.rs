//! Grid conventions along one axis.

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
pub fn axis_count(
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
            let offset = if convention == Convention::Centered {
                0.5 * (max - min - (k - 1) as f64 * step)
            } else {
                0.0
            };
            (0..k).map(|i| min + offset + i as f64 * step).collect()
        }
        Convention::Open => {
            let mut out = Vec::new();
            let mut i = 1usize;
            loop {
                let v = min + i as f64 * step;
                if v >= max - SLACK * step {
                    break;
                }
                out.push(v);
                i += 1;
            }
            out
        }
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
