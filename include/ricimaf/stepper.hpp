/// \file stepper.hpp
/// \brief The hybrid stepper motors that drive RICIMAF's wheels (docs/model.md section 13): their
///        parameters, the voltage-limited torque amplitude T_0(omega_m), the torque law, the load
///        angle and the lost steps, the pull-out torque and its curve.
///
/// Part of `ricimaf::core`: no Eigen even, no heap, no exceptions (but lost_steps() of a NaN where the
/// compiler has them); every function is a template on the scalar (float and double). It needs
/// nothing of the robot but the gear ratio (a number): drive_params.hpp puts a robot's parameters
/// and its motors' together.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>
#if defined(__cpp_exceptions)
#include <stdexcept>
#endif

#include "ricimaf/validation.hpp"

namespace ricimaf {

/// The driver model of the phase currents (docs/model.md section 15; `stepper.driver`).
enum class StepperDriver : int {
  Ideal = 0,   ///< the currents are what the driver sets (section 13, quasi-static): no electrical states
  Current = 1, ///< a cycle-averaged chopper: per-phase current loop of bandwidth f_c, clamped to +-V_s
  Voltage = 2, ///< voltage-mode PWM (as StealthChop): V_a (cos, sin) of the table angle, no current loop
};

/// The number of drivers, and their names in the parameter file in the enum's order: the one
/// list the loader, Python's Params and driver_name() read.
constexpr int kStepperDriverCount = 3;
/// The drivers' names in the parameter file (stepper.driver), in StepperDriver order.
constexpr const char *kStepperDriverNames[kStepperDriverCount] = {"ideal", "current", "voltage"};

/// Whether `d` is one of the three drivers (a value cast from an integer may not be); the
/// Range::Choice check of validate() (validation.hpp, FirstOutOfRange).
constexpr bool valid_choice(StepperDriver d) {
  return int(d) >= 0 && int(d) < kStepperDriverCount;
}

/// The name of a driver ("ideal", "current", "voltage"), or "?" for a value out of the enum.
constexpr const char *driver_name(StepperDriver d) {
  return valid_choice(d) ? kStepperDriverNames[int(d)] : "?";
}

/// The largest microstep count of `stepper.microsteps` (docs/model.md section 15).
constexpr int kMaxMicrosteps = 256;

/// The stepper motor and its driver (docs/model.md section 13, table "Parameters"; the `stepper:`
/// section of a parameter file). Default-constructed it holds the RICIMAF values: a
/// 17HS4401-class NEMA-17 motor on a 12 V sine-cosine microstepping driver set to 1.2 A.
///
/// N_r is an integer and is held as one (`int`): the YAML loader accepts only integer notation
/// for it, and validate() requires it >= 1.
template <typename Scalar>
struct StepperTpl {
  int rotor_teeth = 50;                     ///< N_r [-], rotor teeth (1.8 degree motor; datasheet)
  Scalar holding_torque = Scalar(0.40);     ///< T_hold [N m], both phases at the rated current (datasheet)
  Scalar rated_current = Scalar(1.7);       ///< I_rated [A RMS] per phase (datasheet)
  Scalar phase_resistance = Scalar(1.5);    ///< R [ohm] per phase (datasheet)
  Scalar phase_inductance = Scalar(2.8e-3); ///< L [H] per phase (datasheet)
  Scalar detent_torque = Scalar(0.015);     ///< T_d [N m], detent amplitude (estimate; datasheet max 0.022)
  Scalar damping = Scalar(5.0e-3);          ///< b_m [N m s/rad], shaft viscous damping (estimate)
  Scalar run_current = Scalar(1.2);         ///< I_run [A RMS], the driver's setting (default: rated_current)
  Scalar supply_voltage = Scalar(12.0);     ///< V_s [V], the driver's supply
  // --- docs/model.md section 15: the phase currents and the driver ---------------------------------
  StepperDriver driver = StepperDriver::Ideal; ///< the driver model (ideal: section 13 exactly)
  Scalar current_bandwidth = Scalar(3000);     ///< f_c [Hz], the `current` driver's loop bandwidth
  /// g [V s/rad at the shaft], the `voltage` driver's back-EMF feed-forward; default K_m =
  /// T_hold / (sqrt 2 I_rated) (a file without the key gets K_m of its own motor).
  Scalar voltage_gradient = holding_torque / (Scalar(1.41421356237309504880) * rated_current);
  int microsteps = 0; ///< mu, microsteps per full step of the driver's table, 0..256 (0: continuous)

