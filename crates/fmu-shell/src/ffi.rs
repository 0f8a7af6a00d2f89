//! The one pointer-helper module: every conversion of a host pointer into a Rust reference, the
//! handles of instances and FMU states (kept in [`registry`]), and the calls back into the host,
//! live here. A null pointer with a count of 0 is an empty slice;
//! a null (or misaligned) pointer with a count above 0 is refused.

use std::any::TypeId;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::MutexGuard;

use crate::instance::{Status, Value};
use crate::registry::{self, InstanceEntry, StateEntry};
use crate::{Instance, Model, Op, VarType, Version};

/// FMI 2.0 logger: variadic, `message` is a printf format.
pub type Fmi2LoggerFn = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// FMI 3.0 log message callback: `message` is plain text.
pub type Fmi3LogFn = unsafe extern "C" fn(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

/// The host's logging callback and the environment pointer to hand back on every call.
#[derive(Debug, Clone, Copy)]
pub enum Logger {
    None,
    Fmi2 {
        callback: Fmi2LoggerFn,
        env: *mut c_void,
    },
    Fmi3 {
        callback: Fmi3LogFn,
        env: *mut c_void,
    },
}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}

impl Logger {
    /// Calls the host's logger. The instance name goes to an FMI 2.0 logger byte for byte as
    /// the host gave it (FMI 3.0 loggers take no name).
    pub fn log(&self, instance_name: &CStr, status: c_int, category: &str, message: &str) {
        let category = c_text(category);
        let message = c_text(message);
        match *self {
            Logger::None => {}
            Logger::Fmi2 { callback, env } => {
                let name = instance_name;
                // SAFETY: the host gave this callback for this instance; every string is a valid
                // NUL-terminated C string that outlives the call, and the message is passed as
                // the argument of a "%s" format, so a '%' in it is never interpreted.
                unsafe {
                    callback(
                        env,
                        name.as_ptr(),
                        status,
                        category.as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    )
                }
            }
            Logger::Fmi3 { callback, env } => {
                // SAFETY: the host gave this callback for this instance; both strings are valid
                // NUL-terminated C strings that outlive the call.
                unsafe { callback(env, status, category.as_ptr(), message.as_ptr()) }
            }
        }
    }
}

/// A host array of `n` elements as a slice; `None` if it is null (or misaligned) with `n > 0`.
///
/// # Safety
/// When `p` is non-null and `n > 0`, `p` must point to `n` initialized elements that stay valid
/// and unaliased by writes for `'a` (the FMI calling convention for input arrays).
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null()
        || !p.is_aligned()
        || n.checked_mul(std::mem::size_of::<T>())
            .map_or(true, |b| b > isize::MAX as usize)
    {
        return None;
    }
    // SAFETY: non-null, aligned, size in range; validity is the caller's contract above.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A host output array of `n` elements as a mutable slice; `None` if null with `n > 0`.
///
/// # Safety
/// When `p` is non-null and `n > 0`, `p` must point to `n` writable elements, not aliased by
/// any other reference during `'a` (FMI output arrays).
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null()
        || !p.is_aligned()
        || n.checked_mul(std::mem::size_of::<T>())
            .map_or(true, |b| b > isize::MAX as usize)
    {
        return None;
    }
    // SAFETY: non-null, aligned, size in range; validity is the caller's contract above.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string as Rust text (lossy); `None` if null.
///
/// # Safety
/// A non-null `p` must point to a NUL-terminated string valid for the duration of the call.
pub unsafe fn string(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// A C string's bytes, as they are (not necessarily UTF-8); `None` if null.
///
/// # Safety
/// A non-null `p` must point to a NUL-terminated string valid for the duration of the call.
pub unsafe fn c_string(p: *const c_char) -> Option<CString> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    Some(unsafe { CStr::from_ptr(p) }.to_owned())
}

/// Whether a name has a character that is not white space (the standard's rule for instance
/// names); bytes beyond ASCII count as characters.
pub fn has_non_space(name: &CStr) -> bool {
    name.to_bytes().iter().any(|b| !b.is_ascii_whitespace())
}

