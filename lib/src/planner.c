/*
 * planner.c - GADPP: the genetic algorithm of the paper (section 3.2-3.3,
 * Algorithm 1) choosing Bezier control points, in two modes.
 *
 * ---- Common to both modes (the paper as written) ----
 * Genes are the field's cells (row-major index); obstacle cells (the
 * paper's -1) are never control points. A chromosome is the sorted list of
 * its selected cells (planner_ga.c says why). Validation runs the paper's
 * three sub-processes, in this order: 'Obstacles' (every control point on a
 * free cell), 'Distance threshold' (every pair of control points, start and
 * goal included, at least r apart) and 'Valid path' (the curve, flattened
 * within a tolerance of 5% of a cell (2% with radius 0, where no
 * inflation covers the tolerance; with a radius, as much as the cell
 * inflation leaves room for, see flatten_tol), touches no blocked cell of the field
 * inflated by the robot radius plus that tolerance). Fitness is f = 1/D, D
 * the arc length (equation 4-5). A generation begins with reproduction (the
 * best chromosome is copied unchanged), then pairs q_a != q_b are drawn by
 * the roulette wheel (equations 6-7), crossed at one point with probability
 * alpha, each child mutated with probability beta, and evaluated; an invalid
 * child is abandoned and its parent takes its place (Fig. 5: "otherwise, the
 * chromosome is abandoned"), so the pool stays valid. The run stops after Z
 * generations, after stall_generations without improvement, when the
 * evaluation budget is spent, or when should_stop says so.
 *
 * ---- GADPP_MODE_PAPER: one Bezier curve (README may quote this block) ----
 *   The curve's control points are the start, the selected cells' centres
 *   ordered by x in the direction of travel (ascending x when the goal lies
 *   at or right of the start, descending otherwise; ties by y, ascending when
 *   the goal lies at or above the start; the paper's Fig. 3 orders its
 *   points by x), and the
 *   goal: a single Bezier curve of degree n+1 for n selected cells (at most
 *   61, GADPP_BEZIER_MAX_POINTS - 3). Mutation flips one gene chosen uniformly
 *   among the free cells of the whole field; crossover cuts at a cell index
 *   j drawn uniformly in [0, cells). The initial pool is made by 3-point
 *   Bezier interpolation: each chromosome takes k cells spread along a
 *   quadratic Bezier curve from the start through a random free cell to the
 *   goal. A single x-ordered curve cannot wind back on itself, so spirals,
 *   U traps and mazes end in GADPP_ERR_NOPATH: that is the paper's method.
 *
 * ---- GADPP_MODE_DEFAULT: guided composite Bezier (this project's design) ----
 *   1. Guide. A* (astar.c) on the inflated grid finds a cell route, which is
 *      string-pulled while walking it back (a waypoint is kept only where
 *      the straight segment from the last waypoint would hit a blocked
 *      cell), giving an any-angle polyline through cell centres. Each turn
 *      is then moved to the corner point nearby (CORNER_GAP inside a free
 *      cell from a blocked corner) that shortens the route most, or split
 *      into two such points round the end of a thin wall, and waypoints
 *      that became redundant are dropped: a cell holding a waypoint stands
 *      for that point, not its centre, so control points can hug corners.
 *      A warm replan (gadpp_replan with a previous plan to the same goal)
 *      repairs the previous path's joints into the route instead, with A*
 *      legs only across the chords that are no longer free (repair_route
 *      says what that gives up).
 *   2. Genes stay cells. Selected cells are ordered by their projection
 *      (arc length of the nearest route point) along the route, so the
 *      guide fixes the topology (which side of each wall) and the GA places
 *      the control points. Crossover cuts at a cell index drawn among the
 *      two parents' genes (a cut elsewhere copies the parents). Mutation,
 *      with probability beta, is one of: a bit flip of a selected gene
 *      (removal, 20%), a bit flip of a cell near the route (usually an
 *      addition, 30%), or a shift (50%): two bit flips that remove one
 *      selected cell and add a free cell up to max(2, r) cells away, which
 *      lets a control point slide towards a corner in one generation.
 *      The distance threshold r holds between the selected cells (on their
 *      integer offsets, since a cell's point may be a snapped corner); start and
 *      goal are exempt here, because a robot replanning from its pose may
 *      need a control point right next to itself to get round a corner.
 *   3. Path. The ordered points Q_0 = start, Q_1..Q_n, Q_n+1 = goal are
 *      joined by cubic pieces. The tangent at Q_i is the bisector of the
 *      unit directions to and from it (the heading at the start when
 *      replanning from a pose); piece i has handles of length lambda*|Q_i+1 -
 *      Q_i| along those tangents, each scaled by cos^4 of the angle between
 *      the tangent and the chord (at least 1/2: shorter handles at tight turns),
 *      lambda = 1/3 or, if that piece collides,
 *      1/6, 1/12, ..., 1/96, 1/384, 1/1536 (shortened near obstacles, a rule that depends on the
 *      geometry only). Both sides of a joint use the same tangent direction
 *      with positive lengths, so the path is G1 at every joint.
 *   4. Fitness 1/D; with max_curvature set, a piece whose sampled
 *      |curvature| exceeds the limit makes the fitness 1/(D*(1 + 4*excess))
 *      and the result invalid unless the GA removes the excess.
 *   5. Warm start. The pool is seeded with the route's corners, the corners
 *      with flanking cells on either side (so the long pieces run straight
 *      and the turn happens in short pieces), a dense sampling of the route,
 *      and 3-point Bezier variations of these (a quadratic Bezier bulge on a
 *      route segment, cells jittered by one cell); a replan adds the cells of
 *      the previous path that still lie ahead.
 *   6. Pieces are cached by the four cells that determine them (Q_i-1..Q_i+2):
 *      a child shares most pieces with its parents. The cache (two-way
 *      sets, least recently used way replaced) only saves work, every entry
 *      is a pure function of its key. A piece's length is adaptive
 *      Gauss-Legendre on its own speed polynomial (cubic_length), and the
 *      field's piece test skips subcurves whose box is free: where a plan's
 *      instructions go is in docs/profile.md (make profile-mcu).
 *
 * ---- Workspace (gadpp_planner_workspace_size), N = width*height cells,
 *      P = population, K = max_control_points, all regions 8-aligned ----
 *   context struct                                        sizeof(plan_ctx)
 *   inflated copy of the field (only when robot_radius > 0)       N bytes
 *   guide route, (2K+2) waypoints              (2K+2) * (8 + 4) bytes (float)
 *   then one region used twice, first by the guide A* and then by the GA:
 *     A* (default mode):  3N (4N above ~14500 cells) + 8 * open_list_max
 *     GA: 2P chromosomes of K genes, best, a spare            (2P+2) * 4K bytes
 *         2P chromosome headers, fitnesses, states       2P * (12 + 4 + 4)
 *         decode scratch for K+3 points                  (K+3) * (8+4+4)
 *         the route waypoints' cells (default mode)          (2K+2) * 4
 *         piece and projection caches (default mode)   40 bytes per entry,
 *           piece_cache entries, or [0]: what the A* region leaves, 256..4096
 *   plus 64 bytes of alignment slack. For 100 x 100 cells, P = 32, default
 *   mode: 38904 bytes for radius 0, 48904 with a radius (test_planner.c
 *   prints them); on the Cortex-M4F the plan's stack adds about 4.0 KB
 *   (make bench-mcu measures it).
 */
#include <gadpp/planner.h>
#include "planner_ga.h"
#include <gadpp/astar.h>
#include <gadpp/error.h>
#include "util.h"

#define TOL_FRAC GADPP_REAL(0.05)       /* flattening tolerance, in cells */
#define TOL_FRAC0 GADPP_REAL(0.02)      /* the same with radius 0 */
#define CORNER_GAP GADPP_REAL(0.15)     /* route corners: gap to the blocked cell, in cells */
#define SNAP_REACH 2                    /* route corners: search radius, cells */
#define SNAP_TRIES 16                   /* route corners: sight tests per waypoint */
#define N_LAMBDA 8
#define PAPER_MAX_CTRL (GADPP_BEZIER_MAX_POINTS - 3)  /* + start, goal, heading point */
#define DEFAULT_MAX_CTRL ((GADPP_PLAN_MAX_CTRL - 1) / 3 - 1)
#define MAX_POPULATION 4096
#define KAPPA_SAMPLES 8
#define STALL_GAIN GADPP_REAL(1e-3)
#define GA_LENGTH_TOL GADPP_REAL(5e-4)   /* arc length inside the GA; the result is re-measured */
#define ID_NONE (-1)
#define ID_START (-2)
#define ID_GOAL (-3)

static const gadpp_real LAMBDA[N_LAMBDA] = {
    GADPP_REAL(1.0) / GADPP_REAL(3.0), GADPP_REAL(1.0) / GADPP_REAL(6.0),
    GADPP_REAL(1.0) / GADPP_REAL(12.0), GADPP_REAL(1.0) / GADPP_REAL(24.0),
    GADPP_REAL(1.0) / GADPP_REAL(48.0), GADPP_REAL(1.0) / GADPP_REAL(96.0),
    GADPP_REAL(1.0) / GADPP_REAL(384.0), GADPP_REAL(1.0) / GADPP_REAL(1536.0)
};

typedef struct piece_entry {
    int32_t key[4];
    gadpp_real length;
    gadpp_real kappa;
    int32_t state;        /* 0 empty, 1 collides, 2 + lambda index: free */
    uint32_t used;        /* plan_ctx.tick when last looked up */
} piece_entry;

typedef struct proj_entry {
    int32_t tag;          /* -1 empty; the cell, or -2 - cell when it holds a route waypoint */
    gadpp_real key;
} proj_entry;

typedef struct eval_result {
    gadpp_real fitness;
    gadpp_real length;
    int status;           /* enum gadpp_invalid */
} eval_result;

typedef struct plan_ctx {
    gadpp_planner_config cfg;      /* defaults resolved */
    gadpp_field grid;              /* what collisions are checked against */
    uint8_t mask;
    gadpp_real res, tol, spacing, spacing2;
    gadpp_real step;               /* design length of seeds and mutation: max(r, 2 cells) */
    int width, height;
    gadpp_vec2 start, goal;
    int has_heading;
    gadpp_vec2 head;
    int paper_sign_x;              /* paper mode: +1 ascending x, -1 descending */
    int paper_sign_y;              /* the same for ties in x */
    /* guide route (default mode) */
    gadpp_vec2 *route;
    gadpp_real *route_s;           /* arc length at each waypoint */
    int n_route, route_cap;
    gadpp_real route_len;
    int32_t *route_cell;           /* the cell of each waypoint (default mode, from the GA on) */
    /* GA state */
    gadpp_chrom *pop, *next;
    eval_result *ev, *nev;
    gadpp_chrom best, spare;        /* spare: second child of the last pair when P is odd */
    eval_result best_ev;
    /* decode scratch */
    gadpp_vec2 *pts;
    int32_t *pid;
    gadpp_real *key;
    gadpp_real *fit;               /* roulette weights, P entries */
    piece_entry *cache;
    proj_entry *proj;
    int cache_n;
    uint32_t tick;                 /* piece lookups so far (the cache's clock) */
    gadpp_rng rng;
    long evals;
} plan_ctx;

/* ------------------------------------------------------------------ */
/* configuration                                                       */

