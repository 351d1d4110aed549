/// \file closed_loop.hpp
/// \brief The closed loop of docs/model.md section 14 as a wheel-torque input (input.hpp): a
///        discrete-time tracking controller at its period T, sampling the robot at t_k = t0 + k T
///        (every sample an event of the integration) and holding its output until t_{k+1} (zero-
///        order hold), with either drive: the stepper motors at a commanded step rate, or the
///        wheel torques of a computed-torque inner loop. Either integrator (the core's
///        ReducedSimulatorTpl, ida::Simulator) runs it.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
///
/// Per sample, in this order: the sensors are read (the odometry from the wheel angles, or from
/// the commanded angles for a stepper robot without encoders, or the true pose; the caster from
/// the odometry twist, or the true sigma), the controller computes the wheel-rate command from
/// the reference and the pose estimate (controller.hpp), and the drive takes it: a stepper drive
/// as the step rate of the coming period, a torque drive through the computed torque of the
/// controller's own model. There is no computation delay: the command acts from t_k on.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "ricimaf/component.hpp"
#include "ricimaf/input.hpp"
#include "ricimaf/stepper_drive.hpp"
#include "ricimaf/tracking/controller.hpp"
#include "ricimaf/tracking/sensing.hpp"

namespace ricimaf {
namespace tracking {

/// Where the pose estimate comes from (docs/model.md section 14, "Sensing").
enum class PoseSensing : int {
  Odometry = 0, ///< exact-arc odometry of the wheel encoders (the true wheel angles, quantised)
  Steps = 1,    ///< the same odometry on the commanded wheel angles (stepper drive only): wrong once
                ///< a motor has lost steps
  True = 2,     ///< the robot's true pose (and true wheel rates)
};

/// Where the caster angle estimate comes from.
enum class CasterSensing : int {
  Tracked = 0, ///< CasterTrackerTpl on the odometry twist
  True = 1,    ///< the robot's true sigma
};

/// Sensor settings.
template <typename Scalar>
struct SensingSettingsTpl {
  PoseSensing pose = PoseSensing::Odometry;      ///< where the pose estimate comes from
  CasterSensing caster = CasterSensing::Tracked; ///< where the caster angle estimate comes from
  /// Resolution of the wheel-angle readings the odometry and the caster tracking use: counts per
  /// motor revolution of the encoders (pose Odometry), of the step generator's microsteps (pose
  /// Steps); 0: exact angles.
  std::int32_t counts_per_rev = 4096;
};

/// What the controller believes at a sample.
template <typename Scalar>
struct EstimateTpl {
  PoseTpl<Scalar> pose;                          ///< pose estimate [m, rad] (psi in [-pi, pi] from odometry)
  Scalar sigma = Scalar(0);                      ///< caster angle estimate [rad]
  Vector2<Scalar> eta = Vector2<Scalar>::Zero(); ///< wheel-rate estimate [rad/s]
};

/// Totals over the periods of a run (docs/model.md section 14, "Reported per run").
template <typename Scalar>
struct LoopTotalsTpl {
  long periods = 0;               ///< samples taken after the first, i.e. periods completed
  long limited_periods = 0;       ///< periods whose command had a limit active (either)
  long rate_limited = 0;          ///< periods with the wheel-rate limit active
  long accel_limited = 0;         ///< periods with the acceleration limit active
  Scalar torque_sq = Scalar(0);   ///< integral of tau^T tau over the periods completed [N^2 m^2 s]
  Scalar last_sample = Scalar(0); ///< time of the last sample [s]
  /// The commands of the periods counted: the first sample's command too (it acts over the
  /// first period), so limited_periods / commands is the fraction of periods with a limit active.
  long commands = 0;
};

/// The stepper drive of the closed loop (docs/model.md sections 13 and 14): the controller's
/// wheel-rate command is the motors' step rate. The commanded wheel angles theta_cmd(t) are the
/// exact integral of the step rate, kept here. Within a period the step rate is
///   - with the acceleration limited (ramp): linear from the previous command at t_k to the new one
///     at t_k + T (the acceleration limit keeps that slope within alpha_max), then held, so
///     theta_cmd is piecewise quadratic and the step rate continuous;
///   - without: the new command from t_k on, held (theta_cmd piecewise linear).
/// The torques are those of StepperPairTpl at theta_cmd(t), with its Jacobian and its switching
/// functions (the kinks of T_0 in the shaft speed).
template <typename Scalar>
class StepRateDriveTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = true;
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = StepperPairTpl<Scalar>::kSwitches;
  static constexpr bool kSteps = true; ///< theta_cmd exists (PoseSensing::Steps is possible)
  /// theta_cmd(t) is a polynomial in t - t_k that would hold for t < t_k too, but IDA gains
  /// nothing from rebuilding its history at the samples (input.hpp): its steps are set by the
  /// drive's own dynamics, not by the kink of the step rate (the 20 s lemniscate at the default
  /// tolerances: 18.8 steps a period rebuilt, 17.5 stepping on), so the torque being continuous
  /// there (kContinuousAtEvents), IDA steps on.
  static constexpr bool kExtendsBackwards = false;

