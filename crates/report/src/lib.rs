//! The report stage: reads only a results folder (Parquet via polars, and `manifest.json`) and
//! writes `README.md` (renders on GitHub), a self-contained `report.html` (figures inlined as
//! SVG) and every figure as SVG and PNG.
//!
//! Nothing here knows the paper's method list: families are the distinct
//! (objective, constraint, reference, solver) combinations found in the results and norms the
//! distinct `p`, so a variant added to an experiment appears in every table and chart.

mod charts;
mod data;
mod render;

pub use data::{load, Family, Results, SliceData, SummaryRecord};
pub use render::{generate, ReportFiles};

use std::path::PathBuf;
use thiserror::Error;

/// What can stop a report.
#[derive(Debug, Error)]
pub enum ReportError {
    /// A results file is missing or unreadable.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A results file lacks a column or has the wrong type.
    #[error("{path} is not a cablebench results file: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Writing the report failed.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}
