#pragma once
/// \file eds.hpp
/// A drive's electronic data sheet: the CiA 306 EDS (and DCF) INI file that
/// lists its object dictionary, read into an immutable `EdsFile`, and the
/// checks of what the master does against it: a PDO mapping entry
/// (`check_pdo_entry`) and a start-up SDO write (`check_sdo_write`).
///
/// What is read (CiA 306-1 §4): [FileInfo], [DeviceInfo], the object lists
/// [MandatoryObjects] / [OptionalObjects] / [ManufacturerObjects]
/// (SupportedObjects=N, 1=0x1000, …), object sections [1018] and sub-object
/// sections [1018sub1] (hex, any case, with or without 0x), and of those the
/// keys ParameterName, ObjectType (0x7 VAR, 0x8 ARRAY, 0x9 RECORD; VAR when
/// absent), DataType, AccessType, DefaultValue, PDOMapping, SubNumber, and in a
/// DCF ParameterValue and [DeviceComissioning] NodeID. Section and key names
/// are case-insensitive; lines starting with ';' or '#' are comments (a ';'
/// after a value is part of the value: a VISIBLE_STRING may hold one);
/// CRLF and blanks around '=' are accepted. Sections this file does not know
/// ([Comments], [DummyUsage], [1018Value], vendor sections) are skipped.
/// Not read: CompactSubObj (refused with an EdsError), dummy mapping entries,
/// the [Comments] text.
///
/// Setup-time code: allocates and throws EdsError (docs/canopen.md, EDS/DCF import).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pkm::can {

/// CiA 301 §7.4.7.1 table 44, the basic data types (the DataType key).
enum class EdsDataType : std::uint16_t {
  kBoolean = 0x1,
  kInteger8 = 0x2,
  kInteger16 = 0x3,
  kInteger32 = 0x4,
  kUnsigned8 = 0x5,
  kUnsigned16 = 0x6,
  kUnsigned32 = 0x7,
  kReal32 = 0x8,
  kVisibleString = 0x9,
  kOctetString = 0xA,
  kUnicodeString = 0xB,
  kTimeOfDay = 0xC,
  kTimeDifference = 0xD,
  kDomain = 0xF,
  kInteger24 = 0x10,
  kReal64 = 0x11,
  kInteger40 = 0x12,
  kInteger48 = 0x13,
  kInteger56 = 0x14,
  kInteger64 = 0x15,
  kUnsigned24 = 0x16,
  kUnsigned40 = 0x18,
  kUnsigned48 = 0x19,
  kUnsigned56 = 0x1A,
  kUnsigned64 = 0x1B,
};

/// The CiA 301 name ("UNSIGNED32"); "unknown" for a value not in the enum.
std::string_view to_string(EdsDataType type);
/// Bits the type occupies in a PDO (BOOLEAN: 1); 0 for the variable-size
/// types (VISIBLE_STRING, OCTET_STRING, UNICODE_STRING, DOMAIN) and unknown values.
int bit_size(EdsDataType type);
/// Whether the DataType number is one of the basic types above.
bool is_basic_type(std::uint16_t data_type);

/// The AccessType key. rwr: read/write, TPDO-mappable; rww: read/write, RPDO-mappable.
enum class EdsAccess : std::uint8_t { kRo, kWo, kRw, kRwr, kRww, kConst };
/// "ro", "wo", "rw", "rwr", "rww", "const".
std::string_view to_string(EdsAccess access);

enum class PdoDirection : std::uint8_t {
  kRpdo,  ///< master → drive (the drive writes the mapped object)
  kTpdo,  ///< drive → master (the drive reads the mapped object)
};

/// The ObjectType key of an object section.
enum class EdsObjectKind : std::uint8_t { kVar = 0x7, kArray = 0x8, kRecord = 0x9 };

/// One sub-object: a VAR object is sub 0, an ARRAY/RECORD has one per [XXXXsubN] section.
struct EdsObject {
  std::uint16_t index{0};
  std::uint8_t sub{0};
  std::string name;                 ///< ParameterName of the sub-object (of the object for a VAR)
  EdsDataType type{EdsDataType::kUnsigned8};
  EdsAccess access{EdsAccess::kRo};
  bool pdo_mappable{false};         ///< PDOMapping=1
  std::string default_value;        ///< DefaultValue as written (may hold $NODEID); empty when absent
  std::optional<std::string> parameter_value;  ///< DCF: ParameterValue as written
  EdsObjectKind kind{EdsObjectKind::kVar};     ///< ObjectType of the object it belongs to
  int line{0};                      ///< line of its section header (1-based)
};

