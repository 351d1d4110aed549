// Constrained Lagrangian dynamics (docs/model.md sections 6-7): T, M, c, KKT, reduced and inverse
// dynamics, power, symmetry, the massless caster.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "test_support.hpp"

using namespace ricimaf;
using ricimaf_test::max_abs;
using ricimaf_test::RandomStates;

namespace {
double T_bodies(const Model &m, const Vector7<double> &q, const Vector7<double> &qd) {
  return kinetic_energy_bodies(m, q, qd).total();
}
Vector7<double> unit(int i) {
  return Vector7<double>::Unit(i);
}
} // namespace

TEMPLATE_TEST_CASE("M is symmetric, positive (semi-)definite, and 1/2 qdot^T M qdot is the body-by-body T",
                   "[dynamics][mass]", float, double) {
  using S = TestType;
  const double eps = std::numeric_limits<S>::epsilon();
  for (const auto &set : ricimaf_test::parameter_sets<S>()) {
    INFO(set.name);
    const ModelTpl<S> model(set.params);
    const bool massless = set.name == "massless caster";
    RandomStates<S> rs;
    for (int i = 0; i < 100; ++i) {
      const Vector7<S> q = rs.q();
      const Matrix7<S> M = mass_matrix(model, q);
      CHECK(max_abs(Matrix7<S>(M - M.transpose())) <= 4 * eps * max_abs(M));
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> es(M.template cast<double>());
      const double lmin = es.eigenvalues()[0], lmax = es.eigenvalues()[6];
      if (massless) {
        // the sigma and theta_c rows vanish: semi-definite, with exactly that null space
        CHECK(lmin > -16 * eps * lmax);
        const Matrix7x2<S> Sm = null_space_basis(model, q);
        const Matrix2<S> H = Sm.transpose() * M * Sm;
        CHECK(double(H.determinant()) > 0);
        CHECK(double(H(0, 0)) > 0);
      } else {
        // the smallest inertia is I_cd = 5.9e-7 kg m^2 against m = 1.645 kg: condition ~3e6
        CHECK(lmin > 1e-8);
      }
      const Vector7<S> qd = rs.qdot();
      const S T1 = kinetic_energy(model, q, qd);
      const S T2 = kinetic_energy_bodies(model, q, qd).total();
      const S T3 = S(0.5) * qd.dot(M * qd);
      CHECK(std::abs(double(T1 - T2)) <= 64 * eps * double(std::abs(T2)) + 1e-30);
      CHECK(std::abs(double(T3 - T2)) <= 64 * eps * double(std::abs(T2)) + 1e-30);
    }
  }
}

TEST_CASE("M equals the Hessian of the body-by-body kinetic energy", "[dynamics][mass]") {
  // T is quadratic in qdot, so M_ii = 2 T(e_i) and M_ij = T(e_i + e_j) - T(e_i) - T(e_j) exactly
  // (up to rounding): an independent route to every entry of M.
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int k = 0; k < 20; ++k) {
      const Vector7<double> q = rs.q();
      const Matrix7<double> M = mass_matrix(model, q);
      for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j) {
          const double h = i == j ? 2 * T_bodies(model, q, unit(i))
                                  : T_bodies(model, q, unit(i) + unit(j)) - T_bodies(model, q, unit(i)) -
                                        T_bodies(model, q, unit(j));
          CHECK(std::abs(M(i, j) - h) < 1e-14 * std::max(1.0, max_abs(M)));
        }
    }
  }
}

