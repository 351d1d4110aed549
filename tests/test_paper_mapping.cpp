// The paper's equations (del Pozo Quintero, "Modelo cinemático dinámico del mini robot móvil
// RICIMAF"; docs/model.md) under the three convention
// mappings M1, M2, M3 of docs/paper-mapping.md section 1, against the library's own functions
// (kinematics.hpp, constraints.hpp, dynamics.hpp) for random states with a fixed seed: the
// corrected forms agree, and the printed forms the document lists as wrong fail by the amounts
// its errata state. The paper's side of every check is typed here from the paper, in the paper's
// variables; it calls nothing of the library.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "test_support.hpp"

using namespace ricimaf;
using ricimaf_test::max_abs;
using ricimaf_test::RandomStates;

namespace {

const double kEps = std::numeric_limits<double>::epsilon();
const double kPi = 3.14159265358979323846;

/// Two routes to one quantity, each a sum of at most ~10 products of numbers bounded by `scale`:
/// every operation rounds by at most eps/2 of its result and sin, cos are within an ulp, so the
/// routes differ by at most ~20 eps scale. 64 eps scale is the allowance.
Approx same(double value, double scale) {
  return Approx(value).epsilon(0).margin(64 * kEps * scale);
}

double dot(const Vector2<double> &a, const Vector2<double> &b) {
  return a.dot(b);
}

/// A rate of the coordinates that need not satisfy any constraint: the body velocity (u, w,
/// omega) of O, written out here from docs/model.md section 2, for the checks on slipping motion.
struct BodyVelocity {
  double u, w, omega;
  BodyVelocity(const Vector7<double> &q, const Vector7<double> &qdot) {
    const double c = std::cos(q[coord::PSI]), s = std::sin(q[coord::PSI]);
    u = c * qdot[coord::X] + s * qdot[coord::Y];
    w = -s * qdot[coord::X] + c * qdot[coord::Y];
    omega = qdot[coord::PSI];
  }
};

/// The paper's 3x2 matrices of eq. (5) and (15) act on (v, w_P) or (thd_i, thd_d) and give
/// (Xdot_P, Ydot_P, psidot_P). Under M1 the library's J(psi) (on (u, omega), giving (xdot, ydot,
/// psidot)) becomes Pi J Delta2, and J_w(psi) (on (thetadot_r, thetadot_l)) becomes Pi J_w E:
/// Pi swaps the first two rows and negates the third, Delta2 negates the second column, E swaps
/// the columns.
Matrix3x2<double> m1_rows(const Matrix3x2<double> &J) {
  Matrix3x2<double> P;
  P.row(0) = J.row(1);
  P.row(1) = J.row(0);
  P.row(2) = -J.row(2);
  return P;
}
Matrix3x2<double> m1_twist_jacobian(const Matrix3x2<double> &J) {
  Matrix3x2<double> P = m1_rows(J);
  P.col(1) *= -1.0;
  return P;
}
Matrix3x2<double> m1_wheel_jacobian(const Matrix3x2<double> &Jw) {
  const Matrix3x2<double> P = m1_rows(Jw);
  Matrix3x2<double> Q;
  Q.col(0) = P.col(1);
  Q.col(1) = P.col(0);
  return Q;
}

/// Random geometry of the paper's dynamic section: a_P = |C - O| and b_P = |P - C| along the
/// symmetry axis (positive: C and P behind the axle, as M3 requires), a trail d and a caster
/// radius r_c of their own; r and l are RICIMAF's.
struct CasterGeometry {
  double aP, bP, d, rc;
  explicit CasterGeometry(RandomStates<double> &rs)
      : aP(rs.uniform(0.0, 0.05)), bP(rs.uniform(0.01, 0.1)), d(rs.uniform(0.01, 0.05)),
        rc(rs.uniform(0.008, 0.03)) {}
  /// M3's parameters: a_lib = -a_P, p_lib = -(a_P + b_P).
  Params params() const {
    Params p;
    p.geometry.com_offset = -aP;
    p.geometry.caster_pivot_offset = -(aP + bP);
    p.geometry.caster_trail = d;
    p.geometry.caster_wheel_radius = rc;
    return p;
  }
};

/// The paper's fork frame of eq. (44) in the library's body axes: i = y_b, j = x_b (M3), so a
/// vector a i + b j has the (x_b, y_b) components (b, a). Inverting (44):
/// e_3 = -sin phi i + cos phi j, f_3 = -cos phi i - sin phi j.
struct ForkFrame {
  Vector2<double> i{0.0, 1.0}, j{1.0, 0.0}, e3, f3;
  explicit ForkFrame(double phi) {
    e3 = -std::sin(phi) * i + std::cos(phi) * j;
    f3 = -std::cos(phi) * i - std::sin(phi) * j;
  }
};

} // namespace

// ---- M1: the kinematic section, eq. (1)-(15) ------------------------------------------------

