// The stepper drives of docs/model.md section 13 (include/ricimaf/stepper.hpp): the torque amplitude
// T_0(omega_m) against the voltage equation solved here by hand, every derivative the code
// computes against central differences, the torque law against the reference CSVs of the drive
// cases (computed independently of this project), the load-angle bookkeeping, the pull-out torque
// and its curve, and float against double.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "reference_support.hpp"
#include <ricimaf/ricimaf.hpp>

using namespace ricimaf;

namespace {

const long double kPi = 3.141592653589793238462643383279502884L;

/// The voltage equation of docs/model.md section 13 at current amplitude I [A] and shaft speed w >= 0,
/// V(I, w)^2 = (N_r w L I)^2 + (R I + K_m w)^2, in long double from the parameters (K_m written out
/// from its definition here, not taken from the code).
long double voltage_squared(const Stepper &s, long double I, long double w) {
  const long double km = s.holding_torque / (std::sqrt(2.0L) * s.rated_current);
  const long double x = s.rotor_teeth * w * s.phase_inductance * I;
  const long double y = s.phase_resistance * I + km * w;
  return x * x + y * y;
}

/// The onset of the voltage limit by hand: docs/model.md's voltage equation at I = sqrt 2 I_run,
///   (N_r^2 L^2 I^2 + K_m^2) w^2 + 2 R K_m I w + (R^2 I^2 - V_s^2) = 0,
/// solved with the schoolbook formula (-b + sqrt(b^2 - 4ac)) / 2a in long double (its mild
/// cancellation, b ~ 0.85 against sqrt ~ 7.7 here, costs one digit of 19).
long double onset_by_hand(const Stepper &s) {
  const long double km = s.holding_torque / (std::sqrt(2.0L) * s.rated_current);
  const long double I = std::sqrt(2.0L) * s.run_current;
  const long double R = s.phase_resistance, V = s.supply_voltage;
  const long double nl = s.rotor_teeth * s.phase_inductance * I;
  const long double a = nl * nl + km * km, b = 2 * R * km * I, c = R * R * I * I - V * V;
  return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

/// Unit roundoff of the scalar type.
template <typename S>
double unit_roundoff() {
  return double(std::numeric_limits<S>::epsilon()) / 2;
}

/// A reference file of tests/reference/ in the source tree; "" when it does not exist.
std::string find_reference(const std::string &file) {
  const std::string p = ricimaf_test::reference_path(file);
  return std::ifstream(p).good() ? p : "";
}

/// Central difference of f at x with step h.
template <typename F>
double central(F &&f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2 * h);
}

} // namespace

TEMPLATE_TEST_CASE("stepper: the standstill amplitude is T_hold I_run / I_rated", "[stepper]", float,
                   double) {
  using S = TestType;
  const double u = unit_roundoff<S>();
  const StepperTpl<S> s;
  const StepperMotorTpl<S> m(s, S(1));
  // T_hold I_run / I_rated in double from the same (rounded) S parameters: one division and one
  // product in S, so 2u, plus the rounding of the result, 3u; 4u leaves a margin.
  const double want = double(s.holding_torque) * double(s.run_current) / double(s.rated_current);
  CHECK(std::abs(double(m.amplitude(S(0))) - want) <= 4 * u * want);
  CHECK(std::abs(double(m.standstill_amplitude()) - want) <= 4 * u * want);
  // the same below the onset, either sign: the amplitude is flat there and even
  for (double f : {1e-6, 0.3, 0.999}) {
    const S w = S(f) * m.voltage_limit_onset();
    CHECK(m.amplitude(w) == m.amplitude(S(0)));
    CHECK(m.amplitude(-w) == m.amplitude(S(0)));
  }
  // K_m and I as docs/model.md defines them: T_hold / (sqrt 2 I_rated), sqrt 2 I_run (a few roundings)
  CHECK(std::abs(double(m.torque_constant()) - 0.4 / (std::sqrt(2.0) * 1.7)) <= 8 * u * 0.17);
  CHECK(std::abs(double(m.peak_current()) - std::sqrt(2.0) * 1.2) <= 8 * u * 1.7);
}

TEST_CASE("stepper: the default values give the reference README's figures", "[stepper]") {
  const StepperMotor m(Stepper{}, 1.0);
  // README (reference, "Stepper drives"): T_0 = 0.282353 N m, onset 35.708 rad/s, both to the
  // digits printed there (half a unit of the last digit).
  CHECK(std::abs(m.amplitude(0.0) - 0.282353) <= 0.5e-6);
  CHECK(std::abs(m.voltage_limit_onset() - 35.708) <= 0.5e-3);
  // The drive CSVs' torque_limit column, N T_0 at the wheel, printed with repr: 0.2823529411764706.
  CHECK(std::abs(m.wheel_torque_limit(0.0) - 0.2823529411764706) <= 2e-16);
  // Which speed is it? The onset is a shaft speed: with a 2:1 gearbox the motor's onset stays at
  // 35.708 rad/s and the wheel reaches it at half the rate. The README's case has N = 1, where
  // the two are the same number.
  const StepperMotor geared(Stepper{}, 2.0);
  CHECK(geared.voltage_limit_onset() == m.voltage_limit_onset());
  CHECK(std::abs(geared.onset_wheel_rate() - 35.708 / 2) <= 0.5e-3 / 2);
  CHECK(geared.amplitude_regime(2.0 * 17.8) == StepperMotor::CURRENT_LIMITED);
  CHECK(geared.amplitude_regime(2.0 * 17.9) == StepperMotor::VOLTAGE_LIMITED);
  // V_s / K_m = 12 sqrt 2 1.7 / 0.4 = 72.1249 rad/s, where T_0 reaches 0
  CHECK(std::abs(m.amplitude_zero_speed() - 12.0 * std::sqrt(2.0) * 1.7 / 0.4) <= 1e-13);
}

