//! The packaged FMUs loaded through the `fmi` crate, as a host loads them, and co-simulated step
//! by step: the physics they must show and the communication-step independence of FMI 2.0 with
//! input derivatives, against the core and against exact solutions.
// Test code: a failed expectation panics, which is how a test fails.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;
mod host_support;

use common::exact::{self, PiecewiseLinear};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport;
use host_support::{fmu, Fmi2Slave, Rng, Version};
use viscoelastic_spine::rod::{Material, Rod, RodParams};

const G: f64 = 9.80665;
const PLATEAU: f64 = 4.5 * G;
const RISE: f64 = 0.05;
const LENGTH: f64 = 0.762;
const DENSITY: f64 = 1855.4;
const MODULUS: f64 = 1.197e6;
const VISCOSITY: f64 = 1e5;
/// Enumeration values of `material` in the model description.
const ELASTIC: i32 = 1;

fn wave_speed() -> f64 {
    (MODULUS / DENSITY).sqrt()
}

fn dt(cells: u32) -> f64 {
    LENGTH / (cells as f64 * wave_speed())
}

/// What the tests read at every communication point.
#[derive(Clone, Copy, Debug, Default)]
struct Sample {
    head_acceleration: f64,
    hip_stress: f64,
    compression: f64,
    stress: [f64; 11],
}

/// One co-simulation slave, whichever way it was loaded.
trait Slave {
    /// The input from now on: `value + derivative (t - now)` (derivative 0 without FMI 2.0 input
    /// derivatives).
    fn set_input(&mut self, value: f64, derivative: f64);
    fn step(&mut self, t: f64, h: f64);
    fn sample(&mut self) -> Sample;
    fn real(&mut self, name: &str) -> f64;
}

/// Parameters given before initialization.
#[derive(Clone, Copy)]
struct Setup {
    material: Option<i32>,
    cells: Option<i32>,
}

const DEFAULTS: Setup = Setup {
    material: None,
    cells: None,
};

/// The value reference of a variable, read from the model description text: the `fmi` crate
/// drops FMI 3.0 enumerations (`material`) from its variable list.
fn vr_in_xml(xml: &str, name: &str) -> u32 {
    let at = xml
        .find(&format!("name=\"{name}\""))
        .unwrap_or_else(|| panic!("no variable {name}"));
    let rest = &xml[at..];
    let key = "valueReference=\"";
    let start = rest.find(key).unwrap() + key.len();
    rest[start..start + rest[start..].find('"').unwrap()]
        .parse()
        .unwrap()
}

struct Crate3 {
    import: Fmi3Import,
    instance: fmi::fmi3::instance::InstanceCS,
    stress_vr: u32,
}

impl Crate3 {
    fn open(setup: Setup) -> Option<Crate3> {
        let path = fmu(Version::Fmi3)?;
        let import: Fmi3Import = fmi::import::from_path(&path).unwrap();
        let xml =
            std::fs::read_to_string(import.archive_path().join("modelDescription.xml")).unwrap();
        let mut instance = import
            .instantiate_cs("spine3", false, false, false, false, &[])
            .unwrap();
        if let Some(m) = setup.material {
            instance
                .set_int64(&[vr_in_xml(&xml, "material")], &[m as i64])
                .unwrap();
        }
        if let Some(n) = setup.cells {
            instance
                .set_int32(&[vr_in_xml(&xml, "cells")], &[n])
                .unwrap();
        }
        instance.enter_initialization_mode(None, 0.0, None).unwrap();
        instance.exit_initialization_mode().unwrap();
        let mut s = Crate3 {
            stress_vr: 0,
            import,
            instance,
        };
        s.stress_vr = s.vr("stress");
        Some(s)
    }

