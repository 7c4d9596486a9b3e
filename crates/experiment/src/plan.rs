//! Loading an experiment file and expanding it into a [`Plan`].

use crate::grid::{axis_count, axis_values, Convention};
use crate::hull::{planned_hulls, Hull};
use crate::poses::Poses;
use crate::schema::{
    AngleRange, Axis, CablesSpec, DynamicsSpec, ExperimentFile, Finite, InertiaSpec,
    InterpolationSpec, Limits, Orientation, OrientationGrid, PlaneSpec, PoseSetSpec, Rates,
    RobotEntry, RobotFile, SeriesSpec, TensionFloorSpec, WaypointSpec, WrenchSetKind,
    WrenchSetSpec,
};
use crate::trajectory::{
    sample_circle, sample_count, sample_waypoints, Interpolation, Plane, Sampled, Waypoint,
};
use crate::ExperimentError;
use cablebench_model::{Motion, Pose, Pulley, Robot, RobotSpec, UnitQuaternion, Vector3, Vector6};
use cablebench_results::is_safe_name;
use cablebench_tda::{ParamMap, Settings, TensionDistribution, WrenchSet, DEFAULT_TOLERANCE};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest number of poses (over all robots and pose sets) a plan may hold. Grid poses are
/// computed from their index, never stored, and a run holds a batch at a time; what grows
/// with the count is the summary's per-pose output values (8 bytes per pose × method
/// declaring an output) and a shard's `tallies.json`. Run plans near the limit as shards.
pub const MAX_POSES: usize = 500_000_000;

/// The memory the stored poses of a plan (explicit lists and trajectory samples, with their
/// motions) may take: they are held for the whole run.
pub const MAX_STORED_BYTES: usize = 1 << 30;

/// Largest number of stored poses over the plan's pose sets: [`MAX_STORED_BYTES`] over the
/// memory of one sample (its pose and its motion), so that a plan within the limit never fails
/// to allocate on a machine with a few GB (20 million samples, the earlier limit, took 3 GB
/// and aborted under a 4 GB limit).
pub const MAX_STORED_POSES: usize = MAX_STORED_BYTES
    / (std::mem::size_of::<cablebench_model::Pose>()
        + std::mem::size_of::<cablebench_model::Motion>());

/// A robot ready to run.
#[derive(Debug, Clone)]
pub struct PlannedRobot {
    /// Identifier in result files.
    pub id: String,
    /// The validated robot, overrides applied.
    pub robot: Robot,
    /// The required set of external wrenches (each replaces the robot's `external_wrench`),
    /// when the experiment or the robot entry gives one.
    pub wrench_set: Option<WrenchSet>,
    /// Where the robot's numbers come from (its file's `source:`).
    pub source: Option<String>,
    /// The pose sets it is solved on, by name (`None`: every pose set of the plan).
    pub pose_sets: Option<Vec<String>>,
}

impl PlannedRobot {
    /// Whether this robot is solved on pose set `set`.
    pub fn runs(&self, set: &PoseSet) -> bool {
        self.pose_sets
            .as_ref()
            .is_none_or(|names| names.contains(&set.name))
    }
}

/// What a pose set is, for reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseSetKind {
    /// A 3-D grid.
    Box,
    /// A 2-D grid at height `z`.
    Slice {
        /// The height.
        z: f64,
    },
    /// Explicit poses.
    List,
    /// Samples of a trajectory, in time order.
    Trajectory,
}

/// What a trajectory pose set is, beyond its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryInfo {
    /// The trajectory's name in the experiment file: the pose sets of its rates share it.
    pub path: String,
    /// Samples per second.
    pub rate: f64,
    /// Whether samples require the Newton–Euler wrench (`dynamics: newton-euler`; robots
    /// without inertia data then get the static wrench).
    pub newton_euler: bool,
    /// Whether the methods that warm-start are also solved from their previous answer.
    pub warm_start: bool,
}

/// A named set of poses.
#[derive(Debug, Clone)]
pub struct PoseSet {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: PoseSetKind,
    /// Grid step, when the set is a grid with a step.
    pub step: Option<f64>,
    /// Grid convention, when a grid.
    pub convention: Option<Convention>,
    /// The poses, by index (a grid is computed, not stored).
    pub poses: Poses,
    /// Per pose, its motion: trajectories only, empty for other kinds.
    pub motions: Vec<Motion>,
    /// Orientations per position, for a box crossed with an orientation grid (its poses are
    /// then not one per grid cell); `None` for one orientation.
    pub orientations: Option<usize>,
    /// The trajectory this set samples, when it is one.
    pub trajectory: Option<TrajectoryInfo>,
}

/// A published value pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishedValue {
    /// Admissible percentage.
    pub percent: Option<f64>,
    /// μ.
    pub mu: Option<f64>,
}

/// Published reference values.
#[derive(Debug, Clone, PartialEq)]
pub struct Published {
    /// Source.
    pub source: String,
    /// Pose set they refer to.
    pub pose_set: String,
    /// Static workspace percentage.
    pub static_workspace: Option<f64>,
    /// By method id.
    pub methods: BTreeMap<String, PublishedValue>,
    /// The publication's names for groups of variants: (label, family, parameter values).
    pub series: Vec<(String, String, ParamMap)>,
    /// The publication's names for figures: `coverage`, `mu`, `slices`.
    pub figures: BTreeMap<String, String>,
}

/// An expanded experiment: robots × pose sets × methods.
#[derive(Debug)]
pub struct Plan {
    /// Experiment name.
    pub name: String,
    /// Description.
    pub description: String,
    /// The experiment file.
    pub source_path: PathBuf,
    /// Its exact text (hashed into the manifest).
    pub source_text: String,
    /// Robots.
    pub robots: Vec<PlannedRobot>,
    /// Pose sets.
    pub pose_sets: Vec<PoseSet>,
    /// The hulls by ray bisection (pose sets of kind `hull`, which hold no poses: the runner
    /// makes them), each run on the robots that run its box.
    pub hulls: Vec<Hull>,
    /// Method variants: those of the families that always run (the static-workspace test)
    /// first, then the file's in file order; ids unique.
    pub methods: Vec<Box<dyn TensionDistribution>>,
    /// Admissibility tolerance.
    pub tolerance: f64,
    /// Solver settings: the defaults with the experiment's `settings:` applied.
    pub settings: Settings,
    /// Published values.
    pub published: Option<Published>,
    /// Discussion text for the report.
    pub discussion: Option<String>,
    /// The recommendation's criteria by name, in order (empty: the report's default).
    pub recommend: Vec<String>,
    /// What each pose keeps in the results folder.
    pub outputs: cablebench_results::Outputs,
}

impl Plan {
    /// Total number of poses over robots and pose sets.
    pub fn pose_count(&self) -> usize {
        self.blocks().map(|(_, set)| set.poses.len()).sum()
    }

    /// Every robot × pose set the plan solves, in plan order (robot-major): each robot with
    /// the pose sets it runs ([`PlannedRobot::runs`]).
    pub fn blocks(&self) -> impl Iterator<Item = (&PlannedRobot, &PoseSet)> {
        self.robots.iter().flat_map(move |r| {
            self.pose_sets
                .iter()
                .filter(move |set| r.runs(set))
                .map(move |set| (r, set))
        })
    }

