//! Coverage and μ along a family's sweep axis (the paper's Tables 3–7), with published values
//! beside them.

use super::document::Doc;
use super::format::{fmt, fmt_diff, sweep_label};
use crate::charts::{self, render_svg};
use crate::data::Results;
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use cablebench_results::{FamilyRecord, Manifest, MethodRecord, ParamRecord};

pub(super) fn published_of(m: &Manifest, method: &str) -> (Option<f64>, Option<f64>) {
    m.published
        .as_ref()
        .and_then(|p| p.methods.get(method).copied())
        .unwrap_or((None, None))
}

/// The publication's label for the series of `method`, when a published series matches it.
pub(super) fn series_label(m: &Manifest, method: &MethodRecord) -> Option<String> {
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
pub(super) fn figure_label(m: &Manifest, key: &str) -> Option<String> {
    m.published.as_ref()?.figures.get(key).cloned()
}

/// Series of a sweep family (label → rows by sweep value) in first-appearance order, and the
/// sorted sweep values.
pub(super) type Series<'a> = Vec<(&'a MethodRecord, Vec<(f64, &'a SummaryRow)>)>;

pub(super) fn series_of<'a>(
    m: &'a Manifest,
    axis: &str,
    rows: &[&'a SummaryRow],
) -> (Series<'a>, Vec<f64>) {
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
pub(super) fn find<'a>(points: &[(f64, &'a SummaryRow)], v: f64) -> Option<&'a SummaryRow> {
    points.iter().find(|x| x.0 == v).map(|x| x.1)
}

pub(super) fn sweep_tables(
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
    if let [only] = values[..] {
        // One bar per series would be a chart of nothing along the axis.
        doc.para(format!(
            "This run has one value of {axis} ({axis} = {}), so there is nothing to chart along it; the tables above give each series' coverage and μ there.",
            sweep_label(only)
        ));
        return Ok(());
    }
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
pub(super) fn sweep_matrices(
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
