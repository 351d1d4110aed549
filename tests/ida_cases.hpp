/// \file ida_cases.hpp
/// \brief The two public `simulate` reference cases (tests/reference/*.scenario.yaml, transcribed
///        by hand so that these tests do not depend on the YAML loader) and a helper that runs a
///        case through ricimaf::ida::Simulator and collects ricimaf::TrajectoryRow values.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "output_times.hpp"
#include "ricimaf/ida/simulator.hpp"
#include "ricimaf/trajectory.hpp"

namespace ricimaf_test {

/// A torque-driven scenario (docs/files.md "Scenario file").
struct Scenario {
  std::string name;
  double duration = 0.0;    ///< [s]
  double output_step = 0.0; ///< [s]
  ricimaf::Vector7<double> q0 = ricimaf::Vector7<double>::Zero();
  ricimaf::Vector2<double> eta0 = ricimaf::Vector2<double>::Zero();
  std::vector<ricimaf::Breakpoint> torque;

  /// Output times k * output_step while <= duration, plus duration (docs/files.md).
  std::vector<double> output_times() const { return ricimaf_test::output_times(duration, output_step); }
};

/// tests/reference/straight_then_turn.scenario.yaml
inline Scenario straight_then_turn() {
  Scenario s;
  s.name = "straight_then_turn";
  s.duration = 6.0;
  s.output_step = 0.01;
  s.q0[ricimaf::coord::SIGMA] = 0.3;
  s.torque = {{0.0, 0.0, 0.0}, {1.0, 0.03, 0.03}, {3.0, 0.03, 0.03}, {3.1, 0.03, 0.0}, {6.0, 0.03, 0.0}};
  return s;
}

/// tests/reference/reverse_flip.scenario.yaml
inline Scenario reverse_flip() {
  Scenario s;
  s.name = "reverse_flip";
  s.duration = 4.0;
  s.output_step = 0.01;
  s.q0[ricimaf::coord::SIGMA] = 0.1;
  s.eta0 << 10.0, 10.0;
  s.torque = {{0.0, -0.04, -0.04}};
  return s;
}

/// Outcome of run_scenario().
struct Run {
  bool ok = false;
  std::string error;
  std::vector<ricimaf::TrajectoryRow> rows;
  std::vector<ricimaf::DaeVector<double>> ydot; ///< Simulator::ydot() at each row
  ricimaf::ida::Stats stats;
};

/// Runs a scenario with the given simulator (Simulator or detail::Integrator), one row per output
/// time, lambda from y (ricimaf::make_row).
template <typename Sim>
void collect(Sim &sim, const ricimaf::Model &model, const std::vector<double> &times, Run &run) {
  for (double t : times) {
    if (!sim.advance_to(t)) {
      run.ok = false;
      run.error = sim.error();
      run.stats = sim.stats();
      return;
    }
    const ricimaf::DaeVector<double> &y = sim.y(), &yd = sim.ydot();
    run.rows.push_back(ricimaf::make_row(model, sim.time(), y.segment<7>(ricimaf::IQ),
                                         y.segment<7>(ricimaf::IV), yd.segment<7>(ricimaf::IV), sim.torque(),
                                         ricimaf::Vector5<double>(y.segment<5>(ricimaf::ILAMBDA))));
    run.ydot.push_back(sim.ydot());
  }
  run.ok = true;
  run.stats = sim.stats();
}

inline Run run_scenario(const Scenario &s, const ricimaf::Model &model, const ricimaf::ida::Options &opt) {
  ricimaf::ida::Simulator<> sim(model, ricimaf::torque_profile(s.torque.data(), int(s.torque.size())), s.q0,
                                s.eta0, 0.0, opt);
  Run run;
  collect(sim, model, s.output_times(), run);
  return run;
}

} // namespace ricimaf_test
