/* cmd_steady.c: whirl steady — steady rotating states of the nonlinear rod.
 *
 *   whirl steady --psi DEG --slenderness L_OVER_A [--drag-ratio R]
 *                --eccentricity E --sp MIN:MAX:COUNT --segments N [--no-twist]
 *
 * With twist (the default) the twist stiffness is kappa/(1 + nu), nu = 1/2,
 * and the spin drag zeta_r/(eta_perp L^2) = (a/L)^2 (ln(L/a) + 1/2).
 *
 * Prints the columns of `whirl linear` for the rod's steady states, walking
 * Sp upward and starting each Newton solve from the last state. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/commands.h"
#include "cli/problem.h"
#include "whirl/stability.h"
#include "whirl/error.h"
#include "whirl/linear.h"
#include "whirl/steady.h"
#include "whirl/tsv.h"

static void print_stats(const whirl_steady *sd)
{
  whirl_newton_stats s = whirl_steady_stats(sd);
  fprintf(stderr, "newton_iterations=%d\njacobians=%d\nresidual_evals=%d\n", s.iterations,
          s.jacobian_evals, s.residual_evals);
}

/* Actuation A: the pinned rod under the couple T_xy e_x (rotating frame),
 * either T_xy = the linear model's amplitude for the tilt psi at each Sp,
 * or the amplitudes of *txy at one Sp.  Each state comes from the rod at
 * rest along z by the homotopy of whirl_steady_pinned; then its stability
 * under the prescribed couple (whirl_stability_rate). */
static int steady_a(const whirl_rod_params *rp, const cli_problem *pb, const cli_range *txy)
{
  whirl_steady *sd = whirl_steady_alloc(rp);
  if (sd == NULL) {
    fprintf(stderr, "whirl steady: cannot allocate the rod (N = %d)\n", rp->segments);
    return 1;
  }
  whirl_tsv_observables_header(stdout, "tilt_deg\tTxy_applied\tgrowth\tfrequency\tstable");
  const int count = txy ? txy->count : pb->sp.count;
  for (int i = 0; i < count; i++) {
    const double sp = txy ? pb->sp.min : cli_range_value(&pb->sp, i);
    double amp;
    if (txy) {
      amp = cli_range_value(txy, i);
    } else {
      whirl_observables lo;
      whirl_linear_point(sp, pb->psi, pb->eccentricity, pb->ratio, &lo);
      amp = lo.txy;
    }
    const double m[3] = {amp, 0, 0};
    whirl_rod *rod = whirl_steady_rod(sd);
    if (whirl_steady_pinned(sd, sp, m) != WHIRL_OK) {
      fflush(stdout);
      fprintf(stderr, "whirl steady: %s\n", whirl_error_message());
      whirl_steady_free(sd);
      return 1;
    }
    whirl_observables o;
    whirl_steady_observables(sd, &o);
    double extra[5] = {whirl_rod_base_tilt(rod, whirl_steady_state(sd)) * 180 / M_PI, amp, 0, 0, 0};
    const int stable = whirl_stability_rate(rod, sp, whirl_steady_state(sd), &extra[2], &extra[3]);
    if (stable < 0) {
      fflush(stdout);
      fprintf(stderr, "whirl steady: the stability at Sp = %g could not be computed\n", sp);
      whirl_steady_free(sd);
      return 1;
    }
    extra[4] = stable;
    whirl_tsv_observables_row(stdout, &o, extra, 5);
  }
  print_stats(sd);
  whirl_steady_free(sd);
  return 0;
}

int whirl_cmd_steady(int argc, char **argv)
{
  cli_problem pb;
  int segments = 100, no_twist = 0;
  const char *actuation = "speed";
  cli_range txy = {0, 0, 0, 0};
  cli_opt opts[CLI_PROBLEM_NOPTS + 4];
  cli_problem_init(&pb, opts, "0.1:1e4:50");
  cli_problem_rod_opts(opts + CLI_PROBLEM_NOPTS, &segments, &no_twist);
  opts[CLI_PROBLEM_NOPTS + 2] =
      (cli_opt){"--actuation", "speed|A", "-", "speed",
                "A: a pin driven by two transverse torques, of the amplitude Txy the linear model "
                "needs for --psi (prints the resulting tilt, and the growth rate of the "
                "precession the pin lets loose: stable = 0 when it grows, 1 when it decays, 2 "
                "when |growth| is below the rounding level 20 eps N^4)",
                OPT_STRING, &actuation, 0};
  opts[CLI_PROBLEM_NOPTS + 3] =
      (cli_opt){"--txy", "MIN:MAX:COUNT", "-", "",
                "with --actuation A: sweep the amplitude T_xy (over kappa/L, log-spaced) at one "
                "--sp instead of matching --psi",
                OPT_RANGE, &txy, 0};
  cli_spec spec = {"steady", "whirl steady [options]",
                   "Steady rotating states of the geometrically exact rod (Newton's method in the\n"
                   "frame turning with the clamp).  Prints Sp, Fz, Tz, Txy, delta, dtheta as TSV,\n"
                   "normalised as in docs/conventions.md, walking Sp upward.",
                   opts, CLI_PROBLEM_NOPTS + 4, 0, 0, {0}};
  int st = cli_problem_parse(&spec, &pb, argc, argv);
  if (st >= 0) {
    return st;
  }
  whirl_rod_params rp;
  if ((st = cli_problem_rod(&spec, &pb, segments, !no_twist, &rp)) != 0) {
    return st;
  }
  const int act_a = strcmp(actuation, "A") == 0;
  if (!act_a && strcmp(actuation, "speed") != 0) {
    return cli_bad(&spec, "--actuation", "'%s': speed or A", actuation);
  }
  if (act_a && !no_twist) {
    return cli_bad(&spec, "--actuation", "A needs --no-twist (the pin has no twist yet)");
  }
  if (txy.parts > 0 && !act_a) {
    return cli_bad(&spec, "--txy", "needs --actuation A");
  }
  if (txy.parts > 0 && (pb.sp.parts != 1 || !(txy.min > 0))) {
    return cli_bad(&spec, "--txy", "needs one --sp value and amplitudes > 0");
  }
  if (act_a) {
    rp.psi = 0; /* the pinned rod at rest stands along z */
    return steady_a(&rp, &pb, txy.parts > 0 ? &txy : NULL);
  }
  whirl_steady *sd = whirl_steady_alloc(&rp);
  if (sd == NULL) {
    fprintf(stderr, "whirl steady: cannot allocate the rod (N = %d)\n", segments);
    return 1;
  }
  whirl_tsv_observables_header(stdout, NULL);
  for (int i = 0; i < pb.sp.count; i++) {
    whirl_observables o;
    if ((st = whirl_steady_goto(sd, cli_range_value(&pb.sp, i))) != WHIRL_OK) {
      fflush(stdout);
      fprintf(stderr, "whirl steady: %s\n", whirl_error_message());
      whirl_steady_free(sd);
      return 1;
    }
    whirl_steady_observables(sd, &o);
    whirl_tsv_observables_row(stdout, &o, NULL, 0);
  }
  print_stats(sd);
  whirl_steady_free(sd);
  return 0;
}
