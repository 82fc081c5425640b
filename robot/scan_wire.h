/*
 * scan_wire.h - robot_scan (scan.h) to and from scan_t (msgs/gadpp.lcm),
 * the one place the sweep's wire layout meets its C struct: the robot
 * process publishes its sweeps on GADPP_SCAN through it, and whatever reads
 * them back (a replay, the fuzz target) goes through the same checks.
 */
#ifndef ROBOT_SCAN_WIRE_H
#define ROBOT_SCAN_WIRE_H

#include <stddef.h>
#include <stdint.h>

#include "gadpp_scan_t.h"

#include "scan.h"

/// Fills m from s for publishing: sense_utime from s->t (microseconds,
/// rounded), ranges pointing into s (s must outlive m). The header is the
/// caller's. Returns 0, or -1 when s->n_ranges is outside 1..ROBOT_SCAN_MAX_BEAMS.
int robot_scan_to_msg(const robot_scan *s, gadpp_scan_t *m);

/// Decodes one encoded scan_t into *out: the wire pre-check first
/// (gadpp_msgs/msg_wire.h: exact length, counts within limits), so that
/// LCM's decoder never sees a malformed buffer, then the values as they
/// came (whether they make sense is the tracker's check). Returns 0, or -1
/// with a reason in why[whylen] (not a scan_t, truncated, too many beams;
/// an empty sweep decodes, for the tracker to refuse and count).
int robot_scan_from_bytes(const void *buf, size_t len, robot_scan *out, char *why,
                          size_t whylen);

#endif /* ROBOT_SCAN_WIRE_H */
