/* test_svg.c - the SVG writer: geometry, escaping, errors. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gadpp_host/svg.h>

#define DATA GADPP_TEST_DATA "/maps/"

static char err[512];

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    long n;
    char *b;
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    b = malloc((size_t)n + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)n, fp), (size_t)n);
    b[n] = '\0';
    fclose(fp);
    return b;
}

static int count(const char *hay, const char *needle)
{
    int n = 0;
    const char *p = hay;
    while ((p = strstr(p, needle)) != NULL) {
        n++;
        p += strlen(needle);
    }
    return n;
}

static void tmpname(char *path)
{
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
}

static void test_map_and_overlays(void **state)
{
    char path[] = "/tmp/gadpp_test_svg_XXXXXX";
    gadpp_map m;
    gadpp_svg s;
    gadpp_map_point line[3] = {{0, 0}, {5, 4}, {10, 8}};
    gadpp_svg_style st = {"#2166ac", NULL, 2, 0.5, 1};
    char *svg;
    (void)state;
    tmpname(path);
    assert_int_equal(gadpp_map_load(DATA "valid.map", &m, err, sizeof err), 0);
    assert_int_equal(gadpp_svg_begin_map(&s, path, &m, 548, err, sizeof err), 0);
    /* 500 px for 10 m with 24 px margins: 50 px per metre. */
    assert_true(s.scale == 50);
    gadpp_svg_map(&s, &m);
    gadpp_svg_polyline(&s, line, 3, &st);
    gadpp_svg_points(&s, line, 3, 4, "red\"/><script>");
    gadpp_svg_label(&s, 5, 4, "a<b & \"c\"", "#123456", 12);
    gadpp_svg_circle(&s, 2, 6, 1, NULL);
    assert_int_equal(gadpp_svg_end(&s, err, sizeof err), 0);
    svg = slurp(path);
    unlink(path);
    assert_non_null(strstr(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert_non_null(strstr(svg, "</svg>\n"));
    assert_int_equal(count(svg, "<polygon"), 2);            /* the rect and the triangle */
    /* y up: the polyline's (0,0) is the bottom-left corner of the window,
     * (10,8) the top right. */
    assert_non_null(strstr(svg, "points=\"24.00,424.00 274.00,224.00 524.00,24.00\""));
    assert_non_null(strstr(svg, "stroke-dasharray"));
    assert_non_null(strstr(svg, "opacity=\"0.5\""));
    /* A colour that would break out of its attribute becomes black. */
    assert_null(strstr(svg, "<script>"));
    assert_non_null(strstr(svg, "a&lt;b &amp; &quot;c&quot;"));
    assert_non_null(strstr(svg, "valid  (10 x 8)"));
    free(svg);
    gadpp_map_free(&m);
}

static void test_grid_runs(void **state)
{
    char path[] = "/tmp/gadpp_test_svg_XXXXXX";
    static const char grid[] = "type octile\nheight 4\nwidth 5\nmap\n@@@@@\n@...@\n@...@\n@@@@@\n";
    gadpp_map m;
    gadpp_svg s;
    char *svg;
    (void)state;
    tmpname(path);
    assert_int_equal(gadpp_map_parse("g.map", grid, sizeof grid - 1, GADPP_MAP_MOVINGAI, &m, err, sizeof err), 0);
    assert_int_equal(gadpp_svg_begin_map(&s, path, &m, 148, err, sizeof err), 0);
    gadpp_svg_map(&s, &m);
    assert_int_equal(gadpp_svg_end(&s, err, sizeof err), 0);
    svg = slurp(path);
    unlink(path);
    /* A ring of 14 blocked cells is 4 merged rectangles: top row, two
     * side columns, bottom row. */
    {
        const char *g = strstr(svg, "shape-rendering=\"crispEdges\">");
        const char *e;
        assert_non_null(g);
        e = strstr(g, "</g>");
        assert_non_null(e);
        {
            char *part = strndup(g, (size_t)(e - g));
            assert_int_equal(count(part, "<rect"), 4);
            free(part);
        }
    }
    /* y down: row 0 is at the top of the page. */
    assert_non_null(strstr(svg, "<rect x=\"24.00\" y=\"24.00\" width=\"100.00\" height=\"20.00\"/>"));
    free(svg);
    gadpp_map_free(&m);
}

static void test_scenario_drawing(void **state)
{
    char path[] = "/tmp/gadpp_test_svg_XXXXXX", spath[512];
    gadpp_scenario sc;
    gadpp_svg s;
    char *svg;
    (void)state;
    tmpname(path);
    snprintf(spath, sizeof spath, "%s/maps/scenarios/paper-50.scn", GADPP_SRC_ROOT);
    assert_int_equal(gadpp_scenario_load(spath, &sc, err, sizeof err), 0);
    assert_int_equal(gadpp_svg_begin_map(&s, path, &sc.map, 600, err, sizeof err), 0);
    gadpp_svg_scenario(&s, &sc, 5.0);   /* obstacle 2 is hidden until 9 s */
    assert_int_equal(gadpp_svg_end(&s, err, sizeof err), 0);
    svg = slurp(path);
    unlink(path);
    assert_int_equal(count(svg, "clip-path=\"url(#window)\""), 1);
    assert_non_null(strstr(svg, "paper-50, t = 5.0 s"));
    assert_non_null(strstr(svg, ">o5</text>"));
    assert_non_null(strstr(svg, ">o2</text>"));
    assert_true(count(svg, "stroke-dasharray") >= 4);     /* tracks plus hidden obstacle 2 */
    free(svg);
    gadpp_scenario_free(&sc);
}

static void test_errors(void **state)
{
    gadpp_svg s;
    (void)state;
    assert_int_equal(gadpp_svg_begin(&s, "/nonexistent-dir/x.svg", 0, 0, 1, 1, 0, 100, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent-dir/x.svg: cannot write"));
    assert_int_equal(gadpp_svg_begin(&s, "/tmp/unused.svg", 0, 0, 0, 1, 0, 100, err, sizeof err), -1);
    assert_non_null(strstr(err, "empty or not finite"));
    assert_int_equal(gadpp_svg_begin(&s, "/tmp/unused.svg", 0, 0, 1, 1, 0, 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "SVG width 1 px"));
    /* Drawing into a drawing that never began does nothing. */
    gadpp_svg_label(&s, 0, 0, "x", "red", 10);
    gadpp_svg_polyline(&s, NULL, 0, NULL);
    assert_int_equal(gadpp_svg_end(&s, err, sizeof err), -1);
    assert_non_null(strstr(err, "not begun"));
    if (access("/dev/full", W_OK) == 0) {
        /* A full disk surfaces at the end, not as a silent short file. */
        gadpp_map_point p[2] = {{0, 0}, {1, 1}};
        int i;
        assert_int_equal(gadpp_svg_begin(&s, "/dev/full", 0, 0, 1, 1, 0, 100, err, sizeof err), 0);
        for (i = 0; i < 2000; i++)
            gadpp_svg_polyline(&s, p, 2, NULL);
        assert_int_equal(gadpp_svg_end(&s, err, sizeof err), -1);
        assert_non_null(strstr(err, "write failed"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_map_and_overlays),
        cmocka_unit_test(test_grid_runs),
        cmocka_unit_test(test_scenario_drawing),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
