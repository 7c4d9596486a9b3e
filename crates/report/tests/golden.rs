//! The report generated from committed fixture results must match the committed expected report,
//! so every change to the report's output is reviewed as a diff. To accept an intended change:
//! `CABLEBENCH_BLESS=1 cargo test -p cablebench-report --test integration golden`.

use std::path::Path;

#[test]
fn report_matches_the_committed_expected_report() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let results = repo.join("tests/fixtures/results/report-fixture");
    let expected = repo.join("tests/fixtures/expected-report");
    let tmp = std::env::temp_dir().join(format!("cablebench-golden-{}", std::process::id()));
    let written = cablebench_report::generate(&results, &tmp).unwrap();
    let bless = std::env::var_os("CABLEBENCH_BLESS").is_some();
    let mut compared = 0;
    for file in &written.files {
        if file.ends_with(".png") {
            continue; // Rasterized text may differ across font-hinting versions; SVG is compared.
        }
        let got = std::fs::read_to_string(tmp.join(file)).unwrap();
        if bless {
            std::fs::write(expected.join(file), &got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(expected.join(file))
            .unwrap_or_else(|_| panic!("{file} is not in the expected report"));
        assert!(got == want, "{file} differs from tests/fixtures/expected-report/{file}; run with CABLEBENCH_BLESS=1 to accept");
        compared += 1;
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(bless || compared >= 4, "compared {compared} files");
    // An expected file the report no longer writes is stale: it would go on looking reviewed.
    for entry in std::fs::read_dir(&expected).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        if written.files.contains(&name) || name.ends_with(".png") {
            continue;
        }
        if bless {
            std::fs::remove_file(entry.path()).unwrap();
        } else {
            panic!("tests/fixtures/expected-report/{name} is no longer written by the report; run with CABLEBENCH_BLESS=1 to remove it");
        }
    }
    let readme = std::fs::read_to_string(expected.join("README.md")).unwrap();
    // The fixture's published values and discussion reach the report.
    assert!(readme.contains("| published | 70.00 | 60.00"), "{readme}");
    assert!(readme.contains("A fixed paragraph"));
    assert!(readme.contains("`barycenter`"));
}