void gadpp_planner_default_config(gadpp_planner_config *cfg, gadpp_mode mode)
{
    if (!cfg)
        return;
    gadpp_memset(cfg, 0, sizeof *cfg);
    cfg->mode = mode;
    cfg->population = 32;
    cfg->generations = 100;
    cfg->crossover = GADPP_REAL(0.8);
    cfg->mutation = mode == GADPP_MODE_PAPER ? GADPP_REAL(0.1) : GADPP_REAL(0.6);
    cfg->min_spacing = GADPP_REAL(0.0);   /* 2 cells, known once the field is */
    cfg->robot_radius = GADPP_REAL(0.0);
    cfg->max_curvature = GADPP_REAL(0.0);
    /* Default mode: 0 = by field size, see resolve_size. */
    cfg->max_control_points = mode == GADPP_MODE_PAPER ? 8 : 0;
    cfg->max_evaluations = 0;
    /* Default mode: 14 rather than 20, since the guided pool rarely gains
     * after 14 flat generations: on the bench maps the lengths were 0.03 %
     * longer on average (the worst run 0.8 %), on MovingAI 0.01 % (0.25 %),
     * for 45 % fewer instructions on the 100 m field (issue 14). */
    cfg->stall_generations = mode == GADPP_MODE_PAPER ? 20 : 14;
    cfg->obstacle_mask = GADPP_CELL_OBSTACLE;
    cfg->open_list_max = 0;
    cfg->piece_cache = 0;   /* sized to the room the guide A* leaves, see cache_entries */
}

/* Copies cfg with every zero field replaced by its default. */
static void resolve(gadpp_planner_config *out, const gadpp_planner_config *cfg)
{
    gadpp_planner_config d;
    gadpp_planner_default_config(&d, cfg->mode);
    *out = *cfg;
    if (out->population == 0)
        out->population = d.population;
    if (out->generations == 0)
        out->generations = d.generations;
    if (out->crossover == GADPP_REAL(0.0))
        out->crossover = d.crossover;
    if (out->mutation == GADPP_REAL(0.0))
        out->mutation = d.mutation;
    if (out->max_control_points == 0 && out->mode == GADPP_MODE_PAPER)
        out->max_control_points = d.max_control_points;
    if (out->stall_generations == 0)
        out->stall_generations = d.stall_generations;
    if (out->obstacle_mask == 0)
        out->obstacle_mask = d.obstacle_mask;
}

static int in01(gadpp_real x) { return gadpp_isfinite(x) && x >= GADPP_REAL(0.0) && x <= GADPP_REAL(1.0); }
static int nonneg(gadpp_real x) { return gadpp_isfinite(x) && x >= GADPP_REAL(0.0); }

int gadpp_planner_check_config(const gadpp_planner_config *cfg)
{
    gadpp_planner_config c;
    if (!cfg)
        return GADPP_ERR_INVAL;
    if (cfg->mode != GADPP_MODE_DEFAULT && cfg->mode != GADPP_MODE_PAPER)
        return GADPP_ERR_INVAL;
    resolve(&c, cfg);
    if (c.population < 2 || c.population > MAX_POPULATION || c.generations < 0)
        return GADPP_ERR_INVAL;
    if (!in01(c.crossover) || !in01(c.mutation))
        return GADPP_ERR_INVAL;
    if (!nonneg(c.min_spacing) || !nonneg(c.robot_radius) || !nonneg(c.max_curvature))
        return GADPP_ERR_INVAL;
    if (c.max_control_points < 0
        || c.max_control_points > (c.mode == GADPP_MODE_PAPER ? PAPER_MAX_CTRL : DEFAULT_MAX_CTRL))
        return GADPP_ERR_INVAL;
    if (c.max_evaluations < 0 || c.stall_generations < 0 || c.open_list_max < 0 || c.piece_cache < 0)
        return GADPP_ERR_INVAL;
    return 0;
}

/* Default mode, max_control_points 0: 84 on fields up to 65536 cells (a
 * 100 x 100 field then plans in under 40 KB), else as many as a result can
 * hold, since a 512 x 512 maze has routes with ~500 turns. */
static void resolve_size(gadpp_planner_config *c, int width, int height)
{
    if (c->max_control_points == 0) {
        size_t cells = (size_t)width * (size_t)height;
        int small = DEFAULT_MAX_CTRL < 84 ? DEFAULT_MAX_CTRL : 84;
        c->max_control_points = cells <= 65536u ? small : DEFAULT_MAX_CTRL;
    }
}

static size_t align8(size_t n) { return (n + 7u) & ~(size_t)7u; }

static int open_list_size(const gadpp_planner_config *c, int width, int height)
{
    size_t cells = (size_t)width * (size_t)height;
    size_t o = c->open_list_max > 0 ? (size_t)c->open_list_max : cells / 16;
    if (c->open_list_max == 0 && o < 256)
        o = 256;
    if (o > cells)
        o = cells;
    return (int)o;
}

static size_t route_cap_of(const gadpp_planner_config *c) { return 2 * (size_t)c->max_control_points + 2; }

static size_t ga_base_bytes(const gadpp_planner_config *c)
{
    size_t P = (size_t)c->population, K = (size_t)c->max_control_points;
    size_t b = 0;
    b += align8((2 * P + 2) * K * sizeof(int32_t));
    b += align8(2 * P * sizeof(gadpp_chrom));
    b += align8(2 * P * sizeof(eval_result));
    b += align8((K + 3) * sizeof(gadpp_vec2));
    b += align8((K + 3) * sizeof(int32_t));
    b += align8((K + 3) * sizeof(gadpp_real));
    b += align8(P * sizeof(gadpp_real));
    if (c->mode == GADPP_MODE_DEFAULT)
        b += align8(route_cap_of(c) * sizeof(int32_t));
    return b;
}

/* Piece-cache entries (the projection cache has as many). Unless the config
 * names a size, the caches take what the guide A* region leaves free, since
 * that memory is there anyway, between 256 and 4096 entries. */
static int cache_entries(const gadpp_planner_config *c, size_t astar_bytes)
{
    size_t base, per = sizeof(piece_entry) + sizeof(proj_entry), n;
    if (c->mode != GADPP_MODE_DEFAULT)
        return 0;
    if (c->piece_cache > 0)
        return c->piece_cache;
    base = ga_base_bytes(c) + 16;
    n = astar_bytes > base ? (astar_bytes - base) / per : 0;
    if (n < 256)
        n = 256;
    if (n > 4096)
        n = 4096;
    return (int)n;
}

static size_t ga_bytes(const gadpp_planner_config *c, size_t astar_bytes)
{
    size_t n = (size_t)cache_entries(c, astar_bytes);
    return ga_base_bytes(c) + align8(n * sizeof(piece_entry)) + align8(n * sizeof(proj_entry));
}

static size_t astar_bytes_of(const gadpp_planner_config *c, int width, int height)
{
    if (c->mode != GADPP_MODE_DEFAULT)
        return 0;
    return gadpp_astar_workspace_size(width, height, open_list_size(c, width, height));
}


size_t gadpp_planner_workspace_size(const gadpp_planner_config *cfg, int width, int height)
{
    gadpp_planner_config c;
    size_t n, total, shared, ga;
    if (gadpp_planner_check_config(cfg) != 0 || width <= 0 || height <= 0)
        return 0;
    resolve(&c, cfg);
    resolve_size(&c, width, height);
    n = (size_t)width * (size_t)height;
    total = align8(sizeof(plan_ctx));
    if (c.robot_radius > GADPP_REAL(0.0))
        total += align8(n);
    total += align8(route_cap_of(&c) * sizeof(gadpp_vec2)) + align8(route_cap_of(&c) * sizeof(gadpp_real));
    ga = ga_bytes(&c, astar_bytes_of(&c, width, height));
    shared = astar_bytes_of(&c, width, height);
    if (ga > shared)
        shared = ga;
    return total + align8(shared) + 64;
}

/* ------------------------------------------------------------------ */
/* small geometry                                                      */

static gadpp_vec2 unit(gadpp_vec2 v)
{
    gadpp_real l = gadpp_v2_len(v);
    if (!(l > GADPP_REAL(0.0)))
        return gadpp_v2(GADPP_REAL(0.0), GADPP_REAL(0.0));
    return gadpp_v2_scale(v, GADPP_REAL(1.0) / l);
}

/* cos and sin of a heading by Taylor series on [-pi/2, pi/2] after range
 * reduction: libm's trigonometry differs between C libraries, and the
 * result must be the same bits on the host and the target. */
static gadpp_vec2 heading_dir(gadpp_real a)
{
    const gadpp_real two_pi = GADPP_REAL(6.28318530717958648);
    gadpp_real x, x2, s, c, sign = GADPP_REAL(1.0);
    x = a - two_pi * gadpp_floor(a / two_pi + GADPP_REAL(0.5));   /* [-pi, pi] */
    if (x > GADPP_PI / GADPP_REAL(2.0)) {
        x = GADPP_PI - x;
        sign = GADPP_REAL(-1.0);
    } else if (x < -GADPP_PI / GADPP_REAL(2.0)) {
        x = -GADPP_PI - x;
        sign = GADPP_REAL(-1.0);
    }
    x2 = x * x;
    s = x * (GADPP_REAL(1.0) - x2 / GADPP_REAL(6.0) * (GADPP_REAL(1.0) - x2 / GADPP_REAL(20.0)
          * (GADPP_REAL(1.0) - x2 / GADPP_REAL(42.0) * (GADPP_REAL(1.0) - x2 / GADPP_REAL(72.0)
          * (GADPP_REAL(1.0) - x2 / GADPP_REAL(110.0) * (GADPP_REAL(1.0) - x2 / GADPP_REAL(156.0)))))));
    c = GADPP_REAL(1.0) - x2 / GADPP_REAL(2.0) * (GADPP_REAL(1.0) - x2 / GADPP_REAL(12.0)
          * (GADPP_REAL(1.0) - x2 / GADPP_REAL(30.0) * (GADPP_REAL(1.0) - x2 / GADPP_REAL(56.0)
          * (GADPP_REAL(1.0) - x2 / GADPP_REAL(90.0) * (GADPP_REAL(1.0) - x2 / GADPP_REAL(132.0))))));
    return unit(gadpp_v2(sign * c, s));
}

static int cell_blocked(const plan_ctx *c, int32_t cell)
{
    return (c->grid.cells[cell] & c->mask) != 0;
}

static gadpp_vec2 cell_centre(const plan_ctx *c, int32_t cell)
{
    return gadpp_field_cell_center(&c->grid, (int)(cell % c->width), (int)(cell / c->width));
}

/* Row-major cell of a point, or -1 outside the grid. */
static int32_t cell_at(const plan_ctx *c, gadpp_vec2 p)
{
    int ix, iy;
    if (gadpp_field_cell_of(&c->grid, p, &ix, &iy) != 0)
        return -1;
    return (int32_t)iy * c->width + ix;
}

/* ------------------------------------------------------------------ */
/* collision of one piece                                              */

/* 1 free, 0 collides, negative error: the field's piece test (flatten,
 * test each chord as it comes, stop at the first blocked one). A lone
 * point, or a chord of length zero, tests the point's cells directly: the
 * same verdict for finite points, and (as before the field had the piece
 * test) 0 rather than an error for an infinite one. */
static int piece_free(const gadpp_field *f, uint8_t mask, const gadpp_vec2 *p, int n, gadpp_real tol)
{
    if (n == 1 || (n == 2 && p[0].x == p[1].x && p[0].y == p[1].y))
        return gadpp_field_segment_free(f, p[0], p[0], mask);
    return gadpp_field_piece_free(f, p, n, tol, mask);
}

