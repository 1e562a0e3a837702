#pragma once
/// \file output_file.hpp
/// Writing an output file whole or not at all (docs/robustness.md): the text
/// goes to a temporary `<path>.partial` beside it and is renamed onto `path`
/// once written and closed, so a crash, a kill or a full disk never leaves an
/// existing output empty or cut. The temporary is created exclusively
/// (O_CREAT | O_EXCL | O_NOFOLLOW, after removing a stale one), so a file or
/// symlink planted under that name is never written through; a `path` that
/// is a symlink is written through to the file it names (the link stays).
/// Not fsync'd: whole after a kill or a crash of the process, not after a
/// power loss. Setup-time only: allocates and throws.

#include <stdexcept>
#include <string>

namespace pkm::io {

/// A temporary beside an output and the file it replaces when committed.
struct PartialFile {
  std::string temporary;  ///< `<target>.partial`, created empty and exclusively
  std::string target;     ///< `path`, or the file a symlink `path` names
};

/// Creates the temporary for `path`. Throws std::runtime_error naming `path`.
PartialFile create_partial_file(const std::string& path);

/// Renames the written and closed temporary onto its target. Throws
/// std::runtime_error (the temporary is removed, the target unchanged).
void commit_partial_file(const PartialFile& file, const std::string& path);

/// Removes the temporary (after a write error); never throws.
void discard_partial_file(const PartialFile& file) noexcept;

/// Writes `text` to `path` through a PartialFile. Throws std::runtime_error
/// naming `path` and the reason; `path` is then as it was.
void write_file_replacing(const std::string& path, const std::string& text);

}  // namespace pkm::io
