#!/usr/bin/env bash
# basestation_bench.sh - alert-to-path latency and plan time of the base
# station on the paper's 100 m x 100 m field with 10 moving obstacles
# (maps/scenarios/paper-100.scn), in a private network namespace. The heads
# are driven by the scenario's scripted obstacles (gadpp-alert-script
# --scenario), the robot follows every new path, the base station replans
# as alerts come. Simulation runs at GADPP_SPEEDUP (default 2) so the
# ~60 s drive takes ~30 s; plan times are wall-clock and do not scale.
# Writes build/bench/basestation.json (the base station's summary) and
# prints the figures.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="$ROOT/build/bin"
SCN="${BS_BENCH_SCENARIO:-$ROOT/maps/scenarios/paper-100.scn}"
. "$ROOT/tests/sim/lib.sh"
sim_test_netns 90 "$0" "$@"
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'

OUT="$ROOT/build/bench/basestation"
rm -rf "$OUT"
mkdir -p "$OUT"
PIDS=()
cleanup() {
    for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
}
trap cleanup EXIT

# Start, goal, radius and speed from the scenario.
read -r SX SY < <(awk '$1=="start"{print $2, $3}' "$SCN")
read -r GX GY < <(awk '$1=="goal"{print $2, $3}' "$SCN")
RADIUS=$(awk '$1=="robot"{for(i=2;i<NF;i++) if($i=="radius") print $(i+1)}' "$SCN")
SPEED=$(awk '$1=="robot"{for(i=2;i<NF;i++) if($i=="speed") print $(i+1)}' "$SCN")
HEADING=$(awk -v sx="$SX" -v sy="$SY" -v gx="$GX" -v gy="$GY" 'BEGIN{print atan2(gy-sy, gx-sx)}')
printf '0.0 robot %s %s %s\n0.2 follow %s\n' "$SX" "$SY" "$HEADING" "$SPEED" > "$OUT/script.txt"

export GADPP_EPOCH_US=$(( $(date +%s%6N) + 1000000 ))
export GADPP_SPEEDUP="${GADPP_SPEEDUP:-2}"

# --insecure on purpose: the scripted heads do not sign (a bench of planning)
"$BIN/gadpp-basestation" --insecure --scenario "$SCN" --lcm-url "$URL" --summary "$OUT/summary.json" \
    > "$OUT/bs.log" 2>&1 &
BS=$!; PIDS+=("$BS")
sleep 0.5
"$BIN/gadpp-alert-script" --script "$OUT/script.txt" --scenario "$SCN" --goal "$GX,$GY" \
    --radius "$RADIUS" --tail 200 --lcm-url "$URL" > "$OUT/heads.log" 2>&1 &
HEADS=$!; PIDS+=("$HEADS")
set +e
timeout 75 tail --pid="$HEADS" -f /dev/null
set -e
kill -TERM "$HEADS" 2>/dev/null || true
kill -TERM "$BS"
wait "$BS" || true
mkdir -p "$ROOT/build/bench"
cp "$OUT/summary.json" "$ROOT/build/bench/basestation.json"

S="$OUT/summary.json"
get() { python3 -c "import json,sys; d=json.load(open('$S')); print($1)"; }
echo "base station on $(basename "$SCN") (speed-up $GADPP_SPEEDUP):"
tail -n 3 "$OUT/heads.log" | sed 's/^/  /'
echo "  replans $(get "d['replans']"), published $(get "d['published']"), kept by hysteresis $(get "d['rejected_hysteresis']"), failed $(get "d['plan_failed']")"
echo "  reasons $(get "d['reasons']")"
echo "  plan time in the base station: median $(get "d['plan_ms'].get('median')") ms, p95 $(get "d['plan_ms'].get('p95')") ms, max $(get "d['plan_ms'].get('max')") ms (n=$(get "d['plan_ms']['n']"))"
echo "  alert -> path, receipt to publish (wall): median $(get "d['latency_recv_ms'].get('median')") ms, p95 $(get "d['latency_recv_ms'].get('p95')") ms (n=$(get "d['latency_recv_ms']['n']"))"
echo "  alert -> path, header utime to publish (sim): median $(get "d['latency_ms'].get('median')") ms, p95 $(get "d['latency_ms'].get('p95')") ms"
echo "  summary: build/bench/basestation.json"