TEST_CASE("M_b's sigma derivatives equal central differences", "[dynamics][fd]") {
  // body_mass_block(order 1, 2) feed the DAE Jacobian and body_mass_dsigma_times the reduced
  // dynamics. Central differences with h = 1e-5: truncation h^2/6 |d3M/dsigma3| ~ 2e-11 |M|,
  // rounding eps |M| / h ~ 2e-11 |M|, so 1e-9 |M| leaves a margin of 50 and still fails on a
  // wrong sign or factor (the sigma-dependent entries are ~k = m_cw d and kp = m_cw d p).
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    for (double sigma : {-2.5, -0.3, 0.0, 0.4, 1.7, 3.0}) {
      INFO("sigma = " << sigma);
      const double h = 1e-5;
      const SinCos<double> sc(sigma), sp(sigma + h), sm(sigma - h);
      const double scale = std::max(1.0, max_abs(body_mass_matrix(model, sc)));
      const Vector7<double> x = (Vector7<double>() << 0.3, -1.2, 0.7, 5.0, -4.0, 2.2, 9.0).finished();
      // the hand-written fast products restate M_b's entries: against the one definition (the
      // matrix, built from body_mass_block), a few roundings of O(scale |x|) terms
      CHECK(max_abs(Vector7<double>(body_mass_times(model, sc, x) - body_mass_matrix(model, sc) * x)) <
            1e-14 * scale * max_abs(x));
      for (int order = 1; order <= 2; ++order) {
        const Matrix7<double> fd =
            (body_mass_matrix(model, sp, order - 1) - body_mass_matrix(model, sm, order - 1)) / (2 * h);
        CHECK(max_abs(Matrix7<double>(body_mass_matrix(model, sc, order) - fd)) < 1e-9 * scale);
        // the matrix-free product against the matrix
        CHECK(max_abs(Vector7<double>(body_mass_dsigma_times(model, sc, x, order) -
                                      body_mass_matrix(model, sc, order) * x)) < 1e-14 * scale * max_abs(x));
      }
    }
  }
}

TEST_CASE("c equals finite differences of the Lagrangian", "[dynamics][fd]") {
  // c = d/dt(dT/dqdot)|_{qddot = 0} - dT/dq = Mdot qdot - dT/dq (docs/model.md section 7), with
  // dT/dq and Mdot from central differences of the body-by-body T and of M along q + s qdot.
  // h = 1e-5: truncation ~h^2 |T'''| ~ 1e-10, rounding eps |T| / h ~ 1e-11 for T ~ 1 J.
  const double h = 1e-5;
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int k = 0; k < 40; ++k) {
      const Vector7<double> q = rs.q();
      const Vector7<double> qd = rs.qdot();
      Vector7<double> dTdq;
      for (int i = 0; i < 7; ++i)
        dTdq[i] = (T_bodies(model, q + h * unit(i), qd) - T_bodies(model, q - h * unit(i), qd)) / (2 * h);
      const Matrix7<double> Mdot = (mass_matrix(model, Vector7<double>(q + h * qd)) -
                                    mass_matrix(model, Vector7<double>(q - h * qd))) /
                                   (2 * h);
      const Vector7<double> c_fd = Mdot * qd - dTdq;
      const Vector7<double> c = bias_forces(model, q, qd);
      CHECK(max_abs(Vector7<double>(c - c_fd)) < 1e-8 * std::max(1.0, max_abs(c)));
    }
  }
}

TEST_CASE("KKT forward dynamics and the reduced route agree", "[dynamics][kkt]") {
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int k = 0; k < 100; ++k) {
      const Vector7<double> q = rs.q();
      const Vector2<double> eta = rs.eta();
      const Vector2<double> tau(rs.uniform(-0.2, 0.2), rs.uniform(-0.2, 0.2));
      const Vector7<double> qd = coordinate_rates(model, q, eta);
      const ForwardResultTpl<double> fw = forward_dynamics_kkt(model, q, qd, tau);
      const Vector2<double> etadot = reduced_dynamics(model, q, eta, tau);
      const Vector7<double> qdd_reduced =
          null_space_basis(model, q) * etadot + null_space_basis_dot(model, q, eta) * eta;
      // KKT conditioning: M spans 1e-7..1.6 and A ~ 1; a 12x12 LU loses ~1e8 of eps on the
      // caster rows whose accelerations reach ~1e5 rad/s^2 at 30 rad/s; compare relative to that.
      const double scale = std::max(1.0, max_abs(fw.qddot));
      CHECK(max_abs(Vector7<double>(fw.qddot - qdd_reduced)) < 1e-9 * scale);
      // the accelerations satisfy the differentiated constraint
      const Vector5<double> acc = constraint_matrix(model, q) * fw.qddot + constraint_bias(model, q, qd);
      CHECK(max_abs(acc) < 1e-9 * scale);
      // the KKT equations themselves, all 7 rows
      const Vector7<double> r = mass_matrix(model, q) * fw.qddot + bias_forces(model, q, qd) +
                                damping_forces(model, qd) - input_matrix<double>() * tau -
                                constraint_matrix(model, q).transpose() * fw.lambda;
      CHECK(max_abs(r) < 1e-9 * std::max(1.0, max_abs(fw.lambda)));
    }
  }
}

