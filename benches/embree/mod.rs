//! The few calls of the system's Embree 3 (`-lembree3`) the benchmark needs, and a scene that
//! owns its device, its handle and the buffers it shares with Embree.
//!
//! The ray, hit and context structs are kdrt's `#[repr(C)]` twins (`KDRTRay`, `KDRTRayHit`,
//! `KDRTIntersectContext`), whose layouts are Embree's exactly (kdrt asserts the sizes and
//! alignments at compile time). Enum arguments are passed as the `u32` values of
//! `/usr/include/embree3/rtcore_common.h`, written out here rather than taken from kdrt, so
//! that a wrong kdrt value cannot leak into the Embree side.

#[cfg(kdrt_no_embree)]
compile_error!(
    "the benchmarks compare kdrt with Embree 3, which the C compiler could not find: on Debian, \
     apt-get install libembree-dev embree-tools pkg-config (or run ./test --setup)"
);

use kdrt::TriangleMesh;
use kdrt::capi::{
    KDRTIntersectContext, KDRTRay, KDRTRay4, KDRTRay8, KDRTRay16, KDRTRayHit, KDRTRayHit4, KDRTRayHit8, KDRTRayHit16,
};
use std::ffi::{CString, c_char, c_void};
use std::time::Duration;

/// Opaque Embree device.
pub enum RTCDeviceTy {}
/// Opaque Embree scene.
pub enum RTCSceneTy {}
/// Opaque Embree geometry.
pub enum RTCGeometryTy {}
/// `RTCDevice`.
pub type RTCDevice = *mut RTCDeviceTy;
/// `RTCScene`.
pub type RTCScene = *mut RTCSceneTy;
/// `RTCGeometry`.
pub type RTCGeometry = *mut RTCGeometryTy;

/// `RTC_GEOMETRY_TYPE_TRIANGLE`.
const RTC_GEOMETRY_TYPE_TRIANGLE: u32 = 0;
/// `RTC_BUFFER_TYPE_INDEX`.
const RTC_BUFFER_TYPE_INDEX: u32 = 0;
/// `RTC_BUFFER_TYPE_VERTEX`.
const RTC_BUFFER_TYPE_VERTEX: u32 = 1;
/// `RTC_FORMAT_UINT3`.
const RTC_FORMAT_UINT3: u32 = 0x5003;
/// `RTC_FORMAT_FLOAT3`.
const RTC_FORMAT_FLOAT3: u32 = 0x9003;
/// `RTC_ERROR_NONE`.
const RTC_ERROR_NONE: u32 = 0;
/// `RTC_DEVICE_PROPERTY_VERSION`: `major * 10000 + minor * 100 + patch`.
const RTC_DEVICE_PROPERTY_VERSION: u32 = 0;
/// `RTC_BUILD_QUALITY_LOW`: the fastest build (Morton codes, when the geometries' quality is
/// LOW too).
#[allow(dead_code)] // the build benchmark's; the trace benchmark builds at MEDIUM only
pub const RTC_BUILD_QUALITY_LOW: u32 = 0;
/// `RTC_BUILD_QUALITY_MEDIUM`: the default (binned SAH).
pub const RTC_BUILD_QUALITY_MEDIUM: u32 = 1;
/// `RTC_BUILD_QUALITY_HIGH`: binned SAH with spatial splits.
#[allow(dead_code)] // the build benchmark's, as LOW
pub const RTC_BUILD_QUALITY_HIGH: u32 = 2;
/// `RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT`: the context flag Embree's documentation asks for
/// on incoherent rays (kdrt's `KDRT_INTERSECT_CONTEXT_FLAG_INCOHERENT` has the same value).
#[allow(dead_code)] // the trace benchmark's
pub const RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT: u32 = 0;
/// `RTC_INTERSECT_CONTEXT_FLAG_COHERENT`: the flag for coherent rays (camera rays, their
/// shadow rays); Embree's packets then take their coherent traversal.
#[allow(dead_code)] // the trace benchmark's
pub const RTC_INTERSECT_CONTEXT_FLAG_COHERENT: u32 = 1;
/// `RTC_INVALID_GEOMETRY_ID`: `geomID` of a ray that hit nothing.
pub const RTC_INVALID_GEOMETRY_ID: u32 = u32::MAX;

