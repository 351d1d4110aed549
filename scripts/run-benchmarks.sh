#!/usr/bin/env bash
# Builds the benchmark (Release) and writes docs/performance.md: machine, compiler and flags,
# per-call costs, bench10 with both integrators, the work-precision table, the whole ricimaf-sim
# process on bench10, the firmware size, and the closed-loop tracking runs (#13).
# Usage: bash scripts/run-benchmarks.sh [build-dir]
# With RICIMAF_BENCH_SECTION=track only the closed-loop tracking section is printed (to stdout).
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
# The Python section (bench/python_sweep.py, written by hand from its output) is kept as it is.
python_section=$(sed -n '/^## Python: sweeps of bench10/,$p' "$out" 2>/dev/null || true)

# The closed-loop tracking section (#13): a 20 s lemniscate at 1 kHz control, each drive, both
# integrators, then IDA's work against its error for the torque drive's restarts.
track_section() {
  echo "## Closed-loop tracking (\`ricimaf-bench track\`, #13)"
  echo
  echo "Written by \`bash scripts/run-benchmarks.sh\` (or \`RICIMAF_BENCH_SECTION=track bash scripts/run-benchmarks.sh\` for this section alone) on $(date -u +%Y-%m-%d), the machine and build above."
  echo "A 20 s lemniscate at 1 kHz control (20 000 samples, each an event of the integration), rows every 0.01 s computed with multipliers and loads, no I/O; \`ricimaf-sim track\`'s integrator settings. The tracking error is |p_d - p| over the second half; the last line compares the final position with the rk path at rtol 1e-11."
  echo
  for spec in "torque rk 1e-8 1e-10 21" "stepper rk 1e-8 1e-10 21" "torque rk 1e-6 1e-8 21" "stepper rk 1e-6 1e-8 21" \
              "torque ida 1e-8 1e-10 5" "stepper ida 1e-8 1e-10 5" "torque ida 1e-6 1e-8 5" "stepper ida 1e-6 1e-6 5"; do
    set -- $spec
    local T=examples/tracking/lemniscate_kanayama_$1.yaml
    echo "\`ricimaf-bench track --params $P --tracking $T --integrator $2 --rtol $3 --atol $4 --repeat $5\`:"
    echo
    echo '```'
    "$bench" track --params $P --tracking "$T" --integrator "$2" --rtol "$3" --atol "$4" --repeat "$5"
    echo '```'
    echo
  done
  echo "IDA on the torque drive, exact angles (\`--exact-angles\`: with encoder counts two runs agree only to a count's effect), one run each: the default (the step history rebuilt at every sample, \`ida::Options::rebuild_history_at_events\`) against a restart at every sample (\`--ida-restart\`) with the estimated first step or IDA's own (\`--ida-own-restart-step\`):"
  echo
  echo "| at a sample | rtol / atol | time [ms] | steps | final position against rk 1e-11 [m] | tracking error, second half [m] |"
  echo "|---|---|---|---|---|---|"
  for spec in "rebuilt 1e-6 1e-8" "rebuilt 1e-8 1e-10" "rebuilt 1e-10 1e-12" "restart,estimated 1e-6 1e-8" \
              "restart,estimated 1e-8 1e-10" "restart,IDA's 1e-4 1e-6" "restart,IDA's 1e-8 1e-10"; do
    set -- $spec
    local flag="" label="history rebuilt"
    [ "$1" = "restart,estimated" ] && flag=--ida-restart && label="restart, estimated first step"
    [ "$1" = "restart,IDA's" ] && flag="--ida-restart --ida-own-restart-step" && label="restart, IDA's first step"
    "$bench" track --params $P --tracking examples/tracking/lemniscate_kanayama_torque.yaml --integrator ida \
      --rtol "$2" --atol "$3" --repeat 1 --exact-angles $flag |
      awk -v m="$label" -v r="$2 / $3" '/integration_ms_median/ {t=$2} /^steps:/ {s=$2} /final_position_difference/ {d=$2} /max_tracking_error_second_half/ {e=$2}
        END {printf "| %s | %s | %.1f | %d | %s | %s |\n", m, r, t, s, d, e}'
  done
  echo
  cat <<'TEXT'
Where the time goes (issue #13's targets: rk <= 10 ms, IDA <= 200 ms). The rk path's floor is one
Dormand-Prince step per period: 7 right-hand sides (the derivative at the sample, then 6 stages;
the step size is kept across the sample), 35 ns each on their own (the per-call table), plus the
controller's sample, about 0.28 us (the caster tracking's RK4 with 4 sines and cosines 80 ns, the
computed torque's inverse dynamics 65 ns, the lemniscate 35 ns, the odometry 35 ns): 0.52 us a
period, 10.5 ms for 20 000 periods before the stages' vector arithmetic and the rows, so the
10 ms target is below what one step of this method a period can cost; a stepper drive at rtol
1e-8 takes two steps a period (its 16 Hz ringing), at 1e-6 one. IDA on a torque drive: the
torque jumps at every sample, and a restart there would begin at BDF order 1 (9 steps a period
at 1e-6 / 1e-8 and 17 at the default with the estimated first step, 11-20 with IDA's own: the
table); the step history is rebuilt instead (the new torque's solution continued backwards over
IDA's own nodes by Dormand-Prince: 21 right-hand sides, 3 steps over 5 nodes, a sample, measured),
and IDA takes 1.0-1.1
steps a period at its order, with the error of an ordinary run. A stepper drive does not restart
at all, but IDA's steps are set by the drive's own dynamics there, 17-18 a period at the default
tolerances (rebuilding its history at the samples was measured and does not change that:
18.8), at 1.3-2 us a step: the 200 ms target is met by the torque drive, not by the stepper
drive. docs/tracking.md discusses the choices.
TEXT
  echo
}

if [ "${RICIMAF_BENCH_SECTION:-}" = track ]; then
  track_section
  exit 0
fi

{
  echo "# Performance"
  echo
  echo "Written by \`bash scripts/run-benchmarks.sh\` on $(date -u +%Y-%m-%d)."
  echo
  echo "- machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(free -g | awk '/Mem:/ {print $2}') GiB"
  echo "- compiler: $(g++ --version | head -1); flags: CMake Release (-O3 -DNDEBUG for the benchmark)"
  echo "- times are medians of repeated runs in one process (wall clock; per call also the fastest batch, the figure least disturbed by other jobs); the machine is shared and noisy: read ratios more than absolute figures"
  echo
  echo "## Per call (\`ricimaf-bench percall\`)"
  echo
  "$bench" percall --repeat 51
  echo
  echo "## bench10, whole integration (\`ricimaf-bench simulate ... --repeat 101\`)"
  echo
  echo "Every output row (0.01 s) computed with multipliers and loads, no I/O. Final position error against the rk path at rtol 1e-12."
  echo
  for spec in "ida 1e-8 1e-10" "ida 1e-8 1e-10 --interpolate" "rk 1e-8 1e-10" "rk 1e-5 1e-7" "rk 1e-6 1e-8"; do
    set -- $spec
    echo "\`ricimaf-bench simulate --params $P --scenario $S --integrator $1 --rtol $2 --atol $3 --repeat 101 ${4:-}\`:"
    echo
    echo '```'
    "$bench" simulate --params $P --scenario $S --integrator "$1" --rtol "$2" --atol "$3" --repeat 101 ${4:-}
    echo '```'
    echo
  done
  echo "## Work-precision, bench10 (\`ricimaf-bench work-precision\`, atol = rtol / 100)"
  echo
  "$bench" work-precision --params $P --scenario $S --repeat 21
  echo
  echo "## The whole ricimaf-sim process on bench10, CSV to a file (median of 61 runs)"
  echo
  for integ in ida rk; do
    ms=$(/usr/bin/python3 - "$sim" "$integ" <<'PY'
import subprocess, sys, time, statistics
sim, integ = sys.argv[1], sys.argv[2]
ts = []
for _ in range(61):
    a = time.perf_counter()
    subprocess.run([sim, "simulate", "--params", "data/params.yaml", "--scenario", "examples/scenarios/bench10.yaml",
                    "--integrator", integ, "--output", "/tmp/ricimaf-bench10.csv", "--quiet"], check=True)
    ts.append((time.perf_counter() - a) * 1e3)
print(f"{statistics.median(ts):.2f} ms median, {min(ts):.2f} ms fastest")
PY
)
    echo "- \`ricimaf-sim simulate --params $P --scenario $S --integrator $integ --output FILE\`: $ms"
  done
  echo
  echo "## The CSV writer threads (\`ricimaf-bench csv\`, #21)"
  echo
  echo "A long run through the library command into ricimaf-sim's own CSV sink (src/cli/csv_sink.hpp), to a file and to a pipe drained by another process, with the sink's two writer threads (ricimaf-sim's choice on two or more cores), one, and none (each 64-row chunk formatted and written by the integrating thread); the modes interleaved run by run. Wall and CPU time (the process's, all threads) from the sink's construction to its finish()."
  echo
  for spec in "--scenario $S rk 10 11" "--scenario $S ida 10 5" "--motion examples/motions/drive_turn.yaml rk 3 5"; do
    set -- $spec
    echo "\`ricimaf-bench csv --params $P $1 $2 --integrator $3 --laps $4 --repeat $5\`:"
    echo
    "$bench" csv --params $P "$1" "$2" --integrator "$3" --laps "$4" --repeat "$5"
    echo
  done
  cat <<'TEXT'
What this says, and the decision (the threads are **kept**; figures of the run of 2026-12-22, load average 12):

- The formatting is the cost: 10 001 rows x 29 numbers (and their writes) take 19-28 ms of CPU
  (65-95 ns a number, `std::to_chars`' shortest round trip) against 30 ms for the rk integration
  itself. The threads do not reduce that work (they add 0-12 % of the process's CPU, one IDA run
  33 %: hand-offs and wake-ups); they take it off the integrating thread, whose CPU time drops by 40 % on the rk run (55.6 ->
  32.5 ms, within 3 ms of the run without any CSV), 27 % on IDA, 10 % on the stepper drive (its
  integration is 90 % of the run).
- With a core free, the run's thread is the critical path: the run cannot end before it, and the
  writers keep up (one formats the rk run's rows in 19-28 ms, less than the 30 ms of the
  integration that makes them). That is the case of a user
  running one ricimaf-sim on a workstation, and it is what the whole-process figures of issue #6
  measured on this VM when it was quiet (bench10 rk, the process: 8.8 ms with the formatting in
  the main thread, 5.5-5.8 ms with two writers; the target is 5 ms, met at 4.1-4.9 ms only with
  them). Taking the writers out would put that 1.6-1.7x back into every long rk run's wall time.
- With no core free (this run: load 12 on 2 cores), the threads gain nothing in wall time: the
  single-threaded writer's median is 4-28 % lower in 9 of the 10 comparisons above (6 % higher in
  one), since every thread of the process competes for the same third of a core. A sweep that keeps every core busy (Python's
  `sweep`, which keeps the rows in memory and never uses this sink, or several ricimaf-sim in
  parallel) is in that case.

The gain is therefore real where a core is free and absent (a few per cent of CPU lost) where none
is. `CsvSink`'s writer count is now a constructor argument (0: the single-threaded writer of whole
64-row chunks, with the same fault handling, used by this benchmark); ricimaf-sim keeps two writers
on two or more cores.
TEXT
  echo
  echo "## Stepper drive: drive of examples/motions/drive_turn.yaml beside simulate's bench10 (same run)"
  echo
  echo "10 s at 0.4 m/s with a turn, the steppers of data/params.yaml, default tolerances (rtol 1e-8, atol 1e-10); every row computed (multipliers, loads, load angles), no I/O. Final position error against the rk path at rtol 1e-12."
  echo
  D=examples/motions/drive_turn.yaml
  sed 's/^  detent_torque: .*/  detent_torque: 0.0/' $P > "$build/params_no_detent.yaml"
  echo "| run | integration, median [ms] | fastest [ms] | steps | final position error [m] |"
  echo "|---|---|---|---|---|"
  for spec in "simulate rk $S $P" "drive rk $D $P" "drive rk $D $build/params_no_detent.yaml" \
              "simulate ida $S $P" "drive ida $D $P" "drive ida $D $build/params_no_detent.yaml"; do
    set -- $spec
    flag=--scenario
    [ "$1" = drive ] && flag=--motion
    reps=21
    [ "$1 $2" = "drive ida" ] && reps=11
    "$bench" "$1" --params "$4" $flag "$3" --integrator "$2" --repeat $reps > "$build/bench-run.txt"
    med=$(awk '/integration_ms_median/ {print $2}' "$build/bench-run.txt")
    fast=$(awk '/integration_ms_fastest/ {print $2}' "$build/bench-run.txt")
    steps=$(awk '/^steps:/ {print $2}' "$build/bench-run.txt")
    err=$(awk '/final_position_error_m/ {print $2}' "$build/bench-run.txt")
    label="$1 $2, $(basename "$3")"
    [ "$4" != "$P" ] && label="$label, detent_torque 0"
    echo "| \`$label\` | $med | $fast | $steps | $err |"
  done
  echo
  echo "## Electrical drive: the phase currents as states (docs/model.md section 15), drive_turn.yaml"
  echo
  echo "The same 10 s motion, default tolerances; the ideal drive (section 13) beside the current and voltage drivers (examples/electrical/); final position error against the rk path at rtol 1e-12 of the same driver."
  echo
  echo "| run | integration, median [ms] | fastest [ms] | steps | final position error [m] | vs ideal, same integrator |"
  echo "|---|---|---|---|---|---|"
  for integ in rk ida; do
    ideal=""
    for pf in $P examples/electrical/current.params.yaml examples/electrical/voltage.params.yaml; do
      reps=11
      "$bench" drive --params "$pf" --motion "$D" --integrator $integ --repeat $reps > "$build/bench-run.txt"
      med=$(awk '/integration_ms_median/ {print $2}' "$build/bench-run.txt")
      fast=$(awk '/integration_ms_fastest/ {print $2}' "$build/bench-run.txt")
      steps=$(awk '/^steps:/ {print $2}' "$build/bench-run.txt")
      err=$(awk '/final_position_error_m/ {print $2}' "$build/bench-run.txt")
      [ -z "$ideal" ] && ideal=$med
      ratio=$(awk -v a="$med" -v b="$ideal" 'BEGIN {printf "%.2fx", a / b}')
      echo "| \`drive $integ, $(basename "$pf")\` | $med | $fast | $steps | $err | $ratio |"
    done
  done
  echo
  # the firmware rebuilt from this tree first (a stale build-fw/ would report old figures)
  if command -v arm-none-eabi-g++ > /dev/null; then
    bash scripts/check-firmware.sh build-fw > /dev/null 2>&1 || echo "run-benchmarks: the firmware check failed" >&2
  fi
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
on this virtual machine). The medians move most: on 2026-12-14 the same rk run (unchanged code)
had a median of 0.44-0.45 ms in the first hour and 0.55-0.63 ms in the second, while its fastest
run stayed at 0.44-0.45 ms. Disturbed runs, not slower code: the fastest run is therefore
printed beside the median. Figures of one build against another were taken interleaved.

Summary against the targets of issue #6, this build, the script's runs of 2026-12-14 (median of
each run; fastest run or batch in brackets):

