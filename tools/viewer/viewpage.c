/*
 * viewpage.c - writing the replay viewer's page (viewpage.h).
 */
#include "viewpage.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* The template's two halves, generated from tools/viewer/page.html by the
 * make fragment: NULL-terminated lists of lines (newline not included). */
extern const char *const vw_page_head[];
extern const char *const vw_page_tail[];

void vw_json_string(FILE *f, const char *s)
{
    if (!s) {
        fputs("null", f);
        return;
    }
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        case '<': fputs("\\u003c", f); break;
        case '>': fputs("\\u003e", f); break;
        case '&': fputs("\\u0026", f); break;
        default:
            if (*p < 0x20)
                fprintf(f, "\\u%04x", *p);
            else
                fputc(*p, f);
        }
    }
    fputc('"', f);
}

/* A number with at most `dec` decimals and no trailing zeros; JSON has no
 * NaN, and the reader never lets one through, but a page must not break on
 * one: null. */
static void num(FILE *f, double v, int dec)
{
    char b[64];
    int n;
    if (!isfinite(v)) {
        fputs("null", f);
        return;
    }
    n = snprintf(b, sizeof b, "%.*f", dec, v);
    if (n <= 0 || n >= (int)sizeof b) {
        fprintf(f, "%.6g", v);
        return;
    }
    if (strchr(b, '.')) {
        while (n > 0 && b[n - 1] == '0')
            b[--n] = 0;
        if (n > 0 && b[n - 1] == '.')
            b[--n] = 0;
    }
    if (!strcmp(b, "-0"))
        strcpy(b, "0");
    fputs(b, f);
}

#define XY 2    /* metres to the centimetre */
#define TS 3    /* seconds to the millisecond */
#define ANG 3   /* radians to the milliradian */

static void write_map(FILE *f, const gadpp_scenario *s)
{
    const gadpp_map *m = &s->map;
    fputs("\"map\":{\"x0\":", f);
    num(f, m->origin_x, XY);
    fputs(",\"y0\":", f);
    num(f, m->origin_y, XY);
    fputs(",\"w\":", f);
    num(f, m->width, XY);
    fputs(",\"h\":", f);
    num(f, m->height, XY);
    fputs(",\"polygons\":[", f);
    for (int i = 0; i < m->n_polygons; i++) {
        fputs(i ? ",[" : "[", f);
        for (int k = 0; k < m->polygons[i].n; k++) {
            if (k)
                fputc(',', f);
            num(f, m->polygons[i].pts[k].x, XY);
            fputc(',', f);
            num(f, m->polygons[i].pts[k].y, XY);
        }
        fputc(']', f);
    }
    fputs("],\"circles\":[", f);
    for (int i = 0; i < m->n_circles; i++) {
        fputs(i ? ",[" : "[", f);
        num(f, m->circles[i].c.x, XY);
        fputc(',', f);
        num(f, m->circles[i].c.y, XY);
        fputc(',', f);
        num(f, m->circles[i].r, XY);
        fputc(']', f);
    }
    /* A grid map's blocked cells as runs along each row: [row, first, last]. */
    fputs("],\"cells\":[", f);
    if (m->grid && m->grid_w > 0 && m->grid_h > 0) {
        int first = 1;
        for (int r = 0; r < m->grid_h; r++)
            for (int c = 0; c < m->grid_w; c++) {
                int c1 = c;
                if (!m->grid[(size_t)r * (size_t)m->grid_w + (size_t)c])
                    continue;
                while (c1 + 1 < m->grid_w && m->grid[(size_t)r * (size_t)m->grid_w + (size_t)c1 + 1])
                    c1++;
                fprintf(f, "%s[%d,%d,%d]", first ? "" : ",", r, c, c1);
                first = 0;
                c = c1;
            }
    }
    fprintf(f, "],\"y_down\":%d},\n", m->y_down);
    fputs("\"start\":[", f);
    num(f, s->start.x, XY);
    fputc(',', f);
    num(f, s->start.y, XY);
    fputs("],\"goal\":[", f);
    num(f, s->goal.x, XY);
    fputc(',', f);
    num(f, s->goal.y, XY);
    fputs("],\"robot_radius\":", f);
    num(f, s->robot_radius, XY);
    fputs(",\"robot_speed\":", f);
    num(f, s->robot_speed, XY);
    fputs(",\"sense_range\":", f);
    num(f, s->sense_range, XY);
    fputs(",\"duration\":", f);
    num(f, s->duration, TS);
    fputs(",\n\"nodes\":[", f);
    for (int i = 0; i < s->n_nodes; i++) {
        fprintf(f, "%s[%d,", i ? "," : "", s->nodes[i].id);
        num(f, s->nodes[i].x, XY);
        fputc(',', f);
        num(f, s->nodes[i].y, XY);
        fprintf(f, ",%d]", s->nodes[i].cluster);
    }
    fputs("],\n", f);
}

