/*
 * render.c: a small renderer on kdrt.h alone. It reads an OBJ file (positions and faces),
 * builds one kdrt scene, and draws a picture through a pinhole camera: each pixel's camera
 * ray, a shadow ray to every light, Lambertian shading of the geometric normal under point
 * lights and spotlights. Tiles of the picture are traced on several threads. It writes a
 * binary PPM and prints the triangles, the build time and the rays traced per second.
 *
 *   render SCENE.obj OUT.ppm WIDTH HEIGHT THREADS EYE_X EYE_Y EYE_Z AT_X AT_Y AT_Z LIGHT...
 *
 * where each LIGHT is `p X Y Z INTENSITY` (a point light) or
 * `s X Y Z DIR_X DIR_Y DIR_Z CONE_DEGREES INTENSITY` (a spotlight). Irradiance falls off with
 * the square of the distance.
 *
 * Built with -DKDRT_TEST_AGAINST_EMBREE it calls Embree 3 instead, through the tests' header
 * that spells Embree's API with kdrt's names, so the same source measures both libraries.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime under -std=c99 */

#ifdef KDRT_TEST_AGAINST_EMBREE
#include "../tests/c/embree_as_kdrt.h"
#else
#include <kdrt.h>
#endif

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define TILE 16
#define MAX_LIGHTS 16
#define FIELD_OF_VIEW_DEGREES 60.0f
#define ALBEDO 0.75f
#define AMBIENT 0.05f
/* Shadow rays start this far (relative to the hit's distance) off the surface and stop as
 * far short of the light. */
#define SURFACE_OFFSET 1e-4f
#define PI_F 3.14159265f

typedef struct { float x, y, z; } vec3;

