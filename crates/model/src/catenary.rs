//! Irvine's elastic catenary: a heavy, elastic cable between the platform's attachment point
//! and its exit point, with a given tension at the platform (Irvine, *Cable Structures*, MIT
//! Press 1981, §2.2, the elastic catenary's span and height equations in the end forces).
//!
//! # Equations
//! In the cable's vertical plane, with `x` horizontal from the attachment point A toward the
//! exit point B and `z` up (against gravity), the cable of unstretched length `L₀`, weight per
//! unstretched length `q` and axial stiffness `EA` carries a horizontal force `H` (constant)
//! and a vertical force `V(s) = V_A + q s` at unstretched arc length `s` from A, so
//! `T(s) = √(H² + V(s)²)`. Each element stretches by `T/EA`, and
//!
//! ```text
//!     dx/ds = H/T + H/EA,        dz/ds = V/T + V/EA
//!     x(L₀) = H L₀/EA + (H/q) [asinh(V_B/H) − asinh(V_A/H)]                    = ℓ_h
//!     z(L₀) = (V_A L₀ + q L₀²/2)/EA + (T_B − T_A)/q                             = h
//! ```
//!
//! with `V_B = V_A + q L₀`. The force the cable exerts on the platform is `(H, V_A)` in this
//! plane. Here its magnitude is the tension a method computed, `T_A = f`: the unknowns are the
//! direction `φ` of the end force (`H = f cos φ`, `V_A = f sin φ`) and `L₀`, found by Newton's
//! method from the straight chord with the analytic Jacobian (the integrals of `1/T³` and
//! `V/T³` below, written without `1/q`, so that the solve stays exact as `q → 0`).
//!
//! The **sag** is the largest distance from the cable to its chord, at the point where the
//! cable is parallel to the chord (`V(s*)/H = h/ℓ_h`; `dz/dx = V/H` holds for the stretched
//! cable too). The **straight-cable error** is the end force's departure from the chord:
//! `f (u − e)`, with `u` the end force's direction and `e` the chord's.
//!
//! # Domain
//! A positive tension: at `f ≤ 0` a heavy cable is slack ([`CatenaryError::Slack`]). On a
//! cable that descends from the platform the tension at the platform must also carry the
//! cable's weight: below the smallest such tension no catenary joins the two points (Newton's
//! method then fails, [`CatenaryError::NoCatenary`]). Tested against a bisection on the
//! horizontal force with the span integrals summed numerically (`tests/catenary.rs`).

/// What a catenary is solved for: the chord and the cable's material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Horizontal distance from the attachment point to the exit point (≥ 0).
    pub horizontal: f64,
    /// Height of the exit point above the attachment point (against gravity; may be < 0).
    pub rise: f64,
    /// Weight per unstretched length `q` (force / length, ≥ 0).
    pub weight_per_length: f64,
    /// Axial stiffness `EA` (force, > 0).
    pub axial_stiffness: f64,
}

/// A solved catenary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Catenary {
    /// Horizontal force `H` (toward the exit point).
    pub horizontal_force: f64,
    /// Vertical force `V_A` at the platform (up).
    pub vertical_force: f64,
    /// Unstretched length `L₀`.
    pub unstretched_length: f64,
    /// Largest distance from the cable to its chord.
    pub sag: f64,
    /// Newton iterations taken.
    pub iterations: u32,
}

/// Why no catenary was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum CatenaryError {
    /// The tension is not positive: the cable is slack.
    #[error("the tension is not positive: the cable is slack")]
    Slack,
    /// No taut catenary joins the two points at this tension.
    #[error("no catenary joins the two points at this tension")]
    NoCatenary,
}

/// Newton iterations before giving up.
const MAX_ITERATIONS: u32 = 50;
/// Convergence: the span residual below this fraction of the chord.
const RELATIVE_TOLERANCE: f64 = 1e-13;

/// `(x(L₀), z(L₀))` and their Jacobian in `(H, V_A, L₀)` for one candidate.
struct Evaluation {
    x: f64,
    z: f64,
    /// ∂(x, z)/∂H, ∂(x, z)/∂V_A, ∂(x, z)/∂L₀.
    d_h: (f64, f64),
    d_v: (f64, f64),
    d_l: (f64, f64),
}

