/// \file output_file.cpp
/// Whole-or-nothing output files (see output_file.hpp).

#include "pkm/io/output_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace pkm::io {

void write_file_replacing(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  std::error_code ignored;
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing (" + partial + ")");
    out << text;
    out.close();
    if (!out) {
      std::filesystem::remove(partial, ignored);
      throw std::runtime_error(path + ": write error (disk full?); the earlier file, if any, is unchanged");
    }
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::filesystem::remove(partial, ignored);
    throw std::runtime_error(path + ": cannot replace the file (" + error.message() + ")");
  }
}

}  // namespace pkm::io
