#pragma once
/// \file output_file.hpp
/// Writing an output file whole or not at all (docs/robustness.md): the text
/// goes to `<path>.partial` beside it and is renamed onto `path` once written
/// and closed, so a crash, a kill or a full disk never leaves an existing
/// output empty or cut. Setup-time only: allocates and throws.

#include <stdexcept>
#include <string>

namespace pkm::io {

/// Writes `text` to `path` through `<path>.partial` and a rename. Throws
/// std::runtime_error naming `path` and the reason; `path` is then as it was.
void write_file_replacing(const std::string& path, const std::string& text);

}  // namespace pkm::io