TEST_CASE("M1: eq. (5), (6), (9) and the corrected (11)-(15) are the library's kinematics", "[paper][M1]") {
  // M1: (X_P, Y_P, psi_P) = (y, x, -psi), v_P = u, w_P = -omega, thd_i = thetadot_l,
  // thd_d = thetadot_r.
  const Params p; // RICIMAF: r = 0.04 m, l = 0.20 m
  const Model model(p);
  const double r = p.geometry.wheel_radius, l = p.geometry.track_width;
  RandomStates<double> rs;
  for (int k = 0; k < 200; ++k) {
    const double x = rs.uniform(-2, 2), y = rs.uniform(-2, 2), psi = rs.uniform(-4, 4);
    const Pose paper = to_paper_pose(Pose{x, y, psi}); // M1's pose map
    CHECK(paper.x == y);
    CHECK(paper.y == x);
    CHECK(paper.psi == -psi);
    const double sP = std::sin(paper.psi), cP = std::cos(paper.psi);

    // (5)/(6): J_P(psi_P) = [[-sin psi_P, 0], [cos psi_P, 0], [0, 1]]; entries <= 1
    Matrix3x2<double> JP;
    JP << -sP, 0, cP, 0, 0, 1;
    CHECK(max_abs(JP - m1_twist_jacobian(pose_rate_jacobian(psi))) <= 4 * kEps);

    // (9): (v, w_P) = J_P^T (Xdot_P, Ydot_P, psidot_P), for any pose rate, slipping or not (the
    // least-squares twist): pose rates up to 1 m/s and 10 rad/s
    const Vector3<double> pdot(rs.uniform(-1, 1), rs.uniform(-1, 1), rs.uniform(-10, 10));
    const Vector3<double> pdotP(pdot[1], pdot[0], -pdot[2]);
    const Twist ls = twist_from_pose_rate(psi, pdot);
    CHECK(ls.u == same(-sP * pdotP[0] + cP * pdotP[1], 2.0));
    CHECK(-ls.omega == same(pdotP[2], 10.0));

    // (11), (12) corrected: v = r (thd_i + thd_d)/2, w = r (thd_i - thd_d)/l; rates <= 30 rad/s
    const Vector2<double> eta = rs.eta();
    const double thi = eta[1], thd = eta[0];
    const Twist tw = twist_from_wheel_rates(model, eta);
    CHECK(tw.u == same(r * (thi + thd) / 2, r * 60));
    CHECK(-tw.omega == same(r * (thi - thd) / l, r / l * 60));

    // (13) corrected: thd_i = (v + w l/2)/r, thd_d = (v - w l/2)/r, for a twist up to 1.5 m/s
    // and 8 rad/s (wheel rates up to 57 rad/s)
    const double vP = rs.uniform(-1.5, 1.5), wP = rs.uniform(-8, 8);
    const Vector2<double> rates = wheel_rates_from_twist(model, Twist{vP, -wP});
    CHECK(rates[1] == same((vP + wP * l / 2) / r, 60.0)); // thd_i = thetadot_l
    CHECK(rates[0] == same((vP - wP * l / 2) / r, 60.0)); // thd_d = thetadot_r

    // (14)/(15) corrected: [[-(r/2) s, -(r/2) s], [(r/2) c, (r/2) c], [r/l, -r/l]] on (thd_i, thd_d)
    Matrix3x2<double> J15;
    J15 << -(r / 2) * sP, -(r / 2) * sP, (r / 2) * cP, (r / 2) * cP, r / l, -r / l;
    CHECK(max_abs(J15 - m1_wheel_jacobian(wheel_rate_jacobian(model, psi))) <= 4 * kEps);
  }
}