/// The span integrals at `(h, va, l0)`: `∫ H/T ds`, `∫ V/T ds` and the Jacobian, each in a
/// form without cancellation as `q → 0`.
fn evaluate(span: &Span, h: f64, va: f64, l0: f64) -> Evaluation {
    let (q, ea) = (span.weight_per_length, span.axial_stiffness);
    let vb = va + q * l0;
    let ta = h.hypot(va);
    let tb = h.hypot(vb);
    // ∫ ds / T = (1/q)[asinh(V_B/H) − asinh(V_A/H)] = (1/q) asinh(Δ), and
    // H² ∫ ds / T³ = (V_B/T_B − V_A/T_A)/q, both as differences that do not cancel.
    let same_sign = va * vb >= 0.0;
    let (delta, h2_i0) = if same_sign {
        let den = vb * ta + va * tb;
        if den == 0.0 {
            // V_A = V_B = 0: a horizontal weightless cable.
            (0.0, 0.0)
        } else {
            let common = l0 * (va + vb) / den;
            (q * common, h * h * common / (ta * tb))
        }
    } else {
        let d = (vb * ta - va * tb) / (h * h);
        (d, (vb / tb - va / ta) / q)
    };
    let int_inv_t = if delta.abs() > 1e-4 {
        delta.asinh() / q
    } else {
        // asinh(Δ)/q for small Δ by its series (the next term, 3Δ⁴/40, is below 1e-17).
        (delta / q) * (1.0 - delta * delta / 6.0)
    };
    let gx = h * int_inv_t;
    // (T_B − T_A)/q = L₀ (V_A + V_B)/(T_A + T_B).
    let gz = l0 * (va + vb) / (ta + tb);
    // ∫ V ds / T³ = (1/T_A − 1/T_B)/q.
    let i1 = l0 * (va + vb) / ((ta + tb) * ta * tb);
    Evaluation {
        x: h * l0 / ea + gx,
        z: (va * l0 + 0.5 * q * l0 * l0) / ea + gz,
        d_h: (l0 / ea + int_inv_t - h2_i0, -h * i1),
        d_v: (-h * i1, l0 / ea + h2_i0),
        d_l: (h / ea + h / tb, vb / ea + vb / tb),
    }
}

/// The catenary of `span` whose tension at the platform is `tension`.
pub fn solve(span: &Span, tension: f64) -> Result<Catenary, CatenaryError> {
    if !(tension > 0.0) {
        return Err(CatenaryError::Slack);
    }
    let (lh, rise, q, ea) = (
        span.horizontal,
        span.rise,
        span.weight_per_length,
        span.axial_stiffness,
    );
    let chord = lh.hypot(rise);
    let stretched = 1.0 + tension / ea;
    // A vertical chord, or a weightless cable: the cable is its chord.
    if lh <= 1e-12 * chord || q == 0.0 {
        let (s, c) = (rise / chord, lh / chord);
        return Ok(Catenary {
            horizontal_force: tension * c,
            vertical_force: tension * s,
            unstretched_length: chord / stretched,
            sag: 0.0,
            iterations: 0,
        });
    }
    let chord_angle = rise.atan2(lh);
    // Start from the chord, its end tilted down by half the weight-to-tension angle (the
    // parabolic approximation).
    let mut phi = chord_angle - 0.5 * q * chord * chord_angle.cos() / tension;
    phi = phi.max(-std::f64::consts::FRAC_PI_2 + 1e-6);
    let mut l0 = chord / stretched;
    for iteration in 1..=MAX_ITERATIONS {
        let (sin, cos) = phi.sin_cos();
        let (h, va) = (tension * cos, tension * sin);
        let e = evaluate(span, h, va, l0);
        let (rx, rz) = (e.x - lh, e.z - rise);
        if rx.abs().max(rz.abs()) <= RELATIVE_TOLERANCE * chord {
            return Ok(Catenary {
                horizontal_force: h,
                vertical_force: va,
                unstretched_length: l0,
                sag: sag(span, h, va, l0, chord),
                iterations: iteration,
            });
        }
        // ∂/∂φ = −V_A ∂/∂H + H ∂/∂V_A at fixed |T_A|.
        let (jx_phi, jz_phi) = (-va * e.d_h.0 + h * e.d_v.0, -va * e.d_h.1 + h * e.d_v.1);
        let (jx_l, jz_l) = e.d_l;
        let det = jx_phi * jz_l - jx_l * jz_phi;
        if !(det.abs() > 0.0) || !det.is_finite() {
            return Err(CatenaryError::NoCatenary);
        }
        let d_phi = -(rx * jz_l - jx_l * rz) / det;
        let d_l = -(jx_phi * rz - rx * jz_phi) / det;
        // Damped: the end force stays below the horizontal's ±90°, the length positive.
        let limit = 0.25;
        let scale =
            (limit / d_phi.abs())
                .min(1.0)
                .min(if d_l < 0.0 { 0.5 * l0 / -d_l } else { 1.0 });
        phi += scale * d_phi;
        l0 += scale * d_l;
        let edge = std::f64::consts::FRAC_PI_2 - 1e-9;
        if !(phi.abs() < edge) || !(l0 > 0.0) || !l0.is_finite() {
            return Err(CatenaryError::NoCatenary);
        }
    }
    Err(CatenaryError::NoCatenary)
}

