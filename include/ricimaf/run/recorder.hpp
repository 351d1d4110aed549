/// \file recorder.hpp
/// \brief The columns of a trajectory table: a list of named columns (name, unit, getter) that a
///        command or a binding composes, and the column sets of docs/files.md. Part of
///        `ricimaf::run`.
///
/// A getter reads one number from the physics of one instant (a TrajectoryRow, trajectory.hpp);
/// a getter that needs more (a stepper's load angle, a tracking error) captures what it reads
/// from (the simulator's input, say). The CSV writer, the end-of-run tables of a binding and the
/// tests all take their columns from a Recorder, so a column is defined once.
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/trajectory.hpp"

namespace ricimaf {
namespace run {

/// The name and unit of a column (what a sink needs to know of a table's columns).
struct ColumnInfo {
  std::string name; ///< header name (docs/files.md), e.g. "lambda_r"
  std::string unit; ///< SI unit, e.g. "N", "rad/s", "N m", "1" for a pure number
};

/// One column of a trajectory table.
struct Column {
  std::string name; ///< header name (docs/files.md), e.g. "lambda_r"
  std::string unit; ///< SI unit, e.g. "N", "rad/s", "N m", "1" for a pure number
  std::function<double(const TrajectoryRow &)> value; ///< the value at one output row
};

/// An ordered list of columns with unique names.
class Recorder {
public:
  /// Appends a column. \throws std::invalid_argument when the name is already taken.
  Recorder &add(Column column) {
    if (index(column.name) >= 0)
      throw std::invalid_argument("ricimaf::run: column '" + column.name + "' twice");
    columns_.push_back(std::move(column));
    return *this;
  }
  /// Appends the column `name` [unit] with getter `value`.
  template <typename F>
  Recorder &add(std::string name, std::string unit, F &&value) {
    return add(Column{std::move(name), std::move(unit), std::function<double(const TrajectoryRow &)>(value)});
  }

  /// How many columns there are.
  std::size_t size() const { return columns_.size(); }
  /// The column k.
  const Column &operator[](std::size_t k) const { return columns_[k]; }
  /// The columns, in order.
  const std::vector<Column> &columns() const { return columns_; }
  /// Position of the column `name`, or -1.
  int index(const std::string &name) const {
    for (std::size_t k = 0; k < columns_.size(); ++k)
      if (columns_[k].name == name) return int(k);
    return -1;
  }
  /// The names and units of the columns, in order.
  std::vector<ColumnInfo> info() const {
    std::vector<ColumnInfo> out;
    for (const Column &c : columns_)
      out.push_back({c.name, c.unit});
    return out;
  }
  /// The header line: the names, comma-separated (no line end).
  std::string header() const {
    std::string h;
    for (const Column &c : columns_)
      h += (h.empty() ? "" : ",") + c.name;
    return h;
  }
  /// Writes the size() values of `row` into out[0 .. size()).
  void record(const TrajectoryRow &row, double *out) const {
    for (std::size_t k = 0; k < columns_.size(); ++k)
      out[k] = columns_[k].value(row);
  }

private:
  std::vector<Column> columns_;
};

/// Appends the 23 fixed columns of docs/files.md ("Trajectory CSV"), in their order; the names and
/// units of the coordinates, rates, torques and multipliers are the robot's layout (layout.hpp).
inline Recorder &add_trajectory_columns(Recorder &rec) {
  rec.add("t", "s", [](const TrajectoryRow &r) { return r.t; });
  for (int i = 0; i < NQ; ++i)
    rec.add(layout::coordinates[i].name, layout::coordinates[i].unit,
            [i](const TrajectoryRow &r) { return r.q[i]; });
  for (int k = 0; k < layout::NRATE; ++k)
    rec.add(layout::rates[k].name, layout::rates[k].unit,
            [i = layout::first_rate + k](const TrajectoryRow &r) { return r.qdot[i]; });
  rec.add("v", "m/s", [](const TrajectoryRow &r) { return r.u; });
  rec.add("omega", "rad/s", [](const TrajectoryRow &r) { return r.omega; });
  for (int w = 0; w < NU; ++w)
    rec.add(layout::torques[w].name, layout::torques[w].unit,
            [w](const TrajectoryRow &r) { return r.tau[w]; });
  for (int i = 0; i < NC; ++i)
    rec.add(layout::multipliers[i].name, layout::multipliers[i].unit,
            [i](const TrajectoryRow &r) { return r.lambda[i]; });
  rec.add("kinetic_energy", "J", [](const TrajectoryRow &r) { return r.kinetic_energy; });
  rec.add("constraint_residual", "m/s", [](const TrajectoryRow &r) { return r.constraint_residual; });
  return rec;
}

/// Appends the 6 load columns of docs/files.md ("Load columns"): normal loads [N] and grips [1] of
/// the contacts of layout.hpp, in contact:: order.
inline Recorder &add_load_columns(Recorder &rec) {
  using Member = double ContactLoads::*;
  static const Member normal[NCONTACT] = {&ContactLoads::normal_r, &ContactLoads::normal_l,
                                          &ContactLoads::normal_caster};
  static const Member grip[NCONTACT] = {&ContactLoads::grip_r, &ContactLoads::grip_l,
                                        &ContactLoads::grip_caster};
  for (int c = 0; c < NCONTACT; ++c)
    rec.add(layout::normal_loads[c].name, layout::normal_loads[c].unit,
            [m = normal[c]](const TrajectoryRow &r) { return r.loads.*m; });
  for (int c = 0; c < NCONTACT; ++c)
    rec.add(layout::grips[c].name, layout::grips[c].unit,
            [m = grip[c]](const TrajectoryRow &r) { return r.loads.*m; });
  return rec;
}

/// A column that reads the input's own continuous state `index` (component.hpp; TrajectoryRow::z)
/// under `name` [unit]. A row that holds fewer states (the column was added for another input)
/// is an error, not a silent value: \throws std::out_of_range naming the column.
inline Column state_column(std::string name, std::string unit, int index) {
  if (index < 0 || index >= kMaxComponentStates)
    throw std::invalid_argument("ricimaf::run: state column '" + name + "': index " + std::to_string(index) +
                                " outside 0 .. " + std::to_string(kMaxComponentStates - 1));
  std::string label = name;
  return Column{std::move(name), std::move(unit), [index, label](const TrajectoryRow &r) {
                  if (index >= r.z.size())
                    throw std::out_of_range("ricimaf::run: column '" + label + "' reads the input's state " +
                                            std::to_string(index) + ", but the row has " +
                                            std::to_string(r.z.size()) + " states");
                  return r.z[index];
                }};
}

/// The 29 columns `simulate` and `inverse` write: the fixed columns, then the load columns.
inline Recorder standard_columns() {
  Recorder rec;
  add_trajectory_columns(rec);
  add_load_columns(rec);
  return rec;
}

} // namespace run
} // namespace ricimaf
