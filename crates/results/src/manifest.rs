//! `manifest.json`: the typed provenance and description of a run, and the records it holds.

use crate::digest::FileDigest;
use crate::files::{ADMISSIBILITY_FILE, SHARDS_FOLDER};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What a method row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// A tension-distribution method: rows carry tensions.
    Distribution,
    /// A workspace analysis (the static-workspace test): `admissible` says whether the pose is
    /// in the workspace; no tensions.
    Workspace,
}

/// A parameter value in the manifest (`inf` as the text `"inf"`: JSON has no infinity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamRecord {
    /// A finite number.
    Number(f64),
    /// A word, or `inf`.
    Text(String),
}

impl ParamRecord {
    /// The number (`inf`, `-inf` and `nan` included: [`crate::numbers`]).
    pub fn as_number(&self) -> Option<f64> {
        match self {
            ParamRecord::Number(v) => Some(*v),
            ParamRecord::Text(t) => crate::numbers::parse_non_finite(t),
        }
    }
}

/// One method of the run (the workspace analysis included).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodRecord {
    /// Id: the `method` column.
    pub id: String,
    /// Family name (a [`FamilyRecord::name`]).
    pub family: String,
    /// Human label with every parameter.
    pub label: String,
    /// Label without the sweep parameter: the series in charts along the sweep axis.
    pub series: String,
    /// What its rows are.
    pub role: Role,
    /// Its parameter values by name.
    pub params: BTreeMap<String, ParamRecord>,
    /// One-line description.
    pub describe: String,
}

/// One parameter of a family.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamSpecRecord {
    /// Name (the summary column).
    pub name: String,
    /// `number`, `word`, `numbers` (one list of numbers, written as text `[1, 2]`) or `text`
    /// (free text, such as a plugin's name).
    pub kind: String,
    /// Meaning.
    pub summary: String,
    /// Default, if optional.
    pub default: Option<String>,
    /// Allowed words (empty for numbers).
    pub choices: Vec<String>,
}

/// An extra per-pose output column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputRecord {
    /// Column name in `poses.parquet`.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Meaning and when it is null.
    pub summary: String,
}

/// A family present in the run, as it describes itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FamilyRecord {
    /// Name.
    pub name: String,
    /// Human name.
    pub title: String,
    /// One-line description.
    pub summary: String,
    /// Its parameters.
    pub params: Vec<ParamSpecRecord>,
    /// The numeric parameter to chart along, if any.
    pub sweep: Option<String>,
    /// What a solve costs and why, if the family says (absent in results written before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost: Option<String>,
    /// Its extra per-pose outputs.
    pub outputs: Vec<OutputRecord>,
}

/// A robot as run (overrides applied).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotRecord {
    /// Its id in result files.
    pub id: String,
    /// Display name.
    pub name: String,
    /// Cables.
    pub cables: usize,
    /// Lower tension limits.
    pub tension_min: Vec<f64>,
    /// Upper tension limits.
    pub tension_max: Vec<f64>,
    /// Whether it has inertia data (trajectories with `newton-euler` dynamics then add the
    /// motion's wrench).
    pub inertia: bool,
    /// Where its numbers come from (the robot file's `source:`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// The pose sets it was solved on, when not every pose set of the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose_sets: Option<Vec<String>>,
    /// Its geometry at a reference pose, for the report's drawings (absent in results written
    /// before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry: Option<RobotGeometry>,
    /// Its cables' physical properties, when given (absent: ideal cables).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cable_properties: Option<CablePropertiesRecord>,
}

/// A robot's cable properties as run (per cable; units those of the robot file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CablePropertiesRecord {
    /// Mass per unstretched length.
    pub density: Vec<f64>,
    /// Axial stiffness EA (force).
    pub axial_stiffness: Vec<f64>,
    /// Diameter, when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter: Option<Vec<f64>>,
    /// The sag the report measures admissible poses against.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sag_bound: Option<f64>,
    /// The sag bound of the tension floor, when the lower limits follow one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor_max_sag: Option<f64>,
    /// The eigenfrequency bound of the tension floor (Hz), when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor_min_frequency: Option<f64>,
    /// The stiffness workspace's least translational stiffness (force / length), when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_bound_translation: Option<f64>,
    /// Its least rotational stiffness (force × length / rad), when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_bound_rotation: Option<f64>,
}

/// A robot's geometry at one pose, world frame, in the robot's length unit: what the report
/// draws so that a user can check what they typed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotGeometry {
    /// The platform's reference point P at the pose drawn.
    pub position: [f64; 3],
    /// The pose's roll, pitch and yaw, degrees.
    pub rpy_deg: [f64; 3],
    /// The platform's centre of mass at that pose.
    pub center_of_mass: [f64; 3],
    /// One per cable.
    pub cables: Vec<CableGeometry>,
}

