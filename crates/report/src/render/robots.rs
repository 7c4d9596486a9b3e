//! The Robots section: each robot as the run recorded it, drawn to scale in three views at its
//! reference pose (so a user can check what they typed: a wrong anchor shows), with its
//! source, and the static workspace of each of its boxes as the boundary cells seen from the
//! top and the front. Driven by the manifest's robot records; results written before the
//! geometry was recorded have no such section.

use super::comparison::applies;
use super::document::Doc;
use super::format::fmt;
use super::robot_reference_set;
use crate::charts::render_svg;
use crate::data::{BoxWorkspace, Results};
use crate::views;
use crate::ReportError;
use cablebench_results::RobotRecord;

/// The section, when a robot's geometry is recorded.
/// `reference_set` is the run's reference pose set (see [`robot_reference_set`]).
pub(super) fn robots(
    results: &Results,
    reference_set: &str,
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let m = &results.manifest;
    if m.robots.iter().all(|r| r.geometry.is_none()) {
        return Ok(());
    }
    doc.heading(2, "Robots");
    doc.para("Each robot as this run read it, to scale, lengths in the robot file's unit (metres for every shipped robot): anchors in black, swivel pulleys in blue, the cables in grey from where they leave the frame to the platform's attachment points (red, joined in cable order) and the centre of mass (green cross), at the reference pose: the centre of the robot's first grid pose set. Below each robot, the static workspace W_S of each of its boxes: the grid cells inside W_S next to a grid cell outside it (where W_S reaches a face of the box it is cut there, not bounded, and drawn open), from the top and from the front, coloured by the hidden coordinate.");
    for robot in &m.robots {
        let Some(g) = &robot.geometry else {
            continue;
        };
        doc.heading(3, format!("{} (`{}`)", robot.name, robot.id));
        doc.para(robot_facts(robot));
        let title = format!("{} at the reference pose", robot.name);
        let svg = render_svg!((1500, 560), |root| views::robot_views(&root, &title, g));
        doc.figure(
            &format!("robot-{}", robot.id),
            svg,
            format!(
                "{title}: P = ({}, {}, {}), roll-pitch-yaw ({}, {}, {})°; top, front and side views.",
                fmt(g.position[0]),
                fmt(g.position[1]),
                fmt(g.position[2]),
                fmt(g.rpy_deg[0]),
                fmt(g.rpy_deg[1]),
                fmt(g.rpy_deg[2])
            ),
        )?;
        for ws in results
            .box_workspaces
            .iter()
            .filter(|w| w.robot == robot.id)
        {
            workspace_cloud(robot, ws, doc)?;
        }
    }
    coverage_table(results, reference_set, doc);
    Ok(())
}

/// With several robots: each robot's W_S on its box and, per tension-distribution method, the
/// share of that W_S where the method's tensions are admissible, side by side.
fn coverage_table(results: &Results, reference_set: &str, doc: &mut Doc) {
    let m = &results.manifest;
    let robots: Vec<(&RobotRecord, String)> = m
        .robots
        .iter()
        .map(|r| {
            let set = robot_reference_set(results, &r.id, reference_set);
            (r, set)
        })
        .filter(|(r, set)| {
            results
                .summary
                .iter()
                .any(|row| row.robot == r.id && row.pose_set == *set)
        })
        .collect();
    if robots.len() < 2 {
        return;
    }
    let row_of = |robot: &str, set: &str, method: &str| {
        results
            .summary
            .iter()
            .find(|r| r.robot == robot && r.pose_set == set && r.method == method)
    };
    doc.heading(3, "The robots side by side");
    doc.para(format!("Per robot, on its box: the share of the box in the static workspace W_S and, per tension-distribution method, the share of W_S where its tensions are admissible (100 covers all of W_S; – where the method does not apply to the robot). Reference workspace `{}`.", m.reference_workspace));
    let mut header = vec!["".to_string()];
    header.extend(
        robots
            .iter()
            .map(|(r, set)| format!("`{}` (`{set}`)", r.id)),
    );
    let ws_cells: Vec<Option<&cablebench_results::summary::SummaryRow>> = robots
        .iter()
        .map(|(r, set)| row_of(&r.id, set, &m.reference_workspace))
        .collect();
    let mut table = vec![std::iter::once("W_S, % of the box".to_string())
        .chain(
            ws_cells
                .iter()
                .map(|w| w.map_or("–".to_string(), |w| fmt(w.admissible_percent))),
        )
        .collect::<Vec<_>>()];
    for method in m
        .methods
        .iter()
        .filter(|x| x.role == cablebench_results::Role::Distribution)
    {
        let mut row = vec![format!("`{}`", method.id)];
        for ((r, set), ws) in robots.iter().zip(&ws_cells) {
            let cell = match (row_of(&r.id, set, &method.id), ws) {
                (Some(x), Some(w)) if applies(x) && w.admissible_poses > 0 => {
                    fmt(100.0 * x.admissible_poses as f64 / w.admissible_poses as f64)
                }
                _ => "–".to_string(),
            };
            row.push(cell);
        }
        table.push(row);
    }
    doc.table(header, table);
}

