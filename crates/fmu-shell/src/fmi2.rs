//! FMI 2.0 C-ABI shell: pointers in, slices to the instance, status out. Every function is
//! generic over the model and is exported by [`crate::export_fmu!`] under its `fmi2` name.

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::ptr::null_mut;

use crate::ffi::{self, Family, Fmi2CallbackFunctions, Logger};
use crate::instance::Status;
use crate::{Instance, Model, Op, VarType, Version};

pub type Component = *mut c_void;
pub type FmuStateHandle = *mut c_void;
/// The version of this shell, for the functions it shares with the other one.
#[doc(hidden)]
pub const V: Version = Version::Fmi2;

/// fmi2CoSimulation in the fmi2Type enumeration.
pub const FMI2_COSIMULATION: c_int = 1;

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// FMI 2.0 contract: strings NUL-terminated or null, `functions` null or valid.
pub unsafe fn instantiate<M: Model>(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    _resource_location: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> Component {
    const F: &str = "fmi2Instantiate";
    ffi::guard(null_mut(), || {
        // SAFETY: `functions` is null or points to the host's callback struct.
        let Some(callbacks) = (unsafe { ffi::read(functions) }) else {
            return null_mut();
        };
        let logger = match callbacks.logger {
            Some(callback) => Logger::Fmi2 {
                callback,
                env: callbacks.component_environment,
            },
            None => Logger::None,
        };
        // SAFETY: null or NUL-terminated per the FMI contract.
        let name = unsafe { ffi::c_string(instance_name) };
        let shown = name.clone().unwrap_or_default();
        let fail = |msg: String| {
            logger.log(&shown, Status::Error as c_int, "logStatusError", &msg);
            null_mut()
        };
        let Some(name) = name.filter(|n| ffi::has_non_space(n)) else {
            return fail(format!("{F}: instanceName must be a non-empty string"));
        };
        if fmu_type != FMI2_COSIMULATION {
            let what = if fmu_type == 0 {
                "fmi2ModelExchange is not supported: this FMU is co-simulation only".to_string()
            } else {
                format!("fmuType {fmu_type} is not an fmi2Type")
            };
            return fail(format!("{F}: {what}"));
        }
        // SAFETY: null or NUL-terminated per the FMI contract.
        let token = unsafe { ffi::string(guid) };
        if let Err(m) = crate::instance::check_token::<M>(F, "fmuGUID", token.as_deref()) {
            return fail(m);
        }
        ffi::into_handle(Instance::<M>::new(V, name, logger, logging_on != 0))
    })
}

/// # Safety
/// `c` is null or a live handle from [`instantiate`] for `M`; it is invalid afterwards.
pub unsafe fn free_instance<M: Model>(c: Component) {
    ffi::guard((), || ffi::free_handle::<M>(c, "fmi2FreeInstance"))
}

/// # Safety
/// FMI 2.0 contract on all pointers.
pub unsafe fn set_debug_logging<M: Model>(
    c: Component,
    logging_on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> c_int {
    const F: &str = "fmi2SetDebugLogging";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SetDebugLogging)?;
        // SAFETY: `categories` holds `n` C strings (FMI contract).
        let Some(cats) = (unsafe { ffi::strings(categories, n) }) else {
            return Err(inst.null_arg(F, "categories", n));
        };
        Ok(inst.set_debug_logging(F, logging_on != 0, cats))
    })
}

/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn setup_experiment<M: Model>(
    c: Component,
    tolerance_defined: c_int,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: c_int,
    stop_time: f64,
) -> c_int {
    const F: &str = "fmi2SetupExperiment";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SetupExperiment)?;
        Ok(inst.setup_experiment(
            F,
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        ))
    })
}

/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn enter_initialization_mode<M: Model>(c: Component) -> c_int {
    const F: &str = "fmi2EnterInitializationMode";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::EnterInitializationMode)?;
        Ok(inst.enter_initialization_mode())
    })
}

/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn exit_initialization_mode<M: Model>(c: Component) -> c_int {
    const F: &str = "fmi2ExitInitializationMode";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::ExitInitializationMode)?;
        Ok(inst.exit_initialization_mode(F))
    })
}

/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn terminate<M: Model>(c: Component) -> c_int {
    const F: &str = "fmi2Terminate";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::Terminate)?;
        Ok(inst.terminate(F))
    })
}

/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn reset<M: Model>(c: Component) -> c_int {
    const F: &str = "fmi2Reset";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::Reset)?;
        Ok(inst.reset())
    })
}

