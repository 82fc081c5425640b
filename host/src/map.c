/*
 * map.c - loaders for native, MovingAI and CTU .tri maps, MovingAI .scen
 * files, the native writer and rasterisation into a core field.
 *
 * Every loader parses a complete in-memory copy of the file, builds the map
 * in a local struct and hands it over only when the whole file was valid, so
 * a failure leaves the caller's struct empty and owning nothing.
 */
#include <gadpp_host/map.h>
#include <gadpp_host/polygon.h>
#include "map_ros.h"
#include "text.h"

#include <gadpp/error.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Extents beyond a kilometre, or grids beyond 2^15 cells a side, are typos
 * in a planning benchmark; a bound keeps the rasteriser's products in range. */
#define MAP_MAX_EXTENT 1.0e6
#define MAP_MAX_GRID_SIDE 32768
#define MAP_MAX_FIELD_CELLS (256L * 1024L * 1024L)

/* ---- growable arrays -------------------------------------------------- */

static int add_polygon(gadpp_map *m, int *cap, const gadpp_map_point *pts, int n)
{
    gadpp_map_polygon *p;
    if (m->n_polygons == *cap) {
        int ncap = *cap ? *cap * 2 : 16;
        gadpp_map_polygon *np = realloc(m->polygons, (size_t)ncap * sizeof *np);
        if (!np)
            return -1;
        m->polygons = np;
        *cap = ncap;
    }
    p = &m->polygons[m->n_polygons];
    p->pts = malloc((size_t)n * sizeof *p->pts);
    if (!p->pts)
        return -1;
    memcpy(p->pts, pts, (size_t)n * sizeof *pts);
    p->n = n;
    m->n_polygons++;
    return 0;
}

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

void gadpp_map_free(gadpp_map *m)
{
    int i;
    if (!m)
        return;
    for (i = 0; i < m->n_polygons; i++)
        free(m->polygons[i].pts);
    free(m->polygons);
    free(m->circles);
    free(m->grid);
    memset(m, 0, sizeof *m);
}

/* Parses tokens [first, first+2k) as k points. Returns 0, or -1 with the
 * message written for line `ln`. */
