//! Tests of the generic layer through its C-ABI functions, with a tiny model of its own.

#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};

use crate::ffi::{self, Family, Fmi2CallbackFunctions, Fmi2LoggerFn, Fmi3LogFn};
use crate::instance::Value;
use crate::table::{allowed, is_allowed};
use crate::{
    fmi2, fmi3, Causality, Initial, Instance, Model, ModelInfo, Op, State, StepFailure, VarInfo,
    VarType, Variability, Version, PANIC_VR,
};

/// A get of `family` through the shells' shared function, with one count for both arrays.
unsafe fn get_n<V: Value>(
    version: Version,
    c: *mut c_void,
    family: &Family,
    vr: *const u32,
    values: *mut V,
    n: usize,
) -> c_int {
    unsafe { ffi::get_values::<M>(c, version, family, vr, n, values, n) }
}

/// A set of `family` through the shells' shared function, with one count for both arrays.
unsafe fn set_n<V: Value>(
    version: Version,
    c: *mut c_void,
    family: &Family,
    vr: *const u32,
    values: *const V,
    n: usize,
) -> c_int {
    unsafe { ffi::set_values::<M>(c, version, family, vr, n, values, n) }
}

const TOKEN: &str = "{11111111-2222-3333-4444-555555555555}";

const fn var(
    value_reference: u32,
    name: &'static str,
    ty: VarType,
    causality: Causality,
    variability: Variability,
    initial: Initial,
    len: usize,
) -> VarInfo {
    VarInfo {
        value_reference,
        name,
        ty,
        causality,
        variability,
        initial,
        len,
        is_array: len > 1,
    }
}

use Causality as C;
use Initial as In;
use VarType as T;
use Variability as Va;

const VARS: &[VarInfo] = &[
    var(
        0,
        "time",
        T::Float64,
        C::Independent,
        Va::Continuous,
        In::None,
        1,
    ),
    var(1, "u", T::Float64, C::Input, Va::Continuous, In::Exact, 1),
    var(2, "k", T::Float64, C::Parameter, Va::Fixed, In::Exact, 1),
    var(
        3,
        "gain",
        T::Float64,
        C::Parameter,
        Va::Tunable,
        In::Exact,
        1,
    ),
    var(4, "n", T::Int32, C::Parameter, Va::Fixed, In::Exact, 1),
    var(
        5,
        "mode",
        T::Enumeration,
        C::Parameter,
        Va::Fixed,
        In::Exact,
        1,
    ),
    var(
        6,
        "y",
        T::Float64,
        C::Output,
        Va::Continuous,
        In::Calculated,
        1,
    ),
    var(
        7,
        "twiceK",
        T::Float64,
        C::CalculatedParameter,
        Va::Fixed,
        In::Calculated,
        1,
    ),
    var(
        10,
        "arr",
        T::Float64,
        C::Output,
        Va::Continuous,
        In::Calculated,
        3,
    ),
];

const U: u32 = 1;
const K: u32 = 2;
const GAIN: u32 = 3;
const N: u32 = 4;
const MODE: u32 = 5;
const Y: u32 = 6;
const TWICE_K: u32 = 7;
const ARR: u32 = 10;

/// y' = gain * k * u(t), u(t) = u + du (t - t0); arr = [y, 2y, 3y].
#[derive(Debug, Clone, PartialEq)]
struct TestModel {
    u: f64,
    du: f64,
    k: f64,
    gain: f64,
    n: i64,
    mode: i64,
    y: f64,
    t: f64,
    initialized: bool,
    warned: bool,
}

impl Model for TestModel {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Test",
        instantiation_token: TOKEN,
        variables: VARS,
        log_categories: &[
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logCalls",
        ],
        max_output_derivative_order: 1,
        fmi2_can_interpolate_inputs: true,
        can_get_and_set_state: true,
        can_serialize_state: true,
    };

    fn instantiate() -> Self {
        TestModel {
            u: 0.0,
            du: 0.0,
            k: 1.0,
            gain: 1.0,
            n: 3,
            mode: 1,
            y: 0.0,
            t: 0.0,
            initialized: false,
            warned: false,
        }
    }

    fn get_f64(&self, vr: u32, out: &mut [f64]) -> Result<(), String> {
        match vr {
            U => out[0] = self.u,
            K => out[0] = self.k,
            GAIN => out[0] = self.gain,
            Y => out[0] = self.y,
            TWICE_K => out[0] = 2.0 * self.k,
            ARR => out.copy_from_slice(&[self.y, 2.0 * self.y, 3.0 * self.y]),
            _ => return Err(format!("bad vr {vr}")),
        }
        Ok(())
    }

    fn set_f64(&mut self, vr: u32, values: &[f64]) -> Result<(), String> {
        let v = values[0];
        match vr {
            U => {
                self.u = v;
                self.du = 0.0;
            }
            K if v <= 0.0 => return Err(format!("k must be > 0, got {v}")),
            K => self.k = v,
            GAIN => self.gain = v,
            _ => return Err(format!("bad vr {vr}")),
        }
        Ok(())
    }

    fn get_int(&self, vr: u32, out: &mut [i64]) -> Result<(), String> {
        match vr {
            N => out[0] = self.n,
            MODE => out[0] = self.mode,
            _ => return Err(format!("bad vr {vr}")),
        }
        Ok(())
    }

    fn set_int(&mut self, vr: u32, values: &[i64]) -> Result<(), String> {
        match vr {
            N => self.n = values[0],
            MODE if !(1..=2).contains(&values[0]) => {
                return Err(format!("mode must be 1 or 2, got {}", values[0]))
            }
            MODE => self.mode = values[0],
            _ => return Err(format!("bad vr {vr}")),
        }
        Ok(())
    }

    fn set_input_derivative(&mut self, vr: u32, d: f64) -> Result<(), String> {
        assert_eq!(vr, U);
        self.du = d;
        Ok(())
    }

    fn get_output_derivative(&self, vr: u32, out: &mut [f64]) -> Result<(), String> {
        let r = self.gain * self.k * self.u;
        match vr {
            Y => out[0] = r,
            ARR => out.copy_from_slice(&[r, 2.0 * r, 3.0 * r]),
            _ => return Err(format!("bad vr {vr}")),
        }
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        if self.n < 1 {
            return Err(format!("n must be >= 1, got {}", self.n));
        }
        self.initialized = true;
        Ok(())
    }

    fn step(&mut self, h: f64) -> Result<(), StepFailure> {
        if h > 1e6 {
            return Err(StepFailure::Error("step too long".into()));
        }
        let y = self.y + self.gain * self.k * (self.u * h + 0.5 * self.du * h * h);
        if !y.is_finite() {
            return Err(StepFailure::Discard("y would be non-finite".into()));
        }
        self.u += self.du * h;
        self.y = y;
        self.t += h;
        Ok(())
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn validity_warning(&mut self) -> Option<String> {
        if self.y > 100.0 && !self.warned {
            self.warned = true;
            return Some(format!("y = {} is above 100", self.y));
        }
        None
    }

    fn encode_state(&self, out: &mut Vec<u8>) {
        for x in [
            self.u,
            self.du,
            self.k,
            self.gain,
            self.n as f64,
            self.mode as f64,
            self.y,
            self.t,
            f64::from(u8::from(self.initialized)),
        ] {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }

    fn decode_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        if bytes.len() != 9 * 8 {
            return Err(format!("test state has {} bytes, expected 72", bytes.len()));
        }
        let f = |i: usize| {
            let mut a = [0u8; 8];
            a.copy_from_slice(&bytes[8 * i..8 * i + 8]);
            f64::from_le_bytes(a)
        };
        self.u = f(0);
        self.du = f(1);
        self.k = f(2);
        self.gain = f(3);
        self.n = f(4) as i64;
        self.mode = f(5) as i64;
        self.y = f(6);
        self.t = f(7);
        self.initialized = f(8) != 0.0;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// A minimal host: collects log messages through the environment pointer.

#[derive(Default, Debug)]
struct Log {
    entries: Vec<(c_int, String, String)>,
    formats_ok: bool,
}

unsafe extern "C" fn fmi2_logger(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &mut *(env as *mut Log) };
    let format = unsafe { CStr::from_ptr(format) }
        .to_string_lossy()
        .into_owned();
    log.formats_ok = format == "%s" && (log.entries.is_empty() || log.formats_ok);
    let cat = unsafe { CStr::from_ptr(category) }
        .to_string_lossy()
        .into_owned();
    let msg = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    log.entries.push((status, cat, msg));
}

unsafe extern "C" fn fmi3_logger(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let log = unsafe { &mut *(env as *mut Log) };
    let cat = unsafe { CStr::from_ptr(category) }
        .to_string_lossy()
        .into_owned();
    let msg = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    log.entries.push((status, cat, msg));
}

fn fmi2_logger_fn() -> Fmi2LoggerFn {
    // SAFETY (test host): on x86_64 System V a variadic call passes the fixed and the first
    // variadic argument in the same registers as this six-argument function receives them; the
    // FMU always calls with exactly one variadic argument (the "%s" message).
    unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(
                *mut c_void,
                *const c_char,
                c_int,
                *const c_char,
                *const c_char,
                *const c_char,
            ),
            Fmi2LoggerFn,
        >(fmi2_logger)
    }
}

