#!/usr/bin/env bash
# The firmware on the emulated Cortex-M4F (issue #27; docs/firmware.md, "On an emulated board"):
#   1. cross-builds examples/firmware/qemu (the flash build's control period, ../control_loop.hpp,
#      for QEMU's mps2-an386 with newlib semihosting) and the same pil_main.cpp for the host, in
#      float and in double;
#   2. makes the scripted input from the host simulator: `ricimaf-sim track` of
#      examples/tracking/lemniscate_kanayama_stepper.yaml at one row per control period (1 ms),
#      its wheel angles turned into the encoder counts the firmware reads (4096 per revolution,
#      floor as the simulator's encoders);
#   3. runs the ARM binary under qemu-system-arm -M mps2-an386 -icount shift=0 (one instruction
#      per virtual ns), the host float twin and the host double twin on that input;
#   4. compares the set-points and telemetry: ARM against host float, both against double, and
#      turns the SysTick ticks of the periods into instructions per period;
#   5. closes the loop: `ricimaf-sim track --pil` of the same lemniscate (started at the origin,
#      where the firmware's odometry starts) with the ARM binary in the loop (over the board's
#      UART, QEMU's -serial stdio), with the host float build in the loop, and with the
#      simulator's own (double) controller; compares the trajectories and the tracking figures.
# Usage: scripts/check-firmware-qemu.sh RICIMAF_SIM [WORK_DIR] [DURATION_S]
# Exit 0 when the comparison holds, 1 when it does not, 77 (ctest's skip) without qemu-system-arm
# or the Arm toolchain, 2 for a usage error.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sim=${1:?usage: check-firmware-qemu.sh RICIMAF_SIM [WORK_DIR] [DURATION_S]}
work=${2:-$root/build-fw-qemu}
duration=${3:-20}
for tool in qemu-system-arm arm-none-eabi-g++ python3; do
  if ! command -v "$tool" >/dev/null; then
    echo "check-firmware-qemu: skipped: $tool is not installed (scripts/setup.sh installs qemu-system-arm and the Arm toolchain)"
    exit 77
  fi
done
mkdir -p "$work"
cmake -S "$root/examples/firmware" -B "$work/fw" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/arm-none-eabi.cmake" >/dev/null
cmake --build "$work/fw" --target ricimaf-fw-qemu -j"${JOBS:-2}" >/dev/null
elf=$work/fw/qemu/ricimaf-fw-qemu.elf
flags=(-std=c++17 -O2 -I"$root/examples/firmware" -I"$root/include" -isystem /usr/include/eigen3
       -DEIGEN_NO_MALLOC -DEIGEN_NO_DEBUG -DEIGEN_DONT_VECTORIZE -DEIGEN_NO_IO)
"${CXX:-g++}" "${flags[@]}" "$root/examples/firmware/qemu/pil_main.cpp" -o "$work/pil_host_float"
"${CXX:-g++}" "${flags[@]}" -DRICIMAF_PIL_SCALAR=double "$root/examples/firmware/qemu/pil_main.cpp" -o "$work/pil_host_double"

sed -e 's/^output_step: .*/output_step: 0.001/' -e "s/^duration: .*/duration: $duration/" \
  "$root/examples/tracking/lemniscate_kanayama_stepper.yaml" > "$work/lemniscate.tracking.yaml"
"$sim" track --params "$root/data/params.yaml" --tracking "$work/lemniscate.tracking.yaml" --integrator rk \
  --quiet -o "$work/lemniscate.csv"
python3 - "$work/lemniscate.csv" "$work/counts.txt" <<'PY'
import csv, math, sys
k = 4096 / (2 * math.pi)  # counts per rad of the motor (gear ratio 1 in data/params.yaml)
with open(sys.argv[1]) as f, open(sys.argv[2], "w") as out:
    for row in csv.DictReader(f):
        out.write("%d %d\n" % (math.floor(float(row["theta_r"]) * k), math.floor(float(row["theta_l"]) * k)))
PY

start=$(date +%s%N)
timeout 600 qemu-system-arm -M mps2-an386 -display none -monitor none -serial none -chardev stdio,id=semi \
  -semihosting-config enable=on,target=native,chardev=semi,arg=pil,arg="$work/counts.txt",arg="$work/out_arm.txt" \
  -icount shift=0 -kernel "$elf" > "$work/arm_stdout.txt"
end=$(date +%s%N)
"$work/pil_host_float" "$work/counts.txt" "$work/out_float.txt" >/dev/null
"$work/pil_host_double" "$work/counts.txt" "$work/out_double.txt" >/dev/null

python3 - "$work" "$(( (end - start) / 1000000 ))" <<'PY'
import struct, sys
work, wall = sys.argv[1], float(sys.argv[2]) / 1000
names = ("rate_r rate_l accel_r accel_l motor_torque_r motor_torque_l margin_r margin_l "
         "e_x e_y e_psi x y psi caster").split()
def rows(path, hexa):
    out = []
    for line in open(path):
        p = line.split()
        out.append([struct.unpack(">f", bytes.fromhex(x))[0] if hexa else float(x) for x in p[:15]] + [int(p[15]), int(p[16])])
    return out
