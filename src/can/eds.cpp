/// \file eds.cpp
/// CiA 306 EDS/DCF reader and the PDO/SDO checks against it (pkm/can/eds.hpp).
#include "pkm/can/eds.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

namespace pkm::can {

std::string_view to_string(EdsDataType type) {
  switch (type) {
    case EdsDataType::kBoolean: return "BOOLEAN";
    case EdsDataType::kInteger8: return "INTEGER8";
    case EdsDataType::kInteger16: return "INTEGER16";
    case EdsDataType::kInteger32: return "INTEGER32";
    case EdsDataType::kUnsigned8: return "UNSIGNED8";
    case EdsDataType::kUnsigned16: return "UNSIGNED16";
    case EdsDataType::kUnsigned32: return "UNSIGNED32";
    case EdsDataType::kReal32: return "REAL32";
    case EdsDataType::kVisibleString: return "VISIBLE_STRING";
    case EdsDataType::kOctetString: return "OCTET_STRING";
    case EdsDataType::kUnicodeString: return "UNICODE_STRING";
    case EdsDataType::kTimeOfDay: return "TIME_OF_DAY";
    case EdsDataType::kTimeDifference: return "TIME_DIFFERENCE";
    case EdsDataType::kDomain: return "DOMAIN";
    case EdsDataType::kInteger24: return "INTEGER24";
    case EdsDataType::kReal64: return "REAL64";
    case EdsDataType::kInteger40: return "INTEGER40";
    case EdsDataType::kInteger48: return "INTEGER48";
    case EdsDataType::kInteger56: return "INTEGER56";
    case EdsDataType::kInteger64: return "INTEGER64";
    case EdsDataType::kUnsigned24: return "UNSIGNED24";
    case EdsDataType::kUnsigned40: return "UNSIGNED40";
    case EdsDataType::kUnsigned48: return "UNSIGNED48";
    case EdsDataType::kUnsigned56: return "UNSIGNED56";
    case EdsDataType::kUnsigned64: return "UNSIGNED64";
  }
  return "unknown";
}

int bit_size(EdsDataType type) {
  switch (type) {
    case EdsDataType::kBoolean: return 1;  // CiA 301 §7.1.4.2: one bit in a PDO
    case EdsDataType::kInteger8:
    case EdsDataType::kUnsigned8: return 8;
    case EdsDataType::kInteger16:
    case EdsDataType::kUnsigned16: return 16;
    case EdsDataType::kInteger24:
    case EdsDataType::kUnsigned24: return 24;
    case EdsDataType::kInteger32:
    case EdsDataType::kUnsigned32:
    case EdsDataType::kReal32: return 32;
    case EdsDataType::kInteger40:
    case EdsDataType::kUnsigned40: return 40;
    case EdsDataType::kInteger48:
    case EdsDataType::kUnsigned48:
    case EdsDataType::kTimeOfDay:        // ms after midnight (28 bits) + days (16 bits), padded
    case EdsDataType::kTimeDifference: return 48;
    case EdsDataType::kInteger56:
    case EdsDataType::kUnsigned56: return 56;
    case EdsDataType::kInteger64:
    case EdsDataType::kUnsigned64:
    case EdsDataType::kReal64: return 64;
    case EdsDataType::kVisibleString:
    case EdsDataType::kOctetString:
    case EdsDataType::kUnicodeString:
    case EdsDataType::kDomain: return 0;
  }
  return 0;
}

bool is_basic_type(std::uint16_t data_type) {
  return to_string(static_cast<EdsDataType>(data_type)) != "unknown";
}

std::string_view to_string(EdsAccess access) {
  switch (access) {
    case EdsAccess::kRo: return "ro";
    case EdsAccess::kWo: return "wo";
    case EdsAccess::kRw: return "rw";
    case EdsAccess::kRwr: return "rwr";
    case EdsAccess::kRww: return "rww";
    case EdsAccess::kConst: return "const";
  }
  return "unknown";
}

namespace {

std::string format_what(const std::string& file, int line, const std::string& reason) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " + reason : file + ": " + reason;
}

}  // namespace

EdsError::EdsError(std::string file, int line, std::string reason)
    : std::runtime_error(format_what(file, line, reason)), file_(std::move(file)), reason_(std::move(reason)),
      line_(line) {}