const OK: c_int = 0;
const WARNING: c_int = 1;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

type M = TestModel;
type Action = Box<dyn Fn(&mut Fmu) -> c_int>;

/// An instance plus its host log; freed on drop.
struct Fmu {
    version: Version,
    c: *mut c_void,
    log: Box<Log>,
}

impl Fmu {
    fn new(version: Version) -> Fmu {
        Self::try_new(version, TOKEN, true).unwrap()
    }

    fn try_new(version: Version, token: &str, logging: bool) -> Result<Fmu, Box<Log>> {
        let mut log = Box::<Log>::default();
        let env = &mut *log as *mut Log as *mut c_void;
        let name = CString::new("inst").unwrap();
        let token = CString::new(token).unwrap();
        let c = unsafe {
            match version {
                Version::Fmi2 => {
                    let cb = Fmi2CallbackFunctions {
                        logger: Some(fmi2_logger_fn()),
                        allocate_memory: None,
                        free_memory: None,
                        step_finished: None,
                        component_environment: env,
                    };
                    fmi2::instantiate::<M>(
                        name.as_ptr(),
                        fmi2::FMI2_COSIMULATION,
                        token.as_ptr(),
                        null(),
                        &cb,
                        0,
                        c_int::from(logging),
                    )
                }
                Version::Fmi3 => fmi3::instantiate_co_simulation::<M>(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    0,
                    u8::from(logging),
                    0,
                    0,
                    null(),
                    0,
                    env,
                    Some(fmi3_logger as Fmi3LogFn),
                    null(),
                ),
            }
        };
        if c.is_null() {
            Err(log)
        } else {
            Ok(Fmu { version, c, log })
        }
    }

    /// Looks at the instance through its handle.
    fn inspect<R>(&self, look: impl FnOnce(&Instance<M>) -> R) -> R {
        crate::ffi::inspect::<M, R>(self.c, look).expect("a live instance")
    }

    fn state(&self) -> State {
        self.inspect(|i| i.state())
    }

    fn last(&self) -> String {
        self.inspect(|i| i.last_message().to_string())
    }

