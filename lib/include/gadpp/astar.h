/*
 * astar.h - grid A* in the portable core: the baseline the GA is compared
 * with, and the guide of the planner's default mode.
 *
 * 8-connected, straight steps cost 1 cell and diagonal steps sqrt(2); a
 * diagonal step needs both orthogonal neighbours free (no corner cutting),
 * as in the MovingAI benchmarks. Costs are kept as integers (straight 408,
 * diagonal 577: 577/408 = sqrt(2) to 1.5e-6), so the search order never
 * depends on float rounding, and the reported length is computed once from
 * the integer counts of straight and diagonal steps of the path found, not
 * accumulated step by step.
 *
 * No heap: the caller provides one buffer (gadpp_astar_workspace_size); per
 * cell it holds the cost and a closed bit in 3 bytes (grids up to ~14500
 * cells) or 4 bytes, the parent being recomputed from the costs, and the open
 * list is a binary heap of (f, cell) pairs whose capacity the caller
 * chooses. Stale heap entries are dropped lazily and compacted away when the
 * heap fills, so a capacity of width*height can never run out; smaller
 * capacities save RAM on a microcontroller and fail cleanly with
 * GADPP_ERR_NOSPC when the open list outgrows them.
 */
#ifndef GADPP_ASTAR_H
#define GADPP_ASTAR_H

#include <stddef.h>
#include <stdint.h>
#include "real.h"
#include "field.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Integer step costs (see above).
#define GADPP_ASTAR_STRAIGHT 408u
#define GADPP_ASTAR_DIAGONAL 577u

/// A search over one grid. Plain struct: declare it anywhere; its pointers
/// point into the caller's workspace, which must outlive it.
typedef struct gadpp_astar {
    const gadpp_field *field;  ///< not owned, not modified
    uint8_t mask;              ///< cell bits that block
    uint8_t *node;             ///< width*height nodes of node_bytes each, in the workspace
    int node_bytes;            ///< 3 or 4
    uint32_t *heap;            ///< 2 words per open-list entry
    int heap_cap;
    int heap_len;
    int start;                 ///< row-major cell index, -1 before a search
    int goal;
    long expanded;             ///< cells closed by the last search
} gadpp_astar;

/// What a successful search found.
typedef struct gadpp_astar_stats {
    long straight;             ///< straight steps on the path
    long diagonal;             ///< diagonal steps on the path
    gadpp_real length;         ///< metres: (straight + diagonal*sqrt 2) * resolution
    long expanded;             ///< cells closed
    int n_cells;               ///< cells on the path, start and goal included
} gadpp_astar_stats;

/// Workspace bytes for a width x height grid with an open list of
/// `open_max` entries (0 = width*height, which never runs out). Returns 0
/// for non-positive sizes. Reentrant.
size_t gadpp_astar_workspace_size(int width, int height, int open_max);

/// Binds a search to `field` (cells blocked where cell & mask != 0) and to
/// the workspace. Returns 0, GADPP_ERR_INVAL (NULL pointer, mask 0, bad
/// field, open_max < 0) or GADPP_ERR_NOSPC (workspace too small).
int gadpp_astar_init(gadpp_astar *a, const gadpp_field *field, uint8_t mask,
                     int open_max, void *workspace, size_t workspace_len);

/// Shortest path from cell (sx, sy) to cell (gx, gy). Returns 0 with *st
/// filled (st may be NULL), GADPP_ERR_RANGE (a cell outside the grid),
/// GADPP_ERR_BLOCKED (start or goal blocked), GADPP_ERR_NOPATH (goal not
/// reachable), GADPP_ERR_NOSPC (open list full after compaction) or
/// GADPP_ERR_LIMIT (a cost beyond 2^31: paths longer than ~3.7 million steps).
/// Can be called again on the same struct; each call starts afresh.
int gadpp_astar_search(gadpp_astar *a, int sx, int sy, int gx, int gy,
                       gadpp_astar_stats *st);

/// Parent of `cell` on the last search's tree (row-major index), or -1 for
/// the start cell and for cells the search never closed. Walking parents
/// from the goal yields the path backwards in O(1) memory; each call looks
/// at the 8 neighbours.
int gadpp_astar_parent(const gadpp_astar *a, int cell);

/// Copies the path of the last successful search, start first, as row-major
/// cell indices into out[0..cap-1]. Returns the number of cells, or
/// GADPP_ERR_NOSPC when more than `cap` are needed (nothing useful is then
/// in out), or GADPP_ERR_NOPATH when the last search found none.
int gadpp_astar_path(const gadpp_astar *a, int32_t *out, int cap);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_ASTAR_H */
