/*
 * api_point_query.c: point queries. A closest-point function (Ericson's
 * closest point on a triangle, as Embree's closest_point tutorial and its
 * verify test use it) shrinks the radius and finds the nearest triangle;
 * with an infinite radius every triangle is offered exactly once, to the
 * query's function first and then to its geometry's, with the same
 * arguments; through an instance the context's stack holds the instance's
 * ID and matrices and similarityScale is the map's scale (0 when it is no
 * similarity), and the stack is empty again after the query; a function may
 * push an instance of its own and search another scene from there (the
 * tutorial's user-defined instancing); packets of 4,
 * 8 and 16 query their valid lanes one by one, each lane's radius written
 * back; NULL arguments and an uncommitted scene are errors (kdrt only:
 * Embree's release build checks nothing).
 *
 * Every other check here is Embree 3's own behaviour: compiled with
 * -DKDRT_TEST_AGAINST_EMBREE it runs against Embree through the shim.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include <stdbool.h>
#include <stdint.h>

#include "check.h"

static KDRTDevice device;
static struct error_log log_;

/* ---- the closest point on a triangle (Ericson, "Real-Time Collision Detection", 5.1.5) ---- */

typedef struct {
    float x, y, z;
} vec3;

static vec3 v3(float x, float y, float z)
{
    vec3 v = {x, y, z};
    return v;
}
static vec3 sub(vec3 a, vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static vec3 add_scaled(vec3 a, vec3 b, float s) { return v3(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s); }
static float dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static vec3 closest_on_triangle(vec3 p, vec3 a, vec3 b, vec3 c)
{
    vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
    float d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0)
        return a;
    vec3 bp = sub(p, b);
    float d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return b;
    float vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return add_scaled(a, ab, d1 / (d1 - d3));
    vec3 cp = sub(p, c);
    float d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return c;
    float vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return add_scaled(a, ac, d2 / (d2 - d6));
    float va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
        return add_scaled(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    float denom = 1.0f / (va + vb + vc);
    return add_scaled(add_scaled(a, ab, vb * denom), ac, vc * denom);
}

/* A column-major 4 x 4 matrix applied to a point. */
static vec3 transform(const float *m, vec3 p)
{
    return v3(m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
              m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]);
}

/* ---- the scenes ------------------------------------------------------------ */

/* 32 triangles, triangle i at z = i, as in Embree's verify test (sizes fixed here). */
enum { LAYERS = 32 };
static float layer_vertices[LAYERS * 9];
static unsigned layer_indices[LAYERS * 3];

/* One unit triangle at z = 0, and the instancing scene's own triangle at z = 5. */
static const float unit_corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
static const float own_corners[9] = {0, 0, 5, 1, 0, 5, 0, 1, 5};
static const unsigned one[3] = {0, 1, 2};

/* The vertices of a primitive offered to closest_point: a layer, or in the instance scenes the
 * instanced unit triangle (through the instance) or the scene's own. */
static const float *vertices_of(unsigned prim_id, int layered, unsigned level)
{
    if (layered)
        return &layer_vertices[9 * prim_id];
    return level > 0 ? unit_corners : own_corners;
}

/* What the closest-point functions found. */
struct closest {
    int layered;
    unsigned geom_id, prim_id, inst_id;
    vec3 point;
    int calls;
    /* similarityScale of the last call. */
    float scale;
};

/* Embree's tutorial's closestPointFunc: in object space divided by the scale for a similarity,
 * else in world space through inst2world. */
static bool closest_point(struct KDRTPointQueryFunctionArguments *args)
{
    struct closest *found = (struct closest *)args->userPtr;
    struct KDRTPointQueryContext *context = args->context;
    unsigned level = context->instStackSize;
    const float *v = vertices_of(args->primID, found->layered, level);
    vec3 a = v3(v[0], v[1], v[2]), b = v3(v[3], v[4], v[5]), c = v3(v[6], v[7], v[8]);
    vec3 q = v3(args->query->x, args->query->y, args->query->z);
    float s = args->similarityScale;
    found->calls++;
    found->scale = s;
    if (level > 0 && s > 0) {
        q = transform(context->world2inst[level - 1], q);
    } else if (level > 0) {
        a = transform(context->inst2world[level - 1], a);
        b = transform(context->inst2world[level - 1], b);
        c = transform(context->inst2world[level - 1], c);
    }
    vec3 p = closest_on_triangle(q, a, b, c);
    vec3 d = sub(q, p);
    float distance = sqrtf(dot(d, d));
    if (level > 0 && s > 0) {
        distance /= s;
        p = transform(context->inst2world[level - 1], p);
    }
    if (distance < args->query->radius) {
        args->query->radius = distance;
        found->point = p;
        found->geom_id = args->geomID;
        found->prim_id = args->primID;
        found->inst_id = level > 0 ? context->instID[level - 1] : KDRT_INVALID_GEOMETRY_ID;
        return true;
    }
    return false;
}

