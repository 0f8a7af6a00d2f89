//! The standard linear solid with the rate-dependent (Cross law) dashpot in its Maxwell arm
//! (`E_inf = 0.4e6 Pa`): off it changes nothing, with a huge half rate it is the linear
//! material, its self-convergence, an independent reference (a method of lines written apart
//! from the solver, with its own law evaluation through the standard library's powers), the
//! discrete energy balance, the static state under gravity, saved states and the kernels' bits.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{grid_walk, paper, G};
use common::exact::PiecewiseLinear;
use viscoelastic_spine::rod::{Material, Rod, RodParams};

const PLATEAU: f64 = 10.0 * G;
const RISE: f64 = 0.02;
const E_INF: f64 = 0.4e6;

fn linear(cells: u32) -> RodParams {
    RodParams {
        equilibrium_modulus: E_INF,
        ..paper(Material::StandardLinearSolid, cells)
    }
}

fn cross(cells: u32, half_rate: f64, exponent: f64) -> RodParams {
    RodParams {
        rate_dependent_viscosity: true,
        half_viscosity_strain_rate: half_rate,
        viscosity_rate_exponent: exponent,
        ..linear(cells)
    }
}

/// Head acceleration and the stresses at the hip and at mid-length at every `stride`-th grid
/// time up to `t_end`.
fn run(p: RodParams, t_end: f64, stride: u64) -> Vec<(f64, f64, f64)> {
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    let steps = (t_end / p.internal_step_size()).floor() as u64;
    let mut rod = Rod::new(p).unwrap();
    let mid = p.cells as usize / 2;
    let mut out = Vec::new();
    grid_walk(&mut rod, &g, steps, |rod, k| {
        if k % stride == 0 {
            let s = rod.stress_profile();
            out.push((rod.outputs().head_acceleration, s[0], s[mid]));
        }
    });
    out
}

/// The largest differences of head acceleration (of the plateau) and stresses (of rho A L).
fn differences(a: &[(f64, f64, f64)], b: &[(f64, f64, f64)]) -> (f64, f64) {
    let p = linear(1);
    let (sa, ss) = (PLATEAU, p.density * PLATEAU * p.length);
    let mut e = (0.0f64, 0.0f64);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        e.0 = e.0.max((x.0 - y.0).abs() / sa);
        e.1 = e.1.max((x.1 - y.1).abs().max((x.2 - y.2).abs()) / ss);
    }
    e
}

#[test]
fn off_the_law_parameters_change_nothing() {
    let other = RodParams {
        half_viscosity_strain_rate: 3.0,
        viscosity_rate_exponent: 0.8,
        ..linear(50)
    };
    let (a, b) = (run(linear(50), 0.1, 1), run(other, 0.1, 1));
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.0.to_bits(), y.0.to_bits());
        assert_eq!(x.1.to_bits(), y.1.to_bits());
        assert_eq!(x.2.to_bits(), y.2.to_bits());
    }
}

#[test]
fn a_huge_half_rate_gives_the_linear_material() {
    // At r_h = 1e12 /s the viscosity differs from eta0 by about (|r| / r_h)^n: for the rates
    // of this ramp (up to about 10 /s) 1e-10 at n = 0.8 and 1e-11 at 0.9, within the target of
    // 1e-8; at n = 0.5 the law itself differs by 3e-6 (`the_square_root_law_differs_by_its_own_
    // share`).
    for exponent in [0.8, 0.9] {
        let (a, b) = (
            run(linear(100), 0.3, 1),
            run(cross(100, 1e12, exponent), 0.3, 1),
        );
        let (eh, es) = differences(&a, &b);
        println!("n {exponent}: head {eh:.2e} of the plateau, stresses {es:.2e} of rho A L");
        assert!(eh < 1e-8 && es < 1e-8, "n {exponent}: {eh:e} {es:e}");
        assert!(eh > 0.0, "the laws must differ somewhere");
    }
}

