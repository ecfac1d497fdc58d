/* run_rod.c: a scene with model = rod: the time integration of the rod from
 * rest (straight along the clamp), frames collected and written to HDF5
 * (docs/output.md, /series) with an XDMF file beside it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "whirl/dynamics.h"
#include "whirl/error.h"
#include "whirl/h5.h"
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
  double *last_y; /* the state of the last frame collected, and its time, rate, angle */
  double last_t, last_omega, last_phi;
  int have_last;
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
  int flushed;        /* frames in the file already (before this process: resumed) */
  int base;           /* frames in the file before this process started */
  double last_ckpt;   /* wall time of the last checkpoint */
  int io_error;
} frames;

static int checkpoint(frames *fr);

/* A checkpoint (frames appended, the state saved, the file flushed) every
 * CKPT_FRAMES frames or CKPT_WALL seconds: a killed run loses at most that. */
#define CKPT_FRAMES 50
#define CKPT_WALL 2.0

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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
  if (!reserve(fr, (size_t)fr->n + 1)) {
    fr->oom = 1;
    return 1;
  }
  const int k = fr->n++;
  const double c = cos(f->phi), s = sin(f->phi);
  memcpy(fr->last_y, f->y, (size_t)whirl_rod_size(fr->rod) * sizeof *f->y);
  fr->last_t = f->t;
  fr->last_omega = f->omega;
  fr->last_phi = f->phi;
  fr->have_last = 1;
  whirl_rod_positions(fr->rod, f->y, fr->x);
  for (int i = 0; i < fr->nodes; i++) { /* to the lab frame */
    const double *p = fr->x + 3 * i;
    double *q = fr->r + ((size_t)k * (size_t)fr->nodes + (size_t)i) * 3;
    q[0] = c * p[0] - s * p[1];
    q[1] = s * p[0] + c * p[1];
    q[2] = p[2];
  }
  whirl_rod_tensions(fr->rod, f->y, fr->tension + (size_t)k * (size_t)fr->segments);
  if (fr->has_twist) {
    whirl_rod_twist(fr->rod, f->y, fr->twist + (size_t)k * (size_t)fr->segments);
  }
  whirl_observables o;
  whirl_rod_observables(fr->rod, f->omega, f->y, f->yp, &o);
  const double v[5] = {o.fz, o.tz, o.txy, o.delta, o.dtheta};
  for (int j = 0; j < 5; j++) {
    fr->obs[j][k] = v[j];
  }
  fr->time[k] = f->t * fr->tau;
  fr->angle[k] = f->phi;
  fr->rate[k] = f->omega / fr->tau;
  fr->drift[k] = f->drift;
  fr->torque[k] = fr->pin_mode ? whirl_dyn_couple(fr->cfg, f->t) : fr->applied;
  fr->tilt[k] = fr->pin_mode ? whirl_rod_base_tilt(fr->rod, f->y) : 0;
  if (fr->h != NULL && (k == 0 || fr->n - (fr->flushed - fr->base) >= CKPT_FRAMES ||
                        now() - fr->last_ckpt >= CKPT_WALL)) {
    if (checkpoint(fr) != WHIRL_OK) {
      fr->io_error = 1;
      return 1;
    }
  }
  if (fr->progress != NULL) {
    const double done = f->t / fr->cfg->t_end, spent = now() - fr->wall0;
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
  free(fr->last_y);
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
                        "tension of each segment (the length constraints' multipliers)"};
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
  for (int j = 0; j < 5; j++) {
    t[k++] = (series_def){names[j], fr->obs[j], 1, {0, 0}, units[j], NULL};
  }
  return k;
}

/* Doubles per frame of a series. */
static size_t series_row(const series_def *d)
{
  return d->rank == 1 ? 1 : d->rank == 2 ? d->dims[0] : d->dims[0] * d->dims[1];
}

/* The frames [fr->flushed - fr->base, fr->n) of memory appended to /series. */
static int append_series(frames *fr)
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
  fr->flushed = fr->base + fr->n;
  return WHIRL_OK;
}

/* Frames to the file, the state at frame time t (tau) to /checkpoint, flush,
 * and the file under its final name from the first checkpoint on. */
