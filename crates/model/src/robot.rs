//! The robot description and its validation.

use crate::body::{Obstacle, PlatformBody};
use crate::cable::CableProperties;
use crate::inertia::Inertia;
use crate::pulley::Pulley;
use crate::ModelError;
use nalgebra::{Vector3, Vector6};

/// Everything needed to build a [`Robot`]; validated by [`Robot::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    /// Human-readable name.
    pub name: String,
    /// Cable exit points G_i in the world frame, one per cable.
    pub anchors: Vec<Vector3<f64>>,
    /// Attachment points M_i⁰ in the platform frame, one per cable.
    pub attachments: Vec<Vector3<f64>>,
    /// Platform (plus payload) mass.
    pub mass: f64,
    /// Centre of mass in the platform frame, relative to P.
    pub center_of_mass: Vector3<f64>,
    /// Per-cable lower tension limits.
    pub tension_min: Vec<f64>,
    /// Per-cable upper tension limits.
    pub tension_max: Vec<f64>,
    /// Gravity acceleration vector in the world frame (`[0, 0, -1]` for kilogram-force units).
    pub gravity: Vector3<f64>,
    /// Additional external wrench applied at P (force; moment), world frame.
    pub external_wrench: Vector6<f64>,
    /// The platform's inertia, for trajectories' dynamic wrench; `None`: static wrenches only.
    pub inertia: Option<Inertia>,
    /// Swivel pulleys at the anchors, one entry per cable (`None`: a fixed exit point), or
    /// empty when every cable leaves from a fixed point. The anchor is then the point where
    /// the cable meets its pulley, on the swivel axis ([`crate::pulley`]).
    pub pulleys: Vec<Option<Pulley>>,
    /// The cables' mass, stiffness and tension floor (`None`: ideal cables, massless, rigid
    /// and straight; nothing of [`crate::physics`] is computed).
    pub cables: Option<CableProperties>,
    /// The platform's solid body, platform frame (`None`: cables are checked against each
    /// other only); every attachment point lies on its surface.
    pub body: Option<PlatformBody>,
    /// Boxes of the environment the cables must clear, world frame.
    pub obstacles: Vec<Obstacle>,
}

/// A validated cable-driven parallel robot. Construct with [`Robot::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    spec: RobotSpec,
}

/// Largest magnitude of any physical input (coordinates, mass, limits, wrench components,
/// tolerances), in the user's units. Far beyond any robot, and small enough that every product
/// and sum the computation forms stays finite and exact to the precision the solvers need.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// The smallest load, relative to the tension limits, that the solvers resolve: below it the
/// required wrench is at the level of their tolerances and the answer is decided by rounding.
pub const MIN_RELATIVE_LOAD: f64 = 1e-6;

fn check_finite(what: impl FnOnce() -> String, value: f64) -> Result<(), ModelError> {
    if !value.is_finite() {
        Err(ModelError::NotFinite {
            what: what(),
            value,
        })
    } else if value.abs() > MAX_MAGNITUDE {
        Err(ModelError::OutOfRange {
            what: what(),
            value,
        })
    } else {
        Ok(())
    }
}

/// Checks the pulleys (none, or one entry per cable; radius positive, finite and at most the
/// frame's size `frame`, axis finite and non-zero) and normalizes their axes.
fn check_pulleys(pulleys: &mut [Option<Pulley>], n: usize, frame: f64) -> Result<(), ModelError> {
    if !pulleys.is_empty() && pulleys.len() != n {
        return Err(ModelError::LengthMismatch {
            what: "pulleys",
            got: pulleys.len(),
            expected: n,
        });
    }
    for (i, p) in pulleys.iter_mut().enumerate() {
        let Some(p) = p else { continue };
        let bad = |reason: String| ModelError::BadPulley {
            cable: i + 1,
            reason,
        };
        check_finite(|| format!("the pulley radius of cable {}", i + 1), p.radius)?;
        for k in 0..3 {
            check_finite(
                || format!("the pulley axis of cable {} (component {k})", i + 1),
                p.axis[k],
            )?;
        }
        if !(p.radius > 0.0) {
            return Err(bad(format!("radius {} must be > 0", p.radius)));
        }
        if frame > 0.0 && p.radius > frame {
            return Err(bad(format!(
                "radius {} is larger than the whole frame ({frame:.3} between its farthest anchors)",
                p.radius
            )));
        }
        let norm = p.axis.norm();
        if !(norm > 0.0) {
            return Err(bad("the swivel axis is the zero vector".into()));
        }
        p.axis /= norm;
    }
    Ok(())
}

/// Checks that every attachment point is on the platform body's surface and that every
/// obstacle is a box.
fn check_body_and_obstacles(spec: &RobotSpec) -> Result<(), ModelError> {
    if let Some(body) = &spec.body {
        for (i, a) in spec.attachments.iter().enumerate() {
            let outside = body.outside_by(a);
            if outside.abs() > body.tolerance() {
                return Err(ModelError::AttachmentOffBody {
                    cable: i + 1,
                    side: if outside > 0.0 { "outside" } else { "inside" },
                    distance: outside.abs(),
                });
            }
        }
    }
    for (k, obstacle) in spec.obstacles.iter().enumerate() {
        obstacle.validate(k)?;
    }
    Ok(())
}