  /// The same parameters in another scalar type.
  template <typename Other>
  StepperTpl<Other> cast() const {
    StepperTpl<Other> o;
    o.rotor_teeth = rotor_teeth;
    o.holding_torque = Other(holding_torque);
    o.rated_current = Other(rated_current);
    o.phase_resistance = Other(phase_resistance);
    o.phase_inductance = Other(phase_inductance);
    o.detent_torque = Other(detent_torque);
    o.damping = Other(damping);
    o.run_current = Other(run_current);
    o.supply_voltage = Other(supply_voltage);
    o.driver = driver;
    o.current_bandwidth = Other(current_bandwidth);
    o.voltage_gradient = Other(voltage_gradient);
    o.microsteps = microsteps;
    return o;
  }
};

using Stepper = StepperTpl<double>; ///< StepperTpl in double
using Stepperf = StepperTpl<float>; ///< StepperTpl in float

/// Calls `f(key, value_ref, range)` for every stepper parameter, in parameter-file order (docs/model.md
/// section 13): the one list of keys and ranges that validate() and the YAML loader use.
/// `stepper.rotor_teeth` is passed as an `int` reference with Range::Positive, which for an
/// integer means >= 1, `stepper.microsteps` as an `int` with Range::Microsteps (0..256),
/// `stepper.driver` as a `StepperDriver` reference with Range::Choice; every other parameter as a
/// `Scalar` reference. `f` must therefore accept all three (a generic lambda). `S` is
/// `StepperTpl<Scalar>` or `const StepperTpl<Scalar>`. The keys of section 15 come last.
template <typename S, typename F>
void for_each_stepper_parameter(S &s, F &&f) {
  f("stepper.rotor_teeth", s.rotor_teeth, Range::Positive);
  f("stepper.holding_torque", s.holding_torque, Range::Positive);
  f("stepper.rated_current", s.rated_current, Range::Positive);
  f("stepper.phase_resistance", s.phase_resistance, Range::Positive);
  f("stepper.phase_inductance", s.phase_inductance, Range::Positive);
  f("stepper.detent_torque", s.detent_torque, Range::NonNegative);
  f("stepper.damping", s.damping, Range::NonNegative);
  f("stepper.run_current", s.run_current, Range::Positive);
  f("stepper.supply_voltage", s.supply_voltage, Range::Positive);
  f("stepper.driver", s.driver, Range::Choice);
  f("stepper.current_bandwidth", s.current_bandwidth, Range::Positive);
  f("stepper.voltage_gradient", s.voltage_gradient, Range::NonNegative);
  f("stepper.microsteps", s.microsteps, Range::Microsteps);
}

/// The default of `stepper.voltage_gradient` for these parameters: K_m = T_hold / (sqrt 2 I_rated)
/// [V s/rad] (docs/model.md section 15's table), the back-EMF constant, so V_a = R I_pk + K_m |omega_cmd|
/// feeds the back-EMF of the commanded speed forward.
template <typename Scalar>
Scalar default_voltage_gradient(const StepperTpl<Scalar> &s) {
  return s.holding_torque / (Scalar(1.41421356237309504880) * s.rated_current);
}

/// Checks every stepper parameter against docs/model.md section 13's ranges (rotor_teeth >= 1, the
/// others finite and > 0 or >= 0); no exceptions, usable in firmware.
/// \return the first parameter out of range, or `ok`.
template <typename Scalar>
ParamCheck validate(const StepperTpl<Scalar> &stepper) {
  FirstOutOfRange first;
  for_each_stepper_parameter(stepper, first);
  return first.result;
}

/// One stepper motor with its gearbox, as the wheel sees it (docs/model.md section 13): the torque
/// amplitude T_0(omega_m), the torque law, the load angle and its bookkeeping, the pull-out torque.
///
/// Built once from the parameters and the gear ratio N (`motor.gear_ratio`, motor turns per wheel
/// turn); the constants every call needs are cached. Notation: theta the wheel angle relative to
/// the chassis [rad], thetadot its rate [rad/s], theta_m = N theta and omega_m = N thetadot the
/// shaft's; theta_cmd the commanded wheel angle, phi_cmd = N_r N theta_cmd the commanded
/// electrical angle, delta = phi_cmd - N_r theta_m = N_r N (theta_cmd - theta) the load angle.
///
/// Preconditions (not checked: no exceptions here): validate(stepper).ok and N finite and > 0.
template <typename Scalar>
class StepperMotorTpl {
  static_assert(std::is_floating_point<Scalar>::value, "StepperMotorTpl needs a floating-point Scalar");

public:
  /// Which formula of T_0 a shaft speed falls under (amplitude_regime()).
  enum Regime : int {
    CURRENT_LIMITED = 0, ///< |omega_m| <= voltage_limit_onset(): T_0 = K_m min(I, V_s / R), constant
    VOLTAGE_LIMITED = 1, ///< between the two kinks: T_0 = K_m I(omega_m), the root of the voltage quadratic
    NO_TORQUE = 2,       ///< |omega_m| >= amplitude_zero_speed(): T_0 = 0
  };

