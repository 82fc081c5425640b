/*
 * exact_check.c - exact path check with libccd (see exact_check.h).
 */
#include "exact_check.h"

#include <gadpp_host/polygon.h>

#include <ccd/ccd.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Half height of the extrusion. Only yes/no answers are asked of GJK, so
 * any positive value works; 1 m is the scale the recipe verified. */
#define EXACT_HZ 1.0

/* ---- support functions ------------------------------------------------ */

/* Every object is a convex 2D core (points, a disc's centre, or a segment),
 * grown by `r`, translated over `d` (the sweep), extruded to +-HZ. */
typedef struct exact_obj {
    int np;                     /* core points, absolute */
    double px[BS_MAX_VERTICES];
    double py[BS_MAX_VERTICES];
    double r;
    double dx, dy;
} exact_obj;

static void obj_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const exact_obj *o = obj;
    double ux = ccdVec3X(dir), uy = ccdVec3Y(dir), len = sqrt(ux * ux + uy * uy);
    double best = -INFINITY, sx = 0, sy = 0;
    for (int i = 0; i < o->np; i++) {
        double dot = o->px[i] * ux + o->py[i] * uy;
        if (dot > best) {
            best = dot;
            sx = o->px[i];
            sy = o->py[i];
        }
    }
    if (o->dx * ux + o->dy * uy > 0) {
        sx += o->dx;
        sy += o->dy;
    }
    if (len > 0 && o->r > 0) {
        sx += o->r * ux / len;
        sy += o->r * uy / len;
    }
    ccdVec3Set(out, sx, sy, ccdVec3Z(dir) >= 0 ? EXACT_HZ : -EXACT_HZ);
}

static void obj_from_shape(exact_obj *o, const bs_shape *s, double pad, double dx, double dy)
{
    memset(o, 0, sizeof *o);
    if (s->kind == BS_SHAPE_POLYGON) {
        o->np = s->n;
        for (int i = 0; i < s->n; i++) {
            o->px[i] = s->x + s->px[i];
            o->py[i] = s->y + s->py[i];
        }
        o->r = pad;
    } else {
        o->np = 1;
        o->px[0] = s->x;
        o->py[0] = s->y;
        o->r = s->radius + pad;
    }
    o->dx = dx;
    o->dy = dy;
}

static int gjk_hit(const exact_obj *a, const exact_obj *b)
{
    ccd_t c;
    CCD_INIT(&c);
    c.support1 = obj_support;
    c.support2 = obj_support;
    /* GJK reports "no intersection" when it runs out of iterations; give it
     * far more than the few dozen these small shapes ever need. */
    c.max_iterations = 1000;
    return ccdGJKIntersect(a, b, &c);
}

/* ---- convex decomposition --------------------------------------------- */

static int add_part(bs_exact_map *m, int *cap, const bs_shape *s, int source)
{
    bs_exact_part *p;
    if (m->n_parts == *cap) {
        int nc = *cap ? *cap * 2 : 64;
        bs_exact_part *np = realloc(m->parts, sizeof *np * (size_t)nc);
        if (!np)
            return -1;
        m->parts = np;
        *cap = nc;
    }
    p = &m->parts[m->n_parts++];
    p->shape = *s;
    p->source = source;
    if (s->kind == BS_SHAPE_DISC) {
        p->lo_x = s->x - s->radius;
        p->hi_x = s->x + s->radius;
        p->lo_y = s->y - s->radius;
        p->hi_y = s->y + s->radius;
    } else {
        p->lo_x = p->hi_x = s->x + s->px[0];
        p->lo_y = p->hi_y = s->y + s->py[0];
        for (int i = 1; i < s->n; i++) {
            double x = s->x + s->px[i], y = s->y + s->py[i];
            p->lo_x = x < p->lo_x ? x : p->lo_x;
            p->hi_x = x > p->hi_x ? x : p->hi_x;
            p->lo_y = y < p->lo_y ? y : p->lo_y;
            p->hi_y = y > p->hi_y ? y : p->hi_y;
        }
    }
    return 0;
}

/* A convex polygon given by absolute vertices, stored around its centroid. */
static void shape_polygon(bs_shape *s, const double *x, const double *y, int n)
{
    double cx = 0, cy = 0, r = 0;
    memset(s, 0, sizeof *s);
    for (int i = 0; i < n; i++) {
        cx += x[i];
        cy += y[i];
    }
    cx /= n;
    cy /= n;
    s->kind = BS_SHAPE_POLYGON;
    s->x = cx;
    s->y = cy;
    s->n = n;
    for (int i = 0; i < n; i++) {
        s->px[i] = x[i] - cx;
        s->py[i] = y[i] - cy;
        r = fmax(r, hypot(s->px[i], s->py[i]));
    }
    s->radius = r;
}

