//! A pose's rows do not depend on its neighbours. The runner builds the problems of
//! consecutive poses side by side (their 8-cable factorizations share vector registers) and
//! reuses one problem's storage from pose to pose, so a lane that leaked into another, or a
//! stale cache, would show here: the same poses in three orders (rotated by one and by two,
//! and reversed, so each pose meets other neighbours and other lanes), on robots of 7, 8 and
//! 12 cables and on the pulley robot, with a degenerate pose (a cable of zero length), poses
//! outside the workspace and poses outside the pulley model among them. Every column but the
//! timings and the pose's place in its set must be the same for each pose in every order.

use crate::common::run_and_read_poses;
use polars::prelude::*;
use std::collections::HashMap;
use std::path::Path;

/// Positions; the third is the scaled CoGiRo's anchor 1 less its attachment 1 (cable 1 of
/// zero length).
const POSITIONS: [[f64; 3]; 13] = [
    [0.0, 0.0, 1.0],
    [0.5, 0.3, 1.2],
    [-4.45, -1.55, 3.0],
    [4.5, 1.7, 0.1],
    [1.0, -0.5, 2.0],
    [-2.0, 1.0, 0.5],
    [3.0, 0.0, 2.4],
    [0.0, 0.0, 0.0],
    [-3.5, -1.2, 1.5],
    [2.0, 1.5, 1.0],
    [-1.0, -1.0, 2.2],
    [4.0, -1.5, 0.3],
    [0.2, 0.1, 1.9],
];

fn pose_list(name: &str, order: &[usize]) -> String {
    let poses: String = order
        .iter()
        .map(|&i| {
            let [x, y, z] = POSITIONS[i];
            format!("      - position: [{x}, {y}, {z}]\n")
        })
        .collect();
    format!("  - name: {name}\n    kind: list\n    poses:\n{poses}")
}

#[test]
fn a_poses_rows_do_not_depend_on_its_neighbours() {
    let tmp = tempfile::tempdir().unwrap();
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots");
    let n = POSITIONS.len();
    let forward: Vec<usize> = (0..n).collect();
    let orders = [
        ("forward", forward.clone()),
        ("by-one", (0..n).map(|i| (i + 1) % n).collect()),
        ("by-two", (0..n).map(|i| (i + 2) % n).collect()),
        ("reversed", forward.iter().rev().copied().collect()),
    ];
    let robot =
        |id: &str, file: &str| format!("  - id: {id}\n    file: {}\n", robots.join(file).display());
    let text = format!(
        "version: 1\nname: neighbours\nrobots:\n{}{}{}{}pose_sets:\n{}methods:\n  - family: pnorm\n    \
         p: [2, 4, inf]\n    constraint: [none, lower]\n    reference: [zero, mid]\n  - family: \
         barycenter\n",
        robot("eight", "cogiro-scaled.yaml"),
        robot("seven", "cogiro-scaled-7.yaml"),
        robot("twelve", "cogiro-scaled-12.yaml"),
        robot("pulleys", "cogiro-scaled-pulleys.yaml"),
        orders
            .iter()
            .map(|(name, order)| pose_list(name, order))
            .collect::<String>(),
    );
    let file = tmp.path().join("neighbours.yaml");
    std::fs::write(&file, text).unwrap();
    let plan = cablebench_experiment::load(&file).unwrap();
    let out = tmp.path().join("out");
    let df = run_and_read_poses(&plan, &out, 64);
    let compared: Vec<&Column> = df
        .get_column_names()
        .into_iter()
        .filter(|name| {
            !(name.contains("time") || name.ends_with("_ns") || name.starts_with("pose_"))
        })
        .map(|name| df.column(name).unwrap())
        .collect();
    let text_of = |name: &str, r: usize| df.column(name).unwrap().get(r).unwrap().to_string();
    // (robot, position, method) → the row's compared values, per order.
    let mut rows: HashMap<String, HashMap<String, String>> = HashMap::new();
    let mut statuses = std::collections::BTreeSet::new();
    for r in 0..df.height() {
        let key = ["robot", "x", "y", "z", "method"]
            .map(|c| text_of(c, r))
            .join(" ");
        let values: Vec<String> = compared
            .iter()
            .map(|c| format!("{}={}", c.name(), c.get(r).unwrap()))
            .collect();
        statuses.insert(text_of("status", r));
        rows.entry(key)
            .or_default()
            .insert(text_of("pose_set", r), values.join(" "));
    }
    // Each robot × position × method once per order.
    assert_eq!(rows.len(), 4 * n * plan.methods.len());
    for (key, by_order) in &rows {
        assert_eq!(by_order.len(), orders.len(), "{key}");
        let first = &by_order["\"forward\""];
        for (order, values) in by_order {
            assert_eq!(values, first, "{key}: {order} against forward");
        }
    }
    // The poses include solved, infeasible and invalid ones.
    for status in ["\"solved\"", "\"infeasible\"", "\"invalid-pose\""] {
        assert!(statuses.contains(status), "no {status} row in {statuses:?}");
    }
}
