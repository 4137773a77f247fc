/*
 * api_dynamic.c: a scene with KDRT_SCENE_FLAG_DYNAMIC, as Embree's dynamic_scene tutorial
 * uses one: geometries whose shared vertex buffers move between commits (announced with
 * kdrtUpdateGeometryBuffer, or not), others that stay, one disabled and enabled again. After
 * every commit the rays hit what is where it now is. Built with -DKDRT_TEST_AGAINST_EMBREE it
 * runs against Embree through the shim; kdrt also reports which meshes each commit rebuilt
 * (kdrtGetSceneStats), which Embree has no call for.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include "check.h"

/* Quads (two triangles) facing +z, one per geometry, side by side along x. */
#define QUADS 4
static float vertices[QUADS][4 * 3];
static const unsigned indices[2 * 3] = {0, 1, 2, 0, 2, 3};

static KDRTDevice device;
static struct error_log log_;

/* Quad `q`: the unit square at x = 2q .. 2q + 1, y = 0 .. 1, in the plane z = `z`. */
static void place(int q, float z)
{
    float x = 2.0f * (float)q;
    const float corners[4][2] = {{x, 0.0f}, {x + 1.0f, 0.0f}, {x + 1.0f, 1.0f}, {x, 1.0f}};
    for (int c = 0; c < 4; ++c) {
        vertices[q][3 * c + 0] = corners[c][0];
        vertices[q][3 * c + 1] = corners[c][1];
        vertices[q][3 * c + 2] = z;
    }
}

/* The distance at which a ray down -z from z = 10 at the centre of quad `q` hits, or -1. */
static float depth_at(KDRTScene scene, int q, unsigned *geom_id)
{
    struct KDRTRayHit rh = ray_toward(2.0f * (float)q + 0.5f, 0.5f, 10.0f, 0.0f, 0.0f, -1.0f);
    *geom_id = trace(scene, &rh);
    return *geom_id == KDRT_INVALID_GEOMETRY_ID ? -1.0f : rh.ray.tfar;
}

/* Each quad q is hit as geometry q at 10 - z[q]; a NAN z means it must be missed. */
static void expect_quads(KDRTScene scene, const float z[QUADS], const char *what)
{
    for (int q = 0; q < QUADS; ++q) {
        unsigned geom_id;
        float t = depth_at(scene, q, &geom_id);
        char check[160];
        snprintf(check, sizeof check, "%s: quad %d", what, q);
        if (z[q] != z[q]) {
            CHECK_EQ_U(geom_id, KDRT_INVALID_GEOMETRY_ID, check);
        } else {
            CHECK_EQ_U(geom_id, (unsigned)q, check);
            CHECK_T(t, 10.0f - z[q], check);
        }
    }
}

#ifndef KDRT_TEST_AGAINST_EMBREE
/* The number of meshes the last commit of `scene` built, of `parts`. */
static void expect_rebuilt(KDRTScene scene, unsigned parts, unsigned rebuilt, const char *what)
{
    struct KDRTSceneStats stats;
    kdrtGetSceneStats(scene, &stats);
    CHECK_EQ_U(stats.parts, parts, what);
    CHECK_EQ_U(stats.parts_rebuilt, rebuilt, what);
}
#else
static void expect_rebuilt(KDRTScene scene, unsigned parts, unsigned rebuilt, const char *what)
{
    (void)scene, (void)parts, (void)rebuilt, (void)what;
}
#endif

static void moving(void)
{
    KDRTScene scene = kdrtNewScene(device);
    kdrtSetSceneFlags(scene, KDRT_SCENE_FLAG_DYNAMIC);
    kdrtSetSceneBuildQuality(scene, KDRT_BUILD_QUALITY_LOW);
    KDRTGeometry geometries[QUADS];
    float z[QUADS];
    for (int q = 0; q < QUADS; ++q) {
        z[q] = (float)q;
        place(q, z[q]);
        geometries[q] = new_triangles(device, vertices[q], 4, indices, 2);
        CHECK_EQ_U(kdrtAttachGeometry(scene, geometries[q]), (unsigned)q, "geometry IDs in order");
    }
    kdrtCommitScene(scene);
    expect_no_error(device, "a dynamic scene commits");
    expect_quads(scene, z, "first commit");
    expect_rebuilt(scene, QUADS, QUADS, "the first commit builds every mesh");

    /* Quad 1 moves, announced; the others' geometries are committed unchanged. */
    z[1] = 5.0f;
    place(1, z[1]);
    kdrtUpdateGeometryBuffer(geometries[1], KDRT_BUFFER_TYPE_VERTEX, 0);
    for (int q = 0; q < QUADS; ++q)
        kdrtCommitGeometry(geometries[q]);
    kdrtCommitScene(scene);
    expect_quads(scene, z, "quad 1 moved");
    expect_rebuilt(scene, QUADS, 1, "only the moved quad is rebuilt");

    /* Quad 2 moves without kdrtUpdateGeometryBuffer: its commit still reads the new vertices. */
    z[2] = -3.0f;
    place(2, z[2]);
    kdrtCommitGeometry(geometries[2]);
    kdrtCommitScene(scene);
    expect_quads(scene, z, "quad 2 moved");
    expect_rebuilt(scene, QUADS, 1, "only quad 2 is rebuilt");

    /* Nothing changes. */
    kdrtCommitScene(scene);
    expect_quads(scene, z, "no change");
    expect_rebuilt(scene, QUADS, 0, "nothing is rebuilt");

    /* Quad 3 disabled, then enabled again: its tree was kept meanwhile only by the geometry. */
    kdrtDisableGeometry(geometries[3]);
    kdrtCommitScene(scene);
    const float z3 = z[3];
    z[3] = NAN;
    expect_quads(scene, z, "quad 3 disabled");
    expect_rebuilt(scene, QUADS - 1, 0, "disabling rebuilds nothing");
    kdrtEnableGeometry(geometries[3]);
    kdrtCommitScene(scene);
    z[3] = z3;
    expect_quads(scene, z, "quad 3 enabled again");

    /* A packet sees the moved quads as single rays do. */
    struct KDRTRayHit4 packet;
    int valid[4] = {-1, -1, -1, -1};
    for (int lane = 0; lane < 4; ++lane) {
        packet.ray.org_x[lane] = 2.0f * (float)lane + 0.5f;
        packet.ray.org_y[lane] = 0.5f;
        packet.ray.org_z[lane] = 10.0f;
        packet.ray.dir_x[lane] = 0.0f;
        packet.ray.dir_y[lane] = 0.0f;
        packet.ray.dir_z[lane] = -1.0f;
        packet.ray.tnear[lane] = 0.0f;
        packet.ray.tfar[lane] = INFINITY;
        packet.ray.mask[lane] = 0xFFFFFFFFu;
        packet.ray.flags[lane] = 0;
        packet.ray.time[lane] = 0.0f;
        packet.hit.geomID[lane] = KDRT_INVALID_GEOMETRY_ID;
    }
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    kdrtIntersect4(valid, scene, &context, &packet);
    for (int lane = 0; lane < 4; ++lane) {
        CHECK_EQ_U(packet.hit.geomID[lane], (unsigned)lane, "a packet lane hits its quad");
        CHECK_T(packet.ray.tfar[lane], 10.0f - z[lane], "a packet lane's distance");
    }
    expect_no_error(device, "the dynamic scene's commits and queries");

    for (int q = 0; q < QUADS; ++q)
        kdrtReleaseGeometry(geometries[q]);
    kdrtReleaseScene(scene);
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    moving();
    kdrtReleaseDevice(device);
    return check_summary();
}