    /// This plan restricted to the robots, pose sets and methods named (an empty list keeps
    /// all of that kind; the always-run methods always stay), in the plan's order: for timing part of an experiment. A name the
    /// plan does not hold is an error naming the valid ones.
    pub fn restricted(
        mut self,
        robots: &[String],
        pose_sets: &[String],
        methods: &[String],
    ) -> Result<Plan, ExperimentError> {
        let check = |kind: &str, wanted: &[String], have: Vec<String>| match wanted
            .iter()
            .find(|w| !have.contains(w))
        {
            Some(unknown) => Err(ExperimentError::at(
                &self.source_path,
                None,
                format!(
                    "no {kind} `{unknown}` in this experiment; it has: {}",
                    have.join(", ")
                ),
            )),
            None => Ok(()),
        };
        check(
            "robot",
            robots,
            self.robots.iter().map(|r| r.id.clone()).collect(),
        )?;
        check(
            "pose set",
            pose_sets,
            self.pose_sets
                .iter()
                .map(|p| p.name.clone())
                .chain(self.hulls.iter().map(|h| h.name.clone()))
                .collect(),
        )?;
        check(
            "method",
            methods,
            self.methods.iter().map(|m| m.id().to_string()).collect(),
        )?;
        let keep =
            |wanted: &[String], name: &str| wanted.is_empty() || wanted.iter().any(|w| w == name);
        self.robots.retain(|r| keep(robots, &r.id));
        self.pose_sets.retain(|p| keep(pose_sets, &p.name));
        self.hulls.retain(|h| keep(pose_sets, &h.name));
        // The always-run methods stay: every run computes the reference workspace.
        self.methods
            .retain(|m| keep(methods, m.id()) || cablebench_tda::runs_always(m.meta()));
        Ok(self)
    }
}

/// The robot's pulleys as the model takes them: none, one per cable.
fn pulleys(spec: Option<&crate::schema::PulleysSpec>, n: usize) -> Vec<Option<Pulley>> {
    use crate::schema::{PulleySpec, PulleysSpec};
    let one = |p: &PulleySpec| Pulley {
        radius: p.radius.0,
        axis: Vector3::new(p.axis[0].0, p.axis[1].0, p.axis[2].0),
    };
    match spec {
        None => Vec::new(),
        Some(PulleysSpec::All(p)) => vec![Some(one(p)); n],
        Some(PulleysSpec::PerCable(list)) => list.iter().map(|p| p.as_ref().map(one)).collect(),
    }
}

/// The whole document's YAML syntax, checked before any value is read: values are read as
/// the document streams, so a wrong value ahead of a syntax error (an unclosed `{` makes the
/// next line part of a number) would otherwise be reported instead of it.
fn well_formed(text: &str) -> Result<(), serde_yaml::Error> {
    serde_yaml::from_str::<serde::de::IgnoredAny>(text).map(|_| ())
}

/// Reads, validates and expands an experiment file.
pub fn load(path: &Path) -> Result<Plan, ExperimentError> {
    let text = read(path, path, None)?;
    well_formed(&text).map_err(|e| ExperimentError::from_yaml(path, &e))?;
    let file: ExperimentFile =
        serde_yaml::from_str(&text).map_err(|e| ExperimentError::from_yaml(path, &e))?;
    let base = path.parent().unwrap_or(Path::new("."));
    if !is_safe_name(&file.name) {
        return Err(ExperimentError::near(path, &text, "name:", format!("experiment name `{}` must be 1 to 100 letters, digits, `-`, `_` or `.`, not starting with `.` (it names the results folder)", quoted(&file.name))));
    }
    if file.robots.is_empty() || file.pose_sets.is_empty() || file.methods.is_empty() {
        return Err(ExperimentError::at(
            path,
            None,
            "an experiment needs at least one robot, one pose set and one method",
        ));
    }
    let mut robots = planned_robots(path, &text, base, &file)?;
    // Count every pose arithmetically before building any: a tiny step must be an error, not
    // an allocation of gigabytes.
    check_pose_count(path, &text, &file.pose_sets, robots.len())?;
    let pose_sets = planned_pose_sets(path, &text, &file)?;
    restrict_pose_sets(path, &text, &file, &mut robots, &pose_sets)?;
    let hulls = hulls(path, &text, &file, &pose_sets, &robots)?;
    let tolerance = file.tolerance.unwrap_or(DEFAULT_TOLERANCE);
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance <= cablebench_model::MAX_MAGNITUDE) {
        return Err(ExperimentError::near(
            path,
            &text,
            "tolerance:",
            format!(
                "`tolerance` must be a finite number > 0 and at most 1e9, found {}",
                crate::schema::shown(tolerance)
            ),
        ));
    }
    check_tolerance(path, &text, tolerance, &robots)?;
    let settings = settings(path, &text, &file)?;
    let methods = methods(path, &text, &file, &robots)?;
    let published = published(path, &text, &file, &pose_sets, &methods)?;
    let recommend = recommend_criteria(path, &text, &file)?;
    Ok(Plan {
        name: file.name.clone(),
        description: file.description.clone(),
        source_path: path.to_path_buf(),
        source_text: text,
        robots,
        pose_sets,
        hulls,
        methods,
        tolerance,
        settings,
        published,
        discussion: file.discussion.clone(),
        recommend,
        outputs: file.outputs.resolve(),
    })
}

/// The recommendation's criteria: each at most once, at least one when `recommend:` is given.
fn recommend_criteria(
    path: &Path,
    text: &str,
    file: &ExperimentFile,
) -> Result<Vec<String>, ExperimentError> {
    let Some(spec) = &file.recommend else {
        return Ok(Vec::new());
    };
    let fail = |m: String| ExperimentError::near(path, text, "recommend:", m);
    if spec.criteria.is_empty() {
        return Err(fail("`recommend: criteria` is empty; name at least one of coverage, balance, time, continuity, or leave `recommend` out".into()));
    }
    let mut names: Vec<String> = Vec::new();
    for c in &spec.criteria {
        if names.iter().any(|n| n == c.as_str()) {
            return Err(fail(format!(
                "`recommend: criteria` names `{}` twice",
                c.as_str()
            )));
        }
        names.push(c.as_str().to_string());
    }
    Ok(names)
}

/// The robot of the file at `path` as an experiment entry `{id: robot, file: PATH}` reads it
/// (relative paths from the working directory), with every check of [`load`].
pub(crate) fn robot_of_file(path: &Path) -> Result<Robot, ExperimentError> {
    let mut entry = serde_yaml::Mapping::new();
    entry.insert("id".into(), "robot".into());
    entry.insert("file".into(), path.to_string_lossy().to_string().into());
    let entry: RobotEntry = serde_yaml::from_value(serde_yaml::Value::Mapping(entry))
        .map_err(|e| ExperimentError::at(path, None, e.to_string()))?;
    Ok(robot(path, "", Path::new(""), &entry)?.robot)
}

/// The experiment's hulls, checked against its pose sets and the robots that run each one's box.
fn hulls(
    path: &Path,
    text: &str,
    file: &ExperimentFile,
    pose_sets: &[PoseSet],
    robots: &[PlannedRobot],
) -> Result<Vec<Hull>, ExperimentError> {
    let names: Vec<&str> = pose_sets.iter().map(|s| s.name.as_str()).collect();
    let boxes: Vec<(&str, &Poses)> = pose_sets
        .iter()
        .filter(|s| s.kind == PoseSetKind::Box)
        .map(|s| (s.name.as_str(), &s.poses))
        .collect();
    let frames = |within: &str| {
        robots
            .iter()
            .filter(|r| pose_sets.iter().any(|s| s.name == within && r.runs(s)))
            .map(|r| (r.id.as_str(), r.robot.spec().anchors.as_slice()))
            .collect()
    };
    planned_hulls(path, text, &file.pose_sets, &names, &boxes, frames)
}

/// The experiment's robots, each checked and built, with its wrench set.
fn planned_robots(
    path: &Path,
    text: &str,
    base: &Path,
    file: &ExperimentFile,
) -> Result<Vec<PlannedRobot>, ExperimentError> {
    let mut robots = Vec::new();
    for entry in &file.robots {
        if !is_safe_name(&entry.id) {
            return Err(ExperimentError::near(path, text, &format!("id: {}", entry.id), format!("robot id `{}` must be 1 to 100 letters, digits, `-`, `_` or `.`, not starting with `.` (it names report files)", quoted(&entry.id))));
        }
        if robots.iter().any(|r: &PlannedRobot| r.id == entry.id) {
            return Err(ExperimentError::near(
                path,
                text,
                &format!("id: {}", entry.id),
                format!("robot id `{}` is used twice", entry.id),
            ));
        }
        let mut planned = robot(path, text, base, entry)?;
        if let Some(set) = entry.wrench_set.as_ref().or(file.wrench_set.as_ref()) {
            let external = planned.robot.spec().external_wrench;
            planned.wrench_set = Some(wrench_set(path, text, set, &external)?);
        }
        robots.push(planned);
    }
    Ok(robots)
}

