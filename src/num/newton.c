/* newton.c: damped Newton on banded systems (difference-quotient Jacobian,
 * LAPACK banded LU, backtracking on the 2-norm of the residual). */
#include "whirl/newton.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/error.h"

/* The rounding floor of F: evaluated in floating point, F(y) carries errors
 * of about eps |J| |y| (its terms are of the size of the Jacobian's entries
 * times y, and cancel).  Measured on the rod (max |F| at convergence against
 * eps |J|_inf): 0.04, 0.06, 0.06 at N = 100, 200, 400 (|J| ~ N^4: the floor is
 * 1.8e-8, 4.2e-7, 6.7e-6).  When the line search cannot lower F, the iterate
 * is accepted if F is below FLOOR_FACTOR times eps |J|_inf (1 + |y|_inf)
 * (and the step below FLOOR_STEP, relative, or F below FLOOR_RES): no step
 * can do better.  A trial point whose F is itself at the floor is accepted
 * by the line search, whose decrease test is meaningless there. */
#define FLOOR_FACTOR 1.0
#define FLOOR_STEP 1e-6
#define FLOOR_RES 1e-4

struct whirl_newton {
  int n;
  whirl_band *jac;
  double *r, *rt, *yt, *dy, *work;
};

whirl_newton *whirl_newton_alloc(int n, int kl, int ku)
{
  whirl_newton *nw = calloc(1, sizeof *nw);
  if (nw == NULL) {
    return NULL;
  }
  nw->n = n;
  nw->jac = whirl_band_alloc(n, kl, ku);
  nw->r = malloc((size_t)n * sizeof *nw->r);
  nw->rt = malloc((size_t)n * sizeof *nw->rt);
  nw->yt = malloc((size_t)n * sizeof *nw->yt);
  nw->dy = malloc((size_t)n * sizeof *nw->dy);
  nw->work = malloc(2 * (size_t)n * sizeof *nw->work);
  if (!nw->jac || !nw->r || !nw->rt || !nw->yt || !nw->dy || !nw->work) {
    whirl_newton_free(nw);
    return NULL;
  }
  return nw;
}

void whirl_newton_free(whirl_newton *nw)
{
  if (nw != NULL) {
    whirl_band_free(nw->jac);
    free(nw->r);
    free(nw->rt);
    free(nw->yt);
    free(nw->dy);
    free(nw->work);
    free(nw);
  }
}

whirl_band *whirl_newton_jacobian(whirl_newton *nw) { return nw->jac; }

static double norm_inf(const double *v, int n)
{
  double m = 0;
  for (int i = 0; i < n; i++) {
    m = fmax(m, fabs(v[i]));
  }
  return m;
}

/* max row sum of |J| (before factoring). */
static double band_norm_inf(whirl_band *m)
{
  double best = 0;
  for (int i = 0; i < m->n; i++) {
    double row = 0;
    const int j0 = i - m->kl > 0 ? i - m->kl : 0, j1 = i + m->ku < m->n - 1 ? i + m->ku : m->n - 1;
    for (int j = j0; j <= j1; j++) {
      row += fabs(*whirl_band_at(m, i, j));
    }
    best = fmax(best, row);
  }
  return best;
}

static double norm2sq(const double *v, int n)
{
  double s = 0;
  for (int i = 0; i < n; i++) {
    s += v[i] * v[i];
  }
  return s;
}

int whirl_newton_solve(whirl_newton *nw, whirl_resfn f, whirl_jacfn jacobian, void *ctx,
                       double *y, double ftol, double ytol, int maxit,
                       whirl_newton_stats *stats)
{
  const int n = nw->n;
  whirl_newton_stats s = {0};
  int st = f(ctx, y, nw->r);
  s.residual_evals = 1;
  if (st != 0) {
    WHIRL_FAIL(WHIRL_ENUMERIC, "Newton: residual not finite at the initial guess");
  }
  double fn = norm_inf(nw->r, n), f2 = norm2sq(nw->r, n);
  while (fn > ftol) {
    if (s.iterations >= maxit) {
      if (stats) {
        *stats = s;
        stats->residual = fn;
      }
      WHIRL_FAIL(WHIRL_ENUMERIC, "Newton: no convergence in %d iterations (max residual %.3g)",
                 maxit, fn);
    }
    if (jacobian != NULL) {
      st = jacobian(ctx, y, nw->jac) == 0 ? WHIRL_OK
                                          : whirl_error_set(WHIRL_ENUMERIC, "Newton: Jacobian failed");
    } else {
      st = whirl_band_dq_jacobian(nw->jac, f, ctx, y, nw->r, nw->work);
      s.residual_evals += nw->jac->kl + nw->jac->ku + 1;
    }
    if (st != WHIRL_OK) {
      return st;
    }
    s.jacobian_evals++;
    const double floor = FLOOR_FACTOR * DBL_EPSILON * band_norm_inf(nw->jac) * (1 + norm_inf(y, n));
    if ((st = whirl_band_factor(nw->jac)) != WHIRL_OK) {
      return st;
    }
    for (int i = 0; i < n; i++) {
      nw->dy[i] = -nw->r[i];
    }
    whirl_band_solve(nw->jac, nw->dy);
    const double full = norm_inf(nw->dy, n);
    if (full <= ytol * (1 + norm_inf(y, n))) { /* at the rounding floor of F */
      for (int i = 0; i < n; i++) {
        y[i] += nw->dy[i];
      }
      s.iterations++;
      fn = f(ctx, y, nw->r) == 0 ? norm_inf(nw->r, n) : HUGE_VAL;
      s.residual_evals++;
      break;
    }
    double alpha = 1;
    int accepted = 0;
    for (int ls = 0; ls < 12 && !accepted; ls++, alpha *= 0.5) {
      for (int i = 0; i < n; i++) {
        nw->yt[i] = y[i] + alpha * nw->dy[i];
      }
      st = f(ctx, nw->yt, nw->rt);
      s.residual_evals++;
      const double ft2 = st == 0 ? norm2sq(nw->rt, n) : HUGE_VAL;
      accepted = ft2 <= (1 - 1e-4 * alpha) * f2 || (ft2 <= f2 && norm_inf(nw->rt, n) < fn) ||
                 (st == 0 && norm_inf(nw->rt, n) <= floor);
    }
    s.iterations++;
    if (!accepted && (fn <= floor || (full <= FLOOR_STEP * (1 + norm_inf(y, n)) && fn <= FLOOR_RES))) {
      break; /* F cannot decrease further: its rounding floor is reached */
    }
    if (!accepted) {
      if (stats) {
        *stats = s;
        stats->residual = fn;
      }
      WHIRL_FAIL(WHIRL_ENUMERIC, "Newton: line search failed (max residual %.3g)", fn);
    }
    memcpy(y, nw->yt, (size_t)n * sizeof *y);
    memcpy(nw->r, nw->rt, (size_t)n * sizeof *nw->r);
    fn = norm_inf(nw->r, n);
    f2 = norm2sq(nw->r, n);
  }
  if (stats) {
    *stats = s;
    stats->residual = fn;
  }
  return WHIRL_OK;
}