/// The robot's cables, limits, pulleys and source, in one paragraph.
fn robot_facts(robot: &RobotRecord) -> String {
    let range = |v: &[f64]| {
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, &x| {
            (a.0.min(x), a.1.max(x))
        });
        if lo == hi {
            fmt(lo)
        } else {
            format!("{} to {}", fmt(lo), fmt(hi))
        }
    };
    // A cable over a pulley has its pulley drawn, or no exit where the pose is outside the
    // pulley model.
    let pulleys = robot.geometry.as_ref().map_or(0, |g| {
        g.cables
            .iter()
            .filter(|c| c.pulley.is_some() || c.exit.is_none())
            .count()
    });
    let pulley_text = match pulleys {
        0 => "fixed exit points".to_string(),
        n if n == robot.cables => "a swivel pulley at every anchor".to_string(),
        n => format!("swivel pulleys at {n} anchors"),
    };
    let sets = robot.pose_sets.as_ref().map_or(String::new(), |s| {
        format!(
            "; solved on {}",
            s.iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    });
    let source = robot
        .source
        .as_ref()
        .map_or(String::new(), |s| format!(" Source: {}", s.trim()));
    format!(
        "{} cables, {pulley_text}; lower tension limit {}, upper {}{sets}.{source}",
        robot.cables,
        range(&robot.tension_min),
        range(&robot.tension_max)
    )
}

/// The boundary of W_S over one box, from the top and the front.
fn workspace_cloud(
    robot: &RobotRecord,
    ws: &BoxWorkspace,
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let inside = ws.inside.iter().filter(|&&v| v).count();
    let title = format!("W_S of {} over {}", robot.name, ws.pose_set);
    if inside == 0 {
        doc.para(format!("{title}: no pose of the box is in W_S."));
        return Ok(());
    }
    let boundary = ws.boundary();
    if boundary.is_empty() {
        doc.para(format!(
            "{title}: every one of the box's {} grid poses is in W_S, so it has no boundary inside the box.",
            ws.inside.len()
        ));
        return Ok(());
    }
    let corner = |i: usize, j: usize, k: usize| [ws.xs[i], ws.ys[j], ws.zs[k]];
    let (x1, y1, z1) = (ws.xs.len() - 1, ws.ys.len() - 1, ws.zs.len() - 1);
    let frame = [corner(0, 0, 0), corner(x1, y1, z1)];
    let svg = render_svg!((1100, 580), |root| views::cloud_views(
        &root, &title, &boundary, &frame
    ));
    doc.figure(
        &format!("workspace-3d-{}-{}", robot.id, ws.pose_set),
        svg,
        format!(
            "{title}: {} boundary cells of the {inside} grid poses inside W_S ({} % of the box's {}), from the top (colour: z) and the front (colour: y).",
            boundary.len(),
            fmt(100.0 * inside as f64 / ws.inside.len() as f64),
            ws.inside.len()
        ),
    )
}