TEST_CASE("inverse dynamics after forward dynamics is the identity, with the same multipliers",
          "[dynamics][inverse]") {
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int k = 0; k < 100; ++k) {
      const Vector7<double> q = rs.q();
      const Vector2<double> eta = rs.eta();
      const Vector2<double> tau(rs.uniform(-0.2, 0.2), rs.uniform(-0.2, 0.2));
      const Vector2<double> etadot = reduced_dynamics(model, q, eta, tau);
      const InverseResultTpl<double> inv = inverse_dynamics(model, q, eta, etadot);
      // tau is O(0.1) N m; the terms it is the sum of reach |H etadot| ~ 1e2 for the fast cases
      CHECK(max_abs(Vector2<double>(inv.tau - tau)) < 1e-11 * std::max(1.0, max_abs(etadot)));
      const ForwardResultTpl<double> fw =
          forward_dynamics_kkt(model, q, coordinate_rates(model, q, eta), tau);
      CHECK(max_abs(Vector5<double>(inv.lambda - fw.lambda)) < 1e-9 * std::max(1.0, max_abs(fw.lambda)));
      // and lambda solves all 7 rows of the full equation (not only the 5 used to compute it)
      const Vector7<double> qd = coordinate_rates(model, q, eta);
      const Vector7<double> qdd =
          null_space_basis(model, q) * etadot + null_space_basis_dot(model, q, eta) * eta;
      const Vector7<double> r = mass_matrix(model, q) * qdd + bias_forces(model, q, qd) +
                                damping_forces(model, qd) - input_matrix<double>() * inv.tau -
                                constraint_matrix(model, q).transpose() * inv.lambda;
      CHECK(max_abs(r) < 1e-9 * std::max(1.0, max_abs(inv.lambda)));
    }
  }
}

TEST_CASE("power balance at a state: dT/dt = tau . thetadot - qdot^T D qdot", "[dynamics][power]") {
  // dT/dt along the motion from central differences of T(q + s qdot, qdot + s qddot); T'' ~ 1e2 J/s^2
  // at most here, so with h = 1e-6 the truncation h^2 T''' and the rounding eps T / h are < 1e-8.
  const double h = 1e-6;
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int k = 0; k < 50; ++k) {
      const Vector7<double> q = rs.q();
      const Vector2<double> eta = rs.eta(10);
      const Vector2<double> tau(rs.uniform(-0.2, 0.2), rs.uniform(-0.2, 0.2));
      const Vector7<double> qd = coordinate_rates(model, q, eta);
      const ForwardResultTpl<double> fw = forward_dynamics_kkt(model, q, qd, tau);
      const double dT =
          (T_bodies(model, q + h * qd, qd + h * fw.qddot) - T_bodies(model, q - h * qd, qd - h * fw.qddot)) /
          (2 * h);
      const double P = power_input(qd, tau) - power_dissipated(model, qd);
      CHECK(std::abs(dT - P) < 1e-7 * std::max(1.0, std::abs(P)));
      // the closed form of dT/dt against the same difference quotient
      CHECK(std::abs(kinetic_energy_rate(model, q, qd, fw.qddot) - dT) < 1e-7 * std::max(1.0, std::abs(P)));
    }
  }
}

TEST_CASE("power balance along a trajectory of the reduced dynamics", "[dynamics][power]") {
  // Torque ramps, viscous friction at both axles and the swivel. The work in and the energy
  // dissipated are integrated with Simpson's rule over outputs 1 ms apart (error ~ h^4 P'''' ~ 1e-12 J);
  // the integrator runs at rtol 1e-11, so T(t) carries ~1e-10 relative error.
  Params prm;
  prm.friction.axle_viscous = 1e-3;
  prm.friction.swivel_viscous = 5e-5;
  const Model model(prm);
  std::vector<Breakpoint> bp = {{0, 0, 0}, {0.5, 0.05, 0.03}, {1.5, -0.02, 0.04}, {2.0, 0.01, 0.01}};
  const PiecewiseLinear torque(bp.data(), int(bp.size()));
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::SIGMA] = 0.4;
  ReducedSimulator sim(model, torque, q0, Vector2<double>(2, 1), 0.0, RkOptionsTpl<double>{1e-11, 1e-13, 0});
  const double T0 = kinetic_energy(model, sim.q(), sim.qdot());
  const double dt = 1e-3;
  const int n = 2500; // 2.5 s, even
  double prev_p = power_input(sim.qdot(), sim.torque()) - power_dissipated(model, sim.qdot());
  double simpson = prev_p, work_scale = 0, T_max = T0;
  for (int k = 1; k <= n; ++k) {
    REQUIRE(sim.advance_to(k * dt));
    const double p = power_input(sim.qdot(), sim.torque()) - power_dissipated(model, sim.qdot());
    simpson += (k == n ? 1 : (k % 2 ? 4 : 2)) * p;
    work_scale += std::abs(p) * dt;
    T_max = std::max(T_max, kinetic_energy(model, sim.q(), sim.qdot()));
    prev_p = p;
  }
  (void)prev_p;
  const double net_work = simpson * dt / 3;
  const double T1 = kinetic_energy(model, sim.q(), sim.qdot());
  REQUIRE(T_max > 1e-3); // the test moves the robot
  CHECK(std::abs(T1 - T0 - net_work) < 1e-8 * std::max(T_max, work_scale));
}

