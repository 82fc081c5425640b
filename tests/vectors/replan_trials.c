/*
 * replan_trials.c - warm replans on the vectors' 100 m field (make
 * replan-trials): 40 trials, five plan seeds times eight poses, the robot
 * 10-45 % along the first path and a 2.5 m disc dropped 20 % further on,
 * as the vectors' replan does once. Prints each replan's validity, length,
 * generations and evaluations, and the sum of the lengths: run it at two
 * commits to see what a change to the replan costs in path length.
 */
/* The field, the run helpers and the heading rule are vectors.c's own;
 * its main is renamed out of the way. */
int vectors_main(void);
#define main vectors_main
#include "vectors.c"
#undef main

int main(void)
{
    gadpp_planner_config cfg;
    gadpp_field f;
    double sum = 0.0;
    int t, valid = 0;
    for (t = 0; t < 40; t++) {
        gadpp_curve c;
        gadpp_real pieces, a = GADPP_REAL(0.1) + GADPP_REAL(0.05) * (gadpp_real)(t % 8);
        gadpp_vec2 here, ahead, blocked;
        gadpp_pose pose;
        if (build_bs_field(&f) != 0)
            return 1;
        gadpp_planner_default_config(&cfg, GADPP_MODE_DEFAULT);
        cfg.population = 32;
        cfg.seed = 7u + (uint32_t)(t / 8);
        if (run_plan("trial.plan", &cfg, &f, v2(GADPP_REAL(5.5), GADPP_REAL(5.5)),
                     v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), 0) != 0)
            return 1;
        plan_prev = plan_out;
        c = gadpp_plan_curve(&plan_prev);
        pieces = (gadpp_real)gadpp_curve_pieces(&c);
        here = gadpp_curve_eval(&c, pieces * a);
        ahead = gadpp_curve_eval(&c, pieces * a + GADPP_REAL(0.05));
        blocked = gadpp_curve_eval(&c, pieces * (a + GADPP_REAL(0.2)));
        pose.p = here;
        pose.heading = compass_heading(v2(ahead.x - here.x, ahead.y - here.y));
        (void)gadpp_field_fill_circle(&f, blocked, GADPP_REAL(2.5), GADPP_CELL_DYNAMIC);
        (void)run_plan_from("trial.replan", &cfg, &f, pose.p, &pose,
                            v2(GADPP_REAL(94.5), GADPP_REAL(94.5)), &plan_prev, 0);
        fprintf(stderr, "trial %2d valid %d length %.4f generations %d evaluations %ld\n", t,
                plan_out.valid, (double)plan_out.length, plan_out.generations, plan_out.evaluations);
        sum += (double)plan_out.length;
        valid += plan_out.valid;
    }
    fprintf(stderr, "replans 40, valid %d, sum of lengths %.4f m\n", valid, sum);
    return 0;
}
