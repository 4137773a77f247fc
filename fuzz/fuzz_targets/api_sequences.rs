//! Fuzzes the C API with call sequences: the input bytes are decoded into device, scene,
//! geometry, buffer, commit and query calls by the same interpreter the property test uses
//! (`tests/common/api_driver/`), which checks after every call that the documented error (and no other)
//! is set, that refused calls and misses write nothing and that every hit is real. A violated
//! property panics, which libFuzzer reports as a crash with the input that caused it.
#![no_main]

#[path = "../../tests/common/api_driver/mod.rs"]
#[allow(dead_code)]
mod api_driver;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    api_driver::run(data);
});
