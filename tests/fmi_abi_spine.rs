//! The spine FMU through its exported C functions (linked from the rlib, called as a host
//! calls them): the variables, the core behind them, parameters, validity, FMU states, many
//! instances. Host-level tests of the packaged FMUs live in `tests/host_*.rs`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};

use fmu_shell::ffi::{Fmi2CallbackFunctions, Fmi2LoggerFn};
use viscoelastic_spine::description::vr;
use viscoelastic_spine::fmi2_exports as f2;
use viscoelastic_spine::fmi3_exports as f3;
use viscoelastic_spine::rod::{Material, Rod, RodParams, STATIONS};

const OK: c_int = 0;
const WARNING: c_int = 1;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

// Value references, from the tables the build generates from modelDescription.xml.
const TIME: u32 = vr::TIME;
const BASE: u32 = vr::BASE_ACCELERATION;
const LENGTH: u32 = vr::LENGTH;
const DENSITY: u32 = vr::DENSITY;
const MODULUS: u32 = vr::YOUNGS_MODULUS;
const MATERIAL: u32 = vr::MATERIAL;
const CELLS: u32 = vr::CELLS;
const VISCOSITY: u32 = vr::VISCOSITY;
const WAVE_SPEED: u32 = vr::WAVE_SPEED;
const WAVE_TRAVEL_TIME: u32 = vr::WAVE_TRAVEL_TIME;
const INTERNAL_STEP: u32 = vr::INTERNAL_STEP_SIZE;
const HEAD_ACC: u32 = vr::HEAD_ACCELERATION;
const HIP_STRESS: u32 = vr::HIP_STRESS;
const COMPRESSION: u32 = vr::SPINE_COMPRESSION;
const PEAK_HEAD_ACC: u32 = vr::PEAK_HEAD_ACCELERATION;
const PEAK_STRESS: u32 = vr::PEAK_COMPRESSIVE_STRESS;
const STRESS: u32 = vr::STRESS;
const STRAIN_LIMIT: u32 = vr::STRAIN_LIMIT;

const G: f64 = 9.80665;

fn token() -> CString {
    CString::new(viscoelastic_spine::description::INSTANTIATION_TOKEN).unwrap()
}

#[derive(Default)]
struct Log {
    entries: Vec<(c_int, String)>,
}

unsafe extern "C" fn logger2(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    _category: *const c_char,
    _format: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &mut *(env as *mut Log) };
    let msg = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    log.entries.push((status, msg));
}

unsafe extern "C" fn logger3(
    env: *mut c_void,
    status: c_int,
    _c: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &mut *(env as *mut Log) };
    let msg = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    log.entries.push((status, msg));
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum V {
    Two,
    Three,
}

/// A host's view of one instance.
struct Slave {
    v: V,
    c: *mut c_void,
    log: Box<Log>,
    t: f64,
}

impl Slave {
    fn new(v: V) -> Slave {
        let mut log = Box::<Log>::default();
        let env = &mut *log as *mut Log as *mut c_void;
        let name = CString::new("spine").unwrap();
        let tok = token();
        let c = unsafe {
            match v {
                V::Two => {
                    // SAFETY (test host): x86_64 SysV passes the one variadic argument like the
                    // sixth fixed one.
                    let logger = std::mem::transmute::<
                        unsafe extern "C" fn(
                            *mut c_void,
                            *const c_char,
                            c_int,
                            *const c_char,
                            *const c_char,
                            *const c_char,
                        ),
                        Fmi2LoggerFn,
                    >(logger2);
                    let cb = Fmi2CallbackFunctions {
                        logger: Some(logger),
                        allocate_memory: None,
                        free_memory: None,
                        step_finished: None,
                        component_environment: env,
                    };
                    f2::fmi2Instantiate(name.as_ptr(), 1, tok.as_ptr(), null(), &cb, 0, 0)
                }
                V::Three => f3::fmi3InstantiateCoSimulation(
                    name.as_ptr(),
                    tok.as_ptr(),
                    null(),
                    0,
                    0,
                    0,
                    0,
                    null(),
                    0,
                    env,
                    Some(logger3),
                    null(),
                ),
            }
        };
        assert!(!c.is_null());
        Slave { v, c, log, t: 0.0 }
    }

    fn last(&self) -> &str {
        self.log.entries.last().map_or("", |e| e.1.as_str())
    }

