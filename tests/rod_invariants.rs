//! Invariants of the rod core: the Maxwell steady state, the discrete and continuous energy
//! balances, independence from the communication steps, linearity, identical kernels,
//! parameter validation messages, peaks and FMU-state bytes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::drive::{grid_walk, paper, right_limit, step_to, G};
use common::exact::PiecewiseLinear;
use viscoelastic_spine::rod::{Kernel, Material, Rod, RodParams, StepError, STATIONS};

/// A small deterministic generator (xorshift), so that "random" steps are reproducible.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Absolute nodal velocities at the last grid time.
fn velocity(rod: &Rod) -> Vec<f64> {
    let v0 = rod.base_velocity();
    rod.relative_velocity_profile()
        .iter()
        .map(|w| v0 + w)
        .collect()
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = max_abs(a).max(max_abs(b)).max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn maxwell_rod_settles_to_the_steady_state() {
    let a = 4.5 * G;
    let p = paper(Material::Maxwell, 50);
    let mut rod = Rod::new(p).unwrap();
    rod.set_input(a, 0.0).unwrap();
    // Transients decay as exp(-E mu t / 2) = exp(-6 t): 8 s leaves about 1e-21.
    rod.advance(8.0).unwrap();
    let out = rod.outputs();
    assert!(
        (out.head_acceleration - a).abs() <= 1e-9 * a,
        "head {}",
        out.head_acceleration
    );
    let (rho, l) = (p.density, p.length);
    for (i, &s) in rod.stress_profile().iter().enumerate() {
        let x = l * i as f64 / 50.0;
        let exact = -rho * a * (l - x);
        assert!(
            (s - exact).abs() <= 1e-9 * rho * a * l,
            "node {i}: {s} vs {exact}"
        );
    }
    for (j, &s) in out.stress.iter().enumerate() {
        let x = l * j as f64 / (STATIONS - 1) as f64;
        assert!(
            (s + rho * a * (l - x)).abs() <= 1e-9 * rho * a * l,
            "station {j}"
        );
    }
    // No static stiffness: the spine creeps at the rate mu rho A L^2 / 2.
    let creep = rod.output_rates().compression;
    let expect = rho * a * l * l / (2.0 * p.viscosity);
    assert!(
        (creep - expect).abs() <= 1e-9 * expect,
        "creep rate {creep} vs {expect}"
    );
}

/// Riemann invariants `v -+ sigma / Z` of a profile.
fn invariants(v: &[f64], s: &[f64], z: f64) -> (Vec<f64>, Vec<f64>) {
    let r = v.iter().zip(s).map(|(v, s)| v - s / z).collect();
    let q = v.iter().zip(s).map(|(v, s)| v + s / z).collect();
    (r, q)
}

#[test]
fn discrete_energy_balance_holds_to_round_off() {
    // E_n = rho dx / 4 (sum_{i<N} R_i^2 + sum_{i>0} Q_i^2) changes per step by the work at the
    // base, -dt v0 sigma0, plus the dissipation of the trapezoidal source terms along the
    // characteristics (k = mu dx / 2), derived from the characteristic relations, not from the
    // solver's code.
    for material in [Material::Elastic, Material::Maxwell] {
        let p = RodParams {
            viscosity: 2e4, // stronger damping than the paper's, to weigh the dissipation
            ..paper(material, 40)
        };
        let n = p.cells as usize;
        let c = p.wave_speed();
        let z = p.density * c;
        let dx = p.length / n as f64;
        let dt = p.internal_step_size();
        let k = 0.5 * p.fluidity() * dx;
        let g = PiecewiseLinear::new(vec![(0.0, 0.0), (0.013, 40.0), (0.05, -10.0), (0.08, 25.0)]);
        let mut rod = Rod::new(p).unwrap();
        let energy = |r: &[f64], q: &[f64]| {
            0.25 * p.density
                * dx
                * (r[..n].iter().map(|x| x * x).sum::<f64>()
                    + q[1..].iter().map(|x| x * x).sum::<f64>())
        };
        let mut prev = (velocity(&rod), rod.stress_profile().to_vec());
        let mut worst = 0.0f64;
        let mut total_diss = 0.0;
        grid_walk(&mut rod, &g, 600, |rod, _| {
            let (v, s) = (&velocity(rod)[..], &rod.stress_profile()[..]);
            let (r1, q1) = invariants(v, s, z);
            let (r0, q0) = invariants(&prev.0, &prev.1, z);
            let (s0, s1) = (&prev.1, s);
            let mut diss = 0.0;
            for i in 1..=n {
                diss += k * (s0[i - 1] + s1[i]) * (r1[i] + r0[i - 1]);
            }
            for i in 0..n {
                diss -= k * (s0[i + 1] + s1[i]) * (q1[i] + q0[i + 1]);
            }
            let diss = 0.25 * p.density * dx * diss;
            total_diss += diss;
            let de = energy(&r1, &q1) - energy(&r0, &q0);
            let work = -dt * v[0] * s[0];
            let scale = energy(&r1, &q1).abs() + work.abs() + 1e-30;
            worst = worst.max((de - work - diss).abs() / scale);
            prev = (v.to_vec(), s.to_vec());
        });
        assert!(
            worst <= 1e-12,
            "{material:?}: relative energy residual {worst:e}"
        );
        if material == Material::Maxwell {
            assert!(total_diss < 0.0, "the dashpot dissipates: {total_diss}");
        } else {
            assert_eq!(total_diss, 0.0);
        }
    }
}

/// Continuous energy residual at `t_end`: kinetic + strain energy - base work + dissipation,
/// relative to the base work, with trapezoidal quadratures in x and t.
fn continuous_energy_residual(cells: u32) -> f64 {
    let p = RodParams {
        viscosity: 3e4,
        ..paper(Material::Maxwell, cells)
    };
    let n = p.cells as usize;
    let dx = p.length / n as f64;
    let dt = p.internal_step_size();
    let mu = p.fluidity();
    let trap = |f: &dyn Fn(usize) -> f64| {
        (0..=n)
            .map(|i| if i == 0 || i == n { 0.5 * f(i) } else { f(i) })
            .sum::<f64>()
            * dx
    };
    let g = PiecewiseLinear::ramp(4.5 * G, 0.05);
    let mut rod = Rod::new(p).unwrap();
    let steps = u64::from(cells) * 4; // t_end = 4 L / c, the same for every N
    let (mut work, mut diss) = (0.0, 0.0);
    let (mut prev_power, mut prev_diss) = (0.0, 0.0);
    grid_walk(&mut rod, &g, steps, |rod, _| {
        let (v, s) = (&velocity(rod)[..], rod.stress_profile());
        let power = -v[0] * s[0];
        let d = trap(&|i| mu * s[i] * s[i]);
        work += 0.5 * dt * (prev_power + power);
        diss += 0.5 * dt * (prev_diss + d);
        (prev_power, prev_diss) = (power, d);
    });
    let (v, s) = (&velocity(&rod)[..], rod.stress_profile());
    let kinetic = trap(&|i| 0.5 * p.density * v[i] * v[i]);
    let strain = trap(&|i| s[i] * s[i] / (2.0 * p.youngs_modulus));
    (kinetic + strain - work + diss).abs() / work
}

#[test]
fn continuous_energy_balance_converges_at_second_order() {
    let r: Vec<f64> = [25, 50, 100, 200]
        .iter()
        .map(|&n| continuous_energy_residual(n))
        .collect();
    for w in r.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order >= 1.8, "energy residuals {r:?}: order {order}");
    }
    assert!(r[3] < 1e-4, "residual at N = 200: {}", r[3]);
}

