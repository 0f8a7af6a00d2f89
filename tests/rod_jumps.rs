//! Input jumps (a step, a rectangular pulse) at second order: the Maxwell rod against the
//! telegraph-kernel solution (`common::exact`) and the standard linear solid against the
//! Laplace inversion (`common::laplace`), both written apart from the solver.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{grid_walk, paper, step_to, G};
use common::exact::{maxwell_head_acceleration, maxwell_stress, PiecewiseLinear};
use common::laplace::{self, Method, Sls};
use viscoelastic_spine::rod::{Material, Rod, RodParams};

const A: f64 = 10.0 * G;
const T_END: f64 = 0.3;
const H: f64 = 1e-3;
/// Communication points this close to a front's arrival at the head are not compared.
const MARGIN: f64 = 1e-3;

fn step() -> PiecewiseLinear {
    PiecewiseLinear::step(A)
}

fn pulse() -> PiecewiseLinear {
    PiecewiseLinear::new(vec![(0.0, 0.0), (0.0, A), (0.02, A), (0.02, 0.0)])
}

/// The paper's Maxwell modulus 3.6e4 lbf/ft2 in Pa.
const PAPER_E: f64 = 3.6e4 * 47.880_258_98;

#[derive(Clone, Copy, Debug)]
enum Case {
    MaxwellPaper,
    MaxwellFitted,
    Sls,
}

fn params(case: Case, cells: u32) -> RodParams {
    match case {
        Case::MaxwellPaper => RodParams {
            youngs_modulus: PAPER_E,
            ..paper(Material::Maxwell, cells)
        },
        Case::MaxwellFitted => paper(Material::Maxwell, cells),
        Case::Sls => paper(Material::StandardLinearSolid, cells),
    }
}

fn reference(p: &RodParams) -> Sls {
    Sls {
        rho: p.density,
        e: p.youngs_modulus,
        e_inf: match p.material {
            Material::StandardLinearSolid => p.equilibrium_modulus,
            _ => 0.0,
        },
        eta: p.viscosity,
        length: p.length,
        head_mass: p.head_mass,
        area: p.cross_section_area,
    }
}

/// The exact head acceleration and the station stresses at `t`.
fn exact(case: Case, p: &RodParams, g: &PiecewiseLinear, t: f64) -> (f64, [f64; 11]) {
    let mut s = [0.0; 11];
    let xs = |j: usize| p.length * j as f64 / 10.0;
    match case {
        Case::Sls => {
            let m = reference(p);
            let head = laplace::head_acceleration(&m, g, t, Method::Reflection);
            for (j, s) in s.iter_mut().enumerate() {
                *s = laplace::stress(&m, g, xs(j), t, Method::Reflection);
            }
            (head, s)
        }
        _ => {
            let (rho, e, mu, l) = (p.density, p.youngs_modulus, p.fluidity(), p.length);
            for (j, s) in s.iter_mut().enumerate() {
                *s = maxwell_stress(g, rho, e, mu, l, xs(j), t);
            }
            (maxwell_head_acceleration(g, rho, e, mu, l, t), s)
        }
    }
}

/// Largest errors of the head acceleration (of the jump) and of the station stresses (of
/// rho A L) at the communication points 1 ms apart that are at least 1 ms from a front's
/// arrival at the head (at the station, for a stress).
fn step_errors(case: Case, g: &PiecewiseLinear, cells: u32, fronts: bool) -> (f64, f64) {
    let p = params(case, cells);
    let m = reference(&p);
    let scale = p.density * A * p.length;
    let mut rod = Rod::new(p).unwrap();
    rod.set_jump_fronts(fronts);
    let (mut eh, mut es) = (0.0f64, 0.0f64);
    let away = |x: f64, t: f64| !laplace::near_front(&m, g, x, t, MARGIN);
    step_to(&mut rod, g, T_END, H, |rod| {
        let t = rod.time();
        let (head, stress) = exact(case, &p, g, t);
        if away(p.length, t) {
            eh = eh.max((rod.outputs().head_acceleration - head).abs() / A);
        }
        for (j, (s, x)) in rod.outputs().stress.iter().zip(stress).enumerate() {
            if away(p.length * j as f64 / 10.0, t) {
                es = es.max((s - x).abs() / scale);
            }
        }
    });
    (eh, es)
}

