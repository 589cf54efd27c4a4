/* semihost_board.c - ARM semihosting (BKPT 0xAB on M-profile), served by
 * QEMU with -semihosting-config enable=on,target=native: the exit status,
 * the command line (-append), reading host files (--params) and writing
 * them (the DX files, dx_board.c). On a board without a debugger these
 * calls would fault; QEMU is the target here. */
#include <errno.h>
#include <string.h>

#include "board.h"

#define SYS_OPEN 0x01
#define SYS_CLOSE 0x02
#define SYS_WRITE 0x05
#define SYS_READ 0x06
#define SYS_FLEN 0x0c
#define SYS_ERRNO 0x13
#define SYS_GET_CMDLINE 0x15
#define SYS_MODE_WB 5u          /* fopen "wb": create or truncate */
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static int semihost(int op, void *arg)
{
    register int r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void board_exit(int status)
{
    uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    for (;;) {
        (void)semihost(SYS_EXIT_EXTENDED, block);
    }
}

int board_cmdline(char *buf, size_t len)
{
    if (len == 0u) {
        return -EINVAL;
    }
    uint32_t block[2] = {(uint32_t)(uintptr_t)buf, (uint32_t)len};
    buf[0] = '\0';
    if (semihost(SYS_GET_CMDLINE, block) != 0) {
        buf[0] = '\0';
        return -EIO;
    }
    buf[len - 1u] = '\0';
    return 0;
}

long board_host_read_file(const char *path, char *buf, size_t len)
{
    uint32_t open_block[3] = {(uint32_t)(uintptr_t)path, 1u /* "rb" */,
                              (uint32_t)strlen(path)};
    int fd = semihost(SYS_OPEN, open_block);
    if (fd < 0) {
        return -ENOENT;
    }
    uint32_t h = (uint32_t)fd;
    int size = semihost(SYS_FLEN, &h);
    long rc;
    if (size < 0) {
        rc = -EIO;
    } else if ((size_t)size > len) {
        rc = -EFBIG;
    } else {
        uint32_t read_block[3] = {h, (uint32_t)(uintptr_t)buf, (uint32_t)size};
        int left = semihost(SYS_READ, read_block);   /* bytes NOT read */
        rc = left < 0 || left > size ? -EIO : (long)(size - left);
    }
    (void)semihost(SYS_CLOSE, &h);
    return rc;
}

/* The host's errno of the last failed call; Linux and newlib agree on the
 * numbers that matter here (ENOENT, EACCES, ENOSPC, EISDIR, EIO...). */
static int host_errno(void)
{
    int e = semihost(SYS_ERRNO, NULL);
    return e > 0 ? e : EIO;
}

int board_host_create(const char *path)
{
    uint32_t open_block[3] = {(uint32_t)(uintptr_t)path, SYS_MODE_WB, (uint32_t)strlen(path)};
    int fd = semihost(SYS_OPEN, open_block);
    return fd < 0 ? -host_errno() : fd;
}

int board_host_write(int fd, const void *buf, size_t len)
{
    uint32_t block[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, (uint32_t)len};
    int left = semihost(SYS_WRITE, block);   /* bytes NOT written */
    /* QEMU (7.2) does not keep a failed write's errno for SYS_ERRNO, which
     * would give a stale reason: the reason is unknown, say EIO */
    return left == 0 ? 0 : -EIO;
}

int board_host_close(int fd)
{
    uint32_t h = (uint32_t)fd;
    return semihost(SYS_CLOSE, &h) == 0 ? 0 : -host_errno();
}
