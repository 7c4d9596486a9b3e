//! The capacity margin: Guay, Cardou, Cruz-Ruiz & Caro, "Measuring how well a structure supports
//! varying external wrenches", *New Advances in Mechanisms, Transmissions and Applications*
//! (MeTrApp 2013), Springer 2014; with the facets of the available wrench set by hyperplane
//! shifting, Bouchard, Gosselin & Moore, "On the ability of a cable-driven robot to generate a
//! prescribed set of wrenches", *ASME Journal of Mechanisms and Robotics* 2(1), 2010.
//!
//! The available wrench set `A = {W f : f_min ≤ f ≤ f_max}` is a zonotope: `W f_min` plus the
//! segments `[0, Δf_i] w_i` (`w_i` the columns of W, `Δf = f_max − f_min`). For W of rank 6 each
//! facet is parallel to 5 linearly independent columns, so its unit normal `c` is orthogonal to
//! them (the unit vector orthogonal to the 5 columns), and the support of A along ±c is
//!
//! ```text
//!     h(c) = cᵀ W f_min + Σ_i max(0, cᵀ w_i) Δf_i .
//! ```
//!
//! `A = ∩ {x : cᵀ x ≤ h(c)}` over those normals. The capacity margin of the required wrench set
//! R (its vertices `w_v`: what `W f` must equal) is `s = min over facets and vertices of
//! h(c) − cᵀ w_v`: positive when R is strictly inside A (the pose is in the wrench-feasible
//! workspace), negative outside, its magnitude the distance (in the wrench space, forces and
//! moments in the robot's units) by which R could move before a vertex leaves A. Exact (no
//! iteration), any n ≥ 7: `C(n, 5)` normals (56 for 8 cables, 792 for 12). A workspace analysis:
//! `solved` where s > 0, `infeasible` where s ≤ 0; s is the output `capacity_margin`. The test
//! suite checks that its sign is the `wrench-feasible` verdict pose by pose on robots of 7, 8,
//! 10 and 12 cables, away from ties (|s| below 1e-5, where the tolerance of the feasibility test
//! decides).

use crate::method::{
    resolve_params, FamilyRole, FamilySpec, MethodFamily, MethodMeta, OutputInfo, ParamError,
    ParamMap,
};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::{DVector, SMatrix, Vector6};

/// The `capacity-margin` family (no parameters).
pub struct CapacityMarginFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "capacity-margin",
    title: "capacity margin",
    summary: "signed distance from the required wrench set to the boundary of the available wrench set (hyperplane shifting); inside where positive",
    params: &[],
    role: FamilyRole::Workspace,
    sweep: None,
    outputs: &[OutputInfo {
        name: "capacity_margin",
        unit: "wrench",
        summary: "min over the facets of the available wrench set and the vertices of the required set of the signed distance to the facet (positive inside); null where W has rank < 6",
    }],
};

impl MethodFamily for CapacityMarginFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        Ok(Box::new(CapacityMargin {
            meta: MethodMeta::new(&SPEC, values),
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        vec![ParamMap::new()]
    }
}

/// The capacity-margin analysis.
#[derive(Debug, Clone)]
pub struct CapacityMargin {
    meta: MethodMeta,
}

/// The unit normal of the hyperplane spanned by 5 columns of W, `None` when they are linearly
/// dependent: an orthonormal basis of the columns by Gram–Schmidt (each projection done twice,
/// which keeps it orthogonal to rounding), then the unit vector the basis leaves out, from the
/// coordinate axis it covers least.
fn normal(columns: &SMatrix<f64, 6, 5>) -> Option<Vector6<f64>> {
    let mut q = [Vector6::zeros(); 5];
    for j in 0..5 {
        let original = columns.column(j).into_owned();
        let mut v = original;
        for _ in 0..2 {
            for k in 0..j {
                let d = q[k].dot(&v);
                v -= q[k] * d;
            }
        }
        let norm = v.norm();
        // Dependent on the previous columns (to 1e-10 of its length): no hyperplane.
        if norm <= 1e-10 * original.norm() {
            return None;
        }
        q[j] = v / norm;
    }
    let coverage = |i: usize| q.iter().map(|b| b[i] * b[i]).sum::<f64>();
    let axis = (0..6)
        .min_by(|&a, &b| coverage(a).total_cmp(&coverage(b)))
        .unwrap_or(0);
    let mut c = Vector6::zeros();
    c[axis] = 1.0;
    for _ in 0..2 {
        for b in &q {
            let d = b.dot(&c);
            c -= b * d;
        }
    }
    let norm = c.norm();
    (norm > 0.0).then(|| c / norm)
}

/// The capacity margin of `wrenches` at the pose of `problem`, `None` when no 5 columns are
/// independent (W of rank < 5).
pub fn capacity_margin(problem: &Problem, wrenches: &[Vector6<f64>]) -> Option<f64> {
    let n = problem.cable_count();
    if n < 5 {
        return None;
    }
    let w = &problem.w;
    let base: Vector6<f64> = w * &problem.f_min;
    let delta = &problem.f_max - &problem.f_min;
    let mut margin = f64::INFINITY;
    let mut facets = 0usize;
    let mut subset = [0usize, 1, 2, 3, 4];
    loop {
        let columns = SMatrix::<f64, 6, 5>::from_fn(|i, j| w[(i, subset[j])]);
        if let Some(c) = normal(&columns) {
            facets += 1;
            let (mut up, mut down) = (0.0, 0.0);
            for i in 0..n {
                let proj = c.dot(&w.column(i));
                if proj > 0.0 {
                    up += proj * delta[i];
                } else {
                    down -= proj * delta[i];
                }
            }
            let offset = c.dot(&base);
            // Support along c and along −c.
            let (h_plus, h_minus) = (offset + up, -offset + down);
            for v in wrenches {
                let cv = c.dot(v);
                margin = margin.min(h_plus - cv).min(h_minus + cv);
            }
        }
        // Next 5-subset of 0..n in lexicographic order.
        let mut k = 4;
        while subset[k] == n - 5 + k {
            if k == 0 {
                return (facets > 0).then_some(margin);
            }
            k -= 1;
        }
        subset[k] += 1;
        for j in k + 1..5 {
            subset[j] = subset[j - 1] + 1;
        }
    }
}

impl TensionDistribution for CapacityMargin {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        "signed distance from the required wrench set to the boundary of the available wrench set (hyperplane shifting)".into()
    }

    fn guarantees(&self) -> Constraint {
        Constraint::None
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables >= 7 {
            Ok(())
        } else {
            Err(format!(
                "the capacity margin needs a redundant robot (at least 7 cables), this one has {cables}"
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        let facets = (n * (n - 1) * (n - 2) * (n - 3) * (n - 4) / 120) as u32;
        if problem.nullspace().is_none() {
            let mut s = Solution::failed(n, Status::RankDeficient, 0);
            s.outputs = vec![f64::NAN];
            return s;
        }
        let Some(margin) = capacity_margin(problem, problem.wrench_set()) else {
            let mut s = Solution::failed(n, Status::RankDeficient, facets);
            s.outputs = vec![f64::NAN];
            return s;
        };
        let status = if margin > 0.0 {
            Status::Solved
        } else {
            Status::Infeasible
        };
        let mut s = Solution::failed(n, status, facets);
        s.outputs = vec![margin];
        s
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}
