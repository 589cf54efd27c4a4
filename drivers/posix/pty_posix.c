/* pty_posix.c - a pty pair with a raw slave and a symbolic link to it
 * (pty_posix.h). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include "pty_posix.h"

static int fail(int e, int m, int s)
{
    if (s >= 0) {
        close(s);
    }
    close(m);
    return e;
}

int pty_posix_open(pty_posix_t *p, const char *link)
{
    int m = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (m < 0) {
        return -errno;
    }
    if (grantpt(m) != 0 || unlockpt(m) != 0) {
        return fail(-errno, m, -1);
    }
    const char *slave = ptsname(m);
    if (slave == NULL) {
        return fail(-ENOTTY, m, -1);
    }
    snprintf(p->slave_name, sizeof p->slave_name, "%s", slave);
    int s = open(p->slave_name, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (s < 0) {
        return fail(-errno, m, -1);
    }
    struct termios tio;
    if (tcgetattr(s, &tio) != 0) {
        return fail(-errno, m, s);
    }
    cfmakeraw(&tio);
    if (tcsetattr(s, TCSANOW, &tio) != 0) {
        return fail(-errno, m, s);
    }
    if (link != NULL && link[0] != '\0') {
        struct stat st;
        if (lstat(link, &st) == 0) {
            if (!S_ISLNK(st.st_mode)) {
                return fail(-EEXIST, m, s);   /* never replace a real file */
            }
            unlink(link);
        }
        if (symlink(p->slave_name, link) != 0) {
            return fail(-errno, m, s);
        }
    }
    p->master = m;
    p->slave = s;
    return 0;
}
