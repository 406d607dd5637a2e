#!/usr/bin/env bash
# A one-node SLURM cluster on this machine (Debian's slurm-wlm and munge, on localhost),
# and the workflow's SLURM test: config/test.yaml through workflow/profiles/slurm.
#
#   workflow/scripts/slurm_localhost.sh test [BUILD_DIR]   start, run the test, stop (exit 0 = pass)
#   workflow/scripts/slurm_localhost.sh start DIR          start a cluster with its state in DIR
#   workflow/scripts/slurm_localhost.sh stop DIR           stop it (by the daemons' pid files)
#
# Needs root (apt-get, munged, slurmd). After `start`, use it with
#   export SLURM_CONF=DIR/slurm.conf
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
SNAKEMAKE=${SNAKEMAKE:-/usr/bin/snakemake}

install_packages() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "slurm_localhost: installing ${missing[*]}" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
}

start_cluster() {
  local dir=$1
  install_packages
  mkdir -p "$dir"/{state,spool,log}
  # munge: one key, its run directory owned by munge.
  [ -f /etc/munge/munge.key ] || mungekey -c
  chown munge:munge /etc/munge/munge.key 2>/dev/null || true
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  if ! pgrep -u munge -x munged >/dev/null && ! pgrep -x munged >/dev/null; then
    munged --force --pid-file="$dir/munged.pid" 2>"$dir/log/munged.err" || true
    touch "$dir/munged.started-here"
  fi
  local cpus mem
  cpus=$(nproc)
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 8 / 10 ))
  cat > "$dir/slurm.conf" <<CONF
ClusterName=jammap
SlurmctldHost=localhost
SlurmUser=root
SlurmctldPort=6917
SlurmdPort=6918
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
SchedulerType=sched/backfill
NodeName=localhost CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF"
  for _ in $(seq 60); do
    sinfo -h -o %T 2>/dev/null | grep -q idle && { echo "slurm_localhost: node idle ($dir)" >&2; return 0; }
    sleep 1
  done
  echo "slurm_localhost: the node did not become idle; see $dir/log" >&2
  sinfo >&2 || true
  return 1
}

stop_cluster() {
  local dir=$1
  for d in slurmd slurmctld; do
    [ -f "$dir/$d.pid" ] && kill "$(cat "$dir/$d.pid")" 2>/dev/null || true
  done
  if [ -f "$dir/munged.started-here" ] && [ -f "$dir/munged.pid" ]; then
    kill "$(cat "$dir/munged.pid")" 2>/dev/null || true
  fi
  sleep 1
}

run_test() {
  local build=${1:-$REPO/build}
  local dir work
  dir=$(mktemp -d /tmp/jammap-slurm.XXXXXX)
  work=$dir/work
  mkdir -p "$work"
  CLUSTER_DIR=$dir
  trap 'stop_cluster "$CLUSTER_DIR"' EXIT
  start_cluster "$dir"
  export SLURM_CONF=$dir/slurm.conf
  echo "slurm_localhost: config/test.yaml through workflow/profiles/slurm in $work" >&2
  (cd "$work" && timeout 600 "$SNAKEMAKE" -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/test.yaml" \
      --config build_dir="$build" --profile "$REPO/workflow/profiles/slurm" > "$dir/snakemake.log" 2>&1) || {
    tail -50 "$dir/snakemake.log" >&2; echo "slurm_localhost: FAIL: the workflow failed under SLURM" >&2; return 1; }
  local submitted
  submitted=$(grep -c "Submitted group job\|Submitted job" "$dir/snakemake.log" || true)
  echo "slurm_localhost: $submitted jobs went through sbatch" >&2
  [ "$submitted" -gt 0 ] || { echo "slurm_localhost: FAIL: nothing was submitted" >&2; return 1; }
  /usr/bin/python3 "$REPO/tests/workflow/check_tables.py" "$work/results/test" --config "$REPO/config/test.yaml" || return 1
  (cd "$work" && "$SNAKEMAKE" -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/test.yaml" \
      --config build_dir="$build" -n 2>&1 | grep -q "Nothing to be done") || {
    echo "slurm_localhost: FAIL: a second dry run has work to do" >&2; return 1; }
  # A job killed by SLURM must be reported as failed by the status script.
  local id state
  id=$(sbatch --parsable --output=/dev/null --wrap "sleep 120")
  sleep 2
  scancel "$id"
  sleep 2
  state=$("$REPO/workflow/profiles/slurm/status.py" "$id")
  [ "$state" = failed ] || { echo "slurm_localhost: FAIL: a cancelled job reads as '$state'" >&2; return 1; }
  echo "slurm_localhost: PASS (a cancelled job reads as failed)" >&2
}

case "${1:-}" in
  start) start_cluster "${2:?directory}" ;;
  stop) stop_cluster "${2:?directory}" ;;
  test) run_test "${2:-}" ;;
  *) echo "usage: $0 test [BUILD_DIR] | start DIR | stop DIR" >&2; exit 2 ;;
esac
