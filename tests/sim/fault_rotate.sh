#!/usr/bin/env bash
# fault_rotate.sh - a key rotation during a run (SECURITY.md, gadpp/keysched.h):
# the paper's dynamic 50 m field, run by gadpp-sim unchanged (authenticated,
# epoch 1 keys), and mid-run:
#  1. gadpp-keygen --rotate makes epoch 2 (a fresh master) with a schedule in
#     simulation time: accepted from now (about 8 s), signing 12 s later
#     (the installation below takes about 7 s at speed-up 3),
#     epoch 1 refused 4 s after that;
#  2. one node is first given a damaged key file and SIGHUP: it must refuse
#     it, say why, keep its keys and go on;
#  3. every process is given its new file (renamed into the run's key
#     folder, so a process never reads half of one) and SIGHUP, one after
#     another in a shuffled order, with the base station and the robot in
#     the middle of the nodes, all before the switch;
#  4. after the overlap, gadpp-captured forges with a copy of a node's epoch-1 key
#     file, taken before the rotation (a node captured before it).
# Checks, from each process's own log and summary: every process installed
# epoch 2 before the switch and left epoch 1 at the end of the overlap with 0 messages refused as auth
# until then (no genuine message lost to the rotation); the robot never
# waited longer for an accepted path than ROTATE_GAP_S and never went
# stale; the captured node's own alerts, valid under epoch 1, were refused as
# auth after the overlap (none reached the cluster rule, as they would with its keys
# still valid); the robot arrived with no contact, within the healthy
# latency bounds.
#
#   ROTATE_SPEEDUP=3  simulation speed-up
set -u
. "$(dirname "$0")/fault_lib.sh"
SPEEDUP=${ROTATE_SPEEDUP:-3}
RATE=20
NAME=fault_rotate
OUT=$SIM_ROOT/build/sim/$NAME
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
SCN=$SIM_ROOT/maps/scenarios/paper-50.scn
# The longest wait for an accepted path (new plan or refresh, robot.json
# fresh_gap_max_s) allowed over the whole run: the base station re-sends
# the plan in use every 0.5 s of simulation time (BS_PATH_REFRESH_S) and a
# replan takes it a few hundred ms; 1.5 s is three refreshes, i.e. two lost
# in a row. A rotation that refused genuine paths for any longer shows.
ROTATE_GAP_S=${ROTATE_GAP_S:-1.5}
A_AT=8 SIGN_AFTER=12 OLD_AFTER=4
ATK= NEW=$OUT.keys2 OLDKEY=$OUT.epoch1-node.key

rot_cleanup() {
    if [ -n "$ATK" ]; then kill -TERM "$ATK" 2>/dev/null; wait "$ATK" 2>/dev/null; fi
    rm -rf "$NEW" "$OLDKEY"
    fault_cleanup
}
trap rot_cleanup EXIT

[ -x "$FBIN/gadpp-captured" ] || sim_die "$FBIN/gadpp-captured is missing: run 'make' first"
mkdir -p "$SIM_ROOT/build/sim"
rm -rf "$NEW" "$OLDKEY"
fault_start $NAME --scenario "$SCN" --seed 1 --speedup "$SPEEDUP"
[ -n "$FAULT_KEY_DIR" ] || sim_die "gadpp-sim ran without keys: a rotation needs an authenticated run"
for ((i = 0; i < 100; i++)); do [ -s "$OUT/nodes/pids" ] && break; sleep 0.05; done
read -r CAP _ CAP_CL < "$OUT/nodes/pids" || sim_die "no node pidfile in $OUT/nodes"
read -r TGT _ TGT_CL < <(awk -v c="$CAP_CL" '$3 != c {print; exit}' "$OUT/nodes/pids")
[ -n "${TGT:-}" ] || sim_die "the scenario has one cluster only"
# What an attacker read from node CAP before the rotation.
cp "$FAULT_KEY_DIR/node-$CAP.key" "$OLDKEY" && chmod 600 "$OLDKEY" || sim_die "cannot copy node $CAP's key"
ROBOT=
for ((i = 0; i < 200; i++)); do ROBOT=$(fault_child gadpp-robot) && break; sleep 0.05; done
[ -n "$ROBOT" ] || sim_die "the robot did not start"

