//! Generic FMI 2.0 / FMI 3.0 co-simulation layer.
//!
//! Three layers, one direction:
//! - a model (anything implementing [`Model`]: variables, parameters, step, state bytes), safe
//!   Rust without FMI types;
//! - [`Instance`]: FMI-agnostic; the one state machine ([`table`]), the variable table checks,
//!   the logging rules and the FMU state format ([`blob`]). Everything here is safe Rust;
//! - two thin C-ABI shells, [`fmi2`] and [`fmi3`], that turn pointers into slices (through the one
//!   pointer-helper module, [`ffi`]), catch every panic and map statuses. The exported symbols come
//!   from [`export_fmu!`], invoked once per FMU library.
//!
//! ```text
//! host ──fmi2DoStep(c, t, h, _)──> fmi2_exports::fmi2DoStep      (export_fmu!, one per library)
//!                                    └─ fmi2::do_step::<M>         (ffi::with_instance: c looked up
//!                                         │                         in the registry, busy flag,
//!                                         │                         version check, catch_unwind)
//!                                         ├─ Instance::begin       (table: legal in this state? else
//!                                         │                         Error "fmi2DoStep: not allowed in
//!                                         │                         state X", state := Error)
//!                                         └─ Instance::do_step     (h > 0, t == time within 1e-9 rel.,
//!                                              │                    stop time, M::step_budget;
//!                                              │                    Discard keeps the state)
//!                                              └─ M::step(h)       (the model, e.g. Rod::advance)
//! fmi2GetReal(c, vr[], n, v[]) ─> ffi::slice() (NULL with n > 0 is Error) ─> Instance::get
//!                                  (value reference -> VarInfo, type, count) ─> M::get_f64
//! fmi3GetFMUState / fmi2GetFMUstate ─> Instance::save_state ─> blob::encode(M::encode_state)
//! ```
//!
//! # A new FMU
//! 1. Write its FMI 3.0 `modelDescription.xml` (declare the log categories
//!    `fmu_build::RUNTIME_LOG_CATEGORIES`; units only through `Float64Type`s).
//! 2. A `build.rs` that writes `fmu_build::rust_tables(&xml)` to `$OUT_DIR` (and fails on
//!    `Err`); `include!` it in the model file: it gives `MODEL: ModelInfo`, `vr::*`, `start::*`
//!    and one module per enumeration type.
//! 3. Implement [`Model`] for the model (`const INFO: ModelInfo = MODEL;`) and invoke
//!    `fmu_shell::export_fmu!(MyModel);` once. The library (crate-type `cdylib`) then exports
//!    every function of both headers; `fmu_build::fmi2_description` gives the FMI 2.0 XML.

/// Runs a shell function's body on the instance behind the handle `$c`, for the model `M` and
/// the version `V` of the calling shell module, and gives its status as the C int.
macro_rules! with {
    ($c:expr, $f:expr, $body:expr) => {{
        let body = $body;
        $crate::ffi::with_instance::<M>($c, V, $f, body) as ::std::ffi::c_int
    }};
}

pub mod blob;
pub mod ffi;
pub mod fmi2;
pub mod fmi3;
mod instance;
pub mod kit;
pub mod registry;
pub mod table;

pub use instance::{check_state_bytes, Instance, Status, Version};
pub use table::{Op, State};

/// Scalar type of a variable (the subset the shells support).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Float64,
    Int32,
    /// FMI 2.0 `fmi2GetInteger`, FMI 3.0 `fmi3GetInt64`.
    Enumeration,
    /// FMI 2.0 `fmi2GetBoolean` (an `int`), FMI 3.0 `fmi3GetBoolean` (a byte); the model holds
    /// it as an integer, 0 or 1 (`Model::get_int`, `Model::set_int`).
    Boolean,
}

/// Writes the `impl` of a variable attribute enum: its XML spelling both ways.
macro_rules! xml_names {
    ($ty:ident { $($variant:ident = $xml:literal),* $(,)? }) => {
        impl $ty {
            /// Every value, in the order of the standard.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),*];

            /// The attribute value in `modelDescription.xml`.
            pub fn xml_name(self) -> &'static str {
                match self {
                    $($ty::$variant => $xml),*
                }
            }

            /// The value an attribute text names, if any.
            pub fn from_xml(text: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|v| v.xml_name() == text)
            }
        }
    };
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

xml_names!(Causality {
    Parameter = "parameter",
    CalculatedParameter = "calculatedParameter",
    Input = "input",
    Output = "output",
    Local = "local",
    Independent = "independent",
});

