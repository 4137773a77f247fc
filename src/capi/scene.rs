//! Scenes: attaching geometries, flags, build quality, commit and bounds.

use super::boundary::{DeviceOwned, entry, refcount};
use super::device::{KDRTDevice, KDRTDeviceTy};
use super::enums::*;
use super::error::ErrorState;
use super::filter::{Filters, SceneCommit};
use super::geometry::{KDRTGeometry, KDRTGeometryTy};
use super::handle::{borrow, into_handle, share};
use super::locks::lock;
use super::locks::user_callback;
use super::published::{Published, forget_on_this_thread};
use super::types::*;
use crate::scene::{INVALID_GEOMETRY_ID, ProgressMonitor};
use crate::{Aabb, Error};
use crate::{BuildConfig, BuildQuality, Scene};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

/// A scene. Opaque to C.
// The core scene over the C geometries, behind its lock, and its last commit as queries read it.
pub struct KDRTSceneTy {
    device: Arc<KDRTDeviceTy>,
    scene: Mutex<Scene<Arc<KDRTGeometryTy>>>,
    /// The flags as last set, for `kdrtGetSceneFlags` (the core scene takes the robust bit).
    flags: AtomicU32,
    committed: Arc<Published>,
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
    fn flags(&self) -> RawSceneFlags {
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
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtNewScene(device: KDRTDevice) -> KDRTScene {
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
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtRetainScene(scene: KDRTScene) {
    refcount!(retain, scene)
}

/// Drops a reference to `scene`; the last one frees it and releases its geometries. NULL is
/// ignored. Thread-safe.
///
/// # Safety
/// `scene` is NULL or a live scene handle whose reference the caller gives up.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtReleaseScene(scene: KDRTScene) {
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
/// # Safety
/// `scene` and `geometry` are NULL or live handles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtAttachGeometry(scene: KDRTScene, geometry: KDRTGeometry) -> u32 {
    entry!(scene, INVALID_GEOMETRY_ID, |s| {
        // SAFETY: `geometry` is NULL or live, per the contract.
        let g = unsafe { geometry_of(s, geometry) }?;
        Ok(lock(&s.scene).attach_geometry(g))
    })
}

/// Attaches `geometry` to `scene` at `geomID`. `KDRT_ERROR_INVALID_OPERATION` when the ID is
/// taken, `KDRT_ERROR_INVALID_ARGUMENT` when it is `KDRT_INVALID_GEOMETRY_ID` or for NULL handles.
///
/// # Safety
/// `scene` and `geometry` are NULL or live handles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtAttachGeometryByID(scene: KDRTScene, geometry: KDRTGeometry, geomID: u32) {
    entry!(scene, (), |s| {
        // SAFETY: `geometry` is NULL or live, per the contract.
        let g = unsafe { geometry_of(s, geometry) }?;
        lock(&s.scene).attach_at(geomID, g)
    })
}

/// Detaches the geometry at `geomID` from `scene`, dropping the scene's reference; the ID
/// becomes free. `KDRT_ERROR_INVALID_OPERATION` when nothing is attached there.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtDetachGeometry(scene: KDRTScene, geomID: u32) {
    entry!(scene, (), |s| {
        lock(&s.scene).detach(geomID)?;
        Ok(())
    })
}

/// [`kdrtGetGeometry`] (Embree's `rtcGetGeometryThreadSafe`): kdrt's lookup takes the
/// scene's lock, so both are safe to call while other threads attach and detach.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetGeometryThreadSafe(scene: KDRTScene, geomID: u32) -> KDRTGeometry {
    entry!(scene, std::ptr::null_mut(), |s| get_geometry(s, geomID))
}

/// The geometry attached at `geomID`, without adding a reference; NULL with
/// `KDRT_ERROR_INVALID_ARGUMENT` when nothing is attached there.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetGeometry(scene: KDRTScene, geomID: u32) -> KDRTGeometry {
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
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetSceneFlags(scene: KDRTScene, flags: RawSceneFlags) {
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
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetSceneFlags(scene: KDRTScene) -> RawSceneFlags {
    entry!(scene, RawSceneFlags::from(KDRTSceneFlags::KDRT_SCENE_FLAG_NONE), |s| Ok(s.flags()))
}

/// Sets the build quality of the next commit: `LOW`, `MEDIUM` or `HIGH`. `REFIT` and unknown
/// values set `KDRT_ERROR_INVALID_ARGUMENT`.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetSceneBuildQuality(scene: KDRTScene, quality: RawBuildQuality) {
    entry!(scene, (), |s| {
        let Some(q) = preset_quality(quality) else {
            let message = format!("quality {} is not a scene build quality (LOW, MEDIUM or HIGH)", quality.0);
            return Err(Error::invalid_argument(message));
        };
        lock(&s.scene).set_build_quality(q);
        Ok(())
    })
}

/// Builds the kd-tree over the committed triangles of all enabled attached geometries and
/// makes it the one queries use. A geometry never committed is left out with
/// `KDRT_ERROR_INVALID_OPERATION`. Queries on other threads meanwhile see the previous commit, then this one.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtCommitScene(scene: KDRTScene) {
    entry!(scene, (), commit)
}

