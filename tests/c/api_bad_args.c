/*
 * api_bad_args.c: bad arguments are refused with an error code, a callback
 * message that names the argument, and a safe return value; nothing crashes.
 *
 * kdrt only: Debian's Embree 3.13.5 aborts or crashes on several of these
 * calls (rtcGetGeometry out of range, rtcGetGeometry(NULL), a NULL bounds_o,
 * a NULL scene or context in rtcIntersect1), so they are never sent to it.
 *
 * The codes follow the man pages' meaning: a bad argument is
 * KDRT_ERROR_INVALID_ARGUMENT, a call the object's state does not allow is
 * KDRT_ERROR_INVALID_OPERATION. Embree 3.13.5 does not always agree; what it
 * set when each call was probed in its own process is in the comments.
 *
 * A NULL handle has no device to report to: its error goes to the thread's
 * device-less error, read with kdrtGetDeviceError(NULL), without a callback.
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#error "api_bad_args.c is kdrt-only: Embree's Debian build aborts on some of this input"
#endif

#include <kdrt.h>

#include "check.h"

/* Expected codes; Embree 3.13.5's answer to the same call in the comment. */
#define ERR_NULL_HANDLE KDRT_ERROR_INVALID_ARGUMENT      /* same, device-less */
#define ERR_NULL_POINTER KDRT_ERROR_INVALID_ARGUMENT     /* unchecked, or crashes */
#define ERR_GEOMETRY_TYPE KDRT_ERROR_INVALID_ARGUMENT    /* UNKNOWN, "invalid geometry type" */
#define ERR_PROPERTY KDRT_ERROR_INVALID_ARGUMENT         /* same, "unknown readable property" */
#define ERR_BUFFER_TYPE KDRT_ERROR_INVALID_ARGUMENT      /* same, "unknown buffer type" */
#define ERR_SLOT KDRT_ERROR_INVALID_ARGUMENT             /* same, "invalid vertex buffer slot" */
#define ERR_FORMAT KDRT_ERROR_INVALID_OPERATION          /* same, "invalid vertex buffer format" */
#define ERR_MISALIGNED KDRT_ERROR_INVALID_OPERATION      /* same, "data must be 4 bytes aligned" */
#define ERR_STRIDE_TOO_SMALL KDRT_ERROR_INVALID_ARGUMENT /* unchecked */
#define ERR_GEOM_ID KDRT_ERROR_INVALID_ARGUMENT          /* asserts: i < geometries.size() */
#define ERR_NOT_COMMITTED KDRT_ERROR_INVALID_OPERATION   /* unchecked: rtcIntersect1 checks nothing */

