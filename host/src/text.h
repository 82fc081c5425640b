/*
 * text.h - internal helpers shared by the host loaders: whole-file reads,
 * a line tokenizer over an in-memory buffer, strict number parsing and the
 * "name:line: reason" error format. Not installed; symbols carry the
 * gadpp_host_ prefix so that `nm -g` of the library shows one namespace.
 */
#ifndef GADPP_HOST_TEXT_H
#define GADPP_HOST_TEXT_H

#include <stddef.h>

/* Largest file a loader reads: far above any map we ship, low enough that a
 * wrong path (a device, a multi-GB log) fails cleanly instead of exhausting
 * memory. */
#define GADPP_HOST_MAX_FILE (256u * 1024u * 1024u)

/// Formats "name:line: msg" (line > 0) or "name: msg" (line <= 0) into err.
/// Always returns -1 so callers can `return gadpp_host_err(...)`.
int gadpp_host_err(char *err, size_t errlen, const char *name, int line,
                   const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/// Reads a whole file into a new NUL-terminated buffer (caller frees *buf).
/// Returns 0, or -1 with "path: reason" in err.
int gadpp_host_read_file(const char *path, char **buf, size_t *len, char *err, size_t errlen);

/// Line-by-line tokenizer over a buffer. Tokens point into a private,
/// NUL-terminated copy of the current line and are valid until the next call.
typedef struct gadpp_host_lines {
    const char *buf;
    size_t len, pos;
    int lineno;             ///< 1-based number of the current line
    int strip_comments;     ///< '#' starts a comment to the end of the line
    char *line;             ///< current line, without '\n' or a trailing '\r'
    size_t line_len, line_cap;
    char **tok;
    int ntok, tok_cap;
} gadpp_host_lines;

void gadpp_host_lines_init(gadpp_host_lines *L, const char *buf, size_t len, int strip_comments);
/// Advances to the next line and tokenizes it. Returns 1 for a line, 0 at
/// the end of the buffer, -1 on allocation failure, -2 when the line holds a
/// NUL byte (a binary file given as text).
int gadpp_host_lines_next(gadpp_host_lines *L);
void gadpp_host_lines_free(gadpp_host_lines *L);

/// Parses the whole token as a finite double. Returns 0, -1 when it is not a
/// number, -2 when it is NaN or infinite.
int gadpp_host_parse_double(const char *s, double *out);
/// Parses the whole token as a decimal integer in [lo, hi]. Returns 0, -1
/// when not an integer, -2 when out of range.
int gadpp_host_parse_int(const char *s, long lo, long hi, long *out);

/// Copies the file name of `path` without its directory and its last
/// extension into out[outlen] (truncating).
void gadpp_host_basename_noext(const char *path, char *out, size_t outlen);
/// Extension of `path` after the last '.' of its file name, as written, or "".
const char *gadpp_host_ext(const char *path);

/// Covers the blocked cells (non-zero bytes) of a w x h row-major grid with
/// disjoint rectangles: horizontal runs, each grown down over the rows that
/// repeat it exactly. Calls fn(ctx, c0, r0, c1, r1) for cells [c0..c1] x
/// [r0..r1] inclusive. Returns 0, or -1 when out of memory.
int gadpp_host_grid_rects(const unsigned char *grid, int w, int h,
                          void (*fn)(void *ctx, int c0, int r0, int c1, int r1), void *ctx);

#endif /* GADPP_HOST_TEXT_H */
