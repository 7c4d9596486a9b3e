//! The trajectory section: how every method's tensions move along each trajectory, at each of
//! its rates, with a verdict from the numbers (does the largest step shrink as the rate grows,
//! or is it a jump?) and tension-time figures. Driven by the manifest's pose sets; no method
//! is named here.

use super::document::Doc;
use super::format::{fmt, fmt_count};
use crate::charts::{self, render_svg, TracePanel};
use crate::data::{Results, TrajectoryTrace};
use crate::ReportError;
use cablebench_results::summary::{SummaryRow, JUMP_FACTOR};
use cablebench_results::PoseSetInfo;

/// A continuity statistic of a row, NaN (printed as a dash) where none was measured.
fn continuity(r: &SummaryRow, f: fn(&cablebench_results::summary::Continuity) -> f64) -> f64 {
    r.continuity.as_ref().map_or(f64::NAN, f)
}

/// What the numbers say about a method on one trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// No jump at the highest rate, and the largest step shrinks with the sample interval.
    Continuous,
    /// A jump at the highest rate whose size does not shrink with the sample interval.
    Jumps,
    /// Jumps by the median rule whose size still shrinks with the interval (steep, not
    /// discontinuous), or only one rate to judge a jump by.
    Unclear,
    /// No jump at the trajectory's one rate: nothing to scale with, so not called continuous.
    NoJump,
}

impl Verdict {
    fn as_str(self) -> &'static str {
        match self {
            Verdict::Continuous => "continuous",
            Verdict::Jumps => "jumps",
            Verdict::Unclear => "unclear",
            Verdict::NoJump => "no jump (one rate)",
        }
    }
}

/// The verdict from the largest steps and jump counts at a low and a high rate: with the rate
/// ratio `k = high / low`, a continuous method's largest step scales by about `1 / k` (growth
/// factor `g = k · step_high / step_low ≈ 1`), a jump's stays (`g ≈ k`); the boundary is the
/// midpoint `(1 + k) / 2`.
pub(crate) fn verdict(low: (f64, f64, f64), high: (f64, f64, f64)) -> Verdict {
    let ((rate_low, step_low, _), (rate_high, step_high, jumps_high)) = (low, high);
    if !(step_low > 0.0 && step_high.is_finite() && rate_high > rate_low) {
        return Verdict::Unclear;
    }
    let k = rate_high / rate_low;
    let growth = k * step_high / step_low;
    let boundary = 0.5 * (1.0 + k);
    match (jumps_high > 0.0, growth > boundary) {
        (false, false) => Verdict::Continuous,
        (true, true) => Verdict::Jumps,
        _ => Verdict::Unclear,
    }
}

/// The samples that end a jump in `trace` (rows of `cables` tensions): steps between
/// consecutive samples with tensions above `JUMP_FACTOR` times the median step, the rule of
/// the summary's `jumps` column.
fn jump_samples(tensions: &[f64], cables: usize) -> Vec<usize> {
    let samples = tensions.len() / cables.max(1);
    let row = |k: usize| &tensions[k * cables..(k + 1) * cables];
    let has = |k: usize| row(k).iter().all(|v| v.is_finite());
    let steps: Vec<(usize, f64)> = (1..samples)
        .filter(|&k| has(k) && has(k - 1))
        .map(|k| {
            let step = row(k)
                .iter()
                .zip(row(k - 1))
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            (k, step)
        })
        .collect();
    if steps.is_empty() {
        return Vec::new();
    }
    let values: Vec<f64> = steps.iter().map(|s| s.1).collect();
    let threshold = (JUMP_FACTOR * cablebench_results::median(&values)).max(1e-9);
    steps
        .into_iter()
        .filter(|s| s.1 > threshold)
        .map(|s| s.0)
        .collect()
}

/// The trajectories of the run by name, each with its pose sets by ascending rate.
fn paths(results: &Results) -> Vec<(String, Vec<&PoseSetInfo>)> {
    let mut out: Vec<(String, Vec<&PoseSetInfo>)> = Vec::new();
    for set in &results.manifest.pose_sets {
        let Some(name) = &set.trajectory else {
            continue;
        };
        match out.iter_mut().find(|(n, _)| n == name) {
            Some((_, sets)) => sets.push(set),
            None => out.push((name.clone(), vec![set])),
        }
    }
    for (_, sets) in &mut out {
        sets.sort_by(|a, b| a.rate.unwrap_or(0.0).total_cmp(&b.rate.unwrap_or(0.0)));
    }
    out
}