static const float vertices[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
static const unsigned indices[] = {0, 1, 2};

static KDRTDevice device;
static struct error_log log_;

/* `call` on a live object of `device` is refused with `code`, naming `arg`. */
#define REFUSED(call, code, arg)                                                                       \
    do {                                                                                               \
        call;                                                                                          \
        expect_error(device, &log_, (code), (arg), #call);                                             \
    } while (0)

/* The same, and `call` returns `expected`. */
#define REFUSED_RETURNS(call, expected, code, arg)                                                     \
    do {                                                                                               \
        CHECK((call) == (expected), #call " returns " #expected);                                      \
        expect_error(device, &log_, (code), (arg), #call);                                             \
    } while (0)

/* A NULL handle: the device-less error is set. */
#define DEVICELESS(call)                                                                               \
    do {                                                                                               \
        call;                                                                                          \
        expect_error(NULL, NULL, ERR_NULL_HANDLE, NULL, #call);                                        \
    } while (0)

#define DEVICELESS_RETURNS(call, expected)                                                             \
    do {                                                                                               \
        CHECK((call) == (expected), #call " returns " #expected);                                      \
        expect_error(NULL, NULL, ERR_NULL_HANDLE, NULL, #call);                                        \
    } while (0)

static KDRTGeometry fresh_geometry(void)
{
    return kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
}

static void null_handles(void)
{
    static int payload;
    struct KDRTBounds b;
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    const struct KDRTRayHit untouched = rh;
    KDRTGeometry g = new_triangles(device, vertices, 3, indices, 1);
    KDRTScene scene = kdrtNewScene(device);
    expect_no_error(NULL, "no device-less error before the NULL handles");

    /* Retain and release of NULL are no-ops, as free(NULL) is (CONVENTIONS.md);
     * Embree sets INVALID_ARGUMENT for each. */
    kdrtReleaseDevice(NULL);
    kdrtReleaseScene(NULL);
    kdrtReleaseGeometry(NULL);
    kdrtRetainDevice(NULL);
    kdrtRetainScene(NULL);
    kdrtRetainGeometry(NULL);
    expect_no_error(NULL, "kdrtRetain and kdrtRelease of NULL are no-ops");

    DEVICELESS(kdrtSetDeviceErrorFunction(NULL, error_log_callback, &log_));
    DEVICELESS_RETURNS(kdrtGetDeviceProperty(NULL, KDRT_DEVICE_PROPERTY_VERSION), 0);
    DEVICELESS_RETURNS(kdrtNewScene(NULL), NULL);
    DEVICELESS_RETURNS(kdrtNewGeometry(NULL, KDRT_GEOMETRY_TYPE_TRIANGLE), NULL);

    DEVICELESS(kdrtCommitScene(NULL));
    DEVICELESS_RETURNS(kdrtAttachGeometry(NULL, g), KDRT_INVALID_GEOMETRY_ID);
    DEVICELESS(kdrtAttachGeometryByID(NULL, g, 0));
    DEVICELESS(kdrtDetachGeometry(NULL, 0));
    DEVICELESS_RETURNS(kdrtGetGeometry(NULL, 0), NULL);
    DEVICELESS(kdrtGetSceneBounds(NULL, &b));

    DEVICELESS(kdrtCommitGeometry(NULL));
    DEVICELESS(kdrtEnableGeometry(NULL));
    DEVICELESS(kdrtDisableGeometry(NULL));
    DEVICELESS(kdrtSetGeometryMask(NULL, 1));
    DEVICELESS(kdrtSetGeometryUserData(NULL, &payload));
    DEVICELESS_RETURNS(kdrtGetGeometryUserData(NULL), NULL);
    DEVICELESS(kdrtSetSharedGeometryBuffer(NULL, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, vertices, 0, 12, 3));
    DEVICELESS_RETURNS(kdrtSetNewGeometryBuffer(NULL, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, 12, 3), NULL);
    DEVICELESS_RETURNS(kdrtGetGeometryBufferData(NULL, KDRT_BUFFER_TYPE_VERTEX, 0), NULL);
    DEVICELESS(kdrtUpdateGeometryBuffer(NULL, KDRT_BUFFER_TYPE_VERTEX, 0));

    DEVICELESS(kdrtIntersect1(NULL, &context, &rh));
    CHECK(memcmp(&rh, &untouched, sizeof rh) == 0, "kdrtIntersect1(NULL, ...) leaves the ray and hit alone");
    DEVICELESS(kdrtOccluded1(NULL, &context, &rh.ray));
    CHECK(memcmp(&rh, &untouched, sizeof rh) == 0, "kdrtOccluded1(NULL, ...) leaves the ray alone");

    /* NULL handles and pointers given to a live object name the argument. */
    REFUSED_RETURNS(kdrtAttachGeometry(scene, NULL), KDRT_INVALID_GEOMETRY_ID, ERR_NULL_HANDLE, "geometry");
    REFUSED(kdrtAttachGeometryByID(scene, NULL, 0), ERR_NULL_HANDLE, "geometry");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, NULL, 0, 12, 3),
            ERR_NULL_POINTER, "ptr");
    kdrtCommitScene(scene);
    REFUSED(kdrtGetSceneBounds(scene, NULL), ERR_NULL_POINTER, "bounds_o");
    REFUSED(kdrtIntersect1(scene, &context, NULL), ERR_NULL_POINTER, "rayhit");
    REFUSED(kdrtOccluded1(scene, &context, NULL), ERR_NULL_POINTER, "ray");

    /* A NULL context: whatever kdrt answers, it must not crash. */
    kdrtIntersect1(scene, NULL, &rh);
    kdrtOccluded1(scene, NULL, &rh.ray);
    kdrtInitIntersectContext(NULL);
    CHECK(1, "a NULL context given to kdrtIntersect1, kdrtOccluded1, kdrtInitIntersectContext does not crash");
    kdrtGetDeviceError(device);
    kdrtGetDeviceError(NULL);
    error_log_reset(&log_);

    kdrtReleaseGeometry(g);
    kdrtReleaseScene(scene);
}

static void wrong_enum_values(void)
{
    KDRTGeometry g = fresh_geometry();
    REFUSED_RETURNS(kdrtNewGeometry(device, (enum KDRTGeometryType)999), NULL, ERR_GEOMETRY_TYPE, "type");
    REFUSED_RETURNS(kdrtGetDeviceProperty(device, (enum KDRTDeviceProperty)12345), 0, ERR_PROPERTY, "prop");
    REFUSED(kdrtSetSharedGeometryBuffer(g, (enum KDRTBufferType)999, 0, KDRT_FORMAT_FLOAT3, vertices, 0, 12, 3),
            ERR_BUFFER_TYPE, "type");
    REFUSED_RETURNS(kdrtSetNewGeometryBuffer(g, (enum KDRTBufferType)999, 0, KDRT_FORMAT_FLOAT3, 12, 3), NULL,
                    ERR_BUFFER_TYPE, "type");
    REFUSED_RETURNS(kdrtGetGeometryBufferData(g, (enum KDRTBufferType)999, 0), NULL, ERR_BUFFER_TYPE, "type");
    REFUSED(kdrtUpdateGeometryBuffer(g, (enum KDRTBufferType)999, 0), ERR_BUFFER_TYPE, "type");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, (enum KDRTFormat)999, vertices, 0, 12, 3),
            ERR_FORMAT, "format");
    /* Triangles without motion blur have one vertex and one index slot. */
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 1, KDRT_FORMAT_FLOAT3, vertices, 0, 12, 3),
            ERR_SLOT, "slot");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 1, KDRT_FORMAT_UINT3, indices, 0, 12, 1),
            ERR_SLOT, "slot");
    CHECK(kdrtGetGeometryBufferData(g, KDRT_BUFFER_TYPE_VERTEX, 0) == NULL, "no refused buffer was bound");
    kdrtGetDeviceError(device); /* an unset buffer: api_buffers.c checks what that sets */
    error_log_reset(&log_);
    kdrtReleaseGeometry(g);
}

