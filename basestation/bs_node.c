/*
 * bs_node.c - the base station's message handling, decision loop and
 * publishing (see bs_node.h).
 */
#include "bs_node.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/error.h>
#include <gadpp_msgs/channels.h>
#include <gadpp_msgs/msg_wire.h>
#include <gadpp_host/stats.h>

#include "gadpp_alert_t.h"
#include "gadpp_heartbeat_t.h"
#include "gadpp_robot_state_t.h"

#define LOG(n, ...)                                                                    \
    do {                                                                               \
        if ((n)->cfg.log) {                                                            \
            fprintf((n)->cfg.log, __VA_ARGS__);                                        \
            fputc('\n', (n)->cfg.log);                                                 \
            fflush((n)->cfg.log);                                                      \
        }                                                                              \
    } while (0)

int bs_node_init(bs_node *n, const bs_node_config *cfg, bs_publish_fn publish, void *publish_ctx,
                 char *err, size_t errlen)
{
    bs_msgs_config mc;
    bs_replan_config rc;
    bs_plan_config pc;
    const gadpp_map *m = cfg ? cfg->map : NULL;

    memset(n, 0, sizeof *n);
    if (!m || !(cfg->robot_radius > 0) || !(cfg->robot_speed > 0) || !isfinite(cfg->goal_x) ||
        !isfinite(cfg->goal_y)) {
        snprintf(err, errlen, "base station: a map, a goal, a robot radius and speed are required");
        return -1;
    }
    if (cfg->goal_x < m->origin_x || cfg->goal_x > m->origin_x + m->width ||
        cfg->goal_y < m->origin_y || cfg->goal_y > m->origin_y + m->height) {
        snprintf(err, errlen, "base station: goal (%g, %g) outside the map", cfg->goal_x, cfg->goal_y);
        return -1;
    }
    if (!(cfg->fresh_window_s >= 0)) {
        snprintf(err, errlen, "base station: freshness window %g s, expected >= 0",
                 cfg->fresh_window_s);
        return -1;
    }
    if (!(cfg->refresh_s <= 3600)) {
        snprintf(err, errlen, "base station: refresh period %g s, expected up to 3600 (0: default, "
                 "< 0: never)", cfg->refresh_s);
        return -1;
    }
    n->cfg = *cfg;
    n->publish = publish;
    n->publish_ctx = publish_ctx;

    memset(&mc, 0, sizeof mc);
    mc.min_x = m->origin_x;
    mc.min_y = m->origin_y;
    mc.max_x = m->origin_x + m->width;
    mc.max_y = m->origin_y + m->height;
    if (bs_msgs_init(&n->msgs, &mc) != 0) {
        snprintf(err, errlen, "base station: the map's extent is empty");
        return -1;
    }
    for (int i = 0; i < cfg->n_nodes; i++)
        if ((cfg->node_clusters
                 ? bs_msgs_add_node_cluster(&n->msgs, cfg->node_ids[i], cfg->node_clusters[i])
                 : bs_msgs_add_node(&n->msgs, cfg->node_ids[i])) != 0) {
            snprintf(err, errlen, "base station: node id %d outside 1..999", cfg->node_ids[i]);
            return -1;
        }
    {
        bs_world_config wc;
        bs_world_default_config(&wc);
        wc.patrol_window_s = cfg->patrol_window_s;
        if (bs_world_init(&n->world, &wc) != 0) {
            snprintf(err, errlen, "base station: bad patrol window %g", cfg->patrol_window_s);
            return -1;
        }
    }

    memset(&rc, 0, sizeof rc);
    rc.robot_radius = cfg->robot_radius;
    rc.robot_speed = cfg->robot_speed;
    rc.horizon_s = cfg->horizon_s;
    rc.max_motion_m = cfg->max_motion_m;
    if (bs_replan_init(&n->replan, &rc) != 0) {
        snprintf(err, errlen, "base station: bad replan config (horizon %g)", cfg->horizon_s);
        return -1;
    }
    if (bs_exact_map_build(&n->exact, m, err, errlen) != 0)
        return -1;
    memset(&pc, 0, sizeof pc);
    pc.robot_radius = cfg->robot_radius;
    pc.robot_speed = cfg->robot_speed;
    pc.horizon_s = cfg->horizon_s;
    pc.max_motion_m = cfg->max_motion_m;
    pc.resolution = cfg->resolution;
    pc.max_evaluations = cfg->max_evaluations;
    pc.seed = cfg->seed;
    if (bs_planner_init(&n->planner, &pc, m, &n->exact, err, errlen) != 0) {
        bs_exact_map_free(&n->exact);
        return -1;
    }
    /* Plan ids from the wall clock in milliseconds: a restarted station
     * starts above every id it issued before (one plan per millisecond at
     * most), and above what the robot reports following. */
    n->boot_id = gadpp_wall_us();
    n->next_plan_id = n->boot_id / 1000;
    n->cur_plan_id = -1;
    return 0;
}

