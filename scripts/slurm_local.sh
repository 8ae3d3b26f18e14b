#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying scripts/slurm_study.sh and for its test
# (tests/scripts/test_slurm_study.sh, CTest label `slurm`). docs/studies.md, "Slurm".
#
#   bash scripts/slurm_local.sh start    # install slurm-wlm + munge if missing, start the daemons
#   export SLURM_CONF=/tmp/motron-slurm/slurm.conf   # what `start` prints; then sbatch, sinfo...
#   bash scripts/slurm_local.sh status   # the daemons this script started, and sinfo
#   bash scripts/slurm_local.sh stop     # cancel the cluster's jobs, end what `start` started
#
# State (slurm.conf, spool, saved state, logs, pid files) lives in MOTRON_SLURM_DIR (default
# /tmp/motron-slurm); nothing is written under /etc except the munge key when there is none.
# Debian's slurm-wlm 22.05 with munge: node `hostname -s` with the machine's `nproc` CPUs,
# proctrack/linuxproc and task/none (no cgroups, no systemd needed), select/cons_tres, daemons
# and jobs' SlurmUser root. `start` is idempotent (running -> ok); `stop` ends exactly the
# processes whose pids `start` recorded (an already running munged is used, not restarted or
# stopped). Environment: MOTRON_SLURM_DIR, MOTRON_SLURM_TIMEOUT (seconds to wait for the node to
# become idle, default 60), MOTRON_SLURM_PORT (slurmctld port, default 6817; slurmd uses +1),
# MOTRON_SLURM_ADDR (the node's address; default: what `hostname -s` resolves to, else 127.0.0.1).
set -euo pipefail

STATE="${MOTRON_SLURM_DIR:-/tmp/motron-slurm}"
CONF="$STATE/slurm.conf"
PIDS="$STATE/started.pids"
TIMEOUT="${MOTRON_SLURM_TIMEOUT:-60}"
PORT="${MOTRON_SLURM_PORT:-6817}"
NODE="$(hostname -s)"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export SLURM_CONF="$CONF"

say() { echo "slurm_local: $*"; }
die() { echo "slurm_local: error: $*" >&2; exit 1; }

install_packages() {
  local missing=() p
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]} (apt-get)"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
}

# pid_alive PID NAME: PID runs a program called NAME.
pid_alive() {
  [ -n "$1" ] && [ -r "/proc/$1/comm" ] && [ "$(cat "/proc/$1/comm" 2>/dev/null)" = "$2" ]
}
recorded_pid() {  # recorded_pid NAME: the pid `start` recorded for NAME, if any
  [ -f "$PIDS" ] && awk -v n="$1" '$1 == n { p = $2 } END { if (p) print p }' "$PIDS" || true
}
record() { echo "$1 $2" >> "$PIDS"; say "started $1 (pid $2)"; }
# wait_pidfile FILE NAME: the pid a daemon wrote to FILE, once it runs (10 s at most).
wait_pidfile() {
  local p
  for _ in $(seq 100); do
    p="$(cat "$1" 2>/dev/null || true)"
    if pid_alive "$p" "$2"; then echo "$p"; return 0; fi
    sleep 0.1
  done
  return 1
}

munge_works() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }

start_munge() {
  if munge_works; then say "munged is running (used as it is)"; return 0; fi
  local key=/etc/munge/munge.key
  if [ ! -s "$key" ]; then
    say "creating the munge key $key"
    $SUDO mkdir -p /etc/munge
    if command -v mungekey >/dev/null; then
      $SUDO mungekey --create --keyfile="$key" --force
    else
      $SUDO dd if=/dev/urandom of="$key" bs=1 count=1024 status=none
    fi
  fi
  $SUDO chown munge:munge "$key"
  $SUDO chmod 0400 "$key"
  $SUDO mkdir -p /run/munge /var/lib/munge /var/log/munge
  $SUDO chown munge:munge /run/munge /var/lib/munge /var/log/munge
  $SUDO chmod 0755 /run/munge
  say "starting munged (as user munge)"
  $SUDO rm -f /run/munge/munged.pid
  $SUDO runuser -u munge -- /usr/sbin/munged
  local pid
  pid="$(wait_pidfile /run/munge/munged.pid munged)" || die "munged did not start (see /var/log/munge/munged.log)"
  record munged "$pid"
  for _ in $(seq 50); do munge_works && return 0; sleep 0.1; done
  die "munged runs (pid $pid) but munge -n | unmunge fails (see /var/log/munge/munged.log)"
}

write_conf() {
  local cpus
  cpus="$(nproc)"
  $SUDO mkdir -p "$STATE/ctld" "$STATE/spool" "$STATE/log"
  # Written as the invoking user into a temporary file, then moved into place.
  # The node's address: MOTRON_SLURM_ADDR, else what `hostname -s` resolves to, else loopback.
  local addr="${MOTRON_SLURM_ADDR:-}" ctld_host="$NODE" node_addr=""
  if [ -z "$addr" ] && ! getent hosts "$NODE" >/dev/null; then
    addr=127.0.0.1
    say "$NODE does not resolve (getent hosts); the daemons use $addr"
  fi
  if [ -n "$addr" ]; then ctld_host="$NODE($addr)"; node_addr=" NodeAddr=$addr"; fi
  local tmp
  tmp="$(mktemp)"
  cat > "$tmp" <<EOF
# Written by scripts/slurm_local.sh: a one-node cluster on $NODE.
ClusterName=motron-local
SlurmctldHost=$ctld_host
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
MinJobAge=30
KillWait=10
SlurmctldTimeout=30
SlurmdTimeout=60
NodeName=$NODE$node_addr CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
  if ! $SUDO cmp -s "$tmp" "$CONF" 2>/dev/null; then
    $SUDO cp "$tmp" "$CONF"
    $SUDO chmod 0644 "$CONF"
    say "wrote $CONF ($NODE, CPUs=$cpus)"
    if pid_alive "$(recorded_pid slurmctld)" slurmctld; then
      say "note: the running daemons still use the previous slurm.conf; stop and start to apply it"
    fi
  fi
  rm -f "$tmp"
}

