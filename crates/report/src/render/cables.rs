//! The cables-as-they-are section of a robot × pose set: per method, the platform's stiffness
//! and the cables' sag at the tensions it chose (the runner's cable outputs, on its admissible
//! poses), which methods keep the platform stiffest and which leave cables slack enough to
//! sag. Only for a robot with cable properties; every sentence is built from the summary.

use super::document::Doc;
use super::format::{capitalized, fmt};
use crate::charts::{self, render_svg, significant, Point};
use crate::data::Results;
use crate::ReportError;
use cablebench_results::summary::SummaryRow;
use cablebench_results::{CablePropertiesRecord, Manifest, Role};

const K_T: &str = "stiffness_translation";
const K_R: &str = "stiffness_rotation";
const SAG: &str = "max_sag";
const SLACK: &str = "slack_cables";
const FORCE_ERROR: &str = "sag_force_error";
const WITHIN: &str = "sag_within_bound";

/// A statistic (0 min, 1 median, 2 max) of output `name` on row `r`, NaN without values.
fn stat(r: &SummaryRow, name: &str, k: usize) -> f64 {
    r.outputs.get(name).map_or(f64::NAN, |v| v[k])
}

/// The share (%) of a method's admissible poses within the sag bound, NaN without one.
fn within_percent(r: &SummaryRow) -> f64 {
    r.output_means.get(WITHIN).map_or(f64::NAN, |m| 100.0 * m)
}

/// Four significant digits, a dash for none.
fn sig(v: f64) -> String {
    significant(v, 4)
}

/// The section, when the robot has cable properties and the run computed the cable outputs.
pub(super) fn cables(
    results: &Results,
    robot: &str,
    set: &str,
    rows: &[&SummaryRow],
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let m = &results.manifest;
    let Some(props) = m
        .robots
        .iter()
        .find(|r| r.id == robot)
        .and_then(|r| r.cable_properties.as_ref())
    else {
        return Ok(());
    };
    if m.cable_outputs.is_empty() {
        return Ok(());
    }
    let mut methods: Vec<&SummaryRow> = rows
        .iter()
        .copied()
        .filter(|r| {
            m.method(&r.method)
                .is_some_and(|x| x.role == Role::Distribution)
        })
        .filter(|r| r.outputs.contains_key(K_T))
        .collect();
    if methods.is_empty() {
        return Ok(());
    }
    // Stiffest first: the median over its admissible poses of the softest translation.
    methods.sort_by(|a, b| stat(b, K_T, 1).total_cmp(&stat(a, K_T, 1)));
    doc.heading(
        3,
        "Cables as they are: stiffness and sag at each method's tensions",
    );
    doc.para(cable_data_sentence(props));
    doc.para("At every admissible pose of each method, its tensions give the platform's stiffness K(f) = Σ (EA_i/l_i) w_i w_iᵀ − Σ f_i ∂w_i/∂x (elastic plus geometric part; Behzadipour & Khajepour 2006), reported as the smallest eigenvalue of the symmetric part of its translational block (K_t, force per length: the softest direction's stiffness) and of its rotational block (K_r, force·length per radian), and each cable's elastic catenary at its tension (Irvine 1981): the largest sag over the cables and the norm of the force by which the catenaries' end forces differ from the straight-cable model. A cable is slack where its tension is zero or too low to hold the cable up from the platform: such a pose has no sag value. Each method's figures are over its own admissible poses, so a method that covers less of the box is measured on fewer poses. Sags are in the robot's length unit. Rows are sorted by median K_t, stiffest first.");
    let bound = props.sag_bound;
    let table = methods
        .iter()
        .map(|r| table_row(r, bound.is_some()))
        .collect();
    let header = vec![
        "method",
        "id",
        "admissible %",
        "min K_t",
        "median K_t",
        "median K_r",
        "median sag",
        "max sag",
        "most slack cables",
        "max force error",
    ];
    let mut header: Vec<String> = header.into_iter().map(String::from).collect();
    if let Some(b) = bound {
        header.push(format!("within {} sag %", length(b)));
    }
    doc.table(header, table);
    doc.para(findings(&methods, bound));
    figures(m, robot, set, &methods, bound, doc)
}

