#!/usr/bin/env bash
# basestation_lcm.sh - the base station as a process, over LCM, in a private
# network namespace: a scripted set of cluster heads alerts obstacles (two
# heads see the same one across their border; bad senders, stale seqs,
# positions outside the field and malformed bytes are mixed in), a scripted
# robot follows every new path it receives, and a checker verifies each path
# (sequencing, shape, clearance from the map and the alerted obstacles with
# the core's field queries). Midway the base station is killed and started
# again: it must rebuild its world from the heads' snapshots and keep its
# plan ids increasing. Under 60 s; every process it starts is killed on exit.
# The scripted heads and robot do not sign, so the base station runs
# --insecure on purpose: its MAC checks are tested in tests/unit/test_auth.c
# and under attack in reliability_inject.sh and attack_captured_node.sh.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="$ROOT/build/bin"
. "$ROOT/tests/sim/lib.sh"
sim_test_netns 80 "$0" "$@"
export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
URL="$LCM_DEFAULT_URL"

OUT="$ROOT/build/sim/basestation_lcm"
rm -rf "$OUT"
mkdir -p "$OUT"
PIDS=()
cleanup() {
    for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
}
trap cleanup EXIT

cat > "$OUT/field.map" <<'EOF'
gadpp-map 1
name bs-lcm
size 40 40
resolution 0.2
start 2 2
goal 38 38
rect 14 24 16 38        # a wall off the diagonal
EOF
cat > "$OUT/field.scn" <<'EOF'
gadpp-scenario 1
name bs-lcm
map field.map
duration 60
start 2 2
goal 38 38
robot radius 0.4 speed 3 accel 1 turn 2
sensing range 15 period 0.5 noise 0.05 pdetect 0.95
heartbeat 2
node 1 10 10 0
node 2 30 10 1
node 3 10 30 2
node 4 30 30 3
EOF

# The script: head 1 (cluster 0) and head 2 (cluster 1) both track the
# disc on the diagonal at (12,12); head 4 (cluster 3) alerts a square at
# (26,26) that disappears at 6 s; every head repeats snapshots every 2 s.
{
    echo "0.0 robot 2 2 0.785"
    echo "0.3 follow 3"
    echo "1.0 alert 1 0"
    echo "ev appeared 1 circle 12 12 2.0"
    echo "1.2 alert 2 1"
    echo "ev appeared 7 circle 12.2 12 2.0"
    echo "1.4 alert 77 0 drop          # not a node of the scenario"
    echo "ev appeared 1 circle 20 20 3"
    echo "1.5 alert 1 0 drop           # outside the field"
    echo "ev appeared 2 circle 60 20 1"
    echo "1.6 alert 1 0 seq 1 drop     # a replayed, stale seq"
    echo "ev appeared 3 circle 25 25 3"
    echo "1.7 raw GADPP_ALERT 0011223344"
    echo "1.8 badrobot 500 3"
    echo "2.0 alert 4 3"
    echo "ev appeared 1 polygon 26 26 4 -2.5 -2.5 2.5 -2.5 2.5 2.5 -2.5 2.5"
    for t in 3 5 7 9 11 13 15 17 19 21; do
        if [ "$t" = 7 ]; then
            echo "6.0 alert 4 3"
            echo "ev disappeared 1 polygon 26 26 4 -2.5 -2.5 2.5 -2.5 2.5 2.5 -2.5 2.5"
        fi
        echo "$t.0 alert 1 0 snapshot"
        echo "ev present 1 circle 12 12 2.0"
        echo "$t.1 alert 2 1 snapshot"
        echo "ev present 7 circle 12.2 12 2.0"
        echo "$t.2 alert 4 3 snapshot"
        if [ "$t" -lt 6 ]; then
            echo "ev present 1 polygon 26 26 4 -2.5 -2.5 2.5 -2.5 2.5 2.5 -2.5 2.5"
        fi
    done
} > "$OUT/script.txt"

# Everyone shares one clock, starting 1.5 s from now.
export GADPP_EPOCH_US=$(( $(date +%s%6N) + 1500000 ))
export GADPP_SPEEDUP=1

"$BIN/gadpp-path-check" --script "$OUT/script.txt" --map "$OUT/field.map" --goal 38,38 \
    --radius 0.4 --duration 28 --min-paths 3 --expect-based 4:1 --expect-based 1:1 \
    --out "$OUT/check.json" --lcm-url "$URL" > "$OUT/check.log" 2>&1 &
CHECK=$!; PIDS+=("$CHECK")
"$BIN/gadpp-basestation" --insecure --scenario "$OUT/field.scn" --lcm-url "$URL" \
    --summary "$OUT/bs1.json" > "$OUT/bs1.log" 2>&1 &
BS=$!; PIDS+=("$BS")
sleep 0.5
"$BIN/gadpp-alert-script" --script "$OUT/script.txt" --map "$OUT/field.map" --goal 38,38 --radius 0.4 --tail 1 \
    --lcm-url "$URL" > "$OUT/script.log" 2>&1 &
SCRIPT=$!; PIDS+=("$SCRIPT")

# Restart the base station 10 s into the run.
sleep 11
kill -TERM "$BS"
wait "$BS" || { echo "basestation_lcm: first base station exited with $?"; cat "$OUT/bs1.log"; exit 1; }
"$BIN/gadpp-basestation" --insecure --scenario "$OUT/field.scn" --lcm-url "$URL" \
    --summary "$OUT/bs2.json" > "$OUT/bs2.log" 2>&1 &
BS=$!; PIDS+=("$BS")

wait "$SCRIPT"
kill -TERM "$BS"
wait "$BS" || { echo "basestation_lcm: second base station exited with $?"; cat "$OUT/bs2.log"; exit 1; }
kill -TERM "$CHECK" 2>/dev/null || true
set +e
wait "$CHECK"; CHECK_RC=$?
set -e

fail=0
echo "--- checker"; tail -n 3 "$OUT/check.log"
echo "--- robot"; tail -n 1 "$OUT/script.log"
[ "$CHECK_RC" = 0 ] || { echo "FAIL: path checker (see $OUT/check.log)"; fail=1; }
grep -q "arrived" "$OUT/script.log" || { echo "FAIL: the robot did not reach the goal"; fail=1; }
num() { sed -n "s/.*\"$2\": \([0-9-]*\).*/\1/p" "$1" | head -n 1; }
for k in sender outside stale malformed; do
    v=$(num "$OUT/bs1.json" "$k")
    [ "${v:-0}" -ge 1 ] || { echo "FAIL: first base station dropped no '$k' message"; fail=1; }
done
p1=$(num "$OUT/bs1.json" published); p2=$(num "$OUT/bs2.json" published)
[ "${p1:-0}" -ge 1 ] || { echo "FAIL: first base station published nothing"; fail=1; }
[ "${p2:-0}" -ge 1 ] || { echo "FAIL: restarted base station published nothing"; fail=1; }
c1=$(num "$OUT/bs1.json" cleared)
echo "base station 1: published $p1, cleared-replans $c1; base station 2: published $p2"
[ "$fail" = 0 ] && echo "basestation_lcm: passed" || { echo "basestation_lcm: FAILED"; exit 1; }
