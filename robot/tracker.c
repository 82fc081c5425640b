/*
 * tracker.c - lidar sweeps to tracked movers (see tracker.h).
 */
#include "tracker.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define TK_PI 3.14159265358979323846
/* A tentative track dies after this many misses in a row. */
#define TK_TENTATIVE_MISSES 2
/* 99 % of a chi-square with 2 degrees of freedom: an innovation beyond it
 * is taken for a manoeuvre. */
#define TK_CHI2_99 9.21
/* The gate in standard deviations of the predicted position. */
#define TK_GATE_SIGMAS 4.0
/* Widest gate, metres, however uncertain a track has become. */
#define TK_GATE_MAX 4.0
/* A track's extent shrinks at most this much per sweep towards what is seen
 * (seen from the side, or half hidden, a mover looks smaller than it is). */
#define TK_RADIUS_DECAY 0.02
/* Returns a cluster needs to start a track: one or two stray returns at a
 * polygon's edge seen along its face are not a new mover (in paper-50 they
 * were every false track; they may still update a track). */
#define TK_BIRTH_RETURNS 3
/* A return this much nearer than a track's near side hides it. */
#define TK_OCCLUDE_MARGIN 0.3

static int set_err(char *err, size_t errlen, const char *what, double v, const char *expect)
{
    if (err && errlen)
        snprintf(err, errlen, "tracker config: %s = %g, expected %s", what, v, expect);
    return -1;
}

int robot_tracker_init(robot_tracker *t, const robot_tracker_config *cfg, char *err,
                       size_t errlen)
{
    robot_tracker_config k;
    int i;
    static const char *const names[] = {"static_tol", "cluster_gap", "max_radius", "meas_sigma",
                                         "max_accel", "max_speed", "gate", "max_coast"};
    double *v[8];
    memset(&k, 0, sizeof k);
    if (cfg)
        k = *cfg;
    v[0] = &k.static_tol; v[1] = &k.cluster_gap; v[2] = &k.max_radius; v[3] = &k.meas_sigma;
    v[4] = &k.max_accel; v[5] = &k.max_speed; v[6] = &k.gate; v[7] = &k.max_coast;
    {
        static const double defaults[8] = {0.15, 0.3, 8.0, 0.05, 2.0, 2.0, 0.8, 1.5};
        for (i = 0; i < 8; i++) {
            if (*v[i] == 0)
                *v[i] = defaults[i];
            if (!(*v[i] > 0) || !(*v[i] <= 1000))
                return set_err(err, errlen, names[i], *v[i], "0 (default) or in (0, 1000]");
        }
    }
    if (k.confirm_hits == 0)
        k.confirm_hits = 3;
    if (k.delete_misses == 0)
        k.delete_misses = 5;
    if (k.confirm_hits < 1 || k.confirm_hits > 1000)
        return set_err(err, errlen, "confirm_hits", k.confirm_hits, "0 (default) or 1..1000");
    if (k.delete_misses < 1 || k.delete_misses > 1000)
        return set_err(err, errlen, "delete_misses", k.delete_misses, "0 (default) or 1..1000");
    memset(t, 0, sizeof *t);
    t->cfg = k;
    t->next_id = 1;
    return 0;
}

int robot_tracker_set_map(robot_tracker *t, gadpp_field *map, char *err, size_t errlen)
{
    int w, h, ix, iy, r, dx, dy;
    if (!map || !map->cells || map->width < 1 || map->height < 1 || !(map->resolution > 0)) {
        if (err && errlen)
            snprintf(err, errlen, "tracker map: no field (NULL, no cells or an empty grid)");
        return -1;
    }
    w = map->width;
    h = map->height;
    /* Cells within r of a static one (a square of side 2r+1: a return that
     * noise put a little off the wall's cell must still count as the
     * wall's), and r cells along the edge, beyond which the field's own
     * walls stand. */
    r = (int)ceil(t->cfg.static_tol / (double)map->resolution - 1e-9);
    if (r < 1)
        r = 1;
    for (iy = 0; iy < h; iy++)
        for (ix = 0; ix < w; ix++) {
            uint8_t *c = &map->cells[(size_t)iy * (size_t)w + (size_t)ix];
            if (ix < r || iy < r || ix >= w - r || iy >= h - r)
                *c |= GADPP_CELL_USER;
            if (!(*c & GADPP_CELL_STATIC))
                continue;
            for (dy = -r; dy <= r; dy++) {
                int y = iy + dy;
                if (y < 0 || y >= h)
                    continue;
                for (dx = -r; dx <= r; dx++) {
                    int x = ix + dx;
                    if (x >= 0 && x < w)
                        map->cells[(size_t)y * (size_t)w + (size_t)x] |= GADPP_CELL_USER;
                }
            }
        }
    t->map = map;
    return 0;
}