static int parse_points(const gadpp_host_lines *L, int first, gadpp_map_point *out, int k,
                        const char *name, const char *what, char *err, size_t errlen)
{
    int i;
    for (i = 0; i < 2 * k; i++) {
        double v;
        int rc = gadpp_host_parse_double(L->tok[first + i], &v);
        if (rc == -2)
            return gadpp_host_err(err, errlen, name, L->lineno, "%s: coordinate \"%s\" is not finite",
                                  what, L->tok[first + i]);
        if (rc)
            return gadpp_host_err(err, errlen, name, L->lineno, "%s: \"%s\" is not a number",
                                  what, L->tok[first + i]);
        if (fabs(v) > MAP_MAX_EXTENT)
            return gadpp_host_err(err, errlen, name, L->lineno, "%s: coordinate %g is beyond +-%g",
                                  what, v, MAP_MAX_EXTENT);
        if (i % 2 == 0)
            out[i / 2].x = v;
        else
            out[i / 2].y = v;
    }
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

static int lines_error(int rc, const gadpp_host_lines *L, const char *name, char *err, size_t errlen)
{
    if (rc == -2)
        return gadpp_host_err(err, errlen, name, L->lineno, "NUL byte in a text file (binary data?)");
    return gadpp_host_err(err, errlen, name, L->lineno, "out of memory");
}

/* ---- native format ---------------------------------------------------- */

static int parse_native(const char *name, const char *buf, size_t len, gadpp_map *m,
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
                parse_points(&L, 1, &o, 1, name, "origin", err, errlen))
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
                parse_points(&L, 1, &p, 1, name, k, err, errlen))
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
                parse_points(&L, 1, &c, 1, name, "circle", err, errlen) ||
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
                parse_points(&L, 1, q, 2, name, "rect", err, errlen))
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
            if (add_polygon(m, &pcap, r4, 4)) {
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
            if (parse_points(&L, 1, pts, nv, name, "polygon", err, errlen))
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
            if (add_polygon(m, &pcap, pts, nv)) {
                gadpp_host_err(err, errlen, name, L.lineno, "out of memory");
                goto fail;
            }
        } else {
            gadpp_host_err(err, errlen, name, L.lineno, "unknown keyword \"%s\"", k);
            goto fail;
        }
    }
    if (rc < 0) {
        lines_error(rc, &L, name, err, errlen);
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

/* ---- MovingAI --------------------------------------------------------- */

static int movingai_cell(char c, uint8_t *blocked)
{
    switch (c) {
    case '.': case 'G': case 'S':
        *blocked = 0;
        return 0;
    case '@': case 'O': case 'T': case 'W':
        *blocked = 1;
        return 0;
    default:
        return -1;
    }
}

static int parse_movingai(const char *name, const char *buf, size_t len, gadpp_map *m,
                          char *err, size_t errlen)
{
    gadpp_host_lines L;
    int rc, stage = 0;    /* 0 type, 1 height/width, 2 rows */
    long w = -1, h = -1;
    int row = 0;

    gadpp_host_lines_init(&L, buf, len, 0);
    m->format = GADPP_MAP_MOVINGAI;
    m->resolution = 1.0;
    m->y_down = 1;
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        if (stage < 2) {
            if (L.ntok == 0)
                continue;
            if (stage == 0) {
                if (strcmp(L.tok[0], "type") || L.ntok != 2) {
                    gadpp_host_err(err, errlen, name, L.lineno, "expected `type octile` as the first line");
                    goto fail;
                }
                if (strcmp(L.tok[1], "octile")) {
                    gadpp_host_err(err, errlen, name, L.lineno, "unsupported map type \"%s\" (expected octile)", L.tok[1]);
                    goto fail;
                }
                stage = 1;
                continue;
            }
            if (!strcmp(L.tok[0], "height") || !strcmp(L.tok[0], "width")) {
                long *dst = L.tok[0][0] == 'h' ? &h : &w;
                if (L.ntok != 2) {
                    gadpp_host_err(err, errlen, name, L.lineno, "expected `%s N`", L.tok[0]);
                    goto fail;
                }
                if (*dst >= 0) {
                    gadpp_host_err(err, errlen, name, L.lineno, "duplicate `%s` line", L.tok[0]);
                    goto fail;
                }
                rc = gadpp_host_parse_int(L.tok[1], -2147483647L, 2147483647L, dst);
                if (rc) {
                    gadpp_host_err(err, errlen, name, L.lineno, "%s \"%s\" is not an integer", L.tok[0], L.tok[1]);
                    goto fail;
                }
                if (*dst < 1 || *dst > MAP_MAX_GRID_SIDE) {
                    gadpp_host_err(err, errlen, name, L.lineno, "%s %ld must be in [1, %d]", L.tok[0], *dst,
                                   MAP_MAX_GRID_SIDE);
                    goto fail;
                }
            } else if (!strcmp(L.tok[0], "map") && L.ntok == 1) {
                if (w < 0 || h < 0) {
                    gadpp_host_err(err, errlen, name, L.lineno, "`map` before both `height` and `width` were given");
                    goto fail;
                }
                m->grid = calloc((size_t)w * (size_t)h, 1);
                if (!m->grid) {
                    gadpp_host_err(err, errlen, name, L.lineno, "out of memory for a %ld x %ld grid", w, h);
                    goto fail;
                }
                m->grid_w = (int)w;
                m->grid_h = (int)h;
                stage = 2;
            } else {
                gadpp_host_err(err, errlen, name, L.lineno, "unexpected \"%s\" in the header (expected height, width, map)",
                               L.tok[0]);
                goto fail;
            }
            continue;
        }
        /* Grid rows: raw text, one character per cell. */
        if (row >= h) {
            if (L.line_len == 0 || L.ntok == 0)
                continue;       /* trailing blank lines */
            gadpp_host_err(err, errlen, name, L.lineno, "more than %ld grid rows", h);
            goto fail;
        }
        if ((long)L.line_len != w) {
            gadpp_host_err(err, errlen, name, L.lineno, "grid row %d has %lu cells, expected %ld", row,
                           (unsigned long)L.line_len, w);
            goto fail;
        }
        {
            long c;
            for (c = 0; c < w; c++) {
                uint8_t b;
                if (movingai_cell(L.line[c], &b)) {
                    unsigned char ch = (unsigned char)L.line[c];
                    if (ch >= 32 && ch < 127)
                        gadpp_host_err(err, errlen, name, L.lineno, "grid row %d column %ld: unknown terrain '%c'",
                                       row, c, ch);
                    else
                        gadpp_host_err(err, errlen, name, L.lineno, "grid row %d column %ld: unknown terrain byte 0x%02x",
                                       row, c, ch);
                    goto fail;
                }
                m->grid[(size_t)row * (size_t)w + (size_t)c] = b;
            }
        }
        row++;
    }
    if (rc < 0) {
        lines_error(rc, &L, name, err, errlen);
        goto fail;
    }
    if (stage == 0) {
        gadpp_host_err(err, errlen, name, L.lineno > 0 ? L.lineno : 1, "empty file: expected `type octile`");
        goto fail;
    }
    if (stage == 1) {
        gadpp_host_err(err, errlen, name, L.lineno, "truncated header: no `map` line");
        goto fail;
    }
    if (row < h) {
        gadpp_host_err(err, errlen, name, L.lineno, "truncated grid: %d of %ld rows", row, h);
        goto fail;
    }
    m->width = (double)w;
    m->height = (double)h;
    gadpp_host_lines_free(&L);
    return 0;
fail:
    gadpp_host_lines_free(&L);
    return -1;
}

