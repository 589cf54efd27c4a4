/* bit_hooks.c - the default test hook: nothing (see bit.h). Weak, in a file
 * of its own so that a test build's strong definition replaces it and the
 * callers cannot inline it. */
#include "bit.h"

__attribute__((weak)) void bit_test_hook(const bit_hook_info_t *h)
{
    (void)h;
}
