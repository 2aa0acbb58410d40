#!/bin/sh
# Pipeline: a slower walk, a wave whose hand starts 0.2 s after the arm, baked at 30 fps, in one pipe.
# Usage: pipelines/slow-walk.sh INPUT OUTPUT   (the anim-tools programs on PATH)
set -eu
in=$1
out=$2
anim-retime --anim Walk --scale 1.25 "$in" \
  | anim-offset --anim Wave --offset 'Hand_*=0.2' \
  | anim-retime --anim Wave --fps 30 -o "$out"