static void write_poses(FILE *f, const vw_run *r)
{
    /* Columns, not one object per state: a run has thousands. */
    static const char *const col[] = {"t", "x", "y", "h", "v", "s", "p", "c"};
    fputs("\"poses\":{", f);
    for (int c = 0; c < 8; c++) {
        fprintf(f, "%s\"%s\":[", c ? ",\n" : "", col[c]);
        for (int i = 0; i < r->n_poses; i++) {
            const vw_pose *p = &r->poses[i];
            if (i)
                fputc(',', f);
            switch (c) {
            case 0: num(f, p->t, TS); break;
            case 1: num(f, p->x, XY); break;
            case 2: num(f, p->y, XY); break;
            case 3: num(f, p->heading, ANG); break;
            case 4: num(f, p->v, XY); break;
            case 5: fprintf(f, "%d", p->status); break;
            case 6: fprintf(f, "%lld", (long long)p->plan_id); break;
            default: fprintf(f, "%d", p->collisions); break;
            }
        }
        fputc(']', f);
    }
    fputs("},\n", f);
}

/* One body: [id, shape, x, y, radius, vx, vy, kind, pos_sigma, [vertices]]. */
static void write_body(FILE *f, const vw_body *b)
{
    fprintf(f, "[%d,%d,", b->id, b->shape);
    num(f, b->x, XY);
    fputc(',', f);
    num(f, b->y, XY);
    fputc(',', f);
    num(f, b->radius, XY);
    fputc(',', f);
    num(f, b->vx, XY);
    fputc(',', f);
    num(f, b->vy, XY);
    fprintf(f, ",%d,", b->kind);
    num(f, b->pos_sigma, XY);
    fputs(",[", f);
    for (int v = 0; v < 2 * b->n_vertices; v++) {
        if (v)
            fputc(',', f);
        num(f, b->vert[v], XY);
    }
    fputs("]]", f);
}

/* Frames: [t, sender, cluster, head_id, head_term, snapshot, [bodies]]. */
static void write_series(FILE *f, const char *name, const vw_series *s)
{
    fprintf(f, "\"%s\":[", name);
    for (int i = 0; i < s->n_frames; i++) {
        const vw_frame *fr = &s->frames[i];
        fputs(i ? ",\n[" : "[", f);
        num(f, fr->t, TS);
        fprintf(f, ",%ld,%d,%d,%lld,%d,[", (long)fr->sender, fr->cluster, fr->head_id,
                (long long)fr->head_term, fr->snapshot);
        for (int b = 0; b < fr->n; b++) {
            if (b)
                fputc(',', f);
            write_body(f, &s->bodies[fr->first + b]);
        }
        fputs("]]", f);
    }
    fputs("],\n", f);
}

