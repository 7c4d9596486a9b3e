//! Fixed poses of the paper robot against values computed independently, outside this
//! project, with NumPy and SciPy from Tables 1–2: `numpy.linalg.pinv(W) @ w` for the 2-norm
//! tensions (absolute and relative to f_mid = 100 kg), `scipy.optimize.linprog` (HiGHS) on
//! `min t s.t. |f_i| ≤ t, W f = w` for the minimum-effort value, and `linprog` feasibility of
//! `W f = w, 0 ≤ f ≤ 200` for the static workspace.

use crate::common;

use cablebench_model::{presets::scaled_cogiro, Pose, Vector3};
use cablebench_tda::{build_method, static_workspace, FeasibilityPath, ParamMap, ParamValue};

/// The reference values were printed with 10 decimals.
const TOL: f64 = 1e-9;

struct Case {
    position: [f64; 3],
    pinv: [f64; 8],
    pinv_mid: [f64; 8],
    min_effort: f64,
}

const CASES: [Case; 4] = [
    Case {
        position: [0.0, 0.0, 1.25],
        pinv: [
            15.3903076915,
            16.7634648329,
            17.0324935114,
            16.4325880757,
            15.3903076915,
            16.7634648329,
            17.0324935114,
            16.4325880757,
        ],
        pinv_mid: [
            19.6027269194,
            16.378827079,
            12.0122156397,
            18.0832887181,
            19.6027269194,
            16.378827079,
            12.0122156397,
            18.0832887181,
        ],
        min_effort: 16.6469123004,
    },
    Case {
        position: [1.5, -0.6, 0.75],
        pinv: [
            12.9593874736,
            13.3358625886,
            8.4672152921,
            7.5895700559,
            7.6028903652,
            7.7387095598,
            17.7946798756,
            17.725370214,
        ],
        pinv_mid: [
            17.1680948075,
            14.090797975,
            3.1300486092,
            8.0275421895,
            10.6669999037,
            7.9875801831,
            14.3947197566,
            18.4326113537,
        ],
        min_effort: 16.4325586517,
    },
    Case {
        position: [-3.0, 1.2, 2.0],
        pinv: [
            1.2130337366,
            6.9351384629,
            37.1093121114,
            32.0341146312,
            21.780879067,
            15.5963205596,
            15.9669940024,
            10.8951128175,
        ],
        pinv_mid: [
            8.3159287507,
            9.3257005504,
            31.7365845843,
            34.0890195413,
            35.7294147184,
            23.8010374851,
            -1.3095663522,
            6.5295045122,
        ],
        min_effort: 32.7526153257,
    },
    Case {
        position: [4.0, 0.0, 0.3],
        pinv: [
            2.4862193333,
            0.8700219085,
            2.0751183405,
            1.1677079478,
            10.6013737698,
            12.2347179911,
            11.9360905495,
            10.8940954083,
        ],
        pinv_mid: [
            4.4104266225,
            0.1806905814,
            -0.1152787635,
            2.1776724727,
            11.2900644247,
            12.0612762074,
            10.885862997,
            11.4942624511,
        ],
        min_effort: 11.6253066865,
    },
];

fn pnorm(p: ParamValue, reference: &str) -> Box<dyn cablebench_tda::TensionDistribution> {
    let mut params = ParamMap::new();
    params.insert("p".into(), p);
    params.insert("reference".into(), ParamValue::Text(reference.into()));
    build_method("pnorm", &params).unwrap()
}

#[test]
fn paper_robot_matches_numpy_and_scipy_at_fixed_poses() {
    let robot = scaled_cogiro();
    let two = pnorm(ParamValue::Number(2.0), "zero");
    let two_mid = pnorm(ParamValue::Number(2.0), "mid");
    let inf = pnorm(ParamValue::Text("inf".into()), "zero");
    for case in &CASES {
        let [x, y, z] = case.position;
        let problem = common::problem(&robot, &Pose::at(Vector3::new(x, y, z)));
        let f = two.solve(&problem).tensions;
        let fm = two_mid.solve(&problem).tensions;
        for i in 0..8 {
            assert!(
                (f[i] - case.pinv[i]).abs() < TOL,
                "{:?} cable {}: {} vs {}",
                case.position,
                i + 1,
                f[i],
                case.pinv[i]
            );
            assert!(
                (fm[i] - case.pinv_mid[i]).abs() < TOL,
                "{:?} cable {}",
                case.position,
                i + 1
            );
        }
        let effort = inf.solve(&problem).tensions.amax();
        assert!(
            (effort - case.min_effort).abs() < TOL,
            "{effort} vs {}",
            case.min_effort
        );
        assert!(static_workspace(&problem, FeasibilityPath::Auto).feasible());
    }
    // Poses SciPy finds infeasible (linprog status 2).
    for [x, y, z] in [[-4.55, -1.75, 0.0], [4.4, 1.6, 2.4], [0.0, 1.7, 0.1]] {
        let problem = common::problem(&robot, &Pose::at(Vector3::new(x, y, z)));
        assert!(
            !static_workspace(&problem, FeasibilityPath::Auto).feasible(),
            "({x}, {y}, {z})"
        );
        assert!(
            !static_workspace(&problem, FeasibilityPath::General).feasible(),
            "({x}, {y}, {z})"
        );
    }
}
