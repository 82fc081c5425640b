/* keyfile.c - loading and creating deployment key files (keyfile.h). */
#include <gadpp_host/keyfile.h>

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *gadpp_keyfile_path(const char *arg, const char *name, char *buf, size_t cap)
{
    const char *dir;
    int n;
    if (arg)
        return arg;
    dir = getenv(GADPP_KEY_DIR_ENV);
    if (!dir || !dir[0] || !name || !buf)
        return NULL;
    n = snprintf(buf, cap, "%s/%s", dir, name);
    return n > 0 && (size_t)n < cap ? buf : NULL;
}

int gadpp_keyfile_require(const char *prog, const char *path, int insecure)
{
    if (path)
        return 0;
    if (!insecure) {
        fprintf(stderr, "%s: no key file: give --key FILE, set " GADPP_KEY_DIR_ENV
                " (gadpp-keygen --deploy writes one), or run with --insecure\n", prog);
        return -1;
    }
    fprintf(stderr, "%s: INSECURE: running without keys, messages are neither signed nor checked\n",
            prog);
    return 0;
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

/* Opens and reads a secret file into buf[0..cap): a regular file that only
 * its owner may read. Returns the byte count (cap means "cap or more"), or
 * -1 with err. The caller wipes buf. */
static ssize_t read_secret(const char *path, unsigned char *buf, size_t cap, char *err, size_t errlen)
{
    struct stat st;
    ssize_t n = -1;
    int fd;
    if (!path) {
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
    } else if (!S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: key file is not a regular file", path);
    } else if (st.st_mode & (S_IRWXG | S_IRWXO)) {
        snprintf(err, errlen, "%s: key file mode %03o lets group or others in; chmod 600 it",
                 path, (unsigned)(st.st_mode & 0777));
    } else if ((n = read_full(fd, buf, cap)) < 0) {
        snprintf(err, errlen, "%s: cannot read key file: %s", path, strerror(errno));
    }
    close(fd);
    return n;
}

int gadpp_keyfile_load(const char *path, gadpp_auth_key *k, char *err, size_t errlen)
{
    /* One byte more than a key, so that a longer file shows as too long. */
    unsigned char buf[GADPP_AUTH_KEY_LEN + 1];
    ssize_t n;
    int rc = -1;
    if (!k) {
        snprintf(err, errlen, "key file: no key to load into");
        return -1;
    }
    n = read_secret(path, buf, sizeof buf, err, errlen);
    if (n < 0)
        goto cleanup;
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
    gadpp_wipe(buf, sizeof buf);
    return rc;
}

int gadpp_keyfile_write_secret(const char *path, const void *buf, size_t len, char *err,
                               size_t errlen)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot create key file: %s", path, strerror(errno));
        return -1;
    }
    /* The umask could only have narrowed 0600; make it exactly 0600. */
    if (fchmod(fd, 0600) != 0 || write(fd, buf, len) != (ssize_t)len || fsync(fd) != 0) {
        snprintf(err, errlen, "%s: cannot write key file: %s", path, strerror(errno));
        close(fd);
        unlink(path);
        return -1;
    }
    if (close(fd) != 0) {
        snprintf(err, errlen, "%s: cannot write key file: %s", path, strerror(errno));
        unlink(path);
        return -1;
    }
    return 0;
}

int gadpp_keyfile_random(uint8_t *buf, size_t len, char *err, size_t errlen)
{
    int rnd = open("/dev/urandom", O_RDONLY);
    ssize_t n;
    if (rnd < 0) {
        snprintf(err, errlen, "/dev/urandom: %s", strerror(errno));
        return -1;
    }
    n = read_full(rnd, buf, len);
    close(rnd);
    if (n != (ssize_t)len) {
        gadpp_wipe(buf, len);
        snprintf(err, errlen, "/dev/urandom: short read");
        return -1;
    }
    return 0;
}

int gadpp_keyfile_create(const char *path, char *err, size_t errlen)
{
    unsigned char buf[GADPP_AUTH_KEY_LEN];
    int rc;
    if (!path) {
        snprintf(err, errlen, "key file: no path given");
        return -1;
    }
    if (gadpp_keyfile_random(buf, sizeof buf, err, errlen) != 0)
        return -1;
    rc = gadpp_keyfile_write_secret(path, buf, sizeof buf, err, errlen);
    gadpp_wipe(buf, sizeof buf);
    return rc;
}

#define KS_HEAD 12
#define KS_HEAD2 36     /* version 2: the head and the schedule */
#define KS_REC (8 + GADPP_AUTH_KEY_LEN)

void gadpp_keyset_wipe(gadpp_keyset *ks)
{
    if (ks)
        gadpp_wipe(ks, sizeof *ks);
}

static int kind_ok(unsigned k)
{
    return k >= GADPP_KEY_MASTER && k <= GADPP_KEY_CLUSTER;
}

static int64_t be64(const unsigned char *p)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; i++)
        v = v << 8 | p[i];
    return (int64_t)v;
}

static void put_be64(unsigned char *p, int64_t x)
{
    uint64_t v = (uint64_t)x;
    int i;
    for (i = 7; i >= 0; i--, v >>= 8)
        p[i] = (unsigned char)v;
}