/// Build threads of the device unless asked otherwise: one, as kdrt's device of the
/// single-threaded comparisons (`threads=1`). Tracing is single-threaded either way (the
/// calling thread).
const DEFAULT_BUILD_THREADS: u32 = 1;
/// Bytes of one shared vertex or index triple.
const ITEM_BYTES: usize = 12;
/// Floats of padding after the last vertex: Embree may read a vertex with a 16-byte load.
const VERTEX_PADDING_FLOATS: usize = 1;

#[link(name = "embree3")]
unsafe extern "C" {
    fn rtcNewDevice(config: *const c_char) -> RTCDevice;
    fn rtcReleaseDevice(device: RTCDevice);
    fn rtcGetDeviceError(device: RTCDevice) -> u32;
    fn rtcGetDeviceProperty(device: RTCDevice, prop: u32) -> isize;
    fn rtcNewScene(device: RTCDevice) -> RTCScene;
    fn rtcReleaseScene(scene: RTCScene);
    fn rtcNewGeometry(device: RTCDevice, geometry_type: u32) -> RTCGeometry;
    #[allow(clippy::too_many_arguments)]
    fn rtcSetSharedGeometryBuffer(
        geometry: RTCGeometry,
        buffer_type: u32,
        slot: u32,
        format: u32,
        ptr: *const c_void,
        byte_offset: usize,
        byte_stride: usize,
        item_count: usize,
    );
    fn rtcCommitGeometry(geometry: RTCGeometry);
    fn rtcAttachGeometry(scene: RTCScene, geometry: RTCGeometry) -> u32;
    fn rtcReleaseGeometry(geometry: RTCGeometry);
    fn rtcCommitScene(scene: RTCScene);
    fn rtcSetSceneBuildQuality(scene: RTCScene, quality: u32);
    fn rtcSetGeometryBuildQuality(geometry: RTCGeometry, quality: u32);
    fn rtcIntersect1(scene: RTCScene, context: *mut KDRTIntersectContext, rayhit: *mut KDRTRayHit);
    fn rtcOccluded1(scene: RTCScene, context: *mut KDRTIntersectContext, ray: *mut KDRTRay);
    fn rtcIntersect4(valid: *const i32, scene: RTCScene, context: *mut KDRTIntersectContext, rayhit: *mut KDRTRayHit4);
    fn rtcIntersect8(valid: *const i32, scene: RTCScene, context: *mut KDRTIntersectContext, rayhit: *mut KDRTRayHit8);
    fn rtcIntersect16(
        valid: *const i32,
        scene: RTCScene,
        context: *mut KDRTIntersectContext,
        rayhit: *mut KDRTRayHit16,
    );
    fn rtcOccluded4(valid: *const i32, scene: RTCScene, context: *mut KDRTIntersectContext, ray: *mut KDRTRay4);
    fn rtcOccluded8(valid: *const i32, scene: RTCScene, context: *mut KDRTIntersectContext, ray: *mut KDRTRay8);
    fn rtcOccluded16(valid: *const i32, scene: RTCScene, context: *mut KDRTIntersectContext, ray: *mut KDRTRay16);
}

/// A committed Embree scene of one triangle mesh (build quality MEDIUM unless asked, set on the
/// scene and on the geometry as Embree's documentation asks; no scene flags), with the device
/// and the shared buffers it reads. Released on drop.
pub struct EmbreeScene {
    device: RTCDevice,
    scene: RTCScene,
    /// Shared with Embree: must outlive `scene` and never move (a `Vec`'s heap block does not).
    _vertices: Vec<f32>,
    /// Shared with Embree, as `_vertices`.
    _indices: Vec<[u32; 3]>,
}

