//! The platform's stiffness at given cable tensions: how the cables' wrench on the platform
//! changes when the platform moves by a small twist, with each cable an axial spring
//! (Behzadipour & Khajepour, "Stiffness of cable-based parallel manipulators with application to
//! stability analysis", *J. Mech. Des.* 128, 2006: an elastic part from the springs and a
//! geometric part from the tensions turning with the cables).
//!
//! # Equations
//! Cable i runs from the world-frame attachment point `p + b_i` (`b_i = Q M_i⁰`) to its fixed
//! exit point `A_i`, with length `l_i`, unit direction `e_i = (A_i − p − b_i) / l_i` and wrench
//! column `w_i = [e_i; b_i × e_i]`. Its tension follows the spring law
//! `f_i(x) = f_i + k_i (l_i(x) − l_i)` with `k_i = EA_i / l_i` (the stretch small against the
//! length, so the unstretched length is taken as `l_i`). For a twist `x = (δp, δθ)` (the
//! platform's rotation `Q → exp(δθ) Q`, so `δb = δθ × b`), `∂l_i/∂x = −w_iᵀ` and, with
//! `P_i = I − e_i e_iᵀ` and `[v]×` the cross-product matrix,
//!
//! ```text
//!     ∂w_i/∂x = [ −P_i / l_i            P_i [b_i]× / l_i                     ]
//!               [ −[b_i]× P_i / l_i     [e_i]× [b_i]× + [b_i]× P_i [b_i]× / l_i ]
//!
//!     K = −∂(Σ f_i w_i)/∂x = Σ k_i w_i w_iᵀ  −  Σ f_i ∂w_i/∂x
//!                            (elastic)          (geometric)
//! ```
//!
//! K maps a small twist to the restoring wrench's change: `δw_cables = −K x`. The elastic part
//! is symmetric and positive semi-definite; the geometric part is symmetric in its translational
//! block (`Σ f_i P_i / l_i`, positive for positive tensions) but not in general. Tested against
//! central finite differences of `Σ f_i(x) w_i(x)` (`tests/stiffness.rs`).
//!
//! # Domain
//! Fixed exit points only: over a swivel pulley the exit point moves with the platform, which
//! these equations do not hold; a robot with pulleys is refused ([`StiffnessError::Pulleys`]).

use crate::{ModelError, Pose, Robot};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// Why no stiffness matrix could be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StiffnessError {
    /// The robot routes a cable over a swivel pulley.
    #[error("the stiffness model takes fixed exit points; cable {0} leaves over a pulley")]
    Pulleys(usize),
    /// `tensions` or `axial_stiffness` does not have one entry per cable.
    #[error("{what} has {found} entries for {cables} cables")]
    Length {
        /// Which input.
        what: &'static str,
        /// Entries given.
        found: usize,
        /// Cables of the robot.
        cables: usize,
    },
    /// A tension or an axial stiffness that is not finite (or a negative stiffness).
    #[error("{what} of cable {cable} is {value}: it must be finite (and a stiffness >= 0)")]
    BadValue {
        /// Which input.
        what: &'static str,
        /// Cable, 1-based.
        cable: usize,
        /// The value.
        value: f64,
    },
    /// The pose itself (not finite, or a cable of zero length).
    #[error(transparent)]
    Model(#[from] ModelError),
}

