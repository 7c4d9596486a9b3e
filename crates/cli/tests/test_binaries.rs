//! Every crate whose integration tests are one binary (`tests/main.rs`, `autotests = false`)
//! declares each of its test files there: a file left out would be silently skipped.

use std::path::Path;

/// Each `tests/NAME.rs` and `tests/NAME/mod.rs` of a crate with a `tests/main.rs` is declared
/// there as `mod NAME;`.
#[test]
fn every_test_file_is_a_module() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut checked = 0;
    for krate in std::fs::read_dir(&crates).expect("the crates folder") {
        let dir = krate.expect("a crate folder").path().join("tests");
        let Ok(main) = std::fs::read_to_string(dir.join("main.rs")) else {
            continue;
        };
        checked += 1;
        let declared: Vec<&str> = main
            .lines()
            .filter_map(|line| line.strip_prefix("mod ")?.strip_suffix(';'))
            .collect();
        let mut missing = Vec::new();
        for entry in std::fs::read_dir(&dir).expect("the tests folder") {
            let path = entry.expect("an entry of the tests folder").path();
            let name = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default();
            let is_module = match path.is_dir() {
                true => path.join("mod.rs").is_file(),
                false => path.extension().is_some_and(|e| e == "rs") && name != "main",
            };
            if is_module && !declared.contains(&name) {
                missing.push(name.to_string());
            }
        }
        assert!(
            missing.is_empty(),
            "test files not declared in {}: {missing:?}",
            dir.join("main.rs").display()
        );
    }
    assert!(checked >= 6, "only {checked} crates with a tests/main.rs");
}
