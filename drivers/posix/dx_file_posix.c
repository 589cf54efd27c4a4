/* dx_file_posix.c - DX files on the host (dx_posix.h). Plain write(2) of
 * whole buffers, so that a full disk (ENOSPC), a quota or a vanished
 * device is seen at once by the background writer; an existing file of the
 * same name is replaced (a scripted scenario run twice writes the same file). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dx_posix.h"
#include "txt.h"

static int s_dirfd = -1;
static int s_fd = -1;
static off_t s_good;            /* the file's length after the last whole buffer */
static char s_dir[PATH_MAX];

int dx_posix_open_dir(const char *dir)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        return -errno;
    }
    if (s_dirfd >= 0) {
        close(s_dirfd);
    }
    s_dirfd = fd;
    txt_copy(s_dir, sizeof s_dir, dir);
    return 0;
}

void dx_posix_close_dir(void)
{
    if (s_fd >= 0) {
        close(s_fd);
        s_fd = -1;
    }
    if (s_dirfd >= 0) {
        close(s_dirfd);
        s_dirfd = -1;
    }
}

const char *dx_posix_dir(void)
{
    return s_dir;
}

int dx_posix_dir_fd(void)
{
    return s_dirfd;
}

static int px_open(void *ctx, const char *name)
{
    (void)ctx;
    if (s_dirfd < 0) {
        return -ENOENT;
    }
    if (s_fd >= 0) {
        close(s_fd);
        s_fd = -1;
    }
    /* The name was checked (dx_name_check): never a path. O_NONBLOCK: a
     * FIFO with no reader fails at once (ENXIO) instead of waiting for one
     * (the background would hang); O_NOCTTY: a terminal never becomes ours.
     * Only a regular file is kept: a FIFO with a reader, a device, or a
     * symbolic link to one is refused. O_TRUNC is applied afterwards, to
     * regular files only. */
    int fd = openat(s_dirfd, name, O_WRONLY | O_CREAT | O_NONBLOCK | O_NOCTTY | O_CLOEXEC,
                    0644);
    if (fd < 0) {
        return -errno;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = -errno;
        close(fd);
        return e;
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return DX_E_NOT_REGULAR;
    }
    int fl = fcntl(fd, F_GETFL);
    if (ftruncate(fd, 0) != 0 || fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0) {
        int e = -errno;
        close(fd);
        return e;
    }
    s_fd = fd;
    s_good = 0;
    return 0;
}

static int px_write(void *ctx, const char *buf, size_t len)
{
    (void)ctx;
    if (s_fd < 0) {
        return -EBADF;
    }
    size_t done = 0;
    while (done < len) {
        ssize_t n = write(s_fd, buf + done, len - done);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            int e = n < 0 ? -errno : -EIO;
            /* the buffer's records are counted lost: none of them stays
             * torn at the end of the file (a full disk writes what fits) */
            if (done > 0 && ftruncate(s_fd, s_good) == 0) {
                (void)lseek(s_fd, s_good, SEEK_SET);
            }
            return e;
        }
        done += (size_t)n;
    }
    s_good += (off_t)len;
    return 0;
}

static int px_close(void *ctx)
{
    (void)ctx;
    if (s_fd < 0) {
        return 0;
    }
    int rc = close(s_fd);
    s_fd = -1;
    return rc != 0 ? -errno : 0;
}

static const dx_sink_t k_sink = {
    .open = px_open,
    .write = px_write,
    .close = px_close,
    .ctx = NULL,
};

const dx_sink_t *dx_posix_sink(void)
{
    return &k_sink;
}