void bs_node_free(bs_node *n)
{
    bs_exact_map_free(&n->exact);
}

/* With a key, the bytes as received must carry their sender's MAC. Checked
 * once they are known to be a well-formed message (so that garbage counts
 * as malformed) and before anything in them is believed (seq included: a
 * forged seq must not advance the replay window). */
static int authentic(bs_node *n, const void *data, int len, const char *channel, int64_t now_us)
{
    if (!n->cfg.keys)
        return 1;
    /* A key rotation is judged at the time of receipt (keyring.h). */
    gadpp_keyring_set_time(n->cfg.keys, now_us);
    if (gadpp_keyring_verify(n->cfg.keys, channel, data, (size_t)len) == 0)
        return 1;
    bs_msgs_count_auth(&n->msgs, channel, len);
    LOG(n, "drop %s", n->msgs.last_error);
    return 0;
}

/* The two budgets of bs_msgs.h: the MAC budget of the claimed sender,
 * asked once the message decoded and before its MAC, so that a flood
 * beyond it costs no MACs; the rate budget of the authentic sender, after
 * the MAC, before anything else. Counted, and logged only now and then:
 * the log would cost what the limit saves. */
static int within_budget(bs_node *n, int mac, bs_rate_channel ch, int32_t sender, int64_t now_us)
{
    bs_drop_reason why = mac ? BS_DROP_FLOOD : BS_DROP_RATE;
    if (mac ? bs_msgs_within_mac_budget(&n->msgs, ch, sender, now_us)
            : bs_msgs_within_rate(&n->msgs, ch, sender, now_us))
        return 1;
    if (n->msgs.dropped[why] % 1000 == 1)
        LOG(n, "drop %s (%ld so far): %s", bs_drop_name(why), n->msgs.dropped[why],
            n->msgs.last_error);
    return 0;
}

int bs_node_on_alert(bs_node *n, const void *data, int len, int64_t now_us, int64_t wall_us)
{
    gadpp_alert_t a;
    bs_drop_reason why;
    int changes;
    if (!n->stats.alert_first_us)
        n->stats.alert_first_us = now_us;
    n->stats.alert_last_us = now_us;
    if (!bs_msgs_alert_wire_ok(data, len) || gadpp_alert_t_decode(data, 0, len, &a) < 0) {
        bs_msgs_count_malformed(&n->msgs, GADPP_CHAN_ALERT, len);
        LOG(n, "drop %s", n->msgs.last_error);
        return 1;
    }
    if (!within_budget(n, 1, BS_RATE_ALERT, a.hdr.sender, now_us) ||
        !authentic(n, data, len, GADPP_CHAN_ALERT, now_us) ||
        !within_budget(n, 0, BS_RATE_ALERT, a.hdr.sender, now_us)) {
        gadpp_alert_t_decode_cleanup(&a);
        return 1;
    }
    why = bs_msgs_check_alert(&n->msgs, &a);
    if (why != BS_DROP_NONE) {
        LOG(n, "drop %s: %s", bs_drop_name(why), n->msgs.last_error);
        gadpp_alert_t_decode_cleanup(&a);
        return 1;
    }
    changes = bs_world_apply_alert(&n->world, &a, now_us);
    n->stats.alerts_applied++;
    if (changes > 0 && !n->change_pending) {
        n->change_pending = 1;
        n->change_alert_utime = a.hdr.utime;
        n->change_recv_wall_us = wall_us;
    }
    gadpp_alert_t_decode_cleanup(&a);
    return 0;
}