fault_wait_sim "$A_AT"
T_ACC=$(fault_sim_now)
T_SIGN=$(awk -v a="$T_ACC" -v d="$SIGN_AFTER" 'BEGIN{printf "%.3f", a + d}')
T_OLD=$(awk -v s="$T_SIGN" -v d="$OLD_AFTER" 'BEGIN{printf "%.3f", s + d}')
"$FBIN/gadpp-keygen" --deploy "$SCN" "$NEW" --rotate "$FAULT_KEY_DIR" --accept-from "$T_ACC" \
    --sign-from "$T_SIGN" --old-until "$T_OLD" > "$OUT.keygen.log" 2>&1 ||
    { cat "$OUT.keygen.log"; sim_die "gadpp-keygen --rotate failed"; }
fault_say "epoch 2 made at t = $T_ACC s: accepted from $T_ACC s, signing from $T_SIGN s, epoch 1 until $T_OLD s"

# install NAME PID: the new file of NAME into the run's key folder (a
# rename: the process reads the old file or the new one, never half), then
# SIGHUP to PID.
install() {
    mv -f "$NEW/$1" "$FAULT_KEY_DIR/$1" || sim_die "cannot install $1"
    kill -HUP "$2" || sim_die "cannot signal $2 ($1)"
    sleep 0.05
}

# A damaged file first, at one node: refused, the node keeps epoch 1.
BADNODE=$TGT BADPID=$(fault_node_pid "$TGT")
head -c 100 "$NEW/node-$BADNODE.key" > "$FAULT_KEY_DIR/node-$BADNODE.key.new" &&
    chmod 600 "$FAULT_KEY_DIR/node-$BADNODE.key.new" &&
    mv -f "$FAULT_KEY_DIR/node-$BADNODE.key.new" "$FAULT_KEY_DIR/node-$BADNODE.key" ||
    sim_die "cannot write the damaged key file"
kill -HUP "$BADPID" || sim_die "cannot signal node $BADNODE"
sleep 0.2

