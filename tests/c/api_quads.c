/*
 * api_quads.c: quad meshes (KDRT_GEOMETRY_TYPE_QUAD), as Embree 3 defines them.
 *
 * A quad v0 v1 v2 v3 is the triangles (v0, v1, v3) and (v2, v3, v1), split
 * along the diagonal v1-v3. A hit reports the quad's primID and its
 * coordinates: u from v0 toward v1, v from v0 toward v3, so that on the
 * second half u and v are one minus the half's barycentrics; Ng is the
 * unnormalised normal of the half hit. Rays through the diagonal, and
 * through an edge two quads share, never pass between them (default and
 * robust mode). Packets, streams, filters, instances, masks and scenes with
 * user geometry beside the quads see the same hits; kdrtInterpolate is piecewise linear over the two halves (not
 * bilinear), with the half's derivatives; a quad v0 v1 v2 v2 is a triangle;
 * the index buffer is UINT4 (UINT3 is refused), and its stride is not
 * compared with the format.
 *
 * Every check is Embree 3's own behaviour: compiled with
 * -DKDRT_TEST_AGAINST_EMBREE it runs against Embree through the shim.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include "check.h"

static KDRTDevice device;
static struct error_log log_;

/* How far a u, v or normal may be from the exact value: Embree divides by a
 * refined reciprocal estimate (see CHECK_T in check.h). */
#define UV_TOLERANCE 1e-5
#define NG_TOLERANCE 1e-4

/*
 * Geometry of the first scene: two quads at z = 1. Quad 0 is a decoy far
 * away; quad 1 is planar but no parallelogram, so its halves' normals differ
 * in length: Ng of the first half (v0, v1, v3) is (v1 - v0) x (v3 - v0) =
 * (0, 0, 8), of the second (v2, v3, v1) it is (v3 - v2) x (v1 - v2) =
 * (0, 0, 14).
 */
static const float quad_vertices[] = {
    100, 100, 1, 101, 100, 1, 101, 101, 1, 100, 101, 1, /* quad 0, out of the way */
    0,   0,   1, 4,   0,   1, 5,   3,   1, 0,   2,   1, /* quad 1: v0, v1, v2, v3 */
};
static const unsigned quad_indices[] = {0, 1, 2, 3, 4, 5, 6, 7};
#define NG_FIRST 8.0f
#define NG_SECOND 14.0f

/* A committed quad geometry over the caller's arrays (which must outlive it). */
static KDRTGeometry new_quads(const float *vertices, size_t vertex_count, const unsigned *indices, size_t count)
{
    KDRTGeometry g = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_QUAD);
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, vertices, 0, 3 * sizeof(float),
                                vertex_count);
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT4, indices, 0, 4 * sizeof(unsigned),
                                count);
    kdrtCommitGeometry(g);
    return g;
}

/* A committed scene of `g` alone, with `flags`; takes the caller's reference. */
static KDRTScene scene_of(KDRTGeometry g, enum KDRTSceneFlags flags)
{
    KDRTScene scene = kdrtNewScene(device);
    kdrtSetSceneFlags(scene, flags);
    kdrtAttachGeometry(scene, g);
    kdrtReleaseGeometry(g);
    kdrtCommitScene(scene);
    return scene;
}

/* Points of quad 1 and what a hit there reports: (u, v), its half's normal. */
struct expected {
    float u, v, x, y, ng_z;
};
static const struct expected points[] = {
    /* First half: P = v0 + u (v1 - v0) + v (v3 - v0). */
    {0.25f, 0.25f, 1.0f, 0.5f, NG_FIRST},
    {0.5f, 0.125f, 2.0f, 0.25f, NG_FIRST},
    /* Second half: P = v2 + (1 - u) (v3 - v2) + (1 - v) (v1 - v2). */
    {0.75f, 0.5f, 3.25f, 1.25f, NG_SECOND},
    {0.875f, 0.75f, 4.125f, 2.125f, NG_SECOND},
};
#define POINTS (sizeof points / sizeof points[0])