static gadpp_real piece_kappa(const gadpp_vec2 *p, int n)
{
    gadpp_real m = GADPP_REAL(0.0);
    int i;
    for (i = 0; i <= KAPPA_SAMPLES; i++) {
        gadpp_real k = gadpp_fabs(gadpp_bezier_curvature(p, n, (gadpp_real)i / (gadpp_real)KAPPA_SAMPLES));
        if (k > m)
            m = k;
    }
    return m;
}

static gadpp_real curvature_factor(gadpp_real kappa, gadpp_real limit)
{
    if (limit > GADPP_REAL(0.0) && kappa > limit)
        return GADPP_REAL(1.0) + GADPP_REAL(4.0) * (kappa / limit - GADPP_REAL(1.0));
    return GADPP_REAL(1.0);
}

/* ------------------------------------------------------------------ */
/* validation shared by the public entry point and paper mode          */

/* Every pair at least sqrt(spacing2) apart, except the pair (first, last)
 * when `ends_given`: start and goal are the caller's, not the GA's choice. */
/* r when the config leaves it 0: 2 cells in paper mode; 1 cell in default
 * mode, where two distinct cells always pass, because corners of a route
 * through clutter can sit in neighbouring cells and every one is needed. */
static gadpp_real default_spacing(gadpp_mode mode, gadpp_real res)
{
    return mode == GADPP_MODE_PAPER ? GADPP_REAL(2.0) * res : res;
}

static int spacing_ok(const gadpp_vec2 *p, int n, gadpp_real spacing2, int ends_given)
{
    int i, j;
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) {
            gadpp_vec2 d = gadpp_v2_sub(p[i], p[j]);
            if (ends_given && i == 0 && j == n - 1)
                continue;
            if (d.x * d.x + d.y * d.y < spacing2)
                return 0;
        }
    return 1;
}

/* Default mode: the threshold holds between the selected cells (a cell's
 * point may sit off its centre, at a route corner), measured on integer
 * cell offsets; distinct cells are always a cell apart, so r <= 1 cell
 * needs no pass over the O(n^2) pairs. */
static int cells_spaced(const plan_ctx *c, const gadpp_chrom *q)
{
    gadpp_real r2 = c->spacing2 / (c->res * c->res);
    int i, j;
    if (r2 <= GADPP_REAL(1.0))
        return 1;
    for (i = 0; i < q->n; i++)
        for (j = i + 1; j < q->n; j++) {
            int dx = (int)(q->genes[i] % c->width) - (int)(q->genes[j] % c->width);
            int dy = (int)(q->genes[i] / c->width) - (int)(q->genes[j] / c->width);
            if ((gadpp_real)(dx * dx + dy * dy) < r2)
                return 0;
        }
    return 1;
}

int gadpp_plan_validate(const gadpp_planner_config *cfg, const gadpp_field *field,
                        const gadpp_curve *curve, const gadpp_vec2 *points, int n_points)
{
    gadpp_planner_config c;
    gadpp_real spacing, tol, kmax = GADPP_REAL(0.0);
    uint8_t mask;
    int i, pieces, rc;
    if (gadpp_planner_check_config(cfg) != 0 || !field || !field->cells || !curve
        || n_points < 0 || (n_points > 0 && !points))
        return GADPP_ERR_INVAL;
    resolve(&c, cfg);
    pieces = gadpp_curve_pieces(curve);
    if (pieces < 0)
        return GADPP_ERR_INVAL;
    mask = (uint8_t)(c.obstacle_mask | GADPP_CELL_INFLATED);
    for (i = 0; i < n_points; i++) {
        int ix, iy;
        if (!gadpp_vec2_finite(points[i]))
            return GADPP_ERR_INVAL;
        if (gadpp_field_cell_of(field, points[i], &ix, &iy) != 0
            || (gadpp_field_get(field, ix, iy) & c.obstacle_mask))
            return GADPP_INVALID_OBSTACLE;
    }
    spacing = c.min_spacing > GADPP_REAL(0.0) ? c.min_spacing : default_spacing(c.mode, field->resolution);
    if (!spacing_ok(points, n_points, spacing * spacing, 0))
        return GADPP_INVALID_SPACING;
    tol = TOL_FRAC * field->resolution;
    for (i = 0; i < pieces; i++) {
        const gadpp_vec2 *p = curve->ctrl + i * curve->degree;
        rc = piece_free(field, mask, p, curve->degree + 1, tol);
        if (rc < 0)
            return GADPP_ERR_INVAL;
        if (rc == 0)
            return GADPP_INVALID_PATH;
        if (c.max_curvature > GADPP_REAL(0.0)) {
            gadpp_real k = piece_kappa(p, curve->degree + 1);
            if (k > kmax)
                kmax = k;
        }
    }
    if (c.max_curvature > GADPP_REAL(0.0) && kmax > c.max_curvature)
        return GADPP_INVALID_CURVATURE;
    return GADPP_VALID;
}

/* ------------------------------------------------------------------ */
/* route (default mode)                                                */

static gadpp_real route_project(const plan_ctx *c, gadpp_vec2 p)
{
    gadpp_real best_d2 = GADPP_REAL_MAX, best_s = GADPP_REAL(0.0);
    int i;
    for (i = 0; i + 1 < c->n_route; i++) {
        gadpp_vec2 a = c->route[i], ab = gadpp_v2_sub(c->route[i + 1], a), ap = gadpp_v2_sub(p, a);
        gadpp_real l2 = gadpp_v2_dot(ab, ab), t = GADPP_REAL(0.0), d2;
        gadpp_vec2 q;
        if (l2 > GADPP_REAL(0.0)) {
            t = gadpp_v2_dot(ap, ab) / l2;
            t = t < GADPP_REAL(0.0) ? GADPP_REAL(0.0) : (t > GADPP_REAL(1.0) ? GADPP_REAL(1.0) : t);
        }
        q = gadpp_v2_sub(p, gadpp_v2_add(a, gadpp_v2_scale(ab, t)));
        d2 = gadpp_v2_dot(q, q);
        if (d2 < best_d2) {
            best_d2 = d2;
            best_s = c->route_s[i] + t * (c->route_s[i + 1] - c->route_s[i]);
        }
    }
    return best_s;
}

static gadpp_vec2 route_point(const plan_ctx *c, gadpp_real s, gadpp_vec2 *dir)
{
    int i;
    for (i = 0; i + 2 < c->n_route && c->route_s[i + 1] < s; i++)
        ;
    {
        gadpp_real l = c->route_s[i + 1] - c->route_s[i];
        gadpp_real t = l > GADPP_REAL(0.0) ? (s - c->route_s[i]) / l : GADPP_REAL(0.0);
        t = t < GADPP_REAL(0.0) ? GADPP_REAL(0.0) : (t > GADPP_REAL(1.0) ? GADPP_REAL(1.0) : t);
        if (dir)
            *dir = unit(gadpp_v2_sub(c->route[i + 1], c->route[i]));
        return gadpp_v2_lerp(c->route[i], c->route[i + 1], t);
    }
}

static int blocked_at(const plan_ctx *c, int x, int y)
{
    return x < 0 || y < 0 || x >= c->width || y >= c->height
           || cell_blocked(c, (int32_t)y * c->width + x);
}

/* Corner points (see snap_corners) of the free cells within SNAP_REACH of
 * cell (ix, iy); returns how many were written to p. */
static int corner_points(const plan_ctx *c, int ix, int iy, gadpp_vec2 *p)
{
    gadpp_real half = GADPP_REAL(0.5) * c->res, gap = CORNER_GAP * c->res;
    int n = 0, x, y, sx, sy;
    for (y = iy - SNAP_REACH; y <= iy + SNAP_REACH; y++)
        for (x = ix - SNAP_REACH; x <= ix + SNAP_REACH; x++) {
            gadpp_vec2 m;
            if (blocked_at(c, x, y))
                continue;
            m = cell_centre(c, (int32_t)y * c->width + x);
            for (sy = -1; sy <= 1; sy += 2)
                for (sx = -1; sx <= 1; sx += 2)
                    if (blocked_at(c, x + sx, y) || blocked_at(c, x, y + sy) || blocked_at(c, x + sx, y + sy))
                        p[n++] = gadpp_v2(m.x + (gadpp_real)sx * (half - gap),
                                          m.y + (gadpp_real)sy * (half - gap));
        }
    return n;
}

/* A waypoint that no single corner point can replace often turns round
 * the end of a thin wall, which takes two corners: replaces it by the
 * shortest visible pair (a, b) of corner points near it, when that is
 * shorter. Returns 1 when it did (the route then has one more waypoint;
 * the caller checked the room). */
static int split_corner(plan_ctx *c, int i, int ix, int iy)
{
    enum { NC = (2 * SNAP_REACH + 1) * (2 * SNAP_REACH + 1) * 4 };
    gadpp_vec2 p[NC], prev = c->route[i - 1], next = c->route[i + 1];
    unsigned char from_prev[NC], to_next[NC];
    int32_t cell[NC], cell_prev = cell_at(c, prev), cell_next = cell_at(c, next);
    gadpp_real here = gadpp_v2_dist(prev, c->route[i]) + gadpp_v2_dist(c->route[i], next);
    gadpp_real limit = GADPP_REAL(0.0);
    int n = corner_points(c, ix, iy, p), a, b, t, k;
    /* The sight tests and cells once per point, not once per pair (the
     * pair loop below runs up to SNAP_TRIES * n * n times). */
    for (k = 0; k < n; k++) {
        from_prev[k] = (unsigned char)gadpp_field_segment_free(&c->grid, prev, p[k], c->mask);
        to_next[k] = (unsigned char)gadpp_field_segment_free(&c->grid, p[k], next, c->mask);
        cell[k] = cell_at(c, p[k]);
    }
    /* Pairs in order of length, each tested for sight between a and b. */
    for (t = 0; t < SNAP_TRIES; t++) {
        int ba = -1, bb = -1;
        gadpp_real best = here;
        for (a = 0; a < n; a++) {
            gadpp_real da;
            if (!from_prev[a])
                continue;
            da = gadpp_v2_dist(prev, p[a]);
            for (b = 0; b < n; b++) {
                gadpp_real d;
                if (b == a || !to_next[b] || cell[a] == cell[b] || cell[a] == cell_prev
                    || cell[b] == cell_next)
                    continue;
                d = da + gadpp_v2_dist(p[a], p[b]) + gadpp_v2_dist(p[b], next);
                if (d < best && d > limit) {
                    best = d;
                    ba = a;
                    bb = b;
                }
            }
        }
        if (ba < 0)
            return 0;
        if (gadpp_field_segment_free(&c->grid, p[ba], p[bb], c->mask)) {
            for (k = c->n_route; k > i + 1; k--)
                c->route[k] = c->route[k - 1];
            c->route[i] = p[ba];
            c->route[i + 1] = p[bb];
            c->n_route++;
            return 1;
        }
        limit = best;   /* ties past the limit are skipped: a bounded search */
    }
    return 0;
}

/* Moves each interior waypoint to the corner point, within SNAP_REACH
 * cells of its cell, that makes the route through its neighbours shortest
 * while both stay in sight. A corner point lies CORNER_GAP cells inside a
 * free cell from a vertex that touches a blocked cell, so the point's cell
 * is the gene that stands for it. A centre lies up to 0.7 cells from the
 * corner the route wraps round, and a grid path need not pass next to it
 * at all: in 4-wide corridors a route through centres is ~9% longer than
 * the optimum. Near the point the curve runs along the bisector of the
 * turn, on the free side of the corner, so the small gap is enough. Only
 * the SNAP_TRIES shortest candidates are tested for sight. */