    fn enter_init(&mut self) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::enter_initialization_mode::<M>(self.c),
                Version::Fmi3 => fmi3::enter_initialization_mode::<M>(self.c, 0, 0.0, 0.0, 0, 0.0),
            }
        }
    }
    fn exit_init(&mut self) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::exit_initialization_mode::<M>(self.c),
                Version::Fmi3 => fmi3::exit_initialization_mode::<M>(self.c),
            }
        }
    }
    fn terminate(&mut self) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::terminate::<M>(self.c),
                Version::Fmi3 => fmi3::terminate::<M>(self.c),
            }
        }
    }
    fn reset(&mut self) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::reset::<M>(self.c),
                Version::Fmi3 => fmi3::reset::<M>(self.c),
            }
        }
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => set_n(
                    fmi2::V,
                    self.c,
                    &fmi2::REAL,
                    vrs.as_ptr(),
                    values.as_ptr(),
                    vrs.len(),
                ),
                Version::Fmi3 => fmi3::set_values::<M>(
                    self.c,
                    fmi3::V,
                    &fmi3::FLOAT64,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                ),
            }
        }
    }
    fn get_real(&mut self, vrs: &[u32], n: usize) -> (c_int, Vec<f64>) {
        let mut out = vec![f64::NAN; n];
        let s = unsafe {
            match self.version {
                Version::Fmi2 => get_n(
                    fmi2::V,
                    self.c,
                    &fmi2::REAL,
                    vrs.as_ptr(),
                    out.as_mut_ptr(),
                    vrs.len(),
                ),
                Version::Fmi3 => fmi3::get_values::<M>(
                    self.c,
                    fmi3::V,
                    &fmi3::FLOAT64,
                    vrs.as_ptr(),
                    vrs.len(),
                    out.as_mut_ptr(),
                    n,
                ),
            }
        };
        (s, out)
    }
    fn set_int(&mut self, vrs: &[u32], values: &[i32]) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => set_n(
                    fmi2::V,
                    self.c,
                    &fmi2::INTEGER,
                    vrs.as_ptr(),
                    values.as_ptr(),
                    vrs.len(),
                ),
                Version::Fmi3 => fmi3::set_values::<M>(
                    self.c,
                    fmi3::V,
                    &fmi3::INT32,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                ),
            }
        }
    }
    fn time(&self) -> f64 {
        self.inspect(|i| i.time())
    }
    fn step(&mut self, h: f64) -> c_int {
        let t = self.time();
        self.step_at(t, h)
    }
    fn step_at(&mut self, t: f64, h: f64) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::do_step::<M>(self.c, t, h, 1),
                Version::Fmi3 => {
                    let (mut a, mut b, mut e) = (7u8, 7u8, 7u8);
                    let mut last = f64::NAN;
                    let s = fmi3::do_step::<M>(self.c, t, h, 1, &mut a, &mut b, &mut e, &mut last);
                    if s <= DISCARD {
                        assert_eq!((a, b, e), (0, 0, 0));
                        assert_eq!(last, self.time());
                    }
                    s
                }
            }
        }
    }
    fn get_state(&mut self, state: &mut *mut c_void) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::get_fmu_state::<M>(self.c, state),
                Version::Fmi3 => fmi3::get_fmu_state::<M>(self.c, state),
            }
        }
    }
    fn set_state(&mut self, state: *mut c_void) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::set_fmu_state::<M>(self.c, state),
                Version::Fmi3 => fmi3::set_fmu_state::<M>(self.c, state),
            }
        }
    }
    fn free_state(&mut self, state: &mut *mut c_void) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::free_fmu_state::<M>(self.c, state),
                Version::Fmi3 => fmi3::free_fmu_state::<M>(self.c, state),
            }
        }
    }
    fn serialize(&mut self, state: *mut c_void) -> (c_int, Vec<u8>) {
        let mut size = 0usize;
        let s = unsafe {
            match self.version {
                Version::Fmi2 => fmi2::serialized_fmu_state_size::<M>(self.c, state, &mut size),
                Version::Fmi3 => fmi3::serialized_fmu_state_size::<M>(self.c, state, &mut size),
            }
        };
        if s != OK {
            return (s, vec![]);
        }
        let mut bytes = vec![0u8; size];
        let s = unsafe {
            match self.version {
                Version::Fmi2 => {
                    fmi2::serialize_fmu_state::<M>(self.c, state, bytes.as_mut_ptr().cast(), size)
                }
                Version::Fmi3 => {
                    fmi3::serialize_fmu_state::<M>(self.c, state, bytes.as_mut_ptr(), size)
                }
            }
        };
        (s, bytes)
    }
    fn deserialize(&mut self, bytes: &[u8], state: &mut *mut c_void) -> c_int {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::deserialize_fmu_state::<M>(
                    self.c,
                    bytes.as_ptr().cast(),
                    bytes.len(),
                    state,
                ),
                Version::Fmi3 => {
                    fmi3::deserialize_fmu_state::<M>(self.c, bytes.as_ptr(), bytes.len(), state)
                }
            }
        }
    }

    /// Drives a fresh instance into `state`.
    fn in_state(version: Version, state: State) -> Fmu {
        let mut f = Fmu::new(version);
        match state {
            State::Instantiated => {}
            State::InitializationMode => assert_eq!(f.enter_init(), OK),
            State::StepMode | State::StepFailed | State::Terminated => {
                assert_eq!(f.enter_init(), OK);
                assert_eq!(f.exit_init(), OK);
                if state == State::StepFailed {
                    assert_eq!(f.set_real(&[U, GAIN], &[f64::MAX, f64::MAX]), OK);
                    assert_eq!(f.step(1.0), DISCARD);
                }
                if state == State::Terminated {
                    assert_eq!(f.terminate(), OK);
                }
            }
            State::Error => assert_eq!(f.step_at(0.0, 1.0), ERROR),
        }
        assert_eq!(
            f.state(),
            state,
            "could not drive the instance to {state:?}"
        );
        f
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe {
            match self.version {
                Version::Fmi2 => fmi2::free_instance::<M>(self.c),
                Version::Fmi3 => fmi3::free_instance::<M>(self.c),
            }
        }
    }
}

/// A serialized state of a stepped instance, for the FMU-state rows of the table.
fn donor_state(version: Version) -> Vec<u8> {
    let mut d = Fmu::new(version);
    d.enter_init();
    d.exit_init();
    d.set_real(&[U], &[2.0]);
    assert_eq!(d.step(0.5), OK);
    let mut s = null_mut();
    assert_eq!(d.get_state(&mut s), OK);
    let (st, bytes) = d.serialize(s);
    assert_eq!(st, OK);
    assert_eq!(d.free_state(&mut s), OK);
    bytes
}

