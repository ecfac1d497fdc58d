/* h5_file.c: the life of an HDF5 output file (include/whirl/h5.h): created
 * exclusively as "PATH.tmp.PID" (file locking where the filesystem has it),
 * published early or committed by an atomic rename to PATH, or aborted
 * (the temporary file removed); flushes; the disk reserve held beside a
 * growing file; and the error plumbing (HDF5's printing off, its innermost
 * reason in each message) shared with h5_data.c.  What goes into the file
 * (datasets, attributes, views) and reading back are in h5_data.c.
 */
#include "h5_impl.h"

#include "whirl/error.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>
#include <unistd.h>

#define REASON_MAX 256

static void release_reserve(whirl_h5 *h);

/* ---- errors ------------------------------------------------------------ */

/* HDF5 would print its error stack to stderr on every failure. */
static void dont_atexit(void) { (void)H5dont_atexit(); }

int whirl_h5i_quiet(void)
{
  /* no library cleanup at exit: a file whose close failed (a write error
   * HDF5 could not flush, e.g. a file-size limit) stays a half-closed
   * identifier that HDF5's exit handler would crash on (exit 139).  Only
   * effective before the library's first use, harmless after. */
  static once_flag once = ONCE_FLAG_INIT; /* threads of a sweep call it too */
  call_once(&once, dont_atexit);
  if (H5Eset_auto2(H5E_DEFAULT, NULL, NULL) < 0) {
    WHIRL_FAIL(WHIRL_EIO, "HDF5: cannot switch off automatic error printing");
  }
  return WHIRL_OK;
}

/* Keep the description of the innermost error (n == 0 walking upward). */
static herr_t reason_cb(unsigned n, const H5E_error2_t *e, void *data)
{
  char *buf = data;
  if (n == 0 && e->desc != NULL) {
    snprintf(buf, REASON_MAX, "%s", e->desc);
  }
  return 0;
}

/* HDF5's reason for the last failure, on one line ("" if none); a failed
 * system call (HDF5 reports "..., errno = 28, error message = '...', ...")
 * becomes its strerror text, e.g. "No space left on device". */
static void reason(char *buf)
{
  buf[0] = '\0';
  if (H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, reason_cb, buf) < 0) {
    buf[0] = '\0';
  }
  const char *e = strstr(buf, "errno = ");
  int code = 0;
  if (e != NULL && sscanf(e, "errno = %d", &code) == 1 && code > 0) {
    char what[64]; /* "file write failed", without the time, file and buffer details */
    const char *end = strstr(buf, ": time =");
    if (end == NULL) {
      end = strchr(buf, ',');
    }
    snprintf(what, sizeof what, "%.*s", end ? (int)(end - buf) : 40, buf);
    snprintf(buf, REASON_MAX, "%s: %s", what, strerror(code));
  }
  for (char *c = buf; *c != '\0'; c++) {
    if (*c == '\n' || *c == '\r') {
      *c = ' ';
    }
  }
}

/* Record WHIRL_EIO: "FILE: OBJ: what: reason".  Call it right after the
 * failing HDF5 call, before any other HDF5 call clears the error stack. */
int whirl_h5i_fail(const char *file, const char *obj, const char *fmt, ...)
{
  char what[256], why[REASON_MAX + 64];
  va_list ap;
  reason(why);
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  if (why[0] == '\0') {
    return whirl_error_set(WHIRL_EIO, "%s: %s: %s", file, obj, what);
  }
  return whirl_error_set(WHIRL_EIO, "%s: %s: %s: %s", file, obj, what, why);
}

/* A failed write or flush: the reserve goes, so that what follows (undoing
 * the failed step, closing) has room. */
int whirl_h5i_failing(whirl_h5 *h, int status)
{
  if (status == WHIRL_EIO && h != NULL) {
    h->failed = 1;
    release_reserve(h);
  }
  return status;
}

/* ---- the file ---------------------------------------------------------- */

