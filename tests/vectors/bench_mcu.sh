#!/bin/bash
# bench_mcu.sh SIZE LIB M4_OUT - the core's cost on the Cortex-M4F: flash
# per module, and the RAM and instructions of each measured plan, from the
# "info target-only" lines of a vectors.elf run under QEMU -icount shift=0.
# The target is that a plan fits in 64 KiB of RAM (workspace + stack).
set -u
size=$1 lib=$2 out=$3
budget=65536

echo "libgadpp.a per module on Cortex-M4F (-Os; flash = text + data):"
"$size" "$lib" | awk 'NR > 1 { sub(/ \(ex .*/, "", $6); printf "  %-16s %7d B\n", $6, $1 + $2; t += $1 + $2 }
                     END { printf "  %-16s %7d B\n", "total", t }'

if ! grep -q '^info target-only .*\.ram ' "$out"; then
    echo "no measured plan in $out (the planner is not in the library yet)"
    exit 0
fi
echo "plans on the Cortex-M4F (QEMU mps2-an386, -icount shift=0: instructions exact to 40):"
status=0
# Lines are "info target-only <target>.<plan>.<what> <n>"; the target name has no dot.
for plan in $(sed -n 's/^info target-only [^.]*\.\(.*\)\.ram .*/\1/p' "$out"); do
    get() { grep -F "info target-only " "$out" | grep -F ".$plan.$1 " | sed 's/.* \([0-9]*\)$/\1/'; }
    ws=$(grep -F "info $plan.workspace " "$out" | sed 's/.* //')
    inputs=$(grep -F "info $plan.inputs " "$out" | sed 's/.* //')
    stack=$(get stack_total) call=$(get stack_call) insns=$(get insns)
    ram=$((ws + stack))
    verdict="fits 64 KiB"
    if [ "$ram" -gt "$budget" ]; then verdict="OVER 64 KiB by $((ram - budget)) B"; fi
    printf "  %-26s RAM %6d B = workspace %6d + stack %5d (%5d in the call)  %s\n" \
           "$plan" "$ram" "$ws" "$stack" "$call" "$verdict"
    printf "  %-26s with the field's cells and the result struct: %d B\n" "" "$((ram + inputs))"
    awk -v n="$insns" -v p="" 'BEGIN { printf "  %-26s %d instructions (%.1f M; at one per cycle %.0f ms at 168 MHz)\n", p, n, n / 1e6, n / 168e3 }'
done
exit $status
