//! Ray streams (Embree's `rtcIntersect1M`, `1Mp`, `NM`, `Np` and the `Occluded` ones): every
//! layout read ray by ray and traced with the single-ray kernel, the committed state looked
//! up once per call. Each ray gets exactly the answer `kdrtIntersect1` or `kdrtOccluded1`
//! gives it.

use super::boundary::entry;
use super::convert::write_hit;
use super::filter::SceneCommit;
use super::scene::{KDRTScene, KDRTSceneTy};
use super::types::*;
use crate::{Error, Hit};

/// Components of a ray in an SOA block, in order, each `N` wide (Embree's `RTCRayN`): origin
/// x, y, z, `tnear`, direction x, y, z, time, `tfar`, mask, id, flags.
const RAY_COMPONENTS: usize = 12;
/// Where `tfar` is among them.
const TFAR: usize = 8;
/// Where the mask is.
const MASK: usize = 9;
/// Where the id is.
const ID: usize = 10;
/// Where the flags are.
const FLAGS: usize = 11;
/// Hit components after the ray's in an `RTCRayHitN` block: `Ng` x, y, z, `u`, `v`, `primID`,
/// `geomID`, `instID`.
const HIT: usize = RAY_COMPONENTS;

/// The error of a NULL stream of `rays` rays (a NULL stream of none is no error).
fn check_stream(null: bool, rays: usize) -> Result<(), Error> {
    match null && rays > 0 {
        true => Err(Error::invalid_argument("the ray stream is NULL")),
        false => Ok(()),
    }
}

/// The closest hit of the ray-hit at `at`, written back as `kdrtIntersect1` writes it.
///
/// # Safety
/// `at` points to a readable and writable `KDRTRayHit`; `context` is NULL or readable.
unsafe fn intersect_at(c: &SceneCommit, context: *mut KDRTIntersectContext, at: *mut KDRTRayHit) -> Result<(), Error> {
    // SAFETY: per the contract; `*_unaligned` ask nothing of the stream's alignment.
    unsafe {
        let mut rh = at.read_unaligned();
        if let Some(hit) = c.intersect(context, &rh.ray)? {
            write_hit(&mut rh, &hit);
            at.write_unaligned(rh);
        }
    }
    Ok(())
}

/// The occlusion test of the ray at `at`: `tfar = -inf` when blocked, as `kdrtOccluded1` sets it.
///
/// # Safety
/// `at` points to a readable and writable `KDRTRay`; `context` is NULL or readable.
unsafe fn occlude_at(c: &SceneCommit, context: *mut KDRTIntersectContext, at: *mut KDRTRay) -> Result<(), Error> {
    // SAFETY: per the contract; `*_unaligned` ask nothing of the stream's alignment.
    unsafe {
        let mut r = at.read_unaligned();
        if c.occluded(context, &r)? {
            r.tfar = f32::NEG_INFINITY;
            at.write_unaligned(r);
        }
    }
    Ok(())
}

/// The error of a pointer stream's NULL entry.
fn null_entry() -> Error {
    Error::invalid_argument("an entry of the ray stream is NULL")
}

/// Ray `i` of an SOA block of `n` at `base`.
///
/// # Safety
/// `base` points to a readable block of `RAY_COMPONENTS * n` 4-byte values, `i < n`.
unsafe fn soa_ray(base: *const f32, n: usize, i: usize) -> KDRTRay {
    // SAFETY: per the contract, every index below is inside the block.
    let at = |component: usize| unsafe { base.add(component * n + i).read_unaligned() };
    KDRTRay {
        org_x: at(0),
        org_y: at(1),
        org_z: at(2),
        tnear: at(3),
        dir_x: at(4),
        dir_y: at(5),
        dir_z: at(6),
        time: at(7),
        tfar: at(TFAR),
        mask: at(MASK).to_bits(),
        id: at(ID).to_bits(),
        flags: at(FLAGS).to_bits(),
    }
}

