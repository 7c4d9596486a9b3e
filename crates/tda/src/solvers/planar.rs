//! Allocation-free fast paths for redundancy 2 (8 cables, as the paper's robot), where
//! `f = f_p + N λ` with λ ∈ R².
//!
//! The damped Newton of [`super::newton`] and the exact simplex of [`super::lp`] run here on
//! fixed-size arrays (no heap allocation per solve; the n-cable paths of [`super::nullspace`]
//! run the same two on `DVector`s), plus what only r = 2 has: the feasible set of λ is a
//! polygon, so the limit-constrained p-norm minimizer is found by a 1-D search along the
//! polygon's edges, and the barycenter is its centroid. Every path here is checked against
//! Clarabel by the conformance suite.

use super::lp::{self, LpStatus};
pub use super::newton::Power;
use super::newton::TINY;
use super::newton::{
    damped_newton, minimize_on_unit_interval, Derivatives, Evaluation, NewtonObjective,
};
use crate::factorization::Nullspace;
use crate::outcome::Status;
use crate::settings::Settings;
use cablebench_model::{Vector6, WrenchMatrix};
use nalgebra::{DMatrix, DVector};

/// Cables of a redundancy-2 robot.
pub const CABLES: usize = 8;
/// Most half-planes a problem carries: a lower and an upper limit per cable.
const MAX_LIMITS: usize = 2 * CABLES;
/// Polygon vertex capacity: a square clipped by every limit gains at most one vertex per clip.
const MAX_VERTICES: usize = 4 + MAX_LIMITS + 1;
/// No constraint label (edges of the bounding square).
const NO_LABEL: u8 = u8::MAX;

/// One pose's nullspace data for 8 cables, copied from the shared factorization.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planar {
    /// The minimum-norm particular solution `f_p`.
    pub particular: [f64; CABLES],
    /// Rows `N_i` of the orthonormal nullspace basis.
    pub basis: [[f64; 2]; CABLES],
    /// Lower tension limits.
    pub f_min: [f64; CABLES],
    /// Upper tension limits.
    pub f_max: [f64; CABLES],
    /// Mid-range tensions `(f_min + f_max) / 2`, the relative norms' reference.
    pub f_mid: [f64; CABLES],
    /// W by columns (one per cable).
    pub w_columns: [[f64; 6]; CABLES],
    /// The required wrench w.
    pub wrench: [f64; 6],
}

impl Planar {
    /// Every array zero: what [`Planar::boxed`] fills in place.
    const ZERO: Planar = Planar {
        particular: [0.0; CABLES],
        basis: [[0.0; 2]; CABLES],
        f_min: [0.0; CABLES],
        f_max: [0.0; CABLES],
        f_mid: [0.0; CABLES],
        w_columns: [[0.0; 6]; CABLES],
        wrench: [0.0; 6],
    };

    /// Copies the shared factorization of an 8-cable problem into arrays, on the heap.
    pub(crate) fn from_factorization(
        ns: &Nullspace,
        w: &WrenchMatrix,
        wrench: &Vector6<f64>,
        f_min: &[f64],
        f_max: &[f64],
    ) -> Box<Planar> {
        let particular = std::array::from_fn(|i| ns.particular[i]);
        let basis = std::array::from_fn(|i| [ns.basis[(i, 0)], ns.basis[(i, 1)]]);
        Planar::boxed(None, &particular, &basis, w, wrench, f_min, f_max)
    }

    /// An 8-cable problem's arrays from its factorization's (`particular`, `basis`: rows of N),
    /// filled in place on the heap (in `storage`, an earlier pose's, when given): built on the
    /// stack and then boxed, the 816 bytes were copied twice per pose.
    pub(crate) fn boxed(
        storage: Option<Box<Planar>>,
        particular: &[f64; CABLES],
        basis: &[[f64; 2]; CABLES],
        w: &WrenchMatrix,
        wrench: &Vector6<f64>,
        f_min: &[f64],
        f_max: &[f64],
    ) -> Box<Planar> {
        let mut pl = storage.unwrap_or_else(|| Box::new(Planar::ZERO));
        pl.particular = *particular;
        pl.basis = *basis;
        pl.wrench.copy_from_slice(wrench.as_slice());
        for (column, cable) in pl.w_columns.iter_mut().zip(w.as_slice().chunks_exact(6)) {
            column.copy_from_slice(cable);
        }
        for i in 0..CABLES {
            pl.f_min[i] = f_min[i];
            pl.f_max[i] = f_max[i];
            pl.f_mid[i] = 0.5 * (f_min[i] + f_max[i]);
        }
        pl
    }

    /// The factorization in its n-cable form (what the paths for any n read).
    pub fn nullspace(&self) -> Nullspace {
        Nullspace {
            particular: DVector::from_column_slice(&self.particular),
            basis: DMatrix::from_fn(CABLES, 2, |i, k| self.basis[i][k]),
        }
    }

    /// The same pose in the scaled tensions `g = D f`, `D = diag(scales)` (each finite and
    /// positive): `W D⁻¹ g = w` with limits `D f_min ≤ g ≤ D f_max`. Its nullspace basis is
    /// `D N` orthonormalized (modified Gram–Schmidt, twice) and its particular solution `D f_p`
    /// with the part along that basis removed (the minimum-norm one), as
    /// [`crate::Problem::scaled`] derives them for any n; on arrays, so a weighted p-norm solve
    /// allocates nothing.
    pub fn scaled(&self, scales: &[f64; CABLES]) -> Planar {
        let mut out = *self;
        for i in 0..CABLES {
            let d = scales[i];
            out.basis[i] = [self.basis[i][0] * d, self.basis[i][1] * d];
            out.particular[i] = self.particular[i] * d;
            out.f_min[i] = self.f_min[i] * d;
            out.f_max[i] = self.f_max[i] * d;
            out.f_mid[i] = 0.5 * (out.f_min[i] + out.f_max[i]);
            for k in 0..6 {
                out.w_columns[i][k] = self.w_columns[i][k] / d;
            }
        }
        let dot = |b: &[[f64; 2]; CABLES], j: usize, k: usize| -> f64 {
            (0..CABLES).map(|i| b[i][j] * b[i][k]).sum()
        };
        for k in 0..2 {
            for _ in 0..2 {
                for j in 0..k {
                    let along = dot(&out.basis, j, k);
                    for i in 0..CABLES {
                        out.basis[i][k] -= along * out.basis[i][j];
                    }
                }
            }
            let length = dot(&out.basis, k, k).sqrt();
            for row in out.basis.iter_mut() {
                row[k] /= length;
            }
        }
        for k in 0..2 {
            let along: f64 = (0..CABLES)
                .map(|i| out.basis[i][k] * out.particular[i])
                .sum();
            for i in 0..CABLES {
                out.particular[i] -= along * out.basis[i][k];
            }
        }
        out
    }

    /// `f_p + N λ`.
    pub fn tensions(&self, lambda: [f64; 2]) -> [f64; CABLES] {
        let mut f = [0.0; CABLES];
        for i in 0..CABLES {
            f[i] = self.particular[i] + self.basis[i][0] * lambda[0] + self.basis[i][1] * lambda[1];
        }
        f
    }