    fn vr(&self, name: &str) -> u32 {
        self.import
            .model_description()
            .model_variables
            .iter_abstract()
            .find(|v| v.name() == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference()
    }
}

impl Slave for Crate3 {
    fn set_input(&mut self, value: f64, derivative: f64) {
        assert_eq!(derivative, 0.0, "FMI 3.0 has no input derivatives");
        let vr = self.vr("baseAcceleration");
        self.instance.set_float64(&[vr], &[value]).unwrap();
    }

    fn step(&mut self, t: f64, h: f64) {
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut last = 0.0;
        self.instance
            .do_step(
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
            .unwrap();
        assert!(!terminate && !early);
    }

    fn sample(&mut self) -> Sample {
        let vrs = [
            self.vr("headAcceleration"),
            self.vr("hipStress"),
            self.vr("spineCompression"),
        ];
        let mut v = [0.0; 3];
        self.instance.get_float64(&vrs, &mut v).unwrap();
        let mut stress = [0.0; 11];
        self.instance
            .get_float64(&[self.stress_vr], &mut stress)
            .unwrap();
        Sample {
            head_acceleration: v[0],
            hip_stress: v[1],
            compression: v[2],
            stress,
        }
    }

    fn real(&mut self, name: &str) -> f64 {
        let mut v = [0.0];
        let vr = self.vr(name);
        self.instance.get_float64(&[vr], &mut v).unwrap();
        v[0]
    }
}

struct Crate2 {
    import: Fmi2Import,
    instance: fmi::fmi2::instance::InstanceCS,
}

impl Crate2 {
    fn open(setup: Setup) -> Option<Crate2> {
        let path = fmu(Version::Fmi2)?;
        let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
        let mut instance = import.instantiate_cs("spine2", false, false).unwrap();
        instance.setup_experiment(None, 0.0, None).unwrap();
        let vr = |name: &str| {
            import
                .model_description()
                .model_variable_by_name(name)
                .unwrap()
                .value_reference
        };
        if let Some(m) = setup.material {
            instance.set_integer(&[vr("material")], &[m]).unwrap();
        }
        if let Some(n) = setup.cells {
            instance.set_integer(&[vr("cells")], &[n]).unwrap();
        }
        instance.enter_initialization_mode().unwrap();
        instance.exit_initialization_mode().unwrap();
        Some(Crate2 { import, instance })
    }

    fn vr(&self, name: &str) -> u32 {
        self.import
            .model_description()
            .model_variable_by_name(name)
            .unwrap_or_else(|_| panic!("no variable {name}"))
            .value_reference
    }
}

fn fmi2_sample_vrs(vr: impl Fn(&str) -> u32) -> Vec<u32> {
    let mut vrs = vec![
        vr("headAcceleration"),
        vr("hipStress"),
        vr("spineCompression"),
    ];
    vrs.extend((1..=11).map(|j| vr(&format!("stress[{j}]"))));
    vrs
}

fn fmi2_sample(v: &[f64]) -> Sample {
    let mut stress = [0.0; 11];
    stress.copy_from_slice(&v[3..14]);
    Sample {
        head_acceleration: v[0],
        hip_stress: v[1],
        compression: v[2],
        stress,
    }
}

impl Slave for Crate2 {
    fn set_input(&mut self, value: f64, derivative: f64) {
        assert_eq!(derivative, 0.0, "the fmi crate sends no input derivatives");
        let vr = self.vr("baseAcceleration");
        self.instance.set_real(&[vr], &[value]).unwrap();
    }

    fn step(&mut self, t: f64, h: f64) {
        self.instance.do_step(t, h, true).unwrap();
    }

    fn sample(&mut self) -> Sample {
        let vrs = fmi2_sample_vrs(|n| self.vr(n));
        let mut v = vec![0.0; vrs.len()];
        self.instance.get_real(&vrs, &mut v).unwrap();
        fmi2_sample(&v)
    }

