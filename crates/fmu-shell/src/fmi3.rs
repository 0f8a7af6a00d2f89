//! FMI 3.0 C-ABI shell: pointers in, slices to the instance, status out. Every function is
//! generic over the model and is exported by [`crate::export_fmu!`] under its `fmi3` name.
//! `fmi3Boolean` arguments are read as bytes (any non-zero byte is true), so a host's odd bool
//! can never be undefined behaviour.

use std::ffi::{c_char, c_int, c_void};
use std::ptr::null_mut;

use crate::ffi::{self, Family, Fmi3LogFn, Logger};
use crate::instance::Status;
use crate::{Instance, Model, Op, VarType, Version};

pub type InstanceHandle = *mut c_void;
pub type FmuStateHandle = *mut c_void;
/// The version of this shell, for the functions it shares with the other one.
#[doc(hidden)]
pub const V: Version = Version::Fmi3;

pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

fn log_without_instance(log: Option<Fmi3LogFn>, env: *mut c_void, msg: &str) {
    if let Some(callback) = log {
        Logger::Fmi3 { callback, env }.log(c"", Status::Error as c_int, "logStatusError", msg);
    }
}

/// # Safety
/// FMI 3.0 contract: strings NUL-terminated or null, arrays valid for their counts.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: *const c_char,
    instantiation_token: *const c_char,
    _resource_path: *const c_char,
    _visible: u8,
    logging_on: u8,
    event_mode_used: u8,
    _early_return_allowed: u8,
    required_intermediate: *const u32,
    n_required_intermediate: usize,
    env: *mut c_void,
    log: Option<Fmi3LogFn>,
    _intermediate_update: *const c_void,
) -> InstanceHandle {
    const F: &str = "fmi3InstantiateCoSimulation";
    ffi::guard(null_mut(), || {
        let fail = |msg: String| {
            log_without_instance(log, env, &msg);
            null_mut()
        };
        // SAFETY: null or NUL-terminated per the FMI contract.
        let Some(name) =
            (unsafe { ffi::c_string(instance_name) }).filter(|n| ffi::has_non_space(n))
        else {
            return fail(format!("{F}: instanceName must be a non-empty string"));
        };
        // SAFETY: null or NUL-terminated per the FMI contract.
        let token = unsafe { ffi::string(instantiation_token) };
        if let Err(m) = crate::instance::check_token::<M>(F, "instantiationToken", token.as_deref())
        {
            return fail(m);
        }
        if event_mode_used != 0 {
            return fail(format!(
                "{F}: eventModeUsed = true is not supported (hasEventMode = false)"
            ));
        }
        // SAFETY: FMI contract on the array.
        if unsafe { ffi::slice(required_intermediate, n_required_intermediate) }.is_none() {
            return fail(format!(
                "{F}: argument requiredIntermediateVariables is NULL but its count is {n_required_intermediate}"
            ));
        }
        let logger = match log {
            Some(callback) => Logger::Fmi3 { callback, env },
            None => Logger::None,
        };
        ffi::into_handle(Instance::<M>::new(V, name, logger, logging_on != 0))
    })
}

/// Model Exchange and Scheduled Execution: log why and return NULL.
pub fn instantiate_unsupported(
    f: &str,
    what: &str,
    env: *mut c_void,
    log: Option<Fmi3LogFn>,
) -> InstanceHandle {
    ffi::guard(null_mut(), || {
        log_without_instance(
            log,
            env,
            &format!("{f}: {what} is not supported: this FMU is co-simulation only"),
        );
        null_mut()
    })
}