    /// ‖W f − w‖ for 8 tensions (inlined, so that a caller compiled for AVX2 runs it in its
    /// registers).
    #[inline(always)]
    pub fn residual(&self, f: &[f64]) -> f64 {
        let mut r = [0.0; 6];
        for k in 0..6 {
            r[k] = -self.wrench[k];
        }
        for (col, &fi) in self.w_columns.iter().zip(f) {
            for k in 0..6 {
                r[k] += col[k] * fi;
            }
        }
        r.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// `f_p − c` for a reference `c` given per cable.
    pub fn offset(&self, c: Option<&[f64; CABLES]>) -> [f64; CABLES] {
        let mut a = self.particular;
        if let Some(c) = c {
            for i in 0..CABLES {
                a[i] -= c[i];
            }
        }
        a
    }

    /// The limits `f ≥ f_min − slack` and, with `upper`, `f ≤ f_max + slack`, as rows on λ.
    pub fn limits(&self, upper: bool, slack: f64) -> PlanarLimits {
        self.limits_about(&self.particular, upper, slack)
    }

    /// [`Planar::limits`] about another particular solution (that of another wrench: the
    /// nullspace basis does not depend on the wrench).
    pub(crate) fn limits_about(
        &self,
        particular: &[f64; CABLES],
        upper: bool,
        slack: f64,
    ) -> PlanarLimits {
        let mut limits = PlanarLimits::default();
        for i in 0..CABLES {
            limits.push(
                [-self.basis[i][0], -self.basis[i][1]],
                particular[i] - self.f_min[i] + slack,
            );
        }
        if upper {
            for i in 0..CABLES {
                limits.push(self.basis[i], self.f_max[i] - particular[i] + slack);
            }
        }
        limits
    }

    /// [`Planar::limits_about`]`(particular, true, slack)` as one strip per cable (the same
    /// operations, so the same bits), without the rows.
    pub(crate) fn strips_about(&self, particular: &[f64; CABLES], slack: f64) -> Strips {
        Strips {
            n: self.basis,
            lo: std::array::from_fn(|i| -(particular[i] - self.f_min[i] + slack)),
            hi: std::array::from_fn(|i| self.f_max[i] - particular[i] + slack),
        }
    }

    /// The 2-norm minimizer of `‖a + N λ‖` (N is orthonormal): `λ = −Nᵀ a`.
    pub(crate) fn least_squares(&self, a: &[f64; CABLES]) -> [f64; 2] {
        least_squares(a, &self.basis)
    }
}

/// `λ = −Nᵀ a`, the minimizer of `‖a + N λ‖₂` for an orthonormal N.
fn least_squares(a: &[f64; CABLES], n: &[[f64; 2]; CABLES]) -> [f64; 2] {
    let mut l = [0.0; 2];
    for i in 0..CABLES {
        l[0] -= n[i][0] * a[i];
        l[1] -= n[i][1] * a[i];
    }
    l
}

/// Linear limits `g_i · λ ≤ h_i` (at most 16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarLimits {
    g: [[f64; 2]; MAX_LIMITS],
    h: [f64; MAX_LIMITS],
    len: usize,
}

impl Default for PlanarLimits {
    fn default() -> Self {
        PlanarLimits {
            g: [[0.0; 2]; MAX_LIMITS],
            h: [0.0; MAX_LIMITS],
            len: 0,
        }
    }
}

impl PlanarLimits {
    fn push(&mut self, g: [f64; 2], h: f64) {
        self.g[self.len] = g;
        self.h[self.len] = h;
        self.len += 1;
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn violation(&self, i: usize, l: [f64; 2]) -> f64 {
        self.g[i][0] * l[0] + self.g[i][1] * l[1] - self.h[i]
    }
}

/// A fast-path answer in λ coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarOutcome {
    /// The minimizer (NaN when the status carries none).
    pub lambda: [f64; 2],
    /// How it ended.
    pub status: Status,
    /// Newton steps, 1-D steps or simplex pivots.
    pub iterations: u32,
}

impl PlanarOutcome {
    pub(crate) fn solved(lambda: [f64; 2], iterations: u32) -> Self {
        PlanarOutcome {
            lambda,
            status: Status::Solved,
            iterations,
        }
    }

    pub(crate) fn failed(status: Status, iterations: u32) -> Self {
        PlanarOutcome {
            lambda: [f64::NAN; 2],
            status,
            iterations,
        }
    }
}

#[inline(always)]
fn point(a: &[f64; CABLES], n: &[[f64; 2]; CABLES], l: [f64; 2], i: usize) -> f64 {
    a[i] + n[i][0] * l[0] + n[i][1] * l[1]
}

#[inline(always)]
fn max_abs(a: &[f64; CABLES], n: &[[f64; 2]; CABLES], l: [f64; 2]) -> f64 {
    (0..CABLES).fold(0.0f64, |acc, i| acc.max(point(a, n, l, i).abs()))
}

/// Σ|u_i|^p with u = (a + N λ)/s.
#[inline(always)]
fn objective(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    l: [f64; 2],
    pw: &Power,
    inv_s: f64,
) -> f64 {
    let mut au = [0.0; CABLES];
    for i in 0..CABLES {
        au[i] = (point(a, n, l, i) * inv_s).abs();
    }
    let pm2 = pw.pm2_all(&au);
    let mut v = 0.0;
    for i in 0..CABLES {
        v += pm2[i] * au[i] * au[i];
    }
    v
}

/// Σ|u_i|^p, its gradient and its Hessian (h00, h01, h11) in λ, with u = (a + N λ)/s.
#[inline(always)]
fn derivatives(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    l: [f64; 2],
    pw: &Power,
    inv_s: f64,
) -> (f64, [f64; 2], [f64; 3]) {
    let p = pw.p;
    let mut u = [0.0; CABLES];
    let mut au = [0.0; CABLES];
    for i in 0..CABLES {
        u[i] = point(a, n, l, i) * inv_s;
        au[i] = u[i].abs();
    }
    let pm2s = pw.pm2_all(&au);
    let (mut value, mut g0, mut g1, mut h00, mut h01, mut h11) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..CABLES {
        let pm2 = pm2s[i];
        value += pm2 * au[i] * au[i];
        let gu = pm2 * u[i];
        g0 += gu * n[i][0];
        g1 += gu * n[i][1];
        h00 += pm2 * n[i][0] * n[i][0];
        h01 += pm2 * n[i][0] * n[i][1];
        h11 += pm2 * n[i][1] * n[i][1];
    }
    let (gs, hs) = (p * inv_s, p * (p - 1.0) * inv_s * inv_s);
    (value, [g0 * gs, g1 * gs], [h00 * hs, h01 * hs, h11 * hs])
}

/// Σ|u_i|^p with u = (a + N λ)/s, as a [`NewtonObjective`] in λ ∈ R²: the 2 × 2 Newton
/// system is solved in closed form.
struct PlanarObjective<'a> {
    a: &'a [f64; CABLES],
    n: &'a [[f64; 2]; CABLES],
    power: &'a Power,
    inv_s: f64,
}

