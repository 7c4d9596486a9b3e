//! The interference-free workspace: the poses where no two cables touch, no cable enters the
//! platform's body, and neither a cable nor the body meets a box of the environment.
//! Cable–cable interference as the shortest distance between straight cable segments
//! (Perreault, Cardou, Gosselin & Otis, "Geometric determination of the interference-free
//! constant-orientation workspace of parallel cable-driven mechanisms", *ASME Journal of
//! Mechanisms and Robotics* 2(3), 2010; CASPR's `interference_free_mindistance_cable_cable`),
//! with segments ending at the swivel pulleys' exit points; cable–platform interference at the
//! attachment points (Pott, *Cable-Driven Parallel Robots: Theory and Application*, Springer
//! 2018, collision of the cable with the platform's faces).
//!
//! A pose is inside iff
//!
//! ```text
//!     min_{i<j} d(L_i, L_j) > c ,   min_i θ_i ≥ 0 ,   min_{i,k} d(L_i, B_k) > c ,   min_k d(P, B_k) > c
//! ```
//!
//! with `L_i` cable i's segment, `d` the Euclidean distance between closed sets, `c` the
//! `clearance` parameter (the cable diameter plus a margin, say), `θ_i` the angle by which cable
//! i leaves the platform body at its attachment (negative when it enters the body;
//! `cablebench_model::interference::InterferenceModel`), `B_k` the environment's boxes and `P`
//! the platform body at the pose (its distance to a box by the Gilbert–Johnson–Keerthi
//! iteration, `cablebench_model::convex_distance`, tested against separating-axis and
//! segment bounds in the model's `tests/body_clearance.rs`). A
//! term whose data the robot lacks (no body, no obstacle) is left out; distances within 1e-9
//! (length unit) of `c` count as touching, angles within 1e-9 rad of 0 as grazing; pairs of cables that
//! share an endpoint by design are left out of the first. The measures are the model's
//! (`cablebench_model::interference`, tested there against sampling of the segments and a
//! hand-built crossing); this family applies the clearance and reports them.
//!
//! A workspace analysis: rows carry no tensions; `admissible` is membership.

use crate::method::{
    resolve_params, FamilyRole, FamilySpec, IdStyle, MethodFamily, MethodMeta, OutputInfo,
    ParamError, ParamInfo, ParamKind, ParamMap, ParamValue, PoseData,
};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::DVector;

/// The `interference-free` family.
pub struct InterferenceFreeFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "interference-free",
    title: "interference-free workspace",
    summary: "do the cables clear each other and the environment, and the platform body the environment, by more than `clearance`, and the cables leave the body without entering it?",
    params: &[ParamInfo {
        name: "clearance",
        summary: "the smallest distance allowed between two cables, between a cable and an obstacle, and between the platform body and an obstacle (length, >= 0; e.g. the cable diameter)",
        kind: ParamKind::Number,
        default: Some("0"),
        id_style: IdStyle::NameValueUnlessDefault,
        examples: &[],
    }],
    role: FamilyRole::Workspace,
    sweep: None,
    cost: None,
    outputs: &[
        OutputInfo {
            name: "cable_clearance",
            unit: "length",
            summary: "the shortest distance between two cables (pairs sharing an endpoint left out); null when no pair is left or the pose has none",
        },
        OutputInfo {
            name: "cable_clearance_first",
            unit: "cable",
            summary: "the first cable (1-based) of the pair at that distance",
        },
        OutputInfo {
            name: "cable_clearance_second",
            unit: "cable",
            summary: "the second cable (1-based) of the pair at that distance",
        },
        OutputInfo {
            name: "platform_angle",
            unit: "deg",
            summary: "the smallest angle by which a cable leaves the platform body at its attachment (negative: it enters the body); null without a platform body",
        },
        OutputInfo {
            name: "platform_angle_cable",
            unit: "cable",
            summary: "the cable (1-based) at that angle",
        },
        OutputInfo {
            name: "environment_clearance",
            unit: "length",
            summary: "the shortest distance between a cable and a box of the environment (0 when one crosses a box); null without obstacles",
        },
        OutputInfo {
            name: "environment_cable",
            unit: "cable",
            summary: "the cable (1-based) at that distance",
        },
        OutputInfo {
            name: "body_clearance",
            unit: "length",
            summary: "the shortest distance between the platform body and a box of the environment (0 when they meet); null without a body or obstacles",
        },
        OutputInfo {
            name: "body_clearance_obstacle",
            unit: "obstacle",
            summary: "the obstacle (1-based, in the robot's order) at that distance",
        },
    ],
};

impl MethodFamily for InterferenceFreeFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        let clearance = values.number("clearance");
        let clearance = match clearance {
            Some(c) if c.is_finite() && c >= 0.0 => c,
            _ => {
                return Err(ParamError::BadValue {
                    family: SPEC.name,
                    name: "clearance",
                    message: format!(
                        "`{}` is not a distance: the clearance is a finite number >= 0",
                        values.value("clearance")
                    ),
                })
            }
        };
        Ok(Box::new(InterferenceFree {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            clearance,
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        [0.0, 0.05]
            .into_iter()
            .map(|c| ParamMap::from([("clearance".to_string(), ParamValue::Number(c))]))
            .collect()
    }
}

/// One variant: the test at one clearance.
#[derive(Debug, Clone)]
pub struct InterferenceFree {
    meta: MethodMeta,
    clearance: f64,
}

/// The tolerance on the platform angle (radians): a cable grazing a face does not enter.
const GRAZING: f64 = 1e-9;

/// Distances within this of the clearance (length unit) count as touching: two crossing
/// segments are at a distance of rounding, not zero.
const TOUCHING: f64 = 1e-9;

impl TensionDistribution for InterferenceFree {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        format!(
            "min cable-cable, cable-obstacle and body-obstacle distance > {}, no cable entering the platform body",
            self.clearance
        )
    }

    fn guarantees(&self) -> Constraint {
        Constraint::None
    }

    fn supports(&self, _cables: usize) -> Result<(), String> {
        Ok(())
    }

    fn pose_data(&self) -> PoseData {
        PoseData {
            interference: true,
            ..PoseData::default()
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        let Some((m, cost_ns)) = problem.interference() else {
            // The caller did not compute the measures (it reads `pose_data`): no verdict.
            return Solution::failed(n, Status::Unsupported, 0);
        };
        let number = |k: usize| (k + 1) as f64;
        let mut inside = true;
        let mut outputs = vec![f64::NAN; SPEC.outputs.len()];
        if let Some(c) = m.cables {
            inside &= c.distance > self.clearance + TOUCHING;
            outputs[0] = c.distance;
            outputs[1] = number(c.cables.0);
            outputs[2] = number(c.cables.1);
        }
        if let Some(p) = m.platform {
            inside &= p.angle >= -GRAZING;
            outputs[3] = p.angle.to_degrees();
            outputs[4] = number(p.cable);
        }
        if let Some(e) = m.environment {
            inside &= e.distance > self.clearance + TOUCHING;
            outputs[5] = e.distance;
            outputs[6] = number(e.cable);
        }
        if let Some(b) = m.body_environment {
            inside &= b.distance > self.clearance + TOUCHING;
            outputs[7] = b.distance;
            outputs[8] = number(b.obstacle);
        }
        let status = if inside {
            Status::Solved
        } else {
            Status::Infeasible
        };
        let mut s = Solution::failed(n, status, 0);
        s.outputs = outputs;
        // The measures were computed for this pose before any method ran: their time is this
        // method's own.
        s.reused_ns = cost_ns;
        s
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}
