/* whirl/series.h: the file of a rod run (docs/output.md) — the frames of
 * the run in memory and their home in HDF5: the extendable /series
 * datasets (appended as the run goes), /checkpoint, /solver, the XDMF views
 * and file, and the stored /scene, /observables and /series read back to
 * resume a run.  Every HDF5 path of a rod run's file is named here (the
 * root, /scene and /params by whirl/output.h). */
#ifndef WHIRL_SERIES_H
#define WHIRL_SERIES_H

#include <stddef.h>

#include "whirl/h5.h"
#include "whirl/run.h"
#include "whirl/scene.h"

/* The frames of a run, in growing arrays: time [s], r (lab frame, over L),
 * tension, twist (has_twist), the five observables, clamp angle and rate
 * [rad/s], drift, torque, tilt, sp (the rate as a Sperm number, rate tau),
 * curvature (N+1 a frame, over 1/L) and velocity (lab frame, (N+1) x 3 a
 * frame, L/s); n frames held, room for cap. */
typedef struct {
  int nodes, segments, has_twist;
  int torque_mode; /* actuation B: /series/torque is the applied axial torque */
  int pin_mode;    /* actuation A: /series/torque (the amplitude) and /series/tilt */
  double tau;      /* the time unit of the rod [s] (/series attribute tau) */
  int n, cap;
  double *time, *r, *tension, *twist, *obs[5], *angle, *rate, *drift, *torque, *tilt;
  double *sp, *curvature, *velocity;
} whirl_series;

/* The disk space an output file holds in reserve as it grows
 * (whirl_h5_reserve): the close's rollback and flush of metadata, besides
 * the checkpoint (written in place). */
#define WHIRL_SERIES_RESERVE_BYTES (128 * 1024)

/* Room for need frames (doubling, from 64): 1, or 0 when out of memory
 * (no message: the caller says which frame). */
int whirl_series_reserve(whirl_series *s, size_t need);
void whirl_series_free(whirl_series *s);

/* A new output file (whirl_h5_create) with its disk reserve, root
 * (complete = 0), /scene and /params, and /series's attribute tau. */
int whirl_series_create(whirl_h5 **h, const char *out_path, const whirl_scene *sc,
                        const char *command, const whirl_series *s);

/* The frames [from, s->n) appended to /series and flushed. */
int whirl_series_append(whirl_h5 *h, const whirl_series *s, int from);

/* Every /series dataset cut back to rows frames (after a failed write). */
void whirl_series_truncate(whirl_h5 *h, const whirl_series *s, int rows);

/* The state of the integrator at a stored frame (m unknowns y and their
 * rates yp, rates = 1 when yp are the state's rates), in the rod's units,
 * and the frames stored up to it. */
typedef struct {
  int m;
  double *y, *yp;
  int rates;
  double t, omega, phi;
} whirl_series_state;

/* /checkpoint: state c, frames stored; written in place and flushed. */
int whirl_series_checkpoint(whirl_h5 *h, const whirl_series_state *c, int frames);

/* /solver: the integrator's statistics of res. */
int whirl_series_solver(whirl_h5 *h, const whirl_run_result *res);

/* The XDMF views of the frames stored (into h, before its commit); after
 * the commit, the XDMF file beside out_path (times read back from it);
 * whirl_series_xmf_remove removes it (an old one points at frames gone). */
int whirl_series_xdmf_views(whirl_h5 *h, const whirl_series *s, int frames, double radius);
int whirl_series_xdmf_write(const char *out_path, const whirl_series *s, int frames);
void whirl_series_xmf_remove(const char *out_path);

/* ---- reading a file back, to resume it ---- */

/* The scene a run was made with: the text of /scene, the overrides stored
 * beside it, then the nsets "SECTION.KEY=VALUE" given now (as --set). */
int whirl_series_scene(const char *file, whirl_scene *sc, const char *const *sets, int nsets);

/* Is file a finished run (root attribute complete = 1)? */
int whirl_series_complete(const char *file);

/* The results of a finished file (observables, t_final, steady, frames). */
int whirl_series_finished(const char *file, whirl_run_result *res);

/* The last checkpoint of file into c (c->m doubles y, yp; its t; with
 * s->torque_mode its omega and phi, else they are left as they are).  n:
 * the rod's own unknowns, for files of older versions that hold those
 * alone, without yp: then c->rates = 0 and y[n], y[n + 1] are set to phi,
 * omega when m > n. */
int whirl_series_read_checkpoint(const char *file, const whirl_series *s, int n,
                                 whirl_series_state *c);

/* The frames of file up to time t_end [s] back into s (s->n of them, at
 * most max_frames).  A file of an older version lacks /series/sp,
 * /series/curvature and /series/velocity: those frames are read as NaN
 * (the caller derives sp and the curvature from the rate and r). */
int whirl_series_read(const char *file, whirl_series *s, double t_end, long max_frames);

#endif
