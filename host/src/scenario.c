/*
 * scenario.c - the dynamic scenario format (maps/FORMAT.md) and the
 * obstacle motion it scripts.
 *
 * Like the map loaders, the parser fills a private struct and hands it over
 * only when the whole file, and the map it names, are valid.
 */
#include <gadpp_host/scenario.h>
#include "text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A sensor grid larger than this is not a WSN a base station can poll; the
 * bound also keeps node ids in the 1..999 range LCM senders use. */
#define SCN_MAX_NODES 999
#define SCN_MAX_OBSTACLES 1000
#define SCN_MAX_TIME 1.0e7

typedef struct scn_build {
    gadpp_scenario s;
    int node_cap, obs_cap;
    int *wp_cap, *hid_cap, *decl_line;   /* per obstacle */
    int line_name, line_map, line_duration, line_start, line_goal, line_robot;
    int line_sensing, line_heartbeat, line_grid, line_node, line_lidar;
    int grid_nx, grid_ny, grid_cx, grid_cy, grid_over;
    double over[4];
} scn_build;

void gadpp_scenario_free(gadpp_scenario *s)
{
    int i;
    if (!s)
        return;
    gadpp_map_free(&s->map);
    for (i = 0; i < s->n_obstacles; i++) {
        free(s->obstacles[i].waypoints);
        free(s->obstacles[i].hidden);
    }
    free(s->obstacles);
    free(s->nodes);
    memset(s, 0, sizeof *s);
}

static void build_free(scn_build *b)
{
    gadpp_scenario_free(&b->s);
    free(b->wp_cap);
    free(b->hid_cap);
    free(b->decl_line);
}

static int num(const gadpp_host_lines *L, int t, double *v, const char *name, const char *what,
               char *err, size_t errlen)
{
    int rc;
    if (t >= L->ntok)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: missing value", what);
    rc = gadpp_host_parse_double(L->tok[t], v);
    if (rc == -2)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: \"%s\" is not finite", what, L->tok[t]);
    if (rc)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: \"%s\" is not a number", what, L->tok[t]);
    return 0;
}

static int integer(const gadpp_host_lines *L, int t, long lo, long hi, long *v, const char *name,
                   const char *what, char *err, size_t errlen)
{
    int rc;
    if (t >= L->ntok)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: missing value", what);
    rc = gadpp_host_parse_int(L->tok[t], lo, hi, v);
    if (rc == -2)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s %s is out of range [%ld, %ld]", what, L->tok[t], lo, hi);
    if (rc)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: \"%s\" is not an integer", what, L->tok[t]);
    return 0;
}

static int once(int *seen, const gadpp_host_lines *L, const char *name, char *err, size_t errlen)
{
    if (*seen)
        return gadpp_host_err(err, errlen, name, L->lineno, "duplicate `%s` line (first on line %d)", L->tok[0], *seen);
    *seen = L->lineno;
    return 0;
}

static int nargs(const gadpp_host_lines *L, int n, const char *usage, const char *name, char *err, size_t errlen)
{
    if (L->ntok - 1 != n)
        return gadpp_host_err(err, errlen, name, L->lineno, "expected `%s`, found %d value%s", usage, L->ntok - 1,
                              L->ntok == 2 ? "" : "s");
    return 0;
}

/* `KEY VALUE` pairs after the keyword; every key in `keys` at most once,
 * and every one when `all` (else seen[k] says which were given; at most 8
 * keys). */
static int keyvals_some(const gadpp_host_lines *L, const char *const *keys, double *vals, int nkeys,
                        int all, int *seen, const char *name, char *err, size_t errlen)
{
    int i, k;
    for (k = 0; k < nkeys; k++)
        seen[k] = 0;
    if ((L->ntok - 1) % 2)
        return gadpp_host_err(err, errlen, name, L->lineno, "%s: expected KEY VALUE pairs", L->tok[0]);
    for (i = 1; i + 1 < L->ntok; i += 2) {
        for (k = 0; k < nkeys; k++)
            if (!strcmp(L->tok[i], keys[k]))
                break;
        if (k == nkeys)
            return gadpp_host_err(err, errlen, name, L->lineno, "%s: unknown key \"%s\"", L->tok[0], L->tok[i]);
        if (seen[k])
            return gadpp_host_err(err, errlen, name, L->lineno, "%s: key \"%s\" given twice", L->tok[0], keys[k]);
        seen[k] = 1;
        if (num(L, i + 1, &vals[k], name, keys[k], err, errlen))
            return -1;
    }
    for (k = 0; all && k < nkeys; k++)
        if (!seen[k])
            return gadpp_host_err(err, errlen, name, L->lineno, "%s: missing key \"%s\"", L->tok[0], keys[k]);
    return 0;
}

/* `KEY VALUE` pairs after the keyword; every key in `keys` exactly once. */
static int keyvals(const gadpp_host_lines *L, const char *const *keys, double *vals, int nkeys,
                   const char *name, char *err, size_t errlen)
{
    int seen[8];
    return keyvals_some(L, keys, vals, nkeys, 1, seen, name, err, errlen);
}

