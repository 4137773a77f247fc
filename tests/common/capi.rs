//! Scenes built through the C API, for the Rust tests that query it as a C program would and for
//! the benchmarks that build through it as a C program does (`benches/kdrt_c/` includes this
//! file alone with `#[path]`, so it uses no other support module).

use kdrt::TriangleMesh;
use kdrt::capi::*;
use std::ffi::c_void;

const TRIANGLE: RawGeometryType = RawGeometryType(KDRTGeometryType::KDRT_GEOMETRY_TYPE_TRIANGLE as u32);
const INDEX: RawBufferType = RawBufferType(KDRTBufferType::KDRT_BUFFER_TYPE_INDEX as u32);
const VERTEX: RawBufferType = RawBufferType(KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX as u32);
const UINT3: RawFormat = RawFormat(KDRTFormat::KDRT_FORMAT_UINT3 as u32);
const FLOAT3: RawFormat = RawFormat(KDRTFormat::KDRT_FORMAT_FLOAT3 as u32);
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
pub fn committed_scene(device: KDRTDevice, mesh: &TriangleMesh) -> KDRTScene {
    // SAFETY: `device` is live, per this function's use in the tests.
    unsafe {
        let scene = build_scene(device, mesh, None);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE, "building a C scene");
        scene
    }
}