    fn real(&mut self, name: &str) -> f64 {
        let mut v = [0.0];
        let vr = self.vr(name);
        self.instance.get_real(&[vr], &mut v).unwrap();
        v[0]
    }
}

/// FMI 2.0 with input derivatives, on the raw bindings (see `host_support::Fmi2Slave`).
struct Raw2 {
    slave: Fmi2Slave,
    input_vr: u32,
    sample_vrs: Vec<u32>,
}

impl Raw2 {
    fn open(setup: Setup) -> Option<Raw2> {
        let path = fmu(Version::Fmi2)?;
        let mut slave = Fmi2Slave::new(&path, "spine2-derivatives");
        let mut integers = Vec::new();
        if let Some(m) = setup.material {
            integers.push(("material", m));
        }
        if let Some(n) = setup.cells {
            integers.push(("cells", n));
        }
        slave.initialize(&[], &integers);
        let input_vr = slave.vr("baseAcceleration");
        let sample_vrs = fmi2_sample_vrs(|n| slave.vr(n));
        Some(Raw2 {
            slave,
            input_vr,
            sample_vrs,
        })
    }
}

impl Slave for Raw2 {
    fn set_input(&mut self, value: f64, derivative: f64) {
        self.slave.set_input(self.input_vr, value, derivative);
    }

    fn step(&mut self, t: f64, h: f64) {
        self.slave.do_step(t, h);
    }

    fn sample(&mut self) -> Sample {
        let v = self.slave.get_reals(&self.sample_vrs);
        fmi2_sample(&v)
    }