int bs_node_on_robot(bs_node *n, const void *data, int len, int64_t now_us)
{
    gadpp_robot_state_t s;
    bs_drop_reason why;
    /* Exactly one robot_state_t: the decoder alone would take trailing bytes. */
    if (len < 0 || !gadpp_msg_wire_ok(GADPP_MSG_ROBOT_STATE, data, (size_t)len) ||
        gadpp_robot_state_t_decode(data, 0, len, &s) < 0) {
        bs_msgs_count_malformed(&n->msgs, GADPP_CHAN_ROBOT_STATE, len);
        return 1;
    }
    if (!within_budget(n, 1, BS_RATE_ROBOT, s.hdr.sender, now_us) ||
        !authentic(n, data, len, GADPP_CHAN_ROBOT_STATE, now_us) ||
        !within_budget(n, 0, BS_RATE_ROBOT, s.hdr.sender, now_us)) {
        gadpp_robot_state_t_decode_cleanup(&s);
        return 1;
    }
    /* After the MAC (only then is utime the robot's), before the seq rules. */
    if (n->cfg.fresh_window_s > 0 &&
        !(fabs((double)s.hdr.utime - (double)now_us) <= n->cfg.fresh_window_s * 1e6)) {
        n->msgs.dropped[BS_DROP_CLOCK]++;
        LOG(n, "drop clock: %s: utime %.3f s from the station's clock (window %g s)",
            GADPP_CHAN_ROBOT_STATE, ((double)s.hdr.utime - (double)now_us) / 1e6,
            n->cfg.fresh_window_s);
        gadpp_robot_state_t_decode_cleanup(&s);
        return 1;
    }
    why = bs_msgs_check_robot(&n->msgs, &s);
    if (why != BS_DROP_NONE) {
        LOG(n, "drop %s: %s", bs_drop_name(why), n->msgs.last_error);
        gadpp_robot_state_t_decode_cleanup(&s);
        return 1;
    }
    n->robot = s;
    n->have_robot = 1;
    n->robot_rx_us = now_us;
    n->stats.robot_states++;
    /* After a restart the robot may follow a plan issued by the previous
     * run with an id above ours: stay above it (an id at the very top of
     * the range is none this station could have issued, and must not wrap
     * the next one round: found by fuzz_bs_node). */
    if (s.plan_id >= n->next_plan_id && s.plan_id < INT64_MAX)
        n->next_plan_id = s.plan_id + 1;
    gadpp_robot_state_t_decode_cleanup(&s);
    return 0;
}

int bs_node_on_heartbeat(bs_node *n, const void *data, int len, int64_t now_us)
{
    gadpp_heartbeat_t h;
    bs_drop_reason why;
    if (len < 0 || !gadpp_msg_wire_ok(GADPP_MSG_HEARTBEAT, data, (size_t)len) ||
        gadpp_heartbeat_t_decode(data, 0, len, &h) < 0) {
        bs_msgs_count_malformed(&n->msgs, GADPP_CHAN_HEARTBEAT, len);
        return 1;
    }
    if (!within_budget(n, 1, BS_RATE_HEARTBEAT, h.hdr.sender, now_us) ||
        !authentic(n, data, len, GADPP_CHAN_HEARTBEAT, now_us) ||
        !within_budget(n, 0, BS_RATE_HEARTBEAT, h.hdr.sender, now_us)) {
        gadpp_heartbeat_t_decode_cleanup(&h);
        return 1;
    }
    why = bs_msgs_check_heartbeat(&n->msgs, &h);
    gadpp_heartbeat_t_decode_cleanup(&h);
    if (why != BS_DROP_NONE)
        return 1;
    n->stats.heartbeats++;
    return 0;
}

