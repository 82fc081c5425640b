/*
 * runsvg.c - drawing a run (see runsvg.h).
 */
#include "runsvg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp_host/svg.h>

#include "gadpp_robot_state_t.h"

/* Colour-blind safe, distinct from the paths' blue and the robot's purple. */
static const char *const cluster_colour[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                             "#66a61e", "#e6ab02", "#a6761d", "#666666",
                                             "#17becf"};
#define N_COLOURS ((int)(sizeof cluster_colour / sizeof cluster_colour[0]))

static const char *colour_of(int cluster)
{
    return cluster_colour[(cluster < 0 ? -cluster : cluster) % N_COLOURS];
}

static void draw_nodes(gadpp_svg *s, const gadpp_scenario *scn, const sv_run *r)
{
    char buf[32];
    int from_log = r->n_nodes > 0, n = from_log ? r->n_nodes : scn->n_nodes;
    /* Ranges as faint outlines only: the fields' ranges overlap by design,
     * and filled discs would grey out the paths. */
    for (int i = 0; i < n; i++) {
        double x = from_log ? r->nodes[i].x : scn->nodes[i].x;
        double y = from_log ? r->nodes[i].y : scn->nodes[i].y;
        int cl = from_log ? r->nodes[i].cluster : scn->nodes[i].cluster;
        gadpp_svg_style range = {NULL, NULL, 0.6, 0.22, 1};
        range.stroke = colour_of(cl);
        if (scn->sense_range > 0)
            gadpp_svg_circle(s, x, y, scn->sense_range, &range);
    }
    for (int i = 0; i < n; i++) {
        gadpp_map_point p;
        int cl = from_log ? r->nodes[i].cluster : scn->nodes[i].cluster;
        int id = from_log ? r->nodes[i].id : scn->nodes[i].id;
        int head = from_log && r->nodes[i].role == 1;
        p.x = from_log ? r->nodes[i].x : scn->nodes[i].x;
        p.y = from_log ? r->nodes[i].y : scn->nodes[i].y;
        if (head) {
            gadpp_svg_style ring = {NULL, NULL, 1.5, 1, 0};
            ring.stroke = colour_of(cl);
            gadpp_svg_circle(s, p.x, p.y, 0.9, &ring);
        }
        gadpp_svg_points(s, &p, 1, head ? 4.5 : 3.5, colour_of(cl));
        snprintf(buf, sizeof buf, " %d", id);
        gadpp_svg_label(s, p.x, p.y, buf, colour_of(cl), 9);
    }
}

static void draw_shape(gadpp_svg *s, const sv_track *k, double x, double y,
                       const gadpp_svg_style *st)
{
    if (k->shape == 1 && k->n_vertices >= 3) {
        gadpp_map_point v[16];
        for (int i = 0; i < k->n_vertices; i++) {
            v[i].x = x + k->vx[i];
            v[i].y = y + k->vy[i];
        }
        gadpp_svg_polygon(s, v, k->n_vertices, st);
    } else {
        gadpp_svg_circle(s, x, y, k->radius, st);
    }
}

static void draw_tracks(gadpp_svg *s, const sv_run *r)
{
    gadpp_svg_style line = {"#b2182b", NULL, 1.2, 0.7, 1};
    gadpp_svg_style ghost = {"#67001f", "#d6604d", 0.6, 0.12, 0};
    gadpp_svg_style last = {"#67001f", "#d6604d", 1, 0.55, 0};
    char buf[16];
    for (int i = 0; i < r->n_tracks; i++) {
        const sv_track *k = &r->tracks[i];
        gadpp_map_point *pts = malloc(sizeof *pts * (size_t)(k->n > 0 ? k->n : 1));
        int m = 0;
        double t_ghost = -INFINITY;
        if (!pts)
            return;
        /* A gap in the truth means the obstacle was hidden: the line breaks
         * there rather than jumping across. */
        for (int j = 0; j < k->n; j++) {
            if (m > 0 && k->t[j] - k->t[j - 1] > 1.0) {
                gadpp_svg_polyline(s, pts, m, &line);
                m = 0;
            }
            pts[m].x = k->x[j];
            pts[m].y = k->y[j];
            m++;
            if (k->t[j] - t_ghost >= 5.0) {
                draw_shape(s, k, k->x[j], k->y[j], &ghost);
                t_ghost = k->t[j];
            }
        }
        if (m > 1)
            gadpp_svg_polyline(s, pts, m, &line);
        if (k->n > 0) {
            draw_shape(s, k, k->x[k->n - 1], k->y[k->n - 1], &last);
            snprintf(buf, sizeof buf, "o%d", k->id);
            gadpp_svg_label(s, k->x[k->n - 1], k->y[k->n - 1], buf, "#67001f", 10);
        }
        free(pts);
    }
}

