//! Shared fixtures for the tda integration tests: a seeded PRNG, random robots and poses.

#![allow(dead_code)]

use cablebench_model::{
    presets, required_wrench, wrench_matrix, Pose, Robot, RobotSpec, Vector3, Vector6,
};
use cablebench_tda::{Problem, DEFAULT_TOLERANCE};

/// SplitMix64: tiny, seeded, reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A suspended robot with `n` anchors on a ring at height 3 and attachments on a platform.
pub fn random_robot(n: usize, rng: &mut Rng) -> Robot {
    let mut anchors = Vec::new();
    let mut attachments = Vec::new();
    for i in 0..n {
        let angle = 2.0 * std::f64::consts::PI * (i as f64 + rng.uniform(-0.3, 0.3)) / n as f64;
        anchors.push(Vector3::new(
            4.0 * angle.cos(),
            2.0 * angle.sin(),
            rng.uniform(2.8, 3.2),
        ));
        attachments.push(Vector3::new(
            rng.uniform(-0.3, 0.3),
            rng.uniform(-0.3, 0.3),
            rng.uniform(0.0, 0.5),
        ));
    }
    Robot::new(RobotSpec {
        name: format!("random-{n}"),
        anchors,
        attachments,
        mass: 40.0,
        center_of_mass: Vector3::new(0.0, 0.0, 0.1),
        tension_min: (0..n).map(|_| rng.uniform(0.0, 5.0)).collect(),
        tension_max: (0..n).map(|_| rng.uniform(150.0, 250.0)).collect(),
        gravity: Vector3::new(0.0, 0.0, -1.0),
        external_wrench: Vector6::zeros(),
        inertia: None,
        pulleys: Vec::new(),
        cables: None,
        body: None,
        obstacles: Vec::new(),
    })
    .unwrap()
}

/// A random pose inside the paper's Cartesian box, small rotations when `rotate`.
pub fn random_pose(rng: &mut Rng, rotate: bool) -> Pose {
    let p = Vector3::new(
        rng.uniform(-3.5, 3.5),
        rng.uniform(-1.4, 1.4),
        rng.uniform(0.2, 2.3),
    );
    if rotate {
        Pose::from_rpy(
            p,
            rng.uniform(-0.15, 0.15),
            rng.uniform(-0.15, 0.15),
            rng.uniform(-0.3, 0.3),
        )
    } else {
        Pose::at(p)
    }
}

/// The problem of `robot` at `pose` with the default tolerance.
pub fn problem(robot: &Robot, pose: &Pose) -> Problem {
    let w = wrench_matrix(robot, pose).unwrap();
    Problem::new(
        w,
        required_wrench(robot, pose),
        robot.tension_min(),
        robot.tension_max(),
        DEFAULT_TOLERANCE,
    )
    .unwrap()
}

/// The robots of the conformance suite with seeded poses: the paper robot and random robots
/// with 7, 8, 10 and 12 cables.
pub fn suite(poses_per_robot: usize) -> Vec<(Robot, Vec<Problem>)> {
    let mut rng = Rng(2024);
    let mut robots = vec![presets::scaled_cogiro()];
    for n in [7, 8, 10, 12] {
        robots.push(random_robot(n, &mut rng));
    }
    robots
        .into_iter()
        .enumerate()
        .map(|(k, robot)| {
            let problems = (0..poses_per_robot)
                .map(|_| problem(&robot, &random_pose(&mut rng, k > 0)))
                .collect();
            (robot, problems)
        })
        .collect()
}
