//! Pose sets of kind `hull`: the workspace hull by ray bisection (Pott's approach, as in WireX
//! `CWorkspaceHull` and cdpyr `analysis/workspace/hull.py`), checked and expanded into a
//! [`Hull`]: its centre, its rays (the icosphere lattice of `cablebench_results::hull`), the
//! bounds of the box whose cells clip it, and each ray's search length. A hull holds no poses:
//! which ones are evaluated depends on the answers, so the runner makes them.

use crate::poses::Poses;
use crate::schema::PoseSetSpec;
use crate::ExperimentError;
use cablebench_model::{Pose, UnitQuaternion, Vector3};
use cablebench_results::hull::{lattice, ray_limit, weights, MAX_SUBDIVISIONS};
use std::path::Path;

/// The default subdivisions: 642 rays.
pub const DEFAULT_SUBDIVISIONS: u32 = 3;
/// The default bisection steps per ray.
pub const DEFAULT_DEPTH: u32 = 10;
/// The most bisection steps per ray: past 40 the bracket is below a double's resolution of
/// any frame's size.
pub const MAX_DEPTH: u32 = 40;

/// A hull, ready to bisect.
#[derive(Debug, Clone)]
pub struct Hull {
    /// Name used in result files.
    pub name: String,
    /// The box pose set whose cells bound it.
    pub within: String,
    /// Where the rays start.
    pub center: Vector3<f64>,
    /// The platform's orientation at every pose of the hull (the box's).
    pub orientation: UnitQuaternion<f64>,
    /// `[min, max]` per axis: the union of the box's grid cells (each grid value at the centre
    /// of its cell), so the hull's volume compares with the grid's count × cell volume.
    pub bounds: [[f64; 2]; 3],
    /// The volume of one of the box's cells: its count × this is the grid's volume estimate.
    pub cell_volume: f64,
    /// The search radius cap, when given.
    pub radius: Option<f64>,
    /// Icosphere subdivisions.
    pub subdivisions: u32,
    /// Bisection steps per ray.
    pub depth: u32,
    /// Unit directions, in lattice order.
    pub rays: Vec<Vector3<f64>>,
    /// Each ray's quadrature weight (solid angle; they sum to 4π).
    pub weights: Vec<f64>,
}

impl Hull {
    /// How far ray `i` is searched: to the bounds' faces, or the radius if nearer.
    pub fn limit(&self, i: usize) -> f64 {
        let d = &self.rays[i];
        let c = &self.center;
        ray_limit(
            &[c[0], c[1], c[2]],
            &[d[0], d[1], d[2]],
            &self.bounds,
            self.radius,
        )
    }

    /// The pose at distance `t` along ray `i`.
    pub fn pose(&self, i: usize, t: f64) -> Pose {
        Pose {
            position: self.center + self.rays[i] * t,
            orientation: self.orientation,
        }
    }

    /// The pose at the centre.
    pub fn center_pose(&self) -> Pose {
        Pose {
            position: self.center,
            orientation: self.orientation,
        }
    }
}

/// A robot as a hull's centre is checked against it: its id and its anchors.
pub(crate) type Frame<'a> = (&'a str, &'a [Vector3<f64>]);

/// The hulls of the experiment's `specs`, each checked against the plan's pose set `names`, its
/// `boxes` (name and grid of each box pose set) and, through `frames`, the robots that run the
/// box it names.
pub(crate) fn planned_hulls<'a>(
    path: &Path,
    text: &str,
    specs: &[PoseSetSpec],
    names: &[&str],
    boxes: &[(&str, &Poses)],
    frames: impl Fn(&str) -> Vec<Frame<'a>>,
) -> Result<Vec<Hull>, ExperimentError> {
    let mut hulls: Vec<Hull> = Vec::new();
    for spec in specs {
        let PoseSetSpec::Hull {
            name,
            within,
            center,
            subdivisions,
            depth,
            radius,
        } = spec
        else {
            continue;
        };
        // The entry's own line: its name followed by the end of a flow or block value (the
        // bare `name: h` could match an earlier `name: hull-study`).
        let needle = [
            format!("name: {name},"),
            format!("name: {name}\n"),
            format!("name: {name}"),
        ]
        .into_iter()
        .find(|n| text.contains(n.as_str()))
        .unwrap_or_default();
        let fail = |message: String| ExperimentError::near(path, text, &needle, message);
        if hulls.iter().any(|h| h.name == *name) || names.contains(&name.as_str()) {
            return Err(fail(format!("pose set `{name}` is defined twice")));
        }
        let (subdivisions, depth) = counts(name, *subdivisions, *depth).map_err(&fail)?;
        let (bounds, orientation, cell_volume) = box_cells(name, within, boxes).map_err(&fail)?;
        let center = Vector3::new(center[0].0, center[1].0, center[2].0);
        let inside = |b: &[[f64; 2]; 3]| (0..3).all(|k| b[k][0] < center[k] && center[k] < b[k][1]);
        if !inside(&bounds) {
            return Err(fail(format!(
                "hull `{name}`: the centre {} is outside the cells of box `{within}` ({})",
                shown(&center),
                shown_bounds(&bounds)
            )));
        }
        for (id, anchors) in frames(within) {
            let frame = frame_of(anchors);
            let within_frame = (0..2).all(|k| frame[k][0] <= center[k] && center[k] <= frame[k][1])
                && center[2] <= frame[2][1];
            if !within_frame {
                return Err(fail(format!("hull `{name}`: the centre {} is outside robot `{}`'s frame (its anchors span x {} to {}, y {} to {}, and the highest is at z {})", shown(&center), id, frame[0][0], frame[0][1], frame[1][0], frame[1][1], frame[2][1])));
            }
        }
        let (directions, triangles) = lattice(subdivisions);
        hulls.push(Hull {
            name: name.clone(),
            within: within.clone(),
            center,
            orientation,
            bounds,
            cell_volume,
            radius: radius.map(|r| r.0),
            subdivisions,
            depth,
            weights: weights(&directions, &triangles),
            rays: directions
                .iter()
                .map(|d| Vector3::new(d[0], d[1], d[2]))
                .collect(),
        });
    }
    Ok(hulls)
}

