/*
 * keypage_main.c - gadpp-fw-keypage: provisions a sensor node's keys into a
 * flash page image for the Cortex-M4F port (keypage.h).
 *
 *   gadpp-fw-keypage --key FILE OUT   writes OUT: a FW_M4_KEY_PAGE-byte
 *                                     image, erased (0xFF) but for the key
 *                                     record, mode 0600; OUT must not exist
 *   gadpp-fw-keypage --insecure OUT   the same with the insecure record: the
 *                                     board runs without keys, and says so
 *   gadpp-fw-keypage --addr           prints the page's address, for
 *                                     QEMU's -device loader,addr=... or a
 *                                     flash programmer
 *
 * FILE is the node's key file from gadpp-keygen --node ID --cluster C,
 * checked by the same rules as gadpp-node's (gadpp_host/keyfile.h): its
 * node key and cluster key go into the page, and a master key file is
 * refused (a board must never hold it). The image holds the keys in clear,
 * as the flash page will: it gets the key file's protection, and whoever
 * programs boards should delete it afterwards.
 */
#include <stdio.h>
#include <string.h>

#include <gadpp/kdf.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include "keypage.h"

/* The node's keys of a node key file into *k. */
static int read_keys(const char *path, fw_m4_keys *k)
{
    gadpp_keyset ks;
    char err[600];
    int i, rc = -1;
    const uint8_t *node = NULL, *cluster = NULL;
    if (gadpp_keyset_load(path, &ks, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-fw-keypage: %s\n", err);
        return -1;
    }
    {
        /* The page has room for one epoch's keys: taking one of a
         * rotation's two silently would leave the board on the wrong one. */
        unsigned ep[2];
        if (gadpp_keyset_epochs(&ks, ep) != 1) {
            fprintf(stderr, "gadpp-fw-keypage: %s: keys of epochs %u and %u (a rotation's file); "
                    "a key page holds one epoch: give the node's file of one epoch\n", path, ep[0],
                    ep[1]);
            gadpp_keyset_wipe(&ks);
            return -1;
        }
    }
    for (i = 0; i < ks.n; i++) {
        if (ks.rec[i].kind == GADPP_KEY_NODE) {
            node = ks.rec[i].key;
            k->node_id = (uint32_t)ks.rec[i].id;
        } else if (ks.rec[i].kind == GADPP_KEY_CLUSTER) {
            cluster = ks.rec[i].key;
            k->cluster = (uint32_t)ks.rec[i].id;
        }
    }
    if (gadpp_keyset_find(&ks, GADPP_KEY_MASTER, 0) || !node || !cluster) {
        fprintf(stderr, "gadpp-fw-keypage: %s: not a node key file (gadpp-keygen --node ID "
                "--cluster C): a board holds its own node and cluster keys, never the master\n", path);
    } else {
        memcpy(k->node, node, GADPP_AUTH_KEY_LEN);
        memcpy(k->cluster_key, cluster, GADPP_AUTH_KEY_LEN);
        rc = 0;
    }
    gadpp_keyset_wipe(&ks);
    return rc;
}

static int write_page(const char *out, const fw_m4_keys *key)
{
    static uint8_t page[FW_M4_KEY_PAGE];
    char err[512];
    int rc;
    memset(page, 0xFF, sizeof page);
    fw_m4_keypage_encode(page, key);
    rc = gadpp_keyfile_write_secret(out, page, sizeof page, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "gadpp-fw-keypage: %s\n", err);
    gadpp_wipe(page, sizeof page);
    return rc;
}

static const char help[] =
    "gadpp-fw-keypage - writes the sensor node's key page image from its key file\n"
    "usage: gadpp-fw-keypage --key FILE OUT | --insecure OUT | --addr\n"
    "  --key FILE   the node's key file (gadpp-keygen --master M --node ID --cluster C)\n"
    "  --insecure   the page that lets the board run without keys (it says so at boot)\n"
    "  OUT          the key page image to write (mode 0600; OUT must not exist), for QEMU's\n"
    "               -device loader or a flash programmer\n"
    "  --addr       print the key page's flash address instead\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--key", 1}, {"--insecure", 0}, {"--addr", 0}, {NULL, 0}};

int main(int argc, char **argv)
{
    fw_m4_keys k;
    int rc = 1, r, addr = 0, insecure = 0;
    const char *key_path = NULL, *out = NULL, *a, *v;
    gadpp_cli cli;

    gadpp_cli_begin(&cli, "gadpp-fw-keypage", help, opts, 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--key"))
            key_path = v;
        else if (!strcmp(a, "--insecure"))
            insecure = 1;
        else
            addr = 1;
    }
    if (r < 0)
        return cli.status;
    if (addr) {
        if (key_path || insecure || argc > cli.operand)
            return gadpp_cli_usage(&cli, "--addr takes nothing else");
        printf("0x%08lx\n", (unsigned long)FW_M4_KEY_ADDR);
        return 0;
    }
    if (!key_path == !insecure || argc == cli.operand)
        return gadpp_cli_usage(&cli, "needs --key FILE or --insecure, and OUT");
    out = argv[cli.operand];
    memset(&k, 0, sizeof k);
    if (insecure)
        rc = write_page(out, NULL) == 0 ? 0 : 1;
    else if (read_keys(key_path, &k) == 0 && write_page(out, &k) == 0)
        rc = 0;
    gadpp_wipe(&k, sizeof k);
    return rc;
}
