//! The C ABI. The only module with `unsafe` code.
