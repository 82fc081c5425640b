#!/bin/bash
# firmware_qemu.sh ELF - runs the Cortex-M4F sensor node under QEMU
# mps2-an386 with its UART0 on a pipe: gadpp-fw-uartdump --feed plays the
# radio and sensor modules (a peer's heartbeat, its replay, a frame with a
# broken CRC, junk, the peer's heartbeat with one bit flipped after signing,
# one signed under another key, one too short for a header, then two
# obstacles), and everything the
# firmware sends is decoded, and its MACs checked, on the host with the host
# build of the same codec and gadpp_auth_verify.
#
# Five boots of the same image:
#   keyed    the key page (gadpp-fw-keypage, from node 1's gadpp-keygen
#            --node key file) loaded at its flash address by QEMU's -device
#            loader: every frame out must verify under node 1's keys (alerts
#            its node key, reports and heartbeats its cluster's) and under
#            no other deployment's; the flipped and foreign frames must be
#            counted as auth_failed;
#   unkeyed  no key page: the node must refuse to run (exit 4), as
#            gadpp-node refuses without a key file;
#   insecure the insecure page (gadpp-fw-keypage --insecure, the board's
#            --insecure): frames go out with mac zero and all three peer
#            heartbeats are taken, and the node says it is insecure;
#   damaged  the key page with one bit of the key flipped: refused (exit 4);
#   foreign  node 2's key page on node 1: refused (exit 4).
# Plus the provisioning tool's refusals (a key file others can read, an
# existing image, a master key file). Each check can fail; the negative ones (another key, an
# unsigned expectation on a keyed run) show that verification rejects.
# No -icount: SysTick follows the host clock, so a run takes ~2.5 s.
set -u
cd "$(dirname "$0")/../.."
ELF=${1:-build/cortex-m4/gadpp-node.elf}
BIN=build/bin
OUT=build/sim/firmware_qemu
rm -rf "$OUT"; mkdir -p "$OUT"; chmod 700 "$OUT"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
fail=0
check() { # description, then a command that must succeed
    local what=$1; shift
    if "$@" > "$OUT/check.out" 2>&1; then echo "firmware_qemu: ok: $what"
    else echo "firmware_qemu: FAIL: $what"; cat "$OUT/check.out"; fail=1; fi
}
refuses() { # description, then a command that must fail (exit 1)
    local what=$1; shift
    "$@" > "$OUT/check.out" 2>&1; local rc=$?
    if [ $rc -eq 1 ]; then echo "firmware_qemu: ok: $what (refused)"
    else echo "firmware_qemu: FAIL: $what: expected exit 1, got $rc"; cat "$OUT/check.out"; fail=1; fi
}
logged() { grep -q -- "$2" "$OUT/$1/qemu.log"; }

# Two deployments' masters; node 1 of cluster 0 (the image's identity) in
# each, and node 2 of the first.
MASTER=$OUT/master.key OTHERM=$OUT/other-master.key KEY=$OUT/node-1.key OTHER=$OUT/other-node-1.key
{ $BIN/gadpp-keygen "$MASTER" && $BIN/gadpp-keygen "$OTHERM" &&
  $BIN/gadpp-keygen --master "$MASTER" --node 1 --cluster 0 "$KEY" &&
  $BIN/gadpp-keygen --master "$OTHERM" --node 1 --cluster 0 "$OTHER" &&
  $BIN/gadpp-keygen --master "$MASTER" --node 2 --cluster 0 "$OUT/node-2.key"; } ||
    { echo "firmware_qemu: FAIL: gadpp-keygen"; exit 1; }
{ $BIN/gadpp-fw-keypage --key "$KEY" "$OUT/keypage.bin" &&
  $BIN/gadpp-fw-keypage --insecure "$OUT/insecure.bin" &&
  $BIN/gadpp-fw-keypage --key "$OUT/node-2.key" "$OUT/foreign.bin"; } ||
    { echo "firmware_qemu: FAIL: gadpp-fw-keypage"; exit 1; }
ADDR=$($BIN/gadpp-fw-keypage --addr)
# the damaged page: one bit of the node key's first byte (record offset 16) flipped
cp "$OUT/keypage.bin" "$OUT/damaged.bin"
b=$(od -An -tu1 -j16 -N1 "$OUT/damaged.bin" | tr -d ' ')
printf "\\x$(printf %02x $((b ^ 1)))" | dd of="$OUT/damaged.bin" bs=1 seek=16 conv=notrunc status=none

