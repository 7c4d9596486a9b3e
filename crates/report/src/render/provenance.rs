//! The report's opening: where the results come from (build, machine, settings, what each pose
//! kept) and the pose sets.

use super::document::Doc;
use super::format::{fmt, prefix};
use crate::data::Results;
use cablebench_results::{Manifest, ADMISSIBILITY_FILE};

pub(super) fn provenance(m: &Manifest) -> String {
    let stage = match m.merged_shards {
        Some(n) => format!(
            "merged from {n} shards (run stages summed over the shards: {:.1} s, solving {:.1} s, Parquet writing {:.1} s after it; threads per shard at most)",
            m.solve_seconds + m.write_seconds,
            m.solve_seconds,
            m.write_seconds
        ),
        None => format!(
            "run stage {:.1} s (solving {:.1} s, Parquet writing overlapped with it and {:.1} s after)",
            m.solve_seconds + m.write_seconds,
            m.solve_seconds,
            m.write_seconds
        ),
    };
    let commit = |c: &Option<String>| {
        c.as_deref()
            .map_or("unknown".into(), |c| match c.strip_suffix("-dirty") {
                Some(hash) => format!("{} with uncommitted changes", prefix(hash, 12)),
                None => prefix(c, 12),
            })
    };
    format!(
        "Experiment `{}` (SHA-256 `{}`, repository commit `{}`), cablebench {} built from commit `{}`. Run on {} ({}), {} threads, {} poses × {} methods, {stage}. Admissibility tolerance {:e}.",
        m.experiment_file,
        prefix(&m.experiment_sha256, 12),
        commit(&m.experiment_commit),
        m.cablebench_version,
        commit(&m.build_commit),
        m.host,
        m.cpu,
        m.threads,
        m.poses,
        m.methods.len(),
        m.tolerance,
    ) + &format!(" {}", settings_sentence(m))
        + &outputs_sentence(m)
}

/// What each pose kept, when the experiment chose less than everything (`outputs:`).
pub(super) fn outputs_sentence(m: &Manifest) -> String {
    let keep = m.outputs;
    if keep == cablebench_results::Outputs::default() {
        return String::new();
    }
    let rows = match keep.per_pose {
        cablebench_results::PerPose::All => "every pose × method row",
        cablebench_results::PerPose::AdmissibleOnly => "only the admissible rows",
        cablebench_results::PerPose::None => "no per-pose rows",
    };
    let mut kept = vec![format!("`poses.parquet` keeps {rows}")];
    if keep.writes_poses() {
        if !keep.tensions {
            kept.push("without tensions".into());
        }
        if keep.timing == cablebench_results::Timing::SummaryOnly {
            kept.push("without per-solve times (the summary has their quantiles)".into());
        }
    }
    if keep.admissibility {
        kept.push(format!(
            "`{ADMISSIBILITY_FILE}` keeps one bit per pose × method, from which the slices and orientation workspaces below are drawn"
        ));
    }
    format!(" Outputs: {}.", kept.join("; "))
}

/// The run's solver settings as a sentence: the ones that differ from their defaults.
pub(super) fn settings_sentence(m: &Manifest) -> String {
    if m.settings.is_empty() {
        return "Solver settings were not recorded.".into();
    }
    let changed: Vec<String> = m
        .settings
        .iter()
        .filter(|s| s.value != s.default)
        .map(|s| format!("`{}` = {:e} (default {:e})", s.name, s.value, s.default))
        .collect();
    if changed.is_empty() {
        "Solver settings: the defaults.".into()
    } else {
        format!(
            "Solver settings changed from the defaults: {}.",
            changed.join(", ")
        )
    }
}

pub(super) fn pose_set_overview(results: &Results, doc: &mut Doc) {
    let m = &results.manifest;
    let Some(workspace) = m.workspace_method() else {
        return;
    };
    let rows: Vec<Vec<String>> = results
        .summary
        .iter()
        .filter(|r| r.method == workspace.id)
        .map(|r| {
            let info = m.pose_sets.iter().find(|p| p.name == r.pose_set);
            vec![
                format!("`{}`", r.robot),
                format!("`{}`", r.pose_set),
                info.map_or("?".into(), |i| i.kind.clone()),
                info.and_then(|i| i.convention.clone())
                    .unwrap_or_else(|| "–".into()),
                info.and_then(|i| i.step)
                    .map_or("–".into(), |s| format!("{s}")),
                r.poses.to_string(),
                fmt(r.admissible_percent),
            ]
        })
        .collect();
    doc.heading(2, "Static workspace by robot and pose set");
    doc.table(
        [
            "robot",
            "pose set",
            "kind",
            "convention",
            "step (m)",
            "poses",
            "W_S %",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    );
}
