/*
 * api_filters.c: intersection and occlusion filter functions, per geometry
 * and through the context, for single rays, packets and streams: a refused
 * hit is passed over and the query goes on; the filter sees the hit, the ray
 * with tfar at the hit, and the geometry's user pointer.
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

/* Two unit triangles over (0,0)-(1,1), the first at z = 0, the second at z = 1: a ray up +z
 * from z = -1 meets the first at t = 1, the second at t = 2. */
static const float near_corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
static const float far_corners[9] = {0, 0, 1, 1, 0, 1, 0, 1, 1};
static const unsigned one[3] = {0, 1, 2};

/* Component `c` of ray `i` of an RTCRayN of N rays, and of an RTCHitN. */
static float *ray_float(struct KDRTRayN *ray, unsigned n, unsigned c, unsigned i)
{
    return &((float *)ray)[c * n + i];
}
static unsigned *hit_uint(struct KDRTHitN *hit, unsigned n, unsigned c, unsigned i)
{
    return &((unsigned *)hit)[c * n + i];
}
enum { RAY_TFAR = 8, HIT_GEOM_ID = 6 };

static int calls;
static float seen_tfar;
static void *seen_user;
static unsigned refuse_geometry = KDRT_INVALID_GEOMETRY_ID;

/* Refuses every hit on geometry `refuse_geometry`; records what it saw. */
static void filter(const struct KDRTFilterFunctionNArguments *args)
{
    for (unsigned i = 0; i < args->N; i++) {
        if (args->valid[i] == 0)
            continue;
        calls++;
        seen_tfar = *ray_float(args->ray, args->N, RAY_TFAR, i);
        seen_user = args->geometryUserPtr;
        if (*hit_uint(args->hit, args->N, HIT_GEOM_ID, i) == refuse_geometry)
            args->valid[i] = 0;
    }
}

static int tag;

static KDRTScene two_layers(enum KDRTSceneFlags flags, int with_filters)
{
    KDRTScene scene = kdrtNewScene(device);
    kdrtSetSceneFlags(scene, flags);
    KDRTGeometry near = new_triangles(device, near_corners, 3, one, 1);
    KDRTGeometry far = new_triangles(device, far_corners, 3, one, 1);
    kdrtSetGeometryUserData(near, &tag);
    if (with_filters) {
        kdrtSetGeometryIntersectFilterFunction(near, filter);
        kdrtSetGeometryOccludedFilterFunction(near, filter);
    }
    kdrtCommitGeometry(near);
    kdrtCommitGeometry(far);
    kdrtAttachGeometryByID(scene, near, 0);
    kdrtAttachGeometryByID(scene, far, 1);
    kdrtReleaseGeometry(near);
    kdrtReleaseGeometry(far);
    kdrtCommitScene(scene);
    expect_no_error(device, "a scene of two layers");
    return scene;
}

static void geometry_filters(void)
{
    KDRTScene scene = two_layers(KDRT_SCENE_FLAG_NONE, 1);
    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    refuse_geometry = KDRT_INVALID_GEOMETRY_ID;
    calls = 0;
    CHECK_EQ_U(trace(scene, &rh), 0, "a filter that keeps the hit: the near layer");
    CHECK(calls >= 1, "the filter is called");
    CHECK_NEAR(seen_tfar, 1, 1e-6, "with the ray's tfar at the hit");
    CHECK(seen_user == &tag, "and the geometry's user pointer");

    refuse_geometry = 0;
    rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    CHECK_EQ_U(trace(scene, &rh), 1, "a refused hit is passed over: the far layer is hit");
    CHECK_NEAR(rh.ray.tfar, 2, 1e-6, "at t = 2");

    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    struct KDRTRay shadow = ray_toward(0.25f, 0.25f, -1, 0, 0, 1).ray;
    shadow.tfar = 1.5f;
    kdrtOccluded1(scene, &context, &shadow);
    CHECK(shadow.tfar != -INFINITY, "an occlusion filter refusing the only blocker: not occluded");
    shadow.tfar = 3.0f;
    kdrtOccluded1(scene, &context, &shadow);
    CHECK(shadow.tfar == -INFINITY, "with the far layer in range: occluded");

    /* Packets: each active lane as a single ray would be. */
    struct KDRTRayHit4 packet;
    memset(&packet, 0, sizeof packet);
    int valid[4] = {-1, -1, 0, -1};
    for (int i = 0; i < 4; i++) {
        packet.ray.org_x[i] = 0.1f + 0.1f * (float)i;
        packet.ray.org_y[i] = 0.2f;
        packet.ray.org_z[i] = -1;
        packet.ray.dir_z[i] = 1;
        packet.ray.tfar[i] = INFINITY;
        packet.ray.mask[i] = 0xFFFFFFFFu;
        packet.hit.geomID[i] = KDRT_INVALID_GEOMETRY_ID;
    }
    kdrtIntersect4(valid, scene, &context, &packet);
    CHECK_EQ_U(packet.hit.geomID[0], 1, "a packet lane passes over the refused hit");
    CHECK_EQ_U(packet.hit.geomID[3], 1, "every active lane");
    CHECK_EQ_U(packet.hit.geomID[2], KDRT_INVALID_GEOMETRY_ID, "an inactive lane is untouched");

    /* Streams. */
    struct KDRTRayHit stream[2] = {ray_toward(0.25f, 0.25f, -1, 0, 0, 1), ray_toward(0.5f, 0.25f, -1, 0, 0, 1)};
    kdrtIntersect1M(scene, &context, stream, 2, sizeof stream[0]);
    CHECK_EQ_U(stream[0].hit.geomID, 1, "a stream's rays pass over refused hits too");
    CHECK_EQ_U(stream[1].hit.geomID, 1, "each of them");

    kdrtSetGeometryIntersectFilterFunction(kdrtGetGeometry(scene, 0), NULL);
    kdrtCommitGeometry(kdrtGetGeometry(scene, 0));
    kdrtCommitScene(scene);
    rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    CHECK_EQ_U(trace(scene, &rh), 0, "with the filter removed (and committed), the near layer is hit again");
    kdrtReleaseScene(scene);
    expect_no_error(device, "geometry filters");
}

static void context_filters(void)
{
    KDRTScene scene = two_layers(KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION, 0);
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    context.filter = filter;
    refuse_geometry = 0;
    calls = 0;
    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, 1, "the context's filter refuses the near layer");
    CHECK(calls >= 2, "it is asked about both layers");

    kdrtInitIntersectContext(&context);
    rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    kdrtIntersect1(scene, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, 0, "a context without a filter finds the near layer");
    kdrtReleaseScene(scene);
    expect_no_error(device, "context filters");
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    geometry_filters();
    context_filters();
    kdrtReleaseDevice(device);
    return check_summary();
}