/// Checks the pulleys (normalizing their axes) and the cable properties, which take fixed
/// exit points.
fn check_cables_and_pulleys(spec: &mut RobotSpec) -> Result<(), ModelError> {
    let n = spec.anchors.len();
    // The frame's size: the largest distance between two anchors (a pulley larger than the
    // whole frame is a unit mistake, not a pulley).
    let frame = spec
        .anchors
        .iter()
        .flat_map(|a| spec.anchors.iter().map(move |b| (a - b).norm()))
        .fold(0.0, f64::max);
    check_pulleys(&mut spec.pulleys, n, frame)?;
    if let Some(cables) = &spec.cables {
        cables.validate(n, MAX_MAGNITUDE)?;
        if let Some(i) = spec.pulleys.iter().position(Option::is_some) {
            return Err(ModelError::CablesOverPulleys(i + 1));
        }
    }
    Ok(())
}

impl Robot {
    /// Validates `spec`: equal list lengths, finite numbers, `f_min ≤ f_max`, mass ≥ 0.
    pub fn new(spec: RobotSpec) -> Result<Robot, ModelError> {
        let n = spec.anchors.len();
        if n == 0 {
            return Err(ModelError::NoCables);
        }
        for (what, got) in [
            ("attachments", spec.attachments.len()),
            ("tension_min", spec.tension_min.len()),
            ("tension_max", spec.tension_max.len()),
        ] {
            if got != n {
                return Err(ModelError::LengthMismatch {
                    what,
                    got,
                    expected: n,
                });
            }
        }
        const AXES: [char; 3] = ['x', 'y', 'z'];
        for (list, name) in [
            (&spec.anchors, "anchors"),
            (&spec.attachments, "attachments"),
        ] {
            for (i, point) in list.iter().enumerate() {
                for (k, value) in point.iter().enumerate() {
                    check_finite(|| format!("{name}[{}].{}", i + 1, AXES[k]), *value)?;
                }
            }
        }
        for i in 0..n {
            let (lo, hi) = (spec.tension_min[i], spec.tension_max[i]);
            check_finite(|| format!("tension_min[{}]", i + 1), lo)?;
            check_finite(|| format!("tension_max[{}]", i + 1), hi)?;
            if lo > hi {
                return Err(ModelError::InvertedLimits {
                    cable: i + 1,
                    min: lo,
                    max: hi,
                });
            }
        }
        check_finite(|| "mass".into(), spec.mass)?;
        if spec.mass < 0.0 {
            return Err(ModelError::NegativeMass(spec.mass));
        }
        for k in 0..3 {
            check_finite(
                || format!("center_of_mass.{}", AXES[k]),
                spec.center_of_mass[k],
            )?;
            check_finite(|| format!("gravity.{}", AXES[k]), spec.gravity[k])?;
        }
        for k in 0..6 {
            check_finite(|| format!("external_wrench[{k}]"), spec.external_wrench[k])?;
        }
        if let Some(inertia) = &spec.inertia {
            for (k, value) in inertia.tensor.iter().enumerate() {
                check_finite(
                    || format!("inertia.tensor[{}][{}]", k % 3 + 1, k / 3 + 1),
                    *value,
                )?;
            }
            inertia.validate()?;
        }
        let mut spec = spec;
        check_cables_and_pulleys(&mut spec)?;
        check_body_and_obstacles(&spec)?;
        let robot = Robot { spec };
        let (load, tensions) = (robot.load_scale(), robot.tension_scale());
        if load > 0.0 && load < MIN_RELATIVE_LOAD * tensions {
            return Err(ModelError::NegligibleLoad { load, tensions });
        }
        Ok(robot)
    }

    /// The size of the load the cables carry: the weight `mass · |gravity|` plus the norms of
    /// the external force and moment (0 for a massless, unloaded platform).
    pub fn load_scale(&self) -> f64 {
        let s = &self.spec;
        let force = s.external_wrench.fixed_rows::<3>(0).norm();
        let moment = s.external_wrench.fixed_rows::<3>(3).norm();
        s.mass * s.gravity.norm() + force + moment
    }

    /// The size of the tension limits: the largest `|f_min,i|` or `|f_max,i|`.
    pub fn tension_scale(&self) -> f64 {
        self.spec
            .tension_min
            .iter()
            .chain(&self.spec.tension_max)
            .fold(0.0, |acc: f64, v| acc.max(v.abs()))
    }

    /// The validated description.
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// Name of the robot.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// Number of cables n.
    pub fn cable_count(&self) -> usize {
        self.spec.anchors.len()
    }

    /// Degree of redundancy n − 6.
    pub fn redundancy(&self) -> isize {
        self.cable_count() as isize - 6
    }

    /// Lower tension limits.
    pub fn tension_min(&self) -> &[f64] {
        &self.spec.tension_min
    }

    /// Upper tension limits.
    pub fn tension_max(&self) -> &[f64] {
        &self.spec.tension_max
    }

    /// The cables' physical properties, if given.
    pub fn cables(&self) -> Option<&CableProperties> {
        self.spec.cables.as_ref()
    }

    /// The same robot under another display name.
    pub fn spec_with_name(&self, name: &str) -> Robot {
        let mut spec = self.spec.clone();
        spec.name = name.to_string();
        Robot { spec }
    }
}
