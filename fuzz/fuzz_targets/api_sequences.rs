//! Fuzzes the C API with call sequences: the input bytes are decoded into device, scene,
//! geometry, buffer, commit and query calls by the same interpreter the property test uses
//! (`kdrt_support::api_driver`, in `support/`), which checks after every call that the
//! documented error (and no other) is set, that refused calls and misses write nothing and that
//! every hit is real. A violated property panics, which libFuzzer reports as a crash with the
//! input that caused it.
#![no_main]

use kdrt_support::api_driver;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    api_driver::run(data);
});
