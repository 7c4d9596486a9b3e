//! The hulls by ray bisection: per robot × hull, each method's volume from its rays beside the
//! grid's count × cell volume of the box it is clipped to, with the poses each evaluated, and
//! the reference workspace's hull drawn. Numbers come from `hull.parquet` and the summary.

use super::document::Doc;
use super::format::fmt;
use crate::charts::render_svg;
use crate::data::{HullData, Results};
use crate::views;
use crate::ReportError;
use cablebench_results::HULL_FILE;

/// The section, when the run has hulls.
pub(super) fn hulls(results: &Results, doc: &mut Doc) -> Result<(), ReportError> {
    if results.hulls.is_empty() {
        return Ok(());
    }
    doc.heading(2, "Workspace hulls by ray bisection");
    doc.para(format!(
        "Per method, rays leave the hull's centre along the vertices of an icosphere; each ray ends at the box it is clipped to if the method admits the pose there, else its boundary is bisected between the last distance admitted and the first not admitted (`{HULL_FILE}` holds each ray's bracket). The volume is ⅓ Σ wᵢ rᵢ³ over the rays, rᵢ the middle of ray i's bracket and wᵢ its share of the sphere's solid angle; the bracket column is that sum over the brackets' ends. The grid's volume is its admissible poses times a cell of the box: the hull is clipped to the union of the box's cells, so both estimate the same volume. A hull is star-shaped about its centre: a region a ray leaves and re-enters counts only to the crossing its bisection finds. Poses are counted as evaluated, the centre's test included; a grid pose solves every method at once, a hull's evaluation one method."
    ));
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for h in &results.hulls {
        if !groups.contains(&(h.robot.as_str(), h.hull.as_str())) {
            groups.push((h.robot.as_str(), h.hull.as_str()));
        }
    }
    for (robot, name) in groups {
        let members: Vec<&HullData> = results
            .hulls
            .iter()
            .filter(|h| h.robot == robot && h.hull == name)
            .collect();
        hull_group(results, &members, doc)?;
    }
    Ok(())
}

/// One robot × hull: the table of its methods and the drawing of the reference workspace's.
fn hull_group(results: &Results, members: &[&HullData], doc: &mut Doc) -> Result<(), ReportError> {
    let m = &results.manifest;
    let h0 = members[0];
    let rays = h0.directions.len();
    doc.heading(
        3,
        format!(
            "Robot `{}`, hull `{}` within box `{}`",
            h0.robot, h0.hull, h0.within
        ),
    );
    doc.para(format!(
        "{rays} rays ({} subdivisions) from [{}, {}, {}].",
        h0.subdivisions,
        fmt(h0.center[0]),
        fmt(h0.center[1]),
        fmt(h0.center[2])
    ));
    let table = members.iter().map(|h| hull_row(results, h)).collect();
    doc.table(
        [
            "Method",
            "id",
            "hull volume",
            "bracket",
            "grid volume",
            "hull − grid",
            "poses evaluated",
            "grid poses",
            "fewer poses",
            "rays ending at the box",
        ]
        .map(String::from)
        .to_vec(),
        table,
    );
    let reference = m.workspace_method().map(|w| w.id.clone());
    let drawn = members
        .iter()
        .find(|h| Some(&h.method) == reference.as_ref())
        .unwrap_or(&members[0]);
    draw(drawn, doc)
}

/// One method's line of the hull table: its volume and bracket beside the grid's, the poses
/// each evaluated, the rays that end at the box.
fn hull_row(results: &Results, h: &HullData) -> Vec<String> {
    let m = &results.manifest;
    let rays = h.directions.len();
    let label = m
        .method(&h.method)
        .map_or(h.method.clone(), |x| x.label.clone());
    let (volume, lower, upper) = h.volumes();
    let grid = results
        .summary
        .iter()
        .find(|r| r.robot == h.robot && r.pose_set == h.within && r.method == h.method);
    let grid_volume = grid.map(|r| r.admissible_poses as f64 * h.cell_volume);
    let evaluated = h.evaluations + 1;
    let at_box = h
        .inside
        .iter()
        .zip(&h.limit)
        .filter(|(a, l)| a == l)
        .count();
    let relative = |g: f64| match g > 0.0 {
        true => format!("{:+.2} %", 100.0 * (volume - g) / g),
        false => "–".to_string(),
    };
    vec![
        label,
        format!("`{}`", h.method),
        match h.center_admitted {
            true => format!("{volume:.3}"),
            false => "0 (centre not admitted)".to_string(),
        },
        format!("{lower:.3} – {upper:.3}"),
        grid_volume.map_or("–".to_string(), |g| format!("{g:.3}")),
        grid_volume.map_or("–".to_string(), relative),
        evaluated.to_string(),
        grid.map_or("–".to_string(), |r| r.poses.to_string()),
        grid.map_or("–".to_string(), |r| {
            format!("{:.1}×", r.poses as f64 / evaluated as f64)
        }),
        format!("{at_box} of {rays}"),
    ]
}

/// The hull of `h` drawn in three views, its triangles from the lattice.
fn draw(h: &HullData, doc: &mut Doc) -> Result<(), ReportError> {
    if !h.center_admitted {
        return Ok(());
    }
    let (_, triangles) = cablebench_results::hull::lattice(h.subdivisions);
    let points = h.points();
    let b = &h.bounds;
    let frame = [[b[0][0], b[1][0], b[2][0]], [b[0][1], b[1][1], b[2][1]]];
    let title = format!(
        "Hull of `{}` on `{}` ({} rays)",
        h.method,
        h.robot,
        points.len()
    );
    let svg = render_svg!((1500, 560), |root| views::surface_views(
        &root, &title, &points, &triangles, &frame
    ));
    doc.figure(
        &format!("hull-{}-{}-{}", h.robot, h.hull, h.method),
        svg,
        format!(
            "The hull of `{}` on robot `{}`: the triangles joining the rays' boundary points, from the top, the front and the side, coloured by the hidden coordinate; the grey outline is box `{}`'s cells.",
            h.method, h.robot, h.within
        ),
    )
}
