//! The workspace hull by ray bisection ([`HULL_FILE`](crate::HULL_FILE)): its column names, its
//! direction lattice and its volume.
//!
//! A hull's rays leave its centre along the vertices of an icosphere: the icosahedron's 12
//! vertices with each triangle split in four `subdivisions` times and pushed onto the unit
//! sphere, so `10·4ᵏ + 2` rays in a fixed order and `20·4ᵏ` triangles joining them. The lattice
//! is part of the contract: the runner numbers rays by it, and a reader rebuilds the triangles
//! from the subdivision count alone ([`lattice`]).
//!
//! Volume: a region star-shaped about its centre c with boundary radius r(u) along unit
//! direction u has volume V = ⅓ ∮ r(u)³ dΩ. [`volume`] evaluates that integral with one node
//! per ray, weighted by a third of the solid angle of each spherical triangle around it (Van
//! Oosterom & Strackee, IEEE Trans. Biomed. Eng. 30(2), 1983): the weights sum to 4π, so a
//! sphere about its centre is exact, unlike the inscribed polyhedron, which loses a share
//! falling as the square of the ray spacing.

use std::collections::HashMap;

/// Robot id (String).
pub const ROBOT: &str = "robot";
/// Hull name (String): the pose set of kind `hull`.
pub const HULL: &str = "hull";
/// The box pose set the hull is clipped to and compared with (String).
pub const WITHIN: &str = "within";
/// Method id (String).
pub const METHOD: &str = "method";
/// Subdivisions of the icosphere (UInt32): the hull has `10·4ᵏ + 2` rays.
pub const SUBDIVISIONS: &str = "subdivisions";
/// Ray index in the lattice order (UInt32).
pub const RAY: &str = "ray";
/// Centre of the hull, x (Float64); `center_y`, `center_z` likewise.
pub const CENTER: [&str; 3] = ["center_x", "center_y", "center_z"];
/// The volume of one cell of the `within` box (Float64, length unit³): its admissible count ×
/// this is the grid's estimate of the same volume.
pub const CELL_VOLUME: &str = "cell_volume";
/// The bounds the hull is clipped to, the union of the box's cells: `bound_min_x` … (Float64).
pub const BOUND_MIN: [&str; 3] = ["bound_min_x", "bound_min_y", "bound_min_z"];
/// `bound_max_x` … (Float64).
pub const BOUND_MAX: [&str; 3] = ["bound_max_x", "bound_max_y", "bound_max_z"];
/// Whether the method admits the centre (Boolean): if not, every radius is 0.
pub const CENTER_ADMITTED: &str = "center_admitted";
/// Unit direction of the ray, x (Float64); `direction_y`, `direction_z` likewise.
pub const DIRECTION: [&str; 3] = ["direction_x", "direction_y", "direction_z"];
/// The largest distance along the ray found admitted (Float64, the robot's length unit).
pub const RADIUS_INSIDE: &str = "radius_inside";
/// The smallest distance found not admitted, or the limit when the limit is admitted
/// (Float64): the boundary lies in `[radius_inside, radius_outside]`.
pub const RADIUS_OUTSIDE: &str = "radius_outside";
/// How far the ray is searched (Float64): to the box's cells or the hull's `radius`.
pub const LIMIT: &str = "limit";
/// Poses evaluated on the ray (UInt32), the centre's test not included.
pub const EVALUATIONS: &str = "evaluations";
/// Wall time of the ray's evaluations (UInt64, ns).
pub const ELAPSED_NS: &str = "elapsed_ns";

/// The largest subdivision count accepted: 40,962 rays.
pub const MAX_SUBDIVISIONS: u32 = 6;

/// The rays of an icosphere of `subdivisions` (unit vectors, lattice order) and its triangles
/// (indices into the rays, counter-clockwise seen from outside).
pub fn lattice(subdivisions: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut rays: Vec<[f64; 3]> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .into_iter()
    .map(unit)
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        // Each edge's midpoint is made once, shared by the two triangles on it.
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, rays: &mut Vec<[f64; 3]>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (rays[a as usize], rays[b as usize]);
                rays.push(unit([p[0] + q[0], p[1] + q[1], p[2] + q[2]]));
                (rays.len() - 1) as u32
            })
        };
        let mut finer = Vec::with_capacity(triangles.len() * 4);
        for [a, b, c] in triangles {
            let ab = midpoint(a, b, &mut rays);
            let bc = midpoint(b, c, &mut rays);
            let ca = midpoint(c, a, &mut rays);
            finer.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = finer;
    }
    (rays, triangles)
}

/// How far a ray from `center` along unit `direction` is searched: to the faces of `bounds`
/// (`[min, max]` per axis, holding the centre), or `radius` if nearer.
pub fn ray_limit(
    center: &[f64; 3],
    direction: &[f64; 3],
    bounds: &[[f64; 2]; 3],
    radius: Option<f64>,
) -> f64 {
    let mut t = radius.unwrap_or(f64::INFINITY);
    for k in 0..3 {
        if direction[k] > 0.0 {
            t = t.min((bounds[k][1] - center[k]) / direction[k]);
        } else if direction[k] < 0.0 {
            t = t.min((bounds[k][0] - center[k]) / direction[k]);
        }
    }
    t.max(0.0)
}

