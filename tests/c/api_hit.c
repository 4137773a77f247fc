/*
 * api_hit.c: what kdrtIntersect1 and kdrtOccluded1 write, and when.
 *
 * A miss writes nothing. A hit writes tfar and the whole hit: the
 * unnormalised, unflipped normal Ng = cross(p1 - p0, p2 - p0), the
 * barycentrics u, v with P = (1-u-v) p0 + u p1 + v p2, primID, geomID and
 * instID[0] = KDRT_INVALID_GEOMETRY_ID; nothing else in the ray changes.
 * Back faces are hit; a hit needs tnear < t <= tfar. kdrtOccluded1 sets
 * tfar = -inf on a hit and touches nothing else.
 *
 * Every check here is Embree 3's own behaviour: compiled with
 * -DKDRT_TEST_AGAINST_EMBREE it runs against Embree through the shim.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include "check.h"

static KDRTDevice device;

/* Geometry 0: a decoy far away. Geometry 1: three triangles; the third, a
 * slanted one, is the one hit, so that geomID 1 and primID 2 are not the
 * values a zeroed hit would hold. */
static const float decoy_vertices[] = {100, 100, 0, 101, 100, 0, 100, 101, 0};
static const unsigned decoy_indices[] = {0, 1, 2};
static const float vertices[] = {
    50, 0, 0, 51, 0, 0, 50, 1, 0, /* triangle 0, out of the way */
    60, 0, 0, 61, 0, 0, 60, 1, 0, /* triangle 1, out of the way */
    0,  0, 2, 2,  0, 3, 0,  3, 3, /* triangle 2: p0, p1, p2 */
};
static const unsigned indices[] = {0, 1, 2, 3, 4, 5, 6, 7, 8};

/* Triangle 2's normal, cross((2,0,1), (0,3,1)), and a point on it. */
#define NG_X (-3.0f)
#define NG_Y (-2.0f)
#define NG_Z (6.0f)
/* P = (0.5, 1.5, 2.75) = (1-u-v) p0 + u p1 + v p2 with u = 0.25, v = 0.5. */
#define P_X 0.5f
#define P_Y 1.5f
#define P_Z 2.75f
#define U 0.25f
#define V 0.5f

static KDRTScene build_scene(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry decoy = new_triangles(device, decoy_vertices, 3, decoy_indices, 1);
    KDRTGeometry mesh = new_triangles(device, vertices, 9, indices, 3);
    kdrtAttachGeometry(scene, decoy);
    kdrtAttachGeometry(scene, mesh);
    kdrtReleaseGeometry(decoy);
    kdrtReleaseGeometry(mesh);
    kdrtCommitScene(scene);
    return scene;
}

/* A ray with every field distinct, and a hit filled with a sentinel. */
static struct KDRTRayHit marked_ray(float oz, float dz)
{
    struct KDRTRayHit rh = ray_toward(P_X, P_Y, oz, 0, 0, dz);
    rh.ray.time = 0.5f;
    rh.ray.id = 77;
    rh.hit.Ng_x = rh.hit.Ng_y = rh.hit.Ng_z = 1234.0f;
    rh.hit.u = rh.hit.v = 1234.0f;
    rh.hit.primID = 1234;
    rh.hit.instID[0] = 1234;
    return rh;
}

static void check_hit(const struct KDRTRayHit *before, const struct KDRTRayHit *after, float t, const char *side)
{
    char what[256];
    snprintf(what, sizeof what, "%s: tfar is the hit distance", side);
    CHECK_NEAR(after->ray.tfar, t, 1e-5, what);
    snprintf(what, sizeof what, "%s: Ng = cross(p1-p0, p2-p0), unnormalised, not flipped", side);
    CHECK(after->hit.Ng_x == NG_X && after->hit.Ng_y == NG_Y && after->hit.Ng_z == NG_Z, what);
    snprintf(what, sizeof what, "%s: u weighs p1", side);
    CHECK_NEAR(after->hit.u, U, 1e-6, what);
    snprintf(what, sizeof what, "%s: v weighs p2", side);
    CHECK_NEAR(after->hit.v, V, 1e-6, what);
    snprintf(what, sizeof what, "%s: primID is the triangle's index", side);
    CHECK_EQ_U(after->hit.primID, 2, what);
    snprintf(what, sizeof what, "%s: geomID is the geometry's ID", side);
    CHECK_EQ_U(after->hit.geomID, 1, what);
    snprintf(what, sizeof what, "%s: instID[0] is KDRT_INVALID_GEOMETRY_ID", side);
    CHECK_EQ_U(after->hit.instID[0], KDRT_INVALID_GEOMETRY_ID, what);

    /* The barycentrics reproduce the hit point. */
    float w = 1.0f - after->hit.u - after->hit.v;
    float px = w * vertices[18] + after->hit.u * vertices[21] + after->hit.v * vertices[24];
    float py = w * vertices[19] + after->hit.u * vertices[22] + after->hit.v * vertices[25];
    float pz = w * vertices[20] + after->hit.u * vertices[23] + after->hit.v * vertices[26];
    snprintf(what, sizeof what, "%s: (1-u-v) p0 + u p1 + v p2 is the hit point", side);
    CHECK(fabsf(px - P_X) < 1e-5f && fabsf(py - P_Y) < 1e-5f && fabsf(pz - P_Z) < 1e-5f, what);

    /* Nothing in the ray but tfar changed. */
    struct KDRTRay expected = before->ray;
    expected.tfar = after->ray.tfar;
    snprintf(what, sizeof what, "%s: no ray field but tfar changed", side);
    CHECK(memcmp(&expected, &after->ray, sizeof expected) == 0, what);
}