namespace {

// --- text helpers ---------------------------------------------------------------

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

bool is_hex_digit(char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

/// An unsigned literal as CiA 306 §4.3 writes integers: 0x… hex, a leading 0
/// octal, else decimal. nullopt when `s` is not exactly one such literal.
std::optional<std::uint64_t> parse_unsigned(std::string_view s) {
  s = trim(s);
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s.remove_prefix(2);
  } else if (s.size() > 1 && s[0] == '0') {
    base = 8;
    s.remove_prefix(1);
  }
  if (s.empty()) return std::nullopt;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

/// Hex digits only (a section name's index or sub-index), optional 0x.
std::optional<std::uint32_t> parse_hex(std::string_view s) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2);
  if (s.empty() || s.size() > 4) return std::nullopt;
  for (char c : s)
    if (!is_hex_digit(c)) return std::nullopt;
  std::uint32_t v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v, 16);
  return v;
}

/// "$NODEID+0x180", "0x80000180+$NODEID", "-5", "$NODEID": a sum of literals
/// and $NODEID terms (CiA 306-3 §4.2 writes $NODEID+value; either order taken here).
std::optional<std::int64_t> evaluate_integer(std::string_view text, std::uint8_t node_id) {
  std::string_view s = trim(text);
  if (s.empty()) return std::nullopt;
  std::int64_t sum = 0;
  bool negative = false;
  if (s.front() == '-' || s.front() == '+') {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  for (;;) {
    s = trim(s);
    std::size_t n = 0;
    while (n < s.size() && s[n] != '+' && s[n] != '-') ++n;
    const std::string_view term = trim(s.substr(0, n));
    std::int64_t value = 0;
    if (lower(term) == "$nodeid") {
      value = node_id;
    } else {
      const auto v = parse_unsigned(term);
      if (!v || *v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return std::nullopt;
      value = static_cast<std::int64_t>(*v);
    }
    if (negative ? __builtin_sub_overflow(sum, value, &sum) : __builtin_add_overflow(sum, value, &sum))
      return std::nullopt;
    if (n == s.size()) return sum;
    negative = s[n] == '-';
    s.remove_prefix(n + 1);
  }
}

std::string object_label(std::uint16_t index, std::uint8_t sub) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X", index, sub);
  return buf;
}

std::string index_label(std::uint32_t index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X", index);
  return buf;
}

// --- INI lexing -----------------------------------------------------------------

struct Entry {
  std::string key;    ///< lower case
  std::string value;  ///< trimmed
  int line{0};
};

struct Section {
  std::string name;  ///< as written, without brackets
  int line{0};
  std::vector<Entry> entries;
  const Entry* get(std::string_view key_lower) const {
    for (const Entry& e : entries)
      if (e.key == key_lower) return &e;
    return nullptr;
  }
};

std::vector<Section> lex(std::string_view text, const std::string& source) {
  std::vector<Section> sections;
  std::map<std::string, int> seen;  // lower-case name → line
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line.front() == ';' || line.front() == '#') continue;
    if (line.front() == '[') {
      if (line.back() != ']')
        throw EdsError(source, line_no, "section header '" + std::string(line) + "' has no closing ']'");
      const std::string name(trim(line.substr(1, line.size() - 2)));
      if (name.empty()) throw EdsError(source, line_no, "empty section name '[]'");
      const auto [it, inserted] = seen.emplace(lower(name), line_no);
      if (!inserted)
        throw EdsError(source, line_no,
                       "section [" + name + "] appears twice (first at line " + std::to_string(it->second) + ")");
      sections.push_back(Section{name, line_no, {}});
      continue;
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos)
      throw EdsError(source, line_no, "'" + std::string(line) + "' is neither a [section] nor key=value");
    const std::string key = lower(trim(line.substr(0, eq)));
    if (key.empty()) throw EdsError(source, line_no, "'" + std::string(line) + "' has no key before '='");
    if (sections.empty())
      throw EdsError(source, line_no, "key '" + std::string(trim(line.substr(0, eq))) + "' outside any [section]");
    Section& s = sections.back();
    if (const Entry* prev = s.get(key))
      throw EdsError(source, line_no,
                     "key '" + key + "' appears twice in [" + s.name + "] (first at line " +
                         std::to_string(prev->line) + ")");
    s.entries.push_back(Entry{key, std::string(trim(line.substr(eq + 1))), line_no});
  }
  return sections;
}

