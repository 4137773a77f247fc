/*
 * api_user_geometry.c: user geometry (KDRT_GEOMETRY_TYPE_USER). Spheres are
 * user primitives with bounds, intersect and occluded callbacks; the closest
 * hit among spheres and triangles mixed is the nearest, with the primID,
 * geomID and normal the callback wrote; masks hide a geometry before its
 * callback runs; the callbacks get the geometry's user data (the bounds
 * callback too, whatever pointer was given with it); packets of 4, 8 and 16
 * show the callbacks only valid lanes and give each lane its single ray's
 * answer; streams do too; a scene of spheres instanced shows the callback the
 * ray in object space and the instance's ID in the context; the callbacks
 * reach the geometry's filters and the context's through
 * kdrtFilterIntersection and kdrtFilterOcclusion; the boxes are read again at
 * every scene commit; misuse is an error.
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
static struct error_log log_;

struct sphere {
    float x, y, z, r;
};

/* Three unit spheres along x at z = 5: a ray up +z from z = 0 meets each at t = 4. */
static struct sphere spheres[3] = {{0, 0, 5, 1}, {3, 0, 5, 1}, {6, 0, 5, 1}};
/* A triangle at z = 3 over x in [2, 4]: in front of the middle sphere. */
static const float wall[9] = {2, -1, 3, 4, -1, 3, 2, 3, 3};
static const unsigned one[3] = {0, 1, 2};

/* Components of an SOA ray and hit of N lanes (Embree's RTCRayN, RTCHitN). */
enum { ORG_X = 0, TNEAR = 3, DIR_X = 4, TFAR = 8, MASK = 9, ID = 10, RAY_COMPONENTS = 12 };
enum { NG_X = 0, HIT_U = 3, HIT_V = 4, PRIM_ID = 5, GEOM_ID = 6, INST_ID = 7 };

/* What the callbacks saw. */
static int bounds_calls, intersect_calls, occluded_calls, filter_calls, context_filter_calls;
static void *seen_bounds_user, *seen_user, *seen_filter_user;
static unsigned seen_width_bad, seen_valid_bad, seen_n_max, seen_n_min = 99;
static unsigned seen_context_inst_id = 12345;
static float seen_org_x;
static unsigned seen_geom_id;
static unsigned refuse_prim = KDRT_INVALID_GEOMETRY_ID;
static unsigned sphere_geom_id;

static void bounds_of(const struct KDRTBoundsFunctionArguments *args)
{
    const struct sphere *s = &((const struct sphere *)args->geometryUserPtr)[args->primID];
    bounds_calls++;
    seen_bounds_user = args->geometryUserPtr;
    args->bounds_o->lower_x = s->x - s->r;
    args->bounds_o->lower_y = s->y - s->r;
    args->bounds_o->lower_z = s->z - s->r;
    args->bounds_o->upper_x = s->x + s->r;
    args->bounds_o->upper_y = s->y + s->r;
    args->bounds_o->upper_z = s->z + s->r;
}

/* The nearer root of ray `i` of `ray` (N lanes) with sphere `s` in (tnear, tfar), or -1. */
static float sphere_t(const float *ray, unsigned n, unsigned i, const struct sphere *s)
{
    float o[3], d[3];
    for (int k = 0; k < 3; k++) {
        o[k] = ray[(ORG_X + k) * n + i] - (&s->x)[k];
        d[k] = ray[(DIR_X + k) * n + i];
    }
    float a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    float b = 2 * (o[0] * d[0] + o[1] * d[1] + o[2] * d[2]);
    float c = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - s->r * s->r;
    float disc = b * b - 4 * a * c;
    if (disc < 0)
        return -1;
    float t = (-b - sqrtf(disc)) / (2 * a);
    return (t > ray[TNEAR * n + i] && t < ray[TFAR * n + i]) ? t : -1;
}

