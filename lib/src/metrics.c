/*
 * metrics.c - path measures (definitions and error bounds in metrics.h).
 *
 * The grid is read through the struct fields only, with the layout field.h
 * documents (row-major bytes, outside = blocked), so the measures do not
 * depend on the rest of field.c and the clearance loop stays inline.
 */
#include <gadpp/metrics.h>
#include "util.h"

#define INVAL_REAL ((gadpp_real)GADPP_ERR_INVAL)
/* Beyond this many cells from the origin a cell index would not fit an int
 * safely after a few steps; such curves are rejected, not wrapped. */
#define CELL_LIMIT GADPP_REAL(1073741824.0)

static int field_ok(const gadpp_field *f)
{
    return f && f->width >= 1 && f->height >= 1 && gadpp_isfinite(f->resolution) &&
           f->resolution > GADPP_REAL(0.0) && gadpp_vec2_finite(f->origin);
}

gadpp_real gadpp_metric_length(const gadpp_curve *c)
{
    return gadpp_curve_length(c, GADPP_REAL(1e-5));
}

gadpp_real gadpp_metric_polyline_length(const gadpp_vec2 *pts, int n)
{
    gadpp_real sum = GADPP_REAL(0.0);
    int i;
    if (n < 0 || (!pts && n > 0))
        return INVAL_REAL;
    for (i = 0; i < n; i++)
        if (!gadpp_vec2_finite(pts[i]))
            return INVAL_REAL;
    for (i = 1; i < n; i++)
        sum += gadpp_v2_dist(pts[i - 1], pts[i]);
    return sum;
}

/* ---- grid length ---- */

typedef struct grid_walk {
    gadpp_vec2 org;
    gadpp_real inv_res;
    int started;
    gadpp_vec2 last;        /* previous polyline point, in cell units */
    int cx, cy;             /* cell of `last` */
    int px, py;             /* cell before (cx, cy) on the counted path */
    int last_was_4;         /* the step into (cx, cy) was a 4-step */
    gadpp_real total;
} grid_walk;

static void grid_step(grid_walk *w, int nx, int ny)
{
    int diag = nx != w->cx && ny != w->cy;
    int dpx = nx - w->px, dpy = ny - w->py;
    if (!diag && w->last_was_4 && (dpx == 1 || dpx == -1) && (dpy == 1 || dpy == -1)) {
        /* p -> c -> n clipped c's corner: 1 + 1 becomes one diagonal 1.5,
         * and p is again the cell before the new one. */
        w->total += GADPP_REAL(0.5);
        w->last_was_4 = 0;
    } else {
        w->total += diag ? GADPP_REAL(1.5) : GADPP_REAL(1.0);
        w->px = w->cx;
        w->py = w->cy;
        w->last_was_4 = !diag;
    }
    w->cx = nx;
    w->cy = ny;
}

/* Amanatides-Woo traversal from w->last (in cell (cx, cy)) to b, counting
 * the steps left on each axis so rounding in the crossing times can never
 * walk past b's cell; an exact tie of the crossing times is a corner. */
static void grid_segment(grid_walk *w, gadpp_vec2 b, int bx, int by)
{
    gadpp_vec2 a = w->last;
    gadpp_real dx = b.x - a.x, dy = b.y - a.y;
    int sx = bx > w->cx ? 1 : -1, sy = by > w->cy ? 1 : -1;
    int nx = bx > w->cx ? bx - w->cx : w->cx - bx;
    int ny = by > w->cy ? by - w->cy : w->cy - by;
    gadpp_real tmx = GADPP_REAL_MAX, tmy = GADPP_REAL_MAX, tdx = GADPP_REAL_MAX, tdy = GADPP_REAL_MAX;
    if (nx > 0) {
        gadpp_real edge = (gadpp_real)(sx > 0 ? w->cx + 1 : w->cx);
        tdx = GADPP_REAL(1.0) / gadpp_fabs(dx);
        tmx = gadpp_fabs(edge - a.x) * tdx;
    }
    if (ny > 0) {
        gadpp_real edge = (gadpp_real)(sy > 0 ? w->cy + 1 : w->cy);
        tdy = GADPP_REAL(1.0) / gadpp_fabs(dy);
        tmy = gadpp_fabs(edge - a.y) * tdy;
    }
    while (nx > 0 || ny > 0) {
        if (nx > 0 && ny > 0 && tmx == tmy) {
            grid_step(w, w->cx + sx, w->cy + sy);
            nx--;
            ny--;
            tmx += tdx;
            tmy += tdy;
        } else if (ny == 0 || (nx > 0 && tmx < tmy)) {
            grid_step(w, w->cx + sx, w->cy);
            nx--;
            tmx += tdx;
        } else {
            grid_step(w, w->cx, w->cy + sy);
            ny--;
            tmy += tdy;
        }
    }
    w->last = b;
}

