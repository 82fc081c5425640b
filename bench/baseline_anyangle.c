/*
 * baseline_anyangle.c - A* polyline, Theta* and the visibility-graph optimum
 * (baseline.h). One binary heap serves both any-angle searches.
 *
 * Distances are accumulated in double: the baselines are the yardstick, so
 * their own rounding should be far below anything they measure. Positions
 * are gadpp_vec2 (the field's real type) because that is what the segment
 * query takes; a corner of a 512-cell grid is exact in float.
 */
#include "baseline.h"

#include <gadpp/astar.h>
#include <gadpp/error.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

void gadpp_baseline_path_free(gadpp_baseline_path *p)
{
    if (!p)
        return;
    free(p->pts);
    memset(p, 0, sizeof *p);
}

/* ---- a binary min-heap of (key, node) with lazy deletion ---- */

typedef struct bl_item {
    double key;
    int32_t node;
} bl_item;

typedef struct bl_heap {
    bl_item *a;
    size_t n, cap;
} bl_heap;

static int heap_push(bl_heap *h, double key, int32_t node)
{
    size_t i;
    if (h->n == h->cap) {
        size_t cap = h->cap ? 2 * h->cap : 1024;
        bl_item *na = realloc(h->a, cap * sizeof *na);
        if (!na)
            return GADPP_ERR_NOSPC;
        h->a = na;
        h->cap = cap;
    }
    i = h->n++;
    while (i > 0) {
        size_t up = (i - 1) / 2;
        if (h->a[up].key <= key)
            break;
        h->a[i] = h->a[up];
        i = up;
    }
    h->a[i].key = key;
    h->a[i].node = node;
    return 0;
}

static bl_item heap_pop(bl_heap *h)
{
    bl_item top = h->a[0], last = h->a[--h->n];
    size_t i = 0;
    for (;;) {
        size_t c = 2 * i + 1;
        if (c >= h->n)
            break;
        if (c + 1 < h->n && h->a[c + 1].key < h->a[c].key)
            c++;
        if (h->a[c].key >= last.key)
            break;
        h->a[i] = h->a[c];
        i = c;
    }
    if (h->n)
        h->a[i] = last;
    return top;
}

/* ---- common checks ---- */

static double dist(gadpp_vec2 a, gadpp_vec2 b)
{
    double dx = (double)a.x - (double)b.x, dy = (double)a.y - (double)b.y;
    return sqrt(dx * dx + dy * dy);
}

/* Start and goal: inside, on free cells. Writes their cell indices. */
static int check_ends(const gadpp_field *f, uint8_t mask, gadpp_vec2 start, gadpp_vec2 goal,
                      int *si, int *gi)
{
    int sx, sy, gx, gy;
    if (!f || !f->cells || mask == 0 || !isfinite(start.x) || !isfinite(start.y) ||
        !isfinite(goal.x) || !isfinite(goal.y))
        return GADPP_ERR_INVAL;
    if (gadpp_field_cell_of(f, start, &sx, &sy) < 0 || gadpp_field_cell_of(f, goal, &gx, &gy) < 0)
        return GADPP_ERR_RANGE;
    if ((gadpp_field_get(f, sx, sy) & mask) || (gadpp_field_get(f, gx, gy) & mask))
        return GADPP_ERR_BLOCKED;
    *si = sy * f->width + sx;
    *gi = gy * f->width + gx;
    return 0;
}

static int blocked(const gadpp_field *f, int x, int y, uint8_t mask)
{
    return (gadpp_field_get(f, x, y) & mask) != 0;
}

/* ---- A* ---- */