TEST_CASE("mirror symmetry: swapping the wheels mirrors accelerations and multipliers",
          "[dynamics][symmetry]") {
  // Mirror about the x_b-z plane: (x, y, psi) -> (x, -y, -psi), theta_r <-> theta_l,
  // sigma -> -sigma, theta_c unchanged; torques swap. Multipliers: lateral -> -lateral,
  // right <-> left traction, caster rolling unchanged, caster lateral -> -caster lateral (n = (-sin, cos)
  // maps onto -n at -sigma).
  auto mirror = [](const Vector7<double> &v) {
    Vector7<double> m = v;
    m[coord::Y] = -v[coord::Y];
    m[coord::PSI] = -v[coord::PSI];
    m[coord::THETA_R] = v[coord::THETA_L];
    m[coord::THETA_L] = v[coord::THETA_R];
    m[coord::SIGMA] = -v[coord::SIGMA];
    return m;
  };
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int k = 0; k < 50; ++k) {
      const Vector7<double> q = rs.q();
      const Vector2<double> eta = rs.eta();
      const Vector2<double> tau(rs.uniform(-0.2, 0.2), rs.uniform(-0.2, 0.2));
      const Vector7<double> qd = coordinate_rates(model, q, eta);
      const ForwardResultTpl<double> a = forward_dynamics_kkt(model, q, qd, tau);
      const Vector7<double> qm = mirror(q), qdm = mirror(qd);
      // the mirrored rate is admissible: it is the rate of the swapped wheel rates
      CHECK(max_abs(Vector7<double>(qdm - coordinate_rates(model, qm, Vector2<double>(eta[1], eta[0])))) <
            1e-12 * max_abs(qd));
      const ForwardResultTpl<double> b =
          forward_dynamics_kkt(model, qm, qdm, Vector2<double>(tau[1], tau[0]));
      const double s = std::max(1.0, max_abs(a.qddot));
      CHECK(max_abs(Vector7<double>(b.qddot - mirror(a.qddot))) < 1e-9 * s);
      Vector5<double> lm;
      lm << -a.lambda[LATERAL], a.lambda[LEFT_ROLL], a.lambda[RIGHT_ROLL], a.lambda[CASTER_ROLL],
          -a.lambda[CASTER_LATERAL];
      CHECK(max_abs(Vector5<double>(b.lambda - lm)) < 1e-9 * std::max(1.0, max_abs(a.lambda)));
    }
  }
}

TEST_CASE("a massless caster needs no caster rolling force", "[dynamics][massless]") {
  Params prm;
  prm.inertia.fork_mass = prm.inertia.fork_yaw_inertia = 0;
  prm.inertia.caster_wheel_mass = prm.inertia.caster_wheel_spin_inertia =
      prm.inertia.caster_wheel_yaw_inertia = 0;
  const Model model(prm);
  RandomStates<double> rs;
  for (int k = 0; k < 100; ++k) {
    const Vector7<double> q = rs.q();
    const Vector2<double> eta = rs.eta();
    const Vector2<double> tau(rs.uniform(-0.2, 0.2), rs.uniform(-0.2, 0.2));
    const ForwardResultTpl<double> fw = forward_dynamics_kkt(model, q, coordinate_rates(model, q, eta), tau);
    // with nothing to accelerate, the caster transmits no force at all (rolling or lateral)
    CHECK(std::abs(fw.lambda[CASTER_ROLL]) < 1e-10 * std::max(1.0, max_abs(fw.lambda)));
    CHECK(std::abs(fw.lambda[CASTER_LATERAL]) < 1e-10 * std::max(1.0, max_abs(fw.lambda)));
    const InverseResultTpl<double> inv = inverse_dynamics(model, q, eta, rs.eta(50));
    CHECK(inv.lambda[CASTER_ROLL] == 0.0);
    CHECK(inv.lambda[CASTER_LATERAL] == 0.0);
  }
}

