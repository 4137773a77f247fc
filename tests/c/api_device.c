/*
 * api_device.c: devices, configuration strings, reference counts, errors and
 * the error callback, and the version properties.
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

static const float quad_vertices[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
static const unsigned quad_indices[] = {0, 1, 2, 1, 3, 2};

static void config_strings(void)
{
    KDRTDevice device = kdrtNewDevice(NULL);
    CHECK(device != NULL, "NULL config: the default device is created");
    kdrtReleaseDevice(device);

    device = kdrtNewDevice("threads=2,verbose=0");
    CHECK(device != NULL, "\"threads=2,verbose=0\" is accepted");
    expect_no_error(NULL, "\"threads=2,verbose=0\"");
    kdrtReleaseDevice(device);

    device = kdrtNewDevice("threads=1,no_such_key=3");
    CHECK(device != NULL, "an unknown key is ignored");
    kdrtReleaseDevice(device);

    device = kdrtNewDevice("threads=abc");
    CHECK(device == NULL, "\"threads=abc\" (malformed value) returns NULL");
    /* Embree 3.13.5 reports KDRT_ERROR_UNKNOWN here; any error will do. */
    CHECK(kdrtGetDeviceError(NULL) != KDRT_ERROR_NONE, "the failed creation sets the device-less error");
    expect_no_error(NULL, "reading the device-less error cleared it");

    device = kdrtNewDevice("verbose=abc");
    CHECK(device == NULL, "\"verbose=abc\" (malformed value) returns NULL");
    CHECK(kdrtGetDeviceError(NULL) != KDRT_ERROR_NONE, "the failed creation sets the device-less error");
    expect_no_error(NULL, "reading the device-less error cleared it");
}

static void reference_counts(void)
{
    KDRTDevice device = new_test_device();
    kdrtRetainDevice(device);
    kdrtReleaseDevice(device);
    KDRTScene scene = kdrtNewScene(device);
    CHECK(scene != NULL, "after retain + release the device still creates scenes");
    expect_no_error(device, "retain + release");

    /* The scene holds the device: releasing the caller's last reference
     * leaves the scene working. */
    KDRTGeometry geometry = new_triangles(device, quad_vertices, 4, quad_indices, 2);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtReleaseDevice(device);
    kdrtCommitScene(scene);
    CHECK_EQ_U(hit_id(scene, 0.25f, 0.25f, -1, 0, 0, 1), 0, "a scene outliving its device's handle still traces");
    kdrtReleaseScene(scene);
}

static void error_codes_and_callback(void)
{
    struct error_log log;
    error_log_reset(&log);
    KDRTDevice device = new_test_device();
    KDRTDevice other = new_test_device();
    kdrtSetDeviceErrorFunction(device, error_log_callback, &log);
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry geometry = new_triangles(device, quad_vertices, 4, quad_indices, 2);
    expect_no_error(device, "a fresh device");

    /* The reserved ID cannot be given to a geometry. */
    kdrtAttachGeometryByID(scene, geometry, KDRT_INVALID_GEOMETRY_ID);
    expect_error(device, &log, KDRT_ERROR_INVALID_ARGUMENT, "geomID", "attach by the invalid ID");

    /* Detaching an ID nothing holds is not allowed. */
    kdrtDetachGeometry(scene, 7);
    expect_error(device, &log, KDRT_ERROR_INVALID_OPERATION, "geomID", "detach an unused ID");

    /* The first error sticks until it is read; the callback sees each. */
    kdrtAttachGeometryByID(scene, geometry, KDRT_INVALID_GEOMETRY_ID);
    kdrtDetachGeometry(scene, 7);
    CHECK_EQ_U(log.calls, 2, "the callback ran for each of two errors");
    CHECK_EQ_U(log.code, KDRT_ERROR_INVALID_OPERATION, "the callback's last code is the second error's");
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_INVALID_ARGUMENT, "the stored error is the first one");
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_NONE, "reading the error cleared it");
    error_log_reset(&log);

    /* Errors belong to their device. */
    kdrtDetachGeometry(scene, 7);
    CHECK_EQ_U(kdrtGetDeviceError(other), KDRT_ERROR_NONE, "another device does not see the error");
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_INVALID_OPERATION, "the device that erred does");
    error_log_reset(&log);

    /* A NULL callback disables the callback, not the error code. */
    kdrtSetDeviceErrorFunction(device, NULL, NULL);
    kdrtDetachGeometry(scene, 7);
    CHECK_EQ_U(log.calls, 0, "a NULL callback is not called");
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_INVALID_OPERATION, "the code is set without a callback");

    kdrtReleaseGeometry(geometry);
    kdrtReleaseScene(scene);
    kdrtReleaseDevice(other);
    kdrtReleaseDevice(device);
}

static void version_properties(void)
{
    KDRTDevice device = new_test_device();
    long long version = (long long)kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_VERSION);
    long long major = (long long)kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_VERSION_MAJOR);
    long long minor = (long long)kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_VERSION_MINOR);
    long long patch = (long long)kdrtGetDeviceProperty(device, KDRT_DEVICE_PROPERTY_VERSION_PATCH);
    printf("     version property %lld = %lld.%lld.%lld\n", version, major, minor, patch);
    CHECK(version > 0, "the combined version is positive");
    CHECK(major >= 0 && minor >= 0 && minor < 100 && patch >= 0 && patch < 100,
          "minor and patch fit two decimal digits");
    CHECK_EQ_U(version, major * 10000 + minor * 100 + patch, "VERSION is MAJOR.MINOR.PATCH, two digits each");
#if defined(KDRT_VERSION_MAJOR) && defined(KDRT_VERSION_MINOR) && defined(KDRT_VERSION_PATCH)
    CHECK_EQ_U(major, KDRT_VERSION_MAJOR, "VERSION_MAJOR matches the header");
    CHECK_EQ_U(minor, KDRT_VERSION_MINOR, "VERSION_MINOR matches the header");
    CHECK_EQ_U(patch, KDRT_VERSION_PATCH, "VERSION_PATCH matches the header");
#else
    printf("     (the header defines no KDRT_VERSION_MAJOR/MINOR/PATCH to compare with)\n");
#endif
    expect_no_error(device, "the version properties");
    kdrtReleaseDevice(device);
}

int main(void)
{
    config_strings();
    reference_counts();
    error_codes_and_callback();
    version_properties();
    return check_summary();
}
