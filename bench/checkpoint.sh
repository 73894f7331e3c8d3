#!/usr/bin/env bash
# Time from SIGTERM to exit of a large run: the checkpoint it saves must be written (and
# checksummed) inside a scheduler's grace period (Slurm's default KillWait is 30 s). N spheres at
# phi = 0.5 with the paper's sampling (multiple-tau psi and MSD every 0.005), the signal sent
# WAIT seconds into production, REPEATS times; the table gives each run's seconds from signal to
# exit and the checkpoint's size. Usage: bench/checkpoint.sh EDSIM OUTDIR
set -euo pipefail
edsim=$1
out=$2
n=${N:-256000}
wait_s=${WAIT:-20}
repeats=${REPEATS:-3}
mkdir -p "$out"
dir=$(mktemp -d "$out/checkpoint.XXXXXX")
trap 'rm -rf "$dir"' EXIT
cat > "$dir/run.toml" <<TOML
[system]
particles = $n
packing_fraction = 0.5
[run]
equilibration = 1
production = 1e4
checkpoint_interval = 0
[sample]
snapshot_interval = 1e4
TOML
table="$out/checkpoint.tsv"
{
  echo "# SIGTERM to exit with a checkpoint, N = $n, phi = 0.5, multiple-tau sampling every 0.005, engine $("$edsim" --version)"
  echo "# columns: repeat seconds_to_exit checkpoint_bytes exit_status"
} > "$table.partial"
for repeat in $(seq 1 "$repeats"); do
  rm -f "$dir"/run.h5*
  "$edsim" run "$dir/run.toml" -o "$dir/run.h5" 2> "$dir/log" &
  pid=$!
  # Wait for production (the progress line at the phase change), then WAIT seconds more.
  for _ in $(seq 1 600); do grep -q ': production' "$dir/log" && break; sleep 0.5; done
  sleep "$wait_s"
  start=$(date +%s.%N)
  kill -TERM "$pid"
  status=0
  wait "$pid" || status=$?
  end=$(date +%s.%N)
  size=$(stat -c %s "$dir/run.h5.checkpoint" 2>/dev/null || echo 0)
  awk -v r="$repeat" -v a="$start" -v b="$end" -v s="$size" -v x="$status" 'BEGIN { printf "%s\t%.2f\t%s\t%s\n", r, b - a, s, x }' >> "$table.partial"
done
mv "$table.partial" "$table"
cat "$table"