static void snap_corners(plan_ctx *c)
{
    enum { NC = (2 * SNAP_REACH + 1) * (2 * SNAP_REACH + 1) * 4 };
    int i;
    for (i = 1; i + 1 < c->n_route; i++) {
        gadpp_vec2 prev = c->route[i - 1], next = c->route[i + 1], w = c->route[i], cand[NC];
        gadpp_real cost[NC], here = gadpp_v2_dist(prev, w) + gadpp_v2_dist(w, next);
        int32_t cell = cell_at(c, w), cell_prev, cell_next;
        int n = 0, all, k, ix, iy, t;
        if (cell < 0)
            continue;
        cell_prev = cell_at(c, prev);
        cell_next = cell_at(c, next);
        ix = (int)(cell % c->width);
        iy = (int)(cell / c->width);
        all = corner_points(c, ix, iy, cand);
        for (k = 0; k < all; k++) {
            gadpp_real d = gadpp_v2_dist(prev, cand[k]) + gadpp_v2_dist(cand[k], next);
            if (d < here) {
                cand[n] = cand[k];
                cost[n] = d;
                n++;
            }
        }
        for (t = 0; t < SNAP_TRIES && n > 0; t++) {
            int bk = 0;
            int32_t cc;
            for (k = 1; k < n; k++)
                if (cost[k] < cost[bk])
                    bk = k;
            /* Two waypoints in one cell could not both be genes. */
            cc = cell_at(c, cand[bk]);
            if (cc != cell_prev && cc != cell_next
                && gadpp_field_segment_free(&c->grid, prev, cand[bk], c->mask)
                && gadpp_field_segment_free(&c->grid, cand[bk], next, c->mask)) {
                c->route[i] = cand[bk];
                break;
            }
            cand[bk] = cand[n - 1];
            cost[bk] = cost[n - 1];
            n--;
        }
        /* A chromosome holds max_control_points waypoints at most. */
        if ((t == SNAP_TRIES || n == 0) && c->n_route - 1 < c->cfg.max_control_points
            && c->n_route + 2 < c->route_cap && split_corner(c, i, ix, iy))
            i++;
    }
}

/* Drops every waypoint that the previous kept one and the next one can see
 * past (snapping corners opens such shortcuts). */
static void pull_route(plan_ctx *c)
{
    int i, n = 1;
    for (i = 1; i + 1 < c->n_route; i++)
        if (!gadpp_field_segment_free(&c->grid, c->route[n - 1], c->route[i + 1], c->mask))
            c->route[n++] = c->route[i];
    c->route[n++] = c->route[c->n_route - 1];
    c->n_route = n;
}

/* One leg of the guide: A* on the grid from point a to point b (cells
 * free), string-pulled while walking the parents back from b. Appends the
 * leg's waypoints, a first and b last, to c->route. The A* memory is
 * `scratch` and is dead afterwards. GADPP_ERR_NOPATH also when the leg has
 * more turns than the route can hold. */
static int guide_leg(plan_ctx *c, void *scratch, size_t scratch_len, gadpp_vec2 a, gadpp_vec2 b)
{
    gadpp_astar as;
    int rc, sc = cell_at(c, a), gc = cell_at(c, b), cur, prev, i, base = c->n_route;
    gadpp_vec2 anchor;
    rc = gadpp_astar_init(&as, &c->grid, c->mask, open_list_size(&c->cfg, c->width, c->height),
                          scratch, scratch_len);
    if (rc < 0)
        return rc;
    rc = gadpp_astar_search(&as, sc % c->width, sc / c->width, gc % c->width, gc / c->width, NULL);
    if (rc < 0)
        return rc;
    if (c->n_route + 2 > c->route_cap)
        return GADPP_ERR_NOPATH;
    c->route[c->n_route++] = b;
    anchor = b;
    prev = gc;
    cur = gadpp_astar_parent(&as, gc);
    while (cur >= 0) {
        gadpp_vec2 p = cur == sc ? a : cell_centre(c, cur);
        if (!gadpp_field_segment_free(&c->grid, anchor, p, c->mask)) {
            if (c->n_route + 1 >= c->route_cap)
                return GADPP_ERR_NOPATH; /* more turns than a chromosome can hold */
            anchor = cell_centre(c, prev);
            c->route[c->n_route++] = anchor;
        }
        prev = cur;
        cur = gadpp_astar_parent(&as, cur);
    }
    c->route[c->n_route++] = a;
    /* Reverse into a-to-b order. */
    for (i = 0; i < (c->n_route - base) / 2; i++) {
        gadpp_vec2 t = c->route[base + i];
        c->route[base + i] = c->route[c->n_route - 1 - i];
        c->route[c->n_route - 1 - i] = t;
    }
    c->route[base] = a;
    c->route[c->n_route - 1] = b;
    return 0;
}

static void measure_route(plan_ctx *c)
{
    int i;
    c->route_s[0] = GADPP_REAL(0.0);
    for (i = 1; i < c->n_route; i++)
        c->route_s[i] = c->route_s[i - 1] + gadpp_v2_dist(c->route[i - 1], c->route[i]);
    c->route_len = c->route_s[c->n_route - 1];
}

/* The guide of a plan: one A* leg from start to goal, its corners snapped,
 * then pulled. */
static int build_route(plan_ctx *c, void *scratch, size_t scratch_len)
{
    int rc;
    c->n_route = 0;
    rc = guide_leg(c, scratch, scratch_len, c->start, c->goal);
    if (rc < 0)
        return rc;
    snap_corners(c);
    pull_route(c);
    measure_route(c);
    return 0;
}

/* The guide of a warm replan, repaired from the previous path instead of
 * searched again (issue 14: the guide A* was 37 % of a replan on the
 * Cortex-M4F). The previous curve's joints that lie ahead of the robot
 * (past the joint segment nearest to it), from the start to the goal, are
 * the route when every one of them is free and every chord between them
 * too. Then the route is pulled (the joints are many more than the turns),
 * its corners snapped, and pulled again. Returns 1 when the route was made
 * so, 0 when the previous path cannot serve (another goal, not a composite
 * cubic, too many turns for the route, or blocked ahead): the caller then
 * searches from scratch.
 *
 * What it gives up: the topology is the previous path's while that path is
 * free. A way that opened since (an obstacle gone from a wall's gap)
 * is not found by the guide, though the GA still straightens any bend
 * around an obstacle that has gone, since genes only take their order from
 * the route. A caller that wants the way found afresh replans without a
 * previous plan. */
static int repair_route(plan_ctx *c, const gadpp_plan_result *prev)
{
    int n_joint, k, near = 0;
    gadpp_real best = GADPP_REAL_MAX;
    if (!prev || !prev->valid || prev->degree != 3 || prev->n_ctrl < 4 || (prev->n_ctrl - 1) % 3 != 0
        || prev->ctrl[prev->n_ctrl - 1].x != c->goal.x || prev->ctrl[prev->n_ctrl - 1].y != c->goal.y)
        return 0;
    n_joint = (prev->n_ctrl - 1) / 3 + 1;
    for (k = 0; k < n_joint; k++)
        if (!gadpp_vec2_finite(prev->ctrl[3 * k]))
            return 0;
    /* The joint segment nearest to the start: the robot is on it. */
    for (k = 0; k + 1 < n_joint; k++) {
        gadpp_vec2 a = prev->ctrl[3 * k], ab = gadpp_v2_sub(prev->ctrl[3 * k + 3], a);
        gadpp_vec2 ap = gadpp_v2_sub(c->start, a), q;
        gadpp_real l2 = gadpp_v2_dot(ab, ab), t = GADPP_REAL(0.0), d2;
        if (l2 > GADPP_REAL(0.0)) {
            t = gadpp_v2_dot(ap, ab) / l2;
            t = t < GADPP_REAL(0.0) ? GADPP_REAL(0.0) : (t > GADPP_REAL(1.0) ? GADPP_REAL(1.0) : t);
        }
        q = gadpp_v2_sub(ap, gadpp_v2_scale(ab, t));
        d2 = gadpp_v2_dot(q, q);
        if (d2 < best) {
            best = d2;
            near = k;
        }
    }
    c->n_route = 0;
    c->route[c->n_route++] = c->start;
    for (k = near + 1; k < n_joint; k++) {
        gadpp_vec2 p = k == n_joint - 1 ? c->goal : prev->ctrl[3 * k], last = c->route[c->n_route - 1];
        int32_t cell = cell_at(c, p);
        /* Blocked where it lies ahead (a joint now in an obstacle, or a
         * chord no longer free): the path in use is what a mover or a new
         * obstacle now crosses, and a route repaired around the spot keeps
         * the robot in the same corridor, in the way of a mover that loops
         * or turns there (fresh-clone runs of 2026-12-25: the robot sent
         * four times through the same gap of paper-50's looping obstacle 3
         * and chased back each time). A fresh search may take another way:
         * the caller searches from scratch. */
        if (k < n_joint - 1 && (cell < 0 || cell_blocked(c, cell)))
            return 0;
        if (k < n_joint - 1 && cell == cell_at(c, last))
            continue;
        if (!gadpp_field_segment_free(&c->grid, last, p, c->mask))
            return 0;
        if (c->n_route + 1 >= c->route_cap)
            return 0;
        c->route[c->n_route++] = p;
    }
    pull_route(c);
    snap_corners(c);
    pull_route(c);
    measure_route(c);
    return 1;
}

/* ------------------------------------------------------------------ */
/* decoding and evaluation                                             */

/* The waypoint of the route that lies in `cell` (snapped towards its
 * corner), or -1: such a cell stands for that point rather than its centre. */
static int32_t route_waypoint_in(const plan_ctx *c, int32_t cell)
{
    int i;
    for (i = 1; i + 1 < c->n_route; i++)
        if (c->route_cell[i] == cell)
            return i;
    return -1;
}

/* The point a selected cell stands for (its centre, or its route
 * waypoint) and its key along the route (the centre's projection, or the
 * waypoint's arc length), memoised by cell (a pure function of the cell,
 * so the cache changes nothing but the time). */
static gadpp_real cell_point(plan_ctx *c, int32_t cell, gadpp_vec2 *p)
{
    proj_entry *e, local;
    int lo, hi;
    local.tag = -1;
    e = &local;
    if (c->cache_n > 0)
        e = &c->proj[((uint32_t)cell * 0x9e3779b1u >> 7) % (uint32_t)c->cache_n];
    if (e->tag != cell && e->tag != -2 - cell) {
        int32_t at = route_waypoint_in(c, cell);
        e->tag = at >= 0 ? -2 - cell : cell;
        e->key = at >= 0 ? c->route_s[at] : route_project(c, cell_centre(c, cell));
    }
    if (e->tag == cell) {
        *p = cell_centre(c, cell);
        return e->key;
    }
    /* A waypoint's key is its route_s, which increases along the route:
     * found again by bisection, so an entry stays 8 bytes. */
    lo = 1;
    hi = c->n_route - 2;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (c->route_s[mid] < e->key)
            lo = mid + 1;
        else
            hi = mid;
    }
    *p = c->route[lo];
    return e->key;
}

/* 1 when the cell already placed (ca, key ka) must come after cell cb (key
 * kb). Paper mode: x first, then y, both in the direction of travel, on the
 * integer cell coordinates, so the order is exact on any grid. Default mode:
 * the route projection. */
