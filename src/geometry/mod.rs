//! Safe geometric primitives: bounds, rays, hits and ray/triangle tests.

mod hit;
mod ray;

pub use hit::Hit;
pub use ray::Ray;
