/*
 * runsvg.h - the picture of one run, drawn from its LCM log (runlog.h).
 */
#ifndef GADPP_SIMVIEW_RUNSVG_H
#define GADPP_SIMVIEW_RUNSVG_H

#include <stddef.h>

#include <gadpp_host/scenario.h>

#include "runlog.h"

/// Draws the run to `path` (SVG, px_wide pixels wide): the scenario's map,
/// the sensor nodes coloured by cluster (heads ringed, as their last
/// heartbeats said; the scenario's node lines when the log has none), each
/// obstacle's trajectory from the ground truth with its shape at a few
/// moments, every published path (older ones fainter, the last one's
/// control points as dots), the trajectory the robot drove (red rings
/// where its collision count rose, orange where it held still for over
/// 3 s), and a legend
/// with the figures in `st`; a run read without keys (r->keys NULL) gets
/// an "INSECURE" banner. Returns 0, or -1 with err set (unwritable
/// file). Allocates only inside the call; reentrant.
int sv_draw_run(const char *path, const gadpp_scenario *scn, const sv_run *r, const sv_stats *st,
                double px_wide, char *err, size_t errlen);

/// The same, and when `safety` is "oracle" (the robot's safety mode, from
/// its summary) a "REFERENCE" banner: its safety rule read the world's true
/// bodies. NULL or another mode: as sv_draw_run.
int sv_draw_run_safety(const char *path, const gadpp_scenario *scn, const sv_run *r,
                       const sv_stats *st, const char *safety, double px_wide, char *err,
                       size_t errlen);

#endif /* GADPP_SIMVIEW_RUNSVG_H */
