/*
 * bs_link.c - the base station's serial link to its M4 planner (see
 * bs_link.h). Builds for the host and for the Cortex-M4F.
 */
#include "bs_link.h"

#include <string.h>

#include <gadpp/error.h>

enum { ST_HUNT, ST_HDR, ST_PAYLOAD, ST_CRC };

uint32_t bs_link_crc32(uint32_t crc, const uint8_t *buf, size_t len)
{
    size_t i;
    int b;
    crc = ~crc;
    for (i = 0; i < len; i++) {
        crc ^= buf[i];
        for (b = 0; b < 8; b++)
            crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
    return ~crc;
}

/* ---- writer: a cursor that stops at the end of its buffer ---- */

typedef struct wr {
    uint8_t *p;
    size_t n, cap;
    int over;
} wr;

static void put8(wr *w, uint32_t v)
{
    if (w->n < w->cap)
        w->p[w->n] = (uint8_t)v;
    else
        w->over = 1;
    w->n++;
}
static void put16(wr *w, uint32_t v) { put8(w, v & 0xffu); put8(w, (v >> 8) & 0xffu); }
static void put32(wr *w, uint32_t v) { put16(w, v & 0xffffu); put16(w, v >> 16); }
static void puti(wr *w, long v) { put32(w, (uint32_t)(int32_t)v); }
static void putr(wr *w, gadpp_real r)
{
    float f = (float)r;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    put32(w, u);
}

/* Starts a frame: SOF, tag, a length patched by end_frame. */
static void begin_frame(wr *w, uint8_t *out, size_t cap, uint8_t tag)
{
    w->p = out;
    w->n = 0;
    w->cap = cap;
    w->over = 0;
    put8(w, BS_LINK_SOF);
    put8(w, tag);
    put32(w, 0);
}

static int end_frame(wr *w)
{
    uint32_t len = (uint32_t)(w->n - 6u), crc;
    if (w->over || w->n + 4u > w->cap)
        return GADPP_ERR_NOSPC;
    w->p[2] = (uint8_t)len;
    w->p[3] = (uint8_t)(len >> 8);
    w->p[4] = (uint8_t)(len >> 16);
    w->p[5] = (uint8_t)(len >> 24);
    crc = bs_link_crc32(0, w->p + 1, w->n - 1u);
    put32(w, crc);
    return w->over ? GADPP_ERR_NOSPC : (int)w->n;
}

/* ---- reader: bounds-checked; a short read sets bad ---- */

typedef struct rd {
    const uint8_t *p;
    size_t n, len;
    int bad;
} rd;

static uint32_t get8(rd *r)
{
    if (r->n >= r->len) {
        r->bad = 1;
        return 0;
    }
    return r->p[r->n++];
}
static uint32_t get16(rd *r) { uint32_t lo = get8(r); return lo | (get8(r) << 8); }
static uint32_t get32(rd *r) { uint32_t lo = get16(r); return lo | (get16(r) << 16); }
static int32_t geti(rd *r) { return (int32_t)get32(r); }
static gadpp_real getr(rd *r)
{
    uint32_t u = get32(r);
    float f;
    memcpy(&f, &u, sizeof f);
    return (gadpp_real)f;
}

static void put_result(wr *w, const gadpp_plan_result *res)
{
    int i;
    puti(w, res->n_ctrl);
    puti(w, res->degree);
    putr(w, res->length);
    putr(w, res->fitness);
    puti(w, res->generations);
    puti(w, res->evaluations);
    puti(w, res->valid);
    for (i = 0; i < res->n_ctrl; i++) {
        putr(w, res->ctrl[i].x);
        putr(w, res->ctrl[i].y);
    }
}

static int get_result(rd *r, gadpp_plan_result *res)
{
    int i;
    int32_t n = geti(r);
    if (r->bad || n < 0)
        return GADPP_ERR_INVAL;
    if (n > GADPP_PLAN_MAX_CTRL)
        return GADPP_ERR_NOSPC;
    res->n_ctrl = (int)n;
    res->degree = (int)geti(r);
    res->length = getr(r);
    res->fitness = getr(r);
    res->generations = (int)geti(r);
    res->evaluations = (long)geti(r);
    res->valid = (int)geti(r);
    for (i = 0; i < res->n_ctrl; i++) {
        res->ctrl[i].x = getr(r);
        res->ctrl[i].y = getr(r);
    }
    return r->bad ? GADPP_ERR_INVAL : 0;
}

/* 4 x 15 config words, the field header, pose, goal, prev header. */
#define REQUEST_FIXED 256u
#define RESULT_FIXED 28u

size_t bs_link_request_bound(const gadpp_field *f, const gadpp_plan_result *prev)
{
    size_t cells = f ? (size_t)f->width * (size_t)f->height : 0;
    /* A run of one cell costs 3 bytes: the worst case. */
    return BS_LINK_OVERHEAD + REQUEST_FIXED + 3u * cells + RESULT_FIXED
           + (prev ? 8u * (size_t)prev->n_ctrl : 0);
}

size_t bs_link_reply_bound(void)
{
    return BS_LINK_OVERHEAD + 32u + RESULT_FIXED + 8u * GADPP_PLAN_MAX_CTRL;
}

int bs_link_encode_request(uint8_t *out, size_t cap, uint32_t seq, int replan,
                           const gadpp_planner_config *cfg, const gadpp_field *f, gadpp_pose pose,
                           gadpp_vec2 goal, const gadpp_plan_result *prev)
{
    wr w;
    size_t n, i, runs_at, runs = 0;
    if (!out || !cfg || !f || !f->cells || f->width <= 0 || f->height <= 0
        || (prev && (prev->n_ctrl < 0 || prev->n_ctrl > GADPP_PLAN_MAX_CTRL)))
        return GADPP_ERR_INVAL;
    begin_frame(&w, out, cap, BS_LINK_TAG_REQUEST);
    put32(&w, BS_LINK_VERSION);
    put32(&w, seq);
    put8(&w, replan ? 1u : 0u);
    puti(&w, cfg->mode);
    puti(&w, cfg->population);
    puti(&w, cfg->generations);
    putr(&w, cfg->crossover);
    putr(&w, cfg->mutation);
    putr(&w, cfg->min_spacing);
    put32(&w, cfg->seed);
    putr(&w, cfg->robot_radius);
    putr(&w, cfg->max_curvature);
    puti(&w, cfg->max_control_points);
    puti(&w, cfg->max_evaluations);
    puti(&w, cfg->stall_generations);
    put8(&w, cfg->obstacle_mask);
    puti(&w, cfg->open_list_max);
    puti(&w, cfg->piece_cache);
    puti(&w, f->width);
    puti(&w, f->height);
    putr(&w, f->resolution);
    putr(&w, f->origin.x);
    putr(&w, f->origin.y);
    putr(&w, pose.p.x);
    putr(&w, pose.p.y);
    putr(&w, pose.heading);
    putr(&w, goal.x);
    putr(&w, goal.y);
    /* Run-length cells: a count, then (value, run) pairs. */
    runs_at = w.n;
    put32(&w, 0);
    n = (size_t)f->width * (size_t)f->height;
    for (i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && j - i < 65535u && f->cells[j] == f->cells[i])
            j++;
        put8(&w, f->cells[i]);
        put16(&w, (uint32_t)(j - i));
        runs++;
        i = j;
    }
    if (!w.over) {
        out[runs_at] = (uint8_t)runs;
        out[runs_at + 1] = (uint8_t)(runs >> 8);
        out[runs_at + 2] = (uint8_t)(runs >> 16);
        out[runs_at + 3] = (uint8_t)(runs >> 24);
    }
    put8(&w, prev ? 1u : 0u);
    if (prev)
        put_result(&w, prev);
    return end_frame(&w);
}

