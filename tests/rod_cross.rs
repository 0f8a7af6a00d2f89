//! The Maxwell rod with the rate-dependent (Cross law) dashpot: off it changes nothing, with a
//! huge half rate it is the linear rod, its self-convergence, and an independent reference (a
//! method of lines on a staggered grid with classical Runge-Kutta, written apart from the
//! solver: its own law evaluation through the standard library's powers).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{grid_walk, paper, step_to, G};
use common::exact::PiecewiseLinear;
use viscoelastic_spine::rod::{Material, Rod, RodParams};

const PLATEAU: f64 = 10.0 * G;
const RISE: f64 = 0.02;

fn cross(cells: u32, half_rate: f64, exponent: f64) -> RodParams {
    RodParams {
        rate_dependent_viscosity: true,
        half_viscosity_strain_rate: half_rate,
        viscosity_rate_exponent: exponent,
        ..paper(Material::Maxwell, cells)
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

fn scale() -> (f64, f64) {
    let p = paper(Material::Maxwell, 1);
    (PLATEAU, p.density * PLATEAU * p.length)
}

/// The largest differences of head acceleration (of the plateau) and stresses (of rho A L).
fn differences(a: &[(f64, f64, f64)], b: &[(f64, f64, f64)]) -> (f64, f64) {
    let (sa, ss) = scale();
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
    let base = paper(Material::Maxwell, 50);
    let other = RodParams {
        half_viscosity_strain_rate: 3.0,
        viscosity_rate_exponent: 0.8,
        ..base
    };
    let (a, b) = (run(base, 0.1, 1), run(other, 0.1, 1));
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.0.to_bits(), y.0.to_bits());
        assert_eq!(x.1.to_bits(), y.1.to_bits());
        assert_eq!(x.2.to_bits(), y.2.to_bits());
    }
}

#[test]
fn a_huge_half_rate_gives_the_linear_rod() {
    // At r_h = 1e12 /s the viscosity differs from eta0 by (|r| / r_h)^n: about 1e-10 for the
    // rates of this ramp (up to 10 /s) at n = 0.8.
    for exponent in [0.8, 0.9] {
        let (a, b) = (
            run(paper(Material::Maxwell, 100), 0.3, 1),
            run(cross(100, 1e12, exponent), 0.3, 1),
        );
        let (eh, es) = differences(&a, &b);
        println!("n {exponent}: head {eh:.2e} of the plateau, stresses {es:.2e} of rho A L");
        assert!(eh < 1e-8 && es < 1e-8, "n {exponent}: {eh:e} {es:e}");
        assert!(eh > 0.0, "the laws must differ somewhere");
    }
}

#[test]
fn the_rate_dependence_shows() {
    // r_h = 1 /s: the viscosity falls well below eta0, so the response differs from the
    // linear rod's by much more than the discretization error.
    let (a, b) = (
        run(paper(Material::Maxwell, 100), 0.3, 1),
        run(cross(100, 1.0, 0.8), 0.3, 1),
    );
    let (eh, es) = differences(&a, &b);
    println!("against the linear rod: head {eh:.2e}, stresses {es:.2e}");
    assert!(eh > 1e-2 && es > 1e-2, "{eh:e} {es:e}");
}

