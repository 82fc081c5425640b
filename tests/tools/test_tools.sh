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
# ROS map_server: a 20 x 10 pixel P5 image at 0.5 m, a wall with a gap at the
# top; every tool that takes a map reads the YAML beside it.
{ printf 'P5\n20 10\n255\n'; for r in 0 1 2 3 4 5 6 7 8 9; do for c in $(seq 0 19); do
    if [ $c -eq 10 ] && [ $r -ge 3 ]; then printf '\000'; else printf '\376'; fi; done; done; } > "$T/room.pgm"
printf 'image: room.pgm\nresolution: 0.5\norigin: [-5.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' > "$T/room.yaml"
check "mapconv ROS"      "$BIN/gadpp-mapconv" "$T/room.yaml" "$T/room.map"
check "mapconv ROS: size" grep -qx 'size 10 5' "$T/room.map"
check "mapconv ROS: wall" grep -q '^polygon ' "$T/room.map"
check "render ROS"       "$BIN/gadpp-render" --map "$T/room.yaml" -o "$T/room.svg"
check "plan ROS"         sh -c "'$BIN/gadpp-plan' --map '$T/room.yaml' --start -4,1 --goal 4,1 --json > '$T/plan.json'"
check "plan ROS: detour" python3 -c "import json,sys; r=json.load(open('$T/plan.json')); sys.exit(0 if r['ok'] and r['length'] > 8.5 else 1)"
printf 'image: room.pgm\nresolution: 0.5\norigin: [-5.0, 0.0]\n' > "$T/bad.yaml"
refuse "mapconv ROS: bad origin" "bad.yaml:3: origin: expected" "$BIN/gadpp-mapconv" "$T/bad.yaml" "$T/y.map"
refuse "plan ROS: bad origin" "bad.yaml:3: origin: expected" "$BIN/gadpp-plan" --map "$T/bad.yaml" --start 0,0 --goal 1,1
refuse "mapconv ROS: --cell" "is for MovingAI maps" "$BIN/gadpp-mapconv" --cell 2 "$T/room.yaml" "$T/y.map"
[ $fail -eq 0 ] && echo "test-host-tools: all passed" || { echo "test-host-tools: FAILED"; exit 1; }
