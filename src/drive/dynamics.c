/* dynamics.c: the rod's motion under a prescribed clamp rate, by IDA in the
 * clamp's frame (docs/model.md section 2.4). */
#include "whirl/dynamics.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/error.h"
#include "whirl/newton.h"

/* The schedule's factor f(t). */
static double factor(const whirl_dyn_config *c, double t)
{
  const int n = c->nsched;
  if (n == 0) {
    return 1;
  }
  if (t <= c->sched_t[0]) {
    return c->sched_f[0];
  }
  for (int k = 1; k < n; k++) {
    if (t <= c->sched_t[k]) {
      const double a = (t - c->sched_t[k - 1]) / (c->sched_t[k] - c->sched_t[k - 1]);
      return c->sched_f[k - 1] + a * (c->sched_f[k] - c->sched_f[k - 1]);
    }
  }
  return c->sched_f[n - 1];
}

double whirl_dyn_rate(const whirl_dyn_config *c, double t)
{
  return c->pin ? c->sp : c->sp * factor(c, t);
}

double whirl_dyn_couple(const whirl_dyn_config *c, double t)
{
  return c->pin ? c->txy * factor(c, t) : 0;
}

/* The pin's couple at t into the rod (nothing without a pin). */
static void set_couple(whirl_rod *rod, const whirl_dyn_config *c, double t)
{
  if (c->pin) {
    const double m[3] = {whirl_dyn_couple(c, t), 0, 0};
    whirl_rod_set_pin(rod, m);
  }
}

/* The integral of the piecewise-linear rate, exactly (trapezoids). */
double whirl_dyn_angle(const whirl_dyn_config *c, double t)
{
  const int n = c->nsched;
  if (n == 0 || c->pin) {
    return c->sp * t;
  }
  double phi = 0, a = 0;
  const double first = fmin(t, c->sched_t[0]);
  phi += c->sp * c->sched_f[0] * first;
  a = first;
  for (int k = 1; k < n && a < t; k++) {
    const double b = fmin(t, c->sched_t[k]);
    phi += 0.5 * (whirl_dyn_rate(c, a) + whirl_dyn_rate(c, b)) * (b - a);
    a = b;
  }
  if (a < t) {
    phi += c->sp * c->sched_f[n - 1] * (t - a);
  }
  return phi;
}

typedef struct {
  whirl_rod *rod;
  double omega;
  const double *y;
} rate0_ctx;

static int rate0_res(void *ctx, const double *z, double *r)
{
  rate0_ctx *rc = ctx;
  return whirl_rod_rate_residual(rc->rod, rc->omega, rc->y, z, r);
}

/* The rate residual is affine in z = (xdot, lambda): R(z) = R(0) + A z.  A is
 * taken column by column with unit steps (exact but for rounding, where
 * difference quotients with steps sqrt(eps) carry R's rounding floor, ~eps
 * N^4 |x|, divided by 1e-8: at N = 2000 a relative error ~1e-8 in A against
 * cond(A) ~ N^2, and no convergence).  Then A z = -R(0), solved on the
 * equilibrated LU, and refined while the correction still shrinks: the
 * refinement stops where R(z) is at its rounding floor, whatever that is,
 * instead of at a fixed residual (1e-10 used to fail at every N >= 2000 at
 * Omega = 0, where R(0) is the straight rod's rounding, 2.5e-9 at N = 2000).
 * Fails only if the refinement does not contract (A too ill-conditioned). */