TEMPLATE_TEST_CASE("stepper: the onset of the voltage limit solves the voltage equation", "[stepper]", float,
                   double) {
  using S = TestType;
  const double u = unit_roundoff<S>();
  const Stepper sd;
  const StepperMotorTpl<S> m(sd.cast<S>(), S(1));
  const long double want = onset_by_hand(sd);
  // The onset's condition number in the parameters is ~1 (a smooth root, no cancellation in the
  // code's form); in S the parameters carry u each and the formula some 20 operations: 32u.
  CHECK(std::abs(double(m.voltage_limit_onset()) - double(want)) <= 32 * u * double(want));
  // At the code's onset with I = sqrt 2 I_run the voltage is V_s (the same bound carried through
  // the equation: dV^2/dw = 2 (N_r^2 L^2 I^2 w + K_m (R I + K_m w)) ~ 17 V^2 s, times the onset error).
  const long double I = std::sqrt(2.0L) * sd.run_current;
  const long double v2 = voltage_squared(sd, I, (long double)(m.voltage_limit_onset()));
  CHECK(std::abs(double(v2 / (sd.supply_voltage * sd.supply_voltage)) - 1.0) <= 32 * u * 35.7 * 17 / 144);
}

TEMPLATE_TEST_CASE("stepper: T_0 is continuous at the onset and 0 from V_s / K_m on", "[stepper]", float,
                   double) {
  using S = TestType;
  const double u = unit_roundoff<S>();
  const StepperMotorTpl<S> m;
  const S on = m.voltage_limit_onset();
  const double t0 = double(m.amplitude(S(0)));
  // Just above the onset (the next representable speeds) the root formula must give the flat
  // value: the slope there is ~0.01 N m s/rad, so a step of a few ulp of 35.7 changes T_0 by
  // ~1e-14 (double) / 4e-8 (float) relative; the root itself carries ~20 roundings (16u after
  // partial cancellation of errors is what the float run shows, 32u bounds it).
  S above = on;
  for (int i = 0; i < 4; ++i) {
    above = std::nextafter(above, S(100));
    CHECK(m.amplitude_regime(above) == StepperMotorTpl<S>::VOLTAGE_LIMITED);
    CHECK(std::abs(double(m.amplitude(above)) - t0) <= 32 * u * t0);
  }
  CHECK(m.amplitude_regime(on) == StepperMotorTpl<S>::CURRENT_LIMITED);
  // T_0 = 0 at V_s / K_m and beyond, and positive just below.
  const S zero = m.amplitude_zero_speed();
  CHECK(m.amplitude(zero) == S(0));
  CHECK(m.amplitude(-zero) == S(0));
  CHECK(m.amplitude(std::nextafter(zero, S(1e3))) == S(0));
  CHECK(m.amplitude(S(1.5) * zero) == S(0));
  CHECK(m.amplitude(S(1e30)) == S(0));
  CHECK(m.amplitude_regime(zero) == StepperMotorTpl<S>::NO_TORQUE);
  CHECK(m.amplitude(S(0.999) * zero) > S(0));
  // Near the zero the root is ~ K_m (V - K_m w)(2 V) / (2 R V) = (K_m / R)(V - K_m w): linear,
  // so a relative distance 1e-3 below gives ~ K_m V / R 1e-3 = 1.3e-3 N m (0.9 to 1.1 of it).
  const double near = double(m.amplitude(S(0.999) * zero));
  const double slope_model = 0.4 / (std::sqrt(2.0) * 1.7) * 12.0 / 1.5 * 1e-3;
  CHECK(near > 0.9 * slope_model);
  CHECK(near < 1.1 * slope_model);
}

TEMPLATE_TEST_CASE("stepper: above the onset T_0 / K_m is the root of the voltage quadratic", "[stepper]",
                   float, double) {
  using S = TestType;
  const double u = unit_roundoff<S>();
  const Stepper sd;
  const StepperMotorTpl<S> m(sd.cast<S>(), S(1));
  const long double km = sd.holding_torque / (std::sqrt(2.0L) * sd.rated_current);
  const long double V2 = (long double)sd.supply_voltage * sd.supply_voltage;
  const double on = double(m.voltage_limit_onset()), zero = double(m.amplitude_zero_speed());
  int checked = 0;
  for (double f : {1e-9, 1e-4, 0.01, 0.2, 0.5, 0.8, 0.99, 0.9999}) {
    const double w = on + f * (zero - on);
    for (double sign : {1.0, -1.0}) {
      const S t0 = m.amplitude(S(sign * w));
      const long double I = (long double)t0 / km;
      // The voltage at that current is V_s: relative residual of V^2. dV^2/dI = 2 sqrt(R^2 V^2 +
      // (N_r L w)^2 D) I-scale ~ up to 2 * 3.4 V s/A at the onset, so a relative error e of I
      // moves V^2 by 2 * 3.4 * 1.7 e = 12 e, of V^2 = 144: 0.08 e. The root carries ~20
      // roundings in S (e <= 32u), the w given in S one more (dV^2/dw ~ 17 per rad/s at the onset
      // times u w): 64u covers both with a margin.
      const double res = double(voltage_squared(sd, I, (long double)(S(w))) / V2 - 1.0L);
      INFO("w = " << w << ", T_0 = " << t0);
      CHECK(std::abs(res) <= 64 * u);
      // and it is the positive root: the other root of the quadratic is negative (c < 0)
      CHECK(t0 > S(0));
      ++checked;
    }
  }
  CHECK(checked == 16);
}