#[test]
fn any_step_sequence_gives_the_same_grid_values() {
    // The input is given exactly (value and slope, corners on communication points), so the
    // input function is the same whatever the steps; the grid values must be too.
    let p = paper(Material::Maxwell, 100);
    let dt = p.internal_step_size();
    let g = PiecewiseLinear::new(vec![
        (0.0, 0.0),
        (0.0123, 30.0),
        (0.05, 44.1),
        (0.0901, 20.0),
    ]);
    let steps_total = 1000u64;
    let t_end = steps_total as f64 * dt;

    let mut reference = Rod::new(p).unwrap();
    grid_walk(&mut reference, &g, steps_total, |_, _| {});

    let mut rng = Rng(0x9E3779B97F4A7C15);
    let mut rod = Rod::new(p).unwrap();
    while rod.grid_steps() < steps_total {
        let h = (0.1 + 9.9 * rng.next()) * dt;
        let t0 = rod.time();
        let t1 = (t0 + h).min(t_end);
        step_to(&mut rod, &g, t1, t1 - t0, |_| {});
        if rod.time() >= t_end * (1.0 - 1e-12) {
            break;
        }
    }
    assert_eq!(rod.grid_steps(), steps_total);
    for (name, a, b) in [
        ("stress", rod.stress_profile(), reference.stress_profile()),
        (
            "velocity",
            rod.relative_velocity_profile(),
            reference.relative_velocity_profile(),
        ),
        (
            "acceleration",
            rod.acceleration_profile(),
            reference.acceleration_profile(),
        ),
        (
            "stress rate",
            rod.stress_rate_profile(),
            reference.stress_rate_profile(),
        ),
    ] {
        let d = max_rel_diff(&a, &b);
        assert!(d <= 1e-14, "{name}: relative difference {d:e}");
    }
}