fn cross_matrix(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The 6 × 6 stiffness matrix K at `pose` with cable tensions `tensions` and axial stiffnesses
/// `axial_stiffness` (EA, in the robot's force unit), rows and columns `(p, θ)` with moments
/// about P.
pub fn stiffness_matrix(
    robot: &Robot,
    pose: &Pose,
    tensions: &[f64],
    axial_stiffness: &[f64],
) -> Result<Matrix6<f64>, StiffnessError> {
    let spec = robot.spec();
    let n = robot.cable_count();
    if let Some(i) = spec.pulleys.iter().position(Option::is_some) {
        return Err(StiffnessError::Pulleys(i + 1));
    }
    for (what, values) in [("tensions", tensions), ("axial_stiffness", axial_stiffness)] {
        if values.len() != n {
            return Err(StiffnessError::Length {
                what,
                found: values.len(),
                cables: n,
            });
        }
        if let Some(i) = values
            .iter()
            .position(|v| !v.is_finite() || (what == "axial_stiffness" && *v < 0.0))
        {
            return Err(StiffnessError::BadValue {
                what,
                cable: i + 1,
                value: values[i],
            });
        }
    }
    let lengths = crate::cable_lengths(robot, pose)?;
    let w = crate::wrench_matrix(robot, pose)?;
    let parts = (0..n).map(|i| {
        let column = w.column(i);
        let e: Vector3<f64> = column.fixed_rows::<3>(0).into_owned();
        let b = pose.orientation * spec.attachments[i];
        (
            e,
            b,
            lengths[i],
            tensions[i],
            axial_stiffness[i] / lengths[i],
        )
    });
    Ok(geometric_and_elastic(parts))
}

/// K from each cable's unit direction `e` (platform to exit point), arm `b` (attachment
/// point relative to P, world frame), length `l`, tension `f` and spring constant `k = EA/l`.
pub(crate) fn geometric_and_elastic(
    cables: impl Iterator<Item = (Vector3<f64>, Vector3<f64>, f64, f64, f64)>,
) -> Matrix6<f64> {
    let mut k = Matrix6::zeros();
    for (e, b, l, f, spring) in cables {
        let moment = b.cross(&e);
        let project = Matrix3::identity() - e * e.transpose();
        let bx = cross_matrix(&b);
        // Elastic: the spring's change of tension along its own column w = [e; b × e].
        let (ee, em, mm) = (
            e * e.transpose(),
            e * moment.transpose(),
            moment * moment.transpose(),
        );
        // Geometric: minus the tension times the column's change, block by block.
        let d_pp = -project / l;
        let d_pt = project * bx / l;
        let d_tt = cross_matrix(&e) * bx + bx * project * bx / l;
        let mut block = k.fixed_view_mut::<3, 3>(0, 0);
        block += spring * ee - f * d_pp;
        let mut block = k.fixed_view_mut::<3, 3>(0, 3);
        block += spring * em - f * d_pt;
        let d_tp = -bx * project / l;
        let mut block = k.fixed_view_mut::<3, 3>(3, 0);
        block += spring * em.transpose() - f * d_tp;
        let mut block = k.fixed_view_mut::<3, 3>(3, 3);
        block += spring * mm - f * d_tt;
    }
    k
}

/// The symmetric parts of K's translational and rotational diagonal blocks, from the same
/// per-cable inputs as [`geometric_and_elastic`], without forming the rest of K (what the
/// per-pose stiffness outputs need). With `m = b × e`, `[e]×[b]× = b eᵀ − (e·b) I` and
/// `[b]× P [b]× = b bᵀ − |b|² I + m mᵀ`:
///
/// ```text
///     sym K_pp = Σ k e eᵀ + f P / l
///     sym K_θθ = Σ k m mᵀ − f ((b eᵀ + e bᵀ)/2 − (e·b) I + (b bᵀ − |b|² I + m mᵀ) / l)
/// ```
pub(crate) fn symmetric_diagonal_blocks(
    cables: impl Iterator<Item = (Vector3<f64>, Vector3<f64>, f64, f64, f64)>,
) -> (Matrix3<f64>, Matrix3<f64>) {
    let (mut pp, mut tt) = (Matrix3::zeros(), Matrix3::zeros());
    for (e, b, l, f, spring) in cables {
        let m = b.cross(&e);
        let (ee, mm) = (e * e.transpose(), m * m.transpose());
        let over_l = f / l;
        pp += (spring - over_l) * ee + Matrix3::from_diagonal_element(over_l);
        let be = b * e.transpose();
        let diagonal = f * (e.dot(&b) + b.norm_squared() / l);
        tt += (spring - over_l) * mm
            - (0.5 * f) * (be + be.transpose())
            - over_l * (b * b.transpose())
            + Matrix3::from_diagonal_element(diagonal);
    }
    (pp, tt)
}

/// The smallest eigenvalue of a symmetric 3 × 3 matrix, by the trigonometric closed form
/// (Smith 1961): no iteration, and exact to rounding for distinct eigenvalues.
pub fn smallest_symmetric_eigenvalue(a: &Matrix3<f64>) -> f64 {
    let off = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
    let mean = a.trace() / 3.0;
    let spread = (a[(0, 0)] - mean).powi(2)
        + (a[(1, 1)] - mean).powi(2)
        + (a[(2, 2)] - mean).powi(2)
        + 2.0 * off;
    if !(spread > 0.0) {
        // A multiple of the identity (or not finite).
        return a[(0, 0)].min(a[(1, 1)]).min(a[(2, 2)]);
    }
    let p = (spread / 6.0).sqrt();
    let b = (a - Matrix3::from_diagonal_element(mean)) / p;
    let r = (0.5 * b.determinant()).clamp(-1.0, 1.0);
    let angle = r.acos() / 3.0;
    mean + 2.0 * p * (angle + 2.0 * std::f64::consts::FRAC_PI_3).cos()
}

/// The smallest eigenvalues of the symmetric parts of K's translational block (force per
/// length) and rotational block (moment per radian): the stiffness in the softest direction of
/// each kind, reported apart since their units differ.
pub fn smallest_stiffness(k: &Matrix6<f64>) -> (f64, f64) {
    let smallest = |block: Matrix3<f64>| {
        let symmetric = 0.5 * (block + block.transpose());
        smallest_symmetric_eigenvalue(&symmetric)
    };
    (
        smallest(k.fixed_view::<3, 3>(0, 0).into_owned()),
        smallest(k.fixed_view::<3, 3>(3, 3).into_owned()),
    )
}
