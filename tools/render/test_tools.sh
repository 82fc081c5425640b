#!/bin/bash
# test_tools.sh - end-to-end checks of gadpp-render and gadpp-mapconv on the
# shipped maps: the outputs exist, say what they should, and bad input fails
# with a message naming the file. Usage: test_tools.sh BIN_DIR
set -u
BIN=${1:?usage: test_tools.sh BIN_DIR}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
check() {   # check NAME COMMAND...: the command must succeed
    local name=$1; shift
    if "$@" >"$T/out" 2>&1; then echo "  ok   $name"; else echo "  FAIL $name"; cat "$T/out"; fail=1; fi
}
refuse() {  # refuse NAME PATTERN COMMAND...: must fail, printing PATTERN
    local name=$1 pat=$2; shift 2
    if "$@" >"$T/out" 2>&1; then echo "  FAIL $name (accepted)"; fail=1
    elif grep -q -- "$pat" "$T/out"; then echo "  ok   $name"
    else echo "  FAIL $name (message)"; cat "$T/out"; fail=1; fi
}

cat >"$T/run.json" <<'J'
{"path": [[1, 1.2], [3, 5], [5, 8.4]], "control_points": [{"x": 2, "y": 3}, {"x": 4, "y": 7}],
 "trajectory": [[1, 1.2], [2.9, 5.1]], "final_pose": [5, 8.4, 1.2], "n": 3}
J
check "render map + run" "$BIN/gadpp-render" --map maps/T_30.map --path "$T/run.json" --points "1,1;2,2.5;3,3" -o "$T/t30.svg"
check "run: path drawn"        grep -q 'stroke="#2166ac"' "$T/t30.svg"
check "run: trajectory drawn"  grep -q 'stroke="#f46d43"' "$T/t30.svg"
check "run: points drawn"      grep -q '<g fill="#000000"' "$T/t30.svg"
check "render scenario"  "$BIN/gadpp-render" --map maps/scenarios/paper-100.scn --t 20 -o "$T/p100.svg"
check "scenario: 36 nodes" test "$(grep -c '<circle cx=.* r="3.50"/>' "$T/p100.svg")" -eq 36
check "render MovingAI"  "$BIN/gadpp-render" --map maps/movingai/maze512-4-0.map -o "$T/maze.svg"
refuse "render: bad map"  "short-rows.map:6: grid row 1" "$BIN/gadpp-render" --map tests/data/maps/short-rows.map -o "$T/x.svg"
printf "{,}" >"$T/bad.json"
refuse "render: bad json" "bad.json:1:2: member name expected" "$BIN/gadpp-render" --map maps/T_30.map --path "$T/bad.json" -o "$T/x.svg"
refuse "render: bad points" "is not x,y" "$BIN/gadpp-render" --map maps/T_30.map --points "1,2;oops" -o "$T/x.svg"
refuse "render: no output" "-o OUT.svg is required" "$BIN/gadpp-render" --map maps/T_30.map

check "mapconv MovingAI" "$BIN/gadpp-mapconv" maps/movingai/arena.map "$T/arena.map"
check "mapconv: header"  grep -qx 'gadpp-map 1' "$T/arena.map"
check "mapconv: y_down"  grep -qx 'y_down 1' "$T/arena.map"
check "mapconv: renders" "$BIN/gadpp-render" --map "$T/arena.map" -o "$T/arena.svg"
check "mapconv .tri"     "$BIN/gadpp-mapconv" --name two tests/data/maps/two.tri "$T/two.map"
check "mapconv: metres"  grep -qx 'size 3 3.5' "$T/two.map"
refuse "mapconv: native in" "already a native map" "$BIN/gadpp-mapconv" maps/T_30.map "$T/y.map"
refuse "mapconv: degenerate" "degenerate triangle" "$BIN/gadpp-mapconv" tests/data/maps/degenerate.tri "$T/y.map"
refuse "mapconv: missing"  "cannot open" "$BIN/gadpp-mapconv" /nonexistent.map "$T/y.map"
[ $fail -eq 0 ] && echo "test-host-tools: all passed" || { echo "test-host-tools: FAILED"; exit 1; }
