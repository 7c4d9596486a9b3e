//! A bounded polytope `P = {λ ∈ ℝʳ : lo ≤ a + B λ ≤ hi}` (m two-sided rows) made explicit: its
//! vertices by exact enumeration, and its volume and centroid by a recursive cone
//! decomposition over its faces. For a tension distribution, `a = f_p`, `B = N` (n × r) and the
//! bounds are the tension limits, so P is the feasible set of the barycenter method for any
//! redundancy r (Lamaury & Gouttefarde, CableCon 2012, construct its vertices for r = 2).
//!
//! **Vertices.** Every vertex makes r linearly independent rows active (a basis).
//! [`Polytope::from_point`] walks P's edges from a point of it: a first vertex by r moves
//! along directions that keep the rows already met, then every basis of every vertex by row
//! exchanges at a vertex and ratio tests along its edges (see the function), at a cost in
//! proportion to the bases: about a hundred for 12 cables at the paper's poses.
//! [`Polytope::new`] needs no point: for each r-subset S of
//! rows, `B_S` is inverted once and the 2ʳ choices of bound per row are searched depth first:
//! with the bounds of the first k rows chosen, every row's value `a_i + B_i λ` is known up to an
//! interval (from the columns of `B B_S⁻¹` of the rows still open), and a branch whose interval
//! misses some row's bounds is cut. A candidate within every bound (slack `1e-9` of the bounds'
//! scale) is a vertex; vertices closer than that slack are one vertex (a degenerate vertex
//! is reached from several subsets), and each keeps the set of rows active on it. The search
//! visits `C(m, r)` subsets of up to `2ʳ` leaves: 924 subsets and 59,136 leaves for 12 cables
//! (r = 6), milliseconds per pose. The two share nothing but the bound arithmetic, and the
//! tests hold each to the other.
//!
//! **Volume and centroid.** A face F of dimension d is the set of vertices sharing some active
//! rows. With its vertex mean as apex (interior to F), F is the union of the pyramids over its
//! facets G, whose d-volume is `vol(G) · h / d` (h: the apex's distance to aff G, measured in
//! aff F) and whose centroid is `apex + d/(d + 1) · (c(G) − apex)`; the facets of F are the
//! largest vertex subsets of F active on one more row whose affine dimension is d − 1. The
//! recursion ends at segments (midpoint, length) and is memoized on vertex sets, since every
//! (d − 2)-face is shared by two facets. The result is exact up to rounding for any convex
//! polytope; a P of lower dimension than r has volume 0 and the vertex mean as its centre.

use nalgebra::DMatrix;
use std::collections::{HashMap, HashSet};

/// The largest dimension handled: the exhaustive enumeration searches `C(m, r) · 2ʳ`
/// candidates, about 6·10⁴ for 12 cables (milliseconds per pose), and more than ten times as
/// many beyond it (r = 8 with 14 cables: 7.7·10⁵); the cone decomposition's face lattice,
/// milliseconds per pose at r = 6 already, grows as fast.
pub const MAX_REDUNDANCY: usize = 6;

/// The most rows: each row has two bounds, one bit each in a `u64` activity mask.
pub const MAX_ROWS: usize = 32;

/// Why a polytope could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolytopeError {
    /// `r` is 0 or above [`MAX_REDUNDANCY`].
    Dimension(usize),
    /// More than [`MAX_ROWS`] rows, or fewer than r.
    Rows(usize),
    /// The bounds are not finite, or a row's lower bound is above its upper one.
    Bounds,
    /// [`Polytope::from_point`]'s start is not a point of P.
    Start,
}

/// The inputs of an enumeration in the form both use: bounds relative to `a`, B row-major.
struct Setup {
    m: usize,
    r: usize,
    /// Row i needs `B_i λ ∈ [l_i, u_i]`.
    l: Vec<f64>,
    u: Vec<f64>,
    /// B row-major.
    rows: Vec<f64>,
    /// The slack within which a bound counts as active and two vertices as one.
    slack: f64,
    /// Pivots below this make a subset of rows dependent.
    pivot_tiny: f64,
}

