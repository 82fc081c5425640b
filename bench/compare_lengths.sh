#!/bin/bash
# compare_lengths.sh BEFORE_DIR AFTER_DIR - the default mode's path lengths
# of two gadpp-bench-plan runs (maps.csv and movingai.csv of each), per map
# and radius: runs found in both, mean length before and after, the mean of
# the per-run ratio after/before and its extremes. A planner change that
# should not change quality (issue 14: within 1 %) is judged by this table.
#   bench/compare_lengths.sh build/bench-before build/bench
set -eu
before=$1 after=$2
echo "| part | map | radius | runs | mean before, m | mean after, m | mean ratio | min | max |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for part in maps movingai; do
    [ -f "$before/$part.csv" ] && [ -f "$after/$part.csv" ] || continue
    # key = map, radius, row, seed; ok and valid runs of the default mode only.
    awk -F, -v part=$part '
        FNR == 1 { file++; next }
        $4 != "default" || $7 != 1 || $8 != 1 { next }
        { k = $2 SUBSEP $5 SUBSEP $3 SUBSEP $6; grp = $2 SUBSEP $5 }
        file == 1 { b[k] = $9; next }
        (k in b) && b[k] > 0 {
            n[grp]++; sb[grp] += b[k]; sa[grp] += $9; r = $9 / b[k]; sr[grp] += r
            if (!(grp in lo) || r < lo[grp]) lo[grp] = r
            if (!(grp in hi) || r > hi[grp]) hi[grp] = r
        }
        END {
            for (g in n) {
                split(g, p, SUBSEP)
                printf "| %s | %s | %s | %d | %.3f | %.3f | %.4f | %.4f | %.4f |\n", part, p[1], p[2], n[g],
                       sb[g] / n[g], sa[g] / n[g], sr[g] / n[g], lo[g], hi[g]
                all_n += n[g]; all_r += sr[g]
                if (all_lo == "" || lo[g] < all_lo) all_lo = lo[g]
                if (all_hi == "" || hi[g] > all_hi) all_hi = hi[g]
            }
            if (all_n) printf "| %s | all | | %d | | | %.4f | %.4f | %.4f |\n", part, all_n, all_r / all_n, all_lo, all_hi
        }' "$before/$part.csv" "$after/$part.csv" | sort -t'|' -k3,3 -k4,4
done
