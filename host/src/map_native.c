/*
 * map_native.c - the native map format (maps/FORMAT.md) both ways: its
 * reader behind gadpp_map_parse / gadpp_map_load, and gadpp_map_save_native.
 */
#include <gadpp_host/map.h>
#include <gadpp_host/polygon.h>
#include "map_parse.h"
#include "text.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- reader ------------------------------------------------------------- */

static int add_circle(gadpp_map *m, int *cap, double x, double y, double r)
{
    if (m->n_circles == *cap) {
        int ncap = *cap ? *cap * 2 : 16;
        gadpp_map_circle *nc = realloc(m->circles, (size_t)ncap * sizeof *nc);
        if (!nc)
            return -1;
        m->circles = nc;
        *cap = ncap;
    }
    m->circles[m->n_circles].c.x = x;
    m->circles[m->n_circles].c.y = y;
    m->circles[m->n_circles].r = r;
    m->n_circles++;
    return 0;
}

static int parse_num(const gadpp_host_lines *L, int t, double *v, const char *name,
                     const char *what, char *err, size_t errlen)
{
    int rc = gadpp_host_parse_double(L->tok[t], v);
    if (rc == -2)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: \"%s\" is not finite", what, L->tok[t]);
    if (rc)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: \"%s\" is not a number", what, L->tok[t]);
    return 0;
}

static int need_args(const gadpp_host_lines *L, int n, const char *name, const char *usage,
                     char *err, size_t errlen)
{
    if (L->ntok - 1 != n)
        return gadpp_host_err(err, errlen, name, L->lineno, "expected `%s`, found %d value%s after %s",
                              usage, L->ntok - 1, L->ntok == 2 ? "" : "s", L->tok[0]);
    return 0;
}