static void write_rest(FILE *f, const vw_run *r)
{
    fputs("\"beats\":[", f);
    for (int i = 0; i < r->n_beats; i++) {
        const vw_beat *b = &r->beats[i];
        fputs(i ? ",[" : "[", f);
        num(f, b->t, TS);
        fprintf(f, ",%d,%d,%d,%d,", b->node, b->cluster, b->role, b->head_id);
        num(f, b->x, XY);
        fputc(',', f);
        num(f, b->y, XY);
        fprintf(f, ",%lld]", (long long)b->head_term);
    }
    /* Plans: [t, plan_id, plan_ms, length, reaction_s, sends, [x0, y0, ...]]. */
    fputs("],\n\"plans\":[", f);
    for (int i = 0; i < r->n_plans; i++) {
        const vw_plan *p = &r->plans[i];
        fputs(i ? ",\n[" : "[", f);
        num(f, p->t, TS);
        fprintf(f, ",%lld,", (long long)p->plan_id);
        num(f, p->plan_ms, 3);
        fputc(',', f);
        num(f, p->length, XY);
        fputc(',', f);
        num(f, p->reaction_s, TS);
        fprintf(f, ",%d,[", p->n_sends);
        for (int k = 0; k < p->n_points; k++) {
            if (k)
                fputc(',', f);
            num(f, p->px[k], XY);
            fputc(',', f);
            num(f, p->py[k], XY);
        }
        fputs("]]", f);
    }
    /* Scans: [t, x, y, heading, angle_min, angle_step, range_max, [ranges]]. */
    fputs("],\n\"scans\":[", f);
    for (int i = 0; i < r->n_scans; i++) {
        const vw_scan *s = &r->scans[i];
        fputs(i ? ",\n[" : "[", f);
        num(f, s->t, TS);
        fputc(',', f);
        num(f, s->x, XY);
        fputc(',', f);
        num(f, s->y, XY);
        fputc(',', f);
        num(f, s->heading, ANG);
        fputc(',', f);
        num(f, s->angle_min, 5);
        fputc(',', f);
        num(f, s->angle_step, 6);
        fputc(',', f);
        num(f, s->range_max, XY);
        fputs(",[", f);
        for (int k = 0; k < s->n; k++) {
            if (k)
                fputc(',', f);
            num(f, s->ranges[k], XY);
        }
        fputs("]]", f);
    }
    fputs("],\n", f);
}

static void write_health(FILE *f, const vw_run *r)
{
    int first = 1;
    fprintf(f, "\"events\":%ld,\"other\":%ld,\"bad\":%ld,\"bad_by_type\":{", r->n_events,
            r->n_other, r->n_bad);
    for (int i = 0; i < GADPP_MSG_N_TYPES; i++)
        if (r->n_bad_type[i]) {
            fprintf(f, "%s\"%s\":%ld", first ? "" : ",", gadpp_msg_type_name((gadpp_msg_type)i),
                    r->n_bad_type[i]);
            first = 0;
        }
    fputs("},\"first_bad\":", f);
    vw_json_string(f, r->first_bad);
    fprintf(f, ",\n\"log_damaged\":%d,\"bytes_skipped\":%ld,\"log_problem\":", r->log_damaged,
            r->bytes_skipped);
    vw_json_string(f, r->log_problem);
    fputs(",\n", f);
}

static int write_lines(FILE *f, const char *const *lines)
{
    for (int i = 0; lines[i]; i++)
        if (fputs(lines[i], f) < 0 || fputc('\n', f) < 0)
            return -1;
    return 0;
}

int vw_page_write(FILE *f, const vw_page_input *in, char *err, size_t errlen)
{
    const vw_run *r = in ? in->run : NULL;
    if (!r || !f) {
        snprintf(err, errlen, "no run to write");
        return -1;
    }
    errno = 0;
    if (write_lines(f, vw_page_head) < 0)
        goto werr;
    fputs("window.GADPP_RUN = {\"format\":1,\n\"title\":", f);
    vw_json_string(f, in->title ? in->title : "GADPP run");
    fputs(",\"log_path\":", f);
    vw_json_string(f, in->log_path);
    fputs(",\n", f);
    if (in->scn)
        write_map(f, in->scn);
    write_poses(f, r);
    write_series(f, "truth", &r->truth);
    write_series(f, "alerts", &r->alerts);
    write_series(f, "tracks", &r->tracks);
    write_series(f, "robot_tracks", &r->robot_tracks);
    write_rest(f, r);
    write_health(f, r);
    fputs("\"summary_text\":", f);
    vw_json_string(f, in->summary_json);
    fputs(",\"summary_problem\":", f);
    vw_json_string(f, in->summary_problem && in->summary_problem[0] ? in->summary_problem : NULL);
    fputs("};\n", f);
    if (write_lines(f, vw_page_tail) < 0 || ferror(f))
        goto werr;
    return 0;
werr:
    snprintf(err, errlen, "write error: %s", errno ? strerror(errno) : "unknown");
    return -1;
}
