#!/bin/sh
# `make demo`: runs pipelines/slow-walk.sh on the project's sample rig and says where the output went.
# Usage: pipelines/demo.sh BIN_DIR OUT_DIR
set -eu
bin=$(cd "$1" && pwd)
out=$2
mkdir -p "$out"
PATH="$bin:$PATH"
export PATH
here=$(dirname "$0")
sh "$here/slow-walk.sh" "$here/../samples/walker.gltf" "$out/walker-slow.glb"
echo "input:  samples/walker.gltf"
anim-info --text "$here/../samples/walker.gltf" | grep '^animation'
echo "output: $out/walker-slow.glb"
anim-info --text "$out/walker-slow.glb" | grep '^animation'
