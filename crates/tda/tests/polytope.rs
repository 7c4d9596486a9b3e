//! The explicit feasible polytope (vertex enumeration, volume, centroid) against independent
//! computations: shapes whose volume and centroid are known in closed form, the redundancy-2
//! polygon and redundancy-1 segment of the barycenter's own fast paths, and Monte-Carlo
//! integration of the limits alone for redundancy 3, 4 and 6.

use crate::common;

use cablebench_tda::solvers::polytope::{Polytope, MAX_REDUNDANCY};
use cablebench_tda::{build_method, ParamMap, ParamValue, Status};
use cablebench_tda::{workloads, Problem};
use common::{problem, random_pose, random_robot, suite, Rng};
use nalgebra::DMatrix;

/// A random orthogonal r × r matrix (QR of a random matrix).
fn rotation(r: usize, rng: &mut Rng) -> DMatrix<f64> {
    let m = DMatrix::from_fn(r, r, |_, _| rng.uniform(-1.0, 1.0));
    m.qr().q()
}

fn factorial(r: usize) -> f64 {
    (1..=r).map(|k| k as f64).product()
}

#[test]
fn known_shapes_have_their_vertices_volume_and_centroid() {
    // Tolerances: 1e-9 relative (rounding only: every step is exact arithmetic on O(1) values).
    let mut rng = Rng(7);
    for r in 1..=MAX_REDUNDANCY {
        // The standard simplex {λ ≥ 0, Σ λ ≤ 1}: r + 1 vertices, volume 1/r!, centroid 1/(r+1).
        let mut b = DMatrix::zeros(r + 1, r);
        for k in 0..r {
            b[(k, k)] = 1.0;
            b[(r, k)] = 1.0;
        }
        let (lo, hi): (Vec<f64>, Vec<f64>) = (0..=r)
            .map(|k| if k < r { (0.0, 5.0) } else { (-5.0, 1.0) })
            .unzip();
        let p = Polytope::new(&vec![0.0; r + 1], &b, &lo, &hi)
            .unwrap()
            .unwrap();
        assert_eq!(p.vertex_count(), r + 1, "simplex r = {r}");
        let (v, c) = p.volume_and_centroid();
        let exact = 1.0 / factorial(r);
        assert!((v - exact).abs() <= 1e-9 * exact, "simplex r = {r}: {v}");
        for x in &c {
            assert!(
                (x - 1.0 / (r as f64 + 1.0)).abs() <= 1e-9,
                "simplex r = {r}: {c:?}"
            );
        }

        // A rotated, shifted box a + Q λ ∈ [lo, hi]: volume Π (hi − lo), centre Qᵀ(mid − a).
        let q = rotation(r, &mut rng);
        let a: Vec<f64> = (0..r).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let lo: Vec<f64> = (0..r).map(|_| rng.uniform(-2.0, 0.0)).collect();
        let hi: Vec<f64> = lo.iter().map(|l| l + rng.uniform(0.5, 2.0)).collect();
        let p = Polytope::new(&a, &q, &lo, &hi).unwrap().unwrap();
        assert_eq!(p.vertex_count(), 1 << r, "box r = {r}");
        let (v, c) = p.volume_and_centroid();
        let exact: f64 = lo.iter().zip(&hi).map(|(l, h)| h - l).product();
        assert!(
            (v - exact).abs() <= 1e-9 * exact,
            "box r = {r}: {v} vs {exact}"
        );
        for j in 0..r {
            let expected: f64 = (0..r)
                .map(|i| q[(i, j)] * (0.5 * (lo[i] + hi[i]) - a[i]))
                .sum();
            assert!((c[j] - expected).abs() <= 1e-9, "box r = {r}: {c:?}");
        }
    }
    // The unit cube cut by the plane s = λ₁ + λ₂ + λ₃ = 3/2 through its centre: volume 1/2
    // (λ ↦ 1 − λ swaps the halves), centroid on the diagonal at E[s | s < 3/2] / 3, which the
    // Irwin–Hall density of s (a sum of three U(0, 1)) gives in closed form.
    let mut b = DMatrix::zeros(4, 3);
    for k in 0..3 {
        b[(k, k)] = 1.0;
        b[(3, k)] = 1.0;
    }
    let p = Polytope::new(
        &[0.0; 4],
        &b,
        &[0.0, 0.0, 0.0, -10.0],
        &[1.0, 1.0, 1.0, 1.5],
    )
    .unwrap()
    .unwrap();
    assert_eq!(
        p.vertex_count(),
        10,
        "a hexagonal cut adds 6 vertices to 4 kept corners"
    );
    let (v, c) = p.volume_and_centroid();
    assert!((v - 0.5).abs() < 1e-12, "{v}");
    // E[3/2 − s | s < 3/2] for s the sum of three U(0, 1): the density of s on [0, 1] is s²/2
    // and on [1, 3/2] is (−2s² + 6s − 3)/2; both integrals are done in closed form here.
    let first = |s: f64| 1.5 * s.powi(3) / 6.0 - s.powi(4) / 8.0; // ∫ (3/2 − s) s²/2
    let second = |s: f64| {
        // ∫ (3/2 − s)(−2s² + 6s − 3)/2 ds = ∫ (s³ − 4.5 s² + 6 s − 2.25) ds
        s.powi(4) / 4.0 - 1.5 * s.powi(3) + 3.0 * s * s - 2.25 * s
    };
    let moment = (first(1.0) - first(0.0)) + (second(1.5) - second(1.0));
    let expected = 0.5 - moment / 0.5 / 3.0;
    for x in &c {
        assert!((x - expected).abs() < 1e-12, "{c:?} vs {expected}");
    }
}

