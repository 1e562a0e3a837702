#pragma once
/// \file input_file.hpp
/// Reading an input file under the input policy of docs/robustness.md: a
/// regular file (or `-` for standard input where the caller allows it), at
/// most a stated number of bytes, a leading UTF-8 byte-order mark dropped.
/// Every loader of pkm::io and pkm::runs reads through this, so `/dev/zero`,
/// a FIFO or a directory gets the same clear error everywhere instead of
/// growing without bound, blocking, or parsing as empty.
/// Setup-time only: allocates and throws InputFileError.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "pkm/core/message_format.hpp"  // pkm::printable, for the loaders' messages

namespace pkm::io {

/// Size caps of the input policy (docs/robustness.md, "The input policy").
/// Robot, run and bus files are hand-written YAML of a few KiB; a URDF of a
/// detailed machine is well under a MiB; CSV logs are the large inputs (a
/// 1 kHz log of 20 columns for an hour is about 1.4 GB: split longer ones).
inline constexpr std::size_t kMaxYamlFileBytes = std::size_t{1} << 20;    ///< 1 MiB
inline constexpr std::size_t kMaxUrdfFileBytes = std::size_t{16} << 20;   ///< 16 MiB
inline constexpr std::size_t kMaxCsvFileBytes = std::size_t{2} << 30;     ///< 2 GiB

/// A file that cannot be read under the input policy: names the file and why.
class InputFileError : public std::runtime_error {
 public:
  InputFileError(std::string file, std::string reason);
  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, reason_;
};

/// Whether `-` means standard input for this read.
enum class StdinPolicy : bool { kRefuse = false, kAllow = true };

/// The whole content of `path`, at most `max_bytes`, without a leading UTF-8
/// BOM. Refuses (InputFileError naming `path`): a missing or unreadable file,
/// a directory, anything that is not a regular file (FIFO, socket, device),
/// a file larger than `max_bytes` (also one that grows past it while read),
/// and `-` unless `stdin_policy` allows it (standard input is then read up to
/// `max_bytes`).
std::string read_input_file(const std::string& path, std::size_t max_bytes,
                            StdinPolicy stdin_policy = StdinPolicy::kRefuse);

/// `text` with a leading UTF-8 byte-order mark (EF BB BF) removed.
std::string_view strip_utf8_bom(std::string_view text);


}  // namespace pkm::io
