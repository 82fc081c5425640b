/* faultlog.c - see faultlog.h. */
#include "faultlog.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_msgs/channels.h>

#include "gadpp_alert_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_robot_state_t.h"

/* msg_wire.h promises that a buffer which passed decodes in full; should
 * LCM's decoder still disagree, the message is skipped like a bad one and
 * *why says so (the check itself had found nothing). */
static int decoder_refused(int got, size_t len, gadpp_wire_why *why)
{
    if (got == (int)len)
        return 0;
    if (why)
        snprintf(why->text, sizeof why->text, "LCM's decoder took %d of %zu bytes", got, len);
    return 1;
}

int soak_hb_from_wire(const void *buf, size_t len, soak_hb *out, gadpp_wire_why *why)
{
    gadpp_heartbeat_t hb;
    if (!gadpp_msg_wire_check(GADPP_MSG_HEARTBEAT, buf, len, why))
        return 0;
    if (decoder_refused(gadpp_heartbeat_t_decode(buf, 0, (int)len, &hb), len, why))
        return 0;
    out->t = (double)hb.hdr.utime / 1e6;
    out->node_id = hb.node_id;
    out->cluster = hb.cluster_id;
    out->role = hb.role;
    gadpp_heartbeat_t_decode_cleanup(&hb);
    return 1;
}

int soak_alert_src_from_wire(const void *buf, size_t len, soak_alert_src *out,
                             gadpp_wire_why *why)
{
    gadpp_alert_t a;
    if (!gadpp_msg_wire_check(GADPP_MSG_ALERT, buf, len, why))
        return 0;
    memset(&a, 0, sizeof a); /* a failed decode leaves the rest unset for cleanup */
    if (decoder_refused(gadpp_alert_t_decode(buf, 0, (int)len, &a), len, why)) {
        gadpp_alert_t_decode_cleanup(&a);
        return 0;
    }
    out->t = (double)a.hdr.utime / 1e6;
    out->head_id = a.head_id;
    out->cluster = a.cluster_id;
    gadpp_alert_t_decode_cleanup(&a);
    return 1;
}

static int grow(void **p, int *cap, int n, size_t size)
{
    void *q;
    if (n < *cap)
        return 0;
    q = realloc(*p, (size_t)(*cap ? *cap * 2 : 256) * size);
    if (!q)
        return -1;
    *p = q;
    *cap = *cap ? *cap * 2 : 256;
    return 0;
}

int soak_side_add(soak_side *s, const char *channel, const void *buf, size_t len,
                  gadpp_wire_why *why)
{
    if (!strcmp(channel, GADPP_CHAN_HEARTBEAT)) {
        soak_hb h;
        if (!soak_hb_from_wire(buf, len, &h, why)) {
            s->bad_hb++;
            return 0;
        }
        if (grow((void **)&s->hb, &s->cap_hb, s->n_hb, sizeof *s->hb)) {
            s->no_memory++;
            return -1;
        }
        s->hb[s->n_hb++] = h;
        return 1;
    }
    if (!strcmp(channel, GADPP_CHAN_ALERT)) {
        soak_alert_src a;
        if (!soak_alert_src_from_wire(buf, len, &a, why)) {
            s->bad_al++;
            return 0;
        }
        if (grow((void **)&s->al, &s->cap_al, s->n_al, sizeof *s->al)) {
            s->no_memory++;
            return -1;
        }
        s->al[s->n_al++] = a;
        return 1;
    }
    return 2;
}

void soak_side_free(soak_side *s)
{
    free(s->hb);
    free(s->al);
    memset(s, 0, sizeof *s);
}