impl NewtonObjective for PlanarObjective<'_> {
    type Point = [f64; 2];

    #[inline(always)]
    fn evaluate(&self, l: &[f64; 2]) -> Evaluation<[f64; 2]> {
        let (value, g, h) = derivatives(self.a, self.n, *l, self.power, self.inv_s);
        let det = h[0] * h[2] - h[1] * h[1];
        if !(h[0] > 0.0 && det > 0.0) {
            return Evaluation {
                value,
                step: None,
                decrement: 0.0,
            };
        }
        let step = [
            -(h[2] * g[0] - h[1] * g[1]) / det,
            -(h[0] * g[1] - h[1] * g[0]) / det,
        ];
        Evaluation {
            value,
            step: Some(step),
            decrement: -(g[0] * step[0] + g[1] * step[1]),
        }
    }

    #[inline(always)]
    fn value(&self, l: &[f64; 2]) -> f64 {
        objective(self.a, self.n, *l, self.power, self.inv_s)
    }

    #[inline(always)]
    fn moved(&self, l: &[f64; 2], step: &[f64; 2], t: f64) -> [f64; 2] {
        [l[0] + t * step[0], l[1] + t * step[1]]
    }
}

super::avx2_dispatch! {
    /// Minimizes ‖a + N λ‖_p, 2 ≤ p < ∞, from `start` by damped Newton.
    ///
    /// The hottest loop of a p-norm study: on a CPU with AVX2 the same operations are compiled
    /// for its 4-wide registers (the eight cables' points, powers and products two registers
    /// each). No fused multiply-adds and every sum in its written order, so the answer is the
    /// same bits as the portable build's (a test holds this).
    pub(crate) fn pnorm_free(
        a: &[f64; CABLES],
        n: &[[f64; 2]; CABLES],
        power: &Power,
        start: [f64; 2],
        settings: &Settings,
    ) -> PlanarOutcome = pnorm_free_avx2 => pnorm_free_body;
}

/// The body of [`pnorm_free`], inlined (with the Newton loop and the objective) into each
/// build of it.
#[inline(always)]
fn pnorm_free_body(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    power: &Power,
    start: [f64; 2],
    settings: &Settings,
) -> PlanarOutcome {
    let s = max_abs(a, n, start);
    if s == 0.0 {
        return PlanarOutcome::solved(start, 0);
    }
    let objective = PlanarObjective {
        a,
        n,
        power,
        inv_s: 1.0 / s,
    };
    match damped_newton(&objective, start, settings) {
        (l, Status::Solved, iterations) => PlanarOutcome::solved(l, iterations),
        (_, status, iterations) => PlanarOutcome::failed(status, iterations),
    }
}

/// A convex polygon on the stack, vertices counter-clockwise, edge k from vertex k to k + 1
/// labelled with the limit row it lies on.
#[derive(Debug, Clone, Copy)]
pub struct PlanarPolygon {
    vertices: [[f64; 2]; MAX_VERTICES],
    labels: [u8; MAX_VERTICES],
    len: usize,
}

impl PlanarPolygon {
    fn square(half_width: f64) -> Self {
        let h = half_width;
        let mut vertices = [[0.0; 2]; MAX_VERTICES];
        vertices[..4].copy_from_slice(&[[-h, -h], [h, -h], [h, h], [-h, h]]);
        PlanarPolygon {
            vertices,
            labels: [NO_LABEL; MAX_VERTICES],
            len: 4,
        }
    }

    /// Number of vertices (0 when empty).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is left.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn label(&self, k: usize) -> Option<usize> {
        (self.labels[k] != NO_LABEL).then_some(self.labels[k] as usize)
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices[..self.len]
    }

    /// The area-weighted centroid (the barycenter of the region); `None` for a polygon of zero
    /// area.
    pub fn centroid(&self) -> Option<[f64; 2]> {
        let v = self.vertices();
        if v.len() < 3 {
            return None;
        }
        // Fan triangles from the first vertex, in coordinates relative to it (less rounding
        // for polygons far from the origin).
        let o = v[0];
        let (mut area, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for k in 1..v.len() - 1 {
            let p = [v[k][0] - o[0], v[k][1] - o[1]];
            let q = [v[k + 1][0] - o[0], v[k + 1][1] - o[1]];
            let cross = p[0] * q[1] - p[1] * q[0];
            area += cross;
            cx += cross * (p[0] + q[0]);
            cy += cross * (p[1] + q[1]);
        }
        if area.abs() < TINY {
            return None;
        }
        Some([o[0] + cx / (3.0 * area), o[1] + cy / (3.0 * area)])
    }

    /// Clips by `g · λ ≤ h` (Sutherland–Hodgman, one plane) into `out`, labelling the new
    /// edge; `false` (and `out` untouched) when no vertex is outside, so nothing changes.
    fn clip_into(&self, g: [f64; 2], h: f64, label: u8, out: &mut PlanarPolygon) -> bool {
        let k = self.len;
        let mut vals = [0.0; MAX_VERTICES];
        let mut any_out = false;
        for i in 0..k {
            vals[i] = g[0] * self.vertices[i][0] + g[1] * self.vertices[i][1] - h;
            any_out |= vals[i] > 0.0;
        }
        if !any_out {
            return false;
        }
        out.len = 0;
        let mut push = |v: [f64; 2], l: u8| {
            // A convex polygon gains at most one vertex per clip; the guard only protects
            // against rounding on degenerate input.
            if out.len < MAX_VERTICES {
                out.vertices[out.len] = v;
                out.labels[out.len] = l;
                out.len += 1;
            }
        };
        for i in 0..k {
            let j = if i + 1 == k { 0 } else { i + 1 };
            let (p, q) = (self.vertices[i], self.vertices[j]);
            let (vp, vq) = (vals[i], vals[j]);
            if vp <= 0.0 {
                if vq > 0.0 && vp == 0.0 {
                    // p lies on the cut: the polygon leaves it along the new edge.
                    push(p, label);
                } else {
                    push(p, self.labels[i]);
                    if vq > 0.0 {
                        push(lerp(p, q, vp / (vp - vq)), label);
                    }
                }
            } else if vq < 0.0 {
                push(lerp(p, q, vp / (vp - vq)), self.labels[i]);
            }
        }
        true
    }
}

