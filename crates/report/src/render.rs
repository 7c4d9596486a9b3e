//! Building the report document once and writing it as Markdown and as HTML.
//!
//! Everything is driven by the manifest's description of the run: its methods (label, series,
//! parameters, role) and its families (title, parameters, sweep axis). No family is named
//! here; paper-specific words come only from the experiment's `published:` block.

use crate::charts::{self, render_svg, Point};
use crate::data::{load, ProfileRow, Results, SliceData};
use crate::raster;
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use cablebench_results::{
    FamilyRecord, Manifest, MethodRecord, OutputRecord, ParamRecord, Role, ADMISSIBILITY_FILE,
    PROFILE_FILE,
};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The files a report wrote.
#[derive(Debug, Clone)]
pub struct ReportFiles {
    /// The report folder.
    pub dir: PathBuf,
    /// Every file written, relative to `dir`.
    pub files: Vec<String>,
}

enum Block {
    Heading(u8, String),
    Para(String),
    Table {
        header: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    Figure {
        caption: String,
        svg: String,
        png: String,
        svg_file: String,
    },
}

/// The document under construction and the files written so far.
pub(crate) struct Doc {
    out_dir: PathBuf,
    blocks: Vec<Block>,
    files: Vec<String>,
}

impl Doc {
    pub(crate) fn heading(&mut self, level: u8, text: impl Into<String>) {
        self.blocks.push(Block::Heading(level, text.into()));
    }

    pub(crate) fn para(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Para(text.into()));
    }

    pub(crate) fn table(&mut self, header: Vec<String>, rows: Vec<Vec<String>>) {
        self.blocks.push(Block::Table { header, rows });
    }

    fn png_path(&self, stem: &str) -> PathBuf {
        self.out_dir.join(format!("{stem}.png"))
    }

    pub(crate) fn figure(
        &mut self,
        stem: &str,
        svg: Result<String, String>,
        caption: String,
    ) -> Result<(), ReportError> {
        let svg = svg.map_err(|message| ReportError::Write {
            path: self.png_path(stem),
            message,
        })?;
        add_figure(
            &self.out_dir,
            stem,
            svg,
            caption,
            &mut self.blocks,
            &mut self.files,
        )
    }
}

pub(crate) fn fmt(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:.2}")
    }
}

/// [`fmt`] of a value that may be null (a dash).
pub(crate) fn fmt_opt(v: Option<f64>) -> String {
    fmt(v.unwrap_or(f64::NAN))
}

fn fmt_diff(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:+.2}")
    }
}

/// A size in bytes, in the largest unit (decimal: kB, MB, GB) that keeps it at least 1.
fn fmt_bytes(bytes: u64) -> String {
    let v = bytes as f64;
    match v {
        _ if v >= 1e9 => format!("{:.2} GB", v / 1e9),
        _ if v >= 1e6 => format!("{:.1} MB", v / 1e6),
        _ if v >= 1e3 => format!("{:.1} kB", v / 1e3),
        _ => format!("{bytes} B"),
    }
}

pub(crate) fn fmt_count(v: f64) -> String {
    if v.is_nan() {
        "–".into()
    } else {
        format!("{v:.0}")
    }
}

/// A sweep-axis value as a column heading: `3`, `2.5`, `∞`.
fn sweep_label(v: f64) -> String {
    if v == f64::INFINITY {
        "∞".into()
    } else {
        cablebench_results::format_number(v)
    }
}