static gadpp_scn_obstacle *find_obstacle(scn_build *b, long id, int *idx)
{
    int i;
    for (i = 0; i < b->s.n_obstacles; i++)
        if (b->s.obstacles[i].id == id) {
            if (idx)
                *idx = i;
            return &b->s.obstacles[i];
        }
    return NULL;
}

static int parse_motion(const char *w, gadpp_scn_motion *m)
{
    if (!strcmp(w, "once"))
        *m = GADPP_SCN_ONCE;
    else if (!strcmp(w, "loop"))
        *m = GADPP_SCN_LOOP;
    else if (!strcmp(w, "bounce"))
        *m = GADPP_SCN_BOUNCE;
    else
        return -1;
    return 0;
}

/* Checks convexity, puts the vertices counter-clockwise. Returns 0 or an
 * error message. */
static const char *convex_ccw(gadpp_map_point *v, int n)
{
    double area = 0;
    int i, sign = 0;
    for (i = 0; i < n; i++) {
        const gadpp_map_point *a = &v[i], *b = &v[(i + 1) % n], *c = &v[(i + 2) % n];
        double cr = (b->x - a->x) * (c->y - b->y) - (b->y - a->y) * (c->x - b->x);
        if (a->x == b->x && a->y == b->y)
            return "two consecutive vertices coincide";
        if (fabs(cr) < 1e-12)
            return "three consecutive vertices are collinear";
        if (sign == 0)
            sign = cr > 0 ? 1 : -1;
        else if ((cr > 0 ? 1 : -1) != sign)
            return "polygon is not convex";
        area += a->x * b->y - b->x * a->y;
    }
    /* Every turn having one sign is not enough: a pentagram turns one way
     * throughout yet winds twice. Convex means total turning of 2 pi. */
    {
        double turn = 0;
        for (i = 0; i < n; i++) {
            const gadpp_map_point *a = &v[i], *b = &v[(i + 1) % n], *c = &v[(i + 2) % n];
            double ux = b->x - a->x, uy = b->y - a->y, wx = c->x - b->x, wy = c->y - b->y;
            turn += atan2(ux * wy - uy * wx, ux * wx + uy * wy);
        }
        if (fabs(turn) > 3 * 3.14159265358979323846)
            return "polygon winds more than once (self-intersecting)";
    }
    if (area < 0) {
        for (i = 0; i < n / 2; i++) {
            gadpp_map_point t = v[i];
            v[i] = v[n - 1 - i];
            v[n - 1 - i] = t;
        }
    }
    return NULL;
}