const char *robot_scan_fault_name(robot_scan_fault f)
{
    switch (f) {
    case ROBOT_SCAN_OK: return "ok";
    case ROBOT_SCAN_BEAMS: return "beams";
    case ROBOT_SCAN_POSE: return "pose";
    case ROBOT_SCAN_ANGLES: return "angles";
    case ROBOT_SCAN_RANGE_MAX: return "range_max";
    case ROBOT_SCAN_RANGES: return "ranges";
    case ROBOT_SCAN_TIME: return "time";
    default: return "unknown";
    }
}

long robot_tracker_dropped(const robot_tracker *t)
{
    long n = 0;
    int i;
    for (i = 1; i < ROBOT_SCAN_N_FAULTS; i++)
        n += t->n_dropped[i];
    return n;
}

static robot_scan_fault check(robot_tracker *t, const robot_scan *s)
{
    int i;
    char *why = t->reason;
    size_t wl = sizeof t->reason;
    if (s->n_ranges < 1 || s->n_ranges > ROBOT_SCAN_MAX_BEAMS) {
        snprintf(why, wl, "n_ranges = %d, expected 1..%d", s->n_ranges, ROBOT_SCAN_MAX_BEAMS);
        return ROBOT_SCAN_BEAMS;
    }
    if (!isfinite(s->t) || !isfinite(s->x) || !isfinite(s->y) || !isfinite(s->heading) ||
        fabs(s->t) > 1e9 || fabs(s->x) > 1e6 || fabs(s->y) > 1e6 || fabs(s->heading) > 1e3) {
        snprintf(why, wl, "pose t %g (%g, %g, %g) not finite or out of range", s->t, s->x, s->y,
                 s->heading);
        return ROBOT_SCAN_POSE;
    }
    if (!isfinite(s->angle_min) || fabs(s->angle_min) > 1e3 || !(s->angle_step > 0) ||
        !(s->angle_step * (s->n_ranges - 1) <= 2 * TK_PI)) {
        snprintf(why, wl, "angle_min %g, angle_step %g over %d beams: needs a step > 0 and at "
                 "most one turn", s->angle_min, s->angle_step, s->n_ranges);
        return ROBOT_SCAN_ANGLES;
    }
    if (!(s->range_max > 0 && s->range_max <= 1000)) {
        snprintf(why, wl, "range_max = %g, expected (0, 1000] m", s->range_max);
        return ROBOT_SCAN_RANGE_MAX;
    }
    for (i = 0; i < s->n_ranges; i++) {
        double r = s->ranges[i];
        if (!(r >= 0 && r <= s->range_max * (1 + 1e-6))) {
            snprintf(why, wl, "ranges[%d] = %g, expected 0 (none) or (0, range_max %g]", i, r,
                     s->range_max);
            return ROBOT_SCAN_RANGES;
        }
    }
    if (t->have_last && !(s->t > t->last_t)) {
        snprintf(why, wl, "t = %.6f s, not after the last sweep's %.6f s", s->t, t->last_t);
        return ROBOT_SCAN_TIME;
    }
    return ROBOT_SCAN_OK;
}

