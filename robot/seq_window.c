/*
 * seq_window.c - see seq_window.h.
 */
#include "seq_window.h"

#include <stdio.h>

robot_seq_verdict robot_seq_window_admit(robot_seq_window *w, const gadpp_header_t *h,
                                         char *reason, size_t reason_len)
{
    robot_seq_verdict v = ROBOT_SEQ_NEWER;
    if (!w->have_boot || h->boot_id != w->boot_id) {
        /* Only forwards, to a boot never seen before: otherwise one message
         * of another boot would reopen the replay window of this one. */
        int k;
        for (k = 0; k < w->n_retired; k++)
            if (w->retired[k] == h->boot_id) {
                if (reason)
                    snprintf(reason, reason_len, "boot %lld was superseded by boot %lld",
                             (long long)h->boot_id, (long long)w->boot_id);
                return ROBOT_SEQ_REPLAY;
            }
        if (w->have_boot && h->utime < w->last_utime) {
            if (reason)
                snprintf(reason, reason_len, "boot %lld at utime %lld is older than boot %lld "
                         "(utime %lld)", (long long)h->boot_id, (long long)h->utime,
                         (long long)w->boot_id, (long long)w->last_utime);
            return ROBOT_SEQ_REPLAY;
        }
        if (w->have_boot) {
            w->retired[w->retired_next] = w->boot_id;
            w->retired_next = (w->retired_next + 1) % ROBOT_SEQ_RETIRED;
            if (w->n_retired < ROBOT_SEQ_RETIRED)
                w->n_retired++;
        }
        w->have_boot = 1;
        w->boot_id = h->boot_id;
        v = ROBOT_SEQ_NEW_BOOT;
    } else if (h->seq <= w->last_seq) {
        if (reason)
            snprintf(reason, reason_len, "header.seq %lld not newer than %lld",
                     (long long)h->seq, (long long)w->last_seq);
        return ROBOT_SEQ_REPLAY;
    }
    w->last_seq = h->seq;
    if (h->utime > w->last_utime)
        w->last_utime = h->utime;
    return v;
}
