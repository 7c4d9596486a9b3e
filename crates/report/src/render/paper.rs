//! The comparison with the publication's values, where the experiment declares them.

use super::document::Doc;
use super::format::{fmt, fmt_diff};
use super::sweep::published_of;
use crate::data::Results;
use std::fmt::Write as _;

pub(super) fn discrepancy(results: &Results, set: &str, doc: &mut Doc) {
    let m = &results.manifest;
    let Some(published) = &m.published else {
        return;
    };
    doc.heading(2, "Reproduced and not reproduced");
    let ws = m
        .workspace_method()
        .and_then(|w| {
            results
                .summary
                .iter()
                .find(|r| r.method == w.id && r.pose_set == set)
        })
        .map_or(f64::NAN, |r| r.admissible_percent);
    let mut text = format!("Published values: {}. ", published.source);
    if let Some(paper) = published.static_workspace {
        let _ = write!(
            text,
            "The static workspace is {} % here against {} % published ({} percentage points). ",
            fmt(ws),
            fmt(paper),
            fmt_diff(ws - paper)
        );
    }
    let (mut within, mut total, mut mu_within, mut mu_total) = (0, 0, 0, 0);
    let mut worst: Vec<(f64, String)> = Vec::new();
    for r in results.summary.iter().filter(|r| r.pose_set == set) {
        let (pct, mu) = published_of(m, &r.method);
        if let Some(p) = pct {
            total += 1;
            let d = r.admissible_percent - p;
            within += (d.abs() <= 1.0) as usize;
            worst.push((
                d.abs(),
                format!("`{}` {} vs {}", r.method, fmt(r.admissible_percent), fmt(p)),
            ));
        }
        if let Some(p) = mu {
            mu_total += 1;
            mu_within += r.mean_mu.is_some_and(|mu| (mu - p).abs() <= 0.5) as usize;
        }
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    let _ = write!(
        text,
        "{within} of {total} published percentages are reproduced within 1 percentage point, and {mu_within} of {mu_total} published μ within 0.5. Largest percentage gaps: {}.",
        worst.iter().take(3).map(|w| w.1.clone()).collect::<Vec<_>>().join("; ")
    );
    doc.para(text);
}
