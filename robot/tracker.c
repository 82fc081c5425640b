/*
 * tracker.c - moving obstacles from lidar scans (see tracker.h).
 *
 * Why a circle fit and a fallback: the scenarios' movers are discs and
 * convex polygons. A disc's returns lie on an arc, and an algebraic
 * (Kasa) least-squares fit finds its centre and radius to a few
 * centimetres once the arc spans a few beams; a polygon's face is flat, the
 * fit then runs away (a huge radius, or a centre in front of the face) and
 * is refused, and the centroid pushed back by part of the half-width stands
 * in. Either way the reported extent covers every return of the cluster,
 * so what the robot saw of the mover is always inside the track's disc.
 *
 * Why one covariance for both axes: the filter's x and y halves have the
 * same model, the same process noise and the same measurement noise, so
 * their covariances are equal at every step; one 2 x 2 matrix serves both.
 */
#include "tracker.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double or_default(double v, double d)
{
    return v == 0 ? d : v;
}

int robot_tracker_init(robot_tracker *tr, const robot_tracker_config *cfg,
                       robot_static_ray_fn ray, void *ray_ctx, char *err, size_t errlen)
{
    robot_tracker_config k;
    memset(tr, 0, sizeof *tr);
    memset(&k, 0, sizeof k);
    if (cfg)
        k = *cfg;
    k.range_noise = or_default(k.range_noise, 0.02);
    k.static_tol = or_default(k.static_tol, 0.15 + 3 * k.range_noise);
    k.join_dist = or_default(k.join_dist, 0.35);
    k.join_slope = or_default(k.join_slope, 2.5);
    if (k.bridge_beams == 0)
        k.bridge_beams = 2;
    k.accel_noise = or_default(k.accel_noise, 0.3);
    k.max_speed = or_default(k.max_speed, 2.0);
    k.gate = or_default(k.gate, 1.0);
    k.lost_s = or_default(k.lost_s, 1.0);
    k.max_radius = or_default(k.max_radius, 6.0);
    {
        const struct {
            const char *name;
            double v;
        } pos[] = {{"range_noise", k.range_noise}, {"static_tol", k.static_tol},
                   {"join_dist", k.join_dist},     {"join_slope", k.join_slope},
                   {"accel_noise", k.accel_noise}, {"max_speed", k.max_speed},
                   {"gate", k.gate},               {"lost_s", k.lost_s},
                   {"max_radius", k.max_radius}};
        size_t i;
        for (i = 0; i < sizeof pos / sizeof pos[0]; i++)
            if (!(pos[i].v > 0) || !isfinite(pos[i].v)) {
                snprintf(err, errlen, "tracker config: %s = %g, expected a positive number",
                         pos[i].name, pos[i].v);
                return -1;
            }
    }
    if (k.bridge_beams < 0 || k.bridge_beams > 64) {
        snprintf(err, errlen, "tracker config: bridge_beams = %d, expected 0..64", k.bridge_beams);
        return -1;
    }
    if (!ray) {
        snprintf(err, errlen, "tracker: no static map ray");
        return -1;
    }
    tr->cfg = k;
    tr->ray = ray;
    tr->ray_ctx = ray_ctx;
    tr->next_id = 1;
    return 0;
}

/* The filter's covariance propagated over dt (white acceleration). */
static void propagate(double q, double dt, double *pp, double *pv, double *vv)
{
    double a = *pp, b = *pv, c = *vv;
    *pp = a + 2 * dt * b + dt * dt * c + q * dt * dt * dt / 3;
    *pv = b + dt * c + q * dt * dt / 2;
    *vv = c + q * dt;
}

