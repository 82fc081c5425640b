/*
 * text.c - file reading, tokenizing and number parsing for the loaders.
 */
#include "text.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int gadpp_host_err(char *err, size_t errlen, const char *name, int line, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (!err || errlen == 0)
        return -1;
    if (line > 0)
        n = snprintf(err, errlen, "%s:%d: ", name ? name : "?", line);
    else
        n = snprintf(err, errlen, "%s: ", name ? name : "?");
    if (n < 0 || (size_t)n >= errlen)
        return -1;
    va_start(ap, fmt);
    vsnprintf(err + n, errlen - (size_t)n, fmt, ap);
    va_end(ap);
    return -1;
}

int gadpp_host_read_file(const char *path, char **buf, size_t *len, char *err, size_t errlen)
{
    FILE *fp;
    struct stat st;
    char *b = NULL;
    size_t cap = 0, n = 0;

    *buf = NULL;
    *len = 0;
    if (!path || !*path)
        return gadpp_host_err(err, errlen, "(null)", 0, "no file name given");
    fp = fopen(path, "rb");
    if (!fp)
        return gadpp_host_err(err, errlen, path, 0, "cannot open: %s", strerror(errno));
    /* A directory opens fine on Linux and reads as EISDIR: name it plainly. */
    if (fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(fp);
        return gadpp_host_err(err, errlen, path, 0, "is a directory, not a file");
    }
    for (;;) {
        size_t got;
        if (n + 4096 + 1 > cap) {
            size_t ncap = cap ? cap * 2 : 65536;
            char *nb;
            if (ncap > GADPP_HOST_MAX_FILE + 1)
                ncap = GADPP_HOST_MAX_FILE + 1;
            if (n + 1 >= ncap) {
                free(b);
                fclose(fp);
                return gadpp_host_err(err, errlen, path, 0, "file larger than %u bytes",
                                      (unsigned)GADPP_HOST_MAX_FILE);
            }
            nb = realloc(b, ncap);
            if (!nb) {
                free(b);
                fclose(fp);
                return gadpp_host_err(err, errlen, path, 0, "out of memory reading the file");
            }
            b = nb;
            cap = ncap;
        }
        got = fread(b + n, 1, cap - n - 1, fp);
        n += got;
        if (got == 0) {
            if (ferror(fp)) {
                int e = errno;
                free(b);
                fclose(fp);
                return gadpp_host_err(err, errlen, path, 0, "read error: %s", strerror(e));
            }
            break;
        }
    }
    fclose(fp);
    b[n] = '\0';
    *buf = b;
    *len = n;
    return 0;
}