/// Resolves each robot entry's `pose_sets:` to the plan's pose sets (a trajectory's name
/// stands for every rate of it); a name no pose set has is an error naming the valid ones.
fn restrict_pose_sets(
    path: &Path,
    text: &str,
    file: &ExperimentFile,
    robots: &mut [PlannedRobot],
    pose_sets: &[PoseSet],
) -> Result<(), ExperimentError> {
    for (entry, planned) in file.robots.iter().zip(robots.iter_mut()) {
        let Some(names) = &entry.pose_sets else {
            continue;
        };
        let mut kept = Vec::new();
        for name in names {
            let matching: Vec<&PoseSet> = pose_sets
                .iter()
                .filter(|s| {
                    s.name == *name || s.trajectory.as_ref().is_some_and(|t| t.path == *name)
                })
                .collect();
            if matching.is_empty() {
                let valid: Vec<&str> = pose_sets.iter().map(|s| s.name.as_str()).collect();
                return Err(ExperimentError::near(
                    path,
                    text,
                    &format!("id: {}", entry.id),
                    format!(
                        "robot `{}`: `pose_sets` names `{name}`, which is no pose set of this experiment (valid: {})",
                        entry.id,
                        valid.join(", ")
                    ),
                ));
            }
            kept.extend(matching.into_iter().map(|s| s.name.clone()));
        }
        if kept.is_empty() {
            return Err(ExperimentError::near(
                path,
                text,
                &format!("id: {}", entry.id),
                format!(
                    "robot `{}`: `pose_sets` is empty; leave it out to solve every pose set",
                    entry.id
                ),
            ));
        }
        planned.pose_sets = Some(kept);
    }
    Ok(())
}

/// The experiment's pose sets, each trajectory expanded into one set per rate.
fn planned_pose_sets(
    path: &Path,
    text: &str,
    file: &ExperimentFile,
) -> Result<Vec<PoseSet>, ExperimentError> {
    let mut pose_sets = Vec::new();
    for spec in &file.pose_sets {
        let name = spec.name();
        if !is_safe_name(name) {
            return Err(ExperimentError::near(path, text, &format!("name: {name}"), format!("pose set name `{}` must be 1 to 100 letters, digits, `-`, `_` or `.`, not starting with `.` (it names report files)", quoted(name))));
        }
        if matches!(spec, PoseSetSpec::Hull { .. }) {
            // Its poses depend on the answers: see `planned_hulls`.
            continue;
        }
        for set in expand_pose_set(path, text, spec)? {
            if pose_sets.iter().any(|s: &PoseSet| s.name == set.name) {
                return Err(ExperimentError::near(
                    path,
                    text,
                    &format!("name: {name}"),
                    format!("pose set `{}` is defined twice", set.name),
                ));
            }
            pose_sets.push(set);
        }
    }
    Ok(pose_sets)
}

/// Largest admissibility tolerance relative to a robot's load (or, for an unloaded robot, its
/// tension limits): a larger one would decide admissibility by itself.
const MAX_RELATIVE_TOLERANCE: f64 = 1e-3;

/// Refuses a tolerance that is not small against every robot's load.
fn check_tolerance(
    path: &Path,
    text: &str,
    tolerance: f64,
    robots: &[PlannedRobot],
) -> Result<(), ExperimentError> {
    for r in robots {
        let load = r.robot.load_scale();
        let (scale, what) = if load > 0.0 {
            (load, "load (weight plus external wrench)")
        } else {
            (r.robot.tension_scale(), "tension limits")
        };
        if scale > 0.0 && tolerance > MAX_RELATIVE_TOLERANCE * scale {
            let needle = if text.contains("tolerance:") {
                "tolerance:".to_string()
            } else {
                format!("id: {}", r.id)
            };
            return Err(ExperimentError::near(
                path,
                text,
                &needle,
                format!(
                    "the admissibility tolerance {tolerance:e} is not small against robot `{}`'s {what} ({scale:e}): it must be at most 1e-3 of it ({:e})",
                    r.id,
                    MAX_RELATIVE_TOLERANCE * scale
                ),
            ));
        }
    }
    Ok(())
}

/// The default settings with the file's `settings:` applied, each checked by name and domain.
fn settings(path: &Path, text: &str, file: &ExperimentFile) -> Result<Settings, ExperimentError> {
    let mut settings = Settings::default();
    for (name, &value) in &file.settings {
        settings
            .set(name, value)
            .map_err(|e| ExperimentError::near(path, text, &format!("{name}:"), e.to_string()))?;
    }
    Ok(settings)
}

/// The method variants of a plan: those of the families that always run (the static-workspace
/// test, first), then those of `file`, expanded and validated against the robots.
fn methods(
    path: &Path,
    text: &str,
    file: &ExperimentFile,
    robots: &[PlannedRobot],
) -> Result<Vec<Box<dyn TensionDistribution>>, ExperimentError> {
    let mut methods: Vec<Box<dyn TensionDistribution>> = Vec::new();
    for fam in cablebench_tda::always_run() {
        let m = fam
            .build(&Default::default())
            .map_err(|e| ExperimentError::near(path, text, "methods:", e.to_string()))?;
        methods.push(m);
    }
    for entry in &file.methods {
        let fam = cablebench_tda::family(&entry.family)
            .map_err(|e| ExperimentError::near(path, text, &entry.family, e.to_string()))?;
        if fam.always_runs() {
            return Err(ExperimentError::near(
                path,
                text,
                &entry.family,
                format!(
                    "`{}` always runs (it is the reference workspace of every run): remove it from `methods:`",
                    entry.family
                ),
            ));
        }
        for params in &entry.variants {
            let m = fam
                .build(params)
                .map_err(|e| ExperimentError::near(path, text, &entry.family, e.to_string()))?;
            // A method runs on the robots it supports (its rows on the others are
            // `unsupported`); one that supports none of them is a mistake.
            if let Some(Err(why)) = robots
                .iter()
                .map(|r| cablebench_tda::runs_on(m.as_ref(), &r.robot))
                .reduce(|a, b| if a.is_ok() { a } else { b })
            {
                let names: Vec<&str> = robots.iter().map(|r| r.id.as_str()).collect();
                return Err(ExperimentError::near(
                    path,
                    text,
                    &entry.family,
                    format!(
                        "method `{}` cannot run on any robot of this experiment ({}): {why}",
                        m.id(),
                        names.join(", ")
                    ),
                ));
            }
            if methods.iter().any(|x| x.id() == m.id()) {
                return Err(ExperimentError::near(
                    path,
                    text,
                    &entry.family,
                    format!("method `{}` is listed twice", m.id()),
                ));
            }
            methods.push(m);
        }
    }
    Ok(methods)
}

