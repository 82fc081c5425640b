/*
 * map_movingai.c - MovingAI's two formats: the grid map (`type octile`,
 * behind gadpp_map_parse / gadpp_map_load) and the `.scen` benchmark
 * problems (gadpp_movingai_scen_*). maps/FORMAT.md.
 */
#include <gadpp_host/map.h>
#include "map_parse.h"
#include "text.h"

#include <stdlib.h>
#include <string.h>

/* ---- grid maps ---------------------------------------------------------- */

static int movingai_cell(char c, uint8_t *blocked)
{
    switch (c) {
    case '.': case 'G': case 'S':
        *blocked = 0;
        return 0;
    case '@': case 'O': case 'T': case 'W':
        *blocked = 1;
        return 0;
    default:
        return -1;
    }
}

int gadpp_host_map_parse_movingai(const char *name, const char *buf, size_t len, gadpp_map *m,
                                  char *err, size_t errlen)
{
    gadpp_host_lines L;
    int rc, stage = 0;    /* 0 type, 1 height/width, 2 rows */
    long w = -1, h = -1;
    int row = 0;

    gadpp_host_lines_init(&L, buf, len, 0);
    m->format = GADPP_MAP_MOVINGAI;
    m->resolution = 1.0;
    m->y_down = 1;
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        if (stage < 2) {
            if (L.ntok == 0)
                continue;
            if (stage == 0) {
                if (strcmp(L.tok[0], "type") || L.ntok != 2) {
                    gadpp_host_err(err, errlen, name, L.lineno, "expected `type octile` as the first line");
                    goto fail;
                }
                if (strcmp(L.tok[1], "octile")) {
                    gadpp_host_err(err, errlen, name, L.lineno, "unsupported map type \"%s\" (expected octile)", L.tok[1]);
                    goto fail;
                }
                stage = 1;
                continue;
            }
            if (!strcmp(L.tok[0], "height") || !strcmp(L.tok[0], "width")) {
                long *dst = L.tok[0][0] == 'h' ? &h : &w;
                if (L.ntok != 2) {
                    gadpp_host_err(err, errlen, name, L.lineno, "expected `%s N`", L.tok[0]);
                    goto fail;
                }
                if (*dst >= 0) {
                    gadpp_host_err(err, errlen, name, L.lineno, "duplicate `%s` line", L.tok[0]);
                    goto fail;
                }
                rc = gadpp_host_parse_int(L.tok[1], -2147483647L, 2147483647L, dst);
                if (rc) {
                    gadpp_host_err(err, errlen, name, L.lineno, "%s \"%s\" is not an integer", L.tok[0], L.tok[1]);
                    goto fail;
                }
                if (*dst < 1 || *dst > MAP_MAX_GRID_SIDE) {
                    gadpp_host_err(err, errlen, name, L.lineno, "%s %ld must be in [1, %d]", L.tok[0], *dst,
                                   MAP_MAX_GRID_SIDE);
                    goto fail;
                }
            } else if (!strcmp(L.tok[0], "map") && L.ntok == 1) {
                if (w < 0 || h < 0) {
                    gadpp_host_err(err, errlen, name, L.lineno, "`map` before both `height` and `width` were given");
                    goto fail;
                }
                m->grid = calloc((size_t)w * (size_t)h, 1);
                if (!m->grid) {
                    gadpp_host_err(err, errlen, name, L.lineno, "out of memory for a %ld x %ld grid", w, h);
                    goto fail;
                }
                m->grid_w = (int)w;
                m->grid_h = (int)h;
                stage = 2;
            } else {
                gadpp_host_err(err, errlen, name, L.lineno, "unexpected \"%s\" in the header (expected height, width, map)",
                               L.tok[0]);
                goto fail;
            }
            continue;
        }
        /* Grid rows: raw text, one character per cell. */
        if (row >= h) {
            if (L.line_len == 0 || L.ntok == 0)
                continue;       /* trailing blank lines */
            gadpp_host_err(err, errlen, name, L.lineno, "more than %ld grid rows", h);
            goto fail;
        }
        if ((long)L.line_len != w) {
            gadpp_host_err(err, errlen, name, L.lineno, "grid row %d has %lu cells, expected %ld", row,
                           (unsigned long)L.line_len, w);
            goto fail;
        }
        {
            long c;
            for (c = 0; c < w; c++) {
                uint8_t b;
                if (movingai_cell(L.line[c], &b)) {
                    unsigned char ch = (unsigned char)L.line[c];
                    if (ch >= 32 && ch < 127)
                        gadpp_host_err(err, errlen, name, L.lineno, "grid row %d column %ld: unknown terrain '%c'",
                                       row, c, ch);
                    else
                        gadpp_host_err(err, errlen, name, L.lineno, "grid row %d column %ld: unknown terrain byte 0x%02x",
                                       row, c, ch);
                    goto fail;
                }
                m->grid[(size_t)row * (size_t)w + (size_t)c] = b;
            }
        }
        row++;
    }
    if (rc < 0) {
        gadpp_host_lines_error(rc, &L, name, err, errlen);
        goto fail;
    }
    if (stage == 0) {
        gadpp_host_err(err, errlen, name, L.lineno > 0 ? L.lineno : 1, "empty file: expected `type octile`");
        goto fail;
    }
    if (stage == 1) {
        gadpp_host_err(err, errlen, name, L.lineno, "truncated header: no `map` line");
        goto fail;
    }
    if (row < h) {
        gadpp_host_err(err, errlen, name, L.lineno, "truncated grid: %d of %ld rows", row, h);
        goto fail;
    }
    m->width = (double)w;
    m->height = (double)h;
    gadpp_host_lines_free(&L);
    return 0;
