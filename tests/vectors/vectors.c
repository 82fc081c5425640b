/*
 * vectors.c - the core's test vectors: one portable C99 program that runs a
 * fixed set of computations on the core and prints every result as the
 * exact bit pattern of its floats, so that the host build and the
 * Cortex-M4F build can be compared line by line (make test-qemu).
 *
 * Output format, one result per line:
 *   <name> <value> <value> ...
 * where a real is its IEEE bit pattern in hex (8 digits for float, 16 for
 * double), an integer is decimal and a mask is 0x-prefixed hex. The last
 * compared line is "fnv1a <hash>", the FNV-1a hash of every compared line
 * before it, so two runs can also be compared by one number.
 *
 * Lines starting with "info " are not compared and not hashed: they hold
 * what legitimately differs between machines (sizes that depend on
 * sizeof(size_t) or pointers, and the target-only measurements of stack
 * and instructions).
 *
 * Modules of the core that are not in the library yet are skipped with an
 * "info skipped <module>" line (VEC_HAVE_<group> comes from the header
 * gen_have.sh writes), so the framework runs while the core is written.
 *
 * Why the two machines can agree to the bit, and what would break it:
 *  - IEEE 754 makes +, -, *, / and sqrt correctly rounded on both (x86-64
 *    SSE and the FPv4-SP FPU; no x87 excess precision on x86-64, and
 *    FLT_EVAL_METHOD is 0 on both), so the same operations in the same
 *    order give the same bits.
 *  - Fused multiply-add changes the rounding: the M4F has VFMA, x86-64 has
 *    FMA3 under -march=haswell. LIB_FPFLAGS (lib/lib.mk) turns contraction
 *    off for the core and this program, and check_nofma.sh fails on any
 *    fused instruction that slips through (GCC's vectorizer can emit them
 *    regardless); with contraction on, 258 of 480 lines differ.
 *  - libm beyond sqrt/floor/fabs differs between glibc and newlib in the
 *    last bits: check_libcalls.sh fails when the core calls any. This
 *    program itself uses no libm at all (headings are compass multiples of
 *    pi/4 for that reason).
 *  - -ffast-math reorders sums: LIB_FPFLAGS says -fno-fast-math.
 *  - Integer widths: long is 64-bit on the host, 32-bit on the target, so
 *    nothing here prints a uint32_t through %ld, and sizes (size_t,
 *    pointer-bearing structs) go on info lines.
 *  - Reals are printed as bit patterns, never through %f or %g, so the two
 *    C libraries' printf never enter the comparison.
 *
 * Exit status: 0 when every call that must succeed did, else 1 (the failing
 * calls are named on "error" lines, which are compared too).
 */
#include <float.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <gadpp/gadpp.h>
#include <gadpp/astar.h>
#include "../../lib/src/planner_ga.h"   /* the GA's pieces, private to the core */
#include "measure.h"

/* ------------------------------------------------------------------ */
/* Output: one line at a time, hashed before it is printed.            */

#define VEC_LINE_MAX 1024
/* Values per line for long arrays: keeps lines short enough to read in a
 * diff and well under VEC_LINE_MAX. */
#define VEC_PER_LINE 8

static char line_buf[VEC_LINE_MAX];
static size_t line_len;
static uint32_t out_hash = 2166136261u;
static long lines_compared;
static int failures;

static void fnv1a(uint32_t *h, const void *data, size_t n)
{
    const unsigned char *p = (const unsigned char *)data;
    size_t i;
    for (i = 0; i < n; i++) {
        *h ^= p[i];
        *h *= 16777619u;
    }
}

static void out_append(const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(line_buf + line_len, sizeof line_buf - line_len, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof line_buf - line_len) {
        /* A programming error in this file; make it loud and comparable. */
        line_len = 0;
        failures++;
        n = snprintf(line_buf, sizeof line_buf, "error line too long");
    }
    line_len += (size_t)n;
}

static void out_begin(const char *name)
{
    line_len = 0;
    line_buf[0] = '\0';
    out_append("%s", name);
}

static void out_end(void)
{
    out_append("\n");
    fnv1a(&out_hash, line_buf, line_len);
    lines_compared++;
    printf("%s", line_buf);
    line_len = 0;
}

static void out_real(gadpp_real x)
{
#ifdef GADPP_DOUBLE
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    out_append(" %08lx%08lx", (unsigned long)(b >> 32), (unsigned long)(b & 0xffffffffu));
#else
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    out_append(" %08lx", (unsigned long)b);
#endif
}

static void out_vec(gadpp_vec2 v)
{
    out_real(v.x);
    out_real(v.y);
}

static void out_int(long v) { out_append(" %ld", v); }
/* uint32_t does not fit a long on a 32-bit target: never pass it to out_int. */
static void out_u32(uint32_t v) { out_append(" %lu", (unsigned long)v); }
static void out_hex(uint32_t v) { out_append(" 0x%08lx", (unsigned long)v); }

/* A line that is printed but never compared: platform-dependent figures. */
static void info(const char *fmt, ...)
{
    va_list ap;
    printf("info ");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
}

/* A call that must succeed did not: compared (both builds should agree on
 * it too) and counted for the exit status. */
static void fail(const char *what, int code)
{
    failures++;
    out_begin("error");
    out_append(" %s", what);
    out_int(code);
    out_end();
}

/* Keys of the split lines: the caller's name (< 96 chars) plus "[index]". */
#define VEC_KEY_MAX 128

static void out_reals(const char *name, const gadpp_real *v, int n)
{
    char key[VEC_KEY_MAX];
    int i;
    for (i = 0; i < n; i += VEC_PER_LINE) {
        int j;
        snprintf(key, sizeof key, "%s[%d]", name, i);
        out_begin(key);
        for (j = i; j < n && j < i + VEC_PER_LINE; j++)
            out_real(v[j]);
        out_end();
    }
}

static void out_vecs(const char *name, const gadpp_vec2 *v, int n)
{
    char key[VEC_KEY_MAX];
    int i;
    for (i = 0; i < n; i += VEC_PER_LINE / 2) {
        int j;
        snprintf(key, sizeof key, "%s[%d]", name, i);
        out_begin(key);
        for (j = i; j < n && j < i + VEC_PER_LINE / 2; j++)
            out_vec(v[j]);
        out_end();
    }
}

static uint32_t hash_bytes(const void *p, size_t n)
{
    uint32_t h = 2166136261u;
    fnv1a(&h, p, n);
    return h;
}

/* ------------------------------------------------------------------ */
/* rng: the streams everything else is built from.                     */

static void vec_rng(void)
{
    static const uint32_t seeds[] = { 0u, 1u, 42u, 0xdeadbeefu, 0xffffffffu };
    static const uint32_t bounds[] = { 0u, 1u, 2u, 3u, 7u, 1000u, 0x80000001u, 0xffffffffu };
    char key[64];
    size_t s, b;
    int i;
    for (s = 0; s < sizeof seeds / sizeof seeds[0]; s++) {
        gadpp_rng r;
        gadpp_rng_seed(&r, seeds[s]);
        snprintf(key, sizeof key, "rng.state.seed%lu", (unsigned long)seeds[s]);
        out_begin(key);
        for (i = 0; i < 4; i++)
            out_hex(r.s[i]);
        out_end();
        snprintf(key, sizeof key, "rng.next.seed%lu", (unsigned long)seeds[s]);
        out_begin(key);
        for (i = 0; i < 8; i++)
            out_hex(gadpp_rng_next(&r));
        out_end();
        snprintf(key, sizeof key, "rng.uniform.seed%lu", (unsigned long)seeds[s]);
        out_begin(key);
        for (i = 0; i < 8; i++)
            out_real(gadpp_rng_uniform(&r));
        out_end();
        for (b = 0; b < sizeof bounds / sizeof bounds[0]; b++) {
            snprintf(key, sizeof key, "rng.below.seed%lu.n%lu", (unsigned long)seeds[s],
                     (unsigned long)bounds[b]);
            out_begin(key);
            for (i = 0; i < 6; i++)
                out_u32(gadpp_rng_below(&r, bounds[b]));
            out_end();
        }
        /* A long run catches a state update that goes wrong only rarely. */
        {
            uint32_t h = 2166136261u;
            for (i = 0; i < 100000; i++) {
                uint32_t x = gadpp_rng_next(&r);
                fnv1a(&h, &x, sizeof x);
            }
            snprintf(key, sizeof key, "rng.hash100k.seed%lu", (unsigned long)seeds[s]);
            out_begin(key);
            out_hex(h);
            out_end();
        }
    }
}

