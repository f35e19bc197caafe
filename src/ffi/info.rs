//! Version, status names, the thread-local error message and the run-time layout query.

use std::ffi::{CStr, c_char};

use super::boundary::{guard_value, last_error_ptr};
use super::types::*;

/// Parses a decimal version component at compile time.
const fn parse_decimal(text: &str) -> u32 {
    let bytes = text.as_bytes();
    let mut value = 0;
    let mut i = 0;
    while i < bytes.len() {
        value = value * 10 + (bytes[i] - b'0') as u32;
        i += 1;
    }
    value
}

// The header's version macros must follow Cargo.toml: a version bump without updating them
// fails the build.
const _: () = {
    assert!(PICKCUBE_VERSION_MAJOR == parse_decimal(env!("CARGO_PKG_VERSION_MAJOR")));
    assert!(PICKCUBE_VERSION_MINOR == parse_decimal(env!("CARGO_PKG_VERSION_MINOR")));
    assert!(PICKCUBE_VERSION_PATCH == parse_decimal(env!("CARGO_PKG_VERSION_PATCH")));
};

/// The library's version, packed like `PICKCUBE_VERSION` (`major << 22 | minor << 12 |
/// patch`). Compare `pickcube_version() >> 22` with `PICKCUBE_VERSION_MAJOR` to detect a
/// library that does not match the header. Thread-safe; does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_version() -> u32 {
    guard_value("pickcube_version", 0, || PICKCUBE_VERSION)
}

/// A static, NUL-terminated name of a status code, e.g. `"PICKCUBE_ERROR_BUSY"`;
/// `"PICKCUBE_UNKNOWN_STATUS"` for a value that is not a status. Never NULL; never freed.
/// Thread-safe; does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_status_string(status: PickcubeStatus) -> *const c_char {
    let unknown = c"PICKCUBE_UNKNOWN_STATUS".as_ptr();
    guard_value("pickcube_status_string", unknown, || {
        status_name(status).as_ptr()
    })
}

fn status_name(status: PickcubeStatus) -> &'static CStr {
    match status {
        PICKCUBE_OK => c"PICKCUBE_OK",
        PICKCUBE_ERROR_NULL_ARGUMENT => c"PICKCUBE_ERROR_NULL_ARGUMENT",
        PICKCUBE_ERROR_INVALID_ARGUMENT => c"PICKCUBE_ERROR_INVALID_ARGUMENT",
        PICKCUBE_ERROR_INVALID_HANDLE => c"PICKCUBE_ERROR_INVALID_HANDLE",
        PICKCUBE_ERROR_BUFFER_TOO_SMALL => c"PICKCUBE_ERROR_BUFFER_TOO_SMALL",
        PICKCUBE_ERROR_OUT_OF_MEMORY => c"PICKCUBE_ERROR_OUT_OF_MEMORY",
        PICKCUBE_ERROR_BUSY => c"PICKCUBE_ERROR_BUSY",
        PICKCUBE_ERROR_UNSUPPORTED => c"PICKCUBE_ERROR_UNSUPPORTED",
        PICKCUBE_ERROR_INTERNAL => c"PICKCUBE_ERROR_INTERNAL",
        _ => c"PICKCUBE_UNKNOWN_STATUS",
    }
}

/// The message of the most recent failed call **on the calling thread**, naming the function,
/// the argument, the index and the value, e.g. `"pickcube_scene_add_mesh: triangles[5] = 9
/// (triangle 1, corner 2) >= vertex count 4"`; `""` when no call on this thread has failed.
/// Successful calls do not clear it.
///
/// Never NULL. The string is owned by the library and stays valid until the next failed call
/// on the same thread, or the thread's exit; copy it to keep it. Does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_last_error_message() -> *const c_char {
    guard_value("pickcube_last_error_message", c"".as_ptr(), last_error_ptr)
}

/// Run-time layout query for language bindings: `sizeof` of a public struct, by
/// `PICKCUBE_STRUCT_*` id, as compiled into this library; 0 for an unknown id. A binding
/// compares it with its own mirror's size at start-up to catch a stale library. Thread-safe;
/// does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_struct_size(struct_id: u32) -> usize {
    guard_value("pickcube_struct_size", 0, || {
        layout_of(struct_id).map_or(0, |(size, _)| size)
    })
}

/// Run-time layout query: the number of fields of a public struct (by `PICKCUBE_STRUCT_*`
/// id), 0 for an unknown id. Nested structs count as one field. Thread-safe.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_struct_field_count(struct_id: u32) -> u32 {
    guard_value("pickcube_struct_field_count", 0, || {
        layout_of(struct_id).map_or(0, |(_, offsets)| offsets.len() as u32)
    })
}

/// Run-time layout query: the byte offset of field number `field` (0-based, in declaration
/// order, as listed in each struct's "Layout" comment) of a public struct, or `SIZE_MAX`
/// (`(size_t)-1`) for an unknown struct id or field index. Thread-safe; does not allocate.
#[unsafe(no_mangle)]
pub extern "C" fn pickcube_struct_field_offset(struct_id: u32, field: u32) -> usize {
    guard_value("pickcube_struct_field_offset", usize::MAX, || {
        layout_of(struct_id)
            .and_then(|(_, offsets)| offsets.get(field as usize).copied())
            .unwrap_or(usize::MAX)
    })
}