/* ---- CTU .tri --------------------------------------------------------- */

static int parse_tri(const char *name, const char *buf, size_t len, gadpp_map *m,
                     char *err, size_t errlen)
{
    gadpp_host_lines L;
    int rc, pcap = 0;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    gadpp_host_lines_init(&L, buf, len, 1);
    m->format = GADPP_MAP_TRI;
    /* The file is in centimetres: suggest the 0.1 m cell of the native maps. */
    m->resolution = 10.0;
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        gadpp_map_point t[3];
        int i;
        if (L.ntok == 0)
            continue;
        if (L.ntok != 6) {
            gadpp_host_err(err, errlen, name, L.lineno, "expected a triangle `x1 y1 x2 y2 x3 y3`, found %d value%s",
                           L.ntok, L.ntok == 1 ? "" : "s");
            goto fail;
        }
        if (parse_points(&L, 0, t, 3, name, "triangle", err, errlen))
            goto fail;
        if (fabs(gadpp_polygon_area2(t, 3)) < 1e-12) {
            gadpp_host_err(err, errlen, name, L.lineno, "degenerate triangle (zero area)");
            goto fail;
        }
        if (add_polygon(m, &pcap, t, 3)) {
            gadpp_host_err(err, errlen, name, L.lineno, "out of memory");
            goto fail;
        }
        for (i = 0; i < 3; i++) {
            if (m->n_polygons == 1 && i == 0) {
                x0 = x1 = t[0].x;
                y0 = y1 = t[0].y;
            }
            x0 = fmin(x0, t[i].x);
            x1 = fmax(x1, t[i].x);
            y0 = fmin(y0, t[i].y);
            y1 = fmax(y1, t[i].y);
        }
    }
    if (rc < 0) {
        lines_error(rc, &L, name, err, errlen);
        goto fail;
    }
    if (m->n_polygons == 0) {
        gadpp_host_err(err, errlen, name, L.lineno > 0 ? L.lineno : 1, "no triangles: an empty .tri file has no extent");
        goto fail;
    }
    m->origin_x = x0;
    m->origin_y = y0;
    m->width = x1 - x0;
    m->height = y1 - y0;
    if (!(m->width > 0) || !(m->height > 0)) {
        gadpp_host_err(err, errlen, name, L.lineno, "triangles span no area");
        goto fail;
    }
    gadpp_host_lines_free(&L);
    return 0;
fail:
    gadpp_host_lines_free(&L);
    return -1;
}

int gadpp_map_parse(const char *name, const char *buf, size_t len, gadpp_map_format fmt,
                    gadpp_map *m, char *err, size_t errlen)
{
    gadpp_map tmp;
    int rc;

    if (!m)
        return gadpp_host_err(err, errlen, name, 0, "no map to fill");
    memset(m, 0, sizeof *m);
    if (!buf)
        return gadpp_host_err(err, errlen, name, 0, "no data");
    memset(&tmp, 0, sizeof tmp);
    switch (fmt) {
    case GADPP_MAP_NATIVE: rc = parse_native(name, buf, len, &tmp, err, errlen); break;
    case GADPP_MAP_MOVINGAI: rc = parse_movingai(name, buf, len, &tmp, err, errlen); break;
    case GADPP_MAP_TRI: rc = parse_tri(name, buf, len, &tmp, err, errlen); break;
    case GADPP_MAP_ROS:
        return gadpp_host_err(err, errlen, name, 0, "a ROS map is a YAML file naming an image: use gadpp_map_load");
    default: return gadpp_host_err(err, errlen, name, 0, "unknown map format %d", (int)fmt);
    }
    if (rc) {
        gadpp_map_free(&tmp);
        return -1;
    }
    if (!tmp.name[0])
        gadpp_host_basename_noext(name, tmp.name, sizeof tmp.name);
    *m = tmp;
    return 0;
}

