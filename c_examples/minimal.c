/*
 * minimal.c: the smallest complete kdrt program.
 *
 * It creates a device and a scene holding one triangle, commits the scene
 * (which builds the kd-tree), traces one ray and prints what it hit.
 *
 * Build (from the repository, after `cargo build`):
 *   cc -std=c99 -Wall -Wextra -Werror -Iinclude c_examples/minimal.c \
 *      target/debug/libkdrt.a -lstdc++ -lpthread -ldl -lm -o minimal
 * or, against an installed kdrt (./install --prefix DIR), with the Makefile:
 *   PKG_CONFIG_PATH=DIR/lib/pkgconfig make -C c_examples
 *
 * kdrt's API is Embree 3's with kdrt in place of rtc: a program written for
 * Embree 3 ports by renaming rtcFoo to kdrtFoo, RTCFoo to KDRTFoo and
 * RTC_FOO to KDRT_FOO.
 */
#include <kdrt.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

/* kdrt reports errors here as well as through kdrtGetDeviceError. */
static void on_error(void *user_ptr, enum KDRTError code, const char *message)
{
    (void)user_ptr;
    fprintf(stderr, "kdrt error %d: %s\n", (int)code, message);
}

int main(void)
{
    /* NULL: the default configuration. */
    KDRTDevice device = kdrtNewDevice(NULL);
    if (device == NULL) {
        fprintf(stderr, "cannot create a kdrt device (error %d)\n", (int)kdrtGetDeviceError(NULL));
        return 1;
    }
    kdrtSetDeviceErrorFunction(device, on_error, NULL);

    /* One triangle. kdrt allocates the buffers; we fill them in. */
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    float *vertices = (float *)kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3,
                                                        3 * sizeof(float), 3);
    unsigned *indices = (unsigned *)kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0,
                                                             KDRT_FORMAT_UINT3, 3 * sizeof(unsigned), 1);
    if (vertices == NULL || indices == NULL) {
        kdrtReleaseGeometry(geometry);
        kdrtReleaseDevice(device);
        return 1;
    }
    static const float corners[9] = {
        0.0f, 0.0f, 0.0f, /* p0 */
        1.0f, 0.0f, 0.0f, /* p1 */
        0.0f, 1.0f, 0.0f, /* p2 */
    };
    static const unsigned triangle[3] = {0, 1, 2};
    memcpy(vertices, corners, sizeof corners);
    memcpy(indices, triangle, sizeof triangle);
    kdrtCommitGeometry(geometry);

    /* The scene takes its own reference to the geometry. */
    KDRTScene scene = kdrtNewScene(device);
    unsigned geom_id = kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);

    /* A ray from (0.25, 0.25, -1) up the z axis, over t in (0, inf).
     * Fields left out (time, id, flags) are zero, as they must be. */
    struct KDRTRayHit rayhit = {
        .ray = {.org_x = 0.25f, .org_y = 0.25f, .org_z = -1.0f,
                .dir_x = 0.0f, .dir_y = 0.0f, .dir_z = 1.0f,
                .tnear = 0.0f, .tfar = INFINITY, .mask = 0xFFFFFFFFu},
        .hit = {.geomID = KDRT_INVALID_GEOMETRY_ID, .instID = {KDRT_INVALID_GEOMETRY_ID}},
    };

    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    kdrtIntersect1(scene, &context, &rayhit);

    if (rayhit.hit.geomID != KDRT_INVALID_GEOMETRY_ID) {
        printf("hit geometry %u (attached as %u), triangle %u, at t = %g, u = %g, v = %g, Ng = (%g, %g, %g)\n",
               rayhit.hit.geomID, geom_id, rayhit.hit.primID, rayhit.ray.tfar, rayhit.hit.u, rayhit.hit.v,
               rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z);
    } else {
        printf("missed\n");
    }

    kdrtReleaseScene(scene);
    kdrtReleaseDevice(device);
    return 0;
}