/* Control points spread over [0,10] x [0,8] from a seeded stream: fixed,
 * but without the symmetry hand-written points would have. */
static void random_points(gadpp_vec2 *p, int n, uint32_t seed)
{
    gadpp_rng r;
    int i;
    gadpp_rng_seed(&r, seed);
    for (i = 0; i < n; i++) {
        p[i].x = GADPP_REAL(10.0) * gadpp_rng_uniform(&r);
        p[i].y = GADPP_REAL(8.0) * gadpp_rng_uniform(&r);
    }
}

/* Parameters chosen to include the ends, exact binary fractions and
 * values that are not (1/3, 0.1, 0.7). */
static const gadpp_real vec_ts[] = {
    GADPP_REAL(0.0), GADPP_REAL(0.1), GADPP_REAL(0.25), GADPP_REAL(0.3333333333333333),
    GADPP_REAL(0.5), GADPP_REAL(0.7), GADPP_REAL(0.9), GADPP_REAL(1.0)
};
#define VEC_NTS ((int)(sizeof vec_ts / sizeof vec_ts[0]))

/* Control-point counts: degree 1 up to degree 40. */
static const int vec_degrees_n[] = { 2, 3, 4, 5, 8, 13, 21, 32, 41 };
#define VEC_NDEG ((int)(sizeof vec_degrees_n / sizeof vec_degrees_n[0]))

#define VEC_FLAT_MAX 4096

typedef struct collect_ctx {
    gadpp_vec2 *pts;
    int n;
    int cap;
} collect_ctx;

static int collect_sink(void *ctx, gadpp_vec2 p)
{
    collect_ctx *c = (collect_ctx *)ctx;
    if (c->n >= c->cap)
        return 1;
    c->pts[c->n++] = p;
    return 0;
}

#ifdef VEC_HAVE_BEZIER
static gadpp_vec2 flat_buf[VEC_FLAT_MAX];

static void vec_bezier(void)
{
    gadpp_vec2 p[GADPP_BEZIER_MAX_POINTS];
    gadpp_vec2 left[GADPP_BEZIER_MAX_POINTS], right[GADPP_BEZIER_MAX_POINTS];
    char key[96];
    int d, i;

    for (d = 0; d < VEC_NDEG; d++) {
        int n = vec_degrees_n[d];
        gadpp_real vals[VEC_NTS];
        random_points(p, n, 1000u + (uint32_t)n);

        snprintf(key, sizeof key, "bezier.eval.deg%d", n - 1);
        out_begin(key);
        for (i = 0; i < VEC_NTS; i++)
            out_vec(gadpp_bezier_eval(p, n, vec_ts[i]));
        out_end();
        snprintf(key, sizeof key, "bezier.bernstein.deg%d", n - 1);
        out_begin(key);
        for (i = 0; i < VEC_NTS; i++)
            out_vec(gadpp_bezier_eval_bernstein(p, n, vec_ts[i]));
        out_end();
        snprintf(key, sizeof key, "bezier.d1.deg%d", n - 1);
        out_begin(key);
        for (i = 0; i < VEC_NTS; i++)
            out_vec(gadpp_bezier_derivative(p, n, vec_ts[i], 1));
        out_end();
        snprintf(key, sizeof key, "bezier.d2.deg%d", n - 1);
        out_begin(key);
        for (i = 0; i < VEC_NTS; i++)
            out_vec(gadpp_bezier_derivative(p, n, vec_ts[i], 2));
        out_end();
        for (i = 0; i < VEC_NTS; i++)
            vals[i] = gadpp_bezier_curvature(p, n, vec_ts[i]);
        snprintf(key, sizeof key, "bezier.curvature.deg%d", n - 1);
        out_reals(key, vals, VEC_NTS);

        snprintf(key, sizeof key, "bezier.length.deg%d", n - 1);
        out_begin(key);
        out_real(gadpp_bezier_length(p, n, GADPP_REAL(0.0)));
        out_real(gadpp_bezier_length(p, n, GADPP_REAL(1e-6)));
        out_real(gadpp_bezier_length(p, n, GADPP_REAL(1e-2)));
        out_end();

        /* Subdivision at the paper's 1/2 and at a parameter that is not a
         * binary fraction. */
        gadpp_bezier_subdivide(p, n, GADPP_REAL(0.5), left, right);
        snprintf(key, sizeof key, "bezier.subdiv.half.deg%d.left", n - 1);
        out_vecs(key, left, n);
        snprintf(key, sizeof key, "bezier.subdiv.half.deg%d.right", n - 1);
        out_vecs(key, right, n);
        gadpp_bezier_subdivide(p, n, GADPP_REAL(0.3), left, right);
        snprintf(key, sizeof key, "bezier.subdiv.0.3.deg%d.left", n - 1);
        out_vecs(key, left, n);
        snprintf(key, sizeof key, "bezier.subdiv.0.3.deg%d.right", n - 1);
        out_vecs(key, right, n);

        /* Flattening: the counts at three tolerances, and every point at
         * the middle one (a hash when there are many). */
        {
            static const gadpp_real tols[] = { GADPP_REAL(0.5), GADPP_REAL(0.05),
                                               GADPP_REAL(0.002) };
            size_t k;
            for (k = 0; k < sizeof tols / sizeof tols[0]; k++) {
                collect_ctx c;
                int rc;
                c.pts = flat_buf;
                c.n = 0;
                c.cap = VEC_FLAT_MAX;
                rc = gadpp_bezier_flatten(p, n, tols[k], 1, collect_sink, &c);
                snprintf(key, sizeof key, "bezier.flatten.deg%d.tol%lu", n - 1,
                         (unsigned long)k);
                out_begin(key);
                out_int(rc);
                out_int(c.n);
                out_hex(hash_bytes(flat_buf, (size_t)c.n * sizeof flat_buf[0]));
                out_end();
                if (k == 1 && c.n <= 64) {
                    snprintf(key, sizeof key, "bezier.flatten.deg%d.pts", n - 1);
                    out_vecs(key, flat_buf, c.n);
                }
            }
        }
    }

    /* Error and edge paths: the same code on both machines must refuse the
     * same things. */
    random_points(p, 5, 77u);
    {
        collect_ctx c;
        c.pts = flat_buf;
        c.n = 0;
        c.cap = VEC_FLAT_MAX;
        out_begin("bezier.flatten.bad");
        out_int(gadpp_bezier_flatten(p, 5, GADPP_REAL(0.0), 1, collect_sink, &c));
        out_int(gadpp_bezier_flatten(p, 5, GADPP_REAL(-1.0), 1, collect_sink, &c));
        out_int(gadpp_bezier_flatten(p, 0, GADPP_REAL(0.1), 1, collect_sink, &c));
        out_end();
        /* A sink that stops after 3 points: its value comes back. */
        c.n = 0;
        c.cap = 3;
        out_begin("bezier.flatten.stop");
        out_int(gadpp_bezier_flatten(p, 5, GADPP_REAL(0.01), 0, collect_sink, &c));
        out_int(c.n);
        out_end();
    }
    out_begin("bezier.derivative.order");
    out_vec(gadpp_bezier_derivative(p, 5, GADPP_REAL(0.4), 0));
    out_vec(gadpp_bezier_derivative(p, 5, GADPP_REAL(0.4), 3));
    out_end();

    /* A degenerate curve (all points equal): curvature 0, length 0. */
    for (i = 0; i < 4; i++)
        p[i] = p[0];
    out_begin("bezier.degenerate");
    out_real(gadpp_bezier_curvature(p, 4, GADPP_REAL(0.5)));
    out_real(gadpp_bezier_length(p, 4, GADPP_REAL(0.0)));
    out_end();

    /* Composite curves: 1, 2 and 5 cubic pieces, and one of degree 5. */
    {
        static const int shapes[][2] = { { 1, 3 }, { 2, 3 }, { 5, 3 }, { 3, 5 }, { 4, 1 } };
        size_t s;
        for (s = 0; s < sizeof shapes / sizeof shapes[0]; s++) {
            gadpp_curve c;
            int pieces = shapes[s][0], deg = shapes[s][1], np, k;
            np = pieces * deg + 1;
            random_points(p, np, 500u + (uint32_t)s);
            c.ctrl = p;
            c.n_ctrl = np;
            c.degree = deg;
            snprintf(key, sizeof key, "curve.p%d.deg%d", pieces, deg);
            out_begin(key);
            out_int(gadpp_curve_pieces(&c));
            for (k = 0; k <= 2 * pieces; k++)
                out_vec(gadpp_curve_eval(&c, (gadpp_real)k * GADPP_REAL(0.5)));
            out_vec(gadpp_curve_eval(&c, (gadpp_real)pieces * GADPP_REAL(0.37)));
            out_real(gadpp_curve_length(&c, GADPP_REAL(0.0)));
            out_end();
            k = gadpp_curve_flatten_to(&c, GADPP_REAL(0.02), flat_buf, VEC_FLAT_MAX);
            snprintf(key, sizeof key, "curve.p%d.deg%d.flatten", pieces, deg);
            out_begin(key);
            out_int(k);
            out_hex(k > 0 ? hash_bytes(flat_buf, (size_t)k * sizeof flat_buf[0]) : 0u);
            out_int(gadpp_curve_flatten_to(&c, GADPP_REAL(0.02), flat_buf, 2));
            out_end();
        }
        /* Inconsistent shapes. */
        {
            gadpp_curve c;
            random_points(p, 8, 9u);
            c.ctrl = p;
            c.n_ctrl = 8;
            out_begin("curve.bad");
            c.degree = 3; /* (8 - 1) % 3 != 0 */
            out_int(gadpp_curve_pieces(&c));
            c.degree = 0;
            out_int(gadpp_curve_pieces(&c));
            c.degree = GADPP_BEZIER_MAX_POINTS;
            out_int(gadpp_curve_pieces(&c));
            c.degree = 7;
            out_int(gadpp_curve_pieces(&c));
            out_end();
        }
    }
}
#endif /* VEC_HAVE_BEZIER */

