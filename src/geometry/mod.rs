//! Safe geometric primitives: bounds, rays, hits and the default scalar ray/triangle test, and
//! the region a point query covers (`reach.rs`) in the spaces it searches (`point_space.rs`).

mod aabb;
pub mod frame;
mod hit;
mod leaf_triangle;
mod point_space;
mod ray;
mod reach;
pub mod rounding;
mod triangle;

pub use aabb::Aabb;
pub use hit::{Hit, HitFilter, NO_INSTANCE, NoFilter};
pub use leaf_triangle::LeafTriangle;
pub use point_space::{PointSpace, SIMILARITY_TOLERANCE, move_slack, similarity_scale};
pub use ray::Ray;
pub use reach::{REACH_WIDENING, Reach, max2, min2};
pub use triangle::{PreparedRay, ShearedRay, Triangle, TriangleHit};