static void release_reserve(whirl_h5 *h)
{
  if (h->reserve >= 0) {
    (void)close(h->reserve);
    h->reserve = -1;
  }
}

static void handle_free(whirl_h5 *h)
{
  release_reserve(h);
  free(h->path);
  free(h->tmp);
  free(h);
}

/* A handle with the final and temporary names, file not yet open. */
static int handle_alloc(const char *path, whirl_h5 **out)
{
  size_t cap = strlen(path) + sizeof ".tmp." + 3 * sizeof(long);
  whirl_h5 *h = calloc(1, sizeof *h);
  if (h != NULL) {
    h->path = malloc(strlen(path) + 1);
    h->tmp = malloc(cap);
  }
  if (h == NULL || h->path == NULL || h->tmp == NULL) {
    if (h != NULL) {
      handle_free(h);
    }
    WHIRL_FAIL(WHIRL_ENOMEM, "%s: out of memory", path);
  }
  memcpy(h->path, path, strlen(path) + 1);
  snprintf(h->tmp, cap, "%s.tmp.%ld", path, (long)getpid());
  h->file = H5I_INVALID_HID;
  h->reserve = -1;
  *out = h;
  return WHIRL_OK;
}

/* Lock the file, but tolerate filesystems without locks (HDF5 >= 1.10.7). */
static herr_t fapl_locking(hid_t fapl)
{
#if H5_VERSION_GE(1, 10, 7)
  return H5Pset_file_locking(fapl, 1, 1);
#else
  (void)fapl;
  return 0;
#endif
}

/* File access: close every open object with the file (so commit and abort
 * always release it) and use the 1.8 format, which stores large attributes
 * such as the scene text densely. */
static int fapl_make(const char *path, hid_t *out)
{
  *out = H5Pcreate(H5P_FILE_ACCESS);
  if (*out < 0) {
    return whirl_h5i_fail(path, "/", "cannot create a file access property list");
  }
  if (H5Pset_fclose_degree(*out, H5F_CLOSE_STRONG) < 0 ||
      H5Pset_libver_bounds(*out, H5F_LIBVER_V18, H5F_LIBVER_LATEST) < 0 ||
      fapl_locking(*out) < 0) {
    int status = whirl_h5i_fail(path, "/", "cannot set file access properties");
    (void)H5Pclose(*out);
    return status;
  }
  return WHIRL_OK;
}

static int file_create(whirl_h5 *h)
{
  hid_t fapl;
  int status = fapl_make(h->path, &fapl);
  if (status != WHIRL_OK) {
    return status;
  }
  errno = 0;
  h->file = H5Fcreate(h->tmp, H5F_ACC_EXCL, H5P_DEFAULT, fapl);
  if (h->file < 0 && errno != 0) {
    status = whirl_error_set(WHIRL_EIO, "%s: cannot create: %s (temporary file %s)", h->path,
                             strerror(errno), h->tmp);
  } else if (h->file < 0) {
    status = whirl_h5i_fail(h->path, h->tmp, "cannot create");
  }
  if (H5Pclose(fapl) < 0 && status == WHIRL_OK) {
    status = whirl_h5i_fail(h->path, "/", "cannot close a property list");
  }
  return status;
}

int whirl_h5_create(whirl_h5 **out, const char *path)
{
  whirl_h5 *h = NULL;
  int status;
  if (out == NULL || !nonempty(path)) {
    WHIRL_FAIL(WHIRL_EINVAL, "whirl_h5_create: NULL handle pointer or empty path");
  }
  *out = NULL;
  status = whirl_h5i_quiet();
  if (status == WHIRL_OK) {
    status = handle_alloc(path, &h);
  }
  if (status != WHIRL_OK) {
    return status;
  }
  status = file_create(h);
  if (status != WHIRL_OK) {
    if (h->file >= 0) {
      (void)H5Fclose(h->file);
      unlink(h->tmp);
    }
    handle_free(h);
    return status;
  }
  *out = h;
  return WHIRL_OK;
}

