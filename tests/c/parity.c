/*
 * parity.c: ray-by-ray parity of kdrt against Embree 3 on one scene.
 *
 * Usage: parity SCENE_NAME MESH_FILE RAYS_FILE [low|medium|high [KDRT_CONFIG [EMBREE_CONFIG]]]
 *
 * Reads a triangle mesh and a set of rays written by tests/parity.rs (formats below), builds the
 * scene in Embree (rtc* calls) and in kdrt (the same calls with the kdrt prefix) at the given
 * build quality (scene and geometry quality both set, as Embree's documentation asks; default
 * medium; kdrt maps each to a builder preset), each device made with its configuration string
 * (empty for the default; `isa=NAME` forces an instruction-set path), traces every ray through
 * both, and compares them ray by ray:
 *
 *   - closest-hit kinds (primary, diffuse, random): rtcIntersect1 / kdrtIntersect1. A ray agrees
 *     when both miss, or both hit with t equal within T_AGREEMENT_RELATIVE.
 *   - occlusion kind (shadow): rtcOccluded1 / kdrtOccluded1. A ray agrees when both give the same
 *     answer (Embree's convention: an occluded ray has tfar set to -inf).
 *
 * Every disagreeing ray on which kdrt reports a hit is checked in double precision: a closest
 * hit must lie on the reported triangle (within HIT_TOLERANCE_RELATIVE of the scene's coordinate
 * magnitude) at a t inside (tnear, tfar]; an occlusion must have some triangle of the mesh on the
 * segment (brute force over the mesh, at most MAX_BRUTE_FORCE_CHECKS rays). Those that fail are
 * "false kdrt hits". The same checks are run on Embree's hits ("checker rejects" of Embree), as a
 * calibration of the checker itself: it should accept every one of them.
 *
 * Output: a table on stdout, one line per ray kind and a total, plus machine-readable lines
 *   PARITY <scene> <kind> <rays> <agree> <disagree> <kdrt_only> <embree_only> <t_diff>
 *          <false_kdrt> <unchecked> <checker_rejects_embree>
 *   TIMING <scene> <engine> <build_s> <primary_s> <shadow_s> <diffuse_s> <random_s>
 *   VERDICT <scene> <pass|fail> <agreement_percent>
 * and, for the first MAX_DETAIL_LINES disagreeing rays, a DISAGREE line with the ray and both
 * answers (for closest hits with the checker's error of each, in units of its tolerance).
 * Exit status: 0 when agreement >= MIN_AGREEMENT_PERCENT and there are no false kdrt hits (and
 * none left unchecked), 1 when parity fails, 2 on a usage, file or API error.
 *
 * File formats (little endian, 4-byte fields, no padding):
 *   mesh: "KDRTMSH1", u32 vertex_count, u32 triangle_count,
 *         vertex_count x f32[3] positions, triangle_count x u32[3] indices.
 *   rays: "KDRTRAY1", u32 count[KIND_COUNT] (primary, shadow, diffuse, random),
 *         then the rays of each kind in that order, each f32 org[3], f32 tnear, f32 dir[3],
 *         f32 tfar, u32 mask.
 *
 * Self-test: compiled with -DPARITY_SELF_TEST (or -DKDRT_TEST_AGAINST_EMBREE), the "kdrt" side is Embree itself (kdrt's names are
 * mapped to Embree's by embree_as_kdrt.h, next to this file), so the harness can be checked end
 * to end without kdrt: it must report 100% agreement and no checker rejects.
 */

#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <embree3/rtcore.h>

#if defined(PARITY_SELF_TEST) || defined(KDRT_TEST_AGAINST_EMBREE)
/* The kdrt API, played by Embree: every kdrt name mapped to its rtc twin. KDRT_TEST_AGAINST_EMBREE
 * is the switch of the other C tests (tests/common/c_program.rs, Backend::Embree); it does the same. */
#include "embree_as_kdrt.h"
#ifndef kdrtSetSceneBuildQuality
#define kdrtSetSceneBuildQuality rtcSetSceneBuildQuality
#define kdrtSetGeometryBuildQuality rtcSetGeometryBuildQuality
#define KDRTBuildQuality RTCBuildQuality
#endif
#define KDRT_ENGINE_NAME "kdrt(=embree)"
#else
#include "kdrt.h"
#define KDRT_ENGINE_NAME "kdrt"
#endif

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "parity.c reads little-endian files with native loads"
#endif

