/*
 * error.h - error codes shared by every module of the core.
 *
 * As in littlefs: 0 is success, negative values are errors, positive values
 * (where a function says so) are counts.
 */
#ifndef GADPP_ERROR_H
#define GADPP_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

enum gadpp_error {
    GADPP_OK = 0,
    GADPP_ERR_INVAL = -1,   ///< an argument is out of its documented range, NaN or infinite
    GADPP_ERR_NOSPC = -2,   ///< a caller-provided buffer or workspace is too small
    GADPP_ERR_RANGE = -3,   ///< a point lies outside the field
    GADPP_ERR_BLOCKED = -4, ///< start or goal lies in an obstacle
    GADPP_ERR_NOPATH = -5,  ///< no valid path was found within the budget
    GADPP_ERR_LIMIT = -6,   ///< a compile-time capacity (GADPP_*_MAX) was exceeded
    /// A message's MAC does not match (gadpp_auth_verify). -16 since the
    /// code first lived in auth.h; logs and tests of older builds say -16.
    GADPP_ERR_AUTH = -16
};

/// Returns a static, human-readable name for an error code (every code
/// above has its own; other negative values give "unknown error",
/// positive ones "count"); never NULL. Reentrant.
const char *gadpp_strerror(int err);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_ERROR_H */