/// # Safety
/// `c` is null or a live handle from [`instantiate_co_simulation`] for `M`.
pub unsafe fn free_instance<M: Model>(c: InstanceHandle) {
    ffi::guard((), || ffi::free_handle::<M>(c, "fmi3FreeInstance"))
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn set_debug_logging<M: Model>(
    c: InstanceHandle,
    on: u8,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    const F: &str = "fmi3SetDebugLogging";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SetDebugLogging)?;
        // SAFETY: `categories` holds `n` C strings (FMI contract).
        let Some(cats) = (unsafe { ffi::strings(categories, n) }) else {
            return Err(inst.null_arg(F, "categories", n));
        };
        Ok(inst.set_debug_logging(F, on != 0, cats))
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: InstanceHandle,
    tolerance_defined: u8,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: u8,
    stop_time: f64,
) -> c_int {
    const F: &str = "fmi3EnterInitializationMode";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::EnterInitializationMode)?;
        let s = inst.setup_experiment(
            F,
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        );
        if s != Status::Ok {
            return Err(s);
        }
        Ok(inst.enter_initialization_mode())
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn exit_initialization_mode<M: Model>(c: InstanceHandle) -> c_int {
    const F: &str = "fmi3ExitInitializationMode";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::ExitInitializationMode)?;
        Ok(inst.exit_initialization_mode(F))
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn terminate<M: Model>(c: InstanceHandle) -> c_int {
    const F: &str = "fmi3Terminate";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::Terminate)?;
        Ok(inst.terminate(F))
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn reset<M: Model>(c: InstanceHandle) -> c_int {
    const F: &str = "fmi3Reset";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::Reset)?;
        Ok(inst.reset())
    })
}

pub const FLOAT64: Family = Family {
    get: "fmi3GetFloat64",
    set: "fmi3SetFloat64",
    label: "Float64",
    accepts: &[VarType::Float64],
    vr_arg: "valueReferences",
    values_arg: "values",
};

pub const INT32: Family = Family {
    get: "fmi3GetInt32",
    set: "fmi3SetInt32",
    label: "Int32",
    accepts: &[VarType::Int32],
    vr_arg: "valueReferences",
    values_arg: "values",
};

/// Enumerations are read and written with fmi3GetInt64 / fmi3SetInt64.
pub const INT64: Family = Family {
    get: "fmi3GetInt64",
    set: "fmi3SetInt64",
    label: "Int64",
    accepts: &[VarType::Enumeration],
    vr_arg: "valueReferences",
    values_arg: "values",
};

/// Booleans are read and written as the host's bytes.
pub const BOOLEAN: Family = Family {
    get: "fmi3GetBoolean",
    set: "fmi3SetBoolean",
    label: "Boolean",
    accepts: &[VarType::Boolean],
    vr_arg: "valueReferences",
    values_arg: "values",
};

/// The get and set functions of these families, one pair for both versions.
pub use crate::ffi::{get_values, set_values};

/// Get or set of a type this model has no variables of (Float32, Int8, ..., Binary): the state
/// machine applies, then only an empty call succeeds.
///
/// # Safety
/// FMI 3.0 contract: `vr` holds `nvr` elements.
pub unsafe fn other_type<M: Model>(
    c: InstanceHandle,
    f: &'static str,
    op: Op,
    label: &'static str,
    vr: *const u32,
    nvr: usize,
) -> c_int {
    with!(c, f, |inst: &mut Instance<M>| {
        inst.begin(f, op)?;
        // SAFETY: FMI contract on the array.
        let vrs = unsafe { ffi::slice(vr, nvr) }
            .ok_or_else(|| inst.null_arg(f, "valueReferences", nvr))?;
        Ok(inst.no_such_type(f, label, vrs))
    })
}

/// # Safety
/// FMI 3.0 contract: `n` writable.
pub unsafe fn get_number_of_variable_dependencies<M: Model>(
    c: InstanceHandle,
    vr: u32,
    n: *mut usize,
) -> c_int {
    const F: &str = "fmi3GetNumberOfVariableDependencies";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::GetVariableDependencies)?;
        let count = inst.number_of_dependencies(F, vr)?;
        // SAFETY: FMI contract on `n`.
        if unsafe { ffi::write(n, count) } {
            Ok(Status::Ok)
        } else {
            Err(inst.error(format!("{F}: argument nDependencies is NULL")))
        }
    })
}