int bs_link_decode_request(const uint8_t *p, size_t len, bs_link_request *rq, uint8_t *cells,
                           size_t cells_cap, gadpp_plan_result *prev)
{
    rd r;
    int32_t w, h;
    uint32_t runs, k;
    size_t n, at = 0;
    gadpp_vec2 origin;
    gadpp_real res;
    r.p = p;
    r.n = 0;
    r.len = len;
    r.bad = 0;
    if (!p || !rq || !cells || !prev)
        return GADPP_ERR_INVAL;
    memset(rq, 0, sizeof *rq);
    if (get32(&r) != BS_LINK_VERSION)
        return GADPP_ERR_INVAL;
    rq->seq = get32(&r);
    rq->replan = (int)get8(&r);
    rq->cfg.mode = (gadpp_mode)geti(&r);
    rq->cfg.population = (int)geti(&r);
    rq->cfg.generations = (int)geti(&r);
    rq->cfg.crossover = getr(&r);
    rq->cfg.mutation = getr(&r);
    rq->cfg.min_spacing = getr(&r);
    rq->cfg.seed = get32(&r);
    rq->cfg.robot_radius = getr(&r);
    rq->cfg.max_curvature = getr(&r);
    rq->cfg.max_control_points = (int)geti(&r);
    rq->cfg.max_evaluations = (long)geti(&r);
    rq->cfg.stall_generations = (int)geti(&r);
    rq->cfg.obstacle_mask = (uint8_t)get8(&r);
    rq->cfg.open_list_max = (int)geti(&r);
    rq->cfg.piece_cache = (int)geti(&r);
    w = geti(&r);
    h = geti(&r);
    res = getr(&r);
    origin.x = getr(&r);
    origin.y = getr(&r);
    rq->pose.p.x = getr(&r);
    rq->pose.p.y = getr(&r);
    rq->pose.heading = getr(&r);
    rq->goal.x = getr(&r);
    rq->goal.y = getr(&r);
    if (r.bad || rq->replan > 1 || w <= 0 || h <= 0 || w > 65535 || h > 65535)
        return GADPP_ERR_INVAL;
    n = (size_t)w * (size_t)h;
    if (n > cells_cap)
        return GADPP_ERR_NOSPC;
    if (gadpp_field_init(&rq->field, cells, n, (int)w, (int)h, res, origin) != 0)
        return GADPP_ERR_INVAL;
    runs = get32(&r);
    for (k = 0; k < runs && !r.bad; k++) {
        uint8_t v = (uint8_t)get8(&r);
        uint32_t run = get16(&r);
        if (run == 0 || run > n - at)
            return GADPP_ERR_INVAL;
        memset(cells + at, v, run);
        at += run;
    }
    if (r.bad || at != n)
        return GADPP_ERR_INVAL;
    rq->has_prev = (int)get8(&r);
    if (rq->has_prev > 1)
        return GADPP_ERR_INVAL;
    if (rq->has_prev) {
        int rc = get_result(&r, prev);
        if (rc < 0)
            return rc;
    }
    return r.bad || r.n != len ? GADPP_ERR_INVAL : 0;
}