/// Writes `hit` for ray `i` of an `RTCRayHitN` block of `n` at `base`, as `kdrtIntersect1`
/// writes a hit.
///
/// # Safety
/// `base` points to a writable block of `(RAY_COMPONENTS + 8) * n` 4-byte values, `i < n`.
unsafe fn write_soa_hit(base: *mut f32, n: usize, i: usize, hit: &Hit) {
    let values = [
        (TFAR, hit.t),
        (HIT, hit.ng.x),
        (HIT + 1, hit.ng.y),
        (HIT + 2, hit.ng.z),
        (HIT + 3, hit.u),
        (HIT + 4, hit.v),
        (HIT + 5, f32::from_bits(hit.prim_id)),
        (HIT + 6, f32::from_bits(hit.geom_id)),
        (HIT + 7, f32::from_bits(hit.inst_id)),
    ];
    for (component, value) in values {
        // SAFETY: per the contract, inside the block.
        unsafe { base.add(component * n + i).write_unaligned(value) };
    }
}

/// Ray `i` of a pointer-SOA stream.
///
/// # Safety
/// Every pointer of `r` holds at least `i + 1` readable values.
unsafe fn np_ray(r: &KDRTRayNp, i: usize) -> KDRTRay {
    // SAFETY: per the contract.
    let at = |p: *mut f32| unsafe { p.add(i).read_unaligned() };
    // SAFETY: per the contract.
    let bits = |p: *mut u32| unsafe { p.add(i).read_unaligned() };
    KDRTRay {
        org_x: at(r.org_x),
        org_y: at(r.org_y),
        org_z: at(r.org_z),
        tnear: at(r.tnear),
        dir_x: at(r.dir_x),
        dir_y: at(r.dir_y),
        dir_z: at(r.dir_z),
        time: at(r.time),
        tfar: at(r.tfar),
        mask: bits(r.mask),
        id: bits(r.id),
        flags: bits(r.flags),
    }
}

/// Finds the closest hit of each of `M` rays at `rayhit`, `byteStride` bytes apart, as
/// `kdrtIntersect1` does for each. NULL `rayhit` with `M > 0` sets
/// `KDRT_ERROR_INVALID_ARGUMENT`; `context` may be NULL.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `rayhit` with `M > 0` sets it on the
/// scene's device, and a NULL `rayhit` with `M = 0` is no error; a NULL `context` is allowed.
/// Errors: on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `rayhit` with `M > 0`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed (with no rays too). Thread safety:
/// thread-safe, as `kdrtIntersect1` (threads may query one scene at once, also while it is
/// committed again; they do not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `rayhit` points to `M` writable `KDRTRayHit`s
/// `byteStride` bytes apart.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect1M(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHit,
    M: u32,
    byteStride: usize,
) {
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(rayhit.is_null(), M as usize)?;
        // SAFETY: the contract; each address below is one of the `M` ray-hits.
        s.with_committed(|c| unsafe {
            for i in 0..M as usize {
                intersect_at(c, context, rayhit.cast::<u8>().add(i * byteStride).cast())?;
            }
            Ok(())
        })?
    })
}

/// Tests each of `M` rays at `ray`, `byteStride` bytes apart, as `kdrtOccluded1` does for each
/// (`tfar = -inf` where blocked). NULL `ray` with `M > 0` sets `KDRT_ERROR_INVALID_ARGUMENT`.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `ray` with `M > 0` sets it on the
/// scene's device, and a NULL `ray` with `M = 0` is no error; a NULL `context` is allowed. Errors:
/// on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `ray` with `M > 0`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed (with no rays too). Thread safety:
/// thread-safe, as `kdrtIntersect1` (threads may query one scene at once, also while it is
/// committed again; they do not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `ray` points to `M` writable `KDRTRay`s
/// `byteStride` bytes apart.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccluded1M(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *mut KDRTRay,
    M: u32,
    byteStride: usize,
) {
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(ray.is_null(), M as usize)?;
        // SAFETY: the contract; each address below is one of the `M` rays.
        s.with_committed(|c| unsafe {
            for i in 0..M as usize {
                occlude_at(c, context, ray.cast::<u8>().add(i * byteStride).cast())?;
            }
            Ok(())
        })?
    })
}

