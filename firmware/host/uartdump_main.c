/*
 * uartdump_main.c - gadpp-fw-uartdump: decodes a byte stream captured from
 * the Cortex-M4F firmware's UART0 (QEMU -serial file:...) with the host
 * build of the same frame decoder and wire codec, to show that the target's
 * frames and encoded messages are byte-compatible with the host's.
 *
 *   gadpp-fw-uartdump FILE [--expect-head] [--expect-appeared N]
 *   gadpp-fw-uartdump --feed FILE
 *
 * Prints a count per kind of message. Exit 0 when every frame had a good
 * CRC, every payload decoded, and (--expect-head) heartbeats, reports and a
 * snapshot alert from a head were among them, and (--expect-appeared) at
 * least N APPEARED events were alerted; 1 otherwise.
 *
 * --feed writes what the board's UART receives (tests/sim/firmware_qemu.sh
 * points it at QEMU's pipe): at once, a peer's heartbeat, the same bytes
 * again (a replay), a frame with a broken CRC and 20 junk bytes; 1 s later,
 * a sensor frame with two obstacles in range of the node at (2.5, 2.5).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <fw/frame.h>
#include <fw/wire.h>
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

static int feed(const char *path)
{
    static uint8_t msg[FW_RADIO_MTU], fr[FW_RADIO_MTU + FW_FRAME_OVERHEAD];
    static const float obs[2][3] = {{4.0f, 3.0f, 0.5f}, {1.0f, 5.0f, 0.3f}};
    fw_wire_hdr h = {7, 1, 1000, 77};
    struct timespec one = {1, 0};
    FILE *f = fopen(path, "wb");
    int n, k, i;
    if (!f) {
        fprintf(stderr, "gadpp-fw-uartdump: cannot open %s\n", path);
        return 2;
    }
    n = fw_wire_encode_heartbeat(msg, sizeof msg, &h, 0, GADPP_HEARTBEAT_T_ROLE_MEMBER, 0, 7.5f, 2.5f, 0);
    k = fw_frame_encode(fr, sizeof fr, FW_CHAN_HEARTBEAT, msg, (size_t)n);
    fwrite(fr, 1, (size_t)k, f);
    fwrite(fr, 1, (size_t)k, f);        /* replayed */
    fr[k - 1] ^= 0x5a;                  /* CRC broken */
    fwrite(fr, 1, (size_t)k, f);
    for (i = 0; i < 20; i++)
        fputc(i == 3 ? 0x7e : 0x33, f); /* junk, with a false start inside */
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
}

int main(int argc, char **argv)
{
    FILE *f;
    int c, i, expect_head = 0;
    long expect_appeared = 0, appeared = 0;
    long reports = 0, heartbeats = 0, head_beats = 0, alerts = 0, snapshots = 0, bad = 0, other = 0;

    if (argc == 3 && !strcmp(argv[1], "--feed"))
        return feed(argv[2]);
    for (i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--expect-head"))
            expect_head = 1;
        else if (!strcmp(argv[i], "--expect-appeared") && i + 1 < argc)
            expect_appeared = strtol(argv[++i], NULL, 10);
        else {
            fprintf(stderr, "gadpp-fw-uartdump: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    if (argc < 2 || !(f = fopen(argv[1], "rb"))) {
        fprintf(stderr, "usage: gadpp-fw-uartdump FILE [--expect-head] (cannot open %s)\n",
                argc > 1 ? argv[1] : "(none)");
        return 2;
    }
    fw_frame_reset(&dec);
    while ((c = fgetc(f)) != EOF) {
        if (!fw_frame_feed(&dec, (uint8_t)c))
            continue;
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
            if (gadpp_alert_t_decode(dec.buf, 0, dec.len, &a) == dec.len) {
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
    if (dec.crc_errors || dec.junk_bytes || bad || other || !dec.frames)
        return 1;
    if (expect_head && (!reports || !head_beats || !snapshots))
        return 1;
    if (appeared < expect_appeared)
        return 1;
    return 0;
}