/* A ray straight down onto point `p` from z = 3: it meets z = 1 at t = 2. */
static struct KDRTRayHit ray_onto(const struct expected *p)
{
    return ray_toward(p->x, p->y, 3, 0, 0, -1);
}

static void check_hit(const struct KDRTRayHit *rh, const struct expected *p, const char *how)
{
    char what[256];
    snprintf(what, sizeof what, "%s at (u, v) = (%g, %g): quad 1 of geometry 0", how, p->u, p->v);
    CHECK(rh->hit.geomID == 0 && rh->hit.primID == 1, what);
    snprintf(what, sizeof what, "%s at (%g, %g): t", how, p->u, p->v);
    CHECK_T(rh->ray.tfar, 2.0f, what);
    snprintf(what, sizeof what, "%s at (%g, %g): the quad's u", how, p->u, p->v);
    CHECK_NEAR(rh->hit.u, p->u, UV_TOLERANCE, what);
    snprintf(what, sizeof what, "%s at (%g, %g): the quad's v", how, p->u, p->v);
    CHECK_NEAR(rh->hit.v, p->v, UV_TOLERANCE, what);
    snprintf(what, sizeof what, "%s at (%g, %g): Ng is the half's, unnormalised", how, p->u, p->v);
    CHECK(fabsf(rh->hit.Ng_x) <= NG_TOLERANCE && fabsf(rh->hit.Ng_y) <= NG_TOLERANCE &&
              fabsf(rh->hit.Ng_z - p->ng_z) <= NG_TOLERANCE * p->ng_z,
          what);
}

static void hits_on_both_halves(void)
{
    KDRTScene scene = scene_of(new_quads(quad_vertices, 8, quad_indices, 2), KDRT_SCENE_FLAG_NONE);
    expect_no_error(device, "a scene of quads");
    for (size_t i = 0; i < POINTS; i++) {
        struct KDRTRayHit rh = ray_onto(&points[i]);
        trace(scene, &rh);
        check_hit(&rh, &points[i], "kdrtIntersect1");
        struct KDRTRayHit shadow = ray_onto(&points[i]);
        struct KDRTIntersectContext context;
        kdrtInitIntersectContext(&context);
        kdrtOccluded1(scene, &context, &shadow.ray);
        CHECK(shadow.ray.tfar == -INFINITY, "kdrtOccluded1 is blocked by the quad");
    }
    CHECK_EQ_U(hit_id(scene, 4.5f, 0.5f, 3, 0, 0, -1), KDRT_INVALID_GEOMETRY_ID, "outside the quad: a miss");
    CHECK_EQ_U(hit_id(scene, 4.5f, 2.9f, 3, 0, 0, -1), KDRT_INVALID_GEOMETRY_ID, "past its far edge: a miss");

    struct KDRTBounds b;
    kdrtGetSceneBounds(scene, &b);
    CHECK(b.lower_x == 0 && b.lower_y == 0 && b.lower_z == 1 && b.upper_x == 101 && b.upper_y == 101 &&
              b.upper_z == 1,
          "kdrtGetSceneBounds: exactly the box of the quads' vertices");
    CHECK_EQ_U(kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_QUAD_GEOMETRY_SUPPORTED), 1,
               "quads are a supported geometry type");
    kdrtReleaseScene(scene);
}

/* Packets of W: lane i shoots at points[i % POINTS], every third lane misses. */
#define MAX_W 16
#define FIELDS 20
enum { ORG_X, ORG_Y, ORG_Z, TNEAR, DIR_X, DIR_Y, DIR_Z, TIME, TFAR, MASK, ID, FLAGS, NG_X, NG_Y, NG_Z, U, V, PRIM, GEOM };

static void packet_of(float *words, unsigned w, unsigned i, const struct KDRTRayHit *rh)
{
    const float *one = (const float *)rh;
    for (unsigned f = 0; f < FIELDS; f++)
        words[f * w + i] = one[f];
}

