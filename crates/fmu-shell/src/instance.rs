//! The FMI-agnostic instance: state machine, variable checks, logging rules and FMU states.
//! Safe Rust only; the shells hand it slices and strings.

use std::ffi::{CStr, CString};

use crate::blob::{self, Header};
use crate::ffi::Logger;
use crate::table::{self, Op, State};
use crate::{Causality, Model, StepFailure, VarInfo, VarType, Variability};

/// Which standard an instance was created through (the library exports both).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Version {
    Fmi2,
    Fmi3,
}

/// FMI status, with the codes both standards share.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Relative tolerance for comparing the host's communication point with the FMU's time.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// A variable addressed by a value reference: the whole variable, or (FMI 2.0) one element.
#[derive(Debug, Clone, Copy)]
struct Target {
    var: &'static VarInfo,
    element: Option<usize>,
}

/// The variable that `vr` names in FMI `version` (for FMI 2.0, arrays are flattened to
/// consecutive value references), by reading the list: the definition that the table in
/// [`Instance::resolve`] is built from.
fn scan(variables: &'static [VarInfo], version: Version, vr: u32) -> Option<Target> {
    for var in variables {
        if version == Version::Fmi2 && var.causality == Causality::Independent {
            continue;
        }
        if var.value_reference == vr {
            let element = (version == Version::Fmi2 && var.is_array).then_some(0);
            return Some(Target { var, element });
        }
        if version == Version::Fmi2 && var.is_array {
            let offset = vr.wrapping_sub(var.value_reference) as usize;
            if vr > var.value_reference && offset < var.len {
                return Some(Target {
                    var,
                    element: Some(offset),
                });
            }
        }
    }
    None
}

/// Marks "no variable" and "not an array element" in the table of value references.
const NONE: u32 = u32::MAX;
/// Value references up to this many are looked up in a table; beyond it (a model with sparse,
/// large value references) by reading the list.
const TABLE_MAX: usize = 1 << 16;

/// `(variable index, element)` for every value reference `0 ..= max` (up to `TABLE_MAX`).
fn targets(variables: &'static [VarInfo], version: Version) -> Vec<(u32, u32)> {
    let end = variables
        .iter()
        .map(|v| v.value_reference as usize + v.len.max(1))
        .max()
        .unwrap_or(0)
        .min(TABLE_MAX);
    (0..end as u32)
        .map(|vr| match scan(variables, version, vr) {
            Some(t) => {
                let index = variables
                    .iter()
                    .position(|v| std::ptr::eq(v, t.var))
                    .map_or(NONE, |i| i as u32);
                (index, t.element.map_or(NONE, |e| e as u32))
            }
            None => (NONE, NONE),
        })
        .collect()
}

impl Target {
    fn count(&self) -> usize {
        if self.element.is_some() {
            1
        } else {
            self.var.len
        }
    }
}

fn type_name(version: Version, ty: VarType) -> &'static str {
    match (version, ty) {
        (Version::Fmi2, VarType::Float64) => "Real",
        (Version::Fmi2, VarType::Int32) => "Integer",
        (Version::Fmi2, VarType::Enumeration) => "Enumeration",
        (Version::Fmi3, VarType::Float64) => "Float64",
        (Version::Fmi3, VarType::Int32) => "Int32",
        (Version::Fmi3, VarType::Enumeration) => "Enumeration",
        (_, VarType::Boolean) => "Boolean",
    }
}

/// One variable's values while the instance reads or writes it, so that no get or set
/// allocates: as long as the longest variable.
pub struct Scratch {
    float: Vec<f64>,
    int: Vec<i64>,
}

fn settle(result: Result<Status, Status>) -> Status {
    match result {
        Ok(s) | Err(s) => s,
    }
}

/// How the model holds values: `f64`, or `i64` for every integer type.
pub trait Wide: Copy {
    /// The values of `var` (`now` is the value of the independent variable).
    fn get<M: Model>(model: &M, var: &VarInfo, now: f64, out: &mut [Self]) -> Result<(), String>;
    fn set<M: Model>(model: &mut M, vr: u32, values: &[Self]) -> Result<(), String>;
    fn is_finite(self) -> bool;
}

