/*
 * script.c - parser of the base-station test script (see script.h).
 */
#include "script.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TOK 64

static int split(char *line, char **tok)
{
    int n = 0;
    char *save = NULL, *c = strchr(line, '#');
    if (c)
        *c = '\0';
    for (char *t = strtok_r(line, " \t\r\n", &save); t && n < MAX_TOK; t = strtok_r(NULL, " \t\r\n", &save))
        tok[n++] = t;
    return n;
}

static int num(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && !*end && !errno && isfinite(*v);
}

static int kind_of(const char *s)
{
    static const char *const k[] = { "appeared", "moved", "disappeared", "reappeared", "present" };
    for (int i = 0; i < 5; i++)
        if (!strcmp(s, k[i]))
            return i;
    return -1;
}

void bs_script_free(bs_script *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->n; i++) {
        bs_cmd *c = &s->cmds[i];
        for (int k = 0; k < c->alert.n_events; k++) {
            free(c->alert.events[k].track.vertex_x);
            free(c->alert.events[k].track.vertex_y);
        }
        free(c->alert.events);
        free(c->raw);
    }
    free(s->cmds);
    memset(s, 0, sizeof *s);
}

typedef struct seqs {
    int32_t sender[1024];
    int64_t seq[1024];
    int n;
} seqs;

static int64_t next_seq(seqs *q, int32_t sender, int64_t explicit_seq)
{
    int i;
    for (i = 0; i < q->n && q->sender[i] != sender; i++)
        ;
    if (i == q->n && q->n < 1024) {
        q->sender[q->n] = sender;
        q->seq[q->n++] = 0;
    }
    if (i >= 1024)
        return explicit_seq >= 0 ? explicit_seq : 1;
    if (explicit_seq >= 0) {
        if (explicit_seq > q->seq[i])
            q->seq[i] = explicit_seq;
        return explicit_seq;
    }
    return ++q->seq[i];
}

static int add_event(bs_cmd *c, char **tok, int nt, char *why, size_t wlen)
{
    gadpp_track_event_t *e, *ne;
    double v[8];
    int kind, nv = 0;
    if (nt < 4 || (kind = kind_of(tok[1])) < 0) {
        snprintf(why, wlen, "ev KIND ID circle|polygon ...: bad kind");
        return -1;
    }
    ne = realloc(c->alert.events, sizeof *ne * (size_t)(c->alert.n_events + 1));
    if (!ne) {
        snprintf(why, wlen, "out of memory");
        return -1;
    }
    c->alert.events = ne;
    e = &ne[c->alert.n_events];
    memset(e, 0, sizeof *e);
    e->kind = (int8_t)kind;
    if (!num(tok[2], &v[0])) {
        snprintf(why, wlen, "bad track id \"%s\"", tok[2]);
        return -1;
    }
    e->track.id = (int32_t)v[0];
    if (!strcmp(tok[3], "circle")) {
        if (nt != 7 && nt != 9) {
            snprintf(why, wlen, "ev KIND ID circle X Y R [VX VY]");
            return -1;
        }
        for (int i = 4; i < nt; i++)
            if (!num(tok[i], &v[i - 4])) {
                snprintf(why, wlen, "bad number \"%s\"", tok[i]);
                return -1;
            }
        e->track.shape = GADPP_OBSTACLE_T_SHAPE_CIRCLE;
        e->track.x = v[0];
        e->track.y = v[1];
        e->track.radius = v[2];
        if (nt == 9) {
            e->track.vx = v[3];
            e->track.vy = v[4];
        }
    } else if (!strcmp(tok[3], "polygon")) {
        double r = 0;
        if (nt < 7 || !num(tok[4], &v[0]) || !num(tok[5], &v[1]) || !num(tok[6], &v[2]) ||
            (nv = (int)v[2]) < 3 || nv > 16 || nt != 7 + 2 * nv) {
            snprintf(why, wlen, "ev KIND ID polygon X Y N x1 y1 ... xN yN (3 <= N <= 16)");
            return -1;
        }
        e->track.shape = GADPP_OBSTACLE_T_SHAPE_POLYGON;
        e->track.x = v[0];
        e->track.y = v[1];
        e->track.n_vertices = (int16_t)nv;
        e->track.vertex_x = calloc((size_t)nv, sizeof(double));
        e->track.vertex_y = calloc((size_t)nv, sizeof(double));
        if (!e->track.vertex_x || !e->track.vertex_y) {
            c->alert.n_events++;
            snprintf(why, wlen, "out of memory");
            return -1;
        }
        for (int i = 0; i < nv; i++) {
            if (!num(tok[7 + 2 * i], &e->track.vertex_x[i]) || !num(tok[8 + 2 * i], &e->track.vertex_y[i])) {
                c->alert.n_events++;
                snprintf(why, wlen, "bad vertex %d", i);
                return -1;
            }
            r = fmax(r, hypot(e->track.vertex_x[i], e->track.vertex_y[i]));
        }
        e->track.radius = r;
    } else {
        snprintf(why, wlen, "shape must be circle or polygon, not \"%s\"", tok[3]);
        return -1;
    }
    c->alert.n_events++;
    return 0;
}