/* A new plan (refresh = 0) takes the next plan id and the world's alert
 * seqs as they are now; a refresh re-sends the plan in use exactly as it
 * first went out, with only the header new. */
static int publish_plan(bs_node *n, const bs_plan_out *o, int64_t now_us, int refresh)
{
    gadpp_path_t msg;
    int32_t snd[BS_WORLD_MAX_CLUSTERS];
    int64_t aseq[BS_WORLD_MAX_CLUSTERS];
    double cx[GADPP_PLAN_MAX_CTRL], cy[GADPP_PLAN_MAX_CTRL];
    int rc;

    memset(&msg, 0, sizeof msg);
    msg.hdr.version = GADPP_HEADER_T_VERSION;
    msg.hdr.sender = GADPP_SENDER_BASESTATION;
    msg.hdr.utime = now_us;
    msg.hdr.boot_id = n->boot_id;
    if (refresh) {
        msg.plan_id = n->cur_plan_id;
        msg.based_on_robot_seq = n->cur_based_on_seq;
        msg.n_alerts = (int16_t)n->cur_n_alerts;
        memcpy(snd, n->cur_alert_sender, sizeof snd);
        memcpy(aseq, n->cur_alert_seq, sizeof aseq);
        msg.start_x = n->cur_start_x;
        msg.start_y = n->cur_start_y;
        msg.start_heading = n->cur_start_heading;
    } else {
        msg.plan_id = n->next_plan_id;
        msg.based_on_robot_seq = n->robot.hdr.seq;
        msg.n_alerts = (int16_t)bs_world_alert_seqs(&n->world, snd, aseq, BS_WORLD_MAX_CLUSTERS);
        msg.start_x = n->robot.x;
        msg.start_y = n->robot.y;
        msg.start_heading = n->robot.heading;
    }
    msg.alert_sender = snd;
    msg.alert_seq = aseq;
    msg.goal_x = n->cfg.goal_x;
    msg.goal_y = n->cfg.goal_y;
    msg.degree = (int16_t)o->res.degree;
    msg.n_ctrl = (int16_t)o->res.n_ctrl;
    for (int i = 0; i < o->res.n_ctrl; i++) {
        cx[i] = o->res.ctrl[i].x;
        cy[i] = o->res.ctrl[i].y;
    }
    msg.ctrl_x = cx;
    msg.ctrl_y = cy;
    msg.n_points = o->n_points;
    msg.point_x = (double *)o->x;
    msg.point_y = (double *)o->y;
    msg.length = o->length;
    msg.plan_ms = o->plan_ms;
    /* The seq is taken only by a message that goes out: a failed publish
     * leaves no gap for the robot's replay window to wonder about. */
    msg.hdr.seq = n->seq + 1;
    rc = n->publish ? n->publish(n->publish_ctx, &msg) : 0;
    if (rc != 0) {
        n->stats.publish_errors++;
        return -1;
    }
    n->seq++;
    n->last_publish_us = now_us;
    if (refresh) {
        n->stats.refreshed++;
        return 0;
    }
    n->next_plan_id++;
    n->cur_plan_id = msg.plan_id;
    n->cur_based_on_seq = msg.based_on_robot_seq;
    n->cur_n_alerts = msg.n_alerts;
    memcpy(n->cur_alert_sender, snd, sizeof snd);
    memcpy(n->cur_alert_seq, aseq, sizeof aseq);
    n->cur_start_x = msg.start_x;
    n->cur_start_y = msg.start_y;
    n->cur_start_heading = msg.start_heading;
    LOG(n, "path plan_id=%lld seq=%lld points=%d length=%.2f plan_ms=%.1f attempts=%d",
        (long long)msg.plan_id, (long long)msg.hdr.seq, o->n_points, o->length, o->plan_ms,
        o->attempts);
    return 0;
}

static int is_alert_reason(bs_replan_reason r)
{
    return r == BS_REPLAN_BLOCKED || r == BS_REPLAN_THREAT || r == BS_REPLAN_CLEARED;
}

