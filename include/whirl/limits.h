/* whirl/limits.h: the largest number of segments of the discrete rod, one
 * constant per fact, for every place that checks it. */
#ifndef WHIRL_LIMITS_H
#define WHIRL_LIMITS_H

/* Runs (whirl run, whirl_api_run): the rod's residual has a rounding floor
 * ~eps N^4 (absolute positions as unknowns; 0.3 at N = 6000).  Measured
 * (scenes/rod-sp1000.ini, t_end 1 .. 40 s): the consistent start and IDA
 * work at N = 2000 .. 5800; IDA's Newton iteration fails at t = 0 at
 * N = 6000 and 10000 (not at 7000 .. 9000: a matter of rounding), so runs
 * stop at 5000 (docs/model.md, "Scaling and the rounding floor"). */
#define WHIRL_MAX_SEGMENTS_RUN 5000

/* Steady states and continuation (--segments, whirl_api_problem.segments):
 * a bound on the input, not a measured limit (steady states are verified to
 * converge to N = 6400, docs/model.md). */
#define WHIRL_MAX_SEGMENTS 100000

#endif