static int goes_after(const plan_ctx *c, int32_t ca, gadpp_real ka, int32_t cb, gadpp_real kb)
{
    if (c->cfg.mode == GADPP_MODE_PAPER) {
        int ax = c->paper_sign_x * (int)(ca % c->width), bx = c->paper_sign_x * (int)(cb % c->width);
        if (ax != bx)
            return ax > bx;
        return c->paper_sign_y * (int)(ca / c->width) > c->paper_sign_y * (int)(cb / c->width);
    }
    return ka > kb;
}

/* Fills pts/pid with start, the ordered cells, goal; returns the count.
 * Paper mode puts a heading point after the start when replanning. */
static int decode(plan_ctx *c, const gadpp_chrom *q)
{
    int i, j, m = 0, off;
    c->pts[m] = c->start;
    c->pid[m] = ID_START;
    c->key[m] = GADPP_REAL(0.0);
    m++;
    if (c->cfg.mode == GADPP_MODE_PAPER && c->has_heading) {
        c->pts[m] = gadpp_v2_add(c->start, gadpp_v2_scale(c->head, c->spacing));
        c->pid[m] = ID_NONE;
        c->key[m] = GADPP_REAL(0.0);
        m++;
    }
    off = m;
    for (i = 0; i < q->n; i++) {
        int32_t cell = q->genes[i];
        gadpp_vec2 p;
        /* cell_point writes p itself (its memo spares the route lookup). */
        gadpp_real k = GADPP_REAL(0.0);
        if (c->cfg.mode == GADPP_MODE_PAPER)
            p = cell_centre(c, cell);
        else
            k = cell_point(c, cell, &p);
        /* Insertion sort: stable (equal keys stay in cell order), so the
         * order depends on the genes only. */
        for (j = m; j > off && goes_after(c, c->pid[j - 1], c->key[j - 1], cell, k); j--) {
            c->pts[j] = c->pts[j - 1];
            c->pid[j] = c->pid[j - 1];
            c->key[j] = c->key[j - 1];
        }
        c->pts[j] = p;
        c->pid[j] = cell;
        c->key[j] = k;
        m++;
    }
    c->pts[m] = c->goal;
    c->pid[m] = ID_GOAL;
    m++;
    return m;
}

static gadpp_vec2 tangent_at(const plan_ctx *c, int i, int m)
{
    gadpp_vec2 u1, u2, t;
    if (i == 0)
        return c->has_heading ? c->head : unit(gadpp_v2_sub(c->pts[1], c->pts[0]));
    if (i == m - 1)
        return unit(gadpp_v2_sub(c->pts[m - 1], c->pts[m - 2]));
    u1 = unit(gadpp_v2_sub(c->pts[i], c->pts[i - 1]));
    u2 = unit(gadpp_v2_sub(c->pts[i + 1], c->pts[i]));
    t = gadpp_v2_add(u1, u2);
    if (gadpp_v2_len(t) < GADPP_REAL(1e-3))
        t = gadpp_v2(-u1.y, u1.x);   /* a U-turn: leave sideways, to the left */
    return unit(t);
}

/* Handle length factor at a piece's end whose tangent makes an angle phi
 * with the chord: cos^4(phi), at least 1/2. A handle along a tangent that
 * leaves the chord pushes the piece out sideways by about its length times
 * sin(phi); at the corners of 4-wide maze corridors full handles made the
 * path ~1.5% longer. The floor keeps the turn from becoming a kink: 1/8
 * saved another 0.2% of length on MovingAI but doubled the integral of
 * curvature squared on the ten maps, 1/2 leaves it below what it was. */
static gadpp_real handle_scale(gadpp_real cosphi)
{
    gadpp_real g = cosphi * cosphi;
    g = g * g;
    if (cosphi < GADPP_REAL(0.0) || g < GADPP_REAL(0.5))
        g = GADPP_REAL(0.5);
    return g;
}

/* The cubic of piece i with the given lambda index. */
static void piece_ctrl(const plan_ctx *c, int i, int m, int li, gadpp_vec2 *b)
{
    gadpp_vec2 t0 = tangent_at(c, i, m), t1 = tangent_at(c, i + 1, m);
    gadpp_vec2 chord = gadpp_v2_sub(c->pts[i + 1], c->pts[i]);
    gadpp_real len = gadpp_v2_len(chord), h = len * LAMBDA[li];
    gadpp_vec2 u = unit(chord);
    b[0] = c->pts[i];
    b[1] = gadpp_v2_add(c->pts[i], gadpp_v2_scale(t0, h * handle_scale(gadpp_v2_dot(t0, u))));
    b[2] = gadpp_v2_sub(c->pts[i + 1], gadpp_v2_scale(t1, h * handle_scale(gadpp_v2_dot(t1, u))));
    b[3] = c->pts[i + 1];
}

/* Arc length of a cubic piece to rel_tol: adaptive 5-point Gauss-Legendre
 * of the speed |B'(t)|, B'(t)/3 = A t^2 + B t + C, each interval accepted
 * when its two halves agree with it. gadpp_bezier_length does the same for
 * any degree, but through the generic hodograph and from four starting
 * intervals: three quarters of a plan's instructions went there. A planner
 * piece is smooth (its handles point along the chord), so one interval
 * and its halves are nearly always enough; a near-cusp is split further,
 * at most LEN_DEPTH times. Fitness only: the result's length is this too. */
#define LEN_DEPTH 12

static gadpp_real cubic_speed(const gadpp_vec2 *abc, gadpp_real t)
{
    gadpp_real x = (abc[0].x * t + abc[1].x) * t + abc[2].x;
    gadpp_real y = (abc[0].y * t + abc[1].y) * t + abc[2].y;
    return gadpp_sqrt(x * x + y * y);
}

static gadpp_real cubic_gauss5(const gadpp_vec2 *abc, gadpp_real a, gadpp_real b)
{
    static const gadpp_real x[5] = {
        GADPP_REAL(-0.9061798459386640), GADPP_REAL(-0.5384693101056831), GADPP_REAL(0.0),
        GADPP_REAL(0.5384693101056831), GADPP_REAL(0.9061798459386640)
    };
    static const gadpp_real w[5] = {
        GADPP_REAL(0.2369268850561891), GADPP_REAL(0.4786286704993665), GADPP_REAL(0.5688888888888889),
        GADPP_REAL(0.4786286704993665), GADPP_REAL(0.2369268850561891)
    };
    gadpp_real c = GADPP_REAL(0.5) * (a + b), h = GADPP_REAL(0.5) * (b - a), sum = GADPP_REAL(0.0);
    int i;
    for (i = 0; i < 5; i++)
        sum += w[i] * cubic_speed(abc, c + h * x[i]);
    return sum * h;
}

static gadpp_real cubic_length(const gadpp_vec2 *b, gadpp_real rel_tol)
{
    struct { gadpp_real a, b, whole; int depth; } st[LEN_DEPTH + 2];
    gadpp_vec2 abc[3], d0 = gadpp_v2_sub(b[1], b[0]), d1 = gadpp_v2_sub(b[2], b[1]);
    gadpp_vec2 d2 = gadpp_v2_sub(b[3], b[2]);
    gadpp_real sum = GADPP_REAL(0.0);
    int top = 0;
    abc[0] = gadpp_v2_add(gadpp_v2_sub(d0, gadpp_v2_scale(d1, GADPP_REAL(2.0))), d2);
    abc[1] = gadpp_v2_scale(gadpp_v2_sub(d1, d0), GADPP_REAL(2.0));
    abc[2] = d0;
    st[0].a = GADPP_REAL(0.0);
    st[0].b = GADPP_REAL(1.0);
    st[0].whole = cubic_gauss5(abc, GADPP_REAL(0.0), GADPP_REAL(1.0));
    st[0].depth = 0;
    top = 1;
    while (top > 0) {
        gadpp_real lo = st[top - 1].a, hi = st[top - 1].b, whole = st[top - 1].whole;
        gadpp_real m = GADPP_REAL(0.5) * (lo + hi), l, r;
        int depth = st[top - 1].depth;
        top--;
        l = cubic_gauss5(abc, lo, m);
        r = cubic_gauss5(abc, m, hi);
        if (gadpp_fabs(l + r - whole) <= rel_tol * (l + r) || depth >= LEN_DEPTH) {
            sum += l + r;
        } else {
            st[top].a = m; st[top].b = hi; st[top].whole = r; st[top].depth = depth + 1;
            top++;
            st[top].a = lo; st[top].b = m; st[top].whole = l; st[top].depth = depth + 1;
            top++;
        }
    }
    return GADPP_REAL(3.0) * sum;
}

static const piece_entry *piece_get(plan_ctx *c, int i, int m, piece_entry *local)
{
    int32_t k0 = i > 0 ? c->pid[i - 1] : ID_NONE, k1 = c->pid[i], k2 = c->pid[i + 1];
    int32_t k3 = i + 2 < m ? c->pid[i + 2] : ID_NONE;
    piece_entry *e = local;
    int li;
    if (c->cache_n > 0) {
        /* Two-way sets (a lone last entry is a set of one), the least
         * recently used way replaced: a generation's pool holds more
         * pieces than there are entries, and with one way two pieces of
         * the same chromosome can keep evicting each other. */
        uint32_t h = (uint32_t)k0 * 0x9e3779b1u, sets = (uint32_t)(c->cache_n + 1) / 2u, w, ways;
        h = (h ^ (uint32_t)k1) * 0x85ebca77u;
        h = (h ^ (uint32_t)k2) * 0xc2b2ae3du;
        h = (h ^ (uint32_t)k3) * 0x27d4eb2fu;
        h ^= h >> 15;
        e = &c->cache[2u * (h % sets)];
        ways = e + 1 < c->cache + c->cache_n ? 2u : 1u;
        c->tick++;
        for (w = 0; w < ways; w++)
            if (e[w].state != 0 && e[w].key[0] == k0 && e[w].key[1] == k1 && e[w].key[2] == k2
                && e[w].key[3] == k3) {
                e[w].used = c->tick;
                return &e[w];
            }
        if (ways == 2u && (e[0].state == 0 ? 0 : e[1].state == 0 ? 1 : e[1].used < e[0].used))
            e++;
        e->used = c->tick;
    }
    e->key[0] = k0;
    e->key[1] = k1;
    e->key[2] = k2;
    e->key[3] = k3;
    e->state = 1;
    e->length = GADPP_REAL(0.0);
    e->kappa = GADPP_REAL(0.0);
    for (li = 0; li < N_LAMBDA; li++) {
        gadpp_vec2 b[4];
        piece_ctrl(c, i, m, li, b);
        if (piece_free(&c->grid, c->mask, b, 4, c->tol) == 1) {
            e->state = 2 + li;
            e->length = cubic_length(b, GA_LENGTH_TOL);
            if (c->cfg.max_curvature > GADPP_REAL(0.0))
                e->kappa = piece_kappa(b, 4);
            break;
        }
    }
    return e;
}

static int points_free(const plan_ctx *c, int m)
{
    int i;
    for (i = 0; i < m; i++)
        if (c->pid[i] >= 0 && cell_blocked(c, c->pid[i]))
            return 0;
    return 1;
}

static gadpp_real fitness_of(gadpp_real d, gadpp_real factor, gadpp_real res)
{
    gadpp_real floor_d = res * GADPP_REAL(1e-3);
    return GADPP_REAL(1.0) / ((d > floor_d ? d : floor_d) * factor);
}

