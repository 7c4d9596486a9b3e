//! One section per family: its variants' coverage, balance, times, iterations, failures and
//! declared outputs.

use super::comparison::failures;
use super::document::Doc;
use super::format::{fmt, fmt_count, fmt_opt, fmt_output};
use super::sweep::sweep_tables;
use crate::charts;
use crate::data::Results;
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use cablebench_results::{FamilyRecord, OutputRecord};

/// The variants of one family: a table of every statistic and, along the sweep axis, the
/// coverage and μ matrices and a bar chart.
pub(super) fn family_section(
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
    if let Some(cost) = &family.cost {
        doc.para(format!("What a solve costs: {cost}"));
    }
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
pub(super) fn output_table(outputs: &[OutputRecord], rows: &[&SummaryRow], doc: &mut Doc) {
    let table: Vec<Vec<String>> = rows
        .iter()
        .flat_map(|r| {
            outputs.iter().filter_map(move |o| {
                r.outputs.get(&o.name).map(|[lo, mid, hi]| {
                    vec![
                        r.label.clone(),
                        format!("`{}`", o.name),
                        fmt_output(*lo, &o.unit),
                        fmt_output(*mid, &o.unit),
                        fmt_output(*hi, &o.unit),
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
        .map(|o| {
            format!(
                "`{}` ({}): {}",
                o.name,
                super::format::unit_phrase(&o.unit),
                o.summary
            )
        })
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