void robot_track_predict(const robot_tracker_config *cfg, const robot_track_state *s, double t,
                         robot_track *out)
{
    double dt = t - s->t_update, pp = s->p_pp, pv = s->p_pv, vv = s->p_vv;
    if (dt < 0)
        dt = 0;
    propagate(cfg->accel_noise, dt, &pp, &pv, &vv);
    out->id = s->id;
    out->source = ROBOT_TRACK_ONBOARD;
    out->x = s->x + s->vx * dt;
    out->y = s->y + s->vy * dt;
    out->hx = out->hy = 0;
    if (s->rigid) {
        /* The shape as last seen, moved along the filter's velocity. */
        out->x = s->cap_x + s->vx * dt;
        out->y = s->cap_y + s->vy * dt;
        out->hx = s->cap_hx;
        out->hy = s->cap_hy;
    }
    out->vx = s->vx;
    out->vy = s->vy;
    out->radius = s->rigid ? s->cap_r : s->radius;
    out->pos_sigma = sqrt(pp > 0 ? pp : 0);
    out->vel_sigma = sqrt(vv > 0 ? vv : 0);
    out->age = dt;
}

typedef struct detection {
    double x, y, r;
    double sigma;       /* 1-sigma of the centre estimate, metres */
    int fitted;         /* the centre is a circle fit's */
    int informative;    /* enough returns that a failed fit says "not a disc" */
    int p0, np;         /* its beams: det_pts[p0 .. p0 + np - 1] */
    double cx, cy, hx, hy, cr;  /* the capsule round its returns (a fitted disc: h = 0) */
    int track;          /* associated track index, -1 none */
} detection;

/* Centre and extent of the returns px/py[i0..i1] (indices mod n, k of them)
 * seen from (sx, sy). */
static void detect(const robot_tracker *tr, const int *idx, int k, double sx, double sy,
                   detection *d)
{
    const double *px = tr->px, *py = tr->py;
    double mx = 0, my = 0, cx, cy, ux, uy, ul, half, r = 0;
    int i, fitted = 0;
    for (i = 0; i < k; i++) {
        mx += px[idx[i]];
        my += py[idx[i]];
    }
    mx /= k;
    my /= k;
    half = 0.5 * hypot(px[idx[k - 1]] - px[idx[0]], py[idx[k - 1]] - py[idx[0]]);
    ux = mx - sx;
    uy = my - sy;
    ul = hypot(ux, uy);
    ux = ul > 1e-9 ? ux / ul : 1;
    uy = ul > 1e-9 ? uy / ul : 0;
    cx = mx + ux * 0.6 * half;
    cy = my + uy * 0.6 * half;
    if (k >= 5) {
        /* Kasa fit in coordinates centred on the centroid:
         * minimise sum (u^2 + v^2 + D u + E v + F)^2. */
        double suu = 0, suv = 0, svv = 0, su3 = 0, sv3 = 0, suvv = 0, svuu = 0;
        double det, D, E, F, a, b, rr, R, res = 0;
        for (i = 0; i < k; i++) {
            double u = px[idx[i]] - mx, v = py[idx[i]] - my;
            suu += u * u;
            suv += u * v;
            svv += v * v;
            su3 += u * u * u;
            sv3 += v * v * v;
            suvv += u * v * v;
            svuu += v * u * u;
        }
        /* With sum u = sum v = 0 the normal equations reduce to
         * [suu suv; suv svv] [D; E] = -[su3 + suvv; sv3 + svuu],
         * F = -(suu + svv) / k. */
        det = suu * svv - suv * suv;
        if (fabs(det) > 1e-12) {
            double bu = -(su3 + suvv), bv = -(sv3 + svuu);
            D = (bu * svv - bv * suv) / det;
            E = (suu * bv - suv * bu) / det;
            F = -(suu + svv) / k;
            a = -D / 2;
            b = -E / 2;
            rr = a * a + b * b - F;
            if (rr > 0) {
                R = sqrt(rr);
                for (i = 0; i < k; i++) {
                    double e = hypot(px[idx[i]] - mx - a, py[idx[i]] - my - b) - R;
                    res += e * e;
                }
                res = sqrt(res / k);
                /* Behind the returns as seen from the sensor, not absurdly
                 * large, and the returns really on the circle. */
                if (R < tr->cfg.max_radius && R >= 0.9 * half &&
                    hypot(mx + a - sx, my + b - sy) > ul &&
                    res < 0.03 + 2 * tr->cfg.range_noise) {
                    cx = mx + a;
                    cy = my + b;
                    r = R;
                    fitted = 1;
                }
            }
        }
    }
    for (i = 0; i < k; i++) {
        double e = hypot(px[idx[i]] - cx, py[idx[i]] - cy);
        if (e > r)
            r = e;
    }
    /* A fitted circle's centre is known to about the range noise; a flat
     * face's centre moves with the view, the more the bigger the shape. */
    d->sigma = fitted ? 0.02 + 0.02 * r : 0.05 + 0.1 * r;
    d->fitted = fitted;
    d->informative = k >= 5;
    if (fitted) {
        d->cx = cx;
        d->cy = cy;
        d->hx = d->hy = 0;
        d->cr = r + 2 * tr->cfg.range_noise;
    } else {
        /* The principal axis of the returns; the capsule spans their
         * projections on it and covers their distance from it. */
        double sxx = 0, sxy = 0, syy = 0, th, ax, ay, lo = INFINITY, hi = -INFINITY, w = 0;
        for (i = 0; i < k; i++) {
            double u = px[idx[i]] - mx, v = py[idx[i]] - my;
            sxx += u * u;
            sxy += u * v;
            syy += v * v;
        }
        th = 0.5 * atan2(2 * sxy, sxx - syy);
        ax = cos(th);
        ay = sin(th);
        for (i = 0; i < k; i++) {
            double u = px[idx[i]] - mx, v = py[idx[i]] - my, a = u * ax + v * ay;
            double e = fabs(-u * ay + v * ax);
            lo = fmin(lo, a);
            hi = fmax(hi, a);
            w = fmax(w, e);
        }
        d->cx = mx + ax * 0.5 * (lo + hi);
        d->cy = my + ay * 0.5 * (lo + hi);
        d->hx = ax * 0.5 * (hi - lo);
        d->hy = ay * 0.5 * (hi - lo);
        d->cr = w + 2 * tr->cfg.range_noise;
    }
    d->x = cx;
    d->y = cy;
    d->r = r + 2 * tr->cfg.range_noise;
    d->track = -1;
}