impl Wide for f64 {
    fn get<M: Model>(model: &M, var: &VarInfo, now: f64, out: &mut [f64]) -> Result<(), String> {
        if var.causality == Causality::Independent {
            out[0] = now;
            return Ok(());
        }
        model.get_f64(var.value_reference, out)
    }
    fn set<M: Model>(model: &mut M, vr: u32, values: &[f64]) -> Result<(), String> {
        model.set_f64(vr, values)
    }
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

impl Wide for i64 {
    fn get<M: Model>(model: &M, var: &VarInfo, _now: f64, out: &mut [i64]) -> Result<(), String> {
        model.get_int(var.value_reference, out)
    }
    fn set<M: Model>(model: &mut M, vr: u32, values: &[i64]) -> Result<(), String> {
        model.set_int(vr, values)
    }
    fn is_finite(self) -> bool {
        true
    }
}

/// A value type of the host's get and set arrays (`fmi2Real`, `fmi2Integer`, `fmi3Int32`, ...).
pub trait Value: Copy + std::fmt::Display {
    type Wide: Wide;
    fn widen(self) -> Self::Wide;
    fn narrow(wide: Self::Wide) -> Self;
    #[doc(hidden)]
    fn scratch(s: &mut Scratch) -> &mut Vec<Self::Wide>;
}

/// A host type that the model holds as it is.
macro_rules! value_as_is {
    ($ty:ty, $scratch:ident) => {
        impl Value for $ty {
            type Wide = $ty;
            fn widen(self) -> $ty {
                self
            }
            fn narrow(wide: $ty) -> $ty {
                wide
            }
            fn scratch(s: &mut Scratch) -> &mut Vec<$ty> {
                &mut s.$scratch
            }
        }
    };
}

value_as_is!(f64, float);
value_as_is!(i64, int);

impl Value for i32 {
    type Wide = i64;
    fn widen(self) -> i64 {
        i64::from(self)
    }
    /// A model value beyond 32 bits (which an Int32 variable cannot hold) saturates.
    fn narrow(wide: i64) -> i32 {
        i32::try_from(wide).unwrap_or(i32::MAX)
    }
    fn scratch(s: &mut Scratch) -> &mut Vec<i64> {
        &mut s.int
    }
}

/// `fmi3Boolean` as the byte the host passes: any non-zero byte is true; the model holds 0 or 1.
impl Value for u8 {
    type Wide = i64;
    fn widen(self) -> i64 {
        i64::from(self != 0)
    }
    fn narrow(wide: i64) -> u8 {
        u8::from(wide != 0)
    }
    fn scratch(s: &mut Scratch) -> &mut Vec<i64> {
        &mut s.int
    }
}

pub struct Instance<M: Model> {
    version: Version,
    /// The host's instance name, byte for byte.
    name: CString,
    logger: Logger,
    logging_on: bool,
    categories: Vec<bool>,
    state: State,
    model: M,
    start_time: f64,
    stop_time: Option<f64>,
    scratch: Scratch,
    last_message: String,
    /// The message of the error that entered the Error state, repeated when a later call is
    /// refused there.
    failure: String,
    /// See [`Instance::resolve`].
    targets: Vec<(u32, u32)>,
}

impl<M: Model> Instance<M> {
    pub fn new(version: Version, name: CString, logger: Logger, logging_on: bool) -> Self {
        let max_len = M::INFO.variables.iter().map(|v| v.len).max().unwrap_or(1);
        Instance {
            version,
            name,
            logger,
            logging_on,
            categories: vec![true; M::INFO.log_categories.len()],
            state: State::Instantiated,
            model: M::instantiate(),
            start_time: 0.0,
            stop_time: None,
            scratch: Scratch {
                float: vec![0.0; max_len],
                int: vec![0; max_len],
            },
            last_message: String::new(),
            failure: String::new(),
            targets: targets(M::INFO.variables, version),
        }
    }

