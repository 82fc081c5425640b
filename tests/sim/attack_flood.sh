#!/usr/bin/env bash
# attack_flood.sh - the flood of SECURITY.md (threat 5): the paper's dynamic
# 50 m field, run by gadpp-sim unchanged (authenticated), while
# gadpp-captured (tests/actors/captured/captured.c) holds one sensor node's key file
# and sends its five forgeries in turn at FLOOD_FACTOR (100) times a
# sender's normal rate each: paths in the base station's name, the node's
# own validly signed alerts (for another cluster), alerts in another node's
# name, that node's reports and head heartbeats. The normal rate of a head's
# alerts and heartbeats and of the base station's paths is about 2 a second
# of simulation time, so each kind goes at FLOOD_FACTOR x 2 x speed-up a
# second of wall time, all five at five times that.
#
# The receivers' budgets (gadpp/ratelimit.h; bs_msgs.h, path_accept.h)
# must hold: the MAC budgets (about 250x the normal rate) check every
# forgery of a 100x flood one by one, so that none silences the sender it
# names: every forged path is refused as auth and the robot follows the
# base station's; the rate budget (about 10x, after the MAC) drops the
# captured node's own validly signed flood as "rate" before the world
# model sees it, so that what reached the cluster rule stays within that
# budget. The robot must reach the goal with no contact, with the base
# station's alert -> path latency and the reaction within the healthy
# bounds (fault_lib.sh). The target cluster's nodes must follow no fake
# head (their own receive queues, bounded, lose most of the flood: counted
# as queue_full, not judged here).
#
set -u
. "$(dirname "$0")/fault_lib.sh"
SPEEDUP=${FLOOD_SPEEDUP:-3}
FACTOR=${FLOOD_FACTOR:-100}
RATE=$(awk -v f="$FACTOR" -v k="$SPEEDUP" 'BEGIN{printf "%d", f * 2 * k * 5}')
NAME=attack_flood
OUT=$SIM_ROOT/build/sim/$NAME
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
ATK=
# The budgets of basestation/bs_msgs.h and robot/path_accept.h (a second of
# simulation time, burst).
BS_ALERT_PER_S=20 BS_ALERT_BURST=40 BS_MAC_ALERT=500 BS_MAC_HB=500 PATH_MAC=500

flood_cleanup() {
    if [ -n "$ATK" ]; then kill -TERM "$ATK" 2>/dev/null; wait "$ATK" 2>/dev/null; fi
    fault_cleanup
}
trap flood_cleanup EXIT

[ -x "$FBIN/gadpp-captured" ] || sim_die "$FBIN/gadpp-captured is missing: run 'make' first"
for h in "BS_RATE_ALERT_PER_S $BS_ALERT_PER_S" "BS_RATE_ALERT_BURST $BS_ALERT_BURST" \
         "BS_MAC_ALERT_PER_S $BS_MAC_ALERT" "BS_MAC_HEARTBEAT_PER_S $BS_MAC_HB"; do
    grep -q "^#define $h\$" "$SIM_ROOT/basestation/bs_msgs.h" || sim_die "bs_msgs.h no longer says $h"
done
grep -q "^#define ROBOT_PATH_MAC_PER_S $PATH_MAC\$" "$SIM_ROOT/robot/path_accept.h" ||
    sim_die "path_accept.h no longer says ROBOT_PATH_MAC_PER_S $PATH_MAC"
# The flood per kind must fit the MAC budgets for the checks below to mean
# what they say (a larger FLOOD_FACTOR is for runs by hand).
FITS=$(awk -v f="$FACTOR" -v m="$PATH_MAC" 'BEGIN{print (f * 2 + 2 < m) ? 1 : 0}')
mkdir -p "$SIM_ROOT/build/sim"
fault_start $NAME --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 --speedup "$SPEEDUP"
[ -n "$FAULT_KEY_DIR" ] || sim_die "gadpp-sim ran without keys: the attack needs an authenticated run"

for ((i = 0; i < 100; i++)); do [ -s "$OUT/nodes/pids" ] && break; sleep 0.05; done
# The captured node: a member of the first node's cluster, not its head
# (the lowest id heads), or FLOOD_NODE. A captured head's flood under its
# own key also spends the budget of its genuine alerts, so that its
# cluster's movers reach the base station late: its cluster's view is its
# to withhold anyway (SECURITY.md, threat 2), but the reaction bound below
# is then not the defence's to hold.
[ -s "$OUT/nodes/pids" ] || sim_die "no node pidfile in $OUT/nodes"
if [ -n "${FLOOD_NODE:-}" ]; then
    read -r CAP _ CAP_CL < <(awk -v n="$FLOOD_NODE" '$1 == n {print; exit}' "$OUT/nodes/pids")
