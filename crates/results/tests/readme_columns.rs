//! The README's column lists are the contract's: every fixed column of `poses.parquet` and
//! `summary.parquet`, in file order. A column added to (or moved in) the contract without the
//! README fails here.

use cablebench_results::{poses, summary};
use std::path::Path;

/// The README bullet describing `file`: from "- `file`:" to the next bullet.
fn bullet(readme: &str, file: &str) -> String {
    let start = readme
        .find(&format!("- `{file}`:"))
        .unwrap_or_else(|| panic!("the README has no bullet for {file}"));
    let rest = &readme[start + 2..];
    let end = rest.find("\n- ").unwrap_or(rest.len());
    rest[..end].to_string()
}

/// The names in backticks of `text` (a backticked list `a, b, c` gives each), first mentions
/// only, in order.
fn names(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for (k, quoted) in text.split('`').enumerate() {
        if k % 2 == 0 {
            continue;
        }
        for name in quoted
            .split(',')
            .map(|n| n.split_whitespace().collect::<String>())
        {
            if !name.is_empty() && !out.contains(&name) {
                out.push(name);
            }
        }
    }
    out
}

fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap()
}

#[test]
fn the_readme_lists_the_summary_columns_of_the_contract_in_file_order() {
    let fixed: Vec<&str> = summary::IDENTITY_COLUMNS
        .iter()
        .chain(&summary::COUNT_COLUMNS)
        .chain(&summary::TAIL_COLUMNS)
        .map(|c| c.name)
        .collect();
    let listed: Vec<String> = names(&bullet(&readme(), "summary.parquet"))
        .into_iter()
        .filter(|n| fixed.contains(&n.as_str()))
        .collect();
    assert_eq!(listed, fixed);
}

#[test]
fn the_readme_lists_the_poses_columns_of_the_contract_in_file_order() {
    let fixed: Vec<&str> = poses::POSE_COLUMNS
        .iter()
        .chain(&poses::ANSWER_COLUMNS)
        .chain([&poses::TIME_COLUMN])
        .map(|c| c.name)
        .collect();
    let listed: Vec<String> = names(&bullet(&readme(), "poses.parquet"))
        .into_iter()
        .filter(|n| fixed.contains(&n.as_str()))
        .collect();
    assert_eq!(listed, fixed);
}
