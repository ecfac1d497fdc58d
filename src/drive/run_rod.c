/* run_rod.c: a scene with model = rod: the time integration of the rod from
 * rest (straight along the clamp), frames collected and written to HDF5
 * (docs/output.md, /series) with an XDMF file beside it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "whirl/dynamics.h"
#include "whirl/clock.h"
#include "whirl/error.h"
#include "whirl/h5.h"
#include "whirl/outpath.h"
#include "whirl/output.h"
#include "whirl/run.h"
#include "whirl/steady.h"
#include "whirl/torque.h"
#include "whirl/xdmf.h"

/* The frames of a run, in growing arrays (grown between IDA calls only). */
typedef struct {
  whirl_rod *rod;
  const whirl_dyn_config *cfg;
  int nodes, segments, n, cap;
  double tau;
  double *time, *r, *tension, *twist, *obs[5], *angle, *rate, *drift, *torque, *tilt;
  int has_twist;
  double *x; /* one frame's positions, rotating frame */
  double *zero; /* m zeros: the rates of a frame that has none yet */
  /* the integrator's state (m doubles, y and yp) at the last frame collected,
   * and its time, rate, angle; and the same at the last checkpoint stored */
  int m;
  double *last_y, *last_yp, last_t, last_omega, last_phi;
  int have_last, last_rates; /* last_rates: last_yp are the state's rates (else zeros) */
  double *ck_y, *ck_yp, ck_t, ck_omega, ck_phi;
  int have_ck, ck_rates;
  long max_frames;  /* whirl_dyn_frame_count: no run stores more */
  whirl_progress_fn progress;
  void *pctx;
  double applied;   /* the applied torque of the frame being collected */
  int torque_mode;  /* actuation B: /series/torque is written */
  int pin_mode;     /* actuation A: /series/torque (the amplitude) and /series/tilt */
  double wall0;
  int oom;
  int stopped; /* the progress callback asked to stop */
  /* the output file, written as the run goes (checkpoints) */
  whirl_h5 *h;
  int flushed;        /* frames stored: appended AND flushed (a frame counts only then) */
  int base;           /* frames in the file before this process started */
  double last_ckpt;   /* wall time of the last checkpoint */
  int io_error;
  int too_many;       /* more frames than whirl_dyn_frame_count (a defect: refused) */
  const char *xmf_stale; /* the XDMF beside the output, removed once the file is replaced */
} frames;

static int checkpoint(frames *fr);
static void discard_xmf(frames *fr);

/* A checkpoint (frames appended, the state saved, the file flushed) every
 * CKPT_FRAMES frames or CKPT_WALL seconds: a killed run loses at most that. */
#define CKPT_FRAMES 50
#define CKPT_WALL 2.0
/* Fixed file space of an output file beside its data: superblock, groups,
 * /params' ~50 attributes, /observables, /solver and the root attributes. */
#define FILE_HEADER_BYTES (256.0 * 1024)
/* the reserve held for the end of a growing file (whirl_h5_reserve): the
 * close's rollback and flush of metadata, besides the checkpoint (written
 * in place) */
#define RESERVE_BYTES (128 * 1024)

/* a dataset's header and attributes, at most */
#define DATASET_BYTES 4096
/* one per-frame view of the XDMF file (a virtual dataset: its header, its
 * mapping and its two attributes; measured 440 B) */
#define VIEW_BYTES 1024

static int grow(double **p, size_t count)
{
  double *q = realloc(*p, count * sizeof *q);
  if (q == NULL) {
    return 0;
  }
  *p = q;
  return 1;
}

/* Room for need frames (doubling, from 64). */
static int reserve(frames *fr, size_t need)
{
  if (need <= (size_t)fr->cap) {
    return 1;
  }
  size_t cap = fr->cap ? 2 * (size_t)fr->cap : 64;
  while (cap < need) {
    cap *= 2;
  }
  int ok = grow(&fr->time, cap) && grow(&fr->r, cap * (size_t)fr->nodes * 3) &&
           grow(&fr->tension, cap * (size_t)fr->segments) && grow(&fr->angle, cap) &&
           grow(&fr->rate, cap) && grow(&fr->drift, cap) && grow(&fr->torque, cap) &&
           grow(&fr->tilt, cap) && (!fr->has_twist || grow(&fr->twist, cap * (size_t)fr->segments));
  for (int k = 0; k < 5 && ok; k++) {
    ok = grow(&fr->obs[k], cap);
  }
  if (ok) {
    fr->cap = (int)cap;
  }
  return ok;
}

