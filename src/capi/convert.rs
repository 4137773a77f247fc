//! Between the C structs and the core's: a `KDRTRay` as a [`Ray`] and back, a [`Hit`] written
//! into a `KDRTRayHit`.

use super::types::{KDRTHit, KDRTRay, KDRTRayHit};
use crate::{Hit, Ray};

/// The core ray of a C ray: its first 40 bytes, which are [`Ray`]'s fields in the same order
/// (checked below), copied whole.
#[inline]
pub(crate) fn core_ray(ray: &KDRTRay) -> Ray {
    bytemuck::pod_read_unaligned(&bytemuck::bytes_of(ray)[..std::mem::size_of::<Ray>()])
}

// The layout `core_ray` relies on.
const _: () = {
    use std::mem::{offset_of, size_of};
    assert!(size_of::<Ray>() == 40);
    assert!(offset_of!(Ray, origin) == offset_of!(KDRTRay, org_x));
    assert!(offset_of!(Ray, tnear) == offset_of!(KDRTRay, tnear));
    assert!(offset_of!(Ray, direction) == offset_of!(KDRTRay, dir_x));
    assert!(offset_of!(Ray, reserved) == offset_of!(KDRTRay, time));
    assert!(offset_of!(Ray, tfar) == offset_of!(KDRTRay, tfar));
    assert!(offset_of!(Ray, mask) == offset_of!(KDRTRay, mask));
};

impl From<&Ray> for KDRTRay {
    /// `ray` in the C layout, for a program that makes its rays in Rust and traces them through
    /// the C API: origin, direction, interval and mask; time, `id` and `flags` 0.
    fn from(ray: &Ray) -> Self {
        let (o, d) = (ray.origin, ray.direction);
        KDRTRay {
            org_x: o.x,
            org_y: o.y,
            org_z: o.z,
            tnear: ray.tnear,
            dir_x: d.x,
            dir_y: d.y,
            dir_z: d.z,
            time: 0.0,
            tfar: ray.tfar,
            mask: ray.mask,
            id: 0,
            flags: 0,
        }
    }
}

/// `hit` as Embree writes a hit (`instID[0]` is `KDRT_INVALID_GEOMETRY_ID` for a hit on the
/// scene's own triangles).
#[inline]
pub(crate) fn c_hit(hit: &Hit) -> KDRTHit {
    KDRTHit {
        Ng_x: hit.ng.x,
        Ng_y: hit.ng.y,
        Ng_z: hit.ng.z,
        u: hit.u,
        v: hit.v,
        primID: hit.prim_id,
        geomID: hit.geom_id,
        instID: [hit.inst_id],
    }
}

/// Writes a hit in Embree's conventions.
#[inline]
pub(crate) fn write_hit(rayhit: &mut KDRTRayHit, hit: &Hit) {
    rayhit.ray.tfar = hit.t;
    rayhit.hit = c_hit(hit);
}
