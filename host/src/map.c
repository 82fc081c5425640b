/*
 * map.c - the map model of gadpp_host/map.h: freeing, scaling, and loading,
 * which picks the format (extension, then the first word) and hands the
 * bytes to that format's reader: map_native.c, map_movingai.c (also the
 * .scen reader), map_tri.c, map_ros.c. Writing is in map_native.c,
 * rasterising into a core field in map_raster.c; what the readers share
 * (limits, obstacle arrays, point parsing) is here, declared in map_parse.h.
 *
 * Every loader parses a complete in-memory copy of the file, builds the map
 * in a local struct and hands it over only when the whole file was valid, so
 * a failure leaves the caller's struct empty and owning nothing.
 */
#include <gadpp_host/map.h>
#include "map_parse.h"
#include "map_ros.h"
#include "text.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---- what the readers share (map_parse.h) ----------------------------- */

int gadpp_host_map_add_polygon(gadpp_map *m, int *cap, const gadpp_map_point *pts, int n)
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

/* Parses tokens [first, first+2k) as k points. Returns 0, or -1 with the
 * message written for line `ln`. */
int gadpp_host_map_points(const gadpp_host_lines *L, int first, gadpp_map_point *out, int k,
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

int gadpp_host_lines_error(int rc, const gadpp_host_lines *L, const char *name, char *err, size_t errlen)
{
    if (rc == -2)
        return gadpp_host_err(err, errlen, name, L->lineno, "NUL byte in a text file (binary data?)");
    return gadpp_host_err(err, errlen, name, L->lineno, "out of memory");
}

/* ---- the model ---------------------------------------------------------- */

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

/* ---- loading ------------------------------------------------------------ */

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
    case GADPP_MAP_NATIVE: rc = gadpp_host_map_parse_native(name, buf, len, &tmp, err, errlen); break;
    case GADPP_MAP_MOVINGAI: rc = gadpp_host_map_parse_movingai(name, buf, len, &tmp, err, errlen); break;
    case GADPP_MAP_TRI: rc = gadpp_host_map_parse_tri(name, buf, len, &tmp, err, errlen); break;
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
