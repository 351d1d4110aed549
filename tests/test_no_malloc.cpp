// Core calls never allocate: every core function and both core integrators (also in the closed
// loop of docs/model.md section 14) under EIGEN_RUNTIME_NO_MALLOC with allocation disallowed (Eigen then
// checks every heap allocation with eigen_assert). Eigen's own eigen_assert is compiled out under
// NDEBUG, as in the README's Release build, which would make this test unable to fail: here
// eigen_assert throws, in every build type, and the last test case shows an allocation is caught.
#include <stdexcept>

namespace ricimaf_test {
/// What a failed eigen_assert throws in this test.
struct EigenAssertion : std::logic_error {
  using std::logic_error::logic_error;
};
} // namespace ricimaf_test
#define eigen_assert(x)                                                                                      \
  do {                                                                                                       \
    if (!(x)) throw ricimaf_test::EigenAssertion(#x);                                                        \
  } while (false)
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <ricimaf/ricimaf.hpp>

using namespace ricimaf;

namespace {
template <typename S>
S exercise_core() {
  const DriveModelTpl<S> model; // the robot with its motors (the stepper held in place, no heap)
  Vector7<S> q = Vector7<S>::Zero();
  q[coord::SIGMA] = S(0.3);
  q[coord::PSI] = S(0.2);
  const Vector2<S> eta(S(10), S(8)), tau(S(0.02), S(0.01));
  Eigen::internal::set_is_malloc_allowed(false);
  S acc = 0;
  const TwistTpl<S> tw = twist_from_wheel_rates(model, eta);
  acc += wheel_rates_from_twist(model, tw).sum();
  acc += wheel_rate_jacobian(model, q[coord::PSI]).sum() + pose_rate_jacobian_pinv(q[coord::PSI]).sum();
  acc += integrate_arc(PoseTpl<S>{}, tw, S(0.1)).x;
  const Vector7<S> qd = coordinate_rates(model, q, eta);
  acc += constraint_matrix(model, q).sum() + constraint_matrix_dot(model, q, qd).sum();
  acc += null_space_basis(model, q).sum() + null_space_basis_dot(model, q, eta).sum();
  acc += mass_matrix(model, q).sum() + bias_forces(model, q, qd).sum() + kinetic_energy(model, q, qd);
  acc += forward_dynamics_kkt(model, q, qd, tau).lambda.sum();
  acc += reduced_dynamics(model, q, eta, tau).sum();
  const InverseResultTpl<S> inv = inverse_dynamics(model, q, eta, Vector2<S>(S(1), S(2)));
  acc += contact_loads(model, q[coord::SIGMA], inv.lambda).normal_r;
  DaeInitialTpl<S> init = dae_consistent_initial(model, q, eta, tau);
  acc += dae_residual(model, init.y, init.ydot, tau).sum();
  acc += dae_jacobian(model, init.y, init.ydot, S(100)).sum();
  BreakpointTpl<S> bp[2] = {{S(0), S(0), S(0)}, {S(0.5), S(0.02), S(0.03)}};
  const PiecewiseLinearTpl<S> prof(bp, 2);
  ReducedSimulatorTpl<S> sim(model, prof, q, eta, S(0));
  sim.advance_to(S(1));
  acc += sim.q()[coord::X];
  MotionIntegratorTpl<S> mi(model, prof, q, S(0));
  mi.advance_to(S(1));
  acc += mi.q()[coord::X];
  acc += make_row(model, S(0), q, qd, qd, tau, inv.lambda).kinetic_energy;
  acc += sim.row().kinetic_energy + mi.row().kinetic_energy;
  // the stepper drives (docs/model.md section 13)
  const DriveModelTpl<S> copy(model.drive_params());
  const StepperMotorTpl<S> motor(*copy.stepper(), S(2));
  S d1 = 0, d2 = 0, d3 = 0;
  acc += motor.amplitude(S(40), &d1) + d1 + motor.pullout_torque(S(20));
  acc += motor.wheel_torque(S(0.01), S(0.005), S(19), &d1, &d2, &d3) + d1 + d2 + d3;
  acc += motor.motor_torque(S(0.3), S(0.1), S(38), &d1, &d2, &d3) + d1 + d2 + d3;
  acc += S(StepperMotorTpl<S>::lost_steps(S(7))) + StepperMotorTpl<S>::torque_margin(S(0.2));
  acc += motor.steady_torque_margin(S(0.1), S(5)) + motor.load_angle(S(1), S(0.99)) +
         motor.wheel_torque_limit(S(3));
  PullOutRowTpl<S> rows[16];
  acc += S(pullout_curve(motor, S(0.04), rows, 16)) + rows[15].wheel_rate;
  acc += S(validate(*model.stepper()).ok) + S(validate(model.drive_params()).ok);
  // closed-loop tracking (docs/model.md section 14): both drives' loops on the core's integrator, which
  // run the references, the outer loop, the limits, the computed torque, the odometry and the
  // caster tracking at every sample
  const tracking::ReferenceTpl<S> ref = tracking::ReferenceTpl<S>::lemniscate({S(0), S(0), S(1), S(0.3)});
  tracking::ControllerSettingsTpl<S> cs;
  cs.limits.max_rate = S(25);
  cs.limits.max_accel = S(100);
  const tracking::SensingSettingsTpl<S> ss;
  ReducedSimulatorTpl<S, tracking::TorqueLoopTpl<S>> ts(
      model, tracking::TorqueLoopTpl<S>(model, ref, cs, ss, tracking::ComputedTorqueDriveTpl<S>(S(50))), q,
      eta, S(0));
  ts.advance_to(S(0.05));
  acc += ts.q()[coord::X] + ts.input().estimate().pose.x;
  cs.outer = tracking::LookaheadGainsTpl<S>{};
  ReducedSimulatorTpl<S, tracking::StepperLoopTpl<S>> ss_sim(
      model,
      tracking::StepperLoopTpl<S>(model, ref, cs, ss,
                                  tracking::StepRateDriveTpl<S>(StepperPairTpl<S>(model), true)),
      q, eta, S(0));
  ss_sim.advance_to(S(0.05));
  acc += ss_sim.q()[coord::X] + ss_sim.input().drive().theta_cmd(S(0.05))[0];
  const tracking::ReferenceSampleTpl<S> rows_ref[2] = {{S(0), S(0), S(0), S(0), S(0.1), S(0)},
                                                       {S(1), S(0.1), S(0), S(0), S(0.1), S(0)}};
  acc += tracking::ReferenceTpl<S>::samples(rows_ref, 2, true).at(S(0.5)).x;
  Eigen::internal::set_is_malloc_allowed(true);
  return acc;
}
} // namespace

TEMPLATE_TEST_CASE("core calls run with heap allocation disallowed", "[nomalloc]", float, double) {
  const TestType acc = exercise_core<TestType>();
  CHECK(std::isfinite(acc)); // Eigen would have aborted on any allocation
}

TEST_CASE("the no-malloc guard is active (the test can fail)", "[nomalloc]") {
  // A dynamic-size matrix must allocate: with allocation disallowed the guard must throw, in
  // this Release or Debug build alike.
  Eigen::internal::set_is_malloc_allowed(false);
  CHECK_FALSE(Eigen::internal::is_malloc_allowed());
  bool caught = false;
  try {
    Eigen::VectorXd v(100);
    v.setZero();
  } catch (const ricimaf_test::EigenAssertion &) {
    caught = true;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(caught);
  CHECK(Eigen::internal::is_malloc_allowed());
}