    pub fn version(&self) -> Version {
        self.version
    }
    /// The host's instance name, byte for byte.
    pub fn name(&self) -> &std::ffi::CStr {
        &self.name
    }
    pub(crate) fn logger(&self) -> Logger {
        self.logger
    }
    pub fn state(&self) -> State {
        self.state
    }
    pub fn model(&self) -> &M {
        &self.model
    }
    /// The last message this instance logged (whether or not logging was on).
    pub fn last_message(&self) -> &str {
        &self.last_message
    }
    /// The FMU's current time: the start time plus the model's elapsed time.
    pub fn time(&self) -> f64 {
        self.start_time + self.model.time()
    }

    fn state_name(&self) -> &'static str {
        self.state.name(self.version)
    }

    /// Logs through the host's callback. Errors and Discards are always reported, and in FMI
    /// 2.0 Warnings too; the rest only when logging is on and the category is enabled.
    pub fn log(&mut self, status: Status, category: &str, message: &str) {
        self.last_message.clear();
        self.last_message.push_str(message);
        if status < Status::Error {
            // FMI 2.0's loggingOn switches *debug* logging (fmi2Instantiate, fmi2SetDebugLogging):
            // a Warning, which says the results left the model's validity, still reaches the
            // host with logging off. FMI 3.0's switches all logging ("the logMessage callback
            // function is not called"): there the outputs say it.
            // A Discard refuses a step or a value, which must never be silent: reported like an
            // Error.
            let warning_anyway = (status == Status::Warning && self.version == Version::Fmi2)
                || status == Status::Discard;
            if !self.logging_on && !warning_anyway {
                return;
            }
            let enabled = M::INFO
                .log_categories
                .iter()
                .position(|c| *c == category)
                .map(|i| self.categories[i])
                .unwrap_or(true);
            if !enabled {
                return;
            }
        }
        self.logger
            .log(&self.name, status as i32, category, message);
    }

    /// Logs an error, enters the Error state and returns Error.
    pub fn error(&mut self, message: String) -> Status {
        self.log(Status::Error, "logStatusError", &message);
        if self.state != State::Error {
            self.failure = message;
        }
        self.state = State::Error;
        Status::Error
    }

    fn discard(&mut self, message: String) -> Status {
        self.log(Status::Discard, "logStatusDiscard", &message);
        Status::Discard
    }

    /// The state-machine check every instance function starts with.
    pub fn begin(&mut self, f: &str, op: Op) -> Result<(), Status> {
        if self.logging_on {
            self.log(Status::Ok, "logCalls", f);
        }
        if table::is_allowed(self.version, op, self.state) {
            Ok(())
        } else if self.state == State::Error {
            let m = format!(
                "{f}: not allowed in state {}: an earlier call failed ({}); only a reset or \
                 freeing the instance leaves this state",
                self.state_name(),
                self.failure
            );
            Err(self.error(m))
        } else {
            Err(self.error(format!("{f}: not allowed in state {}", self.state_name())))
        }
    }

    /// Refuses a NULL array argument whose count is not 0.
    pub fn null_arg(&mut self, f: &str, arg: &str, n: usize) -> Status {
        self.error(format!("{f}: argument {arg} is NULL but its count is {n}"))
    }

    /// Refuses a function this FMU does not implement (other interface types, undeclared
    /// capabilities).
    pub fn unsupported(&mut self, f: &str, why: &str) -> Status {
        self.error(format!("{f}: not supported by this FMU ({why})"))
    }

    /// Called after a panic was caught inside `f`: the instance may be half-updated.
    pub fn panicked(&mut self, f: &str, what: &str) -> Status {
        self.error(format!(
            "{f}: internal error (panic: {what}); the instance is in the Error state"
        ))
    }

    /// The variable (and FMI 2.0 array element) that `vr` names: one look-up in the table
    /// built by [`scan`] when the instance was made, so that a get or set of one variable
    /// does not read through the whole variable list.
    fn resolve(&self, vr: u32) -> Option<Target> {
        match self.targets.get(vr as usize) {
            Some(&(var, element)) if var != NONE => Some(Target {
                var: &M::INFO.variables[var as usize],
                element: (element != NONE).then_some(element as usize),
            }),
            Some(_) => None,
            None if self.targets.len() == TABLE_MAX => scan(M::INFO.variables, self.version, vr),
            None => None,
        }
    }

