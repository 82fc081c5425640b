#!/usr/bin/env bash
# fault_kill_node.sh - kill -9 of a sensor node (a member, not a head) on
# the paper's 50 m field, 5 s into the run. Node 6 sits at (18.75, 18.75) in
# cluster 0; without it the field has a blind spot of about 2.5 m around
# that point, right where obstacle 2 appears at t = 9 s. The cluster carries
# on with its three other nodes (its head stays), and the robot must still
# arrive without a collision.
set -u
. "$(dirname "$0")/fault_lib.sh"
fault_start fault_kill_node --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "${FAULT_SPEEDUP_ARG:-3}"
fault_wait_sim 5
fault_kill_node 6
fault_finish
fault_check_arrival
fault_check_bounds
fault_check "gadpp-field saw node 6 die by signal 9" \
    -n "$(grep 'node 6 (pid [0-9]*) killed by signal 9' "$FAULT_OUT/field.log")"
fault_log_figures --fault-at "$FAULT_AT" --cluster 0
fault_say "cluster 0: head $FC_head_before before the kill, largest gap between its alerts" \
          "${FC_max_alert_gap_s} s"
fault_check "cluster 0 kept its head (node $FC_head_before) and a steady alert stream" \
    awk: "$FC_head_after == -1 && $FC_max_alert_gap_s < 4"
fault_done
