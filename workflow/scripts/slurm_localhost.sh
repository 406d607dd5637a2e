#!/usr/bin/env bash
# A one-node SLURM cluster on this machine (Debian's slurm-wlm and munge, on localhost),
# and the workflow's SLURM test: config/test.yaml through workflow/profiles/slurm.
#
#   workflow/scripts/slurm_localhost.sh test [BUILD_DIR]   start, run the test, stop (exit 0 = pass)
#   workflow/scripts/slurm_localhost.sh start DIR          start a cluster with its state in DIR
#   workflow/scripts/slurm_localhost.sh stop DIR           stop it (by the daemons' pid files)
#
# Needs root (munged, slurmd). `start` installs slurm-wlm and munge with apt-get if they
# are missing; `test` does not (it is the ctest test workflow.slurm, and jammap.sh installs
# them): without them, or without root, it exits 77 (skipped), except under CI=true, where
# a SLURM that is missing or does not start is a failure. After `start`, use it with
#   export SLURM_CONF=DIR/slurm.conf
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
SNAKEMAKE=${SNAKEMAKE:-/usr/bin/snakemake}
SKIP=77

# Exit as skipped for a developer without SLURM or root, as failed in CI.
skip_or_fail() {
  if [ "${CI:-}" = true ]; then
    echo "slurm_localhost: FAIL: $1 (CI must run the SLURM test: jammap.sh installs slurm-wlm and munge)" >&2
    exit 1
  fi
  echo "slurm_localhost: SKIP: $1" >&2
  exit $SKIP
}

# A TCP port nobody listens on, so two clusters (or a real slurmctld) do not collide.
free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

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
  local cpus mem ctld_port slurmd_port
  cpus=$(nproc)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  [ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$((ctld_port + 1))
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 8 / 10 ))
  cat > "$dir/slurm.conf" <<CONF
ClusterName=jammap
SlurmctldHost=localhost
SlurmUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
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
  slurmctld -f "$SLURM_CONF" || { echo "slurm_localhost: slurmctld did not start; see $dir/log" >&2; return 1; }
  slurmd -f "$SLURM_CONF" || { echo "slurm_localhost: slurmd did not start; see $dir/log" >&2; return 1; }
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
  local tool
  for tool in slurmctld slurmd munged sbatch squeue scontrol sinfo; do
    command -v "$tool" >/dev/null || skip_or_fail "$tool is not installed (Debian: slurm-wlm, munge)"
  done
  [ "$(id -u)" -eq 0 ] || skip_or_fail "needs root (munged, slurmd)"
  local dir work
  dir=$(mktemp -d /tmp/jammap-slurm.XXXXXX)
  work=$dir/work
  mkdir -p "$work"
  CLUSTER_DIR=$dir
  trap 'stop_cluster "$CLUSTER_DIR"' EXIT
  start_cluster "$dir" || { echo "slurm_localhost: FAIL: the cluster did not start" >&2; return 1; }
  export SLURM_CONF=$dir/slurm.conf
  local node_cpus
  node_cpus=$(sinfo -N -h -o %c | sort -n | tail -1)
  # The workflow through the profile, group jobs bounded by the node's CPUs. Before that
  # bound, Snakemake 7.21 asked for 4 CPUs per group job here and they pended forever.
  echo "slurm_localhost: config/test.yaml through workflow/profiles/slurm (--cores $node_cpus) in $work" >&2
  (cd "$work" && timeout 600 "$SNAKEMAKE" -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/test.yaml" \
      --config build_dir="$build" --profile "$REPO/workflow/profiles/slurm" --cores "$node_cpus" > "$dir/snakemake.log" 2>&1) || {
    tail -50 "$dir/snakemake.log" >&2; echo "slurm_localhost: FAIL: the workflow failed under SLURM" >&2; return 1; }
  local submitted
  submitted=$(grep -c "Submitted group job\|Submitted job" "$dir/snakemake.log" || true)
  echo "slurm_localhost: $submitted jobs went through sbatch" >&2
  [ "$submitted" -gt 0 ] || { echo "slurm_localhost: FAIL: nothing was submitted" >&2; return 1; }
  # Every job SLURM ran asked for no more CPUs than the node has (MinJobAge keeps them listed).
  local widest
  widest=$(scontrol show job -o | grep -o 'NumCPUs=[0-9]*' | cut -d= -f2 | sort -n | tail -1)
  [ "${widest:-0}" -le "$node_cpus" ] || {
    echo "slurm_localhost: FAIL: a job asked for $widest CPUs on a $node_cpus-CPU node" >&2; return 1; }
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
  # A job no node can run is refused at submission, with a message naming the CPUs.
  local too_many=$((node_cpus + 1)) message
  echo "#!/bin/sh" > "$dir/true.sh"
  if message=$(cd "$work" && "$REPO/workflow/profiles/slurm/submit.py" --cpus "$too_many" --mem 100 --time 1 "$dir/true.sh" 2>/dev/null); then
    echo "slurm_localhost: FAIL: submit.py accepted a $too_many-CPU job on a $node_cpus-CPU node" >&2; return 1
  fi
  echo "$message" | grep -q "largest node has $node_cpus CPUs" || {
    echo "slurm_localhost: FAIL: submit.py's refusal does not name the node's CPUs: $message" >&2; return 1; }
  # One that got past it (sbatch by hand) pends with Reason=PartitionConfig: status.py
  # must cancel it and say failed instead of "running" forever.
  id=$(sbatch --parsable --output=/dev/null --cpus-per-task="$too_many" --wrap true)
  state=running
  for _ in $(seq 30); do
    state=$("$REPO/workflow/profiles/slurm/status.py" "$id" 2>"$dir/status.err")
    [ "$state" = running ] || break
    sleep 1
  done
  [ "$state" = failed ] && grep -q "cannot start (Reason=" "$dir/status.err" || {
    echo "slurm_localhost: FAIL: a job that can never start reads as '$state' after 30 s" >&2; return 1; }
  echo "slurm_localhost: PASS ($(cat "$dir/status.err"))" >&2
}

case "${1:-}" in
  start) start_cluster "${2:?directory}" ;;
  stop) stop_cluster "${2:?directory}" ;;
  test) run_test "${2:-}" ;;
  *) echo "usage: $0 test [BUILD_DIR] | start DIR | stop DIR" >&2; exit 2 ;;
esac