static int grid_point(void *ctx, gadpp_vec2 p)
{
    grid_walk *w = (grid_walk *)ctx;
    gadpp_vec2 g = gadpp_v2((p.x - w->org.x) * w->inv_res, (p.y - w->org.y) * w->inv_res);
    gadpp_real fx, fy;
    if (!(gadpp_fabs(g.x) < CELL_LIMIT) || !(gadpp_fabs(g.y) < CELL_LIMIT))
        return GADPP_ERR_INVAL;
    fx = gadpp_floor(g.x);
    fy = gadpp_floor(g.y);
    if (!w->started) {
        w->started = 1;
        w->last = g;
        w->cx = w->px = (int)fx;
        w->cy = w->py = (int)fy;
        return 0;
    }
    grid_segment(w, g, (int)fx, (int)fy);
    return 0;
}

gadpp_real gadpp_metric_grid_length(const gadpp_curve *c, const gadpp_field *f)
{
    grid_walk w;
    if (!field_ok(f) || gadpp_curve_pieces(c) < 0)
        return INVAL_REAL;
    gadpp_memset(&w, 0, sizeof w);
    w.org = f->origin;
    w.inv_res = GADPP_REAL(1.0) / f->resolution;
    if (gadpp_curve_flatten(c, f->resolution * GADPP_REAL(0.0625), grid_point, &w) != 0)
        return INVAL_REAL;
    return w.total;
}

/* ---- curvature ---- */

typedef struct kappa_ctx {
    gadpp_real min_speed;
} kappa_ctx;

static gadpp_real kappa2_ds(void *ctx, gadpp_vec2 d1, gadpp_vec2 d2)
{
    const kappa_ctx *k = (const kappa_ctx *)ctx;
    gadpp_real speed = gadpp_v2_len(d1), kap;
    if (!(speed > k->min_speed))
        return GADPP_REAL(0.0);
    /* kappa^2 |x'| rather than cross^2 / |x'|^5: no fifth power to
     * overflow or underflow in float. */
    kap = gadpp_v2_cross(d1, d2) / (speed * speed * speed);
    return kap * kap * speed;
}


gadpp_real gadpp_metric_smoothness(const gadpp_curve *c)
{
    int pieces = gadpp_curve_pieces(c), k, n;
    gadpp_real sum = GADPP_REAL(0.0);
    if (pieces < 0)
        return INVAL_REAL;
    n = c->degree + 1;
    if (n <= 2)
        return GADPP_REAL(0.0);
    for (k = 0; k < pieces; k++) {
        const gadpp_vec2 *p = c->ctrl + k * c->degree;
        kappa_ctx kc;
        gadpp_real v;
        /* The same degeneracy threshold as gadpp_bezier_curvature. */
        kc.min_speed = gadpp_degenerate_speed(p, n);
        v = gadpp_bezier_integrate(p, n, 2, kappa2_ds, &kc, GADPP_REAL(1e-4));
        if (v < GADPP_REAL(0.0))
            return INVAL_REAL;
        sum += v;
    }
    return sum;
}

static gadpp_real abs_kappa(const gadpp_vec2 *p, int n, gadpp_real t)
{
    return gadpp_fabs(gadpp_bezier_curvature(p, n, t));
}