#[test]
fn steps_that_are_multiples_of_dt_give_bit_identical_grid_values() {
    // Held inputs that change every 6 dt, stepped by 1, 2, 3 or 6 dt in varying order.
    let p = paper(Material::Maxwell, 37);
    let dt = p.internal_step_size();
    let level = |k: u64| [0.0, 12.0, 44.1, -7.5, 30.0, 30.0, 5.25][(k / 6 % 7) as usize];
    let run = |pattern: &[u64]| {
        let mut rod = Rod::new(p).unwrap();
        let mut k = 0u64;
        let mut idx = 0;
        while k < 420 {
            let m = pattern[idx % pattern.len()];
            idx += 1;
            // Never cross a change of the held level inside a step.
            let m = m.min(6 - k % 6);
            rod.set_input(level(k), 0.0).unwrap();
            rod.advance(m as f64 * dt).unwrap();
            k += m;
            assert_eq!(rod.grid_steps(), k);
        }
        rod
    };
    let a = run(&[1]);
    for pattern in [&[2u64][..], &[3], &[6], &[1, 2, 3], &[3, 1, 2, 6]] {
        let b = run(pattern);
        for (x, y) in [
            (a.stress_profile(), b.stress_profile()),
            (a.relative_velocity_profile(), b.relative_velocity_profile()),
            (a.acceleration_profile(), b.acceleration_profile()),
            (a.stress_rate_profile(), b.stress_rate_profile()),
        ] {
            let same = x.iter().zip(y).all(|(u, v)| u.to_bits() == v.to_bits());
            assert!(same, "pattern {pattern:?} changed the grid values");
        }
        assert_eq!(a.outputs(), b.outputs(), "pattern {pattern:?}");
    }
}

#[test]
fn twice_the_input_gives_exactly_twice_the_response() {
    // Scaling by 2 commutes with rounding, so a linear solver must double every bit.
    let g1 = PiecewiseLinear::new(vec![(0.0, 0.0), (0.021, 30.0), (0.04, 44.1), (0.07, -3.0)]);
    let g2 = PiecewiseLinear::new(g1.pts.iter().map(|&(t, v)| (t, 2.0 * v)).collect());
    for material in Material::ALL {
        let p = paper(material, 60);
        let (mut r1, mut r2) = (Rod::new(p).unwrap(), Rod::new(p).unwrap());
        let mut rng = Rng(7);
        let hs: Vec<f64> = (0..300).map(|_| (0.2 + 3.0 * rng.next()) * 1e-3).collect();
        for (rod, g) in [(&mut r1, &g1), (&mut r2, &g2)] {
            for &h in &hs {
                let t = rod.time() + h;
                step_to(rod, g, t, h, |_| {});
            }
        }
        let (o1, o2) = (r1.outputs(), r2.outputs());
        assert_eq!(2.0 * o1.head_acceleration, o2.head_acceleration);
        assert_eq!(2.0 * o1.compression, o2.compression);
        for j in 0..STATIONS {
            assert_eq!(2.0 * o1.stress[j], o2.stress[j]);
        }
        for (x, y) in r1.stress_profile().iter().zip(r2.stress_profile()) {
            assert_eq!(2.0 * x, y);
        }
        assert_eq!(
            2.0 * r1.peaks().compressive_stress,
            r2.peaks().compressive_stress
        );
    }
}

