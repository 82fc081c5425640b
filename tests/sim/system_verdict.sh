#!/usr/bin/env bash
# system_verdict.sh - gadpp-sim says so when a run fails, and cleans up:
# bad arguments exit 2 before anything starts; a run whose robot is cut off
# after 4 s (--timeout 4) exits 1, names the reason, still writes the
# summary and the picture, and leaves none of its processes behind; an
# interrupted run (SIGTERM) exits 130 and leaves none behind either.
set -u
. "$(dirname "$0")/lib.sh"
SIM=$SIM_ROOT/tools/sim/gadpp-sim
OUT=$SIM_ROOT/build/sim/system_verdict
# Its logs go beside the run's folder: on a fresh tree nothing made build/sim yet.
mkdir -p "$SIM_ROOT/build/sim"
fail=0
ok() { echo "system_verdict: ok: $1"; }
bad() { echo "system_verdict: FAIL: $1"; fail=1; }

for args in "--scenario /nonexistent.scn" "--scenario $SIM_ROOT/maps/scenarios/paper-50.scn --speedup 0" \
            "--scenario $SIM_ROOT/maps/scenarios/paper-50.scn --hosts 2" "--seed" "--frobnicate"; do
    # shellcheck disable=SC2086
    msg=$("$SIM" $args 2>&1); rc=$?
    [ $rc -eq 2 ] && [ -n "$msg" ] && ok "'$args' refused (exit 2): $(echo "$msg" | grep -v '^\[\|^tools' | head -n 1)" ||
        bad "'$args' gave exit $rc"
done

t0=$(date +%s)
"$SIM" --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --speedup 2 --timeout 4 --out "$OUT" \
    --quiet > "$OUT.out" 2>&1; rc=$?
echo "system_verdict: cut-off run: exit $rc in $(( $(date +%s) - t0 )) s"
[ $rc -eq 1 ] && ok "a failed run exits 1" || bad "a failed run exited $rc"
grep -q '^gadpp-sim: FAIL: the robot did not reach the goal' "$OUT.out" &&
    ok "the reason is printed: $(grep -m1 '^gadpp-sim: FAIL' "$OUT.out" | cut -c1-100)" ||
    bad "no reason printed (see $OUT.out)"
[ "$(tail -n 2 "$OUT.out" | cut -d' ' -f1 | tr '\n' ' ')" = "summary: picture: " ] &&
    ok "the output ends with the summary and picture lines" || bad "the last two lines are not summary/picture"
grep -q '^  "passed": false,$' "$OUT/summary.json" 2>/dev/null && ok "summary.json says passed: false" ||
    bad "summary.json missing or not failed"
grep -q '^  "arrived": false,$' "$OUT/summary.json" 2>/dev/null && ok "summary.json says arrived: false" ||
    bad "summary.json does not say arrived: false"
head -c 200 "$OUT/run.svg" 2>/dev/null | grep -q '<svg' && ok "the picture is drawn" || bad "no picture"
# Nothing the run started may outlive it: look for any process whose
# command line names the run's output directory.
sleep 0.5
left=$(ps -eo pid=,args= | grep -F -- "$OUT/" | grep -v -e grep -e "$$" | wc -l)
[ "$left" -eq 0 ] && ok "no process of the run is left" || { bad "$left process(es) left"; ps -eo pid,args | grep -F -- "$OUT/" | grep -v grep; }

# Stopped mid-run: exit 130, and again nothing left behind. (TERM: a
# background job of a script starts with SIGINT ignored, which no trap can
# undo; Ctrl-C at a terminal takes the same trap.)
"$SIM" --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --speedup 2 --out "$OUT-int" \
    --quiet > "$OUT-int.out" 2>&1 &
pid=$!
for ((i = 0; i < 100; i++)); do
    [ -s "$OUT-int/nodes/pids" ] && [ -n "$(ps -o pid= --ppid $pid | head -n 1)" ] && break
    sleep 0.1
done
sleep 3
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 130 ] && ok "an interrupted run exits 130" || bad "an interrupted run exited $rc"
sleep 0.5
left=$(ps -eo pid=,args= | grep -F -- "$OUT-int/" | grep -v -e grep | wc -l)
[ "$left" -eq 0 ] && ok "no process of the interrupted run is left" ||
    { bad "$left process(es) of the interrupted run left"; ps -eo pid,args | grep -F -- "$OUT-int/" | grep -v grep; }

[ $fail -eq 0 ] && { echo "system_verdict: passed"; exit 0; }
echo "system_verdict: FAILED (outputs in $OUT)"; exit 1
