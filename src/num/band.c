/* band.c: banded matrices, LAPACK's banded LU, difference-quotient Jacobians. */
#include "whirl/band.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "whirl/error.h"

whirl_band *whirl_band_alloc(int n, int kl, int ku)
{
  whirl_band *m = calloc(1, sizeof *m);
  if (m == NULL) {
    return NULL;
  }
  m->n = n;
  m->kl = kl;
  m->ku = ku;
  m->ldab = 2 * kl + ku + 1;
  m->ab = calloc((size_t)m->ldab * (size_t)n, sizeof *m->ab);
  m->ipiv = calloc((size_t)n, sizeof *m->ipiv);
  m->equilibrate = 1;
  m->rs = malloc((size_t)n * sizeof *m->rs);
  m->cs = malloc((size_t)n * sizeof *m->cs);
  m->work = malloc(3 * (size_t)n * sizeof *m->work);
  m->iwork = malloc((size_t)n * sizeof *m->iwork);
  if (m->ab == NULL || m->ipiv == NULL || !m->rs || !m->cs || !m->work || !m->iwork) {
    whirl_band_free(m);
    return NULL;
  }
  return m;
}

void whirl_band_free(whirl_band *m)
{
  if (m != NULL) {
    free(m->ab);
    free(m->ipiv);
    free(m->rs);
    free(m->cs);
    free(m->work);
    free(m->iwork);
    free(m);
  }
}

void whirl_band_zero(whirl_band *m)
{
  memset(m->ab, 0, (size_t)m->ldab * (size_t)m->n * sizeof *m->ab);
}

void whirl_band_set_equilibrate(whirl_band *m, int on) { m->equilibrate = on != 0; }

/* R A C in place (R, C from dgbequb: powers of 2, so exact), and its 1-norm. */
static int equilibrate(whirl_band *m)
{
  const int n = m->n;
  double rowcnd, colcnd, amax;
  for (int i = 0; i < n; i++) {
    m->rs[i] = m->cs[i] = 1;
  }
  if (m->equilibrate) {
    /* dgbequb wants the band from row 0 of its storage: ours starts at kl */
    lapack_int info = LAPACKE_dgbequb_work(LAPACK_COL_MAJOR, n, n, m->kl, m->ku, m->ab + m->kl,
                                           m->ldab, m->rs, m->cs, &rowcnd, &colcnd, &amax);
    if (info != 0) {
      WHIRL_FAIL(WHIRL_ENUMERIC, "banded LU: singular matrix (%s %d is zero)",
                 info <= n ? "row" : "column", (int)(info <= n ? info : info - n));
    }
  }
  m->anorm = 0;
  for (int j = 0; j < n; j++) {
    const int i0 = j - m->ku > 0 ? j - m->ku : 0, i1 = j + m->kl < n - 1 ? j + m->kl : n - 1;
    double col = 0;
    for (int i = i0; i <= i1; i++) {
      double *a = whirl_band_at(m, i, j);
      *a *= m->rs[i] * m->cs[j];
      col += fabs(*a);
    }
    m->anorm = fmax(m->anorm, col);
  }
  return WHIRL_OK;
}

double whirl_band_rcond(whirl_band *m)
{
  double rcond = 0;
  lapack_int info = LAPACKE_dgbcon_work(LAPACK_COL_MAJOR, '1', m->n, m->kl, m->ku, m->ab,
                                        m->ldab, m->ipiv, m->anorm, &rcond, m->work, m->iwork);
  return info == 0 ? rcond : 0;
}

int whirl_band_factor(whirl_band *m)
{
  int st = equilibrate(m);
  if (st != WHIRL_OK) {
    return st;
  }
  lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, m->n, m->n, m->kl, m->ku, m->ab,
                                        m->ldab, m->ipiv);
  if (info != 0) {
    WHIRL_FAIL(WHIRL_ENUMERIC, "banded LU: %s (info %d)",
               info > 0 ? "singular matrix" : "bad argument", (int)info);
  }
  return WHIRL_OK;
}

int whirl_band_solve(whirl_band *m, double *b)
{
  for (int i = 0; i < m->n; i++) {
    b[i] *= m->rs[i];
  }
  lapack_int info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', m->n, m->kl, m->ku, 1, m->ab,
                                        m->ldab, m->ipiv, b, m->n);
  if (info != 0) {
    WHIRL_FAIL(WHIRL_ENUMERIC, "banded solve: bad argument %d", (int)-info);
  }
  for (int j = 0; j < m->n; j++) {
    b[j] *= m->cs[j];
  }
  return WHIRL_OK;
}

void whirl_band_mult(whirl_band *m, const double *x, double *y)
{
  for (int i = 0; i < m->n; i++) {
    double acc = 0;
    const int j0 = i - m->kl > 0 ? i - m->kl : 0;
    const int j1 = i + m->ku < m->n - 1 ? i + m->ku : m->n - 1;
    for (int j = j0; j <= j1; j++) {
      acc += *whirl_band_at(m, i, j) * x[j];
    }
    y[i] = acc;
  }
}

/* Grouped differences with the step h_j = h0 max(|y_j|, 1) (h0 > 0), or h0 = -h exactly. */
static int dq_columns(whirl_band *jac, whirl_resfn f, void *ctx, double *y, const double *r0,
                      double *work, double h0)
{
  const int n = jac->n, w = jac->kl + jac->ku + 1;
  const double sq = h0;
  double *r = work, *saved = work + n;
  whirl_band_zero(jac);
  for (int g = 0; g < w && g < n; g++) {
    for (int j = g; j < n; j += w) {
      saved[j] = y[j];
      y[j] += sq > 0 ? sq * fmax(fabs(y[j]), 1.0) : -sq;
    }
    int st = f(ctx, y, r);
    for (int j = g; j < n; j += w) {
      const double h = y[j] - saved[j]; /* the increment actually made */
      y[j] = saved[j];
      const int i0 = j - jac->ku > 0 ? j - jac->ku : 0;
      const int i1 = j + jac->kl < n - 1 ? j + jac->kl : n - 1;
      for (int i = i0; i <= i1; i++) {
        *whirl_band_at(jac, i, j) = (r[i] - r0[i]) / h;
      }
    }
    if (st != 0) {
      WHIRL_FAIL(WHIRL_ENUMERIC, "Jacobian: residual failed (%d)", st);
    }
  }
  return WHIRL_OK;
}

int whirl_band_dq_jacobian(whirl_band *jac, whirl_resfn f, void *ctx, double *y,
                           const double *r0, double *work)
{
  return dq_columns(jac, f, ctx, y, r0, work, sqrt(DBL_EPSILON));
}

int whirl_band_linear_jacobian(whirl_band *jac, whirl_resfn f, void *ctx, double *y,
                               const double *r0, double *work, double h)
{
  return dq_columns(jac, f, ctx, y, r0, work, -fabs(h));
}
