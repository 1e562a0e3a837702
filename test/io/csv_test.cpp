/// \file csv_test.cpp
/// pkm/io/csv.hpp: bit-exact round trips through libcsv and the errors a
/// user sees for a bad file.

#include "pkm/io/csv.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace pkm::io {
namespace {

std::string error_of(const std::string& text, const std::string& label = "in.csv") {
  try {
    parse_csv(text, label);
  } catch (const CsvError& e) {
    EXPECT_EQ(e.file(), label);
    return e.what();
  }
  ADD_FAILURE() << "no CsvError for:\n" << text;
  return {};
}

bool same_bits(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(CsvTable, RoundTripIsBitExact) {
  std::mt19937_64 rng(20250101);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  CsvTable table;
  table.source = "generated";
  table.columns = {"t", "z", "alpha", "odd"};
  for (int k = 0; k < 500; ++k) {
    table.rows.push_back({double(k) * 1e-3, mantissa(rng) * std::pow(10.0, exponent(rng)),
                          mantissa(rng), std::ldexp(mantissa(rng), exponent(rng))});
  }
  table.rows.push_back({std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::denorm_min()});
  table.rows.push_back({-0.0, std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::min(), 0.1});
  std::ostringstream out;
  write_csv(table, out);
  const CsvTable back = parse_csv(out.str(), "round trip");
  ASSERT_EQ(back.columns, table.columns);
  ASSERT_EQ(back.row_count(), table.row_count());
  for (std::size_t r = 0; r < table.row_count(); ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      EXPECT_TRUE(same_bits(back.rows[r][c], table.rows[r][c]))
          << "row " << r << " col " << c << ": " << back.rows[r][c] << " vs " << table.rows[r][c];
    }
  }
  EXPECT_TRUE(std::signbit(back.rows.back()[0]));  // -0 survives
}

TEST(CsvTable, RoundTripThroughAFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pkm_csv_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "t.csv").string();
  CsvTable table;
  table.columns = {"t", "needs, quotes", "say \"hi\""};
  table.rows = {{0, 1.5, -2}, {1e-3, 3.25, 4}};
  write_csv(table, path);
  const CsvTable back = read_csv(path);
  EXPECT_EQ(back.source, path);
  EXPECT_EQ(back.columns, table.columns);
  EXPECT_EQ(back.rows, table.rows);
  // The first line is a plain header a plotting tool reads.
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,\"needs, quotes\",\"say \"\"hi\"\"\"");
}

TEST(CsvTable, ReadsCommonDialects) {
  const CsvTable t = parse_csv("a, b ,c\r\n1, 2.5 ,+3\r\n\r\n\n-4e-3,nan,inf\n7,8,9", "dialects");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(t.row_count(), 3u);
  EXPECT_EQ(t.rows[0], (std::vector<double>{1, 2.5, 3}));
  EXPECT_EQ(t.rows[1][0], -4e-3);
  EXPECT_TRUE(std::isnan(t.rows[1][1]));
  EXPECT_TRUE(std::isinf(t.rows[1][2]));
  EXPECT_EQ(t.rows[2], (std::vector<double>{7, 8, 9}));  // no newline at the end
  EXPECT_EQ(t.at(2, "b"), 8);
}

TEST(CsvTable, MissingColumnNamesFileAndColumn) {
  const CsvTable t = parse_csv("z,beta,id\n0,0,1\n", "poses.csv");
  try {
    t.column("alpha");
    FAIL() << "no error";
  } catch (const CsvError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("poses.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("'alpha'"), std::string::npos) << m;
    EXPECT_NE(m.find("z, beta, id"), std::string::npos) << m;  // what is there
  }
  try {
    t.columns_of({"z", "alpha", "beta", "gamma"});
    FAIL() << "no error";
  } catch (const CsvError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("missing columns 'alpha, gamma'"), std::string::npos) << m;
  }
  EXPECT_EQ(t.columns_of({"id", "z"}), (std::vector<std::size_t>{2, 0}));
  EXPECT_FALSE(t.find_column("alpha").has_value());
}