pub const REAL: Family = Family {
    get: "fmi2GetReal",
    set: "fmi2SetReal",
    label: "Real",
    accepts: &[VarType::Float64],
    vr_arg: "vr",
    values_arg: "value",
};

/// Enumerations are read and written as Integer.
pub const INTEGER: Family = Family {
    get: "fmi2GetInteger",
    set: "fmi2SetInteger",
    label: "Integer",
    accepts: &[VarType::Int32, VarType::Enumeration],
    vr_arg: "vr",
    values_arg: "value",
};

/// Booleans are `fmi2Boolean` (an `int`) on the host's side.
pub const BOOLEAN: Family = Family {
    get: "fmi2GetBoolean",
    set: "fmi2SetBoolean",
    label: "Boolean",
    accepts: &[VarType::Boolean],
    vr_arg: "vr",
    values_arg: "value",
};

/// The get and set functions of these families, one pair for both versions.
pub use crate::ffi::{get_values, set_values};

/// Get or set of a type this model has no variables of (Boolean, String): the state machine
/// applies, both arrays must be given for their count, then only an empty call succeeds.
///
/// # Safety
/// FMI 2.0 contract: `vr` holds `nvr` elements (the values are never read or written).
pub unsafe fn other_type<M: Model>(
    c: Component,
    f: &'static str,
    op: Op,
    label: &'static str,
    vr: *const c_uint,
    nvr: usize,
    value_is_null: bool,
) -> c_int {
    with!(c, f, |inst: &mut Instance<M>| {
        inst.begin(f, op)?;
        // SAFETY: FMI contract on the arrays.
        let vrs = unsafe { ffi::slice(vr, nvr) }.ok_or_else(|| inst.null_arg(f, "vr", nvr))?;
        if value_is_null && nvr > 0 {
            return Err(inst.null_arg(f, "value", nvr));
        }
        Ok(inst.no_such_type(f, label, vrs))
    })
}

/// # Safety
/// FMI 2.0 contract: `state` is null or points to null or to a state of this FMU.
pub unsafe fn get_fmu_state<M: Model>(c: Component, state: *mut FmuStateHandle) -> c_int {
    const F: &str = "fmi2GetFMUstate";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::GetFmuState)?;
        // SAFETY: FMI contract on `state`.
        unsafe { ffi::get_state_into(inst, F, state) }
    })
}

/// # Safety
/// FMI 2.0 contract: `state` is a state of this FMU.
pub unsafe fn set_fmu_state<M: Model>(c: Component, state: FmuStateHandle) -> c_int {
    const F: &str = "fmi2SetFMUstate";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SetFmuState)?;
        ffi::set_state_from(inst, F, state)
    })
}

/// # Safety
/// FMI 2.0 contract: `state` is null or points to null or to a state of this FMU.
pub unsafe fn free_fmu_state<M: Model>(c: Component, state: *mut FmuStateHandle) -> c_int {
    const F: &str = "fmi2FreeFMUstate";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::FreeFmuState)?;
        // SAFETY: FMI contract on `state`.
        unsafe { ffi::free_state(inst, F, state) }
    })
}

/// # Safety
/// FMI 2.0 contract: `state` is a state of this FMU, `size` writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Component,
    state: FmuStateHandle,
    size: *mut usize,
) -> c_int {
    const F: &str = "fmi2SerializedFMUstateSize";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SerializedFmuStateSize)?;
        // SAFETY: FMI contract on the pointers.
        unsafe { ffi::state_size(inst, F, state, size) }
    })
}

/// # Safety
/// FMI 2.0 contract: `state` is a state of this FMU, `bytes` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Component,
    state: FmuStateHandle,
    bytes: *mut c_char,
    size: usize,
) -> c_int {
    const F: &str = "fmi2SerializeFMUstate";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SerializeFmuState)?;
        // SAFETY: FMI contract on the pointers.
        unsafe { ffi::serialize_state(inst, F, state, bytes.cast(), size) }
    })
}

/// # Safety
/// FMI 2.0 contract: `bytes` holds `size` bytes, `state` is writable.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Component,
    bytes: *const c_char,
    size: usize,
    state: *mut FmuStateHandle,
) -> c_int {
    const F: &str = "fmi2DeSerializeFMUstate";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::DeserializeFmuState)?;
        // SAFETY: FMI contract on the pointers.
        unsafe { ffi::deserialize_state(inst, F, bytes.cast(), size, state) }
    })
}

