/*
 * ompl_log.h - gadpp-bench-plan's runs as OMPL benchmark logs, the text
 * format that OMPL's scripts/ompl_benchmark_statistics.py turns into a
 * database for Planner Arena (its grammar: OMPL's doc/markdown/benchmark.md,
 * "The benchmark logfile format"). One log per experiment (a map at one
 * robot radius); each planning mode is a planner, each seed a run.
 *
 * Host code (malloc, files). Runs are kept until ompl_log_close writes the
 * logs, because a planner's section starts with its run count. Not
 * thread-safe.
 */
#ifndef GADPP_OMPL_LOG_H
#define GADPP_OMPL_LOG_H

#include <stddef.h>
#include "../tools/plan/plan_job.h"

typedef struct ompl_log ompl_log;

/// Starts collecting runs for logs in folder `dir` (which must exist).
/// Returns the collector, or NULL with err set.
ompl_log *ompl_log_open(const char *dir, char *err, size_t errlen);

/// Records one run: `experiment` (the map's name) at robot `radius` (map
/// units), planner mode `mode` ("default", "paper"), GA `seed`, its result
/// (ok: a path was found), collision_free: the bench's clearance check
/// passed, cell: the field's cell size. A NULL L does nothing (callers
/// need no test). Returns 0, or -1 when out of memory.
int ompl_log_add(ompl_log *L, const char *experiment, double radius, const char *mode,
                 unsigned seed, const pj_result *r, int ok, int collision_free, double cell);

/// Writes DIR/<experiment>_r<radius>.log for every experiment, in the order
/// first seen, frees L (NULL is fine) and returns the number of logs
/// written, or -1 with err set (the logs before the failure stay).
int ompl_log_close(ompl_log *L, char *err, size_t errlen);

#endif /* GADPP_OMPL_LOG_H */
