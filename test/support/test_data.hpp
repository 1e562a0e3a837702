#pragma once
/// \file test_data.hpp
/// Reading the reference CSV tables in test/data (copied from the independent
/// reference model; see test/data/REFERENCE.md).

#include <string>
#include <vector>

namespace pkm::test {

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// Index of a column by name; throws std::out_of_range when absent.
  int column(const std::string& name) const;
  double at(std::size_t row, const std::string& name) const { return rows[row][column(name)]; }
};

/// Reads test/data/<name> (numeric CSV with a header line).
CsvTable read_test_csv(const std::string& name);

/// Absolute path of a file in the source tree (e.g. "config/robots/huang2025.yaml").
std::string source_path(const std::string& relative);

}  // namespace pkm::test
