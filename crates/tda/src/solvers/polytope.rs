//! A bounded polytope `P = {λ ∈ ℝʳ : lo ≤ a + B λ ≤ hi}` (m two-sided rows) made explicit: its
//! vertices by exact enumeration, and its volume and centroid by a recursive cone
//! decomposition over its faces. For a tension distribution, `a = f_p`, `B = N` (n × r) and the
//! bounds are the tension limits, so P is the feasible set of the barycenter method for any
//! redundancy r (Lamaury & Gouttefarde, CableCon 2012, construct its vertices for r = 2).
//!
//! **Vertices.** Every vertex makes r linearly independent rows active. For each r-subset S of
//! rows, `B_S` is inverted once and the 2ʳ choices of bound per row are searched depth first:
//! with the bounds of the first k rows chosen, every row's value `a_i + B_i λ` is known up to an
//! interval (from the columns of `B B_S⁻¹` of the rows still open), and a branch whose interval
//! misses some row's bounds is cut. A candidate within every bound (slack `1e-9` of the bounds'
//! scale) is a vertex; vertices closer than that slack are one vertex (a degenerate vertex
//! is reached from several subsets), and each keeps the set of rows active on it. The search
//! visits `C(m, r)` subsets of up to `2ʳ` leaves: 924 subsets and 59,136 leaves for 12 cables
//! (r = 6), milliseconds per pose, and about four times more per extra cable beyond that, which
//! is why [`MAX_REDUNDANCY`] is 6.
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
use std::collections::HashMap;

