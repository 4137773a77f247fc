/*
 * api_objects_streams.c: buffer objects, vertex attributes and
 * interpolation, ray streams in every layout, the progress monitor, and the
 * scene's device and linear bounds.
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

/* Two triangles side by side in z = 0: (0,0) (1,0) (0,1) and (1,0) (2,0) (1,1). */
static const float corners[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0};
static const unsigned triangles[6] = {0, 1, 2, 3, 4, 5};
/* Per vertex two values, for interpolation. */
static const float colours[12] = {1, 10, 2, 20, 3, 30, 4, 40, 5, 50, 6, 60};
/* Rays down +z through these points: the first two hit triangle 0, the third triangle 1, the last misses. */
static const float xs[4] = {0.25f, 0.5f, 1.25f, 3.0f};
static const float ys[4] = {0.25f, 0.125f, 0.25f, 0.5f};

/* A committed geometry over buffer objects holding `corners`, `triangles` and `colours`. */
static KDRTGeometry objects_geometry(void)
{
    KDRTBuffer vertices = kdrtNewBuffer(device, sizeof corners);
    KDRTBuffer indices = kdrtNewSharedBuffer(device, (void *)triangles, sizeof triangles);
    CHECK(vertices != NULL && indices != NULL, "buffer objects are made");
    memcpy(kdrtGetBufferData(vertices), corners, sizeof corners);
    CHECK(kdrtGetBufferData(indices) == (void *)triangles, "a shared buffer's data is the user's pointer");
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, vertices, 0, 3 * sizeof(float), 6);
    kdrtSetGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, indices, 0, 3 * sizeof(unsigned), 2);
    kdrtSetGeometryVertexAttributeCount(geometry, 1);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0, KDRT_FORMAT_FLOAT2, colours, 0,
                                2 * sizeof(float), 6);
    kdrtSetGeometryTimeStepCount(geometry, 1);
    /* The geometry holds the buffers: the caller's references can go. */
    kdrtReleaseBuffer(vertices);
    kdrtReleaseBuffer(indices);
    kdrtCommitGeometry(geometry);
    expect_no_error(device, "a geometry over buffer objects with a vertex attribute");
    return geometry;
}

static void buffer_objects_and_interpolation(KDRTScene scene, KDRTGeometry geometry)
{
    struct KDRTRayHit rh = ray_toward(0.25f, 0.5f, -1, 0, 0, 1);
    CHECK_EQ_U(trace(scene, &rh), 0, "a geometry over buffer objects is hit");
    CHECK_EQ_U(rh.hit.primID, 0, "on triangle 0");
    CHECK(kdrtGetGeometryThreadSafe(scene, 0) == geometry, "kdrtGetGeometryThreadSafe finds it");

    float p[2], dpdu[2], dpdv[2];
    struct KDRTInterpolateArguments args;
    memset(&args, 0, sizeof args);
    args.geometry = geometry;
    args.primID = rh.hit.primID;
    args.u = rh.hit.u;
    args.v = rh.hit.v;
    args.bufferType = KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE;
    args.bufferSlot = 0;
    args.P = p;
    args.dPdu = dpdu;
    args.dPdv = dpdv;
    args.valueCount = 2;
    kdrtInterpolate(&args);
    float w = 1.0f - rh.hit.u - rh.hit.v;
    CHECK_NEAR(p[0], w * 1 + rh.hit.u * 2 + rh.hit.v * 3, 1e-5, "the attribute interpolates at the hit");
    CHECK_NEAR(p[1], w * 10 + rh.hit.u * 20 + rh.hit.v * 30, 1e-4, "in each component");
    CHECK_NEAR(dpdu[0], 1, 1e-6, "dP/du is the second vertex's value less the first's");
    CHECK_NEAR(dpdv[1], 20, 1e-5, "dP/dv the third's less the first's");

    float position[3];
    args.bufferType = KDRT_BUFFER_TYPE_VERTEX;
    args.P = position;
    args.dPdu = args.dPdv = NULL;
    args.valueCount = 3;
    kdrtInterpolate(&args);
    CHECK_NEAR(position[0], 0.25, 1e-6, "the vertex buffer interpolates to the hit point (x)");
    CHECK_NEAR(position[1], 0.5, 1e-6, "(y)");

    unsigned prims[2] = {0, 1};
    float us[2] = {0.5f, 0}, vs[2] = {0, 1};
    float values[4];
    struct KDRTInterpolateNArguments n;
    memset(&n, 0, sizeof n);
    n.geometry = geometry;
    n.primIDs = prims;
    n.u = us;
    n.v = vs;
    n.N = 2;
    n.bufferType = KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE;
    n.P = values;
    n.valueCount = 2;
    kdrtInterpolateN(&n);
    CHECK_NEAR(values[0], 1.5, 1e-6, "interpolateN: location 0, value 0 at index 0");
    CHECK_NEAR(values[1], 6, 1e-6, "location 1, value 0 at index 1 (the third vertex of triangle 1)");
    CHECK_NEAR(values[2], 15, 1e-5, "location 0, value 1 at index N");
    CHECK_NEAR(values[3], 60, 1e-5, "location 1, value 1 at index N + 1");
    expect_no_error(device, "interpolation");
}

