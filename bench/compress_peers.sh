#!/bin/sh
# anim-compress beside its peers (gltf-transform resample, gltfpack -kn -km): animation bytes, world-space
# error measured by bench/anim-error (libanim's sampler and FK at 240 Hz), and time per file, as two
# markdown tables for docs/compress.md and docs/performance.md.
# Usage: bench/compress_peers.sh BUILD_DIR [ASSETS_DIR]   (ONLY='Fox*' limits the rows to matching names)
#   needs BUILD_DIR/bin/anim-{retime,mix,prune,compress} and BUILD_DIR/bench/anim-error, jq, node;
#   installs the pinned peers (bench/gltf-transform/package.json) with npm ci when missing. Without
#   anim-compress the peers' columns are still measured.
# Inputs: the shared Fox, CesiumMan, RiggedFigure, RecursiveSkeletons and InterpolationTest, each also
# baked at 120 fps (anim-retime --fps 120), and a Fox Walk cycle + Run action mix (anim-mix, only the
# mixed animation kept).
# Errors are the largest node world-position error over every animation, divided by the model size
# (diagonal of the box around every node's rest origin). Bytes: count x element size of the distinct
# accessors a sampler uses. Times: the fastest of RUNS (default 3) runs of one whole process.
# The goal table runs anim-compress at --tolerance = the peer's measured error, or anim-compress's own
# default (1e-4 of the model size) where the peer's is smaller, with and without --quantize, and asks
# for at most half the peer's bytes at an error no larger than that tolerance. Its last two columns run
# --quantize --distance 0: only the node origins bounded, the measure the goal is stated in, which
# leaves the far ends of leaf joints free (their far error is shown).
set -eu
build=$(cd "$1" && pwd)
assets=${2:-$(cd "$(dirname "$0")/../../shared/assets" && pwd)}
here=$(cd "$(dirname "$0")" && pwd)
runs=${RUNS:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
peers="$here/gltf-transform/node_modules/.bin"
if [ ! -x "$peers/gltf-transform" ] || [ ! -x "$peers/gltfpack" ]; then
  (cd "$here/gltf-transform" && npm ci --no-audit --no-fund --silent)
fi
bin="$build/bin"
measure="$build/bench/anim-error"
have_compress=false
[ -x "$bin/anim-compress" ] && have_compress=true

# Runs "$@" RUNS times; prints the fastest wall time in ms. The command's output goes to $work/log.
timed() {
  best=
  i=0
  while [ "$i" -lt "$runs" ]; do
    start=$(date +%s%N)
    "$@" >"$work/log" 2>&1 || { echo "failed: $*" >&2; cat "$work/log" >&2; return 1; }
    end=$(date +%s%N)
    ms=$(((end - start) / 1000000))
    if [ -z "$best" ] || [ "$ms" -lt "$best" ]; then best=$ms; fi
    i=$((i + 1))
  done
  echo "$best"
}

# "BYTES · ERROR · MS ms" for OUT against IN (ERROR relative to the model size); the JSON is kept in OUT.json.
cell() {  # in, out, ms
  "$measure" "$1" "$2" >"$2.json"
  printf '%s B · %s · %s ms' "$(jq .bytes_other "$2.json")" "$(jq '.max_error_relative * 1e6 | round / 1e6' "$2.json" |
    awk '{ printf "%.2g", $1 }')" "$3"
}

inputs="$work/inputs"
mkdir -p "$inputs"
: >"$work/list"
for spec in Fox/glTF-Binary/Fox.glb CesiumMan/glTF-Binary/CesiumMan.glb RiggedFigure/glTF-Binary/RiggedFigure.glb \
  RecursiveSkeletons/glTF-Binary/RecursiveSkeletons.glb InterpolationTest/glTF-Binary/InterpolationTest.glb; do
  name=$(basename "$spec" .glb)
  echo "$name $assets/$spec" >>"$work/list"
done
while read -r name path; do
  "$bin/anim-retime" -q --fps 120 "$path" -o "$inputs/$name@120.glb"
  echo "$name@120fps $inputs/$name@120.glb" >>"$work/list.bakes"
done <"$work/list"
"$bin/anim-mix" --layer Walk:cycle --layer Run:action,start=0.5,fade-in=0.25,fade-out=0.3 --duration 3 \
  "$assets/Fox/glTF-Binary/Fox.glb" | "$bin/anim-prune" --keep-anim mix -o "$inputs/fox-mix.glb"
echo "Fox-mix(Walk+Run) $inputs/fox-mix.glb" >>"$work/list.bakes"
cat "$work/list.bakes" >>"$work/list"

