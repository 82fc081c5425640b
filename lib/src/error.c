/* error.c - names of the core's error codes. */
#include <gadpp/error.h>

const char *gadpp_strerror(int err)
{
    switch (err) {
    case GADPP_OK: return "ok";
    case GADPP_ERR_INVAL: return "invalid argument";
    case GADPP_ERR_NOSPC: return "buffer or workspace too small";
    case GADPP_ERR_RANGE: return "point outside the field";
    case GADPP_ERR_BLOCKED: return "start or goal inside an obstacle";
    case GADPP_ERR_NOPATH: return "no valid path found";
    case GADPP_ERR_LIMIT: return "compile-time capacity exceeded";
    case GADPP_ERR_AUTH: return "message authentication failed";
    default: return err > 0 ? "count" : "unknown error";
    }
}
