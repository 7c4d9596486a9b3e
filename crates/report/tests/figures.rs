//! Every figure kind of a report, checked by machine on the files a reader opens: the SVG's
//! text carries no Markdown quoting and no underscore notation (it is typeset as subscripts),
//! each PNG has its SVG's size (it is rasterized from it), percentage axes run over [0, 100]
//! exactly, the timing axis is labelled in decades, and workspace slices, and the value maps of a
//! workspace analysis' output (with a colour bar and the zero contour), are drawn to scale for a
//! wide, a square-ish and a tall box.

use cablebench_runner::{run, RunOptions, DEFAULT_BATCH_POSES};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A `<text>` element: its opening tag and its content with `<tspan>` markup removed.
struct Text {
    tag: String,
    raw: String,
    content: String,
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(tag[start..start + len].to_string())
}

fn texts(svg: &str) -> Vec<Text> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(open) = rest.find("<text") {
        let tag_end = open + rest[open..].find('>').unwrap() + 1;
        let close = tag_end + rest[tag_end..].find("</text>").unwrap();
        let raw = rest[tag_end..close].to_string();
        let mut content = String::new();
        let mut in_tag = false;
        for c in raw.chars() {
            match c {
                '<' => in_tag = true,
                '>' => in_tag = false,
                c if !in_tag => content.push(c),
                _ => {}
            }
        }
        out.push(Text {
            tag: rest[open..tag_end].to_string(),
            raw,
            content: content.trim().to_string(),
        });
        rest = &rest[close..];
    }
    out
}

/// `(x, y, width, height, fill)` of every `<rect>`.
fn rects(svg: &str) -> Vec<(f64, f64, f64, f64, String)> {
    svg.split("<rect")
        .skip(1)
        .map(|r| {
            let tag = &r[..r.find('>').unwrap()];
            let n = |k: &str| attr(tag, k).unwrap().parse::<f64>().unwrap();
            (
                n("x"),
                n("y"),
                n("width"),
                n("height"),
                attr(tag, "fill").unwrap_or_default(),
            )
        })
        .collect()
}