fn lerp(p: [f64; 2], q: [f64; 2], t: f64) -> [f64; 2] {
    [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
}

/// The bounding-square factor of the polygon [`pnorm_polygon`] searches: far larger than any
/// minimizer can be from the particular solution.
pub const EDGE_SEARCH_BOX: f64 = 1e4;

/// The polygon `limits` inside a square of half-width `box_factor · (1 + ‖a‖_∞ + ‖h‖_∞)`;
/// `None` when empty.
pub fn polygon(limits: &PlanarLimits, a: &[f64; CABLES], box_factor: f64) -> Option<PlanarPolygon> {
    let hmax = limits.h[..limits.len]
        .iter()
        .fold(0.0f64, |acc, v| acc.max(v.abs()));
    let amax = a.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    // Two buffers, each clip writing the other: no copy of a polygon per clip.
    let mut buffers = [PlanarPolygon::square(box_factor * (1.0 + amax + hmax)); 2];
    let mut current = 0;
    for i in 0..limits.len {
        let g = limits.g[i];
        if g[0].abs() + g[1].abs() < 1e-14 {
            if limits.h[i] < 0.0 {
                return None;
            }
            continue;
        }
        let [first, second] = &mut buffers;
        let (from, to) = match current {
            0 => (&*first, second),
            _ => (&*second, first),
        };
        if from.clip_into(g, limits.h[i], i as u8, to) {
            current = 1 - current;
            if buffers[current].is_empty() {
                return None;
            }
        }
    }
    Some(buffers[current])
}

/// Whether some λ satisfies `limits`, and the number of half-planes tested.
///
/// Seidel's incremental test (R. Seidel, "Small-dimensional linear programming and convex
/// hulls made easy", Discrete Comput. Geom. 6, 1991, §2) with feasibility as its only question:
/// a point `p` satisfying the rows taken so far is kept; a new row `p` violates can only be
/// met, together with the earlier ones, on its own boundary line (the segment from `p` to any
/// point satisfying them all crosses that line inside the earlier rows), so a 1-D interval
/// over the earlier rows decides it, and an empty interval proves the whole set empty. `p`
/// starts at λ = 0, which satisfies every row with `h ≥ 0`; those are taken first, so only
/// the violated rows run an interval (no polygon is built). A pose's static test takes its
/// limits a cable's strip at a time instead ([`strips_feasible`]).
pub fn feasible(limits: &PlanarLimits) -> (bool, u32) {
    let tested = limits.len as u32;
    let h = &limits.h[..limits.len];
    // λ = 0 (the minimum-norm solution itself) satisfies every limit iff every h ≥ 0: most
    // poses of a workspace end here.
    if h.iter().all(|&v| v >= 0.0) {
        return (true, tested);
    }
    (seidel(limits), tested)
}

/// [`feasible`]'s verdict row by row, for limits of any shape.
fn seidel(limits: &PlanarLimits) -> bool {
    let (g, h) = (&limits.g[..limits.len], &limits.h[..limits.len]);
    // Rows with no direction (|g|₁ below 1e-14, as `polygon` treats them) hold for every λ
    // or for none.
    let mut order = [0u8; MAX_LIMITS];
    let mut taken = 0;
    for i in (0..limits.len).filter(|&i| h[i] >= 0.0 && !flat(g[i])) {
        order[taken] = i as u8;
        taken += 1;
    }
    let mut p = [0.0f64; 2];
    for i in (0..limits.len).filter(|&i| h[i] < 0.0) {
        if flat(g[i]) {
            return false;
        }
        let violation = g[i][0] * p[0] + g[i][1] * p[1] - h[i];
        if violation > 0.0 {
            match on_line(g, h, &order[..taken], i, p, violation) {
                Some(q) => p = q,
                None => return false,
            }
        }
        order[taken] = i as u8;
        taken += 1;
    }
    true
}

/// Whether a row's direction is too small to clip by (as `polygon` treats it).
fn flat(g: [f64; 2]) -> bool {
    g[0].abs() + g[1].abs() < 1e-14
}

/// A pose's limits as one strip per cable, `lo_i ≤ n_i · λ ≤ hi_i` ([`Planar::strips_about`]).
pub(crate) struct Strips {
    n: [[f64; 2]; CABLES],
    lo: [f64; CABLES],
    hi: [f64; CABLES],
}

impl Strips {
    /// The strips of `limits` laid out as [`Planar::limits_about`] writes them (8 lower rows
    /// `−n_i · λ ≤ h_i`, then the 8 upper rows `n_i · λ ≤ h_{i+8}`), or `None` for another
    /// shape.
    #[cfg(test)]
    fn of(limits: &PlanarLimits) -> Option<Strips> {
        if limits.len != 2 * CABLES {
            return None;
        }
        let (g, h) = (&limits.g, &limits.h);
        let paired =
            (0..CABLES).all(|i| g[i][0] == -g[i + CABLES][0] && g[i][1] == -g[i + CABLES][1]);
        paired.then(|| Strips {
            n: std::array::from_fn(|i| g[i + CABLES]),
            lo: std::array::from_fn(|i| -h[i]),
            hi: std::array::from_fn(|i| h[i + CABLES]),
        })
    }
}

/// [`feasible`] of a pose's strips, and the number of half-planes tested (two per strip).
pub(crate) fn strips_feasible(s: &Strips) -> (bool, u32) {
    let tested = 2 * CABLES as u32;
    if (0..CABLES).all(|i| s.lo[i] <= 0.0 && 0.0 <= s.hi[i]) {
        return (true, tested);
    }
    (seidel_strips(s), tested)
}

/// [`seidel`] a strip at a time: the strips `p = 0` lies in are taken first; a strip it does
/// not is violated on one side only (its other side holds at `p` and along the violated
/// boundary, once `lo ≤ hi` is checked), so one interval on that boundary over the strips
/// taken, two bounds per strip, decides it.
fn seidel_strips(s: &Strips) -> bool {
    let mut order = [0u8; CABLES];
    let mut taken = 0;
    for i in 0..CABLES {
        let inside = s.lo[i] <= 0.0 && 0.0 <= s.hi[i];
        if s.lo[i] > s.hi[i] || (flat(s.n[i]) && !inside) {
            return false;
        }
        if inside && !flat(s.n[i]) {
            order[taken] = i as u8;
            taken += 1;
        }
    }
    let mut p = [0.0f64; 2];
    for i in 0..CABLES {
        if (s.lo[i] <= 0.0 && 0.0 <= s.hi[i]) || flat(s.n[i]) {
            continue;
        }
        let n = s.n[i];
        let along = n[0] * p[0] + n[1] * p[1];
        let target = if along < s.lo[i] {
            Some(s.lo[i])
        } else if along > s.hi[i] {
            Some(s.hi[i])
        } else {
            None
        };
        if let Some(target) = target {
            match on_strip_boundary(s, &order[..taken], n, target - along, p) {
                Some(q) => p = q,
                None => return false,
            }
        }
        order[taken] = i as u8;
        taken += 1;
    }
    true
}

/// A point of the line `n · λ = n · p + shift` inside every strip of `earlier` (the one
/// nearest the foot of `p`), or `None` when there is none.
fn on_strip_boundary(
    s: &Strips,
    earlier: &[u8],
    n: [f64; 2],
    shift: f64,
    p: [f64; 2],
) -> Option<[f64; 2]> {
    let norm2 = n[0] * n[0] + n[1] * n[1];
    let foot = [p[0] + shift * n[0] / norm2, p[1] + shift * n[1] / norm2];
    let d = [-n[1], n[0]];
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for &j in earlier {
        let j = j as usize;
        let nj = s.n[j];
        let slope = nj[0] * d[0] + nj[1] * d[1];
        let at = nj[0] * foot[0] + nj[1] * foot[1];
        let (below, above) = (s.lo[j] - at, s.hi[j] - at);
        if slope > 0.0 {
            lo = lo.max(below / slope);
            hi = hi.min(above / slope);
        } else if slope < 0.0 {
            lo = lo.max(above / slope);
            hi = hi.min(below / slope);
        } else if below > 0.0 || above < 0.0 {
            // Parallel to the line and missing it.
            return None;
        }
    }
    point_within(foot, d, lo, hi)
}

/// A point of row `i`'s boundary line `g_i · λ = h_i` satisfying every row of `earlier` (the
/// one nearest the foot of `p`, which violates row `i` by `violation`), or `None` when none
/// does.
fn on_line(
    g: &[[f64; 2]],
    h: &[f64],
    earlier: &[u8],
    i: usize,
    p: [f64; 2],
    violation: f64,
) -> Option<[f64; 2]> {
    let gi = g[i];
    let norm2 = gi[0] * gi[0] + gi[1] * gi[1];
    // The foot of p on the line, and the line's direction: λ(t) = foot + t d.
    let foot = [
        p[0] - violation * gi[0] / norm2,
        p[1] - violation * gi[1] / norm2,
    ];
    let d = [-gi[1], gi[0]];
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for &j in earlier {
        let gj = g[j as usize];
        let slope = gj[0] * d[0] + gj[1] * d[1];
        let room = h[j as usize] - (gj[0] * foot[0] + gj[1] * foot[1]);
        if slope > 0.0 {
            hi = hi.min(room / slope);
        } else if slope < 0.0 {
            lo = lo.max(room / slope);
        } else if room < 0.0 {
            // Parallel to the line (a cable's other limit) and violated all along it.
            return None;
        }
    }
    point_within(foot, d, lo, hi)
}

/// The point `foot + t d` with `t ∈ [lo, hi]` nearest `foot` (t = 0 clamped), or `None` when
/// the interval is empty.
fn point_within(foot: [f64; 2], d: [f64; 2], lo: f64, hi: f64) -> Option<[f64; 2]> {
    if lo > hi {
        return None;
    }
    let t = 0.0f64.max(lo).min(hi);
    Some([foot[0] + t * d[0], foot[1] + t * d[1]])
}

/// Minimizes ‖a + N λ‖_p, 2 ≤ p < ∞, over the polygon `limits`, given `free`, the
/// [`pnorm_free`] minimizer of the same norm (it is the answer when it satisfies the limits;
/// otherwise it tells which limits can be active), and `polygon`, which returns
/// [`polygon`]`(limits, a, `[`EDGE_SEARCH_BOX`]`)` when the search needs it.
pub(crate) fn pnorm_polygon(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    pw: &Power,
    limits: &PlanarLimits,
    free: PlanarOutcome,
    polygon: impl FnOnce() -> Option<PlanarPolygon>,
) -> PlanarOutcome {
    if free.status != Status::Solved {
        return free;
    }
    let mut iterations = free.iterations;
    // At the optimum at least one active constraint is violated by the free minimizer.
    let mut violated = 0u32;
    for i in 0..limits.len {
        if limits.violation(i, free.lambda) > 0.0 {
            violated |= 1 << i;
        }
    }
    if violated == 0 {
        return free;
    }
    let Some(poly) = polygon() else {
        return PlanarOutcome::failed(Status::Infeasible, iterations);
    };
    let s = max_abs(a, n, free.lambda).max(TINY);
    let k = poly.len;
    let mut best: Option<(f64, [f64; 2], usize, f64)> = None;
    for pass in 0..2 {
        for e in 0..k {
            let on_violated = poly.label(e).is_some_and(|l| violated & (1 << l) != 0);
            if (pass == 0 && !on_violated) || (pass == 1 && best.is_some()) {
                continue;
            }
            let p0 = poly.vertices[e];
            let p1 = poly.vertices[(e + 1) % k];
            let (t, steps) = minimize_on_segment(a, n, pw, s, [p0, p1]);
            iterations += steps;
            let pt = lerp(p0, p1, t);
            let value = objective(a, n, pt, pw, 1.0 / s);
            if best.as_ref().is_none_or(|b| value < b.0) {
                best = Some((value, pt, e, t));
            }
        }
    }
    let Some((_, mut l, e, t)) = best else {
        return PlanarOutcome::failed(Status::NumericalError, iterations);
    };
    // Snap exactly onto the active constraint line(s); the polygon's vertices carry the rounding
    // of its bounding box.
    let prev = (e + k - 1) % k;
    let next = (e + 1) % k;
    let (first, second) = if t <= 1e-12 {
        (poly.label(prev), poly.label(e))
    } else if t >= 1.0 - 1e-12 {
        (poly.label(e), poly.label(next))
    } else {
        (poly.label(e), None)
    };
    match (first, second) {
        (Some(i), Some(j)) if i != j => snap_two(&mut l, limits, i, j),
        (Some(i), _) | (None, Some(i)) => snap_one(&mut l, limits, i),
        (None, None) => {}
    }
    PlanarOutcome::solved(l, iterations)
}

fn snap_one(l: &mut [f64; 2], limits: &PlanarLimits, i: usize) {
    let g = limits.g[i];
    let v = limits.violation(i, *l);
    let gg = g[0] * g[0] + g[1] * g[1];
    l[0] -= v * g[0] / gg;
    l[1] -= v * g[1] / gg;
}

fn snap_two(l: &mut [f64; 2], limits: &PlanarLimits, i: usize, j: usize) {
    let (gi, gj) = (limits.g[i], limits.g[j]);
    let det = gi[0] * gj[1] - gi[1] * gj[0];
    if det.abs() > 1e-12 {
        let (hi, hj) = (limits.h[i], limits.h[j]);
        l[0] = (hi * gj[1] - gi[1] * hj) / det;
        l[1] = (gi[0] * hj - hi * gj[0]) / det;
    } else {
        snap_one(l, limits, i);
    }
}

super::avx2_dispatch! {
    /// Minimizes the convex φ(t) = Σ|u(t)|^p on t ∈ [0, 1] along p0 → p1 (safeguarded Newton).
    /// Compiled for AVX2 where the CPU has it, as [`pnorm_free`] is (the same bits).
    fn minimize_on_segment(
        a: &[f64; CABLES],
        n: &[[f64; 2]; CABLES],
        pw: &Power,
        s: f64,
        segment: [[f64; 2]; 2],
    ) -> (f64, u32) = minimize_on_segment_avx2 => minimize_on_segment_body;
}

/// The body of [`minimize_on_segment`], inlined into each build of it.
#[inline(always)]
fn minimize_on_segment_body(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    pw: &Power,
    s: f64,
    [p0, p1]: [[f64; 2]; 2],
) -> (f64, u32) {
    let p = pw.p;
    let d = [p1[0] - p0[0], p1[1] - p0[1]];
    let mut y0 = [0.0; CABLES];
    let mut dy = [0.0; CABLES];
    for i in 0..CABLES {
        y0[i] = point(a, n, p0, i) / s;
        dy[i] = (n[i][0] * d[0] + n[i][1] * d[1]) / s;
    }
    minimize_on_unit_interval(EdgeDerivatives { y0, dy, pw, p })
}

/// φ′ and φ″ of φ(t) = Σ|y0 + t dy|^p (a type, not a closure, so that its evaluation is
/// inlined into [`minimize_on_segment`]'s AVX2 build).
struct EdgeDerivatives<'a> {
    y0: [f64; CABLES],
    dy: [f64; CABLES],
    pw: &'a Power,
    p: f64,
}

