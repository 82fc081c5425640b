/*
 * uartdump_main.c - gadpp-fw-uartdump: decodes a byte stream captured from
 * the Cortex-M4F firmware's UART0 (QEMU -serial file:...) with the host
 * build of the same frame decoder and wire codec, to show that the target's
 * frames and encoded messages are byte-compatible with the host's.
 *
 *   gadpp-fw-uartdump FILE [--expect-head] [--expect-appeared N]
 *                          [--key KEYFILE | --expect-unsigned]
 *   gadpp-fw-uartdump --feed FILE [--key KEYFILE --other-key KEYFILE2]
 *
 * Prints a count per kind of message. Exit 0 when every frame had a good
 * CRC, every payload decoded, and (--expect-head) heartbeats, reports and a
 * snapshot alert from a head were among them, and (--expect-appeared) at
 * least N APPEARED events were alerted, and (--key) every radio frame's MAC
 * verified under the key with gadpp_auth_verify, as a host receiver checks
 * it, or (--expect-unsigned) every radio frame's mac was all zero, as an
 * unkeyed node sends; 1 otherwise.
 *
 * --feed writes what the board's UART receives (tests/sim/firmware_qemu.sh
 * points it at QEMU's pipe): at once, a peer's heartbeat (seq 1), the same
 * bytes again (a replay), a frame with a broken CRC, 20 junk bytes, the
 * peer's heartbeat seq 2 with one bit of its x flipped after signing (the
 * frame's CRC is good), its heartbeat seq 3 signed under the other key and
 * a 10-byte heartbeat frame, too short to hold a header; 1 s later, a sensor frame with two obstacles in range of the node at
 * (2.5, 2.5). The heartbeats are signed under --key when given, else sent
 * with mac zero. A keyed node counts the flipped and the foreign heartbeat
 * as auth failures; an unkeyed one takes all three. Both count the short
 * frame as malformed (it is left to the decoder, as in hal_host.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <fw/frame.h>
#include <fw/wire.h>
#include <gadpp/auth.h>
#include <gadpp_host/cli.h>
#include <gadpp_host/keyfile.h>
#include <gadpp_host/keyring.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>
#include "gadpp_alert_t.h"

static fw_frame_decoder dec;
static gadpp_detection_t dets[FW_DET_MAX];

static void put_f32(uint8_t *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    p[0] = (uint8_t)u;
    p[1] = (uint8_t)(u >> 8);
    p[2] = (uint8_t)(u >> 16);
    p[3] = (uint8_t)(u >> 24);
}

/* The last byte of heartbeat_t.x (big-endian double): hash 8, header 46,
 * node_id 4, cluster_id 4, role 1, head_id 4, then x. Flipping its low bit
 * moves x by one ulp, so the message stays valid and only its MAC fails. */
#define HB_X_LAST_BYTE (8 + 46 + 4 + 4 + 1 + 4 + 7)

/* Encodes the peer's heartbeat number seq, signs it under k (mac zero when
 * k is NULL), flips one bit when asked, frames it into fr. */
static int peer_heartbeat(uint8_t *fr, size_t cap, int64_t seq, gadpp_keyring *k, int flip)
{
    static uint8_t msg[FW_RADIO_MTU];
    fw_wire_hdr h = {7, 0, 1000, 77};
    int n;
    h.seq = seq;
    h.utime = 1000 * seq;
    n = fw_wire_encode_heartbeat(msg, sizeof msg, &h, 0, GADPP_HEARTBEAT_T_ROLE_MEMBER, 0, 7.5f, 2.5f, 0);
    if (n <= HB_X_LAST_BYTE || (k && gadpp_keyring_sign(k, GADPP_CHAN_HEARTBEAT, msg, (size_t)n) != 0))
        return -1;
    if (flip)
        msg[HB_X_LAST_BYTE] ^= 0x01;
    return fw_frame_encode(fr, cap, FW_CHAN_HEARTBEAT, msg, (size_t)n);
}

