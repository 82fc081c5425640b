/* test_map_ros.c - ROS map_server maps (YAML + PGM) through gadpp_map_load
 * and a scenario's `map` statement: geometry, thresholds, negate, P5 and P2
 * images, and every kind of bad input refused with its file and line. The
 * maps are written by the test into a fresh temporary folder. */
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

#include <gadpp_host/map.h>
#include <gadpp_host/scenario.h>

static char dir[64];
static char err[1024];

static int setup(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/gadpp-test-ros-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    char cmd[128];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *in_dir(const char *name)
{
    static char path[4][160];
    static int k;
    k = (k + 1) % 4;
    snprintf(path[k], sizeof path[k], "%s/%s", dir, name);
    return path[k];
}

static void write_file(const char *name, const void *data, size_t len)
{
    FILE *f = fopen(in_dir(name), "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

static void write_text(const char *name, const char *text)
{
    write_file(name, text, strlen(text));
}

/* A w x h P5 image whose pixels come from px (row 0 at the top). */
static void write_p5(const char *name, int w, int h, int maxval, const unsigned char *px)
{
    char head[64];
    size_t n = (size_t)w * (size_t)h, hl;
    unsigned char *buf;
    hl = (size_t)snprintf(head, sizeof head, "P5\n# written by test_map_ros\n%d %d\n%d\n", w, h, maxval);
    buf = malloc(hl + n);
    assert_non_null(buf);
    memcpy(buf, head, hl);
    memcpy(buf + hl, px, n);
    write_file(name, buf, hl + n);
    free(buf);
}

static void write_p2(const char *name, int w, int h, int maxval, const unsigned char *px)
{
    char *text = malloc(64 + (size_t)w * (size_t)h * 5);
    size_t pos;
    int i;
    assert_non_null(text);
    pos = (size_t)sprintf(text, "P2\n%d %d\n# a comment in the header\n%d\n", w, h, maxval);
    for (i = 0; i < w * h; i++)
        pos += (size_t)sprintf(text + pos, "%d%c", px[i], (i + 1) % w ? ' ' : '\n');
    write_file(name, text, pos);
    free(text);
}

#define YAML_STD "resolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"

/* 4 x 3 pixels: one black pixel at column 1 of the top row, one grey
 * (unknown) at column 3 of the bottom row, the rest white. */
static const unsigned char img[12] = {254, 0, 254, 254, 254, 254, 254, 254, 254, 254, 254, 128};

/* A rectangle over exactly these pixel edges, its sides 1 % of a pixel
 * (res) inside them, as map_ros.c draws it. */
static int has_rect(const gadpp_map *m, double res, double x0, double y0, double x1, double y1)
{
    const double in = 0.01 * res, tol = 1e-12;
    int i, j;
    for (i = 0; i < m->n_polygons; i++) {
        const gadpp_map_polygon *p = &m->polygons[i];
        double lx = 1e9, ly = 1e9, hx = -1e9, hy = -1e9;
        if (p->n != 4)
            continue;
        for (j = 0; j < 4; j++) {
            lx = p->pts[j].x < lx ? p->pts[j].x : lx;
            ly = p->pts[j].y < ly ? p->pts[j].y : ly;
            hx = p->pts[j].x > hx ? p->pts[j].x : hx;
            hy = p->pts[j].y > hy ? p->pts[j].y : hy;
        }
        if (fabs(lx - (x0 + in)) < tol && fabs(ly - (y0 + in)) < tol && fabs(hx - (x1 - in)) < tol &&
            fabs(hy - (y1 - in)) < tol)
            return 1;
    }
    return 0;
}

static void check_std_map(const gadpp_map *m)
{
    assert_int_equal(m->format, GADPP_MAP_ROS);
    assert_true(m->origin_x == -1.0 && m->origin_y == 2.0);
    assert_true(m->width == 2.0 && m->height == 1.5);
    assert_true(m->resolution == 0.5);
    assert_null(m->grid);
    assert_int_equal(m->n_polygons, 2);
    /* top row (image row 0 of 3) column 1: x in -1 + [0.5, 1], y in 2 + [1, 1.5] */
    assert_true(has_rect(m, 0.5, -0.5, 3.0, 0.0, 3.5));
    /* bottom row column 3, unknown (p = 0.5): blocked */
    assert_true(has_rect(m, 0.5, 0.5, 2.0, 1.0, 2.5));
}

static void test_p5_geometry_and_thresholds(void **state)
{
    gadpp_map m;
    gadpp_field f;
    int ix, iy, blocked = 0;
    (void)state;
    write_p5("a.pgm", 4, 3, 255, img);
    write_text("a.yaml", "image: a.pgm   # beside the YAML\n" YAML_STD);
    assert_int_equal(gadpp_map_load(in_dir("a.yaml"), &m, err, sizeof err), 0);
    check_std_map(&m);
    assert_string_equal(m.name, "a");
    /* Rasterised at the map's own resolution: exactly those two cells, no
     * spill into their free neighbours. */
    assert_int_equal(gadpp_map_to_field(&m, 0, &f, err, sizeof err), 0);
    assert_int_equal(f.width, 4);
    assert_int_equal(f.height, 3);
    for (iy = 0; iy < 3; iy++)
        for (ix = 0; ix < 4; ix++)
            blocked += gadpp_field_get(&f, ix, iy) ? 1 : 0;
    assert_int_equal(blocked, 2);
    assert_true(gadpp_field_get(&f, 1, 2) != 0);   /* field row 2 is the top */
    assert_true(gadpp_field_get(&f, 3, 0) != 0);
    free(f.cells);
    gadpp_map_free(&m);
}

static void test_p2_reads_the_same(void **state)
{
    gadpp_map m;
    (void)state;
    write_p2("b.pgm", 4, 3, 255, img);
    write_text("b.yaml", "image: \"b.pgm\"\nmode: trinary\n" YAML_STD);
    assert_int_equal(gadpp_map_load(in_dir("b.yaml"), &m, err, sizeof err), 0);
    check_std_map(&m);
    gadpp_map_free(&m);
}

static void test_negate_and_maxval(void **state)
{
    /* maxval 15, negate 1: p = v / 15. 15 occupied, 0 free, 7 unknown. */
    static const unsigned char px[4] = {0, 15, 0, 7};
    gadpp_map m;
    (void)state;
    write_p5("c.pgm", 2, 2, 15, px);
    write_text("c.yaml", "image: c.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n"
                         "occupied_thresh: 0.9\nfree_thresh: 0.1\n");
    assert_int_equal(gadpp_map_load(in_dir("c.yaml"), &m, err, sizeof err), 0);
    /* top right (15, occupied) over bottom right (7, unknown): one column,
     * merged into one rectangle; the left column (0) is free. */
    assert_int_equal(m.n_polygons, 1);
    assert_true(has_rect(&m, 1, 1, 0, 2, 2));
    gadpp_map_free(&m);
}

/* A scenario's `map` statement takes a ROS map like any other. */
static void test_scenario_map_statement(void **state)
{
    gadpp_scenario s;
    (void)state;
    write_p5("s.pgm", 4, 3, 255, img);
    write_text("s.yaml", "image: s.pgm\n" YAML_STD);
    write_text("s.scn", "gadpp-scenario 1\nname ros\nmap s.yaml\nduration 10\nstart -0.75 2.25\n"
                        "goal 0.75 3.25\nrobot radius 0.1 speed 1 accel 1 turn 1\n"
                        "sensing range 2 period 0.5 noise 0 pdetect 1\nheartbeat 1\n"
                        "sensors grid 1 1 clusters 1 1 over -1 2 1 3.5\n");
    if (gadpp_scenario_load(in_dir("s.scn"), &s, err, sizeof err) != 0)
        fail_msg("scenario: %s", err);
    check_std_map(&s.map);
    gadpp_scenario_free(&s);
}

static void expect_error(const char *yaml, const char *where, const char *reason)
{
    gadpp_map m;
    write_text("bad.yaml", yaml);
    err[0] = 0;
    assert_int_equal(gadpp_map_load(in_dir("bad.yaml"), &m, err, sizeof err), -1);
    assert_int_equal(m.n_polygons, 0);
    assert_null(m.polygons);
    if (!strstr(err, where) || !strstr(err, reason))
        fail_msg("error \"%s\" lacks \"%s\" or \"%s\"", err, where, reason);
}

static void test_bad_yaml_names_file_and_line(void **state)
{
    (void)state;
    write_p5("ok.pgm", 4, 3, 255, img);
    expect_error("image: ok.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nfree_thresh: 0.2\n",
                 "bad.yaml:4:", "missing \"occupied_thresh\"");
    expect_error("image: ok.pgm\nresolutoin: 0.5\n", "bad.yaml:2:", "unknown key \"resolutoin\"");
    expect_error("image: ok.pgm\nimage: ok.pgm\n", "bad.yaml:2:", "duplicate \"image\" (first on line 1)");
    expect_error("image: ok.pgm\nresolution: 0.5\norigin: [0, 0]\n", "bad.yaml:3:", "origin: expected [x, y, yaw]");
    expect_error("image: ok.pgm\norigin: [0, 0, 0.5]\n", "bad.yaml:2:", "origin yaw 0.5");
    expect_error("image: ok.pgm\nresolution: -1\n", "bad.yaml:2:", "resolution -1 out of range");
    expect_error("image: ok.pgm\nresolution: x\n", "bad.yaml:2:", "resolution \"x\" is not a number");
    expect_error("image: ok.pgm\nnegate: 2\n", "bad.yaml:2:", "negate \"2\": expected 0 or 1");
    expect_error("image: ok.pgm\nmode: raw\n", "bad.yaml:2:", "mode \"raw\"");
    expect_error("# no colon below\nimage ok.pgm\n", "bad.yaml:2:", "expected `key: value`");
    expect_error("image:\n", "bad.yaml:1:", "\"image\" has no value");
    expect_error("image: ok.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                 "occupied_thresh: 0.2\nfree_thresh: 0.3\n",
                 "bad.yaml:6:", "free_thresh 0.3 must be below occupied_thresh 0.2 (line 5)");
    expect_error("image: missing.pgm\n" YAML_STD, "bad.yaml:1: image:", "missing.pgm");
}

static void expect_image_error(const void *data, size_t len, const char *reason)
{
    write_file("bad.pgm", data, len);
    expect_error("image: bad.pgm\n" YAML_STD, "bad.yaml:1: image: ", reason);
    if (!strstr(err, "bad.pgm:"))
        fail_msg("error \"%s\" does not name the image", err);
}

static void test_bad_images(void **state)
{
    static const char trunc[] = "P5\n4 3\n255\n\x01\x02";
    static const char extra[] = "P5 1 1 255\n\x01\x02";
    static const char deep[] = "P5\n4 3\n65535\n";
    static const char p6[] = "P6\n4 3\n255\n";
    static const char big[] = "P2\n2 1\n15\n3 16\n";
    static const char shortp2[] = "P2\n2 2\n255\n1 2\n3\n";
    static const char noside[] = "P5\n4\n";
    static const char huge[] = "P5\n40000 1\n255\n";
    static const char above[] = "P5 2 1 15\n\x01\x20";
    (void)state;
    expect_image_error(trunc, sizeof trunc - 1, "truncated: 2 of 12 pixel bytes");
    expect_image_error(extra, sizeof extra - 1, "1 bytes after the 1 pixels");
    expect_image_error(deep, sizeof deep - 1, "16-bit images are not read");
    expect_image_error(p6, sizeof p6 - 1, "not a PGM image");
    expect_image_error(big, sizeof big - 1, "bad.pgm:4: pixel 1: value above maxval 15");
    expect_image_error(shortp2, sizeof shortp2 - 1, "pixel 3 of 4: expected a number");
    expect_image_error(noside, sizeof noside - 1, "bad width or height");
    expect_image_error(huge, sizeof huge - 1, "image side out of [1, 32768]");
    expect_image_error(above, sizeof above - 1, "pixel 1: value 32 above maxval 15");
}

static void test_parse_refuses_ros_buffers(void **state)
{
    gadpp_map m;
    (void)state;
    assert_int_equal(gadpp_map_parse("x.yaml", "image: a.pgm\n", 13, GADPP_MAP_ROS, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "use gadpp_map_load"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p5_geometry_and_thresholds),
        cmocka_unit_test(test_p2_reads_the_same),
        cmocka_unit_test(test_negate_and_maxval),
        cmocka_unit_test(test_scenario_map_statement),
        cmocka_unit_test(test_bad_yaml_names_file_and_line),
        cmocka_unit_test(test_bad_images),
        cmocka_unit_test(test_parse_refuses_ros_buffers),
    };
    return cmocka_run_group_tests(tests, setup, teardown) ? 1 : 0;
}
