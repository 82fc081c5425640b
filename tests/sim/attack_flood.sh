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

atleast() { fault_check "$1 ($2 >= 0.7 x $3)" awk: "$2 >= 0.7 * $3 && $3 > 0"; }
if [ "$FITS" = 1 ]; then
    # Every forgery checked (the 0.7 allows for datagrams lost under load),
    # none dropped unchecked.
    atleast "robot: forged paths refused as auth" "$(count "$R" rejected_by auth)" "$(sent path)"
    fault_check "robot: no path dropped unchecked (flood $(count "$R" rejected_by flood))" \
        "$(count "$R" rejected_by flood)" = 0
    atleast "base station: alerts and heartbeats in node $TGT's name refused as auth" \
        "$(count "$B" dropped_by auth)" "$(( $(sent alert_node) + $(sent heartbeat) ))"
    fault_check "base station: no message dropped unchecked (flood $(count "$B" dropped_by flood))" \
        "$(count "$B" dropped_by flood)" = 0
fi
# The captured node's own valid alerts: over its rate budget dropped as
# rate (at least half of them: the budget admits 1/10 of a 100x flood), and
# what reached the cluster rule within the budget over the run's T seconds.
fault_check "base station: node $CAP's own alerts dropped as rate ($(count "$B" dropped_by rate) >= 0.5 x $(sent alert_cluster))" \
    awk: "$(count "$B" dropped_by rate) >= 0.5 * $(sent alert_cluster) && $(sent alert_cluster) > 0"
fault_check "base station: node $CAP's alerts past the budget $(count "$B" dropped_by cluster) <= $BS_ALERT_BURST + $BS_ALERT_PER_S x $T" \
    awk: "$(count "$B" dropped_by cluster) <= $BS_ALERT_BURST + $BS_ALERT_PER_S * $T"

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
