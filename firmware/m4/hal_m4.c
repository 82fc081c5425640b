/*
 * hal_m4.c - the Cortex-M4F HAL: CMSDK UART radio, SysTick clock, flash-page
 * config, the key page's keys handed to the node logic (see hal_m4.h).
 */
#include "hal_m4.h"

#include <string.h>
#include <fw/frame.h>
#include <gadpp/error.h>
#include "keypage.h"
#include "port.h"

#ifndef FW_M4_ID
#define FW_M4_ID 1
#endif
#ifndef FW_M4_CLUSTER
#define FW_M4_CLUSTER 0
#endif
#ifndef FW_M4_X
#define FW_M4_X 2.5f
#endif
#ifndef FW_M4_Y
#define FW_M4_Y 2.5f
#endif

#define FW_M4_SENSE_MAX 16 /* obstacles per sensor frame */
#define TICKS_PER_US 25u /* SysTick from the 25 MHz core clock */
#define CONFIG_MAGIC2 0x46574346u /* "FCWF": a page this firmware wrote */

typedef struct config_page {
    uint32_t magic, length;
    fw_config cfg;
    uint32_t crc;
} config_page;

static struct {
    fw_frame_decoder rx;
    uint8_t tx[FW_RADIO_MTU + FW_FRAME_OVERHEAD];
    int n_seen;
    fw_obstacle seen[FW_M4_SENSE_MAX];
    int64_t run_us;
    int key_status;         /* fw_m4_keypage_status, or FW_M4_KEYS_FOREIGN */
    fw_m4_keys keys;        /* raw, until fw_m4_take_keys hands them over */
} M;

static void uart_put(uint8_t b)
{
    while (UART_STATE & UART_STATE_TXFULL)
        ;
    UART_DATA = b;
}

static int64_t m4_now(void *ctx)
{
    (void)ctx;
    return (int64_t)(gadpp_port_ticks() / TICKS_PER_US);
}

static int m4_send(void *ctx, fw_chan chan, const uint8_t *buf, size_t len)
{
    int n = fw_frame_encode(M.tx, sizeof M.tx, (uint8_t)chan, buf, len), i;
    (void)ctx;
    if (n < 0)
        return n;
    for (i = 0; i < n; i++)
        uart_put(M.tx[i]);
    return 0;
}