/// # Safety
/// FMI 2.0 contract: the arrays hold `nvr` elements.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: Component,
    vr: *const c_uint,
    nvr: usize,
    order: *const c_int,
    value: *const f64,
) -> c_int {
    const F: &str = "fmi2SetRealInputDerivatives";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::SetInputDerivatives)?;
        // SAFETY: FMI contract on the arrays.
        let vrs = unsafe { ffi::slice(vr, nvr) }.ok_or_else(|| inst.null_arg(F, "vr", nvr))?;
        // SAFETY: FMI contract on the arrays.
        let orders =
            unsafe { ffi::slice(order, nvr) }.ok_or_else(|| inst.null_arg(F, "order", nvr))?;
        // SAFETY: FMI contract on the arrays.
        let values =
            unsafe { ffi::slice(value, nvr) }.ok_or_else(|| inst.null_arg(F, "value", nvr))?;
        Ok(inst.set_input_derivatives(F, vrs, orders, values))
    })
}

/// # Safety
/// FMI 2.0 contract: the arrays hold `nvr` elements.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: Component,
    vr: *const c_uint,
    nvr: usize,
    order: *const c_int,
    value: *mut f64,
) -> c_int {
    const F: &str = "fmi2GetRealOutputDerivatives";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::GetOutputDerivatives)?;
        // SAFETY: FMI contract on the arrays.
        let vrs = unsafe { ffi::slice(vr, nvr) }.ok_or_else(|| inst.null_arg(F, "vr", nvr))?;
        // SAFETY: FMI contract on the arrays.
        let orders =
            unsafe { ffi::slice(order, nvr) }.ok_or_else(|| inst.null_arg(F, "order", nvr))?;
        // SAFETY: FMI contract on the arrays.
        let values =
            unsafe { ffi::slice_mut(value, nvr) }.ok_or_else(|| inst.null_arg(F, "value", nvr))?;
        Ok(inst.get_output_derivatives(F, vrs, orders, values))
    })
}

/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn do_step<M: Model>(
    c: Component,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: c_int,
) -> c_int {
    const F: &str = "fmi2DoStep";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::DoStep)?;
        Ok(inst.do_step(F, t, h))
    })
}

/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn cancel_step<M: Model>(c: Component) -> c_int {
    const F: &str = "fmi2CancelStep";
    with!(c, F, |inst: &mut Instance<M>| {
        inst.begin(F, Op::CancelStep)?;
        Ok(Status::Ok)
    })
}

/// fmi2StatusKind values.
const DO_STEP_STATUS: c_int = 0;
const PENDING_STATUS: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

fn kind_name(kind: c_int) -> &'static str {
    match kind {
        DO_STEP_STATUS => "fmi2DoStepStatus",
        PENDING_STATUS => "fmi2PendingStatus",
        LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime",
        _ => "fmi2Terminated",
    }
}

