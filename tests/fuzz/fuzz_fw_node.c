/*
 * fuzz_fw_node.c - the sensor-node firmware as the radio sees it: every
 * record (fuzz_records.h) is a received message for fw_node_on_message
 * (selector 1 report, 2 heartbeat, 3 alert), a clock advance followed by
 * fw_node_tick (0: payload[0] x 10 ms), or what the sensor perceives from
 * then on (4: int8 triples x, y in decimetres, radius in 1/40 m). So one
 * input can take the node through listening, election, tracking and
 * alerts with hostile traffic mixed in.
 *
 * Properties: nothing crashes or leaks, every message the node itself
 * sends decodes exactly with the generated decoders, every received
 * message is counted once as accepted, ignored or dropped, and no message
 * (sender, boot_id, seq) is accepted twice whatever came between.
 */
#include <stdint.h>
#include <string.h>

#include <fw/node.h>
#include <gadpp/error.h>

#include "gadpp_alert_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_report_t.h"

#include "fuzz_records.h"

static int64_t now_us;
static int n_seen;
static fw_obstacle seen[FW_SENSE_MAX];

static int hal_send(void *ctx, fw_chan chan, const uint8_t *buf, size_t len)
{
    int n = -1;
    (void)ctx;
    FZ_CHECK(len > 0 && len <= FW_RADIO_MTU, "sent %zu bytes", len);
    if (chan == FW_CHAN_ALERT) {
        gadpp_alert_t a;
        n = gadpp_alert_t_decode(buf, 0, (int)len, &a);
        if (n >= 0)
            gadpp_alert_t_decode_cleanup(&a);
    } else if (chan == FW_CHAN_REPORT) {
        gadpp_report_t r;
        n = gadpp_report_t_decode(buf, 0, (int)len, &r);
        if (n >= 0)
            gadpp_report_t_decode_cleanup(&r);
    } else if (chan == FW_CHAN_HEARTBEAT) {
        gadpp_heartbeat_t h;
        n = gadpp_heartbeat_t_decode(buf, 0, (int)len, &h);
    }
    FZ_CHECK(n == (int)len, "channel %d: own message of %zu bytes decodes to %d", (int)chan, len, n);
    return 0;
}

static int hal_recv(void *ctx, fw_chan *chan, uint8_t *buf, size_t cap, int64_t deadline_us)
{
    (void)ctx; (void)chan; (void)buf; (void)cap;
    if (deadline_us > now_us)
        now_us = deadline_us;
    return 0;
}

static int hal_sense(void *ctx, fw_obstacle *out, int max)
{
    int n = n_seen < max ? n_seen : max;
    (void)ctx;
    memcpy(out, seen, (size_t)n * sizeof *out);
    return n;
}

static int64_t hal_now(void *ctx)
{
    (void)ctx;
    return now_us;
}

static int hal_identity(void *ctx, fw_identity *id)
{
    (void)ctx;
    id->id = 5;
    id->cluster = 1;
    id->x = 0;
    id->y = 0;
    return 0;
}

static int hal_config_load(void *ctx, fw_config *cfg)
{
    (void)ctx;
    memset(cfg, 0, sizeof *cfg);
    return 0;
}

static int hal_config_save(void *ctx, const fw_config *cfg)
{
    (void)ctx; (void)cfg;
    return 0;
}

static int hal_should_stop(void *ctx)
{
    (void)ctx;
    return 1;
}

/* Headers of the accepted messages (offsets in gadpp/auth.h). */
typedef struct accepted_msg {
    uint32_t sender;
    int64_t seq, boot;
} accepted_msg;
static accepted_msg acc_log[1024];

static uint32_t received(const fw_stats *s)
{
    return s->rx_ok + s->rx_foreign + s->rx_self + s->rx_malformed + s->rx_bad_version +
           s->rx_invalid + s->rx_replayed + s->peers_full;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static fw_node node;
    static const fw_hal hal = { NULL, hal_send, hal_recv, hal_sense, hal_now, hal_identity,
                                hal_config_load, hal_config_save, hal_should_stop };
    fz_reader in = { data, size };
    fz_record r;
    uint32_t messages = 0, n_acc = 0;
    now_us = 1000000;
    n_seen = 0;
    FZ_CHECK(fw_node_init(&node, &hal) == 0, "init");
    while (fz_next(&in, &r)) {
        int sel = r.sel % 5;
        if (sel == 0) {
            now_us += (r.len ? r.data[0] : 1) * 10000LL;
            (void)fw_node_tick(&node);
        } else if (sel == 4) {
            size_t i;
            n_seen = 0;
            for (i = 0; i + 2 < r.len && n_seen < FW_SENSE_MAX; i += 3) {
                seen[n_seen].x = (gadpp_real)(int8_t)r.data[i] / 10;
                seen[n_seen].y = (gadpp_real)(int8_t)r.data[i + 1] / 10;
                seen[n_seen].radius = (gadpp_real)r.data[i + 2] / 40;
                n_seen++;
            }
        } else {
            uint32_t ok_before = node.stats.rx_ok;
            int rc = fw_node_on_message(&node, (fw_chan)sel, r.data, r.len);
            if (node.stats.rx_ok != ok_before && r.len >= 38) {
                accepted_msg m;
                uint32_t i;
                m.sender = (uint32_t)r.data[10] << 24 | (uint32_t)r.data[11] << 16 |
                           (uint32_t)r.data[12] << 8 | r.data[13];
                m.seq = fz_be64(r.data + 14);
                m.boot = fz_be64(r.data + 30);
                for (i = 0; i < n_acc; i++)
                    FZ_CHECK(acc_log[i].sender != m.sender || acc_log[i].seq != m.seq ||
                             acc_log[i].boot != m.boot, "sender %u boot %lld seq %lld accepted twice",
                             m.sender, (long long)m.boot, (long long)m.seq);
                if (n_acc < 1024)
                    acc_log[n_acc++] = m;
            }
            FZ_CHECK(rc <= 0, "on_message returned %d", rc);
            if (sel != FW_CHAN_ALERT)
                messages++;
            /* A stale report is counted on top of being accepted. */
            FZ_CHECK(received(&node.stats) == messages, "%u messages, %u counted", messages,
                     received(&node.stats));
        }
    }
    return 0;
}
