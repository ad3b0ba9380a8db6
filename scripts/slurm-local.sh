#!/usr/bin/env bash
# A single-node Slurm on this machine for the Slurm executor's test (tests/unit/test_slurm.cpp):
#   scripts/slurm-local.sh start    munged, slurmctld and slurmd on localhost; waits until the node is idle
#   scripts/slurm-local.sh stop     stops the daemons this script started
#   scripts/slurm-local.sh status   exit 0 when the node answers (sinfo), 1 otherwise
# Needs root and Debian 12's slurm-wlm and munge (scripts/setup.sh installs them). Starts the
# daemons directly: the machine may lack systemd. Everything it writes lies under $STATE_DIR,
# except /etc/slurm/slurm.conf (where sbatch and squeue look), which it only writes when
# absent or written by itself before, never over a real cluster's configuration.
set -euo pipefail

STATE_DIR=${GRAINCAL_SLURM_DIR:-/tmp/graincal-slurm}
CONF=/etc/slurm/slurm.conf
MARKER="# written by graincal scripts/slurm-local.sh"
PARTITION=debug

die() { echo "slurm-local: $*" >&2; exit 1; }

# sinfo retries a controller that does not answer for about 10 s; 3 s tell here.
node_idle() { timeout 3 sinfo -h -N -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; }

write_conf() {
  if [ -f "$CONF" ] && ! grep -qF "$MARKER" "$CONF"; then
    die "$CONF exists and was not written by this script; not touching a real cluster's configuration"
  fi
  # slurmd -C reports this machine's memory; a node configured with more than it has is drained.
  local memory_mb
  memory_mb=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
  [ -n "$memory_mb" ] || die "slurmd -C gave no RealMemory"
  mkdir -p /etc/slurm "$STATE_DIR"/{state,spool,log}
  cat > "$CONF" <<EOF
$MARKER
ClusterName=graincal
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$STATE_DIR/state
SlurmdSpoolDir=$STATE_DIR/spool
SlurmctldPidFile=$STATE_DIR/slurmctld.pid
SlurmdPidFile=$STATE_DIR/slurmd.pid
SlurmctldLogFile=$STATE_DIR/log/slurmctld.log
SlurmdLogFile=$STATE_DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# No slurmdbd here, so no sacct: the executor reads a finished job's state from
# 'scontrol show job' (kept for MinJobAge seconds after the end) and its exit code from the
# file its batch script writes into the run folder (src/runner/slurm.cpp).
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=600
# Scheduling passes at once, not every 60 s: a test's jobs start within a second.
SchedulerParameters=sched_interval=1
InactiveLimit=0
MailProg=/bin/true
KillWait=5
NodeName=localhost CPUs=$(nproc) RealMemory=$memory_mb State=UNKNOWN
PartitionName=$PARTITION Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  if munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi
  [ -f /etc/munge/munge.key ] || die "/etc/munge/munge.key is missing (is munge installed?)"
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do
    munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1 && return
    sleep 0.1
  done
  die "munged did not answer"
}

start() {
  command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null ||
    die "slurm-wlm or munge is not installed (scripts/setup.sh installs them)"
  [ "$(id -u)" -eq 0 ] || die "needs root (the daemons run as root here)"
  if node_idle; then echo "slurm-local: already running"; return; fi
  write_conf
  start_munge
  pgrep -F "$STATE_DIR/slurmctld.pid" >/dev/null 2>&1 || slurmctld
  pgrep -F "$STATE_DIR/slurmd.pid" >/dev/null 2>&1 || slurmd
  for _ in $(seq 60); do
    if node_idle; then
      echo "slurm-local: node localhost is up (partition $PARTITION)"
      return
    fi
    sleep 0.5
  done
  tail -5 "$STATE_DIR/log/slurmctld.log" "$STATE_DIR/log/slurmd.log" >&2 || true
  die "the node did not come up within 30 s (logs in $STATE_DIR/log)"
}

stop() {
  for daemon in slurmd slurmctld; do
    local pid_file="$STATE_DIR/$daemon.pid"
    if [ -f "$pid_file" ]; then
      kill "$(cat "$pid_file")" 2>/dev/null || true
      rm -f "$pid_file"
    fi
  done
  echo "slurm-local: stopped (munged left running)"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) node_idle ;;
  *) die "usage: $0 start|stop|status" ;;
esac
