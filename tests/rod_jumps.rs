//! Input jumps (a step, a rectangular pulse) at second order: the Maxwell rod against the
//! telegraph-kernel solution (`common::exact`) and the standard linear solid against the
//! Laplace inversion (`common::laplace`), both written apart from the solver.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{grid_walk, paper, step_to, G};
use common::exact::{maxwell_head_acceleration, maxwell_stress, PiecewiseLinear};
use common::laplace::{self, Method, Sls};
use viscoelastic_spine::rod::{Kernel, Material, Rod, RodParams};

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

/// The head acceleration's largest error (of the jump) at the communication points 1 ms apart
/// that are at least 1 ms from a front's arrival, against the Laplace inversion, for any law
/// and head.
fn head_errors(p: RodParams, g: &PiecewiseLinear, fronts: bool) -> f64 {
    let m = reference(&p);
    let mut rod = Rod::new(p).unwrap();
    rod.set_jump_fronts(fronts);
    let mut eh = 0.0f64;
    step_to(&mut rod, g, T_END, H, |rod| {
        let t = rod.time();
        if !laplace::near_front(&m, g, p.length, t, MARGIN) {
            let exact = laplace::head_acceleration(&m, g, t, Method::Reflection);
            eh = eh.max((rod.outputs().head_acceleration - exact).abs() / A);
        }
    });
    eh
}

#[test]
fn a_head_mass_takes_the_jumps_at_second_order() {
    // A 5 kg head: its acceleration is continuous, the stress under it jumps by twice the
    // arriving front's, and the head's trapezoidal rule is corrected like a particle path.
    // What remains is the second-order error of resolving the head's own response (time scale
    // M / (Z A), about 5 ms) with dt = 0.3 ms.
    let ns = [50u32, 100, 200, 400];
    for material in [Material::Maxwell, Material::StandardLinearSolid] {
        for (name, g) in inputs() {
            let p = |n: u32| RodParams {
                head_mass: 5.0,
                ..paper(material, n)
            };
            let errs: Vec<f64> = ns.iter().map(|&n| head_errors(p(n), &g, true)).collect();
            let plain = head_errors(p(100), &g, false);
            println!(
                "{material:?}, 5 kg head, {name}: head {:.2e} at N = 100 ({plain:.2e} plain), \
                 N = 50..400 {errs:?}",
                errs[1]
            );
            assert!(
                errs[1] <= 1.5e-3 && plain >= 20.0 * errs[1],
                "{material:?} {name}"
            );
            for k in 0..ns.len() - 1 {
                let order = (errs[k] / errs[k + 1]).log2();
                assert!(
                    order >= 1.9,
                    "{material:?} {name}: order {order} at N = {}",
                    ns[k]
                );
            }
        }
    }
}

/// A pulse with its ends off the grid, then a held input changed at every 1 ms point.
fn held_input(t: f64) -> f64 {
    let k = (t / H + 1e-9).floor();
    if t < 0.0203 {
        if t >= 0.0047 {
            A
        } else {
            0.0
        }
    } else {
        0.3 * A * (1.0 + (40.0 * k * H).sin())
    }
}

/// Runs `held_input` to 0.2 s in steps of `h` (a divisor of 1 ms, or the pulse's ends), and
/// records the grid lattices at every whole millisecond.
fn run_held(p: RodParams, kernel: Kernel, h: f64) -> Vec<(Vec<f64>, Vec<f64>, f64)> {
    let mut rod = Rod::new(p).unwrap();
    rod.set_kernel(kernel);
    let mut out = Vec::new();
    let ends = [0.0047, 0.0203];
    let mut k = 0u64;
    while rod.time() < 0.2 {
        let t = rod.time();
        rod.set_input(held_input(t), 0.0).unwrap();
        // The next multiple of h, or a pulse's end before it.
        let mut next = ((t / h + 1e-6).floor() + 1.0) * h;
        if let Some(&e) = ends.iter().find(|&&e| e > t + 1e-12 && e < next - 1e-12) {
            next = e;
        }
        rod.advance(next - t).unwrap();
        if (rod.time() / H - (rod.time() / H).round()).abs() < 1e-9 {
            k += 1;
            out.push((
                rod.acceleration_profile(),
                rod.stress_profile(),
                rod.outputs().head_acceleration,
            ));
        }
    }
    assert!(k >= 199, "{k} whole milliseconds");
    out
}

