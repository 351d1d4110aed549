// The firmware's control period (../control_loop.hpp) on scripted input, for the emulated board
// (mps2-an386 under QEMU, files through semihosting) and, compiled for the host, its twin.
//
//     pil_main IN OUT     (on the board: semihosting arguments, scripts/check-firmware-qemu.sh)
//
// IN: one line per control period, "right left": the encoder counters [counts] read at the start
// of that period (the first line: at t = 0, before the first period). OUT: one line per period,
// the outputs' float bit patterns in hex (exact), in the order rate_r rate_l accel_r accel_l
// motor_torque_r motor_torque_l margin_r margin_l e_x e_y e_psi x y psi caster, then the two flags.
// Standard output: the periods run and, on the board, the SysTick ticks spent in the periods
// (with -icount shift=0 QEMU runs one instruction per ns and the 25 MHz SysTick ticks every 40
// instructions; a calibration loop of known length is timed too).
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "control_loop.hpp"

#ifndef RICIMAF_PIL_SCALAR
#define RICIMAF_PIL_SCALAR float
#endif

namespace {

using Scalar = RICIMAF_PIL_SCALAR;

unsigned long bits(float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

#if defined(__arm__)
volatile std::uint32_t *const kSysTick = reinterpret_cast<volatile std::uint32_t *>(0xE000E010u);
void systick_start() {
  kSysTick[1] = 0xFFFFFFu; // RVR
  kSysTick[2] = 0;         // CVR
  kSysTick[0] = 5;         // CSR: enable, processor clock
}
std::uint32_t systick_now() {
  return kSysTick[2];
}
/// Ticks from a to b of the 24-bit down-counter (b read after a; less than one wrap apart).
std::uint32_t ticks(std::uint32_t a, std::uint32_t b) {
  return (a - b) & 0xFFFFFFu;
}
#endif

} // namespace

int main(int argc, char **argv) {
  if (argc < 3) {
    std::printf("usage: pil_main IN OUT\n");
    return 2;
  }
  std::FILE *in = std::fopen(argv[1], "r");
  std::FILE *out = std::fopen(argv[2], "w");
  if (!in || !out) {
    std::printf("pil_main: cannot open %s or %s\n", argv[1], argv[2]);
    return 2;
  }
  long right = 0, left = 0;
  if (std::fscanf(in, "%ld %ld", &right, &left) != 2) {
    std::printf("pil_main: %s has no first line\n", argv[1]);
    return 2;
  }
  ricimaf::firmware::ControlLoopTpl<Scalar> loop(static_cast<std::int32_t>(right),
                                                 static_cast<std::int32_t>(left));
  unsigned long spent = 0, longest = 0; // SysTick ticks (32 bits: 4e9 ticks are 1.6e11 instructions)
  std::uint32_t tick = 0;
#if defined(__arm__)
  systick_start();
#endif
  while (std::fscanf(in, "%ld %ld", &right, &left) == 2) {
    ++tick;
#if defined(__arm__)
    const std::uint32_t a = systick_now();
#endif
    const ricimaf::firmware::PeriodOutputsTpl<Scalar> o =
        loop.period(tick, std::int32_t(right), std::int32_t(left));
#if defined(__arm__)
    const std::uint32_t d = ticks(a, systick_now());
    spent += d;
    longest = d > longest ? d : longest;
#endif
    const Scalar v[15] = {
        o.rate[0],         o.rate[1],          o.accel[0],         o.accel[1], o.motor_torque[0],
        o.motor_torque[1], o.torque_margin[0], o.torque_margin[1], o.error[0], o.error[1],
        o.error[2],        o.pose[0],          o.pose[1],          o.pose[2],  o.caster};
    for (const Scalar x : v)
      if (sizeof(Scalar) == sizeof(float))
        std::fprintf(out, "%08lx ", bits(float(x)));
      else
        std::fprintf(out, "%.17g ", double(x));
    std::fprintf(out, "%d %d\n", int(o.torque_fault), int(o.limited));
  }
  std::fclose(out);
  std::printf("periods %lu\n", (unsigned long)tick);
#if defined(__arm__)
  // Calibration: 2 x 10^6 instructions (a subs and a bne per turn) in ticks.
  const std::uint32_t c0 = systick_now();
  std::uint32_t n = 1000000u;
  __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n)::"cc");
  const std::uint32_t c1 = systick_now();
  std::printf("ticks_in_periods %lu\nlongest_period_ticks %lu\ncalibration_ticks_per_2e6_instructions %lu\n",
              spent, longest, static_cast<unsigned long>(ticks(c0, c1)));
#endif
  return 0;
}