/* The expected primID of ray i (RTC_INVALID_GEOMETRY_ID on a miss). */
static unsigned expected_prim(int i)
{
    return i < 2 ? 0 : i == 2 ? 1 : KDRT_INVALID_GEOMETRY_ID;
}

static void streams(KDRTScene scene)
{
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);

    struct KDRTRayHit rays[4];
    struct KDRTRayHit *pointers[4];
    for (int i = 0; i < 4; i++) {
        rays[i] = ray_toward(xs[i], ys[i], -1, 0, 0, 1);
        pointers[i] = &rays[i];
    }
    kdrtIntersect1M(scene, &context, rays, 4, sizeof(struct KDRTRayHit));
    for (int i = 0; i < 4; i++) {
        CHECK_EQ_U(rays[i].hit.primID, expected_prim(i), "kdrtIntersect1M finds each ray's triangle");
        if (i < 3)
            CHECK_NEAR(rays[i].ray.tfar, 1, 1e-6, "at t = 1");
    }

    for (int i = 0; i < 4; i++)
        rays[i] = ray_toward(xs[i], ys[i], -1, 0, 0, 1);
    kdrtIntersect1Mp(scene, &context, pointers, 4);
    for (int i = 0; i < 4; i++)
        CHECK_EQ_U(rays[i].hit.primID, expected_prim(i), "kdrtIntersect1Mp too");

    struct KDRTRay occluded[4];
    for (int i = 0; i < 4; i++)
        occluded[i] = ray_toward(xs[i], ys[i], -1, 0, 0, 1).ray;
    kdrtOccluded1M(scene, &context, occluded, 4, sizeof(struct KDRTRay));
    for (int i = 0; i < 4; i++)
        CHECK((occluded[i].tfar == -INFINITY) == (i < 3), "kdrtOccluded1M sets tfar = -inf for the blocked rays only");

    /* Two packets of 4 rays in SOA layout (RTCRayHitN), 20 values of 4 lanes each. */
    float soa[2][20 * 4];
    memset(soa, 0, sizeof soa);
    for (int m = 0; m < 2; m++) {
        for (int i = 0; i < 4; i++) {
            int ray = (i + m) % 4;
            float *p = soa[m];
            p[0 * 4 + i] = xs[ray];
            p[1 * 4 + i] = ys[ray];
            p[2 * 4 + i] = -1;
            p[3 * 4 + i] = 0;
            p[6 * 4 + i] = 1;
            p[8 * 4 + i] = INFINITY;
            unsigned all = 0xFFFFFFFFu, none = KDRT_INVALID_GEOMETRY_ID;
            memcpy(&p[9 * 4 + i], &all, 4);
            memcpy(&p[18 * 4 + i], &none, 4);
        }
    }
    kdrtIntersectNM(scene, &context, (struct KDRTRayHitN *)soa, 4, 2, sizeof soa[0]);
    for (int m = 0; m < 2; m++) {
        for (int i = 0; i < 4; i++) {
            unsigned prim, geom;
            memcpy(&prim, &soa[m][17 * 4 + i], 4);
            memcpy(&geom, &soa[m][18 * 4 + i], 4);
            unsigned want = expected_prim((i + m) % 4);
            CHECK_EQ_U(geom, want == KDRT_INVALID_GEOMETRY_ID ? want : 0, "kdrtIntersectNM: the geometry of each lane");
            if (want != KDRT_INVALID_GEOMETRY_ID)
                CHECK_EQ_U(prim, want, "and its triangle");
        }
    }

    float ox[4], oy[4], oz[4], tn[4], dx[4], dy[4], dz[4], tm[4], tf[4];
    unsigned mask[4], id[4], flags[4];
    float ngx[4], ngy[4], ngz[4], u[4], v[4];
    unsigned prim[4], geom[4], inst[4];
    for (int i = 0; i < 4; i++) {
        ox[i] = xs[i];
        oy[i] = ys[i];
        oz[i] = -1;
        tn[i] = 0;
        dx[i] = dy[i] = 0;
        dz[i] = 1;
        tm[i] = 0;
        tf[i] = INFINITY;
        mask[i] = 0xFFFFFFFFu;
        id[i] = flags[i] = 0;
        geom[i] = prim[i] = inst[i] = KDRT_INVALID_GEOMETRY_ID;
    }
    struct KDRTRayHitNp np;
    np.ray.org_x = ox;
    np.ray.org_y = oy;
    np.ray.org_z = oz;
    np.ray.tnear = tn;
    np.ray.dir_x = dx;
    np.ray.dir_y = dy;
    np.ray.dir_z = dz;
    np.ray.time = tm;
    np.ray.tfar = tf;
    np.ray.mask = mask;
    np.ray.id = id;
    np.ray.flags = flags;
    np.hit.Ng_x = ngx;
    np.hit.Ng_y = ngy;
    np.hit.Ng_z = ngz;
    np.hit.u = u;
    np.hit.v = v;
    np.hit.primID = prim;
    np.hit.geomID = geom;
    np.hit.instID[0] = inst;
    kdrtIntersectNp(scene, &context, &np, 4);
    for (int i = 0; i < 4; i++)
        CHECK_EQ_U(prim[i], expected_prim(i), "kdrtIntersectNp finds each ray's triangle");
    expect_no_error(device, "streams");
}

