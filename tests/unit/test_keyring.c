/* test_keyring.c - the deployment's key files and keyrings
 * (gadpp_host/keyfile.h, keyring.h): role files round trip at mode 0600 and
 * are refused when damaged; a node's keyring holds only its own keys (it
 * cannot sign or check a path, nor another node's alert, nor another
 * cluster's report); the master's derives every key and checks every
 * message under its sender's key; the cluster id lies where keyring.h says
 * in the generated encoders. Key rotation: files of two epochs round trip
 * and are refused when inconsistent; a keyring accepts both epochs during
 * the overlap and only the new after it, signs with the new after the
 * switch, and a reload that cannot be used keeps the keys in use. */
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
    raw[8] = 3;                                     /* a version this build does not read */
    write_bytes(path, raw, n, 0600);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), -1);
    assert_non_null(strstr(err, "version 3"));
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
    assert_int_equal(gadpp_auth_sign(&node7.ep[0].node, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_PATH, b, (size_t)n), GADPP_ERR_AUTH);
    n = enc_alert(b, sizeof b, 8, 4);
    assert_int_equal(gadpp_auth_sign(&node7.ep[0].node, b, (size_t)n), 0);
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
    assert_int_equal(gadpp_auth_sign(&node7.ep[0].cluster, b, (size_t)n), 0);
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

#define SEC 1000000LL
static const gadpp_key_schedule ROT = {10 * SEC, 20 * SEC, 30 * SEC};

/* The masters of epochs 1 (seed 9) and 2 (seed 40), with ROT between. */
static void masters_12(gadpp_keyset *ks)
{
    gadpp_keyset m2;
    master_set(ks, 9);
    ks->rec[0].epoch = 1;
    master_set(&m2, 40);
    ks->rec[1] = m2.rec[0];
    ks->rec[1].epoch = 2;
    ks->n = 2;
    ks->has_schedule = 1;
    ks->schedule = ROT;
}

/* The robot's file of the epochs of *ms (as gadpp-keygen --robot). */
static void robot_set(gadpp_keyset *ks, const gadpp_keyset *ms)
{
    memset(ks, 0, sizeof *ks);
    for (int i = 0; i < ms->n; i++) {
        ks->rec[i].kind = GADPP_KEY_PATH;
        ks->rec[i].epoch = ms->rec[i].epoch ? ms->rec[i].epoch : 1;
        assert_int_equal(gadpp_kdf_derive(ms->rec[i].key, GADPP_KEY_PATH, 0, ks->rec[i].key), 0);
    }
    ks->n = ms->n;
    ks->has_schedule = ms->has_schedule;
    ks->schedule = ms->schedule;
}

static void test_rotation_files(void **state)
{
    char path[128], err[300];
    gadpp_keyset ms, back, bad;
    unsigned ep[2];
    (void)state;
    masters_12(&ms);
    tmp_path(path, sizeof path, "master-12.key");
    assert_int_equal(gadpp_keyset_write(path, &ms, err, sizeof err), 0);
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), 0);
    assert_int_equal(gadpp_keyset_epochs(&back, ep), 2);
    assert_int_equal(ep[0], 1);
    assert_int_equal(ep[1], 2);
    assert_true(back.has_schedule);
    assert_memory_equal(&back.schedule, &ROT, sizeof ROT);
    assert_memory_equal(gadpp_keyset_find_epoch(&back, GADPP_KEY_MASTER, 0, 1), ms.rec[0].key, 32);
    /* plain find: the newest epoch */
    assert_memory_equal(gadpp_keyset_find(&back, GADPP_KEY_MASTER, 0), ms.rec[1].key, 32);
    /* two epochs and no schedule; a schedule out of order; a third epoch;
     * epochs that do not hold the same keys: none is written */
    bad = ms;
    bad.has_schedule = 0;
    tmp_path(path, sizeof path, "rotation-bad.key");
    assert_int_equal(gadpp_keyset_write(path, &bad, err, sizeof err), -1);
    assert_non_null(strstr(err, "no schedule"));
    bad = ms;
    bad.schedule.sign_from_us = bad.schedule.old_until_us + 1;
    assert_int_equal(gadpp_keyset_write(path, &bad, err, sizeof err), -1);
    assert_non_null(strstr(err, "out of order"));
    bad = ms;
    bad.rec[2] = bad.rec[1];
    bad.rec[2].epoch = 3;
    bad.n = 3;
    assert_int_equal(gadpp_keyset_write(path, &bad, err, sizeof err), -1);
    assert_non_null(strstr(err, "more than two epochs"));
    bad = ms;
    bad.rec[2] = bad.rec[1];
    bad.rec[2].kind = GADPP_KEY_PATH;
    bad.n = 3;
    assert_int_equal(gadpp_keyset_write(path, &bad, err, sizeof err), -1);
    assert_non_null(strstr(err, "no counterpart"));
    /* and none was left behind */
    assert_int_equal(gadpp_keyset_load(path, &back, err, sizeof err), -1);
}

