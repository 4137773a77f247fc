//! A committed Embree scene of one triangle mesh, with its device and the buffers it shares
//! with Embree, built and queried through [`Rtc::embree`].

use super::Rtc;
use crate::constants::rtc::*;
use kdrt::TriangleMesh;
use kdrt::capi::{
    KDRTDevice, KDRTIntersectContext, KDRTRay, KDRTRay4, KDRTRay8, KDRTRay16, KDRTRayHit, KDRTRayHit4, KDRTRayHit8,
    KDRTRayHit16, KDRTScene, RawBufferType, RawBuildQuality, RawDeviceProperty, RawFormat, RawGeometryType,
};
use std::ffi::CString;
use std::time::Duration;

/// Build threads of the device unless asked otherwise: one, as kdrt's device of the
/// single-threaded comparisons (`threads=1`). Tracing is single-threaded either way (the
/// calling thread).
const DEFAULT_BUILD_THREADS: u32 = 1;
/// Bytes of one shared vertex or index triple.
const ITEM_BYTES: usize = 12;
/// Floats of padding after the last vertex: Embree may read a vertex with a 16-byte load.
const VERTEX_PADDING_FLOATS: usize = 1;

/// A committed Embree scene of one triangle mesh (build quality MEDIUM unless asked, set on the
/// scene and on the geometry as Embree's documentation asks; no scene flags), with the device
/// and the shared buffers it reads. Released on drop.
pub struct EmbreeScene {
    /// Embree's functions, copied from the table opened once: each query is one call through a
    /// pointer held here.
    rtc: Rtc,
    device: KDRTDevice,
    scene: KDRTScene,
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
    /// `rtcCommitScene` ([`crate::clock::timed_on_cpu`]), the span and the clock kdrt's C API
    /// build is timed with too. Panics if Embree cannot be opened or reports an error.
    pub fn build_with_quality(mesh: &TriangleMesh, quality: u32) -> (EmbreeScene, Duration) {
        Self::build_on(mesh, quality, DEFAULT_BUILD_THREADS)
    }

    /// [`EmbreeScene::build_with_quality`] on a device of `threads` build threads
    /// (`threads=N`).
    pub fn build_on(mesh: &TriangleMesh, quality: u32, threads: u32) -> (EmbreeScene, Duration) {
        let rtc = Rtc::embree().unwrap_or_else(|e| panic!("{e}"));
        let config = CString::new(format!("threads={threads}")).expect("no NUL in a number");
        let mut vertices: Vec<f32> = mesh.positions.iter().flatten().copied().collect();
        vertices.extend([0.0; VERTEX_PADDING_FLOATS]);
        let indices = mesh.indices.clone();
        // SAFETY: a NUL-terminated configuration string.
        let device = unsafe { (rtc.new_device)(config.as_ptr()) };
        assert!(!device.is_null(), "rtcNewDevice failed");
        let quality = RawBuildQuality(quality);
        // SAFETY: `device` is live. The shared buffers hold `positions.len()` (padded) vertices
        // and `indices.len()` triples of 12 bytes; they live in `self` as long as the scene.
        // The geometry reference is given up after attaching (the scene keeps its own).
        let (scene, wall, on_cpu) = crate::clock::timed_on_cpu(|| unsafe {
            let scene = (rtc.new_scene)(device);
            (rtc.set_scene_build_quality)(scene, quality);
            let geometry = (rtc.new_geometry)(device, RawGeometryType(RTC_GEOMETRY_TYPE_TRIANGLE));
            (rtc.set_geometry_build_quality)(geometry, quality);
            let (vertex_ptr, index_ptr) = (vertices.as_ptr().cast(), indices.as_ptr().cast());
            let (vertex, index) = (RawBufferType(RTC_BUFFER_TYPE_VERTEX), RawBufferType(RTC_BUFFER_TYPE_INDEX));
            let (float3, uint3) = (RawFormat(RTC_FORMAT_FLOAT3), RawFormat(RTC_FORMAT_UINT3));
            let set_buffer = rtc.set_shared_geometry_buffer;
            set_buffer(geometry, vertex, 0, float3, vertex_ptr, 0, ITEM_BYTES, mesh.positions.len());
            set_buffer(geometry, index, 0, uint3, index_ptr, 0, ITEM_BYTES, indices.len());
            (rtc.commit_geometry)(geometry);
            (rtc.attach_geometry)(scene, geometry);
            (rtc.release_geometry)(geometry);
            (rtc.commit_scene)(scene);
            scene
        });
        let elapsed = on_cpu.unwrap_or(wall);
        let built = EmbreeScene { rtc, device, scene, _vertices: vertices, _indices: indices };
        // SAFETY: `device` is live.
        let error = unsafe { (rtc.get_device_error)(built.device) };
        assert_eq!(error, RTC_ERROR_NONE, "Embree reported error {error} building the scene");
        (built, elapsed)
    }