static int is_static(const robot_tracker *t, double x, double y)
{
    const gadpp_field *f = t->map;
    double fx, fy;
    long ix, iy;
    if (!f)
        return 0;
    fx = (x - (double)f->origin.x) / (double)f->resolution;
    fy = (y - (double)f->origin.y) / (double)f->resolution;
    if (!(fx >= 0 && fy >= 0 && fx < f->width && fy < f->height))
        return 1; /* outside the field: its walls */
    ix = (long)fx;
    iy = (long)fy;
    return (f->cells[(size_t)iy * (size_t)f->width + (size_t)ix] &
            (GADPP_CELL_STATIC | GADPP_CELL_USER)) != 0;
}

/* Largest eigenvalue of the symmetric 2x2 [[a, b], [b, c]]. */
static double eig_max(double a, double b, double c)
{
    double m = 0.5 * (a + c), d = sqrt(0.25 * (a - c) * (a - c) + b * b);
    return m + d;
}

/* Solves the 3x3 system A x = b by Cramer's rule; 0 when singular. */
static int solve3(const double A[3][3], const double b[3], double x[3])
{
    double d = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
               A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    int c;
    if (!(fabs(d) > 1e-12))
        return 0;
    for (c = 0; c < 3; c++) {
        double M[3][3];
        int i, j;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                M[i][j] = j == c ? b[i] : A[i][j];
        x[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / d;
    }
    return 1;
}

/* Centre and extent of the returns pts [a, b] seen from (sx, sy): see
 * tracker.h, step 4. Returns 0 when the cluster is wider than max_radius. */
static int measure(robot_tracker *t, const robot_scan *s, int a, int b, robot_tracker_cluster *c)
{
    int i, n = b - a + 1;
    double mx = 0, my = 0, ux, uy, ul, chord, rmean = 0, half, cx, cy, rad = 0;
    int fitted = 0;
    for (i = a; i <= b; i++) {
        mx += t->pt_x[i];
        my += t->pt_y[i];
    }
    mx /= n;
    my /= n;
    ux = mx - s->x;
    uy = my - s->y;
    ul = hypot(ux, uy);
    if (ul < 1e-9) {
        ux = 1;
        uy = 0;
    } else {
        ux /= ul;
        uy /= ul;
    }
    rmean = ul;
    chord = hypot(t->pt_x[b] - t->pt_x[a], t->pt_y[b] - t->pt_y[a]);
    /* The cluster's edges lie up to half a beam beyond its outer returns. */
    half = 0.5 * (chord + rmean * s->angle_step);
    cx = mx + 0.25 * TK_PI * half * ux;
    cy = my + 0.25 * TK_PI * half * uy;
    if (n >= 5) {
        /* Kasa: x^2 + y^2 + D x + E y + F = 0 in least squares, about the mean. */
        double A[3][3] = {{0}}, r3[3] = {0}, sol[3];
        for (i = a; i <= b; i++) {
            double x = t->pt_x[i] - mx, y = t->pt_y[i] - my, z = x * x + y * y;
            double row[3];
            int j, k;
            row[0] = x; row[1] = y; row[2] = 1;
            for (j = 0; j < 3; j++) {
                for (k = 0; k < 3; k++)
                    A[j][k] += row[j] * row[k];
                r3[j] -= row[j] * z;
            }
        }
        if (solve3((const double (*)[3])A, r3, sol)) {
            double fx = -0.5 * sol[0], fy = -0.5 * sol[1];
            double rr = fx * fx + fy * fy - sol[2];
            if (rr > 0) {
                double R = sqrt(rr), res = 0;
                for (i = a; i <= b; i++) {
                    double e = hypot(t->pt_x[i] - mx - fx, t->pt_y[i] - my - fy) - R;
                    res += e * e;
                }
                res = sqrt(res / n);
                /* Beyond the returns (farther than their mean along the line
                 * of sight), of a plausible size, and a good fit. */
                if (fx * ux + fy * uy > 0 && R <= t->cfg.max_radius && R >= 0.5 * half &&
                    res <= 0.15 * R) {
                    cx = mx + fx;
                    cy = my + fy;
                    rad = R;
                    fitted = 1;
                }
            }
        }
    }
    if (!fitted && n >= 3) {
        /* A flat face (a polygon seen square on): the returns lie on a line
         * (their spread across the principal axis is within noise). Its
         * centre lies half the face's width behind the face's middle, along
         * the face's normal away from the sensor: a square's. */
        double sxx = 0, sxy = 0, syy = 0, lo, nx, ny, ax, ay, al;
        for (i = a; i <= b; i++) {
            double x = t->pt_x[i] - mx, y = t->pt_y[i] - my;
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
        }
        sxx /= n;
        sxy /= n;
        syy /= n;
        lo = 0.5 * (sxx + syy) - sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
        /* The principal axis (the larger eigenvalue's vector) and its normal. */
        ax = sxy;
        ay = eig_max(sxx, sxy, syy) - sxx;
        if (fabs(ax) + fabs(ay) < 1e-12) {
            ax = sxx >= syy ? 1 : 0;
            ay = sxx >= syy ? 0 : 1;
        }
        al = hypot(ax, ay);
        nx = -ay / al;
        ny = ax / al;
        if (nx * ux + ny * uy < 0) {
            nx = -nx;
            ny = -ny;
        }
        if (sqrt(fmax(lo, 0.0)) < 0.02 + 0.02 * half) {
            cx = mx + half * nx;
            cy = my + half * ny;
            rad = half;
            fitted = 1;
        }
    }
    if (!fitted)
        rad = half;
    for (i = a; i <= b; i++) {
        double d = hypot(t->pt_x[i] - cx, t->pt_y[i] - cy);
        if (d > rad)
            rad = d;
    }
    if (rad > t->cfg.max_radius)
        return 0;
    if (rad < 0.05)
        rad = 0.05;
    c->first = t->pt_beam[a];
    c->last = t->pt_beam[b];
    c->n = n;
    c->x = cx;
    c->y = cy;
    c->radius = rad;
    c->track = -1;
    return 1;
}

static void add_cluster(robot_tracker *t, const robot_scan *s, int a, int b)
{
    robot_tracker_cluster c;
    if (t->n_clusters >= ROBOT_TRACKER_MAX_CLUSTERS) {
        t->n_clusters_over++;
        return;
    }
    if (!measure(t, s, a, b, &c)) {
        t->n_too_wide++;
        return;
    }
    t->clusters[t->n_clusters++] = c;
    t->n_clusters_total++;
}

static int joins(const robot_tracker *t, const robot_scan *s, int i, int j)
{
    double d = hypot(t->pt_x[j] - t->pt_x[i], t->pt_y[j] - t->pt_y[i]);
    double r = hypot(t->pt_x[j] - s->x, t->pt_y[j] - s->y);
    return d <= t->cfg.cluster_gap + 2.5 * r * s->angle_step;
}

static void reverse_pts(robot_tracker *t, int a, int b)
{
    for (; a < b; a++, b--) {
        int k = t->pt_beam[a];
        double x = t->pt_x[a], y = t->pt_y[a];
        t->pt_beam[a] = t->pt_beam[b];
        t->pt_x[a] = t->pt_x[b];
        t->pt_y[a] = t->pt_y[b];
        t->pt_beam[b] = k;
        t->pt_x[b] = x;
        t->pt_y[b] = y;
    }
}

static void cluster(robot_tracker *t, const robot_scan *s)
{
    int i, start, n = t->n_pts;
    int full = s->angle_step * s->n_ranges >= 2 * TK_PI - 1e-6;
    t->n_clusters = 0;
    if (n == 0)
        return;
    /* A full turn: the last beam neighbours the first, so a mover behind
     * the robot would be cut in two. Rotate the returns (three reversals,
     * in place) so that they start at a break instead. */
    if (full && n > 1 && joins(t, s, n - 1, 0)) {
        for (i = 1; i < n && joins(t, s, i - 1, i); i++)
            ;
        if (i == n) {
            add_cluster(t, s, 0, n - 1); /* one unbroken ring all round */
            return;
        }
        reverse_pts(t, 0, i - 1);
        reverse_pts(t, i, n - 1);
        reverse_pts(t, 0, n - 1);
    }
    for (start = 0, i = 1; i <= n; i++) {
        if (i < n && joins(t, s, i - 1, i))
            continue;
        add_cluster(t, s, start, i - 1);
        start = i;
    }
}

/* The filter's state of track k predicted to time tt (s, P unchanged). */
static void predict(const robot_tracker *t, const robot_tracker_track *k, double tt, double s[4],
                    double P[4][4])
{
    double dt = tt > k->t ? tt - k->t : 0.0, q = t->cfg.max_accel * t->cfg.max_accel;
    double F[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    double FP[4][4];
    int i, j, l;
    F[0][2] = F[1][3] = dt;
    for (i = 0; i < 4; i++) {
        s[i] = 0;
        for (j = 0; j < 4; j++)
            s[i] += F[i][j] * k->s[j];
    }
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            FP[i][j] = 0;
            for (l = 0; l < 4; l++)
                FP[i][j] += F[i][l] * k->P[l][j];
        }
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            P[i][j] = 0;
            for (l = 0; l < 4; l++)
                P[i][j] += FP[i][l] * F[j][l];
        }
    /* White acceleration of 1-sigma max_accel held over dt (discrete
     * Wiener model): per axis q [[dt^4/4, dt^3/2], [dt^3/2, dt^2]]. */
    for (i = 0; i < 2; i++) {
        P[i][i] += q * dt * dt * dt * dt / 4;
        P[i][i + 2] += q * dt * dt * dt / 2;
        P[i + 2][i] += q * dt * dt * dt / 2;
        P[i + 2][i + 2] += q * dt * dt;
    }
}

