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
 * Every point carries its stability under torque control (actuation B),
 * from whirl/stability.h. */
#ifndef WHIRL_CONTINUATION_H
#define WHIRL_CONTINUATION_H

#include "whirl/observables.h"
#include "whirl/rod.h"

typedef struct {
  whirl_observables obs;
  int stable;   /* under torque control: 1 stable, 0 unstable (and at a fold), 2 not
                   resolved (whirl_stability_torque) */
  int fold;     /* 1: a fold point (local extremum of Tz) */
  double lead;  /* the eigenvalue of largest real part found (units 1/tau) */
  whirl_rod *rod;  /* the rod, and the point's state y (whirl_rod_size values): valid */
  const double *y; /* during the callback only (e.g. for whirl/states.h) */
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

#endif