int whirl_dyn_consistent(whirl_rod *rod, double omega, double *y, double *yp)
{
  const int n = whirl_rod_size(rod), bw = whirl_rod_bandwidth(rod);
  whirl_band *a = whirl_band_alloc(n, bw, bw);
  double *z = calloc((size_t)n, sizeof *z), *r = malloc((size_t)n * sizeof *r);
  double *dz = malloc((size_t)n * sizeof *dz), *work = malloc(2 * (size_t)n * sizeof *work);
  int st = WHIRL_OK;
  if (a == NULL || z == NULL || r == NULL || dz == NULL || work == NULL) {
    st = whirl_error_set(WHIRL_ENOMEM, "dynamics: no memory for the initial rates (N = %d)",
                         n / whirl_rod_block(rod));
    goto done;
  }
  rate0_ctx rc = {rod, omega, y};
  if (rate0_res(&rc, z, r) != 0 || whirl_band_linear_jacobian(a, rate0_res, &rc, z, r, work, 1.0) != WHIRL_OK ||
      whirl_band_factor(a) != WHIRL_OK) {
    st = whirl_error_set(WHIRL_ENUMERIC, "dynamics: the initial rates' system is %s at t = 0",
                         "not finite or singular");
    goto done;
  }
  double prev = HUGE_VAL, zn = 0;
  for (int k = 0; k < 8; k++) { /* k = 0: the solve; then refinement */
    for (int i = 0; i < n; i++) {
      dz[i] = -r[i];
    }
    whirl_band_solve(a, dz);
    double dn = 0;
    zn = 0;
    for (int i = 0; i < n; i++) {
      z[i] += dz[i];
      dn = fmax(dn, fabs(dz[i]));
      zn = fmax(zn, fabs(z[i]));
    }
    if (dn <= 4 * DBL_EPSILON * zn || (k > 0 && dn > 0.5 * prev)) {
      prev = dn;
      break; /* converged, or stagnating at R's rounding floor */
    }
    prev = dn;
    if (rate0_res(&rc, z, r) != 0) {
      st = whirl_error_set(WHIRL_ENUMERIC, "dynamics: the initial rates are not finite");
      goto done;
    }
  }
  if (!(prev <= 1e-6 * (1 + zn))) { /* the refinement did not contract */
    st = whirl_error_set(WHIRL_ENUMERIC,
                         "dynamics: the initial rates could not be solved at N = %d segments "
                         "(last correction %.3g of %.3g): the system is too ill-conditioned",
                         n / whirl_rod_block(rod), prev, zn);
    goto done;
  }
  const int nb = whirl_rod_block(rod);
  for (int b = 0; b < n / nb; b++) {
    memcpy(yp + nb * b, z + nb * b, 3 * sizeof *yp);
    yp[nb * b + 3] = 0;
    y[nb * b + 3] = z[nb * b + 3];
    if (nb == 5) {
      yp[nb * b + 4] = z[nb * b + 4];
    }
  }
done:
  whirl_band_free(a);
  free(z);
  free(r);
  free(dz);
  free(work);
  return st;
}

typedef struct {
  whirl_rod *rod;
  const whirl_dyn_config *c;
} dae_ctx;

static int dae_res(void *ctx, double t, const double *y, const double *yp, double *r)
{
  dae_ctx *d = ctx;
  set_couple(d->rod, d->c, t);
  return whirl_rod_residual(d->rod, whirl_dyn_rate(d->c, t), y, yp, r);
}

/* Unknown i as a place on the rod, for failure messages. */
void whirl_dyn_describe(const whirl_rod *rod, int i, char *buf, int cap)
{
  const int nb = whirl_rod_block(rod), b = i / nb, k = i % nb, n = whirl_rod_size(rod) / nb;
  static const char *const what[5] = {"x", "y", "z", "tension", "twist angle"};
  snprintf(buf, (size_t)cap, "node %d of %d (s = %.4g L), %s", b + 1, n, (double)(b + 1) / n,
           k == 3 ? "tension of the segment before it" : what[k]);
}

static void describe(void *ctx, int i, char *buf, int cap)
{
  const dae_ctx *d = ctx;
  whirl_dyn_describe(d->rod, i, buf, cap);
}

static int dae_jac(void *ctx, double t, double cj, const double *y, const double *yp,
                   whirl_band *jac)
{
  dae_ctx *d = ctx;
  set_couple(d->rod, d->c, t);
  return whirl_rod_jacobian(d->rod, whirl_dyn_rate(d->c, t), cj, y, yp, jac);
}