    fn init(&mut self) {
        unsafe {
            match self.v {
                V::Two => {
                    assert_eq!(f2::fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
                    assert_eq!(f2::fmi2EnterInitializationMode(self.c), OK);
                }
                V::Three => assert_eq!(
                    f3::fmi3EnterInitializationMode(self.c, 0, 0.0, 0.0, 0, 0.0),
                    OK
                ),
            }
        }
        // These tests drive the paper's Maxwell rod for up to 0.5 s, past the 10 % total
        // strain of the validity check (it creeps): out of the way but for the tests of that
        // check, which set it back.
        assert_eq!(self.set(STRAIN_LIMIT, 1e3), OK);
    }

    fn exit_init(&mut self) -> c_int {
        unsafe {
            match self.v {
                V::Two => f2::fmi2ExitInitializationMode(self.c),
                V::Three => f3::fmi3ExitInitializationMode(self.c),
            }
        }
    }

    fn set(&mut self, vr: u32, x: f64) -> c_int {
        unsafe {
            match self.v {
                V::Two => f2::fmi2SetReal(self.c, &vr, 1, &x),
                V::Three => f3::fmi3SetFloat64(self.c, &vr, 1, &x, 1),
            }
        }
    }

    fn set_bool(&mut self, vr: u32, x: bool) -> c_int {
        // SAFETY: a live instance; one value reference, one value.
        unsafe {
            match self.v {
                V::Two => f2::fmi2SetBoolean(self.c, &vr, 1, &c_int::from(x)),
                V::Three => f3::fmi3SetBoolean(self.c, &vr, 1, &u8::from(x), 1),
            }
        }
    }

    fn get_bool(&mut self, vr: u32) -> bool {
        // SAFETY: a live instance; one value reference, room for one value.
        let (s, x) = unsafe {
            match self.v {
                V::Two => {
                    let mut x: c_int = 2;
                    (f2::fmi2GetBoolean(self.c, &vr, 1, &mut x), x != 0)
                }
                V::Three => {
                    let mut x: u8 = 2;
                    (f3::fmi3GetBoolean(self.c, &vr, 1, &mut x, 1), x != 0)
                }
            }
        };
        assert_eq!(s, OK, "get {vr}: {}", self.last());
        x
    }

    fn set_int(&mut self, vr: u32, x: i32) -> c_int {
        unsafe {
            match self.v {
                V::Two => f2::fmi2SetInteger(self.c, &vr, 1, &x),
                V::Three if vr == MATERIAL => f3::fmi3SetInt64(self.c, &vr, 1, &i64::from(x), 1),
                V::Three => f3::fmi3SetInt32(self.c, &vr, 1, &x, 1),
            }
        }
    }

    fn get(&mut self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        let s = unsafe {
            match self.v {
                V::Two => f2::fmi2GetReal(self.c, &vr, 1, &mut x),
                V::Three => f3::fmi3GetFloat64(self.c, &vr, 1, &mut x, 1),
            }
        };
        assert_eq!(s, OK, "get {vr}: {}", self.last());
        x
    }

    fn stress(&mut self) -> [f64; STATIONS] {
        let mut out = [f64::NAN; STATIONS];
        let s = unsafe {
            match self.v {
                V::Two => {
                    let vrs: Vec<u32> = (0..STATIONS as u32).map(|i| STRESS + i).collect();
                    f2::fmi2GetReal(self.c, vrs.as_ptr(), STATIONS, out.as_mut_ptr())
                }
                V::Three => f3::fmi3GetFloat64(self.c, &STRESS, 1, out.as_mut_ptr(), STATIONS),
            }
        };
        assert_eq!(s, OK, "{}", self.last());
        out
    }

    fn step(&mut self, h: f64) -> c_int {
        let s = unsafe {
            match self.v {
                V::Two => f2::fmi2DoStep(self.c, self.t, h, 1),
                V::Three => {
                    let (mut a, mut b, mut e, mut last) = (0u8, 0u8, 0u8, 0.0);
                    f3::fmi3DoStep(self.c, self.t, h, 1, &mut a, &mut b, &mut e, &mut last)
                }
            }
        };
        if s <= WARNING {
            self.t += h;
        }
        s
    }

    fn get_state(&mut self) -> *mut c_void {
        let mut s = null_mut();
        let r = unsafe {
            match self.v {
                V::Two => f2::fmi2GetFMUstate(self.c, &mut s),
                V::Three => f3::fmi3GetFMUState(self.c, &mut s),
            }
        };
        assert_eq!(r, OK);
        s
    }

    fn set_state(&mut self, s: *mut c_void) -> c_int {
        unsafe {
            match self.v {
                V::Two => f2::fmi2SetFMUstate(self.c, s),
                V::Three => f3::fmi3SetFMUState(self.c, s),
            }
        }
    }

    fn free_state(&mut self, mut s: *mut c_void) {
        let r = unsafe {
            match self.v {
                V::Two => f2::fmi2FreeFMUstate(self.c, &mut s),
                V::Three => f3::fmi3FreeFMUState(self.c, &mut s),
            }
        };
        assert_eq!(r, OK);
    }

    fn serialize(&mut self, s: *mut c_void) -> Vec<u8> {
        let mut n = 0;
        unsafe {
            match self.v {
                V::Two => assert_eq!(f2::fmi2SerializedFMUstateSize(self.c, s, &mut n), OK),
                V::Three => assert_eq!(f3::fmi3SerializedFMUStateSize(self.c, s, &mut n), OK),
            }
            let mut b = vec![0u8; n];
            match self.v {
                V::Two => assert_eq!(
                    f2::fmi2SerializeFMUstate(self.c, s, b.as_mut_ptr().cast(), n),
                    OK
                ),
                V::Three => assert_eq!(f3::fmi3SerializeFMUState(self.c, s, b.as_mut_ptr(), n), OK),
            }
            b
        }
    }

    fn deserialize(&mut self, b: &[u8]) -> (c_int, *mut c_void) {
        let mut s = null_mut();
        let r = unsafe {
            match self.v {
                V::Two => f2::fmi2DeSerializeFMUstate(self.c, b.as_ptr().cast(), b.len(), &mut s),
                V::Three => f3::fmi3DeserializeFMUState(self.c, b.as_ptr(), b.len(), &mut s),
            }
        };
        (r, s)
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        unsafe {
            match self.v {
                V::Two => f2::fmi2FreeInstance(self.c),
                V::Three => f3::fmi3FreeInstance(self.c),
            }
        }
    }
}

/// The paper's ramp to 4.5 g, sampled at the start of each communication step.
fn ramp(t: f64) -> f64 {
    4.5 * G * (t / 0.05).min(1.0)
}

#[test]
fn outputs_are_the_cores_fed_the_same_input() {
    for v in [V::Two, V::Three] {
        let mut s = Slave::new(v);
        s.init();
        assert_eq!(s.exit_init(), OK);
        let mut rod = Rod::new(RodParams::default()).unwrap();
        let h = 7.3e-4;
        let mut peak: f64 = 0.0;
        for k in 0..400 {
            let u = ramp(f64::from(k) * h);
            assert_eq!(s.set(BASE, u), OK);
            rod.set_input(u, 0.0).unwrap();
            assert_eq!(s.step(h), OK, "{}", s.last());
            rod.advance(h).unwrap();
            let o = rod.outputs();
            assert_eq!(s.get(HEAD_ACC).to_bits(), o.head_acceleration.to_bits());
            assert_eq!(s.get(HIP_STRESS).to_bits(), o.stress[0].to_bits());
            assert_eq!(s.get(COMPRESSION).to_bits(), o.compression.to_bits());
            assert_eq!(s.stress().map(f64::to_bits), o.stress.map(f64::to_bits));
            assert_eq!(
                s.get(PEAK_HEAD_ACC).to_bits(),
                rod.peaks().head_acceleration.to_bits()
            );
            assert_eq!(
                s.get(PEAK_STRESS).to_bits(),
                rod.peaks().compressive_stress.to_bits()
            );
            peak = peak.max(o.head_acceleration);
        }
        // The head overshoots the plateau (the paper's dynamic amplification), compressed spine.
        assert!(peak > 4.5 * G * 1.3, "{peak}");
        assert!(s.get(PEAK_STRESS) < 0.0);
        if v == V::Three {
            assert_eq!(s.get(TIME), s.t);
        }
    }
}

#[test]
fn fmi2_input_derivatives_feed_the_core_slope() {
    let mut s = Slave::new(V::Two);
    s.init();
    assert_eq!(s.exit_init(), OK);
    let mut rod = Rod::new(RodParams::default()).unwrap();
    let slope = 4.5 * G / 0.05;
    let order = 1;
    assert_eq!(
        unsafe { f2::fmi2SetRealInputDerivatives(s.c, &BASE, 1, &order, &slope) },
        OK
    );
    rod.set_input(0.0, slope).unwrap();
    for _ in 0..50 {
        assert_eq!(s.step(1e-3), OK);
        rod.advance(1e-3).unwrap();
    }
    // The derivative held: the input is the ramp value now.
    assert_eq!(s.get(BASE).to_bits(), rod.input().0.to_bits());
    assert!((s.get(BASE) - 4.5 * G).abs() < 1e-9);
    // A new value without a derivative holds the input (derivative back to 0).
    assert_eq!(s.set(BASE, 4.5 * G), OK);
    rod.set_input(4.5 * G, 0.0).unwrap();
    for _ in 0..50 {
        assert_eq!(s.step(1e-3), OK);
        rod.advance(1e-3).unwrap();
    }
    assert_eq!(
        s.get(HEAD_ACC).to_bits(),
        rod.outputs().head_acceleration.to_bits()
    );
    assert_eq!(s.get(BASE), 4.5 * G);
    let mut d = [0.0; 2];
    let vrs = [HEAD_ACC, PEAK_HEAD_ACC];
    assert_eq!(
        unsafe {
            f2::fmi2GetRealOutputDerivatives(s.c, vrs.as_ptr(), 2, [1, 1].as_ptr(), d.as_mut_ptr())
        },
        OK
    );
    assert_eq!(d, [rod.output_rates().head_acceleration, 0.0]);
}

#[test]
fn fmi3_output_derivatives_of_the_stress_array() {
    let mut s = Slave::new(V::Three);
    s.init();
    assert_eq!(s.exit_init(), OK);
    let mut rod = Rod::new(RodParams::default()).unwrap();
    s.set(BASE, 3.0 * G);
    rod.set_input(3.0 * G, 0.0).unwrap();
    for _ in 0..30 {
        s.step(1.1e-3);
        rod.advance(1.1e-3).unwrap();
    }
    let mut d = [0.0; STATIONS + 1];
    let vrs = [STRESS, HEAD_ACC];
    assert_eq!(
        unsafe {
            f3::fmi3GetOutputDerivatives(
                s.c,
                vrs.as_ptr(),
                2,
                [1, 1].as_ptr(),
                d.as_mut_ptr(),
                STATIONS + 1,
            )
        },
        OK
    );
    assert_eq!(&d[..STATIONS], &rod.output_rates().stress);
    assert_eq!(d[STATIONS], rod.output_rates().head_acceleration);
}

#[test]
fn parameters_and_calculated_parameters() {
    for v in [V::Two, V::Three] {
        let mut s = Slave::new(v);
        // Settable in Instantiated, calculated parameters follow in InitializationMode.
        assert_eq!(s.set(LENGTH, 0.5), OK);
        assert_eq!(s.set(DENSITY, 1000.0), OK);
        assert_eq!(s.set(MODULUS, 4e6), OK);
        assert_eq!(s.set_int(CELLS, 50), OK);
        assert_eq!(s.set_int(MATERIAL, 1), OK);
        s.init();
        let p = RodParams {
            length: 0.5,
            density: 1000.0,
            youngs_modulus: 4e6,
            viscosity: 1e5,
            material: Material::Elastic,
            cells: 50,
            ..RodParams::default()
        };
        assert_eq!(s.get(WAVE_SPEED), p.wave_speed());
        assert_eq!(s.get(WAVE_TRAVEL_TIME), p.wave_travel_time());
        assert_eq!(s.get(INTERNAL_STEP), p.internal_step_size());
        assert_eq!(s.exit_init(), OK);
        // The elastic rod of this FMU is the core's elastic rod.
        let mut rod = Rod::new(p).unwrap();
        s.set(BASE, G);
        rod.set_input(G, 0.0).unwrap();
        for _ in 0..100 {
            s.step(2e-4);
            rod.advance(2e-4).unwrap();
        }
        assert_eq!(
            s.get(HEAD_ACC).to_bits(),
            rod.outputs().head_acceleration.to_bits()
        );
        // The viscosity is tunable; fixed parameters are not.
        assert_eq!(s.set(VISCOSITY, 2e5), OK);
        assert_eq!(s.get(VISCOSITY), 2e5);
        assert_eq!(s.set(LENGTH, 0.7), ERROR);
        let f = if v == V::Two {
            "fmi2SetReal"
        } else {
            "fmi3SetFloat64"
        };
        let state = if v == V::Two {
            "StepComplete"
        } else {
            "StepMode"
        };
        assert_eq!(
            s.last(),
            format!("{f}: cannot set fixed parameter length after initialization (state {state})")
        );
    }
}

#[test]
fn out_of_range_parameters_are_refused_with_the_range() {
    for v in [V::Two, V::Three] {
        let (fr, fi) = match v {
            V::Two => ("fmi2SetReal", "fmi2SetInteger"),
            V::Three => ("fmi3SetFloat64", "fmi3SetInt32"),
        };
        let cases: [(u32, f64, &str); 4] = [
            (VISCOSITY, -1.0, "viscosity must be > 0 Pa s, got -1"),
            (LENGTH, 0.0, "length must be > 0 m, got 0"),
            (DENSITY, -5.0, "density must be > 0 kg/m3, got -5"),
            (MODULUS, 0.0, "youngsModulus must be > 0 Pa, got 0"),
        ];
        for (vr, x, msg) in cases {
            let mut s = Slave::new(v);
            assert_eq!(s.set(vr, x), ERROR);
            assert_eq!(s.last(), format!("{fr}: {msg}"));
        }
        let mut s = Slave::new(v);
        assert_eq!(s.set_int(CELLS, 100_001), ERROR);
        assert_eq!(
            s.last(),
            format!("{fi}: cells must be between 1 and 100000, got 100001")
        );
        let mut s = Slave::new(v);
        assert_eq!(s.set_int(MATERIAL, 4), ERROR);
        assert!(
            s.last().ends_with(
                "material must be 1 (Elastic), 2 (Maxwell) or 3 (StandardLinearSolid), got 4"
            ),
            "{}",
            s.last()
        );
    }
}

#[test]
fn nan_input_is_refused_and_the_previous_one_kept() {
    for v in [V::Two, V::Three] {
        let mut s = Slave::new(v);
        s.init();
        s.exit_init();
        assert_eq!(s.set(BASE, 2.0 * G), OK);
        assert_eq!(s.set(BASE, f64::NAN), DISCARD);
        assert_eq!(s.get(BASE), 2.0 * G);
        assert_eq!(s.step(1e-3), OK);
        assert_eq!(s.set(VISCOSITY, f64::INFINITY), DISCARD);
        assert_eq!(s.get(VISCOSITY), 1e5);
    }
}

/// Turns debug logging on: warnings reach the host only then.
fn logging_on(s: &Slave, v: V) {
    // SAFETY: s.c is a live instance of version v; no categories are passed.
    let on = unsafe {
        match v {
            V::Two => f2::fmi2SetDebugLogging(s.c, 1, 0, null()),
            V::Three => f3::fmi3SetDebugLogging(s.c, 1, 0, null()),
        }
    };
    assert_eq!(on, OK);
}

/// An instance in step mode with debug logging on.
fn logging_slave(v: V) -> Slave {
    let mut s = Slave::new(v);
    logging_on(&s, v);
    s.init();
    s.exit_init();
    assert_eq!(s.set(STRAIN_LIMIT, 0.1), OK);
    s
}

#[test]
fn a_strain_reached_in_the_last_steps_is_warned_at_terminate() {
    // The steps check the strain over the stresses computed so far, which can lag behind by a
    // batch when nothing reads them; terminating checks it over all of them.
    let input = |k: u32| 10.0 * G * (f64::from(k) * 1e-3 / 0.05).min(1.0);
    let mut rod = Rod::new(RodParams::default()).unwrap();
    let mut first = None;
    for k in 0..300 {
        rod.set_input(input(k), 0.0).unwrap();
        rod.advance(1e-3).unwrap();
        if rod.max_strain() > 0.1 {
            first = Some(k + 1);
            break;
        }
    }
    let first = first.expect("10 g reaches the strain limit");
    for v in [V::Two, V::Three] {
        let run = |steps: u32| -> (usize, c_int) {
            let mut s = logging_slave(v);
            let mut warned = 0;
            for k in 0..steps {
                s.set(BASE, input(k));
                if s.step(1e-3) == WARNING {
                    warned += 1;
                }
            }
            // SAFETY: s.c is a live instance of this version, in step mode.
            let end = unsafe {
                match v {
                    V::Two => f2::fmi2Terminate(s.c),
                    V::Three => f3::fmi3Terminate(s.c),
                }
            };
            (warned, end)
        };
        assert_eq!(run(first - 1), (0, OK), "{v:?}: below the limit");
        // Past the limit: a step may have warned already (at most once); Terminate reports the
        // run's peak in either case.
        let (warned, end) = run(first);
        assert!(warned <= 1, "{v:?}: warned {warned} times");
        assert_eq!(end, WARNING, "{v:?}: the run's peak at terminate");
    }
}

#[test]
fn validity_warning_at_10_g_not_at_1_g() {
    for v in [V::Two, V::Three] {
        let run = |plateau: f64| -> (usize, Vec<String>) {
            let mut s = logging_slave(v);
            let mut warnings = 0;
            for k in 0..300 {
                s.set(BASE, plateau * G * (f64::from(k) * 1e-3 / 0.05).min(1.0));
                if s.step(1e-3) == WARNING {
                    warnings += 1;
                }
            }
            let msgs = s
                .log
                .entries
                .iter()
                .filter(|e| e.0 == WARNING)
                .map(|e| e.1.clone())
                .collect();
            (warnings, msgs)
        };
        assert_eq!(run(1.0).0, 0);
        let (n, msgs) = run(10.0);
        assert_eq!(n, 1, "logged once");
        assert_eq!(msgs.len(), 1);
        assert!(
            msgs[0].contains("the total compressive strain reached 0.1")
                && msgs[0].contains("above strainLimit = 0.1"),
            "{}",
            msgs[0]
        );
    }
}

#[test]
fn fmu_state_restores_bit_identically_and_across_instances() {
    for v in [V::Two, V::Three] {
        let mut a = Slave::new(v);
        a.init();
        a.exit_init();
        for k in 0..40 {
            a.set(BASE, ramp(f64::from(k) * 1e-3));
            a.step(1e-3);
        }
        let saved = a.get_state();
        let t_saved = a.t;
        let go_on = |s: &mut Slave| -> Vec<u64> {
            let mut r = vec![];
            for k in 0..60 {
                s.set(BASE, ramp(0.04 + f64::from(k) * 7e-4));
                assert_eq!(s.step(7e-4), OK);
                r.extend(s.stress().map(f64::to_bits));
                r.push(s.get(HEAD_ACC).to_bits());
            }
            r
        };
        let first = go_on(&mut a);
        assert_eq!(a.set_state(saved), OK);
        a.t = t_saved;
        assert_eq!(go_on(&mut a), first);
        let bytes = a.serialize(saved);
        a.free_state(saved);
        // Into another instance (another process would do the same with the bytes).
        let mut b = Slave::new(v);
        let (r, s2) = b.deserialize(&bytes);
        assert_eq!(r, OK);
        assert_eq!(b.set_state(s2), OK);
        b.t = t_saved;
        assert_eq!(go_on(&mut b), first);
        b.free_state(s2);
        // A corrupted copy is refused.
        let mut bad = bytes.clone();
        bad[bytes.len() / 3] ^= 1;
        let mut c = Slave::new(v);
        let (r, s3) = c.deserialize(&bad);
        assert_eq!(r, ERROR);
        assert!(s3.is_null());
        assert!(c.last().contains("checksum"), "{}", c.last());
    }
}

#[test]
fn fmi2_step_failed_then_restore_goes_on() {
    let mut s = Slave::new(V::Two);
    s.init();
    s.exit_init();
    s.set(BASE, G);
    s.step(1e-3);
    let saved = s.get_state();
    // An enormous input overflows the solution: the step is discarded, the state kept.
    assert_eq!(s.set(BASE, 1e308), OK);
    let before = s.get(HEAD_ACC);
    assert_eq!(s.step(1e-2), DISCARD);
    assert_eq!(s.get(HEAD_ACC), before);
    assert_eq!(s.step(1e-3), ERROR, "no step in StepFailed");
    assert_eq!(s.set_state(saved), OK);
    assert_eq!(s.set(BASE, G), OK);
    assert_eq!(s.step(1e-3), OK);
    s.free_state(saved);
}

#[test]
fn reset_gives_a_fresh_instance() {
    for v in [V::Two, V::Three] {
        let run = |s: &mut Slave| -> Vec<u64> {
            s.init();
            assert_eq!(s.exit_init(), OK);
            let mut r = vec![];
            for k in 0..50 {
                s.set(BASE, ramp(f64::from(k) * 1e-3));
                s.step(1e-3);
                r.push(s.get(HEAD_ACC).to_bits());
            }
            r
        };
        let mut s = Slave::new(v);
        s.set(VISCOSITY, 3e5);
        let tuned = run(&mut s);
        let r = unsafe {
            match v {
                V::Two => f2::fmi2Reset(s.c),
                V::Three => f3::fmi3Reset(s.c),
            }
        };
        assert_eq!(r, OK);
        s.t = 0.0;
        assert_eq!(s.get_viscosity_after_reset(), 1e5);
        let fresh = run(&mut s);
        let mut other = Slave::new(v);
        assert_eq!(run(&mut other), fresh);
        assert_ne!(tuned, fresh);
    }
}

impl Slave {
    fn get_viscosity_after_reset(&mut self) -> f64 {
        // Getting is not allowed in Instantiated: look in InitializationMode.
        self.init();
        let x = self.get(VISCOSITY);
        let r = unsafe {
            match self.v {
                V::Two => f2::fmi2Reset(self.c),
                V::Three => f3::fmi3Reset(self.c),
            }
        };
        assert_eq!(r, OK);
        x
    }
}

#[test]
fn hundreds_of_instances_and_threads_are_bit_identical() {
    let run = |v: V, plateau: f64| -> Vec<u64> {
        let mut s = Slave::new(v);
        s.init();
        s.exit_init();
        let mut r = vec![];
        for k in 0..200 {
            s.set(BASE, plateau * (f64::from(k) * 1e-3 / 0.05).min(1.0));
            s.step(1e-3);
            r.push(s.get(HEAD_ACC).to_bits());
        }
        r
    };
    let alone: Vec<Vec<u64>> = (0..4)
        .map(|i| run(V::Three, G * f64::from(i + 1)))
        .collect();
    let threads: Vec<_> = (0..4)
        .map(|i| std::thread::spawn(move || run(V::Three, G * f64::from(i + 1))))
        .collect();
    for (i, t) in threads.into_iter().enumerate() {
        assert_eq!(t.join().unwrap(), alone[i]);
    }
    let mut many: Vec<Slave> = (0..200)
        .map(|i| Slave::new(if i % 2 == 0 { V::Two } else { V::Three }))
        .collect();
    for s in many.iter_mut() {
        s.init();
        assert_eq!(s.exit_init(), OK);
        s.set(BASE, 2.0 * G);
    }
    for _ in 0..20 {
        for s in many.iter_mut() {
            assert_eq!(s.step(1e-3), OK);
        }
    }
    let a = many[0].get(HEAD_ACC);
    assert!(many
        .iter_mut()
        .all(|s| s.get(HEAD_ACC).to_bits() == a.to_bits()));
    // Instantiate/free cycles.
    for _ in 0..500 {
        let mut s = Slave::new(V::Two);
        s.init();
        s.exit_init();
        s.step(1e-3);
    }
}

#[test]
fn wrong_token_and_other_interface_types_give_null() {
    let name = CString::new("x").unwrap();
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let mut log = Log::default();
    let env = &mut log as *mut Log as *mut c_void;
    let c = unsafe {
        f3::fmi3InstantiateCoSimulation(
            name.as_ptr(),
            bad.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            null(),
            0,
            env,
            Some(logger3),
            null(),
        )
    };
    assert!(c.is_null());
    assert!(
        log.entries[0].1.contains("does not match this FMU's"),
        "{:?}",
        log.entries
    );
    let tok = token();
    let c = f3::fmi3InstantiateModelExchange(
        name.as_ptr(),
        tok.as_ptr(),
        null(),
        0,
        1,
        env,
        Some(logger3),
    );
    assert!(c.is_null());
    let c = f3::fmi3InstantiateScheduledExecution(
        name.as_ptr(),
        tok.as_ptr(),
        null(),
        0,
        1,
        env,
        Some(logger3),
        null(),
        null(),
        null(),
    );
    assert!(c.is_null());
    assert_eq!(log.entries.len(), 3);
    let v = unsafe { CStr::from_ptr(f2::fmi2GetVersion()) };
    assert_eq!(v.to_str().unwrap(), "2.0");
    let v = unsafe { CStr::from_ptr(f3::fmi3GetVersion()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
    let p = unsafe { CStr::from_ptr(f2::fmi2GetTypesPlatform()) };
    assert_eq!(p.to_str().unwrap(), "default");
}

#[test]
fn peak_times_are_on_the_hosts_clock() {
    for v in [V::Two, V::Three] {
        let mut s = Slave::new(v);
        let t0 = 2.5;
        unsafe {
            match v {
                V::Two => {
                    assert_eq!(f2::fmi2SetupExperiment(s.c, 0, 0.0, t0, 1, t0 + 0.2), OK);
                    assert_eq!(f2::fmi2EnterInitializationMode(s.c), OK);
                }
                V::Three => assert_eq!(
                    f3::fmi3EnterInitializationMode(s.c, 0, 0.0, t0, 1, t0 + 0.2),
                    OK
                ),
            }
        }
        assert_eq!(s.set(STRAIN_LIMIT, 1e3), OK);
        assert_eq!(s.exit_init(), OK);
        s.t = t0;
        let mut rod = Rod::new(RodParams::default()).unwrap();
        for k in 0..200 {
            let u = ramp(f64::from(k) * 1e-3);
            s.set(BASE, u);
            rod.set_input(u, 0.0).unwrap();
            assert_eq!(s.step(1e-3), OK, "{}", s.last());
            rod.advance(1e-3).unwrap();
        }
        assert_eq!(s.get(16), t0 + rod.peaks().head_acceleration_time);
        assert_eq!(s.get(19), t0 + rod.peaks().compressive_stress_time);
        assert!(s.get(16) > t0 && s.get(16) <= t0 + 0.2);
        // Past the stop time: refused.
        assert_eq!(s.step(1e-3), ERROR);
        assert!(s.last().contains("passes the stop time"), "{}", s.last());
    }
}

#[test]
fn unresolved_relaxation_is_warned_at_initialization() {
    for v in [V::Two, V::Three] {
        let mut s = Slave::new(v);
        // viscosity 1e4 Pa s: relaxation time 8.4 ms; 5 cells: internal step 6 ms.
        logging_on(&s, v);
        assert_eq!(s.set(VISCOSITY, 1e4), OK);
        assert_eq!(s.set_int(CELLS, 5), OK);
        s.init();
        assert_eq!(s.exit_init(), WARNING);
        assert!(
            s.last().contains("is not well below the relaxation time"),
            "{}",
            s.last()
        );
        assert_eq!(s.step(1e-3), OK, "logged once");
        // The outputs say it too, and which reason: the strain is still tiny.
        assert!(s.get_bool(vr::RELAXATION_UNRESOLVED) && s.get_bool(vr::VALIDITY_EXCEEDED));
        assert!(s.get(vr::PEAK_STRAIN) < 1e-3);
        // The default constants are well resolved.
        let mut d = Slave::new(v);
        d.init();
        assert_eq!(d.exit_init(), OK);
        assert_eq!(d.step(1e-3), OK);
        assert!(!d.get_bool(vr::RELAXATION_UNRESOLVED) && !d.get_bool(vr::VALIDITY_EXCEEDED));
    }
}

#[test]
fn with_logging_off_the_validity_warning_reaches_an_fmi2_host_only() {
    // FMI 2.0's loggingOn switches debug logging: the Warning still goes to the logger. FMI
    // 3.0's switches all logging: the host reads validityExceeded instead.
    for v in [V::Two, V::Three] {
        let mut s = Slave::new(v);
        s.init();
        s.exit_init();
        assert_eq!(s.set(STRAIN_LIMIT, 0.1), OK);
        let mut statuses = Vec::new();
        for k in 0..200 {
            s.set(BASE, 10.0 * G * (f64::from(k) * 1e-3 / 0.05).min(1.0));
            statuses.push(s.step(1e-3));
        }
        assert_eq!(
            statuses.iter().filter(|&&x| x == WARNING).count(),
            1,
            "{v:?}"
        );
        let logged = s.log.entries.iter().filter(|e| e.0 == WARNING).count();
        match v {
            V::Two => assert_eq!(logged, 1, "FMI 2.0: the warning with logging off"),
            V::Three => assert_eq!(logged, 0, "FMI 3.0: nothing with logging off"),
        }
    }
}

#[test]
fn rate_dependent_viscosity_through_both_versions() {
    // rateDependentViscosity (Boolean), halfViscosityStrainRate, viscosityRateExponent.
    const RATE: u32 = vr::RATE_DEPENDENT_VISCOSITY;
    const HALF_RATE: u32 = vr::HALF_VISCOSITY_STRAIN_RATE;
    const EXPONENT: u32 = vr::VISCOSITY_RATE_EXPONENT;
    for v in [V::Two, V::Three] {
        let (fr, fi) = match v {
            V::Two => ("fmi2SetReal", "fmi2SetInteger"),
            V::Three => ("fmi3SetFloat64", "fmi3SetInt32"),
        };
        let mut s = Slave::new(v);
        assert_eq!(s.set(EXPONENT, 0.95), ERROR);
        assert_eq!(
            s.last(),
            format!(
                "{fr}: viscosityRateExponent must be between 0.05 and 0.9 (the dashpot's stress \
                 must grow without bound with its strain rate), got 0.95"
            )
        );
        // An error leaves the instance in the error state: a fresh one for each refusal.
        let mut s = Slave::new(v);
        assert_eq!(s.set(HALF_RATE, 0.0), ERROR);
        assert_eq!(
            s.last(),
            format!("{fr}: halfViscosityStrainRate must be between 1e-6 and 1e15 1/s, got 0")
        );
        let mut s = Slave::new(v);
        // A Boolean is not set as an integer.
        assert_eq!(s.set_int(RATE, 1), ERROR);
        assert!(s.last().starts_with(fi), "{}", s.last());
        let mut s = Slave::new(v);
        assert_eq!(s.set_bool(RATE, true), OK);
        assert_eq!(s.set(HALF_RATE, 1.0), OK);
        assert_eq!(s.set(EXPONENT, 0.8), OK);
        s.init();
        assert_eq!(s.get(EXPONENT), 0.8);
        assert_eq!(s.exit_init(), OK, "{}", s.last());
        let p = RodParams {
            rate_dependent_viscosity: true,
            half_viscosity_strain_rate: 1.0,
            viscosity_rate_exponent: 0.8,
            ..RodParams::default()
        };
        let mut rod = Rod::new(p).unwrap();
        let linear = {
            let mut r = Rod::new(RodParams::default()).unwrap();
            for k in 0..100 {
                r.set_input(ramp(f64::from(k) * 1e-3), 0.0).unwrap();
                r.advance(1e-3).unwrap();
            }
            r.outputs().head_acceleration
        };
        for k in 0..100 {
            let u = ramp(f64::from(k) * 1e-3);
            s.set(BASE, u);
            rod.set_input(u, 0.0).unwrap();
            assert_eq!(s.step(1e-3), OK, "{}", s.last());
            rod.advance(1e-3).unwrap();
            assert_eq!(
                s.get(HEAD_ACC).to_bits(),
                rod.outputs().head_acceleration.to_bits()
            );
            assert_eq!(
                s.stress().map(f64::to_bits),
                rod.outputs().stress.map(f64::to_bits)
            );
        }
        assert!((s.get(HEAD_ACC) - linear).abs() > 0.1, "the law must show");
        // The standard linear solid's arm has it too, the same bits as the core's.
        let mut t = Slave::new(v);
        assert_eq!(t.set_bool(RATE, true), OK);
        assert_eq!(t.set_int(MATERIAL, 3), OK);
        t.init();
        assert_eq!(t.exit_init(), OK, "{}", t.last());
        let mut sls = Rod::new(RodParams {
            rate_dependent_viscosity: true,
            material: Material::StandardLinearSolid,
            ..RodParams::default()
        })
        .unwrap();
        for k in 0..100 {
            let u = ramp(f64::from(k) * 1e-3);
            t.set(BASE, u);
            sls.set_input(u, 0.0).unwrap();
            assert_eq!(t.step(1e-3), OK, "{}", t.last());
            sls.advance(1e-3).unwrap();
            assert_eq!(
                t.get(HEAD_ACC).to_bits(),
                sls.outputs().head_acceleration.to_bits()
            );
            assert_eq!(
                t.stress().map(f64::to_bits),
                sls.outputs().stress.map(f64::to_bits)
            );
        }
        // The elastic rod has no dashpot: refused at initialization.
        let mut e = Slave::new(v);
        assert_eq!(e.set_bool(RATE, true), OK);
        assert_eq!(e.set_int(MATERIAL, 1), OK);
        e.init();
        assert_eq!(e.exit_init(), ERROR);
        assert!(e.last().contains("needs a dashpot"), "{}", e.last());
    }
}

#[test]
fn the_resolution_warning_follows_the_smallest_effective_relaxation_time() {
    // rateDependentViscosity with halfViscosityStrainRate 1e-3 /s and exponent 0.9: at rest the
    // relaxation time is the linear 84 ms (resolved by 10 cells' 3 ms step), but under a 10 g
    // ramp the tangent viscosity falls by orders of magnitude: a step warns, naming the law.
    for v in [V::Two, V::Three] {
        let mut s = Slave::new(v);
        logging_on(&s, v);
        assert_eq!(s.set_bool(vr::RATE_DEPENDENT_VISCOSITY, true), OK);
        assert_eq!(s.set(vr::HALF_VISCOSITY_STRAIN_RATE, 1e-3), OK);
        assert_eq!(s.set(vr::VISCOSITY_RATE_EXPONENT, 0.9), OK);
        assert_eq!(s.set_int(CELLS, 10), OK);
        s.init();
        assert_eq!(s.exit_init(), OK, "{}", s.last());
        let mut warned = None;
        for k in 0..100 {
            s.set(BASE, 10.0 * G * (f64::from(k) * 1e-3 / 0.02).min(1.0));
            if s.step(1e-3) == WARNING && s.last().contains("relaxation") {
                warned = Some(k);
                break;
            }
        }
        assert!(warned.is_some(), "no resolution warning");
        assert!(s.last().contains("rate-dependent dashpot"), "{}", s.last());
        assert!(s.get_bool(vr::RELAXATION_UNRESOLVED));
        // The same in the standard linear solid's arm, naming the arm.
        let mut a = Slave::new(v);
        logging_on(&a, v);
        assert_eq!(a.set_bool(vr::RATE_DEPENDENT_VISCOSITY, true), OK);
        assert_eq!(a.set(vr::HALF_VISCOSITY_STRAIN_RATE, 1e-3), OK);
        assert_eq!(a.set(vr::VISCOSITY_RATE_EXPONENT, 0.9), OK);
        assert_eq!(a.set_int(CELLS, 10), OK);
        assert_eq!(a.set_int(MATERIAL, 3), OK);
        a.init();
        assert_eq!(a.exit_init(), OK, "{}", a.last());
        let mut arm_warned = false;
        for k in 0..100 {
            a.set(BASE, 10.0 * G * (f64::from(k) * 1e-3 / 0.02).min(1.0));
            if a.step(1e-3) == WARNING && a.last().contains("relaxation") {
                arm_warned = true;
                break;
            }
        }
        assert!(arm_warned, "no resolution warning for the arm");
        assert!(
            a.last().contains("arm's rate-dependent dashpot"),
            "{}",
            a.last()
        );
        // The linear dashpot under the same input stays resolved.
        let mut l = Slave::new(v);
        logging_on(&l, v);
        assert_eq!(l.set_int(CELLS, 10), OK);
        l.init();
        assert_eq!(l.exit_init(), OK);
        for k in 0..100 {
            l.set(BASE, 10.0 * G * (f64::from(k) * 1e-3 / 0.02).min(1.0));
            l.step(1e-3);
            assert!(!l.last().contains("relaxation"), "{}", l.last());
        }
        assert!(!l.get_bool(vr::RELAXATION_UNRESOLVED));
    }
}