static struct KDRTPointQuery point_query_at(float x, float y, float z, float radius)
{
    struct KDRTPointQuery q;
    q.x = x;
    q.y = y;
    q.z = z;
    q.time = 0.0f;
    q.radius = radius;
    return q;
}

static KDRTScene layered_scene(enum KDRTSceneFlags flags)
{
    for (unsigned i = 0; i < LAYERS; i++) {
        float size = 1.0f + 5.0f * (float)((i * 37u) % 17u) / 17.0f;
        float corners[9] = {0, 0, (float)i, size, 0, (float)i, 0, size, (float)i};
        memcpy(&layer_vertices[9 * i], corners, sizeof corners);
        for (unsigned k = 0; k < 3; k++)
            layer_indices[3 * i + k] = 3 * i + k;
    }
    KDRTScene scene = kdrtNewScene(device);
    kdrtSetSceneFlags(scene, flags);
    KDRTGeometry layers = new_triangles(device, layer_vertices, 3 * LAYERS, layer_indices, LAYERS);
    kdrtAttachGeometry(scene, layers);
    kdrtReleaseGeometry(layers);
    kdrtCommitScene(scene);
    return scene;
}

/* Embree's verify test PointQueryTest: queries at (0.25, 0.75, -0.25 + 0.5 j) find triangle j / 2
 * at (0.25, 0.75, j / 2), in default, robust and dynamic scenes. */
static void closest_points(void)
{
    const enum KDRTSceneFlags flags[3] = {KDRT_SCENE_FLAG_NONE, KDRT_SCENE_FLAG_ROBUST, KDRT_SCENE_FLAG_DYNAMIC};
    for (int f = 0; f < 3; f++) {
        KDRTScene scene = layered_scene(flags[f]);
        int right = 0, returned = 0;
        for (unsigned j = 0; j < 2 * LAYERS; j++) {
            struct KDRTPointQuery q = point_query_at(0.25f, 0.75f, -0.25f + 0.5f * (float)j, INFINITY);
            struct KDRTPointQueryContext context;
            struct closest found = {1, 0, KDRT_INVALID_GEOMETRY_ID, 0, {0, 0, 0}, 0, -1.0f};
            kdrtInitPointQueryContext(&context);
            returned += kdrtPointQuery(scene, &q, &context, closest_point, &found);
            right += found.prim_id == j / 2 && fabsf(found.point.x - 0.25f) <= 1e-4f &&
                     fabsf(found.point.y - 0.75f) <= 1e-4f && fabsf(found.point.z - (float)(j / 2)) <= 1e-4f &&
                     q.radius == 0.25f;
        }
        char what[128];
        snprintf(what, sizeof what, "scene flags %d: each of 64 points finds its layer's nearest point", (int)flags[f]);
        CHECK_EQ_U(right, 2 * LAYERS, what);
        CHECK_EQ_U(returned, 2 * LAYERS, "kdrtPointQuery returns true when a function shrank the radius");
        kdrtReleaseScene(scene);
    }
    expect_no_error(device, "closest points");
}

/* ---- counts and order with an infinite radius ------------------------------ */

static int order[16];
static int order_len;
static struct KDRTPointQueryFunctionArguments *query_args, *geometry_args;
static unsigned offered_count[LAYERS];

static bool count_query(struct KDRTPointQueryFunctionArguments *args)
{
    if (order_len < 16)
        order[order_len++] = 1;
    query_args = args;
    if (args->primID < LAYERS)
        offered_count[args->primID]++;
    return false;
}

static bool count_geometry(struct KDRTPointQueryFunctionArguments *args)
{
    if (order_len < 16)
        order[order_len++] = 2;
    geometry_args = args;
    return false;
}