int gadpp_baseline_astar(const gadpp_field *f, uint8_t mask, gadpp_vec2 start, gadpp_vec2 goal,
                         gadpp_baseline_path *out)
{
    gadpp_astar a;
    gadpp_astar_stats st;
    size_t wsz;
    void *ws = NULL;
    int32_t *cells = NULL;
    int si, gi, rc, n, i;

    if (!out)
        return GADPP_ERR_INVAL;
    memset(out, 0, sizeof *out);
    rc = check_ends(f, mask, start, goal, &si, &gi);
    if (rc < 0)
        return rc;
    wsz = gadpp_astar_workspace_size(f->width, f->height, 0);
    ws = malloc(wsz);
    if (!ws)
        return GADPP_ERR_NOSPC;
    rc = gadpp_astar_init(&a, f, mask, 0, ws, wsz);
    if (rc == 0)
        rc = gadpp_astar_search(&a, si % f->width, si / f->width, gi % f->width, gi / f->width, &st);
    if (rc < 0)
        goto done;
    cells = malloc((size_t)st.n_cells * sizeof *cells);
    out->pts = malloc((size_t)(st.n_cells > 2 ? st.n_cells : 2) * sizeof *out->pts);
    if (!cells || !out->pts) {
        rc = GADPP_ERR_NOSPC;
        goto done;
    }
    n = gadpp_astar_path(&a, cells, st.n_cells);
    if (n < 0) {
        rc = n;
        goto done;
    }
    out->pts[0] = start;
    for (i = 1; i + 1 < n; i++)
        out->pts[i] = gadpp_field_cell_center(f, cells[i] % f->width, cells[i] / f->width);
    out->pts[n > 1 ? n - 1 : 1] = goal;
    out->n = n > 1 ? n : 2;
    /* The polyline's own length: between cell centres exactly the octile
     * count MovingAI lists, and honest about off-centre ends. */
    out->length = 0;
    for (i = 1; i < out->n; i++)
        out->length += dist(out->pts[i - 1], out->pts[i]);
    out->expanded = st.expanded;
    rc = 0;
done:
    free(ws);
    free(cells);
    if (rc < 0)
        gadpp_baseline_path_free(out);
    return rc;
}

/* Walks parents from `last` back to a node without one; fills out->pts
 * start first. pos(i) gives node i's position. */
typedef gadpp_vec2 (*pos_fn)(const void *ctx, int32_t node);

static int build_path(const int32_t *parent, int32_t last, pos_fn pos, const void *ctx,
                      gadpp_baseline_path *out)
{
    int n = 0, i;
    int32_t v;
    for (v = last; v >= 0; v = parent[v])
        n++;
    out->pts = malloc((size_t)n * sizeof *out->pts);
    if (!out->pts)
        return GADPP_ERR_NOSPC;
    out->n = n;
    for (v = last, i = n - 1; v >= 0; v = parent[v], i--)
        out->pts[i] = pos(ctx, v);
    return 0;
}

/* ---- Theta* ---- */

typedef struct theta_ctx {
    const gadpp_field *f;
    int si, gi;
    gadpp_vec2 start, goal;
} theta_ctx;

static gadpp_vec2 theta_pos(const void *vctx, int32_t i)
{
    const theta_ctx *c = vctx;
    if (i == c->si)
        return c->start;
    if (i == c->gi)
        return c->goal;
    return gadpp_field_cell_center(c->f, i % c->f->width, i / c->f->width);
}

