/*
 * astar.c - 8-connected grid A* with integer costs and caller memory.
 *
 * Per-cell node, W = 3 or 4 bytes little-endian (node_bytes):
 *   top bit     closed
 *   the rest    g, the cost from the start in units of 1/408 cell
 * All ones marks a cell the search has not reached. The parent is not
 * stored: it is the first neighbour, in DX/DY order, that is closed, can be
 * stepped from legally and has g(parent) + step = g(cell). Costs are exact
 * integers, so such a neighbour always exists on the closed set, each step
 * back lowers g, and the walk ends at the start. W = 3 when the longest
 * possible path (every cell once, all diagonal) fits in 23 bits, i.e. up to
 * ~14500 cells: a 100 x 100 grid then searches in 30 KB plus the open list
 * on a Cortex-M4F.
 *
 * The heuristic is the octile distance in the same integer units; with
 * integer edge costs it is consistent, so a closed cell is final and is never
 * reopened.
 *
 * The open list is a binary min-heap of (f, cell) pairs. When a cell's g
 * improves, a new pair is pushed and the old one stays behind as a stale
 * entry, recognised on pop (the cell is closed, or its f no longer matches).
 * Ties in f prefer the larger g (the deeper cell), read from the node, which
 * for a stale entry may since have changed: that reorders only entries with
 * equal f, so the heap stays a valid min-heap on f and A* stays optimal.
 */
#include <gadpp/astar.h>
#include "util.h"

static const int DX[8] = { 1, 0, -1, 0, 1, -1, -1, 1 };
static const int DY[8] = { 0, 1, 0, -1, 1, 1, -1, -1 };

static int node_bytes(size_t cells)
{
    return cells * GADPP_ASTAR_DIAGONAL < 0x7fffffu ? 3 : 4;
}

static uint32_t node_get(const gadpp_astar *a, uint32_t i)
{
    const uint8_t *p = a->node + (size_t)i * (size_t)a->node_bytes;
    uint32_t v = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16);
    return a->node_bytes == 4 ? v | ((uint32_t)p[3] << 24) : v;
}

static void node_set(gadpp_astar *a, uint32_t i, uint32_t v)
{
    uint8_t *p = a->node + (size_t)i * (size_t)a->node_bytes;
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    if (a->node_bytes == 4)
        p[3] = (uint8_t)(v >> 24);
}

static uint32_t unseen(const gadpp_astar *a) { return a->node_bytes == 4 ? 0xffffffffu : 0xffffffu; }
static uint32_t closed_bit(const gadpp_astar *a) { return a->node_bytes == 4 ? 0x80000000u : 0x800000u; }
static uint32_t cost_max(const gadpp_astar *a) { return closed_bit(a) - 2u; }
static uint32_t node_cost(const gadpp_astar *a, uint32_t n) { return n & (closed_bit(a) - 1u); }

static uint32_t octile(int ax, int ay, int bx, int by)
{
    uint32_t dx = (uint32_t)(ax > bx ? ax - bx : bx - ax);
    uint32_t dy = (uint32_t)(ay > by ? ay - by : by - ay);
    uint32_t lo = dx < dy ? dx : dy, hi = dx < dy ? dy : dx;
    return GADPP_ASTAR_STRAIGHT * (hi - lo) + GADPP_ASTAR_DIAGONAL * lo;
}

size_t gadpp_astar_workspace_size(int width, int height, int open_max)
{
    size_t cells;
    if (width <= 0 || height <= 0 || open_max < 0)
        return 0;
    cells = (size_t)width * (size_t)height;
    if (open_max == 0 || (size_t)open_max > cells)
        open_max = (int)cells;
    return ((cells * (size_t)node_bytes(cells) + 3u) & ~(size_t)3u)
           + (size_t)open_max * 2 * sizeof(uint32_t) + sizeof(uint32_t); /* alignment slack */
}