/// One cable at the pose drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CableGeometry {
    /// Its anchor (with a pulley: where the cable meets the pulley, on the swivel axis).
    pub anchor: [f64; 3],
    /// Where it leaves the frame towards the platform (the anchor without a pulley; `None`
    /// where the pose is outside the pulley model's domain).
    pub exit: Option<[f64; 3]>,
    /// Its attachment point on the platform.
    pub attachment: [f64; 3],
    /// Its pulley at this pose: `None` for a fixed exit point, and where the pose is outside
    /// the pulley model's domain (the pulley then has no plane).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulley: Option<PulleyGeometry>,
}

/// A swivel pulley at the pose drawn: the circle the cable wraps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PulleyGeometry {
    /// The circle's centre.
    pub center: [f64; 3],
    /// Its radius.
    pub radius: f64,
    /// The swivel axis (unit), the way the cable travels into the pulley; with the centre's
    /// offset from the anchor it spans the pulley's plane.
    pub axis: [f64; 3],
}

/// A pose set as recorded in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseSetInfo {
    /// Name.
    pub name: String,
    /// `box`, `slice`, `list` or `trajectory`.
    pub kind: String,
    /// Height of a slice.
    pub z: Option<f64>,
    /// Grid step.
    pub step: Option<f64>,
    /// Grid convention.
    pub convention: Option<String>,
    /// Number of poses.
    pub poses: usize,
    /// For a box crossed with an orientation grid: orientations per position (poses are then
    /// positions × orientations, not grid cells).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientations: Option<usize>,
    /// For a trajectory: its name in the experiment file (shared by the pose sets of its rates).
    #[serde(default)]
    pub trajectory: Option<String>,
    /// For a trajectory: samples per second.
    #[serde(default)]
    pub rate: Option<f64>,
    /// For a trajectory: `newton-euler` (the motion's wrench added, for robots with inertia
    /// data) or `static`.
    #[serde(default)]
    pub dynamics: Option<String>,
}

/// A published label for the variants whose parameters match, e.g. the paper's "Table 3" for
/// the unconstrained absolute p-norms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesLabel {
    /// The publication's name for it.
    pub label: String,
    /// The family.
    pub family: String,
    /// Parameter values every matching variant has.
    pub params: BTreeMap<String, ParamRecord>,
}

/// Published values as recorded in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PublishedInfo {
    /// Source.
    pub source: String,
    /// Pose set the values refer to.
    pub pose_set: String,
    /// Workspace percentage.
    pub static_workspace: Option<f64>,
    /// Method id → (percent, mu).
    pub methods: BTreeMap<String, (Option<f64>, Option<f64>)>,
    /// The publication's names for groups of variants.
    #[serde(default)]
    pub series: Vec<SeriesLabel>,
    /// The publication's names for the report's figures and tables: keys `coverage`
    /// (percentages along the sweep axis), `mu` and `slices`.
    #[serde(default)]
    pub figures: BTreeMap<String, String>,
}

/// A file the manifest vouches for: readers refuse a folder whose files do not match.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileRecord {
    /// File name in the results folder.
    pub name: String,
    /// Size in bytes.
    pub bytes: u64,
    /// The digest of its bytes, under the key of its algorithm (`blake3`; `sha256` in
    /// manifests written before).
    #[serde(flatten)]
    pub digest: FileDigest,
}

/// The busy time of each stage of a run besides solving, seconds. The stages run on their own
/// threads while the workers solve, so they overlap the solve time and one another; on a
/// machine whose cores the solver threads fill, each second here is taken from solving.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSeconds {
    /// Folding each solved batch into the summary's tallies (sums, sketches, profile).
    pub summary_fold: f64,
    /// Building and encoding the per-pose files' columns (compression included).
    pub encode: f64,
    /// Writing the encoded row groups to the per-pose files, hashing included.
    pub write: f64,
    /// Of `write`: computing the per-pose files' digests (BLAKE3; SHA-256 in older manifests).
    pub hash: f64,
    /// Building and writing the summary, profile and histogram files after the last batch
    /// (their hashing included).
    pub summary_files: f64,
}