TEST_CASE("M1: the printed (11), (14) and (15) fail by the amounts of errata 1, 3 and 4", "[paper][M1]") {
  const Params p;
  const Model model(p);
  const double r = p.geometry.wheel_radius, l = p.geometry.track_width;
  REQUIRE(r == 0.04); // the printed (15) has the numbers of r = 4 cm, l = 20 cm
  REQUIRE(l == 0.20);
  RandomStates<double> rs;
  for (int k = 0; k < 200; ++k) {
    const double psi = rs.uniform(-4, 4), sP = std::sin(-psi), cP = std::cos(-psi);
    const Vector2<double> eta = rs.eta();
    const double thi = eta[1], thd = eta[0];
    // the library's pose rate, in the paper's variables (M1); speeds <= 1.2 m/s, 12 rad/s
    const Vector3<double> rate = wheel_rate_jacobian(model, psi) * eta;
    const double XdotP = rate[1], YdotP = rate[0], psidotP = -rate[2];
    const Twist tw = twist_from_wheel_rates(model, eta);

    // printed (15): [[-0.2 sin, -0.2 sin], [0.2 cos, 0.2 cos], [0.02, 0.02]] (thd_i, thd_d)
    Matrix3x2<double> printed15;
    printed15 << -0.2 * sP, -0.2 * sP, 0.2 * cP, 0.2 * cP, 0.02, 0.02;
    const Vector3<double> out = printed15 * Vector2<double>(thi, thd);
    // erratum 4: the position rows carry r/l = 0.2 for r/2 = 0.02, ten (= 2/l) times the speed
    CHECK(out[0] == same(10 * XdotP, 12.0));
    CHECK(out[1] == same(10 * YdotP, 12.0));
    // ... and the heading row r/2 = 0.02 in both columns for (r/l, -r/l): it gives the number of
    // the forward speed u, not the yaw rate, and nothing at all for a turn on the spot
    CHECK(out[2] == same(tw.u, 1.2));
    CHECK(psidotP == same(0.2 * (thi - thd), 12.0)); // the corrected row, for contrast

    // printed (14): xdot = (r/2) Sigma sin psi, psidot = Delta r/4 (erratum 3)
    CHECK((r / 2) * (thi + thd) * sP == same(-XdotP, 1.2));    // the sign of eq. (1) lost
    CHECK((thi - thd) * r / 4 == same(l / 4 * psidotP, 12.0)); // r/4 for r/l: l/4 = 1/20 of the rate

    // printed (11), read as docs/model.md reads the OCR's "2 1" (= 2l; erratum 1, OCR-dependent):
    // v = r Sigma / (2 l) = u / l, five times the forward speed
    CHECK(r * (thi + thd) / (2 * l) == same(tw.u / l, 6.0));
  }
}

TEST_CASE("(10): v_i = r thd_i is the rolling rows of A(q): the wheel centres move at r thetadot",
          "[paper][M1][M2]") {
  const Params p;
  const Model model(p);
  const double r = p.geometry.wheel_radius, l = p.geometry.track_width;
  RandomStates<double> rs;
  for (int k = 0; k < 200; ++k) {
    const Vector7<double> q = rs.q();
    // A slipping rate (up to 10 per component): rows 2 and 3 of A qdot are the forward speeds of
    // the wheel centres (0, -l/2) and (0, l/2), u +- omega l/2, minus r thetadot
    const Vector7<double> qdot = rs.qdot(10.0);
    const BodyVelocity b(q, qdot);
    const Vector5<double> rows = constraint_matrix(model, q) * qdot;
    CHECK(rows[RIGHT_ROLL] == same(b.u + b.omega * l / 2 - r * qdot[coord::THETA_R], 20.0));
    CHECK(rows[LEFT_ROLL] == same(b.u - b.omega * l / 2 - r * qdot[coord::THETA_L], 20.0));
    // so on the admissible motion the centres move at exactly (10): v_d = r thd_d, v_i = r thd_i
    const Vector2<double> eta = rs.eta();
    const BodyVelocity a(q, coordinate_rates(model, q, eta));
    CHECK(a.u + a.omega * l / 2 == same(r * eta[0], 2.0));
    CHECK(a.u - a.omega * l / 2 == same(r * eta[1], 2.0));
    CHECK(a.w == same(0.0, 2.0));
  }
}

// ---- M2: the constraint section, eq. (16)-(29) -----------------------------------------------

TEST_CASE("M2: eq. (20)-(26) are rows 1-3 of A(q) qdot, for any velocity", "[paper][M2]") {
  // M2: (X_P, Y_P, psi_P) = (x, -y, -psi), thd_i = thetadot_l, thd_d = thetadot_r.
  const Params p;
  const Model model(p);
  const double r = p.geometry.wheel_radius, l = p.geometry.track_width;
  RandomStates<double> rs;
  for (int k = 0; k < 200; ++k) {
    const Vector7<double> q = rs.q();
    const Vector7<double> qdot = rs.qdot(10.0); // slipping: no row is zero
    const Vector5<double> rows = constraint_matrix(model, q) * qdot;
    const double psiP = -q[coord::PSI], sP = std::sin(psiP), cP = std::cos(psiP);
    const double XdP = qdot[coord::X], YdP = -qdot[coord::Y], psidP = -qdot[coord::PSI];
    const double thi = qdot[coord::THETA_L], thd = qdot[coord::THETA_R];
    const double forward = XdP * cP + YdP * sP; // (20)-(23)'s bracket
    const double scale = 20.0;                  // terms up to 10 (1 + l/2 + r)
    CHECK(forward + (l / 2) * psidP - r * thi == same(rows[LEFT_ROLL], scale));  // (20)
    CHECK(forward - (l / 2) * psidP - r * thd == same(rows[RIGHT_ROLL], scale)); // (21)
    CHECK(-XdP * sP + YdP * cP == same(-rows[LATERAL], scale));                  // (22)
    CHECK(XdP * sP - YdP * cP == same(rows[LATERAL], scale));                    // (25)
    CHECK(forward - 0.5 * r * (thi + thd) ==
          same(0.5 * (rows[RIGHT_ROLL] + rows[LEFT_ROLL]), scale)); // (23), (26)
    CHECK(psidP - (r / l) * (thi - thd) ==
          same(-(rows[RIGHT_ROLL] - rows[LEFT_ROLL]) / l, scale / l)); // (24)
    // M1 does not make them hold: under M1 (X_P, Y_P, psi_P) = (y, x, -psi) the left side of (20)
    // minus r thd_i is w - (l/2) omega - r thetadot_l, no row of A
    const double psi1 = -q[coord::PSI];
    const double m1_20 = qdot[coord::Y] * std::cos(psi1) + qdot[coord::X] * std::sin(psi1) +
                         (l / 2) * (-qdot[coord::PSI]) - r * thi;
    CHECK(m1_20 == same(rows[LATERAL] - (l / 2) * qdot[coord::PSI] - r * thi, scale));
  }
}

