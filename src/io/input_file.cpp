/// \file input_file.cpp
/// Bounded, regular-file-only reads (see input_file.hpp).

#include "pkm/io/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace pkm::io {

InputFileError::InputFileError(std::string file, std::string reason)
    : std::runtime_error(file + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}

namespace {

std::string describe_bytes(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 30) && bytes % (std::size_t{1} << 30) == 0)
    return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

/// Reads `in` to its end, refusing more than `max_bytes`.
std::string read_bounded(std::FILE* in, const std::string& path, std::size_t max_bytes) {
  std::string text;
  char buffer[65536];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, in);
    if (n > 0) {
      if (text.size() + n > max_bytes) {
        throw InputFileError(path, "larger than the limit of " + describe_bytes(max_bytes) +
                                       " for this kind of file (docs/robustness.md)");
      }
      text.append(buffer, n);
    }
    if (n < sizeof buffer) {
      if (std::ferror(in)) throw InputFileError(path, std::string("read error (") + std::strerror(errno) + ")");
      break;
    }
  }
  return text;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::string_view strip_utf8_bom(std::string_view text) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text.remove_prefix(3);
  }
  return text;
}

std::string read_input_file(const std::string& path, std::size_t max_bytes, StdinPolicy stdin_policy) {
  if (path == "-") {
    if (stdin_policy == StdinPolicy::kRefuse) {
      throw InputFileError(path, "standard input ('-') is not accepted for this file; give a path");
    }
    const std::string text = read_bounded(stdin, "standard input", max_bytes);
    return std::string(strip_utf8_bom(text));
  }
  if (path.empty()) throw InputFileError("''", "empty file name");
  // Check the kind before opening: opening a FIFO for reading blocks until a
  // writer appears.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw InputFileError(path, std::string("cannot open (") + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputFileError(path, std::string("is ") + file_kind(st.st_mode) + ", not a regular file");
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw InputFileError(path, "is " + std::to_string(st.st_size) + " bytes, larger than the limit of " +
                                   describe_bytes(max_bytes) + " for this kind of file (docs/robustness.md)");
  }
  const std::unique_ptr<std::FILE, FileCloser> in(std::fopen(path.c_str(), "rb"));
  if (!in) throw InputFileError(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::string text = read_bounded(in.get(), path, max_bytes);
  const std::string_view body = strip_utf8_bom(text);
  if (body.size() != text.size()) text.erase(0, text.size() - body.size());
  return text;
}

}  // namespace pkm::io
