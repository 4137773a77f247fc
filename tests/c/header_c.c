/*
 * header_c.c: kdrt.h compiles on its own as C99 with every warning an error
 * (-std=c99 -Wall -Wextra -Werror), its C-facing structs have Embree 3's
 * sizes, alignments and field offsets, and its functions have Embree's
 * signatures. Compiled with -DKDRT_TEST_AGAINST_EMBREE the same assertions
 * are checked against Embree's own types, which is where the numbers come
 * from (embree3/rtcore_ray.h, rtcore_common.h, RTC_MAX_INSTANCE_LEVEL_COUNT 1).
 */
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

/* After kdrt.h, so that kdrt.h is shown to need nothing before it. */
#include <stddef.h>
#include <stdio.h>
#include <sys/types.h>

#define ASSERT_LAYOUT(type, size, align)                                   \
    _Static_assert(sizeof(type) == (size), #type " is " #size " bytes"); \
    _Static_assert(_Alignof(type) == (align), #type " is aligned to " #align " bytes")

#define ASSERT_OFFSET(type, field, offset) \
    _Static_assert(offsetof(type, field) == (offset), #type "." #field " is at byte " #offset)

/* Single rays. */
ASSERT_LAYOUT(struct KDRTRay, 48, 16);
ASSERT_LAYOUT(struct KDRTHit, 32, 16);
ASSERT_LAYOUT(struct KDRTRayHit, 80, 16);
ASSERT_LAYOUT(struct KDRTIntersectContext, 24, 8);
ASSERT_LAYOUT(struct KDRTBounds, 32, 16);

ASSERT_OFFSET(struct KDRTRay, org_x, 0);
ASSERT_OFFSET(struct KDRTRay, tnear, 12);
ASSERT_OFFSET(struct KDRTRay, dir_x, 16);
ASSERT_OFFSET(struct KDRTRay, time, 28);
ASSERT_OFFSET(struct KDRTRay, tfar, 32);
ASSERT_OFFSET(struct KDRTRay, mask, 36);
ASSERT_OFFSET(struct KDRTRay, id, 40);
ASSERT_OFFSET(struct KDRTRay, flags, 44);
ASSERT_OFFSET(struct KDRTHit, Ng_x, 0);
ASSERT_OFFSET(struct KDRTHit, u, 12);
ASSERT_OFFSET(struct KDRTHit, v, 16);
ASSERT_OFFSET(struct KDRTHit, primID, 20);
ASSERT_OFFSET(struct KDRTHit, geomID, 24);
ASSERT_OFFSET(struct KDRTHit, instID, 28);
ASSERT_OFFSET(struct KDRTRayHit, ray, 0);
ASSERT_OFFSET(struct KDRTRayHit, hit, 48);
ASSERT_OFFSET(struct KDRTBounds, lower_x, 0);
ASSERT_OFFSET(struct KDRTBounds, upper_x, 16);

/* Packets of 4, 8 and 16 rays, structure of arrays. */
ASSERT_LAYOUT(struct KDRTRay4, 192, 16);
ASSERT_LAYOUT(struct KDRTHit4, 128, 16);
ASSERT_LAYOUT(struct KDRTRayHit4, 320, 16);
ASSERT_LAYOUT(struct KDRTRay8, 384, 32);
ASSERT_LAYOUT(struct KDRTHit8, 256, 32);
ASSERT_LAYOUT(struct KDRTRayHit8, 640, 32);
ASSERT_LAYOUT(struct KDRTRay16, 768, 64);
ASSERT_LAYOUT(struct KDRTHit16, 512, 64);
ASSERT_LAYOUT(struct KDRTRayHit16, 1280, 64);

ASSERT_OFFSET(struct KDRTRay4, tfar, 128);
ASSERT_OFFSET(struct KDRTHit4, geomID, 96);
ASSERT_OFFSET(struct KDRTRayHit4, hit, 192);
ASSERT_OFFSET(struct KDRTRay8, tfar, 256);
ASSERT_OFFSET(struct KDRTHit8, geomID, 192);
ASSERT_OFFSET(struct KDRTRayHit8, hit, 384);
ASSERT_OFFSET(struct KDRTRay16, tfar, 512);
ASSERT_OFFSET(struct KDRTHit16, geomID, 384);
ASSERT_OFFSET(struct KDRTRayHit16, hit, 768);

/* Point queries, their packets, context and callback arguments. */
ASSERT_LAYOUT(struct KDRTPointQuery, 32, 16);
ASSERT_LAYOUT(struct KDRTPointQuery4, 80, 16);
ASSERT_LAYOUT(struct KDRTPointQuery8, 160, 32);
ASSERT_LAYOUT(struct KDRTPointQuery16, 320, 64);
ASSERT_LAYOUT(struct KDRTPointQueryContext, 144, 16);
ASSERT_LAYOUT(struct KDRTPointQueryFunctionArguments, 48, 16);

ASSERT_OFFSET(struct KDRTPointQuery, time, 12);
ASSERT_OFFSET(struct KDRTPointQuery, radius, 16);
ASSERT_OFFSET(struct KDRTPointQuery4, radius, 64);
ASSERT_OFFSET(struct KDRTPointQuery8, radius, 128);
ASSERT_OFFSET(struct KDRTPointQuery16, radius, 256);
ASSERT_OFFSET(struct KDRTPointQueryContext, inst2world, 64);
ASSERT_OFFSET(struct KDRTPointQueryContext, instID, 128);
ASSERT_OFFSET(struct KDRTPointQueryContext, instStackSize, 132);
ASSERT_OFFSET(struct KDRTPointQueryFunctionArguments, userPtr, 8);
ASSERT_OFFSET(struct KDRTPointQueryFunctionArguments, primID, 16);
ASSERT_OFFSET(struct KDRTPointQueryFunctionArguments, geomID, 20);
ASSERT_OFFSET(struct KDRTPointQueryFunctionArguments, context, 24);
ASSERT_OFFSET(struct KDRTPointQueryFunctionArguments, similarityScale, 32);

_Static_assert(KDRT_INVALID_GEOMETRY_ID == 0xFFFFFFFFu, "KDRT_INVALID_GEOMETRY_ID is (unsigned)-1");
_Static_assert(KDRT_ERROR_NONE == 0 && KDRT_ERROR_UNKNOWN == 1 && KDRT_ERROR_INVALID_ARGUMENT == 2 &&
                   KDRT_ERROR_INVALID_OPERATION == 3 && KDRT_ERROR_OUT_OF_MEMORY == 4 &&
                   KDRT_ERROR_UNSUPPORTED_CPU == 5 && KDRT_ERROR_CANCELLED == 6,
               "error codes have Embree's values");
_Static_assert(KDRT_FORMAT_UCHAR == 0x1001 && KDRT_FORMAT_UINT3 == 0x5003 && KDRT_FORMAT_FLOAT3 == 0x9003,
               "formats have Embree's values");
_Static_assert(KDRT_BUFFER_TYPE_INDEX == 0 && KDRT_BUFFER_TYPE_VERTEX == 1, "buffer types have Embree's values");
_Static_assert(KDRT_GEOMETRY_TYPE_TRIANGLE == 0 && KDRT_GEOMETRY_TYPE_QUAD == 1,
               "geometry types have Embree's values");

/*
 * Each function has Embree's signature: with -Werror an incompatible pointer
 * in this initializer does not compile. The table has external linkage, so
 * linking proves each function is defined and exported.
 */
struct kdrt_api_table {
    KDRTDevice (*new_device)(const char *);
    void (*retain_device)(KDRTDevice);
    void (*release_device)(KDRTDevice);
    ssize_t (*get_device_property)(KDRTDevice, enum KDRTDeviceProperty);
    enum KDRTError (*get_device_error)(KDRTDevice);
    void (*set_device_error_function)(KDRTDevice, void (*)(void *, enum KDRTError, const char *), void *);

    KDRTScene (*new_scene)(KDRTDevice);
    void (*retain_scene)(KDRTScene);
    void (*release_scene)(KDRTScene);
    unsigned int (*attach_geometry)(KDRTScene, KDRTGeometry);
    void (*attach_geometry_by_id)(KDRTScene, KDRTGeometry, unsigned int);
    void (*detach_geometry)(KDRTScene, unsigned int);
    KDRTGeometry (*get_geometry)(KDRTScene, unsigned int);
    void (*commit_scene)(KDRTScene);
    void (*get_scene_bounds)(KDRTScene, struct KDRTBounds *);

    KDRTGeometry (*new_geometry)(KDRTDevice, enum KDRTGeometryType);
    void (*retain_geometry)(KDRTGeometry);
    void (*release_geometry)(KDRTGeometry);
    void (*commit_geometry)(KDRTGeometry);
    void (*enable_geometry)(KDRTGeometry);
    void (*disable_geometry)(KDRTGeometry);
    void (*set_geometry_mask)(KDRTGeometry, unsigned int);
    void (*set_geometry_user_data)(KDRTGeometry, void *);
    void *(*get_geometry_user_data)(KDRTGeometry);
    void (*set_shared_geometry_buffer)(KDRTGeometry, enum KDRTBufferType, unsigned int, enum KDRTFormat,
                                       const void *, size_t, size_t, size_t);
    void *(*set_new_geometry_buffer)(KDRTGeometry, enum KDRTBufferType, unsigned int, enum KDRTFormat, size_t,
                                     size_t);
    void *(*get_geometry_buffer_data)(KDRTGeometry, enum KDRTBufferType, unsigned int);
    void (*update_geometry_buffer)(KDRTGeometry, enum KDRTBufferType, unsigned int);

    void (*intersect1)(KDRTScene, struct KDRTIntersectContext *, struct KDRTRayHit *);
    void (*occluded1)(KDRTScene, struct KDRTIntersectContext *, struct KDRTRay *);
    bool (*point_query)(KDRTScene, struct KDRTPointQuery *, struct KDRTPointQueryContext *, KDRTPointQueryFunction,
                        void *);
    bool (*point_query4)(const int *, KDRTScene, struct KDRTPointQuery4 *, struct KDRTPointQueryContext *,
                         KDRTPointQueryFunction, void **);
    bool (*point_query8)(const int *, KDRTScene, struct KDRTPointQuery8 *, struct KDRTPointQueryContext *,
                         KDRTPointQueryFunction, void **);
    bool (*point_query16)(const int *, KDRTScene, struct KDRTPointQuery16 *, struct KDRTPointQueryContext *,
                          KDRTPointQueryFunction, void **);
    void (*set_geometry_point_query_function)(KDRTGeometry, KDRTPointQueryFunction);
#ifndef KDRT_TEST_AGAINST_EMBREE
    /* Real exported functions in kdrt; inline ones in Embree. */
    void (*init_intersect_context)(struct KDRTIntersectContext *);
    void (*init_point_query_context)(struct KDRTPointQueryContext *);
#endif
};

const struct kdrt_api_table kdrt_api_table = {
    .new_device = kdrtNewDevice,
    .retain_device = kdrtRetainDevice,
    .release_device = kdrtReleaseDevice,
    .get_device_property = kdrtGetDeviceProperty,
    .get_device_error = kdrtGetDeviceError,
    .set_device_error_function = kdrtSetDeviceErrorFunction,
    .new_scene = kdrtNewScene,
    .retain_scene = kdrtRetainScene,
    .release_scene = kdrtReleaseScene,
    .attach_geometry = kdrtAttachGeometry,
    .attach_geometry_by_id = kdrtAttachGeometryByID,
    .detach_geometry = kdrtDetachGeometry,
    .get_geometry = kdrtGetGeometry,
    .commit_scene = kdrtCommitScene,
    .get_scene_bounds = kdrtGetSceneBounds,
    .new_geometry = kdrtNewGeometry,
    .retain_geometry = kdrtRetainGeometry,
    .release_geometry = kdrtReleaseGeometry,
    .commit_geometry = kdrtCommitGeometry,
    .enable_geometry = kdrtEnableGeometry,
    .disable_geometry = kdrtDisableGeometry,
    .set_geometry_mask = kdrtSetGeometryMask,
    .set_geometry_user_data = kdrtSetGeometryUserData,
    .get_geometry_user_data = kdrtGetGeometryUserData,
    .set_shared_geometry_buffer = kdrtSetSharedGeometryBuffer,
    .set_new_geometry_buffer = kdrtSetNewGeometryBuffer,
    .get_geometry_buffer_data = kdrtGetGeometryBufferData,
    .update_geometry_buffer = kdrtUpdateGeometryBuffer,
    .intersect1 = kdrtIntersect1,
    .occluded1 = kdrtOccluded1,
    .point_query = kdrtPointQuery,
    .point_query4 = kdrtPointQuery4,
    .point_query8 = kdrtPointQuery8,
    .point_query16 = kdrtPointQuery16,
    .set_geometry_point_query_function = kdrtSetGeometryPointQueryFunction,
#ifndef KDRT_TEST_AGAINST_EMBREE
    .init_intersect_context = kdrtInitIntersectContext,
    .init_point_query_context = kdrtInitPointQueryContext,
#endif
};

int main(void)
{
    printf("ok   struct sizes, alignments and offsets, and enum values, match Embree 3 (static assertions)\n");
    printf("ok   %d functions have Embree 3's signatures and link\n",
           (int)(sizeof kdrt_api_table / sizeof kdrt_api_table.new_device));
    printf("2 passed, 0 failed\n");
    return 0;
}