/// An array of C strings (`const char* const[]`), read entry by entry, so that nothing is
/// allocated for the host's count; `None` if the array is null with `n > 0`, and an entry is
/// `None` where it is null.
///
/// # Safety
/// As [`slice()`] for the array; every non-null entry must be a NUL-terminated string valid
/// for `'a`.
pub unsafe fn strings<'a>(
    p: *const *const c_char,
    n: usize,
) -> Option<impl Iterator<Item = Option<&'a CStr>> + Clone + 'a> {
    // SAFETY: forwarded contract.
    let ptrs = unsafe { slice(p, n) }?;
    // SAFETY: a non-null entry is a NUL-terminated string valid for 'a (forwarded contract).
    Some(
        ptrs.iter()
            .map(|&s| (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) })),
    )
}

/// Writes one value to a host output pointer; false if it is null or misaligned.
///
/// # Safety
/// A non-null `p` must be valid for a write of `T`.
pub unsafe fn write<T>(p: *mut T, value: T) -> bool {
    if p.is_null() || !p.is_aligned() {
        return false;
    }
    // SAFETY: non-null, aligned, writable per the caller's contract.
    unsafe { p.write(value) };
    true
}

/// Reads one value from a host pointer; `None` if null or misaligned.
///
/// # Safety
/// A non-null `p` must be valid for a read of an initialized `T`.
pub unsafe fn read<T: Copy>(p: *const T) -> Option<T> {
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-null, aligned, readable per the caller's contract.
    Some(unsafe { p.read() })
}

/// Moves an instance to the heap and gives the host a handle to it (see [`registry`]); null
/// when the most instances that may live at once are alive.
pub fn into_handle<M: Model>(instance: Instance<M>) -> *mut c_void {
    let entry = InstanceEntry {
        model: TypeId::of::<M>(),
        busy: Box::new(AtomicBool::new(false)),
        logger: instance.logger(),
        name: instance.name().to_owned(),
        ptr: Box::into_raw(Box::new(instance)).cast(),
    };
    match registry::lock(&registry::INSTANCES).insert(entry) {
        Some(handle) => handle as *mut c_void,
        None => null_mut(),
    }
}

/// Takes an instance back from the host and drops it. A handle that is not a live instance
/// of `M` is left alone; an instance that another call is running on is not freed (`f` says
/// so through its logger).
pub fn free_handle<M: Model>(c: *mut c_void, f: &str) {
    let mut table = registry::lock(&registry::INSTANCES);
    let Some(entry) = table.get_mut(c as usize) else {
        return;
    };
    if entry.model != TypeId::of::<M>() {
        return;
    }
    if entry.busy.load(Ordering::Acquire) {
        refuse_busy(table, c, f);
        return;
    }
    let Some(entry) = table.remove(c as usize) else {
        return;
    };
    drop(table);
    // SAFETY: the entry held the instance made by `into_handle` for `M` (checked above), and
    // removing it made this call its only owner.
    drop(unsafe { Box::from_raw(entry.ptr.cast::<Instance<M>>()) });
}

/// Logs, through the logger kept in the table (the instance itself is in use), that `f` was
/// refused because another call runs on the instance; the lock is released before the call
/// back into the host.
fn refuse_busy(table: MutexGuard<'_, registry::Table<InstanceEntry>>, c: *mut c_void, f: &str) {
    let mut table = table;
    let Some((logger, name)) = table
        .get_mut(c as usize)
        .map(|e| (e.logger, e.name.clone()))
    else {
        return;
    };
    drop(table);
    let message = format!(
        "{f}: refused: another call on this instance is running (an instance takes one call at \
         a time); the instance is unchanged"
    );
    logger.log(&name, Status::Error as c_int, "logStatusError", &message);
}

/// A live instance marked busy for one call, and its busy flag.
struct Entered<M: Model> {
    instance: *mut Instance<M>,
    busy: *const AtomicBool,
}

