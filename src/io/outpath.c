/* outpath.c: checks and lock of an output path (whirl/outpath.h). */
#include "whirl/outpath.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "whirl/error.h"
#include "whirl/lock.h"

int whirl_outpath_xmf(const char *path, char *buf, size_t cap)
{
  const size_t len = strlen(path);
  const int keep = (int)(len > 3 && strcmp(path + len - 3, ".h5") == 0 ? len - 3 : len);
  const int n = snprintf(buf, cap, "%.*s.xmf", keep, path);
  return n >= 0 && (size_t)n < cap ? 0 : -1;
}

static const char *type_name(mode_t m)
{
  return S_ISDIR(m)    ? "a directory"
         : S_ISCHR(m)  ? "a character device"
         : S_ISBLK(m)  ? "a block device"
         : S_ISFIFO(m) ? "a FIFO"
         : S_ISSOCK(m) ? "a socket"
                       : "not a regular file";
}

/* The directory holding path ("." for a bare name). */
static void parent_of(const char *path, char *buf, size_t cap)
{
  const char *slash = strrchr(path, '/');
  if (slash == NULL) {
    snprintf(buf, cap, ".");
  } else if (slash == path) {
    snprintf(buf, cap, "/");
  } else {
    snprintf(buf, cap, "%.*s", (int)(slash - path), path);
  }
}

/* One file to be written: what (e.g. "its XDMF file X") names it when it
 * is not the output itself; messages are "LABEL OUT[: WHAT]: why". */
static int check_one(const char *label, const char *out, const char *file, const char *what,
                     unsigned flags, const char *const *inputs, int ninputs)
{
  struct stat ls, ts;
  char dir[WHIRL_OUTPATH_MAX + 8], subj[2 * WHIRL_OUTPATH_MAX + 64];
  snprintf(subj, sizeof subj, "%s%s%s", out, what ? ": " : "", what ? what : "");
  if (lstat(file, &ls) == 0) {
    if (S_ISLNK(ls.st_mode)) {
      if (!(flags & WHIRL_OUTPATH_FORCE)) {
        WHIRL_FAIL(WHIRL_EINVAL, "%s %s: is a symbolic link; refused (--force to write it)",
                   label, subj);
      }
      if (stat(file, &ts) == 0 && !S_ISREG(ts.st_mode)) {
        WHIRL_FAIL(WHIRL_EINVAL, "%s %s: is a symbolic link to %s; refused", label, subj,
                   type_name(ts.st_mode));
      }
    } else if (!S_ISREG(ls.st_mode)) {
      WHIRL_FAIL(WHIRL_EINVAL, "%s %s: is %s; refused", label, subj, type_name(ls.st_mode));
    }
    if (stat(file, &ts) == 0) {
      for (int i = 0; i < ninputs; i++) {
        struct stat is;
        if (inputs[i] != NULL && stat(inputs[i], &is) == 0 && is.st_dev == ts.st_dev &&
            is.st_ino == ts.st_ino) {
          WHIRL_FAIL(WHIRL_EINVAL, "%s %s: is the input file %s; refused to overwrite it", label,
                     subj, inputs[i]);
        }
      }
    } else if (flags & WHIRL_OUTPATH_EXISTING) {
      WHIRL_FAIL(WHIRL_EINVAL, "%s %s: %s", label, subj, strerror(errno));
    }
  } else if (errno != ENOENT) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s %s: %s", label, subj, strerror(errno));
  } else if (flags & WHIRL_OUTPATH_EXISTING) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s %s: no such file", label, subj);
  }
  parent_of(file, dir, sizeof dir);
  if (stat(dir, &ts) != 0) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s %s: the directory %s %s", label, subj, dir,
               errno == ENOENT ? "does not exist" : strerror(errno));
  }
  if (!S_ISDIR(ts.st_mode)) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s %s: %s is not a directory", label, subj, dir);
  }
  if (access(dir, W_OK | X_OK) != 0) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s %s: the directory %s is not writable: %s", label, subj, dir,
               strerror(errno));
  }
  return WHIRL_OK;
}

int whirl_outpath_claim(const char *label, const char *path, unsigned flags,
                        const char *const *inputs, int ninputs)
{
  char xmf[WHIRL_OUTPATH_MAX + 8], what[WHIRL_OUTPATH_MAX + 40];
  int st;
  if (path == NULL || path[0] == '\0') {
    WHIRL_FAIL(WHIRL_EINVAL, "%s '': empty path", label);
  }
  if (strlen(path) > WHIRL_OUTPATH_MAX) {
    WHIRL_FAIL(WHIRL_EINVAL, "%s %.40s...: longer than %d characters", label, path,
               WHIRL_OUTPATH_MAX);
  }
  if (path[strlen(path) - 1] == '/') {
    WHIRL_FAIL(WHIRL_EINVAL, "%s %s: names a directory, not a file", label, path);
  }
  if ((st = check_one(label, path, path, NULL, flags, inputs, ninputs)) != WHIRL_OK) {
    return st;
  }
  if (flags & WHIRL_OUTPATH_XMF) {
    if (whirl_outpath_xmf(path, xmf, sizeof xmf) != 0) {
      WHIRL_FAIL(WHIRL_EINVAL, "%s %.40s...: too long", label, path);
    }
    snprintf(what, sizeof what, "its XDMF file %s", xmf);
    if ((st = check_one(label, path, xmf, what, flags & ~(unsigned)WHIRL_OUTPATH_EXISTING, inputs,
                        ninputs)) != WHIRL_OK) {
      return st;
    }
  }
  if ((st = whirl_lock_acquire(path)) != WHIRL_OK) {
    /* held by another writer, or the directory takes no new file: the
     * output cannot be written, which is bad input (exit 2) */
    char why[1200];
    snprintf(why, sizeof why, "%s", whirl_error_message());
    WHIRL_FAIL(WHIRL_EINVAL, "%s %s", label, why);
  }
  return WHIRL_OK;
}

void whirl_outpath_release(const char *path) { whirl_lock_release(path); }
