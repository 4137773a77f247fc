/*
 * check.h: the few lines every C API test shares.
 *
 * Include it after kdrt.h (or embree_as_kdrt.h). It gives:
 *   - CHECK and friends, which print one line per check ("ok" or "FAIL"),
 *     and check_summary(), which prints the closing "N passed, M failed"
 *     line and returns the exit status (non-zero on any failure);
 *   - an error log to install with kdrtSetDeviceErrorFunction, and
 *     expect_error(), which checks the device's error code, the callback's
 *     code and message, and that the message names the bad argument;
 *   - new_test_device(), the device made with the configuration the harness
 *     asks for (the ISA under test);
 *   - CHECK_T, which holds a hit distance to the precision of the library
 *     under test;
 *   - two helpers to build a triangle geometry and a ray.
 */
#ifndef KDRT_TESTS_CHECK_H
#define KDRT_TESTS_CHECK_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- checks and summary ------------------------------------------------ */

static int checks_passed;
static int checks_failed;

static inline int check_record(int ok, const char *what, const char *expr, const char *file, int line)
{
    if (ok) {
        checks_passed++;
        printf("ok   %s\n", what);
    } else {
        checks_failed++;
        printf("FAIL %s\n       at %s:%d: %s\n", what, file, line, expr);
    }
    return ok;
}

/* CHECK(condition, "what it proves") */
#define CHECK(cond, what) check_record((cond) != 0, (what), #cond, __FILE__, __LINE__)

