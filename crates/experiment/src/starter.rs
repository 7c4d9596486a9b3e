//! A starter experiment for a robot file (`cablebench init`): a grid sized from the robot's
//! frame, a slice through its middle, a straight move at two rates, and every registered family
//! the robot can run, so that its first report has every section and its recommendation every
//! criterion. Families are read from the registry and their parameter descriptions, never named:
//! a required parameter takes its word choices or the family's listed examples, and a family
//! whose required parameter has neither, or that needs data the robot lacks, is left out with a
//! comment saying why.

use crate::ExperimentError;
use cablebench_model::Robot;
use cablebench_tda::{
    build_method, runs_always, runs_on, ParamInfo, ParamKind, ParamMap, ParamValue, REGISTRY,
};
use std::fmt::Write;
use std::path::Path;

/// The starter experiment named `name` for `robot`, entered as `id` from `file` (relative to the
/// experiment), its grid of about `target_poses` poses, as YAML text.
pub fn starter_experiment(
    robot: &Robot,
    name: &str,
    (id, file): (&str, &str),
    target_poses: usize,
) -> String {
    let spec = robot.spec();
    let (lo, hi) = frame(robot);
    let volume: f64 = (0..3).map(|k| hi[k] - lo[k]).product();
    let step = nice_step((volume / target_poses.max(8) as f64).cbrt());
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# A starter experiment for robot `{}`, written by `cablebench init`: a grid sized from",
        spec.name
    );
    let _ = writeln!(out, "# the robot's frame (the box of its anchors; below the highest one for a suspended robot),");
    let _ = writeln!(
        out,
        "# a slice at mid-height, a straight move at two rates, and every family the robot runs."
    );
    let _ = writeln!(out, "version: 1");
    let _ = writeln!(out, "name: {name}");
    let _ = writeln!(
        out,
        "description: Every family on robot `{}`, on a grid of its frame, a slice and a move.",
        spec.name
    );
    let _ = writeln!(out, "robots:\n  - id: {id}\n    file: {file}");
    out.push_str(&pose_sets(&lo, &hi, step));
    let _ = writeln!(out, "methods:");
    out.push_str(&methods(robot));
    // A box of external wrenches for the wrench-set analyses: 5 % of the platform's weight in
    // force, that force at the platform's radius in moment.
    let weight = spec.mass * spec.gravity.norm();
    let radius = spec
        .attachments
        .iter()
        .map(|a| a.norm())
        .fold(0.0, f64::max)
        .max(1e-3);
    let (f, m) = (0.05 * weight, 0.05 * weight * radius);
    let _ = writeln!(
        out,
        "wrench_set: {{kind: box, half_widths: [{f}, {f}, {f}, {m}, {m}, {m}]}}",
        f = number(significant(f)),
        m = number(significant(m))
    );
    let _ = writeln!(out, "tolerance: 1.0e-6");
    out
}

/// The `pose_sets:` lines: the grid of the frame `[lo, hi]` at `step`, a slice at mid-height at
/// half the step, and a straight move across the middle at two rates.
fn pose_sets(lo: &[f64; 3], hi: &[f64; 3], step: f64) -> String {
    // Grid values on multiples of the step, inside the frame.
    let axis = |k: usize| {
        let min = (lo[k] / step).ceil() * step;
        let max = (hi[k] / step).floor() * step;
        format!("{{min: {}, max: {}}}", number(min), number(max.max(min)))
    };
    // On the slice's own grid (half the box's step).
    let z_mid = number(((lo[2] + hi[2]) / step).round() * step / 2.0);
    let y_mid = (lo[1] + hi[1]) / 2.0;
    let along = |t: f64| number(lo[0] + t * (hi[0] - lo[0]));
    let mut out = String::new();
    let _ = writeln!(out, "pose_sets:");
    let _ = writeln!(
        out,
        "  - {{name: grid, kind: box, x: {}, y: {}, z: {}, step: {}}}",
        axis(0),
        axis(1),
        axis(2),
        number(step)
    );
    let _ = writeln!(
        out,
        "  - {{name: mid, kind: slice, x: {}, y: {}, z: {z_mid}, step: {}}}",
        axis(0),
        axis(1),
        number(step / 2.0)
    );
    let _ = writeln!(
        out,
        "  - {{name: move, kind: line, from: [{}, {}, {z_mid}], to: [{}, {}, {z_mid}], duration: 4, rate: [250, 500]}}",
        along(0.25),
        number(y_mid),
        along(0.75),
        number(y_mid)
    );
    out
}

