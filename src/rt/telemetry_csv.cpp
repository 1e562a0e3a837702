/// \file telemetry_csv.cpp
#include "pkm/rt/telemetry_csv.hpp"

#include <cerrno>
#include <cstring>

namespace pkm::rt {

std::string telemetry_csv_header(const AxisNames& a) {
  std::string h = "t";
  for (const auto& n : a) h += "," + n + "_ref";
  for (const auto& n : a) h += "," + n;
  h += ",h1,h2,h3,F1,F2,F3,wake_latency_us,compute_us,tau1,tau2,tau3";
  for (const auto& n : a) h += ",e_" + n;
  h += ",s1,s2,s3";
  for (const auto& n : a) h += "," + n + "_true";
  h += ",h1_ref,h2_ref,h3_ref,limit_flags,stop_reason,late,skipped_before,cycle";
  return h;
}

CsvRecordWriter::CsvRecordWriter(const std::string& path, const AxisNames& axes) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error(path + ": cannot write the telemetry CSV: " + std::strerror(errno));
  std::fprintf(file_, "%s\n", telemetry_csv_header(axes).c_str());
}

CsvRecordWriter::~CsvRecordWriter() { (void)close(); }

std::string CsvRecordWriter::close() {
  if (!file_) return {};
  const bool write_failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (write_failed || close_failed) return path_ + ": writing the telemetry CSV failed (disk full?)";
  return {};
}

void CsvRecordWriter::write(const CycleRecord& r) {
  auto v3 = [this](const Vec3<double>& v) { std::fprintf(file_, ",%.12g,%.12g,%.12g", v[0], v[1], v[2]); };
  std::fprintf(file_, "%.9f", r.t_s);
  v3(r.q_ref);
  v3(r.q);
  v3(r.h_m);
  v3(r.force_N);
  std::fprintf(file_, ",%.3f,%.3f", r.wake_latency_us, r.compute_us);
  v3(r.torque_Nm);
  v3(r.error);
  v3(r.surface);
  v3(r.q_true);
  v3(r.h_ref_m);
  std::fprintf(file_, ",%u,%u,%u,%u,%llu\n", unsigned{r.limit_flags}, unsigned{r.stop_reason}, unsigned{r.late},
               unsigned{r.skipped_before}, static_cast<unsigned long long>(r.cycle));
  ++rows_;
}

}  // namespace pkm::rt