/// A malformed EDS/DCF file. what() reads "FILE:LINE: what is wrong" (":LINE"
/// left out when the problem has no line, e.g. a file that cannot be opened).
class EdsError : public std::runtime_error {
 public:
  EdsError(std::string file, int line, std::string reason);
  const std::string& file() const { return file_; }
  /// 1-based, 0 when not known.
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, reason_;
  int line_{0};
};

/// The object dictionary an EDS/DCF file describes. Immutable after load/parse.
class EdsFile {
 public:
  /// Reads and parses the file at `path`. Throws EdsError (file not found,
  /// syntax, missing required keys, inconsistent object lists).
  static EdsFile load(const std::string& path);
  /// Parses EDS text; `source_name` names it in errors and check messages.
  static EdsFile parse(std::string_view text, std::string source_name);

  /// The path or name it was read from.
  const std::string& source() const { return source_; }
  /// The sub-object, nullptr when the file does not have it.
  const EdsObject* find(std::uint16_t index, std::uint8_t sub) const;
  /// Whether the file has an object section for `index` (any sub).
  bool has_index(std::uint16_t index) const;
  /// The value as an integer: ParameterValue (DCF) when present, else
  /// DefaultValue. "$NODEID+0x180", "0x200+$NODEID", "$NODEID" are resolved
  /// for `node_id`; literals are hex (0x), octal (leading 0) or decimal, and may
  /// be negative. nullopt when absent, not an integer, or beyond int64.
  std::optional<std::int64_t> default_integer(std::uint16_t index, std::uint8_t sub, std::uint8_t node_id) const;
  /// [DeviceInfo] ProductName / VendorName; empty when absent.
  std::string product_name() const { return product_name_; }
  std::string vendor_name() const { return vendor_name_; }
  /// [DeviceInfo] VendorNumber / ProductNumber; nullopt when absent or not a number.
  std::optional<std::uint32_t> vendor_number() const { return vendor_number_; }
  std::optional<std::uint32_t> product_number() const { return product_number_; }
  /// A DCF's [DeviceComissioning] NodeID; nullopt in an EDS.
  std::optional<std::uint8_t> commissioned_node_id() const { return node_id_; }
  /// Number of sub-objects.
  std::size_t size() const { return objects_.size(); }
  /// All sub-objects, sorted by (index, sub).
  const std::vector<EdsObject>& objects() const { return objects_; }

 private:
  std::string source_;
  std::vector<EdsObject> objects_;
  std::string product_name_, vendor_name_;
  std::optional<std::uint32_t> vendor_number_, product_number_;
  std::optional<std::uint8_t> node_id_;
};

/// Problems of one PDO mapping entry (object `index`:`sub`, `bits` long) in a
/// PDO of `direction`, against the EDS: the object is missing, not
/// PDO-mappable (PDOMapping=0), its access does not suit the direction (an
/// RPDO needs wo/rw/rww, a TPDO ro/rw/rwr/const), or its bit size is not
/// `bits`. nullopt when fine. The message names the object, the EDS file and
/// its line: "config/eds/pkm-sim-drive.eds:530: 0x6071:00 'Target torque' is INTEGER16 (16 bits), the mapping entry says 32 bits".
std::optional<std::string> check_pdo_entry(const EdsFile& eds, std::uint16_t index, std::uint8_t sub, std::uint8_t bits,
                                           PdoDirection direction);

/// Problems of an expedited SDO write of `bytes` bytes at start-up: the object
/// is missing, read-only or const, or its data type is not `bytes` long
/// (variable-size types take any length). nullopt when fine; the message as
/// for check_pdo_entry.
std::optional<std::string> check_sdo_write(const EdsFile& eds, std::uint16_t index, std::uint8_t sub,
                                           std::uint8_t bytes);

}  // namespace pkm::can
