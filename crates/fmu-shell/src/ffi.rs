//! The one pointer-helper module: every conversion of a host pointer into a Rust reference, and
//! the calls back into the host, live here. A null pointer with a count of 0 is an empty slice;
//! a null (or misaligned) pointer with a count above 0 is refused.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::instance::{Status, INSTANCE_MAGIC};
use crate::{Instance, Model, Version};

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
    pub fn log(&self, instance_name: &str, status: c_int, category: &str, message: &str) {
        let category = c_text(category);
        let message = c_text(message);
        match *self {
            Logger::None => {}
            Logger::Fmi2 { callback, env } => {
                let name = c_text(instance_name);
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

/// An array of C strings (`const char* const[]`); `None` if the array or an entry is null.
///
/// # Safety
/// As [`slice()`] for the array, as [`string`] for every entry.
pub unsafe fn strings(p: *const *const c_char, n: usize) -> Option<Vec<String>> {
    // SAFETY: forwarded contract.
    let ptrs = unsafe { slice(p, n) }?;
    // SAFETY: forwarded contract.
    ptrs.iter().map(|&s| unsafe { string(s) }).collect()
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

/// Moves an instance to the heap and hands its address to the host.
pub fn into_handle<M: Model>(instance: Instance<M>) -> *mut c_void {
    Box::into_raw(Box::new(instance)).cast()
}

/// Takes an instance back from the host and drops it.
///
/// # Safety
/// `c` must be null or a handle from [`into_handle`] for the same `M`, not yet freed.
pub unsafe fn free_handle<M: Model>(c: *mut c_void) {
    if c.is_null() {
        return;
    }
    let p: *mut Instance<M> = c.cast();
    if !p.is_aligned() {
        return;
    }
    // SAFETY: per the contract `p` is a live instance; reading its tag first means that an
    // obviously foreign (or already freed and reused) pointer is left alone, not freed.
    if unsafe { (*p).magic } != INSTANCE_MAGIC {
        return;
    }
    // SAFETY: per the contract `p` came from Box::into_raw of an Instance<M> and is still live.
    let mut boxed = unsafe { Box::from_raw(p) };
    boxed.magic = 0;
    drop(boxed);
}

/// Runs `body` on the instance behind `c`, catching any panic. A null handle gives Error
/// without a callback; an instance created through the other FMI version is refused.
///
/// # Safety
/// `c` must be null or a live handle from [`into_handle`] for the same `M`, used by one thread
/// at a time (the FMI rule for an instance).
pub unsafe fn with_instance<M: Model>(
    c: *mut c_void,
    version: Version,
    f: &str,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Status>,
) -> Status {
    if c.is_null() || !c.cast::<Instance<M>>().is_aligned() {
        return Status::Error;
    }
    let p: *mut Instance<M> = c.cast();
    // SAFETY: per the contract `p` is a live instance and nobody else references it now.
    let instance = unsafe { &mut *p };
    if instance.magic != INSTANCE_MAGIC {
        return Status::Error;
    }
    if instance.version() != version {
        let made_by = match instance.version() {
            Version::Fmi2 => "fmi2Instantiate",
            Version::Fmi3 => "fmi3InstantiateCoSimulation",
        };
        return instance.error(format!("{f}: this instance was created by {made_by}"));
    }
    match catch_unwind(AssertUnwindSafe(|| body(instance))) {
        Ok(Ok(s) | Err(s)) => s,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            // SAFETY: the closure's borrow ended with the unwind; `p` is still the live instance.
            let instance = unsafe { &mut *p };
            instance.panicked(f, &what)
        }
    }
}

/// Runs a function without an instance (instantiation), catching any panic.
pub fn guard<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

const STATE_MAGIC: u64 = 0x4554_4154_5355_4d46;

/// An FMU state handed to the host: the bytes of [`crate::blob`], so serializing is a copy.
pub struct StateBox {
    magic: u64,
    pub bytes: Vec<u8>,
}

/// # Safety
/// `p` is null or a handle made by this module that is still live.
unsafe fn state_ref<'a>(p: *mut c_void) -> Option<&'a mut StateBox> {
    if p.is_null() || !p.cast::<StateBox>().is_aligned() {
        return None;
    }
    // SAFETY: per the contract `p` is a live StateBox from Box::into_raw.
    let b = unsafe { &mut *p.cast::<StateBox>() };
    (b.magic == STATE_MAGIC).then_some(b)
}

fn not_a_state<M: Model>(inst: &mut Instance<M>, f: &str) -> Status {
    inst.error(format!(
        "{f}: FMUstate is NULL or not an FMU state of this FMU"
    ))
}

/// fmi2GetFMUstate / fmi3GetFMUState: a new state if `*slot` is null, else overwrite it.
///
/// # Safety
/// `slot` is null or writable; `*slot` is null or a live state handle of this FMU.
pub unsafe fn get_state_into<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    slot: *mut *mut c_void,
) -> Result<Status, Status> {
    // SAFETY: caller's contract.
    let Some(current) = (unsafe { read(slot) }) else {
        return Err(inst.error(format!("{f}: argument FMUstate is NULL")));
    };
    if current.is_null() {
        let mut bytes = Vec::new();
        inst.save_state(&mut bytes);
        let handle = Box::into_raw(Box::new(StateBox {
            magic: STATE_MAGIC,
            bytes,
        }));
        // SAFETY: `slot` was readable above, so it is a valid, aligned pointer; writable per FMI.
        unsafe { slot.write(handle.cast()) };
        return Ok(Status::Ok);
    }
    // SAFETY: caller's contract.
    match unsafe { state_ref(current) } {
        Some(b) => {
            inst.save_state(&mut b.bytes);
            Ok(Status::Ok)
        }
        None => Err(not_a_state(inst, f)),
    }
}

/// # Safety
/// `state` is null or a live state handle of this FMU.
pub unsafe fn set_state_from<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    state: *mut c_void,
) -> Result<Status, Status> {
    // SAFETY: caller's contract.
    match unsafe { state_ref(state) } {
        Some(b) => Ok(inst.restore_state(f, &b.bytes)),
        None => Err(not_a_state(inst, f)),
    }
}

/// # Safety
/// `slot` is null or writable; `*slot` is null or a live state handle of this FMU.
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
    // SAFETY: caller's contract.
    if unsafe { state_ref(current) }.is_none() {
        return Err(not_a_state(inst, f));
    }
    // SAFETY: checked to be a live StateBox made by Box::into_raw; the host gives it up now.
    let mut b = unsafe { Box::from_raw(current.cast::<StateBox>()) };
    b.magic = 0;
    drop(b);
    // SAFETY: `slot` was readable, so valid and aligned; writable per FMI.
    unsafe { slot.write(std::ptr::null_mut()) };
    Ok(Status::Ok)
}

