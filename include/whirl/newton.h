/* whirl/newton.h: Newton's method with a backtracking line search for
 * F(y) = 0 with a banded Jacobian (difference quotients, whirl/band.h).
 * The workspace is allocated once; an iteration allocates nothing. */
#ifndef WHIRL_NEWTON_H
#define WHIRL_NEWTON_H

#include "whirl/band.h"

typedef struct {
  int iterations;      /* Newton steps taken */
  int residual_evals;  /* including those of the Jacobians */
  int jacobian_evals;
  double residual;     /* final max-norm of F */
  double omega;        /* max_i |F_i| / (eps sum_j |J_ij| |y_j|) at the last Jacobian:
                          F in units of its rounding floor (0: no Jacobian taken) */
  /* (the condition number is not computed here: dgbcon at every iteration
   * doubled the cost of a steady sweep; whirl_band_rcond gives it on the
   * factored Jacobian when wanted, as tests/test_newton.c does) */
} whirl_newton_stats;

typedef struct whirl_newton whirl_newton;

/* The Jacobian dF/dy at y into jac (overwritten); 0 on success. */
typedef int (*whirl_jacfn)(void *ctx, const double *y, whirl_band *jac);

whirl_newton *whirl_newton_alloc(int n, int kl, int ku);
void whirl_newton_free(whirl_newton *nw);

/* Solve from the guess y (overwritten); jacobian may be NULL (difference
 * quotients).  Converged when max|F| <= ftol, or when F is at its rounding
 * floor: |F_i| <= eps sum_j |J_ij| |y_j| in every row (what changing each
 * unknown by one rounding unit does; for the rod ~eps N^4, above any fixed
 * ftol beyond N ~ 400), or when the Newton step is no larger than
 * ytol (1 + max|y|) (the step is then taken).  The line search backtracks
 * on the 2-norm of F.
 * WHIRL_ENUMERIC (message: iterations, residual) if not within maxit. */
int whirl_newton_solve(whirl_newton *nw, whirl_resfn f, whirl_jacfn jacobian, void *ctx,
                       double *y, double ftol, double ytol, int maxit,
                       whirl_newton_stats *stats);

/* The factored Jacobian of the last solve (for stability, bordering): of
 * its last Jacobian evaluation, which may be of an earlier iterate or an
 * earlier solve (chord steps, below). */
whirl_band *whirl_newton_jacobian(whirl_newton *nw);

/* Drop the kept factors: the next solve starts with a Jacobian. */
void whirl_newton_forget(whirl_newton *nw);

/* Chord steps (iterations with the factors of an earlier iterate or solve)
 * taken by all the solves of nw: of the iterations, those that evaluated
 * no Jacobian.  (A function, not a field of whirl_newton_stats: its layout
 * is public, docs/design.md "Library and ABI".)  Every Jacobian
 * evaluation is one LU factorisation. */
long whirl_newton_chord_steps(const whirl_newton *nw);

#endif