static void packets(void)
{
    KDRTScene scene = scene_of(new_quads(quad_vertices, 8, quad_indices, 2), KDRT_SCENE_FLAG_NONE);
    static struct KDRTRayHit16 storage; /* 64-byte aligned by its type, room for every width */
    static const int valid[MAX_W] __attribute__((aligned(64))) = {-1, -1, -1, -1, -1, -1, -1, -1,
                                                                   -1, -1, -1, -1, -1, -1, -1, -1};
    for (unsigned w = 4; w <= MAX_W; w *= 2) {
        float *words = (float *)&storage;
        struct KDRTRayHit one[MAX_W];
        for (unsigned i = 0; i < w; i++) {
            one[i] = ray_onto(&points[i % POINTS]);
            if (i % 3 == 2)
                one[i].ray.org_x += 50; /* a miss */
            packet_of(words, w, i, &one[i]);
        }
        struct KDRTIntersectContext context;
        kdrtInitIntersectContext(&context);
        if (w == 4)
            kdrtIntersect4(valid, scene, &context, (struct KDRTRayHit4 *)words);
        else if (w == 8)
            kdrtIntersect8(valid, scene, &context, (struct KDRTRayHit8 *)words);
        else
            kdrtIntersect16(valid, scene, &context, (struct KDRTRayHit16 *)words);
        int same = 1;
        for (unsigned i = 0; i < w; i++) {
            trace(scene, &one[i]);
            const float *single = (const float *)&one[i];
            unsigned geom, prim, want_geom, want_prim;
            memcpy(&geom, &words[GEOM * w + i], 4);
            memcpy(&prim, &words[PRIM * w + i], 4);
            memcpy(&want_geom, &single[GEOM], 4);
            memcpy(&want_prim, &single[PRIM], 4);
            same &= geom == want_geom;
            if (want_geom == KDRT_INVALID_GEOMETRY_ID)
                continue;
            same &= prim == want_prim && fabsf(words[U * w + i] - single[U]) <= UV_TOLERANCE &&
                    fabsf(words[V * w + i] - single[V]) <= UV_TOLERANCE &&
                    fabsf(words[NG_Z * w + i] - single[NG_Z]) <= NG_TOLERANCE * single[NG_Z] &&
                    fabsf(words[TFAR * w + i] - single[TFAR]) <= 1e-5;
        }
        char what[128];
        snprintf(what, sizeof what, "kdrtIntersect%u: each lane's quad hit (primID, u, v, Ng, t) as kdrtIntersect1's",
                 w);
        CHECK(same, what);
    }
    /* A stream of the same rays. */
    struct KDRTRayHit stream[2 * POINTS];
    for (size_t i = 0; i < 2 * POINTS; i++)
        stream[i] = ray_onto(&points[i % POINTS]);
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    kdrtIntersect1M(scene, &context, stream, 2 * POINTS, sizeof stream[0]);
    for (size_t i = 0; i < 2 * POINTS; i++)
        check_hit(&stream[i], &points[i % POINTS], "kdrtIntersect1M");
    kdrtReleaseScene(scene);
}

/*
 * Rays through the diagonal of a quad and through the edge two quads share,
 * a dense sweep with the points nudged a few float steps to either side:
 * none passes between the triangles. The quads are not planar, so the two
 * sides of each edge are triangles at an angle.
 */
static const float strip_vertices[] = {
    0, 0, 0, 1, 0, 0.25f, 1, 1, 0.5f, 0, 1, 0.125f, /* quad 0 */
    2, 0, 0.375f, 2, 1, 0.0625f,                     /* quad 1 shares quad 0's edge v1-v2 */
};
static const unsigned strip_indices[] = {0, 1, 2, 3, 1, 4, 5, 2};
#define SWEEP 4000
#define NUDGES 5

/* Misses among rays aimed at points of the edge from vertex a to vertex b of
 * strip_vertices, nudged across it in x and y, from a slanted origin above. */
