/* Software/processor-in-the-loop replay of an `ofc simulate --trace` file through an exported
 * controller (docs/reference/export.md). Compiled at test time with the generated code:
 *   cc -std=c99 -I DIR replay.c DIR/ofc_controller.c -lm
 * Usage: replay TRACE.csv REL ABS [REPEAT]
 * Feeds each row's t and y to ofc_step (ofc_init on the first y), compares the command with the
 * row's u: every |u_c - u| <= REL |u| + ABS, else exit 1. Prints the rows, the largest absolute
 * and relative differences and the host time per step (REPEAT passes over the trace, default 1;
 * the differences are those of the first pass). Exit 2 for a trace that does not fit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ofc_controller.h"

#define MAX_ROWS 30000
#define LINE 16384

static double t_rows[MAX_ROWS];
static double y_rows[MAX_ROWS][OFC_NY];
static double u_rows[MAX_ROWS][OFC_NU];

int main(int argc, char **argv) {
  char line[LINE];
  FILE *f;
  long rows = 0, k, pass, repeat = 1, bad = 0;
  int columns = 1, j;
  double rel, abs_tol, max_abs = 0.0, max_rel = 0.0, seconds;
  clock_t start;
  ofc_state s;
  ofc_real y[OFC_NY], u[OFC_NU];
  if (argc < 4) {
    fprintf(stderr, "usage: replay TRACE.csv REL ABS [REPEAT]\n");
    return 2;
  }
  rel = strtod(argv[2], NULL);
  abs_tol = strtod(argv[3], NULL);
  if (argc > 4) repeat = strtol(argv[4], NULL, 10);
  f = fopen(argv[1], "r");
  if (!f || !fgets(line, LINE, f)) {
    fprintf(stderr, "replay: %s: cannot read\n", argv[1]);
    return 2;
  }
  for (j = 0; line[j]; ++j)
    if (line[j] == ',') ++columns;
  if (columns != 1 + OFC_NY + OFC_NU) {
    fprintf(stderr, "replay: %s: %d columns, expected t, %d y and %d u\n", argv[1], columns, OFC_NY, OFC_NU);
    return 2;
  }
  while (rows < MAX_ROWS && fgets(line, LINE, f)) {
    char *p = line, *end;
    t_rows[rows] = strtod(p, &end);
    for (j = 0; j < OFC_NY; ++j) y_rows[rows][j] = strtod(end + 1, &end);
    for (j = 0; j < OFC_NU; ++j) u_rows[rows][j] = strtod(end + 1, &end);
    ++rows;
  }
  fclose(f);
  if (rows == 0) {
    fprintf(stderr, "replay: %s: no rows\n", argv[1]);
    return 2;
  }
  start = clock();
  for (pass = 0; pass < repeat; ++pass) {
    for (j = 0; j < OFC_NY; ++j) y[j] = (ofc_real)y_rows[0][j];
    ofc_init(&s, y);
    for (k = 0; k < rows; ++k) {
      int rc;
      for (j = 0; j < OFC_NY; ++j) y[j] = (ofc_real)y_rows[k][j];
      rc = ofc_step(&s, t_rows[k], y, u);
      if (pass > 0) continue;
      if (rc != 0) {
        fprintf(stderr, "replay: row %ld: ofc_step returned %d\n", k + 1, rc);
        ++bad;
      }
      for (j = 0; j < OFC_NU; ++j) {
        const double d = fabs((double)u[j] - u_rows[k][j]), a = fabs(u_rows[k][j]);
        if (d > max_abs) max_abs = d;
        if (a > 0.0 && d / a > max_rel) max_rel = d / a;
        if (!(d <= rel * a + abs_tol)) {
          if (bad < 5)
            fprintf(stderr, "replay: row %ld (t=%.9g) u_%d = %.17g, trace %.17g\n", k + 1, t_rows[k], j + 1, (double)u[j],
                    u_rows[k][j]);
          ++bad;
        }
      }
    }
  }
  seconds = (double)(clock() - start) / (double)CLOCKS_PER_SEC;
  printf("rows %ld max_abs %.3e max_rel %.3e ns_per_step %.1f sizeof_real %u\n", rows, max_abs, max_rel,
         1e9 * seconds / (double)(rows * repeat), (unsigned)sizeof(ofc_real));
  return bad ? 1 : 0;
}
