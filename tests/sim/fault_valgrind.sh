#!/usr/bin/env bash
# fault_valgrind.sh - one full short simulation with every process under
# valgrind (make valgrind-sim): the base station, the robot/world process
# and two sensor nodes (gadpp-field traced into its children), over LCM in
# a private namespace, at a low speed-up so the slowed processes keep up.
# Scenario: tools/soak/valgrind.scn (28 m diagonal, one sweeping disc).
#
# valgrind --leak-check=full --error-exitcode=3 with its default leak kinds
# as errors (definite and possible). Fails on any error in any process, on
# a process that did not exit cleanly (exit status 3 is valgrind's), or when the robot did not arrive
# without a collision (a run that stopped early proves nothing about leaks
# on the normal path). Per-process reports: build/sim/valgrind/vg-*.txt.
#
#   VALGRIND_SPEEDUP=0.5 tests/sim/fault_valgrind.sh
set -u
. "$(dirname "$0")/lib.sh"
SIM_TAG=valgrind-sim
sim_private_net "$0" "$@"
BIN=$SIM_ROOT/build/bin
OUT=$SIM_ROOT/build/sim/valgrind
SCN=$SIM_ROOT/tools/soak/valgrind.scn
SPEED=${VALGRIND_SPEEDUP:-0.5}
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
command -v valgrind > /dev/null || sim_die "valgrind is missing: run 'make deps'"
rm -rf "$OUT"; mkdir -p "$OUT/nodes"
SIM_OUT=$OUT
sim_traps
# The one suppression is LCM's own leak (see the file); suppressed counts
# are still printed below.
VG=(valgrind --leak-check=full --error-exitcode=3 --num-callers=30
    --suppressions="$SIM_ROOT/tools/soak/valgrind.supp")
export GADPP_SPEEDUP=$SPEED
sim_keys "$SCN" "$OUT/keys"   # authenticated, as gadpp-sim runs (the MAC code under valgrind too)
# valgrind needs seconds to start a process: t = 0 well after that.
export GADPP_EPOCH_US=$(( $(date +%s%6N) + 8000000 ))
echo "valgrind-sim: speed-up $SPEED, outputs in $OUT"
sim_start field "${VG[@]}" --trace-children=yes --log-file="$OUT/vg-field-%p.txt" \
    "$BIN/gadpp-field" --scenario "$SCN" --lcm-url "$URL" --pidfile "$OUT/nodes/pids" \
    --stats-dir "$OUT/nodes"
sim_start basestation "${VG[@]}" --log-file="$OUT/vg-basestation.txt" \
    "$BIN/gadpp-basestation" --scenario "$SCN" --seed 1 --lcm-url "$URL" \
    --summary "$OUT/basestation.json"
now=$(date +%s%6N)
sleep "$(awk "BEGIN{print ($GADPP_EPOCH_US - $now) / 1e6}")"
for p in field basestation; do
    sim_alive $p || { cat "$OUT/$p.log" >&2; sim_die "$p exited at start"; }
done
t0=$(date +%s)
sim_start robot timeout -s TERM 400 "${VG[@]}" --log-file="$OUT/vg-robot.txt" \
    "$BIN/gadpp-robot" --scenario "$SCN" --lcm-url "$URL" --summary "$OUT/robot.json"
wait "${SIM_PID[robot]}"; robot_rc=$?
unset "SIM_PID[robot]"
echo "valgrind-sim: the robot exited with status $robot_rc after $(( $(date +%s) - t0 )) s wall"
sim_stop basestation TERM; bs_rc=$?
echo "valgrind-sim: the base station exited with status $bs_rc"
sim_stop field TERM; field_rc=$?
echo "valgrind-sim: gadpp-field exited with status $field_rc"

fail=0
for f in "$OUT"/vg-*.txt; do
    who=$(sed -n 's/^==[0-9]*== Command: \([^ ]*\).*/\1/p' "$f" | head -n 1)
    errs=$(sed -n 's/.*ERROR SUMMARY: \([0-9]*\) errors.*/\1/p' "$f" | tail -n 1)
    def=$(sed -n 's/.*definitely lost: \([0-9,]*\) bytes.*/\1/p' "$f" | tail -n 1)
    pos=$(sed -n 's/.*possibly lost: \([0-9,]*\) bytes.*/\1/p' "$f" | tail -n 1)
    reach=$(sed -n 's/.*still reachable: \([0-9,]*\) bytes.*/\1/p' "$f" | tail -n 1)
    sup=$(sed -n 's/.*ERROR SUMMARY: .*(suppressed: \([0-9]*\) from.*/\1/p' "$f" | tail -n 1)
    echo "valgrind-sim: $(basename "$who") ($(basename "$f")): ${errs:-?} errors" \
         "(${sup:-0} suppressed), definitely lost ${def:-0} B, possibly lost ${pos:-0} B," \
         "still reachable ${reach:-0} B"
    if [ "${errs:-x}" != 0 ]; then
        fail=1
        grep -E '^==[0-9]+== (Invalid|Conditional|Use of|Syscall|Mismatched|[0-9,]+ bytes in)' "$f" |
            sort | uniq -c | head -n 12 | sed 's/^/    /'
    fi
done
n_vg=$(ls "$OUT"/vg-*.txt 2>/dev/null | wc -l)
# gadpp-field itself, two gadpp-node, the base station and the robot.
[ "$n_vg" -ge 5 ] || { echo "valgrind-sim: FAIL: $n_vg valgrind reports, expected 5"; fail=1; }
[ "$robot_rc" = 0 ] || { echo "valgrind-sim: FAIL: robot exit status $robot_rc"; fail=1; }
[ "$bs_rc" = 0 ] || { echo "valgrind-sim: FAIL: base station exit status $bs_rc"; fail=1; }
[ "$field_rc" = 0 ] || { echo "valgrind-sim: FAIL: gadpp-field exit status $field_rc"; fail=1; }
# gadpp-field reports its nodes' exit statuses in its log, not in its own.
if grep -q 'exited with [1-9]' "$OUT/field.log"; then
    grep 'exited with [1-9]' "$OUT/field.log" | sed 's/^/    /'
    echo "valgrind-sim: FAIL: a node did not exit cleanly"; fail=1
fi
if grep -q '"arrived": true' "$OUT/robot.json" 2>/dev/null &&
   grep -q '"collisions": 0,' "$OUT/robot.json"; then
    echo "valgrind-sim: robot $(grep -m1 -o '"reason": "[^"]*"' "$OUT/robot.json"), $(grep -m1 -o '"paths_used": [0-9]*' "$OUT/robot.json")"
else
    echo "valgrind-sim: FAIL: the robot did not arrive without a collision (see $OUT/robot.log)"
    fail=1
fi
[ $fail -eq 0 ] && echo "valgrind-sim: passed" || echo "valgrind-sim: FAILED"
exit $fail
