//! Loading a results folder into plain records.

use crate::ReportError;
use polars::prelude::*;
use polars_io::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One row of `summary.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRecord {
    /// Robot id.
    pub robot: String,
    /// Pose set.
    pub pose_set: String,
    /// Method id.
    pub method: String,
    /// Objective (`feasibility` for the static-workspace test).
    pub objective: String,
    /// Norm order (NaN when none).
    pub p: f64,
    /// Constraint.
    pub constraint: String,
    /// Reference.
    pub reference: String,
    /// Solver path.
    pub solver: String,
    /// Poses.
    pub poses: u64,
    /// Admissible poses.
    pub admissible: u64,
    /// Percentage admissible.
    pub percent: f64,
    /// Mean μ over admissible poses.
    pub mean_mu: f64,
    /// Median ns per solve.
    pub median_ns: f64,
    /// p95 ns per solve.
    pub p95_ns: f64,
}

/// A family of variants differing only by p.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Family {
    /// Objective.
    pub objective: String,
    /// Constraint.
    pub constraint: String,
    /// Reference.
    pub reference: String,
    /// Solver path.
    pub solver: String,
}

impl Family {
    /// The family of a record.
    pub fn of(r: &SummaryRecord) -> Family {
        Family {
            objective: r.objective.clone(),
            constraint: r.constraint.clone(),
            reference: r.reference.clone(),
            solver: r.solver.clone(),
        }
    }

    /// A readable name, with the paper's wording for the p-norm families.
    pub fn label(&self) -> String {
        let base = match (
            self.objective.as_str(),
            self.constraint.as_str(),
            self.reference.as_str(),
        ) {
            ("pnorm", "none", "zero") => "Unconstrained".to_string(),
            ("pnorm", "lower", "zero") => "Sign-constrained".to_string(),
            ("pnorm", "none", "mid") => "Unconstrained (rel.)".to_string(),
            ("pnorm", "lower", "mid") => "Sign-constrained (rel.)".to_string(),
            ("pnorm", "box", "zero") => "Box-constrained".to_string(),
            ("pnorm", "box", "mid") => "Box-constrained (rel.)".to_string(),
            (o, c, r) => format!("{o} ({c}, {r})"),
        };
        if self.solver == "auto" {
            base
        } else {
            format!("{base} [{}]", self.solver)
        }
    }

    /// The paper's table for this family, if any.
    pub fn paper_table(&self) -> Option<u8> {
        match (
            self.objective.as_str(),
            self.constraint.as_str(),
            self.reference.as_str(),
        ) {
            ("pnorm", "none", "zero") => Some(3),
            ("pnorm", "lower", "zero") => Some(4),
            ("pnorm", "none", "mid") => Some(5),
            ("pnorm", "lower", "mid") => Some(6),
            _ => None,
        }
    }
}

/// One 2-D slice: classes per method on a regular (x, y) grid.
#[derive(Debug, Clone)]
pub struct SliceData {
    /// Pose set name.
    pub name: String,
    /// Robot id.
    pub robot: String,
    /// Height.
    pub z: f64,
    /// Sorted x values.
    pub xs: Vec<f64>,
    /// Sorted y values.
    pub ys: Vec<f64>,
    /// Static workspace membership, indexed `[iy * xs.len() + ix]`.
    pub inside: Vec<bool>,
    /// Method id → admissible, same indexing.
    pub admissible: BTreeMap<String, Vec<bool>>,
}

/// Everything a report needs.
#[derive(Debug, Clone)]
pub struct Results {
    /// The results folder.
    pub dir: PathBuf,
    /// `manifest.json`.
    pub manifest: serde_json::Value,
    /// `summary.parquet`, in file order.
    pub summary: Vec<SummaryRecord>,
    /// Slices found in `poses.parquet` (empty when that file is absent).
    pub slices: Vec<SliceData>,
}

fn read_parquet(path: &Path, columns: Option<Vec<String>>) -> Result<DataFrame, ReportError> {
    let file = std::fs::File::open(path).map_err(|e| ReportError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    ParquetReader::new(file)
        .with_columns(columns)
        .finish()
        .map_err(|e| ReportError::Read {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
}

fn strs(df: &DataFrame, name: &str, path: &Path) -> Result<Vec<String>, ReportError> {
    let fmt = |m: String| ReportError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let col = df.column(name).map_err(|e| fmt(e.to_string()))?;
    let ca = col
        .str()
        .map_err(|e| fmt(format!("column `{name}`: {e}")))?;
    Ok(ca.iter().map(|v| v.unwrap_or("").to_string()).collect())
}

fn floats(df: &DataFrame, name: &str, path: &Path) -> Result<Vec<f64>, ReportError> {
    let fmt = |m: String| ReportError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let col = df
        .column(name)
        .map_err(|e| fmt(e.to_string()))?
        .cast(&DataType::Float64)
        .map_err(|e| fmt(e.to_string()))?;
    let ca = col
        .f64()
        .map_err(|e| fmt(format!("column `{name}`: {e}")))?;
    Ok(ca.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
}

/// Reads `manifest.json`, `summary.parquet` and, for slices, `poses.parquet` from `dir`.
pub fn load(dir: &Path) -> Result<Results, ReportError> {
    let manifest_path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&manifest_path).map_err(|e| ReportError::Read {
        path: manifest_path.clone(),
        message: e.to_string(),
    })?;
    let manifest: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| ReportError::Format {
            path: manifest_path.clone(),
            message: e.to_string(),
        })?;
    let summary_path = dir.join("summary.parquet");
    let df = read_parquet(&summary_path, None)?;
    let p = &summary_path;
    let (robot, pose_set, method) = (
        strs(&df, "robot", p)?,
        strs(&df, "pose_set", p)?,
        strs(&df, "method", p)?,
    );
    let (objective, constraint, reference, solver) = (
        strs(&df, "objective", p)?,
        strs(&df, "constraint", p)?,
        strs(&df, "reference", p)?,
        strs(&df, "solver", p)?,
    );
    let (pv, poses, admissible, percent) = (
        floats(&df, "p", p)?,
        floats(&df, "poses", p)?,
        floats(&df, "admissible", p)?,
        floats(&df, "percent", p)?,
    );
    let (mu, median, p95) = (
        floats(&df, "mean_mu", p)?,
        floats(&df, "median_ns", p)?,
        floats(&df, "p95_ns", p)?,
    );
    let summary = (0..df.height())
        .map(|i| SummaryRecord {
            robot: robot[i].clone(),
            pose_set: pose_set[i].clone(),
            method: method[i].clone(),
            objective: objective[i].clone(),
            p: pv[i],
            constraint: constraint[i].clone(),
            reference: reference[i].clone(),
            solver: solver[i].clone(),
            poses: poses[i] as u64,
            admissible: admissible[i] as u64,
            percent: percent[i],
            mean_mu: mu[i],
            median_ns: median[i],
            p95_ns: p95[i],
        })
        .collect();
    let slice_sets: Vec<(String, f64)> = manifest["pose_sets"]
        .as_array()
        .map(|sets| {
            sets.iter()
                .filter(|s| s["kind"] == "slice")
                .filter_map(|s| Some((s["name"].as_str()?.to_string(), s["z"].as_f64()?)))
                .collect()
        })
        .unwrap_or_default();
    let poses_path = dir.join("poses.parquet");
    let slices = if slice_sets.is_empty() || !poses_path.exists() {
        vec![]
    } else {
        load_slices(&poses_path, &slice_sets)?
    };
    Ok(Results {
        dir: dir.to_path_buf(),
        manifest,
        summary,
        slices,
    })
}

/// One pose × method of a slice: x, y, method id, admissible.
type SliceRow = (f64, f64, String, bool);

fn load_slices(path: &Path, sets: &[(String, f64)]) -> Result<Vec<SliceData>, ReportError> {
    let cols = ["robot", "pose_set", "x", "y", "method", "admissible"]
        .map(String::from)
        .to_vec();
    let df = read_parquet(path, Some(cols))?;
    let fmt = |m: String| ReportError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let pose_set = df
        .column("pose_set")
        .map_err(|e| fmt(e.to_string()))?
        .str()
        .map_err(|e| fmt(e.to_string()))?
        .clone();
    let robot = df
        .column("robot")
        .map_err(|e| fmt(e.to_string()))?
        .str()
        .map_err(|e| fmt(e.to_string()))?
        .clone();
    let method = df
        .column("method")
        .map_err(|e| fmt(e.to_string()))?
        .str()
        .map_err(|e| fmt(e.to_string()))?
        .clone();
    let x = df
        .column("x")
        .map_err(|e| fmt(e.to_string()))?
        .f64()
        .map_err(|e| fmt(e.to_string()))?
        .clone();
    let y = df
        .column("y")
        .map_err(|e| fmt(e.to_string()))?
        .f64()
        .map_err(|e| fmt(e.to_string()))?
        .clone();
    let adm = df
        .column("admissible")
        .map_err(|e| fmt(e.to_string()))?
        .bool()
        .map_err(|e| fmt(e.to_string()))?
        .clone();
    // (robot, set) → rows of (x, y, method, admissible)
    let mut grouped: BTreeMap<(String, String), Vec<SliceRow>> = BTreeMap::new();
    for i in 0..df.height() {
        let set = pose_set.get(i).unwrap_or("");
        if !sets.iter().any(|(n, _)| n == set) {
            continue;
        }
        grouped
            .entry((robot.get(i).unwrap_or("").to_string(), set.to_string()))
            .or_default()
            .push((
                x.get(i).unwrap_or(f64::NAN),
                y.get(i).unwrap_or(f64::NAN),
                method.get(i).unwrap_or("").to_string(),
                adm.get(i).unwrap_or(false),
            ));
    }
    let mut out = Vec::new();
    for ((robot, name), rows) in grouped {
        let key = |v: f64| (v * 1e9).round() as i64;
        let mut xs: Vec<f64> = rows.iter().map(|r| r.0).collect();
        let mut ys: Vec<f64> = rows.iter().map(|r| r.1).collect();
        for v in [&mut xs, &mut ys] {
            v.sort_by(f64::total_cmp);
            v.dedup_by(|a, b| key(*a) == key(*b));
        }
        let index = |v: f64, axis: &[f64]| axis.binary_search_by(|a| key(*a).cmp(&key(v))).ok();
        let cells = xs.len() * ys.len();
        let mut inside = vec![false; cells];
        let mut admissible: BTreeMap<String, Vec<bool>> = BTreeMap::new();
        for (xv, yv, m, a) in rows {
            let (Some(ix), Some(iy)) = (index(xv, &xs), index(yv, &ys)) else {
                continue;
            };
            let cell = iy * xs.len() + ix;
            if m == "static-workspace" {
                inside[cell] = a;
            } else {
                admissible.entry(m).or_insert_with(|| vec![false; cells])[cell] = a;
            }
        }
        let z = sets
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(f64::NAN, |s| s.1);
        out.push(SliceData {
            name,
            robot,
            z,
            xs,
            ys,
            inside,
            admissible,
        });
    }
    Ok(out)
}
