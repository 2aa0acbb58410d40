#!/bin/sh
# `make demo`: runs the pipelines on the project's sample rig, draws a preview of each output and says
# where they all went.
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
anim-compress --quantize -v "$out/walker-reach.glb" -o "$out/walker-reach-small.glb"
echo "output: $out/walker-reach-small.glb  (anim-compress --quantize: keys removed within 1e-4 of the model's size)"
# A picture beside each output (anim-preview): a sheet of the slow walk, the reach as an onion-skin
# strip seen from the side, the posed mesh.
anim-preview --anim Walk --frames 8 "$out/walker-slow.glb" -o "$out/walker-slow.png"
echo "preview: $out/walker-slow.png  (anim-preview: 8 poses of Walk)"
anim-preview --anim walk_reach --strip --frames 9 --view side "$out/walker-reach.glb" -o "$out/walker-reach.png"
echo "preview: $out/walker-reach.png  (anim-preview --strip: walk_reach, light to dark over 2 s)"
anim-preview --anim walk_reach --frames 1 --mesh "$out/walker-reach-posed.glb" -o "$out/walker-reach-posed.png"
echo "preview: $out/walker-reach-posed.png  (anim-preview --mesh: the baked mesh)"
# The sample take cut into a walk cycle and a wave, the walk's travel on a root node, both previewed.
echo "input:  samples/walker_take.gltf"
sh "$here/take-to-clips.sh" "$bin" "$out/take"
# A motion-capture take (samples/mocap.bvh, made by make-sample-rig --bvh) imported into the pipes.
echo "input:  samples/mocap.bvh"
sh "$here/import-mocap.sh" "$bin" "$out/mocap"
# The walker's clips on another skeleton (samples/mannequin.gltf, made by make-sample-rig --mannequin).
echo "input:  samples/mannequin.gltf"
sh "$here/walker-to-mannequin.sh" "$bin" "$out/retarget"