impl Setup {
    fn new(a: &[f64], b: &DMatrix<f64>, lo: &[f64], hi: &[f64]) -> Result<Setup, PolytopeError> {
        let (m, r) = b.shape();
        if r == 0 || r > MAX_REDUNDANCY {
            return Err(PolytopeError::Dimension(r));
        }
        if m > MAX_ROWS || m < r || a.len() != m || lo.len() != m || hi.len() != m {
            return Err(PolytopeError::Rows(m));
        }
        if !(0..m).all(|i| lo[i].is_finite() && hi[i].is_finite() && lo[i] <= hi[i]) {
            return Err(PolytopeError::Bounds);
        }
        let l: Vec<f64> = (0..m).map(|i| lo[i] - a[i]).collect();
        let u: Vec<f64> = (0..m).map(|i| hi[i] - a[i]).collect();
        let scale = l.iter().chain(&u).fold(1.0f64, |s, v| s.max(v.abs()));
        let row_scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if !(row_scale > 0.0 && row_scale.is_finite()) {
            return Err(PolytopeError::Dimension(r));
        }
        let rows = (0..m)
            .flat_map(|i| (0..r).map(move |j| b[(i, j)]))
            .collect();
        Ok(Setup {
            m,
            r,
            l,
            u,
            rows,
            slack: 1e-9 * scale,
            pivot_tiny: 1e-12 * row_scale,
        })
    }

    /// `values[i] = B_i λ`.
    fn values(&self, lambda: &[f64], values: &mut [f64; MAX_ROWS]) {
        for (v, bi) in values.iter_mut().zip(self.rows.chunks_exact(self.r)) {
            *v = bi.iter().zip(lambda).map(|(x, y)| x * y).sum();
        }
    }

    /// Whether row i's value is within its bounds (up to the slack).
    fn within(&self, i: usize, v: f64) -> bool {
        v >= self.l[i] - self.slack && v <= self.u[i] + self.slack
    }

    /// The bounds tight at a point with row values `values` (bit 2i lower, 2i + 1 upper), or
    /// `None` when the point breaks a bound by more than the slack.
    fn active_mask(&self, values: &[f64; MAX_ROWS]) -> Option<u64> {
        let mut mask = 0u64;
        for (i, &v) in values.iter().enumerate().take(self.m) {
            if !self.within(i, v) {
                return None;
            }
            if v - self.l[i] <= self.slack {
                mask |= 1 << (2 * i);
            }
            if self.u[i] - v <= self.slack {
                mask |= 1 << (2 * i + 1);
            }
        }
        Some(mask)
    }

    /// From a point of P to a vertex: r moves, each along the coordinate direction least in the
    /// span of the rows already hit (made orthogonal to them), in the sense that meets a bound
    /// first (P is bounded: one sense does), stopping on that row. The basis found, as bits.
    fn crash(&self, start: &[f64]) -> Option<u64> {
        let (m, r) = (self.m, self.r);
        let mut x = [0.0; MAX_REDUNDANCY];
        x[..r].copy_from_slice(start);
        let mut hit = [[0.0; MAX_REDUNDANCY]; MAX_REDUNDANCY];
        let mut basis = 0u64;
        let mut used = 0u64;
        for step in 0..r {
            // The coordinate axis with the largest part orthogonal to the rows hit so far.
            let mut best = ([0.0; MAX_REDUNDANCY], 0.0);
            for axis in 0..r {
                let mut d = [0.0; MAX_REDUNDANCY];
                d[axis] = 1.0;
                for _ in 0..2 {
                    for e in &hit[..step] {
                        let along: f64 = (0..r).map(|j| d[j] * e[j]).sum();
                        for j in 0..r {
                            d[j] -= along * e[j];
                        }
                    }
                }
                let norm = (0..r).map(|j| d[j] * d[j]).sum::<f64>().sqrt();
                if norm > best.1 {
                    best = (d, norm);
                }
            }
            let (mut d, norm) = best;
            if !(norm > 1e-6) {
                return None;
            }
            for v in &mut d[..r] {
                *v /= norm;
            }
            let mut values = [0.0; MAX_ROWS];
            self.values(&x[..r], &mut values);
            let tiny = 1e-10;
            // The first bound met along +d or −d: (step, row, upper).
            let mut first: Option<(f64, usize, bool, f64)> = None;
            for sense in [1.0, -1.0] {
                for i in (0..m).filter(|&i| used >> i & 1 == 0) {
                    let g = sense
                        * self.rows[i * r..(i + 1) * r]
                            .iter()
                            .zip(&d)
                            .map(|(a, b)| a * b)
                            .sum::<f64>();
                    let candidate = if g > tiny {
                        Some((((self.u[i] - values[i]) / g).max(0.0), i, true))
                    } else if g < -tiny {
                        Some((((self.l[i] - values[i]) / g).max(0.0), i, false))
                    } else {
                        None
                    };
                    if let Some((t, i, upper)) = candidate {
                        if first.is_none_or(|f| t < f.0) {
                            first = Some((t, i, upper, sense));
                        }
                    }
                }
                if first.is_some() {
                    break;
                }
            }
            let (t, i, upper, sense) = first?;
            for j in 0..r {
                x[j] += sense * t * d[j];
            }
            // The row hit, orthonormalized against the earlier ones, for the next direction.
            let mut e = [0.0; MAX_REDUNDANCY];
            e[..r].copy_from_slice(&self.rows[i * r..(i + 1) * r]);
            for _ in 0..2 {
                for prev in &hit[..step] {
                    let along: f64 = (0..r).map(|j| e[j] * prev[j]).sum();
                    for j in 0..r {
                        e[j] -= along * prev[j];
                    }
                }
            }
            let length = (0..r).map(|j| e[j] * e[j]).sum::<f64>().sqrt();
            if !(length > 0.0) {
                return None;
            }
            for v in &mut e[..r] {
                *v /= length;
            }
            hit[step] = e;
            used |= 1 << i;
            basis |= 1 << (2 * i + upper as usize);
        }
        Some(basis)
    }
}

