#!/bin/bash
# check_nofma.sh OBJDUMP FILE... - fails when any object holds a fused
# multiply-add instruction.
#
# -ffp-contract=off (LIB_FPFLAGS) keeps GCC's scalar code from fusing, but
# its auto-vectorizer does not always obey it: GCC 12 at -O3 -march=haswell
# turns `x*a - b; y*c + d` on a struct into vfmaddsub132ps (seen here on the
# vector program; box2d issue #1086 reports the same on RISC-V). A fused
# result is rounded once instead of twice, so a host built that way would
# differ from the Cortex-M4F. Checking the instructions catches it whatever
# flags were used.
set -u
objdump=$1
shift
pat='\b(vfn?m(add|sub)(sub|add)?[0-9]*[sp][sd]|vfn?m[as]\.f(32|64)|v?fn?m(add|sub)\.[sd])\b'
bad=0
for f in "$@"; do
    hits=$("$objdump" -d "$f" 2>/dev/null | grep -Ec "$pat")
    if [ "$hits" -gt 0 ]; then
        echo "check_nofma: $f has $hits fused multiply-add instructions, e.g.:"
        "$objdump" -d "$f" | grep -E "$pat" | head -n 3 | sed 's/^/  /'
        bad=1
    fi
done
[ $bad -eq 0 ] && echo "check_nofma: no fused multiply-add instruction in $*"
exit $bad