static unsigned sweep_misses(KDRTScene scene, int a, int b)
{
    static const float nudges[NUDGES] = {-2e-7f, -6e-8f, 0, 6e-8f, 2e-7f};
    const float *p = &strip_vertices[3 * a], *q = &strip_vertices[3 * b];
    unsigned misses = 0;
    for (int i = 0; i < SWEEP; i++) {
        float s = (i + 0.5f) / SWEEP;
        for (int k = 0; k < NUDGES; k++) {
            float x = p[0] + s * (q[0] - p[0]) + nudges[k] * (q[1] - p[1]);
            float y = p[1] + s * (q[1] - p[1]) - nudges[k] * (q[0] - p[0]);
            float z = p[2] + s * (q[2] - p[2]);
            float ox = x + 0.3f, oy = y + 0.7f, oz = 3;
            if (hit_id(scene, ox, oy, oz, x - ox, y - oy, z - oz) == KDRT_INVALID_GEOMETRY_ID)
                misses++;
        }
    }
    return misses;
}

static void watertight(void)
{
    static const enum KDRTSceneFlags modes[2] = {KDRT_SCENE_FLAG_NONE, KDRT_SCENE_FLAG_ROBUST};
    static const char *names[2] = {"default", "robust"};
    for (int m = 0; m < 2; m++) {
        KDRTScene scene = scene_of(new_quads(strip_vertices, 6, strip_indices, 2), modes[m]);
        char what[160];
        unsigned diagonals = sweep_misses(scene, 1, 3) + sweep_misses(scene, 4, 2);
        snprintf(what, sizeof what, "%s mode: %d rays through each quad's diagonal v1-v3 all hit", names[m],
                 SWEEP * NUDGES);
#ifdef KDRT_TEST_AGAINST_EMBREE
        /* Embree's default quad test (Moeller-Trumbore) is not watertight: rays slip
         * through the diagonal (74 and 23 of these with SSE2). Its robust mode is
         * watertight, and so are both of kdrt's. */
        if (modes[m] == KDRT_SCENE_FLAG_NONE)
            printf("note %s: %u missed on Embree, whose default quad test is not watertight\n", what, diagonals);
        else
            CHECK_EQ_U(diagonals, 0, what);
#else
        CHECK_EQ_U(diagonals, 0, what);
#endif
        snprintf(what, sizeof what, "%s mode: %d rays through the edge the quads share all hit", names[m],
                 SWEEP * NUDGES);
        CHECK_EQ_U(sweep_misses(scene, 1, 2), 0, what);
        kdrtReleaseScene(scene);
    }
}

/*
 * kdrtInterpolate over quad 1's corners (one quad, vertices 0..3) and an
 * attribute that is not affine over it: a2 = (70, 700), where the affine
 * value would be a1 + a3 - a0 = (40, 400). Embree interpolates each half
 * linearly: where u + v <= 1, P = (1-u-v) a0 + u a1 + v a3 with dP/du =
 * a1 - a0 and dP/dv = a3 - a0; elsewhere P = (u+v-1) a2 + (1-u) a3 + (1-v) a1
 * with dP/du = a2 - a3 and dP/dv = a2 - a1. (Bilinear interpolation would
 * give 33.75 at (0.75, 0.5) where this gives 30.)
 */
static const float corner_vertices[] = {0, 0, 1, 4, 0, 1, 5, 3, 1, 0, 2, 1};
static const unsigned corner_quad[] = {0, 1, 2, 3};
static const float attribute[] = {0, 0, 10, 100, 70, 700, 30, 300};

static void interpolate_at(KDRTGeometry g, enum KDRTBufferType type, float u, float v, float out[3][3], unsigned count)
{
    struct KDRTInterpolateArguments args;
    memset(&args, 0, sizeof args);
    args.geometry = g;
    args.primID = 0;
    args.u = u;
    args.v = v;
    args.bufferType = type;
    args.bufferSlot = 0;
    args.P = out[0];
    args.dPdu = out[1];
    args.dPdv = out[2];
    args.valueCount = count;
    kdrtInterpolate(&args);
}

