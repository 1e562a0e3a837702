/// \file fuzz_csv.cpp
/// libFuzzer target: numeric CSV tables (io::parse_csv, what io::read_csv runs
/// on a file's bytes), and the write/read round trip of what it accepted.
///
/// A normal outcome is a table or io::CsvError. A table that parses must be
/// rectangular, and io::write_csv of it must read back to the same columns and
/// the same doubles bit for bit (csv.hpp promises the round trip).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>

#include "pkm/io/csv.hpp"

namespace {

bool same_double(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);  // written `nan`
  return std::memcmp(&a, &b, sizeof a) == 0;                                  // -0.0 ≠ 0.0 too
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  pkm::io::CsvTable table;
  try {
    table = pkm::io::parse_csv(text, "fuzz.csv");
  } catch (const pkm::io::CsvError& e) {
    if (e.file() != "fuzz.csv") __builtin_trap();
    return 0;
  }
  if (table.columns.empty()) __builtin_trap();
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size()) __builtin_trap();
  }
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (table.find_column(table.columns[c]) != c) __builtin_trap();  // names are unique
  }

  std::ostringstream out;
  pkm::io::write_csv(table, out);
  pkm::io::CsvTable again;
  try {
    again = pkm::io::parse_csv(out.str(), "fuzz-written.csv");
  } catch (const pkm::io::CsvError&) {
    __builtin_trap();  // what write_csv writes, parse_csv must read
  }
  if (again.columns != table.columns || again.rows.size() != table.rows.size()) __builtin_trap();
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (!same_double(again.rows[r][c], table.rows[r][c])) __builtin_trap();
    }
  }
  return 0;
}
