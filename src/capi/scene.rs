//! Scenes: attaching geometries, flags, build quality and bounds (the commit is in `commit.rs`).

use super::boundary::{DeviceOwned, entry, refcount};
use super::device::{KDRTDevice, KDRTDeviceTy};
use super::enums::*;
use super::error::ErrorState;
use super::filter::SceneCommit;
use super::geometry::{KDRTGeometry, KDRTGeometryTy};
use super::handle::{borrow, into_handle, share};
use super::locks::lock;
use super::published::{Published, forget_on_this_thread};
use super::types::*;
use crate::scene::INVALID_GEOMETRY_ID;
use crate::{Aabb, Error};
use crate::{BuildConfig, BuildQuality, Scene};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

/// A scene. Opaque to C.
// The core scene over the C geometries, behind its lock, and its last commit as queries read it.
pub struct KDRTSceneTy {
    pub(super) device: Arc<KDRTDeviceTy>,
    pub(super) scene: Mutex<Scene<Arc<KDRTGeometryTy>>>,
    /// The flags as last set, for `kdrtGetSceneFlags` (the core scene takes the robust bit).
    flags: AtomicU32,
    pub(super) committed: Arc<Published>,
}

impl Drop for KDRTSceneTy {
    fn drop(&mut self) {
        // This thread's copy of the committed state may be this scene's: let it go now.
        forget_on_this_thread();
    }
}

impl DeviceOwned for KDRTSceneTy {
    const ARGUMENT: &'static str = "scene";

    fn errors(&self) -> &ErrorState {
        &self.device.errors
    }
}

/// Handle to a scene (Embree's `RTCScene`).
pub type KDRTScene = *mut KDRTSceneTy;

impl KDRTSceneTy {
    /// Runs `body` on the last committed state (see [`Published`]: no lock and no reference
    /// count on this path); an invalid-operation error when there is none.
    #[inline]
    pub(crate) fn with_committed<T>(&self, body: impl FnOnce(&SceneCommit) -> T) -> Result<T, Error> {
        /// The error, kept out of the query path.
        #[cold]
        #[inline(never)]
        fn uncommitted() -> Error {
            Error::invalid_operation("the scene is not committed")
        }
        self.committed.with(body).ok_or_else(uncommitted)
    }

    /// The flags as last set.
    pub(super) fn flags(&self) -> RawSceneFlags {
        RawSceneFlags(self.flags.load(Ordering::Relaxed))
    }

    /// The scene's commits, for the instances of it.
    pub(crate) fn published(&self) -> Arc<Published> {
        Arc::clone(&self.committed)
    }

    /// The device the scene was made on.
    pub(crate) fn device(&self) -> &Arc<KDRTDeviceTy> {
        &self.device
    }

    /// Sets the configuration of the next commits; it overrides the quality's preset.
    pub(crate) fn set_build_config(&self, config: BuildConfig) -> Result<(), Error> {
        lock(&self.scene).set_build_config(config)
    }
}

/// The builder preset of a `KDRT_BUILD_QUALITY_*` value: the one mapping of the C qualities to
/// the core's; `None` for `REFIT` and unknown values, which have no preset.
pub(crate) fn preset_quality(raw: RawBuildQuality) -> Option<BuildQuality> {
    match KDRTBuildQuality::try_from(raw).ok()? {
        KDRTBuildQuality::KDRT_BUILD_QUALITY_LOW => Some(BuildQuality::Low),
        KDRTBuildQuality::KDRT_BUILD_QUALITY_MEDIUM => Some(BuildQuality::Medium),
        KDRTBuildQuality::KDRT_BUILD_QUALITY_HIGH => Some(BuildQuality::High),
        KDRTBuildQuality::KDRT_BUILD_QUALITY_REFIT => None,
    }
}

/// Creates an empty, uncommitted scene on `device` (flags `NONE`, quality `MEDIUM`). NULL
/// with `KDRT_ERROR_INVALID_ARGUMENT` for a NULL device. The caller owns one reference.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors: none besides the
/// NULL case (the device's `isa=` was checked when the device was made). Thread safety:
/// thread-safe.
///
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtNewScene(device: KDRTDevice) -> KDRTScene {
    entry!(device, std::ptr::null_mut(), |dev: &KDRTDeviceTy| {
        let mut scene = Scene::default();
        scene.set_threads(dev.threads.clone());
        if let Some(isa) = dev.isa {
            scene.set_isa(isa)?;
        }
        // SAFETY: `device` is live and non-NULL (`entry!` borrowed it).
        let device = unsafe { share(device) };
        Ok(into_handle(Arc::new(KDRTSceneTy {
            device,
            scene: Mutex::new(scene),
            flags: AtomicU32::new(KDRTSceneFlags::KDRT_SCENE_FLAG_NONE as u32),
            committed: Arc::default(),
        })))
    })
}