# The nodes in a shuffled order, the base station after a third of them,
# the robot after two thirds.
mapfile -t NODES < <(awk 'BEGIN{srand(7)} {print rand(), $1, $2}' "$OUT/nodes/pids" | sort -n | cut -d' ' -f2-)
N=${#NODES[@]}
for ((i = 0; i < N; i++)); do
    [ "$i" = $((N / 3)) ] && install master.key "$FAULT_BS_PID"
    [ "$i" = $((2 * N / 3)) ] && install robot.key "$ROBOT"
    read -r id pid <<< "${NODES[$i]}"
    install "node-$id.key" "$pid"
done
DONE_AT=$(fault_sim_now)
fault_say "epoch 2 installed at $N nodes, the base station and the robot by t = $DONE_AT s"

# After the overlap: a node captured before the rotation.
fault_wait_sim "$(awk -v u="$T_OLD" 'BEGIN{print u + 1}')"
FAULT_CAPTURED_KEY=$OLDKEY
fault_attack_captured "$CAP" "$TGT" "$TGT_CL" "$RATE" \
    "holds node $CAP's epoch-1 keys (cluster $CAP_CL), forges for node $TGT of cluster $TGT_CL at $RATE a second"

R=$OUT/robot.json B=$OUT/basestation.json F=$OUT/field.log
fault_say "forged: $(tr '\n' ' ' < "$OUT.captured")"
fault_say "base station: $(grep -o '"dropped_by": {[^}]*}' "$B")"
fault_say "robot: $(grep -o '"rejected_by": {[^}]*}' "$R"), fresh_gap_max_s $(fault_num "$R" fresh_gap_max_s)" \
    "at $(fault_num "$R" fresh_gap_max_at_s) s"
grep -h 'keys:' "$OUT/basestation.log" "$OUT/robot.log" | sed "s/^/$NAME:   /"
grep 'keys:' "$F" | grep -v ': loaded:' | head -n 4 | sed "s/^/$NAME:   /"

fault_check_authenticated
fault_check_robot_outcome
fault_check_bounds
fault_check "installation done before the switch (t = $DONE_AT s < $T_SIGN s)" awk: "$DONE_AT < $T_SIGN"
fault_check "node $BADNODE refused the damaged file and kept epoch 1" \
    "$(grep -c "gadpp-node $BADNODE: keys: reload .*refused, keeping epoch 1" "$F")" = 1
fault_check "no node died ($F)" "$(grep -c 'killed by signal\|exited with' "$F")" = 0
n_rel=$(grep -c 'keys: reloaded: epochs 1 -> 2' "$F")
fault_check "every node installed epochs 1 -> 2 ($n_rel of $N)" "$n_rel" = "$N"
fault_check "the base station installed epochs 1 -> 2" \
    "$(grep -c 'keys: t=[0-9.]* reloaded .*epochs 1 -> 2' "$OUT/basestation.log")" = 1
fault_check "the robot installed epochs 1 -> 2" \
    "$(grep -c 'keys: t=[0-9.]* reloaded .*epochs 1 -> 2' "$OUT/robot.log")" = 1
# The end of the overlap, with what each refused as auth until then.
ends() { grep -h 'the old epoch is no longer accepted, epoch 2 alone' "$@"; }
n_end=$(ends "$F" | wc -l)
bad_end=$(ends "$F" "$OUT/basestation.log" "$OUT/robot.log" | grep -vc 'so far: 0$')
fault_check "every process left epoch 1 at its end ($n_end nodes of $N, the base station, the robot)" \
    "$n_end" = "$N" -a "$(ends "$OUT/basestation.log" | wc -l)" = 1 -a "$(ends "$OUT/robot.log" | wc -l)" = 1
fault_check "no genuine message refused as auth until then ($bad_end processes with some)" "$bad_end" = 0
fault_check "accepted paths never more than $ROTATE_GAP_S s apart (longest $(fault_num "$R" fresh_gap_max_s) s)" \
    awk: "$(fault_num "$R" fresh_gap_max_s) <= $ROTATE_GAP_S && $(fault_num "$R" paths_refreshed) > 0"
fault_check "the robot never went stale (stale_episodes)" "$(fault_num "$R" stale_episodes)" = 0
# After the overlap, epoch 1 opens nothing: the captured node's own alerts
# (valid under its epoch-1 key) are refused as auth, and so none reaches
# the cluster rule, which refused them as "cluster" while the key was good.
f=0.7
sent_bs=$(( $(captured_sent alert_cluster) + $(captured_sent alert_node) + $(captured_sent heartbeat) ))
fault_check "base station: none of the epoch-1 alerts reached the cluster rule" \
    "$(fault_count "$B" dropped_by cluster)" = 0
fault_check "base station: the epoch-1 alerts and heartbeats refused as auth ($(fault_count "$B" dropped_by auth) >= $f x $sent_bs)" \
    awk: "$(fault_count "$B" dropped_by auth) >= $f * $sent_bs && $(captured_sent alert_cluster) > 0"
fault_check "robot: the forged paths refused as auth" \
    awk: "$(fault_count "$R" rejected_by auth) >= $f * $(captured_sent path) && $(captured_sent path) > 0"
fault_note "rotation accept=$T_ACC sign=$T_SIGN old_until=$T_OLD installed_by=$DONE_AT fresh_gap_max_s=$(fault_num "$R" fresh_gap_max_s)"
fault_done
