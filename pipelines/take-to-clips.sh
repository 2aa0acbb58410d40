#!/bin/sh
# Pipeline (run by `make demo`): cut the sample take into a walk cycle (found by --find-loop) and a
# wave action, move the walk's travel onto a root node, and preview both.
# Usage: pipelines/take-to-clips.sh BIN_DIR OUT_DIR   (the take: samples/walker_take.gltf, or a third argument)
set -eu
bin=$(cd "$1" && pwd)
out=$2
here=$(dirname "$0")
take=${3:-"$here/../samples/walker_take.gltf"}
mkdir -p "$out"
PATH="$bin:$PATH"
export PATH
# The walk cycles from 1 s to 4 s; the wave follows, 4 s to 5.5 s.
anim-clip -v --find-loop Walk=1:4 --clip Wave=4:5.5,action "$take" \
  | anim-root --extract -v --report "$out/root-motion.json" -o "$out/clips.glb"
echo "output: $out/clips.glb  (Walk: a cycle with its travel on 'root'; Wave: an action)"
anim-info --text "$out/clips.glb" | grep '^animation'
anim-preview --anim Walk --strip --frames 6 --view side "$out/clips.glb" -o "$out/walk.png"
echo "preview: $out/walk.png  (the walk cycle, the root carrying it forward)"
anim-preview --anim Wave --frames 4 "$out/clips.glb" -o "$out/wave.png"
echo "preview: $out/wave.png  (the wave)"
