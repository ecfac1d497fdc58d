/* problem.c: the options of the dimensionless problem and their checks. */
#include "cli/problem.h"

#include <math.h>
#include <stddef.h>

#include "whirl/params.h"

void cli_problem_init(cli_problem *pb, cli_opt opts[CLI_PROBLEM_NOPTS], const char *sp_default)
{
  *pb = (cli_problem){.psi_deg = 15, .slenderness = 100, .drag_ratio = 0, .eccentricity = 0};
  pb->sp = (cli_range){0.1, 1e4, 50, 3};
  opts[0] = (cli_opt){"--psi", "DEG", "deg", "15", "tilt of the clamped tangent from the axis",
                      OPT_DOUBLE, &pb->psi_deg, 0};
  opts[1] = (cli_opt){"--slenderness", "L_OVER_A", "-", "100",
                      "L/a; sets eta_par/eta_perp by slender-body drag", OPT_DOUBLE,
                      &pb->slenderness, 0};
  opts[2] = (cli_opt){"--drag-ratio", "R", "-", "from --slenderness",
                      "eta_par/eta_perp given directly", OPT_DOUBLE, &pb->drag_ratio, 0};
  opts[3] = (cli_opt){"--eccentricity", "E", "L", "0", "anchor's distance from the axis, delta_o/L",
                      OPT_DOUBLE, &pb->eccentricity, 0};
  opts[4] = (cli_opt){"--sp", "MIN:MAX:COUNT", "-", sp_default,
                      "Sperm numbers, COUNT log-spaced values from MIN to MAX", OPT_RANGE, &pb->sp,
                      0};
}

int cli_problem_check(const cli_spec *spec, cli_problem *pb)
{
  if (!(pb->psi_deg >= 0 && pb->psi_deg < 90)) {
    return cli_bad(spec, "--psi", "%g deg is outside [0, 90)", pb->psi_deg);
  }
  if (!(pb->eccentricity >= 0)) {
    return cli_bad(spec, "--eccentricity", "%g must be >= 0", pb->eccentricity);
  }
  pb->psi = pb->psi_deg * M_PI / 180;
  if (cli_find(spec, "--drag-ratio")->given) {
    if (!(pb->drag_ratio > 0)) {
      return cli_bad(spec, "--drag-ratio", "%g must be > 0", pb->drag_ratio);
    }
    pb->ratio = pb->drag_ratio;
  } else {
    pb->ratio = whirl_drag_ratio_slender(pb->slenderness);
    if (!(pb->ratio > 0)) {
      return cli_bad(spec, "--slenderness", "%g: slender-body drag needs L/a > e^(1/2) = 1.6487",
                     pb->slenderness);
    }
  }
  return 0;
}

int cli_problem_rod(const cli_spec *spec, const cli_problem *pb, int segments, int twist,
                    whirl_rod_params *rp)
{
  if (segments < 2 || segments > 100000) {
    return cli_bad(spec, "--segments", "%d: need 2 <= N <= 100000", segments);
  }
  if (!twist && pb->psi == 0 && pb->eccentricity == 0) {
    return cli_bad(spec, "--psi", "psi = 0 and E = 0 without twist: the filament does not move; "
                                  "give one, or keep the twist (the twirling state)");
  }
  const double g = log(pb->slenderness);
  *rp = (whirl_rod_params){segments,         twist, pb->ratio, pb->psi, pb->eccentricity,
                           2.0 / 3.0, (g + 0.5) / (pb->slenderness * pb->slenderness)};
  return 0;
}
