/* pty_posix.h - a pseudo-terminal pair as a link end on the host: the INS's
 * own (link_posix.c, ins --link pty:PATH) and those the host tools offer in
 * its place (tools/insmon's EC side, bench/link_ptyecho). Host only; the
 * firmware sees the link through port_link.h. */
#ifndef PTY_POSIX_H
#define PTY_POSIX_H

typedef struct {
    int master, slave;        /* both O_RDWR | O_NOCTTY | O_NONBLOCK */
    char slave_name[128];     /* e.g. /dev/pts/3 */
} pty_posix_t;

/* Open a pty pair, the slave in raw mode. When link is neither NULL nor "",
 * link becomes a symbolic link to the slave: an old symbolic link there is
 * replaced, any other file never (-EEXIST). Returns 0, or a negative errno
 * with nothing left open. */
int pty_posix_open(pty_posix_t *p, const char *link);

#endif