  StepperMotorTpl() : StepperMotorTpl(StepperTpl<Scalar>{}, Scalar(1)) {}

  /// \param[in] stepper    the motor and driver (docs/model.md section 13).
  /// \param[in] gear_ratio N [-], motor turns per wheel turn (`motor.gear_ratio`).
  StepperMotorTpl(const StepperTpl<Scalar> &stepper, Scalar gear_ratio) : prm_(stepper), gear_(gear_ratio) {
    using std::sqrt;
    const Scalar sqrt2 = Scalar(1.41421356237309504880);
    const Scalar R = stepper.phase_resistance, V = stepper.supply_voltage;
    teeth_ = Scalar(stepper.rotor_teeth);
    k_m_ = stepper.holding_torque / (sqrt2 * stepper.rated_current);
    i_peak_ = sqrt2 * stepper.run_current;
    nr_l_ = teeth_ * stepper.phase_inductance;
    r_k_ = R * k_m_;
    r2v2_ = (R * V) * (R * V);
    v_ = V;
    electrical_per_wheel_ = teeth_ * gear_ratio;
    detent_per_wheel_ = Scalar(4) * electrical_per_wheel_;
    b_m_ = stepper.damping;
    t_d_ = stepper.detent_torque;
    zero_speed_ = V / k_m_;
    // Onset: the speed w at which the voltage equation (N_r w L I)^2 + (R I + K_m w)^2 = V_s^2
    // holds at the peak current I, i.e. the positive root of the quadratic in w
    //   (N_r^2 L^2 I^2 + K_m^2) w^2 + 2 R K_m I w + (R^2 I^2 - V_s^2) = 0.
    // Its discriminant / 4 is K_m^2 V_s^2 + (N_r L I)^2 (V_s^2 - R^2 I^2), and the root in the form
    // -c / (b/2 + sqrt(disc/4)) has no cancellation. None when the supply cannot even drive I at
    // standstill (R I >= V_s): then the amplitude is voltage-limited from 0 on.
    const Scalar headroom = (V - R * i_peak_) * (V + R * i_peak_); // V_s^2 - R^2 I^2
    if (headroom > Scalar(0)) {
      const Scalar x = nr_l_ * i_peak_;
      onset_ = headroom / (r_k_ * i_peak_ + sqrt(k_m_ * k_m_ * V * V + x * x * headroom));
      t_flat_ = stepper.holding_torque * (stepper.run_current / stepper.rated_current); // = K_m I
    } else {
      onset_ = Scalar(0);
      t_flat_ = k_m_ * (V / R); // I(0) = V_s / R
    }
    pullout_zero_ = find_pullout_zero();
  }