else
    read -r CAP _ CAP_CL < <(awk 'NR == 1 {c = $3; next} $3 == c {print; exit}' "$OUT/nodes/pids")
fi
[ -n "${CAP:-}" ] || sim_die "no such node to capture (FLOOD_NODE=${FLOOD_NODE:-})"
read -r TGT _ TGT_CL < <(awk -v c="$CAP_CL" '$3 != c {print; exit}' "$OUT/nodes/pids")
[ -n "${TGT:-}" ] || sim_die "the scenario has one cluster only"
fault_attack_captured "$CAP" "$TGT" "$TGT_CL" "$RATE" \
    "holds node $CAP's keys (cluster $CAP_CL), floods as itself and as node $TGT of cluster $TGT_CL at $RATE a second (${FACTOR}x per kind)"
fault_check_bounds

R=$OUT/robot.json B=$OUT/basestation.json
T=$(fault_num "$R" t_end_s)
fault_say "forged: $(tr '\n' ' ' < "$OUT.captured")"
fault_say "base station: $(grep -o '"dropped_by": {[^}]*}' "$B")"
fault_say "robot: $(grep -o '"paths_received": [0-9]*' "$R"), $(grep -o '"rejected_by": {[^}]*}' "$R"), t_end $T s"

fault_check_authenticated
fault_check_robot_outcome

atleast() { fault_check "$1 ($2 >= 0.7 x $3)" awk: "$2 >= 0.7 * $3 && $3 > 0"; }
if [ "$FITS" = 1 ]; then
    # Every forgery checked (the 0.7 allows for datagrams lost under load),
    # none dropped unchecked.
    atleast "robot: forged paths refused as auth" "$(fault_count "$R" rejected_by auth)" "$(captured_sent path)"
    fault_check "robot: no path dropped unchecked (flood $(fault_count "$R" rejected_by flood))" \
        "$(fault_count "$R" rejected_by flood)" = 0
    atleast "base station: alerts and heartbeats in node $TGT's name refused as auth" \
        "$(fault_count "$B" dropped_by auth)" "$(( $(captured_sent alert_node) + $(captured_sent heartbeat) ))"
    fault_check "base station: no message dropped unchecked (flood $(fault_count "$B" dropped_by flood))" \
        "$(fault_count "$B" dropped_by flood)" = 0
fi
# The captured node's own valid alerts: over its rate budget dropped as
# rate (at least half of them: the budget admits 1/10 of a 100x flood), and
# what reached the cluster rule within the budget over the seconds the
# budget refilled: the base station's own span of alerts (alert_span_s), not
# the robot's run, which ends before the attacker is stopped (1026 against
# a bound of 1025.7 from the robot's 49.3 s failed a CI run).
SPAN=$(fault_num "$B" alert_span_s)
fault_check "base station: node $CAP's own alerts dropped as rate ($(fault_count "$B" dropped_by rate) >= 0.5 x $(captured_sent alert_cluster))" \
    awk: "$(fault_count "$B" dropped_by rate) >= 0.5 * $(captured_sent alert_cluster) && $(captured_sent alert_cluster) > 0"
fault_check "base station: node $CAP's alerts past the budget $(fault_count "$B" dropped_by cluster) <= $BS_ALERT_BURST + $BS_ALERT_PER_S x $SPAN (alerts over $SPAN s)" \
    awk: "$(fault_count "$B" dropped_by cluster) <= $BS_ALERT_BURST + $BS_ALERT_PER_S * $SPAN && $SPAN > 0"

nodes=0 bad=""
for s in "$OUT"/nodes/node-*.stats; do
    [ -f "$s" ] || continue
    v() { local x; x=$(sed -n "s/^$1=//p" "$s"); echo "${x:-0}"; }
    [ "$(v cluster)" = "$TGT_CL" ] || continue
    nodes=$((nodes + 1))
    [ "$(v term)" -lt 1000000 ] || bad="$bad $(basename "$s" .stats) (term $(v term))"
done
fault_check "no node of cluster $TGT_CL ($nodes) followed a fake head${bad:+:$bad}" "$nodes" -gt 0 -a -z "$bad"
fault_done
