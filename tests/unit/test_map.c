/* test_map.c - the host map loaders, the native writer and rasterisation. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

#include <gadpp_host/map.h>

#define DATA GADPP_TEST_DATA "/maps/"

static char err[512];

/* Parses a native map from a string; returns the loader's result. */
static int native(const char *text, gadpp_map *m)
{
    err[0] = '\0';
    return gadpp_map_parse("t.map", text, strlen(text), GADPP_MAP_NATIVE, m, err, sizeof err);
}

/* The failure must leave nothing behind and name the file, line and reason. */
static void expect_native_error(const char *text, const char *where, const char *reason)
{
    gadpp_map m;
    assert_int_equal(native(text, &m), -1);
    assert_int_equal(m.n_polygons, 0);
    assert_null(m.polygons);
    assert_null(m.grid);
    if (!strstr(err, where) || !strstr(err, reason))
        fail_msg("error \"%s\" lacks \"%s\" or \"%s\"", err, where, reason);
}

static void test_native_valid_file(void **state)
{
    gadpp_map m;
    (void)state;
    assert_int_equal(gadpp_map_load(DATA "valid.map", &m, err, sizeof err), 0);
    assert_string_equal(m.name, "valid");
    assert_int_equal(m.format, GADPP_MAP_NATIVE);
    assert_true(m.width == 10 && m.height == 8 && m.resolution == 0.5);
    assert_true(m.has_start && m.has_goal);
    assert_true(m.start.x == 1 && m.goal.y == 7);
    assert_int_equal(m.n_polygons, 2);
    assert_int_equal(m.polygons[0].n, 4);   /* the rect */
    assert_true(m.polygons[0].pts[2].x == 5 && m.polygons[0].pts[2].y == 5);
    assert_int_equal(m.polygons[1].n, 3);
    assert_int_equal(m.n_circles, 1);
    assert_true(m.circles[0].r == 0.8);
    assert_int_equal(m.y_down, 0);
    gadpp_map_free(&m);
    assert_null(m.polygons);
    gadpp_map_free(NULL);
}

static void test_native_defaults_and_comments(void **state)
{
    gadpp_map m;
    (void)state;
    assert_int_equal(native("# leading comment\n\r\ngadpp-map 1 # trailing\r\nname a\nsize 3 4\n", &m), 0);
    assert_true(m.resolution == 0.1);
    assert_true(m.origin_x == 0 && m.origin_y == 0);
    assert_false(m.has_start);
    assert_int_equal(m.n_polygons + m.n_circles, 0);
    gadpp_map_free(&m);
}

