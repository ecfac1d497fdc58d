/* steady.c: steady rotating states by Newton's method in the clamp's frame,
 * walked along Sp with step subdivision. */
#include "whirl/steady.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/bordered.h"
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

/* ---- actuation A with twist: the steady relative equilibrium ------------
 * (docs/model.md section 2, "Twist with the pin").  With a pin the material
 * angles have a gauge (a uniform turn changes nothing), and a steady state has
 * the shape fixed in the turning frame while every angle grows at one rate
 * Omega_s: R(y, ydot) = 0 with xdot = 0, lambda dot = 0, thetadot_j = Omega_s.
 * Unknowns u: y with theta_0's slot holding Omega_s instead (theta_0 = 0 is
 * the gauge).  Omega_s enters every angle row (and, through the spin drag's
 * frame term, the node rows), a dense column: the Newton matrix is the banded
 * R_y with theta_0's column set to s e_k, bordered by c = dR/dOmega_s - s e_k,
 * the row e_k and the corner -1 (whirl/bordered.h), so that x_k = xi is the
 * step of Omega_s and R_y[:, not k] x + c xi = -R.  The equation of Omega_s
 * is theta_0's own row, the axial moment balance of the first edge. */

#define SPIN_SLOT 4 /* theta_0's slot in block 0 */

typedef struct {
  whirl_rod *rod;
  double omega;
  int n, nb;
  double *y, *yp, *r, *rt, *ut, *du, *c, *wf;
  whirl_bordered *bd;
} spin_ws;

static void spin_free(spin_ws *w)
{
  whirl_bordered_free(w->bd);
  free(w->y);
  free(w->yp);
  free(w->r);
  free(w->rt);
  free(w->ut);
  free(w->du);
  free(w->c);
  free(w->wf);
}

static int spin_alloc(spin_ws *w, whirl_rod *rod)
{
  *w = (spin_ws){0};
  w->rod = rod;
  w->n = whirl_rod_size(rod);
  w->nb = whirl_rod_block(rod);
  const int bw = whirl_rod_bandwidth(rod);
  const size_t n = (size_t)w->n;
  w->bd = whirl_bordered_alloc(w->n, bw, bw);
  w->y = malloc(n * sizeof *w->y);
  w->yp = calloc(n, sizeof *w->yp);
  w->r = malloc(n * sizeof *w->r);
  w->rt = malloc(n * sizeof *w->rt);
  w->ut = malloc(n * sizeof *w->ut);
  w->du = malloc((n + 1) * sizeof *w->du);
  w->c = malloc(n * sizeof *w->c);
  w->wf = malloc(n * sizeof *w->wf);
  if (!w->bd || !w->y || !w->yp || !w->r || !w->rt || !w->ut || !w->du || !w->c || !w->wf) {
    spin_free(w);
    return WHIRL_ENOMEM;
  }
  return WHIRL_OK;
}

/* y (theta_0 = 0) and ydot (Omega_s on every angle) of the unknowns u. */
static void spin_unpack(spin_ws *w, const double *u)
{
  memcpy(w->y, u, (size_t)w->n * sizeof *w->y);
  w->y[SPIN_SLOT] = 0;
  for (int b = 0; b < w->n / w->nb; b++) {
    w->yp[w->nb * b + SPIN_SLOT] = u[SPIN_SLOT];
  }
}

static int spin_residual(spin_ws *w, const double *u, double *r)
{
  spin_unpack(w, u);
  return whirl_rod_residual(w->rod, w->omega, w->y, w->yp, r);
}

/* The bordered Newton matrix at u, factored; *om gets max |r_i| / floor_i
 * (floor_i = eps sum_j |J_ij| |u_j|, the rounding level, as whirl/newton.h). */
