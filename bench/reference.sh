#!/usr/bin/env bash
# edsim beside Smallenburg's EDMD (F. Smallenburg, Eur. Phys. J. E 45, 22 (2022); the fastest
# public hard-sphere event-driven code; neighbour lists, no shear), on the same fluid: elastic
# spheres at rest at packing fraction PHI, for each N of SIZES, in paired, alternating runs (edsim,
# EDMD, edsim, EDMD, ..., REPEATS pairs) so that a drifting machine speed hits both alike.
#
# Nothing of EDMD is part of this project: the script takes a checkout (EDMD_CHECKOUT, e.g. a clone
# of https://github.com/FSmallenburg/EDMD) and builds copies of its Grow/ and Single/ in
# OUTDIR/reference/N<N>/ with their own Makefiles (gcc -Ofast -funroll-loops -march=native). In
# those copies sed changes globals only, and each change is checked:
#   Grow/mdgrow.c     #define N <N>, targetpackfrac = <PHI>        (the snapshot to start from)
#   Single/mdSingle.c maxtime = <WARM + window>                      (the run length)
#                     usethermostat = 0, unless EDMD_THERMOSTAT=1
# The thermostat: EDMD Single as it ships (usethermostat = 1) kicks N/100 random spheres to new
# Maxwell velocities every 0.01 tau (an Andersen thermostat: one kick per sphere per tau, against
# some 20 collisions, each kick a new prediction). Its README says the paper's benchmarks ran
# without it (microcanonical), and edsim has none, so it is off by default: both codes then run
# at constant energy. EDMD_THERMOSTAT=1 times EDMD as it ships (at N = 4000 on a busy machine the
# kicks cost it 5-15 %).
#
# The state. EDMD's Grow grows N spheres (seed 1, growth speed 0.1) to PHI and writes last.sph (N;
# the box to 6 decimals; "a x y z r", positions a little outside the box). That snapshot is
# converted once: positions wrapped into [0, L), radii checked (all equal; positions and box scaled
# so that d = 1 if they are not 0.5), the box taken as cbrt(N pi / (6 PHI)) in full precision when
# the file's 6 decimals agree with it (else the file's, scaled), phi checked; written as
# start.xyz (extended XYZ, Lattice="L 0 0 0 L 0 0 0 L") for edsim and init.sph (the same numbers)
# for EDMD. Both codes then start from the same positions, velocities drawn from their own seeds.
#
# What is timed, both codes alike: the collisions after WARM tau of dynamics (about 20 collisions
# per sphere at phi = 0.5; the grown packing relaxes there), over a window of whole tau, the
# smallest that holds COLLISIONS (by the Enskog rate 2 rho g_CS sqrt(pi) per sphere and tau).
#   edsim: equilibration = WARM tau and production = the window, in collisions per sphere by that
#     rate; the rate is edsim's "production P /s" (its production wall time); neighbours "auto"
#     (lists), correlator off, thermo and snapshots every 1e9.
#   EDMD: Single prints "Simtime: t, Collisions: c, Press: P, ..." every tau; its stdout is made line
#     buffered (stdbuf -oL) and each line stamped with the wall clock as it arrives; the rate is
#     (c at the end - c at WARM) / (wall time between those two lines): its set-up (reading
#     init.sph, lists, calendar) and its final snapshot are outside the window, as edsim's start is.
# Whole-process rates (all collisions over the process's wall time, set-up included) are beside.
# Z = P/(rho T): edsim's from edstat summary (the production pressure tensor; Q6 of its final state
# beside), or, where that summary runs out of SUMMARY_BUDGET seconds (default 120; an edstat whose
# Q6 runs over all pairs takes over ten minutes at N = 256000), from the run file by h5dump, with
# Q6 "-"; EDMD's the mean of
# its "Press:" values over the window (each the pressure over the tau before it) over rho, T = 1
# (its printed T is beside: 1 exactly without the thermostat).
#
# How long: the default (SIZES "4000 32000 256000", REPEATS 3, 4x10^6 collisions: windows of 49,
# 7 and 1 tau) makes 18 runs of 4-10x10^6 collisions (N = 256000: 1 tau warm + 1 tau timed), plus
# the builds and EDMD's growths (N = 256000: 2-4 minutes), and with an edstat whose Q6 runs over
# all pairs the 120 s SUMMARY_BUDGET at N = 256000: about 10 minutes on one core of a 2-core EPYC.
# At N = 256000 the packing grown by EDMD is not quite relaxed after 1 tau (Z about 1 % above
# Carnahan-Starling in both codes, from 13.7 over the first tau); a larger WARM (5, say) relaxes it
# further, at some 2x10^7 more collisions a run.
#
# Usage: bench/reference.sh EDSIM EDSTAT EDMD_CHECKOUT OUTDIR
#   environment: SIZES PHI REPEATS COLLISIONS WARM EDMD_THERMOSTAT SUMMARY_BUDGET
# Writes OUTDIR/reference.tsv ('#' notes, a header row of column names, tab-separated rows) and
# keeps the builds, snapshots, configs and logs in OUTDIR/reference/.
set -euo pipefail
export LC_ALL=C
if [ $# -ne 4 ]; then
  echo "usage: bench/reference.sh EDSIM EDSTAT EDMD_CHECKOUT OUTDIR" >&2
  exit 2
fi
edsim=$(realpath "$1")
edstat=$(realpath "$2")
checkout=$3
out=$4
sizes=$(printf '%s\n' ${SIZES:-4000 32000 256000} | sort -n | tr '\n' ' ')  # ascending
phi=${PHI:-0.50}
repeats=${REPEATS:-3}
collisions=${COLLISIONS:-4000000}   # at least this many timed per run
warm=${WARM:-1}                     # tau of dynamics before the timing (an integer)
thermostat=${EDMD_THERMOSTAT:-0}
summary_budget=${SUMMARY_BUDGET:-120}  # seconds an edstat summary may take
for program in Grow/mdgrow.c Grow/Makefile Single/mdSingle.c Single/Makefile; do
  if ! [ -f "$checkout/$program" ]; then
    echo "bench: $checkout is not a checkout of Smallenburg's EDMD: no $program" >&2
    exit 2
  fi
done
if ! [[ $warm =~ ^[1-9][0-9]*$ ]]; then
  echo "bench: WARM=$warm: an integer number of tau (EDMD reports every tau) is needed" >&2
  exit 2
fi
mkdir -p "$out/reference"
work=$(cd "$out/reference" && pwd)
table="$out/reference.tsv"

# sed_checked FILE EXPRESSION PATTERN: apply a sed expression, then require PATTERN in FILE.
sed_checked() {
  sed -i -E "$2" "$1"
  if ! grep -qE "$3" "$1"; then
    echo "bench: $1: the change $2 did not apply (another version of EDMD?)" >&2
    exit 1
  fi
}
# shellcheck source=bench/lib.sh
source "$(dirname "$0")/lib.sh"
stats() {  # stats VALUE...: "median<TAB>min<TAB>max"
  local sorted
  sorted=$(printf '%s\n' "$@" | sort -g)
  printf '%s\t%s\t%s' "$(median_of <<< "$sorted")" "$(head -1 <<< "$sorted")" "$(tail -1 <<< "$sorted")"
}
seconds_since() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.6f", b - a }'; }

# convert SNAPSHOT N PHI DIR: DIR/start.xyz and DIR/init.sph from an EDMD .sph snapshot (see above).
convert() {
  awk -v n_expected="$2" -v phi="$3" -v xyz="$4/start.xyz" -v sph="$4/init.sph" '
    function fail(message) { print "bench: " FILENAME ": " message > "/dev/stderr"; failed = 1; exit 1 }
    NR == 1 { n = $1; if (n != n_expected) fail("holds " n " spheres, not " n_expected) }
    NR == 2 { if (NF != 3 || $1 != $2 || $1 != $3) fail("the box is not cubic: " $0); l_file = $1 }
    NR > 2 {
      if (NF != 5) fail("line " NR " is not \"type x y z r\": " $0)
      k++; type[k] = $1; x[k] = $2; y[k] = $3; z[k] = $4
      if (k == 1) r0 = $5
      else if ($5 - r0 > 1e-9 || r0 - $5 > 1e-9) fail("radii differ (" r0 ", " $5 "): not one size")
    }
    END {
      if (failed) exit 1
      if (k != n) fail("has " k " spheres, its first line says " n)
      pi = atan2(0, -1)
      scale = 0.5 / r0
      # the box EDMD made, cbrt(N pi / (6 phi)) (exp-log and two Newton steps), against the 6 decimals of the file
      volume = n * pi / 6 / phi
      l = exp(log(volume) / 3); l -= (l * l * l - volume) / (3 * l * l); l -= (l * l * l - volume) / (3 * l * l)
      if (l - l_file * scale <= 1e-6 * scale && l_file * scale - l <= 1e-6 * scale) how = "cbrt(N pi / (6 phi))"
      else { l = l_file * scale; how = "as in the file, scaled" }
      phi_file = n * pi / (6 * l * l * l)
      if (phi_file / phi - 1 > 1e-5 || 1 - phi_file / phi > 1e-5) fail("phi = " phi_file ", not " phi)
      printf "%d\nLattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Properties=species:S:1:pos:R:3 pbc=\"T T T\"\n", n, l, l, l > xyz
      printf "%d\n%.17g %.17g %.17g\n", n, l, l, l > sph
      for (i = 1; i <= n; i++) {
        p[1] = x[i] * scale; p[2] = y[i] * scale; p[3] = z[i] * scale
        for (a = 1; a <= 3; a++) { p[a] -= l * int(p[a] / l); if (p[a] < 0) p[a] += l; if (p[a] >= l) p[a] -= l }  # into [0, L)
        printf "%s %.17g %.17g %.17g\n", type[i], p[1], p[2], p[3] > xyz
        printf "%s %.17g %.17g %.17g 0.5\n", type[i], p[1], p[2], p[3] > sph
      }
      printf "bench: %s: N = %d, radius %s (scaled by %.17g), L = %.17g (%s), phi = %.10f\n", FILENAME, n, r0, scale, l, how, phi_file > "/dev/stderr"
    }' "$1"
}

# edmd_window LOG FROM TO: "collisions seconds mean_press mean_T c_end t_first" over the lines of
# Simtime FROM..TO of a stamped EDMD log ("wall-clock<TAB>line"); press and T over FROM+1..TO.
edmd_window() {
  awk -F'\t' -v from="$2" -v to="$3" '
    $2 ~ /^Simtime: / {
      line = $2; gsub(/[,:()]/, " ", line); split(line, f, " +")
      # f: Simtime t Collisions c Press P T temperature ...
      t = f[2] + 0; c = f[4] + 0
      if (first == "") first = $1
      if (t > from - 1e-6 && t < from + 1e-6) { c0 = c; w0 = $1 }
      if (t > from + 1e-6 && t < to + 1e-6) { press += f[6]; temperature += f[8]; k++ }
      if (t > to - 1e-6 && t < to + 1e-6) { c1 = c; w1 = $1 }
    }
    END {
      if (w0 == "" || w1 == "" || k == 0) { print "bench: " FILENAME ": no Simtime lines at " from " and " to > "/dev/stderr"; exit 1 }
      printf "%d %.6f %.10g %.10g %d %s\n", c1 - c0, w1 - w0, press / k, temperature / k, c1, first
    }' "$1"
}

columns=(N phi edsim_collisions_per_s_median edsim_collisions_per_s_min edsim_collisions_per_s_max
  edmd_collisions_per_s_median edmd_collisions_per_s_min edmd_collisions_per_s_max ratio_edsim_over_edmd
  edsim_whole_run_collisions_per_s_median edmd_whole_run_collisions_per_s_median edsim_start_s_median
  edmd_setup_s_median edsim_collisions edmd_collisions Z_edsim Z_edmd T_edmd Z_CS Q6_edsim)
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
edmd_version=$(git -C "$checkout" describe --always --dirty 2> /dev/null || echo "not a git checkout")
z_cs=$(awk -v p="$phi" 'BEGIN { printf "%.4f", (1 + p + p * p - p * p * p) / (1 - p) ^ 3 }')
# collisions per sphere and tau by Enskog, rho = 6 phi / pi, g_CS = (1 - phi/2) / (1 - phi)^3
per_tau=$(awk -v p="$phi" 'BEGIN { pi = atan2(0, -1); print 2 * (6 * p / pi) * (1 - p / 2) / (1 - p) ^ 3 * sqrt(pi) }')
{
  echo "# edsim beside Smallenburg's EDMD (Single), elastic at rest, phi = $phi, $(date -u +%F), cpu: ${cpu:-unknown}, $(nproc) cores, one run at a time"
  echo "# engine $("$edsim" --version), analysis $("$edstat" --version); EDMD checkout $checkout ($edmd_version), built with its own Makefiles ($(grep -m1 '^CFLAGS' "$checkout/Single/Makefile")), $(gcc --version | head -1)"
  echo "# start: EDMD Grow (seed 1) to phi, wrapped and converted; both codes from its positions, velocities from their own seeds; EDMD thermostat $([ "$thermostat" = 1 ] && echo "on as shipped (EDMD_THERMOSTAT=1): N/100 Maxwell kicks every 0.01 tau" || echo "off (usethermostat = 0): both codes at constant energy, as in EDMD's paper")"
  echo "# timed: the collisions after $warm tau, over a window of whole tau holding at least $collisions (by the Enskog rate $per_tau per sphere and tau); medians, min, max of $repeats paired runs, edsim first"
  echo "# edsim_collisions_per_s: edsim's production rate; edmd_collisions_per_s: EDMD's collisions between its Simtime lines at $warm tau and the end over the wall time between them (line-buffered stdout, stamped on arrival)"
  echo "# whole_run: all collisions over the process's wall time; edsim_start_s: edsim's set-up; edmd_setup_s: from EDMD's launch to its first Simtime line"
  echo "# edsim_collisions, edmd_collisions: collisions in the timed window of the last run; Z = P/(rho T) over the window: edsim by edstat summary, EDMD the mean of its Press over rho (T = 1; T_edmd its printed T); Z_CS Carnahan-Starling; Q6_edsim of edsim's final state (\"-\": edstat summary ran out of SUMMARY_BUDGET = $summary_budget s, Z from the run file)"
  (IFS=$'\t'; echo "${columns[*]}")
} > "$table.partial"

for n in $sizes; do
  dir="$work/N$n"
  rm -rf "$dir"
  mkdir -p "$dir"
  cp -r "$checkout/Grow" "$checkout/Single" "$dir/"
  sed_checked "$dir/Grow/mdgrow.c" "s/^#define N [0-9]+/#define N $n/" "^#define N $n\$"
  sed_checked "$dir/Grow/mdgrow.c" "s/^double targetpackfrac = [0-9.]+;/double targetpackfrac = $phi;/" "^double targetpackfrac = $phi;"
  window=$(awk -v c="$collisions" -v n="$n" -v r="$per_tau" 'BEGIN { w = int(c / (n * r)); if (w * n * r < c) w++; print w }')
  maxtime=$((warm + window))
  sed_checked "$dir/Single/mdSingle.c" "s/^double maxtime = [0-9.]+;/double maxtime = $maxtime;/" "^double maxtime = $maxtime;"
  if [ "$thermostat" != 1 ]; then
    sed_checked "$dir/Single/mdSingle.c" "s/^const int usethermostat = 1;/const int usethermostat = 0;/" "^const int usethermostat = 0;"
  fi
  echo "bench: N=$n: building EDMD Grow and Single in $dir" >&2
  make -s -C "$dir/Grow" > "$dir/build.log" 2>&1 && make -s -C "$dir/Single" >> "$dir/build.log" 2>&1 || { cat "$dir/build.log" >&2; exit 1; }
  echo "bench: N=$n: growing the start with EDMD Grow (not timed)" >&2
  (cd "$dir/Grow" && ./md > grow.log)
  convert "$dir/Grow/last.sph" "$n" "$phi" "$dir"
  cp "$dir/init.sph" "$dir/Single/init.sph"
  equilibration=$(awk -v w="$warm" -v r="$per_tau" 'BEGIN { printf "%.6g", w * r }')
  production=$(awk -v w="$window" -v r="$per_tau" 'BEGIN { printf "%.6g", w * r }')
  config="$dir/edsim.toml"
  printf '[system]\nstart = "file"\nstart_file = "start.xyz"\n[run]\nseed = 1\nequilibration = %s\nproduction = %s\nblocks = 1\ncheckpoint_interval = 0\n[sample]\ncorrelator = "off"\nthermo_interval = 1e9\nsnapshot_interval = 1e9\n' \
    "$equilibration" "$production" > "$config"
  edsim_rates=() edsim_whole=() edsim_start=() edmd_rates=() edmd_whole=() edmd_setup=()
  for k in $(seq "$repeats"); do
    line=$("$edsim" run "$config" -o "$dir/edsim.h5" --quiet 2>&1 | grep ' collisions in ')
    edsim_whole+=("$(pick "$line" '.* collisions in [0-9.e+-]+ s \(([0-9.e+-]+) \/s;.*')")
    edsim_rates+=("$(pick "$line" '.*; production ([0-9.e+-]+) \/s[;)].*')")
    edsim_start+=("$(pick "$line" '.*; start ([0-9.e+-]+) s\).*')")
    t0=$EPOCHREALTIME
    (cd "$dir/Single" && stdbuf -oL ./md) | while IFS= read -r text; do printf '%s\t%s\n' "$EPOCHREALTIME" "$text"; done > "$dir/edmd-$k.log"
    elapsed=$(seconds_since "$t0")
    window_numbers=$(edmd_window "$dir/edmd-$k.log" "$warm" "$maxtime")
    read -r c s press temperature c_end first <<< "$window_numbers"
    edmd_rates+=("$(awk -v c="$c" -v s="$s" 'BEGIN { printf "%.3g", c / s }')")
    edmd_whole+=("$(awk -v c="$c_end" -v s="$elapsed" 'BEGIN { printf "%.3g", c / s }')")
    edmd_setup+=("$(awk -v a="$t0" -v b="$first" 'BEGIN { printf "%.3f", b - a }')")
    echo "bench: N=$n pair $k: edsim ${edsim_rates[-1]} /s, EDMD ${edmd_rates[-1]} /s" >&2
  done
  if state_summary "$dir/edsim.h5" "$n" "$dir/edsim-summary.tsv"; then
    z_edsim=$(awk -v z="$(column "$dir/edsim-summary.tsv" Z)" 'BEGIN { printf "%.4f", z }')
    q6_edsim=$(awk -v q="$(column "$dir/edsim-summary.tsv" Q6)" 'BEGIN { printf "%.4f", q }')
  else
    z_edsim=$(z_of_run "$dir/edsim.h5" "$n")
    q6_edsim=-
  fi
  edsim_collisions=$(h5dump -d /parameters/counters/production_collisions -y -A 0 "$dir/edsim.h5" 2> /dev/null | awk '$1 == "DATA" { getline; print $1; exit }')
  rho=$(awk -v p="$phi" 'BEGIN { print 6 * p / atan2(0, -1) }')
  z_edmd=$(awk -v p="$press" -v r="$rho" 'BEGIN { printf "%.4f", p / r }')
  t_edmd=$(awk -v t="$temperature" 'BEGIN { printf "%.4f", t }')
  edsim_stats=$(stats "${edsim_rates[@]}")
  edmd_stats=$(stats "${edmd_rates[@]}")
  ratio=$(awk -v a="${edsim_stats%%$'\t'*}" -v b="${edmd_stats%%$'\t'*}" 'BEGIN { printf "%.3f", a / b }')
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$phi" "$edsim_stats" "$edmd_stats" "$ratio" \
    "$(printf '%s\n' "${edsim_whole[@]}" | median_of)" "$(printf '%s\n' "${edmd_whole[@]}" | median_of)" \
    "$(printf '%s\n' "${edsim_start[@]}" | median_of)" "$(printf '%s\n' "${edmd_setup[@]}" | median_of)" \
    "${edsim_collisions:--}" "$c" "$z_edsim" "$z_edmd" "$t_edmd" "$z_cs" "$q6_edsim" >> "$table.partial"
  echo "bench: N=$n: edsim ${edsim_stats%%$'\t'*} /s, EDMD ${edmd_stats%%$'\t'*} /s, ratio $ratio; Z edsim $z_edsim, EDMD $z_edmd (CS $z_cs)" >&2
done
mv "$table.partial" "$table"
echo "bench: wrote $table" >&2