/* ------------------------------------------------------------------ */
/* field                                                               */

/* The fixed test field: 60 x 40 cells of 0.3 m (a resolution that is not
 * a binary fraction, so every world/cell conversion rounds), with its
 * origin off zero. */
#define TF_W 60
#define TF_H 40
#define TF_RES GADPP_REAL(0.3)

/* The base-station case: 100 m x 100 m at 1 m cells. */
#define BS_W 100
#define BS_H 100

static uint8_t tf_cells[TF_W * TF_H];
static uint8_t bs_cells[BS_W * BS_H];
static gadpp_real dist_buf[BS_W * BS_H];
/* Scratch for clearance and inflation: sized from the contract's
 * functions at run time and checked against this. */
#define VEC_SCRATCH_MAX (BS_W * BS_H * 16)
static unsigned char scratch_buf[VEC_SCRATCH_MAX];

#if defined(VEC_HAVE_FIELD)
static gadpp_vec2 v2(gadpp_real x, gadpp_real y)
{
    gadpp_vec2 v;
    v.x = x;
    v.y = y;
    return v;
}

/* Obstacles of the 60 x 40 field (world coordinates, metres; the field
 * spans x in [-1.5, 16.5], y in [0.6, 12.6]). Returns 0 or an error. */
static int build_test_field(gadpp_field *f, int print)
{
    static const gadpp_real tri[][2] = { { 2.0, 3.0 }, { 5.5, 2.2 }, { 4.1, 6.3 } };
    /* A concave L, clockwise. */
    static const gadpp_real ell[][2] = { { 8.0, 2.0 }, { 8.0, 9.0 }, { 9.2, 9.0 },
                                         { 9.2, 3.2 }, { 12.0, 3.2 }, { 12.0, 2.0 } };
    /* A thin wall with a gap. */
    static const gadpp_real wall[][2] = { { 13.0, 5.0 }, { 13.25, 5.0 }, { 13.25, 12.6 },
                                          { 13.0, 12.6 } };
    gadpp_vec2 pts[8];
    int rc, i;
    rc = gadpp_field_init(f, tf_cells, sizeof tf_cells, TF_W, TF_H, TF_RES,
                          v2(GADPP_REAL(-1.5), GADPP_REAL(0.6)));
    if (rc != 0)
        return rc;
    for (i = 0; i < 3; i++)
        pts[i] = v2(tri[i][0], tri[i][1]);
    rc = gadpp_field_fill_polygon(f, pts, 3, GADPP_CELL_STATIC);
    if (print) {
        out_begin("field.fill.triangle");
        out_int(rc);
        out_hex(hash_bytes(tf_cells, sizeof tf_cells));
        out_end();
    }
    if (rc < 0)
        return rc;
    for (i = 0; i < 6; i++)
        pts[i] = v2(ell[i][0], ell[i][1]);
    rc = gadpp_field_fill_polygon(f, pts, 6, GADPP_CELL_STATIC);
    if (print) {
        out_begin("field.fill.ell");
        out_int(rc);
        out_hex(hash_bytes(tf_cells, sizeof tf_cells));
        out_end();
    }
    if (rc < 0)
        return rc;
    for (i = 0; i < 4; i++)
        pts[i] = v2(wall[i][0], wall[i][1]);
    rc = gadpp_field_fill_polygon(f, pts, 4, GADPP_CELL_STATIC);
    if (print) {
        out_begin("field.fill.wall");
        out_int(rc);
        out_hex(hash_bytes(tf_cells, sizeof tf_cells));
        out_end();
    }
    if (rc < 0)
        return rc;
    rc = gadpp_field_fill_circle(f, v2(GADPP_REAL(5.3), GADPP_REAL(9.7)), GADPP_REAL(1.45),
                                 GADPP_CELL_DYNAMIC);
    if (print) {
        out_begin("field.fill.circle");
        out_int(rc);
        out_hex(hash_bytes(tf_cells, sizeof tf_cells));
        out_end();
    }
    return rc < 0 ? rc : 0;
}

/* The 100 m x 100 m field: walls a planner has to go around and a few
 * round obstacles, as a base station would hold after alerts; with
 * walls = 0 only the round ones (an open field). */
