/*
 * api_packets.c: kdrtIntersect4/8/16 and kdrtOccluded4/8/16.
 *
 * A lane is active only when its valid word is -1; an active lane ends as
 * the single-ray query (kdrtIntersect1, kdrtOccluded1) leaves the same ray
 * (IDs exactly, floats to 1e-5 relative), and an inactive lane is neither
 * written (its bytes, filled with a pattern, stay as they were) nor read
 * (that pattern is not a valid ray). Random valid masks and ray masks, two
 * geometries with different masks, packets of 4, 8 and 16.
 *
 * The packet layouts are read generically: a KDRTRayHitW is 20 fields of W
 * 4-byte lanes (12 of the ray, 8 of the hit), field f of lane i at word
 * f * W + i; a KDRTRayHit is the same 20 fields, one lane.
 *
 * These checks are Embree 3's own behaviour (run with
 * -DKDRT_TEST_AGAINST_EMBREE), on the input Embree defines (see
 * make_inactive); the misaligned and NULL pointer checks and the device
 * properties are kdrt's own (Debian's Embree asserts on them).
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include <stdint.h>

#include "check.h"

#define FIELDS 20
#define RAY_FIELDS 12
#define TNEAR 3
#define TFAR 8
#define MASK 9
#define GEOM_ID 18
#define MAX_W 16
#define GRID 8
#define PATTERN 0xABABABABu

static KDRTDevice device;
static float vertices[2][(GRID + 1) * (GRID + 1) * 3];
static unsigned indices[GRID * GRID * 2 * 3];

/* Two grids of GRID x GRID unit squares (two triangles each), at z = 0
 * (geometry 0, mask 1) and z = 1 (geometry 1, mask 2). */
static KDRTScene build_scene(void)
{
    KDRTScene scene = kdrtNewScene(device);
    for (int layer = 0; layer < 2; layer++) {
        for (int y = 0; y <= GRID; y++)
            for (int x = 0; x <= GRID; x++) {
                float *v = &vertices[layer][3 * (y * (GRID + 1) + x)];
                v[0] = (float)x, v[1] = (float)y, v[2] = (float)layer;
            }
    }
    unsigned *i = indices;
    for (unsigned y = 0; y < GRID; y++)
        for (unsigned x = 0; x < GRID; x++) {
            unsigned a = y * (GRID + 1) + x, b = a + 1, c = a + GRID + 1, d = c + 1;
            *i++ = a, *i++ = b, *i++ = d;
            *i++ = a, *i++ = d, *i++ = c;
        }
    for (int layer = 0; layer < 2; layer++) {
        KDRTGeometry g = new_triangles(device, vertices[layer], (GRID + 1) * (GRID + 1), indices, GRID * GRID * 2);
        kdrtSetGeometryMask(g, 1u << layer);
        kdrtCommitGeometry(g);
        kdrtAttachGeometry(scene, g);
        kdrtReleaseGeometry(g);
    }
    kdrtCommitScene(scene);
    return scene;
}

static uint32_t rng_state = 12345;
static uint32_t next_random(void)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return rng_state >> 8;
}

/* A coordinate inside a grid cell, away from its edges and its diagonal. */
static float cell_point(float *other)
{
    float cell = (float)(next_random() % GRID);
    float a = 0.1f + 0.35f * (float)(next_random() % 1000) / 1000.0f;
    float b = a + 0.1f + 0.35f * (float)(next_random() % 1000) / 1000.0f;
    int swap = next_random() % 2;
    *other = cell + (swap ? a : b);
    return (float)(next_random() % GRID) + (swap ? b : a);
}

/* The 20 fields of a single ray toward the grids from below or above, with
 * a random ray mask, and an empty hit with patterned fields. */
static void random_ray(uint32_t lane[FIELDS])
{
    struct KDRTRayHit rh;
    float y;
    float x = cell_point(&y);
    int up = next_random() % 2;
    rh = ray_toward(x + 0.01f * (float)(next_random() % 5), y, up ? -1.0f : 2.0f, 0.01f, 0.0f, up ? 1.0f : -1.0f);
    rh.ray.mask = 1u + next_random() % 3; /* 1, 2 or 3: either layer, or both */
    if (next_random() % 5 == 0)
        rh.ray.tfar = 1.5f; /* shorter than some hits */
    rh.ray.id = next_random();
    memcpy(lane, &rh, sizeof rh);
    for (int f = RAY_FIELDS; f < FIELDS; f++)
        if (f != GEOM_ID)
            lane[f] = PATTERN;
}

