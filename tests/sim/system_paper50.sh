#!/usr/bin/env bash
# system_paper50.sh - the whole system on the paper's dynamic 50 m field:
# 16 sensor-node processes, the base station and the robot/world process
# over LCM in a private network namespace, at 2x speed (about 35 s).
# Then the run is replayed offline from its log (tools/replay): the robot,
# driven again by the logged paths, must come to the same end (arrived, no
# collision), and the base station's planner, asked again at the logged
# poses, must answer most requests; bad arguments are refused by name.
set -u
. "$(dirname "$0")/lib.sh"
SCN=$SIM_ROOT/maps/scenarios/paper-50.scn
OUT=$SIM_ROOT/build/sim/system_paper50
BIN=$SIM_ROOT/build/bin
system_run system_paper50 --scenario "$SCN" --seed 1 --speedup 2 --quiet || exit 1

fail=0
say() { echo "system_paper50: $*"; }
rr=$("$BIN/gadpp-robot-replay" --scenario "$SCN" --log "$OUT/run.lcmlog" 2>&1); rc=$?
say "replay: $(echo "$rr" | tail -n 1)"
[ $rc -eq 0 ] && echo "$rr" | tail -n 1 | grep -q '^gadpp-robot-replay: arrived .*; 0 collision(s)$' ||
    { say "FAIL: the replayed robot did not arrive without a collision as the run's did (exit $rc)"; fail=1; }
br=$("$BIN/gadpp-bs-replay" --scenario "$SCN" --log "$OUT/run.lcmlog" 2>&1); rc=$?
say "replay: $br"
req=$(echo "$br" | sed -n 's/^gadpp-bs-replay: \([0-9]*\) requests, \([0-9]*\) failed.*/\1 \2/p')
# shellcheck disable=SC2086
set -- $req
[ $rc -eq 0 ] && [ "${1:-0}" -ge 20 ] && [ "$((${2:-999} * 5))" -le "${1:-0}" ] ||
    { say "FAIL: the planner replay answered fewer than 4 in 5 of at least 20 requests (exit $rc)"; fail=1; }
# Bad input: a clear error naming the problem, exit 2.
for args in "--scenario $SCN" "--scenario $SCN --log /nonexistent.lcmlog" \
            "--scenario $SCN --log $OUT/run.lcmlog --from 5" "--scenario $SCN --log $SCN"; do
    # shellcheck disable=SC2086
    msg=$("$BIN/gadpp-robot-replay" $args 2>&1 >/dev/null); rc=$?
    [ $rc -eq 2 ] && [ -n "$msg" ] || { say "FAIL: gadpp-robot-replay $args: exit $rc, '$msg'"; fail=1; }
done
for args in "--log $OUT/run.lcmlog" "--scenario $SCN --log /nonexistent.lcmlog" \
            "--scenario $SCN --log $OUT/run.lcmlog --every x"; do
    # shellcheck disable=SC2086
    msg=$("$BIN/gadpp-bs-replay" $args 2>&1 >/dev/null); rc=$?
    [ $rc -eq 2 ] && [ -n "$msg" ] || { say "FAIL: gadpp-bs-replay $args: exit $rc, '$msg'"; fail=1; }
done
[ $fail -eq 0 ] || { say "FAILED (outputs in $OUT)"; exit 1; }
echo "system_paper50: passed"
