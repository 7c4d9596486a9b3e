//! The method model is open end to end: a family defined only here, in a test (not in the
//! registry), runs through the runner and appears in every table and chart of the generated
//! report — its own section, the sweep table and chart along its declared axis, the cross-family
//! comparison table and both comparison charts, the timing table and the workspace slices — and
//! its declared per-pose output becomes a column of `poses.parquet`. No report code names it.
//! The family is written as CONTRIBUTING.md says, and CONTRIBUTING.md names every item it
//! had to write (the second test).

use cablebench_runner::{run, RunOptions, DEFAULT_BATCH_POSES};
use cablebench_tda::{
    Constraint, FamilyRole, FamilySpec, IdStyle, MethodFamily, MethodMeta, OutputInfo, ParamError,
    ParamInfo, ParamKind, ParamMap, ParamValue, Problem, Solution, Status, TensionDistribution,
};
use nalgebra::DVector;
use std::path::Path;

/// The projection of `weight · f_mid` onto the solutions of `W f = w`.
static SPEC: FamilySpec = FamilySpec {
    name: "shifted-projection",
    title: "shifted projection",
    summary: "the solution nearest weight * f_mid (a test-only family)",
    params: &[ParamInfo {
        name: "weight",
        summary: "scale of the mid-range tensions",
        kind: ParamKind::Number,
        default: None,
        id_style: IdStyle::NameValue,
        examples: &[],
    }],
    role: FamilyRole::Distribution,
    sweep: Some("weight"),
    cost: Some("one projection per pose, onto the nullspace of W."),
    outputs: &[OutputInfo {
        name: "shift_norm",
        unit: "force",
        summary: "‖f − f_p‖ (test output)",
    }],
};

struct ShiftedFamily;

impl MethodFamily for ShiftedFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }
    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = cablebench_tda::resolve_params(&SPEC, params)?;
        let weight = values.number("weight").unwrap_or(0.0);
        Ok(Box::new(Shifted {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            weight,
        }))
    }
    fn conformance_variants(&self) -> Vec<ParamMap> {
        vec![]
    }
}

#[derive(Debug)]
struct Shifted {
    meta: MethodMeta,
    weight: f64,
}

impl TensionDistribution for Shifted {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }
    fn describe(&self) -> String {
        "projection of weight * f_mid".into()
    }
    fn guarantees(&self) -> Constraint {
        Constraint::None
    }
    fn supports(&self, _cables: usize) -> Result<(), String> {
        Ok(())
    }
    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        let Some(ns) = problem.nullspace() else {
            return Solution::failed(n, Status::RankDeficient, 0);
        };
        let target: DVector<f64> = problem.f_mid() * self.weight - &ns.particular;
        let f = &ns.particular + &ns.basis * ns.basis.tr_mul(&target);
        let mut s = Solution::solved(f, 0);
        s.outputs = vec![(&s.tensions - &ns.particular).norm()];
        s
    }
    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}