/// A box's cells as a hull reads them: `[min, max]` per axis, the orientation, a cell's volume.
type BoxCells = ([[f64; 2]; 3], UnitQuaternion<f64>, f64);

/// The subdivisions and depth of hull `name`, defaults applied, each checked against its range.
fn counts(name: &str, subdivisions: Option<u32>, depth: Option<u32>) -> Result<(u32, u32), String> {
    let subdivisions = subdivisions.unwrap_or(DEFAULT_SUBDIVISIONS);
    if subdivisions > MAX_SUBDIVISIONS {
        return Err(format!("hull `{name}`: `subdivisions` must be 0 to {MAX_SUBDIVISIONS} (10·4^k + 2 rays, 12 to 40962), found {subdivisions}"));
    }
    let depth = depth.unwrap_or(DEFAULT_DEPTH);
    if !(1..=MAX_DEPTH).contains(&depth) {
        return Err(format!("hull `{name}`: `depth` (bisection steps per ray) must be 1 to {MAX_DEPTH}, found {depth}"));
    }
    Ok((subdivisions, depth))
}

/// The cells of box `within` (each axis's values at the centres of their cells), its one
/// orientation and the volume of a cell; an error message if `within` is no such box.
fn box_cells(name: &str, within: &str, boxes: &[(&str, &Poses)]) -> Result<BoxCells, String> {
    let Some((_, poses)) = boxes.iter().find(|(n, _)| *n == within) else {
        let boxes: Vec<&str> = boxes.iter().map(|(n, _)| *n).collect();
        return Err(format!("hull `{name}`: `within` names `{within}`, which is no box pose set of this experiment (boxes: {})", if boxes.is_empty() { "none".to_string() } else { boxes.join(", ") }));
    };
    let Poses::Grid {
        xs,
        ys,
        zs,
        orientations,
    } = poses
    else {
        unreachable!("a box is a grid");
    };
    if orientations.len() != 1 {
        return Err(format!(
            "hull `{name}`: box `{within}` crosses {} orientations; a hull is at one orientation",
            orientations.len()
        ));
    }
    let mut bounds = [[0.0; 2]; 3];
    let mut cell_volume = 1.0;
    for (k, values) in [xs, ys, zs].into_iter().enumerate() {
        let n = values.len();
        if n < 2 {
            return Err(format!("hull `{name}`: box `{within}` has one value on its {} axis; a hull needs cells, so at least two values per axis", ["x", "y", "z"][k]));
        }
        bounds[k] = [
            values[0] - 0.5 * (values[1] - values[0]),
            values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]),
        ];
        cell_volume *= (bounds[k][1] - bounds[k][0]) / n as f64;
    }
    Ok((bounds, orientations[0], cell_volume))
}

/// The box of a robot's anchors, `[min, max]` per axis. A hull's centre must lie in it in x and
/// y and below its highest anchor (a suspended robot's anchors may all be at one height); the
/// starter experiment sizes its grid from it.
pub(crate) fn frame_of(anchors: &[Vector3<f64>]) -> [[f64; 2]; 3] {
    let mut frame = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
    for a in anchors {
        for k in 0..3 {
            frame[k] = [frame[k][0].min(a[k]), frame[k][1].max(a[k])];
        }
    }
    frame
}

fn shown(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

fn shown_bounds(b: &[[f64; 2]; 3]) -> String {
    format!(
        "x {} to {}, y {} to {}, z {} to {}",
        b[0][0], b[0][1], b[1][0], b[1][1], b[2][0], b[2][1]
    )
}
