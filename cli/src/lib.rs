//! What the `kdrt` command-line tool is made of besides its commands, shared with kdrt's tests
//! and benchmarks: the [`workload`]s (scene loading, the standard views, the four ray kinds, the
//! on-CPU clock), the [`render`]er of `kdrt render` and the [`calibration`] file
//! `kdrt calibrate --store` writes. The machine its figures are measured on is described by
//! `kdrt_support::machine`, as in the benchmarks' summaries. None of it is in the kdrt library,
//! which ships only the kernel.

#![warn(missing_docs)]

pub mod calibration;
pub mod render;
pub mod workload;
