/*
 * parity_inputs.h: reading the mesh and rays files tests/parity.rs writes.
 *
 * A part of parity.c, which includes it once after its constants and types; not a header of
 * its own (its functions are static, and it reads parity.c's definitions).
 */

#ifndef PARITY_INPUTS_H
#define PARITY_INPUTS_H

/* ---- small helpers ---------------------------------------------------------------------- */

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void* checked_malloc(size_t bytes) {
  void* p = malloc(bytes ? bytes : 1);
  if (!p) {
    fprintf(stderr, "parity: out of memory (%zu bytes)\n", bytes);
    exit(EXIT_ERROR);
  }
  return p;
}

/* Reads exactly `bytes` or reports which file fell short. Returns 0 on success. */
static int read_exact(FILE* f, void* dst, size_t bytes, const char* path) {
  if (bytes && fread(dst, 1, bytes, f) != bytes) {
    fprintf(stderr, "parity: %s: file is truncated\n", path);
    return -1;
  }
  return 0;
}

static int read_magic(FILE* f, const char* magic, const char* path) {
  char found[MAGIC_LENGTH];
  if (read_exact(f, found, MAGIC_LENGTH, path)) return -1;
  if (memcmp(found, magic, MAGIC_LENGTH) != 0) {
    fprintf(stderr, "parity: %s: not a %s file\n", path, magic);
    return -1;
  }
  return 0;
}

/* ---- reading the inputs ----------------------------------------------------------------- */

static int read_mesh(const char* path, Mesh* mesh) {
  FILE* f = fopen(path, "rb");
  if (!f) { perror(path); return -1; }
  int status = read_magic(f, MESH_MAGIC, path);
  if (!status) status = read_exact(f, &mesh->vertex_count, sizeof(uint32_t), path);
  if (!status) status = read_exact(f, &mesh->triangle_count, sizeof(uint32_t), path);
  if (!status) {
    size_t position_floats = 3 * (size_t)mesh->vertex_count;
    mesh->positions = checked_malloc((position_floats + 1) * sizeof(float));
    mesh->positions[position_floats] = 0.0f;
    mesh->indices = checked_malloc(3 * (size_t)mesh->triangle_count * sizeof(uint32_t));
    status = read_exact(f, mesh->positions, position_floats * sizeof(float), path);
    if (!status)
      status = read_exact(f, mesh->indices, 3 * (size_t)mesh->triangle_count * sizeof(uint32_t), path);
  }
  fclose(f);
  return status;
}

static int read_rays(const char* path, RaySet* set) {
  FILE* f = fopen(path, "rb");
  if (!f) { perror(path); return -1; }
  int status = read_magic(f, RAYS_MAGIC, path);
  if (!status) status = read_exact(f, set->count, sizeof(set->count), path);
  for (int kind = 0; kind < KIND_COUNT && !status; ++kind) {
    set->rays[kind] = checked_malloc((size_t)set->count[kind] * sizeof(RayRecord));
    status = read_exact(f, set->rays[kind], (size_t)set->count[kind] * sizeof(RayRecord), path);
  }
  fclose(f);
  return status;
}

#endif /* PARITY_INPUTS_H */
