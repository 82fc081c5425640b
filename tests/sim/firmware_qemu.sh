#!/bin/bash
# firmware_qemu.sh ELF - runs the Cortex-M4F sensor node under QEMU
# mps2-an386 with its UART0 on a pipe: gadpp-fw-uartdump --feed plays the
# radio and sensor modules (a peer's heartbeat, its replay, a frame with a
# broken CRC, junk, then two obstacles), and everything the firmware sends
# is decoded on the host with the host build of the same codec.
# No -icount: SysTick follows the host clock, so the run takes ~2.5 s.
set -u
cd "$(dirname "$0")/../.."
ELF=${1:-build/cortex-m4/gadpp-node.elf}
OUT=build/sim/firmware_qemu
rm -rf "$OUT"; mkdir -p "$OUT"
mkfifo "$OUT/uart.in" "$OUT/uart.out"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
cat "$OUT/uart.out" > "$OUT/uart.bin" & PIDS+=($!); CAT=$!
timeout 30 qemu-system-arm -M mps2-an386 -display none -monitor none \
    -semihosting-config enable=on,target=native -serial pipe:"$OUT/uart" -kernel "$ELF" \
    > "$OUT/qemu.log" 2>&1 & QEMU=$!; PIDS+=($QEMU)
timeout 10 build/bin/gadpp-fw-uartdump --feed "$OUT/uart.in" & PIDS+=($!)
wait $QEMU; rc=$?
sleep 0.2; kill $CAT 2>/dev/null
cat "$OUT/qemu.log"
fail=0
[ $rc -eq 0 ] || { echo "firmware_qemu: FAIL: the firmware exited with $rc"; fail=1; }
grep -q "rx_ok 1 rx_replayed 1 " "$OUT/qemu.log" || { echo "firmware_qemu: FAIL: heartbeat/replay not counted"; fail=1; }
grep -q "config page ok" "$OUT/qemu.log" || { echo "firmware_qemu: FAIL: flash config page"; fail=1; }
grep -q "uart crc_errors 1 " "$OUT/qemu.log" || { echo "firmware_qemu: FAIL: bad CRC not counted"; fail=1; }
build/bin/gadpp-fw-uartdump "$OUT/uart.bin" --expect-head --expect-appeared 2 || fail=1
[ $fail -eq 0 ] && echo "firmware_qemu: passed" || { echo "firmware_qemu: FAILED (logs in $OUT)"; exit 1; }
