//! Embree for the benchmarks that compare kdrt with it: the support crate's one binding
//! (`kdrt_support::embree`, opened at run time) and Embree's constants, and a stop at compile
//! time where the build found no Embree, naming what to install, rather than a panic after the
//! build.

#[cfg(kdrt_no_embree)]
compile_error!(
    "the benchmarks compare kdrt with Embree 3, which the C compiler could not find: on Debian, \
     apt-get install libembree-dev embree-tools pkg-config (or run ./test --setup)"
);

pub use kdrt_support::constants::rtc::*;
pub use kdrt_support::embree::EmbreeScene;
#[allow(unused_imports)] // the trace benchmark's; the build benchmark traces nothing
pub use kdrt_support::embree::context;
