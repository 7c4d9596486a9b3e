//! The cables as they are, for every method that returns tensions: stiffness and sag at the
//! tensions it chose. Declared here, once, for every distribution method of a run whose robots
//! have cable properties, never by a family; a run without cable properties has none of these
//! columns and computes nothing of them.

use cablebench_model::{CablePhysics, CableProperties, PhysicsOutputs};
use cablebench_tda::OutputInfo;

/// A summary, with where the rows of a run hold the output: on admissible rows of
/// distribution methods, of robots with cable properties; null elsewhere.
macro_rules! on_admissible_rows {
    ($text:literal) => {
        concat!(
            $text,
            "; computed on admissible rows of robots with cable properties, null elsewhere"
        )
    };
}

/// The per-pose cable outputs, in column order.
pub static CABLE_OUTPUTS: [OutputInfo; 11] = [
    OutputInfo {
        name: "stiffness_translation",
        unit: "force/length",
        summary: on_admissible_rows!("smallest eigenvalue of the symmetric part of the stiffness matrix's translational block K_pp at the row's tensions (elastic plus geometric)"),
    },
    OutputInfo {
        name: "stiffness_rotation",
        unit: "force·length/rad",
        summary: on_admissible_rows!("smallest eigenvalue of the symmetric part of the stiffness matrix's rotational block K_θθ at the row's tensions (moments about P)"),
    },
    OutputInfo {
        name: "max_sag",
        unit: "length",
        summary: on_admissible_rows!("largest sag over the cables of the elastic catenary at the row's tensions (distance from the chord); null when a cable is slack"),
    },
    OutputInfo {
        name: "slack_cables",
        unit: "count",
        summary: on_admissible_rows!("cables with no taut catenary at the row's tension (a zero tension, or too low to carry the cable from the platform)"),
    },
    OutputInfo {
        name: "sag_force_error",
        unit: "force",
        summary: on_admissible_rows!("norm of the force by which the catenaries' end forces differ from the straight-cable model's W f; null when a cable is slack"),
    },
    OutputInfo {
        name: "sag_moment_error",
        unit: "force·length",
        summary: on_admissible_rows!("norm of the moment about P of that difference; null when a cable is slack"),
    },
    OutputInfo {
        name: "sag_within_bound",
        unit: "1",
        summary: on_admissible_rows!("1 when every cable sags at most the robot's sag bound (to 0.1 % of it), 0 when one sags more or is slack (its mean is the share of admissible poses within the bound); null without a bound"),
    },
    OutputInfo {
        name: "stiffness_within_bound",
        unit: "1",
        summary: on_admissible_rows!("1 when the row's stiffnesses meet the robot's stiffness bound (the pose is in the method's stiffness workspace), 0 when not (its mean is the share of admissible poses in it); null without a bound"),
    },
    OutputInfo {
        name: "common_stiffness_translation",
        unit: "force/length",
        summary: on_admissible_rows!("stiffness_translation on the poses where every distribution method run on the robot is admissible (the same poses for every method, so their statistics compare methods pose for pose); null elsewhere"),
    },
    OutputInfo {
        name: "common_stiffness_rotation",
        unit: "force·length/rad",
        summary: on_admissible_rows!("stiffness_rotation on those common poses; null elsewhere"),
    },
    OutputInfo {
        name: "on_common_poses",
        unit: "1",
        summary: on_admissible_rows!("1 on those common poses, 0 on the method's other admissible poses (its mean times the admissible poses is the number of common poses)"),
    },
];

/// The positions in [`CABLE_OUTPUTS`] of the translational and rotational stiffness and of
/// their copies on the common poses.
pub(crate) const STIFFNESS: [usize; 2] = [0, 1];
/// See [`STIFFNESS`].
pub(crate) const COMMON_STIFFNESS: [usize; 2] = [8, 9];
/// The position in [`CABLE_OUTPUTS`] of the common-pose indicator.
pub(crate) const ON_COMMON_POSES: usize = 10;

/// The relative margin on the sag bound of `sag_within_bound`.
pub const SAG_BOUND_SLACK: f64 = 1e-3;

/// The values of [`CABLE_OUTPUTS`] at `tensions`, in their order (NaN for null; the common
/// stiffnesses are filled once every method of the pose is solved).
pub(crate) fn cable_values(
    physics: &CablePhysics,
    props: &CableProperties,
    tensions: &[f64],
) -> [f64; 11] {
    let PhysicsOutputs {
        stiffness_translation,
        stiffness_rotation,
        max_sag,
        slack_cables,
        sag_force_error,
        sag_moment_error,
    } = physics.outputs(tensions);
    // To 0.1 % of the bound: a tension on a sag floor within the admissibility tolerance
    // below it sags a hair more than the bound, and counts as within it.
    let within = props.reported_sag_bound().map_or(f64::NAN, |b| {
        f64::from(u8::from(
            max_sag.is_some_and(|s| s <= b * (1.0 + SAG_BOUND_SLACK)),
        ))
    });
    [
        stiffness_translation,
        stiffness_rotation,
        max_sag.unwrap_or(f64::NAN),
        f64::from(slack_cables),
        sag_force_error.unwrap_or(f64::NAN),
        sag_moment_error.unwrap_or(f64::NAN),
        within,
        props.stiffness_bound.map_or(f64::NAN, |b| {
            f64::from(u8::from(b.holds(stiffness_translation, stiffness_rotation)))
        }),
        f64::NAN,
        f64::NAN,
        0.0,
    ]
}
