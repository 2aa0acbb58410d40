#!/bin/sh
# Pipeline: an IK-generated reach (ik-solve) played as an action over the walk cycle, mixed and baked
# into one animation (anim-mix), then the skinned mesh posed at one instant of it (bake-skin).
# Usage: pipelines/reach-while-walking.sh INPUT MIXED.glb POSED.glb   (the anim-tools programs on PATH)
set -eu
in=$1
mixed=$2
posed=$3
ik-solve --effector Hand_R --target 0.3,1.5,0.4 --duration 0.8 --name Reach "$in" \
  | anim-mix --layer Walk:cycle --layer Reach:action,start=0.5,fade-in=0.2,fade-out=0.2 \
      --duration 2 --name walk_reach -o "$mixed"
bake-skin --anim walk_reach --time 1.1 "$mixed" -o "$posed"