/* Evaluates q; when out is given, also writes the curve there. */
static void evaluate(plan_ctx *c, const gadpp_chrom *q, eval_result *r, gadpp_plan_result *out)
{
    int m = decode(c, q), i;
    gadpp_real d = GADPP_REAL(0.0), kmax = GADPP_REAL(0.0);
    r->fitness = GADPP_REAL(0.0);
    r->length = GADPP_REAL(0.0);
    c->evals++;
    if (out) {
        /* The curve, valid or not: a failed plan still shows its best try. */
        if (c->cfg.mode == GADPP_MODE_PAPER) {
            for (i = 0; i < m; i++)
                out->ctrl[i] = c->pts[i];
            out->n_ctrl = m;
            out->degree = m - 1;
        } else {
            for (i = 0; i + 1 < m; i++) {
                piece_entry local;
                const piece_entry *e = piece_get(c, i, m, &local);
                piece_ctrl(c, i, m, e->state >= 2 ? e->state - 2 : 0, out->ctrl + 3 * i);
            }
            out->ctrl[3 * (m - 1)] = c->pts[m - 1];
            out->n_ctrl = 3 * (m - 1) + 1;
            out->degree = 3;
        }
    }
    if (!points_free(c, m)) {
        r->status = GADPP_INVALID_OBSTACLE;
        return;
    }
    if (c->cfg.mode == GADPP_MODE_PAPER ? !spacing_ok(c->pts, m, c->spacing2, 1)
                                         : !cells_spaced(c, q)) {
        r->status = GADPP_INVALID_SPACING;
        return;
    }
    if (c->cfg.mode == GADPP_MODE_PAPER) {
        int rc = piece_free(&c->grid, c->mask, c->pts, m, c->tol);
        if (rc != 1) {
            r->status = GADPP_INVALID_PATH;
            return;
        }
        d = gadpp_bezier_length(c->pts, m, GA_LENGTH_TOL);
        if (c->cfg.max_curvature > GADPP_REAL(0.0))
            kmax = piece_kappa(c->pts, m);
    } else {
        for (i = 0; i + 1 < m; i++) {
            piece_entry local;
            const piece_entry *e = piece_get(c, i, m, &local);
            if (e->state < 2) {
                r->status = GADPP_INVALID_PATH;
                return;
            }
            d += e->length;
            if (e->kappa > kmax)
                kmax = e->kappa;
        }
    }
    r->length = d;
    r->fitness = fitness_of(d, curvature_factor(kmax, c->cfg.max_curvature), c->res);
    r->status = (c->cfg.max_curvature > GADPP_REAL(0.0) && kmax > c->cfg.max_curvature)
                    ? GADPP_INVALID_CURVATURE : GADPP_VALID;
}

/* Hard-valid: kept in the pool (curvature is a penalty, not a veto). */
static int usable(const eval_result *r)
{
    return r->status == GADPP_VALID || r->status == GADPP_INVALID_CURVATURE;
}

/* a better than b: valid before curvature-invalid before unusable, then fitness. */
static int better(const eval_result *a, const eval_result *b)
{
    int ra = a->status == GADPP_VALID ? 2 : usable(a) ? 1 : 0;
    int rb = b->status == GADPP_VALID ? 2 : usable(b) ? 1 : 0;
    if (ra != rb)
        return ra > rb;
    return a->fitness > b->fitness;
}

/* ------------------------------------------------------------------ */
/* operators on top of planner_ga.c                                    */

static int add_cell(plan_ctx *c, gadpp_chrom *q, int32_t cell)
{
    if (cell < 0 || cell_blocked(c, cell) || gadpp_chrom_has(q, cell))
        return 0;
    return gadpp_chrom_flip(q, cell) == 1;
}

/* Adds the cell of p if it is free and at least r from every point already
 * chosen (start and goal included), so that seeds pass the threshold. */
static int add_spaced(plan_ctx *c, gadpp_chrom *q, gadpp_vec2 p)
{
    int32_t cell = cell_at(c, p);
    gadpp_vec2 cp;
    int i;
    if (cell < 0 || cell_blocked(c, cell) || gadpp_chrom_has(q, cell) || q->n >= q->cap)
        return 0;
    cp = cell_centre(c, cell);
    if (c->cfg.mode == GADPP_MODE_PAPER
        && (gadpp_v2_dot(gadpp_v2_sub(cp, c->start), gadpp_v2_sub(cp, c->start)) < c->spacing2
            || gadpp_v2_dot(gadpp_v2_sub(cp, c->goal), gadpp_v2_sub(cp, c->goal)) < c->spacing2))
        return 0;
    for (i = 0; i < q->n; i++) {
        gadpp_vec2 d = gadpp_v2_sub(cp, cell_centre(c, q->genes[i]));
        if (gadpp_v2_dot(d, d) < c->spacing2)
            return 0;
    }
    return gadpp_chrom_flip(q, cell) == 1;
}

static int32_t random_free_cell(plan_ctx *c)
{
    int tries;
    uint32_t n = (uint32_t)c->width * (uint32_t)c->height;
    for (tries = 0; tries < 64; tries++) {
        int32_t cell = (int32_t)gadpp_rng_below(&c->rng, n);
        if (!cell_blocked(c, cell))
            return cell;
    }
    return -1;
}

static void mutate(plan_ctx *c, gadpp_chrom *q)
{
    if (c->cfg.mode == GADPP_MODE_PAPER) {
        int32_t cell = random_free_cell(c);
        if (cell >= 0)
            (void)gadpp_chrom_flip(q, cell); /* a full chromosome refuses additions */
        return;
    }
    {
        gadpp_real u = gadpp_rng_uniform(&c->rng);
        if (q->n > 0 && u < GADPP_REAL(0.5)) {
            int i = (int)gadpp_rng_below(&c->rng, (uint32_t)q->n);
            int32_t old = q->genes[i];
            int reach = (int)(c->step / c->res + GADPP_REAL(0.5));
            int dx, dy, nx, ny;
            if (reach < 2)
                reach = 2;
            dx = (int)gadpp_rng_below(&c->rng, (uint32_t)(2 * reach + 1)) - reach;
            dy = (int)gadpp_rng_below(&c->rng, (uint32_t)(2 * reach + 1)) - reach;
            nx = (int)(old % c->width) + dx;
            ny = (int)(old / c->width) + dy;
            if ((dx || dy) && nx >= 0 && ny >= 0 && nx < c->width && ny < c->height) {
                int32_t nc = (int32_t)ny * c->width + nx;
                if (!cell_blocked(c, nc) && !gadpp_chrom_has(q, nc)) {
                    (void)gadpp_chrom_flip(q, old);
                    (void)gadpp_chrom_flip(q, nc);
                }
            }
        } else if (q->n > 0 && u < GADPP_REAL(0.7)) {
            (void)gadpp_chrom_flip(q, q->genes[gadpp_rng_below(&c->rng, (uint32_t)q->n)]);
        } else {
            gadpp_real s = gadpp_rng_uniform(&c->rng) * c->route_len;
            gadpp_real w = GADPP_REAL(2.0) * c->step;
            gadpp_vec2 p = route_point(c, s, NULL);
            int32_t cell;
            p.x += (GADPP_REAL(2.0) * gadpp_rng_uniform(&c->rng) - GADPP_REAL(1.0)) * w;
            p.y += (GADPP_REAL(2.0) * gadpp_rng_uniform(&c->rng) - GADPP_REAL(1.0)) * w;
            cell = cell_at(c, p);
            if (cell >= 0 && !cell_blocked(c, cell))
                (void)gadpp_chrom_flip(q, cell);
        }
    }
}

static int32_t crossover_point(plan_ctx *c, const gadpp_chrom *a, const gadpp_chrom *b)
{
    uint32_t n;
    if (c->cfg.mode == GADPP_MODE_PAPER)
        return (int32_t)gadpp_rng_below(&c->rng, (uint32_t)c->width * (uint32_t)c->height);
    n = (uint32_t)(a->n + b->n);
    if (n == 0)
        return 0;
    {
        uint32_t k = gadpp_rng_below(&c->rng, n);
        return k < (uint32_t)a->n ? a->genes[k] : b->genes[k - (uint32_t)a->n];
    }
}

/* ------------------------------------------------------------------ */
/* initial population                                                  */

/* Cells along the quadratic Bezier p0 -> m -> p2 at t = i/(k+1). */
static void add_quadratic(plan_ctx *c, gadpp_chrom *q, gadpp_vec2 p0, gadpp_vec2 mid, gadpp_vec2 p2,
                          int k, int spaced)
{
    gadpp_vec2 b[3];
    int i;
    b[0] = p0;
    b[1] = mid;
    b[2] = p2;
    for (i = 1; i <= k; i++) {
        gadpp_vec2 p = gadpp_bezier_eval(b, 3, (gadpp_real)i / (gadpp_real)(k + 1));
        if (spaced)
            (void)add_spaced(c, q, p);
        else
            (void)add_cell(c, q, cell_at(c, p));
    }
}

static void seed_paper(plan_ctx *c, const gadpp_plan_result *prev)
{
    int i, P = c->cfg.population, K = c->cfg.max_control_points, first = 0;
    if (prev && prev->n_ctrl > 2 && prev->n_ctrl <= GADPP_PLAN_MAX_CTRL) {
        /* Warm start: the previous curve's inner control points. */
        gadpp_chrom *q = &c->pop[0];
        q->n = 0;
        for (i = 1; i + 1 < prev->n_ctrl; i++)
            if (gadpp_vec2_finite(prev->ctrl[i]))
                (void)add_spaced(c, q, prev->ctrl[i]);
        first = 1;
    }
    for (i = first; i < P; i++) {
        gadpp_chrom *q = &c->pop[i];
        int k = 1 + (int)gadpp_rng_below(&c->rng, (uint32_t)K);
        gadpp_vec2 mid;
        q->n = 0;
        if (i == 0) {
            mid = gadpp_v2_lerp(c->start, c->goal, GADPP_REAL(0.5));
        } else {
            int32_t cell = random_free_cell(c);
            mid = cell >= 0 ? cell_centre(c, cell) : gadpp_v2_lerp(c->start, c->goal, GADPP_REAL(0.5));
        }
        add_quadratic(c, q, c->start, mid, c->goal, k, 1);
    }
}

/* Corners only (flank 0), corners with flanking cells (flank 1). */
static void seed_corners(plan_ctx *c, gadpp_chrom *q, int flank)
{
    int i;
    q->n = 0;
    for (i = 1; i + 1 < c->n_route; i++) {
        gadpp_vec2 w = c->route[i];
        if (flank) {
            gadpp_real d = c->step + c->res;
            gadpp_real lin = gadpp_v2_dist(c->route[i - 1], w), lout = gadpp_v2_dist(w, c->route[i + 1]);
            gadpp_vec2 uin = unit(gadpp_v2_sub(w, c->route[i - 1]));
            gadpp_vec2 uout = unit(gadpp_v2_sub(c->route[i + 1], w));
            if (lin > GADPP_REAL(2.0) * d)
                (void)add_spaced(c, q, gadpp_v2_sub(w, gadpp_v2_scale(uin, d)));
            (void)add_spaced(c, q, w);
            if (lout > GADPP_REAL(2.0) * d)
                (void)add_spaced(c, q, gadpp_v2_add(w, gadpp_v2_scale(uout, d)));
        } else {
            (void)add_spaced(c, q, w);
        }
    }
}

