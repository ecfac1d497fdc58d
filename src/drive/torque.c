/* torque.c: the torque-driven rod (actuation B), by IDA with the bordered
 * linear solver, and by backward Euler with a bordered Newton solve per
 * step (whirl/torque.h). */
#include "whirl/torque.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/bordered.h"
#include "whirl/dae.h"
#include "whirl/error.h"

typedef struct {
  whirl_rod *rod;
  whirl_bordered *bd;
  int n;
  double *y0, *yp, *r, *r1, *gyp, *dz;
} torq;

static void torq_free(torq *w)
{
  whirl_bordered_free(w->bd);
  free(w->y0);
  free(w->yp);
  free(w->r);
  free(w->r1);
  free(w->gyp);
  free(w->dz);
}

/* The work space of the Euler steps; WHIRL_ENOMEM (w freeable) if short. */
static int torq_alloc(torq *w, whirl_rod *rod)
{
  const int n = whirl_rod_size(rod), bw = whirl_rod_bandwidth(rod);
  *w = (torq){rod, whirl_bordered_alloc(n, bw, bw), n, NULL, NULL, NULL, NULL, NULL, NULL};
  w->y0 = malloc((size_t)n * sizeof *w->y0);
  w->yp = malloc((size_t)n * sizeof *w->yp);
  w->r = malloc((size_t)n * sizeof *w->r);
  w->r1 = malloc((size_t)n * sizeof *w->r1);
  w->gyp = malloc((size_t)n * sizeof *w->gyp);
  w->dz = malloc(((size_t)n + 1) * sizeof *w->dz);
  if (!w->bd || !w->y0 || !w->yp || !w->r || !w->r1 || !w->gyp || !w->dz) {
    return whirl_error_set(WHIRL_ENOMEM, "torque run: no memory");
  }
  return WHIRL_OK;
}

/* Residual of the step at (y, omega): rows R(y, (y - y0)/h; omega) and
 * Tz(y, (y - y0)/h, omega) - T; fills the bordered Jacobian too. */
static int step_system(torq *w, const double *y, double omega, double h, double tapp, double *g)
{
  const int n = w->n;
  for (int i = 0; i < n; i++) {
    w->yp[i] = (y[i] - w->y0[i]) / h;
  }
  if (whirl_rod_residual(w->rod, omega, y, w->yp, w->r) != 0 ||
      whirl_rod_residual(w->rod, omega + 1, y, w->yp, w->r1) != 0 ||
      whirl_rod_jacobian(w->rod, omega, 1 / h, y, w->yp, w->bd->a) != 0) {
    return WHIRL_ENUMERIC;
  }
  double dom;
  const double tz = whirl_rod_axial_torque(w->rod, omega, y, w->yp, w->bd->d, w->gyp, &dom);
  for (int i = 0; i < n; i++) {
    w->bd->c[i] = w->r1[i] - w->r[i]; /* R is affine in omega */
    w->bd->d[i] += w->gyp[i] / h;
  }
  w->bd->e = dom;
  *g = tz - tapp;
  return WHIRL_OK;
}

static double norm_inf(const double *v, int n)
{
  double m = 0;
  for (int i = 0; i < n; i++) {
    m = fmax(m, fabs(v[i]));
  }
  return m;
}

/* Newton for one step from w->y0; 0 on success. */
static int one_step(torq *w, double *y, double *omega, double h, double tapp)
{
  const int n = w->n;
  for (int it = 0; it < 20; it++) {
    double g;
    if (step_system(w, y, *omega, h, tapp, &g) != WHIRL_OK ||
        whirl_bordered_factor(w->bd) != WHIRL_OK) {
      return -1;
    }
    for (int i = 0; i < n; i++) {
      w->dz[i] = -w->r[i];
    }
    w->dz[n] = -g;
    whirl_bordered_solve(w->bd, w->dz);
    for (int i = 0; i < n; i++) {
      y[i] += w->dz[i];
    }
    *omega += w->dz[n];
    const double step = norm_inf(w->dz, n + 1);
    if (!isfinite(step)) {
      return -1;
    }
    if (step <= 1e-10 * (1 + norm_inf(y, n) + fabs(*omega))) {
      return 0;
    }
  }
  return -1;
}

typedef struct {
  double t0, rate;
  const whirl_dyn_config *c;
} torque_law;

