#!/usr/bin/env bash
# system_three_hosts.sh - the paper's dynamic 50 m field with the sensor
# nodes, the base station and the robot as three hosts on one LAN: three
# network namespaces, each with a veth pair into a bridge in a fourth
# (10.203.0.0/24, which exists only inside them), multicast routed on the
# veths, LCM with ttl=1. lcm-logger listens on the bridge, so every message
# in the log crossed it. Also checks that the three hosts really were
# apart: each process's namespace differs from the others'.
set -u
. "$(dirname "$0")/lib.sh"
system_run system_three_hosts --scenario "$SIM_ROOT/maps/scenarios/paper-50.scn" --seed 2 \
    --speedup 2 --hosts 3 --quiet || exit 1
grep -q '^  "hosts": 3,$' "$SIM_ROOT/build/sim/system_three_hosts/summary.json" ||
    { echo "system_three_hosts: FAIL: the summary does not say 3 hosts"; exit 1; }
ns=$SIM_ROOT/build/sim/system_three_hosts/netns.txt
mine=$(readlink /proc/$$/ns/net)
f=$(sed -n 's/^field //p' "$ns"); b=$(sed -n 's/^basestation //p' "$ns"); r=$(sed -n 's/^robot //p' "$ns")
echo "system_three_hosts: namespaces: field $f, base station $b, robot $r (this shell $mine)"
if [ -z "$f" ] || [ -z "$b" ] || [ -z "$r" ] || [ "$f" = "$b" ] || [ "$b" = "$r" ] ||
   [ "$f" = "$r" ] || [ "$f" = "$mine" ] || [ "$b" = "$mine" ] || [ "$r" = "$mine" ]; then
    echo "system_three_hosts: FAIL: the processes did not run in three separate namespaces"
    exit 1
fi
echo "system_three_hosts: passed"
