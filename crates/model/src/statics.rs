//! The wrench matrix W(p, Q), the required wrench and cable lengths (paper Eqs. 2–6).

use crate::pulley::{Pulley, PulleyExit, PulleyFault};
use crate::{ModelError, Pose, Robot};
use nalgebra::{Matrix6xX, Vector3, Vector6};

/// The 6 × n wrench matrix: column i is `[e_i; (Q M_i⁰) × e_i]`.
pub type WrenchMatrix = Matrix6xX<f64>;

/// Cables shorter than this (in the robot's length unit) have no defined direction.
const MIN_CABLE_LENGTH: f64 = 1e-12;

/// Builds W(p, Q) with moments about P (paper Eqs. 2–5).
///
/// `e_i = (G_i − M_i)/‖G_i − M_i‖` points from the platform to the anchor, so a positive
/// tension pulls the platform towards the anchor. Fails on a non-finite pose or a cable of
/// zero length; never panics.
pub fn wrench_matrix(robot: &Robot, pose: &Pose) -> Result<WrenchMatrix, ModelError> {
    let mut w = WrenchMatrix::zeros(robot.cable_count());
    wrench_matrix_into(robot, pose, &mut w)?;
    Ok(w)
}

/// [`wrench_matrix`] written into `w` (resized to the robot's cables if it has another
/// count), so that a caller building one W per pose reuses its storage. On an error `w` holds
/// no meaningful matrix.
pub fn wrench_matrix_into(
    robot: &Robot,
    pose: &Pose,
    w: &mut WrenchMatrix,
) -> Result<(), ModelError> {
    check_pose(pose)?;
    let spec = robot.spec();
    let n = robot.cable_count();
    if w.ncols() != n {
        *w = WrenchMatrix::zeros(n);
    }
    if n <= BATCH_CABLES && spec.pulleys.len() == n && spec.pulleys.iter().all(Option::is_some) {
        return pulley_wrench_matrix(robot, pose, w);
    }
    cable_by_cable_wrench_matrix(robot, pose, w)
}

/// [`wrench_matrix`] one cable after another: fixed exit points, or a mix of pulleys and
/// fixed points. Every column of `w` (n columns) is overwritten.
fn cable_by_cable_wrench_matrix(
    robot: &Robot,
    pose: &Pose,
    w: &mut WrenchMatrix,
) -> Result<(), ModelError> {
    let spec = robot.spec();
    let rotation = pose.orientation.to_rotation_matrix();
    let n = robot.cable_count();
    for i in 0..n {
        let arm = rotation * spec.attachments[i];
        let point = pose.position + arm;
        let e = match pulley(robot, i) {
            Some(p) => {
                let (direction, free_length) = p
                    .direction(&spec.anchors[i], &point)
                    .map_err(|fault| domain_error(fault, i))?;
                if !(free_length > MIN_CABLE_LENGTH) {
                    return Err(ModelError::DegenerateCable { cable: i + 1 });
                }
                direction
            }
            None => {
                let cable = spec.anchors[i] - point;
                let length = cable.norm();
                if !(length > MIN_CABLE_LENGTH) {
                    return Err(ModelError::DegenerateCable { cable: i + 1 });
                }
                cable / length
            }
        };
        let m = arm.cross(&e);
        w.fixed_view_mut::<3, 1>(0, i).copy_from(&e);
        w.fixed_view_mut::<3, 1>(3, i).copy_from(&m);
    }
    Ok(())
}

/// Poses [`wrench_matrix_lanes`] builds side by side.
pub const LANES: usize = 8;

/// [`wrench_matrix_into`] of [`LANES`] poses at once: entry `l` is `wrench_matrix_into(robot,
/// poses[l], ws[l])`, the same bits and the same errors. With fixed exit points, each cable's
/// column is computed for the eight poses side by side (its square root and division in one
/// vector register, or two, instead of eight chains waiting on one another); a robot with a
/// pulley takes the poses one by one.
pub fn wrench_matrix_lanes(
    robot: &Robot,
    poses: [&Pose; LANES],
    ws: [&mut WrenchMatrix; LANES],
) -> [Result<(), ModelError>; LANES] {
    wrench_matrix_lanes_as(LaneBuild::widest(), robot, poses, ws)
}

