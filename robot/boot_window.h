/*
 * boot_window.h - one sender's replay window across its restarts: the rule
 * the robot applies to the base station's paths (path_accept.c) and to its
 * tracks (tracks_accept.c) alike.
 *
 * Within a boot, a message is new when its seq is newer than the last. A
 * new boot_id (the sender restarted: its seq starts over) is believed only
 * forwards: never a boot this window already saw superseded, and never one
 * whose header utime is older than the newest message of the current boot,
 * so that one recorded message of another boot cannot reopen a window.
 *
 * Plain C99, no heap; the caller owns the struct (zeroed: no boot yet).
 * Runs after the MAC check, so only authentic headers move it.
 */
#ifndef ROBOT_BOOT_WINDOW_H
#define ROBOT_BOOT_WINDOW_H

#include <stddef.h>
#include <stdint.h>

#include "gadpp_header_t.h"

#define ROBOT_BOOT_WINDOW_RETIRED 8

typedef struct robot_boot_window {
    int have_boot;
    int64_t boot_id, last_seq;
    int64_t last_utime;         ///< header utime of the newest message of the current boot
    int64_t retired[ROBOT_BOOT_WINDOW_RETIRED]; ///< boot ids superseded by a newer boot (a ring)
    int n_retired, retired_next;
} robot_boot_window;

/// Takes header h when it is newer than everything w has seen, and moves
/// the window: returns 1, with *new_boot (may be NULL) 1 when h started a
/// boot. Otherwise h is a replay: returns 0 with the reason in why and w
/// unchanged.
int robot_boot_window_take(robot_boot_window *w, const gadpp_header_t *h, int *new_boot,
                           char *why, size_t whylen);

#endif /* ROBOT_BOOT_WINDOW_H */
