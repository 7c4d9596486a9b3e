//! `manifest.json`: what was run, on what, by which code.

use crate::execute::RowStatus;
use cablebench_experiment::{Plan, PoseSetKind, Poses};
use cablebench_model::Pose;
use cablebench_results::FileHasher;
use cablebench_results::{
    CableGeometry, CablePropertiesRecord, FamilyRecord, FileRecord, MethodRecord, OutputRecord,
    ParamRecord, ParamSpecRecord, PoseSetInfo, PublishedInfo, PulleyGeometry, RobotGeometry,
    RobotRecord, Role, SeriesLabel, SettingRecord,
};
use cablebench_tda::{FamilySpec, ParamKind, ParamValue, Settings};
use sha2::{Digest, Sha256};
use std::time::{SystemTime, UNIX_EPOCH};

fn param_record(v: &ParamValue) -> ParamRecord {
    match v {
        ParamValue::Number(x) if x.is_finite() => ParamRecord::Number(*x),
        // A list as the experiment file writes it, `[1, 1, 2]`.
        ParamValue::Numbers(_) => ParamRecord::Text(v.to_string()),
        other => ParamRecord::Text(other.to_id_text()),
    }
}

fn family_record(spec: &FamilySpec) -> FamilyRecord {
    FamilyRecord {
        name: spec.name.into(),
        title: spec.title.into(),
        summary: spec.summary.into(),
        params: spec
            .params
            .iter()
            .map(|p| ParamSpecRecord {
                name: p.name.into(),
                kind: match p.kind {
                    ParamKind::Number => "number",
                    ParamKind::Word(_) => "word",
                    ParamKind::Numbers => "numbers",
                    ParamKind::Text => "text",
                }
                .into(),
                summary: p.summary.into(),
                default: p.default.map(String::from),
                choices: p.choices().into_iter().map(String::from).collect(),
            })
            .collect(),
        sweep: spec.sweep.map(String::from),
        cost: spec.cost.map(String::from),
        outputs: spec
            .outputs
            .iter()
            .map(|o| OutputRecord {
                name: o.name.into(),
                unit: o.unit.into(),
                summary: o.summary.into(),
            })
            .collect(),
    }
}

/// A family's role as result files record it.
pub(crate) fn role_of(role: cablebench_tda::FamilyRole) -> Role {
    match role {
        cablebench_tda::FamilyRole::Distribution => Role::Distribution,
        cablebench_tda::FamilyRole::Workspace => Role::Workspace,
    }
}

/// The methods of `plan` as result files name them (the always-run methods first) and their
/// families.
pub(crate) fn method_records(plan: &Plan) -> (Vec<MethodRecord>, Vec<FamilyRecord>) {
    let (mut methods, mut families) = (Vec::new(), Vec::<FamilyRecord>::new());
    for m in &plan.methods {
        let meta = m.meta();
        methods.push(MethodRecord {
            id: meta.id().into(),
            family: meta.family.name.into(),
            label: meta.label().into(),
            series: meta.series().into(),
            role: role_of(meta.family.role),
            params: meta
                .family
                .params
                .iter()
                .zip(&meta.values)
                .map(|(info, v)| (info.name.to_string(), param_record(v)))
                .collect(),
            describe: m.describe(),
        });
        if !families.iter().any(|f| f.name == meta.family.name) {
            families.push(family_record(meta.family));
        }
    }
    (methods, families)
}

/// Every status name a row can have.
pub(crate) fn status_names() -> Vec<String> {
    (0..RowStatus::COUNT)
        .filter_map(RowStatus::from_index)
        .map(|s| s.as_str().to_string())
        .collect()
}

/// The pose sets of `plan` as recorded.
pub(crate) fn pose_set_records(plan: &Plan) -> Vec<PoseSetInfo> {
    plan.pose_sets
        .iter()
        .map(|s| PoseSetInfo {
            name: s.name.clone(),
            kind: match s.kind {
                PoseSetKind::Box => "box",
                PoseSetKind::Slice { .. } => "slice",
                PoseSetKind::List => "list",
                PoseSetKind::Trajectory => "trajectory",
            }
            .into(),
            z: match s.kind {
                PoseSetKind::Slice { z } => Some(z),
                _ => None,
            },
            step: s.step,
            convention: s.convention.map(|c| c.as_str().to_string()),
            poses: s.poses.len(),
            orientations: s.orientations,
            trajectory: s.trajectory.as_ref().map(|t| t.path.clone()),
            rate: s.trajectory.as_ref().map(|t| t.rate),
            dynamics: s.trajectory.as_ref().map(|t| {
                if t.newton_euler {
                    "newton-euler"
                } else {
                    "static"
                }
                .to_string()
            }),
        })
        .collect()
}

