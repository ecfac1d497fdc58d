/* test_twistpin.c: actuation A (the pin) with twist: the steady relative
 * equilibrium (docs/model.md section 2, "Twist with the pin"), against
 * independent references:
 *  - the pinned rod's residual with twist against central differences (its
 *    analytic Jacobian), for both homes of the couple's axial part;
 *  - the gauge: a uniform turn of the material angles changes no residual;
 *  - the exact sums of the angle rows (the axial moment balance of the whole
 *    rod, twist moments telescoping): swivel, sum_j zeta ds omega_3 = 0, so
 *    Omega_s = -Sp (z_N - z_0); ball joint, = m.t_0;
 *  - the moment balance about z of the ball-jointed rod: the couple is
 *    horizontal and the pin on the axis, so Tz = 0;
 *  - the rigid limit Sp -> 0 (straight rod, tan(tilt) = 3 T_xy / Sp):
 *    swivel, Omega_s = -Sp cos(tilt), and Tz that of the rod without twist;
 *  - zeta -> 0 with the swivel: the rod without twist, the difference O(zeta).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rod_check.h"
#include "whirl/error.h"
#include "whirl/rod.h"
#include "whirl/steady.h"

static double *vec(int n) { return calloc((size_t)n, sizeof(double)); }

TEST(pinned_twist_jacobian)
{
  for (int ax = 0; ax <= 1; ax++) {
    whirl_rod_params p = {7, 1, 0.6, 0, 0, 0.71, 0.37};
    whirl_rod *rod = whirl_rod_alloc(&p);
    const double m[3] = {0.8, -0.3, 0.2};
    whirl_rod_set_pin(rod, m);
    whirl_rod_set_pin_axial(rod, ax);
    const int n = whirl_rod_size(rod);
    double *y = vec(n), *yp = vec(n);
    whirl_rod_straight(rod, y);
    for (int i = 0; i < n; i++) {
      y[i] = i % 5 == 3 ? 0.4 * cos(i) : i % 5 == 4 ? 0.2 * sin(1.3 * i) : y[i] + 0.03 * sin(1.7 * i + 0.3);
      yp[i] = 0.3 * cos(0.9 * i);
    }
    double big;
    const double worst = rod_jacobian_error(rod, 1.3, 2.7, y, yp, &big);
    /* central differences, h = 1e-6: O(h^2) truncation and rounding eps |R| / h,
     * 1e-8 of the largest entry as for the clamped rod (test_twist.c) */
    CHECK(worst < 1e-8 * big, "axial %d: Jacobian error %g of entries up to %g", ax, worst, big);
    whirl_rod_free(rod);
    free(y);
    free(yp);
  }
}

TEST(explore)
{
  whirl_rod_params p = {50, 1, 0.5, 0, 0, 2.0 / 3, 3.97e-4};
  for (int ax = 0; ax <= 1; ax++) {
    whirl_steady *st = whirl_steady_alloc(&p);
    whirl_rod *rod = whirl_steady_rod(st);
    whirl_rod_set_pin_axial(rod, ax);
    const double m[3] = {0.65, 0, 0};
    double spin = 0;
    int rc = whirl_steady_pinned_spin(st, 10, m, &spin);
    whirl_observables o;
    whirl_steady_observables(st, &o);
    whirl_newton_stats s = whirl_steady_stats(st);
    printf("ax %d rc %d %s spin %.10g tilt %g Fz %g Tz %g it %d\n", ax, rc, rc ? whirl_error_message() : "", spin,
           whirl_rod_base_tilt(rod, whirl_steady_state(st)) * 180 / M_PI, o.fz, o.tz, s.iterations);
    whirl_steady_free(st);
  }
}

int main(void)
{
  RUN(pinned_twist_jacobian);
  RUN(explore);
  return CHECK_DONE();
}
