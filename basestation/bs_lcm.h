/*
 * bs_lcm.h - the base station on the LCM bus: the one place that knows
 * about sockets and channels. bs_node.h decides; this moves its bytes.
 *
 * Host code. One per process, like bs_node.
 */
#ifndef BS_LCM_H
#define BS_LCM_H

#include <stddef.h>

#include <gadpp_host/simclock.h>

#include "bs_node.h"

/// The process: subscribes on `url` (NULL: GADPP_LCM_URL_DEFAULT) until
/// *stop becomes non-zero or duration_s of wall time pass (0: no limit).
/// Calls tick(tick_ctx) (when not NULL) between batches of messages, at
/// least every 20 ms of wall time: the process's own work outside the
/// node, such as reloading its keys on SIGHUP. Returns 0, or -1 when LCM
/// cannot start (message in err).
int bs_lcm_run(bs_node *n, const char *url, const gadpp_simclock *clock, double duration_s,
               volatile int *stop, void (*tick)(void *ctx), void *tick_ctx, char *err,
               size_t errlen);

#endif /* BS_LCM_H */