/// Embree's `rtcJoinCommitScene`: the calling thread takes part in the scene's commit. kdrt's
/// commits run on the device's build threads (`threads=`), so this commits as
/// [`kdrtCommitScene`] does, waiting for them; threads calling it at once each commit the same
/// state (the same tree), and queries see one of the results.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtJoinCommitScene(scene: KDRTScene) {
    entry!(scene, (), commit)
}

/// The commit of [`kdrtCommitScene`]. The build runs outside the scene's lock. Geometries left
/// out are an error after the commit is published; a failed build's error is the one reported
/// then (no commit was made).
fn commit(s: &KDRTSceneTy) -> Result<(), Error> {
    let (snapshot, filters) = {
        let scene = lock(&s.scene);
        let context_filters = s.flags().contains(KDRTSceneFlags::KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
        let filters = scene.geometries().map(|(id, g)| (id, g.filters()));
        (scene.snapshot(), Filters::new(filters, context_filters))
    };
    let built = snapshot.commit()?;
    let memory = s.device.reserve(built.bytes(), "the committed tree and leaves")?;
    s.committed.publish(SceneCommit { scene: built, filters, _memory: memory });
    match snapshot.skipped() {
        [] => Ok(()),
        skipped => Err(left_out(skipped)),
    }
}

/// The error of the geometries a commit left out, by ID.
fn left_out(ids: &[u32]) -> Error {
    let message = match ids {
        [id] => {
            format!("geometry {id} was left out: it was never committed, or it instances no scene or one not committed")
        }
        _ => {
            let ids: Vec<String> = ids.iter().map(u32::to_string).collect();
            format!(
                "geometries {} were left out: each geometry was never committed, or instances no scene or one not committed",
                ids.join(", ")
            )
        }
    };
    Error::invalid_operation(message)
}

/// The device `scene` was made on, with a reference the caller owns (release it with
/// `kdrtReleaseDevice`), as Embree's `rtcGetSceneDevice`; NULL for a NULL scene.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetSceneDevice(scene: KDRTScene) -> KDRTDevice {
    entry!(scene, std::ptr::null_mut(), |s| Ok(into_handle(Arc::clone(&s.device))))
}

/// Writes the bounds of the committed scene to `bounds_o` (lower `+inf`, upper `-inf` when
/// empty). `KDRT_ERROR_INVALID_OPERATION` for an uncommitted scene,
/// `KDRT_ERROR_INVALID_ARGUMENT` for NULL arguments; `bounds_o` is then untouched.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `bounds_o` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetSceneBounds(scene: KDRTScene, bounds_o: *mut KDRTBounds) {
    // SAFETY: `bounds_o` is NULL or writable, per the contract.
    entry!(scene, (), |s| unsafe { write_bounds(s, bounds_o, |bounds| bounds) })
}

/// Writes the bounds of the committed scene at the start and the end of the time range to
/// `bounds_o` (Embree's `rtcGetSceneLinearBounds`): kdrt's geometries have one time step, so
/// both are [`kdrtGetSceneBounds`]'s. The same errors, and `bounds_o` untouched on them.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `bounds_o` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtGetSceneLinearBounds(scene: KDRTScene, bounds_o: *mut KDRTLinearBounds) {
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

/// The user's pointer for a progress monitor, handed back untouched.
#[derive(Clone, Copy)]
struct MonitorPtr(*mut std::ffi::c_void);

// SAFETY: kdrt never dereferences the pointer; it passes it back to the user's own callback,
// which Embree's contract allows on any thread.
unsafe impl Send for MonitorPtr {}
// SAFETY: as above.
unsafe impl Sync for MonitorPtr {}

/// Sets the function called with the progress of `scene`'s commits, from 0 to 1, with `ptr`
/// handed back (NULL removes it), as Embree's `rtcSetSceneProgressMonitorFunction`. kdrt calls
/// it on the committing thread when a commit starts and when its tree is built; when it returns
/// false the commit fails with `KDRT_ERROR_CANCELLED` and the scene keeps its previous commit
/// (a later commit works).
///
/// # Safety
/// `scene` is NULL or a live scene handle; `progress` is NULL or a function with the
/// `KDRTProgressMonitorFunction` signature, callable while the scene lives.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn kdrtSetSceneProgressMonitorFunction(
    scene: KDRTScene,
    progress: KDRTProgressMonitorFunction,
    ptr: *mut std::ffi::c_void,
) {
    entry!(scene, (), |s| {
        let user = MonitorPtr(ptr);
        let monitor = progress.map(|f| {
            ProgressMonitor(Arc::new(move |done: f64| {
                let user = user;
                // SAFETY: the user's callback, with the user's pointer, per the contract.
                user_callback(|| unsafe { f(user.0, done) })
            }))
        });
        lock(&s.scene).set_progress_monitor(monitor);
        Ok(())
    })
}
