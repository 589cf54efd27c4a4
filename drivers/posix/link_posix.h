/* link_posix.h - host-only extras of the link (private to drivers/posix). */
#ifndef LINK_POSIX_H
#define LINK_POSIX_H

/* Remove the pty's symbolic link now (a forced exit: the link must not
 * outlive the process). Async-signal-safe; the descriptors stay. */
void posix_link_unlink_path(void);

#endif