static int parse_line(scn_build *b, const gadpp_host_lines *L, const char *name, char *err, size_t errlen)
{
    gadpp_scenario *s = &b->s;
    const char *k = L->tok[0];

    if (!strcmp(k, "name")) {
        size_t n;
        if (once(&b->line_name, L, name, err, errlen) || nargs(L, 1, "name WORD", name, err, errlen))
            return -1;
        n = strlen(L->tok[1]);
        if (n >= sizeof s->name)
            return gadpp_host_err(err, errlen, name, L->lineno, "name longer than %d characters", (int)sizeof s->name - 1);
        memcpy(s->name, L->tok[1], n + 1);
    } else if (!strcmp(k, "map")) {
        if (once(&b->line_map, L, name, err, errlen) || nargs(L, 1, "map PATH", name, err, errlen))
            return -1;
        if (strlen(L->tok[1]) >= sizeof s->map_path)
            return gadpp_host_err(err, errlen, name, L->lineno, "map path too long");
        strcpy(s->map_path, L->tok[1]);
    } else if (!strcmp(k, "duration")) {
        if (once(&b->line_duration, L, name, err, errlen) || nargs(L, 1, "duration SECONDS", name, err, errlen) ||
            num(L, 1, &s->duration, name, "duration", err, errlen))
            return -1;
        if (!(s->duration > 0) || s->duration > SCN_MAX_TIME)
            return gadpp_host_err(err, errlen, name, L->lineno, "duration %g must be in (0, %g] seconds", s->duration,
                                  SCN_MAX_TIME);
    } else if (!strcmp(k, "start") || !strcmp(k, "goal")) {
        int is_start = k[0] == 's';
        gadpp_map_point *p = is_start ? &s->start : &s->goal;
        if (once(is_start ? &b->line_start : &b->line_goal, L, name, err, errlen) ||
            nargs(L, 2, is_start ? "start X Y" : "goal X Y", name, err, errlen) ||
            num(L, 1, &p->x, name, k, err, errlen) || num(L, 2, &p->y, name, k, err, errlen))
            return -1;
    } else if (!strcmp(k, "robot")) {
        static const char *const keys[] = {"radius", "speed", "accel", "turn"};
        double v[4];
        int i;
        if (once(&b->line_robot, L, name, err, errlen) || keyvals(L, keys, v, 4, name, err, errlen))
            return -1;
        for (i = 0; i < 4; i++)
            if (!(v[i] > 0))
                return gadpp_host_err(err, errlen, name, L->lineno, "robot %s %g must be positive", keys[i], v[i]);
        s->robot_radius = v[0];
        s->robot_speed = v[1];
        s->robot_accel = v[2];
        s->robot_turn = v[3];
    } else if (!strcmp(k, "sensing")) {
        static const char *const keys[] = {"range", "period", "noise", "pdetect"};
        double v[4];
        if (once(&b->line_sensing, L, name, err, errlen) || keyvals(L, keys, v, 4, name, err, errlen))
            return -1;
        if (!(v[0] > 0))
            return gadpp_host_err(err, errlen, name, L->lineno, "sensing range %g must be positive", v[0]);
        if (!(v[1] > 0))
            return gadpp_host_err(err, errlen, name, L->lineno, "sensing period %g must be positive", v[1]);
        if (v[2] < 0)
            return gadpp_host_err(err, errlen, name, L->lineno, "sensing noise %g must not be negative", v[2]);
        if (!(v[3] > 0 && v[3] <= 1))
            return gadpp_host_err(err, errlen, name, L->lineno, "sensing pdetect %g must be in (0, 1]", v[3]);
        s->sense_range = v[0];
        s->sense_period = v[1];
        s->sense_noise = v[2];
        s->sense_pdetect = v[3];
    } else if (!strcmp(k, "lidar")) {
        /* Any subset of the keys; the others keep their defaults (set in
         * gadpp_scenario_parse before the first line). */
        static const char *const keys[] = {"beams", "fov", "range", "rate", "noise", "dropout"};
        double v[6];
        int seen[6];
        gadpp_scn_lidar *li = &s->lidar;
        if (once(&b->line_lidar, L, name, err, errlen))
            return -1;
        if (L->ntok < 3)
            return gadpp_host_err(err, errlen, name, L->lineno,
                                  "expected `lidar [beams N] [fov DEG] [range M] [rate HZ] [noise S] [dropout P]`, "
                                  "at least one pair");
        if (keyvals_some(L, keys, v, 6, 0, seen, name, err, errlen))
            return -1;
        if (seen[0]) {
            /* beams is a count: the number parser has taken it, its token
             * must still be an integer ("360.5" is a typo, not 360). */
            long nb;
            int t;
            for (t = 1; strcmp(L->tok[t], "beams"); t += 2)
                ;
            if (integer(L, t + 1, 1, GADPP_SCN_LIDAR_MAX_BEAMS, &nb, name, "lidar beams", err, errlen))
                return -1;
            li->beams = (int)nb;
        }
        if (seen[1]) {
            if (!(v[1] > 0 && v[1] <= 360))
                return gadpp_host_err(err, errlen, name, L->lineno, "lidar fov %g must be in (0, 360] degrees", v[1]);
            li->fov_deg = v[1];
        }
        if (seen[2]) {
            if (!(v[2] > 0 && v[2] <= 1000))
                return gadpp_host_err(err, errlen, name, L->lineno, "lidar range %g must be in (0, 1000] metres", v[2]);
            li->range = v[2];
        }
        if (seen[3]) {
            if (!(v[3] > 0 && v[3] <= 60))
                return gadpp_host_err(err, errlen, name, L->lineno,
                                      "lidar rate %g must be in (0, 60] sweeps per second (the world steps at 60 Hz)", v[3]);
            li->rate = v[3];
        }
        if (seen[4]) {
            if (!(v[4] >= 0 && v[4] <= 10))
                return gadpp_host_err(err, errlen, name, L->lineno, "lidar noise %g must be in [0, 10] metres", v[4]);
            li->noise = v[4];
        }
        if (seen[5]) {
            if (!(v[5] >= 0 && v[5] < 1))
                return gadpp_host_err(err, errlen, name, L->lineno, "lidar dropout %g must be in [0, 1)", v[5]);
            li->dropout = v[5];
        }
    } else if (!strcmp(k, "heartbeat")) {
        if (once(&b->line_heartbeat, L, name, err, errlen) || nargs(L, 1, "heartbeat SECONDS", name, err, errlen) ||
            num(L, 1, &s->heartbeat_period, name, "heartbeat", err, errlen))
            return -1;
        if (!(s->heartbeat_period > 0))
            return gadpp_host_err(err, errlen, name, L->lineno, "heartbeat period %g must be positive", s->heartbeat_period);
    } else if (!strcmp(k, "sensors")) {
        long nx, ny, cx, cy;
        if (once(&b->line_grid, L, name, err, errlen))
            return -1;
        if (b->line_node)
            return gadpp_host_err(err, errlen, name, L->lineno, "`sensors grid` and `node` lines cannot be mixed (node on line %d)",
                                  b->line_node);
        if ((L->ntok != 7 && L->ntok != 12) || strcmp(L->tok[1], "grid") || strcmp(L->tok[4], "clusters") ||
            (L->ntok == 12 && strcmp(L->tok[7], "over")))
            return gadpp_host_err(err, errlen, name, L->lineno,
                                  "expected `sensors grid NX NY clusters CX CY [over X0 Y0 X1 Y1]`");
        if (integer(L, 2, 1, SCN_MAX_NODES, &nx, name, "sensors grid NX", err, errlen) ||
            integer(L, 3, 1, SCN_MAX_NODES, &ny, name, "sensors grid NY", err, errlen) ||
            integer(L, 5, 1, SCN_MAX_NODES, &cx, name, "clusters CX", err, errlen) ||
            integer(L, 6, 1, SCN_MAX_NODES, &cy, name, "clusters CY", err, errlen))
            return -1;
        if (nx * ny > SCN_MAX_NODES)
            return gadpp_host_err(err, errlen, name, L->lineno, "%ld x %ld sensors exceed %d nodes", nx, ny, SCN_MAX_NODES);
        if (nx % cx || ny % cy)
            return gadpp_host_err(err, errlen, name, L->lineno,
                                  "clusters %ld x %ld do not divide the %ld x %ld grid evenly", cx, cy, nx, ny);
        b->grid_nx = (int)nx;
        b->grid_ny = (int)ny;
        b->grid_cx = (int)cx;
        b->grid_cy = (int)cy;
        if (L->ntok == 12) {
            int i;
            for (i = 0; i < 4; i++)
                if (num(L, 8 + i, &b->over[i], name, "over", err, errlen))
                    return -1;
            if (!(b->over[2] > b->over[0]) || !(b->over[3] > b->over[1]))
                return gadpp_host_err(err, errlen, name, L->lineno, "over: needs X0 < X1 and Y0 < Y1");
            b->grid_over = 1;
        }
    } else if (!strcmp(k, "node")) {
        long id, cl;
        gadpp_scn_node n;
        int i;
        if (b->line_grid)
            return gadpp_host_err(err, errlen, name, L->lineno, "`node` lines cannot be mixed with `sensors grid` (line %d)",
                                  b->line_grid);
        if (nargs(L, 4, "node ID X Y CLUSTER", name, err, errlen) ||
            integer(L, 1, 1, SCN_MAX_NODES, &id, name, "node id", err, errlen) ||
            num(L, 2, &n.x, name, "node x", err, errlen) || num(L, 3, &n.y, name, "node y", err, errlen) ||
            integer(L, 4, 0, 1000000, &cl, name, "node cluster", err, errlen))
            return -1;
        for (i = 0; i < s->n_nodes; i++)
            if (s->nodes[i].id == id)
                return gadpp_host_err(err, errlen, name, L->lineno, "node id %ld used twice", id);
        if (!b->line_node)
            b->line_node = L->lineno;
        if (s->n_nodes == b->node_cap) {
            int ncap = b->node_cap ? b->node_cap * 2 : 32;
            gadpp_scn_node *nn = realloc(s->nodes, (size_t)ncap * sizeof *nn);
            if (!nn)
                return gadpp_host_err(err, errlen, name, L->lineno, "out of memory");
            s->nodes = nn;
            b->node_cap = ncap;
        }
        n.id = (int)id;
        n.cluster = (int)cl;
        s->nodes[s->n_nodes++] = n;
    } else if (!strcmp(k, "obstacle")) {
        long id;
        gadpp_scn_obstacle o;
        if (L->ntok < 4)
            return gadpp_host_err(err, errlen, name, L->lineno,
                                  "expected `obstacle ID circle R MOTION` or `obstacle ID polygon MOTION X1 Y1 ...`");
        if (integer(L, 1, 1, 1000000, &id, name, "obstacle id", err, errlen))
            return -1;
        if (find_obstacle(b, id, NULL))
            return gadpp_host_err(err, errlen, name, L->lineno, "obstacle id %ld used twice", id);
        if (s->n_obstacles >= SCN_MAX_OBSTACLES)
            return gadpp_host_err(err, errlen, name, L->lineno, "more than %d obstacles", SCN_MAX_OBSTACLES);
        memset(&o, 0, sizeof o);
        o.id = (int)id;
        if (!strcmp(L->tok[2], "circle")) {
            if (L->ntok != 5)
                return gadpp_host_err(err, errlen, name, L->lineno, "expected `obstacle ID circle RADIUS once|loop|bounce`");
            if (num(L, 3, &o.radius, name, "obstacle radius", err, errlen))
                return -1;
            if (!(o.radius > 0))
                return gadpp_host_err(err, errlen, name, L->lineno, "obstacle radius %g must be positive", o.radius);
            if (parse_motion(L->tok[4], &o.motion))
                return gadpp_host_err(err, errlen, name, L->lineno, "motion \"%s\": expected once, loop or bounce", L->tok[4]);
            o.shape = 0;
        } else if (!strcmp(L->tok[2], "polygon")) {
            int nv = (L->ntok - 4) / 2, i;
            const char *why;
            if (parse_motion(L->tok[3], &o.motion))
                return gadpp_host_err(err, errlen, name, L->lineno, "motion \"%s\": expected once, loop or bounce", L->tok[3]);
            if ((L->ntok - 4) % 2)
                return gadpp_host_err(err, errlen, name, L->lineno, "polygon: odd number of coordinates (%d)", L->ntok - 4);
            if (nv < 3)
                return gadpp_host_err(err, errlen, name, L->lineno, "polygon with %d vertices; a polygon needs at least 3", nv);
            if (nv > GADPP_SCN_MAX_VERTICES)
                return gadpp_host_err(err, errlen, name, L->lineno, "polygon with %d vertices; at most %d", nv,
                                      GADPP_SCN_MAX_VERTICES);
            for (i = 0; i < nv; i++) {
                double r;
                if (num(L, 4 + 2 * i, &o.vertices[i].x, name, "polygon x", err, errlen) ||
                    num(L, 5 + 2 * i, &o.vertices[i].y, name, "polygon y", err, errlen))
                    return -1;
                r = sqrt(o.vertices[i].x * o.vertices[i].x + o.vertices[i].y * o.vertices[i].y);
                if (r > o.radius)
                    o.radius = r;
            }
            why = convex_ccw(o.vertices, nv);
            if (why)
                return gadpp_host_err(err, errlen, name, L->lineno, "obstacle %ld: %s", id, why);
            o.n_vertices = nv;
            o.shape = 1;
        } else {
            return gadpp_host_err(err, errlen, name, L->lineno, "obstacle shape \"%s\": expected circle or polygon", L->tok[2]);
        }
        if (s->n_obstacles == b->obs_cap) {
            int ncap = b->obs_cap ? b->obs_cap * 2 : 16;
            gadpp_scn_obstacle *no = realloc(s->obstacles, (size_t)ncap * sizeof *no);
            int *w1, *w2, *w3;
            if (!no)
                return gadpp_host_err(err, errlen, name, L->lineno, "out of memory");
            s->obstacles = no;
            w1 = realloc(b->wp_cap, (size_t)ncap * sizeof *w1);
            if (w1)
                b->wp_cap = w1;
            w2 = realloc(b->hid_cap, (size_t)ncap * sizeof *w2);
            if (w2)
                b->hid_cap = w2;
            w3 = realloc(b->decl_line, (size_t)ncap * sizeof *w3);
            if (w3)
                b->decl_line = w3;
            if (!w1 || !w2 || !w3)
                return gadpp_host_err(err, errlen, name, L->lineno, "out of memory");
            b->obs_cap = ncap;
        }
        b->wp_cap[s->n_obstacles] = 0;
        b->hid_cap[s->n_obstacles] = 0;
        b->decl_line[s->n_obstacles] = L->lineno;
        s->obstacles[s->n_obstacles++] = o;
    } else if (!strcmp(k, "waypoint") || !strcmp(k, "hidden")) {
        int is_wp = k[0] == 'w', idx = 0;
        long id;
        double a, c, d = 0;
        gadpp_scn_obstacle *o;
        if (nargs(L, is_wp ? 4 : 3, is_wp ? "waypoint ID T X Y" : "hidden ID FROM TO", name, err, errlen) ||
            integer(L, 1, 1, 1000000, &id, name, "obstacle id", err, errlen) ||
            num(L, 2, &a, name, is_wp ? "waypoint time" : "hidden from", err, errlen) ||
            num(L, 3, &c, name, is_wp ? "waypoint x" : "hidden to", err, errlen) ||
            (is_wp && num(L, 4, &d, name, "waypoint y", err, errlen)))
            return -1;
        o = find_obstacle(b, id, &idx);
        if (!o)
            return gadpp_host_err(err, errlen, name, L->lineno, "%s for obstacle %ld, which is not declared above", k, id);
        if (is_wp) {
            if (a < 0 || a > SCN_MAX_TIME)
                return gadpp_host_err(err, errlen, name, L->lineno, "waypoint time %g must be in [0, %g]", a, SCN_MAX_TIME);
            if (o->n_waypoints > 0 && !(a > o->waypoints[o->n_waypoints - 1].t))
                return gadpp_host_err(err, errlen, name, L->lineno,
                                      "obstacle %ld: waypoint time %g is not after the previous one (%g)", id, a,
                                      o->waypoints[o->n_waypoints - 1].t);
            if (o->n_waypoints == b->wp_cap[idx]) {
                int ncap = b->wp_cap[idx] ? b->wp_cap[idx] * 2 : 8;
                gadpp_scn_waypoint *nw = realloc(o->waypoints, (size_t)ncap * sizeof *nw);
                if (!nw)
                    return gadpp_host_err(err, errlen, name, L->lineno, "out of memory");
                o->waypoints = nw;
                b->wp_cap[idx] = ncap;
            }
            o->waypoints[o->n_waypoints].t = a;
            o->waypoints[o->n_waypoints].x = c;
            o->waypoints[o->n_waypoints].y = d;
            o->n_waypoints++;
        } else {
            if (a < 0 || !(c > a) || c > SCN_MAX_TIME)
                return gadpp_host_err(err, errlen, name, L->lineno, "hidden %g %g: needs 0 <= FROM < TO <= %g", a, c,
                                      SCN_MAX_TIME);
            if (o->n_hidden > 0 && a < o->hidden[o->n_hidden - 1].to)
                return gadpp_host_err(err, errlen, name, L->lineno,
                                      "obstacle %ld: hidden interval starts at %g, before the previous one ends (%g)", id,
                                      a, o->hidden[o->n_hidden - 1].to);
            if (o->n_hidden == b->hid_cap[idx]) {
                int ncap = b->hid_cap[idx] ? b->hid_cap[idx] * 2 : 4;
                gadpp_scn_interval *nh = realloc(o->hidden, (size_t)ncap * sizeof *nh);
                if (!nh)
                    return gadpp_host_err(err, errlen, name, L->lineno, "out of memory");
                o->hidden = nh;
                b->hid_cap[idx] = ncap;
            }
            o->hidden[o->n_hidden].from = a;
            o->hidden[o->n_hidden].to = c;
            o->n_hidden++;
        }
    } else {
        return gadpp_host_err(err, errlen, name, L->lineno, "unknown keyword \"%s\"", k);
    }
    return 0;
}

