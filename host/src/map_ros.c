/*
 * map_ros.c - ROS map_server maps: a YAML file naming a PGM image
 * (maps/FORMAT.md, "ROS map_server maps").
 *
 *   image: room.pgm            # relative to the YAML file's folder
 *   resolution: 0.05           # metres per pixel
 *   origin: [-10.0, -5.0, 0.0] # the lower-left pixel's corner: x, y (metres), yaw
 *   negate: 0
 *   occupied_thresh: 0.65
 *   free_thresh: 0.196
 *   mode: trinary              # optional: trinary or scale
 *
 * As map_server reads it: a pixel's occupancy is p = (255 - v) / 255 (v / 255
 * with negate 1, for an image of maxval 255; v / maxval in general); p >
 * occupied_thresh is an obstacle, p < free_thresh is free, anything between
 * is unknown. A planner must not route through what nobody has mapped, so
 * unknown cells block too. Row 0 of the image is the top of the map: pixel
 * (c, r) of an h-row image covers x in origin_x + [c, c+1] * resolution, y
 * in origin_y + [h-1-r, h-r] * resolution.
 *
 * The blocked pixels become disjoint rectangles in metres (the native
 * format's polygons, each side 1 % of a pixel inside the pixels' edges: see
 * add_rect), so every consumer of gadpp_map (fields, SVG, the native
 * writer, the robot's world) takes the map as it takes any other.
 *
 * Accepted images: binary (P5) and plain (P2) PGM, maxval 1..255. A yaw
 * other than 0 is refused: a rotated grid is not axis-aligned rectangles.
 */
#include "map_ros.h"
#include "text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* As map.c's: beyond these a map is a typo, and the products stay in range. */
#define ROS_MAX_SIDE 32768
#define ROS_MAX_EXTENT 1.0e6
/* How far each obstacle rectangle's sides come in, in pixels (add_rect). */
#define ROS_INSET 0.01

typedef struct ros_yaml {
    char image[1024];
    double resolution, origin[3], occupied, free_t;
    long negate;
    int line_image, line_resolution, line_origin, line_occupied, line_free, line_negate, line_mode;
} ros_yaml;

/* Strips one pair of matching quotes around v in place. */
static char *unquote(char *v)
{
    size_t n = strlen(v);
    if (n >= 2 && (v[0] == '"' || v[0] == '\'') && v[n - 1] == v[0]) {
        v[n - 1] = 0;
        return v + 1;
    }
    return v;
}

/* Cuts a YAML comment: '#' at the start or after a blank, outside quotes. */
static void cut_comment(char *s)
{
    char q = 0;
    size_t i;
    for (i = 0; s[i]; i++) {
        if (q) {
            if (s[i] == q)
                q = 0;
        } else if (s[i] == '"' || s[i] == '\'') {
            q = s[i];
        } else if (s[i] == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
            s[i] = 0;
            return;
        }
    }
}

static char *trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t')
        s++;
    e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r'))
        *--e = 0;
    return s;
}

/* "[x, y, yaw]": three finite numbers. */
static int parse_origin(char *v, double out[3])
{
    char *p, *tok, *save = NULL;
    int n = 0;
    size_t len = strlen(v);
    if (len < 2 || v[0] != '[' || v[len - 1] != ']')
        return -1;
    v[len - 1] = 0;
    p = v + 1;
    for (tok = strtok_r(p, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n == 3 || gadpp_host_parse_double(trim(tok), &out[n]))
            return -1;
        n++;
    }
    return n == 3 ? 0 : -1;
}

