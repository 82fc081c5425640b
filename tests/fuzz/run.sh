#!/bin/bash
# run.sh FUZZ_DIR SECONDS TARGET... - replays every regression input of each
# target (tests/fuzz/regress/<target>/), then fuzzes it SECONDS from its
# corpus (FUZZ_DIR/corpora/<target>, seeded from maps/, tests/data/ and
# gadpp-fuzz-seeds' encoded messages). One line per target:
#   fuzz <target>: <execs> execs in <s> s, cov <n>, ft <n>, corpus <n>, regress <n> ok
# A crash fails the run; its input is in FUZZ_DIR/crashes/<target>/, and
# copied into tests/fuzz/regress/<target>/ it is replayed every time after.
set -u
dir=$1 secs=$2
shift 2
src=$(cd "$(dirname "$0")/../.." && pwd)
dir=$(cd "$dir" && pwd)
seeds=$dir/seeds
rm -rf "$seeds"
mkdir -p "$seeds"
"$dir/gadpp-fuzz-seeds" "$seeds" || exit 1

# The loaders' seeds: the shipped files, with the map harness's format byte.
mkdir -p "$seeds/map" "$seeds/scenario" "$seeds/json" "$seeds/pgm"
printf 'P5\n# s\n3 2\n255\n\376\000\200\376\376\000' > "$seeds/pgm/p5"
printf 'P2\n3 2\n15\n0 15 7\n15 15 0\n' > "$seeds/pgm/p2"
for f in "$src"/maps/*.map "$src"/maps/scenarios/*.map "$src"/tests/data/maps/*.map; do
    { printf '\0'; cat "$f"; } > "$seeds/map/n_$(basename "$f")"
done
for f in "$src"/maps/movingai/*.map "$src"/tests/data/maps/small-grid.map; do
    { printf '\1'; head -c 20000 "$f"; } > "$seeds/map/m_$(basename "$f")"
done
for f in "$src"/tests/data/maps/*.tri "$src"/maps/*/*.tri; do
    [ -f "$f" ] && { printf '\2'; head -c 20000 "$f"; } > "$seeds/map/t_$(basename "$f")"
done
for f in "$src"/maps/movingai/*.scen "$src"/tests/data/maps/*.scen; do
    [ -f "$f" ] && { printf '\3'; head -n 40 "$f"; } > "$seeds/map/s_$(basename "$f")"
done
cp "$src"/maps/scenarios/*.scn "$seeds/scenario/"
cp "$src"/tests/data/firmware/*.scn "$seeds/scenario/" 2>/dev/null
printf '{"path": [[0,0],[1,2.5e0]], "control_points": [{"x": 1, "y": -2}], "t": [true, false, null, "\\u00e9"]}' \
    > "$seeds/json/run.json"
for f in "$src"/tests/data/*.json; do [ -f "$f" ] && cp "$f" "$seeds/json/"; done

fail=0
total_execs=0
for t in "$@"; do
    bin=$dir/fuzz_$t
    corpus=$dir/corpora/$t
    crashes=$dir/crashes/$t
    regress=$src/tests/fuzz/regress/$t
    # A target gadpp-fuzz-seeds has no seeds for yet starts from an empty folder
    # (libFuzzer exits on a missing one).
    mkdir -p "$corpus" "$crashes" "$seeds/$t"
    if [ ! -x "$bin" ]; then
        echo "fuzz $t: $bin is missing (make fuzz-build)"
        fail=1
        continue
    fi
    # allocator_may_return_null: as glibc, refuse an impossible malloc with
    # NULL instead of aborting (the code under test must cope with NULL).
    export ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    maxlen=16384
    [[ $t == map || $t == scenario || $t == json ]] && maxlen=65536
    opts=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=$maxlen)
    n_reg=0
    if [ -d "$regress" ] && [ -n "$(ls -A "$regress")" ]; then
        n_reg=$(ls -A "$regress" | wc -l)
        if ! out=$("$bin" "${opts[@]}" "$regress"/* 2>&1); then
            echo "fuzz $t: FAILED replaying tests/fuzz/regress/$t:"
            echo "$out" | grep -E 'ERROR|SUMMARY|fuzz property|Running:' | tail -n 8
            fail=1
            continue
        fi
    fi
    log=$dir/$t.log
    "$bin" "${opts[@]}" -max_total_time="$secs" -print_final_stats=1 \
        -artifact_prefix="$crashes/" "$corpus" ${seeds:+$seeds/$t} > "$log" 2>&1
    rc=$?
    execs=$(grep -aoE '^stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$')
    last=$(grep -aE '^#[0-9]+' "$log" | tail -n 1)
    cov=$(grep -oE 'cov: [0-9]+' <<< "$last" | grep -oE '[0-9]+')
    ft=$(grep -oE 'ft: [0-9]+' <<< "$last" | grep -oE '[0-9]+')
    corp=$(grep -oE 'corp: [0-9]+' <<< "$last" | grep -oE '[0-9]+')
    if [ $rc -ne 0 ]; then
        echo "fuzz $t: CRASH (exit $rc) after ${execs:-?} execs; input in $crashes/, log $log:"
        grep -aE 'ERROR|SUMMARY|fuzz property|runtime error' "$log" | head -n 5
        fail=1
        continue
    fi
    total_execs=$((total_execs + ${execs:-0}))
    printf 'fuzz %-20s %9s execs in %s s, cov %5s, ft %5s, corpus %4s, regress %d ok\n' \
        "$t:" "${execs:-?}" "$secs" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$n_reg"
done
echo "fuzz: $# targets, $total_execs execs, $([ $fail -eq 0 ] && echo "no crashes" || echo "FAILURES above")"
exit $fail
