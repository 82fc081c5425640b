/*
 * map_tri.c - the CTU `.tri` triangle soup (maps/FORMAT.md), behind
 * gadpp_map_parse / gadpp_map_load.
 */
#include <gadpp_host/map.h>
#include <gadpp_host/polygon.h>
#include "map_parse.h"
#include "text.h"

#include <math.h>

int gadpp_host_map_parse_tri(const char *name, const char *buf, size_t len, gadpp_map *m,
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
        if (gadpp_host_map_points(&L, 0, t, 3, name, "triangle", err, errlen))
            goto fail;
        if (fabs(gadpp_polygon_area2(t, 3)) < 1e-12) {
            gadpp_host_err(err, errlen, name, L.lineno, "degenerate triangle (zero area)");
            goto fail;
        }
        if (gadpp_host_map_add_polygon(m, &pcap, t, 3)) {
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
        gadpp_host_lines_error(rc, &L, name, err, errlen);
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
