# simlib.sh - process and network-namespace handling for GADPP runs, sourced
# by tools/sim/gadpp-sim and by the tests (through tests/sim/lib.sh).
#
# Processes: sim_start NAME CMD... starts CMD in the background with its
# output in $SIM_OUT/NAME.log and remembers its PID; sim_stop NAME [SIG]
# stops one and waits for it; sim_stop_all stops every one still running,
# newest first (TERM, then KILL after 3 s). Nothing is ever stopped by name
# pattern, only by the PIDs started here.
#
# Namespaces: sim_private_net re-executes the calling script inside a fresh
# network namespace holding only lo (multicast routed on lo), as root with
# unshare -n, as a user with unshare -rn. For runs across several
# namespaces, sim_ns_new NAME makes one held open by a sleeping process
# (no files under /run/netns, nothing to unmount: the namespace goes when
# its holder is killed) and sim_lan joins such namespaces into one LAN
# through a bridge in another.

SIM_PIDS=()          # every PID started, in order
declare -A SIM_PID   # NAME -> PID
declare -A SIM_NS    # namespace NAME -> holder PID
SIM_NS_ORDER=()

sim_die() { echo "${SIM_TAG:-sim}: $*" >&2; exit 2; }

# sim_private_net "$0" "$@": unless already inside, re-run the script in a
# private network namespace; inside, bring lo up and route multicast on it.
sim_private_net() {
    if [ -z "${GADPP_SIM_NETNS:-}" ]; then
        local ns=(unshare -n)
        [ "$(id -u)" -eq 0 ] || ns=(unshare -rn)
        exec env GADPP_SIM_NETNS=1 "${ns[@]}" bash "$@"
    fi
    ip link set lo up && ip route add 224.0.0.0/4 dev lo ||
        sim_die "cannot set up the private network (lo, 224.0.0.0/4 route)"
}

# sim_user_ns "$0" "$@": as an ordinary user, re-run the script in a user
# namespace where it may create network namespaces (root: nothing to do).
sim_user_ns() {
    if [ "$(id -u)" -ne 0 ] && [ -z "${GADPP_SIM_USERNS:-}" ]; then
        exec env GADPP_SIM_USERNS=1 unshare -r bash "$@"
    fi
}

# sim_start NAME CMD... (in the background; output to $SIM_OUT/NAME.log)
sim_start() {
    local name=$1; shift
    "$@" > "$SIM_OUT/$name.log" 2>&1 &
    SIM_PID[$name]=$!
    SIM_PIDS+=($!)
}

# sim_start_tee NAME CMD...: the same, its output also on our stdout.
sim_start_tee() {
    local name=$1; shift
    "$@" > >(tee "$SIM_OUT/$name.log") 2>&1 &
    SIM_PID[$name]=$!
    SIM_PIDS+=($!)
}

sim_alive() { [ -n "${SIM_PID[$1]:-}" ] && kill -0 "${SIM_PID[$1]}" 2>/dev/null; }

# sim_stop NAME [SIGNAL]: signal it (TERM by default), wait up to 5 s, then
# KILL. Returns the process's exit status (or 137 when it had to be killed).
sim_stop() {
    local name=$1 sig=${2:-TERM} pid=${SIM_PID[$1]:-} i rc=0
    [ -n "$pid" ] || return 0
    kill -"$sig" "$pid" 2>/dev/null
    for ((i = 0; i < 50; i++)); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
    done
    if kill -0 "$pid" 2>/dev/null; then
        echo "${SIM_TAG:-sim}: $name ignored SIG$sig, killing it" >&2
        kill -KILL "$pid" 2>/dev/null
    fi
    wait "$pid" 2>/dev/null || rc=$?
    unset "SIM_PID[$name]"
    return $rc
}

# Every process still running, newest first; then the namespace holders.
sim_stop_all() {
    local i pid
    for ((i = ${#SIM_PIDS[@]} - 1; i >= 0; i--)); do
        kill -TERM "${SIM_PIDS[$i]}" 2>/dev/null
    done
    for ((i = 0; i < 30; i++)); do
        local alive=0
        for pid in "${SIM_PIDS[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
        [ $alive -eq 0 ] && break
        sleep 0.1
    done
    for pid in "${SIM_PIDS[@]}"; do kill -KILL "$pid" 2>/dev/null; done
    for pid in "${SIM_PIDS[@]}"; do wait "$pid" 2>/dev/null; done
    SIM_PIDS=()
    for ns in "${SIM_NS_ORDER[@]}"; do
        kill -KILL "${SIM_NS[$ns]}" 2>/dev/null
        wait "${SIM_NS[$ns]}" 2>/dev/null
    done
    SIM_NS_ORDER=()
}

# sim_traps: stop everything on any exit, and turn INT/TERM into an exit.
sim_traps() {
    trap sim_stop_all EXIT
    trap 'echo "${SIM_TAG:-sim}: interrupted" >&2; exit 130' INT TERM
}

# sim_ns_new NAME: a new network namespace, held by a sleeping process.
sim_ns_new() {
    local name=$1
    unshare -n sleep 1000000 &
    SIM_NS[$name]=$!
    SIM_NS_ORDER+=("$name")
    # unshare has to have switched namespaces before anyone enters it.
    local i
    for ((i = 0; i < 50; i++)); do
        [ "$(readlink /proc/$!/ns/net 2>/dev/null)" != "$(readlink /proc/$$/ns/net)" ] && return 0
        sleep 0.02
    done
    sim_die "namespace $name did not come up"
}

sim_ns() { local ns=$1; shift; nsenter -t "${SIM_NS[$ns]}" -n -- "$@"; }

# sim_lan BRIDGE_NS SUBNET HOST_NS...: a bridge br0 in BRIDGE_NS (address
# SUBNET.254, for observers) and one veth pair per host (eth0 in the host,
# SUBNET.1, .2, ...), multicast routed on eth0 in each host. IGMP snooping
# is off: there is no querier on this LAN, and a snooping bridge without
# one may stop flooding the groups.
sim_lan() {
    local br=$1 net=$2 i=1 h; shift 2
    sim_ns "$br" ip link set lo up || return 1
    sim_ns "$br" ip link add br0 type bridge mcast_snooping 0 || return 1
    sim_ns "$br" ip addr add "$net.254/24" dev br0 || return 1
    sim_ns "$br" ip link set br0 up || return 1
    sim_ns "$br" ip route add 224.0.0.0/4 dev br0 || return 1
    for h in "$@"; do
        sim_ns "$h" ip link add eth0 type veth peer name "veth$i" netns "${SIM_NS[$br]}" || return 1
        sim_ns "$br" ip link set "veth$i" master br0 up || return 1
        sim_ns "$h" ip link set lo up || return 1
        sim_ns "$h" ip addr add "$net.$i/24" dev eth0 || return 1
        sim_ns "$h" ip link set eth0 up || return 1
        sim_ns "$h" ip route add 224.0.0.0/4 dev eth0 || return 1
        i=$((i + 1))
    done
}

# sim_json_num FILE KEY: a top-level number of a summary.json (one key per
# line, as gadpp-simview writes it).
sim_json_num() { sed -n "s/^  \"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | head -n 1; }
# sim_json_sub FILE KEY SUBKEY: a number inside a one-line object.
sim_json_sub() { sed -n "s/^  \"$2\": {.*\"$3\": \([-0-9.eE+]*\).*/\1/p" "$1" | head -n 1; }