/* The first word of the first non-blank, non-comment line tells a native map
 * from a MovingAI one: both use the .map extension. */
static int sniff_format(const char *buf, size_t len, gadpp_map_format *fmt)
{
    size_t i = 0;
    while (i < len) {
        while (i < len && (buf[i] == ' ' || buf[i] == '\t' || buf[i] == '\r' || buf[i] == '\n'))
            i++;
        if (i < len && buf[i] == '#') {
            while (i < len && buf[i] != '\n')
                i++;
            continue;
        }
        break;
    }
    if (len - i >= 9 && !memcmp(buf + i, "gadpp-map", 9)) {
        *fmt = GADPP_MAP_NATIVE;
        return 0;
    }
    if (len - i >= 4 && !memcmp(buf + i, "type", 4)) {
        *fmt = GADPP_MAP_MOVINGAI;
        return 0;
    }
    return -1;
}

int gadpp_map_load(const char *path, gadpp_map *m, char *err, size_t errlen)
{
    char *buf;
    size_t len;
    gadpp_map_format fmt;
    const char *ext;
    int rc;

    if (m)
        memset(m, 0, sizeof *m);
    if (!m)
        return gadpp_host_err(err, errlen, path ? path : "(null)", 0, "no map to fill");
    if (gadpp_host_read_file(path, &buf, &len, err, errlen))
        return -1;
    ext = gadpp_host_ext(path);
    if (!strcasecmp(ext, "yaml") || !strcasecmp(ext, "yml")) {
        free(buf);
        return gadpp_host_map_load_ros(path, m, err, errlen);
    }
    if (!strcasecmp(ext, "tri")) {
        fmt = GADPP_MAP_TRI;
    } else if (sniff_format(buf, len, &fmt)) {
        if (len == 0)
            rc = gadpp_host_err(err, errlen, path, 1, "empty file");
        else
            rc = gadpp_host_err(err, errlen, path, 1,
                                "not a map: expected `gadpp-map 1` (native) or `type octile` (MovingAI)");
        free(buf);
        return rc;
    }
    rc = gadpp_map_parse(path, buf, len, fmt, m, err, errlen);
    free(buf);
    return rc;
}

/* ---- native writer ---------------------------------------------------- */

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

/* ---- rasterisation ---------------------------------------------------- */

