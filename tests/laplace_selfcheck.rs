//! Self-checks of the SLS / head-mass references in `tests/common/laplace.rs`: the transfer
//! functions against their differential equations and boundary conditions (in the Laplace
//! domain), the two inversion methods against each other, the limits `E_inf = 0` (Maxwell
//! series of `exact.rs`), `E_inf = E` (d'Alembert sums) and `M -> 0`, the static states, the
//! field equations in the time domain, and the exact asymptote of the Maxwell hip strain.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, dead_code)]

mod common;
use common::exact::*;
use common::laplace::*;
use std::time::Instant;

const G0: f64 = 9.80665;
/// Times closer than this to a front arrival are skipped (s).
const MARGIN: f64 = 5e-4;

fn ramp() -> PiecewiseLinear {
    PiecewiseLinear::ramp(4.5 * G0, 0.05)
}
fn step() -> PiecewiseLinear {
    PiecewiseLinear::step(10.0 * G0)
}
/// Rectangular 10 g pulse of 20 ms.
fn pulse() -> PiecewiseLinear {
    let a = 10.0 * G0;
    PiecewiseLinear::new(vec![(0.0, 0.0), (0.0, a), (0.02, a), (0.02, 0.0)])
}
fn inputs() -> Vec<(&'static str, PiecewiseLinear)> {
    vec![("ramp", ramp()), ("step", step()), ("pulse", pulse())]
}

fn peak(g: &PiecewiseLinear) -> f64 {
    g.pts.iter().map(|p| p.1.abs()).fold(0.0, f64::max)
}

/// Scales of the fields: the static values under the input's peak (the SLS relaxed strain for
/// strains and the compression; Maxwell and elastic rods use `E`).
struct Scales {
    acc: f64,
    stress: f64,
    strain: f64,
    comp: f64,
}

fn scales(m: &Sls, g: &PiecewiseLinear) -> Scales {
    let a = peak(g);
    let stress = m.rho * a * m.length + m.head_mass * a / m.area;
    let modulus = if m.e_inf > 0.0 { m.e_inf } else { m.e };
    Scales {
        acc: a,
        stress,
        strain: stress / modulus,
        comp: stress / modulus * m.length,
    }
}

/// `count` sample times in (0, t_max] at least `MARGIN` from the fronts at `x`.
fn times(m: &Sls, g: &PiecewiseLinear, x: f64, t_max: f64, count: usize) -> Vec<f64> {
    (1..=count)
        .map(|i| t_max * i as f64 / count as f64 - 1.3e-4)
        .filter(|&t| !near_front(m, g, x, t, MARGIN))
        .collect()
}

/// The probes compared: label, field, position, scale.
fn probes(m: &Sls, sc: &Scales) -> Vec<(&'static str, Field, f64, f64)> {
    let l = m.length;
    vec![
        ("a(L)", Field::Acceleration, l, sc.acc),
        ("a(L/2)", Field::Acceleration, 0.5 * l, sc.acc),
        ("sigma(0)", Field::Stress, 0.0, sc.stress),
        ("sigma(0.3L)", Field::Stress, 0.3 * l, sc.stress),
        ("sigma(L)", Field::Stress, l, sc.stress),
        ("eps(0)", Field::Strain, 0.0, sc.strain),
        ("eps(0.7L)", Field::Strain, 0.7 * l, sc.strain),
        ("u(0)-u(L)", Field::Compression, l, sc.comp),
    ]
}

/// Worst difference between the reflection expansion and the Fourier series over the probes,
/// relative to each probe's scale.
fn worst_method_difference(m: &Sls, g: &PiecewiseLinear, t_max: f64, count: usize) -> f64 {
    let sc = scales(m, g);
    let mut worst: f64 = 0.0;
    for (label, field, x, scale) in probes(m, &sc) {
        let fourier = FourierInversion::new(m, g, field, x, t_max);
        let mut probe_worst: f64 = 0.0;
        for t in times(m, g, x, t_max, count) {
            let r = evaluate(m, g, field, x, t, Method::Reflection);
            let f = fourier.eval(t);
            probe_worst = probe_worst.max((r - f).abs() / scale);
        }
        println!("    {label:12} {probe_worst:.1e}");
        worst = worst.max(probe_worst);
    }
    worst
}