static vec3 v3(float x, float y, float z) { vec3 v = {x, y, z}; return v; }
static vec3 add(vec3 a, vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static vec3 sub(vec3 a, vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static vec3 scale(vec3 a, float s) { return v3(a.x * s, a.y * s, a.z * s); }
static float dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static vec3 cross(vec3 a, vec3 b) { return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x); }
static vec3 normalize(vec3 a) { float l = sqrtf(dot(a, a)); return l > 0.0f ? scale(a, 1.0f / l) : a; }

struct light {
    vec3 position, direction;
    float intensity, cos_cone; /* cos_cone = -2 for a point light */
};

/* What the tracing threads share. */
struct job {
    KDRTScene scene;
    int width, height, tiles_x, tiles_y, next_tile;
    vec3 eye, forward, right, up;
    struct light lights[MAX_LIGHTS];
    int light_count;
    unsigned char *pixels;
    unsigned long long rays;
    pthread_mutex_t lock;
};

/* The positions and triangles of an OBJ file's `v` and `f` lines (polygons as fans). */
static int read_obj(const char *path, float **vertices, size_t *vertex_count, unsigned **indices, size_t *triangle_count)
{
    FILE *file = fopen(path, "r");
    if (!file) {
        perror(path);
        return 0;
    }
    size_t vcap = 1024, icap = 1024, nv = 0, ni = 0;
    float *v = malloc(vcap * 3 * sizeof *v + 4 * sizeof *v); /* Embree reads one float past the end */
    unsigned *ix = malloc(icap * 3 * sizeof *ix);
    char line[4096];
    while (v && ix && fgets(line, sizeof line, file)) {
        if (line[0] == 'v' && line[1] == ' ') {
            if (nv == vcap) {
                vcap *= 2;
                v = realloc(v, vcap * 3 * sizeof *v + 4 * sizeof *v);
                if (!v) break;
            }
            if (sscanf(line + 2, "%f %f %f", &v[3 * nv], &v[3 * nv + 1], &v[3 * nv + 2]) == 3) nv++;
        } else if (line[0] == 'f' && line[1] == ' ') {
            long corner[64];
            int n = 0;
            for (char *p = strtok(line + 2, " \t\r\n"); p && n < 64; p = strtok(NULL, " \t\r\n")) {
                long i = strtol(p, NULL, 10);
                corner[n++] = i < 0 ? (long)nv + i : i - 1;
            }
            for (int k = 2; k < n; ++k) {
                if (ni == icap) {
                    icap *= 2;
                    ix = realloc(ix, icap * 3 * sizeof *ix);
                    if (!ix) break;
                }
                ix[3 * ni] = (unsigned)corner[0], ix[3 * ni + 1] = (unsigned)corner[k - 1], ix[3 * ni + 2] = (unsigned)corner[k];
                ni++;
            }
        }
    }
    fclose(file);
    if (!v || !ix) {
        fprintf(stderr, "%s: out of memory\n", path);
        return 0;
    }
    *vertices = v, *vertex_count = nv, *indices = ix, *triangle_count = ni;
    return 1;
}

/* The light reaching `point` (facing it) from `light`, before shadow and cosine. */
static float irradiance(const struct light *light, vec3 point)
{
    vec3 d = sub(point, light->position);
    float distance_squared = dot(d, d);
    if (distance_squared <= 0.0f) return 0.0f;
    if (light->cos_cone > -1.5f && dot(normalize(d), light->direction) < light->cos_cone) return 0.0f;
    return light->intensity / distance_squared;
}

/* The grey level (0 to 1) of the camera ray `rh`'s hit. */
static float shade(struct job *job, struct KDRTRayHit *rh, struct KDRTIntersectContext *context, unsigned long long *rays)
{
    if (rh->hit.geomID == KDRT_INVALID_GEOMETRY_ID) return 0.0f;
    vec3 dir = v3(rh->ray.dir_x, rh->ray.dir_y, rh->ray.dir_z);
    vec3 point = add(v3(rh->ray.org_x, rh->ray.org_y, rh->ray.org_z), scale(dir, rh->ray.tfar));
    vec3 normal = normalize(v3(rh->hit.Ng_x, rh->hit.Ng_y, rh->hit.Ng_z));
    if (dot(normal, dir) > 0.0f) normal = scale(normal, -1.0f);
    vec3 origin = add(point, scale(normal, SURFACE_OFFSET * rh->ray.tfar));
    float level = AMBIENT;
    for (int i = 0; i < job->light_count; ++i) {
        vec3 to_light = sub(job->lights[i].position, origin);
        float distance = sqrtf(dot(to_light, to_light));
        vec3 l = normalize(to_light);
        float cosine = dot(normal, l);
        if (cosine <= 0.0f || distance <= 0.0f) continue;
        struct KDRTRay shadow;
        memset(&shadow, 0, sizeof shadow);
        shadow.org_x = origin.x, shadow.org_y = origin.y, shadow.org_z = origin.z;
        shadow.dir_x = l.x, shadow.dir_y = l.y, shadow.dir_z = l.z;
        shadow.tnear = 0.0f;
        shadow.tfar = distance * (1.0f - SURFACE_OFFSET);
        shadow.mask = 0xFFFFFFFFu;
        kdrtOccluded1(job->scene, context, &shadow);
        ++*rays;
        if (shadow.tfar >= 0.0f) level += ALBEDO * cosine * irradiance(&job->lights[i], point);
    }
    return level;
}

/* A tracing thread: takes tiles until none is left. */
static void *trace_tiles(void *arg)
{
    struct job *job = arg;
    struct KDRTIntersectContext context;
    kdrtInitIntersectContext(&context);
    context.flags = KDRT_INTERSECT_CONTEXT_FLAG_COHERENT;
    unsigned long long rays = 0;
    float half = tanf(FIELD_OF_VIEW_DEGREES * 0.5f * PI_F / 180.0f), aspect = (float)job->width / (float)job->height;
    for (;;) {
        pthread_mutex_lock(&job->lock);
        int tile = job->next_tile++;
        pthread_mutex_unlock(&job->lock);
        if (tile >= job->tiles_x * job->tiles_y) break;
        int x0 = (tile % job->tiles_x) * TILE, y0 = (tile / job->tiles_x) * TILE;
        for (int y = y0; y < y0 + TILE && y < job->height; ++y) {
            for (int x = x0; x < x0 + TILE && x < job->width; ++x) {
                float nx = (2.0f * ((float)x + 0.5f) / (float)job->width - 1.0f) * half * aspect;
                float ny = (1.0f - 2.0f * ((float)y + 0.5f) / (float)job->height) * half;
                vec3 d = normalize(add(job->forward, add(scale(job->right, nx), scale(job->up, ny))));
                struct KDRTRayHit rh;
                memset(&rh, 0, sizeof rh);
                rh.ray.org_x = job->eye.x, rh.ray.org_y = job->eye.y, rh.ray.org_z = job->eye.z;
                rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
                rh.ray.tnear = 0.0f;
                rh.ray.tfar = INFINITY;
                rh.ray.mask = 0xFFFFFFFFu;
                rh.hit.geomID = KDRT_INVALID_GEOMETRY_ID;
                rh.hit.instID[0] = KDRT_INVALID_GEOMETRY_ID;
                kdrtIntersect1(job->scene, &context, &rh);
                ++rays;
                float level = shade(job, &rh, &context, &rays);
                float encoded = powf(level < 1.0f ? level : 1.0f, 1.0f / 2.2f);
                unsigned char *p = &job->pixels[3 * ((size_t)y * (size_t)job->width + (size_t)x)];
                p[0] = p[1] = p[2] = (unsigned char)(encoded * 255.0f + 0.5f);
            }
        }
    }
    pthread_mutex_lock(&job->lock);
    job->rays += rays;
    pthread_mutex_unlock(&job->lock);
    return NULL;
}

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static float number(char **argv, int i) { return strtof(argv[i], NULL); }

/* The lights from argv[first..argc); the count, or -1 with a message on a malformed one. */
static int read_lights(int argc, char **argv, int first, struct light *lights)
{
    int n = 0;
    for (int i = first; i < argc && n < MAX_LIGHTS; ++n) {
        if (strcmp(argv[i], "p") == 0 && i + 4 < argc) {
            lights[n].position = v3(number(argv, i + 1), number(argv, i + 2), number(argv, i + 3));
            lights[n].intensity = number(argv, i + 4);
            lights[n].cos_cone = -2.0f;
            i += 5;
        } else if (strcmp(argv[i], "s") == 0 && i + 8 < argc) {
            lights[n].position = v3(number(argv, i + 1), number(argv, i + 2), number(argv, i + 3));
            lights[n].direction = normalize(v3(number(argv, i + 4), number(argv, i + 5), number(argv, i + 6)));
            lights[n].cos_cone = cosf(number(argv, i + 7) * PI_F / 180.0f);
            lights[n].intensity = number(argv, i + 8);
            i += 9;
        } else {
            fprintf(stderr, "render: a light is `p X Y Z INTENSITY` or `s X Y Z DX DY DZ CONE INTENSITY`, not `%s`\n", argv[i]);
            return -1;
        }
    }
    return n;
}

int main(int argc, char **argv)
{
    if (argc < 12) {
        fprintf(stderr, "usage: render SCENE.obj OUT.ppm WIDTH HEIGHT THREADS EYE_X EYE_Y EYE_Z AT_X AT_Y AT_Z LIGHT...\n");
        return 2;
    }
    static struct job job;
    job.width = atoi(argv[3]), job.height = atoi(argv[4]);
    int threads = atoi(argv[5]);
    if (job.width <= 0 || job.height <= 0 || threads <= 0 || threads > 256) {
        fprintf(stderr, "render: width, height and threads (at most 256) must be positive\n");
        return 2;
    }
    job.eye = v3(number(argv, 6), number(argv, 7), number(argv, 8));
    vec3 at = v3(number(argv, 9), number(argv, 10), number(argv, 11));
    job.forward = normalize(sub(at, job.eye));
    job.right = normalize(cross(job.forward, v3(0.0f, 1.0f, 0.0f)));
    job.up = cross(job.right, job.forward);
    job.light_count = read_lights(argc, argv, 12, job.lights);
    if (job.light_count < 0) return 2;

    float *vertices;
    unsigned *indices;
    size_t vertex_count, triangle_count;
    if (!read_obj(argv[1], &vertices, &vertex_count, &indices, &triangle_count)) return 1;

    char config[32];
    snprintf(config, sizeof config, "threads=%d", threads);
    KDRTDevice device = kdrtNewDevice(config);
    if (!device) {
        fprintf(stderr, "render: no device\n");
        return 1;
    }
    double start = seconds();
    job.scene = kdrtNewScene(device);
    kdrtSetSceneBuildQuality(job.scene, KDRT_BUILD_QUALITY_MEDIUM);
    KDRTGeometry geometry = kdrtNewGeometry(device, KDRT_GEOMETRY_TYPE_TRIANGLE);
    kdrtSetGeometryBuildQuality(geometry, KDRT_BUILD_QUALITY_MEDIUM);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_VERTEX, 0, KDRT_FORMAT_FLOAT3, vertices, 0, 3 * sizeof(float), vertex_count);
    kdrtSetSharedGeometryBuffer(geometry, KDRT_BUFFER_TYPE_INDEX, 0, KDRT_FORMAT_UINT3, indices, 0, 3 * sizeof(unsigned), triangle_count);
    kdrtCommitGeometry(geometry);
    kdrtAttachGeometry(job.scene, geometry);
    kdrtReleaseGeometry(geometry);
    kdrtCommitScene(job.scene);
    double build = seconds() - start;
    if (kdrtGetDeviceError(device) != KDRT_ERROR_NONE) {
        fprintf(stderr, "render: the scene could not be built\n");
        return 1;
    }

    job.tiles_x = (job.width + TILE - 1) / TILE, job.tiles_y = (job.height + TILE - 1) / TILE;
    job.pixels = calloc((size_t)job.width * (size_t)job.height, 3);
    pthread_mutex_init(&job.lock, NULL);
    pthread_t workers[256];
    start = seconds();
    for (int i = 0; i < threads; ++i) pthread_create(&workers[i], NULL, trace_tiles, &job);
    for (int i = 0; i < threads; ++i) pthread_join(workers[i], NULL);
    double trace = seconds() - start;

    FILE *out = fopen(argv[2], "wb");
    if (!out) {
        perror(argv[2]);
        return 1;
    }
    fprintf(out, "P6\n%d %d\n255\n", job.width, job.height);
    fwrite(job.pixels, 3, (size_t)job.width * (size_t)job.height, out);
    fclose(out);
    printf("triangles %zu, lights %d, build %.3f s, %llu rays in %.3f s: %.2f Mrays/s on %d threads\n", triangle_count,
           job.light_count, build, job.rays, trace, (double)job.rays / trace / 1e6, threads);

    kdrtReleaseScene(job.scene);
    kdrtReleaseDevice(device);
    free(job.pixels);
    free(vertices);
    free(indices);
    return 0;
}