int gadpp_astar_init(gadpp_astar *a, const gadpp_field *field, uint8_t mask,
                     int open_max, void *workspace, size_t workspace_len)
{
    size_t cells, need;
    uintptr_t p;
    if (!a || !field || !field->cells || !workspace || mask == 0 || open_max < 0
        || field->width <= 0 || field->height <= 0)
        return GADPP_ERR_INVAL;
    cells = (size_t)field->width * (size_t)field->height;
    if (cells > 0x7fffffffu / 2)
        return GADPP_ERR_INVAL;
    need = gadpp_astar_workspace_size(field->width, field->height, open_max);
    if (workspace_len < need)
        return GADPP_ERR_NOSPC;
    if (open_max == 0 || (size_t)open_max > cells)
        open_max = (int)cells;
    p = ((uintptr_t)workspace + 3u) & ~(uintptr_t)3u;
    a->field = field;
    a->mask = mask;
    a->node_bytes = node_bytes(cells);
    a->node = (uint8_t *)p;
    a->heap = (uint32_t *)(p + ((cells * (size_t)a->node_bytes + 3u) & ~(size_t)3u));
    a->heap_cap = open_max;
    a->heap_len = 0;
    a->start = -1;
    a->goal = -1;
    a->expanded = 0;
    return 0;
}

/* Heap order: smaller f first, then larger g. The f test is spelled out
 * at each use (HEAP_LESS), so that only ties pay for a call: GCC's -Os
 * keeps heap_less out of line, and most comparisons are decided by f. */
static int heap_tie_less(const gadpp_astar *a, const uint32_t *e1, const uint32_t *e2)
{
    return node_cost(a, node_get(a, e1[1])) > node_cost(a, node_get(a, e2[1]));
}
#define HEAP_LESS(a, e1, e2) ((e1)[0] != (e2)[0] ? (e1)[0] < (e2)[0] : heap_tie_less(a, e1, e2))

static void heap_swap(uint32_t *h, int i, int j)
{
    uint32_t t0 = h[2 * i], t1 = h[2 * i + 1];
    h[2 * i] = h[2 * j];
    h[2 * i + 1] = h[2 * j + 1];
    h[2 * j] = t0;
    h[2 * j + 1] = t1;
}

static void sift_up(gadpp_astar *a, int i)
{
    uint32_t *h = a->heap;
    while (i > 0) {
        int parent = (i - 1) / 2;
        if (!HEAP_LESS(a, h + 2 * i, h + 2 * parent))
            break;
        heap_swap(h, i, parent);
        i = parent;
    }
}

static void sift_down(gadpp_astar *a, int i)
{
    uint32_t *h = a->heap;
    int n = a->heap_len;
    for (;;) {
        int l = 2 * i + 1, r = l + 1, m = i;
        if (l < n && HEAP_LESS(a, h + 2 * l, h + 2 * m))
            m = l;
        if (r < n && HEAP_LESS(a, h + 2 * r, h + 2 * m))
            m = r;
        if (m == i)
            break;
        heap_swap(h, i, m);
        i = m;
    }
}

/* Drops the entries of closed cells and superseded f values, then restores
 * the heap (Floyd's bottom-up build). At most one live entry per open cell
 * remains, and at push time at least one cell (the one just popped) is
 * closed, so a capacity of width*height always leaves room. */
static void heap_compact(gadpp_astar *a)
{
    int w = a->field->width, gx = a->goal % w, gy = a->goal / w;
    int i, k = 0;
    for (i = 0; i < a->heap_len; i++) {
        uint32_t f = a->heap[2 * i], c = a->heap[2 * i + 1], n = node_get(a, c);
        if (n & closed_bit(a))
            continue;
        if (node_cost(a, n) + octile((int)(c % (uint32_t)w), (int)(c / (uint32_t)w), gx, gy) != f)
            continue;
        a->heap[2 * k] = f;
        a->heap[2 * k + 1] = c;
        k++;
    }
    a->heap_len = k;
    for (i = k / 2 - 1; i >= 0; i--)
        sift_down(a, i);
}

