// api_exceptions.cpp: a C++ host throws from its callbacks, and the process goes on.
//
// Embree catches what a filter or a monitor throws and reports it as an error
// (KDRT_ERROR_UNKNOWN, with the exception's message) to the error callback;
// what the error callback throws reaches the caller of the failed function.
// A C++ host that turns errors into exceptions in its error callback thus sees
// every callback's exception at the call it made. This program checks that,
// for the error callback itself (an invalid geometry type), intersection and
// occlusion filters of a geometry and of the context, on single rays, packets
// of 4, 8 and 16 and streams, the progress monitor and the memory monitor, a
// user geometry's bounds, intersect and occluded callbacks and a filter they
// call through kdrtFilterIntersection; and
// that afterwards the device and the scene answer as before: the same query
// gives the right hit, a later commit works. With an error callback that does
// not throw, the call returns and the callback hears KDRT_ERROR_UNKNOWN with
// the exception's message. Compiled with -DKDRT_TEST_AGAINST_EMBREE it runs the
// same checks on Embree 3, but for kdrt's own promises: the device's error
// code is set even when the callback throws (Embree records it after the
// callback returns), a ray is left as it was (Embree's occlusion ray keeps the
// distance the filter was shown), and a failed commit leaves the previous one.
#ifdef KDRT_TEST_AGAINST_EMBREE
#include "embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "check.h"