fail:
    gadpp_host_lines_free(&L);
    return -1;
}

/* ---- .scen benchmark problems ------------------------------------------- */

int gadpp_movingai_scen_load(const char *path, gadpp_movingai_scen *s, char *err, size_t errlen)
{
    char *buf;
    size_t len;
    int rc;

    if (s)
        memset(s, 0, sizeof *s);
    if (!s)
        return gadpp_host_err(err, errlen, path ? path : "(null)", 0, "no scenario list to fill");
    if (gadpp_host_read_file(path, &buf, &len, err, errlen))
        return -1;
    rc = gadpp_movingai_scen_parse(path, buf, len, s, err, errlen);
    free(buf);
    return rc;
}

int gadpp_movingai_scen_parse(const char *path, const char *buf, size_t len, gadpp_movingai_scen *s,
                              char *err, size_t errlen)
{
    gadpp_host_lines L;
    int rc, header = 0, cap = 0;
    gadpp_movingai_scen tmp;

    if (!s)
        return gadpp_host_err(err, errlen, path, 0, "no scenario list to fill");
    memset(s, 0, sizeof *s);
    if (!buf)
        return gadpp_host_err(err, errlen, path, 0, "no data");
    memset(&tmp, 0, sizeof tmp);
    gadpp_host_lines_init(&L, buf, len, 0);
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        gadpp_movingai_scen_entry e;
        long v[7];
        double opt;
        int i;
        if (L.ntok == 0)
            continue;
        if (!header) {
            double ver;
            if (strcmp(L.tok[0], "version") || L.ntok != 2 || gadpp_host_parse_double(L.tok[1], &ver) || ver != 1.0) {
                gadpp_host_err(err, errlen, path, L.lineno, "expected `version 1` as the first line");
                goto fail;
            }
            header = 1;
            continue;
        }
        if (L.ntok != 9) {
            gadpp_host_err(err, errlen, path, L.lineno,
                           "expected 9 fields (bucket map width height sx sy gx gy optimal), found %d", L.ntok);
            goto fail;
        }
        for (i = 0; i < 7; i++) {
            int t = i == 0 ? 0 : i + 1;     /* skip the map name, field 1 */
            static const char *const what[7] = {"bucket", "map width", "map height", "start x", "start y",
                                                "goal x", "goal y"};
            if (gadpp_host_parse_int(L.tok[t], 0, MAP_MAX_GRID_SIDE, &v[i])) {
                gadpp_host_err(err, errlen, path, L.lineno, "%s \"%s\" is not an integer in [0, %d]", what[i], L.tok[t],
                               MAP_MAX_GRID_SIDE);
                goto fail;
            }
        }
        rc = gadpp_host_parse_double(L.tok[8], &opt);
        if (rc || opt < 0) {
            gadpp_host_err(err, errlen, path, L.lineno, "optimal length \"%s\" is not a finite non-negative number",
                           L.tok[8]);
            goto fail;
        }
        if (v[1] < 1 || v[2] < 1) {
            gadpp_host_err(err, errlen, path, L.lineno, "map size %ld x %ld must be positive", v[1], v[2]);
            goto fail;
        }
        if (v[3] >= v[1] || v[5] >= v[1] || v[4] >= v[2] || v[6] >= v[2]) {
            gadpp_host_err(err, errlen, path, L.lineno, "start (%ld,%ld) or goal (%ld,%ld) outside the %ld x %ld map",
                           v[3], v[4], v[5], v[6], v[1], v[2]);
            goto fail;
        }
        e.bucket = (int)v[0];
        e.map_w = (int)v[1];
        e.map_h = (int)v[2];
        e.start_x = (int)v[3];
        e.start_y = (int)v[4];
        e.goal_x = (int)v[5];
        e.goal_y = (int)v[6];
        e.optimal = opt;
        if (tmp.n == cap) {
            int ncap = cap ? cap * 2 : 256;
            gadpp_movingai_scen_entry *ne = realloc(tmp.entries, (size_t)ncap * sizeof *ne);
            if (!ne) {
                gadpp_host_err(err, errlen, path, L.lineno, "out of memory");
                goto fail;
            }
            tmp.entries = ne;
            cap = ncap;
        }
        tmp.entries[tmp.n++] = e;
    }
    if (rc < 0) {
        gadpp_host_lines_error(rc, &L, path, err, errlen);
        goto fail;
    }
    if (!header) {
        gadpp_host_err(err, errlen, path, 1, "empty file: expected `version 1`");
        goto fail;
    }
    if (tmp.n == 0) {
        gadpp_host_err(err, errlen, path, L.lineno, "no problems after the version line");
        goto fail;
    }
    gadpp_host_lines_free(&L);
    *s = tmp;
    return 0;
fail:
    gadpp_host_lines_free(&L);
    free(tmp.entries);
    return -1;
}

void gadpp_movingai_scen_free(gadpp_movingai_scen *s)
{
    if (!s)
        return;
    free(s->entries);
    s->entries = NULL;
    s->n = 0;
}