impl Derivatives for EdgeDerivatives<'_> {
    #[inline(always)]
    fn at(&self, t: f64) -> (f64, f64) {
        let (y0, dy, p) = (&self.y0, &self.dy, self.p);
        let mut u = [0.0; CABLES];
        for i in 0..CABLES {
            u[i] = y0[i] + t * dy[i];
        }
        let pm2 = self.pw.pm2_all(&u.map(f64::abs));
        let (mut d1, mut d2) = (0.0, 0.0);
        for i in 0..CABLES {
            d1 += pm2[i] * u[i] * dy[i];
            d2 += (p - 1.0) * pm2[i] * dy[i] * dy[i];
        }
        (d1, d2)
    }
}

/// Minimizes ‖a + N λ‖_∞ subject to `limits`, as the LP `min τ s.t. |a + Nλ| ≤ τ, limits`:
/// by the primal edge walk of [`super::minimax`] from the 2-norm answer (after a first walk to
/// a point within the limits, when there are limits), and by the exact dual simplex when a walk
/// ends without a certified answer.
pub fn inf_norm(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    limits: &PlanarLimits,
    settings: &Settings,
) -> PlanarOutcome {
    walk_inf_norm(a, n, limits, settings)
        .unwrap_or_else(|| simplex_inf_norm(a, n, limits, settings))
}

