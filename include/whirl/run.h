/* whirl/run.h: running one scene (the drive layer).
 *
 * whirl_run() computes what the scene describes with the model it names and
 * writes the HDF5 file of docs/output.md to out_path (NULL: no file).  The
 * file appears under its name only when complete (whirl/h5.h). */
#ifndef WHIRL_RUN_H
#define WHIRL_RUN_H

#include "whirl/linear.h"
#include "whirl/observables.h"
#include "whirl/scene.h"

typedef struct {
  whirl_observables obs; /* observables at the end (normalised) */
  double wall_time;      /* seconds */
  /* rod runs only */
  long steps, residual_evals, jacobian_evals, nonlinear_failures, error_test_failures;
  double max_drift;      /* max relative edge-length error over the frames */
  double t_final;        /* simulated time reached [s] */
  int frames;            /* frames stored */
  int steady;            /* 1 if stopped by numerics.steady_tol */
  const char *integrator; /* rod runs: what integrated them (a static string) */
  int already_complete;  /* whirl_run_resume: the file was finished (complete = 1) and
                          * is left byte for byte as it was; the fields above are its */
} whirl_run_result;

/* Progress of a long run: fraction of t_end done, simulated time [s], and
 * the estimated wall time left [s].  The library calls it at every stored
 * frame, the CLI prints; a nonzero return stops the run (WHIRL_EINTR), and
 * the file is written with what was computed, attribute complete = 0. */
typedef int (*whirl_progress_fn)(void *ctx, double fraction, double t, double eta);

/* What a run will need: memory [bytes] for its frames and work arrays, and
 * the size of its output file [bytes] (uncompressed), from the scene alone. */
void whirl_run_estimate(const whirl_scene *sc, double *memory, double *disk);

int whirl_run(const whirl_scene *sc, const char *out_path, const char *command,
              whirl_progress_fn progress, void *progress_ctx, whirl_run_result *res);

/* Continue the rod run stored in out_path from its last checkpoint, with
 * the scene it was run with (whirl_series_scene reads it back): frames
 * appended to the file, complete = 1 at the end.  The integrator restarts
 * from the checkpoint's (y, yp) as they are (no consistent initialisation
 * that could fail).  A finished file (complete = 1) is not touched: its
 * results are returned with res->already_complete = 1. */
int whirl_run_resume(const whirl_scene *sc, const char *out_path, const char *command,
                     whirl_progress_fn progress, void *progress_ctx, whirl_run_result *res);

/* Rod runs: the time integration, each frame appended to out_path's /series
 * as the run goes, with a checkpoint at least every 50 frames or 2 s of wall
 * time (docs/output.md; the file's layout: whirl/series.h). */
int whirl_run_rod(const whirl_scene *sc, const char *out_path, const char *command,
                  whirl_progress_fn progress, void *progress_ctx, whirl_run_result *res);

/* The linear model's steady state for a scene: observables, and the shape
 * over one period into r (frames x points x 3) if r != NULL. */
int whirl_run_linear_state(const whirl_scene *sc, whirl_observables *obs, double *r);

/* The HDF5 file of a linear shape without a scene (whirl linear --shape,
 * docs/output.md): root, the dimensionless /params of lin and ratio, its
 * /observables, /shape r (frames x points x 3), and the XDMF file beside. */
int whirl_run_linear_shape(const char *out_path, const char *command, const whirl_linear *lin,
                           double ratio, int frames, int points, const double *r);

#endif
