// world.cpp - the robot's world on Box2D 2.4 (see world.h).
//
// Box2D works in float; the field sizes here (tens to a few hundred metres)
// keep float's resolution well under a millimetre. Box2D's own asserts are
// compiled out in Debian's build, so every shape is checked here before it
// reaches b2PolygonShape::Set, which otherwise silently turns a degenerate
// polygon into a 2 m box.
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <new>
#include <vector>

#include <gadpp/rng.h>
#include <gadpp_host/polygon.h>

#include "world.h"

namespace {

enum Tag : uintptr_t { TAG_NONE = 0, TAG_ROBOT = 1, TAG_STATIC = 2, TAG_MOVER = 3 };

// Box2D welds vertices closer than half a linear slop (2.5 mm); keep pieces
// well clear of that, and of zero area, so Set() never degenerates.
const double kMinEdge = 0.006;
const double kMinArea = 1e-5;
// A scripted obstacle faster than this between two steps is a jump (a
// script's discontinuity), done by teleport rather than by velocity.
const double kTeleportSpeed = 100.0;

Tag tag_of(b2Fixture *f) // non-const: GetUserData() has no const overload in 2.4.1
{
    return static_cast<Tag>(f->GetUserData().pointer & 15);
}

// Counts collisions as contact episodes: a graze that touches, parts and
// touches again within kRegraze seconds is one collision, not three.
const double kRegraze = 0.5;

// Fixture user data: the tag in the low 4 bits, a mover's scenario id above.
uintptr_t mover_data(int id)
{
    return TAG_MOVER | ((uintptr_t)(unsigned)id << 4);
}

class Contacts : public b2ContactListener {
public:
    int begun = 0;
    int touching = 0;
    double now = 0;            // world time of the step being solved
    double last_end = -1e300;  // when the robot last stopped touching anything
    std::vector<robot_world_collision> log;
    b2Body *robot = nullptr;
    void BeginContact(b2Contact *c) override
    {
        Tag a = tag_of(c->GetFixtureA()), b = tag_of(c->GetFixtureB());
        if ((a == TAG_ROBOT) == (b == TAG_ROBOT))
            return;
        if (touching == 0 && now - last_end > kRegraze) {
            b2Fixture *other = a == TAG_ROBOT ? c->GetFixtureB() : c->GetFixtureA();
            uintptr_t u = other->GetUserData().pointer;
            robot_world_collision e;
            e.t = now;
            e.obstacle_id = tag_of(other) == TAG_MOVER ? (int)(u >> 4) : 0;
            e.x = robot ? robot->GetPosition().x : 0;
            e.y = robot ? robot->GetPosition().y : 0;
            if (log.size() < 1000)
                log.push_back(e);
            begun++;
        }
        touching++;
    }
    void EndContact(b2Contact *c) override
    {
        Tag a = tag_of(c->GetFixtureA()), b = tag_of(c->GetFixtureB());
        if ((a == TAG_ROBOT) == (b == TAG_ROBOT))
            return;
        if (--touching == 0)
            last_end = now;
    }
};

struct Mover {
    const gadpp_scn_obstacle *o;
    b2Body *body;
    double vx, vy; // scripted velocity at the world's time
};

struct Vec {
    double x, y;
};

void set_err(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void set_err(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || !errlen)
        return;
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

double cross(Vec o, Vec a, Vec b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double signed_area(const std::vector<Vec> &p)
{
    double a = 0;
    for (size_t i = 0, n = p.size(); i < n; i++) {
        const Vec &u = p[i], &v = p[(i + 1) % n];
        a += u.x * v.y - v.x * u.y;
    }
    return 0.5 * a;
}

bool convex_ccw(const std::vector<Vec> &p)
{
    size_t n = p.size();
    for (size_t i = 0; i < n; i++)
        if (cross(p[i], p[(i + 1) % n], p[(i + 2) % n]) < 0)
            return false;
    return true;
}

std::vector<gadpp_map_point> map_points(const std::vector<Vec> &p)
{
    std::vector<gadpp_map_point> q(p.size());
    for (size_t i = 0; i < p.size(); i++)
        q[i] = {p[i].x, p[i].y};
    return q;
}

// The map loader's and the base station's definition (gadpp_host/polygon.h).
bool is_simple(const std::vector<Vec> &p)
{
    std::vector<gadpp_map_point> q = map_points(p);
    return gadpp_polygon_check(q.data(), (int)q.size(), nullptr) != 0;
}

// Ear clipping of a simple polygon into ccw triangles: the same triangles
// the base station's exact check makes. Returns false when no ear can be
// found (the polygon crosses itself).
bool triangulate(const std::vector<Vec> &p, std::vector<std::vector<Vec>> &out)
{
    std::vector<gadpp_map_point> q = map_points(p);
    std::vector<int> work(q.size());
    std::vector<int> tri(q.size() >= 3 ? 3 * (q.size() - 2) : 0);
    int made = gadpp_polygon_triangulate(q.data(), (int)q.size(), work.data(), tri.data());
    if (made < 0)
        return false;
    for (size_t t = 0; t < (size_t)made; t++)
        out.push_back({p[(size_t)tri[3 * t]], p[(size_t)tri[3 * t + 1]], p[(size_t)tri[3 * t + 2]]});
    return true;
}

// True when Box2D can take the convex ccw piece as it is.
bool piece_ok(const std::vector<Vec> &p)
{
    if (p.size() < 3 || p.size() > (size_t)b2_maxPolygonVertices)
        return false;
    if (signed_area(p) < kMinArea)
        return false;
    for (size_t i = 0; i < p.size(); i++)
        for (size_t j = i + 1; j < p.size(); j++)
            if (std::hypot(p[i].x - p[j].x, p[i].y - p[j].y) < kMinEdge)
                return false;
    return true;
}

// Splits a convex ccw polygon into fans of at most 8 vertices sharing p[0].
void split_convex(const std::vector<Vec> &p, std::vector<std::vector<Vec>> &out)
{
    const size_t maxv = b2_maxPolygonVertices;
    if (p.size() <= maxv) {
        out.push_back(p);
        return;
    }
    for (size_t k = 1; k + 1 < p.size(); k += maxv - 2) {
        std::vector<Vec> piece{p[0]};
        for (size_t j = k; j < p.size() && j <= k + maxv - 2; j++)
            piece.push_back(p[j]);
        out.push_back(piece);
    }
}

} // namespace

struct robot_world {
    robot_world_config cfg;
    b2World world{b2Vec2(0.0f, 0.0f)};
    Contacts contacts;
    b2Body *ground = nullptr; // one static body holds every static fixture
    b2Body *robot = nullptr;
    std::vector<Mover> movers;
    double t = 0;
    double heading = 0;
    double v_meas = 0, omega_cmd = 0, v_cmd = 0;
    double distance = 0;
    int have_field = 0;
    double fx0 = 0, fy0 = 0, fx1 = 0, fy1 = 0;
    robot_safety safety{};          // the reference mode's rule state (robot_world_speed_cap)
    std::vector<robot_track> truth; // its tracks, rebuilt every call
    // The lidar (robot_world_scan): its settings and its own generator, so
    // that its noise never shifts another consumer's random sequence.
    robot_lidar_config lidar = {};
    gadpp_rng lidar_rng = {};
};

namespace {

int add_pieces(robot_world *w, const std::vector<std::vector<Vec>> &pieces, char *err,
               size_t errlen)
{
    int made = 0;
    for (const auto &p : pieces) {
        if (!piece_ok(p))
            continue; // a sliver from the split: it has no interior to hit
        b2Vec2 v[b2_maxPolygonVertices];
        for (size_t i = 0; i < p.size(); i++)
            v[i].Set((float)p[i].x, (float)p[i].y);
        b2PolygonShape shape;
        shape.Set(v, (int32)p.size());
        b2FixtureDef fd;
        fd.shape = &shape;
        fd.friction = 0.3f;
        fd.userData.pointer = TAG_STATIC;
        w->ground->CreateFixture(&fd);
        made++;
    }
    if (made == 0) {
        set_err(err, errlen, "polygon is degenerate (no piece of area >= %g m^2 "
                "with edges >= %g m)", kMinArea, kMinEdge);
        return -1;
    }
    return made;
}

void place_mover(robot_world *w, Mover &m, double t)
{
    double x, y, vx, vy;
    int present = gadpp_scn_obstacle_at(m.o, t, &x, &y, &vx, &vy);
    m.body->SetTransform(b2Vec2((float)x, (float)y), 0.0f);
    m.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    m.body->SetEnabled(present != 0);
    m.vx = vx;
    m.vy = vy;
    (void)w;
}

// The lidar's ray: the nearest fixture of any body but the robot's own.
// Disabled bodies (hidden movers) have no broad-phase proxies in Box2D 2.4,
// so a ray never meets them.
class RayNearest : public b2RayCastCallback {
public:
    float fraction = 1.0f;
    bool hit = false;
    float ReportFixture(b2Fixture *f, const b2Vec2 &, const b2Vec2 &, float frac) override
    {
        if (tag_of(f) == TAG_ROBOT)
            return -1.0f; // pass through the sensor's own body
        if (frac < fraction)
            fraction = frac;
        hit = true;
        return frac; // clip: only nearer fixtures are reported after this
    }
};

// A standard normal deviate (Marsaglia's polar method) from the lidar's
// generator: two uniforms per try, about 1.27 tries a deviate.
double lidar_gauss(gadpp_rng *rng)
{
    for (;;) {
        double u = 2.0 * (double)gadpp_rng_uniform(rng) - 1.0;
        double v = 2.0 * (double)gadpp_rng_uniform(rng) - 1.0;
        double s = u * u + v * v;
        if (s > 0.0 && s < 1.0)
            return u * std::sqrt(-2.0 * std::log(s) / s);
    }
}

class RayClosest : public b2RayCastCallback {
public:
    float fraction = 1.0f;
    float ReportFixture(b2Fixture *f, const b2Vec2 &, const b2Vec2 &, float frac) override
    {
        if (tag_of(f) != TAG_STATIC)
            return -1.0f; // the robot itself and movers are not walls
        if (frac < fraction)
            fraction = frac;
        return frac;
    }
};

} // namespace

extern "C" {

robot_world *robot_world_create(const robot_world_config *cfg, char *err, size_t errlen)
{
    robot_world_config k = {};
    if (cfg)
        k = *cfg;
    // The safety fields' defaults and bounds are the rule's own (safety.h):
    // it checks them, and the world takes them back filled in.
    robot_safety rule;
    robot_safety_config sc = {};
    sc.radius = k.radius;
    sc.max_speed = k.max_speed;
    sc.max_accel = k.max_accel;
    sc.margin = k.safety_margin;
    sc.horizon = k.safety_horizon;
    sc.spread = k.safety_spread;
    char sub[200];
    if (robot_safety_init(&rule, &sc, sub, sizeof sub) < 0) {
        set_err(err, errlen, "world config: %s", sub);
        return nullptr;
    }
    k.radius = rule.cfg.radius;
    k.max_speed = rule.cfg.max_speed;
    k.max_accel = rule.cfg.max_accel;
    k.safety_margin = rule.cfg.margin;
    k.safety_horizon = rule.cfg.horizon;
    k.safety_spread = rule.cfg.spread; // 0: none
    if (k.dt == 0)
        k.dt = 1.0 / 60.0;
    if (!std::isfinite(k.dt) || k.dt <= 0 || k.dt > 1) {
        set_err(err, errlen, "world config: dt = %g, expected 0 (default) or in (0, 1]", k.dt);
        return nullptr;
    }
    robot_world *w = new (std::nothrow) robot_world;
    if (!w) {
        set_err(err, errlen, "world: out of memory");
        return nullptr;
    }
    w->cfg = k;
    w->safety = rule;
    w->world.SetContactListener(&w->contacts);
    b2BodyDef gd; // static
    w->ground = w->world.CreateBody(&gd);

    b2BodyDef rd;
    rd.type = b2_dynamicBody;
    rd.fixedRotation = true; // heading is the world's, a disc has no use for spin
    rd.bullet = true;        // never tunnel through a thin wall at speed
    w->robot = w->world.CreateBody(&rd);
    b2CircleShape disc;
    disc.m_radius = (float)k.radius;
    b2FixtureDef fd;
    fd.shape = &disc;
    fd.density = 1.0f;
    fd.friction = 0.3f;
    fd.userData.pointer = TAG_ROBOT;
    w->robot->CreateFixture(&fd);
    w->contacts.robot = w->robot;
    if (robot_world_set_lidar(w, nullptr, err, errlen) < 0) {
        delete w;
        return nullptr;
    }
    return w;
}

void robot_world_destroy(robot_world *w)
{
    delete w;
}

int robot_world_add_box(robot_world *w, double x0, double y0, double x1, double y1,
                        char *err, size_t errlen)
{
    double x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
    if (!(x1 > x0) || !(y1 > y0)) {
        set_err(err, errlen, "box [%g, %g] x [%g, %g] is empty", x0, x1, y0, y1);
        return -1;
    }
    return robot_world_add_polygon(w, x, y, 4, err, errlen);
}

int robot_world_add_polygon(robot_world *w, const double *x, const double *y, int n,
                            char *err, size_t errlen)
{
    if (n < 3 || !x || !y) {
        set_err(err, errlen, "polygon with %d vertices, needs >= 3", n);
        return -1;
    }
    std::vector<Vec> p;
    for (int i = 0; i < n; i++) {
        if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
            set_err(err, errlen, "polygon vertex %d (%g, %g) is not finite", i, x[i], y[i]);
            return -1;
        }
        p.push_back({x[i], y[i]});
    }
    if (!is_simple(p)) {
        set_err(err, errlen, "polygon of %d vertices is not simple (its edges cross)", n);
        return -1;
    }
    double area = signed_area(p);
    if (std::fabs(area) < kMinArea) {
        set_err(err, errlen, "polygon has zero area");
        return -1;
    }
    if (area < 0)
        std::reverse(p.begin(), p.end());
    std::vector<std::vector<Vec>> pieces;
    if (convex_ccw(p)) {
        split_convex(p, pieces);
    } else if (!triangulate(p, pieces)) {
        set_err(err, errlen, "polygon of %d vertices is not simple (its edges cross)", n);
        return -1;
    }
    return add_pieces(w, pieces, err, errlen);
}

int robot_world_add_circle(robot_world *w, double cx, double cy, double r, char *err,
                           size_t errlen)
{
    if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(r) || r < kMinEdge) {
        set_err(err, errlen, "circle (%g, %g) r %g: needs a finite centre and r >= %g",
                cx, cy, r, kMinEdge);
        return -1;
    }
    b2CircleShape c;
    c.m_p.Set((float)cx, (float)cy);
    c.m_radius = (float)r;
    b2FixtureDef fd;
    fd.shape = &c;
    fd.friction = 0.3f;
    fd.userData.pointer = TAG_STATIC;
    w->ground->CreateFixture(&fd);
    return 1;
}

int robot_world_add_map(robot_world *w, const gadpp_map *m, char *err, size_t errlen)
{
    int made = 0, r;
    char sub[200];
    for (int i = 0; i < m->n_polygons; i++) {
        const gadpp_map_polygon *pg = &m->polygons[i];
        std::vector<double> x((size_t)pg->n), y((size_t)pg->n);
        for (int j = 0; j < pg->n; j++) {
            x[(size_t)j] = pg->pts[j].x;
            y[(size_t)j] = pg->pts[j].y;
        }
        r = robot_world_add_polygon(w, x.data(), y.data(), pg->n, sub, sizeof sub);
        if (r < 0) {
            set_err(err, errlen, "map %s: polygon %d: %s", m->name, i + 1, sub);
            return -1;
        }
        made += r;
    }
    for (int i = 0; i < m->n_circles; i++) {
        const gadpp_map_circle *c = &m->circles[i];
        r = robot_world_add_circle(w, c->c.x, c->c.y, c->r, sub, sizeof sub);
        if (r < 0) {
            set_err(err, errlen, "map %s: circle %d: %s", m->name, i + 1, sub);
            return -1;
        }
        made += r;
    }
    if (m->grid && m->grid_w > 0 && m->grid_h > 0) {
        // Row runs of blocked cells, merged downwards while a run of the
        // same columns continues: a few hundred boxes instead of 10^5 cells.
        struct Rect {
            int c0, c1, r0, r1; // columns [c0, c1), rows [r0, r1)
        };
        std::vector<Rect> open, done;
        for (int row = 0; row <= m->grid_h; row++) {
            std::vector<Rect> runs;
            if (row < m->grid_h) {
                const uint8_t *g = m->grid + (size_t)row * (size_t)m->grid_w;
                for (int c = 0; c < m->grid_w;) {
                    if (!g[c]) {
                        c++;
                        continue;
                    }
                    int c0 = c;
                    while (c < m->grid_w && g[c])
                        c++;
                    runs.push_back({c0, c, row, row + 1});
                }
            }
            std::vector<Rect> next;
            for (auto &run : runs) {
                bool joined = false;
                for (auto &o : open) {
                    if (o.c0 == run.c0 && o.c1 == run.c1 && o.r1 == row) {
                        o.r1 = row + 1;
                        next.push_back(o);
                        o.r1 = -1; // taken
                        joined = true;
                        break;
                    }
                }
                if (!joined)
                    next.push_back(run);
            }
            for (auto &o : open)
                if (o.r1 == row)
                    done.push_back(o);
            open.swap(next);
        }
        for (const auto &b : done) {
            double x0 = m->origin_x + b.c0, x1 = m->origin_x + b.c1;
            double y0 = m->origin_y + b.r0, y1 = m->origin_y + b.r1;
            b2PolygonShape box;
            box.SetAsBox((float)(0.5 * (x1 - x0)), (float)(0.5 * (y1 - y0)),
                         b2Vec2((float)(0.5 * (x0 + x1)), (float)(0.5 * (y0 + y1))), 0.0f);
            b2FixtureDef fd;
            fd.shape = &box;
            fd.friction = 0.3f;
            fd.userData.pointer = TAG_STATIC;
            w->ground->CreateFixture(&fd);
            made++;
        }
    }
    if (!(m->width > 0) || !(m->height > 0) || !std::isfinite(m->origin_x) ||
        !std::isfinite(m->origin_y)) {
        set_err(err, errlen, "map %s: extent %g x %g is empty", m->name, m->width, m->height);
        return -1;
    }
    w->have_field = 1;
    w->fx0 = m->origin_x;
    w->fy0 = m->origin_y;
    w->fx1 = m->origin_x + m->width;
    w->fy1 = m->origin_y + m->height;
    if (!w->cfg.no_walls) {
        const double t = 1.0; // everything outside the extent is blocked
        made += robot_world_add_box(w, w->fx0 - t, w->fy0 - t, w->fx1 + t, w->fy0, err, errlen);
        made += robot_world_add_box(w, w->fx0 - t, w->fy1, w->fx1 + t, w->fy1 + t, err, errlen);
        made += robot_world_add_box(w, w->fx0 - t, w->fy0, w->fx0, w->fy1, err, errlen);
        made += robot_world_add_box(w, w->fx1, w->fy0, w->fx1 + t, w->fy1, err, errlen);
    }
    return made;
}

int robot_world_add_obstacle(robot_world *w, const gadpp_scn_obstacle *o, char *err,
                             size_t errlen)
{
    if (!o || o->n_waypoints < 1 || !o->waypoints) {
        set_err(err, errlen, "obstacle %d has no waypoints", o ? o->id : -1);
        return -1;
    }
    b2BodyDef bd;
    bd.type = b2_kinematicBody;
    b2Body *body = w->world.CreateBody(&bd);
    if (o->shape == 0) {
        if (!(o->radius >= kMinEdge) || !std::isfinite(o->radius)) {
            w->world.DestroyBody(body);
            set_err(err, errlen, "obstacle %d: radius %g", o->id, o->radius);
            return -1;
        }
        b2CircleShape c;
        c.m_radius = (float)o->radius;
        b2FixtureDef fd;
        fd.shape = &c;
        fd.userData.pointer = mover_data(o->id);
        body->CreateFixture(&fd);
    } else {
        std::vector<Vec> p;
        for (int i = 0; i < o->n_vertices && i < GADPP_SCN_MAX_VERTICES; i++)
            p.push_back({o->vertices[i].x, o->vertices[i].y});
        if (p.size() < 3 || signed_area(p) < kMinArea || !convex_ccw(p)) {
            w->world.DestroyBody(body);
            set_err(err, errlen, "obstacle %d: polygon of %d vertices is not convex ccw "
                    "with an area", o->id, o->n_vertices);
            return -1;
        }
        std::vector<std::vector<Vec>> pieces;
        split_convex(p, pieces);
        for (const auto &pc : pieces) {
            if (!piece_ok(pc))
                continue;
            b2Vec2 v[b2_maxPolygonVertices];
            for (size_t i = 0; i < pc.size(); i++)
                v[i].Set((float)pc[i].x, (float)pc[i].y);
            b2PolygonShape s;
            s.Set(v, (int32)pc.size());
            b2FixtureDef fd;
            fd.shape = &s;
            fd.userData.pointer = mover_data(o->id);
            body->CreateFixture(&fd);
        }
    }
    Mover m{o, body, 0, 0};
    place_mover(w, m, w->t);
    w->movers.push_back(m);
    return 0;
}

int robot_world_load_scenario(robot_world *w, const gadpp_scenario *s, char *err,
                              size_t errlen)
{
    char sub[240];
    if (robot_world_add_map(w, &s->map, sub, sizeof sub) < 0) {
        set_err(err, errlen, "scenario %s: %s", s->name, sub);
        return -1;
    }
    for (int i = 0; i < s->n_obstacles; i++) {
        if (robot_world_add_obstacle(w, &s->obstacles[i], sub, sizeof sub) < 0) {
            set_err(err, errlen, "scenario %s: %s", s->name, sub);
            return -1;
        }
    }
    robot_pose p;
    p.x = s->start.x;
    p.y = s->start.y;
    p.heading = std::atan2(s->goal.y - s->start.y, s->goal.x - s->start.x);
    robot_world_set_robot(w, p);
    return 0;
}

void robot_world_set_robot(robot_world *w, robot_pose pose)
{
    w->robot->SetTransform(b2Vec2((float)pose.x, (float)pose.y), 0.0f);
    w->robot->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    w->heading = robot_wrap_angle(pose.heading);
    w->v_meas = w->v_cmd = w->omega_cmd = 0;
}

void robot_world_set_time(robot_world *w, double t)
{
    w->t = t;
    w->contacts.now = t;
    for (auto &m : w->movers)
        place_mover(w, m, t);
}

void robot_world_step(robot_world *w, double v, double omega)
{
    const double dt = w->cfg.dt;
    const double t1 = w->t + dt;
    w->contacts.now = w->t; // hiding a mover below may end a contact too
    if (!std::isfinite(v))
        v = 0;
    if (!std::isfinite(omega))
        omega = 0;
    // Movers: land exactly on the script at t1; appear at the scripted
    // place, vanish (disabled: no contacts, no ray hits) while hidden.
    for (auto &m : w->movers) {
        double x0, y0, x1, y1, vx, vy;
        int now = gadpp_scn_obstacle_at(m.o, w->t, &x0, &y0, nullptr, nullptr);
        int next = gadpp_scn_obstacle_at(m.o, t1, &x1, &y1, &vx, &vy);
        (void)now;
        m.vx = vx;
        m.vy = vy;
        if (!next) {
            if (m.body->IsEnabled())
                m.body->SetEnabled(false);
            m.body->SetTransform(b2Vec2((float)x1, (float)y1), 0.0f);
            continue;
        }
        b2Vec2 pos = m.body->GetPosition();
        if (!m.body->IsEnabled()) {
            m.body->SetTransform(b2Vec2((float)x0, (float)y0), 0.0f);
            m.body->SetEnabled(true);
            pos = m.body->GetPosition();
        }
        double ux = (x1 - pos.x) / dt, uy = (y1 - pos.y) / dt;
        if (std::hypot(ux, uy) > kTeleportSpeed) {
            m.body->SetTransform(b2Vec2((float)x1, (float)y1), 0.0f);
            m.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
        } else {
            m.body->SetLinearVelocity(b2Vec2((float)ux, (float)uy));
        }
    }
    double c = std::cos(w->heading), s = std::sin(w->heading);
    b2Vec2 before = w->robot->GetPosition();
    w->robot->SetLinearVelocity(b2Vec2((float)(v * c), (float)(v * s)));
    w->world.Step((float)dt, 8, 3);
    b2Vec2 after = w->robot->GetPosition();
    b2Vec2 vel = w->robot->GetLinearVelocity();
    w->v_meas = vel.x * c + vel.y * s;
    w->v_cmd = v;
    w->omega_cmd = omega;
    w->heading = robot_wrap_angle(w->heading + omega * dt);
    w->distance += std::hypot((double)after.x - before.x, (double)after.y - before.y);
    w->t = t1;
}

robot_pose robot_world_pose(const robot_world *w)
{
    robot_pose p;
    b2Vec2 q = w->robot->GetPosition();
    p.x = q.x;
    p.y = q.y;
    p.heading = w->heading;
    return p;
}

double robot_world_time(const robot_world *w)
{
    return w->t;
}

double robot_world_dt(const robot_world *w)
{
    return w->cfg.dt;
}

void robot_world_velocity(const robot_world *w, double *v, double *omega)
{
    if (v)
        *v = w->v_meas;
    if (omega)
        *omega = w->omega_cmd;
}

int robot_world_collisions(const robot_world *w)
{
    return w->contacts.begun;
}

int robot_world_collision_at(const robot_world *w, int i, robot_world_collision *out)
{
    if (i < 0 || (size_t)i >= w->contacts.log.size())
        return -1;
    *out = w->contacts.log[(size_t)i];
    return 0;
}

int robot_world_touching(const robot_world *w)
{
    return w->contacts.touching;
}

double robot_world_distance(const robot_world *w)
{
    return w->distance;
}

int robot_world_body_count(const robot_world *w)
{
    return w->world.GetBodyCount();
}

int robot_world_field(const robot_world *w, double *x0, double *y0, double *x1, double *y1)
{
    if (x0)
        *x0 = w->fx0;
    if (y0)
        *y0 = w->fy0;
    if (x1)
        *x1 = w->fx1;
    if (y1)
        *y1 = w->fy1;
    return w->have_field;
}

// Free distance from the robot's disc along direction `dir` (radians) to
// the nearest static shape, capped at `range`. Five rays spanning the
// disc's width, each from the disc's centre line; a ray at lateral offset o
// meets the disc's rim at sqrt(r^2 - o^2), so that much is subtracted.
static double free_along(const robot_world *w, double dir, double range)
{
    const double r = w->cfg.radius;
    const double offs[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    double c = std::cos(dir), s = std::sin(dir);
    b2Vec2 p = w->robot->GetPosition();
    double best = range;
    for (double f : offs) {
        double o = f * r * 0.999;
        double front = std::sqrt(r * r - o * o);
        double len = range + front;
        b2Vec2 a((float)(p.x - s * o), (float)(p.y + c * o));
        b2Vec2 b((float)(a.x + c * len), (float)(a.y + s * len));
        RayClosest cb;
        w->world.RayCast(&cb, a, b);
        if (cb.fraction < 1.0f) {
            double free = cb.fraction * len - front;
            if (free < best)
                best = free < 0 ? 0 : free;
        }
    }
    return best;
}

double robot_world_free_ahead(const robot_world *w, double range)
{
    return free_along(w, w->heading, range);
}

// The safety rule's static geometry, answered from the Box2D world's static
// fixtures only (safety.h): a mover is the tracks' business, never a body.
static double free_along_cb(void *ctx, double dir, double range)
{
    return free_along(static_cast<const robot_world *>(ctx), dir, range);
}

static int sight_cb(void *ctx, double x0, double y0, double x1, double y1)
{
    return robot_world_sight(static_cast<const robot_world *>(ctx), x0, y0, x1, y1);
}

double robot_world_free_along(const robot_world *w, double dir, double range)
{
    return free_along(w, dir, range);
}

int robot_world_sight(const robot_world *w, double x0, double y0, double x1, double y1)
{
    RayClosest cb;
    w->world.RayCast(&cb, b2Vec2((float)x0, (float)y0), b2Vec2((float)x1, (float)y1));
    return cb.fraction >= 1.0f;
}

double robot_world_commanded_speed(const robot_world *w)
{
    return w->v_cmd;
}

void robot_world_safety_config(const robot_world *w, robot_safety_config *out)
{
    std::memset(out, 0, sizeof *out);
    out->radius = w->cfg.radius;
    out->max_speed = w->cfg.max_speed;
    out->max_accel = w->cfg.max_accel;
    out->margin = w->cfg.safety_margin;
    out->horizon = w->cfg.safety_horizon;
    // The world keeps 0 for "none" once its defaults are in; the rule's 0
    // means its default.
    out->spread = w->cfg.safety_spread > 0 ? w->cfg.safety_spread : -1.0;
}

int robot_world_truth_tracks(const robot_world *w, robot_track *out, int cap)
{
    int n = 0;
    for (const Mover &m : w->movers) {
        if (!m.body->IsEnabled())
            continue;
        if (n < cap) {
            b2Vec2 o = m.body->GetPosition();
            robot_track &t = out[n];
            t.id = m.o->id;
            t.source = ROBOT_TRACK_TRUTH;
            t.x = o.x;
            t.y = o.y;
            t.vx = m.vx;
            t.vy = m.vy;
            t.radius = m.o->radius;
            t.pos_sigma = 0;
            t.vel_sigma = 0;
            t.t = w->t;
        }
        n++;
    }
    return n;
}

void robot_world_safety_input(robot_world *w, robot_safety_input *in)
{
    b2Vec2 p = w->robot->GetPosition();
    std::memset(in, 0, sizeof *in);
    in->x = p.x;
    in->y = p.y;
    in->heading = w->heading;
    in->v = w->v_cmd;
    in->t = w->t;
    in->free_along = free_along_cb;
    in->sight = sight_cb;
    in->ctx = w;
}

double robot_world_speed_cap(robot_world *w, robot_hazard *why)
{
    if (w->cfg.safety_off) {
        robot_safety_reset(&w->safety);
        if (why)
            *why = ROBOT_HAZARD_NONE;
        return w->cfg.max_speed;
    }
    w->truth.resize(w->movers.size());
    robot_safety_input in;
    robot_world_safety_input(w, &in);
    in.n_tracks = robot_world_truth_tracks(w, w->truth.data(), (int)w->truth.size());
    in.tracks = w->truth.data();
    return robot_safety_cap(&w->safety, &in, why);
}

int robot_world_n_obstacles(const robot_world *w)
{
    return (int)w->movers.size();
}

int robot_world_get_obstacle(const robot_world *w, int i, robot_world_obstacle *out)
{
    if (i < 0 || (size_t)i >= w->movers.size())
        return -1;
    const Mover &m = w->movers[(size_t)i];
    b2Vec2 p = m.body->GetPosition();
    out->id = m.o->id;
    out->present = m.body->IsEnabled() ? 1 : 0;
    out->shape = m.o->shape;
    out->x = p.x;
    out->y = p.y;
    out->vx = m.vx;
    out->vy = m.vy;
    out->radius = m.o->radius;
    out->n_vertices = m.o->shape ? m.o->n_vertices : 0;
    out->vertices = m.o->vertices;
    return 0;
}

int robot_world_set_lidar(robot_world *w, const robot_lidar_config *cfg, char *err,
                          size_t errlen)
{
    robot_lidar_config k = {};
    if (cfg)
        k = *cfg;
    if (k.beams == 0)
        k.beams = 360;
    if (k.fov == 0)
        k.fov = 2 * ROBOT_PI;
    if (k.range_max == 0)
        k.range_max = 10.0;
    if (k.rate == 0)
        k.rate = 10.0;
    if (k.noise == 0)
        k.noise = 0.015;
    else if (k.noise < 0)
        k.noise = 0; // explicitly none
    if (k.dropout == 0)
        k.dropout = 0.01;
    else if (k.dropout < 0)
        k.dropout = 0;
    if (k.beams < 1 || k.beams > ROBOT_SCAN_MAX_BEAMS) {
        set_err(err, errlen, "lidar: beams = %d, expected 1..%d", k.beams, ROBOT_SCAN_MAX_BEAMS);
        return -1;
    }
    const struct {
        const char *name;
        double v, lo, hi;
        bool lo_open;
    } checks[] = {{"fov", k.fov, 0, 2 * ROBOT_PI + 1e-9, true},
                  {"range_max", k.range_max, 0, 1000, true},
                  {"rate", k.rate, 0, 1.0 / w->cfg.dt + 1e-9, true},
                  {"noise", k.noise, 0, 10, false},
                  {"dropout", k.dropout, 0, 1.0 - 1e-12, false}};
    for (const auto &c : checks) {
        if (!std::isfinite(c.v) || c.v > c.hi || (c.lo_open ? c.v <= c.lo : c.v < c.lo)) {
            set_err(err, errlen, "lidar: %s = %g, expected %s%g, %g]", c.name, c.v,
                    c.lo_open ? "(" : "[", c.lo, c.hi);
            return -1;
        }
    }
    w->lidar = k;
    gadpp_rng_seed(&w->lidar_rng, k.seed);
    return 0;
}

robot_lidar_config robot_world_lidar(const robot_world *w)
{
    return w->lidar;
}

void robot_world_scan(robot_world *w, robot_scan *out)
{
    const robot_lidar_config &k = w->lidar;
    const int n = k.beams;
    // A full turn spreads the beams evenly without repeating the one at
    // +pi; a narrower fan puts its first and last beam on its edges.
    const bool full = k.fov >= 2 * ROBOT_PI - 1e-9;
    double step = full ? k.fov / n : (n > 1 ? k.fov / (n - 1) : k.fov);
    double a0 = full ? -ROBOT_PI : (n > 1 ? -0.5 * k.fov : 0.0);
    b2Vec2 p = w->robot->GetPosition();
    out->t = w->t;
    out->x = p.x;
    out->y = p.y;
    out->heading = w->heading;
    out->angle_min = a0;
    out->angle_step = step;
    out->range_max = k.range_max;
    out->n_ranges = n;
    for (int i = 0; i < n; i++) {
        double a = w->heading + a0 + i * step;
        b2Vec2 q((float)(p.x + k.range_max * std::cos(a)), (float)(p.y + k.range_max * std::sin(a)));
        RayNearest cb;
        w->world.RayCast(&cb, p, q);
        // Both draws every beam, hit or not, so that the sequence depends
        // on the seed and the number of sweeps only.
        double drop = (double)gadpp_rng_uniform(&w->lidar_rng);
        double e = k.noise > 0 ? k.noise * lidar_gauss(&w->lidar_rng) : 0.0;
        double r = 0.0;
        if (cb.hit && drop >= k.dropout) {
            r = cb.fraction * k.range_max + e;
            // Noise does not turn a return into none, nor invent one beyond
            // the sensor's reach; a return is never at or behind the sensor.
            r = std::fmin(std::fmax(r, 1e-3), k.range_max);
        }
        out->ranges[i] = (float)r;
    }
}

} // extern "C"