    fn display(&self, t: &Target) -> String {
        match t.element {
            Some(i) => format!("{}[{}]", t.var.name, i + 1),
            None => t.var.name.to_string(),
        }
    }

    fn lookup(
        &mut self,
        f: &str,
        vr: u32,
        ty_label: &str,
        accepts: &[VarType],
    ) -> Result<Target, Status> {
        let Some(t) = self.resolve(vr) else {
            return Err(self.error(format!("{f}: unknown value reference {vr}")));
        };
        if !accepts.contains(&t.var.ty) {
            let name = self.display(&t);
            let actual = type_name(self.version, t.var.ty);
            return Err(self.error(format!(
                "{f}: variable {name} (value reference {vr}) is of type {actual}, not {ty_label}"
            )));
        }
        Ok(t)
    }

    fn check_count(&mut self, f: &str, needed: usize, given: usize) -> Result<(), Status> {
        if needed == given {
            Ok(())
        } else {
            Err(self.error(format!(
                "{f}: nValues = {given} does not match the {needed} values of the given variables"
            )))
        }
    }

    /// Checks every value reference and returns the number of values they address. The calls
    /// that follow resolve again instead of collecting targets, so that no call allocates.
    fn count_values(
        &mut self,
        f: &str,
        label: &str,
        accepts: &[VarType],
        vrs: &[u32],
        settable: bool,
    ) -> Result<usize, Status> {
        let mut needed = 0;
        for &vr in vrs {
            if settable {
                M::panic_hook(vr);
            }
            let t = self.lookup(f, vr, label, accepts)?;
            if settable {
                if let Err(m) = self.settable(&t) {
                    return Err(self.error(format!("{f}: {m}")));
                }
            }
            needed += t.count();
        }
        Ok(needed)
    }

    fn target(&mut self, f: &str, vr: u32) -> Result<Target, Status> {
        match self.resolve(vr) {
            Some(t) => Ok(t),
            None => Err(self.error(format!("{f}: unknown value reference {vr}"))),
        }
    }

    /// Reads variables of the types in `accepts` (whole arrays in FMI 3.0, elements in FMI 2.0)
    /// into the host's array, one variable at a time through a scratch buffer of the longest
    /// variable's size: nothing is allocated, whatever the counts.
    pub fn get<T: Value>(
        &mut self,
        f: &str,
        label: &str,
        accepts: &[VarType],
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        let now = self.time();
        let checked = self
            .count_values(f, label, accepts, vrs, false)
            .and_then(|needed| self.check_count(f, needed, out.len()));
        settle(checked.and_then(|()| {
            self.read(f, vrs, out, |m, var, buf| T::Wide::get(m, var, now, buf))
                .map(|()| Status::Ok)
        }))
    }

    /// The loop of every get: `get` fills a variable's elements, the host receives the ones
    /// its value references name.
    fn read<T: Value>(
        &mut self,
        f: &str,
        vrs: &[u32],
        out: &mut [T],
        get: impl Fn(&M, &'static VarInfo, &mut [T::Wide]) -> Result<(), String>,
    ) -> Result<(), Status> {
        let mut buf = std::mem::take(T::scratch(&mut self.scratch));
        let mut pos = 0;
        let mut result = Ok(());
        for &vr in vrs {
            let t = match self.target(f, vr) {
                Ok(t) => t,
                Err(s) => {
                    result = Err(s);
                    break;
                }
            };
            let (n, from) = (t.count(), t.element.unwrap_or(0));
            let all = &mut buf[..t.var.len];
            if let Err(m) = get(&self.model, t.var, all) {
                result = Err(self.error(format!("{f}: {m}")));
                break;
            }
            for (o, w) in out[pos..pos + n].iter_mut().zip(&all[from..from + n]) {
                *o = T::narrow(*w);
            }
            pos += n;
        }
        *T::scratch(&mut self.scratch) = buf;
        result
    }

    /// Whether the variable may be set now; the message says why not (built only then: this
    /// runs on every set).
    fn settable(&self, t: &Target) -> Result<(), String> {
        let v = t.var;
        if v.variability == Variability::Constant {
            return Err(format!("cannot set constant {}", self.display(t)));
        }
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter => match self.state {
                State::Instantiated | State::InitializationMode => Ok(()),
                _ if v.variability == Variability::Tunable => Ok(()),
                _ => Err(format!(
                    "cannot set fixed parameter {} after initialization (state {})",
                    self.display(t),
                    self.state_name()
                )),
            },
            other => Err(format!("cannot set {} {}", other.as_str(), self.display(t))),
        }
    }

