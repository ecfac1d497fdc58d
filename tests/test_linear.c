/* test_linear.c: the linear model against independent references.
 *
 * References used (none of them is the code under test):
 *  - adaptive quadrature (GSL QAG) of the drag integrals of docs/conventions.md over the
 *    computed shape, against the closed boundary formulas;
 *  - a shooting integration (GSL odeiv2, rk8pd) of W'''' = -i Sp W from the
 *    computed W''(0), W'''(0), which must land on the free-end conditions;
 *  - perturbation theory in Sp (small Sp) and the semi-infinite boundary
 *    layer (large Sp), derived by hand in docs/model.md, with prefactors;
 *  - a brute-force scan of Tz(Sp) for the folds.
 */
#include <complex.h>
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_odeiv2.h>

#include "check.h"
#include "whirl/error.h"
#include "whirl/linear.h"
#include "whirl/params.h"

static const double PSI = 0.2617993877991494; /* 15 degrees */
static double ratio;                          /* eta_par/eta_perp at L/a = 100 */

/* ---- quadrature of the docs/conventions.md integrals ---------------------------- */

typedef struct {
  const whirl_linear *lin;
  int which;
} quad_arg;

static double integrand(double s, void *p)
{
  const quad_arg *q = p;
  double complex w[4];
  whirl_linear_eval(q->lin, s, w);
  switch (q->which) {
  case 0: /* |W|^2 */
    return creal(w[0]) * creal(w[0]) + cimag(w[0]) * cimag(w[0]);
  case 1: /* Im(conj(W) W') */
    return creal(w[0]) * cimag(w[1]) - cimag(w[0]) * creal(w[1]);
  case 2: /* Re(s W) */
    return s * creal(w[0]);
  case 3: /* Im(s W) */
    return s * cimag(w[0]);
  default: /* d arg W / ds = Im(W'/W) */
    return cimag(w[1] / w[0]);
  }
}

static double quad(const whirl_linear *lin, int which)
{
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(2000);
  quad_arg q = {lin, which};
  gsl_function f = {integrand, &q};
  double r, err;
  /* breakpoints at the boundary layers, of width 1/lambda at either end */
  const double l = fmin(0.5, 1.0 / lin->lambda);
  double pts[6] = {0, l / 4, l, 1 - l, 1 - l / 4, 1};
  if (l < 0.5) {
    gsl_integration_qagp(&f, pts, 6, 0, 1e-12, 2000, ws, &r, &err);
  } else {
    gsl_integration_qag(&f, 0, 1, 0, 1e-13, 2000, GSL_INTEG_GAUSS61, ws, &r, &err);
  }
  gsl_integration_workspace_free(ws);
  return r;
}

/* Closed forms against quadrature from Sp = 1e-6 to 1e8, at E = 0 and
 * E = 0.04: agreement to 1e-10 relative (the quadrature is asked for 1e-12;
 * the closed forms are exact up to rounding). */
TEST(closed_forms_match_quadrature)
{
  const double eccs[2] = {0, 0.04};
  for (int e = 0; e < 2; e++) {
    for (int i = 0; i <= 28; i++) {
      const double sp = pow(10, -6 + 0.5 * i);
      whirl_linear lin;
      whirl_observables o;
      CHECK(whirl_linear_solve(&lin, sp, PSI, eccs[e]) == 0, "solve");
      whirl_linear_observables(&lin, ratio, &o);
      const double tz = sp * quad(&lin, 0);
      const double fz = (ratio - 1) * sp * quad(&lin, 1);
      const double txy = sp * hypot(quad(&lin, 2), quad(&lin, 3));
      CHECK_CLOSE(o.tz, tz, 1e-10, 0);
      CHECK_CLOSE(o.fz, fz, 1e-10, 0);
      CHECK_CLOSE(o.txy, txy, 1e-10, 0); /* moment balance: drag torque = kappa |u''(0)| */
      CHECK(isfinite(o.delta) && isfinite(o.dtheta), "finite at Sp = %g", sp);
    }
  }
}

