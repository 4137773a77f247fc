/*
 * api_instances.c: single-level instancing. An instance geometry places a
 * committed scene by a transform (set in each matrix format, or as a
 * quaternion decomposition, and read back in each); a hit through it reports
 * the instanced triangle's IDs, barycentrics and normal in object space and
 * the instance's geometry ID in instID[0], for single rays, packets and
 * streams; occlusion and scene bounds see instances; a filter of the
 * instanced geometry is asked about its hits with the ray in object space
 * and the instance's ID in the hit and the context; misuse is an error.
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

/* The instanced scene: one unit triangle over (0,0)-(1,1) at z = 0. */
static const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
static const unsigned one[3] = {0, 1, 2};
/* The instancing scene's own triangle, at z = 5 over the same square. */
static const float own_corners[9] = {0, 0, 5, 1, 0, 5, 0, 1, 5};

/* Scale by 2, then move by (10, 0, 0), in each matrix format. */
static const float row_major[12] = {2, 0, 0, 10, 0, 2, 0, 0, 0, 0, 2, 0};
static const float column_major[12] = {2, 0, 0, 0, 2, 0, 0, 0, 2, 10, 0, 0};
static const float column_major_4x4[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 0, 0, 1};

/* The geometry ID the instance is attached at, and the filter's record. */
enum { INSTANCE_ID = 3 };
static int calls;
static float seen_org_x;
static unsigned seen_inst_id, seen_context_inst_id;
static int refuse;

static void filter(const struct KDRTFilterFunctionNArguments *args)
{
    float *ray = (float *)args->ray;
    unsigned *hit = (unsigned *)args->hit;
    calls++;
    seen_org_x = ray[0];
    seen_inst_id = hit[7];
    seen_context_inst_id = args->context->instID[0];
    if (refuse)
        args->valid[0] = 0;
}

/* The instanced scene, with a filter on its triangle when `with_filter`. */
static KDRTScene child_scene(int with_filter)
{
    KDRTScene child = kdrtNewScene(device);
    KDRTGeometry triangle = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetSharedGeometryBuffer(triangle, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, corners, 0,
                                3 * sizeof(float), 3);
    kdrtSetSharedGeometryBuffer(triangle, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, one, 0, 3 * sizeof(unsigned),
                                1);
    if (with_filter) {
        kdrtSetGeometryIntersectFilterFunction(triangle, filter);
        kdrtSetGeometryOccludedFilterFunction(triangle, filter);
    }
    kdrtCommitGeometry(triangle);
    kdrtAttachGeometry(child, triangle);
    kdrtReleaseGeometry(triangle);
    kdrtCommitScene(child);
    return child;
}

/* A scene of its own triangle (geometry 0) and an instance of `child` at INSTANCE_ID placed by
 * `xfm` in `format`; the instance geometry is returned in `*instance` (the scene's reference). */
static KDRTScene parent_scene(KDRTScene child, enum KDRTFormat format, const float *xfm, KDRTGeometry *instance)
{
    KDRTScene parent = kdrtNewScene(device);
    KDRTGeometry own = new_triangles(device, own_corners, 3, one, 1);
    kdrtAttachGeometryByID(parent, own, 0);
    kdrtReleaseGeometry(own);
    KDRTGeometry inst = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_INSTANCE);
    kdrtSetGeometryInstancedScene(inst, child);
    kdrtSetGeometryTransform(inst, 0, format, xfm);
    kdrtCommitGeometry(inst);
    kdrtAttachGeometryByID(parent, inst, INSTANCE_ID);
    kdrtReleaseGeometry(inst);
    kdrtCommitScene(parent);
    *instance = inst;
    return parent;
}