TEST_CASE("stepper: dT_0/domega_m against central differences on both sides of the kinks", "[stepper]") {
  // Steps: central differences of a smooth function err by h^2 |f'''| / 6 (truncation) plus
  // ~eps |f| / h (rounding). T_0 varies on the scale of the voltage-limited range, ~36 rad/s, so
  // |f'''| <~ 0.3 N m / (36 rad/s)^3 ~ 6e-6 and h = 1e-4 rad/s gives ~1e-14 truncation and
  // 2.2e-16 * 0.3 / 1e-4 = 7e-13 rounding (times a few for the sqrt and division): the
  // tolerance 1e-10 N m s/rad is 10^-8 of the derivative's scale (~0.01) and ~100 times the
  // expected error. Near a kink the step shrinks so that the stencil stays on one side.
  const StepperMotor m;
  const double on = m.voltage_limit_onset(), zero = m.amplitude_zero_speed();
  const auto t0 = [&](double w) { return m.amplitude(w); };
  const std::vector<double> speeds = {
      0.0,      0.5 * on,          on * (1 - 1e-6),   on * (1 + 1e-6),   on * (1 + 1e-3),
      on + 5.0, 0.5 * (on + zero), zero * (1 - 1e-3), zero * (1 - 1e-6), zero * 1.01,
      2 * zero};
  for (double w0 : speeds) {
    for (double sign : {1.0, -1.0}) {
      const double w = sign * w0;
      const double dist = std::min({std::abs(w0 - on), std::abs(w0 - zero), w0 == 0 ? 1.0 : w0});
      const double h = std::min(1e-4, dist / 4);
      double d = 123;
      m.amplitude(w, &d);
      const double fd = central(t0, w, h);
      // rounding with a small step near a kink: eps |f| / h; everything else as above.
      const double tol = 1e-10 + 4 * 2.2e-16 * 0.3 / h;
      INFO("omega_m = " << w << ", h = " << h << ", analytic " << d << ", fd " << fd);
      CHECK(std::abs(d - fd) <= tol);
    }
  }
  // The derivative is that of the range the speed is in: 0 at the onset itself and at V_s / K_m,
  // nonzero just inside the voltage-limited range, odd in omega_m.
  double d = 1;
  m.amplitude(on, &d);
  CHECK(d == 0.0);
  m.amplitude(zero, &d);
  CHECK(d == 0.0);
  double dp = 0, dn = 0;
  m.amplitude(on + 1.0, &dp);
  m.amplitude(-(on + 1.0), &dn);
  CHECK(dp < 0);
  CHECK(dn == -dp);
}

TEST_CASE("stepper: the wheel torque's partial derivatives against central differences", "[stepper]") {
  // A geared motor (N = 3) so that every N in the chain rule shows, the RICIMAF stepper with the
  // detent torque raised to make its term visible. States on both sides of the onset (wheel
  // rates 10 and 14 rad/s: shaft 30 and 42 rad/s against the onset 35.7) and at large angles.
  Stepper s;
  s.detent_torque = 0.05;
  const double N = 3.0;
  const StepperMotor m(s, N);
  struct State {
    double theta_cmd, theta, thetadot;
  };
  const std::vector<State> states = {{0.0, 0.0, 0.0},         {0.011, 0.004, 10.0},  {0.02, 0.005, 14.0},
                                     {3.0, 2.99, -14.0},      {100.01, 100.0, 11.9}, {-50.0, -50.013, -5.0},
                                     {0.5, 0.5 - 0.031, 20.0}};
  for (const State &x : states) {
    double dth = 0, dthd = 0, dcmd = 0;
    const double tau = m.wheel_torque(x.theta_cmd, x.theta, x.thetadot, &dth, &dthd, &dcmd);
    CHECK(tau == m.wheel_torque(x.theta_cmd, x.theta, x.thetadot)); // the outputs change nothing
    // Angles: the step h = 2^-23 rad is a power of two, so theta +- h is exact for |theta| < 2^29
    // and the stencil is the one intended. Truncation h^2 |f'''| / 6 with |f'''| <= N (T_0 (N_r
    // N)^3 + T_d (4 N_r N)^3) = 3 (0.28 * 150^3 + 0.05 * 600^3) = 3.5e7: 8.3e-8. Rounding: each
    // evaluation carries ~2 eps of its largest term plus the rounding of the angles it forms,
    // 4 N_r N theta and N_r N (theta_cmd - theta), ~eps (600 |theta| + 150 |theta_cmd|) rad, times
    // the torque amplitudes N (T_0 + T_d) = 1; the difference divides this by h.
    const double h_angle = std::ldexp(1.0, -23);
    const double tol_angle =
        2 * 8.3e-8 + 4 * 2.2e-16 * (1 + 600 * std::abs(x.theta) + 150 * std::abs(x.theta_cmd)) / h_angle;
    const double fd_th =
        central([&](double th) { return m.wheel_torque(x.theta_cmd, th, x.thetadot); }, x.theta, h_angle);
    const double fd_cmd =
        central([&](double c) { return m.wheel_torque(c, x.theta, x.thetadot); }, x.theta_cmd, h_angle);
    // Rate: the amplitude's scale as above (h = 1e-5 rad/s of wheel rate, 3e-5 of shaft).
    const double fd_thd =
        central([&](double v) { return m.wheel_torque(x.theta_cmd, x.theta, v); }, x.thetadot, 1e-5);
    INFO("theta_cmd " << x.theta_cmd << ", theta " << x.theta << ", thetadot " << x.thetadot);
    CHECK(std::abs(dth - fd_th) <= tol_angle);
    CHECK(std::abs(dcmd - fd_cmd) <= tol_angle);
    CHECK(std::abs(dthd - fd_thd) <= 1e-9);
    // dtau/dtheta_cmd + dtau/dtheta is the detent's stiffness alone (the load angle cancels)
    CHECK(std::abs((dth + dcmd) - (-N * 4 * 50 * N * 0.05 * std::cos(4 * 50 * N * x.theta))) <= 1e-12 * 130);
  }
}

