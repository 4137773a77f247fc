//! A kdrt scene built through the C API exactly as a C program (and [`super::embree`]'s Embree
//! scene) is built: the same calls in the same order, timed over the same span.

#[path = "../../tests/common/capi.rs"]
#[allow(dead_code)] // the tests' `committed_scene`
mod capi;

use kdrt::capi::{
    KDRTDevice, KDRTError, KDRTScene, RawBuildQuality, kdrtGetDeviceError, kdrtNewDevice, kdrtReleaseDevice,
    kdrtReleaseScene,
};
use kdrt::{Isa, TriangleMesh};
use std::ffi::CString;
use std::time::Duration;

/// A committed kdrt scene built through the C API, with its device; released on drop.
pub struct KdrtScene {
    device: KDRTDevice,
    pub scene: KDRTScene,
}

impl KdrtScene {
    /// Builds `mesh` at build `quality` (a `KDRT_BUILD_QUALITY_*` value, whose numbers are
    /// Embree's; set on the scene and on the geometry, as for Embree) on a device whose leaf
    /// test is `isa`, building on the calling thread (`threads=1`), and returns the scene with the on-CPU time from `kdrtNewScene` to the end of
    /// `kdrtCommitScene` (`kdrt_cli::workload::timed_on_cpu`): the span and the clock Embree's
    /// build is timed with. Panics if kdrt reports an
    /// error.
    pub fn build(mesh: &TriangleMesh, quality: u32, isa: Isa) -> (KdrtScene, Duration) {
        Self::build_on(mesh, quality, isa, 1)
    }

    /// [`KdrtScene::build`] on a device of `threads` build threads (`threads=N`).
    pub fn build_on(mesh: &TriangleMesh, quality: u32, isa: Isa, threads: u32) -> (KdrtScene, Duration) {
        let config = CString::new(format!("isa={isa},threads={threads}")).expect("no NUL in an ISA name");
        // SAFETY: a NUL-terminated configuration string.
        let device = unsafe { kdrtNewDevice(config.as_ptr()) };
        assert!(!device.is_null(), "kdrtNewDevice failed");
        // SAFETY: `device` is live.
        let (scene, wall, on_cpu) = kdrt_cli::workload::timed_on_cpu(|| unsafe {
            capi::build_scene(device, mesh, Some(RawBuildQuality(quality)))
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