    fn real(&mut self, name: &str) -> f64 {
        let vr = self.slave.vr(name);
        self.slave.get_reals(&[vr])[0]
    }
}

/// Both versions through the `fmi` crate's own instances.
fn crate_slaves(setup: Setup) -> Vec<(&'static str, Box<dyn Slave>)> {
    let mut slaves: Vec<(&'static str, Box<dyn Slave>)> = Vec::new();
    if let Some(s) = Crate2::open(setup) {
        slaves.push(("FMI 2.0", Box::new(s)));
    }
    if let Some(s) = Crate3::open(setup) {
        slaves.push(("FMI 3.0", Box::new(s)));
    }
    slaves
}

/// Value and slope just after `t` of the paper's ramp.
fn ramp_after(t: f64) -> (f64, f64) {
    if t < RISE {
        (PLATEAU * t / RISE, PLATEAU / RISE)
    } else {
        (PLATEAU, 0.0)
    }
}

fn close_to(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn calculated_parameters_follow_from_the_parameters() {
    for (label, mut s) in crate_slaves(Setup {
        material: None,
        cells: Some(40),
    }) {
        let c = wave_speed();
        for (name, expected) in [
            ("waveSpeed", c),
            ("waveTravelTime", LENGTH / c),
            ("internalStepSize", dt(40)),
        ] {
            let got = s.real(name);
            assert!(
                close_to(got, expected, 1e-14 * expected),
                "{label} {name}: {got} against {expected}"
            );
        }
        assert_eq!(s.real("length"), LENGTH, "{label}");
        assert_eq!(s.real("viscosity"), VISCOSITY, "{label}");
    }
}

/// A Maxwell rod under a held acceleration `A` forgets its start: after a few relaxation times
/// `2 viscosity / E` (0.17 s) the head follows the hip (`a(L) -> A`), the stress is the weight of
/// the rod above (`sigma(x) -> -rho A (L - x)`), and the rod creeps: the compression grows at
/// `rho A L^2 / (2 viscosity)` since a Maxwell rod has no static stiffness.
#[test]
fn maxwell_rod_settles_to_the_static_load_and_creeps() {
    let h = 1e-3;
    let steps = 3000;
    for (label, mut s) in crate_slaves(DEFAULTS) {
        s.set_input(PLATEAU, 0.0);
        let mut t = 0.0;
        let mut before = Sample::default();
        for k in 0..steps {
            s.step(t, h);
            t = (k + 1) as f64 * h;
            if k + 1 == steps - 100 {
                before = s.sample();
            }
        }
        let end = s.sample();
        let load = DENSITY * PLATEAU * LENGTH;
        assert!(
            close_to(end.head_acceleration, PLATEAU, 1e-6 * PLATEAU),
            "{label}: head acceleration {} after {t} s",
            end.head_acceleration
        );
        for (j, &sigma) in end.stress.iter().enumerate() {
            let x = LENGTH * j as f64 / 10.0;
            let expected = -DENSITY * PLATEAU * (LENGTH - x);
            assert!(
                close_to(sigma, expected, 1e-6 * load),
                "{label}: stress at x = {x}: {sigma} against {expected}"
            );
        }
        assert_eq!(end.hip_stress, end.stress[0], "{label}");
        let rate = (end.compression - before.compression) / (100.0 * h);
        let creep = DENSITY * PLATEAU * LENGTH * LENGTH / (2.0 * VISCOSITY);
        assert!(
            close_to(rate, creep, 1e-4 * creep),
            "{label}: creep rate {rate} m/s against {creep}"
        );
    }
}

/// The elastic rod (Hess and Lombard) under a held step `A` from t = 0: at grid times the head
/// acceleration is the d'Alembert reflection sum `2 A sum_n (-1)^n H(t - (2n+1) L/c)`, so it
/// jumps between 0 and 2A for ever. Grid times at a wave front are skipped (the sum's value is
/// a matter of convention there).
#[test]
fn elastic_rod_head_follows_the_reflection_sum() {
    let cells = 100;
    let h = dt(cells);
    let travel = LENGTH / wave_speed();
    let g = PiecewiseLinear::step(PLATEAU);
    for (label, mut s) in crate_slaves(Setup {
        material: Some(ELASTIC),
        cells: Some(cells as i32),
    }) {
        assert!(close_to(s.real("internalStepSize"), h, 1e-15 * h));
        s.set_input(PLATEAU, 0.0);
        let mut seen_bounce = false;
        for k in 1..=1000u32 {
            s.step((k - 1) as f64 * h, h);
            let t = k as f64 * h;
            let phase = t / travel;
            if (phase - phase.round()).abs() * cells as f64 <= 0.5 {
                continue;
            }
            let expected = exact::elastic_acceleration(&g, LENGTH, wave_speed(), LENGTH, t);
            let got = s.sample().head_acceleration;
            assert!(
                close_to(got, expected, 1e-9 * PLATEAU),
                "{label}: head acceleration {got} at t = {t}, reflection sum {expected}"
            );
            seen_bounce |= expected > 1.5 * PLATEAU;
        }
        assert!(seen_bounce, "{label}: the head never reached 2A");
    }
}

/// FMI 2.0 with input derivatives gives the elastic rod the ramp exactly, corner and all: the
/// head acceleration and the stresses at the stations equal the reflection sums at grid times.
#[test]
fn fmi2_input_derivatives_give_the_elastic_rod_the_exact_ramp() {
    let cells = 100;
    let h = dt(cells);
    let Some(mut s) = Raw2::open(Setup {
        material: Some(ELASTIC),
        cells: Some(cells as i32),
    }) else {
        return;
    };
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    let c = wave_speed();
    let load = DENSITY * PLATEAU * LENGTH;
    // Grid times, and the ramp's corner between two of them.
    let mut times: Vec<(f64, bool)> = (0..=1000).map(|k| (k as f64 * h, true)).collect();
    times.push((RISE, false));
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (v, d) = ramp_after(0.0);
    s.set_input(v, d);
    for w in times.windows(2) {
        let ((t0, _), (t1, on_grid)) = (w[0], w[1]);
        s.step(t0, t1 - t0);
        let (v, d) = ramp_after(t1);
        s.set_input(v, d);
        if !on_grid {
            continue;
        }
        let y = s.sample();
        let a = exact::elastic_acceleration(&g, LENGTH, c, LENGTH, t1);
        assert!(
            close_to(y.head_acceleration, a, 1e-10 * PLATEAU),
            "head acceleration {} at t = {t1}, reflection sum {a}",
            y.head_acceleration
        );
        for (j, &sigma) in y.stress.iter().enumerate() {
            let x = LENGTH * j as f64 / 10.0;
            let expected = exact::elastic_stress(&g, DENSITY, LENGTH, c, x, t1);
            assert!(
                close_to(sigma, expected, 1e-10 * load),
                "stress at x = {x}, t = {t1}: {sigma} against {expected}"
            );
        }
    }
}

/// The core fed the exact input, stopping at every grid time and at the given communication
/// times; returns its outputs at the communication times.
fn core_at(times: &[f64], input_after: impl Fn(f64) -> (f64, f64)) -> Vec<Sample> {
    let params = RodParams {
        material: Material::Maxwell,
        ..RodParams::default()
    };
    let dt = params.internal_step_size();
    let end = *times.last().unwrap();
    let mut stops: Vec<(f64, bool)> = times.iter().map(|&t| (t, true)).collect();
    let grid = (end / dt).floor() as usize;
    stops.extend((1..=grid).map(|k| (k as f64 * dt, false)));
    stops.sort_by(|a, b| a.0.total_cmp(&b.0));
    // A grid time that is also (to rounding) a communication time is one stop.
    stops.dedup_by(|later, earlier| {
        if (later.0 - earlier.0).abs() <= 1e-9 * dt {
            if later.1 {
                *earlier = *later;
            }
            true
        } else {
            false
        }
    });
    let mut rod = Rod::new(params).unwrap();
    let (v, d) = input_after(0.0);
    rod.set_input(v, d).unwrap();
    let mut out = vec![core_sample(&rod)];
    for w in stops.windows(2) {
        let ((t0, _), (t1, wanted)) = (w[0], w[1]);
        rod.advance(t1 - t0).unwrap();
        let (v, d) = input_after(t1);
        rod.set_input(v, d).unwrap();
        if wanted {
            out.push(core_sample(&rod));
        }
    }
    assert_eq!(out.len(), times.len());
    out
}

fn core_sample(rod: &Rod) -> Sample {
    let y = rod.outputs();
    Sample {
        head_acceleration: y.head_acceleration,
        hip_stress: y.stress[0],
        compression: y.compression,
        stress: y.stress,
    }
}

/// Communication times from 0 to `end` with steps drawn between 0.1 and 10 internal steps, and
/// the given corner times among them.
fn random_times(seed: u64, end: f64, corners: &[f64]) -> Vec<f64> {
    let dt = dt(100);
    let mut rng = Rng::new(seed);
    let mut times = vec![0.0];
    let mut t: f64 = 0.0;
    while t < end {
        let mut next = (t + rng.uniform(0.1, 10.0) * dt).min(end);
        if let Some(&c) = corners.iter().find(|&&c| t < c && c < next) {
            next = c;
        }
        times.push(next);
        t = next;
    }
    times
}

fn assert_same(label: &str, t: f64, fmu: &Sample, core: &Sample) {
    let load = DENSITY * PLATEAU * LENGTH;
    let shortening = load * LENGTH / MODULUS;
    assert!(
        close_to(
            fmu.head_acceleration,
            core.head_acceleration,
            1e-12 * PLATEAU
        ),
        "{label} t = {t}: head acceleration {} against the core's {}",
        fmu.head_acceleration,
        core.head_acceleration
    );
    for j in 0..11 {
        assert!(
            close_to(fmu.stress[j], core.stress[j], 1e-12 * load),
            "{label} t = {t}: stress[{}] {} against the core's {}",
            j + 1,
            fmu.stress[j],
            core.stress[j]
        );
    }
    assert_eq!(fmu.hip_stress, fmu.stress[0]);
    assert!(
        close_to(fmu.compression, core.compression, 1e-12 * shortening),
        "{label} t = {t}: compression {} against the core's {}",
        fmu.compression,
        core.compression
    );
}

/// The acceptance test: FMI 2.0 with the ramp given exactly (input derivatives, the
/// corner on a communication point) and random communication steps of 0.1 to 10 internal steps
/// gives the values of the core stepped on its grid, to 1e-12 of the plateau, and the head
/// acceleration of the exact Maxwell solution to 1e-5 of the plateau (N = 100).
///
/// That holds next to the arrivals at the head of the input's corners too (at `(2n+1) L/c` after
/// each corner), where the exact head acceleration has a kink between two grid times: the FMU
/// corrects its interpolation there. Those points are counted separately to show they are
/// covered (a plain straight line would miss them by up to a quarter of the slope jump `2 A /
/// rise` times the internal step, about 1.5e-3 of the plateau).
#[test]
fn fmi2_random_steps_with_input_derivatives_equal_the_core_and_the_exact_solution() {
    let g = PiecewiseLinear::ramp(PLATEAU, RISE);
    let mu = 1.0 / VISCOSITY;
    let h = dt(100);
    let travel = LENGTH / wave_speed();
    let near_kink = |t: f64| {
        (0..20).any(|n| {
            let arrival = (2 * n + 1) as f64 * travel;
            [0.0, RISE].iter().any(|c| (t - c - arrival).abs() < h)
        })
    };
    let (mut worst_smooth, mut worst_kink): (f64, f64) = (0.0, 0.0);
    let mut kink_points = 0;
    for seed in [1, 2, 3] {
        let Some(mut s) = Raw2::open(DEFAULTS) else {
            return;
        };
        let times = random_times(seed, 0.3, &[RISE]);
        let core = core_at(&times, ramp_after);
        let (v, d) = ramp_after(0.0);
        s.set_input(v, d);
        assert_same("FMI 2.0 at t = 0", 0.0, &s.sample(), &core[0]);
        for i in 1..times.len() {
            s.step(times[i - 1], times[i] - times[i - 1]);
            let (v, d) = ramp_after(times[i]);
            s.set_input(v, d);
            let y = s.sample();
            assert_same(&format!("FMI 2.0 seed {seed}"), times[i], &y, &core[i]);
            let a = exact::maxwell_head_acceleration(&g, DENSITY, MODULUS, mu, LENGTH, times[i]);
            let error = (y.head_acceleration - a).abs();
            if near_kink(times[i]) {
                worst_kink = worst_kink.max(error);
                kink_points += 1;
            } else {
                worst_smooth = worst_smooth.max(error);
            }
        }
        assert!(times.len() > 50, "{} communication points", times.len());
    }
    println!(
        "head acceleration against the exact solution: {:.3e} of the plateau, {:.3e} within one \
         internal step of a kink ({kink_points} points)",
        worst_smooth / PLATEAU,
        worst_kink / PLATEAU
    );
    assert!(
        worst_smooth <= 1e-5 * PLATEAU,
        "head acceleration off the exact solution by {:.3e} of the plateau",
        worst_smooth / PLATEAU
    );
    assert!(kink_points > 0, "no communication point next to a kink");
    assert!(
        worst_kink <= 1e-5 * PLATEAU,
        "head acceleration off the exact solution by {:.3e} of the plateau next to a kink",
        worst_kink / PLATEAU
    );
}

/// A held input is exact for a constant load, so FMI 3.0 (which holds its input) and FMI 2.0
/// without derivatives must also give the core's values at random communication points.
#[test]
fn held_input_at_random_steps_equals_the_core() {
    let constant = |_t: f64| (PLATEAU, 0.0);
    for seed in [7, 8] {
        let times = random_times(seed, 0.2, &[]);
        let core = core_at(&times, constant);
        for (label, mut s) in crate_slaves(DEFAULTS) {
            s.set_input(PLATEAU, 0.0);
            for i in 1..times.len() {
                s.step(times[i - 1], times[i] - times[i - 1]);
                assert_same(
                    &format!("{label} seed {seed}"),
                    times[i],
                    &s.sample(),
                    &core[i],
                );
            }
        }
    }
}
