#!/usr/bin/env bash
# fault_kill_basestation.sh - kill -9 of the base station 10 s into the
# paper's 50 m run, restarted by this script 6 s (simulation) after the kill with the same
# arguments and clock (a new boot_id). While it is gone nobody replans or
# re-sends the plan in use: 2.5 s (--path-timeout) after the last refresh
# the robot's path is stale and it holds under its on-board safety rule
# until a fresh path comes; it must not collide, and must have held for
# most of the outage (at least outage - 2.5 s - 1 s). After the restart the new base
# station hears the robot's periodic state and the heads' snapshots (every
# 2 s) and must publish a path the robot follows within the bound
# RECOVERY_BOUND_S (simulation seconds, default 3: one snapshot period
# plus a second for planning and delivery).
set -u
. "$(dirname "$0")/fault_lib.sh"
BOUND=${RECOVERY_BOUND_S:-3}
# No base station for 6 s, then up to the 3 s recovery bound below before
# its first path is followed: a mover on the path in that window waits
# for both (2 + 6 + 3 s).
FAULT_REACT_P95_S=11
# The latency figure is the restarted base station's own (its summary,
# written on TERM), from the few paths it publishes after the restart: 3
# samples in one run, whose median 95 ms wall was a plan refused once
# ("no publishable plan") right after the restart, against 4.7 and 7.9 ms
# in two other runs. With so few samples the median is a tail sample, so it
# gets the p95's bound.
FAULT_LAT_MEDIAN_MS=1000
# The p95 of those few samples is their largest, and for the same reason
# it is a plan refused right after the restart: the restarted station's
# first picture holds tracks from before the outage until the heads'
# snapshots replace them (6 s track expiry), and a plan meeting one is
# refused and retried. One run with the robot on its own senses (which
# holds and backs off nearer the movers, where plans are refused more
# often) measured 1600 ms. Bound: the healthy 1000 ms plus one track
# expiry in wall time, as fault_loss.sh allows for the same stale tracks.
FAULT_LAT_P95_MS=$(awk -v k="${FAULT_SPEEDUP_ARG:-3}" 'BEGIN{printf "%d", 1000 + 6000 / k}')
fault_start fault_kill_basestation --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "${FAULT_SPEEDUP_ARG:-3}" --timeout 120
fault_wait_sim 10
fault_kill_basestation
fault_wait_sim "$(awk -v t="$FAULT_AT" 'BEGIN{print t + 6}')"
fault_restart_basestation
fault_finish
fault_check_arrival
fault_check_bounds
fault_log_figures --fault-at "$FAULT_AT" --recover-at "$RECOVER_AT"
fault_say "outage ${FAULT_AT}..${RECOVER_AT} s: $FC_outage_states robot states" \
          "($FC_outage_driving driving, $FC_outage_holding holding), top speed" \
          "$FC_outage_max_v m/s, $FC_outage_driven_m m driven; last path before at ${FC_last_path_before} s"
fault_say "recovery: first new path ${FC_new_path_s} s after the restart, followed after ${FC_follow_s} s"
fault_check "the restarted base station planned (see $FAULT_OUT.bs-restart.log)" \
    -n "$(grep -m1 'path plan_id' "$FAULT_OUT.bs-restart.log")"
fault_check "a new path followed within ${BOUND} s of the restart (${FC_follow_s} s)" \
    awk: "$FC_follow_s >= 0 && $FC_follow_s <= $BOUND"
R=$FAULT_OUT/robot.json
stale_s=$(sim_json_num "$R" holding_stale_s) esc_s=$(sim_json_num "$R" stale_escape_s)
fault_check "the robot held for its stale path during the outage, but to get out of a mover's way (held ${stale_s:-?} s, escaped ${esc_s:-?} s)" \
    awk: "${stale_s:-0} + ${esc_s:-0} >= ($RECOVER_AT - $FAULT_AT) - 2.5 - 1.0 && ${stale_s:-0} > 0"
fault_note "outage=${FAULT_AT}..${RECOVER_AT} new_path_s=$FC_new_path_s follow_s=$FC_follow_s stale_hold_s=$stale_s stale_escape_s=$esc_s"
fault_done