static int parse_yaml(const char *name, const char *buf, size_t len, ros_yaml *y, char *err,
                      size_t errlen)
{
    gadpp_host_lines L;
    int rc, last = 0;

    memset(y, 0, sizeof *y);
    gadpp_host_lines_init(&L, buf, len, 0);
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        char *line, *colon, *key, *v;
        int *seen;
        last = L.lineno;
        cut_comment(L.line);
        line = trim(L.line);
        if (!*line)
            continue;
        colon = strchr(line, ':');
        if (!colon) {
            gadpp_host_err(err, errlen, name, L.lineno, "expected `key: value`");
            goto fail;
        }
        *colon = 0;
        key = trim(line);
        v = trim(colon + 1);
        if (!strcmp(key, "image")) seen = &y->line_image;
        else if (!strcmp(key, "resolution")) seen = &y->line_resolution;
        else if (!strcmp(key, "origin")) seen = &y->line_origin;
        else if (!strcmp(key, "negate")) seen = &y->line_negate;
        else if (!strcmp(key, "occupied_thresh")) seen = &y->line_occupied;
        else if (!strcmp(key, "free_thresh")) seen = &y->line_free;
        else if (!strcmp(key, "mode")) seen = &y->line_mode;
        else {
            gadpp_host_err(err, errlen, name, L.lineno,
                           "unknown key \"%s\" (image, resolution, origin, negate, occupied_thresh, "
                           "free_thresh, mode)", key);
            goto fail;
        }
        if (*seen) {
            gadpp_host_err(err, errlen, name, L.lineno, "duplicate \"%s\" (first on line %d)", key, *seen);
            goto fail;
        }
        *seen = L.lineno;
        if (!*v) {
            gadpp_host_err(err, errlen, name, L.lineno, "\"%s\" has no value", key);
            goto fail;
        }
        if (seen == &y->line_image) {
            v = unquote(v);
            if (!*v || strlen(v) >= sizeof y->image) {
                gadpp_host_err(err, errlen, name, L.lineno, "image path is empty or too long");
                goto fail;
            }
            strcpy(y->image, v);
        } else if (seen == &y->line_origin) {
            if (parse_origin(v, y->origin)) {
                gadpp_host_err(err, errlen, name, L.lineno, "origin: expected [x, y, yaw], three numbers");
                goto fail;
            }
            if (fabs(y->origin[0]) > ROS_MAX_EXTENT || fabs(y->origin[1]) > ROS_MAX_EXTENT) {
                gadpp_host_err(err, errlen, name, L.lineno, "origin beyond %g m", ROS_MAX_EXTENT);
                goto fail;
            }
            if (y->origin[2] != 0) {
                gadpp_host_err(err, errlen, name, L.lineno,
                               "origin yaw %g: only 0 is supported (a rotated grid is not axis-aligned)",
                               y->origin[2]);
                goto fail;
            }
        } else if (seen == &y->line_negate) {
            if (gadpp_host_parse_int(v, 0, 1, &y->negate)) {
                gadpp_host_err(err, errlen, name, L.lineno, "negate \"%s\": expected 0 or 1", v);
                goto fail;
            }
        } else if (seen == &y->line_mode) {
            v = unquote(v);
            if (strcmp(v, "trinary") && strcmp(v, "scale")) {
                gadpp_host_err(err, errlen, name, L.lineno,
                               "mode \"%s\": only trinary and scale are read (raw stores occupancy "
                               "values, not an image)", v);
                goto fail;
            }
        } else {
            double *dst = seen == &y->line_resolution ? &y->resolution
                          : seen == &y->line_occupied ? &y->occupied : &y->free_t;
            if (gadpp_host_parse_double(v, dst)) {
                gadpp_host_err(err, errlen, name, L.lineno, "%s \"%s\" is not a number", key, v);
                goto fail;
            }
            if (dst == &y->resolution ? !(*dst > 0 && *dst <= 1000) : !(*dst >= 0 && *dst <= 1)) {
                gadpp_host_err(err, errlen, name, L.lineno, "%s %g out of range (%s)", key, *dst,
                               dst == &y->resolution ? "(0, 1000] m per pixel" : "[0, 1]");
                goto fail;
            }
        }
    }
    if (rc < 0) {
        gadpp_host_err(err, errlen, name, L.lineno, rc == -2 ? "a NUL byte: not a YAML text file"
                                                           : "out of memory");
        goto fail;
    }
    {
        static const char *const need[] = {"image", "resolution", "origin", "occupied_thresh",
                                           "free_thresh"};
        const int have[] = {y->line_image, y->line_resolution, y->line_origin, y->line_occupied,
                            y->line_free};
        size_t i;
        for (i = 0; i < sizeof need / sizeof need[0]; i++)
            if (!have[i]) {
                gadpp_host_err(err, errlen, name, last > 0 ? last : 1, "missing \"%s\"", need[i]);
                goto fail;
            }
    }
    if (!(y->free_t < y->occupied)) {
        gadpp_host_err(err, errlen, name, y->line_free,
                       "free_thresh %g must be below occupied_thresh %g (line %d)", y->free_t,
                       y->occupied, y->line_occupied);
        goto fail;
    }
    gadpp_host_lines_free(&L);
    return 0;