#define MAX_DETECTIONS 128

/* The detection's returns, thinned evenly to at most ROBOT_TRACK_POINTS,
 * become the track's reference for the next match. */
static void keep_points(const robot_tracker *tr, robot_track_state *t, const detection *d)
{
    int i, n = d->np < ROBOT_TRACK_POINTS ? d->np : ROBOT_TRACK_POINTS;
    for (i = 0; i < n; i++) {
        int b = tr->det_pts[d->p0 + (int)((long)i * d->np / n)];
        t->ptx[i] = (float)tr->px[b];
        t->pty[i] = (float)tr->py[b];
    }
    t->n_pts = n;
}

/* A rigid track's shape is the capsule of its latest sighting. */
static void set_capsule(robot_track_state *t, const detection *d)
{
    t->cap_x = d->cx;
    t->cap_y = d->cy;
    t->cap_hx = d->hx;
    t->cap_hy = d->hy;
    t->cap_r = d->cr;
}

/* The largest distance from (cx, cy) to the detection's returns, plus the
 * range noise twice. */
static double extent(const robot_tracker *tr, const detection *d, double cx, double cy)
{
    double r = 0;
    int i;
    for (i = 0; i < d->np; i++) {
        int b = tr->det_pts[d->p0 + i];
        double e = hypot(tr->px[b] - cx, tr->py[b] - cy);
        if (e > r)
            r = e;
    }
    return r + 2 * tr->cfg.range_noise;
}

/* Translation-only ICP, point to line: how far the returns moved since the
 * track's last sighting, starting from the predicted shift (gx, gy). Each
 * round pairs every new return with the nearest old one (shifted) and
 * solves for the shift that best closes the pairs' gaps along the old
 * surface's normals. Along a flat face nothing can be told (the face
 * slides on itself), and the small damping term keeps the prediction
 * there: a plain point-to-point ICP reads the face's visible end moving
 * with the robot's view as the shape moving. Returns 0 with (*mx, *my), or
 * -1 when too few returns pair up (the view changed too much to tell). */
