/* soakgen.c - see soakgen.h. */
#include "soakgen.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <gadpp_host/map.h>

typedef struct gen_map {
    const char *file;       /* relative to maps_dir */
    const char *name;
    double duration;
    const char *robot;      /* the scenario's robot line after "robot" */
    double robot_radius;
    const char *sensing;
    double heartbeat;
    const char *sensors;
    double x0, y0, x1, y1;  /* where obstacle centres may go */
    int min_obs, max_obs;
    double r_min, r_max, v_min, v_max;
    int keep_moving;        /* 1: loop/bounce only, a corridor is never closed for good */
} gen_map;

/* The robot, sensing and sensor lines follow the shipped scenarios of the
 * same maps (paper-50.scn, hidden-u-dynamic.scn), so soak runs test the
 * configurations the paper's figures use. */
static const gen_map k_maps[] = {
    {"scenarios/field-50.map", "field-50", 120, "radius 0.3 speed 2.0 accel 1.0 turn 2.0", 0.3,
     "range 10 period 0.5 noise 0.1 pdetect 0.95", 2.0,
     "grid 4 4 clusters 2 2 over 0 0 50 50", 0, 0, 50, 50, 3, 8, 0.8, 3.0, 0.3, 1.2, 0},
    {"Hidden_U.map", "Hidden_U", 150, "radius 0.3 speed 1.5 accel 1.0 turn 2.0", 0.3,
     "range 8 period 0.5 noise 0.1 pdetect 0.95", 1.0, "grid 4 4 clusters 2 2",
     1, 1, 34, 29.2, 1, 4, 0.4, 1.2, 0.2, 0.8, 1},
    {"Geometry.map", "Geometry", 120, "radius 0.3 speed 1.5 accel 1.0 turn 2.0", 0.3,
     "range 6 period 0.5 noise 0.05 pdetect 0.95", 1.0, "grid 4 4 clusters 2 2",
     1, 1, 19, 19, 1, 3, 0.3, 0.8, 0.2, 0.6, 1},
};

typedef struct rng { uint64_t s; } rng;

static double uni(rng *g)
{
    uint64_t x = g->s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    g->s = x;
    return (double)((x * 0x2545F4914F6CDD1DULL) >> 11) * (1.0 / 9007199254740992.0);
}
static double range(rng *g, double lo, double hi) { return lo + (hi - lo) * uni(g); }
static int irange(rng *g, int lo, int hi) { return lo + (int)(uni(g) * (hi - lo + 1)); }

double soak_seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy, u = 0;
    if (l2 > 0) {
        u = ((px - ax) * dx + (py - ay) * dy) / l2;
        u = u < 0 ? 0 : u > 1 ? 1 : u;
    }
    return hypot(px - (ax + u * dx), py - (ay + u * dy));
}

typedef struct out { char *buf; size_t len, n; int overflow; } out;

static void put(out *o, const char *fmt, ...)
{
    va_list ap;
    int k;
    if (o->overflow)
        return;
    va_start(ap, fmt);
    k = vsnprintf(o->buf + o->n, o->len - o->n, fmt, ap);
    va_end(ap);
    if (k < 0 || (size_t)k >= o->len - o->n)
        o->overflow = 1;
    else
        o->n += (size_t)k;
}

#define MAX_WP 6

