// Shared helpers of the core tests: parameter sets (RICIMAF and unusual ones) and random states.
#pragma once

#include <random>
#include <string>
#include <utility>
#include <vector>

#include <ricimaf/ricimaf.hpp>

namespace ricimaf_test {

using namespace ricimaf;

/// A named parameter set.
template <typename S>
struct NamedParams {
  std::string name;
  ParamsTpl<S> params;
};

/// RICIMAF (docs/model.md section 3) and the unusual layouts the issues name: a rear caster, a
/// centre of mass behind the axle, a large trail, friction everywhere, a massless caster.
template <typename S>
std::vector<NamedParams<S>> parameter_sets(bool include_massless = true) {
  std::vector<NamedParams<S>> sets;
  ParamsTpl<S> p;
  sets.push_back({"ricimaf", p});
  ParamsTpl<S> rear = p;
  rear.geometry.caster_pivot_offset = S(-0.08);
  rear.geometry.com_offset = S(-0.01);
  sets.push_back({"rear caster", rear});
  ParamsTpl<S> back = p;
  back.geometry.com_offset = S(-0.03);
  sets.push_back({"negative com offset", back});
  ParamsTpl<S> trail = p;
  trail.geometry.caster_trail = S(0.08);
  trail.geometry.caster_wheel_radius = S(0.03);
  trail.inertia.caster_wheel_mass = S(0.2);
  sets.push_back({"large trail, heavy caster", trail});
  ParamsTpl<S> fr = p;
  fr.friction.axle_viscous = S(2e-3);
  fr.friction.swivel_viscous = S(1e-4);
  fr.motor.gear_ratio = S(3);
  sets.push_back({"friction and gearbox", fr});
  if (include_massless) {
    ParamsTpl<S> ml = p;
    ml.inertia.fork_mass = S(0);
    ml.inertia.fork_yaw_inertia = S(0);
    ml.inertia.caster_wheel_mass = S(0);
    ml.inertia.caster_wheel_spin_inertia = S(0);
    ml.inertia.caster_wheel_yaw_inertia = S(0);
    sets.push_back({"massless caster", ml});
  }
  return sets;
}

/// Random configurations and wheel rates over the whole range: angles in (-4, 4) rad,
/// positions in (-2, 2) m, wheel rates in (-30, 30) rad/s (1.2 m/s).
template <typename S>
struct RandomStates {
  std::mt19937 gen{12345u};
  Vector7<S> q() {
    std::uniform_real_distribution<double> pos(-2.0, 2.0), ang(-4.0, 4.0);
    Vector7<S> v;
    v << S(pos(gen)), S(pos(gen)), S(ang(gen)), S(ang(gen)), S(ang(gen)), S(ang(gen)), S(ang(gen));
    return v;
  }
  Vector2<S> eta(double scale = 30.0) {
    std::uniform_real_distribution<double> d(-scale, scale);
    return Vector2<S>(S(d(gen)), S(d(gen)));
  }
  /// An arbitrary (not necessarily admissible) coordinate rate.
  Vector7<S> qdot(double scale = 2.0) {
    std::uniform_real_distribution<double> d(-scale, scale);
    Vector7<S> v;
    for (int i = 0; i < 7; ++i)
      v[i] = S(d(gen));
    return v;
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
};

/// Largest absolute entry.
template <typename Derived>
double max_abs(const Eigen::MatrixBase<Derived> &m) {
  return double(m.cwiseAbs().maxCoeff());
}

} // namespace ricimaf_test
