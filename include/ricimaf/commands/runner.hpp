/// \file runner.hpp
/// \brief The integrator of a command's run, chosen once: the runners (run/loop.hpp) of both
///        integrators and with_runner(), which builds the one the options name and hands it to
///        the command's body (part of `ricimaf::commands`). The rk path integrates the reduced
///        ODE (docs/model.md section 7), the IDA path the DAE (docs/model.md section 8).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ricimaf/commands/options.hpp"
#include "ricimaf/ida/simulator.hpp"
#include "ricimaf/run/loop.hpp"

namespace ricimaf {
namespace commands {

/// A runner (run/loop.hpp) on the IDA simulator.
template <typename Input>
class IdaRunner {
public:
  /// The IDA simulator of the robot `model` under `input` from q0 [m, rad], eta0 [rad/s] (the run loop's
  /// runner, run/loop.hpp).
  IdaRunner(const Model &model, Input input, const Vector7<double> &q0, const Vector2<double> &eta0,
            const ida::Options &opt)
      : sim_(model, std::move(input), q0, eta0, 0.0, opt) {}
  /// Integrates to t [s]; false on a solver failure (the runner concept, run/loop.hpp).
  bool advance_to(double t) { return sim_.advance_to(t); }
  /// Reports every accepted IDA step (and a step ended at a sign change of a switching function).
  void observe_steps(run::StepObserver observer) {
    sim_.observe_steps([observer](double t_start, double t_end, const double *y) {
      observer(t_start, t_end, Eigen::Map<const Vector7<double>>(y + IQ),
               Vector2<double>(y[IV + coord::THETA_R], y[IV + coord::THETA_L]));
    });
  }
  /// Why the last advance_to() failed.
  std::string failure() const { return "solver failure: " + sim_.error(); }
  /// The physics at the time reached.
  TrajectoryRow row() const { return sim_.row(); }
  /// IDA's steps so far.
  long steps() const { return sim_.stats().steps; }
  /// The simulator.
  const ida::Simulator<Input> &simulator() const { return sim_; }

private:
  ida::Simulator<Input> sim_;
};

/// The Baumgarte damping [1/s] the IDA runs use instead of the velocity projection where this
/// build has none (ida::kProjectionAvailable false) and the options left alpha at 0. 10 1/s damps
/// the drift of A v without stiffening the DAE: bench10 over 200 s at the default tolerances,
/// plain DAE: max |A v| 8.1e-7 m/s with alpha 0, 3.0e-8 with 10 (the same 21 404 steps), 7.9e-7
/// with 100 and 6.0e-8 with 1000 (1.6x and 15x the steps); docs/reliability.md.
constexpr double kFallbackAlpha = 10.0;

/// The IDA settings of a command: the tolerances and step cap, Baumgarte damping alpha [1/s], the
/// velocity projection when `project`, rows at step ends when `stop_at_outputs`. Where this build
/// has no projection and `project` asks for it: the plain DAE with alpha (kFallbackAlpha when 0),
/// and `notes` gets a line that says so and why.
inline ida::Options ida_options(const Tolerances &tol, double alpha, bool project, bool stop_at_outputs,
                                std::vector<std::string> &notes) {
  ida::Options o;
  o.rtol = tol.rtol;
  o.atol = tol.atol;
  o.alpha = alpha;
  o.max_steps = tol.max_steps;
  o.stop_at_outputs = stop_at_outputs;
  o.project = project && ida::kProjectionAvailable;
  if (project && !ida::kProjectionAvailable) {
    if (o.alpha == 0.0) o.alpha = kFallbackAlpha;
    notes.push_back(
        "no velocity projection in this build: " + ida::projection_unavailable_reason() +
        "; the IDA path integrates the plain DAE of docs/model.md section 8 with Baumgarte damping "
        "alpha = " +
        run::summary_number(o.alpha) + " 1/s, so constraint_residual drifts (docs/ida.md)");
  }
  return o;
}

/// How a command integrates: the integrator and the settings of each (only those of `integrator`
/// are used), and what the IDA settings say of this build (ida_options(); empty for rk).
struct Integration {
  IntegratorKind integrator = IntegratorKind::Ida; ///< which integrator runs
  RkOptionsTpl<double> rk;                         ///< the rk path's settings
  ida::Options ida;                                ///< the IDA path's settings
  std::vector<std::string> notes;                  ///< what the settings say of this build
};

/// The Integration of a command that runs the IDA path with ida_options(tol, alpha, project,
/// stop_at_outputs) and the rk path with `rk`: the IDA settings (and their notes) only when
/// `integrator` is IDA.
inline Integration integration(IntegratorKind integrator, const RkOptionsTpl<double> &rk,
                               const Tolerances &tol, double alpha, bool project, bool stop_at_outputs) {
  Integration how;
  how.integrator = integrator;
  how.rk = rk;
  if (integrator == IntegratorKind::Ida)
    how.ida = ida_options(tol, alpha, project, stop_at_outputs, how.notes);
  return how;
}

/// Builds the runner of `how.integrator` on `input` (run::RkRunner with how.rk, IdaRunner with
/// how.ida) from the state q0, eta0 at t = 0 and returns `body(runner)`: a command's run written
/// once for both integrators (a generic lambda). Both instantiations of `body` must return the
/// same type. \throws what the simulator's constructor throws (std::invalid_argument for inputs
/// the integrator refuses), what `body` throws.
template <typename Input, typename Body>
auto with_runner(const Model &model, Input input, const Vector7<double> &q0, const Vector2<double> &eta0,
                 const Integration &how, Body &&body) {
  if (how.integrator == IntegratorKind::Rk) {
    run::RkRunner<Input> runner(model, std::move(input), q0, eta0, how.rk);
    return body(runner);
  }
  IdaRunner<Input> runner(model, std::move(input), q0, eta0, how.ida);
  return body(runner);
}

} // namespace commands
} // namespace ricimaf