static int collect(void *ctx, const whirl_dyn_frame *f)
{
  frames *fr = ctx;
  if ((long)fr->base + fr->n >= fr->max_frames) { /* the loop's cap, enforced again here */
    fr->too_many = 1;
    return 1;
  }
  if (!reserve(fr, (size_t)fr->n + 1)) {
    fr->oom = 1;
    return 1;
  }
  const int k = fr->n++;
  const double c = cos(f->phi), s = sin(f->phi);
  const double *yp = f->yp != NULL ? f->yp : fr->zero;
  const int m = f->size < fr->m ? f->size : fr->m;
  memcpy(fr->last_y, f->y, (size_t)m * sizeof *f->y);
  memcpy(fr->last_yp, yp, (size_t)m * sizeof *yp);
  fr->last_t = f->t;
  fr->last_omega = f->omega;
  fr->last_phi = f->phi;
  fr->have_last = 1;
  fr->last_rates = f->yp != NULL;
  whirl_rod_positions(fr->rod, f->y, fr->x);
  for (int i = 0; i < fr->nodes; i++) { /* to the lab frame */
    const double *p = fr->x + 3 * i;
    double *q = fr->r + ((size_t)k * (size_t)fr->nodes + (size_t)i) * 3;
    q[0] = c * p[0] - s * p[1];
    q[1] = s * p[0] + c * p[1];
    q[2] = p[2];
  }
  /* the tension, positive when the segment is pulled: the constraints'
   * multipliers lambda are its opposite (docs/model.md, the residual) */
  double *tn = fr->tension + (size_t)k * (size_t)fr->segments;
  whirl_rod_tensions(fr->rod, f->y, tn);
  for (int j = 0; j < fr->segments; j++) {
    tn[j] = -tn[j];
  }
  if (fr->has_twist) {
    whirl_rod_twist(fr->rod, f->y, fr->twist + (size_t)k * (size_t)fr->segments);
  }
  whirl_observables o;
  whirl_rod_observables(fr->rod, f->omega, f->y, yp, &o);
  const double v[5] = {o.fz, o.tz, o.txy, o.delta, o.dtheta};
  for (int j = 0; j < 5; j++) {
    fr->obs[j][k] = v[j];
  }
  fr->time[k] = f->t * fr->tau;
  fr->angle[k] = f->phi;
  fr->rate[k] = f->omega / fr->tau;
  fr->drift[k] = f->drift;
  fr->torque[k] = f->torque;
  fr->tilt[k] = fr->pin_mode ? whirl_rod_base_tilt(fr->rod, f->y) : 0;
  if (fr->h != NULL && (k == 0 || fr->n - (fr->flushed - fr->base) >= CKPT_FRAMES ||
                        whirl_clock_now() - fr->last_ckpt >= CKPT_WALL)) {
    if (checkpoint(fr) != WHIRL_OK) {
      fr->io_error = 1;
      return 1;
    }
  }
  if (fr->progress != NULL) {
    const double done = f->t / fr->cfg->t_end, spent = whirl_clock_now() - fr->wall0;
    if (fr->progress(fr->pctx, done, f->t * fr->tau, done > 0 ? spent * (1 - done) / done : 0)) {
      fr->stopped = 1;
      return 1;
    }
  }
  return 0;
}

static void frames_free(frames *fr)
{
  free(fr->time);
  free(fr->r);
  free(fr->tension);
  free(fr->twist);
  free(fr->angle);
  free(fr->rate);
  free(fr->drift);
  free(fr->torque);
  free(fr->tilt);
  free(fr->x);
  free(fr->zero);
  free(fr->last_y);
  free(fr->last_yp);
  free(fr->ck_y);
  free(fr->ck_yp);
  for (int k = 0; k < 5; k++) {
    free(fr->obs[k]);
  }
}

/* The datasets of /series for this run, in the order they are written:
 * path, the frames' array, rank (1: a number per frame) and trailing
 * dimensions, units, description. */
typedef struct {
  const char *path;
  double *data;
  int rank;
  size_t dims[2];
  const char *units, *description;
} series_def;

enum { MAX_SERIES = 16 };

static int series_table(const frames *fr, series_def *t)
{
  const size_t nn = (size_t)fr->nodes, ns = (size_t)fr->segments;
  int k = 0;
  t[k++] = (series_def){"/series/time", fr->time, 1, {0, 0}, "s", "output times"};
  t[k++] = (series_def){"/series/r", fr->r, 3, {nn, 3}, "L",
                        "node positions x, y, z in the lab frame, [time][node][xyz]"};
  t[k++] = (series_def){"/series/tension", fr->tension, 2, {ns, 0}, "kappa/L^2",
                        "tension of each segment, positive when it is pulled (minus the length "
                        "constraints' multipliers)"};
  t[k++] = (series_def){"/series/clamp_angle", fr->angle, 1, {0, 0}, "rad",
                        "angle of the clamp about z"};
  t[k++] = (series_def){"/series/clamp_rate", fr->rate, 1, {0, 0}, "rad/s",
                        "rotation rate of the clamp"};
  t[k++] = (series_def){"/series/drift", fr->drift, 1, {0, 0}, "1",
                        "max relative segment-length error"};
  if (fr->torque_mode) {
    t[k++] = (series_def){"/series/torque", fr->torque, 1, {0, 0}, "kappa/L",
                          "axial torque applied to the crank (actuation B)"};
  }
  if (fr->pin_mode) {
    t[k++] = (series_def){"/series/torque", fr->torque, 1, {0, 0}, "kappa/L",
                          "amplitude T_xy of the transverse torques on the pin (actuation A)"};
    t[k++] = (series_def){"/series/tilt", fr->tilt, 1, {0, 0}, "rad",
                          "tilt from z of the tangent at the pin (actuation A)"};
  }
  if (fr->has_twist) {
    t[k++] = (series_def){"/series/twist", fr->twist, 2, {ns, 0}, "rad/L",
                          "twist density at the vertices (0: between clamp and segment 0)"};
  }
  static const char *const names[5] = {"/series/Fz", "/series/Tz", "/series/Txy",
                                       "/series/delta", "/series/dtheta"};
  static const char *const units[5] = {"kappa/L^2", "kappa/L", "kappa/L", "L", "rad"};
  static const char *const what[5] = {
      "propulsive force e_z . int f_v ds at each frame",
      "axial torque applied by the actuator at each frame",
      "transverse torque amplitude about the anchor at each frame",
      "distance of the free end from the axis at each frame",
      "wrapping angle theta(L) - theta(0), unwrapped, at each frame"};
  for (int j = 0; j < 5; j++) {
    t[k++] = (series_def){names[j], fr->obs[j], 1, {0, 0}, units[j], what[j]};
  }
  return k;
}

