/*
 * test_astar.c - grid A*: optimal lengths against a brute-force Dijkstra in
 * double on random grids, hand-computed lengths, corner cutting, and every
 * error path.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gadpp/astar.h>
#include <gadpp/error.h>
#include <gadpp/field.h>
#include <gadpp/rng.h>

#define MAXW 64

typedef struct grid {
    gadpp_field f;
    uint8_t cells[MAXW * MAXW];
    void *ws;
    size_t ws_len;
    gadpp_astar a;
} grid;

static void grid_make(grid *g, int w, int h, int open_max)
{
    gadpp_vec2 o = { 0, 0 };
    memset(g->cells, 0, sizeof g->cells);
    assert_int_equal(gadpp_field_init(&g->f, g->cells, sizeof g->cells, w, h, 1.0f, o), 0);
    g->ws_len = gadpp_astar_workspace_size(w, h, open_max);
    assert_true(g->ws_len > 0);
    g->ws = malloc(g->ws_len);
    assert_non_null(g->ws);
    assert_int_equal(gadpp_astar_init(&g->a, &g->f, GADPP_CELL_OBSTACLE, open_max, g->ws, g->ws_len), 0);
}

static void grid_free(grid *g) { free(g->ws); }

static void block(grid *g, int x, int y) { assert_int_equal(gadpp_field_set(&g->f, x, y, GADPP_CELL_STATIC), 0); }

/* Reference: Dijkstra in double with an O(N^2) scan, the same move rules. */
static double dijkstra(const grid *g, int sx, int sy, int gx, int gy)
{
    static const int dx[8] = { 1, 0, -1, 0, 1, -1, -1, 1 };
    static const int dy[8] = { 0, 1, 0, -1, 1, 1, -1, -1 };
    int w = g->f.width, h = g->f.height, n = w * h, i, d;
    double *dist = malloc(sizeof(double) * (size_t)n);
    char *done = calloc((size_t)n, 1);
    double res;
    assert_non_null(dist);
    assert_non_null(done);
    for (i = 0; i < n; i++)
        dist[i] = INFINITY;
    dist[sy * w + sx] = 0;
    for (;;) {
        int best = -1, cx, cy;
        for (i = 0; i < n; i++)
            if (!done[i] && dist[i] < INFINITY && (best < 0 || dist[i] < dist[best]))
                best = i;
        if (best < 0)
            break;
        done[best] = 1;
        cx = best % w;
        cy = best / w;
        for (d = 0; d < 8; d++) {
            int nx = cx + dx[d], ny = cy + dy[d];
            double c = d >= 4 ? sqrt(2.0) : 1.0;
            if (gadpp_field_get(&g->f, nx, ny) & GADPP_CELL_OBSTACLE)
                continue;
            if (d >= 4 && ((gadpp_field_get(&g->f, cx + dx[d], cy) & GADPP_CELL_OBSTACLE)
                           || (gadpp_field_get(&g->f, cx, cy + dy[d]) & GADPP_CELL_OBSTACLE)))
                continue;
            if (dist[best] + c < dist[ny * w + nx])
                dist[ny * w + nx] = dist[best] + c;
        }
    }
    res = dist[gy * w + gx];
    free(dist);
    free(done);
    return res;
}

/* Checks that a returned path is connected, legal and as long as claimed. */
static void check_path(const grid *g, const gadpp_astar_stats *st, int sx, int sy, int gx, int gy)
{
    int32_t path[MAXW * MAXW];
    int n = gadpp_astar_path(&g->a, path, MAXW * MAXW), i, w = g->f.width;
    long s = 0, dg = 0;
    assert_int_equal(n, st->n_cells);
    assert_int_equal(path[0], sy * w + sx);
    assert_int_equal(path[n - 1], gy * w + gx);
    for (i = 1; i < n; i++) {
        int ax = path[i - 1] % w, ay = path[i - 1] / w, bx = path[i] % w, by = path[i] / w;
        int ddx = abs(bx - ax), ddy = abs(by - ay);
        assert_true(ddx <= 1 && ddy <= 1 && ddx + ddy >= 1);
        assert_false(gadpp_field_get(&g->f, bx, by) & GADPP_CELL_OBSTACLE);
        if (ddx && ddy) {
            dg++;
            assert_false(gadpp_field_get(&g->f, bx, ay) & GADPP_CELL_OBSTACLE);
            assert_false(gadpp_field_get(&g->f, ax, by) & GADPP_CELL_OBSTACLE);
        } else {
            s++;
        }
    }
    assert_int_equal(s, st->straight);
    assert_int_equal(dg, st->diagonal);
}

