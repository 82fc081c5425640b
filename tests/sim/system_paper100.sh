#!/usr/bin/env bash
# system_paper100.sh - the whole system on the paper's dynamic 100 m field:
# 36 sensor-node processes, the base station and the robot/world process
# over LCM in a private network namespace, at 2x speed (about 55 s).
set -u
. "$(dirname "$0")/lib.sh"
system_run system_paper100 --scenario "$SIM_ROOT/maps/scenarios/paper-100.scn" --seed 1 \
    --speedup 2 --quiet || exit 1
echo "system_paper100: passed"
