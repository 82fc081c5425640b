#!/usr/bin/env bash
# test_viewer.sh - the replay viewer's page in a real browser (make
# test-viewer). A short real run (tools/viewer/short.scn through gadpp-sim
# at speed-up 4) writes run.html; headless Chromium loads it from file://,
# the timeline is moved to chosen times (the URL fragment drives the
# scrubber and the keys, see page.html) and the robot the page drew is
# compared with the robot states in the log, read independently
# (check_page.py); screenshots are taken and must not be blank; any console
# message or page error fails. Then damaged logs (cut short, a corrupt frame
# in the middle, a message that fails the wire check, not a log at all, an
# empty one) must give a page that says what was wrong, or a clear error,
# never a crash.
#
# Chromium runs in a network namespace of its own with no interface up:
# the page needs no network, and the browser gets none.
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BIN=$ROOT/build/bin
OUT=$ROOT/build/sim/test_viewer
CHECK=$ROOT/tools/viewer/check_page.py
VIEWER=$BIN/gadpp-viewer
fail=0
say() { echo "test_viewer: $*"; }
bad() { say "FAIL: $*"; fail=1; }

BROWSER=$(command -v chromium || command -v chromium-browser) || {
    say "FAIL: chromium is missing: run 'make deps'"; exit 1; }
NS=(unshare -n)
[ "$(id -u)" -eq 0 ] || NS=(unshare -rn)
PROFILE=$(mktemp -d /tmp/gadpp-viewer-chromium.XXXXXX)
trap 'rm -rf "$PROFILE"' EXIT
SIZE=1366,768   # a laptop's screen

# browse URL ARGS...: headless Chromium on URL; its stderr kept in
# $PROFILE/stderr (the console lines are what matter).
browse() {
    local url=$1; shift
    timeout 60 "${NS[@]}" "$BROWSER" --headless --no-sandbox --disable-gpu --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --disable-default-apps --disable-extensions --user-data-dir="$PROFILE/profile" \
        --enable-logging=stderr --v=0 --window-size=$SIZE "$@" "$url" 2> "$PROFILE/stderr"
}
# The page writes nothing to the console when all is well: any console
# line of the page (error, warning, an uncaught exception) fails. Lines of
# Chromium's own pages (source chrome://..., e.g. "Slow network is detected"
# from its built-in UI when the machine is loaded) are not the page's.
console_clean() {
    local what=$1 lines
    lines=$(grep ':CONSOLE' "$PROFILE/stderr" | grep -v 'source: chrome://')
    [ -z "$lines" ] || bad "$what: console output: $(echo "$lines" | head -n 3)"
}
# dom URL: <body>'s data-* of the page after load, as name=value lines.
dom() { browse "$1" --dump-dom | python3 "$CHECK" attrs; }
attr() { echo "$1" | sed -n "s/^$2=//p"; }
near() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= tol) }'; }

# 1. A short real run, with its page made by gadpp-sim itself.
t0=$(date +%s.%N)
"$ROOT/tools/sim/gadpp-sim" --scenario "$ROOT/tools/viewer/short.scn" --seed 1 --speedup 4 \
    --quiet --out "$OUT" > "$OUT.out" 2>&1
rc=$?
say "gadpp-sim exit status $rc, $(awk "BEGIN{printf \"%.1f\", $(date +%s.%N) - $t0}") s wall"
PAGE=$OUT/run.html
tail -n 3 "$OUT.out" | head -n 1 | grep -qx "viewer: $PAGE" ||
    bad "gadpp-sim did not print 'viewer: $PAGE' just before its last two lines"
tail -n 2 "$OUT.out" | head -n 1 | grep -q '^summary: ' && tail -n 1 "$OUT.out" | grep -q '^picture: ' ||
    bad "gadpp-sim's last two lines are not summary: and picture:"
[ -s "$PAGE" ] || { bad "no $PAGE (gadpp-sim output in $OUT.out)"; exit 1; }
say "page: $(stat -c %s "$PAGE") bytes"

