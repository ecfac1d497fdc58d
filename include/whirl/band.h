/* whirl/band.h: banded matrices in LAPACK's storage, their LU factorisation
 * (dgbtrf/dgbtrs) and Jacobians by grouped difference quotients.
 *
 * A matrix with kl sub- and ku super-diagonals is kept as LAPACK wants it
 * for dgbtrf: column-major, leading dimension 2 kl + ku + 1, entry (i, j) at
 * ab[kl + ku + i - j + j ldab].  Cost: a factorisation is O(n kl (kl+ku)),
 * a Jacobian kl + ku + 1 residual evaluations, whatever n is.  Factors,
 * pivots and solutions are LAPACK dgbtrf's and dgbtrs's to the bit (band.c),
 * so LAPACK's banded routines (dgbcon, ...) accept the factors. */
#ifndef WHIRL_BAND_H
#define WHIRL_BAND_H

typedef struct {
  int n, kl, ku, ldab;
  double *ab;
  int *ipiv;
} whirl_band;

whirl_band *whirl_band_alloc(int n, int kl, int ku);
void whirl_band_free(whirl_band *m);
void whirl_band_zero(whirl_band *m);

static inline double *whirl_band_at(whirl_band *m, int i, int j)
{
  return m->ab + (m->kl + m->ku + i - j) + (long)j * m->ldab;
}

/* LU with partial pivoting in place; WHIRL_ENUMERIC if singular. */
int whirl_band_factor(whirl_band *m);

/* Solve with the factors; b is overwritten by the solution. */
int whirl_band_solve(whirl_band *m, double *b);

/* y <- A x for the unfactored matrix. */
void whirl_band_mult(whirl_band *m, const double *x, double *y);

/* A residual r = F(y); returns 0, > 0 recoverable, < 0 fatal. */
typedef int (*whirl_resfn)(void *ctx, const double *y, double *r);

/* J = dF/dy at y by difference quotients, perturbing the columns j, j + w,
 * j + 2w, ... (w = kl + ku + 1) together.  r0 = F(y); work has 2n doubles;
 * y is restored on return. */
int whirl_band_dq_jacobian(whirl_band *jac, whirl_resfn f, void *ctx, double *y,
                           const double *r0, double *work);

#endif
