/*
 * field.c - the occupancy grid: rasterisation, clearance, segment queries.
 *
 * Geometry model. Every query works in grid units, u = (x - origin.x) / res,
 * v = (y - origin.y) / res, where cell (ix, iy) is the closed square
 * [ix, ix+1] x [iy, iy+1]. A shape or segment "touches" a cell when it meets
 * that closed square, so a segment running along a cell edge or through a
 * cell corner touches the cells on both sides of it. That is the conservative
 * choice: nothing that even grazes an obstacle is called free.
 *
 * Rounding. Exact touching is decided on float coordinates, so every test is
 * widened by a small slack `eps` (walk_eps) that bounds the rounding of the
 * world-to-grid transform and of the walk itself. A touch exactly on an edge
 * or corner therefore always counts, whatever the rounding did; the price is
 * that a segment passing within eps (about 4e-4 cells on a 200-cell grid in
 * float) of a blocked square is also called blocked.
 */
#include <gadpp/field.h>
#include <gadpp/error.h>
#include "util.h"
#include "bezier_flat.h"

/* Grid coordinates beyond this magnitude are rejected: beyond 2^24 a float
 * cannot tell neighbouring cells apart, and int conversions stay safe. */
#define FIELD_COORD_MAX GADPP_REAL(16777216.0)
/* Rounding slack of the walk, in units of EPS times the coordinate
 * magnitude: the transform costs about 2 ulps, the walk's interpolation about
 * 3 more; 16 leaves margin. */
#define FIELD_EPS_ULPS GADPP_REAL(16.0)

/* floor and ceil to int for |x| < 2^31, without libm calls in the hot loop. */
static inline int ifloor(gadpp_real x)
{
    int i = (int)x;
    return i - (x < (gadpp_real)i);
}

static inline int iceil(gadpp_real x)
{
    int i = (int)x;
    return i + (x > (gadpp_real)i);
}

static inline int imin(int a, int b) { return a < b ? a : b; }
static inline int imax(int a, int b) { return a > b ? a : b; }

int gadpp_field_init(gadpp_field *f, uint8_t *cells, size_t len,
                     int width, int height, gadpp_real resolution, gadpp_vec2 origin)
{
    size_t n;
    if (!f || !cells || width < 1 || height < 1 || width > GADPP_FIELD_MAX_SIDE ||
        height > GADPP_FIELD_MAX_SIDE || !gadpp_isfinite(resolution) ||
        !(resolution > GADPP_REAL(0.0)) || !gadpp_vec2_finite(origin))
        return GADPP_ERR_INVAL;
    n = (size_t)width * (size_t)height;
    if (len < n)
        return GADPP_ERR_NOSPC;
    f->width = width;
    f->height = height;
    f->resolution = resolution;
    f->origin = origin;
    f->cells = cells;
    gadpp_memset(cells, 0, n);
    return 0;
}

void gadpp_field_clear(gadpp_field *f, uint8_t mask)
{
    size_t i, n = (size_t)f->width * (size_t)f->height;
    uint8_t keep = (uint8_t)~mask;
    for (i = 0; i < n; i++)
        f->cells[i] &= keep;
}

uint8_t gadpp_field_get(const gadpp_field *f, int ix, int iy)
{
    if (ix < 0 || iy < 0 || ix >= f->width || iy >= f->height)
        return GADPP_CELL_ANY;
    return f->cells[iy * f->width + ix];
}

int gadpp_field_set(gadpp_field *f, int ix, int iy, uint8_t flags)
{
    if (ix < 0 || iy < 0 || ix >= f->width || iy >= f->height)
        return GADPP_ERR_RANGE;
    f->cells[iy * f->width + ix] |= flags;
    return 0;
}

/* Index along one axis for grid coordinate g, clamped so far-away or NaN
 * points still give a well-defined (out-of-range) index. */
static int axis_index(gadpp_real g, int n)
{
    if (!(g > GADPP_REAL(-1.0)))       /* also NaN */
        return -1;
    if (g >= (gadpp_real)n)
        return n;
    return ifloor(g);
}

