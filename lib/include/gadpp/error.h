/*
 * error.h - error codes shared by every module of the core.
 *
 * As in littlefs: 0 is success, negative values are errors, positive values
 * (where a function says so) are counts.
 */
#ifndef GADPP_ERROR_H
#define GADPP_ERROR_H

enum gadpp_error {
    GADPP_OK = 0,
    GADPP_ERR_INVAL = -1,   ///< an argument is out of its documented range, NaN or infinite
    GADPP_ERR_NOSPC = -2,   ///< a caller-provided buffer or workspace is too small
    GADPP_ERR_RANGE = -3,   ///< a point lies outside the field
    GADPP_ERR_BLOCKED = -4, ///< start or goal lies in an obstacle
    GADPP_ERR_NOPATH = -5,  ///< no valid path was found within the budget
    GADPP_ERR_LIMIT = -6    ///< a compile-time capacity (GADPP_*_MAX) was exceeded
};

/// Returns a static, human-readable name for an error code; never NULL.
/// Reentrant.
const char *gadpp_strerror(int err);

#endif /* GADPP_ERROR_H */
