//! What the integration tests share; a test crate declares `mod common;` and uses the parts it
//! needs:
//! - [`c_program`]: compiles, links and runs the C and C++ programs of `tests/c/` and
//!   `c_examples/` against kdrt or Embree;
//! - [`reference`]: brute force, the answer every tree must give;
//! - from the support crate `kdrt_support` (`support/`, shared with the benchmarks, the fuzz
//!   target and the tool): [`isa`], the instruction-set paths of kdrt and of Embree this CPU
//!   runs; [`capi`], scenes built through kdrt's C API; [`robust`], the meshes, scenes and rays
//!   of the robustness tests; [`api_driver`], a model-checked driver of the C API.

// Each integration test crate uses only part of this.
#![allow(dead_code)]

pub mod c_program;
pub mod reference;

#[allow(unused_imports)] // as the modules above, each test uses some
pub use kdrt_support::{api_driver, capi, isa, robust};
