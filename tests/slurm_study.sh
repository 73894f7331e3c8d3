#!/usr/bin/env bash
# The study under a real scheduler: Slurm from Debian (slurm-wlm, munge) on one localhost node.
#   slurm_study.sh SOURCE_DIR BUILD_DIR CASE
# CASE study: the ci preset with every simulation an `srun --exact` step (LAUNCH=...) gives the
#   tables of figures/data-ci.sha256 (`make verify`).
# CASE time-limit: a run that Slurm's time limit ends (SIGTERM, then the checkpoint edsim writes)
#   resumes when submitted again and gives the same tables, byte for byte, as the run done in one go.
# The daemons (munged, slurmctld, slurmd) run as root in the foreground from a private folder with
# their own key, config, sockets, spool and ports, and are stopped by their own pids when the test
# ends. PID 1 here is not systemd, so nothing starts them for us. Exit 77 (skipped) with a message
# when not root or when the packages are not installed.
set -euo pipefail
src=$1
build=$2
case=$3
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; [ -n "${work:-}" ] && tail -n 20 "$work"/*.log >&2 2>/dev/null; exit 1; }
[ "$(id -u)" = 0 ] || skip "Slurm's daemons are started as root here, and this is not root"
for tool in munged slurmctld slurmd srun sinfo; do
  command -v "$tool" > /dev/null || skip "$tool is missing (Debian packages slurm-wlm and munge: make deps installs them)"
done

work=$(mktemp -d "${TMPDIR:-/tmp}/slurm-$case-XXXXXX")
chmod 700 "$work"
pids=()
stop() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null || true; done
  rm -rf "$work"
}
trap stop EXIT

# Two free TCP ports on the loopback, for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')

# munge: a key of our own, its socket in the private folder.
mkdir -p "$work/munge"
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --foreground --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed" --log-file="$work/munged.log" > "$work/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$work/munge/socket" ] && break; sleep 0.1; done
[ -S "$work/munge/socket" ] || fail "munged did not start"

node=$(hostname -s)
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" <<EOF
ClusterName=edtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ReturnToService=2
KillWait=30
InactiveLimit=0
MinJobAge=10
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=edtest Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" > "$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$work/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 120); do
  state=$(sinfo -h -n "$node" -o '%t' 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the node did not come up idle (sinfo: '${state:-nothing}')"

study() {  # study OUT [make arguments...]: the DAG on the binaries of BUILD_DIR
  local out=$1; shift
  make -C "$src" --no-print-directory SKIP_BUILD=1 BUILD="$build" OUT="$out" PRESET=ci "$@"
}

case $case in
study)
  study "$work/out" -j"$cpus" LAUNCH='srun -n1 -c1 --exact --quiet' study > "$work/make.log" 2>&1 ||
    { cat "$work/make.log"; fail "make all PRESET=ci under srun"; }
  runs=$(grep -c '^srun -n1 -c1 --exact --quiet .*edsim run' "$work/make.log" || true)
  [ "$runs" -gt 0 ] || fail "no simulation went through srun"
  study "$work/out" verify > "$work/verify.log" 2>&1 || { cat "$work/verify.log"; fail "the tables made under Slurm differ from figures/data-ci.sha256"; }
  echo "slurm study: $runs simulations as srun steps, $(tail -n 1 "$work/verify.log")"
  ;;
time-limit)
  # One run of one to two minutes (N = 108, sheared, 6.5x10^7 collisions) under a limit of 20 s,
  # which the controller enforces within its 30 s check: SIGTERM, KillWait, then SIGKILL.
  mkdir -p "$work/runs"
  cat > "$work/long.toml" <<EOF
[system]
particles = 108
packing_fraction = 0.5
[dynamics]
restitution = 0.9
shear_rate = 1.0
[run]
seed = 11
equilibration = 100.0
production = 6e5
blocks = 4
[sample]
interval = 0.005
snapshot_interval = 50.0
EOF
  # The reference, in one go, on the other core meanwhile.
  "$build/engine/edsim" run "$work/long.toml" -o "$work/runs/whole.h5" 2> "$work/whole.log" &
  whole=$!
  status=0
  srun -n1 -c1 --exact --time=0:20 --quiet "$build/engine/edsim" run "$work/long.toml" -o "$work/runs/split.h5" \
    2> "$work/first.log" || status=$?
  [ "$status" != 0 ] || fail "the run finished inside the time limit; make it longer"
  grep -q -i 'time limit\|cancelled' "$work/first.log" || { cat "$work/first.log"; fail "the first submission did not end by its time limit"; }
  [ -e "$work/runs/split.h5.checkpoint" ] || { cat "$work/first.log"; fail "the run ended by its time limit left no checkpoint"; }
  [ ! -e "$work/runs/split.h5" ] || fail "a run ended by its time limit left a run file"
  srun -n1 -c1 --exact --quiet "$build/engine/edsim" run "$work/long.toml" -o "$work/runs/split.h5" --resume \
    2> "$work/second.log" || { cat "$work/second.log"; fail "the resubmitted run"; }
  wait "$whole" || { cat "$work/whole.log"; fail "the run in one go"; }
  for kind in vacf msd; do
    (cd "$work" && "$build/analysis/edstat" "$kind" runs/whole.h5 -o "whole-$kind.tsv" &&
      "$build/analysis/edstat" "$kind" runs/split.h5 -o "split-$kind.tsv") || fail "edstat $kind"
    cmp <(grep -v '^#' "$work/whole-$kind.tsv") <(grep -v '^#' "$work/split-$kind.tsv") ||
      fail "the $kind table of the run resumed after its time limit differs from the run in one go"
  done
  echo "slurm time-limit: ended by its limit, resumed, tables identical to the run in one go"
  ;;
*) fail "unknown case $case" ;;
esac
