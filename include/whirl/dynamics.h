/* whirl/dynamics.h: time integration of the rod (whirl/rod.h) by IDA in the
 * frame that turns with the clamp, under a prescribed rate Omega(t).
 *
 * Units: time over tau, rates times tau (a constant rate is Omega = Sp).
 * The rate schedule is piecewise linear: Omega(t) = Sp f(t) with f through
 * the points (t_k, f_k), constant before the first and after the last; no
 * points means f = 1.  The clamp's angle is phi(t) = integral of Omega.
 *
 * Actuation A (pin = 1): the rod has a pin (whirl_rod_set_pin) and the
 * couple m(t) = txy f(t) e_x in the rotating frame, i.e. T_x = T_xy f cos
 * Omega t, T_y = T_xy f sin Omega t in the lab: the schedule scales the
 * couple, and the rate is the constant Sp. */
#ifndef WHIRL_DYNAMICS_H
#define WHIRL_DYNAMICS_H

#include "whirl/dae.h"
#include "whirl/rod.h"

typedef struct {
  double sp;                    /* nominal Omega, signed */
  int nsched;                   /* schedule points (<= 32) */
  double sched_t[32], sched_f[32];
  double t_end;                 /* end time (tau) */
  double interval;              /* time between output frames (tau) */
  double rtol, atol;            /* IDA tolerances on the positions (units of L) */
  double steady_tol;            /* > 0: stop once max|xdot| <= steady_tol max|v| */
  double t_start;               /* start time (0; a resumed run starts later) */
  int resumed;                  /* 1: a resumed run, whose frame at t_start is stored */
  int pin;                      /* 1: actuation A, the couple below on the pin */
  double txy;                   /* its nominal amplitude T_xy over kappa/L */
} whirl_dyn_config;

typedef struct {
  double t, phi, omega;         /* time, clamp angle, clamp rate */
  const double *y, *yp;         /* state in the rotating frame */
  double drift;                 /* max relative edge-length error */
} whirl_dyn_frame;

/* Called at t = 0, every interval and at the end; nonzero stops the run. */
typedef int (*whirl_dyn_output)(void *ctx, const whirl_dyn_frame *f);

typedef struct {
  whirl_dae_stats dae;
  double max_drift;   /* over all output frames */
  double t_final;
  int steady;         /* 1 if stopped by steady_tol */
} whirl_dyn_stats;

double whirl_dyn_rate(const whirl_dyn_config *c, double t);
/* The amplitude of the pin's couple at t (0 without a pin). */
double whirl_dyn_couple(const whirl_dyn_config *c, double t);
double whirl_dyn_angle(const whirl_dyn_config *c, double t);

/* max |xdot| over max |Omega| r of the nodes (r their distance from z): how
 * far (y, yp) is from a steady rotation; the test of steady_tol. */
double whirl_dyn_unsteadiness(const whirl_rod *rod, double omega, const double *y,
                              const double *yp);

/* The schedule's next point after t that lies before c->t_end, or t_end:
 * where the equations have a kink and the integrator must stop. */
double whirl_dyn_next_stop(const whirl_dyn_config *c, double t);

/* Unknown i of the rod as a place on it ("node 3 of 40 (s = 0.075 L), z"),
 * for failure messages. */
void whirl_dyn_describe(const whirl_rod *rod, int i, char *buf, int cap);

/* Consistent rates for state y (tensions in y are replaced): solves the
 * saddle-point system of whirl_rod_rate_residual; yp gets xdot, 0 for the
 * tensions. */
int whirl_dyn_consistent(whirl_rod *rod, double omega, double *y, double *yp);

/* Integrate from y (consistent tensions computed here) at t = 0; y ends as
 * the final state. */
int whirl_dyn_run(whirl_rod *rod, const whirl_dyn_config *c, double *y, whirl_dyn_output out,
                  void *ctx, whirl_dyn_stats *stats);

#endif