int gadpp_field_cell_of(const gadpp_field *f, gadpp_vec2 p, int *ix, int *iy)
{
    gadpp_real gx = (p.x - f->origin.x) / f->resolution;
    gadpp_real gy = (p.y - f->origin.y) / f->resolution;
    int cx, cy;
    /* Beyond the clamp range the unclamped index is not representable as an
     * int; those points report -1 or width/height, still outside. */
    cx = (gx > -FIELD_COORD_MAX && gx < FIELD_COORD_MAX) ? ifloor(gx) : axis_index(gx, f->width);
    cy = (gy > -FIELD_COORD_MAX && gy < FIELD_COORD_MAX) ? ifloor(gy) : axis_index(gy, f->height);
    if (ix)
        *ix = cx;
    if (iy)
        *iy = cy;
    if (cx < 0 || cy < 0 || cx >= f->width || cy >= f->height)
        return GADPP_ERR_RANGE;
    return 0;
}

gadpp_vec2 gadpp_field_cell_center(const gadpp_field *f, int ix, int iy)
{
    return gadpp_v2(f->origin.x + ((gadpp_real)ix + GADPP_REAL(0.5)) * f->resolution,
                    f->origin.y + ((gadpp_real)iy + GADPP_REAL(0.5)) * f->resolution);
}

/* ---- the supercover walk ---- */

/* A segment in grid units plus the rounding slack that goes with it. */
typedef struct seg {
    gadpp_real ax, ay, bx, by;
    gadpp_real eps;
} seg;

/* Converts a world segment to grid units. The inputs are what they are;
 * what needs a slack is the rounding done here and in the walk: x - o and
 * the product with 1/res each round to half an ulp of their result (and
 * 1/res is itself rounded), about 2 ulps of |u| in all, and the walk's
 * interpolation adds a few ulps of the largest grid coordinate. */
static seg to_grid(const gadpp_field *f, gadpp_vec2 a, gadpp_vec2 b)
{
    seg s;
    gadpp_real inv = GADPP_REAL(1.0) / f->resolution, m;
    s.ax = (a.x - f->origin.x) * inv;
    s.ay = (a.y - f->origin.y) * inv;
    s.bx = (b.x - f->origin.x) * inv;
    s.by = (b.y - f->origin.y) * inv;
    m = gadpp_maxr(gadpp_maxr(gadpp_fabs(s.ax), gadpp_fabs(s.bx)),
                   gadpp_maxr(gadpp_fabs(s.ay), gadpp_fabs(s.by)));
    s.eps = FIELD_EPS_ULPS * GADPP_REAL_EPS * (GADPP_REAL(1.0) + m);
    return s;
}

/*
 * Visits every cell whose closed square lies within eps of the closed
 * segment: the supercover. Rather than stepping t from crossing to crossing
 * (Amanatides-Woo) and accumulating t += tDelta, it walks the slabs of the
 * major axis and computes the minor coordinate at each slab boundary
 * directly from the endpoints, so no error accumulates along a long segment,
 * and a boundary value is computed once and shared by the two slabs beside
 * it (the cells visited always form a 4-connected chain). Within a slab the
 * minor range [lo - eps, hi + eps] is covered, which is where ties are
 * resolved: a crossing exactly through a corner, an endpoint on an edge, or
 * a segment along a grid line touches the cells on both sides.
 *
 * mark == 0: returns 1 at the first in-grid cell with a `mask` bit (the
 * caller has already rejected segments that reach outside the grid), else 0.
 * mark != 0: ORs `mark` into every in-grid cell visited and returns how many
 * cells gained a bit. Coordinates must be finite and below FIELD_COORD_MAX.
 */
