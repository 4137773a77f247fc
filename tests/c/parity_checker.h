/*
 * parity_checker.h: the double-precision checker of hits and the ray-by-ray comparison.
 *
 * A part of parity.c, which includes it once after its constants and types; not a header of
 * its own (its functions are static, and it reads parity.c's definitions).
 */

#ifndef PARITY_CHECKER_H
#define PARITY_CHECKER_H

/* ---- the double-precision checker ------------------------------------------------------- */

typedef struct Vec3d { double x, y, z; } Vec3d;

static Vec3d v3(double x, double y, double z) { Vec3d v = {x, y, z}; return v; }
static Vec3d sub(Vec3d a, Vec3d b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static Vec3d add_scaled(Vec3d a, Vec3d b, double s) { return v3(a.x + s * b.x, a.y + s * b.y, a.z + s * b.z); }
static double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static Vec3d cross(Vec3d a, Vec3d b) {
  return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static double length(Vec3d a) { return sqrt(dot(a, a)); }
static double max_abs(Vec3d a) { return fmax(fabs(a.x), fmax(fabs(a.y), fabs(a.z))); }
static Vec3d from_floats(const float* p) { return v3(p[0], p[1], p[2]); }

typedef struct Triangle { Vec3d p0, p1, p2; } Triangle;

static Triangle triangle_of(const Mesh* mesh, uint32_t prim) {
  const uint32_t* i = &mesh->indices[3 * (size_t)prim];
  Triangle t = {from_floats(&mesh->positions[3 * (size_t)i[0]]),
                from_floats(&mesh->positions[3 * (size_t)i[1]]),
                from_floats(&mesh->positions[3 * (size_t)i[2]])};
  return t;
}

/*
 * How far `point` is from triangle `tri`, in world units, as the checker measures it: the larger
 * of its distance to the triangle's plane and, projected onto the plane, its distance outside
 * the farthest edge (0 inside). Degenerate (zero-area) triangles are infinitely far from every
 * point. Barycentrics of the projection q = p0 + u e1 + v e2 are u = ((q - p0) x e2).n / |n|^2
 * and v = (e1 x (q - p0)).n / |n|^2 with n = e1 x e2; a negative weight w_i puts q a distance of
 * -w_i * |n| / |edge opposite i| outside that edge.
 */
static double distance_from_triangle(Triangle tri, Vec3d point) {
  Vec3d e1 = sub(tri.p1, tri.p0), e2 = sub(tri.p2, tri.p0);
  Vec3d n = cross(e1, e2);
  double area2 = length(n);
  if (area2 == 0.0) return INFINITY;
  Vec3d rel = sub(point, tri.p0);
  double plane_distance = dot(rel, n) / area2;
  Vec3d q = add_scaled(rel, n, -plane_distance / area2);
  double u = dot(cross(q, e2), n) / (area2 * area2);
  double v = dot(cross(e1, q), n) / (area2 * area2);
  double w[3] = {1.0 - u - v, u, v};
  double opposite_edge[3] = {length(sub(tri.p2, tri.p1)), length(e2), length(e1)};
  double distance = fabs(plane_distance);
  for (int k = 0; k < 3; ++k)
    if (w[k] < 0.0) distance = fmax(distance, -w[k] * area2 / opposite_edge[k]);
  return distance;
}

/* The checker's tolerance for a ray and triangle, in world units. */
static double hit_tolerance(Triangle tri, Vec3d origin, Vec3d point) {
  double scale = fmax(max_abs(origin), max_abs(point));
  scale = fmax(scale, fmax(max_abs(tri.p0), fmax(max_abs(tri.p1), max_abs(tri.p2))));
  return HIT_TOLERANCE_RELATIVE * scale;
}

/*
 * How wrong the closest hit `o` of ray `r` is, in units of the checker's tolerance: 0 to 1 for a
 * real hit (a valid triangle ID, tnear < t <= tfar, the hit point on that triangle within
 * tolerance), more than 1 otherwise (infinity for a bad ID, t outside the segment, or a
 * degenerate triangle).
 */
static double closest_hit_error(const Mesh* mesh, const RayRecord* r, const Outcome* o) {
  if (o->geom_id != MESH_GEOMETRY_ID || o->prim_id >= mesh->triangle_count) return INFINITY;
  if (!(o->t > r->tnear && o->t <= r->tfar)) return INFINITY;
  Triangle tri = triangle_of(mesh, o->prim_id);
  Vec3d origin = from_floats(r->org);
  Vec3d point = add_scaled(origin, from_floats(r->dir), o->t);
  return distance_from_triangle(tri, point) / hit_tolerance(tri, origin, point);
}

static int closest_hit_is_real(const Mesh* mesh, const RayRecord* r, const Outcome* o) {
  return closest_hit_error(mesh, r, o) <= 1.0;
}

/* True when some triangle crosses the segment (tnear, tfar] of `r`, within the checker's
 * tolerance: brute force over the mesh, in double precision. */
static int segment_is_blocked(const Mesh* mesh, const RayRecord* r) {
  Vec3d origin = from_floats(r->org), dir = from_floats(r->dir);
  double dir_length = length(dir);
  for (uint32_t prim = 0; prim < mesh->triangle_count; ++prim) {
    Triangle tri = triangle_of(mesh, prim);
    Vec3d n = cross(sub(tri.p1, tri.p0), sub(tri.p2, tri.p0));
    double denominator = dot(dir, n);
    if (denominator == 0.0) continue;
    double t = dot(sub(tri.p0, origin), n) / denominator;
    Vec3d point = add_scaled(origin, dir, t);
    double tolerance = hit_tolerance(tri, origin, point);
    double t_slack = tolerance / dir_length;
    if (t <= r->tnear - t_slack || t > r->tfar + t_slack) continue;
    if (distance_from_triangle(tri, point) <= tolerance) return 1;
  }
  return 0;
}

/* ---- comparing ---------------------------------------------------------------------------- */

static int t_agrees(float a, float b) {
  return fabs((double)a - (double)b) <= T_AGREEMENT_RELATIVE * fmax(fabs(a), fabs(b));
}

/* The comparison state of one scene: the mesh the checks read, and the budgets of the costly
 * checks and of the detail lines. */
typedef struct Checker {
  const char* scene;
  const Mesh* mesh;
  int brute_force_left;   /* brute-force occlusion checks of kdrt hits */
  int calibration_left;   /* brute-force occlusion checks of Embree hits */
  int details_left;       /* DISAGREE lines still to print */
} Checker;

/* Checks kdrt's answer on a disagreeing ray; returns 1 when it is a false hit and counts it
 * (or counts it unchecked once the brute-force budget is spent). */
static int check_kdrt_hit(Checker* c, int kind, const RayRecord* r, const Outcome* k, Tally* tally) {
  int is_false = 0;
  if (!is_occlusion_kind(kind)) {
    is_false = !closest_hit_is_real(c->mesh, r, k);
  } else if (c->brute_force_left > 0) {
    --c->brute_force_left;
    is_false = !segment_is_blocked(c->mesh, r);
  } else {
    ++tally->unchecked;
  }
  tally->false_kdrt += is_false;
  return is_false;
}

/* Calibrates the checker on Embree's answer: closest hits always, occlusions on a sample. */
static void check_embree_hit(Checker* c, int kind, const RayRecord* r, const Outcome* e, Tally* tally) {
  if (!e->hit) return;
  if (!is_occlusion_kind(kind)) {
    if (!closest_hit_is_real(c->mesh, r, e)) ++tally->checker_rejects_embree;
  } else if (c->calibration_left > 0) {
    --c->calibration_left;
    if (!segment_is_blocked(c->mesh, r)) ++tally->checker_rejects_embree;
  }
}

/* Prints one disagreeing ray in full (while the detail budget lasts). For closest hits the
 * errors are the checker's measure of each engine's hit, in units of its tolerance (<= 1: real). */
static void print_disagreement(Checker* c, int kind, uint32_t index, const RayRecord* r,
                               const Outcome* e, const Outcome* k, int kdrt_false) {
  if (c->details_left <= 0) return;
  --c->details_left;
  printf("DISAGREE %s %s ray %u org %.9g %.9g %.9g dir %.9g %.9g %.9g tnear %.9g tfar %.9g\n",
         c->scene, KIND_NAMES[kind], index, r->org[0], r->org[1], r->org[2], r->dir[0], r->dir[1],
         r->dir[2], r->tnear, r->tfar);
  if (is_occlusion_kind(kind)) {
    printf("  embree %s, kdrt %s%s\n", e->hit ? "occluded" : "clear", k->hit ? "occluded" : "clear",
           kdrt_false ? " (FALSE: no triangle on the segment)" : "");
    return;
  }
  printf("  embree %s t %.9g prim %u error %.3g | kdrt %s t %.9g prim %u error %.3g%s\n",
         e->hit ? "hit" : "miss", e->t, e->prim_id, e->hit ? closest_hit_error(c->mesh, r, e) : 0.0,
         k->hit ? "hit" : "miss", k->t, k->prim_id, k->hit ? closest_hit_error(c->mesh, r, k) : 0.0,
         kdrt_false ? " (FALSE)" : "");
}

/* Compares one ray's two outcomes and counts the result. */
static void compare_ray(Checker* c, int kind, uint32_t index, const RayRecord* r, const Outcome* e,
                        const Outcome* k, Tally* tally) {
  ++tally->rays;
  int agree = e->hit == k->hit && (!e->hit || is_occlusion_kind(kind) || t_agrees(e->t, k->t));
  if (agree) { ++tally->agree; return; }
  ++tally->disagree;
  if (k->hit && !e->hit) ++tally->kdrt_only;
  else if (e->hit && !k->hit) ++tally->embree_only;
  else ++tally->t_diff;
  int kdrt_false = k->hit && check_kdrt_hit(c, kind, r, k, tally);
  print_disagreement(c, kind, index, r, e, k, kdrt_false);
}

static void tally_add(Tally* sum, const Tally* t) {
  sum->rays += t->rays, sum->agree += t->agree, sum->disagree += t->disagree;
  sum->kdrt_only += t->kdrt_only, sum->embree_only += t->embree_only, sum->t_diff += t->t_diff;
  sum->false_kdrt += t->false_kdrt, sum->unchecked += t->unchecked;
  sum->checker_rejects_embree += t->checker_rejects_embree;
}

static double agreement_percent(const Tally* t) {
  return t->rays ? 100.0 * (double)t->agree / (double)t->rays : 100.0;
}

#endif /* PARITY_CHECKER_H */