/// # Safety
/// FMI 3.0 contract (no array is touched: every output has no dependencies).
pub unsafe fn get_variable_dependencies<M: Model>(
    c: InstanceHandle,
    dependent: u32,
    n: usize,
) -> c_int {
    const F: &str = "fmi3GetVariableDependencies";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::GetVariableDependencies)?;
        let count = inst.number_of_dependencies(F, dependent)?;
        if n != count {
            return Err(inst.error(format!(
                "{F}: nDependencies = {n}, but the variable has {count} (see fmi3GetNumberOfVariableDependencies)"
            )));
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn get_fmu_state<M: Model>(c: InstanceHandle, state: *mut FmuStateHandle) -> c_int {
    const F: &str = "fmi3GetFMUState";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::GetFmuState)?;
        // SAFETY: FMI contract on `state`.
        unsafe { ffi::get_state_into(inst, F, state) }
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn set_fmu_state<M: Model>(c: InstanceHandle, state: FmuStateHandle) -> c_int {
    const F: &str = "fmi3SetFMUState";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SetFmuState)?;
        ffi::set_state_from(inst, F, state)
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn free_fmu_state<M: Model>(c: InstanceHandle, state: *mut FmuStateHandle) -> c_int {
    const F: &str = "fmi3FreeFMUState";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::FreeFmuState)?;
        // SAFETY: FMI contract on `state`.
        unsafe { ffi::free_state(inst, F, state) }
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: InstanceHandle,
    state: FmuStateHandle,
    size: *mut usize,
) -> c_int {
    const F: &str = "fmi3SerializedFMUStateSize";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SerializedFmuStateSize)?;
        // SAFETY: FMI contract on the pointers.
        unsafe { ffi::state_size(inst, F, state, size) }
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: InstanceHandle,
    state: FmuStateHandle,
    bytes: *mut u8,
    size: usize,
) -> c_int {
    const F: &str = "fmi3SerializeFMUState";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SerializeFmuState)?;
        // SAFETY: FMI contract on the pointers.
        unsafe { ffi::serialize_state(inst, F, state, bytes, size) }
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: InstanceHandle,
    bytes: *const u8,
    size: usize,
    state: *mut FmuStateHandle,
) -> c_int {
    const F: &str = "fmi3DeserializeFMUState";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::DeserializeFmuState)?;
        // SAFETY: FMI contract on the pointers.
        unsafe { ffi::deserialize_state(inst, F, bytes, size, state) }
    })
}

/// # Safety
/// FMI 3.0 contract: `vr` and `orders` hold `nvr`, `values` `n_values` elements.
pub unsafe fn get_output_derivatives<M: Model>(
    c: InstanceHandle,
    vr: *const u32,
    nvr: usize,
    orders: *const i32,
    values: *mut f64,
    n_values: usize,
) -> c_int {
    const F: &str = "fmi3GetOutputDerivatives";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::GetOutputDerivatives)?;
        // SAFETY: FMI contract on the arrays.
        let vrs = unsafe { ffi::slice(vr, nvr) }
            .ok_or_else(|| inst.null_arg(F, "valueReferences", nvr))?;
        // SAFETY: FMI contract on the arrays.
        let ord =
            unsafe { ffi::slice(orders, nvr) }.ok_or_else(|| inst.null_arg(F, "orders", nvr))?;
        // SAFETY: FMI contract on the arrays.
        let out = unsafe { ffi::slice_mut(values, n_values) }
            .ok_or_else(|| inst.null_arg(F, "values", n_values))?;
        Ok(inst.get_output_derivatives(F, vrs, ord, out))
    })
}

/// # Safety
/// FMI 3.0 contract: the output pointers are writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: InstanceHandle,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: u8,
    event_handling_needed: *mut u8,
    terminate_simulation: *mut u8,
    early_return: *mut u8,
    last_successful_time: *mut f64,
) -> c_int {
    const F: &str = "fmi3DoStep";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::DoStep)?;
        for (p, name) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            if p.is_null() {
                return Err(inst.error(format!("{F}: argument {name} is NULL")));
            }
        }
        if last_successful_time.is_null() {
            return Err(inst.error(format!("{F}: argument lastSuccessfulTime is NULL")));
        }
        let s = inst.do_step(F, t, h);
        // SAFETY: checked non-null; writable per the FMI contract (u8 has no alignment).
        unsafe {
            ffi::write(event_handling_needed, 0u8);
            ffi::write(terminate_simulation, 0u8);
            ffi::write(early_return, 0u8);
            ffi::write(last_successful_time, inst.time());
        }
        Ok(s)
    })
}

/// Functions of other interface types or undeclared capabilities.
///
/// # Safety
/// FMI 3.0 contract on `c`.
pub unsafe fn unsupported<M: Model>(
    c: InstanceHandle,
    f: &'static str,
    why: &'static str,
) -> c_int {
    with!(c, f, |inst: &mut Instance<M>| Ok(inst.unsupported(f, why)))
}

