/* dx_board.c - DX files on the board (dx.h's sink): the board has no file
 * system, so DX ON creates the file on the host through semihosting
 * (SYS_OPEN "wb", SYS_WRITE, SYS_CLOSE), in the directory given by
 * --dx-dir (default: QEMU's working directory). The writer (src/outputs/dx.c)
 * calls these from the background only, with whole buffers (at most
 * DX_BUF_LEN, written out every background pass); each call is one BKPT
 * that QEMU serves before the next instruction. A failed open carries the
 * host's errno (SYS_ERRNO) into "Unable To Open DX File"; a failed write
 * says EIO (QEMU keeps no errno for it). */
#include <errno.h>
#include <string.h>

#include "board.h"
#include "txt.h"

#define DIR_MAX 95u

static char s_dir[DIR_MAX + 1u];
static int s_fd = -1;

int board_dx_set_dir(const char *dir)
{
    if (dir == NULL) {
        dir = "";
    }
    if (strlen(dir) > DIR_MAX) {
        return -ENAMETOOLONG;
    }
    (void)txt_copy(s_dir, sizeof s_dir, dir);
    return 0;
}

const char *board_dx_dir(void)
{
    return s_dir[0] != '\0' ? s_dir : ".";
}

static int bd_open(void *ctx, const char *name)
{
    (void)ctx;
    /* name is dx_name_check()ed: letters, digits, '_', '-', '.', no path */
    char path[DIR_MAX + 2u + DX_NAME_MAX + 1u];
    size_t k = 0;
    if (s_dir[0] != '\0') {
        k = txt_copy(path, sizeof path, s_dir);
        if (path[k - 1u] != '/') {
            path[k++] = '/';
        }
    }
    (void)txt_copy(path + k, sizeof path - k, name);
    if (s_fd >= 0) {
        (void)board_host_close(s_fd);    /* the writer closes first; be safe */
        s_fd = -1;
    }
    int fd = board_host_create(path);
    if (fd < 0) {
        return fd;
    }
    s_fd = fd;
    return 0;
}

static int bd_write(void *ctx, const char *buf, size_t len)
{
    (void)ctx;
    return s_fd < 0 ? -EBADF : board_host_write(s_fd, buf, len);
}

static int bd_close(void *ctx)
{
    (void)ctx;
    if (s_fd < 0) {
        return -EBADF;
    }
    int rc = board_host_close(s_fd);
    s_fd = -1;
    return rc;
}

static const dx_sink_t k_sink = {
    .open = bd_open, .write = bd_write, .close = bd_close, .ctx = NULL,
};

const dx_sink_t *board_dx_sink(void)
{
    return &k_sink;
}
