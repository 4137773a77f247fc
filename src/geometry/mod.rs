//! Safe geometric primitives: bounds, rays, hits and the default scalar ray/triangle test.

mod aabb;
pub mod frame;
mod hit;
mod leaf_triangle;
mod ray;
pub mod rounding;
mod triangle;

pub use aabb::Aabb;
pub use hit::{Hit, HitFilter, NO_INSTANCE, NoFilter};
pub use leaf_triangle::LeafTriangle;
pub use ray::Ray;
pub use triangle::{PreparedRay, ShearedRay, Triangle, TriangleHit};