static int heap_push(gadpp_astar *a, uint32_t f, uint32_t cell)
{
    if (a->heap_len == a->heap_cap) {
        heap_compact(a);
        if (a->heap_len == a->heap_cap)
            return GADPP_ERR_NOSPC;
    }
    a->heap[2 * a->heap_len] = f;
    a->heap[2 * a->heap_len + 1] = cell;
    a->heap_len++;
    sift_up(a, a->heap_len - 1);
    return 0;
}

static uint32_t heap_pop(gadpp_astar *a, uint32_t *f)
{
    uint32_t c = a->heap[1];
    *f = a->heap[0];
    a->heap_len--;
    if (a->heap_len > 0) {
        a->heap[0] = a->heap[2 * a->heap_len];
        a->heap[1] = a->heap[2 * a->heap_len + 1];
        sift_down(a, 0);
    }
    return c;
}

static int blocked(const gadpp_astar *a, int x, int y)
{
    const gadpp_field *f = a->field;
    if (x < 0 || y < 0 || x >= f->width || y >= f->height)
        return 1;
    return (f->cells[(size_t)y * (size_t)f->width + (size_t)x] & a->mask) != 0;
}

int gadpp_astar_search(gadpp_astar *a, int sx, int sy, int gx, int gy,
                       gadpp_astar_stats *st)
{
    const gadpp_field *f;
    size_t cells;
    int w, rc;

    if (!a || !a->node)
        return GADPP_ERR_INVAL;
    f = a->field;
    w = f->width;
    a->start = -1;
    a->goal = -1;
    a->heap_len = 0;
    a->expanded = 0;
    if (sx < 0 || sy < 0 || gx < 0 || gy < 0 || sx >= w || gx >= w
        || sy >= f->height || gy >= f->height)
        return GADPP_ERR_RANGE;
    if (blocked(a, sx, sy) || blocked(a, gx, gy))
        return GADPP_ERR_BLOCKED;

    cells = (size_t)w * (size_t)f->height;
    /* unseen() is all ones in either width: one memset instead of a
     * byte-by-byte node_set per cell (a tenth of a 520 x 520 search). */
    gadpp_memset(a->node, 0xff, cells * (size_t)a->node_bytes);
    a->start = sy * w + sx;
    a->goal = gy * w + gx;
    node_set(a, (uint32_t)a->start, 0);
    rc = heap_push(a, octile(sx, sy, gx, gy), (uint32_t)a->start);
    if (rc < 0)
        return rc;

    while (a->heap_len > 0) {
        uint32_t fc, c = heap_pop(a, &fc), g;
        int cx, cy, d, nb[8];
        uint32_t n = node_get(a, c);
        if (n & closed_bit(a))
            continue;
        g = node_cost(a, n);
        cx = (int)(c % (uint32_t)w);
        cy = (int)(c / (uint32_t)w);
        if (g + octile(cx, cy, gx, gy) != fc)
            continue; /* stale: a cheaper entry for this cell came later */
        node_set(a, c, n | closed_bit(a));
        a->expanded++;
        if ((int)c == a->goal)
            break;
        /* The eight neighbours' blocked flags, read once: the diagonals'
         * corner test needs the straight ones again. Away from the edge
         * no bounds test is needed. */
        if (cx > 0 && cy > 0 && cx < w - 1 && cy < f->height - 1) {
            const uint8_t *cp = f->cells + c;
            nb[0] = (cp[1] & a->mask) != 0;
            nb[1] = (cp[w] & a->mask) != 0;
            nb[2] = (cp[-1] & a->mask) != 0;
            nb[3] = (cp[-w] & a->mask) != 0;
            nb[4] = (cp[w + 1] & a->mask) != 0;
            nb[5] = (cp[w - 1] & a->mask) != 0;
            nb[6] = (cp[-w - 1] & a->mask) != 0;
            nb[7] = (cp[-w + 1] & a->mask) != 0;
        } else {
            for (d = 0; d < 8; d++)
                nb[d] = blocked(a, cx + DX[d], cy + DY[d]);
        }
        for (d = 0; d < 8; d++) {
            int nx = cx + DX[d], ny = cy + DY[d];
            uint32_t ng, nc, old;
            if (nb[d])
                continue;
            /* No corner cutting: the straight neighbours (DX, 0) and
             * (0, DY) of a diagonal are 0 or 2 and 1 or 3. */
            if (d >= 4 && (nb[DX[d] > 0 ? 0 : 2] || nb[DY[d] > 0 ? 1 : 3]))
                continue;
            nc = (uint32_t)(ny * w + nx);
            old = node_get(a, nc);
            if (old != unseen(a) && (old & closed_bit(a)))
                continue;
            ng = g + (d >= 4 ? GADPP_ASTAR_DIAGONAL : GADPP_ASTAR_STRAIGHT);
            if (ng > cost_max(a))
                return GADPP_ERR_LIMIT;
            if (old != unseen(a) && node_cost(a, old) <= ng)
                continue;
            node_set(a, nc, ng);
            rc = heap_push(a, ng + octile(nx, ny, gx, gy), nc);
            if (rc < 0)
                return rc;
        }
    }
    {
        uint32_t n = node_get(a, (uint32_t)a->goal);
        if (n == unseen(a) || !(n & closed_bit(a))) {
            a->goal = -1;
            return GADPP_ERR_NOPATH;
        }
    }
    if (st) {
        long s = 0, dg = 0;
        int c = a->goal, count = 1;
        while (c != a->start) {
            int p = gadpp_astar_parent(a, c), ddx = c % w - p % w, ddy = c / w - p / w;
            if (ddx != 0 && ddy != 0)
                dg++;
            else
                s++;
            c = p;
            count++;
        }
        st->straight = s;
        st->diagonal = dg;
        /* One rounding per term instead of one per step. */
        st->length = ((gadpp_real)s + (gadpp_real)dg * GADPP_REAL(1.41421356237309505))
                     * f->resolution;
        st->expanded = a->expanded;
        st->n_cells = count;
    }
    return 0;
}