/* A ray up +z from z = -1 over world point (x, y) hits the instance at world z = 0 (t = 1). */
static void expect_instance_hit(KDRTScene parent, const char *what)
{
    char label[256];
    struct KDRTRayHit rh = ray_toward(10.5f, 0.5f, -1, 0, 0, 1);
    trace(parent, &rh);
    snprintf(label, sizeof label, "%s: the instanced triangle is hit (geomID in its scene)", what);
    CHECK_EQ_U(rh.hit.geomID, 0, label);
    snprintf(label, sizeof label, "%s: instID[0] is the instance's geometry ID", what);
    CHECK_EQ_U(rh.hit.instID[0], INSTANCE_ID, label);
    snprintf(label, sizeof label, "%s: at t = 1", what);
    CHECK_T(rh.ray.tfar, 1.0f, label);
    snprintf(label, sizeof label, "%s: u and v in object space", what);
    CHECK(fabsf(rh.hit.u - 0.25f) < 1e-6f && fabsf(rh.hit.v - 0.25f) < 1e-6f, label);
    snprintf(label, sizeof label, "%s: Ng in object space, unnormalised", what);
    CHECK(rh.hit.Ng_x == 0 && rh.hit.Ng_y == 0 && fabsf(rh.hit.Ng_z - 1) < 1e-6f, label);
}

static void placing(void)
{
    KDRTScene child = child_scene(0);
    KDRTGeometry instance;
    KDRTScene parent = parent_scene(child, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, row_major, &instance);
    expect_no_error(device, "a scene with an instance");
    expect_instance_hit(parent, "row-major 3x4");

    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    CHECK_EQ_U(trace(parent, &rh), 0, "the scene's own triangle is hit where the instance is not");
    CHECK_EQ_U(rh.hit.instID[0], KDRT_INVALID_GEOMETRY_ID, "with instID[0] invalid");
    CHECK_T(rh.ray.tfar, 6.0f, "at t = 6");
    rh = ray_toward(0.5f, 0.5f, 4, 0, 0, -1);
    CHECK_EQ_U(trace(parent, &rh), KDRT_INVALID_GEOMETRY_ID, "the instanced scene is not at its own place");

    struct KDRTBounds bounds;
    kdrtGetSceneBounds(parent, &bounds);
    CHECK(bounds.lower_x == 0 && bounds.upper_x == 12 && bounds.upper_y == 2 && bounds.upper_z == 5,
          "the scene's bounds hold the placed instance");

    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    struct KDRTRay shadow = ray_toward(10.5f, 0.5f, -1, 0, 0, 1).ray;
    shadow.tfar = 2;
    kdrtOccluded1(parent, &context, &shadow);
    CHECK(shadow.tfar == -INFINITY, "an instance blocks a shadow ray");
    shadow = ray_toward(10.5f, 0.5f, -1, 0, 0, 1).ray;
    shadow.tfar = 0.5f;
    kdrtOccluded1(parent, &context, &shadow);
    CHECK(shadow.tfar == 0.5f, "not beyond tfar");

    /* Packets: each lane's instID as the single ray's. */
    struct KDRTRayHit8 packet;
    memset(&packet, 0, sizeof packet);
    int valid[8] = {-1, -1, -1, -1, 0, 0, 0, 0};
    const float xs[4] = {10.5f, 0.25f, 11.0f, 30.0f};
    for (int i = 0; i < 8; i++) {
        packet.ray.org_x[i] = xs[i % 4];
        packet.ray.org_y[i] = 0.25f;
        packet.ray.org_z[i] = -1;
        packet.ray.dir_z[i] = 1;
        packet.ray.tfar[i] = INFINITY;
        packet.ray.mask[i] = 0xFFFFFFFFu;
        packet.hit.geomID[i] = KDRT_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][i] = 77;
    }
    kdrtIntersect8(valid, parent, &context, &packet);
    CHECK(packet.hit.instID[0][0] == INSTANCE_ID && packet.hit.instID[0][2] == INSTANCE_ID,
          "packet lanes through the instance get its ID");
    CHECK_EQ_U(packet.hit.instID[0][1], KDRT_INVALID_GEOMETRY_ID, "a lane on the scene's own triangle gets none");
    CHECK_EQ_U(packet.hit.instID[0][3], 77, "a lane that misses is untouched");
#ifndef KDRT_TEST_AGAINST_EMBREE
    /* Embree writes the instance stack's ID to the inactive lanes too. */
    CHECK_EQ_U(packet.hit.instID[0][4], 77, "an inactive lane is untouched");