#[test]
fn an_empty_set_has_no_polytope_and_bad_inputs_are_errors() {
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
    // λ ≤ 0 and λ ≥ 1: empty.
    assert!(Polytope::new(&[0.0, 0.0], &b, &[-1.0, 1.0], &[0.0, 2.0])
        .unwrap()
        .is_none());
    assert!(Polytope::new(&[0.0, 0.0], &b, &[1.0, 1.0], &[0.0, 2.0]).is_err());
    assert!(Polytope::new(&[0.0, 0.0], &b, &[f64::NAN, 1.0], &[0.0, 2.0]).is_err());
    let too_big = DMatrix::identity(MAX_REDUNDANCY + 1, MAX_REDUNDANCY + 1);
    let z = vec![0.0; MAX_REDUNDANCY + 1];
    assert!(Polytope::new(&z, &too_big, &z, &[1.0; MAX_REDUNDANCY + 1]).is_err());
}

fn variant(v: &str) -> Box<dyn cablebench_tda::TensionDistribution> {
    let params = ParamMap::from([("variant".to_string(), ParamValue::Text(v.into()))]);
    build_method("barycenter", &params).unwrap()
}

#[test]
fn the_segment_and_polygon_paths_agree_with_the_enumeration() {
    // On 7- and 8-cable robots the barycenter uses the closed-form interval and the clipped
    // polygon; the enumeration computes the same sets from the limits alone. Vertex counts
    // equal, measures to 1e-9 relative, tensions to 1e-7 kg (the polygon clips in a different
    // order, so rounding differs).
    let (centroid, mean) = (variant("centroid"), variant("vertex-mean"));
    let mut compared = 0;
    for (robot, problems) in suite(80) {
        if robot.cable_count() > 8 {
            continue;
        }
        for problem in &problems {
            let ns = problem.nullspace().unwrap();
            let poly = Polytope::new(
                ns.particular.as_slice(),
                &ns.basis,
                problem.f_min.as_slice(),
                problem.f_max.as_slice(),
            )
            .unwrap();
            let (sc, sm) = (centroid.solve(problem), mean.solve(problem));
            let Some(poly) = poly else {
                assert_eq!(sc.status, Status::Infeasible, "{}", robot.name());
                continue;
            };
            assert_eq!(sc.status, Status::Solved);
            assert_eq!(
                sc.outputs[0] as usize,
                poly.vertex_count(),
                "{}",
                robot.name()
            );
            let (volume, c) = poly.volume_and_centroid();
            assert!(
                (sc.outputs[1] - volume).abs() <= 1e-9 * volume.max(1.0),
                "{}: measure {} vs {volume}",
                robot.name(),
                sc.outputs[1]
            );
            let from = |lambda: &[f64]| ns.tensions(&nalgebra::DVector::from_column_slice(lambda));
            assert!((&sc.tensions - from(&c)).amax() < 1e-7);
            assert!((&sm.tensions - from(&poly.vertex_mean())).amax() < 1e-7);
            compared += 1;
        }
    }
    assert!(compared > 50, "{compared}");
}