TEST_CASE("M2: the corrected (29) is the rows (25), (26) of A(q); the printed one is off by r Sigma; "
          "the paper's two multipliers",
          "[paper][M2]") {
  const Params p;
  const Model model(p);
  const double r = p.geometry.wheel_radius;
  // (25) = row 1 and (26) = (row 2 + row 3)/2 of docs/model.md section 5: the paper's two rows are C A
  Eigen::Matrix<double, 2, 5> C;
  C << 1, 0, 0, 0, 0, 0, 0.5, 0.5, 0, 0;
  // (28)'s qdot_P = (Xdot_P, Ydot_P, thd_i, thd_d) = (xdot, -ydot, thetadot_l, thetadot_r) = Pm qdot
  Eigen::Matrix<double, 4, 7> Pm = Eigen::Matrix<double, 4, 7>::Zero();
  Pm(0, coord::X) = 1;
  Pm(1, coord::Y) = -1;
  Pm(2, coord::THETA_L) = 1;
  Pm(3, coord::THETA_R) = 1;
  RandomStates<double> rs;
  for (int k = 0; k < 200; ++k) {
    const Vector7<double> q = rs.q();
    const Matrix5x7<double> A = constraint_matrix(model, q);
    const double sP = std::sin(-q[coord::PSI]), cP = std::cos(-q[coord::PSI]);
    Eigen::Matrix<double, 2, 4> A29, printed29;
    A29 << sP, -cP, 0, 0, cP, sP, -0.5 * r, -0.5 * r;
    printed29 << sP, -cP, 0, 0, cP, sP, 0.5 * r, 0.5 * r; // text: "sec psi" = sen psi (erratum 6)
    // entries <= 1: a few roundings each; the psi, sigma, theta_c columns of C A are zero
    CHECK(max_abs(Eigen::Matrix<double, 2, 7>(A29 * Pm - C * A)) <= 8 * kEps);
    // (27): A qdot = 0 on the admissible motion
    const Vector2<double> eta = rs.eta();
    const Vector7<double> qdot = coordinate_rates(model, q, eta);
    CHECK(max_abs(Vector2<double>(A29 * Pm * qdot)) <= 64 * kEps * 2.0);
    // erratum 6: with +0.5 r the second row is off by r (thd_i + thd_d), i.e. 2 u on that motion
    const Vector2<double> off = printed29 * Pm * qdot;
    CHECK(off[0] == same(0.0, 2.0));
    CHECK(off[1] == same(2 * twist_from_wheel_rates(model, eta).u, 2.0));

    // The paper's multipliers (lambda_1P, lambda_2P) of (74) belong to (25) and (26). Its force
    // term sits on the torque side (tau = M qddot + ... + A_P^T lambda_P), the library's on the
    // other (M qddot + c = B tau + A^T lambda), so their virtual work has opposite signs:
    // lambda^T A dq = -lambda_P^T A_P Pm dq for every virtual displacement dq the paper keeps,
    // i.e. one with (row 2 - row 3), row 4 and row 5 of A dq zero (the holonomic (24) the paper
    // eliminates, and the caster it leaves out of A). That holds for every lambda with
    //   lambda_1P = -lambda_lat,   lambda_2P = -(lambda_r + lambda_l);
    // the library's other three directions, (lambda_r - lambda_l)/2 and the two caster forces,
    // have no counterpart in the paper.
    Eigen::Matrix<double, 3, 7> K; // the three rows the paper does not carry as multipliers
    K.row(0) = A.row(RIGHT_ROLL) - A.row(LEFT_ROLL);
    K.row(1) = A.row(CASTER_ROLL);
    K.row(2) = A.row(CASTER_LATERAL);
    const int dep[3] = {coord::PSI, coord::SIGMA, coord::THETA_C};
    Eigen::Matrix3d Kd;
    for (int j = 0; j < 3; ++j)
      Kd.col(j) = K.col(dep[j]);
    Vector7<double> dq = rs.qdot(1.0);
    for (int j = 0; j < 3; ++j)
      dq[dep[j]] = 0.0;
    const Eigen::Vector3d fill = Kd.partialPivLu().solve(-K * dq);
    for (int j = 0; j < 3; ++j)
      dq[dep[j]] = fill[j];
    // dq is up to ~1e2 (|K_d^-1| ~ 1/d, 1/r_c); rounding of the solve ~ eps |K| |dq|
    REQUIRE(max_abs(Eigen::Vector3d(K * dq)) <= 1e-12);
    Vector5<double> lambda;
    for (int i = 0; i < 5; ++i)
      lambda[i] = rs.uniform(-5, 5); // [N]
    const Vector2<double> lambdaP(-lambda[LATERAL], -(lambda[RIGHT_ROLL] + lambda[LEFT_ROLL]));
    const double work_lib = lambda.dot(A * dq), work_paper = -lambdaP.dot(A29 * Pm * dq);
    CHECK(work_lib == same(work_paper, 5.0 * 5 * 1e2));
  }
}

