/// \file electrical_report.hpp
/// \brief What a run with the phase currents as states adds to its table and its report (docs/model.md
///        section 15, docs/files.md "Electrical drives"): the 8 electrical columns, and per motor
///        the largest current amplitude, the supply energy, the copper loss and the electrical
///        energy balance error. Part of `ricimaf::run`.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "ricimaf/electrical_drive.hpp"
#include "ricimaf/run/recorder.hpp"
#include "ricimaf/run/summary.hpp"

namespace ricimaf {
namespace run {

/// Appends current_a_r, current_b_r, current_a_l, current_b_l [A] and voltage_a_r, voltage_b_r,
/// voltage_a_l, voltage_b_l [V] (docs/files.md "Electrical drives"): the states of the row and the
/// voltages the driver applies at the row (its table angle at the row's time). `drive` must
/// outlive the recorder (the simulator's own input).
template <typename Drive>
Recorder &add_electrical_columns(Recorder &rec, const Drive &drive) {
  const char *name[4] = {"a_r", "b_r", "a_l", "b_l"};
  for (int k = 0; k < 4; ++k)
    rec.add(std::string("current_") + name[k], "A", [k](const TrajectoryRow &r) { return double(r.z[k]); });
  for (int k = 0; k < 4; ++k)
    rec.add(std::string("voltage_") + name[k], "V", [&drive, k](const TrajectoryRow &r) {
      const typename Drive::Z z = r.z.template head<Drive::kStates>();
      const PhasePairTpl<double> v = drive.voltages(r.t, k / 2, z);
      return k % 2 == 0 ? v.a : v.b;
    });
  return rec;
}

/// The torque limit N K_m |i| [N m] at the wheel of both motors in a row (the `torque_limit`
/// columns with the currents as states, docs/model.md section 15).
template <typename Drive>
Vector2<double> current_torque_limit(const Drive &drive, const TrajectoryRow &r) {
  const double k = drive.electrics().gear_ratio() * drive.electrics().torque_constant();
  return {k * std::hypot(double(r.z[0]), double(r.z[1])), k * std::hypot(double(r.z[2]), double(r.z[3]))};
}

/// One motor's electrical figures over a run (docs/model.md section 15).
struct ElectricalMotorReport {
  const char *name = "";         ///< "right" or "left"
  double max_current = 0.0;      ///< largest |i| = sqrt(i_A^2 + i_B^2) over the rows [A]
  double max_current_time = 0.0; ///< [s]
  double supply_energy = 0.0;    ///< integral of v.i [J] (negative: the motor fed the supply)
  double copper_loss = 0.0;      ///< integral of R |i|^2 [J]
  double work = 0.0;             ///< integral of T_em omega_m [J], the electromagnetic work on the rotor
  double magnetic_change = 0.0;  ///< L (|i(T)|^2 - |i(0)|^2) / 2 [J]
  /// supply - copper - magnetic change - work [J]: 0 exactly for the equations, so what is left
  /// is the integration error of the currents against the quadratures.
  double balance_error = 0.0;
};

/// Both motors (right, left).
struct ElectricalReport {
  std::array<ElectricalMotorReport, 2> motors; ///< right, left
};

/// The electrical part of the one-line summary.
inline std::string electrical_report_text(const ElectricalReport &e) {
  const auto num = summary_number;
  std::string out = "; electrical:";
  for (std::size_t i = 0; i < 2; ++i) {
    const ElectricalMotorReport &m = e.motors[i];
    out += std::string(i ? "," : "") + " " + m.name + " motor max current " + num(m.max_current) + " A at " +
           num(m.max_current_time) + " s, supply energy " + num(m.supply_energy) + " J, copper loss " +
           num(m.copper_loss) + " J, work " + num(m.work) + " J, balance error " + num(m.balance_error) +
           " J";
  }
  return out;
}

/// Builds the ElectricalReport from the rows (a run_rows() observer): the largest amplitude over
/// the rows, the energies from the quadrature states of the last row.
template <typename Drive>
class ElectricalMonitor {
public:
  /// Follows the rows of a run of `drive` (its electrics' inductance for the energy balance).
  explicit ElectricalMonitor(const Drive &drive) : l_(drive.electrics().inductance()) {
    report_.motors[0].name = "right";
    report_.motors[1].name = "left";
  }
  /// Adds a row.
  void add(const TrajectoryRow &r) {
    namespace es = electrical_state;
    for (int m = 0; m < 2; ++m) {
      ElectricalMotorReport &e = report_.motors[std::size_t(m)];
      const double i2 = double(r.z[2 * m]) * r.z[2 * m] + double(r.z[2 * m + 1]) * r.z[2 * m + 1];
      if (first_) i0sq_[m] = i2;
      const double amp = std::sqrt(i2);
      if (first_ || amp > e.max_current) {
        e.max_current = amp;
        e.max_current_time = r.t;
      }
      e.supply_energy = r.z[es::SUPPLY_R + m];
      e.copper_loss = r.z[es::COPPER_R + m];
      e.work = r.z[es::WORK_R + m];
      e.magnetic_change = 0.5 * l_ * (i2 - i0sq_[m]);
      e.balance_error = e.supply_energy - e.copper_loss - e.magnetic_change - e.work;
    }
    first_ = false;
  }
  /// The figures up to the last row.
  const ElectricalReport &result() const { return report_; }

private:
  double l_;
  bool first_ = true;
  double i0sq_[2] = {0.0, 0.0};
  ElectricalReport report_;
};

} // namespace run
} // namespace ricimaf
