#!/bin/sh
# Whole-process timings for docs/performance.md: anim-tools pipe stages beside `cat`, a plain
# tinygltf round trip and `gltf-transform copy`, measured in one hyperfine run per input.
# Usage: bench/tools.sh BUILD_DIR [ASSETS_DIR]   (needs hyperfine; installs gltf-transform with npm ci)
set -eu
build=$(cd "$1" && pwd)
assets=${2:-$(cd "$(dirname "$0")/../../shared/assets" && pwd)}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ ! -x "$here/gltf-transform/node_modules/.bin/gltf-transform" ]; then
  (cd "$here/gltf-transform" && npm ci --no-audit --no-fund --silent)
fi
gt="$here/gltf-transform/node_modules/.bin/gltf-transform"
"$build/bench/make-large-skinned" "$assets/CesiumMan/glTF-Binary/CesiumMan.glb" 13 "$work/large.glb"

run() {  # name, input
  echo "### $1 ($(du -k "$2" | cut -f1) KiB)"
  hyperfine -N --warmup 5 --runs "${RUNS:-50}" --style none --export-markdown "$work/table.md" \
    -n cat "cat $2" \
    -n "tinygltf load+write" "$build/bench/tinygltf-roundtrip $2 $work/tg.glb" \
    -n "anim-retime --scale 1" "$build/bin/anim-retime --scale 1 $2 -o $work/out.glb" \
    -n "anim-offset --by 0.5" "$build/bin/anim-offset --by 0.5 $2 -o $work/out.glb" \
    -n "anim-info" "$build/bin/anim-info $2 -o $work/info.json" \
    -n "gltf-transform copy" "$gt copy $2 $work/gt.glb" >/dev/null
  cat "$work/table.md"
  echo
}
run "CesiumMan.glb" "$assets/CesiumMan/glTF-Binary/CesiumMan.glb"
run "RecursiveSkeletons.glb (1 MB of JSON)" "$assets/RecursiveSkeletons/glTF-Binary/RecursiveSkeletons.glb"
run "CesiumMan x14 (a 5 MB skinned GLB made by make-large-skinned)" "$work/large.glb"
echo "### start-up"
hyperfine -N --warmup 5 --runs "${RUNS:-50}" --style none --export-markdown "$work/table.md" \
  "$build/bin/anim-retime --version" >/dev/null
cat "$work/table.md"