  // --- read-only constants -------------------------------------------------------------------
  /// The parameters it was built from.
  const StepperTpl<Scalar> &parameters() const { return prm_; }
  /// N [-], motor turns per wheel turn.
  Scalar gear_ratio() const { return gear_; }
  /// N_r [-] as a Scalar.
  Scalar rotor_teeth() const { return teeth_; }
  /// K_m = T_hold / (sqrt 2 I_rated) [N m / A], the peak torque constant (docs/model.md section 13).
  Scalar torque_constant() const { return k_m_; }
  /// I = sqrt 2 I_run [A], the peak phase current the driver sets (docs/model.md section 13).
  Scalar peak_current() const { return i_peak_; }
  /// T_0(0) [N m], the standstill amplitude: T_hold I_run / I_rated while R I <= V_s, else K_m V_s / R.
  Scalar standstill_amplitude() const { return t_flat_; }
  /// The shaft speed [rad/s] at which the voltage limit sets in (the first kink of T_0): the
  /// positive root w of (N_r w L I)^2 + (R I + K_m w)^2 = V_s^2 with I = sqrt 2 I_run; 0 when
  /// R I >= V_s. For the RICIMAF values 35.708 rad/s.
  Scalar voltage_limit_onset() const { return onset_; }
  /// V_s / K_m [rad/s]: the shaft speed at which T_0 reaches 0 (the second kink), the back-emf
  /// alone then takes the whole supply. For the RICIMAF values 72.12 rad/s.
  Scalar amplitude_zero_speed() const { return zero_speed_; }
  /// The shaft speed [rad/s] at which the pull-out torque T_0 - b_m |omega_m| reaches 0 (the end of
  /// the pull-out curve); amplitude_zero_speed() when b_m = 0, below it otherwise.
  Scalar pullout_zero_speed() const { return pullout_zero_; }
  /// The same three speeds as wheel rates [rad/s] (divided by N), for events on thetadot.
  Scalar onset_wheel_rate() const { return onset_ / gear_; }
  /// amplitude_zero_speed() as a wheel rate [rad/s] (divided by N).
  Scalar amplitude_zero_wheel_rate() const { return zero_speed_ / gear_; }
  /// pullout_zero_speed() as a wheel rate [rad/s] (divided by N): where the wheel's pull-out torque ends.
  Scalar pullout_zero_wheel_rate() const { return pullout_zero_ / gear_; }

  /// Which formula T_0 uses at the shaft speed `omega_m` [rad/s] (the same comparisons as
  /// amplitude()): an integrator that restarts where T_0 has a kink locates the changes of this
  /// value, i.e. the zeros of |omega_m| - voltage_limit_onset() and |omega_m| - amplitude_zero_speed().
  Regime amplitude_regime(Scalar omega_m) const {
    using std::abs;
    const Scalar w = abs(omega_m);
    if (w <= onset_) return CURRENT_LIMITED;
    return (v_ - k_m_ * w > Scalar(0)) ? VOLTAGE_LIMITED : NO_TORQUE;
  }

  // --- the torque amplitude ------------------------------------------------------------------
  /// The voltage-limited quasi-static torque amplitude T_0(omega_m) [N m] (docs/model.md section 13,
  /// "Voltage limit"); even in omega_m.
  ///
  /// Below the onset T_0 = K_m I (constant). Above it T_0 = K_m I(w), w = |omega_m|, with I(w)
  /// the positive root of
  ///   (N_r^2 L^2 w^2 + R^2) I^2 + 2 R K_m w I + (K_m^2 w^2 - V_s^2) = 0,
  /// evaluated without cancellation as I = D / (R K_m w + sqrt(R^2 V_s^2 + (N_r L w)^2 D)) with
  /// D = (V_s - K_m w)(V_s + K_m w) = V_s^2 - K_m^2 w^2 (the discriminant / 4 simplifies to the
  /// square root's argument); T_0 = 0 for w >= V_s / K_m (D <= 0).
  /// Cost: one comparison below the onset; one sqrt and one division above it.
  ///
  /// \param[in]  omega_m  shaft speed [rad/s].
  /// \param[out] d_domega if not null, dT_0/domega_m [N m s/rad] (implicit differentiation of the
  ///   quadratic: dI/dw = -(N_r^2 L^2 w I^2 + R K_m I + K_m^2 w) / sqrt(R^2 V_s^2 + (N_r L w)^2 D),
  ///   times sign(omega_m)). At a kink it is the derivative of the range the speed belongs to
  ///   (amplitude_regime()): 0 at the onset itself and at and beyond V_s / K_m.
  /// \return T_0 [N m], >= 0.
  Scalar amplitude(Scalar omega_m, Scalar *d_domega = nullptr) const {
    using std::abs;
    using std::sqrt;
    const Scalar w = abs(omega_m);
    if (w <= onset_) {
      if (d_domega) *d_domega = Scalar(0);
      return t_flat_;
    }
    const Scalar kw = k_m_ * w;
    const Scalar gap = v_ - kw; // V_s - K_m w: the voltage the back-emf leaves for R I and L
    if (gap <= Scalar(0)) {     // D <= 0: no current; returned early, as (N_r L w)^2 may overflow
      if (d_domega) *d_domega = Scalar(0);
      return Scalar(0);
    }
    const Scalar D = gap * (v_ + kw);
    const Scalar x = nr_l_ * w; // N_r L w [ohm]: the phase reactance
    const Scalar root = sqrt(r2v2_ + x * x * D);
    const Scalar current = D / (r_k_ * w + root);
    if (d_domega) {
      const Scalar di_dw = -(x * nr_l_ * current * current + r_k_ * current + k_m_ * kw) / root;
      *d_domega = k_m_ * (omega_m < Scalar(0) ? -di_dw : di_dw);
    }
    return k_m_ * current;
  }