/// The boundary along one ray, bracketed: `(inside, outside, evaluations)`.
///
/// If `admits(limit)`, the ray ends at its limit: `(limit, limit, 1)`. Otherwise `depth`
/// bisection steps from `[0, limit]` keep "admitted at `inside` (the centre, assumed admitted,
/// at 0), not admitted at `outside`", so a boundary lies between them, `outside − inside =
/// limit / 2^depth`. A region the ray leaves and re-enters is cut at the crossing the bisection
/// finds: the hull is star-shaped about its centre by construction.
pub fn bisect_ray(limit: f64, depth: u32, mut admits: impl FnMut(f64) -> bool) -> (f64, f64, u32) {
    if admits(limit) {
        return (limit, limit, 1);
    }
    let (mut inside, mut outside) = (0.0, limit);
    for _ in 0..depth {
        let middle = 0.5 * (inside + outside);
        if admits(middle) {
            inside = middle;
        } else {
            outside = middle;
        }
    }
    (inside, outside, depth + 1)
}

/// The rays of `subdivisions`: `10·4ᵏ + 2`.
pub fn ray_count(subdivisions: u32) -> usize {
    10 * 4usize.pow(subdivisions) + 2
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The solid angle of the spherical triangle of unit vectors `a`, `b`, `c` (Van Oosterom &
/// Strackee): tan(Ω/2) = |a·(b×c)| / (1 + a·b + b·c + c·a).
pub fn solid_angle(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> f64 {
    let dot = |p: &[f64; 3], q: &[f64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
    let cross = [
        b[1] * c[2] - b[2] * c[1],
        b[2] * c[0] - b[0] * c[2],
        b[0] * c[1] - b[1] * c[0],
    ];
    let triple = dot(a, &cross).abs();
    let denominator = 1.0 + dot(a, b) + dot(b, c) + dot(c, a);
    2.0 * triple.atan2(denominator)
}

/// Each ray's quadrature weight: a third of the solid angle of every triangle it is a corner
/// of (the weights sum to 4π).
pub fn weights(rays: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<f64> {
    let mut w = vec![0.0; rays.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| &rays[i as usize]);
        let third = solid_angle(a, b, c) / 3.0;
        for &i in t {
            w[i as usize] += third;
        }
    }
    w
}

/// The volume ⅓ Σ wᵢ rᵢ³ of the region whose boundary is at `radii[i]` along ray i, with
/// `weights` from [`weights`].
pub fn volume(weights: &[f64], radii: &[f64]) -> f64 {
    weights
        .iter()
        .zip(radii)
        .map(|(w, r)| w * r * r * r)
        .sum::<f64>()
        / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_has_its_stated_counts_and_covers_the_sphere() {
        for k in 0..=3 {
            let (rays, triangles) = lattice(k);
            assert_eq!(rays.len(), ray_count(k));
            assert_eq!(triangles.len(), 20 * 4usize.pow(k));
            // Every ray is a unit vector and the weights tile the sphere (4π to 1e-12).
            for r in &rays {
                let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
                assert!((n - 1.0).abs() < 1e-14);
            }
            let total: f64 = weights(&rays, &triangles).iter().sum();
            assert!(
                (total - 4.0 * std::f64::consts::PI).abs() < 1e-12,
                "{total}"
            );
            // Each edge is shared by exactly two triangles: a closed surface.
            let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
            for t in &triangles {
                for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                    *edges.entry((a.min(b), a.max(b))).or_default() += 1;
                }
            }
            assert!(edges.values().all(|&n| n == 2));
        }
    }

    #[test]
    fn bisection_brackets_a_known_boundary() {
        // Boundary at 0.3 of a unit ray: 10 steps bracket it within 1/1024.
        let (inside, outside, evaluations) = bisect_ray(1.0, 10, |t| t <= 0.3);
        assert!(inside <= 0.3 && 0.3 < outside && outside - inside <= 1.0 / 1024.0);
        assert_eq!(evaluations, 11);
        assert_eq!(bisect_ray(2.0, 10, |t| t <= 5.0), (2.0, 2.0, 1));
        // A box of half-widths 1, 2, 3 about its centre, along a diagonal and an axis.
        let b = [[-1.0, 1.0], [-2.0, 2.0], [-3.0, 3.0]];
        assert_eq!(ray_limit(&[0.0; 3], &[0.0, -1.0, 0.0], &b, None), 2.0);
        let d = 1.0 / 3f64.sqrt();
        assert!((ray_limit(&[0.0; 3], &[d, d, d], &b, None) - 3f64.sqrt()).abs() < 1e-15);
        assert_eq!(ray_limit(&[0.0; 3], &[0.0, 0.0, 1.0], &b, Some(0.5)), 0.5);
    }

    #[test]
    fn the_volume_of_a_ball_is_exact_and_of_a_cube_close() {
        let (rays, triangles) = lattice(3);
        let w = weights(&rays, &triangles);
        let ball = volume(&w, &vec![2.0; rays.len()]);
        assert!((ball - 4.0 / 3.0 * std::f64::consts::PI * 8.0).abs() < 1e-10);
        // The cube [-1, 1]³ about its centre: r(u) = 1 / max|uᵢ|; volume 8, within 1 % at
        // 642 rays (its edges and corners are where the integrand is not smooth).
        let radii: Vec<f64> = rays
            .iter()
            .map(|u| 1.0 / u.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .collect();
        let cube = volume(&w, &radii);
        assert!((cube - 8.0).abs() < 0.08, "{cube}");
    }
}
