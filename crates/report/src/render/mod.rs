//! Building the report document once and writing it as Markdown and as HTML.
//!
//! Everything is driven by the manifest's description of the run: its methods (label, series,
//! parameters, role) and its families (title, parameters, sweep axis). No family is named
//! here; paper-specific words come only from the experiment's `published:` block.

mod cables;
mod comparison;
mod document;
mod family;
mod findings;
mod format;
mod hulls;
mod paper;
mod provenance;
mod recommendation;
mod robots;
mod slices;
mod sweep;
mod timing;
mod trajectories;
mod workspaces;

pub(crate) use document::{save_figure, Doc};
pub(crate) use format::fmt;

use self::comparison::{applies, comparison, families_of};
use self::document::{html, markdown};
use self::family::family_section;
use self::findings::findings;
use self::paper::discrepancy;
use self::provenance::{pose_set_overview, provenance};
use self::slices::slices;
use self::timing::{measured_speed, timing};
use self::workspaces::{orientation_workspaces, profile, workspaces};
use crate::data::{load, Results};
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The files a report wrote.
#[derive(Debug, Clone)]
pub struct ReportFiles {
    /// The report folder.
    pub dir: PathBuf,
    /// Every file written, relative to `dir`.
    pub files: Vec<String>,
}

/// Writes the report for the results in `results_dir` into `out_dir`.
pub fn generate(results_dir: &Path, out_dir: &Path) -> Result<ReportFiles, ReportError> {
    generate_with(results_dir, out_dir, false)
}

/// [`generate`], or with `summary_only` a report of `summary.parquet` alone: `poses.parquet`
/// is not read, and the report says that its workspace slices are left out.
pub fn generate_with(
    results_dir: &Path,
    out_dir: &Path,
    summary_only: bool,
) -> Result<ReportFiles, ReportError> {
    generate_interruptible(results_dir, out_dir, summary_only, None)
}

/// [`generate_with`], stopping with [`ReportError::Interrupted`] and leaving the previous
/// report as it was when `cancel` is set (by a signal handler) before the report is published.
pub fn generate_interruptible(
    results_dir: &Path,
    out_dir: &Path,
    summary_only: bool,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<ReportFiles, ReportError> {
    let results = load(results_dir, summary_only)?;
    let files = write_staged(out_dir, cancel, |staging| {
        write_report(&results, staging, summary_only)
    })?;
    Ok(ReportFiles {
        dir: out_dir.to_path_buf(),
        files,
    })
}

/// Writes a report into `out_dir` through a staging folder: `write` fills the staging folder
/// and names its files, which then replace those of the previous report one rename each (the
/// previous report's other files are removed). A report that fails half-way, or is
/// cancelled before it is published, leaves the previous one as it was; the folder is locked
/// meanwhile, so two reports cannot interleave, and staging folders a killed report left are
/// removed (with the lock held, none can be live).
pub(crate) fn write_staged(
    out_dir: &Path,
    cancel: Option<&std::sync::atomic::AtomicBool>,
    write: impl FnOnce(&Path) -> Result<Vec<String>, ReportError>,
) -> Result<Vec<String>, ReportError> {
    let _lock = cablebench_results::lock_folder(out_dir).map_err(|e| match e {
        cablebench_results::LockError::Busy => ReportError::Write {
            path: out_dir.to_path_buf(),
            message: "in use by another cablebench report; wait for it to finish".into(),
        },
        // The path that failed, named once.
        cablebench_results::LockError::Io(path, e) => ReportError::Write {
            path,
            message: e.to_string(),
        },
    })?;
    remove_stale_staging(out_dir);
    let staging = out_dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
    std::fs::create_dir(&staging).map_err(|e| ReportError::Write {
        path: staging.clone(),
        message: e.to_string(),
    })?;
    let cancelled = || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::SeqCst));
    let files = match write(&staging) {
        Ok(_) if cancelled() => {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(ReportError::Interrupted(out_dir.to_path_buf()));
        }
        Ok(files) => files,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(e);
        }
    };
    let published = publish(&staging, out_dir, &files);
    let _ = std::fs::remove_dir_all(&staging);
    published?;
    Ok(files)
}

