/// \file output_file.cpp
/// Whole-or-nothing output files (see output_file.hpp).

#include "pkm/io/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace pkm::io {

PartialFile create_partial_file(const std::string& path) {
  PartialFile file;
  std::error_code error;
  file.target = std::filesystem::is_symlink(path, error) ? std::filesystem::canonical(path, error).string() : path;
  if (file.target.empty()) throw std::runtime_error(path + ": a symlink to nothing (" + error.message() + ")");
  file.temporary = file.target + ".partial";
  // A stale temporary (a killed earlier run) or a link planted under its name
  // is removed, never followed: unlink removes the link, not what it names.
  if (::unlink(file.temporary.c_str()) != 0 && errno != ENOENT) {
    throw std::runtime_error(path + ": cannot remove the stale " + file.temporary + " (" + std::strerror(errno) + ")");
  }
  const int fd = ::open(file.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot create " + file.temporary + " (" + std::strerror(errno) + ")");
  }
  ::close(fd);
  return file;
}

void commit_partial_file(const PartialFile& file, const std::string& path) {
  std::error_code error;
  std::filesystem::rename(file.temporary, file.target, error);
  if (error) {
    discard_partial_file(file);
    throw std::runtime_error(path + ": cannot replace the file (" + error.message() + ")");
  }
}

void discard_partial_file(const PartialFile& file) noexcept {
  std::error_code ignored;
  std::filesystem::remove(file.temporary, ignored);
}

void write_file_replacing(const std::string& path, const std::string& text) {
  const PartialFile file = create_partial_file(path);
  {
    std::ofstream out(file.temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      discard_partial_file(file);
      throw std::runtime_error(path + ": write error (disk full?); the earlier file, if any, is unchanged");
    }
  }
  commit_partial_file(file, path);
}

}  // namespace pkm::io