int gadpp_keyset_epochs(const gadpp_keyset *ks, unsigned epochs[2])
{
    int i, n = 0;
    if (!ks)
        return 0;
    for (i = 0; i < ks->n; i++) {
        unsigned e = ks->rec[i].epoch;
        if (n > 0 && e == epochs[0])
            continue;
        if (n > 1 && e == epochs[1])
            continue;
        if (n == 2)
            return 3;       /* more than two: refused by the loader */
        epochs[n++] = e;
    }
    if (n == 2 && epochs[0] > epochs[1]) {
        unsigned t = epochs[0];
        epochs[0] = epochs[1];
        epochs[1] = t;
    }
    return n;
}

/* The rules of a loaded or written set (keyfile.h). Returns 0 or -1 with err. */
static int keyset_valid(const char *path, const gadpp_keyset *ks, char *err, size_t errlen)
{
    unsigned ep[2];
    int i, j, n = gadpp_keyset_epochs(ks, ep);
    for (i = 0; i < ks->n; i++) {
        if (ks->rec[i].epoch < 1) {
            snprintf(err, errlen, "%s: key record %d: epoch 0 (epochs count from 1)", path, i + 1);
            return -1;
        }
        for (j = 0; j < i; j++)
            if (ks->rec[j].kind == ks->rec[i].kind && ks->rec[j].id == ks->rec[i].id &&
                ks->rec[j].epoch == ks->rec[i].epoch) {
                snprintf(err, errlen, "%s: key records %d and %d: the same key twice (kind %d, id "
                         "%d, epoch %u)", path, j + 1, i + 1, (int)ks->rec[i].kind,
                         (int)ks->rec[i].id, (unsigned)ks->rec[i].epoch);
                return -1;
            }
    }
    if (n > 2) {
        snprintf(err, errlen, "%s: keys of more than two epochs (a rotation has an old and a new)",
                 path);
        return -1;
    }
    if (n == 2 && !ks->has_schedule) {
        snprintf(err, errlen, "%s: keys of epochs %u and %u but no schedule between them", path,
                 ep[0], ep[1]);
        return -1;
    }
    if (ks->has_schedule && gadpp_key_schedule_check(&ks->schedule) != 0) {
        snprintf(err, errlen, "%s: rotation schedule out of order (accept from %lld us, sign from "
                 "%lld us, old until %lld us: each must be at or after the one before)", path,
                 (long long)ks->schedule.accept_from_us, (long long)ks->schedule.sign_from_us,
                 (long long)ks->schedule.old_until_us);
        return -1;
    }
    if (n == 2)
        for (i = 0; i < ks->n; i++) {
            unsigned other = ks->rec[i].epoch == ep[0] ? ep[1] : ep[0];
            if (!gadpp_keyset_find_epoch(ks, ks->rec[i].kind, ks->rec[i].id, other)) {
                snprintf(err, errlen, "%s: key record %d (kind %d, id %d) of epoch %u has no "
                         "counterpart of epoch %u: both epochs must hold the same keys", path,
                         i + 1, (int)ks->rec[i].kind, (int)ks->rec[i].id,
                         (unsigned)ks->rec[i].epoch, other);
                return -1;
            }
        }
    return 0;
}

int gadpp_keyset_load(const char *path, gadpp_keyset *ks, char *err, size_t errlen)
{
    unsigned char buf[KS_HEAD2 + GADPP_KEYSET_MAX * KS_REC + 1];
    ssize_t n;
    int i, rc = -1, count, version, head;
    if (!ks) {
        snprintf(err, errlen, "key file: no key set to load into");
        return -1;
    }
    memset(ks, 0, sizeof *ks);
    n = read_secret(path, buf, sizeof buf, err, errlen);
    if (n < 0)
        goto cleanup;
    if (n == GADPP_AUTH_KEY_LEN) {
        ks->n = 1;
        ks->rec[0].kind = GADPP_KEY_MASTER;
        ks->rec[0].epoch = 1;
        memcpy(ks->rec[0].key, buf, GADPP_AUTH_KEY_LEN);
        rc = 0;
        goto cleanup;
    }
    if (n < KS_HEAD || memcmp(buf, GADPP_KEYSET_MAGIC, 8) != 0) {
        snprintf(err, errlen, "%s: neither a master key (%d bytes) nor a role key file (%s)", path,
                 GADPP_AUTH_KEY_LEN, GADPP_KEYSET_MAGIC);
        goto cleanup;
    }
    version = buf[8];
    count = buf[9];
    if (version != 1 && version != 2) {
        snprintf(err, errlen, "%s: key file version %u, this build reads versions 1 and 2", path,
                 buf[8]);
        goto cleanup;
    }
    head = version == 1 ? KS_HEAD : KS_HEAD2;
    if (count < 1 || count > GADPP_KEYSET_MAX || n != head + count * KS_REC) {
        snprintf(err, errlen, "%s: key file says %d keys in %ld bytes, expected 1..%d keys of %d bytes "
                 "after a %d-byte head", path, count, (long)n, GADPP_KEYSET_MAX, KS_REC, head);
        goto cleanup;
    }
    if (version == 2) {
        if (buf[10] > 1) {
            snprintf(err, errlen, "%s: key file flags %u, this build knows 0 and 1", path, buf[10]);
            goto cleanup;
        }
        ks->has_schedule = buf[10];
        ks->schedule.accept_from_us = be64(buf + 12);
        ks->schedule.sign_from_us = be64(buf + 20);
        ks->schedule.old_until_us = be64(buf + 28);
    }
    for (i = 0; i < count; i++) {
        const unsigned char *r = buf + head + i * KS_REC;
        uint32_t id = (uint32_t)r[4] << 24 | (uint32_t)r[5] << 16 | (uint32_t)r[6] << 8 | r[7];
        if (!kind_ok(r[0]) || id > 0x7fffffffu) {
            snprintf(err, errlen, "%s: key record %d: unknown kind %u or id %lu", path, i + 1, r[0],
                     (unsigned long)id);
            goto cleanup;
        }
        ks->rec[i].kind = (gadpp_key_kind)r[0];
        ks->rec[i].id = (int32_t)id;
        ks->rec[i].epoch = version == 1 ? 1 : (uint16_t)(r[2] << 8 | r[3]);
        memcpy(ks->rec[i].key, r + 8, GADPP_AUTH_KEY_LEN);
    }
    ks->n = count;
    rc = keyset_valid(path, ks, err, errlen);
cleanup:
    gadpp_wipe(buf, sizeof buf);
    if (rc != 0)
        gadpp_keyset_wipe(ks);
    return rc;
}

