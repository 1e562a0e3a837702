#pragma once
/// \file csv.hpp
/// Numeric CSV tables: a header line of column names, then rows of numbers.
/// What the `pkm` subcommands read (poses, slider heights) and write (their
/// results, in a form PlotJuggler, gnuplot and pandas read directly).
///
/// Parsing uses libcsv (RFC 4180 quoting, CR/LF line ends, blank lines
/// ignored, spaces around fields trimmed). Every cell must be a number in the
/// C locale (`nan`, `inf` accepted). Writing prints the shortest decimal that reads back to the same double (std::to_chars), so a double
/// survives a write/read round trip bit for bit; NaN is written `nan`.
/// Setup-time only: allocates and throws CsvError.

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pkm::io {

/// A malformed CSV file or a missing column: names the file and what is wrong.
class CsvError : public std::runtime_error {
 public:
  CsvError(std::string file, std::string reason);
  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, reason_;
};

/// A table of doubles with named columns. `rows[k][c]` is data row k (0-based)
/// of column c; every row has `columns.size()` entries.
struct CsvTable {
  std::string source;                  ///< file it came from (names it in errors)
  std::vector<std::string> columns;    ///< header, in file order
  std::vector<std::vector<double>> rows;

  std::size_t row_count() const { return rows.size(); }
  /// Index of column `name`, or nullopt.
  std::optional<std::size_t> find_column(std::string_view name) const;
  /// Index of column `name`; throws CsvError naming `source`, the column and
  /// the columns that are there.
  std::size_t column(std::string_view name) const;
  /// Indices of `names`, in order; throws CsvError naming every missing one.
  std::vector<std::size_t> columns_of(const std::vector<std::string>& names) const;
  /// Index of column `name`, appending it (filled with `fill`) when absent.
  /// An existing column keeps its place: its values are the caller's to overwrite.
  std::size_t add_column(const std::string& name, double fill);
  /// Value of column `name` in data row `row` (0-based).
  double at(std::size_t row, std::string_view name) const { return rows.at(row)[column(name)]; }
};

/// Caps of the input policy (docs/robustness.md): columns per line, data rows,
/// and data cells (rows × columns: 8e8 bytes of doubles).
inline constexpr std::size_t kMaxCsvColumns = 4096;
inline constexpr std::size_t kMaxCsvRows = 10'000'000;
inline constexpr std::size_t kMaxCsvCells = 100'000'000;

/// Parses CSV text; `file_label` names it in errors. A leading UTF-8 BOM is
/// dropped; more than kMaxCsvColumns, kMaxCsvRows or kMaxCsvCells is an error.
CsvTable parse_csv(std::string_view text, const std::string& file_label);

/// Reads and parses the file at `path` (`-`: standard input) under the input
/// policy (io::read_input_file: a regular file, at most kMaxCsvFileBytes).
CsvTable read_csv(const std::string& path);

/// Writes `table` as CSV (header, then shortest round-trip numbers).
void write_csv(const CsvTable& table, std::ostream& out);

/// Writes `table` to `path` through `<path>.partial`, renamed onto `path` when
/// complete (an existing file is replaced whole or not at all); throws
/// CsvError when the file cannot be written.
void write_csv(const CsvTable& table, const std::string& path);

/// `value` as `write_csv` prints it (shortest round-trip decimal, `nan`, `inf`, `-inf`).
std::string format_csv_number(double value);

}  // namespace pkm::io
