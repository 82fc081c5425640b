/*
 * keypage_main.c - gadpp-fw-keypage: provisions a sensor node's deployment
 * key into a flash page image for the Cortex-M4F port (keypage.h).
 *
 *   gadpp-fw-keypage --key FILE OUT   writes OUT: a FW_M4_KEY_PAGE-byte
 *                                     image, erased (0xFF) but for the key
 *                                     record, mode 0600; OUT must not exist
 *   gadpp-fw-keypage --addr           prints the page's address, for
 *                                     QEMU's -device loader,addr=... or a
 *                                     flash programmer
 *
 * FILE is a key file from gadpp-keygen, checked by the same rules as the
 * host processes' --key (gadpp_host/keyfile.h). The image holds the key in
 * clear, as the flash page will: it gets the key file's protection, and
 * whoever programs boards should delete it afterwards.
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include "keypage.h"

static void wipe(void *p, size_t n)
{
    volatile unsigned char *b = p;
    while (n--)
        *b++ = 0;
}

/* Reads the raw key of a file gadpp_keyfile_load has accepted into k, and
 * checks that the bytes are that key (the file could change in between). */
static int read_key(const char *path, const gadpp_auth_key *k, uint8_t key[GADPP_AUTH_KEY_LEN])
{
    static const uint8_t probe[] = "gadpp-fw-keypage probe";
    uint8_t a[GADPP_SHA256_LEN], b[GADPP_SHA256_LEN];
    gadpp_auth_key again;
    FILE *f = fopen(path, "rb");
    int ok;
    if (!f) {
        fprintf(stderr, "gadpp-fw-keypage: %s: cannot open key file: %s\n", path, strerror(errno));
        return -1;
    }
    ok = fread(key, 1, GADPP_AUTH_KEY_LEN, f) == GADPP_AUTH_KEY_LEN;
    fclose(f);
    ok = ok && gadpp_auth_key_init(&again, key, GADPP_AUTH_KEY_LEN) == 0 &&
         gadpp_hmac_sha256(k, probe, sizeof probe, a) == 0 &&
         gadpp_hmac_sha256(&again, probe, sizeof probe, b) == 0 && !memcmp(a, b, sizeof a);
    wipe(&again, sizeof again);
    if (!ok)
        fprintf(stderr, "gadpp-fw-keypage: %s: key file changed while being read\n", path);
    return ok ? 0 : -1;
}

static int write_page(const char *out, const uint8_t key[GADPP_AUTH_KEY_LEN])
{
    static uint8_t page[FW_M4_KEY_PAGE];
    int fd, rc = -1;
    memset(page, 0xFF, sizeof page);
    fw_m4_keypage_encode(page, key);
    /* O_EXCL, as gadpp-keygen: never overwrite a provisioned image. */
    fd = open(out, O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        fprintf(stderr, "gadpp-fw-keypage: %s: cannot create: %s\n", out, strerror(errno));
        goto done;
    }
    if (fchmod(fd, 0600) != 0 || write(fd, page, sizeof page) != (ssize_t)sizeof page ||
        fsync(fd) != 0) {
        fprintf(stderr, "gadpp-fw-keypage: %s: cannot write: %s\n", out, strerror(errno));
        close(fd);
        unlink(out);
        goto done;
    }
    if (close(fd) != 0) {
        fprintf(stderr, "gadpp-fw-keypage: %s: cannot write: %s\n", out, strerror(errno));
        unlink(out);
        goto done;
    }
    rc = 0;
done:
    wipe(page, sizeof page);
    return rc;
}

static const char help[] =
    "gadpp-fw-keypage - writes the sensor node's key page image from a key file\n"
    "usage: gadpp-fw-keypage --key FILE OUT | --addr\n"
    "  --key FILE   the gadpp-keygen key file\n"
    "  OUT          the key page image to write (mode 0600; OUT must not exist), for QEMU's\n"
    "               -device loader or a flash programmer\n"
    "  --addr       print the key page's flash address instead\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--key", 1}, {"--addr", 0}, {NULL, 0}};

int main(int argc, char **argv)
{
    gadpp_auth_key k;
    uint8_t key[GADPP_AUTH_KEY_LEN];
    char err[512];
    int rc = 1, r, addr = 0;
    const char *key_path = NULL, *out = NULL, *a, *v;
    gadpp_cli cli;

    gadpp_cli_begin(&cli, "gadpp-fw-keypage", help, opts, 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--key"))
            key_path = v;
        else
            addr = 1;
    }
    if (r < 0)
        return cli.status;
    if (addr) {
        if (key_path || argc > cli.operand)
            return gadpp_cli_usage(&cli, "--addr takes nothing else");
        printf("0x%08lx\n", (unsigned long)FW_M4_KEY_ADDR);
        return 0;
    }
    if (!key_path || argc == cli.operand)
        return gadpp_cli_usage(&cli, "needs --key FILE and OUT");
    out = argv[cli.operand];
    if (gadpp_keyfile_load(key_path, &k, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-fw-keypage: %s\n", err);
        return 1;
    }
    if (read_key(key_path, &k, key) == 0 && write_page(out, key) == 0)
        rc = 0;
    wipe(key, sizeof key);
    wipe(&k, sizeof k);
    return rc;
}
