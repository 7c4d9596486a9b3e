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
use cablebench_results::{CablePropertiesRecord, Manifest};

const K_T: &str = "stiffness_translation";
const K_R: &str = "stiffness_rotation";
const SAG: &str = "max_sag";
const SLACK: &str = "slack_cables";
const FORCE_ERROR: &str = "sag_force_error";
const WITHIN: &str = "sag_within_bound";
const STIFF: &str = "stiffness_within_bound";
const COMMON_T: &str = "common_stiffness_translation";
const COMMON_R: &str = "common_stiffness_rotation";
const ON_COMMON: &str = "on_common_poses";

/// A statistic (0 min, 1 median, 2 max) of output `name` on row `r`, NaN without values.
fn stat(r: &SummaryRow, name: &str, k: usize) -> f64 {
    r.outputs.get(name).map_or(f64::NAN, |v| v[k])
}

/// The share (%) of a method's admissible poses within the sag bound, NaN without one.
fn within_percent(r: &SummaryRow) -> f64 {
    100.0 * mean(r, WITHIN)
}

/// The share (%) of the box in a method's stiffness workspace (admissible and at least as
/// stiff as the bound), NaN without a bound.
fn stiffness_workspace_percent(r: &SummaryRow) -> f64 {
    r.admissible_percent * mean(r, STIFF)
}

/// The number of poses where every method is admissible (the same from every method's row;
/// `None` in results without the common-pose columns).
fn common_poses(methods: &[&SummaryRow]) -> Option<u64> {
    let r = methods.first()?;
    let share = r.output_means.get(ON_COMMON)?;
    Some((share * r.admissible_poses as f64).round() as u64)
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
        .filter(|r| m.is_distribution(&r.method) && r.outputs.contains_key(K_T))
        .collect();
    if methods.is_empty() {
        return Ok(());
    }
    // Stiffest first: the median of the softest translation over the poses every method
    // admits (over its own admissible poses in results without the common columns).
    let common = common_poses(&methods).filter(|&c| c > 0);
    let key = stiffness_key(common.is_some());
    methods.sort_by(|a, b| key(b).total_cmp(&key(a)));
    doc.heading(
        3,
        "Cables as they are: stiffness and sag at each method's tensions",
    );
    doc.para(cable_data_sentence(props));
    doc.para("At every admissible pose of each method, its tensions give the platform's stiffness K(f) = Σ (EA_i/l_i) w_i w_iᵀ − Σ f_i ∂w_i/∂x (elastic plus geometric part; Behzadipour & Khajepour 2006), reported as the smallest eigenvalue of the symmetric part of its translational block (K_t, force per length: the softest direction's stiffness) and of its rotational block (K_r, force·length per radian), and each cable's elastic catenary at its tension (Irvine 1981): the largest sag over the cables and the norm of the force by which the catenaries' end forces differ from the straight-cable model. A cable is slack where its tension is zero or too low to hold the cable up from the platform: such a pose has no sag value. Each method's figures are over its own admissible poses, so a method that covers less of the box is measured on fewer poses; the columns marked \"common\" are over the poses where every method is admissible, the same poses for all, and compare methods pose for pose. Sags are in the robot's length unit. Rows are sorted by mean K_t on the common poses (an exact sum; the medians of large pose sets are sketched to 0.1 %), stiffest first.");
    if let Some(c) = common {
        let poses = methods[0].poses;
        doc.para(format!(
            "Common poses: {c} of the {poses} poses ({} %) are admissible for every one of the {} methods.",
            fmt(100.0 * c as f64 / poses as f64),
            methods.len()
        ));
    }
    let bound = props.sag_bound;
    let stiffness_bound = stiffness_bound_text(props);
    let columns = Columns {
        common: common.is_some(),
        sag_bound: bound.is_some(),
        stiffness_bound: stiffness_bound.is_some(),
    };
    let table = methods.iter().map(|r| table_row(r, columns)).collect();
    doc.table(
        table_header(columns, bound, stiffness_bound.as_deref()),
        table,
    );
    doc.para(findings(&methods, bound, columns));
    if let Some(text) = &stiffness_bound {
        doc.para(stiffness_workspace_findings(&methods, text));
    }
    let stiffness_bound = stiffness_bound.as_deref();
    figures(
        m,
        (robot, set),
        &methods,
        columns,
        bound,
        stiffness_bound,
        doc,
    )
}