static int build_bs_field_walls(gadpp_field *f, int walls)
{
    static const gadpp_real rects[][4] = {
        /* x0, y0, x1, y1 */
        { 20.0, 0.0, 22.0, 70.0 },   /* long wall from the bottom */
        { 40.0, 30.0, 42.0, 100.0 }, /* long wall from the top */
        { 60.0, 0.0, 62.0, 60.0 },
        { 70.0, 75.0, 95.0, 77.0 },
        { 75.0, 20.0, 85.0, 35.0 },
        { 5.0, 80.0, 15.0, 90.0 },
    };
    static const gadpp_real discs[][3] = {
        { 30.0, 80.0, 4.0 }, { 50.0, 15.0, 6.0 }, { 88.0, 50.0, 5.0 }, { 10.0, 40.0, 3.0 },
    };
    size_t i;
    int rc = gadpp_field_init(f, bs_cells, sizeof bs_cells, BS_W, BS_H, GADPP_REAL(1.0),
                              v2(GADPP_REAL(0.0), GADPP_REAL(0.0)));
    if (rc != 0)
        return rc;
    for (i = 0; walls && i < sizeof rects / sizeof rects[0]; i++) {
        gadpp_vec2 pts[4];
        pts[0] = v2(rects[i][0], rects[i][1]);
        pts[1] = v2(rects[i][2], rects[i][1]);
        pts[2] = v2(rects[i][2], rects[i][3]);
        pts[3] = v2(rects[i][0], rects[i][3]);
        rc = gadpp_field_fill_polygon(f, pts, 4, GADPP_CELL_STATIC);
        if (rc < 0)
            return rc;
    }
    for (i = 0; i < sizeof discs / sizeof discs[0]; i++) {
        rc = gadpp_field_fill_circle(f, v2(discs[i][0], discs[i][1]), discs[i][2],
                                     GADPP_CELL_DYNAMIC);
        if (rc < 0)
            return rc;
    }
    return 0;
}

static int build_bs_field(gadpp_field *f)
{
    return build_bs_field_walls(f, 1);
}

static void vec_field(void)
{
    gadpp_field f;
    gadpp_rng r;
    char key[96];
    int rc, i, ix, iy;
    size_t need;

    rc = build_test_field(&f, 1);
    if (rc != 0) {
        fail("build_test_field", rc);
        return;
    }

    /* World <-> cell on both sides of cell edges and outside the grid. */
    {
        static const gadpp_real qs[][2] = {
            { -1.5, 0.6 }, { -1.5000001, 0.6 }, { 0.0, 0.0 }, { 1.2, 3.3 }, { 1.19999, 3.29999 },
            { 16.49, 12.59 }, { 16.5, 12.6 }, { 7.77, 5.55 }, { -30.0, 4.0 }, { 3.0, 1e7 },
        };
        size_t k;
        out_begin("field.cell_of");
        for (k = 0; k < sizeof qs / sizeof qs[0]; k++) {
            rc = gadpp_field_cell_of(&f, v2(qs[k][0], qs[k][1]), &ix, &iy);
            out_int(rc);
            out_int(ix);
            out_int(iy);
        }
        out_end();
        out_begin("field.cell_center");
        out_vec(gadpp_field_cell_center(&f, 0, 0));
        out_vec(gadpp_field_cell_center(&f, 17, 23));
        out_vec(gadpp_field_cell_center(&f, TF_W - 1, TF_H - 1));
        out_end();
        out_begin("field.get");
        out_int(gadpp_field_get(&f, 10, 10));
        out_int(gadpp_field_get(&f, -1, 0));
        out_int(gadpp_field_get(&f, 0, TF_H));
        out_int(gadpp_field_set(&f, TF_W, 0, GADPP_CELL_USER));
        out_end();
    }

    /* Segment queries over a fixed set: random endpoints inside and a bit
     * outside the field, then the cases a supercover walk gets wrong. */
    {
        uint32_t bits[4] = { 0, 0, 0, 0 };
        gadpp_rng_seed(&r, 31337u);
        for (i = 0; i < 128; i++) {
            gadpp_vec2 a, b;
            a.x = GADPP_REAL(-2.0) + GADPP_REAL(19.0) * gadpp_rng_uniform(&r);
            a.y = GADPP_REAL(0.0) + GADPP_REAL(13.0) * gadpp_rng_uniform(&r);
            b.x = a.x + GADPP_REAL(8.0) * (gadpp_rng_uniform(&r) - GADPP_REAL(0.5));
            b.y = a.y + GADPP_REAL(8.0) * (gadpp_rng_uniform(&r) - GADPP_REAL(0.5));
            if (gadpp_field_segment_free(&f, a, b, GADPP_CELL_OBSTACLE))
                bits[i / 32] |= 1u << (i % 32);
        }
        out_begin("field.segments.random128");
        for (i = 0; i < 4; i++)
            out_hex(bits[i]);
        out_end();
    }
    {
        static const gadpp_real segs[][4] = {
            /* along a grid line, through cell corners, zero length, vertical,
             * horizontal, crossing the thin wall, beside it */
            { -1.5, 0.9, 16.5, 0.9 }, { -0.3, 0.6, 2.1, 3.0 }, { 6.0, 6.0, 6.0, 6.0 },
            { 7.0, 1.0, 7.0, 12.0 }, { 0.0, 11.0, 16.0, 11.0 }, { 12.5, 8.0, 14.0, 8.0 },
            { 12.5, 4.0, 14.0, 4.0 }, { 3.0, 3.0, 3.0, 3.0 }, { 10.0, 10.0, 10.3, 10.3 },
            { 8.6, 1.0, 8.6, 12.0 }, { -1.0, 1.0, 16.0, 12.0 }, { 20.0, 5.0, 10.0, 5.0 },
        };
        size_t k;
        out_begin("field.segments.edge");
        for (k = 0; k < sizeof segs / sizeof segs[0]; k++) {
            out_int(gadpp_field_segment_free(&f, v2(segs[k][0], segs[k][1]),
                                             v2(segs[k][2], segs[k][3]), GADPP_CELL_OBSTACLE));
            out_int(gadpp_field_segment_free(&f, v2(segs[k][0], segs[k][1]),
                                             v2(segs[k][2], segs[k][3]), GADPP_CELL_STATIC));
        }
        out_end();
    }
    {
        gadpp_vec2 poly[5];
        poly[0] = v2(GADPP_REAL(0.0), GADPP_REAL(1.0));
        poly[1] = v2(GADPP_REAL(6.5), GADPP_REAL(1.2));
        poly[2] = v2(GADPP_REAL(7.0), GADPP_REAL(11.0));
        poly[3] = v2(GADPP_REAL(12.5), GADPP_REAL(11.5));
        poly[4] = v2(GADPP_REAL(15.5), GADPP_REAL(2.0));
        out_begin("field.polyline");
        out_int(gadpp_field_polyline_free(&f, poly, 5, GADPP_CELL_OBSTACLE));
        out_int(gadpp_field_polyline_free(&f, poly, 4, GADPP_CELL_OBSTACLE));
        out_int(gadpp_field_polyline_free(&f, poly, 2, GADPP_CELL_OBSTACLE));
        out_end();
#if defined(VEC_HAVE_BEZIER) && defined(VEC_HAVE_CURVE_FREE)
        {
            gadpp_curve c;
            c.ctrl = poly;
            c.n_ctrl = 5;
            c.degree = 4;
            out_begin("field.curve_free");
            out_int(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.05), GADPP_CELL_OBSTACLE));
            out_int(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.05), GADPP_CELL_STATIC));
            c.degree = 3;
            out_int(gadpp_field_curve_free(&f, &c, GADPP_REAL(0.05), GADPP_CELL_OBSTACLE));
            out_end();
        }
#else
        info("skipped field.curve_free (not in the library yet)");
