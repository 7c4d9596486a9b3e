//! The capacity margin: Guay, Cardou, Cruz-Ruiz & Caro, "Measuring how well a structure supports
//! varying external wrenches", *New Advances in Mechanisms, Transmissions and Applications*
//! (MeTrApp 2013), Springer 2014; with the facets of the available wrench set by hyperplane
//! shifting, Bouchard, Gosselin & Moore, "On the ability of a cable-driven robot to generate a
//! prescribed set of wrenches", *ASME Journal of Mechanisms and Robotics* 2(1), 2010.
//!
//! The available wrench set `A = {W f : f_min ≤ f ≤ f_max}` is a zonotope: `W f_min` plus the
//! segments `[0, Δf_i] w_i` (`w_i` the columns of W, `Δf = f_max − f_min`). For W of rank 6 each
//! facet is parallel to 5 linearly independent columns (a set S), so its normal `c` is
//! orthogonal to them, and the support of A along c is
//!
//! ```text
//!     h(c) = cᵀ W f_min + Σ_i max(0, cᵀ w_i) Δf_i .
//! ```
//!
//! `A = ∩ {x : cᵀ x ≤ h(c)}` over those normals and their opposites. The capacity margin of the
//! required wrench set R (what `W f` must equal) is
//!
//! ```text
//!     s = min over facets of min( h(c) − max_R cᵀ v , h(−c) + min_R cᵀ v ) / ‖c‖ :
//! ```
//!
//! positive when R is strictly inside A (the pose is in the wrench-feasible workspace), negative
//! outside, its magnitude the distance (in the wrench space, forces and moments in the robot's
//! units) by which R could move before leaving A. Exact (no iteration), any n ≥ 7: one facet
//! pair per 5-subset, `C(n, 5)` of them (56 for 8 cables, 792 for 12).
//!
//! How it is computed, from the pose's shared factorization rather than one 6 × 5 system per
//! facet: `y = Wᵀ c` lies in the row space of W (orthogonal to the kernel basis N) and vanishes on
//! S, so it is supported on the other `r + 1` cables T (r = n − 6) and `y_T` spans the null
//! space of `N_Tᵀ` (r × (r + 1)): `(N_T1, −N_T0)` when r = 1; when r = 2 the cross product of
//! N's two columns restricted to T, read from the pose's 2 × 2 minors `a_i b_j − a_j b_i`;
//! Gaussian elimination with complete pivoting otherwise. Then `c = (W Wᵀ)⁻¹ W y` (r + 1
//! columns of one 6 × n matrix per pose), `cᵀ w_i = y_i`, and the support of a box of wrenches
//! `center ± h` along c is `cᵀ center ± Σ_k |c_k| h_k`: a few dozen flops per facet,
//! independent of the box's 64 vertices (a set of points costs one product per point), and the
//! smallest ratio is found by cross-multiplying `num·|num|` and `‖c‖²`, one square root per
//! pose. A subset S is skipped as dependent when `y_T` vanishes to 1e-10 relative to `N_T`.
//!
//! A workspace analysis: `solved` where s > 0, `infeasible` where s ≤ 0; s is the output
//! `capacity_margin`. The test suite checks it against the definition computed directly (a unit
//! normal per 5-subset by Gram–Schmidt on the columns, every vertex of the set), and that its
//! sign is the `wrench-feasible` verdict pose by pose on robots of 7, 8, 10 and 12 cables, away
//! from ties (|s| below 1e-5, where the tolerance of the feasibility test decides).

use crate::method::{
    resolve_params, FamilyRole, FamilySpec, MethodFamily, MethodMeta, OutputInfo, ParamError,
    ParamMap,
};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution, WrenchSet};
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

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
    cost: None,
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
            meta: MethodMeta::new(&SPEC, values.into_values()),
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

/// Relative size below which `y_T` counts as zero: the 5 columns left are dependent.
const DEPENDENT: f64 = 1e-10;

/// `y_T` for r = 1, written to `y`; `false` when N's restriction to T vanishes (N's column
/// has unit length, so in absolute terms).
fn weights_r1(basis: &DMatrix<f64>, subset: &[usize], y: &mut [f64]) -> bool {
    let (a0, a1) = (basis[(subset[0], 0)], basis[(subset[1], 0)]);
    if a0.hypot(a1) <= DEPENDENT {
        return false;
    }
    y[0] = a1;
    y[1] = -a0;
    true
}