#[test]
fn every_compiled_kernel_gives_the_portable_bits() {
    let kernels: Vec<Kernel> = [Kernel::Avx2]
        .into_iter()
        .filter(|&k| k <= Kernel::detect())
        .collect();
    if kernels.is_empty() {
        eprintln!("no AVX2 on this CPU: only the portable kernel exists");
        return;
    }
    let g = PiecewiseLinear::new(vec![(0.0, 0.0), (0.017, 50.0), (0.03, 20.0), (0.06, 60.0)]);
    // Every remainder of the 8-lane chunks (the last chunk overlaps the one before), rods
    // shorter than a chunk, and the default.
    for (material, cells) in Material::ALL
        .into_iter()
        .flat_map(|m| (1..=19).chain([33, 100, 1001]).map(move |c| (m, c)))
    {
        let p = paper(material, cells);
        let dt = p.internal_step_size();
        let mut reference = Rod::new(p).unwrap();
        reference.set_kernel(Kernel::Portable);
        step_to(&mut reference, &g, 0.1, 2.7 * dt, |_| {});
        for &kernel in &kernels {
            let mut rod = Rod::new(p).unwrap();
            rod.set_kernel(kernel);
            assert_eq!(rod.kernel(), kernel);
            step_to(&mut rod, &g, 0.1, 2.7 * dt, |_| {});
            let (a, b) = (&reference, &rod);
            let what = format!("{kernel:?}, cells {cells}");
            assert_eq!(a.outputs(), b.outputs(), "{what}");
            assert_eq!(a.output_rates(), b.output_rates(), "{what}");
            assert_eq!(a.peaks(), b.peaks(), "{what}");
            assert_eq!(a.max_strain().to_bits(), b.max_strain().to_bits(), "{what}");
            for (x, y) in [
                (a.stress_profile(), b.stress_profile()),
                (a.relative_velocity_profile(), b.relative_velocity_profile()),
                (a.acceleration_profile(), b.acceleration_profile()),
                (a.stress_rate_profile(), b.stress_rate_profile()),
            ] {
                assert!(
                    x.iter().zip(y).all(|(u, v)| u.to_bits() == v.to_bits()),
                    "{what}"
                );
            }
        }
    }
}

#[test]
fn outputs_between_grid_times_interpolate_and_never_overshoot() {
    let p = paper(Material::Maxwell, 20);
    let dt = p.internal_step_size();
    let mut rod = Rod::new(p).unwrap();
    rod.set_input(40.0, 0.0).unwrap();
    rod.advance(30.0 * dt).unwrap();
    let at_grid = *rod.outputs();
    let mut probe = rod.clone();
    probe.advance(dt).unwrap();
    let next_grid = *probe.outputs();
    for theta in [0.1, 0.5, 0.9] {
        let mut r = rod.clone();
        r.advance(theta * dt).unwrap();
        assert_eq!(
            r.grid_steps(),
            rod.grid_steps(),
            "nothing is committed between grid times"
        );
        let o = r.outputs();
        let within = |x: f64, a: f64, b: f64| {
            x >= a.min(b) - 1e-12 * a.abs() && x <= a.max(b) + 1e-12 * a.abs()
        };
        assert!(within(
            o.head_acceleration,
            at_grid.head_acceleration,
            next_grid.head_acceleration
        ));
        for j in 0..STATIONS {
            assert!(
                within(o.stress[j], at_grid.stress[j], next_grid.stress[j]),
                "station {j}"
            );
            let lin = (1.0 - theta) * at_grid.stress[j] + theta * next_grid.stress[j];
            assert!((o.stress[j] - lin).abs() <= 1e-9 * at_grid.stress[0].abs());
        }
        // The rate is the slope of the interpolation.
        let slope = (next_grid.head_acceleration - at_grid.head_acceleration) / dt;
        assert!((r.output_rates().head_acceleration - slope).abs() <= 1e-9 * slope.abs().max(1.0));
    }
}

