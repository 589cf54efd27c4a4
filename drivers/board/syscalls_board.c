/* syscalls_board.c - what newlib needs from the board. Only the background
 * uses newlib's stdio (vsnprintf, whose floating-point conversion takes
 * memory from the heap); the heap is a fixed region of the linker script,
 * so its use is bounded and measured. There are no files. */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/stat.h>

#include "board.h"

extern char __heap_start[], __heap_end[];

static char *s_brk = __heap_start;

void *_sbrk(ptrdiff_t incr);
int _write(int fd, const void *buf, size_t n);
int _read(int fd, void *buf, size_t n);
int _close(int fd);
int _lseek(int fd, int off, int whence);
int _fstat(int fd, struct stat *st);
int _isatty(int fd);
int _getpid(void);
int _kill(int pid, int sig);
void _exit(int status);

void *_sbrk(ptrdiff_t incr)
{
    if (incr > __heap_end - s_brk || incr < __heap_start - s_brk) {
        errno = ENOMEM;
        return (void *)-1;
    }
    char *old = s_brk;
    s_brk = &s_brk[incr];
    return old;
}

size_t board_heap_used(void)
{
    const ptrdiff_t used = s_brk - __heap_start;   /* >= 0: _sbrk keeps it in the heap */
    return (size_t)used;
}

size_t board_heap_size(void)
{
    const ptrdiff_t size = __heap_end - __heap_start;
    return (size_t)size;
}

/* stdout and stderr go to the console */
int _write(int fd, const void *buf, size_t n)
{
    if (fd != 1 && fd != 2) {
        errno = EBADF;
        return -1;
    }
    board_con_write(buf, n);
    return (int)n;
}

int _read(int fd, void *buf, size_t n)
{
    (void)fd;
    (void)buf;
    (void)n;
    errno = ENOSYS;
    return -1;
}

int _close(int fd)
{
    (void)fd;
    errno = EBADF;
    return -1;
}

int _lseek(int fd, int off, int whence)
{
    (void)fd;
    (void)off;
    (void)whence;
    errno = ESPIPE;
    return -1;
}

int _fstat(int fd, struct stat *st)
{
    (void)fd;
    st->st_mode = S_IFCHR;
    return 0;
}

int _isatty(int fd)
{
    return fd >= 0 && fd <= 2;
}

int _getpid(void)
{
    return 1;
}

int _kill(int pid, int sig)
{
    (void)pid;
    (void)sig;
    errno = EINVAL;
    return -1;
}

void _exit(int status)
{
    board_exit(status);
}
