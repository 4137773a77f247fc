//! What the integration tests share; a test crate declares `mod common;` and uses the parts it
//! needs:
//! - [`c_program`]: compiles, links and runs the C and C++ programs of `tests/c/` and
//!   `c_examples/` against kdrt or Embree;
//! - [`isa`]: the instruction-set paths of kdrt and of Embree this CPU has;
//! - [`capi`]: scenes built through kdrt's C API;
//! - [`reference`]: brute force, the answer every tree must give;
//! - [`robust`]: the meshes, scenes and rays of the robustness tests;
//! - [`api_driver`]: a model-checked driver of the C API (also the fuzz target's, in `fuzz/`).

// Each integration test crate uses only part of this.
#![allow(dead_code)]

pub mod api_driver;
pub mod c_program;
pub mod capi;
pub mod isa;
pub mod reference;
pub mod robust;