impl EmbreeScene {
    /// Builds `mesh` at the default build quality (MEDIUM); see [`EmbreeScene::build_with_quality`].
    pub fn build(mesh: &TriangleMesh) -> (EmbreeScene, Duration) {
        Self::build_with_quality(mesh, RTC_BUILD_QUALITY_MEDIUM)
    }

    /// Builds `mesh` at build `quality` (an `RTC_BUILD_QUALITY_*` value, given to the scene and
    /// to the geometry: Embree's LOW builder for dynamic scenes, Morton codes, runs only when
    /// both are LOW) and returns the scene with the on-CPU time from `rtcNewScene` to the end of
    /// `rtcCommitScene` (`kdrt_cli::workload::timed_on_cpu`), the span and the clock kdrt's C API
    /// build is timed with too. Panics if Embree reports
    /// an error.
    pub fn build_with_quality(mesh: &TriangleMesh, quality: u32) -> (EmbreeScene, Duration) {
        Self::build_on(mesh, quality, DEFAULT_BUILD_THREADS)
    }

    /// [`EmbreeScene::build_with_quality`] on a device of `threads` build threads
    /// (`threads=N`).
    pub fn build_on(mesh: &TriangleMesh, quality: u32, threads: u32) -> (EmbreeScene, Duration) {
        let config = CString::new(format!("threads={threads}")).expect("no NUL in a number");
        let mut vertices: Vec<f32> = mesh.positions.iter().flatten().copied().collect();
        vertices.extend([0.0; VERTEX_PADDING_FLOATS]);
        let indices = mesh.indices.clone();
        // SAFETY: a NUL-terminated configuration string.
        let device = unsafe { rtcNewDevice(config.as_ptr()) };
        assert!(!device.is_null(), "rtcNewDevice failed");
        // SAFETY: `device` is live. The shared buffers hold `positions.len()` (padded) vertices
        // and `indices.len()` triples of 12 bytes; they live in `self` as long as the scene.
        // The geometry reference is given up after attaching (the scene keeps its own).
        let (scene, wall, on_cpu) = kdrt_cli::workload::timed_on_cpu(|| unsafe {
            let scene = rtcNewScene(device);
            rtcSetSceneBuildQuality(scene, quality);
            let geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
            rtcSetGeometryBuildQuality(geometry, quality);
            let (vertex_ptr, index_ptr) = (vertices.as_ptr().cast(), indices.as_ptr().cast());
            let (vertex, index) = (RTC_BUFFER_TYPE_VERTEX, RTC_BUFFER_TYPE_INDEX);
            rtcSetSharedGeometryBuffer(
                geometry,
                vertex,
                0,
                RTC_FORMAT_FLOAT3,
                vertex_ptr,
                0,
                ITEM_BYTES,
                mesh.positions.len(),
            );
            rtcSetSharedGeometryBuffer(geometry, index, 0, RTC_FORMAT_UINT3, index_ptr, 0, ITEM_BYTES, indices.len());
            rtcCommitGeometry(geometry);
            rtcAttachGeometry(scene, geometry);
            rtcReleaseGeometry(geometry);
            rtcCommitScene(scene);
            scene
        });
        let elapsed = on_cpu.unwrap_or(wall);
        let built = EmbreeScene { device, scene, _vertices: vertices, _indices: indices };
        // SAFETY: `device` is live.
        let error = unsafe { rtcGetDeviceError(built.device) };
        assert_eq!(error, RTC_ERROR_NONE, "Embree reported error {error} building the scene");
        (built, elapsed)
    }

    /// Embree's version as `major.minor.patch`.
    pub fn version(&self) -> String {
        // SAFETY: `self.device` is live.
        let version = unsafe { rtcGetDeviceProperty(self.device, RTC_DEVICE_PROPERTY_VERSION) };
        format!("{}.{}.{}", version / 10000, version / 100 % 100, version % 100)
    }

