//! Geometries: triangle and quad meshes, instances of scenes and user geometry (their buffers
//! are set in `geometry_buffers.rs`, their transforms in `instance.rs`, their callbacks in
//! `user_geometry.rs`), with their commit, mask, user data, enabled state and filters.

use super::boundary::{DeviceOwned, entry, refcount};
use super::buffer::{Binding, FIXED_SLOTS, Slot};
use super::device::KDRTDevice;
use super::device::KDRTDeviceTy;
use super::enums::*;
use super::error::ErrorState;
use super::filter::GeometryFilters;
use super::geometry_type::{Modelled, modelled};
use super::handle::{into_handle, share};
use super::locks::lock;
use super::published::Published;
use super::types::*;
use super::user_geometry::{HostPrimitives, UserSettings};
use crate::scene::{Instance, SceneMember, Shape};
use crate::{Error, SceneGeometry, TriangleMesh, VertexAttribute};
use glam::Affine3A;
use std::ffi::c_void;
use std::sync::{Arc, Mutex};

/// The user's opaque pointer, stored and handed back, never dereferenced.
#[derive(Clone, Copy)]
struct UserPtr(*mut c_void);

// SAFETY: kdrt never dereferences the pointer; it only returns it to the user.
unsafe impl Send for UserPtr {}

/// An instance's scene and transform, as last set.
#[derive(Clone)]
pub(crate) struct InstanceSettings {
    /// The commits of the instanced scene (held apart from the scene's handle, so a scene and
    /// the instances of it import each other in neither direction); its commit as of each
    /// commit of a scene holding the instance is what that commit places.
    pub(crate) scene: Option<Arc<Published>>,
    /// From the instanced scene's space to the instancing scene's.
    pub(crate) object_to_world: Affine3A,
}

/// What the last `kdrtCommitGeometry` made, which scene commits build from.
enum Committed {
    /// Nothing yet.
    Nothing,
    /// The triangles (a quad mesh's halves), copied out of the buffers.
    Mesh(Arc<TriangleMesh>),
    /// The instance's settings.
    Instance(InstanceSettings),
    /// A user geometry's primitive count.
    User(u32),
}

/// What a geometry holds, behind its lock: what its scenes build from (committed, mask,
/// enabled), and the C side's buffer bindings or instance settings, user pointer and filters.
pub(super) struct GeometryState {
    /// Index, vertex, then one per vertex attribute slot ([`Slot::index`]).
    pub(super) bindings: Vec<Option<Binding>>,
    /// For an instance, its settings as last set; `None` for the other types.
    pub(super) instance: Option<InstanceSettings>,
    /// For a user geometry, its count and callbacks as last set; `None` for the other types.
    pub(super) user: Option<UserSettings>,
    /// A quad mesh (`KDRT_GEOMETRY_TYPE_QUAD`): `UINT4` indices, built as two triangles a quad.
    pub(super) quads: bool,
    committed: Committed,
    mask: u32,
    enabled: bool,
    user_data: UserPtr,
    intersect_filter: KDRTFilterFunctionN,
    occluded_filter: KDRTFilterFunctionN,
}

/// A geometry: a triangle or quad mesh, an instance or user geometry. Opaque to C.
pub struct KDRTGeometryTy {
    pub(crate) device: Arc<KDRTDeviceTy>,
    pub(super) state: Mutex<GeometryState>,
}

impl DeviceOwned for KDRTGeometryTy {
    const ARGUMENT: &'static str = "geometry";

    fn errors(&self) -> &ErrorState {
        &self.device.errors
    }
}

/// Handle to a geometry (Embree's `RTCGeometry`).
pub type KDRTGeometry = *mut KDRTGeometryTy;

impl KDRTGeometryTy {
    /// The filters and user pointer a scene commit takes (for an instance, with the filters of
    /// its scene's current commit; for a user geometry, with its callbacks as now set).
    pub(crate) fn filters(&self) -> GeometryFilters {
        let state = lock(&self.state);
        let instanced = match &state.committed {
            Committed::Instance(InstanceSettings { scene: Some(scene), .. }) => scene.current(),
            _ => None,
        };
        let user = match (&state.committed, &state.user) {
            (Committed::User(_), Some(settings)) => Some(settings.functions),
            _ => None,
        };
        GeometryFilters {
            intersect: state.intersect_filter,
            occluded: state.occluded_filter,
            user_ptr: state.user_data.0,
            instanced,
            user,
        }
    }

    /// The mesh of the last `kdrtCommitGeometry`, `None` before the first and for an instance.
    pub(crate) fn committed_mesh(&self) -> Option<Arc<TriangleMesh>> {
        match &lock(&self.state).committed {
            Committed::Mesh(mesh) => Some(Arc::clone(mesh)),
            Committed::Nothing | Committed::Instance(_) | Committed::User(_) => None,
        }
    }