#[test]
fn the_square_root_law_differs_by_its_own_share() {
    // n = 0.5, r_h = 1e12 /s: the viscosity falls by sqrt(|r| / r_h), up to 3e-6 at 10 /s, so
    // the response moves by a fraction of that (not below 1e-8: the law is not linear enough).
    let (a, b) = (run(linear(100), 0.3, 1), run(cross(100, 1e12, 0.5), 0.3, 1));
    let (eh, es) = differences(&a, &b);
    println!("n 0.5: head {eh:.2e} of the plateau, stresses {es:.2e} of rho A L");
    assert!(eh < 3e-6 && es < 3e-6 && eh > 1e-8, "{eh:e} {es:e}");
}

#[test]
fn the_rate_dependence_shows() {
    let (a, b) = (run(linear(100), 0.3, 1), run(cross(100, 1.0, 0.8), 0.3, 1));
    let (eh, es) = differences(&a, &b);
    println!("against the linear material: head {eh:.2e}, stresses {es:.2e}");
    assert!(eh > 1e-2 && es > 1e-2, "{eh:e} {es:e}");
}

#[test]
fn self_convergence_is_of_second_order() {
    let t_end = 0.3;
    let fine = run(cross(1600, 1.0, 0.8), t_end, 64);
    let errs: Vec<(u32, (f64, f64))> = [25u32, 50, 100, 200, 400]
        .iter()
        .map(|&n| {
            let s = run(cross(n, 1.0, 0.8), t_end, u64::from(n / 25));
            (n, differences(&s, &fine[..s.len()]))
        })
        .collect();
    println!("self-convergence against N = 1600 (head of A, stresses of rho A L): {errs:?}");
    for w in errs.windows(2) {
        let (a, b) = (w[0].1, w[1].1);
        let (oh, os) = ((a.0 / b.0).log2(), (a.1 / b.1).log2());
        println!("N {} -> {}: orders {oh:.2}, {os:.2}", w[0].0, w[1].0);
        assert!(oh >= 1.9 && os >= 1.9, "orders {oh:.2}, {os:.2} from {w:?}");
    }
}

/// The independent reference: `v_t = s_x / rho`, `s = E_inf eps + sigma(r)`, `eps_t = v_x`,
/// `r_t = (E - E_inf) (v_x - r) / sigma'(r)` (the arm's law differentiated in time), by the
/// method of lines on a staggered grid of `m` cells (velocities at the nodes, strains and rates
/// at the cell centres; the base node's velocity is the input's integral, the head node has
/// half a cell and `s(L) = 0`) and classical fourth-order Runge-Kutta in time.
mod mol {
    use super::RISE;

    pub struct Rod {
        pub rho: f64,
        pub e: f64,
        pub e_inf: f64,
        pub length: f64,
        pub eta0: f64,
        pub half_rate: f64,
        pub n: f64,
        pub plateau: f64,
    }

    /// The state: node velocities `v[1..=m]`, cell strains and cell rates.
    #[derive(Clone)]
    struct State {
        v: Vec<f64>,
        eps: Vec<f64>,
        r: Vec<f64>,
    }

    impl State {
        fn zero(m: usize) -> State {
            State {
                v: vec![0.0; m],
                eps: vec![0.0; m],
                r: vec![0.0; m],
            }
        }