/* Doubles per frame of a series. */
static size_t series_row(const series_def *d)
{
  return d->rank == 1 ? 1 : d->rank == 2 ? d->dims[0] : d->dims[0] * d->dims[1];
}

/* The frames of memory not yet stored, [fr->flushed - fr->base, fr->n),
 * appended to /series and flushed: only then do they count as stored. */
static int store_series(frames *fr)
{
  const size_t k = (size_t)(fr->flushed - fr->base), m = (size_t)fr->n - k;
  series_def t[MAX_SERIES];
  int st;
  if (m == 0) {
    return WHIRL_OK;
  }
  const int ns = series_table(fr, t);
  for (int j = 0; j < ns; j++) {
    if ((st = whirl_h5_append(fr->h, t[j].path, t[j].rank, t[j].rank > 1 ? t[j].dims : NULL,
                              t[j].data + k * series_row(&t[j]), m, t[j].units,
                              t[j].description))) {
      return st;
    }
  }
  if ((st = whirl_h5_flush(fr->h)) != WHIRL_OK) {
    return st;
  }
  fr->flushed = fr->base + fr->n;
  return WHIRL_OK;
}

/* /checkpoint: the state (y, yp), time, rate, angle and the stored frames'
 * count; written in place (no new file space) and flushed. */
static int write_checkpoint(frames *fr, const double *y, const double *yp, int rates, double t,
                            double omega, double phi)
{
  const size_t m = (size_t)fr->m;
  int st;
  if ((st = whirl_h5_replace(fr->h, "/checkpoint/y", 1, &m, y,
                             "mixed: positions L, tensions kappa/L^2, twist angles rad, "
                             "crank angle rad, crank rate 1/tau",
                             "the solver's unknowns in the clamp's frame at time t "
                             "(docs/model.md)")) ||
      (st = whirl_h5_replace(fr->h, "/checkpoint/yp", 1, &m, yp,
                             "the units of /checkpoint/y per tau",
                             "their rates at time t, consistent with them: a resumed run "
                             "restarts the integrator from (y, yp)")) ||
      (st = whirl_h5_attr_double(fr->h, "/checkpoint", "t", t)) ||
      (st = whirl_h5_attr_double(fr->h, "/checkpoint", "omega", omega)) ||
      (st = whirl_h5_attr_double(fr->h, "/checkpoint", "phi", phi)) ||
      (st = whirl_h5_attr_int(fr->h, "/checkpoint", "frames", fr->flushed)) ||
      (st = whirl_h5_attr_int(fr->h, "/checkpoint", "rates", rates))) {
    return st;
  }
  return whirl_h5_flush(fr->h);
}

/* The frames so far stored, then the last frame's state as the checkpoint
 * (so the checkpoint never points past the stored frames). */
static int save_state(frames *fr)
{
  int st;
  if ((st = store_series(fr)) || !fr->have_last || fr->flushed - fr->base != fr->n) {
    return st;
  }
  if ((st = write_checkpoint(fr, fr->last_y, fr->last_yp, fr->last_rates, fr->last_t,
                             fr->last_omega, fr->last_phi)) != WHIRL_OK) {
    return st;
  }
  memcpy(fr->ck_y, fr->last_y, (size_t)fr->m * sizeof *fr->ck_y);
  memcpy(fr->ck_yp, fr->last_yp, (size_t)fr->m * sizeof *fr->ck_yp);
  fr->ck_t = fr->last_t;
  fr->ck_omega = fr->last_omega;
  fr->ck_phi = fr->last_phi;
  fr->ck_rates = fr->last_rates;
  fr->have_ck = 1;
  return WHIRL_OK;
}

/* save_state (collect() has kept the frame as the last one), publish. */
static int checkpoint(frames *fr)
{
  int st;
  if ((st = save_state(fr)) || (st = whirl_h5_publish(fr->h))) {
    return st;
  }
  discard_xmf(fr); /* the file under the final name is this run's now */
  fr->last_ckpt = whirl_clock_now();
  return WHIRL_OK;
}

/* After a failed write: the file back to what was stored (series cut to the
 * stored frames, the last stored checkpoint), for the close to write.  The
 * failure released the disk reserve (whirl_h5_reserve), so this has room. */
