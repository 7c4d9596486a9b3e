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