static int match(const robot_tracker *tr, const robot_track_state *t, const detection *d,
                 double gx, double gy, double *mx, double *my)
{
    double nx[ROBOT_TRACK_POINTS], ny[ROBOT_TRACK_POINTS];
    double tx = gx, ty = gy, gate = 0.3;
    int it, i, q, used = 0, n = t->n_pts;
    if (n < 3 || d->np < 3)
        return -1;
    for (q = 0; q < n; q++) {
        int a = q > 0 ? q - 1 : q, b = q + 1 < n ? q + 1 : q;
        double ux = t->ptx[b] - t->ptx[a], uy = t->pty[b] - t->pty[a], ul = hypot(ux, uy);
        nx[q] = ul > 1e-9 ? -uy / ul : 0;
        ny[q] = ul > 1e-9 ? ux / ul : 0;
    }
    for (it = 0; it < 5; it++) {
        double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0, lam, det;
        used = 0;
        for (i = 0; i < d->np; i++) {
            int bb = tr->det_pts[d->p0 + i], bq = -1;
            double best = INFINITY, ex = 0, ey = 0, r;
            for (q = 0; q < n; q++) {
                double fx = tr->px[bb] - (t->ptx[q] + tx), fy = tr->py[bb] - (t->pty[q] + ty);
                double e = fx * fx + fy * fy;
                if (e < best) {
                    best = e;
                    bq = q;
                    ex = fx;
                    ey = fy;
                }
            }
            if (bq < 0 || best >= gate * gate)
                continue;
            r = ex * nx[bq] + ey * ny[bq];
            a11 += nx[bq] * nx[bq];
            a12 += nx[bq] * ny[bq];
            a22 += ny[bq] * ny[bq];
            b1 += nx[bq] * r;
            b2 += ny[bq] * r;
            used++;
        }
        if (used < 3)
            return -1;
        /* The damping pulls the total shift towards none: along a flat
         * face (no information) the shape is taken to stand still, not to
         * keep sliding as predicted, which would feed its own velocity. */
        lam = 1e-3 * used;
        a11 += lam;
        a22 += lam;
        b1 -= lam * tx;
        b2 -= lam * ty;
        det = a11 * a22 - a12 * a12;
        if (!(det > 0))
            return -1;
        tx += (a22 * b1 - a12 * b2) / det;
        ty += (a11 * b2 - a12 * b1) / det;
        gate = 0.2;
    }
    /* A match of a few returns out of many is a guess, not a measurement. */
    if (used * 3 < d->np)
        return -1;
    *mx = tx;
    *my = ty;
    return 0;
}