double whirl_dyn_unsteadiness(const whirl_rod *rod, double omega, const double *y,
                              const double *yp)
{
  const int k = whirl_rod_block(rod), nb = whirl_rod_size(rod) / k;
  double vmax = 0, xdmax = 0;
  for (int b = 0; b < nb; b++) {
    const double *x = y + k * b, *xd = yp + k * b;
    vmax = fmax(vmax, fabs(omega) * hypot(x[0], x[1]));
    xdmax = fmax(xdmax, fmax(fabs(xd[0]), fmax(fabs(xd[1]), fabs(xd[2]))));
  }
  return vmax > 0 ? xdmax / vmax : xdmax;
}

/* The next kink of the schedule after t (or t_end). */
double whirl_dyn_next_stop(const whirl_dyn_config *c, double t)
{
  for (int k = 0; k < c->nsched; k++) {
    if (c->sched_t[k] > t * (1 + 1e-14) && c->sched_t[k] < c->t_end) {
      return c->sched_t[k];
    }
  }
  return c->t_end;
}

static int emit(whirl_dyn_output out, void *ctx, whirl_rod *rod, const whirl_dyn_config *c,
                double t, const double *y, const double *yp, whirl_dyn_stats *s)
{
  set_couple(rod, c, t);
  whirl_dyn_frame f = {t, whirl_dyn_angle(c, t), whirl_dyn_rate(c, t), y, yp,
                       whirl_rod_drift(rod, y)};
  s->max_drift = fmax(s->max_drift, f.drift);
  return out ? out(ctx, &f) : 0;
}

int whirl_dyn_run(whirl_rod *rod, const whirl_dyn_config *c, double *y, whirl_dyn_output out,
                  void *ctx, whirl_dyn_stats *stats)
{
  const int n = whirl_rod_size(rod), bw = whirl_rod_bandwidth(rod);
  double *yp = calloc((size_t)n, sizeof *yp), *id = malloc((size_t)n * sizeof *id);
  whirl_dyn_stats s = {0};
  int st = WHIRL_OK;
  if (yp == NULL || id == NULL) {
    free(yp);
    free(id);
    WHIRL_FAIL(WHIRL_ENOMEM, "dynamics: no memory for %d unknowns", n);
  }
  whirl_rod_ids(rod, id);
  set_couple(rod, c, c->t_start);
  if ((st = whirl_dyn_consistent(rod, whirl_dyn_rate(c, c->t_start), y, yp)) != WHIRL_OK) {
    free(yp);
    free(id);
    return st;
  }
  dae_ctx dc = {rod, c};
  whirl_dae_problem p = {n,       bw,      bw,  dae_res, dae_jac, &dc,
                         id,      c->rtol, c->atol, 1e3, 500000, describe, NULL};
  whirl_dae *dae = whirl_dae_alloc(&p, c->t_start, y, yp);
  if (dae == NULL) {
    free(yp);
    free(id);
    return whirl_error_cause(WHIRL_ENUMERIC, "dynamics: cannot set up IDA");
  }
  double t = c->t_start;
  const double last_kink = c->nsched > 0 ? c->sched_t[c->nsched - 1] : 0;
  /* a resumed run does not store its first frame again */
  int stop = c->resumed ? 0 : emit(out, ctx, rod, c, c->t_start, y, yp, &s);
  const int k0 = 1 + (int)floor(c->t_start / c->interval * (1 + 1e-12));
  for (int k = k0; !stop && st == WHIRL_OK && t < c->t_end; k++) {
    const double tout = fmin(c->t_end, k * c->interval);
    while (st == WHIRL_OK && t < tout * (1 - 1e-14)) {
      /* stop exactly at tout: an interpolated state misses the constraints */
      st = whirl_dae_advance(dae, tout, fmin(tout, whirl_dyn_next_stop(c, t)), &t, y, yp);
    }
    if (st != WHIRL_OK) {
      break;
    }
    stop = emit(out, ctx, rod, c, t, y, yp, &s);
    if (c->steady_tol > 0 && t >= last_kink &&
        whirl_dyn_unsteadiness(rod, whirl_dyn_rate(c, t), y, yp) <= c->steady_tol) {
      s.steady = 1;
      break;
    }
  }
  whirl_dae_get_stats(dae, &s.dae);
  s.t_final = t;
  if (stats) {
    *stats = s;
  }
  whirl_dae_free(dae);
  free(yp);
  free(id);
  return st;
}