int bs_link_encode_reply(uint8_t *out, size_t cap, uint32_t seq, int32_t rc,
                         const gadpp_plan_result *res, uint64_t insns, uint32_t stack)
{
    wr w;
    if (!out || !res || res->n_ctrl < 0 || res->n_ctrl > GADPP_PLAN_MAX_CTRL)
        return GADPP_ERR_INVAL;
    begin_frame(&w, out, cap, BS_LINK_TAG_REPLY);
    put32(&w, BS_LINK_VERSION);
    put32(&w, seq);
    puti(&w, rc);
    put32(&w, (uint32_t)insns);
    put32(&w, (uint32_t)(insns >> 32));
    put32(&w, stack);
    put_result(&w, res);
    return end_frame(&w);
}

int bs_link_decode_reply(const uint8_t *p, size_t len, bs_link_reply *rp, gadpp_plan_result *res)
{
    rd r;
    uint32_t lo, hi;
    int rc;
    r.p = p;
    r.n = 0;
    r.len = len;
    r.bad = 0;
    if (!p || !rp || !res || get32(&r) != BS_LINK_VERSION)
        return GADPP_ERR_INVAL;
    rp->seq = get32(&r);
    rp->rc = geti(&r);
    lo = get32(&r);
    hi = get32(&r);
    rp->insns = ((uint64_t)hi << 32) | lo;
    rp->stack = get32(&r);
    if (r.bad)
        return GADPP_ERR_INVAL;
    rc = get_result(&r, res);
    if (rc < 0)
        return rc;
    return r.n != len ? GADPP_ERR_INVAL : 0;
}