static int decide_and_plan(bs_node *n, int64_t now_us)
{
    bs_obstacle obs[BS_WORLD_MAX_TRACKS], removed[BS_WORLD_MAX_REMOVED];
    int n_obs, n_removed;
    bs_path path, *pp = NULL;
    bs_replan_reason why;
    gadpp_pose pose;
    gadpp_vec2 goal;
    bs_path_status status;
    double remaining = INFINITY;
    int rc;

    bs_world_expire(&n->world, now_us);
    n_obs = bs_world_obstacles(&n->world, now_us, obs, BS_WORLD_MAX_TRACKS);
    if (n_obs > BS_WORLD_MAX_TRACKS)
        n_obs = BS_WORLD_MAX_TRACKS;
    n_removed = bs_world_take_removed(&n->world, removed, BS_WORLD_MAX_REMOVED);
    if (!n->have_robot || n->robot.status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED ||
        n->robot.status == GADPP_ROBOT_STATE_T_STATUS_STOPPED) {
        n->change_pending = 0;
        return 0;
    }
    if ((double)(now_us - n->robot_rx_us) > BS_ROBOT_STALE_S * 1e6) {
        n->stats.robot_stale_steps++;
        return 0;
    }
    /* A patrol region the robot already stands in (it was found late) is
     * no guide: the robot has to get out, around the obstacle itself. */
    {
        int m = 0;
        for (int k = 0; k < n_obs; k++) {
            bs_exact_dyn d;
            if (obs[k].uid & BS_WORLD_REGION_UID) {
                bs_exact_still(&obs[k], &d);
                if (bs_exact_check_polyline(NULL, &d, 1, &n->robot.x, &n->robot.y, 1, 0,
                                            n->cfg.robot_radius + 0.5, NULL) == 1)
                    continue;
            }
            obs[m++] = obs[k];
        }
        n_obs = m;
    }
    if (n->have_path) {
        path.x = n->cur.x;
        path.y = n->cur.y;
        path.n = n->cur.n_points;
        path.goal_x = n->cfg.goal_x;
        path.goal_y = n->cfg.goal_y;
        pp = &path;
    }
    why = bs_replan_decide(&n->replan, pp, n->robot.x, n->robot.y, n->cfg.goal_x, n->cfg.goal_y,
                           obs, n_obs, removed, n_removed, now_us);
    /* The latency clock starts at the first alert that changed the world
     * and made the decision replan for an alert's sake. */
    if (is_alert_reason(why) && !n->trigger_latched && n->change_pending) {
        n->trigger_latched = 1;
        n->trigger_alert_utime = n->change_alert_utime;
        n->trigger_recv_wall_us = n->change_recv_wall_us;
    }
    n->change_pending = 0;
    /* An alert whose replan failed (nothing publishable) stays latched
     * while the path in use is blocked or threatened: its clock runs on
     * through the retries. Once the path in use is clear again (the mover
     * went by), that path is the answer, as when the hysteresis keeps it:
     * the latch is dropped and counted, so that a later path for another
     * reason is not timed from this alert. */
    if (n->trigger_latched && n->have_path && n->replan.status == BS_PATH_CLEAR &&
        !is_alert_reason(why)) {
        n->trigger_latched = 0;
        n->stats.latency_outlived++;
        LOG(n, "alert of %.3f s answered by the path in use (clear again)",
            (double)n->trigger_alert_utime / 1e6);
    }
    if (why == BS_REPLAN_NONE)
        return 0;
    status = n->have_path ? n->replan.status : BS_PATH_NONE;
    if (n->have_path)
        remaining = bs_replan_remaining(&n->replan, &path, n->robot.x, n->robot.y);

    pose.p.x = (gadpp_real)n->robot.x;
    pose.p.y = (gadpp_real)n->robot.y;
    pose.heading = (gadpp_real)n->robot.heading;
    goal.x = (gadpp_real)n->cfg.goal_x;
    goal.y = (gadpp_real)n->cfg.goal_y;
    rc = bs_planner_run(&n->planner, pose, n->robot.v, goal, obs, n_obs, &n->out);
    n->stats.planner_runs++;
    n->stats.exact_rejected = n->planner.n_exact_fail;
    if (n->stats.n_plan < BS_NODE_MAX_SAMPLES)
        n->stats.plan_ms[n->stats.n_plan++] = n->out.plan_ms;
    if (rc != 0) {
        n->stats.plan_failed++;
        if (rc == BS_PLAN_ERR_EXACT) {
            static const char *const what[] = { "nothing", "the map", "an alerted obstacle", "the field's edge" };
            LOG(n, "replan %s: no publishable plan (exact check: %s %d touched at segment %d of %d, "
                   "%d attempts)", bs_replan_reason_name(why), what[n->out.hit.what], n->out.hit.index,
                n->out.hit.segment, n->out.n_points - 1, n->out.attempts);
        } else {
            LOG(n, "replan %s: no publishable plan (%s, %d attempts)", bs_replan_reason_name(why),
                gadpp_strerror(rc), n->out.attempts);
        }
        /* What a failed plan started from, to replay it offline. */
        for (int k = 0; k < n_obs; k++) {
            double d = hypot(obs[k].shape.x - n->robot.x, obs[k].shape.y - n->robot.y);
            if (d < obs[k].shape.radius + obs[k].pad + 3.0)
                LOG(n, "  robot (%.3f, %.3f) v %.2f; obstacle %d uid %u %s r %.3f at (%.3f, %.3f) "
                       "v (%.2f, %.2f) pad %.3f, %.3f m from the robot", n->robot.x, n->robot.y,
                    n->robot.v, k, (unsigned)obs[k].uid,
                    obs[k].shape.kind == BS_SHAPE_DISC ? "disc" : "polygon", obs[k].shape.radius,
                    obs[k].shape.x, obs[k].shape.y, obs[k].vx, obs[k].vy, obs[k].pad, d);
        }
        return 0;
    }
    if (!bs_replan_accept(&n->replan, status, remaining, n->out.length)) {
        n->stats.rejected_hysteresis++;
        LOG(n, "replan %s: kept the current path (%.2f m left, new %.2f m)",
            bs_replan_reason_name(why), remaining, n->out.length);
        /* What the latch waited for was answered: the current path stands. */
        n->trigger_latched = 0;
        return 0;
    }
    /* Stamped when it leaves, after the planning: that is what the robot
     * and the latency see. */
    if (n->clock)
        now_us = gadpp_simclock_now_us(n->clock);
    if (publish_plan(n, &n->out, now_us, 0) != 0)
        return 0;
    n->stats.published++;
    if (n->trigger_latched) {
        double ms = (double)(now_us - n->trigger_alert_utime) / 1000.0;
        if (n->stats.n_latency < BS_NODE_MAX_SAMPLES) {
            n->stats.latency_ms[n->stats.n_latency] = ms;
            n->stats.latency_recv_ms[n->stats.n_latency] =
                (double)(gadpp_wall_us() - n->trigger_recv_wall_us) / 1000.0;
            n->stats.n_latency++;
        }
        n->trigger_latched = 0;
        LOG(n, "alert of %.3f s -> path: %.1f ms (sim)", (double)n->trigger_alert_utime / 1e6, ms);
    }
    memcpy(&n->cur, &n->out, sizeof n->cur);
    n->have_path = 1;
    bs_planner_adopt(&n->planner, &n->cur);
    bs_replan_new_path(&n->replan);
    LOG(n, "replan %s: published", bs_replan_reason_name(why));
    return 1;
}