/* ---- constants -------------------------------------------------------------------------- */

/* Two hits agree when |t_embree - t_kdrt| <= this times the larger t. */
#define T_AGREEMENT_RELATIVE 1e-4
/* Pass threshold: the percentage of rays (all kinds together) that must agree on every scene. */
#define MIN_AGREEMENT_PERCENT 99.99
/* Checker slack, relative to the largest coordinate magnitude of the ray origin, the hit point
 * and the triangle: how far (in world units) a hit point may be off the triangle's plane or
 * outside its edges. A float hit point is off by about 1e-7 of that; a wrong hit by far more. */
#define HIT_TOLERANCE_RELATIVE 1e-6
/* At most this many occlusion disagreements per scene are checked by brute force over the mesh;
 * the rest count as "unchecked", which fails the scene (so many disagreements would fail the
 * agreement threshold anyway on the 1e6 rays a scene gets). */
#define MAX_BRUTE_FORCE_CHECKS 256
/* Calibration: this many of Embree's occluded shadow rays are brute-forced per scene. */
#define CALIBRATION_OCCLUSION_SAMPLES 32
/* At most this many disagreeing rays per scene are printed in full (DISAGREE lines). */
#define MAX_DETAIL_LINES 20
/* The geometry ID the single mesh gets in both scenes (the first ID of an empty scene). */
#define MESH_GEOMETRY_ID 0u

#define MESH_MAGIC "KDRTMSH1"
#define RAYS_MAGIC "KDRTRAY1"
#define MAGIC_LENGTH 8

#define EXIT_PARITY_FAILED 1
#define EXIT_ERROR 2

/* The build quality both engines build at (0 low, 1 medium, 2 high: the values of both APIs'
 * enums), from the optional fourth argument. */
static int build_quality = 1;

/* The configuration strings of kdrt's and Embree's devices (e.g. "isa=scalar" to force a
 * leaf-test path, "isa=avx" an Embree ISA), the optional fifth and sixth arguments; NULL or
 * empty, the default. */
static const char* kdrt_config = NULL;
static const char* embree_config = NULL;
static const char* const QUALITY_NAMES[] = {"low", "medium", "high"};

/* ---- data ------------------------------------------------------------------------------- */

enum RayKind { KIND_PRIMARY, KIND_SHADOW, KIND_DIFFUSE, KIND_RANDOM, KIND_COUNT };
static const char* const KIND_NAMES[KIND_COUNT] = {"primary", "shadow", "diffuse", "random"};

static int is_occlusion_kind(int kind) { return kind == KIND_SHADOW; }

/* One ray as stored in the rays file. */
typedef struct RayRecord {
  float org[3];
  float tnear;
  float dir[3];
  float tfar;
  uint32_t mask;
} RayRecord;
_Static_assert(sizeof(RayRecord) == 36, "RayRecord must match the file's 36-byte record");

typedef struct Mesh {
  uint32_t vertex_count;
  uint32_t triangle_count;
  float* positions;   /* 3 floats a vertex, plus one float of padding Embree may read past */
  uint32_t* indices;  /* 3 a triangle */
} Mesh;

typedef struct RaySet {
  uint32_t count[KIND_COUNT];
  RayRecord* rays[KIND_COUNT];
} RaySet;

/* What one engine answered for one ray. For occlusion, `hit` means "occluded" and t is unused. */
typedef struct Outcome {
  float t;
  unsigned int geom_id;
  unsigned int prim_id;
  int hit;
} Outcome;

/* Timings of one engine, in seconds. */
typedef struct Timing {
  double build;
  double trace[KIND_COUNT];
} Timing;

/* Counters of one ray kind. */
typedef struct Tally {
  uint64_t rays, agree, disagree, kdrt_only, embree_only, t_diff, false_kdrt, unchecked;
  uint64_t checker_rejects_embree;
} Tally;

/* ---- small helpers ---------------------------------------------------------------------- */

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void* checked_malloc(size_t bytes) {
  void* p = malloc(bytes ? bytes : 1);
  if (!p) {
    fprintf(stderr, "parity: out of memory (%zu bytes)\n", bytes);
    exit(EXIT_ERROR);
  }
  return p;
}