/// The explicit polytope: its distinct vertices, each with the bounds active on it.
#[derive(Debug, Clone)]
pub struct Polytope {
    dim: usize,
    /// Vertex coordinates, `dim` per vertex.
    coords: Vec<f64>,
    /// Per vertex, bit `2i` set when row i is at its lower bound, `2i + 1` at its upper bound.
    active: Vec<u64>,
    /// The slack within which a bound counts as active and two vertices as one.
    slack: f64,
    /// r-subsets of rows or bases examined.
    examined: u64,
}

impl Polytope {
    /// The polytope `{λ : lo ≤ a + B λ ≤ hi}` for the m × r matrix `b`; `Ok(None)` when it is
    /// empty. It must be bounded (B of full column rank), which the vertex enumeration assumes:
    /// an unbounded set is reported by its vertices alone.
    pub fn new(
        a: &[f64],
        b: &DMatrix<f64>,
        lo: &[f64],
        hi: &[f64],
    ) -> Result<Option<Polytope>, PolytopeError> {
        let setup = Setup::new(a, b, lo, hi)?;
        let (m, r) = (setup.m, setup.r);
        let (l, u, rows) = (&setup.l, &setup.u, &setup.rows);
        let mut poly = Polytope::empty(&setup);
        let l_slack: Vec<f64> = l.iter().map(|v| v - setup.slack).collect();
        let u_slack: Vec<f64> = u.iter().map(|v| v + setup.slack).collect();
        let mut subset: Vec<usize> = (0..r).collect();
        let mut inverse = vec![0.0; r * r];
        // c[i * r + k] = (B B_S⁻¹)_{ik}: how row i moves with the k-th chosen bound.
        let mut c = vec![0.0; m * r];
        let mut t = vec![0.0; r];
        let mut lambda = vec![0.0; r];
        // Row i's range over the bounds of chosen rows k.. (0 beyond the last).
        let mut suffix_lo = vec![0.0; (r + 1) * m];
        let mut suffix_hi = vec![0.0; (r + 1) * m];
        loop {
            poly.examined += 1;
            if invert(rows, r, &subset, &mut inverse, setup.pivot_tiny) {
                for (ci, bi) in c.chunks_exact_mut(r).zip(rows.chunks_exact(r)) {
                    for (k, ck) in ci.iter_mut().enumerate() {
                        *ck = (0..r).map(|j| bi[j] * inverse[j * r + k]).sum();
                    }
                }
                // Choose the bound of each chosen row in turn, keeping every row's range over
                // the choices still open: a branch whose range misses some row's bounds holds no
                // vertex (most branches, for a small P), and a leaf is a candidate vertex.
                for k in (0..r).rev() {
                    let s = subset[k];
                    for i in 0..m {
                        let (x, y) = (c[i * r + k] * l[s], c[i * r + k] * u[s]);
                        suffix_lo[k * m + i] = suffix_lo[(k + 1) * m + i] + x.min(y);
                        suffix_hi[k * m + i] = suffix_hi[(k + 1) * m + i] + x.max(y);
                    }
                }
                let search = Search {
                    m,
                    r,
                    c: &c,
                    suffix_lo: &suffix_lo,
                    suffix_hi: &suffix_hi,
                    l_slack: &l_slack,
                    u_slack: &u_slack,
                };
                let mut partial = [0.0; MAX_ROWS];
                let mut found = Vec::new();
                search.descend(0, &subset, l, u, &mut t, &mut partial, &mut found);
                for t in found.chunks_exact(r) {
                    for j in 0..r {
                        lambda[j] = (0..r).map(|k| inverse[j * r + k] * t[k]).sum();
                    }
                    let mut values = [0.0; MAX_ROWS];
                    setup.values(&lambda, &mut values);
                    poly.add_vertex(&setup, &lambda, &values);
                }
            }
            if !next_subset(&mut subset, m) {
                break;
            }
        }
        Ok((!poly.active.is_empty()).then_some(poly))
    }

