//! Redundancy 1 (7 cables) on fixed-size arrays: the solutions of `W f = w` form the line
//! `f = f_p + λ d` (d a unit vector spanning ker W), so every p-norm problem is a convex
//! function of one real λ and every set of limits an interval of λ.
//!
//! Exact 1-D answers, no iteration except Newton for 1 < p < ∞:
//! - p = 2: `λ = −aᵀd / dᵀd` (with `a = f_p − c`);
//! - p = 1: a weighted median of the breakpoints `−a_i / d_i` (weights `|d_i|`);
//! - p = ∞: the lowest point of the upper envelope of the 14 lines `±(a_i + λ d_i)`, the
//!   highest crossing of a rising and a falling line ([`minimize_max_of_lines`]);
//! - 1 < p < ∞: Newton safeguarded by bisection on the bracket of breakpoints, outside which
//!   every term grows;
//! - with limits: the minimizer of a convex function of λ on an interval is the free minimizer
//!   clamped to it, so the limits cost one interval computation ([`Segment::interval`]).
//!
//! The static-workspace test is whether the box interval is non-empty. The conformance suite
//! holds these paths to Clarabel on 7-cable robots; `solvers::segment`'s own tests hold the
//! envelope to a brute-force scan.

use crate::factorization::Nullspace;
use crate::solvers::newton::{minimize_on_bracket, Power};

/// The number of cables of redundancy 1.
pub const CABLES: usize = 7;

/// The factorization of a 7-cable pose as arrays: `f = particular + λ · direction`.
#[derive(Debug, Clone)]
pub struct Segment {
    /// The minimum-norm particular solution f_p.
    pub particular: [f64; CABLES],
    /// The unit vector spanning ker W.
    pub direction: [f64; CABLES],
    /// Lower tension limits.
    pub f_min: [f64; CABLES],
    /// Upper tension limits.
    pub f_max: [f64; CABLES],
}

impl Segment {
    /// The arrays of a 7-cable factorization.
    pub(crate) fn from_factorization(ns: &Nullspace, f_min: &[f64], f_max: &[f64]) -> Segment {
        let array = |v: &[f64]| std::array::from_fn(|i| v[i]);
        Segment {
            particular: array(ns.particular.as_slice()),
            direction: array(ns.basis.as_slice()),
            f_min: array(f_min),
            f_max: array(f_max),
        }
    }

    /// `f_p − c`, with `c = f_mid` when `mid`, else 0.
    pub fn offset(&self, mid: bool) -> [f64; CABLES] {
        std::array::from_fn(|i| {
            let c = if mid {
                0.5 * (self.f_min[i] + self.f_max[i])
            } else {
                0.0
            };
            self.particular[i] - c
        })
    }

    /// `f_p + λ d`.
    pub fn tensions(&self, lambda: f64) -> [f64; CABLES] {
        std::array::from_fn(|i| self.particular[i] + lambda * self.direction[i])
    }

    /// The interval of λ where `f ≥ f_min − slack` (and `f ≤ f_max + slack` when `upper`);
    /// `None` when it is empty. An interval empty by less than 1e-12 of its ends' size is
    /// rounding, and returned as the point between them.
    pub fn interval(&self, upper: bool, slack: f64) -> Option<(f64, f64)> {
        self.bounded(true, upper, slack)
    }

    /// [`Segment::interval`] with the lower limits optional too.
    fn bounded(&self, lower: bool, upper: bool, slack: f64) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..CABLES {
            let (p, d) = (self.particular[i], self.direction[i]);
            let below = if lower {
                self.f_min[i] - slack - p
            } else {
                f64::NEG_INFINITY
            };
            let above = if upper {
                self.f_max[i] + slack - p
            } else {
                f64::INFINITY
            };
            if d.abs() <= 1e-14 {
                // This tension does not move along the line.
                if below > 1e-12 * (1.0 + p.abs()) || above < -1e-12 * (1.0 + p.abs()) {
                    return None;
                }
                continue;
            }
            let (t0, t1) = if d > 0.0 {
                (below / d, above / d)
            } else {
                (above / d, below / d)
            };
            lo = lo.max(t0);
            hi = hi.min(t1);
        }
        if lo > hi {
            if lo - hi <= 1e-12 * (1.0 + lo.abs()) {
                let mid = 0.5 * (lo + hi);
                return Some((mid, mid));
            }
            return None;
        }
        Some((lo, hi))
    }
}