/* The frames so far to /series and the last frame's state to /checkpoint. */
static int save_state(frames *fr)
{
  const size_t n = (size_t)whirl_rod_size(fr->rod);
  int st;
  if ((st = append_series(fr)) || !fr->have_last) {
    return st;
  }
  if ((st = whirl_h5_replace(fr->h, "/checkpoint/y", 1, &n, fr->last_y, NULL,
                             "the state in the clamp's frame")) ||
      (st = whirl_h5_attr_double(fr->h, "/checkpoint", "t", fr->last_t)) ||
      (st = whirl_h5_attr_double(fr->h, "/checkpoint", "omega", fr->last_omega)) ||
      (st = whirl_h5_attr_double(fr->h, "/checkpoint", "phi", fr->last_phi)) ||
      (st = whirl_h5_attr_int(fr->h, "/checkpoint", "frames", fr->flushed))) {
    return st;
  }
  return WHIRL_OK;
}

/* save_state (collect() has kept the frame as the last one), flush, publish. */
static int checkpoint(frames *fr)
{
  int st;
  if ((st = save_state(fr)) || (st = whirl_h5_flush(fr->h)) || (st = whirl_h5_publish(fr->h))) {
    return st;
  }
  fr->last_ckpt = now();
  return WHIRL_OK;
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
  if ((st = whirl_output_root(fr->h, "rod", command, 0)) ||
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

static int xdmf_views(const whirl_scene *sc, const frames *fr)
{
  whirl_xdmf x;
  xdmf_describe(fr, &x, NULL, fr->flushed);
  return whirl_xdmf_views(fr->h, &x, sc->phys.radius / sc->phys.length);
}

/* The rest of the frames, observables, solver, complete; close; XDMF. */
static int close_rod(const whirl_scene *sc, const char *out_path, frames *fr,
                     const whirl_run_result *res, int complete)
{
  int st;
  /* the last frame's state too: a finished or stopped file can be resumed */
  if ((st = save_state(fr)) || (st = whirl_output_observables(fr->h, &res->obs, &sc->phys)) ||
      (st = write_solver(fr->h, res)) ||
      (st = whirl_h5_attr_int(fr->h, "/", "complete", complete)) ||
      (st = xdmf_views(sc, fr))) {
    whirl_h5_commit(fr->h);
    fr->h = NULL;
    return st;
  }
  st = whirl_h5_commit(fr->h);
  fr->h = NULL;
  if (st != WHIRL_OK) {
    return st;
  }
  /* the XDMF lists every frame of the file, resumed runs' earlier ones too */
  double *times = malloc((size_t)fr->flushed * sizeof *times);
  size_t nt = 0;
  if (times == NULL ||
      whirl_h5_read(out_path, "/series/time", times, (size_t)fr->flushed, &nt) != WHIRL_OK) {
    free(times);
    return whirl_error_set(WHIRL_EIO, "%s: cannot read the times back for the XDMF", out_path);
  }
  whirl_xdmf x;
  xdmf_describe(fr, &x, times, (int)nt);
  st = whirl_xdmf_write(out_path, &x);
  free(times);
  return st;
}

void whirl_run_estimate(const whirl_scene *sc, double *memory, double *disk)
{
  const whirl_params *p = &sc->phys;
  const double nodes = (double)sc->segments + 1, nb = sc->twist ? 5 : 4;
  const double unknowns = nb * sc->segments, band = 2 * 14 + 14 + 1;
  double nframes;
  if (sc->model == WHIRL_MODEL_ROD) {
    const double t_end = sc->t_end > 0 ? sc->t_end : 3 * p->tau;
    const double interval = sc->interval > 0 ? sc->interval : t_end / 100;
    nframes = t_end / interval + 2;
  } else {
    nframes = sc->frames;
  }
  /* per frame: positions, tensions, twist, 5 observables and 4 more */
  const double per_frame = 8 * (3 * nodes + 2 * sc->segments + 9);
  *disk = nframes * (sc->model == WHIRL_MODEL_ROD ? per_frame : 8 * 3 * (double)sc->points);
  /* frames in memory, and the band matrices (IDA's with its pivoting
   * rows, whirl's copy, the initial solve's) and some 40 vectors */
  *memory = *disk + 8 * unknowns * (3 * band + 40);
  if (sc->model != WHIRL_MODEL_ROD) {
    *memory = *disk;
  }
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
}

/* A torque-driven frame into the frames of the speed-driven runs. */
static int collect_torque(void *ctx, const whirl_torque_frame *f)
{
  frames *fr = ctx;
  const int n = whirl_rod_size(fr->rod);
  double *zero = NULL;
  const double *yp = f->yp;
  if (yp == NULL) {
    zero = calloc((size_t)n, sizeof *zero);
    if (zero == NULL) {
      fr->oom = 1;
      return 1;
    }
    yp = zero;
  }
  fr->applied = f->tz_applied;
  whirl_dyn_frame g = {f->t, f->phi, f->omega, f->y, yp, whirl_rod_drift(fr->rod, f->y)};
  const int r = collect(ctx, &g);
  free(zero);
  return r;
}

/* A whole dataset into a new array (*data, *count elements). */
static int read_all(const char *file, const char *path, double **data, size_t *count)
{
  double dummy;
  size_t n = 0;
  *data = NULL;
  (void)whirl_h5_read(file, path, &dummy, 0, &n); /* fails for want of room, gives the count */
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

/* Where a resumed run restarts: the state, time and frame count of the last
 * checkpoint of out_path; the file opened for appending, cut to them. */
static int resume_from(const char *out_path, frames *fr, double *y, int n, whirl_dyn_config *cfg,
                       double *omega, double *phi)
{
  size_t got = 0;
  double t = 0;
  int st;
  if (fr->torque_mode &&
      (whirl_h5_read_attr_double(out_path, "/checkpoint", "omega", omega) != WHIRL_OK ||
       whirl_h5_read_attr_double(out_path, "/checkpoint", "phi", phi) != WHIRL_OK)) {
    return whirl_error_set(WHIRL_EINVAL, "%s: its checkpoint has no crank rate and angle to resume "
                           "from", out_path);
  }
  if ((st = whirl_h5_read(out_path, "/checkpoint/y", y, (size_t)n, &got)) != WHIRL_OK ||
      (st = whirl_h5_read_attr_double(out_path, "/checkpoint", "t", &t)) != WHIRL_OK) {
    char why[512]; /* the message is rewritten from itself: copy it first */
    snprintf(why, sizeof why, "%s", whirl_error_message());
    return whirl_error_set(WHIRL_EINVAL, "%s: no checkpoint to resume from (%s)", out_path, why);
  }
  if (got != (size_t)n) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s: the checkpoint has %zu unknowns, the scene %d", out_path, got, n);
  }
  char buf[32];
  if (whirl_h5_read_attr_string(out_path, "/", "version", buf, sizeof buf) != WHIRL_OK) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s: not a whirl file", out_path);
  }
  /* the frames up to the checkpoint's time (the series are appended before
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
    *omega = whirl_dyn_rate(cfg, t);
    *phi = whirl_dyn_angle(cfg, t);
  }
  /* the checkpoint is the last frame's state until the run makes new ones */
  memcpy(fr->last_y, y, (size_t)n * sizeof *y);
  fr->last_t = t;
  fr->last_omega = *omega;
  fr->last_phi = *phi;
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
    char why[768];
    snprintf(why, sizeof why, "%s", whirl_error_message());
    st = whirl_error_set(st, "run: drive.start = steady: %s", why);
  }
  whirl_steady_free(sd);
  return st;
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
  whirl_rod *rod = whirl_rod_alloc(&rp);
  const int n = rod ? whirl_rod_size(rod) : 0;
  double *y = rod ? malloc((size_t)n * sizeof *y) : NULL;
  frames fr = {0};
  fr.rod = rod;
  fr.cfg = &cfg;
  fr.nodes = sc->segments + 1;
  fr.segments = sc->segments;
  fr.tau = p->tau;
  fr.has_twist = sc->twist;
  fr.progress = progress;
  fr.pctx = progress_ctx;
  fr.wall0 = now();
  fr.torque_mode = sc->drive == WHIRL_DRIVE_AXIAL_TORQUE;
  fr.pin_mode = sc->drive == WHIRL_DRIVE_TRANSVERSE_TORQUE;
  if (fr.pin_mode) {
    cfg.pin = 1;
    cfg.txy = sc->txy != 0 ? sc->txy : sc->torque / p->torque_scale;
  }
  /* actuation B: the crank's rate (a start; IDA balances it) and angle;
   * cfg.sp is then the nominal torque over kappa/L, the schedule its factor */
  double om = p->omega * p->tau, phi = 0;
  if (fr.torque_mode) {
    cfg.sp = sc->tz != 0 ? sc->tz : sc->torque / p->torque_scale;
  }
  fr.x = malloc(3 * (size_t)fr.nodes * sizeof *fr.x);
  fr.last_y = malloc((size_t)(n > 0 ? n : 1) * sizeof *fr.last_y);
  int st = WHIRL_OK;
  if (rod == NULL || y == NULL || fr.x == NULL || fr.last_y == NULL) {
    st = whirl_error_set(WHIRL_ENOMEM, "run: no memory for a rod of %d segments", sc->segments);
  } else if (resume) {
    st = resume_from(out_path, &fr, y, n, &cfg, &om, &phi);
    if (st == WHIRL_OK && fr.torque_mode && sc->step > 0) {
      st = whirl_error_set(WHIRL_EINVAL, "%s: resuming a backward-Euler run (numerics.step) is not "
                           "implemented; without numerics.step the run uses IDA and resumes",
                           out_path);
    }
    if (st == WHIRL_OK) {
      st = open_rod(sc, out_path, command, &fr);
    }
  } else {
    whirl_rod_straight(rod, y); /* the pinned rod: along z (psi = 0) */
    if (fr.pin_mode && sc->start == 1) {
      st = pinned_steady(&rp, &cfg, y, n);
    }
    if (st == WHIRL_OK && out_path != NULL) {
      st = open_rod(sc, out_path, command, &fr);
    }
  }
  if (st == WHIRL_OK) {
    whirl_dyn_stats ds = {0};
    fr.last_ckpt = now();
    res->integrator = fr.torque_mode && sc->step > 0
                          ? "backward Euler (fixed step, halved where Newton fails), bordered LU"
                      : fr.torque_mode ? "SUNDIALS IDA (BDF), bordered banded LU (LAPACK)"
                                       : "SUNDIALS IDA (BDF), banded LU (LAPACK)";
    if (fr.torque_mode && sc->step > 0) { /* fixed-step backward Euler */
      const double h = sc->step / p->tau;
      st = whirl_torque_run_schedule(rod, &cfg, h, y, &om, collect_torque, &fr);
      ds.t_final = fr.n > 0 ? fr.time[fr.n - 1] / p->tau : 0;
      ds.dae.steps = (long)lround(ds.t_final / h);
      for (int k = 0; k < fr.n; k++) {
        ds.max_drift = fmax(ds.max_drift, fr.drift[k]);
      }
    } else if (fr.torque_mode) {
      st = whirl_torque_dae_run(rod, &cfg, y, &om, &phi, collect_torque, &fr, &ds);
      for (int k = 0; k < fr.n; k++) {
        ds.max_drift = fmax(ds.max_drift, fr.drift[k]);
      }
    } else {
      st = whirl_dyn_run(rod, &cfg, y, collect, &fr, &ds);
    }
    if (fr.oom) {
      st = whirl_error_set(WHIRL_ENOMEM, "run: no memory for frame %d", fr.n);
    } else if (fr.io_error) {
      st = WHIRL_EIO;
    }
    res->steps = ds.dae.steps;
    res->residual_evals = ds.dae.res_evals;
    res->jacobian_evals = ds.dae.jac_evals;
    res->nonlinear_failures = ds.dae.nonlin_fails;
    res->error_test_failures = ds.dae.err_test_fails;
    res->max_drift = ds.max_drift;
    res->t_final = (fr.n > 0 ? fr.time[fr.n - 1] / p->tau : cfg.t_start) * p->tau;
    res->steady = ds.steady;
    res->frames = fr.base + fr.n;
    if (fr.n > 0) {
      const int k = fr.n - 1;
      const double sp_end = fr.torque_mode ? fabs(fr.rate[k] * p->tau)
                                           : fabs(whirl_dyn_rate(&cfg, ds.t_final));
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
    char why[1024];
    snprintf(why, sizeof why, "%s", whirl_error_message());
    res->wall_time = now() - fr.wall0;
    const int ok = st == WHIRL_OK;
    const int wst = close_rod(sc, out_path, &fr, res, ok);
    if (wst != WHIRL_OK) {
      st = wst;
    } else if (!ok) {
      whirl_error_set(st, "%s; the frames so far are in %s (complete = 0)", why, out_path);
    }
  }
  frames_free(&fr);
  free(y);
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