namespace {

// What the host's callbacks do.
struct Host {
    bool error_throws = true;       // the error callback rethrows the error as an exception
    bool filter_throws = false;     // filters throw
    bool throw_non_standard = false;  // filters throw an int, not a std::exception
    bool user_throws = false;       // the user geometry's intersect and occluded callbacks throw
    bool bounds_throws = false;     // the user geometry's bounds callback throws
    int errors = 0;                 // errors heard
    KDRTError last_code = KDRT_ERROR_NONE;
    std::string last_message;
};

Host host;

// The host's exception for a kdrt error.
struct HostError : std::runtime_error {
    KDRTError code;
    HostError(KDRTError c, const char *message) : std::runtime_error(message), code(c) {}
};

void on_error(void *, KDRTError code, const char *message)
{
    host.errors++;
    host.last_code = code;
    host.last_message = message != nullptr ? message : "";
    if (host.error_throws)
        throw HostError(code, message);
}

void throwing_filter(const KDRTFilterFunctionNArguments *)
{
    if (!host.filter_throws)
        return;
    if (host.throw_non_standard)
        throw 42;
    throw std::runtime_error("thrown by the filter");
}

// A user geometry of one primitive, the box over the triangle's square from z = -1 to 0 (below
// the triangle), hit at z = -0.5 by the rays below; its callbacks throw when the host says.
void user_bounds(const KDRTBoundsFunctionArguments *args)
{
    if (host.bounds_throws)
        throw std::runtime_error("thrown by the bounds callback");
    KDRTBounds *b = args->bounds_o;
    b->lower_x = 0, b->lower_y = 0, b->lower_z = -1;
    b->upper_x = 1, b->upper_y = 1, b->upper_z = 0;
}

void user_intersect(const KDRTIntersectFunctionNArguments *args)
{
    if (host.user_throws)
        throw std::runtime_error("thrown by the intersect callback");
    float *ray = reinterpret_cast<float *>(args->rayhit);
    unsigned n = args->N;
    for (unsigned i = 0; i < n; i++) {
        float t = (ray[2 * n + i] + 0.5f) / -ray[6 * n + i];  // where z = -0.5
        if (args->valid[i] != -1 || !(t > ray[3 * n + i] && t < ray[8 * n + i]))
            continue;
        KDRTHit hit;
        std::memset(&hit, 0, sizeof hit);
        hit.geomID = args->geomID;
        hit.instID[0] = args->context->instID[0];
        int keep = -1;
        KDRTFilterFunctionNArguments filter = {&keep, args->geometryUserPtr, args->context,
                                               reinterpret_cast<KDRTRayN *>(args->rayhit),
                                               reinterpret_cast<KDRTHitN *>(&hit), 1};
        kdrtFilterIntersection(args, &filter);
        if (keep != -1)
            continue;
        ray[8 * n + i] = t;
        float *h = reinterpret_cast<float *>(&hit);
        for (unsigned k = 0; k < 8; k++)
            ray[(12 + k) * n + i] = h[k];
    }
}

void user_occluded(const KDRTOccludedFunctionNArguments *args)
{
    if (host.user_throws)
        throw std::runtime_error("thrown by the occluded callback");
    float *ray = reinterpret_cast<float *>(args->ray);
    for (unsigned i = 0; i < args->N; i++)
        if (args->valid[i] == -1)
            ray[8 * args->N + i] = -INFINITY;
}

bool throwing_progress(void *, double)
{
    throw std::runtime_error("thrown by the progress monitor");
}

bool throwing_memory_monitor(void *, ssize_t, bool)
{
    throw std::runtime_error("thrown by the memory monitor");
}

const float VERTICES[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
const unsigned INDICES[] = {0, 1, 2};

// A ray straight down onto the triangle, which it hits at t = 1.
KDRTRayHit down()
{
    return ray_toward(0.25f, 0.25f, 1.0f, 0.0f, 0.0f, -1.0f);
}

// Calls `call`; true when it threw the host's exception for `code` whose message mentions `text`.
template <typename Call> bool throws_host_error(Call call, KDRTError code, const char *text)
{
    try {
        call();
    } catch (const HostError &error) {
        return error.code == code && std::strstr(error.what(), text) != nullptr;
    } catch (...) {
        return false;
    }
    return false;
}

// Calls `call`; true when it threw the host's exception for any error.
template <typename Call> bool throws_any_host_error(Call call)
{
    try {
        call();
    } catch (const HostError &) {
        return true;
    } catch (...) {
        return false;
    }
    return false;
}

// True when `t` is the distance 1 the rays below hit the triangle at (to the precision of the
// library under test).
bool at_one(float t)
{
    return std::fabs(t - 1.0f) <= 1e-6f;
}

// The scene of one triangle whose geometry has the throwing filters; with `context_filter`, the
// scene calls the context's filter.
KDRTScene filtered_scene(KDRTDevice device, bool context_filter)
{
    KDRTScene scene = kdrtNewScene(device);
    if (context_filter)
        kdrtSetSceneFlags(scene, KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, VERTICES, 0,
                                3 * sizeof(float), 3);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, INDICES, 0,
                                3 * sizeof(unsigned), 1);
    if (!context_filter) {
        kdrtSetGeometryIntersectFilterFunction(geometry, throwing_filter);
        kdrtSetGeometryOccludedFilterFunction(geometry, throwing_filter);
    }
    kdrtCommitGeometry(geometry);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);
    return scene;
}

// A packet of W rays down onto the triangle, lane 0 active, with no hit yet.
template <typename P, int W> void fill_packet(P &packet, int *valid)
{
    std::memset(&packet, 0, sizeof packet);
    for (int i = 0; i < W; i++) {
        valid[i] = i == 0 ? -1 : 0;
        packet.ray.org_x[i] = 0.25f;
        packet.ray.org_y[i] = 0.25f;
        packet.ray.org_z[i] = 1.0f;
        packet.ray.dir_z[i] = -1.0f;
        packet.ray.tfar[i] = INFINITY;
        packet.ray.mask[i] = 0xFFFFFFFFu;
        packet.hit.geomID[i] = KDRT_INVALID_GEOMETRY_ID;
    }
}

