/* whirl/eigen.h: the eigenvalues of a generalised problem J v = lambda M v
 * nearest a real shift sigma, by ARPACK's implicitly restarted Arnoldi
 * method (dnaupd/dneupd), shift-invert.  Knows nothing of rods: the caller
 * gives the operators as callbacks.
 *
 * ARPACK runs in its regular mode (standard inner product) on
 *     OP = (J - sigma M)^{-1} M,   OP v = nu v,   nu = 1/(lambda - sigma),
 * for the nev values of largest |nu|, i.e. the nev eigenvalues lambda
 * nearest sigma.  M may be singular (algebraic constraint rows): its null
 * space belongs to nu = 0 (lambda infinite), which 'largest |nu|' never
 * asks for.  The start vector is OP applied to a fixed pseudo-random vector
 * (the same answer every call, and no component in the null space of M).
 *
 * Every returned pair is then checked against J and M themselves (not OP):
 * its backward error
 *     eta = |J v - lambda M v| / ((|J| + |lambda| |M|) |v|)     (inf-norms)
 * is the smallest relative change of (J, M) for which (lambda, v) is exact;
 * a converged Ritz pair of a well-solved OP has eta ~ tol, a pair that OP's
 * rounding (a near-singular J - sigma M) or a loss of orthogonality made up
 * has eta >> tol.  The caller decides what eta it trusts. */
#ifndef WHIRL_EIGEN_H
#define WHIRL_EIGEN_H

/* y = A x for one of the operators (x, y of length n); nonzero on failure. */
typedef int (*whirl_eigen_op)(void *ctx, const double *x, double *y);

typedef struct {
  int n;               /* dimension, >= 3 */
  double sigma;        /* the real shift */
  whirl_eigen_op op;   /* y = (J - sigma M)^{-1} M x */
  whirl_eigen_op jmul; /* y = J x */
  whirl_eigen_op mmul; /* y = M x */
  double jnorm, mnorm; /* |J|, |M| (inf-norms) for the backward error */
  double tol;          /* ARPACK's: |OP v - nu v| <= tol |nu|; 0: 1e-12 */
  void *ctx;
} whirl_eigen_problem;

typedef struct {
  double re, im; /* lambda */
  double eta;    /* backward error against J and M */
} whirl_eigen_pair;

typedef struct {
  int op_calls;  /* applications of OP */
  int restarts;  /* ARPACK's implicit restarts (Arnoldi update iterations) */
} whirl_eigen_stats;

/* The nev (1 <= nev <= n - 3) eigenvalues nearest sigma, nearest first, into
 * out (room for nev + 1: a conjugate pair is never split); *count gets their
 * number.  stats may be NULL.  WHIRL_OK; WHIRL_ENUMERIC when ARPACK fails or
 * fewer than nev converge in 300 restarts, or a callback fails;
 * WHIRL_ENOMEM; WHIRL_EINVAL for bad sizes. */
int whirl_eigen_nearest(const whirl_eigen_problem *p, int nev, whirl_eigen_pair *out, int *count,
                        whirl_eigen_stats *stats);

#endif