pub const NO_ME: &str = "Model Exchange: this FMU is co-simulation only";
pub const NO_SE: &str = "Scheduled Execution: this FMU is co-simulation only";
pub const NO_EVENTS: &str = "hasEventMode = false";
pub const NO_CLOCKS: &str = "the FMU has no clocks";
pub const NO_CONFIG: &str = "the FMU has no structural parameters";

#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3 {
    ($m:ty) => {
        use ::std::ffi::{c_char, c_int, c_void};
        use $crate::ffi::Fmi3LogFn;
        use $crate::fmi3 as s;
        use $crate::Op::{Get, Set};

        $crate::__forward! { $m, s;
        safe {
            fn fmi3GetVersion() -> *const c_char => get_version();
            fn fmi3InstantiateModelExchange(_name: *const c_char, _token: *const c_char, _res: *const c_char, _visible: u8, _logging_on: u8, env: *mut c_void, log: Option<Fmi3LogFn>) -> *mut c_void
                => instantiate_unsupported("fmi3InstantiateModelExchange", "Model Exchange", env, log);
            fn fmi3InstantiateScheduledExecution(_name: *const c_char, _token: *const c_char, _res: *const c_char, _visible: u8, _logging_on: u8, env: *mut c_void, log: Option<Fmi3LogFn>, _clock_update: *const c_void, _lock: *const c_void, _unlock: *const c_void) -> *mut c_void
                => instantiate_unsupported("fmi3InstantiateScheduledExecution", "Scheduled Execution", env, log);
        }
        model {
            fn fmi3SetDebugLogging(c: *mut c_void, on: u8, n: usize, cats: *const *const c_char) -> c_int
                => set_debug_logging(c, on, n, cats);
            fn fmi3InstantiateCoSimulation(name: *const c_char, token: *const c_char, res: *const c_char, visible: u8, logging_on: u8, event_mode_used: u8, early_return_allowed: u8, required: *const u32, n_required: usize, env: *mut c_void, log: Option<Fmi3LogFn>, intermediate: *const c_void) -> *mut c_void
                => instantiate_co_simulation(name, token, res, visible, logging_on, event_mode_used, early_return_allowed, required, n_required, env, log, intermediate);
            fn fmi3FreeInstance(c: *mut c_void) => free_instance(c);
            fn fmi3EnterInitializationMode(c: *mut c_void, tol_defined: u8, tol: f64, start: f64, stop_defined: u8, stop: f64) -> c_int
                => enter_initialization_mode(c, tol_defined, tol, start, stop_defined, stop);
            fn fmi3ExitInitializationMode(c: *mut c_void) -> c_int => exit_initialization_mode(c);
            fn fmi3Terminate(c: *mut c_void) -> c_int => terminate(c);
            fn fmi3Reset(c: *mut c_void) -> c_int => reset(c);
            fn fmi3GetFloat64(c: *mut c_void, vr: *const u32, nvr: usize, v: *mut f64, nv: usize) -> c_int
                => get_values(c, s::V, &s::FLOAT64, vr, nvr, v, nv);
            fn fmi3GetInt32(c: *mut c_void, vr: *const u32, nvr: usize, v: *mut i32, nv: usize) -> c_int
                => get_values(c, s::V, &s::INT32, vr, nvr, v, nv);
            fn fmi3GetInt64(c: *mut c_void, vr: *const u32, nvr: usize, v: *mut i64, nv: usize) -> c_int
                => get_values(c, s::V, &s::INT64, vr, nvr, v, nv);
            fn fmi3GetBoolean(c: *mut c_void, vr: *const u32, nvr: usize, v: *mut u8, nv: usize) -> c_int
                => get_values(c, s::V, &s::BOOLEAN, vr, nvr, v, nv);
            fn fmi3GetBinary(c: *mut c_void, vr: *const u32, nvr: usize, _sizes: *mut usize, _v: *mut *const u8, _nv: usize) -> c_int
                => other_type(c, "fmi3GetBinary", Get, "Binary", vr, nvr);
            fn fmi3SetFloat64(c: *mut c_void, vr: *const u32, nvr: usize, v: *const f64, nv: usize) -> c_int
                => set_values(c, s::V, &s::FLOAT64, vr, nvr, v, nv);
            fn fmi3SetInt32(c: *mut c_void, vr: *const u32, nvr: usize, v: *const i32, nv: usize) -> c_int
                => set_values(c, s::V, &s::INT32, vr, nvr, v, nv);
            fn fmi3SetInt64(c: *mut c_void, vr: *const u32, nvr: usize, v: *const i64, nv: usize) -> c_int
                => set_values(c, s::V, &s::INT64, vr, nvr, v, nv);
            fn fmi3SetBoolean(c: *mut c_void, vr: *const u32, nvr: usize, v: *const u8, nv: usize) -> c_int
                => set_values(c, s::V, &s::BOOLEAN, vr, nvr, v, nv);
            fn fmi3SetBinary(c: *mut c_void, vr: *const u32, nvr: usize, _sizes: *const usize, _v: *const *const u8, _nv: usize) -> c_int
                => other_type(c, "fmi3SetBinary", Set, "Binary", vr, nvr);
            fn fmi3GetNumberOfVariableDependencies(c: *mut c_void, vr: u32, n: *mut usize) -> c_int
                => get_number_of_variable_dependencies(c, vr, n);
            fn fmi3GetVariableDependencies(c: *mut c_void, dependent: u32, _ed: *mut usize, _ind: *mut u32, _ei: *mut usize, _kinds: *mut c_int, n: usize) -> c_int
                => get_variable_dependencies(c, dependent, n);
            fn fmi3GetFMUState(c: *mut c_void, st: *mut *mut c_void) -> c_int
                => get_fmu_state(c, st);
            fn fmi3SetFMUState(c: *mut c_void, st: *mut c_void) -> c_int => set_fmu_state(c, st);
            fn fmi3FreeFMUState(c: *mut c_void, st: *mut *mut c_void) -> c_int
                => free_fmu_state(c, st);
            fn fmi3SerializedFMUStateSize(c: *mut c_void, st: *mut c_void, size: *mut usize) -> c_int
                => serialized_fmu_state_size(c, st, size);
            fn fmi3SerializeFMUState(c: *mut c_void, st: *mut c_void, bytes: *mut u8, size: usize) -> c_int
                => serialize_fmu_state(c, st, bytes, size);
            fn fmi3DeserializeFMUState(c: *mut c_void, bytes: *const u8, size: usize, st: *mut *mut c_void) -> c_int
                => deserialize_fmu_state(c, bytes, size, st);
            fn fmi3GetOutputDerivatives(c: *mut c_void, vr: *const u32, nvr: usize, orders: *const i32, v: *mut f64, nv: usize) -> c_int
                => get_output_derivatives(c, vr, nvr, orders, v, nv);
            fn fmi3DoStep(c: *mut c_void, t: f64, h: f64, no_set: u8, event: *mut u8, term: *mut u8, early: *mut u8, last: *mut f64) -> c_int
                => do_step(c, t, h, no_set, event, term, early, last);
        }
        other {
            fn fmi3GetFloat32(Get, "Float32", *mut f32);
            fn fmi3GetInt8(Get, "Int8", *mut i8);
            fn fmi3GetUInt8(Get, "UInt8", *mut u8);
            fn fmi3GetInt16(Get, "Int16", *mut i16);
            fn fmi3GetUInt16(Get, "UInt16", *mut u16);
            fn fmi3GetUInt32(Get, "UInt32", *mut u32);
            fn fmi3GetUInt64(Get, "UInt64", *mut u64);
            fn fmi3GetString(Get, "String", *mut *const c_char);
            fn fmi3SetFloat32(Set, "Float32", *const f32);
            fn fmi3SetInt8(Set, "Int8", *const i8);
            fn fmi3SetUInt8(Set, "UInt8", *const u8);
            fn fmi3SetInt16(Set, "Int16", *const i16);
            fn fmi3SetUInt16(Set, "UInt16", *const u16);
            fn fmi3SetUInt32(Set, "UInt32", *const u32);
            fn fmi3SetUInt64(Set, "UInt64", *const u64);
            fn fmi3SetString(Set, "String", *const *const c_char);
        }
        unsupported {
            fn fmi3EnterEventMode(c: *mut c_void) => s::NO_EVENTS;
            fn fmi3GetClock(c: *mut c_void, _vr: *const u32, _nvr: usize, _v: *mut u8)
                => s::NO_CLOCKS;
            fn fmi3SetClock(c: *mut c_void, _vr: *const u32, _nvr: usize, _v: *const u8)
                => s::NO_CLOCKS;
            fn fmi3GetDirectionalDerivative(c: *mut c_void, _u: *const u32, _nu: usize, _k: *const u32, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize)
                => "providesDirectionalDerivatives = false";
            fn fmi3GetAdjointDerivative(c: *mut c_void, _u: *const u32, _nu: usize, _k: *const u32, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize)
                => "providesAdjointDerivatives = false";
            fn fmi3EnterConfigurationMode(c: *mut c_void) => s::NO_CONFIG;
            fn fmi3ExitConfigurationMode(c: *mut c_void) => s::NO_CONFIG;
            fn fmi3GetIntervalDecimal(c: *mut c_void, _vr: *const u32, _n: usize, _i: *mut f64, _q: *mut c_int)
                => s::NO_CLOCKS;
            fn fmi3GetIntervalFraction(c: *mut c_void, _vr: *const u32, _n: usize, _cnt: *mut u64, _r: *mut u64, _q: *mut c_int)
                => s::NO_CLOCKS;
            fn fmi3GetShiftDecimal(c: *mut c_void, _vr: *const u32, _n: usize, _s: *mut f64)
                => s::NO_CLOCKS;
            fn fmi3GetShiftFraction(c: *mut c_void, _vr: *const u32, _n: usize, _cnt: *mut u64, _r: *mut u64)
                => s::NO_CLOCKS;
            fn fmi3SetIntervalDecimal(c: *mut c_void, _vr: *const u32, _n: usize, _i: *const f64)
                => s::NO_CLOCKS;
            fn fmi3SetIntervalFraction(c: *mut c_void, _vr: *const u32, _n: usize, _cnt: *const u64, _r: *const u64)
                => s::NO_CLOCKS;
            fn fmi3SetShiftDecimal(c: *mut c_void, _vr: *const u32, _n: usize, _s: *const f64)
                => s::NO_CLOCKS;
            fn fmi3SetShiftFraction(c: *mut c_void, _vr: *const u32, _n: usize, _cnt: *const u64, _r: *const u64)
                => s::NO_CLOCKS;
            fn fmi3EvaluateDiscreteStates(c: *mut c_void) => s::NO_EVENTS;
            fn fmi3UpdateDiscreteStates(c: *mut c_void, _a: *mut u8, _b: *mut u8, _cc: *mut u8, _d: *mut u8, _e: *mut u8, _t: *mut f64)
                => s::NO_EVENTS;
            fn fmi3EnterContinuousTimeMode(c: *mut c_void) => s::NO_ME;
            fn fmi3CompletedIntegratorStep(c: *mut c_void, _no_set: u8, _enter: *mut u8, _term: *mut u8)
                => s::NO_ME;
            fn fmi3SetTime(c: *mut c_void, _t: f64) => s::NO_ME;
            fn fmi3SetContinuousStates(c: *mut c_void, _x: *const f64, _n: usize) => s::NO_ME;
            fn fmi3GetContinuousStateDerivatives(c: *mut c_void, _x: *mut f64, _n: usize)
                => s::NO_ME;
            fn fmi3GetEventIndicators(c: *mut c_void, _x: *mut f64, _n: usize) => s::NO_ME;
            fn fmi3GetContinuousStates(c: *mut c_void, _x: *mut f64, _n: usize) => s::NO_ME;
            fn fmi3GetNominalsOfContinuousStates(c: *mut c_void, _x: *mut f64, _n: usize)
                => s::NO_ME;
            fn fmi3GetNumberOfEventIndicators(c: *mut c_void, _n: *mut usize) => s::NO_ME;
            fn fmi3GetNumberOfContinuousStates(c: *mut c_void, _n: *mut usize) => s::NO_ME;
            fn fmi3EnterStepMode(c: *mut c_void)
                => "hasEventMode = false: the FMU is in Step Mode after fmi3ExitInitializationMode";
            fn fmi3ActivateModelPartition(c: *mut c_void, _clock: u32, _t: f64) => s::NO_SE;
        }
        }
    };
}
