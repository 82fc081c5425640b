#!/usr/bin/env bash
# reliability_inject.sh - the paper's dynamic 50 m field, run by gadpp-sim
# unchanged, while gadpp-inject (tests/actors/inject/inject.c) sits on the run's
# private network and publishes malformed, truncated, replayed and spoofed
# messages on every channel (RELIABILITY_RATE a second, 60 by default).
# gadpp-sim gives every process its own keys from a fresh key set (it runs
# authenticated by default). The receivers must refuse and count all of it,
# and the robot must still reach the goal without a collision:
#  - spoofs (a genuine message with seq and utime raised: it parses and
#    looks newer, but its MAC no longer matches) count as "auth";
#  - replays (genuine, valid MAC) count as replays / stale, or as "clock"
#    when older than the freshness window;
#  - malformed and truncated messages count as malformed ("decode"), or as
#    "auth" when they happen to parse (random bytes behind a good type hash);
#  - the robot follows no path the base station did not publish.
# The verdict is taken from the processes' own summaries (robot.json,
# basestation.json, nodes/*.stats): gadpp-sim's monitor believes any
# robot_state_t on the network, injected ones included, so its summary is
# printed but not judged.
#
#   RELIABILITY_LOSS=0.2   also lose 20 % of all datagrams (gadpp-netem)
#   RELIABILITY_SPEEDUP=3  simulation speed-up
set -u
. "$(dirname "$0")/fault_lib.sh"
SPEEDUP=${RELIABILITY_SPEEDUP:-3}
RATE=${RELIABILITY_RATE:-60}
LOSS=${RELIABILITY_LOSS:-0}
NAME=reliability_inject
[ "$LOSS" = 0 ] || NAME=reliability_inject_loss
OUT=$SIM_ROOT/build/sim/$NAME
URL='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
SPOOF=GADPP_REPORT,GADPP_HEARTBEAT,GADPP_ALERT,GADPP_ROBOT_STATE,GADPP_PATH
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

# The healthy bounds (fault_lib.sh): the injected messages must not slow
# the base station down. With 20 % loss the reaction may take 1.5 s more,
# as in fault_loss.sh (a lost report or alert costs a sensing period).
[ "$LOSS" = 0 ] || FAULT_REACT_P95_S=3.5
# And a lost alert may leave a stale track that refuses plans until it
# expires (6 s): the p95 may take one expiry more, as in fault_loss.sh.
[ "$LOSS" = 0 ] || FAULT_LAT_P95_MS=$(awk -v k="$SPEEDUP" 'BEGIN{printf "%d", 1000 + 6000 / k}')
fault_start $NAME --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "$SPEEDUP"
[ "$LOSS" = 0 ] || fault_netem --loss "$LOSS" --seed 7
nsenter -t "$FAULT_SIM" -n -- "$FBIN/gadpp-inject" --lcm-url "$URL" --duration 600 --rate "$RATE" \
    --seed 5 --spoof "$SPOOF" --summary "$OUT.inject" > "$OUT.inject.log" 2>&1 &
INJ=$!
fault_say "gadpp-inject (pid $INJ) at $RATE messages/s, keys in $FAULT_KEY_DIR, loss $LOSS"
# The injection ends with the robot's run, while every receiver still
# listens (gadpp-sim stops them next): then all it sent was heard.
robot=
for ((i = 0; i < 100; i++)); do robot=$(fault_child gadpp-robot) && break; sleep 0.1; done
while [ -n "$robot" ] && kill -0 "$robot" 2>/dev/null; do sleep 0.1; done
kill -TERM "$INJ" 2>/dev/null; wait "$INJ" 2>/dev/null; INJ=
FAULT_ROBOT=$robot
sleep 0.3
fault_finish
[ -s "$OUT.inject" ] || sim_die "gadpp-inject wrote no summary ($OUT.inject.log)"
# Latency from the base station's own summary; reaction from the log read
# under the key, so injected robot states are left out of it.
fault_check_bounds

sent() {    # sent KIND CHANNEL...: what gadpp-inject published
    local k=$1 n=0 c v; shift
    for c in "$@"; do
        v=$(awk -v c="GADPP_$c" -v k="$k" '$1 == c && $2 == k {print $3}' "$OUT.inject")
        n=$((n + ${v:-0}))
    done
    echo $n
}
# What must have been counted, allowing for datagrams LCM or the kernel
# lost under load (and the impairment's share).
f=$(awk -v l="$LOSS" 'BEGIN{print 0.7 * (1 - l)}')
atleast() { fault_check "$1 ($2 >= $f x $3)" awk: "$2 >= $f * $3 && $3 > 0"; }

R=$OUT/robot.json B=$OUT/basestation.json
fault_say "injected $(awk '$1 != "captured" {n += $3} END {print n}' "$OUT.inject") messages" \
          "($(awk '$1 == "captured" {printf "%s%s %s", s, substr($2, 7), $3; s=", "}' "$OUT.inject") heard)"
