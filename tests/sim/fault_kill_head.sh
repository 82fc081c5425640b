#!/usr/bin/env bash
# fault_kill_head.sh - kill -9 of a cluster head on the paper's 50 m field:
# node 1, the lowest id and so the first head of cluster 0 (the robot's
# start corner, where obstacle 1 sweeps), 4 s into the run. The firmware's
# failover bound (firmware/include/fw/node.h) is hb_period + hb_timeout +
# 10 ms = 4 x heartbeat + 10 ms = 8.01 s here (heartbeat 2 s, timeout 3
# periods): by then another node must head the cluster, and its alerts
# (a snapshot first) must follow within one sensing period (0.5 s) more.
set -u
. "$(dirname "$0")/fault_lib.sh"
# While cluster 0 has no head its movers raise no alert: the checks below
# allow 8.51 s until the new head's first alert, so a mover on the path in
# that window may wait that long for a clear one (2 + 8.51 s).
FAULT_REACT_P95_S=10.5
# The base station's latency clock starts at the first alert that changed
# its world and stops at the next path published for an alert; a run with
# this failover showed one sample of 5.27 s (simulation), about the 5.8 s
# failover (p95 1757 ms wall of 11 samples at speed-up 3, against 40 ms in
# the healthy run): a clock started before the kill can run through it. So
# the p95 may take the failover's whole 8.51 s allowance on top of the
# healthy bound, in wall ms at this run's speed-up.
FAULT_LAT_P95_MS=$(awk -v k="${FAULT_SPEEDUP_ARG:-3}" 'BEGIN{printf "%d", 1000 + 8510 / k}')
fault_start fault_kill_head --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "${FAULT_SPEEDUP_ARG:-3}"
fault_wait_sim 4
fault_kill_node 1
fault_finish
fault_check_arrival
fault_check_bounds
fault_log_figures --fault-at "$FAULT_AT" --cluster 0
fault_say "cluster 0: head $FC_head_before -> $FC_head_after after ${FC_failover_s} s," \
          "its alerts after ${FC_alert_resume_s} s (largest alert gap ${FC_max_alert_gap_s} s)"
fault_check "node 1 was cluster 0's head when killed" "$FC_head_before" = 1
fault_check "a new head within the 8.01 s bound (${FC_failover_s} s)" \
    awk: "$FC_failover_s >= 0 && $FC_failover_s <= 8.01"
fault_check "the new head's alerts within 8.51 s (${FC_alert_resume_s} s)" \
    awk: "$FC_alert_resume_s >= 0 && $FC_alert_resume_s <= 8.51"
fault_note "failover_s=$FC_failover_s alert_resume_s=$FC_alert_resume_s"
fault_done
