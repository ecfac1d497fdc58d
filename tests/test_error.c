/* test_error.c: the pending-error state (include/whirl/error.h): the first
 * error wins, later ones are appended, context is prefixed without copying,
 * formatting from the current message is safe, long messages are cut. */
#include "check.h"

#include <string.h>
#include <threads.h>

#include "whirl/error.h"

static int starts_with(const char *s, const char *prefix)
{
  return strncmp(s, prefix, strlen(prefix)) == 0;
}

TEST(first_error_wins)
{
  whirl_error_clear();
  CHECK(whirl_error_code() == WHIRL_OK && whirl_error_message()[0] == '\0', "not clear");
  CHECK(whirl_error_set(WHIRL_ENUMERIC, "newton: no convergence at Sp = %g", 1e3) ==
            WHIRL_ENUMERIC, "set returns its code");
  /* a cleanup failure after it (the XDMF, a removed directory) */
  CHECK(whirl_error_set(WHIRL_EIO, "out.h5: cannot read the times back") == WHIRL_EIO,
        "set returns its own code");
  CHECK(strcmp(whirl_error_message(),
               "newton: no convergence at Sp = 1000; also: out.h5: cannot read the times back") ==
            0, "message '%s'", whirl_error_message());
  CHECK(whirl_error_code() == WHIRL_ENUMERIC, "code %d: the first error's", whirl_error_code());
  whirl_error_clear();
  CHECK(whirl_error_message()[0] == '\0' && whirl_error_code() == WHIRL_OK, "cleared: '%s'",
        whirl_error_message());
  whirl_error_set(WHIRL_EIO, "second run: disk full");
  CHECK(strcmp(whirl_error_message(), "second run: disk full") == 0, "after clear: '%s'",
        whirl_error_message());
  whirl_error_clear();
}

TEST(cause_prefixes_context)
{
  whirl_error_clear();
  whirl_error_set(WHIRL_EIO, "x.h5: cannot open: No such file or directory");
  CHECK(whirl_error_cause(WHIRL_EINVAL, "%s: not a whirl rod run to resume", "x.h5") ==
            WHIRL_EINVAL, "cause returns its code");
  CHECK(strcmp(whirl_error_message(), "x.h5: not a whirl rod run to resume: x.h5: cannot open: "
                                      "No such file or directory") == 0,
        "message '%s'", whirl_error_message());
  CHECK(whirl_error_code() == WHIRL_EINVAL, "context sets the code: %d", whirl_error_code());
  /* with none pending it is a plain set */
  whirl_error_clear();
  whirl_error_cause(WHIRL_ENOMEM, "run: no memory");
  CHECK(strcmp(whirl_error_message(), "run: no memory") == 0, "'%s'", whirl_error_message());
  /* context after a cleanup error goes to that error, not the first one */
  whirl_error_clear();
  whirl_error_set(WHIRL_EINTR, "run: stopped at t = 5 s");
  whirl_error_set(WHIRL_EIO, "x.h5: cannot open");
  whirl_error_cause(WHIRL_EIO, "x.h5: cannot read the times back");
  CHECK(strcmp(whirl_error_message(),
               "run: stopped at t = 5 s; also: x.h5: cannot read the times back: x.h5: cannot open") ==
            0, "'%s'", whirl_error_message());
  CHECK(whirl_error_code() == WHIRL_EINTR, "code %d", whirl_error_code());
  /* a note */
  whirl_error_note("the frames so far are in %s", "x.h5");
  CHECK(strcmp(whirl_error_message(), "run: stopped at t = 5 s; also: x.h5: cannot read the times "
                                      "back: x.h5: cannot open; the frames so far are in x.h5") ==
            0, "'%s'", whirl_error_message());
  whirl_error_clear();
  whirl_error_note("nothing pending");
  CHECK(whirl_error_message()[0] == '\0', "a note alone records nothing: '%s'",
        whirl_error_message());
}

/* The old bug: `whirl_error_set(c, "%s: ... (%s)", f, whirl_error_message())`
 * formatted the buffer into itself (garbled, repeated text). */
TEST(self_formatting_safe)
{
  whirl_error_clear();
  whirl_error_set(WHIRL_EIO, "nope.h5: cannot open: No such file or directory");
  whirl_error_set(WHIRL_EINVAL, "%s: not a whirl rod run to resume (%s)", "nope.h5",
                  whirl_error_message());
  CHECK(strcmp(whirl_error_message(), "nope.h5: not a whirl rod run to resume (nope.h5: cannot "
                                      "open: No such file or directory)") == 0,
        "wrapping set: '%s'", whirl_error_message());
  whirl_error_cause(WHIRL_EINVAL, "%s", whirl_error_message());
  CHECK(strcmp(whirl_error_message(), "nope.h5: not a whirl rod run to resume (nope.h5: cannot "
                                      "open: No such file or directory): nope.h5: not a whirl rod "
                                      "run to resume (nope.h5: cannot open: No such file or "
                                      "directory)") == 0,
        "cause from itself: '%s'", whirl_error_message());
  whirl_error_clear();
  whirl_error_set(WHIRL_EIO, "abc");
  whirl_error_note("%s%s", whirl_error_message(), whirl_error_message());
  CHECK(strcmp(whirl_error_message(), "abc; abcabc") == 0, "note from itself: '%s'",
        whirl_error_message());
  whirl_error_clear();
}