int gadpp_host_map_parse_native(const char *name, const char *buf, size_t len, gadpp_map *m,
                                char *err, size_t errlen)
{
    gadpp_host_lines L;
    int rc, header = 0, have_size = 0, have_name = 0, have_res = 0, have_origin = 0, have_ydown = 0;
    int start_line = 0, goal_line = 0;
    int pcap = 0, ccap = 0, ptcap = 0;
    gadpp_map_point *pts = NULL;

    gadpp_host_lines_init(&L, buf, len, 1);
    m->format = GADPP_MAP_NATIVE;
    m->resolution = 0.1;
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        const char *k;
        if (L.ntok == 0)
            continue;
        k = L.tok[0];
        if (!header) {
            long ver;
            if (strcmp(k, "gadpp-map") != 0 || L.ntok != 2) {
                gadpp_host_err(err, errlen, name, L.lineno, "expected the header `gadpp-map 1`");
                goto fail;
            }
            if (gadpp_host_parse_int(L.tok[1], 0, 1000000, &ver) || ver != 1) {
                gadpp_host_err(err, errlen, name, L.lineno, "unsupported format version \"%s\" (this reader knows 1)", L.tok[1]);
                goto fail;
            }
            header = 1;
            continue;
        }
        if (!strcmp(k, "name")) {
            size_t n;
            if (have_name) {
                gadpp_host_err(err, errlen, name, L.lineno, "duplicate `name` line");
                goto fail;
            }
            if (L.ntok != 2) {
                gadpp_host_err(err, errlen, name, L.lineno, "expected `name WORD` (one word, no spaces)");
                goto fail;
            }
            n = strlen(L.tok[1]);
            if (n >= sizeof m->name) {
                gadpp_host_err(err, errlen, name, L.lineno, "name longer than %d characters", (int)sizeof m->name - 1);
                goto fail;
            }
            memcpy(m->name, L.tok[1], n + 1);
            have_name = 1;
        } else if (!strcmp(k, "size")) {
            if (have_size) {
                gadpp_host_err(err, errlen, name, L.lineno, "duplicate `size` line");
                goto fail;
            }
            if (need_args(&L, 2, name, "size WIDTH HEIGHT", err, errlen) ||
                parse_num(&L, 1, &m->width, name, "size", err, errlen) ||
                parse_num(&L, 2, &m->height, name, "size", err, errlen))
                goto fail;
            if (!(m->width > 0) || !(m->height > 0) || m->width > MAP_MAX_EXTENT || m->height > MAP_MAX_EXTENT) {
                gadpp_host_err(err, errlen, name, L.lineno, "size %g x %g: width and height must be in (0, %g]",
                               m->width, m->height, MAP_MAX_EXTENT);
                goto fail;
            }
            have_size = L.lineno;
        } else if (!strcmp(k, "origin")) {
            gadpp_map_point o;
            if (have_origin) {
                gadpp_host_err(err, errlen, name, L.lineno, "duplicate `origin` line");
                goto fail;
            }
            if (need_args(&L, 2, name, "origin X Y", err, errlen) ||
                gadpp_host_map_points(&L, 1, &o, 1, name, "origin", err, errlen))
                goto fail;
            m->origin_x = o.x;
            m->origin_y = o.y;
            have_origin = 1;
        } else if (!strcmp(k, "resolution")) {
            if (have_res) {
                gadpp_host_err(err, errlen, name, L.lineno, "duplicate `resolution` line");
                goto fail;
            }
            if (need_args(&L, 1, name, "resolution METRES", err, errlen) ||
                parse_num(&L, 1, &m->resolution, name, "resolution", err, errlen))
                goto fail;
            if (!(m->resolution > 0)) {
                gadpp_host_err(err, errlen, name, L.lineno, "resolution %g must be positive", m->resolution);
                goto fail;
            }
            have_res = 1;
        } else if (!strcmp(k, "y_down")) {
            long v;
            if (have_ydown) {
                gadpp_host_err(err, errlen, name, L.lineno, "duplicate `y_down` line");
                goto fail;
            }
            if (need_args(&L, 1, name, "y_down 0|1", err, errlen))
                goto fail;
            if (gadpp_host_parse_int(L.tok[1], 0, 1, &v)) {
                gadpp_host_err(err, errlen, name, L.lineno, "y_down \"%s\": expected 0 or 1", L.tok[1]);
                goto fail;
            }
            m->y_down = (int)v;
            have_ydown = 1;
        } else if (!strcmp(k, "start") || !strcmp(k, "goal")) {
            int is_start = k[0] == 's';
            gadpp_map_point p;
            if (is_start ? m->has_start : m->has_goal) {
                gadpp_host_err(err, errlen, name, L.lineno, "duplicate `%s` line", k);
                goto fail;
            }
            if (need_args(&L, 2, name, is_start ? "start X Y" : "goal X Y", err, errlen) ||
                gadpp_host_map_points(&L, 1, &p, 1, name, k, err, errlen))
                goto fail;
            if (is_start) {
                m->start = p;
                m->has_start = 1;
                start_line = L.lineno;
            } else {
                m->goal = p;
                m->has_goal = 1;
                goal_line = L.lineno;
            }
        } else if (!strcmp(k, "circle")) {
            gadpp_map_point c;
            double r;
            if (need_args(&L, 3, name, "circle X Y RADIUS", err, errlen) ||
                gadpp_host_map_points(&L, 1, &c, 1, name, "circle", err, errlen) ||
                parse_num(&L, 3, &r, name, "circle radius", err, errlen))
                goto fail;
            if (!(r > 0)) {
                gadpp_host_err(err, errlen, name, L.lineno, "circle radius %g must be positive", r);
                goto fail;
            }
            if (add_circle(m, &ccap, c.x, c.y, r)) {
                gadpp_host_err(err, errlen, name, L.lineno, "out of memory");
                goto fail;
            }
        } else if (!strcmp(k, "rect")) {
            gadpp_map_point q[2], r4[4];
            if (need_args(&L, 4, name, "rect X0 Y0 X1 Y1", err, errlen) ||
                gadpp_host_map_points(&L, 1, q, 2, name, "rect", err, errlen))
                goto fail;
            if (!(q[1].x > q[0].x) || !(q[1].y > q[0].y)) {
                gadpp_host_err(err, errlen, name, L.lineno,
                               "rect (%g,%g)-(%g,%g): needs X0 < X1 and Y0 < Y1", q[0].x, q[0].y, q[1].x, q[1].y);
                goto fail;
            }
            r4[0] = q[0];
            r4[1].x = q[1].x; r4[1].y = q[0].y;
            r4[2] = q[1];
            r4[3].x = q[0].x; r4[3].y = q[1].y;
            if (gadpp_host_map_add_polygon(m, &pcap, r4, 4)) {
                gadpp_host_err(err, errlen, name, L.lineno, "out of memory");
                goto fail;
            }
        } else if (!strcmp(k, "polygon")) {
            gadpp_polygon_where where;
            int nv = (L.ntok - 1) / 2, i;
            if ((L.ntok - 1) % 2) {
                gadpp_host_err(err, errlen, name, L.lineno, "polygon: odd number of coordinates (%d); expected X Y pairs",
                               L.ntok - 1);
                goto fail;
            }
            if (nv < 3) {
                gadpp_host_err(err, errlen, name, L.lineno, "polygon with %d vertices; a polygon needs at least 3", nv);
                goto fail;
            }
            if (nv > ptcap) {
                gadpp_map_point *np = realloc(pts, (size_t)nv * sizeof *np);
                if (!np) {
                    gadpp_host_err(err, errlen, name, L.lineno, "out of memory");
                    goto fail;
                }
                pts = np;
                ptcap = nv;
            }
            if (gadpp_host_map_points(&L, 1, pts, nv, name, "polygon", err, errlen))
                goto fail;
            for (i = 0; i < nv; i++) {
                const gadpp_map_point *a = &pts[i], *b = &pts[(i + 1) % nv];
                if (a->x == b->x && a->y == b->y) {
                    gadpp_host_err(err, errlen, name, L.lineno, "polygon: vertex %d repeats vertex %d at (%g,%g)",
                                   (i + 1) % nv + 1, i + 1, a->x, a->y);
                    goto fail;
                }
            }
            if (!gadpp_polygon_check(pts, nv, &where)) {
                /* Ear clipping (base station, robot) needs a simple polygon
                 * (checked before the area: a bow tie's lobes cancel out);
                 * the edges are named by their vertices, counted from 1. */
                if (where.edge_b >= 0)
                    gadpp_host_err(err, errlen, name, L.lineno,
                                   "polygon is not simple: %s (vertices %d-%d and %d-%d)",
                                   gadpp_polygon_fault_str(where.fault), where.edge_a + 1,
                                   (where.edge_a + 1) % nv + 1, where.edge_b + 1, (where.edge_b + 1) % nv + 1);
                else
                    gadpp_host_err(err, errlen, name, L.lineno, "polygon is not simple: %s (vertex %d)",
                                   gadpp_polygon_fault_str(where.fault), where.edge_a + 1);
                goto fail;
            }
            if (fabs(gadpp_polygon_area2(pts, nv)) < 1e-12) {
                gadpp_host_err(err, errlen, name, L.lineno, "polygon has zero area (collinear vertices)");
                goto fail;
            }
            if (gadpp_host_map_add_polygon(m, &pcap, pts, nv)) {
                gadpp_host_err(err, errlen, name, L.lineno, "out of memory");
                goto fail;
            }
        } else {
            gadpp_host_err(err, errlen, name, L.lineno, "unknown keyword \"%s\"", k);
            goto fail;
        }
    }
    if (rc < 0) {
        gadpp_host_lines_error(rc, &L, name, err, errlen);
        goto fail;
    }
    if (!header) {
        gadpp_host_err(err, errlen, name, L.lineno > 0 ? L.lineno : 1, "empty file: expected the header `gadpp-map 1`");
        goto fail;
    }
    if (!have_name) {
        gadpp_host_err(err, errlen, name, L.lineno, "missing `name` line");
        goto fail;
    }
    if (!have_size) {
        gadpp_host_err(err, errlen, name, L.lineno, "missing `size WIDTH HEIGHT` line");
        goto fail;
    }
    if (m->has_start && (m->start.x < m->origin_x || m->start.x > m->origin_x + m->width ||
                         m->start.y < m->origin_y || m->start.y > m->origin_y + m->height)) {
        gadpp_host_err(err, errlen, name, start_line, "start (%g,%g) lies outside the map [%g,%g]x[%g,%g]",
                       m->start.x, m->start.y, m->origin_x, m->origin_x + m->width, m->origin_y,
                       m->origin_y + m->height);
        goto fail;
    }
    if (m->has_goal && (m->goal.x < m->origin_x || m->goal.x > m->origin_x + m->width ||
                        m->goal.y < m->origin_y || m->goal.y > m->origin_y + m->height)) {
        gadpp_host_err(err, errlen, name, goal_line, "goal (%g,%g) lies outside the map [%g,%g]x[%g,%g]",
                       m->goal.x, m->goal.y, m->origin_x, m->origin_x + m->width, m->origin_y,
                       m->origin_y + m->height);
        goto fail;
    }
    free(pts);
    gadpp_host_lines_free(&L);
    return 0;