/// The `published:` block of `file`, checked against the plan's pose sets and methods.
fn published(
    path: &Path,
    text: &str,
    file: &ExperimentFile,
    pose_sets: &[PoseSet],
    methods: &[Box<dyn TensionDistribution>],
) -> Result<Option<Published>, ExperimentError> {
    Ok(match &file.published {
        None => None,
        Some(p) => {
            if !pose_sets.iter().any(|s| s.name == p.pose_set) {
                return Err(ExperimentError::near(
                    path,
                    text,
                    "pose_set:",
                    format!(
                        "published values refer to pose set `{}`, which is not defined",
                        p.pose_set
                    ),
                ));
            }
            for id in p.methods.keys() {
                if !methods.iter().any(|m| m.id() == id) {
                    return Err(ExperimentError::near(
                        path,
                        text,
                        id,
                        format!(
                            "published value for `{id}`, which is not a method of this experiment"
                        ),
                    ));
                }
            }
            let series = published_series(path, text, &p.series, methods)?;
            let figures = [
                ("coverage", &p.figures.coverage),
                ("mu", &p.figures.mu),
                ("slices", &p.figures.slices),
            ]
            .into_iter()
            .filter_map(|(k, v)| v.clone().map(|v| (k.to_string(), v)))
            .collect();
            Some(Published {
                series,
                figures,
                source: p.source.clone(),
                pose_set: p.pose_set.clone(),
                static_workspace: p.static_workspace.map(|f| f.0),
                methods: p
                    .methods
                    .iter()
                    .map(|(k, v)| {
                        (
                            k.clone(),
                            PublishedValue {
                                percent: v.percent.map(|f| f.0),
                                mu: v.mu.map(|f| f.0),
                            },
                        )
                    })
                    .collect(),
            })
        }
    })
}

