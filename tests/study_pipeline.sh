#!/usr/bin/env bash
# Pipeline tests of the study DAG (the Makefile) on the `ci` preset, in a private output directory.
#   study_pipeline.sh SOURCE_DIR BUILD_DIR CASE
# CASE incremental: a second `make` remakes nothing; changing one run's phi in the preset remakes
#   exactly that run and what depends on it; the report PDF rebuilt from the same inputs is
#   byte-identical, and its pages pass tests/check_report_pages.py (A4, figures beside their headings).
# CASE parallel: -j1 and -j2 give byte-identical tables, which match figures/data-ci.sha256; a
#   table altered by one byte makes `make verify` fail, naming that table.
# CASE methods: the methods preset in miniature (sweeps with outcomes, ladders, starts) and the ci
#   report with its sections: a collapsing state point is recorded as a collapse, the TC model
#   lets it run, and the report shows the sections instead of saying they were not built.
# CASE preset-errors: a bad preset is refused with exit status 2 and a message naming the key.
# CASE checkpoint-config: an interrupted run resumes from its checkpoint while its config stays
#   the same; once the preset changes the run's config, make removes the checkpoint (with a
#   message) and runs it afresh instead of failing on a checkpoint of another config.
set -euo pipefail
src=$1
build=$2
case=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/study-$case-XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
study() {  # study OUT [make arguments...]
  local out=$1; shift
  make -C "$src" --no-print-directory SKIP_BUILD=1 BUILD="$build" OUT="$out" PRESET=ci "$@"
}
# Every file under a directory with its modification time, sorted by name.
stamps() { (cd "$1" && find . -type f -printf '%p %T@\n' | sort); }

case $case in
incremental)
  mkdir -p "$work/presets"
  cp "$src/study/presets/ci.toml" "$src/study/presets/paper.toml" "$work/presets/"
  preset="$work/presets/ci.toml"
  study "$work/out" -j2 PRESET_FILE="$preset" study > "$work/first.log" 2>&1 || { cat "$work/first.log"; fail "first build"; }
  grep -q 'Not built: this report was made without the .methods. preset' "$work/out/ci/report.filled.md" || fail "a report without the methods preset must say so"
  # The pages as a reader sees them: A4, each figure on the page of its heading, captions named as
  # the headings, the engine version and the paper's citation.
  /usr/bin/python3 "$src/tests/check_report_pages.py" "$work/out/ci/report.pdf" || fail "the report's pages (above)"
  stamps "$work/out/ci" > "$work/before"
  study "$work/out" -j2 PRESET_FILE="$preset" study > "$work/second.log" 2>&1 || { cat "$work/second.log"; fail "second build"; }
  stamps "$work/out/ci" > "$work/after"
  if ! diff "$work/before" "$work/after"; then fail "a second make remade the files above"; fi
  if grep -q 'edsim run' "$work/second.log"; then fail "a second make ran a simulation"; fi

  # The report PDF from the same inputs: delete it, make it again, compare bytes.
  cp "$work/out/ci/report.pdf" "$work/report-first.pdf"
  rm "$work/out/ci/report.pdf"
  study "$work/out" PRESET_FILE="$preset" study > "$work/pdf.log" 2>&1 || { cat "$work/pdf.log"; fail "report rebuild"; }
  cmp "$work/report-first.pdf" "$work/out/ci/report.pdf" || fail "the report PDF is not reproducible"
  stamps "$work/out/ci" > "$work/before"

  # One state point's phi changes: only its two replicas and their dependants are remade.
  printf '\n[runs.sheared-050.system]\npacking_fraction = 0.51\n' >> "$preset"
  study "$work/out" -j2 PRESET_FILE="$preset" study > "$work/third.log" 2>&1 || { cat "$work/third.log"; fail "rebuild after the change"; }
  stamps "$work/out/ci" > "$work/after"
  changed=$(join -j1 <(awk '{print $1, $2}' "$work/before") <(awk '{print $1, $2}' "$work/after") | awk '$2 != $3 {print $1}')
  expected=$(printf '%s\n' ./configs/sheared-050-r1.toml ./configs/sheared-050-r2.toml \
    ./runs/sheared-050-r1.h5 ./runs/sheared-050-r2.h5 \
    ./tables/vacf-sheared-050.tsv ./tables/msd-sheared-050.tsv ./tables/q6-sheared-050.tsv \
    ./tables/fit-exp-sheared-050.tsv ./tables/fit-power-sheared-050.tsv \
    ./tables/summary.tsv ./tables/timing.tsv ./tables/parameters.tsv \
    ./figures/exponents.pdf ./figures/exponents.png ./figures/fig3b.pdf ./figures/fig3b.png ./figures/fig4.pdf ./figures/fig4.png \
    ./figures/components.pdf ./figures/components.png ./report.filled.md ./report.pdf | sort)
  if [ "$changed" != "$expected" ]; then
    echo "remade:"; echo "$changed"; echo "expected:"; echo "$expected"
    fail "changing one run's phi remade a different set of files"
  fi
  [ "$(grep -c 'edsim run' "$work/third.log")" = 2 ] || fail "changing one state point's phi ran other than its two replicas"
  grep -q 'packing_fraction = 0.51' "$work/out/ci/configs/sheared-050-r2.toml" || fail "the new phi is not in the config"
  ;;
