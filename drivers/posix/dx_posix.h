/* dx_posix.h - the DX sink of the host (dx.h): files in the DX directory
 * given at start (ins --dx-dir, default the working directory). Private to
 * drivers/posix. */
#ifndef DX_POSIX_H
#define DX_POSIX_H

#include "dx.h"

/* Open the directory (kept open: file names are resolved in it, whatever
 * the working directory does later). Returns 0 or a negative errno. */
int dx_posix_open_dir(const char *dir);
void dx_posix_close_dir(void);
const dx_sink_t *dx_posix_sink(void);
const char *dx_posix_dir(void);
/* The directory's descriptor (for other files of the run kept in it: the
 * JUnit report of EC TEST), or -1 before dx_posix_open_dir. */
int dx_posix_dir_fd(void);

#endif
