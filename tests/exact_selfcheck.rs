//! Self-checks of the exact reference solutions in `tests/common/exact.rs`: the boundary
//! conditions, the field equations (by finite differences), the static states, the `mu -> 0`
//! limit, and two independent Maxwell methods (reflection expansion with telegraph kernels
//! against the modal residue series) agreeing.
//!
//! Measured (release, paper constants, 4.5 g ramp with 0.05 s rise, t <= 0.3 s, away from wave
//! fronts): reflection vs modal series (1e5 modes) within 1e-11 of A for the head acceleration
//! and 1e-14 of `rho A L` for stresses; doubling the quadrature density changes nothing above
//! 1e-15; the steady state at t = 6 s holds to 1e-14.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, dead_code)]

mod common;
use common::exact::*;

const L: f64 = 0.762;
const RHO: f64 = 1855.4;
const E: f64 = 1.197e6;
/// 1 / viscosity, viscosity 1e5 Pa s.
const MU: f64 = 1e-5;

fn c() -> f64 {
    (E / RHO).sqrt()
}

fn plateau() -> f64 {
    4.5 * 9.80665
}

fn paper_ramp() -> PiecewiseLinear {
    PiecewiseLinear::ramp(plateau(), 0.05)
}

/// Corners off any regular grid, continuous (so the acceleration is continuous).
fn kinked() -> PiecewiseLinear {
    PiecewiseLinear::new(vec![
        (0.0, 0.0),
        (0.013, 30.0),
        (0.041, -5.0),
        (0.0905, 20.0),
    ])
}

/// With jumps: a late start, a jump down and a step up at the end.
fn jumpy() -> PiecewiseLinear {
    PiecewiseLinear::new(vec![
        (0.004, 0.0),
        (0.017, 30.0),
        (0.017, 10.0),
        (0.06, 10.0),
        (0.06, 25.0),
    ])
}

/// Times at which some wave front (a corner of the input, delayed by a reflection path) reaches
/// `x`, up to `t_max`.
fn front_times(g: &PiecewiseLinear, x: f64, t_max: f64) -> Vec<f64> {
    let c = c();
    let mut out = Vec::new();
    for tk in g.times() {
        let mut n = 0.0;
        loop {
            let t1 = tk + (2.0 * n * L + x) / c;
            let t2 = tk + (2.0 * (n + 1.0) * L - x) / c;
            if t1 > t_max {
                break;
            }
            out.push(t1);
            out.push(t2);
            n += 1.0;
        }
    }
    out
}

fn far_from_fronts(g: &PiecewiseLinear, x: f64, t: f64, margin: f64) -> bool {
    front_times(g, x, t + 1.0)
        .iter()
        .all(|&f| (f - t).abs() > margin)
}

/// Sample times in (0, t_max] that stay `margin` away from the fronts at `x`.
fn smooth_times(g: &PiecewiseLinear, x: f64, t_max: f64, count: usize, margin: f64) -> Vec<f64> {
    (1..=count)
        .map(|i| t_max * i as f64 / count as f64 - 0.000_37)
        .filter(|&t| far_from_fronts(g, x, t, margin))
        .collect()
}