/// The exact stress at `x`, `t`.
fn exact_stress(case: Case, p: &RodParams, g: &PiecewiseLinear, x: f64, t: f64) -> f64 {
    match case {
        Case::Sls => laplace::stress(&reference(p), g, x, t, Method::Reflection),
        _ => maxwell_stress(g, p.density, p.youngs_modulus, p.fluidity(), p.length, x, t),
    }
}

/// Largest error of the nodal stresses (of rho A L) at the grid times common to N = 50 ... 400
/// (every `N / 50` steps), at the nodes of the stations 0, 2, 5, 8 and the node after each:
/// both of the grid's two interleaved sublattices (node `i` at step `k` depends only on nodes
/// `i +- 1` at step `k - 1`), whose errors differ by a constant factor; the 1 ms from a front's
/// arrival left out.
fn grid_stress_errors(case: Case, g: &PiecewiseLinear, cells: u32, fronts: bool) -> f64 {
    let p = params(case, cells);
    let m = reference(&p);
    let scale = p.density * A * p.length;
    let stride = u64::from(cells / 50);
    let steps = (T_END / p.internal_step_size()).floor() as u64;
    let n = cells as usize;
    let mut rod = Rod::new(p).unwrap();
    rod.set_jump_fronts(fronts);
    let mut es = 0.0f64;
    grid_walk(&mut rod, g, steps, |rod, k| {
        if k % stride != 0 {
            return;
        }
        let (t, s) = (rod.grid_time(), rod.stress_profile());
        for j in [0, 2, 5, 8] {
            for i in [j * n / 10, j * n / 10 + 1] {
                let x = p.length * i as f64 / n as f64;
                if !laplace::near_front(&m, g, x, t, MARGIN) {
                    es = es.max((s[i] - exact_stress(case, &p, g, x, t)).abs() / scale);
                }
            }
        }
    });
    es
}

const CASES: [Case; 3] = [Case::MaxwellPaper, Case::MaxwellFitted, Case::Sls];

fn inputs() -> [(&'static str, PiecewiseLinear); 2] {
    [("10 g step", step()), ("20 ms 10 g pulse", pulse())]
}

#[test]
fn a_step_and_a_pulse_at_100_cells_meet_the_targets() {
    for case in CASES {
        for (name, g) in inputs() {
            let (eh, es) = step_errors(case, &g, 100, true);
            println!(
                "{case:?}, {name}, N = 100: head {eh:.3e} of the jump, stress {es:.3e} of rho A L"
            );
            assert!(eh <= 2e-5, "{case:?} {name}: head {eh:e}");
            assert!(es <= 1e-4, "{case:?} {name}: stress {es:e}");
        }
    }
}

#[test]
fn a_step_and_a_pulse_converge_at_second_order() {
    let ns = [50u32, 100, 200, 400];
    for case in CASES {
        for (name, g) in inputs() {
            let head: Vec<f64> = ns
                .iter()
                .map(|&n| step_errors(case, &g, n, true).0)
                .collect();
            let stress: Vec<f64> = ns
                .iter()
                .map(|&n| grid_stress_errors(case, &g, n, true))
                .collect();
            let sci = |v: &[f64]| v.iter().map(|e| format!("{e:.2e}")).collect::<Vec<_>>();
            println!(
                "{case:?}, {name}, N = 50..400: head {:?}, stress {:?}",
                sci(&head),
                sci(&stress)
            );
            for k in 0..ns.len() - 1 {
                let (oh, os) = (
                    (head[k] / head[k + 1]).log2(),
                    (stress[k] / stress[k + 1]).log2(),
                );
                println!(
                    "  N {} -> {}: order head {oh:.2}, stress {os:.2}",
                    ns[k],
                    ns[k + 1]
                );
                assert!(
                    oh >= 1.9,
                    "{case:?} {name}: head order {oh} at N = {}",
                    ns[k]
                );
                assert!(
                    os >= 1.9,
                    "{case:?} {name}: stress order {os} at N = {}",
                    ns[k]
                );
            }
        }
    }
}

#[test]
fn without_the_fronts_a_jump_costs_an_order() {
    // The plain scheme (the switch off): the head acceleration after a jump halves with N.
    for case in CASES {
        let g = pulse();
        let (e1, e2) = (
            step_errors(case, &g, 100, false).0,
            step_errors(case, &g, 200, false).0,
        );
        let order = (e1 / e2).log2();
        println!("{case:?}, pulse, plain scheme: head {e1:.3e} at N = 100, order {order:.2}");
        assert!(e1 > 5e-5 && order < 1.2, "{case:?}: {e1:e}, order {order}");
    }
}