#endif
    }

    /* Clearance map of the test field and of the base-station field. */
    need = gadpp_field_clearance_scratch_size(&f);
    info("field.clearance.scratch.60x40 %lu", (unsigned long)need);
    if (need > sizeof scratch_buf) {
        fail("clearance scratch too big for the vector buffer", (int)need);
        return;
    }
    for (i = 0; i < 3; i++) {
        static const uint8_t masks[] = { GADPP_CELL_OBSTACLE, GADPP_CELL_STATIC,
                                         GADPP_CELL_DYNAMIC };
        gadpp_real samples[8];
        int k;
        rc = gadpp_field_clearance(&f, masks[i], dist_buf, TF_W * TF_H, scratch_buf, need);
        snprintf(key, sizeof key, "field.clearance.mask%u", (unsigned)masks[i]);
        out_begin(key);
        out_int(rc);
        out_hex(hash_bytes(dist_buf, TF_W * TF_H * sizeof dist_buf[0]));
        out_end();
        for (k = 0; k < 8; k++)
            samples[k] = dist_buf[(k * 331 + 17) % (TF_W * TF_H)];
        snprintf(key, sizeof key, "field.clearance.mask%u.samples", (unsigned)masks[i]);
        out_reals(key, samples, 8);
    }
    out_begin("field.clearance.bad");
    out_int(gadpp_field_clearance(&f, GADPP_CELL_OBSTACLE, dist_buf, TF_W * TF_H - 1,
                                  scratch_buf, need));
    out_int(need > 0 ? gadpp_field_clearance(&f, GADPP_CELL_OBSTACLE, dist_buf, TF_W * TF_H,
                                             scratch_buf, need - 1)
                     : 0);
    out_end();

    /* Inflation by a robot radius, on a copy of the test field. */
    {
        static const gadpp_real radii[] = { 0.0, 0.3, 0.45, 1.0 };
        size_t k;
        for (k = 0; k < sizeof radii / sizeof radii[0]; k++) {
            gadpp_field_clear(&f, GADPP_CELL_INFLATED);
            rc = gadpp_field_inflate(&f, radii[k], GADPP_CELL_OBSTACLE, GADPP_CELL_INFLATED);
            snprintf(key, sizeof key, "field.inflate.r%lu", (unsigned long)k);
            out_begin(key);
            out_int(rc);
            out_hex(hash_bytes(tf_cells, sizeof tf_cells));
            out_end();
        }
        out_begin("field.inflate.bad");
        out_int(gadpp_field_inflate(&f, GADPP_REAL(-1.0), GADPP_CELL_OBSTACLE,
                                    GADPP_CELL_INFLATED));
        out_end();
        gadpp_field_clear(&f, GADPP_CELL_INFLATED);
    }

    /* Bad input to the rasteriser. */
    {
        gadpp_vec2 pts[3];
        gadpp_field g;
        pts[0] = v2(GADPP_REAL(0.0), GADPP_REAL(1.0));
        pts[1] = v2(GADPP_REAL(1.0), GADPP_REAL(1.0));
        out_begin("field.bad");
        out_int(gadpp_field_fill_polygon(&f, pts, 2, GADPP_CELL_STATIC));
        out_int(gadpp_field_fill_circle(&f, pts[0], GADPP_REAL(-0.5), GADPP_CELL_STATIC));
        out_int(gadpp_field_init(&g, tf_cells, sizeof tf_cells, 0, 4, TF_RES, pts[0]));
        out_int(gadpp_field_init(&g, tf_cells, sizeof tf_cells, 4, 4, GADPP_REAL(0.0), pts[0]));
        out_int(gadpp_field_init(&g, tf_cells, 15, 4, 4, TF_RES, pts[0]));
        out_end();
    }

    /* The base-station field. */
    rc = build_bs_field(&f);
    out_begin("field.bs100.cells");
    out_int(rc);
    out_hex(hash_bytes(bs_cells, sizeof bs_cells));
    out_end();
    if (rc != 0) {
        fail("build_bs_field", rc);
        return;
    }
    need = gadpp_field_clearance_scratch_size(&f);
    info("field.clearance.scratch.100x100 %lu", (unsigned long)need);
    if (need > sizeof scratch_buf) {
        fail("clearance scratch too big for the vector buffer", (int)need);
        return;
    }
    rc = gadpp_field_clearance(&f, GADPP_CELL_OBSTACLE, dist_buf, BS_W * BS_H, scratch_buf,
                               need);
    out_begin("field.bs100.clearance");
    out_int(rc);
    out_hex(hash_bytes(dist_buf, sizeof dist_buf));
    out_real(dist_buf[50 * BS_W + 50]);
    out_real(dist_buf[99 * BS_W + 0]);
    out_end();
}
#endif /* VEC_HAVE_FIELD */

/* ------------------------------------------------------------------ */
/* metrics                                                             */

#if defined(VEC_HAVE_METRICS) && defined(VEC_HAVE_FIELD) && defined(VEC_HAVE_BEZIER)
static void vec_metrics(void)
{
    gadpp_field f;
    gadpp_vec2 p[16];
    char key[64];
    int s, rc;
    rc = build_test_field(&f, 0);
    if (rc != 0) {
        fail("build_test_field", rc);
        return;
    }
    for (s = 0; s < 4; s++) {
        static const int shapes[][2] = { { 1, 1 }, { 1, 3 }, { 3, 3 }, { 1, 9 } };
        gadpp_curve c;
        int pieces = shapes[s][0], deg = shapes[s][1];
        random_points(p, pieces * deg + 1, 900u + (uint32_t)s);
        /* Move the points into the test field's frame. */
        {
            int i;
            for (i = 0; i < pieces * deg + 1; i++) {
                p[i].x = p[i].x * GADPP_REAL(1.5) - GADPP_REAL(0.5);
                p[i].y = p[i].y * GADPP_REAL(1.3) + GADPP_REAL(1.0);
            }
        }
        c.ctrl = p;
        c.n_ctrl = pieces * deg + 1;
        c.degree = deg;
        snprintf(key, sizeof key, "metrics.p%d.deg%d", pieces, deg);
        out_begin(key);
        out_real(gadpp_metric_length(&c));
        out_real(gadpp_metric_grid_length(&c, &f));
        out_real(gadpp_metric_smoothness(&c));
        out_real(gadpp_metric_max_curvature(&c));
        out_real(gadpp_metric_min_clearance(&c, &f, GADPP_CELL_OBSTACLE, GADPP_REAL(5.0)));
        out_real(gadpp_metric_min_clearance(&c, &f, GADPP_CELL_STATIC, GADPP_REAL(0.5)));
        out_real(gadpp_metric_polyline_length(p, pieces * deg + 1));
        out_end();
    }
}
#endif

/* ------------------------------------------------------------------ */
/* A*                                                                  */

#if defined(VEC_HAVE_ASTAR) && defined(VEC_HAVE_FIELD)
#define VEC_ASTAR_WS (BS_W * BS_H * 4 + BS_W * BS_H * 8 + 64)
static unsigned char astar_ws[VEC_ASTAR_WS];
static int32_t astar_path_buf[BS_W * BS_H];

static void out_astar(const char *name, gadpp_astar *a, int sx, int sy, int gx, int gy)
{
    gadpp_astar_stats st;
    int rc, n;
    memset(&st, 0, sizeof st);
    rc = gadpp_astar_search(a, sx, sy, gx, gy, &st);
    n = rc == 0 ? gadpp_astar_path(a, astar_path_buf, BS_W * BS_H) : rc;
    out_begin(name);
    out_int(rc);
    out_int(st.straight);
    out_int(st.diagonal);
    out_real(st.length);
    out_int(st.expanded);
    out_int(st.n_cells);
    out_int(n);
    out_hex(n > 0 ? hash_bytes(astar_path_buf, (size_t)n * sizeof astar_path_buf[0]) : 0u);
    out_end();
}

