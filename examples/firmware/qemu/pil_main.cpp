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

// The processor-in-the-loop stream ("-" for IN and OUT): one line of counters in, one line of
// outputs out, every period. On the board it is the MPS2's UART0 (CMSDK APB UART at 0x40004000:
// DATA, STATE bit 0 TX full and bit 1 RX full, CTRL bits 0 and 1 TX and RX enable, BAUDDIV at
// least 16), which QEMU connects to its standard input and output with -serial stdio: QEMU's
// semihosting console answers a read at once with no byte when none has arrived, so it cannot
// carry a conversation. On the host, standard input and output.
#if defined(__arm__)
volatile std::uint32_t *const kUart = reinterpret_cast<volatile std::uint32_t *>(0x40004000u);
void stream_start() {
  kUart[4] = 16; // BAUDDIV
  kUart[2] = 3;  // CTRL: TX and RX enabled
}
int stream_getc() {
  while (!(kUart[1] & 2u)) { // wait for a byte
  }
  return int(kUart[0] & 0xFFu);
}
void stream_puts(const char *text) {
  for (; *text; ++text) {
    while (kUart[1] & 1u) { // wait while the transmitter is full
    }
    kUart[0] = std::uint32_t(static_cast<unsigned char>(*text));
  }
}
#else
void stream_start() {}
int stream_getc() {
  return std::getchar();
}
void stream_puts(const char *text) {
  std::fputs(text, stdout);
  std::fflush(stdout);
}
#endif

/// Reads "right left" into the two counters; false at the end of the input (the end of the file,
/// or in the stream a line "end" or the end of standard input).
bool read_counts(std::FILE *in, bool streaming, long &right, long &left) {
  if (!streaming) return std::fscanf(in, "%ld %ld", &right, &left) == 2;
  char line[64];
  std::size_t n = 0;
  for (;;) {
    const int c = stream_getc();
    if (c == EOF) return false;
    if (c == '\n') break;
    if (n + 1 < sizeof line) line[n++] = char(c);
  }
  line[n] = 0;
  return std::strcmp(line, "end") != 0 && std::sscanf(line, "%ld %ld", &right, &left) == 2;
}

/// The outputs of one period as one line (float bit patterns in hex, or a double's 17 digits).
template <typename T>
void write_line(std::FILE *out, bool streaming, const ricimaf::firmware::PeriodOutputsTpl<T> &o) {
  const T v[15] = {o.rate[0],         o.rate[1],          o.accel[0],         o.accel[1], o.motor_torque[0],
                   o.motor_torque[1], o.torque_margin[0], o.torque_margin[1], o.error[0], o.error[1],
                   o.error[2],        o.pose[0],          o.pose[1],          o.pose[2],  o.caster};
  char line[15 * 26 + 8];
  std::size_t n = 0;
  for (const T x : v)
    n += std::size_t(sizeof(T) == sizeof(float)
                         ? std::snprintf(line + n, sizeof line - n, "%08lx ", bits(float(x)))
                         : std::snprintf(line + n, sizeof line - n, "%.17g ", double(x)));
  std::snprintf(line + n, sizeof line - n, "%d %d\n", int(o.torque_fault), int(o.limited));
  if (streaming)
    stream_puts(line);
  else
    std::fputs(line, out);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    std::printf("usage: pil_main IN OUT\n");
    return 2;
  }
  // "- -": the processor-in-the-loop stream of `ricimaf-sim track --pil` (above).
  const bool streaming = std::strcmp(argv[1], "-") == 0 && std::strcmp(argv[2], "-") == 0;
  std::FILE *in = streaming ? stdin : std::fopen(argv[1], "r");
  std::FILE *out = streaming ? stdout : std::fopen(argv[2], "w");
  if (streaming) stream_start();
  if (!in || !out) {
    std::printf("pil_main: cannot open %s or %s\n", argv[1], argv[2]);
    return 2;
  }
  long right = 0, left = 0;
  if (!read_counts(in, streaming, right, left)) {
    if (!streaming) std::printf("pil_main: %s has no first line\n", argv[1]);
    return 2;
  }
  ricimaf::firmware::ControlLoopTpl<Scalar> loop(static_cast<std::int32_t>(right),
                                                 static_cast<std::int32_t>(left));
  // In the loop the simulator needs a command at t = 0 too: a period at tick 0 on the first
  // counters (no increment; the reference at t = 0).
  if (streaming) {
    write_line(out, true, loop.period(0, std::int32_t(right), std::int32_t(left)));
  }
  unsigned long spent = 0, longest = 0; // SysTick ticks (32 bits: 4e9 ticks are 1.6e11 instructions)
  std::uint32_t tick = 0;
#if defined(__arm__)
  systick_start();
#endif
  while (read_counts(in, streaming, right, left)) {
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
    write_line(out, streaming, o);
  }
  if (streaming) return 0; // the simulator sent "end": the run is over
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