static double meas_var(const robot_tracker *t, const robot_tracker_cluster *c)
{
    double sd = t->cfg.meas_sigma + 0.03 * c->radius;
    return sd * sd;
}

/* Updates track k, predicted to the sweep (s, P), with cluster c. */
static void correct(robot_tracker *t, robot_tracker_track *k, double tt, double s[4], double P[4][4],
                    const robot_tracker_cluster *c)
{
    double r = meas_var(t, c);
    double S[2][2], Si[2][2], det, y[2], K[4][2], nis;
    int i, j, l;
    y[0] = c->x - s[0];
    y[1] = c->y - s[1];
    S[0][0] = P[0][0] + r;
    S[0][1] = P[0][1];
    S[1][0] = P[1][0];
    S[1][1] = P[1][1] + r;
    det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    Si[0][0] = S[1][1] / det;
    Si[1][1] = S[0][0] / det;
    Si[0][1] = -S[0][1] / det;
    Si[1][0] = -S[1][0] / det;
    nis = y[0] * (Si[0][0] * y[0] + Si[0][1] * y[1]) + y[1] * (Si[1][0] * y[0] + Si[1][1] * y[1]);
    if (nis > TK_CHI2_99) {
        /* A manoeuvre (a corner, a reversal): the velocity is not what the
         * filter believed. Widen its covariance so that the next sweeps
         * re-learn it instead of dragging the old one along (this update's
         * gain and S depend on the position rows only, so they stand). */
        double v2 = t->cfg.max_speed * t->cfg.max_speed;
        P[2][2] += v2;
        P[3][3] += v2;
    }
    for (i = 0; i < 4; i++)
        for (j = 0; j < 2; j++) {
            K[i][j] = 0;
            for (l = 0; l < 2; l++)
                K[i][j] += P[i][l] * Si[l][j];
        }
    for (i = 0; i < 4; i++)
        k->s[i] = s[i] + K[i][0] * y[0] + K[i][1] * y[1];
    /* P = (I - K H) P, then symmetrised against rounding. */
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            k->P[i][j] = P[i][j] - (K[i][0] * P[0][j] + K[i][1] * P[1][j]);
    for (i = 0; i < 4; i++)
        for (j = i + 1; j < 4; j++)
            k->P[i][j] = k->P[j][i] = 0.5 * (k->P[i][j] + k->P[j][i]);
    k->t = tt;
    k->hits++;
    k->misses = 0;
    if (!k->confirmed && k->hits >= t->cfg.confirm_hits) {
        k->confirmed = 1;
        t->n_confirmed++;
    }
    k->radius = c->radius > k->radius - TK_RADIUS_DECAY ? c->radius : k->radius - TK_RADIUS_DECAY;
}

