#!/bin/bash
# profile_m4.sh ELF OUT.md - where the instructions of the measured plans of
# vectors.elf go on the Cortex-M4F: runs the ELF under QEMU mps2-an386
# (-icount shift=0, so the run is the same as make test-qemu's) with
# -d in_asm,exec,nochain, and counts the instructions executed per function
# (self, not inclusive) between each vec_measure_begin and vec_measure_end.
#
# How the count is made: every translated block is printed once (IN: its
# instructions) and every execution of a block once (a Trace line naming the
# block's function, since nochain stops QEMU from jumping block to block
# unlogged). A block's size is keyed by its start address and its cflags,
# because QEMU re-translates a block that touched I/O as a one-instruction
# block at the same address. A block rewound by such an I/O access is still
# counted whole, so the sum can exceed the SysTick figure by a few
# instructions per peripheral access (the table prints both). The log goes
# through a FIFO: a file would be some GB.
#
# A block is named after the function holding its first instruction;
# functions that GCC inlined count under their caller.
set -u
elf=$1 out=$2
tmp=$(mktemp -d)
trap 'kill $qpid 2>/dev/null; rm -rf "$tmp"' EXIT
mkfifo "$tmp/log"

timeout "${QEMU_M4_TIMEOUT:-1200}" qemu-system-arm -M mps2-an386 -nographic -monitor none \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -d in_asm,exec,nochain -D "$tmp/log" -kernel "$elf" < /dev/null > "$tmp/stdout" 2>&1 &
qpid=$!

# Phase k (k = 1, 2, ...) runs from the first block of gadpp_plan or
# gadpp_replan after the k-th vec_measure_begin to vec_measure_end.
mawk -v out="$tmp/counts" '
/^IN: / { inblk = 1; first = ""; n = 0; next }
inblk && /^0x[0-9a-f]+:/ { if (first == "") first = substr($1, 3, 8); n++; next }
/^Trace / {
    inblk = 0
    split($4, f, "/")                      # [cs_base/pc/flags/cflags]
    pc = f[2]; cf = f[4]; sub(/\]$/, "", cf)
    key = pc "/" cf
    if (first != "" && pc == first) { size[key] = n; first = "" }
    name = $5
    if (name == "vec_measure_begin") { armed = 1; next }
    if (name == "vec_measure_end") { if (active) { active = 0 }; armed = 0; next }
    if (armed && !active && (name == "gadpp_plan" || name == "gadpp_replan")) { phase++; active = 1 }
    if (active) {
        s = (key in size) ? size[key] : 0
        if (!(key in size)) unknown[phase]++
        ins[phase "\t" name] += s
        tot[phase] += s
    }
    next
}
{ inblk = 0 }
END {
    for (k in ins) print k "\t" ins[k] > out
    for (p in tot) print p "\t(total)\t" tot[p] "\t" (unknown[p] + 0) > out
}' "$tmp/log"
wait $qpid
rc=$?
if [ $rc -ne 0 ]; then
    echo "profile_m4: QEMU exited $rc"; tail -n 5 "$tmp/stdout"; exit 1
fi

# The names and SysTick counts of the measured plans, in order.
grep '^info target-only .*\.insns ' "$tmp/stdout" \
    | sed 's/^info target-only [^.]*\.\(.*\)\.insns \([0-9]*\)$/\1 \2/' > "$tmp/plans"
{
    echo "# Where the instructions go: measured plans of vectors.elf on the Cortex-M4F"
    echo
    echo "Written by \`make profile-mcu\` (tests/vectors/profile_m4.sh): QEMU mps2-an386,"
    echo "-icount shift=0, every executed block counted; self instructions per function"
    echo "(inlined static functions count under their caller), largest first, to 95 %."
    k=0
    while read -r plan systick; do
        k=$((k + 1))
        total=$(awk -F'\t' -v k=$k '$1 == k && $2 == "(total)" { print $3 }' "$tmp/counts")
        [ -n "$total" ] || continue
        echo
        echo "## $plan"
        echo
        awk -v t="$total" -v s="$systick" 'BEGIN { printf "%d instructions counted by block (%.1f M), %d by SysTick\n\n", t, t / 1e6, s }'
        echo "| function | instructions | share | cumulative |"
        echo "|---|---:|---:|---:|"
        awk -F'\t' -v k=$k '$1 == k && $2 != "(total)" { print $3 "\t" $2 }' "$tmp/counts" \
            | sort -t$'\t' -k1,1 -n -r \
            | awk -F'\t' -v t="$total" '{ c += $1; if (done) next;
                  printf "| %s | %d | %.1f %% | %.1f %% |\n", $2, $1, 100 * $1 / t, 100 * c / t;
                  if (c >= 0.95 * t) done = 1 }'
    done < "$tmp/plans"
} > "$out"
echo "profile_m4: wrote $out"