static int inside(const gadpp_map *m, double x, double y)
{
    return x >= m->origin_x && x <= m->origin_x + m->width && y >= m->origin_y && y <= m->origin_y + m->height;
}

/* Distance from p to the obstacle's shape placed at (x, y); 0 inside. */
static double obstacle_distance(const gadpp_scn_obstacle *o, double x, double y, gadpp_map_point p)
{
    double best = 1e300;
    int i, inside_all = 1;
    if (o->shape == 0)
        return fmax(0.0, hypot(p.x - x, p.y - y) - o->radius);
    for (i = 0; i < o->n_vertices; i++) {
        const gadpp_map_point *a = &o->vertices[i], *c = &o->vertices[(i + 1) % o->n_vertices];
        double ax = x + a->x, ay = y + a->y, ex = c->x - a->x, ey = c->y - a->y;
        double u = ((p.x - ax) * ex + (p.y - ay) * ey) / (ex * ex + ey * ey);
        u = u < 0 ? 0 : u > 1 ? 1 : u;
        best = fmin(best, hypot(p.x - ax - u * ex, p.y - ay - u * ey));
        if (ex * (p.y - ay) - ey * (p.x - ax) < 0)   /* ccw: inside is on the left of every edge */
            inside_all = 0;
    }
    return inside_all ? 0 : best;
}

