/* test_auth.c - SHA-256 and HMAC-SHA256 against published vectors (FIPS
 * 180-4 examples, RFC 4231 test cases 1-7), the message MAC against the
 * encoder lcm-gen generates from msgs/gadpp.lcm, key files, and the two
 * receivers that check MACs in-process: the robot's path rules and the
 * base station's message handling. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/auth.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/keyring.h>

#include <sys/stat.h>
#include <unistd.h>

#include "gadpp_alert_t.h"
#include "gadpp_path_t.h"

/* The receivers that use the MAC: the robot's path rules, the base station. */
#include "../../basestation/bs_node.h"
#include "../../robot/path_accept.h"

static void hex(const char *h, uint8_t *out, size_t n)
{
    size_t i;
    assert_int_equal(strlen(h), 2 * n);
    for (i = 0; i < n; i++) {
        unsigned v;
        assert_int_equal(sscanf(h + 2 * i, "%2x", &v), 1);
        out[i] = (uint8_t)v;
    }
}

static void sha(const void *data, size_t len, const char *want)
{
    gadpp_sha256 s;
    uint8_t d[32], w[32];
    hex(want, w, 32);
    gadpp_sha256_init(&s);
    gadpp_sha256_update(&s, data, len);
    gadpp_sha256_final(&s, d);
    assert_memory_equal(d, w, 32);
}

