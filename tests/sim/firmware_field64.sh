#!/bin/bash
# firmware_field64.sh [SPEEDUP] - 64 sensor nodes (tests/data/firmware/field64.scn,
# sixteen 2 x 2 clusters) started by gadpp-field in a private network
# namespace, the scenario's obstacles played on GADPP_TRUTH, every alert
# checked by gadpp-fw-check. Not part of `make test` (64 processes load both
# cores for ~25 s). Default speed-up 0.5: on the shared 2-core VM, at 1.0
# the nodes fall behind and most reports miss the 50 ms aggregation window
# (counted as rx_stale), which the checker then reports as flicker.
set -u
cd "$(dirname "$0")/../.."
. tests/sim/lib.sh
sim_test_netns 0 "$0" "$@"
SCN=tests/data/firmware/field64.scn
OUT=build/sim/firmware_field64
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
rm -rf "$OUT"; mkdir -p "$OUT/stats"
PIDS=()
cleanup() {
    for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
    sleep 0.3
    for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
    # the nodes the launcher started, should it not have stopped them
    [ -f "$OUT/pids" ] && while read -r _ pid _; do kill -KILL "$pid" 2>/dev/null; done < "$OUT/pids"
    wait 2>/dev/null
}
trap cleanup EXIT
trap 'exit 130' INT TERM
sim_keys "$SCN" "$OUT/keys"   # the 64 nodes sign and check, as deployed
export GADPP_EPOCH_US=$(( $(date +%s%6N) + 700000 )) GADPP_SPEEDUP=${1:-0.5}
timeout 90 build/bin/gadpp-fw-check --scenario $SCN --lcm-url "$URL" 2> "$OUT/check.log" & C=$!; PIDS+=($C)
timeout 90 build/bin/gadpp-field --scenario $SCN --lcm-url "$URL" --stats-dir "$OUT/stats" \
    --pidfile "$OUT/pids" 2> "$OUT/field.log" & F=$!; PIDS+=($F)
timeout 90 build/bin/gadpp-truth-script --scenario $SCN --lcm-url "$URL" 2> "$OUT/truth.log" & T=$!; PIDS+=($T)
wait $C; rc=$?
wait $T; kill -TERM $F; wait $F
grep -v "as expected\|listening" "$OUT/check.log"
n=$(ls "$OUT"/stats | wc -l)
heads=$(grep -l '^takeovers=1' "$OUT"/stats/*.stats | wc -l)
stale=$(cat "$OUT"/stats/*.stats | sed -n 's/^rx_stale=//p' | awk '{s+=$1} END {print s+0}')
reports=$(cat "$OUT"/stats/*.stats | sed -n 's/^reports=//p' | awk '{s+=$1} END {print s+0}')
qfull=$(cat "$OUT"/stats/*.stats | sed -n 's/^queue_full=//p' | awk '{s+=$1} END {print s+0}')
echo "firmware_field64: $n nodes stopped cleanly, $heads heads, $reports reports sent," \
     "$stale received too late (stale), $qfull queue overflows"
[ "$n" -eq 64 ] && [ "$heads" -eq 16 ] && [ $rc -eq 0 ] && { echo "firmware_field64: passed"; exit 0; }
echo "firmware_field64: FAILED (logs in $OUT)"; exit 1
