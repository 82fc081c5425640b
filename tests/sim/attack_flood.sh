#!/usr/bin/env bash
# attack_flood.sh - the flood of SECURITY.md (threat 5): the paper's dynamic
# 50 m field, run by gadpp-sim unchanged (authenticated), while
# gadpp-captured (tests/fuzz/captured.c) holds one sensor node's key file
# and sends its five forgeries in turn at FLOOD_FACTOR (100) times a
# sender's normal rate each: paths in the base station's name, the node's
# own validly signed alerts (for another cluster), alerts in another node's
# name, that node's reports and head heartbeats. The normal rate of a head's
# alerts and heartbeats and of the base station's paths is about 2 a second
# of simulation time, so each kind goes at FLOOD_FACTOR x 2 x speed-up a
# second of wall time, all five at five times that.
#
# The receivers' budgets (gadpp/ratelimit.h; bs_msgs.h, path_accept.h) must
# hold: the flood is dropped as "rate" before any MAC is computed, the MACs
# the receivers did compute for it stay within the budgets, and the robot
# still reaches the goal with no contact, with the base station's alert ->
# path latency and the reaction within the healthy bounds (fault_lib.sh).
# The target cluster's nodes must follow no fake head (their own receive
# queues, bounded, lose most of the flood: counted as queue_full, not
# judged here).
#
#   FLOOD_FACTOR=100  times the normal rate per kind
#   FLOOD_SPEEDUP=3   simulation speed-up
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
BS_ALERT_PER_S=20 BS_ALERT_BURST=40 BS_HB_PER_S=20 BS_HB_BURST=40
PATH_PER_S=50 PATH_BURST=50

flood_cleanup() {
    if [ -n "$ATK" ]; then kill -TERM "$ATK" 2>/dev/null; wait "$ATK" 2>/dev/null; fi
    fault_cleanup
}
trap flood_cleanup EXIT

[ -x "$FBIN/gadpp-captured" ] || sim_die "$FBIN/gadpp-captured is missing: run 'make' first"
for h in "BS_RATE_ALERT_PER_S $BS_ALERT_PER_S" "BS_RATE_ALERT_BURST $BS_ALERT_BURST" \
         "BS_RATE_HEARTBEAT_PER_S $BS_HB_PER_S" "BS_RATE_HEARTBEAT_BURST $BS_HB_BURST"; do
    grep -q "^#define $h\$" "$SIM_ROOT/basestation/bs_msgs.h" || sim_die "bs_msgs.h no longer says $h"
done
for h in "ROBOT_PATH_RATE_PER_S $PATH_PER_S" "ROBOT_PATH_RATE_BURST $PATH_BURST"; do
    grep -q "^#define $h\$" "$SIM_ROOT/robot/path_accept.h" || sim_die "path_accept.h no longer says $h"
done
mkdir -p "$SIM_ROOT/build/sim"
fault_start $NAME --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 --speedup "$SPEEDUP"
[ -n "$FAULT_KEY_DIR" ] || sim_die "gadpp-sim ran without keys: the attack needs an authenticated run"

for ((i = 0; i < 100; i++)); do [ -s "$OUT/nodes/pids" ] && break; sleep 0.05; done
read -r CAP _ CAP_CL < "$OUT/nodes/pids" || sim_die "no node pidfile in $OUT/nodes"
read -r TGT _ TGT_CL < <(awk -v c="$CAP_CL" '$3 != c {print; exit}' "$OUT/nodes/pids")
[ -n "${TGT:-}" ] || sim_die "the scenario has one cluster only"
KEY=$OUT.captured.key
rm -f "$KEY"
cp "$FAULT_KEY_DIR/node-$CAP.key" "$KEY" && chmod 600 "$KEY" || sim_die "cannot copy node $CAP's key file"
nsenter -t "$FAULT_SIM" -n -- "$FBIN/gadpp-captured" --key "$KEY" --target-cluster "$TGT_CL" \
    --target-node "$TGT" --lcm-url "$URL" --rate "$RATE" --duration 600 \
    --summary "$OUT.captured" > "$OUT.captured.log" 2>&1 &