/* Cuts a polygon into triangles (gadpp_host/polygon.h: the same ones the
 * robot's world makes) and adds each as a part. Returns 0, -1 when the
 * polygon is not simple (*where says why) or -2 out of memory. */
static int triangulate(bs_exact_map *m, int *cap, const gadpp_map_polygon *poly, int source,
                       gadpp_polygon_where *where)
{
    int n = poly->n, made, rc = 0;
    int *idx = NULL, *tri = NULL;
    if (!gadpp_polygon_check(poly->pts, n, where))
        return -1;
    idx = malloc(sizeof *idx * (size_t)n);
    tri = malloc(sizeof *tri * 3 * (size_t)(n - 2));
    if (!idx || !tri) {
        rc = -2;
        goto done;
    }
    made = gadpp_polygon_triangulate(poly->pts, n, idx, tri);
    if (made < 0) {
        where->fault = GADPP_POLYGON_SIMPLE;   /* passed the check, yet no ear */
        rc = -1;
        goto done;
    }
    for (int t = 0; t < made; t++) {
        double tx[3], ty[3];
        bs_shape s;
        for (int k = 0; k < 3; k++) {
            tx[k] = poly->pts[tri[3 * t + k]].x;
            ty[k] = poly->pts[tri[3 * t + k]].y;
        }
        shape_polygon(&s, tx, ty, 3);
        if (add_part(m, cap, &s, source)) {
            rc = -2;
            goto done;
        }
    }
done:
    free(idx);
    free(tri);
    return rc;
}

static int build_bins(bs_exact_map *m)
{
    double w = m->max_x - m->min_x, h = m->max_y - m->min_y;
    int nb, *count;
    /* About 4 parts per bin on average, at most 256 bins a side. */
    double side = sqrt(w * h * 4.0 / (m->n_parts > 0 ? m->n_parts : 1));
    if (side < fmax(w, h) / 256)
        side = fmax(w, h) / 256;
    m->bin_size = side;
    m->bins_w = (int)ceil(w / side);
    m->bins_h = (int)ceil(h / side);
    if (m->bins_w < 1)
        m->bins_w = 1;
    if (m->bins_h < 1)
        m->bins_h = 1;
    nb = m->bins_w * m->bins_h;
    m->bin_start = calloc((size_t)nb + 1, sizeof *m->bin_start);
    count = calloc((size_t)nb + 1, sizeof *count);
    m->stamp = calloc((size_t)(m->n_parts > 0 ? m->n_parts : 1), sizeof *m->stamp);
    if (!m->bin_start || !count || !m->stamp) {
        free(count);
        return -1;
    }
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < m->n_parts; i++) {
            const bs_exact_part *p = &m->parts[i];
            int x0 = (int)floor((p->lo_x - m->min_x) / side), x1 = (int)floor((p->hi_x - m->min_x) / side);
            int y0 = (int)floor((p->lo_y - m->min_y) / side), y1 = (int)floor((p->hi_y - m->min_y) / side);
            x0 = x0 < 0 ? 0 : x0;
            y0 = y0 < 0 ? 0 : y0;
            x1 = x1 >= m->bins_w ? m->bins_w - 1 : x1;
            y1 = y1 >= m->bins_h ? m->bins_h - 1 : y1;
            for (int by = y0; by <= y1; by++)
                for (int bx = x0; bx <= x1; bx++) {
                    int b = by * m->bins_w + bx;
                    if (pass == 0)
                        m->bin_start[b + 1]++;
                    else
                        m->bin_items[m->bin_start[b] + count[b]++] = i;
                }
        }
        if (pass == 0) {
            for (int b = 0; b < nb; b++)
                m->bin_start[b + 1] += m->bin_start[b];
            m->bin_items = malloc(sizeof *m->bin_items * (size_t)(m->bin_start[nb] > 0 ? m->bin_start[nb] : 1));
            if (!m->bin_items) {
                free(count);
                return -1;
            }
        }
    }
    free(count);
    return 0;
}

