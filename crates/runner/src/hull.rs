//! The hulls by ray bisection: per robot × hull × method, the centre tested, then every ray
//! bisected (in parallel) between the last distance the method admits and the first it does
//! not, each pose judged exactly as a row of the run is ([`PoseSolver::admits`]); written as
//! [`HULL_FILE`](cablebench_results::HULL_FILE).
//!
//! Along ray i with search length L (to the box's cells, or the hull's radius): the ray ends at
//! L if the method admits the pose there, else its boundary is bisected within L / 2^depth
//! ([`cablebench_results::hull::bisect_ray`], which states the invariant).

use crate::execute::{OutputLayout, PoseSolver};
use cablebench_experiment::{Hull, Plan, PlannedRobot};
use cablebench_results::hull as col;
use polars::prelude::*;
use rayon::prelude::*;
use std::time::Instant;

/// One ray's bracket of the boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayBracket {
    /// The largest distance found admitted (0: only the centre).
    pub inside: f64,
    /// The smallest distance found not admitted, or the limit when it is admitted.
    pub outside: f64,
    /// The ray's search length.
    pub limit: f64,
    /// Poses evaluated.
    pub evaluations: u32,
    /// Wall time of those evaluations, ns.
    pub elapsed_ns: u64,
}

/// One method's hull on one robot.
#[derive(Debug, Clone)]
pub struct HullRun {
    /// Robot id.
    pub robot: String,
    /// Index of the hull in the plan.
    pub hull: usize,
    /// Index of the method in the plan.
    pub method: usize,
    /// Whether the method admits the centre (if not, every bracket is `[0, 0]`).
    pub center_admitted: bool,
    /// Per ray, in lattice order.
    pub rays: Vec<RayBracket>,
}

/// Bisects ray `i` of `hull` with the criterion `admits` ([`col::bisect_ray`]).
pub(crate) fn bisect(
    hull: &Hull,
    i: usize,
    admits: impl Fn(&cablebench_model::Pose) -> bool,
) -> RayBracket {
    let start = Instant::now();
    let limit = hull.limit(i);
    let (inside, outside, evaluations) =
        col::bisect_ray(limit, hull.depth, |t| admits(&hull.pose(i, t)));
    RayBracket {
        inside,
        outside,
        limit,
        evaluations,
        elapsed_ns: start.elapsed().as_nanos() as u64,
    }
}

/// The hull of method `k` on robot `r`, its rays bisected on `pool`; `None` when the method
/// does not run on the robot.
pub(crate) fn hull_of(
    plan: &Plan,
    layout: &OutputLayout,
    r: &PlannedRobot,
    h: usize,
    k: usize,
    pool: &rayon::ThreadPool,
) -> Option<HullRun> {
    let hull = &plan.hulls[h];
    let solver = PoseSolver::for_method(plan, layout, r, k);
    if !solver.supports(k) {
        return None;
    }
    let center_admitted = solver.admits(&hull.center_pose(), k);
    let rays = if center_admitted {
        pool.install(|| {
            (0..hull.rays.len())
                .into_par_iter()
                .map(|i| bisect(hull, i, |pose| solver.admits(pose, k)))
                .collect()
        })
    } else {
        (0..hull.rays.len())
            .map(|i| RayBracket {
                inside: 0.0,
                outside: 0.0,
                limit: hull.limit(i),
                evaluations: 0,
                elapsed_ns: 0,
            })
            .collect()
    };
    Some(HullRun {
        robot: r.id.clone(),
        hull: h,
        method: k,
        center_admitted,
        rays,
    })
}

/// Every hull of the plan: per hull, each robot that runs its box, each method that runs on it.
pub fn solve_hulls(plan: &Plan, pool: &rayon::ThreadPool) -> Vec<HullRun> {
    let layout = OutputLayout::of(plan);
    let mut runs = Vec::new();
    for (h, hull) in plan.hulls.iter().enumerate() {
        let Some(grid) = plan.pose_sets.iter().find(|s| s.name == hull.within) else {
            continue;
        };
        for r in plan.robots.iter().filter(|r| r.runs(grid)) {
            runs.extend(
                (0..plan.methods.len()).filter_map(|k| hull_of(plan, &layout, r, h, k, pool)),
            );
        }
    }
    runs
}

/// The rows of [`HULL_FILE`](cablebench_results::HULL_FILE): one per run × ray.
pub(crate) fn hull_frame(plan: &Plan, runs: &[HullRun]) -> PolarsResult<DataFrame> {
    let rows: Vec<(&HullRun, usize)> = runs
        .iter()
        .flat_map(|run| (0..run.rays.len()).map(move |i| (run, i)))
        .collect();
    let hull = |run: &HullRun| &plan.hulls[run.hull];
    let text = |f: &dyn Fn(&HullRun) -> String| -> Vec<String> {
        rows.iter().map(|(run, _)| f(run)).collect()
    };
    let number = |f: &dyn Fn(&HullRun, usize) -> f64| -> Vec<f64> {
        rows.iter().map(|&(run, i)| f(run, i)).collect()
    };
    let mut columns = vec![
        Column::new(col::ROBOT.into(), text(&|r| r.robot.clone())),
        Column::new(col::HULL.into(), text(&|r| hull(r).name.clone())),
        Column::new(col::WITHIN.into(), text(&|r| hull(r).within.clone())),
        Column::new(
            col::METHOD.into(),
            text(&|r| plan.methods[r.method].id().to_string()),
        ),
        Column::new(
            col::SUBDIVISIONS.into(),
            rows.iter()
                .map(|(r, _)| hull(r).subdivisions)
                .collect::<Vec<u32>>(),
        ),
        Column::new(
            col::RAY.into(),
            rows.iter().map(|&(_, i)| i as u32).collect::<Vec<u32>>(),
        ),
    ];
    for (k, name) in col::CENTER.into_iter().enumerate() {
        columns.push(Column::new(name.into(), number(&|r, _| hull(r).center[k])));
    }
    columns.push(Column::new(
        col::CELL_VOLUME.into(),
        number(&|r, _| hull(r).cell_volume),
    ));
    for k in 0..3 {
        columns.push(Column::new(
            col::BOUND_MIN[k].into(),
            number(&|r, _| hull(r).bounds[k][0]),
        ));
        columns.push(Column::new(
            col::BOUND_MAX[k].into(),
            number(&|r, _| hull(r).bounds[k][1]),
        ));
    }
    columns.push(Column::new(
        col::CENTER_ADMITTED.into(),
        rows.iter()
            .map(|(r, _)| r.center_admitted)
            .collect::<Vec<bool>>(),
    ));
    for (k, name) in col::DIRECTION.into_iter().enumerate() {
        columns.push(Column::new(name.into(), number(&|r, i| hull(r).rays[i][k])));
    }
    columns.extend([
        Column::new(col::RADIUS_INSIDE.into(), number(&|r, i| r.rays[i].inside)),
        Column::new(
            col::RADIUS_OUTSIDE.into(),
            number(&|r, i| r.rays[i].outside),
        ),
        Column::new(col::LIMIT.into(), number(&|r, i| r.rays[i].limit)),
        Column::new(
            col::EVALUATIONS.into(),
            rows.iter()
                .map(|&(r, i)| r.rays[i].evaluations)
                .collect::<Vec<u32>>(),
        ),
        Column::new(
            col::ELAPSED_NS.into(),
            rows.iter()
                .map(|&(r, i)| r.rays[i].elapsed_ns)
                .collect::<Vec<u64>>(),
        ),
    ]);
    DataFrame::new(rows.len(), columns)
}