# 2. Self-contained: nothing the browser would fetch.
if grep -Eiq 'https?://|<link|<img|<iframe|src=|@import|url\(' "$PAGE"; then
    bad "the page refers to something outside itself: $(grep -Eio '.{20}(https?://|<link|<img|<iframe|src=|@import|url\().{20}' "$PAGE" | head -n 2)"
fi

# 3. The robot drawn at chosen times against the log; screenshots.
LOG=$OUT/run.lcmlog
read -r s0 s1 < <(python3 "$CHECK" span "$LOG") || { bad "no robot state in $LOG"; exit 1; }
k=0
for frac in 0.15 0.5 0.93; do
    k=$((k + 1))
    T=$(awk "BEGIN{printf \"%.3f\", $s0 + $frac * ($s1 - $s0)}")
    read -r ex ey eh es < <(python3 "$CHECK" pose "$LOG" "$T")
    tw0=$(date +%s.%N)
    a=$(dom "file://$PAGE#t=$T")
    tw=$(awk "BEGIN{printf \"%.2f\", $(date +%s.%N) - $tw0}")
    console_clean "t=$T"
    [ "$(attr "$a" ready)" = 1 ] || bad "t=$T: the page did not finish (data-ready '$(attr "$a" ready)')"
    [ "$(attr "$a" errors)" = 0 ] || bad "t=$T: $(attr "$a" errors) page error(s)"
    near "$(attr "$a" t)" "$T" 0.0005 || bad "t=$T: the page is at t=$(attr "$a" t)"
    px=$(attr "$a" robot-x) py=$(attr "$a" robot-y) ph=$(attr "$a" robot-heading)
    # The page keeps coordinates to the centimetre: 2 cm is its rounding.
    near "${px:-1e9}" "$ex" 0.02 && near "${py:-1e9}" "$ey" 0.02 ||
        bad "t=$T: robot drawn at ($px, $py), the log says ($ex, $ey)"
    near "${ph:-1e9}" "$eh" 0.01 || bad "t=$T: heading drawn $ph, the log says $eh"
    [ "$(attr "$a" robot-status)" = "$es" ] || bad "t=$T: status drawn '$(attr "$a" robot-status)', the log says '$es'"
    [ "$(attr "$a" drawn-pixels)" -ge 300 ] 2>/dev/null || bad "t=$T: blank map ($(attr "$a" drawn-pixels) drawn pixels)"
    [ "$(attr "$a" movers)" -ge 1 ] 2>/dev/null || bad "t=$T: no mover drawn"
    say "t=$T: robot ($px, $py) $(attr "$a" robot-status), log ($ex, $ey) $es; plan $(attr "$a" plan)," \
        "$(attr "$a" movers) mover(s), heads $(attr "$a" heads); page ready in $(attr "$a" load-ms) ms" \
        "(browser $tw s wall)"
    browse "file://$PAGE#t=$T" --screenshot="$OUT/shot-$k.png" > /dev/null
    console_clean "screenshot t=$T"
    read -r w h colours inked < <(python3 "$CHECK" png "$OUT/shot-$k.png") ||
        { bad "t=$T: no screenshot"; continue; }
    say "shot-$k.png: ${w}x$h, $colours colours, $inked inked"
    [ "$colours" -ge 50 ] && awk "BEGIN{exit !($inked >= 0.02)}" ||
        bad "t=$T: the screenshot looks blank ($colours colours, $inked inked)"
done

# Keys: right, right, left steps 0.5 s each, through the page's own handler.
T=$(awk "BEGIN{printf \"%.3f\", $s0 + 0.4 * ($s1 - $s0)}")
T2=$(awk "BEGIN{printf \"%.3f\", $T + 0.5}")
read -r ex ey _ _ < <(python3 "$CHECK" pose "$LOG" "$T2")
a=$(dom "file://$PAGE#t=$T&keys=ArrowRight,ArrowRight,ArrowLeft")
console_clean "keys"
near "$(attr "$a" t)" "$T2" 0.0005 || bad "keys: ->, ->, <- from $T went to $(attr "$a" t), not $T2"
near "$(attr "$a" robot-x)" "$ex" 0.02 && near "$(attr "$a" robot-y)" "$ey" 0.02 ||
    bad "keys: robot drawn at ($(attr "$a" robot-x), $(attr "$a" robot-y)), the log says ($ex, $ey)"