    /// Runs `body` on the settings of an instance; an error when this geometry is none.
    pub(crate) fn with_instance<T>(&self, body: impl FnOnce(&mut InstanceSettings) -> T) -> Result<T, Error> {
        let mut state = lock(&self.state);
        let settings =
            state.instance.as_mut().ok_or_else(|| Error::invalid_operation("the geometry is not an instance"))?;
        Ok(body(settings))
    }
}

impl SceneMember for Arc<KDRTGeometryTy> {
    /// The geometry as a scene commit builds it now: its last `kdrtCommitGeometry`, for an
    /// instance with its scene's current commit, for a user geometry with its bounds callback
    /// and user pointer as now set (a commit reads the boxes anew). `None` when there is
    /// nothing to build yet
    /// (never committed; an instance of no scene or of one not committed); a disabled geometry
    /// takes no part either way.
    fn current(&self) -> Option<SceneGeometry> {
        let state = lock(&self.state);
        if !state.enabled {
            return Some(SceneGeometry { enabled: false, ..SceneGeometry::new(TriangleMesh::default()) });
        }
        let shape = match &state.committed {
            Committed::Nothing => return None,
            Committed::Mesh(mesh) => Shape::Triangles(Arc::clone(mesh)),
            Committed::Instance(settings) => {
                let commit = settings.scene.as_ref()?.current()?;
                Shape::Instance(Instance::shared(commit, settings.object_to_world))
            }
            Committed::User(count) => {
                let bounds = state.user.as_ref().and_then(|u| u.functions.bounds);
                Shape::User(Arc::new(HostPrimitives::new(*count, bounds, state.user_data.0)))
            }
        };
        Some(SceneGeometry { shape, mask: state.mask, enabled: true })
    }
}

/// Creates a geometry of `type` on `device`: `KDRT_GEOMETRY_TYPE_TRIANGLE` (a mesh, with no
/// buffers yet), `KDRT_GEOMETRY_TYPE_QUAD` (a quad mesh, as Embree's: `UINT4` indices, each quad
/// `v0 v1 v2 v3` the triangles `v0 v1 v3` and `v2 v3 v1`, hits reported on the quad with its
/// `u`, `v`, a triangle stored as `v0 v1 v2 v2`), `KDRT_GEOMETRY_TYPE_INSTANCE` (no scene yet,
/// the identity transform) or `KDRT_GEOMETRY_TYPE_USER` (no primitives and no callbacks yet). Any
/// other of Embree's types sets `KDRT_ERROR_INVALID_OPERATION` naming what kdrt does not model,
/// a value that is no type `KDRT_ERROR_INVALID_ARGUMENT`, and both return NULL, as does a NULL
/// device. The new geometry is enabled and has mask `0xFFFFFFFF`; the caller owns one
/// reference. Thread-safe.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors: on the device, NULL
/// returned: `KDRT_ERROR_INVALID_ARGUMENT` for a value that is no geometry type,
/// `KDRT_ERROR_INVALID_OPERATION` for a type kdrt does not model. Thread safety: thread-safe.
///
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtNewGeometry(device: KDRTDevice, r#type: RawGeometryType) -> KDRTGeometry {
    entry!(device, std::ptr::null_mut(), |_: &KDRTDeviceTy| {
        let kind = KDRTGeometryType::try_from(r#type)
            .map_err(|e| Error::invalid_argument(format!("type {} is not a geometry type", e.value)))?;
        let modelled = modelled(kind)?;
        let instance = (modelled == Modelled::Instance)
            .then_some(InstanceSettings { scene: None, object_to_world: Affine3A::IDENTITY });
        let user = (modelled == Modelled::User).then(UserSettings::default);
        let state = GeometryState {
            bindings: (0..FIXED_SLOTS).map(|_| None).collect(),
            instance,
            user,
            quads: modelled == Modelled::Quads,
            committed: Committed::Nothing,
            mask: u32::MAX,
            enabled: true,
            user_data: UserPtr(std::ptr::null_mut()),
            intersect_filter: None,
            occluded_filter: None,
        };
        // SAFETY: `device` is live and non-NULL (`entry!` borrowed it).
        let device = unsafe { share(device) };
        Ok(into_handle(Arc::new(KDRTGeometryTy { device, state: Mutex::new(state) })))
    })
}

/// Adds a reference to `geometry`. NULL is ignored. Thread-safe.
///
/// NULL: a NULL `geometry` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtRetainGeometry(geometry: KDRTGeometry) {
    refcount!(retain, geometry)
}

