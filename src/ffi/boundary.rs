//! The boundary machinery shared by every export: the panic guard, status mapping, the
//! thread-local error message, and checked conversions of raw pointers.

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::mem::{align_of, size_of};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::types::*;
use crate::error::{Error, ErrorKind, Result};

thread_local! {
    /// The message of the last failed call on this thread.
    static LAST_ERROR: RefCell<Option<CString>> = const { RefCell::new(None) };
}

/// The status code of an error kind.
pub(crate) fn status_of(kind: ErrorKind) -> PickcubeStatus {
    match kind {
        ErrorKind::NullArgument => PICKCUBE_ERROR_NULL_ARGUMENT,
        ErrorKind::InvalidArgument => PICKCUBE_ERROR_INVALID_ARGUMENT,
        ErrorKind::InvalidHandle => PICKCUBE_ERROR_INVALID_HANDLE,
        ErrorKind::BufferTooSmall => PICKCUBE_ERROR_BUFFER_TOO_SMALL,
        ErrorKind::OutOfMemory => PICKCUBE_ERROR_OUT_OF_MEMORY,
        ErrorKind::Busy => PICKCUBE_ERROR_BUSY,
        ErrorKind::Unsupported => PICKCUBE_ERROR_UNSUPPORTED,
        ErrorKind::Internal => PICKCUBE_ERROR_INTERNAL,
    }
}

/// Names of Rust API functions that start core error messages (`"add_mesh: ..."`); the C
/// message replaces them with the C function's name.
const RUST_PREFIXES: &[&str] = &[
    "add_mesh",
    "add_object",
    "set_transform",
    "set_mask",
    "set_user_data",
    "remove_mesh",
    "remove_object",
    "pick",
    "pick_all",
    "pick_ray",
    "scene",
    "snap",
    "set_special_points",
    "set_edge_circles",
];

/// `"<c function>: <message without the Rust function name>"`.
fn c_message(function: &str, message: &str) -> String {
    let rest = match message.split_once(": ") {
        Some((head, rest)) if RUST_PREFIXES.contains(&head) => rest,
        _ => message,
    };
    format!("{function}: {rest}")
}

/// Stores the message of a failed call for `pickcube_last_error_message()`.
pub(crate) fn set_last_error(function: &str, message: &str) {
    let mut bytes = c_message(function, message).into_bytes();
    for b in &mut bytes {
        if *b == 0 {
            *b = b'?';
        }
    }
    let Ok(text) = CString::new(bytes) else {
        return;
    };
    // During thread teardown the slot may be gone; the message is then simply dropped.
    let _ = LAST_ERROR.try_with(|slot| {
        if let Ok(mut slot) = slot.try_borrow_mut() {
            *slot = Some(text);
        }
    });
}

/// The last error message of this thread, or `""`. The pointer stays valid until the next
/// failing call on this thread.
pub(crate) fn last_error_ptr() -> *const c_char {
    const EMPTY: &CStr = c"";
    LAST_ERROR
        .try_with(|slot| match slot.try_borrow() {
            Ok(slot) => slot.as_ref().map_or(EMPTY.as_ptr(), |text| text.as_ptr()),
            Err(_) => EMPTY.as_ptr(),
        })
        .unwrap_or(EMPTY.as_ptr())
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// Drops a panic payload without letting a panicking destructor escape.
fn drop_payload(payload: Box<dyn std::any::Any + Send>) {
    if let Err(inner) = catch_unwind(AssertUnwindSafe(move || drop(payload))) {
        std::mem::forget(inner);
    }
}

/// The panic boundary of every status-returning export: runs `body`, maps its error to a
/// status and message, and turns a panic into `PICKCUBE_ERROR_INTERNAL`.
pub(crate) fn guard(function: &'static str, body: impl FnOnce() -> Result<()>) -> PickcubeStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => PICKCUBE_OK,
        Ok(Err(error)) => {
            set_last_error(function, error.message());
            status_of(error.kind())
        }
        Err(payload) => {
            let text = panic_text(&*payload);
            drop_payload(payload);
            set_last_error(
                function,
                &format!("internal error (a bug in pickcube, please report it): {text}"),
            );
            PICKCUBE_ERROR_INTERNAL
        }
    }
}

/// The panic boundary of exports that return a value instead of a status: a panic returns
/// `fallback` (and sets the message).
pub(crate) fn guard_value<T>(function: &'static str, fallback: T, body: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(value) => value,
        Err(payload) => {
            let text = panic_text(&*payload);
            drop_payload(payload);
            set_last_error(function, &format!("internal error: {text}"));
            fallback
        }
    }
}

pub(crate) fn null_argument(name: &str) -> Error {
    Error::new(ErrorKind::NullArgument, format!("{name} is NULL"))
}