    /// The same polytope by pivoting from a point of it, at a cost in proportion to its bases
    /// instead of `C(m, r)`. From `start` (within the bounds up to rounding, such as a
    /// feasibility LP's answer) r moves, each along a direction that keeps the rows already
    /// hit and ending on a new one, reach a vertex and a basis of it (r independent tight
    /// rows). Then, for every basis found: its vertex is recorded; every exchange of one of its
    /// rows for another row tight at that vertex is a basis of the same vertex (the bases of a
    /// vertex are those of a linear matroid, connected under such exchanges); and each of its r
    /// edges (release one row, keep the others) is followed by a ratio test to the rows it
    /// meets first, each of which makes a basis of the next vertex. Every edge at a vertex is
    /// spanned by some basis of it and the graph of a polytope is connected (Balinski), so
    /// every vertex is found, degenerate ones included. `Err(PolytopeError::Start)` when
    /// `start` is outside the bounds by more than the slack or no vertex is reached from it;
    /// [`Polytope::new`] then decides.
    pub fn from_point(
        a: &[f64],
        b: &DMatrix<f64>,
        lo: &[f64],
        hi: &[f64],
        start: &[f64],
    ) -> Result<Polytope, PolytopeError> {
        let setup = Setup::new(a, b, lo, hi)?;
        let (m, r) = (setup.m, setup.r);
        if start.len() != r || !start.iter().all(|x| x.is_finite()) {
            return Err(PolytopeError::Start);
        }
        let mut values = [0.0; MAX_ROWS];
        setup.values(start, &mut values);
        if (0..m).any(|i| !setup.within(i, values[i])) {
            return Err(PolytopeError::Start);
        }
        let first = setup.crash(start).ok_or(PolytopeError::Start)?;
        let mut poly = Polytope::empty(&setup);
        let mut seen: HashSet<u64> = HashSet::new();
        let mut by_mask: HashMap<u64, usize> = HashMap::new();
        let mut pending = vec![first];
        seen.insert(first);
        let (mut inverse, mut c) = (
            [0.0; MAX_REDUNDANCY * MAX_REDUNDANCY],
            [0.0; MAX_ROWS * MAX_REDUNDANCY],
        );
        let (mut subset, mut upper, mut t) = (
            [0usize; MAX_REDUNDANCY],
            [false; MAX_REDUNDANCY],
            [0.0; MAX_REDUNDANCY],
        );
        let mut lambda = [0.0; MAX_REDUNDANCY];
        while let Some(basis) = pending.pop() {
            poly.examined += 1;
            // Decode: rows in increasing order, each at its lower or upper bound.
            let mut bits = basis;
            for k in 0..r {
                let bit = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                (subset[k], upper[k]) = (bit / 2, bit % 2 == 1);
                t[k] = if upper[k] {
                    setup.u[subset[k]]
                } else {
                    setup.l[subset[k]]
                };
            }
            if !invert(&setup.rows, r, &subset[..r], &mut inverse, setup.pivot_tiny) {
                continue;
            }
            for j in 0..r {
                lambda[j] = (0..r).map(|k| inverse[j * r + k] * t[k]).sum();
            }
            setup.values(&lambda[..r], &mut values);
            let Some(mask) = setup.active_mask(&values) else {
                // Rounding put this basis's point outside P: not a feasible basis.
                continue;
            };
            poly.record(&lambda[..r], mask, &mut by_mask);
            for (ci, bi) in c
                .chunks_exact_mut(r)
                .zip(setup.rows.chunks_exact(r))
                .take(m)
            {
                for (k, ck) in ci.iter_mut().enumerate() {
                    *ck = (0..r).map(|j| bi[j] * inverse[j * r + k]).sum();
                }
            }
            let in_basis = |i: usize| subset[..r].contains(&i);
            let mut push = |next: u64| {
                if seen.insert(next) {
                    pending.push(next);
                }
            };
            for k in 0..r {
                let leaving = 1u64 << (2 * subset[k] + upper[k] as usize);
                let column_scale = (0..m).fold(1.0f64, |s, i| s.max(c[i * r + k].abs()));
                let tiny = 1e-10 * column_scale;
                // Exchanges at this vertex: any other tight row independent of the kept ones.
                for i in (0..m).filter(|&i| !in_basis(i) && c[i * r + k].abs() > tiny) {
                    for side in 0..2 {
                        if mask >> (2 * i + side) & 1 == 1 {
                            push(basis & !leaving | 1 << (2 * i + side));
                        }
                    }
                }
                // The edge releasing row k into P: row k moves off its bound, the other kept
                // rows stay; every row's rate along it is ±c[i][k].
                let sign = if upper[k] { -1.0 } else { 1.0 };
                let s = subset[k];
                let mut step = setup.u[s] - setup.l[s];
                for i in (0..m).filter(|&i| !in_basis(i)) {
                    let g = sign * c[i * r + k];
                    if g > tiny {
                        step = step.min(((setup.u[i] - values[i]) / g).max(0.0));
                    } else if g < -tiny {
                        step = step.min(((setup.l[i] - values[i]) / g).max(0.0));
                    }
                }
                if step <= setup.slack {
                    // A degenerate direction: its vertex is this one, whose bases the
                    // exchanges above reach.
                    continue;
                }
                // Every row the edge meets at its end enters in place of row k.
                if step >= setup.u[s] - setup.l[s] - setup.slack {
                    push(basis & !leaving | 1 << (2 * s + !upper[k] as usize));
                }
                for i in (0..m).filter(|&i| !in_basis(i)) {
                    let g = sign * c[i * r + k];
                    let end = values[i] + step * g;
                    if g > tiny && setup.u[i] - end <= setup.slack {
                        push(basis & !leaving | 1 << (2 * i + 1));
                    } else if g < -tiny && end - setup.l[i] <= setup.slack {
                        push(basis & !leaving | 1 << (2 * i));
                    }
                }
            }
        }
        if poly.active.is_empty() {
            return Err(PolytopeError::Start);
        }
        Ok(poly)
    }