    /// Sets inputs and parameters of the types in `accepts`. Nothing is taken when any value is
    /// refused before the model sees it; a NaN or infinity gives Discard.
    pub fn set<T: Value>(
        &mut self,
        f: &str,
        label: &str,
        accepts: &[VarType],
        vrs: &[u32],
        values: &[T],
    ) -> Status {
        let checked = self
            .count_values(f, label, accepts, vrs, true)
            .and_then(|needed| self.check_count(f, needed, values.len()));
        settle(
            checked.and_then(|()| match self.first_non_finite(f, vrs, values)? {
                Some(refusal) => Ok(refusal),
                None => self.write(f, vrs, values).map(|()| Status::Ok),
            }),
        )
    }

    /// Discard for the first value that is not finite, before anything is set.
    fn first_non_finite<T: Value>(
        &mut self,
        f: &str,
        vrs: &[u32],
        values: &[T],
    ) -> Result<Option<Status>, Status> {
        let mut pos = 0;
        for &vr in vrs {
            let t = self.target(f, vr)?;
            let n = t.count();
            if let Some(bad) = values[pos..pos + n].iter().find(|x| !x.widen().is_finite()) {
                let name = self.display(&t);
                return Ok(Some(self.discard(format!(
                    "{f}: refused the non-finite value {bad} for {name}; nothing was set, the previous values are kept"
                ))));
            }
            pos += n;
        }
        Ok(None)
    }

    /// The loop of every set: a whole variable is handed to the model at once; an FMI 2.0
    /// element is written into the variable's current values.
    fn write<T: Value>(&mut self, f: &str, vrs: &[u32], values: &[T]) -> Result<(), Status> {
        let mut buf = std::mem::take(T::scratch(&mut self.scratch));
        let mut pos = 0;
        let mut result = Ok(());
        for &vr in vrs {
            let t = match self.target(f, vr) {
                Ok(t) => t,
                Err(s) => {
                    result = Err(s);
                    break;
                }
            };
            let (n, vr) = (t.count(), t.var.value_reference);
            let all = &mut buf[..t.var.len];
            let r = match t.element {
                Some(i) => T::Wide::get(&self.model, t.var, 0.0, all).and_then(|()| {
                    all[i] = values[pos].widen();
                    T::Wide::set(&mut self.model, vr, all)
                }),
                None => {
                    for (b, v) in all.iter_mut().zip(&values[pos..pos + n]) {
                        *b = v.widen();
                    }
                    T::Wide::set(&mut self.model, vr, all)
                }
            };
            if let Err(m) = r {
                result = Err(self.error(format!("{f}: {m}")));
                break;
            }
            pos += n;
        }
        *T::scratch(&mut self.scratch) = buf;
        result
    }