int bs_script_load(const char *path, bs_script *s, char *err, size_t errlen)
{
    static seqs q;
    FILE *f = fopen(path, "r");
    char line[4096], why[160];
    int lineno = 0, cap = 0;
    double last_t = 0;
    bs_cmd *alert = NULL;

    memset(s, 0, sizeof *s);
    memset(&q, 0, sizeof q);
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        char *tok[MAX_TOK];
        int nt;
        double t;
        bs_cmd *c;
        lineno++;
        nt = split(line, tok);
        if (nt == 0)
            continue;
        if (!strcmp(tok[0], "ev")) {
            if (!alert) {
                snprintf(why, sizeof why, "ev outside an alert");
                goto bad;
            }
            if (add_event(alert, tok, nt, why, sizeof why))
                goto bad;
            continue;
        }
        alert = NULL;
        if (nt < 2 || !num(tok[0], &t) || t < last_t) {
            snprintf(why, sizeof why, "expected TIME COMMAND with non-decreasing times");
            goto bad;
        }
        last_t = t;
        if (s->n == cap) {
            bs_cmd *nc;
            cap = cap ? cap * 2 : 64;
            nc = realloc(s->cmds, sizeof *nc * (size_t)cap);
            if (!nc) {
                snprintf(why, sizeof why, "out of memory");
                goto bad;
            }
            s->cmds = nc;
        }
        c = &s->cmds[s->n++];
        memset(c, 0, sizeof *c);
        c->t = t;
        if (!strcmp(tok[1], "robot")) {
            c->kind = BS_CMD_ROBOT;
            if (nt != 5 || !num(tok[2], &c->x) || !num(tok[3], &c->y) || !num(tok[4], &c->h)) {
                snprintf(why, sizeof why, "T robot X Y HEADING");
                goto bad;
            }
        } else if (!strcmp(tok[1], "follow")) {
            c->kind = BS_CMD_FOLLOW;
            if (nt != 3 || !num(tok[2], &c->x) || c->x < 0) {
                snprintf(why, sizeof why, "T follow SPEED (>= 0)");
                goto bad;
            }
        } else if (!strcmp(tok[1], "badrobot")) {
            c->kind = BS_CMD_BADROBOT;
            if (nt != 4 || !num(tok[2], &c->x) || !num(tok[3], &c->y)) {
                snprintf(why, sizeof why, "T badrobot X Y");
                goto bad;
            }
        } else if (!strcmp(tok[1], "raw")) {
            size_t hl;
            c->kind = BS_CMD_RAW;
            if (nt != 4 || strlen(tok[2]) >= sizeof c->channel || (hl = strlen(tok[3])) % 2) {
                snprintf(why, sizeof why, "T raw CHANNEL HEXBYTES");
                goto bad;
            }
            snprintf(c->channel, sizeof c->channel, "%s", tok[2]);
            c->raw = malloc(hl / 2 + 1);
            if (!c->raw) {
                snprintf(why, sizeof why, "out of memory");
                goto bad;
            }
            for (size_t i = 0; i < hl / 2; i++) {
                unsigned b;
                if (sscanf(tok[3] + 2 * i, "%2x", &b) != 1) {
                    snprintf(why, sizeof why, "bad hex byte at %zu", i);
                    goto bad;
                }
                c->raw[i] = (uint8_t)b;
            }
            c->raw_len = (int)(hl / 2);
        } else if (!strcmp(tok[1], "alert")) {
            double v;
            int64_t seq = -1;
            c->kind = BS_CMD_ALERT;
            if (nt < 4 || !num(tok[2], &v)) {
                snprintf(why, sizeof why, "T alert SENDER CLUSTER [snapshot] [term N] [seq N] [boot N] [drop]");
                goto bad;
            }
            c->alert.hdr.sender = (int32_t)v;
            c->alert.head_id = (int32_t)v;
            if (!num(tok[3], &v)) {
                snprintf(why, sizeof why, "bad cluster \"%s\"", tok[3]);
                goto bad;
            }
            c->alert.cluster_id = (int32_t)v;
            c->alert.head_term = 1;
            c->alert.hdr.boot_id = 1;
            for (int i = 4; i < nt; i++) {
                if (!strcmp(tok[i], "snapshot"))
                    c->alert.snapshot = 1;
                else if (!strcmp(tok[i], "drop"))
                    c->drop = 1;
                else if (i + 1 < nt && (!strcmp(tok[i], "term") || !strcmp(tok[i], "seq") ||
                                        !strcmp(tok[i], "boot")) && num(tok[i + 1], &v)) {
                    if (!strcmp(tok[i], "term"))
                        c->alert.head_term = (int64_t)v;
                    else if (!strcmp(tok[i], "seq"))
                        seq = (int64_t)v;
                    else
                        c->alert.hdr.boot_id = (int64_t)v;
                    i++;
                } else {
                    snprintf(why, sizeof why, "unknown alert option \"%s\"", tok[i]);
                    goto bad;
                }
            }
            c->alert.hdr.seq = next_seq(&q, c->alert.hdr.sender, seq);
            alert = c;
        } else {
            snprintf(why, sizeof why, "unknown command \"%s\"", tok[1]);
            goto bad;
        }
    }
    fclose(f);
    return 0;
bad:
    snprintf(err, errlen, "%s:%d: %s", path, lineno, why);
    fclose(f);
    bs_script_free(s);
    return -1;
}