static void counts_with_an_infinite_radius(void)
{
    KDRTScene scene = layered_scene(KDRT_SCENE_FLAG_NONE);
    struct KDRTPointQueryContext context;
    kdrtInitPointQueryContext(&context);
    memset(offered_count, 0, sizeof offered_count);
    struct KDRTPointQuery q = point_query_at(0, 0, 0, INFINITY);
    bool changed = kdrtPointQuery(scene, &q, &context, count_query, NULL);
    int once = 0;
    for (unsigned i = 0; i < LAYERS; i++)
        once += offered_count[i] == 1;
    CHECK_EQ_U(once, LAYERS, "with radius inf each of 32 triangles is offered exactly once");
    CHECK(!changed, "functions returning false: kdrtPointQuery returns false");
    kdrtReleaseScene(scene);

    /* One triangle with a geometry function: the query's function first, then the geometry's,
     * with the same arguments. */
    scene = kdrtNewScene(device);
    KDRTGeometry triangle = new_triangles(device, unit_corners, 3, one, 1);
    kdrtSetGeometryPointQueryFunction(triangle, count_geometry);
    kdrtAttachGeometry(scene, triangle);
    kdrtReleaseGeometry(triangle);
    kdrtCommitScene(scene);
    order_len = 0;
    q = point_query_at(0, 0, 0, INFINITY);
    kdrtPointQuery(scene, &q, &context, count_query, NULL);
    CHECK(order_len == 2 && order[0] == 1 && order[1] == 2, "the query's function, then the geometry's");
    CHECK(query_args != NULL && query_args == geometry_args, "both get the same arguments");
    order_len = 0;
    kdrtPointQuery(scene, &q, &context, NULL, NULL);
    CHECK(order_len == 1 && order[0] == 2, "with no query function the geometry's alone is called");
    /* A radius of 0 at a point of the triangle still offers it. */
    order_len = 0;
    q = point_query_at(0.25f, 0.25f, 0.0f, 0.0f);
    kdrtPointQuery(scene, &q, &context, count_query, NULL);
    CHECK_EQ_U(order_len, 2, "a radius of 0 offers the triangle the point lies on");
    kdrtReleaseScene(scene);
    expect_no_error(device, "counts");
}

/* ---- instances --------------------------------------------------------------- */

enum { INSTANCE_ID = 3 };

/* What the instance function saw. */
static unsigned seen_stack_size, seen_inst_id;
static float seen_scale;
static float seen_world2inst[16], seen_inst2world[16];
static int instance_calls, own_calls, own_stack_empty;

static bool record_stack(struct KDRTPointQueryFunctionArguments *args)
{
    struct KDRTPointQueryContext *context = args->context;
    if (context->instStackSize == 0) {
        own_calls++;
        own_stack_empty += context->instID[0] == KDRT_INVALID_GEOMETRY_ID && args->similarityScale == 1.0f;
        return false;
    }
    instance_calls++;
    seen_stack_size = context->instStackSize;
    seen_inst_id = context->instID[0];
    seen_scale = args->similarityScale;
    memcpy(seen_world2inst, context->world2inst[0], sizeof seen_world2inst);
    memcpy(seen_inst2world, context->inst2world[0], sizeof seen_inst2world);
    return false;
}

/* The 3 x 3 linear part and translation of two column-major 4 x 4 matrices agree. */
static int same_affine(const float *a, const float *b)
{
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 3; r++)
            if (fabsf(a[4 * c + r] - b[4 * c + r]) > 1e-6f)
                return 0;
    return 1;
}

struct placement {
    const char *name;
    float inst2world[16];
    float world2inst[16];
    float scale;
    /* A world point and its closest world point on the instanced triangle. */
    vec3 query, expected;
};