/// [`wrench_matrix_lanes`] by a given build of its kernel.
fn wrench_matrix_lanes_as(
    build: LaneBuild,
    robot: &Robot,
    poses: [&Pose; LANES],
    mut ws: [&mut WrenchMatrix; LANES],
) -> [Result<(), ModelError>; LANES] {
    let spec = robot.spec();
    let n = robot.cable_count();
    if spec.pulleys.iter().any(Option::is_some) {
        return std::array::from_fn(|l| wrench_matrix_into(robot, poses[l], ws[l]));
    }
    let mut results: [Result<(), ModelError>; LANES] = poses.map(check_pose);
    for w in ws.iter_mut() {
        if w.ncols() != n {
            **w = WrenchMatrix::zeros(n);
        }
    }
    let degenerate = fixed_exit_lanes(build, robot, poses, ws);
    for (result, first) in results.iter_mut().zip(degenerate) {
        if let (Ok(()), Some(i)) = (&result, first) {
            *result = Err(ModelError::DegenerateCable { cable: i + 1 });
        }
    }
    results
}

/// The builds of [`fixed_exit_lanes`]. A value is only made by [`LaneBuild::widest`] or
/// [`LaneBuild::available`], from what the CPU has: so a build named is a build the CPU runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LaneBuild {
    /// Baseline x86-64 (or another architecture).
    Portable,
    /// AVX2: one lane array in two registers.
    Avx2,
    /// AVX-512F: one lane array in one register.
    Avx512,
}

impl LaneBuild {
    /// The widest build this CPU runs.
    fn widest() -> LaneBuild {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return LaneBuild::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return LaneBuild::Avx2;
            }
        }
        LaneBuild::Portable
    }

    /// Every build this CPU runs, the portable one first.
    #[cfg(test)]
    fn available() -> Vec<LaneBuild> {
        let mut builds = vec![LaneBuild::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                builds.push(LaneBuild::Avx2);
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                builds.push(LaneBuild::Avx512);
            }
        }
        builds
    }
}

/// The columns of [`wrench_matrix_lanes`] for fixed exit points, by `build` (in AVX2 or
/// AVX-512 registers where the CPU has them; no FMA: [`cable_by_cable_wrench_matrix`] rounds
/// every product, and LLVM fuses no multiply-add Rust does not ask for); per lane, the first
/// cable too short to have a direction.
fn fixed_exit_lanes(
    build: LaneBuild,
    robot: &Robot,
    poses: [&Pose; LANES],
    ws: [&mut WrenchMatrix; LANES],
) -> [Option<usize>; LANES] {
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    match build {
        // SAFETY: a `LaneBuild` names only a build the CPU has (its constructors detect it),
        // the only requirement of these calls.
        LaneBuild::Avx512 => return unsafe { fixed_exit_lanes_avx512(robot, poses, ws) },
        LaneBuild::Avx2 => return unsafe { fixed_exit_lanes_avx2(robot, poses, ws) },
        LaneBuild::Portable => {}
    }
    let _ = build;
    fixed_exit_lanes_in_registers(robot, poses, ws)
}

/// [`fixed_exit_lanes`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn fixed_exit_lanes_avx2(
    robot: &Robot,
    poses: [&Pose; LANES],
    ws: [&mut WrenchMatrix; LANES],
) -> [Option<usize>; LANES] {
    fixed_exit_lanes_in_registers(robot, poses, ws)
}

/// [`fixed_exit_lanes`] compiled for AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn fixed_exit_lanes_avx512(
    robot: &Robot,
    poses: [&Pose; LANES],
    ws: [&mut WrenchMatrix; LANES],
) -> [Option<usize>; LANES] {
    fixed_exit_lanes_in_registers(robot, poses, ws)
}