/// Calls one function of `op`'s family with valid arguments; returns (name, status).
fn call(f: &mut Fmu, op: Op, member: usize, donor: &[u8]) -> Option<(&'static str, c_int)> {
    let v = f.version;
    let c = f.c;
    let vr_y = [Y];
    let vr_u = [U];
    let mut out = [0.0f64; 4];
    let mut iout = [0i32; 4];
    let order = [1i32];
    // A state handle made from the donor's bytes (through a helper instance, so that this
    // instance's own state is not disturbed by the preparation).
    let with_donor_state = |f: &mut Fmu, g: &mut dyn FnMut(*mut c_void) -> c_int| -> c_int {
        let mut helper = Fmu::new(v);
        let mut s = null_mut();
        assert_eq!(helper.deserialize(donor, &mut s), OK);
        let r = g(s);
        let _ = f;
        assert_eq!(helper.free_state(&mut s), OK);
        r
    };
    let r = unsafe {
        match (v, op, member) {
            (Version::Fmi2, Op::SetDebugLogging, 0) => (
                "fmi2SetDebugLogging",
                fmi2::set_debug_logging::<M>(c, 1, 0, null()),
            ),
            (Version::Fmi3, Op::SetDebugLogging, 0) => (
                "fmi3SetDebugLogging",
                fmi3::set_debug_logging::<M>(c, 1, 0, null()),
            ),
            (Version::Fmi2, Op::SetupExperiment, 0) => (
                "fmi2SetupExperiment",
                fmi2::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
            ),
            (Version::Fmi2, Op::EnterInitializationMode, 0) => {
                ("fmi2EnterInitializationMode", f.enter_init())
            }
            (Version::Fmi3, Op::EnterInitializationMode, 0) => {
                ("fmi3EnterInitializationMode", f.enter_init())
            }
            (Version::Fmi2, Op::ExitInitializationMode, 0) => {
                ("fmi2ExitInitializationMode", f.exit_init())
            }
            (Version::Fmi3, Op::ExitInitializationMode, 0) => {
                ("fmi3ExitInitializationMode", f.exit_init())
            }
            (Version::Fmi2, Op::Terminate, 0) => ("fmi2Terminate", f.terminate()),
            (Version::Fmi3, Op::Terminate, 0) => ("fmi3Terminate", f.terminate()),
            (Version::Fmi2, Op::Reset, 0) => ("fmi2Reset", f.reset()),
            (Version::Fmi3, Op::Reset, 0) => ("fmi3Reset", f.reset()),
            (Version::Fmi2, Op::Get, 0) => (
                "fmi2GetReal",
                get_n(fmi2::V, c, &fmi2::REAL, vr_y.as_ptr(), out.as_mut_ptr(), 1),
            ),
            (Version::Fmi2, Op::Get, 1) => (
                "fmi2GetInteger",
                get_n(
                    fmi2::V,
                    c,
                    &fmi2::INTEGER,
                    [N].as_ptr(),
                    iout.as_mut_ptr(),
                    1,
                ),
            ),
            (Version::Fmi2, Op::Get, 2) => (
                "fmi2GetBoolean",
                fmi2::other_type::<M>(c, "fmi2GetBoolean", Op::Get, "Boolean", null(), 0, true),
            ),
            (Version::Fmi2, Op::Get, 3) => (
                "fmi2GetString",
                fmi2::other_type::<M>(c, "fmi2GetString", Op::Get, "String", null(), 0, true),
            ),
            (Version::Fmi3, Op::Get, 0) => (
                "fmi3GetFloat64",
                get_n(
                    fmi3::V,
                    c,
                    &fmi3::FLOAT64,
                    vr_y.as_ptr(),
                    out.as_mut_ptr(),
                    1,
                ),
            ),
            (Version::Fmi3, Op::Get, 1) => (
                "fmi3GetInt32",
                get_n(fmi3::V, c, &fmi3::INT32, [N].as_ptr(), iout.as_mut_ptr(), 1),
            ),
            (Version::Fmi3, Op::Get, 2) => ("fmi3GetInt64", {
                let mut x = [0i64];
                get_n(fmi3::V, c, &fmi3::INT64, [MODE].as_ptr(), x.as_mut_ptr(), 1)
            }),
            (Version::Fmi3, Op::Get, 3) => (
                "fmi3GetBoolean",
                fmi3::other_type::<M>(c, "fmi3GetBoolean", Op::Get, "Boolean", null(), 0),
            ),
            (Version::Fmi2, Op::Set, 0) => (
                "fmi2SetReal",
                set_n(fmi2::V, c, &fmi2::REAL, vr_u.as_ptr(), [1.0].as_ptr(), 1),
            ),
            (Version::Fmi2, Op::Set, 1) => (
                "fmi2SetInteger",
                set_n(fmi2::V, c, &fmi2::INTEGER, null(), null::<c_int>(), 0),
            ),
            (Version::Fmi2, Op::Set, 2) => (
                "fmi2SetBoolean",
                fmi2::other_type::<M>(c, "fmi2SetBoolean", Op::Set, "Boolean", null(), 0, true),
            ),
            (Version::Fmi2, Op::Set, 3) => (
                "fmi2SetString",
                fmi2::other_type::<M>(c, "fmi2SetString", Op::Set, "String", null(), 0, true),
            ),
            (Version::Fmi3, Op::Set, 0) => (
                "fmi3SetFloat64",
                set_n(fmi3::V, c, &fmi3::FLOAT64, vr_u.as_ptr(), [1.0].as_ptr(), 1),
            ),
            (Version::Fmi3, Op::Set, 1) => (
                "fmi3SetInt32",
                set_n(fmi3::V, c, &fmi3::INT32, null(), null::<i32>(), 0),
            ),
            (Version::Fmi3, Op::Set, 2) => (
                "fmi3SetInt64",
                set_n(fmi3::V, c, &fmi3::INT64, null(), null::<i64>(), 0),
            ),
            (Version::Fmi3, Op::Set, 3) => (
                "fmi3SetString",
                fmi3::other_type::<M>(c, "fmi3SetString", Op::Set, "String", null(), 0),
            ),
            (_, Op::GetFmuState, 0) => {
                let name = if v == Version::Fmi2 {
                    "fmi2GetFMUstate"
                } else {
                    "fmi3GetFMUState"
                };
                let mut s = null_mut();
                let r = f.get_state(&mut s);
                if !s.is_null() {
                    assert_eq!(Fmu::new(v).free_state(&mut s), OK);
                }
                (name, r)
            }
            (_, Op::SetFmuState, 0) => {
                let name = if v == Version::Fmi2 {
                    "fmi2SetFMUstate"
                } else {
                    "fmi3SetFMUState"
                };
                (name, with_donor_state(f, &mut |s| f_set_state(v, c, s)))
            }
            (_, Op::FreeFmuState, 0) => {
                let name = if v == Version::Fmi2 {
                    "fmi2FreeFMUstate"
                } else {
                    "fmi3FreeFMUState"
                };
                let mut helper = Fmu::new(v);
                let mut s = null_mut();
                assert_eq!(helper.deserialize(donor, &mut s), OK);
                let r = f.free_state(&mut s);
                if !s.is_null() {
                    assert_eq!(helper.free_state(&mut s), OK);
                }
                (name, r)
            }
            (_, Op::SerializedFmuStateSize, 0) => {
                let name = if v == Version::Fmi2 {
                    "fmi2SerializedFMUstateSize"
                } else {
                    "fmi3SerializedFMUStateSize"
                };
                (
                    name,
                    with_donor_state(f, &mut |s| {
                        let mut size = 0;
                        match v {
                            Version::Fmi2 => fmi2::serialized_fmu_state_size::<M>(c, s, &mut size),
                            Version::Fmi3 => fmi3::serialized_fmu_state_size::<M>(c, s, &mut size),
                        }
                    }),
                )
            }
            (_, Op::SerializeFmuState, 0) => {
                let name = if v == Version::Fmi2 {
                    "fmi2SerializeFMUstate"
                } else {
                    "fmi3SerializeFMUState"
                };
                (
                    name,
                    with_donor_state(f, &mut |s| {
                        let mut buf = vec![0u8; donor.len()];
                        match v {
                            Version::Fmi2 => fmi2::serialize_fmu_state::<M>(
                                c,
                                s,
                                buf.as_mut_ptr().cast(),
                                buf.len(),
                            ),
                            Version::Fmi3 => {
                                fmi3::serialize_fmu_state::<M>(c, s, buf.as_mut_ptr(), buf.len())
                            }
                        }
                    }),
                )
            }
            (_, Op::DeserializeFmuState, 0) => {
                let name = if v == Version::Fmi2 {
                    "fmi2DeSerializeFMUstate"
                } else {
                    "fmi3DeserializeFMUState"
                };
                let mut s = null_mut();
                let r = f.deserialize(donor, &mut s);
                if !s.is_null() {
                    assert_eq!(Fmu::new(v).free_state(&mut s), OK);
                }
                (name, r)
            }
            (Version::Fmi2, Op::SetInputDerivatives, 0) => (
                "fmi2SetRealInputDerivatives",
                fmi2::set_real_input_derivatives::<M>(
                    c,
                    vr_u.as_ptr(),
                    1,
                    order.as_ptr(),
                    [0.5].as_ptr(),
                ),
            ),
            (Version::Fmi2, Op::GetOutputDerivatives, 0) => (
                "fmi2GetRealOutputDerivatives",
                fmi2::get_real_output_derivatives::<M>(
                    c,
                    vr_y.as_ptr(),
                    1,
                    order.as_ptr(),
                    out.as_mut_ptr(),
                ),
            ),
            (Version::Fmi3, Op::GetOutputDerivatives, 0) => (
                "fmi3GetOutputDerivatives",
                fmi3::get_output_derivatives::<M>(
                    c,
                    vr_y.as_ptr(),
                    1,
                    order.as_ptr(),
                    out.as_mut_ptr(),
                    1,
                ),
            ),
            (Version::Fmi2, Op::DoStep, 0) => ("fmi2DoStep", f.step(0.1)),
            (Version::Fmi3, Op::DoStep, 0) => ("fmi3DoStep", f.step(0.1)),
            (Version::Fmi2, Op::CancelStep, 0) => ("fmi2CancelStep", fmi2::cancel_step::<M>(c)),
            (Version::Fmi2, Op::GetStatus, 0) => ("fmi2GetRealStatus", {
                let mut t = 0.0;
                fmi2::get_real_status::<M>(c, 2, &mut t)
            }),
            (Version::Fmi2, Op::GetStatus, 1) => ("fmi2GetBooleanStatus", {
                let mut b = 7;
                fmi2::get_boolean_status::<M>(c, 3, &mut b)
            }),
            (Version::Fmi3, Op::GetVariableDependencies, 0) => {
                ("fmi3GetNumberOfVariableDependencies", {
                    let mut n = 9usize;
                    fmi3::get_number_of_variable_dependencies::<M>(c, Y, &mut n)
                })
            }
            (Version::Fmi3, Op::GetVariableDependencies, 1) => (
                "fmi3GetVariableDependencies",
                fmi3::get_variable_dependencies::<M>(c, Y, 0),
            ),
            _ => return None,
        }
    };
    Some(r)
}

