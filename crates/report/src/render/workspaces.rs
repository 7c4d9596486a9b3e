//! The workspace section of a robot × pose set: the static workspace and every workspace analysis,
//! the profile by height, orientation workspaces.

use super::document::Doc;
use super::family::output_table;
use super::format::fmt;
use crate::charts;
use crate::data::{ProfileRow, Results};
use cablebench_results::summary::SummaryRow;
use cablebench_results::{Manifest, OutputRecord, Role, PROFILE_FILE};

/// For a box crossed with an orientation grid: per method, the positions it admits at every
/// orientation (the total-orientation workspace) and at some orientation, with their volumes.
pub(super) fn orientation_workspaces(results: &Results, robot: &str, set: &str, doc: &mut Doc) {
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
/// A z level as the grid has it (its decimals as written, 0.075 on a 75 mm grid), or to four
/// decimals where it has more (a `linspace` axis's thirds).
pub(super) fn z_label(z: f64) -> String {
    let exact = cablebench_results::format_number(z);
    match exact.split_once('.') {
        Some((_, decimals)) if decimals.len() > 4 => format!("{z:.4}"),
        _ => exact,
    }
}

pub(super) fn profile(results: &Results, robot: &str, set: &str, doc: &mut Doc) {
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
            let methods: Vec<&&&ProfileRow> =
                at.iter().filter(|p| m.is_distribution(&p.method)).collect();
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
                z_label(z),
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

/// The measure of one grid cell of pose set `set`, with the measure's name and power: a box's
/// cell is a cube of the step, a slice's a square; a list of poses has none, nor has a box
/// crossed with orientations (a pose is not a cell).
fn grid_cell(m: &Manifest, set: &str) -> Option<(f64, &'static str, &'static str)> {
    let info = m.pose_sets.iter().find(|p| p.name == set);
    info.filter(|p| p.orientations.is_none())
        .and_then(|p| match (p.kind.as_str(), p.step) {
            ("box", Some(h)) => Some((h * h * h, "volume", "³")),
            ("slice", Some(h)) => Some((h * h, "area", "²")),
            _ => None,
        })
}

/// The workspace table's rows: W_S first, then each other analysis with its share of W_S.
fn workspace_rows(
    static_ws: Option<&SummaryRow>,
    others: &[&SummaryRow],
    measure: &dyn Fn(&SummaryRow) -> String,
) -> Vec<Vec<String>> {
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
        // The poses of W_S inside this workspace; files written before that count have only
        // the ratio of the counts, the same for a workspace inside W_S.
        let kept = r.admissible_in_reference.unwrap_or(r.admissible_poses);
        let of_ws = static_ws
            .filter(|w| w.admissible_poses > 0)
            .map_or(f64::NAN, |w| {
                100.0 * kept as f64 / w.admissible_poses as f64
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
    table
}

/// The workspace analyses other than the static workspace (the wrench-feasible workspace...):
/// their coverage beside W_S.
pub(super) fn workspaces(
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
    let cell = grid_cell(m, set);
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
    let table = workspace_rows(static_ws, &others, &measure);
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

#[cfg(test)]
mod tests {
    #[test]
    fn profile_levels_keep_the_grids_decimals() {
        // A 75 mm grid's levels, which two decimals printed as 0.07, 0.22, 0.38.
        let levels: Vec<String> = [0.075, 0.225, 0.375].map(super::z_label).to_vec();
        assert_eq!(levels, ["0.075", "0.225", "0.375"]);
        // A linspace level (5.42 / 23) keeps four decimals.
        assert_eq!(super::z_label(0.23565217391304347), "0.2357");
        assert_eq!(super::z_label(0.0), "0");
    }
}