static void test_sha256_vectors(void **state)
{
    (void)state;
    sha("", 0, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    sha("abc", 3, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 56,
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

static void test_sha256_million_a(void **state)
{
    /* FIPS 180-2's long example, fed in uneven pieces to cross block edges. */
    gadpp_sha256 s;
    uint8_t chunk[997], d[32], w[32];
    size_t left = 1000000;
    (void)state;
    memset(chunk, 'a', sizeof chunk);
    gadpp_sha256_init(&s);
    while (left > 0) {
        size_t n = left < sizeof chunk ? left : sizeof chunk;
        gadpp_sha256_update(&s, chunk, n);
        left -= n;
    }
    gadpp_sha256_final(&s, d);
    hex("cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0", w, 32);
    assert_memory_equal(d, w, 32);
}

static void test_sha256_split_equals_oneshot(void **state)
{
    /* Every length around the padding edges (55, 56, 63, 64, 65, ...),
     * split at every point: streaming must not depend on the pieces. */
    uint8_t msg[130];
    size_t len, cut, i;
    (void)state;
    for (i = 0; i < sizeof msg; i++)
        msg[i] = (uint8_t)(i * 37 + 11);
    for (len = 0; len <= sizeof msg; len++) {
        gadpp_sha256 s;
        uint8_t one[32];
        gadpp_sha256_init(&s);
        gadpp_sha256_update(&s, msg, len);
        gadpp_sha256_final(&s, one);
        for (cut = 0; cut <= len; cut += (len < 70 ? 1 : 13)) {
            uint8_t two[32];
            gadpp_sha256_init(&s);
            gadpp_sha256_update(&s, msg, cut);
            gadpp_sha256_update(&s, NULL, 0);
            gadpp_sha256_update(&s, msg + cut, len - cut);
            gadpp_sha256_final(&s, two);
            assert_memory_equal(one, two, 32);
        }
    }
}

typedef struct rfc4231_case {
    int number;
    uint8_t key_byte;       /* 0: key given as text */
    size_t key_len;
    const char *key_text;
    uint8_t data_byte;      /* 0: data given as text */
    size_t data_len;
    const char *data_text;
    const char *mac;        /* hex; test case 5 gives 128 bits only */
} rfc4231_case;

static void test_hmac_rfc4231(void **state)
{
    static const rfc4231_case cases[] = {
        {1, 0x0b, 20, NULL, 0, 8, "Hi There",
         "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7"},
        {2, 0, 4, "Jefe", 0, 28, "what do ya want for nothing?",
         "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843"},
        {3, 0xaa, 20, NULL, 0xdd, 50, NULL,
         "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe"},
        {4, 1, 25, NULL, 0xcd, 50, NULL,   /* key 0x01..0x19 */
         "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b"},
        {5, 0x0c, 20, NULL, 0, 20, "Test With Truncation", "a3b6167473100ee06e0c796c2955552b"},
        {6, 0xaa, 131, NULL, 0, 54, "Test Using Larger Than Block-Size Key - Hash Key First",
         "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54"},
        {7, 0xaa, 131, NULL, 0, 152,
         "This is a test using a larger than block-size key and a larger than block-size data. "
         "The key needs to be hashed before being used by the HMAC algorithm.",
         "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2"},
    };
    size_t c;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const rfc4231_case *t = &cases[c];
        uint8_t key[131], data[152], out[32], want[32];
        size_t i, mac_len = strlen(t->mac) / 2;
        gadpp_auth_key k;
        for (i = 0; i < t->key_len; i++)
            key[i] = t->key_text ? (uint8_t)t->key_text[i]
                     : t->number == 4 ? (uint8_t)(i + 1) : t->key_byte;
        for (i = 0; i < t->data_len; i++)
            data[i] = t->data_text ? (uint8_t)t->data_text[i] : t->data_byte;
        if (t->data_text)
            assert_int_equal(strlen(t->data_text), t->data_len);
        hex(t->mac, want, mac_len);
        assert_int_equal(gadpp_auth_key_init(&k, key, t->key_len), 0);
        assert_int_equal(gadpp_hmac_sha256(&k, data, t->data_len, out), 0);
        if (memcmp(out, want, mac_len) != 0)
            fail_msg("RFC 4231 test case %d does not match", t->number);
        /* A key object is reusable: the same MAC twice. */
        assert_int_equal(gadpp_hmac_sha256(&k, data, t->data_len, want), 0);
        assert_memory_equal(out, want, 32);
    }
}

static void test_key_errors(void **state)
{
    gadpp_auth_key k;
    uint8_t key[32] = {1}, out[32], msg[64] = {0};
    (void)state;
    assert_int_equal(gadpp_auth_key_init(NULL, key, 32), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_key_init(&k, NULL, 32), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_key_init(&k, key, 0), GADPP_ERR_INVAL);
    assert_int_equal(k.ready, 0);
    /* A key that failed to initialise must not be usable. */
    assert_int_equal(gadpp_hmac_sha256(&k, msg, sizeof msg, out), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_sign(&k, msg, sizeof msg), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_verify(&k, msg, sizeof msg), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_key_init(&k, key, 1), 0);
    assert_int_equal(gadpp_hmac_sha256(&k, NULL, 0, out), 0);
    assert_int_equal(gadpp_hmac_sha256(&k, NULL, 5, out), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_hmac_sha256(NULL, msg, 5, out), GADPP_ERR_INVAL);
}

static void test_equal(void **state)
{
    uint8_t a[16], b[16];
    int i;
    (void)state;
    memset(a, 0x5a, sizeof a);
    memcpy(b, a, sizeof b);
    assert_int_equal(gadpp_auth_equal(a, b, 16), 1);
    assert_int_equal(gadpp_auth_equal(a, b, 0), 1);
    for (i = 0; i < 16; i++) {
        b[i] ^= 0x80;
        assert_int_equal(gadpp_auth_equal(a, b, 16), 0);
        b[i] ^= 0x80;
    }
}

/* An alert of two events, encoded by the generated code. */
static int encode_alert(uint8_t *buf, int cap, const uint8_t mac[16])
{
    gadpp_alert_t a;
    gadpp_track_event_t ev[2];
    double vx[3] = {1, -1, 0}, vy[3] = {0, 0, 1};
    memset(&a, 0, sizeof a);
    memset(ev, 0, sizeof ev);
    a.hdr.version = GADPP_HEADER_T_VERSION;
    a.hdr.sender = 17;
    a.hdr.seq = 42;
    a.hdr.utime = 123456789;
    a.hdr.boot_id = 0x1122334455667788LL;
    memcpy(a.hdr.mac, mac, 16);
    a.cluster_id = 3;
    a.head_id = 17;
    a.head_term = 2;
    a.n_events = 2;
    a.events = ev;
    ev[0].kind = GADPP_TRACK_EVENT_T_APPEARED;
    ev[0].track.x = 5;
    ev[0].track.radius = 0.5;
    ev[1].kind = GADPP_TRACK_EVENT_T_MOVED;
    ev[1].track.shape = GADPP_OBSTACLE_T_SHAPE_POLYGON;
    ev[1].track.n_vertices = 3;
    ev[1].track.vertex_x = vx;
    ev[1].track.vertex_y = vy;
    return gadpp_alert_t_encode(buf, 0, cap, &a);
}

static void test_mac_offset_matches_encoder(void **state)
{
    /* The offset in auth.h is derived from the layout of header_t; the
     * generated encoder is the authority, so look for the mac there. */
    uint8_t mac[16], buf[1024];
    int n, i;
    gadpp_path_t p;
    (void)state;
    for (i = 0; i < 16; i++)
        mac[i] = (uint8_t)(0xa0 + i);
    n = encode_alert(buf, sizeof buf, mac);
    assert_true(n > GADPP_AUTH_MIN_MSG);
    assert_memory_equal(buf + GADPP_AUTH_MAC_OFFSET, mac, 16);
    /* Another type, same place: header_t is first everywhere. */
    memset(&p, 0, sizeof p);
    memcpy(p.hdr.mac, mac, 16);
    p.hdr.sender = 1000;
    n = gadpp_path_t_encode(buf, 0, sizeof buf, &p);
    assert_true(n >= GADPP_AUTH_MIN_MSG);
    assert_memory_equal(buf + GADPP_AUTH_MAC_OFFSET, mac, 16);
    assert_int_equal(gadpp_header_t_encoded_size(&p.hdr), GADPP_AUTH_MIN_MSG);  /* hash + header */
}

static void test_sign_verify_message(void **state)
{
    static const uint8_t zero[16] = {0};
    uint8_t keybytes[GADPP_AUTH_KEY_LEN], buf[1024], copy[1024], mac1[16];
    gadpp_auth_key k, other;
    gadpp_alert_t a;
    int n, i;
    (void)state;
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++)
        keybytes[i] = (uint8_t)(i * 7 + 3);
    assert_int_equal(gadpp_auth_key_init(&k, keybytes, sizeof keybytes), 0);
    keybytes[0] ^= 1;
    assert_int_equal(gadpp_auth_key_init(&other, keybytes, sizeof keybytes), 0);

    n = encode_alert(buf, sizeof buf, zero);
    assert_true(n > 0);
    assert_int_equal(gadpp_auth_verify(&k, buf, (size_t)n), GADPP_ERR_AUTH);   /* unsigned */
    assert_int_equal(gadpp_auth_sign(&k, buf, (size_t)n), 0);
    assert_memory_not_equal(buf + GADPP_AUTH_MAC_OFFSET, zero, 16);
    assert_int_equal(gadpp_auth_verify(&k, buf, (size_t)n), 0);
    assert_int_equal(gadpp_auth_verify(&other, buf, (size_t)n), GADPP_ERR_AUTH);
    /* The MAC is the truncated HMAC of the message with mac zeroed. */
    {
        uint8_t z[1024], full[32];
        memcpy(z, buf, (size_t)n);
        memset(z + GADPP_AUTH_MAC_OFFSET, 0, 16);
        assert_int_equal(gadpp_hmac_sha256(&k, z, (size_t)n, full), 0);
        assert_memory_equal(full, buf + GADPP_AUTH_MAC_OFFSET, 16);
    }
    /* Signing a signed message gives the same MAC (the old one is ignored). */
    memcpy(mac1, buf + GADPP_AUTH_MAC_OFFSET, 16);
    assert_int_equal(gadpp_auth_sign(&k, buf, (size_t)n), 0);
    assert_memory_equal(mac1, buf + GADPP_AUTH_MAC_OFFSET, 16);
    /* Verification leaves the bytes alone, and they still decode. */
    memcpy(copy, buf, (size_t)n);
    assert_int_equal(gadpp_auth_verify(&k, buf, (size_t)n), 0);
    assert_memory_equal(copy, buf, (size_t)n);
    assert_int_equal(gadpp_alert_t_decode(buf, 0, n, &a), n);
    assert_memory_equal(a.hdr.mac, mac1, 16);
    assert_int_equal(a.hdr.seq, 42);
    gadpp_alert_t_decode_cleanup(&a);
    /* Any single flipped bit anywhere, header, mac or body, is caught. */
    for (i = 0; i < n; i++) {
        buf[i] ^= (uint8_t)(1u << (i % 8));
        if (gadpp_auth_verify(&k, buf, (size_t)n) != GADPP_ERR_AUTH)
            fail_msg("flipping byte %d went unnoticed", i);
        buf[i] = copy[i];
    }
    /* Truncated or extended messages fail too. */
    assert_int_equal(gadpp_auth_verify(&k, buf, (size_t)n - 1), GADPP_ERR_AUTH);
    buf[n] = 0;
    assert_int_equal(gadpp_auth_verify(&k, buf, (size_t)n + 1), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_auth_verify(&k, buf, GADPP_AUTH_MIN_MSG), GADPP_ERR_AUTH);
    assert_int_equal(gadpp_auth_verify(&k, buf, GADPP_AUTH_MIN_MSG - 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_sign(&k, buf, GADPP_AUTH_MIN_MSG - 1), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_verify(&k, NULL, (size_t)n), GADPP_ERR_INVAL);
    assert_int_equal(gadpp_auth_verify(&k, buf, 0), GADPP_ERR_INVAL);
    /* The shortest message that can hold a header signs and verifies. */
    assert_int_equal(gadpp_auth_sign(&k, buf, GADPP_AUTH_MIN_MSG), 0);
    assert_int_equal(gadpp_auth_verify(&k, buf, GADPP_AUTH_MIN_MSG), 0);
}

static void write_file(const char *path, const void *data, size_t n, mode_t mode)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(chmod(path, mode), 0);
}

static void test_keyfile(void **state)
{
    char dir[] = "/tmp/gadpp-test-auth-XXXXXX", path[128], bad[128], err[256];
    uint8_t bytes[40], msg[64];
    gadpp_auth_key k, k2;
    struct stat st;
    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/deploy.key", dir);
    assert_int_equal(gadpp_keyfile_create(path, err, sizeof err), 0);
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);
    assert_int_equal(st.st_size, GADPP_AUTH_KEY_LEN);
    /* Never overwritten. */
    assert_int_equal(gadpp_keyfile_create(path, err, sizeof err), -1);
    assert_non_null(strstr(err, "exists"));
    assert_int_equal(gadpp_keyfile_load(path, &k, err, sizeof err), 0);
    assert_int_equal(k.ready, 1);
    /* Two keys from urandom differ: a message signed under one fails the other. */
    snprintf(bad, sizeof bad, "%s/other.key", dir);
    assert_int_equal(gadpp_keyfile_create(bad, err, sizeof err), 0);
    assert_int_equal(gadpp_keyfile_load(bad, &k2, err, sizeof err), 0);
    memset(msg, 7, sizeof msg);
    assert_int_equal(gadpp_auth_sign(&k, msg, sizeof msg), 0);
    assert_int_equal(gadpp_auth_verify(&k, msg, sizeof msg), 0);
    assert_int_equal(gadpp_auth_verify(&k2, msg, sizeof msg), GADPP_ERR_AUTH);
    unlink(bad);

    /* Refusals, each naming the file and the problem. */
    memset(bytes, 1, sizeof bytes);
    write_file(bad, bytes, 32, 0644);
    assert_int_equal(gadpp_keyfile_load(bad, &k2, err, sizeof err), -1);
    assert_non_null(strstr(err, bad));
    assert_non_null(strstr(err, "644"));
    write_file(bad, bytes, 31, 0600);
    assert_int_equal(gadpp_keyfile_load(bad, &k2, err, sizeof err), -1);
    assert_non_null(strstr(err, "31 bytes"));
    write_file(bad, bytes, 33, 0600);
    assert_int_equal(gadpp_keyfile_load(bad, &k2, err, sizeof err), -1);
    assert_non_null(strstr(err, "more than"));
    write_file(bad, bytes, 0, 0600);
    assert_int_equal(gadpp_keyfile_load(bad, &k2, err, sizeof err), -1);
    assert_non_null(strstr(err, "0 bytes"));
    write_file(bad, bytes, 32, 0400);
    assert_int_equal(gadpp_keyfile_load(bad, &k2, err, sizeof err), 0);
    unlink(bad);
    assert_int_equal(gadpp_keyfile_load(bad, &k2, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
    assert_int_equal(chmod(dir, 0700), 0);
    assert_int_equal(gadpp_keyfile_load(dir, &k2, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a regular file"));
    assert_int_equal(gadpp_keyfile_load(NULL, &k2, err, sizeof err), -1);
    snprintf(bad, sizeof bad, "%s/no/such/dir.key", dir);
    assert_int_equal(gadpp_keyfile_create(bad, err, sizeof err), -1);
    assert_non_null(strstr(err, bad));

    /* --key wins over the key folder; an empty variable means none. */
    {
        char buf[256], want[300];
        assert_int_equal(setenv(GADPP_KEY_DIR_ENV, dir, 1), 0);
        snprintf(want, sizeof want, "%s/robot.key", dir);
        assert_string_equal(gadpp_keyfile_path(NULL, GADPP_KEY_NAME_ROBOT, buf, sizeof buf), want);
        assert_string_equal(gadpp_keyfile_path("x.key", GADPP_KEY_NAME_ROBOT, buf, sizeof buf), "x.key");
        /* too long for the buffer: none, not a truncated path */
        assert_null(gadpp_keyfile_path(NULL, GADPP_KEY_NAME_ROBOT, buf, 8));
        assert_int_equal(setenv(GADPP_KEY_DIR_ENV, "", 1), 0);
        assert_null(gadpp_keyfile_path(NULL, GADPP_KEY_NAME_ROBOT, buf, sizeof buf));
        assert_int_equal(unsetenv(GADPP_KEY_DIR_ENV), 0);
        assert_null(gadpp_keyfile_path(NULL, GADPP_KEY_NAME_ROBOT, buf, sizeof buf));
        /* no key and no --insecure: refused; --insecure: allowed */
        assert_int_equal(gadpp_keyfile_require("test", NULL, 0), -1);
        assert_int_equal(gadpp_keyfile_require("test", NULL, 1), 0);
        assert_int_equal(gadpp_keyfile_require("test", path, 0), 0);
    }

    unlink(path);
    assert_int_equal(rmdir(dir), 0);
}

/* ---- the receivers ------------------------------------------------------ */

static gadpp_auth_key deploy, stranger;
static gadpp_keyring deploy_ring;   /* the robot's: deploy as K_path */

static void keys(void)
{
    uint8_t kb[GADPP_AUTH_KEY_LEN];
    int i;
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++)
        kb[i] = (uint8_t)(200 - i);
    assert_int_equal(gadpp_auth_key_init(&deploy, kb, sizeof kb), 0);
    {
        gadpp_keyset ks;
        char err[200];
        memset(&ks, 0, sizeof ks);
        ks.n = 1;
        ks.rec[0].kind = GADPP_KEY_PATH;
        memcpy(ks.rec[0].key, kb, sizeof kb);
        assert_int_equal(gadpp_keyring_init(&deploy_ring, &ks, err, sizeof err), 0);
    }
    kb[5] ^= 0x10;
    assert_int_equal(gadpp_auth_key_init(&stranger, kb, sizeof kb), 0);
}

/* A straight path (1,1)-(9,1) from the base station, encoded, signed with k
 * (NULL: unsigned). Returns its length. */
static int path_bytes(uint8_t *buf, int cap, int64_t plan, int64_t seq, int64_t boot,
                      int64_t utime, const gadpp_auth_key *k)
{
    static double x[5] = { 1, 3, 5, 7, 9 }, y[5] = { 1, 1, 1, 1, 1 };
    gadpp_path_t m;
    int n;
    memset(&m, 0, sizeof m);
    m.hdr.version = GADPP_HEADER_T_VERSION;
    m.hdr.sender = 1000;
    m.hdr.seq = seq;
    m.hdr.utime = utime;
    m.hdr.boot_id = boot;
    m.plan_id = plan;
    m.degree = 1;
    m.n_points = 5;
    m.point_x = x;
    m.point_y = y;
    n = gadpp_path_t_encode(buf, 0, cap, &m);
    assert_true(n > 0);
    if (k)
        assert_int_equal(gadpp_auth_sign(k, buf, (size_t)n), 0);
    return n;
}

static void test_robot_refuses_forged_paths(void **state)
{
    robot_accept a;
    robot_accept_config c;
    char err[200];
    uint8_t b[2048], old[2048];
    int n, n_old;
    (void)state;
    keys();
    memset(&c, 0, sizeof c);
    c.field_x1 = c.field_y1 = 10;
    c.keys = &deploy_ring;
    assert_int_equal(robot_accept_init(&a, &c, err, sizeof err), 0);
    n = path_bytes(b, sizeof b, 1, 1, 7, 100, NULL);
    assert_int_equal(robot_accept_bytes(&a, b, (size_t)n, 1, 1), ROBOT_PATH_AUTH);
    n = path_bytes(b, sizeof b, 1, 1, 7, 100, &stranger);
    assert_int_equal(robot_accept_bytes(&a, b, (size_t)n, 1, 1), ROBOT_PATH_AUTH);
    assert_non_null(strstr(a.reason, "MAC"));
    /* A forged message did not move the window: the genuine seq 1 passes. */
    n_old = path_bytes(old, sizeof old, 1, 1, 7, 100, &deploy);
    assert_int_equal(robot_accept_bytes(&a, old, (size_t)n_old, 1, 1), ROBOT_PATH_OK);
    /* Altered after signing (a later plan id): refused. */
    n = path_bytes(b, sizeof b, 2, 2, 7, 200, &deploy);
    b[60] ^= 1;
    assert_int_equal(robot_accept_bytes(&a, b, (size_t)n, 1, 1), ROBOT_PATH_AUTH);
    b[60] ^= 1;
    assert_int_equal(robot_accept_bytes(&a, b, (size_t)n, 1, 1), ROBOT_PATH_OK);
    /* Garbage is still "decode", not "auth". */
    assert_int_equal(robot_accept_bytes(&a, b, 20, 1, 1), ROBOT_PATH_DECODE);
    /* Replays carry a valid MAC: the seq rules refuse them... */
    assert_int_equal(robot_accept_bytes(&a, old, (size_t)n_old, 1, 1), ROBOT_PATH_REPLAY);
    /* ...also after a genuine message of an earlier boot: an older boot
     * does not reopen this boot's window. */
    n = path_bytes(b, sizeof b, 9, 50, 6, 150, &deploy);
    assert_int_equal(robot_accept_bytes(&a, b, (size_t)n, 1, 1), ROBOT_PATH_REPLAY);
    assert_int_equal(robot_accept_bytes(&a, old, (size_t)n_old, 1, 1), ROBOT_PATH_REPLAY);
    /* A newer boot (restarted base station) starts over. */
    n = path_bytes(b, sizeof b, 1, 1, 8, 300, &deploy);
    assert_int_equal(robot_accept_bytes(&a, b, (size_t)n, 1, 1), ROBOT_PATH_OK);
    /* The superseded boot stays superseded, even with a later time. */
    n = path_bytes(b, sizeof b, 20, 90, 7, 400, &deploy);
    assert_int_equal(robot_accept_bytes(&a, b, (size_t)n, 1, 1), ROBOT_PATH_REPLAY);
    assert_non_null(strstr(a.reason, "superseded"));
    assert_int_equal(a.counts[ROBOT_PATH_AUTH], 3);
    assert_string_equal(robot_path_verdict_name(ROBOT_PATH_AUTH), "auth");
    robot_accept_free(&a);
}

static bs_node BS;
static gadpp_map BSMAP;

static int no_publish(void *ctx, const gadpp_path_t *p)
{
    (void)ctx; (void)p;
    return 0;
}

static int alert_from(uint8_t *buf, int cap, int64_t seq, int32_t sender, int32_t cluster,
                      const gadpp_auth_key *k)
{
    gadpp_alert_t a;
    gadpp_track_event_t ev;
    int n;
    memset(&a, 0, sizeof a);
    memset(&ev, 0, sizeof ev);
    a.hdr.version = GADPP_HEADER_T_VERSION;
    a.hdr.sender = sender;
    a.hdr.seq = seq;
    a.hdr.utime = seq * 1000;
    a.hdr.boot_id = 3;
    a.cluster_id = cluster;
    a.head_id = sender;
    a.head_term = 1;
    a.n_events = 1;
    a.events = &ev;
    ev.kind = GADPP_TRACK_EVENT_T_APPEARED;
    ev.track.id = 1;
    ev.track.x = 5;
    ev.track.y = 5;
    ev.track.radius = 0.5;
    n = gadpp_alert_t_encode(buf, 0, cap, &a);
    assert_true(n > 0);
    if (k)
        assert_int_equal(gadpp_auth_sign(k, buf, (size_t)n), 0);
    return n;
}

static int alert_bytes(uint8_t *buf, int cap, int64_t seq, const gadpp_auth_key *k)
{
    return alert_from(buf, cap, seq, 5, 1, k);
}

/* The base station's keyring: from a master, as gadpp-basestation loads it. */
static gadpp_keyring BSKEYS;

static void master_keyring(gadpp_keyring *kr)
{
    gadpp_keyset ks;
    char err[200];
    int i;
    memset(&ks, 0, sizeof ks);
    ks.n = 1;
    ks.rec[0].kind = GADPP_KEY_MASTER;
    for (i = 0; i < GADPP_AUTH_KEY_LEN; i++)
        ks.rec[0].key[i] = (uint8_t)(200 - i);
    assert_int_equal(gadpp_keyring_init(kr, &ks, err, sizeof err), 0);
}

static void test_basestation_refuses_forged_alerts(void **state)
{
    static const int ids[] = {5, 6}, clusters[] = {1, 2};
    bs_node_config c;
    char err[256];
    uint8_t b[2048];
    const gadpp_auth_key *k5, *k6, *kpath;
    int n;
    (void)state;
    keys();
    master_keyring(&BSKEYS);
    k5 = gadpp_keyring_key(&BSKEYS, GADPP_KEY_NODE, 5);
    k6 = gadpp_keyring_key(&BSKEYS, GADPP_KEY_NODE, 6);
    kpath = gadpp_keyring_key(&BSKEYS, GADPP_KEY_PATH, 0);
    assert_non_null(k5);
    assert_non_null(k6);
    assert_non_null(kpath);
    memset(&BSMAP, 0, sizeof BSMAP);
    snprintf(BSMAP.name, sizeof BSMAP.name, "auth-test");
    BSMAP.width = BSMAP.height = 20;
    BSMAP.resolution = 0.25;
    memset(&c, 0, sizeof c);
    c.map = &BSMAP;
    c.goal_x = c.goal_y = 18;
    c.robot_radius = 0.4;
    c.robot_speed = 1;
    c.max_evaluations = 100;
    c.node_ids = ids;
    c.node_clusters = clusters;
    c.n_nodes = 2;
    c.keys = &BSKEYS;
    assert_int_equal(bs_node_init(&BS, &c, no_publish, NULL, err, sizeof err), 0);
    n = alert_bytes(b, sizeof b, 1, NULL);
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 1);
    n = alert_bytes(b, sizeof b, 2, &stranger);
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 1);
    assert_int_equal(BS.msgs.dropped[BS_DROP_AUTH], 2);
    assert_string_equal(bs_drop_name(BS_DROP_AUTH), "auth");
    /* A captured node 6 signs an alert in node 5's name with its own key,
     * and one with the path key it does not hold: both fail as auth. */
    n = alert_bytes(b, sizeof b, 2, k6);
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 1);
    n = alert_bytes(b, sizeof b, 2, kpath);
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 1);
    assert_int_equal(BS.msgs.dropped[BS_DROP_AUTH], 4);
    /* Node 6, genuinely signed, alerting for cluster 1 (node 5's): dropped
     * as "cluster", though its MAC is good. */
    n = alert_from(b, sizeof b, 1, 6, 1, k6);
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 1);
    assert_int_equal(BS.msgs.dropped[BS_DROP_CLUSTER], 1);
    assert_string_equal(bs_drop_name(BS_DROP_CLUSTER), "cluster");
    /* ... and for its own cluster 2: taken. */
    n = alert_from(b, sizeof b, 2, 6, 2, k6);
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 0);
    assert_int_equal(BS.stats.alerts_applied, 1);
    n = alert_bytes(b, sizeof b, 3, k5);
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 0);
    assert_int_equal(BS.stats.alerts_applied, 2);
    /* The same genuine alert again: stale, not auth. */
    assert_int_equal(bs_node_on_alert(&BS, b, n, 1000, 1000), 1);
    assert_int_equal(BS.msgs.dropped[BS_DROP_STALE], 1);
    /* Cut short: malformed, before any MAC is computed. */
    assert_int_equal(bs_node_on_alert(&BS, b, n - 3, 1000, 1000), 1);
    assert_int_equal(BS.msgs.dropped[BS_DROP_MALFORMED], 1);
    assert_int_equal(BS.msgs.dropped[BS_DROP_AUTH], 4);
    bs_node_free(&BS);
    gadpp_keyring_free(&BSKEYS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sha256_vectors),
        cmocka_unit_test(test_sha256_million_a),
        cmocka_unit_test(test_sha256_split_equals_oneshot),
        cmocka_unit_test(test_hmac_rfc4231),
        cmocka_unit_test(test_key_errors),
        cmocka_unit_test(test_equal),
        cmocka_unit_test(test_mac_offset_matches_encoder),
        cmocka_unit_test(test_sign_verify_message),
        cmocka_unit_test(test_keyfile),
        cmocka_unit_test(test_robot_refuses_forged_paths),
        cmocka_unit_test(test_basestation_refuses_forged_alerts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
