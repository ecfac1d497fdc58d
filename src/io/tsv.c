/* tsv.c: the tables on stdout (header line, tab-separated, %.12g).
 * Every row is checked before any of it is printed: a non-finite value is
 * refused with a message naming its column and the row's point. */
#include "whirl/tsv.h"

#include <math.h>

#include "whirl/error.h"

static _Thread_local char refusal[WHIRL_ERROR_MAX];

const char *whirl_tsv_refused(void) { return refusal[0] ? refusal : NULL; }

/* The message of a refused value; the first one is remembered. */
static int refuse(const char *point_name, double point, const char *column, double v)
{
  int st;
  if (point_name != NULL) {
    st = whirl_error_set(WHIRL_ENUMERIC,
                         "%s = %.12g: %s = %g is not finite (not printed)",
                         point_name, point, column, v);
  } else {
    st = whirl_error_set(WHIRL_ENUMERIC, "%s = %g is not finite (not printed)", column, v);
  }
  if (refusal[0] == '\0') {
    snprintf(refusal, sizeof refusal, "%s", whirl_error_message());
  }
  return st;
}

int whirl_tsv_number(FILE *f, const char *column, double v)
{
  if (!isfinite(v)) {
    return refuse(NULL, 0, column, v);
  }
  fprintf(f, "%.12g", v);
  return WHIRL_OK;
}

void whirl_tsv_observables_header(FILE *f, const char *extra)
{
  fputs("Sp\tFz\tTz\tTxy\tdelta\tdtheta", f);
  if (extra != NULL) {
    fprintf(f, "\t%s", extra);
  }
  fputc('\n', f);
}

int whirl_tsv_row(FILE *f, const char *const *columns, const double *v, int n)
{
  for (int i = 0; i < n; i++) {
    if (!isfinite(v[i])) {
      return refuse(columns[0], v[0], columns[i], v[i]);
    }
  }
  for (int i = 0; i < n; i++) {
    if (i > 0) {
      fputc('\t', f);
    }
    fprintf(f, "%.12g", v[i]);
  }
  fputc('\n', f);
  return WHIRL_OK;
}

int whirl_tsv_observables_row(FILE *f, const whirl_observables *o, const double *extra,
                              int nextra)
{
  static const char *const names[6] = {"Sp", "Fz", "Tz", "Txy", "delta", "dtheta"};
  const double v[6] = {o->sp, o->fz, o->tz, o->txy, o->delta, o->dtheta};
  for (int i = 0; i < 6; i++) {
    if (!isfinite(v[i])) {
      return refuse("Sp", o->sp, names[i], v[i]);
    }
  }
  for (int i = 0; i < nextra; i++) {
    if (!isfinite(extra[i])) {
      char col[32];
      snprintf(col, sizeof col, "extra column %d", 7 + i);
      return refuse("Sp", o->sp, col, extra[i]);
    }
  }
  for (int i = 0; i < 6; i++) {
    if (i > 0) {
      fputc('\t', f);
    }
    fprintf(f, "%.12g", v[i]);
  }
  for (int i = 0; i < nextra; i++) {
    fprintf(f, "\t%.12g", extra[i]);
  }
  fputc('\n', f);
  return WHIRL_OK;
}