/// The name of a report's staging folder in its output folder, before the process id.
pub(super) const STAGING_PREFIX: &str = ".report.tmp-";

/// Removes the staging folders of earlier reports into `out_dir` (a killed report's, or one
/// interrupted a second time). Call with the folder's lock held.
pub(super) fn remove_stale_staging(out_dir: &Path) {
    let Ok(entries) = std::fs::read_dir(out_dir) else {
        return;
    };
    for entry in entries.flatten() {
        let stale = entry
            .file_name()
            .to_string_lossy()
            .starts_with(STAGING_PREFIX);
        // Only folders this code makes: a symbolic link named like one is not followed.
        if stale && entry.file_type().is_ok_and(|t| t.is_dir()) {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// Whether `name` is a file a report writes (what [`publish`] may replace or remove).
pub(super) fn is_report_file(name: &str) -> bool {
    name == "README.md" || name == "report.html" || name.ends_with(".svg") || name.ends_with(".png")
}

/// Moves the staged report into `out_dir` (one rename per file) and removes the files of an
/// earlier report that this one no longer has.
pub(super) fn publish(staging: &Path, out_dir: &Path, files: &[String]) -> Result<(), ReportError> {
    let write_err = |path: &Path, e: std::io::Error| ReportError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    for name in files {
        let target = out_dir.join(name);
        std::fs::rename(staging.join(name), &target).map_err(|e| write_err(&target, e))?;
    }
    let entries = std::fs::read_dir(out_dir).map_err(|e| write_err(out_dir, e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        let stale = is_report_file(&name) && !files.contains(&name);
        if stale && entry.file_type().is_ok_and(|t| t.is_file()) {
            std::fs::remove_file(entry.path()).map_err(|e| write_err(&entry.path(), e))?;
        }
    }
    Ok(())
}

/// The pose set robot `robot` is compared on: the run's reference set when the robot was
/// solved on it, else its first box with rows, else its first pose set with rows.
pub(super) fn robot_reference_set(results: &Results, robot: &str, reference_set: &str) -> String {
    let has_rows = |set: &str| {
        results
            .summary
            .iter()
            .any(|r| r.robot == robot && r.pose_set == set)
    };
    if has_rows(reference_set) {
        return reference_set.to_string();
    }
    let sets = &results.manifest.pose_sets;
    sets.iter()
        .filter(|s| s.kind == "box")
        .chain(sets.iter())
        .find(|s| has_rows(&s.name))
        .map_or_else(|| reference_set.to_string(), |s| s.name.clone())
}

/// Writes every file of the report into `dir`; returns their names.
pub(super) fn write_report(
    results: &Results,
    dir: &Path,
    summary_only: bool,
) -> Result<Vec<String>, ReportError> {
    let m = &results.manifest;
    let mut doc = Doc {
        out_dir: dir.to_path_buf(),
        blocks: Vec::new(),
        files: Vec::new(),
    };
    doc.heading(1, format!("cablebench report: {}", m.experiment));
    doc.para(provenance(m));
    let reference_set = m
        .published
        .as_ref()
        .map(|p| p.pose_set.clone())
        .or_else(|| {
            m.pose_sets
                .iter()
                .find(|p| p.kind == "box")
                .or(m.pose_sets.first())
                .map(|p| p.name.clone())
        })
        .unwrap_or_default();
    let robots: Vec<String> = results
        .summary
        .iter()
        .map(|r| r.robot.clone())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    recommendations(results, &robots, &reference_set, &mut doc);
    robots::robots(results, &reference_set, &mut doc)?;
    for robot in &robots {
        // A robot solved on its own pose sets is compared on its first box.
        let set = robot_reference_set(results, robot, &reference_set);
        let rows = applying_rows(results, robot, &set);
        if !rows.is_empty() {
            robot_section(results, robot, &set, &rows, &mut doc)?;
        }
    }
    hulls::hulls(results, &mut doc)?;
    pose_set_overview(results, &mut doc);
    discrepancy(results, &reference_set, &mut doc);
    measured_speed(results, &mut doc);
    if let Some(text) = &m.discussion {
        doc.heading(2, "Discussion");
        for para in text.split("\n\n").map(str::trim).filter(|p| !p.is_empty()) {
            doc.para(para.replace('\n', " "));
        }
    }
    let keep = m.outputs;
    if summary_only && m.pose_sets.iter().any(|s| s.kind == "slice") {
        doc.heading(2, "Workspace slices");
        doc.para("Left out: this is a summary-only report, made without `poses.parquet`.");
    } else if !keep.admissibility
        && !keep.all_rows()
        && m.pose_sets.iter().any(|s| s.kind == "slice")
    {
        doc.heading(2, "Workspace slices");
        doc.para("Left out: this run kept neither every row of `poses.parquet` nor the compact admissibility file (`outputs:` `per_pose: all` or `admissibility: true` draws them).");
    }
    slices(results, &mut doc)?;
    trajectories::trajectories(results, &mut doc)?;
    let md = markdown(&doc.blocks);
    let html = html(&m.experiment, &doc.blocks);
    for (file, text) in [("README.md", md), ("report.html", html)] {
        let path = dir.join(file);
        std::fs::write(&path, text).map_err(|e| ReportError::Write {
            path: path.clone(),
            message: e.to_string(),
        })?;
        doc.files.push(file.to_string());
    }
    Ok(doc.files)
}

/// The rows of `robot` on pose set `set`, without the methods that do not apply to it (every
/// row `unsupported`).
fn applying_rows<'a>(results: &'a Results, robot: &str, set: &str) -> Vec<&'a SummaryRow> {
    results
        .summary
        .iter()
        .filter(|r| r.robot == robot && r.pose_set == set && applies(r))
        .collect()
}

/// The report's opening: per robot, the methods on the front of the recommendation's criteria
/// ([`recommendation`]), from its reference pose set and its trajectories.
fn recommendations(results: &Results, robots: &[String], reference_set: &str, doc: &mut Doc) {
    let m = &results.manifest;
    let Some(workspace) = m.workspace_method() else {
        return;
    };
    let trajectories: Vec<&str> = m
        .pose_sets
        .iter()
        .filter(|p| p.kind == "trajectory")
        .map(|p| p.name.as_str())
        .collect();
    let criteria = recommendation::criteria_of(m);
    let mut opened = false;
    for robot in robots {
        let set = robot_reference_set(results, robot, reference_set);
        let rows = applying_rows(results, robot, &set);
        let Some(ws) = rows.iter().copied().find(|r| r.method == workspace.id) else {
            continue;
        };
        if !rows.iter().any(|r| m.is_distribution(&r.method)) {
            continue;
        }
        if !opened {
            doc.heading(2, "Which method to run");
            opened = true;
        }
        let on_trajectories: Vec<&SummaryRow> = trajectories
            .iter()
            .flat_map(|t| applying_rows(results, robot, t))
            .collect();
        let profile: Vec<&crate::data::ProfileRow> = results
            .profile
            .iter()
            .filter(|p| p.robot == *robot && p.pose_set == set)
            .collect();
        let inputs = recommendation::Inputs {
            ws,
            rows: &rows,
            trajectory_rows: &on_trajectories,
            profile: &profile,
        };
        recommendation::recommendation(m, &criteria, &inputs, doc);
    }
}

pub(super) fn robot_section(
    results: &Results,
    robot: &str,
    set: &str,
    rows: &[&SummaryRow],
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let m = &results.manifest;
    doc.heading(2, format!("Robot `{robot}`, pose set `{set}`"));
    let workspace = m
        .workspace_method()
        .and_then(|w| rows.iter().find(|r| r.method == w.id));
    let ws_pct = workspace.map_or(f64::NAN, |r| r.admissible_percent);
    if let Some(ws) = workspace {
        doc.para(format!(
            "{} poses; the static workspace W_S (poses where some tensions within the limits balance the required wrench) holds {} % of them.",
            ws.poses,
            fmt(ws_pct)
        ));
    }
    workspaces(m, set, workspace.copied(), rows, doc);
    orientation_workspaces(results, robot, set, doc);
    profile(results, robot, set, doc);
    let families = families_of(m, rows);
    comparison(results, robot, set, rows, &families, doc)?;
    cables::cables(results, robot, set, rows, doc)?;
    if let Some(ws) = workspace {
        findings(m, ws, rows, doc);
    }
    for family in &families {
        let fam_rows: Vec<&SummaryRow> = rows
            .iter()
            .copied()
            .filter(|r| r.family == family.name)
            .collect();
        family_section(results, robot, set, family, &fam_rows, ws_pct, doc)?;
    }
    timing(results, robot, set, rows, doc)
}

#[cfg(test)]
pub(super) mod tests {
    use super::findings::{balance_sentence, ceiling_sentence, shortfall, time_sentence};
    use super::slices::file_part;
    use crate::charts::significant;
    use crate::data::SummaryRow;

    #[test]
    fn list_values_become_safe_file_name_parts() {
        assert_eq!(file_part("[1, 2.5, 1]"), "1_2.5_1");
        assert_eq!(file_part("lower"), "lower");
        assert!(cablebench_results::is_safe_name(&file_part(
            "[1e-3, 2/3, ../x]"
        )));
    }

    #[test]
    fn small_shares_keep_three_significant_digits() {
        // The findings' shares of W_S, with the formatter they use.
        assert_eq!(significant(0.0, 3), "0");
        assert_eq!(significant(0.000_657_2, 3), "0.000657");
        assert_eq!(significant(0.073, 3), "0.0730");
        assert_eq!(significant(12.34, 3), "12.3");
    }

    /// A summary row with only what the findings read.
    pub(super) fn row(method: &str, admissible_poses: u64, poses: u64) -> SummaryRow {
        SummaryRow {
            robot: "r".into(),
            pose_set: "grid".into(),
            method: method.into(),
            family: "f".into(),
            label: method.to_uppercase(),
            poses,
            admissible_poses,
            admissible_percent: 100.0 * admissible_poses as f64 / poses as f64,
            params: Default::default(),
            mean_mu: Some(1.0),
            median_ns: 1.0,
            p95_ns: 1.0,
            p99_ns: f64::NAN,
            max_ns: 1,
            median_iterations: 0.0,
            max_iterations: 0,
            statuses: Default::default(),
            continuity: None,
            inadmissible_longest: None,
            admissible_in_reference: None,
            warm: None,
            mu: None,
            balance: None,
            exact_quantiles: true,
            outputs: Default::default(),
            output_means: Default::default(),
        }
    }

    #[test]
    fn the_findings_tell_a_few_missed_poses_from_a_missed_region() {
        // W_S: 10000 of 20000 poses; a near miss is at most 10 of them (0.1 %).
        let ws = row("ws", 10_000, 20_000);
        let one = row("one", 9_999, 20_000);
        let ten = row("ten", 9_990, 20_000);
        let region = row("region", 9_989, 20_000);
        let half = row("half", 5_000, 20_000);
        assert_eq!(shortfall(&ws, &[], false), "");
        // When no method reaches all of W_S, the sentence counts all of them, not "the other".
        assert!(shortfall(&ws, &[&one], true).starts_with("The only method falls short"));
        assert!(shortfall(&ws, &[&one, &ten], true).starts_with("All 2 fall short"));
        assert_eq!(
            shortfall(&ws, &[&one, &ten], false),
            "The other 2 fall short of it by at most 10 of its 10000 poses (0.100 %). "
        );
        assert_eq!(
            shortfall(&ws, &[&one, &half], false),
            "The other 2 fall short of it: ONE (`one`) by at most 1 of its 10000 poses \
             (0.0100 %), the other one down to 25.00 % for HALF (`half`). "
        );
        assert_eq!(
            shortfall(&ws, &[&one, &ten, &region, &half], false),
            "The other 4 fall short of it: 2 of them by at most 10 of its 10000 poses (0.100 %), \
             the other 2 down to 25.00 % for HALF (`half`). "
        );
        assert_eq!(
            shortfall(&ws, &[&region, &half], false),
            "The other 2 fall short of it, down to 25.00 % for HALF (`half`). "
        );
    }

    /// Stiffness on the common poses: methods within 0.1 % of each other are said not to
    /// differ (the table's four digits cannot show it), a real difference names the stiffest
    /// and softest with the gap, and the stiffness workspace's share is the admissible share
    /// times the share of admissible poses within the bound, ties as ties.
    #[test]
    fn stiffness_sentences_say_when_the_methods_do_not_differ() {
        use super::cables::{stiffness_sentence, stiffness_workspace_findings};
        let with = |method: &str, kt: f64, within: f64| {
            let mut r = row(method, 50, 100);
            r.output_means
                .insert("common_stiffness_translation".into(), kt);
            r.output_means
                .insert("stiffness_within_bound".into(), within);
            r
        };
        let (a, b) = (with("a", 11_221.19, 0.5), with("b", 11_220.73, 0.5));
        let close = stiffness_sentence(&[&a, &b], true);
        assert!(
            close.contains("spans only 11220.73 to 11221.19 (0.0041 % apart)")
                && close.contains("no reason to prefer"),
            "{close}"
        );
        let c = with("c", 9_000.0, 0.2);
        let apart = stiffness_sentence(&[&a, &b, &c], true);
        assert!(
            apart.starts_with(
                "A (`a`) and B (`b`) keep the platform stiffest (mean K_t on the common poses 11221)"
            ) && apart.contains("C (`c`) leaves it softest (9000), 20 % less"),
            "{apart}"
        );
        assert!(apart.ends_with("the tensions' geometric part of K separates the methods."));
        let d = with("d", 11_100.0, 0.5);
        let small = stiffness_sentence(&[&a, &d], true);
        assert!(
            small.contains("D (`d`) leaves it softest (11100), 1.1 % less, only a little"),
            "{small}"
        );
        let share = stiffness_workspace_findings(&[&a, &b, &c], "K_t ≥ 10000");
        assert!(
            share.contains(
                "25.00 % of the box for A (`a`) and B (`b`), down to 10.00 % for C (`c`)"
            ),
            "{share}"
        );
        let same = stiffness_workspace_findings(&[&a, &b], "K_t ≥ 10000");
        assert!(
            same.starts_with("Every method's stiffness workspace"),
            "{same}"
        );
    }

    /// Ties at the best mean μ are named as ties, and a single method or equal times never
    /// give a range "from X to X" (the paper report said "ranges from 724 ns for A to 724 ns
    /// for A").
    #[test]
    fn ties_and_single_methods_read_as_such() {
        let mut a = row("a", 10, 10);
        let mut b = row("b", 10, 10);
        let mut c = row("c", 10, 10);
        (a.mean_mu, b.mean_mu, c.mean_mu) = (Some(2.0), Some(2.0), Some(3.0));
        let tie = balance_sentence(&[&a, &b, &c], false);
        assert!(
            tie.contains("2 methods tie for the best balance")
                && tie.contains("A (`a`) and B (`b`)"),
            "{tie}"
        );
        c.mean_mu = Some(1.0);
        let best = balance_sentence(&[&a, &b, &c], true);
        assert!(
            best.starts_with("Among all methods, C (`c`) balances tensions best"),
            "{best}"
        );
        let one = balance_sentence(&[&a], false);
        assert!(
            one.starts_with("A (`a`) balances tensions at mean μ"),
            "{one}"
        );
        let single = time_sentence(&[&a]);
        assert!(single.starts_with("A (`a`) takes"), "{single}");
        assert!(!single.contains("ranges"), "{single}");
        let equal = time_sentence(&[&a, &b]);
        assert!(equal.starts_with("Each of them takes"), "{equal}");
        b.median_ns = 5.0;
        let robot = cablebench_results::RobotRecord {
            id: "r".into(),
            name: "r".into(),
            cables: 2,
            tension_min: vec![0.0, 1.0],
            tension_max: vec![200.0, 100.0],
            inertia: false,
            source: None,
            pose_sets: None,
            geometry: None,
            cable_properties: None,
        };
        let ceiling = ceiling_sentence(&robot);
        assert!(
            ceiling.contains("μ is at most 100.00 for this robot"),
            "{ceiling}"
        );
        let range = time_sentence(&[&a, &b]);
        assert!(
            range.contains("ranges from") && range.contains("for B (`b`)"),
            "{range}"
        );
    }
}
