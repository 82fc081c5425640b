#!/bin/bash
# compare.sh HOST_OUT TARGET_OUT - the host/target bit-for-bit check.
# Compares every line except the "info " ones (platform-dependent sizes and
# target-only measurements). Prints the first differing lines and fails on
# any difference, on a missing final hash line, or on an empty run.
set -u
host=$1 target=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

grep -v '^info ' "$host" > "$tmp/host" || true
grep -v '^info ' "$target" > "$tmp/target" || true

for f in host target; do
    if ! tail -n 1 "$tmp/$f" | grep -q '^fnv1a [0-9a-f]\{8\}$'; then
        echo "compare: the $f output does not end with its fnv1a line (run cut short?)"
        tail -n 3 "$tmp/$f" | sed 's/^/  | /'
        exit 1
    fi
done

n=$(wc -l < "$tmp/host")
if ! cmp -s "$tmp/host" "$tmp/target"; then
    ndiff=$(diff "$tmp/host" "$tmp/target" | grep -c '^[<>]')
    echo "compare: host and Cortex-M4F differ ($ndiff differing lines of $n); first ones:"
    diff "$tmp/host" "$tmp/target" | head -n 20
    exit 1
fi
skipped=$(grep -c '^info skipped' "$host" || true)
echo "compare: $n lines identical, bit for bit, host vs Cortex-M4F ($(tail -n 1 "$tmp/host"));" \
     "$skipped module groups skipped"
grep '^info skipped' "$host" | sed 's/^info /  /'
exit 0
