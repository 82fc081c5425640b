/*
 * polygon.c - segment crossing, the simple-polygon check and ear clipping
 * (see gadpp_host/polygon.h). No heap, no I/O: only arithmetic on the
 * caller's arrays.
 */
#include <gadpp_host/polygon.h>

#include <gadpp/error.h>

#include <math.h>

/* (b - o) x (c - o): > 0 when o, b, c turn counter-clockwise. */
static double cross3(const gadpp_map_point *o, const gadpp_map_point *b, const gadpp_map_point *c)
{
    return (b->x - o->x) * (c->y - o->y) - (b->y - o->y) * (c->x - o->x);
}

/* p, known to be on the line through a and b, lies within the segment. */
static int within(const gadpp_map_point *a, const gadpp_map_point *b, const gadpp_map_point *p)
{
    return fmin(a->x, b->x) <= p->x && p->x <= fmax(a->x, b->x) &&
           fmin(a->y, b->y) <= p->y && p->y <= fmax(a->y, b->y);
}

int gadpp_polygon_segments_cross(const gadpp_map_point *a, const gadpp_map_point *b,
                                 const gadpp_map_point *c, const gadpp_map_point *d)
{
    double d1 = cross3(a, b, c), d2 = cross3(a, b, d), d3 = cross3(c, d, a), d4 = cross3(c, d, b);
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

/* Closed segments ab and cd share at least one point. */
static int segments_meet(const gadpp_map_point *a, const gadpp_map_point *b,
                         const gadpp_map_point *c, const gadpp_map_point *d)
{
    if (gadpp_polygon_segments_cross(a, b, c, d))
        return 1;
    return (cross3(a, b, c) == 0 && within(a, b, c)) || (cross3(a, b, d) == 0 && within(a, b, d)) ||
           (cross3(c, d, a) == 0 && within(c, d, a)) || (cross3(c, d, b) == 0 && within(c, d, b));
}

static int fault(gadpp_polygon_where *where, gadpp_polygon_fault f, int a, int b)
{
    if (where) {
        where->fault = f;
        where->edge_a = a;
        where->edge_b = b;
    }
    return f == GADPP_POLYGON_SIMPLE;
}

int gadpp_polygon_check(const gadpp_map_point *pts, int n, gadpp_polygon_where *where)
{
    int i, j;
    if (!pts || n < 3)
        return fault(where, GADPP_POLYGON_SHORT, -1, -1);
    for (i = 0; i < n; i++)
        if (!isfinite(pts[i].x) || !isfinite(pts[i].y))
            return fault(where, GADPP_POLYGON_NOT_FINITE, i, -1);
    for (i = 0; i < n; i++) {
        const gadpp_map_point *a = &pts[i], *b = &pts[(i + 1) % n];
        if (a->x == b->x && a->y == b->y)
            return fault(where, GADPP_POLYGON_REPEAT, i, -1);
    }
    for (i = 0; i < n; i++)
        for (j = i + 2; j < n; j++) {
            const gadpp_map_point *a = &pts[i], *b = &pts[(i + 1) % n];
            const gadpp_map_point *c = &pts[j], *d = &pts[(j + 1) % n];
            if (i == 0 && j == n - 1)
                continue;   /* adjacent through the closing edge */
            if (gadpp_polygon_segments_cross(a, b, c, d))
                return fault(where, GADPP_POLYGON_CROSS, i, j);
            if (segments_meet(a, b, c, d))
                return fault(where, GADPP_POLYGON_TOUCH, i, j);
        }
    return fault(where, GADPP_POLYGON_SIMPLE, -1, -1);
}

const char *gadpp_polygon_fault_str(gadpp_polygon_fault f)
{
    switch (f) {
    case GADPP_POLYGON_SIMPLE: return "simple";
    case GADPP_POLYGON_SHORT: return "fewer than 3 vertices";
    case GADPP_POLYGON_NOT_FINITE: return "a coordinate is not finite";
    case GADPP_POLYGON_REPEAT: return "two consecutive vertices coincide";
    case GADPP_POLYGON_CROSS: return "two edges cross";
    case GADPP_POLYGON_TOUCH: return "two non-adjacent edges touch";
    }
    return "unknown fault";
}

double gadpp_polygon_area2(const gadpp_map_point *pts, int n)
{
    double a = 0;
    int i;
    for (i = 0; i < n; i++) {
        const gadpp_map_point *p = &pts[i], *q = &pts[(i + 1) % n];
        a += p->x * q->y - q->x * p->y;
    }
    return a;
}

int gadpp_polygon_triangulate(const gadpp_map_point *pts, int n, int *idx, int *tri)
{
    int left, i, j, guard = 0, made = 0;
    double area;
    if (!pts || !idx || !tri || n < 3)
        return GADPP_ERR_INVAL;
    area = gadpp_polygon_area2(pts, n);
    for (i = 0; i < n; i++)
        idx[i] = area >= 0 ? i : n - 1 - i;   /* counter-clockwise order */
    left = n;
    while (left > 3) {
        int found = 0;
        for (i = 0; i < left && !found; i++) {
            int ia = idx[(i + left - 1) % left], ib = idx[i], ic = idx[(i + 1) % left];
            const gadpp_map_point *a = &pts[ia], *b = &pts[ib], *c = &pts[ic];
            double cr = cross3(a, b, c);
            int ear = 1;
            if (cr < 0)
                continue;                      /* reflex vertex */
            if (cr > 0) {
                for (j = 0; j < left && ear; j++) {
                    const gadpp_map_point *p = &pts[idx[j]];
                    if (idx[j] == ia || idx[j] == ib || idx[j] == ic)
                        continue;
                    if (cross3(a, b, p) >= 0 && cross3(b, c, p) >= 0 && cross3(c, a, p) >= 0)
                        ear = 0;
                }
                if (ear) {
                    tri[3 * made + 0] = ia;
                    tri[3 * made + 1] = ib;
                    tri[3 * made + 2] = ic;
                    made++;
                }
            }
            if (ear) {
                /* Clip b; a collinear b goes without a triangle. */
                for (j = i; j + 1 < left; j++)
                    idx[j] = idx[j + 1];
                left--;
                found = 1;
            }
        }
        if (!found || ++guard > 4 * n)
            return GADPP_ERR_INVAL;
    }
    if (cross3(&pts[idx[0]], &pts[idx[1]], &pts[idx[2]]) > 0) {
        tri[3 * made + 0] = idx[0];
        tri[3 * made + 1] = idx[1];
        tri[3 * made + 2] = idx[2];
        made++;
    }
    return made;
}
