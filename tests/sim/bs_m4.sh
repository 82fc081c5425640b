#!/usr/bin/env bash
# bs_m4.sh - the base station's planner on the emulated Cortex-M4F (make
# test-bs-m4; basestation/README.md, "The planner on the M4F"):
#   1. bs_m4_compare against QEMU mps2-an386 running gadpp-bs-m4.elf
#      (-icount shift=0, UART0 on a unix socket): 8 plan and replan requests
#      drawn as the base station draws them must give the host planner's
#      results bit for bit; a corrupt frame is dropped by the board, a
#      request of another version refused with an error frame, a late
#      reply times out and is not taken for the next request's;
#   2. QEMU killed under a connected link: the next request fails as
#      "closed" within 2 s, no hang;
#   3. a whole-system run, paper-50 at speed-up 1 through gadpp-sim --bs m4
#      (the launcher's namespace and process handling): it must pass its
#      checks, every plan request must have been answered by the board (no
#      fallback) and basestation.json must give its instructions and
#      emulated ms per plan.
# Run it under flock /tmp/gadpp-sim.lock like every multi-process test.
set -u
. "$(dirname "$0")/lib.sh"
OUT=$SIM_ROOT/build/sim/bs_m4
ELF=$SIM_ROOT/build/cortex-m4/gadpp-bs-m4.elf
CMP=$SIM_ROOT/build/tests/bs_m4_compare
MAP=$SIM_ROOT/maps/scenarios/field-50.map
rm -rf "$OUT"; mkdir -p "$OUT"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
fail=0
say() { echo "bs_m4: $*"; }

# qemu_start NAME: the board with its UART0 on $OUT/NAME.sock; sets QPID.
qemu_start() {
    rm -f "$OUT/$1.sock"
    qemu-system-arm -M mps2-an386 -display none -monitor none \
        -semihosting-config enable=on,target=native -icount shift=0 \
        -serial unix:"$OUT/$1.sock",server=on,wait=on -kernel "$ELF" > "$OUT/$1.qemu.log" 2>&1 &
    QPID=$!; PIDS+=($QPID)
}

# 1. the fixed request set and the link's failures
qemu_start compare
timeout 240 "$CMP" --socket "$OUT/compare.sock" --map "$MAP" --requests 8 > "$OUT/compare.out" 2>&1
rc=$?
sed 's/^/  /' "$OUT/compare.out"
[ $rc -eq 0 ] || { say "FAIL: bs_m4_compare exit $rc (board's log: $OUT/compare.qemu.log)"; fail=1; }
n_same=$(grep -c ': identical;' "$OUT/compare.out")
[ "$n_same" -eq 8 ] || { say "FAIL: $n_same of 8 requests identical, host vs M4F"; fail=1; }
kill "$QPID" 2>/dev/null

# 2. QEMU dies under a connected link
qemu_start dead
mkfifo "$OUT/dead.in"
timeout 60 "$CMP" --socket "$OUT/dead.sock" --map "$MAP" --expect-closed < "$OUT/dead.in" \
    > "$OUT/dead.out" 2>&1 &
cpid=$!; PIDS+=($cpid)
exec 7> "$OUT/dead.in"
for ((i = 0; i < 100; i++)); do grep -q 'connected' "$OUT/dead.out" 2>/dev/null && break; sleep 0.1; done
kill -KILL "$QPID" 2>/dev/null; wait "$QPID" 2>/dev/null
echo >&7; exec 7>&-
wait "$cpid"; rc=$?
sed 's/^/  /' "$OUT/dead.out"
[ $rc -eq 0 ] || { say "FAIL: the link to a dead QEMU (exit $rc)"; fail=1; }

# 3. the whole system with the base station planning on the M4F
# Speed-up 1, not 2: QEMU runs the board at about 50 M instructions per wall
# second, so a median plan (39 M) takes ~0.8 s of wall time where the real
# 168 MHz part takes 0.23 s. At speed-up 2 that made each plan 1.6 s of
# simulation time, seven times the board's, and a run of 2026-12-25 (CI,
# loaded machine) never reached the goal: held 54 s for movers its late
# plans had not left room for. At 1 the emulated plans are half as late.
system_run bs_m4_paper50 --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 1 --speedup 1 \
    --quiet --bs m4 > "$OUT/system.out" 2>&1 || fail=1
grep -E 'M4 planner|PASSED|FAILED|bs_m4_paper50' "$OUT/system.out" | sed 's/^/  /'
BSJ=$SIM_ROOT/build/sim/bs_m4_paper50/basestation.json
python3 - "$BSJ" <<'PY' || fail=1
import json, sys
try:
    m = json.load(open(sys.argv[1]))["m4"]
except (OSError, ValueError, KeyError) as e:
    print("bs_m4: FAIL: %s has no m4 object (%s)" % (sys.argv[1], e)); sys.exit(1)
ok = m["requests"] >= 2 and m["answered"] == m["requests"] and m["fallbacks"] == 0 \
     and m["insns"]["n"] == m["answered"] and m["insns"]["median"] > 0
print("bs_m4: %s: the system run's %d plan requests %s by the board (fallbacks %s), "
      "median %.1f M instructions, %.1f ms at 168 MHz" %
      ("ok" if ok else "FAIL", m["requests"], "all answered" if ok else "not all answered",
       m["fallback_by"], m["insns"].get("median", 0) / 1e6, m["emulated_ms_168mhz"].get("median", 0)))
sys.exit(0 if ok else 1)
PY

if [ $fail -eq 0 ]; then say "passed"; else say "FAILED (outputs in $OUT)"; exit 1; fi
