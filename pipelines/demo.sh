#!/bin/sh
# `make demo`: runs the pipelines on the project's sample rig and says where the outputs went.
# Usage: pipelines/demo.sh BIN_DIR OUT_DIR
set -eu
bin=$(cd "$1" && pwd)
out=$2
mkdir -p "$out"
PATH="$bin:$PATH"
export PATH
here=$(dirname "$0")
sample="$here/../samples/walker.gltf"
echo "input:  samples/walker.gltf"
anim-info --text "$sample" | grep '^animation'
sh "$here/slow-walk.sh" "$sample" "$out/walker-slow.glb"
echo "output: $out/walker-slow.glb  (pipelines/slow-walk.sh: slower walk, delayed hand, wave at 30 fps)"
anim-info --text "$out/walker-slow.glb" | grep '^animation'
sh "$here/reach-while-walking.sh" "$sample" "$out/walker-reach.glb" "$out/walker-reach-posed.glb"
echo "output: $out/walker-reach.glb  (pipelines/reach-while-walking.sh: IK reach mixed over the walk)"
anim-info --text "$out/walker-reach.glb" | grep '^animation'
echo "output: $out/walker-reach-posed.glb  (the mesh posed at 1.1 s of walk_reach, skin baked)"