static double torque_at(const torque_law *law, double t)
{
  return law->c ? whirl_dyn_rate(law->c, t) : law->t0 + law->rate * t;
}

static int run(whirl_rod *rod, const torque_law *law, double h, double t_end, double *y,
               double *omega, int every, whirl_torque_output out, void *ctx);

int whirl_torque_run(whirl_rod *rod, double torque0, double torque_rate, double h, double t_end,
                     double *y, double *omega, int every, whirl_torque_output out, void *ctx)
{
  torque_law law = {torque0, torque_rate, NULL};
  return run(rod, &law, h, t_end, y, omega, every, out, ctx);
}

int whirl_torque_run_schedule(whirl_rod *rod, const whirl_dyn_config *c, double h, double *y,
                              double *omega, whirl_torque_output out, void *ctx)
{
  torque_law law = {0, 0, c};
  const int every = c->interval > h ? (int)lround(c->interval / h) : 1;
  if (out != NULL) { /* the initial frame */
    whirl_torque_frame f = {0, *omega, y, torque_at(&law, 0), 0, NULL};
    if (out(ctx, &f)) {
      return WHIRL_OK;
    }
  }
  return run(rod, &law, h, c->t_end, y, omega, every, out, ctx);
}

/* A step of h from (y, omega) at time t, split in halves (recursively, up
 * to 2^-12 h) where Newton fails: a jump between branches is fast. */
static int adaptive_step(torq *w, const torque_law *law, double t, double h, double *y,
                         double *omega, double *phi, int depth)
{
  const int n = w->n;
  double om0 = *omega;
  memcpy(w->y0, y, (size_t)n * sizeof *y);
  if (one_step(w, y, omega, h, torque_at(law, t + h)) == 0) {
    *phi += h * *omega;
    return 0;
  }
  if (depth >= 12) {
    return -1;
  }
  memcpy(y, w->y0, (size_t)n * sizeof *y); /* y0 was not touched by one_step */
  *omega = om0;
  if (adaptive_step(w, law, t, h / 2, y, omega, phi, depth + 1) != 0) {
    return -1;
  }
  return adaptive_step(w, law, t + h / 2, h / 2, y, omega, phi, depth + 1);
}

static int run(whirl_rod *rod, const torque_law *law, double h, double t_end, double *y,
               double *omega, int every, whirl_torque_output out, void *ctx)
{
  torq w;
  int st = torq_alloc(&w, rod);
  const long steps = (long)ceil(t_end / h - 1e-9);
  double phi = 0;
  for (long k = 1; k <= steps && st == WHIRL_OK; k++) {
    const double t = (double)k * h;
    if (adaptive_step(&w, law, t - h, h, y, omega, &phi, 0) != 0) {
      st = whirl_error_set(WHIRL_ENUMERIC,
                           "torque run: Newton failed at t = %.6g tau even with steps of %.3g tau",
                           t, h / 4096);
      break;
    }
    if (out != NULL && (k % every == 0 || k == steps)) {
      whirl_torque_frame f = {t, *omega, y, torque_at(law, t), phi, w.yp};
      if (out(ctx, &f)) {
        break;
      }
    }
  }
  torq_free(&w);
  return st;
}

/* ---------------------------------------------------------------------- */
/* The same DAE by IDA with the bordered solver.                          */
/* ---------------------------------------------------------------------- */

/* The unknowns: the rod's y (n), the crank angle phi (differential,
 * phi' = Omega) and the rate Omega (algebraic, the border). */
typedef struct {
  whirl_rod *rod;
  const whirl_dyn_config *c;
  int n;
  double *r1, *gyp; /* n each: the residual at Omega + 1, dTz/dydot */
} tdae;

static int tdae_res(void *ctx, double t, const double *y, const double *yp, double *r)
{
  tdae *d = ctx;
  const int n = d->n;
  const double om = y[n + 1];
  if (whirl_rod_residual(d->rod, om, y, yp, r) != 0) {
    return 1; /* recoverable: IDA retries with a smaller step */
  }
  r[n] = yp[n] - om;
  r[n + 1] = whirl_rod_axial_torque(d->rod, om, y, yp, NULL, NULL, NULL) - whirl_dyn_rate(d->c, t);
  return isfinite(r[n + 1]) ? 0 : 1;
}

