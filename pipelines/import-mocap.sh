#!/bin/sh
# Pipeline (run by `make demo`): import a motion-capture take (BVH, in centimetres) as glTF, resample
# it to 30 fps, compress it, and preview it.
# Usage: pipelines/import-mocap.sh BIN_DIR OUT_DIR   (the take: samples/mocap.bvh, or a third argument)
set -eu
bin=$(cd "$1" && pwd)
out=$2
here=$(dirname "$0")
take=${3:-"$here/../samples/mocap.bvh"}
mkdir -p "$out"
PATH="$bin:$PATH"
export PATH
# The take is in centimetres: anim-import says so on stderr and scales it to metres.
anim-import -v "$take" -o "$out/mocap.glb"
echo "output: $out/mocap.glb  (anim-import: the BVH skeleton as nodes, its 90 frames as one animation)"
anim-info --text "$out/mocap.glb" | grep '^animation'
anim-retime --fps 30 "$out/mocap.glb" | anim-compress --quantize -o "$out/mocap-small.glb"
echo "output: $out/mocap-small.glb  (resampled to 30 fps and compressed)"
anim-preview --strip --frames 6 --view side "$out/mocap.glb" -o "$out/mocap.png"
echo "preview: $out/mocap.png  (the imported take, light to dark)"
