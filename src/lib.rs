//! kdrt: a kd-tree ray-tracing kernel with an Embree-3-style C API.

pub mod geometry;
pub mod mesh;
pub mod workload;

pub use geometry::{Hit, Ray};
pub use mesh::TriangleMesh;