// ---- M3: the dynamic section's kinematics, eq. (32)-(49) -------------------------------------

TEST_CASE("M3: eq. (34), (35), (39)-(48) and the yaw part of (49) are the library's caster kinematics, "
          "for a rear caster",
          "[paper][M3]") {
  // M3: (i, j, k) = (y_b, x_b, -z_b), psidot_P = w_c = -omega, a_lib = -a_P,
  // p_lib = -(a_P + b_P), sigma = pi/2 - phi, thd_lo = thetadot_c, caster radius r_c.
  RandomStates<double> rs;
  for (int k = 0; k < 200; ++k) {
    const CasterGeometry g(rs);
    const Params p = g.params();
    const Model model(p);
    const double r = p.geometry.wheel_radius, l = p.geometry.track_width, d = g.d, rc = g.rc;
    const double aP = g.aP, bP = g.bP;
    const Vector7<double> q = rs.q();
    const double sigma = q[coord::SIGMA], phi = kPi / 2 - sigma;
    const ForkFrame f(phi);

    // (44): e_3 = -n, f_3 = -h, where h and n are the caster rows' (u, w) coefficients (rows 4,
    // 5 of A_b: u cos sigma + w sin sigma + ..., -u sin sigma + w cos sigma + ...)
    const Matrix5x7<double> Ab = body_constraint_matrix(model, sigma);
    const Vector2<double> h(Ab(CASTER_ROLL, body::U), Ab(CASTER_ROLL, body::W));
    const Vector2<double> n(Ab(CASTER_LATERAL, body::U), Ab(CASTER_LATERAL, body::W));
    CHECK(max_abs(Vector2<double>(f.e3 + n)) <= 4 * kEps);
    CHECK(max_abs(Vector2<double>(f.f3 + h)) <= 4 * kEps);

    // (39)-(41) on a slipping velocity: the residual of (39) = (40),
    // R = v_C + b w_c i + r_c thd_lo f_3 - d e_3 (w_c + phidot), has R.f_3 = -row 4 and
    // R.e_3 = -row 5 of A qdot (so (39) = (40) on f_3 and e_3 is A qdot = 0 on rows 4, 5)
    {
      const Vector7<double> qdot = rs.qdot(10.0);
      const BodyVelocity b(q, qdot);
      const double wc = -qdot[coord::PSI], thlo = qdot[coord::THETA_C], phidot = -qdot[coord::SIGMA];
      const Vector2<double> vC = b.u * f.j + (b.w + aP * wc) * f.i; // (35) with the lateral slip w
      const Vector2<double> Pdot = vC + bP * wc * f.i;              // (40)
      const Vector2<double> R = Pdot + rc * thlo * f.f3 - d * (wc + phidot) * f.e3;
      const Vector5<double> rows = constraint_matrix(model, q) * qdot;
      CHECK(dot(R, f.f3) == same(-rows[CASTER_ROLL], 20.0)); // terms up to ~10 (1 + p)
      CHECK(dot(R, f.e3) == same(-rows[CASTER_LATERAL], 20.0));
    }

    // The admissible motion with wheel rates eta: thd_i = thetadot_l, thd_d = thetadot_r
    const Vector2<double> eta = rs.eta();
    const double Dl = eta[1] - eta[0], Sg = eta[1] + eta[0];
    const Twist tw = twist_from_wheel_rates(model, eta);
    const double sigmadot = caster_swivel_rate(model, sigma, tw);
    const double thetadot_c = caster_wheel_rate(model, sigma, tw);
    // S(q) eta carries the same two rates (its sigma and theta_c rows)
    const Vector7<double> qdot = coordinate_rates(model, q, eta);
    // rates: u <= 1.2 m/s, omega <= 12 rad/s, p <= 0.15 m, d >= 0.01 m, r_c >= 0.008 m, so
    // sigmadot and thetadot_c are sums of terms up to ~400 rad/s
    const double big = 400.0;
    CHECK(qdot[coord::SIGMA] == same(sigmadot, big));
    CHECK(qdot[coord::THETA_C] == same(thetadot_c, big));

    const double wc = (r / l) * Dl; // (34)
    CHECK(wc == same(-tw.omega, 12.0));
    const Vector2<double> vC = (r / 2) * Sg * f.j + aP * wc * f.i; // (35)
    // (46): v_C in the fork frame
    CHECK(dot(vC, f.e3) == same(-aP * (r / l) * Dl * std::sin(phi) + (r / 2) * Sg * std::cos(phi), 2.0));
    CHECK(dot(vC, f.f3) == same(-(aP * (r / l) * Dl * std::cos(phi) + (r / 2) * Sg * std::sin(phi)), 2.0));
    // (42), with the caster's own radius (erratum 8): thd_lo = -(1/r_c)[v_C.f_3 + b w_c i.f_3]
    CHECK(-(dot(vC, f.f3) + bP * wc * dot(f.i, f.f3)) / rc == same(thetadot_c, big));
    // (43) corrected (erratum 7: -d w_c): phidot = (1/d)[v_C.e_3 + b w_c i.e_3 - d w_c] = -sigmadot
    const double phidot43 = (dot(vC, f.e3) + bP * wc * dot(f.i, f.e3) - d * wc) / d;
    CHECK(-phidot43 == same(sigmadot, big));
    // (47) corrected: thd_lo = (r/r_c)[((a+b)/l) cos phi Delta + (1/2) sin phi Sigma]
    const double bracket47 = ((aP + bP) / l) * std::cos(phi) * Dl + 0.5 * std::sin(phi) * Sg;
    CHECK((r / rc) * bracket47 == same(thetadot_c, big));
    // (48) corrected: phidot = -[(r (a+b)/(d l)) sin phi + r/l] Delta + (r/(2d)) cos phi Sigma
    const double phidot48 =
        -((r * (aP + bP)) / (d * l) * std::sin(phi) + r / l) * Dl + r / (2 * d) * std::cos(phi) * Sg;
    CHECK(-phidot48 == same(sigmadot, big));
    // (49), its yaw part corrected: w_c + phidot = -(omega + sigmadot), the fork's yaw rate
    CHECK(wc + phidot48 == same(-(tw.omega + sigmadot), big));

    // The printed forms, by the amounts of the errata:
    // (43) and (48) with +d w_c and -r/l (erratum 7): phidot too large by 2 w_c, i.e. they give
    // sigmadot + 2 omega
    const double phidot43_printed = (dot(vC, f.e3) + bP * wc * dot(f.i, f.e3) + d * wc) / d;
    CHECK(-phidot43_printed == same(sigmadot + 2 * tw.omega, big));
    const double phidot48_printed =
        -((r * (aP + bP)) / (d * l) * std::sin(phi) - r / l) * Dl + r / (2 * d) * std::cos(phi) * Sg;
    CHECK(-phidot48_printed == same(sigmadot + 2 * tw.omega, big));
    // (47) without r/r_c (erratum 8): r_c/r times the caster's rate
    CHECK(bracket47 == same((rc / r) * thetadot_c, big));
    // (49) printed: the printed (48) plus minus the printed (47), a yaw rate and a spin added as
    // scalars (erratum 21): -(r_c/r) thetadot_c - sigmadot - 2 omega
    const double w49_printed =
        (r / l - (aP + bP) / l * std::cos(phi) - r * (aP + bP) / (d * l) * std::sin(phi)) * Dl +
        (r / (2 * d) * std::cos(phi) - 0.5 * std::sin(phi)) * Sg;
    CHECK(w49_printed == same(-(rc / r) * thetadot_c - sigmadot - 2 * tw.omega, big));
  }
}