// Every query kind on `scene` with filters that throw (with `context_filter`, the context's,
// which only a scene with KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION may be given): each call
// throws the host's error and writes no hit; with the filters quiet again the scene answers.
void queries_pass_the_exception(KDRTScene scene, bool context_filter, const char *label)
{
    std::string what = label;
    KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    if (context_filter)
        context.filter = throwing_filter;
    host.filter_throws = true;

    KDRTRayHit rayhit = down();
    CHECK(throws_host_error([&] { kdrtIntersect1(scene, &context, &rayhit); }, KDRT_ERROR_UNKNOWN,
                            "thrown by the filter"),
          (what + ": kdrtIntersect1's caller catches the filter's exception").c_str());
    CHECK(rayhit.hit.geomID == KDRT_INVALID_GEOMETRY_ID, (what + ": the ray's hit is left as it was").c_str());
#ifndef KDRT_TEST_AGAINST_EMBREE
    KDRTDevice device = kdrtGetSceneDevice(scene);
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_UNKNOWN, (what + ": the device holds KDRT_ERROR_UNKNOWN").c_str());
    kdrtReleaseDevice(device);
#endif

    KDRTRay ray = down().ray;
    CHECK(throws_host_error([&] { kdrtOccluded1(scene, &context, &ray); }, KDRT_ERROR_UNKNOWN, "thrown by the filter"),
          (what + ": kdrtOccluded1's caller catches it").c_str());
#ifndef KDRT_TEST_AGAINST_EMBREE
    CHECK(ray.tfar == INFINITY, (what + ": the occlusion ray is left as it was").c_str());
#endif

    alignas(16) KDRTRayHit4 p4;
    alignas(32) KDRTRayHit8 p8;
    alignas(64) KDRTRayHit16 p16;
    int valid[16];
    fill_packet<KDRTRayHit4, 4>(p4, valid);
    CHECK(throws_host_error([&] { kdrtIntersect4(valid, scene, &context, &p4); }, KDRT_ERROR_UNKNOWN, "filter"),
          (what + ": kdrtIntersect4's caller catches it").c_str());
    fill_packet<KDRTRayHit8, 8>(p8, valid);
    CHECK(throws_host_error([&] { kdrtIntersect8(valid, scene, &context, &p8); }, KDRT_ERROR_UNKNOWN, "filter"),
          (what + ": kdrtIntersect8's caller catches it").c_str());
    fill_packet<KDRTRayHit16, 16>(p16, valid);
    CHECK(throws_host_error([&] { kdrtIntersect16(valid, scene, &context, &p16); }, KDRT_ERROR_UNKNOWN, "filter"),
          (what + ": kdrtIntersect16's caller catches it").c_str());
    fill_packet<KDRTRayHit4, 4>(p4, valid);
    CHECK(throws_host_error([&] { kdrtOccluded4(valid, scene, &context, &p4.ray); }, KDRT_ERROR_UNKNOWN, "filter"),
          (what + ": kdrtOccluded4's caller catches it").c_str());

    KDRTRayHit stream[3] = {down(), down(), down()};
    CHECK(throws_host_error([&] { kdrtIntersect1M(scene, &context, stream, 3, sizeof(KDRTRayHit)); },
                            KDRT_ERROR_UNKNOWN, "filter"),
          (what + ": kdrtIntersect1M's caller catches it").c_str());

    host.throw_non_standard = true;
    rayhit = down();
    CHECK(throws_host_error([&] { kdrtIntersect1(scene, &context, &rayhit); }, KDRT_ERROR_UNKNOWN, "unknown"),
          (what + ": an exception of no std type is reported as unknown").c_str());
    host.throw_non_standard = false;

    // The error callback quiet: the call returns and the device holds the error.
    host.error_throws = false;
    host.errors = 0;
    rayhit = down();
    kdrtIntersect1(scene, &context, &rayhit);
    CHECK(host.errors == 1 && host.last_code == KDRT_ERROR_UNKNOWN &&
              host.last_message.find("thrown by the filter") != std::string::npos,
          (what + ": with a quiet error callback, it hears KDRT_ERROR_UNKNOWN and the message").c_str());
    CHECK(rayhit.hit.geomID == KDRT_INVALID_GEOMETRY_ID, (what + ": and the hit is left as it was").c_str());
    host.error_throws = true;

    host.filter_throws = false;
    rayhit = down();
    kdrtIntersect1(scene, &context, &rayhit);
    CHECK(rayhit.hit.geomID == 0 && at_one(rayhit.ray.tfar), (what + ": afterwards the same ray hits").c_str());
    fill_packet<KDRTRayHit8, 8>(p8, valid);
    kdrtIntersect8(valid, scene, &context, &p8);
    CHECK(p8.hit.geomID[0] == 0, (what + ": and so does the same packet").c_str());
}

