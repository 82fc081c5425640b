#!/usr/bin/env bash
# fault_none.sh - the control: the same run as the other fault scripts
# (paper-50, seed 1, speed-up 3) with no fault at all, so that a failure
# seen under a fault can be told from one the system has anyway.
set -u
. "$(dirname "$0")/fault_lib.sh"
fault_start fault_none --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 \
    --speedup "${FAULT_SPEEDUP_ARG:-3}"
fault_finish
fault_check_arrival
fault_check_bounds
fault_done