TEST_CASE("M3: body by body, the energies of (32), (35)-(40) are the library's kinetic energy; the "
          "paper's I_c is about O (erratum 14)",
          "[paper][M3]") {
  RandomStates<double> rs;
  for (int k = 0; k < 200; ++k) {
    const CasterGeometry g(rs);
    const Params p = g.params();
    const Model model(p);
    const auto &in = p.inertia;
    const double r = p.geometry.wheel_radius, l = p.geometry.track_width, d = g.d, rc = g.rc;
    const double aP = g.aP, bP = g.bP, J = p.effective_wheel_spin_inertia();
    const Vector7<double> q = rs.q();
    const double sigma = q[coord::SIGMA], phi = kPi / 2 - sigma;
    const ForkFrame f(phi);

    // On the admissible motion, the paper's body velocities from the wheel rates alone
    const Vector2<double> eta = rs.eta();
    const double thi = eta[1], thd = eta[0], Dl = thi - thd, Sg = thi + thd;
    const KineticEnergyTpl<double> T = kinetic_energy_bodies(model, q, coordinate_rates(model, q, eta));
    const double wc = (r / l) * Dl;                                                                   // (34)
    const Vector2<double> vC = (r / 2) * Sg * f.j + aP * wc * f.i;                                    // (35)
    const Vector2<double> Pdot = vC + bP * wc * f.i;                                                  // (40)
    const double thlo = (r / rc) * (((aP + bP) / l) * std::cos(phi) * Dl + 0.5 * std::sin(phi) * Sg); // (47)
    const double phidot =
        -((r * (aP + bP)) / (d * l) * std::sin(phi) + r / l) * Dl + r / (2 * d) * std::cos(phi) * Sg; // (48)
    const double yaw = wc + phidot; // the fork's and the caster wheel's yaw rate about k (38)
    // energies up to ~1.5 J (m_c 1.5 kg at 1.2 m/s, I_c omega^2 ~ 1.7 J), the caster wheel's
    // spin term from rates up to ~400 rad/s: J_c 400^2 ~ 0.2 J
    const double E = 2.0;
    // chassis: m_c at C with (35), I_c about C
    CHECK(T.chassis ==
          same(0.5 * in.chassis_mass * vC.squaredNorm() + 0.5 * in.chassis_yaw_inertia * wc * wc, E));
    // driven wheels: centres at r thd along j (32), (36)-(37): spin thd about i, yaw psidot_P about k
    CHECK(T.left_wheel == same(0.5 * in.wheel_mass * (r * thi) * (r * thi) +
                                   0.5 * (J * thi * thi + in.wheel_yaw_inertia * wc * wc),
                               E));
    CHECK(T.right_wheel == same(0.5 * in.wheel_mass * (r * thd) * (r * thd) +
                                    0.5 * (J * thd * thd + in.wheel_yaw_inertia * wc * wc),
                                E));
    // fork: at P with (40), yaw w_c + phidot
    CHECK(T.fork == same(0.5 * in.fork_mass * Pdot.squaredNorm() + 0.5 * in.fork_yaw_inertia * yaw * yaw, E));
    // caster wheel: centre at r_c thd_lo along -f_3 ((32) with r_c), the corrected (38):
    // -thd_lo e_3 (spin about the axle) + (w_c + phidot) k (yaw), two inertias
    CHECK(T.caster_wheel == same(0.5 * in.caster_wheel_mass * (rc * thlo) * (rc * thlo) +
                                     0.5 * (in.caster_wheel_spin_inertia * thlo * thlo +
                                            in.caster_wheel_yaw_inertia * yaw * yaw),
                                 E));

    // Erratum 14: the paper's I_c is about the vertical through O, I_c(paper) = I_c + m_c a^2.
    // With it, (51)'s m_c at the velocity of C and (52)'s (1/2) I_c psidot^2 count
    // (1/2) m_c a^2 psidot^2 twice:
    const double Ic_paper = in.chassis_yaw_inertia + in.chassis_mass * aP * aP;
    const double chassis_paper = 0.5 * in.chassis_mass * vC.squaredNorm() + 0.5 * Ic_paper * wc * wc;
    CHECK(chassis_paper - T.chassis == same(0.5 * in.chassis_mass * aP * aP * wc * wc, E));

    // On a slipping velocity (lateral w of O): (35) and (40) with the slip, and the chassis
    // energy written about O with the paper's I_c, (1/2) m_c |v_O|^2 + m_c a_lib omega w +
    // (1/2) I_c(paper) omega^2 (the sign of a shows in the cross term)
    const Vector7<double> slip = rs.qdot(2.0);
    const BodyVelocity b(q, slip);
    const KineticEnergyTpl<double> Ts = kinetic_energy_bodies(model, q, slip);
    const double wcs = -slip[coord::PSI], phidots = -slip[coord::SIGMA];
    const Vector2<double> vCs = b.u * f.j + (b.w + aP * wcs) * f.i;
    const Vector2<double> Pdots = vCs + bP * wcs * f.i;
    CHECK(Ts.chassis ==
          same(0.5 * in.chassis_mass * vCs.squaredNorm() + 0.5 * in.chassis_yaw_inertia * wcs * wcs, E));
    CHECK(Ts.chassis == same(0.5 * in.chassis_mass * (b.u * b.u + b.w * b.w) -
                                 in.chassis_mass * aP * b.omega * b.w + 0.5 * Ic_paper * b.omega * b.omega,
                             E));
    CHECK(Ts.fork == same(0.5 * in.fork_mass * Pdots.squaredNorm() +
                              0.5 * in.fork_yaw_inertia * (wcs + phidots) * (wcs + phidots),
                          E));
  }
}