static void draw_paths(gadpp_svg *s, const sv_run *r)
{
    for (int i = 0; i < r->n_paths; i++) {
        const sv_path *p = &r->paths[i];
        int newest = i == r->n_paths - 1;
        gadpp_svg_style st = {"#2166ac", NULL, 1.4, 0.3, 1};
        gadpp_map_point *pts = malloc(sizeof *pts * (size_t)(p->n_pts > 0 ? p->n_pts : 1));
        if (!pts)
            return;
        for (int j = 0; j < p->n_pts; j++) {
            pts[j].x = p->px[j];
            pts[j].y = p->py[j];
        }
        /* Older plans fade out so the sequence of replans stays readable. */
        if (r->n_paths > 1)
            st.opacity = 0.2 + 0.55 * i / (r->n_paths - 1);
        if (newest) {
            st.width = 2;
            st.dashed = 0;
            st.opacity = 0.9;
        }
        gadpp_svg_polyline(s, pts, p->n_pts, &st);
        free(pts);
        if (newest && p->n_ctrl > 0) {
            gadpp_map_point *c = malloc(sizeof *c * (size_t)p->n_ctrl);
            if (!c)
                return;
            for (int j = 0; j < p->n_ctrl; j++) {
                c[j].x = p->cx[j];
                c[j].y = p->cy[j];
            }
            gadpp_svg_points(s, c, p->n_ctrl, 2, "#2166ac");
            free(c);
        }
    }
}

static void draw_robot(gadpp_svg *s, const sv_run *r)
{
    gadpp_svg_style st = {"#762a83", NULL, 2.6, 0.95, 0};
    gadpp_map_point *pts = malloc(sizeof *pts * (size_t)(r->n_poses > 0 ? r->n_poses : 1));
    if (!pts)
        return;
    for (int i = 0; i < r->n_poses; i++) {
        pts[i].x = r->poses[i].x;
        pts[i].y = r->poses[i].y;
    }
    if (r->n_poses > 1)
        gadpp_svg_polyline(s, pts, r->n_poses, &st);
    if (r->n_poses > 0)
        gadpp_svg_points(s, &pts[r->n_poses - 1], 1, 4, "#762a83");
    /* Where the robot's collision count went up: the first thing a reader
     * of a failed run looks for. */
    for (int i = 1; i < r->n_poses; i++)
        if (r->poses[i].collisions > r->poses[i - 1].collisions) {
            gadpp_svg_style ring = {"#d73027", NULL, 2.5, 1, 0};
            char buf[48];
            gadpp_svg_circle(s, pts[i].x, pts[i].y, 1.2, &ring);
            snprintf(buf, sizeof buf, "  collision t=%.1f s", r->poses[i].t);
            gadpp_svg_label(s, pts[i].x, pts[i].y, buf, "#d73027", 12);
        }
    /* Where the robot stood still on hold (safety stop or stale path) for
     * more than 3 s: a stuck run shows where and for how long. */
    for (int i = 0; i < r->n_poses;) {
        int j = i;
        if (r->poses[i].status != GADPP_ROBOT_STATE_T_STATUS_HOLDING) {
            i++;
            continue;
        }
        while (j + 1 < r->n_poses && r->poses[j + 1].status == GADPP_ROBOT_STATE_T_STATUS_HOLDING)
            j++;
        if (r->poses[j].t - r->poses[i].t > 3.0) {
            gadpp_svg_style ring = {"#e08214", NULL, 2, 1, 1};
            char buf[48];
            gadpp_svg_circle(s, pts[j].x, pts[j].y, 0.9, &ring);
            snprintf(buf, sizeof buf, "  held %.0f s from t=%.0f s", r->poses[j].t - r->poses[i].t,
                     r->poses[i].t);
            gadpp_svg_label(s, pts[j].x, pts[j].y - 1.5, buf, "#e08214", 11);
        }
        i = j + 1;
    }
    free(pts);
}

