/*
 * map_raster.c - gadpp_map_to_field: a map's polygons, circles and grid
 * drawn into a core field (gadpp/field.h) of a chosen resolution.
 */
#include <gadpp_host/map.h>
#include "map_parse.h"
#include "text.h"

#include <gadpp/error.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