static void rollback(frames *fr)
{
  series_def t[MAX_SERIES];
  const int ns = series_table(fr, t);
  for (int j = 0; j < ns; j++) {
    (void)whirl_h5_truncate(fr->h, t[j].path, (size_t)fr->flushed); /* absent: nothing to cut */
  }
  if (fr->have_ck) {
    (void)write_checkpoint(fr, fr->ck_y, fr->ck_yp, fr->ck_rates, fr->ck_t, fr->ck_omega,
                           fr->ck_phi);
  }
}

static int write_solver(whirl_h5 *h, const whirl_run_result *res)
{
  const struct {
    const char *name;
    long v;
  } iv[] = {{"steps", res->steps},
            {"residual_evals", res->residual_evals},
            {"jacobian_evals", res->jacobian_evals},
            {"nonlinear_failures", res->nonlinear_failures},
            {"error_test_failures", res->error_test_failures},
            {"steady", res->steady}};
  int st;
  for (size_t i = 0; i < sizeof iv / sizeof *iv; i++) {
    if ((st = whirl_h5_attr_int(h, "/solver", iv[i].name, iv[i].v))) {
      return st;
    }
  }
  if ((st = whirl_h5_attr_double(h, "/solver", "wall_time", res->wall_time)) ||
      (st = whirl_h5_attr_double(h, "/solver", "max_drift", res->max_drift)) ||
      (st = whirl_h5_attr_double(h, "/solver", "t_final", res->t_final)) ||
      (st = whirl_h5_attr_string(h, "/solver", "integrator",
                                 res->integrator ? res->integrator : "none (no step taken)"))) {
    return st;
  }
  return WHIRL_OK;
}

/* The file's header, before the run: root (complete = 0), scene, params. */
static int open_rod(const whirl_scene *sc, const char *out_path, const char *command,
                    frames *fr)
{
  int st = whirl_h5_create(&fr->h, out_path);
  if (st != WHIRL_OK) {
    fr->h = NULL;
    return st;
  }
  if ((st = whirl_h5_reserve(fr->h, RESERVE_BYTES)) ||
      (st = whirl_output_root(fr->h, "rod", command, 0)) ||
      (st = whirl_output_scene(fr->h, sc)) ||
      (st = whirl_h5_attr_double(fr->h, "/series", "tau", fr->tau))) {
    whirl_h5_abort(fr->h);
    fr->h = NULL;
  }
  return st;
}

/* What the XDMF file shows of /series (times: NULL for the views). */
static void xdmf_describe(const frames *fr, whirl_xdmf *x, const double *times, int nt)
{
  *x = (whirl_xdmf){.geometry = "/series/r", .nodes = fr->nodes, .frames = nt, .times = times,
                    .with_radius = 1};
  x->array[x->narrays++] = (whirl_xdmf_array){"tension", "/series/tension", WHIRL_XDMF_CELL, 1};
  if (fr->has_twist) {
    x->array[x->narrays++] = (whirl_xdmf_array){"twist", "/series/twist", WHIRL_XDMF_CELL, 1};
  }
}

/* The per-frame views the XDMF file reads, in the open file (before its commit). */
static int xdmf_views(const whirl_scene *sc, const frames *fr)
{
  whirl_xdmf x;
  xdmf_describe(fr, &x, NULL, fr->flushed);
  return whirl_xdmf_views(fr->h, &x, sc->phys.radius / sc->phys.length);
}

/* OUT.xmf for OUT.h5 (whirl_outpath_xmf: the name the output check claimed). */
static void xmf_name(const char *out_path, char *xmf, size_t cap)
{
  if (whirl_outpath_xmf(out_path, xmf, cap) != 0) {
    xmf[0] = '\0';
  }
}

/* An XDMF file describes the HDF5 file it sits beside: once that is
 * replaced, an old one points at frames that are gone. */
static void discard_xmf(frames *fr)
{
  if (fr->xmf_stale != NULL) {
    char xmf[1024];
    xmf_name(fr->xmf_stale, xmf, sizeof xmf);
    if (xmf[0] != '\0') {
      (void)unlink(xmf);
    }
    fr->xmf_stale = NULL;
  }
}

/* Removes OUT.xmf beside out_path, if any. */
static void discard_xmf_of(const char *out_path)
{
  char xmf[1024];
  xmf_name(out_path, xmf, sizeof xmf);
  if (xmf[0] != '\0') {
    (void)unlink(xmf);
  }
}

/* The XDMF of every frame stored in out_path (resumed runs' earlier ones too). */
static int write_xmf(const char *out_path, frames *fr)
{
  char xmf[1024];
  xmf_name(out_path, xmf, sizeof xmf);
  double *times = malloc((size_t)(fr->flushed > 0 ? fr->flushed : 1) * sizeof *times);
  size_t nt = 0;
  if (times == NULL) {
    (void)unlink(xmf);
    return whirl_error_set(WHIRL_ENOMEM, "%s: no memory for the times of the XDMF", out_path);
  }
  if (whirl_h5_read(out_path, "/series/time", times, (size_t)fr->flushed, &nt) != WHIRL_OK) {
    free(times);
    (void)unlink(xmf);
    return whirl_error_cause(WHIRL_EIO, "%s: cannot read the times back for the XDMF", out_path);
  }
  whirl_xdmf x;
  xdmf_describe(fr, &x, times, (int)nt);
  const int st = whirl_xdmf_write(out_path, &x);
  free(times);
  return st;
}