fault_say "base station: $(grep -o '"dropped_by": {[^}]*}' "$B")"
fault_say "robot: $(grep -o '"paths_received": [0-9]*' "$R"), $(grep -o '"rejected_by": {[^}]*}' "$R")"

if [ "$LOSS" != 0 ]; then
    read -r pk dr < <(sed -n 's/.*packets \([0-9]*\), dropped \([0-9]*\) .*/\1 \2/p' "$FAULT_OUT.netem" | tail -n 1)
    fault_check "the impairment dropped datagrams (${dr:-0} of ${pk:-0})" "${dr:-0}" -gt 0
fi
fault_check_robot_outcome

# The robot: GADPP_PATH.
atleast "robot: spoofed paths refused as auth" "$(fault_count "$R" rejected_by auth)" "$(sent spoofed PATH)"
# A replay older than the freshness window (path_accept.h, bs_node.h) is
# refused as clock before the seq rules see it: a replay refused all the same.
atleast "robot: replayed paths refused as replay or clock" \
    "$(( $(fault_count "$R" rejected_by replay) + $(fault_count "$R" rejected_by clock) ))" "$(sent replayed PATH)"
atleast "robot: malformed and truncated paths refused" "$(fault_count "$R" rejected_by decode)" \
    "$(( $(sent malformed PATH) + $(sent truncated PATH) ))"

# The base station: GADPP_ALERT, GADPP_ROBOT_STATE, GADPP_HEARTBEAT.
BSCH="ALERT ROBOT_STATE HEARTBEAT"
# shellcheck disable=SC2086
{
atleast "base station: spoofs refused as auth" "$(fault_count "$B" dropped_by auth)" "$(sent spoofed $BSCH)"
atleast "base station: replays refused as stale or clock" \
    "$(( $(fault_count "$B" dropped_by stale) + $(fault_count "$B" dropped_by clock) ))" "$(sent replayed $BSCH)"
atleast "base station: malformed, truncated and spoofed refused" \
    "$(( $(fault_count "$B" dropped_by malformed) + $(fault_count "$B" dropped_by auth) ))" \
    "$(( $(sent malformed $BSCH) + $(sent truncated $BSCH) + $(sent spoofed $BSCH) ))"
}

# Every sensor node hears all of GADPP_REPORT and GADPP_HEARTBEAT, and
# GADPP_TRUTH; it checks the MACs of its own cluster's (the cluster key) and
# ignores the others' as foreign, so its spoofs to refuse are its cluster's.
# The injector copies whichever report or heartbeat it heard last, so a
# cluster may get only a dozen spoofs in a run, and the impairment drops a
# datagram for every receiver at once: a fraction of a dozen is noise (a
# per-cluster bound failed 3 runs of 11 on a correct build). So each node
# must refuse its malformed, truncated and own-cluster spoofed messages
# together in proportion, and some spoof when it was sent five or more; the
# spoofs' proportion is judged over the field, one count per cluster
# (its nodes hear the same datagrams), as the check did before the cluster
# keys.
nodes=0 bad="" pooled_auth=0 pooled_own=0 seen_clusters=" "
for s in "$OUT"/nodes/node-*.stats; do
    [ -f "$s" ] || continue
    nodes=$((nodes + 1))
    v() { local x; x=$(sed -n "s/^$1=//p" "$s"); echo "${x:-0}"; }
    cl=$(v cluster)
    own=$(sent "spoofed_cluster_$cl" REPORT HEARTBEAT)
    refused=$(( $(v auth_failed) + $(v rx_malformed) ))
    want=$(( $(sent malformed REPORT HEARTBEAT) + $(sent truncated REPORT HEARTBEAT) + own ))
    awk "BEGIN{exit !($refused >= $f * $want && ($own < 5 || $(v auth_failed) >= 1) &&
                      $(v truth_malformed) >= $f * $(( $(sent malformed TRUTH) + $(sent truncated TRUTH) )))}" ||
        bad="$bad $(basename "$s" .stats) (auth $(v auth_failed) of $own, malformed $(v rx_malformed), truth $(v truth_malformed))"
    if [[ $seen_clusters != *" $cl "* ]]; then
        seen_clusters="$seen_clusters$cl "
        pooled_auth=$((pooled_auth + $(v auth_failed)))
        pooled_own=$((pooled_own + own))
    fi
done
atleast "nodes: spoofed reports and heartbeats refused as auth, one count per cluster" "$pooled_auth" "$pooled_own"
fault_say "node 1: $(tr '\n' ' ' < "$OUT/nodes/node-1.stats" | grep -o 'rx_malformed=[0-9]*\|rx_replayed=[0-9]*\|truth_malformed=[0-9]*\|auth_failed=[0-9]*' | tr '\n' ' ')"
fault_check "every node ($nodes) refused the forged, malformed and truncated reports, heartbeats and truths${bad:+:$bad}" \
    "$nodes" -gt 0 -a -z "$bad"
fault_done