void gadpp_host_lines_init(gadpp_host_lines *L, const char *buf, size_t len, int strip_comments)
{
    memset(L, 0, sizeof *L);
    L->buf = buf;
    L->len = len;
    L->strip_comments = strip_comments;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

int gadpp_host_lines_next(gadpp_host_lines *L)
{
    size_t start, end, n, i;
    char *p;

    if (L->pos >= L->len)
        return 0;
    start = L->pos;
    end = start;
    while (end < L->len && L->buf[end] != '\n')
        end++;
    L->pos = end < L->len ? end + 1 : end;
    L->lineno++;
    n = end - start;
    if (n > 0 && L->buf[start + n - 1] == '\r')
        n--;
    if (memchr(L->buf + start, '\0', n))
        return -2;
    if (n + 1 > L->line_cap) {
        size_t ncap = n + 64;
        char *nl = realloc(L->line, ncap);
        if (!nl)
            return -1;
        L->line = nl;
        L->line_cap = ncap;
    }
    memcpy(L->line, L->buf + start, n);
    L->line[n] = '\0';
    L->line_len = n;

    /* Tokens live in a second copy so that L->line keeps the raw text (the
     * MovingAI rows are read raw). */
    if (2 * n + 2 > L->line_cap) {
        char *nl = realloc(L->line, 2 * n + 2);
        if (!nl)
            return -1;
        L->line = nl;
        L->line_cap = 2 * n + 2;
    }
    p = L->line + n + 1;
    memcpy(p, L->line, n + 1);
    if (L->strip_comments) {
        char *hash = strchr(p, '#');
        if (hash)
            *hash = '\0';
    }
    L->ntok = 0;
    i = 0;
    while (p[i]) {
        while (p[i] && is_space(p[i]))
            i++;
        if (!p[i])
            break;
        if (L->ntok == L->tok_cap) {
            int ncap = L->tok_cap ? L->tok_cap * 2 : 16;
            char **nt = realloc(L->tok, (size_t)ncap * sizeof *nt);
            if (!nt)
                return -1;
            L->tok = nt;
            L->tok_cap = ncap;
        }
        L->tok[L->ntok++] = p + i;
        while (p[i] && !is_space(p[i]))
            i++;
        if (p[i])
            p[i++] = '\0';
    }
    return 1;
}

void gadpp_host_lines_free(gadpp_host_lines *L)
{
    free(L->line);
    free(L->tok);
    L->line = NULL;
    L->tok = NULL;
    L->line_cap = 0;
    L->tok_cap = 0;
    L->ntok = 0;
}

int gadpp_host_parse_double(const char *s, double *out)
{
    char *end;
    double v;
    if (!s || !*s)
        return -1;
    /* strtod accepts hex floats and "infinity"; a map file is decimal, so
     * accept only what a person would write. */
    if (strpbrk(s, "xXpP"))
        return -1;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0')
        return -1;
    if (isnan(v) || isinf(v))
        return -2;
    if (errno == ERANGE && (v > 1.0 || v < -1.0))
        return -2;
    *out = v;
    return 0;
}

int gadpp_host_parse_int(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v;
    if (!s || !*s)
        return -1;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end != '\0')
        return -1;
    if (errno == ERANGE || v < lo || v > hi)
        return -2;
    *out = v;
    return 0;
}

void gadpp_host_basename_noext(const char *path, char *out, size_t outlen)
{
    const char *b = strrchr(path, '/');
    const char *dot;
    size_t n;
    b = b ? b + 1 : path;
    dot = strrchr(b, '.');
    n = dot && dot != b ? (size_t)(dot - b) : strlen(b);
    if (outlen == 0)
        return;
    if (n >= outlen)
        n = outlen - 1;
    memcpy(out, b, n);
    out[n] = '\0';
}

const char *gadpp_host_ext(const char *path)
{
    const char *b = strrchr(path, '/');
    const char *dot;
    b = b ? b + 1 : path;
    dot = strrchr(b, '.');
    return dot && dot != b ? dot + 1 : "";
}

int gadpp_host_grid_rects(const unsigned char *grid, int w, int h,
                          void (*fn)(void *ctx, int c0, int r0, int c1, int r1), void *ctx)
{
    unsigned char *done;
    int r, c;
    if (w <= 0 || h <= 0)
        return 0;
    done = calloc((size_t)w * (size_t)h, 1);
    if (!done)
        return -1;
#define AT(rr, cc) ((size_t)(rr) * (size_t)w + (size_t)(cc))
    for (r = 0; r < h; r++) {
        for (c = 0; c < w; c++) {
            int c1, r1, rr, cc;
            if (!grid[AT(r, c)] || done[AT(r, c)])
                continue;
            c1 = c;
            while (c1 + 1 < w && grid[AT(r, c1 + 1)] && !done[AT(r, c1 + 1)])
                c1++;
            r1 = r;
            for (;;) {
                int ok = r1 + 1 < h;
                for (cc = c; ok && cc <= c1; cc++)
                    ok = grid[AT(r1 + 1, cc)] && !done[AT(r1 + 1, cc)];
                /* Only rows whose run has exactly these ends: a longer run
                 * below starts its own rectangle instead of being cut up. */
                if (ok && c > 0 && grid[AT(r1 + 1, c - 1)] && !done[AT(r1 + 1, c - 1)])
                    ok = 0;
                if (ok && c1 + 1 < w && grid[AT(r1 + 1, c1 + 1)])
                    ok = 0;
                if (!ok)
                    break;
                r1++;
            }
            for (rr = r; rr <= r1; rr++)
                for (cc = c; cc <= c1; cc++)
                    done[AT(rr, cc)] = 1;
            fn(ctx, c, r, c1, r1);
        }
    }
#undef AT
    free(done);
    return 0;
}
