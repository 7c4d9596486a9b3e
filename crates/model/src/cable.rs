//! The cables' physical properties: mass per length, axial stiffness, diameter, and the
//! pose-dependent lower tension limits they imply (a sag bound, a lowest transverse
//! eigenfrequency). A robot without them has the ideal cable (massless, rigid, straight) and
//! nothing of this module is computed.
//!
//! # Units
//! Density is in the robot's mass unit (that of `mass`) per length unit, so that its weight
//! per length is `density · |gravity|` in the robot's force unit, as the platform's weight is
//! `mass · |gravity|`. The axial stiffness EA is in the robot's force unit (kgf for the
//! paper's robot). The eigenfrequency bound needs the physical acceleration of gravity
//! (`gravity_acceleration`, length/s², default 9.80665) to turn mass × length / s² into the
//! robot's force unit, as the platform's inertia does.

use crate::ModelError;

/// Pose-dependent lower tension limits: at each pose each cable's lower limit is raised to
/// the smallest tension meeting every bound given.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TensionFloor {
    /// The largest sag (length) a cable may have: the lowest tension whose elastic catenary
    /// sags at most this much ([`crate::catenary::tension_for_sag`]).
    pub max_sag: Option<f64>,
    /// The lowest first transverse eigenfrequency (Hz) of each cable, as a taut string:
    /// `T ≥ 4 f² l² ρ` (WireX's `ForceLimits.cpp` states it for the horizontal force).
    pub min_frequency: Option<f64>,
}

impl TensionFloor {
    /// Whether any bound is given.
    pub fn is_set(&self) -> bool {
        self.max_sag.is_some() || self.min_frequency.is_some()
    }
}

/// The least stiffness a pose of the stiffness workspace has at the chosen method's tensions:
/// the smallest eigenvalues of the symmetric parts of K(f)'s translational and rotational
/// blocks ([`crate::CablePhysics::outputs`]) at or above these (each bound optional).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StiffnessBound {
    /// Least translational stiffness (force / length).
    pub translation: Option<f64>,
    /// Least rotational stiffness (force × length / rad, moments about P).
    pub rotation: Option<f64>,
}

impl StiffnessBound {
    /// Whether stiffnesses `translation` and `rotation` meet every bound given.
    pub fn holds(&self, translation: f64, rotation: f64) -> bool {
        self.translation.is_none_or(|b| translation >= b)
            && self.rotation.is_none_or(|b| rotation >= b)
    }
}

/// The cables' properties, one entry per cable.
#[derive(Debug, Clone, PartialEq)]
pub struct CableProperties {
    /// Mass per unstretched length (robot mass unit / length, ≥ 0).
    pub density: Vec<f64>,
    /// Axial stiffness EA (robot force unit, > 0).
    pub axial_stiffness: Vec<f64>,
    /// Diameter (length, > 0), when given.
    pub diameter: Option<Vec<f64>>,
    /// The physical acceleration of gravity, length/s² (for the eigenfrequency bound).
    pub gravity_acceleration: f64,
    /// The sag the report measures each method's admissible poses against (length, > 0).
    pub sag_bound: Option<f64>,
    /// Pose-dependent lower tension limits.
    pub tension_floor: TensionFloor,
    /// The stiffness workspace's bound, when the report measures one.
    pub stiffness_bound: Option<StiffnessBound>,
}

impl CableProperties {
    /// The sag bound the report uses: `sag_bound`, else the floor's `max_sag`.
    pub fn reported_sag_bound(&self) -> Option<f64> {
        self.sag_bound.or(self.tension_floor.max_sag)
    }

    /// Checks `n` entries per list, finite values of magnitude at most `max_magnitude`,
    /// density ≥ 0, stiffness, diameter and every bound > 0.
    pub(crate) fn validate(&self, n: usize, max_magnitude: f64) -> Result<(), ModelError> {
        let lists = [
            ("cables.density", Some(&self.density)),
            ("cables.axial_stiffness", Some(&self.axial_stiffness)),
            ("cables.diameter", self.diameter.as_ref()),
        ];
        for (what, list) in lists {
            let Some(list) = list else { continue };
            if list.len() != n {
                return Err(ModelError::LengthMismatch {
                    what,
                    got: list.len(),
                    expected: n,
                });
            }
            for (i, &v) in list.iter().enumerate() {
                let bad = |reason: &str| {
                    Err(ModelError::BadCable {
                        what: format!("{what} of cable {}", i + 1),
                        reason: format!("{v} {reason}"),
                    })
                };
                if !v.is_finite() || v.abs() > max_magnitude {
                    return bad("is not a finite number of magnitude at most 1e9");
                }
                if what == "cables.density" {
                    if v < 0.0 {
                        return bad("is negative: a mass per length is >= 0");
                    }
                } else if !(v > 0.0) {
                    return bad("must be > 0");
                }
            }
        }
        let bounds = [
            (
                "cables.gravity_acceleration",
                Some(self.gravity_acceleration),
            ),
            ("cables.sag_bound", self.sag_bound),
            (
                "cables.stiffness_bound.translation",
                self.stiffness_bound.and_then(|b| b.translation),
            ),
            (
                "cables.stiffness_bound.rotation",
                self.stiffness_bound.and_then(|b| b.rotation),
            ),
            (
                "cables.tension_min_from.max_sag",
                self.tension_floor.max_sag,
            ),
            (
                "cables.tension_min_from.min_frequency",
                self.tension_floor.min_frequency,
            ),
        ];
        for (what, value) in bounds {
            let Some(v) = value else { continue };
            if !(v.is_finite() && v > 0.0 && v <= max_magnitude) {
                return Err(ModelError::BadCable {
                    what: what.into(),
                    reason: format!("{v} must be a positive finite number"),
                });
            }
        }
        if self
            .stiffness_bound
            .is_some_and(|b| b.translation.is_none() && b.rotation.is_none())
        {
            return Err(ModelError::BadCable {
                what: "cables.stiffness_bound".into(),
                reason: "gives neither `translation` nor `rotation`".into(),
            });
        }
        Ok(())
    }
}
