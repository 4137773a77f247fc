/*
 * api_buffers.c: geometry buffers: shared and new buffers, offsets and
 * strides, kdrtGetGeometryBufferData, and when changed data takes effect.
 *
 * Every check here is Embree 3's own behaviour: compiled with
 * -DKDRT_TEST_AGAINST_EMBREE it runs against Embree through the shim.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include <stdint.h>

#include "check.h"

static KDRTDevice device;

/* The geometry ID a ray down +z through (x, 0.25) hits. */
static unsigned hit_at(KDRTScene scene, float x)
{
    return hit_id(scene, x, 0.25f, -1, 0, 0, 1);
}

/* A scene holding `geometry` alone, committed; the scene holds the geometry. */
static KDRTScene scene_of(KDRTGeometry geometry)
{
    KDRTScene scene = kdrtNewScene(device);
    kdrtAttachGeometry(scene, geometry);
    kdrtCommitScene(scene);
    return scene;
}

static void new_buffers(void)
{
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    float *v = (float *)kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3,
                                                 3 * sizeof(float), 3);
    unsigned *i = (unsigned *)kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3,
                                                       3 * sizeof(unsigned), 1);
    CHECK(v != NULL && i != NULL, "kdrtSetNewGeometryBuffer returns memory for vertices and indices");
    CHECK(((uintptr_t)v % 4) == 0 && ((uintptr_t)i % 4) == 0, "the new buffers are aligned for floats");
    CHECK(kdrtGetGeometryBufferData(geometry, KDRT_BUFFER_TYPE_VERTEX, 0) == v,
          "kdrtGetGeometryBufferData returns the new vertex buffer");
    CHECK(kdrtGetGeometryBufferData(geometry, KDRT_BUFFER_TYPE_INDEX, 0) == i, "and the new index buffer");
    expect_no_error(device, "new buffers");
    if (v == NULL || i == NULL) {
        kdrtReleaseGeometry(geometry);
        return;
    }

    const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    memcpy(v, corners, sizeof corners);
    i[0] = 0;
    i[1] = 1;
    i[2] = 2;
    kdrtCommitGeometry(geometry);
    KDRTScene scene = scene_of(geometry);
    CHECK_EQ_U(hit_at(scene, 0.25f), 0, "data written into new buffers before commit is traced");

    /* Rewritten, a new buffer also takes effect after update + commits. */
    for (int k = 0; k < 9; k += 3)
        v[k] += 10;
    kdrtUpdateGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0);
    kdrtCommitGeometry(geometry);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 10.25f), 0, "a rewritten new buffer takes effect after update + commits");
    CHECK_EQ_U(hit_at(scene, 0.25f), KDRT_INVALID_GEOMETRY_ID, "and the old place is empty");
    expect_no_error(device, "rewritten new buffer");
    kdrtReleaseGeometry(geometry);
    kdrtReleaseScene(scene);
}

/* Vertices interleaved with other data: {u, v, x, y, z} per vertex. */
struct interleaved_vertex {
    float u, v;
    float x, y, z;
};

static void shared_buffers_with_offset_and_stride(void)
{
    static const struct interleaved_vertex vertices[3] = {
        {9, 9, 0, 0, 0},
        {9, 9, 1, 0, 0},
        {9, 9, 0, 1, 0},
    };
    /* Index triples padded to four, after one unused leading triple. */
    static const unsigned indices[8] = {7, 7, 7, 7, 0, 1, 2, 0xFFFFu};
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, vertices,
                                2 * sizeof(float), sizeof(struct interleaved_vertex), 3);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, indices,
                                4 * sizeof(unsigned), 4 * sizeof(unsigned), 1);
    expect_no_error(device, "shared buffers with offset and stride");
    CHECK(kdrtGetGeometryBufferData(geometry, KDRT_BUFFER_TYPE_VERTEX, 0) == (const char *)vertices + 8,
          "kdrtGetGeometryBufferData returns the shared pointer plus byteOffset (vertex)");
    CHECK(kdrtGetGeometryBufferData(geometry, KDRT_BUFFER_TYPE_INDEX, 0) == (const char *)indices + 16,
          "and for the index buffer");
    kdrtCommitGeometry(geometry);
    KDRTScene scene = scene_of(geometry);
    kdrtReleaseGeometry(geometry);
    CHECK_EQ_U(hit_at(scene, 0.25f), 0, "byteOffset and byteStride are honoured: the triangle is hit");
    struct KDRTRayHit rh = ray_toward(0.25f, 0.5f, -1, 0, 0, 1);
    CHECK_EQ_U(trace(scene, &rh), 0, "inside the triangle: hit");
    rh = ray_toward(0.75f, 0.75f, -1, 0, 0, 1);
    CHECK_EQ_U(trace(scene, &rh), KDRT_INVALID_GEOMETRY_ID, "beyond its hypotenuse: miss");
    kdrtReleaseScene(scene);
}

