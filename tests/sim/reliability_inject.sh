#!/usr/bin/env bash
# reliability_inject.sh - the paper's dynamic 50 m field, run by gadpp-sim
# unchanged, while gadpp-inject (tests/fuzz/inject.c) sits on the run's
# private network and publishes malformed, truncated, replayed and spoofed
# messages on every channel. With a deployment key (gadpp-keygen, handed to
# every process through GADPP_KEY_FILE) the receivers must refuse them all
# and count them, and the run must still reach the goal without collision:
#  - spoofs (valid-looking, seq raised, MAC broken) of alerts and paths are
#    counted as authentication failures, one for one;
#  - replays (genuine, valid MAC) are counted as stale / replayed;
#  - malformed and truncated messages are counted as malformed (or, behind
#    a good type hash, fail authentication first).
# RELIABILITY_KEY=0 runs the same without a key (only the MAC checks go).
set -u
. "$(dirname "$0")/fault_lib.sh"
SPEEDUP=${RELIABILITY_SPEEDUP:-3}
RATE=${RELIABILITY_RATE:-60}
NAME=reliability_inject
OUT=$SIM_ROOT/build/sim/$NAME
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
INJ=

rel_cleanup() {
    if [ -n "$INJ" ]; then kill -TERM "$INJ" 2>/dev/null; wait "$INJ" 2>/dev/null; fi
    fault_cleanup
}
trap rel_cleanup EXIT

for b in gadpp-inject gadpp-keygen; do
    [ -x "$FBIN/$b" ] || sim_die "$FBIN/$b is missing: run 'make' first"
done
mkdir -p "$SIM_ROOT/build/sim"
if [ "${RELIABILITY_KEY:-1}" = 1 ]; then
    KEY=$SIM_ROOT/build/sim/$NAME.key
    rm -f "$KEY"
    "$FBIN/gadpp-keygen" "$KEY" || sim_die "gadpp-keygen failed"
    export GADPP_KEY_FILE=$KEY
else
    unset GADPP_KEY_FILE
fi

fault_start $NAME --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "$SPEEDUP" --max-latency-ms 60000
nsenter -t "$FAULT_SIM" -n -- "$FBIN/gadpp-inject" --lcm-url "$URL" --duration 600 --rate "$RATE" \
    --seed 5 --summary "$OUT.inject" > "$OUT.inject.log" 2>&1 &
INJ=$!
fault_say "gadpp-inject (pid $INJ) at $RATE messages/s, key ${GADPP_KEY_FILE:-none}"
fault_finish
kill -TERM "$INJ" 2>/dev/null; wait "$INJ" 2>/dev/null; INJ=
fault_check_arrival
sent() { awk -v c="$1" -v k="$2" '$1 == c && $2 == k {print $3}' "$OUT.inject"; }
fault_say "injected: $(awk '$1 != "captured" {n += $3} END {print n}' "$OUT.inject") messages"
cat "$OUT.inject" | sed 's/^/    /'
fault_say "base station: $(grep -o '"dropped_by": {[^}]*}' "$OUT/basestation.json")"
fault_say "robot: $(grep -o '"paths_received": [0-9]*' "$OUT/robot.json"), $(grep -o '"rejected_by": {[^}]*}' "$OUT/robot.json")"
fault_done
