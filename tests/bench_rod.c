/* bench_rod.c: cost of the nonlinear rod (make bench).  Prints figures,
 * asserts nothing.  Targets (issue 3): a steady state at Sp = 100, psi = 15,
 * N = 100 under 2 ms; a 100-point sweep 0.1..1e4 under 0.2 s; a run from
 * rest to steady within 1e-6 at Sp = 1000, N = 100 under 1 s; cost per step
 * against N with a fitted exponent <= 1.2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "whirl/bordered.h"
#include "whirl/continuation.h"
#include "whirl/dynamics.h"
#include "whirl/params.h"
#include "whirl/steady.h"
#include "whirl/torque.h"

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const double PSI = 15 * M_PI / 180;

static int twist = 0; /* benchmarks with twist: C = 2/3, zeta = (a/L)^2 (ln(L/a) + 1/2) */

static whirl_rod_params params(int n)
{
  return (whirl_rod_params){n, twist, whirl_drag_ratio_slender(100), PSI, 0, 2.0 / 3.0,
                            (log(100.0) + 0.5) / 1e4};
}

/* Best of reps: seconds for one steady state at Sp = 100 from the straight
 * rod (from_scratch) or from the state at Sp = 100/1.25. */
static double steady_once(int from_scratch, int reps)
{
  double best = HUGE_VAL;
  for (int r = 0; r < reps; r++) {
    whirl_rod_params p = params(100);
    whirl_steady *st = whirl_steady_alloc(&p);
    if (!from_scratch) {
      whirl_steady_goto(st, 80);
    }
    const double t0 = now();
    whirl_steady_goto(st, 100);
    best = fmin(best, now() - t0);
    whirl_steady_free(st);
  }
  return best;
}

static double sweep(int reps)
{
  double best = HUGE_VAL;
  for (int r = 0; r < reps; r++) {
    whirl_rod_params p = params(100);
    whirl_steady *st = whirl_steady_alloc(&p);
    const double t0 = now();
    for (int i = 0; i < 100; i++) {
      whirl_steady_goto(st, 0.1 * pow(1e5, i / 99.0));
    }
    best = fmin(best, now() - t0);
    whirl_steady_free(st);
  }
  return best;
}

/* A run from rest (rate ramped over 0.01 tau) until steady to tol. */
static double run_from_rest(int n, double sp, double t_end, double tol, whirl_dyn_stats *s)
{
  whirl_rod_params p = params(n);
  whirl_rod *rod = whirl_rod_alloc(&p);
  double *y = malloc((size_t)whirl_rod_size(rod) * sizeof *y);
  whirl_rod_straight(rod, y);
  whirl_dyn_config c = {.sp = sp, .nsched = 2, .sched_t = {0, 0.01}, .sched_f = {0, 1},
                        .t_end = t_end, .interval = 0.02, .rtol = 1e-6, .atol = 1e-9,
                        .steady_tol = tol};
  const double t0 = now();
  whirl_dyn_run(rod, &c, y, NULL, NULL, s);
  const double t = now() - t0;
  whirl_rod_free(rod);
  free(y);
  return t;
}

static double continuation(void)
{
  whirl_rod_params p = params(100);
  whirl_continuation_stats s;
  const double t0 = now();
  whirl_continue(&p, 0.1, 1e4, NULL, NULL, &s);
  return now() - t0;
}

/* One implicit step's Newton iteration (residual, Jacobian with cj = 1/h,
 * factorisation, solve) under speed control, and under torque control (the
 * same plus the border: R_Omega, the torque row and its gradient, the
 * bordered elimination), at the steady state of Sp = 100, N = 100. */
static void step_costs(double *speed, double *torque)
{
  whirl_rod_params p = params(100);
  whirl_steady *st = whirl_steady_alloc(&p);
  whirl_steady_goto(st, 100);
  whirl_rod *rod = whirl_steady_rod(st);
  const int n = whirl_rod_size(rod), bw = whirl_rod_bandwidth(rod);
  double *y = whirl_steady_state(st), *yp = calloc((size_t)n, sizeof *yp);
  double *r = malloc((size_t)n * sizeof *r), *r1 = malloc((size_t)n * sizeof *r1);
  double *g = malloc((size_t)n * sizeof *g), *x = malloc(((size_t)n + 1) * sizeof *x);
  whirl_band *jac = whirl_band_alloc(n, bw, bw);
  whirl_bordered *bd = whirl_bordered_alloc(n, bw, bw);
  const int reps = 300;
  double t0 = now();
  for (int k = 0; k < reps; k++) {
    whirl_rod_residual(rod, 100, y, yp, r);
    whirl_rod_jacobian(rod, 100, 200, y, yp, jac);
    whirl_band_factor(jac);
    whirl_band_solve(jac, r);
  }
  *speed = (now() - t0) / reps;
  t0 = now();
  for (int k = 0; k < reps; k++) {
    double dom;
    whirl_rod_residual(rod, 100, y, yp, r);
    whirl_rod_residual(rod, 101, y, yp, r1);
    whirl_rod_jacobian(rod, 100, 200, y, yp, bd->a);
    const double tz = whirl_rod_axial_torque(rod, 100, y, yp, bd->d, g, &dom);
    for (int i = 0; i < n; i++) {
      bd->c[i] = r1[i] - r[i];
      bd->d[i] += 200 * g[i];
      x[i] = -r[i];
    }
    bd->e = dom;
    x[n] = -tz;
    whirl_bordered_factor(bd);
    whirl_bordered_solve(bd, x);
  }
  *torque = (now() - t0) / reps;
  whirl_band_free(jac);
  whirl_bordered_free(bd);
  free(yp);
  free(r);
  free(r1);
  free(g);
  free(x);
  whirl_steady_free(st);
}

