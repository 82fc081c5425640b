/* test_keyring.c - the deployment's key files and keyrings
 * (gadpp_host/keyfile.h, keyring.h): role files round trip at mode 0600 and
 * are refused when damaged; a node's keyring holds only its own keys (it
 * cannot sign or check a path, nor another node's alert, nor another
 * cluster's report); the master's derives every key and checks every
 * message under its sender's key; the cluster id lies where keyring.h says
 * in the generated encoders. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gadpp/error.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_host/keyring.h>

#include "gadpp_alert_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_path_t.h"
#include "gadpp_report_t.h"

#include "test_tmpdir.h"

static void master_set(gadpp_keyset *ks, uint8_t seed)
{
    memset(ks, 0, sizeof *ks);
    ks->n = 1;
    ks->rec[0].kind = GADPP_KEY_MASTER;
    for (int i = 0; i < GADPP_AUTH_KEY_LEN; i++)
        ks->rec[0].key[i] = (uint8_t)(seed + 3 * i);
}

/* node `id` of `cluster`'s key set, derived from ms's master (as gadpp-keygen --node) */
static void node_set(gadpp_keyset *ks, const gadpp_keyset *ms, int32_t id, int32_t cluster)
{
    memset(ks, 0, sizeof *ks);
    ks->n = 2;
    ks->rec[0].kind = GADPP_KEY_NODE;
    ks->rec[0].id = id;
    ks->rec[1].kind = GADPP_KEY_CLUSTER;
    ks->rec[1].id = cluster;
    assert_int_equal(gadpp_kdf_derive(ms->rec[0].key, GADPP_KEY_NODE, id, ks->rec[0].key), 0);
    assert_int_equal(gadpp_kdf_derive(ms->rec[0].key, GADPP_KEY_CLUSTER, cluster, ks->rec[1].key), 0);
}

static void write_bytes(const char *path, const void *b, size_t n, mode_t mode)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(b, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(chmod(path, mode), 0);
}

static void test_role_file_round_trip_and_refusals(void **state)
{
    char path[128], err[300];
    gadpp_keyset ms, ks, back;
    unsigned char raw[200];
    struct stat st;
    FILE *f;
    size_t n;
    (void)state;
    tmp_path(path, sizeof path, "node-7.key");
    master_set(&ms, 9);
    node_set(&ks, &ms, 7, 3);
    assert_int_equal(gadpp_keyset_write(path, &ks, err, sizeof err), 0);
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);
    assert_int_equal(st.st_size, 12 + 2 * 40);
    /* never overwritten */
    assert_int_equal(gadpp_keyset_write(path, &ks, err, sizeof err), -1);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), 0);
    assert_int_equal(back.n, 2);
    assert_memory_equal(gadpp_keyset_find(&back, GADPP_KEY_NODE, 7), ks.rec[0].key, 32);
    assert_memory_equal(gadpp_keyset_find(&back, GADPP_KEY_CLUSTER, 3), ks.rec[1].key, 32);
    assert_null(gadpp_keyset_find(&back, GADPP_KEY_NODE, 8));
    assert_null(gadpp_keyset_find(&back, GADPP_KEY_CLUSTER, 4));
    assert_null(gadpp_keyset_find(&back, GADPP_KEY_MASTER, 0));
    assert_null(gadpp_keyset_find(&back, GADPP_KEY_PATH, 0));

    /* damaged copies, each refused with the file and the problem named */
    f = fopen(path, "rb");
    assert_non_null(f);
    n = fread(raw, 1, sizeof raw, f);
    fclose(f);
    assert_int_equal(n, 92);
    tmp_path(path, sizeof path, "bad.key");
    write_bytes(path, raw, n, 0644);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), -1);
    assert_non_null(strstr(err, "644"));
    write_bytes(path, raw, n - 1, 0600);            /* one byte short */
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), -1);
    assert_non_null(strstr(err, "2 keys in 91 bytes"));
    raw[8] = 2;                                     /* a version this build does not read */
    write_bytes(path, raw, n, 0600);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), -1);
    assert_non_null(strstr(err, "version 2"));
    raw[8] = 1;
    raw[12] = 9;                                    /* unknown kind */
    write_bytes(path, raw, n, 0600);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown kind 9"));
    raw[12] = GADPP_KEY_NODE;
    raw[0] = 'X';                                   /* bad magic */
    write_bytes(path, raw, n, 0600);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), -1);
    assert_non_null(strstr(err, "neither a master key"));
    /* 32 raw bytes: a master key file */
    write_bytes(path, ms.rec[0].key, 32, 0600);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), 0);
    assert_int_equal(back.n, 1);
    assert_non_null(gadpp_keyset_find(&back, GADPP_KEY_MASTER, 0));
    gadpp_keyset_wipe(&back);
    assert_int_equal(back.n, 0);
}

