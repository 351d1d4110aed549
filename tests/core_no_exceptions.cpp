// Compiled with -fno-exceptions -fno-rtti: the core umbrella header alone must build and run so.
#include <ricimaf/ricimaf.hpp>

int main() {
  const ricimaf::Modelf model;
  ricimaf::Vector7<float> q = ricimaf::Vector7<float>::Zero();
  const ricimaf::Vector2<float> eta(10.f, 9.f), tau(0.01f, 0.02f);
  const ricimaf::Vector2<float> etadot = ricimaf::reduced_dynamics(model, q, eta, tau);
  const ricimaf::InverseResultTpl<float> inv = ricimaf::inverse_dynamics(model, q, eta, etadot);
  const ricimaf::ParamCheck chk = ricimaf::validate(model.params());
  // inverse after forward: the torques come back (float rounding, |tau| ~ 0.02 N m)
  const float err = (inv.tau - tau).cwiseAbs().maxCoeff();
  return (chk.ok && err < 1e-5f) ? 0 : 1;
}
