// header_cpp.cpp: kdrt.h compiles on its own as C++11 with every warning an
// error (-std=c++11 -Wall -Wextra -Werror), its structs keep their C layout
// in C++, and its functions have C linkage: this program links against the
// library and runs one ray. Compiled with -DKDRT_TEST_AGAINST_EMBREE it does
// the same with Embree 3's header.
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include <cmath>
#include <cstdio>

// The device under test and the hit-distance tolerance are the C tests' own.
#include "check.h"

static_assert(sizeof(KDRTRay) == 48 && alignof(KDRTRay) == 16, "KDRTRay: 48 bytes, aligned to 16");
static_assert(sizeof(KDRTHit) == 32 && alignof(KDRTHit) == 16, "KDRTHit: 32 bytes, aligned to 16");
static_assert(sizeof(KDRTRayHit) == 80, "KDRTRayHit: 80 bytes");
static_assert(sizeof(KDRTIntersectContext) == 24, "KDRTIntersectContext: 24 bytes");
static_assert(sizeof(KDRTBounds) == 32 && alignof(KDRTBounds) == 16, "KDRTBounds: 32 bytes, aligned to 16");
static_assert(sizeof(KDRTRayHit16) == 1280 && alignof(KDRTRayHit16) == 64, "KDRTRayHit16: 1280 bytes, aligned to 64");

static void check(bool ok, const char *what)
{
    CHECK(ok, what);
}

int main()
{
    KDRTDevice device = new_test_device();

    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    float *v = static_cast<float *>(kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0,
                                                             KDRT_FORMAT_FLOAT3, 3 * sizeof(float), 3));
    unsigned *i = static_cast<unsigned *>(kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0,
                                                                   KDRT_FORMAT_UINT3, 3 * sizeof(unsigned), 1));
    check(v != nullptr && i != nullptr, "kdrtSetNewGeometryBuffer returns buffers");
    if (v == nullptr || i == nullptr)
        return 1;
    const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (int k = 0; k < 9; k++)
        v[k] = corners[k];
    i[0] = 0;
    i[1] = 1;
    i[2] = 2;
    kdrtCommitGeometry(geometry);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);

    KDRTRayHit rayhit{};
    rayhit.ray.org_x = 0.25f;
    rayhit.ray.org_y = 0.25f;
    rayhit.ray.org_z = -1.0f;
    rayhit.ray.dir_z = 1.0f;
    rayhit.ray.tfar = INFINITY;
    rayhit.ray.mask = 0xFFFFFFFFu;
    rayhit.hit.geomID = KDRT_INVALID_GEOMETRY_ID;
    KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    kdrtIntersect1(scene, &context, &rayhit);
    check(rayhit.hit.geomID == 0, "a ray traced from C++ hits");
    CHECK_T(rayhit.ray.tfar, 1.0f, "at t = 1");
    check(kdrtGetDeviceError(device) == KDRT_ERROR_NONE, "no error");

    // The helpers over rays and hits in SOA layout (what filter callbacks receive): a block of
    // N = 4 rayhits, element 2 read out and a hit written back.
    const unsigned N = 4;
    float block[20 * N];
    for (unsigned k = 0; k < 20 * N; k++)
        block[k] = static_cast<float>(k);
    KDRTRayHitN *rayhitN = reinterpret_cast<KDRTRayHitN *>(block);
    KDRTRayHit element = kdrtGetRayHitFromRayHitN(rayhitN, N, 2);
    check(element.ray.org_x == 2 && element.ray.tnear == 3 * N + 2 && element.ray.tfar == 8 * N + 2,
          "kdrtGetRayHitFromRayHitN reads ray 2's components N apart");
    check(element.hit.u == 12 * N + 3 * N + 2, "and its hit after the ray's 12 components");
    KDRTHitN *hitN = reinterpret_cast<KDRTHitN *>(block + 12 * N);
    KDRTHit written = rayhit.hit;
    kdrtCopyHitToHitN(hitN, &written, N, 1);
    KDRTHit read = kdrtGetHitFromHitN(hitN, N, 1);
    check(read.geomID == written.geomID && read.primID == written.primID && read.u == written.u &&
              read.instID[0] == written.instID[0],
          "kdrtCopyHitToHitN writes what kdrtGetHitFromHitN reads back");
    check(block[12 * N + 6 * N + 2] == 6 * N + 2 + 12 * N, "and nothing of the other elements");

    kdrtReleaseScene(scene);
    kdrtReleaseDevice(device);
    return check_summary();
}