#endif

    struct KDRTRayHit stream[2] = {ray_toward(10.5f, 0.5f, -1, 0, 0, 1), ray_toward(0.25f, 0.25f, -1, 0, 0, 1)};
    kdrtIntersect1M(parent, &context, stream, 2, sizeof stream[0]);
    CHECK(stream[0].hit.instID[0] == INSTANCE_ID && stream[1].hit.instID[0] == KDRT_INVALID_GEOMETRY_ID,
          "a stream's rays get their instID");

    /* Each format reads back what was set. */
    float got[16];
    kdrtGetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, got);
    CHECK(memcmp(got, row_major, sizeof row_major) == 0, "the transform reads back row-major");
    kdrtGetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR, got);
    CHECK(memcmp(got, column_major, sizeof column_major) == 0, "and column-major");
    kdrtGetGeometryTransform(instance, 0.5f, KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR, got);
    CHECK(memcmp(got, column_major_4x4, sizeof column_major_4x4) == 0, "and 4x4 column-major, at any time");

    /* The same place set in the other formats. */
    kdrtSetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR, column_major);
    kdrtCommitGeometry(instance);
    kdrtCommitScene(parent);
    expect_instance_hit(parent, "column-major 3x4");
    kdrtSetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR, column_major_4x4);
    kdrtCommitGeometry(instance);
    kdrtCommitScene(parent);
    expect_instance_hit(parent, "column-major 4x4");

    /* A quaternion decomposition: scale 2, a quarter turn about z (unnormalised), then a move
     * by (11, 0, 0): object (x, y) lands at (11 - 2y, 2x). */
    struct KDRTQuaternionDecomposition qd;
    memset(&qd, 0, sizeof qd);
    qd.scale_x = qd.scale_y = qd.scale_z = 2;
    qd.quaternion_r = qd.quaternion_k = 3;
    qd.translation_x = 11;
    kdrtSetGeometryTransformQuaternion(instance, 0, &qd);
    kdrtCommitGeometry(instance);
    kdrtCommitScene(parent);
    rh = ray_toward(10.5f, 0.5f, -1, 0, 0, 1);
    trace(parent, &rh);
    CHECK_EQ_U(rh.hit.instID[0], INSTANCE_ID, "a quaternion-decomposed instance is hit");
    CHECK(fabsf(rh.hit.u - 0.25f) < 1e-5f && fabsf(rh.hit.v - 0.25f) < 1e-5f, "at the rotated object point");
    kdrtGetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, got);
    CHECK(fabsf(got[0]) < 1e-6f && fabsf(got[1] + 2) < 1e-6f && fabsf(got[3] - 11) < 1e-6f &&
              fabsf(got[4] - 2) < 1e-6f,
          "and reads back as the affine transform it makes");

    kdrtDisableGeometry(instance);
    kdrtCommitScene(parent);
    rh = ray_toward(10.5f, 0.5f, -1, 0, 0, 1);
    CHECK_EQ_U(trace(parent, &rh), KDRT_INVALID_GEOMETRY_ID, "a disabled instance is not hit");
    kdrtReleaseScene(parent);
    kdrtReleaseScene(child);
    expect_no_error(device, "placing instances");
}