/// The first `n` characters of `s` (not bytes: manifest strings may be multibyte).
fn prefix(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

fn published_of(m: &Manifest, method: &str) -> (Option<f64>, Option<f64>) {
    m.published
        .as_ref()
        .and_then(|p| p.methods.get(method).copied())
        .unwrap_or((None, None))
}

/// The publication's label for the series of `method`, when a published series matches it.
fn series_label(m: &Manifest, method: &MethodRecord) -> Option<String> {
    let same = |a: &ParamRecord, b: &ParamRecord| match (a.as_number(), b.as_number()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    };
    m.published.as_ref()?.series.iter().find_map(|s| {
        (s.family == method.family
            && s.params
                .iter()
                .all(|(k, v)| method.params.get(k).is_some_and(|x| same(x, v))))
        .then(|| s.label.clone())
    })
}

/// The publication's name for figure kind `key` (`coverage`, `mu`, `slices`).
fn figure_label(m: &Manifest, key: &str) -> Option<String> {
    m.published.as_ref()?.figures.get(key).cloned()
}

/// Failures by status: every status but `solved`, with its count.
fn failures(r: &SummaryRow) -> String {
    let parts: Vec<String> = r
        .statuses
        .iter()
        .filter(|(s, &c)| s.as_str() != "solved" && c > 0)
        .map(|(s, c)| format!("{s} {c}"))
        .collect();
    if parts.is_empty() {
        "–".into()
    } else {
        parts.join(", ")
    }
}

/// Whether the method ran at all on this row's robot.
fn applies(r: &SummaryRow) -> bool {
    r.status("unsupported") < r.poses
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
const STAGING_PREFIX: &str = ".report.tmp-";

/// Removes the staging folders of earlier reports into `out_dir` (a killed report's, or one
/// interrupted a second time). Call with the folder's lock held.
fn remove_stale_staging(out_dir: &Path) {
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
fn is_report_file(name: &str) -> bool {
    name == "README.md" || name == "report.html" || name.ends_with(".svg") || name.ends_with(".png")
}

/// Moves the staged report into `out_dir` (one rename per file) and removes the files of an
/// earlier report that this one no longer has.
fn publish(staging: &Path, out_dir: &Path, files: &[String]) -> Result<(), ReportError> {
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

/// Writes every file of the report into `dir`; returns their names.
fn write_report(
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
    for robot in &robots {
        // Methods that do not apply to this robot (every row `unsupported`) are left out.
        let rows: Vec<&SummaryRow> = results
            .summary
            .iter()
            .filter(|r| &r.robot == robot && r.pose_set == reference_set && applies(r))
            .collect();
        if !rows.is_empty() {
            robot_section(results, robot, &reference_set, &rows, &mut doc)?;
        }
    }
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
    crate::trajectories::trajectories(results, &mut doc)?;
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

fn provenance(m: &Manifest) -> String {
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
fn outputs_sentence(m: &Manifest) -> String {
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
fn settings_sentence(m: &Manifest) -> String {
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

/// The families with distribution methods among `rows`, in manifest order.
fn families_of<'a>(m: &'a Manifest, rows: &[&SummaryRow]) -> Vec<&'a FamilyRecord> {
    m.families
        .iter()
        .filter(|f| {
            rows.iter().any(|r| {
                r.family == f.name
                    && m.method(&r.method)
                        .is_some_and(|x| x.role == Role::Distribution)
            })
        })
        .collect()
}

fn robot_section(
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

/// For a box crossed with an orientation grid: per method, the positions it admits at every
/// orientation (the total-orientation workspace) and at some orientation, with their volumes.
fn orientation_workspaces(results: &Results, robot: &str, set: &str, doc: &mut Doc) {
    let Some(ow) = results
        .orientation_workspaces
        .iter()
        .find(|o| o.robot == robot && o.pose_set == set)
    else {
        return;
    };
    let m = &results.manifest;
    let step = m
        .pose_sets
        .iter()
        .find(|p| p.name == set)
        .and_then(|p| p.step);
    doc.heading(3, "Orientation workspaces");
    doc.para(format!(
        "This box is crossed with {} orientations: {} positions × {} orientations. Per method, the positions where it is admissible at every orientation (the total-orientation workspace) and at some orientation{}.",
        ow.orientations,
        ow.positions,
        ow.orientations,
        match step {
            Some(_) => ", with their volumes (positions times the grid cell, step³, in the robot's length unit³)",
            None => "",
        }
    ));
    let pct = |k: usize| fmt(100.0 * k as f64 / ow.positions.max(1) as f64);
    let volume = |k: usize| {
        step.map_or("–".to_string(), |h| {
            format!("{:.3}", k as f64 * h * h * h)
        })
    };
    let table: Vec<Vec<String>> = ow
        .methods
        .iter()
        .map(|(id, every, some)| {
            let label = m.method(id).map_or(id.clone(), |x| x.label.clone());
            vec![
                label,
                format!("`{id}`"),
                every.to_string(),
                pct(*every),
                volume(*every),
                some.to_string(),
                pct(*some),
                volume(*some),
            ]
        })
        .collect();
    doc.table(
        [
            "method",
            "id",
            "every orientation",
            "% of positions",
            "volume",
            "some orientation",
            "% of positions",
            "volume",
        ]
        .map(String::from)
        .to_vec(),
        table,
    );
}

/// The workspace profile by height (`profile.parquet`): per z level of the grid, the share of
/// its poses in W_S and the range of the methods' coverage, with the methods at both ends.
fn profile(results: &Results, robot: &str, set: &str, doc: &mut Doc) {
    let rows: Vec<&ProfileRow> = results
        .profile
        .iter()
        .filter(|p| p.robot == robot && p.pose_set == set)
        .collect();
    let mut levels: Vec<f64> = rows.iter().map(|p| p.z).collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup();
    if levels.len() < 2 {
        return;
    }
    let m = &results.manifest;
    let workspace = m.workspace_method().map(|w| w.id.as_str());
    let label = |id: &str| m.method(id).map_or(id.to_string(), |x| x.label.clone());
    let pct = |p: &ProfileRow| 100.0 * p.admissible as f64 / p.poses.max(1) as f64;
    doc.heading(3, "Workspace profile by height");
    doc.para(format!(
        "Per z level of the grid ({} levels, from `{PROFILE_FILE}`): the share of the level's poses in W_S, and the lowest and highest share admissible over the {} distribution methods, with the method at each end (the first in result order on ties).",
        levels.len(),
        m.methods.iter().filter(|x| x.role == Role::Distribution).count()
    ));
    let table: Vec<Vec<String>> = levels
        .iter()
        .map(|&z| {
            let at: Vec<&&ProfileRow> = rows.iter().filter(|p| p.z == z).collect();
            let ws = at.iter().find(|p| Some(p.method.as_str()) == workspace);
            let methods: Vec<&&&ProfileRow> = at
                .iter()
                .filter(|p| {
                    m.method(&p.method)
                        .is_some_and(|x| x.role == Role::Distribution)
                })
                .collect();
            let low = methods
                .iter()
                .copied()
                .reduce(|a, b| if pct(b) < pct(a) { b } else { a });
            let high = methods
                .iter()
                .copied()
                .reduce(|a, b| if pct(b) > pct(a) { b } else { a });
            let end = |p: Option<&&&ProfileRow>| {
                p.map_or(("–".into(), "–".into()), |p| {
                    (fmt(pct(p)), label(&p.method))
                })
            };
            let ((low_pct, low_label), (high_pct, high_label)) = (end(low), end(high));
            vec![
                fmt(z),
                ws.map_or("–".into(), |p| p.poses.to_string()),
                ws.map_or("–".into(), |p| fmt(pct(p))),
                low_pct,
                low_label,
                high_pct,
                high_label,
            ]
        })
        .collect();
    doc.table(
        [
            "z",
            "poses",
            "W_S %",
            "lowest %",
            "method",
            "highest %",
            "method",
        ]
        .map(String::from)
        .to_vec(),
        table,
    );
}

/// The workspace analyses other than the static workspace (the wrench-feasible workspace...):
/// their coverage beside W_S.
fn workspaces(
    m: &Manifest,
    set: &str,
    static_ws: Option<&SummaryRow>,
    rows: &[&SummaryRow],
    doc: &mut Doc,
) {
    let others: Vec<&SummaryRow> = rows
        .iter()
        .copied()
        .filter(|r| {
            m.method(&r.method)
                .is_some_and(|x| x.role == Role::Workspace)
                && static_ws.is_none_or(|w| w.method != r.method)
        })
        .collect();
    if others.is_empty() {
        return;
    }
    // The measure of one grid cell: a box's cell is a cube of the step, a slice's a square;
    // a list of poses has none, nor has a box crossed with orientations (a pose is not a cell).
    let info = m.pose_sets.iter().find(|p| p.name == set);
    let cell =
        info.filter(|p| p.orientations.is_none())
            .and_then(|p| match (p.kind.as_str(), p.step) {
                ("box", Some(h)) => Some((h * h * h, "volume", "³")),
                ("slice", Some(h)) => Some((h * h, "area", "²")),
                _ => None,
            });
    doc.heading(3, "Workspaces");
    let measure_note = match cell {
        Some((_, what, power)) => format!(
            " Its {what} is its number of grid poses times the grid cell's (step{power}), in the robot's length unit{power}."
        ),
        None => String::new(),
    };
    doc.para(format!("Each workspace analysis: the share of the pose set inside it and, beside the static workspace W_S, the share of W_S it keeps.{measure_note}"));
    let measure = |r: &SummaryRow| {
        cell.map_or("–".to_string(), |(c, _, _)| {
            format!("{:.3}", r.admissible_poses as f64 * c)
        })
    };
    let mut table: Vec<Vec<String>> = static_ws
        .map(|w| {
            vec![
                "static workspace W_S".to_string(),
                format!("`{}`", w.method),
                fmt(w.admissible_percent),
                "100.00".to_string(),
                measure(w),
                charts::format_duration(w.median_ns),
            ]
        })
        .into_iter()
        .collect();
    table.extend(others.iter().map(|r| {
        let of_ws = static_ws
            .filter(|w| w.admissible_poses > 0)
            .map_or(f64::NAN, |w| {
                100.0 * r.admissible_poses as f64 / w.admissible_poses as f64
            });
        vec![
            r.label.clone(),
            format!("`{}`", r.method),
            fmt(r.admissible_percent),
            fmt(of_ws),
            measure(r),
            charts::format_duration(r.median_ns),
        ]
    }));
    let measure_header = cell.map_or("measure".to_string(), |(_, what, power)| {
        format!("{what} (unit{power})")
    });
    let header = [
        "workspace".to_string(),
        "id".into(),
        "% of poses".into(),
        "% of W_S".into(),
        measure_header,
        "median time".into(),
    ];
    doc.table(header.to_vec(), table);
    let outputs: Vec<OutputRecord> = m
        .families
        .iter()
        .filter(|f| others.iter().any(|r| r.family == f.name))
        .flat_map(|f| f.outputs.iter().cloned())
        .collect();
    output_table(&outputs, &others, doc);
}

/// The largest share of the static workspace's poses a method may miss and still be counted,
/// in the findings, among those that fall short of it by a few poses rather than by a region.
const NEAR_MISS: f64 = 1e-3;

/// A method as the findings name it: its label and, in code, its id.
fn named(r: &SummaryRow) -> String {
    format!("{} (`{}`)", r.label, r.method)
}

/// The section's conclusions, generated from its rows so that they cannot go stale: which
/// methods are admissible on the whole static workspace, which of those balance tensions best,
/// and what they cost per solve.
fn findings(m: &Manifest, ws: &SummaryRow, rows: &[&SummaryRow], doc: &mut Doc) {
    let mut methods: Vec<&SummaryRow> = rows
        .iter()
        .copied()
        .filter(|r| {
            m.method(&r.method)
                .is_some_and(|x| x.role == Role::Distribution)
                && r.status("unsupported") != r.poses
        })
        .collect();
    if methods.is_empty() {
        return;
    }
    methods.sort_by(|a, b| a.label.cmp(&b.label));
    let (full, partial): (Vec<&SummaryRow>, Vec<&SummaryRow>) = methods
        .iter()
        .copied()
        .partition(|r| r.admissible_poses == ws.admissible_poses);
    let mut text = String::from("**Findings.** ");
    if full.is_empty() {
        text.push_str("No method is admissible on the whole static workspace. ");
    } else {
        text.push_str(&format!(
            "{} of {} methods are admissible on the whole static workspace ({} % of the poses): {}. ",
            full.len(),
            methods.len(),
            fmt(ws.admissible_percent),
            full.iter().map(|r| named(r)).collect::<Vec<_>>().join(", ")
        ));
    }
    text.push_str(&shortfall(ws, &partial, full.is_empty()));
    let pool = if full.is_empty() { &methods } else { &full };
    text.push_str(&balance_sentence(pool, full.is_empty()));
    if let Some(robot) = m.robots.iter().find(|r| r.id == ws.robot) {
        text.push_str(&ceiling_sentence(robot));
    }
    text.push_str(&time_sentence(pool));
    doc.para(text);
}

/// `text` with its first letter upper-case, to begin a sentence with a label.
fn capitalized(text: &str) -> String {
    let mut chars = text.chars();
    chars.next().map_or(String::new(), |first| {
        first.to_uppercase().chain(chars).collect()
    })
}

/// The findings' sentence on the ceiling of μ for `robot`: on admissible tensions
/// `μ = max_i |f_i − f_mid,i| ≤ max_i (f_max,i − f_min,i) / 2`, reached when a cable is at a
/// limit, so a reader can tell how far from it the methods' means are and how little room
/// there is to tell them apart. Empty for a robot without cables.
fn ceiling_sentence(robot: &cablebench_results::RobotRecord) -> String {
    let ceiling = robot
        .tension_min
        .iter()
        .zip(&robot.tension_max)
        .map(|(lo, hi)| 0.5 * (hi - lo))
        .fold(f64::NEG_INFINITY, f64::max);
    if !ceiling.is_finite() {
        return String::new();
    }
    format!(
        "On admissible tensions μ is at most {} for this robot (half its widest tension range, reached with a cable at a limit). ",
        fmt(ceiling)
    )
}

/// Names `items` as prose: `a`, `a and b`, `a, b and c`.
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// The findings' sentence on balance among `pool` (the methods admissible on all of the static
/// workspace, or all methods when `all` is set): the best mean μ and every method tied at it,
/// or, for a single method, its own.
fn balance_sentence(pool: &[&SummaryRow], all: bool) -> String {
    let finite: Vec<&&SummaryRow> = pool.iter().filter(|r| r.mean_mu.is_some()).collect();
    let Some(best) = finite
        .iter()
        .filter_map(|r| r.mean_mu)
        .min_by(f64::total_cmp)
    else {
        return String::new();
    };
    if let [only] = pool {
        return format!(
            "{} balances tensions at mean μ {}. ",
            named(only),
            fmt(best)
        );
    }
    let tied: Vec<String> = finite
        .iter()
        .filter(|r| r.mean_mu == Some(best))
        .map(|r| named(r))
        .collect();
    let among = if all { "all methods" } else { "those" };
    if tied.len() == 1 {
        format!(
            "Among {among}, {} balances tensions best (mean μ {}). ",
            tied[0],
            fmt(best)
        )
    } else {
        format!(
            "Among {among}, {} methods tie for the best balance (mean μ {}): {}. ",
            tied.len(),
            fmt(best),
            and_list(&tied)
        )
    }
}

/// The findings' sentence on the median time per solve over `pool`: its range, or the one time
/// when a single method (or every method) takes it.
fn time_sentence(pool: &[&SummaryRow]) -> String {
    let timed: Vec<&&SummaryRow> = pool.iter().filter(|r| r.median_ns.is_finite()).collect();
    let fast = timed
        .iter()
        .min_by(|a, b| a.median_ns.total_cmp(&b.median_ns));
    let slow = timed
        .iter()
        .max_by(|a, b| a.median_ns.total_cmp(&b.median_ns));
    let (Some(fast), Some(slow)) = (fast, slow) else {
        return String::new();
    };
    if timed.len() == 1 {
        format!(
            "{} takes {} per solve (median).",
            capitalized(&named(fast)),
            charts::format_duration(fast.median_ns)
        )
    } else if fast.median_ns == slow.median_ns {
        format!(
            "Each of them takes {} per solve (median).",
            charts::format_duration(fast.median_ns)
        )
    } else {
        format!(
            "Median time per solve ranges from {} for {} to {} for {}.",
            charts::format_duration(fast.median_ns),
            named(fast),
            charts::format_duration(slow.median_ns),
            named(slow)
        )
    }
}

/// The findings' sentence on the methods admissible on less than the static workspace `ws`:
/// how many, those that miss only a sliver of it (at most [`NEAR_MISS`] of its poses, such as
/// poses where the limits can be met only within the admissibility tolerance) told apart from
/// those that miss a region of it, and the lowest share. Empty when `partial` is; `every`
/// says that `partial` is every method (none reaches all of the static workspace).
fn shortfall(ws: &SummaryRow, partial: &[&SummaryRow], every: bool) -> String {
    if partial.is_empty() {
        return String::new();
    }
    let missed = |r: &SummaryRow| ws.admissible_poses.saturating_sub(r.admissible_poses);
    let (near, far): (Vec<&SummaryRow>, Vec<&SummaryRow>) = partial
        .iter()
        .copied()
        .partition(|r| (missed(r) as f64) <= NEAR_MISS * ws.admissible_poses as f64);
    let mut text = if every && partial.len() == 1 {
        "The only method falls short of it".to_string()
    } else if every {
        format!("All {} fall short of it", partial.len())
    } else {
        format!("The other {} fall short of it", partial.len())
    };
    if let Some(most) = near.iter().map(|r| missed(r)).max() {
        let share = 100.0 * most as f64 / ws.admissible_poses.max(1) as f64;
        let by = format!(
            "by at most {} of its {} poses ({} %)",
            most,
            ws.admissible_poses,
            charts::significant(share, 3)
        );
        match (far.is_empty(), near.len()) {
            (true, _) => text.push_str(&format!(" {by}")),
            (false, 1) => text.push_str(&format!(": {} {by}", named(near[0]))),
            (false, n) => text.push_str(&format!(": {n} of them {by}")),
        }
    }
    if let Some(worst) = far
        .iter()
        .min_by(|a, b| a.admissible_percent.total_cmp(&b.admissible_percent))
    {
        let others = match (near.is_empty(), far.len()) {
            (true, _) => String::new(),
            (false, 1) => " the other one".to_string(),
            (false, n) => format!(" the other {n}"),
        };
        text.push_str(&format!(
            ",{others} down to {} % for {}",
            fmt(worst.admissible_percent),
            named(worst)
        ));
    }
    text.push_str(". ");
    text
}

/// Across families: one table, coverage against mean μ and coverage against time.
fn comparison(
    results: &Results,
    robot: &str,
    set: &str,
    rows: &[&SummaryRow],
    families: &[&FamilyRecord],
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let m = &results.manifest;
    let distribution: Vec<&SummaryRow> = rows
        .iter()
        .copied()
        .filter(|r| {
            m.method(&r.method)
                .is_some_and(|x| x.role == Role::Distribution)
        })
        .collect();
    if distribution.is_empty() {
        return Ok(());
    }
    doc.heading(3, "All methods compared");
    // Results written before the μ quantiles existed have none: their columns are left out.
    let quantiles = distribution.iter().any(|r| r.mu.is_some());
    let sketched = format!(
        ", the median and 95th percentile of ‖f − f_mid‖_∞ over the same poses (from the summary's logarithmic sketch where a method has more than {} such poses: within {} % of the exact values)",
        cablebench_results::EXACT_QUANTILE_LIMIT,
        100.0 * cablebench_results::SKETCH_RELATIVE_ERROR
    );
    doc.para(format!("One row per method: the share of the pose set where its tensions are admissible, the force-distribution index μ (mean over those poses of ‖f − f_mid‖_∞, in the robot's force unit; lower is better balanced){} and the median time per solve.", if !quantiles { "" } else if distribution.iter().all(|r| r.exact_quantiles) { ", the median and 95th percentile of ‖f − f_mid‖_∞ over the same poses" } else { &sketched }));
    let table = distribution
        .iter()
        .map(|r| {
            let mut row = vec![
                r.label.clone(),
                format!("`{}`", r.method),
                fmt(r.admissible_percent),
                fmt_opt(r.mean_mu),
            ];
            if quantiles {
                row.extend([r.mu.map(|m| m.median), r.mu.map(|m| m.p95)].map(fmt_opt));
            }
            row.push(charts::format_duration(r.median_ns));
            row
        })
        .collect();
    let mut header = vec!["method", "id", "admissible %", "mean μ"];
    if quantiles {
        header.extend(["median μ", "p95 μ"]);
    }
    header.push("median time");
    doc.table(header.into_iter().map(String::from).collect(), table);
    let groups: Vec<String> = families.iter().map(|f| f.title.clone()).collect();
    let group_of = |r: &SummaryRow| {
        families
            .iter()
            .position(|f| f.name == r.family)
            .unwrap_or(0)
    };
    let points = |y: &dyn Fn(&SummaryRow) -> (f64, f64)| -> Vec<Point> {
        distribution
            .iter()
            .map(|r| {
                let (x, y) = y(r);
                (r.method.clone(), x, y, group_of(r))
            })
            .collect()
    };
    let mu_points = points(&|r| (r.admissible_percent, r.mean_mu.unwrap_or(f64::NAN)));
    let stem = format!("compare-mu-{robot}");
    let title = format!("Admissible share against balance ({robot}, {set})");
    let svg = render_svg!((1000, 620), |root| {
        charts::labelled_scatter(
            &root,
            &title,
            &mu_points,
            &groups,
            ("admissible poses (%)", "mean μ = mean ‖f − f_mid‖_∞"),
            false,
            None,
        )
    });
    doc.figure(
        &stem,
        svg,
        format!("{title}: one point per method; right is more workspace, down is better balanced. Labels that would overlap are left out, and \"m (+k)\" marks k more methods at the same place; the table above lists them all."),
    )?;
    let time_points = points(&|r| (r.median_ns, r.admissible_percent));
    let stem = format!("compare-time-{robot}");
    let title = format!("Admissible share against time per solve ({robot}, {set})");
    let svg = render_svg!((1000, 620), |root| {
        charts::labelled_scatter(
            &root,
            &title,
            &time_points,
            &groups,
            ("median time per solve (log scale)", "admissible poses (%)"),
            true,
            Some((0.0, 100.0)),
        )
    });
    doc.figure(
        &stem,
        svg,
        format!("{title}: one point per method; left is faster, up is more workspace (labels as in the previous figure)."),
    )
}

/// The variants of one family: a table of every statistic and, along the sweep axis, the
/// coverage and μ matrices and a bar chart.
fn family_section(
    results: &Results,
    robot: &str,
    set: &str,
    family: &FamilyRecord,
    rows: &[&SummaryRow],
    ws_pct: f64,
    doc: &mut Doc,
) -> Result<(), ReportError> {
    doc.heading(3, format!("{} (`{}`)", family.title, family.name));
    doc.para(family.summary.clone());
    let table = rows
        .iter()
        .map(|r| {
            vec![
                r.label.clone(),
                fmt(r.admissible_percent),
                fmt_opt(r.mean_mu),
                charts::format_duration(r.median_ns),
                charts::format_duration(r.p95_ns),
                charts::format_duration(r.max_ns as f64),
                format!(
                    "{} / {}",
                    fmt_count(r.median_iterations),
                    fmt_count(f64::from(r.max_iterations))
                ),
                failures(r),
            ]
        })
        .collect();
    doc.table(
        [
            "variant",
            "admissible %",
            "mean μ",
            "median time",
            "p95 time",
            "max time",
            "iterations (median / max)",
            "rows by status other than solved",
        ]
        .map(String::from)
        .to_vec(),
        table,
    );
    output_table(&family.outputs, rows, doc);
    if let Some(axis) = &family.sweep {
        sweep_tables(results, robot, set, family, axis, rows, ws_pct, doc)?;
    }
    Ok(())
}

/// The table of the per-pose outputs `outputs` of `rows`: minimum, median and maximum over the
/// poses where each is defined, with the outputs' meanings above it; nothing without values.
fn output_table(outputs: &[OutputRecord], rows: &[&SummaryRow], doc: &mut Doc) {
    let table: Vec<Vec<String>> = rows
        .iter()
        .flat_map(|r| {
            outputs.iter().filter_map(move |o| {
                r.outputs.get(&o.name).map(|[lo, mid, hi]| {
                    vec![
                        r.label.clone(),
                        format!("`{}`", o.name),
                        charts::significant(*lo, 4),
                        charts::significant(*mid, 4),
                        charts::significant(*hi, 4),
                    ]
                })
            })
        })
        .collect();
    if table.is_empty() {
        return;
    }
    let present: Vec<String> = outputs
        .iter()
        .filter(|o| rows.iter().any(|r| r.outputs.contains_key(&o.name)))
        .map(|o| format!("`{}` ({}): {}", o.name, o.unit, o.summary))
        .collect();
    doc.para(format!(
        "Per-pose outputs: minimum, median and maximum over the poses where each is defined. {}.",
        present.join("; ")
    ));
    doc.table(
        ["variant", "output", "min", "median", "max"]
            .map(String::from)
            .to_vec(),
        table,
    );
}

/// Series of a sweep family (label → rows by sweep value) in first-appearance order, and the
/// sorted sweep values.
type Series<'a> = Vec<(&'a MethodRecord, Vec<(f64, &'a SummaryRow)>)>;

fn series_of<'a>(m: &'a Manifest, axis: &str, rows: &[&'a SummaryRow]) -> (Series<'a>, Vec<f64>) {
    let mut series: Series<'a> = Vec::new();
    let mut values = Vec::new();
    for r in rows {
        let Some(method) = m.method(&r.method) else {
            continue;
        };
        let Some(v) = method.params.get(axis).and_then(ParamRecord::as_number) else {
            continue;
        };
        values.push(v);
        match series.iter_mut().find(|s| s.0.series == method.series) {
            Some(s) => s.1.push((v, r)),
            None => series.push((method, vec![(v, r)])),
        }
    }
    values.sort_by(f64::total_cmp);
    values.dedup();
    (series, values)
}

/// The row of `points` at sweep value `v`.
fn find<'a>(points: &[(f64, &'a SummaryRow)], v: f64) -> Option<&'a SummaryRow> {
    points.iter().find(|x| x.0 == v).map(|x| x.1)
}

fn sweep_tables(
    results: &Results,
    robot: &str,
    set: &str,
    family: &FamilyRecord,
    axis: &str,
    rows: &[&SummaryRow],
    ws_pct: f64,
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let m = &results.manifest;
    let has_paper = m.published.as_ref().is_some_and(|p| p.pose_set == set);
    let (series, values) = series_of(m, axis, rows);
    let mut header = vec!["series".to_string(), String::new(), "W_S".to_string()];
    header.extend(
        values
            .iter()
            .map(|v| format!("{axis} = {}", sweep_label(*v))),
    );
    let (coverage, balance) = sweep_matrices(m, has_paper, ws_pct, &series, &values);
    doc.heading(4, format!("Admissible percentage along {axis}"));
    doc.table(header.clone(), coverage);
    let mu_title = match figure_label(m, "mu").filter(|_| has_paper) {
        Some(l) => format!("Force-distribution index μ along {axis} ({l})"),
        None => format!("Force-distribution index μ along {axis}"),
    };
    doc.heading(4, mu_title);
    doc.para("μ = mean over the admissible poses of ‖f − f_mid‖_∞ (uniform grid), in the force unit of the robot.");
    let mut mu_header = header;
    mu_header.remove(2);
    doc.table(mu_header, balance);
    let groups: Vec<String> = values.iter().map(|v| sweep_label(*v)).collect();
    let bars: Vec<(String, Vec<Option<f64>>)> = series
        .iter()
        .map(|(method, points)| {
            (
                method.series.clone(),
                values
                    .iter()
                    .map(|&v| find(points, v).map(|r| r.admissible_percent))
                    .collect(),
            )
        })
        .collect();
    let stem = format!("sweep-{}-{robot}", family.name);
    let title = format!("Admissible percentage of {set} along {axis} ({robot})");
    let reference =
        (!ws_pct.is_nan()).then(|| (format!("static workspace {} %", fmt(ws_pct)), ws_pct));
    let svg = render_svg!((1000, 520), |root| charts::grouped_bars(
        &root,
        &title,
        &groups,
        &bars,
        reference.clone(),
        "admissible poses (%)",
        axis
    ));
    let caption = match figure_label(m, "coverage").filter(|_| has_paper) {
        Some(l) => format!("{l} — {title}. The dashed line is the static workspace."),
        None => format!("{title}. The dashed line is the static workspace."),
    };
    doc.figure(&stem, svg, caption)
}

/// The coverage and μ matrices of a sweep family: one row per series (with published and
/// difference rows where the publication gives values), one column per sweep value.
fn sweep_matrices(
    m: &Manifest,
    has_paper: bool,
    ws_pct: f64,
    series: &Series<'_>,
    values: &[f64],
) -> (Vec<Vec<String>>, Vec<Vec<String>>) {
    let ws_paper = m.published.as_ref().and_then(|p| p.static_workspace);
    let (mut coverage, mut balance) = (Vec::new(), Vec::new());
    for (method, points) in series {
        let label = match series_label(m, method).filter(|_| has_paper) {
            Some(l) => format!("{} ({l})", method.series),
            None => method.series.clone(),
        };
        let published = |r: Option<&SummaryRow>| {
            r.filter(|_| has_paper)
                .map_or((None, None), |r| published_of(m, &r.method))
        };
        let any_pct = values
            .iter()
            .any(|&v| published(find(points, v)).0.is_some());
        let any_mu = values
            .iter()
            .any(|&v| published(find(points, v)).1.is_some());
        let mut ours = vec![label.clone(), "cablebench".into(), fmt(ws_pct)];
        let mut paper = vec![
            label.clone(),
            "published".into(),
            ws_paper.map_or("–".into(), fmt),
        ];
        let mut diff = vec![
            String::new(),
            "difference".into(),
            ws_paper.map_or("–".into(), |v| fmt_diff(ws_pct - v)),
        ];
        let mut mu_ours = vec![label.clone(), "cablebench".into()];
        let mut mu_paper = vec![label, "published".into()];
        let mut mu_diff = vec![String::new(), "difference".into()];
        for &v in values {
            let r = find(points, v);
            let (pub_pct, pub_mu) = published(r);
            let pct = r.map_or(f64::NAN, |r| r.admissible_percent);
            let mu = r.and_then(|r| r.mean_mu).unwrap_or(f64::NAN);
            ours.push(fmt(pct));
            paper.push(pub_pct.map_or("–".into(), fmt));
            diff.push(pub_pct.map_or("–".into(), |p| fmt_diff(pct - p)));
            mu_ours.push(fmt(mu));
            mu_paper.push(pub_mu.map_or("–".into(), fmt));
            mu_diff.push(pub_mu.map_or("–".into(), |p| fmt_diff(mu - p)));
        }
        // Published rows only where the publication gives values; the label goes on the first
        // row of the group.
        if any_pct {
            ours[0] = String::new();
            coverage.extend([paper, ours, diff]);
        } else {
            coverage.push(ours);
        }
        if any_mu {
            mu_ours[0] = String::new();
            balance.extend([mu_paper, mu_ours, mu_diff]);
        } else {
            balance.push(mu_ours);
        }
    }
    (coverage, balance)
}

fn timing(
    results: &Results,
    robot: &str,
    set: &str,
    rows: &[&SummaryRow],
    doc: &mut Doc,
) -> Result<(), ReportError> {
    doc.heading(3, "Solver timing");
    doc.para(format!(
        "Wall time per solve on `{set}`, measured inside the run on {} with {} threads (the static-workspace test and every method of a pose share one factorization of W, timed separately; median and p95 from a histogram within {:.1} %). Shared machines are noisy: compare medians within one run.",
        results.manifest.cpu,
        results.manifest.threads,
        100.0 * cablebench_results::TIME_QUANTILE_RELATIVE_ERROR
    ));
    let timing_rows: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                format!("`{}`", r.method),
                fmt_count(r.median_ns),
                fmt_count(r.p95_ns),
                fmt_count(r.max_ns as f64),
                if r.median_ns > 0.0 {
                    format!("{:.0}", 1e9 / r.median_ns)
                } else {
                    "–".into()
                },
            ]
        })
        .collect();
    doc.table(
        [
            "method",
            "median ns",
            "p95 ns",
            "max ns",
            "solves/s (median)",
        ]
        .map(String::from)
        .to_vec(),
        timing_rows,
    );
    let bars: Vec<(String, f64, f64)> = rows
        .iter()
        .map(|r| (r.method.clone(), r.median_ns, r.p95_ns))
        .collect();
    let stem = format!("timing-{robot}");
    let height = 90 + 18 * bars.len() as u32;
    let title = format!("Time per solve ({robot}, {set})");
    let svg = render_svg!((1000, height), |root| {
        charts::timing_bars(&root, &title, &bars)
    });
    doc.figure(
        &stem,
        svg,
        format!("{title}: median (bar) and p95 (tick), log scale."),
    )
}

/// The bench command's records (`bench/*.json`): whole-stage wall times, as measured.
fn measured_speed(results: &Results, doc: &mut Doc) {
    if results.bench.is_empty() {
        return;
    }
    let m = &results.manifest;
    let robots = results
        .summary
        .iter()
        .map(|r| r.robot.as_str())
        .collect::<BTreeSet<_>>()
        .len();
    doc.heading(2, "Measured speed");
    doc.para(format!(
        "Wall times measured with `cablebench bench FILE --repeat K --record {}`, from the records in `{}/`: the solve stage (every pose's W, its factorization, the static-workspace test, which always runs, and the methods named by `--method`, on the robots and pose sets named by `--robot` and `--pose-set`); \"solve + write\" adds building and writing the Parquet files. Median of the repetitions. \"Over the test\" is the time beyond a record of the static-workspace test alone on the same poses, threads and stage, in multiples of it. Shared machines are noisy: compare ratios measured in one session.",
        results.dir.display(),
        cablebench_results::BENCH_FOLDER
    ));
    let list = |names: &[String], all: usize| {
        if names.len() == all {
            format!("all {all}")
        } else {
            names
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    };
    // The record of the static-workspace test alone on the same poses, threads and stage.
    let test_alone = |b: &cablebench_results::BenchRecord| {
        results.bench.iter().find(|t| {
            t.methods.len() == 1
                && t.robots == b.robots
                && t.pose_sets == b.pose_sets
                && t.threads == b.threads
                && t.write == b.write
        })
    };
    let rows = results
        .bench
        .iter()
        .map(|b| {
            let over_test = match test_alone(b) {
                Some(t) if b.methods.len() > 1 && t.median_seconds > 0.0 => format!(
                    "{:.2}",
                    (b.median_seconds - t.median_seconds) / t.median_seconds
                ),
                _ => "–".to_string(),
            };
            let (lo, hi) = b
                .runs_seconds
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            vec![
                list(&b.robots, robots),
                list(&b.pose_sets, m.pose_sets.len()),
                list(&b.methods, m.methods.len()),
                fmt_count(b.poses as f64),
                fmt_count(b.solves as f64),
                if b.write { "solve + write" } else { "solve" }.to_string(),
                b.threads.to_string(),
                format!("{:.2}", b.median_seconds),
                format!("{} ({:.2}–{:.2})", b.runs_seconds.len(), lo, hi),
                fmt_count(b.solves as f64 / b.median_seconds),
                over_test,
                format!(
                    "{}, {}{}",
                    b.cpu,
                    b.recorded.get(..10).unwrap_or(&b.recorded),
                    if b.experiment_sha256 == m.experiment_sha256 {
                        String::new()
                    } else {
                        ", another version of the experiment file".to_string()
                    }
                ),
            ]
        })
        .collect();
    doc.table(
        [
            "robots",
            "pose sets",
            "methods",
            "poses",
            "solves",
            "stage",
            "threads",
            "median s",
            "runs (range s)",
            "solves/s",
            "over the test",
            "machine, date",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    );
    for b in results.bench.iter().filter(|b| !b.written_bytes.is_empty()) {
        let files: Vec<String> = b
            .written_bytes
            .iter()
            .map(|(name, bytes)| format!("`{name}` {}", fmt_bytes(*bytes)))
            .collect();
        doc.para(format!(
            "Files written by the solve + write record of {} poses on {} thread(s): {}.",
            fmt_count(b.poses as f64),
            b.threads,
            files.join(", ")
        ));
    }
}

fn pose_set_overview(results: &Results, doc: &mut Doc) {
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

fn discrepancy(results: &Results, set: &str, doc: &mut Doc) {
    let m = &results.manifest;
    let Some(published) = &m.published else {
        return;
    };
    doc.heading(2, "Reproduced and not reproduced");
    let ws = m
        .workspace_method()
        .and_then(|w| {
            results
                .summary
                .iter()
                .find(|r| r.method == w.id && r.pose_set == set)
        })
        .map_or(f64::NAN, |r| r.admissible_percent);
    let mut text = format!("Published values: {}. ", published.source);
    if let Some(paper) = published.static_workspace {
        let _ = write!(
            text,
            "The static workspace is {} % here against {} % published ({} percentage points). ",
            fmt(ws),
            fmt(paper),
            fmt_diff(ws - paper)
        );
    }
    let (mut within, mut total, mut mu_within, mut mu_total) = (0, 0, 0, 0);
    let mut worst: Vec<(f64, String)> = Vec::new();
    for r in results.summary.iter().filter(|r| r.pose_set == set) {
        let (pct, mu) = published_of(m, &r.method);
        if let Some(p) = pct {
            total += 1;
            let d = r.admissible_percent - p;
            within += (d.abs() <= 1.0) as usize;
            worst.push((
                d.abs(),
                format!("`{}` {} vs {}", r.method, fmt(r.admissible_percent), fmt(p)),
            ));
        }
        if let Some(p) = mu {
            mu_total += 1;
            mu_within += r.mean_mu.is_some_and(|mu| (mu - p).abs() <= 0.5) as usize;
        }
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    let _ = write!(
        text,
        "{within} of {total} published percentages are reproduced within 1 percentage point, and {mu_within} of {mu_total} published μ within 0.5. Largest percentage gaps: {}.",
        worst.iter().take(3).map(|w| w.1.clone()).collect::<Vec<_>>().join("; ")
    );
    doc.para(text);
}

/// Panels of one slice figure: (panel title, method id).
type Panels = Vec<(String, String)>;

/// The slice figures of one family: (series label, stem suffix, panels).
/// Whether parameter `name` of `family` is a list parameter (`numbers`) at its default.
fn is_default_list(family: &FamilyRecord, name: &str, value: &ParamRecord) -> bool {
    family.params.iter().any(|p| {
        p.name == name
            && p.kind == "numbers"
            && matches!(value, ParamRecord::Text(t) if p.default.as_deref() == Some(t.as_str()))
    })
}

/// A parameter value as part of a file name: letters, digits, `.`, `-` and `_` kept, a list's
/// commas as `_`, anything else dropped (`[1, 2.5]` becomes `1_2.5`).
fn file_part(text: &str) -> String {
    text.chars()
        .filter_map(|c| match c {
            c if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') => Some(c),
            ',' => Some('_'),
            _ => None,
        })
        .collect()
}

fn slice_groups(
    m: &Manifest,
    family: &FamilyRecord,
    robot: &str,
    set: &str,
    summary: &[SummaryRow],
) -> Vec<(String, String, Panels)> {
    let rows: Vec<&SummaryRow> = summary
        .iter()
        .filter(|r| r.family == family.name && r.robot == robot && r.pose_set == set && applies(r))
        .collect();
    match &family.sweep {
        Some(axis) => {
            let (series, _) = series_of(m, axis, &rows);
            series
                .into_iter()
                .map(|(method, mut points)| {
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let panels = points
                        .iter()
                        .map(|(v, r)| (format!("{axis} = {}", sweep_label(*v)), r.method.clone()))
                        .collect();
                    // The stem names the series by its parameters other than the sweep axis,
                    // in file-name characters; a list parameter at its default is left out, so
                    // that adding one to a family keeps the names of existing figures.
                    let suffix = method
                        .params
                        .iter()
                        .filter(|(k, v)| k.as_str() != axis && !is_default_list(family, k, v))
                        .map(|(_, v)| match v {
                            ParamRecord::Number(x) => sweep_label(*x),
                            ParamRecord::Text(t) => file_part(t),
                        })
                        .collect::<Vec<_>>()
                        .join("-");
                    (method.series.clone(), suffix, panels)
                })
                .collect()
        }
        None => {
            let panels: Panels = rows
                .iter()
                .map(|r| (r.label.clone(), r.method.clone()))
                .collect();
            vec![(family.title.clone(), String::new(), panels)]
        }
    }
}

fn slices(results: &Results, doc: &mut Doc) -> Result<(), ReportError> {
    if results.slices.is_empty() {
        return Ok(());
    }
    let m = &results.manifest;
    match figure_label(m, "slices") {
        Some(l) => doc.heading(2, format!("Workspace slices ({l})")),
        None => doc.heading(2, "Workspace slices"),
    }
    for slice in &results.slices {
        slice_figures(results, slice, doc)?;
    }
    Ok(())
}

fn slice_figures(results: &Results, slice: &SliceData, doc: &mut Doc) -> Result<(), ReportError> {
    let m = &results.manifest;
    let step = slice.xs.get(1).map_or(0.0, |x1| x1 - slice.xs[0]);
    doc.para(format!("Slice `{}` of robot `{}` at z = {} m, {} × {} poses ({:.0} mm step). Yellow: admissible with the method (for a workspace analysis: inside its workspace); light blue: inside W_S but not admissible; dark blue: outside W_S.", slice.name, slice.robot, slice.z, slice.xs.len(), slice.ys.len(), step * 1000.0));
    let rows: Vec<&SummaryRow> = results
        .summary
        .iter()
        .filter(|r| r.robot == slice.robot && r.pose_set == slice.name && applies(r))
        .collect();
    // Every family with rows here, workspace analyses included: their panels show the poses
    // inside their workspace against W_S the same way.
    let families: Vec<&FamilyRecord> = m
        .families
        .iter()
        .filter(|f| rows.iter().any(|r| r.family == f.name))
        .collect();
    for family in families {
        for (label, suffix, panels) in
            slice_groups(m, family, &slice.robot, &slice.name, &results.summary)
        {
            let panels: Panels = panels
                .into_iter()
                .filter(|p| slice.admissible.contains_key(&p.1))
                .collect();
            if panels.is_empty() {
                continue;
            }
            let (columns, size) = charts::slice_figure_size(slice, panels.len(), 0);
            let stem = if suffix.is_empty() {
                format!("slice-{}-{}-{}", slice.robot, slice.name, family.name)
            } else {
                format!(
                    "slice-{}-{}-{}-{suffix}",
                    slice.robot, slice.name, family.name
                )
            };
            let title = format!("{label} — z = {} m ({})", slice.z, slice.robot);
            let svg = render_svg!(size, |root| {
                charts::slice_panels(&root, &title, slice, &panels, columns)
            });
            doc.figure(&stem, svg, title.clone())?;
            // A workspace analysis' per-pose outputs (margins, factors) as maps on one colour
            // scale per output, its panels as above.
            let analysis = panels.iter().all(|p| {
                m.method(&p.1)
                    .is_some_and(|x| x.role == cablebench_results::Role::Workspace)
            });
            if !analysis {
                continue;
            }
            let valued = panels.iter().any(|p| slice.values.contains_key(&p.1));
            if !valued && !family.outputs.is_empty() && !m.outputs.all_rows() {
                let names: Vec<String> = family
                    .outputs
                    .iter()
                    .map(|o| format!("`{}`", o.name))
                    .collect();
                doc.para(format!(
                    "The maps of {label}'s per-pose outputs ({}) are left out: this run did not keep every row of `poses.parquet` (`outputs:` `per_pose: all` draws them).",
                    names.join(", ")
                ));
                continue;
            }
            for output in &family.outputs {
                let mapped: Panels = panels
                    .iter()
                    .filter(|p| {
                        slice
                            .values
                            .get(&p.1)
                            .is_some_and(|v| v.contains_key(&output.name))
                    })
                    .cloned()
                    .collect();
                if mapped.is_empty() {
                    continue;
                }
                // A constant output is said, not drawn (a suspended robot's closure margin).
                let (lo, hi) = mapped
                    .iter()
                    .flat_map(|p| slice.values[&p.1][&output.name].iter())
                    .filter(|v| v.is_finite())
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
                        (a.0.min(v), a.1.max(v))
                    });
                if lo == hi {
                    doc.para(format!(
                        "`{}` of {label} is {} at every pose of this slice where it is defined.",
                        output.name,
                        fmt(lo)
                    ));
                    continue;
                }
                let (columns, size) =
                    charts::slice_figure_size(slice, mapped.len(), charts::COLOUR_BAR_WIDTH);
                let map_title = format!(
                    "{label}: {} — z = {} m ({})",
                    output.name, slice.z, slice.robot
                );
                // The title names the output; the bar gives its unit.
                let bar_label = if output.unit == "1" {
                    "(no unit)".to_string()
                } else {
                    format!("in {}", output.unit)
                };
                let svg = render_svg!(size, |root| {
                    charts::slice_value_panels(
                        &root,
                        &map_title,
                        slice,
                        &output.name,
                        &mapped,
                        columns,
                        &bar_label,
                    )
                });
                doc.figure(
                    &format!("{stem}-{}", output.name),
                    svg,
                    format!(
                        "{map_title}. {}: {}.",
                        output.name,
                        output.summary.trim_end_matches('.')
                    ),
                )?;
            }
        }
    }
    Ok(())
}

/// Typesets a rendered chart and saves it as `<stem>.svg` and, rasterized from that same SVG,
/// as `<stem>.png`; returns the typeset SVG.
pub(crate) fn save_figure(out_dir: &Path, stem: &str, svg: &str) -> Result<String, ReportError> {
    let svg = raster::typeset(svg);
    let path = out_dir.join(format!("{stem}.svg"));
    std::fs::write(&path, &svg).map_err(|e| ReportError::Write {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let png_path = out_dir.join(format!("{stem}.png"));
    let png = raster::png(&svg).map_err(|message| ReportError::Write {
        path: png_path.clone(),
        message,
    })?;
    std::fs::write(&png_path, png).map_err(|e| ReportError::Write {
        path: png_path.clone(),
        message: e.to_string(),
    })?;
    Ok(svg)
}

/// Saves a rendered chart ([`save_figure`]) and adds it to the document.
fn add_figure(
    out_dir: &Path,
    stem: &str,
    svg: String,
    caption: String,
    blocks: &mut Vec<Block>,
    files: &mut Vec<String>,
) -> Result<(), ReportError> {
    let svg = save_figure(out_dir, stem, &svg)?;
    files.push(format!("{stem}.svg"));
    files.push(format!("{stem}.png"));
    blocks.push(Block::Figure {
        caption,
        svg,
        png: format!("{stem}.png"),
        svg_file: format!("{stem}.svg"),
    });
    Ok(())
}

fn markdown(blocks: &[Block]) -> String {
    // GitHub renders `<sub>`: the notation is set as subscripts outside code spans.
    let sub = raster::html_subscripts;
    let mut out = String::new();
    for b in blocks {
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(out, "{} {}\n", "#".repeat(*level as usize), sub(text));
            }
            Block::Para(text) => {
                let _ = writeln!(out, "{}\n", sub(text));
            }
            Block::Table { header, rows } => {
                let cells = |r: &[String]| r.iter().map(|c| sub(c)).collect::<Vec<_>>().join(" | ");
                let _ = writeln!(out, "| {} |", cells(header));
                let _ = writeln!(
                    out,
                    "|{}|",
                    header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
                );
                for r in rows {
                    let _ = writeln!(out, "| {} |", cells(r));
                }
                out.push('\n');
            }
            Block::Figure { caption, png, .. } => {
                // Alt text is plain: the notation stays as written there.
                let _ = writeln!(out, "![{caption}]({png})\n\n*{}*\n", sub(caption));
            }
        }
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Inline code spans in backticks become `<code>`; outside them the notation is set as
/// subscripts.
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in escape(s).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            out.push_str(&raster::html_subscripts(part));
        }
    }
    out
}

fn html(name: &str, blocks: &[Block]) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cablebench report: {}</title>\n<style>body{{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;color:#222}}table{{border-collapse:collapse;margin:1em 0;font-size:13px}}td,th{{border:1px solid #bbb;padding:3px 7px;text-align:right}}td:first-child,th:first-child{{text-align:left}}figure{{margin:1.5em 0}}figcaption{{font-style:italic;color:#444}}code{{background:#f3f3f3;padding:0 3px}}svg{{max-width:100%;height:auto}}</style></head><body>\n",
        escape(name)
    );
    for b in blocks {
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(out, "<h{level}>{}</h{level}>", inline(text));
            }
            Block::Para(text) => {
                let _ = writeln!(out, "<p>{}</p>", inline(text));
            }
            Block::Table { header, rows } => {
                out.push_str("<table><thead><tr>");
                for h in header {
                    let _ = write!(out, "<th>{}</th>", inline(h));
                }
                out.push_str("</tr></thead><tbody>\n");
                for r in rows {
                    out.push_str("<tr>");
                    for c in r {
                        let _ = write!(out, "<td>{}</td>", inline(c));
                    }
                    out.push_str("</tr>\n");
                }
                out.push_str("</tbody></table>\n");
            }
            Block::Figure {
                caption,
                svg,
                svg_file,
                ..
            } => {
                let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
                let _ = writeln!(
                    out,
                    "<figure id=\"{}\">{body}<figcaption>{}</figcaption></figure>",
                    escape(svg_file),
                    inline(caption)
                );
            }
        }
    }
    out.push_str("</body></html>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::{balance_sentence, file_part, shortfall, time_sentence};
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
    fn row(method: &str, admissible_poses: u64, poses: u64) -> SummaryRow {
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
            warm: None,
            mu: None,
            exact_quantiles: true,
            outputs: Default::default(),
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
        };
        let ceiling = super::ceiling_sentence(&robot);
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