/* The rest of the frames, the checkpoint, observables, solver, then
 * complete; close; XDMF.  A failed write stops it: the file is rolled back
 * to its stored frames and checkpoint and closed with complete = 0. */
static int close_rod(const whirl_scene *sc, const char *out_path, frames *fr,
                     const whirl_run_result *res, int complete)
{
  int st = WHIRL_OK;
  if (!fr->io_error &&
      ((st = save_state(fr)) || (st = whirl_output_observables(fr->h, &res->obs, &sc->phys)) ||
       (st = write_solver(fr->h, res)) || (st = xdmf_views(sc, fr)) ||
       (st = whirl_h5_flush(fr->h)) ||
       (complete && (st = whirl_h5_attr_int(fr->h, "/", "complete", 1))))) {
    fr->io_error = 1;
  }
  if (fr->io_error) { /* the failed write's message is pending: the first error wins */
    rollback(fr);
    const int published = fr->have_ck; /* the first checkpoint publishes */
    if (published) {
      /* no views: on a full disk they would eat the reserve the close needs;
       * a failure to close is appended to the first error */
      (void)whirl_h5_commit(fr->h);
    } else {
      whirl_h5_abort(fr->h); /* nothing stored: no file under the final name */
    }
    fr->h = NULL;
    discard_xmf_of(out_path); /* without views an XDMF file would show nothing */
    if (!published) {
      whirl_error_note("nothing was stored");
      return WHIRL_EIO;
    }
    whirl_error_note("%s keeps the %d frames stored before it (complete = 0)", out_path,
                     fr->flushed);
    return WHIRL_EIO;
  }
  st = whirl_h5_commit(fr->h);
  fr->h = NULL;
  if (st != WHIRL_OK) {
    return st;
  }
  return write_xmf(out_path, fr);
}

/* The scene in the rod's units (lengths over L, times over tau). */
static void config(const whirl_scene *sc, whirl_dyn_config *c)
{
  const whirl_params *p = &sc->phys;
  *c = (whirl_dyn_config){0};
  c->sp = p->omega * p->tau;
  c->nsched = sc->nsched;
  for (int k = 0; k < sc->nsched; k++) {
    c->sched_t[k] = sc->sched_t[k] / p->tau;
    c->sched_f[k] = sc->sched_f[k];
  }
  c->t_end = sc->t_end > 0 ? sc->t_end / p->tau : 3.0;
  c->interval = sc->interval > 0 ? sc->interval / p->tau : c->t_end / 100;
  c->rtol = sc->rtol;
  c->atol = sc->atol;
  c->steady_tol = sc->steady_tol;
  if (sc->drive == WHIRL_DRIVE_AXIAL_TORQUE) { /* actuation B: the crank's rate is unknown */
    c->drive = WHIRL_DYN_AXIAL_TORQUE;
    c->torque = sc->tz != 0 ? sc->tz : sc->torque / p->torque_scale;
    c->step = sc->step > 0 ? sc->step / p->tau : 0;
  } else if (sc->drive == WHIRL_DRIVE_TRANSVERSE_TORQUE) { /* actuation A: couples on a pin */
    c->drive = WHIRL_DYN_TRANSVERSE_TORQUE;
    c->pin = 1;
    c->txy = sc->txy != 0 ? sc->txy : sc->torque / p->torque_scale;
  }
}

void whirl_run_estimate(const whirl_scene *sc, double *memory, double *disk)
{
  const double nodes = (double)sc->segments + 1, nb = sc->twist ? 5 : 4;
  const double unknowns = nb * sc->segments, band = 2 * 14 + 14 + 1;
  struct stat st;
  const double text = sc->source[0] != '\0' && stat(sc->source, &st) == 0 ? (double)st.st_size : 0;
  if (sc->model != WHIRL_MODEL_ROD) {
    *disk = 8 * 3 * (double)sc->frames * sc->points + 8 * ((double)sc->frames + sc->points) +
            FILE_HEADER_BYTES + text;
    *memory = *disk;
    return;
  }
  whirl_dyn_config c;
  config(sc, &c);
  /* the frames a run can store (the output loop's own count) */
  const long nframes = whirl_dyn_frame_count(&c);
  const size_t rows[4] = {3 * (size_t)(sc->segments + 1), (size_t)sc->segments,
                          sc->twist ? (size_t)sc->segments : 0, 1};
  /* /series: r, tension, twist and 11 numbers a frame (time, clamp angle
   * and rate, drift, torque, tilt, 5 observables), each its own dataset */
  double d = 0;
  for (int k = 0; k < 3; k++) {
    d += rows[k] > 0 ? (double)whirl_h5_append_bound(rows[k], (size_t)nframes) : 0;
  }
  d += 11 * (double)whirl_h5_append_bound(1, (size_t)nframes);
  /* /checkpoint: y and yp of the state (and the crank's angle and rate) */
  d += 2 * 8 * (unknowns + 2) + 2 * DATASET_BYTES;
  /* /xdmf: a view per frame of r, tension (and twist), connectivity, radius */
  d += (double)nframes * (2 + (sc->twist ? 1 : 0)) * VIEW_BYTES + 2 * DATASET_BYTES +
       8 * 3 * nodes;
  *disk = d + FILE_HEADER_BYTES + text + RESERVE_BYTES;
  /* nframes in memory, and the band matrices (IDA's with its pivoting
   * rows, whirl's copy, the initial solve's) and some 40 vectors */
  const double per_frame = 8 * (3 * nodes + (1 + (sc->twist ? 1 : 0)) * sc->segments + 11);
  *memory = (double)nframes * per_frame + 8 * unknowns * (3 * band + 40);
}

