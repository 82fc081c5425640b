/* keyfile.c - loading and creating deployment key files (keyfile.h). */
#include <gadpp_host/keyfile.h>

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *gadpp_keyfile_path(const char *arg)
{
    const char *env;
    if (arg)
        return arg;
    env = getenv(GADPP_KEY_FILE_ENV);
    return env && env[0] ? env : NULL;
}

/* Reads up to n bytes, retrying short reads; returns the count or -1. */
static ssize_t read_full(int fd, unsigned char *buf, size_t n)
{
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, buf + got, n - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return -1;
        if (r == 0)
            break;
        got += (size_t)r;
    }
    return (ssize_t)got;
}

int gadpp_keyfile_load(const char *path, gadpp_auth_key *k, char *err, size_t errlen)
{
    /* One byte more than a key, so that a longer file shows as too long. */
    unsigned char buf[GADPP_AUTH_KEY_LEN + 1];
    struct stat st;
    ssize_t n;
    int fd, rc = -1;
    if (!path || !k) {
        snprintf(err, errlen, "key file: no path given");
        return -1;
    }
    fd = open(path, O_RDONLY);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open key file: %s", path, strerror(errno));
        return -1;
    }
    if (fstat(fd, &st) != 0) {
        snprintf(err, errlen, "%s: cannot stat key file: %s", path, strerror(errno));
        goto cleanup;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: key file is not a regular file", path);
        goto cleanup;
    }
    if (st.st_mode & (S_IRWXG | S_IRWXO)) {
        snprintf(err, errlen, "%s: key file mode %03o lets group or others in; chmod 600 it",
                 path, (unsigned)(st.st_mode & 0777));
        goto cleanup;
    }
    n = read_full(fd, buf, sizeof buf);
    if (n < 0) {
        snprintf(err, errlen, "%s: cannot read key file: %s", path, strerror(errno));
        goto cleanup;
    }
    if (n != GADPP_AUTH_KEY_LEN) {
        snprintf(err, errlen, "%s: key file holds %s%d bytes, a key is exactly %d", path,
                 n > GADPP_AUTH_KEY_LEN ? "more than " : "", (int)(n > GADPP_AUTH_KEY_LEN ? GADPP_AUTH_KEY_LEN : n),
                 GADPP_AUTH_KEY_LEN);
        goto cleanup;
    }
    if (gadpp_auth_key_init(k, buf, GADPP_AUTH_KEY_LEN) != 0) {
        snprintf(err, errlen, "%s: key rejected", path);
        goto cleanup;
    }
    rc = 0;
cleanup:
    /* volatile: a plain memset of a dying buffer may be optimised away. */
    {
        volatile unsigned char *p = buf;
        size_t i;
        for (i = 0; i < sizeof buf; i++)
            p[i] = 0;
    }
    close(fd);
    return rc;
}

int gadpp_keyfile_create(const char *path, char *err, size_t errlen)
{
    unsigned char buf[GADPP_AUTH_KEY_LEN];
    int rnd, fd, rc = -1;
    ssize_t n;
    if (!path) {
        snprintf(err, errlen, "key file: no path given");
        return -1;
    }
    rnd = open("/dev/urandom", O_RDONLY);
    if (rnd < 0) {
        snprintf(err, errlen, "/dev/urandom: %s", strerror(errno));
        return -1;
    }
    n = read_full(rnd, buf, sizeof buf);
    close(rnd);
    if (n != (ssize_t)sizeof buf) {
        snprintf(err, errlen, "/dev/urandom: short read");
        return -1;
    }
    /* O_EXCL: never overwrite a deployment's key by accident. */
    fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot create key file: %s", path, strerror(errno));
        goto wipe;
    }
    /* The umask could only have narrowed 0600; make it exactly 0600. */
    if (fchmod(fd, 0600) != 0 || write(fd, buf, sizeof buf) != (ssize_t)sizeof buf || fsync(fd) != 0) {
        snprintf(err, errlen, "%s: cannot write key file: %s", path, strerror(errno));
        close(fd);
        unlink(path);
        goto wipe;
    }
    if (close(fd) != 0) {
        snprintf(err, errlen, "%s: cannot write key file: %s", path, strerror(errno));
        unlink(path);
        goto wipe;
    }
    rc = 0;
wipe:
    {
        volatile unsigned char *p = buf;
        size_t i;
        for (i = 0; i < sizeof buf; i++)
            p[i] = 0;
    }
    return rc;
}