/// Drops a reference to `geometry` (scenes it is attached to keep their own). NULL is ignored.
/// Thread-safe.
///
/// NULL: a NULL `geometry` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic; freeing the geometry releases its buffer objects, and the memory
/// monitor hears of those freed on the releasing thread.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle whose reference the caller gives up.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtReleaseGeometry(geometry: KDRTGeometry) {
    refcount!(release, geometry)
}

/// Copies the vertex and index buffers of a mesh into kdrt, takes an instance's scene and
/// transform as they are set, or a user geometry's primitive count; that is what the next
/// `kdrtCommitScene` of any scene holding the geometry builds from (for an instance, with its
/// scene's commit as of then; for a user geometry, with the boxes its bounds callback gives
/// then, and its callbacks as set then). A mesh whose
/// buffers hold what they held at the last commit keeps what was made of it: in a scene with
/// `KDRT_SCENE_FLAG_DYNAMIC`, its own kd-tree. A mesh without
/// both buffers sets `KDRT_ERROR_INVALID_OPERATION` and keeps the previous copy. Triangles (and
/// quads, whole) with indices out of range or vertices that are not finite are kept here and
/// left out of trees.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_OPERATION` on
/// the geometry's device for a mesh without both an index and a vertex buffer, and no other (an
/// instance and a user geometry always commit). Thread safety: thread-safe with queries and scene commits, which see
/// the copy from before the call or after it; the geometry's lock orders it with other calls on the
/// geometry, but nothing may write the memory its buffers view while it copies.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; shared buffers are still valid.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtCommitGeometry(geometry: KDRTGeometry) {
    entry!(geometry, (), |g| {
        let mut state = lock(&g.state);
        if let Some(settings) = &state.instance {
            state.committed = Committed::Instance(settings.clone());
            return Ok(());
        }
        if let Some(settings) = &state.user {
            state.committed = Committed::User(settings.count);
            return Ok(());
        }
        let (Some(index), Some(vertex)) = (&state.bindings[Slot::Index.index()], &state.bindings[Slot::Vertex.index()])
        else {
            return Err(Error::invalid_operation("the vertex and index buffers must both be set"));
        };
        let mut mesh = match state.quads {
            true => TriangleMesh::from_quads(vertex.read(), index.read()),
            false => TriangleMesh::new(vertex.read(), index.read()),
        };
        mesh.attributes = state.bindings[FIXED_SLOTS..]
            .iter()
            .map(|b| b.as_ref().map(|b| VertexAttribute { components: b.components(), values: b.read_floats() }))
            .collect();
        // A mesh the same as at the last commit stays the same `Arc`, so that a dynamic scene
        // keeps the tree it built from it.
        if !matches!(&state.committed, Committed::Mesh(last) if last.same_bits(&mesh)) {
            state.committed = Committed::Mesh(Arc::new(mesh));
        }
        Ok(())
    })
}

/// Sets whether `g` takes part in the scenes it is attached to, from their next
/// `kdrtCommitScene` on.
fn set_enabled(g: &KDRTGeometryTy, enabled: bool) -> Result<(), Error> {
    lock(&g.state).enabled = enabled;
    Ok(())
}

/// Enables `geometry` (the default) from the next scene commit on.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: none besides the NULL case. Thread
/// safety: thread-safe: the geometry's lock orders it with other calls on the geometry, and a scene
/// commit running at the same time sees the geometry as before the call or as after it.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtEnableGeometry(geometry: KDRTGeometry) {
    entry!(geometry, (), |g| set_enabled(g, true))
}

/// Disables `geometry`: it vanishes from its scenes at their next commit.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: none besides the NULL case. Thread
/// safety: thread-safe: the geometry's lock orders it with other calls on the geometry, and a scene
/// commit running at the same time sees the geometry as before the call or as after it.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtDisableGeometry(geometry: KDRTGeometry) {
    entry!(geometry, (), |g| set_enabled(g, false))
}

/// Sets the mask of `geometry`: a ray hits it only when `ray.mask & mask != 0`. Takes effect
/// at the next scene commit.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: none besides the NULL case. Thread
/// safety: thread-safe: the geometry's lock orders it with other calls on the geometry, and a scene
/// commit running at the same time sees the geometry as before the call or as after it.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryMask(geometry: KDRTGeometry, mask: u32) {
    entry!(geometry, (), |g| {
        lock(&g.state).mask = mask;
        Ok(())
    })
}

/// Stores a user pointer in `geometry`; kdrt never dereferences it.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: none besides the NULL case. Thread
/// safety: thread-safe: the geometry's lock orders it with other calls on the geometry; filters get
/// the pointer as the scene commit they run in took it.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryUserData(geometry: KDRTGeometry, ptr: *mut c_void) {
    entry!(geometry, (), |g| {
        lock(&g.state).user_data = UserPtr(ptr);
        Ok(())
    })
}

