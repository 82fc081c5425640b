/* test_json.c - the strict JSON reader and the writers. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gadpp_host/json.h>

static char err[256];

static gadpp_json *parse(const char *text)
{
    gadpp_json *j = NULL;
    err[0] = '\0';
    if (gadpp_json_parse("t.json", text, strlen(text), &j, err, sizeof err))
        return NULL;
    return j;
}

static void test_values(void **state)
{
    gadpp_json *j;
    const gadpp_json *v;
    (void)state;
    j = parse(" {\"a\": [1, -2.5e1, 0.125], \"s\": \"x\\u00e9\\n\\ud83d\\ude00\", \"t\": true,"
              " \"f\": false, \"n\": null, \"o\": {}} ");
    assert_non_null(j);
    assert_int_equal(j->type, GADPP_JSON_OBJECT);
    assert_int_equal(j->n, 6);
    v = gadpp_json_get(j, "a");
    assert_non_null(v);
    assert_int_equal(v->n, 3);
    assert_true(v->child[1].number == -25 && v->child[2].number == 0.125);
    v = gadpp_json_get(j, "s");
    assert_string_equal(v->string, "x\xc3\xa9\n\xf0\x9f\x98\x80");
    assert_int_equal(gadpp_json_get(j, "t")->boolean, 1);
    assert_int_equal(gadpp_json_get(j, "f")->type, GADPP_JSON_BOOL);
    assert_int_equal(gadpp_json_get(j, "n")->type, GADPP_JSON_NULL);
    assert_int_equal(gadpp_json_get(j, "o")->n, 0);
    assert_null(gadpp_json_get(j, "missing"));
    assert_null(gadpp_json_get(v, "x"));    /* not an object */
    gadpp_json_free(j);
    gadpp_json_free(NULL);
}

static void test_errors(void **state)
{
    static const struct { const char *text, *msg; } cases[] = {
        {"", "t.json:1:1: value expected"},
        {"[1, 2,]", "trailing comma"},
        {"{\"a\": 1,}", "trailing comma"},
        {"[1 2]", "',' or ']' expected"},
        {"{\"a\" 1}", "':' expected"},
        {"{a: 1}", "member name expected"},
        {"[01]", "leading zero"},
        {"[1.]", "digit expected after the decimal point"},
        {"[NaN]", "not a JSON value"},
        {"[1e999]", "out of range"},
        {"\"abc", "unterminated string"},
        {"\"a\\qb\"", "bad escape"},
        {"\"\\ud800\"", "unpaired surrogate"},
        {"\"\\u0000\"", "not allowed"},
        {"\"a\tb\"", "control character"},
        {"[1] [2]", "trailing data"},
        {"[1,\n  2,\n  ]", "t.json:3:3: trailing comma"},
        {"// c\n1", "not a JSON value"},
        {"[", "value expected, found the end"},
        {"{\"a\":1", "unterminated object"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gadpp_json *j = parse(cases[i].text);
        if (j)
            fail_msg("case %d accepted: %s", (int)i, cases[i].text);
        if (!strstr(err, cases[i].msg))
            fail_msg("case %d: \"%s\" lacks \"%s\"", (int)i, err, cases[i].msg);
    }
    {
        /* Deep nesting is refused, not a stack overflow. */
        char deep[200];
        memset(deep, '[', sizeof deep - 1);
        deep[sizeof deep - 1] = '\0';
        assert_null(parse(deep));
        assert_non_null(strstr(err, "nesting too deep"));
    }
}

static void test_points_and_writers(void **state)
{
    gadpp_json *j;
    gadpp_map_point *p, in[3] = {{0.1, -2}, {1e-7, 3.25}, {12345.678, 0}};
    char path[] = "/tmp/gadpp_test_json_XXXXXX";
    FILE *fp;
    int fd, n, i;
    (void)state;
    j = parse("[[1, 2], {\"x\": 3, \"y\": 4.5}]");
    assert_non_null(j);
    n = gadpp_json_points(j, &p, err, sizeof err);
    assert_int_equal(n, 2);
    assert_true(p[0].x == 1 && p[0].y == 2 && p[1].x == 3 && p[1].y == 4.5);
    free(p);
    gadpp_json_free(j);
    j = parse("[[1, 2], [3]]");
    assert_int_equal(gadpp_json_points(j, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "element 1 is not a point"));
    assert_null(p);
    gadpp_json_free(j);
    j = parse("{\"x\": 1}");
    assert_int_equal(gadpp_json_points(j, &p, err, sizeof err), -1);
    gadpp_json_free(j);

    /* What the writers write, the reader reads back exactly. */
    fd = mkstemp(path);
    assert_true(fd >= 0);
    fp = fdopen(fd, "w");
    fputs("{\"name\": ", fp);
    gadpp_json_write_string(fp, "a\"b\\c\n\x01");
    fputs(", \"path\": ", fp);
    gadpp_json_write_points(fp, in, 3);
    fputs("}\n", fp);
    fclose(fp);
    assert_int_equal(gadpp_json_load(path, &j, err, sizeof err), 0);
    unlink(path);
    assert_string_equal(gadpp_json_get(j, "name")->string, "a\"b\\c\n\x01");
    n = gadpp_json_points(gadpp_json_get(j, "path"), &p, err, sizeof err);
    assert_int_equal(n, 3);
    for (i = 0; i < 3; i++)
        assert_true(p[i].x == in[i].x && p[i].y == in[i].y);
    free(p);
    gadpp_json_free(j);
    assert_int_equal(gadpp_json_load("/nonexistent/run.json", &j, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_points_and_writers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL) ? 1 : 0;
}