#[test]
fn stations_between_nodes_are_interpolated_in_x() {
    // N = 7: station x = L/10 sits at node coordinate 0.7, between nodes 0 and 1.
    let p = paper(Material::Elastic, 7);
    let mut rod = Rod::new(p).unwrap();
    rod.set_input(20.0, 0.0).unwrap();
    rod.advance(40.0 * p.internal_step_size()).unwrap();
    let s = rod.stress_profile();
    let o = rod.outputs();
    for j in 0..STATIONS {
        let r = j as f64 * 7.0 / 10.0;
        let (i0, w) = (r.floor() as usize, r - r.floor());
        let expect = if w == 0.0 {
            s[i0]
        } else {
            (1.0 - w) * s[i0] + w * s[i0 + 1]
        };
        assert!(
            (o.stress[j] - expect).abs() <= 1e-12 * s[0].abs(),
            "station {j}"
        );
    }
    assert_eq!(o.stress[10], 0.0, "the free end carries no stress");
}

#[test]
fn one_cell_rod_works() {
    let p = paper(Material::Maxwell, 1);
    let mut rod = Rod::new(p).unwrap();
    rod.set_input(9.81, 0.0).unwrap();
    rod.advance(5.0).unwrap();
    assert!((rod.outputs().head_acceleration - 9.81).abs() < 1e-6);
}

#[test]
fn peaks_track_the_extremes_and_reset_clears_them() {
    let p = paper(Material::Maxwell, 100);
    let g = PiecewiseLinear::ramp(4.5 * G, 0.05);
    let mut rod = Rod::new(p).unwrap();
    let mut max_head = (0.0f64, 0.0);
    let mut min_stress = 0.0f64;
    step_to(&mut rod, &g, 0.3, 1e-3, |r| {
        if r.outputs().head_acceleration > max_head.0 {
            max_head = (r.outputs().head_acceleration, r.time());
        }
        min_stress = min_stress.min(r.stress_profile().iter().cloned().fold(0.0, f64::min));
    });
    let pk = rod.peaks();
    // The peaks see every grid time, so they bound what a host sees at its communication points.
    assert!(pk.head_acceleration >= max_head.0);
    assert!(pk.compressive_stress <= min_stress);
    assert!(pk.compressive_stress < 0.0 && pk.compressive_stress_position < 0.1 * p.length);
    assert!(pk.head_acceleration_time > 0.05 && pk.head_acceleration_time < 0.3);
    rod.reset();
    assert_eq!(rod.peaks().head_acceleration, 0.0);
    assert_eq!(rod.peaks().compressive_stress, 0.0);
    assert_eq!(rod.time(), 0.0);
    assert!(rod.stress_profile().iter().all(|&s| s == 0.0));
    assert_eq!(rod.input(), (0.0, 0.0));
}

