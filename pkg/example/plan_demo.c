/*
 * plan_demo.c - the smallest program a user of an installed libgadpp
 * writes: a 20 m x 20 m field with a wall, one gadpp_plan around it.
 * make test-install builds it through pkg-config and through
 * find_package(gadpp) (CMakeLists.txt here) and runs both.
 * Exit 0 and a "plan:" line when a valid path was found.
 */
#include <stdio.h>
#include <stdlib.h>
#include <gadpp/gadpp.h>

#define SIDE 40  /* cells of 0.5 m */

int main(void)
{
    static uint8_t cells[SIDE * SIDE];
    static gadpp_plan_result result;
    gadpp_field field;
    gadpp_planner_config cfg;
    gadpp_vec2 origin = {0, 0}, start = {2, 10}, goal = {18, 10};
    void *ws;
    size_t ws_len;
    int ix, rc;

    if (gadpp_field_init(&field, cells, sizeof cells, SIDE, SIDE, GADPP_REAL(0.5), origin) != 0)
        return 1;
    for (ix = 5; ix < SIDE - 5; ix++)  /* a wall across the middle, open at both ends */
        gadpp_field_set(&field, SIDE / 2, ix, GADPP_CELL_STATIC);
    gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
    cfg.seed = 1;
    ws_len = gadpp_planner_workspace_size(&cfg, SIDE, SIDE);
    ws = malloc(ws_len);
    if (!ws)
        return 1;
    rc = gadpp_plan(&cfg, &field, start, goal, ws, ws_len, &result);
    free(ws);
    printf("libgadpp %s (%s, GADPP_PLAN_MAX_CTRL %d), workspace %zu B\n", gadpp_version(),
           GADPP_CONFIG_DOUBLE ? "double" : "float", GADPP_PLAN_MAX_CTRL, ws_len);
    if (rc != 0 || !result.valid) {
        printf("plan: failed: %s\n", gadpp_strerror(rc));
        return 1;
    }
    printf("plan: %d control points, length %.2f m (straight line 16 m, the wall forces a detour)\n",
           result.n_ctrl, (double)result.length);
    return result.length > 16 ? 0 : 1;
}