static inline int walk(const gadpp_field *f, seg s, uint8_t mask, uint8_t mark)
{
    gadpp_real ua, va, ub, vb, slope, vlo, vhi, v_in;
    int nu, nv, su, sv, k, k0, k1, count = 0;
    uint8_t *cells = f->cells;

    /* Major axis u: the one with the larger extent, so each slab holds only
     * one to three cells. */
    if (gadpp_fabs(s.bx - s.ax) >= gadpp_fabs(s.by - s.ay)) {
        ua = s.ax; va = s.ay; ub = s.bx; vb = s.by;
        nu = f->width; nv = f->height; su = 1; sv = f->width;
    } else {
        ua = s.ay; va = s.ax; ub = s.by; vb = s.bx;
        nu = f->height; nv = f->width; su = f->width; sv = 1;
    }
    if (ub < ua) {
        gadpp_real t = ua; ua = ub; ub = t;
        t = va; va = vb; vb = t;
    }
    slope = ub > ua ? (vb - va) / (ub - ua) : GADPP_REAL(0.0);
    vlo = gadpp_minr(va, vb);
    vhi = gadpp_maxr(va, vb);

    k0 = iceil(ua - s.eps) - 1;
    k1 = ifloor(ub + s.eps);
    if (mark) {
        k0 = imax(k0, 0);
        k1 = imin(k1, nu - 1);
    }
    v_in = GADPP_REAL(0.0);
    for (k = k0; k <= k1; k++) {
        gadpp_real u_lo = (gadpp_real)k, u_hi = (gadpp_real)(k + 1), v_out, lo, hi;
        int r, r0, r1;
        uint8_t *p;
        /* v where the segment enters this slab: the shared boundary value of
         * the previous slab, or the endpoint. */
        if (k == k0)
            v_in = u_lo <= ua ? va : (u_lo >= ub ? vb : va + (u_lo - ua) * slope);
        if (u_hi >= ub)
            v_out = vb;
        else if (u_hi <= ua)
            v_out = va;
        else
            v_out = va + (u_hi - ua) * slope;
        /* Interpolation may round a hair outside the segment's own range. */
        v_in = gadpp_minr(gadpp_maxr(v_in, vlo), vhi);
        v_out = gadpp_minr(gadpp_maxr(v_out, vlo), vhi);
        lo = gadpp_minr(v_in, v_out) - s.eps;
        hi = gadpp_maxr(v_in, v_out) + s.eps;
        r0 = iceil(lo) - 1;
        r1 = ifloor(hi);
        v_in = v_out;
        if (mark) {
            r0 = imax(r0, 0);
            r1 = imin(r1, nv - 1);
            if (r0 > r1)
                continue;   /* slab passes above or below the grid */
            p = cells + k * su + r0 * sv;
            for (r = r0; r <= r1; r++, p += sv) {
                if ((*p & mark) != mark) {
                    *p |= mark;
                    count++;
                }
            }
        } else {
            p = cells + k * su + r0 * sv;
            for (r = r0; r <= r1; r++, p += sv)
                if (*p & mask)
                    return 1;
        }
    }
    return count;
}

/* 1 when the segment, widened by eps, stays strictly inside the grid's
 * square [0,w] x [0,h]; touching its edge means touching an outside cell.
 * The min/max helpers drop NaN, hence the explicit finiteness test. */
static int seg_inside(const gadpp_field *f, const seg *s)
{
    gadpp_real w = (gadpp_real)f->width, h = (gadpp_real)f->height;
    return gadpp_minr(s->ax, s->bx) - s->eps > GADPP_REAL(0.0) &&
           gadpp_minr(s->ay, s->by) - s->eps > GADPP_REAL(0.0) &&
           gadpp_maxr(s->ax, s->bx) + s->eps < w &&
           gadpp_maxr(s->ay, s->by) + s->eps < h &&
           gadpp_isfinite(s->ax + s->ay + s->bx + s->by + s->eps);
}

int gadpp_field_segment_free(const gadpp_field *f, gadpp_vec2 a, gadpp_vec2 b, uint8_t mask)
{
    seg s = to_grid(f, a, b);
    if (!seg_inside(f, &s))
        return 0;
    return !walk(f, s, mask, 0);
}

int gadpp_field_polyline_free(const gadpp_field *f, const gadpp_vec2 *pts, int n, uint8_t mask)
{
    int i;
    /* A bad polyline is "not free": a negative code would read as true in
     * `if (gadpp_field_polyline_free(...))`. */
    if (!pts || n < 1)
        return 0;
    if (n == 1)
        return gadpp_field_segment_free(f, pts[0], pts[0], mask);
    for (i = 1; i < n; i++)
        if (!gadpp_field_segment_free(f, pts[i - 1], pts[i], mask))
            return 0;
    return 1;
}

/* ---- rasterisation ---- */

/* 1 when the grid coordinates of p are finite and not absurdly far away. */
static int grid_coord_ok(gadpp_real g)
{
    return g > -FIELD_COORD_MAX && g < FIELD_COORD_MAX;
}