/// The table's header for its `columns`.
fn table_header(
    columns: Columns,
    bound: Option<f64>,
    stiffness_bound: Option<&str>,
) -> Vec<String> {
    let header = vec![
        "method",
        "id",
        "admissible %",
        "min K_t",
        "median K_t",
        "median K_r",
        "mean K_t, common",
        "mean K_r, common",
        "median sag",
        "max sag",
        "most slack cables",
        "max force error",
    ];
    let mut header: Vec<String> = header.into_iter().map(String::from).collect();
    if !columns.common {
        header.retain(|h| !h.ends_with("common"));
    }
    if let Some(b) = bound {
        header.push(format!("within {} sag %", length(b)));
    }
    if let Some(text) = stiffness_bound {
        header.push(format!("stiffness workspace ({text}) % of box"));
    }
    header
}

/// Which optional columns the table has.
#[derive(Debug, Clone, Copy)]
struct Columns {
    /// Stiffness on the common poses.
    common: bool,
    /// The share within the sag bound.
    sag_bound: bool,
    /// The stiffness workspace.
    stiffness_bound: bool,
}

/// The stiffness bound as "K_t ≥ a, K_r ≥ b", when the robot has one.
fn stiffness_bound_text(p: &CablePropertiesRecord) -> Option<String> {
    let parts: Vec<String> = [
        ("K_t", p.stiffness_bound_translation),
        ("K_r", p.stiffness_bound_rotation),
    ]
    .into_iter()
    .filter_map(|(name, b)| b.map(|b| format!("{name} ≥ {}", sig(b))))
    .collect();
    (!parts.is_empty()).then(|| parts.join(", "))
}

/// The stiffness workspace's largest and smallest share of the box, ties as ties.
pub(super) fn stiffness_workspace_findings(methods: &[&SummaryRow], bound: &str) -> String {
    let (hi, most) = best(methods, stiffness_workspace_percent, true);
    let (lo, least) = best(methods, stiffness_workspace_percent, false);
    if fmt(hi) == fmt(lo) {
        return format!(
            "Every method's stiffness workspace ({bound} at its tensions) is {} % of the box.",
            fmt(hi)
        );
    }
    format!(
        "The stiffness workspace ({bound} at the method's tensions): {} % of the box for {}, down to {} % for {}.",
        fmt(hi),
        names(&most),
        fmt(lo),
        names(&least)
    )
}

/// A length in m or mm.
fn length(v: f64) -> String {
    if v < 0.1 {
        format!("{} mm", significant(v * 1e3, 3))
    } else {
        format!("{} m", significant(v, 3))
    }
}

