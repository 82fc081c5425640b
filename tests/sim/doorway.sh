#!/usr/bin/env bash
# doorway.sh - issue 12: a disc robot at its exact clearance. The only way to
# the goal of maps/scenarios/doorway.scn is a doorway 0.75 m wide, 1.5 times
# the robot's diameter (radius 0.25 m), with no movers about. The whole
# system (sensor nodes, base station, robot/world on Box2D) must drive the
# robot through it to the goal without a single contact; the old planner
# (radius plus a cell) found no path at all. Before the run, gadpp-plan on
# the same map must find a path whose polyline keeps 0.25 m by the exact
# clearance, and must call a 0.4 m robot infeasible naming the gap.
set -u
. "$(dirname "$0")/lib.sh"
SCN=$SIM_ROOT/maps/scenarios/doorway.scn
MAP=$SIM_ROOT/maps/scenarios/doorway.map
OUT=$SIM_ROOT/build/sim/doorway
PLAN=$SIM_ROOT/build/bin/gadpp-plan
fail=0
say() { echo "doorway: $*"; }
mkdir -p "$OUT"

j=$("$PLAN" --map "$MAP" --radius 0.25 --json 2>&1); rc=$?
c=$(echo "$j" | sed -n 's/.*"clearance":\([0-9.eE+-]*\).*/\1/p')
if [ $rc -eq 0 ] && [ -n "$c" ] && awk "BEGIN{exit !($c >= 0.25)}"; then
    say "ok: gadpp-plan finds the way through, exact clearance $c >= 0.25"
else
    say "FAIL: gadpp-plan at radius 0.25: exit $rc, clearance '${c}'"; fail=1
fi
msg=$("$PLAN" --map "$MAP" --radius 0.4 2>&1); rc=$?
if [ $rc -eq 1 ] && echo "$msg" | grep -q 'no gap wide enough'; then
    say "ok: radius 0.4 is infeasible: $(echo "$msg" | cut -c1-140)"
else
    say "FAIL: radius 0.4: exit $rc, '$msg'"; fail=1
fi

"$SIM_ROOT/tools/sim/gadpp-sim" --scenario "$SCN" --seed 1 --speedup 2 --quiet --out "$OUT" \
    > "$OUT.out" 2>&1; rc=$?
tail -n 4 "$OUT.out" | sed 's/^/doorway: sim: /'
S=$OUT/summary.json
[ $rc -eq 0 ] && say "ok: gadpp-sim passed its checks" || { say "FAIL: gadpp-sim exit $rc (see $OUT.out)"; fail=1; }
grep -q '^  "arrived": true,$' "$S" 2>/dev/null && say "ok: the robot arrived beyond the doorway" ||
    { say "FAIL: the robot did not arrive"; fail=1; }
grep -q '^  "collisions": 0,$' "$S" 2>/dev/null && say "ok: no contact with the wall" ||
    { say "FAIL: contacts: $(grep '"collisions"' "$S" 2>/dev/null)"; fail=1; }
[ $fail -eq 0 ] && say "passed" || say "FAILED (outputs in $OUT)"
exit $fail
