#!/usr/bin/env bash
# fault_loss_heavy.sh - twice fault_loss.sh's impairment: loss 40 %, delay
# 50 ms +/- 25 ms (reordering), duplicate 10 %, on the paper's 50 m field.
# Arrival is not demanded here (a head may be declared dead for lack of
# heartbeats, alerts and paths go missing for seconds); no collision is,
# and the run must end in arrival or a safe stop that the summary reports.
set -u
. "$(dirname "$0")/fault_lib.sh"
# At 40 % loss the chain report -> head -> alert gets through with p = 0.36
# a sensing period (0.5 s), 95 % of the time within 7 periods: 3.5 s more
# for the reaction. The 50 +- 25 ms delay adds up to 75 ms to each alert ->
# path sample (one hop), which would eat the healthy median bound's margin:
# 100 + 75, rounded up.
FAULT_REACT_P95_S=5.5
FAULT_LAT_MEDIAN_MS=200
# A lost alert leaves a track where the mover was: the exact check may then
# refuse every plan until news comes or the track expires (the base
# station's expire_s, 6 s), and the latency clock runs through that stretch
# (fault_loss.sh: p95 606 and 1539 ms wall in two runs, against at most
# 57 ms in seven healthy runs; here 109 and 452 ms). So the p95 may take one expiry on top of the
# healthy bound, in wall ms at this run's speed-up.
FAULT_LAT_P95_MS=$(awk -v k="${FAULT_SPEEDUP_ARG:-3}" 'BEGIN{printf "%d", 1000 + 6000 / k}')
fault_start fault_loss_heavy --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 2 \
    --speedup "${FAULT_SPEEDUP_ARG:-3}" --min-replans 0
fault_netem --loss 0.4 --delay 50 --jitter 25 --duplicate 0.1 --seed 11
fault_finish
fault_check "no collision" "${COLLISIONS:-x}" = 0
fault_check "arrived, or a safe stop reported (status $STATUS)" "$ARRIVED" = true -o "$STATUS" = stopped
fault_check_bounds
read -r pk dr < <(sed -n 's/.*packets \([0-9]*\), dropped \([0-9]*\) .*/\1 \2/p' "$FAULT_OUT.netem")
ev=$(grep -o '"events": [0-9]*' "$FAULT_OUT/summary.json" | grep -o '[0-9]*$')
# The logger hears what got through: about 0.6 x 1.1 of the packets. Many
# more would mean traffic bypassed the impairment.
fault_check "the impairment saw the run's traffic (${pk:-0} packets, ${ev:-?} logged)" \
    awk: "${pk:-0} > 1000 && ${ev:-1e9} < 0.8 * ${pk:-0}"
fault_check "loss near 40 % (${dr:-0} of ${pk:-0})" awk: "${pk:-0} > 0 && ${dr:-0} / ${pk:-1} > 0.36 && ${dr:-0} / ${pk:-1} < 0.44"
fault_note "packets=$pk dropped=$dr"
fault_done