/// A length in m or mm.
fn length(v: f64) -> String {
    if v < 0.1 {
        format!("{} mm", significant(v * 1e3, 3))
    } else {
        format!("{} m", significant(v, 3))
    }
}

fn table_row(r: &SummaryRow, bound: bool) -> Vec<String> {
    let mut row = vec![
        r.label.clone(),
        format!("`{}`", r.method),
        fmt(r.admissible_percent),
        sig(stat(r, K_T, 0)),
        sig(stat(r, K_T, 1)),
        sig(stat(r, K_R, 1)),
        sig(stat(r, SAG, 1)),
        sig(stat(r, SAG, 2)),
        format!("{:.0}", stat(r, SLACK, 2)),
        sig(stat(r, FORCE_ERROR, 2)),
    ];
    if bound {
        row.push(fmt(within_percent(r)));
    }
    row
}

/// What the cables are, as the manifest records them.
fn cable_data_sentence(p: &CablePropertiesRecord) -> String {
    let one = |v: &[f64]| {
        if v.iter().all(|x| *x == v[0]) {
            sig(v[0])
        } else {
            format!(
                "{} to {}",
                sig(v.iter().copied().fold(f64::INFINITY, f64::min)),
                sig(v.iter().copied().fold(f64::NEG_INFINITY, f64::max))
            )
        }
    };
    let mut text = format!(
        "Cables: {} mass per length (the robot's mass unit per length) and axial stiffness EA {} (force)",
        one(&p.density),
        one(&p.axial_stiffness)
    );
    if let Some(d) = &p.diameter {
        text.push_str(&format!(", diameter {}", one(d)));
    }
    match (p.floor_max_sag, p.floor_min_frequency) {
        (None, None) => text.push_str("; the lower tension limits are the robot's own."),
        (sag, frequency) => {
            let mut bounds = Vec::new();
            if let Some(s) = sag {
                bounds.push(format!("sags at most {}", length(s)));
            }
            if let Some(f) = frequency {
                bounds.push(format!("vibrates at {} Hz or more", sig(f)));
            }
            text.push_str(&format!("; at each pose each cable's lower limit is raised to the lowest tension at which it {}, for the static workspace and every method.", bounds.join(" and ")));
        }
    }
    text
}

/// Methods whose value `key` equals the best one (a tie is every method at that value).
fn best<'a>(
    methods: &[&'a SummaryRow],
    key: impl Fn(&SummaryRow) -> f64,
    highest: bool,
) -> (f64, Vec<&'a SummaryRow>) {
    let values = methods.iter().map(|r| key(r)).filter(|v| v.is_finite());
    let target = if highest {
        values.fold(f64::NEG_INFINITY, f64::max)
    } else {
        values.fold(f64::INFINITY, f64::min)
    };
    let members = methods
        .iter()
        .copied()
        .filter(|r| sig(key(r)) == sig(target))
        .collect();
    (target, members)
}

/// `A (`a`)`, `A (`a`) and B (`b`)`, or `A (`a`) and k others` for long ties.
fn names(rows: &[&SummaryRow]) -> String {
    let name = |r: &SummaryRow| format!("{} (`{}`)", r.label, r.method);
    match rows {
        [] => "no method".into(),
        [one] => name(one),
        [a, b] => format!("{} and {}", name(a), name(b)),
        [a, b, c] => format!("{}, {} and {}", name(a), name(b), name(c)),
        [a, rest @ ..] => format!("{} and {} others (tied)", name(a), rest.len()),
    }
}

