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
[ -f "$elf" ] || { echo "check-firmware: $elf was not built" >&2; exit 1; }

# Defined or undefined, any of these in the symbol table means heap or exception support was linked.
forbidden='(^|[^A-Za-z0-9_])(_?_?malloc(_r)?|free(_r)?|calloc(_r)?|realloc(_r)?|_malloc_r|_free_r|_calloc_r|_realloc_r|operator new|operator delete|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__cxa_rethrow|_Unwind_[A-Za-z_]*|__gxx_personality_v0|__aeabi_unwind_cpp_pr[0-9])([^A-Za-z0-9_]|$)'
# The pattern must catch each kind (a check that cannot fail checks nothing) and spare look-alikes.
selftest=$'00000001 T malloc\n         U _malloc_r\n         U operator new(unsigned int)\n00000002 W operator delete(void*)\n         U __cxa_throw\n         U __cxa_allocate_exception\n00000003 T _Unwind_Resume\n         U __gxx_personality_v0\n00000004 T free\n00000005 T calloc\n00000006 T realloc'
if [ "$(grep -cE "$forbidden" <<<"$selftest")" -ne 11 ] ||
   grep -qE "$forbidden" <<<$'00000007 T freelist_size\n00000008 T ricimaf::free_energy\n00000009 T __kernel_sinf'; then
  echo "check-firmware: the symbol pattern fails its self-test" >&2
  exit 2
fi

syms=$(arm-none-eabi-nm -C "$elf")
hits=$(grep -E "$forbidden" <<<"$syms" || true)
status=0
if [ -n "$hits" ]; then
  echo "check-firmware: FAIL, heap or exception symbols in $elf:" >&2
  echo "$hits" >&2
  status=1
else
  echo "check-firmware: nm: no malloc/free/calloc/realloc, operator new/delete, __cxa_*, _Unwind_*, __gxx_personality"
fi

arm-none-eabi-size "$elf"
text=$(arm-none-eabi-size "$elf" | awk 'NR == 2 { print $1 }')
if [ "$text" -gt "$budget" ]; then
  echo "check-firmware: FAIL, text $text bytes > budget $budget" >&2
  status=1
else
  echo "check-firmware: text $text bytes <= budget $budget"
fi
exit $status
