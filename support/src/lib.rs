//! What kdrt's tests, benchmarks, fuzz targets and the `kdrt` tool share, in one crate so that
//! each piece exists once:
//! - [`embree`]: the one binding of system Embree 3 (opened at run time from `libembree3.so.3`,
//!   its functions looked up once) beside kdrt's linked twins, and a committed Embree scene;
//! - [`constants`]: Embree's enum values as its headers give them, and kdrt's as raw C values;
//! - [`capi`]: kdrt scenes built through the C API as a C program builds them;
//! - [`api_driver`]: a model-checked driver of the C API (the property test's and the fuzz
//!   target's);
//! - [`robust`]: the meshes, scenes and rays of the robustness tests and benchmark;
//! - [`isa`]: the instruction-set paths of kdrt and Embree this CPU runs, and those it skips;
//! - [`machine`]: the one reader of the CPU's model, clock and features;
//! - [`clock`]: the on-CPU clock of the benchmarks and the tool;
//! - [`rays`], [`stats`], [`dirs`]: a fresh ray-hit, the median, a fresh scratch folder.

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

pub mod api_driver;
pub mod capi;
pub mod clock;
pub mod constants;
pub mod dirs;
pub mod embree;
pub mod isa;
pub mod machine;
pub mod rays;
pub mod robust;
pub mod stats;
