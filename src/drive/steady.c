/* steady.c: steady rotating states by Newton's method in the clamp's frame,
 * walked along Sp with step subdivision. */
#include "whirl/steady.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/error.h"

struct whirl_steady {
  whirl_rod *rod;
  whirl_newton *nw;
  int n;
  double sp;      /* Sp of the current state, 0 before the first solve */
  double *y, *yp, *trial;
  double *tan;    /* dy/d ln Sp at the current state (tangent predictor) */
  int tan_ok;     /* tan belongs to the current state */
  whirl_newton_stats total, last;
};

/* Residual tolerance (forces per length in units of kappa/L^3, and strains)
 * and step tolerance (positions in units of L): both keep the solution's
 * error far below the discretisation error and the 1e-6 of the tests. */
#define STEADY_FTOL 1e-10
#define STEADY_YTOL 1e-11
#define STEADY_MAXIT 30

typedef struct {
  whirl_steady *st;
  double omega;
} steady_ctx;

static int steady_residual(void *ctx, const double *y, double *r)
{
  steady_ctx *c = ctx;
  return whirl_rod_residual(c->st->rod, c->omega, y, c->st->yp, r);
}

static int steady_jacobian(void *ctx, const double *y, whirl_band *jac)
{
  steady_ctx *c = ctx;
  return whirl_rod_jacobian(c->st->rod, c->omega, 0, y, c->st->yp, jac);
}

whirl_steady *whirl_steady_alloc(const whirl_rod_params *p)
{
  whirl_steady *st = calloc(1, sizeof *st);
  if (st == NULL) {
    return NULL;
  }
  st->rod = whirl_rod_alloc(p);
  if (st->rod != NULL) {
    st->n = whirl_rod_size(st->rod);
    const int bw = whirl_rod_bandwidth(st->rod);
    st->nw = whirl_newton_alloc(st->n, bw, bw);
    st->y = malloc((size_t)st->n * sizeof *st->y);
    st->yp = calloc((size_t)st->n, sizeof *st->yp);
    st->trial = malloc((size_t)st->n * sizeof *st->trial);
    st->tan = malloc((size_t)st->n * sizeof *st->tan);
  }
  if (!st->rod || !st->nw || !st->y || !st->yp || !st->trial || !st->tan) {
    whirl_steady_free(st);
    return NULL;
  }
  whirl_rod_straight(st->rod, st->y);
  return st;
}

void whirl_steady_free(whirl_steady *st)
{
  if (st != NULL) {
    whirl_rod_free(st->rod);
    whirl_newton_free(st->nw);
    free(st->y);
    free(st->yp);
    free(st->trial);
    free(st->tan);
    free(st);
  }
}

whirl_rod *whirl_steady_rod(whirl_steady *st) { return st->rod; }
double *whirl_steady_state(whirl_steady *st) { return st->y; }
whirl_newton_stats whirl_steady_stats(const whirl_steady *st) { return st->total; }
whirl_newton_stats whirl_steady_last(const whirl_steady *st) { return st->last; }

/* The tangent dy/d ln Omega = -J^{-1} Omega dF/dOmega at the state just
 * solved at omega, with the Newton Jacobian's factors (of the last iterate:
 * a predictor needs no more).  F is affine in Omega, so Omega dF/dOmega =
 * F(y, omega) - F(y, 0); trial is the work vector. */
static void tangent(whirl_steady *st, double omega)
{
  double *r0 = st->trial;
  st->tan_ok = 0;
  if (whirl_rod_rate_column(st->rod, omega, -omega, st->y, st->yp, r0, st->tan) != 0) {
    return;
  }
  st->tan_ok = whirl_band_solve(whirl_newton_jacobian(st->nw), st->tan) == WHIRL_OK;
}

/* One Newton solve at sp from the current state, predicted along the
 * tangent when there is one (pred = 1); the state moves on success. */
static int solve_at(whirl_steady *st, double sp, int pred)
{
  steady_ctx c = {st, sp};
  whirl_newton_stats s = {0};
  const double h = st->sp > 0 ? log(sp / st->sp) : 0;
  for (int i = 0; i < st->n; i++) {
    st->trial[i] = st->y[i] + (pred && st->tan_ok ? h * st->tan[i] : 0);
  }
  int rc = whirl_newton_solve(st->nw, steady_residual, steady_jacobian, &c, st->trial, STEADY_FTOL, STEADY_YTOL,
                              STEADY_MAXIT, &s);
  st->total.iterations += s.iterations;
  st->total.residual_evals += s.residual_evals;
  st->total.jacobian_evals += s.jacobian_evals;
  st->total.residual = s.residual;
  st->total.omega = s.omega;
  st->last = s;
  if (rc == WHIRL_OK) {
    memcpy(st->y, st->trial, (size_t)st->n * sizeof *st->y);
    st->sp = sp;
    if (pred && s.jacobian_evals > 0) {
      tangent(st, sp);
    } else {
      st->tan_ok = 0;
    }
  }
  return rc;
}