  /// \param motors the two motors (docs/model.md section 13).
  /// \param ramp true: the step rate ramps over each period (see the class comment).
  StepRateDriveTpl(const StepperPairTpl<Scalar> &motors, bool ramp) : motors_(motors), ramp_(ramp) {}

  /// The two motors (docs/model.md section 13).
  const StepperPairTpl<Scalar> &motors() const { return motors_; }
  /// Whether the step rate ramps over each period.
  bool ramp() const { return ramp_; }

  /// At the first sample t0: the rotors sit at the commanded angles theta0 [rad] (load angle 0)
  /// and the step rate is the wheel rates eta0 [rad/s] (docs/model.md section 13).
  void start(Scalar t0, const Vector2<Scalar> &theta0, const Vector2<Scalar> &eta0) {
    t_k_ = t0;
    theta_k_ = theta0;
    from_ = to_ = eta0;
  }
  /// A new period from t [s] towards the step rate eta [rad/s]; the torque drive's arguments are
  /// not used.
  template <typename Model, typename Estimate>
  void command(Scalar t, const Vector2<Scalar> &eta, Scalar period, const Vector2<Scalar> &, const Model &,
               const Estimate &) {
    theta_k_ = theta_cmd(t);
    from_ = rate_at(t);
    to_ = eta;
    t_k_ = t;
    period_ = period;
  }

  /// The commanded wheel angles theta_cmd(t) [rad], t >= the last command's time.
  Vector2<Scalar> theta_cmd(Scalar t) const {
    const Scalar tau = t - t_k_;
    if (!ramp_) return theta_k_ + tau * to_;
    if (tau <= period_) return theta_k_ + tau * from_ + (tau * tau / (Scalar(2) * period_)) * (to_ - from_);
    return theta_k_ + (Scalar(0.5) * period_) * (from_ + to_) + (tau - period_) * to_;
  }
  /// The step rate as wheel rates eta_cmd(t) [rad/s].
  Vector2<Scalar> eta_cmd(Scalar t) const { return rate_at(t); }
  /// Its rate of change [rad/s^2] at t: the ramp's slope within the ramp, else 0.
  Vector2<Scalar> accel_cmd(Scalar t) const {
    if (!ramp_ || t - t_k_ >= period_) return Vector2<Scalar>::Zero();
    return (to_ - from_) / period_;
  }
  /// Where theta_cmd changes its polynomial after t [s]: the end of the ramp, or +infinity.
  Scalar next_kink(Scalar t) const {
    return ramp_ && t < t_k_ + period_ ? t_k_ + period_ : std::numeric_limits<Scalar>::infinity();
  }

  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  Vector2<Scalar> torque(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
                         InputJacobianTpl<Scalar> *J = nullptr) const {
    return motors_.torque(theta_cmd(t), q, v, J);
  }
  /// The switching functions g_i, whose sign changes mark kinks of tau in the state (the Input concept,
  /// input.hpp).
  void switching(const Vector7<Scalar> &v, Scalar *g) const { motors_.switching(v, g); }

private:
  Vector2<Scalar> rate_at(Scalar t) const {
    const Scalar tau = t - t_k_;
    if (!ramp_ || tau >= period_) return to_;
    return from_ + (tau / period_) * (to_ - from_);
  }

