/*
 * json.h - a small strict JSON reader (RFC 8259) and string writer for the
 * host tools: run files with paths and control points go in and out as JSON.
 *
 * The reader builds a tree the caller frees with gadpp_json_free. It rejects
 * trailing commas, comments, NaN, leading zeros, bad escapes, unpaired
 * surrogates, nesting deeper than GADPP_JSON_MAX_DEPTH and trailing data,
 * with "name:line:col: reason". Reentrant: no globals, no static state.
 */
#ifndef GADPP_HOST_JSON_H
#define GADPP_HOST_JSON_H

#include <stddef.h>
#include <stdio.h>
#include "map.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GADPP_JSON_MAX_DEPTH 64

typedef enum gadpp_json_type {
    GADPP_JSON_NULL = 0,
    GADPP_JSON_BOOL,
    GADPP_JSON_NUMBER,
    GADPP_JSON_STRING,
    GADPP_JSON_ARRAY,
    GADPP_JSON_OBJECT
} gadpp_json_type;

typedef struct gadpp_json {
    gadpp_json_type type;
    int boolean;                ///< GADPP_JSON_BOOL
    double number;              ///< GADPP_JSON_NUMBER
    char *string;               ///< GADPP_JSON_STRING, NUL-terminated UTF-8 (may hold no NUL)
    char *key;                  ///< member name when the parent is an object, else NULL
    int n;                      ///< children of an array or object
    struct gadpp_json *child;   ///< n children, in document order
} gadpp_json;

/// Parses buf[len]. Returns 0 and a new tree in *out, or -1 with the
/// position of the first error in err ("name:line:col: reason").
int gadpp_json_parse(const char *name, const char *buf, size_t len, gadpp_json **out,
                     char *err, size_t errlen);

/// Reads and parses a file. Returns 0 or -1 with err set.
int gadpp_json_load(const char *path, gadpp_json **out, char *err, size_t errlen);

/// Frees a tree from gadpp_json_parse/load. NULL-safe.
void gadpp_json_free(gadpp_json *j);

/// Member `key` of an object (the first if repeated), or NULL.
const gadpp_json *gadpp_json_get(const gadpp_json *obj, const char *key);

/// Reads an array of points, each `[x, y]` or `{"x": .., "y": ..}`, into a
/// new array (*pts, caller frees). Returns the count (>= 0), or -1 with err
/// naming the element that is not a point.
int gadpp_json_points(const gadpp_json *arr, gadpp_map_point **pts, char *err, size_t errlen);

/// Writes s as a JSON string literal (quotes and escapes) to fp.
void gadpp_json_write_string(FILE *fp, const char *s);

/// Writes `[[x,y],...]` with 17 significant digits (round-trips doubles).
void gadpp_json_write_points(FILE *fp, const gadpp_map_point *pts, int n);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_HOST_JSON_H */