static void vec_astar(void)
{
    gadpp_field f;
    gadpp_astar a;
    size_t need;
    int rc;

    rc = build_test_field(&f, 0);
    if (rc != 0) {
        fail("build_test_field", rc);
        return;
    }
    need = gadpp_astar_workspace_size(TF_W, TF_H, 0);
    info("astar.workspace.60x40 %lu", (unsigned long)need);
    if (need == 0 || need > sizeof astar_ws) {
        fail("astar workspace larger than the vector buffer", -1);
        return;
    }
    rc = gadpp_astar_init(&a, &f, GADPP_CELL_OBSTACLE, 0, astar_ws, need);
    if (rc != 0) {
        fail("gadpp_astar_init", rc);
        return;
    }
    out_astar("astar.tf60x40.corner", &a, 1, 1, TF_W - 2, TF_H - 2);
    out_astar("astar.tf60x40.short", &a, 30, 20, 33, 24);
    out_astar("astar.tf60x40.same", &a, 5, 5, 5, 5);
    out_astar("astar.tf60x40.range", &a, -1, 0, 5, 5);
    out_astar("astar.tf60x40.blocked", &a, 14, 10, 5, 5);
    rc = gadpp_astar_init(&a, &f, GADPP_CELL_STATIC, 0, astar_ws, need);
    if (rc == 0)
        out_astar("astar.tf60x40.static", &a, 1, 1, TF_W - 2, TF_H - 2);
    /* A small open list: compaction, or a clean NOSPC. */
    rc = gadpp_astar_init(&a, &f, GADPP_CELL_OBSTACLE, 24, astar_ws, need);
    if (rc == 0)
        out_astar("astar.tf60x40.open24", &a, 1, 1, TF_W - 2, TF_H - 2);
    out_begin("astar.init.bad");
    out_int(gadpp_astar_init(&a, &f, 0, 0, astar_ws, need));
    out_int(gadpp_astar_init(&a, &f, GADPP_CELL_OBSTACLE, -1, astar_ws, need));
    out_int(gadpp_astar_init(&a, &f, GADPP_CELL_OBSTACLE, 0, astar_ws, need - 1));
    out_int((long)gadpp_astar_workspace_size(0, 5, 0));
    out_end();

    rc = build_bs_field(&f);
    if (rc != 0) {
        fail("build_bs_field", rc);
        return;
    }
    need = gadpp_astar_workspace_size(BS_W, BS_H, 0);
    info("astar.workspace.100x100 %lu", (unsigned long)need);
    if (need == 0 || need > sizeof astar_ws) {
        fail("astar workspace larger than the vector buffer", -1);
        return;
    }
    rc = gadpp_astar_init(&a, &f, GADPP_CELL_OBSTACLE, 0, astar_ws, need);
    if (rc != 0) {
        fail("gadpp_astar_init", rc);
        return;
    }
    out_astar("astar.bs100", &a, 5, 5, 94, 94);
    out_astar("astar.bs100.reverse", &a, 94, 94, 5, 5);
}
#endif

/* ------------------------------------------------------------------ */
/* The GA's operators and the validation of a structure                */

#ifdef VEC_HAVE_GA
#define VEC_GENES 64

static void out_chrom(const char *name, int rc, const gadpp_chrom *c)
{
    out_begin(name);
    out_int(rc);
    out_int(c->n);
    out_hex(hash_bytes(c->genes, (size_t)c->n * sizeof c->genes[0]));
    out_end();
}

static void vec_ga(void)
{
    static int32_t ga_buf[4][VEC_GENES];
    static int32_t small_buf[4];
    gadpp_chrom a, b, c1, c2, small;
    gadpp_rng r;
    gadpp_real fit[32];
    char key[64];
    int i, rc, counts[32];
    uint32_t h;

    a.genes = ga_buf[0];
    b.genes = ga_buf[1];
    c1.genes = ga_buf[2];
    c2.genes = ga_buf[3];
    a.cap = b.cap = c1.cap = c2.cap = VEC_GENES;
    a.n = b.n = c1.n = c2.n = 0;
    gadpp_rng_seed(&r, 99u);
    /* Random flips over a 2400-cell field, some crowded into its first 40
     * cells so that removals happen too; about 35 genes each, so that
     * children of a crossover fit. */
    h = 2166136261u;
    for (i = 0; i < 80; i++) {
        int32_t cell = (int32_t)gadpp_rng_below(&r, 2400u);
        int32_t v;
        rc = gadpp_chrom_flip(i % 2 ? &a : &b, cell % (i % 7 == 0 ? 40 : 2400));
        v = rc;
        fnv1a(&h, &v, sizeof v);
    }
    out_begin("ga.flip.returns");
    out_hex(h);
    out_end();
    out_chrom("ga.flip.a", 0, &a);
    out_chrom("ga.flip.b", 0, &b);
    for (i = 0; i < 4; i++) {
        static const int32_t cuts[] = { 0, 700, 1201, 2400 };
        rc = gadpp_chrom_crossover(&a, &b, cuts[i], &c1, &c2);
        snprintf(key, sizeof key, "ga.crossover.j%ld.child1", (long)cuts[i]);
        out_chrom(key, rc, &c1);
        snprintf(key, sizeof key, "ga.crossover.j%ld.child2", (long)cuts[i]);
        out_chrom(key, rc, &c2);
    }
    out_begin("ga.has_equal");
    out_int(a.n > 0 ? gadpp_chrom_has(&a, a.genes[a.n / 2]) : -1);
    out_int(gadpp_chrom_has(&a, -5));
    out_int(gadpp_chrom_copy(&c1, &a));
    out_int(gadpp_chrom_equal(&c1, &a));
    out_int(gadpp_chrom_equal(&c1, &b));
    out_end();
    /* Full children and a full chromosome. */
    small.genes = small_buf;
    small.cap = 4;
    small.n = 0;
    out_begin("ga.nospc");
    out_int(gadpp_chrom_copy(&small, &a));
    for (i = 0; i < 4; i++)
        gadpp_chrom_flip(&small, 10 * i);
    out_int(gadpp_chrom_flip(&small, 5));
    out_int(small.n);
    out_int(gadpp_chrom_flip(&small, -1));
    c1.cap = 2;
    out_int(gadpp_chrom_crossover(&a, &b, 1200, &c1, &c2));
    out_end();

    /* Roulette: draws and the histogram of 3200 spins. */
    for (i = 0; i < 32; i++)
        fit[i] = gadpp_rng_uniform(&r) * gadpp_rng_uniform(&r) / GADPP_REAL(37.0);
    gadpp_rng_seed(&r, 5u);
    out_begin("ga.roulette.draws");
    for (i = 0; i < 24; i++)
        out_int(gadpp_roulette(fit, 32, &r));
    out_end();
    for (i = 0; i < 32; i++)
        counts[i] = 0;
    for (i = 0; i < 3200; i++) {
        int k = gadpp_roulette(fit, 32, &r);
        if (k >= 0 && k < 32)
            counts[k]++;
    }
    out_begin("ga.roulette.histogram");
    for (i = 0; i < 32; i++)
        out_int(counts[i]);
    out_end();
    out_begin("ga.roulette.edge");
    for (i = 0; i < 32; i++)
        fit[i] = GADPP_REAL(0.0);
    out_int(gadpp_roulette(fit, 32, &r));
    out_int(gadpp_roulette(fit, 32, &r));
    fit[3] = GADPP_REAL(-1.0);
    fit[7] = GADPP_REAL(2.5);
    out_int(gadpp_roulette(fit, 32, &r));
    out_int(gadpp_roulette(fit, 0, &r));
    out_int(gadpp_roulette(fit, 1, &r));
    out_end();
}
#endif