/// Marks the live instance of `M` behind `c` busy and returns it; Error for a handle that is
/// not one (without a callback: there is no instance to log through) or that another call is
/// running on (logged through that instance's logger, which is all it touches). The flag is
/// set only here, under the table's lock, so two calls cannot both take the instance.
fn enter<M: Model>(c: *mut c_void, f: &str) -> Result<Entered<M>, Status> {
    let mut table = registry::lock(&registry::INSTANCES);
    let entry = match table.get_mut(c as usize) {
        Some(e) if e.model == TypeId::of::<M>() => e,
        _ => return Err(Status::Error),
    };
    if entry.busy.load(Ordering::Acquire) {
        refuse_busy(table, c, f);
        return Err(Status::Error);
    }
    entry.busy.store(true, Ordering::Release);
    Ok(Entered {
        instance: entry.ptr.cast(),
        busy: &*entry.busy,
    })
}

/// Clears the busy flag: the last thing a call does with its instance (without the lock).
fn leave<M: Model>(entered: Entered<M>) {
    // SAFETY: the flag is boxed in the instance's table entry, which is not removed while the
    // flag is set (`free_handle` refuses a busy instance), so it is alive until this store.
    unsafe { &*entered.busy }.store(false, Ordering::Release);
}

/// Runs `body` on the instance behind `c`, catching any panic. A handle that is not a live
/// instance of this FMU gives Error without a callback; a call while another one runs on the
/// same instance (another thread) is refused with Error; an instance created through the other
/// FMI version is refused.
pub fn with_instance<M: Model>(
    c: *mut c_void,
    version: Version,
    f: &str,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Status>,
) -> Status {
    let entered = match enter::<M>(c, f) {
        Ok(e) => e,
        Err(s) => return s,
    };
    // SAFETY: `enter` found `c` to be a live instance of `M` (made by `into_handle`, freed only
    // while not busy) and marked it busy, so this call is its only user until `leave`.
    let instance = unsafe { &mut *entered.instance };
    let status = run_guarded(instance, version, f, body);
    leave(entered);
    status
}

fn run_guarded<M: Model>(
    instance: &mut Instance<M>,
    version: Version,
    f: &str,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Status>,
) -> Status {
    if instance.version() != version {
        let made_by = match instance.version() {
            Version::Fmi2 => "fmi2Instantiate",
            Version::Fmi3 => "fmi3InstantiateCoSimulation",
        };
        return instance.error(format!("{f}: this instance was created by {made_by}"));
    }
    let p: *mut Instance<M> = instance;
    match catch_unwind(AssertUnwindSafe(|| body(instance))) {
        Ok(Ok(s) | Err(s)) => s,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            // SAFETY: the closure's borrow ended with the unwind; `p` is still the instance.
            let instance = unsafe { &mut *p };
            instance.panicked(f, &what)
        }
    }
}

/// A value type of one version's get and set functions: their names, the type's name in
/// messages, the variable types it reads and writes, and the names of the two array arguments
/// in that version's header (for the message on a null array).
pub struct Family {
    pub get: &'static str,
    pub set: &'static str,
    pub label: &'static str,
    pub accepts: &'static [VarType],
    pub vr_arg: &'static str,
    pub values_arg: &'static str,
}

/// The get function of `family` in either version: the state machine, the two host arrays as
/// slices, then the instance's one get loop.
///
/// # Safety
/// `vr` holds `nvr` and `values` `n_values` elements (null only with a count of 0), as the FMI
/// get functions require.
pub unsafe fn get_values<M: Model>(
    c: *mut c_void,
    version: Version,
    family: &Family,
    vr: *const u32,
    nvr: usize,
    values: *mut impl Value,
    n_values: usize,
) -> c_int {
    let f = family.get;
    with_instance::<M>(c, version, f, |inst| {
        inst.begin(f, Op::Get)?;
        // SAFETY: the caller's contract on the arrays.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| inst.null_arg(f, family.vr_arg, nvr))?;
        // SAFETY: the caller's contract on the arrays.
        let out = unsafe { slice_mut(values, n_values) }
            .ok_or_else(|| inst.null_arg(f, family.values_arg, n_values))?;
        Ok(inst.get(f, family.label, family.accepts, vrs, out))
    }) as c_int
}

