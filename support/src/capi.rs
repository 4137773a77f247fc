//! Scenes built through the C API, for the Rust tests that query it as a C program would and for
//! the benchmarks that build through it as a C program does (and as [`crate::embree`]'s Embree
//! scene is built: the same calls in the same order, timed over the same span).

use crate::constants::kdrt as raw;
use kdrt::capi::*;
use kdrt::{Isa, TriangleMesh};
use std::ffi::{CString, c_void};
use std::time::Duration;

const TRIANGLE: RawGeometryType = RawGeometryType(raw::TRIANGLE);
const INDEX: RawBufferType = RawBufferType(raw::INDEX);
const VERTEX: RawBufferType = RawBufferType(raw::VERTEX);
const UINT3: RawFormat = RawFormat(raw::UINT3);
const FLOAT3: RawFormat = RawFormat(raw::FLOAT3);
/// Bytes of one index triple or vertex.
const ITEM_BYTES: usize = 12;

/// A committed triangle geometry on `device` over `mesh` through shared buffers, at build
/// `quality` (a `KDRT_BUILD_QUALITY_*` value) when given; the caller owns its one reference.
/// Errors go to the device only.
///
/// # Safety
/// `device` is live, and `mesh` outlives every later commit of the geometry (a commit reads the
/// shared buffers).
pub unsafe fn committed_geometry(
    device: KDRTDevice,
    mesh: &TriangleMesh,
    quality: Option<RawBuildQuality>,
) -> KDRTGeometry {
    // SAFETY: `device` is live and the buffers outlive the commit that copies them, per the
    // contract; `geometry` is used while alive.
    unsafe {
        let geometry = kdrtNewGeometry(device, TRIANGLE);
        if let Some(quality) = quality {
            kdrtSetGeometryBuildQuality(geometry, quality);
        }
        let (positions, indices) = (mesh.positions.as_ptr().cast::<c_void>(), mesh.indices.as_ptr().cast::<c_void>());
        kdrtSetSharedGeometryBuffer(geometry, VERTEX, 0, FLOAT3, positions, 0, ITEM_BYTES, mesh.positions.len());
        kdrtSetSharedGeometryBuffer(geometry, INDEX, 0, UINT3, indices, 0, ITEM_BYTES, mesh.indices.len());
        kdrtCommitGeometry(geometry);
        geometry
    }
}

/// The calls a C program makes for a scene of one mesh: a scene on `device`, `mesh` as geometry
/// 0 (see [`committed_geometry`]), scene and geometry at build `quality` when given, the
/// geometry's reference given up once attached, the scene committed. Errors go to the device
/// only; the caller owns the scene's one reference.
///
/// # Safety
/// `device` is live.
pub unsafe fn build_scene(device: KDRTDevice, mesh: &TriangleMesh, quality: Option<RawBuildQuality>) -> KDRTScene {
    // SAFETY: `device` is live; the geometry's last commit is the one below, while `mesh` is
    // borrowed; every handle is used while alive.
    unsafe {
        let scene = kdrtNewScene(device);
        if let Some(quality) = quality {
            kdrtSetSceneBuildQuality(scene, quality);
        }
        let geometry = committed_geometry(device, mesh, quality);
        kdrtAttachGeometry(scene, geometry);
        kdrtReleaseGeometry(geometry);
        kdrtCommitScene(scene);
        scene
    }
}

/// A committed scene on `device` holding `mesh` as geometry 0, at the default build quality
/// (see [`build_scene`]). Panics when any call sets an error.
///
/// # Safety
/// `device` is live.
pub unsafe fn committed_scene(device: KDRTDevice, mesh: &TriangleMesh) -> KDRTScene {
    // SAFETY: `device` is live, per the contract.
    unsafe {
        let scene = build_scene(device, mesh, None);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE, "building a C scene");
        scene
    }
}

/// A committed kdrt scene built through the C API, with its device; released on drop.
pub struct KdrtScene {
    device: KDRTDevice,
    pub scene: KDRTScene,
}

impl KdrtScene {
    /// Builds `mesh` at build `quality` (a `KDRT_BUILD_QUALITY_*` value, whose numbers are
    /// Embree's; set on the scene and on the geometry, as for Embree) on a device whose leaf
    /// test is `isa`, building on the calling thread (`threads=1`), and returns the scene with
    /// the on-CPU time from `kdrtNewScene` to the end of `kdrtCommitScene`
    /// ([`crate::clock::timed_on_cpu`]): the span and the clock Embree's build is timed with.
    /// Panics if kdrt reports an error.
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
        let (scene, wall, on_cpu) =
            crate::clock::timed_on_cpu(|| unsafe { build_scene(device, mesh, Some(RawBuildQuality(quality))) });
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
