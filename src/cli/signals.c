/* signals.c: SIGINT and SIGTERM for the commands that stop cleanly (run,
 * sweep): the handler only records the signal; the command looks at it
 * between frames or points and keeps what it has written. */
#include "cli/commands.h"

#include <signal.h>
#include <string.h>

static volatile sig_atomic_t caught = 0;

static void on_signal(int sig) { caught = sig; }

int cli_signal_caught(void) { return caught; }

/* A signal ignored when the program started (nohup, a shell's background
 * job) stays ignored. */
void cli_catch_signals(void)
{
  const int sigs[2] = {SIGINT, SIGTERM};
  for (int i = 0; i < 2; i++) {
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN) {
      sigaction(sigs[i], &sa, NULL);
    }
  }
}

int cli_signal_exit_code(void) { return caught == SIGTERM ? 143 : 130; }