static void legend(gadpp_svg *s, const gadpp_scenario *scn, const sv_stats *st)
{
    const gadpp_map *m = &scn->map;
    double x = m->origin_x + 0.03 * m->width, y = m->origin_y + 0.97 * m->height;
    double dy = 0.035 * m->height;
    char buf[256];
    if (m->y_down) {
        y = m->origin_y + 0.04 * m->height;
        dy = -dy;
    }
    {
        /* A backing card: the legend sits in the field's corner, where it
         * would otherwise cross node labels and old paths. */
        gadpp_svg_style card = {"#999999", "#ffffff", 0.8, 0.85, 0};
        gadpp_map_point c[4];
        double top = y + 0.6 * dy, bottom = y - 3.4 * dy;
        c[0].x = x - 0.01 * m->width; c[0].y = top;
        c[1].x = x + 0.62 * m->width; c[1].y = top;
        c[2].x = c[1].x; c[2].y = bottom;
        c[3].x = c[0].x; c[3].y = bottom;
        gadpp_svg_polygon(s, c, 4, &card);
    }
    snprintf(buf, sizeof buf, "%s: %s, %d collision(s), %.1f s", scn->name,
             st->arrived ? "arrived" : "did not arrive", st->collisions, st->t_last - st->t_first);
    gadpp_svg_label(s, x, y, buf, "#000000", 13);
    snprintf(buf, sizeof buf, "%ld alerts, %d plans (%d followed), path %.1f m, driven %.1f m",
             st->alerts, st->plans, st->plans_followed, st->path_length_m, st->driven_m);
    gadpp_svg_label(s, x, y - dy, buf, "#000000", 11);
    gadpp_svg_label(s, x, y - 2 * dy, "driven", "#762a83", 11);
    gadpp_svg_label(s, x + 0.12 * m->width, y - 2 * dy, "paths (older fainter)", "#2166ac", 11);
    gadpp_svg_label(s, x + 0.42 * m->width, y - 2 * dy, "obstacles (truth)", "#b2182b", 11);
    gadpp_svg_label(s, x, y - 3 * dy, "sensor nodes by cluster, heads ringed", "#1b9e77", 11);
}

/* A run recorded without the deployment's keys says so across the top:
 * nothing in it was authenticated, and anyone may have steered the robot. */
static void insecure_banner(gadpp_svg *s, const gadpp_scenario *scn)
{
    const gadpp_map *m = &scn->map;
    double y = m->y_down ? m->origin_y + 0.96 * m->height : m->origin_y + 0.04 * m->height;
    gadpp_svg_label(s, m->origin_x + 0.03 * m->width, y,
                    "INSECURE: unauthenticated run (no keys), any sender was believed",
                    "#d7191c", 15);
}

/* A run whose safety rule was the oracle says so under the top edge: its
 * safety came from the world's truth, not from anything the robot sensed. */
static void oracle_banner(gadpp_svg *s, const gadpp_scenario *scn)
{
    const gadpp_map *m = &scn->map;
    double y = m->y_down ? m->origin_y + 0.92 * m->height : m->origin_y + 0.08 * m->height;
    gadpp_svg_label(s, m->origin_x + 0.03 * m->width, y,
                    "REFERENCE: safety oracle (the robot's safety rule read the world's true bodies)",
                    "#d7191c", 15);
}

int sv_draw_run(const char *path, const gadpp_scenario *scn, const sv_run *r, const sv_stats *st,
                double px_wide, char *err, size_t errlen)
{
    return sv_draw_run_safety(path, scn, r, st, NULL, px_wide, err, errlen);
}

int sv_draw_run_safety(const char *path, const gadpp_scenario *scn, const sv_run *r,
                       const sv_stats *st, const char *safety, double px_wide, char *err,
                       size_t errlen)
{
    gadpp_svg s;
    if (gadpp_svg_begin_map(&s, path, &scn->map, px_wide, err, errlen) != 0)
        return -1;
    gadpp_svg_map(&s, &scn->map);
    draw_nodes(&s, scn, r);
    draw_tracks(&s, r);
    draw_paths(&s, r);
    draw_robot(&s, r);
    legend(&s, scn, st);
    if (!r->keys)
        insecure_banner(&s, scn);
    if (safety && !strcmp(safety, "oracle"))
        oracle_banner(&s, scn);
    return gadpp_svg_end(&s, err, errlen);
}
