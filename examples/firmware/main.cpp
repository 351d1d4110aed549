// Bare-metal style main loop of a RICIMAF motor controller (Cortex-M4F, no OS): closed-loop
// tracking of a lemniscate (docs/model.md section 14) with the core's tracking controller in float.
//
// Every period: the encoder increments go into the core's exact-arc odometry and caster tracking
// (through MotorControllerTpl), the core's Kanayama loop and limits (tracking::TrackingControllerTpl)
// turn the reference and the pose estimate into the wheel-rate command, which the step generators
// run as the step rate of the coming period, and the stepper torque check says whether the motors
// can give that motion's feed-forward torque (docs/model.md section 13). The same headers run in the
// simulator (ricimaf-sim track), so what is simulated is what runs here.
//
// The hardware is stood in for by volatile variables: on a board the encoder counters and the
// step-rate outputs would be peripheral registers or DMA buffers, and the loop would wait for the
// control-period timer. `volatile` keeps the compiler from folding the controller away at compile
// time. With RICIMAF_FW_HOST_PERIODS defined (the host build) the loop runs that many periods and
// returns, so the same file can be run on a PC.
#include <cstdint>
#include <variant>

// RICIMAF_FW_CONFIG selects how much of the controller is linked (docs/firmware.md, "Size"):
// 1 the odometry and caster tracking alone, 2 those and the stepper torque check of a commanded
// ramp, 3 (the default) the full tracking loop.
#ifndef RICIMAF_FW_CONFIG
#define RICIMAF_FW_CONFIG 3
#endif

#if RICIMAF_FW_CONFIG == 3
#include "control_loop.hpp" // the period of the full loop, which the emulated board's build runs too
#else
#include "motor_controller.hpp"
#endif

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
#if RICIMAF_FW_CONFIG == 2
volatile float in_accel = 0.5f; // configuration 2's commanded wheel acceleration [rad/s^2]
#endif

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
  firmware::ControllerConfigf config;
  config.counts_per_rev = 4096;
  config.period = 1e-3f;
  // Your robot: every field of config.params starts at the RICIMAF value (data/params.yaml);
  // set the ones you measured (docs/firmware.md, "Your own parameters"), e.g.
  config.params.robot.geometry.wheel_radius = 0.04f;                                // r [m]
  config.params.robot.inertia.chassis_mass = 1.5f;                                  // m_c [kg]
  if (config.params.stepper.has_value()) config.params.stepper->run_current = 1.2f; // I_run [A RMS]
  // Check them before the controller is built: its model's constructor would trap on an invalid
  // value (no exceptions here). validate() names the first key out of range; stay in a safe state.
  if (!validate(config.params).ok) {
    for (;;)
      out_torque_fault = true; // a volatile store each time round: the loop is not UB
  }
#if RICIMAF_FW_CONFIG == 3
  // One period of the full loop (control_loop.hpp: odometry, caster tracking, Kanayama with the
  // settings of examples/tracking/lemniscate_kanayama_stepper.yaml, the limits, the torque
  // check): the same code the emulated board's build runs (qemu/pil_main.cpp, docs/firmware.md).
  firmware::ControlLoopf loop(config, encoder_right, encoder_left);
#else
  firmware::MotorControllerf controller(config);
  std::int32_t last_right = encoder_right, last_left = encoder_left;
#if RICIMAF_FW_CONFIG >= 2
  Vector2<float> previous = Vector2<float>::Zero(); // the step rate of the last period
#endif
#endif
#ifdef RICIMAF_FW_HOST_PERIODS
  for (long k = 0; k < RICIMAF_FW_HOST_PERIODS; ++k) {
#else
  for (;;) {
#endif
    wait_for_period();
#if RICIMAF_FW_CONFIG == 3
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
#else
    const std::int32_t right = encoder_right, left = encoder_left;
    // Counter differences in unsigned arithmetic: a wrapping 32-bit (or 16-bit, sign-extended)
    // hardware counter gives the right increment across the wrap.
    controller.update(std::int32_t(std::uint32_t(right) - std::uint32_t(last_right)),
                      std::int32_t(std::uint32_t(left) - std::uint32_t(last_left)));
    last_right = right;
    last_left = left;

#if RICIMAF_FW_CONFIG >= 2
    // Configuration 2: no tracking; a wheel-rate ramp at `in_accel` (a volatile stand-in for a
    // commanded acceleration) is the motion whose torque is checked.
    const Vector2<float> accel(in_accel, in_accel), rate = previous + accel * config.period;
    previous = rate;

    // The stepper torque check of the motion commanded (docs/model.md section 13).
    const firmware::SetpointTpl<float> sp = controller.setpoint(
        twist_from_wheel_rates(controller.model(), rate), twist_from_wheel_rates(controller.model(), accel));

    out_rate[0] = rate[0];
    out_rate[1] = rate[1];
    out_accel[0] = accel[0];
    out_accel[1] = accel[1];
    out_motor_torque[0] = sp.torque.motor_torque[0];
    out_motor_torque[1] = sp.torque.motor_torque[1];
    out_torque_margin[0] = sp.torque_margin[0];
    out_torque_margin[1] = sp.torque_margin[1];
    out_torque_fault = !sp.torque_ok || sp.accel_scale < 1.0f;
#endif
    const Posef pose = controller.pose();
    out_pose[0] = pose.x;
    out_pose[1] = pose.y;
    out_pose[2] = pose.psi;
    out_caster = controller.caster_angle();
#endif
  }
  return 0;
}