static void unset_buffer_reads_null(void)
{
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    CHECK(kdrtGetGeometryBufferData(geometry, KDRT_BUFFER_TYPE_VERTEX, 0) == NULL,
          "a vertex buffer never set reads NULL");
    expect_no_error(device, "reading an unset buffer");
    kdrtReleaseGeometry(geometry);
}

/* Changed shared data is not seen until update + geometry commit + scene
 * commit; each step alone leaves the last committed scene in place. */
static void shared_update_takes_effect_after_commits(void)
{
    /* Two triangles' worth of vertices; the index buffer picks one. */
    static float vertices[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 20, 0, 0, 21, 0, 0, 20, 1, 0};
    static unsigned indices[3] = {0, 1, 2};
    KDRTGeometry geometry = new_triangles(device, vertices, 6, indices, 1);
    KDRTScene scene = scene_of(geometry);
    CHECK_EQ_U(hit_at(scene, 0.25f), 0, "before any change the triangle is at x = 0");

    for (int k = 0; k < 9; k += 3)
        vertices[k] += 10;
    CHECK_EQ_U(hit_at(scene, 0.25f), 0, "moved in memory only: still hit at the old place");
    CHECK_EQ_U(hit_at(scene, 10.25f), KDRT_INVALID_GEOMETRY_ID, "and not yet at the new place");
    kdrtUpdateGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0);
    kdrtCommitGeometry(geometry);
    CHECK_EQ_U(hit_at(scene, 0.25f), 0, "after update + geometry commit: still the old place");
    CHECK_EQ_U(hit_at(scene, 10.25f), KDRT_INVALID_GEOMETRY_ID, "and not yet the new one");
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 10.25f), 0, "after the scene commit: hit at the new place");
    CHECK_EQ_U(hit_at(scene, 0.25f), KDRT_INVALID_GEOMETRY_ID, "and the old place is empty");

    /* The same for the index buffer. */
    indices[0] = 3;
    indices[1] = 4;
    indices[2] = 5;
    CHECK_EQ_U(hit_at(scene, 20.25f), KDRT_INVALID_GEOMETRY_ID, "new indices in memory only: not yet seen");
    kdrtUpdateGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0);
    kdrtCommitGeometry(geometry);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 20.25f), 0, "updated indices take effect after update + commits");
    CHECK_EQ_U(hit_at(scene, 10.25f), KDRT_INVALID_GEOMETRY_ID, "the triangle they left is gone");
    expect_no_error(device, "updates");

    /* Binding another shared array replaces the buffer at the next commits. */
    static const float elsewhere[9] = {30, 0, 0, 31, 0, 0, 30, 1, 0};
    static const unsigned first[3] = {0, 1, 2};
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, elsewhere, 0,
                                3 * sizeof(float), 3);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, first, 0,
                                3 * sizeof(unsigned), 1);
    kdrtCommitGeometry(geometry);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 30.25f), 0, "rebinding shared buffers takes effect at the next commits");
    expect_no_error(device, "rebinding");

    kdrtReleaseGeometry(geometry);
    kdrtReleaseScene(scene);
}

int main(void)
{
    device = new_test_device();
    new_buffers();
    shared_buffers_with_offset_and_stride();
    unset_buffer_reads_null();
    shared_update_takes_effect_after_commits();
    kdrtReleaseDevice(device);
    return check_summary();
}