/// Bounding boxes `(x0, y0, x1, y1)` of groups of rectangles that touch (within 1.5 px).
fn clusters(boxes: &[(f64, f64, f64, f64)]) -> Vec<(f64, f64, f64, f64)> {
    let mut groups: Vec<(f64, f64, f64, f64)> = boxes.to_vec();
    loop {
        let mut merged = false;
        let mut out: Vec<(f64, f64, f64, f64)> = Vec::new();
        for b in groups {
            if let Some(g) = out.iter_mut().find(|g| {
                b.0 <= g.2 + 1.5 && g.0 <= b.2 + 1.5 && b.1 <= g.3 + 1.5 && g.1 <= b.3 + 1.5
            }) {
                *g = (g.0.min(b.0), g.1.min(b.1), g.2.max(b.2), g.3.max(b.3));
                merged = true;
            } else {
                out.push(b);
            }
        }
        groups = out;
        if !merged {
            return groups;
        }
    }
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The fixture experiment plus slices of three shapes, run and reported in `dir`.
fn report(dir: &Path) -> (PathBuf, BTreeMap<String, f64>) {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot = repo.join("experiments/robots/cogiro-scaled.yaml");
    let yaml = format!(
        "version: 1
name: figure-kinds
robots:
  - id: cogiro
    file: {robot}
pose_sets:
  - {{name: grid, kind: box, x: {{min: -4.6, max: 4.6}}, y: {{min: -1.8, max: 1.8}}, z: {{min: 0.25, max: 2.25}}, step: 0.4}}
  - {{name: wide, kind: slice, x: {{min: -4.6, max: 4.6}}, y: {{min: -1.8, max: 1.8}}, z: 1.25, step: 0.2}}
  - {{name: squarish, kind: slice, x: {{min: -2.0, max: 2.0}}, y: {{min: -1.5, max: 1.5}}, z: 1.25, step: 0.25}}
  - {{name: tall, kind: slice, x: {{min: -0.5, max: 0.5}}, y: {{min: -1.8, max: 1.8}}, z: 1.25, step: 0.1}}
methods:
  - {{family: pnorm, p: [2, inf], constraint: [none, lower], reference: [zero, mid]}}
  - {{family: closed-form, variant: [cf, puncture]}}
  - {{family: capacity-margin}}
  - {{family: optimally-safe, alpha: 1}}
wrench_set: {{kind: box, half_widths: [5, 5, 5, 1, 1, 1]}}
published:
  source: made-up values for the test
  pose_set: grid
  static_workspace: 70.0
  methods:
    pnorm-p2-none-zero: {{percent: 60.0, mu: 90.0}}
",
        robot = robot.display()
    );
    let file = dir.join("figure-kinds.yaml");
    std::fs::write(&file, yaml).unwrap();
    let plan = cablebench_experiment::load(&file).unwrap();
    let results = dir.join("results");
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
    let out = dir.join("report");
    cablebench_report::generate(&results, &out).unwrap();
    // Each slice's box (cell centres ± half a step), width over height.
    let aspects = BTreeMap::from([
        ("wide".to_string(), (9.2 + 0.2) / (3.6 + 0.2)),
        ("squarish".to_string(), (4.0 + 0.25) / (3.0 + 0.25)),
        ("tall".to_string(), (1.0 + 0.1) / (3.6 + 0.1)),
    ]);
    (out, aspects)
}

#[test]
fn every_figure_is_typeset_rasterized_from_its_svg_and_to_scale() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, aspects) = report(tmp.path());
    let mut kinds = BTreeMap::<String, usize>::new();
    let mut maps = 0;
    for entry in std::fs::read_dir(&out).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("svg") {
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let kind = name.split('-').next().unwrap().to_string();
        *kinds.entry(kind.clone()).or_default() += 1;
        let svg = std::fs::read_to_string(&path).unwrap();
        let texts = texts(&svg);

        // Text: no Markdown quoting, no underscore notation left untypeset.
        for t in &texts {
            assert!(
                !t.content.contains('`'),
                "{name}: backtick in {:?}",
                t.content
            );
            for raw in ["W_S", "f_min", "f_max", "f_mid", "‖_∞"] {
                assert!(!t.raw.contains(raw), "{name}: {raw} in {:?}", t.raw);
            }
        }

        // The PNG is the SVG's picture: same size in pixels.
        let root = &svg[..svg.find('>').unwrap()];
        let size = |k: &str| attr(root, k).unwrap().parse::<u32>().unwrap();
        assert_eq!(
            png_size(&path.with_extension("png")),
            (size("width"), size("height")),
            "{name}"
        );

        // Tick labels drawn right-aligned (the y axis) and centred (the x axis).
        let numbers = |anchor: &str| -> Vec<f64> {
            texts
                .iter()
                .filter(|t| attr(&t.tag, "text-anchor").as_deref() == Some(anchor))
                .filter(|t| attr(&t.tag, "transform").is_none())
                .filter_map(|t| t.content.parse::<f64>().ok())
                .collect()
        };
        match kind.as_str() {
            "sweep" => {
                // Percentages live in [0, 100]: the y axis starts at 0 and ends at 100.
                let y = numbers("end");
                assert!(!y.is_empty(), "{name}: no y ticks");
                assert!(y.iter().all(|v| (0.0..=100.0).contains(v)), "{name}: {y:?}");
                assert_eq!(y.iter().cloned().fold(f64::NAN, f64::min), 0.0, "{name}");
                assert_eq!(y.iter().cloned().fold(f64::NAN, f64::max), 100.0, "{name}");
            }
            "compare" if name.starts_with("compare-time") => {
                // Admissible share on y: [0, 100] exactly; time per solve in decades on x.
                let y = numbers("end");
                assert!(y.iter().all(|v| (0.0..=100.0).contains(v)), "{name}: {y:?}");
                assert_eq!(y.iter().cloned().fold(f64::NAN, f64::min), 0.0, "{name}");
                assert_eq!(y.iter().cloned().fold(f64::NAN, f64::max), 100.0, "{name}");
                decades(&name, &texts);
            }
            "compare" => {
                // μ's axis carries its unit.
                assert!(
                    texts.iter().any(|t| t.content.ends_with("(force unit)")),
                    "{name}: μ's axis has no unit"
                );
            }
            "timing" => decades(&name, &texts),
            "slice" => {
                let set = aspects
                    .keys()
                    .find(|k| name.contains(&format!("-{k}-")))
                    .unwrap_or_else(|| panic!("{name}: unknown slice"));
                let classes = ["#F4D342", "#8EC9F0", "#1F3B73"];
                // The legend's swatches, in the bottom strip, are not cells.
                let legend_top = size("height") as f64 - 36.0;
                let map = name.contains("capacity_margin");
                // A value map: every cell is coloured (not white), the colour bar is the
                // right-hand strip, 110 px wide.
                let bar_left = size("width") as f64 - 110.0;
                let cells: Vec<_> = rects(&svg)
                    .into_iter()
                    .filter(|r| {
                        if map {
                            r.4 != "#FFFFFF" && r.0 + r.2 <= bar_left && r.1 >= 40.0
                        } else {
                            classes.contains(&r.4.as_str()) && r.1 < legend_top
                        }
                    })
                    .map(|r| (r.0, r.1, r.0 + r.2, r.1 + r.3))
                    .collect();
                if map {
                    maps += 1;
                    // A diverging scale: the colour bar is labelled at zero, and the zero
                    // contour (the workspace's boundary) is drawn.
                    assert!(texts.iter().any(|t| t.content == "0"), "{name}: no 0 tick");
                    // The bar names its unit in words ("in wrench" once).
                    assert!(
                        texts.iter().any(|t| t.content == "in wrench units"),
                        "{name}: no unit on the colour bar"
                    );
                    assert!(
                        svg.contains("stroke=\"#000000\" stroke-width=\"2\""),
                        "{name}: no zero contour"
                    );
                }
                let panels = clusters(&cells);
                assert!(!panels.is_empty(), "{name}: no panels");
                for p in panels {
                    let (w, h) = (p.2 - p.0, p.3 - p.1);
                    // Each corner is rounded to a whole pixel: ±1 px on each side.
                    let want_w = h * aspects[set];
                    assert!(
                        (w - want_w).abs() <= 2.0 + 2.0 * aspects[set],
                        "{name}: panel {w}×{h} px, expected width {want_w:.1} for the box's aspect {:.3}",
                        aspects[set]
                    );
                    assert!(
                        w >= 60.0 && h >= 60.0,
                        "{name}: panel {w}×{h} px is too small"
                    );
                }
            }
            _ => {}
        }
    }
    // The capacity margin drawn as a map on each of the three slices.
    assert_eq!(maps, 3, "capacity-margin maps");
    for kind in ["sweep", "compare", "timing", "slice"] {
        assert!(kinds.contains_key(kind), "no {kind} figure in {kinds:?}");
    }
    // A sweep with one value (optimally safe at α = 1 only) is a sentence, not a one-bar chart.
    assert!(!out.join("sweep-optimally-safe-cogiro.svg").exists());
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("This run has one value of alpha (alpha = 1)"),
        "no sentence for the one-value sweep"
    );
}

/// The x axis of a log-scale time chart is labelled in whole decades with units.
fn decades(name: &str, texts: &[Text]) {
    let labels: Vec<&str> = texts
        .iter()
        .map(|t| t.content.as_str())
        .filter(|c| {
            c.ends_with(" ns") || c.ends_with(" µs") || c.ends_with(" ms") || c.ends_with(" s")
        })
        .collect();
    assert!(labels.len() >= 2, "{name}: decade labels {labels:?}");
    for l in labels {
        let value = l.split(' ').next().unwrap();
        assert!(
            ["1", "10", "100"].contains(&value),
            "{name}: tick {l:?} is not a decade"
        );
    }
}