/// Adds a reference to `scene`. NULL is ignored. Thread-safe.
///
/// NULL: a NULL `scene` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtRetainScene(scene: KDRTScene) {
    refcount!(retain, scene)
}

/// Drops a reference to `scene`; the last one frees it and releases its geometries. NULL is
/// ignored. Thread-safe.
///
/// NULL: a NULL `scene` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic; the scene's commit goes when nothing holds it any more: an instance
/// of the scene, a commit of a scene instancing it, or another thread that queried it last (until
/// that thread queries another commit, releases a scene or exits; the memory monitor hears of it
/// then, on that thread).
///
/// # Safety
/// `scene` is NULL or a live scene handle whose reference the caller gives up.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtReleaseScene(scene: KDRTScene) {
    refcount!(release, scene)
}

/// An owning reference to `geometry`; an error when it is NULL or not on the scene's device.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
unsafe fn geometry_of(scene: &KDRTSceneTy, geometry: KDRTGeometry) -> Result<Arc<KDRTGeometryTy>, Error> {
    // SAFETY: NULL or live, per the contract of the exported function passing it.
    let g = unsafe { borrow(geometry) }.ok_or_else(|| Error::invalid_argument("geometry is NULL"))?;
    if !Arc::ptr_eq(&g.device, &scene.device) {
        return Err(Error::invalid_argument("geometry belongs to another device"));
    }
    // SAFETY: live and non-NULL (borrowed above).
    Ok(unsafe { share(geometry) })
}

/// Attaches `geometry` to `scene` at the lowest free ID (from 0; detached IDs are reused)
/// and returns the ID; the scene holds a reference. The change shows at the next commit.
/// `KDRT_INVALID_GEOMETRY_ID` with `KDRT_ERROR_INVALID_ARGUMENT` for NULL handles or a
/// geometry of another device.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback), a NULL `geometry` sets it on the scene's
/// device; both return `KDRT_INVALID_GEOMETRY_ID`. Errors: `KDRT_ERROR_INVALID_ARGUMENT` on the
/// scene's device for a NULL `geometry` or one of another device. Thread safety: thread-safe, as in
/// Embree: the scene's lock lets several threads attach at once, each geometry getting an ID of its
/// own, also while the scene is queried or committed (the geometry takes part from the commit that
/// takes the scene after it).
///
/// # Safety
/// `scene` and `geometry` are NULL or live handles.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtAttachGeometry(scene: KDRTScene, geometry: KDRTGeometry) -> u32 {
    entry!(scene, INVALID_GEOMETRY_ID, |s| {
        // SAFETY: `geometry` is NULL or live, per the contract.
        let g = unsafe { geometry_of(s, geometry) }?;
        Ok(lock(&s.scene).attach_geometry(g))
    })
}

/// Attaches `geometry` to `scene` at `geomID`. `KDRT_ERROR_INVALID_OPERATION` when the ID is
/// taken, `KDRT_ERROR_INVALID_ARGUMENT` when it is `KDRT_INVALID_GEOMETRY_ID` or for NULL handles.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `geometry` sets it on the scene's
/// device; nothing is attached. Errors: on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a
/// NULL `geometry`, one of another device or a `geomID` of `KDRT_INVALID_GEOMETRY_ID`,
/// `KDRT_ERROR_INVALID_OPERATION` for an ID taken. Thread safety: thread-safe, as
/// `kdrtAttachGeometry` (of two threads attaching at one ID, one fails).
///
/// # Safety
/// `scene` and `geometry` are NULL or live handles.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtAttachGeometryByID(scene: KDRTScene, geometry: KDRTGeometry, geomID: u32) {
    entry!(scene, (), |s| {
        // SAFETY: `geometry` is NULL or live, per the contract.
        let g = unsafe { geometry_of(s, geometry) }?;
        lock(&s.scene).attach_at(geomID, g)
    })
}

