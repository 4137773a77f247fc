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
 *   - two helpers to build a triangle geometry and a ray.
 */
#ifndef KDRT_TESTS_CHECK_H
#define KDRT_TESTS_CHECK_H

#include <math.h>
#include <stdio.h>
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