/// One `methods:` line per family the robot runs, or a comment saying why a family is left out.
fn methods(robot: &Robot) -> String {
    let mut out = String::new();
    for family in REGISTRY.iter().map(|f| f.spec()) {
        let required: Vec<&ParamInfo> = family
            .params
            .iter()
            .filter(|p| p.default.is_none())
            .collect();
        let mut fields = vec![format!("family: {}", family.name)];
        let mut probe = ParamMap::new();
        let mut missing = None;
        for p in &required {
            let values: Vec<String> = match p.kind {
                ParamKind::Word(_) => p.choices().iter().map(|c| c.to_string()).collect(),
                _ => p.examples.iter().map(|e| e.to_string()).collect(),
            };
            let Some(first) = values.first() else {
                missing = Some(p.name);
                break;
            };
            probe.insert(p.name.to_string(), param_value(first));
            fields.push(match values.len() {
                1 => format!("{}: {first}", p.name),
                _ => format!("{}: [{}]", p.name, values.join(", ")),
            });
        }
        if let Some(param) = missing {
            let _ = writeln!(
                out,
                "  # {}: left out, its parameter `{param}` has no default to start from",
                family.name
            );
            continue;
        }
        let built = build_method(family.name, &probe);
        if built.as_ref().is_ok_and(|m| runs_always(m.meta())) {
            // Every experiment runs it already.
            continue;
        }
        match built.map(|m| runs_on(m.as_ref(), robot)) {
            Ok(Ok(())) => {
                let _ = writeln!(out, "  - {{{}}}", fields.join(", "));
            }
            Ok(Err(why)) => {
                let _ = writeln!(out, "  # {}: left out, {why}", family.name);
            }
            Err(e) => {
                let _ = writeln!(out, "  # {}: left out, {e}", family.name);
            }
        }
    }
    out
}

/// A YAML value of a parameter as the family builder takes it.
fn param_value(text: &str) -> ParamValue {
    if let Some(list) = text.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
        return ParamValue::Numbers(
            list.split(',')
                .filter_map(|v| v.trim().parse().ok())
                .collect(),
        );
    }
    match text {
        "inf" => ParamValue::Number(f64::INFINITY),
        _ => text
            .parse()
            .map(ParamValue::Number)
            .unwrap_or_else(|_| ParamValue::Text(text.to_string())),
    }
}

/// The robot's frame: the box of its anchors in x and y; in z, that box, or for anchors all at
/// one height (a suspended robot) from the floor (z = 0 when the anchors are above it) to 5/6
/// of their height, where a payload hangs.
fn frame(robot: &Robot) -> ([f64; 3], [f64; 3]) {
    let anchors = crate::hull::frame_of(&robot.spec().anchors);
    let (mut lo, mut hi) = (anchors.map(|a| a[0]), anchors.map(|a| a[1]));
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if hi[2] - lo[2] < 0.1 * size {
        let top = hi[2];
        lo[2] = if top > 0.0 { 0.0 } else { top - size };
        hi[2] = lo[2] + 5.0 / 6.0 * (top - lo[2]);
    }
    (lo, hi)
}

/// The step of 1, 2, 2.5 or 5 × 10ᵏ nearest below `raw`.
fn nice_step(raw: f64) -> f64 {
    let decade = 10f64.powf(raw.log10().floor());
    [5.0, 2.5, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&s| s <= raw)
        .unwrap_or(decade)
}

/// Three significant digits.
fn significant(v: f64) -> f64 {
    if v == 0.0 {
        return 0.0;
    }
    let scale = 10f64.powf(2.0 - v.abs().log10().floor());
    (v * scale).round() / scale
}

/// A number as YAML text, without float noise (`0.30000000000000004` reads `0.3`).
fn number(v: f64) -> String {
    let rounded = (v * 1e9).round() / 1e9;
    cablebench_results::format_number(if rounded == 0.0 { 0.0 } else { rounded })
}

/// Reads the robot file at `path` as an experiment would, with every check and its errors.
pub fn load_robot(path: &Path) -> Result<Robot, ExperimentError> {
    crate::plan::robot_of_file(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_round_numbers_below_the_raw_one() {
        assert_eq!(nice_step(0.3), 0.25);
        assert_eq!(nice_step(0.07), 0.05);
        assert_eq!(nice_step(1.0), 1.0);
        assert_eq!(nice_step(1.9), 1.0);
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(significant(19.62), 19.6);
    }
}