// --- section names ----------------------------------------------------------------

enum class SectionKind { kObject, kSubObject, kObjectAux, kOther };

struct SectionName {
  SectionKind kind{SectionKind::kOther};
  std::uint16_t index{0};
  std::uint8_t sub{0};
};

/// [1018], [0x1018], [1018sub1], [1018sub0x1], [1018Value] (CompactSubObj names, skipped);
/// a name that starts with a digit and is none of these is an error.
SectionName classify(const Section& s, const std::string& source) {
  const std::string name = lower(s.name);
  if (name.empty() || !(name[0] >= '0' && name[0] <= '9')) return {};
  std::string_view rest = name;
  if (rest.size() > 2 && rest[0] == '0' && rest[1] == 'x') rest.remove_prefix(2);
  std::size_t n = 0;
  while (n < rest.size() && n < 4 && is_hex_digit(rest[n])) ++n;  // at most 4: "1018denotation"
  std::string_view digits = rest.substr(0, n);
  std::string_view suffix = rest.substr(n);
  const auto fail = [&]() -> SectionName {
    throw EdsError(source, s.line,
                   "section [" + s.name +
                       "] looks like an object but is not a hex index: expected [XXXX] or [XXXXsubN] (hex)");
  };
  if (digits.empty()) fail();
  const auto index = parse_hex(digits);
  if (!index) fail();
  if (suffix.empty()) return {SectionKind::kObject, static_cast<std::uint16_t>(*index), 0};
  if (suffix == "name" || suffix == "value" || suffix == "denotation")
    return {SectionKind::kObjectAux, static_cast<std::uint16_t>(*index), 0};
  if (suffix.substr(0, 3) == "sub") {
    std::string_view sub_text = suffix.substr(3);
    if (sub_text.size() > 2 && sub_text[0] == '0' && sub_text[1] == 'x') sub_text.remove_prefix(2);
    const auto sub = sub_text.size() <= 2 ? parse_hex(sub_text) : std::nullopt;
    if (!sub) fail();
    return {SectionKind::kSubObject, static_cast<std::uint16_t>(*index), static_cast<std::uint8_t>(*sub)};
  }
  return fail();
}

// --- keys -----------------------------------------------------------------------

const Entry& require(const Section& s, std::string_view key, std::string_view key_display, const std::string& source) {
  const Entry* e = s.get(key);
  if (e == nullptr)
    throw EdsError(source, s.line, "[" + s.name + "] has no " + std::string(key_display) + "= (required)");
  return *e;
}

EdsDataType read_data_type(const Section& s, const std::string& source) {
  const Entry& e = require(s, "datatype", "DataType", source);
  const auto v = parse_unsigned(e.value);
  if (!v) throw EdsError(source, e.line, "DataType '" + e.value + "' is not a number (e.g. 0x0007 for UNSIGNED32)");
  if (*v > 0xFFFF || !is_basic_type(static_cast<std::uint16_t>(*v)))
    throw EdsError(source, e.line, "DataType " + e.value + " is not a CiA 301 basic data type (0x0001..0x001B)");
  return static_cast<EdsDataType>(*v);
}

EdsAccess read_access(const Section& s, const std::string& source) {
  const Entry& e = require(s, "accesstype", "AccessType", source);
  const std::string a = lower(e.value);
  if (a == "ro") return EdsAccess::kRo;
  if (a == "wo") return EdsAccess::kWo;
  if (a == "rw") return EdsAccess::kRw;
  if (a == "rwr") return EdsAccess::kRwr;
  if (a == "rww") return EdsAccess::kRww;
  if (a == "const") return EdsAccess::kConst;
  throw EdsError(source, e.line, "unknown AccessType '" + e.value + "' (ro, wo, rw, rwr, rww or const)");
}

bool read_pdo_mapping(const Section& s, const std::string& source) {
  const Entry* e = s.get("pdomapping");
  if (e == nullptr) return false;
  if (e->value == "0") return false;
  if (e->value == "1") return true;
  throw EdsError(source, e->line, "PDOMapping '" + e->value + "' must be 0 or 1");
}