/// The section, when the run has trajectories.
pub(crate) fn trajectories(results: &Results, doc: &mut Doc) -> Result<(), ReportError> {
    let paths = paths(results);
    if paths.is_empty() {
        return Ok(());
    }
    doc.heading(2, "Trajectories");
    doc.para(format!(
        "Each method solved sample by sample along each trajectory, as a controller would. A step is ‖f_k − f_(k−1)‖_∞ between consecutive samples that both have tensions; a jump is a step above {JUMP_FACTOR} times the method's median step on that trajectory. Rates are samples per second; \"max step growth\" is k · (largest step at the highest rate) / (largest step at the lowest), k the ratio of the rates: about 1 where tensions move continuously (the step shrinks with the interval), about k where a jump stays a jump. Verdict: continuous (no jump at the highest rate, growth below (1 + k)/2), jumps (a jump at the highest rate, growth above it), unclear otherwise. Times are per solve at the highest rate: cold (every sample from scratch, the row's answer) and, for the methods that warm-start, warm (started from the method's previous warm answer; \"warm − cold\" is the largest difference of the two answers over the samples)."
    ));
    let mut robots: Vec<&str> = Vec::new();
    for r in &results.summary {
        if !robots.contains(&r.robot.as_str()) {
            robots.push(&r.robot);
        }
    }
    for robot in robots {
        for (path, sets) in &paths {
            trajectory(results, robot, path, sets, doc)?;
        }
    }
    Ok(())
}

/// The subsection of trajectory `path` (its pose sets `sets`, by ascending rate) on `robot`:
/// its rates, the continuity table of every distribution method, the verdicts, and the
/// tension-time figure at the highest rate when the run kept its tensions.
fn trajectory(
    results: &Results,
    robot: &str,
    path: &str,
    sets: &[&PoseSetInfo],
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let m = &results.manifest;
    let distribution = |method: &str| m.is_distribution(method);
    let rows_of = |set: &str| -> Vec<&SummaryRow> {
        results
            .summary
            .iter()
            .filter(|r| r.robot == robot && r.pose_set == set && distribution(&r.method))
            .filter(|r| r.status("unsupported") == 0)
            .collect()
    };
    let (low, high) = (sets[0], sets[sets.len() - 1]);
    let (low_rows, high_rows) = (rows_of(&low.name), rows_of(&high.name));
    if high_rows.is_empty() {
        return Ok(());
    }
    doc.heading(3, format!("Trajectory `{path}` on `{robot}`"));
    let inertia = m
        .robots
        .iter()
        .find(|r| r.id == robot)
        .is_some_and(|r| r.inertia);
    let dynamics = match high.dynamics.as_deref() {
        Some("newton-euler") if inertia => {
            "the Newton–Euler wrench of the motion is added to gravity's"
        }
        Some("newton-euler") => "static wrench at every sample (the robot has no inertia data)",
        _ => "static wrench at every sample (`dynamics: static`)",
    };
    let rates: Vec<String> = sets
        .iter()
        .map(|s| {
            format!(
                "{} ({} samples)",
                fmt_count(s.rate.unwrap_or(f64::NAN)),
                s.poses
            )
        })
        .collect();
    doc.para(format!("Rates {}; {dynamics}.", rates.join(", ")));
    let verdicts = continuity_table(sets, &low_rows, &high_rows, doc);
    doc.para(verdict_sentence(path, &verdicts));
    if let Some(trace) = results
        .trajectories
        .iter()
        .find(|t| t.robot == robot && t.pose_set == high.name)
    {
        trace_figure(results, trace, doc)?;
    } else if !(m.outputs.all_rows() && m.outputs.tensions) {
        doc.para(
            "The tension-time figure is left out: this run did not keep every row's tensions (`outputs:` `per_pose: all` with `tensions: true` draws it).",
        );
    }
    Ok(())
}

/// The sentence that names the methods of each verdict on trajectory `path`.
fn verdict_sentence(path: &str, verdicts: &[(String, Verdict)]) -> String {
    let named = |want: Verdict| {
        let list: Vec<String> = verdicts
            .iter()
            .filter(|(_, v)| *v == want)
            .map(|(id, _)| format!("`{id}`"))
            .collect();
        if list.is_empty() {
            "none".to_string()
        } else {
            list.join(", ")
        }
    };
    let mut text = format!(
        "From these numbers: jumps on `{path}`: {}. Continuous: {}. Unclear: {}.",
        named(Verdict::Jumps),
        named(Verdict::Continuous),
        named(Verdict::Unclear)
    );
    if verdicts.iter().any(|(_, v)| *v == Verdict::NoJump) {
        text.push_str(&format!(
            " No jump at the trajectory's one rate (continuity is judged from two rates): {}.",
            named(Verdict::NoJump)
        ));
    }
    text
}