    /// Embree's version as `major.minor.patch`.
    pub fn version(&self) -> String {
        // SAFETY: `self.device` is live.
        let version =
            unsafe { (self.rtc.get_device_property)(self.device, RawDeviceProperty(RTC_DEVICE_PROPERTY_VERSION)) };
        format!("{}.{}.{}", version / 10000, version / 100 % 100, version % 100)
    }

    /// `rtcIntersect1` on this scene.
    pub fn intersect(&self, context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit) {
        // SAFETY: `self.scene` is live and committed; both pointers come from references to
        // structs laid out as Embree's (`KDRTRayHit` is 16-byte aligned, as Embree requires).
        unsafe { (self.rtc.intersect1)(self.scene, context, rayhit) }
    }

    /// `rtcIntersect4` on this scene; `valid` is 16-byte aligned.
    pub fn intersect4(&self, valid: &[i32; 4], context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit4) {
        assert!(valid.as_ptr().addr().is_multiple_of(16), "Embree needs a 16-byte aligned valid mask");
        // SAFETY: `self.scene` is live and committed; the pointers come from references, to an
        // aligned mask and to a packet laid out as Embree's (`KDRTRayHit4` is 16-byte aligned).
        unsafe { (self.rtc.intersect4)(valid.as_ptr(), self.scene, context, rayhit) }
    }

    /// `rtcIntersect8` on this scene; `valid` is 32-byte aligned.
    pub fn intersect8(&self, valid: &[i32; 8], context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit8) {
        assert!(valid.as_ptr().addr().is_multiple_of(32), "Embree needs a 32-byte aligned valid mask");
        // SAFETY: `self.scene` is live and committed; the pointers come from references, to an
        // aligned mask and to a packet laid out as Embree's (`KDRTRayHit8` is 32-byte aligned).
        unsafe { (self.rtc.intersect8)(valid.as_ptr(), self.scene, context, rayhit) }
    }

    /// `rtcIntersect16` on this scene; `valid` is 64-byte aligned.
    pub fn intersect16(&self, valid: &[i32; 16], context: &mut KDRTIntersectContext, rayhit: &mut KDRTRayHit16) {
        assert!(valid.as_ptr().addr().is_multiple_of(64), "Embree needs a 64-byte aligned valid mask");
        // SAFETY: as in `intersect8`, with 64-byte alignment.
        unsafe { (self.rtc.intersect16)(valid.as_ptr(), self.scene, context, rayhit) }
    }

    /// `rtcOccluded1` on this scene.
    pub fn occluded(&self, context: &mut KDRTIntersectContext, ray: &mut KDRTRay) {
        // SAFETY: as in `intersect`; `KDRTRay` is 16-byte aligned.
        unsafe { (self.rtc.occluded1)(self.scene, context, ray) }
    }

    /// `rtcOccluded4` on this scene; `valid` is 16-byte aligned.
    pub fn occluded4(&self, valid: &[i32; 4], context: &mut KDRTIntersectContext, ray: &mut KDRTRay4) {
        assert!(valid.as_ptr().addr().is_multiple_of(16), "Embree needs a 16-byte aligned valid mask");
        // SAFETY: as in `intersect4`; `KDRTRay4` is 16-byte aligned.
        unsafe { (self.rtc.occluded4)(valid.as_ptr(), self.scene, context, ray) }
    }

    /// `rtcOccluded8` on this scene; `valid` is 32-byte aligned.
    pub fn occluded8(&self, valid: &[i32; 8], context: &mut KDRTIntersectContext, ray: &mut KDRTRay8) {
        assert!(valid.as_ptr().addr().is_multiple_of(32), "Embree needs a 32-byte aligned valid mask");
        // SAFETY: as in `intersect8`; `KDRTRay8` is 32-byte aligned.
        unsafe { (self.rtc.occluded8)(valid.as_ptr(), self.scene, context, ray) }
    }

    /// `rtcOccluded16` on this scene; `valid` is 64-byte aligned.
    pub fn occluded16(&self, valid: &[i32; 16], context: &mut KDRTIntersectContext, ray: &mut KDRTRay16) {
        assert!(valid.as_ptr().addr().is_multiple_of(64), "Embree needs a 64-byte aligned valid mask");
        // SAFETY: as in `intersect16`; `KDRTRay16` is 64-byte aligned.
        unsafe { (self.rtc.occluded16)(valid.as_ptr(), self.scene, context, ray) }
    }
}

impl Drop for EmbreeScene {
    fn drop(&mut self) {
        // SAFETY: both handles are live and owned by `self`; the scene goes before its device.
        unsafe {
            (self.rtc.release_scene)(self.scene);
            (self.rtc.release_device)(self.device);
        }
    }
}
