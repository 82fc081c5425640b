#!/usr/bin/env bash
# measure_page.sh - a run's page, measured: its size, the time gadpp-viewer
# takes to write it, and the time headless Chromium takes to show it.
#
#   tools/viewer/measure_page.sh RUN_DIR [LOADS]
#
# Writes RUN_DIR/run.html again, then loads it LOADS times (default 5) from
# file:// at the middle of the run. "ready" is the page's own data-load-ms:
# from the start of navigation to the first full picture (page.html);
# "browser" is the wall time of the whole chromium --dump-dom, its start
# included. Chromium runs with no network (a namespace of its own).
set -u
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
DIR=${1:?usage: measure_page.sh RUN_DIR [LOADS]}
LOADS=${2:-5}
[[ $LOADS =~ ^[1-9][0-9]*$ ]] || { echo "measure_page: LOADS '$LOADS': a count" >&2; exit 2; }
DIR=$(cd "$DIR" && pwd) || exit 2
NS=(unshare -n)
[ "$(id -u)" -eq 0 ] || NS=(unshare -rn)
PROFILE=$(mktemp -d /tmp/gadpp-measure-page.XXXXXX)
trap 'rm -rf "$PROFILE"' EXIT
t0=$(date +%s%N)
"$ROOT/build/bin/gadpp-viewer" --quiet "$DIR" || [ $? -eq 1 ] || exit 2
t1=$(date +%s%N)
echo "measure_page: $DIR/run.html: $(stat -c %s "$DIR/run.html") bytes" \
     "($(gzip -c "$DIR/run.html" | wc -c) gzipped), written in $(( (t1 - t0) / 1000000 )) ms"
T=$(python3 "$ROOT/tools/viewer/check_page.py" span "$DIR/run.lcmlog" | awk '{printf "%.3f", ($1 + $2) / 2}')
for ((i = 1; i <= LOADS; i++)); do
    s=$(date +%s%N)
    ready=$(timeout 60 "${NS[@]}" chromium --headless --no-sandbox --disable-gpu --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$PROFILE/p" --window-size=1366,768 --dump-dom "file://$DIR/run.html#t=$T" \
        2>/dev/null | python3 "$ROOT/tools/viewer/check_page.py" attrs | sed -n 's/^load-ms=//p')
    e=$(date +%s%N)
    echo "measure_page: load $i at t=$T: ready ${ready:-?} ms, browser $(( (e - s) / 1000000 )) ms wall"
done
