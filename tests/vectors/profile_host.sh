#!/bin/bash
# profile_host.sh VECTORS OUT.md - the host side of make profile-mcu: the
# instructions (valgrind callgrind, Ir) per function of every gadpp_plan
# and gadpp_replan call of the host vector program, self cost, largest
# first, to 95 %. Callgrind counts x86-64 instructions of the -O2 build, so
# the shares, not the totals, compare with the Cortex-M4F table.
set -u
bin=$1 out=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! command -v valgrind > /dev/null; then
    echo "profile_host: valgrind is not installed (scripts/deps.sh installs it)"; exit 1
fi
valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" --toggle-collect=gadpp_plan \
    --toggle-collect=gadpp_replan "$bin" > /dev/null 2> "$tmp/err" \
    || { echo "profile_host: the host vectors failed under callgrind"; tail -n 5 "$tmp/err"; exit 1; }
callgrind_annotate "$tmp/cg" > "$tmp/ann" 2>&1
total=$(sed -n 's/^ *\([0-9,]*\) .*PROGRAM TOTALS.*/\1/p' "$tmp/ann" | tr -d ,)
{
    echo "# Where the instructions go on the host (x86-64, -O2)"
    echo
    echo "Written by \`make profile-mcu\` (tests/vectors/profile_host.sh): valgrind callgrind,"
    echo "every gadpp_plan and gadpp_replan call of build/host/vectors together, self"
    echo "instructions per function (util.h's inline helpers under util.h), to 95 %."
    echo
    echo "$total instructions"
    echo
    echo "| function | instructions | share | cumulative |"
    echo "|---|---:|---:|---:|"
    # Lines are "   79,103,600 (21.73%)  lib/src/bezier.c:fn [binary]".
    grep -E '^ *[0-9,]+ +\([ 0-9.]+%\) +[^ ]+:[^ ]+' "$tmp/ann" | grep -v 'PROGRAM TOTALS' \
        | awk -v t="$total" '{ n = $1; gsub(/,/, "", n); name = $0; sub(/^ *[0-9,]+ +\([ 0-9.]+%\) +/, "", name);
              sub(/ \[.*$/, "", name); sub(/^.*\//, "", name); c += n; if (done) next;
              printf "| %s | %d | %.1f %% | %.1f %% |\n", name, n, 100 * n / t, 100 * c / t;
              if (c >= 0.95 * t) done = 1 }'
} > "$out"
echo "profile_host: wrote $out"