#[test]
fn jumps_give_the_same_bits_for_any_kernel_and_any_steps() {
    for material in [Material::Maxwell, Material::StandardLinearSolid] {
        for head_mass in [0.0, 5.0] {
            let p = RodParams {
                head_mass,
                ..paper(material, 100)
            };
            let reference = run_held(p, Kernel::Portable, H);
            assert_eq!(reference, run_held(p, Kernel::Avx2, H), "{material:?} AVX2");
            assert_eq!(
                reference,
                run_held(p, Kernel::Avx2, 0.25 * H),
                "{material:?} 0.25 ms"
            );
        }
    }
}

#[test]
fn a_saved_state_carries_the_fronts() {
    let g = pulse();
    for material in [Material::Maxwell, Material::StandardLinearSolid] {
        let p = paper(material, 100);
        let mut rod = Rod::new(p).unwrap();
        step_to(&mut rod, &g, 0.0253, H, |_| {});
        let mut bytes = Vec::new();
        rod.encode_state(&mut bytes);
        let mut restored = Rod::new(p).unwrap();
        restored.decode_state(&bytes).unwrap();
        // A rod without the fronts would continue with the plain scheme's error.
        let mut bare = Rod::new(p).unwrap();
        bare.set_jump_fronts(false);
        step_to(&mut bare, &g, 0.0253, H, |_| {});
        let (mut differs, t_end) = (false, 0.15);
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        step_to(&mut rod, &g, t_end, H, |r| a.push(*r.outputs()));
        step_to(&mut restored, &g, t_end, H, |r| b.push(*r.outputs()));
        step_to(&mut bare, &g, t_end, H, |r| c.push(*r.outputs()));
        assert_eq!(a, b, "{material:?}: the restored rod continues bit for bit");
        for (x, y) in a.iter().zip(&c) {
            differs |= (x.head_acceleration - y.head_acceleration).abs() > 1e-5 * A;
        }
        assert!(differs, "{material:?}: the fronts make a difference");
    }
}

/// The held value of the staircase at communication point `k` (that of `benches/jumps.rs`): a
/// 4.5 g plateau reached in 50 ms with a slow oscillation on top.
fn stair(k: usize) -> f64 {
    let t = k as f64 * H;
    4.5 * G * (t / 0.05).min(1.0) * (1.0 + 0.2 * (6.0 * t).sin())
}

#[test]
fn a_staircase_is_as_accurate_as_the_plain_scheme() {
    // Jumps at every 1 ms point: the fronts take the first few, the rest is the plain scheme's
    // (first order in dt for this input; the held input itself differs from the smooth one it
    // samples by far more).
    let t_end = 0.15;
    let count = (t_end / H).round() as usize;
    let mut pts = vec![(0.0, 0.0)];
    for k in 0..count {
        pts.push((k as f64 * H, stair(k)));
        pts.push(((k + 1) as f64 * H, stair(k)));
    }
    let g = PiecewiseLinear::new(pts);
    let p0 = paper(Material::Maxwell, 100);
    // Compared halfway between the points: every point is next to a front's arrival (the
    // travel time L / c is close to a whole number of milliseconds).
    let exact: Vec<f64> = (0..count)
        .map(|k| {
            let t = (k as f64 + 0.5) * H;
            maxwell_head_acceleration(
                &g,
                p0.density,
                p0.youngs_modulus,
                p0.fluidity(),
                p0.length,
                t,
            )
        })
        .collect();
    let mut figures = Vec::new();
    for cells in [100u32, 200] {
        for fronts in [false, true] {
            let mut rod = Rod::new(paper(Material::Maxwell, cells)).unwrap();
            rod.set_jump_fronts(fronts);
            let mut err = 0.0f64;
            for (k, x) in exact.iter().enumerate() {
                rod.set_input(stair(k), 0.0).unwrap();
                rod.advance(0.5 * H).unwrap();
                err = err.max((rod.head_acceleration() - x).abs() / (4.5 * G));
                rod.advance(0.5 * H).unwrap();
            }
            figures.push(err);
        }
    }
    println!(
        "staircase, Maxwell, head error of the plateau: N = 100 plain {:.2e}, fronts {:.2e}; \
         N = 200 plain {:.2e}, fronts {:.2e}",
        figures[0], figures[1], figures[2], figures[3]
    );
    // Which of the first samples count as jumps moves the sum of the small errors a little.
    assert!(figures[1] <= 1.05 * figures[0] && figures[3] <= 1.05 * figures[2]);
}

