/*
 * api_build_config.c: kdrt's builder extension: kdrtGetDefaultBuildConfig fills the presets,
 * kdrtSetSceneBuildConfig takes every builder and kind of candidates and refuses invalid
 * configurations naming the field (changing nothing), and kdrtGetSceneStats reports the build.
 * kdrt only: Embree has none of these.
 */
#include <kdrt.h>

#include "check.h"

_Static_assert(sizeof(struct KDRTBuildConfig) == 60, "KDRTBuildConfig is fifteen 4-byte fields");
_Static_assert(_Alignof(struct KDRTBuildConfig) == 4, "KDRTBuildConfig aligns to 4");
_Static_assert(sizeof(struct KDRTSceneStats) == 5 * sizeof(size_t) + 8 + 3 * sizeof(double) + 8,
               "KDRTSceneStats: five sizes, depth and padding, three doubles, two part counts");
_Static_assert(_Alignof(struct KDRTSceneStats) == 8, "KDRTSceneStats aligns to 8");

/* A grid of GRID x GRID unit squares (two triangles each) in the plane z = 0. */
#define GRID 16
#define TRIANGLES (2 * GRID * GRID)
static float vertices[(GRID + 1) * (GRID + 1) * 3];
static unsigned indices[TRIANGLES * 3];

static KDRTDevice device;
static struct error_log log_;

static void make_grid(void)
{
    for (int y = 0; y <= GRID; ++y)
        for (int x = 0; x <= GRID; ++x) {
            float *v = &vertices[3 * (y * (GRID + 1) + x)];
            v[0] = (float)x, v[1] = (float)y, v[2] = 0.0f;
        }
    unsigned *i = indices;
    for (unsigned y = 0; y < GRID; ++y)
        for (unsigned x = 0; x < GRID; ++x) {
            unsigned a = y * (GRID + 1) + x, b = a + 1, c = a + GRID + 1, d = c + 1;
            *i++ = a, *i++ = b, *i++ = d;
            *i++ = a, *i++ = d, *i++ = c;
        }
}

static KDRTScene grid_scene(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry geometry = new_triangles(device, vertices, (GRID + 1) * (GRID + 1), indices, TRIANGLES);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    return scene;
}

/* The primitive a ray down -z hits at (x, y) of the grid: square (floor x, floor y), lower
 * triangle when the point lies below the diagonal. */
static unsigned expected_prim(float x, float y)
{
    unsigned sx = (unsigned)x, sy = (unsigned)y;
    return 2 * (sy * GRID + sx) + ((y - (float)sy) > (x - (float)sx) ? 1 : 0);
}

static int hits_right_triangles(KDRTScene scene)
{
    int ok = 1;
    for (int i = 0; i < 64; ++i) {
        float x = 0.37f + 0.245f * (float)i, y = 0.81f + 0.2321f * (float)i;
        struct KDRTRayHit rh = ray_toward(x, y, 5.0f, 0.0f, 0.0f, -1.0f);
        trace(scene, &rh);
        ok &= rh.hit.geomID == 0 && rh.hit.primID == expected_prim(x, y);
    }
    return ok;
}