#[test]
fn the_two_methods_agree_for_the_sls_rod() {
    for mass in [0.0, 5.0] {
        let m = Sls::paper().with_head_mass(mass);
        assert!(reflection_poles_are_real(&m));
        for (name, g) in inputs() {
            println!("M = {mass} kg, {name}:");
            let worst = worst_method_difference(&m, &g, 0.3, 120);
            assert!(worst < 1e-9, "M = {mass}, {name}: {worst:e}");
        }
    }
}

#[test]
fn the_two_methods_agree_for_the_maxwell_rod_with_a_head_mass() {
    let m = Sls::paper_maxwell().with_head_mass(5.0);
    assert!(reflection_poles_are_real(&m));
    let worst = worst_method_difference(&m, &pulse(), 0.3, 60);
    assert!(worst < 1e-9, "{worst:e}");
}

#[test]
fn transfer_functions_solve_the_boundary_value_problem() {
    // In the Laplace domain: U'' = gamma^2 U, eps = U', sigma = E* eps, a = s^2 U, U(0) = 1/s^2
    // (unit g^), the head condition, and the reflection expansion equals the closed form.
    let samples = [
        C64::new(30.0, 40.0),
        C64::new(3.0, -250.0),
        C64::new(150.0, 20.0),
        C64::new(0.7, 5.0),
    ];
    for m in [
        Sls::paper(),
        Sls::paper().with_head_mass(5.0),
        Sls::paper_maxwell().with_head_mass(5.0),
        Sls::paper().with_e_inf(1.197e6).with_head_mass(5.0),
    ] {
        let l = m.length;
        for &s in &samples {
            let u = |x: f64| transfer(&m, Field::Displacement, x, s);
            let gamma = m.gamma(s);
            assert!(
                (gamma * gamma * m.modulus(s) - s * s * m.rho).abs() < 1e-9 * (s * s * m.rho).abs()
            );
            assert!((u(0.0) - (s * s).inv()).abs() < 1e-13 * u(0.0).abs());
            for &x in &[0.1, 0.38, 0.7] {
                let dx = 1e-4;
                let d2 = (u(x + dx) - u(x).scale(2.0) + u(x - dx)).scale(1.0 / (dx * dx));
                let d1 = (u(x + dx) - u(x - dx)).scale(0.5 / dx);
                let rel = |a: C64, b: C64| (a - b).abs() / b.abs();
                assert!(rel(d2, gamma * gamma * u(x)) < 1e-5, "U''");
                let eps = transfer(&m, Field::Strain, x, s);
                assert!(rel(d1, eps) < 1e-6, "eps = U'");
                let sig = transfer(&m, Field::Stress, x, s);
                assert!(rel(m.modulus(s) * eps, sig) < 1e-12, "sigma = E* eps");
                let acc = transfer(&m, Field::Acceleration, x, s);
                assert!(rel(s * s * u(x), acc) < 1e-12, "a = s^2 U");
            }
            let head = transfer(&m, Field::Acceleration, l, s).scale(m.head_mass);
            let force = -transfer(&m, Field::Stress, l, s).scale(m.area);
            assert!(
                (head - force).abs() <= 1e-12 * transfer(&m, Field::Stress, 0.0, s).abs() * m.area
            );
        }
    }
}

#[test]
fn boundary_conditions_hold_in_the_time_domain() {
    let g = pulse();
    for mass in [0.0, 5.0] {
        let m = Sls::paper().with_head_mass(mass);
        let sc = scales(&m, &g);
        let l = m.length;
        let fa = FourierInversion::new(&m, &g, Field::Acceleration, 0.0, 0.3);
        let fh = FourierInversion::new(&m, &g, Field::Acceleration, l, 0.3);
        let fs = FourierInversion::new(&m, &g, Field::Stress, l, 0.3);
        for t in times(&m, &g, 0.0, 0.3, 40) {
            for a in [acceleration(&m, &g, 0.0, t, Method::Reflection), fa.eval(t)] {
                assert!((a - g.eval(t)).abs() < 1e-10 * sc.acc, "a(0) = g at {t}");
            }
        }
        for t in times(&m, &g, l, 0.3, 40) {
            let pairs = [
                (
                    head_acceleration(&m, &g, t, Method::Reflection),
                    stress(&m, &g, l, t, Method::Reflection),
                ),
                (fh.eval(t), fs.eval(t)),
            ];
            for (a, sig) in pairs {
                let force = m.head_mass * a + m.area * sig;
                assert!(
                    force.abs() < 1e-10 * sc.stress * m.area,
                    "M a = -A sigma at {t}"
                );
            }
        }
    }
}