/*
 * A cell touches the polygon iff its square meets the polygon's boundary or
 * lies wholly inside it, and a square wholly inside has its centre inside.
 * So the boundary is marked by the supercover walk of each edge, and the
 * interior by an even-odd scan of the centre line of each row (a centre that
 * falls on the boundary is already marked by the walk, so the scan needs no
 * tie rules of its own). Thin slivers are caught by the walk alone.
 */
int gadpp_field_fill_polygon(gadpp_field *f, const gadpp_vec2 *pts, int n, uint8_t flags)
{
    gadpp_real inv, ylo, yhi, xlo, xhi;
    int i, count = 0, row0, row1, iy, w = f->width;

    if (!pts || n < 3)
        return GADPP_ERR_INVAL;
    inv = GADPP_REAL(1.0) / f->resolution;
    ylo = xlo = FIELD_COORD_MAX;
    yhi = xhi = -FIELD_COORD_MAX;
    for (i = 0; i < n; i++) {
        gadpp_real gx = (pts[i].x - f->origin.x) * inv, gy = (pts[i].y - f->origin.y) * inv;
        if (!gadpp_vec2_finite(pts[i]) || !grid_coord_ok(gx) || !grid_coord_ok(gy))
            return GADPP_ERR_INVAL;
        xlo = gadpp_minr(xlo, gx);
        xhi = gadpp_maxr(xhi, gx);
        ylo = gadpp_minr(ylo, gy);
        yhi = gadpp_maxr(yhi, gy);
    }
    if (!flags)
        return 0;
    for (i = 0; i < n; i++) {
        seg s = to_grid(f, pts[i], pts[(i + 1) % n]);
        count += walk(f, s, 0, flags);
    }
    /* Rows whose centre line y = iy + 0.5 lies within the vertical extent. */
    row0 = imax(0, ifloor(ylo - GADPP_REAL(0.5)));
    row1 = imin(f->height - 1, ifloor(yhi - GADPP_REAL(0.5)));
    if (xhi < GADPP_REAL(0.0) || xlo > (gadpp_real)w)
        row1 = -1;
    for (iy = row0; iy <= row1; iy++) {
        gadpp_real yc = (gadpp_real)iy + GADPP_REAL(0.5);
        gadpp_real prev = -FIELD_COORD_MAX * GADPP_REAL(2.0);
        int parity = 0;
        /* Crossings in increasing x by repeated selection: a row meets a
         * simple polygon only a few times, so this is O(n) per crossing and
         * needs no buffer. */
        for (;;) {
            gadpp_real next = FIELD_COORD_MAX * GADPP_REAL(2.0);
            int mult = 0, j;
            for (j = 0; j < n; j++) {
                const gadpp_vec2 *p = &pts[j], *q = &pts[(j + 1) % n];
                gadpp_real py = (p->y - f->origin.y) * inv, qy = (q->y - f->origin.y) * inv;
                gadpp_real px, qx, x;
                /* Half-open rule: a vertex on the line counts for one edge. */
                if ((py > yc) == (qy > yc))
                    continue;
                px = (p->x - f->origin.x) * inv;
                qx = (q->x - f->origin.x) * inv;
                x = px + (yc - py) * (qx - px) / (qy - py);
                if (x <= prev)
                    continue;
                if (x < next) {
                    next = x;
                    mult = 1;
                } else if (x == next) {
                    mult++;
                }
            }
            if (!mult)
                break;
            if (parity) {
                /* Centres ix + 0.5 strictly between prev and next. */
                int c0 = imax(0, ifloor(prev - GADPP_REAL(0.5)) + 1);
                int c1 = imin(w - 1, iceil(next - GADPP_REAL(0.5)) - 1);
                uint8_t *c = f->cells + iy * w;
                int ix;
                for (ix = c0; ix <= c1; ix++) {
                    if ((c[ix] & flags) != flags) {
                        c[ix] |= flags;
                        count++;
                    }
                }
            }
            parity ^= mult & 1;
            prev = next;
        }
    }
    return count;
}

/*
 * A cell touches the disc iff its square meets it. The disc's part within
 * row iy's band spans x in [cx - w, cx + w] with w the half chord at the
 * band's point nearest the centre, so the row's cells are those whose
 * x-interval meets that span (widened by the slack).
 */