int gadpp_baseline_theta(const gadpp_field *f, uint8_t mask, gadpp_vec2 start, gadpp_vec2 goal,
                         gadpp_baseline_path *out)
{
    static const int DX[8] = {1, -1, 0, 0, 1, 1, -1, -1};
    static const int DY[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    theta_ctx c;
    bl_heap heap = {NULL, 0, 0};
    double *g = NULL;
    int32_t *parent = NULL;
    uint8_t *closed = NULL;
    size_t ncell;
    int si, gi, rc, w;
    long i;

    if (!out)
        return GADPP_ERR_INVAL;
    memset(out, 0, sizeof *out);
    rc = check_ends(f, mask, start, goal, &si, &gi);
    if (rc < 0)
        return rc;
    c.f = f;
    c.si = si;
    c.gi = gi;
    c.start = start;
    c.goal = goal;
    w = f->width;
    if (si == gi) {
        /* One free cell holds both: a closed square is convex. */
        out->pts = malloc(2 * sizeof *out->pts);
        if (!out->pts)
            return GADPP_ERR_NOSPC;
        out->pts[0] = start;
        out->pts[1] = goal;
        out->n = 2;
        out->length = dist(start, goal);
        return 0;
    }
    ncell = (size_t)f->width * (size_t)f->height;
    g = malloc(ncell * sizeof *g);
    parent = malloc(ncell * sizeof *parent);
    closed = calloc(ncell, 1);
    if (!g || !parent || !closed) {
        rc = GADPP_ERR_NOSPC;
        goto done;
    }
    for (i = 0; i < (long)ncell; i++) {
        g[i] = HUGE_VAL;
        parent[i] = -1;
    }
    g[si] = 0;
    rc = heap_push(&heap, dist(start, goal), si);
    while (rc == 0) {
        bl_item it;
        int s, sx, sy, k;
        gadpp_vec2 ps;
        if (heap.n == 0) {
            rc = GADPP_ERR_NOPATH;
            break;
        }
        it = heap_pop(&heap);
        s = it.node;
        if (closed[s])
            continue;
        closed[s] = 1;
        out->expanded++;
        if (s == gi)
            break;
        sx = s % w;
        sy = s / w;
        ps = theta_pos(&c, s);
        for (k = 0; k < 8 && rc == 0; k++) {
            int nx = sx + DX[k], ny = sy + DY[k], n, p = parent[s];
            gadpp_vec2 pn;
            double gn;
            if (blocked(f, nx, ny, mask))
                continue;
            n = ny * w + nx;
            if (closed[n])
                continue;
            pn = theta_pos(&c, n);
            if (p >= 0 && (out->los_checks++, gadpp_field_segment_free(f, theta_pos(&c, p), pn, mask))) {
                gn = g[p] + dist(theta_pos(&c, p), pn);
            } else {
                /* The grid step itself. Between two centres the segment
                 * query is exactly the no-corner-cutting rule; from an
                 * off-centre start or to an off-centre goal it is not. */
                if (s == si || n == gi) {
                    out->los_checks++;
                    if (!gadpp_field_segment_free(f, ps, pn, mask))
                        continue;
                } else if (k >= 4 && (blocked(f, nx, sy, mask) || blocked(f, sx, ny, mask))) {
                    continue;
                }
                p = s;
                gn = g[s] + dist(ps, pn);
            }
            if (gn < g[n]) {
                g[n] = gn;
                parent[n] = p;
                rc = heap_push(&heap, gn + dist(pn, goal), n);
            }
        }
    }
    if (rc == 0)
        rc = build_path(parent, gi, theta_pos, &c, out);
    if (rc == 0)
        out->length = g[gi];
done:
    free(heap.a);
    free(g);
    free(parent);
    free(closed);
    if (rc < 0) {
        long e = out->expanded, l = out->los_checks;
        gadpp_baseline_path_free(out);
        out->expanded = e;
        out->los_checks = l;
    }
    return rc;
}

/* ---- visibility graph over convex corners ---- */

#define VIS_BUCKET 8            /* cells per side of a corner bucket */
#define VIS_OFFSET (1.0 / 128)  /* corner offset into free space, cells */

typedef struct vis_ctx {
    int n;                      /* nodes: 0 start, 1 goal, 2.. corners */
    gadpp_vec2 *at;             /* searched position (corners offset) */
    gadpp_vec2 *exact;          /* exact corner (start/goal themselves) */
    double *lx, *ly;            /* position in cells from the origin: corners
                                   are integers, so the geometry tests below
                                   see exact collinearity */
    int8_t *bx, *by;            /* direction from a corner to its blocked cell */
    double slack;               /* rounding of start and goal, cells */
    int bw, bh;                 /* buckets */
    int *bstart;                /* CSR: corners of bucket b are bnode[bstart[b]..bstart[b+1]) */
    int32_t *bnode;
} vis_ctx;

static gadpp_vec2 vis_pos(const void *vctx, int32_t i)
{
    return ((const vis_ctx *)vctx)->at[i];
}

static void vis_free(vis_ctx *v)
{
    free(v->at);
    free(v->exact);
    free(v->lx);
    free(v->ly);
    free(v->bx);
    free(v->by);
    free(v->bstart);
    free(v->bnode);
}

/* Finds the convex corners and buckets them. */
static int vis_build(const gadpp_field *f, uint8_t mask, gadpp_vec2 start, gadpp_vec2 goal,
                     vis_ctx *v)
{
    int w = f->width, h = f->height, x, y, cap = 64, b;
    double res = f->resolution, off = VIS_OFFSET * res;
    memset(v, 0, sizeof *v);
    v->at = malloc((size_t)cap * sizeof *v->at);
    v->exact = malloc((size_t)cap * sizeof *v->exact);
    v->lx = malloc((size_t)cap * sizeof *v->lx);
    v->ly = malloc((size_t)cap * sizeof *v->ly);
    v->bx = malloc((size_t)cap);
    v->by = malloc((size_t)cap);
    if (!v->at || !v->exact || !v->lx || !v->ly || !v->bx || !v->by)
        return GADPP_ERR_NOSPC;
    {
        double mx = fabs((double)f->origin.x) + w * res, my = fabs((double)f->origin.y) + h * res;
        v->slack = 8 * GADPP_REAL_EPS * (mx + my) / res + 1e-9;
    }
    v->lx[0] = ((double)start.x - f->origin.x) / res;
    v->ly[0] = ((double)start.y - f->origin.y) / res;
    v->lx[1] = ((double)goal.x - f->origin.x) / res;
    v->ly[1] = ((double)goal.y - f->origin.y) / res;
    v->at[0] = v->exact[0] = start;
    v->at[1] = v->exact[1] = goal;
    v->bx[0] = v->by[0] = v->bx[1] = v->by[1] = 0;
    v->n = 2;
    /* Vertex (x, y) is the corner shared by cells (x-1..x, y-1..y). Those on
     * the grid's edge have outside (blocked) cells on two sides: never convex. */
    for (y = 1; y < h; y++) {
        for (x = 1; x < w; x++) {
            int q[4], k, nb = 0, which = -1;
            q[0] = blocked(f, x - 1, y - 1, mask);
            q[1] = blocked(f, x, y - 1, mask);
            q[2] = blocked(f, x - 1, y, mask);
            q[3] = blocked(f, x, y, mask);
            for (k = 0; k < 4; k++)
                if (q[k]) {
                    nb++;
                    which = k;
                }
            if (nb != 1)
                continue;
            if (v->n == cap) {
                void *p;
                cap *= 2;
                if (!(p = realloc(v->at, (size_t)cap * sizeof *v->at)))
                    return GADPP_ERR_NOSPC;
                v->at = p;
                if (!(p = realloc(v->exact, (size_t)cap * sizeof *v->exact)))
                    return GADPP_ERR_NOSPC;
                v->exact = p;
                if (!(p = realloc(v->lx, (size_t)cap * sizeof *v->lx)))
                    return GADPP_ERR_NOSPC;
                v->lx = p;
                if (!(p = realloc(v->ly, (size_t)cap * sizeof *v->ly)))
                    return GADPP_ERR_NOSPC;
                v->ly = p;
                if (!(p = realloc(v->bx, (size_t)cap)))
                    return GADPP_ERR_NOSPC;
                v->bx = p;
                if (!(p = realloc(v->by, (size_t)cap)))
                    return GADPP_ERR_NOSPC;
                v->by = p;
            }
            v->bx[v->n] = (int8_t)((which & 1) ? 1 : -1);
            v->by[v->n] = (int8_t)((which & 2) ? 1 : -1);
            v->lx[v->n] = x;
            v->ly[v->n] = y;
            v->exact[v->n].x = (gadpp_real)((double)f->origin.x + x * res);
            v->exact[v->n].y = (gadpp_real)((double)f->origin.y + y * res);
            v->at[v->n].x = (gadpp_real)((double)v->exact[v->n].x - v->bx[v->n] * off);
            v->at[v->n].y = (gadpp_real)((double)v->exact[v->n].y - v->by[v->n] * off);
            v->n++;
        }
    }
    v->bw = (w + VIS_BUCKET) / VIS_BUCKET;
    v->bh = (h + VIS_BUCKET) / VIS_BUCKET;
    v->bstart = calloc((size_t)v->bw * v->bh + 1, sizeof *v->bstart);
    v->bnode = malloc((size_t)v->n * sizeof *v->bnode);
    if (!v->bstart || !v->bnode)
        return GADPP_ERR_NOSPC;
    /* Counting sort of the corners by bucket (start and goal are not candidates). */
    for (b = 2; b < v->n; b++) {
        int cx = (int)v->lx[b], cy = (int)v->ly[b];
        v->bstart[(cy / VIS_BUCKET) * v->bw + cx / VIS_BUCKET + 1]++;
    }
    for (b = 0; b < v->bw * v->bh; b++)
        v->bstart[b + 1] += v->bstart[b];
    {
        int *fill = malloc((size_t)v->bw * v->bh * sizeof *fill);
        if (!fill)
            return GADPP_ERR_NOSPC;
        memcpy(fill, v->bstart, (size_t)v->bw * v->bh * sizeof *fill);
        for (b = 2; b < v->n; b++) {
            int cx = (int)v->lx[b], cy = (int)v->ly[b];
            v->bnode[fill[(cy / VIS_BUCKET) * v->bw + cx / VIS_BUCKET]++] = b;
        }
        free(fill);
    }
    return 0;
}

/* The geometry tests only prune: admitting an edge that is not needed
 * costs a line-of-sight query, rejecting a needed one loses the optimum.
 * Corners sit exactly on the lattice, but start and goal come in as
 * gadpp_real world points, off the lattice by up to v->slack cells of
 * rounding; near-degenerate cases within that slack (an off-centre start
 * almost in line with two corners) are admitted. */

/* The line through corner c along (dx, dy) (cells) does not enter c's
 * blocked cell: a taut path can only touch a corner tangentially. */
static int tangent_at(const vis_ctx *v, int c, double dx, double dy)
{
    return c < 2 || dx * dy * v->bx[c] * v->by[c] <= 2 * v->slack * (fabs(dx) + fabs(dy));
}

/* From parent p through corner u on to node w, a taut path keeps u's
 * blocked cell on the same side of both segments and turns towards it (or
 * goes straight on): otherwise the bend could be pulled tighter through
 * free space. The cell's direction from u is (bx, by). */
static int wraps(const vis_ctx *v, int p, int u, int w)
{
    double ax, ay, ox, oy, in_side, out_side, turn, e_in, e_out, e_turn;
    if (u < 2 || p < 0)
        return 1;
    ax = v->lx[u] - v->lx[p];
    ay = v->ly[u] - v->ly[p];
    ox = v->lx[w] - v->lx[u];
    oy = v->ly[w] - v->ly[u];
    in_side = ax * v->by[u] - ay * v->bx[u];
    out_side = ox * v->by[u] - oy * v->bx[u];
    turn = ax * oy - ay * ox;
    e_in = e_out = 4 * v->slack;
    e_turn = 2 * v->slack * (fabs(ax) + fabs(ay) + fabs(ox) + fabs(oy));
    if (fabs(in_side) <= e_in)
        return 1;
    if (in_side < 0) {
        in_side = -in_side;
        out_side = -out_side;
        turn = -turn;
    }
    return out_side > -e_out && turn >= -e_turn;
}

/* Distance from p to the interval [lo, hi]. */
static double gap(double p, double lo, double hi)
{
    return p < lo ? lo - p : p > hi ? p - hi : 0;
}

/* A lower bound on |u w| + |w goal| over the corners w of bucket (bx, by):
 * its vertices span VIS_BUCKET cells each way, its offset points one offset
 * more. */
static double box_reach(const gadpp_field *f, const vis_ctx *v, int bx, int by, gadpp_vec2 u,
                        gadpp_vec2 goal)
{
    double res = f->resolution, off = VIS_OFFSET * res;
    double x0 = f->origin.x + (double)bx * VIS_BUCKET * res - off;
    double x1 = f->origin.x + ((double)bx * VIS_BUCKET + VIS_BUCKET - 1) * res + off;
    double y0 = f->origin.y + (double)by * VIS_BUCKET * res - off;
    double y1 = f->origin.y + ((double)by * VIS_BUCKET + VIS_BUCKET - 1) * res + off;
    (void)v;
    return hypot(gap(u.x, x0, x1), gap(u.y, y0, y1)) + hypot(gap(goal.x, x0, x1), gap(goal.y, y0, y1));
}

/* Buckets [*b0, *b1] covering the world interval [lo, hi] along one axis. */
static void bucket_span(double lo, double hi, double origin, double res, int nb, int *b0, int *b1)
{
    double c0 = (lo - origin) / res / VIS_BUCKET, c1 = (hi - origin) / res / VIS_BUCKET;
    *b0 = c0 <= 0 ? 0 : c0 >= nb - 1 ? nb - 1 : (int)c0;
    *b1 = c1 <= 0 ? 0 : c1 >= nb - 1 ? nb - 1 : (int)c1;
}

/* A* over the corners (those with keep[node] set, or all when keep is
 * NULL) with every candidate pruned against `bound`. */
static int vis_search(const gadpp_field *f, uint8_t mask, const vis_ctx *v, double bound,
                      const uint8_t *keep, gadpp_baseline_path *out)
{
    bl_heap heap = {NULL, 0, 0};
    double *g = malloc((size_t)v->n * sizeof *g);
    int32_t *parent = malloc((size_t)v->n * sizeof *parent);
    uint8_t *closed = calloc((size_t)v->n, 1);
    double res = f->resolution;
    gadpp_vec2 goal = v->at[1];
    int rc = 0, i;

    if (!g || !parent || !closed) {
        rc = GADPP_ERR_NOSPC;
        goto done;
    }
    for (i = 0; i < v->n; i++) {
        g[i] = HUGE_VAL;
        parent[i] = -1;
    }
    g[0] = 0;
    rc = heap_push(&heap, dist(v->at[0], goal), 0);
    while (rc == 0) {
        bl_item it;
        int u, bx0, bx1, by0, by1, bxi, byi;
        gadpp_vec2 pu;
        double reach, cx, cy;
        if (heap.n == 0) {
            rc = GADPP_ERR_NOPATH;
            break;
        }
        it = heap_pop(&heap);
        u = it.node;
        if (closed[u])
            continue;
        closed[u] = 1;
        out->expanded++;
        if (u == 1)
            break;
        pu = v->at[u];
        /* The goal first: it needs no tangency at its end. */
        if (tangent_at(v, u, v->lx[1] - v->lx[u], v->ly[1] - v->ly[u]) &&
            wraps(v, parent[u], u, 1)) {
            double gn = g[u] + dist(pu, goal);
            if (gn < g[1]) {
                out->los_checks++;
                if (gadpp_field_segment_free(f, pu, goal, mask)) {
                    g[1] = gn;
                    parent[1] = u;
                    rc = heap_push(&heap, gn, 1);
                }
            }
        }
        /* Every corner w worth reaching from u lies in the ellipse
         * |uw| + |w goal| <= bound - g(u) with foci u and goal, hence in the
         * disc of that semi-major axis around the foci's midpoint. */
        reach = bound - g[u];
        if (reach < dist(pu, goal))
            continue;
        cx = 0.5 * ((double)pu.x + goal.x);
        cy = 0.5 * ((double)pu.y + goal.y);
        reach *= 0.5;
        bucket_span(cx - reach, cx + reach, f->origin.x, res, v->bw, &bx0, &bx1);
        bucket_span(cy - reach, cy + reach, f->origin.y, res, v->bh, &by0, &by1);
        for (byi = by0; byi <= by1 && rc == 0; byi++) {
            for (bxi = bx0; bxi <= bx1 && rc == 0; bxi++) {
                int b = byi * v->bw + bxi, k;
                if (v->bstart[b] == v->bstart[b + 1] ||
                    box_reach(f, v, bxi, byi, pu, goal) > bound - g[u])
                    continue;
                for (k = v->bstart[b]; k < v->bstart[b + 1] && rc == 0; k++) {
                    int wn = v->bnode[k];
                    gadpp_vec2 pw = v->at[wn];
                    double dx, dy, duw, gn;
                    if (closed[wn] || wn == u || (keep && !keep[wn]))
                        continue;
                    duw = dist(pu, pw);
                    gn = g[u] + duw;
                    if (gn >= g[wn] || gn + dist(pw, goal) > bound)
                        continue;
                    /* Geometry tests on the exact corners: between offset
                     * ones an axis-parallel edge would tilt by 2 offsets. */
                    dx = v->lx[wn] - v->lx[u];
                    dy = v->ly[wn] - v->ly[u];
                    if (!tangent_at(v, u, dx, dy) || !tangent_at(v, wn, dx, dy) ||
                        !wraps(v, parent[u], u, wn))
                        continue;
                    out->los_checks++;
                    if (!gadpp_field_segment_free(f, pu, pw, mask))
                        continue;
                    g[wn] = gn;
                    parent[wn] = u;
                    rc = heap_push(&heap, gn + dist(pw, goal), wn);
                }
            }
        }
    }
    if (rc == 0)
        rc = build_path(parent, 1, vis_pos, v, out);
    if (rc == 0) {
        int32_t a;
        out->length = 0;
        for (a = 1; parent[a] >= 0; a = parent[a])
            out->length += dist(v->exact[a], v->exact[parent[a]]);
    }
done:
    free(heap.a);
    free(g);
    free(parent);
    free(closed);
    return rc;
}

/* Searches the full graph under `bound` (a free path's length, or
 * infinite), dropping the bound if it proves too small. */
static int vis_full(const gadpp_field *f, uint8_t mask, const vis_ctx *v, double bound,
                    gadpp_baseline_path *out)
{
    int rc = vis_search(f, mask, v, bound, NULL, out);
    if (rc == GADPP_ERR_NOPATH && isfinite(bound)) {
        long e = out->expanded, l = out->los_checks;
        memset(out, 0, sizeof *out);
        rc = vis_search(f, mask, v, HUGE_VAL, NULL, out);
        out->expanded += e;
        out->los_checks += l;
    }
    return rc;
}

/* The bound a free path of this length gives the offset-corner search: the
 * offsets make searched paths up to a few offsets longer than exact ones. */
static double bound_of(const gadpp_field *f, double length)
{
    if (!(length > 0) || !isfinite(length))
        return HUGE_VAL;
    return length * (1 + 1e-6) + 8 * VIS_OFFSET * f->resolution;
}

static void keep_failed(gadpp_baseline_path *out, int rc)
{
    if (rc < 0) {
        long e = out->expanded, l = out->los_checks;
        gadpp_baseline_path_free(out);
        out->expanded = e;
        out->los_checks = l;
    }
}

int gadpp_baseline_visibility(const gadpp_field *f, uint8_t mask, gadpp_vec2 start,
                              gadpp_vec2 goal, double upper_bound, gadpp_baseline_path *out)
{
    vis_ctx v;
    int si, gi, rc;

    if (!out)
        return GADPP_ERR_INVAL;
    memset(out, 0, sizeof *out);
    rc = check_ends(f, mask, start, goal, &si, &gi);
    if (rc < 0)
        return rc;
    rc = vis_build(f, mask, start, goal, &v);
    if (rc == 0)
        rc = vis_full(f, mask, &v, bound_of(f, upper_bound), out);
    vis_free(&v);
    keep_failed(out, rc);
    return rc;
}