TEST_CASE("stepper: the motor torque law, its partials, and tau = N T_m", "[stepper]") {
  Stepper s;
  s.detent_torque = 0.05;
  const double N = 2.5;
  const StepperMotor m(s, N);
  const double nr = 50;
  for (double delta : {0.0, 0.3, -1.2, 2.0, 7.0}) {
    for (double theta_m : {0.0, 0.01, -3.3, 250.0}) {
      for (double omega_m : {0.0, 12.0, -40.0, 50.0}) {
        double dd = 0, dth = 0, dw = 0;
        const double T = m.motor_torque(delta, theta_m, omega_m, &dd, &dth, &dw);
        // The law written out with the amplitude (tested above) and the parameters.
        const double t0 = m.amplitude(omega_m);
        const double want = t0 * std::sin(delta) - 0.05 * std::sin(4 * nr * theta_m) - 5e-3 * omega_m;
        INFO("delta " << delta << ", theta_m " << theta_m << ", omega_m " << omega_m);
        CHECK(std::abs(T - want) <= 1e-15 * (1 + std::abs(4 * nr * theta_m)));
        // partials against central differences (steps and tolerances as in the tests above)
        CHECK(std::abs(dd - central([&](double x) { return m.motor_torque(x, theta_m, omega_m); }, delta,
                                    1e-6)) <= 1e-9);
        // theta_m: the detent alone, T_d sin(200 theta_m); h = 2^-23 (exact stencil), truncation
        // h^2/6 T_d 200^3 = 1e-9; rounding of the angle 200 theta_m, eps 200 |theta_m| rad, times T_d, / h.
        const double h = std::ldexp(1.0, -23);
        CHECK(std::abs(dth - central([&](double x) { return m.motor_torque(delta, x, omega_m); }, theta_m,
                                     h)) <= 2e-9 + 4 * 2.2e-16 * (1 + 200 * std::abs(theta_m)) * 0.05 / h);
        CHECK(std::abs(dw - central([&](double x) { return m.motor_torque(delta, theta_m, x); }, omega_m,
                                    1e-5)) <= 1e-9);
        // wheel_torque is N T_m at theta_m = N theta, omega_m = N thetadot, delta = N_r N (theta_cmd - theta)
        const double theta = theta_m / N, thetadot = omega_m / N, theta_cmd = theta + delta / (nr * N);
        const double tau = m.wheel_torque(theta_cmd, theta, thetadot);
        const double T_again = m.motor_torque(m.load_angle(theta_cmd, theta), N * theta, N * thetadot);
        // The two routes form the detent angle in different orders, (4 N_r N) theta against
        // 4 N_r (N theta): each rounds it by ~eps 4 N_r |theta_m|, which T_d turns into torque;
        // the rest is a few roundings of |T_m| <= 0.4. Times N.
        CHECK(std::abs(tau - N * T_again) <=
              N * (0.05 * 2 * 2.2e-16 * 4 * nr * std::abs(theta_m) + 4 * 2.2e-16 * 0.4));
      }
    }
  }
}

TEST_CASE("stepper: the torque law reproduces the drive reference cases", "[stepper][reference]") {
  // The reference CSVs (computed independently: sympy and DOP853) hold, on every row, the state
  // theta, dtheta, the command theta_cmd, and the motors' tau, load angle, lost steps and
  // torque_limit. Each is a function of the row's state in docs/model.md section 13, so the motor law
  // must give them from the printed state. Tolerances: the inputs are printed with 17 digits
  // (relative 1.1e-16), and delta = N_r (theta_cmd - theta) amplifies the rounding of the two
  // angles (up to ~110 rad in stepper_gentle) by N_r: |d delta| <= 50 * 2 * 1.1e-16 * 110 =
  // 1.2e-12 rad, which moves tau by at most T_0 |d delta| + 4 N_r T_d |d theta| ~ 3.7e-13 N m.
  int cases = 0;
  for (const std::string name : {"stepper_gentle", "stepper_stall"}) {
    const std::string path = find_reference(name + ".csv");
    if (path.empty()) {
      WARN("no " << name << ".csv found; skipped");
      continue;
    }
    ++cases;
    const ricimaf_test::Table t = ricimaf_test::read_csv(path);
    const StepperMotor m(Stepper{}, 1.0); // the cases' stepper section and gear ratio: the defaults
    double worst_tau = 0, worst_delta = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      for (const char *side : {"r", "l"}) {
        const std::string sd(side);
        const double theta = t.at(i, "theta_" + sd), rate = t.at(i, "dtheta_" + sd);
        const double cmd = t.at(i, "theta_cmd_" + sd), delta_ref = t.at(i, "load_angle_" + sd);
        const double scale = 1 + std::max(std::abs(theta), std::abs(cmd));
        // the bound on |d delta| of the comment above, and what it does to tau (T_0 + 4 T_d ~ 0.35)
        const double tol_delta = 50 * 4 * 1.1e-16 * scale, tol_tau = tol_delta * 0.35 * 2;
        const double delta = m.load_angle(cmd, theta);
        const double tau = m.wheel_torque(cmd, theta, rate);
        INFO(name << " row " << i << " side " << sd << ": t = " << t.at(i, "t"));
        CHECK(std::abs(delta - delta_ref) <= tol_delta);
        CHECK(std::abs(tau - t.at(i, "tau_" + sd)) <= tol_tau);
        CHECK(m.wheel_torque_limit(rate) == Approx(t.at(i, "torque_limit_" + sd)).epsilon(1e-14));
        CHECK(double(StepperMotor::lost_steps(delta_ref)) == t.at(i, "lost_steps_" + sd));
        worst_tau = std::max(worst_tau, std::abs(tau - t.at(i, "tau_" + sd)));
        worst_delta = std::max(worst_delta, std::abs(delta - delta_ref));
      }
    }
    std::printf("[stepper] %s: %zu rows, largest |tau - tau_ref| %.3g N m, |delta - delta_ref| %.3g rad\n",
                name.c_str(), t.rows.size(), worst_tau, worst_delta);
  }
  if (cases == 0) WARN("no drive reference CSV found: the torque law was not compared with the reference");
}