/// The status-inquiry family. `answer` gives the value for a kind this function provides.
///
/// # Safety
/// FMI 2.0 contract: `value` is writable.
unsafe fn status_inquiry<M: Model, T>(
    c: Component,
    f: &'static str,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, c_int) -> Option<T>,
) -> c_int {
    with!(c, f, |inst: &mut Instance<M>| {
        inst.begin(f, Op::GetStatus)?;
        if !(DO_STEP_STATUS..=TERMINATED).contains(&kind) {
            return Err(inst.error(format!("{f}: {kind} is not an fmi2StatusKind")));
        }
        if value.is_null() {
            return Err(inst.error(format!("{f}: argument value is NULL")));
        }
        match answer(inst, kind) {
            Some(v) => {
                // SAFETY: non-null, writable per the FMI contract.
                if unsafe { ffi::write(value, v) } {
                    Ok(Status::Ok)
                } else {
                    Err(inst.error(format!("{f}: argument value is misaligned")))
                }
            }
            None => {
                let msg = format!(
                    "{f}: {} is not available through {f} (fmi2DoStep is synchronous and never returns Pending)",
                    kind_name(kind)
                );
                inst.log(Status::Discard, "logStatusDiscard", &msg);
                Ok(Status::Discard)
            }
        }
    })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_status<M: Model>(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    // SAFETY: forwarded contract.
    unsafe { status_inquiry::<M, c_int>(c, "fmi2GetStatus", kind, value, |_, _| None) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real_status<M: Model>(c: Component, kind: c_int, value: *mut f64) -> c_int {
    // SAFETY: forwarded contract.
    unsafe {
        status_inquiry::<M, f64>(c, "fmi2GetRealStatus", kind, value, |inst, k| {
            (k == LAST_SUCCESSFUL_TIME).then(|| inst.time())
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_integer_status<M: Model>(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    // SAFETY: forwarded contract.
    unsafe { status_inquiry::<M, c_int>(c, "fmi2GetIntegerStatus", kind, value, |_, _| None) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_boolean_status<M: Model>(c: Component, kind: c_int, value: *mut c_int) -> c_int {
    // SAFETY: forwarded contract.
    unsafe {
        // The slave never asks the master to end the simulation.
        status_inquiry::<M, c_int>(c, "fmi2GetBooleanStatus", kind, value, |_, k| {
            (k == TERMINATED).then_some(0)
        })
    }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_string_status<M: Model>(
    c: Component,
    kind: c_int,
    value: *mut *const c_char,
) -> c_int {
    // SAFETY: forwarded contract.
    unsafe {
        status_inquiry::<M, *const c_char>(c, "fmi2GetStringStatus", kind, value, |_, _| None)
    }
}

/// Functions this FMU does not provide (Model Exchange, directional derivatives).
///
/// # Safety
/// FMI 2.0 contract on `c`.
pub unsafe fn unsupported<M: Model>(c: Component, f: &'static str, why: &'static str) -> c_int {
    with!(c, f, |inst: &mut Instance<M>| Ok(inst.unsupported(f, why)))
}

pub const NO_ME: &str = "Model Exchange: this FMU is co-simulation only";

#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2 {
    ($m:ty) => {
        use ::std::ffi::{c_char, c_int, c_uint, c_void};
        use $crate::ffi::Fmi2CallbackFunctions as Callbacks;
        use $crate::fmi2 as s;
        use $crate::Op::{Get, Set};

        $crate::__forward! { $m, s;
        safe {
            fn fmi2GetTypesPlatform() -> *const c_char => get_types_platform();
            fn fmi2GetVersion() -> *const c_char => get_version();
        }
        model {
            fn fmi2SetDebugLogging(c: *mut c_void, on: c_int, n: usize, cats: *const *const c_char) -> c_int
                => set_debug_logging(c, on, n, cats);
            fn fmi2Instantiate(name: *const c_char, ty: c_int, guid: *const c_char, res: *const c_char,
                functions: *const Callbacks, visible: c_int, logging_on: c_int) -> *mut c_void
                => instantiate(name, ty, guid, res, functions, visible, logging_on);
            fn fmi2FreeInstance(c: *mut c_void) => free_instance(c);
            fn fmi2SetupExperiment(c: *mut c_void, tol_defined: c_int, tol: f64, start: f64,
                stop_defined: c_int, stop: f64) -> c_int
                => setup_experiment(c, tol_defined, tol, start, stop_defined, stop);
            fn fmi2EnterInitializationMode(c: *mut c_void) -> c_int => enter_initialization_mode(c);
            fn fmi2ExitInitializationMode(c: *mut c_void) -> c_int => exit_initialization_mode(c);
            fn fmi2Terminate(c: *mut c_void) -> c_int => terminate(c);
            fn fmi2Reset(c: *mut c_void) -> c_int => reset(c);
            fn fmi2GetReal(c: *mut c_void, vr: *const c_uint, n: usize, v: *mut f64) -> c_int
                => get_values(c, s::V, &s::REAL, vr, n, v, n);
            fn fmi2GetInteger(c: *mut c_void, vr: *const c_uint, n: usize, v: *mut c_int) -> c_int
                => get_values(c, s::V, &s::INTEGER, vr, n, v, n);
            fn fmi2GetBoolean(c: *mut c_void, vr: *const c_uint, n: usize, v: *mut c_int) -> c_int
                => get_values(c, s::V, &s::BOOLEAN, vr, n, v, n);
            fn fmi2GetString(c: *mut c_void, vr: *const c_uint, n: usize, v: *mut *const c_char) -> c_int
                => other_type(c, "fmi2GetString", Get, "String", vr, n, v.is_null());
            fn fmi2SetReal(c: *mut c_void, vr: *const c_uint, n: usize, v: *const f64) -> c_int
                => set_values(c, s::V, &s::REAL, vr, n, v, n);
            fn fmi2SetInteger(c: *mut c_void, vr: *const c_uint, n: usize, v: *const c_int) -> c_int
                => set_values(c, s::V, &s::INTEGER, vr, n, v, n);
            fn fmi2SetBoolean(c: *mut c_void, vr: *const c_uint, n: usize, v: *const c_int) -> c_int
                => set_values(c, s::V, &s::BOOLEAN, vr, n, v, n);
            fn fmi2SetString(c: *mut c_void, vr: *const c_uint, n: usize, v: *const *const c_char) -> c_int
                => other_type(c, "fmi2SetString", Set, "String", vr, n, v.is_null());
            fn fmi2GetFMUstate(c: *mut c_void, st: *mut *mut c_void) -> c_int => get_fmu_state(c, st);
            fn fmi2SetFMUstate(c: *mut c_void, st: *mut c_void) -> c_int => set_fmu_state(c, st);
            fn fmi2FreeFMUstate(c: *mut c_void, st: *mut *mut c_void) -> c_int => free_fmu_state(c, st);
            fn fmi2SerializedFMUstateSize(c: *mut c_void, st: *mut c_void, size: *mut usize) -> c_int
                => serialized_fmu_state_size(c, st, size);
            fn fmi2SerializeFMUstate(c: *mut c_void, st: *mut c_void, bytes: *mut c_char, size: usize) -> c_int
                => serialize_fmu_state(c, st, bytes, size);
            fn fmi2DeSerializeFMUstate(c: *mut c_void, bytes: *const c_char, size: usize,
                st: *mut *mut c_void) -> c_int
                => deserialize_fmu_state(c, bytes, size, st);
            fn fmi2SetRealInputDerivatives(c: *mut c_void, vr: *const c_uint, n: usize,
                order: *const c_int, v: *const f64) -> c_int
                => set_real_input_derivatives(c, vr, n, order, v);
            fn fmi2GetRealOutputDerivatives(c: *mut c_void, vr: *const c_uint, n: usize,
                order: *const c_int, v: *mut f64) -> c_int
                => get_real_output_derivatives(c, vr, n, order, v);
            fn fmi2DoStep(c: *mut c_void, t: f64, h: f64, no_set: c_int) -> c_int => do_step(c, t, h, no_set);
            fn fmi2CancelStep(c: *mut c_void) -> c_int => cancel_step(c);
            fn fmi2GetStatus(c: *mut c_void, k: c_int, v: *mut c_int) -> c_int => get_status(c, k, v);
            fn fmi2GetRealStatus(c: *mut c_void, k: c_int, v: *mut f64) -> c_int => get_real_status(c, k, v);
            fn fmi2GetIntegerStatus(c: *mut c_void, k: c_int, v: *mut c_int) -> c_int
                => get_integer_status(c, k, v);
            fn fmi2GetBooleanStatus(c: *mut c_void, k: c_int, v: *mut c_int) -> c_int
                => get_boolean_status(c, k, v);
            fn fmi2GetStringStatus(c: *mut c_void, k: c_int, v: *mut *const c_char) -> c_int
                => get_string_status(c, k, v);
        }
        unsupported {
            fn fmi2GetDirectionalDerivative(c: *mut c_void, _u: *const c_uint, _nu: usize,
                _k: *const c_uint, _nk: usize, _dk: *const f64, _du: *mut f64)
                => "providesDirectionalDerivative = false";
            fn fmi2EnterEventMode(c: *mut c_void) => s::NO_ME;
            fn fmi2NewDiscreteStates(c: *mut c_void, _info: *mut c_void) => s::NO_ME;
            fn fmi2EnterContinuousTimeMode(c: *mut c_void) => s::NO_ME;
            fn fmi2CompletedIntegratorStep(c: *mut c_void, _no_set: c_int, _enter: *mut c_int,
                _term: *mut c_int) => s::NO_ME;
            fn fmi2SetTime(c: *mut c_void, _t: f64) => s::NO_ME;
            fn fmi2SetContinuousStates(c: *mut c_void, _x: *const f64, _n: usize) => s::NO_ME;
            fn fmi2GetDerivatives(c: *mut c_void, _x: *mut f64, _n: usize) => s::NO_ME;
            fn fmi2GetEventIndicators(c: *mut c_void, _x: *mut f64, _n: usize) => s::NO_ME;
            fn fmi2GetContinuousStates(c: *mut c_void, _x: *mut f64, _n: usize) => s::NO_ME;
            fn fmi2GetNominalsOfContinuousStates(c: *mut c_void, _x: *mut f64, _n: usize) => s::NO_ME;
        }
        }
    };
}
