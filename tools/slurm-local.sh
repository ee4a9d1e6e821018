#!/usr/bin/env bash
# A one-node Slurm cluster on this host, for the sharding tests and for trying
# `turret slurm` on a laptop:  tools/slurm-local.sh start | stop | status
#
# start   installs Debian's slurm-wlm and munge when missing, writes a minimal
#         slurm.conf for this host (one partition, select/cons_tres, no
#         accounting, process tracking through /proc so that no cgroups are
#         needed), a munge key when there is none, starts munged, slurmctld and
#         slurmd as root in the background and waits (bounded) until `sinfo`
#         shows the node idle. Starting a running cluster says so and exits 0.
# stop    stops the daemons this script started, by the pids it recorded.
# status  prints what runs and what `sinfo` says; exit 0 when the node is up.
#
# Everything it writes lives under $TURRET_SLURM_DIR (default
# /var/tmp/turret-slurm): slurm.conf, pid files, logs, spool and state. Slurm's
# commands find the configuration through /etc/slurm/slurm.conf, which start
# links to ours when the host has none (and stop removes again); on a host
# with its own slurm.conf, export SLURM_CONF as start prints.
set -euo pipefail

STATE_DIR="${TURRET_SLURM_DIR:-/var/tmp/turret-slurm}"
CONF="$STATE_DIR/slurm.conf"
SYSTEM_CONF=/etc/slurm/slurm.conf
MUNGE_SOCKET_DIR=/run/munge
WAIT_SECONDS="${TURRET_SLURM_WAIT:-60}"
PARTITION=local

say() { echo "slurm-local: $*"; }
die() { echo "slurm-local: error: $*" >&2; exit 1; }

