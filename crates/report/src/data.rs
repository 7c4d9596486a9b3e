//! Loading a results folder into plain records.

use crate::ReportError;
use cablebench_results::frame::summary_rows;
use cablebench_results::summary::Layout;
use cablebench_results::{
    is_safe_name, poses as pcol, BenchRecord, Manifest, ADMISSIBILITY_FILE, BENCH_FOLDER,
    HULL_FILE, MANIFEST_FILE, POSES_FILE, PROFILE_FILE, SUMMARY_FILE,
};
use polars::prelude::*;
use polars_io::prelude::*;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// One row of `summary.parquet`, as the results contract types it.
pub use cablebench_results::summary::SummaryRow;

/// A trajectory pose set's samples as the methods answered them, for tension-time figures.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryTrace {
    /// Robot id.
    pub robot: String,
    /// Pose set name.
    pub pose_set: String,
    /// Cables of the robot.
    pub cables: usize,
    /// Sample times, seconds, in sample order.
    pub t: Vec<f64>,
    /// Per method id (result order): tensions sample-major (`cables` per sample, NaN where a
    /// row has none) and admissibility per sample.
    pub methods: Vec<(String, Vec<f64>, Vec<bool>)>,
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
    /// Method id → per-pose output name → its values (NaN where null), same indexing: the
    /// outputs of the workspace analyses, for slices coloured by value.
    pub values: BTreeMap<String, BTreeMap<String, Vec<f64>>>,
}

/// A box crossed with an orientation grid, per method: how many positions it admits at every
/// orientation (the total-orientation workspace) and at some orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct OrientationWorkspace {
    /// Robot id.
    pub robot: String,
    /// Pose set name.
    pub pose_set: String,
    /// Distinct positions of the grid.
    pub positions: usize,
    /// Orientations per position.
    pub orientations: usize,
    /// Method id → (positions admissible at every orientation, at some orientation), in
    /// manifest order.
    pub methods: Vec<(String, usize, usize)>,
}

/// Everything a report needs.
#[derive(Debug, Clone)]
pub struct Results {
    /// The results folder.
    pub dir: PathBuf,
    /// `manifest.json`.
    pub manifest: Manifest,
    /// `summary.parquet`, in file order.
    pub summary: Vec<SummaryRow>,
    /// Slices found in `poses.parquet` (empty when that file is absent).
    pub slices: Vec<SliceData>,
    /// The bench command's records in `bench/`, by file name.
    pub bench: Vec<BenchRecord>,
    /// The trajectory pose sets' samples (empty without `poses.parquet` or trajectories).
    pub trajectories: Vec<TrajectoryTrace>,
    /// Boxes crossed with orientation grids, by position (empty without `poses.parquet`).
    pub orientation_workspaces: Vec<OrientationWorkspace>,
    /// The workspace profile by height (`profile.parquet`; empty when the run has no grid or
    /// the file is absent).
    pub profile: Vec<ProfileRow>,
    /// The static workspace of every box pose set (one orientation), cell by cell (empty
    /// without the per-pose files).
    pub box_workspaces: Vec<BoxWorkspace>,
    /// The hulls by ray bisection (empty when the run has none).
    pub hulls: Vec<HullData>,
}

/// The reference workspace W_S over one box pose set of one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxWorkspace {
    /// Robot id.
    pub robot: String,
    /// Pose set name.
    pub pose_set: String,
    /// The grid's axes, ascending.
    pub xs: Vec<f64>,
    /// y values.
    pub ys: Vec<f64>,
    /// z values.
    pub zs: Vec<f64>,
    /// Per cell `(ix · ny + iy) · nz + iz`, whether it is inside W_S.
    pub inside: Vec<bool>,
}

impl BoxWorkspace {
    /// The cells inside W_S with a face neighbour in the grid outside it: W_S's boundary as the
    /// grid resolves it, as points (where W_S reaches the box's faces it is cut, not bounded,
    /// and those cells are not boundary).
    pub fn boundary(&self) -> Vec<[f64; 3]> {
        let (nx, ny, nz) = (self.xs.len(), self.ys.len(), self.zs.len());
        let at = |x: usize, y: usize, z: usize| self.inside[(x * ny + y) * nz + z];
        let mut out = Vec::new();
        for x in 0..nx {
            for y in 0..ny {
                for z in 0..nz {
                    if !at(x, y, z) {
                        continue;
                    }
                    let outside = |dx: isize, dy: isize, dz: isize| {
                        let (i, j, k) = (x as isize + dx, y as isize + dy, z as isize + dz);
                        let beyond = i < 0
                            || j < 0
                            || k < 0
                            || i >= nx as isize
                            || j >= ny as isize
                            || k >= nz as isize;
                        !beyond && !at(i as usize, j as usize, k as usize)
                    };
                    let faces = [
                        (-1, 0, 0),
                        (1, 0, 0),
                        (0, -1, 0),
                        (0, 1, 0),
                        (0, 0, -1),
                        (0, 0, 1),
                    ];
                    if faces.iter().any(|&(dx, dy, dz)| outside(dx, dy, dz)) {
                        out.push([self.xs[x], self.ys[y], self.zs[z]]);
                    }
                }
            }
        }
        out
    }
}

/// One robot × pose set × method × z level of `profile.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileRow {
    /// Robot id.
    pub robot: String,
    /// Pose set name.
    pub pose_set: String,
    /// Method id.
    pub method: String,
    /// The z level.
    pub z: f64,
    /// Poses at that level.
    pub poses: u64,
    /// Admissible poses at that level.
    pub admissible: u64,
}