static void test_native_errors(void **state)
{
    (void)state;
    expect_native_error("", "t.map:1:", "empty file");
    expect_native_error("gadpp-map 2\n", "t.map:1:", "version");
    expect_native_error("name x\n", "t.map:1:", "gadpp-map 1");
    expect_native_error("gadpp-map 1\nsize 3 4\n", "t.map:2:", "missing `name`");
    expect_native_error("gadpp-map 1\nname a\n", "t.map:2:", "missing `size");
    expect_native_error("gadpp-map 1\nname a\nsize -3 4\n", "t.map:3:", "must be in (0,");
    expect_native_error("gadpp-map 1\nname a\nsize 0 4\n", "t.map:3:", "must be in (0,");
    expect_native_error("gadpp-map 1\nname a\nsize 3 nan\n", "t.map:3:", "not finite");
    expect_native_error("gadpp-map 1\nname a\nsize 3 inf\n", "t.map:3:", "not finite");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4x\n", "t.map:3:", "\"4x\" is not a number");
    expect_native_error("gadpp-map 1\nname a\nsize 3 0x10\n", "t.map:3:", "not a number");
    expect_native_error("gadpp-map 1\nname a\nsize 3\n", "t.map:3:", "size WIDTH HEIGHT");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\nsize 3 4\n", "t.map:4:", "duplicate");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\npolygon 0 0 1 1\n", "t.map:4:", "2 vertices");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\npolygon 0 0 1 1 2\n", "t.map:4:", "odd number");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\npolygon 0 0 1 1 2 2\n", "t.map:4:", "zero area");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\npolygon 0 0 0 0 2 2\n", "t.map:4:", "repeats");
    /* Non-simple outlines: ear clipping would cut them into triangles that
     * miss part of them, so the loader names the offending edges. */
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\n\npolygon 0 0 2 2 2 0 0 2\n", "t.map:5:",
                        "not simple: two edges cross (vertices 1-2 and 3-4)");
    expect_native_error("gadpp-map 1\nname a\nsize 9 9\npolygon 0 0 2 0 2 2 4 2 4 4 2 4 2 2 0 2\n", "t.map:4:",
                        "not simple: two non-adjacent edges touch (vertices 2-3 and 6-7)");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\ncircle 1 1 -1\n", "t.map:4:", "radius");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\nrect 2 0 1 1\n", "t.map:4:", "X0 < X1");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\nresolution 0\n", "t.map:4:", "positive");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\nwall 1 2\n", "t.map:4:", "unknown keyword \"wall\"");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\nstart 5 1\n", "t.map:4:", "outside");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\ngoal 1 -1\n", "t.map:4:", "outside");
    expect_native_error("gadpp-map 1\nname a\nsize 3 4\ny_down 2\n", "t.map:4:", "0 or 1");
    expect_native_error("gadpp-map 1\nname a b\n", "t.map:2:", "one word");
    {
        /* A NUL byte means a binary file, not an oddly spelt map. */
        static const char bin[] = "gadpp-map 1\nname a\0b\nsize 1 1\n";
        gadpp_map m;
        assert_int_equal(gadpp_map_parse("t.map", bin, sizeof bin - 1, GADPP_MAP_NATIVE, &m, err, sizeof err), -1);
        assert_non_null(strstr(err, "t.map:2: NUL byte"));
    }
}

/* Collinear vertices are allowed and kept as written (polygon.h). */
static void test_native_collinear_vertices(void **state)
{
    gadpp_map m;
    const char *text = "gadpp-map 1\nname a\nsize 3 3\npolygon 0 0 1 0 2 0 2 2 0 2\n";
    (void)state;
    assert_int_equal(native(text, &m), 0);
    assert_int_equal(m.n_polygons, 1);
    assert_int_equal(m.polygons[0].n, 5);
    assert_true(m.polygons[0].pts[1].x == 1 && m.polygons[0].pts[1].y == 0);
    gadpp_map_free(&m);
}