        fn plus(&self, h: f64, k: &State) -> State {
            let f = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x + h * y).collect();
            State {
                v: f(&self.v, &k.v),
                eps: f(&self.eps, &k.eps),
                r: f(&self.r, &k.r),
            }
        }
    }

    impl Rod {
        /// `(sigma(r), sigma'(r))`.
        fn law(&self, r: f64) -> (f64, f64) {
            let p = (r.abs() / self.half_rate).powf(self.n);
            let s = self.eta0 * r / (1.0 + p);
            let ds = self.eta0 * (1.0 + (1.0 - self.n) * p) / ((1.0 + p) * (1.0 + p));
            (s, ds)
        }

        fn base_velocity(&self, t: f64) -> f64 {
            if t <= 0.0 {
                0.0
            } else if t < RISE {
                0.5 * self.plateau / RISE * t * t
            } else {
                0.5 * self.plateau * RISE + self.plateau * (t - RISE)
            }
        }

        fn stress(&self, x: &State, j: usize) -> f64 {
            self.e_inf * x.eps[j] + self.law(x.r[j]).0
        }

        fn rhs(&self, t: f64, x: &State) -> State {
            let m = x.r.len();
            let h = self.length / m as f64;
            let v0 = self.base_velocity(t);
            let node = |i: usize| if i == 0 { v0 } else { x.v[i - 1] };
            let mut d = State::zero(m);
            let s: Vec<f64> = (0..m).map(|j| self.stress(x, j)).collect();
            for j in 0..m {
                let vx = (node(j + 1) - node(j)) / h;
                d.eps[j] = vx;
                d.r[j] = (self.e - self.e_inf) * (vx - x.r[j]) / self.law(x.r[j]).1;
            }
            for i in 1..m {
                d.v[i - 1] = (s[i] - s[i - 1]) / (self.rho * h);
            }
            d.v[m - 1] = -2.0 * s[m - 1] / (self.rho * h);
            d
        }

        /// Head acceleration, hip stress and mid-length stress (`m` even) at every `dt_out` up
        /// to `t_end`, with `sub` Runge-Kutta steps per `dt_out`.
        pub fn run(&self, m: usize, dt_out: f64, sub: usize, t_end: f64) -> Vec<(f64, f64, f64)> {
            let mut x = State::zero(m);
            let dt = dt_out / sub as f64;
            let outs = (t_end / dt_out).floor() as usize;
            let mut res = Vec::with_capacity(outs);
            let mut step = 0usize;
            for _ in 0..outs {
                for _ in 0..sub {
                    let t = step as f64 * dt;
                    let k1 = self.rhs(t, &x);
                    let k2 = self.rhs(t + 0.5 * dt, &x.plus(0.5 * dt, &k1));
                    let k3 = self.rhs(t + 0.5 * dt, &x.plus(0.5 * dt, &k2));
                    let k4 = self.rhs(t + dt, &x.plus(dt, &k3));
                    x = x
                        .plus(dt / 6.0, &k1)
                        .plus(dt / 3.0, &k2)
                        .plus(dt / 3.0, &k3)
                        .plus(dt / 6.0, &k4);
                    step += 1;
                }
                let t = step as f64 * dt;
                let d = self.rhs(t, &x);
                let s = |j: usize| self.stress(&x, j);
                let hip = 1.5 * s(0) - 0.5 * s(1);
                let mid = 0.5 * (s(m / 2 - 1) + s(m / 2));
                res.push((d.v[m - 1], hip, mid));
            }
            res
        }
    }
}

fn richardson(a: &[(f64, f64, f64)], b: &[(f64, f64, f64)]) -> Vec<(f64, f64, f64)> {
    let x = |a: f64, b: f64| (4.0 * b - a) / 3.0;
    a.iter()
        .zip(b)
        .map(|(c, f)| (x(c.0, f.0), x(c.1, f.1), x(c.2, f.2)))
        .collect()
}

#[test]
fn at_n_100_the_solver_is_within_1e_4_of_an_independent_reference() {
    let t_end = 0.2;
    let p = cross(100, 1.0, 0.8);
    let solver = run(p, t_end, 1);
    let rod = mol::Rod {
        rho: p.density,
        e: p.youngs_modulus,
        e_inf: p.equilibrium_modulus,
        length: p.length,
        eta0: p.viscosity,
        half_rate: p.half_viscosity_strain_rate,
        n: p.viscosity_rate_exponent,
        plateau: PLATEAU,
    };
    let dt = p.internal_step_size();
    // 800 and 1600 cells, Runge-Kutta steps of half the cells' travel time, and their
    // Richardson extrapolation (the method of lines is second order in space).
    let coarse = rod.run(800, dt, 16, t_end);
    let fine = rod.run(1600, dt, 32, t_end);
    let reference = richardson(&coarse, &fine);
    let (rh_mol, rs) = differences(&coarse, &fine);
    let (eh_mol, es) = differences(&solver[..reference.len()], &reference);
    // The method of lines' head acceleration rings after the input's corners (as for the
    // Maxwell rod, `tests/rod_cross.rs`): for it the reference is also the Richardson
    // extrapolation of the solver's N = 400 and 800.
    let rich = richardson(
        &run(cross(400, 1.0, 0.8), t_end, 4),
        &run(cross(800, 1.0, 0.8), t_end, 8),
    );
    let len = rich.len().min(solver.len());
    let (eh, es_r) = differences(&solver[..len], &rich[..len]);
    let m = len.min(reference.len());
    let (agree_h, agree) = differences(&rich[..m], &reference[..m]);
    println!(
        "method of lines: 800 vs 1600 cells differ by {rs:.2e} (stresses), {rh_mol:.2e} (head); \
         N = 100 against it: stresses {es:.2e}, head {eh_mol:.2e}; against Richardson (400, \
         800): head {eh:.2e}, stresses {es_r:.2e}; the references agree to {agree:.2e} \
         (stresses), {agree_h:.2e} (head)"
    );
    assert!(rs < 3e-5 && agree < 3e-5, "references {rs:e} {agree:e}");
    assert!(
        eh < 1e-4 && es < 1e-4 && es_r < 1e-4,
        "{eh:e} {es:e} {es_r:e}"
    );
}