/// The rows of `profile.parquet`, empty when the run wrote none (older runs, no grid).
fn load_profile(dir: &Path, manifest: &Manifest) -> Result<Vec<ProfileRow>, ReportError> {
    if !manifest.files.iter().any(|f| f.name == PROFILE_FILE) {
        return Ok(Vec::new());
    }
    let path = dir.join(PROFILE_FILE);
    let df = read_parquet(&path, None)?;
    let p = path.as_path();
    use cablebench_results::profile as col;
    let (robot, set, method) = (
        strs(&df, col::ROBOT, p)?,
        strs(&df, col::POSE_SET, p)?,
        strs(&df, col::METHOD, p)?,
    );
    let (z, poses, admissible) = (
        floats(&df, col::Z, p)?,
        floats(&df, col::POSES, p)?,
        floats(&df, col::ADMISSIBLE_POSES, p)?,
    );
    Ok((0..df.height())
        .map(|i| ProfileRow {
            robot: robot[i].clone(),
            pose_set: set[i].clone(),
            method: method[i].clone(),
            z: z[i],
            poses: poses[i] as u64,
            admissible: admissible[i] as u64,
        })
        .collect())
}

/// One method's hull by ray bisection on one robot ([`HULL_FILE`]), its rays in lattice order.
#[derive(Debug, Clone, PartialEq)]
pub struct HullData {
    /// Robot id.
    pub robot: String,
    /// Hull name.
    pub hull: String,
    /// The box pose set it is clipped to.
    pub within: String,
    /// Method id.
    pub method: String,
    /// Icosphere subdivisions (the lattice).
    pub subdivisions: u32,
    /// Its centre.
    pub center: [f64; 3],
    /// Whether the method admits the centre.
    pub center_admitted: bool,
    /// The volume of one cell of the `within` box.
    pub cell_volume: f64,
    /// `[min, max]` per axis: the box's cells, which clip the hull.
    pub bounds: [[f64; 2]; 3],
    /// Per ray: unit direction.
    pub directions: Vec<[f64; 3]>,
    /// Per ray: the largest distance found admitted.
    pub inside: Vec<f64>,
    /// Per ray: the smallest distance found not admitted (or the limit, admitted).
    pub outside: Vec<f64>,
    /// Per ray: its search length.
    pub limit: Vec<f64>,
    /// Poses evaluated over the rays.
    pub evaluations: u64,
    /// Their summed wall time, ns.
    pub elapsed_ns: u64,
}

impl HullData {
    /// The boundary estimate along each ray: the middle of its bracket.
    pub fn radii(&self) -> Vec<f64> {
        self.inside
            .iter()
            .zip(&self.outside)
            .map(|(a, b)| 0.5 * (a + b))
            .collect()
    }

    /// The volume by the quadrature of [`cablebench_results::hull::volume`] at the brackets'
    /// middles, and at their inner and outer ends: `(volume, lower, upper)`.
    pub fn volumes(&self) -> (f64, f64, f64) {
        let (rays, triangles) = cablebench_results::hull::lattice(self.subdivisions);
        let weights = cablebench_results::hull::weights(&rays, &triangles);
        let volume = |r: &[f64]| cablebench_results::hull::volume(&weights, r);
        (
            volume(&self.radii()),
            volume(&self.inside),
            volume(&self.outside),
        )
    }

    /// The boundary points (centre + radius × direction).
    pub fn points(&self) -> Vec<[f64; 3]> {
        self.directions
            .iter()
            .zip(self.radii())
            .map(|(d, r)| [0, 1, 2].map(|k| self.center[k] + r * d[k]))
            .collect()
    }
}

/// The columns of [`HULL_FILE`], read and typed.
struct HullColumns {
    text: [Vec<String>; 4],
    numbers: BTreeMap<&'static str, Vec<f64>>,
    admitted: BooleanChunked,
}

impl HullColumns {
    fn read(df: &DataFrame, p: &Path) -> Result<HullColumns, ReportError> {
        use cablebench_results::hull as col;
        let text = [col::ROBOT, col::HULL, col::WITHIN, col::METHOD].map(|c| strs(df, c, p));
        let [a, b, c, d] = text;
        let mut numbers = BTreeMap::new();
        let names = [col::SUBDIVISIONS, col::RAY, col::CELL_VOLUME]
            .into_iter()
            .chain(col::CENTER)
            .chain(col::DIRECTION)
            .chain(col::BOUND_MIN)
            .chain(col::BOUND_MAX)
            .chain([col::RADIUS_INSIDE, col::RADIUS_OUTSIDE, col::LIMIT])
            .chain([col::EVALUATIONS, col::ELAPSED_NS]);
        for name in names {
            numbers.insert(name, floats(df, name, p)?);
        }
        Ok(HullColumns {
            text: [a?, b?, c?, d?],
            numbers,
            admitted: bools(df, col::CENTER_ADMITTED, p)?,
        })
    }

    fn at(&self, name: &str, i: usize) -> f64 {
        self.numbers[name][i]
    }

    /// Row `i` as the start of a hull (no rays yet).
    fn hull_at(&self, i: usize) -> HullData {
        use cablebench_results::hull as col;
        let [robot, hull, within, method] = &self.text;
        HullData {
            robot: robot[i].clone(),
            hull: hull[i].clone(),
            within: within[i].clone(),
            method: method[i].clone(),
            subdivisions: self.at(col::SUBDIVISIONS, i) as u32,
            center: col::CENTER.map(|c| self.at(c, i)),
            center_admitted: self.admitted.get(i).unwrap_or(false),
            cell_volume: self.at(col::CELL_VOLUME, i),
            bounds: [0, 1, 2]
                .map(|k| [self.at(col::BOUND_MIN[k], i), self.at(col::BOUND_MAX[k], i)]),
            directions: Vec::new(),
            inside: Vec::new(),
            outside: Vec::new(),
            limit: Vec::new(),
            evaluations: 0,
            elapsed_ns: 0,
        }
    }
}