/* Like CHECK, and shows both values when they differ. */
#define CHECK_EQ_U(actual, expected, what) \
    check_eq_u((unsigned long long)(actual), (unsigned long long)(expected), (what), #actual, __FILE__, __LINE__)
#define CHECK_EQ_F(actual, expected, what) \
    check_near((double)(actual), (double)(expected), 0.0, (what), #actual, __FILE__, __LINE__)
#define CHECK_NEAR(actual, expected, tolerance, what) \
    check_near((double)(actual), (double)(expected), (tolerance), (what), #actual, __FILE__, __LINE__)

static inline int check_eq_u(unsigned long long actual, unsigned long long expected, const char *what,
                             const char *expr, const char *file, int line)
{
    int ok = check_record(actual == expected, what, expr, file, line);
    if (!ok)
        printf("       %s = %llu (0x%llx), expected %llu (0x%llx)\n", expr, actual, actual, expected, expected);
    return ok;
}

static inline int check_near(double actual, double expected, double tolerance, const char *what,
                             const char *expr, const char *file, int line)
{
    /* Written so that NaN fails, and equal infinities pass. */
    int ok = check_record(actual == expected || fabs(actual - expected) <= tolerance, what, expr, file, line);
    if (!ok)
        printf("       %s = %.9g, expected %.9g (tolerance %g)\n", expr, actual, expected, tolerance);
    return ok;
}

/*
 * Hit distances. kdrt computes t = T * (1 / det) with IEEE operations only
 * (a true division, no estimate, no fused multiply-add), bit for bit alike
 * on every leaf-test path, and the tests' triangles make T and det exact, so
 * kdrt is held to the exact distance. Embree computes t = T * rcp(det), where rcp is the hardware's
 * estimate (12 bits on SSE/AVX/AVX2, 14 on AVX-512) refined by one Newton
 * step: a relative error up to about 2.2 * 2^-23 from the estimate and the
 * step's roundings, half an ulp more from the product, which is up to about
 * 5.4 ulps just above a power of two. Which estimate Embree uses depends on
 * the ISA it picks (seen: 1.99999988 for 2 with AVX2, 2 exactly with
 * AVX-512), so on Embree a distance may be T_TOLERANCE_ULPS away.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#define T_TOLERANCE_ULPS 8
#else
#define T_TOLERANCE_ULPS 0
#endif

/* CHECK_T(t, expected, "what"): t within T_TOLERANCE_ULPS of expected. */
#define CHECK_T(actual, expected, what) \
    check_ulps((float)(actual), (float)(expected), T_TOLERANCE_ULPS, (what), #actual, __FILE__, __LINE__)

/* A float's position on the line of all floats, so that neighbours differ by 1. */
static inline int64_t float_ordinal(float x)
{
    int32_t bits;
    memcpy(&bits, &x, sizeof bits);
    return bits >= 0 ? (int64_t)bits : (int64_t)INT32_MIN - (int64_t)bits;
}

static inline int check_ulps(float actual, float expected, int64_t ulps, const char *what, const char *expr,
                             const char *file, int line)
{
    int64_t distance = float_ordinal(actual) - float_ordinal(expected);
    if (distance < 0)
        distance = -distance;
    /* NaN fails; equal infinities pass. */
    int ok = check_record(actual == expected || (!isnan(actual) && !isnan(expected) && distance <= ulps), what,
                          expr, file, line);
    if (!ok)
        printf("       %s = %.9g, expected %.9g (%lld ulps apart, tolerance %lld)\n", expr, actual, expected,
               (long long)distance, (long long)ulps);
    return ok;
}

/* Prints the closing line; returns the process exit status. */
static inline int check_summary(void)
{
    printf("%d passed, %d failed\n", checks_passed, checks_failed);
    return checks_failed == 0 ? 0 : 1;
}

/* ---- error capture ------------------------------------------------------ */

/* What the device's error callback last received. */
struct error_log {
    int calls;
    enum KDRTError code;
    char message[512];
};

/* Install with kdrtSetDeviceErrorFunction(device, error_log_callback, &log). */
static inline void error_log_callback(void *user_ptr, enum KDRTError code, const char *str)
{
    struct error_log *log = (struct error_log *)user_ptr;
    log->calls++;
    log->code = code;
    snprintf(log->message, sizeof log->message, "%s", str != NULL ? str : "");
}

static inline void error_log_reset(struct error_log *log)
{
    log->calls = 0;
    log->code = KDRT_ERROR_NONE;
    log->message[0] = '\0';
}

/* Whether `word` occurs in `text` as a whole identifier ("ray" is not in
 * "rayhit is NULL"). */
static inline int is_identifier_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

static inline int mentions_identifier(const char *text, const char *word)
{
    size_t n = strlen(word);
    if (n == 0)
        return 0;
    for (const char *p = strstr(text, word); p != NULL; p = strstr(p + 1, word))
        if ((p == text || !is_identifier_char(p[-1])) && !is_identifier_char(p[n]))
            return 1;
    return 0;
}

/*
 * expect_error(device, log, code, arg, what): checks that the last call set
 * `code` on `device` (NULL: the thread's error without a device, as for a
 * NULL handle), then clears the error and the log. With a device it also
 * checks the callback: same code, a non-empty message and, for kdrt, that the
 * message names the argument `arg` (Embree's messages name none, so that
 * check is kdrt's own promise). Failures point at the caller's line.
 */
#define expect_error(device, log, code, arg, what) \
    expect_error_at((device), (log), (code), (arg), (what), __FILE__, __LINE__)

static inline void expect_error_at(KDRTDevice device, struct error_log *log, enum KDRTError code, const char *arg,
                                   const char *what, const char *file, int line)
{
    char label[768];
    enum KDRTError got = kdrtGetDeviceError(device);
    snprintf(label, sizeof label, "%s: error code %d (got %d)", what, (int)code, (int)got);
    check_record(got == code, label, "kdrtGetDeviceError(device) == code", file, line);
    if (device != NULL && log != NULL) {
        snprintf(label, sizeof label, "%s: callback got code %d (calls %d, code %d)", what, (int)code, log->calls,
                 (int)log->code);
        check_record(log->calls > 0 && log->code == code, label, "log->calls > 0 && log->code == code", file, line);
        snprintf(label, sizeof label, "%s: callback message is not empty", what);
        check_record(log->message[0] != '\0', label, "log->message[0] != '\\0'", file, line);
#ifndef KDRT_TEST_AGAINST_EMBREE
        snprintf(label, sizeof label, "%s: message names `%s` (\"%s\")", what, arg, log->message);
        check_record(arg != NULL && mentions_identifier(log->message, arg), label, "mentions_identifier(message, arg)",
                     file, line);
#else
        (void)arg;
#endif
        error_log_reset(log);
    }
}

/* expect_no_error(device, what): nothing since the last read set an error. */
#define expect_no_error(device, what) expect_no_error_at((device), (what), __FILE__, __LINE__)

static inline void expect_no_error_at(KDRTDevice device, const char *what, const char *file, int line)
{
    char label[512];
    enum KDRTError got = kdrtGetDeviceError(device);
    snprintf(label, sizeof label, "%s: no error (got %d)", what, (int)got);
    check_record(got == KDRT_ERROR_NONE, label, "kdrtGetDeviceError(device) == KDRT_ERROR_NONE", file, line);
}

/* ---- the device under test ---------------------------------------------- */

/* The environment variable through which the harness (tests/c_api.rs) names
 * the device configuration of the run, e.g. "isa=avx2". */
#define TEST_DEVICE_CONFIG_VARIABLE "KDRT_TEST_DEVICE_CONFIG"

/*
 * A device made with the configuration the harness asks for (NULL, the
 * library's default, when it asks for none). A device that cannot be made is
 * a failed check, and the program stops with its summary: the harness only
 * asks for paths the CPU has, so a refusal is a fault, never a skip.
 */
static inline KDRTDevice new_test_device(void)
{
    const char *config = getenv(TEST_DEVICE_CONFIG_VARIABLE);
    KDRTDevice device = kdrtNewDevice(config);
    char what[256];
    snprintf(what, sizeof what, "a device with config \"%s\"", config != NULL ? config : "(default)");
    if (!check_record(device != NULL, what, "kdrtNewDevice(config) != NULL", __FILE__, __LINE__)) {
        exit(check_summary());
    }
    return device;
}

/* ---- scene and ray helpers ------------------------------------------------ */

/*
 * A committed triangle geometry whose vertex (3 floats each) and index
 * (3 unsigned each) buffers are shared with the caller's arrays, which must
 * outlive it. Returns the caller's reference.
 */
static inline KDRTGeometry new_triangles(KDRTDevice device, const float *vertices, size_t vertex_count,
                                         const unsigned *indices, size_t triangle_count)
{
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, vertices, 0,
                                3 * sizeof(float), vertex_count);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, indices, 0,
                                3 * sizeof(unsigned), triangle_count);
    kdrtCommitGeometry(geometry);
    return geometry;
}

/* A ray from `org` along `dir` over (0, inf), all masks, and an empty hit. */
static inline struct KDRTRayHit ray_toward(float ox, float oy, float oz, float dx, float dy, float dz)
{
    struct KDRTRayHit rh;
    memset(&rh, 0, sizeof rh);
    rh.ray.org_x = ox;
    rh.ray.org_y = oy;
    rh.ray.org_z = oz;
    rh.ray.dir_x = dx;
    rh.ray.dir_y = dy;
    rh.ray.dir_z = dz;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = INFINITY;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = KDRT_INVALID_GEOMETRY_ID;
    rh.hit.primID = KDRT_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = KDRT_INVALID_GEOMETRY_ID;
    return rh;
}

/* Intersects `rh` with `scene` and returns the geometry ID hit. */
static inline unsigned trace(KDRTScene scene, struct KDRTRayHit *rh)
{
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    kdrtIntersect1(scene, &context, rh);
    return rh->hit.geomID;
}

/* The geometry ID a ray from `org` along `dir` hits first. */
static inline unsigned hit_id(KDRTScene scene, float ox, float oy, float oz, float dx, float dy, float dz)
{
    struct KDRTRayHit rh = ray_toward(ox, oy, oz, dx, dy, dz);
    return trace(scene, &rh);
}

#endif /* KDRT_TESTS_CHECK_H */
