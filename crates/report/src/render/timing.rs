//! Solver timing: per-method times of the run, and the speed records of the bench command.

use super::document::Doc;
use super::format::{fmt_bytes, fmt_count};
use crate::charts::{self, render_svg};
use crate::data::Results;
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use std::collections::BTreeSet;

pub(super) fn timing(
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

/// The table row of bench record `b` (`robots`: robots in the run).
fn bench_row(results: &Results, b: &cablebench_results::BenchRecord, robots: usize) -> Vec<String> {
    let m = &results.manifest;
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
    let test_alone = results.bench.iter().find(|t| {
        t.methods.len() == 1
            && t.robots == b.robots
            && t.pose_sets == b.pose_sets
            && t.threads == b.threads
            && t.write == b.write
    });
    let over_test = match test_alone {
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
}

/// The bench command's records (`bench/*.json`): whole-stage wall times, as measured.
pub(super) fn measured_speed(results: &Results, doc: &mut Doc) {
    if results.bench.is_empty() {
        return;
    }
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
    let rows = results
        .bench
        .iter()
        .map(|b| bench_row(results, b, robots))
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
