#include <ricimaf/ricimaf.hpp>

int main() {
  const ricimaf::Model model;
  const ricimaf::Twist tw = ricimaf::twist_from_wheel_rates(model, 10.0, 10.0);
  return tw.u > 0.39 && tw.u < 0.41 ? 0 : 1; // 0.4 m/s
}