fail:
    gadpp_host_lines_free(&L);
    return -1;
}

/* ---- PGM -------------------------------------------------------------- */

typedef struct pgm_reader {
    const unsigned char *p;
    size_t len, pos;
    int line;
} pgm_reader;

/* Skips whitespace and '#' comments of the header, counting lines. */
static void pgm_skip(pgm_reader *r)
{
    while (r->pos < r->len) {
        unsigned char c = r->p[r->pos];
        if (c == '#') {
            while (r->pos < r->len && r->p[r->pos] != '\n')
                r->pos++;
        } else if (c == '\n') {
            r->line++;
            r->pos++;
        } else if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
            r->pos++;
        } else {
            return;
        }
    }
}

/* A decimal number of the header (or of a P2 body) in [lo, hi]: 0, or -1
 * when absent or not a number, -2 when out of range. */
static int pgm_int(pgm_reader *r, long lo, long hi, long *out)
{
    long v = 0;
    int digits = 0;
    pgm_skip(r);
    while (r->pos < r->len && r->p[r->pos] >= '0' && r->p[r->pos] <= '9') {
        if (v <= 100000000L)
            v = v * 10 + (r->p[r->pos] - '0');
        digits++;
        r->pos++;
    }
    if (!digits || (r->pos < r->len && !strchr(" \t\r\n\v\f#", r->p[r->pos])))
        return -1;
    *out = v;
    return v < lo || v > hi ? -2 : 0;
}

