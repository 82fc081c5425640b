/*
 * test_bs_fixtures.h - message builders shared by the base-station unit tests
 * (tests/unit/test_bs_*.c). Static functions only: each test includes it.
 */
#ifndef BS_FIXTURES_H
#define BS_FIXTURES_H

#include <string.h>

#include "gadpp_alert_t.h"
#include "gadpp_robot_state_t.h"

/// Up to 8 events per alert with their polygon storage.
typedef struct fx_alert {
    gadpp_alert_t a;
    gadpp_track_event_t ev[8];
    double vx[8][8];
    double vy[8][8];
} fx_alert;

static inline void fx_alert_init(fx_alert *f, int sender, int cluster, long long seq, long long utime)
{
    memset(f, 0, sizeof *f);
    f->a.hdr.version = GADPP_HEADER_T_VERSION;
    f->a.hdr.sender = sender;
    f->a.hdr.seq = seq;
    f->a.hdr.utime = utime;
    f->a.hdr.boot_id = 7;
    f->a.cluster_id = cluster;
    f->a.head_id = sender;
    f->a.head_term = 1;
    f->a.events = f->ev;
}

/// Adds a disc track event; returns it for further tweaks.
static inline gadpp_track_event_t *fx_disc(fx_alert *f, int kind, int id, double x, double y,
                                           double r, double vx, double vy, long long seen)
{
    gadpp_track_event_t *e = &f->ev[f->a.n_events];
    int k = f->a.n_events++;
    memset(e, 0, sizeof *e);
    e->kind = (int8_t)kind;
    e->track.id = id;
    e->track.shape = GADPP_OBSTACLE_T_SHAPE_CIRCLE;
    e->track.x = x;
    e->track.y = y;
    e->track.vx = vx;
    e->track.vy = vy;
    e->track.radius = r;
    e->track.vertex_x = f->vx[k];
    e->track.vertex_y = f->vy[k];
    e->last_seen_utime = seen;
    return e;
}

/// Adds an axis-aligned square track of half side h (counter-clockwise).
static inline gadpp_track_event_t *fx_square(fx_alert *f, int kind, int id, double x, double y,
                                             double h, long long seen)
{
    gadpp_track_event_t *e = fx_disc(f, kind, id, x, y, h * 1.41421356237, 0, 0, seen);
    int k = f->a.n_events - 1;
    static const double sx[4] = { -1, 1, 1, -1 }, sy[4] = { -1, -1, 1, 1 };
    e->track.shape = GADPP_OBSTACLE_T_SHAPE_POLYGON;
    e->track.n_vertices = 4;
    for (int i = 0; i < 4; i++) {
        f->vx[k][i] = sx[i] * h;
        f->vy[k][i] = sy[i] * h;
    }
    return e;
}

static inline void fx_robot(gadpp_robot_state_t *s, long long seq, double x, double y, double heading)
{
    memset(s, 0, sizeof *s);
    s->hdr.version = GADPP_HEADER_T_VERSION;
    s->hdr.sender = 2000;
    s->hdr.seq = seq;
    s->hdr.utime = seq * 100000;
    s->hdr.boot_id = 3;
    s->x = x;
    s->y = y;
    s->heading = heading;
    s->v = 1.0;
    s->goal_x = 90;
    s->goal_y = 90;
    s->radius = 0.5;
    s->plan_id = -1;
    s->status = GADPP_ROBOT_STATE_T_STATUS_WAITING;
}

#endif /* BS_FIXTURES_H */