int soak_fault_analyze(const sv_run *r, const soak_hb *hb, int n_hb, const soak_alert_src *al,
                       int n_al, const soak_fault_query *q, soak_fault_result *out)
{
    double from = q->fault_at, until, rec;
    double head_t = -1e300, prev_alert = -1;
    int i, j;
    if (!isfinite(q->fault_at) || !isfinite(q->recover_at) ||
        (q->recover_at >= 0 && q->recover_at < q->fault_at))
        return -1;
    rec = q->recover_at >= 0 ? q->recover_at : q->fault_at;
    until = q->recover_at >= 0 ? q->recover_at : 1e300;

    out->n_states = r->n_poses;
    out->collisions = 0;
    out->final_status = r->n_poses ? r->poses[r->n_poses - 1].status : -1;
    out->outage_states = out->outage_driving = out->outage_holding = out->outage_waiting = 0;
    out->outage_max_v = out->outage_driven_m = out->max_state_gap_s = 0;
    out->last_path_before = -1;
    out->first_collision_t = out->first_collision_x = out->first_collision_y = -1;
    out->new_path_s = out->follow_s = -1;
    out->head_before = out->head_after = -1;
    out->failover_s = out->alert_resume_s = -1;
    out->max_alert_gap_s = 0;

    for (i = 0; i < r->n_poses; i++) {
        const sv_pose *p = &r->poses[i];
        if (p->collisions > out->collisions)
            out->collisions = p->collisions;
        if (p->collisions > 0 && out->first_collision_t < 0) {
            out->first_collision_t = p->t;
            out->first_collision_x = p->x;
            out->first_collision_y = p->y;
        }
        if (i > 0 && p->t - r->poses[i - 1].t > out->max_state_gap_s)
            out->max_state_gap_s = p->t - r->poses[i - 1].t;
        if (p->t < from || p->t > until)
            continue;
        out->outage_states++;
        out->outage_driving += p->status == GADPP_ROBOT_STATE_T_STATUS_DRIVING;
        out->outage_holding += p->status == GADPP_ROBOT_STATE_T_STATUS_HOLDING;
        out->outage_waiting += p->status == GADPP_ROBOT_STATE_T_STATUS_WAITING;
        if (fabs(p->v) > out->outage_max_v)
            out->outage_max_v = fabs(p->v);
        if (i > 0 && r->poses[i - 1].t >= from)
            out->outage_driven_m += hypot(p->x - r->poses[i - 1].x, p->y - r->poses[i - 1].y);
    }

    for (i = 0; i < r->n_paths; i++) {
        const sv_path *pa = &r->paths[i];
        if (pa->t < from && pa->t > out->last_path_before)
            out->last_path_before = pa->t;
        if (pa->t < rec)
            continue;
        if (out->new_path_s < 0 || pa->t - rec < out->new_path_s)
            out->new_path_s = pa->t - rec;
        /* The robot's first state that names this (post-recovery) plan. */
        for (j = 0; j < r->n_poses; j++) {
            const sv_pose *p = &r->poses[j];
            if (p->t >= pa->t && p->plan_id == pa->plan_id) {
                if (out->follow_s < 0 || p->t - rec < out->follow_s)
                    out->follow_s = p->t - rec;
                break;
            }
        }
    }

    if (q->cluster < 0)
        return 0;
    for (i = 0; i < n_hb; i++) {
        const soak_hb *h = &hb[i];
        if (h->cluster != q->cluster || h->role != GADPP_HEARTBEAT_T_ROLE_HEAD)
            continue;
        if (h->t < from && h->t > head_t) {
            head_t = h->t;
            out->head_before = h->node_id;
        }
    }
    for (i = 0; i < n_hb; i++) {
        const soak_hb *h = &hb[i];
        if (h->cluster != q->cluster || h->role != GADPP_HEARTBEAT_T_ROLE_HEAD || h->t < from ||
            h->node_id == out->head_before)
            continue;
        if (out->failover_s < 0 || h->t - from < out->failover_s) {
            out->failover_s = h->t - from;
            out->head_after = h->node_id;
        }
    }
    for (i = 0; i < n_al; i++) {
        if (al[i].cluster != q->cluster)
            continue;
        if (prev_alert >= 0 && al[i].t - prev_alert > out->max_alert_gap_s)
            out->max_alert_gap_s = al[i].t - prev_alert;
        prev_alert = al[i].t;
        if (al[i].t >= from && al[i].head_id != out->head_before &&
            (out->alert_resume_s < 0 || al[i].t - from < out->alert_resume_s))
            out->alert_resume_s = al[i].t - from;
    }
    return 0;
}