/// The robots of `plan`, as recorded.
pub(crate) fn robot_records(plan: &Plan) -> Vec<RobotRecord> {
    plan.robots
        .iter()
        .map(|r| RobotRecord {
            id: r.id.clone(),
            name: r.robot.name().to_string(),
            cables: r.robot.cable_count(),
            tension_min: r.robot.tension_min().to_vec(),
            tension_max: r.robot.tension_max().to_vec(),
            inertia: r.robot.spec().inertia.is_some(),
            source: r.source.clone(),
            pose_sets: r.pose_sets.clone(),
            geometry: reference_pose(plan, r).map(|pose| robot_geometry(&r.robot, &pose)),
            cable_properties: r.robot.cables().map(|c| CablePropertiesRecord {
                density: c.density.clone(),
                axial_stiffness: c.axial_stiffness.clone(),
                diameter: c.diameter.clone(),
                sag_bound: c.reported_sag_bound(),
                floor_max_sag: c.tension_floor.max_sag,
                floor_min_frequency: c.tension_floor.min_frequency,
                stiffness_bound_translation: c.stiffness_bound.and_then(|b| b.translation),
                stiffness_bound_rotation: c.stiffness_bound.and_then(|b| b.rotation),
            }),
        })
        .collect()
}

/// The cable outputs of the run's distribution methods ([`crate::CABLE_OUTPUTS`]), when a
/// robot has cable properties.
pub(crate) fn cable_output_records(plan: &Plan) -> Vec<OutputRecord> {
    if !plan.robots.iter().any(|r| r.robot.cables().is_some()) {
        return Vec::new();
    }
    crate::CABLE_OUTPUTS
        .iter()
        .map(|o| OutputRecord {
            name: o.name.into(),
            unit: o.unit.into(),
            summary: o.summary.into(),
        })
        .collect()
}

/// The pose a robot is drawn at: the centre of the first grid it is solved on (the middle
/// value of each axis, its first orientation), else the first pose of its first pose set.
fn reference_pose(plan: &Plan, r: &cablebench_experiment::PlannedRobot) -> Option<Pose> {
    let sets: Vec<&cablebench_experiment::PoseSet> = plan
        .blocks()
        .filter(|(robot, _)| robot.id == r.id)
        .map(|(_, set)| set)
        .collect();
    let grid = sets.iter().find_map(|set| match &set.poses {
        Poses::Grid {
            xs,
            ys,
            zs,
            orientations,
        } if !(xs.is_empty() || ys.is_empty() || zs.is_empty() || orientations.is_empty()) => {
            Some(Pose {
                position: cablebench_model::Vector3::new(
                    xs[xs.len() / 2],
                    ys[ys.len() / 2],
                    zs[zs.len() / 2],
                ),
                orientation: orientations[0],
            })
        }
        _ => None,
    });
    grid.or_else(|| {
        sets.iter()
            .find(|s| !s.poses.is_empty())
            .map(|s| s.poses.get(0))
    })
}

/// The robot's anchors, exit points, pulleys and attachment points at `pose`.
fn robot_geometry(robot: &cablebench_model::Robot, pose: &Pose) -> RobotGeometry {
    let spec = robot.spec();
    let array = |v: cablebench_model::Vector3<f64>| [v.x, v.y, v.z];
    let world = |m: &cablebench_model::Vector3<f64>| pose.position + pose.orientation * m;
    let cables = spec
        .anchors
        .iter()
        .zip(&spec.attachments)
        .enumerate()
        .map(|(i, (anchor, m))| {
            let b = world(m);
            let pulley = spec.pulleys.get(i).copied().flatten();
            let (exit, pulley) = match pulley {
                None => (Some(array(*anchor)), None),
                // Outside the pulley model's domain the cable has no exit and its pulley no
                // plane: neither is drawn.
                Some(p) => match p.exit(anchor, &b) {
                    Ok(e) => (
                        Some(array(e.exit)),
                        Some(PulleyGeometry {
                            center: array(e.center),
                            radius: p.radius,
                            axis: array(p.axis),
                        }),
                    ),
                    Err(_) => (None, None),
                },
            };
            CableGeometry {
                anchor: array(*anchor),
                exit,
                attachment: array(b),
                pulley,
            }
        })
        .collect();
    let (roll, pitch, yaw) = pose.rpy();
    RobotGeometry {
        position: array(pose.position),
        rpy_deg: [roll.to_degrees(), pitch.to_degrees(), yaw.to_degrees()],
        center_of_mass: array(world(&spec.center_of_mass)),
        cables,
    }
}