/* The wrapping angle against the integral of d(arg W)/ds. */
TEST(dtheta_matches_phase_integral)
{
  const double eccs[2] = {0, 0.04};
  for (int e = 0; e < 2; e++) {
    for (int i = 0; i <= 28; i++) {
      const double sp = pow(10, -6 + 0.5 * i);
      whirl_linear lin;
      whirl_linear_solve(&lin, sp, PSI, eccs[e]);
      const double ref = quad(&lin, 4);
      /* quadrature to 1e-12 of an O(1..100) phase */
      CHECK_CLOSE(whirl_linear_dtheta(&lin), ref, 1e-9, 1e-12);
    }
  }
}

/* ---- the shape satisfies its boundary conditions and the ODE ---------- */

static int ode_rhs(double s, const double y[], double dy[], void *p)
{
  const double sp = *(const double *)p;
  (void)s;
  for (int k = 0; k < 3; k++) {
    dy[2 * k] = y[2 * k + 2];
    dy[2 * k + 1] = y[2 * k + 3];
  }
  /* W'''' = -i Sp W */
  dy[6] = sp * y[1];
  dy[7] = -sp * y[0];
  return GSL_SUCCESS;
}

TEST(boundary_conditions_and_shooting)
{
  const double sps[] = {1e-4, 0.013, 0.71, 1.0, 3.7, 41.3, 290.0, 1e4, 1e8};
  for (unsigned i = 0; i < sizeof sps / sizeof *sps; i++) {
    const double sp = sps[i];
    whirl_linear lin;
    double complex w0[4], w1[4];
    whirl_linear_solve(&lin, sp, PSI, 0.0437);
    whirl_linear_eval(&lin, 0, w0);
    whirl_linear_eval(&lin, 1, w1);
    const double l = fmax(1, lin.lambda);
    /* each condition relative to the scale psi lambda^(k-1) of its derivative */
    CHECK_CLOSE(creal(w0[0]), 0.0437, 1e-12, 1e-14);
    CHECK(cabs(w0[0] - 0.0437) < 1e-12, "W(0) at Sp %g", sp);
    CHECK(cabs(w0[1] - PSI) < 1e-12 * PSI, "W'(0) at Sp %g", sp);
    CHECK(cabs(w1[2]) < 1e-12 * PSI * l, "W''(1) = %g at Sp %g", cabs(w1[2]), sp);
    CHECK(cabs(w1[3]) < 1e-12 * PSI * l * l, "W'''(1) = %g at Sp %g", cabs(w1[3]), sp);
    if (sp > 300) {
      continue; /* shooting amplifies errors by exp(0.92 Sp^(1/4)) */
    }
    /* independent: integrate the ODE from s = 0 with the computed data */
    double y[8] = {creal(w0[0]), cimag(w0[0]), creal(w0[1]), cimag(w0[1]),
                   creal(lin.a[2]), cimag(lin.a[2]), creal(lin.a[3]), cimag(lin.a[3])};
    gsl_odeiv2_system sys = {ode_rhs, NULL, 8, (void *)&sp};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3,
                                                         1e-14, 1e-14);
    double s = 0;
    CHECK(gsl_odeiv2_driver_apply(d, &s, 1.0, y) == GSL_SUCCESS, "ode");
    gsl_odeiv2_driver_free(d);
    const double big = PSI * exp(0.93 * lin.lambda) * l * l;
    /* ODE tolerance 1e-14 times the growth of the unstable modes */
    CHECK(hypot(y[4], y[5]) < 1e-10 * big, "shot W''(1) = %g at Sp %g", hypot(y[4], y[5]), sp);
    CHECK(hypot(y[6], y[7]) < 1e-10 * big, "shot W'''(1) at Sp %g", sp);
    CHECK_CLOSE(y[0], creal(w1[0]), 1e-9, 1e-12 * big);
    CHECK_CLOSE(y[1], cimag(w1[0]), 1e-9, 1e-12 * big);
  }
}

/* ---- asymptotic laws with prefactors (docs/model.md derives them) ----- */

/* Small Sp: W = W0 + mu W1 + O(Sp^2), W0 = E + psi s.  Fz is even in omega
 * and Tz, Txy, dtheta odd, so the relative corrections are O(Sp^2):
 * at Sp = 1e-3 they are below 1e-5. */