/* Records the shape of the call: N, and that `valid` holds only 0 and -1. */
static void note_call(const int *valid, unsigned n, unsigned width_limit)
{
    if (n != 1 && n != 4 && n != 8 && n != 16)
        seen_width_bad++;
    if (n > width_limit)
        seen_width_bad++;
    if (n > seen_n_max)
        seen_n_max = n;
    if (n < seen_n_min)
        seen_n_min = n;
    for (unsigned i = 0; i < n; i++)
        if (valid[i] != 0 && valid[i] != -1)
            seen_valid_bad++;
}

/* The widest packet the test traces now (1 for single rays and streams). */
static unsigned width_now = 16;

static void intersect_sphere(const struct KDRTIntersectFunctionNArguments *args)
{
    unsigned n = args->N;
    float *ray = (float *)args->rayhit;
    float *hit = ray + RAY_COMPONENTS * n;
    const struct sphere *s = &((const struct sphere *)args->geometryUserPtr)[args->primID];
    intersect_calls++;
    seen_user = args->geometryUserPtr;
    seen_geom_id = args->geomID;
    seen_context_inst_id = args->context->instID[0];
    note_call(args->valid, n, width_now);
    for (unsigned i = 0; i < n; i++) {
        if (args->valid[i] != -1)
            continue;
        seen_org_x = ray[ORG_X * n + i];
        float t = sphere_t(ray, n, i, s);
        if (t < 0)
            continue;
        /* The candidate as a single ray and hit, shown to the filters. */
        struct KDRTRayHit candidate;
        float *c = (float *)&candidate.ray;
        for (unsigned k = 0; k < RAY_COMPONENTS; k++)
            c[k] = ray[k * n + i];
        candidate.ray.tfar = t;
        candidate.hit.Ng_x = ray[ORG_X * n + i] + t * ray[DIR_X * n + i] - s->x;
        candidate.hit.Ng_y = ray[(ORG_X + 1) * n + i] + t * ray[(DIR_X + 1) * n + i] - s->y;
        candidate.hit.Ng_z = ray[(ORG_X + 2) * n + i] + t * ray[(DIR_X + 2) * n + i] - s->z;
        candidate.hit.u = 0.25f;
        candidate.hit.v = 0.5f;
        candidate.hit.primID = args->primID;
        candidate.hit.geomID = args->geomID;
        candidate.hit.instID[0] = args->context->instID[0];
        int keep = -1;
        struct KDRTFilterFunctionNArguments fargs;
        fargs.valid = &keep;
        fargs.geometryUserPtr = args->geometryUserPtr;
        fargs.context = args->context;
        fargs.ray = (struct KDRTRayN *)&candidate.ray;
        fargs.hit = (struct KDRTHitN *)&candidate.hit;
        fargs.N = 1;
        kdrtFilterIntersection(args, &fargs);
        if (keep != -1)
            continue;
        ray[TFAR * n + i] = t;
        float *h = (float *)&candidate.hit;
        for (unsigned k = 0; k < 8; k++)
            hit[k * n + i] = h[k];
    }
}

static void occluded_sphere(const struct KDRTOccludedFunctionNArguments *args)
{
    unsigned n = args->N;
    float *ray = (float *)args->ray;
    const struct sphere *s = &((const struct sphere *)args->geometryUserPtr)[args->primID];
    occluded_calls++;
    seen_user = args->geometryUserPtr;
    seen_context_inst_id = args->context->instID[0];
    note_call(args->valid, n, width_now);
    for (unsigned i = 0; i < n; i++) {
        if (args->valid[i] != -1)
            continue;
        float t = sphere_t(ray, n, i, s);
        if (t < 0)
            continue;
        struct KDRTRay candidate;
        float *c = (float *)&candidate;
        for (unsigned k = 0; k < RAY_COMPONENTS; k++)
            c[k] = ray[k * n + i];
        candidate.tfar = t;
        struct KDRTHit h;
        memset(&h, 0, sizeof h);
        h.primID = args->primID;
        h.geomID = args->geomID;
        h.instID[0] = args->context->instID[0];
        int keep = -1;
        struct KDRTFilterFunctionNArguments fargs;
        fargs.valid = &keep;
        fargs.geometryUserPtr = args->geometryUserPtr;
        fargs.context = args->context;
        fargs.ray = (struct KDRTRayN *)&candidate;
        fargs.hit = (struct KDRTHitN *)&h;
        fargs.N = 1;
        kdrtFilterOcclusion(args, &fargs);
        if (keep == -1)
            ray[TFAR * n + i] = -INFINITY;
    }
}