  StepperPairTpl<Scalar> motors_;
  bool ramp_;
  Scalar t_k_ = Scalar(0), period_ = Scalar(1);
  Vector2<Scalar> theta_k_ = Vector2<Scalar>::Zero(), from_ = Vector2<Scalar>::Zero(),
                  to_ = Vector2<Scalar>::Zero();
};
using StepRateDrive = StepRateDriveTpl<double>; ///< StepRateDriveTpl in double

/// The torque drive of the closed loop (docs/model.md section 14): the wheel torques of the computed-
/// torque inner loop (computed_torque()) with the controller's model, at the same period, held
/// over it (zero-order hold). Its torques depend on t only between samples: no Jacobian, no
/// switching functions.
template <typename Scalar>
class ComputedTorqueDriveTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = false;
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = 0;
  /// Whether the drive has commanded wheel angles theta_cmd (PoseSensing::Steps possible).
  static constexpr bool kSteps = false;
  static constexpr bool kExtendsBackwards = true; ///< the held torque, whatever t (input.hpp)

  /// \param kv the inner loop's gain k_v [1/s], > 0.
  explicit ComputedTorqueDriveTpl(Scalar kv) : kv_(kv) {}
  /// The inner loop's gain k_v [1/s].
  Scalar kv() const { return kv_; }

  /// Starts with the wheel rates eta0 [rad/s] as the command in force.
  void start(Scalar, const Vector2<Scalar> &, const Vector2<Scalar> &eta0) { eta_ = eta0; }
  /// A new period: tau = computed_torque(model, sigma_hat, eta_hat, eta, etadot_ff, k_v).
  template <typename Model, typename Estimate>
  void command(Scalar, const Vector2<Scalar> &eta, Scalar, const Vector2<Scalar> &etadot_ff,
               const Model &model, const Estimate &estimate) {
    eta_ = eta;
    tau_ = computed_torque(model, estimate.sigma, estimate.eta, eta, etadot_ff, kv_);
  }
  /// The wheel-rate command in force [rad/s].
  Vector2<Scalar> eta_cmd(Scalar) const { return eta_; }
  /// The torques held [N m].
  const Vector2<Scalar> &held_torque() const { return tau_; }

  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  Vector2<Scalar> torque(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &,
                         InputJacobianTpl<Scalar> *J = nullptr) const {
    if (J) J->setZero();
    return tau_;
  }
  /// No switching functions (the Input concept, input.hpp).
  void switching(const Vector7<Scalar> &, Scalar *) const {}

private:
  Scalar kv_;
  Vector2<Scalar> eta_ = Vector2<Scalar>::Zero(), tau_ = Vector2<Scalar>::Zero();
};
using ComputedTorqueDrive = ComputedTorqueDriveTpl<double>; ///< ComputedTorqueDriveTpl in double

/// A controller outside the simulator in the loop (processor in the loop: the firmware on an
/// emulated board, `ricimaf-sim track --pil`, docs/firmware.md). At each control sample k (t = t0 +
/// k T) `command` is given the true wheel angles (what the encoders see; it quantizes them as its
/// encoders do) and returns the wheel-rate command eta [rad/s] of the coming period, which replaces
/// the simulator's own controller's (that one still runs, for the tracking columns' errors and the
/// limit counts). A function pointer and its context: no heap; a caller built with exceptions may
/// throw from it (the link broke), which ends the run as its other errors do.
template <typename Scalar>
struct ExternalControllerTpl {
  /// The command for the period that starts at sample k, time t [s], from the wheel angles [rad];
  /// writes eta [rad/s] (it holds the simulator's own controller's command on entry).
  void (*command)(void *context, long long k, Scalar t, const Vector2<Scalar> &wheel_angles,
                  Vector2<Scalar> &eta) = nullptr;
  void *context = nullptr; ///< passed to `command` as it is
  /// Whether there is one.
  explicit operator bool() const { return command != nullptr; }
};

