#!/bin/bash
# test_cli.sh BIN_DIR MAN_DIR VERSION "TOOLS" - every binary of BIN_DIR keeps
# the command-line rules of gadpp_host/cli.h (make test-cli):
#   --help      exit 0, help on stdout starting "NAME - summary", a usage line
#   --version   exit 0, "NAME (GADPP) VERSION"
#   --no-such-option   exit 2, the option named on stderr
#   --help=1    exit 2 ("takes no value")
# and every installed tool (TOOLS) has a man page naming it.
set -u
bin=$1 man=$2 version=$3 tools=$4
# Binaries not yet on gadpp_cli, listed so that a new one cannot slip
# through unchecked (none now: every binary is).
pending=""
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
fail=0 n=0
ko() { echo "  FAIL $1: $2"; fail=1; }
for b in "$bin"/gadpp-*; do
    name=$(basename "$b")
    if [[ " $pending " == *" $name "* ]]; then echo "  skip $name (pending: not on gadpp_cli yet)"; continue; fi
    n=$((n + 1))
    "$b" --help > "$t/out" 2> "$t/err"; rc=$?
    [ $rc -eq 0 ] || ko "$name" "--help exited $rc"
    head -n 1 "$t/out" | grep -q "^$name - ." || ko "$name" "--help does not start with '$name - summary'"
    grep -qi "^usage: $name" "$t/out" || ko "$name" "--help has no 'usage: $name' line"
    [ -s "$t/err" ] && ko "$name" "--help wrote to stderr"
    "$b" --version > "$t/out" 2>&1; rc=$?
    [ $rc -eq 0 ] || ko "$name" "--version exited $rc"
    [ "$(cat "$t/out")" = "$name (GADPP) $version" ] || ko "$name" "--version printed '$(cat "$t/out")'"
    "$b" --no-such-option > "$t/out" 2> "$t/err"; rc=$?
    [ $rc -eq 2 ] || ko "$name" "--no-such-option exited $rc, want 2"
    grep -q -- "^$name: unknown option \"--no-such-option\"" "$t/err" || ko "$name" "the unknown option is not named: $(head -c 200 "$t/err")"
    "$b" --help=1 > "$t/out" 2> "$t/err"; rc=$?
    [ $rc -eq 2 ] && grep -q -- "--help takes no value" "$t/err" || ko "$name" "--help=1: exit $rc, $(head -c 200 "$t/err")"
done
for name in $tools; do
    p=$man/$name.1
    [ -s "$p" ] || { ko "$name" "no man page $p"; continue; }
    grep -q "^\.SH NAME" "$p" && grep -q "^$name \\\\- ." "$p" || ko "$name" "$p has no NAME line for $name"
done
[ $n -ge 20 ] || ko "test-cli" "only $n binaries checked in $bin"
[ $fail -eq 0 ] && echo "test-cli: $n binaries keep the option rules, $(echo $tools | wc -w) man pages" || { echo "test-cli: FAILED"; exit 1; }