/* The world model's movers as the robot needs them: each live track at its
 * last sighting (the robot extrapolates and widens it with age), from
 * alerts only; patrol regions and merging are the planner's business. */
static void publish_tracks(bs_node *n, int64_t now_us)
{
    gadpp_track_t t[BS_WORLD_MAX_TRACKS];   /* 20 KB: less than decide_and_plan's obstacles */
    double d2[BS_WORLD_MAX_TRACKS];
    gadpp_tracks_t msg;
    int k = 0;

    for (int i = 0; i < BS_WORLD_MAX_TRACKS; i++) {
        const bs_track *s = &n->world.tracks[i];
        if (!s->used)
            continue;
        memset(&t[k], 0, sizeof t[k]);
        t[k].id = (int32_t)s->uid;
        t[k].x = s->shape.x;
        t[k].y = s->shape.y;
        t[k].vx = s->vx;
        t[k].vy = s->vy;
        t[k].radius = s->shape.radius;
        t[k].pos_sigma = BS_TRACK_POS_SIGMA;
        t[k].vel_sigma = BS_TRACK_VEL_SIGMA;
        t[k].utime = s->last_seen_us;
        d2[k] = n->have_robot ? (s->shape.x - n->robot.x) * (s->shape.x - n->robot.x) +
                                    (s->shape.y - n->robot.y) * (s->shape.y - n->robot.y)
                              : 0.0;
        k++;
    }
    /* More than the robot keeps: the nearest to it first (selection). */
    if (k > BS_TRACKS_MAX_SENT) {
        for (int i = 0; i < BS_TRACKS_MAX_SENT; i++) {
            int best = i;
            for (int j = i + 1; j < k; j++)
                if (d2[j] < d2[best])
                    best = j;
            if (best != i) {
                gadpp_track_t tt = t[i];
                double dd = d2[i];
                t[i] = t[best];
                d2[i] = d2[best];
                t[best] = tt;
                d2[best] = dd;
            }
        }
        k = BS_TRACKS_MAX_SENT;
    }
    memset(&msg, 0, sizeof msg);
    msg.hdr.version = GADPP_HEADER_T_VERSION;
    msg.hdr.sender = GADPP_SENDER_BASESTATION;
    msg.hdr.utime = now_us;
    msg.hdr.boot_id = n->boot_id;
    msg.hdr.seq = n->seq + 1; /* one seq per sender, paths and tracks alike */
    msg.n_tracks = (int16_t)k;
    msg.tracks = t;
    if (n->publish_tracks(n->publish_tracks_ctx, &msg) != 0) {
        n->stats.publish_errors++;
        return;
    }
    n->seq++;
    n->stats.tracks_published++;
    n->tracks_last_us = now_us;
    n->tracks_generation = n->world.generation;
    n->tracks_sent_once = 1;
}

