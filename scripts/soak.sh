#!/usr/bin/env bash
# Soak test of ricimaf-sim (issue #15, item 5; docs/reliability.md, "Soak"): each integrator of
# `simulate` and of `drive` runs for SECONDS of wall clock in one process, on an input long enough
# not to end before that, its rows formatted and written to /dev/null (SOAK_OUTPUT=file: to a file
# in SOAK_DIR, up to some GB each); the resident memory is sampled from /proc
# meanwhile; then SIGTERM stops the run (whole rows, the summary on stderr: the largest constraint
# residual and holonomic drift over every row). Prints a table; exits 1 if a run failed, ended
# early, grew its memory by more than 10 % after the first tenth of the run, or had a constraint
# residual of 1e-9 m/s or more.
#
#   bash scripts/soak.sh [SECONDS] [CASE...]     SECONDS default 3600; CASE: simulate-ida
#                                                simulate-rk drive-ida drive-rk (default: all)
#   SOAK_JOBS=2      runs at the same time (default 2)
#   SOAK_DIR=DIR     work directory (default build-soak/ in the repository): inputs, CSVs, logs,
#                    rss-<case>.csv (wall s, RSS kB)
#   RICIMAF_SIM=EXE  the binary (default build/src/cli/ricimaf-sim)
#
# The inputs: data/params.yaml with light viscous friction (axle 2e-3, swivel 1e-5 N m s/rad) so
# the speeds stay bounded for ever; a torque profile (simulate) or a step-rate command (drive) that
# repeats a cycle of straight runs, turns both ways, reversing (simulate) or stopping (drive), the
# changes over 0.1 s (torques) or 1 s (wheel rates). How fast a case advances is measured first,
# twice (CALIBRATE seconds each, default 20: with a 20 s cycle and rows every 0.1 s, then on the
# input the first measurement asks for), and the duration is set to 3 times what it would reach in
# SECONDS, the cycle stretched so that the profile spans it (at most 10 000 cycles: the loader's
# 4 MiB input cap) and the output step so that the run plans at most 10^7 rows (the CSV cap of
# 10 GB at the widest rows is 1.08e7 rows of drive's 37 columns).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-3600}
shift || true
cases=("$@")
[[ ${#cases[@]} -gt 0 ]] || cases=(simulate-ida simulate-rk drive-ida drive-rk)
jobs=${SOAK_JOBS:-2}
dir=${SOAK_DIR:-$repo/build-soak}
exe=${RICIMAF_SIM:-$repo/build/src/cli/ricimaf-sim}
calibrate=${CALIBRATE:-20}
output=/dev/null
[[ -x "$exe" ]] || { echo "$0: no executable $exe (build ricimaf-sim first)" >&2; exit 2; }
mkdir -p "$dir"
[[ ${SOAK_OUTPUT:-} == file ]] && output=file

sed -e 's/^  axle_viscous: .*/  axle_viscous: 2.0e-3/' -e 's/^  swivel_viscous: .*/  swivel_viscous: 1.0e-5/' \
  "$repo/data/params.yaml" >"$dir/params.yaml"

# write_input CASE DURATION CYCLE_SECONDS OUTPUT_STEP FILE
write_input() {
  local kind=${1%-*} duration=$2 cycle=$3 step=$4 file=$5
  awk -v kind="$kind" -v D="$duration" -v C="$cycle" -v S="$step" 'BEGIN {
    printf "duration: %.17g\noutput_step: %.17g\n", D, S
    if (kind == "simulate") {
      printf "initial:\n  sigma: 0.2\ntorque:\n"
      # torques [N m] of the five phases of a cycle, each held C/5 s, changed over 0.1 s
      split("0.02 0.02|0.02 0.005|0.01 0.01|0.005 0.02|-0.01 -0.01", p, "|"); ramp = 0.1
    } else {
      printf "initial:\n  sigma: 0.3\nwheel_rates:\n  - [0, 0, 0]\n"
      # wheel rates [rad/s] of the five phases, each held C/5 s, ramped over 1 s
      split("10 10|12 8|10 10|8 12|0 0", p, "|"); ramp = 1.0
    }
    n = int(D / C) + 1; if (n > 10000) n = 10000
    for (k = 0; k < n; ++k)
      for (j = 1; j <= 5; ++j) {
        t = k * C + (j - 1) * C / 5
        split(p[j], v, " ")
        printf "  - [%.12g, %s, %s]\n", (kind == "simulate" && k == 0 && j == 1) ? 0 : t + ramp, v[1], v[2]
        printf "  - [%.12g, %s, %s]\n", t + C / 5, v[1], v[2]
      }
  }' >"$file"
}

# run_case CASE WALL_SECONDS DURATION CYCLE OUTPUT_STEP TAG: runs, samples RSS, stops it by SIGTERM;
# leaves $dir/TAG.err, $dir/rss-TAG.csv, $dir/TAG.status
run_case() {
  local c=$1 wall=$2 duration=$3 cycle=$4 step=$5 tag=$6
  local input="$dir/$tag.yaml" cmd=${c%-*} integ=${c#*-}
  write_input "$c" "$duration" "$cycle" "$step" "$input"
  local flag=--scenario
  [[ $cmd == drive ]] && flag=--motion
  local start=$SECONDS
  local out=/dev/null
  [[ $output == file ]] && out="$dir/$tag.csv"
  "$exe" "$cmd" --params "$dir/params.yaml" "$flag" "$input" --integrator "$integ" --output "$out" \
    --heartbeat 600 2>"$dir/$tag.err" &
  local pid=$! every=$((wall / 60 > 1 ? wall / 60 : 1)) ended=no
  echo "wall_s,rss_kB" >"$dir/rss-$tag.csv"
  while ((SECONDS - start < wall)); do
    sleep "$every"
    if ! kill -0 "$pid" 2>/dev/null; then ended=yes; break; fi
    echo "$((SECONDS - start)),$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo)" >>"$dir/rss-$tag.csv"
  done
  [[ $ended == no ]] && kill -TERM "$pid" 2>/dev/null || true
  local status=0
  wait "$pid" || status=$?
  echo "$status $ended $((SECONDS - start))" >"$dir/$tag.status"
}

# the simulated time a finished run reached (from its summary)
reached() { sed -n 's/.* rows to t = \([0-9.e+-]*\) s,.*/\1/p' "$dir/$1.err" | tail -1; }

# the duration, cycle and output step of a run that would reach t [s] in `cal` seconds and should
# not end in `wall` seconds
plan() {
  awk -v t="$1" -v cal="$calibrate" -v wall="$seconds" 'BEGIN {
    D = 3 * t * wall / cal; if (D < 100) D = 100
    C = 20; if (D / C > 10000) C = D / 10000
    S = 0.1; if (D / S > 1e7) S = D / 1e7
    printf "%.6g %.6g %.6g\n", D, C, S }'
}

soak_case() {
  local c=$1 duration=1e6 cycle=20 step=0.1 t pass
  case $c in
  simulate-ida | simulate-rk | drive-ida | drive-rk) ;;
  *) echo "$0: unknown case $c" >&2; return 2 ;;
  esac
  for pass in 1 2; do
    run_case "$c" "$calibrate" "$duration" "$cycle" "$step" "$c.calibrate$pass"
    t=$(reached "$c.calibrate$pass")
    [[ -n $t ]] || { echo "$0: $c: calibration gave no summary (see $dir/$c.calibrate$pass.err)" >&2; return 1; }
    read -r duration cycle step < <(plan "$t")
    echo "$c: calibration $pass reached t = $t s in $calibrate s -> duration $duration s, cycle $cycle s, output_step $step s" >&2
  done
  run_case "$c" "$seconds" "$duration" "$cycle" "$step" "$c"
  echo "$c: done" >&2
}