static int spin_jacobian(spin_ws *w, const double *u, double *om)
{
  whirl_bordered *bd = w->bd;
  whirl_band *a = bd->a;
  const int n = w->n, k = SPIN_SLOT;
  spin_unpack(w, u);
  if (whirl_rod_jacobian(w->rod, w->omega, 0, w->y, w->yp, a) != 0) {
    return WHIRL_ENUMERIC;
  }
  /* dR/dOmega_s: R is affine in ydot, so R(ydot + g) - R(ydot) exactly */
  for (int b = 0; b < n / w->nb; b++) {
    w->yp[w->nb * b + k] += 1;
  }
  if (whirl_rod_residual(w->rod, w->omega, w->y, w->yp, bd->c) != 0 ||
      spin_residual(w, u, w->rt) != 0) {
    return WHIRL_ENUMERIC;
  }
  for (int i = 0; i < n; i++) {
    bd->c[i] -= w->rt[i];
  }
  *om = 0;
  for (int i = 0; i < n; i++) {
    double acc = fabs(bd->c[i] * u[k]);
    for (int j = i - a->kl > 0 ? i - a->kl : 0; j <= i + a->ku && j < n; j++) {
      acc += j == k ? 0 : fabs(*whirl_band_at(a, i, j) * u[j]);
    }
    w->wf[i] = 1 / fmax(DBL_EPSILON * acc, DBL_MIN);
    *om = fmax(*om, fabs(w->r[i]) * w->wf[i]);
  }
  /* theta_0's column (the gauge direction, R_y g = 0 up to it) becomes s e_k */
  const double s = fmax(fabs(*whirl_band_at(a, k + w->nb, k + w->nb)), 1.0);
  for (int i = k - a->ku > 0 ? k - a->ku : 0; i <= k + a->kl && i < n; i++) {
    *whirl_band_at(a, i, k) = 0;
  }
  *whirl_band_at(a, k, k) = s;
  bd->c[k] -= s;
  memset(bd->d, 0, (size_t)n * sizeof *bd->d);
  bd->d[k] = 1;
  bd->e = -1;
  return whirl_bordered_factor(bd);
}

static double spin_norm2(const double *v, const double *wt, int n)
{
  double s = 0;
  for (int i = 0; i < n; i++) {
    const double x = wt ? wt[i] * v[i] : v[i];
    s += x * x;
  }
  return s;
}

static double spin_inf(const double *v, const double *wt, int n)
{
  double s = 0;
  for (int i = 0; i < n; i++) {
    s = fmax(s, fabs(wt ? wt[i] * v[i] : v[i]));
  }
  return s;
}

/* Damped Newton on u (overwritten on success), the tests and the line search
 * of whirl_newton_solve (src/num/newton.c) with the bordered solve. */
static int spin_newton(spin_ws *w, double *u, whirl_newton_stats *s)
{
  const int n = w->n;
  *s = (whirl_newton_stats){0};
  memcpy(w->ut, u, (size_t)n * sizeof *u);
  s->residual_evals = 1;
  if (spin_residual(w, w->ut, w->r) != 0) {
    WHIRL_FAIL(WHIRL_ENUMERIC, "Newton: residual not finite at the initial guess");
  }
  double fn = spin_inf(w->r, NULL, n);
  while (fn > STEADY_FTOL) {
    if (s->iterations >= STEADY_MAXIT) {
      s->residual = fn;
      WHIRL_FAIL(WHIRL_ENUMERIC, "Newton (relative equilibrium): no convergence in %d iterations "
                 "(max residual %.3g)", STEADY_MAXIT, fn);
    }
    double om;
    memcpy(u, w->ut, (size_t)n * sizeof *u);
    if (spin_jacobian(w, u, &om) != WHIRL_OK) {
      return whirl_error_cause(WHIRL_ENUMERIC, "Newton (relative equilibrium): singular matrix");
    }
    s->jacobian_evals++;
    s->residual_evals += 2;
    s->omega = om;
    if (om <= 1) {
      break; /* at the rounding floor */
    }
    for (int i = 0; i < n; i++) {
      w->du[i] = -w->r[i];
    }
    w->du[n] = 0;
    whirl_bordered_solve(w->bd, w->du); /* du[k] = du[n], the step of Omega_s */
    if (spin_inf(w->du, NULL, n) <= STEADY_YTOL * (1 + spin_inf(u, NULL, n))) {
      for (int i = 0; i < n; i++) {
        w->ut[i] = u[i] + w->du[i];
      }
      s->iterations++;
      s->residual_evals++;
      fn = spin_residual(w, w->ut, w->r) == 0 ? spin_inf(w->r, NULL, n) : HUGE_VAL;
      break;
    }
    const double f2 = spin_norm2(w->r, NULL, n), w2 = spin_norm2(w->r, w->wf, n);
    double alpha = 1;
    int accepted = 0;
    for (int ls = 0; ls < 12 && !accepted; ls++, alpha *= 0.5) {
      for (int i = 0; i < n; i++) {
        w->ut[i] = u[i] + alpha * w->du[i];
      }
      s->residual_evals++;
      if (spin_residual(w, w->ut, w->rt) != 0) {
        continue;
      }
      accepted = spin_norm2(w->rt, NULL, n) <= (1 - 1e-4 * alpha) * f2 ||
                 (spin_norm2(w->rt, w->wf, n) <= (1 - 1e-4 * alpha) * w2 &&
                  spin_inf(w->rt, NULL, n) <= 2 * fn) ||
                 spin_inf(w->rt, w->wf, n) <= 1;
    }
    if (!accepted) {
      s->residual = fn;
      WHIRL_FAIL(WHIRL_ENUMERIC, "Newton (relative equilibrium): line search failed (max "
                 "residual %.3g)", fn);
    }
    s->iterations++;
    memcpy(w->r, w->rt, (size_t)n * sizeof *w->r);
    fn = spin_inf(w->r, NULL, n);
  }
  memcpy(u, w->ut, (size_t)n * sizeof *u);
  s->residual = fn;
  return WHIRL_OK;
}