static void maybe_publish_tracks(bs_node *n, int64_t now_us)
{
    double since;
    if (!n->publish_tracks)
        return;
    if (n->clock)
        now_us = gadpp_simclock_now_us(n->clock);
    since = (double)(now_us - n->tracks_last_us) / 1e6;
    if (!n->tracks_sent_once || since >= BS_TRACKS_PERIOD_S ||
        (n->world.generation != n->tracks_generation && since >= BS_TRACKS_MIN_S))
        publish_tracks(n, now_us);
}

/* The plan in use is vouched for only while the robot is heard: without
 * its pose the station cannot replan, so it falls silent and the robot's
 * path goes stale (it holds) rather than driving on a plan nobody checks. */
int bs_node_step(bs_node *n, int64_t now_us)
{
    double period = n->cfg.refresh_s == 0 ? BS_PATH_REFRESH_S : n->cfg.refresh_s;
    int planned = decide_and_plan(n, now_us);
    /* After the decision, which expired what had no news. */
    maybe_publish_tracks(n, now_us);
    if (planned)
        return 1;
    if (period < 0 || !n->have_path || !n->have_robot ||
        n->robot.status == GADPP_ROBOT_STATE_T_STATUS_ARRIVED ||
        n->robot.status == GADPP_ROBOT_STATE_T_STATUS_STOPPED ||
        (double)(now_us - n->robot_rx_us) > BS_ROBOT_STALE_S * 1e6)
        return 0;
    if (n->clock)
        now_us = gadpp_simclock_now_us(n->clock);
    if ((double)(now_us - n->last_publish_us) >= period * 1e6)
        publish_plan(n, &n->cur, now_us, 1);
    return 0;
}

/* ---- summary ----------------------------------------------------------- */

