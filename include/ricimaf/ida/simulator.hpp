/// \file simulator.hpp
/// \brief Simulation of the RICIMAF robot with SUNDIALS IDA (target `ricimaf::ida`): the DAE of
///        docs/model.md section 8 under a wheel-torque input (input.hpp).
///
/// The pieces, one concern per file: sundials.hpp (headers, version checks, owning handles),
/// vector_ops.hpp (fixed-size N_Vector operations), linear_solver.hpp (the structured LU of the
/// iteration matrix), integrator.hpp (options, counters, the integration with its events,
/// restarts and velocity projection), and this file, the public Simulator.
///
/// Not part of the core umbrella header ricimaf/ricimaf.hpp: include it explicitly and link
/// `ricimaf::ida` (SUNDIALS 6.x: IDA, serial N_Vector, dense matrix).
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "ricimaf/ida/integrator.hpp"
#include "ricimaf/trajectory.hpp"

namespace ricimaf {
namespace ida {

/// Torque-driven simulation of the DAE of docs/model.md section 8 with SUNDIALS IDA.
///
/// Typical use: construct, then call advance_to() at each output time and read time(), y(),
/// ydot() and torque(), or row(). Memory is constant: nothing is stored per step.
/// \tparam Input the wheel torques (input.hpp); a scenario's TorqueProfile by default.
template <typename Input = TorqueProfile>
class Simulator {
public:
  /// The input's own states (component.hpp: 0 for an input without) and the unknowns, 19 + NZ.
  static constexpr int NZ = detail::Integrator<Input>::NZ;
  using YVector = typename detail::Integrator<Input>::YVector; ///< the DAE's unknowns y = (q, v, lambda) and
                                                               ///< the inputs' own states
  using ComponentState = ComponentStateTpl<double, NZ>;        ///< the inputs' own states (component.hpp)

  /// \param model the robot (copied)
  /// \param input wheel torques tau(t, q, v) [N m] (held by value; sampled here at t0)
  /// \param q0 initial coordinates (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad]
  /// \param eta0 initial wheel rates (thetadot_r, thetadot_l) [rad/s]; the other rates follow
  ///        from the constraints, v0 = S(q0) eta0
  /// \param t0 initial time [s]
  /// \param opt tolerances, Baumgarte damping, step cap, output mode
  /// Computes consistent initial values with dae_consistent_initial(). Throws
  /// std::invalid_argument for bad options or non-finite initial values, std::runtime_error when
  /// SUNDIALS cannot be set up.
  Simulator(const Model &model, Input input, const Vector7<double> &q0, const Vector2<double> &eta0,
            double t0, const Options &opt)
      : impl_(new detail::Integrator<Input>(model, std::move(input), q0, eta0, t0, opt)) {}

  /// Integrates to t >= time() [s], stopping (and restarting from consistent values) at every
  /// event of the input in between. \return false on solver failure (then error() says why, and
  /// time() / y() hold the point IDA reached); every later call returns false too.
  bool advance_to(double t) { return impl_->advance_to(t); }
  /// After a failure: what failed, the time reached, and SUNDIALS' flag name and message.
  const std::string &error() const { return impl_->error(); }
  /// Current time [s].
  double time() const { return impl_->time(); }
  /// (q, v, lambda, z) at time(): coordinates [m, rad], their rates [m/s, rad/s], floor forces [N],
  /// then the input's own states (none for an input without, component.hpp).
  const YVector &y() const { return impl_->y(); }
  /// d/dt of y() at time() (the lambda part is IDA's estimate and has no physical use).
  const YVector &ydot() const { return impl_->ydot(); }
  /// The input's own states at time() (empty for NZ = 0).
  ComponentState z() const { return impl_->z(); }
  /// The input's torques (tau_r, tau_l) [N m] at time().
  Vector2<double> torque() const { return impl_->torque(); }
  /// Solver counters, cumulative over the run.
  Stats stats() const { return impl_->stats(); }
  /// The robot's model.
  const Model &model() const { return impl_->model(); }
  /// The wheel-torque input.
  const Input &input() const { return impl_->input(); }
  /// Reports every accepted step: its start and end times [s] and (q, v, lambda) at its end
  /// (detail::Integrator::observe_steps), e.g. a report that must not depend on the output rows.
  void observe_steps(typename detail::Integrator<Input>::StepObserver observer) {
    impl_->observe_steps(std::move(observer));
  }

  /// The output row at time(): y's coordinates, rates and multipliers, the accelerations of ydot,
  /// the torques, the energy, |A v|, the loads and the input's states (trajectory.hpp).
  TrajectoryRow row() const {
    const YVector &Y = y(), &Yd = ydot();
    TrajectoryRow r =
        make_row(model(), time(), Y.template segment<NQ>(IQ), Y.template segment<NQ>(IV),
                 Yd.template segment<NQ>(IV), torque(), Vector5<double>(Y.template segment<NC>(ILAMBDA)));
    if constexpr (NZ > 0) r.z = z();
    return r;
  }

private:
  std::unique_ptr<detail::Integrator<Input>> impl_;
};

/// A profile of torques given where an input is expected is a torque profile input:
/// `ida::Simulator sim(model, PiecewiseLinear(points, n), ...)` is a Simulator<TorqueProfile>.
template <typename Storage>
Simulator(const Model &, PiecewiseLinearTpl<double, Storage>, const Vector7<double> &,
          const Vector2<double> &, double, const Options &) -> Simulator<TorqueProfileTpl<double, Storage>>;

} // namespace ida
} // namespace ricimaf
