/*
 * api_scene.c: scenes and geometries: reference counts, geometry IDs,
 * attach by ID, look-up, enable/disable, masks, user data, scene bounds,
 * and the misuse Embree answers with an error code.
 *
 * Everything outside the #ifndef KDRT_TEST_AGAINST_EMBREE block is Embree 3's
 * own behaviour: compiled with -DKDRT_TEST_AGAINST_EMBREE it runs against
 * Embree through the shim. The block holds what kdrt does differently:
 * it refuses non-triangle geometry types.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include "check.h"

/* A unit right triangle in the plane z = z0, shifted by x0 along x. */
#define TRIANGLE_AT(x0, z0) {(x0), 0, (z0), (x0) + 1, 0, (z0), (x0), 1, (z0)}

static const float tri_a[] = TRIANGLE_AT(0, 0);
static const float tri_b[] = TRIANGLE_AT(10, 0);
static const float tri_c[] = TRIANGLE_AT(20, 0);
static const float tri_d[] = TRIANGLE_AT(30, 0);
static const unsigned one_triangle[] = {0, 1, 2};

static KDRTDevice device;
static struct error_log log_;

/* The geometry ID a ray down +z through (x, 0.25) hits. */
static unsigned hit_at(KDRTScene scene, float x)
{
    return hit_id(scene, x, 0.25f, -1, 0, 0, 1);
}

static KDRTGeometry triangle(const float *vertices)
{
    return new_triangles(device, vertices, 3, one_triangle, 1);
}

static void reference_counts(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry geometry = triangle(tri_a);
    kdrtRetainGeometry(geometry);
    kdrtReleaseGeometry(geometry);
    unsigned id = kdrtAttachGeometry(scene, geometry);
    CHECK(kdrtGetGeometry(scene, id) == geometry, "kdrtGetGeometry returns the attached handle");

    /* The scene holds its geometries. */
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 0.25f), id, "a geometry released after attaching is still hit");
    CHECK(kdrtGetGeometry(scene, id) == geometry, "and kdrtGetGeometry still returns it");

    /* A retained scene survives one release. */
    kdrtRetainScene(scene);
    kdrtReleaseScene(scene);
    CHECK_EQ_U(hit_at(scene, 0.25f), id, "retain + release leaves the scene usable");

    /* One geometry in two scenes. */
    KDRTScene second = kdrtNewScene(device);
    kdrtAttachGeometry(second, kdrtGetGeometry(scene, id));
    kdrtCommitScene(second);
    kdrtReleaseScene(scene);
    CHECK_EQ_U(hit_at(second, 0.25f), 0, "a geometry shared by two scenes outlives the first");
    kdrtReleaseScene(second);
    expect_no_error(device, "reference counting");
}

static void geometry_ids(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g[6];
    unsigned id[6];
    const float *where[4] = {tri_a, tri_b, tri_c, tri_d};
    for (int i = 0; i < 4; i++)
        g[i] = triangle(where[i]);
    for (int i = 0; i < 3; i++)
        id[i] = kdrtAttachGeometry(scene, g[i]);
    CHECK(id[0] == 0 && id[1] == 1 && id[2] == 2, "IDs are assigned 0, 1, 2 in attach order");
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 0.25f), 0, "the ray hits geomID 0 where geometry 0 lies");
    CHECK_EQ_U(hit_at(scene, 10.25f), 1, "geomID 1 where geometry 1 lies");
    CHECK_EQ_U(hit_at(scene, 20.25f), 2, "geomID 2 where geometry 2 lies");

    kdrtDetachGeometry(scene, 1);
    CHECK(kdrtGetGeometry(scene, 1) == NULL, "a detached ID looks up NULL");
    kdrtGetDeviceError(device); /* Embree sets no error there; kdrt may */
    error_log_reset(&log_);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 10.25f), KDRT_INVALID_GEOMETRY_ID, "a detached geometry is gone after commit");
    CHECK_EQ_U(hit_at(scene, 20.25f), 2, "the others keep their IDs");

    id[3] = kdrtAttachGeometry(scene, g[3]);
    CHECK_EQ_U(id[3], 1, "the next attach reuses the detached ID");
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 30.25f), 1, "and the ray reports that ID");

    /* Two freed IDs come back, in whatever order. */
    kdrtDetachGeometry(scene, 0);
    kdrtDetachGeometry(scene, 2);
    g[4] = triangle(tri_a);
    g[5] = triangle(tri_c);
    id[4] = kdrtAttachGeometry(scene, g[4]);
    id[5] = kdrtAttachGeometry(scene, g[5]);
    CHECK((id[4] == 0 && id[5] == 2) || (id[4] == 2 && id[5] == 0), "two detached IDs, 0 and 2, are reused");
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 0.25f), id[4], "reattached geometries report their new IDs");
    CHECK_EQ_U(hit_at(scene, 20.25f), id[5], "both of them");
    expect_no_error(device, "attach, detach, reuse");

    for (int i = 0; i < 6; i++)
        kdrtReleaseGeometry(g[i]);
    kdrtReleaseScene(scene);
}