fn check_pointer<T>(ptr: *const T, name: &str) -> Result<()> {
    if ptr.is_null() {
        return Err(null_argument(name));
    }
    if !ptr.is_aligned() {
        return Err(Error::invalid(format!(
            "{name} = {ptr:p} is not aligned to {} bytes",
            align_of::<T>()
        )));
    }
    Ok(())
}

/// Checks that a handle pointer is non-null, aligned, and starts with `magic` (every handle
/// is a `repr(C)` struct whose first field is its magic number, so reading 8 bytes is in
/// bounds for any live handle of any type).
///
/// # Safety
/// A non-null, aligned `ptr` must point to at least 8 readable bytes.
pub(crate) unsafe fn check_magic(
    ptr: *const u64,
    magic: u64,
    name: &str,
    type_name: &str,
) -> Result<()> {
    check_pointer(ptr, name)?;
    // SAFETY: non-null and aligned (checked above); by the caller's contract the pointer is
    // a handle returned by this library, whose first 8 bytes are readable.
    let found = unsafe { ptr.read_volatile() };
    if found != magic {
        return Err(Error::invalid_handle(format!(
            "{name} = {ptr:p} is not a live {type_name} (released, or another type)"
        )));
    }
    Ok(())
}

/// A shared reference from a pointer argument.
///
/// # Safety
/// When `ptr` is non-null and aligned it must point to a valid, initialised `T` that is not
/// mutated for `'a` (the header's contract for every input pointer).
pub(crate) unsafe fn input_ref<'a, T>(ptr: *const T, name: &str) -> Result<&'a T> {
    check_pointer(ptr, name)?;
    // SAFETY: non-null and aligned (checked above); validity is the caller's contract.
    Ok(unsafe { &*ptr })
}

/// A slice from a pointer + count argument. `(NULL, 0)` is the empty slice.
///
/// # Safety
/// When `len > 0` and `ptr` is non-null and aligned, `ptr` must point to `len` valid,
/// initialised elements that are not mutated for `'a`.
pub(crate) unsafe fn input_slice<'a, T>(
    ptr: *const T,
    len: usize,
    name: &str,
    count_name: &str,
) -> Result<&'a [T]> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Error::new(
            ErrorKind::NullArgument,
            format!("{name} is NULL but {count_name} = {len}"),
        ));
    }
    check_pointer(ptr, name)?;
    let fits = len
        .checked_mul(size_of::<T>())
        .filter(|&bytes| bytes <= isize::MAX as usize)
        .and_then(|bytes| (ptr as usize).checked_add(bytes))
        .is_some();
    if !fits {
        return Err(Error::new(
            ErrorKind::OutOfMemory,
            format!(
                "{count_name} = {len} elements of {} bytes overflows the address space",
                size_of::<T>()
            ),
        ));
    }
    // SAFETY: non-null, aligned, and the byte length fits in isize without wrapping the
    // address space (checked above); that `len` elements are readable is the caller's
    // contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// A checked output pointer: written once, on success.
pub(crate) struct Out<T>(*mut T);

impl<T> Out<T> {
    /// Checks an output pointer argument (non-null, aligned).
    ///
    /// # Safety
    /// When `ptr` is non-null and aligned it must be valid for writing a `T` until the
    /// export returns.
    pub(crate) unsafe fn new(ptr: *mut T, name: &str) -> Result<Self> {
        check_pointer(ptr.cast_const(), name)?;
        Ok(Self(ptr))
    }

    /// Writes the value (without reading or dropping the old contents).
    pub(crate) fn write(self, value: T) {
        // SAFETY: `Out::new` checked that the pointer is non-null and aligned, and its
        // caller promised that it is valid for writes for the duration of the export.
        unsafe { self.0.write(value) }
    }

    /// Writes the first `bytes` bytes of the value (an older, shorter version of the struct;
    /// `bytes >= size_of::<T>()` writes all of it).
    ///
    /// # Safety
    /// The caller's struct behind the pointer must be writable for `min(bytes, size_of::<T>())`
    /// bytes, and `T` must be plain data whose prefix is the older struct.
    pub(crate) unsafe fn write_prefix(self, value: T, bytes: usize) {
        let n = bytes.min(std::mem::size_of::<T>());
        // SAFETY: the pointer is non-null and aligned (`Out::new`) and writable for `n` bytes
        // (this function's contract); the source is a local value of at least `n` bytes.
        unsafe {
            std::ptr::copy_nonoverlapping(
                (&value as *const T).cast::<u8>(),
                self.0.cast::<u8>(),
                n,
            );
        }
    }
}

/// A checked caller-owned output array of `capacity` elements.
pub(crate) struct OutArray<T> {
    ptr: *mut T,
    capacity: usize,
}