int gadpp_field_fill_circle(gadpp_field *f, gadpp_vec2 center, gadpp_real radius, uint8_t flags)
{
    gadpp_real inv, cx, cy, r, eps, mag;
    int iy, row0, row1, count = 0, w = f->width;

    if (!gadpp_vec2_finite(center) || !gadpp_isfinite(radius) || radius < GADPP_REAL(0.0))
        return GADPP_ERR_INVAL;
    inv = GADPP_REAL(1.0) / f->resolution;
    cx = (center.x - f->origin.x) * inv;
    cy = (center.y - f->origin.y) * inv;
    r = radius * inv;
    if (!grid_coord_ok(cx) || !grid_coord_ok(cy) || !grid_coord_ok(r))
        return GADPP_ERR_INVAL;
    if (!flags)
        return 0;
    mag = gadpp_maxr(gadpp_fabs(cx), gadpp_fabs(cy));
    eps = FIELD_EPS_ULPS * GADPP_REAL_EPS * (GADPP_REAL(1.0) + mag + r);
    row0 = imax(0, iceil(cy - r - eps) - 1);
    row1 = imin(f->height - 1, ifloor(cy + r + eps));
    for (iy = row0; iy <= row1; iy++) {
        gadpp_real dy = GADPP_REAL(0.0), hw, y0 = (gadpp_real)iy, y1 = y0 + GADPP_REAL(1.0);
        int c0, c1, ix;
        uint8_t *c = f->cells + iy * w;
        if (cy < y0)
            dy = y0 - cy;
        else if (cy > y1)
            dy = cy - y1;
        hw = r * r - dy * dy;
        hw = hw > GADPP_REAL(0.0) ? gadpp_sqrt(hw) : GADPP_REAL(0.0);
        c0 = imax(0, iceil(cx - hw - eps) - 1);
        c1 = imin(w - 1, ifloor(cx + hw + eps));
        for (ix = c0; ix <= c1; ix++) {
            if ((c[ix] & flags) != flags) {
                c[ix] |= flags;
                count++;
            }
        }
    }
    return count;
}

/* ---- clearance: exact Euclidean distance transform ---- */

/*
 * Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions"
 * (2012): the squared EDT is separable, d2(x,y) = min_y' [ g(x,y') + (y-y')^2 ]
 * with g the 1-D transform of each row, and each 1-D pass is the lower
 * envelope of parabolas f(q) + (x-q)^2, built in one sweep. Here all of it is
 * in integers, so the squared centre-to-centre distances are exact: the
 * envelope's breakpoints are compared as floor divisions, not float
 * quotients. Cells beyond the edge are blocked, which is a blocked position
 * at -1 and at n on every line (nearer than any other outside cell), and it
 * keeps every value finite after the first pass.
 *
 * From squared distance D^2 (cells) to clearance: every point of the nearest
 * blocked square lies within half its diagonal, res/sqrt(2), of its centre,
 * so distance-to-square >= D*res - res/sqrt(2) by the triangle inequality,
 * for that square and for every farther one. Subtracting only res/2 would
 * overstate beside a diagonal neighbour (true 0.707 res, D - 1/2 = 0.914).
 * The exact distance to the square with the nearest centre is at most
 * D*res - res/2, so the bound is low by at most (sqrt 2 - 1)/2 res. To keep
 * float rounding from overstating, D*res is shrunk by 8 ulps and the
 * subtracted constant is rounded up.
 */
#define EDT_INF INT32_MAX
#define FIELD_HALF_DIAG GADPP_REAL(0.70710684)  /* > 1/sqrt(2) in float and double */

/* Last integer x at which parabola q (q < p) is <= parabola p. */
static int32_t edt_sep(const int32_t *f, int32_t q, int32_t p)
{
    int32_t num = (f[p + 1] + p * p) - (f[q + 1] + q * q);
    int32_t den = 2 * (p - q);
    int32_t s = num / den;
    if (num % den != 0 && num < 0)
        s--;
    return s;
}

/* f[j] is the value at position j - 1, for positions -1..n (f[0] and f[n+1]
 * are the blocked outside); EDT_INF entries are skipped. d receives the
 * squared distances at stride `stride` for positions 0..n-1. v and z hold
 * n + 2 entries each. */