static int feed(const char *path, gadpp_keyring *key, gadpp_keyring *other)
{
    static uint8_t msg[FW_RADIO_MTU], fr[FW_RADIO_MTU + FW_FRAME_OVERHEAD];
    static const float obs[2][3] = {{4.0f, 3.0f, 0.5f}, {1.0f, 5.0f, 0.3f}};
    struct timespec one = {1, 0};
    FILE *f = fopen(path, "wb");
    int k, i;
    if (!f) {
        fprintf(stderr, "gadpp-fw-uartdump: cannot open %s\n", path);
        return 2;
    }
    if ((k = peer_heartbeat(fr, sizeof fr, 1, key, 0)) < 0)
        goto fail;
    fwrite(fr, 1, (size_t)k, f);
    fwrite(fr, 1, (size_t)k, f);        /* replayed */
    fr[k - 1] ^= 0x5a;                  /* CRC broken */
    fwrite(fr, 1, (size_t)k, f);
    for (i = 0; i < 20; i++)
        fputc(i == 3 ? 0x7e : 0x33, f); /* junk, with a false start inside */
    if ((k = peer_heartbeat(fr, sizeof fr, 2, key, 1)) < 0)
        goto fail;
    fwrite(fr, 1, (size_t)k, f);        /* one bit flipped after signing */
    if ((k = peer_heartbeat(fr, sizeof fr, 3, other, 0)) < 0)
        goto fail;
    fwrite(fr, 1, (size_t)k, f);        /* signed under another key */
    memset(msg, 0x42, 10);
    k = fw_frame_encode(fr, sizeof fr, FW_CHAN_HEARTBEAT, msg, 10);
    fwrite(fr, 1, (size_t)k, f);        /* too short for a header */
    fflush(f);
    nanosleep(&one, NULL);
    msg[0] = 2;
    for (i = 0; i < 2; i++) {
        put_f32(msg + 1 + 12 * i, obs[i][0]);
        put_f32(msg + 5 + 12 * i, obs[i][1]);
        put_f32(msg + 9 + 12 * i, obs[i][2]);
    }
    k = fw_frame_encode(fr, sizeof fr, FW_FRAME_TAG_SENSE, msg, 25);
    fwrite(fr, 1, (size_t)k, f);
    fclose(f);
    return 0;
fail:
    fprintf(stderr, "gadpp-fw-uartdump: cannot build the peer's heartbeat\n");
    fclose(f);
    return 2;
}

static int load_key(const char *path, gadpp_keyring *k)
{
    char err[600];
    if (gadpp_keyring_load(k, path, err, sizeof err) != 0) {
        fprintf(stderr, "gadpp-fw-uartdump: %s\n", err);
        return -1;
    }
    return 0;
}

/* 1 when the message's mac[16] is all zero: what an unkeyed sender leaves. */
static int mac_is_zero(const uint8_t *msg, size_t len)
{
    size_t i;
    if (len < GADPP_AUTH_MIN_MSG)
        return 0;
    for (i = 0; i < GADPP_AUTH_MAC_LEN; i++)
        if (msg[GADPP_AUTH_MAC_OFFSET + i])
            return 0;
    return 1;
}

static gadpp_keyring key, other_key;

static const char *chan_name(int tag)
{
    return tag == FW_CHAN_REPORT ? GADPP_CHAN_REPORT
           : tag == FW_CHAN_HEARTBEAT ? GADPP_CHAN_HEARTBEAT : GADPP_CHAN_ALERT;
}

static const char help[] =
    "gadpp-fw-uartdump - decodes (or feeds) the Cortex-M4F node's UART frames\n"
    "usage: gadpp-fw-uartdump FILE [--expect-head] [--expect-appeared N] [--key KEYFILE | --expect-unsigned]\n"
    "       gadpp-fw-uartdump --feed FIFO [--key KEYFILE --other-key KEYFILE]\n"
    "  FILE                 the UART0 output of a QEMU run: counts frames by kind, checks\n"
    "                       the expectations below (exit 1 when one fails)\n"
    "  --expect-head        the node must have reported as a cluster head\n"
    "  --expect-appeared N  at least N obstacle-appeared alerts\n"
    "  --key KEYFILE        frames must carry a valid MAC under this node key file's keys\n"
    "                       (alerts: the node's key; reports, heartbeats: the cluster's)\n"
    "  --expect-unsigned    frames must carry no MAC\n"
    "  --feed FIFO          write the test's input frames to FIFO (a peer's heartbeat, a\n"
    "                       replay, a bad CRC, ...), signed when --key and --other-key are given\n"
    "  --help, --version\n";

static const gadpp_cli_opt opts[] = {{"--feed", 1}, {"--key", 1}, {"--other-key", 1}, {"--expect-head", 0}, {"--expect-appeared", 1}, {"--expect-unsigned", 0}, {NULL, 0}};

