//! Safe geometric primitives: bounds, rays, hits and the scalar ray/triangle test.

mod aabb;
mod hit;
mod ray;
mod triangle;
mod watertight;

pub use aabb::Aabb;
pub use hit::Hit;
pub use ray::Ray;
pub use triangle::{PreparedTriangle, TriangleHit};
pub use watertight::WatertightRay;