int gadpp_host_pgm_parse(const char *name, const unsigned char *buf, size_t len, gadpp_host_pgm *img,
                         char *err, size_t errlen)
{
    pgm_reader r = {buf, len, 0, 1};
    long w, h, maxv, v;
    size_t n, i;
    int plain, rc;

    memset(img, 0, sizeof *img);
    if (len < 2 || buf[0] != 'P' || (buf[1] != '5' && buf[1] != '2'))
        return gadpp_host_err(err, errlen, name, 1, "not a PGM image: expected P5 (binary) or P2 (plain)");
    plain = buf[1] == '2';
    r.pos = 2;
    if ((rc = pgm_int(&r, 1, ROS_MAX_SIDE, &w)) || (rc = pgm_int(&r, 1, ROS_MAX_SIDE, &h)) != 0) {
        return gadpp_host_err(err, errlen, name, r.line, rc == -2 ? "image side out of [1, %d]"
                                                                 : "bad width or height in the header",
                              ROS_MAX_SIDE);
    }
    if ((rc = pgm_int(&r, 1, 65535, &maxv)))
        return gadpp_host_err(err, errlen, name, r.line, "bad maxval in the header");
    if (maxv > 255)
        return gadpp_host_err(err, errlen, name, r.line, "maxval %ld: 16-bit images are not read (maxval <= 255)",
                              maxv);
    n = (size_t)w * (size_t)h;
    img->px = malloc(n);
    if (!img->px)
        return gadpp_host_err(err, errlen, name, r.line, "out of memory for %ld x %ld pixels", w, h);
    img->w = (int)w;
    img->h = (int)h;
    img->maxval = (int)maxv;
    if (plain) {
        for (i = 0; i < n; i++) {
            if ((rc = pgm_int(&r, 0, maxv, &v)) == -2) {
                gadpp_host_err(err, errlen, name, r.line, "pixel %lu: value above maxval %ld",
                               (unsigned long)i, maxv);
                goto fail;
            }
            if (rc) {
                gadpp_host_err(err, errlen, name, r.line, "pixel %lu of %lu: expected a number",
                               (unsigned long)i, (unsigned long)n);
                goto fail;
            }
            img->px[i] = (unsigned char)v;
        }
        pgm_skip(&r);
        if (r.pos < r.len) {
            gadpp_host_err(err, errlen, name, r.line, "data after the last of %lu pixels", (unsigned long)n);
            goto fail;
        }
        return 0;
    }
    /* P5: exactly one whitespace byte after maxval, then the raster. */
    if (r.pos >= r.len) {
        gadpp_host_err(err, errlen, name, r.line, "truncated: no pixel data after the header");
        goto fail;
    }
    r.pos++;
    if (r.len - r.pos < n) {
        gadpp_host_err(err, errlen, name, r.line, "truncated: %lu of %lu pixel bytes after the header",
                       (unsigned long)(r.len - r.pos), (unsigned long)n);
        goto fail;
    }
    if (r.len - r.pos > n) {
        gadpp_host_err(err, errlen, name, r.line, "%lu bytes after the %lu pixels (a second image?)",
                       (unsigned long)(r.len - r.pos - n), (unsigned long)n);
        goto fail;
    }
    for (i = 0; i < n; i++) {
        if (buf[r.pos + i] > maxv) {
            gadpp_host_err(err, errlen, name, r.line, "pixel %lu: value %d above maxval %ld", (unsigned long)i,
                           buf[r.pos + i], maxv);
            goto fail;
        }
        img->px[i] = buf[r.pos + i];
    }
    return 0;
fail:
    free(img->px);
    memset(img, 0, sizeof *img);
    return -1;
}

/* ---- the map ---------------------------------------------------------- */

typedef struct rect_sink {
    gadpp_map *m;
    int cap, h, failed;
    double res, ox, oy;
} rect_sink;

static void add_rect(void *ctx, int c0, int r0, int c1, int r1)
{
    rect_sink *s = ctx;
    gadpp_map_polygon *p;
    double x0, x1, y0, y1;
    if (s->failed)
        return;
    if (s->m->n_polygons == s->cap) {
        int ncap = s->cap ? s->cap * 2 : 64;
        gadpp_map_polygon *np = realloc(s->m->polygons, (size_t)ncap * sizeof *np);
        if (!np) {
            s->failed = 1;
            return;
        }
        s->m->polygons = np;
        s->cap = ncap;
    }
    p = &s->m->polygons[s->m->n_polygons];
    p->pts = malloc(4 * sizeof *p->pts);
    if (!p->pts) {
        s->failed = 1;
        return;
    }
    /* Image rows run down from the top: row r spans y in [h-1-r, h-r] cells.
     * Each side comes in by ROS_INSET of a pixel: the field's rasteriser is
     * conservative (closed cells, gadpp_field_fill_polygon), so a rectangle
     * exactly on pixel edges would also block every free neighbour of an
     * obstacle whenever the field's cells line up with the image's pixels,
     * closing doorways a pixel or two wide. 1 % of a pixel (0.5 mm at 5 cm)
     * is far below what a map's pixels resolve, and above float rounding
     * for fields within a kilometre. */
    x0 = s->ox + (c0 + ROS_INSET) * s->res;
    x1 = s->ox + (c1 + 1 - ROS_INSET) * s->res;
    y0 = s->oy + (s->h - 1 - r1 + ROS_INSET) * s->res;
    y1 = s->oy + (s->h - r0 - ROS_INSET) * s->res;
    p->pts[0].x = x0, p->pts[0].y = y0;
    p->pts[1].x = x1, p->pts[1].y = y0;
    p->pts[2].x = x1, p->pts[2].y = y1;
    p->pts[3].x = x0, p->pts[3].y = y1;
    p->n = 4;
    s->m->n_polygons++;
}

