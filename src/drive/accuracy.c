/* accuracy.c: Richardson estimates from three resolutions and the sweep
 * that doubles N until they meet a requested accuracy (whirl/accuracy.h). */
#include "whirl/accuracy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/error.h"
#include "whirl/steady.h"

static const double floors[WHIRL_ACCURACY_NOBS] = {1e-12, 1e-12, 1e-12, 1e-12,
                                                   WHIRL_ACCURACY_DTHETA_FLOOR};
static const char *const names[WHIRL_ACCURACY_NOBS] = {"Fz", "Tz", "Txy", "delta", "dtheta"};

static void unpack(const whirl_observables *o, double v[WHIRL_ACCURACY_NOBS])
{
  v[0] = o->fz;
  v[1] = o->tz;
  v[2] = o->txy;
  v[3] = o->delta;
  v[4] = o->dtheta;
}

/* One observable: the best value and its absolute error estimate. */
static double estimate(double f1, double f2, double f3, double *best)
{
  const double d1 = f2 - f1, d2 = f3 - f2;
  if (d1 != 0 && d2 != 0 && d1 / d2 > 0) {
    const double p = log2(d1 / d2);
    if (p >= 1.5 && p <= 2.5) {
      const double r1 = f2 + d1 / 3, r2 = f3 + d2 / 3;
      *best = r2;
      return fabs(r1 - r2) / 3;
    }
  }
  *best = f3;
  return fabs(d2);
}

void whirl_accuracy_estimate(const whirl_observables *o1, const whirl_observables *o2,
                             const whirl_observables *o3, whirl_observables *best,
                             double err[WHIRL_ACCURACY_NOBS])
{
  double a[WHIRL_ACCURACY_NOBS], b[WHIRL_ACCURACY_NOBS], c[WHIRL_ACCURACY_NOBS],
      v[WHIRL_ACCURACY_NOBS];
  unpack(o1, a);
  unpack(o2, b);
  unpack(o3, c);
  for (int j = 0; j < WHIRL_ACCURACY_NOBS; j++) {
    const double e = estimate(a[j], b[j], c[j], &v[j]);
    err[j] = e / fmax(fabs(v[j]), floors[j]);
  }
  *best = (whirl_observables){o3->sp, v[0], v[1], v[2], v[3], v[4]};
}

/* The sweep at N segments into obs[count] (and the states, if st). */
static int sweep(const whirl_rod_params *p0, int n, const double *sp, int count,
                 whirl_observables *obs, whirl_states *sts)
{
  whirl_rod_params p = *p0;
  p.segments = n;
  whirl_steady *sd = whirl_steady_alloc(&p);
  if (sd == NULL) {
    WHIRL_FAIL(WHIRL_ENOMEM, "accuracy: cannot allocate the rod (N = %d)", n);
  }
  int st = WHIRL_OK;
  for (int i = 0; i < count && st == WHIRL_OK; i++) {
    if ((st = whirl_steady_goto(sd, sp[i])) == WHIRL_OK) {
      whirl_steady_observables(sd, &obs[i]);
      if (sts != NULL) {
        st = whirl_states_add(sts, whirl_steady_rod(sd), whirl_steady_state(sd), &obs[i],
                              NULL);
      }
    }
  }
  whirl_steady_free(sd);
  return st;
}

int whirl_accuracy_sweep(const whirl_rod_params *p, const double *sp, int count, double rel,
                         int n_start, int n_max, whirl_observables *best, double *err,
                         int *segments, whirl_states **states,
                         const whirl_states_column *extra, int nextra)
{
  if (count < 1 || !(rel > 0) || n_start < 2 || n_max < 4 * n_start) {
    WHIRL_FAIL(WHIRL_EINVAL, "accuracy: need count >= 1, rel > 0, 2 <= N start <= N max/4");
  }
  whirl_observables *lv[3];
  for (int j = 0; j < 3; j++) {
    lv[j] = malloc((size_t)count * sizeof *lv[j]);
  }
  double *zero = calloc((size_t)(nextra > 0 ? nextra : 1), sizeof *zero);
  if (lv[0] == NULL || lv[1] == NULL || lv[2] == NULL || zero == NULL) {
    free(lv[0]);
    free(lv[1]);
    free(lv[2]);
    free(zero);
    WHIRL_FAIL(WHIRL_ENOMEM, "accuracy: no memory for %d points", count);
  }
  if (states != NULL) {
    *states = NULL;
  }
  int have = 0, st = WHIRL_ENUMERIC, done = 0;
  double worst = 0;
  int wi = 0, wj = 0;
  for (int n = n_start; n <= n_max && !done; n *= 2) {
    whirl_states *sts = NULL;
    if (states != NULL) {
      whirl_rod_params q = *p;
      q.segments = n;
      if ((sts = whirl_states_alloc(&q, extra, nextra)) == NULL) {
        st = whirl_error_set(WHIRL_ENOMEM, "accuracy: no memory for the states (N = %d)", n);
        break;
      }
    }
    /* the oldest level's buffer takes the new one */
    whirl_observables *t = lv[0];
    lv[0] = lv[1];
    lv[1] = lv[2];
    lv[2] = t;
    const int s1 = sweep(p, n, sp, count, lv[2], sts);
    if (s1 == WHIRL_ENOMEM) {
      whirl_states_free(sts);
      st = s1;
      break;
    }
    if (s1 != WHIRL_OK) {
      whirl_error_clear(); /* a coarse grid may fail where a finer one converges */
      whirl_states_free(sts);
      have = 0;
      continue;
    }
    have = have < 3 ? have + 1 : 3;
    if (have < 3) {
      whirl_states_free(sts);
      continue;
    }
    worst = 0;
    for (int i = 0; i < count; i++) {
      whirl_accuracy_estimate(&lv[0][i], &lv[1][i], &lv[2][i], &best[i],
                              err + (size_t)i * WHIRL_ACCURACY_NOBS);
      for (int j = 0; j < WHIRL_ACCURACY_NOBS; j++) {
        const double e = err[(size_t)i * WHIRL_ACCURACY_NOBS + (size_t)j];
        if (!(e <= worst)) {
          worst = e;
          wi = i;
          wj = j;
        }
      }
    }
    if (worst <= rel) {
      done = 1;
      st = WHIRL_OK;
      *segments = n;
      if (states != NULL) {
        for (int i = 0; i < count && st == WHIRL_OK; i++) {
          st = whirl_states_set_row(sts, i, &best[i], zero);
        }
        *states = sts;
        sts = NULL;
      }
    }
    whirl_states_free(sts);
  }
  if (!done && st != WHIRL_ENOMEM) {
    if (have < 3) {
      st = whirl_error_set(WHIRL_ENUMERIC,
                           "accuracy: fewer than three resolutions up to N = %d converged",
                           n_max);
    } else {
      st = whirl_error_set(WHIRL_ENUMERIC,
                           "accuracy: %g not met with N up to %d: the estimated relative error of "
                           "%s at Sp = %g is %.3g",
                           rel, n_max, names[wj], sp[wi], worst);
    }
  }
  free(lv[0]);
  free(lv[1]);
  free(lv[2]);
  free(zero);
  return st;
}