static void instances(void)
{
    const struct placement placements[3] = {
        /* Scale 2, then move by (10, 0, 0): a similarity whose map into object space scales by 0.5. */
        {"scale 2",
         {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 0, 0, 1},
         {0.5f, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0.5f, 0, -5, 0, 0, 1},
         0.5f,
         {10.5f, 0.5f, -3.0f},
         {10.5f, 0.5f, 0.0f}},
        /* A quarter turn about z, then move by (10, 0, 0): scale 1. */
        {"rotation",
         {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1},
         {0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 10, 0, 1},
         1.0f,
         {9.75f, 0.25f, -3.0f},
         {9.75f, 0.25f, 0.0f}},
        /* Stretch x by 4, then move by (10, 0, 0): no similarity. */
        {"stretch",
         {4, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1},
         {0.25f, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -2.5f, 0, 0, 1},
         0.0f,
         {11.0f, 0.25f, -3.0f},
         {11.0f, 0.25f, 0.0f}},
    };
    for (int k = 0; k < 3; k++) {
        const struct placement *pl = &placements[k];
        char what[160];
        /* The instanced scene: the unit triangle with the functions. */
        KDRTScene child = kdrtNewScene(device);
        KDRTGeometry triangle = new_triangles(device, unit_corners, 3, one, 1);
        kdrtSetGeometryPointQueryFunction(triangle, record_stack);
        kdrtAttachGeometry(child, triangle);
        kdrtReleaseGeometry(triangle);
        kdrtCommitScene(child);
        /* The instancing scene: its own triangle at z = 5 and the instance. */
        KDRTScene scene = kdrtNewScene(device);
        KDRTGeometry own = new_triangles(device, own_corners, 3, one, 1);
        kdrtSetGeometryPointQueryFunction(own, record_stack);
        kdrtAttachGeometry(scene, own);
        kdrtReleaseGeometry(own);
        KDRTGeometry instance = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_INSTANCE);
        kdrtSetGeometryInstancedScene(instance, child);
        kdrtSetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR, pl->inst2world);
        kdrtCommitGeometry(instance);
        kdrtAttachGeometryByID(scene, instance, INSTANCE_ID);
        kdrtReleaseGeometry(instance);
        kdrtCommitScene(scene);

        struct KDRTPointQueryContext context;
        kdrtInitPointQueryContext(&context);
        instance_calls = own_calls = own_stack_empty = 0;
        struct KDRTPointQuery q = point_query_at(pl->query.x, pl->query.y, pl->query.z, INFINITY);
        kdrtPointQuery(scene, &q, &context, NULL, NULL);
        snprintf(what, sizeof what, "%s: the instanced and the own triangle are offered once each", pl->name);
        CHECK(instance_calls == 1 && own_calls == 1, what);
        snprintf(what, sizeof what, "%s: the instance's level is pushed, its ID in instID[0]", pl->name);
        CHECK(seen_stack_size == 1 && seen_inst_id == INSTANCE_ID, what);
        snprintf(what, sizeof what, "%s: similarityScale", pl->name);
        CHECK_EQ_F(seen_scale, pl->scale, what);
        snprintf(what, sizeof what, "%s: inst2world[0] is the transform, world2inst[0] its inverse", pl->name);
        CHECK(same_affine(seen_inst2world, pl->inst2world) && same_affine(seen_world2inst, pl->world2inst), what);
        snprintf(what, sizeof what, "%s: the own triangle is offered with an empty stack and scale 1", pl->name);
        CHECK_EQ_U(own_stack_empty, 1, what);
        snprintf(what, sizeof what, "%s: the stack is empty after the query", pl->name);
        CHECK(context.instStackSize == 0 && context.instID[0] == KDRT_INVALID_GEOMETRY_ID, what);

        /* The closest point through the instance, measured as Embree's tutorial does. */
        struct closest found = {0, 0, KDRT_INVALID_GEOMETRY_ID, 0, {0, 0, 0}, 0, -1.0f};
        q = point_query_at(pl->query.x, pl->query.y, pl->query.z, INFINITY);
        kdrtPointQuery(scene, &q, &context, closest_point, &found);
        snprintf(what, sizeof what, "%s: the closest point is on the instanced triangle", pl->name);
        CHECK(found.geom_id == 0 && found.prim_id == 0 && found.inst_id == INSTANCE_ID, what);
        snprintf(what, sizeof what, "%s: at the expected world point", pl->name);
        CHECK(fabsf(found.point.x - pl->expected.x) <= 1e-5f && fabsf(found.point.y - pl->expected.y) <= 1e-5f &&
                  fabsf(found.point.z - pl->expected.z) <= 1e-5f,
              what);
        snprintf(what, sizeof what, "%s: the radius is the world distance, 3", pl->name);
        CHECK_NEAR(q.radius, 3.0, 1e-5, what);
        kdrtReleaseScene(scene);
        kdrtReleaseScene(child);
    }
    expect_no_error(device, "instances");
}