/// [`inf_norm`] within `f_min ≤ f ≤ f_max`, relaxed first to the lower limits alone: an optimum
/// of the relaxation that satisfies the upper limits is an optimum with them (the feasible set
/// only shrank), and upper limits are often inactive (never on the paper's robot), so the walk
/// then has half the limit rows. When the relaxation is infeasible so is the box; when its
/// optimum breaks an upper limit, the box problem is solved in full.
/// `limits` are the box's own (`pl.limits(true, 0.0)`), solved when the relaxation is not enough.
pub fn inf_norm_box(
    pl: &Planar,
    a: &[f64; CABLES],
    limits: &PlanarLimits,
    settings: &Settings,
) -> PlanarOutcome {
    let relaxed = inf_norm(a, &pl.basis, &pl.limits(false, 0.0), settings);
    match relaxed.status {
        Status::Solved => {
            let f = pl.tensions(relaxed.lambda);
            let slack = settings.simplex_feasibility_tolerance * scale_of(&pl.f_max);
            if (0..CABLES).all(|i| f[i] <= pl.f_max[i] + slack) {
                return relaxed;
            }
        }
        Status::Infeasible => return relaxed,
        _ => {}
    }
    inf_norm(a, &pl.basis, limits, settings)
}

/// Largest magnitude among `values` and 1: the scale of absolute tolerances.
fn scale_of<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    values.into_iter().fold(1.0f64, |s, v| s.max(v.abs()))
}

/// A point within `limits` (relaxed by rounding), by minimizing the largest violation (floored
/// at 0): `Ok(point)`, `Err(true)` when the limits admit none, `Err(false)` when the walk did
/// not certify an answer.
pub(crate) fn walk_to_limits(
    limits: &PlanarLimits,
    start: [f64; 2],
    settings: &Settings,
) -> Result<([f64; 2], f64, u32), bool> {
    const M: usize = MAX_LIMITS + 1;
    let (mut rows, mut rhs) = ([[0.0; 3]; M], [0.0; M]);
    let scale = scale_of(&limits.h[..limits.len]);
    let feasibility = settings.simplex_feasibility_tolerance * scale;
    let pieces = (0..limits.len)
        .map(|i| (limits.g[i], -limits.h[i]))
        .chain(std::iter::once(([0.0, 0.0], 0.0)));
    match super::minimax::minimize_max_of_affine(
        pieces,
        [],
        start,
        feasibility,
        &mut rows,
        &mut rhs,
    ) {
        Ok((point, worst, steps)) if worst <= feasibility => Ok((point, worst.max(0.0), steps)),
        Ok(_) => Err(true),
        Err(_) => Err(false),
    }
}

/// `min_λ max_j (g_j·λ + h_j)` within `limits` by the edge walk from `start`, after a first walk
/// to the limits when `start` breaks one (the limits are then relaxed by that walk's rounding-level
/// violation, so its point is a feasible start): `(λ, τ, steps)`, or `Err` as [`walk_to_limits`].
fn minimize_within(
    pieces: impl IntoIterator<Item = ([f64; 2], f64)>,
    limits: &PlanarLimits,
    mut start: [f64; 2],
    feasibility: f64,
    settings: &Settings,
    rows: &mut [[f64; 3]],
    rhs: &mut [f64],
) -> Result<([f64; 2], f64, u32), bool> {
    let (mut steps, mut relax) = (0, 0.0);
    if (0..limits.len).any(|i| limits.violation(i, start) > 0.0) {
        (start, relax, steps) = walk_to_limits(limits, start, settings)?;
    }
    let walls = (0..limits.len).map(|i| (limits.g[i], limits.h[i] + relax));
    let (lambda, tau, more) = super::minimax::minimize_max_of_affine(
        pieces,
        walls,
        start,
        feasibility + relax,
        rows,
        rhs,
    )
    .map_err(|_| false)?;
    Ok((lambda, tau, steps + more))
}

fn walk_inf_norm(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    limits: &PlanarLimits,
    settings: &Settings,
) -> Option<PlanarOutcome> {
    const M: usize = 2 * CABLES + MAX_LIMITS;
    let (mut rows, mut rhs) = ([[0.0; 3]; M], [0.0; M]);
    let scale = scale_of(a.iter().chain(&limits.h[..limits.len]));
    let feasibility = settings.simplex_feasibility_tolerance * scale;
    let pieces = (0..CABLES).flat_map(|i| [(n[i], a[i]), ([-n[i][0], -n[i][1]], -a[i])]);
    // From the 2-norm minimizer, a start near the optimum.
    match minimize_within(
        pieces,
        limits,
        least_squares(a, n),
        feasibility,
        settings,
        &mut rows,
        &mut rhs,
    ) {
        Ok((lambda, _, steps)) => Some(PlanarOutcome::solved(lambda, steps)),
        Err(true) => Some(PlanarOutcome::failed(Status::Infeasible, 0)),
        Err(false) => None,
    }
}

/// The optimally-safe LP for 8 cables, `max s s.t. f_min + s ≤ f_p + N λ ≤ f_max − α s`, as
/// `min_λ max_i max(f_min,i − f_i, (f_i − f_max,i)/α)` by the edge walk of [`super::minimax`]
/// from the closed-form λ (with α = 0 the upper limits are walls, reached first by a walk to
/// them): `(λ, s*, steps)`, `None` when a walk did not certify an answer, the margin is
/// unbounded or, with α = 0, the upper limits admit no λ (the caller's LP decides those).
pub(crate) fn max_margin(
    pl: &Planar,
    alpha: f64,
    settings: &Settings,
) -> Option<([f64; 2], f64, u32)> {
    const M: usize = 2 * CABLES;
    let (mut rows, mut rhs) = ([[0.0; 3]; M], [0.0; M]);
    let a = pl.offset(Some(&pl.f_mid));
    let start = pl.least_squares(&a);
    let scale = scale_of(pl.particular.iter().chain(&pl.f_min).chain(&pl.f_max));
    let feasibility = settings.simplex_feasibility_tolerance * scale;
    // f_min,i − f_i = −N_i λ + (f_min,i − f_p,i) for every cable.
    let lower = (0..CABLES).map(|i| {
        (
            [-pl.basis[i][0], -pl.basis[i][1]],
            pl.f_min[i] - pl.particular[i],
        )
    });
    let (lambda, tau, steps) = if alpha > 0.0 {
        let upper = (0..CABLES).map(|i| {
            (
                [pl.basis[i][0] / alpha, pl.basis[i][1] / alpha],
                (pl.particular[i] - pl.f_max[i]) / alpha,
            )
        });
        super::minimax::minimize_max_of_affine(
            lower.chain(upper),
            [],
            start,
            feasibility,
            &mut rows,
            &mut rhs,
        )
        .ok()?
    } else {
        // α = 0: the upper limits are hard, f_p + N λ ≤ f_max.
        let mut walls = PlanarLimits::default();
        for i in 0..CABLES {
            walls.push(pl.basis[i], pl.f_max[i] - pl.particular[i]);
        }
        minimize_within(
            lower,
            &walls,
            start,
            feasibility,
            settings,
            &mut rows,
            &mut rhs,
        )
        .ok()?
    };
    Some((lambda, -tau, steps))
}