TEMPLATE_TEST_CASE("stepper: lost steps are whole multiples of 4 with the sign of delta", "[stepper]", float,
                   double) {
  using S = TestType;
  const double pi = double(kPi);
  // by hand: delta / 2 pi rounded to the nearest electrical period, 4 full steps each
  struct Case {
    double delta;
    long long steps;
  };
  const std::vector<Case> cases = {{0.0, 0},           {1.0, 0},    {3.1, 0},      {3.2, 4},
                                   {-3.2, -4},         {2 * pi, 4}, {-2 * pi, -4}, {3 * pi - 0.01, 4},
                                   {3 * pi + 0.01, 8}, {140.6, 88}, {-140.6, -88}, {1000.0, 636}};
  for (const Case &c : cases) {
    INFO("delta = " << c.delta);
    CHECK(StepperMotorTpl<S>::lost_steps(S(c.delta)) == c.steps);
  }
  // every delta on a fine grid: a multiple of 4, the sign of delta (or 0), and |steps| / 4 within
  // half a period of |delta| / 2 pi
  for (int k = -2000; k <= 2000; ++k) {
    const double delta = k * 0.0173;
    const long long n = StepperMotorTpl<S>::lost_steps(S(delta));
    INFO("delta = " << delta);
    CHECK(n % 4 == 0);
    CHECK((n == 0 || (n > 0) == (delta > 0)));
    CHECK(std::abs(double(n) / 4 - delta / (2 * pi)) <= 0.5 + 1e-6);
  }
  // The odd multiples of pi round away from zero on either side (documented): pi itself, in S,
  // lies within an ulp of pi, and delta / 2 pi rounds to 1/2 or its neighbours; the count at the
  // unstable equilibrium is then 0 or 4 depending on that last bit. Away from the rounding
  // (1e-5 rad) it is determined.
  CHECK(StepperMotorTpl<S>::lost_steps(S(pi + 1e-5)) == 4);
  CHECK(StepperMotorTpl<S>::lost_steps(S(-pi - 1e-5)) == -4);
  CHECK(StepperMotorTpl<S>::lost_steps(S(pi - 1e-5)) == 0);
  CHECK(StepperMotorTpl<S>::lost_steps(S(0.5) * S(6.283185307179586)) ==
        -StepperMotorTpl<S>::lost_steps(S(-0.5) * S(6.283185307179586))); // symmetric
  // Issue 22 item 8: beyond the range of the count (NaN, inf, 1e20) the count was 0, and between
  // 2 pi 2.3e18 and 2 pi 4.6e18 rad (4 round(delta / 2 pi) past 2^63) it wrapped to a negative
  // number. Now: a count as large as it goes, with the sign of delta, from kMaxLostSteps / 4
  // electrical periods on; NaN has no count and throws.
  using M = StepperMotorTpl<S>;
  const S inf = std::numeric_limits<S>::infinity();
  CHECK(M::kMaxLostSteps == 8000000000000000000LL);
  CHECK(M::lost_steps(inf) == M::kMaxLostSteps);
  CHECK(M::lost_steps(-inf) == -M::kMaxLostSteps);
  for (const double big : {1.6e19, 2e19, 2.9e19, 1e20, 1e30}) { // 2.5e18 to 1.6e29 periods
    INFO("delta = " << big);
    CHECK(M::lost_steps(S(big)) == M::kMaxLostSteps);
    CHECK(M::lost_steps(S(-big)) == -M::kMaxLostSteps);
  }
  // below the saturation the count is exact to the rounding of S: 1e18 rad is 1.59e17 periods
  const long long n_big = M::lost_steps(S(1e18));
  CHECK(n_big % 4 == 0);
  CHECK(std::abs(double(n_big) / 4 - double(S(1e18)) / (2 * pi)) <= 1e-6 * double(n_big) / 4);
  CHECK_THROWS_AS(M::lost_steps(std::numeric_limits<S>::quiet_NaN()), std::domain_error);
  CHECK_THROWS_WITH(M::lost_steps(std::numeric_limits<S>::quiet_NaN()), Catch::Contains("load angle is NaN"));
  // the torque margin 1 - |sin delta|
  CHECK(StepperMotorTpl<S>::torque_margin(S(0)) == S(1));
  CHECK(std::abs(double(StepperMotorTpl<S>::torque_margin(S(pi / 2)))) <= 2 * unit_roundoff<S>());
  CHECK(std::abs(double(StepperMotorTpl<S>::torque_margin(S(-0.5))) - (1 - std::sin(0.5))) <=
        4 * unit_roundoff<S>());
}

