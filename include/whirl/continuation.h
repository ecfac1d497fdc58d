/* whirl/continuation.h: the family of steady rotating states of the rod,
 * traced by pseudo-arclength continuation in (y, ln Sp), its folds of Tz(Sp)
 * and the stability of each state under torque control (actuation B).
 *
 * Along the branch z(s) = (y(s), mu(s)), mu = ln Sp: R(y; e^mu) = 0 (the
 * steady residual, whirl/rod.h) and the arclength condition
 *     t_y . (y - y0) / N + t_mu (mu - mu0) = ds,
 * both solved by Newton's method with the bordered Jacobian [R_y R_mu; t']
 * (whirl/bordered.h).  The step ds adapts to the Newton iterations.  A fold
 * of Tz is a zero of dTz/ds = grad Tz . t, bracketed between two accepted
 * points and refined by the Illinois method on the arclength.
 *
 * Stability under torque control: the rate Omega is an unknown fixed by
 * Tz(y, ydot, Omega) = T (the applied torque).  Linearised about the state,
 *     [R_y R_Omega; g_y g_Omega] z = -lambda [R_ydot 0; g_ydot 0] z,
 * a generalised eigenproblem; its eigenvalues nearest zero (the slow ones,
 * where the folds are) are found by Arnoldi iteration on the shift-invert
 * operator -A^{-1} B (24 vectors, LAPACK dgeev on the Hessenberg matrix):
 * the state is stable if all converged ones within a factor 1e3 of the
 * slowest have Re lambda < 0.  The same without the border gives the
 * stability under the prescribed rate (or the prescribed couple of the pin,
 * actuation A): R_y z = -lambda R_ydot z, with 40 vectors. */
#ifndef WHIRL_CONTINUATION_H
#define WHIRL_CONTINUATION_H

#include "whirl/observables.h"
#include "whirl/rod.h"

typedef struct {
  whirl_observables obs;
  int stable;   /* 1: stable under torque control */
  int fold;     /* 1: a fold point (local extremum of Tz) */
  double lead;  /* the eigenvalue of largest real part found (units 1/tau) */
} whirl_branch_point;

/* Called for every accepted point (fold == 0) and every fold (fold == 1),
 * in order along the branch; nonzero stops the continuation. */
typedef int (*whirl_branch_fn)(void *ctx, const whirl_branch_point *pt);

typedef struct {
  int points;       /* accepted points */
  int folds;        /* folds found */
  int newton_iterations;
  int rejected;     /* steps halved */
} whirl_continuation_stats;

/* Trace from Sp = sp0 to sp1 (sp0 < sp1). */
int whirl_continue(const whirl_rod_params *p, double sp0, double sp1, whirl_branch_fn fn,
                   void *ctx, whirl_continuation_stats *stats);

/* The stability of the steady state y at rate omega under torque control:
 * 1 stable, 0 unstable, < 0 on failure; *lead gets the largest Re lambda. */
int whirl_torque_stability(whirl_rod *rod, double omega, const double *y, double *lead);

/* The stability of the steady state y at rate omega under the prescribed
 * rate, or under the prescribed couple if the rod has a pin (actuation A):
 * 1 stable, 0 unstable, 2 neither resolved (|Re lambda| below 20 eps N^4 per
 * tau, the level to which rounding in the Jacobian moves a near-neutral
 * eigenvalue: the pin's precession at Sp << 1), < 0 on failure; *lead gets
 * the largest Re lambda (1/tau) and *lead_im (may be NULL) its |Im lambda|. */
int whirl_rate_stability(whirl_rod *rod, double omega, const double *y, double *lead,
                         double *lead_im);

#endif