    fn empty(setup: &Setup) -> Polytope {
        Polytope {
            dim: setup.r,
            coords: Vec::new(),
            active: Vec::new(),
            slack: setup.slack,
            examined: 0,
        }
    }

    /// Records a vertex with its tight bounds `mask`, merging it with an equal vertex (found by
    /// its mask, else by its coordinates).
    fn record(&mut self, lambda: &[f64], mask: u64, by_mask: &mut HashMap<u64, usize>) {
        by_mask
            .entry(mask)
            .or_insert_with(|| self.merge(lambda, mask));
    }

    /// Index of the vertex at `lambda` (within the slack), added with `mask` if new, `mask`
    /// merged into its tight bounds otherwise.
    fn merge(&mut self, lambda: &[f64], mask: u64) -> usize {
        let r = self.dim;
        for k in 0..self.active.len() {
            let same = (0..r).all(|j| (self.coords[k * r + j] - lambda[j]).abs() <= self.slack);
            if same {
                self.active[k] |= mask;
                return k;
            }
        }
        self.coords.extend_from_slice(lambda);
        self.active.push(mask);
        self.active.len() - 1
    }

    /// Records λ (its rows' values `values`) if it is within every bound, merging it with an
    /// equal vertex.
    fn add_vertex(&mut self, setup: &Setup, lambda: &[f64], values: &[f64; MAX_ROWS]) {
        if let Some(mask) = setup.active_mask(values) {
            self.merge(lambda, mask);
        }
    }

    /// Number of distinct vertices.
    pub fn vertex_count(&self) -> usize {
        self.active.len()
    }

    /// Vertex `k`'s coordinates.
    pub fn vertex(&self, k: usize) -> &[f64] {
        &self.coords[k * self.dim..(k + 1) * self.dim]
    }

    /// What the enumeration examined: r-subsets of rows ([`Polytope::new`]) or bases
    /// ([`Polytope::from_point`]).
    pub(crate) fn candidates_examined(&self) -> u64 {
        self.examined
    }

    /// The mean of the vertices.
    pub fn vertex_mean(&self) -> Vec<f64> {
        self.mean(&(0..self.vertex_count() as u32).collect::<Vec<_>>())
    }

    fn mean(&self, set: &[u32]) -> Vec<f64> {
        let mut out = vec![0.0; self.dim];
        for &k in set {
            for (o, v) in out.iter_mut().zip(self.vertex(k as usize)) {
                *o += v;
            }
        }
        for o in &mut out {
            *o /= set.len() as f64;
        }
        out
    }

    /// The dimension of the affine hull of the vertices in `set`.
    pub(crate) fn affine_dimension(&self, set: &[u32]) -> usize {
        self.affine_basis(set).len
    }