int gadpp_keyset_write(const char *path, const gadpp_keyset *keys, char *err, size_t errlen)
{
    unsigned char buf[KS_HEAD2 + GADPP_KEYSET_MAX * KS_REC];
    gadpp_keyset copy, *ks = &copy;
    size_t len;
    int i, rc, version = 1, head;
    if (!path || !keys || keys->n < 1 || keys->n > GADPP_KEYSET_MAX) {
        snprintf(err, errlen, "%s: no keys to write", path ? path : "key file");
        return -1;
    }
    /* Epoch 0 is a set filled before rotation existed: epoch 1. */
    copy = *keys;
    for (i = 0; i < ks->n; i++)
        if (ks->rec[i].epoch == 0)
            ks->rec[i].epoch = 1;
    if (keyset_valid(path, ks, err, errlen) != 0) {
        gadpp_keyset_wipe(&copy);
        return -1;
    }
    for (i = 0; i < ks->n; i++)
        if (ks->rec[i].epoch != 1)
            version = 2;
    if (ks->has_schedule)
        version = 2;
    head = version == 1 ? KS_HEAD : KS_HEAD2;
    memset(buf, 0, sizeof buf);
    memcpy(buf, GADPP_KEYSET_MAGIC, 8);
    buf[8] = (unsigned char)version;
    buf[9] = (unsigned char)ks->n;
    if (version == 2 && ks->has_schedule) {
        buf[10] = 1;
        put_be64(buf + 12, ks->schedule.accept_from_us);
        put_be64(buf + 20, ks->schedule.sign_from_us);
        put_be64(buf + 28, ks->schedule.old_until_us);
    }
    for (i = 0; i < ks->n; i++) {
        unsigned char *r = buf + head + i * KS_REC;
        uint32_t id = (uint32_t)ks->rec[i].id;
        r[0] = (unsigned char)ks->rec[i].kind;
        if (version == 2) {
            r[2] = (unsigned char)(ks->rec[i].epoch >> 8);
            r[3] = (unsigned char)ks->rec[i].epoch;
        }
        r[4] = (unsigned char)(id >> 24);
        r[5] = (unsigned char)(id >> 16);
        r[6] = (unsigned char)(id >> 8);
        r[7] = (unsigned char)id;
        memcpy(r + 8, ks->rec[i].key, GADPP_AUTH_KEY_LEN);
    }
    len = (size_t)head + (size_t)ks->n * KS_REC;
    rc = gadpp_keyfile_write_secret(path, buf, len, err, errlen);
    gadpp_wipe(buf, sizeof buf);
    gadpp_keyset_wipe(&copy);
    return rc;
}

const uint8_t *gadpp_keyset_find_epoch(const gadpp_keyset *ks, gadpp_key_kind kind, int32_t id,
                                       unsigned epoch)
{
    int i;
    if (!ks)
        return NULL;
    for (i = 0; i < ks->n; i++)
        if (ks->rec[i].kind == kind && ks->rec[i].epoch == epoch &&
            (kind == GADPP_KEY_MASTER || kind == GADPP_KEY_PATH || ks->rec[i].id == id))
            return ks->rec[i].key;
    return NULL;
}

const uint8_t *gadpp_keyset_find(const gadpp_keyset *ks, gadpp_key_kind kind, int32_t id)
{
    unsigned ep[2];
    int n = gadpp_keyset_epochs(ks, ep);
    if (n < 1 || n > 2)
        return NULL;
    return gadpp_keyset_find_epoch(ks, kind, id, ep[n - 1]);
}
