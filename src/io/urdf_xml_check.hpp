#pragma once
/// \file urdf_xml_check.hpp
/// Checks of URDF text that urdfdom and TinyXML do not make (internal to
/// pkm_io; docs/robustness.md, "The input policy"):
/// - the element nesting depth, before TinyXML parses (its parser recurses
///   once per nesting level: 50 000 nested elements overflow the stack);
/// - every numeric attribute urdfdom reads, strictly (urdfdom 3.0 reads
///   "heavy", "inf" or "1.2.3" as 0 or a prefix without a word).

#include <optional>
#include <string>
#include <string_view>

class TiXmlElement;

namespace pkm::io::detail {

/// Deepest element nesting a URDF may have (a URDF is flat: robot → link →
/// inertial → origin is depth 4; xacro output stays far below this).
inline constexpr int kMaxUrdfElementDepth = 64;

/// The 1-based line at which `xml` nests elements deeper than `max_depth`, or
/// nullopt. A lexical scan that never recurses and skips what TinyXML 2.6
/// does not nest: comments (to "-->"), CDATA (to "]]>"), processing
/// instructions, declarations and DOCTYPEs (to the first '>', as TinyXML
/// reads them) and quoted attribute values.
std::optional<int> find_excess_nesting(std::string_view xml, int max_depth);

/// A numeric attribute that is not what urdfdom needs.
struct BadUrdfNumber {
  std::string element;  ///< e.g. "link 'slider_1' <mass>"
  std::string reason;   ///< e.g. "value=\"heavy\" is not a finite number"
  int line{0};
};

/// Checks every numeric attribute under `robot` (origin xyz/rpy, mass,
/// inertia, axis, limit, dynamics, geometry sizes, colours, safety
/// controller, calibration, mimic, loop_joint link1/link2 xyz): each is the
/// stated count of finite numbers in the C locale. The first problem, or
/// nullopt. Recurses at most kMaxUrdfElementDepth deep (find_excess_nesting
/// runs first).
std::optional<BadUrdfNumber> find_bad_number(const TiXmlElement& robot);

}  // namespace pkm::io::detail