static void filters(void)
{
    KDRTScene child = child_scene(1);
    KDRTGeometry instance;
    KDRTScene parent = parent_scene(child, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, row_major, &instance);
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    calls = 0;
    refuse = 0;
    struct KDRTRayHit rh = ray_toward(10.5f, 0.5f, -1, 0, 0, 1);
    kdrtIntersect1(parent, &context, &rh);
    CHECK(calls >= 1, "the instanced geometry's filter is asked about its hit");
    CHECK_NEAR(seen_org_x, 0.25f, 1e-6, "with the ray in object space");
    CHECK_EQ_U(seen_inst_id, INSTANCE_ID, "the instance's ID in the hit");
    CHECK_EQ_U(seen_context_inst_id, INSTANCE_ID, "and in the context");
    CHECK_EQ_U(context.instID[0], KDRT_INVALID_GEOMETRY_ID, "the context's instID is reset after the query");
    CHECK_EQ_U(rh.hit.instID[0], INSTANCE_ID, "a kept hit is reported");

    refuse = 1;
    rh = ray_toward(10.5f, 0.5f, -1, 0, 0, 1);
    kdrtIntersect1(parent, &context, &rh);
    CHECK_EQ_U(rh.hit.geomID, KDRT_INVALID_GEOMETRY_ID, "a refused hit through an instance is passed over");
    struct KDRTRay shadow = ray_toward(10.5f, 0.5f, -1, 0, 0, 1).ray;
    kdrtOccluded1(parent, &context, &shadow);
    CHECK(shadow.tfar != -INFINITY, "and blocks no shadow ray");
    kdrtReleaseScene(parent);
    kdrtReleaseScene(child);
    expect_no_error(device, "filters through instances");
}

static void misuse(void)
{
    KDRTGeometry triangle = new_triangles(device, corners, 3, one, 1);
    kdrtSetGeometryTransform(triangle, 0, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, row_major);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "instance", "a triangle geometry takes no transform");
    KDRTGeometry instance = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_INSTANCE);
    kdrtSetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3, row_major);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "format", "FLOAT3 is no transform format");
    kdrtSetGeometryTransform(instance, 1, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, row_major);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "time", "time step 1 of a geometry of one");
    float got[12];
    kdrtGetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, got);
    CHECK(got[0] == 1 && got[5] == 1 && got[10] == 1 && got[3] == 0, "a new instance has the identity transform");
    kdrtReleaseGeometry(instance);
    kdrtReleaseGeometry(triangle);
#ifndef KDRT_TEST_AGAINST_EMBREE
    /* Embree checks no handle here and would crash. */
    instance = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_INSTANCE);
    kdrtSetGeometryInstancedScene(instance, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "scene", "a NULL instanced scene");
    kdrtSetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "xfm", "a NULL transform");
    kdrtGetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_ROW_MAJOR, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "xfm", "a NULL transform to write");
    kdrtSetGeometryTransformQuaternion(instance, 0, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "qd", "a NULL quaternion decomposition");
    kdrtSetSharedGeometryBuffer(instance, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, corners, 0,
                                3 * sizeof(float), 3);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "instance", "an instance takes no buffers");

    /* An instance of no scene is left out of a commit, with an error; the rest is built. */
    kdrtCommitGeometry(instance);
    KDRTScene parent = kdrtNewScene(device);
    kdrtAttachGeometry(parent, instance);
    KDRTGeometry own = new_triangles(device, own_corners, 3, one, 1);
    kdrtAttachGeometry(parent, own);
    kdrtReleaseGeometry(own);
    kdrtCommitScene(parent);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "instances", "an instance of no scene");
    CHECK_EQ_U(hit_id(parent, 0.25f, 0.25f, -1, 0, 0, 1), 1, "the scene's own triangle is still built");

    /* A second level of instancing is refused, and the scene keeps its previous commit. */
    KDRTScene middle = kdrtNewScene(device);
    KDRTScene child = child_scene(0);
    KDRTGeometry inner = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_INSTANCE);
    kdrtSetGeometryInstancedScene(inner, child);
    kdrtCommitGeometry(inner);
    kdrtAttachGeometry(middle, inner);
    kdrtReleaseGeometry(inner);
    kdrtCommitScene(middle);
    kdrtSetGeometryInstancedScene(instance, middle);
    kdrtCommitGeometry(instance);
    kdrtCommitScene(parent);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "instancing", "two levels of instancing");
    CHECK_EQ_U(hit_id(parent, 0.25f, 0.25f, -1, 0, 0, 1), 1, "the previous commit stays in place");
    kdrtReleaseGeometry(instance);
    kdrtReleaseScene(parent);
    kdrtReleaseScene(middle);
    kdrtReleaseScene(child);
#endif
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    placing();
    filters();
    misuse();
    kdrtReleaseDevice(device);
    return check_summary();
}
