#!/usr/bin/env bash
# fault_basestation_lost.sh - kill -9 of the base station 10 s into the
# paper's 50 m run, never restarted. Nobody replans or re-sends the plan
# in use for the rest of the run, so the robot's path goes stale
# (--path-timeout, 2.5 s after the last refresh) and it holds where it is,
# under its on-board safety rule, until the scenario's time runs out. It
# must not collide, must hold for a stale path for most of what is left of
# the run, and must end in a safe stop that the summary reports.
set -u
. "$(dirname "$0")/fault_lib.sh"
# Once the base station is gone nothing can give the robot a clear path:
# the reaction is not measurable after the kill, so it is not checked
# (the robot's hold on its stale path is, below). The latency is the base
# station's own figure, in the summary it writes at exit: killed with
# SIGKILL it writes none, so there is no latency to check either.
FAULT_REACT_P95_S=
FAULT_LAT_MEDIAN_MS= FAULT_LAT_P95_MS=
fault_start fault_basestation_lost --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "${FAULT_SPEEDUP_ARG:-4}" --min-replans 0
fault_wait_sim 10
fault_kill_basestation
fault_finish
fault_check "no collision" "${COLLISIONS:-x}" = 0
fault_check "arrived, or a safe stop reported (status $STATUS)" \
    "$ARRIVED" = true -o "$STATUS" = stopped -o "$STATUS" = holding
fault_check_bounds
fault_log_figures --fault-at "$FAULT_AT"
fault_say "after the kill: $FC_outage_states robot states ($FC_outage_driving driving," \
          "$FC_outage_holding holding), $FC_outage_driven_m m driven, final status $STATUS"
fault_check "no path after the kill" awk: "$FC_new_path_s < 0"
R=$FAULT_OUT/robot.json
stale_s=$(sim_json_num "$R" holding_stale_s) t_end=$(sim_json_num "$R" t_end_s)
fault_say "held for a stale path ${stale_s} s of the $(awk -v e="$t_end" -v k="$FAULT_AT" \
          'BEGIN{printf "%.1f", e - k}') s after the kill"
fault_check "the robot held for its stale path (${stale_s:-?} s >= half of the time after kill + 2.5 s)" \
    awk: "${stale_s:-0} >= 0.5 * (${t_end:-1e9} - $FAULT_AT - 2.5) && ${stale_s:-0} > 0"
fault_note "stale_hold_s=$stale_s"
fault_done