static void bad_layouts(void)
{
    static const float padded[16] = {0};
    KDRTGeometry g = fresh_geometry();
    /* Misaligned: not multiples of 4. */
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, padded, 2, 12, 3),
            ERR_MISALIGNED, "byteOffset");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, padded, 0, 14, 3),
            ERR_MISALIGNED, "byteStride");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, padded, 0, 13, 1),
            ERR_MISALIGNED, "byteStride");
    REFUSED_RETURNS(kdrtSetNewGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, 14, 3), NULL,
                    ERR_MISALIGNED, "byteStride");
    /* Strides smaller than the item. */
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, padded, 0, 8, 3),
            ERR_STRIDE_TOO_SMALL, "byteStride");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, padded, 0, 0, 3),
            ERR_STRIDE_TOO_SMALL, "byteStride");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, padded, 0, 8, 1),
            ERR_STRIDE_TOO_SMALL, "byteStride");
    REFUSED_RETURNS(kdrtSetNewGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, 8, 3), NULL,
                    ERR_STRIDE_TOO_SMALL, "byteStride");
    /* Unsupported formats. */
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_UCHAR, padded, 0, 12, 3),
            ERR_FORMAT, "format");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT4, padded, 0, 16, 3),
            ERR_FORMAT, "format");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_UNDEFINED, padded, 0, 12, 3),
            ERR_FORMAT, "format");
    REFUSED(kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_FLOAT3, padded, 0, 12, 1),
            ERR_FORMAT, "format");
    REFUSED_RETURNS(kdrtSetNewGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_UCHAR, 12, 3), NULL,
                    ERR_FORMAT, "format");
    CHECK(kdrtGetGeometryBufferData(g, KDRT_BUFFER_TYPE_VERTEX, 0) == NULL, "no refused vertex buffer was bound");
    CHECK(kdrtGetGeometryBufferData(g, KDRT_BUFFER_TYPE_INDEX, 0) == NULL, "no refused index buffer was bound");
    kdrtGetDeviceError(device);
    error_log_reset(&log_);

    /* The same geometry still takes a good layout: FLOAT3 in 16-byte steps. */
    kdrtSetSharedGeometryBuffer(g, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, padded, 0, 16, 3);
    expect_no_error(device, "FLOAT3 vertices with byteStride 16 after the refusals");
    kdrtReleaseGeometry(g);
}

static void uncommitted_scene(void)
{
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g = new_triangles(device, vertices, 3, indices, 1);
    kdrtAttachGeometry(scene, g);
    struct KDRTRayHit rh = ray_toward(0.25f, 0.25f, -1, 0, 0, 1);
    const struct KDRTRayHit untouched = rh;
    REFUSED(kdrtIntersect1(scene, &context, &rh), ERR_NOT_COMMITTED, "scene");
    CHECK(memcmp(&rh, &untouched, sizeof rh) == 0, "a scene never committed is a miss for kdrtIntersect1");
    REFUSED(kdrtOccluded1(scene, &context, &rh.ray), ERR_NOT_COMMITTED, "scene");
    CHECK(memcmp(&rh, &untouched, sizeof rh) == 0, "and for kdrtOccluded1");
    kdrtReleaseGeometry(g);
    kdrtReleaseScene(scene);
}

static void bad_ids(void)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry g = new_triangles(device, vertices, 3, indices, 1);
    kdrtAttachGeometry(scene, g);
    REFUSED_RETURNS(kdrtGetGeometry(scene, 99), NULL, ERR_GEOM_ID, "geomID");
    REFUSED_RETURNS(kdrtGetGeometry(scene, KDRT_INVALID_GEOMETRY_ID), NULL, ERR_GEOM_ID, "geomID");
    CHECK(kdrtGetGeometry(scene, 0) == g, "the attached geometry is still found");
    kdrtReleaseGeometry(g);
    kdrtReleaseScene(scene);
}

int main(void)
{
    device = new_test_device();
    error_log_reset(&log_);
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log_);
    null_handles();
    wrong_enum_values();
    bad_layouts();
    uncommitted_scene();
    bad_ids();
    kdrtReleaseDevice(device);
    return check_summary();
}