EdsObjectKind read_object_kind(const Section& s, const std::string& source) {
  const Entry* e = s.get("objecttype");
  if (e == nullptr) return EdsObjectKind::kVar;  // CiA 306: VAR when absent
  const auto v = parse_unsigned(e->value);
  if (v && (*v == 0x7 || *v == 0x2)) return EdsObjectKind::kVar;  // 0x2 DOMAIN: a VAR of type DOMAIN
  if (v && *v == 0x8) return EdsObjectKind::kArray;
  if (v && *v == 0x9) return EdsObjectKind::kRecord;
  throw EdsError(source, e->line, "ObjectType '" + e->value + "' is not 0x7 (VAR), 0x8 (ARRAY) or 0x9 (RECORD)");
}

EdsObject read_variable(const Section& s, std::uint16_t index, std::uint8_t sub, EdsObjectKind kind,
                        const std::string& source) {
  EdsObject o;
  o.index = index;
  o.sub = sub;
  o.name = require(s, "parametername", "ParameterName", source).value;
  o.type = read_data_type(s, source);
  o.access = read_access(s, source);
  o.pdo_mappable = read_pdo_mapping(s, source);
  if (const Entry* d = s.get("defaultvalue")) o.default_value = d->value;
  if (const Entry* p = s.get("parametervalue")) o.parameter_value = p->value;
  o.kind = kind;
  o.line = s.line;
  return o;
}

struct ObjectSection {
  const Section* section{nullptr};
  EdsObjectKind kind{EdsObjectKind::kVar};
  int sub_count{0};
};

/// [MandatoryObjects] etc.: SupportedObjects=N, then 1=0x1000 … N=0x…; every listed index needs a section.
void check_object_list(const Section& s, const std::map<std::uint16_t, ObjectSection>& objects,
                       const std::string& source) {
  const Entry& count_entry = require(s, "supportedobjects", "SupportedObjects", source);
  const auto count = parse_unsigned(count_entry.value);
  if (!count || *count > 0xFFFF)
    throw EdsError(source, count_entry.line, "SupportedObjects '" + count_entry.value + "' is not a number");
  std::vector<bool> listed(*count + 1, false);
  for (const Entry& e : s.entries) {
    if (e.key == "supportedobjects") continue;
    const auto n = parse_unsigned(e.key);
    if (!n || *n < 1 || *n > *count)
      throw EdsError(source, e.line,
                     "[" + s.name + "] entry '" + e.key + "' is not a number 1.." + std::to_string(*count) +
                         " (SupportedObjects=" + count_entry.value + ")");
    const auto index = parse_unsigned(e.value);
    if (!index || *index > 0xFFFF)
      throw EdsError(source, e.line, "[" + s.name + "] entry " + e.key + "='" + e.value + "' is not an index");
    if (objects.find(static_cast<std::uint16_t>(*index)) == objects.end())
      throw EdsError(source, e.line,
                     "[" + s.name + "] lists " + index_label(static_cast<std::uint32_t>(*index)) +
                         " but the file has no section for it");
    listed[*n] = true;
  }
  for (std::uint64_t n = 1; n <= *count; ++n)
    if (!listed[n])
      throw EdsError(source, count_entry.line,
                     "[" + s.name + "] SupportedObjects=" + count_entry.value + " but entry " + std::to_string(n) +
                         "= is missing");
}

}  // namespace

EdsFile EdsFile::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw EdsError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