static void edt_1d(const int32_t *f, int n, int32_t *d, int stride, int32_t *v, int32_t *z)
{
    int32_t p;
    int k = 0, x;
    v[0] = -1;
    z[0] = INT32_MIN;
    for (p = 0; p <= n; p++) {
        int32_t s;
        if (f[p + 1] == EDT_INF)
            continue;
        for (;;) {
            s = edt_sep(f, v[k], p);
            if (s + 1 <= z[k]) {
                k--;   /* never below 0: z[0] is INT32_MIN */
                continue;
            }
            break;
        }
        k++;
        v[k] = p;
        z[k] = s + 1;
    }
    {
        int top = k;
        k = 0;
        for (x = 0; x < n; x++) {
            int32_t dx;
            while (k < top && z[k + 1] <= x)
                k++;
            dx = x - v[k];
            d[x * stride] = dx * dx + f[v[k] + 1];
        }
    }
}

/* Rounds a scratch pointer up to `align` bytes (a power of two). */
static void *align_up(void *p, size_t align)
{
    uintptr_t u = (uintptr_t)p;
    return (void *)((u + (align - 1)) & ~(uintptr_t)(align - 1));
}

#define FIELD_ALIGN 8   /* covers int32_t and double */

size_t gadpp_field_clearance_scratch_size(const gadpp_field *f)
{
    size_t cells = (size_t)f->width * (size_t)f->height;
    size_t line = (size_t)(f->width > f->height ? f->width : f->height) + 2;
    return (cells + 3 * line) * sizeof(int32_t) + FIELD_ALIGN;
}

int gadpp_field_clearance(const gadpp_field *f, uint8_t mask, gadpp_real *dist,
                          size_t dist_len, void *scratch, size_t scratch_len)
{
    int32_t *g, *line, *v, *z;
    int w, h, ix, iy;
    size_t n, lw;
    gadpp_real res, shrink, sub;

    if (!f || !f->cells || !dist || !scratch)
        return GADPP_ERR_INVAL;
    w = f->width;
    h = f->height;
    n = (size_t)w * (size_t)h;
    if (dist_len < n || scratch_len < gadpp_field_clearance_scratch_size(f))
        return GADPP_ERR_NOSPC;
    lw = (size_t)(w > h ? w : h) + 2;
    g = (int32_t *)align_up(scratch, FIELD_ALIGN);
    line = g + n;
    v = line + lw;
    z = v + lw;

    /* Pass 1, along x: blocked cells are 0, the rest unreachable. */
    for (iy = 0; iy < h; iy++) {
        const uint8_t *c = f->cells + (size_t)iy * (size_t)w;
        line[0] = 0;
        line[w + 1] = 0;
        for (ix = 0; ix < w; ix++)
            line[ix + 1] = (c[ix] & mask) ? 0 : EDT_INF;
        edt_1d(line, w, g + (size_t)iy * (size_t)w, 1, v, z);
    }
    /* Pass 2, along y, over the row results (all finite now). */
    for (ix = 0; ix < w; ix++) {
        line[0] = 0;
        line[h + 1] = 0;
        for (iy = 0; iy < h; iy++)
            line[iy + 1] = g[(size_t)iy * (size_t)w + (size_t)ix];
        edt_1d(line, h, g + ix, w, v, z);
    }

    res = f->resolution;
    shrink = res * (GADPP_REAL(1.0) - GADPP_REAL(8.0) * GADPP_REAL_EPS);
    sub = res * FIELD_HALF_DIAG * (GADPP_REAL(1.0) + GADPP_REAL(2.0) * GADPP_REAL_EPS);
    for (n = 0; n < (size_t)w * (size_t)h; n++) {
        gadpp_real d = gadpp_sqrt((gadpp_real)g[n]) * shrink - sub;
        dist[n] = d > GADPP_REAL(0.0) ? d : GADPP_REAL(0.0);
    }
    return 0;
}

/* Sets `flag` on cell i, counting it when it is new. */
static void mark(uint8_t *cells, size_t i, uint8_t flag, int *count)
{
    if ((cells[i] & flag) != flag) {
        cells[i] |= flag;
        (*count)++;
    }
}

