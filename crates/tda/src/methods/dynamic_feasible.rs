//! The dynamic-feasible workspace: Gagliardini, Gouttefarde & Caro, "Determination of a
//! dynamic feasible workspace for cable-driven parallel robots", *Advances in Robot
//! Kinematics* (ARK 2016), Springer 2018 (also CASPR's dynamic workspace condition).
//!
//! A pose is in it iff every platform acceleration of a given set can be produced with
//! admissible tensions while the platform turns at a given angular velocity ω:
//!
//! ```text
//!     for every (a, α) in A :   ∃ f,  f_min ≤ f ≤ f_max,   W f = w_s + M(x) [a; α] + C(x, ω)
//! ```
//!
//! with `w_s` the static required wrench (gravity and the external wrench), and `M(x)`, `C(x, ω)`
//! the platform's spatial inertia about P and its velocity wrench
//! (`cablebench_model::PoseDynamics`). `A` is the box `|a_k| ≤ h_k`, `|α_k| ≤ h_{3+k}` of the
//! `acceleration` parameter. The required wrench is affine in the acceleration, so the required
//! set is the image of the box, a zonotope whose vertices are among the images of the box's
//! vertices (one per sign pattern of the non-zero half-widths, at most 64); the feasible
//! wrenches form a convex set, so the pose is inside iff each of those images is feasible,
//! which the wrench-feasible family's exact test decides vertex by vertex. With a zero box and
//! ω = 0 this is the static workspace (the test suite checks it pose by pose).
//!
//! Units: linear accelerations in the robot's length unit per s², angular ones in rad/s², ω in
//! rad/s; the robot's `inertia` gives mass × acceleration in its force unit. A robot without
//! inertia data does not support the family. A workspace analysis: rows carry no tensions;
//! `admissible` is membership, and iterations count the work of the vertex tests.

use super::wrench_feasible::all_feasible;
use crate::method::{
    other_solver, resolve_params, solver_param, FamilyRole, FamilySpec, IdStyle, MethodFamily,
    MethodMeta, OutputInfo, ParamError, ParamInfo, ParamKind, ParamMap, ParamValue, PoseData,
};
use crate::wrench_set::zonotope_vertices;
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::{DVector, Vector3, Vector6};

/// The `dynamic-feasible` family.
pub struct DynamicFeasibleFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "dynamic-feasible",
    title: "dynamic-feasible workspace",
    summary: "can every platform acceleration of a box be produced with f_min <= f <= f_max (M(x) a + C(x, w) added to the static wrench)? Needs the robot's inertia",
    params: &[
        ParamInfo {
            name: "acceleration",
            summary: "the half-widths [ax, ay, az, alpha_x, alpha_y, alpha_z] (>= 0) of the box of accelerations about zero: length/s^2 and rad/s^2",
            kind: ParamKind::Numbers,
            default: None,
            id_style: IdStyle::NameValue,
            examples: &["[1, 1, 1, 0, 0, 0]"],
        },
        ParamInfo {
            name: "angular_velocity",
            summary: "the platform's angular velocity [wx, wy, wz] in rad/s (zero: at rest)",
            kind: ParamKind::Numbers,
            default: Some("zero"),
            id_style: IdStyle::NameValueUnlessDefault,
            examples: &[],
        },
        solver_param("auto: polygon (8 cables) or exact simplex per vertex; general: a Clarabel LP per vertex"),
    ],
    role: FamilyRole::Workspace,
    sweep: None,
    cost: None,
    outputs: &[OutputInfo {
        name: "feasible_acceleration_vertices",
        unit: "count",
        summary: "vertices of the acceleration box whose wrench was found feasible before the first that is not (all of them inside the workspace); null when the pose has no wrench matrix",
    }],
};

impl MethodFamily for DynamicFeasibleFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        let bad = |name: &'static str, message: String| ParamError::BadValue {
            family: SPEC.name,
            name,
            message,
        };
        let half_widths = match values.value("acceleration") {
            ParamValue::Numbers(h) if h.len() == 6 => h.clone(),
            other => {
                return Err(bad(
                    "acceleration",
                    format!("`{other}` is not a list of six half-widths [ax, ay, az, alpha_x, alpha_y, alpha_z]"),
                ))
            }
        };
        if let Some(h) = half_widths.iter().find(|h| !(h.is_finite() && **h >= 0.0)) {
            return Err(bad(
                "acceleration",
                format!("half-width {h} is not a finite number >= 0"),
            ));
        }
        let omega = match values.value("angular_velocity") {
            ParamValue::Numbers(w) if w.len() == 3 && w.iter().all(|v| v.is_finite()) => {
                Vector3::new(w[0], w[1], w[2])
            }
            ParamValue::Text(t) if t == "zero" => Vector3::zeros(),
            other => {
                return Err(bad(
                    "angular_velocity",
                    format!("`{other}` is not three finite components [wx, wy, wz] (rad/s)"),
                ))
            }
        };
        let general = values.word("solver") == "general";
        Ok(Box::new(DynamicFeasible {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            half_widths: Vector6::from_column_slice(&half_widths),
            omega,
            general,
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        ["auto", "general"]
            .into_iter()
            .map(|v| {
                ParamMap::from([
                    ("solver".to_string(), ParamValue::Text(v.into())),
                    (
                        "acceleration".to_string(),
                        ParamValue::Numbers(vec![1.0, 1.0, 2.0, 0.5, 0.5, 0.5]),
                    ),
                ])
            })
            .collect()
    }

    fn counterpart(&self, params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        other_solver(SPEC.name, params)
    }
}

/// One variant: a box of accelerations at one angular velocity.
#[derive(Debug, Clone)]
pub struct DynamicFeasible {
    meta: MethodMeta,
    half_widths: Vector6<f64>,
    omega: Vector3<f64>,
    general: bool,
}

impl DynamicFeasible {
    /// The required wrenches of the box's vertices at this pose (the module's equation): the
    /// centre `w_s + C(x, ω)` and one generator per non-zero half-width, column k of `M(x)`
    /// times it.
    fn required_vertices(&self, problem: &Problem) -> Option<Vec<Vector6<f64>>> {
        let (dynamics, _) = problem.dynamics()?;
        let centre = problem.wrench + dynamics.velocity_wrench(&self.omega);
        let generators: Vec<Vector6<f64>> = (0..6)
            .filter(|&k| self.half_widths[k] > 0.0)
            .map(|k| dynamics.mass_matrix().column(k) * self.half_widths[k])
            .collect();
        Some(zonotope_vertices(&centre, &generators))
    }
}

impl TensionDistribution for DynamicFeasible {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        format!(
            "is W f = w_s + M(x) a + C(x, w) feasible for every vertex of the acceleration box ({} path)?",
            if self.general { "Clarabel" } else { "auto" }
        )
    }

    fn guarantees(&self) -> Constraint {
        Constraint::None
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables >= 6 {
            Ok(())
        } else {
            Err(format!("{cables} cables cannot balance a 6-D wrench"))
        }
    }

    fn pose_data(&self) -> PoseData {
        PoseData {
            dynamics: true,
            ..PoseData::default()
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        match self.required_vertices(problem) {
            Some(vertices) => {
                let mut s = all_feasible(problem, &vertices, self.general);
                // The pose's dynamics were computed before any method ran: their time is this
                // method's own.
                s.reused_ns = problem.dynamics().map_or(0, |(_, ns)| ns);
                s
            }
            // The caller attached no dynamics (a robot without inertia data): no verdict.
            None => Solution::failed(problem.cable_count(), Status::Unsupported, 0),
        }
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}