  /// Pull-out torque [N m] at the shaft speed `omega_m` [rad/s]: the largest steady load the motor
  /// holds at that speed, T_0(omega_m) - b_m |omega_m| (docs/files.md `pullout`, docs/model.md section 13);
  /// negative beyond pullout_zero_speed() (there it cannot even carry its own damping).
  Scalar pullout_torque(Scalar omega_m) const {
    using std::abs;
    return amplitude(omega_m) - b_m_ * abs(omega_m);
  }

  // --- the torque law ------------------------------------------------------------------------
  /// The motor shaft torque (docs/model.md section 13)
  ///   T_m = T_0(omega_m) sin(delta) - T_d sin(4 N_r theta_m) - b_m omega_m  [N m]
  /// as a function of three independent arguments; the load angle is an argument of its own
  /// (delta = phi_cmd - N_r theta_m), so a caller keeps its precision by forming it from the
  /// difference theta_cmd - theta (load_angle()) rather than from two large electrical angles.
  ///
  /// \param[in]  delta       load angle [electrical rad].
  /// \param[in]  theta_m     shaft angle [rad] (the detent's phase; its zero is the electrical zero).
  /// \param[in]  omega_m     shaft speed [rad/s].
  /// \param[out] dT_ddelta   if not null, dT_m/ddelta = T_0 cos(delta) [N m/rad].
  /// \param[out] dT_dtheta_m if not null, dT_m/dtheta_m at fixed delta = -4 N_r T_d cos(4 N_r theta_m) [N
  /// m/rad]. \param[out] dT_domega_m if not null, dT_m/domega_m = T_0'(omega_m) sin(delta) - b_m [N m s/rad].
  /// \return T_m [N m].
  Scalar motor_torque(Scalar delta, Scalar theta_m, Scalar omega_m, Scalar *dT_ddelta = nullptr,
                      Scalar *dT_dtheta_m = nullptr, Scalar *dT_domega_m = nullptr) const {
    using std::cos;
    using std::sin;
    Scalar dt0 = Scalar(0);
    const Scalar t0 = amplitude(omega_m, dT_domega_m ? &dt0 : nullptr);
    const Scalar detent_angle = Scalar(4) * teeth_ * theta_m;
    const Scalar s = sin(delta);
    if (dT_ddelta) *dT_ddelta = t0 * cos(delta);
    if (dT_dtheta_m) *dT_dtheta_m = -Scalar(4) * teeth_ * t_d_ * cos(detent_angle);
    if (dT_domega_m) *dT_domega_m = dt0 * s - b_m_;
    return t0 * s - t_d_ * sin(detent_angle) - b_m_ * omega_m;
  }

