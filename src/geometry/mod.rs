//! Safe geometric primitives: bounds, rays, hits and the scalar ray/triangle test.

mod aabb;
mod hit;
mod leaf_triangle;
mod ray;
pub mod rounding;
mod triangle;
pub(crate) mod watertight;
mod watertight_f64;

pub use aabb::Aabb;
pub use hit::Hit;
pub use leaf_triangle::LeafTriangle;
pub use ray::Ray;
pub use triangle::{PreparedTriangle, TriangleHit};
pub use watertight::WatertightRay;
