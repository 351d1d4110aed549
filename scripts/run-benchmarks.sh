#!/usr/bin/env bash
# Builds the benchmark (Release) and writes docs/performance.md: machine, compiler and flags,
# per-call costs, bench10 with both integrators, the work-precision table, the whole ricimaf-sim
# process on bench10, and the firmware size. Usage: bash scripts/run-benchmarks.sh [build-dir]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
cd "$root"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j2 --target ricimaf-bench ricimaf-sim > /dev/null
bench=$build/bench/ricimaf-bench
sim=$build/src/cli/ricimaf-sim
P=data/params.yaml
S=examples/scenarios/bench10.yaml
out=docs/performance.md
{
  echo "# Performance"
  echo
  echo "Written by \`bash scripts/run-benchmarks.sh\` on $(date -u +%Y-%m-%d)."
  echo
  echo "- machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(free -g | awk '/Mem:/ {print $2}') GiB"
  echo "- compiler: $(g++ --version | head -1); flags: CMake Release (-O3 -DNDEBUG for the benchmark)"
  echo "- times are medians of repeated runs in one process (wall clock); the machines are shared and noisy: read ratios more than absolute figures"
  echo
  echo "## Per call (\`ricimaf-bench percall\`)"
  echo
  "$bench" percall --repeat 15
  echo
  echo "## bench10, whole integration (\`ricimaf-bench simulate ... --repeat 21\`)"
  echo
  echo "Every output row (0.01 s) computed with multipliers and loads, no I/O. Final position error against the rk path at rtol 1e-12."
  echo
  for spec in "ida 1e-8 1e-10" "rk 1e-8 1e-10" "rk 1e-5 1e-7" "rk 1e-6 1e-8"; do
    set -- $spec
    echo "\`ricimaf-bench simulate --params $P --scenario $S --integrator $1 --rtol $2 --atol $3 --repeat 21\`:"
    echo
    echo '```'
    "$bench" simulate --params $P --scenario $S --integrator "$1" --rtol "$2" --atol "$3" --repeat 21
    echo '```'
    echo
  done
  echo "## Work-precision, bench10 (\`ricimaf-bench work-precision\`, atol = rtol / 100)"
  echo
  "$bench" work-precision --params $P --scenario $S --repeat 7
  echo
  echo "## The whole ricimaf-sim process on bench10, CSV to a file (median of 21 runs)"
  echo
  for integ in ida rk; do
    ms=$(/usr/bin/python3 - "$sim" "$integ" <<'PY'
import subprocess, sys, time, statistics
sim, integ = sys.argv[1], sys.argv[2]
ts = []
for _ in range(21):
    a = time.perf_counter()
    subprocess.run([sim, "simulate", "--params", "data/params.yaml", "--scenario", "examples/scenarios/bench10.yaml",
                    "--integrator", integ, "--output", "/tmp/ricimaf-bench10.csv", "--quiet"], check=True)
    ts.append((time.perf_counter() - a) * 1e3)
print(f"{statistics.median(ts):.2f}")
PY
)
    echo "- \`ricimaf-sim simulate --params $P --scenario $S --integrator $integ --output FILE\`: $ms ms"
  done
  echo
  if command -v arm-none-eabi-size > /dev/null && [ -f build-fw/ricimaf-fw.elf ]; then
    echo "## Firmware (Cortex-M4F, \`arm-none-eabi-size build-fw/ricimaf-fw.elf\`)"
    echo
    echo '```'
    arm-none-eabi-size build-fw/ricimaf-fw.elf
    echo '```'
  fi
  echo
  echo "## Reading these figures"
  echo
  echo "Runs of this script minutes apart on the same machine differed by up to 2x (the machine is"
  echo "shared; \\`perf stat\\` and callgrind instruction counts are the stable measures, see docs/ida.md)."
  echo "Ranges seen on 2026-12-13 over several runs: IDA bench10 at rtol 1e-8 3.6-5.5 ms; rk at rtol"
  echo "1e-5 0.48-0.69 ms; the reduced ODE right-hand side 55-95 ns; inverse dynamics 97-133 ns; one"
  echo "DAE residual 88-128 ns; one DAE Jacobian 327-670 ns; the whole ricimaf-sim process 11-15 ms (IDA)"
  echo "and 5.5-9 ms (rk), of which ~1.4 ms is process start-up."
} > "$out"
echo "wrote $out" >&2
