/* stop_posix.h - SIGINT/SIGTERM end the host program within a second, in
 * every state (private to drivers/posix).
 *
 * A dedicated thread waits for the signals (every thread blocks them), so
 * that a background blocked in a write (a stopped terminal, a slow file)
 * still hears them. On the first one it asks the frames to stop and gives
 * the program POSIX_STOP_GRACE_MS to finish its normal shutdown (the
 * statistics); if the program has not called posix_stop_finished() by
 * then, the thread removes what must not outlive the process (the pty
 * link), says why on stderr without blocking, and ends the process. */
#ifndef STOP_POSIX_H
#define STOP_POSIX_H

#include <stdbool.h>

#define POSIX_STOP_GRACE_MS 600
#define POSIX_STOP_FORCED_EXIT 1

/* Start the thread. The caller has blocked SIGINT and SIGTERM in every
 * thread. Returns 0 or a negative errno. */
int posix_stop_start(void);
/* A stop signal arrived (polled by the background loop). */
bool posix_stop_requested(void);
/* The signal number that arrived, 0 if none. */
int posix_stop_signal(void);
/* The program is done with its shutdown: no forced exit any more. */
void posix_stop_finished(void);

#endif