fn table_row(r: &SummaryRow, columns: Columns) -> Vec<String> {
    let mut row = vec![
        r.label.clone(),
        format!("`{}`", r.method),
        fmt(r.admissible_percent),
        sig(stat(r, K_T, 0)),
        sig(stat(r, K_T, 1)),
        sig(stat(r, K_R, 1)),
    ];
    if columns.common {
        row.push(sig(mean(r, COMMON_T)));
        row.push(sig(mean(r, COMMON_R)));
    }
    row.extend([
        sig(stat(r, SAG, 1)),
        sig(stat(r, SAG, 2)),
        format!("{:.0}", stat(r, SLACK, 2)),
        sig(stat(r, FORCE_ERROR, 2)),
    ]);
    if columns.sag_bound {
        row.push(fmt(within_percent(r)));
    }
    if columns.stiffness_bound {
        row.push(fmt(stiffness_workspace_percent(r)));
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

/// The value methods are ranked by for stiffness: the exact mean K_t on the common poses, or
/// without them the median over each method's own admissible poses.
fn stiffness_key(common: bool) -> fn(&SummaryRow) -> f64 {
    if common {
        common_stiffness
    } else {
        own_stiffness
    }
}

/// The mean of output `name` on row `r`, NaN without one.
fn mean(r: &SummaryRow, name: &str) -> f64 {
    r.output_means.get(name).copied().unwrap_or(f64::NAN)
}

/// Which methods keep the platform stiffest and softest, and whether the difference matters:
/// below 0.1 % (the table's four digits) the stiffness cannot tell the methods apart.
pub(super) fn stiffness_sentence(methods: &[&SummaryRow], common: bool) -> String {
    let key = stiffness_key(common);
    let (what, over) = if common {
        ("mean K_t", "on the common poses")
    } else {
        ("median K_t", "over its own admissible poses")
    };
    let (stiff, stiffest) = best(methods, key, true);
    let (soft, softest) = best(methods, key, false);
    let spread = (stiff - soft) / stiff;
    if spread < 1e-3 {
        let exact = |v: f64| significant(v, 7);
        return format!(
            "The methods' {what} {over} spans only {} to {} ({} % apart): the elastic part EA/l dominates K at these tensions, so stiffness is no reason to prefer one method over another on this robot.",
            exact(soft),
            exact(stiff),
            significant(100.0 * spread, 2)
        );
    }
    // Within 5 %: a real but small difference, as the geometric part is small against EA/l.
    let reading = if spread < 0.05 {
        "only a little: the elastic part EA/l dominates K at these tensions, so the choice of method barely changes the stiffness"
    } else {
        "the tensions' geometric part of K separates the methods"
    };
    format!(
        "{} {} the platform stiffest ({what} {over} {}); {} {} it softest ({}), {} % less, {reading}.",
        capitalized(&names(&stiffest)),
        if stiffest.len() == 1 { "keeps" } else { "keep" },
        sig(stiff),
        names(&softest),
        if softest.len() == 1 {
            "leaves"
        } else {
            "leave"
        },
        sig(soft),
        significant(100.0 * spread, 2),
    )
}

/// The section's conclusions: stiffest and softest, most and least sag, slack cables, the
/// share within the bound.
fn findings(methods: &[&SummaryRow], bound: Option<f64>, columns: Columns) -> String {
    let mut text = Vec::new();
    text.push(stiffness_sentence(methods, columns.common));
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

/// One scatter chart of the section: the admissible share (x) against a value per method (y).
struct Scatter {
    /// The figure's file stem.
    id: String,
    title: String,
    y_axis: String,
    y_range: Option<(f64, f64)>,
    value: fn(&SummaryRow) -> f64,
    /// What the chart shows, after its title.
    reading: &'static str,
}

/// The mean translational stiffness on the common poses.
fn common_stiffness(r: &SummaryRow) -> f64 {
    mean(r, COMMON_T)
}

/// The median translational stiffness over the method's own admissible poses.
fn own_stiffness(r: &SummaryRow) -> f64 {
    stat(r, K_T, 1)
}

/// Admissible share against median stiffness, against the stiffness workspace, and against
/// the share within the sag bound.
fn figures(
    m: &Manifest,
    (robot, set): (&str, &str),
    methods: &[&SummaryRow],
    columns: Columns,
    bound: Option<f64>,
    stiffness_bound: Option<&str>,
    doc: &mut Doc,
) -> Result<(), ReportError> {
    let charts = scatters((robot, set), columns, bound, stiffness_bound);
    let families: Vec<String> = m
        .families
        .iter()
        .filter(|f| methods.iter().any(|r| r.family == f.name))
        .map(|f| f.title.clone())
        .collect();
    let group = |r: &SummaryRow| {
        let title = m.family(&r.family).map(|f| &f.title);
        families.iter().position(|t| Some(t) == title).unwrap_or(0)
    };
    for chart in charts {
        let points: Vec<Point> = methods
            .iter()
            .map(|r| {
                let y = (chart.value)(r);
                (r.method.clone(), r.admissible_percent, y, group(r))
            })
            .collect();
        let mut stacked = Vec::new();
        let svg = render_svg!((1000, 620), |root| {
            charts::labelled_scatter(
                &root,
                &chart.title,
                &points,
                &families,
                ("admissible poses (% of box)", &chart.y_axis),
                false,
                chart.y_range,
                &mut stacked,
            )
        });
        let caption = format!(
            "{}: {}{}",
            chart.title,
            chart.reading,
            charts::stacked_sentence(&stacked)
        );
        doc.figure(&chart.id, svg, caption)?;
    }
    Ok(())
}

/// The section's charts: stiffness always, the stiffness workspace and the sag bound when the
/// robot has them.
fn scatters(
    (robot, set): (&str, &str),
    columns: Columns,
    bound: Option<f64>,
    stiffness_bound: Option<&str>,
) -> Vec<Scatter> {
    let mut charts = vec![Scatter {
        id: format!("cables-stiffness-{robot}"),
        title: format!("Admissible share against stiffness ({robot}, {set})"),
        y_axis: if columns.common {
            "mean K_t on the common poses (force/length; up is stiffer)".into()
        } else {
            "median K_t (force/length; up is stiffer)".into()
        },
        y_range: None,
        value: stiffness_key(columns.common),
        reading: "one point per method; right is more workspace, up is a stiffer platform in its softest direction.",
    }];
    if let Some(text) = stiffness_bound {
        charts.push(Scatter {
            id: format!("cables-stiffness-workspace-{robot}"),
            title: format!("Admissible share against the stiffness workspace ({robot}, {set})"),
            y_axis: format!("stiffness workspace, {text} (% of box)"),
            y_range: Some((0.0, 100.0)),
            value: stiffness_workspace_percent,
            reading: "one point per method; up keeps more of the box both admissible and as stiff as the bound (no point can be above its admissible share).",
        });
    }
    if let Some(b) = bound {
        charts.push(Scatter {
            id: format!("cables-sag-{robot}"),
            title: format!(
                "Admissible share against poses within {} of sag ({robot}, {set})",
                length(b)
            ),
            y_axis: "admissible poses within the sag bound (%)".into(),
            y_range: Some((0.0, 100.0)),
            value: within_percent,
            reading:
                "one point per method; up keeps more of its admissible poses within the bound.",
        });
    }
    charts
}