ATK=$!
fault_say "gadpp-captured (pid $ATK) holds node $CAP's keys (cluster $CAP_CL), floods as itself" \
          "and as node $TGT of cluster $TGT_CL at $RATE a second (${FACTOR}x per kind)"
robot=
for ((i = 0; i < 100; i++)); do robot=$(fault_child gadpp-robot) && break; sleep 0.1; done
while [ -n "$robot" ] && kill -0 "$robot" 2>/dev/null; do sleep 0.1; done
kill -TERM "$ATK" 2>/dev/null; wait "$ATK" 2>/dev/null; ATK=
rm -f "$KEY"
FAULT_ROBOT=$robot
sleep 0.3
fault_finish
[ -s "$OUT.captured" ] || sim_die "gadpp-captured wrote no summary ($OUT.captured.log)"
fault_check_bounds

sent() { local v; v=$(awk -v k="$1" '$1 == k {print $2}' "$OUT.captured"); echo "${v:-0}"; }
count() {   # count FILE OBJECT KEY: a number inside "OBJECT": {...}
    local v
    v=$(grep -o "\"$2\": {[^}]*}" "$1" 2>/dev/null | grep -o "\"$3\": [0-9]*" | grep -o '[0-9]*$')
    echo "${v:-0}"
}
num() { local v; v=$(sim_json_num "$1" "$2" 2>/dev/null); echo "${v:-0}"; }
R=$OUT/robot.json B=$OUT/basestation.json
T=$(num "$R" t_end_s)
fault_say "forged: $(tr '\n' ' ' < "$OUT.captured")"
fault_say "base station: $(grep -o '"dropped_by": {[^}]*}' "$B")"
fault_say "robot: $(grep -o '"paths_received": [0-9]*' "$R"), $(grep -o '"rejected_by": {[^}]*}' "$R"), t_end $T s"

fault_check "the run was authenticated (summary.json)" \
    "$(sed -n 's/^  "authenticated": \(true\|false\),$/\1/p' "$OUT/summary.json")" = true
fault_check "the robot reached the goal (robot.json)" "$(sed -n 's/^  "arrived": \(true\|false\),$/\1/p' "$R")" = true
fault_check "no collision (robot.json)" "$(num "$R" collisions)" = 0
fault_check "the robot used only published paths ($(num "$R" paths_used) used, $(num "$B" published) published)" \
    "$(num "$R" paths_used)" -le "$(num "$B" published)"

# The flood reached the receivers and most of it was dropped as rate: at
# least half of what was sent (the budget admits about 1/FACTOR x 10 of it;
# the rest of the half allows for datagrams lost under load).
half() { fault_check "$1 ($2 >= 0.5 x $3)" awk: "$2 >= 0.5 * $3 && $3 > 0"; }
half "robot: forged paths dropped as rate" "$(count "$R" rejected_by rate)" "$(sent path)"
half "base station: the flood dropped as rate" "$(count "$B" dropped_by rate)" \
    "$(( $(sent alert_cluster) + $(sent alert_node) + $(sent heartbeat) ))"
# The MACs computed for the flood stay within the budgets over the run's
# T seconds of simulation time: the forged paths the robot refused as auth
# (the base station's own paths share the budget), the node's own alerts
# refused as cluster (after their valid MAC), and the target node's alerts
# and heartbeats refused as auth.
fault_check "robot: MACs of forged paths $(count "$R" rejected_by auth) <= $PATH_BURST + $PATH_PER_S x $T" \
    awk: "$(count "$R" rejected_by auth) <= $PATH_BURST + $PATH_PER_S * $T"
fault_check "base station: MACs of the node's own alerts $(count "$B" dropped_by cluster) <= $BS_ALERT_BURST + $BS_ALERT_PER_S x $T" \
    awk: "$(count "$B" dropped_by cluster) <= $BS_ALERT_BURST + $BS_ALERT_PER_S * $T"
fault_check "base station: MACs of the target's alerts and heartbeats $(count "$B" dropped_by auth) <= budgets x $T" \
    awk: "$(count "$B" dropped_by auth) <= $BS_ALERT_BURST + $BS_HB_BURST + ($BS_ALERT_PER_S + $BS_HB_PER_S) * $T"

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
