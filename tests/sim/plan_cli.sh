#!/bin/bash
# plan_cli.sh - gadpp-plan on good and bad arguments: outputs and exit codes.
#
#   tests/sim/plan_cli.sh [path/to/gadpp-plan]
#
# Good runs: a native map with --json (every field present, the path starts
# and ends where asked, every point of the curve lies within the stated
# tolerance of the polyline, same seed -> same result), a MovingAI scenario
# row (start and goal at cell centres), a CTU .tri map in centimetres, an SVG,
# paper mode. Bad runs: each must exit non-zero with a message on stderr
# naming the problem, and never crash (no exit status >= 128). No network;
# every run is under `timeout`. Under a minute.
set -uo pipefail

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PLAN=${1:-$ROOT/build/bin/gadpp-plan}
case $PLAN in /*) ;; *) PLAN=$ROOT/$PLAN ;; esac
OUT=$ROOT/build/tests/plan_cli
rm -rf "$OUT"
mkdir -p "$OUT"
cd "$OUT" || exit 1

pass=0
fail=0
ok() { pass=$((pass + 1)); }
ko() { fail=$((fail + 1)); echo "FAIL: $*"; }

# run NAME EXPECTED_STATUS ARGS... : stdout in NAME.out, stderr in NAME.err
run() {
    local name=$1 want=$2
    shift 2
    timeout 60 "$PLAN" "$@" >"$name.out" 2>"$name.err"
    local got=$?
    if [ "$got" -ne "$want" ]; then
        ko "$name: exit $got, expected $want ($*)"; sed 's/^/    /' "$name.err" | head -5
        return 1
    fi
    ok
    return 0
}

# expect_err NAME STATUS PATTERN ARGS... : a bad run with a message naming the problem
expect_err() {
    local name=$1 want=$2 pat=$3
    shift 3
    run "$name" "$want" "$@" || return
    if ! grep -qiE -- "$pat" "$name.err"; then
        ko "$name: stderr does not mention /$pat/:"; sed 's/^/    /' "$name.err" | head -5
    elif [ -s "$name.out" ] && ! grep -q '"ok":false' "$name.out"; then
        ko "$name: unexpected stdout: $(head -c 200 "$name.out")"
    else
        ok
    fi
}

MAPS=$ROOT/maps
T30=$MAPS/T_30.map
ARENA=$MAPS/movingai/arena.map

# --- good runs -------------------------------------------------------------
run help 0 --help && { grep -q '^usage: gadpp-plan' help.out && ok || ko "help: no usage line"; }

if run t30 0 --map "$T30" --seed 7 --radius 0.2 --json; then
    python3 - "$T30" t30.out <<'EOF' && ok || ko "t30: JSON checks"
import json, math, sys
mp, path = sys.argv[1], sys.argv[2]
text = open(path).read()
assert text.count("\n") == 1, "exactly one line (one object)"
j = json.loads(text)
for k in ("ok", "length", "grid_length", "smoothness", "max_curvature", "min_clearance",
          "time_ms", "generations", "evaluations", "control_points", "path"):
    assert k in j, "missing " + k
assert j["ok"] is True
start = goal = None
for line in open(mp):
    w = line.split("#")[0].split()
    if w and w[0] == "start": start = tuple(map(float, w[1:3]))
    if w and w[0] == "goal": goal = tuple(map(float, w[1:3]))
P, C = j["path"], j["control_points"]
assert math.dist(P[0], start) < 1e-5 and math.dist(P[-1], goal) < 1e-5, "path ends"
assert math.dist(C[0], start) < 1e-5 and math.dist(C[-1], goal) < 1e-5, "control point ends"
L = sum(math.dist(P[i], P[i + 1]) for i in range(len(P) - 1))
assert j["length"] >= math.dist(start, goal) - 1e-4, "length >= straight line"
assert abs(L - j["length"]) <= 1e-3 * j["length"], "polyline length %g vs %g" % (L, j["length"])
assert j["min_clearance"] >= 0.2 - 0.1 / 64 - 1e-6, "clearance below the radius"
assert j["generations"] > 0 and j["evaluations"] > 0 and j["time_ms"] >= 0
assert j["smoothness"] >= 0 and j["max_curvature"] >= 0 and j["grid_length"] > 0
# Density: every point of the curve lies within the tolerance of the polyline
# (1% of the radius 0.2). Cubic pieces share their joints.
d, tol = j["degree"], 0.01 * 0.2
assert abs(j["path_tolerance"] - tol) < 1e-9
assert (len(C) - 1) % d == 0
def seg_dist(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    t = ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / max(ax * ax + ay * ay, 1e-30)
    t = min(1.0, max(0.0, t))
    return math.dist(p, (a[0] + t * ax, a[1] + t * ay))
def bez(q, t):
    q = [list(v) for v in q]
    for r in range(len(q) - 1, 0, -1):
        for i in range(r):
            q[i] = [(1 - t) * q[i][0] + t * q[i + 1][0], (1 - t) * q[i][1] + t * q[i + 1][1]]
    return q[0]
k = 0  # polyline segment near the current curve point (both run forward)
worst = 0.0
for piece in range(0, len(C) - 1, d):
    for s in range(41):
        p = bez(C[piece:piece + d + 1], s / 40)
        lo, hi = max(0, k - 40), min(len(P) - 1, k + 400)
        best, bi = min((seg_dist(p, P[i], P[i + 1]), i) for i in range(lo, hi))
        k = bi
        worst = max(worst, best)
assert worst <= tol * 1.05 + 1e-6, "curve point %g from the polyline (tolerance %g)" % (worst, tol)
EOF
fi

# Same seed, same result (time aside); another seed is allowed to differ.
if run t30b 0 --map "$T30" --seed 7 --radius 0.2 --json; then
    python3 -c '
import json,sys
a,b=(json.load(open(f)) for f in sys.argv[1:3])
[d.pop(k) for d in (a, b) for k in ("time_ms", "cpu_ms")]
sys.exit(0 if a==b else 1)' t30.out t30b.out && ok || ko "t30b: same seed gave a different result"
fi

# MovingAI scenario row: start and goal at cell centres, length >= the octile optimum / 1.0824
# (the any-angle optimum is at least octile / (cos 22.5 deg * 2 / (1 + sqrt 2)) ... simply:
# >= straight-line distance).
if run scen 0 --map "$ARENA" --scen "$ARENA.scen" --scen-index 100 --json; then
    row=$(sed -n '102p' "$ARENA.scen")
    python3 - scen.out "$row" <<'EOF' && ok || ko "scen: start/goal not at the row's cell centres"
import json, math, sys
j = json.load(open(sys.argv[1]))
f = sys.argv[2].split()
s = (int(f[4]) + 0.5, int(f[5]) + 0.5); g = (int(f[6]) + 0.5, int(f[7]) + 0.5)
assert math.dist(j["path"][0], s) < 1e-5 and math.dist(j["path"][-1], g) < 1e-5
assert j["length"] >= math.dist(s, g) - 1e-4
EOF
fi

# CTU .tri in centimetres: two triangles, the map frame is the files' bounding box.
run tri 0 --map "$ROOT/tests/data/maps/two.tri" --start 200,20 --goal 20,200 --json \
    && { grep -q '"ok":true' tri.out && ok || ko "tri: not ok"; }

run svg 0 --map "$T30" --radius 0.2 --svg "$OUT/t30.svg" \
    && { grep -q '<svg' t30.svg && grep -q 'polyline' t30.svg && grep -q '^length' svg.out \
         && ok || ko "svg: drawing or text report missing"; }

# Paper mode runs to an answer (a path, or "no path" with status 1): never a crash.
timeout 120 "$PLAN" --map "$MAPS/Geometry.map" --mode paper --seed 3 >paper.out 2>paper.err
st=$?
if [ $st -eq 0 ] || { [ $st -eq 1 ] && grep -qi 'no path' paper.err; }; then ok; else ko "paper: exit $st"; fi

# A goal sealed in a box: no path, status 1, "no path" on stderr and ok:false in JSON.
cat >sealed.map <<'EOF'
gadpp-map 1
name sealed
size 10 10
resolution 0.1
start 1 1
goal 7 7
rect 5 5 9 5.4
rect 5 8.6 9 9
rect 5 5 5.4 9
rect 8.6 5 9 9
EOF
expect_err nopath 1 'no path' --map sealed.map --json
grep -q '"ok":false' nopath.out && ok || ko "nopath: JSON ok:false missing"

# --- bad input ---------------------------------------------------------------
expect_err noargs 2 'usage'
expect_err nomap 2 '--map' --start 1,1 --goal 2,2
expect_err missing 2 'no-such-file.map' --map "$OUT/no-such-file.map"
expect_err badseed 2 '--seed' --map "$T30" --seed abc
expect_err negseed 2 '--seed' --map "$T30" --seed -1
expect_err bigseed 2 '--seed' --map "$T30" --seed 4294967296
expect_err badradius 2 '--radius' --map "$T30" --radius -0.5
expect_err nanradius 2 '--radius' --map "$T30" --radius nan
expect_err infres 2 '--resolution' --map "$T30" --resolution inf
expect_err zerores 2 '--resolution' --map "$T30" --resolution 0
expect_err badpop 2 '--population' --map "$T30" --population 12x
expect_err badstart 2 '--start' --map "$T30" --start 1,x --goal 2,2
expect_err onecoord 2 '--start' --map "$T30" --start 1 --goal 2,2
expect_err outside 2 'start .*outside' --map "$T30" --start 50,1 --goal 9,9
expect_err goalout 2 'goal .*outside' --map "$T30" --start 1,1 --goal -1,9
expect_err inobstacle 2 'goal .*obstacle' --map sealed.map --start 1,1 --goal 5.2,7
expect_err mode 2 'mode' --map "$T30" --mode fast
expect_err unknown 2 'unknown option' --map "$T30" --speed 3
expect_err novalue 2 'needs a value' --map "$T30" --seed
expect_err onlystart 2 'both' --map "$T30" --start 1,1
expect_err scenrange 2 'scen-index' --map "$ARENA" --scen "$ARENA.scen" --scen-index 100000
expect_err scenmix 2 'either' --map "$ARENA" --scen "$ARENA.scen" --scen-index 1 --start 1,1 --goal 2,2
expect_err scennoidx 2 'scen-index' --map "$ARENA" --scen "$ARENA.scen"
expect_err scenmap 2 'MovingAI' --map "$T30" --scen "$ARENA.scen" --scen-index 1
expect_err movres 2 'MovingAI' --map "$ARENA" --scen "$ARENA.scen" --scen-index 1 --resolution 0.5
expect_err nostart 2 'no start' --map "$ARENA"
expect_err badmap 2 'nan.map' --map "$ROOT/tests/data/maps/nan.map" --start 1,1 --goal 2,2
expect_err badsvg 2 'no-dir' --map "$T30" --svg "$OUT/no-dir/x.svg"

echo "plan_cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