impl Causality {
    /// The causality in words, for messages.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculated parameter",
            Self::Input => "input",
            Self::Output => "output",
            Self::Local => "local variable",
            Self::Independent => "independent variable",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

xml_names!(Variability {
    Constant = "constant",
    Fixed = "fixed",
    Tunable = "tunable",
    Discrete = "discrete",
    Continuous = "continuous",
});

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
    /// The independent variable has no `initial`.
    None,
}

xml_names!(Initial {
    Exact = "exact",
    Approx = "approx",
    Calculated = "calculated",
    None = "",
});

/// One row of the variable table, generated by `fmu-build` from the model description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VarInfo {
    pub value_reference: u32,
    pub name: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    /// Elements (1 for a scalar). In FMI 2.0 element `i` has value reference
    /// `value_reference + i` and name `name[i + 1]`.
    pub len: usize,
    pub is_array: bool,
}

/// What the shells need to know about an FMU, generated by `fmu-build`.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    pub model_identifier: &'static str,
    pub instantiation_token: &'static str,
    pub variables: &'static [VarInfo],
    pub log_categories: &'static [&'static str],
    pub max_output_derivative_order: u32,
    pub fmi2_can_interpolate_inputs: bool,
    pub can_get_and_set_state: bool,
    pub can_serialize_state: bool,
}

/// A communication step that did not succeed; the model's state must be unchanged.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The step would leave the model's domain (e.g. a non-finite solution): FMI Discard.
    Discard(String),
    /// The step cannot be taken at all: FMI Error.
    Error(String),
}

/// A simulation model behind the FMI layer. Value references are those of [`Model::INFO`]; the
/// instance has already checked the state machine, the value reference, the variable's type and
/// causality, the number of values and that every Float64 is finite before it calls a setter.
/// Time is measured from the start of the simulation (the instance adds the host's start time).
pub trait Model: Sized + Send + 'static {
    const INFO: ModelInfo;

    /// A model with every variable at its start value (state Instantiated).
    fn instantiate() -> Self;

    /// Back to the freshly instantiated state. The default builds a new model.
    fn reset(&mut self) {
        *self = Self::instantiate();
    }

    /// Values of a Float64 variable; `out.len()` is the variable's number of elements.
    fn get_f64(&self, vr: u32, out: &mut [f64]) -> Result<(), String>;
    /// Sets an input or parameter. An `Err` refuses the value (e.g. out of range): the message
    /// names the variable and the valid range, and the old value must be kept.
    fn set_f64(&mut self, vr: u32, values: &[f64]) -> Result<(), String>;
    /// Values of an Int32 or Enumeration variable.
    fn get_int(&self, vr: u32, out: &mut [i64]) -> Result<(), String>;
    fn set_int(&mut self, vr: u32, values: &[i64]) -> Result<(), String>;

    /// First time derivative of an input from now on (FMI 2.0 `fmi2SetRealInputDerivatives`); a
    /// later `set_f64` of that input resets it to 0.
    fn set_input_derivative(&mut self, vr: u32, derivative: f64) -> Result<(), String> {
        let _ = (vr, derivative);
        Err("input derivatives are not supported".into())
    }
    /// First time derivative of an output at the current time.
    fn get_output_derivative(&self, vr: u32, out: &mut [f64]) -> Result<(), String> {
        let _ = (vr, out);
        Err("output derivatives are not supported".into())
    }

    /// The host's start time (the model's time 0), told before `exit_initialization` and after
    /// an FMU state is restored; for outputs that report absolute times. Default: ignored.
    fn set_start_time(&mut self, start_time: f64) {
        let _ = start_time;
    }

    /// End of initialization: validate the parameters and build the simulation state.
    fn exit_initialization(&mut self) -> Result<(), String>;
    /// Advances by `h > 0` (finite, checked by the instance).
    fn step(&mut self, h: f64) -> Result<(), StepFailure>;
    /// Refuses, before any work, a step of `h` whose work would exceed what one call may take;
    /// the message gives both (the instance turns it into Discard and keeps the state). The
    /// default takes every step.
    fn step_budget(&self, h: f64) -> Result<(), String> {
        let _ = h;
        Ok(())
    }
    /// Time since the start of the simulation.
    fn time(&self) -> f64;
    /// A warning to log once, when the solution (after a step) or the parameters (at the end of
    /// initialization) leave the model's validity range.
    fn validity_warning(&mut self) -> Option<String> {
        None
    }

    /// A warning to log once at the end of the simulation (`fmi2Terminate` / `fmi3Terminate`),
    /// for a validity check that the steps make only on what they have computed so far.
    fn final_warning(&mut self) -> Option<String> {
        None
    }

    /// Appends the complete state (parameters included) to `out`.
    fn encode_state(&self, out: &mut Vec<u8>);
    /// Replaces the state by one written by `encode_state`. On `Err` the model is unchanged.
    fn decode_state(&mut self, bytes: &[u8]) -> Result<(), String>;

    /// Test hook: a set of this value reference panics (only with the `panic-injection` feature
    /// or in this crate's tests), to prove that no panic crosses the C boundary.
    #[doc(hidden)]
    fn panic_hook(vr: u32) {
        #[cfg(any(test, feature = "panic-injection"))]
        if vr == PANIC_VR {
            #[allow(clippy::panic)]
            {
                panic!("injected panic (value reference {vr})");
            }
        }
        let _ = vr;
    }
}