    /// Get/set of a type the model has no variables of: only an empty call succeeds.
    pub fn no_such_type(&mut self, f: &str, label: &str, vrs: &[u32]) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(&vr) => match self.lookup(f, vr, label, &[]) {
                Ok(_) => Status::Ok,
                Err(s) => s,
            },
        }
    }

    /// The host's categories are read twice (checked, then applied) instead of being
    /// collected: their count is the host's.
    pub fn set_debug_logging<'a>(
        &mut self,
        f: &str,
        on: bool,
        categories: impl Iterator<Item = Option<&'a CStr>> + Clone,
    ) -> Status {
        let known = |c: &CStr, k: &str| c.to_bytes() == k.as_bytes();
        for c in categories.clone() {
            let Some(c) = c else {
                let n = categories.clone().count();
                return self.null_arg(f, "categories", n);
            };
            if !M::INFO.log_categories.iter().any(|k| known(c, k)) {
                return self.error(format!(
                    "{f}: unknown log category \"{}\" (known: {})",
                    c.to_string_lossy(),
                    M::INFO.log_categories.join(", ")
                ));
            }
        }
        let all = categories.clone().next().is_none();
        self.logging_on = on;
        for (i, k) in M::INFO.log_categories.iter().enumerate() {
            self.categories[i] = all || categories.clone().any(|c| c.is_some_and(|c| known(c, k)));
        }
        Status::Ok
    }

    /// fmi2SetupExperiment / the arguments of fmi3EnterInitializationMode. The standard leaves
    /// the meaning of a defined tolerance to the FMU (this one has no error-controlled
    /// solver); a tolerance that is not a positive finite number is refused all the same.
    pub fn setup_experiment(
        &mut self,
        f: &str,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return self.error(format!(
                "{f}: tolerance must be a positive finite number when toleranceDefined is true, got {tol}; nothing was set"
            ));
        }
        if !start.is_finite() {
            return self.error(format!("{f}: startTime must be finite, got {start}"));
        }
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return self.error(format!(
                    "{f}: stopTime must be finite and >= startTime = {start}, got {stop}"
                ));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.state = State::InitializationMode;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self, f: &str) -> Status {
        self.model.set_start_time(self.start_time);
        match self.model.exit_initialization() {
            Ok(()) => {
                self.state = State::StepMode;
                // Parameters outside the model's validity range are worth a warning right away.
                match self.model.validity_warning() {
                    Some(w) => {
                        self.log(Status::Warning, "logStatusWarning", &format!("{f}: {w}"));
                        Status::Warning
                    }
                    None => Status::Ok,
                }
            }
            Err(m) => self.error(format!("{f}: {m}")),
        }
    }

    pub fn terminate(&mut self, f: &str) -> Status {
        self.state = State::Terminated;
        match self.model.final_warning() {
            Some(w) => {
                self.log(Status::Warning, "logStatusWarning", &format!("{f}: {w}"));
                Status::Warning
            }
            None => Status::Ok,
        }
    }

    pub fn reset(&mut self) -> Status {
        self.model.reset();
        self.state = State::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        Status::Ok
    }

    /// One communication step from `t` by `h`. Returns the status; on Discard the state is that
    /// of the last good communication point (FMI 2.0: the instance is then in StepFailed).
    pub fn do_step(&mut self, f: &str, t: f64, h: f64) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self.error(format!("{f}: communicationStepSize must be > 0, got {h}"));
        }
        let now = self.time();
        let scale = now.abs().max(t.abs()).max(h);
        if !t.is_finite() || (t - now).abs() > TIME_TOLERANCE * scale {
            return self.error(format!(
                "{f}: currentCommunicationPoint = {t} does not match the FMU's time {now}"
            ));
        }
        if let Some(stop) = self.stop_time {
            if now + h > stop + TIME_TOLERANCE * stop.abs().max(h) {
                return self.error(format!(
                    "{f}: the step to {} passes the stop time {stop}",
                    now + h
                ));
            }
        }
        if let Err(m) = self.model.step_budget(h) {
            return self.discarded(f, now, h, &m);
        }
        match self.model.step(h) {
            Ok(()) => match self.model.validity_warning() {
                Some(w) => {
                    self.log(Status::Warning, "logStatusWarning", &format!("{f}: {w}"));
                    Status::Warning
                }
                None => Status::Ok,
            },
            Err(StepFailure::Discard(m)) => self.discarded(f, now, h, &m),
            Err(StepFailure::Error(m)) => self.error(format!("{f}: {m}")),
        }
    }

    /// A step refused or rolled back by the model: Discard, with the state of the last
    /// communication point (FMI 2.0: StepFailed, fmi2LastSuccessfulTime is `now`). `why` says
    /// what happened and which input or argument caused it; the rest of the message is said
    /// here, once.
    fn discarded(&mut self, f: &str, now: f64, h: f64, why: &str) -> Status {
        if self.version == Version::Fmi2 {
            self.state = State::StepFailed;
        }
        self.discard(format!(
            "{f}: step from t = {now} by {h} discarded: {why}; the state is kept at t = {now}"
        ))
    }

    /// FMI 2.0 fmi2SetRealInputDerivatives.
    pub fn set_input_derivatives(
        &mut self,
        f: &str,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        if !M::INFO.fmi2_can_interpolate_inputs {
            return self.unsupported(f, "canInterpolateInputs = false");
        }
        for (k, &vr) in vrs.iter().enumerate() {
            let t = match self.lookup(f, vr, "Real", &[VarType::Float64]) {
                Ok(t) => t,
                Err(s) => return s,
            };
            if t.var.causality != Causality::Input || t.element.is_some() {
                let name = self.display(&t);
                return self.error(format!("{f}: {name} is not an input"));
            }
            if orders[k] != 1 {
                let name = self.display(&t);
                return self.error(format!(
                    "{f}: derivative order {} of {name} is not supported (only order 1)",
                    orders[k]
                ));
            }
            if !values[k].is_finite() {
                let name = self.display(&t);
                return self.error(format!(
                    "{f}: refused the non-finite derivative {} of {name}; the previous one is kept",
                    values[k]
                ));
            }
        }
        for (k, &vr) in vrs.iter().enumerate() {
            if let Err(m) = self.model.set_input_derivative(vr, values[k]) {
                return self.error(format!("{f}: {m}"));
            }
        }
        Status::Ok
    }

    /// fmi2GetRealOutputDerivatives / fmi3GetOutputDerivatives.
    pub fn get_output_derivatives(
        &mut self,
        f: &str,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Status {
        let max = M::INFO.max_output_derivative_order;
        let label = type_name(self.version, VarType::Float64);
        let mut needed = 0;
        for (k, &vr) in vrs.iter().enumerate() {
            let t = match self.lookup(f, vr, label, &[VarType::Float64]) {
                Ok(t) => t,
                Err(s) => return s,
            };
            if t.var.causality != Causality::Output {
                let name = self.display(&t);
                return self.error(format!("{f}: {name} is not an output"));
            }
            let order = orders[k];
            if order < 1 || i64::from(order) > i64::from(max) {
                let name = self.display(&t);
                return self.error(format!(
                    "{f}: derivative order {order} of {name} is not supported (maxOutputDerivativeOrder = {max})"
                ));
            }
            needed += t.count();
        }
        let checked = self.check_count(f, needed, values.len());
        settle(checked.and_then(|()| {
            self.read(f, vrs, values, |m, var, buf| {
                m.get_output_derivative(var.value_reference, buf)
            })
            .map(|()| Status::Ok)
        }))
    }

    /// fmi3GetNumberOfVariableDependencies: outputs are declared without dependencies.
    pub fn number_of_dependencies(&mut self, f: &str, vr: u32) -> Result<usize, Status> {
        let Some(t) = self.resolve(vr) else {
            return Err(self.error(format!("{f}: unknown value reference {vr}")));
        };
        if t.var.causality == Causality::Output {
            Ok(0)
        } else {
            let name = self.display(&t);
            Err(self.error(format!(
                "{f}: {name} is not an output; dependencies are declared for outputs only"
            )))
        }
    }

    /// Writes the complete state of the instance into `out`.
    pub fn save_state(&mut self, out: &mut Vec<u8>) {
        let header = Header {
            version: self.version,
            state: self.state,
            start_time: self.start_time,
            stop_time: self.stop_time,
        };
        let model = &self.model;
        blob::encode(out, M::INFO.instantiation_token, &header, |o| {
            model.encode_state(o)
        });
    }

    /// Restores a state written by [`Instance::save_state`] (of this or another instance of the
    /// same FMU, in this or another process).
    pub fn restore_state(&mut self, f: &str, bytes: &[u8]) -> Status {
        let (header, payload) = match decode_for::<M>(self.version, bytes) {
            Ok(x) => x,
            Err(m) => return self.error(format!("{f}: {m}")),
        };
        if let Err(m) = self.model.decode_state(payload) {
            return self.error(format!("{f}: {m}"));
        }
        self.model.set_start_time(header.start_time);
        self.state = header.state;
        self.start_time = header.start_time;
        self.stop_time = header.stop_time;
        Status::Ok
    }

    /// Checks a serialized state completely (the model decodes it into a scratch model) without
    /// touching this instance's state.
    pub fn check_serialized(&mut self, f: &str, bytes: &[u8]) -> Status {
        match check_state_bytes::<M>(self.version, bytes) {
            Ok(()) => Status::Ok,
            Err(m) => self.error(format!("{f}: {m}")),
        }
    }
}