/// Provenance and description of a run: `manifest.json`, written last.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Experiment name.
    pub experiment: String,
    /// Path of the experiment file as given.
    pub experiment_file: String,
    /// SHA-256 of the experiment file's bytes.
    pub experiment_sha256: String,
    /// The experiment file's text.
    pub experiment_text: String,
    /// The commit cablebench was built from, when built from a git checkout.
    pub build_commit: Option<String>,
    /// The commit of the repository holding the experiment file, when it is in one.
    pub experiment_commit: Option<String>,
    /// cablebench version.
    pub cablebench_version: String,
    /// Host name.
    pub host: String,
    /// CPU model.
    pub cpu: String,
    /// Worker threads.
    pub threads: usize,
    /// Start, UTC, RFC 3339.
    pub started: String,
    /// End, UTC, RFC 3339.
    pub finished: String,
    /// Wall time from the start of solving until the last pose is solved, seconds (Parquet
    /// encoding of earlier batches overlaps it).
    pub solve_seconds: f64,
    /// Wall time from the last solve until `poses.parquet` and `summary.parquet` are written.
    pub write_seconds: f64,
    /// Where the writing side's time went, stage by stage (absent in manifests written before
    /// it was recorded, and in merged ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stages: Option<StageSeconds>,
    /// Total poses.
    pub poses: usize,
    /// Pose × method rows solved (all of them are in `poses.parquet` unless the experiment's
    /// `outputs:` keeps fewer).
    pub rows: usize,
    /// Admissibility tolerance.
    pub tolerance: f64,
    /// Every solver setting the run used (tolerances and iteration limits), defaults included,
    /// each with its default and meaning. Empty in manifests written before settings were
    /// recorded.
    #[serde(default)]
    pub settings: Vec<SettingRecord>,
    /// The methods, in result order (the workspace analysis first).
    pub methods: Vec<MethodRecord>,
    /// The families of those methods, as they describe themselves.
    pub families: Vec<FamilyRecord>,
    /// Every status name a row can have.
    pub statuses: Vec<String>,
    /// The pose sets.
    pub pose_sets: Vec<PoseSetInfo>,
    /// The robots, as run. Empty in manifests written before robots were recorded.
    #[serde(default)]
    pub robots: Vec<RobotRecord>,
    /// The per-pose outputs every distribution method gets when a robot has cable properties
    /// (stiffness and sag at its tensions), declared by the runner, not by a family; empty
    /// otherwise.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cable_outputs: Vec<OutputRecord>,
    /// Published reference values declared by the experiment.
    pub published: Option<PublishedInfo>,
    /// The experiment's discussion text, for the report.
    pub discussion: Option<String>,
    /// The criteria of the report's recommendation, in order (`coverage`, `balance`, `time`,
    /// `continuity`); empty for the default, and in manifests written before it.
    #[serde(default)]
    pub recommend: Vec<String>,
    /// The result files of this run, with their sizes and digests.
    #[serde(default)]
    pub files: Vec<FileRecord>,
    /// In a shard's folder: which slice of the experiment's poses it holds. Such a folder is
    /// not a complete result: `cablebench merge` combines the shards.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardRecord>,
    /// In a merged result: the number of shards it was merged from; its `poses.parquet` stays
    /// in the shards' folders ([`Manifest::poses_files`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub merged_shards: Option<usize>,
    /// What each pose kept (the experiment's `outputs:`; manifests written before the block
    /// existed kept everything).
    #[serde(default)]
    pub outputs: Outputs,
    /// The id of the run's reference workspace, the one coverage is measured against (the
    /// static-workspace test): named here, so no reader finds it by the methods' order or
    /// role (other workspace analyses share the role). Manifests written before the field
    /// existed had [`STATIC_WORKSPACE_ID`].
    #[serde(default = "static_workspace_id")]
    pub reference_workspace: String,
}

/// The id of the static-workspace test (paper Eq. 9), which every run computes for every pose:
/// the method id in result files, and the run's reference workspace.
pub const STATIC_WORKSPACE_ID: &str = "static-workspace";

fn static_workspace_id() -> String {
    STATIC_WORKSPACE_ID.to_string()
}

/// What each pose keeps in a results folder: the experiment's `outputs:` block. The default is
/// every row with its tensions and time (`poses.parquet` in full) and no compact file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Whether `poses.parquet` has the `tension_*` columns.
    pub tensions: bool,
    /// Whether `poses.parquet` has the `time_ns` column (the summary's timing columns are
    /// always there).
    pub timing: Timing,
    /// Which rows `poses.parquet` keeps.
    pub per_pose: PerPose,
    /// Whether the run writes [`ADMISSIBILITY_FILE`]: one row per pose, one Boolean column per
    /// method.
    pub admissibility: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            tensions: true,
            timing: Timing::PerSolve,
            per_pose: PerPose::All,
            admissibility: false,
        }
    }
}

impl Outputs {
    /// Whether `poses.parquet` has every pose × method row (the report's slices, orientation
    /// workspaces and tension-time figures can come from it).
    pub fn all_rows(&self) -> bool {
        self.per_pose == PerPose::All
    }

    /// Whether a run writes `poses.parquet` at all.
    pub fn writes_poses(&self) -> bool {
        self.per_pose != PerPose::None
    }
}

