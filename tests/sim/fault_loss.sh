#!/usr/bin/env bash
# fault_loss.sh - the paper's dynamic 50 m field with every LCM datagram
# impaired as netem would (loss 20 %, delay 20 ms +/- 10 ms, duplicate 5 %),
# inside the run's private namespace only. The protocol must survive it:
# sequence numbers drop the duplicates, periodic robot states, heartbeats
# and alert snapshots make up for the losses. The robot must still arrive
# without a collision; the impairment's own counts are checked too, so a
# rule that never matched cannot pass.
set -u
. "$(dirname "$0")/fault_lib.sh"
SPEEDUP=${FAULT_SPEEDUP_ARG:-3}
# A lost report or alert delays what the base station knows by a sensing
# period (0.5 s): at 20 % loss per datagram the chain report -> head ->
# alert gets through with p = 0.64 a period, 95 % of the time within 3
# periods, so the reaction may take 1.5 s more than the healthy bound. The
# 20 +- 10 ms delay adds at most 30 ms to alert -> path (one hop: the path
# is stamped when it leaves), inside the healthy bound's margin.
FAULT_REACT_P95_S=3.5
# A lost alert leaves a track where the mover was: the exact check may then
# refuse every plan until news comes or the track expires (the base
# station's expire_s, 6 s), and the latency clock runs through that stretch
# (two runs of this scenario: p95 606 and 1539 ms wall, against at most 57
# ms in seven healthy runs). So the p95 may take one expiry on top of the
# healthy bound, in wall ms at this run's speed-up.
FAULT_LAT_P95_MS=$(awk -v k="${FAULT_SPEEDUP_ARG:-3}" 'BEGIN{printf "%d", 1000 + 6000 / k}')
fault_start fault_loss --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "$SPEEDUP"
fault_netem --loss 0.2 --delay 20 --jitter 10 --duplicate 0.05 --seed 7
fault_finish
fault_check_arrival
fault_check_bounds
read -r pk dr dp < <(sed -n 's/.*packets \([0-9]*\), dropped \([0-9]*\) .*duplicated \([0-9]*\),.*/\1 \2 \3/p' \
    "$FAULT_OUT.netem")
ev=$(grep -o '"events": [0-9]*' "$FAULT_OUT/summary.json" | grep -o '[0-9]*$')
# The logger hears what got through, about 0.8 x 1.05 of the packets: many
# more would mean traffic bypassed the impairment (fail-open).
fault_check "the impairment saw the run's traffic (${pk:-0} packets, ${ev:-?} logged)" \
    awk: "${pk:-0} > 1000 && ${ev:-1e9} < 0.95 * ${pk:-0}"
pk=${pk:-0} dr=${dr:-0} dp=${dp:-0}
fault_check "loss near 20 % ($dr of $pk)" awk: "$pk > 0 && $dr / $pk > 0.17 && $dr / $pk < 0.23"
fault_check "duplicates near 5 % of the kept ($dp)" awk: "$pk > $dr && $dp / ($pk - $dr) > 0.03 && $dp / ($pk - $dr) < 0.07"
# What the receivers did with the duplicates and the gaps.
fault_say "base station messages: $(grep -o '"dropped_by": {[^}]*}' "$FAULT_OUT/basestation.json")"
fault_say "robot paths: $(grep -o '"paths_received": [0-9]*' "$FAULT_OUT/robot.json"), $(grep -o '"rejected_by": {[^}]*}' "$FAULT_OUT/robot.json")"
fault_note "packets=$pk dropped=$dr duplicated=$dp"
fault_done