/// The continuity table of one trajectory: per method, its rows at the lowest rate
/// (`low_rows`) and the highest (`high_rows`) side by side; returns each method's verdict.
fn continuity_table(
    sets: &[&PoseSetInfo],
    low_rows: &[&SummaryRow],
    high_rows: &[&SummaryRow],
    doc: &mut Doc,
) -> Vec<(String, Verdict)> {
    let (low, high) = (sets[0], sets[sets.len() - 1]);
    let (r_low, r_high) = (low.rate.unwrap_or(f64::NAN), high.rate.unwrap_or(f64::NAN));
    let step = |r: Option<&&SummaryRow>| r.map_or(f64::NAN, |r| continuity(r, |c| c.step_max));
    let jumps = |r: Option<&&SummaryRow>| r.map_or(f64::NAN, |r| continuity(r, |c| c.jumps as f64));
    let mut table = Vec::new();
    let mut verdicts: Vec<(String, Verdict)> = Vec::new();
    for h in high_rows {
        let l = low_rows.iter().find(|r| r.method == h.method);
        let (v, growth) = if sets.len() == 1 && jumps(Some(h)) == 0.0 {
            (Verdict::NoJump, "–".into())
        } else if sets.len() > 1 {
            (
                verdict(
                    (r_low, step(l), jumps(l)),
                    (r_high, step(Some(h)), jumps(Some(h))),
                ),
                fmt(r_high / r_low * step(Some(h)) / step(l)),
            )
        } else {
            (Verdict::Unclear, "–".into())
        };
        verdicts.push((h.method.clone(), v));
        let mut row = vec![
            format!("`{}`", h.method),
            fmt(h.admissible_percent),
            fmt_count(h.inadmissible_longest.map_or(f64::NAN, |v| v as f64)),
            format!("{:.3}", step(l)),
            format!("{:.3}", step(Some(h))),
            growth,
            fmt_count(jumps(l)),
            fmt_count(jumps(Some(h))),
            fmt_count(continuity(h, |c| c.rate_max)),
            fmt(continuity(h, |c| c.total_variation)),
        ];
        if sets.len() == 1 {
            // One rate: its step and jumps once, no growth to show.
            row.drain(3..8);
            row.insert(3, format!("{:.3}", step(Some(h))));
            row.insert(4, fmt_count(jumps(Some(h))));
        }
        row.extend(solve_times(h));
        row.push(v.as_str().to_string());
        table.push(row);
    }
    let (lo, hi) = (fmt_count(r_low), fmt_count(r_high));
    doc.table(continuity_header(sets.len() == 1, &lo, &hi), table);
    verdicts
}

/// The continuity table's header: the rate-dependent columns once for a trajectory at one
/// rate, at both rates with the step's growth otherwise.
fn continuity_header(one_rate: bool, lo: &str, hi: &str) -> Vec<String> {
    let rates: Vec<String> = match one_rate {
        true => vec![format!("max step at {hi}"), format!("jumps at {hi}")],
        false => vec![
            format!("max step at {lo}"),
            format!("max step at {hi}"),
            "max step growth".into(),
            format!("jumps at {lo}"),
            format!("jumps at {hi}"),
        ],
    };
    [
        "method".to_string(),
        "admissible %".into(),
        "longest not admissible (samples)".into(),
    ]
    .into_iter()
    .chain(rates)
    .chain([
        format!("max rate at {hi} (per s)"),
        format!("total variation at {hi}"),
        "cold median / p99 / max ns".into(),
        "warm median / p99 / max ns".into(),
        "warm − cold, max ‖Δf‖_∞".into(),
        "verdict".into(),
    ])
    .collect()
}

/// A row's cold and warm solve times (median / p99 / max ns) and warm − cold gap cells.
fn solve_times(h: &SummaryRow) -> [String; 3] {
    [
        format!(
            "{} / {} / {}",
            fmt_count(h.median_ns),
            fmt_count(h.p99_ns),
            fmt_count(h.max_ns as f64)
        ),
        h.warm.map_or("–".to_string(), |w| {
            format!(
                "{} / {} / {}",
                fmt_count(w.median_ns),
                fmt_count(w.p99_ns),
                fmt_count(w.max_ns)
            )
        }),
        match h.warm {
            Some(w) if !w.gap_max.is_nan() => format!("{:.1e}", w.gap_max),
            _ => "–".to_string(),
        },
    ]
}

