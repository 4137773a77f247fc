//! Queries from a leaf (kdrt extension): `kdrtIntersect1WithLeaf` is `kdrtIntersect1` that
//! also returns the leaf of the committed tree it found its hit in, `kdrtGetSceneLeaf` finds the
//! leaf that holds a point, and `kdrtIntersect1FromLeaf` / `kdrtOccluded1FromLeaf` trace a ray
//! whose origin lies in that leaf from there, along the tree's ropes, instead of from the root:
//! the secondary rays of a hit (shadow rays, bounces) skip the descent to their own cell. The
//! answers are `kdrtIntersect1`'s and `kdrtOccluded1`'s exactly; see
//! `CommittedScene::occluded_from_leaf`.

use super::boundary::entry;
use super::convert::{core_ray, write_hit};
use super::scene::KDRTScene;
use super::types::*;
use crate::Error;
use crate::scene::INVALID_GEOMETRY_ID;
use glam::Vec3;

/// The leaf of `scene`'s committed kd-tree whose cell holds the point `(x, y, z)`, for
/// [`kdrtIntersect1FromLeaf`] and [`kdrtOccluded1FromLeaf`]; `KDRT_INVALID_GEOMETRY_ID` for a
/// point outside the tree or not finite, or a scene whose queries do not start in leaves
/// (those queries then trace from the root whatever leaf they are given). An uncommitted scene
/// sets `KDRT_ERROR_INVALID_OPERATION`. A leaf is valid for the commit it was found in.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns `KDRT_INVALID_GEOMETRY_ID`.
/// Errors: `KDRT_ERROR_INVALID_OPERATION` on the scene's device for a scene never committed
/// (`KDRT_INVALID_GEOMETRY_ID` returned). Thread safety: thread-safe, as a query: it reads the
/// current commit whole, also while another thread commits the scene (the leaf is then of the
/// commit it read).
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetSceneLeaf(scene: KDRTScene, x: f32, y: f32, z: f32) -> u32 {
    entry!(scene, INVALID_GEOMETRY_ID, |s| {
        s.with_committed(|c| c.scene.leaf_at(Vec3::new(x, y, z)).unwrap_or(INVALID_GEOMETRY_ID))
    })
}

/// [`kdrtIntersect1`](super::kdrtIntersect1), returning the leaf its hit was found in, where the
/// hit's secondary rays start ([`kdrtIntersect1FromLeaf`], [`kdrtOccluded1FromLeaf`]), at no
/// extra cost; `KDRT_INVALID_GEOMETRY_ID` on a miss, an error, where filters are called or the
/// scene's queries do not start in leaves (instanced, robust mode).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns `KDRT_INVALID_GEOMETRY_ID`; a
/// NULL `rayhit` sets it on the scene's device, writing nothing (returning
/// `KDRT_INVALID_GEOMETRY_ID`); a NULL `context` is allowed (no context filter). Errors: on the
/// scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `rayhit`,
/// `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety: thread-safe, as
/// `kdrtIntersect1` (threads may query one scene at once, also while it is committed again; they do
/// not share a `context` a filter may see).
///
/// # Safety
/// As `kdrtIntersect1`'s.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect1WithLeaf(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHit,
) -> u32 {
    entry!(scene, INVALID_GEOMETRY_ID, |s| {
        // SAFETY: NULL or valid and writable, per the contract.
        let rayhit = unsafe { rayhit.as_mut() }.ok_or_else(|| Error::invalid_argument("rayhit is NULL"))?;
        s.with_committed(|c| {
            let (hit, leaf) = if c.filtered(false, context) {
                // SAFETY: `context` is NULL or readable, per the contract.
                (unsafe { c.intersect(context, &rayhit.ray) }?, None)
            } else {
                c.scene.intersect_with_leaf(&core_ray(&rayhit.ray)).map_or((None, None), |(h, l)| (Some(h), l))
            };
            if let Some(hit) = hit {
                write_hit(rayhit, &hit);
            }
            Ok(leaf.unwrap_or(INVALID_GEOMETRY_ID))
        })?
    })
}

/// [`kdrtIntersect1`](super::kdrtIntersect1) of a ray whose origin lies in the cell of `leaf`
/// ([`kdrtIntersect1WithLeaf`] of the ray whose hit it leaves, or [`kdrtGetSceneLeaf`] of its
/// origin), traced from that leaf: the same answer, sooner.
/// Where the origin is not in that leaf's cell, the scene is instanced or in robust mode, or
/// filters are called, the ray is traced from the root. The same errors as `kdrtIntersect1`.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `rayhit` sets it on the scene's
/// device, writing nothing; a NULL `context` is allowed (no context filter). Errors: on the scene's
/// device, `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `rayhit`, `KDRT_ERROR_INVALID_OPERATION` for a
/// scene never committed. Thread safety: thread-safe, as `kdrtIntersect1` (threads may query one
/// scene at once, also while it is committed again; they do not share a `context` a filter may
/// see). A `leaf` from an earlier commit is no error: where it is not the current commit's leaf
/// holding the origin, the ray is traced from the root.
///
/// # Safety
/// As `kdrtIntersect1`'s.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtIntersect1FromLeaf(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    rayhit: *mut KDRTRayHit,
    leaf: u32,
) {
    entry!(scene, (), |s| {
        // SAFETY: NULL or valid and writable, per the contract.
        let rayhit = unsafe { rayhit.as_mut() }.ok_or_else(|| Error::invalid_argument("rayhit is NULL"))?;
        s.with_committed(|c| {
            let hit = if c.filtered(false, context) {
                // SAFETY: `context` is NULL or readable, per the contract.
                unsafe { c.intersect(context, &rayhit.ray) }?
            } else {
                c.scene.intersect_from_leaf(&core_ray(&rayhit.ray), leaf)
            };
            if let Some(hit) = hit {
                write_hit(rayhit, &hit);
            }
            Ok(())
        })?
    })
}

/// [`kdrtOccluded1`](super::kdrtOccluded1) of a ray whose origin lies in the cell of `leaf`,
/// traced from that leaf, as [`kdrtIntersect1FromLeaf`].
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `ray` sets it on the scene's device,
/// writing nothing; a NULL `context` is allowed (no context filter). Errors: on the scene's device,
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `ray`, `KDRT_ERROR_INVALID_OPERATION` for a scene never
/// committed. Thread safety: thread-safe, as `kdrtIntersect1` (threads may query one scene at once,
/// also while it is committed again; they do not share a `context` a filter may see). A `leaf` from
/// an earlier commit is no error: where it is not the current commit's leaf holding the origin, the
/// ray is traced from the root.
///
/// # Safety
/// As `kdrtOccluded1`'s.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtOccluded1FromLeaf(
    scene: KDRTScene,
    context: *mut KDRTIntersectContext,
    ray: *mut KDRTRay,
    leaf: u32,
) {
    entry!(scene, (), |s| {
        // SAFETY: NULL or valid and writable, per the contract.
        let ray = unsafe { ray.as_mut() }.ok_or_else(|| Error::invalid_argument("ray is NULL"))?;
        let blocked = s.with_committed(|c| {
            if c.filtered(true, context) {
                // SAFETY: `context` is NULL or readable, per the contract.
                unsafe { c.occluded(context, ray) }
            } else {
                Ok(c.scene.occluded_from_leaf(&core_ray(ray), leaf))
            }
        })??;
        if blocked {
            ray.tfar = f32::NEG_INFINITY;
        }
        Ok(())
    })
}
