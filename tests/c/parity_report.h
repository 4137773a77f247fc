/*
 * parity_report.h: the table and the machine-readable lines parity.c prints.
 *
 * A part of parity.c, which includes it once after its constants and types; not a header of
 * its own (its functions are static, and it reads parity.c's definitions).
 */

#ifndef PARITY_REPORT_H
#define PARITY_REPORT_H

/* ---- reporting ---------------------------------------------------------------------------- */

static void print_header(void) {
  printf("%-12s %-8s %9s %9s %8s %9s %11s %7s %10s %9s %8s %9s\n", "scene", "kind", "rays",
         "agree", "disagree", "kdrt-only", "embree-only", "t-diff", "false-kdrt", "unchecked",
         "agree-%", "chk-rej-e");
}

static void print_row(const char* scene, const char* kind, const Tally* t) {
  printf("%-12s %-8s %9llu %9llu %8llu %9llu %11llu %7llu %10llu %9llu %8.4f %9llu\n", scene,
         kind, (unsigned long long)t->rays, (unsigned long long)t->agree,
         (unsigned long long)t->disagree, (unsigned long long)t->kdrt_only,
         (unsigned long long)t->embree_only, (unsigned long long)t->t_diff,
         (unsigned long long)t->false_kdrt, (unsigned long long)t->unchecked,
         agreement_percent(t), (unsigned long long)t->checker_rejects_embree);
}

static void print_machine_line(const char* scene, const char* kind, const Tally* t) {
  printf("PARITY %s %s %llu %llu %llu %llu %llu %llu %llu %llu %llu\n", scene, kind,
         (unsigned long long)t->rays, (unsigned long long)t->agree,
         (unsigned long long)t->disagree, (unsigned long long)t->kdrt_only,
         (unsigned long long)t->embree_only, (unsigned long long)t->t_diff,
         (unsigned long long)t->false_kdrt, (unsigned long long)t->unchecked,
         (unsigned long long)t->checker_rejects_embree);
}

static void print_timing(const char* scene, const char* engine, const Timing* t) {
  printf("TIMING %s %s %.3f %.3f %.3f %.3f %.3f\n", scene, engine, t->build,
         t->trace[KIND_PRIMARY], t->trace[KIND_SHADOW], t->trace[KIND_DIFFUSE],
         t->trace[KIND_RANDOM]);
}

#endif /* PARITY_REPORT_H */