static void hits(KDRTScene scene)
{
    struct KDRTRayHit before = marked_ray(-10, 1);
    struct KDRTRayHit rh = before;
    trace(scene, &rh);
    check_hit(&before, &rh, P_Z + 10, "front face");

    before = marked_ray(20, -1);
    rh = before;
    trace(scene, &rh);
    check_hit(&before, &rh, 20 - P_Z, "back face");

    /* The direction need not be normalised: t counts its lengths. */
    rh = ray_toward(10.25f, 0.25f, -4, 0, 0, 2);
    KDRTScene plane = kdrtNewScene(device);
    static const float square[] = {10, 0, 0, 11, 0, 0, 10, 1, 0};
    KDRTGeometry g = new_triangles(device, square, 3, decoy_indices, 1);
    kdrtAttachGeometry(plane, g);
    kdrtReleaseGeometry(g);
    kdrtCommitScene(plane);
    trace(plane, &rh);
    CHECK_T(rh.ray.tfar, 2.0f, "t is measured in units of the unnormalised direction");
    kdrtReleaseScene(plane);
}

static void misses(KDRTScene scene)
{
    struct KDRTRayHit before = marked_ray(-10, -1); /* pointing away */
    struct KDRTRayHit rh = before;
    trace(scene, &rh);
    CHECK(memcmp(&before, &rh, sizeof rh) == 0, "a miss writes nothing: ray and hit bytes unchanged");

    before = ray_toward(5, 5, -1, 0, 0, 1); /* between the triangles */
    rh = before;
    trace(scene, &rh);
    CHECK(memcmp(&before, &rh, sizeof rh) == 0, "a ray through empty space changes nothing");
}

static void closest_hit(void)
{
    /* Three parallel triangles across one ray, listed out of order; plus a
     * nearer one in a second geometry. */
    static const float layers[] = {0, 0, 3, 1, 0, 3, 0, 1, 3, 0, 0, 1, 1, 0, 1, 0, 1, 1,
                                   0, 0, 2, 1, 0, 2, 0, 1, 2};
    static const unsigned layer_indices[] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    static const float nearest[] = {0, 0, 0.5f, 1, 0, 0.5f, 0, 1, 0.5f};
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry a = new_triangles(device, layers, 9, layer_indices, 3);
    KDRTGeometry b = new_triangles(device, nearest, 3, decoy_indices, 1);
    kdrtAttachGeometry(scene, a);
    kdrtCommitScene(scene);
    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, 0, 0, 0, 1);
    trace(scene, &rh);
    CHECK_EQ_U(rh.hit.primID, 1, "the closest of three triangles is reported");
    CHECK_T(rh.ray.tfar, 1.0f, "at its distance");
    rh = ray_toward(0.25f, 0.25f, 4, 0, 0, -1);
    trace(scene, &rh);
    CHECK_EQ_U(rh.hit.primID, 0, "and from the other side, the other one");
    CHECK_T(rh.ray.tfar, 1.0f, "at its distance");
    kdrtAttachGeometry(scene, b);
    kdrtCommitScene(scene);
    rh = ray_toward(0.25f, 0.25f, 0, 0, 0, 1);
    trace(scene, &rh);
    CHECK_EQ_U(rh.hit.geomID, 1, "the closest hit across geometries is reported");
    CHECK_T(rh.ray.tfar, 0.5f, "at its distance");
    kdrtReleaseGeometry(a);
    kdrtReleaseGeometry(b);
    kdrtReleaseScene(scene);
}