/* cluster_id is the int32 at GADPP_KEYRING_CLUSTER_OFFSET in both messages */
static void test_cluster_offset_matches_encoder(void **state)
{
    gadpp_report_t r;
    gadpp_heartbeat_t h;
    uint8_t b[512];
    static const uint8_t want[4] = {0x01, 0x02, 0x03, 0x04};
    (void)state;
    memset(&r, 0, sizeof r);
    r.node_id = 0x7f7f7f7f;
    r.cluster_id = 0x01020304;
    assert_true(gadpp_report_t_encode(b, 0, sizeof b, &r) > GADPP_KEYRING_CLUSTER_OFFSET + 4);
    assert_memory_equal(b + GADPP_KEYRING_CLUSTER_OFFSET, want, 4);
    memset(&h, 0, sizeof h);
    h.node_id = 0x7f7f7f7f;
    h.cluster_id = 0x01020304;
    assert_true(gadpp_heartbeat_t_encode(b, 0, sizeof b, &h) > GADPP_KEYRING_CLUSTER_OFFSET + 4);
    assert_memory_equal(b + GADPP_KEYRING_CLUSTER_OFFSET, want, 4);
}

static int enc_alert(uint8_t *b, int cap, int32_t sender, int32_t cluster)
{
    gadpp_alert_t a;
    memset(&a, 0, sizeof a);
    a.hdr.version = GADPP_HEADER_T_VERSION;
    a.hdr.sender = sender;
    a.cluster_id = cluster;
    a.head_id = sender;
    return gadpp_alert_t_encode(b, 0, cap, &a);
}

static int enc_report(uint8_t *b, int cap, int32_t sender, int32_t cluster)
{
    gadpp_report_t r;
    memset(&r, 0, sizeof r);
    r.hdr.version = GADPP_HEADER_T_VERSION;
    r.hdr.sender = sender;
    r.node_id = sender;
    r.cluster_id = cluster;
    return gadpp_report_t_encode(b, 0, cap, &r);
}

static int enc_path(uint8_t *b, int cap)
{
    gadpp_path_t p;
    memset(&p, 0, sizeof p);
    p.hdr.version = GADPP_HEADER_T_VERSION;
    p.hdr.sender = GADPP_SENDER_BASESTATION;
    return gadpp_path_t_encode(b, 0, cap, &p);
}

