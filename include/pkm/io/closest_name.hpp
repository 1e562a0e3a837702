#pragma once
/// \file closest_name.hpp
/// "Did you mean" (issue #16): the closest of a list of names to a mistyped
/// one, by edit distance; the `pkm` command line and the run-file loader use it.

#include <string>
#include <vector>

namespace pkm::io {

/// Optimal-string-alignment distance (insertions, deletions, substitutions
/// and swaps of neighbours each cost 1): "wrokspace" → "workspace" is 1.
int edit_distance(const std::string& a, const std::string& b);

/// The candidate closest to `word` when it is close enough to be a typo
/// (distance ≤ max(1, |word| / 3), ties to the first), else "".
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace pkm::io
