/*
 * scan_wire.c - robot_scan <-> scan_t (see scan_wire.h).
 */
#include "scan_wire.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gadpp_msgs/msg_wire.h>

int robot_scan_to_msg(const robot_scan *s, gadpp_scan_t *m)
{
    if (s->n_ranges < 1 || s->n_ranges > ROBOT_SCAN_MAX_BEAMS)
        return -1;
    m->sense_utime = (int64_t)llround(s->t * 1e6);
    m->x = s->x;
    m->y = s->y;
    m->heading = s->heading;
    m->angle_min = (float)s->angle_min;
    m->angle_step = (float)s->angle_step;
    m->range_max = (float)s->range_max;
    m->n_ranges = (int16_t)s->n_ranges;
    m->ranges = (float *)s->ranges; /* the generated struct has no const */
    return 0;
}

int robot_scan_from_bytes(const void *buf, size_t len, robot_scan *out, char *why,
                          size_t whylen)
{
    gadpp_wire_why w;
    gadpp_scan_t m;
    if (!gadpp_msg_wire_check(GADPP_MSG_SCAN, buf, len, &w)) {
        snprintf(why, whylen, "scan_t: %s", w.text);
        return -1;
    }
    /* The check leaves the decoder nothing to fail on (msg_wire.h). */
    if (gadpp_scan_t_decode(buf, 0, (int)len, &m) != (int)len) {
        snprintf(why, whylen, "scan_t: the decoder refused a buffer the wire check passed");
        return -1;
    }
    /* An empty sweep decodes: refusing it is the tracker's check, counted
     * with the others there. More beams than the struct holds cannot be
     * copied (the wire limit is the same today: this guards a change). */
    if (m.n_ranges < 0 || m.n_ranges > ROBOT_SCAN_MAX_BEAMS) {
        snprintf(why, whylen, "scan_t.n_ranges = %d, expected 0..%d", m.n_ranges,
                 ROBOT_SCAN_MAX_BEAMS);
        gadpp_scan_t_decode_cleanup(&m);
        return -1;
    }
    out->t = (double)m.sense_utime / 1e6;
    out->x = m.x;
    out->y = m.y;
    out->heading = m.heading;
    out->angle_min = m.angle_min;
    out->angle_step = m.angle_step;
    out->range_max = m.range_max;
    out->n_ranges = m.n_ranges;
    if (m.n_ranges > 0)
        memcpy(out->ranges, m.ranges, sizeof out->ranges[0] * (size_t)m.n_ranges);
    gadpp_scan_t_decode_cleanup(&m);
    return 0;
}