/// Detaches the geometry at `geomID` from `scene`, dropping the scene's reference; the ID
/// becomes free. `KDRT_ERROR_INVALID_OPERATION` when nothing is attached there.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_OPERATION` on
/// the scene's device when nothing is attached at `geomID`. Thread safety: thread-safe, as in
/// Embree: the scene's lock orders it with the attaching and detaching of other threads; queries go
/// on seeing the last commit, and the commits that take the scene after it leave the geometry out.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtDetachGeometry(scene: KDRTScene, geomID: u32) {
    entry!(scene, (), |s| {
        lock(&s.scene).detach(geomID)?;
        Ok(())
    })
}

/// [`kdrtGetGeometry`] (Embree's `rtcGetGeometryThreadSafe`): kdrt's lookup takes the
/// scene's lock, so both are safe to call while other threads attach and detach.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors:
/// `KDRT_ERROR_INVALID_ARGUMENT` on the scene's device, NULL returned, when nothing is attached at
/// `geomID`. Thread safety: thread-safe: the lookup takes the scene's lock; the pointer holds no
/// reference, so a detach on another thread may free the geometry.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryThreadSafe(scene: KDRTScene, geomID: u32) -> KDRTGeometry {
    entry!(scene, std::ptr::null_mut(), |s| get_geometry(s, geomID))
}

/// The geometry attached at `geomID`, without adding a reference; NULL with
/// `KDRT_ERROR_INVALID_ARGUMENT` when nothing is attached there.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors:
/// `KDRT_ERROR_INVALID_ARGUMENT` on the scene's device, NULL returned, when nothing is attached at
/// `geomID`. Thread safety: thread-safe, unlike Embree's `rtcGetGeometry`: the lookup takes the
/// scene's lock; the pointer holds no reference, so a detach on another thread may free the
/// geometry.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometry(scene: KDRTScene, geomID: u32) -> KDRTGeometry {
    entry!(scene, std::ptr::null_mut(), |s| get_geometry(s, geomID))
}

/// The lookup of [`kdrtGetGeometry`].
fn get_geometry(s: &KDRTSceneTy, geomID: u32) -> Result<KDRTGeometry, Error> {
    match lock(&s.scene).geometry(geomID) {
        Some(g) => Ok(Arc::as_ptr(g).cast_mut()),
        None => Err(Error::invalid_argument(format!("geomID {geomID} is not attached"))),
    }
}

/// Sets the scene flags (a combination of `KDRT_SCENE_FLAG_*`); unknown bits set
/// `KDRT_ERROR_INVALID_ARGUMENT`. They are recorded for `kdrtGetSceneFlags` and take effect at
/// the next commit: `KDRT_SCENE_FLAG_ROBUST` selects robust mode (watertight triangle test,
/// conservative traversal; see `docs/robustness.md`); `KDRT_SCENE_FLAG_DYNAMIC` builds each
/// mesh into a kd-tree of its own, kept while its buffers do not change, and a tree over them,
/// with the `LOW` quality unless one is set (see `docs/builders.md`); the others trace alike.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_ARGUMENT` on the
/// scene's device for unknown bits, the flags then unchanged. Thread safety: thread-safe: the
/// scene's lock orders it with other changes of the scene, and a commit running at the same time
/// builds with the flags from before the call or after it.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetSceneFlags(scene: KDRTScene, flags: RawSceneFlags) {
    entry!(scene, (), |s| {
        let flags =
            flags.checked().map_err(|e| Error::invalid_argument(format!("flags 0x{:x} has unknown bits", e.value)))?;
        let mut scene = lock(&s.scene);
        scene.set_robust(flags.contains(KDRTSceneFlags::KDRT_SCENE_FLAG_ROBUST));
        scene.set_dynamic(flags.contains(KDRTSceneFlags::KDRT_SCENE_FLAG_DYNAMIC));
        s.flags.store(flags.0, Ordering::Relaxed);
        Ok(())
    })
}

/// The scene flags last set (`KDRT_SCENE_FLAG_NONE` for a NULL scene, with an error).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns `KDRT_SCENE_FLAG_NONE`. Errors:
/// none besides the NULL case. Thread safety: thread-safe: it reads the flags last set, atomically.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetSceneFlags(scene: KDRTScene) -> RawSceneFlags {
    entry!(scene, RawSceneFlags::from(KDRTSceneFlags::KDRT_SCENE_FLAG_NONE), |s| Ok(s.flags()))
}