/* ---- instancing of the caller's own (the tutorial's user-defined instances) ---------- */

static KDRTScene user_child;
static const struct placement *user_placement;

/* The geometry function of a proxy triangle: pushes its own instance onto the context's stack
 * and searches the instanced scene from there, as Embree's tutorial does from a user geometry. */
static bool user_instance(struct KDRTPointQueryFunctionArguments *args)
{
    struct KDRTPointQueryContext *context = args->context;
    unsigned n = context->instStackSize;
    memcpy(context->world2inst[n], user_placement->world2inst, sizeof user_placement->world2inst);
    memcpy(context->inst2world[n], user_placement->inst2world, sizeof user_placement->inst2world);
    context->instID[n] = 7;
    context->instStackSize = n + 1;
    bool changed = kdrtPointQuery(user_child, args->query, context, closest_point, args->userPtr);
    context->instStackSize = n;
    context->instID[n] = KDRT_INVALID_GEOMETRY_ID;
    return changed;
}

static void user_instancing(void)
{
    const struct placement placements[2] = {
        {"user scale 2",
         {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 0, 0, 1},
         {0.5f, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0.5f, 0, -5, 0, 0, 1},
         0.5f,
         {10.5f, 0.5f, -3.0f},
         {10.5f, 0.5f, 0.0f}},
        {"user stretch",
         {4, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1},
         {0.25f, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -2.5f, 0, 0, 1},
         0.0f,
         {11.0f, 0.25f, -3.0f},
         {11.0f, 0.25f, 0.0f}},
    };
    user_child = kdrtNewScene(device);
    KDRTGeometry triangle = new_triangles(device, unit_corners, 3, one, 1);
    kdrtAttachGeometry(user_child, triangle);
    kdrtReleaseGeometry(triangle);
    kdrtCommitScene(user_child);
    /* The proxy: a triangle far off whose function searches the instanced scene. */
    static const float proxy_corners[9] = {100, 100, 100, 101, 100, 100, 100, 101, 100};
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry proxy = new_triangles(device, proxy_corners, 3, one, 1);
    kdrtSetGeometryPointQueryFunction(proxy, user_instance);
    kdrtAttachGeometry(scene, proxy);
    kdrtReleaseGeometry(proxy);
    kdrtCommitScene(scene);
    for (int k = 0; k < 2; k++) {
        const struct placement *pl = &placements[k];
        char what[160];
        user_placement = pl;
        struct KDRTPointQueryContext context;
        kdrtInitPointQueryContext(&context);
        struct closest found = {0, 0, KDRT_INVALID_GEOMETRY_ID, 0, {0, 0, 0}, 0, -1.0f};
        struct KDRTPointQuery q = point_query_at(pl->query.x, pl->query.y, pl->query.z, INFINITY);
        bool changed = kdrtPointQuery(scene, &q, &context, NULL, &found);
        snprintf(what, sizeof what, "%s: the nested query finds the instanced triangle through instID 7", pl->name);
        CHECK(changed && found.calls == 1 && found.prim_id == 0 && found.inst_id == 7, what);
        snprintf(what, sizeof what, "%s: similarityScale of the caller's world2inst", pl->name);
        CHECK_EQ_F(found.scale, pl->scale, what);
        snprintf(what, sizeof what, "%s: the closest world point", pl->name);
        CHECK(fabsf(found.point.x - pl->expected.x) <= 1e-5f && fabsf(found.point.y - pl->expected.y) <= 1e-5f &&
                  fabsf(found.point.z - pl->expected.z) <= 1e-5f,
              what);
        snprintf(what, sizeof what, "%s: the radius is the world distance, 3, and the stack empty after", pl->name);
        CHECK(fabsf(q.radius - 3.0f) <= 1e-5f && context.instStackSize == 0, what);
    }
    kdrtReleaseScene(scene);
    kdrtReleaseScene(user_child);
    expect_no_error(device, "user instancing");
}

/* ---- packets -------------------------------------------------------------------- */

