/* whirl/clock.h: the wall clock of the drive layer (run times, progress ETA,
 * checkpoint intervals).  Never used in the hot path or in a test's assertion. */
#ifndef WHIRL_CLOCK_H
#define WHIRL_CLOCK_H

/* Seconds on a monotonic clock (CLOCK_MONOTONIC): differences only. */
double whirl_clock_now(void);

#endif
