//! What the `kdrt` command-line tool is made of besides its commands, shared with kdrt's tests
//! and benchmarks: the [`workload`]s (scene loading, the standard views, the four ray kinds, the
//! on-CPU clock), the [`render`]er of `kdrt render`, the [`calibration`] file
//! `kdrt calibrate --store` writes and the [`machine`] the figures are measured on. None of it is in the kdrt library, which ships only the kernel.

#![warn(missing_docs)]

pub mod calibration;
pub mod render;
pub mod workload;

/// The machine's CPU, from the support crate shared with the tests and benchmarks.
pub use kdrt_support::machine;
