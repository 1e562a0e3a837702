/// \file csv.cpp
/// Numeric CSV tables over libcsv (see csv.hpp).

#include "pkm/io/csv.hpp"

#include "pkm/io/input_file.hpp"
#include "pkm/io/output_file.hpp"

#include <csv.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <system_error>
#include <unordered_map>

namespace pkm::io {

CsvError::CsvError(std::string file, std::string reason)
    : std::runtime_error(file + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}

namespace {

/// The names as "a, b, c" for a message: each made printable, at most 24 of them.
std::string join(const std::vector<std::string>& names) {
  constexpr std::size_t kMaxNames = 24;
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < kMaxNames; ++i) {
    if (i > 0) out += ", ";
    out += printable(names[i]);
  }
  if (names.size() > kMaxNames) out += ", … (" + std::to_string(names.size()) + " columns)";
  return out;
}

std::optional<double> parse_number(std::string_view cell) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  if (cell.empty()) return std::nullopt;
  double value = 0;
  const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (error != std::errc() || end != cell.data() + cell.size()) return std::nullopt;
  return value;
}

/// Collects libcsv's field/row callbacks into a CsvTable.
struct ParseState {
  CsvTable* table{nullptr};
  std::vector<std::string> fields;
  std::size_t cells{0};  ///< data cells so far (the kMaxCsvCells cap)
  std::size_t data_rows{0};
  std::string error;  ///< first error; parsing stops collecting once set
};

void on_field(void* text, std::size_t length, void* data) {
  auto* state = static_cast<ParseState*>(data);
  if (!state->error.empty()) return;
  if (state->fields.size() >= kMaxCsvColumns) {
    state->error = (state->table->columns.empty() ? std::string("header")
                                                  : "data row " + std::to_string(state->data_rows + 1)) +
                   ": more than " + std::to_string(kMaxCsvColumns) + " columns (the limit, docs/robustness.md)";
    return;
  }
  state->fields.emplace_back(text ? static_cast<const char*>(text) : "", text ? length : 0);
}

void on_row(int /*terminator*/, void* data) {
  auto* state = static_cast<ParseState*>(data);
  std::vector<std::string> fields = std::move(state->fields);
  state->fields.clear();
  if (!state->error.empty()) return;
  CsvTable& table = *state->table;
  if (table.columns.empty()) {
    std::unordered_map<std::string_view, std::size_t> seen;  // name → column (1-based)
    seen.reserve(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (fields[c].empty()) {
        state->error = "header: column " + std::to_string(c + 1) + " has no name";
        return;
      }
      const auto [at, fresh] = seen.emplace(fields[c], c + 1);
      if (!fresh) {
        state->error = "header: column '" + printable(fields[c]) + "' appears twice (columns " +
                       std::to_string(at->second) + " and " + std::to_string(c + 1) + ")";
        return;
      }
    }
    table.columns = std::move(fields);
    return;
  }
  ++state->data_rows;
  state->cells += fields.size();
  if (state->data_rows > kMaxCsvRows || state->cells > kMaxCsvCells) {
    state->error = "more than " + std::to_string(kMaxCsvRows) + " data rows or " + std::to_string(kMaxCsvCells) +
                   " cells (the limits, docs/robustness.md): split the file";
    return;
  }
  if (fields.size() != table.columns.size()) {
    state->error = "data row " + std::to_string(state->data_rows) + " has " +
                   std::to_string(fields.size()) + " fields, the header has " +
                   std::to_string(table.columns.size());
    return;
  }
  std::vector<double> row(fields.size());
  for (std::size_t c = 0; c < fields.size(); ++c) {
    const std::optional<double> value = parse_number(fields[c]);
    if (!value) {
      state->error = "data row " + std::to_string(state->data_rows) + ", column '" +
                     printable(table.columns[c]) + "': '" + printable(fields[c]) + "' is not a number";
      return;
    }
    row[c] = *value;
  }
  table.rows.push_back(std::move(row));
}

// libcsv trims spaces and tabs around an unquoted field: a name that starts or
// ends with either is quoted, or it would not read back.
bool needs_quotes(const std::string& name) {
  // A name that starts with a UTF-8 BOM is quoted too: unquoted at the start
  // of the file, parse_csv would drop it as the file's BOM (fuzz_csv).
  return name.find_first_of(",\"\r\n") != std::string::npos || name.empty() ||
         name.front() == ' ' || name.back() == ' ' || name.front() == '\t' || name.back() == '\t' ||
         name.rfind("\xEF\xBB\xBF", 0) == 0;
}

}  // namespace

