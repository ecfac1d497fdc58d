/* whirl/lock.h: one writer per output file.  A lock file "OUT.h5.lock"
 * (created exclusively, holding the writer's PID) marks a file being
 * written; a second writer is refused while that process lives, and a lock
 * left by a process that died is taken over.  A file in the lock's place
 * that is not one (not a regular file holding "PID\n") is never read
 * through, waited on or removed: the lock is refused.  Commands claim their
 * outputs through whirl/outpath.h, which checks the path first. */
#ifndef WHIRL_LOCK_H
#define WHIRL_LOCK_H

/* Take the lock of output path `path`: WHIRL_EINVAL with a message naming
 * the other process if it is held, WHIRL_EIO if it cannot be created. */
int whirl_lock_acquire(const char *path);

/* Release it (removes the lock file if this process holds it). */
void whirl_lock_release(const char *path);

#endif
