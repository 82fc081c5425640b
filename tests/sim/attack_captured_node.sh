#!/usr/bin/env bash
# attack_captured_node.sh - the captured-node attack of SECURITY.md: the
# paper's dynamic 50 m field, run by gadpp-sim unchanged (authenticated, a
# fresh key set per run), while gadpp-captured (tests/actors/captured/captured.c) holds
# one sensor node's key file, as read from a node picked up in the field,
# and forges at CAPTURED_RATE a second (20 by default), in turn:
#  - paths to the robot, newer than the base station's and plausible in
#    every field, signed under the node's key: the robot must refuse them
#    as "auth" and follow only published paths;
#  - alerts for another cluster from the captured node itself, with a valid
#    MAC under its own key: the base station must refuse them as "cluster";
#  - alerts in the name of a node of that cluster: refused as "auth";
#  - reports and head heartbeats (a huge term) of that cluster in that
#    node's name, under the captured node's cluster key: that cluster's
#    nodes must refuse them (auth_failed) and follow no fake head.
# And the robot must reach the goal with no contact. The verdict comes from
# the processes' own summaries (robot.json, basestation.json, nodes/*.stats).
#
#   CAPTURED_SPEEDUP=3  simulation speed-up
set -u
. "$(dirname "$0")/fault_lib.sh"
SPEEDUP=${CAPTURED_SPEEDUP:-3}
RATE=${CAPTURED_RATE:-20}
NAME=attack_captured_node
OUT=$SIM_ROOT/build/sim/$NAME
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
ATK=

atk_cleanup() {
    if [ -n "$ATK" ]; then kill -TERM "$ATK" 2>/dev/null; wait "$ATK" 2>/dev/null; fi
    fault_cleanup
}
trap atk_cleanup EXIT

[ -x "$FBIN/gadpp-captured" ] || sim_die "$FBIN/gadpp-captured is missing: run 'make' first"
mkdir -p "$SIM_ROOT/build/sim"
fault_start $NAME --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 --speedup "$SPEEDUP"
[ -n "$FAULT_KEY_DIR" ] || sim_die "gadpp-sim ran without keys: the attack needs an authenticated run"

# The captured node: the field's first; the target: the first node of
# another cluster (gadpp-field's pidfile says "id pid cluster").
for ((i = 0; i < 100; i++)); do [ -s "$OUT/nodes/pids" ] && break; sleep 0.05; done
read -r CAP _ CAP_CL < "$OUT/nodes/pids" || sim_die "no node pidfile in $OUT/nodes"
read -r TGT _ TGT_CL < <(awk -v c="$CAP_CL" '$3 != c {print; exit}' "$OUT/nodes/pids")
[ -n "${TGT:-}" ] || sim_die "the scenario has one cluster only"
fault_attack_captured "$CAP" "$TGT" "$TGT_CL" "$RATE" \
    "holds node $CAP's keys (cluster $CAP_CL), forges for node $TGT of cluster $TGT_CL at $RATE a second"
# What must have been counted, allowing for datagrams LCM or the kernel
# lost under load (as reliability_inject.sh).
f=0.7
atleast() { fault_check "$1 ($2 >= $f x $3)" awk: "$2 >= $f * $3 && $3 > 0"; }

R=$OUT/robot.json B=$OUT/basestation.json
fault_say "forged: $(tr '\n' ' ' < "$OUT.captured")"
fault_say "base station: $(grep -o '"dropped_by": {[^}]*}' "$B")"
fault_say "robot: $(grep -o '"paths_received": [0-9]*' "$R"), $(grep -o '"rejected_by": {[^}]*}' "$R")"

fault_check_authenticated
fault_check_robot_outcome
atleast "robot: forged paths refused as auth" "$(fault_count "$R" rejected_by auth)" "$(captured_sent path)"
atleast "base station: the node's own alerts for another cluster refused as cluster" \
    "$(fault_count "$B" dropped_by cluster)" "$(captured_sent alert_cluster)"
atleast "base station: alerts in another node's name refused as auth" \
    "$(fault_count "$B" dropped_by auth)" "$(captured_sent alert_node)"

# The target cluster's nodes: every forged report and heartbeat refused, and
# none follows the fake head (term 1000000).
nodes=0 bad=""
want=$(( $(captured_sent report) + $(captured_sent heartbeat) ))
for s in "$OUT"/nodes/node-*.stats; do
    [ -f "$s" ] || continue
    v() { local x; x=$(sed -n "s/^$1=//p" "$s"); echo "${x:-0}"; }
    [ "$(v cluster)" = "$TGT_CL" ] || continue
    nodes=$((nodes + 1))
    awk "BEGIN{exit !($(v auth_failed) >= $f * $want && $want > 0 && $(v term) < 1000000)}" ||
        bad="$bad $(basename "$s" .stats) (auth_failed $(v auth_failed), term $(v term))"
done
fault_check "every node of cluster $TGT_CL ($nodes) refused the $want forged reports and heartbeats, followed no fake head${bad:+:$bad}" \
    "$nodes" -gt 0 -a -z "$bad"
fault_done
