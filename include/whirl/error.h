/* whirl/error.h: status codes and error reporting of the whirl library.
 *
 * Library functions return an int status (WHIRL_OK on success).  On failure
 * they record a one-line message (without trailing newline) that the caller
 * reads with whirl_error_message(); the library never prints and never exits.
 *
 * The FIRST error wins.  Once a failure is recorded it stays pending until
 * whirl_error_clear(): a later whirl_error_set (typically from cleanup after
 * the failure: closing a file, reading back what was written) does not
 * replace it but is appended as "FIRST; also: LATER".  Context is added to
 * the pending error with whirl_error_cause ("CONTEXT: FIRST"); the message is
 * never copied by the caller first.  A caller that recovers from a failure on
 * purpose (a retry with a smaller step, a fallback, an optional attribute
 * that is absent) calls whirl_error_clear() so that the stale message does
 * not precede a later one.  A program (or a test) that handles a failure and
 * goes on to an unrelated operation clears it too.
 *
 * The source file and line of the first error are kept (whirl_error_origin)
 * for a debug line; they are not part of the one-line user message.
 * The state is per thread.
 */
#ifndef WHIRL_ERROR_H
#define WHIRL_ERROR_H

#include <stddef.h>

enum whirl_status {
  WHIRL_OK = 0,
  WHIRL_EINVAL = 1,   /* bad argument or bad input (scene, option) */
  WHIRL_ENOMEM = 2,   /* allocation failed or request too large */
  WHIRL_EIO = 3,      /* file could not be read or written */
  WHIRL_ENUMERIC = 4, /* a solver failed: no convergence, singular matrix, NaN */
  WHIRL_ENOTFOUND = 5, /* a search found nothing (e.g. no fold in a range) */
  WHIRL_EINTR = 6      /* stopped on request (a signal); what was done is kept */
};

/* Capacity of the message, with its terminating NUL; a longer message is cut
 * and ends in "...". */
#define WHIRL_ERROR_MAX 1024

/* The message of the pending failure in this thread ("" if none). */
const char *whirl_error_message(void);

/* The status of the first pending failure (WHIRL_OK if none). */
int whirl_error_code(void);

/* "FILE:LINE" where the first pending failure was recorded ("" if none). */
const char *whirl_error_origin(void);

/* Forget the pending failure (a caller that recovered from it on purpose). */
void whirl_error_clear(void);

/* Record a failure (printf-style message) and return code.  If a failure is
 * already pending, the new message is appended to it ("; also: ...") unless
 * it contains the pending message (a caller that wrapped it itself), which
 * then replaces it.  The arguments may include whirl_error_message(). */
int whirl_error_set_at(const char *file, int line, int code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Add context to the pending failure: the message becomes "CONTEXT: PENDING"
 * and its status code; with none pending this is whirl_error_set.  Returns
 * code. */
int whirl_error_cause_at(const char *file, int line, int code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Append a note to the pending failure: "PENDING; NOTE" (status unchanged);
 * with none pending, nothing is recorded. */
void whirl_error_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#define whirl_error_set(code, ...) whirl_error_set_at(__FILE__, __LINE__, (code), __VA_ARGS__)
#define whirl_error_cause(code, ...) whirl_error_cause_at(__FILE__, __LINE__, (code), __VA_ARGS__)

/* Exit status the program uses for a library status: 0, 2 (bad input) or 1. */
int whirl_status_exit_code(int status);

/* Record (with this file and line) and return from the calling function. */
#define WHIRL_FAIL(code, ...) return whirl_error_set((code), __VA_ARGS__)

#endif
