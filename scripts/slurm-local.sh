#!/usr/bin/env bash
# A real single-node Slurm on this machine, for the workflow's tests and for trying
# `snakemake --profile workflow/profiles/slurm` without a cluster:
#   scripts/slurm-local.sh start        munged, MariaDB (socket only), slurmdbd, slurmctld, slurmd
#   scripts/slurm-local.sh exec CMD...  runs CMD where the cluster is reachable (SLURM_CONF set)
#   scripts/slurm-local.sh stop         stops exactly the daemons it started (by their pid files)
#   scripts/slurm-local.sh status       sinfo, or "not running"
# Everything (configs, keys, state, logs, the accounting database) lives in PBDVR_SLURM_DIR
# (default /tmp/pbdvr-slurm-$UID) and is rebuilt at each start.
# Loopback only: slurmctld and slurmdbd always listen on every address of the host (Slurm has no
# setting to bind them to one), so the daemons run in a network namespace of their own that has
# nothing but a loopback interface (`ip netns`, named pbdvr-slurm-$UID): nothing outside this
# machine, and no other process on it, can reach them; `exec` runs commands in that namespace.
# PBDVR_SLURM_NETNS=0 runs them on the host's network instead (then they listen on all
# addresses of the ports below: use only on a trusted network). MariaDB has no TCP port at all.
# The node takes this machine's cores and memory as `slurmd -C` reports them. Accounting is
# real (slurmdbd + MariaDB), so `sacct` lists jobs with their state and MaxRSS; completed jobs
# are also appended to $PBDVR_SLURM_DIR/jobcomp.log (jobcomp/filetxt).
# Ports: PBDVR_SLURM_PORT (default 16817) for slurmctld, +1 slurmd, +2 slurmdbd.
# Needs root (slurmd runs jobs as their user) and the Debian packages slurmctld, slurmd,
# slurmdbd, slurm-client, munge, mariadb-server (scripts/install-deps.sh).
set -Eeuo pipefail

DIR=${PBDVR_SLURM_DIR:-/tmp/pbdvr-slurm-$(id -u)}
PORT=${PBDVR_SLURM_PORT:-16817}
CLUSTER=pbdvr-local
HOST=$(hostname -s)
NETNS=pbdvr-slurm-$(id -u)
USE_NETNS=${PBDVR_SLURM_NETNS:-1}
# munge clients (sbatch, sacct, ...) only look at the default socket, so munged serves it.
MUNGE_SOCKET=/run/munge/munge.socket.2
export SLURM_CONF="$DIR/slurm.conf"

log() { echo "slurm-local: $*" >&2; }
STARTING=0
die() {
  log "error: $*"
  exit 1  # a failed start stops what it started (the EXIT trap)
}

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2> /dev/null; }

# Runs a command in the cluster's network namespace (or directly with PBDVR_SLURM_NETNS=0).
NS_PREFIX=()
if [ "$USE_NETNS" = 1 ]; then NS_PREFIX=(ip netns exec "$NETNS"); fi
in_ns() { "${NS_PREFIX[@]}" "$@"; }

# Waits until `cmd...` (run in the namespace) succeeds, each try bounded to 5 s, for at most
# $1 seconds.
wait_for() {
  local deadline=$(($(date +%s) + $1))
  shift
  while [ "$(date +%s)" -lt "$deadline" ]; do
    if timeout 5 "${NS_PREFIX[@]}" "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.3
  done
  return 1
}

stop_pid() {  # name pidfile
  local name=$1 file=$2
  if pid_alive "$file"; then
    local pid
    pid=$(cat "$file")
    kill "$pid" 2> /dev/null || true
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2> /dev/null || break
      sleep 0.2
    done
    if kill -0 "$pid" 2> /dev/null; then
      log "$name (pid $pid) did not stop in 10 s: killing it"
      kill -9 "$pid" 2> /dev/null || true
    fi
  fi
  rm -f "$file"
}

stop() {
  # Jobs still running are cancelled first, so that slurmd does not leave their processes.
  if pid_alive "$DIR/slurmctld.pid"; then
    in_ns timeout 10 scancel --full --quiet -u "$(id -un)" 2> /dev/null || true
  fi
  stop_pid slurmd "$DIR/slurmd.pid"
  stop_pid slurmctld "$DIR/slurmctld.pid"
  stop_pid slurmdbd "$DIR/slurmdbd.pid"
  stop_pid mariadbd "$DIR/mariadb.pid"
  stop_pid munged "$DIR/munged.pid"
  if [ "$USE_NETNS" = 1 ] && ip netns list 2> /dev/null | grep -qw "$NETNS"; then
    ip netns delete "$NETNS"
  fi
}

write_configs() {
  local node
  node=$(slurmd -C | head -n 1 | sed -e "s/^NodeName=[^ ]*/NodeName=$HOST/")
  cat > "$DIR/slurm.conf" << EOF
# Written by scripts/slurm-local.sh: a single-node cluster on 127.0.0.1.
ClusterName=$CLUSTER
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
CommunicationParameters=NoInAddrAny
AuthType=auth/munge
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MinJobAge=600
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=$((PORT + 2))
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=1
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/jobcomp.log
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
  cat > "$DIR/slurmdbd.conf" << EOF
# Written by scripts/slurm-local.sh: accounting in a MariaDB reached through its socket file.
AuthType=auth/munge
DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort=$((PORT + 2))
SlurmUser=root
PidFile=$DIR/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=root
StorageLoc=slurm_acct_db
EOF
  chmod 600 "$DIR/slurmdbd.conf"
  # slurmd 22.05 always loads a cgroup plugin, even with the cgroup-free proctrack and task
  # plugins above. autodetect fails on hybrid hierarchies (cgroup v1 under a tmpfs), so name it.
  local plugin=autodetect extra=""
  if [ "$(stat -fc %T /sys/fs/cgroup 2> /dev/null)" = cgroup2fs ]; then
    plugin=cgroup/v2
    extra="IgnoreSystemd=yes"  # no dbus/systemd scope needed for a test cluster
  elif [ -d /sys/fs/cgroup/memory ]; then
    plugin=cgroup/v1
  fi
  printf 'CgroupPlugin=%s\nCgroupMountpoint=/sys/fs/cgroup\n%s\n' "$plugin" "$extra" > "$DIR/cgroup.conf"
}

