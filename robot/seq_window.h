/*
 * seq_window.h - the replay rule every message to the robot passes: one
 * sender's header.seq must grow within a boot, and a new boot_id is
 * believed only forwards.
 *
 * A new boot_id (the sender restarted; its seq starts over) is taken only
 * for a boot never seen before whose utime is not older than the newest
 * message of the current boot; otherwise it is a late or replayed message
 * of an earlier boot. The boots a newer one superseded are remembered (the
 * last ROBOT_SEQ_RETIRED), so one old message cannot reopen their window.
 *
 * Used for paths (path_accept.c) and the base station's tracks (sim.c).
 * Plain C, no heap; one window per sender.
 */
#ifndef ROBOT_SEQ_WINDOW_H
#define ROBOT_SEQ_WINDOW_H

#include <stddef.h>
#include <stdint.h>

#include "gadpp_header_t.h"

#define ROBOT_SEQ_RETIRED 8

typedef struct robot_seq_window {
    int have_boot;
    int64_t boot_id, last_seq;
    int64_t last_utime;         ///< header utime of the newest message of the current boot
    int64_t retired[ROBOT_SEQ_RETIRED]; ///< boot ids superseded by a newer boot (a ring)
    int n_retired, retired_next;
} robot_seq_window;

/// The verdict of robot_seq_window_admit.
typedef enum robot_seq_verdict {
    ROBOT_SEQ_NEWER = 0,        ///< the next message of the current boot
    ROBOT_SEQ_NEW_BOOT = 1,     ///< the first of a new boot: per-boot state starts over
    ROBOT_SEQ_REPLAY = -1       ///< not newer, or of a superseded or older boot
} robot_seq_verdict;

/// Judges header `h` and, unless it is a replay, records its seq and utime.
/// On ROBOT_SEQ_REPLAY writes why into reason (when reason is not NULL).
robot_seq_verdict robot_seq_window_admit(robot_seq_window *w, const gadpp_header_t *h,
                                         char *reason, size_t reason_len);

#endif /* ROBOT_SEQ_WINDOW_H */