std::optional<std::size_t> CsvTable::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvTable::column(std::string_view name) const {
  if (const std::optional<std::size_t> index = find_column(name)) return *index;
  throw CsvError(source, "no column '" + printable(name) + "' (columns: " + join(columns) + ")");
}

std::vector<std::size_t> CsvTable::columns_of(const std::vector<std::string>& names) const {
  std::vector<std::size_t> indices;
  std::vector<std::string> missing;
  for (const std::string& name : names) {
    if (const std::optional<std::size_t> index = find_column(name)) {
      indices.push_back(*index);
    } else {
      missing.push_back(name);
    }
  }
  if (!missing.empty()) {
    throw CsvError(source, std::string(missing.size() == 1 ? "missing column '" : "missing columns '") +
                               join(missing) + "' (needs: " + join(names) +
                               "; has: " + join(columns) + ")");
  }
  return indices;
}

std::size_t CsvTable::add_column(const std::string& name, double fill) {
  if (const std::optional<std::size_t> index = find_column(name)) return *index;
  columns.push_back(name);
  for (std::vector<double>& row : rows) row.push_back(fill);
  return columns.size() - 1;
}

CsvTable parse_csv(std::string_view text, const std::string& file_label) {
  text = strip_utf8_bom(text);
  CsvTable table;
  table.source = file_label;
  ParseState state;
  state.table = &table;
  csv_parser parser;
  if (csv_init(&parser, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) != 0) {
    throw CsvError(file_label, "cannot initialise the CSV parser");
  }
  const std::size_t parsed = csv_parse(&parser, text.data(), text.size(), on_field, on_row, &state);
  const bool parse_failed = parsed != text.size();
  const bool fini_failed = !parse_failed && csv_fini(&parser, on_field, on_row, &state) != 0;
  const std::string libcsv_error = csv_strerror(csv_error(&parser));
  csv_free(&parser);
  if (parse_failed || fini_failed) {
    throw CsvError(file_label, "malformed CSV after data row " + std::to_string(state.data_rows) +
                                   " (" + libcsv_error + ")");
  }
  if (!state.error.empty()) throw CsvError(file_label, state.error);
  if (table.columns.empty()) throw CsvError(file_label, "empty file (no header line)");
  return table;
}

CsvTable read_csv(const std::string& path) {
  const std::string label = path == "-" ? "standard input" : path;
  std::string text;
  try {
    text = read_input_file(path, kMaxCsvFileBytes, StdinPolicy::kAllow);
  } catch (const InputFileError& e) {
    throw CsvError(label, e.reason());
  }
  return parse_csv(text, label);
}

std::string format_csv_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Shortest representation that reads back to the same double (round-trips
  // exactly, like %.17g, but shorter and several times faster to produce).
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

void write_csv(const CsvTable& table, std::ostream& out) {
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (c > 0) out << ',';
    const std::string& name = table.columns[c];
    if (needs_quotes(name)) {
      std::string quoted(2 * name.size() + 2, '\0');
      quoted.resize(csv_write(quoted.data(), quoted.size(), name.data(), name.size()));
      out << quoted;
    } else {
      out << name;
    }
  }
  out << '\n';
  for (const std::vector<double>& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) out << ',';
      out << format_csv_number(row[c]);
    }
    out << '\n';
  }
}

void write_csv(const CsvTable& table, const std::string& path) {
  // Written to a temporary beside `path` and renamed when complete: a crash,
  // a kill or a full disk never leaves an existing file empty or cut
  // (io/output_file.hpp, docs/robustness.md).
  PartialFile file;
  try {
    file = create_partial_file(path);
  } catch (const std::runtime_error& e) {
    throw CsvError(path, std::string("cannot open for writing: ") + e.what());
  }
  {
    std::ofstream out(file.temporary, std::ios::binary | std::ios::trunc);
    write_csv(table, out);
    out.close();
    if (!out) {
      discard_partial_file(file);
      throw CsvError(path, "write error (disk full?); the earlier file, if any, is unchanged");
    }
  }
  try {
    commit_partial_file(file, path);
  } catch (const std::runtime_error& e) {
    throw CsvError(path, e.what());
  }
}

}  // namespace pkm::io