start_munge() {
  mkdir -p "$DIR/munge"
  chmod 700 "$DIR/munge"
  mungekey --create --keyfile="$DIR/munge/munge.key" --force > /dev/null 2>&1 ||
    dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
  chmod 600 "$DIR/munge/munge.key"
  if [ -S "$MUNGE_SOCKET" ] && timeout 5 munge -n > /dev/null 2>&1; then
    die "a munged not started by this script serves $MUNGE_SOCKET: stop it first"
  fi
  mkdir -p "$(dirname "$MUNGE_SOCKET")"
  munged --force --socket="$MUNGE_SOCKET" --key-file="$DIR/munge/munge.key" \
    --pid-file="$DIR/munged.pid" --log-file="$DIR/log/munged.log" \
    --seed-file="$DIR/munge/munge.seed"
  wait_for 10 munge -n || die "munged did not start ($DIR/log/munged.log)"
}

start_mariadb() {
  mariadb-install-db --no-defaults --datadir="$DIR/db" --user=root --skip-test-db \
    --auth-root-authentication-method=socket > "$DIR/log/mariadb-install.log" 2>&1 ||
    die "mariadb-install-db failed ($DIR/log/mariadb-install.log)"
  in_ns mariadbd --no-defaults --datadir="$DIR/db" --socket="$DIR/mariadb.sock" --skip-networking \
    --pid-file="$DIR/mariadb.pid" --user=root --log-error="$DIR/log/mariadb.log" \
    --innodb-buffer-pool-size=64M > /dev/null 2>&1 &
  wait_for 30 mariadb --no-defaults --socket="$DIR/mariadb.sock" -e "select 1" ||
    die "MariaDB did not start ($DIR/log/mariadb.log)"
}

start() {
  if pid_alive "$DIR/slurmctld.pid"; then die "already running (scripts/slurm-local.sh stop)"; fi
  for tool in munged mungekey mariadbd slurmdbd slurmctld slurmd sbatch sacct timeout; do
    command -v "$tool" > /dev/null || die "$tool not found: run scripts/install-deps.sh"
  done
  [ "$(id -u)" = 0 ] || die "needs root (slurmd starts jobs as their user)"
  stop  # leftovers of an earlier run in the same folder
  STARTING=1
  trap 'if [ "$STARTING" = 1 ]; then log "start failed: stopping what was started"; stop; fi' EXIT
  trap 'exit 143' TERM
  trap 'exit 130' INT
  rm -rf "$DIR"
  mkdir -p "$DIR/state" "$DIR/spool" "$DIR/log"
  if [ "$USE_NETNS" = 1 ]; then
    ip netns add "$NETNS"
    ip netns exec "$NETNS" ip link set lo up
    # glibc's AI_ADDRCONFIG ignores 127.0.0.1 itself, and Slurm resolves with it: a second
    # loopback address makes IPv4 count as configured (still on lo, still loopback only).
    ip netns exec "$NETNS" ip addr add 127.0.0.2/8 dev lo
  fi
  write_configs
  start_munge
  start_mariadb
  # slurmdbd finds the database through the socket file (libmariadb reads MYSQL_UNIX_PORT).
  # slurmdbd reads slurmdbd.conf from the folder of $SLURM_CONF.
  MYSQL_UNIX_PORT="$DIR/mariadb.sock" in_ns slurmdbd
  wait_for 30 sacctmgr -i list cluster || die "slurmdbd did not start ($DIR/log/slurmdbd.log)"
  in_ns sacctmgr -i add cluster "$CLUSTER" > /dev/null
  in_ns slurmctld -f "$DIR/slurm.conf"
  wait_for 30 scontrol ping || die "slurmctld did not start ($DIR/log/slurmctld.log)"
  in_ns slurmd -f "$DIR/slurm.conf"
  wait_for 30 bash -c "sinfo -h -o %T | grep -qE '^(idle|mixed|allocated)'" ||
    die "the node did not come up ($DIR/log/slurmd.log): $(in_ns sinfo -h -o '%T %E' 2>&1)"
  STARTING=0
  log "running: $(in_ns sinfo -h -o '%P %D nodes, %c cpus, %m MB, %T') (SLURM_CONF=$SLURM_CONF)"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) if pid_alive "$DIR/slurmctld.pid"; then in_ns sinfo; else echo "not running"; fi ;;
  exec)
    shift
    [ $# -gt 0 ] || die "exec: a command is required"
    pid_alive "$DIR/slurmctld.pid" || die "not running (scripts/slurm-local.sh start)"
    in_ns "$@"
    ;;
  *)
    echo "usage: $0 start|stop|status|exec CMD..." >&2
    exit 2
    ;;
esac
