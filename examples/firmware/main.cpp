// Bare-metal style main loop of a RICIMAF motor controller (Cortex-M4F, no OS): closed-loop
// tracking of a lemniscate (MODEL.md section 14) with the core's tracking controller in float.
//
// Every period: the encoder increments go into the core's exact-arc odometry and caster tracking
// (through MotorControllerTpl), the core's Kanayama loop and limits (tracking::TrackingControllerTpl)
// turn the reference and the pose estimate into the wheel-rate command, which the step generators
// run as the step rate of the coming period, and the stepper torque check says whether the motors
// can give that motion's feed-forward torque (MODEL.md section 13). The same headers run in the
// simulator (ricimaf-sim track), so what is simulated is what runs here.
//
// The hardware is stood in for by volatile variables: on a board the encoder counters and the
// step-rate outputs would be peripheral registers or DMA buffers, and the loop would wait for the
// control-period timer. `volatile` keeps the compiler from folding the controller away at compile
// time. With RICIMAF_FW_HOST_PERIODS defined (the host build) the loop runs that many periods and
// returns, so the same file can be run on a PC.
#include <cstdint>

#include "control_loop.hpp"

namespace {

// --- stand-ins for the peripherals -----------------------------------------------------------
volatile std::int32_t encoder_right = 0; // hardware counter of the right motor's encoder [counts]
volatile std::int32_t encoder_left = 0;  // same, left
volatile float out_rate[2];              // wheel-rate set-points for the step generators [rad/s]
volatile float out_accel[2];             // their change over the period / T [rad/s^2]
volatile float out_motor_torque[2];      // feed-forward motor torques (telemetry, or a current loop) [N m]
volatile float out_torque_margin[2];     // the motors' torque margin at the set-point [-]
volatile bool out_torque_fault = false;  // the motors cannot give the commanded motion under this load
volatile bool out_limited = false;       // the wheel-rate or acceleration limit shaped the command
volatile float out_error[3];             // tracking errors e_x, e_y [m], e_psi [rad] (telemetry)
volatile float out_pose[3];              // odometry (x, y, psi) for telemetry [m, m, rad]
volatile float out_caster;               // caster angle estimate [rad]
volatile std::uint32_t timer_ticks = 0;  // control-period timer (an interrupt would set it)

void wait_for_period() {
  // A board would sleep here (WFI) until the period timer fires; this stand-in simulates the
  // encoders turning by a few counts per period.
  encoder_right = encoder_right + 5;
  encoder_left = encoder_left + 3;
  timer_ticks = timer_ticks + 1;
}

} // namespace

int main() {
  using namespace ricimaf;
  // One period of the controller (control_loop.hpp: odometry, caster tracking, Kanayama, limits,
  // the torque check), the same code the emulated board's build runs (qemu/pil_main.cpp).
  firmware::ControlLoopf loop(encoder_right, encoder_left);
#ifdef RICIMAF_FW_HOST_PERIODS
  for (long k = 0; k < RICIMAF_FW_HOST_PERIODS; ++k) {
#else
  for (;;) {
#endif
    wait_for_period();
    const firmware::PeriodOutputsTpl<float> out = loop.period(timer_ticks, encoder_right, encoder_left);
    for (int i = 0; i < 2; ++i) {
      out_rate[i] = out.rate[i];
      out_accel[i] = out.accel[i];
      out_motor_torque[i] = out.motor_torque[i];
      out_torque_margin[i] = out.torque_margin[i];
    }
    out_torque_fault = out.torque_fault;
    out_limited = out.limited;
    for (int i = 0; i < 3; ++i) {
      out_error[i] = out.error[i];
      out_pose[i] = out.pose[i];
    }
    out_caster = out.caster;
  }
  return 0;
}
