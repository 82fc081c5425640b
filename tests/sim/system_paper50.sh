#!/usr/bin/env bash
# system_paper50.sh - the whole system on the paper's dynamic 50 m field:
# 16 sensor-node processes, the base station and the robot/world process
# over LCM in a private network namespace, at 2x speed (about 35 s).
set -u
. "$(dirname "$0")/lib.sh"
system_run system_paper50 --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup 2 --quiet || exit 1
echo "system_paper50: passed"
