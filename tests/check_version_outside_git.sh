#!/usr/bin/env bash
# Outside a git checkout (a tarball, a copied tree) the version still names the code: "src-" and a
# hash of the sources, which changes when any of them changes, so that a checkpoint is refused by
# an engine built from other code. Runs common/version.cmake on a copy of engine/ and common/.
set -euo pipefail
source_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tree"
cp -r "$source_dir/engine" "$source_dir/common" "$source_dir/CMakeLists.txt" "$work/tree/"
version_of() {
  cmake -DSOURCE_DIR="$work/tree" -DOUTPUT="$work/version.cpp" "-DPATHS=engine|common|CMakeLists.txt" \
        -DHEADER=version.hpp -DFUNCTION=edmd::engine_version -P "$source_dir/common/version.cmake"
  sed -n 's/.*return "\(.*\)";.*/\1/p' "$work/version.cpp"
}
first=$(version_of)
case "$first" in
  src-????????????????) ;;
  *) echo "outside git the version is '$first', not src- and 16 hex digits" >&2; exit 1 ;;
esac
[ "$(version_of)" = "$first" ] || { echo "the version of unchanged sources changed" >&2; exit 1; }
echo "// one more line" >> "$work/tree/engine/kernels.hpp"
second=$(version_of)
[ "$second" != "$first" ] || { echo "a changed source kept the version $first" >&2; exit 1; }
echo "outside git: $first, and $second after a change to engine/kernels.hpp"
