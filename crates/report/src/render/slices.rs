//! Workspace slices: per-cell maps of admissibility and of each declared output, grouped by family
//! and series.

use super::comparison::applies;
use super::document::Doc;
use super::format::{fmt, sweep_label};
use super::sweep::{figure_label, series_of};
use crate::charts::{self, render_svg};
use crate::data::{Results, SliceData};
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use cablebench_results::{FamilyRecord, Manifest, OutputRecord, ParamRecord};

/// Panels of one slice figure: (panel title, method id).
pub(super) type Panels = Vec<(String, String)>;

/// The slice figures of one family: (series label, stem suffix, panels).
/// Whether parameter `name` of `family` is a list parameter (`numbers`) at its default.
pub(super) fn is_default_list(family: &FamilyRecord, name: &str, value: &ParamRecord) -> bool {
    family.params.iter().any(|p| {
        p.name == name
            && p.kind == "numbers"
            && matches!(value, ParamRecord::Text(t) if p.default.as_deref() == Some(t.as_str()))
    })
}

/// A parameter value as part of a file name: letters, digits, `.`, `-` and `_` kept, a list's
/// commas as `_`, anything else dropped (`[1, 2.5]` becomes `1_2.5`).
pub(super) fn file_part(text: &str) -> String {
    text.chars()
        .filter_map(|c| match c {
            c if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') => Some(c),
            ',' => Some('_'),
            _ => None,
        })
        .collect()
}

pub(super) fn slice_groups(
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

pub(super) fn slices(results: &Results, doc: &mut Doc) -> Result<(), ReportError> {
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

pub(super) fn slice_figures(
    results: &Results,
    slice: &SliceData,
    doc: &mut Doc,
) -> Result<(), ReportError> {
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
                output_map(slice, &label, &stem, &panels, output, doc)?;
            }
        }
    }
    Ok(())
}

/// The map of one per-pose `output` of a workspace analysis over `panels` (on one colour scale),
/// or a sentence when the output is constant over the slice.
fn output_map(
    slice: &SliceData,
    label: &str,
    stem: &str,
    panels: &Panels,
    output: &OutputRecord,
    doc: &mut Doc,
) -> Result<(), ReportError> {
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
        return Ok(());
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
        return Ok(());
    }
    let (columns, size) = charts::slice_figure_size(slice, mapped.len(), charts::COLOUR_BAR_WIDTH);
    let map_title = format!(
        "{label}: {} — z = {} m ({})",
        output.name, slice.z, slice.robot
    );
    // The title names the output; the bar gives its unit.
    let bar_label = match output.unit.as_str() {
        "1" => "(no unit)".to_string(),
        unit => format!("in {}", super::format::unit_short(unit)),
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
            "{map_title}. {} ({}): {}.",
            output.name,
            super::format::unit_phrase(&output.unit),
            output.summary.trim_end_matches('.')
        ),
    )
}