TEST(small_sp_asymptotes)
{
  const double sp = 1e-3, r2 = 1e-5;
  whirl_observables o;
  whirl_linear_point(sp, PSI, 0, ratio, &o);
  CHECK_CLOSE(o.fz, (1 - ratio) * 7.0 / 360 * PSI * PSI * sp * sp, r2, 0);
  CHECK_CLOSE(o.tz, PSI * PSI * sp / 3, r2, 0);
  CHECK_CLOSE(o.txy, PSI * sp / 3, r2, 0);
  CHECK_CLOSE(o.dtheta, -11.0 / 120 * sp, r2, 0);
  CHECK_CLOSE(o.delta, PSI, r2, 0);
  /* with eccentricity E: Tz = Sp (E^2 + E psi + psi^2/3), Txy = Sp |E/2 + psi/3| */
  const double e = 0.0437;
  whirl_linear_point(sp, PSI, e, ratio, &o);
  CHECK_CLOSE(o.tz, sp * (e * e + e * PSI + PSI * PSI / 3), r2, 0);
  CHECK_CLOSE(o.txy, sp * (e / 2 + PSI / 3), r2, 0);
  CHECK_CLOSE(o.delta, e + PSI, r2, 0);
  /* the laws themselves: Fz ~ Sp^2, Tz ~ Sp as exponents between two Sp */
  whirl_observables a, b;
  whirl_linear_point(1e-4, PSI, 0, ratio, &a);
  whirl_linear_point(1e-3, PSI, 0, ratio, &b);
  CHECK_CLOSE(log10(b.fz / a.fz), 2.0, 1e-6, 0);
  CHECK_CLOSE(log10(b.tz / a.tz), 1.0, 1e-6, 0);
  CHECK_CLOSE(log10(b.dtheta / a.dtheta), 1.0, 1e-6, 0);
}

/* Large Sp: the boundary layer of the semi-infinite rod, W = c (e^{-q1 s} -
 * e^{-q4 s}), gives W''(0) = -psi (q1 + q4), W'''(0) = psi (q1^2 + q1 q4 +
 * q4^2); the free end only adds terms of order exp(-0.38 Sp^(1/4)), 1e-17
 * at Sp = 1e8 and 6e-6 at Sp = 1e6. */
TEST(large_sp_asymptotes)
{
  const double sps[2] = {1e6, 1e8}, tol[2] = {1e-4, 1e-11};
  for (int i = 0; i < 2; i++) {
    const double sp = sps[i], l = pow(sp, 0.25);
    whirl_observables o;
    whirl_linear_point(sp, PSI, 0, ratio, &o);
    CHECK_CLOSE(o.fz, (1 - ratio) * (1 - M_SQRT1_2) * PSI * PSI * l * l, tol[i], 0);
    CHECK_CLOSE(o.tz, M_SQRT2 * sin(M_PI / 8) * PSI * PSI * l, tol[i], 0);
    CHECK_CLOSE(o.txy, M_SQRT2 * PSI * l, tol[i], 0);
    /* Wrapping: arg c1 = 3 pi/8 from the layer, -Im(q1) = -sin(3pi/8) lambda
     * along the rod, and arg G from the end layer, G = 1 + c2/A + c3/A. */
    double complex r[4];
    for (int j = 0; j < 4; j++) {
      r[j] = cexp(CMPLX(0, (j + 1) * M_PI / 2 - M_PI / 8));
    }
    const double complex g = 1 - (r[0] * r[0] / (r[1] * r[1])) * (r[2] - r[0]) / (r[2] - r[1]) -
                             (r[0] * r[0] / (r[2] * r[2])) * (r[0] - r[1]) / (r[2] - r[1]);
    const double dth = -sin(3 * M_PI / 8) * l + 3 * M_PI / 8 + carg(g);
    CHECK_CLOSE(o.dtheta, dth, tol[i], 0);
    CHECK(o.delta > 0 && o.delta < 1e-6, "delta decays: %g", o.delta);
  }
  whirl_observables a, b;
  whirl_linear_point(1e7, PSI, 0, ratio, &a);
  whirl_linear_point(1e8, PSI, 0, ratio, &b);
  CHECK_CLOSE(log10(b.fz / a.fz), 0.5, 1e-8, 0);
  CHECK_CLOSE(log10(b.tz / a.tz), 0.25, 1e-8, 0);
  CHECK_CLOSE(log10(b.txy / a.txy), 0.25, 1e-8, 0);
}

