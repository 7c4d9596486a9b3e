//! The distance between two convex bodies given by their support functions: the
//! Gilbert–Johnson–Keerthi iteration (E. G. Gilbert, D. W. Johnson, S. S. Keerthi, "A fast
//! procedure for computing the distance between complex objects in three-dimensional space",
//! *IEEE Journal of Robotics and Automation* 4(2), 1988), used for the platform body against the
//! environment's boxes.
//!
//! # Equations
//! The distance between convex sets A and B is the norm of the point of the Minkowski
//! difference `D = A − B` nearest the origin. D's support in direction `u` is
//! `s_D(u) = s_A(u) − s_B(−u)`, with `s_X(u) ∈ argmax_{x ∈ X} u·x`. From a point `x ∈ D`, each
//! step takes `w = s_D(−x)`, adds it to a simplex of at most four points of D, and replaces `x`
//! by the point of the simplex's hull nearest the origin, keeping only the simplex points that
//! carry it. `x·w / ‖x‖` is a lower bound of the distance and `‖x‖` an upper one; the iteration
//! stops when they agree to `RELATIVE` (`‖x‖² − x·w ≤ RELATIVE ‖x‖²`), when `‖x‖` stops
//! decreasing (rounding), or when the origin is in the simplex (the bodies meet: distance 0).
//! For polytopes it ends after finitely many steps.
//!
//! The nearest point of a simplex of at most four points is found by the definition: over
//! its nonempty subsets, the point of least norm of each subset's affine hull (a Gram system of
//! at most 3 × 3, by Cramer's rule) that lies in the subset's hull (barycentric coordinates
//! ≥ 0); the least of those is the nearest point of the whole hull. Only the subsets holding
//! the newest point need be tried: the previous point `x` was nearest on the old simplex and
//! `w` improves on it (`x·w < ‖x‖²`), so the new nearest point carries `w` (a property the
//! iteration's convergence proof in Gilbert et al. rests on). At most seven small systems a
//! step besides the newest point alone: no case analysis to get wrong. Should `MAX_STEPS`
//! ever be reached, the upper bound `‖x‖²` is returned; a platform body against a box takes a
//! few steps.

use nalgebra::Vector3;

/// Lower and upper bounds agree to this relative gap (on the squared distance) at the end.
const RELATIVE: f64 = 1e-12;

/// A bound on the iterations.
const MAX_STEPS: usize = 64;

/// The squared distance between convex sets A and B given by their support functions
/// (`support_a(u)` a point of A maximizing `u·x`, likewise `support_b`). `towards`, a guess of
/// the direction from B to A (the centres' difference, say), picks the first point; `scale`,
/// the bodies' size, sets what counts as the origin being reached (`1e-12 · scale`). Zero when
/// they meet.
pub fn squared_distance(
    support_a: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    support_b: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    towards: &Vector3<f64>,
    scale: f64,
) -> f64 {
    let support = |u: &Vector3<f64>| support_a(u) - support_b(&-u);
    let touching = (1e-12 * scale).powi(2);
    let start = if towards.norm_squared() > 0.0 {
        -towards
    } else {
        Vector3::x()
    };
    let mut x = support(&start);
    let mut simplex = [x, Vector3::zeros(), Vector3::zeros(), Vector3::zeros()];
    let mut len = 1;
    let mut best = x.norm_squared();
    for _ in 0..MAX_STEPS {
        if best <= touching {
            return 0.0;
        }
        let w = support(&-x);
        if best - x.dot(&w) <= RELATIVE * best {
            break;
        }
        simplex[len] = w;
        let (nearest, kept, count) = nearest_in_simplex(&simplex[..len + 1]);
        (simplex, len) = (kept, count);
        let norm = nearest.norm_squared();
        if len == 4 {
            // The origin is inside a tetrahedron of D.
            return 0.0;
        }
        if norm >= best {
            // Rounding: no progress is possible.
            break;
        }
        x = nearest;
        best = norm;
    }
    best
}

/// The point of the hull of `points` (1 to 4, the last one the newest) nearest the origin
/// among the subsets holding the newest point, and the points (and their number) of the
/// subset whose relative interior carries it (module documentation). Every subset's system
/// is formed from the points' dot products, computed once.
fn nearest_in_simplex(points: &[Vector3<f64>]) -> (Vector3<f64>, [Vector3<f64>; 4], usize) {
    let n = points.len();
    let newest = n - 1;
    let mut dots = [[0.0; 4]; 4];
    for i in 0..n {
        for j in i..n {
            dots[i][j] = points[i].dot(&points[j]);
            dots[j][i] = dots[i][j];
        }
    }
    // The newest point alone is always a candidate: (norm², members, their weights).
    let mut best = (dots[newest][newest], [newest; 4], 1, [1.0, 0.0, 0.0, 0.0]);
    for older in 1u32..(1 << newest) {
        let mut members = [newest; 4];
        let mut count = 0;
        for i in 0..newest {
            if older & (1 << i) != 0 {
                members[count] = i;
                count += 1;
            }
        }
        members[count] = newest;
        count += 1;
        let Some(weights) = barycentric(&dots, &members[..count]) else {
            continue;
        };
        // The affine hull's nearest point x is orthogonal to its edges, so x·p_j is the same
        // for every member and ‖x‖² = Σ λ_j x·p_j = x·p_0 = Σ λ_j p_j·p_0.
        let base = members[0];
        let norm: f64 = (0..count)
            .map(|a| weights[a] * dots[members[a]][base])
            .sum();
        // A smaller subset wins ties: it is the simpler simplex for the next step.
        if norm < best.0 || (norm == best.0 && count < best.2) {
            best = (norm, members, count, weights);
        }
    }
    let (_, members, count, weights) = best;
    let mut kept = [Vector3::zeros(); 4];
    let mut point = Vector3::zeros();
    for k in 0..count {
        kept[k] = points[members[k]];
        point += points[members[k]] * weights[k];
    }
    (point, kept, count)
}