/// The null vector of the r × (r + 1) matrix `A = N_Tᵀ` by Gaussian elimination with complete
/// pivoting, `false` when a pivot falls below [`DEPENDENT`] times A's largest entry.
fn null_vector(
    basis: &DMatrix<f64>,
    subset: &[usize],
    y: &mut [f64],
    a: &mut [f64],
    order: &mut [usize],
) -> bool {
    let r = basis.ncols();
    let k = r + 1;
    for j in 0..r {
        for (t, &row) in subset.iter().enumerate() {
            a[j * k + t] = basis[(row, j)];
        }
    }
    for (t, o) in order.iter_mut().enumerate() {
        *o = t;
    }
    let scale = a[..r * k].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return false;
    }
    for step in 0..r {
        let (mut pi, mut pj, mut best) = (step, step, 0.0);
        for i in step..r {
            for j in step..k {
                let v = a[i * k + j].abs();
                if v > best {
                    (pi, pj, best) = (i, j, v);
                }
            }
        }
        if best <= DEPENDENT * scale {
            return false;
        }
        for j in 0..k {
            a.swap(step * k + j, pi * k + j);
        }
        for i in 0..r {
            a.swap(i * k + step, i * k + pj);
        }
        order.swap(step, pj);
        let pivot = a[step * k + step];
        for i in step + 1..r {
            let factor = a[i * k + step] / pivot;
            for j in step..k {
                a[i * k + j] -= factor * a[step * k + j];
            }
        }
    }
    // Free variable (the last column after pivoting) 1, then back-substitution into the
    // scratch's last k entries.
    let (a, x) = a.split_at_mut(r * k);
    x[r] = 1.0;
    for i in (0..r).rev() {
        let mut sum = a[i * k + r];
        for j in i + 1..r {
            sum += a[i * k + j] * x[j];
        }
        x[i] = -sum / a[i * k + i];
    }
    for (t, &o) in order.iter().enumerate() {
        y[o] = x[t];
    }
    true
}

/// The smallest signed distance `num / len` over facets, kept as `(num·|num|, len²)`: the
/// order of `num·|num| / len²` is that of `num / len`, so candidates compare by one
/// cross-multiplication, with no square root or division per facet.
#[derive(Clone, Copy)]
struct Smallest {
    signed_square: f64,
    length_squared: f64,
    count: usize,
}

impl Smallest {
    #[inline(always)]
    fn offer(&mut self, (num, length_squared): (f64, f64)) {
        let signed_square = num * num.abs();
        if self.count == 0
            || signed_square * self.length_squared < self.signed_square * length_squared
        {
            self.signed_square = signed_square;
            self.length_squared = length_squared;
        }
        self.count += 1;
    }

    fn value(&self) -> Option<f64> {
        let ratio = self.signed_square / self.length_squared;
        (self.count > 0).then(|| ratio.signum() * ratio.abs().sqrt())
    }
}

/// The support of the required wrench set along a normal, by its shape.
enum Support<'a> {
    /// A box: `cᵀ center ± Σ |c_k| h_k`.
    Cuboid([f64; 6], [f64; 6]),
    /// The hull of points (or one wrench): one product per point.
    Points(&'a [Vector6<f64>]),
}

/// What every facet of one pose reads, as plain arrays.
struct Facets<'a> {
    /// Column i of `(W Wᵀ)⁻¹ W`: it maps `y_i` to its share of the normal c.
    pull: Vec<[f64; 6]>,
    low: Vec<f64>,
    width: Vec<f64>,
    support: Support<'a>,
}

