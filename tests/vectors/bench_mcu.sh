#!/bin/bash
# bench_mcu.sh SIZE LIB M4_OUT [BEFORE] - the core's cost on the Cortex-M4F:
# flash per module, and the RAM and instructions of each measured plan, from
# the "info target-only" lines of a vectors.elf run under QEMU -icount
# shift=0; beside each figure the one in BEFORE (bench_mcu_before.txt, the
# same lines from before issue 14's work), when it has one.
# Targets (issue 14): RAM <= 64 KiB with the field's cells and the result,
# library flash <= 32 KiB, the default-mode plan on the 100 m field <= 30 M
# instructions and its warm replan <= 6 M. A missed target is printed as
# missed; the exit status stays 0 (a bench measures, the tests judge).
set -u
size=$1 lib=$2 out=$3 before=${4:-}
budget=65536
mhz=168

echo "libgadpp.a per module on Cortex-M4F (-Os; flash = text + data):"
"$size" "$lib" | awk 'NR > 1 { sub(/ \(ex .*/, "", $6); printf "  %-16s %7d B\n", $6, $1 + $2; t += $1 + $2 }
                     END { printf "  %-16s %7d B\n", "total", t }'
flash=$("$size" -t "$lib" | tail -n 1 | awk '{ print $1 + $2 }')

if ! grep -q '^info target-only .*\.ram ' "$out"; then
    echo "no measured plan in $out (the planner is not in the library yet)"
    exit 0
fi
# value FILE PLAN WHAT: the figure of one plan in one run's info lines.
value() {
    [ -n "$1" ] && [ -f "$1" ] || return 0
    grep -F "info " "$1" | grep -E "^info (target-only [^.]*\.)?$2\.$3 " | head -n 1 | sed 's/^.* \([0-9][0-9]*\)\( .*\)\{0,1\}$/\1/' \
        | awk '{ print $1 }'
}
fmt() { [ -n "$1" ] && echo "$1" || echo "-"; }
mega() { [ -n "$1" ] && awk -v n="$1" 'BEGIN { printf "%.1f M", n / 1e6 }' || echo "-"; }
ms() { [ -n "$1" ] && awk -v n="$1" -v f=$mhz 'BEGIN { printf "%.0f ms", n / (f * 1e3) }' || echo "-"; }

echo
echo "plans on the Cortex-M4F (QEMU mps2-an386, -icount shift=0: instructions exact to 40;"
echo "time at one instruction per cycle, $mhz MHz; RAM = workspace + measured stack; before ="
echo "$(basename "${before:-none}")):"
echo
echo "| plan | instructions before | after | time at $mhz MHz before | after | RAM before | after | with field + result | 64 KiB |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---|"
for plan in $(sed -n 's/^info target-only [^.]*\.\(.*\)\.ram .*/\1/p' "$out"); do
    ws=$(value "$out" "$plan" workspace) inputs=$(value "$out" "$plan" inputs)
    stack=$(value "$out" "$plan" stack_total) insns=$(value "$out" "$plan" insns)
    bws=$(value "$before" "$plan" workspace) bstack=$(value "$before" "$plan" stack_total)
    binsns=$(value "$before" "$plan" insns)
    ram=$((ws + stack)) bram=""
    [ -n "$bws" ] && [ -n "$bstack" ] && bram=$((bws + bstack))
    total=$((ram + inputs))
    verdict="fits"
    [ "$total" -gt "$budget" ] && verdict="OVER by $((total - budget)) B"
    echo "| $plan | $(mega "$binsns") | $(mega "$insns") | $(ms "$binsns") | $(ms "$insns") | $(fmt "$bram") B | $ram B ($ws + $stack) | $total B | $verdict |"
done
bflash=$(value "$before" lib flash)
echo
echo "library flash: before $(fmt "$bflash") B, after $flash B"
echo
echo "targets (issue 14):"
target() {   # name measured limit unit
    if [ -z "$2" ]; then echo "  $1: not measured"; return; fi
    if [ "$2" -le "$3" ]; then v=met; else v=MISSED; fi
    echo "  $1: $2 $4 (<= $3): $v"
}
target "default-mode plan, 100 m field, P = 32" "$(value "$out" plan.bs100.default.p32 insns)" 30000000 instructions
target "warm replan" "$(value "$out" replan.bs100.default.p32 insns)" 6000000 instructions
ws=$(value "$out" plan.bs100.default.p32 workspace) stack=$(value "$out" plan.bs100.default.p32 stack_total)
inputs=$(value "$out" plan.bs100.default.p32 inputs)
[ -n "$ws" ] && target "RAM with field and result" "$((ws + stack + inputs))" $budget B
target "library flash" "$flash" 32768 B
exit 0
