# Helpers shared by bench/engine.sh and bench/reference.sh (sourced, not run).
# shellcheck shell=bash

# median_of: the median of the numbers on standard input, one a line.
median_of() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# column TABLE NAME: the value of column NAME in the first row of an edstat table ('#' notes, a
# header row of names, rows), "-" when the table has no such column.
column() {
  awk -F'\t' -v name="$2" '/^#/ { next } !header { for (i = 1; i <= NF; i++) if ($i == name) k = i; header = 1; next }
    { print (k ? $k : "-"); exit }' "$1"
}

# pick LINE SED_EXPRESSION: the number the expression's \1 picks out of edsim's summary line
# ("... N collisions in X s (R /s; production P /s; start S s), ..."); an error if there is none.
pick() {
  local value
  value=$(sed -nE "s/$2/\1/p" <<< "$1")
  if ! [[ $value =~ ^[0-9.eE+-]+$ ]]; then
    echo "bench: no number for /$2/ in edsim's summary line: $1" >&2
    exit 1
  fi
  echo "$value"
}

# z_of_run RUN.h5 N: Z = P/(rho T) of the production phase, P the trace/3 of its pressure tensor,
# read with h5dump (what edstat summary's Z is, without the rest of the summary).
z_of_run() {
  h5dump -A 0 -y -w 0 -m %.17g -d /results/production/pressure_tensor -d /results/production/temperature \
    -d /results/production/volume "$1" |
    awk -v n="$2" '/DATA \{/ { inside = 1; next } inside && /\}/ { inside = 0; next }
      inside { gsub(/,/, ""); v[++k] = $1 }
      END { if (k != 11) { print "bench: z_of_run: unexpected h5dump output" > "/dev/stderr"; exit 1 }
            printf "%.4f\n", (v[1] + v[5] + v[9]) / 3 * v[11] / (n * v[10]) }'
}

# state_summary RUN.h5 N OUT.tsv: `edstat summary RUN.h5 -o OUT.tsv` within SUMMARY_BUDGET seconds
# (uses the caller's $edstat and $summary_budget). An edstat whose Q6 runs over all pairs takes
# over ten minutes at N = 256000 and hours at 10^6: when the summary runs out of time, status 1,
# and no summary is tried again at that N or above. Any other failure of edstat stops the bench.
summary_slow_from=0
state_summary() {
  if [ "$summary_slow_from" -gt 0 ] && [ "$2" -ge "$summary_slow_from" ]; then return 1; fi
  local status=0
  # shellcheck disable=SC2154  # edstat and summary_budget are the caller's
  timeout "$summary_budget" "$edstat" summary "$1" -o "$3" || status=$?
  if [ "$status" -eq 0 ]; then return 0; fi
  if [ "$status" -eq 124 ]; then
    summary_slow_from=$2
    echo "bench: N=$2: edstat summary ran out of its SUMMARY_BUDGET of $summary_budget s; no more summaries from this N on" >&2
    return 1
  fi
  echo "bench: edstat summary of $1 failed with status $status" >&2
  exit "$status"
}