TEST_CASE("centre of mass on the axle, massless caster: turning in place needs no lateral force",
          "[dynamics][massless]") {
  Params prm;
  prm.geometry.com_offset = 0;
  prm.inertia.fork_mass = prm.inertia.fork_yaw_inertia = 0;
  prm.inertia.caster_wheel_mass = prm.inertia.caster_wheel_spin_inertia =
      prm.inertia.caster_wheel_yaw_inertia = 0;
  const Model model(prm);
  // spinning in place at a constant rate: eta = (w, -w), etadot = 0, at any caster angle
  for (double sigma : {-2.0, 0.0, 0.5, 1.37, 3.0}) {
    Vector7<double> q = Vector7<double>::Zero();
    q[coord::PSI] = 0.7;
    q[coord::SIGMA] = sigma;
    const InverseResultTpl<double> inv =
        inverse_dynamics(model, q, Vector2<double>(12, -12), Vector2<double>(0, 0));
    // the wheels' centripetal forces (m_w omega^2 l/2 each, opposite) cancel; rounding only
    CHECK(std::abs(inv.lambda[LATERAL]) < 1e-14);
    CHECK(std::abs(inv.tau[0]) < 1e-14);
  }
  // Counter-check that the test can fail: with the chassis CoM ahead of the axle the same motion
  // needs a centripetal force m_c a omega^2 from the floor, pointing back along -x_b, which the
  // wheels' traction supplies; the lateral force stays zero, the traction does not.
  Params prm2 = prm;
  prm2.geometry.com_offset = 0.02;
  const Model model2(prm2);
  Vector7<double> q = Vector7<double>::Zero();
  const InverseResultTpl<double> inv2 =
      inverse_dynamics(model2, q, Vector2<double>(12, -12), Vector2<double>(0, 0));
  const double omega = 0.04 * 24 / 0.2;
  CHECK(inv2.lambda[RIGHT_ROLL] + inv2.lambda[LEFT_ROLL] ==
        Approx(-1.5 * 0.02 * omega * omega).epsilon(1e-12));
}

TEST_CASE("float and double dynamics agree", "[dynamics][float]") {
  const Model md;
  const Modelf mf(Params{}.cast<float>());
  RandomStates<double> rs;
  for (int k = 0; k < 50; ++k) {
    const Vector7<double> q = rs.q();
    const Vector2<double> eta = rs.eta(10), etadot = rs.eta(50);
    const InverseResultTpl<double> d = inverse_dynamics(md, q, eta, etadot);
    const InverseResultTpl<float> f =
        inverse_dynamics(mf, Vector7<float>(q.cast<float>()), Vector2<float>(eta.cast<float>()),
                         Vector2<float>(etadot.cast<float>()));
    // float rounding (6e-8) amplified by the sums of terms of size up to ~|f| ~ 10 N m
    CHECK(max_abs(Vector2<double>(f.tau.cast<double>() - d.tau)) < 1e-4 * std::max(1.0, max_abs(d.tau)));
    CHECK(max_abs(Vector5<double>(f.lambda.cast<double>() - d.lambda)) <
          1e-4 * std::max(1.0, max_abs(d.lambda)));
  }
}

TEST_CASE("D qdot: damping_matrix() times qdot is damping_forces()", "[dynamics]") {
  // docs/model.md section 7: c_w on the wheel angles, c_s on sigma, zero elsewhere; and the power
  // qdot^T D qdot is power_dissipated(). Exact: the same products (one term per row).
  Params p;
  p.friction.axle_viscous = 2e-3;
  p.friction.swivel_viscous = 3e-4;
  const Model model(p);
  RandomStates<double> rs;
  const Matrix7<double> D = damping_matrix(model);
  CHECK(D.isDiagonal());
  CHECK(D(coord::THETA_R, coord::THETA_R) == 2e-3);
  CHECK(D(coord::SIGMA, coord::SIGMA) == 3e-4);
  CHECK(D(coord::X, coord::X) == 0.0);
  for (int k = 0; k < 20; ++k) {
    const Vector7<double> qd = rs.qdot();
    CHECK((D * qd - damping_forces(model, qd)).cwiseAbs().maxCoeff() == 0.0);
    CHECK(qd.dot(D * qd) == Approx(power_dissipated(model, qd)).epsilon(1e-14));
  }
}