# The pid recorded in $STATE_DIR/<name>.pid, when that process still runs and
# is still <name> (a pid left from a crash may belong to another program now).
live_pid() {
    local file="$STATE_DIR/$1.pid" pid
    [[ -s "$file" ]] || return 1
    pid=$(<"$file")
    [[ "$pid" =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null || return 1
    [[ "$(cat "/proc/$pid/comm" 2>/dev/null)" == "$1" ]] || return 1
    echo "$pid"
}

node_state() {
    SLURM_CONF="$CONF" sinfo --noheader --partition="$PARTITION" --format='%t' 2>/dev/null | head -n1
}

require_root() {
    [[ $EUID -eq 0 ]] || die "must run as root (it installs packages and starts the Slurm daemons as root)"
}

install_packages() {
    local missing=()
    command -v munged >/dev/null || missing+=(munge)
    command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null \
        || missing+=(slurm-wlm)
    ((${#missing[@]} == 0)) && return 0
    say "installing ${missing[*]} (apt-get)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >"$STATE_DIR/apt-install.log" 2>&1 \
        || die "apt-get install ${missing[*]} failed; see $STATE_DIR/apt-install.log"
}

# Node line from what slurmd detects on this host (CPUs, sockets, cores,
# threads, memory), with the node named after the short hostname and reached
# over loopback so that name resolution cannot get in the way.
node_line() {
    local detected host
    host=$(hostname -s)
    detected=$(slurmd -C | head -n1) || die "slurmd -C could not describe this host"
    [[ "$detected" == NodeName=* ]] || die "unexpected slurmd -C output: $detected"
    echo "NodeName=$host NodeAddr=127.0.0.1 ${detected#NodeName=* } State=UNKNOWN"
}

write_conf() {
    local host
    host=$(hostname -s)
    mkdir -p "$STATE_DIR/spool" "$STATE_DIR/state" "$STATE_DIR/log"
    chmod 755 "$STATE_DIR" "$STATE_DIR/spool"
    cat >"$CONF.tmp" <<EOF
# One-node test cluster written by tools/slurm-local.sh; rewritten on every start.
ClusterName=turret-local
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$STATE_DIR/state
SlurmdSpoolDir=$STATE_DIR/spool
SlurmctldPidFile=$STATE_DIR/slurmctld.pid
SlurmdPidFile=$STATE_DIR/slurmd.pid
SlurmctldLogFile=$STATE_DIR/log/slurmctld.log
SlurmdLogFile=$STATE_DIR/log/slurmd.log
# Containers rarely offer writable cgroups: track a job's processes through
# /proc and leave task placement alone.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# No accounting database. Finished jobs still get a line in a text file, which
# \`sacct --completion\` reads, and stay in \`scontrol show job\` for MinJobAge s.
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$STATE_DIR/log/jobcomp.txt
MinJobAge=3600
MpiDefault=none
# No mail on this node; without this slurmctld logs an invalid MailProg.
MailProg=/bin/true
SwitchType=switch/none
SchedulerType=sched/backfill
# Start jobs as soon as a CPU frees up rather than in the default few-second
# batches: on one node the latency, not the throughput, is what shows.
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
# Cores are the consumable resource; memory is not, so a job that asks for no
# memory does not take the whole node and array tasks share it.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
$(node_line)
PartitionName=$PARTITION Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    mv "$CONF.tmp" "$CONF"
}

# Slurm's commands read /etc/slurm/slurm.conf unless SLURM_CONF says otherwise.
link_system_conf() {
    if [[ -L "$SYSTEM_CONF" && "$(readlink "$SYSTEM_CONF")" == "$CONF" ]]; then
        return 0
    elif [[ -e "$SYSTEM_CONF" || -L "$SYSTEM_CONF" ]]; then
        say "note: $SYSTEM_CONF exists and is not ours; for this cluster: export SLURM_CONF=$CONF"
    else
        mkdir -p "$(dirname "$SYSTEM_CONF")"
        ln -s "$CONF" "$SYSTEM_CONF"
        : >"$STATE_DIR/linked-system-conf"
        say "linked $SYSTEM_CONF -> $CONF"
    fi
}

start_munge() {
    if [[ ! -s /etc/munge/munge.key ]]; then
        say "creating a munge key"
        mkdir -p /etc/munge
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
        chown munge:munge /etc/munge/munge.key
        chmod 400 /etc/munge/munge.key
    fi
    if live_pid munged >/dev/null; then return 0; fi
    if munge -n </dev/null >/dev/null 2>&1; then
        say "munged already runs (not started by this script; stop leaves it)"
        return 0
    fi
    mkdir -p "$MUNGE_SOCKET_DIR"
    chown munge:munge "$MUNGE_SOCKET_DIR"
    chmod 755 "$MUNGE_SOCKET_DIR"
    # munged drops no privileges itself: run it as its own user, as the
    # package's service would.
    runuser -u munge -- munged --pid-file="$MUNGE_SOCKET_DIR/munged.pid"
    cp "$MUNGE_SOCKET_DIR/munged.pid" "$STATE_DIR/munged.pid"
    munge -n </dev/null | unmunge >/dev/null || die "munged started but a credential does not round-trip"
    say "started munged (pid $(<"$STATE_DIR/munged.pid"))"
}

start_daemon() {
    local name=$1
    if live_pid "$name" >/dev/null; then return 0; fi
    # Both daemons fork into the background and write their pid files.
    "$name" -f "$CONF" || die "$name did not start; see $STATE_DIR/log/$name.log"
    local i
    for ((i = 0; i < 50; i++)); do
        live_pid "$name" >/dev/null && break
        sleep 0.1
    done
    live_pid "$name" >/dev/null || die "$name exited; see $STATE_DIR/log/$name.log"
    say "started $name (pid $(<"$STATE_DIR/$name.pid"))"
}

wait_idle() {
    local deadline=$((SECONDS + WAIT_SECONDS)) state
    while ((SECONDS < deadline)); do
        state=$(node_state || true)
        case "$state" in
            idle | mix | alloc) return 0 ;;
        esac
        sleep 1
    done
    die "node not idle after ${WAIT_SECONDS} s (sinfo state: '${state:-none}'); see $STATE_DIR/log/"
}

cmd_start() {
    require_root
    mkdir -p "$STATE_DIR"
    if live_pid slurmctld >/dev/null && live_pid slurmd >/dev/null; then
        say "already running (slurmctld $(live_pid slurmctld), slurmd $(live_pid slurmd)); node: $(node_state || echo unknown)"
        exit 0
    fi
    local started=$SECONDS
    install_packages
    write_conf
    link_system_conf
    start_munge
    start_daemon slurmctld
    start_daemon slurmd
    wait_idle
    say "up in $((SECONDS - started)) s: partition '$PARTITION', $(SLURM_CONF="$CONF" sinfo --noheader --format='%D node, %c CPUs, %m MB, state %t')"
    say "config $CONF, logs $STATE_DIR/log/; try: sbatch --wrap hostname && squeue"
}

# Each daemon takes about 2 s to notice SIGTERM, so all are signalled first
# and then waited for (each bounded to 10 s, then SIGKILL).
cmd_stop() {
    require_root
    local name pid i signalled=()
    for name in slurmd slurmctld munged; do
        if pid=$(live_pid "$name"); then
            kill "$pid"
            signalled+=("$name:$pid")
        else
            rm -f "$STATE_DIR/$name.pid"
        fi
    done
    for entry in "${signalled[@]}"; do
        name=${entry%%:*} pid=${entry#*:}
        for ((i = 0; i < 100; i++)); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2>/dev/null; then
            say "$name (pid $pid) ignored SIGTERM for 10 s; sending SIGKILL"
            kill -9 "$pid"
        fi
        rm -f "$STATE_DIR/$name.pid"
        say "stopped $name (pid $pid)"
    done
    if [[ -e "$STATE_DIR/linked-system-conf" ]]; then
        [[ -L "$SYSTEM_CONF" && "$(readlink "$SYSTEM_CONF")" == "$CONF" ]] && rm -f "$SYSTEM_CONF"
        rm -f "$STATE_DIR/linked-system-conf"
        say "removed the link $SYSTEM_CONF"
    fi
}

cmd_status() {
    local name pid up=0
    for name in munged slurmctld slurmd; do
        if pid=$(live_pid "$name"); then
            say "$name runs (pid $pid)"
        else
            say "$name not running (from this script)"
        fi
    done
    if live_pid slurmctld >/dev/null && live_pid slurmd >/dev/null; then
        SLURM_CONF="$CONF" sinfo || true
        up=1
    fi
    ((up == 1))
}

case "${1:-}" in
    start) cmd_start ;;
    stop) cmd_stop ;;
    status) cmd_status ;;
    *)
        echo "usage: $0 start | stop | status" >&2
        exit 2
        ;;
esac
