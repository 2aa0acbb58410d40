#!/bin/sh
# Pipeline (run by `make demo`): the walker's clips put on another character, the mannequin (Mixamo
# names under an Armature scaled 0.01, other bone axes, longer legs, bound in a T-pose where the
# walker's arms hang down), then slowed and compressed, and previewed beside the source.
# Usage: pipelines/walker-to-mannequin.sh BIN_DIR OUT_DIR
set -eu
bin=$(cd "$1" && pwd)
out=$2
here=$(dirname "$0")
samples="$here/../samples"
mkdir -p "$out"
PATH="$bin:$PATH"
export PATH
# Every clip of the walker onto the mannequin: the map, the hips scale and each clip's figures on
# stderr (-v) and in a report.
anim-retarget -v --from "$samples/walker.gltf" --report "$out/retarget.json" "$samples/mannequin.gltf" \
  -o "$out/mannequin.glb"
echo "output: $out/mannequin.glb  (anim-retarget: Walk and Wave on the mannequin; map and figures in retarget.json)"
# One clip in a pipe: retargeted, slowed to 1.25 s a cycle, compressed.
anim-retarget --from "$samples/walker.gltf:Walk" --name SlowWalk "$samples/mannequin.gltf" |
  anim-retime --anim SlowWalk --duration 1.25 | anim-compress --quantize -o "$out/mannequin-slow-walk.glb"
echo "output: $out/mannequin-slow-walk.glb  (retargeted | retimed | compressed)"
anim-preview --anim Walk --strip --frames 6 --view side "$out/mannequin.glb" -o "$out/mannequin-walk.png"
echo "preview: $out/mannequin-walk.png  (the mannequin walking, light to dark)"
anim-preview --anim Wave --frames 4 "$out/mannequin.glb" -o "$out/mannequin-wave.png"
echo "preview: $out/mannequin-wave.png  (the walker's arms-down wave on a T-pose character)"