#[test]
fn input_is_left_continuous_and_its_integrals_are_exact() {
    let a = plateau();
    let step = PiecewiseLinear::step(a);
    assert_eq!(step.eval(-1.0), 0.0);
    assert_eq!(step.eval(0.0), 0.0, "left limit at the jump");
    assert_eq!(step.eval(1e-12), a);
    assert_eq!(step.eval(7.0), a);

    let j = jumpy();
    assert_eq!(j.eval(0.004), 0.0);
    assert_eq!(j.eval(0.017), 30.0, "left limit at the jump");
    assert!((j.eval(0.017 + 1e-12) - 10.0).abs() < 1e-8);
    assert_eq!(j.eval(0.06), 10.0);
    assert_eq!(j.eval(0.3), 25.0);

    // Ramp: V and U in closed form.
    let (y, g) = (0.05, paper_ramp());
    for &t in &[0.01, 0.05, 0.2] {
        let (v, u) = if t <= y {
            (a * t * t / (2.0 * y), a * t * t * t / (6.0 * y))
        } else {
            let d = t - y;
            (
                a * y / 2.0 + a * d,
                a * y * y / 6.0 + a * y / 2.0 * d + a * d * d / 2.0,
            )
        };
        assert!((g.integral(t) - v).abs() <= 1e-14 * v.abs());
        assert!((g.integral2(t) - u).abs() <= 1e-14 * u.abs());
    }

    // Any input: Simpson's rule between breakpoints is exact for g (linear) and V (quadratic).
    for g in [kinked(), jumpy(), paper_ramp(), step] {
        for &t in &[0.003, 0.017, 0.05, 0.071, 0.3] {
            let mut cuts: Vec<f64> = std::iter::once(0.0)
                .chain(g.times().filter(|&s| s > 0.0 && s < t))
                .chain(std::iter::once(t))
                .collect();
            cuts.dedup();
            let simpson = |f: &dyn Fn(f64) -> f64| -> f64 {
                cuts.windows(2)
                    .map(|w| {
                        // Interior points only: the value at a jump is irrelevant.
                        let (p, q) = (w[0], w[1]);
                        let e = 1e-9 * (q - p);
                        let (p1, q1) = (p + e, q - e);
                        let m = 0.5 * (p + q);
                        // Endpoints extrapolated linearly/quadratically would be exact too; the
                        // nudge costs O(1e-9) relative, well inside the tolerance below.
                        (q - p) / 6.0 * (f(p1) + 4.0 * f(m) + f(q1))
                    })
                    .sum()
            };
            let v = simpson(&|s| g.eval(s));
            let u = simpson(&|s| g.integral(s));
            let scale = 30.0 * t;
            assert!((g.integral(t) - v).abs() <= 1e-8 * scale, "V at {t}");
            assert!((g.integral2(t) - u).abs() <= 1e-8 * scale * t, "U at {t}");
        }
        // The corner decomposition rebuilds g, left limits included.
        for i in 0..400 {
            let t = i as f64 * 0.00025;
            let rebuilt: f64 = g
                .corners()
                .iter()
                .filter(|k| t > k.time)
                .map(|k| k.jump + k.slope_change * (t - k.time))
                .sum();
            assert!((rebuilt - g.eval(t)).abs() < 1e-12, "corners at {t}");
        }
    }
}

#[test]
fn elastic_boundary_conditions_and_head_formula() {
    let c = c();
    for g in [
        paper_ramp(),
        kinked(),
        jumpy(),
        PiecewiseLinear::step(plateau()),
    ] {
        for i in 0..=600 {
            let t = i as f64 * 0.0005;
            let a0 = elastic_acceleration(&g, L, c, 0.0, t);
            assert!((a0 - g.eval(t)).abs() < 1e-12 * 50.0, "a(0,{t})");
            assert_eq!(elastic_stress(&g, RHO, L, c, L, t), 0.0, "sigma(L,{t})");
            // a(L,t) = 2 sum_n (-1)^n g(t - (2n+1)L/c)
            let mut head = 0.0;
            let mut n = 0;
            while ((2 * n + 1) as f64) * L / c < t {
                let sign = if n % 2 == 0 { 2.0 } else { -2.0 };
                head += sign * g.eval(t - ((2 * n + 1) as f64) * L / c);
                n += 1;
            }
            let a_l = elastic_acceleration(&g, L, c, L, t);
            assert!((a_l - head).abs() < 1e-12 * 50.0, "a(L,{t})");
        }
    }
    // A front arriving exactly now contributes the left limit.
    let step = PiecewiseLinear::step(plateau());
    assert_eq!(elastic_acceleration(&step, L, c, L, L / c), 0.0);
    assert_eq!(
        elastic_acceleration(&step, L, c, L, L / c * (1.0 + 1e-12)),
        2.0 * plateau()
    );
}