static void attach_by_id(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry a = triangle(tri_a);
    KDRTGeometry b = triangle(tri_b);
    kdrtAttachGeometryByID(scene, a, 5);
    kdrtAttachGeometryByID(scene, b, 2);
    expect_no_error(device, "attach by IDs 5 and 2");
    CHECK(kdrtGetGeometry(scene, 5) == a, "kdrtGetGeometry finds the geometry given ID 5");
    CHECK(kdrtGetGeometry(scene, 2) == b, "and the one given ID 2");
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 0.25f), 5, "a hit reports the user-given ID 5");
    CHECK_EQ_U(hit_at(scene, 10.25f), 2, "and 2");

    KDRTGeometry c = triangle(tri_c);
    kdrtAttachGeometryByID(scene, c, 5);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "geomID", "attach by an ID in use");
    CHECK(kdrtGetGeometry(scene, 5) == a, "the ID keeps its first geometry");

    kdrtReleaseGeometry(a);
    kdrtReleaseGeometry(b);
    kdrtReleaseGeometry(c);
    kdrtReleaseScene(scene);
}

static void enable_disable(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry a = triangle(tri_a);
    KDRTGeometry b = triangle(tri_b);
    kdrtAttachGeometry(scene, a);
    kdrtAttachGeometry(scene, b);
    kdrtCommitScene(scene);
    kdrtDisableGeometry(a);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 0.25f), KDRT_INVALID_GEOMETRY_ID, "a disabled geometry vanishes at the next commit");
    CHECK_EQ_U(hit_at(scene, 10.25f), 1, "the enabled one stays");
    kdrtEnableGeometry(a);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_at(scene, 0.25f), 0, "enabled again, it is back after the next commit");

    /* A geometry disabled before its first commit is never there. */
    KDRTScene fresh = kdrtNewScene(device);
    kdrtDisableGeometry(b);
    kdrtAttachGeometry(fresh, b);
    kdrtCommitScene(fresh);
    CHECK_EQ_U(hit_at(fresh, 10.25f), KDRT_INVALID_GEOMETRY_ID, "a geometry disabled before commit is not hit");
    expect_no_error(device, "enable, disable");

    kdrtReleaseGeometry(a);
    kdrtReleaseGeometry(b);
    kdrtReleaseScene(fresh);
    kdrtReleaseScene(scene);
}

static void masks(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry a = triangle(tri_a);
    kdrtAttachGeometry(scene, a);
    kdrtCommitScene(scene);

    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    rh.ray.mask = 0x80000000u;
    CHECK_EQ_U(trace(scene, &rh), 0, "the default geometry mask has the top bit set");
    rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    rh.ray.mask = 0x00000001u;
    CHECK_EQ_U(trace(scene, &rh), 0, "and the bottom bit: all ones");

    kdrtSetGeometryMask(a, 0x6u);
    kdrtCommitGeometry(a);
    kdrtCommitScene(scene);
    rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    rh.ray.mask = 0x9u;
    CHECK_EQ_U(trace(scene, &rh), KDRT_INVALID_GEOMETRY_ID, "ray mask 0x9 & geometry mask 0x6 == 0 misses");
    rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    rh.ray.mask = 0x4u;
    CHECK_EQ_U(trace(scene, &rh), 0, "ray mask 0x4 & geometry mask 0x6 != 0 hits");
    rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    rh.ray.mask = 0;
    CHECK_EQ_U(trace(scene, &rh), KDRT_INVALID_GEOMETRY_ID, "ray mask 0 misses");
    expect_no_error(device, "masks");

    kdrtReleaseGeometry(a);
    kdrtReleaseScene(scene);
}

static void user_data(void)
{
    static int payload;
    KDRTGeometry a = triangle(tri_a);
    CHECK(kdrtGetGeometryUserData(a) == NULL, "user data starts NULL");
    kdrtSetGeometryUserData(a, &payload);
    CHECK(kdrtGetGeometryUserData(a) == &payload, "user data reads back the pointer set");
    kdrtSetGeometryUserData(a, NULL);
    CHECK(kdrtGetGeometryUserData(a) == NULL, "user data can be reset to NULL");
    expect_no_error(device, "user data");
    kdrtReleaseGeometry(a);
}