/* Reads exactly `bytes` or reports which file fell short. Returns 0 on success. */
static int read_exact(FILE* f, void* dst, size_t bytes, const char* path) {
  if (bytes && fread(dst, 1, bytes, f) != bytes) {
    fprintf(stderr, "parity: %s: file is truncated\n", path);
    return -1;
  }
  return 0;
}

static int read_magic(FILE* f, const char* magic, const char* path) {
  char found[MAGIC_LENGTH];
  if (read_exact(f, found, MAGIC_LENGTH, path)) return -1;
  if (memcmp(found, magic, MAGIC_LENGTH) != 0) {
    fprintf(stderr, "parity: %s: not a %s file\n", path, magic);
    return -1;
  }
  return 0;
}

/* ---- reading the inputs ----------------------------------------------------------------- */

static int read_mesh(const char* path, Mesh* mesh) {
  FILE* f = fopen(path, "rb");
  if (!f) { perror(path); return -1; }
  int status = read_magic(f, MESH_MAGIC, path);
  if (!status) status = read_exact(f, &mesh->vertex_count, sizeof(uint32_t), path);
  if (!status) status = read_exact(f, &mesh->triangle_count, sizeof(uint32_t), path);
  if (!status) {
    size_t position_floats = 3 * (size_t)mesh->vertex_count;
    mesh->positions = checked_malloc((position_floats + 1) * sizeof(float));
    mesh->positions[position_floats] = 0.0f;
    mesh->indices = checked_malloc(3 * (size_t)mesh->triangle_count * sizeof(uint32_t));
    status = read_exact(f, mesh->positions, position_floats * sizeof(float), path);
    if (!status)
      status = read_exact(f, mesh->indices, 3 * (size_t)mesh->triangle_count * sizeof(uint32_t), path);
  }
  fclose(f);
  return status;
}

static int read_rays(const char* path, RaySet* set) {
  FILE* f = fopen(path, "rb");
  if (!f) { perror(path); return -1; }
  int status = read_magic(f, RAYS_MAGIC, path);
  if (!status) status = read_exact(f, set->count, sizeof(set->count), path);
  for (int kind = 0; kind < KIND_COUNT && !status; ++kind) {
    set->rays[kind] = checked_malloc((size_t)set->count[kind] * sizeof(RayRecord));
    status = read_exact(f, set->rays[kind], (size_t)set->count[kind] * sizeof(RayRecord), path);
  }
  fclose(f);
  return status;
}

/* ---- the two engines -------------------------------------------------------------------- */

/*
 * DEFINE_ENGINE(NAME, fn, TY, CONFIG) defines `int NAME(const Mesh*, const RaySet*, Outcome* out[],
 * Timing*)`, which builds the mesh as a triangle geometry with shared buffers in a new device
 * and scene of the API whose functions start with `fn` and types with `TY` (rtc/RTC or
 * kdrt/KDRT), traces every ray, and stores one Outcome per ray in out[kind][i]. One body serves
 * both APIs: their types are distinct but have the same shape, and the harness must call each
 * exactly the same way. Returns 0, or -1 after printing the device error.
 */