/* Nothing overflows or turns NaN, far beyond the documented range. */
TEST(extreme_sp_finite)
{
  const double sps[] = {1e-12, 1e-6, 1e8, 1e10, 1e12};
  for (unsigned i = 0; i < sizeof sps / sizeof *sps; i++) {
    whirl_observables o;
    CHECK(whirl_linear_point(sps[i], PSI, 0.04, ratio, &o) == 0, "solve");
    CHECK(isfinite(o.fz) && isfinite(o.tz) && isfinite(o.txy) && isfinite(o.delta) &&
              isfinite(o.dtheta),
          "Sp %g: %g %g %g %g %g", sps[i], o.fz, o.tz, o.txy, o.delta, o.dtheta);
    CHECK(o.fz > 0 && o.tz > 0 && o.txy > 0 && o.dtheta < 0, "signs at Sp %g", sps[i]);
  }
  whirl_linear lin;
  CHECK(whirl_linear_solve(&lin, 0, PSI, 0) != 0, "Sp = 0 refused");
  CHECK(whirl_linear_solve(&lin, NAN, PSI, 0) != 0, "NaN refused");
  CHECK(whirl_linear_solve(&lin, 1, -0.1, 0) != 0, "psi < 0 refused");
}

/* Far beyond Sp ~ 1e13 (issue 9, defect 10: dtheta was NaN from Sp ~ 1e14).
 * Reference: the clamped semi-infinite Machin problem, W'''' = -i Sp W on
 * s > 0, W(0) = E, W'(0) = psi, W bounded: W = A e^{-q_0 s} + B e^{-q_3 s},
 * q_n = lambda rho_n, rho_0 = e^{3 i pi/8}, rho_3 = e^{-i pi/8} (the two roots
 * of rho^4 = -i with Re > 0).  Then (rho_0 + rho_3 = sqrt2 e^{i pi/8},
 * rho_0 rho_3 = rho_0^2 + rho_0 rho_3 + rho_3^2 = e^{i pi/4})
 *   W''(0)  = -psi lambda sqrt2 e^{i pi/8} - E lambda^2 e^{i pi/4},
 *   W'''(0) =  psi lambda^2 e^{i pi/4} + E lambda^3 sqrt2 e^{3 i pi/8},
 * so for E = 0: Fz = (1 - r)(1 - 1/sqrt2) psi^2 Sp^(1/2),
 * Tz = sqrt2 sin(pi/8) psi^2 Sp^(1/4), Txy = sqrt2 psi Sp^(1/4).  The free end
 * adds terms e^{-lambda sin(pi/8)} relative (< 1e-400 here).  The end
 * deflection is |W(1)| = |A e^{-q_0}| |G|, with G the end-layer factor of
 * large_sp_asymptotes (|G| = 2 sqrt2), i.e. below 1e-500: zero in doubles
 * from Sp ~ 1.4e13.  The wrapping angle: arg(A/E) (E > 0; 3 pi/8 for E = 0)
 * from the clamp layer, -lambda cos(pi/8) along the rod, arg G from the end
 * layer.  Tolerance: rounding of lambda cos(pi/8) and of the 2x2 solve,
 * a few eps relative (1e-12). */