static void test_load_file_errors(void **state)
{
    gadpp_map m;
    (void)state;
    assert_int_equal(gadpp_map_load(DATA "no-such-file.map", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "no-such-file.map: cannot open: No such file"));
    assert_int_equal(gadpp_map_load(DATA "empty.map", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "empty.map:1: empty file"));
    assert_int_equal(gadpp_map_load(DATA "truncated.map", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "truncated.map:4: polygon: odd number"));
    assert_int_equal(gadpp_map_load(DATA "nan.map", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "nan.map:3: size: \"nan\" is not finite"));
    assert_int_equal(gadpp_map_load(GADPP_TEST_DATA, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "is a directory"));
    assert_int_equal(gadpp_map_load(DATA "small-grid.map.scen", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a map"));
    assert_int_equal(m.n_polygons, 0);
    /* Tiny error buffers truncate but never overflow. */
    {
        char small[8];
        memset(small, 'x', sizeof small);
        assert_int_equal(gadpp_map_load(DATA "empty.map", &m, small, sizeof small), -1);
        assert_int_equal(small[7], '\0');
    }
    /* A path through a regular file cannot be opened even by root. */
    assert_int_equal(gadpp_map_load(DATA "valid.map/inner.map", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "valid.map/inner.map: cannot open: Not a directory"));
    if (geteuid() != 0) {
        /* Unreadable file: root would read it anyway, so only as a user. */
        char path[] = "/tmp/gadpp_test_map_XXXXXX";
        int fd = mkstemp(path);
        assert_true(fd >= 0);
        close(fd);
        assert_int_equal(chmod(path, 0), 0);
        assert_int_equal(gadpp_map_load(path, &m, err, sizeof err), -1);
        assert_non_null(strstr(err, "Permission denied"));
        unlink(path);
    }
}

static void test_movingai(void **state)
{
    gadpp_map m;
    (void)state;
    assert_int_equal(gadpp_map_load(DATA "small-grid.map", &m, err, sizeof err), 0);
    assert_int_equal(m.format, GADPP_MAP_MOVINGAI);
    assert_int_equal(m.grid_w, 4);
    assert_int_equal(m.grid_h, 3);
    assert_int_equal(m.y_down, 1);
    assert_true(m.width == 4 && m.height == 3 && m.resolution == 1);
    assert_string_equal(m.name, "small-grid");
    /* x = column, y = row: row 1 column 1 is the 'T'. */
    assert_int_equal(m.grid[0 * 4 + 0], 1);
    assert_int_equal(m.grid[0 * 4 + 1], 0);
    assert_int_equal(m.grid[1 * 4 + 1], 1);
    assert_int_equal(m.grid[1 * 4 + 0], 0);
    assert_int_equal(m.grid[2 * 4 + 3], 1);
    gadpp_map_free(&m);

    assert_int_equal(gadpp_map_load(DATA "short-rows.map", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "short-rows.map:6: grid row 1 has 3 cells, expected 4"));
    assert_null(m.grid);
}

static int movingai(const char *text, gadpp_map *m)
{
    return gadpp_map_parse("g.map", text, strlen(text), GADPP_MAP_MOVINGAI, m, err, sizeof err);
}

static void test_movingai_errors(void **state)
{
    gadpp_map m;
    static const struct { const char *text, *msg; } cases[] = {
        {"", "g.map:1: empty file"},
        {"type octile\nheight 2\nwidth 2\n", "no `map` line"},
        {"type octile\nheight 2\nwidth 2\nmap\n..\n", "truncated grid: 1 of 2 rows"},
        {"type octile\nheight 2\nwidth 2\nmap\n..\n..\n..\n", "g.map:7: more than 2 grid rows"},
        {"type octile\nheight 2\nwidth 2\nmap\n..\n.x\n", "g.map:6: grid row 1 column 1: unknown terrain 'x'"},
        {"type octile\nheight 2\nwidth 2\nmap\n..\n...\n", "g.map:6: grid row 1 has 3 cells"},
        {"type octile\nheight -2\nwidth 2\nmap\n", "g.map:2: height -2 must be in [1,"},
        {"type octile\nheight two\n", "g.map:2: height \"two\" is not an integer"},
        {"type octile\nwidth 2\nmap\n", "g.map:3: `map` before both"},
        {"type hex\n", "unsupported map type \"hex\""},
        {"height 2\n", "g.map:1: expected `type octile`"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        assert_int_equal(movingai(cases[i].text, &m), -1);
        if (!strstr(err, cases[i].msg))
            fail_msg("case %d: \"%s\" lacks \"%s\"", (int)i, err, cases[i].msg);
        assert_null(m.grid);
    }
    /* CRLF rows are the same rows. */
    assert_int_equal(movingai("type octile\r\nheight 1\r\nwidth 2\r\nmap\r\n@.\r\n", &m), 0);
    assert_int_equal(m.grid[0], 1);
    gadpp_map_free(&m);
}

static void test_movingai_samples(void **state)
{
    static const char *const maps[] = {"arena.map", "den011d.map", "maze512-4-0.map", "random512-10-0.map"};
    static const int w[] = {49, 247, 512, 512}, h[] = {49, 167, 512, 512};
    size_t i;
    (void)state;
    for (i = 0; i < 4; i++) {
        char path[512];
        gadpp_map m;
        gadpp_movingai_scen s;
        snprintf(path, sizeof path, "%s/maps/movingai/%s", GADPP_SRC_ROOT, maps[i]);
        if (access(path, R_OK) != 0)
            skip();
        assert_int_equal(gadpp_map_load(path, &m, err, sizeof err), 0);
        assert_int_equal(m.grid_w, w[i]);
        assert_int_equal(m.grid_h, h[i]);
        strcat(path, ".scen");
        assert_int_equal(gadpp_movingai_scen_load(path, &s, err, sizeof err), 0);
        assert_true(s.n > 100);
        /* Every problem's start and goal are free cells of its map. */
        {
            int k;
            for (k = 0; k < s.n; k++) {
                assert_int_equal(s.entries[k].map_w, w[i]);
                assert_int_equal(m.grid[s.entries[k].start_y * w[i] + s.entries[k].start_x], 0);
                assert_int_equal(m.grid[s.entries[k].goal_y * w[i] + s.entries[k].goal_x], 0);
            }
        }
        gadpp_movingai_scen_free(&s);
        gadpp_map_free(&m);
    }
}

static void test_scen(void **state)
{
    gadpp_movingai_scen s;
    (void)state;
    assert_int_equal(gadpp_movingai_scen_load(DATA "small-grid.map.scen", &s, err, sizeof err), 0);
    assert_int_equal(s.n, 1);
    assert_int_equal(s.entries[0].start_x, 1);
    assert_int_equal(s.entries[0].goal_y, 1);
    assert_true(s.entries[0].optimal > 1.414 && s.entries[0].optimal < 1.415);
    gadpp_movingai_scen_free(&s);
    assert_null(s.entries);

    assert_int_equal(gadpp_movingai_scen_load(DATA "eight-fields.scen", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "eight-fields.scen:3: expected 9 fields"));
    assert_non_null(strstr(err, "found 8"));
    assert_null(s.entries);
    assert_int_equal(gadpp_movingai_scen_load(DATA "empty.map", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "empty.map:1: empty file"));
    assert_int_equal(gadpp_movingai_scen_load(DATA "valid.map", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "valid.map:1: expected `version 1`"));
    assert_int_equal(gadpp_movingai_scen_load(DATA "missing.scen", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "missing.scen: cannot open"));
}

static void test_scen_bad_rows(void **state)
{
    static const struct { const char *row, *msg; } cases[] = {
        {"0 m 4 3 9 0 2 1 1\n", "outside the 4 x 3 map"},
        {"0 m 4 3 1 0 2 1 -1\n", "optimal length \"-1\""},
        {"0 m 4 3 1 0 2 1 nan\n", "optimal length \"nan\""},
        {"0 m 4 3 1.5 0 2 1 1\n", "start x \"1.5\" is not an integer"},
        {"0 m 0 3 0 0 0 0 1\n", "map size 0 x 3"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char path[] = "/tmp/gadpp_test_scen_XXXXXX";
        int fd = mkstemp(path);
        FILE *fp;
        gadpp_movingai_scen s;
        assert_true(fd >= 0);
        fp = fdopen(fd, "w");
        fprintf(fp, "version 1\n%s", cases[i].row);
        fclose(fp);
        assert_int_equal(gadpp_movingai_scen_load(path, &s, err, sizeof err), -1);
        unlink(path);
        if (!strstr(err, ":2: ") || !strstr(err, cases[i].msg))
            fail_msg("case %d: \"%s\" lacks \"%s\"", (int)i, err, cases[i].msg);
    }
}

static void test_tri(void **state)
{
    gadpp_map m;
    (void)state;
    assert_int_equal(gadpp_map_load(DATA "two.tri", &m, err, sizeof err), 0);
    assert_int_equal(m.format, GADPP_MAP_TRI);
    assert_int_equal(m.n_polygons, 2);
    /* Extent is the triangles' bounding box, in centimetres. */
    assert_true(m.origin_x == 0 && m.origin_y == 0 && m.width == 300 && m.height == 350);
    gadpp_map_scale(&m, 0.01);
    assert_true(m.width == 3 && m.height == 3.5);
    assert_true(m.resolution > 0.0999 && m.resolution < 0.1001);
    assert_true(m.polygons[1].pts[2].y == 3.5);
    gadpp_map_free(&m);

    {
        /* The extension decides the format whatever its case. */
        char dir[] = "/tmp/gadpp_test_tri_XXXXXX", path[64];
        FILE *fp;
        assert_non_null(mkdtemp(dir));
        snprintf(path, sizeof path, "%s/UPPER.TRI", dir);
        fp = fopen(path, "w");
        assert_non_null(fp);
        fputs("0 0 10 0 0 10\n", fp);
        fclose(fp);
        assert_int_equal(gadpp_map_load(path, &m, err, sizeof err), 0);
        unlink(path);
        rmdir(dir);
        assert_int_equal(m.format, GADPP_MAP_TRI);
        gadpp_map_free(&m);
    }
    assert_int_equal(gadpp_map_load(DATA "degenerate.tri", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "degenerate.tri:1: degenerate triangle"));
    assert_int_equal(gadpp_map_parse("x.tri", "1 2 3 4 5\n", 10, GADPP_MAP_TRI, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "x.tri:1: expected a triangle"));
    assert_int_equal(gadpp_map_parse("x.tri", "# only\n\n", 8, GADPP_MAP_TRI, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "no triangles"));
    assert_int_equal(gadpp_map_parse("x.tri", "0 0 1 0 0 nan\n", 14, GADPP_MAP_TRI, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "x.tri:1: triangle: coordinate \"nan\" is not finite"));
}

/* Writing and reading back gives the same map, for native and grid maps. */
static void test_save_roundtrip(void **state)
{
    gadpp_map a, b;
    char path[] = "/tmp/gadpp_test_save_XXXXXX";
    int fd, i, j;
    (void)state;
    fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);

    assert_int_equal(gadpp_map_load(DATA "valid.map", &a, err, sizeof err), 0);
    assert_int_equal(gadpp_map_save_native(&a, path, err, sizeof err), 0);
    assert_int_equal(gadpp_map_load(path, &b, err, sizeof err), 0);
    assert_string_equal(a.name, b.name);
    assert_true(a.width == b.width && a.height == b.height && a.resolution == b.resolution);
    assert_true(a.start.x == b.start.x && a.goal.y == b.goal.y);
    assert_int_equal(a.n_polygons, b.n_polygons);
    for (i = 0; i < a.n_polygons; i++)
        for (j = 0; j < a.polygons[i].n; j++)
            assert_true(a.polygons[i].pts[j].x == b.polygons[i].pts[j].x &&
                        a.polygons[i].pts[j].y == b.polygons[i].pts[j].y);
    assert_int_equal(a.n_circles, b.n_circles);
    gadpp_map_free(&a);
    gadpp_map_free(&b);

    /* A grid becomes rects covering exactly the blocked cells. */
    assert_int_equal(gadpp_map_load(DATA "small-grid.map", &a, err, sizeof err), 0);
    assert_int_equal(gadpp_map_save_native(&a, path, err, sizeof err), 0);
    assert_int_equal(gadpp_map_load(path, &b, err, sizeof err), 0);
    assert_int_equal(b.y_down, 1);
    assert_true(b.n_polygons > 0 && b.n_polygons <= 5);   /* runs merged, not per cell */
    for (j = 0; j < 3; j++)
        for (i = 0; i < 4; i++) {
            /* Each cell centre is inside a rect exactly when it is blocked. */
            double cx = i + 0.5, cy = j + 0.5;
            int k, in = 0;
            for (k = 0; k < b.n_polygons; k++) {
                const gadpp_map_point *p = b.polygons[k].pts;   /* rect: p[0] low, p[2] high */
                in += cx > p[0].x && cx < p[2].x && cy > p[0].y && cy < p[2].y;
            }
            assert_int_equal(in, a.grid[j * 4 + i]);
        }
    gadpp_map_free(&a);
    gadpp_map_free(&b);
    unlink(path);

    assert_int_equal(gadpp_map_save_native(&a, path, err, sizeof err), -1);   /* zeroed map */
    assert_non_null(strstr(err, "no valid size"));
    assert_int_equal(gadpp_map_load(DATA "valid.map", &a, err, sizeof err), 0);
    assert_int_equal(gadpp_map_save_native(&a, "/nonexistent-dir/x.map", err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent-dir/x.map: cannot write"));
    gadpp_map_free(&a);
}

static void test_to_field(void **state)
{
    gadpp_map m;
    gadpp_field f;
    (void)state;
    assert_int_equal(native("gadpp-map 1\nname f\nsize 10 8\norigin -1 -2\nresolution 0.5\n"
                            "rect 4 0 5 5\ncircle 2 4 0.8\n", &m), 0);
    assert_int_equal(gadpp_map_to_field(&m, 0, &f, err, sizeof err), 0);
    assert_int_equal(f.width, 20);
    assert_int_equal(f.height, 16);
    assert_true(f.origin.x == -1 && f.origin.y == -2);
    /* Cell (11, 6) is centred at (4.75, 1.25): inside the rect. */
    assert_true(gadpp_field_get(&f, 11, 6) & GADPP_CELL_STATIC);
    /* (6, 12) is centred at (2.25, 4.25): inside the circle. */
    assert_true(gadpp_field_get(&f, 6, 12) & GADPP_CELL_STATIC);
    /* (1, 1) is centred at (-0.25, -1.25): free. */
    assert_int_equal(gadpp_field_get(&f, 1, 1), 0);
    /* (16, 14) centred at (7.25, 5.25): free. */
    assert_int_equal(gadpp_field_get(&f, 16, 14), 0);
    free(f.cells);

    /* Own resolution: 0.1 gives 100 x 80 cells; a size that is not a whole
     * number of cells rounds up to cover the map. */
    assert_int_equal(gadpp_map_to_field(&m, 0.1, &f, err, sizeof err), 0);
    assert_int_equal(f.width, 100);
    assert_int_equal(f.height, 80);
    free(f.cells);
    assert_int_equal(gadpp_map_to_field(&m, 3, &f, err, sizeof err), 0);
    assert_int_equal(f.width, 4);
    assert_int_equal(f.height, 3);
    free(f.cells);

    /* Too many cells is an error, not an abort. */
    assert_int_equal(gadpp_map_to_field(&m, 1e-5, &f, err, sizeof err), -1);
    assert_non_null(strstr(err, "too large"));
    assert_null(f.cells);
    gadpp_map_free(&m);
}

/* Octile shortest route (8-connected, no corner cutting, steps of 10 and
 * 14 tenths of a cell) over cells free of `mask`, by Dial's bucket queue.
 * Returns the cost in tenths of a cell from a to b, or -1 when b cannot be
 * reached. */
static long octile_cost(const gadpp_field *f, int ax, int ay, int bx, int by, uint8_t mask)
{
    enum { NB = 15 };
    long n = (long)f->width * f->height, i, res = -1, pending = 0, cur = 0;
    long *dist = malloc((size_t)n * sizeof *dist);
    int *bucket[NB], len[NB] = {0}, cap[NB];
    static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    assert_non_null(dist);
    for (i = 0; i < NB; i++) {
        cap[i] = 1024;
        bucket[i] = malloc((size_t)cap[i] * sizeof *bucket[i]);
        assert_non_null(bucket[i]);
    }
    for (i = 0; i < n; i++)
        dist[i] = -1;
    if (!(gadpp_field_get(f, ax, ay) & mask)) {
        dist[(long)ay * f->width + ax] = 0;
        bucket[0][len[0]++] = ay * f->width + ax;
        pending = 1;
    }
    while (pending > 0) {
        int bk = (int)(cur % NB);
        while (len[bk] > 0) {
            int c = bucket[bk][--len[bk]], x = c % f->width, y = c / f->width, k;
            pending--;
            if (dist[c] != cur)
                continue;   /* stale entry */
            if (x == bx && y == by) {
                res = cur;
                pending = 0;
                break;
            }
            for (k = 0; k < 8; k++) {
                int nx = x + dx[k], ny = y + dy[k], nc;
                long nd = cur + (k < 4 ? 10 : 14);
                if (gadpp_field_get(f, nx, ny) & mask)
                    continue;
                if (k >= 4 && ((gadpp_field_get(f, x + dx[k], y) & mask) || (gadpp_field_get(f, x, y + dy[k]) & mask)))
                    continue;
                nc = ny * f->width + nx;
                if (dist[nc] >= 0 && dist[nc] <= nd)
                    continue;
                dist[nc] = nd;
                {
                    int nb = (int)(nd % NB);
                    if (len[nb] == cap[nb]) {
                        cap[nb] *= 2;
                        bucket[nb] = realloc(bucket[nb], (size_t)cap[nb] * sizeof *bucket[nb]);
                        assert_non_null(bucket[nb]);
                    }
                    bucket[nb][len[nb]++] = nc;
                    pending++;
                }
            }
        }
        cur++;
    }
    for (i = 0; i < NB; i++)
        free(bucket[i]);
    free(dist);
    return res;
}

/* The ten redrawn maps of the paper's Table 1: the sizes of the table, and
 * a robot of radius 0.3 m can reach the goal, by a route much longer than
 * the straight line where the map promises a trap or a detour. */
static void test_benchmark_maps(void **state)
{
    static const struct { const char *file; double w, h, min_detour; } maps[] = {
        {"T_30", 10.0, 10.0, 1.4},          {"back_and_forth", 36.4, 28.8, 6.0},
        {"Clasp_Center", 20.0, 20.0, 1.8},  {"Complex", 20.0, 20.0, 1.08},
        {"Gaps", 20.0, 30.0, 2.4},          {"Geometry", 20.0, 20.0, 1.08},
        {"Hidden_U", 35.0, 30.2, 1.25},      {"Slits_easy", 36.5, 35.0, 1.4},
        {"square_spiral", 20.0, 20.0, 8.0}, {"Jari_huge", 28.0, 28.0, 1.3},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof maps / sizeof maps[0]; i++) {
        char path[512];
        gadpp_map m;
        gadpp_field f;
        gadpp_vec2 s, g;
        int sx, sy, gx, gy;
        long steps;
        double straight, ratio;
        snprintf(path, sizeof path, "%s/maps/%s.map", GADPP_SRC_ROOT, maps[i].file);
        if (gadpp_map_load(path, &m, err, sizeof err))
            fail_msg("%s", err);
        assert_true(fabs(m.width - maps[i].w) < 1e-9 && fabs(m.height - maps[i].h) < 1e-9);
        assert_true(m.has_start && m.has_goal && m.resolution == 0.1);
        assert_int_equal(gadpp_map_to_field(&m, 0, &f, err, sizeof err), 0);
        assert_true(gadpp_field_inflate(&f, (gadpp_real)0.3, GADPP_CELL_STATIC, GADPP_CELL_INFLATED) >= 0);
        s.x = (gadpp_real)m.start.x;
        s.y = (gadpp_real)m.start.y;
        g.x = (gadpp_real)m.goal.x;
        g.y = (gadpp_real)m.goal.y;
        assert_int_equal(gadpp_field_cell_of(&f, s, &sx, &sy), 0);
        assert_int_equal(gadpp_field_cell_of(&f, g, &gx, &gy), 0);
        steps = octile_cost(&f, sx, sy, gx, gy, GADPP_CELL_STATIC | GADPP_CELL_INFLATED);
        if (steps < 0)
            fail_msg("%s: goal unreachable for a 0.3 m robot", maps[i].file);
        /* Octile routes overstate a free diagonal by up to 8%: the margins
         * below are well above that. */
        straight = hypot(m.goal.x - m.start.x, m.goal.y - m.start.y);
        ratio = steps * 0.1 * m.resolution / straight;
        print_message("%-15s octile route %6.1f m, %.2f x the straight line\n", maps[i].file,
                      steps * 0.1 * m.resolution, ratio);
        if (ratio < maps[i].min_detour)
            fail_msg("%s: route only %.2f x the straight line, expected >= %.2f", maps[i].file, ratio,
                     maps[i].min_detour);
        free(f.cells);
        gadpp_map_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_native_valid_file),
        cmocka_unit_test(test_native_defaults_and_comments),
        cmocka_unit_test(test_native_errors),
        cmocka_unit_test(test_native_collinear_vertices),
        cmocka_unit_test(test_load_file_errors),
        cmocka_unit_test(test_movingai),
        cmocka_unit_test(test_movingai_errors),
        cmocka_unit_test(test_movingai_samples),
        cmocka_unit_test(test_scen),
        cmocka_unit_test(test_scen_bad_rows),
        cmocka_unit_test(test_tri),
        cmocka_unit_test(test_save_roundtrip),
        cmocka_unit_test(test_to_field),
        cmocka_unit_test(test_benchmark_maps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