/* A whole dataset into a new array (*data, *count elements). */
static int read_all(const char *file, const char *path, double **data, size_t *count)
{
  double dummy;
  size_t n = 0;
  *data = NULL;
  if (whirl_h5_read(file, path, &dummy, 0, &n) != WHIRL_OK) {
    whirl_error_clear(); /* fails for want of room on purpose: it gives the count */
  }
  if (n == 0) {
    return whirl_error_set(WHIRL_EINVAL, "%s: %s is missing or empty", file, path);
  }
  if ((*data = malloc(n * sizeof **data)) == NULL) {
    return whirl_error_set(WHIRL_ENOMEM, "%s: no memory to read %s", file, path);
  }
  int st = whirl_h5_read(file, path, *data, n, count);
  if (st != WHIRL_OK) {
    free(*data);
    *data = NULL;
  }
  return st;
}

/* The first rows rows (of row doubles each) of a dataset into dst. */
static int read_rows(const char *file, const char *path, double *dst, size_t rows, size_t row)
{
  double *all;
  size_t n;
  int st = read_all(file, path, &all, &n);
  if (st != WHIRL_OK) {
    return st;
  }
  if (n < rows * row) {
    free(all);
    WHIRL_FAIL(WHIRL_EINVAL, "%s: %s has %zu values, fewer than the %zu frames of /series/time",
               file, path, n, rows);
  }
  memcpy(dst, all, rows * row * sizeof *dst);
  free(all);
  return WHIRL_OK;
}

/* The result of a finished file, read back: it is left as it is. */
static int finished(const char *out_path, frames *fr, whirl_run_result *res)
{
  static const char *const names[5] = {"/observables/Fz", "/observables/Tz",
                                       "/observables/Txy", "/observables/delta",
                                       "/observables/dtheta"};
  double v[5] = {0}, t = 0, steady = 0, dummy;
  size_t n = 0;
  for (int k = 0; k < 5; k++) {
    if (whirl_h5_read(out_path, names[k], &v[k], 1, &n) != WHIRL_OK) {
      return WHIRL_EINVAL;
    }
  }
  (void)whirl_h5_read(out_path, "/series/time", &dummy, 0, &n); /* the count, for want of room */
  if (whirl_h5_read_attr_double(out_path, "/solver", "t_final", &t) != WHIRL_OK ||
      whirl_h5_read_attr_double(out_path, "/solver", "steady", &steady) != WHIRL_OK ||
      whirl_h5_read_attr_double(out_path, "/observables", "sp", &res->obs.sp) != WHIRL_OK) {
    return WHIRL_EINVAL;
  }
  res->obs = (whirl_observables){res->obs.sp, v[0], v[1], v[2], v[3], v[4]};
  res->t_final = t;
  res->steady = steady != 0;
  res->frames = (int)n;
  res->already_complete = 1;
  (void)fr;
  return WHIRL_OK;
}

/* Where a resumed run restarts: the state (and its rates, when the file
 * has them), time and frames of the last checkpoint of out_path; the frames
 * up to it read back into memory (the file is then written anew). */
