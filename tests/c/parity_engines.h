/*
 * parity_engines.h: the two engines, Embree and kdrt, built and traced through the same calls.
 *
 * A part of parity.c, which includes it once after its constants and types; not a header of
 * its own (its functions are static, and it reads parity.c's definitions).
 */

#ifndef PARITY_ENGINES_H
#define PARITY_ENGINES_H

/* ---- the two engines -------------------------------------------------------------------- */

/*
 * DEFINE_ENGINE(NAME, fn, TY, CONFIG) defines `int NAME(const Mesh*, const RaySet*, Outcome* out[],
 * Timing*)`, which builds the mesh as a triangle geometry with shared buffers in a new device
 * and scene of the API whose functions start with `fn` and types with `TY` (rtc/RTC or
 * kdrt/KDRT), traces every ray, and stores one Outcome per ray in out[kind][i]. One body serves
 * both APIs: their types are distinct but have the same shape, and the harness must call each
 * exactly the same way. Returns 0, or -1 after printing the device error.
 */
#define DEFINE_ENGINE(NAME, fn, TY, CONFIG)                                                     \
  static int NAME##_check(TY##Device device, const char* step) {                               \
    int error = (int)fn##GetDeviceError(device);                                                \
    if (error != (int)TY##_ERROR_NONE) {                                                        \
      fprintf(stderr, "parity: %s: %s failed with error %d\n", #fn, step, error);               \
      return -1;                                                                                \
    }                                                                                           \
    return 0;                                                                                   \
  }                                                                                             \
                                                                                                \
  static TY##Scene NAME##_build(TY##Device device, const Mesh* mesh) {                          \
    TY##Scene scene = fn##NewScene(device);                                                     \
    fn##SetSceneBuildQuality(scene, (enum TY##BuildQuality)build_quality);                     \
    TY##Geometry geometry = fn##NewGeometry(device, TY##_GEOMETRY_TYPE_TRIANGLE);               \
    fn##SetSharedGeometryBuffer(geometry, TY##_BUFFER_TYPE_VERTEX, 0, TY##_FORMAT_FLOAT3,       \
                                mesh->positions, 0, 3 * sizeof(float), mesh->vertex_count);     \
    fn##SetSharedGeometryBuffer(geometry, TY##_BUFFER_TYPE_INDEX, 0, TY##_FORMAT_UINT3,         \
                                mesh->indices, 0, 3 * sizeof(uint32_t), mesh->triangle_count);  \
    fn##SetGeometryBuildQuality(geometry, (enum TY##BuildQuality)build_quality);               \
    fn##CommitGeometry(geometry);                                                               \
    unsigned int id = fn##AttachGeometry(scene, geometry);                                      \
    fn##ReleaseGeometry(geometry);                                                              \
    fn##CommitScene(scene);                                                                     \
    if (id != MESH_GEOMETRY_ID)                                                                 \
      fprintf(stderr, "parity: %s: geometry got ID %u, expected %u\n", #fn, id,                 \
              MESH_GEOMETRY_ID);                                                                \
    return scene;                                                                               \
  }                                                                                             \
                                                                                                \
  static Outcome NAME##_intersect(TY##Scene scene, const RayRecord* r) {                        \
    struct TY##IntersectContext context;                                                        \
    fn##InitIntersectContext(&context);                                                         \
    struct TY##RayHit rh;                                                                       \
    memset(&rh, 0, sizeof rh);                                                                  \
    rh.ray.org_x = r->org[0], rh.ray.org_y = r->org[1], rh.ray.org_z = r->org[2];               \
    rh.ray.dir_x = r->dir[0], rh.ray.dir_y = r->dir[1], rh.ray.dir_z = r->dir[2];               \
    rh.ray.tnear = r->tnear, rh.ray.tfar = r->tfar, rh.ray.mask = r->mask;                      \
    rh.hit.geomID = TY##_INVALID_GEOMETRY_ID;                                                   \
    rh.hit.primID = TY##_INVALID_GEOMETRY_ID;                                                   \
    fn##Intersect1(scene, &context, &rh);                                                       \
    Outcome o = {rh.ray.tfar, rh.hit.geomID, rh.hit.primID,                                     \
                 rh.hit.geomID != TY##_INVALID_GEOMETRY_ID};                                    \
    return o;                                                                                   \
  }                                                                                             \
                                                                                                \
  static Outcome NAME##_occluded(TY##Scene scene, const RayRecord* r) {                         \
    struct TY##IntersectContext context;                                                        \
    fn##InitIntersectContext(&context);                                                         \
    struct TY##Ray ray;                                                                         \
    memset(&ray, 0, sizeof ray);                                                                \
    ray.org_x = r->org[0], ray.org_y = r->org[1], ray.org_z = r->org[2];                        \
    ray.dir_x = r->dir[0], ray.dir_y = r->dir[1], ray.dir_z = r->dir[2];                        \
    ray.tnear = r->tnear, ray.tfar = r->tfar, ray.mask = r->mask;                               \
    fn##Occluded1(scene, &context, &ray);                                                       \
    Outcome o = {NAN, TY##_INVALID_GEOMETRY_ID, TY##_INVALID_GEOMETRY_ID,                       \
                 ray.tfar == -INFINITY};                                                        \
    return o;                                                                                   \
  }                                                                                             \
                                                                                                \
  static int NAME(const Mesh* mesh, const RaySet* set, Outcome* out[KIND_COUNT], Timing* time) { \
    TY##Device device = fn##NewDevice(CONFIG);                                                  \
    if (!device) {                                                                              \
      fprintf(stderr, "parity: %s: cannot create a device\n", #fn);                             \
      return -1;                                                                                \
    }                                                                                           \
    double start = now_seconds();                                                               \
    TY##Scene scene = NAME##_build(device, mesh);                                               \
    time->build = now_seconds() - start;                                                        \
    int status = NAME##_check(device, "building the scene");                                    \
    for (int kind = 0; kind < KIND_COUNT && !status; ++kind) {                                  \
      start = now_seconds();                                                                    \
      for (uint32_t i = 0; i < set->count[kind]; ++i)                                           \
        out[kind][i] = is_occlusion_kind(kind) ? NAME##_occluded(scene, &set->rays[kind][i])    \
                                               : NAME##_intersect(scene, &set->rays[kind][i]);  \
      time->trace[kind] = now_seconds() - start;                                                \
      status = NAME##_check(device, KIND_NAMES[kind]);                                          \
    }                                                                                           \
    fn##ReleaseScene(scene);                                                                    \
    fn##ReleaseDevice(device);                                                                  \
    return status;                                                                              \
  }

DEFINE_ENGINE(run_embree, rtc, RTC, embree_config)
DEFINE_ENGINE(run_kdrt, kdrt, KDRT, kdrt_config)

#endif /* PARITY_ENGINES_H */
