#!/bin/sh
# Whole-process timing of anim-import for docs/performance.md: a generated 10-minute 120 fps take of
# a 30-joint skeleton (72 000 frames, bench/make_long_bvh.cpp), imported as it is and resampled to
# 30 fps, beside `cat` of the same file.
# Usage: bench/import.sh BUILD_DIR   (needs hyperfine; BUILD_DIR configured with ANIM_BUILD_BENCHMARKS=ON)
set -eu
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bench/make-long-bvh" 72000 30 120 "$work/long.bvh"
echo "### anim-import, 72 000 frames x 30 joints ($(du -k "$work/long.bvh" | cut -f1) KiB of BVH)"
hyperfine -N --warmup 2 --runs "${RUNS:-10}" --style none --export-markdown "$work/table.md" \
  -n cat "cat $work/long.bvh" \
  -n "anim-import" "$build/bin/anim-import -q $work/long.bvh -o $work/out.glb" \
  -n "anim-import --fps 30" "$build/bin/anim-import -q --fps 30 $work/long.bvh -o $work/out30.glb" >/dev/null
cat "$work/table.md"