unsafe fn f_set_state(v: Version, c: *mut c_void, s: *mut c_void) -> c_int {
    unsafe {
        match v {
            Version::Fmi2 => fmi2::set_fmu_state::<M>(c, s),
            Version::Fmi3 => fmi3::set_fmu_state::<M>(c, s),
        }
    }
}

/// Every function of every family in every state, against the table: legal calls succeed,
/// the others return Error naming the function and the state, and leave the instance in Error.
#[test]
fn state_table_every_function_every_state() {
    for version in [Version::Fmi2, Version::Fmi3] {
        let donor = donor_state(version);
        let mut checked = 0;
        for &state in State::of(version) {
            for op in Op::ALL {
                if op == Op::FreeInstance {
                    continue;
                }
                for member in 0..4 {
                    let mut f = Fmu::in_state(version, state);
                    let Some((name, status)) = call(&mut f, op, member, &donor) else {
                        if member == 0 {
                            // Ops that do not exist in this version have no legal state.
                            assert!(
                                allowed(version, op).is_empty(),
                                "{version:?} {op:?} untested"
                            );
                        }
                        break;
                    };
                    checked += 1;
                    if is_allowed(version, op, state) {
                        assert!(
                            status == OK || status == WARNING,
                            "{name} in {state:?} returned {status}: {}",
                            f.last()
                        );
                    } else {
                        assert_eq!(status, ERROR, "{name} in {state:?} was accepted");
                        let refused =
                            format!("{name}: not allowed in state {}", state.name(version));
                        if state == State::Error {
                            // It says why the instance is there and what leaves the state.
                            assert!(f.last().starts_with(&refused), "{}", f.last());
                            assert!(
                                f.last().contains("an earlier call failed ("),
                                "{}",
                                f.last()
                            );
                            assert!(f.last().ends_with(
                                "only a reset or freeing the instance leaves this state"
                            ));
                        } else {
                            assert_eq!(f.last(), refused);
                        }
                        assert_eq!(f.state(), State::Error);
                        let (_, cat, msg) = f.log.entries.last().unwrap().clone();
                        assert_eq!((cat.as_str(), msg), ("logStatusError", f.last()));
                    }
                }
            }
        }
        assert!(checked > 100, "{checked}");
    }
}

#[test]
fn table_matches_the_standard_on_key_cells() {
    use State::*;
    // FMI 2.0: values readable while the step failed and in Error (for diagnosis); DoStep only
    // in stepComplete; Terminate from stepComplete or stepFailed; Reset anywhere.
    assert!(is_allowed(Version::Fmi2, Op::Get, StepFailed));
    assert!(is_allowed(Version::Fmi2, Op::Get, Error));
    assert!(!is_allowed(Version::Fmi2, Op::Get, Instantiated));
    assert!(!is_allowed(Version::Fmi2, Op::DoStep, StepFailed));
    assert!(is_allowed(Version::Fmi2, Op::Terminate, StepFailed));
    assert!(is_allowed(Version::Fmi2, Op::SetFmuState, Error));
    assert!(!is_allowed(Version::Fmi2, Op::Set, Terminated));
    assert!(allowed(Version::Fmi2, Op::CancelStep).is_empty());
    // FMI 3.0: no getting in Instantiated, FMU states anywhere, no step after Terminate.
    assert!(!is_allowed(Version::Fmi3, Op::Get, Instantiated));
    assert!(is_allowed(Version::Fmi3, Op::SetFmuState, Error));
    assert!(!is_allowed(Version::Fmi3, Op::DoStep, Terminated));
    for s in State::ALL {
        assert!(is_allowed(Version::Fmi2, Op::Reset, s));
    }
}

#[test]
fn unsupported_functions_fail_in_every_state() {
    for version in [Version::Fmi2, Version::Fmi3] {
        for &state in State::of(version) {
            let f = Fmu::in_state(version, state);
            let s = unsafe {
                match version {
                    Version::Fmi2 => fmi2::unsupported::<M>(f.c, "fmi2SetTime", fmi2::NO_ME),
                    Version::Fmi3 => {
                        fmi3::unsupported::<M>(f.c, "fmi3EnterEventMode", fmi3::NO_EVENTS)
                    }
                }
            };
            assert_eq!(s, ERROR);
            assert!(
                f.last().contains("not supported by this FMU"),
                "{}",
                f.last()
            );
        }
    }
    // Other interface types: NULL, with a message.
    let mut log = Log::default();
    let env = &mut log as *mut Log as *mut c_void;
    let h = fmi3::instantiate_unsupported(
        "fmi3InstantiateModelExchange",
        "Model Exchange",
        env,
        Some(fmi3_logger),
    );
    assert!(h.is_null());
    assert!(log.entries[0].2.contains("Model Exchange is not supported"));
}

#[test]
fn null_instance_is_an_error_without_callback() {
    unsafe {
        assert_eq!(fmi2::do_step::<M>(null_mut(), 0.0, 1.0, 1), ERROR);
        assert_eq!(
            get_n(
                fmi2::V,
                null_mut(),
                &fmi2::REAL,
                null(),
                null_mut::<f64>(),
                0
            ),
            ERROR
        );
        assert_eq!(fmi3::reset::<M>(null_mut()), ERROR);
        fmi2::free_instance::<M>(null_mut());
        fmi3::free_instance::<M>(null_mut());
    }
}

#[test]
fn wrong_token_logs_and_returns_null() {
    for version in [Version::Fmi2, Version::Fmi3] {
        // Logging off: the reason is still reported.
        let log = Fmu::try_new(version, "{wrong}", false).err().unwrap();
        let (status, cat, msg) = &log.entries[0];
        assert_eq!((*status, cat.as_str()), (ERROR, "logStatusError"));
        assert!(
            msg.contains("\"{wrong}\" does not match this FMU's {11111111-"),
            "{msg}"
        );
    }
}