TEST(huge_sp_asymptotes)
{
  const double sps[] = {1e12, 1e13, 1e14, 1e15, 1e20, 1e40, 1e100, 1e300};
  const double eccs[] = {0, 0.04, 0.3}, psis[] = {PSI, 1.5};
  double complex r[4];
  for (int j = 0; j < 4; j++) {
    r[j] = cexp(CMPLX(0, (j + 1) * M_PI / 2 - M_PI / 8));
  }
  const double complex g = 1 - (r[0] * r[0] / (r[1] * r[1])) * (r[2] - r[0]) / (r[2] - r[1]) -
                           (r[0] * r[0] / (r[2] * r[2])) * (r[0] - r[1]) / (r[2] - r[1]);
  for (unsigned i = 0; i < sizeof sps / sizeof *sps; i++) {
    for (unsigned k = 0; k < 3; k++) {
      for (unsigned m = 0; m < 2; m++) {
        const double sp = sps[i], e = eccs[k], psi = psis[m], l = pow(sp, 0.25);
        const double complex w2 = -psi * l * M_SQRT2 * cexp(CMPLX(0, M_PI / 8)) -
                                  e * l * l * cexp(CMPLX(0, M_PI / 4));
        const double complex w3 = psi * l * l * cexp(CMPLX(0, M_PI / 4)) +
                                  e * l * l * l * M_SQRT2 * cexp(CMPLX(0, 3 * M_PI / 8));
        /* A from A + B = E, q_0 A + q_3 B = -psi (Cramer) */
        const double complex a = (-psi / l - r[3] * e) / (r[0] - r[3]);
        const double near = e > 0 ? carg(a / e) : 3 * M_PI / 8;
        whirl_observables o;
        CHECK(whirl_linear_point(sp, psi, e, ratio, &o) == 0, "solve");
        CHECK_CLOSE(o.txy, cabs(w2), 1e-12, 0);
        CHECK_CLOSE(o.tz, e * cimag(w3) - psi * cimag(w2), 1e-12, 0);
        CHECK_CLOSE(o.fz, (1 - ratio) * (0.5 * cabs(w2) * cabs(w2) - psi * creal(w3)), 1e-12, 0);
        CHECK_CLOSE(o.dtheta, near - cos(M_PI / 8) * l + carg(g), 1e-12, 0);
        /* |W(1)| = |A| |G| e^{-lambda sin(pi/8)}: 3e-170 at 1e12, 0 from 1e14 */
        const double delta = exp(log(cabs(a) * cabs(g)) - sin(M_PI / 8) * l);
        CHECK(delta > 1e-300 ? fabs(o.delta - delta) <= 1e-10 * delta : o.delta <= 1e-300,
              "Sp %g E %g: delta %g, expected %g", sp, e, o.delta, delta);
      }
    }
  }
  /* the scalings the issue quotes, E = 0: Fz ~ Sp^(1/2), Tz ~ Sp^(1/4) */
  whirl_observables a, b;
  whirl_linear_point(1e20, PSI, 0, ratio, &a);
  whirl_linear_point(1e24, PSI, 0, ratio, &b);
  CHECK_CLOSE(log10(b.fz / a.fz), 2, 1e-12, 0);
  CHECK_CLOSE(log10(b.tz / a.tz), 1, 1e-12, 0);
  /* and dtheta ~ -cos(pi/8) Sp^(1/4) (plus the constant of the two layers) */
  CHECK_CLOSE((b.dtheta - a.dtheta) / (pow(1e24, 0.25) - pow(1e20, 0.25)), -cos(M_PI / 8), 1e-12,
              0);
}

/* The shape with the far amplitudes scaled (lambda >= 256): finite at every
 * s, and the free-end conditions W''(1) = W'''(1) = 0 hold relative to the
 * size of the terms, |W(1)| lambda^2 and lambda^3 (Sp = 1e13: W(1) ~ 1e-299,
 * where the unscaled far amplitudes are at the edge of underflow).  The
 * sums cancel terms of that size: 1e-12 allows a few thousand eps. */
TEST(huge_sp_shape)
{
  const double sps[] = {1e10, 1e13};
  for (unsigned i = 0; i < 2; i++) {
    whirl_linear lin;
    CHECK(whirl_linear_solve(&lin, sps[i], PSI, 0.04) == 0, "solve");
    const double l = lin.lambda;
    double complex w[4];
    whirl_linear_eval(&lin, 1, w);
    const double size = cabs(w[0]);
    CHECK(size > 0 && isfinite(size), "W(1) = %g", size);
    CHECK(cabs(w[2]) <= 1e-12 * size * l * l, "Sp %g: |W''(1)| = %g vs |W(1)| lambda^2 = %g",
          sps[i], cabs(w[2]), size * l * l);
    CHECK(cabs(w[3]) <= 1e-12 * size * l * l * l, "Sp %g: |W'''(1)| = %g", sps[i], cabs(w[3]));
    CHECK_CLOSE(size, cabs(lin.w1), 1e-12, 0);
  }
  const double big[] = {1e14, 1e20, 1e300};
  for (unsigned i = 0; i < 3; i++) {
    whirl_linear lin;
    CHECK(whirl_linear_solve(&lin, big[i], 1.5, 0.3) == 0, "solve");
    int bad = 0;
    for (int j = 0; j <= 1000; j++) {
      double complex w[4];
      whirl_linear_eval(&lin, j / 1000.0, w);
      for (int k = 0; k < 4; k++) {
        bad += !(isfinite(creal(w[k])) && isfinite(cimag(w[k])));
      }
    }
    CHECK(bad == 0, "Sp %g: %d non-finite values along the rod", big[i], bad);
  }
}