/// [`kdrtIntersect1M`] over an array of `M` pointers to ray-hits. A NULL array with `M > 0`,
/// or a NULL entry, sets `KDRT_ERROR_INVALID_ARGUMENT` (the entries before it are traced).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `rayhit` with `M > 0` or a NULL entry
/// (the entries before it are traced) sets it on the scene's device, and a NULL `rayhit` with
/// `M = 0` is no error; a NULL `context` is allowed. Errors: on the scene's device,
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `rayhit` with `M > 0` or a NULL entry,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed (with no rays too). Thread safety:
/// thread-safe, as `kdrtIntersect1` (threads may query one scene at once, also while it is
/// committed again; they do not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `rayhit` holds `M` pointers, each NULL or to a
/// writable `KDRTRayHit`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect1Mp(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut *mut KDRTRayHit,
    M: u32,
) {
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(rayhit.is_null(), M as usize)?;
        // SAFETY: the contract; each entry is read within the `M` pointers.
        s.with_committed(|c| unsafe {
            for i in 0..M as usize {
                let at = rayhit.add(i).read_unaligned();
                if at.is_null() {
                    return Err(null_entry());
                }
                intersect_at(c, context, at)?;
            }
            Ok(())
        })?
    })
}

/// [`kdrtOccluded1M`] over an array of `M` pointers to rays; NULL as in [`kdrtIntersect1Mp`].
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `ray` with `M > 0` or a NULL entry
/// (the entries before it are traced) sets it on the scene's device, and a NULL `ray` with `M = 0`
/// is no error; a NULL `context` is allowed. Errors: on the scene's device,
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `ray` with `M > 0` or a NULL entry,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed (with no rays too). Thread safety:
/// thread-safe, as `kdrtIntersect1` (threads may query one scene at once, also while it is
/// committed again; they do not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `ray` holds `M` pointers, each NULL or to a
/// writable `KDRTRay`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccluded1Mp(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *mut *mut KDRTRay,
    M: u32,
) {
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(ray.is_null(), M as usize)?;
        // SAFETY: the contract; each entry is read within the `M` pointers.
        s.with_committed(|c| unsafe {
            for i in 0..M as usize {
                let at = ray.add(i).read_unaligned();
                if at.is_null() {
                    return Err(null_entry());
                }
                occlude_at(c, context, at)?;
            }
            Ok(())
        })?
    })
}

/// Finds the closest hits of `M` packets of `N` rays in SOA layout (`KDRTRayHitN`, each
/// packet `byteStride` bytes after the one before), as `kdrtIntersect1` does for each ray.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `rayhit` with `N * M > 0` sets it on
/// the scene's device, and a NULL `rayhit` with `N * M = 0` is no error; a NULL `context` is
/// allowed. Errors: on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `rayhit` with
/// `N * M > 0`, `KDRT_ERROR_INVALID_OPERATION` for a scene never committed (with no rays too).
/// Thread safety: thread-safe, as `kdrtIntersect1` (threads may query one scene at once, also while
/// it is committed again; they do not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `rayhit` points to `M` writable `KDRTRayHitN`
/// blocks of `N` rays, `byteStride` bytes apart.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersectNM(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHitN,
    N: u32,
    M: u32,
    byteStride: usize,
) {
    let n = N as usize;
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(rayhit.is_null(), n * M as usize)?;
        // SAFETY: the contract; each block and index below is inside the stream.
        s.with_committed(|c| unsafe {
            for m in 0..M as usize {
                let base = rayhit.cast::<u8>().add(m * byteStride).cast::<f32>();
                for i in 0..n {
                    if let Some(hit) = c.intersect(context, &soa_ray(base, n, i))? {
                        write_soa_hit(base, n, i, &hit);
                    }
                }
            }
            Ok(())
        })?
    })
}

