// The vector table and reset of the emulated board's build (mps2-an386, Cortex-M4F): the initial
// stack pointer and the reset handler, which gives the FPU full access (CPACR CP10 and CP11: a
// float instruction before this faults) and hands over to newlib's rdimon start-up (_start: .bss,
// the semihosting command line, the C++ constructors, main, exit with main's status through
// semihosting, which QEMU returns as its own exit status).
#include <cstdint>

extern "C" void _start();
extern "C" char __stack;

extern "C" [[noreturn]] void ricimaf_reset() {
  *reinterpret_cast<volatile std::uint32_t *>(0xE000ED88u) |= 0xFu << 20; // CPACR: CP10, CP11 full access
  __asm volatile("dsb\n\tisb" ::: "memory");
  _start();
  for (;;) {
  }
}

namespace {
// Faults and interrupts other than reset stop in a loop: the harness has no use for them, and a
// fault (a bad access, an FPU instruction before the CPACR write) is then a hang that QEMU's
// timeout reports, never a silent wrong result.
[[noreturn]] void stop() {
  for (;;) {
  }
}
} // namespace

__attribute__((section(".vectors"), used))
const void *const ricimaf_vectors[16] = {&__stack,
                                         reinterpret_cast<const void *>(&ricimaf_reset),
                                         reinterpret_cast<const void *>(&stop),
                                         reinterpret_cast<const void *>(&stop),
                                         reinterpret_cast<const void *>(&stop),
                                         reinterpret_cast<const void *>(&stop),
                                         reinterpret_cast<const void *>(&stop)};