/* 1 when the sweep could not have seen track k's prediction (x, y): outside
 * its field of view or range, or behind a return nearer than its near side. */
static int hidden(const robot_scan *s, double x, double y, double radius)
{
    double d = hypot(x - s->x, y - s->y), rel, fi, span = s->angle_step * (s->n_ranges - 1);
    long i;
    float r;
    if (d - radius > s->range_max)
        return 1;
    rel = atan2(y - s->y, x - s->x) - s->heading - s->angle_min;
    rel = fmod(rel, 2 * TK_PI);
    if (rel < 0)
        rel += 2 * TK_PI;
    /* In double until it is known to be a beam index: a tiny step makes
     * the quotient too large for a long. */
    fi = floor(rel / s->angle_step + 0.5);
    if (!(fi < s->n_ranges)) {
        /* Past the last beam: within half a step of it, or of the first
         * beam a full turn round, it is still in view. */
        if (rel > span + 0.5 * s->angle_step && rel < 2 * TK_PI - 0.5 * s->angle_step)
            return 1;
        i = rel > span + 0.5 * s->angle_step ? 0 : s->n_ranges - 1;
    } else {
        i = fi >= 0 ? (long)fi : 0;
    }
    r = s->ranges[i];
    return r > 0 && r < d - radius - TK_OCCLUDE_MARGIN;
}