/// Tests `M` packets of `N` rays in SOA layout (`KDRTRayN`), as `kdrtOccluded1` does for each
/// ray (`tfar = -inf` where blocked).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `ray` with `N * M > 0` sets it on the
/// scene's device, and a NULL `ray` with `N * M = 0` is no error; a NULL `context` is allowed.
/// Errors: on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `ray` with `N * M > 0`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed (with no rays too). Thread safety:
/// thread-safe, as `kdrtIntersect1` (threads may query one scene at once, also while it is
/// committed again; they do not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `ray` points to `M` writable `KDRTRayN` blocks of
/// `N` rays, `byteStride` bytes apart.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccludedNM(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *mut KDRTRayN,
    N: u32,
    M: u32,
    byteStride: usize,
) {
    let n = N as usize;
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(ray.is_null(), n * M as usize)?;
        // SAFETY: the contract; each block and index below is inside the stream.
        s.with_committed(|c| unsafe {
            for m in 0..M as usize {
                let base = ray.cast::<u8>().add(m * byteStride).cast::<f32>();
                for i in 0..n {
                    if c.occluded(context, &soa_ray(base, n, i))? {
                        base.add(TFAR * n + i).write_unaligned(f32::NEG_INFINITY);
                    }
                }
            }
            Ok(())
        })?
    })
}

/// Finds the closest hits of `N` rays in pointer SOA layout (`KDRTRayHitNp`), as
/// `kdrtIntersect1` does for each.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `rayhit` with `N > 0` sets it on the
/// scene's device, but with `N = 0` it is read all the same on a committed scene (pass a readable
/// `rayhit`); the pointers inside it are not checked; a NULL `context` is allowed. Errors: on the
/// scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `rayhit` with `N > 0`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `rayhit` is NULL or readable, and each of its
/// pointers holds `N` values (the ray's readable, the hit's and `tfar` writable).
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersectNp(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *const KDRTRayHitNp,
    N: u32,
) {
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(rayhit.is_null(), N as usize)?;
        // SAFETY: the contract; each index below is under `N`.
        s.with_committed(|c| unsafe {
            if N == 0 {
                return Ok(());
            }
            let KDRTRayHitNp { ray: r, hit: h } = rayhit.read_unaligned();
            for i in 0..N as usize {
                let Some(hit) = c.intersect(context, &np_ray(&r, i))? else { continue };
                r.tfar.add(i).write_unaligned(hit.t);
                h.Ng_x.add(i).write_unaligned(hit.ng.x);
                h.Ng_y.add(i).write_unaligned(hit.ng.y);
                h.Ng_z.add(i).write_unaligned(hit.ng.z);
                h.u.add(i).write_unaligned(hit.u);
                h.v.add(i).write_unaligned(hit.v);
                h.primID.add(i).write_unaligned(hit.prim_id);
                h.geomID.add(i).write_unaligned(hit.geom_id);
                h.instID[0].add(i).write_unaligned(hit.inst_id);
            }
            Ok(())
        })?
    })
}

/// Tests `N` rays in pointer SOA layout (`KDRTRayNp`), as `kdrtOccluded1` does for each.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `ray` with `N > 0` sets it on the
/// scene's device, but with `N = 0` it is read all the same on a committed scene (pass a readable
/// `ray`); the pointers inside it are not checked; a NULL `context` is allowed. Errors: on the
/// scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `ray` with `N > 0`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `ray` is NULL or readable, and each of its pointers
/// holds `N` values (`tfar` writable).
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccludedNp(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *const KDRTRayNp,
    N: u32,
) {
    entry!(scene, (), |s: &KDRTSceneTy| {
        check_stream(ray.is_null(), N as usize)?;
        // SAFETY: the contract; each index below is under `N`.
        s.with_committed(|c| unsafe {
            let r = ray.read_unaligned();
            for i in 0..N as usize {
                if c.occluded(context, &np_ray(&r, i))? {
                    r.tfar.add(i).write_unaligned(f32::NEG_INFINITY);
                }
            }
            Ok(())
        })?
    })
}
