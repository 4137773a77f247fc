//! Hostile use of the C API beyond `tests/c/api_bad_args.c`: calls in the wrong order and IDs at
//! the edge of their range get the documented error, and nothing is written or leaked.

mod common;

use common::capi::committed_geometry;
use kdrt::TriangleMesh;
use kdrt::capi::*;
use kdrt_support::constants::kdrt as raw;
use std::ffi::c_void;

const TRIANGLE: RawGeometryType = RawGeometryType(raw::TRIANGLE);
const VERTEX: RawBufferType = RawBufferType(raw::VERTEX);
const FLOAT3: RawFormat = RawFormat(raw::FLOAT3);

/// One triangle under (0.25, 0.25).
fn triangle() -> TriangleMesh {
    TriangleMesh::new(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]])
}

/// A ray down -z through (0.25, 0.25), from z = 1.
fn down_ray() -> KDRTRayHit {
    let ray = KDRTRay {
        org_x: 0.25,
        org_y: 0.25,
        org_z: 1.0,
        dir_z: -1.0,
        tfar: f32::INFINITY,
        mask: u32::MAX,
        ..KDRTRay::default()
    };
    KDRTRayHit { ray, hit: KDRTHit { geomID: KDRT_INVALID_GEOMETRY_ID, ..KDRTHit::default() } }
}

#[test]
fn the_largest_geometry_id_costs_one_entry_and_is_reported() {
    let mesh = triangle();
    // SAFETY: every handle is live while used and released once; `mesh` outlives the geometry.
    unsafe {
        let device = kdrtNewDevice(std::ptr::null());
        let scene = kdrtNewScene(device);
        let g = committed_geometry(device, &mesh, None);
        let id = KDRT_INVALID_GEOMETRY_ID - 1;
        kdrtAttachGeometryByID(scene, g, id);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE);
        assert_eq!(kdrtGetGeometry(scene, id), g);
        assert_eq!(kdrtAttachGeometry(scene, g), 0, "the lowest free ID is still 0");
        kdrtCommitScene(scene);
        let mut rayhit = down_ray();
        kdrtIntersect1(scene, std::ptr::null_mut(), &mut rayhit);
        assert_eq!(rayhit.ray.tfar, 1.0);
        assert!(rayhit.hit.geomID == 0 || rayhit.hit.geomID == id);
        kdrtDetachGeometry(scene, 0);
        kdrtCommitScene(scene);
        let mut rayhit = down_ray();
        kdrtIntersect1(scene, std::ptr::null_mut(), &mut rayhit);
        assert_eq!(rayhit.hit.geomID, id);
        kdrtReleaseGeometry(g);
        kdrtReleaseScene(scene);
        kdrtReleaseDevice(device);
        assert_eq!(kdrtGetDeviceError(std::ptr::null_mut()), KDRTError::KDRT_ERROR_NONE);
    }
}

#[test]
fn calls_in_the_wrong_order_are_refused() {
    let mesh = triangle();
    // SAFETY: every handle is live while used and released once; `mesh` outlives the geometry
    // (its index buffer is still read when the geometry is committed again).
    unsafe {
        let device = kdrtNewDevice(std::ptr::null());
        let scene = kdrtNewScene(device);

        // A geometry committed without buffers is an empty mesh, as in Embree; a geometry never
        // committed is left out of a scene's commit, which says so.
        let never = kdrtNewGeometry(device, TRIANGLE);
        let never_id = kdrtAttachGeometry(scene, never);
        kdrtCommitScene(scene);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_INVALID_OPERATION, "an uncommitted geometry");
        kdrtDetachGeometry(scene, never_id);
        kdrtReleaseGeometry(never);
        let empty = kdrtNewGeometry(device, TRIANGLE);
        kdrtCommitGeometry(empty);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE, "a geometry without buffers commits");
        let empty_id = kdrtAttachGeometry(scene, empty);
        assert_eq!(empty_id, never_id, "the freed ID is given again");
        kdrtCommitScene(scene);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE, "and so does a scene holding it");
        let mut rayhit = down_ray();
        let before = rayhit;
        kdrtIntersect1(scene, std::ptr::null_mut(), &mut rayhit);
        assert_eq!(rayhit, before, "nothing to hit, nothing written");

        // Detaching twice: the second is an invalid operation.
        kdrtDetachGeometry(scene, empty_id);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE);
        kdrtDetachGeometry(scene, empty_id);
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_INVALID_OPERATION);

        // Buffers set after the geometry was committed take effect only at the next commit.
        let g = committed_geometry(device, &mesh, None);
        let id = kdrtAttachGeometry(scene, g);
        kdrtCommitScene(scene);
        let moved: [[f32; 3]; 3] = [[10.0, 10.0, 0.0], [11.0, 10.0, 0.0], [10.0, 11.0, 0.0]];
        kdrtSetSharedGeometryBuffer(g, VERTEX, 0, FLOAT3, moved.as_ptr().cast::<c_void>(), 0, 12, 3);
        kdrtCommitScene(scene);
        let mut rayhit = down_ray();
        kdrtIntersect1(scene, std::ptr::null_mut(), &mut rayhit);
        assert_eq!(rayhit.hit.geomID, id, "the old vertices until the geometry is committed again");
        kdrtCommitGeometry(g);
        kdrtCommitScene(scene);
        let mut rayhit = down_ray();
        kdrtIntersect1(scene, std::ptr::null_mut(), &mut rayhit);
        assert_eq!(rayhit.hit.geomID, KDRT_INVALID_GEOMETRY_ID, "the moved triangle is elsewhere");
        assert_eq!(kdrtGetDeviceError(device), KDRTError::KDRT_ERROR_NONE);

        kdrtReleaseGeometry(empty);
        kdrtReleaseGeometry(g);
        kdrtReleaseScene(scene);
        kdrtReleaseDevice(device);
    }
}
