/* test_accuracy.c: the segments chosen for a requested accuracy
 * (whirl/accuracy.h) and the honesty of the error estimates, against
 * references that are not whirl's rod on a finer grid alone:
 *   - small tilt: the linear model's closed form (whirl_linear_point), from
 *     which the rod differs by O(psi^2) relative;
 *   - large tilt and high Sp: the power balance, Tz Sp (the clamp's power)
 *     = the viscous dissipation, integrated here from the shapes alone;
 *   - the estimate from N = 25, 50, 100 against the actual error of its
 *     value, measured against the much finer 400/800/1600 extrapolation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "whirl/accuracy.h"
#include "whirl/error.h"
#include "whirl/linear.h"
#include "whirl/params.h"
#include "whirl/steady.h"

static double ratio;

static double get(const whirl_observables *o, int j)
{
  const double v[5] = {o->fz, o->tz, o->txy, o->delta, o->dtheta};
  return v[j];
}

static whirl_rod_params rod_params(double psi_deg, int twist)
{
  return (whirl_rod_params){100, twist, ratio, psi_deg * M_PI / 180, 0, 2.0 / 3.0,
                            (log(100.0) + 0.5) / 1e4};
}

/* psi = 0.1 deg: psi^2 = 3.0e-6, so the rod's O(psi^2) departure from the
 * linear model is far below REL = 1e-4 (measured: at most 4.6e-6 relative,
 * printed below); no twist: the linear model has none (with twist the spin
 * drag adds zeta Sp to Tz, O(1) against the bending torque ~ psi^2). */
TEST(small_tilt_against_the_linear_model)
{
  const double sp[3] = {3, 100, 1000}, rel = 1e-4;
  const whirl_rod_params p = rod_params(0.1, 0);
  whirl_observables best[3];
  double err[15];
  int n = 0;
  CHECK(whirl_accuracy_sweep(&p, sp, 3, rel, 25, 6400, best, err, &n, NULL, NULL, 0) ==
            WHIRL_OK,
        "%s", whirl_error_message());
  for (int i = 0; i < 3; i++) {
    whirl_observables lin;
    CHECK(whirl_linear_point(sp[i], p.psi, 0, ratio, &lin) == WHIRL_OK, "linear");
    for (int j = 0; j < 5; j++) {
      const double l = get(&lin, j), b = get(&best[i], j);
      const double scale = j == 4 ? fmax(fabs(l), WHIRL_ACCURACY_DTHETA_FLOOR) : fabs(l);
      printf("  Sp %g obs %d: N %d best %.10g linear %.10g actual %.2e estimated %.2e\n", sp[i],
             j, n, b, l, fabs(b - l) / scale, err[5 * i + j]);
      CHECK(err[5 * i + j] <= rel, "estimate %g above REL", err[5 * i + j]);
      /* REL for the discretisation, 3e-6 (psi^2) for the model difference */
      CHECK(fabs(b - l) <= (rel + 3e-6) * scale, "Sp %g obs %d: %g against linear %g", sp[i], j,
            b, l);
    }
  }
}

TEST(unreachable_accuracy_is_refused)
{
  const double sp[1] = {10};
  const whirl_rod_params p = rod_params(15, 1);
  whirl_observables best[1];
  double err[5];
  int n = 0;
  whirl_states *sts = NULL;
  const int st = whirl_accuracy_sweep(&p, sp, 1, 1e-12, 25, 200, best, err, &n, &sts, NULL, 0);
  CHECK(st == WHIRL_ENUMERIC, "status %d", st);
  CHECK(strstr(whirl_error_message(), "not met with N up to 200") != NULL, "%s",
        whirl_error_message());
  CHECK(sts == NULL, "no states on failure");
  whirl_error_clear();
}

/* Dissipation of the steady rotation from the positions alone: the rod
 * turns rigidly at Sp about z, v = Sp e_z x r; local drag (eta_perp = 1)
 * f = -[(1 - tt) + R tt] v, so the power the fluid takes is
 * D = int |v|^2 - (1 - R)(v.t)^2 ds, here by the trapezoid rule on the
 * nodes with tangents by differences (second order in ds). */
