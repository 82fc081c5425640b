/*
 * bs_m4link.h - the host end of the base station's link to its planner on
 * the emulated Cortex-M4F (basestation/m4/bs_m4_main.c under QEMU, its UART0
 * on a unix socket: -serial unix:PATH,server=on,wait=off). One request, one
 * reply (bs_link.h), answered within a timeout.
 *
 * What a failure does (bs_plan.c): the plan is made by the host planner
 * instead, on the same inputs, and counted as a fallback with its reason
 * in the summary's "m4" object. The host planner gives the same curve bit
 * for bit (the vectors test and tests/sim/bs_m4.sh check it), so the robot
 * gets the path it would have got; the fallback only costs the figure. A
 * link that closed (QEMU gone) is not tried again.
 *
 * Host code; one link per process; not reentrant.
 */
#ifndef BS_M4LINK_H
#define BS_M4LINK_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <gadpp/planner.h>

/// Why a request to the M4 failed.
typedef enum bs_m4_err {
    BS_M4_OK = 0,
    BS_M4_TIMEOUT,     ///< no valid reply within the timeout (a corrupt reply ends here too)
    BS_M4_CLOSED,      ///< the socket closed or failed: QEMU is gone
    BS_M4_REFUSED,     ///< the M4 answered with an error frame (it could not take the request)
    BS_M4_BAD_REPLY,   ///< a reply with a good CRC that did not decode
    BS_M4_TOO_BIG,     ///< the request outgrew the link's buffer
    BS_M4_N_ERR
} bs_m4_err;

/// Name of a bs_m4_err, for logs and the summary.
const char *bs_m4_err_name(bs_m4_err e);

#define BS_M4_MAX_SAMPLES 4096

typedef struct bs_m4link {
    int fd;                 ///< -1: closed
    double timeout_s;
    uint32_t seq;
    long requests, answered, by_err[BS_M4_N_ERR];
    long crc_errors;        ///< replies dropped for a bad CRC
    int n_insns;
    double insns[BS_M4_MAX_SAMPLES];  ///< instructions per answered request
    uint32_t max_stack;     ///< largest stack the M4 reported, bytes
} bs_m4link;

/// Connects to the QEMU serial socket at path, trying for up to wait_s
/// seconds, and waits for the board's ready frame. timeout_s bounds each
/// reply [10]. Returns 0, or -1 with the reason in err.
int bs_m4link_open(bs_m4link *l, const char *path, double wait_s, double timeout_s, char *err,
                   size_t errlen);

/// Plans on the M4: gadpp_replan (replan = 1, warm-started from prev, may
/// be NULL) or gadpp_plan from pose.p, with cfg (its should_stop is not
/// sent). Returns BS_M4_OK with *rc the planner's return code and *res its
/// result, or the reason it failed (with err filled; *res untouched).
bs_m4_err bs_m4link_plan(bs_m4link *l, int replan, const gadpp_planner_config *cfg,
                         const gadpp_field *f, gadpp_pose pose, gadpp_vec2 goal,
                         const gadpp_plan_result *prev, gadpp_plan_result *res, int *rc,
                         char *err, size_t errlen);

/// The "m4" object of the summary (no trailing comma): requests, answered,
/// fallbacks by reason, instructions and emulated ms at 168 MHz (n, median,
/// p95, max, mean), the largest stack.
void bs_m4link_write_summary(const bs_m4link *l, FILE *f);

void bs_m4link_close(bs_m4link *l);

#endif /* BS_M4LINK_H */