#[test]
fn invalid_parameters_give_messages_that_state_the_constraint() {
    let cases: Vec<(RodParams, &str)> = vec![
        (
            RodParams {
                viscosity: -1.0,
                ..RodParams::default()
            },
            "viscosity must be > 0 Pa s, got -1",
        ),
        (
            RodParams {
                length: 0.0,
                ..RodParams::default()
            },
            "length must be > 0 m, got 0",
        ),
        (
            RodParams {
                density: -3.5,
                ..RodParams::default()
            },
            "density must be > 0 kg/m3, got -3.5",
        ),
        (
            RodParams {
                youngs_modulus: f64::NAN,
                ..RodParams::default()
            },
            "youngsModulus must be a finite number > 0 Pa, got NaN",
        ),
        (
            RodParams {
                length: f64::INFINITY,
                ..RodParams::default()
            },
            "length must be a finite number > 0 m, got inf",
        ),
        (
            RodParams {
                cells: 0,
                ..RodParams::default()
            },
            "cells must be between 1 and 100000, got 0",
        ),
        (
            RodParams {
                cells: 100_001,
                ..RodParams::default()
            },
            "cells must be between 1 and 100000, got 100001",
        ),
    ];
    for (p, msg) in cases {
        assert_eq!(Rod::new(p).unwrap_err().to_string(), msg);
    }
    let mut rod = Rod::new(RodParams::default()).unwrap();
    assert_eq!(
        rod.set_viscosity(0.0).unwrap_err().to_string(),
        "viscosity must be > 0 Pa s, got 0"
    );
    assert_eq!(rod.params().viscosity, 1e5, "a refused value is not taken");
}

#[test]
fn invalid_inputs_and_steps_are_refused_without_changing_the_state() {
    let mut rod = Rod::new(RodParams::default()).unwrap();
    rod.set_input(10.0, 1.0).unwrap();
    rod.advance(0.01).unwrap();
    let before = rod.clone();
    assert_eq!(
        rod.set_input(f64::NAN, 0.0).unwrap_err().to_string(),
        "baseAcceleration must be finite, got NaN"
    );
    assert_eq!(
        rod.set_input(1.0, f64::INFINITY).unwrap_err().to_string(),
        "the derivative of baseAcceleration must be finite, got inf"
    );
    assert_eq!(rod.input(), before.input());
    for h in [0.0, -1e-3, f64::NAN] {
        let e = rod.advance(h).unwrap_err();
        assert!(matches!(e, StepError::InvalidStep(_)), "{e}");
    }
    assert_eq!(rod.time(), before.time());
    assert_eq!(rod.outputs(), before.outputs());
}

#[test]
fn a_step_that_overflows_is_rolled_back() {
    let mut rod = Rod::new(paper(Material::Elastic, 10)).unwrap();
    rod.set_input(1.0, 0.0).unwrap();
    rod.advance(0.05).unwrap();
    let before = rod.clone();
    rod.set_input(1e308, 1e308).unwrap();
    let e = rod.advance(0.05).unwrap_err();
    assert!(matches!(e, StepError::NonFinite(_)), "{e}");
    assert_eq!(rod.time(), before.time());
    assert_eq!(rod.outputs(), before.outputs());
    assert_eq!(rod.peaks(), before.peaks());
    assert_eq!(rod.stress_profile(), before.stress_profile());
    // And it can go on from there with a sane input.
    rod.set_input(1.0, 0.0).unwrap();
    rod.advance(0.05).unwrap();
}

