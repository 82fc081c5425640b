# fault_lib.sh - fault injection around one gadpp-sim run, sourced by the
# tests/sim/fault_*.sh scripts.
#
# gadpp-sim runs unchanged in the background; the faults reach into its
# private network namespace from outside (nsenter -t PID -n, PID being the
# launcher's own, which re-executed itself inside the namespace), and its
# processes are found as the launcher's children, by PID, never by name
# pattern. Every process started here is stopped on exit.
#
#   . "$(dirname "$0")/fault_lib.sh"
#   fault_start NAME [gadpp-sim options...]   launch, wait for t = 0
#   fault_netem [gadpp-netem options...]      impair lo from now on
#   fault_wait_sim T                          sleep until simulation second T
#   fault_kill_node ID                        kill -9 one sensor node
#   fault_kill_basestation / fault_restart_basestation
#   fault_finish                              wait for the end, read the verdict
#   fault_check_bounds                        latency and reaction within the bounds
#   fault_check NAME EXPR                     one named check, counted
#
# Times are simulation seconds of the run's shared clock (GADPP_EPOCH_US,
# GADPP_SPEEDUP, read from the processes' environment).

. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
FBIN=$SIM_ROOT/build/bin
# The run's processes come from GADPP_SIM_BIN when set (gadpp-sim's own
# override, e.g. a snapshot of build/bin); the fault tools from build/bin.
SBIN=${GADPP_SIM_BIN:-$FBIN}
FAULT_SIM= FAULT_BS2= FAULT_NETEM= FAULT_FAILS=0 FAULT_CHECKS=0

# The bounds every fault run is checked against (fault_check_bounds), and
# passed to gadpp-sim so that its summary records them. They come from the
# healthy run, fault_none.sh (paper-50, seed 1, speed-up 3), measured five
# times under the machine's simulation lock on 2026-12-18: alert -> path
# median 4.1-12.5 ms and p95 10.6-39.6 ms (wall, 4-9 samples a run);
# reaction to a mover on the path in use (docs/summary.md) median 0.2-0.5 s,
# max 0.5 s (simulation), no event left without a clear path. The bounds
# keep a margin of 8x (median), 25x (p95: a stretch with no path at all
# sits in the tail, as a 525 ms p95 of one healthy paper-50 run at speed-up 2
# showed) and 4x (reaction). A script whose fault must stretch one sets it
# before fault_start, with its reason beside it; an empty bound means the
# fault makes that figure unmeasurable, said there too.
FAULT_LAT_MEDIAN_MS=100
FAULT_LAT_P95_MS=1000
FAULT_REACT_P95_S=2
FAULT_REACT_UNRESOLVED=0
FAULT_EPOCH= FAULT_SPEEDUP= FAULT_KEY_DIR=

fault_cleanup() {
    local p
    for p in $FAULT_NETEM $FAULT_BS2 $FAULT_SIM; do
        kill -TERM "$p" 2>/dev/null
    done
    for p in $FAULT_NETEM $FAULT_BS2 $FAULT_SIM; do
        for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        kill -KILL "$p" 2>/dev/null
        wait "$p" 2>/dev/null
    done
}
trap fault_cleanup EXIT
trap 'echo "fault: interrupted" >&2; exit 130' INT TERM

fault_say() { echo "$FAULT_NAME: $*"; }

# fault_child EXE: PID of the launcher's child running $SBIN/EXE (the
# robot runs under timeout, so one level deeper is searched too).
fault_child() {
    local want=$SBIN/$1 p q
    for p in $(ps -o pid= --ppid "$FAULT_SIM" 2>/dev/null); do
        [ "$(readlink "/proc/$p/exe" 2>/dev/null)" = "$want" ] && { echo "$p"; return 0; }
        for q in $(ps -o pid= --ppid "$p" 2>/dev/null); do
            [ "$(readlink "/proc/$q/exe" 2>/dev/null)" = "$want" ] && { echo "$q"; return 0; }
        done
    done
    return 1
}