static int resume_from(const char *out_path, frames *fr, whirl_dyn_state *s, int n,
                       whirl_dyn_config *cfg)
{
  size_t got = 0, gotp = 0;
  double t = 0;
  int st;
  const int m = fr->m;
  if (fr->torque_mode &&
      (whirl_h5_read_attr_double(out_path, "/checkpoint", "omega", &s->omega) != WHIRL_OK ||
       whirl_h5_read_attr_double(out_path, "/checkpoint", "phi", &s->phi) != WHIRL_OK)) {
    return whirl_error_set(WHIRL_EINVAL, "%s: its checkpoint has no crank rate and angle to resume "
                           "from", out_path);
  }
  if ((st = whirl_h5_read(out_path, "/checkpoint/y", s->y, (size_t)m, &got)) != WHIRL_OK ||
      (st = whirl_h5_read_attr_double(out_path, "/checkpoint", "t", &t)) != WHIRL_OK) {
    return whirl_error_cause(WHIRL_EINVAL, "%s: no checkpoint to resume from", out_path);
  }
  /* files of older versions hold y of the rod alone, without yp: resumed
   * from y by a consistent initialisation */
  if (got != (size_t)m && got != (size_t)n) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s: the checkpoint has %zu unknowns, the scene %d", out_path, got, m);
  }
  double rates = 0; /* 1: yp are the state's rates (0: a first frame, not yet balanced) */
  s->have_yp = got == (size_t)m &&
               whirl_h5_read_attr_double(out_path, "/checkpoint", "rates", &rates) == WHIRL_OK &&
               rates == 1 &&
               whirl_h5_read(out_path, "/checkpoint/yp", s->yp, (size_t)m, &gotp) == WHIRL_OK &&
               gotp == (size_t)m;
  if (m > n && !s->have_yp) { /* the crank's angle and rate after the rod's unknowns */
    s->y[n] = s->phi;
    s->y[n + 1] = s->omega;
  }
  char buf[32];
  if (whirl_h5_read_attr_string(out_path, "/", "version", buf, sizeof buf) != WHIRL_OK) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s: not a whirl file", out_path);
  }
  /* the frames up to the checkpoint's time (the series are stored before
   * the checkpoint is written, so later frames may exist: they are dropped) */
  double *times = NULL;
  size_t nt = 0, nall = 0;
  if ((st = read_all(out_path, "/series/time", &times, &nall)) != WHIRL_OK) {
    return st;
  }
  while (nt < nall && times[nt] <= t * fr->tau * (1 + 1e-12)) {
    nt++;
  }
  free(times);
  if ((long)nt > fr->max_frames) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s: %zu frames, more than its scene's %ld", out_path, nt,
               fr->max_frames);
  }
  if (!reserve(fr, nt)) {
    WHIRL_FAIL(WHIRL_ENOMEM, "%s: no memory for its %zu frames", out_path, nt);
  }
  /* every series back into memory; the file is then written anew (under a
   * temporary name, renamed over this one at the first checkpoint), since a
   * file killed while it was written may read but not take appends */
  series_def tab[MAX_SERIES];
  const int nser = series_table(fr, tab);
  for (int k = 0; k < nser; k++) {
    if ((st = read_rows(out_path, tab[k].path, tab[k].data, nt, series_row(&tab[k]))) != WHIRL_OK) {
      return st;
    }
  }
  fr->n = (int)nt;
  fr->base = fr->flushed = 0;
  cfg->t_start = t;
  cfg->resumed = 1;
  if (!fr->torque_mode) { /* the prescribed rate and angle, from the schedule */
    s->omega = whirl_dyn_rate(cfg, t);
    s->phi = whirl_dyn_angle(cfg, t);
  }
  /* the checkpoint is the last frame's state until the run makes new ones */
  memcpy(fr->last_y, s->y, (size_t)m * sizeof *s->y);
  memcpy(fr->last_yp, s->have_yp ? s->yp : fr->zero, (size_t)m * sizeof *s->yp);
  fr->last_rates = s->have_yp;
  fr->last_t = t;
  fr->last_omega = s->omega;
  fr->last_phi = s->phi;
  fr->have_last = 1;
  return WHIRL_OK;
}

/* Actuation A from its steady state: the pinned rod under the couple of t = 0. */
static int pinned_steady(const whirl_rod_params *rp, const whirl_dyn_config *cfg, double *y, int n)
{
  whirl_steady *sd = whirl_steady_alloc(rp);
  if (sd == NULL) {
    WHIRL_FAIL(WHIRL_ENOMEM, "run: no memory for the steady state");
  }
  const double m[3] = {whirl_dyn_couple(cfg, 0), 0, 0};
  int st = whirl_steady_pinned(sd, cfg->sp, m);
  if (st == WHIRL_OK) {
    memcpy(y, whirl_steady_state(sd), (size_t)n * sizeof *y);
  } else {
    st = whirl_error_cause(st, "run: drive.start = steady");
  }
  whirl_steady_free(sd);
  return st;
}

/* Is the file at out_path a finished run (root attribute complete = 1)? */
static int is_complete(const char *out_path)
{
  double c = 0;
  return whirl_h5_read_attr_double(out_path, "/", "complete", &c) == WHIRL_OK && c == 1;
}