/// Central-difference checks of `sigma_x = rho a`, `v_x = sigma_t / E + mu sigma`, `v_t = a`,
/// `u_t = v` and `d^2/dt^2 (u(0) - u(L)) = g - a(L)` at points away from wave fronts.
fn check_field_equations(mu: f64, g: &PiecewiseLinear) {
    let c = c();
    let a_scale = 40.0;
    let s_scale = RHO * a_scale * L;
    let h = 1e-6;
    let field = |q: Quantity, x: f64, t: f64| -> f64 {
        match (mu == 0.0, q) {
            (true, Quantity::Acceleration) => elastic_acceleration(g, L, c, x, t),
            (true, Quantity::Velocity) => elastic_velocity(g, L, c, x, t),
            (true, Quantity::Displacement) => elastic_displacement(g, L, c, x, t),
            (true, Quantity::Stress) => elastic_stress(g, RHO, L, c, x, t),
            (false, q) => maxwell_field(q, g, RHO, E, mu, L, x, t, 1.0),
        }
    };
    let comp = |t: f64| {
        if mu == 0.0 {
            elastic_compression(g, L, c, t)
        } else {
            maxwell_compression(g, RHO, E, mu, L, t)
        }
    };
    let acc = |x, t| field(Quantity::Acceleration, x, t);
    let vel = |x, t| field(Quantity::Velocity, x, t);
    let disp = |x, t| field(Quantity::Displacement, x, t);
    let stress = |x, t| field(Quantity::Stress, x, t);
    let mut checked = 0;
    for &x in &[0.1 * L, 0.37 * L, 0.5 * L, 0.83 * L] {
        for t in smooth_times(g, x, 0.3, 40, 1e-4) {
            let d_dx = |f: &dyn Fn(f64, f64) -> f64| (f(x + h, t) - f(x - h, t)) / (2.0 * h);
            let d_dt = |f: &dyn Fn(f64, f64) -> f64| (f(x, t + h) - f(x, t - h)) / (2.0 * h);
            let (a, v, s) = (acc(x, t), vel(x, t), stress(x, t));
            let r1 = d_dx(&stress) - RHO * a;
            assert!(
                r1.abs() < 1e-6 * s_scale / L,
                "sigma_x = rho a at x={x} t={t}: {r1}"
            );
            let r2 = d_dx(&vel) - d_dt(&stress) / E - mu * s;
            let strain_rate = a_scale * 0.3 / L;
            assert!(
                r2.abs() < 1e-6 * strain_rate,
                "constitutive at x={x} t={t}: {r2}"
            );
            let r3 = d_dt(&vel) - a;
            assert!(r3.abs() < 1e-6 * a_scale, "v_t = a at x={x} t={t}: {r3}");
            let r4 = d_dt(&disp) - v;
            assert!(
                r4.abs() < 1e-6 * a_scale * 0.3,
                "u_t = v at x={x} t={t}: {r4}"
            );
            checked += 1;
        }
    }
    assert!(checked > 100);
    let k = 1e-4;
    for t in smooth_times(g, L, 0.3, 30, 3e-4) {
        if g.times().any(|tk| (tk - t).abs() < 3e-4) {
            continue;
        }
        let second = (comp(t + k) - 2.0 * comp(t) + comp(t - k)) / (k * k);
        let want = g.eval(t) - acc(L, t);
        assert!(
            (second - want).abs() < 1e-5 * a_scale,
            "compression'' at {t}: {second} vs {want}"
        );
    }
}

#[test]
fn elastic_fields_satisfy_the_rod_equations() {
    check_field_equations(0.0, &paper_ramp());
    check_field_equations(0.0, &kinked());
}

#[test]
fn maxwell_fields_satisfy_the_rod_equations() {
    check_field_equations(MU, &paper_ramp());
    check_field_equations(MU, &kinked());
    // A strongly damped rod (alpha = 60 1/s, overdamped first mode) as well.
    check_field_equations(1e-4, &kinked());
}