# run NAME [QEMU ARGS...]: one boot, its log in $OUT/NAME/qemu.log, what it
# sent in $OUT/NAME/uart.bin, its exit status in $OUT/NAME/rc
run() {
    local d=$OUT/$1; shift
    mkdir -p "$d"; mkfifo "$d/uart.in" "$d/uart.out"
    cat "$d/uart.out" > "$d/uart.bin" & local cat=$!; PIDS+=($cat)
    timeout 30 qemu-system-arm -M mps2-an386 -display none -monitor none \
        -semihosting-config enable=on,target=native -serial pipe:"$d/uart" "$@" -kernel "$ELF" \
        > "$d/qemu.log" 2>&1 & local qemu=$!; PIDS+=($qemu)
    timeout 10 $BIN/gadpp-fw-uartdump --feed "$d/uart.in" --key "$KEY" --other-key "$OTHER" \
        & local feeder=$!; PIDS+=($feeder)
    wait $qemu; echo $? > "$d/rc"
    sleep 0.2; kill $cat $feeder 2>/dev/null
    sed "s/^/  [$(basename "$d")] /" "$d/qemu.log"
}

run keyed -device loader,file="$OUT/keypage.bin",addr="$ADDR"
check "keyed: the firmware exited with 0" [ "$(cat $OUT/keyed/rc)" = 0 ]
check "keyed: the node found its keys" logged keyed "auth on"
check "keyed: flash config page" logged keyed "config page ok"
check "keyed: signed heartbeat taken, its replay counted" logged keyed "rx_ok 1 rx_replayed 1 "
check "keyed: flipped bit and foreign key counted as auth_failed" logged keyed " auth_failed 2 "
check "keyed: a frame too short for a header left to the decoder (malformed)" \
    logged keyed " rx_malformed 1 auth_failed"
check "keyed: bad CRC counted" logged keyed "uart crc_errors 1 "
check "keyed: every frame sent verifies under the key" \
    $BIN/gadpp-fw-uartdump "$OUT/keyed/uart.bin" --expect-head --expect-appeared 2 --key "$KEY"
refuses "keyed: the frames under another key" $BIN/gadpp-fw-uartdump "$OUT/keyed/uart.bin" --key "$OTHER"
refuses "keyed: the frames taken as unsigned" $BIN/gadpp-fw-uartdump "$OUT/keyed/uart.bin" --expect-unsigned

run unkeyed
check "unkeyed: the firmware refused to run (exit 4)" [ "$(cat $OUT/unkeyed/rc)" = 4 ]
check "unkeyed: it said why" logged unkeyed "key page at $ADDR is empty"

run insecure -device loader,file="$OUT/insecure.bin",addr="$ADDR"
check "insecure: the firmware exited with 0" [ "$(cat $OUT/insecure/rc)" = 0 ]
check "insecure: the node says it runs without keys" logged insecure "INSECURE"
check "insecure: all three heartbeats taken, MACs not checked" logged insecure "rx_ok 3 rx_replayed 1 "
check "insecure: no auth failures, the short frame malformed" logged insecure " rx_malformed 1 auth_failed 0 "
check "insecure: every frame sent has mac zero" \
    $BIN/gadpp-fw-uartdump "$OUT/insecure/uart.bin" --expect-head --expect-appeared 2 --expect-unsigned
refuses "insecure: the frames under the key" $BIN/gadpp-fw-uartdump "$OUT/insecure/uart.bin" --key "$KEY"

run damaged -device loader,file="$OUT/damaged.bin",addr="$ADDR"
check "damaged: the firmware refused to run (exit 4)" [ "$(cat $OUT/damaged/rc)" = 4 ]
check "damaged: it said why" logged damaged "key page at $ADDR is damaged"

run foreign -device loader,file="$OUT/foreign.bin",addr="$ADDR"
check "foreign: node 2's page on node 1, refused (exit 4)" [ "$(cat $OUT/foreign/rc)" = 4 ]
check "foreign: it said why" logged foreign "key page at $ADDR holds another node's keys"

cp "$KEY" "$OUT/open.key"; chmod 644 "$OUT/open.key"
refuses "keypage: a key file others can read" $BIN/gadpp-fw-keypage --key "$OUT/open.key" "$OUT/x.bin"
refuses "keypage: an image that exists" $BIN/gadpp-fw-keypage --key "$KEY" "$OUT/keypage.bin"
refuses "keypage: a master key file (a board never holds it)" $BIN/gadpp-fw-keypage --key "$MASTER" "$OUT/y.bin"
check "keypage: the image is one page, mode 0600" \
    [ "$(stat -c '%s %a' "$OUT/keypage.bin")" = "4096 600" ]

[ $fail -eq 0 ] && echo "firmware_qemu: passed" || { echo "firmware_qemu: FAILED (logs in $OUT)"; exit 1; }