int robot_tracker_update(robot_tracker *tr, const robot_scan *s)
{
    const robot_tracker_config *k = &tr->cfg;
    detection det[MAX_DETECTIONS];
    int *idx = tr->idx, n_det_pts = 0;
    int n = s ? s->n : 0, nd = 0, i, start, wrap, j;
    double step;

    if (!s || n < 2 || n > ROBOT_TRACKER_MAX_BEAMS || !s->ranges || !isfinite(s->x) ||
        !isfinite(s->y) || !isfinite(s->heading) || !isfinite(s->angle_min) ||
        !(s->angle_step > 0) || !isfinite(s->angle_step) || !isfinite(s->t) ||
        !(s->range_max > 0) || !isfinite(s->range_max))
        return -1;
    for (i = 0; i < tr->n_tracks; i++)
        if (s->t < tr->tracks[i].t_update)
            return -1;
    step = s->angle_step;
    tr->scans++;

    /* 1. What is a wall of the map, what is not. */
    for (i = 0; i < n; i++) {
        double r = s->ranges[i], a, c, sn, reach, f;
        tr->kind[i] = 0;
        if (!(r > 0) || !isfinite(r) || r > s->range_max * 1.01)
            continue;
        tr->returns++;
        a = s->heading + s->angle_min + i * step;
        c = cos(a);
        sn = sin(a);
        tr->px[i] = s->x + c * r;
        tr->py[i] = s->y + sn * r;
        reach = r + k->static_tol;
        f = tr->ray(tr->ray_ctx, s->x, s->y, s->x + c * reach, s->y + sn * reach);
        if (f < 1.0) {
            tr->kind[i] = 1;
            tr->static_returns++;
        } else {
            tr->kind[i] = 2;
        }
    }

    /* 2. Clusters in bearing order. A full circle wraps: start after a
     * beam that is not a mover's return, so no cluster is cut in two. */
    wrap = fabs(step * n - 2 * 3.14159265358979323846) < 1.5 * step;
    start = 0;
    if (wrap)
        for (i = 0; i < n; i++)
            if (tr->kind[i] != 2) {
                start = (i + 1) % n;
                break;
            }
    {
        int k_in = 0, gap = 0, last = -1;
        for (j = 0; j <= n; j++) {
            int b = (start + j) % n, flush = j == n;
            if (!flush && tr->kind[b] == 2 && k_in > 0) {
                double rmin = fmin(s->ranges[last], s->ranges[b]);
                double lim = k->join_dist + k->join_slope * rmin * step * (gap + 1);
                flush = gap > k->bridge_beams ||
                        hypot(tr->px[b] - tr->px[last], tr->py[b] - tr->py[last]) > lim;
            } else if (!flush && tr->kind[b] == 1) {
                flush = 1; /* a wall between: two things, or none */
            } else if (!flush && tr->kind[b] == 0) {
                gap += k_in > 0;
                continue;
            }
            if (flush && k_in > 0) {
                if (k_in >= 2 && nd < MAX_DETECTIONS) {
                    detect(tr, idx, k_in, s->x, s->y, &det[nd]);
                    if (det[nd].r <= k->max_radius) {
                        det[nd].p0 = n_det_pts;
                        det[nd].np = k_in;
                        memcpy(tr->det_pts + n_det_pts, idx, (size_t)k_in * sizeof *idx);
                        n_det_pts += k_in;
                        nd++;
                    }
                }
                k_in = 0;
            }
            if (j < n && tr->kind[b] == 2) {
                idx[k_in++] = b;
                last = b;
                gap = 0;
            }
        }
    }
    tr->detections += nd;

    /* 3. Association, nearest pair first, within the gate. */
    {
        int used_t[ROBOT_TRACKER_MAX_TRACKS] = {0};
        robot_track pred[ROBOT_TRACKER_MAX_TRACKS];
        for (i = 0; i < tr->n_tracks; i++)
            robot_track_predict(k, &tr->tracks[i], s->t, &pred[i]);
        for (;;) {
            int bi = -1, bj = -1;
            double best = INFINITY;
            for (i = 0; i < tr->n_tracks; i++) {
                if (used_t[i])
                    continue;
                for (j = 0; j < nd; j++) {
                    double d, g;
                    if (det[j].track >= 0)
                        continue;
                    /* Like with like: a rigid track is a capsule now, and so
                     * is every detection. */
                    if (tr->tracks[i].rigid)
                        d = hypot(det[j].cx - pred[i].x, det[j].cy - pred[i].y);
                    else
                        d = hypot(det[j].x - pred[i].x, det[j].y - pred[i].y);
                    g = k->gate + 3 * pred[i].pos_sigma +
                        0.5 * fmax(pred[i].radius + hypot(pred[i].hx, pred[i].hy),
                                   det[j].cr + hypot(det[j].hx, det[j].hy));
                    if (d <= g && d < best) {
                        best = d;
                        bi = i;
                        bj = j;
                    }
                }
            }
            if (bi < 0)
                break;
            used_t[bi] = 1;
            det[bj].track = bi;
        }
    }

    /* 4. Filter updates for the matched tracks. */
    for (j = 0; j < nd; j++) {
        robot_track_state *t;
        double dt, sm, S, k0, k1, pp, pv, vv, ex, ey, zx, zy, r;
        if (det[j].track < 0)
            continue;
        t = &tr->tracks[det[j].track];
        dt = s->t - t->t_update;
        pp = t->p_pp;
        pv = t->p_pv;
        vv = t->p_vv;
        propagate(k->accel_noise, dt, &pp, &pv, &vv);
        zx = det[j].x;
        zy = det[j].y;
        sm = det[j].sigma;
        if (!det[j].fitted && det[j].informative && !t->rigid)
            t->rigid = 1;
        if (t->rigid) {
            double mx, my;
            if (match(tr, t, &det[j], t->vx * dt, t->vy * dt, &mx, &my) == 0) {
                /* Where the reference point went with the returns. */
                zx = t->x + mx;
                zy = t->y + my;
                sm = 0.03 + 2 * k->range_noise;
            }
        }
        t->x += t->vx * dt;
        t->y += t->vy * dt;
        S = pp + sm * sm;
        k0 = pp / S;
        k1 = pv / S;
        ex = zx - t->x;
        ey = zy - t->y;
        t->x += k0 * ex;
        t->y += k0 * ey;
        t->vx += k1 * ex;
        t->vy += k1 * ey;
        t->p_pp = (1 - k0) * pp;
        t->p_pv = (1 - k0) * pv;
        t->p_vv = vv - k1 * pv;
        {
            /* No mover is that fast: a jump of the centre estimate (two
             * shapes in one cluster, a view that changed) is not speed. */
            double sp = hypot(t->vx, t->vy), lim = 1.5 * k->max_speed;
            if (sp > lim) {
                t->vx *= lim / sp;
                t->vy *= lim / sp;
            }
        }
        /* A disc's extent follows its fits; a rigid shape's grows to
         * cover every face it has been seen with (the faces out of view are
         * still there). */
        if (t->rigid) {
            set_capsule(t, &det[j]);
        } else {
            r = extent(tr, &det[j], t->x, t->y);
            t->radius = r > t->radius ? r : t->radius + 0.1 * (r - t->radius);
        }
        keep_points(tr, t, &det[j]);
        t->t_update = s->t;
        t->hits++;
    }

    /* 5. Lost tracks go; unmatched detections start new ones. */
    for (i = 0; i < tr->n_tracks;) {
        if (s->t - tr->tracks[i].t_update > k->lost_s) {
            /* Order is not kept: ids identify tracks, not their slots. */
            tr->tracks[i] = tr->tracks[--tr->n_tracks];
            tr->tracks_lost++;
            /* Detections point at slots: move the one that pointed at the
             * last slot to its new place. */
            for (j = 0; j < nd; j++)
                if (det[j].track == tr->n_tracks)
                    det[j].track = i;
            continue;
        }
        i++;
    }
    for (j = 0; j < nd; j++) {
        robot_track_state *t;
        double sm;
        if (det[j].track >= 0 || tr->n_tracks >= ROBOT_TRACKER_MAX_TRACKS)
            continue;
        t = &tr->tracks[tr->n_tracks++];
        memset(t, 0, sizeof *t);
        sm = 0.03 + 0.05 * det[j].r;
        t->id = tr->next_id++;
        t->x = det[j].x;
        t->y = det[j].y;
        t->p_pp = sm * sm;
        t->p_pv = 0;
        t->p_vv = k->max_speed * k->max_speed;
        t->radius = det[j].r;
        t->t_update = t->t_first = s->t;
        t->hits = 1;
        t->rigid = !det[j].fitted && det[j].informative;
        set_capsule(t, &det[j]);
        keep_points(tr, t, &det[j]);
        tr->tracks_made++;
    }
    return nd;
}

int robot_tracker_tracks(const robot_tracker *tr, double t, robot_track *out, int cap)
{
    int i, m = 0;
    for (i = 0; i < tr->n_tracks && m < cap; i++) {
        if (tr->tracks[i].hits < 2)
            continue; /* tentative: one sighting may be a stray return */
        robot_track_predict(&tr->cfg, &tr->tracks[i], t, &out[m++]);
    }
    return m;
}