static void interpolation(void)
{
    KDRTGeometry g = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_QUAD);
    kdrtSetGeometryVertexAttributeCount(g, 1);
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, corner_vertices, 0,
                                3 * sizeof(float), 4);
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT4, corner_quad, 0, 4 * sizeof(unsigned),
                                1);
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0, KDRT_FORMAT_FLOAT2, attribute, 0,
                                2 * sizeof(float), 4);
    kdrtCommitGeometry(g);
    expect_no_error(device, "a quad geometry with a vertex attribute");

    float out[3][3];
    interpolate_at(g, KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0.25f, 0.25f, out, 2);
    CHECK_NEAR(out[0][0], 10, 1e-5, "first half: the attribute, linear over (a0, a1, a3)");
    CHECK_NEAR(out[0][1], 100, 1e-4, "first half: its second component");
    CHECK_NEAR(out[1][0], 10, 1e-5, "first half: dP/du = a1 - a0");
    CHECK_NEAR(out[2][1], 300, 1e-4, "first half: dP/dv = a3 - a0");
    interpolate_at(g, KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0.75f, 0.5f, out, 2);
    CHECK_NEAR(out[0][0], 30, 1e-5, "second half: linear over (a2, a3, a1), not bilinear");
    CHECK_NEAR(out[0][1], 300, 1e-4, "second half: its second component");
    CHECK_NEAR(out[1][0], 40, 1e-5, "second half: dP/du = a2 - a3");
    CHECK_NEAR(out[1][1], 400, 1e-4, "second half: dP/du, second component");
    CHECK_NEAR(out[2][0], 60, 1e-5, "second half: dP/dv = a2 - a1");
    CHECK_NEAR(out[2][1], 600, 1e-4, "second half: dP/dv, second component");
    interpolate_at(g, KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0.5f, 0.5f, out, 2);
    CHECK_NEAR(out[1][0], 10, 1e-5, "u + v = 1 is the first half (its derivatives)");

    /* The positions interpolate to the points the rays of hits_on_both_halves meet. */
    for (size_t i = 0; i < POINTS; i++) {
        interpolate_at(g, KDRT_BUFFER_TYPE_VERTEX, points[i].u, points[i].v, out, 3);
        char what[128];
        snprintf(what, sizeof what, "the vertex buffer interpolates at (%g, %g) to the point a ray meets there",
                 points[i].u, points[i].v);
        CHECK(fabsf(out[0][0] - points[i].x) <= 1e-5 && fabsf(out[0][1] - points[i].y) <= 1e-5 &&
                  fabsf(out[0][2] - 1) <= 1e-6,
              what);
    }

    unsigned prims[2] = {0, 0};
    float us[2] = {0.25f, 0.75f}, vs[2] = {0.25f, 0.5f}, values[4], du[4], dv[4];
    struct KDRTInterpolateNArguments n;
    memset(&n, 0, sizeof n);
    n.geometry = g;
    n.primIDs = prims;
    n.u = us;
    n.v = vs;
    n.N = 2;
    n.bufferType = KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE;
    n.P = values;
    n.dPdu = du;
    n.dPdv = dv;
    n.valueCount = 2;
    kdrtInterpolateN(&n);
    CHECK_NEAR(values[0], 10, 1e-5, "kdrtInterpolateN: location 0 (first half)");
    CHECK_NEAR(values[1], 30, 1e-5, "kdrtInterpolateN: location 1 (second half)");
    CHECK_NEAR(values[3], 300, 1e-4, "kdrtInterpolateN: location 1, value 1 at index N + 1");
    CHECK_NEAR(du[1], 40, 1e-5, "kdrtInterpolateN: the second half's dP/du");
    CHECK_NEAR(dv[1], 60, 1e-5, "kdrtInterpolateN: the second half's dP/dv");
    CHECK_NEAR(dv[0], 30, 1e-5, "kdrtInterpolateN: the first half's dP/dv");
    expect_no_error(device, "interpolation on quads");
    kdrtReleaseGeometry(g);
}