/* Points every `step` metres along the route, corners included. */
static void seed_dense(plan_ctx *c, gadpp_chrom *q)
{
    gadpp_real step = GADPP_REAL(2.0) * c->step, s;
    int i = 1;
    if (c->route_len / step > (gadpp_real)(q->cap - 1))
        step = c->route_len / (gadpp_real)(q->cap - 1);
    q->n = 0;
    for (s = step; s < c->route_len; s += step) {
        while (i + 1 < c->n_route && c->route_s[i] <= s) {
            (void)add_spaced(c, q, c->route[i]);
            i++;
        }
        (void)add_spaced(c, q, route_point(c, s, NULL));
    }
    for (; i + 1 < c->n_route; i++)
        (void)add_spaced(c, q, c->route[i]);
}

static void seed_default(plan_ctx *c, const gadpp_plan_result *prev)
{
    int P = c->cfg.population, i, base = 3;
    seed_corners(c, &c->pop[0], 0);
    seed_corners(c, &c->pop[1], 1);
    if (P > 2)
        seed_dense(c, &c->pop[2]);
    if (c->has_heading) {
        /* A lead-in point along the heading lets the first piece leave
         * along it and turn in a short piece rather than a long bulge. */
        gadpp_vec2 lead = gadpp_v2_add(c->start, gadpp_v2_scale(c->head, GADPP_REAL(1.5) * c->step));
        if (gadpp_field_segment_free(&c->grid, c->start, lead, c->mask))
            for (i = 1; i < P && i < 3; i++)
                (void)add_spaced(c, &c->pop[i], lead);
    }
    if (prev && prev->n_ctrl >= 2 && P > 3) {
        /* The previous path's joints (or control points) that lie ahead. */
        gadpp_chrom *q = &c->pop[3];
        int stride = prev->degree == 3 ? 3 : 1, last = prev->n_ctrl - 1;
        gadpp_real s0 = route_project(c, c->start);
        q->n = 0;
        for (i = stride; i < last && i < GADPP_PLAN_MAX_CTRL; i += stride) {
            gadpp_vec2 p = prev->ctrl[i];
            if (gadpp_vec2_finite(p) && route_project(c, p) > s0)
                (void)add_spaced(c, q, p);
        }
        base = 4;
    }
    for (i = base; i < P; i++) {
        gadpp_chrom *q = &c->pop[i];
        const gadpp_chrom *src = &c->pop[(i - base) % (base > 3 ? 4 : 3) == 0 ? 0 : 1];
        int k;
        (void)gadpp_chrom_copy(q, src);
        /* 3-point Bezier variations: a bulge on some route segments. */
        for (k = 0; k + 1 < c->n_route; k++) {
            gadpp_vec2 a = c->route[k], b = c->route[k + 1], n;
            gadpp_real len = gadpp_v2_dist(a, b), off;
            if (len < GADPP_REAL(4.0) * c->step || gadpp_rng_uniform(&c->rng) < GADPP_REAL(0.5))
                continue;
            n = unit(gadpp_v2_sub(b, a));
            n = gadpp_v2(-n.y, n.x);
            off = (GADPP_REAL(2.0) * gadpp_rng_uniform(&c->rng) - GADPP_REAL(1.0)) * c->step;
            add_quadratic(c, q, a, gadpp_v2_add(gadpp_v2_lerp(a, b, GADPP_REAL(0.5)), gadpp_v2_scale(n, off)),
                          b, 2, 1);
        }
        /* Jitter: n draws, each moving a random gene by one cell with
         * probability 0.3 (the list re-sorts, so genes are drawn, not walked). */
        {
            int t, n = q->n;
            for (t = 0; t < n; t++) {
                int32_t cell = q->genes[gadpp_rng_below(&c->rng, (uint32_t)q->n)];
                int nx = (int)(cell % c->width) + (int)gadpp_rng_below(&c->rng, 3) - 1;
                int ny = (int)(cell / c->width) + (int)gadpp_rng_below(&c->rng, 3) - 1;
                if (gadpp_rng_uniform(&c->rng) < GADPP_REAL(0.3) && nx >= 0 && ny >= 0
                    && nx < c->width && ny < c->height) {
                    int32_t nc = (int32_t)ny * c->width + nx;
                    if (!cell_blocked(c, nc) && !gadpp_chrom_has(q, nc)) {
                        (void)gadpp_chrom_flip(q, cell);
                        (void)gadpp_chrom_flip(q, nc);
                    }
                }
            }
        }
    }
}

/* ------------------------------------------------------------------ */
/* the GA loop (Algorithm 1, lines 5-20)                               */

static int budget_left(const plan_ctx *c)
{
    return c->cfg.max_evaluations <= 0 || c->evals < c->cfg.max_evaluations;
}

/* Child from parent: reuse the parent's evaluation when nothing changed,
 * abandon (copy the parent back) when the child is invalid. */
static void settle(plan_ctx *c, gadpp_chrom *child, eval_result *ce,
                   const gadpp_chrom *pa, const eval_result *pe,
                   const gadpp_chrom *pb, const eval_result *pbe)
{
    if (gadpp_chrom_equal(child, pa)) {
        *ce = *pe;
        return;
    }
    if (gadpp_chrom_equal(child, pb)) {
        *ce = *pbe;
        return;
    }
    if (!budget_left(c)) {
        (void)gadpp_chrom_copy(child, pa);
        *ce = *pe;
        return;
    }
    evaluate(c, child, ce, NULL);
    if (!usable(ce) && usable(pe)) {
        (void)gadpp_chrom_copy(child, pa);
        *ce = *pe;
    }
}

static int pick_other(plan_ctx *c, const gadpp_real *fit, int a)
{
    int P = c->cfg.population, tries, b;
    for (tries = 0; tries < 8; tries++) {
        b = gadpp_roulette(fit, P, &c->rng);
        if (b != a)
            return b;
    }
    return (a + 1 + (int)gadpp_rng_below(&c->rng, (uint32_t)(P - 1))) % P;
}

static void run_ga(plan_ctx *c, int *generations)
{
    int P = c->cfg.population, i, z, stall = 0, gens = 0, ib;
    for (i = 0; i < P; i++) {
        if (budget_left(c) || i == 0) {
            evaluate(c, &c->pop[i], &c->ev[i], NULL);
        } else {
            /* Past the budget: not evaluated, so never chosen. */
            c->ev[i].fitness = GADPP_REAL(0.0);
            c->ev[i].length = GADPP_REAL(0.0);
            c->ev[i].status = GADPP_INVALID_PATH;
        }
    }
    ib = 0;
    for (i = 1; i < P; i++)
        if (better(&c->ev[i], &c->ev[ib]))
            ib = i;
    (void)gadpp_chrom_copy(&c->best, &c->pop[ib]);
    c->best_ev = c->ev[ib];

    for (z = 0; z < c->cfg.generations; z++) {
        gadpp_chrom *tp;
        eval_result *te;
        int k;
        if (c->cfg.should_stop && c->cfg.should_stop(c->cfg.stop_ctx))
            break;
        if (!budget_left(c))
            break;
        for (i = 0; i < P; i++)
            c->fit[i] = usable(&c->ev[i]) ? c->ev[i].fitness : GADPP_REAL(0.0);
        /* Reproduction: the best goes through unchanged. */
        (void)gadpp_chrom_copy(&c->next[0], &c->pop[ib]);
        c->nev[0] = c->ev[ib];
        k = 1;
        while (k < P) {
            int a = gadpp_roulette(c->fit, P, &c->rng);
            int b = pick_other(c, c->fit, a);
            gadpp_chrom *c1 = &c->next[k], *c2 = k + 1 < P ? &c->next[k + 1] : &c->spare;
            eval_result e1, e2;
            int crossed = 0;
            if (gadpp_rng_uniform(&c->rng) < c->cfg.crossover) {
                int32_t j = crossover_point(c, &c->pop[a], &c->pop[b]);
                crossed = gadpp_chrom_crossover(&c->pop[a], &c->pop[b], j, c1, c2) == 0;
            }
            if (!crossed) {
                (void)gadpp_chrom_copy(c1, &c->pop[a]);
                (void)gadpp_chrom_copy(c2, &c->pop[b]);
            }
            if (gadpp_rng_uniform(&c->rng) < c->cfg.mutation)
                mutate(c, c1);
            if (gadpp_rng_uniform(&c->rng) < c->cfg.mutation)
                mutate(c, c2);
            settle(c, c1, &e1, &c->pop[a], &c->ev[a], &c->pop[b], &c->ev[b]);
            c->nev[k++] = e1;
            if (k < P) {
                settle(c, c2, &e2, &c->pop[b], &c->ev[b], &c->pop[a], &c->ev[a]);
                c->nev[k++] = e2;
            }
        }
        tp = c->pop;
        c->pop = c->next;
        c->next = tp;
        te = c->ev;
        c->ev = c->nev;
        c->nev = te;
        gens++;
        ib = 0;
        for (i = 1; i < P; i++)
            if (better(&c->ev[i], &c->ev[ib]))
                ib = i;
        if (better(&c->ev[ib], &c->best_ev)) {
            /* Convergence: only a gain of more than STALL_GAIN (relative)
             * resets the stall count, so a run does not go on for the
             * last millimetres. */
            int gain = c->ev[ib].status != c->best_ev.status
                       || c->ev[ib].fitness > c->best_ev.fitness * (GADPP_REAL(1.0) + STALL_GAIN);
            (void)gadpp_chrom_copy(&c->best, &c->pop[ib]);
            c->best_ev = c->ev[ib];
            if (gain)
                stall = 0;
            else if (++stall >= c->cfg.stall_generations)
                break;
        } else if (++stall >= c->cfg.stall_generations) {
            break;
        }
    }
    *generations = gens;
}

/* ------------------------------------------------------------------ */
/* set-up and the public entry points                                  */

/* The flattening tolerance, in cells, that the inflation by rr_cells
 * (gadpp_field_inflate) covers for a robot of radius_cells. A cell stays unmarked
 * only when every blocked square is at least sqrt(gx^2 + gy^2) cells away,
 * gx and gy whole numbers with gx^2 + gy^2 >= rr^2; the least such value,
 * m, bounds every unmarked cell's distance, so a chord through unmarked
 * cells within sqrt(m) - radius of the curve keeps the curve clear. That
 * is often several times the nominal tolerance (0.5 cells for 0.3 m on
 * 0.2 m cells against 0.05), and a piece then flattens into fewer chords.
 * Never below TOL_FRAC, at most one cell; 0.999 absorbs rounding. */
static gadpp_real flatten_tol(gadpp_real radius_cells, gadpp_real rr_cells)
{
    gadpp_real r2 = rr_cells * rr_cells, t;
    int lim = (int)rr_cells + 2, gx, gy, m = -1;
    for (gx = 0; gx <= lim; gx++)
        for (gy = gx; gy <= lim; gy++) {
            int v = gx * gx + gy * gy;
            if ((gadpp_real)v >= r2 && (m < 0 || v < m))
                m = v;
        }
    t = (gadpp_sqrt((gadpp_real)m) - radius_cells) * GADPP_REAL(0.999);
    return t < TOL_FRAC ? TOL_FRAC : (t > GADPP_REAL(1.0) ? GADPP_REAL(1.0) : t);
}

typedef struct carve {
    unsigned char *p, *end;
} carve;