#[test]
fn field_equations_hold_in_the_time_domain() {
    // sigma_x = rho a and sigma_t + b sigma = E eps_t + E_inf b eps, by central differences.
    let g = ramp();
    for mass in [0.0, 5.0] {
        let m = Sls::paper().with_head_mass(mass);
        let sc = scales(&m, &g);
        let b = m.relax_rate();
        let f = |field, x, t| evaluate(&m, &g, field, x, t, Method::Reflection);
        for &x in &[0.15, 0.4, 0.6] {
            for t in times(&m, &g, x, 0.3, 12) {
                let h = 1e-5;
                if near_front(&m, &g, x, t, 2e-3) {
                    continue;
                }
                let sx = (f(Field::Stress, x + h, t) - f(Field::Stress, x - h, t)) / (2.0 * h);
                let a = f(Field::Acceleration, x, t);
                assert!(
                    (sx - m.rho * a).abs() < 1e-6 * m.rho * sc.acc,
                    "momentum at {x}, {t}"
                );
                let st = (f(Field::Stress, x, t + h) - f(Field::Stress, x, t - h)) / (2.0 * h);
                let et = (f(Field::Strain, x, t + h) - f(Field::Strain, x, t - h)) / (2.0 * h);
                let lhs = st + b * f(Field::Stress, x, t);
                let rhs = m.e * et + m.e_inf * b * f(Field::Strain, x, t);
                assert!((lhs - rhs).abs() < 1e-6 * b * sc.stress, "law at {x}, {t}");
            }
        }
    }
}

/// The exact solution of a limit case, for the input `g` at time `t`.
type Exact<'a> = &'a dyn Fn(&PiecewiseLinear, f64) -> f64;

/// The worst relative difference (head acceleration, stress at x = 0.25 m, compression) of
/// both inversions, the reflection expansion and the Fourier series, from the exact solutions
/// of a limit case, over every input and 60 times to 0.3 s.
fn worst_against(m: &Sls, acc: Exact, stress_at_quarter: Exact, comp: Exact) -> [f64; 3] {
    let l = m.length;
    let mut worst = [0.0_f64; 3];
    for (_, g) in inputs() {
        let sc = scales(m, &g);
        let fa = FourierInversion::new(m, &g, Field::Acceleration, l, 0.3);
        let fs = FourierInversion::new(m, &g, Field::Stress, 0.25, 0.3);
        let fu = FourierInversion::new(m, &g, Field::Compression, l, 0.3);
        for t in times(m, &g, l, 0.3, 60) {
            let ex = acc(&g, t);
            for v in [head_acceleration(m, &g, t, Method::Reflection), fa.eval(t)] {
                worst[0] = worst[0].max((v - ex).abs() / sc.acc);
            }
            let ex = comp(&g, t);
            for v in [compression(m, &g, t, Method::Reflection), fu.eval(t)] {
                worst[2] = worst[2].max((v - ex).abs() / sc.comp);
            }
        }
        for t in times(m, &g, 0.25, 0.3, 60) {
            let ex = stress_at_quarter(&g, t);
            for v in [stress(m, &g, 0.25, t, Method::Reflection), fs.eval(t)] {
                worst[1] = worst[1].max((v - ex).abs() / sc.stress);
            }
        }
    }
    worst
}

