//! The import graph of every crate's modules has no loop: a module that imports another is
//! never imported back by it, directly or through others. Loops used to hide behind `lib.rs`
//! re-exports (`problem` ↔ the solvers, the report's `render` ↔ `trajectories`); this test
//! resolves those re-exports too. Test code (`#[cfg(test)]` and after) and comments are not
//! imports.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path (`a::b`, the crate root `""`) → its file.
fn modules(src: &Path) -> BTreeMap<String, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(src).unwrap().with_extension("");
            let mut parts: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if matches!(
                parts.last().map(String::as_str),
                Some("mod" | "lib" | "main")
            ) {
                parts.pop();
            }
            out.insert(parts.join("::"), path);
        }
    }
    out
}

/// The code of a file that counts: before its tests, without comments.
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The paths a file imports or names: each item of its `use crate::…`, `use super::…` and
/// `use self::…` statements (one level of braces expanded), and every inline `crate::…` path.
fn paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let split = |p: &str| -> Vec<String> {
        p.split("::")
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect()
    };
    for statement in code.split(';') {
        let Some(start) = statement.find("use ") else {
            continue;
        };
        let body: String = statement[start + 4..]
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect();
        if !["crate::", "super::", "self::"]
            .iter()
            .any(|p| body.starts_with(p))
        {
            continue;
        }
        match body.split_once("::{") {
            Some((base, items)) => {
                let (mut depth, mut item) = (0, String::new());
                for c in items.trim_end_matches('}').chars().chain([',']) {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            let head = item.split("::{").next().unwrap_or("").to_string();
                            out.push(split(&format!("{base}::{head}")));
                            item.clear();
                            continue;
                        }
                        _ => {}
                    }
                    item.push(c);
                }
            }
            None => out.push(split(&body)),
        }
    }
    let mut rest = code;
    while let Some(k) = rest.find("crate::") {
        let before = rest[..k].chars().last();
        let after = &rest[k..];
        let end = after
            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .unwrap_or(after.len());
        if !before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            out.push(split(&after[..end]));
        }
        rest = &after[end.max(1)..];
    }
    out
}

/// Names the crate root re-exports → the module they come from.
fn reexports(root: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for statement in root.split(';') {
        let Some(start) = statement.find("pub use ") else {
            continue;
        };
        let body: String = statement[start + 8..]
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect();
        let (base, items) = match body.split_once("::{") {
            Some((base, items)) => (base.to_string(), items.trim_end_matches('}').to_string()),
            None => match body.rsplit_once("::") {
                Some((base, item)) => (base.to_string(), item.to_string()),
                None => continue,
            },
        };
        for item in items.split(',').filter(|i| !i.is_empty()) {
            let name = item.rsplit("as").next().unwrap_or(item);
            out.insert(name.to_string(), base.clone());
        }
    }
    out
}

/// Module → the modules it imports (its own descendants left out: that is its structure).
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let modules = modules(src);
    let root = modules.get("").map(|p| code(p)).unwrap_or_default();
    let reexported = reexports(&root);
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (module, file) in &modules {
        if module.is_empty() {
            continue;
        }
        let own: Vec<String> = module.split("::").map(String::from).collect();
        for path in paths(&code(file)) {
            let (mut base, mut segments) = (Vec::new(), path.as_slice());
            if segments.first().is_some_and(|s| s == "crate") {
                segments = &segments[1..];
            } else {
                base = own.clone();
                while let Some(first) = segments.first() {
                    match first.as_str() {
                        "super" => {
                            base.pop();
                        }
                        "self" => {}
                        _ => break,
                    }
                    segments = &segments[1..];
                }
            }
            let full: Vec<String> = base.iter().chain(segments).cloned().collect();
            let mut target = (1..=full.len())
                .rev()
                .map(|k| full[..k].join("::"))
                .find(|m| modules.contains_key(m));
            if target.is_none() && base.is_empty() {
                target = full.first().and_then(|n| reexported.get(n)).cloned();
            }
            let Some(target) = target.filter(|t| !t.is_empty() && t != module) else {
                continue;
            };
            if target.starts_with(&format!("{module}::")) {
                continue;
            }
            edges.entry(module.clone()).or_default().insert(target);
        }
    }
    edges
}