// fuzz_csv found the header `\t"t\t"` (a quoted name ending in a tab) written
// back unquoted, so libcsv trimmed the tab and the name read back as "t".
TEST(CsvTable, NamesWithEdgeSpacesOrTabsRoundTrip) {
  const CsvTable t = parse_csv("\t\"t\t\",\"\tu\",\" v \"\n1,2,3\n", "x");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"t\t", "\tu", " v "}));
  std::ostringstream out;
  write_csv(t, out);
  const CsvTable back = parse_csv(out.str(), "written");
  EXPECT_EQ(back.columns, t.columns) << out.str();
  EXPECT_EQ(back.rows, t.rows);
}

TEST(CsvTable, AddColumnKeepsAnExistingOne) {
  CsvTable t = parse_csv("a,b\n1,2\n3,4\n", "x");
  EXPECT_EQ(t.add_column("b", -1), 1u);
  EXPECT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.add_column("c", -1), 2u);
  EXPECT_EQ(t.rows[1], (std::vector<double>{3, 4, -1}));
}

TEST(CsvTable, BadFilesGiveClearErrors) {
  std::string m = error_of("a,b\n1,2\n3\n");
  EXPECT_NE(m.find("data row 2 has 1 fields, the header has 2"), std::string::npos) << m;
  m = error_of("a,b\n1,2\n3,x7\n");
  EXPECT_NE(m.find("data row 2, column 'b': 'x7' is not a number"), std::string::npos) << m;
  m = error_of("a,b\n1,\n");
  EXPECT_NE(m.find("column 'b': '' is not a number"), std::string::npos) << m;
  m = error_of("a,b\n1,2.5.1\n");
  EXPECT_NE(m.find("'2.5.1' is not a number"), std::string::npos) << m;
  m = error_of("");
  EXPECT_NE(m.find("empty file"), std::string::npos) << m;
  m = error_of("a,a\n1,2\n");
  EXPECT_NE(m.find("'a' appears twice"), std::string::npos) << m;
  m = error_of("a,,c\n1,2,3\n");
  EXPECT_NE(m.find("column 2 has no name"), std::string::npos) << m;
  m = error_of("a,b\n1,\"2\n");
  EXPECT_NE(m.find("malformed CSV"), std::string::npos) << m;
  m = error_of("a,b\n1,2\"x\"\n");
  EXPECT_NE(m.find("malformed CSV"), std::string::npos) << m;
  EXPECT_THROW(read_csv("/nonexistent/dir/poses.csv"), CsvError);
  try {
    read_csv("/nonexistent/dir/poses.csv");
  } catch (const CsvError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/poses.csv: cannot open (No such file or directory)");
  }
}

// Issue #18, defect 16: a UTF-8 BOM (Excel's "CSV UTF-8") made the first
// column '\xEF\xBB\xBFt', so "missing column 't'".
TEST(CsvTable, Utf8ByteOrderMarkIsDropped) {
  const CsvTable t = parse_csv("\xEF\xBB\xBFt,z\n0,1\n", "bom.csv");
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.columns[0], "t");
  EXPECT_EQ(t.at(0, "z"), 1.0);
  // A column whose name itself starts with a BOM (two at the start of the
  // file) round-trips: write_csv quotes it (fuzz_csv: it was written bare and
  // read back as an empty file).
  const CsvTable named = parse_csv("\xEF\xBB\xBF\xEF\xBB\xBF\n", "two-boms.csv");
  ASSERT_EQ(named.columns.size(), 1u);
  EXPECT_EQ(named.columns[0], "\xEF\xBB\xBF");
  std::ostringstream out;
  write_csv(named, out);
  EXPECT_EQ(parse_csv(out.str(), "again.csv").columns, named.columns);
}

