//! Scenes built through the C API, for the Rust tests that query it as a C program would.

use kdrt::TriangleMesh;
use kdrt::capi::*;
use std::ffi::c_void;

const TRIANGLE: RawEnum = RawEnum(KDRTGeometryType::KDRT_GEOMETRY_TYPE_TRIANGLE as u32);
const INDEX: RawEnum = RawEnum(KDRTBufferType::KDRT_BUFFER_TYPE_INDEX as u32);
const VERTEX: RawEnum = RawEnum(KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX as u32);
const UINT3: RawEnum = RawEnum(KDRTFormat::KDRT_FORMAT_UINT3 as u32);
const FLOAT3: RawEnum = RawEnum(KDRTFormat::KDRT_FORMAT_FLOAT3 as u32);
/// Bytes of one index triple or vertex.
const ITEM_BYTES: usize = 12;

/// A committed scene on `device` holding `mesh` as geometry 0, through shared buffers (the
/// commit copies them). Panics when any call sets an error.
pub fn committed_scene(device: KDRTDevice, mesh: &TriangleMesh) -> KDRTScene {
    // SAFETY: `device` is live; every handle is used while alive; the buffers outlive the
    // commits that copy them.
    unsafe {
        let scene = kdrtNewScene(device);
        let geometry = kdrtNewGeometry(device, TRIANGLE);
        let (indices, positions) = (mesh.indices.as_ptr().cast::<c_void>(), mesh.positions.as_ptr().cast::<c_void>());
        kdrtSetSharedGeometryBuffer(geometry, INDEX, 0, UINT3, indices, 0, ITEM_BYTES, mesh.indices.len());
        kdrtSetSharedGeometryBuffer(geometry, VERTEX, 0, FLOAT3, positions, 0, ITEM_BYTES, mesh.positions.len());
        kdrtCommitGeometry(geometry);
        kdrtAttachGeometry(scene, geometry);
        kdrtReleaseGeometry(geometry);
        kdrtCommitScene(scene);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE, "building a C scene");
        scene
    }
}