static int run_rod(const whirl_scene *sc, const char *out_path, const char *command,
                   whirl_progress_fn progress, void *progress_ctx, whirl_run_result *res,
                   int resume)
{
  const whirl_params *p = &sc->phys;
  whirl_rod_params rp = {sc->segments,
                         sc->twist,
                         p->drag_ratio,
                         p->psi,
                         p->eccentricity / p->length,
                         p->twist_stiffness / p->kappa,
                         p->zeta_r / (p->eta_perp * p->length * p->length)};
  whirl_dyn_config cfg;
  config(sc, &cfg);
  frames fr = {0};
  if (resume && is_complete(out_path)) { /* nothing to do: the file stays as it is */
    const int st = finished(out_path, &fr, res);
    return st == WHIRL_OK ? st
                          : whirl_error_set(st, "%s: complete = 1, but its results cannot be "
                                            "read back (%s)", out_path, whirl_error_message());
  }
  whirl_rod *rod = whirl_rod_alloc(&rp);
  const int n = rod ? whirl_rod_size(rod) : 0, m = rod ? whirl_dyn_state_size(rod, &cfg) : 1;
  whirl_dyn_state state = {malloc((size_t)m * sizeof(double)), calloc((size_t)m, sizeof(double)),
                           0, p->omega * p->tau, 0};
  fr.rod = rod;
  fr.cfg = &cfg;
  fr.nodes = sc->segments + 1;
  fr.segments = sc->segments;
  fr.tau = p->tau;
  fr.has_twist = sc->twist;
  fr.progress = progress;
  fr.pctx = progress_ctx;
  fr.wall0 = whirl_clock_now();
  fr.torque_mode = cfg.drive == WHIRL_DYN_AXIAL_TORQUE;
  fr.pin_mode = cfg.drive == WHIRL_DYN_TRANSVERSE_TORQUE;
  fr.m = m;
  fr.max_frames = whirl_dyn_frame_count(&cfg);
  fr.xmf_stale = out_path;
  fr.x = malloc(3 * (size_t)fr.nodes * sizeof *fr.x);
  fr.zero = calloc((size_t)m, sizeof *fr.zero);
  fr.last_y = malloc((size_t)m * sizeof *fr.last_y);
  fr.last_yp = malloc((size_t)m * sizeof *fr.last_yp);
  fr.ck_y = malloc((size_t)m * sizeof *fr.ck_y);
  fr.ck_yp = malloc((size_t)m * sizeof *fr.ck_yp);
  int st = WHIRL_OK;
  if (rod == NULL || !state.y || !state.yp || !fr.x || !fr.zero || !fr.last_y || !fr.last_yp ||
      !fr.ck_y || !fr.ck_yp) {
    st = whirl_error_set(WHIRL_ENOMEM, "run: no memory for a rod of %d segments", sc->segments);
  } else if (resume) {
    st = resume_from(out_path, &fr, &state, n, &cfg);
    if (st == WHIRL_OK) {
      st = open_rod(sc, out_path, command, &fr);
    }
  } else {
    whirl_rod_straight(rod, state.y); /* the pinned rod: along z (psi = 0) */
    if (fr.pin_mode && sc->start == 1) {
      st = pinned_steady(&rp, &cfg, state.y, n);
    }
    if (st == WHIRL_OK && out_path != NULL) {
      st = open_rod(sc, out_path, command, &fr);
    }
  }
  if (st == WHIRL_OK) {
    whirl_dyn_stats ds = {0};
    fr.last_ckpt = whirl_clock_now();
    st = whirl_dyn_integrate(rod, &cfg, &state, collect, &fr, &ds, &res->integrator);
    if (fr.oom) {
      st = whirl_error_set(WHIRL_ENOMEM, "run: no memory for frame %d", fr.n);
    } else if (fr.too_many) {
      st = whirl_error_set(WHIRL_ENUMERIC, "run: more than the %ld frames of t_end/interval: "
                           "stopped", fr.max_frames);
    } else if (fr.io_error) {
      st = WHIRL_EIO;
    }
    res->steps = ds.dae.steps;
    res->residual_evals = ds.dae.res_evals;
    res->jacobian_evals = ds.dae.jac_evals;
    res->nonlinear_failures = ds.dae.nonlin_fails;
    res->error_test_failures = ds.dae.err_test_fails;
    res->max_drift = ds.max_drift;
    for (int k = 0; k < fr.n; k++) { /* the earlier frames of a resumed run too */
      res->max_drift = fmax(res->max_drift, fr.drift[k]);
    }
    res->t_final = (fr.n > 0 ? fr.time[fr.n - 1] / p->tau : cfg.t_start) * p->tau;
    res->steady = ds.steady;
    res->frames = fr.base + fr.n;
    if (fr.n > 0) {
      const int k = fr.n - 1;
      const double sp_end = fr.torque_mode ? fabs(fr.rate[k] * p->tau)
                                           : fabs(whirl_dyn_rate(&cfg, fr.time[k] / p->tau));
      res->obs = (whirl_observables){sp_end,        fr.obs[0][k], fr.obs[1][k],
                                     fr.obs[2][k], fr.obs[3][k], fr.obs[4][k]};
    }
    if (fr.stopped && st == WHIRL_OK) {
      st = whirl_error_set(WHIRL_EINTR, "run: stopped at t = %.6g s (%d frames kept)",
                           res->t_final, res->frames);
    }
  }
  /* a finished run, and what an interrupted or failed one computed
   * (complete = 0), are closed cleanly; the checkpoints have kept them */
  if (fr.h != NULL) {
    res->wall_time = whirl_clock_now() - fr.wall0;
    const int ok = st == WHIRL_OK;
    const int wst = close_rod(sc, out_path, &fr, res, ok);
    if (ok) { /* the first error wins: a failure to close follows the run's */
      st = wst;
    } else if (wst == WHIRL_OK) {
      whirl_error_note("the frames so far are in %s (complete = 0)", out_path);
    }
  }
  frames_free(&fr);
  free(state.y);
  free(state.yp);
  whirl_rod_free(rod);
  return st;
}

int whirl_run_rod(const whirl_scene *sc, const char *out_path, const char *command,
                  whirl_progress_fn progress, void *progress_ctx, whirl_run_result *res)
{
  return run_rod(sc, out_path, command, progress, progress_ctx, res, 0);
}

int whirl_run_resume(const whirl_scene *sc, const char *out_path, const char *command,
                     whirl_progress_fn progress, void *progress_ctx, whirl_run_result *res)
{
  *res = (whirl_run_result){0};
  return run_rod(sc, out_path, command, progress, progress_ctx, res, 1);
}