/// [`inf_norm`] by the exact dual simplex of [`super::lp`] in stack storage.
fn simplex_inf_norm(
    a: &[f64; CABLES],
    n: &[[f64; 2]; CABLES],
    limits: &PlanarLimits,
    settings: &Settings,
) -> PlanarOutcome {
    const D: usize = 3;
    const M: usize = 2 * CABLES + MAX_LIMITS;
    let m = 2 * CABLES + limits.len;
    let mut rows = [0.0; M * D];
    let mut b = [0.0; M];
    for i in 0..CABLES {
        for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
            let r = 2 * i + k;
            rows[r * D] = sign * n[i][0];
            rows[r * D + 1] = sign * n[i][1];
            rows[r * D + 2] = -1.0;
            b[r] = -sign * a[i];
        }
    }
    for i in 0..limits.len {
        let r = 2 * CABLES + i;
        rows[r * D] = limits.g[i][0];
        rows[r * D + 1] = limits.g[i][1];
        b[r] = limits.h[i];
    }
    let mut work = [0.0; lp::work_len(M, D)];
    let mut basis = [0usize; D];
    let mut x = [0.0; D];
    match lp::minimize_in(
        &[0.0, 0.0, 1.0],
        &rows[..m * D],
        &b[..m],
        &mut work,
        &mut basis,
        &mut x,
        settings,
    ) {
        LpStatus::Optimal { pivots } => PlanarOutcome::solved([x[0], x[1]], pivots),
        LpStatus::Infeasible { pivots } => PlanarOutcome::failed(Status::Infeasible, pivots),
        LpStatus::IterationLimit => PlanarOutcome::failed(Status::MaxIterations, 0),
        LpStatus::Numerical => PlanarOutcome::failed(Status::NumericalError, 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workloads::{paper_poses, paper_problems};

    /// The AVX2 builds of the p-norm Newton and of the edge search run the portable build's
    /// operations in the same order, without fused multiply-adds: the same bits (iterate,
    /// status and step count) at every pose, for integer and fractional orders, small and
    /// large, from both the paper's 2-norm start and a far one. Skipped on a CPU without AVX2,
    /// where only one build runs.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_avx2_newton_gives_the_portable_bits() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let settings = Settings::default();
        let mut compared = 0;
        for problem in paper_problems(&paper_poses(6, 4, 4)) {
            let Some(pl) = problem.planar() else { continue };
            let a = pl.offset(None);
            for p in [3.0, 4.0, 7.0, 10.0, 2.5, 13.7, 1000.0] {
                let power = Power::new(p);
                for start in [pl.least_squares(&a), [40.0, -25.0]] {
                    let portable = pnorm_free_body(&a, &pl.basis, &power, start, &settings);
                    #[allow(unsafe_code)]
                    // SAFETY: AVX2 is detected above.
                    let avx2 = unsafe { pnorm_free_avx2(&a, &pl.basis, &power, start, &settings) };
                    assert_eq!(portable.status, avx2.status, "p = {p}");
                    assert_eq!(portable.iterations, avx2.iterations, "p = {p}");
                    let bits = |l: [f64; 2]| l.map(f64::to_bits);
                    assert_eq!(bits(portable.lambda), bits(avx2.lambda), "p = {p}");
                    compared += 1;
                }
                // The constrained paths' 1-D search along a polygon edge.
                let edge = [pl.least_squares(&a), [40.0, -25.0]];
                let s = max_abs(&a, &pl.basis, edge[0]).max(TINY);
                let portable = minimize_on_segment_body(&a, &pl.basis, &power, s, edge);
                #[allow(unsafe_code)]
                // SAFETY: AVX2 is detected above.
                let avx2 = unsafe { minimize_on_segment_avx2(&a, &pl.basis, &power, s, edge) };
                assert_eq!(
                    (portable.0.to_bits(), portable.1),
                    (avx2.0.to_bits(), avx2.1)
                );
            }
        }
        assert!(compared > 500, "{compared} solves compared");
    }

    /// The scaled pose against the equations that define it, not against how it is built: for
    /// `g = D f`, `W D⁻¹ N' = 0` with N' orthonormal, `W D⁻¹ g_p = w` with `g_p ⊥ N'`, and the
    /// limits and mid-range scaled per cable. Tolerance 1e-9 (relative to the entries' scale):
    /// rounding of a Householder QR and two Gram–Schmidt passes on O(100) numbers.
    #[test]
    fn a_scaled_pose_solves_the_scaled_equations() {
        let scales = [0.5, 2.0, 1.0, 3.0, 0.25, 1.5, 4.0, 0.8];
        let mut checked = 0;
        for problem in paper_problems(&paper_poses(4, 3, 3)) {
            let Some(pl) = problem.planar() else { continue };
            let s = pl.scaled(&scales);
            let w_times = |x: &dyn Fn(usize) -> f64| -> [f64; 6] {
                std::array::from_fn(|k| (0..CABLES).map(|i| s.w_columns[i][k] * x(i)).sum())
            };
            for k in 0..2 {
                let wn = w_times(&|i| s.basis[i][k]);
                assert!(wn.iter().all(|v| v.abs() < 1e-9), "W D⁻¹ N' = {wn:?}");
                for j in 0..2 {
                    let dot: f64 = (0..CABLES).map(|i| s.basis[i][j] * s.basis[i][k]).sum();
                    let expected = if j == k { 1.0 } else { 0.0 };
                    assert!((dot - expected).abs() < 1e-12, "N'ᵀN' [{j}][{k}] = {dot}");
                }
                let along: f64 = (0..CABLES).map(|i| s.basis[i][k] * s.particular[i]).sum();
                assert!(
                    along.abs() < 1e-9 * scale_of(&s.particular),
                    "g_p · N'_{k} = {along}"
                );
            }
            let wg = w_times(&|i| s.particular[i]);
            for k in 0..6 {
                assert!((wg[k] - pl.wrench[k]).abs() < 1e-9 * scale_of(&pl.wrench));
                assert_eq!(s.wrench[k], pl.wrench[k]);
            }
            for i in 0..CABLES {
                assert_eq!(s.f_min[i], pl.f_min[i] * scales[i]);
                assert_eq!(s.f_max[i], pl.f_max[i] * scales[i]);
                assert!((s.f_mid[i] - pl.f_mid[i] * scales[i]).abs() < 1e-12 * s.f_max[i]);
            }
            checked += 1;
        }
        assert!(checked > 20, "only {checked} poses had the 8-cable form");
    }

    /// A xorshift generator of uniform draws in [−1, 1) (continuous, so a case within
    /// rounding of a boundary has a chance of order 1e-13).
    fn uniform_draws(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// Seidel's test against the polygon clipping of the same rows (a second algorithm): the
    /// verdicts agree on random strips (a lower and an upper row per direction, interleaved)
    /// and on random single rows, within a box, feasible and not, with no tolerance.
    #[test]
    fn seidel_agrees_with_the_clipped_polygon() {
        let mut uniform = uniform_draws(0x2545_f491_4f6c_dd1d);
        let (mut feasible_cases, mut infeasible_cases) = (0, 0);
        for case in 0..20_000 {
            let mut limits = PlanarLimits::default();
            let strips = case % 2 == 0;
            let rows = if strips { 2 + case % 5 } else { 3 + case % 10 };
            for _ in 0..rows {
                let g = [uniform(), uniform()];
                if strips {
                    let (a, b) = (uniform(), uniform());
                    limits.push([-g[0], -g[1]], -a.min(b));
                    limits.push(g, a.max(b) - 0.3);
                } else {
                    limits.push(g, 0.5 * uniform());
                }
            }
            // |λ_k| ≤ 50 as rows, so both decide the same bounded set (the polygon's square
            // is far larger).
            for g in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
                limits.push(g, 50.0);
            }
            assert!(Strips::of(&limits).is_none());
            let (verdict, tested) = feasible(&limits);
            let clipped = polygon(&limits, &[0.0; CABLES], 1e3).is_some();
            assert_eq!(verdict, clipped, "case {case}: {limits:?}");
            assert_eq!(tested as usize, limits.len());
            if verdict {
                feasible_cases += 1;
            } else {
                infeasible_cases += 1;
            }
        }
        assert!(feasible_cases > 2_000 && infeasible_cases > 2_000);
    }

    /// The strip-at-a-time path against the row-by-row one and the polygon, on a pose's
    /// layout of limits (8 lower rows, then 8 upper): 8 strips with directions spread over a
    /// half-turn (so the set is bounded well inside the polygon's square), random widths and
    /// offsets, a strip of no direction now and then; the three verdicts agree with no
    /// tolerance, feasible (with λ = 0 outside) and not.
    #[test]
    fn the_strip_path_agrees_with_the_row_path_and_the_polygon() {
        let mut uniform = uniform_draws(0x9e37_79b9_7f4a_7c15);
        let (mut feasible_cases, mut infeasible_cases, mut flat_cases) = (0, 0, 0);
        for case in 0..20_000 {
            let mut n = [[0.0; 2]; CABLES];
            let (mut lo, mut hi) = ([0.0; CABLES], [0.0; CABLES]);
            for i in 0..CABLES {
                let angle = (i as f64 + 0.4 * uniform()) * std::f64::consts::PI / 8.0;
                let length = 0.6 + 0.4 * uniform();
                n[i] = [length * angle.cos(), length * angle.sin()];
                // Half-widths from −0.05 (an empty strip now and then) to 0.95.
                let (centre, half_width) = (0.6 * uniform(), 0.45 + 0.5 * uniform());
                lo[i] = centre - half_width;
                hi[i] = centre + half_width;
            }
            if case % 50 == 7 {
                n[case % CABLES] = [0.0, 0.0];
                flat_cases += 1;
            }
            let mut limits = PlanarLimits::default();
            for i in 0..CABLES {
                limits.push([-n[i][0], -n[i][1]], -lo[i]);
            }
            for i in 0..CABLES {
                limits.push(n[i], hi[i]);
            }
            let (verdict, tested) = strips_feasible(&Strips::of(&limits).unwrap());
            let at_zero = limits.h.iter().all(|&v| v >= 0.0);
            let by_rows = at_zero || seidel(&limits);
            let clipped = polygon(&limits, &[0.0; CABLES], 1e3).is_some();
            assert_eq!(verdict, by_rows, "case {case}: {limits:?}");
            assert_eq!(verdict, clipped, "case {case}: {limits:?}");
            assert_eq!(tested, 16);
            // Feasible only through λ = 0 exercises none of the strips: counted in neither.
            match (verdict, at_zero) {
                (true, false) => feasible_cases += 1,
                (false, _) => infeasible_cases += 1,
                (true, true) => {}
            }
        }
        assert!(
            feasible_cases > 1_000 && infeasible_cases > 1_000,
            "{feasible_cases} {infeasible_cases}"
        );
        assert_eq!(flat_cases, 400);
    }

    /// A pose's strips are its rows paired, bit for bit, on the paper's poses and on
    /// another wrench's particular solution.
    #[test]
    fn a_poses_strips_are_its_limit_rows_paired() {
        let mut checked = 0;
        for problem in paper_problems(&paper_poses(4, 3, 3)) {
            let Some(pl) = problem.planar() else { continue };
            let other: [f64; CABLES] = std::array::from_fn(|i| 3.0 * i as f64 - 7.5);
            for particular in [pl.particular, other] {
                let of_rows = Strips::of(&pl.limits_about(&particular, true, 1e-6)).unwrap();
                let direct = pl.strips_about(&particular, 1e-6);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&of_rows.lo), bits(&direct.lo));
                assert_eq!(bits(&of_rows.hi), bits(&direct.hi));
                assert_eq!(of_rows.n, direct.n);
            }
            checked += 1;
        }
        assert!(checked > 20);
    }

    #[test]
    fn clipping_a_square_keeps_labels_and_can_empty_it() {
        let mut limits = PlanarLimits::default();
        limits.push([1.0, 1.0], 0.0);
        let poly = polygon(&limits, &[0.0; CABLES], 0.5).unwrap();
        assert_eq!(poly.len(), 3);
        assert_eq!((0..3).filter(|&k| poly.label(k) == Some(0)).count(), 1);
        limits.push([-1.0, -1.0], -0.5);
        assert!(polygon(&limits, &[0.0; CABLES], 0.5).is_none());
    }

    #[test]
    fn the_centroid_of_a_clipped_square_is_the_triangles() {
        // The square |λ| ≤ 1 cut by λ₀ + λ₁ ≤ 0 is the triangle (−1, −1), (1, −1), (−1, 1),
        // whose centroid is the mean of its vertices, (−1/3, −1/3); a 3 × 1 rectangle's is its
        // centre. Tolerance: rounding of a few operations on O(1) numbers.
        let mut limits = PlanarLimits::default();
        limits.push([1.0, 1.0], 0.0);
        let tri = polygon(&limits, &[0.0; CABLES], 1.0).unwrap();
        let c = tri.centroid().unwrap();
        assert!((c[0] + 1.0 / 3.0).abs() < 1e-15 && (c[1] + 1.0 / 3.0).abs() < 1e-15);
        let mut limits = PlanarLimits::default();
        limits.push([0.0, 1.0], -0.5);
        limits.push([-1.0, 0.0], 0.5);
        limits.push([1.0, 0.0], 2.5);
        limits.push([0.0, -1.0], 1.5);
        let rect = polygon(&limits, &[0.0; CABLES], 10.0).unwrap();
        assert_eq!(rect.vertices().len(), 4);
        let c = rect.centroid().unwrap();
        assert!(
            (c[0] - 1.0).abs() < 1e-14 && (c[1] + 1.0).abs() < 1e-14,
            "{c:?}"
        );
        // A sliver of zero area has none.
        limits.push([0.0, 1.0], -1.0);
        limits.push([0.0, -1.0], 1.0);
        let line = polygon(&limits, &[0.0; CABLES], 10.0);
        assert!(line.is_none_or(|p| p.centroid().is_none()));
    }
}