/// Sets the build quality of the next commit: `LOW`, `MEDIUM` or `HIGH`. `REFIT` and unknown
/// values set `KDRT_ERROR_INVALID_ARGUMENT`.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_ARGUMENT` on the
/// scene's device for `REFIT` or a value that is no quality, the quality then unchanged. Thread
/// safety: thread-safe: the scene's lock orders it with other changes of the scene, and a commit
/// running at the same time builds at the quality from before the call or after it.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetSceneBuildQuality(scene: KDRTScene, quality: RawBuildQuality) {
    entry!(scene, (), |s| {
        let Some(q) = preset_quality(quality) else {
            let message = format!("quality {} is not a scene build quality (LOW, MEDIUM or HIGH)", quality.0);
            return Err(Error::invalid_argument(message));
        };
        lock(&s.scene).set_build_quality(q);
        Ok(())
    })
}

/// The device `scene` was made on, with a reference the caller owns (release it with
/// `kdrtReleaseDevice`), as Embree's `rtcGetSceneDevice`; NULL for a NULL scene.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors: none besides the
/// NULL case. Thread safety: thread-safe: the reference it adds to the device is atomic.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetSceneDevice(scene: KDRTScene) -> KDRTDevice {
    entry!(scene, std::ptr::null_mut(), |s| Ok(into_handle(Arc::clone(&s.device))))
}

/// Writes the bounds of the committed scene to `bounds_o` (lower `+inf`, upper `-inf` when
/// empty). `KDRT_ERROR_INVALID_OPERATION` for an uncommitted scene,
/// `KDRT_ERROR_INVALID_ARGUMENT` for NULL arguments; `bounds_o` is then untouched.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `bounds_o` sets it on the scene's
/// device; nothing is written. Errors: on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a
/// NULL `bounds_o`, `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety:
/// thread-safe, as a query: it reads the current commit whole, also while another thread commits
/// the scene.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `bounds_o` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetSceneBounds(scene: KDRTScene, bounds_o: *mut KDRTBounds) {
    // SAFETY: `bounds_o` is NULL or writable, per the contract.
    entry!(scene, (), |s| unsafe { write_bounds(s, bounds_o, |bounds| bounds) })
}

/// Writes the bounds of the committed scene at the start and the end of the time range to
/// `bounds_o` (Embree's `rtcGetSceneLinearBounds`): kdrt's geometries have one time step, so
/// both are [`kdrtGetSceneBounds`]'s. The same errors, and `bounds_o` untouched on them.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `bounds_o` sets it on the scene's
/// device; nothing is written. Errors: on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a
/// NULL `bounds_o`, `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety:
/// thread-safe, as a query: it reads the current commit whole, also while another thread commits
/// the scene.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `bounds_o` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetSceneLinearBounds(scene: KDRTScene, bounds_o: *mut KDRTLinearBounds) {
    entry!(scene, (), |s| {
        // SAFETY: `bounds_o` is NULL or writable, per the contract.
        unsafe { write_bounds(s, bounds_o, |bounds| KDRTLinearBounds { bounds0: bounds, bounds1: bounds }) }
    })
}

/// Writes `form` of the committed scene's bounds to `bounds_o`: a NULL `bounds_o` and an
/// uncommitted scene are errors, `bounds_o` then untouched.
///
/// # Safety
/// `bounds_o` is NULL or writable.
unsafe fn write_bounds<T>(s: &KDRTSceneTy, bounds_o: *mut T, form: impl FnOnce(KDRTBounds) -> T) -> Result<(), Error> {
    if bounds_o.is_null() {
        return Err(Error::invalid_argument("bounds_o is NULL"));
    }
    let bounds = s.with_committed(|c| c_bounds(c.bounds()))?;
    // SAFETY: non-NULL and writable, per the contract; `write_unaligned` asks nothing of its
    // alignment.
    unsafe { bounds_o.write_unaligned(form(bounds)) };
    Ok(())
}

/// `b` as C reads it.
fn c_bounds(b: Aabb) -> KDRTBounds {
    KDRTBounds {
        lower_x: b.min.x,
        lower_y: b.min.y,
        lower_z: b.min.z,
        align0: 0.0,
        upper_x: b.max.x,
        upper_y: b.max.y,
        upper_z: b.max.z,
        align1: 0.0,
    }
}