| target | figures |
|---|---|
| IDA bench10 rtol 1e-8: <= 7 ms, <= 3e-7 m | 4.0-6.6 ms (4.0-4.4), 1.3e-7 m |
| rk bench10: <= 0.6 ms at <= 3e-7 m | 0.44-0.63 ms (0.44-0.45) at 8.8e-8 m (rtol 1e-5) |
| rk bench10: <= 1 ms at <= 1e-9 m | 0.70-0.76 ms at 5.2e-10 m (rtol 1e-7) |
| reduced RHS <= 100 ns | 49-67 ns (47-52) |
| inverse dynamics <= 150 ns, DAE residual <= 150 ns | 99-116 ns (96-102), 85-119 ns (82-87) |
| DAE Jacobian <= 300 ns | 182-293 ns (161-174) |
| ricimaf-sim process, IDA <= 15 ms | 9.2-9.5 ms (6.6-7.2) |
| ricimaf-sim process, rk <= 5 ms | 4.1-4.9 ms (3.3-3.8) |
| firmware text <= 16 KB | 9108 bytes |

## The stepper drive's cost (issue #12)

The drive takes many more steps than a torque-driven run of the same length, for a physical
reason: the detent torque T_d sin(4 N_r N theta) forces the wheels at 4 N_r N thetadot, 2000 rad/s
(318 Hz) at 10 rad/s, and the ripple it leaves in the wheel rates (T_d / (J_eff 4 N_r thetadot) ~
5e-3 rad/s) is far above the tolerance on them (rtol 1e-8 of 10 rad/s): any error-controlled
integrator must resolve it, ~1600 steps per simulated second for the rk path (the step size
follows (h omega)^6 A ~ tol for its 5th order). Without the detent (the `detent_torque 0` rows)
the 16 Hz ringing of the load angle, excited at every change of the command's slope and damped
over 0.55 s, sets the step: about 4x simulate's steps. IDA's BDF, of order 5 at most, needs ~10x
the rk path's steps on the ripple. The issue's targets (the rk drive within 3x of the rk
simulate, the IDA drive within 3x of the IDA simulate) are therefore **not met** with the detent
(31x and 74x in the fastest runs of 2026-12-15, 31x and 47x in a run earlier that day when IDA's simulate took 4.1 ms; without it 5.8-6.5x and 3.8-6.1x). The torque law itself is cheap: ~11 ns a call with T_0
(target 30 ns; `percall` above). What was tried: nothing changes the step count short of changing
the physics or the tolerance; the per-step cost of the rk drive (~110 ns a right-hand side, the
stepper law and the commanded angle included) is 2-3x simulate's, which is what remains to win.

## The redesign of issue #11, before and after

The input abstraction, the owned inputs, the library run loop and recorder, measured against the
build before it (the same machine, interleaved runs, 41 runs each, fastest figures; callgrind for
the instruction counts): bench10 IDA 2.70-2.77 ms before and 2.71-2.78 ms after; bench10 rk
(rtol 1e-5) 0.300-0.311 ms before, 0.309-0.311 ms after (the rows now carry qddot, taken from the
inverse dynamics the rows compute anyway); per call unchanged (reduced RHS 34.8 / 34.6-34.8 ns,
inverse dynamics 71.1-71.8 / 71.5-72.0 ns, DAE residual 61.8 / 54.3-54.4 ns, DAE Jacobian 122.3 /
127.5 ns). Instructions of a bench10 IDA run: 67.6 M before, 70.5 M after, of which 1.4 M are
yaml-cpp's second pass over the input (the one-document check of the loaders, docs/reliability.md)
and the rest the torque profile's evaluation through the input and the rows' qddot. The
whole ricimaf-sim output (CSV and summary) of every example scenario is byte-identical to
before's but for the summary's new holonomic-drift figure.

## Components, choices, descriptions and layout (2026-12-22), before and after

The redesign that made room for inputs with states of their own (component.hpp), the outer loops
and drives as registries, one description per command, the robot's layout in one place, the CSV
reader and the motors' report from the integrator's steps, measured against the build before it
(fd4328d) on the same 2-core machine (AMD EPYC, load average below 1), the two binaries alternated,
four rounds of `ricimaf-bench simulate` (fastest of 61 IDA, 201 rk runs) and two of `ricimaf-bench
track` (fastest of 11 rk, 3 IDA runs): bench10 IDA rtol 1e-8 4.28-4.37 ms before, 4.29-4.42 ms after
(2528 steps both); bench10 rk rtol 1e-5 0.464-0.493 ms before, 0.467-0.478 ms after (439 steps);
the 20 s lemniscate at 1 kHz, torque drive, rk 19.1-21.7 ms before, 19.4-21.3 ms after; IDA
116-137 ms before, 117-132 ms after (21 981 steps both). Per call unchanged (the DAE Jacobian 207
/ 207 ns, the inverse dynamics 84.5 / 84.2 ns, the reduced right-hand side 54.2 / 53.8 ns). Every
example's CSV through every command and integrator is byte-identical to before's; the summaries
too, but for the motors' report (first pole slip, largest |load angle|, smallest margin), which now
comes from the integrator's steps instead of the rows.

## Where the whole-process time goes (bench10)

`ricimaf-sim --version` alone takes 1.1-1.4 ms here (a bare `/bin/true` 0.7-0.8 ms; 0.67 M
instructions, a third of them CLI11 building the options); it took 2.2 ms before ricimaf-sim
linked the static yaml-cpp, SUNDIALS and libstdc++ archives Debian ships (`RICIMAF_STATIC_SIM`,
on by default: the dynamic loader's symbol lookups were ~2 M instructions). A fully static
executable (static glibc too) was tried: no faster on the rk run, and slower to start. yaml-cpp
reads the two small YAML files in 2.8 M instructions, 2.3 M of them for the 2.5 KB parameter
file (1.5 M with every comment removed: the scanner, not the comments, is the cost).

Of the 28.6 M instructions of the rk run (callgrind), 16.0 M (56 %) are libstdc++'s
`std::to_chars`: 29 numbers a row in the shortest form that reads back to the same double
(docs/files.md asks for full precision, at least 12 significant digits; ricimaf writes the exact
round-trip form, ~550 instructions a number, 29 029 of them). The rows are therefore formatted and
written by two writer threads, in order, through a bounded queue of 64-row chunks, while the
integration goes on (src/cli/csv_sink.hpp): median 8.8 ms with the formatting in the main thread,
5.9-6.2 ms with one writer, 5.5-5.8 ms with two (`ricimaf-bench csv` above measures them on long
runs, to a file and to a pipe, under load). Tried and dropped: building the plain `to_chars`
text from the shortest scientific form (byte-identical on 14 M test values, but 87-97 ns a
number against 65-73 ns for the plain call).

An existing output file is no longer truncated when it is opened: truncating the 0.5 MB CSV of
the previous run (which the benchmark overwrites each time) took 0.4-0.6 ms on the main thread,
before the integration could start. An existing non-empty regular file is now opened for
update, and the first writer truncates it (through a descriptor of the same file) just before it
writes the header, while the main thread integrates; a FIFO, a pipe or a device is opened for
writing as before (tests: a longer old file is replaced exactly and kept on bad input; a FIFO's
late reader gets every row). Measured on the same build, 41 runs
each: overwriting 5.4-5.5 ms and a fresh file 4.8-5.2 ms before; 4.7-5.1 and 4.6-4.8 after.
The rk process's median is now 4.1-4.9 ms over this build's runs of the script, the fastest run
3.3-3.8 ms (5 ms target; the previous build reached 5.2-5.7 ms in the disturbed hour); the IDA
process 9.2-9.5 ms (15 ms).

The phases of one rk run (timestamps from the start of `main`'s translation unit, five runs):
the command line parsed at 0.15-0.2 ms; the two YAML files read and the model set up by
0.6-0.95 ms; the output file opened (+0.12 ms when new; +0.55 ms for an existing one before
the change above); the 1001 rows computed and handed over in
2.1-2.9 ms, bound by the formatting (the main thread waits for queue space: ~0.8 ms of
integration and rows against ~2.8 ms of `to_chars` on two cores); the writers done 0.2-0.3 ms
later. Before all that, `exec` and the static initialisation take the time that separates
`--version` from `/bin/true`.

## Where the DAE Jacobian's time goes

`dae_jacobian_to` writes the 19x19 matrix in place (into IDA's own matrix: no copy, and IDA's
zeroing before each call is switched off because every entry is written; tested with a
NaN-filled matrix). It works on the coupled block b = (u, w, omega, sigmadot) only: the wheel
angles' rates enter M_b, g and A_b through constant diagonal entries and constant columns, so the
7x7 and 5x7 blocks of the earlier version (~3000 instructions a call, 290-600 ns) are 4x4 and
5x4 (`body_mass_block`, `body_constraint_block`, which also define the 7-wide matrices), ~2000
instructions: in the same harness, minutes apart, 162-203 ns against 318-369 ns for the earlier
version; in this script's table (51 batches of 5000 calls) 182-293 ns as the median and 161-174
ns in the fastest batch, against 300 ns. Its median moves more than the other functions' in
disturbed runs (up to 1.9x against 1.4-1.5x, seen with the previous build at 300-329 ns): it is
the one dominated by stores (the 361 entries written), which a busy neighbour on the same core
competes for (an explanation, not a measurement: there are no hardware counters here).
Of the rest: zeroing the 361 entries ~35 ns (measured by leaving it out), the two `sincos`
~350 instructions. On bench10 the Jacobian is evaluated ~180 times interpolating and ~1000 times
stopping at the outputs, 0.03-0.2 ms of the run; the linear solver's factorisation (12x12 after
eliminating the q rows, docs/ida.md) costs more.
TEXT
  echo
  track_section
  if [ -n "$python_section" ]; then
    echo
    printf '%s\n' "$python_section"
  fi
} > "$out"
echo "wrote $out" >&2