/// The largest dimension handled: the vertex enumeration searches `C(m, r) · 2ʳ` candidates,
/// about 6·10⁴ for 12 cables (milliseconds per pose), and more than ten times as many beyond it
/// (r = 8 with 14 cables: 7.7·10⁵, and a face lattice to match).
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
    /// r-subsets of rows examined.
    subsets: u64,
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
        // Bounds relative to a: row i needs B_i λ ∈ [l_i, u_i].
        let l: Vec<f64> = (0..m).map(|i| lo[i] - a[i]).collect();
        let u: Vec<f64> = (0..m).map(|i| hi[i] - a[i]).collect();
        let scale = l.iter().chain(&u).fold(1.0f64, |s, v| s.max(v.abs()));
        let slack = 1e-9 * scale;
        let row_scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if row_scale == 0.0 {
            return Err(PolytopeError::Dimension(r));
        }
        let mut poly = Polytope {
            dim: r,
            coords: Vec::new(),
            active: Vec::new(),
            slack,
            subsets: 0,
        };
        // B row-major, and the bounds widened by the slack for the quick test.
        let rows: Vec<f64> = (0..m)
            .flat_map(|i| (0..r).map(move |j| b[(i, j)]))
            .collect();
        let l_slack: Vec<f64> = l.iter().map(|v| v - slack).collect();
        let u_slack: Vec<f64> = u.iter().map(|v| v + slack).collect();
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
            poly.subsets += 1;
            if invert(&rows, r, &subset, &mut inverse, 1e-12 * row_scale) {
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
                search.descend(0, &subset, &l, &u, &mut t, &mut partial, &mut found);
                for t in found.chunks_exact(r) {
                    for j in 0..r {
                        lambda[j] = (0..r).map(|k| inverse[j * r + k] * t[k]).sum();
                    }
                    poly.add_vertex(b, &l, &u, &lambda);
                }
            }
            if !next_subset(&mut subset, m) {
                break;
            }
        }
        Ok((!poly.active.is_empty()).then_some(poly))
    }

    /// Records λ if it is within every bound, merging it with an equal vertex.
    fn add_vertex(&mut self, b: &DMatrix<f64>, l: &[f64], u: &[f64], lambda: &[f64]) {
        let (m, r) = b.shape();
        let mut mask = 0u64;
        for i in 0..m {
            let v: f64 = (0..r).map(|j| b[(i, j)] * lambda[j]).sum();
            if v < l[i] - self.slack || v > u[i] + self.slack {
                return;
            }
            if v - l[i] <= self.slack {
                mask |= 1 << (2 * i);
            }
            if u[i] - v <= self.slack {
                mask |= 1 << (2 * i + 1);
            }
        }
        for k in 0..self.active.len() {
            let same = (0..r).all(|j| (self.coords[k * r + j] - lambda[j]).abs() <= self.slack);
            if same {
                self.active[k] |= mask;
                return;
            }
        }
        self.coords.extend_from_slice(lambda);
        self.active.push(mask);
    }

    /// Dimension r of the space.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of distinct vertices.
    pub fn vertex_count(&self) -> usize {
        self.active.len()
    }

    /// Vertex `k`'s coordinates.
    pub fn vertex(&self, k: usize) -> &[f64] {
        &self.coords[k * self.dim..(k + 1) * self.dim]
    }

    /// The r-subsets of rows the enumeration examined.
    pub fn subsets_examined(&self) -> u64 {
        self.subsets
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
    pub fn affine_dimension(&self, set: &[u32]) -> usize {
        self.affine_basis(set).len()
    }

    /// An orthonormal basis of the directions of the affine hull of `set` (Gram–Schmidt with
    /// re-orthogonalization; a direction shorter than 1e-9 of the set's spread is dropped).
    fn affine_basis(&self, set: &[u32]) -> Vec<Vec<f64>> {
        let r = self.dim;
        let origin = self.vertex(set[0] as usize);
        let spread = set
            .iter()
            .flat_map(|&k| {
                self.vertex(k as usize)
                    .iter()
                    .zip(origin)
                    .map(|(v, o)| (v - o).abs())
            })
            .fold(0.0f64, f64::max);
        let tiny = 1e-9 * spread.max(self.slack);
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for &k in &set[1..] {
            if basis.len() == r {
                break;
            }
            let mut d: Vec<f64> = self
                .vertex(k as usize)
                .iter()
                .zip(origin)
                .map(|(v, o)| v - o)
                .collect();
            for _ in 0..2 {
                for e in &basis {
                    let dot: f64 = d.iter().zip(e).map(|(x, y)| x * y).sum();
                    for (x, y) in d.iter_mut().zip(e) {
                        *x -= dot * y;
                    }
                }
            }
            let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > tiny.max(self.slack) {
                basis.push(d.into_iter().map(|x| x / norm).collect());
            }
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
        self.face(&all, self.dim, &mut memo)
    }

    /// d-volume and centroid of the d-dimensional face with vertices `set`.
    fn face(
        &self,
        set: &[u32],
        d: usize,
        memo: &mut HashMap<Vec<u32>, (f64, Vec<f64>)>,
    ) -> (f64, Vec<f64>) {
        if d == 0 {
            return (1.0, self.vertex(set[0] as usize).to_vec());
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
            return (best.max(0.0), self.mean(&[ends.0, ends.1]));
        }
        if let Some(hit) = memo.get(set) {
            return hit.clone();
        }
        let common = set
            .iter()
            .fold(u64::MAX, |acc, &k| acc & self.active[k as usize]);
        let touched = set
            .iter()
            .fold(0u64, |acc, &k| acc | self.active[k as usize]);
        let apex = self.mean(set);
        let (mut volume, mut moment) = (0.0, vec![0.0; self.dim]);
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
            let basis = self.affine_basis(&facet);
            if basis.len() != d - 1 {
                continue;
            }
            // The apex's distance to aff(facet).
            let mut off: Vec<f64> = apex
                .iter()
                .zip(self.vertex(facet[0] as usize))
                .map(|(x, y)| x - y)
                .collect();
            for e in &basis {
                let dot: f64 = off.iter().zip(e).map(|(x, y)| x * y).sum();
                for (x, y) in off.iter_mut().zip(e) {
                    *x -= dot * y;
                }
            }
            let height = off.iter().map(|x| x * x).sum::<f64>().sqrt();
            let (base, centre) = self.face(&facet, d - 1, memo);
            seen.push(facet);
            let piece = base * height / d as f64;
            let ratio = d as f64 / (d as f64 + 1.0);
            volume += piece;
            for ((mo, c), a) in moment.iter_mut().zip(&centre).zip(&apex) {
                *mo += piece * (a + ratio * (c - a));
            }
        }
        let centroid = if volume > 0.0 {
            moment.iter().map(|x| x / volume).collect()
        } else {
            apex
        };
        memo.insert(set.to_vec(), (volume, centroid.clone()));
        (volume, centroid)
    }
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
}