int gadpp_map_to_field(const gadpp_map *m, double resolution, gadpp_field *f,
                       char *err, size_t errlen)
{
    const char *name;
    double res, fw, fh;
    long w, h;
    uint8_t *cells = NULL;
    gadpp_vec2 origin, *pts = NULL;
    int i, ptcap = 0, rc;

    if (f)
        memset(f, 0, sizeof *f);
    if (!m || !f)
        return gadpp_host_err(err, errlen, "map", 0, "no map or no field");
    name = m->name[0] ? m->name : "map";
    res = resolution > 0 ? resolution : m->resolution;
    if (!(res > 0) || !isfinite(res))
        return gadpp_host_err(err, errlen, name, 0, "resolution %g must be positive", res);
    if (!(m->width > 0) || !(m->height > 0))
        return gadpp_host_err(err, errlen, name, 0, "map has no extent");
    /* Round the cell count up so the field covers the whole map, but let a
     * size that is a whole multiple of the cell (10 m / 0.1 m) stay exact
     * despite the binary fraction. */
    fw = ceil(m->width / res - 1e-9);
    fh = ceil(m->height / res - 1e-9);
    if (fw < 1)
        fw = 1;
    if (fh < 1)
        fh = 1;
    if (fw * fh > (double)MAP_MAX_FIELD_CELLS || fw > 2147483647.0 || fh > 2147483647.0)
        return gadpp_host_err(err, errlen, name, 0, "%.0f x %.0f cells at resolution %g is too large (limit %ld cells)",
                              fw, fh, res, MAP_MAX_FIELD_CELLS);
    w = (long)fw;
    h = (long)fh;
    cells = calloc((size_t)w * (size_t)h, 1);
    if (!cells)
        return gadpp_host_err(err, errlen, name, 0, "out of memory for %ld x %ld cells", w, h);
    origin.x = (gadpp_real)m->origin_x;
    origin.y = (gadpp_real)m->origin_y;
    rc = gadpp_field_init(f, cells, (size_t)w * (size_t)h, (int)w, (int)h, (gadpp_real)res, origin);
    if (rc < 0) {
        free(cells);
        memset(f, 0, sizeof *f);
        return gadpp_host_err(err, errlen, name, 0, "field init failed: %s", gadpp_strerror(rc));
    }
    for (i = 0; i < m->n_polygons; i++) {
        const gadpp_map_polygon *p = &m->polygons[i];
        int j;
        if (p->n > ptcap) {
            gadpp_vec2 *np = realloc(pts, (size_t)p->n * sizeof *np);
            if (!np) {
                gadpp_host_err(err, errlen, name, 0, "out of memory");
                goto fail;
            }
            pts = np;
            ptcap = p->n;
        }
        for (j = 0; j < p->n; j++) {
            pts[j].x = (gadpp_real)p->pts[j].x;
            pts[j].y = (gadpp_real)p->pts[j].y;
        }
        rc = gadpp_field_fill_polygon(f, pts, p->n, GADPP_CELL_STATIC);
        if (rc < 0) {
            gadpp_host_err(err, errlen, name, 0, "polygon %d: %s", i + 1, gadpp_strerror(rc));
            goto fail;
        }
    }
    for (i = 0; i < m->n_circles; i++) {
        gadpp_vec2 c;
        c.x = (gadpp_real)m->circles[i].c.x;
        c.y = (gadpp_real)m->circles[i].c.y;
        rc = gadpp_field_fill_circle(f, c, (gadpp_real)m->circles[i].r, GADPP_CELL_STATIC);
        if (rc < 0) {
            gadpp_host_err(err, errlen, name, 0, "circle %d: %s", i + 1, gadpp_strerror(rc));
            goto fail;
        }
    }
    if (m->grid) {
        /* Blocked grid cell (c, r) covers [c, c+1] x [r, r+1] in map units;
         * mark the field cells whose interior overlaps it. Done here rather
         * than as polygons so that edges shared with free cells do not
         * spill a row of blocked cells into the neighbours. */
        int r, c;
        for (r = 0; r < m->grid_h; r++) {
            for (c = 0; c < m->grid_w; c++) {
                long ix0, ix1, iy0, iy1, ix, iy;
                if (!m->grid[(size_t)r * (size_t)m->grid_w + (size_t)c])
                    continue;
                ix0 = (long)floor((c - 0.0) / res + 1e-9);
                ix1 = (long)ceil((c + 1.0) / res - 1e-9) - 1;
                iy0 = (long)floor((r - 0.0) / res + 1e-9);
                iy1 = (long)ceil((r + 1.0) / res - 1e-9) - 1;
                for (iy = iy0; iy <= iy1 && iy < h; iy++)
                    for (ix = ix0; ix <= ix1 && ix < w; ix++)
                        if (ix >= 0 && iy >= 0)
                            gadpp_field_set(f, (int)ix, (int)iy, GADPP_CELL_STATIC);
            }
        }
    }
    free(pts);
    return 0;
fail:
    free(pts);
    free(f->cells);
    memset(f, 0, sizeof *f);
    return -1;
}

void gadpp_map_scale(gadpp_map *m, double factor)
{
    int i, j;
    if (!m || !(factor > 0))
        return;
    m->origin_x *= factor;
    m->origin_y *= factor;
    m->width *= factor;
    m->height *= factor;
    m->resolution *= factor;
    m->start.x *= factor;
    m->start.y *= factor;
    m->goal.x *= factor;
    m->goal.y *= factor;
    for (i = 0; i < m->n_polygons; i++)
        for (j = 0; j < m->polygons[i].n; j++) {
            m->polygons[i].pts[j].x *= factor;
            m->polygons[i].pts[j].y *= factor;
        }
    for (i = 0; i < m->n_circles; i++) {
        m->circles[i].c.x *= factor;
        m->circles[i].c.y *= factor;
        m->circles[i].r *= factor;
    }
}

/* ---- MovingAI .scen --------------------------------------------------- */

int gadpp_movingai_scen_load(const char *path, gadpp_movingai_scen *s, char *err, size_t errlen)
{
    char *buf;
    size_t len;
    int rc;

    if (s)
        memset(s, 0, sizeof *s);
    if (!s)
        return gadpp_host_err(err, errlen, path ? path : "(null)", 0, "no scenario list to fill");
    if (gadpp_host_read_file(path, &buf, &len, err, errlen))
        return -1;
    rc = gadpp_movingai_scen_parse(path, buf, len, s, err, errlen);
    free(buf);
    return rc;
}

