//! The stiffness matrix against an independent computation: central finite differences of the
//! cables' wrench `Σ f_i(x) w_i(x)` over small twists of the platform, each cable's tension
//! following its spring law `f_i(x) = f_i + (EA_i / l_i) (l_i(x) − l_i)` (lengths and columns
//! from `cable_lengths` and `wrench_matrix`, not from the stiffness code). Also: the elastic part
//! is symmetric positive semi-definite, the translational block symmetric, and zero tensions
//! leave the elastic part alone.

use cablebench_model::presets::scaled_cogiro;
use cablebench_model::stiffness::{smallest_stiffness, stiffness_matrix, StiffnessError};
use cablebench_model::{
    cable_lengths, wrench_matrix, Pose, Pulley, Robot, UnitQuaternion, Vector3, Vector6,
};

/// The cables' wrench at `pose` with each tension following its spring from `reference`.
fn spring_wrench(
    robot: &Robot,
    reference: &[f64],
    tensions: &[f64],
    ea: &[f64],
    pose: &Pose,
) -> Vector6<f64> {
    let w = wrench_matrix(robot, pose).unwrap();
    let lengths = cable_lengths(robot, pose).unwrap();
    let mut out = Vector6::zeros();
    for i in 0..robot.cable_count() {
        let f = tensions[i] + ea[i] / reference[i] * (lengths[i] - reference[i]);
        out += f * w.column(i);
    }
    out
}

/// The pose moved by twist `x`: `p + x[0..3]`, `exp(x[3..6]) Q`.
fn moved(pose: &Pose, x: &Vector6<f64>) -> Pose {
    let rotation = UnitQuaternion::from_scaled_axis(Vector3::new(x[3], x[4], x[5]));
    Pose {
        position: pose.position + Vector3::new(x[0], x[1], x[2]),
        orientation: rotation * pose.orientation,
    }
}

/// K against −∂(Σ f_i w_i)/∂x by central differences (h = 1e-6): within 1e-6 relative to the
/// largest entry of K (the differences' truncation is O(h²) ≈ 1e-12, their rounding about
/// 1e-10 / h of the wrench).
#[test]
fn stiffness_is_minus_the_derivative_of_the_spring_wrench() {
    let robot = scaled_cogiro();
    let n = robot.cable_count();
    let ea: Vec<f64> = (0..n).map(|i| 8.0e3 + 500.0 * i as f64).collect();
    for (k, pose) in [
        Pose::at(Vector3::new(0.3, -0.2, 1.1)),
        Pose::from_rpy(Vector3::new(-2.0, 0.8, 0.6), 0.1, -0.15, 0.3),
        Pose::from_rpy(Vector3::new(3.5, -1.2, 2.0), -0.2, 0.05, -0.4),
    ]
    .iter()
    .enumerate()
    {
        let tensions: Vec<f64> = (0..n).map(|i| 20.0 + 13.0 * ((i + k) % 5) as f64).collect();
        let reference = cable_lengths(&robot, pose).unwrap();
        let stiffness = stiffness_matrix(&robot, pose, &tensions, &ea).unwrap();
        let h = 1e-6;
        let scale = stiffness.amax();
        for j in 0..6 {
            let mut x = Vector6::zeros();
            x[j] = h;
            let plus = spring_wrench(&robot, &reference, &tensions, &ea, &moved(pose, &x));
            let minus = spring_wrench(&robot, &reference, &tensions, &ea, &moved(pose, &-x));
            let column = -(plus - minus) / (2.0 * h);
            for r in 0..6 {
                assert!(
                    (column[r] - stiffness[(r, j)]).abs() < 1e-6 * scale,
                    "pose {k}: K[{r},{j}] = {} against {}",
                    stiffness[(r, j)],
                    column[r]
                );
            }
        }
    }
}

#[test]
fn the_parts_have_the_symmetries_they_must() {
    let robot = scaled_cogiro();
    let pose = Pose::from_rpy(Vector3::new(0.5, 0.4, 1.3), 0.1, 0.2, -0.1);
    let ea = vec![1.0e4; 8];
    // Zero tensions: the elastic part alone, symmetric and positive semi-definite.
    let elastic = stiffness_matrix(&robot, &pose, &[0.0; 8], &ea).unwrap();
    assert!((elastic - elastic.transpose()).amax() < 1e-9 * elastic.amax());
    let eigen = elastic.symmetric_eigen().eigenvalues;
    assert!(
        eigen.iter().all(|&v| v > -1e-9 * elastic.amax()),
        "{eigen:?}"
    );
    // With tensions the translational block stays symmetric, and positive tensions stiffen it.
    let tensions = [30.0; 8];
    let full = stiffness_matrix(&robot, &pose, &tensions, &ea).unwrap();
    let block = full.fixed_view::<3, 3>(0, 0).into_owned();
    assert!((block - block.transpose()).amax() < 1e-9 * block.amax());
    let (soft_elastic, _) = smallest_stiffness(&elastic);
    let (soft_full, _) = smallest_stiffness(&full);
    assert!(soft_full > soft_elastic, "{soft_full} <= {soft_elastic}");
    // No spring (EA = 0): only the tensions' geometric stiffness, Σ f_i P_i / l_i in translation.
    let geometric = stiffness_matrix(&robot, &pose, &tensions, &[0.0; 8]).unwrap();
    let lengths = cable_lengths(&robot, &pose).unwrap();
    let w = wrench_matrix(&robot, &pose).unwrap();
    let mut expected = nalgebra::Matrix3::zeros();
    for i in 0..8 {
        let e: Vector3<f64> = w.fixed_view::<3, 1>(0, i).into_owned();
        expected += tensions[i] / lengths[i] * (nalgebra::Matrix3::identity() - e * e.transpose());
    }
    assert!((geometric.fixed_view::<3, 3>(0, 0) - expected).amax() < 1e-12);
}

#[test]
fn bad_inputs_and_pulleys_are_refused() {
    let robot = scaled_cogiro();
    let pose = Pose::at(Vector3::new(0.0, 0.0, 1.0));
    assert!(matches!(
        stiffness_matrix(&robot, &pose, &[1.0; 7], &[1.0; 8]),
        Err(StiffnessError::Length { .. })
    ));
    assert!(matches!(
        stiffness_matrix(&robot, &pose, &[1.0; 8], &[-1.0; 8]),
        Err(StiffnessError::BadValue { cable: 1, .. })
    ));
    let mut tensions = [1.0; 8];
    tensions[4] = f64::NAN;
    assert!(matches!(
        stiffness_matrix(&robot, &pose, &tensions, &[1.0; 8]),
        Err(StiffnessError::BadValue { cable: 5, .. })
    ));
    let mut spec = robot.spec().clone();
    spec.pulleys = vec![None; 8];
    spec.pulleys[2] = Some(Pulley {
        radius: 0.1,
        axis: Vector3::new(0.0, 0.0, 1.0),
    });
    let with_pulley = Robot::new(spec).unwrap();
    assert_eq!(
        stiffness_matrix(&with_pulley, &pose, &[1.0; 8], &[1.0; 8]),
        Err(StiffnessError::Pulleys(3))
    );
}