static int calls;
static bool refuse(void *ptr, double n)
{
    (void)ptr;
    (void)n;
    calls++;
    return false;
}

static bool accept(void *ptr, double n)
{
    (void)n;
    *(int *)ptr += 1;
    return true;
}

static void monitors_device_and_bounds(KDRTScene scene)
{
    KDRTDevice got = kdrtGetSceneDevice(scene);
    CHECK(got == device, "kdrtGetSceneDevice returns the scene's device");
    kdrtReleaseDevice(got);

    struct KDRTBounds b;
    struct KDRTLinearBounds lb;
    kdrtGetSceneBounds(scene, &b);
    kdrtGetSceneLinearBounds(scene, &lb);
    CHECK(lb.bounds0.lower_x == b.lower_x && lb.bounds0.upper_x == b.upper_x && lb.bounds1.upper_y == b.upper_y,
          "with one time step the linear bounds are the bounds, at both ends");

    /* A commit with something to build: Embree skips a scene that did not change. */
    KDRTGeometry geometry = kdrtGetGeometry(scene, 0);
    kdrtSetSceneProgressMonitorFunction(scene, refuse, NULL);
    kdrtCommitGeometry(geometry);
    kdrtCommitScene(scene);
    CHECK(calls > 0, "the progress monitor is called during a commit");
    expect_error(device, &log_, KDRT_ERROR_CANCELLED, "progress", "a commit the monitor cancels");
#ifndef KDRT_TEST_AGAINST_EMBREE
    /* kdrt keeps the previous commit for queries; Embree leaves the scene to be committed again. */
    CHECK_EQ_U(hit_id(scene, 0.25f, 0.25f, -1, 0, 0, 1), 0, "queries see the previous commit after a cancelled one");
#endif
    int accepted = 0;
    kdrtSetSceneProgressMonitorFunction(scene, accept, &accepted);
    kdrtCommitGeometry(geometry);
    kdrtCommitScene(scene);
    expect_no_error(device, "a commit the monitor lets finish");
    CHECK(accepted > 0, "the monitor gets its user pointer");
    CHECK_EQ_U(hit_id(scene, 0.25f, 0.25f, -1, 0, 0, 1), 0, "a commit after a cancelled one works");
    kdrtSetSceneProgressMonitorFunction(scene, NULL, NULL);
}

static long long monitored;
static int refuse_memory;
static bool memory_monitor(void *ptr, ssize_t bytes, bool post)
{
    (void)ptr;
    if (bytes > 0 && !post && refuse_memory)
        return false;
    monitored += bytes;
    return true;
}

static void memory_monitors(void)
{
    kdrtSetDeviceMemoryMonitorFunction(device, memory_monitor, NULL);
    long long before = monitored;
    KDRTBuffer buffer = kdrtNewBuffer(device, 4096);
    CHECK(buffer != NULL, "a buffer the monitor grants is made");
    CHECK(monitored - before >= 4096, "the monitor is told of its bytes");
    kdrtReleaseBuffer(buffer);
    CHECK(monitored == before, "and of their release");

    refuse_memory = 1;
    CHECK(kdrtNewBuffer(device, 4096) == NULL, "a buffer the monitor refuses is not made");
    expect_error(device, &log_, KDRT_ERROR_OUT_OF_MEMORY, "memory", "a refused buffer");

    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry geometry = new_triangles(device, corners, 6, triangles, 2);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);
    expect_error(device, &log_, KDRT_ERROR_OUT_OF_MEMORY, "memory", "a commit the monitor refuses");
    refuse_memory = 0;
    kdrtCommitScene(scene);
    expect_no_error(device, "a commit after the monitor grants again");
    CHECK_EQ_U(hit_id(scene, 0.25f, 0.25f, -1, 0, 0, 1), 0, "and it is traced");
    kdrtReleaseScene(scene);
    kdrtSetDeviceMemoryMonitorFunction(device, NULL, NULL);
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    KDRTGeometry geometry = objects_geometry();
    KDRTScene scene = kdrtNewScene(device);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);
    buffer_objects_and_interpolation(scene, geometry);
    streams(scene);
    monitors_device_and_bounds(scene);
    kdrtReleaseScene(scene);
    memory_monitors();
    kdrtReleaseDevice(device);
    return check_summary();
}