/// Mean over one period `4L/c` by Gauss-Legendre between the fronts (the elastic fields are
/// polynomial there).
fn period_mean(f: impl Fn(f64) -> f64, fronts: &[f64], t0: f64, period: f64) -> f64 {
    let nodes = [
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
        (0.0, 0.568_888_888_888_888_9),
        (0.538_469_310_105_683, 0.478_628_670_499_366_5),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let mut cuts: Vec<f64> = std::iter::once(t0)
        .chain(
            fronts
                .iter()
                .copied()
                .filter(|&s| s > t0 && s < t0 + period),
        )
        .chain(std::iter::once(t0 + period))
        .collect();
    cuts.sort_by(f64::total_cmp);
    let mut sum = 0.0;
    for w in cuts.windows(2) {
        let (p, q) = (w[0], w[1]);
        let m = 0.5 * (p + q);
        sum += 0.5
            * (q - p)
            * nodes
                .iter()
                .map(|&(x, wt)| wt * f(m + 0.5 * (q - p) * x))
                .sum::<f64>();
    }
    sum / period
}

#[test]
fn elastic_rod_oscillates_about_the_static_state() {
    let (c, a, g) = (c(), plateau(), paper_ramp());
    let period = 4.0 * L / c;
    for &t0 in &[0.06, 0.2, 1.0] {
        let fronts = front_times(&g, L, t0 + period + 0.1);
        let head = period_mean(
            |t| elastic_acceleration(&g, L, c, L, t),
            &fronts,
            t0,
            period,
        );
        assert!(
            (head - a).abs() < 1e-12 * a,
            "mean head acceleration {head}"
        );
        for &x in &[0.0, 0.3 * L, 0.5 * L] {
            let fronts = front_times(&g, x, t0 + period + 0.1);
            let mean = period_mean(|t| elastic_stress(&g, RHO, L, c, x, t), &fronts, t0, period);
            let want = -RHO * a * (L - x);
            assert!(
                (mean - want).abs() < 1e-12 * RHO * a * L,
                "mean stress at {x}: {mean} vs {want}"
            );
        }
        let mean = period_mean(|t| elastic_compression(&g, L, c, t), &fronts, t0, period);
        let want = RHO * a * L * L / (2.0 * E);
        assert!(
            (mean - want).abs() < 1e-11 * want,
            "mean compression {mean} vs {want}"
        );
    }
}

#[test]
fn maxwell_boundary_conditions() {
    for g in [
        paper_ramp(),
        kinked(),
        jumpy(),
        PiecewiseLinear::step(plateau()),
    ] {
        for i in 0..=300 {
            let t = i as f64 * 0.001;
            let a0 = maxwell_acceleration(&g, RHO, E, MU, L, 0.0, t);
            assert!((a0 - g.eval(t)).abs() < 1e-12 * 50.0, "a(0,{t})");
            assert_eq!(maxwell_stress(&g, RHO, E, MU, L, L, t), 0.0, "sigma(L,{t})");
            let v0 = maxwell_velocity(&g, RHO, E, MU, L, 0.0, t);
            assert!((v0 - g.integral(t)).abs() < 1e-12 * 50.0, "v(0,{t})");
        }
    }
}

#[test]
fn maxwell_with_zero_mu_is_the_elastic_rod() {
    let c = c();
    for g in [paper_ramp(), kinked(), jumpy()] {
        for i in 0..=150 {
            let t = i as f64 * 0.002;
            for &x in &[0.0, 0.25 * L, 0.5 * L, L] {
                let pairs = [
                    (
                        maxwell_acceleration(&g, RHO, E, 0.0, L, x, t),
                        elastic_acceleration(&g, L, c, x, t),
                        50.0,
                    ),
                    (
                        maxwell_velocity(&g, RHO, E, 0.0, L, x, t),
                        elastic_velocity(&g, L, c, x, t),
                        50.0,
                    ),
                    (
                        maxwell_stress(&g, RHO, E, 0.0, L, x, t),
                        elastic_stress(&g, RHO, L, c, x, t),
                        RHO * 50.0 * L,
                    ),
                ];
                for (m, e, scale) in pairs {
                    assert!((m - e).abs() <= 1e-13 * scale, "x={x} t={t}: {m} vs {e}");
                }
            }
        }
    }
}

#[test]
fn maxwell_tends_to_the_elastic_rod_linearly_in_mu() {
    let (c, a, g) = (c(), plateau(), paper_ramp());
    for t in smooth_times(&g, L, 0.3, 20, 1e-3) {
        let e = elastic_acceleration(&g, L, c, L, t);
        let d1 = maxwell_head_acceleration(&g, RHO, E, 1e-9, L, t) - e;
        let d2 = maxwell_head_acceleration(&g, RHO, E, 2e-9, L, t) - e;
        assert!(d1.abs() < 1e-3 * a, "t={t}: {d1}");
        // First order in mu: doubling mu doubles the difference (to O(mu^2)).
        assert!(
            (d2 - 2.0 * d1).abs() < 1e-3 * d1.abs() + 1e-10 * a,
            "t={t}: {d1} {d2}"
        );
        let es = elastic_stress(&g, RHO, L, c, 0.0, t);
        let s1 = maxwell_stress(&g, RHO, E, 1e-9, L, 0.0, t) - es;
        let s2 = maxwell_stress(&g, RHO, E, 2e-9, L, 0.0, t) - es;
        assert!(
            (s2 - 2.0 * s1).abs() < 1e-3 * s1.abs() + 1e-10 * RHO * a * L,
            "t={t}"
        );
    }
}

#[test]
fn maxwell_settles_to_the_static_state() {
    let a = plateau();
    for g in [paper_ramp(), PiecewiseLinear::step(a)] {
        for &t in &[5.0, 6.0] {
            let head = maxwell_head_acceleration(&g, RHO, E, MU, L, t);
            assert!((head - a).abs() < 1e-9 * a, "a(L,{t}) = {head}");
            let mid = maxwell_acceleration(&g, RHO, E, MU, L, 0.5 * L, t);
            assert!((mid - a).abs() < 1e-9 * a, "a(L/2,{t}) = {mid}");
            for &x in &[0.0, 0.1 * L, 0.5 * L, 0.9 * L] {
                let s = maxwell_stress(&g, RHO, E, MU, L, x, t);
                let want = -RHO * a * (L - x);
                assert!(
                    (s - want).abs() < 1e-9 * RHO * a * L,
                    "sigma({x},{t}) = {s} vs {want}"
                );
            }
        }
    }
}

#[test]
fn maxwell_reflection_sum_agrees_with_modal_series() {
    let modes = 100_000;
    let a = plateau();
    let (a_scale, s_scale) = (a, RHO * a * L);
    let mut worst = (0.0_f64, 0.0_f64);
    // Continuous inputs: accelerations (at the head and mid-spine) and stresses.
    for g in [paper_ramp(), kinked()] {
        for &x in &[0.0, 0.5 * L, L] {
            for t in smooth_times(&g, x, 0.3, 12, 2e-3) {
                if x > 0.0 {
                    let r = maxwell_acceleration(&g, RHO, E, MU, L, x, t);
                    let m = maxwell_acceleration_modal(&g, RHO, E, MU, L, x, t, modes);
                    worst.0 = worst.0.max((r - m).abs() / a_scale);
                    assert!((r - m).abs() < 1e-8 * a_scale, "a({x},{t}): {r} vs {m}");
                }
                if x < L {
                    let r = maxwell_stress(&g, RHO, E, MU, L, x, t);
                    let m = maxwell_stress_modal(&g, RHO, E, MU, L, x, t, modes);
                    worst.1 = worst.1.max((r - m).abs() / s_scale);
                    assert!((r - m).abs() < 1e-8 * s_scale, "sigma({x},{t}): {r} vs {m}");
                }
            }
        }
    }
    // Inputs with jumps: stresses (continuous) only; the modal acceleration converges too
    // slowly for a jump to be a sharp check.
    for g in [jumpy(), PiecewiseLinear::step(a)] {
        for &x in &[0.0, 0.5 * L] {
            for t in smooth_times(&g, x, 0.3, 12, 2e-3) {
                let r = maxwell_stress(&g, RHO, E, MU, L, x, t);
                let m = maxwell_stress_modal(&g, RHO, E, MU, L, x, t, modes);
                worst.1 = worst.1.max((r - m).abs() / s_scale);
                assert!((r - m).abs() < 1e-8 * s_scale, "sigma({x},{t}): {r} vs {m}");
            }
        }
    }
    // Overdamped low modes (alpha = 60 1/s > omega_0 = 52 1/s).
    let g = kinked();
    for t in smooth_times(&g, L, 0.3, 8, 2e-3) {
        let r = maxwell_head_acceleration(&g, RHO, E, 1e-4, L, t);
        let m = maxwell_acceleration_modal(&g, RHO, E, 1e-4, L, L, t, modes);
        assert!(
            (r - m).abs() < 1e-8 * a_scale,
            "overdamped a(L,{t}): {r} vs {m}"
        );
    }
    println!(
        "reflection vs modal ({modes} modes): worst {:.1e} of A, {:.1e} of rho A L",
        worst.0, worst.1
    );
}

#[test]
fn modal_series_reproduces_dalembert_for_the_elastic_rod() {
    let (c, g) = (c(), paper_ramp());
    for &x in &[0.5 * L, L] {
        for t in smooth_times(&g, x, 0.3, 10, 2e-3) {
            let m = maxwell_acceleration_modal(&g, RHO, E, 0.0, L, x, t, 100_000);
            let e = elastic_acceleration(&g, L, c, x, t);
            assert!((m - e).abs() < 1e-8 * plateau(), "a({x},{t}): {m} vs {e}");
            let m = maxwell_stress_modal(&g, RHO, E, 0.0, L, 0.0, t, 100_000);
            let e = elastic_stress(&g, RHO, L, c, 0.0, t);
            assert!(
                (m - e).abs() < 1e-8 * RHO * plateau() * L,
                "sigma(0,{t}): {m} vs {e}"
            );
        }
    }
}

#[test]
fn maxwell_quadrature_is_converged() {
    let a = plateau();
    for g in [paper_ramp(), jumpy()] {
        for &t in &[0.011, 0.05, 0.123, 0.3, 2.5] {
            for &x in &[0.0, 0.5 * L, L] {
                for (q, scale) in [
                    (Quantity::Acceleration, a),
                    (Quantity::Velocity, a * t),
                    (Quantity::Displacement, a * t * t),
                    (Quantity::Stress, RHO * a * L),
                ] {
                    let base = maxwell_field(q, &g, RHO, E, MU, L, x, t, 1.0);
                    let fine = maxwell_field(q, &g, RHO, E, MU, L, x, t, 4.0);
                    assert!(
                        (base - fine).abs() < 1e-13 * scale,
                        "{q:?} x={x} t={t}: {base} vs {fine}"
                    );
                }
            }
        }
    }
}

#[test]
#[allow(clippy::excessive_precision)]
fn bessel_functions_match_high_precision_values() {
    // Reference: the power series summed in 60-digit decimal arithmetic (Python `decimal`).
    let table = [
        (0.5, 6.450_352_704_491_501e-1, 3.128_416_063_697_434e-1),
        (1.0, 4.657_596_075_936_404e-1, 2.079_104_153_497_084_4e-1),
        (10.0, 1.278_333_371_634_286e-1, 1.212_626_813_844_555_3e-2),
        (24.9, 8.035_933_261_153_221e-2, 3.161_798_991_249_121_4e-3),
        (25.1, 8.003_519_725_429_624e-2, 3.124_474_708_301_530_6e-3),
        (30.0, 7.314_594_648_223_73e-2, 2.397_211_019_954_918_6e-3),
        (60.0, 5.161_154_917_360_984e-2, 8.529_938_364_838_119e-4),
        (100.0, 3.994_437_929_909_668e-2, 3.974_415_302_513_025e-4),
    ];
    for (z, i0e, i1ez) in table {
        let (a, b) = (bessel_i0e(z), bessel_i1e_over_z(z));
        assert!((a - i0e).abs() < 3e-15 * i0e, "I0e({z}) = {a} vs {i0e}");
        assert!(
            (b - i1ez).abs() < 3e-15 * i1ez,
            "I1e/z({z}) = {b} vs {i1ez}"
        );
    }
    assert_eq!(bessel_i0e(0.0), 1.0);
    assert_eq!(bessel_i1e_over_z(0.0), 0.5);
}