static void intersect_n(int w, const int *valid, KDRTScene scene, struct KDRTIntersectContext *c, void *p)
{
    if (w == 4)
        kdrtIntersect4(valid, scene, c, (struct KDRTRayHit4 *)p);
    else if (w == 8)
        kdrtIntersect8(valid, scene, c, (struct KDRTRayHit8 *)p);
    else
        kdrtIntersect16(valid, scene, c, (struct KDRTRayHit16 *)p);
}

static void occluded_n(int w, const int *valid, KDRTScene scene, struct KDRTIntersectContext *c, void *p)
{
    if (w == 4)
        kdrtOccluded4(valid, scene, c, (struct KDRTRay4 *)p);
    else if (w == 8)
        kdrtOccluded8(valid, scene, c, (struct KDRTRay8 *)p);
    else
        kdrtOccluded16(valid, scene, c, (struct KDRTRay16 *)p);
}

static float as_float(uint32_t bits)
{
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

/*
 * The inactive lanes. kdrt never reads one: any valid word but -1 leaves a
 * lane inactive, and its bytes stay the pattern, which is no valid ray
 * (tnear < 0). Embree's valid mask is -1 or 0 only, and where it emulates a
 * packet (rtcIntersect16 on a machine without AVX-512 runs as a ray stream)
 * it also takes a lane for active unless tnear > tfar, the stream API's
 * inactive ray, and asserts that an active lane has tnear >= 0. So Embree's
 * inactive lanes are 0 with a disabled ray: input it defines.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#define OTHER_INACTIVE_WORD 0
static uint32_t as_bits(float f)
{
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    return bits;
}

static void make_inactive(uint32_t *words, int w, int i)
{
    words[TNEAR * w + i] = as_bits(2.0f);
    words[TFAR * w + i] = as_bits(1.0f);
}
#else
#define OTHER_INACTIVE_WORD 1
static void make_inactive(uint32_t *words, int w, int i)
{
    (void)words, (void)w, (void)i;
}
#endif

/* Field f of two lanes agree: floats to 1e-5 relative (tfar, Ng, u, v), the rest exactly. */
static int field_agrees(int f, uint32_t a, uint32_t b)
{
    int is_float = f == TFAR || (f >= RAY_FIELDS && f < RAY_FIELDS + 5);
    if (a == b || !is_float)
        return a == b;
    float x = as_float(a), y = as_float(b);
    return fabsf(x - y) <= 1e-5f * fmaxf(fabsf(x), fabsf(y));
}

/* One packet of width w with a random valid mask, closest hit or occlusion. */
static void one_packet(KDRTScene scene, int w, int occlusion, int *failures, int *active_hits)
{
    static struct KDRTRayHit16 storage; /* 64-byte aligned by its type */
    static int valid[MAX_W] __attribute__((aligned(64)));
    uint32_t words[FIELDS * MAX_W], before[FIELDS * MAX_W];
    uint32_t lanes[MAX_W][FIELDS];
    int fields = occlusion ? RAY_FIELDS : FIELDS;
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);

    memset(words, 0xAB, sizeof words);
    for (int i = 0; i < w; i++) {
        uint32_t r = next_random() % 4;
        valid[i] = r < 2 ? -1 : (r == 2 ? 0 : OTHER_INACTIVE_WORD);
        random_ray(lanes[i]);
        if (valid[i] == -1)
            for (int f = 0; f < fields; f++)
                words[f * w + i] = lanes[i][f];
        else
            make_inactive(words, w, i);
    }
    memcpy(before, words, sizeof words);
    memcpy(&storage, words, sizeof(uint32_t) * fields * w);
    if (occlusion)
        occluded_n(w, valid, scene, &context, &storage);
    else
        intersect_n(w, valid, scene, &context, &storage);
    memcpy(words, &storage, sizeof(uint32_t) * fields * w);

    for (int i = 0; i < w; i++) {
        uint32_t expected[FIELDS] = {0};
        if (valid[i] == -1) {
            struct KDRTRayHit rh;
            memcpy(&rh, lanes[i], sizeof rh);
            if (occlusion)
                kdrtOccluded1(scene, &context, &rh.ray);
            else
                kdrtIntersect1(scene, &context, &rh);
            memcpy(expected, &rh, sizeof rh);
            *active_hits += occlusion ? rh.ray.tfar == -INFINITY : rh.hit.geomID != KDRT_INVALID_GEOMETRY_ID;
        }
        for (int f = 0; f < fields; f++) {
            uint32_t got = words[f * w + i];
            int ok = valid[i] == -1 ? field_agrees(f, got, expected[f]) : got == before[f * w + i];
            if (!ok) {
                if (*failures < 5)
                    printf("       W=%d %s lane %d (valid %d) field %d: 0x%08x, expected 0x%08x\n", w,
                           occlusion ? "occluded" : "intersect", i, valid[i], f, (unsigned)got,
                           (unsigned)(valid[i] == -1 ? expected[f] : before[f * w + i]));
                (*failures)++;
            }
        }
    }
}

