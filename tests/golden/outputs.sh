#!/bin/sh
# Runs every tool with a fixed set of options on every shared asset and writes one manifest line per
# run (exit code, sha256 of the output, stderr): the before/after check of a refactoring that must
# not change output bytes. Usage: tests/golden/outputs.sh BIN_DIR ASSETS_DIR OUT_DIR
# (compare two runs with `diff OUT1/manifest OUT2/manifest`). Not a CTest test: it compares builds.
set -u
bin=$(cd "$1" && pwd)
assets=$(cd "$2" && pwd)
out=$3
mkdir -p "$out"
here=$(cd "$(dirname "$0")" && pwd)
manifest="$out/manifest"
: >"$manifest"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {  # run LABEL TOOL ARGS... (input and -o appended by the caller through $in and $ext)
  label=$1; shift
  tool=$1; shift
  o="$work/out$ext"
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
    run info anim-info
    run retime1 anim-retime --scale 1
    run retime2 anim-retime --scale 2
    run fps30 anim-retime --fps 30
    run trim anim-retime --trim 0.5:1
    run embedded anim-retime --format embedded
    run nodraco anim-retime --no-draco
    run offset anim-offset --by 0.5 --offset "*=0.25"
    run fk fk-rotate --joint "$root" --angle 50 --axis 0,1,0
    run fk-model fk-rotate --joint "$tip" --angle 120 --space model --anim 0 --at 0.3
    run ik ik-solve --effector "$tip" --target 0.1,0.2,0.3 --target-space model
    run ik-anim ik-solve --effector "$tip" --target 0.1,0.5,0.3 --anim 0 --at 0.2 --order tip-first --chain 2
    run concat track-concat --then 0 --gap 0.2
    run interleave track-concat --then 0 --interleave --name both
    run copy track-copy --from 0 --name copy --joints "*"
    run mirror track-mirror --close 0.3 --name m
    run mirror-lr track-mirror --left-right --name lr
    run mix anim-mix --layer 0 --duration 1.5
    run bake bake-skin
    run bake-t bake-skin --anim 0 --time 0.4 --method dqs
    run bake-frames bake-skin --anim 0 --frames --fps 10
    run prune anim-prune --drop-skins --drop-unused
    run prune-rename anim-prune --keep-anim 0 --rename-anim 0=first
    run compress anim-compress
    run compress-q anim-compress --quantize --tolerance 0.01 --distance 0
    run root anim-root --extract --yaw
    run root-in-place anim-root --in-place --anim 0
    run clip anim-clip --anim 0 --clip a=0:0.5 --keep-take
    run preview anim-preview --anim 0 --frames 4 --size 64x64
    run preview-strip anim-preview --anim 0 --strip --frames 5 --size 256x128
    run preview-apng anim-preview --anim 0 --apng --fps 5 --size 64x64
  done
done
echo "$(wc -l <"$manifest") runs: $manifest"