/// The largest distance from the cable to its chord.
fn sag(span: &Span, h: f64, va: f64, l0: f64, chord: f64) -> f64 {
    let q = span.weight_per_length;
    // The cable is parallel to the chord where V(s*) = H rise / ℓ_h.
    let s_star = (h * span.rise / span.horizontal - va) / q;
    if !(s_star > 0.0 && s_star < l0) {
        return 0.0;
    }
    let e = evaluate(span, h, va, s_star);
    // Distance of (x, z) from the line through the origin along (ℓ_h, rise).
    (e.x * span.rise - e.z * span.horizontal).abs() / chord
}

/// The lowest tension at the platform at which the sag is at most `max_sag`, to a relative
/// 1e-10 and on the side that meets the bound; `None` when even `upper` (the cable's limit)
/// sags more.
pub fn tension_for_sag(span: &Span, max_sag: f64, upper: f64) -> Option<f64> {
    // ln(sag / max_sag): about linear in ln(tension), since the sag is about q ℓ² / (8 T).
    let excess = |t: f64| match solve(span, t) {
        Ok(c) => (c.sag / max_sag).ln(),
        Err(_) => f64::INFINITY,
    };
    let mut g_hi = excess(upper);
    if g_hi > 0.0 {
        return None;
    }
    let chord = span.horizontal.hypot(span.rise);
    let estimate = span.weight_per_length * chord * span.horizontal / (8.0 * max_sag);
    if !(estimate > 0.0) {
        // No weight across the chord: no sag at any positive tension.
        return Some(0.0);
    }
    let mut hi = upper;
    let mut lo = (estimate / 8.0).min(upper);
    let mut g_lo = excess(lo);
    while g_lo <= 0.0 {
        (hi, g_hi) = (lo, g_lo);
        lo /= 8.0;
        if lo < upper * 1e-12 {
            return Some(lo);
        }
        g_lo = excess(lo);
    }
    // Illinois regula falsi in ln(tension), bisecting while an end has no catenary.
    let mut kept_side = 0i8;
    for _ in 0..100 {
        if hi - lo <= 1e-10 * hi {
            break;
        }
        let (a, b) = (lo.ln(), hi.ln());
        let mut x = if g_lo.is_finite() && g_hi.is_finite() && g_lo != g_hi {
            a - g_lo * (b - a) / (g_hi - g_lo)
        } else {
            0.5 * (a + b)
        };
        let margin = 1e-3 * (b - a);
        x = x.clamp(a + margin, b - margin);
        let t = x.exp();
        let g = excess(t);
        if g > 0.0 {
            (lo, g_lo) = (t, g);
            if kept_side == 1 {
                g_hi *= 0.5;
            }
            kept_side = 1;
        } else {
            (hi, g_hi) = (t, g);
            if kept_side == -1 {
                g_lo *= 0.5;
            }
            kept_side = -1;
        }
    }
    Some(hi)
}