/* Whole IDA steps (residuals, Jacobians, factorisations, error tests) per
 * wall time: from the steady state at Sp = 90 to the one at Sp = 100 over
 * 1 tau, under the rate 100, and under the torque of the state at 100
 * (IDA with the bordered solver, whirl_torque_dae_run). */
static void ida_step_costs(double *speed, double *torque, long *ns, long *nt)
{
  whirl_rod_params p = params(100);
  whirl_steady *a = whirl_steady_alloc(&p), *b = whirl_steady_alloc(&p);
  whirl_steady_goto(a, 100);
  whirl_steady_goto(b, 90);
  whirl_rod *rod = whirl_steady_rod(b);
  const int n = whirl_rod_size(rod);
  double *yp = calloc((size_t)n, sizeof *yp), *y = malloc((size_t)n * sizeof *y);
  whirl_dyn_config c = {.sp = 100, .t_end = 1, .interval = 0.02, .rtol = 1e-6, .atol = 1e-9};
  whirl_dyn_stats s;
  memcpy(y, whirl_steady_state(b), (size_t)n * sizeof *y);
  double t0 = now();
  whirl_dyn_run(rod, &c, y, NULL, NULL, &s);
  *speed = (now() - t0) / (double)s.dae.steps;
  *ns = s.dae.steps;
  c.sp = whirl_rod_axial_torque(whirl_steady_rod(a), 100, whirl_steady_state(a), yp, NULL, NULL,
                                NULL);
  memcpy(y, whirl_steady_state(b), (size_t)n * sizeof *y);
  double om = 90, phi = 0;
  t0 = now();
  whirl_torque_dae_run(rod, &c, y, &om, &phi, NULL, NULL, &s);
  *torque = (now() - t0) / (double)s.dae.steps;
  *nt = s.dae.steps;
  free(yp);
  free(y);
  whirl_steady_free(a);
  whirl_steady_free(b);
}

int main(void)
{
  printf("bench\tcase\tvalue\tunit\n");
  printf("rod_steady_from_neighbour\tSp=100,psi=15,N=100\t%.3f\tms\n", 1e3 * steady_once(0, 5));
  printf("rod_steady_from_straight\tSp=100,psi=15,N=100\t%.3f\tms\n", 1e3 * steady_once(1, 5));
  printf("rod_sweep_100\tSp=0.1..1e4,N=100\t%.3f\ts\n", sweep(3));
  whirl_dyn_stats s;
  const double t = run_from_rest(100, 1000, 10, 1e-6, &s);
  printf("rod_run_from_rest\tSp=1000,N=100,steady 1e-6\t%.3f\ts\n", t);
  printf("rod_run_from_rest_steps\tSp=1000,N=100\t%ld\tsteps\n", s.dae.steps);
  printf("rod_run_from_rest_t_final\tSp=1000,N=100\t%.3f\ttau\n", s.t_final);
  /* cost per step against N: a fixed stretch of simulated time */
  const int ns[7] = {25, 50, 100, 200, 400, 800, 1600};
  double lx[7], ly[7];
  for (int k = 0; k < 7; k++) {
    const double w = run_from_rest(ns[k], 100, 0.05, 0, &s);
    const double per = w / (double)s.dae.steps;
    printf("rod_cost_per_step\tN=%d\t%.2f\tus\n", ns[k], 1e6 * per);
    lx[k] = log((double)ns[k]);
    ly[k] = log(per);
  }
  double mx = 0, my = 0, sxy = 0, sxx = 0;
  for (int k = 0; k < 7; k++) {
    mx += lx[k] / 7;
    my += ly[k] / 7;
  }
  for (int k = 0; k < 7; k++) {
    sxy += (lx[k] - mx) * (ly[k] - my);
    sxx += (lx[k] - mx) * (lx[k] - mx);
  }
  printf("rod_cost_per_step_exponent\tN=25..1600\t%.3f\t-\n", sxy / sxx);
  printf("rod_continuation\tSp=0.1..1e4,N=100\t%.3f\ts\n", continuation());
  double cs, ct;
  step_costs(&cs, &ct);
  printf("rod_newton_step_speed\tSp=100,N=100\t%.1f\tus\n", 1e6 * cs);
  printf("rod_newton_step_torque\tSp=100,N=100\t%.1f\tus\n", 1e6 * ct);
  printf("rod_torque_over_speed_step\tSp=100,N=100\t%.2f\t-\n", ct / cs);
  long ns_, nt_;
  ida_step_costs(&cs, &ct, &ns_, &nt_);
  printf("rod_ida_step_speed\tSp=90->100,N=100,%ld steps\t%.1f\tus\n", ns_, 1e6 * cs);
  printf("rod_ida_step_torque\tSp=90->100,N=100,%ld steps\t%.1f\tus\n", nt_, 1e6 * ct);
  printf("rod_ida_torque_over_speed_step\tSp=90->100,N=100\t%.2f\t-\n", ct / cs);
  twist = 1;
  printf("rod_twist_steady_from_neighbour\tSp=100,psi=15,N=100\t%.3f\tms\n", 1e3 * steady_once(0, 5));
  printf("rod_twist_sweep_100\tSp=0.1..1e4,N=100\t%.3f\ts\n", sweep(1));
  const double tt = run_from_rest(100, 1000, 10, 1e-6, &s);
  printf("rod_twist_continuation\tSp=0.1..1e4,N=100\t%.3f\ts\n", continuation());
  printf("rod_twist_run_from_rest\tSp=1000,N=100,steady 1e-6\t%.3f\ts\n", tt);
  return 0;
}
