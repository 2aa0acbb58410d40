#!/bin/sh
# Runs every fuzz target of BUILD_DIR/fuzz from the seed corpus: `run.sh BUILD_DIR time SECONDS`
# (make fuzz: corpora kept in BUILD_DIR/fuzz-corpus and grown) or `run.sh BUILD_DIR runs N`
# (make fuzz-smoke: N new inputs each, scratch corpora). One summary line per target; crash inputs
# go to BUILD_DIR/fuzz-findings/<target>/; exits 1 when any target had a finding.
set -u
build=$1
mode=$2
amount=$3
src=$(cd "$(dirname "$0")" && pwd)
seeds=$build/fuzz-seeds
failed=0
# Leaks and every UBSan report are findings; a report's exit code is not one the targets use.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# One target: its summary line on stdout, exit 1 on a finding.
run_one() {
  target=$1
  name=$(basename "$target")
  case $name in
    fuzz-uri) seed_dir=$seeds/uri; dict= ;;
    fuzz-bvh) seed_dir=$seeds/bvh; dict=-dict=$src/bvh.dict ;;
    fuzz-op-import) seed_dir=$seeds/bvh-op; dict=-dict=$src/bvh.dict ;;
    *) seed_dir=$seeds/doc; dict=-dict=$src/gltf.dict ;;
  esac
  if [ "$mode" = time ]; then
    corpus=$build/fuzz-corpus/$name
    limit=-max_total_time=$amount
  else
    corpus=$build/fuzz-smoke-corpus/$name
    rm -rf "$corpus"
    # A fixed seed: the smoke in CI runs the same inputs every time (same binaries, same corpus).
    limit="-runs=$amount -seed=1"
  fi
  findings=$build/fuzz-findings/$name
  mkdir -p "$corpus" "$findings"
  log=$build/fuzz-logs/$name.log
  start=$(date +%s)
  # -timeout: the issue's hang bound; -rss_limit_mb: an input may not need gigabytes.
  "$target" $limit -timeout=10 -rss_limit_mb=2560 -max_len=1100000 -print_final_stats=1 $dict \
    -artifact_prefix="$findings/" "$corpus" "$seed_dir" > "$log" 2>&1
  status=$?
  seconds=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  cov=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  if [ "$status" -eq 0 ]; then
    echo "$name: ok, ${execs:-?} executions, ${cov:-no coverage line}, ${seconds} s"
    return 0
  fi
  echo "$name: FINDING (exit $status) after ${seconds} s, ${cov:-}; log $log:"
  grep -E 'ERROR: |SUMMARY: |fuzz finding:|runtime error:|Test unit written|#[0-9]+ 0x.* in ' "$log" | head -12 | sed 's/^/  /'
  return 1
}

# FUZZ_JOBS targets at a time (default 2, this project's machines' cores); each writes its summary
# to a file so that lines of parallel targets do not interleave.
jobs=${FUZZ_JOBS:-2}
mkdir -p "$build/fuzz-logs"
running=0
for target in "$build"/fuzz/fuzz-*; do
  [ -x "$target" ] || continue
  name=$(basename "$target")
  ( run_one "$target" > "$build/fuzz-logs/$name.summary" || echo FAILED >> "$build/fuzz-logs/$name.summary" ) &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait
    running=0
  fi
done
wait
for target in "$build"/fuzz/fuzz-*; do
  [ -x "$target" ] || continue
  summary=$build/fuzz-logs/$(basename "$target").summary
  grep -v '^FAILED$' "$summary"
  grep -q '^FAILED$' "$summary" && failed=1
done
exit $failed
