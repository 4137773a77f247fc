//! A kdrt scene built through the C API exactly as a C program (and [`super::embree`]'s Embree
//! scene) is built: the same calls in the same order, timed over the same span.

use kdrt::capi::{
    KDRTBufferType, KDRTDevice, KDRTError, KDRTFormat, KDRTGeometryType, KDRTScene, RawEnum, kdrtAttachGeometry,
    kdrtCommitGeometry, kdrtCommitScene, kdrtGetDeviceError, kdrtNewDevice, kdrtNewGeometry, kdrtNewScene,
    kdrtReleaseDevice, kdrtReleaseGeometry, kdrtReleaseScene, kdrtSetGeometryBuildQuality, kdrtSetSceneBuildQuality,
    kdrtSetSharedGeometryBuffer,
};
use kdrt::{Isa, TriangleMesh};
use std::ffi::CString;
use std::time::Duration;

/// Bytes of one vertex or index triple in the shared buffers.
const ITEM_BYTES: usize = 12;

/// A committed kdrt scene built through the C API, with its device; released on drop.
pub struct KdrtScene {
    device: KDRTDevice,
    pub scene: KDRTScene,
}

impl KdrtScene {
    /// Builds `mesh` at build `quality` (a `KDRT_BUILD_QUALITY_*` value, whose numbers are
    /// Embree's; set on the scene and on the geometry, as for Embree) on a device whose leaf
    /// test is `isa`, and returns the scene with the on-CPU time from `kdrtNewScene` to the end of
    /// `kdrtCommitScene` (`kdrt_cli::workload::timed_on_cpu`): the span and the clock Embree's
    /// build is timed with. Panics if kdrt reports an
    /// error.
    pub fn build(mesh: &TriangleMesh, quality: u32, isa: Isa) -> (KdrtScene, Duration) {
        let config = CString::new(format!("isa={isa}")).expect("no NUL in an ISA name");
        // SAFETY: a NUL-terminated configuration string.
        let device = unsafe { kdrtNewDevice(config.as_ptr()) };
        assert!(!device.is_null(), "kdrtNewDevice failed");
        // SAFETY: `device` is live; the shared buffers hold `positions.len()` and
        // `indices.len()` items of 12 bytes and outlive `kdrtCommitGeometry`, which copies
        // them. The geometry reference is given up after attaching (the scene keeps its own).
        let (scene, wall, on_cpu) = kdrt_cli::workload::timed_on_cpu(|| unsafe {
            let scene = kdrtNewScene(device);
            kdrtSetSceneBuildQuality(scene, RawEnum(quality));
            let geometry = kdrtNewGeometry(device, RawEnum(KDRTGeometryType::KDRT_GEOMETRY_TYPE_TRIANGLE as u32));
            kdrtSetGeometryBuildQuality(geometry, RawEnum(quality));
            let (vertex, index) = (KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX, KDRTBufferType::KDRT_BUFFER_TYPE_INDEX);
            let (float3, uint3) = (KDRTFormat::KDRT_FORMAT_FLOAT3.into(), KDRTFormat::KDRT_FORMAT_UINT3.into());
            let (positions, indices) = (&mesh.positions, &mesh.indices);
            let vertex_ptr = positions.as_ptr().cast();
            kdrtSetSharedGeometryBuffer(
                geometry,
                RawEnum(vertex as u32),
                0,
                float3,
                vertex_ptr,
                0,
                ITEM_BYTES,
                positions.len(),
            );
            let index_ptr = indices.as_ptr().cast();
            kdrtSetSharedGeometryBuffer(
                geometry,
                RawEnum(index as u32),
                0,
                uint3,
                index_ptr,
                0,
                ITEM_BYTES,
                indices.len(),
            );
            kdrtCommitGeometry(geometry);
            kdrtAttachGeometry(scene, geometry);
            kdrtReleaseGeometry(geometry);
            kdrtCommitScene(scene);
            scene
        });
        let elapsed = on_cpu.unwrap_or(wall);
        let built = KdrtScene { device, scene };
        // SAFETY: `device` is live.
        let error = unsafe { kdrtGetDeviceError(built.device) };
        assert_eq!(error, KDRTError::KDRT_ERROR_NONE, "kdrt reported an error building the scene");
        (built, elapsed)
    }
}

impl Drop for KdrtScene {
    fn drop(&mut self) {
        // SAFETY: both handles are live and owned by `self`.
        unsafe {
            kdrtReleaseScene(self.scene);
            kdrtReleaseDevice(self.device);
        }
    }
}