static void presets(void)
{
    struct KDRTBuildConfig low, medium, high;
    kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_LOW, &low);
    kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_MEDIUM, &medium);
    kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_HIGH, &high);
    expect_no_error(NULL, "kdrtGetDefaultBuildConfig of LOW, MEDIUM, HIGH");
    CHECK_EQ_U(low.builder, KDRT_BUILDER_FAST_BINNED, "LOW is the fast binned builder");
    CHECK_EQ_U(medium.builder, KDRT_BUILDER_BINNED, "MEDIUM is the binned builder");
    CHECK_EQ_U(high.builder, KDRT_BUILDER_SORTED_EVENTS, "HIGH is the exact sweep over sorted events");
    CHECK_EQ_U(high.candidates, KDRT_CANDIDATES_PERFECT, "with perfect splits");
    CHECK_NEAR(low.traversal_over_intersection, 8.0, 0.0, "presets use the SIMD leaf test's tt/tx (8)");
    CHECK_NEAR(medium.empty_bonus, 0.2, 1e-7, "and its 20% empty bonus");
    CHECK(low.bin_exponent >= 1 && low.bin_exponent <= 12, "LOW's bin exponent is in range");

    struct KDRTBuildConfig untouched = low;
    kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_REFIT, &untouched);
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "quality", "REFIT has no preset");
    CHECK(memcmp(&untouched, &low, sizeof low) == 0, "and config_o is untouched");
    kdrtGetDefaultBuildConfig((enum KDRTBuildQuality)42, &untouched);
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "quality", "an unknown quality has no preset");
    kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_LOW, NULL);
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "config_o", "NULL config_o");
}

static void every_builder(void)
{
    const unsigned builders[] = {KDRT_BUILDER_MEDIAN, KDRT_BUILDER_BINNED, KDRT_BUILDER_FAST_BINNED,
                                 KDRT_BUILDER_SWEEP, KDRT_BUILDER_SORTED_EVENTS};
    const unsigned candidates[] = {KDRT_CANDIDATES_BOUNDS, KDRT_CANDIDATES_PERFECT, KDRT_CANDIDATES_HYBRID};
    char what[128];
    for (size_t b = 0; b < sizeof builders / sizeof builders[0]; ++b)
        for (size_t c = 0; c < sizeof candidates / sizeof candidates[0]; ++c) {
            KDRTScene scene = grid_scene();
            struct KDRTBuildConfig config;
            kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_MEDIUM, &config);
            config.builder = builders[b];
            config.candidates = candidates[c];
            config.hybrid_threshold = 64;
            config.max_leaf_size = 8;
            kdrtSetSceneBuildConfig(scene, &config);
            kdrtCommitScene(scene);
            snprintf(what, sizeof what, "builder %u, candidates %u: set and commit", builders[b], candidates[c]);
            expect_no_error(device, what);
            struct KDRTSceneStats stats;
            memset(&stats, 0xff, sizeof stats);
            kdrtGetSceneStats(scene, &stats);
            snprintf(what, sizeof what, "builder %u, candidates %u: sane stats", builders[b], candidates[c]);
            CHECK(stats.triangles == TRIANGLES && stats.references >= TRIANGLES && stats.nodes > 1 &&
                      stats.leaves == (stats.nodes + 1) / 2 && stats.depth >= 1 && stats.depth <= 64 &&
                      stats.bytes > 0 && stats.reserved == 0 && stats.build_seconds >= 0.0 &&
                      stats.sah_cost > config.traversal_over_intersection,
                  what);
            CHECK_NEAR(stats.mean_leaf_size, (double)stats.references / (double)stats.leaves, 1e-12,
                       "mean leaf size is references per leaf");
            snprintf(what, sizeof what, "builder %u, candidates %u: rays hit the right triangles", builders[b],
                     candidates[c]);
            CHECK(hits_right_triangles(scene), what);
            kdrtReleaseScene(scene);
        }
}

/* Commits `scene` and returns its stats. */
static struct KDRTSceneStats commit_and_stats(KDRTScene scene)
{
    struct KDRTSceneStats stats;
    memset(&stats, 0, sizeof stats);
    kdrtCommitScene(scene);
    kdrtGetSceneStats(scene, &stats);
    return stats;
}