static void test_random_grids_match_dijkstra(void **state)
{
    gadpp_rng rng;
    int trial, solved = 0, unsolved = 0;
    (void)state;
    gadpp_rng_seed(&rng, 7);
    for (trial = 0; trial < 60; trial++) {
        grid g;
        int w = 5 + (int)gadpp_rng_below(&rng, 36), h = 1 + (int)gadpp_rng_below(&rng, 40);
        int open_max = (trial % 3 == 0) ? 8 : 0; /* small heaps exercise compaction */
        float density = 0.1f + 0.35f * gadpp_rng_uniform(&rng);
        int x, y, sx, sy, gx, gy, rc;
        double ref;
        gadpp_astar_stats st;
        grid_make(&g, w, h, open_max);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++)
                if (gadpp_rng_uniform(&rng) < density)
                    block(&g, x, y);
        sx = (int)gadpp_rng_below(&rng, (uint32_t)w);
        sy = (int)gadpp_rng_below(&rng, (uint32_t)h);
        gx = (int)gadpp_rng_below(&rng, (uint32_t)w);
        gy = (int)gadpp_rng_below(&rng, (uint32_t)h);
        g.cells[sy * w + sx] = 0;
        g.cells[gy * w + gx] = 0;
        ref = dijkstra(&g, sx, sy, gx, gy);
        rc = gadpp_astar_search(&g.a, sx, sy, gx, gy, &st);
        if (rc == GADPP_ERR_NOSPC && open_max) {
            grid_free(&g);
            continue; /* allowed for a tiny open list; the full one must work */
        }
        if (isinf(ref)) {
            assert_int_equal(rc, GADPP_ERR_NOPATH);
            unsolved++;
        } else {
            assert_int_equal(rc, 0);
            assert_true(fabs((double)st.length - ref) <= 1e-5 * (ref + 1.0));
            check_path(&g, &st, sx, sy, gx, gy);
            solved++;
        }
        grid_free(&g);
    }
    assert_true(solved >= 20);
    assert_true(unsolved >= 1);
}

static void test_known_lengths(void **state)
{
    grid g;
    gadpp_astar_stats st;
    int y;
    (void)state;
    grid_make(&g, 20, 10, 0);
    /* Open field: 19 straight steps, then 9 diagonal + 10 straight. */
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 19, 0, &st), 0);
    assert_int_equal(st.straight, 19);
    assert_int_equal(st.diagonal, 0);
    assert_float_equal(st.length, 19.0f, 1e-5f);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 19, 9, &st), 0);
    assert_int_equal(st.diagonal, 9);
    assert_int_equal(st.straight, 10);
    assert_float_equal(st.length, 10.0f + 9.0f * sqrtf(2.0f), 1e-4f);
    /* Start equals goal: one cell, zero length. */
    assert_int_equal(gadpp_astar_search(&g.a, 3, 3, 3, 3, &st), 0);
    assert_int_equal(st.n_cells, 1);
    assert_float_equal(st.length, 0.0f, 0.0f);
    /* A wall at x = 10 with a gap at the top row y = 9: from (5,0) to (15,0)
     * the path climbs through the gap. Without corner cutting (10,9) can be
     * entered only straight from (9,9), so: (5,0) -> (9,9) is 4 diagonal +
     * 5 straight, (9,9) -> (11,9) 2 straight, (11,9) -> (15,0) 4 + 5 again. */
    for (y = 0; y < 9; y++)
        block(&g, 10, y);
    assert_int_equal(gadpp_astar_search(&g.a, 5, 0, 15, 0, &st), 0);
    assert_int_equal(st.diagonal, 8);
    assert_int_equal(st.straight, 12);
    assert_true(fabs((double)st.length - dijkstra(&g, 5, 0, 15, 0)) < 1e-5);
    grid_free(&g);
}

/* A long serpentine corridor: 1e-3 relative accuracy on a path of thousands
 * of steps, where a float sum of step costs would drift. */