/* The geometry's filter: refuses hits on primitive `refuse_prim`. */
static void geometry_filter(const struct KDRTFilterFunctionNArguments *args)
{
    filter_calls++;
    seen_filter_user = args->geometryUserPtr;
    if (((unsigned *)args->hit)[PRIM_ID * args->N] == refuse_prim)
        args->valid[0] = 0;
}

/* A context filter: counts its calls and keeps every hit. */
static void context_filter(const struct KDRTFilterFunctionNArguments *args)
{
    (void)args;
    context_filter_calls++;
}

/* A committed user geometry of `count` spheres with both callbacks and its user data. */
static KDRTGeometry new_spheres(unsigned count)
{
    KDRTGeometry g = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_USER);
    kdrtSetGeometryUserPrimitiveCount(g, count);
    kdrtSetGeometryUserData(g, spheres);
    /* Embree does not pass this pointer on: the bounds callback gets the user data. */
    kdrtSetGeometryBoundsFunction(g, bounds_of, (void *)&log_);
    kdrtSetGeometryIntersectFunction(g, intersect_sphere);
    kdrtSetGeometryOccludedFunction(g, occluded_sphere);
    kdrtCommitGeometry(g);
    return g;
}

/* A scene of the wall (ID 0) and the spheres (ID 1), committed. */
static KDRTScene mixed_scene(KDRTGeometry *spheres_out)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry w = new_triangles(device, wall, 3, one, 1);
    kdrtAttachGeometry(scene, w);
    kdrtReleaseGeometry(w);
    KDRTGeometry g = new_spheres(3);
    sphere_geom_id = kdrtAttachGeometry(scene, g);
    if (spheres_out != NULL)
        *spheres_out = g;
    else
        kdrtReleaseGeometry(g);
    kdrtCommitScene(scene);
    return scene;
}

static struct KDRTIntersectContext fresh_context(void)
{
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    return context;
}

static struct KDRTRayHit up_from(float x)
{
    return ray_toward(x, 0, 0, 0, 0, 1);
}

static void test_property_and_types(void)
{
    CHECK_EQ_U(kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_USER_GEOMETRY_SUPPORTED), 1,
               "the device says it supports user geometry");
    KDRTGeometry g = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_USER);
    CHECK(g != NULL, "a user geometry is made");
    expect_no_error(device, "kdrtNewGeometry(USER)");
    kdrtSetGeometryUserData(g, spheres);
    CHECK(kdrtGetGeometryUserData(g) == spheres, "its user data reads back");
    kdrtReleaseGeometry(g);

    KDRTGeometry t = new_triangles(device, wall, 3, one, 1);
    kdrtSetGeometryUserPrimitiveCount(t, 1);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "geometry", "a count on triangles");
    kdrtSetGeometryBoundsFunction(t, bounds_of, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "geometry", "a bounds function on triangles");
    kdrtSetGeometryIntersectFunction(t, intersect_sphere);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "geometry", "an intersect function on triangles");
    kdrtSetGeometryOccludedFunction(t, occluded_sphere);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "geometry", "an occluded function on triangles");
    kdrtReleaseGeometry(t);
}