int gadpp_host_map_load_ros(const char *path, gadpp_map *m, char *err, size_t errlen)
{
    char *ybuf = NULL, *ibuf = NULL, *img_path = NULL;
    size_t ylen, ilen, i, n;
    ros_yaml y;
    gadpp_host_pgm img = {0, 0, 0, NULL};
    unsigned char *blocked = NULL;
    rect_sink sink;
    char ierr[512];
    int rc = -1;

    memset(m, 0, sizeof *m);
    if (gadpp_host_read_file(path, &ybuf, &ylen, err, errlen))
        return -1;
    if (parse_yaml(path, ybuf, ylen, &y, err, errlen))
        goto done;
    /* A relative image path is relative to the YAML file, as map_server has it. */
    if (y.image[0] == '/') {
        img_path = strdup(y.image);
    } else {
        const char *slash = strrchr(path, '/');
        size_t dir = slash ? (size_t)(slash - path) + 1 : 0;
        img_path = malloc(dir + strlen(y.image) + 1);
        if (img_path) {
            memcpy(img_path, path, dir);
            strcpy(img_path + dir, y.image);
        }
    }
    if (!img_path) {
        gadpp_host_err(err, errlen, path, y.line_image, "out of memory");
        goto done;
    }
    if (gadpp_host_read_file(img_path, &ibuf, &ilen, ierr, sizeof ierr) ||
        gadpp_host_pgm_parse(img_path, (const unsigned char *)ibuf, ilen, &img, ierr, sizeof ierr)) {
        gadpp_host_err(err, errlen, path, y.line_image, "image: %s", ierr);
        goto done;
    }
    if (img.w * y.resolution > ROS_MAX_EXTENT || img.h * y.resolution > ROS_MAX_EXTENT) {
        gadpp_host_err(err, errlen, path, y.line_resolution, "%d x %d pixels at %g m is beyond %g m",
                       img.w, img.h, y.resolution, ROS_MAX_EXTENT);
        goto done;
    }
    n = (size_t)img.w * (size_t)img.h;
    blocked = malloc(n);
    if (!blocked) {
        gadpp_host_err(err, errlen, path, 0, "out of memory");
        goto done;
    }
    for (i = 0; i < n; i++) {
        double p = (double)img.px[i] / img.maxval;
        if (!y.negate)
            p = 1.0 - p;
        /* free only below free_thresh; occupied and unknown both block */
        blocked[i] = !(p < y.free_t);
    }
    m->format = GADPP_MAP_ROS;
    gadpp_host_basename_noext(path, m->name, sizeof m->name);
    m->origin_x = y.origin[0];
    m->origin_y = y.origin[1];
    m->width = img.w * y.resolution;
    m->height = img.h * y.resolution;
    m->resolution = y.resolution;
    sink.m = m;
    sink.cap = 0;
    sink.h = img.h;
    sink.failed = 0;
    sink.res = y.resolution;
    sink.ox = y.origin[0];
    sink.oy = y.origin[1];
    if (gadpp_host_grid_rects(blocked, img.w, img.h, add_rect, &sink) || sink.failed) {
        gadpp_host_err(err, errlen, path, 0, "out of memory for the obstacles");
        gadpp_map_free(m);
        goto done;
    }
    rc = 0;
done:
    free(blocked);
    free(img.px);
    free(ibuf);
    free(img_path);
    free(ybuf);
    return rc;
}