int gadpp_astar_parent(const gadpp_astar *a, int cell)
{
    int w, d, cx, cy;
    uint32_t n, g;
    if (!a || !a->node || a->start < 0 || cell < 0
        || (size_t)cell >= (size_t)a->field->width * (size_t)a->field->height
        || cell == a->start)
        return -1;
    n = node_get(a, (uint32_t)cell);
    if (n == unseen(a))
        return -1;
    g = node_cost(a, n);
    w = a->field->width;
    cx = cell % w;
    cy = cell / w;
    /* The neighbour the cell was reached from: stepping back along DX/DY. */
    for (d = 0; d < 8; d++) {
        int px = cx - DX[d], py = cy - DY[d];
        uint32_t pn, step = d >= 4 ? GADPP_ASTAR_DIAGONAL : GADPP_ASTAR_STRAIGHT;
        if (blocked(a, px, py))
            continue;
        if (d >= 4 && (blocked(a, px + DX[d], py) || blocked(a, px, py + DY[d])))
            continue;
        pn = node_get(a, (uint32_t)(py * w + px));
        if (pn == unseen(a) || !(pn & closed_bit(a)))
            continue;
        if (node_cost(a, pn) + step == g)
            return py * w + px;
    }
    return -1; /* not reached through a closed cell (an open frontier cell) */
}

int gadpp_astar_path(const gadpp_astar *a, int32_t *out, int cap)
{
    int count = 1, c, i;
    if (!a || a->goal < 0 || a->start < 0)
        return GADPP_ERR_NOPATH;
    if (!out || cap < 1)
        return GADPP_ERR_NOSPC;
    for (c = a->goal; c != a->start; c = gadpp_astar_parent(a, c))
        count++;
    if (count > cap)
        return GADPP_ERR_NOSPC;
    for (c = a->goal, i = count - 1; i >= 0; i--) {
        out[i] = c;
        c = gadpp_astar_parent(a, c);
    }
    return count;
}