/// The closed loop as an input of input.hpp (docs/model.md section 14): events at t_k = t0 + k T; at
/// each the sensors, the controller and the drive as in the file comment; the torques those of
/// the drive. The first sample (at t0, from the integrator's constructor) starts everything from
/// the robot's initial state: the estimates start at the true initial pose, caster angle and
/// wheel rates (a surveyed start), the stepper rotors at their commanded angles.
///
/// The controller uses its own model (`controller_model`: the odometry's r and l, the caster
/// tracking's geometry, the computed torque's dynamics), which may differ from the robot's.
/// \tparam Drive StepRateDriveTpl<Scalar> or ComputedTorqueDriveTpl<Scalar>.
template <typename Scalar, typename Drive>
class ClosedLoopTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = Drive::kStateDependent;
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = Drive::kSwitches;
  /// A stepper drive's torque is continuous across a sample (theta_cmd is), a torque drive's
  /// jumps (input.hpp): the integrators restart at each sample only for the latter.
  /// A drive with states of its own (the phase currents, docs/model.md section 15) says whether its
  /// states' rates are continuous at the events too (its kContinuousAtEvents).
  static constexpr bool kContinuousAtEvents =
      Drive::kSteps && (input_states<Drive>::value == 0 || input_continuous_at_events<Drive>::value);
  /// The drive's continuous states (component.hpp), forwarded: 0 for the section 13 drives.
  static constexpr int kStates = input_states<Drive>::value;
  using Z = ComponentStateTpl<Scalar, kStates>; ///< its continuous states: the drive's (component.hpp)
  /// A torque drive's held torque extends to before the sample (input.hpp): IDA keeps its order
  /// across a sample by rebuilding its history for the new torque.
  static constexpr bool kExtendsBackwards = Drive::kExtendsBackwards;
  /// Whether the drive is the stepper drive (commanded wheel angles exist).
  static constexpr bool kStepperDrive = Drive::kSteps;
  using DriveType = Drive; ///< the drive the loop commands

  /// \param controller_model the controller's model of the robot (may differ from the simulated one).
  /// \param reference what to track (a samples reference's rows must outlive the loop).
  /// \param sensing where the estimates come from.
  /// \param drive the drive that takes the commands.
  /// \param controller the controller's settings (outer loop, gains, period T, limits).
  /// \param t0 the time of the first sample [s] (the integrator's start).
  /// PoseSensing::Steps with a drive without commanded angles falls back to Odometry (the
  /// loaders refuse that combination before it gets here).
  ClosedLoopTpl(const ModelTpl<Scalar> &controller_model, const ReferenceTpl<Scalar> &reference,
                const ControllerSettingsTpl<Scalar> &controller, const SensingSettingsTpl<Scalar> &sensing,
                const Drive &drive, Scalar t0 = Scalar(0))
      : model_(controller_model), reference_(reference), controller_(controller_model, controller),
        sensing_(sensing), odometry_(controller_model, sensing.counts_per_rev), caster_(controller.period),
        drive_(drive), t0_(t0) {
    if (!Drive::kSteps && sensing_.pose == PoseSensing::Steps) sensing_.pose = PoseSensing::Odometry;
  }

  // --- the input interface (input.hpp) -------------------------------------------------------
  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  Vector2<Scalar> torque(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
                         InputJacobianTpl<Scalar> *J = nullptr) const {
    return drive_.torque(t, q, v, J);
  }
  // --- with the drive's states (component.hpp; kStates > 0) -----------------------------------
  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  template <int NZ = kStates, typename std::enable_if<(NZ > 0), int>::type = 0>
  Vector2<Scalar> torque(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
                         InputJacobianTpl<Scalar> *J = nullptr,
                         Eigen::Matrix<Scalar, 2, NZ> *Jz = nullptr) const {
    return drive_.torque(t, q, v, z, J, Jz);
  }
  /// dz/dt of its states in their units per second, with the Jacobians when asked (the component concept,
  /// component.hpp).
  template <int NZ = kStates, typename std::enable_if<(NZ > 0), int>::type = 0>
  Z state_rate(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
               Eigen::Matrix<Scalar, NZ, 14> *Jqv = nullptr,
               Eigen::Matrix<Scalar, NZ, NZ> *Jz = nullptr) const {
    return drive_.state_rate(t, q, v, z, Jqv, Jz);
  }
  /// The states z at the start time (the component concept, component.hpp).
  template <int NZ = kStates, typename std::enable_if<(NZ > 0), int>::type = 0>
  Z initial_state() const {
    return drive_.initial_state();
  }
  /// An event with the drive's states: a control sample as sample(t, q, v) (the torques with z),
  /// and at every event the drive's own bookkeeping up to the next event (its table levels).
  template <int NZ = kStates, typename std::enable_if<(NZ > 0), int>::type = 0>
  void sample(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z) {
    sample_at(t, q, v, [&] { return drive_.torque(t, q, v, z); });
    drive_.on_event(t, next_event(t));
  }
  /// The switching functions g_i, whose sign changes mark kinks of tau in the state (the Input concept,
  /// input.hpp).
  template <int NZ = kStates, typename std::enable_if<(NZ > 0), int>::type = 0>
  void switching(Scalar t, const Vector7<Scalar> &, const Vector7<Scalar> &, const Z &z, Scalar *g) const {
    drive_.switching(t, z, g);
  }
  /// The drive, to set it up before the run starts (a stateful drive's start angles).
  Drive &drive_to_set_up() { return drive_; }

  /// The first event after t: the next sample time t0 + k T > t, or the drive's own event
  /// before it (kStates > 0).
  Scalar next_event(Scalar t) const {
    const Scalar ts = next_sample(t);
    if constexpr (kStates > 0)
      return drive_.next_event(t, ts);
    else
      return ts;
  }
  /// The first sample time t0 + k T > t.
  Scalar next_sample(Scalar t) const {
    using std::floor;
    const Scalar T = controller_.settings().period;
    long long k = static_cast<long long>(floor((t - t0_) / T)) + 1;
    if (k < 1) k = 1;
    while (k > 1 && sample_time(k - 1) > t)
      --k;
    while (sample_time(k) <= t)
      ++k;
    return sample_time(k);
  }
  /// A sample at t = t0 + k T (the integrators call it at t0 and at each event time); a second
  /// call for the same k does nothing.
  void sample(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v) {
    sample_at(t, q, v, [&] { return drive_.torque(t, q, v); });
  }
  /// The switching functions g_i, whose sign changes mark kinks of tau in the state (the Input concept,
  /// input.hpp).
  void switching(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &v, Scalar *g) const {
    drive_.switching(v, g);
  }

  // --- what a command reports ----------------------------------------------------------------

  /// The controller's model.
  const ModelTpl<Scalar> &controller_model() const { return model_; }
  /// The reference tracked.
  const ReferenceTpl<Scalar> &reference() const { return reference_; }
  /// The controller's settings.
  const ControllerSettingsTpl<Scalar> &controller_settings() const { return controller_.settings(); }
  /// The sensing settings.
  const SensingSettingsTpl<Scalar> &sensing() const { return sensing_; }
  /// The drive.
  const Drive &drive() const { return drive_; }
  /// The last sample's estimates and command (in force until the next sample).
  const EstimateTpl<Scalar> &estimate() const { return estimate_; }
  /// The command of the last sample.
  const TrackingCommandTpl<Scalar> &command() const { return command_; }
  /// Puts an external controller in the loop (ExternalControllerTpl); an empty one takes it out.
  void set_external_controller(const ExternalControllerTpl<Scalar> &external) { external_ = external; }
  /// The wheel-rate command in force at t [rad/s] (t within the current period): a stepper's
  /// step rate (ramping within the period when the acceleration is limited), a torque drive's eta_c.
  Vector2<Scalar> eta_cmd(Scalar t) const { return drive_.eta_cmd(t); }
  /// The totals over the periods so far.
  const LoopTotalsTpl<Scalar> &totals() const { return totals_; }