gadpp_real gadpp_metric_max_curvature(const gadpp_curve *c)
{
    /* 1/golden ratio, for the section search. */
    const gadpp_real ig = GADPP_REAL(0.6180339887498949);
    int pieces = gadpp_curve_pieces(c), k, i, it, n, samples;
    gadpp_real best = GADPP_REAL(0.0);
    if (pieces < 0)
        return INVAL_REAL;
    n = c->degree + 1;
    if (n <= 2)
        return GADPP_REAL(0.0);
    samples = 16 * c->degree + 16;
    for (k = 0; k < pieces; k++) {
        const gadpp_vec2 *p = c->ctrl + k * c->degree;
        gadpp_real step = GADPP_REAL(1.0) / (gadpp_real)samples, top = GADPP_REAL(-1.0);
        gadpp_real a, b, x1, x2, f1, f2;
        int at = 0;
        for (i = 0; i <= samples; i++) {
            gadpp_real v = abs_kappa(p, n, (gadpp_real)i * step);
            if (v > top) {
                top = v;
                at = i;
            }
        }
        best = gadpp_maxr(best, top);
        /* Refine in the bracket of the best sample; if |kappa| is not
         * unimodal there the search still only reports values it saw. */
        a = (gadpp_real)(at > 0 ? at - 1 : 0) * step;
        b = gadpp_minr(GADPP_REAL(1.0), (gadpp_real)(at + 1) * step);
        x1 = b - ig * (b - a);
        x2 = a + ig * (b - a);
        f1 = abs_kappa(p, n, x1);
        f2 = abs_kappa(p, n, x2);
        for (it = 0; it < 30; it++) {
            if (f1 > f2) {
                b = x2; x2 = x1; f2 = f1;
                x1 = b - ig * (b - a);
                f1 = abs_kappa(p, n, x1);
            } else {
                a = x1; x1 = x2; f1 = f2;
                x2 = a + ig * (b - a);
                f2 = abs_kappa(p, n, x2);
            }
        }
        best = gadpp_maxr(best, gadpp_maxr(f1, f2));
    }
    return best;
}

/* ---- clearance ---- */

typedef struct clear_walk {
    const gadpp_field *f;
    uint8_t mask;
    gadpp_vec2 org;
    gadpp_real inv_res;
    gadpp_real horizon;     /* cells */
    gadpp_real best;        /* cells */
    gadpp_real h;           /* cells: half the closest sample spacing */
    gadpp_real carry;       /* arc length still to go before the next sample */
    int started;
    gadpp_vec2 last;        /* cell units */
} clear_walk;

static int cell_blocked(const gadpp_field *f, int ix, int iy, uint8_t mask)
{
    if (ix < 0 || iy < 0 || ix >= f->width || iy >= f->height)
        return 1;
    return (f->cells[(size_t)iy * (size_t)f->width + (size_t)ix] & mask) != 0;
}

/* Squared distance from g (cell units) to the unit square of cell (ix, iy). */
static gadpp_real square_dist2(gadpp_vec2 g, int ix, int iy)
{
    gadpp_real x0 = (gadpp_real)ix, y0 = (gadpp_real)iy;
    gadpp_real dx = gadpp_maxr(gadpp_maxr(x0 - g.x, g.x - (x0 + GADPP_REAL(1.0))), GADPP_REAL(0.0));
    gadpp_real dy = gadpp_maxr(gadpp_maxr(y0 - g.y, g.y - (y0 + GADPP_REAL(1.0))), GADPP_REAL(0.0));
    return dx * dx + dy * dy;
}

/* Exact distance (cell units) from g to the nearest blocked square, or
 * `limit` if none is closer. Ring k of cells around g's cell is at least
 * k-1 cells away, so the search stops as soon as that passes what it has;
 * the blocked outside of the grid bounds the number of rings. */
