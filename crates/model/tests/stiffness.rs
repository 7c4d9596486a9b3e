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

/// The closed-form smallest eigenvalue of a symmetric 3 × 3 matrix equals nalgebra's
/// iterative symmetric eigensolver's, within 1e-9 of the matrix's largest entry, on random
/// matrices and on ones with repeated eigenvalues.
#[test]
fn the_closed_form_eigenvalue_matches_the_iterative_one() {
    use cablebench_model::stiffness::smallest_symmetric_eigenvalue;
    use cablebench_model::Matrix3;
    let mut state = 0x9e3779b97f4a7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut matrices = Vec::new();
    for _ in 0..2000 {
        let a = Matrix3::from_fn(|_, _| next() * 1e3);
        matrices.push(a + a.transpose());
    }
    // Repeated eigenvalues: a rotation of diag(2, 2, −1), and a multiple of the identity.
    let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.7, 0.2)).to_rotation_matrix();
    let d = Matrix3::from_diagonal(&Vector3::new(2.0, 2.0, -1.0));
    matrices.push(r.matrix() * d * r.matrix().transpose());
    matrices.push(Matrix3::identity() * 5.0);
    for a in matrices {
        let expected = a.symmetric_eigenvalues().min();
        let got = smallest_symmetric_eigenvalue(&a);
        assert!(
            (got - expected).abs() <= 1e-9 * a.amax(),
            "{got} against {expected} for {a}"
        );
    }
}

/// The per-pose physics outputs are the smallest eigenvalues of `stiffness_matrix`'s blocks
/// (within 1e-9 relative), the straight-cable error vanishes with the cables' weight, and a
/// zero tension counts as a slack cable with no sag reported.
#[test]
fn the_pose_outputs_follow_the_stiffness_matrix_and_the_catenaries() {
    use cablebench_model::{CablePhysics, CableProperties, TensionFloor};
    let paper = scaled_cogiro();
    let n = paper.cable_count();
    let with_cables = |density: f64| {
        let mut spec = paper.spec().clone();
        spec.cables = Some(CableProperties {
            density: vec![density; n],
            axial_stiffness: vec![85_000.0; n],
            diameter: None,
            gravity_acceleration: 9.80665,
            sag_bound: None,
            tension_floor: TensionFloor::default(),
            stiffness_bound: None,
        });
        Robot::new(spec).unwrap()
    };
    let robot = with_cables(0.064);
    // Poses with rotations and tensions from near zero to near the limit, so that the
    // geometric part matters in some (the closed-form blocks against the whole matrix's).
    let cases = [
        (
            Pose::from_rpy(Vector3::new(0.4, -0.3, 1.2), 0.05, -0.1, 0.2),
            30.0,
            7.0,
        ),
        (
            Pose::from_rpy(Vector3::new(-3.1, 1.2, 0.4), -0.3, 0.2, 0.5),
            1.0,
            25.0,
        ),
        (
            Pose::from_rpy(Vector3::new(2.0, 0.5, 2.2), 0.4, 0.3, -0.6),
            190.0,
            -20.0,
        ),
    ];
    for (pose, first, step) in cases {
        let tensions: Vec<f64> = (0..n).map(|i| first + step * i as f64).collect();
        let out = CablePhysics::at(&robot, &pose)
            .unwrap()
            .unwrap()
            .outputs(&tensions);
        let k = stiffness_matrix(&robot, &pose, &tensions, &vec![85_000.0; n]).unwrap();
        let symmetric = |r: usize| {
            let b = k.fixed_view::<3, 3>(r, r).into_owned();
            (0.5 * (b + b.transpose())).symmetric_eigenvalues().min()
        };
        let (t, r) = (symmetric(0), symmetric(3));
        assert!((out.stiffness_translation - t).abs() <= 1e-9 * t.abs());
        assert!((out.stiffness_rotation - r).abs() <= 1e-9 * r.abs());
        let (kt, kr) = smallest_stiffness(&k);
        assert!((kt - out.stiffness_translation).abs() <= 1e-12 * kt.abs());
        assert!((kr - out.stiffness_rotation).abs() <= 1e-12 * kr.abs());
    }
    let pose = cases[0].0;
    let tensions: Vec<f64> = (0..n).map(|i| 30.0 + 7.0 * i as f64).collect();
    let physics = CablePhysics::at(&robot, &pose).unwrap().unwrap();
    let out = physics.outputs(&tensions);
    assert!(out.max_sag.unwrap() > 0.0 && out.slack_cables == 0);
    // Lighter cables: the error wrench and the sag fall in proportion.
    let light = CablePhysics::at(&with_cables(0.064e-6), &pose)
        .unwrap()
        .unwrap()
        .outputs(&tensions);
    let ratio = light.sag_force_error.unwrap() / out.sag_force_error.unwrap();
    assert!(
        (ratio / 1e-6 - 1.0).abs() < 0.01,
        "force error ratio {ratio}"
    );
    assert!((light.max_sag.unwrap() / out.max_sag.unwrap() / 1e-6 - 1.0).abs() < 0.01);
    let mut slack = tensions.clone();
    slack[2] = 0.0;
    let out = physics.outputs(&slack);
    assert_eq!((out.slack_cables, out.max_sag), (1, None));
}