#[test]
fn the_discrete_energy_balance_holds() {
    // R = v - s/Z, Q = v + s/Z, E = rho dx / 4 (sum_{i<N} R_i^2 + sum_{i>0} Q_i^2). The
    // trapezoidal relations R'_i = R_{i-1} + (1 - theta)(dx/2)(r_{i-1} + r'_i) and Q'_i =
    // Q_{i+1} - (1 - theta)(dx/2)(r_{i+1} + r'_i) give the change of E per step: the work at
    // the base, -dt v0 s0, plus the arm's exchange below.
    let p = RodParams {
        viscosity: 2e4,
        ..cross(40, 1.0, 0.8)
    };
    let theta = p.equilibrium_modulus / p.youngs_modulus;
    let n = p.cells as usize;
    let z = p.density * p.wave_speed();
    let dx = (1.0 - theta) * p.length / n as f64;
    let dt = p.internal_step_size();
    let g = PiecewiseLinear::new(vec![(0.0, 0.0), (0.013, 40.0), (0.05, -10.0), (0.08, 25.0)]);
    let mut rod = Rod::new(p).unwrap();
    let velocity = |rod: &Rod| -> Vec<f64> {
        let v0 = rod.base_velocity();
        rod.relative_velocity_profile()
            .iter()
            .map(|w| v0 + w)
            .collect()
    };
    let invariants = |v: &[f64], s: &[f64]| -> (Vec<f64>, Vec<f64>) {
        (
            v.iter().zip(s).map(|(v, s)| v - s / z).collect(),
            v.iter().zip(s).map(|(v, s)| v + s / z).collect(),
        )
    };
    let h = p.length / n as f64;
    let energy = |r: &[f64], q: &[f64]| {
        0.25 * p.density
            * h
            * (r[..n].iter().map(|x| x * x).sum::<f64>()
                + q[1..].iter().map(|x| x * x).sum::<f64>())
    };
    let mut prev = (
        velocity(&rod),
        rod.stress_profile(),
        rod.dashpot_rate_profile(),
    );
    let mut worst = 0.0f64;
    grid_walk(&mut rod, &g, 600, |rod, _| {
        let (v, s, r) = (
            velocity(rod),
            rod.stress_profile(),
            rod.dashpot_rate_profile(),
        );
        let (r1, q1) = invariants(&v, &s);
        let (r0, q0) = invariants(&prev.0, &prev.1);
        let (a0, a1) = (&prev.2, &r);
        let mut exchange = 0.0;
        for i in 1..=n {
            exchange += 0.5 * dx * (a0[i - 1] + a1[i]) * (r1[i] + r0[i - 1]);
        }
        for i in 0..n {
            exchange -= 0.5 * dx * (a0[i + 1] + a1[i]) * (q1[i] + q0[i + 1]);
        }
        let exchange = 0.25 * p.density * h * exchange;
        let de = energy(&r1, &q1) - energy(&r0, &q0);
        let work = -dt * v[0] * s[0];
        let scale = energy(&r1, &q1).abs() + work.abs() + 1e-30;
        worst = worst.max((de - work - exchange).abs() / scale);
        prev = (v, s, r);
    });
    println!("energy residual {worst:.2e} relative");
    assert!(worst <= 1e-12, "relative energy residual {worst:e}");
}