fault_in_ns() { nsenter -t "$FAULT_SIM" -n -- "$@"; }

fault_sim_now() {
    awk -v now="$(date +%s%6N)" -v e="$FAULT_EPOCH" -v k="$FAULT_SPEEDUP" \
        'BEGIN{printf "%.3f", (now - e) * k / 1e6}'
}

# fault_wait_sim T: returns once the shared clock has passed T.
fault_wait_sim() {
    local now_us target_us
    now_us=$(date +%s%6N)
    target_us=$(awk -v e="$FAULT_EPOCH" -v k="$FAULT_SPEEDUP" -v t="$1" \
        'BEGIN{printf "%.0f", e + t * 1e6 / k}')
    [ "$target_us" -gt "$now_us" ] &&
        sleep "$(awk -v a="$target_us" -v b="$now_us" 'BEGIN{print (a - b) / 1e6}')"
    return 0
}

# fault_start NAME OPTIONS...: gadpp-sim into build/sim/NAME, its output in
# build/sim/NAME.out; returns when the namespace is up (lo and the
# multicast route), and sets FAULT_EPOCH and FAULT_SPEEDUP from the base
# station's environment.
fault_start() {
    local i bs
    FAULT_NAME=$1; shift
    FAULT_OUT=$SIM_ROOT/build/sim/$FAULT_NAME
    mkdir -p "$SIM_ROOT/build/sim"
    local bounds=()
    [ -n "$FAULT_LAT_MEDIAN_MS" ] && bounds+=(--max-latency-ms "$FAULT_LAT_MEDIAN_MS"
                                             --max-latency-p95-ms "$FAULT_LAT_P95_MS")
    [ -n "$FAULT_REACT_P95_S" ] && bounds+=(--max-reaction-p95-s "$FAULT_REACT_P95_S"
                                           --max-reaction-unresolved "$FAULT_REACT_UNRESOLVED")
    "$SIM_ROOT/tools/sim/gadpp-sim" --out "$FAULT_OUT" --quiet "$@" "${bounds[@]}" > "$FAULT_OUT.out" 2>&1 &
    FAULT_SIM=$!
    for ((i = 0; i < 100; i++)); do
        [ "$(readlink "/proc/$FAULT_SIM/ns/net" 2>/dev/null)" != "$(readlink /proc/$$/ns/net)" ] &&
            fault_in_ns ip route show 224.0.0.0/4 2>/dev/null | grep -q lo && break
        sleep 0.02
    done
    [ $i -lt 100 ] || { cat "$FAULT_OUT.out"; sim_die "gadpp-sim's namespace did not come up"; }
    for ((i = 0; i < 100; i++)); do
        bs=$(fault_child gadpp-basestation) && break
        sleep 0.05
    done
    [ -n "$bs" ] || { cat "$FAULT_OUT.out"; sim_die "the base station did not start"; }
    FAULT_BS_PID=$bs
    FAULT_EPOCH=$(tr '\0' '\n' < "/proc/$bs/environ" | sed -n 's/^GADPP_EPOCH_US=//p')
    FAULT_SPEEDUP=$(tr '\0' '\n' < "/proc/$bs/environ" | sed -n 's/^GADPP_SPEEDUP=//p')
    [ -n "$FAULT_EPOCH" ] && [ -n "$FAULT_SPEEDUP" ] || sim_die "no shared clock in the environment"
    # the run's key set (gadpp-sim provisions one; empty under --insecure)
    FAULT_KEY_DIR=$(tr '\0' '\n' < "/proc/$bs/environ" | sed -n 's/^GADPP_KEY_DIR=//p')
    fault_say "gadpp-sim pid $FAULT_SIM, speed-up $FAULT_SPEEDUP, outputs in $FAULT_OUT"
}

