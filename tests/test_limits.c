/* test_limits.c: the largest number of segments (include/whirl/limits.h)
 * is one bound, checked by every entry point that takes a rod: whirl_api_run
 * refuses a run beyond WHIRL_MAX_SEGMENTS_RUN exactly as `whirl run` does
 * (tests/cli_segments.sh: 5001 refused), and the steady problem beyond
 * WHIRL_MAX_SEGMENTS with that number in its message. */
#include "check.h"

#include <string.h>

#include "whirl/api.h"
#include "whirl/error.h"
#include "whirl/limits.h"

/* The measured bound of runs (docs/model.md, "Scaling and the rounding
 * floor"): the consistent start and IDA's first Newton iteration fail at
 * N = 6000; written out here, not taken from the header under test. */
TEST(run_bound_is_the_measured_one)
{
  CHECK(WHIRL_MAX_SEGMENTS_RUN == 5000, "WHIRL_MAX_SEGMENTS_RUN = %d", WHIRL_MAX_SEGMENTS_RUN);
}

/* One past the bound: refused as bad input before anything runs (the API
 * took up to 10000 while `whirl run` stopped at 5000).  t_end is short so
 * that a library which ran it anyway would not take long to fail here. */
TEST(api_run_refuses_past_the_bound)
{
  const char *sets[] = {"rod.segments=5001", "numerics.t_end=1e-3"};
  double row[WHIRL_API_NCOLS];
  const int st = whirl_api_run("scenes/rod-sp1000.ini", NULL, sets, 2, 0, "test_limits", row);
  CHECK(st == WHIRL_EINVAL, "status %d (%s)", st, whirl_error_message());
  CHECK(strstr(whirl_error_message(), "rod.segments: N = 5001") != NULL &&
            strstr(whirl_error_message(), "at most 5000 segments") != NULL,
        "message: %s", whirl_error_message());
}

TEST(steady_problem_bound_in_message)
{
  whirl_api_problem pb = whirl_api_problem_default();
  const double sp[1] = {10};
  double rows[WHIRL_API_NCOLS];
  pb.segments = 100001;
  CHECK(whirl_api_steady(&pb, sp, 1, rows, NULL) == WHIRL_EINVAL, "100001 segments accepted");
  CHECK(strstr(whirl_error_message(), "segments: 100001: need 2 <= N <= 100000") != NULL,
        "message: %s", whirl_error_message());
}

int main(void)
{
  RUN(run_bound_is_the_measured_one);
  RUN(api_run_refuses_past_the_bound);
  RUN(steady_problem_bound_in_message);
  return CHECK_DONE();
}