/// The value reference whose set panics when panic injection is enabled.
pub const PANIC_VR: u32 = 0xDEAD_BEEF;

/// Exports every function of the FMI 2.0 and FMI 3.0 headers for one model. Invoke once per
/// library: `fmu_shell::export_fmu!(MyModel);`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[doc(hidden)]
        pub type __FmuShellModel = $model;
        /// The FMI 2.0 functions of this FMU, exported as C symbols.
        #[allow(non_snake_case)]
        pub mod fmi2_exports {
            $crate::__export_fmi2!(super::__FmuShellModel);
        }
        /// The FMI 3.0 functions of this FMU, exported as C symbols.
        #[allow(non_snake_case)]
        pub mod fmi3_exports {
            $crate::__export_fmi3!(super::__FmuShellModel);
        }
    };
}

/// Writes the exported C functions of one version from their signatures, one arm per shape:
/// `safe` functions that need no model and no pointer, `model` functions forwarded to the
/// shell function of the same role for the model, `other` get and set functions of a value type
/// the model has none of (FMI 3.0: `(instance, vr, nvr, values, nValues)`, handled by
/// `other_type`), and `unsupported` functions that log why and return Error through the
/// instance. `other` and `unsupported` functions pass their own name as the function name.
#[doc(hidden)]
#[macro_export]
macro_rules! __forward {
    ($m:ty, $s:ident;
     safe { $(fn $sname:ident($($sa:ident: $st:ty),*) -> $sret:ty => $starget:ident($($sarg:expr),*);)* }
     model { $(fn $name:ident($($a:ident: $t:ty),*) $(-> $ret:ty)? => $target:ident($($arg:expr),*);)* }
     $(other { $(fn $oname:ident($op:ident, $label:literal, $vt:ty);)* })?
     unsupported { $(fn $uname:ident($uc:ident: $uct:ty $(, $ua:ident: $ut:ty)*) => $why:expr;)* }
    ) => {
        $(
            #[no_mangle]
            #[allow(clippy::too_many_arguments)]
            pub extern "C" fn $sname($($sa: $st),*) -> $sret {
                $s::$starget($($sarg),*)
            }
        )*
        $(
            /// # Safety
            /// The calling convention of the FMI function of this name.
            #[no_mangle]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name($($a: $t),*) $(-> $ret)? {
                // SAFETY: the FMI calling convention, which the shell function requires.
                unsafe { $s::$target::<$m>($($arg),*) }
            }
        )*
        $($(
            /// # Safety
            /// The calling convention of the FMI function of this name.
            #[no_mangle]
            pub unsafe extern "C" fn $oname(
                c: *mut ::std::ffi::c_void,
                vr: *const u32,
                nvr: usize,
                _values: $vt,
                _n_values: usize,
            ) -> ::std::ffi::c_int {
                // SAFETY: the FMI calling convention on the instance and the value references.
                unsafe { $s::other_type::<$m>(c, stringify!($oname), $op, $label, vr, nvr) }
            }
        )*)?
        $(
            /// # Safety
            /// The calling convention of the FMI function of this name.
            #[no_mangle]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn $uname($uc: $uct $(, $ua: $ut)*) -> ::std::ffi::c_int {
                // SAFETY: the FMI calling convention on the instance handle.
                unsafe { $s::unsupported::<$m>($uc, stringify!($uname), $why) }
            }
        )*
    };
}

#[cfg(test)]
mod tests;