fail:
    free(pts);
    gadpp_host_lines_free(&L);
    return -1;
}

/* ---- writer ------------------------------------------------------------- */

/* Shortest of %.15g / %.17g that reads back as the same double, so that
 * 0.1 is written as 0.1 and every value still round-trips. */
static void put_num(FILE *fp, const char *sep, double v)
{
    char b[40];
    snprintf(b, sizeof b, "%.15g", v);
    if (strtod(b, NULL) != v)
        snprintf(b, sizeof b, "%.17g", v);
    fputs(sep, fp);
    fputs(b, fp);
}

struct rect_out {
    FILE *fp;
    double ox, oy;
};

static void write_rect(void *ctx, int c0, int r0, int c1, int r1)
{
    const struct rect_out *ro = ctx;
    fputs("rect", ro->fp);
    put_num(ro->fp, " ", ro->ox + c0);
    put_num(ro->fp, " ", ro->oy + r0);
    put_num(ro->fp, " ", ro->ox + c1 + 1);
    put_num(ro->fp, " ", ro->oy + r1 + 1);
    fputc('\n', ro->fp);
}

int gadpp_map_save_native(const gadpp_map *m, const char *path, char *err, size_t errlen)
{
    FILE *fp;
    int i, j, bad;
    char name[64];
    size_t k;

    if (!m)
        return gadpp_host_err(err, errlen, path, 0, "no map to save");
    if (!(m->width > 0) || !(m->height > 0) || !(m->resolution > 0))
        return gadpp_host_err(err, errlen, path, 0, "map has no valid size or resolution");
    /* The name is one token in the format: replace what would split it. */
    snprintf(name, sizeof name, "%s", m->name[0] ? m->name : "unnamed");
    for (k = 0; name[k]; k++)
        if (name[k] == ' ' || name[k] == '\t' || name[k] == '#' || name[k] == '\r')
            name[k] = '_';
    fp = fopen(path, "w");
    if (!fp)
        return gadpp_host_err(err, errlen, path, 0, "cannot write: %s", strerror(errno));
    fprintf(fp, "gadpp-map 1\n");
    fprintf(fp, "name %s\n", name);
    fputs("size", fp);
    put_num(fp, " ", m->width);
    put_num(fp, " ", m->height);
    fputs("\norigin", fp);
    put_num(fp, " ", m->origin_x);
    put_num(fp, " ", m->origin_y);
    fputs("\nresolution", fp);
    put_num(fp, " ", m->resolution);
    fputc('\n', fp);
    if (m->y_down)
        fprintf(fp, "y_down 1\n");
    if (m->has_start) {
        put_num(fp, "start ", m->start.x);
        put_num(fp, " ", m->start.y);
        fputc('\n', fp);
    }
    if (m->has_goal) {
        put_num(fp, "goal ", m->goal.x);
        put_num(fp, " ", m->goal.y);
        fputc('\n', fp);
    }
    for (i = 0; i < m->n_polygons; i++) {
        fprintf(fp, "polygon");
        for (j = 0; j < m->polygons[i].n; j++) {
            put_num(fp, " ", m->polygons[i].pts[j].x);
            put_num(fp, " ", m->polygons[i].pts[j].y);
        }
        fputc('\n', fp);
    }
    for (i = 0; i < m->n_circles; i++) {
        put_num(fp, "circle ", m->circles[i].c.x);
        put_num(fp, " ", m->circles[i].c.y);
        put_num(fp, " ", m->circles[i].r);
        fputc('\n', fp);
    }
    if (m->grid && m->grid_w > 0 && m->grid_h > 0) {
        /* A few rectangles per wall rather than one per cell. */
        struct rect_out ro;
        ro.fp = fp;
        ro.ox = m->origin_x;
        ro.oy = m->origin_y;
        if (gadpp_host_grid_rects(m->grid, m->grid_w, m->grid_h, write_rect, &ro)) {
            fclose(fp);
            return gadpp_host_err(err, errlen, path, 0, "out of memory");
        }
    }
    bad = ferror(fp);
    if (fclose(fp) != 0 || bad)
        return gadpp_host_err(err, errlen, path, 0, "write failed");
    return 0;
}