int bs_exact_map_build(bs_exact_map *m, const gadpp_map *map, char *err, size_t errlen)
{
    int cap = 0;
    memset(m, 0, sizeof *m);
    if (!map || !(map->width > 0) || !(map->height > 0)) {
        snprintf(err, errlen, "exact check: map has no extent");
        return -1;
    }
    m->min_x = map->origin_x;
    m->min_y = map->origin_y;
    m->max_x = map->origin_x + map->width;
    m->max_y = map->origin_y + map->height;
    for (int k = 0; k < map->n_polygons; k++) {
        gadpp_polygon_where where;
        int rc;
        if (map->polygons[k].n < 3) {
            snprintf(err, errlen, "exact check: polygon %d has %d vertices", k, map->polygons[k].n);
            goto fail;
        }
        rc = triangulate(m, &cap, &map->polygons[k], k, &where);
        if (rc == -1) {
            if (where.fault == GADPP_POLYGON_SIMPLE)
                snprintf(err, errlen, "exact check: polygon %d is not simple (no ear to clip)", k);
            else
                snprintf(err, errlen, "exact check: polygon %d is not simple: %s (edges %d and %d)", k,
                         gadpp_polygon_fault_str(where.fault), where.edge_a, where.edge_b);
            goto fail;
        }
        if (rc < 0)
            goto oom;
    }
    for (int k = 0; k < map->n_circles; k++) {
        bs_shape s;
        memset(&s, 0, sizeof s);
        s.kind = BS_SHAPE_DISC;
        s.x = map->circles[k].c.x;
        s.y = map->circles[k].c.y;
        s.radius = map->circles[k].r;
        if (add_part(m, &cap, &s, map->n_polygons + k))
            goto oom;
    }
    if (map->grid) {
        /* Row runs of blocked cells: cell (c, r) covers [c, c+1] x [r, r+1]. */
        for (int r = 0; r < map->grid_h; r++)
            for (int c = 0; c < map->grid_w; c++) {
                int c1 = c;
                double bx[4], by[4];
                bs_shape s;
                if (!map->grid[(size_t)r * (size_t)map->grid_w + (size_t)c])
                    continue;
                while (c1 + 1 < map->grid_w && map->grid[(size_t)r * (size_t)map->grid_w + (size_t)c1 + 1])
                    c1++;
                bx[0] = c; by[0] = r;
                bx[1] = c1 + 1; by[1] = r;
                bx[2] = c1 + 1; by[2] = r + 1;
                bx[3] = c; by[3] = r + 1;
                shape_polygon(&s, bx, by, 4);
                if (add_part(m, &cap, &s, -1))
                    goto oom;
                c = c1;
            }
    }
    if (build_bins(m))
        goto oom;
    return 0;
oom:
    snprintf(err, errlen, "exact check: out of memory for %d parts", m->n_parts);
fail:
    bs_exact_map_free(m);
    return -1;
}

void bs_exact_map_free(bs_exact_map *m)
{
    if (!m)
        return;
    free(m->parts);
    free(m->bin_start);
    free(m->bin_items);
    free(m->stamp);
    memset(m, 0, sizeof *m);
}

/* ---- the check -------------------------------------------------------- */

static int capsule_vs_statics(bs_exact_map *m, const exact_obj *cap, double lo_x, double lo_y,
                              double hi_x, double hi_y, int *part)
{
    int x0, x1, y0, y1;
    if (m->n_parts == 0)
        return 0;
    if (++m->stamp_now == 0) {
        memset(m->stamp, 0, sizeof *m->stamp * (size_t)m->n_parts);
        m->stamp_now = 1;
    }
    x0 = (int)floor((lo_x - m->min_x) / m->bin_size);
    x1 = (int)floor((hi_x - m->min_x) / m->bin_size);
    y0 = (int)floor((lo_y - m->min_y) / m->bin_size);
    y1 = (int)floor((hi_y - m->min_y) / m->bin_size);
    x0 = x0 < 0 ? 0 : x0;
    y0 = y0 < 0 ? 0 : y0;
    x1 = x1 >= m->bins_w ? m->bins_w - 1 : x1;
    y1 = y1 >= m->bins_h ? m->bins_h - 1 : y1;
    for (int by = y0; by <= y1; by++)
        for (int bx = x0; bx <= x1; bx++) {
            int b = by * m->bins_w + bx;
            for (int k = m->bin_start[b]; k < m->bin_start[b + 1]; k++) {
                int i = m->bin_items[k];
                const bs_exact_part *p = &m->parts[i];
                exact_obj o;
                if (m->stamp[i] == m->stamp_now)
                    continue;
                m->stamp[i] = m->stamp_now;
                if (p->hi_x < lo_x || p->lo_x > hi_x || p->hi_y < lo_y || p->lo_y > hi_y)
                    continue;
                obj_from_shape(&o, &p->shape, 0, 0, 0);
                if (gjk_hit(cap, &o)) {
                    *part = i;
                    return 1;
                }
            }
        }
    return 0;
}