static void *take(carve *cv, size_t bytes)
{
    unsigned char *q = cv->p;
    bytes = align8(bytes);
    if ((size_t)(cv->end - q) < bytes)
        return 0;
    cv->p = q + bytes;
    return q;
}

static int setup(plan_ctx **out_ctx, const gadpp_planner_config *cfg, const gadpp_field *field,
                 gadpp_vec2 start, gadpp_vec2 goal, void *workspace, size_t workspace_len,
                 int has_heading, gadpp_real heading, const gadpp_plan_result *previous)
{
    carve cv;
    plan_ctx *c;
    size_t need, n, K, P, i;
    unsigned char *shared;
    int32_t *genes;
    int rc;

    if (!cfg || !field || !field->cells || !workspace || field->width <= 0 || field->height <= 0
        || !gadpp_isfinite(field->resolution) || !(field->resolution > GADPP_REAL(0.0)))
        return GADPP_ERR_INVAL;
    if (gadpp_planner_check_config(cfg) != 0)
        return GADPP_ERR_INVAL;
    if (!gadpp_vec2_finite(start) || !gadpp_vec2_finite(goal) || (has_heading && !gadpp_isfinite(heading)))
        return GADPP_ERR_INVAL;
    need = gadpp_planner_workspace_size(cfg, field->width, field->height);
    if (need == 0)
        return GADPP_ERR_INVAL;
    if (workspace_len < need)
        return GADPP_ERR_NOSPC;

    cv.p = (unsigned char *)(((uintptr_t)workspace + 7u) & ~(uintptr_t)7u);
    cv.end = (unsigned char *)workspace + workspace_len;
    c = (plan_ctx *)take(&cv, sizeof *c);
    gadpp_memset(c, 0, sizeof *c);
    resolve(&c->cfg, cfg);
    resolve_size(&c->cfg, field->width, field->height);
    c->width = field->width;
    c->height = field->height;
    c->res = field->resolution;
    /* With a radius the inflation adds the tolerance, so a chord within tol
     * of the curve is safe; without one nothing covers it, and paths through
     * snapped corners pass that close to blocked cells. */
    c->tol = (c->cfg.robot_radius > GADPP_REAL(0.0) ? TOL_FRAC : TOL_FRAC0) * c->res;
    c->spacing = c->cfg.min_spacing > GADPP_REAL(0.0) ? c->cfg.min_spacing
                 : default_spacing(c->cfg.mode, c->res);
    c->spacing2 = c->spacing * c->spacing;
    c->step = gadpp_maxr(c->spacing, GADPP_REAL(2.0) * c->res);
    c->start = start;
    c->goal = goal;
    c->has_heading = has_heading;
    if (has_heading)
        c->head = heading_dir(heading);
    c->paper_sign_x = goal.x >= start.x ? 1 : -1;
    c->paper_sign_y = goal.y >= start.y ? 1 : -1;
    n = (size_t)c->width * (size_t)c->height;
    K = (size_t)c->cfg.max_control_points;
    P = (size_t)c->cfg.population;

    c->grid = *field;
    if (c->cfg.robot_radius > GADPP_REAL(0.0)) {
        uint8_t *copy = (uint8_t *)take(&cv, n);
        for (i = 0; i < n; i++)
            copy[i] = (field->cells[i] & c->cfg.obstacle_mask) ? 1u : 0u;
        c->grid.cells = copy;
        /* Bit 0x01 the obstacles, 0x02 the inflation: the same function the
         * bench's baselines inflate with, so both search one grid. */
        rc = gadpp_field_inflate(&c->grid, c->cfg.robot_radius + c->tol, 1u, 2u);
        if (rc < 0)
            return rc;
        c->tol = flatten_tol(c->cfg.robot_radius / c->res, (c->cfg.robot_radius + c->tol) / c->res) * c->res;
        c->mask = 3u;
    } else {
        c->mask = c->cfg.obstacle_mask;
    }
    c->route_cap = (int)route_cap_of(&c->cfg);
    c->route = (gadpp_vec2 *)take(&cv, (size_t)c->route_cap * sizeof(gadpp_vec2));
    c->route_s = (gadpp_real *)take(&cv, (size_t)c->route_cap * sizeof(gadpp_real));
    shared = cv.p;

    {
        int sx, sy, gx, gy;
        if (gadpp_field_cell_of(&c->grid, start, &sx, &sy) != 0
            || gadpp_field_cell_of(&c->grid, goal, &gx, &gy) != 0)
            return GADPP_ERR_RANGE;
        if (cell_blocked(c, (int32_t)sy * c->width + sx) || cell_blocked(c, (int32_t)gy * c->width + gx))
            return GADPP_ERR_BLOCKED;
    }
    if (c->cfg.mode == GADPP_MODE_DEFAULT) {
        size_t shared_len = (size_t)(cv.end - shared);
        rc = has_heading && repair_route(c, previous) ? 0
             : build_route(c, shared, shared_len);
        if (rc < 0)
            return rc;
    }

    /* The A* memory is dead from here on: the GA takes the same region. */
    genes = (int32_t *)take(&cv, (2 * P + 2) * K * sizeof(int32_t));
    c->pop = (gadpp_chrom *)take(&cv, P * sizeof(gadpp_chrom));
    c->next = (gadpp_chrom *)take(&cv, P * sizeof(gadpp_chrom));
    c->ev = (eval_result *)take(&cv, P * sizeof(eval_result));
    c->nev = (eval_result *)take(&cv, P * sizeof(eval_result));
    c->pts = (gadpp_vec2 *)take(&cv, (K + 3) * sizeof(gadpp_vec2));
    c->pid = (int32_t *)take(&cv, (K + 3) * sizeof(int32_t));
    c->key = (gadpp_real *)take(&cv, (K + 3) * sizeof(gadpp_real));
    c->fit = (gadpp_real *)take(&cv, P * sizeof(gadpp_real));
    if (c->cfg.mode == GADPP_MODE_DEFAULT) {
        /* Looked up for every new cell a chromosome holds (cell_point):
         * once here rather than n_route cell_at calls each time. */
        c->route_cell = (int32_t *)take(&cv, (size_t)c->route_cap * sizeof(int32_t));
        if (!c->route_cell)
            return GADPP_ERR_NOSPC; /* unreachable when the size formula holds */
        for (i = 0; i < (size_t)c->n_route; i++)
            c->route_cell[i] = cell_at(c, c->route[i]);
    }
    c->cache_n = cache_entries(&c->cfg, astar_bytes_of(&c->cfg, c->width, c->height));
    if (c->cache_n > 0) {
        c->cache = (piece_entry *)take(&cv, (size_t)c->cache_n * sizeof(piece_entry));
        c->proj = (proj_entry *)take(&cv, (size_t)c->cache_n * sizeof(proj_entry));
        if (c->cache && c->proj) {
            gadpp_memset(c->cache, 0, (size_t)c->cache_n * sizeof(piece_entry));
            for (i = 0; i < (size_t)c->cache_n; i++)
                c->proj[i].tag = -1;
        }
    }
    if (!genes || !c->pop || !c->next || !c->ev || !c->nev || !c->pts || !c->pid || !c->key
        || !c->fit || (c->cache_n > 0 && (!c->cache || !c->proj)))
        return GADPP_ERR_NOSPC; /* unreachable when the size formula holds */
    for (i = 0; i < P; i++) {
        c->pop[i].genes = genes + (2 * i) * K;
        c->pop[i].n = 0;
        c->pop[i].cap = (int)K;
        c->next[i].genes = genes + (2 * i + 1) * K;
        c->next[i].n = 0;
        c->next[i].cap = (int)K;
    }
    c->best.genes = genes + (2 * P) * K;
    c->best.cap = (int)K;
    c->spare.genes = genes + (2 * P + 1) * K;
    c->spare.cap = (int)K;
    gadpp_rng_seed(&c->rng, c->cfg.seed);
    *out_ctx = c;
    return 0;
}

static int finish(plan_ctx *c, gadpp_plan_result *out, int generations)
{
    eval_result r;
    long evals = c->evals;
    evaluate(c, &c->best, &r, out);   /* writes the curve; not counted */
    c->evals = evals;
    out->length = r.length;
    if (!usable(&r)) {
        gadpp_curve cv = gadpp_plan_curve(out);
        gadpp_real l = gadpp_curve_length(&cv, GA_LENGTH_TOL);
        out->length = l > GADPP_REAL(0.0) ? l : GADPP_REAL(0.0);
    }
    out->fitness = r.fitness;
    out->generations = generations;
    out->evaluations = c->evals;
    out->valid = r.status == GADPP_VALID;
    return out->valid ? 0 : GADPP_ERR_NOPATH;
}

static int plan_common(const gadpp_planner_config *cfg, const gadpp_field *field,
                       gadpp_vec2 start, gadpp_vec2 goal, int has_heading, gadpp_real heading,
                       const gadpp_plan_result *previous, void *workspace, size_t workspace_len,
                       gadpp_plan_result *out)
{
    plan_ctx *c = 0;
    int rc, gens = 0;
    if (!out)
        return GADPP_ERR_INVAL;
    out->n_ctrl = 0;
    out->degree = 0;
    out->length = GADPP_REAL(0.0);
    out->fitness = GADPP_REAL(0.0);
    out->generations = 0;
    out->evaluations = 0;
    out->valid = 0;
    rc = setup(&c, cfg, field, start, goal, workspace, workspace_len, has_heading, heading, previous);
    if (rc == GADPP_ERR_NOPATH && c == 0) {
        /* The guide found no route: report the straight attempt. */
        out->ctrl[0] = start;
        out->ctrl[1] = goal;
        out->n_ctrl = 2;
        out->degree = 1;
        return rc;
    }
    if (rc < 0)
        return rc;
    if (c->cfg.mode == GADPP_MODE_PAPER)
        seed_paper(c, previous);
    else
        seed_default(c, previous);
    if (has_heading && previous && c->cfg.stall_generations > 7)
        /* A warm-started replan begins next to its optimum: half the stall
         * patience (at least 7) is enough to confirm it. 7 rather than 10
         * (issue 14): over make replan-trials' 40 replans the paths were
         * 0.02 % longer on average, the worst 0.7 %, for 28 % fewer
         * evaluations. */
        c->cfg.stall_generations = c->cfg.stall_generations / 2 > 7 ? c->cfg.stall_generations / 2 : 7;
    run_ga(c, &gens);
    return finish(c, out, gens);
}

int gadpp_plan(const gadpp_planner_config *cfg, const gadpp_field *field,
               gadpp_vec2 start, gadpp_vec2 goal,
               void *workspace, size_t workspace_len, gadpp_plan_result *out)
{
    return plan_common(cfg, field, start, goal, 0, GADPP_REAL(0.0), NULL, workspace,
                       workspace_len, out);
}

int gadpp_replan(const gadpp_planner_config *cfg, const gadpp_field *field,
                 gadpp_pose pose, gadpp_vec2 goal, const gadpp_plan_result *previous,
                 void *workspace, size_t workspace_len, gadpp_plan_result *out)
{
    if (previous && (previous->n_ctrl < 0 || previous->n_ctrl > GADPP_PLAN_MAX_CTRL))
        return GADPP_ERR_INVAL;
    return plan_common(cfg, field, pose.p, goal, 1, pose.heading, previous, workspace,
                       workspace_len, out);
}

gadpp_curve gadpp_plan_curve(const gadpp_plan_result *r)
{
    gadpp_curve c;
    c.ctrl = r->ctrl;
    c.n_ctrl = r->n_ctrl;
    c.degree = r->degree;
    return c;
}