/// The body of [`fixed_exit_lanes`]: [`cable_by_cable_wrench_matrix`]'s operations in its
/// order (nalgebra's: `R a` as `(R₀ a₀ + R₁ a₁) + R₂ a₂` by columns, `‖c‖` as
/// `√((c₀² + c₁²) + c₂²)`, then `c / ‖c‖` and `arm × e`), every scalar a value per lane.
#[inline(always)]
fn fixed_exit_lanes_in_registers(
    robot: &Robot,
    poses: [&Pose; LANES],
    ws: [&mut WrenchMatrix; LANES],
) -> [Option<usize>; LANES] {
    let spec = robot.spec();
    let mut position = [[0.0; LANES]; 3];
    let mut r = [[[0.0; LANES]; 3]; 3];
    for (l, pose) in poses.iter().enumerate() {
        let rotation = pose.orientation.to_rotation_matrix();
        for k in 0..3 {
            position[k][l] = pose.position[k];
            for c in 0..3 {
                r[k][c][l] = rotation[(k, c)];
            }
        }
    }
    let n = robot.cable_count();
    let mut degenerate = [None; LANES];
    // Four cables at a time, computed before any is stored (stores into the matrices would
    // otherwise order every later load after them, one lane at a time); a last block short of
    // four repeats its last cable, and the repeats are dropped.
    for block in (0..n).step_by(4) {
        // Explicit calls, not closures: a closure is compiled without AVX2 unless inlined.
        let column = |j: usize| {
            let i = (block + j).min(n - 1);
            (&spec.attachments[i], &spec.anchors[i])
        };
        let (c0, c1, c2, c3) = (column(0), column(1), column(2), column(3));
        let columns = [
            cable_column(&r, &position, c0.0, c0.1),
            cable_column(&r, &position, c1.0, c1.1),
            cable_column(&r, &position, c2.0, c2.1),
            cable_column(&r, &position, c3.0, c3.1),
        ];
        for (j, (values, length)) in columns.iter().enumerate().take(n - block) {
            let i = block + j;
            for l in 0..LANES {
                if !(length[l] > MIN_CABLE_LENGTH) && degenerate[l].is_none() {
                    degenerate[l] = Some(i);
                }
                let stored = &mut ws[l].as_mut_slice()[6 * i..6 * i + 6];
                for k in 0..6 {
                    stored[k] = values[k][l];
                }
            }
        }
    }
    degenerate
}

/// One value per lane.
type Lanes = [f64; LANES];

/// The column of W and the length of the cable from attachment `a` to anchor `g`, in every
/// lane (the lanes' rotations `r` by rows and columns, their positions).
#[inline(always)]
fn cable_column(
    r: &[[Lanes; 3]; 3],
    position: &[Lanes; 3],
    a: &Vector3<f64>,
    g: &Vector3<f64>,
) -> ([Lanes; 6], Lanes) {
    let mut arm = [[0.0; LANES]; 3];
    let mut cable = [[0.0; LANES]; 3];
    for k in 0..3 {
        arm[k] = add(
            add(scale(r[k][0], a[0]), scale(r[k][1], a[1])),
            scale(r[k][2], a[2]),
        );
        cable[k] = sub([g[k]; LANES], add(position[k], arm[k]));
    }
    let squared = add(
        add(mul(cable[0], cable[0]), mul(cable[1], cable[1])),
        mul(cable[2], cable[2]),
    );
    let length = std::array::from_fn(|l| squared[l].sqrt());
    let e = [
        div(cable[0], length),
        div(cable[1], length),
        div(cable[2], length),
    ];
    let cross = |p: usize, q: usize| sub(mul(arm[p], e[q]), mul(arm[q], e[p]));
    let m = [cross(1, 2), cross(2, 0), cross(0, 1)];
    ([e[0], e[1], e[2], m[0], m[1], m[2]], length)
}

/// Lane-wise `x + y`, written out so that the compiler sees one vector operation.
#[inline(always)]
fn add(x: Lanes, y: Lanes) -> Lanes {
    std::array::from_fn(|l| x[l] + y[l])
}

/// Lane-wise `x − y`.
#[inline(always)]
fn sub(x: Lanes, y: Lanes) -> Lanes {
    std::array::from_fn(|l| x[l] - y[l])
}

/// Lane-wise `x · y`.
#[inline(always)]
fn mul(x: Lanes, y: Lanes) -> Lanes {
    std::array::from_fn(|l| x[l] * y[l])
}

/// Lane-wise `x · c`.
#[inline(always)]
fn scale(x: Lanes, c: f64) -> Lanes {
    mul(x, [c; LANES])
}

/// Lane-wise `x / y`.
#[inline(always)]
fn div(x: Lanes, y: Lanes) -> Lanes {
    std::array::from_fn(|l| x[l] / y[l])
}

/// Most cables [`pulley_wrench_matrix`] takes (stack arrays of this length).
const BATCH_CABLES: usize = 16;