pids=()
for c in "${cases[@]}"; do
  while (($(jobs -rp | wc -l) >= jobs)); do sleep 1; done
  soak_case "$c" &
  pids+=($!)
done
fail=0
for p in "${pids[@]}"; do wait "$p" || fail=1; done

printf "\n%-13s %7s %13s %10s %12s %11s %11s %11s %8s %14s %14s %s\n" case wall_s "t_reached_s" rows steps \
  rss_10%_kB rss_max_kB rss_end_kB growth max_residual holonomic_rad status
for c in "${cases[@]}"; do
  [[ -f $dir/$c.status ]] || { echo "$c: no result"; fail=1; continue; }
  read -r status ended took <"$dir/$c.status"
  summary=$(grep "ricimaf-sim [a-z]*: [0-9]* rows" "$dir/$c.err" | tail -1 || true)
  rows=$(sed -n 's/.*: \([0-9]*\) rows to t.*/\1/p' <<<"$summary")
  t=$(sed -n 's/.* rows to t = \([0-9.e+-]*\) s,.*/\1/p' <<<"$summary")
  steps=$(sed -n 's/.* s, \([0-9]*\) steps;.*/\1/p' <<<"$summary")
  res=$(sed -n 's/.*max constraint residual \([0-9.e+-]*\) m\/s.*/\1/p' <<<"$summary")
  hol=$(sed -n 's/.*holonomic drift \([0-9.e+-]*\) rad.*/\1/p' <<<"$summary")
  read -r r10 rmax rend growth < <(awk -F, 'NR > 1 && $2 != "" { n++; w[n] = $1; r[n] = $2 }
    END { if (n == 0) { print "- - - -"; exit }
      k = int(n / 10) + 1; max = 0; for (i = k; i <= n; ++i) if (r[i] > max) max = r[i]
      printf "%d %d %d %.1f%%\n", r[k], max, r[n], 100 * (max - r[k]) / r[k] }' "$dir/rss-$c.csv")
  verdict=ok
  if [[ $ended == yes ]]; then verdict="ended early (exit $status)"; fi
  if [[ $ended == no && $status != 143 ]]; then verdict="exit $status"; fi
  awk -v g="${growth%\%}" 'BEGIN { exit !(g + 0 > 10) }' && verdict="$verdict, memory grew"
  awk -v r="${res:-1}" 'BEGIN { exit !(r + 0 >= 1e-9) }' && verdict="$verdict, residual"
  [[ $verdict == ok ]] || fail=1
  printf "%-13s %7s %13s %10s %12s %11s %11s %11s %8s %14s %14s %s\n" "$c" "$took" "$t" "$rows" "$steps" "$r10" \
    "$rmax" "$rend" "$growth" "$res" "$hol" "$verdict"
done
exit $fail
