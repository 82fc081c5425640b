# lib.sh - shared by the multi-process tests in tests/sim/: the process and
# namespace handling of tools/sim/simlib.sh, plus what the system tests
# check around a gadpp-sim run.
#
#   . "$(dirname "$0")/lib.sh"
#   sim_test_netns 60 "$0" "$@"              into a private namespace (first line)
#   sim_track PID; sim_traps                 stop what the script started, on exit
#   system_run NAME [gadpp-sim options...]   run, check, print the wall time
#   sim_keys SCENARIO DIR                    a fresh key set, exported as GADPP_KEY_DIR

SIM_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
# shellcheck source=tools/sim/simlib.sh
. "$SIM_ROOT/tools/sim/simlib.sh"

# sim_test_netns SECONDS "$0" "$@": a test script's entry. Unless already
# inside, re-runs the script in a private network namespace holding only lo
# (unshare -n as root, unshare -rn as a user), bounded by `timeout SECONDS`
# (0: no bound); inside, brings lo up with multicast routed on it.
sim_test_netns() {
    local secs=$1 t=() ns=(unshare -n); shift
    if [ -z "${GADPP_SIM_NETNS:-}" ]; then
        [ "$(id -u)" -eq 0 ] || ns=(unshare -rn)
        [ "$secs" -gt 0 ] && t=(timeout "$secs")
        exec env GADPP_SIM_NETNS=1 "${t[@]}" "${ns[@]}" bash "$@"
    fi
    ip link set lo up && ip route add 224.0.0.0/4 dev lo ||
        sim_die "no namespace network (lo up, 224.0.0.0/4 on lo)"
}

# sim_keys SCENARIO DIR: a fresh deployment's key files for SCENARIO in DIR
# (removed first; gadpp-keygen --deploy), exported as GADPP_KEY_DIR so that
# every process the test starts finds its own. Tests run authenticated, as
# gadpp-sim does; one that runs without keys on purpose says --insecure.
sim_keys() {
    rm -rf "$2"
    "$SIM_ROOT/build/bin/gadpp-keygen" --deploy "$1" "$2" || sim_die "gadpp-keygen --deploy $1 failed"
    export GADPP_KEY_DIR=$2
}

# sim_track PID...: processes started by the script itself, stopped with
# everything else by sim_stop_all (sim_traps sets that up on exit).
sim_track() { SIM_PIDS+=("$@"); }

# system_run NAME OPTIONS...: gadpp-sim with OPTIONS into build/sim/NAME,
# then checks beyond its own verdict: the summary says passed, the picture
# is an SVG, and the log holds traffic of every channel (so every kind of
# process took part). Exit status 0 when all hold.
system_run() {
    local name=$1 out t0 t1 rc=0 ch n fail=0; shift
    out=$SIM_ROOT/build/sim/$name
    t0=$(date +%s.%N)
    "$SIM_ROOT/tools/sim/gadpp-sim" --out "$out" "$@" || rc=$?
    t1=$(date +%s.%N)
    echo "$name: gadpp-sim exit status $rc, $(awk "BEGIN{printf \"%.1f\", $t1 - $t0}") s wall"
    [ "$rc" -eq 0 ] || fail=1
    if [ -f "$out/summary.json" ]; then
        grep -q '^  "passed": true,$' "$out/summary.json" ||
            { echo "$name: FAIL: summary.json does not say passed"; fail=1; }
    else
        echo "$name: FAIL: no summary.json"; fail=1
    fi
    head -c 200 "$out/run.svg" 2>/dev/null | grep -q '<svg' ||
        { echo "$name: FAIL: run.svg is missing or not an SVG"; fail=1; }
    for ch in GADPP_TRUTH GADPP_REPORT GADPP_HEARTBEAT GADPP_ALERT GADPP_ROBOT_STATE GADPP_PATH; do
        n=$(grep -a -o "$ch" "$out/run.lcmlog" 2>/dev/null | wc -l)
        [ "$n" -gt 0 ] || { echo "$name: FAIL: no $ch traffic in the log"; fail=1; }
    done
    if [ $fail -ne 0 ]; then
        echo "$name: FAILED (outputs in $out)"
        return 1
    fi
    echo "$name: the run passed its checks"
}