/// The optimally-safe LP on the line: `max s` s.t. `f ≥ f_min + s`, `f ≤ f_max − α s`, as
/// `min_λ max_i max(f_min,i − f_i(λ), (f_i(λ) − f_max,i)/α)` ([`minimize_max_of_lines`]; with
/// α = 0 the upper limits are hard, an interval the minimizer is clamped to). Returns λ and
/// s*; `None` when α = 0 and the upper limits alone leave no λ or no finite optimum (the
/// general paths then decide).
pub(crate) fn max_margin(seg: &Segment, alpha: f64) -> Option<(f64, f64)> {
    let mut c = [0.0; 2 * CABLES];
    let mut m = [0.0; 2 * CABLES];
    let mut k = 0;
    for i in 0..CABLES {
        let (p, d) = (seg.particular[i], seg.direction[i]);
        (c[k], m[k]) = (seg.f_min[i] - p, -d);
        k += 1;
        if alpha > 0.0 {
            (c[k], m[k]) = ((p - seg.f_max[i]) / alpha, d / alpha);
            k += 1;
        }
    }
    let (c, m) = (&c[..k], &m[..k]);
    let mut lambda = minimize_max_of_lines(c, m);
    if alpha == 0.0 {
        let (lo, hi) = seg.bounded(false, true, 0.0)?;
        lambda = lambda.max(lo).min(hi);
    }
    if !lambda.is_finite() {
        return None;
    }
    let worst = c
        .iter()
        .zip(m)
        .map(|(c, m)| c + m * lambda)
        .fold(f64::NEG_INFINITY, f64::max);
    Some((lambda, -worst))
}

/// The analytic centre on the line: the minimizer of the barrier
/// `φ(λ) = −Σ log(f_i − f_min,i) − Σ log(f_max,i − f_i)` on the open interval where every
/// tension is strictly inside its limits, by [`safeguarded_newton`] on φ′ (which runs from −∞
/// to +∞ across the interval, φ being strictly convex there). `None` when the interval has no
/// interior (the caller reports why, from the margin).
pub fn analytic_centre(seg: &Segment) -> Option<(f64, u32)> {
    let (lo, hi) = seg.interval(true, 0.0)?;
    if !(lo < hi) || !lo.is_finite() || !hi.is_finite() {
        return None;
    }
    let derivs = |lambda: f64| {
        let (mut g, mut h) = (0.0, 0.0);
        for i in 0..CABLES {
            let d = seg.direction[i];
            let f = seg.particular[i] + lambda * d;
            let (below, above) = (f - seg.f_min[i], seg.f_max[i] - f);
            g += -d / below + d / above;
            h += d * d / (below * below) + d * d / (above * above);
        }
        (g, h)
    };
    Some(minimize_on_bracket(derivs, lo, hi))
}

/// The minimizer of `‖a + λ d‖₂`: `−aᵀd / dᵀd`.
pub(crate) fn least_squares(a: &[f64; CABLES], d: &[f64; CABLES]) -> f64 {
    let (ad, dd) = (0..CABLES).fold((0.0, 0.0), |(x, y), i| (x + a[i] * d[i], y + d[i] * d[i]));
    -ad / dd
}

/// A minimizer of `max_k (c_k + λ m_k)` over λ ∈ ℝ: the crossing of the rising line and the
/// falling line whose crossing is highest. For any rising r and falling f, `max(r, f)` is
/// lowest at their crossing, so no λ does better than the highest crossing value v*; and at
/// that crossing every other rising line is at most v* (one above it would cross f higher) and
/// so is every falling one, so the envelope of the sloped lines equals v* there. Flat lines only
/// raise the value, not the place. `+∞` when no line rises (the envelope never stops falling,
/// or is flat: then any λ minimizes it and `0` is returned), `−∞` when none falls.
pub(crate) fn minimize_max_of_lines(c: &[f64], m: &[f64]) -> f64 {
    let rising = m.iter().any(|&s| s > 0.0);
    let falling = m.iter().any(|&s| s < 0.0);
    match (rising, falling) {
        (false, false) => return 0.0,
        (false, true) => return f64::INFINITY,
        (true, false) => return f64::NEG_INFINITY,
        (true, true) => {}
    }
    let (mut best, mut best_value) = (0.0, f64::NEG_INFINITY);
    for (&ci, &mi) in c.iter().zip(m) {
        if mi <= 0.0 {
            continue;
        }
        for (&cj, &mj) in c.iter().zip(m) {
            if mj >= 0.0 {
                continue;
            }
            let x = (cj - ci) / (mi - mj);
            let value = ci + mi * x;
            if value > best_value {
                best_value = value;
                best = x;
            }
        }
    }
    best
}