/// Where per-solve times are kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Timing {
    /// `poses.parquet` has each solve's `time_ns`.
    PerSolve,
    /// Only the summary's time quantiles.
    SummaryOnly,
}

/// Which rows `poses.parquet` keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PerPose {
    /// Every pose × method.
    All,
    /// Only the rows whose tensions are admissible (workspace rows: poses inside).
    AdmissibleOnly,
    /// None: no `poses.parquet` is written.
    None,
}

/// What slice of an experiment a shard's folder holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// 1-based position K.
    pub index: usize,
    /// Number of shards N.
    pub count: usize,
    /// Poses of this shard (over all robots and pose sets).
    pub poses: usize,
}

/// One solver setting of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SettingRecord {
    /// Name, as in the experiment file's `settings:`.
    pub name: String,
    /// The value the run used.
    pub value: f64,
    /// The default of the cablebench that ran.
    pub default: f64,
    /// What it controls.
    pub summary: String,
}

impl Manifest {
    /// The `poses.parquet` files of this result, relative to its folder, in pose order:
    /// `poses.parquet`, or for a merged result each shard's.
    pub fn poses_files(&self) -> Vec<String> {
        self.per_pose_files(crate::POSES_FILE)
    }

    /// The [`ADMISSIBILITY_FILE`]s of this result, relative to its folder, in pose order
    /// (empty when the run did not write it).
    pub fn admissibility_files(&self) -> Vec<String> {
        if !self.outputs.admissibility {
            return Vec::new();
        }
        self.per_pose_files(ADMISSIBILITY_FILE)
    }

    /// The per-pose file `name` of this result: `name` itself, or for a merged result each
    /// shard's, in the order the manifest lists them (pose order).
    fn per_pose_files(&self, name: &str) -> Vec<String> {
        match self.merged_shards {
            Some(_) => self
                .files
                .iter()
                .filter(|f| {
                    f.name.starts_with(SHARDS_FOLDER) && f.name.ends_with(&format!("/{name}"))
                })
                .map(|f| f.name.clone())
                .collect(),
            None => vec![name.to_string()],
        }
    }

    /// The method with id `id`.
    pub fn method(&self, id: &str) -> Option<&MethodRecord> {
        self.methods.iter().find(|m| m.id == id)
    }

    /// Whether method `id` is a distribution method (one that returns tensions).
    pub fn is_distribution(&self, id: &str) -> bool {
        self.method(id)
            .is_some_and(|m| m.role == Role::Distribution)
    }

    /// The family called `name`.
    pub fn family(&self, name: &str) -> Option<&FamilyRecord> {
        self.families.iter().find(|f| f.name == name)
    }

    /// The run's reference workspace ([`Manifest::reference_workspace`]), if its method is
    /// listed.
    pub fn workspace_method(&self) -> Option<&MethodRecord> {
        self.method(&self.reference_workspace)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference workspace is the one the manifest names, whatever the order of the
    /// methods and however many share its role; an old manifest without the field names the
    /// static-workspace test.
    #[test]
    fn the_reference_workspace_is_named_never_found_by_order() {
        let method = |id: &str| {
            serde_json::json!({
                "id": id, "family": id, "label": id, "series": id, "role": "workspace",
                "params": {}, "describe": ""
            })
        };
        let mut manifest = serde_json::json!({
            "experiment": "x", "experiment_file": "x.yaml", "experiment_sha256": "",
            "experiment_text": "", "build_commit": null, "experiment_commit": null,
            "cablebench_version": "0", "host": "", "cpu": "", "threads": 1, "started": "",
            "finished": "", "solve_seconds": 0.0, "write_seconds": 0.0, "poses": 0, "rows": 0,
            "tolerance": 1e-6, "settings": [], "families": [], "statuses": [],
            "pose_sets": [], "robots": [], "published": null, "discussion": null,
            "methods": [method("wrench-feasible"), method("static-workspace")]
        });
        let read = |v: &serde_json::Value| serde_json::from_value::<Manifest>(v.clone()).unwrap();
        let old = read(&manifest);
        assert_eq!(old.workspace_method().unwrap().id, "static-workspace");
        manifest["reference_workspace"] = serde_json::json!("wrench-feasible");
        assert_eq!(
            read(&manifest).workspace_method().unwrap().id,
            "wrench-feasible"
        );
    }

    #[test]
    fn parameter_records_keep_infinity_as_text() {
        let inf = ParamRecord::Text("inf".into());
        assert_eq!(inf.as_number(), Some(f64::INFINITY));
        assert_eq!(ParamRecord::Number(3.0).as_number(), Some(3.0));
        assert_eq!(ParamRecord::Text("lower".into()).as_number(), None);
    }
}