int gadpp_movingai_scen_parse(const char *path, const char *buf, size_t len, gadpp_movingai_scen *s,
                              char *err, size_t errlen)
{
    gadpp_host_lines L;
    int rc, header = 0, cap = 0;
    gadpp_movingai_scen tmp;

    if (!s)
        return gadpp_host_err(err, errlen, path, 0, "no scenario list to fill");
    memset(s, 0, sizeof *s);
    if (!buf)
        return gadpp_host_err(err, errlen, path, 0, "no data");
    memset(&tmp, 0, sizeof tmp);
    gadpp_host_lines_init(&L, buf, len, 0);
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        gadpp_movingai_scen_entry e;
        long v[7];
        double opt;
        int i;
        if (L.ntok == 0)
            continue;
        if (!header) {
            double ver;
            if (strcmp(L.tok[0], "version") || L.ntok != 2 || gadpp_host_parse_double(L.tok[1], &ver) || ver != 1.0) {
                gadpp_host_err(err, errlen, path, L.lineno, "expected `version 1` as the first line");
                goto fail;
            }
            header = 1;
            continue;
        }
        if (L.ntok != 9) {
            gadpp_host_err(err, errlen, path, L.lineno,
                           "expected 9 fields (bucket map width height sx sy gx gy optimal), found %d", L.ntok);
            goto fail;
        }
        for (i = 0; i < 7; i++) {
            int t = i == 0 ? 0 : i + 1;     /* skip the map name, field 1 */
            static const char *const what[7] = {"bucket", "map width", "map height", "start x", "start y",
                                                "goal x", "goal y"};
            if (gadpp_host_parse_int(L.tok[t], 0, MAP_MAX_GRID_SIDE, &v[i])) {
                gadpp_host_err(err, errlen, path, L.lineno, "%s \"%s\" is not an integer in [0, %d]", what[i], L.tok[t],
                               MAP_MAX_GRID_SIDE);
                goto fail;
            }
        }
        rc = gadpp_host_parse_double(L.tok[8], &opt);
        if (rc || opt < 0) {
            gadpp_host_err(err, errlen, path, L.lineno, "optimal length \"%s\" is not a finite non-negative number",
                           L.tok[8]);
            goto fail;
        }
        if (v[1] < 1 || v[2] < 1) {
            gadpp_host_err(err, errlen, path, L.lineno, "map size %ld x %ld must be positive", v[1], v[2]);
            goto fail;
        }
        if (v[3] >= v[1] || v[5] >= v[1] || v[4] >= v[2] || v[6] >= v[2]) {
            gadpp_host_err(err, errlen, path, L.lineno, "start (%ld,%ld) or goal (%ld,%ld) outside the %ld x %ld map",
                           v[3], v[4], v[5], v[6], v[1], v[2]);
            goto fail;
        }
        e.bucket = (int)v[0];
        e.map_w = (int)v[1];
        e.map_h = (int)v[2];
        e.start_x = (int)v[3];
        e.start_y = (int)v[4];
        e.goal_x = (int)v[5];
        e.goal_y = (int)v[6];
        e.optimal = opt;
        if (tmp.n == cap) {
            int ncap = cap ? cap * 2 : 256;
            gadpp_movingai_scen_entry *ne = realloc(tmp.entries, (size_t)ncap * sizeof *ne);
            if (!ne) {
                gadpp_host_err(err, errlen, path, L.lineno, "out of memory");
                goto fail;
            }
            tmp.entries = ne;
            cap = ncap;
        }
        tmp.entries[tmp.n++] = e;
    }
    if (rc < 0) {
        lines_error(rc, &L, path, err, errlen);
        goto fail;
    }
    if (!header) {
        gadpp_host_err(err, errlen, path, 1, "empty file: expected `version 1`");
        goto fail;
    }
    if (tmp.n == 0) {
        gadpp_host_err(err, errlen, path, L.lineno, "no problems after the version line");
        goto fail;
    }
    gadpp_host_lines_free(&L);
    *s = tmp;
    return 0;
fail:
    gadpp_host_lines_free(&L);
    free(tmp.entries);
    return -1;
}

void gadpp_movingai_scen_free(gadpp_movingai_scen *s)
{
    if (!s)
        return;
    free(s->entries);
    s->entries = NULL;
    s->n = 0;
}