/* The one inflation: the planner's own grid (planner.c) and the bench's
 * baselines (bench_plan.c) both come from here, so they search the same
 * cells. Cells are closed squares and the gap between two squares dx, dy
 * cells apart is sqrt(gx^2 + gy^2) cells, g = max(|d| - 1, 0): exact, so
 * a point anywhere in an unmarked cell keeps the radius. Only mask cells
 * with a free neighbour are stamped (the nearest mask square to any point
 * outside is always one of those); the rest are only flagged. No scratch:
 * the stamp costs (2r + 5)^2 cells per boundary cell, r in cells, which a
 * planning radius keeps small. */
int gadpp_field_inflate(gadpp_field *f, gadpp_real radius, uint8_t mask, uint8_t flag)
{
    uint8_t *cells;
    gadpp_real rr, r2;
    int w, h, k, x, y, dx, dy, count = 0;

    if (!f || !f->cells || !gadpp_isfinite(radius) || radius < GADPP_REAL(0.0)
        || (flag & mask) != 0)
        return GADPP_ERR_INVAL;
    if (!flag)
        return 0;
    cells = f->cells;
    w = f->width;
    h = f->height;
    rr = radius / f->resolution;
    /* Beyond the grid's size every cell lies within reach of its edge, so
     * a larger radius marks nothing more; the cap keeps k an int. */
    if (rr > (gadpp_real)(w + h))
        rr = (gadpp_real)(w + h);
    r2 = rr * rr;
    k = (int)rr + 2;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int border;
            if (!(cells[y * w + x] & mask))
                continue;
            mark(cells, (size_t)y * (size_t)w + (size_t)x, flag, &count);
            border = 0;
            for (dy = -1; dy <= 1 && !border; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int nx = x + dx, ny = y + dy;
                    if (nx >= 0 && ny >= 0 && nx < w && ny < h && !(cells[ny * w + nx] & mask)) {
                        border = 1;
                        break;
                    }
                }
            if (!border)
                continue;
            for (dy = -k; dy <= k; dy++) {
                int ny = y + dy, gy = (dy < 0 ? -dy : dy) - 1;
                if (ny < 0 || ny >= h)
                    continue;
                if (gy < 0)
                    gy = 0;
                for (dx = -k; dx <= k; dx++) {
                    int nx = x + dx, gx = (dx < 0 ? -dx : dx) - 1;
                    if (nx < 0 || nx >= w)
                        continue;
                    if (gx < 0)
                        gx = 0;
                    if ((gadpp_real)(gx * gx + gy * gy) < r2)
                        mark(cells, (size_t)ny * (size_t)w + (size_t)nx, flag, &count);
                }
            }
        }
    /* The outside of the grid is an obstacle too: cell x's gap to it is x
     * cells. Only the band of cells nearer than rr to an edge is visited. */
    for (y = 0; y < h; y++) {
        int gy = y < h - 1 - y ? y : h - 1 - y;
        if ((gadpp_real)gy < rr) {
            for (x = 0; x < w; x++)
                mark(cells, (size_t)y * (size_t)w + (size_t)x, flag, &count);
            continue;
        }
        for (x = 0; x < w && (gadpp_real)x < rr; x++)
            mark(cells, (size_t)y * (size_t)w + (size_t)x, flag, &count);
        for (x = w - 1; x >= 0 && (gadpp_real)(w - 1 - x) < rr; x--)
            mark(cells, (size_t)y * (size_t)w + (size_t)x, flag, &count);
    }
    return count;
}

/* ---- curves ---- */

typedef struct curve_check {
    const gadpp_field *f;
    gadpp_vec2 prev;
    int have_prev;
    uint8_t mask;
} curve_check;

/* Tests each flattening segment as it is produced, so a blocked curve stops
 * the subdivision at its first blocked segment and nothing is buffered.
 * The first point is tested only as the start of the first segment (a
 * curve has degree >= 1, so there is one): gadpp_field_polyline_free of
 * the flattening, and the planner's collision test. Testing it alone as
 * well would add a square of slack around it and nothing else: the
 * segment's walk visits every cell that contains it. */