#[test]
fn maxwell_limit_is_the_telegraph_series_of_exact_rs() {
    let m = Sls::paper_maxwell();
    let (rho, e, mu, l) = (m.rho, m.e, 1.0 / m.eta, m.length);
    let worst = worst_against(
        &m,
        &|g, t| maxwell_head_acceleration(g, rho, e, mu, l, t),
        &|g, t| maxwell_stress(g, rho, e, mu, l, 0.25, t),
        &|g, t| maxwell_compression(g, rho, e, mu, l, t),
    );
    println!(
        "Maxwell limit, worst relative (a, sigma, compression): {:.1e} {:.1e} {:.1e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&w| w < 1e-9), "{worst:?}");
}

#[test]
fn elastic_limit_is_the_dalembert_sum() {
    let m = Sls::paper().with_e_inf(Sls::paper().e);
    let (rho, l, c) = (m.rho, m.length, m.wave_speed());
    let worst = worst_against(
        &m,
        &|g, t| elastic_acceleration(g, l, c, l, t),
        &|g, t| elastic_stress(g, rho, l, c, 0.25, t),
        &|g, t| elastic_compression(g, l, c, t),
    );
    println!(
        "elastic limit, worst relative (a, sigma, compression): {:.1e} {:.1e} {:.1e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&w| w < 1e-9), "{worst:?}");
}

#[test]
fn a_vanishing_head_mass_is_the_free_end() {
    // The head mass acts on the time scale h/c: a microgram changes the response by about
    // h/L ~ 1e-11, well below the tolerance; 5 kg changes it by order 1.
    let g = ramp();
    let free = Sls::paper();
    let sc = scales(&free, &g);
    let l = free.length;
    for (mass, expect_close) in [(1e-9, true), (5.0, false)] {
        let m = free.with_head_mass(mass);
        let mut worst: f64 = 0.0;
        for t in times(&m, &g, l, 0.3, 40) {
            let a = head_acceleration(&m, &g, t, Method::Reflection);
            let a0 = head_acceleration(&free, &g, t, Method::Reflection);
            let s = stress(&m, &g, 0.2, t, Method::Reflection);
            let s0 = stress(&free, &g, 0.2, t, Method::Reflection);
            worst = worst
                .max((a - a0).abs() / sc.acc)
                .max((s - s0).abs() / sc.stress);
        }
        println!("M = {mass} kg: worst difference from the free end {worst:.1e}");
        assert_eq!(worst < 1e-9, expect_close, "{worst:e}");
    }
}

#[test]
fn sls_settles_to_the_static_state() {
    // Held acceleration A: sigma(x) = -rho A (L - x) - M A / A_area, eps = sigma / E_inf,
    // compression = rho A L^2 / (2 E_inf) + M A L / (A_area E_inf), a = A. The slowest decays
    // are the creep time eta E / (E_inf (E - E_inf)) = 0.375 s and, with a head mass, the real
    // pole of R near -E_inf/eta (2.7 1/s), so at 12 s the rest is below 2e-14.
    let g = ramp();
    let a = peak(&g);
    let t = 12.0;
    let statics = |m: &Sls, x: f64| -m.rho * a * (m.length - x) - m.head_mass * a / m.area;
    // Free head: every field by the reflection expansion, the compression by the Fourier series
    // (the reflection method computes it as U(0) - u(L) and loses the digits of
    // U(0) / compression, 5e4 at 12 s).
    let m = Sls::paper();
    let sc = scales(&m, &g);
    let (l, ei) = (m.length, m.e_inf);
    assert!((head_acceleration(&m, &g, t, Method::Reflection) - a).abs() < 1e-10 * a);
    for &x in &[0.0, 0.3, l] {
        let s = stress(&m, &g, x, t, Method::Reflection);
        assert!(
            (s - statics(&m, x)).abs() < 1e-9 * sc.stress,
            "sigma({x}) {s}"
        );
        let e = strain(&m, &g, x, t, Method::Reflection);
        assert!(
            (e - statics(&m, x) / ei).abs() < 1e-9 * sc.strain,
            "eps({x}) {e}"
        );
    }
    let want = m.rho * a * l * l / (2.0 * ei);
    let comp = compression(&m, &g, t, Method::Fourier);
    assert!((comp - want).abs() < 1e-9 * sc.comp, "{comp} vs {want}");
    let comp = compression(&m, &g, t, Method::Reflection);
    assert!((comp - want).abs() < 1e-7 * sc.comp, "{comp} vs {want}");

    // Head mass: neither method is certified at 12 s (the reflection expansion would need
    // about 200 head reflections, see `reflection_checked`; the Fourier series would have to
    // resolve the all-pass structure of those reflections, about 2 k c / h). The final-value
    // theorem (s F(s) as s -> 0 for g^ = A/s) checks every static formula in the Laplace
    // domain instead.
    let m = Sls::paper().with_head_mass(5.0);
    let sc = scales(&m, &g);
    let s0 = C64::real(1e-7);
    let fv = |field, x| transfer(&m, field, x, s0).re * a;
    for &x in &[0.0, 0.3, l] {
        assert!((fv(Field::Stress, x) - statics(&m, x)).abs() < 1e-6 * sc.stress);
        assert!((fv(Field::Strain, x) - statics(&m, x) / ei).abs() < 1e-6 * sc.strain);
        assert!((fv(Field::Acceleration, x) - a).abs() < 1e-6 * a);
    }
    let want = m.rho * a * l * l / (2.0 * ei) + m.head_mass * a * l / (m.area * ei);
    // (1 - 1/D)/s^2 cancels as s -> 0: Richardson from s = 1e-3 and 2e-3 instead.
    let comp = |s: f64| transfer(&m, Field::Compression, 0.0, C64::real(s)).re * a;
    let extrapolated = 2.0 * comp(1e-3) - comp(2e-3);
    assert!(
        (extrapolated - want).abs() < 1e-5 * sc.comp,
        "{extrapolated} vs {want}"
    );
}

#[test]
fn maxwell_hip_strain_grows_along_its_exact_asymptote() {
    let m = Sls::paper_maxwell();
    let (a, rise) = (4.0 * G0, 0.05);
    let g = PiecewiseLinear::ramp(a, rise);
    let sc = scales(&m, &g).strain;
    let fourier = FourierInversion::new(&m, &g, Field::Strain, 0.0, 3.0);
    let rate = m.front_decay_rate();
    let mut previous = f64::INFINITY;
    for &t in &[1.0, 1.5, 2.0, 2.5, 2.999] {
        let want = maxwell_hip_strain_asymptote(&m, a, rise, t);
        let r = strain(&m, &g, 0.0, t, Method::Reflection);
        let f = fourier.eval(t);
        let (dr, df) = ((r - want).abs() / sc, (f - want).abs() / sc);
        println!("t = {t}: reflection - asymptote {dr:.1e}, Fourier - asymptote {df:.1e}, methods {:.1e}", (r - f).abs() / sc);
        assert!((r - f).abs() < 1e-9 * sc, "methods at {t}");
        // The transient is below a few times exp(-rate t) of the scale, and it decays.
        assert!(dr < 5.0 * (-rate * t).exp(), "transient at {t}: {dr:e}");
        assert!(dr < previous);
        previous = dr;
    }
    assert!(previous < 1e-7, "{previous:e}");
}

#[test]
fn the_inversions_are_converged() {
    // Talbot nodes 32 -> 48, Fourier terms 5000 -> 10000 with a T 13 -> 15.
    let g = pulse();
    for mass in [0.0, 5.0] {
        let m = Sls::paper().with_head_mass(mass);
        let sc = scales(&m, &g);
        let l = m.length;
        let nodes = talbot_nodes_for_test(48);
        let fine = FourierParams {
            terms: 10000,
            damping: 15.0,
            ..FourierParams::default()
        };
        let coarse = FourierInversion::new(&m, &g, Field::Acceleration, l, 0.3);
        let dense = FourierInversion::with_params(&m, &g, Field::Acceleration, l, 0.3, fine);
        let raw = FourierInversion::with_params(
            &m,
            &g,
            Field::Acceleration,
            l,
            0.3,
            FourierParams {
                subtract_fronts: false,
                ..FourierParams::default()
            },
        );
        let (mut talbot, mut fourier, mut unsubtracted) = (0.0_f64, 0.0_f64, 0.0_f64);
        for t in times(&m, &g, l, 0.3, 50) {
            let r24 = head_acceleration(&m, &g, t, Method::Reflection);
            let r36 = reflection_with(&m, &g, Field::Acceleration, l, t, &nodes);
            talbot = talbot.max((r24 - r36).abs() / sc.acc);
            fourier = fourier.max((coarse.eval(t) - dense.eval(t)).abs() / sc.acc);
            unsubtracted = unsubtracted.max((raw.eval(t) - r24).abs() / sc.acc);
        }
        println!(
            "M = {mass}: Talbot 32 vs 48 {talbot:.1e}, Fourier 5000 vs 10000 {fourier:.1e}, \
             Fourier without front subtraction {unsubtracted:.1e}"
        );
        assert!(talbot < 1e-11, "{talbot:e}");
        assert!(fourier < 1e-10, "{fourier:e}");
        // The subtraction is what makes the series accurate.
        assert!(unsubtracted > 100.0 * fourier.max(1e-13));
    }
}

fn talbot_nodes_for_test(n: usize) -> Vec<(C64, C64)> {
    talbot_nodes(n)
}

#[test]
fn fronts_are_where_the_step_response_jumps() {
    let m = Sls::paper().with_head_mass(5.0);
    let g = step();
    let l = m.length;
    let fronts = front_times(&m, &g, l, 0.3);
    let c = m.wave_speed();
    assert_eq!(fronts.len(), 5, "{fronts:?}");
    for (i, &tf) in fronts.iter().enumerate() {
        assert!((tf - (2 * i + 1) as f64 * l / c).abs() < 1e-15);
        assert!(near_front(&m, &g, l, tf + 1e-4, 2e-4));
        assert!(!near_front(&m, &g, l, tf + 3e-3, 2e-3));
    }
    // With a head mass the head acceleration is continuous at the first arrival (the mass
    // filters the jump) but its slope jumps; free, it jumps by 2 exp(-rate L/c) A.
    let eps = 1e-7;
    let t0 = l / c;
    let a = |m: &Sls, t| head_acceleration(m, &g, t, Method::Reflection);
    assert!(a(&m, t0 + eps).abs() < 1e-3 * peak(&g));
    let free = Sls::paper();
    let jump = a(&free, t0 + eps) - a(&free, t0 - eps);
    let want = 2.0 * (-free.front_decay_rate() * t0).exp() * peak(&g);
    assert!((jump - want).abs() < 1e-5 * want, "{jump} vs {want}");
}

#[test]
fn evaluation_is_cheap_enough() {
    // Head acceleration at 1000 grid times up to 0.3 s, 11 stresses at 300 times.
    let m = Sls::paper().with_head_mass(5.0);
    let g = ramp();
    let start = Instant::now();
    let mut sink = 0.0;
    for i in 1..=1000 {
        sink += head_acceleration(&m, &g, 3e-4 * i as f64, Method::Reflection);
    }
    let head = start.elapsed().as_secs_f64() / 1000.0;
    let start = Instant::now();
    for i in 1..=300 {
        for k in 0..=10 {
            sink += stress(
                &m,
                &g,
                0.1 * k as f64 * m.length,
                1e-3 * i as f64,
                Method::Reflection,
            );
        }
    }
    let field = start.elapsed().as_secs_f64() / 3300.0;
    println!(
        "per evaluation: head acceleration {:.0} us, stress {:.0} us",
        head * 1e6,
        field * 1e6
    );
    let start = Instant::now();
    let fourier = FourierInversion::new(&m, &g, Field::Stress, 0.0, 0.3);
    let build = start.elapsed().as_secs_f64();
    let start = Instant::now();
    for i in 1..=100 {
        sink += fourier.eval(3e-3 * i as f64);
    }
    let eval = start.elapsed().as_secs_f64() / 100.0;
    println!(
        "Fourier inversion: {:.0} ms to build, {:.0} us per time",
        build * 1e3,
        eval * 1e6
    );
    assert!(sink.is_finite());
    // Generous (debug profile, shared machine).
    assert!(head < 0.02 && field < 0.02);
}

#[test]
fn late_head_mass_reflections_are_accepted_to_two_seconds() {
    // The node check of `evaluate` passes where the expansion is accurate (checked against the
    // Fourier series at 2 s) ...
    let m = Sls::paper().with_head_mass(5.0);
    let g = ramp();
    let t = 2.0;
    let r = head_acceleration(&m, &g, t, Method::Reflection);
    let f = FourierInversion::new(&m, &g, Field::Acceleration, m.length, t).eval(t);
    assert!((r - f).abs() < 1e-10 * peak(&g), "{r} vs {f}");
}

#[test]
#[should_panic(expected = "use Method::Fourier")]
fn late_head_mass_reflections_are_refused() {
    // ... and refuses where 96 nodes cannot resolve R^k any more.
    let m = Sls::paper().with_head_mass(5.0);
    head_acceleration(&m, &ramp(), 5.0, Method::Reflection);
}
