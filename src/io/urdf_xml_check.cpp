/// \file urdf_xml_check.cpp
/// Nesting depth and strict numbers of URDF text (see urdf_xml_check.hpp).

#include "urdf_xml_check.hpp"

#include <tinyxml.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include "pkm/io/input_file.hpp"

namespace pkm::io::detail {

std::optional<int> find_excess_nesting(std::string_view xml, int max_depth) {
  int depth = 0;
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = xml.size();
  // Advances i past the next occurrence of `end`, counting lines; false at the end of input.
  const auto skip_past = [&](std::string_view end) {
    const std::size_t at = xml.find(end, i);
    const std::size_t stop = at == std::string_view::npos ? n : at + end.size();
    for (; i < stop; ++i) line += xml[i] == '\n';
    return at != std::string_view::npos;
  };
  while (i < n) {
    const char c = xml[i];
    if (c == '\n') ++line;
    if (c != '<') {
      ++i;
      continue;
    }
    const std::string_view rest = xml.substr(i);
    if (rest.starts_with("<!--")) {
      if (!skip_past("-->")) break;
    } else if (rest.starts_with("<![CDATA[")) {
      if (!skip_past("]]>")) break;
    } else if (rest.starts_with("<?") || rest.starts_with("<!")) {
      // A declaration, processing instruction or DOCTYPE: TinyXML 2.6 reads
      // these (TiXmlDeclaration, TiXmlUnknown) to the first '>', not to "?>"
      // or a DOCTYPE's closing bracket, and parses what follows as markup;
      // so does this scan (skipping to "?>" let "<?x>" hide a nest).
      if (!skip_past(">")) break;
    } else if (rest.starts_with("</")) {
      if (depth > 0) --depth;
      if (!skip_past(">")) break;
    } else {
      // A start tag: scan to its '>' outside quotes; "/>" closes it at once.
      ++i;
      char quote = 0;
      bool self_closing = false;
      for (; i < n; ++i) {
        const char t = xml[i];
        if (t == '\n') ++line;
        if (quote) {
          if (t == quote) quote = 0;
        } else if (t == '"' || t == '\'') {
          quote = t;
        } else if (t == '>') {
          self_closing = xml[i - 1] == '/';
          ++i;
          break;
        }
      }
      if (!self_closing && ++depth > max_depth) return line;
    }
  }
  return std::nullopt;
}

namespace {

/// An attribute urdfdom reads as numbers: element, attribute, count.
struct NumericAttribute {
  const char* element;
  const char* attribute;
  int count;
};

constexpr NumericAttribute kNumericAttributes[] = {
    {"origin", "xyz", 3},
    {"origin", "rpy", 3},
    {"mass", "value", 1},
    {"inertia", "ixx", 1},
    {"inertia", "ixy", 1},
    {"inertia", "ixz", 1},
    {"inertia", "iyy", 1},
    {"inertia", "iyz", 1},
    {"inertia", "izz", 1},
    {"axis", "xyz", 3},
    {"limit", "lower", 1},
    {"limit", "upper", 1},
    {"limit", "effort", 1},
    {"limit", "velocity", 1},
    {"dynamics", "damping", 1},
    {"dynamics", "friction", 1},
    {"box", "size", 3},
    {"cylinder", "radius", 1},
    {"cylinder", "length", 1},
    {"sphere", "radius", 1},
    {"capsule", "radius", 1},
    {"capsule", "length", 1},
    {"mesh", "scale", 3},
    {"color", "rgba", 4},
    {"safety_controller", "soft_lower_limit", 1},
    {"safety_controller", "soft_upper_limit", 1},
    {"safety_controller", "k_position", 1},
    {"safety_controller", "k_velocity", 1},
    {"calibration", "rising", 1},
    {"calibration", "falling", 1},
    {"mimic", "multiplier", 1},
    {"mimic", "offset", 1},
    {"link1", "xyz", 3},
    {"link2", "xyz", 3},
};

/// Whether `text` is exactly `count` finite numbers separated by white space.
bool is_numbers(std::string_view text, int count) {
  int found = 0;
  std::size_t i = 0;
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (true) {
    while (i < text.size() && space(text[i])) ++i;
    if (i == text.size()) break;
    std::size_t end = i;
    while (end < text.size() && !space(text[end])) ++end;
    std::string_view token = text.substr(i, end - i);
    if (token.front() == '+') token.remove_prefix(1);
    double value = 0;
    const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || ptr != token.data() + token.size() || !std::isfinite(value)) return false;
    ++found;
    i = end;
  }
  return found == count;
}

/// The element as a message names it: the enclosing link/joint/… and the tag.
std::string describe(const TiXmlElement& e, const std::string& owner) {
  return (owner.empty() ? std::string() : owner + " ") + "<" + printable(e.ValueStr()) + ">";
}

std::optional<BadUrdfNumber> check(const TiXmlElement& e, const std::string& owner, int depth) {
  if (depth > kMaxUrdfElementDepth) {
    return BadUrdfNumber{describe(e, owner), "nested deeper than " + std::to_string(kMaxUrdfElementDepth) + " elements",
                         e.Row()};
  }
  for (const NumericAttribute& a : kNumericAttributes) {
    if (std::strcmp(e.Value(), a.element) != 0) continue;
    const char* value = e.Attribute(a.attribute);
    if (value && !is_numbers(value, a.count)) {
      const std::string expected = a.count == 1 ? "a finite number" : std::to_string(a.count) + " finite numbers";
      return BadUrdfNumber{describe(e, owner),
                           std::string(a.attribute) + "=\"" + printable(value) + "\" is not " + expected, e.Row()};
    }
  }
  std::string child_owner = owner;
  const char* name = e.Attribute("name");
  if (name && depth == 1) child_owner = printable(e.ValueStr()) + " '" + printable(name) + "'";
  for (const TiXmlElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (auto problem = check(*c, child_owner, depth + 1)) return problem;
  }
  return std::nullopt;
}

}  // namespace

std::optional<BadUrdfNumber> find_bad_number(const TiXmlElement& robot) { return check(robot, "", 0); }

}  // namespace pkm::io::detail
