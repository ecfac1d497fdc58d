/* linear_point.c: a C program on the installed whirl library.  Prints Fz
 * (over kappa/L^2) of the linear model at one Sperm number, as
 * `whirl linear --sp SP --psi PSI --eccentricity E --slenderness L_OVER_A`
 * prints it (%.12g).
 *
 *   cc linear_point.c $(pkg-config --cflags --libs whirl) -o linear_point
 *   ./linear_point SP [PSI_DEG [E [L_OVER_A]]]     (defaults 15, 0, 100) */
#include <stdio.h>
#include <stdlib.h>

#include <whirl/error.h>
#include <whirl/linear.h>
#include <whirl/params.h>

int main(int argc, char **argv)
{
  if (argc < 2 || argc > 5) {
    fprintf(stderr, "usage: linear_point SP [PSI_DEG [E [L_OVER_A]]]\n");
    return 2;
  }
  const double sp = atof(argv[1]);
  const double psi_deg = argc > 2 ? atof(argv[2]) : 15;
  const double ecc = argc > 3 ? atof(argv[3]) : 0;
  const double slenderness = argc > 4 ? atof(argv[4]) : 100;
  const double ratio = whirl_drag_ratio_slender(slenderness);
  if (!(ratio > 0)) {
    fprintf(stderr, "linear_point: L/a = %g is too small for slender-body drag\n", slenderness);
    return 2;
  }
  whirl_observables o;
  /* psi in radians, as the whirl program converts its degrees (M_PI) */
  const double pi = 3.14159265358979323846;
  const int st = whirl_linear_point(sp, psi_deg * pi / 180, ecc, ratio, &o);
  if (st != WHIRL_OK) {
    fprintf(stderr, "linear_point: %s\n", whirl_error_message());
    return whirl_status_exit_code(st);
  }
  printf("%.12g\n", o.fz);
  return 0;
}