echo "| asset | original | gltf-transform resample | gltfpack -kn -km | anim-compress | anim-compress --quantize |"
echo "|---|---|---|---|---|---|"
: >"$work/goal"
while read -r name path; do
  case "$name" in ${ONLY:-*}) ;; *) continue ;; esac
  out="$work/$name"
  mkdir -p "$out"
  "$measure" "$path" "$path" >"$out/original.json"
  original=$(jq .bytes_original "$out/original.json")
  ms=$(timed "$peers/gltf-transform" resample "$path" "$out/gt.glb")
  gt=$(cell "$path" "$out/gt.glb" "$ms")
  ms=$(timed "$peers/gltfpack" -i "$path" -o "$out/gp.glb" -kn -km)
  gp=$(cell "$path" "$out/gp.glb" "$ms")
  ac="–"
  acq="–"
  if $have_compress; then
    ms=$(timed "$bin/anim-compress" --report "$out/ac.report.json" "$path" -o "$out/ac.glb")
    ac=$(cell "$path" "$out/ac.glb" "$ms")
    ms=$(timed "$bin/anim-compress" --quantize "$path" -o "$out/acq.glb")
    acq=$(cell "$path" "$out/acq.glb" "$ms")
    default_tolerance=$(jq .tolerance "$out/ac.report.json")
    for peer in gt gp; do
      peer_error=$(jq .max_error "$out/$peer.glb.json")
      tolerance=$(awk -v a="$peer_error" -v b="$default_tolerance" 'BEGIN { printf "%.9g", (a > b ? a : b) }')
      "$bin/anim-compress" -q --tolerance "$tolerance" "$path" -o "$out/at-$peer.glb"
      "$bin/anim-compress" -q --quantize --tolerance "$tolerance" "$path" -o "$out/atq-$peer.glb"
      "$bin/anim-compress" -q --quantize --distance 0 --tolerance "$tolerance" "$path" -o "$out/atd-$peer.glb"
      "$measure" "$path" "$out/at-$peer.glb" >"$out/at-$peer.glb.json"
      "$measure" "$path" "$out/atq-$peer.glb" >"$out/atq-$peer.glb.json"
      "$measure" "$path" "$out/atd-$peer.glb" >"$out/atd-$peer.glb.json"
      echo "$name $peer $tolerance $out" >>"$work/goal"
    done
  fi
  echo "| $name | $original B | $gt | $gp | $ac | $acq |"
done <"$work/list"
$have_compress || exit 0

echo
echo "| asset | peer | peer's bytes · error · far error | tolerance | anim-compress | --quantize | best / peer | goal (≤ 1/2) | --quantize --distance 0 · far error | joints only / peer |"
echo "|---|---|---|---|---|---|---|---|---|---|"
while read -r name peer tolerance out; do
  size=$(jq .model_size "$out/original.json")
  peer_name=gltf-transform
  [ "$peer" = gp ] && peer_name=gltfpack
  jq -r --arg name "$name" --arg peer_name "$peer_name" --argjson tolerance "$tolerance" --argjson size "$size" \
    --slurpfile peer "$out/$peer.glb.json" --slurpfile plain "$out/at-$peer.glb.json" \
    --slurpfile quant "$out/atq-$peer.glb.json" --slurpfile joints "$out/atd-$peer.glb.json" -n '
    def rel(e): (e / $size * 1e6 | round / 1e6);
    def fmt(x): "\(x.bytes_other) B · \(rel(x.max_error))";
    # A run counts when its measured error stays within the tolerance (1e-6 of the size: float32 noise).
    def ok(x): x.max_error <= $tolerance + 1e-6 * $size;
    ([$plain[0], $quant[0]] | map(select(ok(.))) | map(.bytes_other) | min) as $best
    | ($best // null) as $b
    | def ratio(x): "\((x / $peer[0].bytes_other * 1000 | round) / 1000)";
    "| \($name) | \($peer_name) | \(fmt($peer[0])) · \(rel($peer[0].far_error)) | \(rel($tolerance)) | \(fmt($plain[0])) | " +
      "\(fmt($quant[0])) | " +
      (if $b == null then "– | missed (error above tolerance)"
       else "\(ratio($b)) | " + (if $b * 2 <= $peer[0].bytes_other then "met" else "missed" end) end) +
      " | \(fmt($joints[0])) · \(rel($joints[0].far_error)) | " +
      (if ok($joints[0]) then ratio($joints[0].bytes_other) else "– (error above tolerance)" end) + " |"'
done <"$work/goal"
