//! kdrt: a kd-tree ray-tracing kernel with an Embree-3-style C API.
//!
//! The safe core builds a kd-tree over triangle meshes with the surface-area cost model of
//! the reference paper and answers closest-hit and any-hit ray queries, and point queries (the
//! triangles within a radius of a point, which a closest-point search shrinks); the C API in
//! [`capi`] is a thin layer over it with Embree 3's names, types and semantics.
//!
//! | module | what it holds |
//! |---|---|
//! | [`geometry`] | bounds, rays, hits, the default scalar ray/triangle test, a point query's reach |
//! | [`kdtree`] | the packed node, the builder and its cost model, the traversal kernels, validation |
//! | [`simd`] | leaf triangles packed in groups of 4, 8, 16, the 1:4/8/16 SIMD tests chosen at run time, and every leaf loop the traversal calls |
//! | [`robust`] | robust mode: the watertight test with error bounds and its `f64` path, scalar and 1:W, and the default test's range |
//! | [`scene`] | geometries by ID, committed into an immutable [`CommittedScene`], and its query kinds, each run by one dispatch |
//! | [`rng`] | the deterministic random-number generator of the tests, benchmarks and tools |
//! | [`capi`] | every `extern "C"` function and `#[repr(C)]` type |
//!
//! ```
//! use kdrt::{Ray, Scene, TriangleMesh};
//! use glam::Vec3;
//! let mut scene = Scene::new();
//! scene.attach(TriangleMesh::new(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]));
//! let committed = scene.commit().unwrap();
//! let hit = committed.intersect(&Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z)).unwrap();
//! assert_eq!((hit.t, hit.geom_id, hit.prim_id), (1.0, 0, 0));
//!
//! // The triangles within 2 of a point: here the one, offered once.
//! use kdrt::{PointQuery, PointVisit};
//! let mut offered = Vec::new();
//! committed.point_query(&PointQuery::new(Vec3::new(0.2, 0.2, 1.0), 2.0), &mut |prim| {
//!     offered.push((prim.geom_id, prim.prim_id));
//!     PointVisit::Continue
//! });
//! assert_eq!(offered, [(0, 0)]);
//! ```

#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]
#![warn(missing_docs)]

pub mod capi;
/// cbindgen:ignore
mod error;
/// cbindgen:ignore
pub mod geometry;
/// cbindgen:ignore
pub mod kdtree;
/// cbindgen:ignore
pub mod mesh;
/// cbindgen:ignore
pub mod rng;
/// cbindgen:ignore
pub mod robust;
/// cbindgen:ignore
pub mod scene;
/// cbindgen:ignore
pub mod simd;

pub use error::{Error, ErrorKind};
pub use geometry::{Aabb, Hit, HitFilter, NoFilter, Ray};
pub use kdtree::{BuildConfig, BuildQuality};
pub use mesh::{Interpolated, TriangleMesh, VertexAttribute};
pub use scene::{
    BuildThreads, CommittedScene, PointPrimitive, PointQuery, PointVisit, Scene, SceneGeometry, SceneStats,
};
pub use simd::Isa;