static int curve_sink(void *ctx, gadpp_vec2 p)
{
    curve_check *cc = (curve_check *)ctx;
    if (cc->have_prev && !gadpp_field_segment_free(cc->f, cc->prev, p, cc->mask))
        return 1;
    cc->prev = p;
    cc->have_prev = 1;
    return 0;
}

/* A subcurve whose bounding box, widened as a segment's walk widens it,
 * lies inside the grid and covers no blocked cell has only free chords:
 * each chord's end points lie in the box (bezier_flat.h), its own slack is
 * at most the box's (to_grid's eps grows with the coordinates), and the
 * walk visits no cell outside [iceil(min - eps) - 1, ifloor(max + eps)] on
 * either axis. So skipping it changes no verdict, it only saves the
 * subdivision and the walks below it. Boxes of more than SKIP_CELLS cells
 * are split instead: their scan would cost more than the walks it saves,
 * and a big box is rarely free. */
#define SKIP_CELLS 256

static int curve_skip(void *ctx, const gadpp_vec2 *p, int n)
{
    curve_check *cc = (curve_check *)ctx;
    const gadpp_field *f = cc->f;
    gadpp_vec2 lo = p[0], hi = p[0];
    seg s;
    uint32_t m4;
    int i, x0, x1, y0, y1, x, y;
    for (i = 1; i < n; i++) {
        lo.x = gadpp_minr(lo.x, p[i].x);
        lo.y = gadpp_minr(lo.y, p[i].y);
        hi.x = gadpp_maxr(hi.x, p[i].x);
        hi.y = gadpp_maxr(hi.y, p[i].y);
    }
    s = to_grid(f, lo, hi);
    if (!seg_inside(f, &s))
        return 0;
    x0 = iceil(s.ax - s.eps) - 1;
    x1 = ifloor(s.bx + s.eps);
    y0 = iceil(s.ay - s.eps) - 1;
    y1 = ifloor(s.by + s.eps);
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > SKIP_CELLS)
        return 0;
    /* Four cells a load: the mask in every byte of a word (memcpy, since
     * a row need not be aligned; it compiles to one load). */
    m4 = (uint32_t)cc->mask * 0x01010101u;
    for (y = y0; y <= y1; y++) {
        const uint8_t *q = f->cells + (size_t)y * (size_t)f->width + x0;
        for (x = x0; x + 3 <= x1; x += 4, q += 4) {
            uint32_t w;
            gadpp_memcpy(&w, q, sizeof w);
            if (w & m4)
                return 0;
        }
        for (; x <= x1; x++, q++)
            if (*q & cc->mask)
                return 0;
    }
    cc->prev = p[n - 1];
    cc->have_prev = 1;
    return 1;
}

int gadpp_field_piece_free(const gadpp_field *f, const gadpp_vec2 *p, int n, gadpp_real tol,
                           uint8_t mask)
{
    curve_check cc;
    int rc;
    if (!f || !p || !gadpp_isfinite(tol) || !(tol > GADPP_REAL(0.0)))
        return GADPP_ERR_INVAL;
    if (n == 1)
        return gadpp_vec2_finite(p[0]) ? gadpp_field_segment_free(f, p[0], p[0], mask)
                                       : GADPP_ERR_INVAL;
    cc.f = f;
    cc.prev = gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    cc.have_prev = 0;
    cc.mask = mask;
    rc = gadpp_bezier_flatten_pruned(p, n, tol, 1, curve_sink, curve_skip, &cc);
    if (rc < 0)
        return rc;
    return rc == 0;
}

/* Piece by piece: a piece's flattening ends on its last control point
 * exactly (the right halves never touch it), which is where the next one
 * starts, so these are the chords of gadpp_curve_flatten's one polyline. */
int gadpp_field_curve_free(const gadpp_field *f, const gadpp_curve *c, gadpp_real tol, uint8_t mask)
{
    int pieces, k, rc;
    if (!f || !c || !gadpp_isfinite(tol) || !(tol > GADPP_REAL(0.0)))
        return GADPP_ERR_INVAL;
    pieces = gadpp_curve_pieces(c);
    if (pieces < 0)
        return pieces;
    for (k = 0; k < pieces; k++) {
        rc = gadpp_field_piece_free(f, c->ctrl + k * c->degree, c->degree + 1, tol, mask);
        if (rc != 1)
            return rc;
    }
    return 1;
}