static int encode_pair(uint8_t *out, size_t cap, uint8_t tag, uint32_t a, uint32_t b)
{
    wr w;
    if (!out)
        return GADPP_ERR_INVAL;
    begin_frame(&w, out, cap, tag);
    put32(&w, a);
    put32(&w, b);
    return end_frame(&w);
}

int bs_link_encode_error(uint8_t *out, size_t cap, uint32_t seq, int32_t code)
{
    return encode_pair(out, cap, BS_LINK_TAG_ERROR, seq, (uint32_t)code);
}

int bs_link_encode_ready(uint8_t *out, size_t cap, uint32_t max_cells)
{
    return encode_pair(out, cap, BS_LINK_TAG_READY, BS_LINK_VERSION, max_cells);
}

int bs_link_decode_pair(const uint8_t *p, size_t len, uint32_t *a, uint32_t *b)
{
    rd r;
    r.p = p;
    r.n = 0;
    r.len = len;
    r.bad = 0;
    if (!p || !a || !b)
        return GADPP_ERR_INVAL;
    *a = get32(&r);
    *b = get32(&r);
    return r.bad || r.n != len ? GADPP_ERR_INVAL : 0;
}

void bs_link_decoder_init(bs_link_decoder *d, uint8_t *buf, size_t cap)
{
    memset(d, 0, sizeof *d);
    d->buf = buf;
    d->cap = cap;
}

int bs_link_feed(bs_link_decoder *d, uint8_t byte)
{
    switch (d->state) {
    case ST_HUNT:
        if (byte == BS_LINK_SOF) {
            d->state = ST_HDR;
            d->hdr_n = 0;
        } else {
            d->junk_bytes++;
        }
        return 0;
    case ST_HDR:
        d->hdr[d->hdr_n++] = byte;
        if (d->hdr_n < 5)
            return 0;
        d->tag = d->hdr[0];
        d->len = (uint32_t)d->hdr[1] | ((uint32_t)d->hdr[2] << 8) | ((uint32_t)d->hdr[3] << 16)
                 | ((uint32_t)d->hdr[4] << 24);
        if (d->len > d->cap) {
            d->oversize++;
            d->state = ST_HUNT;
            return 0;
        }
        d->pos = 0;
        d->crc_rx = 0;
        d->state = d->len ? ST_PAYLOAD : ST_CRC;
        return 0;
    case ST_PAYLOAD:
        d->buf[d->pos++] = byte;
        if (d->pos == d->len) {
            d->state = ST_CRC;
            d->pos = 0;
        }
        return 0;
    default:
        d->crc_rx |= (uint32_t)byte << (8u * d->pos);
        if (++d->pos < 4)
            return 0;
        d->state = ST_HUNT;
        if (bs_link_crc32(bs_link_crc32(0, d->hdr, 5), d->buf, d->len) != d->crc_rx) {
            d->crc_errors++;
            return 0;
        }
        d->frames++;
        return 1;
    }
}