/// Tensions against time at one rate, one panel per tension-distribution method.
fn trace_figure(
    results: &Results,
    trace: &TrajectoryTrace,
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let m = &results.manifest;
    let methods: Vec<&(String, Vec<f64>, Vec<bool>)> = trace
        .methods
        .iter()
        .filter(|(id, tensions, _)| m.is_distribution(id) && tensions.iter().any(|v| v.is_finite()))
        .collect();
    if methods.is_empty() {
        return Ok(());
    }
    let jumps: Vec<Vec<usize>> = methods
        .iter()
        .map(|(_, tensions, _)| jump_samples(tensions, trace.cables))
        .collect();
    let panels: Vec<TracePanel<'_>> = methods
        .iter()
        .zip(&jumps)
        .map(|((id, tensions, _), jumps)| TracePanel {
            title: id,
            tensions,
            jumps,
        })
        .collect();
    let robot = m.robots.iter().find(|r| r.id == trace.robot);
    let limits = robot.map_or((0.0, 1.0), |r| {
        (
            r.tension_min.iter().copied().fold(f64::INFINITY, f64::min),
            r.tension_max
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max),
        )
    });
    let columns = 4;
    let rows = panels.len().div_ceil(columns);
    let size = (1400, 40 + 190 * rows as u32 + charts::TRACE_LEGEND_HEIGHT);
    let title = format!(
        "Cable tensions along `{}` ({})",
        trace.pose_set, trace.robot
    );
    let svg = render_svg!(size, |root| {
        charts::tension_traces(
            &root,
            &title,
            &trace.t,
            trace.cables,
            limits,
            &panels,
            columns,
        )
    });
    doc.figure(
        &format!("trajectory-{}-{}", trace.robot, trace.pose_set),
        svg,
        format!(
            "{title}: every cable's tension (in the robot's force unit) against time (s), one panel per method, on the range the tensions span; grey: a tension limit, where it lies in that range; red vertical lines: jumps (steps above {JUMP_FACTOR} times the median step). Lines break where a method has no tensions."
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trajectory_at_one_rate_has_its_columns_once_and_no_unclear_verdict_without_jumps() {
        let set = PoseSetInfo {
            name: "move-500hz".into(),
            kind: "trajectory".into(),
            z: None,
            step: None,
            convention: None,
            poses: 100,
            orientations: None,
            trajectory: Some("move".into()),
            rate: Some(500.0),
            dynamics: None,
        };
        let mut smooth = crate::render::tests::row("smooth", 100, 100);
        smooth.continuity = Some(cablebench_results::summary::Continuity {
            step_max: 0.5,
            step_median: 0.1,
            rate_max: 250.0,
            total_variation: 10.0,
            jumps: 0,
        });
        let mut doc = Doc {
            out_dir: std::path::PathBuf::new(),
            blocks: Vec::new(),
            files: Vec::new(),
        };
        let verdicts = continuity_table(&[&set], &[&smooth], &[&smooth], &mut doc);
        assert_eq!(verdicts, vec![("smooth".to_string(), Verdict::NoJump)]);
        let Some(super::super::document::Block::Table { header, rows }) = doc.blocks.last() else {
            panic!("no table");
        };
        let mut distinct = header.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), header.len(), "{header:?}");
        assert_eq!(rows[0].len(), header.len());
        assert_eq!(rows[0].last().unwrap(), "no jump (one rate)");
    }

    #[test]
    fn the_verdict_follows_how_the_largest_step_scales() {
        // Doubling the rate: a continuous method's step halves, a jump's stays.
        assert_eq!(
            verdict((250.0, 0.2, 0.0), (500.0, 0.1, 0.0)),
            Verdict::Continuous
        );
        assert_eq!(
            verdict((250.0, 3.0, 1.0), (500.0, 3.0, 1.0)),
            Verdict::Jumps
        );
        // Flagged by the median rule, but the step halves: steep, not a jump.
        assert_eq!(
            verdict((250.0, 0.4, 2.0), (500.0, 0.2, 2.0)),
            Verdict::Unclear
        );
        assert_eq!(
            verdict((250.0, f64::NAN, 0.0), (500.0, 0.1, 0.0)),
            Verdict::Unclear
        );
    }

    #[test]
    fn jump_samples_follow_the_summary_rule() {
        // Two cables, steps of 0.1 except one of 5 into sample 4; a gap at sample 7.
        let mut tensions = Vec::new();
        for k in 0..10 {
            let v = if k >= 4 {
                5.0 + 0.1 * k as f64
            } else {
                0.1 * k as f64
            };
            tensions.extend([v, 2.0 * v]);
        }
        tensions[14] = f64::NAN;
        assert_eq!(jump_samples(&tensions, 2), vec![4]);
    }
}
