//! The n-cable factorization an 8-cable problem makes on first use belongs to no method: a
//! solve's own time (`Problem::own_time_ns`) leaves out what was made during it, so the first
//! method of a pose that reads `Problem::nullspace` is not charged for every later reader.

use cablebench_tda::workloads::{cogiro_variant, paper_poses, paper_problems, problems_of};
use cablebench_tda::{build_method, ParamMap, ParamValue, Solution, Status};

/// The cost is recorded once, on first use, and only where the n-cable form was made later.
#[test]
fn the_nullspace_build_time_is_recorded_once_on_first_use() {
    let poses = paper_poses(3, 2, 2);
    for problem in paper_problems(&poses) {
        assert_eq!(
            problem.nullspace_build_ns(),
            0,
            "nothing made before first use"
        );
        assert!(problem.nullspace().is_some());
        let made = problem.nullspace_build_ns();
        assert!(made >= 1, "the first use is timed");
        assert!(problem.nullspace().is_some());
        assert_eq!(
            problem.nullspace_build_ns(),
            made,
            "a second use makes nothing"
        );
    }
    // Seven cables: the factorization is made in its n-cable form at construction.
    for problem in problems_of(&cogiro_variant(7), &poses) {
        assert!(problem.nullspace().is_some());
        assert_eq!(problem.nullspace_build_ns(), 0);
    }
}

/// `own_time_ns`: the clock plus reused sub-results, less diagnostics, less the factorization
/// made during the solve and only that (exact integer arithmetic, no tolerance).
#[test]
fn a_solve_is_not_charged_for_the_factorization_it_made() {
    let problem = paper_problems(&paper_poses(2, 2, 1)).remove(0);
    let mut s = Solution::failed(8, Status::Solved, 0);
    s.reused_ns = 5;
    s.diagnostic_ns = 7;
    let before = problem.nullspace_build_ns();
    assert!(problem.nullspace().is_some());
    let made = problem.nullspace_build_ns();
    // Made during this solve: left out.
    assert_eq!(problem.own_time_ns(made + 1000, &s, before), 998);
    // Made before it (by an earlier method): nothing to leave out.
    assert_eq!(problem.own_time_ns(1000, &s, made), 998);
    // Never below zero.
    assert_eq!(problem.own_time_ns(0, &s, before), 0);
}

/// The closed form is such a first reader: on an 8-cable problem its solve makes the n-cable
/// form, so without `own_time_ns` it would be charged for it whenever it runs first.
#[test]
fn the_closed_form_makes_the_n_cable_form_when_it_reads_it_first() {
    let params = ParamMap::from([("variant".into(), ParamValue::Text("cf".into()))]);
    let method = build_method("closed-form", &params).expect("the closed form builds");
    for problem in paper_problems(&paper_poses(3, 2, 2)) {
        assert_eq!(problem.nullspace_build_ns(), 0);
        let _ = method.solve(&problem);
        assert!(problem.nullspace_build_ns() >= 1, "made during the solve");
    }
}
