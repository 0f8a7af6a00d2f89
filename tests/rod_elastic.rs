//! The elastic rod (`mu = 0`) against d'Alembert's reflection sums: the method of
//! characteristics is exact on the grid, for any piecewise-linear input, whether its corners
//! fall on grid times or between them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{grid_walk, nodes, paper, G};
use common::exact::{elastic_acceleration, elastic_stress, PiecewiseLinear};
use viscoelastic_spine::rod::{Material, Rod};

/// Max errors over all nodes and grid times up to `t_end`, scaled by `A` (accelerations) and
/// `rho A L` (stresses). Acceleration is compared away from wave fronts of input jumps only,
/// where the exact solution is discontinuous and the grid value takes the left limit.
fn elastic_errors(g: &PiecewiseLinear, cells: u32, t_end: f64, plateau: f64) -> (f64, f64) {
    let p = paper(Material::Elastic, cells);
    let (l, c, rho) = (p.length, p.wave_speed(), p.density);
    let xs = nodes(&p);
    let steps = (t_end / p.internal_step_size()).round() as u64;
    let jumps: Vec<f64> = g
        .pts
        .windows(2)
        .filter(|w| w[0].0 == w[1].0 && w[0].1 != w[1].1)
        .map(|w| w[0].0)
        .chain((g.pts[0].1 != 0.0).then_some(g.pts[0].0))
        .collect();
    let on_front = |x: f64, t: f64| {
        jumps.iter().any(|&tj| {
            (0..200).any(|n| {
                let n = n as f64;
                let d1 = tj + (2.0 * n * l + x) / c;
                let d2 = tj + (2.0 * (n + 1.0) * l - x) / c;
                (t - d1).abs() < 1e-9 || (t - d2).abs() < 1e-9
            })
        })
    };
    let mut rod = Rod::new(p).unwrap();
    let (mut ea, mut es) = (0.0f64, 0.0f64);
    grid_walk(&mut rod, g, steps, |rod, _| {
        let t = rod.grid_time();
        for (i, &x) in xs.iter().enumerate() {
            if !on_front(x, t) {
                let a = elastic_acceleration(g, l, c, x, t);
                ea = ea.max((rod.acceleration_profile()[i] - a).abs());
            }
            let s = elastic_stress(g, rho, l, c, x, t);
            es = es.max((rod.stress_profile()[i] - s).abs());
        }
        if !on_front(l, t) {
            let a = elastic_acceleration(g, l, c, l, t);
            ea = ea.max((rod.outputs().head_acceleration - a).abs());
        }
    });
    (ea / plateau, es / (rho * plateau * l))
}

#[test]
fn step_input_is_exact_on_the_grid() {
    let a = 10.0 * G;
    let (ea, es) = elastic_errors(&PiecewiseLinear::step(a), 40, 0.4, a);
    assert!(ea <= 1e-12, "acceleration error {ea:e} of A");
    assert!(es <= 1e-12, "stress error {es:e} of rho A L");
}

#[test]
fn step_between_grid_times_is_exact_on_the_grid() {
    let a = 3.0 * G;
    let p = paper(Material::Elastic, 30);
    let t0 = 0.37 * p.internal_step_size();
    let g = PiecewiseLinear::new(vec![(t0, 0.0), (t0, a)]);
    let (ea, es) = elastic_errors(&g, 30, 0.3, a);
    assert!(ea <= 1e-12, "acceleration error {ea:e} of A");
    assert!(es <= 1e-12, "stress error {es:e} of rho A L");
}

#[test]
fn paper_ramp_is_exact_on_the_grid() {
    let a = 4.5 * G;
    let (ea, es) = elastic_errors(&PiecewiseLinear::ramp(a, 0.05), 100, 0.3, a);
    assert!(ea <= 1e-12, "acceleration error {ea:e} of A");
    assert!(es <= 1e-12, "stress error {es:e} of rho A L");
}

#[test]
fn piecewise_linear_with_corners_between_grid_times_is_exact_on_the_grid() {
    // Corners at awkward fractions of dt, a jump, a negative excursion and a held tail.
    let a = 6.0 * G;
    let g = PiecewiseLinear::new(vec![
        (0.0013, 0.0),
        (0.0101, 0.8 * a),
        (0.0177, a),
        (0.0177, 0.6 * a),
        (0.0403, -0.3 * a),
        (0.0611, 0.2 * a),
    ]);
    let (ea, es) = elastic_errors(&g, 23, 0.25, a);
    assert!(ea <= 1e-12, "acceleration error {ea:e} of A");
    assert!(es <= 1e-12, "stress error {es:e} of rho A L");
}

#[test]
fn head_acceleration_doubles_the_step_at_the_first_arrival() {
    // Physics, not just agreement: the free end doubles an incident step, so the head sees 2A
    // after L/c and -- after the reflection from the prescribed base -- 0 after 3L/c.
    let a = 5.0 * G;
    let p = paper(Material::Elastic, 50);
    let tau = p.wave_travel_time();
    let g = PiecewiseLinear::step(a);
    let mut rod = Rod::new(p).unwrap();
    let mut seen = Vec::new();
    grid_walk(&mut rod, &g, 200, |rod, _| {
        seen.push((rod.grid_time(), rod.outputs().head_acceleration))
    });
    for &(t, h) in &seen {
        let expect = if t < tau * (1.0 - 1e-9) {
            Some(0.0)
        } else if t > tau * (1.0 + 1e-9) && t < 3.0 * tau * (1.0 - 1e-9) {
            Some(2.0 * a)
        } else if t > 3.0 * tau * (1.0 + 1e-9) {
            Some(0.0)
        } else {
            None
        };
        if let Some(e) = expect {
            assert!(
                (h - e).abs() <= 1e-12 * a,
                "t = {t}: head {h}, expected {e}"
            );
        }
    }
    assert!((rod.peaks().head_acceleration - 2.0 * a).abs() <= 1e-12 * a);
}