static void scene_bounds(void)
{
    struct KDRTBounds b;
    KDRTScene empty = kdrtNewScene(device);
    kdrtCommitScene(empty);
    kdrtGetSceneBounds(empty, &b);
    CHECK(b.lower_x == INFINITY && b.lower_y == INFINITY && b.lower_z == INFINITY, "empty scene: lower = +inf");
    CHECK(b.upper_x == -INFINITY && b.upper_y == -INFINITY && b.upper_z == -INFINITY, "empty scene: upper = -inf");
    CHECK_EQ_U(hit_id(empty, 0, 0, -1, 0, 0, 1), KDRT_INVALID_GEOMETRY_ID, "an empty scene misses a ray down z");
    CHECK_EQ_U(hit_id(empty, 0, 0, 0, 1, 1, 1), KDRT_INVALID_GEOMETRY_ID, "and a diagonal one");
    kdrtReleaseScene(empty);

    static const float far[] = {-2, 3, -4, 5, -6, 7, 1, 1, 1};
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry a = triangle(tri_a);
    KDRTGeometry f = triangle(far);
    kdrtAttachGeometry(scene, a);
    kdrtAttachGeometry(scene, f);
    kdrtReleaseGeometry(a);
    kdrtReleaseGeometry(f);
    kdrtCommitScene(scene);
    kdrtGetSceneBounds(scene, &b);
    CHECK(b.lower_x == -2 && b.lower_y == -6 && b.lower_z == -4, "bounds: lower is the vertices' minimum");
    CHECK(b.upper_x == 5 && b.upper_y == 3 && b.upper_z == 7, "bounds: upper is the vertices' maximum");
    expect_no_error(device, "scene bounds");
    kdrtReleaseScene(scene);
}

/* Misuse that Embree answers with an error code (never an abort). */
static void misuse(void)
{
    struct KDRTBounds b;
    KDRTScene scene = kdrtNewScene(device);
    kdrtGetSceneBounds(scene, &b);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "scene", "bounds of a scene never committed");

    KDRTGeometry uncommitted = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetSharedGeometryBuffer(uncommitted, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, tri_a, 0,
                                3 * sizeof(float), 3);
    kdrtSetSharedGeometryBuffer(uncommitted, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, one_triangle, 0,
                                3 * sizeof(unsigned), 1);
    kdrtAttachGeometry(scene, uncommitted);
    kdrtCommitScene(scene);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "geometry",
                 "commit a scene holding a geometry never committed");
    kdrtReleaseGeometry(uncommitted);
    kdrtReleaseScene(scene);

    /* A scene takes only geometries of its own device. */
    KDRTDevice other = kdrtNewDevice(NULL);
    KDRTGeometry foreign = new_triangles(other, tri_a, 3, one_triangle, 1);
    scene = kdrtNewScene(device);
    CHECK_EQ_U(kdrtAttachGeometry(scene, foreign), KDRT_INVALID_GEOMETRY_ID,
               "attaching another device's geometry returns KDRT_INVALID_GEOMETRY_ID");
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "geometry", "attach another device's geometry");
    kdrtAttachGeometryByID(scene, foreign, 3);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "geometry", "attach another device's geometry by ID");
    CHECK_EQ_U(kdrtGetDeviceError(other), KDRT_ERROR_NONE, "the geometry's device is not blamed");
    kdrtReleaseGeometry(foreign);
    kdrtReleaseDevice(other);

    /* Detaching twice. */
    KDRTGeometry a = triangle(tri_a);
    unsigned id = kdrtAttachGeometry(scene, a);
    kdrtDetachGeometry(scene, id);
    expect_no_error(device, "detach once");
    kdrtDetachGeometry(scene, id);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "geomID", "detach the same ID twice");
    kdrtReleaseGeometry(a);
    kdrtReleaseScene(scene);
}

#ifndef KDRT_TEST_AGAINST_EMBREE
/* kdrt builds kd-trees over triangles, quads, instances and user geometry;
 * Embree accepts other types. An Embree type kdrt does not model is an
 * invalid operation naming it; a value that is no type is a bad argument.
 * (Embree 3.13.5 answers a type it does not know with KDRT_ERROR_UNKNOWN,
 * "invalid geometry type".) */
static void non_triangle_types_refused(void)
{
    KDRTGeometry quad = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_QUAD);
    CHECK(quad != NULL, "a quad geometry is made (tests/c/api_quads.c tests it)");
    expect_no_error(device, "new quad geometry");
    kdrtReleaseGeometry(quad);
    KDRTGeometry user = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_USER);
    CHECK(user != NULL, "a user geometry is made (tests/c/api_user_geometry.c tests it)");
    expect_no_error(device, "new user geometry");
    kdrtReleaseGeometry(user);
    KDRTGeometry grid = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_GRID);
    CHECK(grid == NULL, "a grid geometry is refused with NULL");
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "grids", "new grid geometry");
    KDRTGeometry bogus = kdrtNewGeometry(device, (enum KDRTGeometryType)999);
    CHECK(bogus == NULL, "a type value that is no type is refused with NULL");
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "not a geometry type", "new geometry of type 999");
}
#endif

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    reference_counts();
    geometry_ids();
    attach_by_id();
    enable_disable();
    masks();
    user_data();
    scene_bounds();
    misuse();
#ifndef KDRT_TEST_AGAINST_EMBREE
    non_triangle_types_refused();
#endif
    kdrtReleaseDevice(device);
    return check_summary();
}