#[test]
fn fmi2_logger_gets_environment_and_a_percent_s_format() {
    let mut f = Fmu::new(Version::Fmi2);
    // A '%' in a message must never be read as a format.
    assert_eq!(f.set_real(&[99], &[1.0]), ERROR);
    assert!(f.log.formats_ok);
    assert_eq!(
        f.log.entries.last().unwrap().2,
        "fmi2SetReal: unknown value reference 99"
    );
}

#[test]
fn argument_checks_name_function_and_variable() {
    for version in [Version::Fmi2, Version::Fmi3] {
        let (sr, gr, si) = match version {
            Version::Fmi2 => ("fmi2SetReal", "fmi2GetReal", "fmi2SetInteger"),
            Version::Fmi3 => ("fmi3SetFloat64", "fmi3GetFloat64", "fmi3SetInt32"),
        };
        let real = if version == Version::Fmi2 {
            "Real"
        } else {
            "Float64"
        };
        let int = if version == Version::Fmi2 {
            "Integer"
        } else {
            "Int32"
        };
        let step_mode = State::StepMode.name(version);
        let cases: Vec<(Action, String)> = vec![
            (
                Box::new(|f| f.set_real(&[42], &[1.0])),
                format!("{sr}: unknown value reference 42"),
            ),
            (
                Box::new(|f| f.set_real(&[Y], &[1.0])),
                format!("{sr}: cannot set output y"),
            ),
            (
                Box::new(|f| f.set_real(&[TWICE_K], &[1.0])),
                format!("{sr}: cannot set calculated parameter twiceK"),
            ),
            (
                Box::new(|f| f.set_real(&[0], &[1.0])),
                if version == Version::Fmi2 {
                    format!("{sr}: unknown value reference 0")
                } else {
                    format!("{sr}: cannot set independent variable time")
                },
            ),
            (
                Box::new(|f| f.set_real(&[K], &[2.0])),
                format!(
                    "{sr}: cannot set fixed parameter k after initialization (state {step_mode})"
                ),
            ),
            (
                Box::new(|f| f.set_real(&[N], &[2.0])),
                format!("{sr}: variable n (value reference 4) is of type {int}, not {real}"),
            ),
            (
                Box::new(|f| f.set_int(&[N], &[2])),
                format!(
                    "{si}: cannot set fixed parameter n after initialization (state {step_mode})"
                ),
            ),
            (
                Box::new(|f| f.step(0.0)),
                format!(
                    "{}: communicationStepSize must be > 0, got 0",
                    if version == Version::Fmi2 {
                        "fmi2DoStep"
                    } else {
                        "fmi3DoStep"
                    }
                ),
            ),
            (
                Box::new(|f| f.step(-1.0)),
                format!(
                    "{}: communicationStepSize must be > 0, got -1",
                    if version == Version::Fmi2 {
                        "fmi2DoStep"
                    } else {
                        "fmi3DoStep"
                    }
                ),
            ),
            (
                Box::new(|f| f.step_at(0.5, 0.1)),
                format!(
                    "{}: currentCommunicationPoint = 0.5 does not match the FMU's time 0",
                    if version == Version::Fmi2 {
                        "fmi2DoStep"
                    } else {
                        "fmi3DoStep"
                    }
                ),
            ),
            (
                Box::new(move |f| unsafe {
                    match f.version {
                        Version::Fmi2 => {
                            get_n(fmi2::V, f.c, &fmi2::REAL, null(), [0.0; 2].as_mut_ptr(), 2)
                        }
                        Version::Fmi3 => get_n(
                            fmi3::V,
                            f.c,
                            &fmi3::FLOAT64,
                            null(),
                            [0.0; 2].as_mut_ptr(),
                            2,
                        ),
                    }
                }),
                format!(
                    "{gr}: argument {} is NULL but its count is 2",
                    if version == Version::Fmi2 {
                        "vr"
                    } else {
                        "valueReferences"
                    }
                ),
            ),
            (
                Box::new(move |f| unsafe {
                    match f.version {
                        Version::Fmi2 => get_n(
                            fmi2::V,
                            f.c,
                            &fmi2::REAL,
                            [Y].as_ptr(),
                            null_mut::<f64>(),
                            1,
                        ),
                        Version::Fmi3 => get_n(
                            fmi3::V,
                            f.c,
                            &fmi3::FLOAT64,
                            [Y].as_ptr(),
                            null_mut::<f64>(),
                            1,
                        ),
                    }
                }),
                format!(
                    "{gr}: argument {} is NULL but its count is 1",
                    if version == Version::Fmi2 {
                        "value"
                    } else {
                        "values"
                    }
                ),
            ),
        ];
        for (action, expected) in cases {
            let mut f = Fmu::in_state(version, State::StepMode);
            assert_eq!(action(&mut f), ERROR, "{expected}");
            assert_eq!(f.last(), expected);
            assert_eq!(f.state(), State::Error);
        }
    }
}

#[test]
fn fmi3_counts_values_of_arrays() {
    let mut f = Fmu::in_state(Version::Fmi3, State::StepMode);
    f.set_real(&[U], &[1.0]);
    assert_eq!(f.step(1.0), OK);
    // The array has 3 values: nValues 4 for [y, arr] is right, 2 is wrong.
    let (s, v) = f.get_real(&[Y, ARR], 4);
    assert_eq!((s, v), (OK, vec![1.0, 1.0, 2.0, 3.0]));
    let (s, _) = f.get_real(&[0], 1);
    assert_eq!(s, OK);
    let (s, _) = f.get_real(&[Y, ARR], 2);
    assert_eq!(s, ERROR);
    assert_eq!(
        f.last(),
        "fmi3GetFloat64: nValues = 2 does not match the 4 values of the given variables"
    );
}

#[test]
fn fmi2_spreads_arrays_over_value_references() {
    let mut f = Fmu::in_state(Version::Fmi2, State::StepMode);
    f.set_real(&[U], &[1.0]);
    assert_eq!(f.step(1.0), OK);
    let (s, v) = f.get_real(&[ARR + 2, ARR, ARR + 1, Y], 4);
    assert_eq!((s, v), (OK, vec![3.0, 1.0, 2.0, 1.0]));
    let (s, _) = f.get_real(&[ARR + 3], 1);
    assert_eq!(s, ERROR);
    assert_eq!(f.last(), "fmi2GetReal: unknown value reference 13");
    // FMI 2.0 has no independent variable.
    let mut f = Fmu::in_state(Version::Fmi2, State::StepMode);
    assert_eq!(f.get_real(&[0], 1).0, ERROR);
}