TEST_CASE(
    "M3 needs C and P behind the axle: ahead of it, the corrected (48) fits no map sigma = +-phi + k pi/2",
    "[paper][M3]") {
  // The other reading of the dynamic section, i = -y_b with C and P ahead (a_lib = a_P,
  // p_lib = a_P + b_P), satisfies (35) and (40), but with phi turning against psi_P: for no
  // orientation-preserving or reversing map of phi onto sigma with any quarter-turn offset does
  // s phidot of the corrected (48) equal the library's sigmadot. A match would leave rounding
  // (~1e-12 rad/s); the worst mismatch over these samples is 20 rad/s or more for each of the
  // eight maps (wheel rates up to 30 rad/s), so 1 rad/s separates the two. The M3 reading, run
  // through the same code, matches.
  const double aP = 0.03, bP = 0.06;
  Params ahead, behind;
  ahead.geometry.com_offset = aP;
  ahead.geometry.caster_pivot_offset = aP + bP;
  behind.geometry.com_offset = -aP;
  behind.geometry.caster_pivot_offset = -(aP + bP);
  const Model model_ahead(ahead), model_behind(behind);
  const double r = ahead.geometry.wheel_radius, l = ahead.geometry.track_width,
               d = ahead.geometry.caster_trail;
  auto worst = [&](const Model &model, double s, double offset) {
    RandomStates<double> rs;
    double w = 0.0;
    for (int k = 0; k < 100; ++k) {
      const double phi = rs.uniform(-4, 4);
      const Vector2<double> eta = rs.eta();
      const double Dl = eta[1] - eta[0], Sg = eta[1] + eta[0];
      const double phidot48 =
          -((r * (aP + bP)) / (d * l) * std::sin(phi) + r / l) * Dl + r / (2 * d) * std::cos(phi) * Sg;
      const double sigmadot = caster_swivel_rate(model, s * phi + offset, twist_from_wheel_rates(model, eta));
      w = std::max(w, std::abs(s * phidot48 - sigmadot));
    }
    return w;
  };
  for (double s : {1.0, -1.0})
    for (int quarter = 0; quarter < 4; ++quarter) {
      INFO("sigma = " << s << " phi + " << quarter << " pi/2");
      CHECK(worst(model_ahead, s, quarter * kPi / 2) > 1.0);
    }
  // sigmadot up to ~400 rad/s from terms of that size
  CHECK(worst(model_behind, -1.0, kPi / 2) <= 64 * kEps * 400.0);
}

