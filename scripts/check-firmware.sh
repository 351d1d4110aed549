#!/usr/bin/env bash
# Cross-builds the firmware example for Cortex-M4F and checks the ELF:
#   - no heap and no exception machinery is linked (arm-none-eabi-nm -C),
#   - text stays within the budget (arm-none-eabi-size; default 24 KiB, issue #13).
# Usage: scripts/check-firmware.sh [build-dir]    (default: build-fw, from the repository root)
# Environment: RICIMAF_FW_TEXT_BUDGET (bytes, default 24576), JOBS (default 1).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build-fw}
budget=${RICIMAF_FW_TEXT_BUDGET:-24576}

cmake -S "$root/examples/firmware" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/arm-none-eabi.cmake"
cmake --build "$build" -j"${JOBS:-1}"

elf=$build/ricimaf-fw.elf
for f in "$elf" "$build/ricimaf-fw-odometry.elf" "$build/ricimaf-fw-torque.elf"; do
  [ -f "$f" ] || { echo "check-firmware: $f was not built" >&2; exit 1; }
done

# Defined or undefined, any of these in the symbol table means heap or exception support was linked.
forbidden='(^|[^A-Za-z0-9_])(_?_?malloc(_r)?|free(_r)?|calloc(_r)?|realloc(_r)?|_malloc_r|_free_r|_calloc_r|_realloc_r|operator new|operator delete|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__cxa_rethrow|_Unwind_[A-Za-z_]*|__gxx_personality_v0|__aeabi_unwind_cpp_pr[0-9])([^A-Za-z0-9_]|$)'
# The pattern must catch each kind (a check that cannot fail checks nothing) and spare look-alikes.
selftest=$'00000001 T malloc\n         U _malloc_r\n         U operator new(unsigned int)\n00000002 W operator delete(void*)\n         U __cxa_throw\n         U __cxa_allocate_exception\n00000003 T _Unwind_Resume\n         U __gxx_personality_v0\n00000004 T free\n00000005 T calloc\n00000006 T realloc'
if [ "$(grep -cE "$forbidden" <<<"$selftest")" -ne 11 ] ||
   grep -qE "$forbidden" <<<$'00000007 T freelist_size\n00000008 T ricimaf::free_energy\n00000009 T __kernel_sinf'; then
  echo "check-firmware: the symbol pattern fails its self-test" >&2
  exit 2
fi

# Soft double-precision routines: the M4F's FPU is single precision, so any double arithmetic
# (a float promoted to double, an int converted to double) links libgcc's emulation. The float
# build has none (docs/firmware.md, "No double arithmetic").
softdouble='(^|[^A-Za-z0-9_])(__aeabi_(f2d|d2f|i2d|ui2d|l2d|ul2d|dadd|dsub|drsub|dmul|ddiv|dcmp[a-z]*|d2iz|d2uiz)|__(add|sub|mul|div)df3|__extendsfdf2|__truncdfsf2|__float(un)?(si|di)df)([^A-Za-z0-9_]|$)'
if [ "$(grep -cE "$softdouble" <<<$'0000b35c T __adddf3\n0000b618 T __aeabi_f2d\n         U __aeabi_i2d\n00000001 T __floatsidf')" -ne 4 ] ||
   grep -qE "$softdouble" <<<$'00000001 T __aeabi_fadd\n00000002 T __addsf3\n00000003 T ricimaf_adddf3x'; then
  echo "check-firmware: the soft-double pattern fails its self-test" >&2
  exit 2
fi

status=0
for f in "$elf" "$build/ricimaf-fw-odometry.elf" "$build/ricimaf-fw-torque.elf"; do
  syms=$(arm-none-eabi-nm -C "$f")
  hits=$(grep -E "$forbidden" <<<"$syms" || true)
  if [ -n "$hits" ]; then
    echo "check-firmware: FAIL, heap or exception symbols in $f:" >&2
    echo "$hits" >&2
    status=1
  else
    echo "check-firmware: nm $(basename "$f"): no malloc/free/calloc/realloc, operator new/delete, __cxa_*, _Unwind_*, __gxx_personality"
  fi
  hits=$(grep -E "$softdouble" <<<"$syms" || true)
  if [ -n "$hits" ]; then
    echo "check-firmware: FAIL, soft double-precision routines in $f (double arithmetic in the float build):" >&2
    echo "$hits" >&2
    status=1
  else
    echo "check-firmware: nm $(basename "$f"): no soft double-precision routines (__aeabi_f2d, __adddf3, ...)"
  fi
done

# One figure per configuration (docs/firmware.md, "Size"): odometry alone, with the torque
# check, the full tracking loop (the budget applies to the last).
arm-none-eabi-size "$build/ricimaf-fw-odometry.elf" "$build/ricimaf-fw-torque.elf" "$elf"
text=$(arm-none-eabi-size "$elf" | awk 'NR == 2 { print $1 }')
if [ "$text" -gt "$budget" ]; then
  echo "check-firmware: FAIL, text $text bytes > budget $budget" >&2
  status=1
else
  echo "check-firmware: text $text bytes <= budget $budget"
fi
exit $status