/* Lane i of a packet queries (0.25, 0.75, i + 0.25) for the valid lanes, every other one. */
#define PACKET_TEST(K, TYPE, FUNCTION)                                                                        \
    do {                                                                                                       \
        TYPE packet;                                                                                           \
        int valid[K];                                                                                          \
        struct closest found[K];                                                                               \
        void *user[K];                                                                                         \
        for (int i = 0; i < (K); i++) {                                                                        \
            packet.x[i] = 0.25f;                                                                               \
            packet.y[i] = 0.75f;                                                                               \
            packet.z[i] = (float)i + 0.25f;                                                                    \
            packet.time[i] = 0.0f;                                                                             \
            packet.radius[i] = INFINITY;                                                                       \
            valid[i] = i % 2 == 0 ? -1 : 0;                                                                    \
            struct closest empty = {1, 0, KDRT_INVALID_GEOMETRY_ID, 0, {0, 0, 0}, 0, -1.0f};                          \
            found[i] = empty;                                                                                  \
            user[i] = &found[i];                                                                               \
        }                                                                                                      \
        struct KDRTPointQueryContext context;                                                                  \
        kdrtInitPointQueryContext(&context);                                                                   \
        bool changed = FUNCTION(valid, scene, &packet, &context, closest_point, user);                         \
        int right = 0;                                                                                         \
        for (int i = 0; i < (K); i++) {                                                                        \
            if (valid[i])                                                                                      \
                right += found[i].prim_id == (unsigned)i && packet.radius[i] == 0.25f;                         \
            else                                                                                               \
                right += found[i].calls == 0 && packet.radius[i] == INFINITY;                                  \
        }                                                                                                      \
        CHECK(changed, #FUNCTION ": true when a lane's function shrank its radius");                           \
        CHECK_EQ_U(right, (K), #FUNCTION ": valid lanes find their layer, radius written back; others untouched"); \
        for (int i = 0; i < (K); i++)                                                                          \
            valid[i] = 0;                                                                                      \
        CHECK(!FUNCTION(valid, scene, &packet, &context, closest_point, user), #FUNCTION ": no valid lane: false"); \
    } while (0)

static void packets(void)
{
    KDRTScene scene = layered_scene(KDRT_SCENE_FLAG_NONE);
    PACKET_TEST(4, struct KDRTPointQuery4, kdrtPointQuery4);
    PACKET_TEST(8, struct KDRTPointQuery8, kdrtPointQuery8);
    PACKET_TEST(16, struct KDRTPointQuery16, kdrtPointQuery16);
    kdrtReleaseScene(scene);
    expect_no_error(device, "packets");
}

/* ---- errors (kdrt only) ----------------------------------------------------------- */

#ifndef KDRT_TEST_AGAINST_EMBREE
static void errors(void)
{
    struct KDRTPointQueryContext context;
    kdrtInitPointQueryContext(&context);
    kdrtInitPointQueryContext(NULL);
    struct KDRTPointQuery q = point_query_at(0, 0, 0, INFINITY);
    CHECK(!kdrtPointQuery(NULL, &q, &context, count_query, NULL), "a NULL scene returns false");
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "scene", "a NULL scene");

    KDRTScene scene = kdrtNewScene(device);
    CHECK(!kdrtPointQuery(scene, &q, &context, count_query, NULL), "an uncommitted scene returns false");
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "committed", "an uncommitted scene");
    kdrtCommitScene(scene);
    CHECK(!kdrtPointQuery(scene, &q, &context, count_query, NULL), "an empty scene offers nothing");
    expect_no_error(device, "an empty scene");
    kdrtPointQuery(scene, NULL, &context, count_query, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "query", "a NULL query");
    kdrtPointQuery(scene, &q, NULL, count_query, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "context", "a NULL context");
    struct KDRTPointQuery4 packet;
    memset(&packet, 0, sizeof packet);
    kdrtPointQuery4(NULL, scene, &packet, &context, count_query, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "valid", "a NULL valid mask");
    context.instStackSize = 7;
    kdrtPointQuery(scene, &q, &context, count_query, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "instStackSize", "a stack size beyond the stack");
    kdrtReleaseScene(scene);
    kdrtSetGeometryPointQueryFunction(NULL, count_query);
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "geometry", "a NULL geometry");
}
#endif

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    closest_points();
    counts_with_an_infinite_radius();
    instances();
    user_instancing();
    packets();
#ifndef KDRT_TEST_AGAINST_EMBREE
    errors();
#endif
    kdrtReleaseDevice(device);
    return check_summary();
}
