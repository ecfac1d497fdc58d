/* vec.c: small operations on plain vectors of doubles (whirl/vec.h). */
#include "whirl/vec.h"

#include <math.h>

double whirl_vec_norm_inf(const double *v, int n)
{
  double m = 0;
  for (int i = 0; i < n; i++) {
    m = fmax(m, fabs(v[i]));
  }
  return m;
}