/// The set function of `family` in either version, as [`get_values`].
///
/// # Safety
/// `vr` holds `nvr` and `values` `n_values` elements (null only with a count of 0), as the FMI
/// set functions require.
pub unsafe fn set_values<M: Model>(
    c: *mut c_void,
    version: Version,
    family: &Family,
    vr: *const u32,
    nvr: usize,
    values: *const impl Value,
    n_values: usize,
) -> c_int {
    let f = family.set;
    with_instance::<M>(c, version, f, |inst| {
        inst.begin(f, Op::Set)?;
        // SAFETY: the caller's contract on the arrays.
        let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| inst.null_arg(f, family.vr_arg, nvr))?;
        // SAFETY: the caller's contract on the arrays.
        let v = unsafe { slice(values, n_values) }
            .ok_or_else(|| inst.null_arg(f, family.values_arg, n_values))?;
        Ok(inst.set(f, family.label, family.accepts, vrs, v))
    }) as c_int
}

/// Reads the instance behind a handle, for tests and diagnostics: `None` for a handle that is
/// not a live instance of `M`, or while a call runs on it.
pub fn inspect<M: Model, R>(c: *mut c_void, look: impl FnOnce(&Instance<M>) -> R) -> Option<R> {
    let entered = enter::<M>(c, "inspect").ok()?;
    // SAFETY: as in `with_instance`: live, of `M`, and marked busy for this call.
    let r = look(unsafe { &*entered.instance });
    leave(entered);
    Some(r)
}

/// Runs a function without an instance (instantiation), catching any panic.
pub fn guard<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// Keeps the bytes of an FMU state (see [`crate::blob`]) and gives the host a handle to them.
fn new_state<M: Model>(bytes: Vec<u8>) -> Option<*mut c_void> {
    let entry = StateEntry {
        bytes: Some(bytes),
        model: TypeId::of::<M>(),
    };
    registry::lock(&registry::STATES)
        .insert(entry)
        .map(|h| h as *mut c_void)
}

/// Why a state handle was refused.
enum NoState {
    /// Null, freed, never handed out, or of another model.
    Unknown,
    /// Another call is using the state now.
    InUse,
}

/// Takes the bytes of the state behind `h` out of the table for the length of a call.
fn take_state<M: Model>(h: *mut c_void) -> Result<Vec<u8>, NoState> {
    let mut table = registry::lock(&registry::STATES);
    match table.get_mut(h as usize) {
        Some(e) if e.model == TypeId::of::<M>() => e.bytes.take().ok_or(NoState::InUse),
        _ => Err(NoState::Unknown),
    }
}

fn put_state(h: *mut c_void, bytes: Vec<u8>) {
    if let Some(e) = registry::lock(&registry::STATES).get_mut(h as usize) {
        e.bytes = Some(bytes);
    }
}

/// Runs `use_bytes` on the bytes of the state behind `h` (refused with a message if it is not
/// a live state of this FMU or another call uses it).
fn with_state<M: Model, R>(
    inst: &mut Instance<M>,
    f: &str,
    h: *mut c_void,
    use_bytes: impl FnOnce(&mut Instance<M>, &mut Vec<u8>) -> Result<R, Status>,
) -> Result<R, Status> {
    let mut bytes = match take_state::<M>(h) {
        Ok(b) => b,
        Err(why) => return Err(not_a_state(inst, f, why)),
    };
    let r = use_bytes(inst, &mut bytes);
    put_state(h, bytes);
    r
}

fn not_a_state<M: Model>(inst: &mut Instance<M>, f: &str, why: NoState) -> Status {
    inst.error(match why {
        NoState::Unknown => format!(
            "{f}: FMUstate is NULL, already freed, or not an FMU state of this FMU; it was not \
             read"
        ),
        NoState::InUse => format!("{f}: the FMU state is in use by another call; refused"),
    })
}