/* [R_y + cj R_ydot, 0, R_Omega; 0, cj, -1; g_y + cj g_ydot, 0, g_Omega]: the
 * band holds the rod and phi, the border is Omega's column and row. */
static int tdae_jac(void *ctx, double t, double cj, const double *y, const double *yp,
                    whirl_bordered *jac)
{
  tdae *d = ctx;
  const int n = d->n;
  const double om = y[n + 1];
  (void)t;
  if (whirl_rod_jacobian(d->rod, om, cj, y, yp, jac->a) != 0 ||
      whirl_rod_residual(d->rod, om + 1, y, yp, d->r1) != 0 ||
      whirl_rod_residual(d->rod, om, y, yp, jac->c) != 0) {
    return 1;
  }
  *whirl_band_at(jac->a, n, n) = cj;
  double dom;
  whirl_rod_axial_torque(d->rod, om, y, yp, jac->d, d->gyp, &dom);
  for (int i = 0; i < n; i++) {
    jac->c[i] = d->r1[i] - jac->c[i]; /* R is affine in Omega */
    jac->d[i] += cj * d->gyp[i];
  }
  jac->c[n] = -1;
  jac->d[n] = 0;
  jac->e = dom;
  return 0;
}

int whirl_torque_dae_residual(whirl_rod *rod, const whirl_dyn_config *c, double t,
                              const double *y, const double *yp, double *r)
{
  const int n = whirl_rod_size(rod);
  tdae d = {rod, c, n, NULL, NULL};
  return tdae_res(&d, t, y, yp, r);
}

int whirl_torque_dae_jacobian(whirl_rod *rod, const whirl_dyn_config *c, double t, double cj,
                              const double *y, const double *yp, whirl_bordered *jac)
{
  const int n = whirl_rod_size(rod);
  tdae d = {rod, c, n, malloc((size_t)n * sizeof *d.r1), malloc((size_t)n * sizeof *d.gyp)};
  const int st = d.r1 && d.gyp ? tdae_jac(&d, t, cj, y, yp, jac) : WHIRL_ENOMEM;
  free(d.r1);
  free(d.gyp);
  return st;
}

static void tdae_describe(void *ctx, int i, char *buf, int cap)
{
  const tdae *d = ctx;
  if (i == d->n) {
    snprintf(buf, (size_t)cap, "the crank's angle");
  } else if (i == d->n + 1) {
    snprintf(buf, (size_t)cap, "the crank's rate (torque balance)");
  } else {
    whirl_dyn_describe(d->rod, i, buf, cap);
  }
}

/* The start.  Under a massless crank the torque balance is, through the
 * force balance, a condition on the shape alone (the clamp's elastic
 * moment), with Omega its multiplier: index 2, like the tensions.  A given
 * shape rarely meets it; the crank then turns at once (a fast layer, ~ds^4
 * tau, with Omega ~1e6 at N = 100) until it does, and IDA, started there,
 * would need steps so small that its Newton matrix turns singular (the
 * Omega-part of cj R_ydot vanishes with the anchor's drag).  So two
 * backward-Euler steps of PRESTEP come first (L-stable: the layer is
 * crossed in the first) and give IDA a state that satisfies every equation,
 * and rates of the slow motion; IDA's first step is PRESTEP too.  Cost: a
 * first-order error O(PRESTEP^2) in the first 2 PRESTEP of the run. */
#define PRESTEP 1e-4

/* The presteps' length: PRESTEP, or less, so that both fit well before the
 * first output time and the end. */
static double prestep(const whirl_dyn_config *c)
{
  return fmin(PRESTEP, fmin(c->interval, c->t_end - c->t_start) / 100);
}

static int presteps(whirl_rod *rod, const whirl_dyn_config *c, double *yy, double *yp,
                    double *omega, double *phi, double *t)
{
  const double h = prestep(c);
  const int n = whirl_rod_size(rod);
  torq w;
  int st = torq_alloc(&w, rod);
  torque_law law = {0, 0, c};
  double om = *omega, ph = *phi;
  for (int k = 0; k < 2 && st == WHIRL_OK; k++) {
    if (adaptive_step(&w, &law, *t, h, yy, &om, &ph, 0) != 0) {
      st = whirl_error_set(WHIRL_ENUMERIC,
                           "torque run: no balanced start at t = %.6g tau (backward Euler failed "
                           "even with steps of %.3g tau)",
                           *t, h / 4096);
    }
    *t += h;
  }
  if (st == WHIRL_OK) {
    memcpy(yp, w.yp, (size_t)n * sizeof *yp);
    for (int i = 3; i < n; i += whirl_rod_block(rod)) {
      yp[i] = 0; /* the tensions are algebraic */
    }
    yy[n] = ph;
    yy[n + 1] = om;
    yp[n] = om;
    yp[n + 1] = 0;
    *omega = om;
    *phi = ph;
  }
  torq_free(&w);
  return st;
}