show_log() {  # show_log NAME: the last lines of a daemon's log, on stderr
  echo "slurm_local: last lines of $STATE/log/$1.log:" >&2
  tail -n 12 "$STATE/log/$1.log" 2>/dev/null | sed 's/^/  /' >&2 || true
}

node_state() { sinfo -h -N -n "$NODE" -o %T 2>/dev/null | head -1 || true; }

start_daemon() {  # start_daemon NAME: slurmctld or slurmd, unless the recorded one still runs
  local name="$1" pid
  pid="$(recorded_pid "$name")"
  if pid_alive "$pid" "$name"; then say "$name is running (pid $pid)"; return 0; fi
  if pgrep -x "$name" >/dev/null; then
    die "a $name not started by this script runs already (pid $(pgrep -x "$name" | tr '\n' ' ')): stop it or use that cluster"
  fi
  say "starting $name -f $CONF"
  $SUDO rm -f "$STATE/$name.pid"
  $SUDO env SLURM_CONF="$CONF" "/usr/sbin/$name" -f "$CONF"
  pid="$(wait_pidfile "$STATE/$name.pid" "$name")" || {
    show_log "$name"
    die "$name did not start (log: $STATE/log/$name.log)"
  }
  record "$name" "$pid"
}

cmd_start() {
  install_packages
  $SUDO mkdir -p "$STATE"
  [ "$(id -u)" -eq 0 ] || $SUDO chown "$(id -u)" "$STATE"
  touch "$PIDS"
  write_conf
  # Anything that fails from here on (an error, the timeout) ends what was started.
  START_OK=0
  trap 'if [ "$START_OK" = 0 ]; then echo "slurm_local: start failed; stopping what it started" >&2; cmd_stop >&2 || true; fi' EXIT
  start_munge
  start_daemon slurmctld
  start_daemon slurmd
  say "waiting up to $TIMEOUT s for node $NODE to be idle"
  local deadline=$(( $(date +%s) + TIMEOUT )) state="" resumed=0
  while :; do
    state="$(node_state)"
    case "$state" in
      idle|mixed|allocated) break ;;
      down*|drain*|fail*)
        if [ $resumed -eq 0 ]; then
          say "node $NODE is $state; resuming it"
          $SUDO env SLURM_CONF="$CONF" scontrol update nodename="$NODE" state=resume || true
          resumed=1
        fi ;;
    esac
    local d
    for d in slurmctld slurmd; do
      if ! pid_alive "$(recorded_pid "$d")" "$d"; then
        show_log "$d"
        die "$d (pid $(recorded_pid "$d")) has exited (log: $STATE/log/$d.log)"
      fi
    done
    if [ "$(date +%s)" -ge "$deadline" ]; then
      echo "slurm_local: sinfo: $(sinfo -N 2>&1 | tail -3)" >&2
      show_log slurmctld
      show_log slurmd
      die "node $NODE is not idle after $TIMEOUT s (state: ${state:-no answer from sinfo}; logs in $STATE/log)"
    fi
    sleep 0.5
  done
  START_OK=1
  say "node $NODE is $state ($(nproc) CPUs); cluster ready. For sbatch, squeue, sinfo:"
  echo "export SLURM_CONF=$CONF"
}

# stop_pid NAME PID: SIGTERM, then SIGKILL after 15 s.
stop_pid() {
  local name="$1" pid="$2"
  if ! pid_alive "$pid" "$name"; then say "$name (pid $pid) is not running"; return 0; fi
  say "stopping $name (pid $pid)"
  $SUDO kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 150); do pid_alive "$pid" "$name" || return 0; sleep 0.1; done
  say "$name (pid $pid) did not end after SIGTERM; SIGKILL"
  $SUDO kill -KILL "$pid" 2>/dev/null || true
}

cmd_stop() {
  if [ ! -s "$PIDS" ]; then say "nothing recorded in $PIDS; nothing to stop"; return 0; fi
  local ctld
  ctld="$(recorded_pid slurmctld)"
  if pid_alive "$ctld" slurmctld; then
    local jobs
    jobs="$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ' || true)"
    if [ -n "${jobs// /}" ]; then
      say "cancelling the local cluster's jobs: $jobs"
      $SUDO env SLURM_CONF="$CONF" scancel $jobs 2>/dev/null || true
      for _ in $(seq 150); do [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break; sleep 0.1; done
    fi
  fi
  # The reverse order of starting: slurmd, slurmctld, munged.
  local name pid
  for name in slurmd slurmctld munged; do
    pid="$(recorded_pid "$name")"
    [ -n "$pid" ] && stop_pid "$name" "$pid"
  done
  rm -f "$PIDS"
  say "stopped"
}

cmd_status() {
  local name pid any=0
  for name in munged slurmctld slurmd; do
    pid="$(recorded_pid "$name")"
    if pid_alive "$pid" "$name"; then say "$name running (pid $pid)"; any=1; fi
  done
  [ $any -eq 1 ] || { say "not started by this script (state: $STATE)"; return 1; }
  echo "export SLURM_CONF=$CONF"
  sinfo -N
}

case "${1:-}" in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  *) echo "usage: scripts/slurm_local.sh start|stop|status" >&2; exit 2 ;;
esac