static int finish(scn_build *b, const char *name, const char *dir, int last, char *err, size_t errlen)
{
    gadpp_scenario *s = &b->s;
    char path[1024], merr[512];
    int i;
    static const struct { size_t off; const char *what; } required[] = {
        {offsetof(scn_build, line_name), "name NAME"},
        {offsetof(scn_build, line_map), "map PATH"},
        {offsetof(scn_build, line_duration), "duration SECONDS"},
        {offsetof(scn_build, line_robot), "robot radius R speed V accel A turn W"},
    };

    for (i = 0; i < (int)(sizeof required / sizeof required[0]); i++)
        if (!*(const int *)((const char *)b + required[i].off))
            return gadpp_host_err(err, errlen, name, last, "missing `%s` line", required[i].what);
    if (s->map_path[0] == '/' || !dir || !*dir)
        snprintf(path, sizeof path, "%s", s->map_path);
    else
        snprintf(path, sizeof path, "%s/%s", dir, s->map_path);
    if (strlen(path) >= sizeof s->map_path)
        return gadpp_host_err(err, errlen, name, b->line_map, "map path \"%s\" is too long", path);
    if (gadpp_map_load(path, &s->map, merr, sizeof merr))
        return gadpp_host_err(err, errlen, name, b->line_map, "map: %s", merr);
    memcpy(s->map_path, path, strlen(path) + 1);

    /* A scenario may take its task from the map. */
    if (!b->line_start) {
        if (!s->map.has_start)
            return gadpp_host_err(err, errlen, name, last, "missing `start X Y` line (and the map has no start)");
        s->start = s->map.start;
    }
    if (!b->line_goal) {
        if (!s->map.has_goal)
            return gadpp_host_err(err, errlen, name, last, "missing `goal X Y` line (and the map has no goal)");
        s->goal = s->map.goal;
    }
    if (!inside(&s->map, s->start.x, s->start.y))
        return gadpp_host_err(err, errlen, name, b->line_start ? b->line_start : b->line_map,
                              "start (%g,%g) lies outside the map", s->start.x, s->start.y);
    if (!inside(&s->map, s->goal.x, s->goal.y))
        return gadpp_host_err(err, errlen, name, b->line_goal ? b->line_goal : b->line_map,
                              "goal (%g,%g) lies outside the map", s->goal.x, s->goal.y);

    if (b->line_grid) {
        double x0 = b->grid_over ? b->over[0] : s->map.origin_x;
        double y0 = b->grid_over ? b->over[1] : s->map.origin_y;
        double x1 = b->grid_over ? b->over[2] : s->map.origin_x + s->map.width;
        double y1 = b->grid_over ? b->over[3] : s->map.origin_y + s->map.height;
        int nx = b->grid_nx, ny = b->grid_ny, bx = nx / b->grid_cx, by = ny / b->grid_cy, ix, iy;
        s->nodes = malloc((size_t)nx * (size_t)ny * sizeof *s->nodes);
        if (!s->nodes)
            return gadpp_host_err(err, errlen, name, b->line_grid, "out of memory");
        /* Each node sits at the centre of its share of the area, so the
         * network covers the field evenly; clusters are blocks of bx x by
         * neighbouring nodes, numbered row by row from the lower left. */
        for (iy = 0; iy < ny; iy++)
            for (ix = 0; ix < nx; ix++) {
                gadpp_scn_node *n = &s->nodes[s->n_nodes++];
                n->id = iy * nx + ix + 1;
                n->x = x0 + (ix + 0.5) * (x1 - x0) / nx;
                n->y = y0 + (iy + 0.5) * (y1 - y0) / ny;
                n->cluster = (iy / by) * b->grid_cx + ix / bx;
            }
    }
    for (i = 0; i < s->n_nodes; i++)
        if (!inside(&s->map, s->nodes[i].x, s->nodes[i].y))
            return gadpp_host_err(err, errlen, name, b->line_grid ? b->line_grid : b->line_node,
                                  "sensor node %d at (%g,%g) lies outside the map", s->nodes[i].id, s->nodes[i].x,
                                  s->nodes[i].y);
    if (s->n_nodes > 0 && !b->line_sensing)
        return gadpp_host_err(err, errlen, name, last, "sensor nodes but no `sensing range R period P noise N pdetect P` line");
    if (s->n_nodes > 0 && !b->line_heartbeat)
        return gadpp_host_err(err, errlen, name, last, "sensor nodes but no `heartbeat SECONDS` line");
    for (i = 0; i < s->n_obstacles; i++) {
        gadpp_scn_obstacle *o = &s->obstacles[i];
        if (o->n_waypoints == 0)
            return gadpp_host_err(err, errlen, name, b->decl_line[i], "obstacle %d has no waypoint", o->id);
        {
            double x, y;
            /* A robot cannot start inside an obstacle; one that only later
             * crosses the start is a fair test. */
            if (gadpp_scn_obstacle_at(o, 0, &x, &y, NULL, NULL) &&
                obstacle_distance(o, x, y, s->start) < s->robot_radius)
                return gadpp_host_err(err, errlen, name, b->decl_line[i],
                                      "obstacle %d covers the robot's start (%g,%g) at t = 0", o->id, s->start.x,
                                      s->start.y);
        }
        if (o->motion == GADPP_SCN_LOOP && o->n_waypoints > 1 &&
            (o->waypoints[0].x != o->waypoints[o->n_waypoints - 1].x ||
             o->waypoints[0].y != o->waypoints[o->n_waypoints - 1].y))
            return gadpp_host_err(err, errlen, name, b->decl_line[i],
                                  "obstacle %d loops: its last waypoint must repeat the first position (%g,%g)",
                                  o->id, o->waypoints[0].x, o->waypoints[0].y);
    }
    return 0;
}