/// The published block of `plan`, as recorded.
pub(crate) fn published_record(plan: &Plan) -> Option<PublishedInfo> {
    plan.published.as_ref().map(|p| PublishedInfo {
        source: p.source.clone(),
        pose_set: p.pose_set.clone(),
        static_workspace: p.static_workspace,
        methods: p
            .methods
            .iter()
            .map(|(k, v)| (k.clone(), (v.percent, v.mu)))
            .collect(),
        series: p
            .series
            .iter()
            .map(|(label, family, params)| SeriesLabel {
                label: label.clone(),
                family: family.clone(),
                params: params
                    .iter()
                    .map(|(k, v)| (k.clone(), param_record(v)))
                    .collect(),
            })
            .collect(),
        figures: p.figures.clone(),
    })
}

/// A writer that hashes and counts every byte it passes on (the manifest's file records cost no
/// second read of a 0.5 GB file).
pub(crate) struct HashingWriter<W> {
    inner: W,
    hasher: FileHasher,
    bytes: u64,
    error: IoErrorSlot,
    /// Time spent hashing (a clock read per write: the writes are pages and their headers).
    hashing: std::time::Duration,
}

/// The first I/O error a [`HashingWriter`] met, kept where the caller can read it after the
/// Parquet encoder has wrapped it in its own message ("Invalid thrift: transport error" for a
/// full disk).
#[derive(Debug, Clone, Default)]
pub(crate) struct IoErrorSlot(std::sync::Arc<std::sync::Mutex<Option<String>>>);

impl IoErrorSlot {
    fn record(&self, e: &std::io::Error) {
        if let Ok(mut slot) = self.0.lock() {
            slot.get_or_insert_with(|| e.to_string());
        }
    }

    /// The I/O error if there was one, else `message`.
    pub(crate) fn explain(&self, message: String) -> String {
        match self.0.lock().ok().and_then(|s| s.clone()) {
            Some(io) => io,
            None => message,
        }
    }
}

impl<W: std::io::Write> HashingWriter<W> {
    pub(crate) fn new(inner: W) -> Self {
        HashingWriter {
            inner,
            hasher: FileHasher::new(),
            bytes: 0,
            error: IoErrorSlot::default(),
            hashing: std::time::Duration::ZERO,
        }
    }

    /// Seconds spent hashing so far.
    pub(crate) fn hash_seconds(&self) -> f64 {
        self.hashing.as_secs_f64()
    }

    /// Where the first I/O error is kept.
    pub(crate) fn io_errors(&self) -> IoErrorSlot {
        self.error.clone()
    }

    /// Flushes and returns the record of what was written as `name`.
    pub(crate) fn finish(mut self, name: &str) -> std::io::Result<FileRecord> {
        self.inner.flush()?;
        Ok(FileRecord {
            name: name.to_string(),
            bytes: self.bytes,
            digest: self.hasher.finalize(),
        })
    }
}

impl<W: std::io::Write> std::io::Write for HashingWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self
            .inner
            .write(buf)
            .inspect_err(|e| self.error.record(e))?;
        let started = std::time::Instant::now();
        self.hasher.update(&buf[..n]);
        self.hashing += started.elapsed();
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush().inspect_err(|e| self.error.record(e))
    }
}

pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The commit cablebench was built from (recorded by the build script).
pub(crate) fn build_commit() -> Option<String> {
    option_env!("CABLEBENCH_BUILD_COMMIT").map(String::from)
}

/// `git rev-parse HEAD` in the folder of `file`, when that folder is in a repository.
pub(crate) fn experiment_commit(file: &std::path::Path) -> Option<String> {
    let dir = file.parent().filter(|d| !d.as_os_str().is_empty());
    let dir = dir.unwrap_or(std::path::Path::new("."));
    let out = std::process::Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

pub(crate) fn host() -> String {
    std::fs::read_to_string("/etc/hostname")
        .map(|s| s.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "unknown".into())
}

pub(crate) fn cpu() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string())
}

/// Now as RFC 3339 UTC (civil-from-days, no time-zone database needed).
pub(crate) fn now_rfc3339() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// Every solver setting with its value, default and meaning.
pub(crate) fn setting_records(settings: &Settings) -> Vec<SettingRecord> {
    let defaults = Settings::default();
    Settings::FIELDS
        .iter()
        .map(|f| SettingRecord {
            name: f.name.to_string(),
            value: settings.get(f.name).unwrap_or(f64::NAN),
            default: defaults.get(f.name).unwrap_or(f64::NAN),
            summary: f.summary.trim().to_string(),
        })
        .collect()
}