int main(int argc, char **argv)
{
    FILE *f;
    int c, i, r, expect_head = 0, expect_unsigned = 0;
    const char *key_path = NULL, *other_path = NULL, *feed_path = NULL, *a, *v;
    gadpp_cli cli;
    long expect_appeared = 0, appeared = 0;
    long reports = 0, heartbeats = 0, head_beats = 0, alerts = 0, snapshots = 0, bad = 0, other = 0;
    long mac_ok = 0, mac_bad = 0, unsigned_frames = 0;

    gadpp_cli_begin(&cli, "gadpp-fw-uartdump", help, opts, 1, argc, argv);
    while ((r = gadpp_cli_next(&cli, &a, &v)) > 0) {
        if (!strcmp(a, "--feed"))
            feed_path = v;
        else if (!strcmp(a, "--key"))
            key_path = v;
        else if (!strcmp(a, "--other-key"))
            other_path = v;
        else if (!strcmp(a, "--expect-head"))
            expect_head = 1;
        else if (!strcmp(a, "--expect-unsigned"))
            expect_unsigned = 1;
        else if (gadpp_cli_long("gadpp-fw-uartdump", a, v, 0, 1000000, &expect_appeared) < 0)
            return 2;
    }
    if (r < 0)
        return cli.status;
    if (feed_path) {
        if (argc > cli.operand || expect_head || expect_unsigned || expect_appeared)
            return gadpp_cli_usage(&cli, "--feed takes only --key and --other-key");
        if (!key_path != !other_path)
            return gadpp_cli_usage(&cli, "--feed takes both --key and --other-key, or neither");
        if (key_path && (load_key(key_path, &key) || load_key(other_path, &other_key)))
            return 2;
        return feed(feed_path, key_path ? &key : NULL, key_path ? &other_key : NULL);
    }
    if (other_path)
        return gadpp_cli_usage(&cli, "--other-key goes with --feed");
    if (argc == cli.operand)
        return gadpp_cli_usage(&cli, "FILE is required");
    if (!(f = fopen(argv[cli.operand], "rb"))) {
        fprintf(stderr, "gadpp-fw-uartdump: cannot open %s\n", argv[cli.operand]);
        return 2;
    }
    if (key_path && expect_unsigned) {
        fprintf(stderr, "gadpp-fw-uartdump: --key and --expect-unsigned exclude each other\n");
        fclose(f);
        return 2;
    }
    if (key_path && load_key(key_path, &key)) {
        fclose(f);
        return 2;
    }
    fw_frame_reset(&dec);
    while ((c = fgetc(f)) != EOF) {
        if (!fw_frame_feed(&dec, (uint8_t)c))
            continue;
        if (dec.tag == FW_CHAN_REPORT || dec.tag == FW_CHAN_HEARTBEAT || dec.tag == FW_CHAN_ALERT) {
            /* the bytes exactly as received, before decoding, as hal_host.c */
            if (key_path) {
                if (gadpp_keyring_verify(&key, chan_name(dec.tag), dec.buf, dec.len) == 0)
                    mac_ok++;
                else
                    mac_bad++;
            }
            unsigned_frames += mac_is_zero(dec.buf, dec.len);
        }
        if (dec.tag == FW_CHAN_REPORT) {
            gadpp_report_t r;
            if (fw_wire_decode_report(dec.buf, dec.len, &r, dets, FW_DET_MAX) == FW_WIRE_OK)
                reports++;
            else
                bad++;
        } else if (dec.tag == FW_CHAN_HEARTBEAT) {
            gadpp_heartbeat_t h;
            if (fw_wire_decode_heartbeat(dec.buf, dec.len, &h) == FW_WIRE_OK) {
                heartbeats++;
                head_beats += h.role == GADPP_HEARTBEAT_T_ROLE_HEAD;
            } else {
                bad++;
            }
        } else if (dec.tag == FW_CHAN_ALERT) {
            gadpp_alert_t a;
            gadpp_wire_why why;
            /* The host build has no fw_wire alert decoder; lcm-gen's is
             * handed only one complete alert_t (gadpp_msgs/msg_wire.h), so
             * a damaged frame is counted, never decoded. */
            if (!gadpp_msg_wire_check(GADPP_MSG_ALERT, dec.buf, (size_t)dec.len, &why)) {
                fprintf(stderr, "gadpp-fw-uartdump: frame %lu: alert_t undecodable: %s\n",
                        (unsigned long)dec.frames, why.text);
                bad++;
            } else if (gadpp_alert_t_decode(dec.buf, 0, dec.len, &a) == dec.len) {
                alerts++;
                snapshots += a.snapshot;
                for (i = 0; i < a.n_events; i++)
                    appeared += a.events[i].kind == GADPP_TRACK_EVENT_T_APPEARED;
                gadpp_alert_t_decode_cleanup(&a);
            } else {
                bad++;
            }
        } else {
            other++;
        }
    }
    fclose(f);
    printf("gadpp-fw-uartdump: %lu frames (%lu bad CRC, %lu junk bytes): %ld reports, %ld heartbeats "
           "(%ld as head), %ld alerts (%ld snapshots, %ld APPEARED events), %ld undecodable, %ld other\n",
           (unsigned long)dec.frames, (unsigned long)dec.crc_errors, (unsigned long)dec.junk_bytes,
           reports, heartbeats, head_beats, alerts, snapshots, appeared, bad, other);
    printf("gadpp-fw-uartdump: %ld radio frames with mac all zero (unsigned)", unsigned_frames);
    if (key_path)
        printf("; under %s: %ld MACs verify, %ld fail", key_path, mac_ok, mac_bad);
    printf("\n");
    if (dec.crc_errors || dec.junk_bytes || bad || other || !dec.frames)
        return 1;
    if (key_path && (mac_bad || !mac_ok))
        return 1;
    if (expect_unsigned && unsigned_frames != reports + heartbeats + alerts)
        return 1;
    if (expect_head && (!reports || !head_beats || !snapshots))
        return 1;
    if (appeared < expect_appeared)
        return 1;
    return 0;
}