  /// The wheel-axle torque of the motor (docs/model.md section 13), tau = N T_m with theta_m = N theta,
  /// omega_m = N thetadot and delta = N_r N (theta_cmd - theta):
  ///   tau = N [T_0(N thetadot) sin(N_r N (theta_cmd - theta)) - T_d sin(4 N_r N theta) - b_m N thetadot]
  /// The optional partial derivatives are the entries the DAE Jacobian gains (docs/model.md section
  /// 13, "Equations"); each costs nothing when its pointer is null:
  ///   dtau/dtheta     = -N^2 N_r [T_0 cos(delta) + 4 T_d cos(4 N_r N theta)]      [N m/rad]
  ///   dtau/dthetadot  = N^2 [T_0'(omega_m) sin(delta) - b_m]                     [N m s/rad]
  ///   dtau/dtheta_cmd = N^2 N_r T_0 cos(delta)                                   [N m/rad]
  /// Cost: the amplitude (one sqrt above the onset), one sin of delta and one of the detent angle;
  /// a cos of each when the angle derivatives are asked for.
  ///
  /// \param[in] theta_cmd commanded wheel angle [rad]; \param[in] theta wheel angle [rad];
  /// \param[in] thetadot wheel rate [rad/s].
  /// \param[out] dtau_dtheta     if not null, dtau/dtheta [N m/rad].
  /// \param[out] dtau_dthetadot  if not null, dtau/dthetadot [N m s/rad].
  /// \param[out] dtau_dtheta_cmd if not null, dtau/dtheta_cmd [N m/rad].
  /// \return tau [N m] on the wheel axle.
  Scalar wheel_torque(Scalar theta_cmd, Scalar theta, Scalar thetadot, Scalar *dtau_dtheta = nullptr,
                      Scalar *dtau_dthetadot = nullptr, Scalar *dtau_dtheta_cmd = nullptr) const {
    using std::cos;
    using std::sin;
    const Scalar delta = electrical_per_wheel_ * (theta_cmd - theta);
    const Scalar omega_m = gear_ * thetadot;
    const Scalar detent_angle = detent_per_wheel_ * theta;
    Scalar dt0 = Scalar(0);
    const Scalar t0 = amplitude(omega_m, dtau_dthetadot ? &dt0 : nullptr);
    const Scalar s = sin(delta);
    if (dtau_dtheta || dtau_dtheta_cmd) {
      const Scalar stiffness = gear_ * electrical_per_wheel_ * t0 * cos(delta); // N^2 N_r T_0 cos(delta)
      if (dtau_dtheta_cmd) *dtau_dtheta_cmd = stiffness;
      if (dtau_dtheta) *dtau_dtheta = -stiffness - gear_ * detent_per_wheel_ * t_d_ * cos(detent_angle);
    }
    if (dtau_dthetadot) *dtau_dthetadot = gear_ * gear_ * (dt0 * s - b_m_);
    return gear_ * (t0 * s - t_d_ * sin(detent_angle) - b_m_ * omega_m);
  }

  /// The torque amplitude at the wheel, N T_0(N thetadot) [N m] (the `torque_limit` column of
  /// docs/files.md `drive`).
  Scalar wheel_torque_limit(Scalar thetadot) const { return gear_ * amplitude(gear_ * thetadot); }

  // --- load angle and synchronism ------------------------------------------------------------
  /// Load angle delta = N_r N (theta_cmd - theta) [electrical rad], not wrapped (docs/model.md section 13).
  Scalar load_angle(Scalar theta_cmd, Scalar theta) const {
    return electrical_per_wheel_ * (theta_cmd - theta);
  }

  /// The largest count of lost_steps() [full steps]: 4 x 2e18, within the range of long long
  /// (9.22e18) with the factor 4 applied.
  static constexpr long long kMaxLostSteps = 8000000000000000000LL;

  /// Full steps lost at the load angle `delta` [electrical rad]: 4 round(delta / (2 pi)) (docs/model.md
  /// section 13), signed like delta (> 0 when the rotor is behind the command). One electrical
  /// period is 4 full steps. An odd multiple of pi, where the rotor sits on the unstable
  /// equilibrium between two stable positions, rounds away from zero (std::llround), the same
  /// for either sign: delta = pi counts 4, delta = -pi counts -4. From |delta| = 2 pi 2e18 on
  /// (and for +-inf) the count saturates at +-kMaxLostSteps (it used to be 0 there, and to wrap to
  /// the other sign from 2 pi 2.3e18 on). A NaN load angle has no count: std::domain_error where
  /// exceptions are on; with -fno-exceptions the result is 0 (test std::isnan first).
  static long long lost_steps(Scalar delta) {
    using std::abs;
    const Scalar periods = delta * Scalar(0.15915494309189533577); // delta / (2 pi)
    if (periods != periods) {
#if defined(__cpp_exceptions)
      throw std::domain_error("lost_steps: the load angle is NaN; a count of lost steps needs a number");
#else
      return 0;
#endif
    }
    if (!(abs(periods) < Scalar(2e18))) return periods > Scalar(0) ? kMaxLostSteps : -kMaxLostSteps;
    return 4 * std::llround(periods);
  }

