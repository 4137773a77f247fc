/*
 * api_leaf_start.c: kdrt's queries from a leaf (no Embree twin). Camera rays through
 * kdrtIntersect1WithLeaf hit what kdrtIntersect1 hits and report their leaf; shadow and bounce
 * rays from those hits, on a room of walls and a wavy grid, traced with kdrtIntersect1FromLeaf /
 * kdrtOccluded1FromLeaf from the reported leaf or the one kdrtGetSceneLeaf gives, answer exactly as
 * kdrtIntersect1 / kdrtOccluded1; a wrong or invalid leaf still gives the right answer; misuse
 * sets the errors the plain queries set. kdrt only.
 */
#include <kdrt.h>

#include "check.h"

#define GRID 24
static float vertices[(GRID + 1) * (GRID + 1) * 3 + 8 * 3 + 4];
static unsigned indices[(2 * GRID * GRID + 12) * 3];
static KDRTDevice device;
static struct error_log log_;

/* A wavy grid of GRID x GRID quads over [-1, 1]^2 at height ~0 inside a box [-1.5, 1.5]^3 seen
 * from inside (its 6 faces, two triangles each). */
static size_t make_scene(size_t *vertex_count)
{
    size_t nv = 0, ni = 0;
    for (int y = 0; y <= GRID; ++y)
        for (int x = 0; x <= GRID; ++x) {
            float u = -1.0f + 2.0f * (float)x / GRID, w = -1.0f + 2.0f * (float)y / GRID;
            vertices[3 * nv] = u, vertices[3 * nv + 1] = 0.1f * sinf(5.0f * u) * cosf(4.0f * w), vertices[3 * nv + 2] = w;
            nv++;
        }
    for (unsigned y = 0; y < GRID; ++y)
        for (unsigned x = 0; x < GRID; ++x) {
            unsigned a = y * (GRID + 1) + x, b = a + 1, c = a + GRID + 1, d = c + 1;
            indices[ni++] = a, indices[ni++] = b, indices[ni++] = d;
            indices[ni++] = a, indices[ni++] = d, indices[ni++] = c;
        }
    unsigned base = (unsigned)nv;
    for (int i = 0; i < 8; ++i) {
        vertices[3 * nv] = (i & 1) ? 1.5f : -1.5f, vertices[3 * nv + 1] = (i & 2) ? 1.5f : -1.5f;
        vertices[3 * nv + 2] = (i & 4) ? 1.5f : -1.5f;
        nv++;
    }
    static const unsigned faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (int f = 0; f < 6; ++f) {
        indices[ni++] = base + faces[f][0], indices[ni++] = base + faces[f][1], indices[ni++] = base + faces[f][2];
        indices[ni++] = base + faces[f][0], indices[ni++] = base + faces[f][2], indices[ni++] = base + faces[f][3];
    }
    *vertex_count = nv;
    return ni / 3;
}

static struct KDRTRayHit ray_from(float ox, float oy, float oz, float dx, float dy, float dz, float tfar)
{
    struct KDRTRayHit rh = ray_toward(ox, oy, oz, dx, dy, dz);
    rh.ray.tfar = tfar;
    return rh;
}

