/*
 * bs_m4_main.c - the base station's planner on the Cortex-M4F (QEMU
 * mps2-an386): a loop that takes plan requests on UART0 (bs_link.h), runs
 * gadpp_plan or gadpp_replan on exactly the host's inputs, and answers with
 * the result, the instructions the call took (SysTick under -icount
 * shift=0, as tests/vectors/measure_m4.c counts them) and its stack.
 *
 * Bad input never stops it: a frame with a bad CRC is dropped by the
 * decoder (the host times out and says so), a request it cannot read or
 * hold gets an error frame naming the GADPP_ERR_* code. It runs until QEMU
 * is stopped. Memory is static and sized for the emulated board's 4 MiB,
 * not for a 64 KB part: the whole-system fields are 540 x 540 cells.
 */
#include <stdio.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp/planner.h>
#include <gadpp/version.h>

#include "port.h"
#include "../bs_link.h"

#define BS_M4_MAX_CELLS (600u * 600u)
#define BS_M4_WORKSPACE (2200u * 1024u)
/* A request's run-length cells: far below 3 bytes a cell on real maps. */
#define BS_M4_RX_MAX (640u * 1024u)

static union {
    unsigned char bytes[BS_M4_WORKSPACE];
    double align;
} ws;
static uint8_t cells[BS_M4_MAX_CELLS];
static uint8_t rx[BS_M4_RX_MAX];
static uint8_t tx[BS_LINK_OVERHEAD + 64u + 8u * GADPP_PLAN_MAX_CTRL];
static gadpp_plan_result prev, res;
static bs_link_decoder dec;

static void uart_put(uint8_t b)
{
    while (UART_STATE & UART_STATE_TXFULL)
        ;
    UART_DATA = b;
}

static void send(int n)
{
    int i;
    for (i = 0; i < n; i++)
        uart_put(tx[i]);
}

static void send_error(uint32_t seq, int code)
{
    int n = bs_link_encode_error(tx, sizeof tx, seq, code);
    if (n > 0)
        send(n);
}

static void serve(const uint8_t *p, size_t len)
{
    bs_link_request rq;
    size_t need;
    uint64_t t0, t1;
    int rc, n;
    rc = bs_link_decode_request(p, len, &rq, cells, sizeof cells, &prev);
    if (rc < 0) {
        /* The seq is the payload's second word when it got that far. */
        uint32_t seq = len >= 8 ? (uint32_t)p[4] | ((uint32_t)p[5] << 8) | ((uint32_t)p[6] << 16)
                                      | ((uint32_t)p[7] << 24) : 0u;
        printf("bs-m4: request %lu refused: %s\n", (unsigned long)seq, gadpp_strerror(rc));
        send_error(seq, rc);
        return;
    }
    need = gadpp_planner_workspace_size(&rq.cfg, rq.field.width, rq.field.height);
    if (need == 0 || need > sizeof ws.bytes) {
        printf("bs-m4: request %lu: workspace %lu B, the board has %lu\n", (unsigned long)rq.seq,
               (unsigned long)need, (unsigned long)sizeof ws.bytes);
        send_error(rq.seq, need == 0 ? GADPP_ERR_INVAL : GADPP_ERR_NOSPC);
        return;
    }
    memset(&res, 0, sizeof res);
    gadpp_port_ticks_start();
    gadpp_port_stack_paint();
    t0 = gadpp_port_ticks();
    if (rq.replan)
        rc = gadpp_replan(&rq.cfg, &rq.field, rq.pose, rq.goal, rq.has_prev ? &prev : NULL, ws.bytes,
                          need, &res);
    else
        rc = gadpp_plan(&rq.cfg, &rq.field, rq.pose.p, rq.goal, ws.bytes, need, &res);
    t1 = gadpp_port_ticks();
    n = bs_link_encode_reply(tx, sizeof tx, rq.seq, rc, &res, (t1 - t0) * GADPP_PORT_INSNS_PER_TICK,
                             gadpp_port_stack_depth());
    if (n < 0) {
        send_error(rq.seq, n);
        return;
    }
    send(n);
}

int main(void)
{
    int n;
    UART_BAUDDIV = 16; /* the smallest divider the CMSDK UART accepts */
    UART_CTRL = UART_CTRL_TXEN | UART_CTRL_RXEN;
    bs_link_decoder_init(&dec, rx, sizeof rx);
    printf("bs-m4: planner ready (%s, link v%u, %u cells, %u B workspace)\n", gadpp_version(),
           (unsigned)BS_LINK_VERSION, (unsigned)BS_M4_MAX_CELLS, (unsigned)BS_M4_WORKSPACE);
    n = bs_link_encode_ready(tx, sizeof tx, BS_M4_MAX_CELLS);
    if (n > 0)
        send(n);
    for (;;) {
        while (!(UART_STATE & UART_STATE_RXFULL))
            ;
        if (bs_link_feed(&dec, (uint8_t)UART_DATA)) {
            if (dec.tag == BS_LINK_TAG_REQUEST) {
                serve(dec.buf, dec.len);
            } else {
                printf("bs-m4: frame with tag 0x%02x refused\n", (unsigned)dec.tag);
                send_error(0, GADPP_ERR_INVAL);
            }
        }
    }
}
