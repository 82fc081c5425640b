#!/usr/bin/env bash
# fault_basestation_lost.sh - kill -9 of the base station 10 s into the
# paper's 50 m run, never restarted. Nobody replans for the rest of the
# run: the robot has only its last accepted path and its on-board safety
# rule. It must not collide; it either reaches the goal on that path or
# stops safely (the summary reports which). Obstacle 2 appears on the
# route at t = 9 s and obstacle 4 reappears at 22 s, so the last path may
# well run into them: holding is then the right answer.
set -u
. "$(dirname "$0")/fault_lib.sh"
fault_start fault_basestation_lost --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "${FAULT_SPEEDUP_ARG:-4}" --max-latency-ms 60000 --min-replans 0
fault_wait_sim 10
fault_kill_basestation
fault_finish
fault_check "no collision" "${COLLISIONS:-x}" = 0
fault_check "arrived, or a safe stop reported (status $STATUS)" \
    "$ARRIVED" = true -o "$STATUS" = stopped -o "$STATUS" = holding
fault_log_figures --fault-at "$FAULT_AT"
fault_say "after the kill: $FC_outage_states robot states ($FC_outage_driving driving," \
          "$FC_outage_holding holding), $FC_outage_driven_m m driven, final status $STATUS"
fault_check "no path after the kill" awk: "$FC_new_path_s < 0"
fault_done