#[test]
fn encoded_state_restores_bit_identically_and_bad_bytes_are_refused() {
    let p = paper(Material::Maxwell, 30);
    let g = PiecewiseLinear::ramp(4.5 * G, 0.05);
    let mut rod = Rod::new(p).unwrap();
    step_to(&mut rod, &g, 0.037, 7e-4, |_| {});
    let mut bytes = Vec::new();
    rod.encode_state(&mut bytes);

    let mut continued = rod.clone();
    step_to(&mut continued, &g, 0.2, 7e-4, |_| {});

    let mut restored = Rod::new(p).unwrap();
    restored.decode_state(&bytes).unwrap();
    assert_eq!(restored.outputs(), rod.outputs());
    assert_eq!(restored.input(), rod.input());
    step_to(&mut restored, &g, 0.2, 7e-4, |_| {});
    assert_eq!(restored.outputs(), continued.outputs());
    assert_eq!(restored.peaks(), continued.peaks());
    assert_eq!(restored.stress_profile(), continued.stress_profile());

    let fresh = Rod::new(p).unwrap();
    for cut in [0, 1, 8, bytes.len() / 2, bytes.len() - 1] {
        let mut r = fresh.clone();
        assert!(r.decode_state(&bytes[..cut]).is_err(), "truncated at {cut}");
        assert_eq!(r.time(), 0.0, "a refused state changes nothing");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(fresh.clone().decode_state(&longer).is_err());
    let other = Rod::new(paper(Material::Maxwell, 31)).unwrap();
    let mut r = other.clone();
    let e = r.decode_state(&bytes).unwrap_err().to_string();
    assert!(e.contains("other fixed parameters"), "{e}");
    let mut nan = bytes.clone();
    let at = nan.len() - 8;
    nan[at..].copy_from_slice(&f64::NAN.to_le_bytes());
    assert!(fresh.clone().decode_state(&nan).is_err());
    // The value at the exact input: right limit semantics of the driver hold.
    assert_eq!(right_limit(&g, 0.05), 4.5 * G);
}

/// Everything a host can read, as bits.
fn readout(rod: &Rod) -> Vec<u64> {
    let (o, r, p) = (*rod.outputs(), *rod.output_rates(), rod.peaks());
    let mut v: Vec<f64> = vec![o.head_acceleration, o.head_velocity, o.compression];
    v.extend(o.stress);
    v.extend([r.head_acceleration, r.head_velocity, r.compression]);
    v.extend(r.stress);
    v.extend([
        p.head_acceleration,
        p.head_acceleration_time,
        p.compressive_stress,
        p.compressive_stress_position,
        p.compressive_stress_time,
        p.hip_stress,
        rod.max_strain(),
        rod.base_velocity(),
    ]);
    v.extend(rod.stress_profile());
    v.extend(rod.relative_velocity_profile());
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn the_stresses_are_the_same_bits_whether_read_at_every_step_or_late() {
    // The stresses lag behind the head acceleration when nothing reads them and catch up in
    // batches: the same operations in the same order, so the same bits as when every step reads
    // them, across batch limits, a step longer than a batch, a viscosity change and a state.
    let p = paper(Material::Maxwell, 100);
    let dt = p.internal_step_size();
    let mut eager = Rod::new(p).unwrap();
    let mut late = Rod::new(p).unwrap();
    let mut rng = Rng(0x51ED_2701_9A3B_44C1);
    for step in 0..900u32 {
        let h = match step {
            300 => 150.0 * dt, // longer than a batch
            _ => (0.2 + 4.0 * rng.next()) * dt,
        };
        let g = 44.1 * (1.0 + (20.0 * eager.time()).sin());
        for rod in [&mut eager, &mut late] {
            rod.set_input(g, if step % 5 == 0 { 300.0 } else { 0.0 })
                .unwrap();
            if step == 450 {
                rod.set_viscosity(4e4).unwrap();
            }
            rod.advance(h).unwrap();
        }
        assert_eq!(eager.head_acceleration(), late.head_acceleration());
        // The hip's peak counts every communication point (the lumbar load's peak).
        let hip = eager.outputs().stress[0];
        assert!(eager.peaks().hip_stress <= hip, "step {step}");
        let seen = readout(&eager);
        if step % 97 == 0 || step == 899 {
            assert_eq!(readout(&late), seen, "step {step}");
        }
        if step == 600 {
            // A state saved while the stresses lag restores the same run.
            let mut bytes = Vec::new();
            late.encode_state(&mut bytes);
            let mut other = Vec::new();
            eager.encode_state(&mut other);
            assert_eq!(bytes, other);
            late = Rod::new(p).unwrap();
            late.decode_state(&bytes).unwrap();
        }
    }
}

#[test]
fn steps_near_overflow_are_checked_and_stay_exact() {
    // An input of 2^980 m/s2 takes every step's bound past the limit below overflow, so the
    // steps take the checked path; scaling by a power of two is exact, so its response must
    // be exactly 2^980 times that to 1 m/s2 on the fast path.
    let scale = 2f64.powi(980);
    let p = paper(Material::Maxwell, 20);
    let (mut unit, mut big) = (Rod::new(p).unwrap(), Rod::new(p).unwrap());
    for step in 0..200u32 {
        let g = if step < 50 {
            f64::from(step) / 50.0
        } else {
            1.0
        };
        unit.set_input(g, 0.0).unwrap();
        big.set_input(scale * g, 0.0).unwrap();
        unit.advance(7e-4).unwrap();
        big.advance(7e-4).unwrap();
    }
    let (u, b) = (*unit.outputs(), *big.outputs());
    assert!(b.stress.iter().any(|s| s.abs() > 1e290), "{:?}", b.stress);
    for j in 0..STATIONS {
        assert_eq!(b.stress[j], scale * u.stress[j], "station {j}");
    }
    assert_eq!(b.head_acceleration, scale * u.head_acceleration);
    assert_eq!(b.compression, scale * u.compression);
    let (pu, pb) = (unit.peaks(), big.peaks());
    assert_eq!(pb.compressive_stress, scale * pu.compressive_stress);
    assert_eq!(pb.compressive_stress_time, pu.compressive_stress_time);
}

#[test]
fn the_strain_check_lags_by_at_most_a_batch() {
    use viscoelastic_spine::rod::CATCH_UP;
    // 10 g: the strain grows through 0.05 (the FMU's validity limit is 0.1) in the first wave.
    let p = paper(Material::Maxwell, 100);
    let (mut settled, mut lagging) = (Rod::new(p).unwrap(), Rod::new(p).unwrap());
    let (mut first_settled, mut first_lagging) = (None, None);
    for rod in [&mut settled, &mut lagging] {
        rod.set_input(10.0 * G, 0.0).unwrap();
    }
    for _ in 0..300 {
        settled.advance(1e-3).unwrap();
        lagging.advance(1e-3).unwrap();
        let (s, l) = (settled.max_strain(), lagging.max_strain_so_far());
        assert!(l <= s, "{l} > {s}");
        if s > 0.05 && first_settled.is_none() {
            first_settled = Some(settled.grid_steps());
        }
        if l > 0.05 && first_lagging.is_none() {
            first_lagging = Some(lagging.grid_steps());
        }
    }
    let (a, b) = (first_settled.unwrap(), first_lagging.unwrap());
    assert!(
        b >= a && b - a <= CATCH_UP + 4,
        "seen at grid step {b}, reached at {a}"
    );
    assert_eq!(lagging.max_strain(), settled.max_strain());
}

#[test]
fn a_viscosity_change_keeps_the_peaks_of_the_lattice_before_it() {
    // Loading that rises at every step puts each step's compressive peak in its last lattice:
    // that lattice's extremes count under the viscosity it was computed with (the same stress up
    // to rounding), whether or not the stresses were read before the change.
    let p = paper(Material::Maxwell, 100);
    for viscosity in [2e4, 3.3e4, 7.7e4, 1.3e5, 2.9e5, 9.1e5] {
        let (mut eager, mut late) = (Rod::new(p).unwrap(), Rod::new(p).unwrap());
        for step in 0..60u32 {
            if step == 40 {
                let pk = eager.peaks();
                assert_eq!(
                    pk.compressive_stress_time,
                    eager.grid_time(),
                    "a peak in the last"
                );
                for rod in [&mut eager, &mut late] {
                    rod.set_viscosity(viscosity).unwrap();
                }
                assert_eq!(eager.peaks(), late.peaks(), "{viscosity}");
                assert_eq!(eager.max_strain().to_bits(), late.max_strain().to_bits());
            }
            for rod in [&mut eager, &mut late] {
                rod.set_input(10.0 * G * f64::from(step) / 60.0, 0.0)
                    .unwrap();
                rod.advance(1e-3).unwrap();
            }
            let _ = eager.peaks();
        }
        assert_eq!(eager.peaks(), late.peaks(), "{viscosity}");
        assert_eq!(eager.max_strain().to_bits(), late.max_strain().to_bits());
    }
}