int gadpp_scenario_parse(const char *name, const char *dir, const char *buf, size_t len,
                         gadpp_scenario *s, char *err, size_t errlen)
{
    scn_build b;
    gadpp_host_lines L;
    int rc, header = 0;

    if (!s)
        return gadpp_host_err(err, errlen, name, 0, "no scenario to fill");
    memset(s, 0, sizeof *s);
    if (!buf)
        return gadpp_host_err(err, errlen, name, 0, "no data");
    memset(&b, 0, sizeof b);
    b.s.lidar.beams = GADPP_SCN_LIDAR_BEAMS;
    b.s.lidar.fov_deg = GADPP_SCN_LIDAR_FOV_DEG;
    b.s.lidar.range = GADPP_SCN_LIDAR_RANGE;
    b.s.lidar.rate = GADPP_SCN_LIDAR_RATE;
    b.s.lidar.noise = GADPP_SCN_LIDAR_NOISE;
    b.s.lidar.dropout = GADPP_SCN_LIDAR_DROPOUT;
    gadpp_host_lines_init(&L, buf, len, 1);
    while ((rc = gadpp_host_lines_next(&L)) == 1) {
        if (L.ntok == 0)
            continue;
        if (!header) {
            long ver;
            if (strcmp(L.tok[0], "gadpp-scenario") || L.ntok != 2) {
                gadpp_host_err(err, errlen, name, L.lineno, "expected the header `gadpp-scenario 1`");
                goto fail;
            }
            if (gadpp_host_parse_int(L.tok[1], 0, 1000000, &ver) || ver != 1) {
                gadpp_host_err(err, errlen, name, L.lineno, "unsupported scenario version \"%s\" (this reader knows 1)",
                               L.tok[1]);
                goto fail;
            }
            header = 1;
            continue;
        }
        if (parse_line(&b, &L, name, err, errlen))
            goto fail;
    }
    if (rc < 0) {
        gadpp_host_err(err, errlen, name, L.lineno, rc == -2 ? "NUL byte in a text file (binary data?)" : "out of memory");
        goto fail;
    }
    if (!header) {
        gadpp_host_err(err, errlen, name, 1, "empty file: expected the header `gadpp-scenario 1`");
        goto fail;
    }
    if (finish(&b, name, dir, L.lineno, err, errlen))
        goto fail;
    gadpp_host_lines_free(&L);
    free(b.wp_cap);
    free(b.hid_cap);
    free(b.decl_line);
    *s = b.s;
    return 0;
fail:
    gadpp_host_lines_free(&L);
    build_free(&b);
    return -1;
}