static void test_long_path_accuracy(void **state)
{
    grid g;
    gadpp_astar_stats st;
    int x, y;
    (void)state;
    grid_make(&g, 64, 64, 0);
    for (x = 1; x < 64; x += 2)
        for (y = 0; y < 64; y++)
            if (!((x / 2) % 2 == 0 ? y == 63 : y == 0))
                block(&g, x, y);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 62, 0, &st), 0);
    {
        double ref = dijkstra(&g, 0, 0, 62, 0);
        assert_true(ref > 2000.0);
        assert_true(fabs((double)st.length - ref) <= 1e-6 * ref);
    }
    grid_free(&g);
}

static void test_no_corner_cutting(void **state)
{
    grid g;
    gadpp_astar_stats st;
    (void)state;
    grid_make(&g, 3, 3, 0);
    /* Two diagonal blocks: (0,0) -> (1,1) would squeeze between (1,0) and (0,1). */
    block(&g, 1, 0);
    block(&g, 0, 1);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 1, 1, &st), GADPP_ERR_NOPATH);
    grid_free(&g);
    /* One block next to the diagonal: the step needs both orthogonals free. */
    grid_make(&g, 2, 2, 0);
    block(&g, 1, 0);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 1, 1, &st), 0);
    assert_int_equal(st.diagonal, 0);
    assert_int_equal(st.straight, 2);
    grid_free(&g);
}

static void test_unreachable_and_errors(void **state)
{
    grid g;
    gadpp_astar_stats st;
    int32_t path[4];
    int y;
    (void)state;
    grid_make(&g, 10, 10, 0);
    for (y = 0; y < 10; y++)
        block(&g, 5, y);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 9, 9, &st), GADPP_ERR_NOPATH);
    assert_int_equal(gadpp_astar_path(&g.a, path, 4), GADPP_ERR_NOPATH);
    assert_int_equal(gadpp_astar_search(&g.a, 5, 0, 9, 9, &st), GADPP_ERR_BLOCKED);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 5, 5, &st), GADPP_ERR_BLOCKED);
    assert_int_equal(gadpp_astar_search(&g.a, -1, 0, 4, 4, &st), GADPP_ERR_RANGE);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 4, 10, &st), GADPP_ERR_RANGE);
    /* A path that does not fit the caller's buffer. */
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 4, 9, &st), 0);
    assert_int_equal(gadpp_astar_path(&g.a, path, 4), GADPP_ERR_NOSPC);
    assert_int_equal(gadpp_astar_parent(&g.a, -3), -1);
    assert_int_equal(gadpp_astar_parent(&g.a, 0), -1);
    /* Init errors. */
    {
        gadpp_astar a;
        char small[16];
        assert_int_equal(gadpp_astar_init(&a, &g.f, 0, 0, g.ws, g.ws_len), GADPP_ERR_INVAL);
        assert_int_equal(gadpp_astar_init(&a, NULL, 1, 0, g.ws, g.ws_len), GADPP_ERR_INVAL);
        assert_int_equal(gadpp_astar_init(&a, &g.f, 1, -1, g.ws, g.ws_len), GADPP_ERR_INVAL);
        assert_int_equal(gadpp_astar_init(&a, &g.f, 1, 0, small, sizeof small), GADPP_ERR_NOSPC);
        assert_int_equal(gadpp_astar_workspace_size(0, 5, 0), 0);
        assert_int_equal(gadpp_astar_workspace_size(5, 5, -1), 0);
    }
    grid_free(&g);
}

/* An open list of one entry cannot hold a frontier: NOSPC, never a wrong answer. */
static void test_open_list_too_small(void **state)
{
    grid g;
    gadpp_astar_stats st;
    (void)state;
    grid_make(&g, 10, 10, 1);
    assert_int_equal(gadpp_astar_search(&g.a, 0, 0, 9, 9, &st), GADPP_ERR_NOSPC);
    grid_free(&g);
}

/* ---- MovingAI benchmarks (maps/movingai): the published optimal lengths ---- */

static uint8_t mai_cells[512 * 512];

/* Reads a MovingAI .map: '.', 'G' and 'S' are passable, everything else
 * blocks. Row y of the file is grid row iy = y, as the field allows. */
