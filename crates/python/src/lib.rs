//! The native half of the Python package `cablebench` (`python/cablebench/__init__.py` is
//! the other): a robot read from its YAML file, its wrench matrix, the static-workspace test
//! and any registered method at one pose or at many in parallel, each built and judged by the
//! other crates exactly as a run builds and judges a row. No logic of its own: a pose's
//! problem is the runner's (W, the required wrench, the robot's limits, the default tolerance
//! and settings), and a row's status and admissibility are [`cablebench_tda::judge`]'s.
//!
//! Arrays cross as little-endian `f64` bytes (NumPy's `frombuffer` on the Python side), so the
//! package needs only the stable ABI (abi3) and no NumPy headers.

use cablebench_model::{required_wrench, wrench_matrix, Pose, Robot as ModelRobot, Vector3};
use cablebench_tda::{
    build_method, judge, static_workspace, FeasibilityPath, ParamMap, ParamValue, PoseData,
    Problem, Settings, Status, TensionDistribution, DEFAULT_TOLERANCE,
};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::Instant;

create_exception!(
    _native,
    CablebenchError,
    PyValueError,
    "Bad input to cablebench: a robot file, a pose, a method or its parameters (the message is the command line's)."
);

fn error(message: impl std::fmt::Display) -> PyErr {
    CablebenchError::new_err(message.to_string())
}

/// A robot read from its YAML file, with every check an experiment makes.
#[pyclass(frozen, module = "cablebench._native")]
struct Robot {
    robot: ModelRobot,
}

/// One pose's answer: tensions, status, iterations, own time (ns), admissibility.
type Answer = (Vec<f64>, Status, u32, u64, bool);

/// `[x, y, z, roll, pitch, yaw]` (radians, Z-Y-X) as a pose.
fn pose_of(values: &[f64]) -> PyResult<Pose> {
    if values.len() != 6 {
        return Err(error(format!(
            "a pose is 6 numbers (x, y, z, roll, pitch, yaw in radians), not {}",
            values.len()
        )));
    }
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(error(format!(
            "pose component {k} is {}, not a finite number",
            values[k]
        )));
    }
    let p = Vector3::new(values[0], values[1], values[2]);
    Ok(Pose::from_rpy(p, values[3], values[4], values[5]))
}

/// Keyword parameters as an experiment file gives them.
fn params_of(params: Option<&Bound<'_, PyDict>>) -> PyResult<ParamMap> {
    let mut map = ParamMap::new();
    for (key, value) in params.into_iter().flat_map(|d| d.iter()) {
        let key: String = key.extract()?;
        let value = if let Ok(b) = value.extract::<bool>() {
            ParamValue::Text(b.to_string())
        } else if let Ok(v) = value.extract::<f64>() {
            ParamValue::Number(v)
        } else if let Ok(t) = value.extract::<String>() {
            ParamValue::Text(t)
        } else if let Ok(list) = value.extract::<Vec<f64>>() {
            ParamValue::Numbers(list)
        } else {
            return Err(error(format!(
                "parameter `{key}` is a number, a word or a list of numbers"
            )));
        };
        map.insert(key, value);
    }
    Ok(map)
}

impl Robot {
    /// The problem of `pose`, as the runner builds it.
    fn problem(&self, pose: &Pose) -> Result<Problem, String> {
        let robot = &self.robot;
        let w = wrench_matrix(robot, pose).map_err(|e| e.to_string())?;
        Problem::with_settings(
            w,
            required_wrench(robot, pose),
            robot.tension_min(),
            robot.tension_max(),
            DEFAULT_TOLERANCE,
            Settings::default(),
        )
        .map(Problem::with_shared_results)
        .map_err(|e| e.to_string())
    }

    /// The method `family` with `params`, checked to run on this robot from a pose alone.
    fn method(
        &self,
        family: &str,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Box<dyn TensionDistribution>> {
        let method = build_method(family, &params_of(params)?).map_err(error)?;
        cablebench_tda::runs_on(method.as_ref(), &self.robot).map_err(error)?;
        if method.pose_data() != PoseData::default() {
            return Err(error(format!(
                "`{}` reads per-pose data beyond W (interference or dynamics): run it in an experiment",
                method.id()
            )));
        }
        Ok(method)
    }

    /// One pose solved and judged; an invalid pose is an `Err` with the model's message.
    fn answer(&self, method: &dyn TensionDistribution, pose: &Pose) -> Result<Answer, String> {
        let problem = self.problem(pose)?;
        let built_before = problem.nullspace_build_ns();
        let start = Instant::now();
        let mut s = method.solve(&problem);
        let ns = problem.own_time_ns(start.elapsed().as_nanos() as u64, &s, built_before);
        let quality = judge(method, &problem, &mut s);
        Ok((
            s.tensions.iter().copied().collect(),
            s.status,
            s.iterations,
            ns,
            quality.admissible,
        ))
    }
}

#[pymethods]
impl Robot {
    /// Reads a robot file (the format of `experiments/robots/`).
    #[staticmethod]
    fn from_yaml(path: PathBuf) -> PyResult<Robot> {
        let robot = cablebench_experiment::load_robot(&path).map_err(error)?;
        Ok(Robot { robot })
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.robot.name().to_string()
    }