#[test]
fn non_finite_values_are_discarded_and_not_taken() {
    for version in [Version::Fmi2, Version::Fmi3] {
        let sr = if version == Version::Fmi2 {
            "fmi2SetReal"
        } else {
            "fmi3SetFloat64"
        };
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut f = Fmu::in_state(version, State::InitializationMode);
            assert_eq!(f.set_real(&[U, GAIN], &[3.0, 4.0]), OK);
            assert_eq!(f.set_real(&[U, GAIN], &[5.0, bad]), DISCARD);
            assert_eq!(
                f.last(),
                format!("{sr}: refused the non-finite value {bad} for gain; nothing was set, the previous values are kept")
            );
            assert_eq!(f.get_real(&[U, GAIN], 2), (OK, vec![3.0, 4.0]));
            assert_eq!(f.state(), State::InitializationMode);
        }
    }
}

#[test]
fn model_range_errors_are_reported() {
    let mut f = Fmu::in_state(Version::Fmi2, State::Instantiated);
    assert_eq!(f.set_real(&[K], &[-1.0]), ERROR);
    assert_eq!(f.last(), "fmi2SetReal: k must be > 0, got -1");
    let mut f = Fmu::in_state(Version::Fmi3, State::InitializationMode);
    assert_eq!(f.set_int(&[N], &[0]), OK);
    assert_eq!(f.exit_init(), ERROR);
    assert_eq!(
        f.last(),
        "fmi3ExitInitializationMode: n must be >= 1, got 0"
    );
}

#[test]
fn discarded_step_keeps_the_state_and_restore_recovers() {
    for version in [Version::Fmi2, Version::Fmi3] {
        let mut f = Fmu::in_state(version, State::StepMode);
        f.set_real(&[U], &[1.0]);
        assert_eq!(f.step(0.5), OK);
        let mut saved = null_mut();
        assert_eq!(f.get_state(&mut saved), OK);
        let before = f.get_real(&[Y], 1);
        assert_eq!(f.set_real(&[GAIN], &[f64::MAX]), OK);
        assert_eq!(f.set_real(&[U], &[f64::MAX]), OK);
        assert_eq!(f.step(1.0), DISCARD);
        assert!(
            f.last()
                .contains("discarded: y would be non-finite; the state is kept at t = 0.5"),
            "{}",
            f.last()
        );
        assert_eq!(f.time(), 0.5);
        assert_eq!(f.get_real(&[Y], 1), before);
        match version {
            Version::Fmi2 => {
                assert_eq!(f.state(), State::StepFailed);
                let mut t = 0.0;
                assert_eq!(unsafe { fmi2::get_real_status::<M>(f.c, 2, &mut t) }, OK);
                assert_eq!(t, 0.5);
                assert_eq!(f.set_state(saved), OK);
                assert_eq!(f.state(), State::StepMode);
            }
            Version::Fmi3 => {
                assert_eq!(f.state(), State::StepMode);
                assert_eq!(f.set_real(&[GAIN, U], &[1.0, 1.0]), OK);
            }
        }
        assert_eq!(f.step(0.5), OK);
        assert_eq!(f.get_real(&[Y], 1), (OK, vec![1.0]));
        assert_eq!(f.free_state(&mut saved), OK);
        assert!(saved.is_null());
    }
}

#[test]
fn fmu_state_round_trip_is_bit_identical_and_crosses_instances() {
    for version in [Version::Fmi2, Version::Fmi3] {
        let mut a = Fmu::in_state(version, State::StepMode);
        a.set_real(&[U], &[0.3]);
        a.step(0.1);
        let mut s = null_mut();
        assert_eq!(a.get_state(&mut s), OK);
        let run = |f: &mut Fmu| -> Vec<u64> {
            let mut r = vec![];
            for i in 0..5 {
                f.set_real(&[U], &[0.1 * f64::from(i)]);
                f.step(0.0123);
                r.push(f.get_real(&[Y], 1).1[0].to_bits());
            }
            r
        };
        let first = run(&mut a);
        assert_eq!(a.set_state(s), OK);
        assert_eq!(run(&mut a), first);
        // Serialized, restored in a fresh instance (as another process would).
        let (st, bytes) = a.serialize(s);
        assert_eq!(st, OK);
        let mut b = Fmu::new(version);
        let mut s2 = null_mut();
        assert_eq!(b.deserialize(&bytes, &mut s2), OK);
        assert_eq!(b.set_state(s2), OK);
        assert_eq!(b.state(), State::StepMode);
        assert_eq!(run(&mut b), first);
        // Overwriting an existing state handle.
        assert_eq!(b.get_state(&mut s2), OK);
        assert_eq!(b.serialize(s2).1.len(), bytes.len());
        assert_eq!(b.free_state(&mut s2), OK);
        assert_eq!(a.free_state(&mut s), OK);
    }
}

#[test]
fn corrupted_truncated_or_foreign_states_are_refused() {
    for version in [Version::Fmi2, Version::Fmi3] {
        let bytes = donor_state(version);
        let mut bad_inputs: Vec<(Vec<u8>, &str)> = vec![
            (bytes[..bytes.len() - 1].to_vec(), "checksum"),
            (bytes[..10].to_vec(), "truncated"),
            (vec![], "truncated"),
            (
                b"not a state at all, just bytes....................................".to_vec(),
                "bad magic",
            ),
        ];
        let mut flipped = bytes.clone();
        flipped[bytes.len() / 2] ^= 0x10;
        bad_inputs.push((flipped, "checksum"));
        for (input, why) in bad_inputs {
            let mut f = Fmu::in_state(version, State::StepMode);
            let mut s = null_mut();
            assert_eq!(f.deserialize(&input, &mut s), ERROR);
            assert!(s.is_null());
            assert!(f.last().contains(why), "{why}: {}", f.last());
        }
        // A foreign handle is refused without being dereferenced as a state.
        let mut f = Fmu::in_state(version, State::StepMode);
        let mut junk = [0u64; 8];
        assert_eq!(f.set_state(junk.as_mut_ptr().cast()), ERROR);
        assert!(f.last().contains("not an FMU state of this FMU"));
    }
}

#[test]
fn panics_never_cross_the_boundary() {
    for version in [Version::Fmi2, Version::Fmi3] {
        let mut f = Fmu::in_state(version, State::StepMode);
        assert_eq!(f.set_real(&[PANIC_VR], &[1.0]), ERROR);
        assert!(
            f.last()
                .contains("internal error (panic: injected panic (value reference 3735928559))"),
            "{}",
            f.last()
        );
        assert_eq!(f.state(), State::Error);
        // Reset is allowed in Error and gives a working instance again.
        assert_eq!(f.reset(), OK);
        assert_eq!(f.enter_init(), OK);
        assert_eq!(f.exit_init(), OK);
        assert_eq!(f.step(0.1), OK);
    }
}

#[test]
fn reset_returns_to_the_instantiated_start_values() {
    let mut f = Fmu::in_state(Version::Fmi3, State::InitializationMode);
    f.set_real(&[K, U], &[5.0, 2.0]);
    f.exit_init();
    f.step(1.0);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.state(), State::Instantiated);
    assert_eq!(f.time(), 0.0);
    assert!(f.inspect(|i| i.model() == &TestModel::instantiate()));
}

