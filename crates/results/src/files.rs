//! The names of the files and folders of a results folder, and which names are safe in them.

/// duration, so that two cannot write one folder at once.
pub const LOCK_FILE: &str = ".cablebench.lock";

/// Whether `name` (an experiment name, robot id or pose set name) is safe as a file or folder
/// name component: 1 to 100 ASCII letters, digits, `-`, `_` or `.`, not starting with `.`. Result
/// and report files are named after these, so anything else could write outside its folder.
pub fn is_safe_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// inside). Parquet stores Booleans bit-packed: a pose costs one bit per method besides its
/// coordinates, which are dictionary-encoded per batch.
pub const ADMISSIBILITY_FILE: &str = "admissibility.parquet";

/// The workspace profile by height: one row per robot × pose set × method × z level of the
/// grid pose sets (boxes and slices): `robot`, `pose_set`, `method` (String), `z` (Float64),
/// `poses`, `admissible_poses` (UInt64). Counts, so it merges exactly across shards.
pub const PROFILE_FILE: &str = "profile.parquet";

/// The histograms of μ and of each per-pose output: per robot × pose set × method × quantity,
/// the non-empty buckets of the summary's logarithmic sketch (edges ±γⁱ, γ = (1 + α)/(1 − α),
/// α = [`SKETCH_RELATIVE_ERROR`]; positive buckets hold `(lower, upper]`, negative ones
/// `[lower, upper)`, zeros `[0, 0]`), the same whether a row's values were kept exactly or
/// sketched. Counts, so it merges exactly across shards; re-bin with a `GROUP BY`.
pub const HISTOGRAM_FILE: &str = "histograms.parquet";

/// The workspace hulls by ray bisection (pose sets of kind `hull`): one row per robot × hull ×
/// method × ray ([`crate::hull`]): the boundary bracketed along each ray of the hull's
/// direction lattice, from which a reader computes the hull's volume and draws it. Written
/// only by runs with a hull.
pub const HULL_FILE: &str = "hull.parquet";

/// Folder of the shards of a sharded run, inside the experiment's results folder.
pub const SHARDS_FOLDER: &str = "shards";

/// File of a shard's mergeable summary state (exact sums, histograms, output values), beside
/// its `summary.parquet`.
pub const TALLIES_FILE: &str = "tallies.json";

/// The folder name of shard `index` of `count`: `K-of-N`.
pub fn shard_folder_name(index: usize, count: usize) -> String {
    format!("{index}-of-{count}")
}

/// The inverse of [`shard_folder_name`]: `(K, N)` of a `K-of-N` folder name.
pub fn parse_shard_folder_name(name: &str) -> Option<(usize, usize)> {
    let (k, n) = name.split_once("-of-")?;
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    if !(digits(k) && digits(n)) {
        return None;
    }
    let (k, n) = (k.parse().ok()?, n.parse().ok()?);
    (k >= 1 && k <= n).then_some((k, n))
}

/// One row per pose × method ([`crate::poses`]); may be absent or reduced by the experiment's
/// `outputs:` ([`crate::Outputs`]).
pub const POSES_FILE: &str = "poses.parquet";

/// One row per robot × pose set × method ([`crate::summary`]).
pub const SUMMARY_FILE: &str = "summary.parquet";

/// The run's [`crate::Manifest`], written last: a folder without it is not a result.
pub const MANIFEST_FILE: &str = "manifest.json";

/// The folder of a results folder holding the bench command's records (`bench/<label>.json`).
pub const BENCH_FOLDER: &str = "bench";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_names_are_safe_path_components() {
        for ok in ["paper", "slice-z0.25", "cogiro_7", "a.b"] {
            assert!(is_safe_name(ok), "{ok}");
        }
        for bad in [
            "",
            ".",
            "..",
            "../x",
            "a/b",
            "a\\b",
            ".hidden",
            "é",
            "a b",
            &"x".repeat(101),
        ] {
            assert!(!is_safe_name(bad), "{bad}");
        }
    }
}
