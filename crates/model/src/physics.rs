//! The cables as they are, at one pose: the platform's stiffness and each cable's sag at the
//! tensions a method computed, and the lower tension limits the cables' sag and vibration
//! impose. Computed only for a robot with [`crate::CableProperties`]; the geometry of the pose
//! is built once ([`CablePhysics::at`]) and every method's tensions are evaluated on it.
//!
//! - **Stiffness**: K(f) of [`crate::stiffness`], reported as the smallest eigenvalue of the
//!   symmetric part of its translational block (force per length) and of its rotational block
//!   (moment per radian), each by the closed form for symmetric 3 × 3 matrices (Smith,
//!   "Eigenvalues of a symmetric 3 × 3 matrix", *Commun. ACM* 4, 1961).
//! - **Sag**: each cable's elastic catenary ([`crate::catenary`]) with the computed tension at
//!   the platform; reported as the largest sag over the cables, the number of cables with no
//!   taut catenary (slack), and the straight-cable model's error: the wrench
//!   `Σ [f_i (u_i − e_i); b_i × f_i (u_i − e_i)]` by which the catenaries' end forces `f_i u_i`
//!   differ from the straight model's `f_i e_i`, as its force and moment norms.
//! - **Tension floor**: per cable, the lowest tension meeting the sag bound and the
//!   eigenfrequency bound `T ≥ 4 f_e² l² ρ` (a taut string's first mode, with `l` the chord).

use crate::catenary::{self, Span};
use crate::stiffness::{smallest_symmetric_eigenvalue, symmetric_diagonal_blocks};
use crate::{CableProperties, ModelError, Pose, Robot};
use nalgebra::Vector3;

/// One cable at the pose.
#[derive(Debug, Clone)]
struct CableAtPose {
    /// Unit chord from the attachment point to the exit point.
    chord: Vector3<f64>,
    /// Chord length.
    length: f64,
    /// The axial spring constant EA / l.
    spring: f64,
    /// The attachment point relative to P, world frame.
    arm: Vector3<f64>,
    /// Horizontal unit vector toward the exit point (zero for a vertical chord).
    across: Vector3<f64>,
    /// The catenary's span and material.
    span: Span,
}

/// The cable geometry of one pose, for the physics outputs of any tensions.
#[derive(Debug, Clone)]
pub struct CablePhysics {
    cables: Vec<CableAtPose>,
    up: Vector3<f64>,
}

/// The physics outputs at one set of tensions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsOutputs {
    /// Smallest eigenvalue of the translational block's symmetric part (force / length).
    pub stiffness_translation: f64,
    /// Smallest eigenvalue of the rotational block's symmetric part (force × length / rad).
    pub stiffness_rotation: f64,
    /// The largest sag over the cables (length); `None` when a cable is slack.
    pub max_sag: Option<f64>,
    /// Cables with no taut catenary at their tension.
    pub slack_cables: u32,
    /// Norm of the force part of the straight model's error wrench; `None` when a cable is slack.
    pub sag_force_error: Option<f64>,
    /// Norm of its moment part (about P).
    pub sag_moment_error: Option<f64>,
}

impl CablePhysics {
    /// The geometry of `pose` for `robot`'s cables; `None` for a robot without cable
    /// properties.
    pub fn at(robot: &Robot, pose: &Pose) -> Result<Option<CablePhysics>, ModelError> {
        let spec = robot.spec();
        let Some(props) = &spec.cables else {
            return Ok(None);
        };
        let g = spec.gravity.norm();
        let up = if g > 0.0 {
            -spec.gravity / g
        } else {
            Vector3::zeros()
        };
        let rotation = pose.orientation.to_rotation_matrix();
        let mut cables = Vec::with_capacity(robot.cable_count());
        for i in 0..robot.cable_count() {
            let arm = rotation * spec.attachments[i];
            let d = spec.anchors[i] - (pose.position + arm);
            let length = d.norm();
            if !(length > 0.0) || !length.is_finite() {
                return Err(ModelError::DegenerateCable { cable: i + 1 });
            }
            let rise = d.dot(&up);
            let level = d - rise * up;
            let horizontal = level.norm();
            let across = if horizontal > 0.0 {
                level / horizontal
            } else {
                Vector3::zeros()
            };
            cables.push(CableAtPose {
                chord: d / length,
                length,
                spring: props.axial_stiffness[i] / length,
                arm,
                across,
                span: Span {
                    horizontal,
                    rise,
                    weight_per_length: props.density[i] * g,
                    axial_stiffness: props.axial_stiffness[i],
                },
            });
        }
        Ok(Some(CablePhysics { cables, up }))
    }

    /// Per cable, the lowest tension `props`' floor allows (0 without a bound; infinite when
    /// no tension up to `tension_max` meets the sag bound).
    pub fn tension_floor(&self, props: &CableProperties, robot: &Robot) -> Vec<f64> {
        let floor = props.tension_floor;
        let g = robot.spec().gravity.norm();
        self.cables
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut t = 0.0_f64;
                if let Some(f) = floor.min_frequency {
                    let newtons_like = 4.0 * f * f * c.length * c.length * props.density[i];
                    t = t.max(newtons_like * g / props.gravity_acceleration);
                }
                if let Some(max_sag) = floor.max_sag {
                    let upper = robot.tension_max()[i];
                    t = t.max(
                        catenary::tension_for_sag(&c.span, max_sag, upper).unwrap_or(f64::INFINITY),
                    );
                }
                t
            })
            .collect()
    }

    /// The smallest eigenvalues of the symmetric parts of K(f)'s translational and rotational
    /// blocks at `tensions` (one per cable).
    pub fn stiffness(&self, tensions: &[f64]) -> (f64, f64) {
        let (pp, tt) = symmetric_diagonal_blocks(
            self.cables
                .iter()
                .zip(tensions)
                .map(|(c, &f)| (c.chord, c.arm, c.length, f, c.spring)),
        );
        (
            smallest_symmetric_eigenvalue(&pp),
            smallest_symmetric_eigenvalue(&tt),
        )
    }

    /// The stiffness and sag outputs at `tensions` (one per cable).
    pub fn outputs(&self, tensions: &[f64]) -> PhysicsOutputs {
        let (stiffness_translation, stiffness_rotation) = self.stiffness(tensions);
        let mut slack = 0u32;
        let mut max_sag = 0.0_f64;
        let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
        for (c, &f) in self.cables.iter().zip(tensions) {
            match catenary::solve(&c.span, f) {
                Ok(cat) => {
                    max_sag = max_sag.max(cat.sag);
                    // (A vertical chord has no `across`, and its end force is along it.)
                    let end = (cat.horizontal_force * c.across + cat.vertical_force * self.up)
                        - f * c.chord;
                    force += end;
                    moment += c.arm.cross(&end);
                }
                Err(_) => slack += 1,
            }
        }
        let taut = slack == 0;
        PhysicsOutputs {
            stiffness_translation,
            stiffness_rotation,
            max_sag: taut.then_some(max_sag),
            slack_cables: slack,
            sag_force_error: taut.then(|| force.norm()),
            sag_moment_error: taut.then(|| moment.norm()),
        }
    }
}