#[test]
fn validity_warning_is_logged_once() {
    let mut f = Fmu::in_state(Version::Fmi2, State::StepMode);
    f.set_real(&[U], &[60.0]);
    assert_eq!(f.step(1.0), OK);
    assert_eq!(f.step(1.0), WARNING);
    assert_eq!(f.last(), "fmi2DoStep: y = 120 is above 100");
    assert_eq!(f.step(1.0), OK);
    let warnings = f.log.entries.iter().filter(|e| e.0 == WARNING).count();
    assert_eq!(warnings, 1);
}

#[test]
fn debug_logging_filters_everything_but_errors() {
    let mut f = Fmu::in_state(Version::Fmi3, State::StepMode);
    let cats = [CString::new("logStatusError").unwrap()];
    let ptrs = [cats[0].as_ptr()];
    assert_eq!(
        unsafe { fmi3::set_debug_logging::<M>(f.c, 1, 1, ptrs.as_ptr()) },
        OK
    );
    let n = f.log.entries.len();
    f.set_real(&[U], &[60.0]);
    f.step(1.0);
    assert_eq!(f.step(1.0), WARNING);
    assert_eq!(
        f.log.entries.len(),
        n,
        "warnings and call traces are filtered out"
    );
    assert_eq!(
        unsafe { fmi3::set_debug_logging::<M>(f.c, 0, 0, null()) },
        OK
    );
    assert_eq!(f.set_real(&[77], &[1.0]), ERROR);
    assert_eq!(f.log.entries.len(), n + 1, "errors are always reported");
    let mut d = Fmu::in_state(Version::Fmi3, State::StepMode);
    assert_eq!(
        unsafe { fmi3::set_debug_logging::<M>(d.c, 0, 0, null()) },
        OK
    );
    let before = d.log.entries.len();
    assert_eq!(d.set_real(&[U], &[f64::NAN]), DISCARD);
    assert_eq!(d.log.entries.len(), before + 1, "so are refused values");
    let unknown = [CString::new("logNothing").unwrap()];
    let p = [unknown[0].as_ptr()];
    let g = Fmu::in_state(Version::Fmi3, State::StepMode);
    assert_eq!(
        unsafe { fmi3::set_debug_logging::<M>(g.c, 1, 1, p.as_ptr()) },
        ERROR
    );
    assert!(g
        .last()
        .starts_with("fmi3SetDebugLogging: unknown log category \"logNothing\""));
}

#[test]
fn communication_point_tolerance_accepts_host_rounding() {
    // A host that counts integer nanoseconds, as libcosim does.
    let mut f = Fmu::in_state(Version::Fmi2, State::StepMode);
    let step_ns: u64 = 1_234_567;
    for k in 0..1000u64 {
        let t = (k * step_ns) as f64 * 1e-9;
        let h = step_ns as f64 * 1e-9;
        assert_eq!(f.step_at(t, h), OK, "step {k}");
    }
}

#[test]
fn stop_time_is_enforced() {
    let mut f = Fmu::new(Version::Fmi2);
    assert_eq!(
        unsafe { fmi2::setup_experiment::<M>(f.c, 0, 0.0, 1.0, 1, 1.5) },
        OK
    );
    f.enter_init();
    f.exit_init();
    assert_eq!(f.time(), 1.0);
    assert_eq!(f.step(0.5), OK);
    assert_eq!(f.step(0.1), ERROR);
    assert_eq!(
        f.last(),
        "fmi2DoStep: the step to 1.6 passes the stop time 1.5"
    );
}

#[test]
fn input_and_output_derivatives() {
    let mut f = Fmu::in_state(Version::Fmi2, State::StepMode);
    f.set_real(&[U], &[1.0]);
    let order = [1];
    assert_eq!(
        unsafe {
            fmi2::set_real_input_derivatives::<M>(
                f.c,
                [U].as_ptr(),
                1,
                order.as_ptr(),
                [2.0].as_ptr(),
            )
        },
        OK
    );
    assert_eq!(f.step(1.0), OK);
    // y = u t + du t^2 / 2 = 2, u(1) = 3.
    assert_eq!(f.get_real(&[Y, U], 2), (OK, vec![2.0, 3.0]));
    let mut d = [0.0; 3];
    assert_eq!(
        unsafe {
            fmi2::get_real_output_derivatives::<M>(
                f.c,
                [Y, ARR + 1, ARR + 2].as_ptr(),
                3,
                [1, 1, 1].as_ptr(),
                d.as_mut_ptr(),
            )
        },
        OK
    );
    assert_eq!(d, [3.0, 6.0, 9.0]);
    assert_eq!(
        unsafe {
            fmi2::get_real_output_derivatives::<M>(
                f.c,
                [Y].as_ptr(),
                1,
                [2].as_ptr(),
                d.as_mut_ptr(),
            )
        },
        ERROR
    );
    assert_eq!(f.last(), "fmi2GetRealOutputDerivatives: derivative order 2 of y is not supported (maxOutputDerivativeOrder = 1)");
    let g = Fmu::in_state(Version::Fmi2, State::StepMode);
    assert_eq!(
        unsafe {
            fmi2::set_real_input_derivatives::<M>(
                g.c,
                [U].as_ptr(),
                1,
                [2].as_ptr(),
                [2.0].as_ptr(),
            )
        },
        ERROR
    );
    assert_eq!(
        g.last(),
        "fmi2SetRealInputDerivatives: derivative order 2 of u is not supported (only order 1)"
    );
    let g = Fmu::in_state(Version::Fmi2, State::StepMode);
    assert_eq!(
        unsafe {
            fmi2::set_real_input_derivatives::<M>(
                g.c,
                [Y].as_ptr(),
                1,
                [1].as_ptr(),
                [2.0].as_ptr(),
            )
        },
        ERROR
    );
    assert_eq!(g.last(), "fmi2SetRealInputDerivatives: y is not an input");
}

#[test]
fn an_instance_of_one_version_is_refused_by_the_other() {
    let f = Fmu::new(Version::Fmi2);
    assert_eq!(unsafe { fmi3::reset::<M>(f.c) }, ERROR);
    assert_eq!(
        f.last(),
        "fmi3Reset: this instance was created by fmi2Instantiate"
    );
}

#[test]
fn many_instances_in_threads_are_independent() {
    let run = |seed: u32| -> Vec<u64> {
        let mut f = Fmu::in_state(Version::Fmi3, State::StepMode);
        let mut r = vec![];
        for i in 0..200 {
            f.set_real(&[U], &[f64::from(seed) * 0.01 + f64::from(i % 7)]);
            f.step(1e-3);
            r.push(f.get_real(&[Y], 1).1[0].to_bits());
        }
        r
    };
    let alone: Vec<Vec<u64>> = (0..8).map(run).collect();
    let threads: Vec<_> = (0..8).map(|s| std::thread::spawn(move || run(s))).collect();
    for (s, t) in threads.into_iter().enumerate() {
        assert_eq!(t.join().unwrap(), alone[s]);
    }
    let many: Vec<Fmu> = (0..300).map(|_| Fmu::new(Version::Fmi2)).collect();
    assert!(many.iter().all(|f| f.state() == State::Instantiated));
}