TEST(long_messages_cut)
{
  static char big[5000];
  memset(big, 'x', sizeof big - 1);
  whirl_error_clear();
  whirl_error_set(WHIRL_EIO, "first: %s", big);
  const char *m = whirl_error_message();
  const size_t n = strlen(m);
  CHECK(n == WHIRL_ERROR_MAX - 1, "length %zu", n);
  CHECK(starts_with(m, "first: xxx") && strcmp(m + n - 3, "...") == 0, "cut marked: '...%s'",
        m + n - 10);
  /* nothing can be appended to a full message, and it stays the first */
  whirl_error_set(WHIRL_EINVAL, "second");
  CHECK(strlen(whirl_error_message()) == n && starts_with(whirl_error_message(), "first: "),
        "full message changed");
  whirl_error_cause(WHIRL_EIO, "context");
  CHECK(strlen(whirl_error_message()) == n && starts_with(whirl_error_message(), "context: first: "),
        "context on a full message: length %zu", strlen(whirl_error_message()));
  /* a short first error keeps all of itself when a long one follows */
  whirl_error_clear();
  whirl_error_set(WHIRL_ENUMERIC, "newton failed");
  whirl_error_set(WHIRL_EIO, "%s", big);
  CHECK(starts_with(whirl_error_message(), "newton failed; also: xxx") &&
            strlen(whirl_error_message()) == WHIRL_ERROR_MAX - 1,
        "first kept, the later one cut");
  /* a cut copy of the message passed back (a caller's short buffer) is a wrap */
  whirl_error_clear();
  whirl_error_set(WHIRL_EIO, "%s", big);
  char copy[100];
  snprintf(copy, sizeof copy, "%s", whirl_error_message());
  whirl_error_set(WHIRL_EINVAL, "context (%s)", copy);
  CHECK(starts_with(whirl_error_message(), "context (xxx") &&
            strstr(whirl_error_message(), "also") == NULL,
        "cut copy not repeated: '%.60s'", whirl_error_message());
  whirl_error_clear();
}

TEST(origin_recorded)
{
  whirl_error_clear();
  CHECK(whirl_error_origin()[0] == '\0', "origin with none pending: '%s'", whirl_error_origin());
  const int line = __LINE__ + 1;
  whirl_error_set(WHIRL_EIO, "the user message");
  char want[256];
  snprintf(want, sizeof want, "%s:%d", __FILE__, line);
  CHECK(strcmp(whirl_error_origin(), want) == 0, "origin '%s', wanted '%s'", whirl_error_origin(),
        want);
  CHECK(strstr(whirl_error_message(), __FILE__) == NULL, "the message is not cluttered: '%s'",
        whirl_error_message());
  whirl_error_set(WHIRL_EIO, "later");
  CHECK(strcmp(whirl_error_origin(), want) == 0, "the first error's origin: '%s'",
        whirl_error_origin());
  whirl_error_clear();
}

static int fail_here(void) { WHIRL_FAIL(WHIRL_ENOTFOUND, "not found: %d", 7); }

TEST(fail_macro_records)
{
  whirl_error_clear();
  CHECK(fail_here() == WHIRL_ENOTFOUND, "WHIRL_FAIL returns its code");
  CHECK(strcmp(whirl_error_message(), "not found: 7") == 0, "'%s'", whirl_error_message());
  CHECK(strstr(whirl_error_origin(), "test_error.c:") != NULL, "origin '%s'", whirl_error_origin());
  whirl_error_clear();
}

static int thread_body(void *arg)
{
  int *seen_empty = arg;
  *seen_empty = whirl_error_message()[0] == '\0' && whirl_error_code() == WHIRL_OK;
  whirl_error_set(WHIRL_EIO, "the other thread's error");
  return strcmp(whirl_error_message(), "the other thread's error") == 0;
}

TEST(per_thread_state)
{
  whirl_error_clear();
  whirl_error_set(WHIRL_ENUMERIC, "main thread");
  thrd_t t;
  int seen_empty = 0, res = 0;
  CHECK(thrd_create(&t, thread_body, &seen_empty) == thrd_success, "thread");
  CHECK(thrd_join(t, &res) == thrd_success, "join");
  CHECK(seen_empty, "a new thread starts with no error");
  CHECK(res == 1, "the other thread's error is its own");
  CHECK(strcmp(whirl_error_message(), "main thread") == 0 && whirl_error_code() == WHIRL_ENUMERIC,
        "main thread's error changed: '%s'", whirl_error_message());
  whirl_error_clear();
}

TEST(exit_codes)
{
  CHECK(whirl_status_exit_code(WHIRL_OK) == 0, "ok");
  CHECK(whirl_status_exit_code(WHIRL_EINVAL) == 2, "bad input");
  CHECK(whirl_status_exit_code(WHIRL_EIO) == 1 && whirl_status_exit_code(WHIRL_ENUMERIC) == 1,
        "runtime");
}

int main(void)
{
  RUN(first_error_wins);
  RUN(cause_prefixes_context);
  RUN(self_formatting_safe);
  RUN(long_messages_cut);
  RUN(origin_recorded);
  RUN(fail_macro_records);
  RUN(per_thread_state);
  RUN(exit_codes);
  return CHECK_DONE();
}