static double dissipation(const whirl_rod_params *p, whirl_steady *sd, double sp)
{
  const int n = p->segments;
  double *x = malloc(3 * (size_t)(n + 1) * sizeof *x);
  whirl_rod_positions(whirl_steady_rod(sd), whirl_steady_state(sd), x);
  double d = 0;
  for (int i = 0; i <= n; i++) {
    const int a = i > 0 ? i - 1 : 0, b = i < n ? i + 1 : n;
    double t[3], v[3] = {-sp * x[3 * i + 1], sp * x[3 * i], 0};
    for (int c = 0; c < 3; c++) {
      t[c] = x[3 * b + c] - x[3 * a + c];
    }
    if (i == 0 || i == n) { /* one-sided: second order with three nodes */
      const int s = i == 0 ? 1 : -1, k0 = i, k1 = i + s, k2 = i + 2 * s;
      for (int c = 0; c < 3; c++) {
        t[c] = s * (-3 * x[3 * k0 + c] + 4 * x[3 * k1 + c] - x[3 * k2 + c]);
      }
    }
    const double tn = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    const double vt = (v[0] * t[0] + v[1] * t[1] + v[2] * t[2]) / tn;
    const double w = (i == 0 || i == n) ? 0.5 : 1;
    d += w * (v[0] * v[0] + v[1] * v[1] - (1 - p->drag_ratio) * vt * vt) / n;
  }
  free(x);
  return d;
}

TEST(large_tilt_power_balance_and_honest_estimates)
{
  const double sp[3] = {10, 1e3, 1e5}, rel = 1e-3;
  const whirl_rod_params p = rod_params(75, 0);
  whirl_observables best[3];
  double err[15];
  int n = 0;
  CHECK(whirl_accuracy_sweep(&p, sp, 3, rel, 25, 6400, best, err, &n, NULL, NULL, 0) ==
            WHIRL_OK,
        "%s", whirl_error_message());
  /* the power balance at N/2 and N, extrapolated as the rod's values are */
  double dn[2][3];
  for (int k = 0; k < 2; k++) {
    whirl_rod_params q = p;
    q.segments = n / (2 - k);
    whirl_steady *sd = whirl_steady_alloc(&q);
    for (int i = 0; i < 3; i++) {
      CHECK(whirl_steady_goto(sd, sp[i]) == WHIRL_OK, "%s", whirl_error_message());
      dn[k][i] = dissipation(&q, sd, sp[i]);
    }
    whirl_steady_free(sd);
  }
  for (int i = 0; i < 3; i++) {
    const double d = dn[1][i] + (dn[1][i] - dn[0][i]) / 3;
    printf("  Sp %g: N %d Tz Sp %.10g dissipation %.10g (rel %.2e; err_Tz %.2e)\n", sp[i], n,
           best[i].tz * sp[i], d, fabs(best[i].tz * sp[i] / d - 1), err[5 * i + 1]);
    /* both sides carry at most REL (Tz by the estimate, the quadrature's
     * extrapolation its own O(ds^3)): 2 REL */
    CHECK_CLOSE(best[i].tz * sp[i], d, 2 * rel, 0);
  }
  /* the estimate from 25/50/100 against the actual error of its value,
   * the reference being the extrapolation from 400/800/1600 */
  whirl_observables o[6][2];
  const int ns[6] = {25, 50, 100, 400, 800, 1600};
  const double sp2[2] = {1e3, 1e5};
  for (int k = 0; k < 6; k++) {
    whirl_rod_params q = p;
    q.segments = ns[k];
    whirl_steady *sd = whirl_steady_alloc(&q);
    for (int i = 0; i < 2; i++) {
      CHECK(whirl_steady_goto(sd, sp2[i]) == WHIRL_OK, "N %d: %s", ns[k], whirl_error_message());
      whirl_steady_observables(sd, &o[k][i]);
    }
    whirl_steady_free(sd);
  }
  for (int i = 0; i < 2; i++) {
    whirl_observables b, ref;
    double e[5], eref[5];
    whirl_accuracy_estimate(&o[0][i], &o[1][i], &o[2][i], &b, e);
    whirl_accuracy_estimate(&o[3][i], &o[4][i], &o[5][i], &ref, eref);
    for (int j = 0; j < 5; j++) {
      const double r = get(&ref, j);
      const double scale = j == 4 ? fmax(fabs(r), WHIRL_ACCURACY_DTHETA_FLOOR) : fabs(r);
      const double actual = fabs(get(&b, j) - r) / scale;
      printf("  Sp %g obs %d: estimated %.2e actual %.2e (reference's own %.1e)\n", sp2[i], j,
             e[j], actual, eref[j]);
      /* honest: the actual error within the estimate (plus the reference's) */
      CHECK(actual <= e[j] + eref[j], "Sp %g obs %d: actual %g > estimated %g", sp2[i], j,
            actual, e[j]);
    }
  }
}

int main(void)
{
  ratio = whirl_drag_ratio_slender(100);
  RUN(small_tilt_against_the_linear_model);
  RUN(unreachable_accuracy_is_refused);
  RUN(large_tilt_power_balance_and_honest_estimates);
  return CHECK_DONE();
}