parallel)
  study "$work/serial" -j1 study > "$work/serial.log" 2>&1 || { cat "$work/serial.log"; fail "make -j1"; }
  study "$work/parallel" -j2 study > "$work/parallel.log" 2>&1 || { cat "$work/parallel.log"; fail "make -j2"; }
  for table in "$work"/serial/ci/tables/*.tsv "$work"/serial/ci/tables/track-*/*.tsv; do
    name=${table#"$work"/serial/ci/tables/}
    case "$name" in timing.tsv | channel-timing.tsv) continue ;; esac   # wall-clock speed: never reproducible
    cmp "$table" "$work/parallel/ci/tables/$name" || fail "table $name differs between -j1 and -j2"
  done
  study "$work/parallel" verify > "$work/verify.log" 2>&1 || { cat "$work/verify.log"; fail "the ci tables do not match figures/data-ci.sha256"; }
  # One byte of one table altered: verify must fail and name it.
  table="$work/parallel/ci/tables/q6-sheared-050.tsv"
  printf 'x' | dd of="$table" bs=1 seek=$(( $(stat -c %s "$table") / 2 )) conv=notrunc status=none
  if study "$work/parallel" verify > "$work/altered.log" 2>&1; then fail "verify passed with an altered table"; fi
  grep -q 'tables/q6-sheared-050.tsv: FAILED' "$work/altered.log" || { cat "$work/altered.log"; fail "verify did not name the altered table"; }
  ;;
methods)
  mkdir -p "$work/presets"
  cp "$src/study/presets/methods.toml" "$work/presets/methods-full.toml"
  cat > "$work/presets/methods.toml" <<'TOML'