static void test_empty_geometry_commits(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_USER);
    kdrtCommitGeometry(g);
    kdrtAttachGeometry(scene, g);
    kdrtReleaseGeometry(g);
    kdrtCommitScene(scene);
    expect_no_error(device, "a user geometry of no primitives and no callbacks commits");
    struct KDRTIntersectContext context = fresh_context();
    struct KDRTRayHit rh = up_from(0);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, KDRT_INVALID_GEOMETRY_ID, "and nothing is hit");
    kdrtReleaseScene(scene);
}

static void test_closest_hits_mixed(void)
{
    bounds_calls = 0;
    KDRTScene scene = mixed_scene(NULL);
    expect_no_error(device, "a scene of triangles and spheres commits");
    CHECK_EQ_U(bounds_calls, 3, "the commit asked the box of each of the three spheres once");
    CHECK(seen_bounds_user == spheres, "the bounds callback got the user data, not the pointer given with it");

    struct KDRTBounds b;
    kdrtGetSceneBounds(scene, &b);
    CHECK(b.lower_x == -1 && b.upper_x == 7 && b.lower_z == 3 && b.upper_z == 6,
          "the scene's bounds hold the spheres' boxes and the wall");

    struct KDRTIntersectContext context = fresh_context();
    struct KDRTRayHit rh = up_from(0);
    intersect_calls = 0;
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, sphere_geom_id, "a ray up from x = 0 hits the spheres' geometry");
    CHECK_EQ_U(rh.hit.primID, 0, "on sphere 0");
    CHECK_NEAR(rh.ray.tfar, 4, 1e-5, "at t = 4");
    CHECK_NEAR(rh.hit.Ng_z, -1, 1e-5, "with the normal the callback wrote");
    CHECK(rh.hit.u == 0.25f && rh.hit.v == 0.5f, "and its u and v");
    CHECK_EQ_U(rh.hit.instID[0], KDRT_INVALID_GEOMETRY_ID, "through no instance");
    CHECK(seen_user == spheres, "the intersect callback got the user data");
    CHECK_EQ_U(seen_geom_id, sphere_geom_id, "and the geometry's ID");
    CHECK_EQ_U(seen_n_max, 1, "a single ray is shown to the callback as N = 1");
    CHECK_EQ_U(intersect_calls, 1, "the callback ran once, for the one sphere the ray meets");

    rh = up_from(3);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, 0, "the wall in front of sphere 1 is the closest hit");
    CHECK_NEAR(rh.ray.tfar, 3, 1e-5, "at t = 3");

    rh = up_from(6);
    rh.ray.tfar = 10;
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.primID, 2, "a ray up from x = 6 hits sphere 2");

    rh = up_from(6);
    rh.ray.tfar = 3.5f;
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, KDRT_INVALID_GEOMETRY_ID, "a ray ending before the sphere misses it");

    rh = ray_toward(-5, 0, 5, 1, 0, 0);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.primID, 0, "a ray along x hits the first sphere it meets");
    CHECK_NEAR(rh.ray.tfar, 4, 1e-5, "at its near side");

    struct KDRTRay r = up_from(0).ray;
    occluded_calls = 0;
    kdrtOccluded1(scene, &context, &r);
    CHECK(r.tfar == -INFINITY, "a sphere occludes a ray: tfar = -inf");
    CHECK(occluded_calls == 1, "through the occluded callback");
    r = up_from(9).ray;
    kdrtOccluded1(scene, &context, &r);
    CHECK(r.tfar == INFINITY, "a ray past every sphere is not occluded");
    expect_no_error(device, "the queries");
    kdrtReleaseScene(scene);
}

