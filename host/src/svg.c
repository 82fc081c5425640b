/*
 * svg.c - the SVG writer (see svg.h).
 */
#include <gadpp_host/svg.h>
#include "text.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static double px(const gadpp_svg *s, double x)
{
    return s->margin + (x - s->x0) * s->scale;
}

static double py(const gadpp_svg *s, double y)
{
    return s->y_down ? s->margin + (y - s->y0) * s->scale : s->margin + (s->y0 + s->h - y) * s->scale;
}

/* A colour goes into an attribute verbatim, so only characters a CSS colour
 * can hold pass; a quote or an angle bracket would break the document. */
static const char *color(const char *c)
{
    size_t i;
    if (!c || !*c || strlen(c) > 40)
        return "#000000";
    for (i = 0; c[i]; i++) {
        char ch = c[i];
        if (!((ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
              ch == '#' || ch == '(' || ch == ')' || ch == ',' || ch == '.' || ch == ' ' || ch == '%'))
            return "#000000";
    }
    return c;
}

static double clamp01(double v)
{
    return !(v >= 0) ? 0 : v > 1 ? 1 : v;
}

static int ok(const gadpp_svg *s)
{
    return s && s->fp && !s->failed;
}

static void style_attrs(gadpp_svg *s, const gadpp_svg_style *st)
{
    if (!st) {
        fputs(" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"", s->fp);
        return;
    }
    fprintf(s->fp, " fill=\"%s\" stroke=\"%s\"", st->fill ? color(st->fill) : "none",
            st->stroke ? color(st->stroke) : "none");
    if (st->stroke)
        fprintf(s->fp, " stroke-width=\"%.3g\" stroke-linejoin=\"round\" stroke-linecap=\"round\"",
                st->width > 0 && isfinite(st->width) ? st->width : 1.0);
    if (st->dashed)
        fputs(" stroke-dasharray=\"6 4\"", s->fp);
    if (st->opacity < 1)
        fprintf(s->fp, " opacity=\"%.3g\"", clamp01(st->opacity));
}

int gadpp_svg_begin(gadpp_svg *s, const char *path, double x0, double y0, double w, double h,
                    int y_down, double px_wide, char *err, size_t errlen)
{
    double W, H;
    memset(s, 0, sizeof *s);
    if (!isfinite(x0) || !isfinite(y0) || !(w > 0) || !(h > 0) || !isfinite(w) || !isfinite(h))
        return gadpp_host_err(err, errlen, path, 0, "SVG window %g x %g at (%g,%g) is empty or not finite", w, h, x0, y0);
    if (!(px_wide >= 16 && px_wide <= 100000))
        return gadpp_host_err(err, errlen, path, 0, "SVG width %g px must be in [16, 100000]", px_wide);
    s->fp = fopen(path, "w");
    if (!s->fp)
        return gadpp_host_err(err, errlen, path, 0, "cannot write: %s", strerror(errno));
    s->x0 = x0;
    s->y0 = y0;
    s->w = w;
    s->h = h;
    s->y_down = y_down != 0;
    s->margin = 24;
    s->scale = (px_wide - 2 * s->margin) / w;
    W = px_wide;
    H = h * s->scale + 2 * s->margin + 16;   /* room for the caption */
    fprintf(s->fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                   "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                   "viewBox=\"0 0 %.0f %.0f\">\n"
                   "<rect x=\"0\" y=\"0\" width=\"%.0f\" height=\"%.0f\" fill=\"#ffffff\"/>\n"
                   "<defs><clipPath id=\"window\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/>"
                   "</clipPath></defs>\n",
            W, H, W, H, W, H, s->margin, s->margin, w * s->scale, h * s->scale);
    return 0;
}

int gadpp_svg_begin_map(gadpp_svg *s, const char *path, const gadpp_map *m, double px_wide,
                        char *err, size_t errlen)
{
    if (!m)
        return gadpp_host_err(err, errlen, path, 0, "no map");
    return gadpp_svg_begin(s, path, m->origin_x, m->origin_y, m->width, m->height, m->y_down, px_wide, err, errlen);
}

struct grid_ctx {
    gadpp_svg *s;
    double ox, oy;
};

static void grid_rect(void *ctx, int c0, int r0, int c1, int r1)
{
    const struct grid_ctx *g = ctx;
    const gadpp_svg *s = g->s;
    double xa = px(s, g->ox + c0), xb = px(s, g->ox + c1 + 1);
    double ya = py(s, g->oy + r0), yb = py(s, g->oy + r1 + 1);
    fprintf(s->fp, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/>\n", fmin(xa, xb), fmin(ya, yb),
            fabs(xb - xa), fabs(yb - ya));
}

void gadpp_svg_map(gadpp_svg *s, const gadpp_map *m)
{
    static const gadpp_svg_style obstacle = {"#333333", "#555555", 0.5, 1, 0};
    int i;
    char cap[128];
    if (!ok(s) || !m)
        return;
    fprintf(s->fp, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"#f4f1ea\" stroke=\"#000000\" "
                   "stroke-width=\"1.5\"/>\n",
            px(s, m->origin_x), fmin(py(s, m->origin_y), py(s, m->origin_y + m->height)), m->width * s->scale,
            m->height * s->scale);
    for (i = 0; i < m->n_polygons; i++)
        gadpp_svg_polygon(s, m->polygons[i].pts, m->polygons[i].n, &obstacle);
    for (i = 0; i < m->n_circles; i++)
        gadpp_svg_circle(s, m->circles[i].c.x, m->circles[i].c.y, m->circles[i].r, &obstacle);
    if (m->grid) {
        struct grid_ctx g;
        g.s = s;
        g.ox = m->origin_x;
        g.oy = m->origin_y;
        fputs("<g fill=\"#555555\" stroke=\"none\" shape-rendering=\"crispEdges\">\n", s->fp);
        if (gadpp_host_grid_rects(m->grid, m->grid_w, m->grid_h, grid_rect, &g))
            s->failed = 1;
        fputs("</g>\n", s->fp);
    }
    if (m->has_start) {
        gadpp_svg_points(s, &m->start, 1, 6, "#1a9850");
        gadpp_svg_label(s, m->start.x, m->start.y, "  S", "#1a9850", 13);
    }
    if (m->has_goal) {
        gadpp_svg_points(s, &m->goal, 1, 6, "#d73027");
        gadpp_svg_label(s, m->goal.x, m->goal.y, "  G", "#d73027", 13);
    }
    snprintf(cap, sizeof cap, "%s  (%g x %g)", m->name, m->width, m->height);
    if (ok(s)) {
        fprintf(s->fp, "<text x=\"%.2f\" y=\"%.2f\" font-family=\"sans-serif\" font-size=\"13\" fill=\"#000000\">",
                s->margin, s->h * s->scale + 2 * s->margin + 6);
        {
            const char *c;
            for (c = cap; *c; c++) {
                if (*c == '<')
                    fputs("&lt;", s->fp);
                else if (*c == '>')
                    fputs("&gt;", s->fp);
                else if (*c == '&')
                    fputs("&amp;", s->fp);
                else
                    fputc(*c, s->fp);
            }
        }
        fputs("</text>\n", s->fp);
    }
}

static void points_attr(gadpp_svg *s, const gadpp_map_point *pts, int n)
{
    int i;
    fputs(" points=\"", s->fp);
    for (i = 0; i < n; i++) {
        if (!isfinite(pts[i].x) || !isfinite(pts[i].y))
            continue;
        fprintf(s->fp, "%s%.2f,%.2f", i ? " " : "", px(s, pts[i].x), py(s, pts[i].y));
    }
    fputc('"', s->fp);
}

void gadpp_svg_polyline(gadpp_svg *s, const gadpp_map_point *pts, int n, const gadpp_svg_style *st)
{
    gadpp_svg_style line;
    if (!ok(s) || !pts || n < 2)
        return;
    line = st ? *st : (gadpp_svg_style){"#000000", NULL, 1, 1, 0};
    line.fill = NULL;
    fputs("<polyline", s->fp);
    points_attr(s, pts, n);
    style_attrs(s, &line);
    fputs("/>\n", s->fp);
}

void gadpp_svg_polygon(gadpp_svg *s, const gadpp_map_point *pts, int n, const gadpp_svg_style *st)
{
    if (!ok(s) || !pts || n < 3)
        return;
    fputs("<polygon", s->fp);
    points_attr(s, pts, n);
    style_attrs(s, st);
    fputs("/>\n", s->fp);
}

void gadpp_svg_circle(gadpp_svg *s, double x, double y, double r, const gadpp_svg_style *st)
{
    if (!ok(s) || !isfinite(x) || !isfinite(y) || !(r >= 0) || !isfinite(r))
        return;
    fprintf(s->fp, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"", px(s, x), py(s, y), r * s->scale);
    style_attrs(s, st);
    fputs("/>\n", s->fp);
}

void gadpp_svg_points(gadpp_svg *s, const gadpp_map_point *pts, int n, double r_px, const char *c)
{
    int i;
    if (!ok(s) || !pts)
        return;
    if (!(r_px > 0) || !isfinite(r_px))
        r_px = 3;
    fprintf(s->fp, "<g fill=\"%s\" stroke=\"#ffffff\" stroke-width=\"1\">\n", color(c));
    for (i = 0; i < n; i++)
        if (isfinite(pts[i].x) && isfinite(pts[i].y))
            fprintf(s->fp, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"/>\n", px(s, pts[i].x), py(s, pts[i].y), r_px);
    fputs("</g>\n", s->fp);
}

void gadpp_svg_label(gadpp_svg *s, double x, double y, const char *text, const char *c, double size_px)
{
    const unsigned char *p;
    if (!ok(s) || !text || !isfinite(x) || !isfinite(y))
        return;
    if (!(size_px > 0) || size_px > 500)
        size_px = 12;
    fprintf(s->fp, "<text x=\"%.2f\" y=\"%.2f\" font-family=\"sans-serif\" font-size=\"%.3g\" fill=\"%s\" "
                   "xml:space=\"preserve\">",
            px(s, x), py(s, y), size_px, color(c));
    for (p = (const unsigned char *)text; *p; p++) {
        if (*p == '<')
            fputs("&lt;", s->fp);
        else if (*p == '>')
            fputs("&gt;", s->fp);
        else if (*p == '&')
            fputs("&amp;", s->fp);
        else if (*p == '"')
            fputs("&quot;", s->fp);
        else if (*p < 0x20)
            fputc(' ', s->fp);     /* control characters are not XML */
        else
            fputc(*p, s->fp);
    }
    fputs("</text>\n", s->fp);
}

void gadpp_svg_scenario(gadpp_svg *s, const gadpp_scenario *sc, double t)
{
    static const char *const palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd",
                                          "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
    int i, j;
    char buf[96];
    if (!ok(s) || !sc)
        return;
    gadpp_svg_map(s, &sc->map);
    /* Sensing ranges reach past the field's edge: clip them to the window. */
    fputs("<g clip-path=\"url(#window)\">\n", s->fp);
    for (i = 0; i < sc->n_nodes; i++) {
        const gadpp_scn_node *n = &sc->nodes[i];
        const char *c = palette[n->cluster % (int)(sizeof palette / sizeof palette[0])];
        gadpp_svg_style range = {NULL, NULL, 0.8, 0.12, 0};
        range.stroke = c;
        range.fill = c;
        gadpp_svg_circle(s, n->x, n->y, sc->sense_range, &range);
    }
    fputs("</g>\n", s->fp);
    for (i = 0; i < sc->n_nodes; i++) {
        const gadpp_scn_node *n = &sc->nodes[i];
        const char *c = palette[n->cluster % (int)(sizeof palette / sizeof palette[0])];
        gadpp_map_point p;
        p.x = n->x;
        p.y = n->y;
        gadpp_svg_points(s, &p, 1, 3.5, c);
        snprintf(buf, sizeof buf, " %d", n->id);
        gadpp_svg_label(s, n->x, n->y, buf, c, 9);
    }
    for (i = 0; i < sc->n_obstacles; i++) {
        const gadpp_scn_obstacle *o = &sc->obstacles[i];
        gadpp_svg_style track = {"#b2182b", NULL, 1, 0.6, 1};
        gadpp_svg_style body = {"#67001f", "#d6604d", 1, 0.85, 0};
        double x, y;
        int present = gadpp_scn_obstacle_at(o, t, &x, &y, NULL, NULL);
        if (o->n_waypoints > 1) {
            gadpp_map_point *tr = malloc((size_t)o->n_waypoints * sizeof *tr);
            if (tr) {
                for (j = 0; j < o->n_waypoints; j++) {
                    tr[j].x = o->waypoints[j].x;
                    tr[j].y = o->waypoints[j].y;
                }
                gadpp_svg_polyline(s, tr, o->n_waypoints, &track);
                free(tr);
            }
        }
        if (!present) {
            body.fill = NULL;
            body.dashed = 1;
            body.opacity = 0.6;
        }
        if (o->shape == 0) {
            gadpp_svg_circle(s, x, y, o->radius, &body);
        } else {
            gadpp_map_point v[GADPP_SCN_MAX_VERTICES];
            for (j = 0; j < o->n_vertices; j++) {
                v[j].x = x + o->vertices[j].x;
                v[j].y = y + o->vertices[j].y;
            }
            gadpp_svg_polygon(s, v, o->n_vertices, &body);
        }
        snprintf(buf, sizeof buf, "o%d", o->id);
        gadpp_svg_label(s, x, y, buf, "#ffffff", 10);
    }
    {
        gadpp_svg_style robot = {"#1a9850", NULL, 1.5, 1, 0};
        gadpp_svg_circle(s, sc->start.x, sc->start.y, sc->robot_radius, &robot);
        gadpp_svg_points(s, &sc->start, 1, 5, "#1a9850");
        gadpp_svg_points(s, &sc->goal, 1, 5, "#d73027");
        gadpp_svg_label(s, sc->goal.x, sc->goal.y, "  G", "#d73027", 13);
    }
    /* Scenario names are one word of [^ #], but may hold '<' or '&'. */
    snprintf(buf, sizeof buf, "%s, t = %.1f s", strpbrk(sc->name, "<>&\"") ? "scenario" : sc->name, t);
    fprintf(s->fp, "<text x=\"%.2f\" y=\"%.2f\" font-family=\"sans-serif\" font-size=\"13\" "
                   "text-anchor=\"end\">%s</text>\n",
            s->w * s->scale + s->margin, s->h * s->scale + 2 * s->margin + 6, buf);
}

int gadpp_svg_end(gadpp_svg *s, char *err, size_t errlen)
{
    int bad;
    if (!s || !s->fp)
        return gadpp_host_err(err, errlen, "svg", 0, "drawing was not begun");
    fputs("</svg>\n", s->fp);
    bad = ferror(s->fp) || s->failed;
    if (fclose(s->fp) != 0)
        bad = 1;
    s->fp = NULL;
    if (bad)
        return gadpp_host_err(err, errlen, "svg", 0, "write failed");
    return 0;
}
