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
  for spec in "ida 1e-8 1e-10" "ida 1e-8 1e-10 --interpolate" "rk 1e-8 1e-10" "rk 1e-5 1e-7" "rk 1e-6 1e-8"; do
    set -- $spec
    echo "\`ricimaf-bench simulate --params $P --scenario $S --integrator $1 --rtol $2 --atol $3 --repeat 21 ${4:-}\`:"
    echo
    echo '```'
    "$bench" simulate --params $P --scenario $S --integrator "$1" --rtol "$2" --atol "$3" --repeat 21 ${4:-}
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
  cat <<'TEXT'
## Reading these figures

Runs of this script minutes apart on the same machine differed by up to 2x (the machine is
shared; callgrind instruction counts are the stable measure, `perf stat` has no hardware counters
on this virtual machine). The ranges below were seen on 2026-12-13 over several runs.

## Where the whole-process time goes (bench10)

`ricimaf-sim --version` alone takes 1.3-1.4 ms here (a bare `/bin/true` 0.8 ms); it took 2.2 ms
before ricimaf-sim linked the static yaml-cpp, SUNDIALS and libstdc++ archives Debian ships
(`RICIMAF_STATIC_SIM`, on by default: the dynamic loader's symbol lookups were ~2 M instructions).
The same run with one output row takes 2.6 ms: the rest of the start is yaml-cpp reading the two
small YAML files (2.9 M instructions, 2.3 M of them for the 2.5 KB commented parameter file).

Of the 28.5 M instructions of the rk run (callgrind), 15.1 M (53 %) are libstdc++'s
`__floating_to_chars_shortest`: the 29 shortest-round-trip numbers per row that INTERFACE.md
requires, ~520 instructions each, 29 029 of them. The rows are therefore formatted and written by
two writer threads, in order, through a bounded queue of 64-row chunks, while the integration goes
on (src/cli/row_sink.hpp): median 8.8 ms with the formatting in the main thread, 5.9-6.2 ms with
one writer, 5.5-5.8 ms with two. Tried and dropped: building the plain `to_chars` text from the
shortest scientific form (byte-identical on 14 M test values, but 87-97 ns a number against
65-73 ns for the plain call). The 5 ms target for the rk process is met on the best runs (minimum
4.4 ms) but not by the median (5.5-5.8 ms); the IDA process (10.5-11 ms) meets its 15 ms.

The phases of one rk run (timestamps from the start of `main`'s translation unit, five runs):
the command line parsed at 0.15-0.2 ms; the two YAML files read and the model set up by
0.6-0.95 ms; the output file opened by +0.12 ms when it is new, +0.55 ms when an existing 0.5 MB
CSV has to be truncated (the benchmark overwrites the same file each time, so it pays this); the
1001 rows computed and handed over in 2.1-2.9 ms, bound by the formatting (the main thread waits
for queue space: ~0.8 ms of integration and rows against ~2.8 ms of `to_chars` on two cores);
the writers done 0.2-0.3 ms later. Before all that, `exec` and the static initialisation take
the ~1 ms that separate `--version` from `/bin/true`.

## Where the DAE Jacobian's time goes

`dae_jacobian_to` writes the 19x19 matrix in place (into IDA's own matrix: no copy, and IDA's
zeroing before each call is switched off because every entry is written; tested with a NaN-filled
matrix), column by column with its zero runs: ~2750 instructions a call (was ~3000-3680 returning
a zeroed matrix by value), 327-381 ns against the 300 ns target (missed by ~10 %). What is left:
the two-sided rotation R^T K R of the 7x7 velocity block and the 5x7 and 7x5 blocks (~340
instructions), the 7x7 block updates of the gyroscopic terms, and the two `sincos` (~200). A
dense M_b x instead of the sparse `body_mass_times` was tried: 3270 instructions, slower (odd
7-element columns vectorise badly). On bench10 the Jacobian is evaluated ~180 times interpolating
and ~1100 times stopping at the outputs, 0.06-0.4 ms of the run; the linear solver's factorisation
(12x12 after eliminating the q rows, docs/ida.md) costs more.
TEXT
} > "$out"
echo "wrote $out" >&2