/// The section's conclusions: stiffest and softest, most and least sag, slack cables, the
/// share within the bound.
fn findings(methods: &[&SummaryRow], bound: Option<f64>) -> String {
    let mut text = Vec::new();
    let (stiff, stiffest) = best(methods, |r| stat(r, K_T, 1), true);
    let (soft, softest) = best(methods, |r| stat(r, K_T, 1), false);
    if sig(stiff) == sig(soft) {
        text.push(format!(
            "Every method keeps the same median translational stiffness, {}.",
            sig(stiff)
        ));
    } else {
        text.push(format!(
            "{} {} the platform stiffest (median K_t {}); {} {} it softest ({}).",
            capitalized(&names(&stiffest)),
            if stiffest.len() == 1 { "keeps" } else { "keep" },
            sig(stiff),
            names(&softest),
            if softest.len() == 1 {
                "leaves"
            } else {
                "leave"
            },
            sig(soft)
        ));
    }
    let slack: Vec<&SummaryRow> = methods
        .iter()
        .copied()
        .filter(|r| stat(r, SLACK, 2) > 0.0)
        .collect();
    if slack.is_empty() {
        text.push("No method leaves a cable slack at any of its admissible poses.".into());
    } else {
        text.push(format!(
            "{} of {} methods leave a cable slack (no taut catenary at its tension) at some admissible pose: {}.",
            slack.len(),
            methods.len(),
            names(&slack)
        ));
    }
    let (most, sagging) = best(methods, |r| stat(r, SAG, 2), true);
    if most.is_finite() {
        text.push(format!(
            "The largest sag of a taut cable, {}, comes with {}.",
            length(most),
            names(&sagging)
        ));
    }
    if let Some(b) = bound {
        let (hi, keep) = best(methods, within_percent, true);
        let (lo, lose) = best(methods, within_percent, false);
        if sig(hi) == sig(lo) {
            text.push(format!(
                "Every method keeps {} % of its admissible poses within {} of sag.",
                fmt(hi),
                length(b)
            ));
        } else {
            text.push(format!(
                "Within {} of sag: {} % of the admissible poses of {}, down to {} % for {}.",
                length(b),
                fmt(hi),
                names(&keep),
                fmt(lo),
                names(&lose)
            ));
        }
    }
    text.join(" ")
}

/// Admissible share against median stiffness, and against the share within the sag bound.
fn figures(
    m: &Manifest,
    robot: &str,
    set: &str,
    methods: &[&SummaryRow],
    bound: Option<f64>,
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let families: Vec<String> = m
        .families
        .iter()
        .filter(|f| methods.iter().any(|r| r.family == f.name))
        .map(|f| f.title.clone())
        .collect();
    let group = |r: &SummaryRow| {
        let title = m
            .families
            .iter()
            .find(|f| f.name == r.family)
            .map(|f| &f.title);
        families.iter().position(|t| Some(t) == title).unwrap_or(0)
    };
    let points = |y: &dyn Fn(&SummaryRow) -> f64| -> Vec<Point> {
        methods
            .iter()
            .map(|r| (r.method.clone(), r.admissible_percent, y(r), group(r)))
            .collect()
    };
    let stiffness = points(&|r| stat(r, K_T, 1));
    let title = format!("Admissible share against stiffness ({robot}, {set})");
    let svg = render_svg!((1000, 620), |root| {
        charts::labelled_scatter(
            &root,
            &title,
            &stiffness,
            &families,
            (
                "admissible poses (%)",
                "median K_t (force/length; up is stiffer)",
            ),
            false,
            None,
        )
    });
    doc.figure(
        &format!("cables-stiffness-{robot}"),
        svg,
        format!("{title}: one point per method; right is more workspace, up is a stiffer platform in its softest direction."),
    )?;
    let Some(b) = bound else { return Ok(()) };
    let within = points(&within_percent);
    let title = format!(
        "Admissible share against poses within {} of sag ({robot}, {set})",
        length(b)
    );
    let svg = render_svg!((1000, 620), |root| {
        charts::labelled_scatter(
            &root,
            &title,
            &within,
            &families,
            (
                "admissible poses (%)",
                "admissible poses within the sag bound (%)",
            ),
            false,
            Some((0.0, 100.0)),
        )
    });
    doc.figure(
        &format!("cables-sag-{robot}"),
        svg,
        format!("{title}: one point per method; up keeps more of its admissible poses within the bound."),
    )
}
