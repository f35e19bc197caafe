//! The C ABI: the only module with `unsafe` code.
//!
//! Every export is `extern "C"`, `#[unsafe(no_mangle)]`, named `pickcube_*`, and runs inside
//! one panic guard (`boundary::guard`), which maps [`crate::ErrorKind`] to a
//! `PICKCUBE_ERROR_*` status, records the thread-local message, and turns a panic into
//! `PICKCUBE_ERROR_INTERNAL`. Pointers are null- and alignment-checked; enums and flags cross
//! as `u32` and are validated; input structs are read through their `struct_size`.
//!
//! `include/pickcube.h` is generated from this module by cbindgen (see `cbindgen.toml`;
//! `tests/header.rs` fails when the committed header is out of date). Geometry lives in the
//! safe modules; this one only converts and checks.
//!
//! Rust callers (benchmarks, tests) may call the functions directly: they are `pub`, and the
//! ones taking pointers are `unsafe fn` with the header's contract as their safety section.
#![allow(unsafe_code)]

// The order of these modules is the order of the header's sections.
mod types;
// Version, status strings, error messages, layout queries.
mod info;
// Scenes, meshes, objects.
mod scene;
// Cursors and picks.
mod cursor;
// Snapping.
mod snap;
// Guard and pointer checks (nothing exported).
mod boundary;

#[cfg(test)]
mod tests;

pub use cursor::*;
pub use info::*;
pub use scene::*;
pub use snap::*;
pub use types::*;