arm, host, dbl = rows(f"{work}/out_arm.txt", True), rows(f"{work}/out_float.txt", True), rows(f"{work}/out_double.txt", False)
stats = dict(l.split() for l in open(f"{work}/arm_stdout.txt"))
periods = int(stats["periods"])
ok = len(arm) == len(host) == len(dbl) == periods > 0
print(f"check-firmware-qemu: {periods} periods, QEMU wall {wall:.2f} s")
identical = sum(a == h for a, h in zip(arm, host))
print(f"  ARM rows bit-identical to the host float build's: {identical} of {periods}")
# The two float builds round the same operations but call different libm's (newlib's sinf, cosf,
# atan2f on the board, glibc's on the host; sqrtf and + - * / are IEEE on both, and neither fuses
# a multiply-add: -std=c++17 is -ffp-contract=off). Each float build is within its float error e
# of the double build, so the two are within 2 e of each other: the bound checked, per column,
# with e the larger of the two builds' largest difference from double, plus 4 units in the last
# place of the column's scale for columns whose error is below float's resolution.
flags_same = all(a[15:] == h[15:] for a, h in zip(arm, host))
print(f"  flags (torque fault, limited) equal in every period: {flags_same}")
ok = ok and flags_same
print(f"  {'column':16s} {'max|ARM-host|':>14s} {'max|ARM-double|':>16s} {'max|host-double|':>17s} {'scale':>9s}")
for j, n in enumerate(names):
    ah = max(abs(a[j] - h[j]) for a, h in zip(arm, host))
    ad = max(abs(a[j] - d[j]) for a, d in zip(arm, dbl))
    hd = max(abs(h[j] - d[j]) for h, d in zip(host, dbl))
    scale = max(abs(d[j]) for d in dbl) or 1.0
    bound = 2 * max(ad, hd) + 4 * scale * 2**-23
    good = ah <= bound
    ok = ok and good
    print(f"  {n:16s} {ah:14.3g} {ad:16.3g} {hd:17.3g} {scale:9.3g}{'' if good else '  FAIL'}")
ticks, calib = int(stats["ticks_in_periods"]), int(stats["calibration_ticks_per_2e6_instructions"])
per_tick = 2e6 / calib if calib else float("nan")
print(f"  SysTick: 2e6 instructions = {calib} ticks ({per_tick:.1f} instructions per tick)")
print(f"  instructions per control period: mean {ticks * per_tick / periods:.0f}, "
      f"longest {int(stats['longest_period_ticks']) * per_tick:.0f} (+- {per_tick:.0f}, the tick)")
ok = ok and abs(per_tick - 40.0) < 0.5  # 25 MHz SysTick, 1 instruction per ns under -icount shift=0
sys.exit(0 if ok else 1)
PY

# 5. the closed loop, the ARM binary in it
sed -e 's/^initial: .*/initial: {x: 0.0, y: 0.0, psi: 0.0, sigma: 0.0}/' -e 's/^output_step: .*/output_step: 0.01/' \
  "$work/lemniscate.tracking.yaml" \
  > "$work/pil.tracking.yaml"
qemu="qemu-system-arm -M mps2-an386 -display none -monitor none -serial stdio \
-semihosting-config enable=on,target=native,arg=pil,arg=-,arg=- -kernel $elf"
run_track() { # name, then --pil CMD or nothing
  local name=$1
  shift
  local t0
  t0=$(date +%s%N)
  "$sim" track --params "$root/data/params.yaml" --tracking "$work/pil.tracking.yaml" --integrator rk \
    -o "$work/pil_$name.csv" "$@" 2> "$work/pil_$name.txt"
  echo $(( ($(date +%s%N) - t0) / 1000000 )) > "$work/pil_$name.ms"
}
run_track arm --pil "$qemu"
run_track host --pil "$work/pil_host_float - -"
run_track simulator
python3 - "$work" <<'PY'
import csv, re, sys
work = sys.argv[1]
def table(name):
    with open(f"{work}/pil_{name}.csv") as f:
        rows = list(csv.DictReader(f))
    return {c: [float(r[c]) for r in rows] for c in ("t", "x", "y", "psi")}
def figures(name):
    text = open(f"{work}/pil_{name}.txt").read()
    return [float(v) for v in re.findall(r"position error RMS ([0-9.e+-]+) m, max ([0-9.e+-]+) m", text)[0]]
runs = {n: table(n) for n in ("arm", "host", "simulator")}
figs = {n: figures(n) for n in runs}
ms = {n: int(open(f"{work}/pil_{n}.ms").read()) for n in runs}
ok = len(runs["arm"]["t"]) == len(runs["host"]["t"]) == len(runs["simulator"]["t"]) > 1
print(f"check-firmware-qemu: closed loop, {runs['arm']['t'][-1]:g} s of the lemniscate, {len(runs['arm']['t'])} rows")
print(f"  {'controller in the loop':28s} {'RMS position error [m]':>23s} {'max [m]':>10s} {'wall [s]':>9s}")
for n, label in (("arm", "firmware on QEMU (--pil)"), ("host", "firmware, host float (--pil)"), ("simulator", "simulator's own (double)")):
    print(f"  {label:28s} {figs[n][0]:23.7g} {figs[n][1]:10.6g} {ms[n] / 1000:9.2f}")
# The ARM and host float controllers differ by libm's last bits (step 4), each from the double
# controller by its float error: the ARM run must stay within twice the float runs' largest
# distance from the double run (+1 nm), and its figures within 1e-4 of the host float run's.
for c in ("x", "y", "psi"):
    ah = max(abs(a - h) for a, h in zip(runs["arm"][c], runs["host"][c]))
    ad = max(abs(a - d) for a, d in zip(runs["arm"][c], runs["simulator"][c]))
    hd = max(abs(h - d) for h, d in zip(runs["host"][c], runs["simulator"][c]))
    good = ah <= 2 * max(ad, hd) + 1e-9
    ok = ok and good
    print(f"  max abs {c:3s}: ARM - host float {ah:.3g}, ARM - double {ad:.3g}, host float - double {hd:.3g}{'' if good else '  FAIL'}")
for i in range(2):
    good = abs(figs["arm"][i] - figs["host"][i]) <= 1e-4 * figs["host"][i]
    ok = ok and good
sys.exit(0 if ok else 1)
PY