  /// Torque margin 1 - |sin delta| [-] (docs/model.md section 13): 1 at delta = 0, 0 at the pull-out
  /// load angle pi/2.
  static Scalar torque_margin(Scalar delta) {
    using std::abs;
    using std::sin;
    return Scalar(1) - abs(sin(delta));
  }

  /// Can the motor give the wheel torque `tau` [N m] at the wheel rate `thetadot` [rad/s]? The
  /// torque margin 1 - |sin delta| at the load angle at which it would: T_m = tau / N must equal
  /// T_0 sin(delta) - b_m omega_m (the detent torque, which averages out over a step and is at
  /// most T_d, left out), so
  ///   margin = 1 - |tau / N + b_m omega_m| / T_0(omega_m),  omega_m = N thetadot.
  /// margin >= 0 means the motor can (a caller that wants a reserve, for the detent torque and the
  /// load angle's ringing, asks for margin >= its threshold); margin < 0 means it cannot and would
  /// lose steps. When tau and thetadot have the same sign (driving) margin >= 0 is exactly
  /// |tau| / N <= pullout_torque(omega_m); when braking the damping helps. -infinity where
  /// T_0 = 0 (|omega_m| >= V_s / K_m: the field has no amplitude left). One sqrt, two divisions.
  Scalar steady_torque_margin(Scalar tau, Scalar thetadot) const {
    using std::abs;
    const Scalar omega_m = gear_ * thetadot;
    const Scalar t0 = amplitude(omega_m);
    if (!(t0 > Scalar(0))) return -std::numeric_limits<Scalar>::infinity();
    return Scalar(1) - abs(tau / gear_ + b_m_ * omega_m) / t0;
  }

private:
  /// The shaft speed where T_0(w) = b_m w (docs/model.md section 13; the end of the pull-out curve).
  /// T_0 - b_m w falls strictly from T_0(0) > 0 (b_m > 0), so the zero is unique. Below the onset
  /// it is K_m I / b_m. Above, K_m I(w) = b_m w: with I = (b_m / K_m) w in the voltage equation,
  /// (N_r L (b_m/K_m) w^2)^2 + ((R b_m / K_m + K_m) w)^2 = V_s^2, a quadratic in z = w^2,
  ///   alpha z^2 + gamma z - V_s^2 = 0, alpha = (N_r L b_m / K_m)^2, gamma = (R b_m / K_m + K_m)^2,
  /// whose positive root 2 V_s^2 / (gamma + sqrt(gamma^2 + 4 alpha V_s^2)) has no cancellation.
  /// b_m = 0 gives V_s / K_m.
  Scalar find_pullout_zero() const {
    using std::sqrt;
    if (b_m_ * onset_ >= t_flat_) return t_flat_ / b_m_; // reached while the amplitude is flat
    const Scalar beta = b_m_ / k_m_;
    const Scalar a = nr_l_ * beta, g = prm_.phase_resistance * beta + k_m_;
    const Scalar alpha = a * a, gamma = g * g, v2 = v_ * v_;
    return sqrt(Scalar(2) * v2 / (gamma + sqrt(gamma * gamma + Scalar(4) * alpha * v2)));
  }