#if defined(VEC_HAVE_VALIDATE) && defined(VEC_HAVE_FIELD) && defined(VEC_HAVE_BEZIER)
static void vec_validate(void)
{
    gadpp_planner_config cfg;
    gadpp_field f;
    gadpp_vec2 p[12];
    int rc, s;
    rc = build_test_field(&f, 0);
    if (rc != 0) {
        fail("build_test_field", rc);
        return;
    }
    for (s = 0; s < 2; s++) {
        gadpp_curve c;
        int k, n = 10;
        gadpp_planner_default_config(&cfg, s ? GADPP_MODE_PAPER : GADPP_MODE_DEFAULT);
        out_begin(s ? "validate.paper" : "validate.default");
        for (k = 0; k < 12; k++) {
            random_points(p, n, 4000u + (uint32_t)k);
            {
                int i;
                for (i = 0; i < n; i++) {
                    p[i].x = p[i].x * GADPP_REAL(1.7) - GADPP_REAL(1.0);
                    p[i].y = p[i].y * GADPP_REAL(1.4) + GADPP_REAL(0.8);
                }
            }
            c.ctrl = p;
            c.n_ctrl = k < 6 ? n : 4;
            c.degree = c.n_ctrl - 1;
            out_int(gadpp_plan_validate(&cfg, &f, &c, p, c.n_ctrl));
        }
        /* A short straight piece in free space: valid; then too close. */
        p[0] = v2(GADPP_REAL(0.0), GADPP_REAL(11.0));
        p[1] = v2(GADPP_REAL(2.0), GADPP_REAL(11.2));
        p[2] = v2(GADPP_REAL(4.0), GADPP_REAL(11.0));
        c.ctrl = p;
        c.n_ctrl = 3;
        c.degree = 2;
        out_int(gadpp_plan_validate(&cfg, &f, &c, p, 3));
        p[1] = v2(GADPP_REAL(0.1), GADPP_REAL(11.0));
        out_int(gadpp_plan_validate(&cfg, &f, &c, p, 3));
        cfg.max_curvature = GADPP_REAL(0.01);
        p[1] = v2(GADPP_REAL(2.0), GADPP_REAL(12.0));
        out_int(gadpp_plan_validate(&cfg, &f, &c, p, 3));
        out_end();
    }
}
#endif

/* ------------------------------------------------------------------ */
/* planner                                                             */

#if defined(VEC_HAVE_PLANNER) && defined(VEC_HAVE_FIELD) && defined(VEC_HAVE_BEZIER)
/* Big enough for the 100 x 100 field at P = 32 with room to spare; the
 * size actually needed is printed and checked. */
#define VEC_WORKSPACE_MAX (1024u * 1024u)
static unsigned char workspace[VEC_WORKSPACE_MAX];
static gadpp_plan_result plan_out;
static gadpp_plan_result plan_prev;

static void out_plan(const char *name, int rc, const gadpp_plan_result *r)
{
    char key[96];
    out_begin(name);
    out_int(rc);
    out_int(r->n_ctrl);
    out_int(r->degree);
    out_real(r->length);
    out_real(r->fitness);
    out_int(r->generations);
    out_int(r->evaluations);
    out_int(r->valid);
    out_end();
    snprintf(key, sizeof key, "%s.ctrl", name);
    if (r->n_ctrl > 0 && r->n_ctrl <= GADPP_PLAN_MAX_CTRL)
        out_vecs(key, r->ctrl, r->n_ctrl);
}

static void out_config(const char *name, const gadpp_planner_config *c)
{
    out_begin(name);
    out_int(c->mode);
    out_int(c->population);
    out_int(c->generations);
    out_real(c->crossover);
    out_real(c->mutation);
    out_real(c->min_spacing);
    out_u32(c->seed);
    out_real(c->robot_radius);
    out_real(c->max_curvature);
    out_int(c->max_control_points);
    out_int(c->max_evaluations);
    out_int(c->stall_generations);
    out_int(c->obstacle_mask);
    out_int(c->open_list_max);
    out_int(c->piece_cache);
    out_end();
}

/* Runs one plan (pose == NULL) or replan (from *pose, warm-started from
 * prev), measured when the machine can measure, and prints the result. */
static int run_plan_from(const char *name, const gadpp_planner_config *cfg, const gadpp_field *f,
                         gadpp_vec2 start, const gadpp_pose *pose, gadpp_vec2 goal,
                         const gadpp_plan_result *prev, int measure)
{
    size_t need = gadpp_planner_workspace_size(cfg, f->width, f->height);
    unsigned long stack_call = 0, stack_total = 0, insns = 0;
    int rc;
    info("%s.workspace %lu", name, (unsigned long)need);
    /* What the caller holds besides: the field's cells and the result. */
    info("%s.inputs %lu", name,
         (unsigned long)f->width * (unsigned long)f->height + (unsigned long)sizeof plan_out);
    if (need == 0 || need > sizeof workspace) {
        fail("workspace size is 0 or larger than the vector buffer", -1);
        return -1;
    }
    memset(&plan_out, 0, sizeof plan_out);
    if (measure && vec_measure_available())
        vec_measure_begin();
    if (pose)
        rc = gadpp_replan(cfg, f, *pose, goal, prev, workspace, need, &plan_out);
    else
        rc = gadpp_plan(cfg, f, start, goal, workspace, need, &plan_out);
    if (measure && vec_measure_available()) {
        if (vec_measure_end(&stack_call, &stack_total, &insns) != 0)
            fail("stack region exhausted during the plan (raise __stack_size)", -1);
        info("target-only %s.%s.stack_call %lu", vec_measure_target(), name, stack_call);
        info("target-only %s.%s.stack_total %lu", vec_measure_target(), name, stack_total);
        info("target-only %s.%s.ram %lu (workspace %lu + stack %lu)", vec_measure_target(), name,
             (unsigned long)need + stack_total, (unsigned long)need, stack_total);
        info("target-only %s.%s.insns %lu", vec_measure_target(), name, insns);
    }
    out_plan(name, rc, &plan_out);
    return rc;
}

static int run_plan(const char *name, const gadpp_planner_config *cfg, const gadpp_field *f,
                    gadpp_vec2 start, gadpp_vec2 goal, int measure)
{
    return run_plan_from(name, cfg, f, start, NULL, goal, NULL, measure);
}

/* The compass heading (a multiple of pi/4) nearest to direction d: the
 * exact angle would need atan2, whose last bits differ between C
 * libraries, and the vectors must be the same input on both machines. */
static gadpp_real compass_heading(gadpp_vec2 d)
{
    /* tan(pi/8) = 0.41421356: beyond it the other axis counts. */
    const gadpp_real t = GADPP_REAL(0.41421356);
    gadpp_real ax = d.x < 0 ? -d.x : d.x, ay = d.y < 0 ? -d.y : d.y;
    int k;
    if (ay <= t * ax)
        k = d.x >= 0 ? 0 : 4;
    else if (ax <= t * ay)
        k = d.y >= 0 ? 2 : 6;
    else if (d.x >= 0)
        k = d.y >= 0 ? 1 : 7;
    else
        k = d.y >= 0 ? 3 : 5;
    return (gadpp_real)k * (GADPP_PI / GADPP_REAL(4.0));
}