/*
 * A triangle stored in a quad mesh, v0 v1 v2 v2: the first half is the
 * triangle with its own barycentrics, the second has no area and is never
 * hit.
 */
static const float tri_vertices[] = {0, 0, 1, 2, 0, 1, 0, 2, 1};
static const unsigned tri_quad[] = {0, 1, 2, 2};

static void degenerate_quad(void)
{
    KDRTScene scene = scene_of(new_quads(tri_vertices, 3, tri_quad, 1), KDRT_SCENE_FLAG_NONE);
    struct KDRTRayHit rh = ray_toward(0.5f, 1.0f, 3, 0, 0, -1);
    CHECK_EQ_U(trace(scene, &rh), 0, "a quad v0 v1 v2 v2 is the triangle v0 v1 v2");
    CHECK_EQ_U(rh.hit.primID, 0, "its primID");
    CHECK_NEAR(rh.hit.u, 0.25, UV_TOLERANCE, "u is the triangle's weight of v1");
    CHECK_NEAR(rh.hit.v, 0.5, UV_TOLERANCE, "v is the triangle's weight of v2");
    CHECK_NEAR(rh.hit.Ng_z, 4, NG_TOLERANCE, "Ng is the triangle's");
    CHECK_EQ_U(hit_id(scene, 1.5f, 1.5f, 3, 0, 0, -1), KDRT_INVALID_GEOMETRY_ID,
               "outside the triangle, where a quad's fourth corner would be, a miss");
    kdrtReleaseScene(scene);
}

/* The filter sees quad hits: it records the last primID, u and v it was shown. */
enum { HIT_U = 3, HIT_V = 4, HIT_PRIM_ID = 5 };
static unsigned filter_calls, filter_prim;
static float filter_u, filter_v;

static void record_filter(const struct KDRTFilterFunctionNArguments *args)
{
    for (unsigned i = 0; i < args->N; i++) {
        if (args->valid[i] == 0)
            continue;
        filter_calls++;
        const float *hit = (const float *)args->hit;
        filter_u = hit[HIT_U * args->N + i];
        filter_v = hit[HIT_V * args->N + i];
        memcpy(&filter_prim, &hit[HIT_PRIM_ID * args->N + i], sizeof filter_prim);
    }
}

static void filters_instances_masks(void)
{
    KDRTGeometry g = new_quads(quad_vertices, 8, quad_indices, 2);
    kdrtSetGeometryIntersectFilterFunction(g, record_filter);
    kdrtSetGeometryMask(g, 2);
    kdrtCommitGeometry(g);
    KDRTScene scene = scene_of(g, KDRT_SCENE_FLAG_NONE);
    for (size_t i = 0; i < POINTS; i++) {
        filter_calls = 0;
        struct KDRTRayHit rh = ray_onto(&points[i]);
        trace(scene, &rh);
        CHECK(filter_calls >= 1, "the intersection filter is called on a quad hit");
        CHECK(filter_prim == 1 && fabsf(filter_u - points[i].u) <= UV_TOLERANCE &&
                  fabsf(filter_v - points[i].v) <= UV_TOLERANCE,
              "the filter sees the quad's primID, u and v");
        check_hit(&rh, &points[i], "kdrtIntersect1 with a filter");
        struct KDRTRayHit masked = ray_onto(&points[i]);
        masked.ray.mask = 1;
        CHECK_EQ_U(trace(scene, &masked), KDRT_INVALID_GEOMETRY_ID, "a ray whose mask misses the quads' passes");
    }

    /* The scene instanced, moved by (10, 20, 30): hits report the instance and the quad. */
    KDRTScene top = kdrtNewScene(device);
    KDRTGeometry instance = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_INSTANCE);
    kdrtSetGeometryInstancedScene(instance, scene);
    static const float moved[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 10, 20, 30};
    kdrtSetGeometryTransform(instance, 0, KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR, moved);
    kdrtCommitGeometry(instance);
    kdrtAttachGeometryByID(top, instance, 5);
    kdrtReleaseGeometry(instance);
    kdrtCommitScene(top);
    for (size_t i = 0; i < POINTS; i++) {
        filter_calls = 0;
        struct KDRTRayHit rh = ray_toward(points[i].x + 10, points[i].y + 20, 33, 0, 0, -1);
        trace(top, &rh);
        CHECK_EQ_U(rh.hit.instID[0], 5, "a hit through the instance names it");
        check_hit(&rh, &points[i], "through an instance");
        CHECK(filter_calls >= 1 && filter_prim == 1 && fabsf(filter_u - points[i].u) <= UV_TOLERANCE,
              "the instanced geometry's filter sees the quad's hit");
    }
    expect_no_error(device, "filters, masks and instances of quads");
    kdrtReleaseScene(top);
    kdrtReleaseScene(scene);
}