#[test]
fn the_static_state_under_gravity_stays() {
    let p = RodParams {
        gravity_preload: true,
        ..cross(50, 1.0, 0.8)
    };
    let mut rod = Rod::new(p).unwrap();
    let before = rod.stress_profile();
    for _ in 0..500 {
        rod.set_input(0.0, 0.0).unwrap();
        rod.advance(1e-4).unwrap();
    }
    let after = rod.stress_profile();
    let scale = p.density * G * p.length;
    let worst = before
        .iter()
        .zip(&after)
        .map(|(a, b)| (a - b).abs() / scale)
        .fold(0.0, f64::max);
    println!(
        "static state moved by {worst:.2e} of rho g L; head {}",
        rod.outputs().head_acceleration
    );
    assert!(
        worst < 1e-12 && rod.outputs().head_acceleration.abs() < 1e-9,
        "{worst:e}"
    );
}

#[test]
fn a_saved_state_continues_bit_for_bit() {
    let p = cross(60, 1.0, 0.8);
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    let mut rod = Rod::new(p).unwrap();
    grid_walk(&mut rod, &g, 70, |_, _| {});
    let mut bytes = Vec::new();
    rod.encode_state(&mut bytes);
    let go_on = |rod: &mut Rod| -> Vec<u64> {
        let mut out = Vec::new();
        for k in 0..50 {
            rod.set_input(PLATEAU, 0.0).unwrap();
            rod.advance(1.3e-4 * f64::from(k % 3 + 1)).unwrap();
            out.push(rod.outputs().head_acceleration.to_bits());
            out.extend(rod.stress_profile().iter().map(|s| s.to_bits()));
        }
        out.push(rod.max_strain().to_bits());
        out
    };
    let first = go_on(&mut rod);
    let mut other = Rod::new(p).unwrap();
    other.decode_state(&bytes).unwrap();
    assert_eq!(go_on(&mut other), first);
    // Neither the linear material's state nor the Maxwell rod's is this rod's.
    let mut lin = Rod::new(linear(60)).unwrap();
    assert!(lin.decode_state(&bytes).is_err());
    let maxwell = RodParams {
        material: Material::Maxwell,
        ..p
    };
    assert!(Rod::new(maxwell).unwrap().decode_state(&bytes).is_err());
}

#[test]
fn between_grid_times_the_outputs_continue_to_the_next_grid_value() {
    // The provisional next grid values (head acceleration and stresses) are the kernel's.
    let p = cross(40, 1.0, 0.8);
    let dt = p.internal_step_size();
    let mut rod = Rod::new(p).unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..300 {
        let g = PLATEAU * (f64::from(k) * dt / RISE).min(1.0);
        rod.set_input(
            g,
            PLATEAU / RISE * f64::from(u8::from(f64::from(k) * dt < RISE)),
        )
        .unwrap();
        rod.advance(0.999_999 * dt).unwrap();
        let (a, s) = (rod.outputs().head_acceleration, rod.outputs().stress[3]);
        rod.advance(1e-6 * dt).unwrap();
        let (b, t) = (rod.outputs().head_acceleration, rod.outputs().stress[3]);
        worst = (worst.0.max((a - b).abs()), worst.1.max((s - t).abs()));
    }
    println!(
        "jumps at grid times: head {:.2e} m/s2, stress {:.2e} Pa",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-3 && worst.1 < 1e-2, "{worst:?}");
}

#[test]
fn portable_and_avx2_kernels_give_the_same_bits() {
    use viscoelastic_spine::rod::Kernel;
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    for exponent in [0.5, 0.8] {
        for cells in [1u32, 2, 7, 8, 9, 16, 17, 100] {
            let p = cross(cells, 1.0, exponent);
            let steps = (0.08 / p.internal_step_size()) as u64;
            let trace = |kernel: Kernel| -> Vec<u64> {
                let mut rod = Rod::new(p).unwrap();
                rod.set_kernel(kernel);
                let mut out = Vec::new();
                grid_walk(&mut rod, &g, steps, |rod, _| {
                    out.push(rod.outputs().head_acceleration.to_bits());
                    out.extend(rod.stress_profile().iter().map(|s| s.to_bits()));
                    out.extend(rod.dashpot_rate_profile().iter().map(|s| s.to_bits()));
                });
                out.push(rod.max_strain().to_bits());
                out
            };
            let portable = trace(Kernel::Portable);
            assert_eq!(trace(Kernel::Avx2), portable, "n {exponent}, N {cells}");
        }
    }
}
