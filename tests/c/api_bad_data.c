/*
 * api_bad_data.c: bad geometry and bad rays are answered, never crash.
 *
 * Triangles with a NaN or infinite vertex, or an index past the vertex
 * buffer, are silently left out of the tree (as rtcCommitScene's man page
 * says Embree does); the other triangles of the same geometry are still hit.
 * Rays with NaN or infinite components, a zero direction, tnear < 0 or
 * tnear > tfar are answered as misses: nothing is written.
 *
 * kdrt only: Debian's Embree 3.13.5 is built with assertions and aborts on
 * most of these rays ("Assertion `ray.valid()' failed"), so they are never
 * sent to it. (It does accept the bad triangles the same way.)
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#error "api_bad_data.c is kdrt-only: Embree's Debian build aborts on invalid rays"
#endif

#include <kdrt.h>

#include "check.h"

static KDRTDevice device;

/* Six triangles side by side along x, each at x0 = 10 * i; the odd ones
 * are broken: a NaN vertex, an infinite vertex, an index out of range. */
static float vertices[6 * 9];
static unsigned indices[6 * 3];

static void build_triangles(void)
{
    for (int t = 0; t < 6; t++) {
        float x0 = 10.0f * (float)t;
        const float corner[9] = {x0, 0, 0, x0 + 1, 0, 0, x0, 1, 0};
        memcpy(&vertices[9 * t], corner, sizeof corner);
        for (int k = 0; k < 3; k++)
            indices[3 * t + k] = (unsigned)(3 * t + k);
    }
    vertices[9 * 1 + 4] = NAN;      /* triangle 1: p1.y is NaN */
    vertices[9 * 3 + 6] = INFINITY; /* triangle 3: p2.x is +inf */
    indices[3 * 5 + 2] = 18;        /* triangle 5: index == vertex count */
}

static void bad_triangles(void)
{
    build_triangles();
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g = new_triangles(device, vertices, 18, indices, 6);
    kdrtAttachGeometry(scene, g);
    kdrtReleaseGeometry(g);
    kdrtCommitScene(scene);
    expect_no_error(device, "committing NaN, inf and out-of-range triangles (they are dropped silently)");

    for (int t = 0; t < 6; t += 2) {
        struct KDRTRayHit rh = ray_toward(10.0f * (float)t + 0.25f, 0.25f, -1, 0, 0, 1);
        trace(scene, &rh);
        char what[128];
        snprintf(what, sizeof what, "valid triangle %d next to broken ones is hit", t);
        CHECK(rh.hit.geomID == 0 && rh.hit.primID == (unsigned)t, what);
    }
    static const char *const broken[] = {"", "a NaN vertex", "", "an infinite vertex", "", "an index out of range"};
    for (int t = 1; t < 6; t += 2) {
        char what[128];
        snprintf(what, sizeof what, "the triangle with %s is left out", broken[t]);
        CHECK_EQ_U(hit_id(scene, 10.0f * (float)t + 0.25f, 0.25f, -1, 0, 0, 1), KDRT_INVALID_GEOMETRY_ID, what);
    }

    struct KDRTBounds b;
    kdrtGetSceneBounds(scene, &b);
    CHECK(b.lower_x == 0 && b.upper_x == 41 && b.upper_y == 1, "the scene bounds hold the valid triangles only");

    /* The huge index KDRT_INVALID_GEOMETRY_ID as an index does not overflow. */
    static const float one[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const unsigned huge[] = {0, 1, 0xFFFFFFFFu, 0, 1, 2};
    KDRTScene second = kdrtNewScene(device);
    KDRTGeometry h = new_triangles(device, one, 3, huge, 2);
    kdrtAttachGeometry(second, h);
    kdrtReleaseGeometry(h);
    kdrtCommitScene(second);
    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    trace(second, &rh);
    CHECK(rh.hit.primID == 1, "an index of 0xFFFFFFFF drops its triangle; the next one is hit");
    expect_no_error(device, "bad triangles");

    kdrtReleaseScene(second);
    kdrtReleaseScene(scene);
}

/* A valid ray that hits the unit triangle at z = 0 from z = -1. */
static struct KDRTRayHit good_ray(void)
{
    return ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
}

static void expect_miss(KDRTScene scene, struct KDRTRayHit rh, const char *what)
{
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    char label[256];

    struct KDRTRayHit before = rh;
    kdrtIntersect1(scene, &context, &rh);
    snprintf(label, sizeof label, "%s: kdrtIntersect1 answers a miss, writes nothing", what);
    CHECK(memcmp(&before, &rh, sizeof rh) == 0, label);

    struct KDRTRay ray = before.ray;
    kdrtOccluded1(scene, &context, &ray);
    snprintf(label, sizeof label, "%s: kdrtOccluded1 answers a miss, writes nothing", what);
    CHECK(memcmp(&before.ray, &ray, sizeof ray) == 0, label);
}

static void bad_rays(void)
{
    static const float one[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const unsigned tri[] = {0, 1, 2};
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g = new_triangles(device, one, 3, tri, 1);
    kdrtAttachGeometry(scene, g);
    kdrtReleaseGeometry(g);
    kdrtCommitScene(scene);

    struct KDRTRayHit rh = good_ray();
    CHECK_EQ_U(trace(scene, &rh), 0, "the reference ray hits");

    rh = good_ray(), rh.ray.org_x = NAN;
    expect_miss(scene, rh, "NaN origin");
    rh = good_ray(), rh.ray.org_z = -INFINITY;
    expect_miss(scene, rh, "infinite origin");
    rh = good_ray(), rh.ray.dir_y = NAN;
    expect_miss(scene, rh, "NaN direction");
    rh = good_ray(), rh.ray.dir_z = INFINITY;
    expect_miss(scene, rh, "infinite direction");
    rh = good_ray(), rh.ray.dir_z = 0;
    expect_miss(scene, rh, "zero direction");
    rh = good_ray(), rh.ray.tnear = -1;
    expect_miss(scene, rh, "tnear < 0");
    rh = good_ray(), rh.ray.tnear = 3, rh.ray.tfar = 2;
    expect_miss(scene, rh, "tnear > tfar");
    rh = good_ray(), rh.ray.tnear = NAN;
    expect_miss(scene, rh, "NaN tnear");
    rh = good_ray(), rh.ray.tfar = NAN;
    expect_miss(scene, rh, "NaN tfar");
    rh = good_ray(), rh.ray.tnear = INFINITY;
    expect_miss(scene, rh, "tnear = +inf");

    /* Bad rays leave nothing behind: the next good ray is answered. */
    rh = good_ray();
    CHECK_EQ_U(trace(scene, &rh), 0, "after the bad rays a good ray still hits");
    kdrtGetDeviceError(device); /* whether bad rays set an error is not specified */
    kdrtReleaseScene(scene);
}

int main(void)
{
    device = new_test_device();
    bad_triangles();
    bad_rays();
    kdrtReleaseDevice(device);
    return check_summary();
}