int bs_exact_check_polyline(bs_exact_map *m, const bs_exact_dyn *dyn, int n_dyn,
                            const double *x, const double *y, int n, int first,
                            double radius, bs_exact_hit *hit)
{
    bs_exact_hit h = { BS_EXACT_NONE, -1, -1 };
    int rc = 0;
    if (n < 1 || !(radius >= 0) || !isfinite(radius) || n_dyn < 0)
        return -1;
    if (first < 0)
        first = 0;
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(y[i]))
            return -1;
    if (first >= n)
        return 0;
    if (m) {
        for (int i = first; i < n; i++)
            if (x[i] - radius < m->min_x || x[i] + radius > m->max_x || y[i] - radius < m->min_y ||
                y[i] + radius > m->max_y) {
                h.what = BS_EXACT_OUTSIDE;
                h.index = i;
                h.segment = i > first ? i - 1 : i;
                rc = 1;
                goto out;
            }
    }
    for (int i = first; i < (n > 1 ? n - 1 : n); i++) {
        int j = n > 1 ? i + 1 : i;
        exact_obj cap;
        double lo_x = fmin(x[i], x[j]) - radius, hi_x = fmax(x[i], x[j]) + radius;
        double lo_y = fmin(y[i], y[j]) - radius, hi_y = fmax(y[i], y[j]) + radius;
        int part;
        memset(&cap, 0, sizeof cap);
        cap.np = 2;
        cap.px[0] = x[i];
        cap.py[0] = y[i];
        cap.px[1] = x[j];
        cap.py[1] = y[j];
        /* A bare segment needs a radius for the support to be well defined
         * in every direction (libccd's MPR goes wrong on a capsule of
         * r = 0); GJK is fine, the tiny floor costs nothing. */
        cap.r = radius > 1e-9 ? radius : 1e-9;
        if (m && capsule_vs_statics(m, &cap, lo_x, lo_y, hi_x, hi_y, &part)) {
            h.what = BS_EXACT_STATIC;
            h.index = part;
            h.segment = i;
            rc = 1;
            goto out;
        }
        for (int k = 0; k < n_dyn; k++) {
            const bs_exact_dyn *d = &dyn[k];
            double reach = d->shape.radius + d->pad;
            double dlo_x = d->shape.x + fmin(0, d->dx) - reach, dhi_x = d->shape.x + fmax(0, d->dx) + reach;
            double dlo_y = d->shape.y + fmin(0, d->dy) - reach, dhi_y = d->shape.y + fmax(0, d->dy) + reach;
            exact_obj o;
            if (dhi_x < lo_x || dlo_x > hi_x || dhi_y < lo_y || dlo_y > hi_y)
                continue;
            obj_from_shape(&o, &d->shape, d->pad, d->dx, d->dy);
            if (gjk_hit(&cap, &o)) {
                h.what = BS_EXACT_DYNAMIC;
                h.index = k;
                h.segment = i;
                rc = 1;
                goto out;
            }
        }
    }
out:
    if (hit)
        *hit = h;
    return rc;
}

int bs_exact_check_timed(bs_exact_map *m, const bs_obstacle *obs, int n_obs, const double *x,
                         const double *y, int n, int first, double radius,
                         const bs_exact_timing *tm, bs_exact_hit *hit)
{
    double slow = tm->slow_factor > 0 ? tm->slow_factor : 2;
    double slack = tm->slack_s > 0 ? tm->slack_s : 1;
    double horizon = tm->horizon_s > 0 ? tm->horizon_s : 8;
    double s = tm->offset_m > 0 ? tm->offset_m : 0;
    int rc;
    if (!(tm->speed > 0) || n_obs < 0)
        return -1;
    rc = bs_exact_check_polyline(m, NULL, 0, x, y, n, first, radius, hit);
    if (rc != 0 || n_obs == 0)
        return rc;
    if (first < 0)
        first = 0;
    for (int i = first; i < (n > 1 ? n - 1 : n); i++) {
        int j = n > 1 ? i + 1 : i;
        double len = hypot(x[j] - x[i], y[j] - y[i]);
        double t_hi = (s + len) / tm->speed * slow + slack;
        s += len;
        for (int k = 0; k < n_obs; k++) {
            const bs_obstacle *o = &obs[k];
            double v = hypot(o->vx, o->vy), h = horizon, b = t_hi;
            bs_exact_dyn d;
            if (tm->max_sweep_m > 0 && v * h > tm->max_sweep_m)
                h = tm->max_sweep_m / v;
            if (b > h)
                b = h;
            bs_exact_still(o, &d);
            d.dx = o->vx * b;
            d.dy = o->vy * b;
            if (bs_exact_check_polyline(NULL, &d, 1, x + i, y + i, j - i + 1, 0, radius, NULL) == 1) {
                if (hit) {
                    hit->what = BS_EXACT_DYNAMIC;
                    hit->index = k;
                    hit->segment = i;
                }
                return 1;
            }
        }
    }
    return 0;
}

void bs_exact_still(const bs_obstacle *o, bs_exact_dyn *out)
{
    memset(out, 0, sizeof *out);
    out->shape = o->shape;
    out->pad = o->pad;
    out->uid = o->uid;
}