    /// An orthonormal basis of the directions of the affine hull of `set`: Gram–Schmidt with
    /// pivoting, each new direction the vertex farthest from the span so far (then
    /// re-orthogonalized); it stops when the farthest is within 1e-9 of the set's spread (or the
    /// slack). Pivoting makes the result independent of the vertices' order: taking them in
    /// order let two nearly coincident vertices set a first direction whose rounding
    /// (relative 1e-9 / their distance) left a real facet looking one dimension too large,
    /// and the cone decomposition then skipped it.
    fn affine_basis(&self, set: &[u32]) -> Basis {
        let r = self.dim;
        let origin = self.vertex(set[0] as usize);
        let mut residual: Vec<f64> = Vec::with_capacity(set.len() * r);
        for &k in set {
            residual.extend(
                self.vertex(k as usize)
                    .iter()
                    .zip(origin)
                    .map(|(v, o)| v - o),
            );
        }
        let spread = residual.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let tiny = (1e-9 * spread).max(self.slack);
        let mut basis = Basis {
            e: [[0.0; MAX_REDUNDANCY]; MAX_REDUNDANCY],
            len: 0,
        };
        while basis.len < r {
            let (mut far, mut far_norm) = (0, 0.0);
            for (x, d) in residual.chunks_exact(r).enumerate() {
                let norm = d.iter().map(|v| v * v).sum::<f64>();
                if norm > far_norm {
                    (far, far_norm) = (x, norm);
                }
            }
            if far_norm.sqrt() <= tiny {
                break;
            }
            let mut e = [0.0; MAX_REDUNDANCY];
            e[..r].copy_from_slice(&residual[far * r..(far + 1) * r]);
            basis.remove_from(&mut e[..r]);
            let norm = e[..r].iter().map(|x| x * x).sum::<f64>().sqrt();
            for x in &mut e[..r] {
                *x /= norm;
            }
            for d in residual.chunks_exact_mut(r) {
                let dot: f64 = d.iter().zip(&e).map(|(x, y)| x * y).sum();
                for (x, y) in d.iter_mut().zip(&e) {
                    *x -= dot * y;
                }
            }
            basis.e[basis.len] = e;
            basis.len += 1;
        }
        basis
    }

    /// The r-dimensional volume and the centroid of P; a P of lower dimension has volume 0 and
    /// its vertex mean as centre.
    pub fn volume_and_centroid(&self) -> (f64, Vec<f64>) {
        let all: Vec<u32> = (0..self.vertex_count() as u32).collect();
        if self.affine_dimension(&all) < self.dim {
            return (0.0, self.vertex_mean());
        }
        let mut memo = HashMap::new();
        let (volume, centroid) = self.face(&all, self.dim, &mut memo);
        (volume, centroid[..self.dim].to_vec())
    }

    /// d-volume and centroid of the d-dimensional face with vertices `set`. `memo` keeps, per
    /// vertex set met as a candidate facet, its affine basis and, once computed, its measure:
    /// every (d − 2)-face is shared by two facets, and each candidate set is met from every
    /// face above it.
    fn face(&self, set: &[u32], d: usize, memo: &mut HashMap<Vec<u32>, Face>) -> (f64, Point) {
        let r = self.dim;
        let mut point = [0.0; MAX_REDUNDANCY];
        if d == 0 {
            point[..r].copy_from_slice(self.vertex(set[0] as usize));
            return (1.0, point);
        }
        if d == 1 {
            // A segment: its two extreme vertices are the farthest pair.
            let (mut best, mut ends) = (-1.0, (set[0], set[0]));
            for (x, &i) in set.iter().enumerate() {
                for &j in &set[x + 1..] {
                    let dist = distance(self.vertex(i as usize), self.vertex(j as usize));
                    if dist > best {
                        best = dist;
                        ends = (i, j);
                    }
                }
            }
            let (a, b) = (self.vertex(ends.0 as usize), self.vertex(ends.1 as usize));
            for j in 0..r {
                point[j] = 0.5 * (a[j] + b[j]);
            }
            return (best.max(0.0), point);
        }
        if let Some(Face {
            measure: Some(hit), ..
        }) = memo.get(set)
        {
            return *hit;
        }
        let common = set
            .iter()
            .fold(u64::MAX, |acc, &k| acc & self.active[k as usize]);
        let touched = set
            .iter()
            .fold(0u64, |acc, &k| acc | self.active[k as usize]);
        let mut apex = [0.0; MAX_REDUNDANCY];
        apex[..r].copy_from_slice(&self.mean(set));
        let (mut volume, mut moment) = (0.0, [0.0; MAX_REDUNDANCY]);
        let mut seen: Vec<Vec<u32>> = Vec::new();
        let mut bits = touched & !common;
        while bits != 0 {
            let j = bits.trailing_zeros();
            bits &= bits - 1;
            let facet: Vec<u32> = set
                .iter()
                .copied()
                .filter(|&k| self.active[k as usize] >> j & 1 == 1)
                .collect();
            if facet.len() < d || seen.contains(&facet) {
                continue;
            }
            let basis = match memo.get(&facet) {
                Some(face) => face.basis,
                None => {
                    let basis = self.affine_basis(&facet);
                    memo.insert(
                        facet.clone(),
                        Face {
                            basis,
                            measure: None,
                        },
                    );
                    basis
                }
            };
            if basis.len != d - 1 {
                continue;
            }
            // The apex's distance to aff(facet).
            let mut off = [0.0; MAX_REDUNDANCY];
            let v0 = self.vertex(facet[0] as usize);
            for x in 0..r {
                off[x] = apex[x] - v0[x];
            }
            basis.remove_from(&mut off[..r]);
            let height = off[..r].iter().map(|x| x * x).sum::<f64>().sqrt();
            let (base, centre) = self.face(&facet, d - 1, memo);
            seen.push(facet);
            let piece = base * height / d as f64;
            let ratio = d as f64 / (d as f64 + 1.0);
            volume += piece;
            for x in 0..r {
                moment[x] += piece * (apex[x] + ratio * (centre[x] - apex[x]));
            }
        }
        let centroid = if volume > 0.0 {
            let mut c = [0.0; MAX_REDUNDANCY];
            for x in 0..r {
                c[x] = moment[x] / volume;
            }
            c
        } else {
            apex
        };
        let measure = Some((volume, centroid));
        // Every set but P's own was entered by the face above it.
        if let Some(face) = memo.get_mut(set) {
            face.measure = measure;
        }
        (volume, centroid)
    }
}

