//! Packet queries: `kdrtIntersect4/8/16` and `kdrtOccluded4/8/16`, Embree's ray packets.
//!
//! A packet of `W` rays in structure-of-arrays layout (`KDRTRay4`, `KDRTRayHit8`, ...) comes
//! with a `valid` array of `W` ints; lane `i` is traced only when `valid[i] == -1`, and the
//! fields of every other lane are neither read nor written. Each active lane gets exactly the
//! answer of the single-ray query on the same ray (`kdrtIntersect1`, `kdrtOccluded1`). The
//! lanes walk the kd-tree together ([`crate::kdtree::traverse_packet`]) and test each leaf
//! triangle by triangle against all of them, or lane by lane with the SIMD 1:W test where fewer
//! lanes reach it, which on tiles of primary rays is faster than tracing lane after lane at
//! every packet width (`cargo bench --bench walk`; `docs/simd.md`).

use super::boundary::entry;
use super::filter::in_context;
use super::scene::{KDRTScene, KDRTSceneTy};
use super::types::*;
use super::user_calls::Lane;
use crate::Error;
use crate::{Hit, Ray};
use glam::Vec3;
use std::ffi::c_int;

/// Lane access to one packet type; `W` lanes, to be `ALIGN`-byte aligned.
trait Packet<const W: usize> {
    /// Alignment Embree requires of the packet and of its `valid` array.
    const ALIGN: usize;
    /// Lane `i` as a core ray.
    fn ray(&self, i: usize) -> Ray;
    /// Lane `i` as a C ray, every field (what a filter function is shown).
    fn c_ray(&self, i: usize) -> KDRTRay;
    /// Sets lane `i`'s `tfar`.
    fn set_tfar(&mut self, i: usize, tfar: f32);
}

/// A packet of rays with hits.
trait HitPacket<const W: usize>: Packet<W> {
    /// Writes `hit` to lane `i` in Embree's conventions (as `kdrtIntersect1` does).
    fn write_hit(&mut self, i: usize, hit: &Hit);
}

macro_rules! packet {
    ($ray:ty, $rayhit:ty, $w:literal) => {
        impl Packet<$w> for $ray {
            const ALIGN: usize = std::mem::align_of::<$ray>();
            #[inline]
            fn ray(&self, i: usize) -> Ray {
                Ray {
                    origin: Vec3::new(self.org_x[i], self.org_y[i], self.org_z[i]),
                    tnear: self.tnear[i],
                    direction: Vec3::new(self.dir_x[i], self.dir_y[i], self.dir_z[i]),
                    reserved: 0.0,
                    tfar: self.tfar[i],
                    mask: self.mask[i],
                }
            }
            fn c_ray(&self, i: usize) -> KDRTRay {
                KDRTRay {
                    org_x: self.org_x[i],
                    org_y: self.org_y[i],
                    org_z: self.org_z[i],
                    tnear: self.tnear[i],
                    dir_x: self.dir_x[i],
                    dir_y: self.dir_y[i],
                    dir_z: self.dir_z[i],
                    time: self.time[i],
                    tfar: self.tfar[i],
                    mask: self.mask[i],
                    id: self.id[i],
                    flags: self.flags[i],
                }
            }
            #[inline]
            fn set_tfar(&mut self, i: usize, tfar: f32) {
                self.tfar[i] = tfar;
            }
        }

        impl Packet<$w> for $rayhit {
            const ALIGN: usize = std::mem::align_of::<$ray>();
            #[inline]
            fn ray(&self, i: usize) -> Ray {
                self.ray.ray(i)
            }
            fn c_ray(&self, i: usize) -> KDRTRay {
                self.ray.c_ray(i)
            }
            #[inline]
            fn set_tfar(&mut self, i: usize, tfar: f32) {
                self.ray.set_tfar(i, tfar);
            }
        }

        impl HitPacket<$w> for $rayhit {
            #[inline]
            fn write_hit(&mut self, i: usize, hit: &Hit) {
                self.ray.tfar[i] = hit.t;
                let h = &mut self.hit;
                (h.Ng_x[i], h.Ng_y[i], h.Ng_z[i]) = (hit.ng.x, hit.ng.y, hit.ng.z);
                (h.u[i], h.v[i]) = (hit.u, hit.v);
                (h.primID[i], h.geomID[i]) = (hit.prim_id, hit.geom_id);
                h.instID[0][i] = hit.inst_id;
            }
        }
    };
}

packet!(KDRTRay4, KDRTRayHit4, 4);
packet!(KDRTRay8, KDRTRayHit8, 8);
packet!(KDRTRay16, KDRTRayHit16, 16);