private:
  /// A control sample at t = t0 + k T (the integrators call sample() at t0 and at each event
  /// time; an event that is not a sample time, a drive's own, and a second call for the same k do
  /// nothing here). `torque_now()` gives the drive's torque at (t, q, v) (with its states).
  template <typename TorqueNow>
  void sample_at(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, TorqueNow &&torque_now) {
    using std::abs;
    using std::floor;
    const Scalar T = controller_.settings().period;
    const long long k = static_cast<long long>(floor((t - t0_) / T + Scalar(0.5)));
    if (started_ && k <= k_) return;
    if (started_ && abs(t - sample_time(k)) > Scalar(1e-6) * T) return; // a drive's event between samples
    const Vector2<Scalar> wheels(q[coord::THETA_R], q[coord::THETA_L]);
    const Vector2<Scalar> rates(v[coord::THETA_R], v[coord::THETA_L]);
    const PoseTpl<Scalar> truth{Scalar(q[coord::X]), Scalar(q[coord::Y]), Scalar(q[coord::PSI])};
    const bool first = !started_;
    Vector2<Scalar> tau_end = Vector2<Scalar>::Zero(); // the torque at the end of the period just ended [N m]
    if (first) {
      started_ = true;
      drive_.start(t, wheels, rates);
      const Vector2<Scalar> reading = sensing_.pose == PoseSensing::Steps ? drive_theta(t) : wheels;
      odometry_.reset(truth, reading[0], reading[1]);
      caster_.reset(Scalar(q[coord::SIGMA]));
      estimate_.pose = truth;
      estimate_.sigma = Scalar(q[coord::SIGMA]);
      estimate_.eta = rates;
      controller_ = TrackingControllerTpl<Scalar>(model_, controller_.settings(), rates);
    } else {
      // the period [t_prev, t] just ended: its torque integral, then the sensors
      const Scalar dt = t - last_t_;
      tau_end = torque_now();
      totals_.torque_sq += Scalar(0.5) * dt * (torque_before_.squaredNorm() + tau_end.squaredNorm());
      ++totals_.periods;
      const Vector2<Scalar> reading = sensing_.pose == PoseSensing::Steps ? drive_theta(t) : wheels;
      const Vector2<Scalar> delta = odometry_.update_angles(reading[0], reading[1]);
      const Vector2<Scalar> mean_rate = delta / dt;
      if (sensing_.caster == CasterSensing::Tracked)
        caster_.update(model_, twist_from_wheel_rates(model_, mean_rate));
      if (sensing_.pose == PoseSensing::True) {
        estimate_.pose = truth;
        estimate_.eta = rates;
      } else {
        estimate_.pose = odometry_.pose();
        estimate_.eta = mean_rate;
      }
      estimate_.sigma = sensing_.caster == CasterSensing::True ? Scalar(q[coord::SIGMA]) : caster_.angle();
    }
    k_ = k;
    last_t_ = t;
    command_ = controller_.update(reference_, t, estimate_.pose);
    if (external_) { // processor in the loop: its command, no feed-forward (a stepper drive has none)
      Vector2<Scalar> eta = command_.rates.eta;
      external_.command(external_.context, k, t, wheels, eta);
      command_.rates.eta = eta;
      command_.etadot_ff.setZero();
    }
    drive_.command(t, command_.rates.eta, T, command_.etadot_ff, model_, estimate_);
    // the torque at the start of the coming period: a stepper's is continuous across the sample
    // (theta_cmd is), so the one just evaluated; a torque drive's jumps to its new value
    if (Drive::kSteps && !first)
      torque_before_ = tau_end;
    else
      torque_before_ = torque_now();
    ++totals_.commands;
    if (command_.rates.active()) ++totals_.limited_periods;
    if (command_.rates.rate_scale < Scalar(1)) ++totals_.rate_limited;
    if (command_.rates.accel_scale < Scalar(1)) ++totals_.accel_limited;
    totals_.last_sample = t;
  }

  Scalar sample_time(long long k) const { return t0_ + Scalar(k) * controller_.settings().period; }
  Vector2<Scalar> drive_theta(Scalar t) const {
    if constexpr (Drive::kSteps)
      return drive_.theta_cmd(t);
    else
      return Vector2<Scalar>::Zero();
  }

  ModelTpl<Scalar> model_;
  ReferenceTpl<Scalar> reference_;
  TrackingControllerTpl<Scalar> controller_;
  SensingSettingsTpl<Scalar> sensing_;
  WheelOdometryTpl<Scalar> odometry_;
  CasterTrackerTpl<Scalar> caster_;
  Drive drive_;
  Scalar t0_;
  bool started_ = false;
  long long k_ = 0;
  Scalar last_t_ = Scalar(0);
  EstimateTpl<Scalar> estimate_;
  TrackingCommandTpl<Scalar> command_;
  ExternalControllerTpl<Scalar> external_;
  Vector2<Scalar> torque_before_ = Vector2<Scalar>::Zero(); ///< at the start of the current period [N m]
  LoopTotalsTpl<Scalar> totals_;
};

/// The closed loop with the stepper drive / the torque drive.
template <typename Scalar>
using StepperLoopTpl = ClosedLoopTpl<Scalar, StepRateDriveTpl<Scalar>>;
template <typename Scalar>
/// The closed loop with computed-torque drives (docs/model.md section 14).
using TorqueLoopTpl = ClosedLoopTpl<Scalar, ComputedTorqueDriveTpl<Scalar>>;
using StepperLoop = StepperLoopTpl<double>; ///< StepperLoopTpl in double
using TorqueLoop = TorqueLoopTpl<double>;   ///< TorqueLoopTpl in double

} // namespace tracking
} // namespace ricimaf
