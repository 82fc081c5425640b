/* boot_window.c - one sender's replay window across its restarts (boot_window.h). */
#include "boot_window.h"

#include <stdio.h>

int robot_boot_window_take(robot_boot_window *w, const gadpp_header_t *h, int *new_boot,
                           char *why, size_t whylen)
{
    int started = 0;
    if (!w->have_boot || h->boot_id != w->boot_id) {
        int k;
        for (k = 0; k < w->n_retired; k++)
            if (w->retired[k] == h->boot_id) {
                snprintf(why, whylen, "boot %lld was superseded by boot %lld",
                         (long long)h->boot_id, (long long)w->boot_id);
                return 0;
            }
        if (w->have_boot && h->utime < w->last_utime) {
            snprintf(why, whylen, "boot %lld at utime %lld is older than boot %lld (utime %lld)",
                     (long long)h->boot_id, (long long)h->utime, (long long)w->boot_id,
                     (long long)w->last_utime);
            return 0;
        }
        if (w->have_boot) {
            w->retired[w->retired_next] = w->boot_id;
            w->retired_next = (w->retired_next + 1) % ROBOT_BOOT_WINDOW_RETIRED;
            if (w->n_retired < ROBOT_BOOT_WINDOW_RETIRED)
                w->n_retired++;
        }
        w->have_boot = 1;
        w->boot_id = h->boot_id;
        started = 1;
    } else if (h->seq <= w->last_seq) {
        snprintf(why, whylen, "header.seq %lld not newer than %lld", (long long)h->seq,
                 (long long)w->last_seq);
        return 0;
    }
    w->last_seq = h->seq;
    if (h->utime > w->last_utime)
        w->last_utime = h->utime;
    if (new_boot)
        *new_boot = started;
    return 1;
}