int whirl_steady_pinned_spin(whirl_steady *st, double sp, const double m[3], double *spin)
{
  if (!(sp != 0 && isfinite(sp)) || !(isfinite(m[0]) && isfinite(m[1]) && isfinite(m[2]))) {
    WHIRL_FAIL(WHIRL_EINVAL, "steady: Sp = %g and the couple must be finite, Sp nonzero", sp);
  }
  const int nb = whirl_rod_block(st->rod), nn = st->n / nb;
  if (nb != 5 || whirl_rod_pin_twist(st->rod) == WHIRL_PIN_HELD) {
    WHIRL_FAIL(WHIRL_EINVAL, "steady: the relative equilibrium needs the rod with twist and a "
                             "pin that leaves the frame free (swivel or ball)");
  }
  spin_ws w;
  if (spin_alloc(&w, st->rod) != WHIRL_OK) {
    WHIRL_FAIL(WHIRL_ENOMEM, "steady: no memory for the relative equilibrium (N = %d)", nn);
  }
  w.omega = sp;
  /* at rest along z (the anchor below the straight rod's first node), no
   * twist, the frames still in the lab: omega_3 = Sp + Omega_s = 0 */
  whirl_rod_straight(st->rod, st->y);
  double x0[3];
  for (int d = 0; d < 3; d++) {
    x0[d] = 2 * st->y[d] - st->y[nb + d];
  }
  for (int b = 0; b < nn; b++) {
    double *x = st->y + nb * b;
    x[0] = x0[0];
    x[1] = x0[1];
    x[2] = x0[2] + (double)(b + 1) / nn;
    x[3] = 0;
    x[4] = 0;
  }
  double *u = st->trial;
  memcpy(u, st->y, (size_t)st->n * sizeof *u);
  u[SPIN_SLOT] = -sp;
  st->sp = sp;
  st->tan_ok = 0;
  double a = 0, h = 1, *best = st->tan; /* the last solved u */
  memcpy(best, u, (size_t)st->n * sizeof *u);
  int rc = WHIRL_OK;
  while (a < 1) {
    const double next = fmin(1.0, a + h);
    const double mk[3] = {next * m[0], next * m[1], next * m[2]};
    whirl_rod_set_pin(st->rod, mk);
    whirl_newton_stats s;
    memcpy(u, best, (size_t)st->n * sizeof *u);
    rc = spin_newton(&w, u, &s);
    st->total.iterations += s.iterations;
    st->total.residual_evals += s.residual_evals;
    st->total.jacobian_evals += s.jacobian_evals;
    st->total.residual = s.residual;
    st->total.omega = s.omega;
    st->last = s;
    if (rc == WHIRL_OK) {
      memcpy(best, u, (size_t)st->n * sizeof *u);
      a = next;
      h *= 1.5;
      continue;
    }
    whirl_error_clear();
    h /= 4;
    if (h < 1e-4) {
      const double ma[3] = {a * m[0], a * m[1], a * m[2]};
      whirl_rod_set_pin(st->rod, ma);
      spin_free(&w);
      WHIRL_FAIL(WHIRL_ENUMERIC,
                 "steady: no relative equilibrium of the pinned rod with twist at Sp = %.6g "
                 "beyond %.4g of the couple (max residual %.3g)",
                 sp, a, st->total.residual);
    }
  }
  spin_unpack(&w, best);
  memcpy(st->y, w.y, (size_t)st->n * sizeof *st->y);
  memcpy(st->yp, w.yp, (size_t)st->n * sizeof *st->yp);
  *spin = best[SPIN_SLOT];
  spin_free(&w);
  return WHIRL_OK;
}