static void test_masks(void)
{
    KDRTGeometry g;
    KDRTScene scene = mixed_scene(&g);
    kdrtSetGeometryMask(g, 0x2);
    kdrtCommitGeometry(g);
    kdrtCommitScene(scene);
    kdrtReleaseGeometry(g);
    struct KDRTIntersectContext context = fresh_context();
    struct KDRTRayHit rh = up_from(0);
    rh.ray.mask = 0x1;
    intersect_calls = 0;
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, KDRT_INVALID_GEOMETRY_ID, "a ray whose mask misses the geometry's passes the sphere");
    CHECK_EQ_U(intersect_calls, 0, "and its callback is not called");
    struct KDRTRay r = up_from(0).ray;
    r.mask = 0x1;
    kdrtOccluded1(scene, &context, &r);
    CHECK(r.tfar == INFINITY, "nor does the sphere occlude it");
    rh = up_from(0);
    rh.ray.mask = 0x3;
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.primID, 0, "a ray with the geometry's bit hits it");
    kdrtReleaseScene(scene);
}

/* IF_KDRT(check): a check of what kdrt promises beyond Embree. */
#ifdef KDRT_TEST_AGAINST_EMBREE
#define IF_KDRT(x)
#else
#define IF_KDRT(x) x
#endif

/* Traces a packet of `W` rays up from x = 0.25, 0.75, ... (none grazing a sphere or the wall's
 * edge), every other lane valid, and checks each valid lane against the single ray and that
 * inactive lanes are untouched. */
