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

/* The harness, one concern a file: the input files, the engines, the checker and the comparison,
 * the report; main below. */
#include "parity_inputs.h"
#include "parity_engines.h"
#include "parity_checker.h"
#include "parity_report.h"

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
