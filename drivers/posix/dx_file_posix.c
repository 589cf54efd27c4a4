/* dx_file_posix.c - DX files on the host (dx_posix.h). Plain write(2) of
 * whole buffers, so that a full disk (ENOSPC), a quota or a vanished
 * device is seen at once by the background writer; an existing file of the
 * same name is replaced (a scripted scenario run twice writes the same file). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <string.h>
#include <unistd.h>

#include "dx_posix.h"
#include "txt.h"

static int s_dirfd = -1;
static int s_fd = -1;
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

static int px_open(void *ctx, const char *name)
{
    (void)ctx;
    if (s_dirfd < 0) {
        return -ENOENT;
    }
    if (s_fd >= 0) {
        close(s_fd);
    }
    /* the name was checked (dx_name_check): never a path */
    s_fd = openat(s_dirfd, name, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    return s_fd < 0 ? -errno : 0;
}

static int px_write(void *ctx, const char *buf, size_t len)
{
    (void)ctx;
    if (s_fd < 0) {
        return -EBADF;
    }
    while (len > 0) {
        ssize_t n = write(s_fd, buf, len);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            return -errno;
        }
        if (n == 0) {
            return -EIO;
        }
        buf += n;
        len -= (size_t)n;
    }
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