# 4. Damaged input: a page that says so and draws what could be read, or a
# clear error; never a crash (a status above 2).
damaged() {
    local name=$1 want_rc=$2 want_err=$3 want_dom=$4 d=$OUT/damaged-$1 rc msg a
    rm -rf "$d"; mkdir -p "$d"
    cp "$OUT/summary.json" "$d/"
    cp "$OUT/$name.lcmlog" "$d/run.lcmlog" 2>/dev/null
    msg=$("$VIEWER" --quiet "$d" 2>&1); rc=$?
    [ "$rc" -eq "$want_rc" ] || bad "$name: gadpp-viewer exit $rc, expected $want_rc ($msg)"
    echo "$msg" | grep -q "$want_err" || bad "$name: gadpp-viewer said '$msg', expected '$want_err'"
    say "$name: exit $rc: $(echo "$msg" | head -n 1)"
    [ -n "$want_dom" ] || { [ ! -e "$d/run.html" ] || bad "$name: a page was written"; return; }
    browse "file://$d/run.html" --dump-dom > "$d/dom.html"
    console_clean "$name"
    grep -q "$want_dom" "$d/dom.html" || bad "$name: the page does not say '$want_dom'"
    a=$(python3 "$CHECK" attrs < "$d/dom.html")
    [ "$(attr "$a" errors)" = 0 ] && [ "$(attr "$a" ready)" = 1 ] || bad "$name: page errors or not ready"
}
size=$(stat -c %s "$LOG")
head -c $((size - 37)) "$LOG" > "$OUT/cut.lcmlog"
python3 "$CHECK" corrupt "$LOG" "$OUT/corrupt.lcmlog"
python3 "$CHECK" bad-event "$LOG" "$OUT/badmsg.lcmlog"
head -c 4000 /dev/urandom | tr -d '\355' > "$OUT/noise.lcmlog"   # no 0xED: no sync word
: > "$OUT/empty.lcmlog"
damaged cut 1 "cut off" "The log is damaged"
damaged corrupt 1 "corrupt event frame" "The log is damaged"
damaged badmsg 1 "failed the wire check" "failed the wire check"
damaged noise 2 "not an LCM event log" ""
damaged empty 0 "" "no robot state"
for d in cut corrupt; do
    a=$(python3 "$CHECK" attrs < "$OUT/damaged-$d/dom.html" 2>/dev/null)
    [ -n "$(attr "$a" robot-x)" ] || bad "$d: the page drew no robot from what could be read"
done
msg=$("$VIEWER" /nonexistent 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "not a directory" || bad "missing RUN_DIR: exit $rc, '$msg'"
msg=$("$VIEWER" "$OUT" --bogus 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$msg" | grep -q "unknown option" || bad "bad option: exit $rc, '$msg'"

# 5. lcm-spy's view: the run's log decoded in Java by the generated types,
# found by fingerprint as lcm-spy finds them (tools/lcmspy); a message cut
# short must not decode.
JCP=/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$ROOT/build/java/gadpp-lcm.jar
out=$(java -cp "$JCP" LogDecode "$LOG" 2>&1); rc=$?
say "lcm-spy types: $(echo "$out" | tail -n 1)"
[ $rc -eq 0 ] || bad "LogDecode on the run's log: exit $rc: $(echo "$out" | tail -n 3)"
for ch in GADPP_TRUTH GADPP_HEARTBEAT GADPP_ALERT GADPP_ROBOT_STATE GADPP_PATH; do
    echo "$out" | grep -Eq "^LogDecode: $ch: ([0-9]+) events, \1 decoded as gadpp\." ||
        bad "LogDecode: $ch did not decode in full ($(echo "$out" | grep "$ch:"))"
done
java -cp "$JCP" LogDecode "$OUT/badmsg.lcmlog" > /dev/null 2>&1
[ $? -eq 1 ] || bad "LogDecode accepted a robot state cut short"

[ $fail -eq 0 ] || { say "FAILED (outputs in $OUT)"; exit 1; }
say "passed"