/// The hulls of a run that has [`HULL_FILE`] (none for a summary-only report), grouped by
/// robot × hull × method in file order; a file whose rays do not form its lattice is refused.
fn load_hulls(
    dir: &Path,
    manifest: &Manifest,
    summary_only: bool,
) -> Result<Vec<HullData>, ReportError> {
    use cablebench_results::hull as col;
    if summary_only || !manifest.files.iter().any(|f| f.name == HULL_FILE) {
        return Ok(Vec::new());
    }
    let path = dir.join(HULL_FILE);
    let df = read_parquet(&path, None)?;
    let c = HullColumns::read(&df, &path)?;
    let bad = |message: String| ReportError::Format {
        path: path.clone(),
        message,
    };
    let mut hulls: Vec<HullData> = Vec::new();
    for i in 0..df.height() {
        let [robot, hull, _, method] = &c.text;
        let same = hulls
            .last()
            .is_some_and(|h| h.robot == robot[i] && h.hull == hull[i] && h.method == method[i]);
        if !same {
            hulls.push(c.hull_at(i));
        }
        let h = hulls.last_mut().expect("pushed above");
        if c.at(col::RAY, i) as usize != h.directions.len() {
            return Err(bad(format!(
                "hull `{}` of `{}` on `{}`: ray {} out of lattice order",
                h.hull,
                h.method,
                h.robot,
                c.at(col::RAY, i)
            )));
        }
        h.directions.push(col::DIRECTION.map(|d| c.at(d, i)));
        h.inside.push(c.at(col::RADIUS_INSIDE, i));
        h.outside.push(c.at(col::RADIUS_OUTSIDE, i));
        h.limit.push(c.at(col::LIMIT, i));
        h.evaluations += c.at(col::EVALUATIONS, i) as u64;
        h.elapsed_ns += c.at(col::ELAPSED_NS, i) as u64;
    }
    let wrong = |h: &HullData| {
        h.subdivisions > col::MAX_SUBDIVISIONS
            || h.directions.len() != col::ray_count(h.subdivisions)
    };
    if let Some(h) = hulls.iter().find(|h| wrong(h)) {
        return Err(bad(format!(
            "hull `{}` of `{}` on `{}`: {} rays with {} subdivisions, not its lattice",
            h.hull,
            h.method,
            h.robot,
            h.directions.len(),
            h.subdivisions
        )));
    }
    Ok(hulls)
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

/// Where the report reads per-pose admissibility from: `poses.parquet` (every row kept), or
/// the compact `admissibility.parquet` (one row per pose, one Boolean column per method),
/// read as the same long rows (`robot`, `pose_set`, `pose_id`, coordinates, `method`,
/// `admissible`; any other requested column null).
#[derive(Debug, Clone)]
enum PoseSource {
    /// The `poses.parquet` files (one, or a merged run's shards).
    Rows(Vec<PathBuf>),
    /// The `admissibility.parquet` files and the method ids of their columns.
    Compact(Vec<PathBuf>, Vec<String>),
}

impl PoseSource {
    fn files(&self) -> &[PathBuf] {
        match self {
            PoseSource::Rows(f) | PoseSource::Compact(f, _) => f,
        }
    }

    /// The selected columns, as rows of pose × method; from the compact file, only the rows of
    /// the pose sets `sets` (all when empty) are expanded.
    fn read(&self, columns: Vec<String>, sets: &[&str]) -> Result<DataFrame, ReportError> {
        let (files, ids) = match self {
            PoseSource::Rows(files) => return read_poses(files, columns),
            PoseSource::Compact(files, ids) => (files, ids),
        };
        let fixed: Vec<String> = [pcol::POSE_ID, pcol::ROBOT, pcol::POSE_SET]
            .into_iter()
            .chain(pcol::COORDINATES)
            .map(String::from)
            .collect();
        let base: Vec<String> = columns
            .iter()
            .filter(|c| fixed.contains(c))
            .cloned()
            .collect();
        let mut wanted = base.clone();
        wanted.extend(ids.iter().cloned());
        if !sets.is_empty() && !wanted.iter().any(|c| c == pcol::POSE_SET) {
            wanted.push(pcol::POSE_SET.to_string());
        }
        let mut wide = read_poses(files, wanted)?;
        let path = files[0].clone();
        let fmt = |e: PolarsError| ReportError::Format {
            path: path.clone(),
            message: e.to_string(),
        };
        if !sets.is_empty() {
            let names = strs(&wide, pcol::POSE_SET, &path)?;
            let keep: BooleanChunked = names.iter().map(|n| sets.contains(&n.as_str())).collect();
            wide = wide.filter(&keep).map_err(fmt)?;
        }
        let height = wide.height();
        let mut parts = Vec::with_capacity(ids.len());
        for id in ids {
            let mut part = wide.select(base.iter().cloned()).map_err(fmt)?;
            for c in &columns {
                let column = if c == pcol::METHOD {
                    Column::new(c.as_str().into(), vec![id.as_str(); height])
                } else if c == pcol::ADMISSIBLE {
                    wide.column(id)
                        .map_err(fmt)?
                        .clone()
                        .with_name(c.as_str().into())
                } else if fixed.contains(c) {
                    continue;
                } else {
                    Column::full_null(c.as_str().into(), height, &DataType::Float64)
                };
                part.with_column(column).map_err(fmt)?;
            }
            parts.push(part);
        }
        let mut all = parts.pop().unwrap_or_default();
        for part in parts {
            all.vstack_mut(&part).map_err(fmt)?;
        }
        Ok(all)
    }
}

/// The selected columns of a result's `poses.parquet` files (one, or a merged run's shards),
/// concatenated in pose order. `files` is never empty.
fn read_poses(files: &[PathBuf], columns: Vec<String>) -> Result<DataFrame, ReportError> {
    let mut all: Option<DataFrame> = None;
    for file in files {
        let df = read_parquet(file, Some(columns.clone()))?;
        match &mut all {
            None => all = Some(df),
            Some(all) => {
                all.vstack_mut(&df).map_err(|e| ReportError::Format {
                    path: file.clone(),
                    message: format!("its columns differ from the other shards': {e}"),
                })?;
            }
        }
    }
    let mut all = all.ok_or_else(|| ReportError::Format {
        path: PathBuf::new(),
        message: "no poses.parquet file".into(),
    })?;
    // One chunk per column: indexing a column of many chunks (one per row group) searches the
    // chunks on every access.
    all.rechunk_mut_par();
    Ok(all)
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

/// A Boolean column of `df` (read from `path`).
fn bools(df: &DataFrame, name: &str, path: &Path) -> Result<BooleanChunked, ReportError> {
    df.column(name)
        .and_then(|c| c.bool().cloned())
        .map_err(|e| ReportError::Format {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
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

/// Reads `manifest.json`, `summary.parquet` and, for slices, `poses.parquet` from `dir`. A
/// run with slice pose sets needs `poses.parquet`: its absence is an error (the report would
/// silently lose its figures) unless `summary_only`, which skips it.
pub fn load(dir: &Path, summary_only: bool) -> Result<Results, ReportError> {
    let (manifest, summary) = read_summary(dir, !summary_only)?;
    let slice_sets: Vec<(String, f64)> = manifest
        .pose_sets
        .iter()
        .filter(|s| s.kind == "slice")
        .filter_map(|s| Some((s.name.clone(), s.z?)))
        .collect();
    let workspace = manifest
        .workspace_method()
        .map(|m| m.id.clone())
        .unwrap_or_default();
    let keep = manifest.outputs;
    let (source, files_kept) = pose_source(dir, &manifest);
    let absent = source.files().iter().find(|f| !f.exists()).cloned();
    let poses_path = absent
        .clone()
        .unwrap_or_else(|| source.files().first().cloned().unwrap_or_default());
    if !summary_only && files_kept && !slice_sets.is_empty() && absent.is_some() {
        return Err(ReportError::Read {
            path: poses_path,
            message: format!(
                "missing: the workspace slices of {} pose set(s) ({}) are drawn from it; run the experiment again, or pass --summary-only for a report of summary.parquet alone",
                slice_sets.len(),
                slice_sets
                    .iter()
                    .map(|s| s.0.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        });
    }
    // Tension-time figures need every row's tensions.
    let traces_kept = keep.all_rows() && keep.tensions;
    if !summary_only && traces_kept {
        check_trace_files(dir, &manifest, &poses_path)?;
    }
    let slices = if slice_sets.is_empty() || summary_only || !files_kept {
        vec![]
    } else {
        let outputs = analysis_outputs(&manifest);
        load_slices(&source, &slice_sets, &workspace, &outputs)?
    };
    let trajectories = if summary_only || !traces_kept {
        Vec::new()
    } else {
        let files: Vec<PathBuf> = manifest.poses_files().iter().map(|f| dir.join(f)).collect();
        load_trajectories(&files, &manifest)?
    };
    let orientation_workspaces = if summary_only || !files_kept {
        Vec::new()
    } else {
        load_orientation_workspaces(&source, &manifest)?
    };
    let profile = if summary_only {
        Vec::new()
    } else {
        load_profile(dir, &manifest)?
    };
    let box_workspaces = if summary_only || !files_kept {
        Vec::new()
    } else {
        load_box_workspaces(&source, &manifest, &workspace)?
    };
    let hulls = load_hulls(dir, &manifest, summary_only)?;
    Ok(Results {
        dir: dir.to_path_buf(),
        manifest,
        summary,
        slices,
        orientation_workspaces,
        bench: load_bench(dir)?,
        trajectories,
        profile,
        box_workspaces,
        hulls,
    })
}

/// Where the per-pose admissibility is read from, and whether it has every pose: one file, or
/// a merged run's shards (in pose order); the compact admissibility file when the run wrote it
/// (it has every pose), else `poses.parquet` when it has every row.
fn pose_source(dir: &Path, manifest: &Manifest) -> (PoseSource, bool) {
    if manifest.outputs.admissibility {
        let compact = manifest
            .admissibility_files()
            .iter()
            .map(|f| dir.join(f))
            .collect();
        let ids = manifest.methods.iter().map(|m| m.id.clone()).collect();
        (PoseSource::Compact(compact, ids), true)
    } else {
        let files = manifest.poses_files().iter().map(|f| dir.join(f)).collect();
        (PoseSource::Rows(files), manifest.outputs.all_rows())
    }
}

/// The per-pose outputs of the workspace analyses (margins, factors), drawn as maps.
fn analysis_outputs(manifest: &Manifest) -> Vec<String> {
    let mut outputs: Vec<String> = Vec::new();
    for f in &manifest.families {
        let analysis = manifest
            .methods
            .iter()
            .any(|m| m.family == f.name && m.role == cablebench_results::Role::Workspace);
        if analysis {
            for o in &f.outputs {
                if !outputs.contains(&o.name) {
                    outputs.push(o.name.clone());
                }
            }
        }
    }
    outputs
}

/// Refuses a run with trajectories whose per-pose files, which the tension-time figures are
/// drawn from, are missing (reported as `poses_path`).
fn check_trace_files(
    dir: &Path,
    manifest: &Manifest,
    poses_path: &Path,
) -> Result<(), ReportError> {
    let trajectory_sets: Vec<&str> = manifest
        .pose_sets
        .iter()
        .filter(|s| s.kind == "trajectory")
        .map(|s| s.name.as_str())
        .collect();
    let absent = manifest
        .poses_files()
        .iter()
        .map(|f| dir.join(f))
        .any(|f| !f.exists());
    if trajectory_sets.is_empty() || !absent {
        return Ok(());
    }
    Err(ReportError::Read {
        path: poses_path.to_path_buf(),
        message: format!(
            "missing: the tension-time figures of {} trajectory pose set(s) ({}) are drawn from it; run the experiment again, or pass --summary-only for a report of summary.parquet alone",
            trajectory_sets.len(),
            trajectory_sets.join(", ")
        ),
    })
}

/// The reference workspace `workspace` (a method id) over every box pose set with one
/// orientation, placed on its grid (coordinates matched to 1e-9).
fn load_box_workspaces(
    source: &PoseSource,
    manifest: &Manifest,
    workspace: &str,
) -> Result<Vec<BoxWorkspace>, ReportError> {
    let names: Vec<&str> = manifest
        .pose_sets
        .iter()
        .filter(|s| s.kind == "box" && s.orientations.is_none())
        .map(|s| s.name.as_str())
        .collect();
    if names.is_empty() || workspace.is_empty() {
        return Ok(Vec::new());
    }
    let cols = [
        pcol::ROBOT,
        pcol::POSE_SET,
        pcol::X,
        pcol::Y,
        pcol::Z,
        pcol::METHOD,
        pcol::ADMISSIBLE,
    ]
    .map(String::from)
    .to_vec();
    let df = source.read(cols, &names)?;
    let path = source.files()[0].as_path();
    let format = |e: PolarsError| ReportError::Format {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    // Only the reference workspace's rows, before any column is copied out.
    let mask = df
        .column(pcol::METHOD)
        .and_then(|c| c.str().cloned())
        .map_err(format)?
        .equal(workspace);
    let df = df.filter(&mask).map_err(format)?;
    let (robot, set) = (
        strs(&df, pcol::ROBOT, path)?,
        strs(&df, pcol::POSE_SET, path)?,
    );
    let (x, y, z) = (
        floats(&df, pcol::X, path)?,
        floats(&df, pcol::Y, path)?,
        floats(&df, pcol::Z, path)?,
    );
    let admissible = bools(&df, pcol::ADMISSIBLE, path)?;
    let mut cells: BTreeMap<(String, String), Vec<BoxCell>> = BTreeMap::new();
    for i in 0..df.height() {
        if !names.contains(&set[i].as_str()) {
            continue;
        }
        cells
            .entry((robot[i].clone(), set[i].clone()))
            .or_default()
            .push(([x[i], y[i], z[i]], admissible.get(i).unwrap_or(false)));
    }
    Ok(cells
        .into_iter()
        .map(|((robot, pose_set), cells)| box_grid(robot, pose_set, &cells))
        .collect())
}

/// One pose of a box: its position and whether it is inside W_S.
type BoxCell = ([f64; 3], bool);

/// One box's cells placed on its grid.
fn box_grid(robot: String, pose_set: String, cells: &[BoxCell]) -> BoxWorkspace {
    let key = |v: f64| (v * 1e9).round() as i64;
    let axis = |k: usize| {
        let mut v: Vec<f64> = cells.iter().map(|c| c.0[k]).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| key(*a) == key(*b));
        v
    };
    let (xs, ys, zs) = (axis(0), axis(1), axis(2));
    let index = |v: &[f64], x: f64| v.binary_search_by_key(&key(x), |a| key(*a)).ok();
    let mut inside = vec![false; xs.len() * ys.len() * zs.len()];
    for (p, admissible) in cells {
        if let (Some(i), Some(j), Some(k)) = (index(&xs, p[0]), index(&ys, p[1]), index(&zs, p[2]))
        {
            inside[(i * ys.len() + j) * zs.len() + k] = *admissible;
        }
    }
    BoxWorkspace {
        robot,
        pose_set,
        xs,
        ys,
        zs,
        inside,
    }
}

/// One row of a trajectory in `poses.parquet`: pose id, method id, row index.
type TraceRow = (u64, String, usize);

/// The samples of every trajectory pose set of `manifest` from `poses.parquet`, in pose order.
/// Per robot × orientation-grid box × method, the positions admissible at every orientation and
/// at some orientation, grouping the rows by their exact position.
fn load_orientation_workspaces(
    source: &PoseSource,
    manifest: &Manifest,
) -> Result<Vec<OrientationWorkspace>, ReportError> {
    let sets: Vec<(&str, usize)> = manifest
        .pose_sets
        .iter()
        .filter_map(|s| Some((s.name.as_str(), s.orientations?)))
        .collect();
    if sets.is_empty() {
        return Ok(Vec::new());
    }
    let groups = match source {
        PoseSource::Compact(files, ids) => compact_position_counts(files, ids, &sets)?,
        PoseSource::Rows(_) => row_position_counts(source, &sets)?,
    };
    let mut out = Vec::new();
    for ((robot_id, set_name), by_method) in groups {
        let orientations = sets.iter().find(|(s, _)| *s == set_name).map_or(1, |s| s.1);
        let positions = by_method.values().map(|m| m.len()).max().unwrap_or(0);
        let methods = manifest
            .methods
            .iter()
            .filter_map(|m| {
                let counts = by_method.get(&m.id)?;
                let every = counts.values().filter(|(a, n)| *a == *n && *n > 0).count();
                let some = counts.values().filter(|(a, _)| *a > 0).count();
                Some((m.id.clone(), every, some))
            })
            .collect();
        out.push(OrientationWorkspace {
            robot: robot_id,
            pose_set: set_name,
            positions,
            orientations,
            methods,
        });
    }
    Ok(out)
}

/// (robot, set) → method → position bits → (admissible rows, rows).
type PositionCounts =
    BTreeMap<(String, String), BTreeMap<String, BTreeMap<[u64; 3], (usize, usize)>>>;

/// [`PositionCounts`] of the orientation-grid pose sets `sets` from `poses.parquet` rows.
fn row_position_counts(
    source: &PoseSource,
    sets: &[(&str, usize)],
) -> Result<PositionCounts, ReportError> {
    let cols = [
        pcol::ROBOT,
        pcol::POSE_SET,
        pcol::X,
        pcol::Y,
        pcol::Z,
        pcol::METHOD,
        pcol::ADMISSIBLE,
    ]
    .map(String::from)
    .to_vec();
    let df = source.read(cols, &[])?;
    let p = source.files()[0].as_path();
    let (robot, set, method) = (
        strs(&df, pcol::ROBOT, p)?,
        strs(&df, pcol::POSE_SET, p)?,
        strs(&df, pcol::METHOD, p)?,
    );
    let (x, y, z) = (
        floats(&df, pcol::X, p)?,
        floats(&df, pcol::Y, p)?,
        floats(&df, pcol::Z, p)?,
    );
    let admissible = bools(&df, pcol::ADMISSIBLE, p)?;
    let mut groups: PositionCounts = BTreeMap::new();
    for i in 0..df.height() {
        if !sets.iter().any(|(s, _)| *s == set[i]) {
            continue;
        }
        let key = [x[i].to_bits(), y[i].to_bits(), z[i].to_bits()];
        let entry = groups
            .entry((robot[i].clone(), set[i].clone()))
            .or_default()
            .entry(method[i].clone())
            .or_default()
            .entry(key)
            .or_default();
        entry.0 += usize::from(admissible.get(i).unwrap_or(false));
        entry.1 += 1;
    }
    Ok(groups)
}

/// [`PositionCounts`] of the orientation-grid pose sets `sets` from the compact file, read
/// wide: each pose's position is looked up once, then every method's bit of the row counted.
fn compact_position_counts(
    files: &[PathBuf],
    ids: &[String],
    sets: &[(&str, usize)],
) -> Result<PositionCounts, ReportError> {
    let mut cols: Vec<String> = [pcol::ROBOT, pcol::POSE_SET, pcol::X, pcol::Y, pcol::Z]
        .map(String::from)
        .to_vec();
    cols.extend(ids.iter().cloned());
    let df = read_poses(files, cols)?;
    let p = files[0].as_path();
    let fmt = |e: PolarsError| ReportError::Format {
        path: p.to_path_buf(),
        message: e.to_string(),
    };
    let (robot, set) = (strs(&df, pcol::ROBOT, p)?, strs(&df, pcol::POSE_SET, p)?);
    let (x, y, z) = (
        floats(&df, pcol::X, p)?,
        floats(&df, pcol::Y, p)?,
        floats(&df, pcol::Z, p)?,
    );
    let bits: Vec<BooleanChunked> = ids
        .iter()
        .map(|id| df.column(id).and_then(|c| c.bool().cloned()).map_err(fmt))
        .collect::<Result<_, _>>()?;
    // (robot, set) → (position → index, per method per position (admissible, rows)).
    type Dense = (HashMap<[u64; 3], usize>, Vec<Vec<(usize, usize)>>);
    let mut dense: BTreeMap<(String, String), Dense> = BTreeMap::new();
    for i in 0..df.height() {
        if !sets.iter().any(|(s, _)| *s == set[i]) {
            continue;
        }
        let (positions, counts) = dense
            .entry((robot[i].clone(), set[i].clone()))
            .or_insert_with(|| (HashMap::new(), vec![Vec::new(); ids.len()]));
        let key = [x[i].to_bits(), y[i].to_bits(), z[i].to_bits()];
        let next = positions.len();
        let k = *positions.entry(key).or_insert(next);
        for (m, column) in bits.iter().enumerate() {
            if counts[m].len() <= k {
                counts[m].resize(k + 1, (0, 0));
            }
            counts[m][k].0 += usize::from(column.get(i).unwrap_or(false));
            counts[m][k].1 += 1;
        }
    }
    Ok(dense
        .into_iter()
        .map(|(group, (positions, counts))| {
            let by_method = ids
                .iter()
                .zip(counts)
                .map(|(id, per_position)| {
                    let by_position = positions
                        .iter()
                        .map(|(key, &k)| (*key, per_position[k]))
                        .collect();
                    (id.clone(), by_position)
                })
                .collect();
            (group, by_method)
        })
        .collect())
}

fn load_trajectories(
    files: &[PathBuf],
    manifest: &Manifest,
) -> Result<Vec<TrajectoryTrace>, ReportError> {
    let sets: Vec<&str> = manifest
        .pose_sets
        .iter()
        .filter(|s| s.kind == "trajectory")
        .map(|s| s.name.as_str())
        .collect();
    if sets.is_empty() {
        return Ok(Vec::new());
    }
    let width = manifest.robots.iter().map(|r| r.cables).max().unwrap_or(0);
    let mut cols = [
        pcol::ROBOT,
        pcol::POSE_SET,
        pcol::POSE_ID,
        pcol::T,
        pcol::METHOD,
        pcol::ADMISSIBLE,
    ]
    .map(String::from)
    .to_vec();
    cols.extend((1..=width).map(pcol::tension));
    let df = read_poses(files, cols)?;
    let path = files[0].as_path();
    let p = path;
    let (robot, set, method) = (
        strs(&df, pcol::ROBOT, p)?,
        strs(&df, pcol::POSE_SET, p)?,
        strs(&df, pcol::METHOD, p)?,
    );
    let (pose, t) = (floats(&df, pcol::POSE_ID, p)?, floats(&df, pcol::T, p)?);
    let tensions: Vec<Vec<f64>> = (1..=width)
        .map(|c| floats(&df, &pcol::tension(c), p))
        .collect::<Result<_, _>>()?;
    let admissible = bools(&df, pcol::ADMISSIBLE, p)?;
    // (robot, set) → (pose id, method, row)
    let mut rows: BTreeMap<(String, String), Vec<TraceRow>> = BTreeMap::new();
    for i in 0..df.height() {
        if sets.contains(&set[i].as_str()) {
            rows.entry((robot[i].clone(), set[i].clone()))
                .or_default()
                .push((pose[i] as u64, method[i].clone(), i));
        }
    }
    let order: Vec<&str> = manifest.methods.iter().map(|m| m.id.as_str()).collect();
    let mut out = Vec::new();
    let columns = TraceColumns {
        t: &t,
        tensions: &tensions,
        admissible: &admissible,
    };
    for ((robot_id, set_name), mut list) in rows {
        list.sort_by_key(|r| r.0);
        let cables = manifest
            .robots
            .iter()
            .find(|r| r.id == robot_id)
            .map_or(width, |r| r.cables);
        let (t, methods) = columns.trace(&list, cables, &order);
        out.push(TrajectoryTrace {
            robot: robot_id,
            pose_set: set_name,
            cables,
            t,
            methods,
        });
    }
    Ok(out)
}

/// The columns of `poses.parquet` a tension-time trace is read from.
struct TraceColumns<'a> {
    t: &'a [f64],
    tensions: &'a [Vec<f64>],
    admissible: &'a BooleanChunked,
}

/// One method's trace: its id, its tensions (sample-major, `cables` per sample) and whether
/// each sample is admissible.
type MethodTrace = (String, Vec<f64>, Vec<bool>);

impl TraceColumns<'_> {
    /// The sample times of one trajectory's rows `list` (sorted by pose id) and each method's
    /// trace, methods in the plan's `order`.
    fn trace(
        &self,
        list: &[TraceRow],
        cables: usize,
        order: &[&str],
    ) -> (Vec<f64>, Vec<MethodTrace>) {
        let mut times: Vec<(u64, f64)> = list.iter().map(|r| (r.0, self.t[r.2])).collect();
        times.dedup_by_key(|r| r.0);
        let mut methods = Vec::new();
        for id in order {
            let mine: Vec<usize> = list.iter().filter(|r| r.1 == *id).map(|r| r.2).collect();
            if mine.is_empty() {
                continue;
            }
            let mut flat = Vec::with_capacity(mine.len() * cables);
            for &i in &mine {
                flat.extend((0..cables).map(|c| self.tensions[c][i]));
            }
            let adm = mine
                .iter()
                .map(|&i| self.admissible.get(i).unwrap_or(false))
                .collect();
            methods.push((id.to_string(), flat, adm));
        }
        (times.into_iter().map(|r| r.1).collect(), methods)
    }
}

/// The records of `dir/bench/*.json` in file-name order (none when the folder is absent); a
/// record that does not parse is an error naming its file.
pub fn load_bench(dir: &Path) -> Result<Vec<BenchRecord>, ReportError> {
    let folder = dir.join(BENCH_FOLDER);
    if !folder.is_dir() {
        return Ok(Vec::new());
    }
    let read_error = |path: &Path, message: String| ReportError::Read {
        path: path.to_path_buf(),
        message,
    };
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&folder)
        .map_err(|e| read_error(&folder, e.to_string()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|e| e == "json")
                && !p
                    .file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|path| {
            let text =
                std::fs::read_to_string(path).map_err(|e| read_error(path, e.to_string()))?;
            serde_json::from_str(&text).map_err(|e| ReportError::Format {
                path: path.clone(),
                message: format!("not a bench record: {e}"),
            })
        })
        .collect()
}

/// The summary columns a run with this manifest has: its families' parameters, its statuses and
/// its families' per-pose outputs.
fn summary_layout(manifest: &Manifest) -> Layout {
    let mut layout = Layout {
        statuses: manifest.statuses.clone(),
        ..Layout::default()
    };
    for family in &manifest.families {
        for p in &family.params {
            if !layout.params.iter().any(|(name, _)| *name == p.name) {
                layout.params.push((p.name.clone(), p.kind == "number"));
            }
        }
        for o in &family.outputs {
            if !layout.outputs.contains(&o.name) {
                layout.outputs.push(o.name.clone());
            }
        }
    }
    for o in &manifest.cable_outputs {
        if !layout.outputs.contains(&o.name) {
            layout.outputs.push(o.name.clone());
        }
    }
    layout
}

/// Reads `manifest.json` and `summary.parquet` only (checked against the manifest; nothing of
/// `poses.parquet` is read).
pub fn load_summary(dir: &Path) -> Result<(Manifest, Vec<SummaryRow>), ReportError> {
    read_summary(dir, false)
}

/// The manifest and the summary of `dir`; `with_poses` also checks `poses.parquet` against the
/// manifest.
fn read_summary(dir: &Path, with_poses: bool) -> Result<(Manifest, Vec<SummaryRow>), ReportError> {
    let manifest_path = dir.join(MANIFEST_FILE);
    let text = std::fs::read_to_string(&manifest_path).map_err(|e| ReportError::Read {
        path: manifest_path.clone(),
        message: e.to_string(),
    })?;
    let manifest: Manifest = serde_json::from_str(&text).map_err(|e| ReportError::Format {
        path: manifest_path.clone(),
        message: e.to_string(),
    })?;
    if let Some(shard) = &manifest.shard {
        return Err(ReportError::Format {
            path: manifest_path,
            message: format!(
                "this folder is shard {} of {} of a sharded run, not a whole result: merge the shards with `cablebench merge` on the folder holding shards/ and report that folder",
                shard.index, shard.count
            ),
        });
    }
    verify_files(dir, &manifest, with_poses)?;
    // Names become report file names: refuse any that could leave the report folder.
    let names = std::iter::once(manifest.experiment.as_str())
        .chain(manifest.pose_sets.iter().map(|s| s.name.as_str()));
    if let Some(bad) = names.into_iter().find(|n| !is_safe_name(n)) {
        return Err(ReportError::Format {
            path: manifest_path,
            message: format!(
                "`{}` is not a safe file name (letters, digits, `-`, `_`, `.`)",
                bad.chars().take(200).collect::<String>()
            ),
        });
    }
    let summary_path = dir.join(SUMMARY_FILE);
    let df = read_parquet(&summary_path, None)?;
    let summary =
        summary_rows(&summary_layout(&manifest), &df).map_err(|e| ReportError::Format {
            path: summary_path.clone(),
            message: e.to_string(),
        })?;
    if let Some(bad) = summary.iter().find(|r| !is_safe_name(&r.robot)) {
        return Err(ReportError::Format {
            path: summary_path.clone(),
            message: format!(
                "robot id `{}` is not a safe file name",
                bad.robot.chars().take(200).collect::<String>()
            ),
        });
    }
    Ok((manifest, summary))
}

/// Whether a manifest's file record is a per-pose file, `poses.parquet` or
/// `admissibility.parquet` (the run's, or a shard's): large, so it may be absent.
fn is_poses_file(name: &str) -> bool {
    [POSES_FILE, ADMISSIBILITY_FILE]
        .iter()
        .any(|f| name == *f || name.ends_with(&format!("/{f}")))
}

/// Refuses a folder whose files are not the ones its manifest vouches for (a run interrupted
/// while overwriting, or files of two runs mixed). `poses.parquet` may be absent (it is not
/// committed); present, it must match. Manifests written before files were recorded vouch for
/// nothing and are accepted as they are.
fn verify_files(dir: &Path, manifest: &Manifest, with_poses: bool) -> Result<(), ReportError> {
    let checked = manifest
        .files
        .iter()
        .filter(|r| with_poses || !is_poses_file(&r.name));
    for record in checked {
        let path = dir.join(&record.name);
        let Ok(meta) = std::fs::metadata(&path) else {
            if is_poses_file(&record.name) {
                continue;
            }
            return Err(ReportError::Format {
                path,
                message: "is missing, but the manifest lists it".into(),
            });
        };
        let mismatch = |what: String| {
            ReportError::Format {
            path: path.clone(),
            message: format!("does not match manifest.json ({what}): the folder holds files of different runs; rerun the experiment"),
        }
        };
        if meta.len() != record.bytes {
            return Err(mismatch(format!(
                "{} bytes, the manifest says {}",
                meta.len(),
                record.bytes
            )));
        }
        let mut file = std::fs::File::open(&path).map_err(|e| ReportError::Read {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let mut hasher = record.digest.hasher();
        let mut buffer = vec![0u8; 1 << 20];
        loop {
            let n = std::io::Read::read(&mut file, &mut buffer).map_err(|e| ReportError::Read {
                path: path.clone(),
                message: e.to_string(),
            })?;
            if n == 0 {
                break;
            }
            hasher.update(&buffer[..n]);
        }
        if hasher.finalize() != record.digest {
            return Err(mismatch(format!(
                "its {} differs",
                record.digest.algorithm()
            )));
        }
    }
    Ok(())
}

/// One pose × method of a slice: x, y, method id, admissible, the loaded outputs (NaN where
/// null).
type SliceRow = (f64, f64, String, bool, Vec<f64>);

fn load_slices(
    source: &PoseSource,
    sets: &[(String, f64)],
    workspace: &str,
    outputs: &[String],
) -> Result<Vec<SliceData>, ReportError> {
    let mut cols = [
        pcol::ROBOT,
        pcol::POSE_SET,
        pcol::X,
        pcol::Y,
        pcol::METHOD,
        pcol::ADMISSIBLE,
    ]
    .map(String::from)
    .to_vec();
    cols.extend(outputs.iter().cloned());
    let names: Vec<&str> = sets.iter().map(|s| s.0.as_str()).collect();
    let df = source.read(cols, &names)?;
    let path = source.files()[0].as_path();
    let fmt = |m: String| ReportError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let text = |name: &str| -> Result<StringChunked, ReportError> {
        let c = df.column(name).map_err(|e| fmt(e.to_string()))?;
        Ok(c.str().map_err(|e| fmt(e.to_string()))?.clone())
    };
    let number = |name: &str| -> Result<Float64Chunked, ReportError> {
        let c = df.column(name).map_err(|e| fmt(e.to_string()))?;
        Ok(c.f64().map_err(|e| fmt(e.to_string()))?.clone())
    };
    let (pose_set, robot, method) = (
        text(pcol::POSE_SET)?,
        text(pcol::ROBOT)?,
        text(pcol::METHOD)?,
    );
    let (x, y) = (number(pcol::X)?, number(pcol::Y)?);
    let adm = df
        .column(pcol::ADMISSIBLE)
        .map_err(|e| fmt(e.to_string()))?
        .bool()
        .map_err(|e| fmt(e.to_string()))?
        .clone();
    let output_columns: Vec<Float64Chunked> = outputs
        .iter()
        .map(|o| number(o))
        .collect::<Result<_, _>>()?;
    // (robot, set) → rows of (x, y, method, admissible, outputs)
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
                output_columns
                    .iter()
                    .map(|c| c.get(i).unwrap_or(f64::NAN))
                    .collect(),
            ));
    }
    let mut out = Vec::new();
    for ((robot, name), rows) in grouped {
        let z = sets
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(f64::NAN, |s| s.1);
        out.push(grid_slice(robot, name, z, rows, workspace, outputs));
    }
    Ok(out)
}

/// One slice's rows placed on its x-y grid (coordinates matched to 1e-9).
fn grid_slice(
    robot: String,
    name: String,
    z: f64,
    rows: Vec<SliceRow>,
    workspace: &str,
    outputs: &[String],
) -> SliceData {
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
    let mut values: BTreeMap<String, BTreeMap<String, Vec<f64>>> = BTreeMap::new();
    for (xv, yv, m, a, v) in rows {
        let (Some(ix), Some(iy)) = (index(xv, &xs), index(yv, &ys)) else {
            continue;
        };
        let cell = iy * xs.len() + ix;
        if m == workspace {
            inside[cell] = a;
            continue;
        }
        for (name, value) in outputs.iter().zip(v) {
            // Only the outputs a method has: a column is null on other families' rows.
            if value.is_finite() {
                values
                    .entry(m.clone())
                    .or_default()
                    .entry(name.clone())
                    .or_insert_with(|| vec![f64::NAN; cells])[cell] = value;
            }
        }
        admissible.entry(m).or_insert_with(|| vec![false; cells])[cell] = a;
    }
    SliceData {
        name,
        robot,
        z,
        xs,
        ys,
        inside,
        admissible,
        values,
    }
}

#[cfg(test)]
mod tests {
    use super::BoxWorkspace;

    fn cube(n: usize, inside: impl Fn(usize, usize, usize) -> bool) -> BoxWorkspace {
        let axis: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut cells = Vec::new();
        for x in 0..n {
            for y in 0..n {
                for z in 0..n {
                    cells.push(inside(x, y, z));
                }
            }
        }
        BoxWorkspace {
            robot: "r".into(),
            pose_set: "s".into(),
            xs: axis.clone(),
            ys: axis.clone(),
            zs: axis,
            inside: cells,
        }
    }

    /// A 3 × 3 × 3 block in a 5 × 5 × 5 grid is bounded by its 26 outer cells; a workspace
    /// filling the grid, or cut by its faces only, has no boundary inside it.
    #[test]
    fn the_boundary_is_the_inside_cells_next_to_an_outside_cell() {
        let block = cube(5, |x, y, z| {
            (1..4).contains(&x) && (1..4).contains(&y) && (1..4).contains(&z)
        });
        let boundary = block.boundary();
        assert_eq!(boundary.len(), 26);
        assert!(!boundary.contains(&[2.0, 2.0, 2.0]));
        assert!(cube(4, |_, _, _| true).boundary().is_empty());
        // The lower half: bounded only by the plane z = 2 above it.
        let half = cube(4, |_, _, z| z < 2);
        let boundary = half.boundary();
        assert_eq!(boundary.len(), 16);
        assert!(boundary.iter().all(|p| p[2] == 1.0));
    }
}