/// The instantiation token (argument `arg` of `f`) must be this FMU's.
pub(crate) fn check_token<M: Model>(f: &str, arg: &str, token: Option<&str>) -> Result<(), String> {
    if token == Some(M::INFO.instantiation_token) {
        return Ok(());
    }
    Err(format!(
        "{f}: {arg} {} does not match this FMU's {} (a different modelDescription.xml?)",
        token.map_or("NULL".to_string(), |t| format!("\"{t}\"")),
        M::INFO.instantiation_token
    ))
}

/// The complete check of a serialized FMU state, as `DeserializeFMUState` does it: format,
/// checksum, instantiation token, instance state, and the model's own decoding (into a scratch
/// model). The entry point for fuzzing the deserializer.
pub fn check_state_bytes<M: Model>(version: Version, bytes: &[u8]) -> Result<(), String> {
    let (_, payload) = decode_for::<M>(version, bytes)?;
    let mut scratch = M::instantiate();
    scratch.decode_state(payload)
}

/// The header and payload of a state of this FMU for an instance of `version`: a state made
/// through the other FMI version is refused (the versions hold inputs differently: an FMI 2.0
/// state may carry an input derivative, which an FMI 3.0 instance could never clear).
fn decode_for<M: Model>(version: Version, bytes: &[u8]) -> Result<(Header, &[u8]), String> {
    let (h, payload) = blob::decode(bytes, M::INFO.instantiation_token)?;
    if h.version != version {
        return Err(format!(
            "the FMU state was made by an {} instance of this FMU; an {} instance cannot take it \
             (the versions hold inputs differently); nothing was restored",
            version_name(h.version),
            version_name(version)
        ));
    }
    if !State::of(version).contains(&h.state) {
        return Err(format!(
            "the FMU state was saved in state {}, which this FMI version does not have",
            h.state.name(version)
        ));
    }
    Ok((h, payload))
}