EdsFile EdsFile::parse(std::string_view text, std::string source_name) {
  EdsFile eds;
  eds.source_ = std::move(source_name);
  const std::string& source = eds.source_;
  const std::vector<Section> sections = lex(text, source);

  std::map<std::uint16_t, ObjectSection> objects;
  std::vector<std::pair<SectionName, const Section*>> subs;
  std::vector<const Section*> lists;
  const Section* device_info = nullptr;
  for (const Section& s : sections) {
    const std::string name = lower(s.name);
    if (name == "mandatoryobjects" || name == "optionalobjects" || name == "manufacturerobjects") {
      lists.push_back(&s);
      continue;
    }
    if (name == "deviceinfo") device_info = &s;
    if (name == "devicecomissioning" || name == "devicecommissioning") {  // CiA 306 spells it with one m
      if (const Entry* e = s.get("nodeid")) {
        const auto v = parse_unsigned(e->value);
        if (!v || *v < 1 || *v > 127) throw EdsError(source, e->line, "NodeID '" + e->value + "' is not 1..127");
        eds.node_id_ = static_cast<std::uint8_t>(*v);
      }
    }
    const SectionName sn = classify(s, source);
    if (sn.kind == SectionKind::kObject) {
      const auto [it, inserted] = objects.emplace(sn.index, ObjectSection{&s, read_object_kind(s, source), 0});
      if (!inserted)
        throw EdsError(source, s.line,
                       "object " + index_label(sn.index) + " defined twice (first [" + it->second.section->name +
                           "] at line " + std::to_string(it->second.section->line) + ")");
      if (s.get("compactsubobj") != nullptr)
        throw EdsError(source, s.get("compactsubobj")->line,
                       "CompactSubObj is not supported: write the sub-objects as [XXXXsubN] sections");
    } else if (sn.kind == SectionKind::kSubObject) {
      subs.emplace_back(sn, &s);
    }
  }
  if (device_info == nullptr) throw EdsError(source, 0, "no [DeviceInfo] section");
  bool have_mandatory = false;
  for (const Section* s : lists) have_mandatory = have_mandatory || lower(s->name) == "mandatoryobjects";
  if (!have_mandatory) throw EdsError(source, 0, "no [MandatoryObjects] section");

  for (const auto& [index, o] : objects)
    if (o.kind == EdsObjectKind::kVar) eds.objects_.push_back(read_variable(*o.section, index, 0, o.kind, source));
  for (const auto& [sn, s] : subs) {
    const auto parent = objects.find(sn.index);
    if (parent == objects.end())
      throw EdsError(source, s->line,
                     "sub-object section [" + s->name + "] has no parent object section [" + index_label(sn.index).substr(2) +
                         "]");
    if (parent->second.kind == EdsObjectKind::kVar)
      throw EdsError(source, s->line,
                     "sub-object section [" + s->name + "] belongs to " + index_label(sn.index) +
                         ", a VAR (ObjectType 0x7, line " + std::to_string(parent->second.section->line) +
                         "): only an ARRAY or RECORD has sub-objects");
    ++parent->second.sub_count;
    eds.objects_.push_back(read_variable(*s, sn.index, sn.sub, parent->second.kind, source));
  }
  for (const auto& [index, o] : objects) {
    if (o.kind == EdsObjectKind::kVar) continue;
    const Entry& e = require(*o.section, "subnumber", "SubNumber", source);
    const auto n = parse_unsigned(e.value);
    if (!n) throw EdsError(source, e.line, "SubNumber '" + e.value + "' is not a number");
    if (*n != static_cast<std::uint64_t>(o.sub_count))
      throw EdsError(source, e.line,
                     index_label(index) + " has SubNumber=" + e.value + " but " + std::to_string(o.sub_count) +
                         " [" + o.section->name + "subN] sections");
  }
  std::sort(eds.objects_.begin(), eds.objects_.end(), [](const EdsObject& a, const EdsObject& b) {
    return a.index != b.index ? a.index < b.index : a.sub < b.sub;
  });
  for (std::size_t i = 1; i < eds.objects_.size(); ++i) {
    const EdsObject& a = eds.objects_[i - 1];
    const EdsObject& b = eds.objects_[i];
    if (a.index == b.index && a.sub == b.sub)
      throw EdsError(source, std::max(a.line, b.line),
                     "sub-object " + object_label(a.index, a.sub) + " defined twice (lines " +
                         std::to_string(std::min(a.line, b.line)) + " and " + std::to_string(std::max(a.line, b.line)) +
                         ")");
  }
  for (const Section* s : lists) check_object_list(*s, objects, source);

  if (const Entry* e = device_info->get("vendorname")) eds.vendor_name_ = e->value;
  if (const Entry* e = device_info->get("productname")) eds.product_name_ = e->value;
  const auto number = [](const Entry* e) -> std::optional<std::uint32_t> {
    if (e == nullptr) return std::nullopt;
    const auto v = parse_unsigned(e->value);
    if (!v || *v > 0xFFFFFFFFu) return std::nullopt;
    return static_cast<std::uint32_t>(*v);
  };
  eds.vendor_number_ = number(device_info->get("vendornumber"));
  eds.product_number_ = number(device_info->get("productnumber"));
  return eds;
}