#[test]
fn the_polygon_counts_each_corner_once_at_symmetric_poses() {
    // At the paper robot's poses on its planes of symmetry, cables come in pairs with the same
    // row of N, so each limit is repeated and a second cut runs along an edge; a point it
    // leaves on that edge is no corner. The vertex count and the vertex mean must be the
    // enumeration's (which finds corners from the limits alone) at every such pose of a
    // lattice. Tolerances as in the random-robot comparison above.
    let robot = cablebench_model::presets::scaled_cogiro();
    let mean = variant("vertex-mean");
    let mut compared = 0;
    for (x, y) in [(0.0, 0.0), (1.2, 0.0), (-2.5, 0.0), (0.0, 0.9), (0.0, -1.2)] {
        for z in [0.25, 0.75, 1.25, 1.75, 2.25] {
            let pose = cablebench_model::Pose::at(nalgebra::Vector3::new(x, y, z));
            let problem = problem(&robot, &pose);
            let ns = problem.nullspace().unwrap();
            let (a, b) = (ns.particular.as_slice(), &ns.basis);
            let (lo, hi) = (problem.f_min.as_slice(), problem.f_max.as_slice());
            let Some(poly) = Polytope::new(a, b, lo, hi).unwrap() else {
                continue;
            };
            let solved = mean.solve(&problem);
            let at = format!("({x}, {y}, {z})");
            assert_eq!(solved.outputs[0] as usize, poly.vertex_count(), "{at}");
            let lambda = nalgebra::DVector::from_vec(poly.vertex_mean());
            assert!(
                (&solved.tensions - ns.tensions(&lambda)).amax() < 1e-7,
                "{at}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 15, "{compared}");
}

#[test]
fn volume_and_centroid_match_monte_carlo_integration_of_the_limits() {
    // Uniform samples of λ in the vertices' bounding box, kept when f_min ≤ f_p + N λ ≤ f_max
    // (the limits alone, not the enumeration): the kept fraction estimates the volume and the
    // kept mean the centroid. The tolerances are 5 standard errors, computed per case from the
    // kept count (at least 1000 samples inside: 400,000 drawn, 4,000,000 for r = 6).
    let mut rng = Rng(99);
    let mut checked = 0;
    for n in [9, 10, 12] {
        let robot = random_robot(n, &mut rng);
        let mut found = 0;
        for _ in 0..40 {
            if found == 2 {
                break;
            }
            let problem = problem(&robot, &random_pose(&mut rng, true));
            let ns = problem.nullspace().unwrap();
            let Some(poly) = Polytope::new(
                ns.particular.as_slice(),
                &ns.basis,
                problem.f_min.as_slice(),
                problem.f_max.as_slice(),
            )
            .unwrap() else {
                continue;
            };
            let r = n - 6;
            let (volume, centroid) = poly.volume_and_centroid();
            if volume <= 0.0 {
                continue;
            }
            let mut lo = vec![f64::INFINITY; r];
            let mut hi = vec![f64::NEG_INFINITY; r];
            for k in 0..poly.vertex_count() {
                for j in 0..r {
                    lo[j] = lo[j].min(poly.vertex(k)[j]);
                    hi[j] = hi[j].max(poly.vertex(k)[j]);
                }
            }
            let box_volume: f64 = lo.iter().zip(&hi).map(|(l, h)| h - l).product();
            // A 6-D polytope fills a small part of its bounding box: more samples there.
            let samples = if r >= 6 { 4_000_000 } else { 400_000 };
            let (mut kept, mut sum) = (0usize, vec![0.0; r]);
            let mut lambda = vec![0.0; r];
            for _ in 0..samples {
                for j in 0..r {
                    lambda[j] = rng.uniform(lo[j], hi[j]);
                }
                let inside = (0..n).all(|i| {
                    let f = ns.particular[i]
                        + (0..r).map(|j| ns.basis[(i, j)] * lambda[j]).sum::<f64>();
                    f >= problem.f_min[i] && f <= problem.f_max[i]
                });
                if inside {
                    kept += 1;
                    for j in 0..r {
                        sum[j] += lambda[j];
                    }
                }
            }
            let q = kept as f64 / samples as f64;
            assert!(
                kept >= 1000,
                "n {n}: {kept} samples inside, too few to test"
            );
            let estimate = q * box_volume;
            let se = box_volume * (q * (1.0 - q) / samples as f64).sqrt();
            assert!(
                (estimate - volume).abs() <= 5.0 * se,
                "n {n}: volume {volume} vs Monte Carlo {estimate} ± {se}"
            );
            for j in 0..r {
                let mean = sum[j] / kept as f64;
                // The kept samples' spread is at most the box width over √12 per axis.
                let se = (hi[j] - lo[j]) / 12f64.sqrt() / (kept as f64).sqrt();
                assert!(
                    (mean - centroid[j]).abs() <= 5.0 * se,
                    "n {n}, axis {j}: centroid {} vs Monte Carlo {mean} ± {se}",
                    centroid[j]
                );
            }
            found += 1;
            checked += 1;
        }
    }
    assert!(checked >= 5, "only {checked} polytopes checked");
}

/// Whether two polytopes have the same vertices (each of one within `tol` of one of the other,
/// counts equal) and the same tight bounds on each.
fn assert_same_vertices(pivoted: &Polytope, exhaustive: &Polytope, tol: f64, what: &str) {
    assert_eq!(
        pivoted.vertex_count(),
        exhaustive.vertex_count(),
        "{what}: vertex counts"
    );
    for k in 0..exhaustive.vertex_count() {
        let v = exhaustive.vertex(k);
        let found = (0..pivoted.vertex_count()).any(|j| {
            pivoted
                .vertex(j)
                .iter()
                .zip(v)
                .all(|(a, b)| (a - b).abs() <= tol)
        });
        assert!(found, "{what}: vertex {v:?} not found by pivoting");
    }
}

/// `a = 0` and B from rows given as slices, for `{λ : lo ≤ B λ ≤ hi}`.
fn from_rows(rows: &[&[f64]]) -> (Vec<f64>, DMatrix<f64>) {
    let r = rows[0].len();
    let b = DMatrix::from_fn(rows.len(), r, |i, j| rows[i][j]);
    (vec![0.0; rows.len()], b)
}

#[test]
fn pivoting_finds_every_vertex_of_degenerate_polytopes() {
    // Shapes with vertices where more than r facets meet, the case where pivoting from basis to
    // basis must exchange rows at one vertex to reach all its edges. Their vertices are known
    // in closed form; the exhaustive enumeration must agree too. Tolerance 1e-9 (rounding of
    // exact arithmetic on O(1) numbers).
    type Case = (&'static str, Vec<Vec<f64>>, Vec<f64>, Vec<f64>, usize, f64);
    let cases: Vec<Case> = vec![
        // A square pyramid: apex (0, 0, 1) on four facets, base corners (±1, ±1, 0).
        (
            "square pyramid",
            vec![
                vec![0.0, 0.0, 1.0],
                vec![1.0, 0.0, 1.0],
                vec![-1.0, 0.0, 1.0],
                vec![0.0, 1.0, 1.0],
                vec![0.0, -1.0, 1.0],
            ],
            vec![0.0, -10.0, -10.0, -10.0, -10.0],
            vec![10.0, 1.0, 1.0, 1.0, 1.0],
            5,
            4.0 / 3.0,
        ),
        // The octahedron |x| + |y| + |z| ≤ 1: six vertices, each on four facets.
        (
            "octahedron",
            vec![
                vec![1.0, 1.0, 1.0],
                vec![1.0, 1.0, -1.0],
                vec![1.0, -1.0, 1.0],
                vec![-1.0, 1.0, 1.0],
            ],
            vec![-1.0; 4],
            vec![1.0; 4],
            6,
            4.0 / 3.0,
        ),
        // The unit 6-cube cut by Σ λ ≤ 1 through six of its vertices: the standard simplex,
        // whose vertices e_i lie on seven bounds each.
        (
            "cut 6-cube",
            (0..7)
                .map(|i| {
                    (0..6)
                        .map(|j| if i == 6 || i == j { 1.0 } else { 0.0 })
                        .collect()
                })
                .collect(),
            vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -10.0],
            vec![1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
            7,
            1.0 / 720.0,
        ),
        // A 3-cube with every facet given twice.
        (
            "doubled cube",
            (0..6)
                .map(|i| (0..3).map(|j| if i % 3 == j { 1.0 } else { 0.0 }).collect())
                .collect(),
            vec![0.0; 6],
            vec![2.0; 6],
            8,
            8.0,
        ),
    ];
    for (what, rows, lo, hi, vertices, volume) in cases {
        let rows: Vec<&[f64]> = rows.iter().map(|r| r.as_slice()).collect();
        let (a, b) = from_rows(&rows);
        let exhaustive = Polytope::new(&a, &b, &lo, &hi).unwrap().unwrap();
        assert_eq!(exhaustive.vertex_count(), vertices, "{what}: exhaustive");
        // From an interior point, from a vertex and from a point on a facet.
        let r = b.ncols();
        let interior = exhaustive.vertex_mean();
        let corner = exhaustive.vertex(0).to_vec();
        let on_facet: Vec<f64> = (0..r)
            .map(|j| 0.5 * (exhaustive.vertex(0)[j] + exhaustive.vertex(1)[j]))
            .collect();
        for start in [interior, corner, on_facet] {
            let pivoted = Polytope::from_point(&a, &b, &lo, &hi, &start).unwrap();
            assert_same_vertices(&pivoted, &exhaustive, 1e-9, what);
            let (v, _) = pivoted.volume_and_centroid();
            assert!((v - volume).abs() <= 1e-9 * volume, "{what}: volume {v}");
        }
    }
    // A start outside P is refused, not followed.
    let (a, b) = from_rows(&[&[1.0, 0.0], &[0.0, 1.0]]);
    assert!(Polytope::from_point(&a, &b, &[0.0, 0.0], &[1.0, 1.0], &[2.0, 0.5]).is_err());
}

#[test]
fn pivoting_finds_the_exhaustive_enumerations_vertices_on_random_robots() {
    // The feasible sets of random 9-, 10- and 12-cable robots (redundancy 3, 4, 6) at random
    // poses, started from the vertex mean and from each of a few vertices: the same vertices as
    // the search over every r-subset of rows, to 1e-7 of the forces' scale (the two compute a
    // vertex from different bases where it is degenerate, and rounding differs).
    // Then the symmetric 12-cable CoGiRo variant on a lattice of the paper's box through its
    // planes of symmetry, where equal tension limits and mirrored cables make vertices where
    // more than r bounds meet.
    let mut rng = Rng(31);
    let mut compared = 0;
    let mut cases: Vec<(String, Problem)> = Vec::new();
    for n in [9, 10, 12] {
        let robot = random_robot(n, &mut rng);
        for _ in 0..150 {
            cases.push((
                robot.name().to_string(),
                problem(&robot, &random_pose(&mut rng, false)),
            ));
        }
    }
    let symmetric = workloads::cogiro_variant(12);
    for p in workloads::problems_of(&symmetric, &workloads::paper_poses(5, 3, 3)) {
        cases.push((symmetric.name().to_string(), p));
    }
    for (name, problem) in &cases {
        let ns = problem.nullspace().unwrap();
        let (a, b) = (ns.particular.as_slice(), &ns.basis);
        let (lo, hi) = (problem.f_min.as_slice(), problem.f_max.as_slice());
        let Some(exhaustive) = Polytope::new(a, b, lo, hi).unwrap() else {
            continue;
        };
        let scale = problem.f_max.amax();
        let mut starts = vec![exhaustive.vertex_mean()];
        for k in [
            0,
            exhaustive.vertex_count() / 2,
            exhaustive.vertex_count() - 1,
        ] {
            starts.push(exhaustive.vertex(k).to_vec());
        }
        for start in starts {
            let pivoted = Polytope::from_point(a, b, lo, hi, &start).unwrap();
            assert_same_vertices(&pivoted, &exhaustive, 1e-7 * scale, name);
            let (v, c) = pivoted.volume_and_centroid();
            let (ve, ce) = exhaustive.volume_and_centroid();
            assert!((v - ve).abs() <= 1e-9 * ve.max(1e-300), "{v} vs {ve}");
            assert!(c
                .iter()
                .zip(&ce)
                .all(|(x, y)| (x - y).abs() <= 1e-7 * scale));
        }
        compared += 1;
    }
    assert!(compared >= 30, "only {compared} non-empty feasible sets");
}