static float le_f32(const uint8_t *p)
{
    uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* A sensor frame replaces what the sensor perceives; a short or overlong
 * one is ignored (the firmware's sensor model checks the values). */
static void take_sense_frame(const fw_frame_decoder *d)
{
    int n, i;
    if (d->len < 1)
        return;
    n = d->buf[0];
    if (n > FW_M4_SENSE_MAX || d->len != 1 + 12 * n)
        return;
    for (i = 0; i < n; i++) {
        const uint8_t *p = d->buf + 1 + 12 * i;
        M.seen[i].x = (gadpp_real)le_f32(p);
        M.seen[i].y = (gadpp_real)le_f32(p + 4);
        M.seen[i].radius = (gadpp_real)le_f32(p + 8);
    }
    M.n_seen = n;
}

static int m4_recv(void *ctx, fw_chan *chan, uint8_t *buf, size_t cap, int64_t deadline_us)
{
    (void)ctx;
    do {
        while (UART_STATE & UART_STATE_RXFULL) {
            if (!fw_frame_feed(&M.rx, (uint8_t)UART_DATA))
                continue;
            if (M.rx.tag == FW_FRAME_TAG_SENSE) {
                take_sense_frame(&M.rx);
                continue;
            }
            if (M.rx.len > cap)
                return GADPP_ERR_NOSPC;
            *chan = (fw_chan)M.rx.tag;
            memcpy(buf, M.rx.buf, M.rx.len);
            return M.rx.len ? (int)M.rx.len : GADPP_ERR_INVAL;
        }
    } while (m4_now(NULL) < deadline_us);
    return 0;
}

static int m4_sense(void *ctx, fw_obstacle *out, int max)
{
    int i;
    (void)ctx;
    for (i = 0; i < M.n_seen && i < max; i++)
        out[i] = M.seen[i];
    return i;
}

static int m4_identity(void *ctx, fw_identity *id)
{
    (void)ctx;
    id->id = FW_M4_ID;
    id->cluster = FW_M4_CLUSTER;
    id->x = (gadpp_real)FW_M4_X;
    id->y = (gadpp_real)FW_M4_Y;
    return 0;
}

static uint32_t page_crc(const config_page *p)
{
    return fw_crc16(0xFFFF, (const uint8_t *)&p->cfg, sizeof p->cfg) |
           (uint32_t)fw_crc16(0x1D0F, (const uint8_t *)&p->length, sizeof p->length) << 16;
}

static int m4_config_load(void *ctx, fw_config *cfg)
{
    const volatile config_page *v = (const volatile config_page *)FW_M4_CONFIG_ADDR;
    config_page p;
    (void)ctx;
    memcpy(&p, (const void *)v, sizeof p);
    if (p.magic == CONFIG_MAGIC2 && p.length == sizeof p.cfg && p.crc == page_crc(&p))
        *cfg = p.cfg;
    else
        memset(cfg, 0, sizeof *cfg); /* erased (0xFF) or torn: defaults */
    return 0;
}

static int m4_config_save(void *ctx, const fw_config *cfg)
{
    volatile uint32_t *w = (volatile uint32_t *)FW_M4_CONFIG_ADDR;
    config_page p;
    const uint32_t *src = (const uint32_t *)&p;
    unsigned i;
    (void)ctx;
    memset(&p, 0, sizeof p);
    p.length = sizeof p.cfg;
    p.cfg = *cfg;
    p.crc = page_crc(&p);
    p.magic = CONFIG_MAGIC2;
    /* erase, then program with the magic last: a power cut in between
     * leaves a page that reads as blank, never half a config */
    for (i = 0; i < FW_M4_CONFIG_PAGE / 4; i++)
        w[i] = 0xFFFFFFFFu;
    for (i = 1; i < sizeof p / 4; i++)
        w[i] = src[i];
    w[0] = src[0];
    return 0;
}

static int m4_should_stop(void *ctx)
{
    (void)ctx;
    return M.run_us > 0 && m4_now(NULL) >= M.run_us;
}

static void wipe(void *p, size_t n)
{
    volatile uint8_t *b = p; /* a plain memset of a dying buffer may be optimised away */
    while (n--)
        *b++ = 0;
}

/* The key page's keys, kept raw in M.keys until the node takes them. A
 * page for another node (or cluster) counts as no key: signing under
 * another identity would only get this node's messages refused. */
static void load_keys(void)
{
    const volatile uint8_t *page = (const volatile uint8_t *)FW_M4_KEY_ADDR;
    uint8_t rec[FW_M4_KEY_RECORD];
    unsigned i;
    for (i = 0; i < sizeof rec; i++)
        rec[i] = page[i];
    M.key_status = fw_m4_keypage_decode(rec, &M.keys);
    wipe(rec, sizeof rec);
    if (M.key_status == FW_M4_KEYPAGE_KEY &&
        (M.keys.node_id != (uint32_t)FW_M4_ID || M.keys.cluster != (uint32_t)FW_M4_CLUSTER))
        M.key_status = FW_M4_KEYS_FOREIGN;
    if (M.key_status != FW_M4_KEYPAGE_KEY)
        wipe(&M.keys, sizeof M.keys);
}

int fw_m4_hal_init(fw_hal *hal, int64_t run_us)
{
    fw_frame_reset(&M.rx);
    M.n_seen = 0;
    M.run_us = run_us;
    wipe(&M.keys, sizeof M.keys);
    load_keys();
    if (M.key_status != FW_M4_KEYPAGE_KEY && M.key_status != FW_M4_KEYPAGE_INSECURE)
        return GADPP_ERR_INVAL;
    UART_BAUDDIV = 16; /* the smallest divider the CMSDK UART accepts */
    UART_CTRL = UART_CTRL_TXEN | UART_CTRL_RXEN;
    gadpp_port_ticks_start();
    hal->ctx = &M;
    hal->radio_send = m4_send;
    hal->radio_recv = m4_recv;
    hal->sense = m4_sense;
    hal->now_us = m4_now;
    hal->identity = m4_identity;
    hal->config_load = m4_config_load;
    hal->config_save = m4_config_save;
    hal->should_stop = m4_should_stop;
    return 0;
}

void fw_m4_frame_stats(uint32_t *crc_errors, uint32_t *oversize, uint32_t *junk)
{
    *crc_errors = M.rx.crc_errors;
    *oversize = M.rx.oversize;
    *junk = M.rx.junk_bytes;
}

int fw_m4_key_status(void)
{
    return M.key_status;
}

int fw_m4_take_keys(fw_node *n)
{
    int rc;
    if (M.key_status != FW_M4_KEYPAGE_KEY)
        return fw_node_set_keys(n, NULL, NULL);
    rc = fw_node_set_keys(n, M.keys.node, M.keys.cluster_key);
    wipe(&M.keys, sizeof M.keys);
    return rc;
}