  StepperTpl<Scalar> prm_;
  Scalar gear_;                 ///< N [-]
  Scalar teeth_;                ///< N_r [-]
  Scalar k_m_;                  ///< K_m [N m/A]
  Scalar i_peak_;               ///< I [A]
  Scalar nr_l_;                 ///< N_r L [H]: reactance per unit shaft speed
  Scalar r_k_;                  ///< R K_m [ohm N m/A]
  Scalar r2v2_;                 ///< (R V_s)^2 [ohm^2 V^2]
  Scalar v_;                    ///< V_s [V]
  Scalar electrical_per_wheel_; ///< N_r N [electrical rad per wheel rad]
  Scalar detent_per_wheel_;     ///< 4 N_r N [detent rad per wheel rad]
  Scalar b_m_, t_d_;            ///< b_m [N m s/rad], T_d [N m]
  Scalar onset_ = Scalar(0);    ///< voltage-limit onset [rad/s] of shaft speed
  Scalar t_flat_ = Scalar(0);   ///< T_0 below the onset [N m]
  Scalar zero_speed_;           ///< V_s / K_m [rad/s]
  Scalar pullout_zero_;         ///< where T_0 = b_m w [rad/s]
};

using StepperMotor = StepperMotorTpl<double>; ///< StepperMotorTpl in double
using StepperMotorf = StepperMotorTpl<float>; ///< StepperMotorTpl in float

/// One row of the pull-out curve (docs/files.md `pullout`, in its column order).
template <typename Scalar>
struct PullOutRowTpl {
  Scalar full_steps_per_s; ///< shaft speed in full steps per second: omega_m / ((pi/2) / N_r) [1/s]
  Scalar motor_rev_per_s;  ///< omega_m / (2 pi) [rev/s]
  Scalar wheel_rate;       ///< omega_m / N [rad/s]
  Scalar robot_speed;      ///< r times the wheel rate [m/s]
  Scalar torque_motor;     ///< pull-out torque T_0(omega_m) - b_m omega_m [N m] at the shaft
  Scalar torque_wheel;     ///< N torque_motor [N m] at the wheel
};

/// The pull-out curve (docs/files.md `pullout`, docs/model.md section 13) row by row: calls
/// `f(const PullOutRowTpl<Scalar> &)` for `intervals + 1` shaft speeds from 0 to
/// pullout_zero_speed() (whose row has torque 0 exactly: that is where the curve ends).
///
/// The grid is uniform in speed on [0, onset] and on [onset, end], so the voltage-limit onset is
/// a row whenever it lies inside (0, end); the intervals are shared between the two pieces in
/// proportion to their lengths, at least one each. When the onset is 0 (R I >= V_s) or at or
/// beyond the end (a large b_m), the grid is one uniform piece.
/// \param[in] motor        the motor and its gearbox.
/// \param[in] wheel_radius r [m], for robot_speed.
/// \param[in] intervals    number of speed intervals, >= 2 (fewer: nothing is called).
/// \param[in] f            called with each row, in order of speed.
/// \return the number of rows, intervals + 1 (0 when intervals < 2).
template <typename Scalar, typename F>
int for_each_pullout_row(const StepperMotorTpl<Scalar> &motor, Scalar wheel_radius, int intervals, F &&f) {
  using std::floor;
  if (intervals < 2) return 0;
  const Scalar end = motor.pullout_zero_speed(), onset = motor.voltage_limit_onset();
  const bool split = onset > Scalar(0) && onset < end;
  int below = 0; // intervals on [0, onset]
  if (split) {
    below = int(floor(Scalar(intervals) * (onset / end) + Scalar(0.5)));
    below = below < 1 ? 1 : (below > intervals - 1 ? intervals - 1 : below);
  }
  const Scalar steps_per_rad = Scalar(2) * motor.rotor_teeth() * Scalar(0.31830988618379067154); // 2 N_r / pi
  const Scalar rev_per_rad = Scalar(0.15915494309189533577);                                     // 1 / (2 pi)
  const Scalar n = motor.gear_ratio();
  const Scalar lo = split ? onset : Scalar(0); // start of the upper piece
  for (int k = 0; k <= intervals; ++k) {
    Scalar w;
    if (k == intervals)
      w = end;
    else if (split && k <= below)
      w = k == below ? onset : onset * (Scalar(k) / Scalar(below));
    else
      w = lo + (end - lo) * (Scalar(k - below) / Scalar(intervals - below));
    PullOutRowTpl<Scalar> row;
    row.full_steps_per_s = w * steps_per_rad;
    row.motor_rev_per_s = w * rev_per_rad;
    row.wheel_rate = w / n;
    row.robot_speed = wheel_radius * row.wheel_rate;
    row.torque_motor = k == intervals ? Scalar(0) : motor.pullout_torque(w);
    row.torque_wheel = n * row.torque_motor;
    f(static_cast<const PullOutRowTpl<Scalar> &>(row));
  }
  return intervals + 1;
}

/// The pull-out curve into a caller's array (see for_each_pullout_row()): `capacity` rows, i.e.
/// capacity - 1 intervals.
/// \return the number of rows written: `capacity`, or 0 when capacity < 3.
template <typename Scalar>
int pullout_curve(const StepperMotorTpl<Scalar> &motor, Scalar wheel_radius, PullOutRowTpl<Scalar> *rows,
                  int capacity) {
  int i = 0;
  return for_each_pullout_row(motor, wheel_radius, capacity - 1,
                              [&](const PullOutRowTpl<Scalar> &row) { rows[i++] = row; });
}

} // namespace ricimaf