static void new_track(robot_tracker *t, double tt, const robot_tracker_cluster *c)
{
    robot_tracker_track *k;
    double r = meas_var(t, c), v2 = t->cfg.max_speed * t->cfg.max_speed;
    if (t->n_tracks >= ROBOT_TRACKER_MAX_TRACKS) {
        t->n_full++;
        return;
    }
    k = &t->tracks[t->n_tracks++];
    memset(k, 0, sizeof *k);
    k->id = t->next_id++;
    if (t->next_id <= 0)
        t->next_id = 1; /* after 2^31 tracks: ids wrap, the live ones are long gone */
    k->hits = 1;
    k->t = tt;
    k->s[0] = c->x;
    k->s[1] = c->y;
    k->P[0][0] = k->P[1][1] = r;
    k->P[2][2] = k->P[3][3] = v2;
    k->radius = c->radius;
    if (t->cfg.confirm_hits <= 1) {
        k->confirmed = 1;
        t->n_confirmed++;
    }
}

robot_scan_fault robot_tracker_update(robot_tracker *t, const robot_scan *s)
{
    static const double kNever = 1e300;
    robot_scan_fault f = check(t, s);
    double pred_s[ROBOT_TRACKER_MAX_TRACKS][4], pred_P[ROBOT_TRACKER_MAX_TRACKS][4][4];
    double gate[ROBOT_TRACKER_MAX_TRACKS];
    int used[ROBOT_TRACKER_MAX_TRACKS];
    int i, j, n_old;
    if (f != ROBOT_SCAN_OK) {
        t->n_dropped[f]++;
        return f;
    }
    t->have_last = 1;
    t->last_t = s->t;
    t->n_scans++;
    /* Returns in the world frame, the map's left out. */
    t->n_pts = 0;
    for (i = 0; i < s->n_ranges; i++) {
        double r = s->ranges[i], a, x, y;
        if (r <= 0)
            continue;
        t->n_returns++;
        a = s->heading + s->angle_min + i * s->angle_step;
        x = s->x + r * cos(a);
        y = s->y + r * sin(a);
        if (is_static(t, x, y)) {
            t->n_static++;
            continue;
        }
        t->pt_beam[t->n_pts] = i;
        t->pt_x[t->n_pts] = x;
        t->pt_y[t->n_pts] = y;
        t->n_pts++;
    }
    cluster(t, s);
    /* Tracks unseen for longer than max_coast go first: no cluster may
     * revive them, and no prediction is made over a span that long. */
    for (i = 0, j = 0; j < t->n_tracks; j++) {
        if (s->t - t->tracks[j].t > t->cfg.max_coast) {
            t->n_deleted++;
            continue;
        }
        if (i != j)
            t->tracks[i] = t->tracks[j];
        i++;
    }
    t->n_tracks = i;
    /* Every track predicted to the sweep, with its gate. */
    n_old = t->n_tracks;
    for (j = 0; j < n_old; j++) {
        double sd;
        predict(t, &t->tracks[j], s->t, pred_s[j], pred_P[j]);
        sd = sqrt(eig_max(pred_P[j][0][0], pred_P[j][0][1], pred_P[j][1][1]));
        gate[j] = fmin(TK_GATE_MAX, fmax(t->cfg.gate, TK_GATE_SIGMAS * sd));
        used[j] = 0;
    }
    /* Global nearest neighbour: the closest gated (track, cluster) pair,
     * then the next among the rest, until none is left within its gate.
     * Confirmed tracks come first at equal distance: a new echo must not
     * steal an established mover's cluster. */
    for (;;) {
        double best = kNever;
        int bj = -1, bc = -1, c;
        for (j = 0; j < n_old; j++) {
            if (used[j])
                continue;
            for (c = 0; c < t->n_clusters; c++) {
                double d;
                if (t->clusters[c].track >= 0)
                    continue;
                d = hypot(t->clusters[c].x - pred_s[j][0], t->clusters[c].y - pred_s[j][1]);
                if (d > gate[j])
                    continue;
                if (!t->tracks[j].confirmed)
                    d += 0.1;
                if (d < best) {
                    best = d;
                    bj = j;
                    bc = c;
                }
            }
        }
        if (bj < 0)
            break;
        used[bj] = 1;
        t->clusters[bc].track = bj;
        correct(t, &t->tracks[bj], s->t, pred_s[bj], pred_P[bj], &t->clusters[bc]);
    }
    /* Misses, and deletion. A track the sweep could not have seen is not
     * missed, but none lives unseen beyond max_coast. */
    for (j = 0; j < n_old; j++) {
        robot_tracker_track *k = &t->tracks[j];
        if (used[j])
            continue;
        if (!hidden(s, pred_s[j][0], pred_s[j][1], k->radius))
            k->misses++;
    }
    for (i = 0, j = 0; j < t->n_tracks; j++) {
        robot_tracker_track *k = &t->tracks[j];
        int limit = k->confirmed ? t->cfg.delete_misses : TK_TENTATIVE_MISSES;
        if (k->misses >= limit) {
            t->n_deleted++;
            continue;
        }
        if (i != j)
            t->tracks[i] = *k;
        i++;
    }
    t->n_tracks = i;
    /* Clusters nobody claimed start tentative tracks. */
    for (j = 0; j < t->n_clusters; j++)
        if (t->clusters[j].track < 0 && t->clusters[j].n >= TK_BIRTH_RETURNS)
            new_track(t, s->t, &t->clusters[j]);
    return ROBOT_SCAN_OK;
}

int robot_tracker_tracks(const robot_tracker *t, robot_track *out, int cap)
{
    int i, n = 0;
    if (cap > ROBOT_TRACK_MAX)
        cap = ROBOT_TRACK_MAX;
    for (i = 0; i < t->n_tracks && n < cap; i++) {
        const robot_tracker_track *k = &t->tracks[i];
        robot_track *o;
        if (!k->confirmed)
            continue;
        o = &out[n++];
        o->id = k->id;
        o->source = ROBOT_TRACK_SCAN;
        o->x = k->s[0];
        o->y = k->s[1];
        o->vx = k->s[2];
        o->vy = k->s[3];
        o->radius = k->radius;
        o->pos_sigma = sqrt(fmax(0.0, eig_max(k->P[0][0], k->P[0][1], k->P[1][1])));
        o->vel_sigma = sqrt(fmax(0.0, eig_max(k->P[2][2], k->P[2][3], k->P[3][3])));
        o->t = k->t;
    }
    return n;
}