int gadpp_scenario_load(const char *path, gadpp_scenario *s, char *err, size_t errlen)
{
    char *buf, dir[1024];
    const char *slash;
    size_t len;
    int rc;

    if (s)
        memset(s, 0, sizeof *s);
    if (!s)
        return gadpp_host_err(err, errlen, path ? path : "(null)", 0, "no scenario to fill");
    if (gadpp_host_read_file(path, &buf, &len, err, errlen))
        return -1;
    slash = strrchr(path, '/');
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path) > 0 ? (int)(slash - path) : 1, path);
    else
        snprintf(dir, sizeof dir, ".");
    rc = gadpp_scenario_parse(path, dir, buf, len, s, err, errlen);
    free(buf);
    return rc;
}

/* Position and velocity along the waypoints at time t in [t0, tn]. */
static void interp(const gadpp_scn_waypoint *w, int n, double t, double *x, double *y, double *vx, double *vy)
{
    int lo = 0, hi = n - 1;
    double dt, u;
    /* Largest i with w[i].t <= t; binary search since a patrol may have
     * hundreds of waypoints and this runs every physics step. */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (w[mid].t <= t)
            lo = mid;
        else
            hi = mid;
    }
    dt = w[hi].t - w[lo].t;
    u = dt > 0 ? (t - w[lo].t) / dt : 0;
    if (u < 0)
        u = 0;
    if (u > 1)
        u = 1;
    *x = w[lo].x + u * (w[hi].x - w[lo].x);
    *y = w[lo].y + u * (w[hi].y - w[lo].y);
    *vx = dt > 0 ? (w[hi].x - w[lo].x) / dt : 0;
    *vy = dt > 0 ? (w[hi].y - w[lo].y) / dt : 0;
}

