#!/usr/bin/env bash
# tables_count.sh - tools/sim/paper-tables counts every started run and
# never turns a missing figure into 0: its --table-only mode on four made-up
# runs (one per field): a passed one with every figure, a passed one whose
# robot accepted no path (first_path_s null) and no driven trajectory, a
# failed one, and one that left no summary at all (a crash).
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
T=$(mktemp -d /tmp/tables_count.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0
check() { if eval "$2"; then echo "tables_count: ok: $1"; else echo "tables_count: FAIL: $1"; fails=$((fails + 1)); fi; }

summary() { # DIR PASSED FIRST_PATH DRIVEN FAILURES
    mkdir -p "$1"
    cat > "$1/summary.json" <<JSON
{
  "speedup": 6,
  "passed": $2,
  "failures": [$5],
  "plan_ms": {"n": 3, "median": 10.000, "p95": 20.000, "max": 20.000, "mean": 12.000, "first": 12.500, "total": 36.000},
  "planner_run_ms": {"n": 4, "median": 10.000, "p95": 20.000, "max": 20.000, "mean": 12.000, "total": 48.000},
  "path_length": 73.000,
  "path_length_grid": 80.00,
  "smoothness": 2.5,
  "first_path_s": $3,
  "reaction_s": {"mover_events": 2, "resolved": 2, "by_new_path": 2, "by_mover": 0, "unresolved": 0, "median": 0.400, "p95": 0.600, "max": 0.600, "mean": 0.500, "replan_median": 0.400, "replan_p95": 0.600, "replan_max": 0.600, "replan_mean": 0.500, "clock": "sim"},
  "driven": $4
}
JSON
}
R=$T/runs
summary "$R/paper-50-static-seed1" true 0.300 '{"points": 300, "length_m": 74.000, "length_grid": 79.00, "smoothness": 1.5, "max_turn_rad": 0.2},' ""
summary "$R/paper-100-static-seed1" true null 'null,' ""
summary "$R/paper-50-seed1" false 0.250 '{"points": 300, "length_m": 88.000, "length_grid": 95.00, "smoothness": 90, "max_turn_rad": 1.0},' '"1 collision(s)"'
mkdir -p "$R/paper-100-seed1"   # started, crashed: no summary.json
echo "137 12" > "$R/paper-100-seed1.rc"

"$ROOT/tools/sim/paper-tables" --seeds 1 --out "$T" --table-only > "$T/out.txt" 2>&1
rc=$?
check "paper-tables --table-only exits 0" '[ $rc -eq 0 ]'
MD=$T/tables.md TSV=$T/runs.tsv
check "every started run in the denominator (1/1, 1/1, 0/1, 0/1)" \
    'grep -q "^| runs passed.* | 1/1 | 1/1 | 0/1 | 0/1 |$" "$MD"'
check "the crashed run is failed with its reason" \
    'grep -q "^- paper-100 seed 1: no summary: gadpp-sim exited with status 137" "$MD"'
check "the failed run keeps its reason" 'grep -q "^- paper-50 seed 1: \"1 collision(s)\"" "$MD"'
check "a null first path is \"-\" in runs.tsv, not 0" \
    '[ "$(awk -F"\t" "\$1 == \"paper-100-static\" {print \$4}" "$TSV")" = - ]'
check "the crashed run has no figures, only dashes" \
    '[ "$(awk -F"\t" "\$1 == \"paper-100\" {print \$4 \$7 \$10}" "$TSV")" = --- ]'
check "Table 5's end-to-end row says missing for the field without a first path" \
    'grep -q "^| ours, end to end.* | 0.300 ± 0.000 (1) | missing | 0.250 ± 0.000 (1) | missing |$" "$MD"'
check "the wall row divides by the speed-up (0.300 / 6)" \
    'grep -q "^| ours, the same in wall s.* | 0.050 ± 0.000 (1) |" "$MD"'
check "the driven length is the robot's, the planned the curves'" \
    'grep -q "^| ours, driven: metres | 74.0 ± 0.0 (1) | missing | 88.0 ± 0.0 (1) | missing |$" "$MD" &&
     grep -q "^| ours, planned: metres | 73.0 ± 0.0 (1) | 73.0 ± 0.0 (1) | 73.0 ± 0.0 (1) | missing |$" "$MD"'
check "the reaction events are summed over the runs" \
    'grep -q "^| events .* | 2 (1) | 2 (1) | 2 (1) | missing |$" "$MD"'
if [ $fails -ne 0 ]; then sed 's/^/    /' "$MD"; echo "tables_count: FAILED ($fails)"; exit 1; fi
echo "tables_count: passed"