static void test_keyring_epochs_in_time(void **state)
{
    static gadpp_keyring base, e1, e2, robot, node;
    gadpp_keyset ms, m1, m2, ks;
    char err[200], what[160];
    uint8_t b[1024];
    int n;
    long macs;
    (void)state;
    masters_12(&ms);
    assert_int_equal(gadpp_keyring_init(&base, &ms, err, sizeof err), 0);
    assert_int_equal(base.n_epochs, 2);
    assert_true(base.has_master);
    m1 = ms;
    m1.n = 1;
    m1.has_schedule = 0;
    assert_int_equal(gadpp_keyring_init(&e1, &m1, err, sizeof err), 0);  /* epoch 1 alone */
    memset(&m2, 0, sizeof m2);
    m2.n = 1;
    m2.rec[0] = ms.rec[1];
    assert_int_equal(gadpp_keyring_init(&e2, &m2, err, sizeof err), 0);  /* epoch 2 alone */
    robot_set(&ks, &ms);
    assert_int_equal(gadpp_keyring_init(&robot, &ks, err, sizeof err), 0);
    assert_string_equal(gadpp_keyring_describe(&robot, what, sizeof what),
                        "epochs 1 -> 2 (accept from 10.0 s, sign from 20.0 s, old until 30.0 s)");

    /* before accept_from: epoch 1 signs, epoch 2 is refused */
    gadpp_keyring_set_time(&base, 5 * SEC);
    gadpp_keyring_set_time(&robot, 5 * SEC);
    assert_int_equal(gadpp_keyring_sign_epoch(&robot), 1);
    n = enc_path(b, sizeof b);
    assert_int_equal(gadpp_keyring_sign(&e2, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&robot, GADPP_CHAN_PATH, b, (size_t)n), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_keyring_sign(&e1, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&robot, GADPP_CHAN_PATH, b, (size_t)n), 0);

    /* overlap, old signing: both accepted; what the robot signs is epoch 1's */
    gadpp_keyring_set_time(&base, 15 * SEC);
    gadpp_keyring_set_time(&robot, 15 * SEC);
    assert_int_equal(gadpp_keyring_verify(&robot, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_sign(&e2, GADPP_CHAN_PATH, b, (size_t)n), 0);
    macs = robot.macs;
    assert_int_equal(gadpp_keyring_verify(&robot, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(robot.macs - macs, 2);         /* the other epoch's: the second try */
    assert_int_equal(gadpp_keyring_sign(&robot, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&e1, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&e2, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), GADPP_ERR_AUTH);

    /* after sign_from: the robot and the base station sign with epoch 2 */
    gadpp_keyring_set_time(&base, 25 * SEC);
    gadpp_keyring_set_time(&robot, 25 * SEC);
    assert_int_equal(gadpp_keyring_sign_epoch(&base), 2);
    assert_int_equal(gadpp_keyring_sign(&robot, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&e2, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&e1, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), GADPP_ERR_AUTH);
    macs = base.macs;
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), 0);
    assert_int_equal(base.macs - macs, 1);          /* the signing epoch's: the first try */
    /* a late epoch-1 message is still taken during the overlap */
    assert_int_equal(gadpp_keyring_sign(&e1, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_ROBOT_STATE, b, (size_t)n), 0);
    /* a node of epochs 1 and 2 signs its alert with epoch 2, the base checks it */
    node_set(&ks, &m1, 7, 3);
    {
        gadpp_keyset k2;
        node_set(&k2, &m2, 7, 3);
        ks.rec[2] = k2.rec[0];
        ks.rec[3] = k2.rec[1];
        ks.rec[0].epoch = ks.rec[1].epoch = 1;
        ks.rec[2].epoch = ks.rec[3].epoch = 2;
        ks.n = 4;
        ks.has_schedule = 1;
        ks.schedule = ROT;
    }
    assert_int_equal(gadpp_keyring_init(&node, &ks, err, sizeof err), 0);
    gadpp_keyring_set_time(&node, 25 * SEC);
    n = enc_alert(b, sizeof b, 7, 3);
    assert_int_equal(gadpp_keyring_sign(&node, GADPP_CHAN_ALERT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&e2, GADPP_CHAN_ALERT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_ALERT, b, (size_t)n), 0);

    /* old_until: epoch 1 is wiped and refused; epoch 2 goes on */
    assert_int_equal(gadpp_keyring_set_time(&base, 30 * SEC - 1), 0);
    assert_int_equal(gadpp_keyring_set_time(&base, 30 * SEC), 1);
    assert_int_equal(gadpp_keyring_set_time(&base, 31 * SEC), 0);
    assert_int_equal(base.n_epochs, 1);
    assert_int_equal(base.ep[0].epoch, 2);
    assert_int_equal(gadpp_keyring_sign(&e1, GADPP_CHAN_ALERT, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_ALERT, b, (size_t)n), GADPP_ERR_AUTH);
    n = enc_path(b, sizeof b);
    assert_int_equal(gadpp_keyring_sign(&e1, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_PATH, b, (size_t)n), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_keyring_sign(&e2, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&base, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_string_equal(gadpp_keyring_describe(&base, what, sizeof what), "epoch 2");
    gadpp_keyring_free(&base);
    gadpp_keyring_free(&e1);
    gadpp_keyring_free(&e2);
    gadpp_keyring_free(&robot);
    gadpp_keyring_free(&node);
}

static int robot_only(const gadpp_keyring *kr)
{
    return !kr->has_master && kr->ep[0].has_path;
}

static void test_reload(void **state)
{
    static gadpp_keyring kr, e2;
    gadpp_keyset ms, m1, ks, other;
    char p1[128], p12[128], pbad[128], pback[128], pforeign[128], pmaster[128], err[400];
    uint8_t b[1024], raw[300];
    int n;
    FILE *f;
    size_t len;
    (void)state;
    masters_12(&ms);
    m1 = ms;
    m1.n = 1;
    m1.has_schedule = 0;
    robot_set(&ks, &m1);
    tmp_path(p1, sizeof p1, "robot-1.key");
    assert_int_equal(gadpp_keyset_write(p1, &ks, err, sizeof err), 0);
    robot_set(&ks, &ms);
    tmp_path(p12, sizeof p12, "robot-12.key");
    assert_int_equal(gadpp_keyset_write(p12, &ks, err, sizeof err), 0);
    assert_int_equal(gadpp_keyring_load(&kr, p1, err, sizeof err), 0);
    gadpp_keyring_set_time(&kr, 25 * SEC);          /* mid-overlap when it reloads */
    assert_int_equal(gadpp_keyring_reload(&kr, p12, robot_only, err, sizeof err), 0);
    assert_int_equal(kr.n_epochs, 2);
    assert_int_equal(kr.now_us, 25 * SEC);          /* its time kept */
    assert_int_equal(gadpp_keyring_sign_epoch(&kr), 2);

    /* a damaged file (truncated): refused, naming it; the keys stay */
    f = fopen(p12, "rb");
    assert_non_null(f);
    len = fread(raw, 1, sizeof raw, f);
    fclose(f);
    tmp_path(pbad, sizeof pbad, "robot-bad.key");
    write_bytes(pbad, raw, len - 5, 0600);
    assert_int_equal(gadpp_keyring_reload(&kr, pbad, robot_only, err, sizeof err), -1);
    assert_non_null(strstr(err, pbad));
    assert_int_equal(kr.n_epochs, 2);
    /* readable by others; missing: refused the same way */
    chmod(pbad, 0644);
    assert_int_equal(gadpp_keyring_reload(&kr, pbad, robot_only, err, sizeof err), -1);
    assert_non_null(strstr(err, "chmod 600"));
    tmp_path(pback, sizeof pback, "missing.key");
    assert_int_equal(gadpp_keyring_reload(&kr, pback, robot_only, err, sizeof err), -1);
    /* back to epoch 1 alone: a reload never goes back */
    assert_int_equal(gadpp_keyring_reload(&kr, p1, robot_only, err, sizeof err), -1);
    assert_non_null(strstr(err, "older"));
    /* an epoch 1 with other keys than the one in use */
    master_set(&other, 77);
    other.rec[1] = ms.rec[1];
    other.rec[1].epoch = 2;
    other.rec[0].epoch = 1;
    other.n = 2;
    other.has_schedule = 1;
    other.schedule = ROT;
    robot_set(&ks, &other);
    tmp_path(pforeign, sizeof pforeign, "robot-foreign.key");
    assert_int_equal(gadpp_keyset_write(pforeign, &ks, err, sizeof err), 0);
    assert_int_equal(gadpp_keyring_reload(&kr, pforeign, robot_only, err, sizeof err), -1);
    assert_non_null(strstr(err, "other keys"));
    /* another role's file (the master) */
    tmp_path(pmaster, sizeof pmaster, "master-reload.key");
    assert_int_equal(gadpp_keyset_write(pmaster, &ms, err, sizeof err), 0);
    assert_int_equal(gadpp_keyring_reload(&kr, pmaster, robot_only, err, sizeof err), -1);
    assert_non_null(strstr(err, "another role"));

    /* after every refusal the keyring still works as before */
    assert_int_equal(kr.n_epochs, 2);
    memset(&m1, 0, sizeof m1);
    m1.n = 1;
    m1.rec[0] = ms.rec[1];
    assert_int_equal(gadpp_keyring_init(&e2, &m1, err, sizeof err), 0);
    n = enc_path(b, sizeof b);
    assert_int_equal(gadpp_keyring_sign(&kr, GADPP_CHAN_PATH, b, (size_t)n), 0);
    assert_int_equal(gadpp_keyring_verify(&e2, GADPP_CHAN_PATH, b, (size_t)n), 0);
    /* the same file again is fine */
    assert_int_equal(gadpp_keyring_reload(&kr, p12, robot_only, err, sizeof err), 0);
    gadpp_keyring_free(&kr);

    /* the base station's: a master of epoch 1 that has derived keys on use
     * (a path signed, an alert checked) takes the file of epochs 1 and 2 */
    m1 = ms;
    m1.n = 1;
    m1.has_schedule = 0;
    tmp_path(p1, sizeof p1, "master-1.key");
    assert_int_equal(gadpp_keyset_write(p1, &m1, err, sizeof err), 0);
    assert_int_equal(gadpp_keyring_load(&kr, p1, err, sizeof err), 0);
    n = enc_path(b, sizeof b);
    assert_int_equal(gadpp_keyring_sign(&kr, GADPP_CHAN_PATH, b, (size_t)n), 0);
    n = enc_alert(b, sizeof b, 7, 3);
    assert_int_equal(gadpp_keyring_verify(&kr, GADPP_CHAN_ALERT, b, (size_t)n), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_keyring_reload(&kr, pmaster, NULL, err, sizeof err), 0);
    assert_int_equal(kr.n_epochs, 2);
    /* but not another deployment's epoch 1 */
    gadpp_keyring_free(&kr);
    assert_int_equal(gadpp_keyring_load(&kr, p1, err, sizeof err), 0);
    tmp_path(pforeign, sizeof pforeign, "master-foreign.key");
    assert_int_equal(gadpp_keyset_write(pforeign, &other, err, sizeof err), 0);
    assert_int_equal(gadpp_keyring_reload(&kr, pforeign, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "other keys"));
    gadpp_keyring_free(&kr);
    gadpp_keyring_free(&e2);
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
        cmocka_unit_test(test_rotation_files),
        cmocka_unit_test(test_keyring_epochs_in_time),
        cmocka_unit_test(test_reload),
    };
    return cmocka_run_group_tests(tests, setup_dir, tmpdir_remove);
}