impl<T> OutArray<T> {
    /// Checks an output array argument; `capacity` 0 accepts any pointer, including NULL.
    ///
    /// # Safety
    /// When `capacity > 0` and `ptr` is non-null and aligned, `ptr` must be valid for writing
    /// `capacity` elements until the export returns.
    pub(crate) unsafe fn new(
        ptr: *mut T,
        capacity: usize,
        name: &str,
        count_name: &str,
    ) -> Result<Self> {
        if capacity > 0 {
            if ptr.is_null() {
                return Err(Error::new(
                    ErrorKind::NullArgument,
                    format!("{name} is NULL but {count_name} = {capacity}"),
                ));
            }
            check_pointer(ptr.cast_const(), name)?;
            let fits = capacity
                .checked_mul(size_of::<T>())
                .filter(|&bytes| bytes <= isize::MAX as usize)
                .and_then(|bytes| (ptr as usize).checked_add(bytes))
                .is_some();
            if !fits {
                return Err(Error::new(
                    ErrorKind::OutOfMemory,
                    format!(
                        "{count_name} = {capacity} elements of {} bytes overflows the address space",
                        size_of::<T>()
                    ),
                ));
            }
        }
        Ok(Self { ptr, capacity })
    }

    /// Number of elements the caller provided room for.
    pub(crate) fn capacity(&self) -> usize {
        self.capacity
    }

    /// Writes `values[..min(len, capacity)]` to the front of the array.
    pub(crate) fn write_prefix(&self, values: impl ExactSizeIterator<Item = T>) {
        for (i, value) in values.take(self.capacity).enumerate() {
            // SAFETY: `i < capacity`, and `OutArray::new` checked the pointer (non-null,
            // aligned, `capacity` elements fit the address space) while its caller promised
            // `capacity` writable elements.
            unsafe { self.ptr.add(i).write(value) }
        }
    }
}

/// Reads a size-prefixed input struct (`uint32_t struct_size` first) of which the library
/// has published the sizes in `published` (ascending, the last is `size_of::<T>()`).
///
/// A published smaller size is read as that prefix on top of `default`; 0 is an
/// uninitialised struct; a larger size comes from a newer header and is unsupported.
///
/// # Safety
/// When `ptr` is non-null and aligned it must point to at least `struct_size` readable
/// bytes (at least 4), where `struct_size` is the `u32` at its start. `T` must be plain data
/// (integers, floats, raw pointers) valid for any bytes the caller wrote.
pub(crate) unsafe fn read_sized<T: Copy>(
    ptr: *const T,
    name: &str,
    type_name: &str,
    initializer: &str,
    published: &[usize],
    default: T,
) -> Result<T> {
    check_pointer(ptr, name)?;
    // SAFETY: non-null and aligned for `T` (hence for its leading `u32`); every input struct
    // starts with `uint32_t struct_size`, which the caller's contract makes readable.
    let size = unsafe { ptr.cast::<u32>().read() } as usize;
    let known = size_of::<T>();
    if size == known {
        // SAFETY: the caller's struct is as large as ours and the pointer is checked.
        return Ok(unsafe { ptr.read() });
    }
    if size == 0 {
        return Err(Error::invalid(format!(
            "{name}->struct_size = 0: the struct is not initialised; start from {initializer}"
        )));
    }
    if size > known {
        return Err(Error::new(
            ErrorKind::Unsupported,
            format!(
                "{name}->struct_size = {size} is larger than the {type_name} this library knows \
                 ({known} bytes): the header is newer than the library (library version {}.{}.{})",
                PICKCUBE_VERSION_MAJOR, PICKCUBE_VERSION_MINOR, PICKCUBE_VERSION_PATCH
            ),
        ));
    }
    if !published.contains(&size) {
        return Err(Error::invalid(format!(
            "{name}->struct_size = {size} is not a published size of {type_name} \
             (published: {published:?}); start from {initializer}"
        )));
    }
    let mut value = default;
    // SAFETY: `size < size_of::<T>()`, the source holds `size` readable bytes (caller's
    // contract), the destination is a local `T`, and `T` is plain data for which any bytes
    // are valid (caller's contract), so copying a prefix over the default is sound.
    unsafe {
        std::ptr::copy_nonoverlapping(ptr.cast::<u8>(), (&mut value as *mut T).cast::<u8>(), size);
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_replace_the_rust_function_name() {
        assert_eq!(
            c_message("pickcube_scene_add_mesh", "add_mesh: triangles[5] = 9"),
            "pickcube_scene_add_mesh: triangles[5] = 9"
        );
        assert_eq!(
            c_message("pickcube_scene_add_object", "transform: singular"),
            "pickcube_scene_add_object: transform: singular"
        );
    }

    #[test]
    fn guard_maps_panics_to_internal() {
        let status = guard("pickcube_test", || panic!("boom"));
        assert_eq!(status, PICKCUBE_ERROR_INTERNAL);
        // SAFETY: the pointer is a valid NUL-terminated string owned by this thread.
        let text = unsafe { CStr::from_ptr(last_error_ptr()) };
        assert!(text.to_string_lossy().contains("boom"));
    }
}
