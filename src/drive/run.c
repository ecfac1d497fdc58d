/* run.c: run a scene with the model it names and write its HDF5 file. */
#include "whirl/run.h"

#include <math.h>
#include <stdlib.h>

#include "whirl/clock.h"
#include "whirl/error.h"
#include "whirl/h5.h"
#include "whirl/linear.h"
#include "whirl/output.h"

int whirl_run_linear_state(const whirl_scene *sc, whirl_observables *obs, double *r)
{
  const whirl_params *p = &sc->phys;
  const int sense = p->omega < 0 ? -1 : 1;
  whirl_linear lin;
  int st = whirl_linear_solve(&lin, p->sp * sense, p->psi, p->eccentricity / p->length);
  if (st != WHIRL_OK) {
    return st;
  }
  whirl_linear_observables(&lin, p->drag_ratio, obs);
  /* omega < 0 is the mirror image: the torque and the wrapping change sign */
  obs->tz *= sense;
  obs->dtheta *= sense;
  if (r != NULL) {
    whirl_linear_shape(&lin, sense, sc->frames, sc->points, r);
  }
  return WHIRL_OK;
}

static int write_linear(const whirl_scene *sc, const char *out_path, const char *command,
                        const whirl_observables *obs, const double *r)
{
  whirl_h5 *h;
  int st = whirl_h5_create(&h, out_path);
  if (st != WHIRL_OK) {
    return st;
  }
  if ((st = whirl_output_root(h, "linear", command, 1)) || (st = whirl_output_scene(h, sc)) ||
      (st = whirl_output_observables(h, obs, &sc->phys)) ||
      (st = whirl_output_shape(h, sc->frames, sc->points, r))) {
    whirl_h5_abort(h);
    return st;
  }
  return whirl_h5_commit(h);
}

int whirl_run(const whirl_scene *sc, const char *out_path, const char *command,
              whirl_progress_fn progress, void *progress_ctx, whirl_run_result *res)
{
  const double t0 = whirl_clock_now();
  *res = (whirl_run_result){0};
  if (sc->model == WHIRL_MODEL_ROD) {
    const int st = whirl_run_rod(sc, out_path, command, progress, progress_ctx, res);
    res->wall_time = whirl_clock_now() - t0;
    return st;
  }
  const size_t n = (size_t)sc->frames * (size_t)sc->points * 3;
  double *r = malloc(n * sizeof *r);
  if (r == NULL) {
    WHIRL_FAIL(WHIRL_ENOMEM, "run: cannot allocate the shape (%zu doubles)", n);
  }
  int st = whirl_run_linear_state(sc, &res->obs, r);
  if (st == WHIRL_OK && out_path != NULL) {
    st = write_linear(sc, out_path, command, &res->obs, r);
  }
  free(r);
  res->wall_time = whirl_clock_now() - t0;
  return st;
}
