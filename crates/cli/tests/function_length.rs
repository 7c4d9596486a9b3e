//! No orchestration function is longer than [`MAX_LINES`] lines: what a function does is read
//! from the named steps it calls. The numerical kernels (the solvers and the methods' own
//! algorithms, `tda/src/solvers/` and `tda/src/methods/`) are exempt: an algorithm reads best
//! as its paper writes it. Counted from the `fn` line to its closing brace, test code
//! (`#[cfg(test)]` and after) left out.

use std::path::{Path, PathBuf};

/// The longest function allowed, lines.
const MAX_LINES: usize = 80;

/// Folders of numerical kernels, relative to the workspace root.
const KERNELS: [&str; 2] = ["crates/tda/src/solvers", "crates/tda/src/methods"];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `(name, first line, lines)` of every function in `text` longer than `max` lines: a function
/// starts at a line whose first word (after `pub`, `pub(crate)`, `const`…) is `fn`, and ends at
/// the first later line that is a `}` at the same indentation.
fn long_functions(text: &str, max: usize) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text
        .split("#[cfg(test)]")
        .next()
        .unwrap_or("")
        .lines()
        .collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let indent = line.len() - line.trim_start().len();
        let words: Vec<&str> = line
            .split_whitespace()
            .skip_while(|w| w.starts_with("pub") || matches!(*w, "const" | "async" | "unsafe"))
            .collect();
        let Some(name) = words
            .first()
            .filter(|w| **w == "fn")
            .and(words.get(1))
            .map(|n| n.split(['(', '<']).next().unwrap_or(n).to_string())
        else {
            i += 1;
            continue;
        };
        // A declaration without a body (a trait method) ends at its `;`.
        let Some(open) = (i..lines.len()).find(|&j| {
            let t = lines[j].trim_end();
            t.ends_with('{') || t.ends_with(';')
        }) else {
            break;
        };
        if lines[open].trim_end().ends_with(';') {
            i = open + 1;
            continue;
        }
        let close = (open + 1..lines.len())
            .find(|&j| {
                let l = lines[j];
                l.len() - l.trim_start().len() == indent && l.trim_start().starts_with('}')
            })
            .unwrap_or(lines.len() - 1);
        let length = close - i + 1;
        if length > max {
            out.push((name, i + 1, length));
        }
        i = close + 1;
    }
    out
}

#[test]
fn no_orchestration_function_is_longer_than_the_limit() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = Vec::new();
    sources(&root.join("crates"), &mut files);
    let kernels: Vec<PathBuf> = KERNELS.iter().map(|k| root.join(k)).collect();
    let mut long = Vec::new();
    for file in files {
        if kernels.iter().any(|k| file.starts_with(k))
            || !file.components().any(|c| c.as_os_str() == "src")
        {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (name, line, length) in long_functions(&text, MAX_LINES) {
            let shown = file
                .strip_prefix(&root)
                .unwrap_or(&file)
                .display()
                .to_string();
            long.push(format!("{shown}:{line} `{name}`: {length} lines"));
        }
    }
    assert!(
        long.is_empty(),
        "functions longer than {MAX_LINES} lines (split them into named steps):\n{}",
        long.join("\n")
    );
}

#[test]
fn the_counter_finds_a_long_function_and_skips_declarations_and_tests() {
    let body = "    let x = 1;\n".repeat(MAX_LINES);
    let text = format!(
        "trait T {{\n    fn declared(&self);\n}}\n\npub(crate) fn long() {{\n{body}}}\n\nfn short() {{\n}}\n\n#[cfg(test)]\nfn long_test() {{\n{body}}}\n"
    );
    let found = long_functions(&text, MAX_LINES);
    assert_eq!(found, vec![("long".to_string(), 5, MAX_LINES + 2)]);
    assert!(long_functions(&text, MAX_LINES + 2).is_empty());
}