static void test_node_holds_only_its_own_keys(void **state)
{
    static gadpp_keyring base, node7, node8, other;
    gadpp_keyset ms, ks, os;
    char err[200];
    uint8_t b[1024];
    int n;
    (void)state;
    master_set(&ms, 9);
    assert_int_equal(gadpp_keyring_init(&base, &ms, err, sizeof err), 0);
    node_set(&ks, &ms, 7, 3);
    assert_int_equal(gadpp_keyring_init(&node7, &ks, err, sizeof err), 0);
    node_set(&ks, &ms, 8, 4);
    assert_int_equal(gadpp_keyring_init(&node8, &ks, err, sizeof err), 0);
    master_set(&os, 10);                             /* another deployment */
    assert_int_equal(gadpp_keyring_init(&other, &os, err, sizeof err), 0);
    assert_null(gadpp_keyring_key(&node7, GADPP_KEY_PATH, 0));
    assert_null(gadpp_keyring_key(&node7, GADPP_KEY_NODE, 8));
    assert_null(gadpp_keyring_key(&node7, GADPP_KEY_CLUSTER, 4));
    assert_null(gadpp_keyring_key(&base, GADPP_KEY_MASTER, 0));

    /* node 7's alert: signed with its key, checked by the master's ring */
    n = enc_alert(b, sizeof b, 7, 3);
    assert_int_equal(gadpp_keyring_sign(&node7, GADPP_CHAN_ALERT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_ALERT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&other, GADPP_CHAN_ALERT, b, (size_t)n), GADPP_ERR_AUTH);
    /* node 7 cannot sign node 8's alert, nor a path */
    n = enc_alert(b, sizeof b, 8, 4);
    assert_int_equal(gadpp_keyring_sign(&node7, GADPP_CHAN_ALERT, b, (size_t)n), GADPP_ERR_AUTH);
    n = enc_path(b, sizeof b);
    assert_int_equal(gadpp_keyring_sign(&node7, GADPP_CHAN_PATH, b, (size_t)n), GADPP_ERR_AUTH);
    /* ... and signed with its own key anyway, neither passes */
    assert_int_equal(gadpp_auth_sign(&node7.node, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_PATH, b, (size_t)n), GADPP_ERR_AUTH);
    n = enc_alert(b, sizeof b, 8, 4);
    assert_int_equal(gadpp_auth_sign(&node7.node, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_ALERT, b, (size_t)n), GADPP_ERR_AUTH);
    /* the base station signs paths */
    n = enc_path(b, sizeof b);
    assert_int_equal(gadpp_keyring_sign(&base, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&node7, GADPP_CHAN_PATH, b, (size_t)n), GADPP_ERR_AUTH);
    /* reports: under the cluster key; node 8 (cluster 4) cannot check cluster 3's */
    n = enc_report(b, sizeof b, 7, 3);
    assert_int_equal(gadpp_keyring_sign(&node7, GADPP_CHAN_REPORT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_REPORT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&node8, GADPP_CHAN_REPORT, b, (size_t)n), GADPP_ERR_AUTH);
    /* a report claiming cluster 4, signed with node 7's cluster key: refused */
    n = enc_report(b, sizeof b, 8, 4);
    assert_int_equal(gadpp_auth_sign(&node7.cluster, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&node8, GADPP_CHAN_REPORT, b, (size_t)n), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_REPORT, b, (size_t)n), GADPP_ERR_AUTH);
    /* ground truth carries no MAC; a message too short for a header, no key */
    assert_int_equal(gadpp_keyring_verify(&node7, GADPP_CHAN_TRUTH, b, 3), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_ALERT, b, 10), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_keyring_sign(&base, GADPP_CHAN_ALERT, b, 10), GADPP_ERR_INVAL);
    /* many cluster ids (a flood of made-up ones) cycle the cache, stay right */
    for (int c = 0; c < 3 * GADPP_KEYRING_CLUSTER_CACHE; c++)
        assert_non_null(gadpp_keyring_key(&base, GADPP_KEY_CLUSTER, c));
    n = enc_report(b, sizeof b, 7, 3);
    assert_int_equal(gadpp_keyring_sign(&node7, GADPP_CHAN_REPORT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_REPORT, b, (size_t)n), 0);
    gadpp_keyring_free(&base);
    gadpp_keyring_free(&node7);
    gadpp_keyring_free(&node8);
    gadpp_keyring_free(&other);
}

static int setup_dir(void **state)
{
    (void)state;
    return tmpdir_make("test_keyring");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_role_file_round_trip_and_refusals),
        cmocka_unit_test(test_cluster_offset_matches_encoder),
        cmocka_unit_test(test_node_holds_only_its_own_keys),
    };
    return cmocka_run_group_tests(tests, setup_dir, tmpdir_remove);
}
