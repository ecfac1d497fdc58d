/* lock.c: the lock file of an output being written (whirl/lock.h). */
#include "whirl/lock.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "whirl/error.h"

static int lock_name(const char *path, char *buf, size_t cap)
{
  const int n = snprintf(buf, cap, "%s.lock", path);
  return n >= 0 && (size_t)n < cap;
}

/* The PID in a lock file: -1 if there is none (empty, or a write cut
 * short), -2 if the file is no lock of ours (not a regular file, or text
 * other than "DIGITS\n"), so that it is never removed.  Opened without
 * blocking and without following a link: a FIFO or a planted link in its
 * place must neither hang the program nor be read through. */
static long holder(const char *lock)
{
  char buf[32];
  struct stat st;
  const int fd = open(lock, O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    return errno == ENOENT ? -1 : -2;
  }
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size >= (off_t)sizeof buf) {
    close(fd);
    return -2;
  }
  const ssize_t n = read(fd, buf, sizeof buf - 1);
  close(fd);
  if (n < 0) {
    return -2;
  }
  buf[n] = '\0';
  if (n == 0) {
    return -1;
  }
  size_t i = 0;
  while (i < (size_t)n && buf[i] >= '0' && buf[i] <= '9') {
    i++;
  }
  if (i == 0 || i > 18 || buf[i] != '\n' || i + 1 != (size_t)n) {
    return -2;
  }
  return strtol(buf, NULL, 10);
}

/* The holder lives: it answers kill(pid, 0) and is not a zombie (a killed
 * process whose parent died first may linger as one). */
static int alive(long pid)
{
  if (pid <= 0 || (kill((pid_t)pid, 0) != 0 && errno != EPERM)) {
    return 0;
  }
  char stat[64], buf[256];
  snprintf(stat, sizeof stat, "/proc/%ld/stat", pid);
  FILE *f = fopen(stat, "r");
  if (f == NULL) {
    return 1; /* no /proc: trust kill */
  }
  const size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  const char *close = strrchr(buf, ')'); /* "pid (comm) S ..." */
  return !(close && close[1] == ' ' && (close[2] == 'Z' || close[2] == 'X'));
}

int whirl_lock_acquire(const char *path)
{
  char lock[1100];
  if (!lock_name(path, lock, sizeof lock)) {
    WHIRL_FAIL(WHIRL_EINVAL, "%.40s...: path too long for its lock file", path);
  }
  for (int attempt = 0; attempt < 2; attempt++) {
    const int fd = open(lock, O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      char pid[32];
      const int len = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
      const ssize_t w = write(fd, pid, (size_t)len);
      close(fd);
      if (w != len) {
        unlink(lock);
        WHIRL_FAIL(WHIRL_EIO, "%s: cannot write the lock file %s", path, lock);
      }
      return WHIRL_OK;
    }
    if (errno != EEXIST) {
      WHIRL_FAIL(WHIRL_EIO, "%s: cannot create the lock file %s: %s", path, lock,
                 strerror(errno));
    }
    const long pid = holder(lock);
    if (pid == -2) {
      WHIRL_FAIL(WHIRL_EINVAL,
                 "%s: %s is in the way of its lock file and is not one (no process id in it); "
                 "refusing to touch it",
                 path, lock);
    }
    if (alive(pid)) {
      WHIRL_FAIL(WHIRL_EINVAL,
                 "%s: being written by process %ld (lock file %s); refusing to write it too", path,
                 pid, lock);
    }
    unlink(lock); /* left by a process that is gone */
  }
  WHIRL_FAIL(WHIRL_EIO, "%s: cannot take the lock file %s", path, lock);
}

void whirl_lock_release(const char *path)
{
  char lock[1100];
  if (lock_name(path, lock, sizeof lock) && holder(lock) == (long)getpid()) {
    unlink(lock);
  }
}
