#!/bin/sh
# Runs every tool with a fixed set of options on every shared asset and writes one manifest line per
# run (exit code, sha256 of the output, stderr): the before/after check of a refactoring that must
# not change output bytes. Usage: tests/golden/outputs.sh BIN_DIR ASSETS_DIR OUT_DIR
# (compare two runs with `diff OUT1/manifest OUT2/manifest`). Not a CTest test: it compares builds.
# The runs are tests/golden/runs.txt; a tool of the build (BIN_DIR/anim-tools.list, written by CMake)
# without a row there stops the script before it runs anything.
set -u
bin=$(cd "$1" && pwd)
assets=$(cd "$2" && pwd)
out=$3
mkdir -p "$out"
here=$(cd "$(dirname "$0")" && pwd)
manifest="$out/manifest"
runs="$here/runs.txt"
if [ -e "$bin/anim-tools.list" ]; then
  missing=0
  while read -r tool; do
    if ! grep -v '^#' "$runs" | awk '{print $2}' | grep -qx "$tool"; then
      echo "outputs.sh: $tool has no run in $runs" >&2
      missing=1
    fi
  done <"$bin/anim-tools.list"
  [ "$missing" = 0 ] || exit 1
fi
: >"$manifest"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {  # run LABEL TOOL ARGS... (input and -o appended by the caller through $in and $ext)
  label=$1; shift
  tool=$1; shift
  o="$work/out$ext"
  [ "$tool" = anim-preview ] && o="$work/out.png"  # it writes PNG only (and refuses -o x.glb)
  rm -rf "$work"/out*
  "$bin/$tool" "$@" "$in" -o "$o" >"$work/stdout" 2>"$work/stderr"
  rc=$?
  sum=-
  if [ -e "$o" ]; then sum=$(cat "$work"/out* "$work/stdout" | sha256sum | cut -c1-16); fi
  err=$(sed "s|$assets/||g; s|$work/||g" "$work/stderr" | tr '\n' '|')
  echo "$rel $label$ext rc=$rc $sum $err" >>"$manifest"
}

find "$assets" \( -name '*.gltf' -o -name '*.glb' \) | sort | while read -r in; do
  rel=${in#"$assets/"}
  # Joints picked from the file: the first joint of the first skin (or node 0), its deepest
  # descendant among the joints (the IK effector), and the first animation's name.
  set -- $(python3 "$here/pick_nodes.py" "$in")
  root=$1 tip=$2
  for ext in .glb .gltf; do
    grep -v '^#' "$runs" | while read -r label tool options; do
      eval "run \"\$label\" \"\$tool\" $options" </dev/null
    done
  done
done
echo "$(wc -l <"$manifest") runs: $manifest"
