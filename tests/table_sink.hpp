/// \file table_sink.hpp
/// \brief Test support: a run::RowSink that keeps the rows of a library command as a Table
///        (reference_support.hpp), for comparing library runs with the reference CSVs.
#pragma once

#include "reference_support.hpp"
#include "ricimaf/run/loop.hpp"

namespace ricimaf_test {

/// Collects every row handed over, in memory.
class TableSink : public ricimaf::run::RowSink {
public:
  void begin(const std::vector<ricimaf::run::ColumnInfo> &columns, std::size_t planned) override {
    table.columns.clear();
    for (const auto &c : columns)
      table.columns.push_back(c.name);
    table.rows.clear();
    table.rows.reserve(planned);
    began = true;
  }
  void row(const double *values) override { table.rows.emplace_back(values, values + table.columns.size()); }
  void finish() override { finished = true; }

  Table table;
  bool began = false, finished = false;
};

} // namespace ricimaf_test
