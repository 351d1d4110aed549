/// \file memory_sink.hpp
/// \brief The rows of a run kept in memory, column by column: a ColumnTable, and MemorySink, the
///        RowSink that fills one (the Python module's arrays, the tests, a fit comparing a run with
///        a log read by io/csv_table.hpp). Part of `ricimaf::run` (the host layer: core + the
///        standard library).
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/run/loop.hpp"
#include "ricimaf/run/recorder.hpp"

namespace ricimaf {
namespace run {

/// A table of numbers in named columns, stored column by column: column j is the rows()
/// contiguous values at data() + j * capacity(), so a column is an array of its own and the whole
/// table a strided matrix (the Python module hands it to NumPy without a copy). The units are
/// those of the columns (ColumnInfo::unit, SI); the table does not convert anything.
class ColumnTable {
public:
  ColumnTable() = default;
  /// An empty table of `columns` with room for `capacity` rows (allocated, not zeroed: every
  /// value read was appended first).
  explicit ColumnTable(std::vector<ColumnInfo> columns, std::size_t capacity = 0)
      : columns_(std::move(columns)) {
    reserve(capacity);
  }

  /// The columns' names and units, in order.
  const std::vector<ColumnInfo> &columns() const { return columns_; }
  /// The column names, in order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const ColumnInfo &c : columns_)
      out.push_back(c.name);
    return out;
  }
  /// The column units, in order.
  std::vector<std::string> units() const {
    std::vector<std::string> out;
    for (const ColumnInfo &c : columns_)
      out.push_back(c.unit);
    return out;
  }
  /// Number of columns.
  std::size_t width() const { return columns_.size(); }
  /// Number of rows appended.
  std::size_t rows() const { return rows_; }
  /// Rows there is room for before the storage grows; the distance between two columns in data().
  std::size_t capacity() const { return capacity_; }

  /// Position of the column `name`, or -1.
  int index(const std::string &name) const {
    for (std::size_t j = 0; j < columns_.size(); ++j)
      if (columns_[j].name == name) return int(j);
    return -1;
  }
  /// The rows() values of column j (j < width()).
  const double *column(std::size_t j) const { return data_.get() + j * capacity_; }
  /// The rows() values of the column `name`. \throws std::out_of_range naming it and the columns.
  const double *column(const std::string &name) const {
    const int j = index(name);
    if (j < 0) {
      std::string all;
      for (const ColumnInfo &c : columns_)
        all += (all.empty() ? "" : ", ") + c.name;
      throw std::out_of_range("ricimaf::run::ColumnTable: no column '" + name + "' (columns: " + all + ")");
    }
    return column(std::size_t(j));
  }
  /// The value of column j in row `row` (row < rows(), j < width()).
  double at(std::size_t row, std::size_t j) const { return data_[j * capacity_ + row]; }
  /// The values as stored (column j at data() + j * capacity()).
  const double *data() const { return data_.get(); }

  /// Makes room for `capacity` rows (never less than rows()); the rows are kept.
  void reserve(std::size_t capacity) {
    capacity = std::max(capacity, rows_);
    if (capacity == capacity_ && data_) return;
    const std::size_t n = columns_.size();
    std::unique_ptr<double[]> grown(
        new double[std::max<std::size_t>(n, 1) * std::max<std::size_t>(capacity, 1)]);
    for (std::size_t j = 0; j < n && rows_ > 0; ++j)
      std::copy(data_.get() + j * capacity_, data_.get() + j * capacity_ + rows_, grown.get() + j * capacity);
    data_ = std::move(grown);
    capacity_ = capacity;
  }
  /// Appends one row of width() values (in column order); the storage doubles when it is full.
  void append(const double *values) {
    if (rows_ == capacity_) reserve(std::max<std::size_t>(2 * capacity_, 1));
    const std::size_t n = columns_.size(), cap = capacity_, r = rows_;
    double *d = data_.get();
    for (std::size_t j = 0; j < n; ++j)
      d[j * cap + r] = values[j];
    ++rows_;
  }

private:
  std::vector<ColumnInfo> columns_;
  std::unique_ptr<double[]> data_;
  std::size_t capacity_ = 0, rows_ = 0;
};

/// A RowSink that keeps every row in a ColumnTable. begin() allocates the table once, for the
/// rows the run plans (a run that delivers more, which none does, gets the storage doubled);
/// row() copies the values; finish() keeps them. One sink serves one run at a time.
class MemorySink : public RowSink {
public:
  void begin(const std::vector<ColumnInfo> &columns, std::size_t planned_rows) override {
    table_ = ColumnTable(columns, std::max<std::size_t>(planned_rows, 1));
    began_ = true;
    finished_ = false;
  }
  void row(const double *values) override { table_.append(values); }
  void finish() override { finished_ = true; }

  /// The rows so far.
  const ColumnTable &table() const { return table_; }
  /// The rows, moved out (the sink is left with an empty table).
  ColumnTable take() { return std::exchange(table_, ColumnTable()); }
  /// begin() was called (the run's inputs were accepted).
  bool began() const { return began_; }
  /// finish() was called after the last begin().
  bool finished() const { return finished_; }

private:
  ColumnTable table_;
  bool began_ = false, finished_ = false;
};

} // namespace run
} // namespace ricimaf
