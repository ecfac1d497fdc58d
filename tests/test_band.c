/* test_band.c: whirl's banded LU (whirl_band_factor / whirl_band_solve)
 * against LAPACK's dgbtrf / dgbtrs, and against the matrix itself.
 *
 * References: LAPACK (LAPACKE_dgbtrf, LAPACKE_dgbtrs: not the code under
 * test), the product A x by whirl_band_mult (the unfactored matrix), and
 * hand-made singular matrices whose first zero pivot is known.  whirl's
 * factorisation and solve do LAPACK's operations in LAPACK's order (band.c),
 * so factors and pivots must agree to the bit: any difference, however small,
 * means a different algorithm, and is a failure (the same for the
 * solutions against dgbtrs's).  Cases: the rod's
 * bandwidths (10, 14: the specialised paths) and others (the generic one),
 * random entries (pivoting as it comes), a tiny diagonal (pivoting in
 * every column), the rod's saddle-point pattern (zero diagonal in the
 * constraint rows), garbage in the fill-in rows, n smaller than the band,
 * and singular matrices (LAPACK's info: the first zero pivot). */
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "check.h"
#include "whirl/band.h"
#include "whirl/error.h"

static uint64_t rng = 88172645463325252ULL;

static double urand(void) /* uniform in (-1, 1), xorshift64 */
{
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return 2.0 * ((double)(rng >> 11) / 9007199254740992.0) - 1.0;
}

enum { RANDOM, SMALL_DIAG, SADDLE };

/* Fill the band of m (entries (i, j) with -kl <= i - j <= ku) by kind; the
 * fill-in rows above the band get NaN (dgbtrf must not read them before
 * zeroing them). */
static void fill(whirl_band *m, int kind)
{
  for (long k = 0; k < (long)m->ldab * m->n; k++) {
    m->ab[k] = NAN;
  }
  for (int j = 0; j < m->n; j++) {
    for (int i = j - m->ku; i <= j + m->kl; i++) {
      if (i < 0 || i >= m->n) {
        continue;
      }
      double v = urand();
      if (i == j && kind == SMALL_DIAG) {
        v *= 1e-8;
      }
      if (kind == SADDLE && i % 4 == 3 && j % 4 == 3) {
        v = 0; /* a constraint row does not contain its own multiplier */
      }
      *whirl_band_at(m, i, j) = v;
    }
  }
}

static whirl_band *copy(const whirl_band *m)
{
  whirl_band *c = whirl_band_alloc(m->n, m->kl, m->ku);
  memcpy(c->ab, m->ab, (size_t)m->ldab * (size_t)m->n * sizeof *m->ab);
  return c;
}

/* 1 if the factors of a (whirl) and b (LAPACK) are bit for bit the same,
 * in the rows dgbtrf defines (all of ab once the fill-in is zeroed). */
static int same_factors(const whirl_band *a, const whirl_band *b)
{
  return memcmp(a->ipiv, b->ipiv, (size_t)a->n * sizeof *a->ipiv) == 0 &&
         memcmp(a->ab, b->ab, (size_t)a->ldab * (size_t)a->n * sizeof *a->ab) == 0;
}

/* Factor and solve one matrix both ways; returns the pivot count
 * (ipiv[j] != j + 1), so that the caller can check pivoting happened. */
static int compare(int n, int kl, int ku, int kind)
{
  whirl_band *m = whirl_band_alloc(n, kl, ku);
  whirl_band_set_equilibrate(m, 0); /* the kernel against dgbtrf on the same matrix */
  fill(m, kind);
  whirl_band *orig = copy(m), *ref = copy(m);
  double *b = malloc((size_t)n * sizeof *b), *x = malloc((size_t)n * sizeof *x);
  double *xr = malloc((size_t)n * sizeof *xr), *ax = malloc((size_t)n * sizeof *ax);
  for (int i = 0; i < n; i++) {
    b[i] = urand();
  }
  memcpy(x, b, (size_t)n * sizeof *x);
  memcpy(xr, b, (size_t)n * sizeof *xr);
  const int st = whirl_band_factor(m);
  const lapack_int info =
      LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, n, n, kl, ku, ref->ab, ref->ldab, ref->ipiv);
  CHECK(st == WHIRL_OK && info == 0, "n %d kl %d ku %d kind %d: status %d, LAPACK info %d", n,
        kl, ku, kind, st, (int)info);
  CHECK(same_factors(m, ref), "n %d kl %d ku %d kind %d: factors differ from dgbtrf's", n, kl, ku,
        kind);
  whirl_band_solve(m, x);
  LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', n, kl, ku, 1, ref->ab, ref->ldab, ref->ipiv, xr, n);
  CHECK(memcmp(x, xr, (size_t)n * sizeof *x) == 0,
        "n %d kl %d ku %d kind %d: solution differs from dgbtrs's", n, kl, ku, kind);
  /* and it solves A x = b: the normwise backward error of a stable solve,
   * |Ax - b| / (|A| |x|) (infinity norms), is O(n eps g) with g the pivot
   * growth (< 2^kl in theory, a few for random bands); n eps <= 1.1e-13
   * here, so 1e-12 leaves g ~ 10 of room */
  whirl_band_mult(orig, x, ax);
  double rmax = 0, anorm = 0, xnorm = 0;
  for (int i = 0; i < n; i++) {
    double row = 0;
    for (int j = i - kl; j <= i + ku; j++) {
      row += j >= 0 && j < n ? fabs(*whirl_band_at(orig, i, j)) : 0;
    }
    anorm = fmax(anorm, row);
    rmax = fmax(rmax, fabs(ax[i] - b[i]));
    xnorm = fmax(xnorm, fabs(x[i]));
  }
  CHECK(rmax <= 1e-12 * anorm * xnorm, "n %d kl %d ku %d kind %d: |Ax - b| = %.3g, |A| |x| = %.3g",
        n, kl, ku, kind, rmax, anorm * xnorm);
  int pivots = 0;
  for (int j = 0; j < n; j++) {
    pivots += m->ipiv[j] != j + 1;
  }
  whirl_band_free(m);
  whirl_band_free(orig);
  whirl_band_free(ref);
  free(b);
  free(x);
  free(xr);
  free(ax);
  return pivots;
}