/// A point of the r-dimensional space (entries beyond r unused).
type Point = [f64; MAX_REDUNDANCY];

/// An orthonormal basis of up to r directions (the first `len` rows of `e`).
#[derive(Debug, Clone, Copy)]
struct Basis {
    e: [[f64; MAX_REDUNDANCY]; MAX_REDUNDANCY],
    len: usize,
}

impl Basis {
    /// Removes from `x` its part in the span (twice: re-orthogonalization).
    fn remove_from(&self, x: &mut [f64]) {
        for _ in 0..2 {
            for e in &self.e[..self.len] {
                let dot: f64 = x.iter().zip(e).map(|(a, b)| a * b).sum();
                for (a, b) in x.iter_mut().zip(e) {
                    *a -= dot * b;
                }
            }
        }
    }
}

/// What the cone decomposition knows of one vertex set: its affine basis, and its measure and
/// centroid once computed.
#[derive(Debug, Clone, Copy)]
struct Face {
    basis: Basis,
    measure: Option<(f64, Point)>,
}

/// The depth-first choice of bounds for one subset of rows (see [`Polytope::new`]).
struct Search<'a> {
    m: usize,
    r: usize,
    c: &'a [f64],
    suffix_lo: &'a [f64],
    suffix_hi: &'a [f64],
    l_slack: &'a [f64],
    u_slack: &'a [f64],
}