#define CHECK_PACKET(W, intersectW, occludedW, RayHitW, RayW)                                           \
    do {                                                                                                  \
        int valid[W] __attribute__((aligned(64)));                                                        \
        struct RayHitW packet __attribute__((aligned(64)));                                               \
        struct RayW shadow __attribute__((aligned(64)));                                                  \
        for (int i = 0; i < W; i++) {                                                                     \
            struct KDRTRayHit single = up_from(0.5f * i + 0.25f);                                                 \
            valid[i] = (i % 2 == 0) ? -1 : 0;                                                             \
            packet.ray.org_x[i] = shadow.org_x[i] = 0.5f * i + 0.25f;                                             \
            packet.ray.org_y[i] = shadow.org_y[i] = 0;                                                    \
            packet.ray.org_z[i] = shadow.org_z[i] = 0;                                                    \
            packet.ray.dir_x[i] = shadow.dir_x[i] = 0;                                                    \
            packet.ray.dir_y[i] = shadow.dir_y[i] = 0;                                                    \
            packet.ray.dir_z[i] = shadow.dir_z[i] = 1;                                                    \
            packet.ray.tnear[i] = shadow.tnear[i] = 0;                                                    \
            packet.ray.tfar[i] = shadow.tfar[i] = INFINITY;                                               \
            packet.ray.time[i] = shadow.time[i] = 0;                                                      \
            packet.ray.mask[i] = shadow.mask[i] = 0xFFFFFFFF;                                             \
            packet.ray.id[i] = shadow.id[i] = i;                                                          \
            packet.ray.flags[i] = shadow.flags[i] = 0;                                                    \
            packet.hit.geomID[i] = KDRT_INVALID_GEOMETRY_ID;                                              \
            (void)single;                                                                                 \
        }                                                                                                 \
        width_now = W;                                                                                    \
        seen_width_bad = seen_valid_bad = seen_n_max = 0;                                                 \
        seen_n_min = 99;                                                                                  \
        intersectW(valid, scene, &context, &packet);                                                      \
        occludedW(valid, scene, &context, &shadow);                                                       \
        width_now = 1;                                                                                    \
        CHECK_EQ_U(seen_width_bad, 0, "packet of " #W ": the callbacks' N is 1, 4, 8 or 16, at most " #W); \
        CHECK_EQ_U(seen_valid_bad, 0, "packet of " #W ": valid holds only 0 and -1");                    \
        IF_KDRT(CHECK_EQ_U(seen_n_max, W, "packet of " #W ": kdrt shows the callbacks the packet's width")); \
        IF_KDRT(CHECK_EQ_U(seen_n_min, W, "packet of " #W ": every call of the packet"));                 \
        int same = 1, untouched = 1, occluded_same = 1;                                                   \
        for (int i = 0; i < W; i++) {                                                                     \
            struct KDRTRayHit single = up_from(0.5f * i + 0.25f);                                                 \
            kdrtIntersect1(scene, &context, &single);                                                     \
            struct KDRTRay r = up_from(0.5f * i + 0.25f).ray;                                                     \
            kdrtOccluded1(scene, &context, &r);                                                           \
            if (valid[i] == -1) {                                                                         \
                same &= packet.hit.geomID[i] == single.hit.geomID;                                        \
                same &= single.hit.geomID == KDRT_INVALID_GEOMETRY_ID ||                                  \
                        packet.hit.primID[i] == single.hit.primID;                                        \
                same &= fabsf(packet.ray.tfar[i] - single.ray.tfar) <= 1e-5f ||                           \
                        packet.ray.tfar[i] == single.ray.tfar;                                            \
                occluded_same &= (shadow.tfar[i] == -INFINITY) == (r.tfar == -INFINITY);                  \
            } else {                                                                                      \
                untouched &= packet.hit.geomID[i] == KDRT_INVALID_GEOMETRY_ID;                            \
                untouched &= packet.ray.tfar[i] == INFINITY && shadow.tfar[i] == INFINITY;                \
            }                                                                                             \
        }                                                                                                 \
        CHECK(same, "packet of " #W ": each valid lane gets its single ray's hit");                      \
        CHECK(occluded_same, "packet of " #W ": and its single ray's occlusion");                        \
        /* Embree traces a packet it has no native kernel for (16 on AVX2, 8 on SSE) as a stream,     \
         * inactive lanes too: only kdrt promises to leave them untouched. */                       \
        IF_KDRT(CHECK(untouched, "packet of " #W ": inactive lanes are untouched"));                     \
        (void)untouched;                                                                              \
    } while (0)

static void test_packets(void)
{
    KDRTScene scene = mixed_scene(NULL);
    struct KDRTIntersectContext context = fresh_context();
    CHECK_PACKET(4, kdrtIntersect4, kdrtOccluded4, KDRTRayHit4, KDRTRay4);
    CHECK_PACKET(8, kdrtIntersect8, kdrtOccluded8, KDRTRayHit8, KDRTRay8);
    CHECK_PACKET(16, kdrtIntersect16, kdrtOccluded16, KDRTRayHit16, KDRTRay16);
    expect_no_error(device, "the packets");
    kdrtReleaseScene(scene);
}

static void test_streams(void)
{
    KDRTScene scene = mixed_scene(NULL);
    struct KDRTIntersectContext context = fresh_context();
    enum { M = 7 };
    struct KDRTRayHit stream[M];
    struct KDRTRay shadows[M];
    for (int i = 0; i < M; i++) {
        stream[i] = up_from(1.0f * i);
        stream[i].ray.id = i;
        shadows[i] = stream[i].ray;
    }
    width_now = 16;
    seen_width_bad = seen_valid_bad = 0;
    kdrtIntersect1M(scene, &context, stream, M, sizeof stream[0]);
    kdrtOccluded1M(scene, &context, shadows, M, sizeof shadows[0]);
    width_now = 1;
    CHECK_EQ_U(seen_width_bad, 0, "a stream's callbacks get N of 1, 4, 8 or 16");
    CHECK_EQ_U(seen_valid_bad, 0, "and valid holds only 0 and -1");
    int same = 1, occluded_same = 1;
    for (int i = 0; i < M; i++) {
        struct KDRTRayHit single = up_from(1.0f * i);
        kdrtIntersect1(scene, &context, &single);
        struct KDRTRay r = single.ray;
        r = up_from(1.0f * i).ray;
        kdrtOccluded1(scene, &context, &r);
        same &= stream[i].hit.geomID == single.hit.geomID && stream[i].hit.primID == single.hit.primID;
        occluded_same &= (shadows[i].tfar == -INFINITY) == (r.tfar == -INFINITY);
    }
    CHECK(same, "each ray of a stream gets its single ray's hit");
    CHECK(occluded_same, "and its single ray's occlusion");
    CHECK_EQ_U(stream[0].hit.primID, 0, "the stream's first ray hits sphere 0");
    CHECK_EQ_U(stream[3].hit.geomID, 0, "its fourth the wall");
    CHECK_EQ_U(stream[6].hit.primID, 2, "its seventh sphere 2");
    expect_no_error(device, "the streams");
    kdrtReleaseScene(scene);
}

static void test_instance(void)
{
    KDRTScene child = kdrtNewScene(device);
    KDRTGeometry g = new_spheres(3);
    unsigned local_id = 4;
    kdrtAttachGeometryByID(child, g, local_id);
    kdrtReleaseGeometry(g);
    kdrtCommitScene(child);

    enum { INSTANCE_ID = 2 };
    static const float move_10_in_y[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 10, 0};
    KDRTScene top = kdrtNewScene(device);
    KDRTGeometry inst = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_INSTANCE);
    kdrtSetGeometryInstancedScene(inst, child);
    kdrtSetGeometryTransform(inst, 0, KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR, move_10_in_y);
    kdrtCommitGeometry(inst);
    kdrtAttachGeometryByID(top, inst, INSTANCE_ID);
    kdrtReleaseGeometry(inst);
    kdrtCommitScene(top);
    expect_no_error(device, "an instance of a scene of spheres");

    struct KDRTIntersectContext context = fresh_context();
    struct KDRTRayHit rh = ray_toward(3, 10, 0, 0, 0, 1);
    seen_context_inst_id = 12345;
    kdrtIntersect1(top, &context, &rh);
    CHECK_EQ_U(rh.hit.instID[0], INSTANCE_ID, "a hit through the instance has its ID in instID[0]");
    CHECK_EQ_U(rh.hit.geomID, local_id, "and the sphere geometry's ID in the instanced scene");
    CHECK_EQ_U(rh.hit.primID, 1, "and the sphere's primID");
    CHECK_NEAR(rh.ray.tfar, 4, 1e-5, "at t = 4");
    CHECK_EQ_U(seen_context_inst_id, INSTANCE_ID, "the callback saw the instance's ID in the context");
    CHECK_EQ_U(seen_geom_id, local_id, "and the geometry's local ID");
    CHECK_NEAR(seen_org_x, 3, 1e-6, "and the ray in object space");
    CHECK_EQ_U(context.instID[0], KDRT_INVALID_GEOMETRY_ID, "the context's instID is set back after the query");

    struct KDRTRay r = ray_toward(6, 10, 0, 0, 0, 1).ray;
    kdrtOccluded1(top, &context, &r);
    CHECK(r.tfar == -INFINITY, "an instanced sphere occludes");
    CHECK_EQ_U(seen_context_inst_id, INSTANCE_ID, "and its occluded callback saw the instance's ID");
    r = ray_toward(3, 0, 0, 0, 0, 1).ray;
    kdrtOccluded1(top, &context, &r);
    CHECK(r.tfar == INFINITY, "where the instance moved the spheres away, nothing occludes");
    expect_no_error(device, "the instanced queries");
    kdrtReleaseScene(top);
    kdrtReleaseScene(child);
}

static void test_filters_from_callbacks(void)
{
    KDRTGeometry g;
    KDRTScene scene = mixed_scene(&g);
    kdrtSetGeometryIntersectFilterFunction(g, geometry_filter);
    kdrtSetGeometryOccludedFilterFunction(g, geometry_filter);
    kdrtCommitGeometry(g);
    kdrtCommitScene(scene);
    kdrtReleaseGeometry(g);

    struct KDRTIntersectContext context = fresh_context();
    refuse_prim = 0;
    filter_calls = 0;
    seen_filter_user = NULL;
    struct KDRTRayHit rh = up_from(0);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, KDRT_INVALID_GEOMETRY_ID, "the geometry's filter refuses sphere 0: the ray misses");
    CHECK(rh.ray.tfar == INFINITY, "and its tfar is untouched");
    CHECK(filter_calls == 1, "kdrtFilterIntersection called the geometry's filter");
    CHECK(seen_filter_user == spheres, "with the arguments the callback made");
    rh = up_from(6);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.primID, 2, "the filter keeps sphere 2");

    struct KDRTRay r = up_from(0).ray;
    filter_calls = 0;
    kdrtOccluded1(scene, &context, &r);
    CHECK(r.tfar == INFINITY, "the occlusion filter refuses sphere 0: not occluded");
    CHECK(filter_calls == 1, "kdrtFilterOcclusion called the geometry's occlusion filter");
    r = up_from(6).ray;
    kdrtOccluded1(scene, &context, &r);
    CHECK(r.tfar == -INFINITY, "sphere 2 still occludes");

    /* The context's filter runs from kdrtFilterIntersection whatever the scene's flags. */
    refuse_prim = KDRT_INVALID_GEOMETRY_ID;
    context.filter = context_filter;
    context_filter_calls = 0;
    rh = up_from(6);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.primID, 2, "with a context filter that keeps everything, sphere 2 is hit");
    CHECK(context_filter_calls == 1, "and the context's filter ran once, from kdrtFilterIntersection");
    r = up_from(6).ray;
    context_filter_calls = 0;
    kdrtOccluded1(scene, &context, &r);
    CHECK(context_filter_calls == 1, "and once from kdrtFilterOcclusion");
    expect_no_error(device, "the filtered queries");
    kdrtReleaseScene(scene);
}

static void test_boxes_are_read_at_every_commit(void)
{
    KDRTGeometry g;
    KDRTScene scene = mixed_scene(&g);
    struct KDRTIntersectContext context = fresh_context();
    spheres[0].x = 20;
    bounds_calls = 0;
    kdrtCommitGeometry(g);
    kdrtCommitScene(scene);
    CHECK_EQ_U(bounds_calls, 3, "a scene commit after the geometry's asks every box again");
    struct KDRTRayHit rh = up_from(20);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.primID, 0, "the moved sphere is hit where it moved");
    rh = up_from(0);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, KDRT_INVALID_GEOMETRY_ID, "and not where it was");
    spheres[0].x = 0;

    /* A box with lower above upper hides its primitive. */
    spheres[1].r = -1;
    kdrtCommitGeometry(g);
    kdrtCommitScene(scene);
    intersect_calls = 0;
    rh = ray_toward(3, 0, 4.5f, 0, 0, 1);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(intersect_calls, 0, "an empty box hides its primitive from the rays");
    spheres[1].r = 1;
    kdrtReleaseGeometry(g);
    kdrtReleaseScene(scene);
}

static void test_ids_reuse_the_smallest_freed(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g[4];
    for (int i = 0; i < 4; i++) {
        g[i] = new_spheres(1);
        kdrtAttachGeometry(scene, g[i]);
    }
    kdrtDetachGeometry(scene, 2);
    kdrtDetachGeometry(scene, 1);
    CHECK_EQ_U(kdrtAttachGeometry(scene, g[1]), 1, "the smallest freed ID is given first");
    CHECK_EQ_U(kdrtAttachGeometry(scene, g[2]), 2, "then the next");
    for (int i = 0; i < 4; i++)
        kdrtReleaseGeometry(g[i]);
    kdrtReleaseScene(scene);
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    test_property_and_types();
    test_empty_geometry_commits();
    test_closest_hits_mixed();
    test_masks();
    test_packets();
    test_streams();
    test_instance();
    test_filters_from_callbacks();
    test_boxes_are_read_at_every_commit();
    test_ids_reuse_the_smallest_freed();
    expect_no_error(device, "the whole run");
    kdrtReleaseDevice(device);
    return check_summary();
}