// A scene of the user geometry alone, whose filter throws when the host says.
KDRTScene user_scene(KDRTDevice device)
{
    KDRTScene scene = kdrtNewScene(device);
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_USER);
    kdrtSetGeometryUserPrimitiveCount(geometry, 1);
    kdrtSetGeometryBoundsFunction(geometry, user_bounds, nullptr);
    kdrtSetGeometryIntersectFunction(geometry, user_intersect);
    kdrtSetGeometryOccludedFunction(geometry, user_occluded);
    kdrtSetGeometryIntersectFilterFunction(geometry, throwing_filter);
    kdrtCommitGeometry(geometry);
    kdrtAttachGeometry(scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(scene);
    return scene;
}

// A user geometry's callbacks throw, and a filter one calls: each query's caller catches the
// host's error; the bounds callback throws: the commit's caller catches it.
void user_geometry_passes_the_exception(KDRTDevice device)
{
    KDRTScene scene = user_scene(device);
    expect_no_error(device, "a scene of user geometry commits");
    KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);

    host.user_throws = true;
    KDRTRayHit rayhit = down();
    CHECK(throws_host_error([&] { kdrtIntersect1(scene, &context, &rayhit); }, KDRT_ERROR_UNKNOWN,
                            "thrown by the intersect callback"),
          "user geometry: kdrtIntersect1's caller catches the intersect callback's exception");
    CHECK(rayhit.hit.geomID == KDRT_INVALID_GEOMETRY_ID, "user geometry: the ray's hit is left as it was");
    KDRTRay ray = down().ray;
    CHECK(throws_host_error([&] { kdrtOccluded1(scene, &context, &ray); }, KDRT_ERROR_UNKNOWN,
                            "thrown by the occluded callback"),
          "user geometry: kdrtOccluded1's caller catches the occluded callback's exception");
    alignas(16) KDRTRayHit4 p4;
    int valid[4];
    fill_packet<KDRTRayHit4, 4>(p4, valid);
    CHECK(throws_host_error([&] { kdrtIntersect4(valid, scene, &context, &p4); }, KDRT_ERROR_UNKNOWN, "callback"),
          "user geometry: kdrtIntersect4's caller catches it");
    host.user_throws = false;

    host.filter_throws = true;
    rayhit = down();
    CHECK(throws_host_error([&] { kdrtIntersect1(scene, &context, &rayhit); }, KDRT_ERROR_UNKNOWN,
                            "thrown by the filter"),
          "user geometry: a filter that throws inside kdrtFilterIntersection reaches kdrtIntersect1's caller");
    CHECK(rayhit.hit.geomID == KDRT_INVALID_GEOMETRY_ID, "user geometry: and the hit is left as it was");
    host.filter_throws = false;

    rayhit = down();
    kdrtIntersect1(scene, &context, &rayhit);
    CHECK(rayhit.hit.geomID == 0 && std::fabs(rayhit.ray.tfar - 1.5f) <= 1e-6f,
          "user geometry: afterwards the same ray hits the primitive");

    host.bounds_throws = true;
    KDRTGeometry geometry = kdrtGetGeometry(scene, 0);
    kdrtCommitGeometry(geometry);
    kdrtGetDeviceError(device);
    CHECK(throws_host_error([&] { kdrtCommitScene(scene); }, KDRT_ERROR_UNKNOWN, "thrown by the bounds callback"),
          "user geometry: kdrtCommitScene's caller catches the bounds callback's exception");
    host.bounds_throws = false;
    kdrtGetDeviceError(device);
    kdrtCommitScene(scene);
    expect_no_error(device, "user geometry: a commit with a quiet bounds callback works");
    rayhit = down();
    kdrtIntersect1(scene, &context, &rayhit);
    CHECK(rayhit.hit.geomID == 0, "user geometry: and its scene answers");
    kdrtReleaseScene(scene);
}

}  // namespace

