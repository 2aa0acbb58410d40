#!/bin/sh
# Pipeline: the Fox walks, then runs, and the two are closed into one cycle that loops back to the walk.
# Usage: pipelines/fox-walk-run-cycle.sh INPUT OUTPUT   (INPUT: Fox.glb or Fox.gltf; the anim-tools programs on PATH)
set -eu
in=$1
out=$2
track-concat --anim Walk --then Run --name WalkRun "$in" \
  | track-mirror --anim WalkRun --close 0.25 -o "$out"