/// The user pointer stored in `geometry` (NULL by default, and for a NULL geometry).
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors: none besides the
/// NULL case. Thread safety: thread-safe: it returns the pointer last set, read under the
/// geometry's lock.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryUserData(geometry: KDRTGeometry) -> *mut c_void {
    entry!(geometry, std::ptr::null_mut(), |g| Ok(lock(&g.state).user_data.0))
}

/// Sets the build quality of `geometry`. Every tree of a scene (one, or one per geometry with
/// `KDRT_SCENE_FLAG_DYNAMIC`) is built at the scene's quality; the value is checked (`LOW`,
/// `MEDIUM`, `HIGH` or `REFIT`, else `KDRT_ERROR_INVALID_ARGUMENT`) and otherwise has no
/// effect.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_ARGUMENT` on the
/// geometry's device for a value that is no build quality. Thread safety: thread-safe: the call
/// changes nothing.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryBuildQuality(geometry: KDRTGeometry, quality: RawBuildQuality) {
    entry!(geometry, (), |_| {
        KDRTBuildQuality::try_from(quality)
            .map_err(|e| Error::invalid_argument(format!("quality {} is not a build quality", e.value)))?;
        Ok(())
    })
}

/// Sets the number of time steps of `geometry` (Embree's `rtcSetGeometryTimeStepCount`). kdrt
/// models no motion blur: 1, the default, is accepted; any other count sets
/// `KDRT_ERROR_INVALID_OPERATION` naming that.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_OPERATION` on
/// the geometry's device for any count but 1. Thread safety: thread-safe: the call changes nothing.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryTimeStepCount(geometry: KDRTGeometry, timeStepCount: u32) {
    entry!(geometry, (), |_| {
        if timeStepCount != 1 {
            let message = format!("{timeStepCount} time steps: kdrt does not model motion blur (one time step only)");
            return Err(Error::invalid_operation(message));
        }
        Ok(())
    })
}

/// Sets the time range of `geometry` (Embree's `rtcSetGeometryTimeRange`). With one time step
/// the range changes nothing; it is checked (`startTime <= endTime`, else
/// `KDRT_ERROR_INVALID_ARGUMENT`) and otherwise has no effect.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: `KDRT_ERROR_INVALID_ARGUMENT` on the
/// geometry's device when `startTime` is greater than `endTime` (a NaN passes). Thread safety:
/// thread-safe: the call changes nothing.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryTimeRange(geometry: KDRTGeometry, startTime: f32, endTime: f32) {
    entry!(geometry, (), |_| {
        if startTime > endTime {
            return Err(Error::invalid_argument(format!("startTime {startTime} is after endTime {endTime}")));
        }
        Ok(())
    })
}

/// Sets the filter called with each hit a closest-hit query finds on `geometry` (Embree's
/// `rtcSetGeometryIntersectFilterFunction`; NULL removes it), from the next commit of its
/// scenes on. The filter gets the hit as a packet of one (`N = 1`: the ray with `tfar` at the
/// hit, the hit, the geometry's user pointer, the query's context); clearing `valid[0]` refuses
/// the hit, and the query goes on as if it were not there. A kept hit is reported as the filter
/// left it.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `filter` removes the
/// filter. Errors: none besides the NULL case. Thread safety: thread-safe: the geometry's lock
/// orders it with other calls on the geometry; the scene commits after it take the new filter, and
/// queries of earlier commits go on calling the one those took.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `filter` is NULL or a function with the
/// `KDRTFilterFunctionN` signature, callable from any thread that queries.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryIntersectFilterFunction(
    geometry: KDRTGeometry,
    filter: KDRTFilterFunctionN,
) {
    entry!(geometry, (), |g| {
        lock(&g.state).intersect_filter = filter;
        Ok(())
    })
}

/// [`kdrtSetGeometryIntersectFilterFunction`] for occlusion queries (Embree's
/// `rtcSetGeometryOccludedFilterFunction`): a hit the filter keeps blocks the ray.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `filter` removes the
/// filter. Errors: none besides the NULL case. Thread safety: thread-safe: the geometry's lock
/// orders it with other calls on the geometry; the scene commits after it take the new filter, and
/// queries of earlier commits go on calling the one those took.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `filter` is NULL or a function with the
/// `KDRTFilterFunctionN` signature, callable from any thread that queries.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryOccludedFilterFunction(
    geometry: KDRTGeometry,
    filter: KDRTFilterFunctionN,
) {
    entry!(geometry, (), |g| {
        lock(&g.state).occluded_filter = filter;
        Ok(())
    })
}
