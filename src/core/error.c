/* error.c: the per-thread pending-error state of the whirl library.
 *
 * Every message is formatted into a local buffer first and then composed
 * with the pending one, so an argument may be whirl_error_message() itself
 * (no overlapping vsnprintf). */
#include "whirl/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef struct {
  int pending;
  int code;
  const char *file;
  int line;
  size_t last; /* where the latest error's text begins in message */
  char message[WHIRL_ERROR_MAX];
  char origin[WHIRL_ERROR_MAX / 4];
} error_state;

static _Thread_local error_state cur;

const char *whirl_error_message(void) { return cur.message; }

int whirl_error_code(void) { return cur.pending ? cur.code : WHIRL_OK; }

const char *whirl_error_origin(void)
{
  if (!cur.pending || cur.file == NULL) {
    return "";
  }
  snprintf(cur.origin, sizeof cur.origin, "%s:%d", cur.file, cur.line);
  return cur.origin;
}

void whirl_error_clear(void)
{
  cur.pending = 0;
  cur.code = WHIRL_OK;
  cur.file = NULL;
  cur.line = 0;
  cur.last = 0;
  cur.message[0] = '\0';
}

/* Mark a cut message: it ends in "..." */
static void mark_cut(char *buf, size_t size, int n)
{
  if (n < 0) {
    snprintf(buf, size, "(unformattable message)");
  } else if ((size_t)n >= size && size > 4) {
    memcpy(buf + size - 4, "...", 4);
  }
}

static void vformat(char *buf, size_t size, const char *fmt, va_list ap)
{
  mark_cut(buf, size, vsnprintf(buf, size, fmt, ap));
}

/* The message becomes its first `keep` characters, then a, sep, b (a and b
 * may point into the message itself: composed in a local buffer). */
static void compose(size_t keep, const char *a, const char *sep, const char *b)
{
  char out[WHIRL_ERROR_MAX];
  mark_cut(out, sizeof out,
           snprintf(out, sizeof out, "%.*s%s%s%s", (int)keep, cur.message, a, sep, b));
  memcpy(cur.message, out, sizeof out);
}

static void record(const char *file, int line, int code, const char *text)
{
  cur.pending = 1;
  cur.code = code;
  cur.file = file;
  cur.line = line;
  cur.last = 0;
  compose(0, text, "", "");
}

/* Whether text already carries the latest pending error (possibly a copy
 * cut short by the caller's buffer: its first characters are compared). */
static int contains_latest(const char *text)
{
  const char *latest = cur.message + cur.last;
  const size_t n = strlen(latest);
  const size_t k = n < 48 ? n : 48;
  if (k == 0) {
    return 1;
  }
  for (const char *p = text; (p = strchr(p, latest[0])) != NULL; p++) {
    if (strncmp(p, latest, k) == 0) {
      return 1;
    }
  }
  return 0;
}

static const char also[] = "; also: ";

int whirl_error_set_at(const char *file, int line, int code, const char *fmt, ...)
{
  char text[WHIRL_ERROR_MAX];
  va_list ap;
  va_start(ap, fmt);
  vformat(text, sizeof text, fmt, ap);
  va_end(ap);
  if (!cur.pending) {
    record(file, line, code, text);
  } else if (contains_latest(text)) { /* the caller wrapped it: context */
    if (cur.last == 0) {
      cur.code = code;
    }
    compose(cur.last, text, "", "");
  } else if (strlen(cur.message) + sizeof also < sizeof cur.message) {
    /* a later error (cleanup): appended, the first one stays first */
    cur.last = strlen(cur.message) + sizeof also - 1;
    compose(cur.last - (sizeof also - 1), also, text, "");
  }
  return code;
}

int whirl_error_cause_at(const char *file, int line, int code, const char *fmt, ...)
{
  char text[WHIRL_ERROR_MAX];
  va_list ap;
  va_start(ap, fmt);
  vformat(text, sizeof text, fmt, ap);
  va_end(ap);
  if (!cur.pending) {
    record(file, line, code, text);
  } else { /* context of the latest error: the first one's code if it is that */
    if (cur.last == 0) {
      cur.code = code;
    }
    compose(cur.last, text, ": ", cur.message + cur.last);
  }
  return code;
}

void whirl_error_note(const char *fmt, ...)
{
  if (!cur.pending) {
    return;
  }
  char text[WHIRL_ERROR_MAX];
  va_list ap;
  va_start(ap, fmt);
  vformat(text, sizeof text, fmt, ap);
  va_end(ap);
  compose(strlen(cur.message), "; ", text, "");
}

int whirl_status_exit_code(int status)
{
  if (status == WHIRL_OK) {
    return 0;
  }
  return status == WHIRL_EINVAL ? 2 : 1;
}