/// [`wrench_matrix`] of a robot with a pulley on every cable, the pulleys' equations
/// ([`Pulley::direction`]: the same operations, so the same bits) taken stage by stage over all
/// cables: each stage's square roots and divisions are independent across cables, so they
/// overlap (and pair in vector registers) instead of waiting on one another cable after cable.
/// Never inlined: its stack arrays stay out of the fixed-exit path's frame. Every column of `w`
/// (n columns) is overwritten.
#[inline(never)]
fn pulley_wrench_matrix(
    robot: &Robot,
    pose: &Pose,
    w: &mut WrenchMatrix,
) -> Result<(), ModelError> {
    let spec = robot.spec();
    let rotation = pose.orientation.to_rotation_matrix();
    let n = robot.cable_count();
    let pulley = |i: usize| {
        spec.pulleys[i]
            .as_ref()
            .expect("checked: every cable has one")
    };
    let mut arm = [Vector3::zeros(); BATCH_CABLES];
    let mut across = [Vector3::zeros(); BATCH_CABLES];
    let mut along = [0.0; BATCH_CABLES];
    let mut bx = [0.0; BATCH_CABLES];
    for i in 0..n {
        arm[i] = rotation * spec.attachments[i];
        let v = pose.position + arm[i] - spec.anchors[i];
        let a = pulley(i).axis;
        along[i] = v.dot(&a);
        across[i] = v - along[i] * a;
        let bx2 = across[i].norm_squared();
        if !(bx2 > 2e-24 * (1.0 + v.norm_squared())) {
            return Err(domain_error(PulleyFault::OnAxis, i));
        }
        bx[i] = bx2;
    }
    for b in bx.iter_mut().take(n) {
        *b = b.sqrt();
    }
    let mut d2 = [1.0; BATCH_CABLES];
    let mut free = [0.0; BATCH_CABLES];
    for i in 0..n {
        let r = pulley(i).radius;
        let dx = bx[i] - r;
        d2[i] = dx * dx + along[i] * along[i];
        if !(d2[i] > r * r) {
            return Err(domain_error(PulleyFault::InsidePulley, i));
        }
        free[i] = d2[i] - r * r;
    }
    let mut inv_bx = [0.0; BATCH_CABLES];
    for i in 0..n {
        free[i] = free[i].sqrt();
        inv_bx[i] = 1.0 / bx[i];
        d2[i] = 1.0 / d2[i];
    }
    for i in 0..n {
        if !(free[i] > MIN_CABLE_LENGTH) {
            return Err(ModelError::DegenerateCable { cable: i + 1 });
        }
        let p = pulley(i);
        let (r, dx, dy) = (p.radius, bx[i] - p.radius, along[i]);
        let u = across[i] * inv_bx[i];
        let cos = (free[i] * dy - r * dx) * d2[i];
        let sin = (free[i] * dx + r * dy) * d2[i];
        let e = -(sin * u + cos * p.axis);
        let m = arm[i].cross(&e);
        w.fixed_view_mut::<3, 1>(0, i).copy_from(&e);
        w.fixed_view_mut::<3, 1>(3, i).copy_from(&m);
    }
    Ok(())
}

/// The wrench w the cables must produce at P so that `W f = w` balances gravity acting at the
/// centre of mass and the external wrench: `w = −(m g; (Q c) × m g) − w_ext`.
pub fn required_wrench(robot: &Robot, pose: &Pose) -> Vector6<f64> {
    let spec = robot.spec();
    let weight = spec.gravity * spec.mass;
    let com = pose.orientation * spec.center_of_mass;
    let moment = com.cross(&weight);
    let mut w = Vector6::zeros();
    w.fixed_rows_mut::<3>(0).copy_from(&(-weight));
    w.fixed_rows_mut::<3>(3).copy_from(&(-moment));
    w - spec.external_wrench
}

/// Cable lengths `l_i = ‖p + Q M_i⁰ − G_i‖` (paper Eq. 6); over a swivel pulley, the arc
/// plus the free segment from the anchor ([`crate::pulley`]).
pub fn cable_lengths(robot: &Robot, pose: &Pose) -> Result<Vec<f64>, ModelError> {
    check_pose(pose)?;
    let spec = robot.spec();
    (0..robot.cable_count())
        .map(|i| {
            let m: Vector3<f64> = pose.position + pose.orientation * spec.attachments[i];
            match pulley(robot, i) {
                Some(p) => Ok(pulley_exit(p, &spec.anchors[i], &m, i)?.length),
                None => Ok((m - spec.anchors[i]).norm()),
            }
        })
        .collect()
}

