// Bare-metal style main loop of a RICIMAF motor controller (Cortex-M4F, no OS).
//
// The hardware is stood in for by volatile variables: on a board the encoder counters, the
// command mailbox and the torque outputs would be peripheral registers or DMA buffers, and the
// loop would wait for the control-period timer. `volatile` keeps the compiler from folding the
// controller away at compile time.
//
// With RICIMAF_FW_HOST_PERIODS defined (the host build) the loop runs that many periods and
// returns, so the same file can be run on a PC.
#include <cstdint>

#include "motor_controller.hpp"

namespace {

// --- stand-ins for the peripherals -----------------------------------------------------------
volatile std::int32_t encoder_right = 0;  // hardware counter of the right motor's encoder [counts]
volatile std::int32_t encoder_left = 0;   // same, left
volatile float command_u = 0.3f;          // target forward speed [m/s]
volatile float command_omega = 0.5f;      // target yaw rate [rad/s]
volatile float command_u_rate = 0.5f;     // how fast to ramp the speed towards it [m/s^2]
volatile float command_omega_rate = 2.0f; // and the yaw rate [rad/s^2]
volatile float out_rate[2];               // wheel-rate set-points for the step generators [rad/s]
volatile float out_accel[2];              // their ramp over the period [rad/s^2]
volatile float out_motor_torque[2];       // feed-forward motor torques (telemetry, or a current loop) [N m]
volatile float out_torque_margin[2];      // the motors' torque margin at the set-point [-]
volatile bool out_torque_fault = false;   // the motors cannot hold the commanded speed under this load
volatile float out_pose[3];               // odometry (x, y, psi) for telemetry [m, m, rad]
volatile float out_caster;                // caster angle estimate [rad]
volatile std::uint32_t timer_ticks = 0;   // control-period timer (an interrupt would set it)

void wait_for_period() {
  // A board would sleep here (WFI) until the period timer fires; this stand-in simulates the
  // encoders turning by a few counts per period.
  encoder_right = encoder_right + 5;
  encoder_left = encoder_left + 3;
  timer_ticks = timer_ticks + 1;
}

/// The rate [1/s] that moves `from` to `to` within one period `period` [s], at most `max_rate`.
float ramp_rate(float from, float to, float max_rate, float period) {
  const float step = to - from, limit = max_rate * period;
  if (step > limit) return max_rate;
  if (step < -limit) return -max_rate;
  return step / period;
}

} // namespace

int main() {
  ricimaf::firmware::ControllerConfigf config;
  config.counts_per_rev = 4096;
  config.period = 1e-3f;
  ricimaf::firmware::MotorControllerf controller(config);

  std::int32_t last_right = encoder_right, last_left = encoder_left;
  ricimaf::Twistf twist; // what the step generators are commanded now; ramps towards the target
#ifdef RICIMAF_FW_HOST_PERIODS
  for (long k = 0; k < RICIMAF_FW_HOST_PERIODS; ++k) {
#else
  for (;;) {
#endif
    wait_for_period();
    const std::int32_t right = encoder_right, left = encoder_left;
    // Counter differences in unsigned arithmetic: a wrapping 32-bit (or 16-bit, sign-extended)
    // hardware counter gives the right increment across the wrap.
    controller.update(std::int32_t(std::uint32_t(right) - std::uint32_t(last_right)),
                      std::int32_t(std::uint32_t(left) - std::uint32_t(last_left)));
    last_right = right;
    last_left = left;

    // Ramp towards the target at the requested rates; the set-point checks that the steppers can
    // give the torque of that ramp and scales it down when they cannot (MODEL.md section 13).
    ricimaf::Twistf rate;
    rate.u = ramp_rate(twist.u, command_u, command_u_rate, config.period);
    rate.omega = ramp_rate(twist.omega, command_omega, command_omega_rate, config.period);
    const ricimaf::firmware::SetpointTpl<float> sp = controller.setpoint(twist, rate);
    twist.u += sp.accel_scale * rate.u * config.period;
    twist.omega += sp.accel_scale * rate.omega * config.period;

    out_rate[0] = sp.wheel_rate[0];
    out_rate[1] = sp.wheel_rate[1];
    out_accel[0] = sp.wheel_accel[0];
    out_accel[1] = sp.wheel_accel[1];
    out_motor_torque[0] = sp.torque.motor_torque[0];
    out_motor_torque[1] = sp.torque.motor_torque[1];
    out_torque_margin[0] = sp.torque_margin[0];
    out_torque_margin[1] = sp.torque_margin[1];
    out_torque_fault = !sp.torque_ok;
    const ricimaf::Posef pose = controller.pose();
    out_pose[0] = pose.x;
    out_pose[1] = pose.y;
    out_pose[2] = pose.psi;
    out_caster = controller.caster_angle();
  }
  return 0;
}