    /// `rtcIntersect1` on this scene.
    pub fn intersect(&self, context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit) {
        // SAFETY: `self.scene` is live and committed; both pointers come from references to
        // structs laid out as Embree's (`KDRTRayHit` is 16-byte aligned, as Embree requires).
        unsafe { rtcIntersect1(self.scene, context, rayhit) }
    }

    /// `rtcIntersect4` on this scene; `valid` is 16-byte aligned.
    pub fn intersect4(&self, valid: &[i32; 4], context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit4) {
        assert!(valid.as_ptr().addr().is_multiple_of(16), "Embree needs a 16-byte aligned valid mask");
        // SAFETY: `self.scene` is live and committed; the pointers come from references, to an
        // aligned mask and to a packet laid out as Embree's (`KDRTRayHit4` is 16-byte aligned).
        unsafe { rtcIntersect4(valid.as_ptr(), self.scene, context, rayhit) }
    }

    /// `rtcIntersect8` on this scene; `valid` is 32-byte aligned.
    pub fn intersect8(&self, valid: &[i32; 8], context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit8) {
        assert!(valid.as_ptr().addr().is_multiple_of(32), "Embree needs a 32-byte aligned valid mask");
        // SAFETY: `self.scene` is live and committed; the pointers come from references, to an
        // aligned mask and to a packet laid out as Embree's (`KDRTRayHit8` is 32-byte aligned).
        unsafe { rtcIntersect8(valid.as_ptr(), self.scene, context, rayhit) }
    }

    /// `rtcIntersect16` on this scene; `valid` is 64-byte aligned.
    pub fn intersect16(&self, valid: &[i32; 16], context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit16) {
        assert!(valid.as_ptr().addr().is_multiple_of(64), "Embree needs a 64-byte aligned valid mask");
        // SAFETY: as in `intersect8`, with 64-byte alignment.
        unsafe { rtcIntersect16(valid.as_ptr(), self.scene, context, rayhit) }
    }

    /// `rtcOccluded1` on this scene.
    pub fn occluded(&self, context: &mut KDRTIntersectContext, ray: &mut KDRTRay) {
        // SAFETY: as in `intersect`; `KDRTRay` is 16-byte aligned.
        unsafe { rtcOccluded1(self.scene, context, ray) }
    }

    /// `rtcOccluded4` on this scene; `valid` is 16-byte aligned.
    pub fn occluded4(&self, valid: &[i32; 4], context: &mut KDRTIntersectContext, ray: &mut KDRTRay4) {
        assert!(valid.as_ptr().addr().is_multiple_of(16), "Embree needs a 16-byte aligned valid mask");
        // SAFETY: as in `intersect4`; `KDRTRay4` is 16-byte aligned.
        unsafe { rtcOccluded4(valid.as_ptr(), self.scene, context, ray) }
    }

    /// `rtcOccluded8` on this scene; `valid` is 32-byte aligned.
    pub fn occluded8(&self, valid: &[i32; 8], context: &mut KDRTIntersectContext, ray: &mut KDRTRay8) {
        assert!(valid.as_ptr().addr().is_multiple_of(32), "Embree needs a 32-byte aligned valid mask");
        // SAFETY: as in `intersect8`; `KDRTRay8` is 32-byte aligned.
        unsafe { rtcOccluded8(valid.as_ptr(), self.scene, context, ray) }
    }

    /// `rtcOccluded16` on this scene; `valid` is 64-byte aligned.
    pub fn occluded16(&self, valid: &[i32; 16], context: &mut KDRTIntersectContext, ray: &mut KDRTRay16) {
        assert!(valid.as_ptr().addr().is_multiple_of(64), "Embree needs a 64-byte aligned valid mask");
        // SAFETY: as in `intersect16`; `KDRTRay16` is 64-byte aligned.
        unsafe { rtcOccluded16(valid.as_ptr(), self.scene, context, ray) }
    }
}

impl Drop for EmbreeScene {
    fn drop(&mut self) {
        // SAFETY: both handles are live and owned by `self`; the scene goes before its device.
        unsafe {
            rtcReleaseScene(self.scene);
            rtcReleaseDevice(self.device);
        }
    }
}