/* A triangle in z = 0 and a ray from z = -2 along +z: t = 2 exactly. */
static void segment_limits(void)
{
    static const float flat[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g = new_triangles(device, flat, 3, decoy_indices, 1);
    kdrtAttachGeometry(scene, g);
    kdrtReleaseGeometry(g);
    kdrtCommitScene(scene);
    const float below = nextafterf(2.0f, 0.0f);

    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -2, 0, 0, 1);
    rh.ray.tfar = 2.0f;
    CHECK_EQ_U(trace(scene, &rh), 0, "t == tfar is a hit");
    CHECK_T(rh.ray.tfar, 2.0f, "at t = 2");
    rh = ray_toward(0.25f, 0.25f, -2, 0, 0, 1);
    rh.ray.tfar = below;
    CHECK_EQ_U(trace(scene, &rh), KDRT_INVALID_GEOMETRY_ID, "t just above tfar is a miss");
    CHECK_EQ_F(rh.ray.tfar, below, "and leaves tfar alone");
    rh = ray_toward(0.25f, 0.25f, -2, 0, 0, 1);
    rh.ray.tnear = 2.0f;
    CHECK_EQ_U(trace(scene, &rh), KDRT_INVALID_GEOMETRY_ID, "t == tnear is a miss");
    rh = ray_toward(0.25f, 0.25f, -2, 0, 0, 1);
    rh.ray.tnear = below;
    CHECK_EQ_U(trace(scene, &rh), 0, "t just above tnear is a hit");
    rh = ray_toward(0.25f, 0.25f, -2, 0, 0, 1);
    rh.ray.tnear = rh.ray.tfar = 2.0f;
    CHECK_EQ_U(trace(scene, &rh), KDRT_INVALID_GEOMETRY_ID, "an empty segment tnear == tfar == t misses");

    /* kdrtOccluded1 keeps the same limits. */
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    struct KDRTRay ray = ray_toward(0.25f, 0.25f, -2, 0, 0, 1).ray;
    ray.tfar = 2.0f;
    kdrtOccluded1(scene, &context, &ray);
    CHECK(ray.tfar == -INFINITY, "occluded: t == tfar is a hit");
    ray = ray_toward(0.25f, 0.25f, -2, 0, 0, 1).ray;
    ray.tfar = below;
    kdrtOccluded1(scene, &context, &ray);
    CHECK_EQ_F(ray.tfar, below, "occluded: t just above tfar is a miss");
    ray = ray_toward(0.25f, 0.25f, -2, 0, 0, 1).ray;
    ray.tnear = 2.0f;
    kdrtOccluded1(scene, &context, &ray);
    CHECK_EQ_F(ray.tfar, INFINITY, "occluded: t == tnear is a miss");
    kdrtReleaseScene(scene);
}

static void occluded(KDRTScene scene)
{
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    struct KDRTRay ray = marked_ray(-10, 1).ray;
    struct KDRTRay expected = ray;
    expected.tfar = -INFINITY;
    kdrtOccluded1(scene, &context, &ray);
    CHECK(ray.tfar == -INFINITY, "occluded hit: tfar = -inf");
    CHECK(memcmp(&ray, &expected, sizeof ray) == 0, "occluded hit: no other byte of the ray changed");

    ray = marked_ray(20, -1).ray;
    kdrtOccluded1(scene, &context, &ray);
    CHECK(ray.tfar == -INFINITY, "occluded: a back face occludes");

    ray = marked_ray(-10, -1).ray;
    expected = ray;
    kdrtOccluded1(scene, &context, &ray);
    CHECK(memcmp(&ray, &expected, sizeof ray) == 0, "occluded miss: the ray is unchanged");

    /* The hit is the ray's only output: a RayHit's hit part stays as is. */
    struct KDRTRayHit rh = marked_ray(-10, 1);
    struct KDRTHit hit_before = rh.hit;
    kdrtOccluded1(scene, &context, &rh.ray);
    CHECK(memcmp(&hit_before, &rh.hit, sizeof hit_before) == 0, "occluded: the hit next to the ray is untouched");
}

int main(void)
{
    device = new_test_device();
    KDRTScene scene = build_scene();
    hits(scene);
    misses(scene);
    closest_hit();
    segment_limits();
    occluded(scene);
    expect_no_error(device, "ray queries");
    kdrtReleaseScene(scene);
    kdrtReleaseDevice(device);
    return check_summary();
}