/* A user primitive far from the quads, whose callbacks find nothing: a scene with user
 * geometry answers its quads' hits as one without. */
static void far_bounds(const struct KDRTBoundsFunctionArguments *args)
{
    args->bounds_o->lower_x = args->bounds_o->lower_y = args->bounds_o->lower_z = 1000;
    args->bounds_o->upper_x = args->bounds_o->upper_y = args->bounds_o->upper_z = 1001;
}
static void find_nothing(const struct KDRTIntersectFunctionNArguments *args)
{
    (void)args;
}
static void block_nothing(const struct KDRTOccludedFunctionNArguments *args)
{
    (void)args;
}

static void beside_user_geometry(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry quads = new_quads(quad_vertices, 8, quad_indices, 2);
    kdrtAttachGeometryByID(scene, quads, 0);
    kdrtReleaseGeometry(quads);
    KDRTGeometry user = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_USER);
    kdrtSetGeometryUserPrimitiveCount(user, 1);
    kdrtSetGeometryBoundsFunction(user, far_bounds, NULL);
    kdrtSetGeometryIntersectFunction(user, find_nothing);
    kdrtSetGeometryOccludedFunction(user, block_nothing);
    kdrtCommitGeometry(user);
    kdrtAttachGeometryByID(scene, user, 1);
    kdrtReleaseGeometry(user);
    kdrtCommitScene(scene);
    expect_no_error(device, "a scene of quads and a user geometry");
    for (size_t i = 0; i < POINTS; i++) {
        struct KDRTRayHit rh = ray_onto(&points[i]);
        trace(scene, &rh);
        check_hit(&rh, &points[i], "beside a user geometry");
    }
    kdrtReleaseScene(scene);
}

/* The index buffer takes UINT4 only; its stride is not compared with the format. */
static void index_formats(void)
{
    KDRTGeometry g = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_QUAD);
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, quad_indices, 0, 3 * sizeof(unsigned),
                                2);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "format", "a UINT3 index buffer on a quad geometry");
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_FLOAT4, quad_indices, 0, 4 * sizeof(unsigned),
                                2);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "format", "a FLOAT4 index buffer on a quad geometry");
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT4, quad_indices, 0, 12, 2);
    expect_no_error(device, "a UINT4 index buffer with byteStride 12 (items overlapping), as Embree takes it");
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT4, quad_indices, 0, 18, 2);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "byteStride", "byteStride 18, not a multiple of 4");
    kdrtReleaseGeometry(g);

    KDRTGeometry t = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetSharedGeometryBuffer(t, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT4, quad_indices, 0, 4 * sizeof(unsigned),
                                2);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "format", "a UINT4 index buffer on a triangle geometry");
    kdrtReleaseGeometry(t);
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    hits_on_both_halves();
    packets();
    watertight();
    interpolation();
    degenerate_quad();
    filters_instances_masks();
    beside_user_geometry();
    index_formats();
    kdrtReleaseDevice(device);
    return check_summary();
}
