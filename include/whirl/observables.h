/* whirl/observables.h: the observables of a steady rotating state, normalised
 * as in docs/conventions.md (forces by kappa/L^2, torques by kappa/L, lengths
 * by L, angles in radians).  Shared by the linear model and the rod. */
#ifndef WHIRL_OBSERVABLES_H
#define WHIRL_OBSERVABLES_H

typedef struct {
  double sp;     /* Sperm number of the state */
  double fz;     /* propulsive force F_z / F_e (> 0 for either sense) */
  double tz;     /* axial torque the actuator applies, T_z / T_e */
  double txy;    /* transverse torque amplitude T_xy / T_e (>= 0) */
  double delta;  /* r(L)/L, the free end's distance from the axis */
  double dtheta; /* wrapping angle theta(L) - theta(0), unwrapped [rad] */
} whirl_observables;

#endif