const EdsObject* EdsFile::find(std::uint16_t index, std::uint8_t sub) const {
  const auto it = std::lower_bound(objects_.begin(), objects_.end(), std::make_pair(index, sub),
                                   [](const EdsObject& o, const std::pair<std::uint16_t, std::uint8_t>& key) {
                                     return o.index != key.first ? o.index < key.first : o.sub < key.second;
                                   });
  return it != objects_.end() && it->index == index && it->sub == sub ? &*it : nullptr;
}

bool EdsFile::has_index(std::uint16_t index) const {
  const auto it = std::lower_bound(objects_.begin(), objects_.end(), index,
                                   [](const EdsObject& o, std::uint16_t i) { return o.index < i; });
  return it != objects_.end() && it->index == index;
}

std::optional<std::int64_t> EdsFile::default_integer(std::uint16_t index, std::uint8_t sub,
                                                     std::uint8_t node_id) const {
  const EdsObject* o = find(index, sub);
  if (o == nullptr) return std::nullopt;
  return evaluate_integer(o->parameter_value ? *o->parameter_value : o->default_value, node_id);
}

namespace {

/// "FILE:LINE: 0x6071:00 'Target torque'"
std::string describe(const EdsFile& eds, const EdsObject& o) {
  return eds.source() + ":" + std::to_string(o.line) + ": " + object_label(o.index, o.sub) + " '" + o.name + "'";
}

std::string describe_missing(const EdsFile& eds, std::uint16_t index, std::uint8_t sub) {
  return eds.source() + ": " + object_label(index, sub) +
         (eds.has_index(index) ? ": " + index_label(index) + " has no sub-index " + std::to_string(sub)
                               : " is not in the object dictionary");
}

}  // namespace

std::optional<std::string> check_pdo_entry(const EdsFile& eds, std::uint16_t index, std::uint8_t sub, std::uint8_t bits,
                                           PdoDirection direction) {
  const bool rpdo = direction == PdoDirection::kRpdo;
  const std::string pdo = rpdo ? "an RPDO (master → drive)" : "a TPDO (drive → master)";
  const EdsObject* o = eds.find(index, sub);
  if (o == nullptr) return describe_missing(eds, index, sub) + ": " + pdo + " cannot map it";
  if (!o->pdo_mappable) return describe(eds, *o) + " is not PDO-mappable (PDOMapping=0)";
  const EdsAccess a = o->access;
  const bool access_ok = rpdo ? (a == EdsAccess::kWo || a == EdsAccess::kRw || a == EdsAccess::kRww)
                              : (a == EdsAccess::kRo || a == EdsAccess::kRw || a == EdsAccess::kRwr ||
                                 a == EdsAccess::kConst);
  if (!access_ok)
    return describe(eds, *o) + " is " + std::string(to_string(a)) + ": " + pdo + " maps only " +
           (rpdo ? "wo, rw or rww" : "ro, rw, rwr or const") + " objects";
  const int size = bit_size(o->type);
  if (bits == 0) return describe(eds, *o) + ": the mapping entry has length 0";
  if (size == 0 ? bits % 8 != 0 : size != bits)
    return describe(eds, *o) + " is " + std::string(to_string(o->type)) + " (" +
           (size == 0 ? std::string("whole bytes") : std::to_string(size) + " bits") + "), the mapping entry says " +
           std::to_string(bits) + " bits";
  return std::nullopt;
}

std::optional<std::string> check_sdo_write(const EdsFile& eds, std::uint16_t index, std::uint8_t sub,
                                           std::uint8_t bytes) {
  const EdsObject* o = eds.find(index, sub);
  if (o == nullptr) return describe_missing(eds, index, sub) + ": it cannot be written";
  if (o->access == EdsAccess::kRo || o->access == EdsAccess::kConst)
    return describe(eds, *o) + " is " + std::string(to_string(o->access)) + ": it cannot be written";
  const int size = bit_size(o->type);
  const int need = (size + 7) / 8;  // BOOLEAN: 1 byte over SDO
  if (size != 0 && need != bytes)
    return describe(eds, *o) + " is " + std::string(to_string(o->type)) + " (" + std::to_string(need) +
           (need == 1 ? " byte" : " bytes") + "), the write has " + std::to_string(bytes);
  if (bytes == 0) return describe(eds, *o) + ": a write of 0 bytes";
  return std::nullopt;
}

}  // namespace pkm::can
