//! The C API: Embree 3's functions and types with the `kdrt` / `KDRT` prefix.
//!
//! A thin layer over the safe core: each module holds the functions of one handle type,
//! every exported body runs inside the panic boundary ([`boundary`]), and errors reach the
//! per-thread device error and the user's callback through one function ([`error`]).
//! `include/kdrt.h` is generated from these files by cbindgen.
#![allow(non_snake_case)]

mod boundary;
mod buffer;
pub mod buffer_object;
pub mod build_config;
mod callback;
pub mod commit;
mod context;
mod convert;
pub mod device;
pub mod enums;
mod error;
mod filter;
pub mod geometry;
pub mod geometry_buffers;
pub mod geometry_filters;
mod geometry_type;
mod handle;
pub mod instance;
pub mod interpolate;
pub mod leaf_start;
mod locks;
mod memory;
pub mod packet;
pub mod point_packet;
pub mod point_query;
mod published;
pub mod query;
mod raw_enum;
pub mod scene;
pub mod stream;
pub mod types;
pub mod unsupported;
pub mod unsupported_builder;
pub mod unsupported_geometry;
pub mod user_calls;
pub mod user_geometry;
mod user_primitives;
pub mod user_types;

pub use buffer_object::*;
pub use build_config::*;
pub use commit::*;
pub use device::*;
pub use enums::*;
pub use geometry::*;
pub use geometry_buffers::*;
pub use geometry_filters::*;
pub use instance::*;
pub use interpolate::*;
pub use leaf_start::*;
pub use packet::*;
pub use point_packet::*;
pub use point_query::*;
pub use query::*;
pub use scene::*;
pub use stream::*;
pub use types::*;
pub use unsupported::*;
pub use unsupported_builder::*;
pub use unsupported_geometry::*;
pub use user_calls::*;
pub use user_geometry::*;
pub use user_types::*;
