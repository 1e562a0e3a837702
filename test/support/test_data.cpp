#include "test_data.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pkm::test {

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  throw std::out_of_range("no column '" + name + "'");
}

CsvTable read_test_csv(const std::string& name) {
  const std::string path = std::string(PKM_TEST_DATA_DIR) + "/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  CsvTable table;
  std::string line;
  auto strip_cr = [](std::string& s) {
    if (!s.empty() && s.back() == '\r') s.pop_back();
  };
  std::getline(in, line);
  strip_cr(line);
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) table.columns.push_back(cell);
  while (std::getline(in, line)) {
    strip_cr(line);
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::vector<double> row;
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    if (row.size() != table.columns.size()) throw std::runtime_error("ragged row in " + path);
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::string source_path(const std::string& relative) {
  return std::string(PKM_SOURCE_DIR) + "/" + relative;
}

}  // namespace pkm::test