fn version_name(v: Version) -> &'static str {
    match v {
        Version::Fmi2 => "FMI 2.0",
        Version::Fmi3 => "FMI 3.0",
    }
}

#[cfg(test)]
mod resolve_tests {
    use super::{scan, targets, Version, NONE};
    use crate::{Causality, Initial, VarInfo, VarType, Variability};

    const fn v(vr: u32, causality: Causality, len: usize) -> VarInfo {
        VarInfo {
            value_reference: vr,
            name: "v",
            ty: VarType::Float64,
            causality,
            variability: Variability::Continuous,
            initial: Initial::Calculated,
            len,
            is_array: len > 1,
        }
    }

    // An independent variable (not an FMI 2.0 variable), a gap, an array that FMI 2.0
    // flattens, and a value reference after it.
    static VARS: &[VarInfo] = &[
        v(0, Causality::Independent, 1),
        v(1, Causality::Output, 1),
        v(4, Causality::Output, 3),
        v(7, Causality::Input, 1),
    ];

    #[test]
    fn the_table_names_the_same_variable_as_the_list() {
        for version in [Version::Fmi2, Version::Fmi3] {
            let table = targets(VARS, version);
            assert_eq!(table.len(), 8);
            for vr in 0..12u32 {
                let from_list = scan(VARS, version, vr).map(|t| {
                    let i = VARS.iter().position(|v| std::ptr::eq(v, t.var));
                    (i.map(|i| i as u32), t.element.map(|e| e as u32))
                });
                let from_table = table
                    .get(vr as usize)
                    .and_then(|&(i, e)| (i != NONE).then_some((Some(i), (e != NONE).then_some(e))));
                assert_eq!(from_table, from_list, "{version:?}, value reference {vr}");
            }
        }
        // FMI 2.0: the array's elements are 4, 5, 6; FMI 3.0: only 4 names it.
        assert_eq!(targets(VARS, Version::Fmi2)[5], (2, 1));
        assert_eq!(targets(VARS, Version::Fmi3)[5], (NONE, NONE));
        assert_eq!(targets(VARS, Version::Fmi2)[0], (NONE, NONE));
    }
}