TEST_CASE("stepper: exactly at an odd multiple of pi the count rounds away from zero", "[stepper]") {
  // Values of delta whose quotient by 2 pi, formed as the code forms it (delta times the double
  // nearest 1 / (2 pi)), is exactly k + 1/2: llround then goes away from zero, on either side.
  const double inv = 0.15915494309189533577;
  int checked = 0;
  for (int k = 0; k < 50; ++k) {
    const double half = k + 0.5;
    for (double delta = half / inv, i = 0; i < 8; ++i, delta = std::nextafter(delta, 1e9)) {
      if (delta * inv != half) continue;
      CHECK(StepperMotor::lost_steps(delta) == 4 * (k + 1));
      CHECK(StepperMotor::lost_steps(-delta) == -4 * (k + 1));
      ++checked;
    }
  }
  CHECK(checked >= 25); // for most k one of the 8 neighbours of (k + 1/2) 2 pi qualifies
}

TEST_CASE("stepper: the pull-out torque and where it reaches 0", "[stepper]") {
  // The end of the pull-out curve, found here by bisection on T_0(w) - b_m w over [0, V_s / K_m]
  // (the function falls strictly, so the bracket holds one zero), against the code's closed form.
  // Bisection to the last bit: 200 halvings of a 72 rad/s bracket are far more than enough.
  const auto bisect = [](const StepperMotor &m) {
    double lo = 0, hi = m.amplitude_zero_speed();
    for (int i = 0; i < 200 && hi - lo > 0; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      (m.pullout_torque(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  struct Variant {
    const char *what;
    double damping, supply;
    int regime; // where the zero lies
  };
  const std::vector<Variant> variants = {
      {"RICIMAF values", 5e-3, 12.0, StepperMotor::VOLTAGE_LIMITED},
      {"no damping", 0.0, 12.0, StepperMotor::NO_TORQUE},
      {"heavy damping", 0.02, 12.0, StepperMotor::CURRENT_LIMITED},
      {"low supply (R I > V_s)", 5e-3, 2.0, StepperMotor::VOLTAGE_LIMITED}};
  for (const Variant &v : variants) {
    Stepper s;
    s.damping = v.damping;
    s.supply_voltage = v.supply;
    const StepperMotor m(s, 1.0);
    const double z = m.pullout_zero_speed(), zb = bisect(m);
    INFO(v.what << ": closed form " << z << ", bisection " << zb);
    // The pull-out torque's slope at its zero is <= -b_m (and ~ -0.17 N m s/rad for b_m = 0, the
    // amplitude's own slope there): a speed error e moves the torque by |slope| e, and the
    // bisection pins the torque's sign change to ~eps * 0.3 N m. The closed form's ~10 roundings
    // of z: 1e-13 relative covers both.
    CHECK(std::abs(z - zb) <= 1e-13 * z);
    CHECK(std::abs(m.pullout_torque(z)) <= 1e-14);
    CHECK(m.pullout_torque(z * (1 - 1e-9)) > 0);
    if (v.damping > 0) CHECK(m.pullout_torque(z * (1 + 1e-9)) < 0);
    if (v.regime == StepperMotor::NO_TORQUE)
      CHECK(z == m.amplitude_zero_speed());
    else
      CHECK(m.amplitude_regime(z) == v.regime);
    CHECK(z <= m.amplitude_zero_speed());
  }
  // RICIMAF: 43.085 rad/s; check the closed form's value by hand at the digits of the bisection
  const StepperMotor m;
  CHECK(std::abs(m.pullout_zero_speed() - 43.085) < 1e-3);
  // the low-supply motor is voltage-limited from standstill: onset 0, T_0(0) = K_m V_s / R
  Stepper low;
  low.supply_voltage = 2.0;
  const StepperMotor ml(low, 1.0);
  CHECK(ml.voltage_limit_onset() == 0.0);
  CHECK(std::abs(ml.amplitude(0.0) - 0.4 / (std::sqrt(2.0) * 1.7) * 2.0 / 1.5) <= 4e-16);
  CHECK(ml.amplitude_regime(0.0) == StepperMotor::CURRENT_LIMITED);
  CHECK(ml.amplitude_regime(1e-12) == StepperMotor::VOLTAGE_LIMITED);
  CHECK(std::abs(ml.amplitude(1e-9) - ml.amplitude(0.0)) <= 1e-9); // continuous at 0+
}

TEMPLATE_TEST_CASE("stepper: the steady torque margin says whether the motor can give a torque", "[stepper]",
                   float, double) {
  using S = TestType;
  const double u = unit_roundoff<S>();
  const double N = 2.0;
  const StepperMotorTpl<S> m(StepperTpl<S>{}, S(N));
  const StepperMotor md(Stepper{}, N);
  for (double thetadot : {0.0, 5.0, -12.0, 17.0, 19.0, 30.0}) {
    const double po = md.pullout_torque(N * thetadot); // pull-out at the shaft
    const double t0 = md.amplitude(N * thetadot);
    for (double frac : {-1.5, -1.0, -0.5, 0.0, 0.3, 0.999, 1.0, 1.001, 2.0}) {
      // a wheel torque in the direction of motion (driving), frac of the pull-out torque
      const double dir = thetadot < 0 ? -1.0 : 1.0;
      const double tau = dir * frac * N * po;
      const double margin = double(m.steady_torque_margin(S(tau), S(thetadot)));
      INFO("thetadot " << thetadot << ", tau " << tau);
      if (po > 0) {
        // driving (frac >= 0): the margin is the distance to the pull-out torque over T_0
        if (frac >= 0) {
          const double want = (po - frac * po) / t0;
          CHECK(std::abs(margin - want) <= 40 * u * (1 + 2 * po / t0));
          if (frac < 0.999) CHECK(margin > 0);
          if (frac > 1.001) CHECK(margin < 0);
        }
        // The load angle at which the motor gives tau exists iff margin >= 0, and there the motor law
        // (without detent) gives back tau: build it and check (double).
        if (margin > 0.0) {
          const double sdelta = (tau / N + 5e-3 * N * thetadot) / t0;
          const double delta = std::asin(sdelta);
          Stepper nodetent;
          nodetent.detent_torque = 0;
          const StepperMotor mn(nodetent, N);
          const double theta = 0.3, cmd = theta + delta / (50 * N);
          CHECK(std::abs(mn.wheel_torque(cmd, theta, thetadot) - tau) <= 64 * u * N * 0.3 + 1e-15);
          CHECK(std::abs(double(StepperMotor::torque_margin(delta)) - margin) <= 64 * u + 1e-14);
        }
      }
    }
  }
  // braking: a torque against the motion is helped by the damping, driving torque is not
  const S w = S(15);
  CHECK(m.steady_torque_margin(S(-0.2), w) > m.steady_torque_margin(S(0.2), w));
  // no amplitude left: the motor cannot give anything
  const S beyond = S(1.01) * m.amplitude_zero_wheel_rate();
  CHECK(m.steady_torque_margin(S(0), beyond) == -std::numeric_limits<S>::infinity());
}

TEMPLATE_TEST_CASE("stepper: the pull-out curve's columns, onset and end", "[stepper]", float, double) {
  using S = TestType;
  const double u = unit_roundoff<S>();
  const double N = 3.0, r = 0.04;
  const StepperMotorTpl<S> m(StepperTpl<S>{}, S(N));
  PullOutRowTpl<S> rows[41];
  const int n = pullout_curve(m, S(r), rows, 41);
  REQUIRE(n == 41);
  const double on = double(m.voltage_limit_onset()), end = double(m.pullout_zero_speed());
  bool has_onset = false;
  for (int i = 0; i < n; ++i) {
    const PullOutRowTpl<S> &row = rows[i];
    // the shaft speed of the row, from the step rate: a full step is (pi/2) / N_r of shaft angle
    const double w = double(row.full_steps_per_s) * (double(kPi) / 2) / 50;
    INFO("row " << i << ", omega_m " << w);
    // column relations, each a few roundings in S
    CHECK(std::abs(double(row.motor_rev_per_s) - w / (2 * double(kPi))) <= 8 * u * w);
    CHECK(std::abs(double(row.wheel_rate) - w / N) <= 8 * u * w);
    CHECK(std::abs(double(row.robot_speed) - r * double(row.wheel_rate)) <= 2 * u * r * w);
    CHECK(std::abs(double(row.torque_wheel) - N * double(row.torque_motor)) <= 2 * u * N * 0.3);
    // the pull-out torque T_0 - b_m omega_m, from the amplitude (tested above)
    if (i < n - 1)
      CHECK(std::abs(double(row.torque_motor) - (double(m.amplitude(S(w))) - 5e-3 * w)) <= 16 * u * 0.3);
    if (i > 0) {
      CHECK(row.full_steps_per_s > rows[i - 1].full_steps_per_s); // strictly increasing speeds
      CHECK(row.torque_motor < rows[i - 1].torque_motor);         // and falling torque
    }
    if (w == on) has_onset = true;
    if (std::abs(w - on) <= 8 * u * on) has_onset = true; // the speed is recovered from the step rate
  }
  CHECK(rows[0].full_steps_per_s == S(0));
  CHECK(rows[0].torque_motor == m.standstill_amplitude());
  CHECK(std::abs(double(rows[n - 1].full_steps_per_s) * (double(kPi) / 2) / 50 - end) <= 8 * u * end);
  CHECK(rows[n - 1].torque_motor == S(0));
  CHECK(has_onset);
  // 35.7 of 43.1: the onset splits 40 intervals 33 / 7 (in proportion, rounded)
  CHECK(std::abs(double(rows[33].full_steps_per_s) * (double(kPi) / 2) / 50 - on) <= 8 * u * on);
  // too small an array: nothing written
  CHECK(pullout_curve(m, S(r), rows, 2) == 0);
  // the callback form gives the same rows
  int k = 0;
  bool same = true;
  CHECK(for_each_pullout_row(m, S(r), 40, [&](const PullOutRowTpl<S> &row) {
          same = same && row.full_steps_per_s == rows[k].full_steps_per_s &&
                 row.torque_motor == rows[k].torque_motor;
          ++k;
        }) == 41);
  CHECK(same);
  // one piece when the damping ends the curve before the onset
  StepperTpl<S> heavy;
  heavy.damping = S(0.02);
  const StepperMotorTpl<S> mh(heavy, S(1));
  REQUIRE(mh.pullout_zero_speed() < mh.voltage_limit_onset());
  PullOutRowTpl<S> hrows[11];
  REQUIRE(pullout_curve(mh, S(r), hrows, 11) == 11);
  for (int i = 0; i <= 10; ++i)
    CHECK(std::abs(double(hrows[i].wheel_rate) - i * double(mh.pullout_zero_speed()) / 10) <=
          4 * u * double(mh.pullout_zero_speed()));
}

TEST_CASE("stepper: float against double", "[stepper]") {
  const double u = unit_roundoff<float>();
  const StepperMotor md;
  const StepperMotorf mf;
  const double zero = md.amplitude_zero_speed();
  double worst = 0;
  for (int k = 0; k <= 400; ++k) {
    const double w = zero * 1.1 * k / 400;
    const float wf = float(w);
    // The amplitude in float: ~20 roundings in the root and the constants, 32u of the standstill
    // value; plus the float speed's own rounding u w times the slope (<= 0.02 N m s/rad).
    const double tol = 32 * u * 0.2824 + u * w * 0.02;
    const double err = std::abs(double(mf.amplitude(wf)) - md.amplitude(double(wf)));
    INFO("omega_m " << w);
    CHECK(err <= tol);
    worst = std::max(worst, err / tol);
  }
  // the torque law at moderate angles (the detent angle 4 N_r theta is where float loses most:
  // 200 rad at theta = 1, ulp 1.5e-5 rad; the float sin of it is then only good to ~u * 200)
  for (double theta : {0.0, 0.01, 0.5, 1.0}) {
    for (double lag : {0.0, 0.002, -0.01, 0.03}) {
      for (double rate : {0.0, 9.0, 40.0}) {
        const float tf = float(theta), cf = float(theta + lag), rf = float(rate);
        const double tau_d = md.wheel_torque(double(cf), double(tf), double(rf));
        const double tau_f = double(mf.wheel_torque(cf, tf, rf));
        // delta = 50 (c - t): the subtraction of the float inputs is exact (Sterbenz, same
        // binade) or carries u |c|, times 50; the detent angle 200 theta carries u 200 theta;
        // each enters with its torque amplitude (0.28, 0.015); plus the amplitude's 32u.
        const double tol = 0.28 * (50 * u * std::abs(theta + lag) + 4 * u) +
                           0.015 * (200 * u * theta * 2 + 4 * u) + 32 * u * 0.2824 + 5e-3 * 4 * u * rate;
        INFO("theta " << theta << ", lag " << lag << ", rate " << rate);
        CHECK(std::abs(tau_f - tau_d) <= tol);
      }
    }
  }
  CHECK(std::abs(double(mf.voltage_limit_onset()) - md.voltage_limit_onset()) <= 32 * u * 35.7);
  CHECK(std::abs(double(mf.pullout_zero_speed()) - md.pullout_zero_speed()) <= 32 * u * 43.1);
  std::printf("[stepper] float amplitude against double: largest error %.3g of its tolerance\n", worst);
}

TEST_CASE("stepper: parameter validation and cast", "[stepper]") {
  CHECK(validate(Stepper{}).ok);
  CHECK(validate(Params{}).ok);
  struct Bad {
    const char *key;
    void (*set)(Stepper &);
  };
  const Bad bad[] = {
      {"stepper.rotor_teeth", [](Stepper &s) { s.rotor_teeth = 0; }},
      {"stepper.rotor_teeth", [](Stepper &s) { s.rotor_teeth = -50; }},
      {"stepper.holding_torque", [](Stepper &s) { s.holding_torque = 0; }},
      {"stepper.rated_current", [](Stepper &s) { s.rated_current = -1; }},
      {"stepper.phase_resistance", [](Stepper &s) { s.phase_resistance = std::nan(""); }},
      {"stepper.phase_inductance", [](Stepper &s) { s.phase_inductance = 0; }},
      {"stepper.detent_torque", [](Stepper &s) { s.detent_torque = -1e-3; }},
      {"stepper.damping", [](Stepper &s) { s.damping = std::numeric_limits<double>::infinity(); }},
      {"stepper.run_current", [](Stepper &s) { s.run_current = 0; }},
      {"stepper.supply_voltage", [](Stepper &s) { s.supply_voltage = -12; }},
  };
  for (const Bad &b : bad) {
    Stepper s;
    b.set(s);
    const ParamCheck c = validate(s);
    INFO(b.key);
    CHECK_FALSE(c.ok);
    CHECK(std::string(c.key) == b.key);
    // through the robot's drive parameters too, but only when it has steppers
    DriveParams p;
    p.stepper = s;
    CHECK_FALSE(validate(p).ok);
    CHECK(std::string(validate(p).key) == b.key);
    p.stepper.reset();
    CHECK(validate(p).ok);
  }
  // zero detent and damping are allowed
  Stepper s;
  s.detent_torque = 0;
  s.damping = 0;
  CHECK(validate(s).ok);
  // cast keeps every value (float then back: within a float rounding), the integer exactly, and
  // whether there is a stepper at all
  DriveParams p;
  p.stepper->rotor_teeth = 200;
  p.robot.geometry.track_width = 0.25;
  const DriveParamsf pf = p.cast<float>();
  REQUIRE(pf.stepper.has_value());
  CHECK(pf.stepper->rotor_teeth == 200);
  CHECK(pf.stepper->supply_voltage == 12.0f);
  CHECK(pf.stepper->phase_inductance == float(2.8e-3));
  CHECK(pf.stepper->run_current == 1.2f);
  CHECK(pf.robot.geometry.track_width == 0.25f);
  p.stepper.reset();
  CHECK_FALSE(p.cast<float>().stepper.has_value());
  int count = 0;
  for_each_stepper_parameter(s, [&](const char *, const auto &, Range) { ++count; });
  CHECK(count == 13); // docs/model.md section 13 (9 keys) and section 15 (4)
}