impl Search<'_> {
    /// Tries both bounds of chosen row k given `partial` (each row's value from rows 0..k),
    /// pushing every surviving leaf's bounds `t` onto `found`.
    #[allow(clippy::too_many_arguments)]
    fn descend(
        &self,
        k: usize,
        subset: &[usize],
        l: &[f64],
        u: &[f64],
        t: &mut [f64],
        partial: &mut [f64; MAX_ROWS],
        found: &mut Vec<f64>,
    ) {
        let (m, r) = (self.m, self.r);
        if k == r {
            found.extend_from_slice(t);
            return;
        }
        let s = subset[k];
        for bound in [l[s], u[s]] {
            let mut next = *partial;
            let mut alive = true;
            for i in 0..m {
                next[i] += self.c[i * r + k] * bound;
                let lo = next[i] + self.suffix_lo[(k + 1) * m + i];
                let hi = next[i] + self.suffix_hi[(k + 1) * m + i];
                alive &= hi >= self.l_slack[i] && lo <= self.u_slack[i];
            }
            if alive {
                t[k] = bound;
                self.descend(k + 1, subset, l, u, t, &mut next, found);
            }
            if l[s] == u[s] {
                break;
            }
        }
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The next r-subset of `0..m` in lexicographic order; `false` after the last.
fn next_subset(subset: &mut [usize], m: usize) -> bool {
    let r = subset.len();
    let mut k = r;
    while k > 0 {
        k -= 1;
        if subset[k] < m - r + k {
            subset[k] += 1;
            for j in k + 1..r {
                subset[j] = subset[j - 1] + 1;
            }
            return true;
        }
    }
    false
}

/// `inverse` (row-major r × r) := B_S⁻¹ for the rows `subset` of the row-major `rows`, by
/// Gauss–Jordan with partial pivoting; `false` when a pivot is below `tiny` (the rows are
/// dependent: no vertex).
fn invert(rows: &[f64], r: usize, subset: &[usize], inverse: &mut [f64], tiny: f64) -> bool {
    let mut a = [0.0f64; MAX_REDUNDANCY * MAX_REDUNDANCY];
    for (x, &i) in subset.iter().enumerate() {
        a[x * r..(x + 1) * r].copy_from_slice(&rows[i * r..(i + 1) * r]);
    }
    for (x, v) in inverse.iter_mut().enumerate() {
        *v = if x % (r + 1) == 0 { 1.0 } else { 0.0 };
    }
    for col in 0..r {
        let pivot = (col..r)
            .max_by(|&p, &q| a[p * r + col].abs().total_cmp(&a[q * r + col].abs()))
            .expect("col < r");
        if a[pivot * r + col].abs() <= tiny {
            return false;
        }
        if pivot != col {
            for j in 0..r {
                a.swap(pivot * r + j, col * r + j);
                inverse.swap(pivot * r + j, col * r + j);
            }
        }
        let inv = 1.0 / a[col * r + col];
        for j in 0..r {
            a[col * r + j] *= inv;
            inverse[col * r + j] *= inv;
        }
        for row in 0..r {
            if row != col {
                let factor = a[row * r + col];
                if factor != 0.0 {
                    for j in 0..r {
                        a[row * r + j] -= factor * a[col * r + j];
                        inverse[row * r + j] -= factor * inverse[col * r + j];
                    }
                }
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(r: usize, side: f64) -> Polytope {
        let b = DMatrix::identity(r, r);
        Polytope::new(&vec![0.0; r], &b, &vec![1.0; r], &vec![1.0 + side; r])
            .unwrap()
            .unwrap()
    }

    #[test]
    fn subsets_are_enumerated_once_each() {
        let mut s = vec![0, 1, 2];
        let mut count = 1;
        while next_subset(&mut s, 6) {
            count += 1;
        }
        assert_eq!(count, 20);
    }

    #[test]
    fn a_cube_has_its_vertices_volume_and_centre() {
        for r in 1..=MAX_REDUNDANCY {
            let p = cube(r, 2.0);
            assert_eq!(p.vertex_count(), 1 << r);
            let (v, c) = p.volume_and_centroid();
            assert!((v - 2f64.powi(r as i32)).abs() < 1e-9, "r {r}: volume {v}");
            assert!(c.iter().all(|x| (x - 2.0).abs() < 1e-12), "r {r}: {c:?}");
        }
    }

    /// The same vertices in other orders give the same volume and centroid (to 1e-9
    /// relative, rounding of sums taken in another order): the feasible sets of the symmetric
    /// 12-cable CoGiRo variant, whose vertices where more than six bounds meet once made the
    /// cone decomposition lose up to 9 % of the volume in some orders (see `affine_basis`).
    #[test]
    fn the_volume_does_not_depend_on_the_vertices_order() {
        let robot = crate::workloads::cogiro_variant(12);
        let poses = crate::workloads::paper_poses(5, 3, 3);
        let mut seed = 12345u64;
        let mut checked = 0;
        for p in crate::workloads::problems_of(&robot, &poses) {
            let ns = p.nullspace().unwrap();
            let (a, b) = (ns.particular.as_slice(), &ns.basis);
            let Some(poly) = Polytope::new(a, b, p.f_min.as_slice(), p.f_max.as_slice()).unwrap()
            else {
                continue;
            };
            let (volume, centre) = poly.volume_and_centroid();
            let n = poly.vertex_count();
            for _ in 0..4 {
                let mut order: Vec<usize> = (0..n).collect();
                for i in (1..n).rev() {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    order.swap(i, (seed >> 33) as usize % (i + 1));
                }
                let mut shuffled = poly.clone();
                shuffled.coords = order
                    .iter()
                    .flat_map(|&k| poly.vertex(k).to_vec())
                    .collect();
                shuffled.active = order.iter().map(|&k| poly.active[k]).collect();
                let (v, c) = shuffled.volume_and_centroid();
                assert!((v - volume).abs() <= 1e-9 * volume, "{v} vs {volume}");
                let scale = centre.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                assert!(c
                    .iter()
                    .zip(&centre)
                    .all(|(x, y)| (x - y).abs() <= 1e-9 * scale));
            }
            checked += 1;
        }
        assert!(checked >= 5, "only {checked} non-empty sets");
    }
}
