//! A user geometry's settings and its primitives as a scene commit reads them: the count, the
//! callbacks, and the boxes the host's bounds callback gives (the core's [`UserPrimitives`]).

use super::locks::user_callback;
use super::types::KDRTBounds;
use super::user_types::*;
use crate::scene::UserPrimitives;
use crate::{Aabb, Error};
use glam::Vec3;
use std::ffi::c_void;

/// A user geometry's callbacks, as a scene commit takes them.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct UserFunctions {
    pub(crate) bounds: KDRTBoundsFunction,
    pub(crate) intersect: KDRTIntersectFunctionN,
    pub(crate) occluded: KDRTOccludedFunctionN,
}

/// A user geometry's primitive count and callbacks, as last set.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct UserSettings {
    pub(crate) count: u32,
    pub(crate) functions: UserFunctions,
}

/// A user geometry as one scene commit reads it: its count, bounds callback and user pointer.
pub(crate) struct HostPrimitives {
    count: u32,
    bounds: KDRTBoundsFunction,
    user_ptr: *mut c_void,
}

// SAFETY: the user pointer is handed back to the host's own bounds callback, never dereferenced
// by kdrt; Embree's contract lets that callback run on any thread that commits.
unsafe impl Send for HostPrimitives {}
// SAFETY: as above; nothing here changes after it is made.
unsafe impl Sync for HostPrimitives {}

impl HostPrimitives {
    /// `count` primitives whose boxes `bounds` gives, with `user_ptr` passed to it.
    pub(crate) fn new(count: u32, bounds: KDRTBoundsFunction, user_ptr: *mut c_void) -> Self {
        HostPrimitives { count, bounds, user_ptr }
    }
}

impl UserPrimitives for HostPrimitives {
    /// The count; none without a bounds callback (no box, no primitive).
    fn count(&self) -> u32 {
        if self.bounds.is_some() { self.count } else { 0 }
    }

    /// The box the host's callback writes: a box it leaves unwritten is empty, and left out.
    fn bounds(&self, prim_id: u32) -> Result<Aabb, Error> {
        let Some(bounds) = self.bounds else { return Ok(Aabb::EMPTY) };
        let (inf, neg_inf) = (f32::INFINITY, f32::NEG_INFINITY);
        let mut b = KDRTBounds { lower_x: inf, lower_y: inf, lower_z: inf, upper_x: neg_inf, ..KDRTBounds::default() };
        (b.upper_y, b.upper_z) = (neg_inf, neg_inf);
        let args = KDRTBoundsFunctionArguments {
            geometryUserPtr: self.user_ptr,
            primID: prim_id,
            timeStep: 0,
            bounds_o: &mut b,
        };
        // SAFETY: the host's callback with Embree's arguments, live for the call.
        user_callback(|| unsafe { bounds(&args) })?;
        Ok(Aabb::new(Vec3::new(b.lower_x, b.lower_y, b.lower_z), Vec3::new(b.upper_x, b.upper_y, b.upper_z)))
    }
}
