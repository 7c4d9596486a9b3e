//! The robot of Birglen & Gouttefarde (a scaled CoGiRo), Tables 1–2 and Eq. (12).
//!
//! `experiments/robots/cogiro-scaled.yaml` holds the same data for experiment files; a test of
//! the experiment crate checks that the two agree. [`cogiro_steel_cables`] is the cable of
//! `experiments/cable-physics.yaml`, for benchmarks and workloads.

use crate::{CableProperties, Robot, RobotSpec, TensionFloor, STANDARD_GRAVITY};
use nalgebra::{Vector3, Vector6};

/// Anchor points G_1..G_8 (Table 1, metres).
pub const SCALED_COGIRO_ANCHORS: [[f64; 3]; 8] = [
    [-4.20, -1.80, 3.00],
    [-4.60, -1.35, 3.00],
    [-4.60, 1.35, 3.00],
    [-4.20, 1.80, 3.00],
    [4.20, 1.80, 3.00],
    [4.60, 1.35, 3.00],
    [4.60, -1.35, 3.00],
    [4.20, -1.80, 3.00],
];

/// Platform attachment points M_1..M_8 (Table 2, metres, platform frame).
pub const SCALED_COGIRO_ATTACHMENTS: [[f64; 3]; 8] = [
    [0.25, -0.25, 0.00],
    [-0.25, 0.17, 0.50],
    [-0.25, -0.13, 0.00],
    [0.25, 0.17, 0.50],
    [-0.25, 0.25, 0.00],
    [0.25, -0.17, 0.50],
    [0.25, 0.13, 0.00],
    [-0.25, -0.17, 0.50],
];

/// The paper's robot: 40 kg at P, tensions in [0, 200] kg, forces in kilogram-force.
pub fn scaled_cogiro() -> Robot {
    let v = |p: &[f64; 3]| Vector3::new(p[0], p[1], p[2]);
    Robot::new(RobotSpec {
        name: "scaled CoGiRo (Birglen & Gouttefarde)".into(),
        anchors: SCALED_COGIRO_ANCHORS.iter().map(v).collect(),
        attachments: SCALED_COGIRO_ATTACHMENTS.iter().map(v).collect(),
        mass: 40.0,
        center_of_mass: Vector3::zeros(),
        tension_min: vec![0.0; 8],
        tension_max: vec![200.0; 8],
        gravity: Vector3::new(0.0, 0.0, -1.0),
        external_wrench: Vector6::zeros(),
        inertia: None,
        pulleys: Vec::new(),
        cables: None,
        body: None,
        obstacles: Vec::new(),
    })
    .expect("the preset robot is valid")
}

/// CoGiRo's 4 mm steel cable for `n` cables, as `experiments/cable-physics.yaml` gives it:
/// 0.064 kg/m and EA = 85,342 kgf (A = 8.2051e-6 m² with an assumed E = 102 GPa; the file says
/// why), a 10 mm sag bound for the report, no tension floor.
pub fn cogiro_steel_cables(n: usize) -> CableProperties {
    CableProperties {
        density: vec![0.064; n],
        axial_stiffness: vec![85_342.0; n],
        diameter: Some(vec![0.004; n]),
        gravity_acceleration: STANDARD_GRAVITY,
        sag_bound: Some(0.01),
        tension_floor: TensionFloor::default(),
        stiffness_bound: None,
    }
}