base = "methods-full.toml"
[defaults.system]
particles = 108
[defaults.run]
equilibration = 50.0
production = 200.0
[sweeps.stability.vary]
e = { key = "dynamics.restitution", values = [0.3, 0.9] }
phi = { key = "system.packing_fraction", values = [0.3, 0.59] }
[[sweeps.ladder-elastic.vary]]
n = { key = "system.particles", values = [108, 256] }
prod = { key = "run.production", values = [100.0, 300.0] }
[[sweeps.ladder-elastic.vary]]
n = { key = "system.particles", values = [108] }
prod = { key = "run.production", values = [600.0] }
[sweeps.ladder-sheared.vary]
n = { key = "system.particles", values = [108, 256] }
prod = { key = "run.production", values = [100.0, 300.0] }
[sweeps.ladder-correlators.vary]
prod = { key = "run.production", values = [100.0, 300.0] }
TOML
  for run in elastic-056-compressed elastic-059-compressed elastic-056-fcc elastic-059-fcc; do
    printf '[runs.%s.run]\nequilibration = 20.0\nproduction = 300.0\n' "$run" >> "$work/presets/methods.toml"
  done
  study "$work/out" -j2 PRESET=methods PRESET_FILE="$work/presets/methods.toml" study > "$work/methods.log" 2>&1 ||
    { cat "$work/methods.log"; fail "the methods preset"; }
  stability="$work/out/methods/tables/stability.tsv"
  grep -q $'^stability-e0.3-phi0.59-tc0.0\t.*\tcollapse\t' "$stability" || { cat "$stability"; fail "e = 0.3, phi = 0.59 without TC did not collapse"; }
  grep -q $'^stability-e0.3-phi0.59-tc1e-04\t.*\tsteady\t' "$stability" || { cat "$stability"; fail "the TC model did not let e = 0.3, phi = 0.59 run on"; }
  grep -q 'inelastic collapse' "$work/out/methods/outcomes/stability-e0.3-phi0.59-tc0.0.txt" || fail "the outcome lacks the engine's message"
  grep -q $'^ladder-elastic-n108-prod600.0\telastic\t108\t600' "$work/out/methods/tables/cost_error.tsv" ||
    { cat "$work/out/methods/tables/cost_error.tsv"; fail "the ladder's second grid is not in the cost-error table"; }
  for figure in stability cost_error starts; do
    [ -s "$work/out/methods/figures/$figure.pdf" ] || fail "figure $figure of the methods preset is missing"
  done
  study "$work/out" -j2 SHOWN=methods study > "$work/report.log" 2>&1 || { cat "$work/report.log"; fail "the ci report with methods"; }
  filled="$work/out/ci/report.filled.md"
  grep -q 'Not built: this report was made without the .methods. preset' "$filled" && fail "the report says the methods sections were not built"
  grep -q 'Not built: this report was made without the .tails. preset' "$filled" || fail "the report does not say the tails section was not built"
  grep -q 'figures/stability.pdf' "$filled" || fail "the report does not show the stability map"
  grep -q 'figures/cost_error.pdf' "$filled" || fail "the report does not show the cost-error chart"
  ;;
preset-errors)
  edpreset="$build/study/edpreset"
  expect_error() {  # expect_error TEXT-IN-MESSAGE PRESET-BODY
    printf '%s\n' "$2" > "$work/bad.toml"
    set +e
    "$edpreset" "$work/bad.toml" "$work/out" 2> "$work/err"
    status=$?
    set -e
    [ "$status" = 2 ] || fail "edpreset gave status $status, not 2, for: $2"
    grep -q -- "$1" "$work/err" || { cat "$work/err"; fail "the message does not name '$1'"; }
    [ ! -e "$work/out/preset.mk" ] || fail "a refused preset wrote preset.mk"
  }
  good_fits='[fits]
elastic_tail = [0.3, 3.0]
sheared_tail_below = 0.1'
  expect_error "colour" "colour = 1
[runs.a]
run.seed = 1
$good_fits"
  expect_error "must list at least one run" "$good_fits"
  expect_error "figures.fig3a.sets names a set" "[runs.a]