/// The published series labels, each checked to match at least one method.
fn published_series(
    path: &Path,
    text: &str,
    specs: &[SeriesSpec],
    methods: &[Box<dyn TensionDistribution>],
) -> Result<Vec<(String, String, ParamMap)>, ExperimentError> {
    let mut out = Vec::new();
    for spec in specs {
        let params: ParamMap = spec
            .params
            .iter()
            .map(|(k, v)| (k.clone(), v.0.clone()))
            .collect();
        let matches = methods.iter().any(|m| {
            let meta = m.meta();
            meta.family.name == spec.family
                && params.iter().all(|(k, v)| {
                    meta.value(k)
                        .is_some_and(|x| match (x.as_number(), v.as_number()) {
                            (Some(a), Some(b)) => a == b,
                            _ => x == v,
                        })
                })
        });
        if !matches {
            return Err(ExperimentError::near(
                path,
                text,
                &spec.label,
                format!(
                    "published series `{}` matches no method of this experiment (family `{}` with {})",
                    spec.label,
                    spec.family,
                    if params.is_empty() {
                        "any parameters".to_string()
                    } else {
                        params
                            .iter()
                            .map(|(k, v)| format!("{k} = {v}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                ),
            ));
        }
        out.push((spec.label.clone(), spec.family.clone(), params));
    }
    Ok(out)
}

/// Largest experiment or robot file read: far above any real one (the paper's is 3 KB), and
/// small enough that a wrong path (a device, a data file) fails at once.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

fn read(
    path: &Path,
    referenced_from: &Path,
    from_text: Option<&(String, String)>,
) -> Result<String, ExperimentError> {
    // Checked before opening: a FIFO would block the open, a device would never end.
    let refuse = |why: String| match from_text {
        Some((text, needle)) => ExperimentError::near(
            referenced_from,
            text,
            needle,
            format!("cannot read robot file `{}`: {why}", path.display()),
        ),
        None => ExperimentError::at(path, None, format!("cannot read the file: {why}")),
    };
    if let Ok(meta) = std::fs::metadata(path) {
        if !meta.is_file() {
            return Err(refuse("not a regular file".into()));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(refuse(format!(
                "{} bytes, more than the {MAX_FILE_BYTES} an experiment or robot file may have",
                meta.len()
            )));
        }
    }
    let text = std::fs::read_to_string(path).map_err(|e| match from_text {
        Some((text, needle)) => ExperimentError::near(
            referenced_from,
            text,
            needle,
            format!("cannot read robot file `{}`: {e}", path.display()),
        ),
        None => ExperimentError::at(path, None, format!("cannot read the file: {e}")),
    })?;
    // A UTF-8 byte-order mark (some Windows editors write one) is not part of the document:
    // left in, it made the first key unknown or a second document. Editors do not count it,
    // so lines and columns are unchanged without it.
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

fn v3(p: &[Finite; 3]) -> Vector3<f64> {
    Vector3::new(p[0].0, p[1].0, p[2].0)
}

fn robot(
    path: &Path,
    text: &str,
    base: &Path,
    entry: &RobotEntry,
) -> Result<PlannedRobot, ExperimentError> {
    let (file, file_path, file_text) = robot_file(path, text, base, entry)?;
    let n = file.anchors.len();
    if n < 6 {
        return Err(ExperimentError::near(&file_path, &file_text, "anchors", format!("robot `{}` has {n} cables, fewer than the 6 degrees of freedom of a spatial platform", entry.id)));
    }
    let limits = |l: &Limits, what: &str, src: &Path, src_text: &str| {
        l.expand(n).ok_or_else(|| {
            ExperimentError::near(
                src,
                src_text,
                what,
                format!("`{what}` must have one entry per cable ({n})"),
            )
        })
    };
    let mut tension_min = limits(&file.tension_min, "tension_min", &file_path, &file_text)?;
    let mut tension_max = limits(&file.tension_max, "tension_max", &file_path, &file_text)?;
    if let Some(l) = &entry.tension_min {
        tension_min = limits(l, "tension_min", path, text)?;
    }
    if let Some(l) = &entry.tension_max {
        tension_max = limits(l, "tension_max", path, text)?;
    }
    let wrench = entry
        .external_wrench
        .or(file.external_wrench)
        .map_or(Vector6::zeros(), |w| {
            Vector6::from_iterator(w.iter().map(|f| f.0))
        });
    let (body, obstacles) = solids(entry, &file, (path, text), (&file_path, &file_text))?;
    let spec = RobotSpec {
        name: file.name.clone(),
        anchors: file.anchors.iter().map(v3).collect(),
        attachments: file.attachments.iter().map(v3).collect(),
        mass: entry.mass.unwrap_or(file.mass).0,
        center_of_mass: file.center_of_mass.as_ref().map_or(Vector3::zeros(), v3),
        tension_min,
        tension_max,
        gravity: file
            .gravity
            .as_ref()
            .map_or(Vector3::new(0.0, 0.0, -1.0), v3),
        external_wrench: wrench,
        inertia: match &entry.inertia {
            Some(spec) => inertia(spec, path, text)?,
            None => match &file.inertia {
                Some(spec) => inertia(spec, &file_path, &file_text)?,
                None => None,
            },
        },
        pulleys: pulleys(file.pulleys.as_ref(), n),
        cables: match (&entry.cables, &file.cables) {
            (Some(spec), _) => Some(cables(spec, n, path, text)?),
            (None, Some(spec)) => Some(cables(spec, n, &file_path, &file_text)?),
            (None, None) => None,
        },
        body,
        obstacles,
    };
    let robot = Robot::new(spec)
        .map_err(|e| robot_error(e, (path, text), (&file_path, &file_text), entry))?;
    Ok(PlannedRobot {
        id: entry.id.clone(),
        robot,
        wrench_set: None,
        source: file.source.clone(),
        pose_sets: None,
    })
}

/// The platform body and the obstacles of robot `entry`: the entry's (in the experiment) or
/// else the robot file's.
fn solids(
    entry: &RobotEntry,
    file: &RobotFile,
    experiment: (&Path, &str),
    robot_file: (&Path, &str),
) -> Result<
    (
        Option<cablebench_model::PlatformBody>,
        Vec<cablebench_model::Obstacle>,
    ),
    ExperimentError,
> {
    let body = match (&entry.platform_body, &file.platform_body) {
        (Some(vertices), _) => platform_body(vertices, experiment.0, experiment.1, &entry.id)?,
        (None, Some(vertices)) => platform_body(vertices, robot_file.0, robot_file.1, &entry.id)?,
        (None, None) => None,
    };
    let obstacles = entry
        .obstacles
        .as_ref()
        .or(file.obstacles.as_ref())
        .into_iter()
        .flatten()
        .map(|o| cablebench_model::Obstacle {
            min: v3(&o.min),
            max: v3(&o.max),
        })
        .collect();
    Ok((body, obstacles))
}

/// A platform body (of the robot file or the robot entry, in `text` of `path`), its hull
/// computed; refusals located at its field.
fn platform_body(
    vertices: &[[Finite; 3]],
    path: &Path,
    text: &str,
    id: &str,
) -> Result<Option<cablebench_model::PlatformBody>, ExperimentError> {
    cablebench_model::PlatformBody::new(vertices.iter().map(v3).collect())
        .map(Some)
        .map_err(|e| {
            ExperimentError::near(path, text, "platform_body:", format!("robot `{id}`: {e}"))
        })
}

/// The robot file of `entry` (`file`, read relative to `base`, or `inline`), with the path and
/// text its errors are reported in.
fn robot_file(
    path: &Path,
    text: &str,
    base: &Path,
    entry: &RobotEntry,
) -> Result<(RobotFile, PathBuf, String), ExperimentError> {
    match (&entry.file, &entry.inline) {
        (Some(f), None) => {
            let p = base.join(f);
            let t = read(&p, path, Some(&(text.to_string(), f.clone())))?;
            well_formed(&t).map_err(|e| ExperimentError::from_yaml_document(&p, &t, &e))?;
            let parsed: RobotFile =
                crate::schema::read_robot(serde_yaml::Deserializer::from_str(&t))
                    .map_err(|e| ExperimentError::from_yaml_document(&p, &t, &e))?;
            Ok((parsed, p, t))
        }
        (None, Some(inline)) => Ok((inline.clone(), path.to_path_buf(), text.to_string())),
        _ => Err(ExperimentError::near(
            path,
            text,
            &format!("id: {}", entry.id),
            format!(
                "robot `{}` needs exactly one of `file` or `inline`",
                entry.id
            ),
        )),
    }
}

/// The model's refusal of robot `entry`, reported at the field it concerns: in the experiment
/// (`experiment`: path and text) when the entry overrides that value, else in the robot file.
fn robot_error(
    e: cablebench_model::ModelError,
    experiment: (&Path, &str),
    robot_file: (&Path, &str),
    entry: &RobotEntry,
) -> ExperimentError {
    use cablebench_model::ModelError as M;
    let needle = match &e {
        M::InvertedLimits { .. } => "tension_min",
        M::NegativeMass(_) | M::NegligibleLoad { .. } => "mass:",
        M::LengthMismatch { what, .. } => what,
        M::BadInertia(_) => "inertia:",
        M::BadPulley { .. } => "pulleys:",
        M::BadCable { .. } | M::CablesOverPulleys(_) => "cables:",
        M::BadBody(_) | M::AttachmentOffBody { .. } => "platform_body:",
        M::BadObstacle { .. } => "obstacles:",
        _ => "anchors",
    };
    // A value the experiment overrides is reported where the experiment gives it.
    let overridden = match needle {
        "mass:" => entry.mass.is_some(),
        "inertia:" => entry.inertia.is_some(),
        "cables:" => entry.cables.is_some(),
        "platform_body:" => entry.platform_body.is_some(),
        "obstacles:" => entry.obstacles.is_some(),
        "tension_min" => entry.tension_min.is_some() || entry.tension_max.is_some(),
        _ => false,
    };
    let (src, src_text) = if overridden { experiment } else { robot_file };
    ExperimentError::near(src, src_text, needle, format!("robot `{}`: {e}", entry.id))
}

/// A cables block (of the robot file or the robot entry, in `text` of `path`) for `n` cables.
fn cables(
    spec: &CablesSpec,
    n: usize,
    path: &Path,
    text: &str,
) -> Result<cablebench_model::CableProperties, ExperimentError> {
    let per_cable = |l: &Limits, what: &str| {
        l.expand(n).ok_or_else(|| {
            ExperimentError::near(
                path,
                text,
                "cables:",
                format!("`cables.{what}` must have one entry per cable ({n})"),
            )
        })
    };
    let floor = spec.tension_min_from.unwrap_or(TensionFloorSpec {
        max_sag: None,
        min_frequency: None,
    });
    Ok(cablebench_model::CableProperties {
        density: per_cable(&spec.density, "density")?,
        axial_stiffness: per_cable(&spec.axial_stiffness, "axial_stiffness")?,
        diameter: spec
            .diameter
            .as_ref()
            .map(|d| per_cable(d, "diameter"))
            .transpose()?,
        gravity_acceleration: spec
            .gravity_acceleration
            .map_or(cablebench_model::STANDARD_GRAVITY, |g| g.0),
        sag_bound: spec.sag_bound.map(|b| b.0),
        tension_floor: cablebench_model::TensionFloor {
            max_sag: floor.max_sag.map(|b| b.0),
            min_frequency: floor.min_frequency.map(|b| b.0),
        },
        stiffness_bound: spec
            .stiffness_bound
            .map(|b| cablebench_model::StiffnessBound {
                translation: b.translation.map(|v| v.0),
                rotation: b.rotation.map(|v| v.0),
            }),
    })
}

/// An inertia block (of the robot file or the robot entry, in `text` of `path`).
fn inertia(
    spec: &InertiaSpec,
    path: &Path,
    text: &str,
) -> Result<Option<cablebench_model::Inertia>, ExperimentError> {
    let tensor = match (&spec.tensor, &spec.diagonal) {
        (Some(rows), None) => cablebench_model::Matrix3::from_fn(|i, j| rows[i][j].0),
        (None, Some(d)) => {
            cablebench_model::Matrix3::from_diagonal(&Vector3::new(d[0].0, d[1].0, d[2].0))
        }
        _ => {
            return Err(ExperimentError::near(
                path,
                text,
                "inertia:",
                "`inertia` needs exactly one of `tensor` (three rows of three) and `diagonal` (three principal moments)",
            ))
        }
    };
    Ok(Some(cablebench_model::Inertia {
        tensor,
        gravity_acceleration: spec
            .gravity_acceleration
            .map_or(cablebench_model::STANDARD_GRAVITY, |g| g.0),
    }))
}

/// The wrench set of `spec` for a robot whose external wrench is `external`.
fn wrench_set(
    path: &Path,
    text: &str,
    spec: &WrenchSetSpec,
    external: &Vector6<f64>,
) -> Result<WrenchSet, ExperimentError> {
    let refused = |e: cablebench_tda::ProblemError| {
        ExperimentError::near(path, text, "wrench_set:", format!("wrench set: {e}"))
    };
    let misplaced = |field: &str, kind: &str| {
        ExperimentError::near(
            path,
            text,
            &format!("{field}:"),
            format!("`{field}` does not belong to a wrench set of kind `{kind}`"),
        )
    };
    match spec.kind {
        WrenchSetKind::Box => {
            if spec.wrenches.is_some() {
                return Err(misplaced("wrenches", "box"));
            }
            let Some(half_widths) = &spec.half_widths else {
                return Err(ExperimentError::near(
                    path,
                    text,
                    "wrench_set:",
                    "a wrench set of kind `box` needs `half_widths` (six numbers >= 0)",
                ));
            };
            if let Some(k) = half_widths.iter().position(|h| h.0 < 0.0) {
                return Err(ExperimentError::near(
                    path,
                    text,
                    "half_widths",
                    format!(
                        "`half_widths` must be >= 0; component {} is {}",
                        k + 1,
                        half_widths[k].0
                    ),
                ));
            }
            let c = spec
                .center
                .as_ref()
                .map_or(*external, |c| Vector6::from_fn(|i, _| c[i].0));
            WrenchSet::cuboid(c, Vector6::from_fn(|i, _| half_widths[i].0)).map_err(refused)
        }
        WrenchSetKind::Points => {
            if spec.center.is_some() {
                return Err(misplaced("center", "points"));
            }
            if spec.half_widths.is_some() {
                return Err(misplaced("half_widths", "points"));
            }
            let wrenches = spec.wrenches.as_deref().unwrap_or_default();
            if wrenches.is_empty() {
                return Err(ExperimentError::near(
                    path,
                    text,
                    if spec.wrenches.is_some() {
                        "wrenches"
                    } else {
                        "wrench_set:"
                    },
                    "`wrenches` must list at least one wrench",
                ));
            }
            let wrenches = wrenches.iter().map(|w| Vector6::from_fn(|i, _| w[i].0));
            WrenchSet::points(wrenches.collect()).map_err(refused)
        }
    }
}

fn orientation(
    path: &Path,
    text: &str,
    o: Option<&Orientation>,
    name: &str,
) -> Result<UnitQuaternion<f64>, ExperimentError> {
    quaternion_of(
        path,
        text,
        o.and_then(|o| o.rpy_deg),
        o.and_then(|o| o.quaternion),
        name,
    )
}

fn quaternion_of(
    path: &Path,
    text: &str,
    rpy: Option<[Finite; 3]>,
    q: Option<[Finite; 4]>,
    name: &str,
) -> Result<UnitQuaternion<f64>, ExperimentError> {
    match (rpy, q) {
        (Some(_), Some(_)) => Err(ExperimentError::near(
            path,
            text,
            name,
            "give `rpy_deg` or `quaternion`, not both",
        )),
        (Some(r), None) => Ok(UnitQuaternion::from_euler_angles(
            r[0].0.to_radians(),
            r[1].0.to_radians(),
            r[2].0.to_radians(),
        )),
        (None, Some(q)) => {
            // Scaled by its largest component first, so that the norm cannot overflow.
            let largest = q.iter().fold(0.0f64, |acc, c| acc.max(c.0.abs()));
            let quat = cablebench_model::Quaternion::new(q[0].0, q[1].0, q[2].0, q[3].0)
                / largest.max(f64::MIN_POSITIVE);
            if largest == 0.0 || quat.norm() < 1e-12 {
                return Err(ExperimentError::near(
                    path,
                    text,
                    "quaternion",
                    "the quaternion is zero",
                ));
            }
            Ok(UnitQuaternion::from_quaternion(quat))
        }
        (None, None) => Ok(UnitQuaternion::identity()),
    }
}

/// The number of orientations of a grid, computed without building them (0 for a range the
/// set's validation will refuse); `None` past `u64`.
fn orientation_count(grid: &OrientationGrid) -> Option<u64> {
    let one = |range: &Option<AngleRange>| match range {
        None => Some(1),
        Some(r) => match (r.step, r.count) {
            (Some(step), None) => axis_count(r.min.0, r.max.0, step.0, 0, Convention::Colon),
            (None, Some(count)) => Some(count as u64),
            (None, None) => Some(u64::from(r.min.0 == r.max.0)),
            (Some(_), Some(_)) => Some(0),
        },
    };
    let n = one(&grid.roll)?
        .checked_mul(one(&grid.pitch)?)?
        .checked_mul(one(&grid.yaw)?)?;
    // The orientations are stored: beyond the stored limit they count as too many.
    (n <= MAX_STORED_POSES as u64).then_some(n)
}

/// The orientations of a grid, roll slowest and yaw fastest, with errors naming the pose set
/// and the angle.
fn orientation_grid(
    path: &Path,
    text: &str,
    name: &str,
    grid: &OrientationGrid,
) -> Result<Vec<UnitQuaternion<f64>>, ExperimentError> {
    let refuse =
        |message: String| ExperimentError::near(path, text, &format!("name: {name}"), message);
    let angles = |label: &str, range: &Option<AngleRange>| -> Result<Vec<f64>, ExperimentError> {
        let Some(r) = range else {
            return Ok(vec![0.0]);
        };
        let (lo, hi) = (r.min.0, r.max.0);
        if lo > hi {
            return Err(refuse(format!(
                "pose set `{name}`: orientations.{label}.min = {lo} exceeds orientations.{label}.max = {hi}"
            )));
        }
        let values = match (r.step, r.count) {
            (Some(_), Some(_)) => {
                return Err(refuse(format!(
                    "pose set `{name}`: orientations.{label} gives both `step` and `count`; give one"
                )))
            }
            (Some(step), None) => axis_values(lo, hi, step.0, 0, Convention::Colon),
            (None, Some(0)) => {
                return Err(refuse(format!(
                    "pose set `{name}`: orientations.{label}.count must be at least 1"
                )))
            }
            (None, Some(count)) => axis_values(lo, hi, 0.0, count, Convention::Linspace),
            (None, None) if lo == hi => vec![lo],
            (None, None) => {
                return Err(refuse(format!(
                    "pose set `{name}`: orientations.{label} spans {lo} to {hi} degrees and needs `step` or `count`"
                )))
            }
        };
        Ok(values)
    };
    let (rolls, pitches, yaws) = (
        angles("roll", &grid.roll)?,
        angles("pitch", &grid.pitch)?,
        angles("yaw", &grid.yaw)?,
    );
    let mut out = Vec::with_capacity(rolls.len() * pitches.len() * yaws.len());
    for &roll in &rolls {
        for &pitch in &pitches {
            for &yaw in &yaws {
                out.push(UnitQuaternion::from_euler_angles(
                    roll.to_radians(),
                    pitch.to_radians(),
                    yaw.to_radians(),
                ));
            }
        }
    }
    Ok(out)
}

fn axis(
    path: &Path,
    text: &str,
    name: &str,
    label: &str,
    a: &Axis,
    step: Option<f64>,
    convention: Convention,
) -> Result<Vec<f64>, ExperimentError> {
    let (lo, hi) = (a.min.0, a.max.0);
    if lo > hi {
        return Err(ExperimentError::near(
            path,
            text,
            &format!("name: {name}"),
            format!("pose set `{name}`: {label}.min = {lo} exceeds {label}.max = {hi}"),
        ));
    }
    let values = match convention {
        Convention::Linspace => {
            let Some(count) = a.count else {
                return Err(ExperimentError::near(
                    path,
                    text,
                    &format!("name: {name}"),
                    format!("pose set `{name}`: convention `linspace` needs `{label}.count`"),
                ));
            };
            axis_values(lo, hi, 0.0, count, convention)
        }
        _ => {
            let Some(step) = step else {
                return Err(ExperimentError::near(
                    path,
                    text,
                    &format!("name: {name}"),
                    format!(
                        "pose set `{name}`: convention `{}` needs `step` (> 0)",
                        convention.as_str()
                    ),
                ));
            };
            axis_values(lo, hi, step, 0, convention)
        }
    };
    if values.is_empty() {
        return Err(ExperimentError::near(
            path,
            text,
            &format!("name: {name}"),
            format!("pose set `{name}`: the {label} axis has no points"),
        ));
    }
    Ok(values)
}

/// `text` for an error message, cut to 200 characters.
fn quoted(text: &str) -> String {
    if text.chars().count() > 200 {
        format!("{}…", text.chars().take(200).collect::<String>())
    } else {
        text.to_string()
    }
}

/// Poses of one pose set, computed without building them; `None` past `u64`. An axis of more
/// than [`MAX_STORED_POSES`] values (its values are stored) counts as too many even when
/// another axis is empty.
fn planned_poses(spec: &PoseSetSpec) -> Option<u64> {
    let axis = |a: &Axis, step: Option<f64>, conv: Convention| {
        // A missing step is reported when the set is built, with its own message.
        let Some(step) = step.or((conv == Convention::Linspace).then_some(0.0)) else {
            return Some(0);
        };
        let n = axis_count(a.min.0, a.max.0, step, a.count.unwrap_or(0), conv)?;
        (n <= MAX_STORED_POSES as u64).then_some(n)
    };
    match spec {
        PoseSetSpec::Box {
            x,
            y,
            z,
            step,
            convention,
            orientations,
            ..
        } => {
            let (st, conv) = (step.map(|s| s.0), convention.unwrap_or(Convention::Colon));
            axis(x, st, conv)?
                .checked_mul(axis(y, st, conv)?)?
                .checked_mul(axis(z, st, conv)?)?
                .checked_mul(orientations.as_ref().map_or(Some(1), orientation_count)?)
        }
        PoseSetSpec::Slice {
            x,
            y,
            step,
            convention,
            ..
        } => {
            let (st, conv) = (step.map(|s| s.0), convention.unwrap_or(Convention::Colon));
            axis(x, st, conv)?.checked_mul(axis(y, st, conv)?)
        }
        PoseSetSpec::List { poses, .. } => Some(poses.len() as u64),
        PoseSetSpec::Hull { .. } => Some(0),
        _ => {
            // Bad waypoints are reported when the set is built: count what is there.
            let duration = match spec {
                PoseSetSpec::Trajectory { waypoints, .. } => match waypoints.as_slice() {
                    [first, .., last] => (last.t.0 - first.t.0).max(0.0),
                    _ => 0.0,
                },
                PoseSetSpec::Line { duration, .. } => duration.0,
                PoseSetSpec::Circle { period, turns, .. } => period.0 * turns.map_or(1.0, |t| t.0),
                PoseSetSpec::Helix { period, turns, .. } => period.0 * turns.0,
                _ => 0.0,
            };
            let (rates, _, _) = trajectory_common(spec);
            // Capped before converting, so a huge duration × rate is over the limit, not wrapped.
            let cap = 2.0 * MAX_POSES as f64;
            rates.0.iter().try_fold(0u64, |total, r| {
                let n = if duration * r.0 > cap {
                    cap as u64
                } else {
                    sample_count(0.0, duration, r.0)
                };
                total.checked_add(n)
            })
        }
    }
}

/// Refuses a plan of more than [`MAX_POSES`] poses over all robots and pose sets, saying the
/// count (or that it overflows) and the limit.
fn check_pose_count(
    path: &Path,
    text: &str,
    specs: &[PoseSetSpec],
    robots: usize,
) -> Result<(), ExperimentError> {
    let mut total: Option<u64> = Some(0);
    let mut stored: Option<u64> = Some(0);
    for spec in specs {
        let n = planned_poses(spec);
        total = total.zip(n).and_then(|(t, n)| t.checked_add(n));
        if !matches!(spec, PoseSetSpec::Box { .. } | PoseSetSpec::Slice { .. }) {
            stored = stored.zip(n).and_then(|(t, n)| t.checked_add(n));
        }
    }
    match stored {
        Some(t) if t <= MAX_STORED_POSES as u64 => {}
        _ => {
            return Err(ExperimentError::near(path, text, "pose_sets:", format!("the lists and trajectories have {} samples, more than the limit of {MAX_STORED_POSES} stored poses (they are held in memory; grids are not); lower a rate or shorten a trajectory", stored.map_or("uncountably many".into(), |t| t.to_string()))));
        }
    }
    let total = total.and_then(|t| t.checked_mul(robots as u64));
    match total {
        Some(t) if t <= MAX_POSES as u64 => Ok(()),
        Some(t) => Err(ExperimentError::near(path, text, "pose_sets:", format!("the plan has {t} poses ({robots} robot(s) × the pose sets), more than the limit of {MAX_POSES}; use a coarser step or split the experiment"))),
        None => {
            Err(ExperimentError::near(path, text, "pose_sets:", format!("the plan has more poses than can be counted (a step tiny against its range, or an axis of more than {MAX_STORED_POSES} values); the limit is {MAX_POSES} poses; use a coarser step")))
        }
    }
}

/// The pose sets of one entry: one, or for a trajectory one per rate.
fn expand_pose_set(
    path: &Path,
    text: &str,
    spec: &PoseSetSpec,
) -> Result<Vec<PoseSet>, ExperimentError> {
    match spec {
        PoseSetSpec::Box { .. } | PoseSetSpec::Slice { .. } | PoseSetSpec::List { .. } => {
            Ok(vec![pose_set(path, text, spec)?])
        }
        _ => trajectory_sets(path, text, spec),
    }
}

/// The rates of a trajectory entry, its dynamics choice and its warm-start choice.
fn trajectory_common(spec: &PoseSetSpec) -> (&Rates, Option<DynamicsSpec>, Option<bool>) {
    match spec {
        PoseSetSpec::Trajectory {
            rate,
            dynamics,
            warm_start,
            ..
        }
        | PoseSetSpec::Line {
            rate,
            dynamics,
            warm_start,
            ..
        }
        | PoseSetSpec::Circle {
            rate,
            dynamics,
            warm_start,
            ..
        }
        | PoseSetSpec::Helix {
            rate,
            dynamics,
            warm_start,
            ..
        } => (rate, *dynamics, *warm_start),
        _ => unreachable!("only trajectory kinds have rates"),
    }
}

/// The waypoints of a `trajectory` entry, checked: at least two, finite, times strictly
/// increasing.
fn waypoints(
    path: &Path,
    text: &str,
    name: &str,
    specs: &[WaypointSpec],
) -> Result<Vec<Waypoint>, ExperimentError> {
    if specs.len() < 2 {
        return Err(ExperimentError::near(
            path,
            text,
            &format!("name: {name}"),
            format!(
                "trajectory `{name}` has {} waypoint(s); it needs at least two",
                specs.len()
            ),
        ));
    }
    let mut out: Vec<Waypoint> = Vec::with_capacity(specs.len());
    for (k, w) in specs.iter().enumerate() {
        if let Some(previous) = out.last() {
            if !(w.t.0 > previous.t) {
                return Err(ExperimentError::near(
                    path,
                    text,
                    &format!("t: {}", yaml_number(w.t.0)),
                    format!(
                        "trajectory `{name}`: waypoint {} has t = {}, not after waypoint {}'s t = {}; times must increase strictly",
                        k + 1,
                        w.t.0,
                        k,
                        previous.t
                    ),
                ));
            }
        }
        out.push(Waypoint {
            t: w.t.0,
            position: v3(&w.position),
            orientation: quaternion_of(path, text, w.rpy_deg, w.quaternion, name)?,
        });
    }
    Ok(out)
}

/// How a number is most likely written in YAML (to find the line of an error).
fn yaml_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        v.to_string()
    }
}

/// The pose sets of a trajectory entry (`trajectory`, `line`, `circle`, `helix`): one per rate.
/// The sampling of a line `spec` from one point to another at one orientation.
fn line_sampler(
    path: &Path,
    text: &str,
    spec: &PoseSetSpec,
) -> Result<Box<dyn Fn(f64) -> Sampled>, ExperimentError> {
    let PoseSetSpec::Line {
        name,
        from,
        to,
        duration,
        interpolation,
        orientation: o,
        ..
    } = spec
    else {
        unreachable!("line_sampler takes lines");
    };
    let law = match interpolation.unwrap_or(InterpolationSpec::Quintic) {
        InterpolationSpec::Linear => Interpolation::Linear,
        _ => Interpolation::Quintic,
    };
    if *interpolation == Some(InterpolationSpec::CubicSpline) {
        return Err(ExperimentError::near(
            path,
            text,
            "cubic-spline",
            format!("line `{name}`: a spline through two points is the quintic's cousin; use `linear` or `quintic`"),
        ));
    }
    let q = orientation(path, text, o.as_ref(), name)?;
    let points = [
        Waypoint {
            t: 0.0,
            position: v3(from),
            orientation: q,
        },
        Waypoint {
            t: duration.0,
            position: v3(to),
            orientation: q,
        },
    ];
    Ok(Box::new(move |rate| sample_waypoints(&points, law, rate)))
}

/// The sampling of trajectory `spec` (a waypoint trajectory, a line, a circle or a helix): the
/// samples at a rate, samples per second.
fn sampler(
    path: &Path,
    text: &str,
    spec: &PoseSetSpec,
) -> Result<Box<dyn Fn(f64) -> Sampled>, ExperimentError> {
    let name = spec.name();
    let law = |i: Option<InterpolationSpec>| match i.unwrap_or(InterpolationSpec::Quintic) {
        InterpolationSpec::Linear => Interpolation::Linear,
        InterpolationSpec::Quintic => Interpolation::Quintic,
        InterpolationSpec::CubicSpline => Interpolation::CubicSpline,
    };
    let plane_of = |p: Option<PlaneSpec>| match p.unwrap_or(PlaneSpec::Xy) {
        PlaneSpec::Xy => Plane::Xy,
        PlaneSpec::Xz => Plane::Xz,
        PlaneSpec::Yz => Plane::Yz,
    };
    Ok(match spec {
        PoseSetSpec::Trajectory {
            interpolation,
            waypoints: specs,
            ..
        } => {
            let points = waypoints(path, text, name, specs)?;
            let law = law(*interpolation);
            Box::new(move |rate| sample_waypoints(&points, law, rate))
        }
        PoseSetSpec::Line { .. } => line_sampler(path, text, spec)?,
        PoseSetSpec::Circle {
            center,
            radius,
            plane,
            period,
            turns,
            start_deg,
            orientation: o,
            ..
        } => {
            let q = orientation(path, text, o.as_ref(), name)?;
            let (c, r, plane) = (v3(center), radius.0, plane_of(*plane));
            let (period, turns) = (period.0, turns.map_or(1.0, |t| t.0));
            let start = start_deg.map_or(0.0, |d| d.0.to_radians());
            Box::new(move |rate| sample_circle(c, r, plane, period, turns, start, 0.0, q, rate))
        }
        PoseSetSpec::Helix {
            center,
            radius,
            plane,
            pitch,
            period,
            turns,
            start_deg,
            orientation: o,
            ..
        } => {
            let q = orientation(path, text, o.as_ref(), name)?;
            let (c, r, plane) = (v3(center), radius.0, plane_of(*plane));
            let (pitch, period, turns) = (pitch.0, period.0, turns.0);
            let start = start_deg.map_or(0.0, |d| d.0.to_radians());
            Box::new(move |rate| sample_circle(c, r, plane, period, turns, start, pitch, q, rate))
        }
        _ => unreachable!("only trajectory kinds reach here"),
    })
}

fn trajectory_sets(
    path: &Path,
    text: &str,
    spec: &PoseSetSpec,
) -> Result<Vec<PoseSet>, ExperimentError> {
    let name = spec.name();
    let (rates, dynamics, warm_start) = trajectory_common(spec);
    let sample = sampler(path, text, spec)?;
    let mut sets = Vec::new();
    for rate in &rates.0 {
        let set_name = if rates.0.len() == 1 {
            name.to_string()
        } else {
            format!("{name}-{}hz", yaml_number(rate.0).trim_end_matches(".0"))
        };
        if !is_safe_name(&set_name) {
            return Err(ExperimentError::near(
                path,
                text,
                &format!("name: {name}"),
                format!("pose set name `{set_name}` (the trajectory's name and its rate) is not a valid name: use rates that are whole or decimal numbers and a shorter name"),
            ));
        }
        let sampled = sample(rate.0);
        if sampled.poses.len() < 2 {
            return Err(ExperimentError::near(
                path,
                text,
                &format!("name: {name}"),
                format!("trajectory `{name}` at {} samples/s has {} sample(s); it needs at least two: raise the rate or lengthen it", crate::schema::shown(rate.0), sampled.poses.len()),
            ));
        }
        sets.push(PoseSet {
            name: set_name,
            kind: PoseSetKind::Trajectory,
            step: None,
            convention: None,
            poses: Poses::Listed(sampled.poses),
            motions: sampled.motions,
            orientations: None,
            trajectory: Some(TrajectoryInfo {
                path: name.to_string(),
                rate: rate.0,
                newton_euler: dynamics.unwrap_or(DynamicsSpec::NewtonEuler)
                    == DynamicsSpec::NewtonEuler,
                warm_start: warm_start.unwrap_or(true),
            }),
        });
    }
    Ok(sets)
}

fn pose_set(path: &Path, text: &str, spec: &PoseSetSpec) -> Result<PoseSet, ExperimentError> {
    match spec {
        PoseSetSpec::Box { .. } | PoseSetSpec::Slice { .. } => grid_set(path, text, spec),
        PoseSetSpec::List { name, poses } => list_set(path, text, name, poses),
        _ => unreachable!("trajectories are expanded by trajectory_sets"),
    }
}

/// A box or a slice: a grid of positions, at one orientation or crossed with an orientation
/// grid.
fn grid_set(path: &Path, text: &str, spec: &PoseSetSpec) -> Result<PoseSet, ExperimentError> {
    let (PoseSetSpec::Box {
        name,
        x,
        y,
        step,
        convention,
        orientation: o,
        ..
    }
    | PoseSetSpec::Slice {
        name,
        x,
        y,
        step,
        convention,
        orientation: o,
        ..
    }) = spec
    else {
        unreachable!("grid_set takes boxes and slices");
    };
    let conv = convention.unwrap_or(Convention::Colon);
    let st = step.map(|s| s.0);
    let orientations = grid_orientations(path, text, spec, o.as_ref())?;
    let xs = axis(path, text, name, "x", x, st, conv)?;
    let ys = axis(path, text, name, "y", y, st, conv)?;
    let (zs, kind) = match spec {
        PoseSetSpec::Slice { z, .. } => (vec![z.0], PoseSetKind::Slice { z: z.0 }),
        PoseSetSpec::Box { z, .. } => (axis(path, text, name, "z", z, st, conv)?, PoseSetKind::Box),
        _ => unreachable!("lists are handled below, trajectories elsewhere"),
    };
    let total = xs
        .len()
        .saturating_mul(ys.len())
        .saturating_mul(zs.len())
        .saturating_mul(orientations.len());
    if total > MAX_POSES {
        return Err(ExperimentError::near(
            path,
            text,
            &format!("name: {name}"),
            format!("pose set `{name}` has {total} poses, more than the limit of {MAX_POSES}"),
        ));
    }
    let per_position = orientations.len();
    // x slowest, z fastest: pose ids follow MATLAB-style nested loops over x, y, z (and
    // then the orientations, yaw fastest); computed from the index when solved.
    let poses = Poses::Grid {
        xs,
        ys,
        zs,
        orientations,
    };
    Ok(PoseSet {
        name: name.clone(),
        kind,
        step: st,
        convention: Some(conv),
        poses,
        motions: Vec::new(),
        orientations: (per_position > 1).then_some(per_position),
        trajectory: None,
    })
}

/// The orientations of grid `spec`: its `orientations` grid, or its one `orientation`
/// (`orientation`, default identity).
fn grid_orientations(
    path: &Path,
    text: &str,
    spec: &PoseSetSpec,
    orientation_spec: Option<&Orientation>,
) -> Result<Vec<UnitQuaternion<f64>>, ExperimentError> {
    let name = spec.name();
    match spec {
        PoseSetSpec::Box {
            orientations: Some(grid),
            ..
        } => {
            if orientation_spec.is_some() {
                return Err(ExperimentError::near(
                    path,
                    text,
                    &format!("name: {name}"),
                    format!("pose set `{name}` gives `orientation` and `orientations`; give one"),
                ));
            }
            orientation_grid(path, text, name, grid)
        }
        _ => Ok(vec![orientation(path, text, orientation_spec, name)?]),
    }
}

/// A list of poses, each with its orientation.
fn list_set(
    path: &Path,
    text: &str,
    name: &str,
    poses: &[crate::schema::PoseEntry],
) -> Result<PoseSet, ExperimentError> {
    if poses.is_empty() {
        return Err(ExperimentError::near(
            path,
            text,
            &format!("name: {name}"),
            format!("pose set `{name}` has no poses"),
        ));
    }
    let mut out = Vec::new();
    for p in poses {
        let q = quaternion_of(path, text, p.rpy_deg, p.quaternion, name)?;
        out.push(Pose {
            position: v3(&p.position),
            orientation: q,
        });
    }
    Ok(PoseSet {
        name: name.to_string(),
        kind: PoseSetKind::List,
        step: None,
        convention: None,
        poses: Poses::Listed(out),
        motions: Vec::new(),
        orientations: None,
        trajectory: None,
    })
}