# fault_netem OPTIONS...: every LCM datagram in the run's namespace goes
# through gadpp-netem (the netem qdisc is not in this kernel).
fault_netem() {
    local i
    fault_in_ns iptables -A OUTPUT -p udp --dport 7667 -m mark ! --mark 0x4744 \
        -j NFQUEUE --queue-num 0 --queue-bypass || sim_die "cannot add the NFQUEUE rule"
    # nsenter itself, not fault_in_ns: a backgrounded function would be a
    # subshell, and its PID not the one to signal.
    nsenter -t "$FAULT_SIM" -n -- "$FBIN/gadpp-netem" "$@" > "$FAULT_OUT.netem" 2>&1 &
    FAULT_NETEM=$!
    # Up to 10 s: a loaded machine can take seconds to start a process.
    for ((i = 0; i < 500; i++)); do
        grep -q ready "$FAULT_OUT.netem" 2>/dev/null && break
        kill -0 "$FAULT_NETEM" 2>/dev/null || break
        sleep 0.02
    done
    if ! grep -q ready "$FAULT_OUT.netem"; then
        cat "$FAULT_OUT.netem"
        kill -0 "$FAULT_SIM" 2>/dev/null || { tail -n 5 "$FAULT_OUT.out"; sim_die "gadpp-sim ended at start"; }
        sim_die "gadpp-netem did not start"
    fi
    fault_say "$(head -n 1 "$FAULT_OUT.netem")"
}

fault_netem_stop() {
    [ -n "$FAULT_NETEM" ] || return 0
    if ! kill -0 "$FAULT_NETEM" 2>/dev/null; then
        fault_say "FAIL: gadpp-netem ended before the run did: the rest went unimpaired"
        FAULT_FAILS=$((FAULT_FAILS + 1))
    fi
    kill -TERM "$FAULT_NETEM" 2>/dev/null
    wait "$FAULT_NETEM" 2>/dev/null
    FAULT_NETEM=
    fault_in_ns iptables -F OUTPUT 2>/dev/null
    fault_say "$(grep -v ready "$FAULT_OUT.netem" | tr '\n' ' ')"
}

# fault_node_pid ID: from gadpp-field's pidfile ("id pid cluster" lines).
fault_node_pid() { awk -v id="$1" '$1 == id {print $2}' "$FAULT_OUT/nodes/pids" 2>/dev/null; }

fault_kill_node() {
    local pid
    pid=$(fault_node_pid "$1")
    [ -n "$pid" ] || sim_die "node $1 is not in $FAULT_OUT/nodes/pids"
    kill -KILL "$pid" || sim_die "node $1 (pid $pid) could not be killed"
    FAULT_AT=$(fault_sim_now)
    fault_say "kill -9 node $1 (pid $pid) at t = $FAULT_AT s"
}

# The base station's command line and clock, kept for its restart.
fault_kill_basestation() {
    local pid=$FAULT_BS_PID
    # Found once at the start: searching the process tree again would put
    # the kill late on a loaded machine.
    [ "$(readlink "/proc/$pid/exe" 2>/dev/null)" = "$SBIN/gadpp-basestation" ] ||
        sim_die "the base station (pid $pid) is not running"
    mapfile -d '' FAULT_BS_CMD < "/proc/$pid/cmdline"
    kill -KILL "$pid" || sim_die "the base station (pid $pid) could not be killed"
    FAULT_AT=$(fault_sim_now)
    fault_say "kill -9 base station (pid $pid) at t = $FAULT_AT s"
}

# A fresh base station in the run's namespace with the same arguments and
# clock (a new boot_id: the robot resets its sequence tracking for it).
fault_restart_basestation() {
    nsenter -t "$FAULT_SIM" -n -- env GADPP_EPOCH_US="$FAULT_EPOCH" GADPP_SPEEDUP="$FAULT_SPEEDUP" \
        GADPP_KEY_DIR="${FAULT_KEY_DIR:-}" "${FAULT_BS_CMD[@]}" > "$FAULT_OUT.bs-restart.log" 2>&1 &
    FAULT_BS2=$!
    RECOVER_AT=$(fault_sim_now)
    fault_say "base station restarted (pid $FAULT_BS2) at t = $RECOVER_AT s"
}