// Issue #18, defect 12: the duplicate-name check of the header compared every
// pair (80 000 columns: 15 s); it is linear now, and the column count is capped.
TEST(CsvTable, HugeHeaderIsRefusedQuicklyAndDuplicatesNamedWithColumns) {
  std::string header;
  for (std::size_t c = 0; c < kMaxCsvColumns; ++c) header += (c ? ",c" : "c") + std::to_string(c);
  const CsvTable at_cap = parse_csv(header + "\n", "wide.csv");  // exactly the cap is fine
  EXPECT_EQ(at_cap.columns.size(), kMaxCsvColumns);
  std::string m = error_of(header + ",one_more\n");
  EXPECT_NE(m.find("more than 4096 columns"), std::string::npos) << m;
  std::string wide;
  for (int c = 0; c < 80000; ++c) wide += (c ? ",c" : "c") + std::to_string(c);
  const auto t0 = std::chrono::steady_clock::now();
  m = error_of(wide + "\n");
  // Not a timing target: 80 000 columns took 15 s before; a linear scan is milliseconds.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_NE(m.find("more than 4096 columns"), std::string::npos) << m;
  m = error_of("a,b,c,b\n");
  EXPECT_NE(m.find("'b' appears twice (columns 2 and 4)"), std::string::npos) << m;
}

TEST(CsvTable, RowCapIsAnError) {
  std::string text = "t\n";
  text.reserve(2 * kMaxCsvRows + 16);
  for (std::size_t r = 0; r <= kMaxCsvRows; ++r) text += "0\n";
  const std::string m = error_of(text);
  EXPECT_NE(m.find("more than 10000000 data rows"), std::string::npos) << m;
}

TEST(CsvTable, NonPrintableCellIsEscapedInTheMessage) {
  const std::string m = error_of("a,b\n1,\x1b]0;pwned\x07\n");
  EXPECT_EQ(m.find('\x1b'), std::string::npos) << m;
  EXPECT_NE(m.find("'\\x1B]0;pwned\\x07' is not a number"), std::string::npos) << m;
}

// The temporary is created exclusively: a link planted as `<out>.partial` is
// removed, not written through; an output that is a symlink is written
// through to its file (found in review).
TEST(CsvTable, WriteNeverFollowsAPlantedTemporaryAndKeepsASymlinkedOutput) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pkm_csv_partial_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "victim.txt") << "precious\n";
  std::filesystem::create_symlink(dir / "victim.txt", dir / "out.csv.partial");
  CsvTable t;
  t.columns = {"a"};
  t.rows = {{1.0}};
  write_csv(t, (dir / "out.csv").string());
  std::ifstream victim(dir / "victim.txt");
  std::string line;
  std::getline(victim, line);
  EXPECT_EQ(line, "precious");
  EXPECT_EQ(read_csv((dir / "out.csv").string()).at(0, "a"), 1.0);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.csv.partial"));
  std::filesystem::create_symlink(dir / "out.csv", dir / "link.csv");
  t.rows = {{2.0}};
  write_csv(t, (dir / "link.csv").string());
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.csv"));
  EXPECT_EQ(read_csv((dir / "out.csv").string()).at(0, "a"), 2.0);
}

TEST(CsvTable, WriteFailsLoudly) {
  CsvTable t;
  t.columns = {"a"};
  EXPECT_THROW(write_csv(t, std::string("/nonexistent/dir/out.csv")), CsvError);
}

TEST(CsvTable, NumberFormat) {
  // Shortest decimal that reads back to the same double.
  EXPECT_EQ(format_csv_number(0.1), "0.1");
  EXPECT_EQ(std::stod(format_csv_number(0.1 + 0.2)), 0.1 + 0.2);
  EXPECT_EQ(format_csv_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_csv_number(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_csv_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_csv_number(3), "3");
}

}  // namespace
}  // namespace pkm::io
