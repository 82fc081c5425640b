#!/bin/bash
# firmware_net.sh - the sensor field as 16 processes, inside a private
# network namespace (only lo, multicast routed on lo, ttl=0):
#   gadpp-field   starts one gadpp-node per node of tests/data/firmware/field16.scn
#   gadpp-truth-script  plays the scenario's obstacles on GADPP_TRUTH and
#                 injects 50 bad frames/s (garbage, truncated, version, replay)
#   gadpp-fw-check  checks every alert against the truth, kills cluster 0's
#                 head at t = 10 s and checks the failover
# then compares each node's drop counters with what was injected.
# Prints latency, failover and drop figures; exit 0 when all checks pass.
# Takes about 20 s. Every process it starts is stopped on exit.
set -u
cd "$(dirname "$0")/../.."
. tests/sim/lib.sh
sim_test_netns 0 "$0" "$@"

BIN=build/bin
SCN=tests/data/firmware/field16.scn
OUT=build/sim/firmware_net
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
DUR=16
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

# Authenticated, as a deployment runs: the injected garbage and replays must
# be refused by the same rules with the MACs checked.
sim_keys "$SCN" "$OUT/keys"

# t = 0 half a second from now, so every process is up before it
export GADPP_EPOCH_US=$(( $(date +%s%6N) + 500000 ))
export GADPP_SPEEDUP=1

timeout 40 $BIN/gadpp-fw-check --scenario $SCN --duration $DUR --lcm-url "$URL" \
    --pidfile "$OUT/pids" --kill-cluster 0 --kill-at 10 --report "$OUT/check.txt" \
    2> "$OUT/check.log" & CHECK=$!; PIDS+=($CHECK)
timeout 40 $BIN/gadpp-field --scenario $SCN --lcm-url "$URL" --pidfile "$OUT/pids" \
    --stats-dir "$OUT/stats" 2> "$OUT/field.log" & FIELD=$!; PIDS+=($FIELD)
timeout 40 $BIN/gadpp-truth-script --scenario $SCN --duration $DUR --lcm-url "$URL" \
    --garbage-hz 50 --garbage-from 1 --stats "$OUT/inject.txt" 2> "$OUT/truth.log" & TRUTH=$!; PIDS+=($TRUTH)

wait $CHECK; rc_check=$?
wait $TRUTH
kill -TERM $FIELD; wait $FIELD
cat "$OUT/check.log" | grep -v '^gadpp-fw-check: listening'

# Drops: every node that lived to the end saw every injected frame.
fail=0
get() { sed -n "s/^$1=//p" "$2"; }
inj_mal=$(get malformed "$OUT/inject.txt"); inj_ver=$(get version "$OUT/inject.txt")
inj_rep=$(get replay "$OUT/inject.txt")
echo "firmware_net: injected $(get random "$OUT/inject.txt") random, $(get short "$OUT/inject.txt") short," \
     "$(get truncated "$OUT/inject.txt") truncated, $inj_ver bad-version, $inj_rep replayed frames"
nodes=0; mal=0; ver=0; rep=0; inv=0
for f in "$OUT"/stats/node-*.stats; do
    nodes=$((nodes+1))
    m=$(get rx_malformed "$f"); v=$(get rx_bad_version "$f"); r=$(get rx_replayed "$f")
    # a replay is caught by the original sender's cluster-mates (the sender
    # itself ignores its own id); everyone else skips it as foreign
    id=$(get id "$f"); cl=$(get cluster "$f"); want=0
    while read -r sid spid scl; do
        [ "$scl" = "$cl" ] && [ "$sid" != "$id" ] || continue
        n=$(get "replay_from_$sid" "$OUT/inject.txt"); want=$((want + ${n:-0}))
    done < "$OUT/pids"
    if [ "$r" != "$want" ]; then
        echo "firmware_net: FAIL: $(basename "$f"): $r replays caught, $want injected from its cluster"
        fail=1
    fi
    mal=$((mal+m)); ver=$((ver+v)); rep=$((rep+r)); inv=$((inv+$(get rx_invalid "$f")))
    if [ "$m" != "$inj_mal" ] || [ "$v" != "$inj_ver" ]; then
        echo "firmware_net: FAIL: $(basename "$f"): malformed $m (injected $inj_mal), bad version $v (injected $inj_ver)"
        fail=1
    fi
done
echo "firmware_net: $nodes nodes reported; dropped and counted: malformed $mal, bad version $ver," \
     "replayed $rep, invalid $inv (each node: malformed $inj_mal, version $inj_ver)"
[ "$nodes" -eq 15 ] || { echo "firmware_net: FAIL: expected 15 surviving nodes' stats, got $nodes"; fail=1; }
[ "$rep" -gt 0 ] || { echo "firmware_net: FAIL: no replay was detected"; fail=1; }
[ $fail -eq 0 ] && echo "firmware_net: every surviving node counted exactly the malformed, bad-version and" \
     "replayed frames injected (replays: those of its own cluster)"
if [ $rc_check -ne 0 ] || [ $fail -ne 0 ]; then echo "firmware_net: FAILED (logs in $OUT)"; exit 1; fi
echo "firmware_net: passed"
