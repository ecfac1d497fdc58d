/* whirl/vec.h: small operations on plain vectors of doubles. */
#ifndef WHIRL_VEC_H
#define WHIRL_VEC_H

/* max_i |v_i| over v[0..n-1] (0 for n <= 0; a NaN entry is passed over, as
 * fmax does). */
double whirl_vec_norm_inf(const double *v, int n);

#endif