static void write_dist(FILE *f, const char *name, const double *v, int n, int last)
{
    double s[BS_NODE_MAX_SAMPLES], sum = 0;
    memcpy(s, v, sizeof s[0] * (size_t)n);
    gadpp_stats_sort(s, n);
    for (int i = 0; i < n; i++)
        sum += s[i];
    if (n == 0) {
        fprintf(f, "  \"%s\": {\"n\": 0}%s\n", name, last ? "" : ",");
        return;
    }
    /* Nearest-rank percentiles (gadpp_host/stats.h): a value that was actually measured. */
    fprintf(f,
            "  \"%s\": {\"n\": %d, \"median\": %.3f, \"p95\": %.3f, \"max\": %.3f, \"mean\": %.3f}%s\n",
            name, n, gadpp_stats_median(s, n), gadpp_stats_rank(s, n, 0.95), s[n - 1], sum / n,
            last ? "" : ",");
}

int bs_node_write_summary(const bs_node *n, FILE *f)
{
    const bs_stats *s = &n->stats;
    fprintf(f, "{\n");
    /* first, so that no reader can miss a run that trusted anyone */
    fprintf(f, "  \"authenticated\": %s,\n", n->cfg.keys ? "true" : "false");
    fprintf(f, "  \"replans\": %ld,\n  \"published\": %ld,\n  \"refreshed\": %ld,\n",
            s->planner_runs, s->published, s->refreshed);
    fprintf(f, "  \"tracks_published\": %ld,\n", s->tracks_published);
    fprintf(f, "  \"rejected_hysteresis\": %ld,\n  \"plan_failed\": %ld,\n", s->rejected_hysteresis,
            s->plan_failed);
    fprintf(f, "  \"latency_outlived\": %ld,\n", s->latency_outlived);
    fprintf(f, "  \"alert_span_s\": %.3f,\n", (double)(s->alert_last_us - s->alert_first_us) / 1e6);
    fprintf(f, "  \"exact_rejected_attempts\": %ld,\n  \"publish_errors\": %ld,\n", s->exact_rejected,
            s->publish_errors);
    fprintf(f, "  \"robot_stale_steps\": %ld,\n  \"heading_free_plans\": %ld,\n",
            s->robot_stale_steps, n->planner.n_heading_free);
    fprintf(f, "  \"last_plan_id\": %lld,\n", (long long)n->cur_plan_id);
    fprintf(f, "  \"reasons\": {");
    for (int r = 1; r < BS_REPLAN_REASON_COUNT; r++)
        fprintf(f, "%s\"%s\": %ld", r > 1 ? ", " : "", bs_replan_reason_name((bs_replan_reason)r),
                n->replan.n_reason[r]);
    fprintf(f, "},\n  \"throttled\": %ld,\n", n->replan.n_throttled);
    fprintf(f, "  \"messages\": {\"accepted\": %ld, \"alerts\": %ld, \"robot_states\": %ld, "
               "\"heartbeats\": %ld, \"dropped\": %ld, \"dropped_by\": {",
            n->msgs.accepted, s->alerts_applied, s->robot_states, s->heartbeats,
            bs_msgs_total_dropped(&n->msgs));
    for (int r = 1; r < BS_DROP_COUNT; r++)
        fprintf(f, "%s\"%s\": %ld", r > 1 ? ", " : "", bs_drop_name((bs_drop_reason)r),
                n->msgs.dropped[r]);
    fprintf(f, "}},\n");
    fprintf(f, "  \"world\": {\"tracks\": %d, \"expired\": %ld, \"stale_term\": %ld, \"full\": %ld},\n",
            bs_world_track_count(&n->world), n->world.n_expired, n->world.n_stale_term,
            n->world.n_dropped_full);
    write_dist(f, "plan_ms", s->plan_ms, s->n_plan, 0);
    write_dist(f, "latency_ms", s->latency_ms, s->n_latency, 0);
    write_dist(f, "latency_recv_ms", s->latency_recv_ms, s->n_latency, !n->planner.m4);
    if (n->planner.m4) {
        /* The planner on the emulated M4F (bs_m4link.h). */
        bs_m4link_write_summary(n->planner.m4, f);
        fprintf(f, "\n");
    }
    fprintf(f, "}\n");
    return ferror(f) ? -1 : 0;
}