/// The pulley of cable `i`, if it has one.
pub(crate) fn pulley(robot: &Robot, i: usize) -> Option<&Pulley> {
    robot.spec().pulleys.get(i).and_then(Option::as_ref)
}

/// [`Pulley::exit`], its faults as errors naming cable `i` (0-based).
pub(crate) fn pulley_exit(
    p: &Pulley,
    anchor: &Vector3<f64>,
    point: &Vector3<f64>,
    i: usize,
) -> Result<PulleyExit, ModelError> {
    p.exit(anchor, point)
        .map_err(|fault| domain_error(fault, i))
}

/// Cable `i`'s pulley refusing a pose.
fn domain_error(fault: PulleyFault, i: usize) -> ModelError {
    ModelError::PulleyDomain {
        cable: i + 1,
        reason: match fault {
            PulleyFault::OnAxis => "the platform point is on the pulley's swivel axis".into(),
            PulleyFault::InsidePulley => "the platform point is inside the pulley circle".into(),
        },
    }
}

/// A pose with finite coordinates, or the error naming what is not finite.
pub(crate) fn check_pose(pose: &Pose) -> Result<(), ModelError> {
    if !pose.position.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFinitePose { what: "position" });
    }
    if !pose.orientation.coords.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFinitePose {
            what: "orientation",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::scaled_cogiro;
    use nalgebra::UnitQuaternion;

    /// The stage-by-stage pulley path gives the per-cable equations' bits
    /// ([`Pulley::direction`]), column by column, over poses in and out of the pulleys' domain.
    #[test]
    fn the_batched_pulley_path_equals_the_per_cable_equations_bit_for_bit() {
        let mut spec = scaled_cogiro().spec().clone();
        spec.pulleys = (0..8)
            .map(|i| {
                Some(Pulley {
                    radius: 0.05 + 0.02 * i as f64,
                    axis: Vector3::new(0.2 * (i as f64 - 3.5) / 3.5, 0.1, 1.0).normalize(),
                })
            })
            .collect();
        let robot = Robot::new(spec).unwrap();
        let spec = robot.spec();
        let mut compared = 0;
        for k in 0..400 {
            let t = k as f64;
            let pose = Pose::from_rpy(
                Vector3::new(
                    4.5 * (0.37 * t).sin(),
                    1.7 * (0.23 * t).cos(),
                    1.3 + 1.6 * (0.11 * t).sin(),
                ),
                0.2 * (0.7 * t).sin(),
                0.2 * (0.3 * t).cos(),
                0.5 * (0.5 * t).sin(),
            );
            let mut w = WrenchMatrix::zeros(8);
            let batched = pulley_wrench_matrix(&robot, &pose, &mut w).map(|()| w);
            let rotation = pose.orientation.to_rotation_matrix();
            let mut expected = Ok(WrenchMatrix::zeros(8));
            for i in 0..8 {
                let arm = rotation * spec.attachments[i];
                let p = spec.pulleys[i].unwrap();
                match p.direction(&spec.anchors[i], &(pose.position + arm)) {
                    Ok((e, _)) => {
                        if let Ok(w) = &mut expected {
                            w.fixed_view_mut::<3, 1>(0, i).copy_from(&e);
                            w.fixed_view_mut::<3, 1>(3, i).copy_from(&arm.cross(&e));
                        }
                    }
                    Err(fault) => {
                        expected = Err(domain_error(fault, i));
                        break;
                    }
                }
            }
            match (batched, expected) {
                (Ok(a), Ok(b)) => {
                    assert!(
                        a.iter()
                            .zip(b.iter())
                            .all(|(x, y)| x.to_bits() == y.to_bits()),
                        "pose {k}"
                    );
                    compared += 1;
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "pose {k}"),
                (a, b) => panic!("pose {k}: {a:?} against {b:?}"),
            }
        }
        assert!(compared > 300, "{compared} poses compared");
    }

    /// The four-pose build gives each pose's `wrench_matrix_into` bits and error (the
    /// independent path: nalgebra's operators, one pose and one cable at a time), on robots of
    /// 7, 8 and 12 fixed exit points and one with pulleys, over rotated poses with a cable of
    /// zero length, non-finite poses and matrices of another size among them.
    #[test]
    fn every_build_of_the_lanes_equals_one_pose_at_a_time_bit_for_bit() {
        let paper = scaled_cogiro();
        let mut robots = vec![paper.clone()];
        for n in [7, 12] {
            let mut spec = paper.spec().clone();
            let (anchors, attachments) = (spec.anchors.clone(), spec.attachments.clone());
            spec.anchors = (0..n)
                .map(|i| anchors[i % 8] * (1.0 + 0.01 * i as f64))
                .collect();
            spec.attachments = (0..n).map(|i| attachments[(i * 3) % 8]).collect();
            spec.tension_min = vec![0.0; n];
            spec.tension_max = vec![200.0; n];
            spec.pulleys = vec![None; n];
            robots.push(Robot::new(spec).expect("a valid robot"));
        }
        let mut spec = paper.spec().clone();
        spec.pulleys = vec![None; 8];
        spec.pulleys[2] = Some(Pulley {
            radius: 0.1,
            axis: Vector3::z(),
        });
        robots.push(Robot::new(spec).expect("a valid robot"));
        let mut compared = 0;
        for robot in &robots {
            let spec = robot.spec();
            let pose = |k: usize| {
                let t = k as f64;
                let mut pose = Pose::from_rpy(
                    Vector3::new(4.5 * (0.37 * t).sin(), 1.7 * (0.23 * t).cos(), 1.3),
                    0.3 * (0.7 * t).sin(),
                    0.2 * (0.3 * t).cos(),
                    0.9 * (0.5 * t).sin(),
                );
                match k % 23 {
                    // Attachment 1 at anchor 1: a cable of zero length.
                    5 => pose = Pose::at(spec.anchors[0] - spec.attachments[0]),
                    11 => pose.position.x = f64::NAN,
                    17 => pose.position.z = f64::INFINITY,
                    _ => {}
                }
                pose
            };
            for g in 0..60 {
                let poses: [Pose; LANES] = std::array::from_fn(|l| pose(LANES * g + l));
                for build in LaneBuild::available() {
                    // Garbage of the wrong sizes in every lane, for every build.
                    let mut ws: [WrenchMatrix; LANES] =
                        std::array::from_fn(|l| WrenchMatrix::from_element(3 + l, f64::NAN));
                    let results = wrench_matrix_lanes_as(
                        build,
                        robot,
                        std::array::from_fn(|l| &poses[l]),
                        ws.each_mut(),
                    );
                    for l in 0..LANES {
                        match (&results[l], wrench_matrix(robot, &poses[l])) {
                            (Ok(()), Ok(expected)) => {
                                assert_eq!(ws[l].ncols(), expected.ncols());
                                assert!(
                                    ws[l]
                                        .iter()
                                        .zip(expected.iter())
                                        .all(|(a, b)| a.to_bits() == b.to_bits()),
                                    "{} cables, pose {}, {build:?}",
                                    robot.cable_count(),
                                    LANES * g + l
                                );
                                compared += 1;
                            }
                            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                            (a, b) => panic!("pose {}: {a:?} against {b:?}", LANES * g + l),
                        }
                    }
                }
            }
        }
        assert!(compared > 800, "{compared} poses compared");
    }

    /// `wrench_matrix_into` over a matrix of another pose, of garbage, or of another size
    /// gives `wrench_matrix`'s bits, and its error where the pose is refused.
    #[test]
    fn wrench_matrix_into_overwrites_whatever_it_is_given() {
        let robot = scaled_cogiro();
        let mut w = WrenchMatrix::from_element(3, f64::NAN);
        for k in 0..50 {
            let t = k as f64;
            let pose = Pose::from_rpy(
                Vector3::new(4.0 * (0.3 * t).sin(), 1.5 * (0.7 * t).cos(), 1.2),
                0.1 * (0.2 * t).sin(),
                0.0,
                0.3 * (0.5 * t).cos(),
            );
            if k % 10 == 3 {
                w.fill(f64::INFINITY);
            }
            wrench_matrix_into(&robot, &pose, &mut w).unwrap();
            let fresh = wrench_matrix(&robot, &pose).unwrap();
            assert_eq!(w.shape(), fresh.shape());
            assert!(w
                .iter()
                .zip(fresh.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
        let refused = Pose::from_rpy(Vector3::new(f64::NAN, 0.0, 1.0), 0.0, 0.0, 0.0);
        assert!(wrench_matrix_into(&robot, &refused, &mut w).is_err());
    }

    #[test]
    fn columns_are_unit_forces_with_moments_about_p() {
        let robot = scaled_cogiro();
        let pose = Pose::from_rpy(Vector3::new(0.3, -0.2, 1.1), 0.1, -0.2, 0.3);
        let w = wrench_matrix(&robot, &pose).unwrap();
        for i in 0..robot.cable_count() {
            let e = w.fixed_view::<3, 1>(0, i).into_owned();
            assert!((e.norm() - 1.0).abs() < 1e-14);
            // Independent check: the moment about P of a unit force along e applied at M_i.
            let arm = pose.orientation * robot.spec().attachments[i];
            let m = w.fixed_view::<3, 1>(3, i).into_owned();
            assert!((m - arm.cross(&e)).norm() < 1e-14);
            // e points from M_i to G_i.
            let to_anchor = robot.spec().anchors[i] - (pose.position + arm);
            assert!(to_anchor.dot(&e) > 0.0);
        }
    }

    #[test]
    fn paper_required_wrench_is_forty_up() {
        let robot = scaled_cogiro();
        let w = required_wrench(&robot, &Pose::at(Vector3::new(1.0, 0.5, 1.0)));
        assert_eq!(w, Vector6::new(0.0, 0.0, 40.0, 0.0, 0.0, 0.0));
    }

    #[test]
    fn offset_centre_of_mass_adds_the_gravity_moment() {
        let mut spec = scaled_cogiro().spec().clone();
        spec.center_of_mass = Vector3::new(0.1, 0.0, 0.0);
        let robot = Robot::new(spec).unwrap();
        let w = required_wrench(&robot, &Pose::at(Vector3::zeros()));
        // Weight 40 down at x = 0.1: moment about P is (0.1,0,0) × (0,0,-40) = (0, 4, 0);
        // the cables must supply the opposite.
        assert!((w - Vector6::new(0.0, 0.0, 40.0, 0.0, -4.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn cable_lengths_match_eq_6() {
        let robot = scaled_cogiro();
        let pose = Pose::at(Vector3::new(0.0, 0.0, 0.0));
        let l = cable_lengths(&robot, &pose).unwrap();
        // Cable 1: G = (-4.2,-1.8,3), M = (0.25,-0.25,0).
        let expected = ((4.45f64).powi(2) + (1.55f64).powi(2) + 9.0).sqrt();
        assert!((l[0] - expected).abs() < 1e-12);
    }

    #[test]
    fn degenerate_inputs_are_errors_not_panics() {
        let robot = scaled_cogiro();
        let g = robot.spec().anchors[2];
        let m = robot.spec().attachments[2];
        let on_anchor = Pose::at(g - m);
        assert_eq!(
            wrench_matrix(&robot, &on_anchor),
            Err(ModelError::DegenerateCable { cable: 3 })
        );
        let nan = Pose::at(Vector3::new(f64::NAN, 0.0, 0.0));
        assert!(matches!(
            wrench_matrix(&robot, &nan),
            Err(ModelError::NonFinitePose { .. })
        ));
        let bad_q = Pose {
            position: Vector3::zeros(),
            orientation: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
                f64::NAN,
                0.0,
                0.0,
                0.0,
            )),
        };
        assert!(wrench_matrix(&robot, &bad_q).is_err());
    }

    #[test]
    fn invalid_robots_are_rejected() {
        let spec = scaled_cogiro().spec().clone();
        let mut s = spec.clone();
        s.tension_min[4] = 300.0;
        assert!(matches!(
            Robot::new(s),
            Err(ModelError::InvertedLimits { cable: 5, .. })
        ));
        let mut s = spec.clone();
        s.anchors[1].y = f64::NAN;
        assert!(matches!(Robot::new(s), Err(ModelError::NotFinite { .. })));
        let mut s = spec.clone();
        s.attachments.pop();
        assert!(matches!(
            Robot::new(s),
            Err(ModelError::LengthMismatch { .. })
        ));
    }
}