int soak_gen(unsigned seed, const char *maps_dir, char *buf, size_t len, soak_gen_info *info,
             char *err, size_t errlen)
{
    static const char *motions[] = {"once", "loop", "bounce"};
    const gen_map *gm;
    gadpp_map map;
    char path[1024];
    rng g;
    out o = {buf, len, 0, 0};
    soak_gen_info inf;
    int i, n_obs, id = 0;

    if (seed == 0) {
        snprintf(err, errlen, "seed 0: seeds start at 1");
        return -1;
    }
    if (len == 0) {
        snprintf(err, errlen, "no room for the scenario text");
        return -1;
    }
    gm = seed % 5 == 0 ? &k_maps[1] : seed % 5 == 3 ? &k_maps[2] : &k_maps[0];
    snprintf(path, sizeof path, "%s/%s", maps_dir, gm->file);
    if (gadpp_map_load(path, &map, err, errlen))
        return -1;
    if (!map.has_start || !map.has_goal) {
        snprintf(err, errlen, "%s: the map has no start or goal", path);
        gadpp_map_free(&map);
        return -1;
    }
    /* Mixing the seed keeps neighbouring seeds' streams unrelated. */
    g.s = (uint64_t)seed * 0x9E3779B97F4A7C15ULL ^ 0xD1B54A32D192ED03ULL;
    for (i = 0; i < 8; i++)
        uni(&g);

    memset(&inf, 0, sizeof inf);
    snprintf(inf.map, sizeof inf.map, "%s", gm->name);
    inf.duration = gm->duration;
    put(&o, "gadpp-scenario 1\n# gadpp-soakgen seed %u: %s, random dynamic obstacles\n", seed,
        gm->name);
    put(&o, "name soak-%u\nmap %s\nduration %g\n", seed, path, gm->duration);
    put(&o, "start %.3f %.3f\ngoal %.3f %.3f\n", map.start.x, map.start.y, map.goal.x, map.goal.y);
    put(&o, "robot %s\nsensing %s\nheartbeat %g\nsensors %s\n", gm->robot, gm->sensing,
        gm->heartbeat, gm->sensors);

    n_obs = irange(&g, gm->min_obs, gm->max_obs);
    for (i = 0; i < n_obs; i++) {
        double wx[MAX_WP + 1], wy[MAX_WP + 1], r = 0, v = 0, keep;
        int motion = 0, n_wp = 0, tries, ok = 0, k;
        for (tries = 0; tries < 200 && !ok; tries++) {
            r = range(&g, gm->r_min, gm->r_max);
            v = range(&g, gm->v_min, gm->v_max);
            motion = gm->keep_moving ? irange(&g, 1, 2) : irange(&g, 0, 2);
            n_wp = irange(&g, 2, 4);
            keep = r + gm->robot_radius + SOAK_GEN_CLEARANCE;
            for (k = 0; k < n_wp; k++) {
                wx[k] = range(&g, gm->x0 + r, gm->x1 - r);
                wy[k] = range(&g, gm->y0 + r, gm->y1 - r);
            }
            if (motion == 1) {
                /* A loop must come back to where it began. */
                wx[n_wp] = wx[0];
                wy[n_wp] = wy[0];
                n_wp++;
            }
            ok = 1;
            for (k = 0; k + 1 < n_wp && ok; k++) {
                double d = hypot(wx[k + 1] - wx[k], wy[k + 1] - wy[k]);
                if (d < 1.0 ||
                    soak_seg_dist(map.start.x, map.start.y, wx[k], wy[k], wx[k + 1], wy[k + 1]) <= keep ||
                    soak_seg_dist(map.goal.x, map.goal.y, wx[k], wy[k], wx[k + 1], wy[k + 1]) <= keep)
                    ok = 0;
            }
        }
        if (!ok)
            continue;   /* this map's free space left no room for it: one fewer */
        id++;
        if (uni(&g) < 0.5) {
            put(&o, "obstacle %d circle %.3f %s\n", id, r, motions[motion]);
        } else {
            int nv = irange(&g, 3, 8);
            double rot = range(&g, 0, 6.283185307179586);
            put(&o, "obstacle %d polygon %s", id, motions[motion]);
            for (k = 0; k < nv; k++) {
                double a = rot + 6.283185307179586 * k / nv;
                put(&o, " %.3f %.3f", r * cos(a), r * sin(a));
            }
            put(&o, "\n");
        }
        {
            double t = range(&g, 0, 8);
            for (k = 0; k < n_wp; k++) {
                if (k > 0)
                    t += hypot(wx[k] - wx[k - 1], wy[k] - wy[k - 1]) / v;
                put(&o, "waypoint %d %.3f %.3f %.3f\n", id, t, wx[k], wy[k]);
            }
        }
        {
            double u = uni(&g), dur = gm->duration;
            if (u < 0.3) {
                put(&o, "hidden %d 0 %.3f\n", id, range(&g, 3, 0.4 * dur));
                inf.n_hidden++;
            } else if (u < 0.55) {
                double a = range(&g, 2, 0.5 * dur);
                put(&o, "hidden %d %.3f %.3f\n", id, a, a + range(&g, 3, 20));
                inf.n_hidden++;
            }
        }
        if (v > inf.max_speed)
            inf.max_speed = v;
    }
    inf.n_obstacles = id;
    gadpp_map_free(&map);
    if (o.overflow) {
        snprintf(err, errlen, "seed %u: the scenario text does not fit in %zu bytes", seed, len);
        return -1;
    }
    if (info)
        *info = inf;
    return (int)o.n;
}