run.seed = 1
[figures.fig3a]
sets = [\"b\"]
tables = [\"vacf\"]
$good_fits"
  expect_error "fits.elastic_tail" "[runs.a]
run.seed = 1
[fits]
elastic_tail = [3.0, 0.3]
sheared_tail_below = 0.1"
  expect_error "no such preset file" "base = \"missing.toml\"
[runs.a]
run.seed = 1"
  expect_error "bad.toml:" "[runs.a
run.seed = 1"
  expect_error "run name" "[runs.\"a b\"]
run.seed = 1
$good_fits"
  channel='[runs.c]
scene = { geometry = "channel" }
sample.correlator = "off"'
  expect_error "tracks.t.set must name a set of" "[runs.a]
run.seed = 1
[tracks.t]
set = \"a\"
$good_fits"
  expect_error "tracks.t.colour is not a track setting" "$channel
[tracks.t]
set = \"c\"
colour = 1"
  expect_error "tracks.t.layers must be a whole number" "$channel
[tracks.t]
set = \"c\"
layers = 0"
  expect_error "which track t does not write" "$channel
[tracks.t]
set = \"c\"
layers = 3
[figures.f]
tracks = [\"t\"]
track_tables = [\"psi-layer-3\"]"
  expect_error "needs both tracks and track_tables" "$channel
[tracks.t]
set = \"c\"
[figures.f]
tracks = [\"t\"]"
  expect_error "sweeps.s.ladder must be true or false" "[sweeps.s]
ladder = \"yes\"
vary.n = { key = \"system.particles\", values = [108] }
$good_fits"
  expect_error "repeats run s-n108" "[[sweeps.s.vary]]
n = { key = \"system.particles\", values = [108, 256] }
[[sweeps.s.vary]]
n = { key = \"system.particles\", values = [108] }
$good_fits"
  # make all builds the presets a report shows beside its own: the paper preset's plan (make -n,
  # nothing run) must hold the methods preset's runs. (A rule read before the preset's fragment
  # once saw no `shows` and built paper alone.)
  make -C "$src" --no-print-directory -n SKIP_BUILD=1 BUILD="$build" OUT="$work/plan" PRESET=paper results-with-shown \
    > "$work/plan.log" 2>&1 || { tail -20 "$work/plan.log"; fail "make -n results-with-shown"; }
  grep -q "edsim run $work/plan/methods/configs/" "$work/plan.log" || fail "make all would not build the methods preset the paper shows"
  grep -q "edsim run $work/plan/paper/configs/" "$work/plan.log" || fail "make all would not build the paper preset itself"
  ;;
checkpoint-config)
  mkdir -p "$work/presets"
  cp "$src/study/presets/ci.toml" "$src/study/presets/paper.toml" "$work/presets/"
  preset="$work/presets/ci.toml"
  # sheared-050 is a set of replicas; the first stands for all.
  run="$work/out/ci/runs/sheared-050-r1.h5"
  # A long run with frequent checkpoints, interrupted (SIGTERM to its own pid) once it has one.
  cp "$src/study/presets/ci.toml" "$work/presets/ci-long.toml"
  printf '\n[runs.sheared-050.run]\nproduction = 1e7\ncheckpoint_interval = 20.0\n' >> "$work/presets/ci-long.toml"
  cp "$work/presets/ci-long.toml" "$preset"
  "$build/study/edpreset" "$preset" "$work/out/ci" || fail "edpreset on the long preset"
  mkdir -p "$work/out/ci/runs"
  "$build/engine/edsim" run "$work/out/ci/configs/sheared-050-r1.toml" -o "$run" 2> "$work/edsim.log" &
  pid=$!
  for _ in $(seq 600); do [ -e "$run.checkpoint" ] && break; sleep 0.1; done
  kill -TERM "$pid"
  status=0; wait "$pid" || status=$?
  [ "$status" = 130 ] || { cat "$work/edsim.log"; fail "the interrupted run gave status $status, not 130"; }
  [ -e "$run.checkpoint" ] || fail "the interrupted run left no checkpoint"

  # The config unchanged: the checkpoint is kept and resumed (LAUNCH=echo shows the command only).
  study "$work/out" PRESET_FILE="$preset" LAUNCH=echo "$run" > "$work/same.log" 2>&1 || { cat "$work/same.log"; fail "make with the same config"; }
  grep -q 'starting the run over' "$work/same.log" && { cat "$work/same.log"; fail "a checkpoint of the same config was removed"; }
  grep -q -- '^[^ ]*edsim run .* --resume$' "$work/same.log" || { cat "$work/same.log"; fail "the run did not resume from its checkpoint"; }
  [ -e "$run.checkpoint" ] || fail "the checkpoint of an unchanged config is gone"

  # The preset changes the run's config: the old checkpoint goes, the run starts over and completes.
  sleep 1
  cp "$src/study/presets/ci.toml" "$preset"
  study "$work/out" PRESET_FILE="$preset" "$run" > "$work/changed.log" 2>&1 || { cat "$work/changed.log"; fail "make after the config changed"; }
  [ "$(grep -c "sheared-050-r1.h5.checkpoint: older than .*configs/sheared-050-r1.toml" "$work/changed.log")" = 1 ] ||
    { cat "$work/changed.log"; fail "no one-line message about the checkpoint of another config"; }
  [ -e "$run" ] || fail "the run file is missing"
  [ ! -e "$run.checkpoint" ] || fail "the checkpoint of the earlier config is still there"
  ;;
*) fail "unknown case $case" ;;
esac
echo "study $case: ok"