/* Close h's file, the reserve first (its room is for this last flush).
 * H5F_CLOSE_STRONG (fapl_make) closes every object of the file with it. */
static int close_file(whirl_h5 *h)
{
  release_reserve(h);
  if (h->file < 0) {
    return WHIRL_OK;
  }
  const herr_t e = H5Fclose(h->file);
  h->file = H5I_INVALID_HID;
  return e < 0 ? whirl_h5i_fail(h->path, "/", "cannot close %s", h->published ? h->path : h->tmp)
               : WHIRL_OK;
}

int whirl_h5_commit(whirl_h5 *h)
{
  int status = WHIRL_OK;
  if (h == NULL) {
    WHIRL_FAIL(WHIRL_EINVAL, "whirl_h5_commit: NULL handle");
  }
  (void)whirl_h5i_quiet();
  if ((status = close_file(h)) != WHIRL_OK) {
    if (!h->published) {
      unlink(h->tmp);
    }
  } else if (!h->published && rename(h->tmp, h->path) != 0) {
    status = whirl_error_set(WHIRL_EIO, "%s: cannot rename %s to it: %s (data kept in %s)",
                             h->path, h->tmp, strerror(errno), h->tmp);
  }
  handle_free(h);
  return status;
}

void whirl_h5_abort(whirl_h5 *h)
{
  if (h == NULL) {
    return;
  }
  (void)whirl_h5i_quiet();
  (void)close_file(h);
  if (!h->published) {
    unlink(h->tmp);
  }
  handle_free(h);
}

/* ---- growing files (long runs) ----------------------------------------- */

int whirl_h5_reserve(whirl_h5 *h, size_t bytes)
{
  const char *name = h->published ? h->path : h->tmp;
  const char *slash = strrchr(name, '/');
  char dir[4096];
  snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - name) + 1 : 1, slash ? name : ".");
  release_reserve(h);
  if (bytes == 0) {
    return WHIRL_OK;
  }
#ifdef O_TMPFILE
  h->reserve = open(dir, O_TMPFILE | O_RDWR, 0600);
#endif
  if (h->reserve < 0) { /* no O_TMPFILE here: a named file, unlinked at once */
    char tmpl[4200];
    snprintf(tmpl, sizeof tmpl, "%s.reserve.XXXXXX", name);
    h->reserve = mkstemp(tmpl);
    if (h->reserve >= 0) {
      unlink(tmpl);
    }
  }
  if (h->reserve < 0) {
    WHIRL_FAIL(WHIRL_EIO, "%s: cannot reserve disk space beside it: %s", h->path, strerror(errno));
  }
  const int e = posix_fallocate(h->reserve, 0, (off_t)bytes);
  if (e != 0) {
    release_reserve(h);
    WHIRL_FAIL(WHIRL_EIO, "%s: cannot reserve %zu bytes beside it: %s", h->path, bytes,
               strerror(e));
  }
  return WHIRL_OK;
}

int whirl_h5_failed(const whirl_h5 *h) { return h->failed; }

int whirl_h5_publish(whirl_h5 *h)
{
  if (h->published) {
    return WHIRL_OK;
  }
  (void)whirl_h5i_quiet();
  if (H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0) {
    return whirl_h5i_failing(h, whirl_h5i_fail(h->path, "/", "cannot flush"));
  }
  if (rename(h->tmp, h->path) != 0) {
    WHIRL_FAIL(WHIRL_EIO, "%s: cannot rename %s to it: %s", h->path, h->tmp, strerror(errno));
  }
  h->published = 1;
  return WHIRL_OK;
}

int whirl_h5_flush(whirl_h5 *h)
{
  (void)whirl_h5i_quiet();
  if (H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0) {
    return whirl_h5i_failing(h, whirl_h5i_fail(h->path, "/", "cannot flush"));
  }
  return WHIRL_OK;
}