int gadpp_scn_obstacle_at(const gadpp_scn_obstacle *o, double t, double *x, double *y, double *vx, double *vy)
{
    double px = 0, py = 0, pvx = 0, pvy = 0;
    int present = 1, i;

    if (!o || o->n_waypoints < 1 || !o->waypoints) {
        present = 0;
    } else if (!isfinite(t)) {
        px = o->waypoints[0].x;
        py = o->waypoints[0].y;
        present = 0;
    } else {
        const gadpp_scn_waypoint *w = o->waypoints;
        int n = o->n_waypoints;
        double t0 = w[0].t, tn = w[n - 1].t, period = tn - t0;
        if (n == 1 || t <= t0) {
            px = w[0].x;
            py = w[0].y;
        } else if (o->motion == GADPP_SCN_ONCE) {
            if (t >= tn) {
                px = w[n - 1].x;
                py = w[n - 1].y;
            } else {
                interp(w, n, t, &px, &py, &pvx, &pvy);
            }
        } else if (o->motion == GADPP_SCN_LOOP) {
            interp(w, n, t0 + fmod(t - t0, period), &px, &py, &pvx, &pvy);
        } else {
            double tau = fmod(t - t0, 2 * period);
            if (tau <= period) {
                interp(w, n, t0 + tau, &px, &py, &pvx, &pvy);
            } else {
                interp(w, n, t0 + 2 * period - tau, &px, &py, &pvx, &pvy);
                pvx = -pvx;
                pvy = -pvy;
            }
        }
        for (i = 0; i < o->n_hidden; i++)
            if (t >= o->hidden[i].from && t < o->hidden[i].to)
                present = 0;
    }
    if (x)
        *x = px;
    if (y)
        *y = py;
    if (vx)
        *vx = pvx;
    if (vy)
        *vy = pvy;
    return present;
}
