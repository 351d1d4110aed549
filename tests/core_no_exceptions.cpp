// Compiled with -fno-exceptions -fno-rtti: the core umbrella header alone must build and run so.
#include <ricimaf/ricimaf.hpp>

int main() {
  const ricimaf::DriveModelf model;
  ricimaf::Vector7<float> q = ricimaf::Vector7<float>::Zero();
  const ricimaf::Vector2<float> eta(10.f, 9.f), tau(0.01f, 0.02f);
  const ricimaf::Vector2<float> etadot = ricimaf::reduced_dynamics(model, q, eta, tau);
  const ricimaf::InverseResultTpl<float> inv = ricimaf::inverse_dynamics(model, q, eta, etadot);
  const ricimaf::ParamCheck chk = ricimaf::validate(model.params());
  // inverse after forward: the torques come back (float rounding, |tau| ~ 0.02 N m)
  const float err = (inv.tau - tau).cwiseAbs().maxCoeff();
  // the stepper law (docs/model.md section 13) at standstill and zero load angle: only the detent,
  // which is 0 at theta = 0, so no torque; the amplitude is T_hold I_run / I_rated
  // the RICIMAF robot has its motors: the optional's has_value() and operator*, no value() (it throws)
  if (!model.stepper().has_value()) return 1;
  const ricimaf::StepperMotorf motor(*model.stepper(), model.params().motor.gear_ratio);
  const float t0 = motor.amplitude(0.f), tau0 = motor.wheel_torque(0.f, 0.f, 0.f);
  const bool stepper_ok = std::abs(t0 - 0.4f * 1.2f / 1.7f) < 1e-6f && tau0 == 0.f;
  return (chk.ok && err < 1e-5f && stepper_ok) ? 0 : 1;
}