/* Either side of the switch to the asymptotic far end (lambda = 256) two
 * different methods meet: the sampled winding and the closed form of the
 * wrapping angle; the block solve's W(1) and the far-end relation. */
TEST(asymptotic_switch_seamless)
{
  const double sw = pow(WHIRL_LINEAR_ASYM_LAMBDA, 4);
  const double eccs[] = {0, 0.04};
  for (int k = 0; k < 2; k++) {
    whirl_linear a, b;
    whirl_linear_solve(&a, sw * (1 - 1e-12), PSI, eccs[k]);
    whirl_linear_solve(&b, sw, PSI, eccs[k]);
    CHECK(!a.far_scaled && b.far_scaled, "the switch is at lambda = 256");
    /* 1e-10: the angle is -240 rad, its rounding ~1e-13, and Sp moved by 1e-12 */
    CHECK_CLOSE(whirl_linear_dtheta(&a), whirl_linear_dtheta(&b), 1e-10, 0);
    /* e^{-0.54 lambda} = 1e-60 neglected: agreement to rounding, 1e-10 */
    CHECK_CLOSE(cabs(a.w1), cabs(b.w1), 1e-10, 0);
  }
}

/* The two representations meet at Sp = 1 without a seam. */
TEST(series_meets_exponentials)
{
  whirl_linear a, b;
  whirl_linear_solve(&a, 1.0, PSI, 0.02);
  whirl_linear_solve(&b, 1.0 + 1e-13, PSI, 0.02);
  CHECK(a.series && !b.series, "the switch is at Sp = 1");
  for (int k = 2; k < 4; k++) {
    CHECK(cabs(a.a[k] - b.a[k]) < 1e-12 * cabs(a.a[k]), "a%d: %g vs %g", k, creal(a.a[k]),
          creal(b.a[k]));
  }
  CHECK(cabs(a.w1 - b.w1) < 1e-12 * cabs(a.w1), "W(1)");
  CHECK_CLOSE(whirl_linear_dtz_dsp(&a), whirl_linear_dtz_dsp(&b), 1e-10, 0);
}

/* The analytic dTz/dSp against a centred difference (error O(h^2) = 1e-10). */
TEST(dtz_derivative)
{
  const double sps[] = {0.03, 0.9, 2.5, 17.0, 140.0, 3e3, 1e6};
  for (unsigned i = 0; i < sizeof sps / sizeof *sps; i++) {
    const double sp = sps[i], h = 1e-5 * sp;
    whirl_linear lin;
    whirl_observables p, m;
    whirl_linear_solve(&lin, sp, PSI, 0.03);
    whirl_linear_point(sp + h, PSI, 0.03, ratio, &p);
    whirl_linear_point(sp - h, PSI, 0.03, ratio, &m);
    CHECK_CLOSE(whirl_linear_dtz_dsp(&lin), (p.tz - m.tz) / (2 * h), 1e-7, 0);
  }
}

/* ---- folds --------------------------------------------------------------- */

/* Brute force: Tz on a fine log grid, a parabola through each discrete
 * extremum.  Grid step 2e-4 in ln Sp; the vertex is then good to ~1e-8. */
static int scan_folds(double psi, double ecc, double *sp_out, int cap)
{
  const int n = 50000;
  const double x0 = log(1.0), x1 = log(1e4), h = (x1 - x0) / n;
  double t[3] = {0, 0, 0};
  int found = 0;
  for (int i = 0; i <= n; i++) {
    whirl_observables o;
    whirl_linear_point(exp(x0 + i * h), psi, ecc, ratio, &o);
    t[0] = t[1];
    t[1] = t[2];
    t[2] = o.tz;
    if (i >= 2 && (t[1] - t[0]) * (t[2] - t[1]) < 0 && found < cap) {
      const double off = 0.5 * (t[0] - t[2]) / (t[0] - 2 * t[1] + t[2]);
      sp_out[found++] = exp(x0 + (i - 1 + off) * h);
    }
  }
  return found;
}

