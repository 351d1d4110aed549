#!/usr/bin/env bash
# Fuzzes each loader (parameter, scenario, motion, tracking file; the last with the samples CSV;
# the CSV of a logged run)
# for SECONDS seconds with libFuzzer under AddressSanitizer (with leak detection) and
# UndefinedBehaviorSanitizer; docs/reliability.md.
#
#   bash scripts/fuzz.sh SECONDS [TARGET...]      (targets: params scenario motion tracking log; default all)
#
# Needs clang and libclang-rt-14-dev (.ci/run installs them; this script installs nothing).
# Builds in build-fuzz/, runs each target on a fresh copy of fuzz/corpus/<target>/ in
# build-fuzz/run/<target>/ (the committed corpus is never changed), prints per target the
# executions per second, the corpus size and the coverage (cov: edges, ft: features), and exits
# non-zero when any target found a crash, a leak, a timeout or ran out of memory; the input that
# did it is then in build-fuzz/artifacts/<target>/ (to become a file of fuzz/regressions/<target>/).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -lt 1 ] || ! [[ "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: bash scripts/fuzz.sh SECONDS [params|scenario|motion|tracking|log...]" >&2
  exit 2
fi
seconds=$1
shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(params scenario motion tracking log)

for tool in clang++ cmake; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
done

build=build-fuzz
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRICIMAF_WERROR=ON \
  -DRICIMAF_FUZZ=ON -DRICIMAF_BUILD_TESTS=OFF -DRICIMAF_BUILD_EXAMPLES=OFF -DRICIMAF_BUILD_BENCH=OFF \
  -DRICIMAF_BUILD_CLI=OFF >/dev/null
cmake --build "$build" -j2 --target "${targets[@]/#/fuzz_}" >/dev/null

# Limits of one input: 8 KiB (the seeds are at most 2.5 KB; the size cap itself is a unit test),
# 10 s (a hang; an input takes well under 1 ms), 2 GiB of memory.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
summary=()
for t in "${targets[@]}"; do
  run="$build/run/$t"
  art="$build/artifacts/$t"
  rm -rf "$run"
  mkdir -p "$run" "$art"
  cp fuzz/corpus/"$t"/* "$run"/
  seeds=$(ls "$run" | wc -l)
  log="$build/run/$t.log"
  echo "fuzz.sh: $t for ${seconds} s ($seeds seeds)" >&2
  status=0
  dict=fuzz/yaml.dict
  [ "$t" != log ] || dict=fuzz/csv.dict
  "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -dict="$dict" -print_final_stats=1 -artifact_prefix="$art/" "$run" >"$log" 2>&1 || status=$?
  # The last status line ("#N DONE cov: ... ft: ... corp: ...") and the final stats.
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$last")
  corp=$(sed -nE 's/.* corp: ([0-9]+\/[0-9]+[a-zA-Z]*).*/\1/p' <<<"$last")
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log")
  eps=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+)/\1/p' "$log")
  rss=$(sed -nE 's/^stat::peak_rss_mb: *([0-9]+)/\1/p' "$log")
  line=$(printf '%-9s %4s s  exec/s %-6s execs %-10s corpus %-12s cov %-5s ft %-6s peak_rss_mb %s' \
    "$t" "$seconds" "${eps:-?}" "${execs:-?}" "${corp:-?}" "${cov:-?}" "${ft:-?}" "${rss:-?}")
  if [ "$status" -ne 0 ] || grep -qE '^==[0-9]+==ERROR|^SUMMARY: |deadly signal|ALARM: working on the last Unit|out-of-memory' "$log"; then
    failed+=("$t")
    line="$line  FAILED (exit $status; see $log and $art/)"
    grep -E 'ERROR|SUMMARY|fuzz_|ALARM|out-of-memory|artifact' "$log" | head -20 >&2 || true
  fi
  summary+=("$line")
done

echo "fuzz.sh: results (corpus: inputs/bytes after the run; cov: edges; ft: features)"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: no crash, leak, timeout or out-of-memory in ${targets[*]}"
