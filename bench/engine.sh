#!/usr/bin/env bash
# Engine throughput on the fluid: collisions per second and peak memory against N, elastic at rest
# and e = 0.9 sheared at gamma-dot = 1, at the packing fractions PHIS, with the observers off (the
# engine alone), on (the paper's sampling: psi and MSD every 0.005 by multiple-tau, thermo every
# 1, snapshots every 10) and on2 (the same, run with --threads 2: the correlator's sums on a second
# thread while the engine goes on; same results, the CPU they take moves to the second core).
#
# What is timed. For each (N, phi) a fluid is grown once, untimed: an edsim run with start =
# "compressed" (Lubachevsky-Stillinger growth at growth_rate GROWTH_RATE) and RELAX collisions per
# sphere of elastic dynamics at rest (+ 10 measured), which relax the glassy LS packing; its run
# file is OUTDIR/starts/N<N>_phi<phi>.h5. Every timed run starts from that file's last frame
# (start = "file", positions and velocities as they are), so the elastic and the sheared runs time
# the same structure: elastic at rest (neighbours = "auto": lists from phi = 0.4 up, else cells)
# after 1 collision per sphere, sheared (always cell lists) after EQUILIBRATION collisions per sphere
# on the way to the sheared steady state. The rate is that of the COLLISIONS after it, from the
# run's production wall time (edsim's "production P /s"); the start (reading and checking the file)
# and the equilibration are not in it. Each point is run REPEATS times; the table gives the median
# and the min-max range. The starts carry velocities and edsim uses them as they are, so the
# repeats of a point are one trajectory, timed REPEATS times.
#
# What state was timed, from `edstat summary` of the point's last run: Q6 (global Steinhardt of the
# final state: a fluid of 4000 spheres about 0.02, FCC 0.575), solid_fraction_max (when edstat
# summary has that column, else "-"), Z = P/(rho T) over the timed collisions, and at rest Z_CS =
# (1+phi+phi^2-phi^3)/(1-phi)^3 and Z/Z_CS (under shear Z is the sheared state's and those two are "-").
# An edstat whose Q6 runs over all pairs (O(N^2): 256000 spheres take over ten minutes) would take
# hours at N = 10^6, so a summary gets SUMMARY_BUDGET seconds (default 120); where it runs out, at
# that N and above, Q6 and solid_fraction_max are "-" and Z is read from the run file (h5dump) as
# edstat computes it.
#
# Reuse of starts: a start is grown again when its file is missing, older than EDSIM, or older
# than its config OUTDIR/starts/N<N>_phi<phi>.toml (rewritten only when its text changes, e.g. by
# another GROWTH_RATE or RELAX); delete OUTDIR/starts to grow all of them again.
#
# How long: the default (SIZES to 10^6, PHIS 0.50, observers off, on and on2, REPEATS 3, 4x10^6
# collisions) makes 90 timed runs, about 30 minutes on one core of a 2-core EPYC, plus the growth
# of the five starts the first time (about 15 minutes, most of it N = 10^6) and the summaries
# (with an O(N) Q6 seconds; with an O(N^2) one 15 s each at N = 32000, then SUMMARY_BUDGET once); peak
# memory about 2 GB (N = 10^6 with observers on). Runs one process at a time.
#
# Usage: bench/engine.sh EDSIM EDSTAT OUTDIR
#   environment: SIZES PHIS OBSERVERS REPEATS COLLISIONS EQUILIBRATION GROWTH_RATE RELAX SUMMARY_BUDGET
# Writes OUTDIR/engine.tsv ('#' notes, a header row of column names, tab-separated rows),
# OUTDIR/engine.{pdf,png} (bench/engine.gp), OUTDIR/configs/, OUTDIR/starts/.
set -euo pipefail
export LC_ALL=C
if [ $# -ne 3 ]; then
  echo "usage: bench/engine.sh EDSIM EDSTAT OUTDIR" >&2
  exit 2
fi
edsim=$1
edstat=$2
out=$3
sizes=$(printf '%s\n' ${SIZES:-500 4000 32000 256000 1000000} | sort -n | tr '\n' ' ')  # ascending
phis=${PHIS:-"0.50"}
observer_modes=${OBSERVERS:-"off on on2"}
repeats=${REPEATS:-3}
collisions=${COLLISIONS:-4000000}    # timed per run
equilibration=${EQUILIBRATION:-20}   # collisions per sphere before the timing, sheared
growth_rate=${GROWTH_RATE:-0.05}     # d/tau, the compressed start's (edsim's default)
relax=${RELAX:-40}                   # collisions per sphere of elastic dynamics after the growth
summary_budget=${SUMMARY_BUDGET:-120}  # seconds an edstat summary may take
mkdir -p "$out/configs" "$out/starts"
starts=$(cd "$out/starts" && pwd)
table="$out/engine.tsv"
work=$(mktemp -d "$out/engine.XXXXXX")
trap 'rm -rf "$work"' EXIT
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
fmt() { awk -v x="$1" -v f="$2" 'BEGIN { if (x == "-" || x == "nan") print "-"; else printf f "\n", x }'; }
sample_off='[sample]\ncorrelator = "off"\nthermo_interval = 1e9\nsnapshot_interval = 1e9\n'
sample_on='[sample]\ncorrelator = "multitau"\ninterval = 0.005\nthermo_interval = 1.0\nsnapshot_interval = 10.0\n'

# grow_start N PHI: OUTDIR/starts/N<N>_phi<PHI>.h5, grown unless a current one is there.
grow_start() {
  local stem="$starts/N$1_phi$2"
  printf "# the fluid every bench run of N = %s, phi = %s starts from (bench/engine.sh)\n[system]\nparticles = %s\npacking_fraction = %s\nstart = \"compressed\"\ngrowth_rate = %s\n[run]\nseed = 1\nequilibration = %s\nproduction = 10\nblocks = 1\ncheckpoint_interval = 0\n$sample_off" \
    "$1" "$2" "$1" "$2" "$growth_rate" "$relax" > "$stem.toml.new"
  if cmp -s "$stem.toml.new" "$stem.toml"; then rm "$stem.toml.new"; else mv "$stem.toml.new" "$stem.toml"; fi
  if [ -e "$stem.h5" ] && [ "$stem.h5" -nt "$edsim" ] && [ "$stem.h5" -nt "$stem.toml" ]; then
    echo "bench: N=$1 phi=$2: start $stem.h5 is current, reused" >&2
    return
  fi
  echo "bench: N=$1 phi=$2: growing the start $stem.h5 (not timed)" >&2
  "$edsim" run "$stem.toml" -o "$stem.h5" 2>&1 | tee "$stem.log" >&2
  echo "bench: N=$1 phi=$2: start Z $(z_of_run "$stem.h5" "$1") over its last 10 collisions per sphere" >&2
}

columns=(N phi restitution shear_rate observers threads neighbours collisions_per_s_median collisions_per_s_min
  collisions_per_s_max on_over_off cpu_on_over_off peak_kib bytes_per_particle observer_bytes_per_particle
  whole_run_collisions_per_s_median start_s_median Q6 solid_fraction_max Z Z_CS Z_over_Z_CS)
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
{
  echo "# edsim throughput on the fluid, $(date -u +%F), cpu: ${cpu:-unknown}, $(nproc) cores, one run at a time"
  echo "# engine $("$edsim" --version), analysis $("$edstat" --version)"
  echo "# starts: for each (N, phi) one fluid, start = \"compressed\" (growth_rate $growth_rate) then $relax + 10 collisions per sphere elastic at rest, seed 1: OUTDIR/starts/; every run starts from its last frame (start = \"file\", its velocities)"
  echo "# collisions_per_s: the production rate of $collisions collisions after 1 (elastic) or $equilibration (sheared) collisions per sphere; median, min, max of $repeats runs of one trajectory"
  echo "# on_over_off: observers on (on2) against off, the median over $repeats pairs of runs made in turn (off, on, on2, off, on, on2, ...); 0.77 = observers take 30 % of the run"
  echo "# cpu_on_over_off: the same ratio of collisions per CPU second (user + system, every thread, the whole run): what the observers cost, wherever they run"
  echo "# threads: edsim run --threads (2: the correlator summed on a second thread, the same results; its rings keep one batch more)"
  echo "# observer_bytes_per_particle: (peak with observers on - peak with them off) / N at the same N: the correlator's rings, its reference and the snapshots held"
  echo "# whole_run_collisions_per_s: the run's collisions over its whole wall time (start and equilibration included); start_s: edsim's set-up, reading and checking the start file"
  echo "# neighbours: what neighbours = \"auto\" takes (lists at rest from phi = 0.4 up, cells under shear or below)"
  echo "# peak_kib: the process's peak resident memory, libraries included (about 15 MiB of it)"
  echo "# bytes_per_particle: (peak - peak of the smallest N) / (N - smallest N), the memory the engine adds per sphere"
  echo "# observers on: interval 0.005, multiple-tau 20 levels x 16 points (single precision; 384 B of velocities per sphere, then about 108 B of positions per level reached: a run of T samples reaches about log2(T/8) levels), thermo 1.0, snapshots 10.0"
  echo "# the state timed (edstat summary of the last run): Q6 global Steinhardt of the final state (\"-\" where edstat summary ran out of SUMMARY_BUDGET = $summary_budget s: then Z from the run file); solid_fraction_max from edstat summary (\"-\" where it has no such column); Z = P/(rho T) over the timed collisions (under shear the sheared state's); Z_CS = (1+phi+phi^2-phi^3)/(1-phi)^3 and Z_over_Z_CS at rest only (\"-\" under shear)"
  (IFS=$'\t'; echo "${columns[*]}")
} > "$table.partial"
smallest=$(printf '%s\n' $sizes | head -1)
# run_point CONFIG [EDSIM OPTIONS]: one timed run; sets line to edsim's summary line.
run_point() { line=$("$edsim" run "$1" -o "$work/run.h5" --quiet "${@:2}" 2>&1 | grep ' collisions in '); }
declare -A base_peak=()
for phi in $phis; do
  for n in $sizes; do grow_start "$n" "$phi"; done
  for n in $sizes; do
    for case in elastic sheared; do
      if [ "$case" = elastic ]; then
        e=1.0 rate=0.0 settle=1
        neighbours=$(awk -v p="$phi" 'BEGIN { print (p >= 0.4) ? "lists" : "cells" }')
      else
        e=0.9 rate=1.0 settle=$equilibration neighbours=cells
      fi
      per_particle=$(awk -v c="$collisions" -v n="$n" 'BEGIN { printf "%.6g", c / n }')
      declare -A rates=() whole=() start=() peak=()
      # The configs: off's, and on's, which on2 runs too (with --threads 2).
      for observers in $(printf '%s\n' $observer_modes | sed 's/^on2$/on/' | sort -u); do
        config="$out/configs/N${n}_phi${phi}_${case}_observers-${observers}.toml"
        if [ "$observers" = off ]; then sample=$sample_off; else sample=$sample_on; fi
        printf "[system]\nstart = \"file\"\nstart_file = \"%s\"\n[dynamics]\nrestitution = %s\nshear_rate = %s\n[run]\nequilibration = %s\nproduction = %s\nblocks = 1\ncheckpoint_interval = 0\n$sample" \
          "$starts/N${n}_phi${phi}.h5" "$e" "$rate" "$settle" "$per_particle" > "$config"
      done
      for observers in $observer_modes; do peak[$observers]=0; done
      # The modes run in turn (off, on, on2, off, on, on2, ...), so that all see the machine as it
      # is: each ratio to off is taken within a round and its median reported.
      declare -A ratios=() cpu_ratios=()
      for _ in $(seq "$repeats"); do
        for observers in $observer_modes; do
          if [ "$observers" = on2 ]; then
            run_point "$out/configs/N${n}_phi${phi}_${case}_observers-on.toml" --threads 2
          else
            run_point "$out/configs/N${n}_phi${phi}_${case}_observers-${observers}.toml"
          fi
          whole[$observers]+=" $(pick "$line" '.* collisions in [0-9.e+-]+ s \(([0-9.e+-]+) \/s;.*')"
          this=$(pick "$line" '.*; production ([0-9.e+-]+) \/s[;)].*')
          per_cpu=$(awk -v c="$(pick "$line" '.*: ([0-9]+) collisions in .*')" -v s="$(pick "$line" '.*, cpu ([0-9.e+-]+) s on .*')" \
            'BEGIN { if (s > 0) printf "%.6g", c / s; else print "nan" }')
          rates[$observers]+=" $this"
          start[$observers]+=" $(pick "$line" '.*; start ([0-9.e+-]+) s\).*')"
          kib=$(pick "$line" '.*peak memory ([0-9]+) KiB.*')
          [ "$kib" -gt "${peak[$observers]}" ] && peak[$observers]=$kib
          if [ "$observers" = off ]; then off_rate=$this off_per_cpu=$per_cpu; elif [ -n "${off_rate:-}" ]; then
            ratios[$observers]+=" $(awk -v a="$this" -v b="$off_rate" 'BEGIN { printf "%.4f", a / b }')"
            cpu_ratios[$observers]+=" $(awk -v a="$per_cpu" -v b="$off_per_cpu" 'BEGIN { if (a == "nan" || b == "nan") print "nan"; else printf "%.4f", a / b }')"
          fi
        done
        off_rate=
      done
      if state_summary "$work/run.h5" "$n" "$work/summary.tsv"; then
        q6=$(fmt "$(column "$work/summary.tsv" Q6)" %.4f)
        solid=$(fmt "$(column "$work/summary.tsv" solid_fraction_max)" %.4f)
        z=$(fmt "$(column "$work/summary.tsv" Z)" %.4f)
      else
        q6=- solid=-
        z=$(z_of_run "$work/run.h5" "$n")
      fi
      if [ "$case" = elastic ]; then
        z_cs=$(awk -v p="$phi" 'BEGIN { printf "%.4f", (1 + p + p * p - p * p * p) / (1 - p) ^ 3 }')
        z_ratio=$(awk -v z="$z" -v c="$z_cs" 'BEGIN { printf "%.4f", z / c }')
      else
        z_cs=- z_ratio=-
      fi
      for observers in $observer_modes; do
        sorted=$(printf '%s\n' ${rates[$observers]} | sort -g)
        median=$(median_of <<< "$sorted")
        min=$(head -1 <<< "$sorted")
        max=$(tail -1 <<< "$sorted")
        whole_median=$(printf '%s\n' ${whole[$observers]} | median_of)
        start_median=$(printf '%s\n' ${start[$observers]} | median_of)
        key="$case-$observers"
        if [ "$n" = "$smallest" ]; then
          base_peak[$key]=${peak[$observers]}
          bytes=-
        else
          bytes=$(awk -v k="${peak[$observers]}" -v b="${base_peak[$key]}" -v n="$n" -v s="$smallest" \
            'BEGIN { printf "%.0f", (k - b) * 1024 / (n - s) }')
        fi
        ratio=- cpu_ratio=- observer_bytes=-
        if [ "$observers" != off ] && [ -n "${ratios[$observers]:-}" ]; then
          ratio=$(printf '%s\n' ${ratios[$observers]} | sort -g | median_of)
          cpu_ratio=$(printf '%s\n' ${cpu_ratios[$observers]} | sort -g | median_of)
          observer_bytes=$(awk -v a="${peak[$observers]}" -v b="${peak[off]}" -v n="$n" 'BEGIN { printf "%.0f", (a - b) * 1024 / n }')
        fi
        threads=1
        [ "$observers" = on2 ] && threads=2
        printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$phi" "$e" \
          "$rate" "$observers" "$threads" "$neighbours" "$median" "$min" "$max" "$ratio" "$cpu_ratio" "${peak[$observers]}" \
          "$bytes" "$observer_bytes" "$whole_median" "$start_median" "$q6" "$solid" "$z" "$z_cs" "$z_ratio" >> "$table.partial"
        echo "bench: N=$n phi=$phi $case observers $observers: median $median collisions/s (on/off $ratio, per CPU second $cpu_ratio), peak ${peak[$observers]} KiB, Q6 $q6, Z $z (Z_CS $z_cs)" >&2
      done
      unset rates whole start peak ratios cpu_ratios
    done
  done
done
mv "$table.partial" "$table"
echo "bench: wrote $table" >&2
if [ "$(printf '%s\n' $sizes | sort -u | wc -l)" -lt 2 ]; then  # the memory panel needs two N
  echo "bench: one N only, no figure" >&2
  exit 0
fi
gnuplot -c "$(dirname "$0")/engine.gp" "$table" "$out/engine"
echo "bench: wrote $out/engine.pdf and $out/engine.png" >&2
