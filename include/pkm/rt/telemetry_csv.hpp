#pragma once
/// \file telemetry_csv.hpp
/// CycleRecord → CSV, one row per cycle, for PlotJuggler / gnuplot / pandas:
/// unique column names, the first column `t` strictly increasing. Runs in the
/// non-real-time writer thread (session.hpp). Columns (docs/control.md):
///   `t, <a>_ref, <b>_ref, <c>_ref, <a>, <b>, <c>, h1..h3, F1..F3,`
///   `wake_latency_us, compute_us, tau1..tau3, e_<a>, e_<b>, e_<c>, s1..s3,`
///   `<a>_true, <b>_true, <c>_true, h1_ref..h3_ref, limit_flags, stop_reason,`
///   `late, skipped_before, cycle`
/// with (a, b, c) = (z, alpha, beta) for the 3-PRS and (x, y, z) for the delta.

#include <array>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "pkm/rt/cycle_record.hpp"

namespace pkm::rt {

using AxisNames = std::array<std::string, 3>;
inline AxisNames prs3_axis_names() { return {"z", "alpha", "beta"}; }
inline AxisNames delta_axis_names() { return {"x", "y", "z"}; }

/// The header line's column names, in order.
std::string telemetry_csv_header(const AxisNames& axes);

class CsvRecordWriter {
 public:
  /// Opens `path` and writes the header; throws std::runtime_error naming the file.
  CsvRecordWriter(const std::string& path, const AxisNames& axes);
  ~CsvRecordWriter();
  CsvRecordWriter(const CsvRecordWriter&) = delete;
  CsvRecordWriter& operator=(const CsvRecordWriter&) = delete;

  void write(const CycleRecord& r);
  std::uint64_t rows() const { return rows_; }
  /// Flushes and closes the file; an empty string, or what went wrong (a
  /// write or close error, e.g. a full disk) naming the file. Idempotent.
  std::string close();

 private:
  std::FILE* file_{nullptr};
  std::string path_;
  std::uint64_t rows_{0};
};

}  // namespace pkm::rt