TEST(rod_bandwidths_match_lapack)
{
  const int kls[2] = {10, 14};
  for (int k = 0; k < 2; k++) {
    for (int kind = RANDOM; kind <= SADDLE; kind++) {
      const int pv = compare(400, kls[k], kls[k], kind);
      CHECK(pv > 0, "kl %d kind %d: no pivoting exercised", kls[k], kind);
    }
    compare(kls[k] + 3, kls[k], kls[k], RANDOM); /* n barely above the band */
    compare(kls[k] - 3, kls[k], kls[k], RANDOM); /* n inside it */
  }
}

TEST(other_bandwidths_match_lapack)
{
  const int shapes[][3] = {{1, 0, 0}, {2, 1, 1}, {7, 3, 2}, {9, 0, 3}, {9, 4, 0},
                           {50, 1, 5}, {50, 6, 1}, {101, 10, 9}, {60, 20, 20}, {5, 8, 8}};
  for (unsigned s = 0; s < sizeof shapes / sizeof *shapes; s++) {
    for (int kind = RANDOM; kind <= SMALL_DIAG; kind++) {
      compare(shapes[s][0], shapes[s][1], shapes[s][2], kind);
    }
  }
}

/* A singular matrix: the status is WHIRL_ENUMERIC exactly when dgbtrf's info
 * is > 0, and the factors (completed past the zero pivot, as LAPACK does)
 * are LAPACK's. */
static void singular(int n, int kl, int ku, int zero_col, int dup_row, int expect_info)
{
  whirl_band *m = whirl_band_alloc(n, kl, ku);
  whirl_band_set_equilibrate(m, 0); /* LAPACK's info and factors, unscaled */
  fill(m, RANDOM);
  if (zero_col >= 0) {
    for (int i = zero_col - ku; i <= zero_col + kl; i++) {
      if (i >= 0 && i < n) {
        *whirl_band_at(m, i, zero_col) = 0;
      }
    }
  }
  if (dup_row >= 0) {
    /* 2 x 2 leading block [a b; a b], rows 0 and 1 equal in the band and
     * rows 0 and 1 zero beyond column 1: rank deficient, the second pivot
     * is exactly 0 (a - a, b - (b/a) a, exact for these values) */
    for (int j = 0; j < n; j++) {
      for (int i = 0; i < 2 && i < n; i++) {
        if (i - j <= kl && j - i <= ku) {
          *whirl_band_at(m, i, j) = j == 0 ? 2.0 : j == 1 ? 3.0 : 0.0;
        }
      }
    }
    for (int i = 2; i <= kl + 1 && i < n; i++) {
      if (i <= kl) {
        *whirl_band_at(m, i, 0) = 0; /* so that no other row is chosen */
      }
      *whirl_band_at(m, i, 1) = 0;
    }
  }
  whirl_band *ref = copy(m);
  const int st = whirl_band_factor(m);
  const lapack_int info =
      LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, n, n, kl, ku, ref->ab, ref->ldab, ref->ipiv);
  CHECK(info == expect_info, "LAPACK info %d, expected %d", (int)info, expect_info);
  CHECK(st == WHIRL_ENUMERIC, "status %d for a singular matrix (info %d)", st, (int)info);
  CHECK(same_factors(m, ref), "n %d kl %d ku %d: factors of a singular matrix differ", n, kl, ku);
  CHECK(strstr(whirl_error_message(), "singular") != NULL, "message: %s", whirl_error_message());
  whirl_band_free(m);
  whirl_band_free(ref);
}

TEST(singular_matches_lapack_info)
{
  singular(400, 10, 10, 0, -1, 1);     /* zero first column */
  singular(400, 10, 10, 257, -1, 258); /* a zero column inside */
  singular(400, 10, 10, 399, -1, 400); /* the last */
  singular(500, 14, 14, 77, -1, 78);
  singular(30, 3, 5, 12, -1, 13);
  singular(400, 10, 10, -1, 0, 2); /* zero pivot by elimination */
  singular(40, 2, 3, -1, 0, 2);
}

/* A matrix that is factored again after a solve keeps no state from the
 * last factorisation (IDA refills the Jacobian in place). */
TEST(refactor_in_place)
{
  whirl_band *m = whirl_band_alloc(200, 10, 10);
  fill(m, SADDLE);
  whirl_band *ref = copy(m);
  CHECK(whirl_band_factor(m) == WHIRL_OK, "first factorisation");
  fill(m, RANDOM);
  memcpy(ref->ab, m->ab, (size_t)m->ldab * (size_t)m->n * sizeof *m->ab);
  CHECK(whirl_band_factor(m) == WHIRL_OK, "second factorisation");
  LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, 200, 200, 10, 10, ref->ab, ref->ldab, ref->ipiv);
  CHECK(same_factors(m, ref), "factors after refactoring differ");
  whirl_band_free(m);
  whirl_band_free(ref);
}

int main(void)
{
  RUN(rod_bandwidths_match_lapack);
  RUN(other_bandwidths_match_lapack);
  RUN(singular_matches_lapack_info);
  RUN(refactor_in_place);
  return CHECK_DONE();
}
