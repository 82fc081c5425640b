/*
 * plan_job.h - one planning job as the tools run it: a map file turned into
 * a field, a GA plan on it, and the project's measures of the result.
 * Shared by gadpp-plan and the benchmark so that both report the same
 * numbers for the same run (the measures themselves live in gadpp/metrics.h).
 *
 * Host code: allocates with malloc, never prints; errors come back as a
 * message in the caller's buffer. Not thread-safe per job; no globals.
 */
#ifndef PJ_PLAN_JOB_H
#define PJ_PLAN_JOB_H

#include <stddef.h>
#include <gadpp/planner.h>
#include <gadpp_host/map.h>

/// A loaded map and its rasterised field (same frame: the map's own units).
typedef struct pj_map {
    gadpp_map map;
    gadpp_field field;          ///< cells owned (malloc)
} pj_map;

/// Loads `path` and rasterises it at `resolution` map units per cell (<= 0:
/// the map's own; a MovingAI grid accepts only its own, 1). Returns 0, or -1
/// with err naming the file or the problem; *pm then holds nothing to free.
int pj_map_load(pj_map *pm, const char *path, double resolution, char *err, size_t errlen);
void pj_map_free(pj_map *pm);

/// Checks that p lies inside the field and on a cell that is not static
/// obstacle. `what` ("start", "goal") names the point in the message.
/// Returns 0 or -1 with err set.
int pj_point_check(const pj_map *pm, const char *what, gadpp_vec2 p, char *err, size_t errlen);

/// A plan and its measures. Lengths in map units, curvature per map unit.
typedef struct pj_result {
    int rc;                     ///< gadpp_plan's return code (0: found)
    gadpp_plan_result plan;     ///< the planner's result (best attempt when rc != 0)
    double time_ms;             ///< wall time of gadpp_plan alone
    double cpu_ms;              ///< CPU time of the calling thread in gadpp_plan (immune to other load)
    size_t workspace_bytes;     ///< gadpp_planner_workspace_size for this field
    double length;              ///< gadpp_metric_length
    double grid_length;         ///< gadpp_metric_grid_length, cells
    double smoothness;          ///< gadpp_metric_smoothness, integral of kappa^2 ds
    double max_curvature;       ///< gadpp_metric_max_curvature
    double min_clearance;       ///< gadpp_metric_min_clearance to static cells
    gadpp_vec2 *path;           ///< dense polyline of the curve (malloc), start first
    int n_path;
    double path_tol;            ///< chord-to-curve tolerance the polyline keeps
} pj_result;

/// Plans from start to goal with `cfg` (defaults resolved by the planner)
/// and measures the result. The polyline keeps every chord within 1% of the
/// robot radius of the curve, or 1% of a cell when the radius is 0.
/// Returns 0 when a plan was found; -1 with err set otherwise (out->rc says
/// why: a gadpp error code, or 0 with out of memory); out is always safe to
/// pass to pj_result_free afterwards.
int pj_plan(const pj_map *pm, const gadpp_planner_config *cfg, gadpp_vec2 start,
            gadpp_vec2 goal, pj_result *out, char *err, size_t errlen);
void pj_result_free(pj_result *r);

/// Monotonic wall clock in milliseconds (for timing in the tools).
double pj_now_ms(void);

/// CPU time of the calling thread in milliseconds: on a shared machine this
/// is what a computation costs, whatever else runs.
double pj_cpu_ms(void);

#endif /* PJ_PLAN_JOB_H */
