/* whirl/xdmf.h: an XDMF file beside an HDF5 output, so that ParaView (both
 * its XDMF3 reader and its legacy XDMF reader) opens the filament's motion:
 * per time one unstructured grid of `nodes` points and nodes - 1 two-node
 * line cells (the segments), with point and cell arrays.
 *
 * XDMF names a whole HDF5 dataset per grid (no HyperSlab: ParaView's XDMF3
 * reader reads those as empty arrays).  So every per-frame dataset SRC
 * (frames x ...) gets views, one virtual dataset per frame, /xdmf/SRC/k
 * (whirl_xdmf_views, docs/output.md "XDMF"); the data is stored once. */
#ifndef WHIRL_XDMF_H
#define WHIRL_XDMF_H

#include <stddef.h>

#include "whirl/h5.h"

typedef enum { WHIRL_XDMF_POINT, WHIRL_XDMF_CELL } whirl_xdmf_center;

typedef struct {
  const char *name;   /* the array's name in ParaView */
  const char *src;    /* the HDF5 dataset: frames x (nodes or nodes - 1) [x 3] */
  whirl_xdmf_center center;
  int components;     /* 1 (scalar) or 3 (vector) */
} whirl_xdmf_array;

enum { WHIRL_XDMF_MAX_ARRAYS = 8 };

/* What the XDMF file describes: the positions dataset geometry (frames x
 * nodes x 3), `frames` times, arrays; with_radius: the point array "radius"
 * (/xdmf/radius, the same at every time) for ParaView's Tube filter. */
typedef struct {
  const char *geometry;
  int nodes, frames;
  const double *times;
  whirl_xdmf_array array[WHIRL_XDMF_MAX_ARRAYS];
  int narrays;
  int with_radius;
} whirl_xdmf;

/* The views the XDMF file reads, into the open file h (after the last
 * frame, before the commit): /xdmf/SRC/k for the frames of the geometry and
 * of every array, /xdmf/connectivity (nodes - 1 x 2, segment j joins nodes j
 * and j + 1) and, with_radius, /xdmf/radius (nodes values, each `radius`, in
 * the units of the geometry). */
int whirl_xdmf_views(whirl_h5 *h, const whirl_xdmf *x, double radius);

/* Writes OUT.xmf beside h5_path OUT.h5 (".xmf" for a final ".h5", else
 * added), through a temporary name and a rename; it names the HDF5 file by
 * its base name (same folder, so the pair can be moved together). */
int whirl_xdmf_write(const char *h5_path, const whirl_xdmf *x);

/* A file with /shape (docs/output.md): the views of /shape/r (into h,
 * before its commit), and after the commit its XDMF file (times k/frames,
 * in periods). */
int whirl_xdmf_shape_views(whirl_h5 *h, int frames, int points);
int whirl_xdmf_shape_write(const char *h5_path, int frames, int points);

#endif