impl Facets<'_> {
    /// The facet pair of normal `c = Σ_{i∈T} y_i pull_i` (`y` over `subset`): the smaller of
    /// the two signed distances of the required set to it, times ‖c‖, and ‖c‖²; `None` when c
    /// vanishes.
    #[inline(always)]
    fn margin(&self, subset: &[usize], y: &[f64]) -> Option<(f64, f64)> {
        let mut c = [0.0; 6];
        let (mut h_plus, mut h_minus) = (0.0, 0.0);
        for (&i, &yi) in subset.iter().zip(y) {
            let column = &self.pull[i];
            for k in 0..6 {
                c[k] += yi * column[k];
            }
            let (low, width) = (yi * self.low[i], self.width[i]);
            h_plus += low + yi.max(0.0) * width;
            h_minus += -low + (-yi).max(0.0) * width;
        }
        let length_squared: f64 = c.iter().map(|v| v * v).sum();
        if length_squared == 0.0 {
            return None;
        }
        let (lo, hi) = match &self.support {
            Support::Cuboid(center, half) => {
                let (mut mid, mut reach) = (0.0, 0.0);
                for k in 0..6 {
                    mid += c[k] * center[k];
                    reach += c[k].abs() * half[k];
                }
                (mid - reach, mid + reach)
            }
            Support::Points(points) => {
                let c = Vector6::from_column_slice(&c);
                points
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        let cv = c.dot(v);
                        (lo.min(cv), hi.max(cv))
                    })
            }
        };
        Some(((h_plus - hi).min(h_minus + lo), length_squared))
    }
}

/// The capacity margin of the problem's required wrench set ([`Problem::wrench_set`]),
/// `None` when W has rank < 6 or no 5 columns are independent.
pub fn capacity_margin(problem: &Problem) -> Option<f64> {
    let ns = problem.nullspace()?;
    let n = problem.cable_count();
    let r = ns.redundancy();
    if r == 0 {
        return None;
    }
    let w = &problem.w;
    // Fixed-size products: a general (dynamic) product costs more than the rest of a facet.
    let columns: Vec<Vector6<f64>> = (0..n)
        .map(|i| w.fixed_columns::<1>(i).into_owned())
        .collect();
    let gram: Matrix6<f64> = columns.iter().map(|c| c * c.transpose()).sum();
    let inverse = gram.cholesky()?.inverse();
    let support = match problem.required_wrench_set().and_then(WrenchSet::as_cuboid) {
        Some((center, half)) => Support::Cuboid((*center).into(), (*half).into()),
        None => Support::Points(problem.wrench_set()),
    };
    let facets = Facets {
        pull: columns.iter().map(|c| (inverse * c).into()).collect(),
        low: problem.f_min.iter().copied().collect(),
        width: (&problem.f_max - &problem.f_min).iter().copied().collect(),
        support,
    };
    let mut smallest = Smallest {
        signed_square: 0.0,
        length_squared: 1.0,
        count: 0,
    };
    let mut take = |m: Option<(f64, f64)>| {
        if let Some(m) = m {
            smallest.offer(m);
        }
    };
    if r == 2 {
        // y_T = a_T × b_T = (D_jk, −D_ik, D_ij) from the 2 × 2 minors D_ij = a_i b_j − a_j b_i
        // of the kernel basis's rows, computed once.
        let (a, b) = (ns.basis.column(0), ns.basis.column(1));
        let mut minors = vec![0.0; n * n];
        for i in 0..n {
            for j in i + 1..n {
                minors[i * n + j] = a[i] * b[j] - a[j] * b[i];
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let y = [minors[j * n + k], -minors[i * n + k], minors[i * n + j]];
                    let size = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
                    let scale = (a[i] * a[i] + a[j] * a[j] + a[k] * a[k])
                        * (b[i] * b[i] + b[j] * b[j] + b[k] * b[k]);
                    if size > DEPENDENT * DEPENDENT * scale {
                        take(facets.margin(&[i, j, k], &y));
                    }
                }
            }
        }
    } else {
        let k = r + 1;
        let (mut y, mut scratch, mut order) = (vec![0.0; k], vec![0.0; k * k], vec![0; k]);
        let mut subset: Vec<usize> = (0..k).collect();
        loop {
            let independent = if r == 1 {
                weights_r1(&ns.basis, &subset, &mut y)
            } else {
                null_vector(&ns.basis, &subset, &mut y, &mut scratch, &mut order)
            };
            if independent {
                take(facets.margin(&subset, &y));
            }
            // Next k-subset of 0..n in lexicographic order.
            let Some(j) = (0..k).rev().find(|&j| subset[j] != n - k + j) else {
                break;
            };
            subset[j] += 1;
            for t in j + 1..k {
                subset[t] = subset[t - 1] + 1;
            }
        }
    }
    smallest.value()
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
        let Some(margin) = capacity_margin(problem) else {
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
