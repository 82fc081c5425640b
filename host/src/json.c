/*
 * json.c - strict recursive-descent JSON reader and small writers.
 */
#include <gadpp_host/json.h>
#include "text.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct jp {
    const char *name, *s;
    size_t len, pos;
    char *err;
    size_t errlen;
    int failed;
} jp;

static int jerr(jp *p, const char *msg)
{
    size_t i;
    int line = 1, col = 1;
    if (p->failed)
        return -1;
    for (i = 0; i < p->pos && i < p->len; i++) {
        if (p->s[i] == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
    }
    p->failed = 1;
    if (p->err && p->errlen)
        snprintf(p->err, p->errlen, "%s:%d:%d: %s", p->name, line, col, msg);
    return -1;
}

static void ws(jp *p)
{
    while (p->pos < p->len &&
           (p->s[p->pos] == ' ' || p->s[p->pos] == '\t' || p->s[p->pos] == '\n' || p->s[p->pos] == '\r'))
        p->pos++;
}

static void node_free(gadpp_json *j)
{
    int i;
    for (i = 0; i < j->n; i++)
        node_free(&j->child[i]);
    free(j->child);
    free(j->string);
    free(j->key);
}

void gadpp_json_free(gadpp_json *j)
{
    if (!j)
        return;
    node_free(j);
    free(j);
}

static int hex4(jp *p, unsigned *v)
{
    int i;
    *v = 0;
    for (i = 0; i < 4; i++) {
        char c;
        if (p->pos >= p->len)
            return jerr(p, "truncated \\u escape");
        c = p->s[p->pos++];
        *v <<= 4;
        if (c >= '0' && c <= '9')
            *v |= (unsigned)(c - '0');
        else if (c >= 'a' && c <= 'f')
            *v |= (unsigned)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F')
            *v |= (unsigned)(c - 'A' + 10);
        else
            return jerr(p, "bad hex digit in \\u escape");
    }
    return 0;
}

static int put_utf8(char *out, size_t *n, unsigned cp)
{
    if (cp < 0x80) {
        out[(*n)++] = (char)cp;
    } else if (cp < 0x800) {
        out[(*n)++] = (char)(0xC0 | (cp >> 6));
        out[(*n)++] = (char)(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        out[(*n)++] = (char)(0xE0 | (cp >> 12));
        out[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[(*n)++] = (char)(0x80 | (cp & 0x3F));
    } else {
        out[(*n)++] = (char)(0xF0 | (cp >> 18));
        out[(*n)++] = (char)(0x80 | ((cp >> 12) & 0x3F));
        out[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[(*n)++] = (char)(0x80 | (cp & 0x3F));
    }
    return 0;
}

/* At the opening quote. The decoded string is never longer than the
 * escaped one, so one allocation of the raw length suffices. */
static int parse_string(jp *p, char **out)
{
    size_t start = ++p->pos, end = start, n = 0;
    char *s;
    while (end < p->len && p->s[end] != '"') {
        if (p->s[end] == '\\')
            end++;
        end++;
    }
    if (end >= p->len) {
        p->pos = p->len;
        return jerr(p, "unterminated string");
    }
    s = malloc(end - start + 1);
    if (!s)
        return jerr(p, "out of memory");
    while (p->pos < end) {
        unsigned char c = (unsigned char)p->s[p->pos];
        if (c < 0x20) {
            free(s);
            return jerr(p, "control character in string");
        }
        if (c != '\\') {
            s[n++] = (char)c;
            p->pos++;
            continue;
        }
        p->pos++;
        c = (unsigned char)p->s[p->pos++];
        switch (c) {
        case '"': s[n++] = '"'; break;
        case '\\': s[n++] = '\\'; break;
        case '/': s[n++] = '/'; break;
        case 'b': s[n++] = '\b'; break;
        case 'f': s[n++] = '\f'; break;
        case 'n': s[n++] = '\n'; break;
        case 'r': s[n++] = '\r'; break;
        case 't': s[n++] = '\t'; break;
        case 'u': {
            unsigned cp, lo;
            if (hex4(p, &cp)) {
                free(s);
                return -1;
            }
            if (cp >= 0xD800 && cp <= 0xDBFF) {
                if (p->pos + 6 > end || p->s[p->pos] != '\\' || p->s[p->pos + 1] != 'u') {
                    free(s);
                    return jerr(p, "unpaired surrogate in \\u escape");
                }
                p->pos += 2;
                if (hex4(p, &lo) || lo < 0xDC00 || lo > 0xDFFF) {
                    free(s);
                    return jerr(p, "unpaired surrogate in \\u escape");
                }
                cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
                free(s);
                return jerr(p, "unpaired surrogate in \\u escape");
            } else if (cp == 0) {
                free(s);
                return jerr(p, "\\u0000 is not allowed (strings are C strings)");
            }
            put_utf8(s, &n, cp);
            break;
        }
        default:
            free(s);
            p->pos--;
            return jerr(p, "bad escape in string");
        }
    }
    s[n] = '\0';
    p->pos = end + 1;
    *out = s;
    return 0;
}

static int parse_number(jp *p, double *v)
{
    size_t i = p->pos;
    char buf[64];
    if (i < p->len && p->s[i] == '-')
        i++;
    if (i >= p->len || !(p->s[i] >= '0' && p->s[i] <= '9'))
        return jerr(p, "invalid number");
    if (p->s[i] == '0') {
        i++;
        if (i < p->len && p->s[i] >= '0' && p->s[i] <= '9')
            return jerr(p, "leading zero in number");
    } else {
        while (i < p->len && p->s[i] >= '0' && p->s[i] <= '9')
            i++;
    }
    if (i < p->len && p->s[i] == '.') {
        i++;
        if (i >= p->len || !(p->s[i] >= '0' && p->s[i] <= '9'))
            return jerr(p, "digit expected after the decimal point");
        while (i < p->len && p->s[i] >= '0' && p->s[i] <= '9')
            i++;
    }
    if (i < p->len && (p->s[i] == 'e' || p->s[i] == 'E')) {
        i++;
        if (i < p->len && (p->s[i] == '+' || p->s[i] == '-'))
            i++;
        if (i >= p->len || !(p->s[i] >= '0' && p->s[i] <= '9'))
            return jerr(p, "digit expected in the exponent");
        while (i < p->len && p->s[i] >= '0' && p->s[i] <= '9')
            i++;
    }
    if (i - p->pos >= sizeof buf)
        return jerr(p, "number too long");
    memcpy(buf, p->s + p->pos, i - p->pos);
    buf[i - p->pos] = '\0';
    *v = strtod(buf, NULL);
    if (!isfinite(*v))
        return jerr(p, "number out of range");
    p->pos = i;
    return 0;
}

static int parse_value(jp *p, gadpp_json *j, int depth);

static int parse_container(jp *p, gadpp_json *j, int depth, int is_obj)
{
    char close = is_obj ? '}' : ']';
    int cap = 0;
    p->pos++;
    j->type = is_obj ? GADPP_JSON_OBJECT : GADPP_JSON_ARRAY;
    ws(p);
    if (p->pos < p->len && p->s[p->pos] == close) {
        p->pos++;
        return 0;
    }
    for (;;) {
        gadpp_json *c;
        char *key = NULL;
        ws(p);
        if (is_obj) {
            if (p->pos >= p->len || p->s[p->pos] != '"')
                return jerr(p, p->pos < p->len && p->s[p->pos] == close ? "trailing comma" : "member name expected");
            if (parse_string(p, &key))
                return -1;
            ws(p);
            if (p->pos >= p->len || p->s[p->pos] != ':') {
                free(key);
                return jerr(p, "':' expected after a member name");
            }
            p->pos++;
            ws(p);
        } else if (p->pos < p->len && p->s[p->pos] == close) {
            return jerr(p, "trailing comma");
        }
        if (j->n == cap) {
            int ncap = cap ? cap * 2 : 4;
            gadpp_json *nc = realloc(j->child, (size_t)ncap * sizeof *nc);
            if (!nc) {
                free(key);
                return jerr(p, "out of memory");
            }
            j->child = nc;
            cap = ncap;
        }
        c = &j->child[j->n++];
        memset(c, 0, sizeof *c);
        c->key = key;
        if (parse_value(p, c, depth + 1))
            return -1;
        ws(p);
        if (p->pos >= p->len)
            return jerr(p, is_obj ? "unterminated object" : "unterminated array");
        if (p->s[p->pos] == ',') {
            p->pos++;
            continue;
        }
        if (p->s[p->pos] == close) {
            p->pos++;
            return 0;
        }
        return jerr(p, is_obj ? "',' or '}' expected" : "',' or ']' expected");
    }
}

static int parse_value(jp *p, gadpp_json *j, int depth)
{
    char c;
    if (depth > GADPP_JSON_MAX_DEPTH)
        return jerr(p, "nesting too deep");
    ws(p);
    if (p->pos >= p->len)
        return jerr(p, "value expected, found the end of the input");
    c = p->s[p->pos];
    if (c == '{' || c == '[')
        return parse_container(p, j, depth, c == '{');
    if (c == '"') {
        j->type = GADPP_JSON_STRING;
        return parse_string(p, &j->string);
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
        j->type = GADPP_JSON_NUMBER;
        return parse_number(p, &j->number);
    }
    if (p->len - p->pos >= 4 && !memcmp(p->s + p->pos, "true", 4)) {
        j->type = GADPP_JSON_BOOL;
        j->boolean = 1;
        p->pos += 4;
        return 0;
    }
    if (p->len - p->pos >= 5 && !memcmp(p->s + p->pos, "false", 5)) {
        j->type = GADPP_JSON_BOOL;
        p->pos += 5;
        return 0;
    }
    if (p->len - p->pos >= 4 && !memcmp(p->s + p->pos, "null", 4)) {
        j->type = GADPP_JSON_NULL;
        p->pos += 4;
        return 0;
    }
    return jerr(p, "unexpected character (not a JSON value)");
}

int gadpp_json_parse(const char *name, const char *buf, size_t len, gadpp_json **out, char *err, size_t errlen)
{
    jp p;
    gadpp_json *root;
    *out = NULL;
    memset(&p, 0, sizeof p);
    p.name = name ? name : "json";
    p.s = buf ? buf : "";
    p.len = buf ? len : 0;
    p.err = err;
    p.errlen = errlen;
    root = calloc(1, sizeof *root);
    if (!root)
        return jerr(&p, "out of memory");
    if (parse_value(&p, root, 0)) {
        gadpp_json_free(root);
        return -1;
    }
    ws(&p);
    if (p.pos != p.len) {
        gadpp_json_free(root);
        return jerr(&p, "trailing data after the JSON value");
    }
    *out = root;
    return 0;
}

int gadpp_json_load(const char *path, gadpp_json **out, char *err, size_t errlen)
{
    char *buf;
    size_t len;
    int rc;
    *out = NULL;
    if (gadpp_host_read_file(path, &buf, &len, err, errlen))
        return -1;
    rc = gadpp_json_parse(path, buf, len, out, err, errlen);
    free(buf);
    return rc;
}

const gadpp_json *gadpp_json_get(const gadpp_json *obj, const char *key)
{
    int i;
    if (!obj || obj->type != GADPP_JSON_OBJECT)
        return NULL;
    for (i = 0; i < obj->n; i++)
        if (obj->child[i].key && !strcmp(obj->child[i].key, key))
            return &obj->child[i];
    return NULL;
}

int gadpp_json_points(const gadpp_json *arr, gadpp_map_point **pts, char *err, size_t errlen)
{
    gadpp_map_point *p;
    int i;
    *pts = NULL;
    if (!arr || arr->type != GADPP_JSON_ARRAY)
        return gadpp_host_err(err, errlen, "json", 0, "expected an array of points");
    p = malloc((size_t)(arr->n ? arr->n : 1) * sizeof *p);
    if (!p)
        return gadpp_host_err(err, errlen, "json", 0, "out of memory");
    for (i = 0; i < arr->n; i++) {
        const gadpp_json *e = &arr->child[i], *x = NULL, *y = NULL;
        if (e->type == GADPP_JSON_ARRAY && e->n == 2) {
            x = &e->child[0];
            y = &e->child[1];
        } else if (e->type == GADPP_JSON_OBJECT) {
            x = gadpp_json_get(e, "x");
            y = gadpp_json_get(e, "y");
        }
        if (!x || !y || x->type != GADPP_JSON_NUMBER || y->type != GADPP_JSON_NUMBER) {
            free(p);
            return gadpp_host_err(err, errlen, "json", 0, "element %d is not a point ([x, y] or {\"x\":..,\"y\":..})", i);
        }
        p[i].x = x->number;
        p[i].y = y->number;
    }
    *pts = p;
    return arr->n;
}

void gadpp_json_write_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c == '\n')
            fputs("\\n", fp);
        else if (c == '\t')
            fputs("\\t", fp);
        else if (c == '\r')
            fputs("\\r", fp);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}

void gadpp_json_write_points(FILE *fp, const gadpp_map_point *pts, int n)
{
    int i;
    fputc('[', fp);
    for (i = 0; i < n; i++)
        fprintf(fp, "%s[%.17g,%.17g]", i ? "," : "", pts[i].x, pts[i].y);
    fputc(']', fp);
}