/// The valid array and the packet behind checked pointers; an invalid-argument error for a
/// NULL or misaligned one.
///
/// # Safety
/// Each pointer is NULL, misaligned, or points to a readable `[c_int; W]` and a writable `P`
/// that nothing else accesses during the call.
unsafe fn checked<'a, P: Packet<W>, const W: usize>(
    valid: *const c_int,
    packet: *mut P,
) -> Result<(&'a [c_int; W], &'a mut P), Error> {
    let problem = [
        (valid.is_null(), "valid is NULL"),
        (packet.is_null(), "the packet is NULL"),
        (!(valid as usize).is_multiple_of(P::ALIGN), "valid is not aligned"),
        (!(packet as usize).is_multiple_of(P::ALIGN), "the packet is not aligned"),
    ]
    .into_iter()
    .find_map(|(bad, what)| bad.then_some(what));
    if let Some(what) = problem {
        return Err(Error::invalid_argument(format!("{what} (it must be {}-byte aligned)", P::ALIGN)));
    }
    // SAFETY: both are non-NULL and aligned, hence (per the contract) valid for the call.
    unsafe { Ok((&*valid.cast::<[c_int; W]>(), &mut *packet)) }
}

/// The active lanes (`valid[i] == -1`) as a bit mask, and their rays (other lanes: a
/// placeholder, never read from the packet).
fn active_rays<P: Packet<W>, const W: usize>(valid: &[c_int; W], packet: &P) -> (u32, [Ray; W]) {
    let lanes = (0..W).fold(0, |bits, i| bits | (u32::from(valid[i] == -1) << i));
    let placeholder = Ray::new(Vec3::ZERO, Vec3::X);
    (lanes, std::array::from_fn(|i| if lanes & (1 << i) != 0 { packet.ray(i) } else { placeholder }))
}

/// The body of `kdrtIntersectW`: each active lane through the closest-hit query.
///
/// # Safety
/// As for [`kdrtIntersect4`], with `W` lanes.
unsafe fn intersect<P: HitPacket<W>, const W: usize>(
    s: &KDRTSceneTy,
    valid: *const c_int,
    context: *mut KDRTIntersectContext,
    rayhit: *mut P,
) -> Result<(), Error> {
    // SAFETY: per the contract.
    let (valid, rayhit) = unsafe { checked::<P, W>(valid, rayhit) }?;
    let (lanes, rays) = active_rays(valid, rayhit);
    s.with_committed(|c| {
        if c.filtered(false, context) {
            // Filters see one ray at a time, user geometries' callbacks the packet with one lane
            // active: the lanes go through the single-ray query.
            for i in (0..W).filter(|&i| lanes & (1 << i) != 0) {
                let lane = Lane { width: W as u32, lane: i as u32 };
                // SAFETY: `context` is NULL or readable, per the contract.
                if let Some(hit) = unsafe { c.intersect_lane(context, &rayhit.c_ray(i), lane) }? {
                    rayhit.write_hit(i, &hit);
                }
            }
            return Ok(());
        }
        for (i, hit) in c.intersect_packet(&rays, lanes).iter().enumerate() {
            if let Some(hit) = hit {
                // SAFETY: `context` is NULL or readable, per the contract.
                rayhit.write_hit(i, &unsafe { in_context(*hit, context) });
            }
        }
        Ok(())
    })?
}

/// The body of `kdrtOccludedW`: each active lane through the any-hit query.
///
/// # Safety
/// As for [`kdrtOccluded4`], with `W` lanes.
unsafe fn occluded<P: Packet<W>, const W: usize>(
    s: &KDRTSceneTy,
    valid: *const c_int,
    context: *mut KDRTIntersectContext,
    ray: *mut P,
) -> Result<(), Error> {
    // SAFETY: per the contract.
    let (valid, ray) = unsafe { checked::<P, W>(valid, ray) }?;
    let (lanes, rays) = active_rays(valid, ray);
    s.with_committed(|c| {
        let blocked = if c.filtered(true, context) {
            let mut bits = 0;
            for i in (0..W).filter(|&i| lanes & (1 << i) != 0) {
                let lane = Lane { width: W as u32, lane: i as u32 };
                // SAFETY: `context` is NULL or readable, per the contract.
                bits |= u32::from(unsafe { c.occluded_lane(context, &ray.c_ray(i), lane) }?) << i;
            }
            bits
        } else {
            c.occluded_packet(&rays, lanes)
        };
        for i in (0..W).filter(|&i| blocked & (1 << i) != 0) {
            ray.set_tfar(i, f32::NEG_INFINITY);
        }
        Ok(())
    })?
}