static void lanes_match_single_rays(KDRTScene scene)
{
    static const int widths[] = {4, 8, 16};
    for (int k = 0; k < 3; k++)
        for (int occlusion = 0; occlusion < 2; occlusion++) {
            int failures = 0, hits = 0;
            for (int n = 0; n < 200; n++)
                one_packet(scene, widths[k], occlusion, &failures, &hits);
            char what[160];
            snprintf(what, sizeof what, "%s%d: active lanes as single rays, inactive lanes untouched",
                     occlusion ? "kdrtOccluded" : "kdrtIntersect", widths[k]);
            CHECK_EQ_U(failures, 0, what);
            snprintf(what, sizeof what, "%s%d: many active lanes hit (%d)",
                     occlusion ? "kdrtOccluded" : "kdrtIntersect", widths[k], hits);
            CHECK(hits > 200, what);
        }
    expect_no_error(device, "packets of valid rays");
}

#ifndef KDRT_TEST_AGAINST_EMBREE
static void bad_pointers(KDRTScene scene)
{
    static struct KDRTRayHit16 storage[2];
    static int valid[2 * MAX_W] __attribute__((aligned(64)));
    for (int i = 0; i < 2 * MAX_W; i++)
        valid[i] = -1;
    char *base = (char *)storage;
    struct error_log log;
    error_log_reset(&log);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log);

    kdrtIntersect4(valid, scene, NULL, (struct KDRTRayHit4 *)(base + 4));
    expect_error(device, &log, KDRT_ERROR_INVALID_ARGUMENT, "packet", "kdrtIntersect4, packet not 16-byte aligned");
    kdrtIntersect8(valid, scene, NULL, (struct KDRTRayHit8 *)(base + 16));
    expect_error(device, &log, KDRT_ERROR_INVALID_ARGUMENT, "packet", "kdrtIntersect8, packet not 32-byte aligned");
    kdrtIntersect16(valid + 8, scene, NULL, storage);
    expect_error(device, &log, KDRT_ERROR_INVALID_ARGUMENT, "valid", "kdrtIntersect16, valid not 64-byte aligned");
    kdrtOccluded16(NULL, scene, NULL, &storage[0].ray);
    expect_error(device, &log, KDRT_ERROR_INVALID_ARGUMENT, "valid", "kdrtOccluded16, NULL valid");
    kdrtOccluded4(valid, scene, NULL, NULL);
    expect_error(device, &log, KDRT_ERROR_INVALID_ARGUMENT, "packet", "kdrtOccluded4, NULL ray");
    kdrtOccluded8(valid, NULL, NULL, (struct KDRTRay8 *)base);
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "scene", "kdrtOccluded8, NULL scene");
    static const char zeros[sizeof storage];
    CHECK(memcmp(storage, zeros, sizeof storage) == 0, "refused calls write nothing");
    kdrtSetDeviceErrorFunction(device, NULL, NULL);

    CHECK_EQ_U(kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED), 1, "packets of 4");
    CHECK_EQ_U(kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED), 1, "packets of 8");
    CHECK_EQ_U(kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED), 1, "packets of 16");
}
#endif

int main(void)
{
    device = new_test_device();
    KDRTScene scene = build_scene();
    expect_no_error(device, "building the scene");
    lanes_match_single_rays(scene);
#ifndef KDRT_TEST_AGAINST_EMBREE
    bad_pointers(scene);
#endif
    kdrtReleaseScene(scene);
    kdrtReleaseDevice(device);
    return check_summary();
}