#[test]
fn a_family_defined_in_a_test_appears_in_every_table_and_chart() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut plan =
        cablebench_experiment::load(&repo.join("tests/fixtures/good/report-fixture.yaml")).unwrap();
    for weight in [0.0, 0.5, 1.0] {
        let params = ParamMap::from([("weight".into(), ParamValue::Number(weight))]);
        plan.methods.push(ShiftedFamily.build(&params).unwrap());
    }
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    run(
        &plan,
        &RunOptions {
            out_dir: results.clone(),
            threads: 2,
            force: false,
            progress: false,
            batch_poses: DEFAULT_BATCH_POSES,
            cancel: None,
            shard: None,
        },
    )
    .unwrap();
    let report = tmp.path().join("report");
    let written = cablebench_report::generate(&results, &report).unwrap();
    let readme = std::fs::read_to_string(report.join("README.md")).unwrap();
    let ids = [
        "shifted-projection-weight0",
        "shifted-projection-weight0.5",
        "shifted-projection-weight1",
    ];
    // Its own section, with its title and summary.
    assert!(
        readme.contains("### shifted projection (`shifted-projection`)"),
        "{readme}"
    );
    assert!(readme.contains("the solution nearest weight * f<sub>mid</sub>"));
    // What it says of its cost, through the manifest.
    assert!(
        readme.contains("What a solve costs: one projection per pose, onto the nullspace of W.")
    );
    // Every variant in the comparison table, its family table and the timing table.
    for id in ids {
        assert!(
            readme.matches(&format!("`{id}`")).count() >= 2,
            "{id} missing"
        );
    }
    for label in [
        "shifted projection, weight = 0.5",
        "shifted projection, weight = 1",
    ] {
        assert!(readme.contains(label), "{label} missing");
    }
    // Its balance beside μ in the comparison table (the runner computes it from any family's
    // tensions), with why the margin mirrors μ on a robot whose cables share their limits.
    assert!(
        readme.contains("| p5 limit margin | median spread |"),
        "{readme}"
    );
    assert!(readme.contains("Every cable of this robot has the same limits"));
    let compared = &readme[readme.find("### All methods compared").unwrap()..];
    let row = compared
        .lines()
        .find(|l| l.contains("`shifted-projection-weight1`"))
        .unwrap();
    assert!(!row.contains("| – | – |"), "{row}");
    // The sweep table along its own axis and the chart along it.
    assert!(readme.contains("Admissible percentage along weight"));
    assert!(readme.contains("| weight = 0 | weight = 0.5 | weight = 1 |"));
    let sweep =
        std::fs::read_to_string(report.join("sweep-shifted-projection-cogiro.svg")).unwrap();
    assert!(sweep.contains("weight"));
    // Both comparison charts plot a point per variant, coloured as its family's legend entry.
    // (Labels are placed only where they overlap nothing, and points on top of one another
    // share one label — weight 1 is exactly the minimum 2-norm about f_mid — so the points,
    // not the labels, are counted.)
    for chart in ["compare-mu-cogiro.svg", "compare-time-cogiro.svg"] {
        let svg = std::fs::read_to_string(report.join(chart)).unwrap();
        let legend = svg
            .find("shifted projection\n</text>")
            .unwrap_or_else(|| panic!("{chart}: no legend entry"));
        let marker = &svg[svg[..legend].rfind("<circle").unwrap()..legend];
        let fill = &marker[marker.find("fill=\"").unwrap() + 6..];
        let fill = &fill[..fill.find('"').unwrap()];
        let points = svg
            .matches("<circle")
            .zip(svg.split("<circle").skip(1))
            .filter(|(_, c)| c.contains(&format!("r=\"4\" opacity=\"1\" fill=\"{fill}\"")))
            .count();
        // Three points and the legend's marker.
        assert_eq!(points, ids.len() + 1, "{chart}: points coloured {fill}");
        assert!(svg.contains(ids[0]), "{chart}: {} unlabelled", ids[0]);
    }
    // Its workspace slices.
    assert!(written
        .files
        .iter()
        .any(|f| f == "slice-cogiro-slice-z1.25-shifted-projection.svg"));
    // Its declared output is a column of poses.parquet, null on other methods' rows.
    use polars_io::prelude::SerReader;
    let df = polars_io::prelude::ParquetReader::new(
        std::fs::File::open(results.join("poses.parquet")).unwrap(),
    )
    .finish()
    .unwrap();
    let shift = df.column("shift_norm").unwrap().f64().unwrap();
    let method = df.column("method").unwrap().str().unwrap();
    for r in 0..df.height() {
        let ours = method.get(r).unwrap().starts_with("shifted-projection");
        assert_eq!(shift.get(r).is_some(), ours, "row {r}");
    }
}

/// The `fn` items of the `impl TRAIT for TYPE` block in `source`.
fn implemented(source: &str, header: &str) -> Vec<String> {
    let start = source
        .find(header)
        .unwrap_or_else(|| panic!("no `{header}`"));
    let block = &source[start..];
    let end = block.find("\n}\n").expect("the block ends");
    block[..end]
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("fn "))
        .map(|l| l.split(['(', '<']).next().unwrap_or(l).to_string())
        .collect()
}

#[test]
fn contributing_names_everything_a_new_family_takes() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let guide = std::fs::read_to_string(repo.join("CONTRIBUTING.md")).unwrap();
    let this = std::fs::read_to_string(file!())
        .or_else(|_| std::fs::read_to_string(repo.join("crates/report/tests/open_model.rs")))
        .unwrap();
    let mut items = implemented(&this, "impl MethodFamily for ShiftedFamily");
    items.extend(implemented(&this, "impl TensionDistribution for Shifted"));
    assert!(items.len() >= 9, "{items:?}");
    // What building a variant calls, and where the family is declared and registered.
    items.extend(
        [
            "resolve_params(&SPEC, params)",
            "MethodMeta::new(&SPEC, values.into_values())",
            "FamilySpec",
            "crates/tda/src/methods/mod.rs",
            "crates/tda/src/registry.rs",
        ]
        .map(String::from),
    );
    let missing: Vec<&String> = items
        .iter()
        .filter(|item| !guide.contains(&format!("`{item}")))
        .collect();
    assert!(
        missing.is_empty(),
        "CONTRIBUTING.md does not name {missing:?}, which a new family takes"
    );
    // The typed accessors it reads parameters through.
    for accessor in ["values.number(", "values.word(", "values.numbers("] {
        assert!(guide.contains(accessor), "CONTRIBUTING.md: no `{accessor}`");
    }
}