/// fmi2GetFMUstate / fmi3GetFMUState: a new state if `*slot` is null, else overwrite it.
///
/// # Safety
/// `slot` is null or points to a readable and writable handle (the FMI contract).
pub unsafe fn get_state_into<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    slot: *mut *mut c_void,
) -> Result<Status, Status> {
    // SAFETY: caller's contract.
    let Some(current) = (unsafe { read(slot) }) else {
        return Err(inst.error(format!("{f}: argument FMUstate is NULL")));
    };
    if !current.is_null() {
        return with_state(inst, f, current, |inst, bytes| {
            inst.save_state(bytes);
            Ok(Status::Ok)
        });
    }
    let mut bytes = Vec::new();
    inst.save_state(&mut bytes);
    let Some(handle) = new_state::<M>(bytes) else {
        return Err(inst.error(format!("{f}: too many FMU states are alive")));
    };
    // SAFETY: `slot` was readable above, so it is a valid, aligned pointer; writable per FMI.
    unsafe { slot.write(handle) };
    Ok(Status::Ok)
}

pub fn set_state_from<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    state: *mut c_void,
) -> Result<Status, Status> {
    with_state(inst, f, state, |inst, bytes| {
        Ok(inst.restore_state(f, bytes))
    })
}

/// # Safety
/// `slot` is null or points to a readable and writable handle (the FMI contract).
pub unsafe fn free_state<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    slot: *mut *mut c_void,
) -> Result<Status, Status> {
    // SAFETY: caller's contract.
    let Some(current) = (unsafe { read(slot) }) else {
        return Err(inst.error(format!("{f}: argument FMUstate is NULL")));
    };
    if current.is_null() {
        return Ok(Status::Ok);
    }
    // Taking the bytes first refuses a state that another call is using.
    take_state::<M>(current).map_err(|why| not_a_state(inst, f, why))?;
    registry::lock(&registry::STATES).remove(current as usize);
    // SAFETY: `slot` was readable, so valid and aligned; writable per FMI.
    unsafe { slot.write(null_mut()) };
    Ok(Status::Ok)
}

/// # Safety
/// `size` is null or writable.
pub unsafe fn state_size<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    state: *mut c_void,
    size: *mut usize,
) -> Result<Status, Status> {
    let n = with_state(inst, f, state, |_, bytes| Ok(bytes.len()))?;
    // SAFETY: caller's contract.
    if unsafe { write(size, n) } {
        Ok(Status::Ok)
    } else {
        Err(inst.error(format!("{f}: argument size is NULL")))
    }
}

/// # Safety
/// `out` holds `size` writable bytes.
pub unsafe fn serialize_state<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    state: *mut c_void,
    out: *mut u8,
    size: usize,
) -> Result<Status, Status> {
    with_state(inst, f, state, |inst, bytes| {
        let n = bytes.len();
        if size < n {
            return Err(inst.error(format!(
                "{f}: size = {size} is smaller than the serialized size {n} (see SerializedFMUstateSize)"
            )));
        }
        // SAFETY: caller's contract: `out` holds `size >= n` writable bytes.
        let Some(dst) = (unsafe { slice_mut(out, n) }) else {
            return Err(inst.error(format!("{f}: argument serializedState is NULL")));
        };
        dst.copy_from_slice(bytes);
        Ok(Status::Ok)
    })
}

/// Always makes a new state (a value already in `*slot` is never read).
///
/// # Safety
/// `bytes` holds `size` readable bytes; `slot` is null or writable.
pub unsafe fn deserialize_state<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> Result<Status, Status> {
    // SAFETY: caller's contract.
    let Some(src) = (unsafe { slice(bytes, size) }) else {
        return Err(inst.error(format!("{f}: argument serializedState is NULL")));
    };
    if slot.is_null() || !slot.is_aligned() {
        return Err(inst.error(format!("{f}: argument FMUstate is NULL")));
    }
    let s = inst.check_serialized(f, src);
    if s != Status::Ok {
        return Err(s);
    }
    let Some(handle) = new_state::<M>(src.to_vec()) else {
        return Err(inst.error(format!("{f}: too many FMU states are alive")));
    };
    // SAFETY: non-null, aligned, writable per the caller's contract.
    unsafe { slot.write(handle) };
    Ok(Status::Ok)
}