static void same_answers(void)
{
    size_t vertex_count, triangles = make_scene(&vertex_count);
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry geometry = new_triangles(device, vertices, vertex_count, indices, triangles);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    int differing = 0, checked = 0, started_in_leaf = 0, reported_leaf = 0;
    for (int i = 0; i < 1600; ++i) {
        float sx = -0.9f + 1.8f * (float)(i % 40) / 39.0f, sz = -0.9f + 1.8f * (float)(i / 40) / 39.0f;
        struct KDRTRayHit camera = ray_from(0.0f, 1.2f, 1.4f, sx, -1.2f, sz - 1.4f, INFINITY), plain_camera = camera;
        unsigned reported = kdrtIntersect1WithLeaf(scene, &context, &camera);
        kdrtIntersect1(scene, &context, &plain_camera);
        differing += camera.ray.tfar != plain_camera.ray.tfar || camera.hit.primID != plain_camera.hit.primID;
        if (camera.hit.geomID == KDRT_INVALID_GEOMETRY_ID) {
            differing += reported != KDRT_INVALID_GEOMETRY_ID;
            continue;
        }
        reported_leaf += reported != KDRT_INVALID_GEOMETRY_ID;
        float t = camera.ray.tfar * 0.999f;
        float ox = camera.ray.org_x + t * camera.ray.dir_x, oy = camera.ray.org_y + t * camera.ray.dir_y,
              oz = camera.ray.org_z + t * camera.ray.dir_z;
        unsigned leaf = kdrtGetSceneLeaf(scene, ox, oy, oz);
        started_in_leaf += leaf != KDRT_INVALID_GEOMETRY_ID;
        /* A shadow ray to a light and a bounce in a direction of the pixel's own. */
        float lx = 0.7f - ox, ly = 1.4f - oy, lz = -0.4f - oz;
        struct KDRTRayHit shadow = ray_from(ox, oy, oz, lx, ly, lz, 0.999f);
        struct KDRTRay plain = shadow.ray, from_leaf = shadow.ray, wrong = shadow.ray;
        kdrtOccluded1(scene, &context, &plain);
        kdrtOccluded1FromLeaf(scene, &context, &from_leaf, leaf);
        kdrtOccluded1FromLeaf(scene, &context, &wrong, leaf + 7);
        struct KDRTRay from_reported = shadow.ray;
        kdrtOccluded1FromLeaf(scene, &context, &from_reported, reported);
        differing += plain.tfar != from_leaf.tfar || plain.tfar != wrong.tfar || plain.tfar != from_reported.tfar;
        struct KDRTRayHit bounce = ray_from(ox, oy, oz, sinf((float)i), 0.6f + 0.3f * cosf((float)i * 1.7f), cosf((float)i * 0.3f), INFINITY);
        struct KDRTRayHit a = bounce, b = bounce;
        kdrtIntersect1(scene, &context, &a);
        kdrtIntersect1FromLeaf(scene, &context, &b, leaf);
        differing += a.ray.tfar != b.ray.tfar || a.hit.primID != b.hit.primID || a.hit.geomID != b.hit.geomID || a.hit.u != b.hit.u;
        checked += 2;
    }
    CHECK(checked > 1000, "enough secondary rays");
    CHECK(started_in_leaf * 2 > checked / 2, "most origins lie in a leaf");
    /* The scalar path (isa=scalar) has no packed leaves and reports none; the others do. */
    printf("hits that came with their leaf: %d of %d\n", reported_leaf, checked / 2);
    CHECK_EQ_U(differing, 0, "rays from a leaf answer as from the root, whatever leaf they are given");
    CHECK_EQ_U(kdrtGetSceneLeaf(scene, 9.0f, 0.0f, 0.0f), KDRT_INVALID_GEOMETRY_ID, "a point outside the tree has no leaf");
    CHECK_EQ_U(kdrtGetSceneLeaf(scene, NAN, 0.0f, 0.0f), KDRT_INVALID_GEOMETRY_ID, "nor has a NaN point");
    expect_no_error(device, "queries from leaves");
    kdrtReleaseScene(scene);
}

static void misuse(void)
{
    KDRTScene scene = kdrtNewScene(device);
    kdrtGetSceneLeaf(scene, 0.0f, 0.0f, 0.0f);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "kdrtGetSceneLeaf", "an uncommitted scene");
    struct KDRTRayHit rh = ray_toward(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    kdrtIntersect1FromLeaf(scene, NULL, &rh, 0);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "kdrtIntersect1FromLeaf", "an uncommitted scene");
    kdrtCommitScene(scene);
    kdrtIntersect1FromLeaf(scene, NULL, NULL, 0);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "rayhit", "a NULL ray-hit");
    CHECK_EQ_U(kdrtIntersect1WithLeaf(scene, NULL, NULL), KDRT_INVALID_GEOMETRY_ID, "no leaf for a NULL ray-hit");
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "rayhit", "a NULL ray-hit");
    kdrtOccluded1FromLeaf(scene, NULL, NULL, 0);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "ray", "a NULL ray");
    kdrtIntersect1FromLeaf(NULL, NULL, &rh, 0);
    CHECK_EQ_U(kdrtGetDeviceError(NULL), KDRT_ERROR_INVALID_ARGUMENT, "a NULL scene: the thread's error");
    kdrtOccluded1FromLeaf(NULL, NULL, &rh.ray, 0);
    CHECK_EQ_U(kdrtGetDeviceError(NULL), KDRT_ERROR_INVALID_ARGUMENT, "a NULL scene: the thread's error");
    CHECK_EQ_U(kdrtGetSceneLeaf(NULL, 0.0f, 0.0f, 0.0f), KDRT_INVALID_GEOMETRY_ID, "a NULL scene has no leaf");
    CHECK_EQ_U(kdrtGetDeviceError(NULL), KDRT_ERROR_INVALID_ARGUMENT, "a NULL scene: the thread's error");
    kdrtReleaseScene(scene);
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    same_answers();
    misuse();
    kdrtReleaseDevice(device);
    return check_summary();
}