/// Finds the closest hit of each active ray of a packet of 4 in the committed `scene`: lane
/// `i` is active when `valid[i] == -1` and then gets exactly what `kdrtIntersect1` writes for
/// the same ray (on a hit `ray.tfar`, `Ng`, `u`, `v`, `primID`, `geomID`,
/// `instID[0] = KDRT_INVALID_GEOMETRY_ID`; nothing on a miss). Inactive lanes are neither read
/// nor written. `context` may be NULL. A NULL `scene`, a NULL or not 16-byte aligned `valid` or
/// `rayhit` set `KDRT_ERROR_INVALID_ARGUMENT` (the packet is untouched); an uncommitted scene
/// `KDRT_ERROR_INVALID_OPERATION`. Thread-safe for a committed scene.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `valid` or `rayhit` sets it on the
/// scene's device, the packet untouched; a NULL `context` is allowed. Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL or not 16-byte aligned `valid` or `rayhit`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `valid` is NULL or points to 4 readable ints;
/// `rayhit` is NULL or points to a writable `KDRTRayHit4`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect4(
    valid: *const c_int,
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHit4,
) {
    // SAFETY: the caller's contract is the helper's.
    entry!(scene, (), |s| unsafe { intersect::<_, 4>(s, valid, context, rayhit) })
}

/// [`kdrtIntersect4`] for a packet of 8 (`valid` and `rayhit` 32-byte aligned).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `valid` or `rayhit` sets it on the
/// scene's device, the packet untouched; a NULL `context` is allowed. Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL or not 32-byte aligned `valid` or `rayhit`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// As for [`kdrtIntersect4`], with 8 lanes and a `KDRTRayHit8`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect8(
    valid: *const c_int,
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHit8,
) {
    // SAFETY: the caller's contract is the helper's.
    entry!(scene, (), |s| unsafe { intersect::<_, 8>(s, valid, context, rayhit) })
}

/// [`kdrtIntersect4`] for a packet of 16 (`valid` and `rayhit` 64-byte aligned).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `valid` or `rayhit` sets it on the
/// scene's device, the packet untouched; a NULL `context` is allowed. Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL or not 64-byte aligned `valid` or `rayhit`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// As for [`kdrtIntersect4`], with 16 lanes and a `KDRTRayHit16`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect16(
    valid: *const c_int,
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHit16,
) {
    // SAFETY: the caller's contract is the helper's.
    entry!(scene, (), |s| unsafe { intersect::<_, 16>(s, valid, context, rayhit) })
}

/// Tests each active ray of a packet of 4 for occlusion in the committed `scene`: lane `i` is
/// active when `valid[i] == -1`, and a blocked active lane gets `tfar = -inf`, as
/// `kdrtOccluded1` does; nothing else is written. Inactive lanes are neither read nor written.
/// Same rules for NULL, alignment (16 bytes), errors and threads as [`kdrtIntersect4`].
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `valid` or `ray` sets it on the
/// scene's device, the packet untouched; a NULL `context` is allowed. Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL or not 16-byte aligned `valid` or `ray`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `valid` is NULL or points to 4 readable ints;
/// `ray` is NULL or points to a writable `KDRTRay4`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccluded4(
    valid: *const c_int,
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *mut KDRTRay4,
) {
    // SAFETY: the caller's contract is the helper's.
    entry!(scene, (), |s| unsafe { occluded::<_, 4>(s, valid, context, ray) })
}

/// [`kdrtOccluded4`] for a packet of 8 (`valid` and `ray` 32-byte aligned).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `valid` or `ray` sets it on the
/// scene's device, the packet untouched; a NULL `context` is allowed. Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL or not 32-byte aligned `valid` or `ray`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// As for [`kdrtOccluded4`], with 8 lanes and a `KDRTRay8`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccluded8(
    valid: *const c_int,
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *mut KDRTRay8,
) {
    // SAFETY: the caller's contract is the helper's.
    entry!(scene, (), |s| unsafe { occluded::<_, 8>(s, valid, context, ray) })
}

/// [`kdrtOccluded4`] for a packet of 16 (`valid` and `ray` 64-byte aligned).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `valid` or `ray` sets it on the
/// scene's device, the packet untouched; a NULL `context` is allowed. Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL or not 64-byte aligned `valid` or `ray`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// As for [`kdrtOccluded4`], with 16 lanes and a `KDRTRay16`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccluded16(
    valid: *const c_int,
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *mut KDRTRay16,
) {
    // SAFETY: the caller's contract is the helper's.
    entry!(scene, (), |s| unsafe { occluded::<_, 16>(s, valid, context, ray) })
}