static void refused_configs_change_nothing(void)
{
    KDRTScene scene = grid_scene();
    struct KDRTSceneStats stats;
    kdrtGetSceneStats(scene, &stats);
    expect_error(device, &log_, KDRT_ERROR_INVALID_OPERATION, "scene", "stats of an uncommitted scene");

    struct KDRTBuildConfig shallow;
    kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_HIGH, &shallow);
    shallow.max_depth = 2;
    kdrtSetSceneBuildConfig(scene, &shallow);
    struct KDRTSceneStats first = commit_and_stats(scene);
    expect_no_error(device, "a depth-2 configuration");
    CHECK(first.depth <= 2 && first.nodes <= 7, "max_depth limits the tree");

    struct {
        const char *field;
        struct KDRTBuildConfig config;
    } bad[11];
    for (int i = 0; i < 11; ++i)
        kdrtGetDefaultBuildConfig(KDRT_BUILD_QUALITY_LOW, &bad[i].config);
    bad[0].field = "bin_exponent", bad[0].config.bin_exponent = 13;
    bad[1].field = "builder", bad[1].config.builder = 7;
    bad[2].field = "candidates", bad[2].config.candidates = 3;
    bad[3].field = "traversal_over_intersection", bad[3].config.traversal_over_intersection = NAN;
    bad[4].field = "empty_bonus", bad[4].config.empty_bonus = 1.0f;
    bad[5].field = "max_depth", bad[5].config.max_depth = 65;
    bad[6].field = "area_exponent", bad[6].config.area_exponent = -1.0f;
    bad[7].field = "retract", bad[7].config.retract = 2;
    bad[8].field = "max_bin_exponent", bad[8].config.max_bin_exponent = 0;
    bad[9].field = "leaf_group_size", bad[9].config.leaf_group_size = 0;
    bad[10].field = "lookahead", bad[10].config.lookahead = 2;
    for (int i = 0; i < 11; ++i) {
        char what[96];
        snprintf(what, sizeof what, "a bad %s is refused", bad[i].field);
        kdrtSetSceneBuildConfig(scene, &bad[i].config);
        expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, bad[i].field, what);
    }
    kdrtSetSceneBuildConfig(scene, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "config", "a NULL config is refused");
    struct KDRTSceneStats again = commit_and_stats(scene);
    CHECK(again.nodes == first.nodes && again.depth == first.depth && again.references == first.references,
          "refused configurations left the depth-2 one in place");

    /* An explicit configuration overrides the build quality. */
    kdrtSetSceneBuildQuality(scene, KDRT_BUILD_QUALITY_LOW);
    struct KDRTSceneStats low = commit_and_stats(scene);
    CHECK(low.nodes == first.nodes && low.depth == first.depth, "the build quality no longer matters");

    kdrtGetSceneStats(scene, NULL);
    expect_error(device, &log_, KDRT_ERROR_INVALID_ARGUMENT, "stats_o", "NULL stats_o");
    kdrtGetSceneStats(NULL, &stats);
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "scene", "NULL scene");
    kdrtSetSceneBuildConfig(NULL, &shallow);
    expect_error(NULL, NULL, KDRT_ERROR_INVALID_ARGUMENT, "scene", "NULL scene for the config");
    kdrtReleaseScene(scene);
}

static void quality_presets_reach_the_commit(void)
{
    /* Without an explicit configuration, the quality's preset builds; HIGH's tree is no worse. */
    KDRTScene scene = grid_scene();
    kdrtSetSceneBuildQuality(scene, KDRT_BUILD_QUALITY_LOW);
    struct KDRTSceneStats low = commit_and_stats(scene);
    kdrtSetSceneBuildQuality(scene, KDRT_BUILD_QUALITY_HIGH);
    struct KDRTSceneStats high = commit_and_stats(scene);
    expect_no_error(device, "LOW and HIGH commits");
    CHECK(high.sah_cost <= low.sah_cost + 1e-9, "HIGH's SAH cost is at most LOW's");
    CHECK(hits_right_triangles(scene), "HIGH's tree hits the right triangles");
    kdrtReleaseScene(scene);
}

int main(void)
{
    make_grid();
    device = new_test_device();
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    presets();
    every_builder();
    refused_configs_change_nothing();
    quality_presets_reach_the_commit();
    kdrtReleaseDevice(device);
    return check_summary();
}