    /// Its number of cables.
    #[getter]
    fn cables(&self) -> usize {
        self.robot.cable_count()
    }

    /// Its lower and upper tension limits.
    fn tension_limits(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.robot.tension_min().to_vec(),
            self.robot.tension_max().to_vec(),
        )
    }

    /// The 6 × n wrench matrix at `pose`, row-major.
    fn wrench_matrix(&self, pose: Vec<f64>) -> PyResult<Vec<f64>> {
        let w = wrench_matrix(&self.robot, &pose_of(&pose)?).map_err(error)?;
        let n = self.robot.cable_count();
        Ok((0..6)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|(r, c)| w[(r, c)])
            .collect())
    }

    /// The wrench the cables must produce at `pose` (gravity and the external wrench).
    fn required_wrench(&self, pose: Vec<f64>) -> PyResult<Vec<f64>> {
        Ok(required_wrench(&self.robot, &pose_of(&pose)?)
            .iter()
            .copied()
            .collect())
    }

    /// Whether some tensions within the limits hold `pose` (the static workspace, Eq. 9).
    fn static_feasible(&self, pose: Vec<f64>) -> PyResult<bool> {
        let problem = self.problem(&pose_of(&pose)?).map_err(error)?;
        Ok(static_workspace(&problem, FeasibilityPath::Auto).status == Status::Solved)
    }

    /// One pose with method `family` and `params`: (tensions, status, iterations, ns,
    /// admissible).
    #[pyo3(signature = (pose, family, params=None))]
    fn solve(
        &self,
        pose: Vec<f64>,
        family: &str,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<(Vec<f64>, &'static str, u32, u64, bool)> {
        let pose = pose_of(&pose)?;
        let method = self.method(family, params)?;
        let (f, status, iterations, ns, admissible) =
            self.answer(method.as_ref(), &pose).map_err(error)?;
        Ok((f, status.as_str(), iterations, ns, admissible))
    }

    /// `count` poses (6 little-endian f64 each, in `poses`) solved in parallel without the
    /// GIL: tensions (count × n f64), status indices into `statuses()` (u8; an invalid pose
    /// gets the index `len(statuses())`), iterations (u32), ns (u64) and admissibility (u8),
    /// each as little-endian bytes.
    #[pyo3(signature = (poses, family, params=None))]
    fn solve_many<'py>(
        &self,
        py: Python<'py>,
        poses: &[u8],
        family: &str,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Vec<Bound<'py, PyBytes>>> {
        if !poses.len().is_multiple_of(48) {
            return Err(error("poses are 6 float64 numbers each"));
        }
        let values: Vec<f64> = poses
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect();
        let poses = values
            .chunks_exact(6)
            .map(pose_of)
            .collect::<PyResult<Vec<Pose>>>()?;
        let method = self.method(family, params)?;
        let n = self.robot.cable_count();
        let answers: Vec<Option<Answer>> = py.detach(|| {
            poses
                .par_iter()
                .map(|pose| self.answer(method.as_ref(), pose).ok())
                .collect()
        });
        let (mut f, mut codes, mut its, mut ns, mut ok) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for answer in &answers {
            let (tensions, code, iterations, time, admissible) = match answer {
                Some((t, s, i, time, a)) => (t.clone(), status_index(*s), *i, *time, *a),
                None => (vec![f64::NAN; n], Status::ALL.len() as u8, 0, 0, false),
            };
            tensions
                .iter()
                .for_each(|v| f.extend_from_slice(&v.to_le_bytes()));
            codes.push(code);
            its.extend_from_slice(&iterations.to_le_bytes());
            ns.extend_from_slice(&time.to_le_bytes());
            ok.push(u8::from(admissible));
        }
        Ok([f, codes, its, ns, ok]
            .iter()
            .map(|b| PyBytes::new(py, b))
            .collect())
    }
}

fn status_index(status: Status) -> u8 {
    Status::ALL
        .iter()
        .position(|&s| s == status)
        .expect("ALL lists every status") as u8
}

/// The status names, in the order of `solve_many`'s indices.
#[pyfunction]
fn statuses() -> Vec<&'static str> {
    Status::ALL.iter().map(|s| s.as_str()).collect()
}

/// The method families an experiment may list.
#[pyfunction]
fn families() -> Vec<&'static str> {
    cablebench_tda::REGISTRY
        .iter()
        .filter(|f| !f.always_runs())
        .map(|f| f.name())
        .collect()
}

/// The module `cablebench._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_function(wrap_pyfunction!(statuses, m)?)?;
    m.add_function(wrap_pyfunction!(families, m)?)?;
    m.add("CablebenchError", m.py().get_type::<CablebenchError>())?;
    Ok(())
}
