//! The table comparing every method of a robot × pose set.

use super::document::Doc;
use super::format::{fmt, fmt_opt};
use crate::charts::{self, render_svg, Point};
use crate::data::Results;
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use cablebench_results::{FamilyRecord, Manifest};

/// Failures by status: every status but `solved`, with its count.
pub(super) fn failures(r: &SummaryRow) -> String {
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
pub(super) fn applies(r: &SummaryRow) -> bool {
    r.status("unsupported") < r.poses
}

/// The families with distribution methods among `rows`, in manifest order.
pub(super) fn families_of<'a>(m: &'a Manifest, rows: &[&SummaryRow]) -> Vec<&'a FamilyRecord> {
    m.families
        .iter()
        .filter(|f| {
            rows.iter()
                .any(|r| r.family == f.name && m.is_distribution(&r.method))
        })
        .collect()
}

/// Across families: one table, coverage against mean μ and coverage against time.
pub(super) fn comparison(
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
        .filter(|r| m.is_distribution(&r.method))
        .collect();
    if distribution.is_empty() {
        return Ok(());
    }
    doc.heading(3, "All methods compared");
    // Results written before the μ quantiles (or the balance columns) existed have none: their
    // columns are left out.
    let quantiles = distribution.iter().any(|r| r.mu.is_some());
    let balance = distribution.iter().any(|r| r.balance.is_some());
    let limits = m.robots.iter().find(|r| r.id == robot);
    doc.para(comparison_text(&distribution, quantiles, balance, limits));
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
            if balance {
                let b = r.balance;
                row.extend([b.map(|b| b.margin_p5), b.map(|b| b.spread_median)].map(fmt_opt));
            }
            row.push(charts::format_duration(r.median_ns));
            row
        })
        .collect();
    let mut header = vec!["method", "id", "admissible %", "mean μ"];
    if quantiles {
        header.extend(["median μ", "p95 μ"]);
    }
    if balance {
        header.extend(["p5 limit margin", "median spread"]);
    }
    header.push("median time");
    doc.table(header.into_iter().map(String::from).collect(), table);
    comparison_figures(robot, set, &distribution, families, doc)
}

/// The paragraph above the comparison table: what each column is, and, where every cable has
/// the same limits, why the limit margin mirrors μ.
fn comparison_text(
    distribution: &[&SummaryRow],
    quantiles: bool,
    balance: bool,
    robot: Option<&cablebench_results::RobotRecord>,
) -> String {
    let sketched = format!(
        ", the median and 95th percentile of ‖f − f_mid‖_∞ over the same poses (from the summary's logarithmic sketch where a method has more than {} such poses: within {} % of the exact values)",
        cablebench_results::EXACT_QUANTILE_LIMIT,
        100.0 * cablebench_results::SKETCH_RELATIVE_ERROR
    );
    let mu_quantiles = if !quantiles {
        ""
    } else if distribution.iter().all(|r| r.exact_quantiles) {
        ", the median and 95th percentile of ‖f − f_mid‖_∞ over the same poses"
    } else {
        &sketched
    };
    let margin = if balance {
        "; the limit margin min_i min(f_i − f_min,i, f_max,i − f_i), the slack the cable nearest a limit keeps, at its 5th percentile over those poses (all but the worst 5 % keep more; higher is safer), and the median tension spread max_i f_i − min_i f_i (lower shares the load more evenly);"
    } else {
        ""
    };
    let uniform = robot.is_some_and(|r| {
        let same = |v: &[f64]| v.windows(2).all(|w| w[0] == w[1]);
        !r.tension_min.is_empty() && same(&r.tension_min) && same(&r.tension_max)
    });
    let mirror = if balance && uniform {
        " Every cable of this robot has the same limits, so a pose's limit margin is half the tension range minus its ‖f − f_mid‖_∞, and the p5 margin mirrors the p95 μ, read as the slack left to the nearest limit."
    } else {
        ""
    };
    format!(
        "One row per method: the share of the pose set where its tensions are admissible, the force-distribution index μ (mean over those poses of ‖f − f_mid‖_∞, in the robot's force unit; lower is better balanced){mu_quantiles}{margin} and the median time per solve.{mirror}"
    )
}

/// The two comparison scatter plots: admissible share against balance and against time.
fn comparison_figures(
    robot: &str,
    set: &str,
    distribution: &[&SummaryRow],
    families: &[&FamilyRecord],
    doc: &mut Doc,
) -> Result<(), ReportError> {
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
    let mut stacked = Vec::new();
    let svg = render_svg!((1000, 620), |root| {
        charts::labelled_scatter(
            &root,
            &title,
            &mu_points,
            &groups,
            (
                "admissible poses (%)",
                "mean μ = mean ‖f − f_mid‖_∞ (force unit)",
            ),
            false,
            None,
            &mut stacked,
        )
    });
    doc.figure(
        &stem,
        svg,
        format!("{title}: one point per method; right is more workspace, down is better balanced (μ in the robot's force unit). Labels that would overlap are left out, and \"m (+k)\" marks k more methods at the same place; the table above lists them all.{}", charts::stacked_sentence(&stacked)),
    )?;
    let time_points = points(&|r| (r.median_ns, r.admissible_percent));
    let stem = format!("compare-time-{robot}");
    let title = format!("Admissible share against time per solve ({robot}, {set})");
    let mut stacked = Vec::new();
    let svg = render_svg!((1000, 620), |root| {
        charts::labelled_scatter(
            &root,
            &title,
            &time_points,
            &groups,
            ("median time per solve (log scale)", "admissible poses (%)"),
            true,
            Some((0.0, 100.0)),
            &mut stacked,
        )
    });
    doc.figure(
        &stem,
        svg,
        format!("{title}: one point per method; left is faster, up is more workspace (labels as in the previous figure).{}", charts::stacked_sentence(&stacked)),
    )
}
