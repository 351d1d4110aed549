// Using the library directly (no CLI): simulate a turn with SUNDIALS IDA, then ask the inverse
// question for a trapezoidal move, and print a few figures.
//
//   ./build/examples/simulate_api
#include <cstdio>
#include <vector>

#include <ricimaf/ida/simulator.hpp>
#include <ricimaf/ricimaf.hpp>

int main() {
  using namespace ricimaf;
  const Model model; // the RICIMAF values of docs/model.md section 3 (also in data/params.yaml)

  // 1. Forward: torques in. Ramp both wheels to 0.02 N m over 1 s, then drive only the right one.
  const std::vector<Breakpoint> torque = {
      {0.0, 0.0, 0.0}, {1.0, 0.02, 0.02}, {2.0, 0.02, 0.02}, {2.1, 0.02, 0.0}};
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::SIGMA] = 0.3; // caster turned by 0.3 rad at the start
  ida::Options opt;       // rtol 1e-8, atol 1e-10
  // The simulator owns its input: here a torque profile viewing `torque`, which outlives it.
  ida::Simulator<> sim(model, torque_profile(torque.data(), int(torque.size())), q0, Vector2<double>::Zero(),
                       0.0, opt);
  std::printf("t [s], x [m], y [m], psi [rad], sigma [rad], lateral force [N], N_caster [N]\n");
  for (int k = 0; k <= 8; ++k) {
    const double t = 0.5 * k;
    if (!sim.advance_to(t)) {
      std::fprintf(stderr, "solver failure: %s\n", sim.error().c_str());
      return 1;
    }
    const TrajectoryRow row = sim.row(); // q, rates, torques, floor forces, loads at t
    std::printf("%.2f, %.5f, %.5f, %.4f, %.4f, %.4f, %.3f\n", t, row.q[coord::X], row.q[coord::Y],
                row.q[coord::PSI], row.q[coord::SIGMA], row.lambda[LATERAL], row.loads.normal_caster);
  }
  const ida::Stats st = sim.stats();
  std::printf("IDA: %ld steps, %ld residual and %ld Jacobian evaluations\n", st.steps, st.residual_evals,
              st.jacobian_evals);

  // 2. Inverse: the torques a commanded motion needs (docs/model.md section 11), 0 -> 12 rad/s in 0.6 s.
  const std::vector<Breakpoint> rates = {{0.0, 0.0, 0.0}, {0.6, 12.0, 12.0}};
  const PiecewiseLinear wheel_rates(rates.data(), int(rates.size()));
  MotionIntegrator motion(model, wheel_rates, q0, 0.0, RkOptionsTpl<double>{1e-10, 1e-12, 0});
  motion.advance_to(0.3);
  const TrajectoryRow need = motion.row(); // the inverse dynamics at t = 0.3 s
  std::printf("at t = 0.3 s the ramp needs tau = (%.5f, %.5f) N m\n", need.tau[0], need.tau[1]);
  return 0;
}