/// # Safety
/// `state` is null or a live state handle; `size` null or writable.
pub unsafe fn state_size<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    state: *mut c_void,
    size: *mut usize,
) -> Result<Status, Status> {
    // SAFETY: caller's contract.
    let Some(b) = (unsafe { state_ref(state) }) else {
        return Err(not_a_state(inst, f));
    };
    // SAFETY: caller's contract.
    if unsafe { write(size, b.bytes.len()) } {
        Ok(Status::Ok)
    } else {
        Err(inst.error(format!("{f}: argument size is NULL")))
    }
}

/// # Safety
/// `state` is null or a live state handle; `out` holds `size` writable bytes.
pub unsafe fn serialize_state<M: Model>(
    inst: &mut Instance<M>,
    f: &str,
    state: *mut c_void,
    out: *mut u8,
    size: usize,
) -> Result<Status, Status> {
    // SAFETY: caller's contract.
    let Some(b) = (unsafe { state_ref(state) }) else {
        return Err(not_a_state(inst, f));
    };
    let n = b.bytes.len();
    if size < n {
        return Err(inst.error(format!(
            "{f}: size = {size} is smaller than the serialized size {n} (see SerializedFMUstateSize)"
        )));
    }
    // SAFETY: caller's contract: `out` holds `size >= n` writable bytes.
    let Some(dst) = (unsafe { slice_mut(out, n) }) else {
        return Err(inst.error(format!("{f}: argument serializedState is NULL")));
    };
    dst.copy_from_slice(&b.bytes);
    Ok(Status::Ok)
}

/// Always allocates a new state (a value already in `*slot` is never read).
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
    let handle = Box::into_raw(Box::new(StateBox {
        magic: STATE_MAGIC,
        bytes: src.to_vec(),
    }));
    // SAFETY: non-null, aligned, writable per the caller's contract.
    unsafe { slot.write(handle.cast()) };
    Ok(Status::Ok)
}