// ---- The worked example of docs/paper-mapping.md: eq. (15) with numbers ------------------------

TEST_CASE("worked example: eq. (15) at psi_P = 0.5, (thd_i, thd_d) = (10, 5) rad/s", "[paper][example]") {
  // r = 4 cm, l = 20 cm. The expected numbers are those of docs/paper-mapping.md, computed by hand
  // (sin 0.5 = 0.479425538604203, cos 0.5 = 0.877582561890373); the printed (15) is checked
  // against them here too, so the document and this test cannot drift apart.
  const Params p;
  const Model model(p);
  const double psiP = 0.5, thi = 10.0, thd = 5.0;
  // printed (15)
  const double s = std::sin(psiP), c = std::cos(psiP);
  CHECK(-0.2 * s * thi - 0.2 * s * thd == Approx(-1.438276615813).epsilon(0).margin(1e-12));
  CHECK(0.2 * c * thi + 0.2 * c * thd == Approx(2.632747685671).epsilon(0).margin(1e-12));
  CHECK(0.02 * thi + 0.02 * thd == Approx(0.3).epsilon(0).margin(1e-15));
  // the library: psi = -psi_P, (thetadot_r, thetadot_l) = (thd_d, thd_i)
  const Pose pose = from_paper_pose(Pose{0.0, 0.0, psiP});
  const Vector2<double> eta(thd, thi);
  const Twist tw = twist_from_wheel_rates(model, eta);
  CHECK(tw.u == Approx(0.3).epsilon(0).margin(1e-15));                     // r (5 + 10)/2
  CHECK(tw.omega == Approx(-1.0).epsilon(0).margin(1e-15));                // r (5 - 10)/l: clockwise
  const Vector3<double> rate = wheel_rate_jacobian(model, pose.psi) * eta; // (xdot, ydot, psidot)
  CHECK(rate[0] == Approx(0.2632747685671).epsilon(0).margin(1e-13));      // = Ydot_P
  CHECK(rate[1] == Approx(-0.1438276615813).epsilon(0).margin(1e-13));     // = Xdot_P
  CHECK(rate[2] == Approx(-1.0).epsilon(0).margin(1e-15));                 // = -psidot_P
  // the corrected (15): (Xdot_P, Ydot_P, psidot_P) = (-0.1438..., 0.2633..., 1.0)
  CHECK(-(0.02 * s) * (thi + thd) == Approx(rate[1]).epsilon(0).margin(1e-15));
  CHECK(0.02 * c * (thi + thd) == Approx(rate[0]).epsilon(0).margin(1e-15));
  CHECK(0.2 * thi - 0.2 * thd == Approx(-rate[2]).epsilon(0).margin(1e-15));
}