/// A minimizer of `‖a + λ d‖_∞` ([`minimize_max_of_lines`] on the 14 lines `±(a_i + λ d_i)`).
pub(crate) fn inf_norm_free(a: &[f64; CABLES], d: &[f64; CABLES]) -> f64 {
    let mut c = [0.0; 2 * CABLES];
    let mut m = [0.0; 2 * CABLES];
    for i in 0..CABLES {
        (c[2 * i], m[2 * i]) = (a[i], d[i]);
        (c[2 * i + 1], m[2 * i + 1]) = (-a[i], -d[i]);
    }
    let x = minimize_max_of_lines(&c, &m);
    // Every line rises on one side, so the envelope is bounded below and x is finite, unless
    // d = 0 (impossible for a unit vector).
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// A minimizer of `‖a + λ d‖₁ = Σ |d_i| |λ + a_i/d_i|`: a weighted median of the breakpoints.
pub(crate) fn one_norm_free(a: &[f64; CABLES], d: &[f64; CABLES]) -> f64 {
    let mut points = [(0.0, 0.0); CABLES];
    let mut k = 0;
    for i in 0..CABLES {
        if d[i] != 0.0 {
            points[k] = (-a[i] / d[i], d[i].abs());
            k += 1;
        }
    }
    let points = &mut points[..k];
    if points.is_empty() {
        return 0.0;
    }
    points.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    let half = 0.5 * points.iter().map(|p| p.1).sum::<f64>();
    let mut acc = 0.0;
    for p in points.iter() {
        acc += p.1;
        if acc >= half {
            return p.0;
        }
    }
    points[k - 1].0
}

/// The minimizer of `‖a + λ d‖_p` for 1 < p < ∞, and the derivative evaluations it took:
/// Newton safeguarded by bisection on `[min, max]` of the breakpoints `−a_i/d_i` (beyond them
/// every term grows, so the minimizer is inside). Derivatives are scaled by the largest `|u|`
/// so that p = 1000 neither overflows nor underflows.
pub(crate) fn pnorm_free(a: &[f64; CABLES], d: &[f64; CABLES], p: f64) -> (f64, u32) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..CABLES {
        if d[i] != 0.0 {
            let t = -a[i] / d[i];
            lo = lo.min(t);
            hi = hi.max(t);
        }
    }
    if !(lo < hi) {
        // One breakpoint (or none): every term vanishes or is smallest there.
        return (if lo.is_finite() { lo } else { 0.0 }, 0);
    }
    let power = (p >= 2.0).then(|| Power::new(p));
    // φ′(λ) and φ″(λ), both divided by p · max|u|^(p−1) (which keeps their signs and ratio).
    let derivs = |lambda: f64| {
        let u: [f64; CABLES] = std::array::from_fn(|i| a[i] + lambda * d[i]);
        let scale = u.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if scale == 0.0 {
            return (0.0, 1.0);
        }
        let (mut g, mut h) = (0.0, 0.0);
        for i in 0..CABLES {
            let r = u[i].abs() / scale;
            // |u|^(p−2), scaled; infinite at u = 0 for p < 2 (handled below).
            let pm2 = match &power {
                Some(power) => power.pm2(r),
                None if r == 0.0 => f64::INFINITY,
                None => r.powf(p - 2.0),
            };
            if r > 0.0 {
                g += d[i] * u[i].signum() * r * pm2;
            }
            h += (p - 1.0) * d[i] * d[i] * pm2 / scale;
        }
        // A curvature that is not finite (|u_i| = 0 with p < 2) is reported as 0, which makes
        // the search bisect there.
        (g, if h.is_finite() { h } else { 0.0 })
    };
    minimize_on_bracket(derivs, lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded sequence in [−1, 1).
    fn numbers(seed: u64, k: usize) -> Vec<f64> {
        let mut s = seed;
        (0..k)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect()
    }

    fn norm(a: &[f64; CABLES], d: &[f64; CABLES], lambda: f64, p: f64) -> f64 {
        let u = (0..CABLES).map(|i| (a[i] + lambda * d[i]).abs());
        if p.is_infinite() {
            u.fold(0.0, f64::max)
        } else {
            u.map(|x| x.powf(p)).sum::<f64>().powf(1.0 / p)
        }
    }

    #[test]
    fn one_dimensional_minimizers_beat_a_dense_scan() {
        // A scan of 200,001 λ over the breakpoints' range, refined around its best point by a
        // second scan 1000× finer: no minimizer may be worse than the scan by more than 1e-9
        // relative (the scans cannot be better than exact, only equal up to their spacing).
        for seed in 0..40 {
            let v = numbers(seed, 2 * CABLES);
            let a: [f64; CABLES] = std::array::from_fn(|i| 50.0 * v[i]);
            let raw: [f64; CABLES] = std::array::from_fn(|i| v[CABLES + i]);
            let len = raw.iter().map(|x| x * x).sum::<f64>().sqrt();
            let d: [f64; CABLES] = raw.map(|x| x / len);
            let bps: Vec<f64> = (0..CABLES).map(|i| -a[i] / d[i]).collect();
            let lo = bps.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = bps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            for p in [1.0, 1.5, 2.0, 3.0, 4.0, 7.0, 1000.0, f64::INFINITY] {
                let lambda = if p == 1.0 {
                    one_norm_free(&a, &d)
                } else if p == 2.0 {
                    least_squares(&a, &d)
                } else if p.is_infinite() {
                    inf_norm_free(&a, &d)
                } else {
                    pnorm_free(&a, &d, p).0
                };
                let mine = norm(&a, &d, lambda, p);
                let scan = |from: f64, to: f64| {
                    (0..=200_000)
                        .map(|k| from + (to - from) * k as f64 / 200_000.0)
                        .map(|x| (norm(&a, &d, x, p), x))
                        .fold((f64::INFINITY, 0.0), |b, c| if c.0 < b.0 { c } else { b })
                };
                let (coarse, at) = scan(lo - 1.0, hi + 1.0);
                let step = (hi - lo + 2.0) / 200_000.0;
                let (fine, _) = scan(at - step, at + step);
                let best = coarse.min(fine);
                assert!(
                    mine <= best * (1.0 + 1e-9),
                    "seed {seed}, p {p}: {mine} at {lambda} vs scan {best}"
                );
            }
        }
    }

    #[test]
    fn the_highest_crossing_is_the_lowest_point_of_random_envelopes() {
        // Random sets of 3 to 14 lines with both slopes: the envelope at the returned λ is no
        // higher than a 400,001-point scan over the crossings' range (1e-9 relative).
        for seed in 0..60 {
            let k = 3 + (seed as usize % 12);
            let v = numbers(1000 + seed, 2 * k);
            let c: Vec<f64> = v[..k].iter().map(|x| 10.0 * x).collect();
            let mut m: Vec<f64> = v[k..].to_vec();
            m[0] = m[0].abs() + 0.1;
            m[1] = -(m[1].abs() + 0.1);
            let envelope = |x: f64| {
                c.iter()
                    .zip(&m)
                    .map(|(c, m)| c + m * x)
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let x = minimize_max_of_lines(&c, &m);
            let scan = (0..=400_000)
                .map(|i| -500.0 + 1000.0 * i as f64 / 400_000.0)
                .map(envelope)
                .fold(f64::INFINITY, f64::min);
            let mine = envelope(x);
            assert!(
                mine <= scan + 1e-9 * scan.abs().max(1.0),
                "seed {seed}: {mine} vs {scan}"
            );
        }
    }

    #[test]
    fn the_envelope_of_lines_is_lowest_at_the_crossing() {
        // max(x, −x + 2, 0.5) is lowest at x = 1 (value 1); a flat envelope returns 0; an
        // envelope that only falls is minimized at +∞.
        let x = minimize_max_of_lines(&[0.0, 2.0, 0.5], &[1.0, -1.0, 0.0]);
        assert!((x - 1.0).abs() < 1e-15);
        assert_eq!(minimize_max_of_lines(&[1.0, 2.0], &[0.0, 0.0]), 0.0);
        assert_eq!(
            minimize_max_of_lines(&[1.0, 2.0], &[-1.0, 0.0]),
            f64::INFINITY
        );
    }
}