int main()
{
    KDRTDevice device = new_test_device();
    kdrtSetDeviceErrorFunction(device, on_error, nullptr);
    kdrtGetDeviceError(device);

    // Embree calls a bad geometry type KDRT_ERROR_UNKNOWN, kdrt KDRT_ERROR_INVALID_ARGUMENT.
    CHECK(throws_any_host_error([&] { kdrtNewGeometry(device, (KDRTGeometryType)999); }),
          "the error callback's exception reaches kdrtNewGeometry's caller");
#ifndef KDRT_TEST_AGAINST_EMBREE
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_INVALID_ARGUMENT, "the device holds the error");
#endif

    KDRTScene scene = filtered_scene(device, false);
    expect_no_error(device, "a scene with throwing filters commits");
    queries_pass_the_exception(scene, false, "geometry filters");
    kdrtReleaseScene(scene);

    scene = filtered_scene(device, true);
    queries_pass_the_exception(scene, true, "the context filter");

    // The progress monitor throws from the commit of a changed scene (a second triangle, 10 to
    // the right): the commit's caller catches it; a commit without the monitor works.
    static const float SECOND[] = {10, 0, 0, 11, 0, 0, 10, 1, 0};
    KDRTGeometry second = new_triangles(device, SECOND, 3, INDICES, 1);
    kdrtAttachGeometry(scene, second);
    kdrtReleaseGeometry(second);
    kdrtGetDeviceError(device);
    kdrtSetSceneProgressMonitorFunction(scene, throwing_progress, nullptr);
    CHECK(throws_host_error([&] { kdrtCommitScene(scene); }, KDRT_ERROR_UNKNOWN, "thrown by the progress monitor"),
          "kdrtCommitScene's caller catches the progress monitor's exception");
#ifndef KDRT_TEST_AGAINST_EMBREE
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_UNKNOWN, "the device holds KDRT_ERROR_UNKNOWN");
    CHECK(hit_id(scene, 0.25f, 0.25f, 1.0f, 0.0f, 0.0f, -1.0f) == 0 &&
              hit_id(scene, 10.25f, 0.25f, 1.0f, 0.0f, 0.0f, -1.0f) == KDRT_INVALID_GEOMETRY_ID,
          "the scene still answers from its previous commit");
#endif
    kdrtSetSceneProgressMonitorFunction(scene, nullptr, nullptr);
    kdrtGetDeviceError(device);
    kdrtCommitScene(scene);
    expect_no_error(device, "a commit without the monitor works");
    CHECK(hit_id(scene, 0.25f, 0.25f, 1.0f, 0.0f, 0.0f, -1.0f) == 0 &&
              hit_id(scene, 10.25f, 0.25f, 1.0f, 0.0f, 0.0f, -1.0f) == 1,
          "and the new commit answers, with the second triangle");
    kdrtReleaseScene(scene);

    user_geometry_passes_the_exception(device);

    // The memory monitor throws when asked for a new buffer's bytes.
    kdrtGetDeviceError(device);
    kdrtSetDeviceMemoryMonitorFunction(device, throwing_memory_monitor, nullptr);
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    CHECK(throws_host_error(
              [&] {
                  kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, 3 * sizeof(float), 3);
              },
              KDRT_ERROR_UNKNOWN, "thrown by the memory monitor"),
          "kdrtSetNewGeometryBuffer's caller catches the memory monitor's exception");
#ifndef KDRT_TEST_AGAINST_EMBREE
    CHECK_EQ_U(kdrtGetDeviceError(device), KDRT_ERROR_UNKNOWN, "the device holds KDRT_ERROR_UNKNOWN");
#endif
    kdrtSetDeviceMemoryMonitorFunction(device, nullptr, nullptr);
    CHECK(kdrtSetNewGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, 3 * sizeof(float), 3) !=
              nullptr,
          "without the monitor the buffer is made");
    kdrtReleaseGeometry(geometry);

    kdrtReleaseDevice(device);
    return check_summary();
}