/// The barycentric weights of the point of least norm of the affine hull of the `members`
/// (2 to 4 indices into the dot-product table), if they are affinely independent (the Gram
/// determinant of the m edges above `1e-12 · max ‖e_j‖^{2m}`) and the point lies in their
/// convex hull (every weight ≥ −1e-12); `None` otherwise. With the first
/// member as base and `e_j = p_j − p_0`, the normal equations `G μ = r` read
/// `G_ij = p_i·p_j − p_i·p_0 − p_j·p_0 + p_0·p_0` and `r_i = p_0·p_0 − p_i·p_0`, solved by
/// Cramer's rule; an affinely dependent subset (a flat triangle or tetrahedron, a point
/// repeated) has a Gram determinant of rounding, and its faces cover it.
fn barycentric(dots: &[[f64; 4]; 4], members: &[usize]) -> Option<[f64; 4]> {
    let base = members[0];
    let m = members.len() - 1;
    let e = |j: usize| members[j + 1];
    let g = |i: usize, j: usize| {
        dots[e(i)][e(j)] - dots[e(i)][base] - dots[e(j)][base] + dots[base][base]
    };
    let r = |i: usize| dots[base][base] - dots[e(i)][base];
    let size = (0..m).map(|j| g(j, j)).fold(0.0, f64::max);
    let scale = match m {
        1 => size,
        2 => size * size,
        _ => size * size * size,
    };
    let singular = |det: f64| !(det.abs() > 1e-12 * scale);
    let mut mu = [0.0; 3];
    match m {
        1 => {
            let det = g(0, 0);
            if singular(det) {
                return None;
            }
            mu[0] = r(0) / det;
        }
        2 => {
            let (a, b, d) = (g(0, 0), g(0, 1), g(1, 1));
            let det = a * d - b * b;
            if singular(det) {
                return None;
            }
            mu[0] = (r(0) * d - b * r(1)) / det;
            mu[1] = (a * r(1) - b * r(0)) / det;
        }
        _ => {
            let cols = [
                Vector3::new(g(0, 0), g(1, 0), g(2, 0)),
                Vector3::new(g(0, 1), g(1, 1), g(2, 1)),
                Vector3::new(g(0, 2), g(1, 2), g(2, 2)),
            ];
            let rhs = Vector3::new(r(0), r(1), r(2));
            let det = cols[0].dot(&cols[1].cross(&cols[2]));
            if singular(det) {
                return None;
            }
            mu[0] = rhs.dot(&cols[1].cross(&cols[2])) / det;
            mu[1] = cols[0].dot(&rhs.cross(&cols[2])) / det;
            mu[2] = cols[0].dot(&cols[1].cross(&rhs)) / det;
        }
    }
    let first = 1.0 - mu[..m].iter().sum::<f64>();
    let slack = -1e-12;
    if first < slack || mu[..m].iter().any(|&u| u < slack) {
        return None;
    }
    Some([first, mu[0], mu[1], mu[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(centre: Vector3<f64>, radius: f64) -> impl Fn(&Vector3<f64>) -> Vector3<f64> {
        move |u: &Vector3<f64>| centre + u.normalize() * radius
    }

    #[test]
    fn two_spheres_are_their_centres_distance_apart_less_the_radii() {
        // A smooth body takes many steps; the relative stopping rule still holds the
        // distance to 1e-6 of it.
        let d = squared_distance(
            sphere(Vector3::zeros(), 1.0),
            sphere(Vector3::new(3.0, 4.0, 0.0), 2.0),
            &Vector3::new(-3.0, -4.0, 0.0),
            10.0,
        );
        assert!((d.sqrt() - 2.0).abs() < 1e-6, "{}", d.sqrt());
    }

    #[test]
    fn overlapping_bodies_are_at_distance_zero() {
        let d = squared_distance(
            sphere(Vector3::zeros(), 1.0),
            sphere(Vector3::new(0.5, 0.0, 0.0), 1.0),
            &Vector3::zeros(),
            10.0,
        );
        assert_eq!(d, 0.0);
    }

    #[test]
    fn the_nearest_point_of_a_triangle_is_inside_it_when_the_origin_projects_inside() {
        let triangle = [
            Vector3::new(-1.0, -1.0, 1.0),
            Vector3::new(2.0, -1.0, 1.0),
            Vector3::new(-1.0, 2.0, 1.0),
        ];
        let (x, _, kept) = nearest_in_simplex(&triangle);
        assert!((x - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
        assert_eq!(kept, 3);
        // An edge: the origin projects beyond the edge from (−1,−1) to (2,−1) (its end the
        // newest point, as a step of the iteration has it).
        let shifted =
            [triangle[2], triangle[0], triangle[1]].map(|p| p + Vector3::new(0.0, 2.0, 0.0));
        let (x, _, kept) = nearest_in_simplex(&shifted);
        assert!((x - Vector3::new(0.0, 1.0, 1.0)).norm() < 1e-15, "{x}");
        assert_eq!(kept, 2);
    }
}