/* Newton converges at the residual's rounding floor (whirl/newton.h), so
 * the number of segments is not what fails; the advice is the Sp steps. */
static const char *advice(const whirl_steady *st)
{
  (void)st;
  return "smaller Sp steps (more points in --sp) may help";
}

int whirl_steady_goto(whirl_steady *st, double sp)
{
  if (!(sp > 0 && isfinite(sp))) {
    WHIRL_FAIL(WHIRL_EINVAL, "steady: Sp = %g must be finite and > 0", sp);
  }
  if (st->sp == 0) { /* from the straight rod, at a small Sp first */
    const double s0 = fmin(sp, 1.0);
    if (solve_at(st, s0, 1) != WHIRL_OK) {
      return whirl_error_cause(WHIRL_ENUMERIC, "steady: no solution from the straight rod at Sp = %g",
                               s0);
    }
  }
  double step = log(sp / st->sp), done = 0;
  const double first = fabs(step);
  /* at most a factor 4 in Sp per solve: the shape changes like Sp^(1/4) */
  if (fabs(step) > log(4.0)) {
    step = copysign(log(4.0), step);
  }
  while (st->sp != sp) {
    const double left = log(sp) - log(st->sp);
    const double h = fabs(step) < fabs(left) ? step : left;
    const double target = fabs(h) == fabs(left) ? sp : st->sp * exp(h);
    if (solve_at(st, target, 1) == WHIRL_OK) {
      done += fabs(h);
      step = h * 1.5; /* grow back after a success */
      continue;
    }
    whirl_error_clear(); /* retried with a smaller step (or reported below) */
    step = h / 4;
    if (fabs(step) < 1e-4 * fmax(first, 1e-3)) {
      WHIRL_FAIL(WHIRL_ENUMERIC,
                 "steady: Newton failed at Sp = %.6g coming from Sp = %.6g (max residual %.3g); "
                 "%s",
                 target, st->sp, st->total.residual, advice(st));
    }
  }
  (void)done;
  return WHIRL_OK;
}

void whirl_steady_observables(whirl_steady *st, whirl_observables *obs)
{
  whirl_rod_observables(st->rod, st->sp, st->y, st->yp, obs);
}

int whirl_steady_pinned(whirl_steady *st, double sp, const double m[3])
{
  if (!(sp != 0 && isfinite(sp)) || !(isfinite(m[0]) && isfinite(m[1]) && isfinite(m[2]))) {
    WHIRL_FAIL(WHIRL_EINVAL, "steady: Sp = %g and the couple must be finite, Sp nonzero", sp);
  }
  /* the pinned rod at rest stands along z: x_i = x_0 + s_i e_z */
  whirl_rod_straight(st->rod, st->y);
  const int nb = whirl_rod_block(st->rod), nn = st->n / nb;
  double x0[3]; /* the anchor: the straight rod's nodes are x_0 + s_i t_0 */
  for (int d = 0; d < 3; d++) {
    x0[d] = 2 * st->y[d] - st->y[nb + d];
  }
  for (int b = 0; b < nn; b++) {
    double *x = st->y + nb * b;
    x[0] = x0[0];
    x[1] = x0[1];
    x[2] = x0[2] + (double)(b + 1) / nn;
    x[3] = 0;
  }
  st->sp = sp;
  st->tan_ok = 0;
  /* the couple from 0 to m in fractions a: Newton from the last state,
   * the step quartered when a solve fails and grown by 1.5 after success */
  double a = 0, h = 1;
  while (a < 1) {
    const double next = fmin(1.0, a + h);
    const double mk[3] = {next * m[0], next * m[1], next * m[2]};
    whirl_rod_set_pin(st->rod, mk);
    if (solve_at(st, sp, 0) == WHIRL_OK) {
      a = next;
      h *= 1.5;
      continue;
    }
    whirl_error_clear(); /* retried with a smaller step (or reported below) */
    h /= 4;
    if (h < 1e-4) {
      const double ma[3] = {a * m[0], a * m[1], a * m[2]};
      whirl_rod_set_pin(st->rod, ma);
      WHIRL_FAIL(WHIRL_ENUMERIC,
                 "steady: no pinned state at Sp = %.6g beyond %.4g of the couple (max residual "
                 "%.3g); the rod may tilt too far for a steady rotation",
                 sp, a, st->total.residual);
    }
  }
  return WHIRL_OK;
}
