//! The Dynamic Response Index against closed-form answers and an independent fine integration.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use viscoelastic_spine::dri::{Dri, G, OMEGA, ZETA};

/// Closed form for a step `A` held from t = 0: `x_max = A (1 + exp(-zeta pi / sqrt(1 - zeta^2)))
/// / omega^2`, so DRI = (A / g)(1 + exp(...)).
fn step_dri(a: f64) -> f64 {
    (a / G) * (1.0 + (-ZETA * std::f64::consts::PI / (1.0 - ZETA * ZETA).sqrt()).exp())
}

#[test]
fn ten_g_step_gives_14_858_at_any_communication_step() {
    let a = 10.0 * G;
    let exact = step_dri(a);
    // 10 (1 + exp(-0.7221)) = 14.8575, the 14.858 quoted by the seat literature.
    assert!((exact - 14.858).abs() < 1e-3, "closed form {exact}");
    for h in [1e-4, 1e-3, 3.7e-3, 0.01, 0.0593, 0.25, 2.0] {
        let mut d = Dri::REST;
        let mut t = 0.0;
        while t < 2.0 {
            d.advance(a, 0.0, h);
            t += h;
        }
        let err = (d.index() - exact).abs();
        assert!(err <= 1e-9 * exact, "h = {h}: DRI {} vs {exact}", d.index());
    }
}

#[test]
fn short_pulse_gives_about_3_96_per_metre_per_second() {
    // A 2 ms half-sine-like rectangular pulse of 50 g: velocity change 0.98 m/s.
    let (a, width) = (50.0 * G, 0.002);
    let dv = a * width;
    let mut d = Dri::REST;
    d.advance(a, 0.0, width);
    for _ in 0..100 {
        d.advance(0.0, 0.0, 0.005);
    }
    let ratio = d.index() / dv;
    // The impulse limit: omega / g * exp(-zeta / sqrt(1 - zeta^2) * atan(sqrt(1 - zeta^2) / zeta)).
    let r = (1.0 - ZETA * ZETA).sqrt();
    let limit = OMEGA / G * (-ZETA / r * (r / ZETA).atan()).exp();
    assert!((limit - 3.96).abs() < 0.01, "impulse limit {limit}");
    assert!(
        (ratio - limit).abs() < 0.02 * limit,
        "ratio {ratio} vs {limit}"
    );
}

/// Independent reference: classical RK4 with a tiny step, the maximum taken over its samples.
fn rk4_dri(input: impl Fn(f64) -> f64, t_end: f64, dt: f64) -> f64 {
    let f = |t: f64, x: f64, v: f64| (v, input(t) - 2.0 * ZETA * OMEGA * v - OMEGA * OMEGA * x);
    let (mut x, mut v, mut t, mut max_x) = (0.0f64, 0.0f64, 0.0, 0.0f64);
    while t < t_end - 0.5 * dt {
        let (k1x, k1v) = f(t, x, v);
        let (k2x, k2v) = f(t + 0.5 * dt, x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
        let (k3x, k3v) = f(t + 0.5 * dt, x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
        let (k4x, k4v) = f(t + dt, x + dt * k3x, v + dt * k3v);
        x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        t += dt;
        max_x = max_x.max(x);
    }
    OMEGA * OMEGA * max_x / G
}

#[test]
fn ramp_input_with_linear_pieces_matches_a_fine_integration() {
    // A catapult-like pulse: ramp to 15 g in 0.1 s, hold, ramp down, with steps that do not
    // line up with the maximum.
    let pulse = |t: f64| -> f64 {
        let a = 15.0 * G;
        if t < 0.1 {
            a * t / 0.1
        } else if t < 0.15 {
            a
        } else if t < 0.2 {
            a * (0.2 - t) / 0.05
        } else {
            0.0
        }
    };
    let reference = rk4_dri(pulse, 0.5, 1e-6);
    // Communication steps that hit the corners, with the exact slope of each piece.
    let mut d = Dri::REST;
    let corners = [0.0, 0.1, 0.15, 0.2, 0.5];
    for w in corners.windows(2) {
        let n = 7;
        let h = (w[1] - w[0]) / n as f64;
        for k in 0..n {
            let t0 = w[0] + k as f64 * h;
            let a0 = pulse(t0);
            let a1 = (pulse(t0 + h - 1e-15) - a0) / h;
            d.advance(a0, a1, h);
        }
    }
    assert!(
        (d.index() - reference).abs() <= 1e-6 * reference,
        "{} vs {reference}",
        d.index()
    );
}

#[test]
fn state_round_trips_and_negative_inputs_do_not_count() {
    let mut d = Dri::REST;
    d.advance(-5.0 * G, 0.0, 0.05);
    assert_eq!(d.index(), 0.0, "tension never raises the compression index");
    assert!(d.deflection() < 0.0);
    let copy = Dri::from_array(d.to_array()).unwrap();
    assert_eq!(copy, d);
    assert!(Dri::from_array([f64::NAN, 0.0, 0.0]).is_none());
}