#define DEFINE_ENGINE(NAME, fn, TY, CONFIG)                                                     \
  static int NAME##_check(TY##Device device, const char* step) {                               \
    int error = (int)fn##GetDeviceError(device);                                                \
    if (error != (int)TY##_ERROR_NONE) {                                                        \
      fprintf(stderr, "parity: %s: %s failed with error %d\n", #fn, step, error);               \
      return -1;                                                                                \
    }                                                                                           \
    return 0;                                                                                   \
  }                                                                                             \
                                                                                                \
  static TY##Scene NAME##_build(TY##Device device, const Mesh* mesh) {                          \
    TY##Scene scene = fn##NewScene(device);                                                     \
    fn##SetSceneBuildQuality(scene, (enum TY##BuildQuality)build_quality);                     \
    TY##Geometry geometry = fn##NewGeometry(device, TY##_GEOMETRY_TYPE_TRIANGLE);               \
    fn##SetSharedGeometryBuffer(geometry, TY##_BUFFER_TYPE_VERTEX, 0, TY##_FORMAT_FLOAT3,       \
                                mesh->positions, 0, 3 * sizeof(float), mesh->vertex_count);     \
    fn##SetSharedGeometryBuffer(geometry, TY##_BUFFER_TYPE_INDEX, 0, TY##_FORMAT_UINT3,         \
                                mesh->indices, 0, 3 * sizeof(uint32_t), mesh->triangle_count);  \
    fn##SetGeometryBuildQuality(geometry, (enum TY##BuildQuality)build_quality);               \
    fn##CommitGeometry(geometry);                                                               \
    unsigned int id = fn##AttachGeometry(scene, geometry);                                      \
    fn##ReleaseGeometry(geometry);                                                              \
    fn##CommitScene(scene);                                                                     \
    if (id != MESH_GEOMETRY_ID)                                                                 \
      fprintf(stderr, "parity: %s: geometry got ID %u, expected %u\n", #fn, id,                 \
              MESH_GEOMETRY_ID);                                                                \
    return scene;                                                                               \
  }                                                                                             \
                                                                                                \
  static Outcome NAME##_intersect(TY##Scene scene, const RayRecord* r) {                        \
    struct TY##IntersectContext context;                                                        \
    fn##InitIntersectContext(&context);                                                         \
    struct TY##RayHit rh;                                                                       \
    memset(&rh, 0, sizeof rh);                                                                  \
    rh.ray.org_x = r->org[0], rh.ray.org_y = r->org[1], rh.ray.org_z = r->org[2];               \
    rh.ray.dir_x = r->dir[0], rh.ray.dir_y = r->dir[1], rh.ray.dir_z = r->dir[2];               \
    rh.ray.tnear = r->tnear, rh.ray.tfar = r->tfar, rh.ray.mask = r->mask;                      \
    rh.hit.geomID = TY##_INVALID_GEOMETRY_ID;                                                   \
    rh.hit.primID = TY##_INVALID_GEOMETRY_ID;                                                   \
    fn##Intersect1(scene, &context, &rh);                                                       \
    Outcome o = {rh.ray.tfar, rh.hit.geomID, rh.hit.primID,                                     \
                 rh.hit.geomID != TY##_INVALID_GEOMETRY_ID};                                    \
    return o;                                                                                   \
  }                                                                                             \
                                                                                                \
  static Outcome NAME##_occluded(TY##Scene scene, const RayRecord* r) {                         \
    struct TY##IntersectContext context;                                                        \
    fn##InitIntersectContext(&context);                                                         \
    struct TY##Ray ray;                                                                         \
    memset(&ray, 0, sizeof ray);                                                                \
    ray.org_x = r->org[0], ray.org_y = r->org[1], ray.org_z = r->org[2];                        \
    ray.dir_x = r->dir[0], ray.dir_y = r->dir[1], ray.dir_z = r->dir[2];                        \
    ray.tnear = r->tnear, ray.tfar = r->tfar, ray.mask = r->mask;                               \
    fn##Occluded1(scene, &context, &ray);                                                       \
    Outcome o = {NAN, TY##_INVALID_GEOMETRY_ID, TY##_INVALID_GEOMETRY_ID,                       \
                 ray.tfar == -INFINITY};                                                        \
    return o;                                                                                   \
  }                                                                                             \
                                                                                                \
  static int NAME(const Mesh* mesh, const RaySet* set, Outcome* out[KIND_COUNT], Timing* time) { \
    TY##Device device = fn##NewDevice(CONFIG);                                                  \
    if (!device) {                                                                              \
      fprintf(stderr, "parity: %s: cannot create a device\n", #fn);                             \
      return -1;                                                                                \
    }                                                                                           \
    double start = now_seconds();                                                               \
    TY##Scene scene = NAME##_build(device, mesh);                                               \
    time->build = now_seconds() - start;                                                        \
    int status = NAME##_check(device, "building the scene");                                    \
    for (int kind = 0; kind < KIND_COUNT && !status; ++kind) {                                  \
      start = now_seconds();                                                                    \
      for (uint32_t i = 0; i < set->count[kind]; ++i)                                           \
        out[kind][i] = is_occlusion_kind(kind) ? NAME##_occluded(scene, &set->rays[kind][i])    \
                                               : NAME##_intersect(scene, &set->rays[kind][i]);  \
      time->trace[kind] = now_seconds() - start;                                                \
      status = NAME##_check(device, KIND_NAMES[kind]);                                          \
    }                                                                                           \
    fn##ReleaseScene(scene);                                                                    \
    fn##ReleaseDevice(device);                                                                  \
    return status;                                                                              \
  }

DEFINE_ENGINE(run_embree, rtc, RTC, embree_config)
DEFINE_ENGINE(run_kdrt, kdrt, KDRT, kdrt_config)

/* ---- the double-precision checker ------------------------------------------------------- */

typedef struct Vec3d { double x, y, z; } Vec3d;

static Vec3d v3(double x, double y, double z) { Vec3d v = {x, y, z}; return v; }
static Vec3d sub(Vec3d a, Vec3d b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static Vec3d add_scaled(Vec3d a, Vec3d b, double s) { return v3(a.x + s * b.x, a.y + s * b.y, a.z + s * b.z); }
static double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static Vec3d cross(Vec3d a, Vec3d b) {
  return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static double length(Vec3d a) { return sqrt(dot(a, a)); }
static double max_abs(Vec3d a) { return fmax(fabs(a.x), fmax(fabs(a.y), fabs(a.z))); }
static Vec3d from_floats(const float* p) { return v3(p[0], p[1], p[2]); }

typedef struct Triangle { Vec3d p0, p1, p2; } Triangle;

static Triangle triangle_of(const Mesh* mesh, uint32_t prim) {
  const uint32_t* i = &mesh->indices[3 * (size_t)prim];
  Triangle t = {from_floats(&mesh->positions[3 * (size_t)i[0]]),
                from_floats(&mesh->positions[3 * (size_t)i[1]]),
                from_floats(&mesh->positions[3 * (size_t)i[2]])};
  return t;
}

/*
 * How far `point` is from triangle `tri`, in world units, as the checker measures it: the larger
 * of its distance to the triangle's plane and, projected onto the plane, its distance outside
 * the farthest edge (0 inside). Degenerate (zero-area) triangles are infinitely far from every
 * point. Barycentrics of the projection q = p0 + u e1 + v e2 are u = ((q - p0) x e2).n / |n|^2
 * and v = (e1 x (q - p0)).n / |n|^2 with n = e1 x e2; a negative weight w_i puts q a distance of
 * -w_i * |n| / |edge opposite i| outside that edge.
 */
static double distance_from_triangle(Triangle tri, Vec3d point) {
  Vec3d e1 = sub(tri.p1, tri.p0), e2 = sub(tri.p2, tri.p0);
  Vec3d n = cross(e1, e2);
  double area2 = length(n);
  if (area2 == 0.0) return INFINITY;
  Vec3d rel = sub(point, tri.p0);
  double plane_distance = dot(rel, n) / area2;
  Vec3d q = add_scaled(rel, n, -plane_distance / area2);
  double u = dot(cross(q, e2), n) / (area2 * area2);
  double v = dot(cross(e1, q), n) / (area2 * area2);
  double w[3] = {1.0 - u - v, u, v};
  double opposite_edge[3] = {length(sub(tri.p2, tri.p1)), length(e2), length(e1)};
  double distance = fabs(plane_distance);
  for (int k = 0; k < 3; ++k)
    if (w[k] < 0.0) distance = fmax(distance, -w[k] * area2 / opposite_edge[k]);
  return distance;
}

/* The checker's tolerance for a ray and triangle, in world units. */
static double hit_tolerance(Triangle tri, Vec3d origin, Vec3d point) {
  double scale = fmax(max_abs(origin), max_abs(point));
  scale = fmax(scale, fmax(max_abs(tri.p0), fmax(max_abs(tri.p1), max_abs(tri.p2))));
  return HIT_TOLERANCE_RELATIVE * scale;
}

/*
 * How wrong the closest hit `o` of ray `r` is, in units of the checker's tolerance: 0 to 1 for a
 * real hit (a valid triangle ID, tnear < t <= tfar, the hit point on that triangle within
 * tolerance), more than 1 otherwise (infinity for a bad ID, t outside the segment, or a
 * degenerate triangle).
 */
static double closest_hit_error(const Mesh* mesh, const RayRecord* r, const Outcome* o) {
  if (o->geom_id != MESH_GEOMETRY_ID || o->prim_id >= mesh->triangle_count) return INFINITY;
  if (!(o->t > r->tnear && o->t <= r->tfar)) return INFINITY;
  Triangle tri = triangle_of(mesh, o->prim_id);
  Vec3d origin = from_floats(r->org);
  Vec3d point = add_scaled(origin, from_floats(r->dir), o->t);
  return distance_from_triangle(tri, point) / hit_tolerance(tri, origin, point);
}

static int closest_hit_is_real(const Mesh* mesh, const RayRecord* r, const Outcome* o) {
  return closest_hit_error(mesh, r, o) <= 1.0;
}

/* True when some triangle crosses the segment (tnear, tfar] of `r`, within the checker's
 * tolerance: brute force over the mesh, in double precision. */
static int segment_is_blocked(const Mesh* mesh, const RayRecord* r) {
  Vec3d origin = from_floats(r->org), dir = from_floats(r->dir);
  double dir_length = length(dir);
  for (uint32_t prim = 0; prim < mesh->triangle_count; ++prim) {
    Triangle tri = triangle_of(mesh, prim);
    Vec3d n = cross(sub(tri.p1, tri.p0), sub(tri.p2, tri.p0));
    double denominator = dot(dir, n);
    if (denominator == 0.0) continue;
    double t = dot(sub(tri.p0, origin), n) / denominator;
    Vec3d point = add_scaled(origin, dir, t);
    double tolerance = hit_tolerance(tri, origin, point);
    double t_slack = tolerance / dir_length;
    if (t <= r->tnear - t_slack || t > r->tfar + t_slack) continue;
    if (distance_from_triangle(tri, point) <= tolerance) return 1;
  }
  return 0;
}

/* ---- comparing ---------------------------------------------------------------------------- */

static int t_agrees(float a, float b) {
  return fabs((double)a - (double)b) <= T_AGREEMENT_RELATIVE * fmax(fabs(a), fabs(b));
}

/* The comparison state of one scene: the mesh the checks read, and the budgets of the costly
 * checks and of the detail lines. */
typedef struct Checker {
  const char* scene;
  const Mesh* mesh;
  int brute_force_left;   /* brute-force occlusion checks of kdrt hits */
  int calibration_left;   /* brute-force occlusion checks of Embree hits */
  int details_left;       /* DISAGREE lines still to print */
} Checker;

/* Checks kdrt's answer on a disagreeing ray; returns 1 when it is a false hit and counts it
 * (or counts it unchecked once the brute-force budget is spent). */
static int check_kdrt_hit(Checker* c, int kind, const RayRecord* r, const Outcome* k, Tally* tally) {
  int is_false = 0;
  if (!is_occlusion_kind(kind)) {
    is_false = !closest_hit_is_real(c->mesh, r, k);
  } else if (c->brute_force_left > 0) {
    --c->brute_force_left;
    is_false = !segment_is_blocked(c->mesh, r);
  } else {
    ++tally->unchecked;
  }
  tally->false_kdrt += is_false;
  return is_false;
}

/* Calibrates the checker on Embree's answer: closest hits always, occlusions on a sample. */
static void check_embree_hit(Checker* c, int kind, const RayRecord* r, const Outcome* e, Tally* tally) {
  if (!e->hit) return;
  if (!is_occlusion_kind(kind)) {
    if (!closest_hit_is_real(c->mesh, r, e)) ++tally->checker_rejects_embree;
  } else if (c->calibration_left > 0) {
    --c->calibration_left;
    if (!segment_is_blocked(c->mesh, r)) ++tally->checker_rejects_embree;
  }
}

/* Prints one disagreeing ray in full (while the detail budget lasts). For closest hits the
 * errors are the checker's measure of each engine's hit, in units of its tolerance (<= 1: real). */
static void print_disagreement(Checker* c, int kind, uint32_t index, const RayRecord* r,
                               const Outcome* e, const Outcome* k, int kdrt_false) {
  if (c->details_left <= 0) return;
  --c->details_left;
  printf("DISAGREE %s %s ray %u org %.9g %.9g %.9g dir %.9g %.9g %.9g tnear %.9g tfar %.9g\n",
         c->scene, KIND_NAMES[kind], index, r->org[0], r->org[1], r->org[2], r->dir[0], r->dir[1],
         r->dir[2], r->tnear, r->tfar);
  if (is_occlusion_kind(kind)) {
    printf("  embree %s, kdrt %s%s\n", e->hit ? "occluded" : "clear", k->hit ? "occluded" : "clear",
           kdrt_false ? " (FALSE: no triangle on the segment)" : "");
    return;
  }
  printf("  embree %s t %.9g prim %u error %.3g | kdrt %s t %.9g prim %u error %.3g%s\n",
         e->hit ? "hit" : "miss", e->t, e->prim_id, e->hit ? closest_hit_error(c->mesh, r, e) : 0.0,
         k->hit ? "hit" : "miss", k->t, k->prim_id, k->hit ? closest_hit_error(c->mesh, r, k) : 0.0,
         kdrt_false ? " (FALSE)" : "");
}

/* Compares one ray's two outcomes and counts the result. */
static void compare_ray(Checker* c, int kind, uint32_t index, const RayRecord* r, const Outcome* e,
                        const Outcome* k, Tally* tally) {
  ++tally->rays;
  int agree = e->hit == k->hit && (!e->hit || is_occlusion_kind(kind) || t_agrees(e->t, k->t));
  if (agree) { ++tally->agree; return; }
  ++tally->disagree;
  if (k->hit && !e->hit) ++tally->kdrt_only;
  else if (e->hit && !k->hit) ++tally->embree_only;
  else ++tally->t_diff;
  int kdrt_false = k->hit && check_kdrt_hit(c, kind, r, k, tally);
  print_disagreement(c, kind, index, r, e, k, kdrt_false);
}

static void tally_add(Tally* sum, const Tally* t) {
  sum->rays += t->rays, sum->agree += t->agree, sum->disagree += t->disagree;
  sum->kdrt_only += t->kdrt_only, sum->embree_only += t->embree_only, sum->t_diff += t->t_diff;
  sum->false_kdrt += t->false_kdrt, sum->unchecked += t->unchecked;
  sum->checker_rejects_embree += t->checker_rejects_embree;
}

static double agreement_percent(const Tally* t) {
  return t->rays ? 100.0 * (double)t->agree / (double)t->rays : 100.0;
}

/* ---- reporting ---------------------------------------------------------------------------- */

static void print_header(void) {
  printf("%-12s %-8s %9s %9s %8s %9s %11s %7s %10s %9s %8s %9s\n", "scene", "kind", "rays",
         "agree", "disagree", "kdrt-only", "embree-only", "t-diff", "false-kdrt", "unchecked",
         "agree-%", "chk-rej-e");
}

static void print_row(const char* scene, const char* kind, const Tally* t) {
  printf("%-12s %-8s %9llu %9llu %8llu %9llu %11llu %7llu %10llu %9llu %8.4f %9llu\n", scene,
         kind, (unsigned long long)t->rays, (unsigned long long)t->agree,
         (unsigned long long)t->disagree, (unsigned long long)t->kdrt_only,
         (unsigned long long)t->embree_only, (unsigned long long)t->t_diff,
         (unsigned long long)t->false_kdrt, (unsigned long long)t->unchecked,
         agreement_percent(t), (unsigned long long)t->checker_rejects_embree);
}

static void print_machine_line(const char* scene, const char* kind, const Tally* t) {
  printf("PARITY %s %s %llu %llu %llu %llu %llu %llu %llu %llu %llu\n", scene, kind,
         (unsigned long long)t->rays, (unsigned long long)t->agree,
         (unsigned long long)t->disagree, (unsigned long long)t->kdrt_only,
         (unsigned long long)t->embree_only, (unsigned long long)t->t_diff,
         (unsigned long long)t->false_kdrt, (unsigned long long)t->unchecked,
         (unsigned long long)t->checker_rejects_embree);
}

static void print_timing(const char* scene, const char* engine, const Timing* t) {
  printf("TIMING %s %s %.3f %.3f %.3f %.3f %.3f\n", scene, engine, t->build,
         t->trace[KIND_PRIMARY], t->trace[KIND_SHADOW], t->trace[KIND_DIFFUSE],
         t->trace[KIND_RANDOM]);
}

/* ---- main --------------------------------------------------------------------------------- */

static Outcome** alloc_outcomes(const RaySet* set) {
  Outcome** out = checked_malloc(KIND_COUNT * sizeof(Outcome*));
  for (int kind = 0; kind < KIND_COUNT; ++kind)
    out[kind] = checked_malloc((size_t)set->count[kind] * sizeof(Outcome));
  return out;
}

static void free_outcomes(Outcome** out) {
  for (int kind = 0; kind < KIND_COUNT; ++kind) free(out[kind]);
  free(out);
}

static void free_inputs(Mesh* mesh, RaySet* set) {
  free(mesh->positions);
  free(mesh->indices);
  for (int kind = 0; kind < KIND_COUNT; ++kind) free(set->rays[kind]);
}

/* Compares every ray and prints the report; returns 1 when the scene passes. */
static int compare_and_report(const char* scene, const Mesh* mesh, const RaySet* set,
                              Outcome* embree[], Outcome* kdrt[]) {
  Tally total = {0}, tally[KIND_COUNT] = {{0}};
  Checker checker = {scene, mesh, MAX_BRUTE_FORCE_CHECKS, CALIBRATION_OCCLUSION_SAMPLES,
                     MAX_DETAIL_LINES};
  for (int kind = 0; kind < KIND_COUNT; ++kind) {
    for (uint32_t i = 0; i < set->count[kind]; ++i) {
      const RayRecord* r = &set->rays[kind][i];
      compare_ray(&checker, kind, i, r, &embree[kind][i], &kdrt[kind][i], &tally[kind]);
      check_embree_hit(&checker, kind, r, &embree[kind][i], &tally[kind]);
    }
    tally_add(&total, &tally[kind]);
  }
  print_header();
  for (int kind = 0; kind < KIND_COUNT; ++kind) print_row(scene, KIND_NAMES[kind], &tally[kind]);
  print_row(scene, "total", &total);
  for (int kind = 0; kind < KIND_COUNT; ++kind) print_machine_line(scene, KIND_NAMES[kind], &tally[kind]);
  print_machine_line(scene, "total", &total);
  if (total.checker_rejects_embree)
    printf("WARNING %s: the checker rejected %llu of Embree's hits; its tolerance may be too tight\n",
           scene, (unsigned long long)total.checker_rejects_embree);
  int pass = agreement_percent(&total) >= MIN_AGREEMENT_PERCENT && total.false_kdrt == 0 &&
             total.unchecked == 0;
  printf("VERDICT %s %s %.4f\n", scene, pass ? "pass" : "fail", agreement_percent(&total));
  return pass;
}

int main(int argc, char** argv) {
  if (argc >= 6) kdrt_config = argv[5];
  if (argc >= 7) embree_config = argv[6];
  if (argc >= 5) {
    build_quality = -1;
    for (int q = 0; q < 3; ++q)
      if (strcmp(argv[4], QUALITY_NAMES[q]) == 0) build_quality = q;
  }
  if (argc < 4 || argc > 7 || build_quality < 0) {
    fprintf(stderr, "usage: %s SCENE_NAME MESH_FILE RAYS_FILE [low|medium|high [KDRT_CONFIG [EMBREE_CONFIG]]]\n",
            argv[0]);
    return EXIT_ERROR;
  }
  const char* scene = argv[1];
  Mesh mesh = {0};
  RaySet set = {{0}, {0}};
  if (read_mesh(argv[2], &mesh) || read_rays(argv[3], &set)) {
    free_inputs(&mesh, &set);
    return EXIT_ERROR;
  }

  Outcome** embree = alloc_outcomes(&set);
  Outcome** kdrt = alloc_outcomes(&set);
  Timing embree_time = {0}, kdrt_time = {0};
  int status = EXIT_ERROR;
  if (!run_embree(&mesh, &set, embree, &embree_time) && !run_kdrt(&mesh, &set, kdrt, &kdrt_time)) {
    print_timing(scene, "embree", &embree_time);
    print_timing(scene, KDRT_ENGINE_NAME, &kdrt_time);
    int pass = compare_and_report(scene, &mesh, &set, embree, kdrt);
    status = pass ? EXIT_SUCCESS : EXIT_PARITY_FAILED;
  }
  free_outcomes(embree);
  free_outcomes(kdrt);
  free_inputs(&mesh, &set);
  fflush(stdout);
  return status;
}