# fault_finish: waits for the robot, stops what this script started (the
# restarted base station writes its summary on TERM, before gadpp-sim
# reads it), then waits for gadpp-sim and loads its verdict.
# fault_count FILE OBJECT KEY: the number at KEY inside "OBJECT": {...} of a
# run's JSON summary, 0 when absent (the drop and rejection tables).
fault_count() {
    local v
    v=$(grep -o "\"$2\": {[^}]*}" "$1" 2>/dev/null | grep -o "\"$3\": [0-9]*" | grep -o '[0-9]*$')
    echo "${v:-0}"
}

# fault_num FILE KEY: a top-level number of a run's JSON summary, 0 when absent.
fault_num() { local v; v=$(sim_json_num "$1" "$2" 2>/dev/null); echo "${v:-0}"; }

# fault_attack_captured CAP TGT TGT_CL RATE WHAT...: gadpp-captured holds
# node CAP's key file (copied 0600 beside the outputs, removed afterwards;
# FAULT_CAPTURED_KEY names another copy to use, e.g. one taken before a
# key rotation)
# and forges, for node TGT of cluster TGT_CL, RATE messages a second until
# the robot's process has ended; then the run is finished (fault_finish).
# WHAT is said after its pid. It writes $OUT.captured (what it sent, by
# kind: captured_sent). ATK holds its pid while it runs, for the caller's
# EXIT trap; OUT, URL and FAULT_KEY_DIR are the caller's.
fault_attack_captured() {
    local cap=$1 tgt=$2 tgt_cl=$3 rate=$4 key=$OUT.captured.key robot= i
    shift 4
    rm -f "$key"
    cp "${FAULT_CAPTURED_KEY:-$FAULT_KEY_DIR/node-$cap.key}" "$key" && chmod 600 "$key" ||
        sim_die "cannot copy node $cap's key file"
    nsenter -t "$FAULT_SIM" -n -- "$FBIN/gadpp-captured" --key "$key" --target-cluster "$tgt_cl" \
        --target-node "$tgt" --lcm-url "$URL" --rate "$rate" --duration 600 \
        --summary "$OUT.captured" > "$OUT.captured.log" 2>&1 &
    ATK=$!
    fault_say "gadpp-captured (pid $ATK) $*"
    for ((i = 0; i < 100; i++)); do robot=$(fault_child gadpp-robot) && break; sleep 0.1; done
    while [ -n "$robot" ] && kill -0 "$robot" 2>/dev/null; do sleep 0.1; done
    kill -TERM "$ATK" 2>/dev/null; wait "$ATK" 2>/dev/null; ATK=
    rm -f "$key"
    FAULT_ROBOT=$robot
    sleep 0.3
    fault_finish
    [ -s "$OUT.captured" ] || sim_die "gadpp-captured wrote no summary ($OUT.captured.log)"
}

# fault_check_robot_outcome: what every attack and injection run must end
# with, read from the robot's and the base station's own summaries
# ($OUT/robot.json, basestation.json): the robot reached the goal, touched
# nothing, and used only paths the base station published.
fault_check_robot_outcome() {
    local r=$OUT/robot.json b=$OUT/basestation.json
    fault_check "the robot reached the goal (robot.json)" "$(sed -n 's/^  "arrived": \(true\|false\),$/\1/p' "$r")" = true
    fault_check "no collision (robot.json)" "$(fault_num "$r" collisions)" = 0
    fault_check "the robot used only published paths ($(fault_num "$r" paths_used) used, $(fault_num "$b" published) published)" \
        "$(fault_num "$r" paths_used)" -le "$(fault_num "$b" published)"
}