static int load_movingai(const char *path, gadpp_field *f)
{
    FILE *fp = fopen(path, "r");
    char line[1024];
    int w = 0, h = 0, y = 0, x;
    gadpp_vec2 o = { 0, 0 };
    if (!fp)
        return -1;
    while (fgets(line, sizeof line, fp)) {
        if (sscanf(line, "height %d", &h) == 1 || sscanf(line, "width %d", &w) == 1)
            continue;
        if (strncmp(line, "map", 3) == 0)
            break;
    }
    if (w <= 0 || h <= 0 || w * h > 512 * 512
        || gadpp_field_init(f, mai_cells, sizeof mai_cells, w, h, 1.0f, o) != 0) {
        fclose(fp);
        return -1;
    }
    while (y < h && fgets(line, sizeof line, fp)) {
        for (x = 0; x < w; x++)
            if (line[x] != '.' && line[x] != 'G' && line[x] != 'S')
                gadpp_field_set(f, x, y, GADPP_CELL_STATIC);
        y++;
    }
    fclose(fp);
    return y == h ? 0 : -1;
}

/* Checks `count` problems of the scenario file, the longest `count` / 2 and
 * every `stride`-th of the rest, against the optimal lengths it lists. */
static void check_scen(const char *map, int count, int stride)
{
    char path[512], line[512];
    gadpp_field f;
    void *ws;
    size_t ws_len;
    gadpp_astar a;
    FILE *fp;
    int n = 0, rows = 0, longest = 0, k;
    static int sx[16384], sy[16384], gx[16384], gy[16384];
    static double opt[16384];
    snprintf(path, sizeof path, "%s/maps/movingai/%s", GADPP_SRC_ROOT, map);
    assert_int_equal(load_movingai(path, &f), 0);
    ws_len = gadpp_astar_workspace_size(f.width, f.height, 0);
    ws = malloc(ws_len);
    assert_non_null(ws);
    assert_int_equal(gadpp_astar_init(&a, &f, GADPP_CELL_OBSTACLE, 0, ws, ws_len), 0);
    snprintf(path, sizeof path, "%s/maps/movingai/%s.scen", GADPP_SRC_ROOT, map);
    fp = fopen(path, "r");
    assert_non_null(fp);
    while (fgets(line, sizeof line, fp) && rows < 16384) {
        int b, mw, mh;
        char name[256];
        if (sscanf(line, "%d %255s %d %d %d %d %d %d %lf", &b, name, &mw, &mh, &sx[rows], &sy[rows],
                   &gx[rows], &gy[rows], &opt[rows]) == 9)
            rows++;
    }
    fclose(fp);
    assert_true(rows > 10);
    for (k = 0; k < rows; k++)
        if (opt[k] > opt[longest])
            longest = k;
    for (k = rows - 1; k >= 0 && n < count; k -= (n < count / 2 ? 1 : stride)) {
        gadpp_astar_stats st;
        double rel;
        assert_int_equal(gadpp_astar_search(&a, sx[k], sy[k], gx[k], gy[k], &st), 0);
        rel = fabs((double)st.length - opt[k]) / opt[k];
        assert_true(rel <= 1e-4);
        n++;
    }
    {
        gadpp_astar_stats st;
        assert_int_equal(gadpp_astar_search(&a, sx[longest], sy[longest], gx[longest], gy[longest], &st), 0);
        printf("    %s: longest %.3f (MovingAI %.5f), %ld expansions\n", map, (double)st.length,
               opt[longest], st.expanded);
        assert_true(fabs((double)st.length - opt[longest]) <= 1e-4 * opt[longest]);
    }
    free(ws);
}

static void test_movingai_lengths(void **state)
{
    (void)state;
    check_scen("arena.map", 40, 3);
    check_scen("den011d.map", 16, 17);
    check_scen("random512-10-0.map", 8, 97);
    check_scen("maze512-4-0.map", 6, 311);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_grids_match_dijkstra),
        cmocka_unit_test(test_known_lengths),
        cmocka_unit_test(test_long_path_accuracy),
        cmocka_unit_test(test_no_corner_cutting),
        cmocka_unit_test(test_unreachable_and_errors),
        cmocka_unit_test(test_open_list_too_small),
        cmocka_unit_test(test_movingai_lengths),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