#[test]
fn a_train_of_pulses_keeps_second_order() {
    // Three 20 ms pulses 20 ms apart: six jumps of the same size, all tracked.
    let mut pts = vec![(0.0, 0.0)];
    for k in 0..3 {
        let t0 = 0.04 * f64::from(k);
        pts.extend([(t0, A), (t0 + 0.02, A), (t0 + 0.02, 0.0)]);
        if k < 2 {
            pts.push((t0 + 0.04, 0.0));
        }
    }
    let g = PiecewiseLinear::new(pts);
    for case in CASES {
        let errs: Vec<f64> = [100u32, 200]
            .iter()
            .map(|&n| step_errors(case, &g, n, true).0)
            .collect();
        let order = (errs[0] / errs[1]).log2();
        println!(
            "{case:?}, three pulses: head {:.2e} at N = 100, order {order:.2}",
            errs[0]
        );
        assert!(errs[0] <= 2e-5 && order >= 1.9, "{case:?}: {errs:?}");
    }
}

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn a_step_off_the_grid_with_random_steps_is_second_order() {
    // A 10 g step at 12.34 ms, communication steps of 0.1 to 10 internal steps at random: the
    // jump falls inside a step's interval and every output between grid times.
    let g = PiecewiseLinear::new(vec![(0.01234, 0.0), (0.01234, A)]);
    for case in [Case::MaxwellFitted, Case::Sls] {
        let errs: Vec<f64> = [100u32, 200, 400]
            .iter()
            .map(|&n| {
                let p = params(case, n);
                let m = reference(&p);
                let dt = p.internal_step_size();
                let mut rod = Rod::new(p).unwrap();
                let mut rng = Rng(0x5EED_1968);
                let mut eh = 0.0f64;
                while rod.time() < 0.2 {
                    let h = (0.1 + 9.9 * rng.next()) * dt;
                    let t1 = rod.time() + h;
                    step_to(&mut rod, &g, t1, h, |rod| {
                        let t = rod.time();
                        if !laplace::near_front(&m, &g, p.length, t, MARGIN) {
                            let (head, _) = exact(case, &p, &g, t);
                            eh = eh.max((rod.outputs().head_acceleration - head).abs() / A);
                        }
                    });
                }
                eh
            })
            .collect();
        // The second-order error's constant depends on where the jump falls in its internal
        // step, which differs from grid to grid: the order from one N to the next scatters
        // about 2, so it is taken over the whole range.
        let order = 0.5 * (errs[0] / errs[2]).log2();
        let sci: Vec<String> = errs.iter().map(|e| format!("{e:.2e}")).collect();
        println!("{case:?}, step at 12.34 ms, random steps, N = 100, 200, 400: head {sci:?}, order {order:.2}");
        assert!(errs[0] <= 2e-5 && order >= 1.8, "{case:?}: {errs:?}");
    }
}

#[test]
fn a_jump_at_the_same_fraction_of_a_step_converges_at_second_order() {
    // The off-grid step's order scatters because its fraction of a step differs between grids;
    // at the same fraction on every grid (the step at (k + f) dt near 12.34 ms) it is clean.
    for f in [0.37, 0.8] {
        for case in [Case::MaxwellFitted, Case::Sls] {
            let e: Vec<f64> = [50u32, 100, 200, 400]
                .iter()
                .map(|&n| {
                    let dt = params(case, n).internal_step_size();
                    let tj = ((0.01234 / dt).floor() + f) * dt;
                    let g = PiecewiseLinear::new(vec![(tj, 0.0), (tj, A)]);
                    step_errors(case, &g, n, true).0
                })
                .collect();
            let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
            println!(
                "{case:?}, step at fraction {f}: head {:.2e} at N = 100, orders {orders:.2?}",
                e[1]
            );
            assert!(
                e[1] <= 2e-5 && orders.iter().all(|&o| o >= 1.9),
                "{case:?} {f}: {e:?}"
            );
        }
    }
}