#[test]
fn self_convergence_is_of_second_order() {
    let t_end = 0.3;
    // The grid times common to every N that is a multiple of 25.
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

/// The independent reference: the rod `v_t = s_x / rho`, `s = sigma(r)`, `r_t = E (v_x - r) /
/// sigma'(r)` (the law differentiated in time: `s_t = E (v_x - r)`), by the method of lines on
/// a staggered grid of `m` cells (velocities at the nodes, rates and stresses at the cell
/// centres; the base node's velocity is the input's integral, the head node has half a cell
/// and `s(L) = 0`) and classical fourth-order Runge-Kutta in time.
mod mol {
    use super::RISE;

    pub struct Law {
        pub eta0: f64,
        pub half_rate: f64,
        pub n: f64,
    }

    impl Law {
        /// `(sigma(r), sigma'(r))`.
        fn eval(&self, r: f64) -> (f64, f64) {
            let p = (r.abs() / self.half_rate).powf(self.n);
            let s = self.eta0 * r / (1.0 + p);
            let ds = self.eta0 * (1.0 + (1.0 - self.n) * p) / ((1.0 + p) * (1.0 + p));
            (s, ds)
        }
    }

    pub struct Rod {
        pub rho: f64,
        pub e: f64,
        pub length: f64,
        pub law: Law,
        pub plateau: f64,
    }

    impl Rod {
        fn input(&self, t: f64) -> (f64, f64) {
            // (acceleration, velocity) of the base: the ramp to the plateau over RISE.
            if t <= 0.0 {
                (0.0, 0.0)
            } else if t < RISE {
                let k = self.plateau / RISE;
                (k * t, 0.5 * k * t * t)
            } else {
                (
                    self.plateau,
                    0.5 * self.plateau * RISE + self.plateau * (t - RISE),
                )
            }
        }

        /// The time derivatives of the state `(v[1..=m], r[0..m])` at `t`.
        fn rhs(&self, t: f64, v: &[f64], r: &[f64], dv: &mut [f64], dr: &mut [f64]) {
            let m = r.len();
            let h = self.length / m as f64;
            let v0 = self.input(t).1;
            let node = |i: usize| if i == 0 { v0 } else { v[i - 1] };
            let mut s = vec![0.0; m];
            for j in 0..m {
                let (sj, ds) = self.law.eval(r[j]);
                s[j] = sj;
                let vx = (node(j + 1) - node(j)) / h;
                dr[j] = self.e * (vx - r[j]) / ds;
            }
            for i in 1..m {
                dv[i - 1] = (s[i] - s[i - 1]) / (self.rho * h);
            }
            dv[m - 1] = -2.0 * s[m - 1] / (self.rho * h);
        }

        /// Head acceleration, hip stress and mid-length stress (`m` even) at every `dt_out` up
        /// to `t_end`, with `sub` Runge-Kutta steps per `dt_out`.
        pub fn run(&self, m: usize, dt_out: f64, sub: usize, t_end: f64) -> Vec<(f64, f64, f64)> {
            let (mut v, mut r) = (vec![0.0; m], vec![0.0; m]);
            let dt = dt_out / sub as f64;
            let outs = (t_end / dt_out).floor() as usize;
            let mut res = Vec::with_capacity(outs);
            let (mut kv, mut kr) = (vec![vec![0.0; m]; 4], vec![vec![0.0; m]; 4]);
            let (mut tv, mut tr) = (vec![0.0; m], vec![0.0; m]);
            let mut step = 0usize;
            for _ in 0..outs {
                for _ in 0..sub {
                    let t = step as f64 * dt;
                    for stage in 0..4 {
                        let (c, w) = match stage {
                            0 => (0.0, 0.0),
                            1 | 2 => (0.5, 0.5),
                            _ => (1.0, 1.0),
                        };
                        for j in 0..m {
                            let (pv, pr) = if stage == 0 {
                                (0.0, 0.0)
                            } else {
                                (kv[stage - 1][j], kr[stage - 1][j])
                            };
                            tv[j] = v[j] + w * dt * pv;
                            tr[j] = r[j] + w * dt * pr;
                        }
                        let (a, b) = (&mut kv[stage], &mut kr[stage]);
                        self.rhs(t + c * dt, &tv, &tr, a, b);
                    }
                    for j in 0..m {
                        v[j] += dt / 6.0 * (kv[0][j] + 2.0 * kv[1][j] + 2.0 * kv[2][j] + kv[3][j]);
                        r[j] += dt / 6.0 * (kr[0][j] + 2.0 * kr[1][j] + 2.0 * kr[2][j] + kr[3][j]);
                    }
                    step += 1;
                }
                let t = step as f64 * dt;
                let (mut dv, mut dr) = (vec![0.0; m], vec![0.0; m]);
                self.rhs(t, &v, &r, &mut dv, &mut dr);
                let s = |j: usize| self.law.eval(r[j]).0;
                let hip = 1.5 * s(0) - 0.5 * s(1);
                let mid = 0.5 * (s(m / 2 - 1) + s(m / 2));
                res.push((dv[m - 1], hip, mid));
            }
            res
        }
    }
}

#[test]
fn at_n_100_the_solver_is_within_1e_4_of_an_independent_reference() {
    let t_end = 0.2;
    let p = cross(100, 1.0, 0.8);
    let solver = run(p, t_end, 1);
    let rod = mol::Rod {
        rho: p.density,
        e: p.youngs_modulus,
        length: p.length,
        law: mol::Law {
            eta0: p.viscosity,
            half_rate: p.half_viscosity_strain_rate,
            n: p.viscosity_rate_exponent,
        },
        plateau: PLATEAU,
    };
    let dt = p.internal_step_size();
    // 800 and 1600 cells, Runge-Kutta steps of half the cells' travel time, and their
    // Richardson extrapolation (the method of lines is second order in space).
    let coarse = rod.run(800, dt, 16, t_end);
    let fine = rod.run(1600, dt, 32, t_end);
    let reference: Vec<(f64, f64, f64)> = coarse
        .iter()
        .zip(&fine)
        .map(|(c, f)| {
            let x = |a: f64, b: f64| (4.0 * b - a) / 3.0;
            (x(c.0, f.0), x(c.1, f.1), x(c.2, f.2))
        })
        .collect();
    let (_, rs) = differences(&coarse, &fine);
    let (_, es) = differences(&solver[..reference.len()], &reference);
    // The head acceleration of the method of lines rings after the input's corners (the
    // central differences disperse the kinks of a): for it the reference is the Richardson
    // extrapolation of the solver's N = 400 and 800 (second order), at the grid times of N =
    // 100.
    let (r400, r800) = (
        run(cross(400, 1.0, 0.8), t_end, 4),
        run(cross(800, 1.0, 0.8), t_end, 8),
    );
    let richardson: Vec<(f64, f64, f64)> = r400
        .iter()
        .zip(&r800)
        .map(|(c, f)| {
            let x = |a: f64, b: f64| (4.0 * b - a) / 3.0;
            (x(c.0, f.0), x(c.1, f.1), x(c.2, f.2))
        })
        .collect();
    let len = richardson.len().min(solver.len());
    let (eh, es_r) = differences(&solver[..len], &richardson[..len]);
    let (rh, _) = differences(&r800[..len], &richardson[..len]);
    // The stresses of the extrapolated solver against the method of lines: the two references
    // agree.
    let m = len.min(reference.len());
    let (_, agree) = differences(&richardson[..m], &reference[..m]);
    println!(
        "method of lines: 800 vs 1600 cells differ by {rs:.2e} (stresses, of rho A L), N = 100 \
         against it {es:.2e}; Richardson (400, 800): N = 800 differs by {rh:.2e} (head), N = \
         100 against it: head {eh:.2e} of the plateau, stresses {es_r:.2e}; the references' \
         stresses agree to {agree:.2e}"
    );
    // The references' own uncertainty is well below the tolerance.
    assert!(
        rs < 3e-5 && agree < 3e-5 && rh < 3e-5,
        "references {rs:e} {agree:e} {rh:e}"
    );
    assert!(
        eh < 1e-4 && es < 1e-4 && es_r < 1e-4,
        "{eh:e} {es:e} {es_r:e}"
    );
}

#[test]
fn the_discrete_energy_balance_holds_and_the_dashpot_only_dissipates() {
    // R = v - s/Z, Q = v + s/Z, E = rho dx / 4 (sum_{i<N} R_i^2 + sum_{i>0} Q_i^2). The
    // trapezoidal relations R'_i = R_{i-1} + (dx/2)(r_{i-1} + r'_i) and Q'_i = Q_{i+1} -
    // (dx/2)(r_{i+1} + r'_i) (r the dashpot's rate) give the change of E per step: the work at
    // the base, -dt v0 s0, plus the dissipation below.
    let p = RodParams {
        viscosity: 2e4,
        ..cross(40, 1.0, 0.8)
    };
    let n = p.cells as usize;
    let z = p.density * p.wave_speed();
    let dx = p.length / n as f64;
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
    let energy = |r: &[f64], q: &[f64]| {
        0.25 * p.density
            * dx
            * (r[..n].iter().map(|x| x * x).sum::<f64>()
                + q[1..].iter().map(|x| x * x).sum::<f64>())
    };
    let mut prev = (
        velocity(&rod),
        rod.stress_profile(),
        rod.dashpot_rate_profile(),
    );
    let (mut worst, mut total, mut steps_dissipating) = (0.0f64, 0.0, 0);
    grid_walk(&mut rod, &g, 600, |rod, _| {
        let (v, s, r) = (
            velocity(rod),
            rod.stress_profile(),
            rod.dashpot_rate_profile(),
        );
        let (r1, q1) = invariants(&v, &s);
        let (r0, q0) = invariants(&prev.0, &prev.1);
        let (a0, a1) = (&prev.2, &r);
        let mut diss = 0.0;
        for i in 1..=n {
            diss += 0.5 * dx * (a0[i - 1] + a1[i]) * (r1[i] + r0[i - 1]);
        }
        for i in 0..n {
            diss -= 0.5 * dx * (a0[i + 1] + a1[i]) * (q1[i] + q0[i + 1]);
        }
        let diss = 0.25 * p.density * dx * diss;
        let de = energy(&r1, &q1) - energy(&r0, &q0);
        let work = -dt * v[0] * s[0];
        let scale = energy(&r1, &q1).abs() + work.abs() + 1e-30;
        worst = worst.max((de - work - diss).abs() / scale);
        // The dashpot's power s r is never negative at any node and time, so the energy it
        // has dissipated (the time integral of sum s r dx) never is. The balance's term above
        // mixes neighbouring nodes and times: it has no sign step by step, only over the run.
        for (si, ri) in s.iter().zip(&r) {
            assert!(si * ri >= 0.0, "s {si} r {ri}");
        }
        if diss < 0.0 {
            steps_dissipating += 1;
        }
        total += diss;
        prev = (v, s, r);
    });
    println!(
        "energy residual {worst:.2e} relative; dissipated {:.4e}",
        -total
    );
    assert!(worst <= 1e-12, "relative energy residual {worst:e}");
    assert!(
        total < 0.0 && steps_dissipating > 300,
        "{total} {steps_dissipating}"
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
    // A linear rod's state is not this rod's.
    let mut linear = Rod::new(paper(Material::Maxwell, 60)).unwrap();
    assert!(linear.decode_state(&bytes).is_err());
}

#[test]
fn portable_and_avx2_kernels_give_the_same_bits() {
    use viscoelastic_spine::rod::Kernel;
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    for exponent in [0.5, 0.8] {
        // Every remainder of the chunks of 8 nodes, and fewer nodes than a chunk.
        for cells in [1u32, 2, 6, 7, 8, 9, 12, 15, 16, 17, 100] {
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

#[test]
fn the_peaks_folded_in_the_internal_steps_are_those_of_the_linear_rod() {
    // 2 ms communication steps (about seven internal steps each, whose passes fold the stress
    // and strain extremes), the 10 g ramp held to 1 s (the strain peak grows at every step):
    // at r_h = 1e12 /s and n = 0.9 the law is the linear one to about 1e-11, so the peaks, their
    // places and times must be the linear rod's.
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    let peaks = |p: RodParams| {
        let mut rod = Rod::new(p).unwrap();
        step_to(&mut rod, &g, 1.0, 2e-3, |_| {});
        rod.peaks()
    };
    let (a, b) = (
        peaks(paper(Material::Maxwell, 100)),
        peaks(cross(100, 1e12, 0.9)),
    );
    println!("linear {a:?}\nrate-dependent {b:?}");
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs();
    assert!(
        rel(a.compressive_stress, b.compressive_stress) < 1e-8,
        "{a:?} {b:?}"
    );
    assert!(rel(a.hip_stress, b.hip_stress) < 1e-8, "{a:?} {b:?}");
    assert!(rel(a.strain, b.strain) < 1e-8, "{a:?} {b:?}");
    assert_eq!(a.strain_position, b.strain_position);
    assert_eq!(a.strain_time, b.strain_time);
    assert_eq!(a.compressive_stress_position, b.compressive_stress_position);
    assert!((a.compressive_stress_time - b.compressive_stress_time).abs() < 1e-12);
    // Under the held load the strain keeps growing: its peak is the last grid time's.
    assert!(a.strain_time > 0.99 && a.strain > 0.0, "{a:?}");
}