static gadpp_real blocked_dist(const clear_walk *w, gadpp_vec2 g, gadpp_real limit)
{
    const gadpp_field *f = w->f;
    int cx = (int)gadpp_floor(g.x), cy = (int)gadpp_floor(g.y), k, i;
    int kmax = f->width + f->height + 2;
    gadpp_real best2 = limit * limit;
    if (cell_blocked(f, cx, cy, w->mask))
        return GADPP_REAL(0.0);
    for (k = 1; k <= kmax; k++) {
        gadpp_real lo = (gadpp_real)(k - 1);
        if (lo * lo >= best2)
            break;
        for (i = -k; i <= k; i++) {
            if (cell_blocked(f, cx + i, cy - k, w->mask))
                best2 = gadpp_minr(best2, square_dist2(g, cx + i, cy - k));
            if (cell_blocked(f, cx + i, cy + k, w->mask))
                best2 = gadpp_minr(best2, square_dist2(g, cx + i, cy + k));
        }
        for (i = -k + 1; i <= k - 1; i++) {
            if (cell_blocked(f, cx - k, cy + i, w->mask))
                best2 = gadpp_minr(best2, square_dist2(g, cx - k, cy + i));
            if (cell_blocked(f, cx + k, cy + i, w->mask))
                best2 = gadpp_minr(best2, square_dist2(g, cx + k, cy + i));
        }
    }
    return gadpp_minr(gadpp_sqrt(best2), limit);
}

/* Takes a sample at g; returns the arc length to the next one. */
static gadpp_real clear_sample(clear_walk *w, gadpp_vec2 g)
{
    gadpp_real d;
    /* Outside the grid the point itself is blocked; checked before any
     * float-to-int conversion of a far-away coordinate. */
    if (!(g.x >= GADPP_REAL(0.0) && g.y >= GADPP_REAL(0.0) && g.x < (gadpp_real)w->f->width &&
          g.y < (gadpp_real)w->f->height)) {
        w->best = GADPP_REAL(0.0);
        return GADPP_REAL_MAX;
    }
    d = blocked_dist(w, g, w->horizon);
    w->best = gadpp_minr(w->best, d);
    return d - w->best + GADPP_REAL(2.0) * w->h;
}

static int clear_point(void *ctx, gadpp_vec2 p)
{
    clear_walk *w = (clear_walk *)ctx;
    gadpp_vec2 g = gadpp_v2((p.x - w->org.x) * w->inv_res, (p.y - w->org.y) * w->inv_res);
    gadpp_vec2 a = w->last, v;
    gadpp_real len, pos;
    if (!w->started) {
        w->started = 1;
        w->last = g;
        w->carry = clear_sample(w, g);
        return w->best == GADPP_REAL(0.0);
    }
    v = gadpp_v2_sub(g, a);
    len = gadpp_v2_len(v);
    pos = w->carry;
    while (pos <= len) {
        pos += clear_sample(w, gadpp_v2_add(a, gadpp_v2_scale(v, pos / len)));
        if (w->best == GADPP_REAL(0.0))
            return 1;
    }
    w->carry = pos - len;
    w->last = g;
    return 0;
}

gadpp_real gadpp_metric_min_clearance(const gadpp_curve *c, const gadpp_field *f,
                                      uint8_t mask, gadpp_real horizon)
{
    clear_walk w;
    int rc;
    if (!field_ok(f) || !f->cells || !gadpp_isfinite(horizon) || horizon < GADPP_REAL(0.0) ||
        gadpp_curve_pieces(c) < 0)
        return INVAL_REAL;
    gadpp_memset(&w, 0, sizeof w);
    w.f = f;
    w.mask = mask;
    w.org = f->origin;
    w.inv_res = GADPP_REAL(1.0) / f->resolution;
    /* Beyond the grid's diagonal every point has the outside closer. */
    w.horizon = gadpp_minr(horizon * w.inv_res, (gadpp_real)(f->width + f->height));
    w.best = w.horizon;
    w.h = GADPP_REAL(1.0) / GADPP_REAL(32.0);
    rc = gadpp_curve_flatten(c, f->resolution * GADPP_REAL(0.015625), clear_point, &w);
    if (rc < 0)
        return INVAL_REAL;
    /* The last point closes the last gap (see the bound in metrics.h). */
    if (rc == 0)
        clear_sample(&w, w.last);
    return gadpp_minr(w.best * f->resolution, horizon);
}
