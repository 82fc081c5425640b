#!/bin/bash
# test_ompl_log.sh BENCH_PLAN - gadpp-bench-plan maps --ompl-log writes logs
# that OMPL's reader takes (make test-ompl-log): two seeds on T_30 give one
# log per radius, each read by check_ompl_log.py with OMPL's grammar and
# tables and matched run by run against maps.csv; a log with a run line cut
# out, or with a value too many, must be refused; --ompl-log is refused
# outside the maps part and for a folder that does not exist.
set -u
bench=$1
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
fail=0
ko() { echo "  FAIL $1"; fail=1; }
mkdir -p "$t/logs"
"$bench" maps --out "$t" --seeds 2 --ompl-log "$t/logs" maps/T_30.map 2> "$t/err" || { cat "$t/err"; ko "bench-plan maps --ompl-log"; }
for f in T_30_r0.3.log T_30_r0.log; do [ -s "$t/logs/$f" ] || ko "no $f"; done
bench/check_ompl_log.py "$t"/logs/*.log --csv "$t/maps.csv" || ko "the logs as OMPL reads them"
grep -c '^geometric_GADPP_' "$t/logs/T_30_r0.log" | grep -qx 2 || ko "two planners per log"
# Damaged copies must not pass.
awk 'c == 0 && /; $/ { c = 1; next } { print }' "$t/logs/T_30_r0.log" > "$t/cut.log"
if bench/check_ompl_log.py "$t/cut.log" 2> "$t/cut.err"; then ko "a log with a run missing passed"; fi
grep -q 'cut.log:.*' "$t/cut.err" || ko "the missing run is not reported with its line: $(cat "$t/cut.err")"
awk 'c == 0 && /; $/ { print $0 "1; "; c = 1; next } { print }' "$t/logs/T_30_r0.log" > "$t/extra.log"
if bench/check_ompl_log.py "$t/extra.log" 2> "$t/extra.err"; then ko "a run with a value too many passed"; fi
grep -q 'values for 17 properties' "$t/extra.err" || ko "extra value: $(cat "$t/extra.err")"
"$bench" scaling --out "$t" --ompl-log "$t/logs" 2> "$t/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--ompl-log goes with the maps part" "$t/err" || ko "--ompl-log with scaling: exit $rc"
"$bench" maps --out "$t" --ompl-log "$t/nope" maps/T_30.map 2> "$t/err"; rc=$?
[ $rc -eq 2 ] && grep -q "nope" "$t/err" || ko "--ompl-log to a missing folder: exit $rc"
[ $fail -eq 0 ] && echo "test-ompl-log: ok" || { echo "test-ompl-log: FAILED"; exit 1; }
