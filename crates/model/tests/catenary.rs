//! The elastic catenary against independent computations: a scan and bisection on the end
//! force's angle (equivalently the horizontal force H = f cos φ) with the span integrals summed
//! by Simpson's rule from the cable's differential equations, the classical inextensible
//! catenary between level supports, and the parabolic approximation of a taut cable.

use cablebench_model::catenary::{solve, tension_for_sag, Span};

/// Simpson's rule with `m` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, m: usize) -> f64 {
    let h = (b - a) / m as f64;
    let mut sum = f(a) + f(b);
    for k in 1..m {
        sum += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

/// The end point `(x, z)` after unstretched length `l0` from the platform with end forces
/// `(h, va)`, by quadrature of dx/ds = H/T + H/EA, dz/ds = V/T + V/EA.
fn end_point(span: &Span, h: f64, va: f64, l0: f64) -> (f64, f64) {
    let (q, ea) = (span.weight_per_length, span.axial_stiffness);
    let t = |s: f64| h.hypot(va + q * s);
    let x = simpson(|s| h / t(s) + h / ea, 0.0, l0, 4000);
    let z = simpson(|s| (va + q * s) / t(s) + (va + q * s) / ea, 0.0, l0, 4000);
    (x, z)
}

/// The unstretched length whose horizontal span is the chord's, by bisection (x grows with L₀).
fn length_for_span(span: &Span, h: f64, va: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while end_point(span, h, va, hi).0 < span.horizontal {
        hi *= 2.0;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if end_point(span, h, va, mid).0 < span.horizontal {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The taut catenary at platform tension `f`: from the chord's angle (where the cable ends
/// above the exit point) down in small steps to the first angle where it ends below, then
/// bisection between the two. Returns (H, V_A).
fn reference(span: &Span, f: f64) -> (f64, f64) {
    let height_error = |phi: f64| {
        let (h, va) = (f * phi.cos(), f * phi.sin());
        end_point(span, h, va, length_for_span(span, h, va)).1 - span.rise
    };
    let mut hi = span.rise.atan2(span.horizontal);
    assert!(
        height_error(hi) > 0.0,
        "the chord's angle ends above the exit point"
    );
    let mut lo = hi;
    while height_error(lo) > 0.0 {
        hi = lo;
        lo -= 0.02;
        assert!(lo > -1.5, "no taut catenary found by the scan");
    }
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if height_error(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let phi = 0.5 * (lo + hi);
    (f * phi.cos(), f * phi.sin())
}

fn cases() -> Vec<(Span, f64)> {
    let span = |horizontal, rise, weight_per_length, axial_stiffness| Span {
        horizontal,
        rise,
        weight_per_length,
        axial_stiffness,
    };
    vec![
        // The paper robot's scale: 4 mm steel (0.064 kg/m, kgf units), EA ≈ 85 000 kgf.
        (span(5.0, 3.0, 0.064, 85_000.0), 40.0),
        (span(5.0, 3.0, 0.064, 85_000.0), 2.0),
        (span(12.0, 1.0, 0.5, 2_000.0), 30.0),
        // A cable that descends from the platform to its exit point.
        (span(4.0, -2.0, 1.0, 10_000.0), 25.0),
        // A soft cable: the stretch is a tenth of its length.
        (span(3.0, 2.0, 0.2, 100.0), 10.0),
    ]
}

/// Newton's solution equals the scan-and-bisection one, end forces within 1e-7 of the tension
/// (the quadrature's and the bisection's error together).
#[test]
fn newton_agrees_with_bisection_on_the_end_force_angle() {
    for (span, f) in cases() {
        let c = solve(&span, f).expect("a taut catenary");
        let (h, va) = reference(&span, f);
        assert!(
            (c.horizontal_force - h).abs() < 1e-7 * f && (c.vertical_force - va).abs() < 1e-7 * f,
            "{span:?} at {f}: Newton ({}, {}) against bisection ({h}, {va})",
            c.horizontal_force,
            c.vertical_force
        );
        // The returned length closes the span, by quadrature (relative 1e-9 of the chord).
        let (x, z) = end_point(
            &span,
            c.horizontal_force,
            c.vertical_force,
            c.unstretched_length,
        );
        let chord = span.horizontal.hypot(span.rise);
        assert!((x - span.horizontal).abs() < 1e-9 * chord);
        assert!((z - span.rise).abs() < 1e-9 * chord);
    }
}

/// Between level supports an inextensible cable is the classical catenary: end tension
/// T = H cosh(ℓ/2a) and sag d = a (cosh(ℓ/2a) − 1) with a = H/q; H found here by bisection.
#[test]
fn level_supports_give_the_classical_catenary() {
    let (l, q) = (10.0, 2.0);
    for t in [20.0, 50.0, 500.0] {
        let span = Span {
            horizontal: l,
            rise: 0.0,
            weight_per_length: q,
            axial_stiffness: 1e12,
        };
        let tension = |h: f64| h * (q * l / (2.0 * h)).cosh();
        let (mut lo, mut hi) = (t * 0.3, t);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if tension(mid) > t {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let h = 0.5 * (lo + hi);
        let a = h / q;
        let sag = a * ((l / (2.0 * a)).cosh() - 1.0);
        let c = solve(&span, t).unwrap();
        assert!((c.horizontal_force - h).abs() < 1e-8 * t, "H at {t}");
        assert!(
            (c.sag - sag).abs() < 1e-8 * sag,
            "sag at {t}: {} vs {sag}",
            c.sag
        );
    }
}

/// A taut cable sags like the parabola q ℓ_h ℓ / (8 T) (within 1 % when the sag is below a
/// thousandth of the chord), and the sag vanishes in proportion as the weight does.
#[test]
fn sag_follows_the_parabola_and_vanishes_with_the_weight() {
    let base = Span {
        horizontal: 6.0,
        rise: 4.0,
        weight_per_length: 0.064,
        axial_stiffness: 85_000.0,
    };
    let chord = base.horizontal.hypot(base.rise);
    let t = 100.0;
    let parabola = base.weight_per_length * base.horizontal * chord / (8.0 * t);
    let c = solve(&base, t).unwrap();
    assert!(c.sag < 1e-3 * chord);
    assert!(
        (c.sag / parabola - 1.0).abs() < 0.01,
        "{} vs {parabola}",
        c.sag
    );
    let mut previous = c.sag;
    for scale in [1e-2, 1e-4, 1e-8] {
        let light = Span {
            weight_per_length: base.weight_per_length * scale,
            ..base
        };
        let sag = solve(&light, t).unwrap().sag;
        assert!(
            (sag / (c.sag * scale) - 1.0).abs() < 0.01,
            "sag {sag} at weight scale {scale}"
        );
        assert!(sag < previous);
        previous = sag;
    }
    let weightless = Span {
        weight_per_length: 0.0,
        ..base
    };
    assert_eq!(solve(&weightless, t).unwrap().sag, 0.0);
}

/// The sag-bound tension meets the bound, and a tension a hair lower does not.
#[test]
fn the_sag_bound_tension_is_the_lowest_meeting_the_bound() {
    for (span, _) in cases() {
        let bound = 0.01;
        let t = tension_for_sag(&span, bound, 1e6).expect("some tension meets 1 cm");
        assert!(solve(&span, t).unwrap().sag <= bound);
        let lower = t * (1.0 - 1e-8);
        assert!(solve(&span, lower).map_or(true, |c| c.sag > bound));
    }
    // No tension up to the limit meets an impossible bound.
    let (span, _) = cases()[2];
    assert_eq!(tension_for_sag(&span, 1e-9, 50.0), None);
}

/// A non-positive tension is slack, never a NaN.
#[test]
fn a_slack_cable_is_an_error_not_a_nan() {
    let (span, _) = cases()[0];
    assert!(solve(&span, 0.0).is_err());
    assert!(solve(&span, -1.0).is_err());
    assert!(solve(&span, f64::NAN).is_err());
}

/// The pose's tension floor: the eigenfrequency bound is the taut string's T = 4 f² l² ρ
/// turned into the robot's force unit by |gravity| / gravity_acceleration (kgf here), the sag
/// bound is `tension_for_sag` on the cable's own span, and each cable's floor is the larger.
#[test]
fn the_tension_floor_is_the_larger_of_the_frequency_and_sag_bounds() {
    use cablebench_model::presets::scaled_cogiro;
    use cablebench_model::{CablePhysics, CableProperties, Pose, Robot, TensionFloor, Vector3};
    let paper = scaled_cogiro();
    let n = paper.cable_count();
    let robot_with = |floor: TensionFloor| {
        let mut spec = paper.spec().clone();
        spec.cables = Some(CableProperties {
            density: vec![0.064; n],
            axial_stiffness: vec![85_342.0; n],
            diameter: None,
            gravity_acceleration: 9.80665,
            sag_bound: None,
            tension_floor: floor,
            stiffness_bound: None,
        });
        Robot::new(spec).unwrap()
    };
    let pose = Pose::at(Vector3::new(1.0, 0.5, 1.5));
    let frequency = robot_with(TensionFloor {
        max_sag: None,
        min_frequency: Some(3.0),
    });
    let physics = CablePhysics::at(&frequency, &pose).unwrap().unwrap();
    let floor = physics.tension_floor(frequency.cables().unwrap(), &frequency);
    let lengths = cablebench_model::cable_lengths(&frequency, &pose).unwrap();
    for (t, l) in floor.iter().zip(&lengths) {
        // Newtons (kg m/s²) over 9.80665 N per kgf.
        let expected = 4.0 * 9.0 * l * l * 0.064 / 9.80665;
        assert!(
            (t - expected).abs() <= 1e-12 * expected,
            "{t} vs {expected}"
        );
    }
    let both = robot_with(TensionFloor {
        max_sag: Some(0.01),
        min_frequency: Some(3.0),
    });
    let physics = CablePhysics::at(&both, &pose).unwrap().unwrap();
    let combined = physics.tension_floor(both.cables().unwrap(), &both);
    for (i, (c, f)) in combined.iter().zip(&floor).enumerate() {
        assert!(c >= f, "cable {i}");
        if c > f {
            // The sag bound decides: the cable's own catenary at that tension sags 10 mm
            // (within the floor's relative 1e-10 in tension, so 1e-8 in sag).
            let spec = both.spec();
            let d = spec.anchors[i] - (pose.position + spec.attachments[i]);
            let span = Span {
                horizontal: d.x.hypot(d.y),
                rise: d.z,
                weight_per_length: 0.064,
                axial_stiffness: 85_342.0,
            };
            let sag = solve(&span, *c).unwrap().sag;
            assert!(
                sag <= 0.01 && sag > 0.01 * (1.0 - 1e-8),
                "cable {i}: sag {sag}"
            );
        }
    }
    assert!(combined.iter().zip(&floor).any(|(c, f)| c > f));
}
