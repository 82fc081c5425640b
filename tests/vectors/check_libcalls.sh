#!/bin/bash
# check_libcalls.sh NM LIB - what the core calls outside itself, checked
# against what keeps host and target results bit for bit the same.
#
# IEEE 754 fixes sqrt (correctly rounded), floor and fabs (exact) on every C
# library; sinf, expf, powf, atan2f and the like are only "close" and differ
# between glibc and newlib in the last bits. So any libm call beyond those
# three fails here, naming the object that makes it. Calls into libgcc's
# soft-float double routines (__aeabi_d*) are exact too, but mean double
# arithmetic in the float build, slow on a single-precision FPU: they are
# listed, not failed.
set -u
nm=$1 lib=$2
allowed='^(sqrtf?|floorf?|fabsf?|memcpy|memset|memmove|memcmp)$'
defined=$("$nm" --defined-only "$lib" 2>/dev/null | awk 'NF == 3 { print $3 }' | sort -u)
bad=0
soft=""
while read -r obj sym; do
    if grep -qxF "$sym" <<< "$defined"; then continue; fi
    if [[ $sym =~ $allowed ]]; then continue; fi
    if [[ $sym == __aeabi_* ]]; then
        [[ " $soft " == *" $obj "* ]] || soft="$soft $obj"
        continue
    fi
    echo "check_libcalls: $obj calls $sym, outside sqrt/floor/fabs: results may differ between C libraries"
    bad=1
done < <("$nm" -u "$lib" | awk '/:$/ { obj = $1; sub(":$", "", obj); next } NF == 2 && $1 == "U" { print obj, $2 }')
[ -z "$soft" ] || echo "check_libcalls: note: libgcc helpers (__aeabi_*: soft double, 64-bit division) in$soft"
if [ $bad -eq 0 ]; then
    echo "check_libcalls: $(basename "$lib") calls nothing outside itself but sqrt/floor/fabs and mem*"
fi
exit $bad
