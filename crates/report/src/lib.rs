//! The report stage: reads only a results folder (Parquet via polars, and `manifest.json`) and
//! writes `README.md` (renders on GitHub), a self-contained `report.html` (figures inlined as
//! SVG) and every figure as SVG and PNG.
//!
//! Nothing here names a method family: the manifest describes every family of the run (its
//! parameters, its sweep axis) and every method (its label and series), and the report is
//! built from that description, so a family added in its own file appears in every table and
//! chart with no change here.

mod charts;
mod data;
mod performance;
mod raster;
mod render;
mod views;

pub use charts::format_duration;
pub use data::{
    load, load_summary, OrientationWorkspace, ProfileRow, Results, SliceData, SummaryRow,
};
pub use performance::{performance_report, read_history, Commit, History, Step, Thresholds};
pub use render::{generate, generate_interruptible, generate_with, ReportFiles};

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
    /// A signal stopped the report before it was published; the previous report is intact.
    #[error("interrupted: the report into {0} was not written (the previous report, if any, is as it was)")]
    Interrupted(PathBuf),
}
