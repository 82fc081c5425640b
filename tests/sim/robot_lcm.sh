#!/bin/bash
# robot_lcm.sh - the robot process over LCM, in a private network namespace.
#
# A small world (a wall off the route, a disc crossing far ahead of the
# robot, an obstacle that appears later) and four path messages from
# gadpp-path-send, as one base station boot:
#   plan 1 seq 1   straight to the goal                         -> used
#   plan 2 seq 2   at t >= 3 s, from the robot's reported pose,
#                  bending up over y = 12                         -> used mid-drive
#   plan 1 seq 3   an older plan with a fresh seq                 -> stale, ignored
#   plan 2 seq 2   the same message again                         -> replay, ignored
# gadpp-path-send sends each path once (a base station re-sends the plan
# in use), so this robot runs with --path-timeout 0; the stale-path hold
# itself is tested in tests/unit/test_robot_world.c.
# The robot must arrive with no collision, the summary must say all of the
# above, and lcm-logger must have seen robot_state_t and ground_truth_t, and
# every lidar sweep the summary counts as scan_t, each with its tracks_t.
# gadpp-path-send does not sign, so the robot runs --insecure on purpose:
# its path MAC check is tested in tests/unit/test_auth.c and under attack
# in reliability_inject.sh and attack_captured_node.sh.
# Then a robot that never gets a path is stopped with SIGTERM: it must
# still write its summary (status stopped) and exit non-zero.
#
# Run as root (unshare -n) or as a user (unshare -rn). Under 60 s; kills
# everything it starts.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=$ROOT/build/bin
OUT=${ROBOT_LCM_OUT:-$ROOT/build/tests/robot_lcm}
rm -rf "$OUT"
mkdir -p "$OUT"

. "$ROOT/tests/sim/lib.sh"
sim_test_netns 60 "$0" "$@"

pids=()
cleanup() {
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

URL='udpm://239.255.76.67:7667?ttl=0'
export LCM_DEFAULT_URL=$URL

cat > "$OUT/field.map" <<'EOF'
gadpp-map 1
name robot-lcm-field
size 20 20
origin 0 0
rect 9 2 10 6          # a wall well below the route
EOF
cat > "$OUT/run.scn" <<'EOF'
gadpp-scenario 1
name robot-lcm
map field.map
duration 40
start 2 10
goal 18 10
robot radius 0.3 speed 2 accel 1 turn 2
sensing range 5 period 0.1 noise 0 pdetect 1
# a disc crossing the far end of the field, long before the robot gets there
obstacle 1 circle 0.6 once
waypoint 1 0 16 19
waypoint 1 3 16 14
waypoint 1 6 19 14
# a block that appears at t = 2 s far off the route
obstacle 2 polygon once -0.5 -0.5 0.5 -0.5 0.5 0.5 -0.5 0.5
waypoint 2 0 4 17
hidden 2 0 2
EOF

lcm-logger -f --flush-interval=100 "$OUT/run.lcmlog" > "$OUT/logger.out" 2>&1 &
pids+=($!)
"$BIN/gadpp-robot" --insecure --scenario "$OUT/run.scn" --summary "$OUT/summary.json" \
    --speedup 4 --path-timeout 0 --lcm-url "$URL" > "$OUT/robot.out" 2>&1 &
robot=$!
pids+=($robot)

send() { timeout 15 "$BIN/gadpp-path-send" --lcm-url "$URL" "$@" >> "$OUT/send.out" 2>&1; }
send --line "2,10 10,10 18,10" --plan-id 1 --seq 1 --wait-state 10
send --line "8,12 14,12 18,10" --plan-id 2 --seq 2 --wait-state 10 --after-sim 3 --from-robot
send --line "2,10 10,10 18,10" --plan-id 1 --seq 3 --wait-state 10 --after-sim 3.5
send --line "8,12 14,12 18,10" --plan-id 2 --seq 2 --wait-state 10 --after-sim 4 --from-robot

rc=0
wait "$robot" || rc=$?
pids=("${pids[@]/$robot}")
sleep 0.3
cleanup
pids=()

# SIGTERM while waiting for a path.
"$BIN/gadpp-robot" --insecure --scenario "$OUT/run.scn" --summary "$OUT/sigterm.json" \
    --speedup 4 --lcm-url "$URL" > "$OUT/robot-sigterm.out" 2>&1 &
robot=$!
pids+=($robot)
sleep 1
kill -TERM "$robot"
rc_term=0
wait "$robot" || rc_term=$?
pids=()

fail=0
check() {
    local file=${3:-$OUT/summary.json}
    if grep -q -- "$1" "$file"; then echo "ok   $2"
    else echo "FAIL $2 ($(basename "$file") lacks $1)"; fail=1; fi
}
echo "robot exit status $rc"
[ "$rc" -eq 0 ] || { echo "FAIL robot exit status"; fail=1; cat "$OUT/robot.out"; }
check '"arrived": true' "arrived"
check '"collisions": 0' "no collision"
check '"plans_used": \[1, 2\]' "used plan 1, then the newer plan 2"
check '"plan_id": 2' "finished on plan 2"
check '"paths_received": 4' "received all four messages"
check '"stale": 1' "ignored the stale plan"
check '"replay": 1' "ignored the replayed seq"
echo "robot exit status on SIGTERM $rc_term"
[ "$rc_term" -ne 0 ] || { echo "FAIL SIGTERM exit status 0"; fail=1; }
check '"status": "stopped"' "SIGTERM: stopped" "$OUT/sigterm.json"
check 'SIGTERM' "SIGTERM: reason given" "$OUT/sigterm.json"
check '"paths_received": 0' "SIGTERM: no path was received" "$OUT/sigterm.json"
states=$(grep -a -o GADPP_ROBOT_STATE "$OUT/run.lcmlog" | wc -l)
truths=$(grep -a -o GADPP_TRUTH "$OUT/run.lcmlog" | wc -l)
scans=$(grep -a -o GADPP_SCAN "$OUT/run.lcmlog" | wc -l)
rtracks=$(grep -a -o GADPP_ROBOT_TRACKS "$OUT/run.lcmlog" | wc -l)
swept=$(sed -n 's/^  "scans": \([0-9]*\),$/\1/p' "$OUT/summary.json")
echo "logged $states robot_state_t, $truths ground_truth_t, $scans scan_t, $rtracks tracks_t (robot: ${swept:-?} sweeps)"
[ "$states" -ge 100 ] || { echo "FAIL too few robot states"; fail=1; }
[ "$truths" -ge 50 ] || { echo "FAIL too few ground truths"; fail=1; }
# lcm-logger may drop a datagram on a loaded machine: within 2 of the robot's count.
[ -n "$swept" ] && [ "$swept" -ge 50 ] && [ "$scans" -ge $((swept - 2)) ] && [ "$scans" -le "$swept" ] ||
    { echo "FAIL scans: $scans logged of ${swept:-no} sweeps"; fail=1; }
[ "$rtracks" -ge $((scans - 2)) ] || { echo "FAIL robot tracks: $rtracks logged for $scans sweeps"; fail=1; }
check '"scans_dropped": 0,' "no sweep dropped"
grep -E '"time_s"|"tracking_error_(mean|max)_m"|"heading_cmd_max_step_rad"|"holding_s"' \
    "$OUT/summary.json" | tr -d ' ,' | tr '\n' ' '
echo
if [ $fail -ne 0 ]; then
    echo "robot_lcm: FAILED (outputs in $OUT)"
    exit 1
fi
echo "robot_lcm: passed"