TEST(folds_match_brute_force)
{
  const double eccs[3] = {0, 0.04, 0.1};
  for (int e = 0; e < 3; e++) {
    whirl_observables f[4];
    double ref[4];
    int n;
    CHECK(whirl_linear_folds(PSI, eccs[e], ratio, 1.0, 1e4, f, 4, &n) == 0, "folds");
    const int nref = scan_folds(PSI, eccs[e], ref, 4);
    CHECK(n == nref, "E = %g: %d folds, scan finds %d", eccs[e], n, nref);
    for (int i = 0; i < n && i < nref; i++) {
      CHECK_CLOSE(f[i].sp, ref[i], 1e-6, 0);
    }
  }
  /* for E = 0, two folds: a maximum of Tz, then a minimum */
  whirl_observables f[4];
  int n;
  whirl_linear_folds(PSI, 0, ratio, 0.1, 1e4, f, 4, &n);
  CHECK(n == 2, "two folds at E = 0, got %d", n);
  if (n == 2) {
    CHECK(f[0].tz > f[1].tz && f[0].fz < f[1].fz, "upper fold then lower fold");
  }
}

/* The cusp: two folds just below E_c, none just above. */
TEST(cusp_eccentricity)
{
  double ec, spc;
  whirl_observables f[4];
  int n;
  CHECK(whirl_linear_cusp(PSI, ratio, &ec, &spc) == 0, "cusp: %s", "");
  CHECK(ec > 0.01 && ec < 1, "E_c = %g", ec);
  whirl_linear_folds(PSI, ec * 0.99, ratio, 0.1, 1e4, f, 4, &n);
  CHECK(n == 2, "2 folds below the cusp, got %d", n);
  whirl_linear_folds(PSI, ec * 1.01, ratio, 0.1, 1e4, f, 4, &n);
  CHECK(n == 0, "no folds above the cusp, got %d", n);
  /* E_c scales with psi in the linear model: W is linear in (E, psi) */
  double ec2, spc2;
  whirl_linear_cusp(PSI / 2, ratio, &ec2, &spc2);
  CHECK_CLOSE(ec2, ec / 2, 1e-8, 0);
  CHECK_CLOSE(spc2, spc, 1e-5, 0);
}

/* psi = 0: no cusp, a bad argument (WHIRL_EINVAL: exit 2 at the CLI), not
 * a search that found nothing (was WHIRL_ENOTFOUND, exit 1).  At psi = 0
 * and E > 0 the answer is "no fold": Tz = E^2 b(Sp), b increasing (the
 * folds depend on E/psi alone, which is infinite here; E_c = 0.319 psi).
 * Tz's increase is checked point by point, apart from the fold search. */
TEST(psi_zero_folds_and_cusp)
{
  double ec = -1, spc = -1;
  whirl_observables f[4];
  int n = -1;
  CHECK(whirl_linear_cusp(0, ratio, &ec, &spc) == WHIRL_EINVAL, "cusp at psi 0: %s",
        whirl_error_message());
  whirl_error_clear();
  CHECK(whirl_linear_folds(0, 0.2, ratio, 1e-3, 1e8, f, 4, &n) == 0 && n == 0,
        "folds at psi 0, E 0.2: %d", n);
  double prev = -1;
  int up = 1;
  for (int i = 0; i <= 110; i++) {
    whirl_observables o;
    whirl_linear_point(pow(10, -3 + i / 10.0), 0, 0.2, ratio, &o);
    whirl_observables o2;
    whirl_linear_point(pow(10, -3 + i / 10.0), 0, 0.4, ratio, &o2);
    /* Tz quadratic in E: x4 when E doubles, to rounding (1e-12) */
    CHECK_CLOSE(o2.tz, 4 * o.tz, 1e-12, 0);
    up = up && o.tz > prev;
    prev = o.tz;
  }
  CHECK(up, "Tz(Sp) at psi 0 is increasing (no fold)");
}

int main(void)
{
  gsl_set_error_handler_off();
  ratio = whirl_drag_ratio_slender(100);
  RUN(closed_forms_match_quadrature);
  RUN(dtheta_matches_phase_integral);
  RUN(boundary_conditions_and_shooting);
  RUN(small_sp_asymptotes);
  RUN(large_sp_asymptotes);
  RUN(extreme_sp_finite);
  RUN(huge_sp_asymptotes);
  RUN(huge_sp_shape);
  RUN(asymptotic_switch_seamless);
  RUN(series_meets_exponentials);
  RUN(dtz_derivative);
  RUN(folds_match_brute_force);
  RUN(cusp_eccentricity);
  RUN(psi_zero_folds_and_cusp);
  return CHECK_DONE();
}
