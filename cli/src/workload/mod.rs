//! Test and benchmark workloads: scene loading, the standard views and the four ray kinds.
//!
//! Everything here is deterministic: the same scene, view and seed give bit-identical rays on
//! every run and machine, so benchmarks and parity tests compare like with like.
//!
//! - [`load_obj`], [`parse_obj`]: a Wavefront OBJ (plain or `.gz`) as a [`TriangleMesh`].
//! - [`scene_dir`], [`scene_path`], [`load_scene`], [`SCENE_NAMES`]: the repository's scenes.
//! - [`View`]: the standard camera and light of each scene, or one framed from any mesh's bounds.
//! - [`timed_on_cpu`]: the on-CPU clock the benchmarks and `kdrt profile` time passes with.
//! - [`RayKind`] and the generators: [`primary_rays`], [`shadow_rays`], [`diffuse_rays`],
//!   [`random_rays`]. Secondary rays take hits as data, so no tracer is needed here.
//!
//! ```no_run
//! use kdrt_cli::workload::{self, View, RANDOM_SEED};
//!
//! let mesh = workload::load_scene("bunny")?;
//! let view = View::standard("bunny", &mesh).expect("bunny has a standard view");
//! let primaries = workload::primary_rays(&view);
//! let (min, max) = workload::mesh_bounds(&mesh).expect("bunny has vertices");
//! let random = workload::random_rays(min, max, 100_000, RANDOM_SEED);
//! # Ok::<(), workload::LoadError>(())
//! ```
//!
//! [`TriangleMesh`]: kdrt::TriangleMesh

mod bounds;
mod camera;
mod error;
mod kind;
mod obj;
mod rays;
mod sampling;
mod scenes;
mod view;

pub use bounds::mesh_bounds;
pub use camera::{Pinhole, primary_rays};
pub use error::{LoadError, LoadErrorKind};
pub use kdrt::rng::SplitMix64;
pub use kdrt_support::clock::{run_delay_nanos, timed_on_cpu};
pub use kind::RayKind;
pub use obj::{load_obj, obj_load_options, open_obj, parse_obj};
pub use rays::{
    DIFFUSE_SEED, LIGHT_MARGIN_RELATIVE, RANDOM_BOX_SCALE, RANDOM_SEED, SURFACE_OFFSET_RELATIVE, diffuse_rays,
    random_rays, shadow_rays, surface_origin,
};
pub use scenes::{SCENE_NAMES, load_scene, scene_dir, scene_path};
pub use view::{
    DEFAULT_FOV_Y_DEGREES, DEFAULT_HEIGHT, DEFAULT_UP, DEFAULT_WIDTH, EYE_OFFSET_IN_DIAGONALS,
    LIGHT_HEIGHT_IN_DIAGONALS, View,
};