/// One loop of `edges`, if any, as the modules along it.
fn a_loop(edges: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        v: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(k) = stack.iter().position(|s| s == v) {
            let mut cycle = stack[k..].to_vec();
            cycle.push(v.to_string());
            return Some(cycle);
        }
        if done.contains(v) {
            return None;
        }
        stack.push(v.to_string());
        for w in edges.get(v).into_iter().flatten() {
            if let Some(c) = visit(w, edges, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(v.to_string());
        None
    }
    let mut done = BTreeSet::new();
    edges
        .keys()
        .find_map(|v| visit(v, edges, &mut Vec::new(), &mut done))
}

#[test]
fn no_crate_has_an_import_loop() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut checked = 0;
    for entry in std::fs::read_dir(&crates).unwrap() {
        let src = entry.unwrap().path().join("src");
        if !src.is_dir() {
            continue;
        }
        let edges = graph(&src);
        assert!(
            a_loop(&edges).is_none(),
            "{}: import loop {:?}",
            src.display(),
            a_loop(&edges)
        );
        checked += 1;
    }
    assert!(checked >= 7, "only {checked} crates found");
}

/// The checker finds a loop where there is one: two modules importing each other, one
/// through a re-export of the crate root.
#[test]
fn a_loop_through_a_reexport_is_found() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path();
    std::fs::write(src.join("lib.rs"), "mod a;\nmod b;\npub use a::Alpha;\n").unwrap();
    std::fs::write(src.join("a.rs"), "use crate::b::beta;\npub struct Alpha;\n").unwrap();
    std::fs::write(
        src.join("b.rs"),
        "// use crate::a::nothing; (a comment)\nuse crate::{Alpha, other::X};\npub fn beta() {}\n",
    )
    .unwrap();
    let found = a_loop(&graph(src)).expect("a ↔ b");
    assert!(
        found.contains(&"a".to_string()) && found.contains(&"b".to_string()),
        "{found:?}"
    );
    std::fs::write(src.join("b.rs"), "pub fn beta() {}\n").unwrap();
    assert_eq!(a_loop(&graph(src)), None);
}

/// Every module of every crate is on ARCHITECTURE.md's code map: its file (`pulley.rs`,
/// `render/slices.rs`) or, inside a folder of one file per family or kernel, its name in that
/// folder's line (`methods/` … `pnorm` …). `lib.rs`, `main.rs` and `mod.rs` only re-export.
#[test]
fn every_module_is_on_the_code_map() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let map = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(root.join("crates")).unwrap() {
        let krate = entry.unwrap().path();
        let src = krate.join("src");
        if !src.is_dir() {
            continue;
        }
        let name = krate.file_name().unwrap().to_string_lossy().to_string();
        let section = map
            .split(&format!("### `crates/{name}`"))
            .nth(1)
            .map(|rest| rest.split("\n### ").next().unwrap_or(rest))
            .unwrap_or_default();
        if section.is_empty() {
            missing.push(format!("crates/{name} (no section)"));
            continue;
        }
        for file in modules(&src).into_values() {
            let stem = file.file_stem().unwrap().to_string_lossy().to_string();
            if matches!(stem.as_str(), "lib" | "main" | "mod") {
                continue;
            }
            let rel = file
                .strip_prefix(&src)
                .unwrap()
                .to_string_lossy()
                .to_string();
            let in_folder_line = rel.rsplit_once('/').is_some_and(|(folder, _)| {
                section.lines().any(|l| {
                    (l.contains(&format!("`{folder}/")) || l.contains(&format!("{folder}/{{")))
                        && l.contains(&stem)
                })
            });
            let named = section.contains(&format!("`{rel}`"))
                || section.contains(&format!("`{stem}.rs`"))
                || in_folder_line;
            if !named {
                missing.push(format!("crates/{name}/src/{rel}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "not on ARCHITECTURE.md's code map: {missing:?}"
    );
}
