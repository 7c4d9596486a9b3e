//! Solver settings: every tolerance and iteration limit of the numerical paths in one value,
//! with defaults, set per experiment (`settings:` in the experiment file) and recorded in the
//! run's manifest.
//!
//! The type describes its own fields ([`Settings::FIELDS`]), so the experiment parser, the
//! manifest and the documentation read and write them by name without listing them again.

use thiserror::Error;

/// Whether a setting is a real number or a count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SettingKind {
    /// A finite number > 0.
    Positive,
    /// An integer ≥ 1.
    Count,
}

/// Name, meaning and type of one field of [`Settings`].
#[derive(Debug, Clone, Copy)]
pub struct SettingInfo {
    /// Name in the experiment file and the manifest.
    pub name: &'static str,
    /// What it controls.
    pub summary: &'static str,
    /// Its type.
    pub kind: SettingKind,
}

/// A setting that does not exist or a value outside its domain.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SettingsError {
    /// No setting by that name.
    #[error("unknown setting `{name}`; valid settings: {valid}")]
    Unknown {
        /// What was given.
        name: String,
        /// Comma-separated valid names.
        valid: String,
    },
    /// A value outside the setting's domain.
    #[error("setting `{name}` must be {expected}, got {value}")]
    BadValue {
        /// The setting.
        name: &'static str,
        /// What it must be.
        expected: &'static str,
        /// What was given.
        value: f64,
    },
}

macro_rules! settings {
    ($( $(#[doc = $doc:literal])+ $field:ident : $ty:ty = $default:expr, $kind:ident; )*) => {
        /// Tolerances and iteration limits of the solvers. Every [`crate::Problem`] carries
        /// one; the methods read it from there.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Settings {
            $( $(#[doc = $doc])+ pub $field: $ty, )*
        }

        impl Default for Settings {
            fn default() -> Self {
                Settings { $( $field: $default, )* }
            }
        }

        impl Settings {
            /// Every field, in declaration order.
            pub const FIELDS: &'static [SettingInfo] = &[
                $( SettingInfo {
                    name: stringify!($field),
                    summary: concat!($($doc),+),
                    kind: SettingKind::$kind,
                }, )*
            ];

            /// The value of setting `name` as a number.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $( stringify!($field) => Some(self.$field as f64), )*
                    _ => None,
                }
            }

            /// Sets `name` to `value`, checking its domain (finite and > 0 for numbers, an
            /// integer from 1 to 10⁹ for counts).
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), SettingsError> {
                let Some(info) = Self::info(name) else {
                    return Err(SettingsError::Unknown {
                        name: name.to_string(),
                        valid: Self::FIELDS
                            .iter()
                            .map(|f| f.name)
                            .collect::<Vec<_>>()
                            .join(", "),
                    });
                };
                check(info, value)?;
                match name {
                    $( stringify!($field) => self.$field = value as $ty, )*
                    _ => unreachable!("`info` found the field"),
                }
                Ok(())
            }
        }
    };
}

settings! {
    /// Relative threshold on the diagonal of R (QR of Wᵀ) below which W is rank-deficient.
    rank_tolerance: f64 = 1e-10, Positive;
    /// Newton stops when the squared Newton decrement falls below this fraction of the
    /// objective.
    newton_decrement_tolerance: f64 = 1e-24, Positive;
    /// Below this squared decrement (relative to the objective), Newton takes full steps
    /// without a line search.
    newton_quadratic_region: f64 = 1e-8, Positive;
    /// Newton iteration limit (p = 1000 from a good start needs a few dozen).
    newton_max_iterations: u32 = 400, Count;
    /// Norm orders above this start Newton from the ∞-norm minimizer instead of the 2-norm
    /// one (far from it |u|^p underflows and Newton crawls).
    newton_large_p: f64 = 20.0, Positive;
    /// Simplex pivot entries below this (after scaling b to unit size) are treated as zero.
    simplex_pivot_tolerance: f64 = 1e-11, Positive;
    /// Feasibility slack the simplex accepts on `A x ≤ b`, relative to max |b|.
    simplex_feasibility_tolerance: f64 = 1e-9, Positive;
    /// Cadzow's algorithm takes a projected descent direction shorter than this (relative to
    /// the gradient) as zero: the current face is flat.
    cadzow_zero_tolerance: f64 = 1e-13, Positive;
    /// Violations within this relative amount of the largest count as tied (the closed forms
    /// fix the lowest-index cable of a tie).
    tie_tolerance: f64 = 1e-9, Positive;
    /// Clarabel's iteration limit.
    clarabel_max_iterations: u32 = 200, Count;
    /// Clarabel's absolute and relative gap and feasibility tolerances (tighter than its 1e-8
    /// defaults: p-norm optima are flat, and tensions are only as accurate as the square root
    /// of the gap would suggest).
    clarabel_tolerance: f64 = 1e-11, Positive;
}

/// Largest count a setting accepts: far above any useful iteration limit, and exact in f64.
const MAX_COUNT: f64 = 1e9;

fn check(info: &SettingInfo, value: f64) -> Result<(), SettingsError> {
    let (ok, expected) = match info.kind {
        SettingKind::Positive => (value.is_finite() && value > 0.0, "a finite number > 0"),
        SettingKind::Count => (
            value.fract() == 0.0 && (1.0..=MAX_COUNT).contains(&value),
            "an integer from 1 to 1000000000",
        ),
    };
    if ok {
        Ok(())
    } else {
        Err(SettingsError::BadValue {
            name: info.name,
            expected,
            value,
        })
    }
}

impl Settings {
    /// The description of setting `name`.
    pub fn info(name: &str) -> Option<&'static SettingInfo> {
        Self::FIELDS.iter().find(|f| f.name == name)
    }

    /// The settings that differ from the defaults, by name (what an experiment file changed).
    pub fn changed(&self) -> Vec<(&'static str, f64)> {
        let default = Settings::default();
        Self::FIELDS
            .iter()
            .filter_map(|f| {
                let v = self.get(f.name)?;
                (Some(v) != default.get(f.name)).then_some((f.name, v))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_reads_back_what_was_set_and_the_defaults_are_in_domain() {
        let default = Settings::default();
        assert_eq!(Settings::FIELDS.len(), 11);
        for info in Settings::FIELDS {
            let v = default.get(info.name).unwrap();
            check(info, v).unwrap();
            let mut s = default;
            s.set(info.name, 7.0).unwrap();
            assert_eq!(s.get(info.name), Some(7.0), "{}", info.name);
            assert_eq!(s.changed(), vec![(info.name, 7.0)]);
        }
    }

    #[test]
    fn bad_names_and_values_are_refused() {
        let mut s = Settings::default();
        let e = s.set("rank_tol", 1.0).unwrap_err().to_string();
        assert!(e.contains("unknown setting `rank_tol`") && e.contains("rank_tolerance"));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(s.set("rank_tolerance", bad).is_err(), "{bad}");
        }
        for bad in [0.0, 2.5, 1e10, f64::NAN] {
            assert!(s.set("newton_max_iterations", bad).is_err(), "{bad}");
        }
        assert_eq!(s, Settings::default());
    }
}