static void vec_planner(void)
{
    gadpp_planner_config cfg;
    gadpp_field f;
    int rc, mode;

    gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
    out_config("planner.config.default", &cfg);
    gadpp_planner_default_config(&cfg, GADPP_MODE_PAPER);
    out_config("planner.config.paper", &cfg);
    {
        gadpp_planner_config bad;
        out_begin("planner.config.check");
        gadpp_planner_default_config(&bad, GADPP_MODE_DEFAULT);
        out_int(gadpp_planner_check_config(&bad));
        bad.population = -3;
        out_int(gadpp_planner_check_config(&bad));
        gadpp_planner_default_config(&bad, GADPP_MODE_DEFAULT);
        bad.crossover = GADPP_REAL(1.5);
        out_int(gadpp_planner_check_config(&bad));
        gadpp_planner_default_config(&bad, GADPP_MODE_DEFAULT);
        bad.mutation = GADPP_REAL(-0.1);
        out_int(gadpp_planner_check_config(&bad));
        gadpp_planner_default_config(&bad, GADPP_MODE_DEFAULT);
        bad.max_control_points = GADPP_PLAN_MAX_CTRL + 1;
        out_int(gadpp_planner_check_config(&bad));
        out_int((long)gadpp_planner_workspace_size(&bad, 10, 10));
        out_end();
    }

    /* Both modes on the fixed 60 x 40 field, two seeds each. */
    rc = build_test_field(&f, 0);
    if (rc != 0) {
        fail("build_test_field", rc);
        return;
    }
    for (mode = 0; mode < 2; mode++) {
        static const uint32_t seeds[] = { 1u, 2024u };
        gadpp_vec2 start = v2(GADPP_REAL(-0.9), GADPP_REAL(1.5));
        gadpp_vec2 goal = v2(GADPP_REAL(15.6), GADPP_REAL(11.7));
        char name[64];
        size_t s;
        for (s = 0; s < 2; s++) {
            gadpp_planner_default_config(&cfg, mode ? GADPP_MODE_PAPER : GADPP_MODE_DEFAULT);
            cfg.seed = seeds[s];
            snprintf(name, sizeof name, "plan.tf60x40.%s.seed%lu", mode ? "paper" : "default",
                     (unsigned long)seeds[s]);
            run_plan(name, &cfg, &f, start, goal, 0);
        }
    }
    /* Errors: start inside the triangle, goal outside the field, a
     * workspace one byte short. */
    {
        size_t need;
        gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
        need = gadpp_planner_workspace_size(&cfg, f.width, f.height);
        out_begin("plan.tf60x40.errors");
        out_int(gadpp_plan(&cfg, &f, v2(GADPP_REAL(3.8), GADPP_REAL(3.6)),
                           v2(GADPP_REAL(15.6), GADPP_REAL(11.7)), workspace, need, &plan_out));
        out_int(gadpp_plan(&cfg, &f, v2(GADPP_REAL(0.0), GADPP_REAL(1.5)),
                           v2(GADPP_REAL(40.0), GADPP_REAL(11.7)), workspace, need, &plan_out));
        out_int(gadpp_plan(&cfg, &f, v2(GADPP_REAL(0.0), GADPP_REAL(1.5)),
                           v2(GADPP_REAL(15.6), GADPP_REAL(11.7)), workspace, need - 1,
                           &plan_out));
        out_end();
    }

    /* The base-station case: 100 m x 100 m at 1 m cells, P = 32, default
     * mode, measured on the target; then a replan from part-way along,
     * warm-started, as the base station does after an alert. */
    rc = build_bs_field(&f);
    if (rc != 0) {
        fail("build_bs_field", rc);
        return;
    }
    gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
    cfg.population = 32;
    cfg.seed = 7u;
    rc = run_plan("plan.bs100.default.p32", &cfg, &f, v2(GADPP_REAL(5.5), GADPP_REAL(5.5)),
                  v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), 1);
    if (rc != 0 && rc != GADPP_ERR_NOPATH)
        fail("plan.bs100.default.p32", rc);
    plan_prev = plan_out;
    if (rc == 0) {
        /* The robot is 40% along the path, pointing where the path points
         * (to the nearest compass heading), when an alert reports a new
         * obstacle on the path ahead, at 70%. */
        gadpp_curve c = gadpp_plan_curve(&plan_prev);
        gadpp_real pieces = (gadpp_real)gadpp_curve_pieces(&c);
        gadpp_vec2 here = gadpp_curve_eval(&c, pieces * GADPP_REAL(0.4));
        gadpp_vec2 ahead = gadpp_curve_eval(&c, pieces * GADPP_REAL(0.4) + GADPP_REAL(0.05));
        gadpp_vec2 blocked = gadpp_curve_eval(&c, pieces * GADPP_REAL(0.7));
        gadpp_pose pose;
        pose.p = here;
        pose.heading = compass_heading(v2(ahead.x - here.x, ahead.y - here.y));
        out_begin("replan.bs100.pose");
        out_vec(pose.p);
        out_real(pose.heading);
        out_vec(blocked);
        out_end();
        rc = gadpp_field_fill_circle(&f, blocked, GADPP_REAL(2.5), GADPP_CELL_DYNAMIC);
        if (rc < 0)
            fail("fill_circle for the replan", rc);
        rc = run_plan_from("replan.bs100.default.p32", &cfg, &f, pose.p, &pose,
                           v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), &plan_prev, 1);
        if (rc != 0 && rc != GADPP_ERR_NOPATH)
            fail("replan.bs100.default.p32", rc);
        /* The same without the warm start. */
        run_plan_from("replan.bs100.default.p32.cold", &cfg, &f, pose.p, &pose,
                      v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), NULL, 0);
    }

    /* The paper's mode on the same field, and on the open field (round
     * obstacles only) where one Bezier curve can pass. */
    gadpp_planner_default_config(&cfg, GADPP_MODE_PAPER);
    cfg.population = 32;
    cfg.seed = 7u;
    rc = build_bs_field(&f);
    if (rc == 0)
        run_plan("plan.bs100.paper.p32", &cfg, &f, v2(GADPP_REAL(5.5), GADPP_REAL(5.5)),
                 v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), 1);
    rc = build_bs_field_walls(&f, 0);
    if (rc == 0) {
        run_plan("plan.open100.paper.p32", &cfg, &f, v2(GADPP_REAL(5.5), GADPP_REAL(5.5)),
                 v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), 1);
        gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
        cfg.population = 32;
        cfg.seed = 7u;
        run_plan("plan.open100.default.p32", &cfg, &f, v2(GADPP_REAL(5.5), GADPP_REAL(5.5)),
                 v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), 1);
    }
}
#endif

/* ------------------------------------------------------------------ */

int main(void)
{
    char hex[16];
    info("vectors on %s, sizeof(gadpp_real)=%u sizeof(void*)=%u sizeof(long)=%u",
         vec_measure_target(), (unsigned)sizeof(gadpp_real), (unsigned)sizeof(void *),
         (unsigned)sizeof(long));
    /* Used only by sections that may be skipped while the core is written. */
    (void)collect_sink;
    (void)scratch_buf;
    (void)dist_buf;
    (void)tf_cells;
    (void)bs_cells;
    (void)random_points;

    /* Compared like any result: a machine that evaluates float in wider
     * registers would round differently (see the top of this file). */
    out_begin("c.flt_eval_method");
    out_int(FLT_EVAL_METHOD);
    out_int(FLT_MANT_DIG);
    out_end();

    vec_rng();
#ifdef VEC_HAVE_BEZIER
    vec_bezier();
#else
    info("skipped bezier (not in the library yet)");
#endif
#ifdef VEC_HAVE_FIELD
    vec_field();
#else
    info("skipped field (not in the library yet)");
#endif
#if defined(VEC_HAVE_METRICS) && defined(VEC_HAVE_FIELD) && defined(VEC_HAVE_BEZIER)
    vec_metrics();
#else
    info("skipped metrics (needs metrics, field, bezier)");
#endif
#if defined(VEC_HAVE_ASTAR) && defined(VEC_HAVE_FIELD)
    vec_astar();
#else
    info("skipped astar (needs astar, field)");
#endif
#ifdef VEC_HAVE_GA
    vec_ga();
#else
    info("skipped ga (chromosome operators, roulette)");
#endif
#if defined(VEC_HAVE_VALIDATE) && defined(VEC_HAVE_FIELD) && defined(VEC_HAVE_BEZIER)
    vec_validate();
#else
    info("skipped validate (needs gadpp_plan_validate, field, bezier)");
#endif
#if defined(VEC_HAVE_PLANNER) && defined(VEC_HAVE_FIELD) && defined(VEC_HAVE_BEZIER)
    vec_planner();
#else
    info("skipped planner (needs planner, field, bezier)");
#endif

    snprintf(hex, sizeof hex, "%08lx", (unsigned long)out_hash);
    info("lines compared %ld, failures %d", lines_compared + 1, failures);
    out_begin("fnv1a");
    out_append(" %s", hex);
    out_end();
    return failures ? 1 : 0;
}