int whirl_torque_dae_run(whirl_rod *rod, const whirl_dyn_config *c, double *y, double *omega,
                         double *phi, whirl_torque_output out, void *ctx, whirl_dyn_stats *stats)
{
  const int n = whirl_rod_size(rod), bw = whirl_rod_bandwidth(rod), m = n + 2;
  double *yy = calloc((size_t)m, sizeof *yy), *yp = calloc((size_t)m, sizeof *yp);
  double *id = malloc((size_t)m * sizeof *id);
  tdae d = {rod, c, n, malloc((size_t)n * sizeof *d.r1), malloc((size_t)n * sizeof *d.gyp)};
  whirl_dyn_stats s = {0};
  whirl_dae *dae = NULL;
  int st = WHIRL_OK;
  if (!yy || !yp || !id || !d.r1 || !d.gyp) {
    st = whirl_error_set(WHIRL_ENOMEM, "torque run: no memory for %d unknowns", m);
    goto done;
  }
  memcpy(yy, y, (size_t)n * sizeof *y);
  double t = c->t_start;
  if (out != NULL && !c->resumed) { /* the given state; its rate is not yet balanced */
    whirl_torque_frame f = {t, *omega, yy, whirl_dyn_rate(c, t), *phi, NULL};
    if (out(ctx, &f)) {
      goto done;
    }
  }
  if (c->t_end - t <= 1e-12 * fabs(c->t_end)) { /* nothing to integrate (a finished run resumed) */
    s.t_final = t;
    goto done;
  }
  if ((st = presteps(rod, c, yy, yp, omega, phi, &t)) != WHIRL_OK) {
    goto done;
  }
  whirl_rod_ids(rod, id);
  id[n] = 1;     /* phi */
  id[n + 1] = 0; /* Omega */
  whirl_dae_problem p = {m,  bw,      bw,      tdae_res, NULL,   &d,           id,
                         c->rtol, c->atol, 1e3, 500000, tdae_describe, tdae_jac};
  if ((dae = whirl_dae_alloc(&p, t, yy, yp)) == NULL ||
      whirl_dae_set_init_step(dae, prestep(c)) != WHIRL_OK) {
    st = whirl_error_cause(WHIRL_ENUMERIC, "torque run: cannot set up IDA");
    goto done;
  }
  int stop = 0;
  const double last_kink = c->nsched > 0 ? c->sched_t[c->nsched - 1] : 0;
  const int k0 = 1 + (int)floor(c->t_start / c->interval * (1 + 1e-12));
  for (int k = k0; !stop && st == WHIRL_OK && t < c->t_end; k++) {
    const double tout = fmin(c->t_end, k * c->interval);
    while (st == WHIRL_OK && t < tout * (1 - 1e-14)) {
      st = whirl_dae_advance(dae, tout, fmin(tout, whirl_dyn_next_stop(c, t)), &t, yy, yp);
    }
    if (st == WHIRL_OK && out != NULL) {
      whirl_torque_frame f = {t, yy[n + 1], yy, whirl_dyn_rate(c, t), yy[n], yp};
      stop = out(ctx, &f);
    }
    if (st == WHIRL_OK && c->steady_tol > 0 && t >= last_kink &&
        whirl_dyn_unsteadiness(rod, yy[n + 1], yy, yp) <= c->steady_tol) {
      s.steady = 1;
      break;
    }
  }
  whirl_dae_get_stats(dae, &s.dae);
  s.dae.steps += 2; /* the presteps */
  s.t_final = t;
  memcpy(y, yy, (size_t)n * sizeof *y);
  *omega = yy[n + 1];
  *phi = yy[n];
done:
  if (stats) {
    *stats = s;
  }
  whirl_dae_free(dae);
  free(yy);
  free(yp);
  free(id);
  free(d.r1);
  free(d.gyp);
  return st;
}