# fault_check_authenticated: gadpp-sim ran with keys ($OUT/summary.json).
fault_check_authenticated() {
    fault_check "the run was authenticated (summary.json)" \
        "$(sed -n 's/^  "authenticated": \(true\|false\),$/\1/p' "$OUT/summary.json")" = true
}

# captured_sent KIND: what gadpp-captured sent of KIND ($OUT.captured).
captured_sent() { local v; v=$(awk -v k="$1" '$1 == k {print $2}' "$OUT.captured"); echo "${v:-0}"; }

fault_finish() {
    local robot=${FAULT_ROBOT:-} i
    # The robot starts at t = 0, maybe after this is called: find it first,
    # or everything started here would be stopped before the run began (a
    # script that waited for it already says so in FAULT_ROBOT).
    for ((i = 0; i < 600 && ${#robot} == 0; i++)); do
        robot=$(fault_child gadpp-robot) && break
        kill -0 "$FAULT_SIM" 2>/dev/null || break
        sleep 0.1
    done
    [ -n "$robot" ] || fault_say "the robot never started (see $FAULT_OUT.out)"
    while [ -n "$robot" ] && kill -0 "$robot" 2>/dev/null; do sleep 0.1; done
    if [ -n "$FAULT_BS2" ]; then
        kill -TERM "$FAULT_BS2" 2>/dev/null
        wait "$FAULT_BS2" 2>/dev/null
        FAULT_BS2=
    fi
    fault_netem_stop
    wait "$FAULT_SIM"; FAULT_SIM_RC=$?
    FAULT_SIM=
    sed 's/^/    /' "$FAULT_OUT.out" | grep -E 'PASSED|FAILED|failure|FAIL|arrived|exited|timeout' | head -n 12
    S=$FAULT_OUT/summary.json
    [ -f "$S" ] || { echo "$FAULT_NAME: FAIL: no summary.json"; FAULT_FAILS=$((FAULT_FAILS + 1)); return 1; }
    ARRIVED=$(sed -n 's/^  "arrived": \(true\|false\),$/\1/p' "$S")
    COLLISIONS=$(sim_json_num "$S" collisions)
    STATUS=$(sed -n 's/^  "robot_status": "\([a-z]*\)",$/\1/p' "$S")
    TIME_S=$(sim_json_num "$S" time_s)
    REPLANS=$(sim_json_num "$S" replans)
    # The robot is the authority on its own arrival and contacts (the log
    # can miss its last state).
    local R=$FAULT_OUT/robot.json ra rc
    if [ -f "$R" ]; then
        ra=$(sed -n 's/^  "arrived": \(true\|false\),$/\1/p' "$R")
        rc=$(sim_json_num "$R" collisions)
        [ "$ra" = true ] && ARRIVED=true STATUS=arrived
        [ -n "$rc" ] && [ "$rc" -gt "${COLLISIONS:-0}" ] && COLLISIONS=$rc
    fi
    fault_say "robot $STATUS, arrived $ARRIVED, collisions $COLLISIONS, time ${TIME_S} s," \
              "replans $REPLANS (gadpp-sim exit status $FAULT_SIM_RC)"
    if [ "${COLLISIONS:-0}" != 0 ] && [ -f "$R" ]; then
        fault_say "collisions (t, obstacle, where; obstacle 0 is the static map):" \
            "$(grep -o '"collision_events": \[.*\]' "$R" | head -c 400)"
        FAULT_CONTACTS=$(grep -o '{"t": [0-9.]*, "obstacle": [0-9-]*' "$R" |
            sed 's/{"t": \([0-9.]*\), "obstacle": \([0-9-]*\)/t\1@obstacle\2/' | paste -sd ,)
    fi
}

# fault_check NAME CONDITION...: evaluates CONDITION (a test(1) expression or
# an awk one with 'awk:'), prints ok/FAIL with NAME.
fault_check() {
    local what=$1; shift
    FAULT_CHECKS=$((FAULT_CHECKS + 1))
    if [ "$1" = awk: ]; then
        awk "BEGIN{exit !($2)}"
    else
        [ "$@" ]
    fi && { fault_say "ok: $what"; return 0; }
    fault_say "FAIL: $what"
    FAULT_FAILS=$((FAULT_FAILS + 1))
}

# fault_log_figures ARGS: gadpp-faultcheck on the run's log; each "key
# value" line becomes FC_key.
fault_log_figures() {
    local k v
    while read -r k v; do
        printf -v "FC_$k" '%s' "$v"
    done < <("$FBIN/gadpp-faultcheck" --log "$FAULT_OUT/run.lcmlog" "$@")
}

# fault_check_bounds: the run's alert -> path latency (wall ms, the base
# station's own figure) and its reaction to movers on the path (simulation
# s, judged from ground truth) against the bounds above.
fault_check_bounds() {
    local med p95 rp95 unres
    med=$(sim_json_sub "$S" alert_to_path_ms median) p95=$(sim_json_sub "$S" alert_to_path_ms p95)
    # A run without a sample has no figure: that fails, it is not a 0.
    if [ -n "$FAULT_LAT_MEDIAN_MS" ]; then
        fault_check "alert -> path median ${med:-missing} ms <= $FAULT_LAT_MEDIAN_MS ms" \
            awk: "${med:-1e18} <= $FAULT_LAT_MEDIAN_MS"
        fault_check "alert -> path p95 ${p95:-missing} ms <= $FAULT_LAT_P95_MS ms" \
            awk: "${p95:-1e18} <= $FAULT_LAT_P95_MS"
    fi
    [ -n "$FAULT_REACT_P95_S" ] || return 0
    rp95=$(sim_json_sub "$S" reaction_s p95) unres=$(sim_json_sub "$S" reaction_s unresolved)
    # No event resolved gives no p95: then only the unresolved count speaks.
    fault_check "reaction to movers on the path p95 ${rp95:-none} s <= $FAULT_REACT_P95_S s" \
        awk: "${rp95:-0} <= $FAULT_REACT_P95_S"
    fault_check "mover events never cleared ${unres:-missing} <= $FAULT_REACT_UNRESOLVED" \
        awk: "${unres:-1e18} <= $FAULT_REACT_UNRESOLVED"
    fault_note "latency_ms=$med/$p95 reaction_p95_s=${rp95:-none} unresolved=$unres"
}

# The common end: arrival without collision, then the script's own checks.
fault_check_arrival() {
    fault_check "the robot reached the goal" "${ARRIVED:-none}" = true
    fault_check "no collision" "${COLLISIONS:-x}" = 0
}

# fault_note TEXT: a figure worth keeping, into the result line.
FAULT_NOTES= FAULT_CONTACTS=
fault_note() { FAULT_NOTES="$FAULT_NOTES${FAULT_NOTES:+; }$*"; }

# One line per finished script in build/sim/fault-results.txt, so a series
# of runs (make faults, repeated) can be counted afterwards.
fault_record() {
    echo "$(date -u +%FT%TZ) $FAULT_NAME $1 arrived=${ARRIVED:-?} collisions=${COLLISIONS:-?}" \
         "status=${STATUS:-?}${FAULT_CONTACTS:+ contacts=$FAULT_CONTACTS}${FAULT_NOTES:+ $FAULT_NOTES}" \
         >> "$SIM_ROOT/build/sim/fault-results.txt"
}

fault_done() {
    if [ "$FAULT_FAILS" -eq 0 ]; then fault_record passed; else fault_record FAILED; fi
    if [ "$FAULT_FAILS" -eq 0 ]; then
        fault_say "passed ($FAULT_CHECKS checks)"
        exit 0
    fi
    fault_say "FAILED ($FAULT_FAILS of $FAULT_CHECKS checks; outputs in $FAULT_OUT)"
    exit 1
}
