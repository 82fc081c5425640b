/*
 * test_tmpdir.h - a scratch directory per test program, made by the group
 * setup and removed with everything in it by the teardown. Static
 * functions only: each test includes it.
 */
#ifndef TEST_TMPDIR_H
#define TEST_TMPDIR_H

#include <stdio.h>
#include <stdlib.h>

static char tmpdir[64];

/// Makes /tmp/PROG.XXXXXX into tmpdir; 0, or -1 when mkdtemp fails.
static int tmpdir_make(const char *prog)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/%s.XXXXXX", prog);
    return mkdtemp(tmpdir) ? 0 : -1;
}

/// A group teardown: removes tmpdir and what it holds.
static int tmpdir_remove(void **state)
{
    char cmd[128];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

/// tmpdir/name into out.
static void tmp_path(char *out, size_t cap, const char *name)
{
    snprintf(out, cap, "%s/%s", tmpdir, name);
}

#endif /* TEST_TMPDIR_H */
